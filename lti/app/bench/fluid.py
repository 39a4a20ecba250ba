"""Benchmarks of the fluid inerter in the fast loop (issue 10) for ``make bench``.

:func:`bench_fluid` appends a markdown section: one linearised ``check`` (wall time of a
fresh process, start-up included), the batched linearisation per design against one exact
linear RMS per design, and a fluid-aware PSO of one layout, each beside the simulator on
the same cases.  Run alone: ``python -m lti.app.bench.fluid`` prints the section.
"""

from __future__ import annotations

from functools import partial

from lti.norm import rms_batch
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions, optimize
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import fluid_for
from nonlinear.fluid_tuning import LinearisedFluid
from nonlinear.linearise import FluidFromB, linearise_batch
from nonlinear.simulator import DEFAULT_VEPS, Case, default_dt, simulate

from .tools import HALFCAR, clock, designs, md_table, timeit, us, wall

__all__ = ["bench_fluid"]

#: Targets of issue 10.
CHECK_TARGET_S, BATCH_TARGET_X, PSO_TARGET_S = 0.3, 20.0, 15.0
LAYOUTS_BENCHED = ("S1", "S2", "S3b")


def _check_section(lines: list[str]) -> None:
    base = HALFCAR + ["check", "--layout", "S1"]
    t_plain = wall(base, 5)
    t_fluid = wall(base + ["--fluid", "table4"], 5)
    t_sim = wall(HALFCAR + ["simulate", "--layout", "S1", "--fluid", "table4", "--duration",
                            "600"], 1)
    met = "met" if t_fluid < CHECK_TARGET_S else "missed"
    lines += ["### One linearised check", "",
              "Wall time of a fresh process (`python -m lti.app.cli`, start-up included), "
              "median of 5, S1 with Table 4 devices on A10:", "",
              "| command | wall time |", "|---|---|",
              f"| `check --layout S1` (exact, ideal inerters) | {t_plain:.2f} s |",
              f"| `check --layout S1 --fluid table4` (linearised) | {t_fluid:.2f} s |",
              f"| `simulate --layout S1 --fluid table4 --duration 600` (the simulator, "
              f"1 run) | {t_sim:.1f} s |", "",
              f"Target {CHECK_TARGET_S:g} s: {met}.", ""]


def _batch_section(lines: list[str]) -> None:
    v, road, u = HalfCar(), Road.iso("A"), 10.0
    spec = FluidFromB("geometry", 30.0)
    n = 64
    lines += ["### Batched linearisation", "",
              f"Per-design time for a swarm of {n} random designs inside the paper's bounds "
              "(devices from each design's b by eqs 14 and 21, f0 = 30 N, A10, the "
              "simulator's friction law), best of 3; beside one exact linear RMS per design "
              "(`rms_batch`, the same swarm) and the simulator (600 s per design, measured on "
              "4 of the designs in one batch):", ""]
    ratios, rows = {}, []
    for name in LAYOUTS_BENCHED:
        net, P, R = designs(name, n)
        lin = partial(linearise_batch, v, net, P, R, spec, road, u, veps=DEFAULT_VEPS, tol=1e-6)
        tl, lb = timeit(lin, 3)[1], lin()
        ds = Suspension.batch(net, P, R)
        te = timeit(partial(rms_batch, v, ds, road, u), 3)[1]
        cases = [Case(Scenario(road, u), ds[i], fluid_for(ds[i], "geometry", 30.0),
                      label=f"{name}[{i}]") for i in range(4)]
        ts = clock(partial(simulate, cases, 600.0, dt=default_dt(cases), store=()))[0] / 4
        ratios[name] = tl / te
        rows.append([name, f"{us(tl, n):.0f}", f"{lb.iterations.mean():.1f}", f"{us(te, n):.0f}",
                     f"{tl / te:.1f}x", f"{ts:.2f}"])
    worst = max(ratios, key=ratios.get)
    lines += [*md_table(["layout", "linearised (µs/design)", "mean iterations",
                         "exact linear RMS (µs/design)", "ratio", "simulator, 600 s (s/design)"],
                        rows),
              "", f"Target ≤ {BATCH_TARGET_X:g}x the exact linear RMS: "
              + ("met for every layout" if max(ratios.values()) <= BATCH_TARGET_X else
                 f"missed for {', '.join(k for k, r in ratios.items() if r > BATCH_TARGET_X)}")
              + f" (largest {ratios[worst]:.1f}x, {worst}): each design costs its node model "
              "once and one Lyapunov solve per fixed-point iteration.", ""]


def _pso_section(lines: list[str]) -> None:
    rows, worst = [], 0.0
    for name in LAYOUTS_BENCHED:
        tp, res = clock(partial(optimize, name, model=LinearisedFluid(FluidFromB("geometry", 30.0)),
                                options=PSOOptions(40, 200), seed=0, restarts=1, max_restarts=1,
                                progress=False))
        worst = max(worst, tp)
        case = Case(Scenario(Road.iso("A"), 10.0), name, fluid_for(name, "geometry", 30.0))
        t100 = clock(partial(simulate, [case], 100.0, dt=default_dt([case]), store=()))[0]
        rows.append([name, f"{tp:.1f} s", f"{res.result.f:.4f}", f"{res.result.evaluations:,}",
                     f"{t100:.2f} s", f"{t100 * res.result.evaluations / 3600:.0f} h"])
    lines += ["### Fluid-aware PSO", "",
              "`optimize(layout, model=LinearisedFluid(...))` (what `halfcar optimize --fluid "
              "geometry` runs, one run), 40 particles "
              "× 200 iterations on A10, beside one fitness evaluation by simulation (100 s of "
              "road, one design, the converged step) and the same number of evaluations by "
              "simulation (extrapolated):", "",
              *md_table(["layout", "fluid-aware PSO", "J (linearised)", "evaluations",
                         "one simulated evaluation (100 s)", "all evaluations by simulation"],
                        rows),
              "", f"Target ≤ {PSO_TARGET_S:g} s per layout: "
              + ("met" if worst <= PSO_TARGET_S else "missed") + f" (slowest {worst:.1f} s).",
              ""]


def bench_fluid(lines: list[str]) -> None:
    """Append the fluid-inerter benchmarks (markdown) to ``lines``."""
    lines += ["## The fluid inerter in the fast loop (issue 10)", ""]
    _check_section(lines)
    _batch_section(lines)
    _pso_section(lines)


if __name__ == "__main__":  # pragma: no cover
    out: list[str] = []
    bench_fluid(out)
    print("\n".join(out))
