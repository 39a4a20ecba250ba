"""Limits of big requests, and time estimates measured on the spot.

Every long computation of the library (a PSO tuning, a catalogue search, a Pareto sweep,
a fluid-inerter design) estimates its wall time *before* it starts, from a short
measurement of its own real work on this machine under its current load (a few batched
design evaluations), never from a constant: :func:`measure` times a call, and the caller
multiplies by the number of such calls the run will make.  The estimate is an
:class:`Estimate`, reported to the caller's ``on_estimate`` callback before the long work
starts; the library never refuses a request for being long (or the machine for being
busy): the command line decides (``lti.app.policy``, against :data:`MAX_SECONDS`).

The limits live here and nowhere else.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from .errors import count_text

__all__ = ["MAX_SECONDS", "MAX_WORKERS", "MAX_PARTICLES", "Estimate",
           "measure", "available_cores", "busy_cores", "fair_share", "makespan",
           "pool_seconds", "BUSY_INTERVAL", "MEASURE_MIN", "MEASURE_WARM"]

#: Longest estimated run started without ``force`` (wall time), s.
MAX_SECONDS = 600.0
#: Most workers of a local process pool (a cluster executor has no such limit).
MAX_WORKERS = 64
#: Largest swarm evaluated in one batch (about 20 kB of working memory per design).
MAX_PARTICLES = 100_000
#: Shortest time a measurement runs for (repeats a cheap call until it does), s.
MEASURE_MIN = 0.1
#: Untimed warm-up of :func:`measure`, s.
MEASURE_WARM = 0.1
#: How long :func:`busy_cores` watches the CPU, s.
BUSY_INTERVAL = 0.1


@dataclass(frozen=True)
class Estimate:
    """A predicted cost and its limit.

    Attributes
    ----------
    what : str
        The request, e.g. ``"this optimisation"`` or ``"84 networks"``.
    value : float
        The predicted cost, in ``unit``.
    limit : float
        The largest cost started without ``force``.
    unit : str
        ``"s"`` for wall time (the default) or a count such as ``"structures"``.
    basis : str
        How it was obtained, e.g. ``"measured 2.1 ms per swarm of 40 designs"``.
    workers : int
        Workers the wall time assumes.
    verb : str
        How the message reads: ``what`` would *take* (time) or *generate* (a count) it.
    """

    what: str
    value: float
    limit: float = MAX_SECONDS
    unit: str = "s"
    basis: str = ""
    workers: int = 1
    verb: str = "take"

    @property
    def exceeded(self) -> bool:
        """Whether the estimate is beyond the limit."""
        return not self.value <= self.limit

    def describe(self) -> str:
        """The estimate as one phrase, e.g. ``about 123 s on 2 worker(s) (measured ...)``.

        Returns
        -------
        str
            The amount (with the workers for a wall time) and its basis.

        Examples
        --------
        >>> from lti.budget import Estimate
        >>> Estimate("this run", 123.4, workers=2).describe()
        'about 123 s on 2 worker(s)'
        """
        amount = (f"about {count_text(self.value)} s" if self.unit == "s"
                  else f"{count_text(self.value)} {self.unit}")
        where = f" on {self.workers} worker(s)" if self.unit == "s" else ""
        return amount + where + (f" ({self.basis})" if self.basis else "")


def measure(call: Callable[[], object], min_seconds: float = MEASURE_MIN,
            repeats: int = 50) -> float:
    """Wall time of one ``call()`` on this machine now, s.

    The call is made, untimed, until :data:`MEASURE_WARM` seconds have passed (at least
    once: imports, caches, and a processor that has been idle runs its first tenth of a
    second about 1.4x slower on this project's machine, which made estimates high), then
    repeated until ``min_seconds`` have passed (at most ``repeats`` times); the median of
    the timed calls is returned, so one slow call (a page fault, a scheduler hiccup) does
    not decide it.

    Parameters
    ----------
    call : callable
        The work to time, called without arguments (its result is discarded).
    min_seconds : float
        Shortest total time of the timed calls, s.
    repeats : int
        Most timed calls.

    Returns
    -------
    float
        The median wall time of one call, s.
    """
    start = time.perf_counter()
    call()
    while time.perf_counter() - start < MEASURE_WARM:
        call()
    times: list[float] = []
    start = time.perf_counter()
    while len(times) < repeats and (not times or time.perf_counter() - start < min_seconds):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    times.sort()
    return times[len(times) // 2]


def available_cores() -> int:
    """Cores this process may use now: the CPU count minus the load of other processes.

    Read from the 1-minute load average (Unix), which counts this process while it runs a
    measurement.

    Returns
    -------
    int
        At least 1, at most ``os.cpu_count()``.
    """
    n = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):  # not on this platform
        return n
    return max(1, min(n, int(math.floor(n - max(0.0, load - 1.0) + 0.5))))


def busy_cores(interval: float = BUSY_INTERVAL) -> float:
    """Cores that other processes keep busy now.

    The CPU count times the non-idle share of the CPU time over ``interval`` while this
    process sleeps (Linux ``/proc/stat``; elsewhere the 1-minute load average).

    Parameters
    ----------
    interval : float
        How long to watch the CPU, s.

    Returns
    -------
    float
        Busy cores, between 0 and the CPU count.
    """
    n = os.cpu_count() or 1

    def snap():
        with open("/proc/stat") as fh:
            v = [float(x) for x in fh.readline().split()[1:]]
        return v[3] + v[4], sum(v)  # idle + iowait, all

    try:
        i0, t0 = snap()
        time.sleep(interval)
        i1, t1 = snap()
    except (OSError, ValueError, IndexError):  # not Linux
        try:
            return min(float(n), os.getloadavg()[0])
        except (AttributeError, OSError):
            return 0.0
    return max(0.0, n * (1.0 - (i1 - i0) / max(t1 - t0, 1e-9)))


def fair_share(workers: int, busy: float) -> float:
    """Cores' worth of work that ``workers`` CPU-bound processes get beside other work.

    Every runnable process gets an equal share of the ``n`` cores: ``w min(1, n / (w + b))``.

    Parameters
    ----------
    workers : int
        CPU-bound processes of ours, ``w``.
    busy : float
        Cores kept busy by other processes, ``b`` (:func:`busy_cores`).

    Returns
    -------
    float
        Cores' worth of work our processes get.

    Examples
    --------
    >>> import os
    >>> from lti.budget import fair_share
    >>> fair_share(2, busy=0.0) == min(2.0, os.cpu_count())
    True
    """
    n = os.cpu_count() or 1
    return workers * min(1.0, n / (workers + max(busy, 0.0)))


def makespan(durations: Sequence[float], workers: int) -> float:
    """Wall time of independent units on workers that each take the next unit when free.

    The units go longest first (LPT): e.g. three equal units on two workers take two
    rounds, not one and a half.

    Parameters
    ----------
    durations : sequence of float
        Each unit's duration, s.
    workers : int
        Workers (at least one is assumed).

    Returns
    -------
    float
        The wall time of all the units, s.

    Examples
    --------
    >>> from lti.budget import makespan
    >>> makespan([1.0, 1.0, 1.0], workers=2)
    2.0
    """
    import heapq  # lazy: only the estimates need it

    free = [0.0] * max(1, min(int(workers), len(durations) or 1))
    for d in sorted(durations, reverse=True):
        heapq.heapreplace(free, free[0] + d)
    return max(free)


def pool_seconds(durations: Sequence[float], workers: int, local: bool = True) -> float:
    """Wall time of independent units on ``workers`` workers, this machine's load included.

    The :func:`makespan` of the units, stretched by ``w / fair_share(w, busy_cores())``
    when the workers are a local pool: they share the cores with whatever else runs now,
    a cluster's workers do not.

    Parameters
    ----------
    durations : sequence of float
        Each unit's duration on one idle core, s.
    workers : int
        Workers the units share (at most one per unit counts).
    local : bool, default True
        Whether the workers are a local pool on this machine.

    Returns
    -------
    float
        The estimated wall time, s.

    Examples
    --------
    >>> from lti.budget import pool_seconds
    >>> pool_seconds([1.0, 1.0, 1.0], workers=1)
    3.0
    """
    w = max(1, min(int(workers), len(durations)))
    slow = w / fair_share(w, busy_cores()) if local and w > 1 else 1.0
    return makespan(durations, w) * slow
