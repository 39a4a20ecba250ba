"""Two road tracks under the full car: exact stationary RMS with their coherence and delay.

The left and the right track are ``s + a`` and ``s - a``: independent symmetric and
antisymmetric parts, each eq (23)'s shaping filter followed by its coherence filter
(:func:`lti.coherence.shaping_filters`).  Each part drives the front wheels now and the rear
wheels ``tau = (a + b)/v`` later (the same noise), so the augmented system is
``x' = A x + B1 w(t) + B2 w(t - tau)`` with ``w = [w_s, w_a]``, and its covariance is exact
by :func:`lti.norm.delayed_covariance` (``P = P0 + e^{A tau} X + X^T e^{A^T tau}``); with
independent front and rear inputs ``P = P0``.

The rear wheels are taken to run in the front wheels' paths: exact for equal tracks; with
``track_front != track_rear`` the coherence uses their mean (said by
:func:`track_width`).

:func:`track_rms` is the reference (one design, scipy's solvers); :func:`track_variances`
is the batched path every verb uses.  The two parts are independent, so each output's
variance is the symmetric part's plus the antisymmetric part's; each part is a two-input
problem of :func:`lti.norm.output_variances` (front now, rear ``tau`` later, one noise)
once its coherence filter is written into the car as states of its own (two copies, the
front and the rear wheels'), so the batched eigen-solver with its checks and fallback
serves the full car unchanged.  A gain filter (the identical, independent and constant
models) adds no state.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from . import outputs
from .coherence import Coherence, shaping_filters
from .errors import InputTypeError
from .full_car import FullCar
from .model import build_model
from .norm import as_road, delayed_covariance, output_variances
from .road import Road
from .suspension import Suspension, as_suspension

__all__ = ["augment_tracks", "road_chains", "road_parts", "with_chains", "track_rms",
           "track_variances", "track_width", "WHEEL_MIX", "SYMMETRY_FLOOR", "parity_of"]



def parity_of(names: Sequence[str], car: FullCar) -> tuple[str, ...]:
    """Which road parts each output of a full car has (left-right symmetric by construction).

    Parameters
    ----------
    names : sequence of str
        Solved output names (:func:`lti.outputs.solved_columns`).
    car : FullCar
        The car (its seat position: on the centreline the seat point is heave and pitch
        only).

    Returns
    -------
    tuple of str
        ``"s"`` (the symmetric part only), ``"a"`` (the antisymmetric only) or ``"m"``
        (both), per name.
    """
    def one(name: str) -> str:
        p = outputs.REGISTRY[name].parity  # each output's parity is its registry entry's
        return ("s" if car.seat_y == 0 else "m") if p == "seat" else p
    return tuple(one(n) for n in names)

#: Below this fraction of the other part's variance (with a unit filter for a part of zero
#: spectrum) a part's is zero.  The car is left-right symmetric, so an output either has
#: both parts (a corner's travel) or only one (roll has no symmetric part, heave and pitch
#: no antisymmetric one); the missing one comes out as rounding, 1e-30 to 1e-18 of the
#: other (the weighting filters' states make it larger).  Zeroing a part this small moves
#: a sum of both by at most 1e-12 of itself; it matters where the other part is not added
#: (roll on identical tracks: exactly 0, not a rounding residue that J would divide by).
SYMMETRY_FLOOR = 1e-12

#: The wheels' road inputs from the parts ``[s_front, s_rear, a_front, a_rear]``:
#: left = ``s + a``, right = ``s - a`` (rows fl, fr, rl, rr).
WHEEL_MIX = np.array([[1.0, 0.0, 1.0, 0.0], [1.0, 0.0, -1.0, 0.0],
                      [0.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, -1.0]])


def track_width(car: FullCar) -> float:
    """The width the coherence uses: the mean of the front and the rear track, m.

    Parameters
    ----------
    car : FullCar
        The car.

    Returns
    -------
    float
        ``(t_f + t_r)/2``, m (the rear wheels taken in the front wheels' paths).
    """
    return (car.track_front + car.track_rear) / 2


def _chain(road: Road, speed: float, tf) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """eq (23)'s filter then ``tf``, in series: ``(A, B, c)`` with output ``c . state``."""
    alpha, sigma = road.pole(speed), road.gain(speed)
    from scipy.signal import tf2ss  # lazy: only a full car's filters need scipy.signal

    num, den = tf
    if len(den) == 1:  # a gain (tf2ss would give it a spurious state at 0)
        return np.array([[-alpha]]), np.array([sigma]), np.array([num[-1] / den[0]])
    Ah, Bh, Ch, Dh = tf2ss(num, den)
    m = Ah.shape[0]
    A = np.zeros((m + 1, m + 1))
    A[0, 0] = -alpha
    A[1:, 1:], A[1:, :1] = Ah, Bh
    B = np.zeros(m + 1)
    B[0] = sigma
    return A, B, np.concatenate([Dh.ravel(), Ch.ravel()])


def augment_tracks(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray, road: Road,
                   speed: float, coherence: Coherence,
                   track: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Append the two parts' road filters (front and delayed rear copies) to a full car.

    Parameters
    ----------
    A, E, C, D : ndarray
        One design's full-car model driven by the four wheels' road elevations (m), shapes
        ``(n, n)``, ``(n, 4)``, ``(p, n)``, ``(p, 4)``.
    road : Road
        The road of both tracks (eq 22 and 23).
    speed : float
        Forward speed, m/s.
    coherence : Coherence
        The tracks' coherence.
    track : float
        The width the coherence uses, m.

    Returns
    -------
    Aa : ndarray, shape (n + r, n + r)
        States ``[x, s_front, s_rear, a_front, a_rear]`` (the antisymmetric ones absent
        for identical tracks).
    B1, B2 : ndarray, shape (n + r, k)
        Unit-intensity noises of the parts now (front) and ``tau`` later (rear), ``k`` the
        number of parts (1 or 2).
    Ca : ndarray, shape (p, n + r)
        The outputs on the augmented state.
    """
    Ar, B1, B2, U, _ = road_chains(road, speed, coherence, track, A.shape[0])
    Aa, Ca = with_chains(A, E, C, D, Ar, U)
    return Aa, B1, B2, Ca


def with_chains(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray, Ar: np.ndarray,
                U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A full car driven through :func:`road_chains`' states instead of its road inputs.

    Parameters
    ----------
    A, E, C, D : ndarray
        One design's model driven by the four wheels' road elevations (m), shapes
        ``(n, n)``, ``(n, 4)``, ``(p, n)``, ``(p, 4)``.
    Ar, U : ndarray
        :func:`road_chains`' chain dynamics and wheels' roads, after ``n`` states.

    Returns
    -------
    Aa : ndarray, shape (N, N)
        The car and the chains: the car's ``A`` and its road input ``E U``.
    Ca : ndarray, shape (p, N)
        The outputs on the augmented state, ``[C, 0] + D U``.
    """
    n = A.shape[0]
    Aa = Ar.copy()
    Aa[:n, :n] = A
    Aa[:n] += E @ U
    Ca = D @ U
    Ca[:, :n] += C
    return Aa, Ca


def road_parts(coherence: Coherence, track: float, speed: float) -> list[tuple[int, tuple]]:
    """The road parts of nonzero spectrum, each with its own index and coherence filter.

    Parameters
    ----------
    coherence : Coherence
        The tracks' coherence.
    track : float
        The width the coherence uses, m.
    speed : float
        Forward speed, m/s.

    Returns
    -------
    list of (int, (num, den))
        ``(0, filter)`` for the symmetric part, ``(1, filter)`` for the antisymmetric one
        (:func:`lti.coherence.shaping_filters`), the ones of zero spectrum left out:
        ``gamma = 1`` leaves the symmetric part alone, ``gamma = -1`` the antisymmetric.
    """
    return [(i, tf) for i, tf in enumerate(shaping_filters(coherence, track, speed))
            if np.any(tf[0])]


def road_chains(road: Road, speed: float, coherence: Coherence, track: float,
                n: int = 0) -> tuple:
    """The road parts' chains (eq 23's filter, then the coherence filter), after ``n`` states.

    Parameters
    ----------
    road : Road
        The road of both tracks.
    speed : float
        Forward speed, m/s.
    coherence : Coherence
        The tracks' coherence.
    track : float
        The width the coherence uses, m.
    n : int, default 0
        The states before the chains (the car's).

    Returns
    -------
    A : ndarray, shape (n + r, n + r)
        The chains' dynamics in the last ``r`` rows and columns (the first ``n`` zero):
        per part, the front then the rear copy, each its road filter's state then its
        coherence filter's.
    B1, B2 : ndarray, shape (n + r, k)
        Unit-intensity noise of each part's front and rear (``tau`` later) copy.
    U : ndarray, shape (4, n + r)
        The four wheels' road elevations (fl, fr, rl, rr, m) on the state.
    starts : list of int
        Where each copy's chain starts (its road filter's state), ``2 k`` of them.
    """
    chains = [(i, _chain(road, speed, tf)) for i, tf in road_parts(coherence, track, speed)]
    k = len(chains)
    N = n + 2 * sum(c[0].shape[0] for _, c in chains)
    Aa, B1, B2 = np.zeros((N, N)), np.zeros((N, k)), np.zeros((N, k))
    Y = np.zeros((4, N))  # the parts' outputs [s_f, s_r, a_f, a_r] on the state
    start, starts = n, []
    for j, (part, (Ac, Bc, cc)) in enumerate(chains):
        for copy, Bn in enumerate((B1, B2)):
            sl = slice(start, start + Ac.shape[0])
            Aa[sl, sl], Bn[sl, j] = Ac, Bc
            Y[2 * part + copy, sl] = cc
            starts.append(start)
            start += Ac.shape[0]
    return Aa, B1, B2, WHEEL_MIX @ Y, starts


def track_rms(car: FullCar, suspension: Suspension | str, road: Road | str = "A",
              speed: float = 10.0, coherence: Coherence | str = "identical",
              independent: bool = False) -> dict[str, float]:
    """The exact RMS of a full car's raw outputs on two road tracks.

    Parameters
    ----------
    car : FullCar
        The car.
    suspension : Suspension or str
        One design (each axle's values on both of its corners), or a preset's name.
    road : Road or str, default "A"
        The road of both tracks (an ISO 8608 grade or a :class:`lti.road.Road`).
    speed : float, default 10.0
        Forward speed, m/s.
    coherence : Coherence or str, default "identical"
        The tracks' coherence (a :class:`lti.coherence.Coherence` or its model's name).
    independent : bool, default False
        Independent front and rear inputs instead of the wheelbase delay.

    Returns
    -------
    dict of str to float
        ``{output: RMS}`` in :attr:`FullCar.outputs` order (m/s^2, rad/s^2, m, N).
    """
    if not isinstance(car, FullCar):
        raise InputTypeError(f"car must be a FullCar, got {type(car).__name__}")
    coh = Coherence(coherence) if isinstance(coherence, str) else coherence
    s = as_suspension(suspension)
    m = build_model(car, s.front.network, s.front.vector, s.rear.network, s.rear.vector,
                    anti_roll=s.anti_roll)
    rd = as_road(road)
    Aa, B1, B2, Ca = augment_tracks(m.A[0], m.E[0], m.C[0], m.D[0], rd, speed, coh,
                                    track_width(car))
    P = delayed_covariance(Aa, B1, B2, rd.delay(car.a + car.b, speed), independent)
    var = np.einsum("pi,ij,pj->p", Ca, P, Ca)
    return dict(zip(car.outputs, np.sqrt(np.maximum(var, 0.0)).tolist()))


def _with_filter(A, E, C, D, mix: np.ndarray,
                 tf) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The car driven by one part's road elevation (front, rear) through its coherence
    filter ``tf``: the filter's two copies appended to the state (none for a gain)."""
    num, den = tf
    Ef, Df = E @ mix, D @ mix  # (N, n, 2), (N, p, 2): the part's front and rear inputs
    if len(den) == 1:
        g = num[-1] / den[0]
        return A, g * Ef, C, g * Df
    from scipy.signal import tf2ss  # lazy: as in _chain

    Ah, Bh, Ch, Dh = tf2ss(num, den)
    Ch, Bh, d, m = Ch.ravel(), Bh.ravel(), float(Dh.ravel()[0]), Ah.shape[0]
    N, n, p = A.shape[0], A.shape[1], C.shape[1]
    Aa = np.zeros((N, n + 2 * m, n + 2 * m))
    Ea = np.zeros((N, n + 2 * m, 2))
    Ca = np.zeros((N, p, n + 2 * m))
    Aa[:, :n, :n], Ca[:, :, :n] = A, C
    for j in range(2):  # the front copy, then the rear one
        sl = slice(n + j * m, n + (j + 1) * m)
        Aa[:, sl, sl] = Ah
        Aa[:, :n, sl] = Ef[:, :, j, None] * Ch
        Ca[:, :, sl] = Df[:, :, j, None] * Ch
        Ea[:, sl, j] = Bh
    Ea[:, :n] = d * Ef
    return Aa, Ea, Ca, d * Df


def track_variances(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray,
                    roads: Sequence[Road], speeds: npt.ArrayLike, delays: npt.ArrayLike,
                    coherence: Coherence | None, track: float, *,
                    independent: bool = False,
                    parity: Sequence[str] | None = None) -> np.ndarray:
    """Output variances of a batch of full cars on R road conditions, both tracks.

    Parameters
    ----------
    A, E, C, D : ndarray
        The cars' models driven by the four wheels' road elevations (m, :data:`WHEEL_MIX`
        rows), shapes ``(N, n, n)``, ``(N, n, 4)``, ``(N, p, n)``, ``(N, p, 4)``.
    roads : sequence of Road
        The R roads (both tracks the same grade).
    speeds : sequence of float
        The R speeds, m/s.
    delays : array_like, shape (R,)
        The rear wheels' delay ``(a + b)/u`` of each condition, s.
    coherence : Coherence or None
        The tracks' coherence (None: :data:`lti.coherence.DEFAULT`).
    track : float
        The width the coherence uses, m (:func:`track_width`).
    independent : bool, default False
        Independent front and rear inputs instead of the wheelbase delay.
    parity : sequence of str, optional
        Per output row, which parts it has (:func:`parity_of`): ``"s"`` the symmetric
        only (heave, pitch), ``"a"`` the antisymmetric only (roll), ``"m"`` both; the part
        a row cannot have is then exactly 0.  Without it, :data:`SYMMETRY_FLOOR` decides.

    Returns
    -------
    ndarray, shape (N, R, p)
        Variances (output units squared); ``inf`` over every condition of a design without a
        reliable stationary RMS (as :func:`lti.norm.output_variances`).
    """
    N, p, R = A.shape[0], C.shape[1], len(roads)
    coherence = Coherence.parse(coherence)
    speeds = np.broadcast_to(np.asarray(speeds, dtype=float), (R,))
    var = np.zeros((N, R, p))
    delays = np.broadcast_to(np.asarray(delays, dtype=float), (R,))
    unit = (np.array([1.0]), np.array([1.0]))
    for r, (road, speed) in enumerate(zip(roads, speeds)):
        parts = []
        for part, tf in enumerate(shaping_filters(coherence, track, speed)):
            given = bool(np.any(tf[0]))  # a part of zero spectrum is solved for its scale
            Ap, Ep, Cp, Dp = _with_filter(A, E, C, D, WHEEL_MIX[:, 2 * part:2 * part + 2],
                                          tf if given else unit)
            parts.append((given, output_variances(Ap, Ep, Cp, Dp, road, float(speed),
                                                  delays[r], independent=independent)))
        (gs, vs), (ga, va) = parts
        # an output one part cannot move comes out as rounding: zeroed by its parity, or
        # without one by SYMMETRY_FLOOR
        if parity is not None:
            vs = np.where(np.asarray([k == "a" for k in parity]), 0.0, vs)
            va = np.where(np.asarray([k == "s" for k in parity]), 0.0, va)
        with np.errstate(invalid="ignore"):
            vs = np.where(vs <= SYMMETRY_FLOOR * va, 0.0, vs)
            va = np.where(va <= SYMMETRY_FLOOR * vs, 0.0, va)
        var[:, r] = gs * vs + ga * va
    var[~np.all(np.isfinite(var), axis=(1, 2))] = np.inf
    return var
