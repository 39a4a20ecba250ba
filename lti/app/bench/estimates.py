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
from contextlib import contextmanager, nullcontext
from functools import partial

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
from .tools import clock, md_table, missed

__all__ = ["bench_estimates", "JOBS", "TARGET", "busy_core", "estimate_and_actual"]

#: Largest acceptable factor between estimate and actual wall time, either way.
TARGET = 1.5
#: Seconds the busy loop runs before a loaded measurement starts.
LOAD_WARM_UP = 2.0
#: Pause before each quiet run, s.
SETTLE = 2.0
#: Workers of the pool runs (``catalogue`` and ``pareto``): one per core.
WORKERS = os.cpu_count() or 1
#: PSO of the ``optimize`` run: a large swarm, so that the run lasts several seconds.
OPTIMIZE_OPTIONS, OPTIMIZE_RESTARTS = PSOOptions(200, 400), 2


def _pooled(run: Callable) -> Callable:
    """A job: ``run(executor=, workers=, on_estimate=)`` on the local pool of every core."""
    def job(on_estimate):
        with local_executor(WORKERS) as ex:
            run(executor=ex, workers=WORKERS, on_estimate=on_estimate)
    return job


def _catalogue(*limits) -> Callable:
    return _pooled(lambda **kw: catalogue(enumerate_networks(*limits), options=PSOOptions(), **kw))


#: (command, what is run, job(on_estimate=)) of every row of the table.
JOBS = (
    ("catalogue", "1 spring, 1 damper, 1 inerter, <= 3 elements; 40 x 200 PSO, 3 runs",
     _catalogue(1, 1, 1, 3)),
    ("catalogue", "the default catalogue (<= 2 of each kind, <= 5 elements)",
     _catalogue(2, 2, 2, 5)),
    ("pareto", "S3b, body_acc against tire_load_max, 12 levels, 40 x 200",
     _pooled(partial(pareto, {"S3b": "S3b"}, ("body_acc", "tire_load_max"),
                     options=PSOOptions()))),
    ("design-inerter", "S1, 40 x 200, 2 restarts",
     partial(design_inerter, "S1", options=PSOOptions(40, 200), restarts=2, progress=False)),
    ("optimize", f"S3b, {OPTIMIZE_OPTIONS.particles} x {OPTIMIZE_OPTIONS.iterations}, "
                 f"{OPTIMIZE_RESTARTS} restarts",
     partial(optimize, "S3b", options=OPTIMIZE_OPTIONS, restarts=OPTIMIZE_RESTARTS,
             max_restarts=OPTIMIZE_RESTARTS, progress=False)),
    ("simulate", "12 cases S1/S2/S3b(N) x 4 roads, Table 4 devices, 600 s",
     lambda on_estimate: simulate(paper_cases(), 600.0, store=(), on_estimate=on_estimate)),
)


def estimate_and_actual(job: Callable) -> tuple[float, float, float, float]:
    """(estimated s, actual s, 1-minute load average before, busy cores before) of one
    run of ``job`` (its last wall-time estimate: a simulation also reports its step count)."""
    got: list[Estimate] = []
    load, busy = os.getloadavg()[0], busy_cores()
    actual = clock(partial(job, on_estimate=got.append))[0]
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


def _held(r: float) -> bool:
    return 1 / TARGET <= r <= TARGET


def bench_estimates(lines: list[str], jobs=JOBS) -> None:
    """Append the estimate-against-actual table (markdown) to ``lines``."""
    rows, ratios = [], []
    for command, what, job in jobs:
        time.sleep(SETTLE)  # the previous run's pool and busy loop gone: quiet means quiet
        rows.append([f"`{command}`", what])
        for loaded in (False, True):
            how = "other core loaded" if loaded else "quiet"
            with busy_core() if loaded else nullcontext(), stage(f"bench: {command}, {how}"):
                est, actual, load, busy = estimate_and_actual(job)
            r = actual / est
            ratios.append(r)
            rows[-1] += [f"{est:.1f}", f"{actual:.1f}", f"{r:.2f}{missed(_held(r))}",
                         f"{load:.2f} / {busy:.2f}"]
    lines += ["## Time estimates against actual wall times (issue 20)", "",
              "Each run's own estimate, made before it starts from a short measurement on "
              "the spot, against the wall time of the whole call; `catalogue` and `pareto` "
              f"on the local pool of {WORKERS} workers (start-up included), as the "
              "command line runs them. *Loaded*: a busy loop holds one core (started "
              f"{LOAD_WARM_UP:g} s before the run). Load: the 1-minute load average and the "
              f"cores other processes kept busy (idle time over {BUSY_INTERVAL:g} s) before "
              "the run. The pool runs' estimates give the pool's workers a fair share of "
              "the cores beside the busy ones, `w min(1, n / (w + b))`, and the networks "
              f"longest first (lti.budget). Target: within a factor {TARGET:g}.", "",
              *md_table(["command", "run", "quiet: estimate (s)", "actual (s)",
                         "actual / estimate", "load / busy", "loaded: estimate (s)",
                         "actual (s)", "actual / estimate", "load / busy"], rows), "",
              f"{sum(map(_held, ratios))} of {len(ratios)} runs are within the target with the "
              "library's estimates.", ""]
