"""Time estimates against actual wall times (for ``make bench``): :func:`bench_estimates`.

Every long run of the library estimates its wall time before it starts, from a short
measurement of its own work on the spot (:mod:`lti.budget`).  Here each is run as the
command line runs it -- ``catalogue`` and ``pareto`` on the default local pool of every
core, the pool's start-up included -- once on a quiet machine and once with the other
core loaded by a busy loop (``python -c 'while 1: pass'``, started and killed here).  The
estimate is the library's own, made just before the run; the actual is the wall time of
the whole call.  Target: actual / estimate within a factor :data:`TARGET`.

The pool runs' estimates use the fair-share model of :mod:`lti.budget`: the cores other
processes keep busy, ``b``, measured just before the run (:func:`lti.budget.busy_cores`),
and ``w`` CPU-bound workers on ``n`` cores each getting ``min(1, n / (w + b))`` of a core,
the networks taken longest first (:func:`lti.budget.makespan`).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from lti.budget import BUSY_INTERVAL, Estimate, busy_cores
from lti.catalogue import enumerate_networks
from lti.executor import local_executor
from lti.pareto import pareto
from lti.search import catalogue
from lti.swarm import PSOOptions, optimize
from nonlinear.device_geometry import design_inerter
from nonlinear.simulator import simulate

from ..progress import stage
from .nonlinear import paper_cases

__all__ = ["bench_estimates", "JOBS", "TARGET", "busy_core", "estimate_and_actual"]

#: Largest acceptable factor between estimate and actual wall time, either way.
TARGET = 1.5
#: Seconds the busy loop runs before a loaded measurement starts.
LOAD_WARM_UP = 2.0


def _pool_workers() -> int:
    return os.cpu_count() or 1


def _catalogue(limits: tuple) -> Callable:
    def job(on_estimate):
        cat = enumerate_networks(*limits)
        n = _pool_workers()
        with local_executor(n) as ex:
            catalogue(cat, options=PSOOptions(), executor=ex, workers=n,
                      on_estimate=on_estimate)
    return job


def _pareto(on_estimate) -> None:
    n = _pool_workers()
    with local_executor(n) as ex:
        pareto({"S3b": "S3b"}, ("body_acc", "tire_load_max"), options=PSOOptions(),
               executor=ex, workers=n, on_estimate=on_estimate)


def _design_inerter(on_estimate) -> None:
    design_inerter("S1", options=PSOOptions(40, 200), restarts=2, progress=False,
                   on_estimate=on_estimate)


#: PSO of the ``optimize`` run: a large swarm, so that the run lasts several seconds.
OPTIMIZE_OPTIONS, OPTIMIZE_RESTARTS = PSOOptions(200, 400), 2


def _optimize(on_estimate) -> None:
    optimize("S3b", options=OPTIMIZE_OPTIONS, restarts=OPTIMIZE_RESTARTS,
             max_restarts=OPTIMIZE_RESTARTS, progress=False, on_estimate=on_estimate)


def _simulate(on_estimate) -> None:
    simulate(paper_cases(), 600.0, store=(), on_estimate=on_estimate)


#: (command, what is run, job(on_estimate)) of every row of the table.
JOBS = (
    ("catalogue", "1 spring, 1 damper, 1 inerter, <= 3 elements; 40 x 200 PSO, 3 runs",
     _catalogue((1, 1, 1, 3))),
    ("catalogue", "the default catalogue (<= 2 of each kind, <= 5 elements)",
     _catalogue((2, 2, 2, 5))),
    ("pareto", "S3b, body_acc against tire_load_max, 12 levels, 40 x 200", _pareto),
    ("design-inerter", "S1, 40 x 200, 2 restarts", _design_inerter),
    ("optimize", f"S3b, {OPTIMIZE_OPTIONS.particles} x {OPTIMIZE_OPTIONS.iterations}, "
                 f"{OPTIMIZE_RESTARTS} restarts", _optimize),
    ("simulate", "12 cases S1/S2/S3b(N) x 4 roads, Table 4 devices, 600 s", _simulate),
)

#: Pause before each quiet run, s.
SETTLE = 2.0


def estimate_and_actual(job: Callable) -> tuple[float, float, float, float]:
    """(estimated s, actual s, 1-minute load average before, busy cores before) of one
    run of ``job`` (its last wall-time estimate: a simulation also reports its step count)."""
    got: list[Estimate] = []
    load, busy = os.getloadavg()[0], busy_cores()
    t = time.perf_counter()
    job(got.append)
    actual = time.perf_counter() - t
    return [e for e in got if e.unit == "s"][-1].value, actual, load, busy


@contextmanager
def busy_core() -> Iterator[subprocess.Popen]:
    """A busy-loop process on one core while the block runs (killed at its end)."""
    proc = subprocess.Popen([sys.executable, "-c", "while 1: pass"])
    try:
        time.sleep(LOAD_WARM_UP)
        yield proc
    finally:
        proc.kill()
        proc.wait()


def _ratio(r: float) -> str:
    return f"{r:.2f}{'' if 1 / TARGET <= r <= TARGET else ' (missed)'}"


def _cell(est: float, actual: float, load: float, busy: float) -> list[str]:
    return [f"{est:.1f}", f"{actual:.1f}", _ratio(actual / est), f"{load:.2f} / {busy:.2f}"]


def bench_estimates(lines: list[str], jobs=JOBS) -> None:
    """Append the estimate-against-actual table (markdown) to ``lines``."""
    rows, ratios = [], []
    for command, what, job in jobs:
        time.sleep(SETTLE)  # the previous run's pool and busy loop gone: quiet means quiet
        with stage(f"bench: {command}, quiet"):
            quiet = estimate_and_actual(job)
        with busy_core(), stage(f"bench: {command}, other core loaded"):
            loaded = estimate_and_actual(job)
        ratios += [quiet[1] / quiet[0], loaded[1] / loaded[0]]
        rows.append(f"| `{command}` | {what} | "
                    + " | ".join(_cell(*quiet) + _cell(*loaded)) + " |")
    held = sum(1 / TARGET <= r <= TARGET for r in ratios)
    lines += ["## Time estimates against actual wall times (issue 20)", "",
              "Each run's own estimate, made before it starts from a short measurement on "
              "the spot, against the wall time of the whole call; `catalogue` and `pareto` "
              f"on the local pool of {_pool_workers()} workers (start-up included), as the "
              "command line runs them. *Loaded*: a busy loop holds one core (started "
              f"{LOAD_WARM_UP:g} s before the run). Load: the 1-minute load average and the "
              f"cores other processes kept busy (idle time over {BUSY_INTERVAL:g} s) before "
              "the run. The pool runs' estimates give the pool's workers a fair share of "
              "the cores beside the busy ones, `w min(1, n / (w + b))`, and the networks "
              f"longest first (lti.budget). Target: within a factor {TARGET:g}.", "",
              "| command | run | quiet: estimate (s) | actual (s) | actual / estimate | "
              "load / busy | loaded: estimate (s) | actual (s) | actual / estimate | "
              "load / busy |",
              "|---|---|---|---|---|---|---|---|---|---|", *rows, "",
              f"{held} of {len(ratios)} runs are within the target with the library's "
              "estimates.", ""]


if __name__ == "__main__":  # pragma: no cover
    out: list[str] = []
    bench_estimates(out)
    print("\n".join(out))
