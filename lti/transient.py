"""Exact linear time responses of half-car designs to road events (issue 17).

The model and the input
-----------------------
``x' = A x + E w(t)``, ``y = C x + D w(t)`` with the road elevations ``w = [z_f, z_r]``
(m) of :mod:`lti.model` (the arrays of :func:`lti.norm.design_arrays`, optionally with the
ISO 2631-1 filters of :func:`lti.comfort.append_weighted` appended as states, so the
weighted accelerations are as exact in time as the plain ones).  At speed ``u`` the front
wheel meets ``z_f(t) = z(x0 + u t)`` and the rear wheel ``z_r(t) = z(x0 + u t - L)``, ``x0``
the start of the event's extent and ``L`` the wheelbase; both are evaluated exactly at every
sample time (no rounding of the delay to a whole number of samples).  The state starts at
rest: static equilibrium, zero deviation.

Discretisation: first-order hold, exact
---------------------------------------
Over a step of length ``h`` the input is taken as linear between its samples, and the state
is advanced exactly for that input::

    expm([[A, E, 0], [0, 0, I], [0, 0, 0]] h) = [[Phi, G0, G1], [0, I, h I], [0, 0, I]]
    x_{k+1} = Phi x_k + G0 w_k + G1 (w_{k+1} - w_k) / h

(no Euler step; fast modes are integrated exactly at any step).  The only approximation is
the linear interpolation of the input between samples.

The time grid and its rule (:func:`event_grid`)
-----------------------------------------------
* While a wheel is on the event (front: ``0 <= t <= T_e``, rear: ``tau <= t <= tau + T_e``,
  ``T_e`` = extent / ``u``, ``tau = L/u``) the fine step ``h_e`` is used.  It starts at
  ``min(T_e / 16, h_ring, STEP_MAX)`` and is halved until the input's interpolation error
  ``|z - z_lin|`` on each wheel's window (at every kink and at three points inside every
  interval) is at most :data:`INPUT_TOL` (1e-4) of the event's height.  The output error
  is the response to that interpolation error, ``|dy| <= ||g||_1 max|z - z_lin|`` for the
  impulse response ``g`` of the strictly proper part (the feed-through ``D w`` is exact at
  the samples), so it is of the same relative size or smaller: a smooth bump takes 256
  steps per wheel (``pi^2/4 (h/T_e)^2 <= 1e-4``), a ramp's slope kinks 4096
  (``h/(4 T_e) <= 1e-4``).  ``tests/test_transient.py`` halves the step and measures the
  change.
* Elsewhere the input is constant, so any step is exact; the coarse step
  ``h_c = 2^j h_e <= min(h_ring, STEP_MAX)`` only has to sample the outputs: ``h_ring =
  2 pi / (SAMPLES_PER_PERIOD |lambda|)`` for the fastest mode with damping ratio at most
  :data:`ZETA_RING` (the modes that ring on after the event), so a ringing peak is sampled
  within ``1 - cos(pi / 64) = 0.12 %``.  Its matrices are the fine ones squared ``j``
  times: one batched ``expm`` per group of designs.

Duration, decay and refusals
----------------------------
``duration="auto"`` runs until the rear wheel has left the event and then for
``max(MIN_TAIL, ln(1 / DECAY_FRACTION) / s)`` more, where ``-s`` is the real part of the
slowest eigenvalue of any design in the batch: its envelope has fallen to
:data:`DECAY_FRACTION` (0.1 %).  A design is *unstable* when an eigenvalue has real part
at or above ``-STAB_TOL (1 + max|lambda|)`` (no decay; the criterion of :mod:`lti.norm`),
and *slow* when its decay needs more than :data:`MAX_DECAY_TIME` after the event.  The
batched path marks both (:attr:`EventBatch.status`; unstable rows are NaN, and
:mod:`lti.event_metrics` gives them ``inf`` metrics, as ``rms_batch`` gives ``inf`` rows),
and leaves them out of the auto duration; :func:`event_response` refuses them with
:func:`lti.norm.diagnose`'s reason.  Before anything is integrated, the number of steps and
the memory of the stored states and outputs are estimated; a request beyond
:data:`MAX_STEPS` or :data:`MAX_MEMORY` is refused, naming the limit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import finite_number
from .comfort import append_weighted, check_point
from .events import RoadEvent
from .matrix_exponential import expm
from .model import OUTPUTS
from .network import Network, Strut
from .norm import STAB_TOL, UnstableDesignError, design_arrays, diagnose, flag
from .vehicle import HalfCar

__all__ = ["EventGrid", "EventBatch", "EventResponse", "event_grid", "foh_matrices",
           "simulate_event", "event_response_batch", "event_response", "mode_summary", "ring_rates",
           "INPUT_TOL", "SAMPLES_PER_PERIOD", "ZETA_RING", "STEP_MAX", "DECAY_FRACTION",
           "MIN_TAIL", "MAX_DECAY_TIME", "MAX_STEPS", "MAX_MEMORY"]

#: Largest interpolation error of each wheel's input on the event, relative to its height.
INPUT_TOL = 1e-4
#: Samples per period of the fastest lightly damped mode.
SAMPLES_PER_PERIOD = 64
#: Modes with damping ratio at most this count as ringing (they set the coarse step).
ZETA_RING = 0.5
#: Largest step, s.
STEP_MAX = 0.01
#: Envelope of the slowest mode at the end of an automatic run.
DECAY_FRACTION = 1e-3
#: Shortest automatic run after the rear wheel leaves the event, s (one MTVV window).
MIN_TAIL = 1.0
#: Longest decay after the event a design may need (beyond: status "slow"), s.
MAX_DECAY_TIME = 120.0
#: Most time steps of one run.
MAX_STEPS = 2_000_000
#: Most bytes of stored states and outputs of one run.
MAX_MEMORY = 2**30
#: Most halvings of the fine step.
_MAX_HALVINGS = 40
#: Subintervals per interval in the interpolation-error quadrature.
_SUB = 4


@dataclass(frozen=True, eq=False)
class EventGrid:
    """The sample times of a run and the road inputs at them.

    Attributes
    ----------
    times : ndarray, shape (K,)
        s, from 0.
    coarse : ndarray of bool, shape (K - 1,)
        Whether step ``k`` (from ``times[k]`` to ``times[k+1]``) is a coarse one.
    inputs : ndarray, shape (K, 2)
        Front and rear road elevation at each sample, m.
    fine_step : float
        ``h_e``, the step while a wheel is on the event, s.
    coarse_step : float
        ``h_c = 2^j h_e``, the step where the road is level, s.
    input_error : float
        Largest interpolation error of the two wheels' inputs, relative to the event's
        height (module docstring).
    event_end : float
        When the rear wheel leaves the event, s.
    """

    times: np.ndarray
    coarse: np.ndarray
    inputs: np.ndarray
    fine_step: float
    coarse_step: float
    input_error: float
    event_end: float

    @property
    def squarings(self) -> int:
        """``j`` with ``coarse_step = 2^j fine_step``."""
        return int(round(math.log2(self.coarse_step / self.fine_step)))


def ring_rates(vehicle: HalfCar, front: Network | str, front_params: npt.ArrayLike,
               rear: Network | str, rear_params: npt.ArrayLike, *, weighted: bool = False,
               point: float | None = None) -> np.ndarray:
    """Each design's fastest ringing ``|lambda|``, the rate :func:`event_response_batch` samples.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    front, rear : Network or str
        The networks of the front and the rear struts.
    front_params, rear_params : array_like, shape (N, p_front), (N, p_rear)
        Element values (N/m, N s/m, kg), as for :func:`lti.norm.rms_batch`.
    weighted : bool
        Include the ISO 2631-1 weighting filters' modes.
    point : float, optional
        Body point ahead of the CG, m (implies ``weighted``).

    Returns
    -------
    ndarray, shape (N,)
        1/s; 0 for a design without a mode of damping ratio at most :data:`ZETA_RING`,
        inf for an unstable one.
    """
    point = check_point(vehicle, point)
    weighted = flag("weighted", weighted) or point is not None
    out = np.full(np.atleast_2d(np.asarray(front_params, dtype=float)).shape[0], np.nan)
    for idx, A, E, C, D in design_arrays(vehicle, front, front_params, rear, rear_params):
        if weighted:
            A, E, C, D = append_weighted(A, E, C, D, vehicle, point)
        st, _, rg = mode_summary(A)
        out[idx] = np.where(st, rg, np.inf)
    return out


def mode_summary(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per design: (stable, decay time after the event in s, fastest ringing ``|lambda|``, 1/s).

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices, SI (eigenvalues in 1/s).

    Returns
    -------
    stable : ndarray of bool, shape (N,)
        Every eigenvalue's real part below ``-STAB_TOL (1 + max|lambda|)``.
    decay : ndarray, shape (N,)
        ``ln(1 / DECAY_FRACTION) / s`` for the slowest real part ``-s``; inf if unstable.
    ring : ndarray, shape (N,)
        Largest ``|lambda|`` of the modes with damping ratio at most :data:`ZETA_RING`
        (0 if none).

    Raises
    ------
    ValueError
        If ``A`` has non-finite entries.
    """
    A = np.asarray(A, dtype=float)
    if not np.all(np.isfinite(A)):
        raise ValueError("A has non-finite entries: check the element values")
    lam = np.linalg.eigvals(A)
    mag = np.abs(lam)
    slow = lam.real.max(axis=1)
    stable = slow < -STAB_TOL * (1.0 + mag.max(axis=1))
    with np.errstate(divide="ignore"):
        decay = np.where(stable, math.log(1.0 / DECAY_FRACTION) / np.where(stable, -slow, 1.0),
                         np.inf)
    zeta = -lam.real / np.maximum(mag, np.finfo(float).tiny)
    ring = np.where(zeta <= ZETA_RING, mag, 0.0).max(axis=1)
    return stable, decay, ring


def _segments(T_e: float, tau: float, t_end: float, h: float, m: int):
    """Arithmetic runs ``(first, count, stride)`` of sample indices (units of ``h``): fine
    on both wheels' windows, steps of ``m`` where the input is constant; and the end index."""
    K1 = math.ceil(T_e / h - 1e-9)
    R0 = math.floor(tau / h + 1e-9)
    R1 = math.ceil((tau + T_e) / h - 1e-9)
    K_end = max(math.ceil(t_end / h - 1e-9), 1)
    runs = [(0, K1 + 1, 1)]
    cur = K1
    if R0 > K1:
        n_c = (R0 - K1) // m
        runs += [(cur + m, n_c, m), (cur + m * n_c + 1, R0 - cur - m * n_c, 1)]
        cur = R0
    runs.append((cur + 1, max(R1 - cur, 0), 1))
    cur = max(R1, cur)
    if K_end > cur:
        runs.append((cur + m, -(-(K_end - cur) // m), m))
    return [r for r in runs if r[1] > 0], K_end


def _index_grid(T_e: float, tau: float, t_end: float, h: float, m: int) -> np.ndarray:
    """Sample indices (units of ``h``) up to the first at or after the end."""
    runs, K_end = _segments(T_e, tau, t_end, h, m)
    idx = np.concatenate([first + stride * np.arange(n) for first, n, stride in runs])
    return idx[: np.searchsorted(idx, K_end) + 1]


def _count_steps(T_e: float, tau: float, t_end: float, h: float, m: int) -> int:
    """Number of steps of :func:`_index_grid`, without building it (for the estimate)."""
    runs, K_end = _segments(T_e, tau, t_end, h, m)
    below = sum(min(n, max(0, -(-(K_end - first) // stride))) for first, n, stride in runs)
    return min(below + 1, sum(n for _, n, _ in runs)) - 1


def _input_error(event: RoadEvent, speed: float, wheelbase: float, h: float, T_e: float,
                 tau: float) -> float:
    """Largest ``|z - z_lin|`` of the two wheels' inputs over their windows, relative to the
    event's height scale; at the kinks and at :data:`_SUB` points per interval."""
    x0 = event.extent[0]
    worst = 0.0
    bp = event.breakpoints
    for start, shift in ((0.0, 0.0), (tau, wheelbase)):
        k0, k1 = math.floor(start / h + 1e-9), math.ceil((start + T_e) / h - 1e-9)
        xs = x0 + speed * h * np.arange(k0, k1 + 1) - shift
        zs = event.elevation(xs)
        nodes = np.union1d(xs, bp[(bp > xs[0]) & (bp < xs[-1])])
        q = (nodes[:-1, None] + np.diff(nodes)[:, None] * (np.arange(1, _SUB) / _SUB)).ravel()
        q = np.concatenate([q, nodes])
        worst = max(worst, float(np.abs(event.elevation(q) - np.interp(q, xs, zs)).max()))
    return worst / event.height_scale


def _positive(name: str, value, unit: str) -> float:
    v = finite_number("", name, value, unit)
    if v <= 0:
        raise ValueError(f"{name} must be positive ({unit}), got {value!r}")
    return v


def event_grid(event: RoadEvent, speed: float, wheelbase: float, *, duration: float | str = "auto",
               decay: float = 0.0, ring: float = 0.0, step: float | None = None,
               coarse: bool = True, width: int = 1) -> EventGrid:
    """The time grid of a run, by the rule of the module docstring.

    Parameters
    ----------
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s, positive.
    wheelbase : float
        Distance between the axles, m, positive.
    duration : "auto" or float
        Length of the run, s; ``"auto"``: until ``decay`` after the rear wheel leaves (at
        least :data:`MIN_TAIL`).
    decay : float
        Decay time after the event, s (from :func:`mode_summary`).
    ring : float
        Fastest ringing ``|lambda|``, 1/s (from :func:`mode_summary`).
    step : float, optional
        Fine step, s; default by the rule (halving to :data:`INPUT_TOL`).
    coarse : bool
        Allow coarse steps where the input is constant (False: one uniform step).
    width : int
        Floats stored per sample (designs x (2 states + outputs)) for the memory estimate.

    Returns
    -------
    EventGrid
        The sample times, the road inputs at them and the steps.

    Raises
    ------
    TypeError
        For an event that is not a RoadEvent, or a number or flag of the wrong kind.
    ValueError
        For a bad value; naming :data:`MAX_STEPS` or :data:`MAX_MEMORY` for a run beyond
        them (estimated before anything is integrated).

    Examples
    --------
    >>> from lti.events import Bump
    >>> from lti.transient import event_grid
    >>> g = event_grid(Bump(0.05, 1.0), 5.0, 2.5, ring=60.0)
    >>> print(f"fine step {g.fine_step:.3g} s, rear wheel off at {g.event_end:.3g} s")
    fine step 0.000818 s, rear wheel off at 0.7 s
    """
    if not isinstance(event, RoadEvent):
        raise TypeError(f"event must be a RoadEvent (Bump, Step, ... of lti.events), got "
                        f"{event!r}"[:300])
    speed = _positive("speed", speed, "m/s")
    wheelbase = _positive("wheelbase", wheelbase, "m")
    coarse = flag("coarse", coarse)
    T_e, tau = event.duration(speed), wheelbase / speed
    t_act = tau + T_e
    if isinstance(duration, str) and duration == "auto":
        t_end = t_act + max(MIN_TAIL, decay)
    elif isinstance(duration, str):
        raise ValueError(f"duration must be 'auto' or a positive number of seconds, got "
                         f"{duration!r}")
    else:
        t_end = _positive("duration", duration, "s")
    h_ring = 2 * math.pi / (SAMPLES_PER_PERIOD * ring) if ring > 0 else math.inf
    h_cap = min(h_ring, STEP_MAX)
    def ratio(h):  # the coarse step in fine steps, a power of two
        return 2 ** max(int(math.floor(math.log2(h_cap / h) + 1e-9)), 0) if coarse else 1

    if step is None:
        h, err = min(T_e / 16, h_cap), math.inf
        for _ in range(_MAX_HALVINGS):
            _check_size(T_e, tau, t_end, h, ratio(h), width, event, speed)
            err = _input_error(event, speed, wheelbase, h, T_e, tau)
            if err <= INPUT_TOL:
                break
            h /= 2
        if err > INPUT_TOL:  # unreachable before MAX_STEPS in practice; never silent
            raise ValueError(f"the input of {event}"[:200] + f" cannot be resolved to "
                             f"INPUT_TOL = {INPUT_TOL:g} within {_MAX_HALVINGS} halvings")
    else:
        h = _positive("step", step, "s")
        _check_size(T_e, tau, t_end, h, ratio(h), width, event, speed)
        err = _input_error(event, speed, wheelbase, h, T_e, tau)
    m = ratio(h)
    idx = _index_grid(T_e, tau, t_end, h, m)
    t = idx * h
    x0 = event.extent[0]
    inputs = np.column_stack([event.elevation(x0 + speed * t),
                              event.elevation(x0 + speed * t - wheelbase)])
    return EventGrid(times=t, coarse=np.diff(idx) > 1, inputs=inputs, fine_step=h,
                     coarse_step=m * h, input_error=float(err), event_end=t_act)


def _check_size(T_e, tau, t_end, h, m, width, event, speed) -> None:
    steps = _count_steps(T_e, tau, t_end, h, m)
    what = (f"{event}"[:200] + f" at {speed:g} m/s, {t_end:.3g} s with fine step "
            f"{h:.3g} s")
    if steps > MAX_STEPS:
        raise ValueError(f"the run needs {steps} steps ({what}); at most MAX_STEPS = "
                         f"{MAX_STEPS}: raise the speed, shorten the duration or the event")
    mem = 8 * (steps + 1) * max(width, 1)
    if mem > MAX_MEMORY:
        raise ValueError(f"the run needs about {mem / 2**20:.0f} MiB of states and outputs "
                         f"({steps} steps, {what}); at most MAX_MEMORY = "
                         f"{MAX_MEMORY / 2**20:g} MiB: run fewer designs at a time")


def foh_matrices(A: np.ndarray, E: np.ndarray, h: float,
                 squarings: int = 0) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """First-order-hold step matrices of a batch, and those of ``2^squarings h``.

    Parameters
    ----------
    A : ndarray, shape (N, n, n)
        State matrices.
    E : ndarray, shape (N, n, m)
        Input matrices.
    h : float
        Step, s.
    squarings : int
        The coarse step is ``2^squarings h``.

    Returns
    -------
    fine, coarse : tuple of ndarray
        ``(Phi, G0, G1)`` of shapes (N, n, n), (N, n, m), (N, n, m) for ``h`` and for the
        coarse step: ``x_{k+1} = Phi x_k + G0 w_k + G1 (w_{k+1} - w_k) / h``.
    """
    N, n, mi = E.shape
    Z = np.zeros((N, n + 2 * mi, n + 2 * mi))
    Z[:, :n, :n], Z[:, :n, n:n + mi] = A * h, E * h
    Z[:, n:n + mi, n + mi:] = np.eye(mi) * h
    F = expm(Z)
    Fc = F.copy()
    for _ in range(squarings):
        Fc = Fc @ Fc

    def split(M):
        return M[:, :n, :n], M[:, :n, n:n + mi], M[:, :n, n + mi:]

    return split(F), split(Fc)


def _level_tail(grid: EventGrid) -> int:
    """First sample of the trailing run of equal steps with an exactly constant input."""
    K = grid.times.size
    if K < 2:
        return 0
    same = np.all(grid.inputs[:-1] == grid.inputs[-1], axis=1) & (grid.coarse
                                                                   == grid.coarse[-1])
    breaks = np.flatnonzero(~same)  # step k breaks the run if its start differs
    return int(breaks[-1]) + 1 if breaks.size else 0


def _tail_outputs(phi, d, C, y_level, x, steps: int) -> np.ndarray:
    """Outputs of ``x_{j+1} = phi x_j + d`` for ``steps`` steps after ``x`` (not included).

    Blocks of ``B`` steps: ``y_{b B + j} = C phi^j x_b + C v_j + y_level`` with ``v_j`` the
    response from rest, ``x_{b+1} = phi^B x_b + v_B``; ``C phi^j`` by the row recursion
    (``p n^2`` per step instead of ``n^2`` per step and design in Python), ``phi^B`` by
    squaring.  The same recursion as step by step, regrouped.
    """
    N, p, n = C.shape
    B = 1 << max(0, min(8, (steps - 1).bit_length() - 1))  # a power of two, at most 256
    rows = np.empty((N, B, p, n))
    resp = np.empty((N, B, p))
    r, v = C, np.zeros((N, n, 1))
    for j in range(B):
        r = r @ phi
        v = phi @ v + d
        rows[:, j], resp[:, j] = r, (C @ v)[:, :, 0] + y_level
    phiB = phi
    for _ in range(B.bit_length() - 1):
        phiB = phiB @ phiB
    rows = rows.reshape(N, B * p, n)
    out = np.empty((N, p, -(-steps // B) * B))
    for blk in range(-(-steps // B)):
        out[:, :, blk * B:(blk + 1) * B] = ((rows @ x)[:, :, 0].reshape(N, B, p)
                                            + resp).transpose(0, 2, 1)
        x = phiB @ x + v
    return out[:, :, :steps]


def simulate_event(A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray,
                   grid: EventGrid) -> np.ndarray:
    """Outputs of a batch of linear models on a grid, by the exact first-order hold.

    Step by step where the road changes; on the trailing level stretch (equal steps, the
    input exactly constant) the same recursion regrouped in blocks (:func:`_tail_outputs`).

    Parameters
    ----------
    A, E, C, D : ndarray, shapes (N, n, n), (N, n, 2), (N, p, n), (N, p, 2)
        ``x' = A x + E w``, ``y = C x + D w``, ``w`` the front and rear road elevation (m).
        Every design should be stable over the run (see :func:`mode_summary`).
    grid : EventGrid
        The sample times and the road inputs (:func:`event_grid`).

    Returns
    -------
    ndarray, shape (N, p, K)
        Outputs at ``grid.times``, starting from rest.
    """
    A, E, C, D = (np.asarray(M, dtype=float) for M in (A, E, C, D))
    N, n = A.shape[0], A.shape[1]
    K = grid.times.size
    fine, crs = foh_matrices(A, E, grid.fine_step, grid.squarings)
    s = _level_tail(grid)
    w, dt = grid.inputs, np.diff(grid.times)
    dw = np.diff(w[:s + 1], axis=0) / dt[:s, None]
    drive = np.empty((s + 1, N, n, 1))
    drive[0] = 0.0
    for mats, sel in ((fine, ~grid.coarse[:s]), (crs, grid.coarse[:s])):
        ks = np.flatnonzero(sel)
        if ks.size:  # one BLAS product: (steps, 2) @ (2, N n) for each of G0 and G1
            g0, g1 = (M.transpose(2, 0, 1).reshape(M.shape[2], N * n) for M in mats[1:])
            drive[ks + 1, :, :, 0] = (w[ks] @ g0 + dw[ks] @ g1).reshape(ks.size, N, n)
    phis = (fine[0], crs[0])
    which = grid.coarse.astype(int)
    tmp = np.empty((N, n, 1))
    for k in range(s):
        np.matmul(phis[which[k]], drive[k], out=tmp)
        drive[k + 1] += tmp
    Y = np.empty((N, C.shape[1], K))
    Y[:, :, :s + 1] = C @ drive[:, :, :, 0].transpose(1, 2, 0) + D @ w[:s + 1].T[None]
    if s < K - 1:
        mats = crs if grid.coarse[-1] else fine
        Y[:, :, s + 1:] = _tail_outputs(mats[0], mats[1] @ w[-1][None, :, None], C,
                                        D @ w[-1],
                                        drive[s], K - 1 - s)
    return Y


@dataclass(frozen=True, eq=False)
class EventBatch:
    """Time responses of a batch of designs to one event.

    Attributes
    ----------
    times : ndarray, shape (K,)
        s.
    outputs : tuple of str
        Output names (:data:`lti.model.OUTPUTS`, then the weighted ones if asked).
    values : ndarray, shape (N, p, K)
        SI units (:attr:`units`); NaN rows for unstable designs.
    status : tuple of str
        Per design ``"ok"``, ``"unstable"`` (no decay) or, with ``duration="auto"``,
        ``"slow"`` (decays slower than :data:`MAX_DECAY_TIME`; values valid over the run
        but not decayed).  With a given duration every stable design is ``"ok"``.
    decay_time : ndarray, shape (N,)
        Decay time after the event (module docstring), s; inf if unstable.
    grid : EventGrid
        The grid the run used (steps, road inputs).
    """

    times: np.ndarray
    outputs: tuple
    values: np.ndarray
    status: tuple
    decay_time: np.ndarray
    grid: EventGrid

    @property
    def valid(self) -> np.ndarray:
        """The designs whose responses decay within the run's rule, bool, shape (N,)."""
        return np.array([s == "ok" for s in self.status], dtype=bool)

    @property
    def units(self) -> Mapping[str, str]:
        """The SI unit of each output, by name."""
        return MappingProxyType({n: outputs.unit(n) for n in self.outputs})

    def output(self, name: str) -> np.ndarray:
        """Values of one output.

        Parameters
        ----------
        name : str
            One of :attr:`outputs`.

        Returns
        -------
        ndarray, shape (N, K)
            The output of every design at :attr:`times`, SI.

        Raises
        ------
        ValueError
            For a name that is not an output of the run.
        """
        if name not in self.outputs:
            raise ValueError(f"unknown output {name!r}; the outputs are "
                             f"{', '.join(self.outputs)}")
        return self.values[:, self.outputs.index(name)]


def event_response_batch(vehicle: HalfCar, front: Network | str, front_params: npt.ArrayLike,
                         rear: Network | str, rear_params: npt.ArrayLike, event: RoadEvent,
                         speed: float, *, weighted: bool = False, point: float | None = None,
                         duration: float | str = "auto", step: float | None = None,
                         coarse: bool = True, ring: float | None = None) -> EventBatch:
    """Exact time responses of many designs to one road event, on one common grid.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    front, rear : Network or str
        The networks of the front and the rear struts.
    front_params, rear_params : array_like, shape (N, p_front), (N, p_rear)
        Element values (N/m, N s/m, kg), as for :func:`lti.norm.rms_batch`.
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s.
    weighted : bool
        Append the ISO 2631-1 weighted accelerations (``body_acc_wk``, ``pitch_acc_we``,
        and ``point_acc_wk`` for a ``point``).
    point : float, optional
        Body point ``x`` m ahead of the CG for ``point_acc_wk`` (implies ``weighted``).
    duration : "auto" or float
        Length of the run, s (module docstring).
    step : float, optional
        Fine step, s; default by the rule.
    coarse : bool
        Coarse steps where the input is constant (default True).
    ring : float, optional
        The fastest ringing ``|lambda|`` (1/s) the grid samples, instead of the batch's own
        (:func:`ring_rates`): a grid that depends on nothing but the event, the speed and
        this number, so that a design's response does not depend on the other designs of
        the batch.  Refused if a design rings faster.

    Returns
    -------
    EventBatch
        Every design's outputs on the common grid, and its status (``"ok"``,
        ``"unstable"``, ``"slow"``).

    Raises
    ------
    TypeError
        For a vehicle, event, number or flag of the wrong kind.
    ValueError
        For bad values, or a run beyond :data:`MAX_STEPS` or :data:`MAX_MEMORY`.

    Examples
    --------
    >>> import numpy as np
    >>> from lti import Bump, HalfCar
    >>> from lti.transient import event_response_batch
    >>> values = np.array([[40e3, 2000.0], [60e3, 3000.0]])
    >>> b = event_response_batch(HalfCar(), "k | c", values, "k | c", values,
    ...                          Bump(0.05, 1.0), 5.0)
    >>> b.status
    ('ok', 'ok')
    >>> print(np.round(np.abs(b.output("body_acc")).max(axis=1), 3))
    [4.176 6.5  ]
    """
    if not isinstance(vehicle, HalfCar):
        raise TypeError(f"vehicle must be a HalfCar, got {vehicle!r}"[:300])
    ring_at = ring
    weighted = flag("weighted", weighted)
    point = check_point(vehicle, point)
    weighted = weighted or point is not None
    names = outputs.solved_columns(point) if weighted else OUTPUTS
    groups = []
    for idx, A, E, C, D in design_arrays(vehicle, front, front_params, rear, rear_params):
        if weighted:
            A, E, C, D = append_weighted(A, E, C, D, vehicle, point)
        groups.append((idx, A, E, C, D, *mode_summary(A)))
    N = sum(len(g[0]) for g in groups)
    stable = np.zeros(N, dtype=bool)
    decay = np.full(N, np.inf)
    rings = np.zeros(N)
    for idx, *_, st, dec, rg in groups:
        stable[idx], decay[idx], rings[idx] = st, dec, rg
    # a decay beyond MAX_DECAY_TIME matters only when the run's length follows the decay
    slow = stable & (decay > MAX_DECAY_TIME) & (isinstance(duration, str))
    live = stable & ~slow
    width = sum(len(g[0]) * (2 * g[1].shape[1] + len(names)) for g in groups)
    fastest = float(rings[stable].max()) if stable.any() else 0.0
    if ring_at is not None:
        ring_at = finite_number("", "ring", ring_at, "1/s")
        if ring_at < 0:
            raise ValueError(f"ring must be at least 0 (1/s), got {ring_at!r}")
        if fastest > ring_at * (1 + 1e-12):
            raise ValueError(f"ring must be at least the batch's fastest ringing |lambda|, "
                             f"{fastest:.6g} 1/s, got {ring_at!r}")
        fastest = ring_at
    grid = event_grid(event, speed, vehicle.wheelbase, duration=duration,
                      decay=float(decay[live].max()) if live.any() else 0.0,
                      ring=fastest, step=step, coarse=coarse, width=width)
    values = np.full((N, len(names), grid.times.size), np.nan)
    for idx, A, E, C, D, st, *_ in groups:
        if st.any():
            values[idx[st]] = simulate_event(A[st], E[st], C[st], D[st], grid)
    status = tuple("unstable" if not s else "slow" if w else "ok"
                   for s, w in zip(stable, slow))
    return EventBatch(times=grid.times, outputs=names, values=values, status=status,
                      decay_time=decay, grid=grid)


@dataclass(frozen=True, eq=False)
class EventResponse:
    """The time response of one design to one event (SI units).

    Attributes
    ----------
    times : ndarray, shape (K,)
        s.
    outputs : Mapping[str, ndarray]
        Output name -> values at ``times`` (:attr:`units`).
    units : Mapping[str, str]
        Output name -> its SI unit.
    batch : EventBatch
        The same run as a batch of one design (for :mod:`lti.event_metrics`).
    """

    times: np.ndarray
    outputs: Mapping
    units: Mapping
    batch: EventBatch

    @property
    def fine_step(self) -> float:
        """Step on the event, s."""
        return self.batch.grid.fine_step

    @property
    def coarse_step(self) -> float:
        """Step where the road is level, s."""
        return self.batch.grid.coarse_step


def event_response(vehicle: HalfCar, front: Strut, rear: Strut, event: RoadEvent,
                   speed: float, *, weighted: bool = False, point: float | None = None,
                   duration: float | str = "auto", step: float | None = None,
                   ring: float | None = None) -> EventResponse:
    """Exact time response of one design to a road event.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    front, rear : Strut
        The design.
    event : RoadEvent
        The road event (:mod:`lti.events`).
    speed : float
        Vehicle speed, m/s.
    weighted : bool
        Add the ISO 2631-1 weighted accelerations (``body_acc_wk``, ``pitch_acc_we``).
    point : float, optional
        Body point ahead of the CG, m, for ``point_acc_wk`` (implies ``weighted``).
    duration : "auto" or float
        Length of the run, s; ``"auto"`` until the response has decayed (module docstring).
    step : float, optional
        Fine step, s; default by the rule of :func:`event_grid`.
    ring : float, optional
        The ringing rate the grid samples, 1/s (:func:`event_response_batch`).

    Returns
    -------
    EventResponse
        The outputs at the sample times, SI.

    Raises
    ------
    TypeError
        For a strut, vehicle or event of the wrong kind.
    ValueError
        For bad values, or a run beyond :data:`MAX_STEPS` or :data:`MAX_MEMORY`.
    UnstableDesignError
        If the design's response does not decay (:func:`lti.norm.diagnose` says why) or
        decays slower than :data:`MAX_DECAY_TIME`.

    Examples
    --------
    Layout S1 over a 5 cm, 1 m smooth bump at 5 m/s:

    >>> import numpy as np
    >>> from lti import LAYOUTS, Bump, HalfCar, event_response
    >>> s1 = LAYOUTS["S1"]
    >>> r = event_response(HalfCar(), s1.front, s1.rear, Bump(0.05, 1.0), 5.0)
    >>> round(float(np.abs(r.outputs["body_acc"]).max()), 3), r.units["body_acc"]
    (2.513, 'm/s^2')
    """
    for axle, s in (("front", front), ("rear", rear)):
        if not isinstance(s, Strut):
            raise TypeError(f"{axle} must be a Strut, got {s!r}"[:300])
    b = event_response_batch(vehicle, front.network, front.vector, rear.network, rear.vector,
                             event, speed, weighted=weighted, point=point, duration=duration,
                             step=step, ring=ring)
    if b.status[0] == "unstable":
        raise UnstableDesignError(f"the design's response to the event does not decay: "
                                  f"{diagnose(vehicle, front, rear)}")
    if b.status[0] == "slow":
        raise UnstableDesignError(
            f"the design's response decays too slowly: it needs {b.decay_time[0]:.3g} s after "
            f"the event to fall to DECAY_FRACTION = {DECAY_FRACTION:g}; at most "
            f"MAX_DECAY_TIME = {MAX_DECAY_TIME:g} s")
    outputs = MappingProxyType({n: b.values[0, i] for i, n in enumerate(b.outputs)})
    return EventResponse(times=b.times, outputs=outputs, units=b.units, batch=b)
