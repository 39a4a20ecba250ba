"""``make bench``: benchmarks, each measured beside the obvious alternative -> reports/bench.md.

Every figure is the median of several repeats on this machine (``os.cpu_count()`` cores);
the obvious alternative is timed in the same run.  ``--only a,b`` runs those sections and
replaces only their parts of an existing file (each part starts at its ``## `` heading);
the sections of :data:`LONG` run only when named so.
"""

from __future__ import annotations

import argparse
import collections
import os
import platform
import sys
import warnings
from functools import partial
from pathlib import Path

import control
import numpy as np

from lti.model import build_model
from lti.norm import rms_batch
from lti.presets import LAYOUTS
from lti.road import Road, generate_profile
from lti.suspension import Suspension
from lti.swarm import PSOOptions
from lti.vehicle import HalfCar

from ..reports.output import start, write_report
from ..reports.tables import Config, optimise_all
from . import catalogue, comfort, design, estimates, fullcar, limits, nonlinear
from .tools import designs, md_table, system_norm_rms, timeit, us

__all__ = ["main", "timeit", "merge_sections"]


def bench_rms(lines: list[str]) -> None:
    v, road, u = HalfCar(), Road.iso("A"), 10.0
    rows, best = [], {}
    for name in ("S0", "S1", "S2", "S3"):
        net, p, q = designs(name, 64)
        d = Suspension.batch(net, p, q)
        t1, t2 = (timeit(partial(rms_batch, v, d, road, u, threads=k), 9)[0] for k in (1, 2))
        to = timeit(partial(system_norm_rms, v, net, p, q, road, u), 3)[0]
        best[name] = us(min(t1, t2), 64)
        rows.append([name, build_model(v, net, p[:1], net, q[:1]).n_states + 2,
                     f"{us(t1, 64):.1f}", f"{us(t2, 64):.1f}", f"{us(to, 8):.0f}",
                     f"{to / 8 / (min(t1, t2) / 64):.0f}x"])
    lines += ["## Batched exact RMS (issue 2)", "",
              "Per-design time of all six RMS values with the exact wheelbase delay, for a swarm "
              "of 64 random designs inside the paper's bounds, against the obvious approach: "
              "python-control `ss` plus `system_norm(p=2)` per output per design (which cannot "
              "even represent the delay, so it is timed on the easier independent-input problem).",
              "", *md_table(["layout", "states (with the 2 road filters)",
                             "batched, 1 thread (µs/design)", "batched, 2 threads (µs/design)",
                             "`ss` + `system_norm` (µs/design)", "speed-up (best of ours)"], rows)]
    d = Suspension.batch(*designs("S3", 640))
    t1, t2 = (timeit(partial(rms_batch, v, d, road, u, threads=k), 5)[0] for k in (1, 2))
    lines += ["", f"A larger batch amortises the Python overhead and lets both cores work: S3 with "
              f"640 designs takes {us(t1, 640):.1f} µs/design on 1 thread and "
              f"{us(t2, 640):.1f} µs/design on 2 threads."]
    # where the time goes, S3
    net, p, q = designs("S3", 64)
    m = build_model(v, net, p, net, q)
    tb = timeit(partial(build_model, v, net, p, net, q), 9)[0]
    te = timeit(partial(np.linalg.eig, m.A), 9)[0]
    lines += ["", f"Where the time goes (S3, 64 designs, 1 thread): model assembly "
              f"{us(tb, 64):.1f} µs/design, LAPACK `geev` on the {m.n_states}-state vehicle "
              f"matrix alone {us(te, 64):.1f} µs/design; the rest is the elementwise "
              "Lyapunov solve in eigen-coordinates. Target 30 µs/design for a 64-design swarm: "
              + (", ".join(f"{k} {'met' if t <= 30 else 'missed'} ({t:.0f} µs)"
                           for k, t in best.items()))
              + "; where it is missed, `geev` alone takes most of the budget.", ""]


def bench_optimisation(lines: list[str]) -> None:
    cfg = Config()
    t_opt = timeit(lambda: optimise_all(cfg, PSOOptions(40, 200)), 3)[0]
    # the paper's way: one fitness evaluation by time simulation, 100 s at 1 kHz
    lay, v = LAYOUTS["S1"], cfg.vehicle
    m = build_model(v, lay.network, lay.front.vector, lay.network, lay.rear.vector)
    dt, n_steps = 1e-3, 100_000
    lag = int(round(v.wheelbase / 10.0 / dt))
    t = np.arange(n_steps) * dt
    zf = generate_profile(Road.iso("A"), 10.0, dt, t.size + lag, seed=1)
    t_sim = timeit(partial(control.forced_response, control.ss(m.A[0], m.E[0], m.C[0], m.D[0]),
                           t, np.vstack([zf[lag:], zf[:-lag]])), 3)[0]
    evals = 40 * 201
    lines += ["## Optimisation (issue 3)", "", *md_table(["task", "time"], [
        [f"full PSO of S1, S2, S3 and S3b, 40 particles x 200 iterations each ({evals:,} "
         "designs per layout, exact RMS)", f"{t_opt:.2f} s in total"],
        ["one fitness evaluation by time simulation as in the paper (`control.forced_response`, "
         f"{n_steps * dt:g} s at {1 / dt:g} Hz, one design)", f"{t_sim:.2f} s"],
        [f"the same 4 x {evals:,} evaluations by that time simulation (extrapolated)",
         f"{t_sim * 4 * evals / 3600:.1f} h"]]), ""]


SECTIONS = [bench_rms, bench_optimisation, comfort.bench_cli, comfort.bench_comfort,
            comfort.bench_large_networks, nonlinear.bench_nonlinear, nonlinear.bench_fluid,
            catalogue.bench_catalogue, design.bench_constraints, design.bench_profiles,
            design.bench_road_events, estimates.bench_estimates, limits.bench_limits,
            fullcar.bench_fullcar, fullcar.bench_fullcar_fluid]
#: Sections run only when ``--only`` names them (``make bench-six``: about 90 minutes).
LONG = [limits.bench_catalogue6, fullcar.bench_fullcar_catalogue]


def _parts(lines: list[str]) -> tuple[list[str], list[tuple[str, list[str]]]]:
    """(lines before the first ``## `` heading, [(heading, lines from it)])."""
    head, parts = [], []
    for ln in lines:
        if ln.startswith("## "):
            parts.append((ln, []))
        (parts[-1][1] if parts else head).append(ln)
    return head, parts


def merge_sections(old: list[str], new: list[str]) -> list[str]:
    """``old`` with every ``## `` part that ``new`` has replaced by ``new``'s (in place;
    parts ``old`` lacks are appended), and ``new``'s header."""
    out, new_parts = _parts(new)
    fresh = dict(new_parts)
    for heading, body in _parts(old)[1]:
        out += fresh.pop(heading, body)
    return out + sum(fresh.values(), [])


def main(argv=None) -> None:
    start()  # one BLAS thread: the same bytes on every run
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default="reports/bench.md")
    p.add_argument("--only", default="", help="comma-separated section names")
    args = p.parse_args(argv)
    sections = ([s for s in SECTIONS + LONG if s.__name__ in args.only.split(",")]
                if args.only else SECTIONS)
    lines = ["# Benchmarks", "",
             f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python "
             f"{platform.python_version()}, numpy {np.__version__}. Generated by `make bench`; "
             "medians of repeated runs.", ""]
    # the obvious alternatives warn (quad's IntegrationWarning, python-control's direct
    # feedthrough): counted and said in one line each, not printed per call
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for s in sections:
            s(lines)
    for (category, where), n in collections.Counter(
            (w.category.__name__, w.filename.rsplit("/", 1)[-1]) for w in caught).items():
        print(f"bench: {n} {category} from {where} (in the timed alternatives)",
              file=sys.stderr)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if args.only and out.exists():
        lines = merge_sections(out.read_text().splitlines(), lines)
    write_report(out, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
