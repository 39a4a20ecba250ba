"""Progress on stderr for the long runs of the command line and of the report makers.

* :func:`terminal_bar`: a ``progress(done, total)`` callback that draws a tqdm bar on
  stderr when stderr is a terminal (``None`` otherwise, so that the library skips the
  calls); the bar closes itself when ``done`` reaches ``total``.
* :func:`stage`: a context manager that writes one line to stderr when a step starts and
  one with its wall time when it ends: the log of ``make``, never a committed report.
* :func:`progress_line`: the ``[done/total]`` line of a run made of units (a PSO run of
  ``optimize``), with the elapsed time and the time left at the pace so far.

Neither changes a number of the computation it watches.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

__all__ = ["terminal_bar", "stage", "progress_line"]


#: What a bar shows: the share done, the elapsed and the remaining time.
BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}"


class _Bar:
    """A tqdm bar fed with absolute counts; opened at the first call."""

    def __init__(self, desc: str, stream):
        self.desc, self.stream, self.bar = desc, stream, None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            from tqdm import tqdm  # lazy: only on a terminal

            self.bar = tqdm(total=total, desc=self.desc, leave=False, file=self.stream,
                            bar_format=BAR_FORMAT)
        if self.bar.total != total:
            self.bar.total = total
        self.bar.update(done - self.bar.n)
        if done >= total:
            self.bar.close()
            self.bar = None


def terminal_bar(desc: str, stream=None) -> Callable[[int, int], None] | None:
    """A ``progress(done, total)`` callback drawing a bar on a terminal, else None.

    Parameters
    ----------
    desc : str
        The bar's label, e.g. the command's name.
    stream : file, optional
        Where the bar goes if it is a terminal (default ``sys.stderr``).
    """
    stream = sys.stderr if stream is None else stream
    try:
        tty = stream.isatty()
    except (AttributeError, ValueError):  # a closed or unusual stream
        tty = False
    return _Bar(desc, stream) if tty else None


@contextmanager
def stage(what: str, stream=None) -> Iterator[None]:
    """Write ``what ...`` when a step starts and ``what: N s`` when it ends (stderr)."""
    out = sys.stderr if stream is None else stream
    print(f"{what} ...", file=out, flush=True)
    t0 = time.perf_counter()
    yield
    print(f"{what}: {time.perf_counter() - t0:.1f} s", file=out, flush=True)


def progress_line(done: int, total: int, elapsed: float, text: str) -> str:
    """``  [done/total] text  (12 s elapsed, about 30 s left)``: one unit of a long run done.

    Parameters
    ----------
    done, total : int
        Units finished, and the units the run makes (as known now).
    elapsed : float
        Wall time since the first unit started, s.
    text : str
        What the unit found, e.g. ``"run 1 (seed 0): J = 0.9612"``.

    Returns
    -------
    str
        The line; the time left is the mean time per unit so far times the units left.

    Examples
    --------
    >>> from lti.app.progress import progress_line
    >>> progress_line(1, 3, 10.0, "run 1: J = 0.96")
    '  [1/3] run 1: J = 0.96  (10 s elapsed, about 20 s left)'
    """
    left = elapsed / done * (total - done) if done > 0 else float("nan")
    tail = f", about {_seconds(left)} left" if done < total and left == left else ""
    return f"  [{done}/{total}] {text}  ({_seconds(elapsed)} elapsed{tail})"


def _seconds(t: float) -> str:
    """``0.4 s``, ``12 s``: a tenth of a second below 10 s, whole seconds above."""
    return f"{t:.1f} s" if t < 9.95 else f"{t:.0f} s"
