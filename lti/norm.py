"""Exact stationary RMS of the half-car on a random road (Lyapunov / H2 norms).

The road filter of eq (23) is appended to the vehicle model, so that the augmented system is
driven by unit-intensity white noise: ``x' = A x + B1 w(t) + B2 w(t - tau)``, where ``B1``
feeds the front road filter and ``B2`` the rear one, which sees the same noise ``tau =
(a + b)/u`` later.  Its stationary state covariance is exactly::

    P = P0 + e^{A tau} X + X^T e^{A^T tau}
    A P0 + P0 A^T + B1 B1^T + B2 B2^T = 0
    A X  + X  A^T + B1 B2^T          = 0

(no Padé approximation).  With ``independent=True`` the two wheels get independent noises
and ``P = P0``.  Output variances are ``diag(C P C^T)``.

Realisation
-----------
A strut whose admittance remainder has order at most :data:`POLY_MAX_ORDER` is realised
from its admittance polynomials (:meth:`lti.network.Network.realize`, fast and batched).
Larger networks have ill-conditioned polynomials (clustered poles: a 26-element network
was 23 % off that way), so they are realised node by node (:func:`lti.nodal.nodal_model`,
restricted to its observable part), which stays accurate to about 1e-9 up to 30 elements
and more (``tests/test_norm.py``).  Networks of more than :data:`MAX_ELEMENTS` elements per
strut are refused.

Solver and its checks
---------------------
The batched path diagonalises ``A = V diag(lambda) V^-1`` once per design and solves all
three equations elementwise, ``P~_ij = -Q~_ij / (lambda_i + conj(lambda_j))``, with
``e^{A tau}`` for free.  Its error grows like ``eps cond(V)^2``, so a design falls back to
scipy's Schur-based Bartels-Stewart solver and ``expm`` when any of these holds:

* two eigenvectors closer than :data:`ANGLE_MIN` in angle (a nearly defective basis, e.g.
  within 1e-13 of critical damping, where two real poles and their eigenvectors coalesce);
* a random-probe estimate of ``cond(V)`` above :data:`COND_MAX`;
* eigenvalue magnitudes spanning more than :data:`STIFF_FALLBACK` (a stiff design);
* a vehicle eigenvalue within :data:`ROAD_POLE_SEP` of a road pole.

The fallback first balances the augmented system (a diagonal similarity by powers of two,
LAPACK's ``gebal``, exact in floating point).  The realisations are badly scaled when an
element is stiff: ``(k | (b - c)) - km`` with ``km = 1e10`` N/m has ``||A|| ~ 1e10`` from a
strut state of size ``1/km`` beside modes of 7 1/s, and its ``cond(V)`` estimate passes
:data:`COND_MAX` (from ``km = 1e8`` once the ISO 2631 weighting filters of
:mod:`lti.comfort` are appended, as :func:`lti.evaluate` does), so it takes the
fallback.  Bartels-Stewart is backward stable, so its error is about ``eps ||A||``
against the slow modes that carry the RMS: unbalanced, that weighted model gave a body
RMS 0.6 % off with a relative residual of 6e-17 (a small residual bounds nothing there).
Balanced, ``||A||`` drops to the fastest mode and the error to 1e-10.

The fallback's result is accepted only if its *estimated error* is small: one step of
iterative refinement (the Lyapunov equations solved again for their computed residuals)
gives the correction of each output variance, which must stay below :data:`ERROR_MAX`
times the variance, so an accepted RMS is right to about 5e-7.  On the unbalanced solves of
that strut for ``km`` from 1e8 to 1e10, with and without the weighting filters, the
estimate was 1.0 to 1.2 times the true error of every output variance (true errors from
6e-10 to 6e-2); ``tests/test_norm.py`` checks that such a solve is refused.  A design
whose estimate is larger (e.g. ``k | c`` with ``c = 1e8`` N s/m, whose nearly rigid strut
travel loses digits to cancellation) is refused, not answered.

Stability and limits
--------------------
A design is asymptotically stable when every eigenvalue has real part below
``-STAB_TOL (1 + max|lambda|)``, far below the damping of any physical design and above
the rounding noise of an undamped mode.  Designs that fail this, designs stiffer than
:data:`STIFF_MAX` (ratio of the fastest to the slowest mode) and designs whose fallback
error estimate is too large have no reliable stationary RMS: the batched path returns
``inf`` (so an optimiser discards them, documented), the single-design :func:`rms` raises
:class:`UnstableDesignError` with :func:`diagnose`'s explanation (no static stiffness, no
damping, an undamped or nearly undamped mode with its frequency and damping ratio, or a
stiffness beyond the solver's range, or an estimated error beyond :data:`ERROR_MAX`, each
naming the limit).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import positive_int
from .errors import InputError, InputTypeError
from .model import HalfCarModel, build_model
from .network import Network, Strut, parse_network
from .nodal import nodal_model, observable_basis
from .road import Road
from .suspension import Suspension, as_suspension
from .vehicle import HalfCar

__all__ = [
    "UnstableDesignError",
    "two_inputs",
    "augment",
    "augment_arrays",
    "delayed_covariance",
    "diagnose",
    "as_road",
    "flag",
    "design_arrays",
    "output_variances",
    "condition_variances",
    "rms_batch",
    "rms",
    "one_track",
    "THREAD_MIN_BATCH",
    "POLY_MAX_ORDER",
    "MAX_ELEMENTS",
    "ZERO_FLOOR",
    "vanishing_floor",
]

#: Largest admittance remainder order realised from polynomials (above: node by node).
POLY_MAX_ORDER = 4
#: Most elements per strut accepted (the node-level route is verified to 30 and more).
MAX_ELEMENTS = 40
#: Stability margin: every Re(lambda) < -STAB_TOL (1 + max|lambda|).
STAB_TOL = 1e-12
#: Smallest damping ratio -Re(lambda)/|lambda| of any mode with a reliable RMS (lighter
#: modes, e.g. 1e-8, made the two exact solvers disagree by up to 20 %).
ZETA_MIN = 1e-7
#: Angle (rad) between two eigenvectors below which the basis counts as nearly defective.
ANGLE_MIN = 1e-3
#: Largest probe estimate of cond(V) trusted (the estimate is a lower bound).
COND_MAX = 1e7
#: Ratio of the fastest to the slowest mode above which the Schur solver is used.
STIFF_FALLBACK = 1e7
#: Ratio of the fastest to the slowest mode beyond which no RMS is given.
STIFF_MAX = 1e12
#: Relative separation of a vehicle eigenvalue from a road pole below which Y is unsafe.
ROAD_POLE_SEP = 1e-6
#: Largest accepted estimated relative error of an output variance of the Schur fallback.
ERROR_MAX = 1e-6
#: The fallback's absolute floor, relative to an output row's scale ``||c||^2 max|P|``: a
#: variance that small is zero to the solver's rounding (an output that vanishes by
#: symmetry, such as a full car's roll on identical tracks), and is not refused for it.
ZERO_FLOOR = 1e-13
#: Most worker threads of one solve.
MAX_THREADS = 64
#: batches at least this large are split over two threads (see reports/bench.md)
THREAD_MIN_BATCH = 256


class UnstableDesignError(InputError):
    """The design has no (reliable) stationary RMS; the message says why and names the limit.

    A subclass of ValueError: the design's values are the bad input.  Raised by
    :func:`rms`, :func:`lti.assessment.evaluate` and the other single-design calls; the
    batched calls mark such a design with a row of ``inf`` instead.
    """


def augment_arrays(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray, road: Road,
                   speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Append the two road filters of eq (23) to a linear model driven by road elevations.

    This is the one place where the road filter meets a vehicle model: the H2 core, the
    simulator and the reports all call it.

    Parameters
    ----------
    A : ndarray, shape (..., n, n)
        State matrix of the vehicle model, SI (1/s, 1/s^2 ...).
    E : ndarray, shape (..., n, 2)
        Input matrix of the road elevations under the front and the rear wheel (m).
    C : ndarray, shape (..., p, n)
        Output matrix.
    D : ndarray, shape (..., p, 2)
        Feedthrough of the road elevations to the outputs.
    road : Road
        The road, whose shaping filter (eq 23) is appended.
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    Aa : ndarray, shape (..., n+2, n+2)
        States ``[x, z_wf, z_wr]``.
    B1, B2 : ndarray, shape (n+2,)
        Unit-intensity noise inputs of the front and the (delayed) rear road filter,
        m s^-1/2.
    Ca : ndarray, shape (..., p, n+2)
        ``[C, D]``.
    """
    return _augment(np.asarray(A, dtype=float), np.asarray(E, dtype=float),
                    np.asarray(C, dtype=float), np.asarray(D, dtype=float),
                    road.pole(speed), road.gain(speed))


def augment(model: HalfCarModel, road: Road, speed: float,
            wheelbase: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """Append the two road filters to a :class:`~lti.model.HalfCarModel`.

    Parameters
    ----------
    model : HalfCarModel
        A batch of N half-car models.
    road : Road
        The road, whose shaping filter (eq 23) is appended.
    speed : float
        Vehicle speed, m/s.
    wheelbase : float
        Distance between the axles ``a + b``, m (gives the rear-wheel delay).

    Returns
    -------
    A : ndarray, shape (N, n+2, n+2)
    B1, B2 : ndarray, shape (n+2,)
        Noise input vectors of the front and the (delayed) rear road filter, m s^-1/2.
    C : ndarray, shape (N, 6, n+2)
    tau : float
        Rear-wheel delay, s.
    """
    A, B1, B2, C = augment_arrays(model.A, model.E, model.C, model.D, road, speed)
    return A, B1, B2, C, road.delay(wheelbase, speed)


def delayed_covariance(A: np.ndarray, B1: np.ndarray, B2: np.ndarray, tau: float,
                       independent: bool = False) -> np.ndarray:
    """State covariance of ``x' = A x + B1 w(t) + B2 w(t - tau)``, one system, by scipy.

    This is the reference implementation (Bartels-Stewart and ``expm``).

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix; must be Hurwitz.
    B1, B2 : ndarray, shape (n,) or (n, m)
        Input matrices of the noise now and of the noise delayed by ``tau``.
    tau : float
        Delay, s (>= 0).
    independent : bool
        Treat ``w(t)`` and ``w(t - tau)`` as independent noises (``P = P0``).

    Returns
    -------
    ndarray, shape (n, n)
        The stationary state covariance ``P``.
    """
    # lazy: scipy.linalg is needed only by the rare fallback; keeps `check` start-up short
    from scipy.linalg import expm, solve_continuous_lyapunov

    B1 = np.asarray(B1, dtype=float).reshape(A.shape[0], -1)
    B2 = np.asarray(B2, dtype=float).reshape(A.shape[0], -1)
    P0 = solve_continuous_lyapunov(A, -(B1 @ B1.T + B2 @ B2.T))
    if independent:
        return P0
    X = solve_continuous_lyapunov(A, -(B1 @ B2.T))
    EX = expm(A * tau) @ X
    return P0 + EX + EX.T


def vanishing_floor(C: np.ndarray, pmax: float) -> np.ndarray:
    """The variance below which each output is zero to a solver's rounding.

    :data:`ZERO_FLOOR` of each output row's scale ``||c||^2 max|P|``: an output that
    vanishes by symmetry (a full car's roll on identical tracks) comes out as rounding of
    that size, of either sign.

    Parameters
    ----------
    C : ndarray, shape (p, n)
        The outputs on the state (any units).
    pmax : float
        Largest magnitude of an entry of the state covariance ``P`` (the state's units
        squared).

    Returns
    -------
    ndarray, shape (p,)
        The floors, in the outputs' units squared.
    """
    return ZERO_FLOOR * np.einsum("pi,pi->p", C, C) * pmax


def _balanced(A: np.ndarray) -> np.ndarray:
    """Scales ``s`` (powers of two) with ``diag(s)^-1 A diag(s)`` balanced (LAPACK gebal)."""
    from scipy.linalg import matrix_balance  # lazy: only the rare fallback needs scipy.linalg

    _, (s, _) = matrix_balance(A, permute=False, separate=True)
    return s


def _schur_variances(Aa, B1, B2, Ca, delay, independent) -> np.ndarray:
    """Variances by Bartels-Stewart for one augmented system, balanced first; inf unless the
    estimated error of every variance is below ERROR_MAX (module docstring)."""
    from scipy.linalg import expm, solve_continuous_lyapunov  # lazy: as in _balanced

    s = _balanced(Aa)
    A, b1, b2, C = Aa / s[:, None] * s, B1 / s, B2 / s, Ca * s  # x = diag(s) x_b, exact
    Qs = [np.outer(b1, b1) + np.outer(b2, b2)] + ([] if independent else [np.outer(b1, b2)])
    sols = [solve_continuous_lyapunov(A, -Q) for Q in Qs]
    # one refinement step: the solutions' corrections for their residuals estimate the error
    fixes = [solve_continuous_lyapunov(A, -(A @ X + X @ A.T + Q)) for X, Q in zip(sols, Qs)]
    F = None if independent else expm(A * delay)

    def variances(P0, X=None):
        P = P0 if F is None else P0 + F @ X + (F @ X).T
        return np.einsum("pi,ij,pj->p", C, P, C), np.abs(P).max()

    (var, pmax), err = variances(*sols), np.abs(variances(*fixes)[0])
    # an output that vanishes (a full car's roll on identical tracks) is judged absolutely,
    # against its row's scale ||c||^2 max|P| (balanced coordinates)
    floor = vanishing_floor(C, pmax)
    vanishing = (np.abs(var) <= floor) & (err <= floor)  # zero to the solver's rounding
    ok = np.all(np.isfinite(var) & np.isfinite(err)) and np.all((err <= ERROR_MAX * var)
                                                                  | vanishing)
    var = np.where((var < 0) & (-var <= floor), 0.0, var)  # a vanishing one's rounding
    return var if ok else np.full(Ca.shape[0], np.inf)


def _probe(n: int) -> np.ndarray:
    """A fixed random vector (deterministic) for the condition estimate."""
    return np.random.default_rng(20240229).standard_normal(n)


def _eig_checks(lam: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per design: (stable, stiff beyond STIFF_MAX, needs the Schur fallback).

    A nearly defective basis shows as two nearly parallel eigenvectors (numpy returns unit
    columns): their angle below :data:`ANGLE_MIN` sends the design to the fallback.
    Repeated eigenvalues with independent eigenvectors (two identical weighting filters)
    are fine for the elementwise solve and stay on the fast path.
    """
    mag = np.abs(lam)
    scale = 1.0 + mag.max(axis=1)
    zeta = -lam.real / np.maximum(mag, np.finfo(float).tiny)
    stable = (lam.real.max(axis=1) < -STAB_TOL * scale) & (zeta.min(axis=1) >= ZETA_MIN)
    ratio = mag.max(axis=1) / np.maximum(mag.min(axis=1), np.finfo(float).tiny)
    G = np.abs(np.conj(np.swapaxes(V, 1, 2)) @ V)
    n = lam.shape[1]
    G[:, np.arange(n), np.arange(n)] = 0.0
    sin2 = 1.0 - np.minimum(G.max(axis=(1, 2)), 1.0) ** 2
    return stable, ratio > STIFF_MAX, (sin2 < ANGLE_MIN**2) | (ratio > STIFF_FALLBACK)


def _road_variances(Av, E, C, D, alpha, sigma, tau, independent):
    """Output variances of the vehicle driven by the two road filters (batched, by eig).

    The augmented matrix ``[[Av, E], [0, -alpha I]]`` is diagonalised from the eigenvectors
    ``V_v`` of ``Av`` alone: the two road poles have eigenvectors ``[Y; I]`` with
    ``(Av + alpha I) Y = -E``.  ``alpha``, ``sigma`` and ``tau`` are arrays (N, R): R road
    conditions (filter pole, gain and delay) per design, all from one eigen-decomposition
    of each design.  Returns (variances (N, R, p) with inf for unstable designs, fallback
    mask (N,)).
    """
    N = Av.shape[0]
    out = np.full((N, alpha.shape[1], C.shape[1]), np.inf)
    if not np.all(np.isfinite(Av)):
        raise InputError("the model has non-finite entries: check the element values")
    with np.errstate(all="ignore"):  # rows that overflow are flagged for the fallback below
        return _eig_variances(Av, E, C, D, alpha, sigma, tau, independent, out)


def _eig_variances(Av, E, C, D, alpha, sigma, tau, independent, out):
    N, n = Av.shape[0], Av.shape[1]
    lam, V = np.linalg.eig(Av)
    stable, too_stiff, suspect = _eig_checks(lam, V)
    fallback = np.zeros(N, dtype=bool)
    stable &= ~too_stiff
    if not np.any(stable):
        return out, fallback
    idx = np.flatnonzero(stable)
    lam, V = lam[idx], V[idx]
    R = alpha.shape[1]
    alpha, sigma, tau = alpha[idx, :, None], sigma[idx, :, None], tau[idx, :, None]  # (k, R, 1)
    k, p = len(idx), C.shape[1]
    # V^-1 is needed only on E's two columns; a third, random column estimates ||V^-1||
    probe_v = _probe(n)
    probe = np.broadcast_to(probe_v[:, None], (k, n, 1))
    WEr = np.linalg.solve(V, np.concatenate([E[idx], probe], axis=2))
    WE = WEr[:, None, :, :2]  # (k, 1, n, 2)
    CV = (C[idx] @ V)[:, None]  # (k, 1, p, n)
    lam_r = np.broadcast_to(lam[:, None, :], (k, R, n))
    shift = 1.0 / (lam_r + alpha)  # (k, R, n)
    # eigen-coordinates of the noise inputs (b) and the outputs (Ct) of the augmented system
    Ct_road = D[idx][:, None] - (CV * shift[:, :, None, :]) @ WE  # (k, R, p, 2)
    lam_a = np.concatenate([lam_r, np.broadcast_to(-alpha, (k, R, 2))], axis=2)
    L = _cauchy(lam, alpha)  # -1 / (lam_a_i + conj lam_a_j), Hermitian
    U = np.empty((k, R, 2 * p, n + 2), dtype=complex)  # [u1; u2] = Ct * b1, Ct * b2
    U[:, :, :p, :n] = CV * (sigma * WE[..., 0] * shift)[:, :, None, :]
    U[:, :, p:, :n] = CV * (sigma * WE[..., 1] * shift)[:, :, None, :]
    U[:, :, :p, n:] = Ct_road * (sigma[..., None] * np.array([1.0, 0.0]))
    U[:, :, p:, n:] = Ct_road * (sigma[..., None] * np.array([0.0, 1.0]))
    UL = U @ L
    var = _real_dot(UL, U)  # Re sum_j (U L)_ij conj(U_ij)
    var = var[:, :, :p] + var[:, :, p:]
    if not independent:
        # sum_ij u1_i e^{lam_i tau} L_ij conj(u2_j) = sum_i u1_i e^{lam_i tau} conj((u2 L)_i)
        var += 2.0 * _real_dot(U[:, :, :p] * np.exp(lam_a * tau)[:, :, None, :],
                               UL[:, :, p:])
    # a variance that vanishes (a full car's roll under the tracks' symmetric part) comes
    # out as rounding of either sign: a negative one is zero when within ZERO_FLOOR of its
    # terms' size
    if np.any(var < 0):  # rare: only then the terms' size (the hot path stays as it was)
        size = np.einsum("...j,...j->...", np.abs(U) ** 2,
                         np.abs(L).max(axis=-1)[:, :, None])
        size = size[:, :, :p] + size[:, :, p:]
        var = np.where((var < 0) & (-var <= ZERO_FLOOR * size), 0.0, var)
    cond = (np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(WEr[:, :, 2], axis=1)
            / np.linalg.norm(probe_v))
    near_road = np.abs(lam_r + alpha).min(axis=2) < ROAD_POLE_SEP * alpha[:, :, 0]
    bad = (cond > COND_MAX) | np.any(near_road, axis=1) | suspect[idx]
    out[idx] = var
    fallback[idx[bad]] = True
    return out, fallback


def _cauchy(lam: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """``L_ij = -1 / (l_i + conj l_j)`` (k, R, n+2, n+2) of the augmented poles ``l`` =
    (the vehicle's ``lam`` (k, n), the two road poles ``-alpha`` (k, R, 1)): the vehicle
    block is the same on every condition and is divided once, not R times."""
    k, n = lam.shape
    R = alpha.shape[1]
    L = np.empty((k, R, n + 2, n + 2), dtype=complex)
    L[:, :, :n, :n] = (-1.0 / (lam[:, :, None] + lam.conj()[:, None, :]))[:, None]
    cross = -1.0 / (lam[:, None, :] - alpha)  # (k, R, n): vehicle row, road column
    L[:, :, :n, n:] = cross[..., None]
    L[:, :, n:, :n] = cross.conj()[:, :, None, :]
    L[:, :, n:, n:] = (0.5 / alpha)[..., None]
    return L


def _real_dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``Re sum_j a_..j conj(b_..j)`` over the last axis, without a conjugated copy."""
    return np.einsum("...j,...j->...", a.real, b.real) + \
        np.einsum("...j,...j->...", a.imag, b.imag)


def _per_design(road, speed, delay, N: int):
    """Road filter pole, gain and delay as arrays (N,) from one road or one per design."""
    roads = list(road) if isinstance(road, (list, tuple)) else [road] * N
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), (N,))
    delays = np.broadcast_to(np.asarray(delay, dtype=float), (N,))
    if len(roads) != N:
        raise InputError(f"road must be one Road or one per design ({N}), got {len(roads)}")
    alpha = np.array([r.pole(u) for r, u in zip(roads, speeds)])
    sigma = np.array([r.gain(u) for r, u in zip(roads, speeds)])
    return alpha, sigma, np.array(delays, dtype=float)


def _augment(A, E, C, D, alpha: float, sigma: float):
    """:func:`augment_arrays` from the filter's pole and gain."""
    n = A.shape[-1]
    Aa = np.zeros(A.shape[:-2] + (n + 2, n + 2))
    Aa[..., :n, :n], Aa[..., :n, n:] = A, E
    Aa[..., n, n] = Aa[..., n + 1, n + 1] = -alpha
    B1, B2 = np.zeros(n + 2), np.zeros(n + 2)
    B1[n], B2[n + 1] = sigma, sigma
    return Aa, B1, B2, np.concatenate([C, D], axis=-1)


def output_variances(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray,
                     road: Road | Sequence[Road], speed: npt.ArrayLike, delay: npt.ArrayLike, *,
                     independent: bool = False, threads: int | None = None) -> np.ndarray:
    """Stationary output variances of a batch of linear models driven by the road.

    The model is ``x' = A x + E z_w``, ``y = C x + D z_w`` with road elevations ``z_w``
    (front, rear; m) from the filters of eq (23), the rear delayed by ``delay``.  Any
    outputs can be asked for (the six of :data:`lti.model.OUTPUTS`, weighted ones, internal
    velocities ...).

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices, SI.
    E : ndarray, shape (N, n, 2)
        Input matrices of the road elevations (front, rear), m.
    C : ndarray, shape (N, p, n)
        Output matrices.
    D : ndarray, shape (N, p, 2)
        Feedthrough of the road elevations to the outputs.
    road : Road or sequence of Road
        One road, or one per design (N).
    speed : float or ndarray, shape (N,)
        Vehicle speed, m/s.
    delay : float or ndarray (N,)
        Rear-wheel delay ``tau``, s.
    independent : bool
        Independent front and rear road inputs instead of the delay.
    threads : int, optional
        Worker threads; by default 2 for batches of :data:`THREAD_MIN_BATCH` designs or more.

    Returns
    -------
    ndarray, shape (N, p)
        Variances (output units squared); a row of ``inf`` marks a design without a reliable
        stationary RMS (module docstring).
    """
    N = A.shape[0]
    if N == 0:
        return np.zeros((0, C.shape[1]))
    alpha, sigma, tau = _per_design(road, speed, delay, N)
    return _variances(A, E, C, D, alpha[:, None], sigma[:, None], tau[:, None], independent,
                      threads)[:, 0]


def condition_variances(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray,
                        roads: Sequence[Road], speeds: Sequence[float], delays: npt.ArrayLike, *,
                        independent: bool = False, threads: int | None = None) -> np.ndarray:
    """Output variances of a batch of models, each on the same R road conditions.

    One eigen-decomposition per design serves every condition (the road filter's pole,
    gain and delay change, the vehicle does not), so R conditions cost far less than R
    separate solves (``reports/bench.md``).

    Parameters
    ----------
    A, E, C, D : ndarray
        As :func:`output_variances`, shapes (N, n, n), (N, n, 2), (N, p, n), (N, p, 2).
    roads : sequence of Road
        The R roads.
    speeds : sequence of float
        The R speeds, m/s.
    delays : array_like, shape (R,) or (N, R)
        The rear-wheel delay ``(a + b)/u`` of each condition (and design, when the
        designs are different cars), s.
    independent : bool
        Independent front and rear road inputs instead of the delays.
    threads : int, optional
        As :func:`output_variances`.

    Returns
    -------
    ndarray, shape (N, R, p)
        Variances; a design without a reliable stationary RMS has ``inf`` in all its rows.
    """
    roads = list(roads)
    R, N = len(roads), A.shape[0]
    delays = np.asarray(delays, dtype=float)
    if not (len(speeds) == delays.shape[-1] == R) or delays.ndim > 2:
        raise InputError(f"roads, speeds and delays must have the same length, got {R}, "
                         f"{len(speeds)} and {delays.shape}")
    if N == 0 or R == 0:
        return np.zeros((N, R, C.shape[1]))
    alpha = np.broadcast_to(np.array([r.pole(u) for r, u in zip(roads, speeds)]), (N, R))
    sigma = np.broadcast_to(np.array([r.gain(u) for r, u in zip(roads, speeds)]), (N, R))
    tau = np.broadcast_to(delays, (N, R))
    return _variances(A, E, C, D, alpha, sigma, tau, independent, threads)


def _variances(A, E, C, D, alpha, sigma, tau, independent: bool,
               threads: int | None) -> np.ndarray:
    """(N, R, p) variances of N models on R conditions (road pole ``alpha``, gain ``sigma``
    and delay ``tau``, each (N, R)): the eigen path in threads, the Schur fallback per
    flagged design, and ``inf`` over every condition of a design without a reliable RMS."""
    N, R = alpha.shape

    def chunk(ix):
        return _road_variances(A[ix], E[ix], C[ix], D[ix], alpha[ix], sigma[ix], tau[ix],
                               independent)

    if threads is None:
        threads = 2 if N >= THREAD_MIN_BATCH else 1  # by designs: conditions do not amortise
    threads = positive_int("threads", threads, MAX_THREADS)
    if threads > 1 and N >= 16 * threads:
        with ThreadPoolExecutor(threads) as pool:  # shut down on exit: no pool outlives a call
            res = list(pool.map(chunk, np.array_split(np.arange(N), threads)))
        var = np.concatenate([r[0] for r in res])
        fallback = np.concatenate([r[1] for r in res])
    else:
        var, fallback = chunk(slice(None))
    for k in np.flatnonzero(fallback):  # nearly defective, ill-conditioned or stiff: Schur
        for j in range(R):
            Aa, B1, B2, Ca = _augment(A[k], E[k], C[k], D[k], alpha[k, j], sigma[k, j])
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")  # judged by the error estimate instead
                var[k, j] = _schur_variances(Aa, B1, B2, Ca, tau[k, j], independent)
    var[~np.all(np.isfinite(var) & (var >= 0), axis=(1, 2))] = np.inf  # a whole design
    return var


def _params(name: str, params, net: Network) -> np.ndarray:
    """Validated (N, p) array of element values for a batch."""
    p = np.asarray(params, dtype=float)
    p = p.reshape(1, -1) if p.ndim == 1 else p
    if p.ndim != 2 or p.shape[1] != len(net.names):
        raise InputError(f"{name} must have shape (N, {len(net.names)}) for the elements "
                         f"{', '.join(net.names)} of {net.expression!r}, got {np.shape(params)}")
    bad = ~(np.isfinite(p) & (p > 0))
    if np.any(bad):
        i, j = np.argwhere(bad)[0]
        raise InputError(f"{name} must hold positive finite values (passive elements), got "
                         f"{float(p[i, j])!r} for {net.names[j]!r} in design {i}")
    return p


def _check_size(net: Network, label: str) -> None:
    if len(net.names) > MAX_ELEMENTS:
        raise InputError(f"{label} network has {len(net.names)} elements; at most "
                         f"MAX_ELEMENTS = {MAX_ELEMENTS} per strut are supported")


def _nodal_arrays(vehicle, fnet, fp, rnet, rp, anti_roll=()):
    """Node-level models of each design, restricted to the observable part, grouped by size
    (a full car's with its four road inputs and the designs' anti-roll networks)."""
    groups: dict[int, list] = {}
    for i in range(fp.shape[0]):
        m = nodal_model(vehicle, Strut(fnet, dict(zip(fnet.names, fp[i]))),
                        Strut(rnet, dict(zip(rnet.names, rp[i]))),
                        anti_roll=[(ax, net, v[i:i + 1]) for ax, net, v in anti_roll])
        T = observable_basis(m.A, m.C)
        E, C, D = two_inputs(m.C @ T.T, m.D, E=T @ m.E)
        groups.setdefault(T.shape[0], []).append((i, T @ m.A @ T.T, E, C, D))
    return [tuple(np.array(x) for x in zip(*g)) for g in groups.values()]


def design_arrays(vehicle: HalfCar, front: Network | str, front_params: npt.ArrayLike,
                  rear: Network | str, rear_params: npt.ArrayLike, *,
                  anti_roll: Sequence[tuple] = ()) -> list[tuple]:
    """State-space arrays of a batch of designs, by the well-conditioned route for its size.

    Small struts are realised from their admittance polynomials, larger ones node by node
    (module docstring, :data:`POLY_MAX_ORDER`).

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    front, rear : Network or str
        The networks of the front and the rear struts.
    front_params, rear_params : array_like, shape (N, p_front), (N, p_rear)
        Element values in the order of each network's ``names`` (N/m, N s/m, kg); all
        positive and finite.
    anti_roll : sequence of (axle, Network, values), default ()
        A full car's anti-roll networks of the designs
        (:attr:`lti.suspension.Suspension.anti_roll`).

    Returns
    -------
    list of (index, A, E, C, D)
        Groups of designs with equal state size; ``index`` (k,) says which designs of the
        batch each group holds.  One group holding all designs for the polynomial route.

    Raises
    ------
    ValueError
        For values of the wrong shape, non-positive or non-finite values, different
        numbers of front and rear designs, or more than :data:`MAX_ELEMENTS` elements.
    """
    fnet, rnet = parse_network(front), parse_network(rear)
    _check_size(fnet, "front")
    _check_size(rnet, "rear")
    fp, rp = _params("front_params", front_params, fnet), _params("rear_params", rear_params,
                                                                   rnet)
    if fp.shape[0] != rp.shape[0]:
        raise InputError(f"front_params and rear_params must hold the same number of designs, "
                         f"got {fp.shape[0]} and {rp.shape[0]}")
    if fp.shape[0] == 0:
        return []
    # the order of the struts as installed (a top mount adds one)
    installed = [vehicle.installed(ax, n, p[:1]) for ax, n, p in zip(vehicle.axles,
                                                                      (fnet, rnet), (fp, rp))]
    order = max(net.realize(values).order for net, values in installed)
    if order <= POLY_MAX_ORDER:
        m = build_model(vehicle, fnet, fp, rnet, rp, anti_roll=anti_roll)
        return [(np.arange(fp.shape[0]), m.A, *two_inputs(m.C, m.D, E=m.E))]
    return _nodal_arrays(vehicle, fnet, fp, rnet, rp, anti_roll)


def two_inputs(C: np.ndarray, D: np.ndarray, *, E: np.ndarray) -> tuple:
    """The model's arrays with the two road inputs the solvers take, front and rear.

    A quarter car's one input gets a zero second column, which adds nothing under any
    delay or input model.

    Parameters
    ----------
    C, D : ndarray, shapes (..., p, n), (..., p, 1 or 2)
        Output rows and the road's direct feed.
    E : ndarray, shape (..., n, 1 or 2)
        The road input matrix.

    Returns
    -------
    E, C, D : ndarray
        With two input columns.
    """
    if E.shape[-1] != 1:  # two (a half car) or four (a full car's wheels) as they are
        return E, C, D
    return (np.concatenate([E, np.zeros_like(E)], axis=-1), C,
            np.concatenate([D, np.zeros_like(D)], axis=-1))


def rms_batch(vehicle: HalfCar, designs: Suspension, road: Road | str, speed: float, *,
              independent: bool = False, threads: int | None = None) -> np.ndarray:
    """Exact RMS of the six outputs for many designs at once.

    Parameters
    ----------
    vehicle : HalfCar
        The car (Table 2's by default: ``HalfCar()``).
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch
        (:meth:`~lti.suspension.Suspension.batch`), or one design.
    road : Road or str
        A Road, or an ISO 8608 grade ``"A"``-``"H"`` (geometric mean).
    speed : float
        Vehicle speed, m/s.
    independent : bool
        Independent front and rear road inputs instead of the wheelbase delay.
    threads : int, optional
        Worker threads, see :func:`output_variances`.

    Returns
    -------
    ndarray, shape (N, 6), or (N, 7) with a seat
        RMS in the order of :data:`lti.model.OUTPUTS` (m/s^2, rad/s^2, m, m, N, N), then
        ``seat_acc`` (m/s^2) for a car with a seat (:func:`lti.outputs.raw_columns`); a row of
        ``inf`` marks a design without a reliable stationary RMS (module docstring;
        :func:`diagnose` says why).  ``N = 0`` gives an empty array.

    Raises
    ------
    TypeError
        For a road or flag of the wrong kind.
    ValueError
        For element values of the wrong shape, non-positive or non-finite values, or a
        speed outside the road model's range.

    References
    ----------
    Suspension Performance Analysis of a Half Car Model with a Fluid Inerter: the road
    model, eq (23), and the six outputs of the performance index, eq (24).

    Examples
    --------
    Two designs of ``k | c`` (spring N/m, damper N s/m) on an ISO 8608 class A road at
    10 m/s; the columns are body and pitch acceleration:

    >>> import numpy as np
    >>> from lti import HalfCar, rms_batch
    >>> from lti.suspension import Suspension
    >>> values = np.array([[40e3, 2000.0], [60e3, 3000.0]])
    >>> r = rms_batch(HalfCar(), Suspension.batch("k | c", values, values), "A", 10.0)
    >>> r.shape
    (2, 6)
    >>> print(np.round(r[:, :2], 4))
    [[0.1849 0.1881]
     [0.2254 0.2285]]
    """
    s = as_suspension(designs)
    one_track(vehicle, "lti.rms and lti.rms_batch")
    front, front_params, rear, rear_params = s.arrays()
    road, independent = as_road(road), flag("independent", independent)
    delay = vehicle.input_delay(road, speed)
    groups = design_arrays(vehicle, front, front_params, rear, rear_params,
                           anti_roll=s.anti_roll)
    n = sum(len(g[0]) for g in groups)
    var = np.zeros((n, len(outputs.raw_columns(vehicle.seat is not None, vehicle.kind))))
    for idx, A, E, C, D in groups:
        var[idx] = output_variances(A, E, C, D, road, speed, delay, independent=independent,
                                    threads=threads)
    return np.sqrt(var)


def one_track(vehicle: object, who: str) -> None:
    """Refuse a full car on a path of one road track (its RMS is :mod:`lti.tracks`').

    Parameters
    ----------
    vehicle : object
        The car.
    who : str
        The path, named in the message.

    Raises
    ------
    ValueError
        For a full car.
    """
    if getattr(vehicle, "kind", None) == "full":
        raise InputError(f"{who}: a car on one road track only; a full car's RMS is on two "
                         "(lti.evaluate with Scenario(vehicle=..., coherence=...), or "
                         "lti.tracks.track_rms)")


def as_road(road: Road | str) -> Road:
    """A Road as is, or the ISO 8608 grade named by a string (geometric mean).

    Parameters
    ----------
    road : Road or str
        A Road, or an ISO 8608 grade ``"A"``-``"H"``.

    Returns
    -------
    Road
        ``road`` itself, or :meth:`Road.iso` of the grade.

    Raises
    ------
    TypeError
        If ``road`` is neither.
    ValueError
        For an unknown grade.
    """
    if isinstance(road, Road):
        return road
    if isinstance(road, str):
        return Road.iso(road)
    raise InputTypeError(f"road must be a Road or an ISO 8608 grade 'A'-'H', got {road!r}")


def flag(name: str, value: object) -> bool:
    """``value`` as bool, or TypeError unless it is True or False (no truthy strings).

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    value : object
        The value given (a bool or a numpy bool).

    Returns
    -------
    bool
        ``value`` as a Python bool.

    Raises
    ------
    TypeError
        If ``value`` is not a bool.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise InputTypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def diagnose(vehicle: HalfCar, front: Strut, rear: Strut) -> str:
    """Why a design has no reliable stationary RMS, in the user's terms, naming the limit.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    front, rear : Strut
        The design.

    Returns
    -------
    str
        One sentence: no static stiffness path, no damper, a stiffness beyond the solver's
        range, an unstable or (nearly) undamped mode with its frequency and damping ratio,
        or an ill-conditioned Lyapunov solution.
    """
    for axle, s in (("front", front), ("rear", rear)):
        if not s.network.has_static_stiffness:
            return (f"the {axle} strut {s.network.expression!r} has no static stiffness "
                    "path (no spring reaches across it), so the body can drift: no stationary "
                    "RMS exists")
    if not (front.network.dampers or rear.network.dampers):
        return "no damper in either strut: the undamped modes never settle, no stationary RMS"
    (_, A, *_), = design_arrays(vehicle, front.network, front.vector, rear.network,
                                rear.vector)
    lam = np.linalg.eigvals(A[0])
    mag = np.abs(lam)
    ratio = mag.max() / max(mag.min(), np.finfo(float).tiny)
    seat = vehicle.seat
    fastest = ("" if seat is None or seat.frequency_hz * 2 * np.pi < 0.5 * mag.max() else
               f"; the fastest is the seat on its cushion (seat.stiffness over seat's mass: "
               f"{seat.frequency_hz:.3g} Hz)")
    if ratio > STIFF_MAX:
        return (f"the design is stiff beyond the solver's range: its modes span "
                f"{mag.min():.3g} to {mag.max():.3g} 1/s (ratio {ratio:.2g} > STIFF_MAX = "
                f"{STIFF_MAX:g}){fastest}; an element this stiff or this strongly damped acts "
                "as a rigid link, so model it as one")
    zetas = -lam.real / np.maximum(mag, np.finfo(float).tiny)
    worst = lam[np.argmin(zetas)] if zetas.min() < ZETA_MIN else lam[np.argmax(lam.real)]
    zeta = -worst.real / max(abs(worst), np.finfo(float).tiny)
    if worst.real > 0 and abs(worst.imag) < 1e-9 * abs(worst):
        return (f"the design is unstable (real eigenvalue {worst.real:.3g} 1/s): check the "
                "vehicle and element values")
    if worst.real >= -STAB_TOL * (1 + mag.max()) or zeta < ZETA_MIN:
        what = "an undamped" if abs(zeta) < 1e-14 else "a nearly undamped"
        return (f"the design has {what} mode at {abs(worst.imag) / (2 * np.pi):.4g} Hz "
                f"(eigenvalue {worst.real:.3g} {worst.imag:+.4g}j 1/s, damping ratio "
                f"{zeta:.2g}; the limit is ZETA_MIN = {ZETA_MIN:g}): too little of its energy "
                "is dissipated for a reliable stationary RMS")
    rigid = ("; an element this stiff or this strongly damped acts as a rigid link, so model "
             "it as one") if ratio > STIFF_FALLBACK else ""
    return (f"the Lyapunov solution is ill-conditioned for this design (modes from "
            f"{mag.min():.3g} to {mag.max():.3g} 1/s{fastest}): its estimated error exceeds "
            f"ERROR_MAX = {ERROR_MAX:g} of a variance, so no reliable RMS can be given{rigid}")


def rms(vehicle: HalfCar, suspension: Suspension | str, road: Road | str,
        speed: float, *, independent: bool = False) -> Mapping[str, float]:
    """Exact RMS of the six outputs for one design.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``, or a
        preset's name for its Table 3 values.
    road : Road or str
        A Road, or an ISO 8608 grade ``"A"``-``"H"`` (geometric mean).
    speed : float
        Vehicle speed, m/s.
    independent : bool
        Independent wheel inputs instead of the wheelbase delay.

    Returns
    -------
    dict
        ``{name: rms}`` for :data:`lti.model.OUTPUTS`, SI units (m/s^2, rad/s^2, m, m, N,
        N), and ``seat_acc`` (m/s^2) for a car with a seat.

    Raises
    ------
    UnstableDesignError
        If the design has no reliable stationary RMS; the message says why (:func:`diagnose`).
    TypeError
        For arguments of the wrong kind.
    ValueError
        For bad values (element values, speed).

    References
    ----------
    Suspension Performance Analysis of a Half Car Model with a Fluid Inerter: the half-car
    model, the road model, eq (23), and the outputs of eq (24).

    Examples
    --------
    Layout S1 with Table 3's values on a class A road at 10 m/s:

    >>> from lti import HalfCar, rms
    >>> from lti.suspension import Suspension
    >>> r = rms(HalfCar(), Suspension("S1"), "A", 10.0)
    >>> round(r["body_acc"], 4), round(r["tire_load_front"], 1)
    (0.1446, 142.9)
    """
    from .quarter_car import check_vehicle  # lazy: a vehicle model beside the half car

    check_vehicle(vehicle)
    suspension = as_suspension(suspension)
    front, rear = suspension.front, suspension.rear  # one design (an error for a batch)
    r = rms_batch(vehicle, suspension, road, speed, independent=independent)[0]
    if not np.all(np.isfinite(r)):
        raise UnstableDesignError(
            f"design front={front.network.expression!r} {front.as_dict()}, rear="
            f"{rear.network.expression!r} {rear.as_dict()}: {diagnose(vehicle, front, rear)}")
    return dict(zip(outputs.raw_columns(vehicle.seat is not None, vehicle.kind),
                    (float(x) for x in r)))
