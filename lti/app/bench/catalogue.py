"""Benchmarks of the catalogue search (for ``make bench``): :func:`bench_catalogue`.

* the default catalogue (<= 2 springs, dampers and inerters, <= 5 elements) searched with
  the default PSO on 1 worker (in-process) and on 2 worker processes: wall time, networks
  per minute, the scaling, and whether both give the same ranking;
* per-design exact RMS of the catalogue's largest networks, batched (``rms_batch``, 64
  designs) against python-control ``ss`` + ``system_norm`` per output per design (the
  obvious alternative, timed on the easier independent-input problem it can represent).
"""

from __future__ import annotations

import os
from functools import partial

from lti.catalogue import enumerate_networks
from lti.model import build_model
from lti.norm import rms_batch
from lti.road import Road
from lti.search import catalogue, estimate
from lti.suspension import Suspension
from lti.swarm import PSOOptions
from lti.vehicle import HalfCar

from ..reports.markdown import code
from .tools import designs, system_norm_rms, timeit

__all__ = ["bench_catalogue", "bench_search", "bench_large_rms"]


def bench_search(lines: list[str], workers=(1, 2)) -> None:
    """The default catalogue on each worker count (one full search each)."""
    cat, opts, load, results = enumerate_networks(), PSOOptions(), {}, {}
    for w in workers:
        load[w] = os.getloadavg()[0]
        results[w] = catalogue(cat, options=opts, workers=w)
    times = {w: res.seconds for w, res in results.items()}  # each call's wall time
    busy = {w: sum(r.seconds for r in res.rows) for w, res in results.items()}
    same = len({tuple((r.network, r.J) for r in res.rows) for res in results.values()}) == 1
    n, first, last = len(cat), workers[0], workers[-1]
    unit = {w: busy[w] / n for w in workers}
    runs = sum(len(r.restarts) for r in results[last].rows)
    lines += ["## Catalogue search (issue 11)", "",
              f"The default catalogue ({n} networks: <= 2 springs, 2 dampers, 2 inerters, <= 5 "
              f"elements), each tuned by {opts.particles} x {opts.iterations} PSO with 3 runs "
              f"(more, up to 6, while no two agree within 0.1 %), on this machine "
              f"({os.cpu_count()} cores). 1 worker runs in-process; more are a local process "
              "pool. Target: <= 10 minutes.", "",
              "| workers | wall time (s) | networks per minute | s per network | speed-up | "
              "estimate before starting (s) | mean time of one network on its worker (s) | "
              "pool efficiency | load average before |", "|---|---|---|---|---|---|---|---|---|",
              *[f"| {w} | {t:.1f} | {n / t * 60:.1f} | {t / n:.2f} | {times[first] / t:.2f}x | "
                f"{estimate(cat, options=opts, restarts=3, workers=w).value:.0f} | "
                f"{unit[w]:.2f} | {busy[w] / (w * t):.0%} | {load[w]:.2f} |"
                for w, t in times.items()],
              "", f"{runs} PSO runs in all ({busy[last] / runs:.2f} s of one core each on "
              f"average); the rankings of all worker counts are "
              f"{'identical' if same else 'DIFFERENT'} (seeds per network). Target of 10 "
              "minutes: " + ("met" if min(times.values()) <= 600 else "missed") + ".",
              "", "Reading the scaling: *pool efficiency* is the workers' busy time over "
              "workers x wall time (how well the pool keeps them fed: the units are "
              "independent, so it is near 100 %). The *mean time of one network* should not "
              "change with the worker count; when it grows, the cores were shared with "
              "other work on the machine (see the load average), and the speed-up "
              f"measures that, not the pool: here it grew {unit[last] / unit[first]:.2f}x"
              f" from {first} to {last} workers, so the speed-up on free cores would "
              f"be about {times[first] / times[last] * unit[last] / unit[first]:.2f}x.", ""]


def bench_large_rms(lines: list[str], count: int = 3) -> None:
    """Batched exact RMS of the largest catalogue networks against ss + system_norm."""
    v, road, u = HalfCar(), Road.iso("A"), 10.0
    largest = sorted(((build_model(v, net, p, net, q).n_states, net)
                      for net in enumerate_networks() for _, p, q in [designs(net, 1)]),
                     key=lambda x: (-x[0], x[1].expression))[:count]
    lines += ["### Exact RMS of the catalogue's largest networks", "",
              "Per-design time of the six RMS values (64 random designs inside the bounds, "
              "exact wheelbase delay) against python-control `ss` + `system_norm(p=2)` per "
              "output per design (8 designs, independent inputs: it cannot represent the "
              "delay).", "",
              "| network | states (with the 2 road filters) | batched (µs/design) | `ss` + "
              "`system_norm` (µs/design) | speed-up |", "|---|---|---|---|---|"]
    for n_states, net in largest:
        _, p, q = designs(net, 64, 1)
        batch = Suspension.batch(net, p, q)
        tb = timeit(lambda d=batch: rms_batch(v, d, road, u), 7)[0]
        to = timeit(partial(system_norm_rms, v, net, p, q, road, u), 3)[0]
        lines.append(f"| {code(net.expression)} | {n_states + 2} | {tb / 64 * 1e6:.1f} | "
                     f"{to / 8 * 1e6:.0f} | {to / 8 / (tb / 64):.0f}x |")
    lines.append("")


def bench_catalogue(lines: list[str]) -> None:
    """Append the catalogue benchmarks (markdown) to ``lines``."""
    bench_search(lines)
    bench_large_rms(lines)


if __name__ == "__main__":  # pragma: no cover
    out: list[str] = []
    bench_catalogue(out)
    print("\n".join(out))
