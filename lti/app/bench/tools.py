"""Timing helpers shared by every ``make bench`` section, and its random swarms."""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from functools import partial

import numpy as np

from lti.model import build_model
from lti.norm import augment
from lti.presets import LAYOUTS
from lti.problem import default_bounds

from ..reports.markdown import md_table

__all__ = ["timeit", "interleaved", "wall", "clock", "designs", "missed", "us", "md_table",
           "HALFCAR", "system_norm_rms"]

#: The command line of ``halfcar`` in a fresh interpreter (start-up included).
HALFCAR = [sys.executable, "-m", "lti.app.cli"]


def clock(fn) -> tuple[float, object]:
    """(wall time in s, result) of one call of ``fn``, without a warm-up call."""
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def timeit(fn, repeats: int = 7, number: int = 1) -> tuple[float, float]:
    """(median, min) wall time of ``number`` calls of ``fn``, in seconds per call.

    One untimed call first warms caches and lazy imports.
    """
    fn()
    ts = [clock(lambda: [fn() for _ in range(number)])[0] / number for _ in range(repeats)]
    return statistics.median(ts), min(ts)


def interleaved(fa, fb, rounds: int = 31) -> tuple[float, float]:
    """(median of ``fa``, median of ``fb``) wall time per call, in seconds, the two timed in
    alternation so that a passing disturbance of the machine falls on both alike.

    One untimed call of each first warms caches and lazy imports.
    """
    fa(), fb()
    ta, tb = zip(*((clock(fa)[0], clock(fb)[0]) for _ in range(rounds)))
    return statistics.median(ta), statistics.median(tb)


def wall(argv, repeats: int = 7) -> float:
    """Median wall time of running ``argv`` as a fresh process, s."""
    run = partial(subprocess.run, argv, check=True, capture_output=True)
    return statistics.median(clock(run)[0] for _ in range(repeats))


def designs(net, n: int, seed: int = 0) -> tuple:
    """(network, front values (n, p), rear values (n, p)): ``n`` random designs inside the
    paper's bounds of ``net`` (a layout name or a network), front then rear from one seed."""
    net = LAYOUTS[net].network if isinstance(net, str) else net
    lo, hi = default_bounds(net)
    rng = np.random.default_rng(seed)
    return net, *(lo + (hi - lo) * rng.random((n, lo.size)) for _ in range(2))


def system_norm_rms(v, net, p, q, road, u) -> None:
    """The obvious alternative to the batched RMS: python-control ``ss`` and
    ``system_norm(p=2)`` per output of the first 8 designs ``p``, ``q`` (independent inputs:
    it cannot represent the delay)."""
    import control  # lazy: only the timed alternatives need python-control

    m = build_model(v, net, p[:8], net, q[:8])
    A, B1, B2, C, _ = augment(m, road, u, v.wheelbase)
    B = np.column_stack([B1, B2])
    for k in range(8):
        for i in range(6):
            control.system_norm(control.ss(A[k], B, C[k, i : i + 1], 0), p=2)


def us(seconds: float, n: int = 1) -> float:
    """``seconds`` for ``n`` designs in microseconds per design."""
    return seconds / n * 1e6


def missed(ok: bool) -> str:
    """`` (missed)`` after a figure that misses its target, else nothing."""
    return "" if ok else " (missed)"
