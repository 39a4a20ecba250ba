"""The matrix exponential of a batch of matrices, in numpy alone.

Scaling and squaring with the [13/13] Padé approximant (Higham, "The scaling and squaring
method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26 (2005)
1179-1193, Algorithm 2.3 with m = 13): ``exp(A) = r13(A / 2^s)^(2^s)`` with the smallest
``s >= 0`` such that ``||A / 2^s||_1 <= theta_13 = 5.371920351148152``, which bounds the
backward error by the unit roundoff.  Each matrix of the batch gets its own ``s``.

Why not :func:`scipy.linalg.expm`: it is the same algorithm, but importing
``scipy.linalg`` takes about 0.3 s, more than a whole ``halfcar event`` run otherwise needs
(the event path needs nothing else from scipy).  ``tests/test_matrix_exponential.py``
compares the two.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .errors import InputError

__all__ = ["expm", "THETA_13"]

#: Largest 1-norm for which the [13/13] Padé approximant is accurate to the unit roundoff
#: (Higham 2005, Table 2.3).
THETA_13 = 5.371920351148152

#: Coefficients of the [13/13] Padé approximant's numerator (Higham 2005, eq 2.13).
_B = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
      129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
      40840800.0, 960960.0, 16380.0, 182.0, 1.0)


def _pade13(A: np.ndarray) -> np.ndarray:
    """[13/13] Padé approximant of exp for a batch (N, n, n) of scaled matrices."""
    b = _B
    eye = np.broadcast_to(np.eye(A.shape[-1]), A.shape)
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A4 @ A2
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2)
             + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = (A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2)
         + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye)
    return np.linalg.solve(V - U, V + U)


def expm(A: npt.ArrayLike) -> np.ndarray:
    """``exp(A)`` of one matrix (n, n) or a batch (..., n, n) of real matrices.

    Parameters
    ----------
    A : array_like, shape (..., n, n)
        Finite real entries.

    Returns
    -------
    ndarray, shape of ``A``

    Raises
    ------
    ValueError
        If ``A`` is not square or has non-finite entries.
    """
    A = np.asarray(A, dtype=float)
    if A.ndim < 2 or A.shape[-1] != A.shape[-2]:
        raise InputError(f"A must be square (..., n, n), got shape {A.shape}")
    if not np.all(np.isfinite(A)):
        raise InputError("A has non-finite entries")
    shape = A.shape
    flat = A.reshape(-1, shape[-1], shape[-1])
    norm = np.abs(flat).sum(axis=-2).max(axis=-1)  # 1-norm per matrix
    with np.errstate(divide="ignore"):
        s = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / THETA_13))).astype(int)
    out = np.empty_like(flat)
    for k in np.unique(s):
        idx = np.flatnonzero(s == k)
        E = _pade13(flat[idx] / 2.0 ** k)
        for _ in range(k):
            E = E @ E
        out[idx] = E
    return out.reshape(shape)
