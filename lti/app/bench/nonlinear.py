"""Benchmarks of the nonlinear simulator for ``make bench`` (see :mod:`lti.app.bench`)."""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from lti.paper import ROAD_CASES
from lti.road import Road, generate_profile
from lti.scenario import Scenario
from nonlinear.fluid_inerter import fluid_for
from nonlinear.simulator import (
    DEFAULT_DT,
    DEFAULT_VEPS,
    Case,
    discretise,
    nonlinear_force,
    simulate,
)

__all__ = ["bench_nonlinear", "paper_cases"]


def paper_cases() -> list:
    """The 12 (N) cases: S1, S2, S3b with Table 4 devices on A10, A20, C10, C20."""
    return [Case(Scenario(Road.iso(grade), u), name, fluid_for(name, "table4"),
                 label=f"{name}(N) {case}")
            for case, (grade, u) in ROAD_CASES.items() for name in ("S1", "S2", "S3b")]


def bench_nonlinear(lines):
    cases = paper_cases()
    t = time.perf_counter()
    simulate(cases, 600.0, dt=DEFAULT_DT, store=(0, 1))
    t_all = time.perf_counter() - t

    # the obvious alternative: solve_ivp on one case, road interpolated from exact samples
    c = cases[0]
    d = discretise(c, DEFAULT_DT)
    m = d.model
    n0 = m.n_states
    T = 20.0
    tau = c.road.delay(c.vehicle.wheelbase, c.speed)
    lag = int(round(tau / DEFAULT_DT))
    z = generate_profile(c.road, c.speed, DEFAULT_DT, int(T / DEFAULT_DT) + lag + 2, seed=1)
    tg = (np.arange(z.size) - lag) * DEFAULT_DT

    def rhs(t, x):
        zf = np.interp(t, tg, z)
        zr = np.interp(t - tau, tg, z)
        v = m.Cv @ x
        F = nonlinear_force(v, d.c1, d.f0, DEFAULT_VEPS)
        return m.A @ x + m.E @ np.array([zf, zr]) + m.Bf @ F

    res = {}
    for method, kw in (("RK45", dict(max_step=DEFAULT_DT)), ("LSODA", dict(max_step=DEFAULT_DT))):
        t = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T), np.zeros(n0), method=method, rtol=1e-6, atol=1e-9, **kw)
        res[method] = (time.perf_counter() - t, sol.nfev)
    lines += ["## Nonlinear simulation (issue 4)", "",
              f"All 12 cases (S1(N), S2(N), S3(N) read as `b - (k2 | c)`, on A10, A20, C10, "
              f"C20; Table 4 fluid parameters, f0 = 30 N), 600 s each plus 20 s burn-in at "
              f"the converged step {DEFAULT_DT * 1e3:g} ms (ETD2RK, one batch): "
              f"**{t_all:.1f} s in total**.", "",
              "The obvious alternative, `scipy.integrate.solve_ivp` on one case (S1(N), A10) "
              f"with the road interpolated from exact 2 ms samples, timed over {T:g} s and "
              "scaled to 600 s:", "",
              "| method | wall time for 600 s, one case | RHS evaluations per simulated s |",
              "|---|---|---|"]
    for method, (secs, nfev) in res.items():
        lines.append(f"| `solve_ivp` {method} (rtol 1e-6, max_step 2 ms) | "
                     f"{secs * 600 / T:.0f} s | {nfev / T:.0f} |")
    lines += [f"| ours, per case within the 12-case batch | {t_all / 12:.1f} s | "
              f"{2 / DEFAULT_DT:.0f} (two force evaluations per step) |", ""]
