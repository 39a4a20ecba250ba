"""Benchmarks of the nonlinear simulator for ``make bench`` (see :mod:`lti.app.bench`)."""

from __future__ import annotations

from functools import partial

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

from .tools import clock, md_table

__all__ = ["bench_nonlinear", "paper_cases"]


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
