"""Reproducible reports: the same bytes on one machine whatever its load, and on any
machine whatever its processor or BLAS.

**One machine.**  Every number of a report comes from fixed seeds, and the batched solvers
give the same bits for a design whatever batch it is in (``lti.norm`` splits big batches
over two threads by design, never across one design's sums).  What could still differ
between two runs on one machine is the BLAS: OpenBLAS (numpy's and scipy's each bundle one)
may split a large product over its threads differently with another thread count, and so
sum in another order.  Report makers therefore call :func:`pin_threads` first, which pins
every BLAS loaded in the process to one thread (through ``threadpoolctl`` where it is
installed, else through OpenBLAS's and MKL's own ``set_num_threads``) and sets
``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` for the processes
they start.  Measured on the development machine (2 cores; ``make tables`` without the
fluid study, its 6 CSV files and ``tables.md``; and the study on two road cases): the bytes
were the same with 1 and 2 OpenBLAS threads, with ``lti.norm``'s threads forced on for
every batch, and under three extra busy processes (``tests/test_faults_reproducible.py``).

**Another machine** (issue 23, item 22).  Another processor, BLAS or summation order
changes a result in its last bits, and a search amplifies that: a PSO is chaotic, so a
rounding difference of 1e-15 in J moves the swarm's final design.  Measured on ``make
tables``' eight searches (40 particles x 200 iterations; J perturbed by a pseudo-random
1e-15 relative in five runs and by 1e-12 in one, as another machine's rounding would): the
parameters off a bound moved by up to **1.4e-6** (relative; 1e-7 typical), those on a
bound not at all, J of an optimum by up to 7.5e-14; a value computed directly from a given
design (an exact RMS, its J) moves by ~1e-15.  A report therefore writes only what is
stable, by two rules:

* **A tuned design is written to** :data:`DESIGN_DIGITS` **= 4 significant digits**
  (:func:`printed_optimum`), and every number derived from it (RMS, J, sag, ...) is
  computed from the design *as printed*, so it can be recomputed from the report.  Four is
  where J stops caring: rounding an unconstrained optimum of ``make tables`` to 4 digits
  raises J by at most 2.5e-8 (relative), below J's own 6th significant digit (to 3 digits:
  up to 1e-6), while the 4th digit (1e-4 to 1e-3 of the value) is 70 to 700 times the
  1.4e-6 another machine moves it by.  The design written is the best (lowest J among
  those meeting the constraints the optimum met) of the corners of the 4-digit grid cell
  around the optimum (:func:`grid_design`), so rounding never breaks an active constraint
  (a sag limit) nor falls off a penalty's kink.
* **Every other number is written to** :data:`EXACT_DIGITS` **= 9 significant digits**
  (:func:`significant`; :func:`lti.app.reports.output.write_csv` rounds every float so):
  its last digit (1e-9 to 1e-8 relative) is a million times the 1e-15 such values move by,
  and still 100 times a 1e-11 that an ill-conditioned LAPACK path might give.

What remains: a value flips its last printed digit when another machine's difference
straddles a rounding boundary, with a probability of about (difference / last digit) per
value.  For ``make tables`` that sums to about 0.02 for the 14 parameters that moved (each
by its largest measured movement over its 4th digit; the nearest to a boundary, S3b's rear
k2 = 4915.03, is 8 times its movement from the grid point 4915): one machine in fifty
writes one parameter differently, and then the numbers computed from it; and to about
1e-4 for the ~400 other numbers (1e-15 over a 9th digit of ~3e-9).  Figures are written
without the PNG's ``Software`` text (the matplotlib version), so the same numbers drawn
by the same matplotlib, FreeType and zlib give the same file; another version of those
may draw or compress differently, which no rounding can remove.

Usage, first thing in a report maker's ``main()``, and for every tuned design it writes::

    from lti.app.reproducible import pin_threads, printed_optimum
    pin_threads()
    opt = printed_optimum(optimize(...))  # report opt.front, opt.rear, opt.J
"""

from __future__ import annotations

import ctypes
import itertools
import math
import os
from dataclasses import replace
from decimal import ROUND_CEILING, ROUND_FLOOR, ROUND_HALF_EVEN, Decimal
from pathlib import Path

import numpy as np

from lti.errors import InputError

__all__ = ["pin_threads", "blas_threads", "THREAD_VARIABLES", "EXACT_DIGITS",
           "DESIGN_DIGITS", "significant", "grid_design", "printed_optimum", "MAX_CORNERS",
           "TIE"]

#: Significant digits of a number computed directly from given inputs (module docstring).
EXACT_DIGITS = 9
#: Significant digits of a tuned design's element values (module docstring).
DESIGN_DIGITS = 4
#: Most grid-cell corners :func:`grid_design` evaluates (beyond: nearest rounding only).
MAX_CORNERS = 4096
#: Relative J difference below which two corners count as equally good (then the nearer
#: to the optimum is taken): far above a fixed design's 1e-15 noise, far below the 1e-8
#: by which the corners of a 4-digit cell differ.
TIE = 1e-11

#: Environment variables that fix the BLAS threads of processes started later.
THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
#: ``set_num_threads`` / ``get_num_threads`` symbol pairs of the BLAS builds numpy and
#: scipy ship (OpenBLAS with and without the scipy prefix and 64-bit suffix, MKL).
_SYMBOLS = (("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
            ("scipy_openblas_set_num_threads", "scipy_openblas_get_num_threads"),
            ("openblas_set_num_threads64_", "openblas_get_num_threads64_"),
            ("openblas_set_num_threads", "openblas_get_num_threads"),
            ("MKL_Set_Num_Threads", "MKL_Get_Max_Threads"))


def _loaded_blas() -> list[tuple[str, object, object]]:
    """(path, set, get) of every BLAS library mapped into this process (Linux)."""
    try:
        maps = Path("/proc/self/maps").read_text()
    except OSError:
        return []
    paths = sorted({line.split()[-1] for line in maps.splitlines()
                    if line.split()[-1].startswith("/")
                    and any(k in Path(line.split()[-1]).name.lower()
                            for k in ("openblas", "mkl_rt"))})
    out = []
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for set_name, get_name in _SYMBOLS:
            if hasattr(lib, set_name):
                out.append((path, getattr(lib, set_name), getattr(lib, get_name, None)))
                break
    return out


def blas_threads() -> dict[str, int]:
    """Threads of every BLAS loaded in this process, by library file name."""
    out = {}
    for path, _, get in _loaded_blas():
        if get is not None:
            get.restype = ctypes.c_int
            out[Path(path).name] = int(get())
    return out


def pin_threads(threads: int = 1) -> dict[str, int]:
    """Pin every loaded BLAS (and those of child processes) to ``threads``; returns
    :func:`blas_threads` afterwards.  Imports numpy and scipy.linalg first, so that their
    libraries are loaded and pinned now."""
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise InputError(f"threads must be a positive integer, got {threads!r}")
    import numpy  # noqa: F401  # lazy: load the BLAS to be pinned
    import scipy.linalg  # noqa: F401  # lazy: scipy bundles its own BLAS

    for name in THREAD_VARIABLES:
        os.environ[name] = str(threads)
    try:
        from threadpoolctl import threadpool_limits  # lazy: optional

        threadpool_limits(threads, user_api="blas")
    except ImportError:
        for _, set_threads, _ in _loaded_blas():
            set_threads(ctypes.c_int(threads))
    return blas_threads()


# ---------------------------------------------------------------------------------------
# what a report writes: the digits that another machine reproduces


def significant(x: float, digits: int = EXACT_DIGITS) -> float:
    """Return ``x`` rounded to ``digits`` significant digits (half to even, decimal).

    Parameters
    ----------
    x : float
        Any number (any unit); ``nan`` and ``inf`` are returned as they are, ``-0.0`` as
        ``0.0``.
    digits : int, default :data:`EXACT_DIGITS`
        Significant digits, 1 to 17.

    Returns
    -------
    float
        The float nearest the rounded decimal, so that its ``repr`` (what ``csv`` writes)
        has at most ``digits`` digits.

    Examples
    --------
    >>> from lti.app.reproducible import significant
    >>> significant(0.14462950547230224), significant(1378.0837681275839, 4)
    (0.144629505, 1378.0)
    """
    return _rounded(x, digits, ROUND_HALF_EVEN)


def _rounded(x, digits: int, mode: str) -> float:
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 17:
        raise InputError(f"digits must be an integer from 1 to 17, got {digits!r}")
    x = float(x)
    if not math.isfinite(x) or x == 0.0:
        return x + 0.0  # -0.0 -> 0.0
    d = Decimal(x)  # exact
    step = Decimal(1).scaleb(d.adjusted() - digits + 1)
    return float(d.quantize(step, rounding=mode)) + 0.0


def _corners(x: np.ndarray, lo: np.ndarray, hi: np.ndarray, digits: int) -> np.ndarray:
    """Every corner of the ``digits``-digit grid cell around ``x`` (clipped to the bounds),
    nearest rounding first."""
    near = np.array([_rounded(v, digits, ROUND_HALF_EVEN) for v in x])
    axes = [sorted({n, _rounded(v, digits, ROUND_FLOOR), _rounded(v, digits, ROUND_CEILING)},
                   key=lambda c, n=n: c != n)
            for v, n in zip(x, near)]
    if math.prod(len(a) for a in axes) > MAX_CORNERS:
        axes = [[a[0]] for a in axes]
    return np.clip(np.array(list(itertools.product(*axes)), dtype=float), lo, hi)


def grid_design(problem, x, digits: int = DESIGN_DIGITS) -> np.ndarray:
    """Return a tuned design with every value on the ``digits``-significant-digit grid.

    Of the corners of the grid cell around ``x`` (each value rounded down or up, clipped to
    the problem's bounds), the best by Deb's rules (meets the constraints, then the lowest
    J; J within :data:`TIE` of the best count as equal, and then the nearest to ``x``
    wins).  If no corner meets constraints that ``x`` meets, one more digit is tried, and
    so on.  A value already on the grid (a bound such as 800 kg) stays.

    Parameters
    ----------
    problem : lti.problem.DesignProblem
        Or any object with ``evaluate(X)`` giving ``J`` and ``violation`` per design, and
        bounds ``xl``, ``xu``.
    x : array_like, shape (n_var,)
        The design (front then rear values: N/m, N s/m, kg).
    digits : int, default :data:`DESIGN_DIGITS`
        Significant digits of every value.

    Returns
    -------
    ndarray, shape (n_var,)
        The design on the grid.
    """
    x = np.asarray(x, dtype=float)
    lo, hi = np.asarray(problem.xl, float), np.asarray(problem.xu, float)
    feasible = float(problem.evaluate(x[None]).violation[0]) == 0.0
    for d in range(digits, 18):
        X = _corners(x, lo, hi, d)
        ev = problem.evaluate(X)
        J, v = np.asarray(ev.J, float), np.asarray(ev.violation, float)
        ok = v == 0.0
        if feasible and not ok.any():
            continue
        pool = np.flatnonzero(ok) if ok.any() else np.flatnonzero(v == v.min())
        best = J[pool].min()
        if np.isfinite(best):
            pool = pool[J[pool] <= best + TIE * abs(best)]
        dist = np.abs(X[pool] / np.where(x == 0, 1.0, x) - 1).sum(axis=1)
        return X[pool[int(np.argmin(dist))]]
    return x


def printed_optimum(opt, digits: int = DESIGN_DIGITS):
    """Return a tuning's result with its design on the grid (:func:`grid_design`): the
    design a report prints, with its own J, violation and active constraints.

    Parameters
    ----------
    opt : lti.swarm.OptimizedLayout
        The tuning's result.
    digits : int, default :data:`DESIGN_DIGITS`
        Significant digits of every value.

    Returns
    -------
    lti.swarm.OptimizedLayout
        The same, with ``suspension``, ``result.x``, ``result.f``,
        ``result.violation`` and ``active`` those of the printed design (``result.history``
        and ``restarts`` are the search's).
    """
    problem = opt.problem
    x = grid_design(problem, opt.result.x, digits)
    ev = problem.evaluate(x[None])
    result = replace(opt.result, x=x, f=float(ev.J[0]), violation=float(ev.violation[0]))
    return replace(opt, result=result, suspension=problem.split(x), active=problem.active(x))
