"""Bit-reproducible report runs: the same bytes on one machine, whatever its load.

Every number of a report comes from fixed seeds, and the batched solvers give the same
bits for a design whatever batch it is in (``lti.norm`` splits big batches over two
threads by design, never across one design's sums).  What could still differ between two
runs on one machine is the BLAS: OpenBLAS (numpy's and scipy's each bundle one) may split
a large product over its threads differently with another thread count, and so sum in
another order.  Report makers therefore call :func:`pin_threads` first, which pins every
BLAS loaded in the process to one thread (through ``threadpoolctl`` where it is
installed, else through OpenBLAS's and MKL's own ``set_num_threads``) and sets
``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` for the processes
they start.

Measured on the development machine (2 cores; ``make tables`` without the fluid study,
its 6 CSV files and ``tables.md``; and the study on two road cases): the bytes were the
same with 1 and 2 OpenBLAS threads, with ``lti.norm``'s threads forced on for every batch,
and under three extra busy processes, so the pinning is a guarantee for machines whose
BLAS does split small products, not a fix of a difference seen here
(``tests/test_reproducible.py`` regenerates a table under such settings and compares the
bytes).

Usage, first thing in a report maker's ``main()``::

    from lti.app.reproducible import pin_threads
    pin_threads()
"""

from __future__ import annotations

import ctypes
import os
from pathlib import Path

from lti.errors import InputError

__all__ = ["pin_threads", "blas_threads", "THREAD_VARIABLES"]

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
