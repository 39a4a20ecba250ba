"""The full car's benches (issue 27): the batched two-track RMS per design beside four half
cars' and beside scipy's one-design solve; its fluid inerters' linearisation and simulation
beside the half car's; the full car's catalogue (a LONG section)."""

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

__all__ = ["bench_fullcar", "bench_fullcar_fluid", "bench_fullcar_catalogue"]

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


#: Designs of the linearisation bench; simulated time of the simulator bench, s.
FLUID_BATCH, SIM_SECONDS = 64, 120.0


def bench_fullcar_fluid(lines: list[str]) -> None:
    """The full car's fluid inerters: the batched linearisation per design and the simulator
    per simulated second, each beside the half car's (the same designs, road and devices)."""
    from nonlinear.linearise import FluidFromB, linearise_batch  # lazy: the nonlinear core
    from nonlinear.simulator import DEFAULT_VEPS, Case, default_dt, simulate

    car, half, road, u = FullCar(), lti.HalfCar(), Road.iso("C"), 20.0
    spec = FluidFromB("geometry", 30.0)
    rows, sims = [], []
    for name in ("S1", "S3b"):
        net, p, q = designs(name, FLUID_BATCH)
        t_half = timeit(partial(linearise_batch, half, net, p, q, spec, road, u,
                                veps=DEFAULT_VEPS, tol=1e-6), 3)[0]
        for model in ("identical", "isotropic"):
            t_full = timeit(partial(linearise_batch, car, net, p, q, spec, road, u,
                                    veps=DEFAULT_VEPS, tol=1e-6, coherence=model), 3)[0]
            rows.append([name, model, f"{us(t_full, FLUID_BATCH):.0f}",
                         f"{us(t_half, FLUID_BATCH):.0f}", f"{t_full / t_half:.1f}"])
        design = Suspension(name)
        fluid = spec.for_design(design)
        cases = {"half car": Case(lti.Scenario(road, u), design, fluid)}
        for model in ("identical", "isotropic"):
            cases[f"full car, {model}"] = Case(lti.Scenario(road, u, vehicle=car,
                                                            coherence=model), design, fluid)
        times = {k: timeit(partial(simulate, [c], SIM_SECONDS, dt=default_dt([c]),
                                   store=()), 3)[0] for k, c in cases.items()}
        for k, t in times.items():
            sims.append([name, k, f"{t / SIM_SECONDS * 1e3:.1f}",
                         f"{t / times['half car']:.2f}"])
    lines += ["## The full car's fluid inerters (issue 27)", "",
              f"The statistical linearisation per design for a swarm of {FLUID_BATCH} random "
              "designs (devices from each design's b by eqs 14 and 21, f0 = 30 N, class C at "
              "20 m/s, the simulator's friction law, tol 1e-6), best of 3: the full car's "
              "(`linearise_batch(..., coherence=)`, both tracks solved exactly at every "
              "iteration) beside the half car's on the same swarm:", "",
              *md_table(["layout", "coherence", "full car (µs/design)", "half car (µs/design)",
                         "full / half"], rows), "",
              f"The simulator (`simulate`, one design of Table 3 with the same devices, "
              f"{SIM_SECONDS:g} s after the burn-in at the converged step, one seed, median of "
              "3): wall time per simulated second, beside the half car's. Identical tracks "
              "have one road part; the isotropic coherence adds the antisymmetric part's road "
              "filters and both parts' coherence filters (eight states each).", "",
              *md_table(["layout", "model", "ms per simulated s", "/ half car"], sims), ""]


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
