"""Benchmarks of issues 8-9 for ``make bench``: start-up, comfort, sweeps, large networks.

Each figure is measured beside the obvious alternative in the same run.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np
from scipy.integrate import quad

from lti.comfort import weighted_rms_batch
from lti.network import Network, Strut
from lti.norm import rms, rms_batch
from lti.road import Road
from lti.scenario import Scenario
from lti.spectrum import frequency_response
from lti.suspension import Suspension
from lti.sweep import sweep
from lti.vehicle import HalfCar
from lti.weighting import weighting_response

from .tools import HALFCAR, clock, md_table, wall

__all__ = ["bench_cli", "bench_comfort", "bench_large_networks"]


def bench_cli(lines: list[str]) -> None:
    """Wall time of whole commands, start-up included (targets of issue 9)."""
    t_py = wall(HALFCAR + ["--version"])
    t_check = wall(HALFCAR + ["check", "--layout", "S1", "--point", "0.5"])
    t_sweep = wall(HALFCAR + ["sweep", "--layout", "S1", "--roads", "A,B,C", "--speeds", "5:40:5"])
    loop = ["check", "--layout", "S1", "--road", "B", "--speed", "20"]
    t_one = wall(HALFCAR + loop, 3)
    lines += ["## Command wall times, start-up included (issue 9)", "",
              "Median of 7 runs of `python -m lti.app.cli` in a fresh process.", "",
              "| command | wall time | target |", "|---|---|---|",
              f"| `halfcar --version` (interpreter + numpy start-up only) | {t_py:.3f} s | |",
              f"| `halfcar check --layout S1 --point 0.5` (6 outputs + 3 weighted, S0 "
              f"baseline) | {t_check:.3f} s | < 0.3 s |",
              f"| `halfcar sweep --roads A,B,C --speeds 5:40:5` (24 cases, one batched solve) "
              f"| {t_sweep:.3f} s | < 0.5 s |",
              f"| the obvious alternative: 24 separate `halfcar check` runs | "
              f"{24 * t_one:.2f} s (24 x {t_one:.3f} s) | |", ""]


def _integrated(v, design, road, u):
    """The weighted variance by adaptive quadrature of |W H|^2 S (scipy.integrate.quad)."""
    tau = v.wheelbase / u
    alpha, sigma = road.pole(u), road.gain(u)

    def integrand(w, row):
        H = frequency_response(v, design, np.array([w]))[0]
        f = w / (2 * math.pi)
        W = weighting_response("Wk" if row == 0 else "We", np.array([f]))[0]
        h = H[row, 0] + H[row, 1] * np.exp(-1j * w * tau)
        return abs(W * h) ** 2 * sigma**2 / (2 * math.pi * (w**2 + alpha**2))

    bands = ((0, 1), (1, 10), (10, 100), (100, 1000), (1000, np.inf))
    return np.array([math.sqrt(2 * sum(quad(integrand, lo, hi, args=(row,), limit=400, epsabs=0,
                                            epsrel=1e-10)[0] for lo, hi in bands))
                     for row in (0, 1)])


def bench_comfort(lines: list[str]) -> None:
    """Weighted RMS by H2 against numerical integration over frequency (issue 9)."""
    v, road, u = HalfCar(), Road.iso("A"), 10.0
    rows = []
    for name in ("S0", "S1", "S3b"):
        design = Suspension(name)
        t_h2, h2 = clock(lambda d=design: [weighted_rms_batch(v, d, road, u) for _ in range(20)])
        t_h2, h2 = t_h2 / 20, h2[-1][0, 6:8]
        t_q, ref = clock(partial(_integrated, v, design, road, u))
        err = float(np.max(np.abs(h2 / ref - 1)))
        rows.append([name, f"{t_h2 * 1e3:.2f} ms", f"{t_q:.2f} s", f"{t_q / t_h2:.0f}x",
                     f"{err:.1e}"])
    lines += ["## ISO 2631-1 weighted RMS: exact H2 against integration (issue 9)", "",
              "body_acc_wk and pitch_acc_we of one design on A10: the filters appended to the "
              "model and one Lyapunov solve, against `scipy.integrate.quad` of "
              "|W(jw) (H_f + H_r e^{-jw tau})|^2 S(w) (rel. tolerance 1e-10) over frequency.",
              "", *md_table(["layout", "H2 (all 8 outputs)", "quad (2 outputs)", "speed-up",
                             "max relative difference"], rows), ""]
    s1, grid = Suspension("S1"), ([Road.iso(g) for g in "ABC"], [5.0 * i for i in range(1, 9)])
    t_sw = clock(lambda: [sweep(s1, Scenario.grid(*grid, vehicle=v)) for _ in range(10)])[0]
    t_loop = clock(lambda: [rms(v, s1, r, u) for _ in range(3) for r in grid[0]
                            for u in grid[1]])[0]
    lines += [f"A sweep of 8 speeds x 3 roads in-process: {t_sw / 10 * 1e3:.1f} ms as one "
              f"batched solve, against {t_loop / 3 * 1e3:.1f} ms for 24 calls of `rms`.", ""]


def bench_large_networks(lines: list[str]) -> None:
    """The node-level route for networks of many elements (issue 8)."""
    import control  # lazy: only this section needs python-control

    from lti.nodal import nodal_model  # lazy: only this section needs it

    v, road, u = HalfCar(), Road.iso("A"), 10.0
    rows = []
    for n_br in (4, 8, 12):
        br = range(1, n_br + 1)
        net = Network("k | c | " + " | ".join(f"(b{i} - c{i})" for i in br))
        s = Strut(net, {"k": 2e4, "c": 1500.0, **{f"b{i}": 1 + 0.37 * i for i in br},
                        **{f"c{i}": 10 * (1 + 0.21 * i) for i in br}})
        P = np.vstack([s.vector] * 16)
        t_ours, _ = clock(lambda n=net, P=P: rms_batch(v, Suspension.batch(n, P, P), road, u))
        m = nodal_model(v, s, s)
        sysd = control.ss(m.A, m.E, m.C, m.D)
        # one output, independent inputs, no road
        t_ctrl, _ = clock(lambda s=sysd: control.system_norm(s[0, 0], p=2))
        rows.append([len(net.names), m.n_states, f"{t_ours / 16 * 1e3:.2f} ms",
                     f"{6 * t_ctrl * 1e3:.1f} ms"])
    lines += ["## Large networks (issue 8)", "",
              "Networks `k | c | (b1 - c1) | ... | (bN - cN)` (remainder order > 4) take the "
              "node-level route: one exact RMS per design (16 designs in a batch), against "
              "python-control `system_norm` on the same node-level model, 6 outputs (no road "
              "filter, no delay: an easier problem).", "",
              *md_table(["elements per strut", "states", "ours per design",
                         "`system_norm` x 6"], rows), ""]
