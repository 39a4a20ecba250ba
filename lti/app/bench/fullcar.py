"""The full car's benches (issue 27): the batched two-track RMS per design beside four half
cars' and beside scipy's one-design solve; the full car's catalogue (a LONG section)."""

from __future__ import annotations

from functools import partial

import lti
from lti.coherence import Coherence
from lti.executor import local_executor
from lti.full_car import FullCar
from lti.norm import design_arrays, rms_batch
from lti.road import Road
from lti.search import catalogue, estimate
from lti.suspension import Suspension
from lti.swarm import run_plan
from lti.tracks import track_rms, track_variances, track_width

from ..reports.markdown import code
from .tools import designs, md_table, timeit, us

__all__ = ["bench_fullcar", "bench_fullcar_catalogue"]

#: Designs per batch (a swarm's order of size).
BATCH = 256


def _full_rms(car, d, road, u, coh):
    (_, A, E, C, D), = design_arrays(car, *d.arrays())
    return track_variances(A, E, C, D, [road], [u], [car.input_delay(road, u)], coh,
                           track_width(car))


def bench_fullcar(lines: list[str]) -> None:
    """Per-design time of the full car's eleven RMS values, each coherence model."""
    car, half, road, u = FullCar(), lti.HalfCar(), Road.iso("A"), 10.0
    rows = []
    for name in ("S1", "S3b"):
        net, p, q = designs(name, BATCH)
        d = Suspension.batch(net, p, q)
        t_half = timeit(partial(rms_batch, half, d, road, u, threads=1), 7)[0]
        one = d[0]
        for model in ("identical", "independent", "isotropic"):
            coh = Coherence(model)
            t_full = timeit(partial(_full_rms, car, d, road, u, coh), 5)[0]
            t_ref = timeit(partial(track_rms, car, one, road, u, coh), 5)[0]
            rows.append([name, model, f"{us(t_full, BATCH):.0f}", f"{4 * us(t_half, BATCH):.0f}",
                         f"{t_full / (4 * t_half):.2f}", f"{us(t_ref, 1):.0f}",
                         f"{t_ref / (t_full / BATCH):.0f}x"])
    lines += ["## The full car's exact RMS (issue 27)", "",
              f"Per-design time of the full car's eleven RMS values (heave, pitch, roll, each "
              f"corner's travel and tyre load) on two tracks with the wheelbase delay, for a "
              f"batch of {BATCH} random designs (`lti.tracks.track_variances`: each part's "
              "coherence filter written into the car, the batched eigen-solver of `lti.norm`), "
              "against four half cars' six RMS values (`lti.rms_batch`, the same batch; the "
              "issue's yardstick) and against scipy's one-design solve of the augmented system "
              "(`lti.tracks.track_rms`: Bartels-Stewart and `expm`, the reference). One thread. "
              "The identical and independent models add no state (a gain; identical tracks "
              "solve the antisymmetric part too, for the scale that tells a vanishing roll "
              "from rounding); the isotropic one adds eight per part (four poles, front and "
              "rear copies).", "",
              *md_table(["layout", "coherence", "full car, batched (µs/design)",
                         "4 x half car, batched (µs/design)", "full / (4 x half)",
                         "scipy, one design (µs)", "batched speed-up over scipy"], rows), ""]


def bench_fullcar_catalogue(lines: list[str]) -> None:
    """The default catalogue (84 networks of up to five elements) on the full car on the
    isotropic road, on 2 local workers, beside its estimate."""
    scen = lti.Scenario(vehicle=FullCar())
    cat = lti.enumerate_networks(2, 2, 2, max_elements=5)
    first, most = run_plan(3)
    est = estimate(cat, scen, workers=2).value
    with local_executor(2) as pool:
        res = catalogue(cat, scen, restarts=first, max_restarts=most, executor=pool,
                        workers=2)
    runs = sum(len(r.restarts) for r in res.rows)
    best = next(r for r in res.rows if not r.infeasible)
    lines += ["## The full car's catalogue (issue 27)", "",
              f"`python -m lti.app.bench --only bench_fullcar_catalogue`: the default catalogue "
              f"({len(cat)} networks of at most 5 elements) tuned on the full car (its defaults, "
              f"isotropic tracks, class A at 10 m/s) on 2 local workers, {first} PSO runs per "
              f"network and up to {most} while no two agree. Best feasible: "
              f"{code(best.network)}, J = {best.J:.4f}.", "",
              *md_table(["workers", "estimate (s)", "actual (s)", "actual / estimate",
                         "PSO runs (per network)"],
                        [["2", f"{est:.0f}", f"{res.seconds:.0f}", f"{res.seconds / est:.2f}",
                          f"{runs} ({runs / len(cat):.2f})"]]), ""]
