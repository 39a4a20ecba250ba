"""Benchmarks of the design problem (issues 15, 16, 17), each beside the obvious alternative.

* **Constraints** (issue 15): one swarm evaluation of a layout without constraints, with the
  default static-stiffness range (exact bounds on the static-path spring), and with a full
  set (sag, ride frequency, tyre-load ratio and travel no worse than S0), per design; the
  default catalogue (constraints on) as ``halfcar catalogue`` runs it.
* **Operating profiles** (issue 16): one swarm on one condition against a profile of 6
  conditions x 2 loads in one batched solve, and against the obvious alternative, 12
  separate single-case evaluations.
* **Road events** (issue 17): ``halfcar event`` for one design in a fresh process (start-up
  included), the rows of :func:`bench_events` (40 designs batched
  against 40 calls of ``control.forced_response``), and one swarm of a design problem with
  an event constraint against the same problem without it.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from lti.event_metrics import event_metrics
from lti.events import Bump
from lti.norm import design_arrays
from lti.problem import DEFAULT_CONSTRAINTS, Constraint, DesignProblem
from lti.scenario import Condition, EventCase, LoadCase, Scenario
from lti.suspension import Suspension
from lti.transient import event_response, event_response_batch
from lti.vehicle import HalfCar

from .tools import HALFCAR, clock, designs, interleaved, md_table, missed, timeit, wall

__all__ = ["bench_constraints", "bench_profiles", "bench_road_events", "bench_events",
           "SWARM", "DURATION", "CONSTRAINED_TARGET", "PROFILE_TARGET", "EVENT_TARGET",
           "CATALOGUE_TARGET"]

#: Designs per timed swarm evaluation (the PSO's default swarm).
SWARM = 40
#: Issue 15: constrained evaluation at most this times the unconstrained one, per design.
CONSTRAINED_TARGET = 1.2
#: Issue 15: the default catalogue with constraints, at most this long, s.
CATALOGUE_TARGET = 600.0
#: Issue 16: 6 conditions x 2 loads at most this times one condition, per design.
PROFILE_TARGET = 3.0
#: Issue 17: one event for one design, start-up included, at most this long, s.
EVENT_TARGET = 0.3

#: The full constraint set of the constraint benchmark.
FULL = DEFAULT_CONSTRAINTS + tuple(
    Constraint(f"{o}_{axle}", op, v) for o, op, v in (
        ("sag", "<=", 0.25), ("ride_omega", ">=", 2 * np.pi * 0.8),
        ("tire_load_ratio", "<=", "S0"), ("travel", "<=", "S0")) for axle in ("front", "rear"))


def _swarm(problem: DesignProblem, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return problem.xl + (problem.xu - problem.xl) * rng.random((SWARM, problem.xl.size))


def _per_design(problem: DesignProblem, X: np.ndarray, repeats: int = 9) -> float:
    return timeit(lambda: problem.evaluate(X), repeats)[0] / len(X)


#: Length of the swarm's runs, s: fixed, so that a slowly decaying random design does not
#: stretch every run (and the uniform-grid reference's memory) to its decay.
DURATION = 5.0


def _forced_all(vehicle, net, P, Q, event, u, h, t_end):
    """Outputs (N, 6, K) of each design by ``control.forced_response``, uniform step h."""
    import control  # lazy: only this benchmark's reference needs python-control

    (_, A, E, C, D), = design_arrays(vehicle, net, P, net, Q)
    t = np.arange(int(round(t_end / h)) + 1) * h
    U = np.vstack([event.elevation(u * t), event.elevation(u * t - vehicle.wheelbase)])
    return t, np.array([control.forced_response(control.ss(A[i], E[i], C[i], D[i]), t,
                                                U).outputs for i in range(len(P))])


def _row(case: str, n: int, samples: int, seconds: float, note: str = "") -> list:
    return [case, n, samples, f"{seconds * 1e3:.1f}", f"{seconds / n * 1e3:.2f}", note]


def bench_events(n: int = 40, seed: int = 0) -> list[list]:
    """Timings of the road-event responses (issue 17): rows of timings, no file written.

    Measured in one run, side by side: one event for one design (in-process wall time, with
    and without the metrics), and a swarm of 40 designs on one event, batched, against 40
    calls of python-control's ``forced_response`` on a uniform grid at our fine step (the
    step a uniform grid needs for the same input accuracy), over the same duration.  The
    rows also give the largest difference between the two on the common samples, relative
    to each output's peak.

    Parameters
    ----------
    n : int
        Size of the swarm (random S1 designs inside the paper's bounds).
    seed : int
        Seed of the swarm.

    Returns
    -------
    list of list
        One row of markdown cells per case: case, designs, samples, wall time of the whole
        call (median of repeats, ms), per design (ms) and a note.
    """
    v, s1, event, u = HalfCar(), Suspension("S1"), Bump(0.08, 0.5), 10.0
    one = partial(event_response, v, s1, event, u, weighted=True, point=0.5)
    r = one()
    rows = [_row("one design, bump, 9 outputs (6 + 3 weighted)", 1, r.times.size, timeit(one)[0],
                 f"fine step {r.fine_step * 1e3:.3f} ms, coarse {r.coarse_step * 1e3:.3f} ms, "
                 f"{r.times[-1]:.2f} s"),
            _row("one design, bump, response + all metrics", 1, r.times.size,
                 timeit(lambda: event_metrics(one()))[0])]
    net, P, Q = designs(s1.network, n, seed)
    swarm = partial(event_response_batch, v, net, P, net, Q, event, u)
    t_b, b = timeit(partial(swarm, duration=DURATION), 5)[0], swarm(duration=DURATION)
    h, t_end = b.grid.fine_step, b.times[-1]
    t_u = timeit(partial(swarm, step=h, coarse=False, duration=t_end), 3)[0]
    t_fr, (t_ref, y_ref) = clock(partial(_forced_all, v, net, P, Q, event, u, h, t_end))
    k = np.round(b.times / h).astype(int)
    diff = float((np.abs(b.values - y_ref[:, :, k]).max(axis=2)
                  / np.abs(y_ref).max(axis=2)).max())
    return rows + [
        _row(f"swarm of {n} S1 designs, bump, batched", n, b.times.size, t_b,
             f"{t_end:.1f} s, fine/coarse grid"),
        _row(f"swarm of {n}, batched, uniform grid at the fine step", n,
             int(round(t_end / h)) + 1, t_u, "the same grid as the reference below"),
        _row(f"{n} calls of control.forced_response, uniform fine step", n, t_ref.size, t_fr,
             f"largest difference from the batched run {diff:.1e} of the peak; "
             f"speed-up of the batched run {t_fr / t_b:.0f}x")]


def bench_constraints(lines: list[str]) -> None:
    """Issue 15: the cost of the constraints, per design, and the default catalogue."""
    rows = []
    for name in ("S1", "S3b"):
        base = DesignProblem(name, constraints=())
        X = _swarm(base)
        t0 = _per_design(base, X)
        rows.append([name, f"{t0 * 1e6:.0f}"])
        for cons in (DEFAULT_CONSTRAINTS, FULL):
            t = _per_design(DesignProblem(name, constraints=cons), X)
            rows[-1] += [f"{t * 1e6:.0f}", f"{t / t0:.2f}{missed(t / t0 <= CONSTRAINED_TARGET)}"]
    # --force: the run is timed however busy the machine is (the estimate may refuse it)
    cat = wall([*HALFCAR, "catalogue", "--json", "--force"], repeats=1)
    lines += ["## Constraints in the design problem (issue 15)", "",
              f"One evaluation of a swarm of {SWARM} random designs (inside the kind bounds), "
              "per design: without constraints, with the default static stiffness range "
              "(10-100 kN/m, exact bounds on the static-path spring) and with a full set "
              "(that range, sag <= 250 mm, ride frequency >= 0.8 Hz, tyre-load ratio and RMS "
              "travel no worse than S0). Target: at most "
              f"{CONSTRAINED_TARGET:g}x the unconstrained time.", "",
              *md_table(["layout", "no constraints (µs/design)", "default (µs/design)", "ratio",
                         "full set (µs/design)", "ratio"], rows), "",
              f"The default catalogue with the default constraints, `halfcar catalogue` in a "
              f"fresh process on every core: {cat:.0f} s{missed(cat <= CATALOGUE_TARGET)} "
              f"(target at most {CATALOGUE_TARGET / 60:g} minutes).", ""]


def bench_profiles(lines: list[str]) -> None:
    """Issue 16: a 6 x 2 profile in one batched solve against one condition and 12 solves."""
    conds = tuple(Condition(g, u, 1.0) for g, u in (("A", 10.0), ("A", 33.3), ("B", 13.9),
                                                    ("B", 22.2), ("C", 8.3), ("C", 13.9)))
    laden = HalfCar(body_mass=850.0, pitch_inertia=1222.0 * 850 / 690)
    loads = (LoadCase(HalfCar(), 1.0, "empty"), LoadCase(laden, 1.0, "laden"))
    rows = []
    for name in ("S1", "S3b"):
        one = DesignProblem(name, Scenario(road="A", speed=10.0))
        X = _swarm(one)
        prof = DesignProblem(name, Scenario(conditions=conds, loads=loads))
        t1, tp = (t / len(X) for t in interleaved(partial(one.evaluate, X),
                                                  partial(prof.evaluate, X)))
        singles = [DesignProblem(name, Scenario(conditions=(c,), loads=(ld,))) for ld in loads
                   for c in conds]
        ts = timeit(lambda s=singles, X=X: [p.evaluate(X) for p in s], 5)[0] / len(X)
        rows.append([name, f"{t1 * 1e6:.0f}", f"{tp * 1e6:.0f}",
                     f"{tp / t1:.2f}{missed(tp / t1 <= PROFILE_TARGET)}", f"{ts * 1e6:.0f}",
                     f"{ts / tp:.1f}x"])
    lines += ["## Operating profiles (issue 16)", "",
              f"One evaluation of a swarm of {SWARM} designs, per design: one condition (A at "
              "10 m/s, empty car) against a profile of 6 conditions (A, B, C at two speeds "
              "each) x 2 loads (empty, laden +160 kg) in one batched solve (one eigen-"
              "decomposition per design and load serves every condition), and against the "
              "obvious alternative, the 12 cases evaluated one after another (one condition and "
              "the profile timed in alternation, medians of 31). Target: the "
              f"profile at most {PROFILE_TARGET:g}x one condition.", "",
              *md_table(["layout", "one condition (µs/design)", "6 x 2 batched (µs/design)",
                         "ratio", "12 separate (µs/design)", "batched speed-up"], rows), ""]


def bench_road_events(lines: list[str]) -> None:
    """Issue 17: one event in a fresh process, the batched swarm against forced_response,
    and an event constraint in the design problem."""
    cli = wall([*HALFCAR, "event", "--layout", "S1", "--event",
                "bump:height=0.08,length=0.5", "--speed", "8"], repeats=5)
    rows = bench_events(SWARM)
    base = DesignProblem("S3b")
    ev = DesignProblem("S3b", Scenario(events=(EventCase(Bump(0.08, 3.7), 8.0),)),
                       constraints=DEFAULT_CONSTRAINTS + (
                           Constraint("event_compression_front", "<=", 0.07),
                           Constraint("event_unload_ratio_front", "<=", 1.0)))
    X = _swarm(base)
    tb, te = _per_design(base, X), _per_design(ev, X, 5)
    lines += ["## Road events (issue 17)", "",
              f"`halfcar event --layout S1 --event bump:height=0.08,length=0.5 --speed 8` "
              f"({Suspension('S1').network.expression}, Table 3 values) in a fresh process, "
              f"start-up, metrics and text included: {cli:.2f} s{missed(cli <= EVENT_TARGET)} "
              f"(target under {EVENT_TARGET:g} s).", "",
              "In process (medians):", "",
              *md_table(["case", "designs", "samples", "wall (ms)", "per design (ms)", "note"],
                        rows), "",
              f"The design problem with an event constraint (a 80 mm, 3.7 m road hump at "
              f"8 m/s: compression <= 70 mm, no front lift-off) costs {te * 1e3:.2f} ms per "
              f"design against {tb * 1e6:.0f} µs without it ({te / tb:.0f}x): the exact "
              "transient over S0's decay window, each design on its own grid.", ""]
