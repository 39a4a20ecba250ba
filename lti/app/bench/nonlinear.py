"""Benchmarks of the nonlinear simulator for ``make bench`` (see :mod:`lti.app.bench`).

:func:`bench_nonlinear`: the paper's 12 nonlinear cases in one batch against
``scipy.integrate.solve_ivp``.  :func:`bench_fluid`, the fluid inerter in the fast loop
(issue 10), appends a markdown section: one linearised ``check`` (wall time of a fresh
process, start-up included), the batched linearisation per design against one exact linear
RMS per design, and a fluid-aware PSO of one layout, each beside the simulator on the same
cases.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from scipy.integrate import solve_ivp

from lti.norm import rms_batch
from lti.paper import ROAD_CASES
from lti.road import Road, generate_profile
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions, optimize
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import fluid_for
from nonlinear.fluid_tuning import LinearisedFluid
from nonlinear.linearise import FluidFromB, linearise_batch
from nonlinear.simulator import DEFAULT_DT, DEFAULT_VEPS, Case, default_dt, simulate
from nonlinear.simulator.integrator import discretise, nonlinear_force

from .tools import HALFCAR, clock, designs, md_table, timeit, us, wall

__all__ = ["bench_nonlinear", "bench_fluid", "paper_cases"]


def paper_cases() -> list:
    """The 12 (N) cases: S1, S2, S3b with Table 4 devices on A10, A20, C10, C20."""
    return [Case(Scenario(Road.iso(grade), u), name, fluid_for(name, "table4"),
                 label=f"{name}(N) {case}")
            for case, (grade, u) in ROAD_CASES.items() for name in ("S1", "S2", "S3b")]


def bench_nonlinear(lines):
    cases = paper_cases()
    t_all = clock(partial(simulate, cases, 600.0, dt=DEFAULT_DT, store=(0, 1)))[0]

    # the obvious alternative: solve_ivp on one case, road interpolated from exact samples
    c, T = cases[0], 20.0
    d = discretise(c, DEFAULT_DT)
    m = d.model
    tau = c.road.delay(c.vehicle.wheelbase, c.speed)
    lag = int(round(tau / DEFAULT_DT))
    z = generate_profile(c.road, c.speed, DEFAULT_DT, int(T / DEFAULT_DT) + lag + 2, seed=1)
    tg = (np.arange(z.size) - lag) * DEFAULT_DT

    def rhs(t, x):
        F = nonlinear_force(m.Cv @ x, d.c1, d.f0, DEFAULT_VEPS)
        return m.A @ x + m.E @ np.array([np.interp(t, tg, z), np.interp(t - tau, tg, z)]) + m.Bf @ F

    rows = []
    for method in ("RK45", "LSODA"):
        secs, sol = clock(partial(solve_ivp, rhs, (0.0, T), np.zeros(m.n_states), method=method,
                                  rtol=1e-6, atol=1e-9, max_step=DEFAULT_DT))
        rows.append([f"`solve_ivp` {method} (rtol 1e-6, max_step 2 ms)", f"{secs * 600 / T:.0f} s",
                     f"{sol.nfev / T:.0f}"])
    rows.append(["ours, per case within the 12-case batch", f"{t_all / 12:.1f} s",
                 f"{2 / DEFAULT_DT:.0f} (two force evaluations per step)"])
    lines += ["## Nonlinear simulation (issue 4)", "",
              f"All 12 cases (S1(N), S2(N), S3(N) read as `b - (k2 | c)`, on A10, A20, C10, "
              f"C20; Table 4 fluid parameters, f0 = 30 N), 600 s each plus 20 s burn-in at "
              f"the converged step {DEFAULT_DT * 1e3:g} ms (ETD2RK, one batch): "
              f"**{t_all:.1f} s in total**.", "",
              "The obvious alternative, `scipy.integrate.solve_ivp` on one case (S1(N), A10) "
              f"with the road interpolated from exact 2 ms samples, timed over {T:g} s and "
              "scaled to 600 s:", "",
              *md_table(["method", "wall time for 600 s, one case",
                         "RHS evaluations per simulated s"], rows), ""]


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
              *md_table(["command", "wall time"], [
                  ["`check --layout S1` (exact, ideal inerters)", f"{t_plain:.2f} s"],
                  ["`check --layout S1 --fluid table4` (linearised)", f"{t_fluid:.2f} s"],
                  ["`simulate --layout S1 --fluid table4 --duration 600` (the simulator, 1 run)",
                   f"{t_sim:.1f} s"]]), "",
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
    header = ("layout | linearised (µs/design) | mean iterations | exact linear RMS (µs/design) "
              "| ratio | simulator, 600 s (s/design)")
    lines += [*md_table(header.split(" | "), rows),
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
              "geometry` runs, one run), 40 particles × 200 iterations on A10, beside one "
              "fitness evaluation by simulation (100 s of road, one design, the converged step) "
              "and the same number of evaluations by simulation (extrapolated):", "",
              *md_table(("layout | fluid-aware PSO | J (linearised) | evaluations | one simulated "
                         "evaluation (100 s) | all evaluations by simulation").split(" | "), rows),
              "", f"Target ≤ {PSO_TARGET_S:g} s per layout: "
              + ("met" if worst <= PSO_TARGET_S else "missed") + f" (slowest {worst:.1f} s).",
              ""]


def bench_fluid(lines: list[str]) -> None:
    """Append the fluid-inerter benchmarks (markdown) to ``lines``."""
    lines += ["## The fluid inerter in the fast loop (issue 10)", ""]
    for section in (_check_section, _batch_section, _pso_section):
        section(lines)

