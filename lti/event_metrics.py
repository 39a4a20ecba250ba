"""Metrics of the response to a road event (issue 17), batched over designs.

From an :class:`lti.transient.EventBatch` (times ``t``, outputs ``y``, SI units), every
number over the batch's measurement period ``[0, window]``
(:attr:`lti.transient.EventBatch.window`, the whole run without one;
:func:`lti.transient.measurement_period` gives the one window of a comparison, ISO
2631-1's measurement period), whatever the run's length:

* every output: the peak ``max |y|`` and the peak-to-peak ``max y - min y``, of the
  continuous response where the run gives its extrema
  (:attr:`lti.transient.EventBatch.extrema`; the samples' for the nonlinear simulator);
* every weighted acceleration ``a_w`` (``body_acc_wk``, ``pitch_acc_we``, ``point_acc_wk``):
  the vibration dose value ``VDV = (int a_w^4 dt)^(1/4)`` (m/s^1.75; rad/s^1.75 for
  pitch; ISO 2631-1 clause 6.3.2),
  the maximum transient vibration value ``MTVV = max_t0 a_w(t0)`` of the running RMS with
  integration time 1 s (ISO 2631-1 clause 6.3.1), and the crest factor ``max|a_w| / RMS``
  with the RMS over the measurement period (clause 6.2.1: a crest factor depends on the
  period it is taken over, so one period for every design compared);
* each strut's largest compression and extension from the static position (positive
  metres; compression is ``-travel``), and whether the compression reaches a given travel
  limit (the bump stop);
* each tyre's smallest and largest dynamic load, and lift-off: the dynamic load below minus
  the static wheel load (:attr:`lti.vehicle.HalfCar.wheel_loads`);
* the settling time: the last sample time at which any chosen output is outside
  :data:`SETTLE_FRACTION` (5 %) of its own peak (inf if the measurement period ends
  outside); :func:`after_window` says how much is left after the period.

After a lift-off or a bump-stop contact the linear model no longer describes the car (a
tyre cannot pull on the road, a bump stop is a stiff nonlinear spring), so its numbers are
not physical; :attr:`EventMetrics.linear_valid` says so per design.

The running RMS uses the linear integration form of clause 6.3.1,
``a_w(t0) = [1/tau int_{t0 - tau}^{t0} a_w^2 dt]^(1/2)``, ``tau = 1 s``, not the
exponential one: it is the form the clause writes out for the MTVV, it equals the RMS of a
steady periodic signal whose period divides ``tau`` (the exponential form weights the whole
history by ``e^{-(t0 - t)/tau}`` and lags and smooths a transient), and on the sampled
record it is exact for the trapezoidal model of ``a_w^2`` (the integral at ``t0 - tau`` is
taken inside its interval, not rounded to a sample).  The signal is zero before the run
(the car starts at rest), so the first second's windows count the quiet start.

Integrals are trapezoidal over the (non-uniform) sample times, the window's end its last
sample.  A design whose :attr:`~lti.transient.EventBatch.status` is not ``"ok"`` (unstable;
in the nonlinear simulator also ``"slow"``)
gets ``inf`` in every number and ``linear_valid = False``, as ``rms_batch`` gives ``inf``
rows, so an optimiser discards it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import finite_number
from .errors import InputError, InputTypeError
from .rendering import Result
from .transient import EventBatch, EventResponse

if TYPE_CHECKING:  # pragma: no cover - for type checkers only (the verb imports them lazily)
    from .scenario import Scenario
    from .suspension import Suspension
    from .vehicle import HalfCar

__all__ = ["event", "EventResult", "EventRow", "car_names", "MODELS", "RING_NOTE", "WORDS",
           "EventMetrics", "event_metrics", "runs_metrics", "merge_metrics", "after_window",
           "peak", "peak_to_peak", "vdv", "running_rms",
           "mtvv", "crest_factor", "settling_time", "weighted_signal", "shock_measures",
           "weighting_settle_time", "static_wheel_loads", "flight_simulated",
           "MTVV_WINDOW", "SETTLE_FRACTION", "CREST_LIMIT", "MTVV_RATIO_LIMIT",
           "VDV_RATIO_LIMIT"]

#: Integration time of the running RMS for the MTVV, s (ISO 2631-1 clause 6.3.1).
MTVV_WINDOW = 1.0
#: Band around zero, as a fraction of each output's peak, for the settling time.
SETTLE_FRACTION = 0.05
#: ISO 2631-1 clause 6.2.1: above this crest factor the basic (RMS) method may
#: underestimate the effect of shocks.
CREST_LIMIT = 9.0
#: ISO 2631-1 clause 6.3.3: above MTVV / a_w = 1.5 the additional methods are to be used.
MTVV_RATIO_LIMIT = 1.5
#: ISO 2631-1 clause 6.3.3: above VDV / (a_w T^(1/4)) = 1.75 likewise.
VDV_RATIO_LIMIT = 1.75


def _signal(t: npt.ArrayLike, y: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.diff(t) > 0):
        raise InputError(f"t must be at least 2 strictly increasing times (s), got shape "
                         f"{t.shape}")
    if y.shape[-1:] != t.shape:
        raise InputError(f"the last axis of the signal must match t ({t.size} samples), got "
                         f"shape {y.shape}")
    return t, y


def peak(y: npt.ArrayLike) -> np.ndarray:
    """Largest ``|y|`` over the last axis (time).

    Parameters
    ----------
    y : array_like, shape (..., K)
        Signals sampled in time, any unit.

    Returns
    -------
    ndarray, shape (...)
        The peak, in the signal's unit.

    Examples
    --------
    >>> float(peak([1.0, -3.0, 2.0]))
    3.0
    """
    return np.abs(np.asarray(y, dtype=float)).max(axis=-1)


def peak_to_peak(y: npt.ArrayLike) -> np.ndarray:
    """``max y - min y`` over the last axis (time).

    Parameters
    ----------
    y : array_like, shape (..., K)
        Signals sampled in time, any unit.

    Returns
    -------
    ndarray, shape (...)
        The peak-to-peak value, in the signal's unit.

    Examples
    --------
    >>> float(peak_to_peak([1.0, -3.0, 2.0]))
    5.0
    """
    y = np.asarray(y, dtype=float)
    return y.max(axis=-1) - y.min(axis=-1)


def vdv(t: npt.ArrayLike, a: npt.ArrayLike) -> np.ndarray:
    """Vibration dose value ``(int a^4 dt)^(1/4)`` over the run (trapezoidal).

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s, strictly increasing.
    a : array_like, shape (..., K)
        Weighted acceleration, m/s^2 (rad/s^2).

    Returns
    -------
    ndarray, shape (...)
        m/s^1.75 (rad/s^1.75).

    Raises
    ------
    ValueError
        If ``t`` is not at least 2 strictly increasing times or the last axis of ``a``
        does not match it.

    References
    ----------
    ISO 2631-1:1997, clause 6.3 (additional evaluation methods).

    Examples
    --------
    A unit sine over 2 s has ``VDV = (3/8 * 2)^(1/4) = 0.9306`` m/s^1.75:

    >>> t = np.linspace(0.0, 2.0, 2001)
    >>> round(float(vdv(t, np.sin(2 * np.pi * 5.0 * t))), 4)
    0.9306
    """
    t, a = _signal(t, a)
    return np.trapezoid(a**4, t, axis=-1) ** 0.25


def _integral_at(t: np.ndarray, q: np.ndarray, F: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``int_{t0}^{s} q dt`` for the piecewise-linear ``q`` (zero before ``t0``), at ``s``."""
    i = np.clip(np.searchsorted(t, s, side="right") - 1, 0, t.size - 2)
    d = np.clip(s - t[i], 0.0, None)
    h = t[i + 1] - t[i]
    val = F[..., i] + q[..., i] * d + (q[..., i + 1] - q[..., i]) * d**2 / (2 * h)
    return np.where(s >= t[0], val, 0.0)


def running_rms(t: npt.ArrayLike, a: npt.ArrayLike, window: float = MTVV_WINDOW) -> np.ndarray:
    """Running RMS ``[1/tau int_{t0 - tau}^{t0} a^2 dt]^(1/2)`` at every sample ``t0``.

    Linear integration (ISO 2631-1 clause 6.3.1; module docstring); ``a`` is zero before
    ``t[0]``.

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s, strictly increasing (not necessarily uniform).
    a : array_like, shape (..., K)
        Weighted acceleration, m/s^2 (rad/s^2), or any signal.
    window : float, default 1.0
        Integration time ``tau``, s (positive; :data:`MTVV_WINDOW`).

    Returns
    -------
    ndarray, shape (..., K)
        In the unit of ``a``.

    Raises
    ------
    TypeError
        If ``window`` is not a real number.
    ValueError
        For bad times or shapes (as :func:`vdv`), or a ``window`` that is not positive and
        finite.

    References
    ----------
    ISO 2631-1:1997, clause 6.3 (additional evaluation methods).
    """
    t, a = _signal(t, a)
    tau = finite_number("", "window", window, "s")
    if tau <= 0:
        raise InputError(f"window must be positive (s), got {window!r}")
    q = a**2
    F = np.concatenate([np.zeros(q.shape[:-1] + (1,)),
                        np.cumsum((q[..., 1:] + q[..., :-1]) / 2 * np.diff(t), axis=-1)],
                       axis=-1)
    inside = F - _integral_at(t, q, F, t - tau)
    return np.sqrt(np.clip(inside, 0.0, None) / tau)


def mtvv(t: npt.ArrayLike, a: npt.ArrayLike, window: float = MTVV_WINDOW) -> np.ndarray:
    """Maximum transient vibration value: the largest :func:`running_rms`.

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s, strictly increasing.
    a : array_like, shape (..., K)
        Weighted acceleration, m/s^2 (rad/s^2).
    window : float, default 1.0
        Integration time of the running RMS, s (:data:`MTVV_WINDOW`).

    Returns
    -------
    ndarray, shape (...)
        MTVV, in the unit of ``a``.

    Raises
    ------
    TypeError, ValueError
        As :func:`running_rms`.

    References
    ----------
    ISO 2631-1:1997, clause 6.3 (additional evaluation methods).

    Examples
    --------
    The 1 s running RMS of a unit 5 Hz sine settles at ``1/sqrt(2)``:

    >>> t = np.linspace(0.0, 2.0, 2001)
    >>> round(float(mtvv(t, np.sin(2 * np.pi * 5.0 * t))), 4)
    0.7071
    """
    return running_rms(t, a, window).max(axis=-1)


def crest_factor(t: npt.ArrayLike, a: npt.ArrayLike) -> np.ndarray:
    """``max|a| / RMS(a)`` over the whole run (RMS by the trapezoid rule).

    An identically zero signal has crest factor 0.

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s, strictly increasing.
    a : array_like, shape (..., K)
        Weighted acceleration, m/s^2 (rad/s^2).

    Returns
    -------
    ndarray, shape (...)
        Crest factor, dimensionless.

    Raises
    ------
    ValueError
        For bad times or shapes (as :func:`vdv`).

    References
    ----------
    ISO 2631-1:1997, clause 6.2.1.

    Examples
    --------
    >>> t = np.linspace(0.0, 2.0, 2001)
    >>> round(float(crest_factor(t, np.sin(2 * np.pi * 5.0 * t))), 4)  # sqrt(2)
    1.4142
    """
    t, a = _signal(t, a)
    rms = np.sqrt(np.trapezoid(a**2, t, axis=-1) / (t[-1] - t[0]))
    pk = peak(a)
    return np.divide(pk, rms, out=np.zeros_like(pk), where=rms > 0)


def settling_time(t: npt.ArrayLike, y: npt.ArrayLike,
                  fraction: float = SETTLE_FRACTION) -> np.ndarray:
    """Last sample time at which ``|y| > fraction * max|y|``, per signal.

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s, strictly increasing.
    y : array_like, shape (..., K)
        Signals, any unit.
    fraction : float, default 0.05
        Half-width of the band around zero as a fraction of each signal's peak, in (0, 1)
        (:data:`SETTLE_FRACTION`).

    Returns
    -------
    ndarray, shape (...)
        s; ``inf`` if the last sample is still outside the band (not settled within the
        run), ``t[0]`` for a signal never outside it.

    Raises
    ------
    TypeError
        If ``fraction`` is not a real number.
    ValueError
        For bad times or shapes (as :func:`vdv`), or ``fraction`` outside (0, 1).
    """
    t, y = _signal(t, y)
    return _settle(t, y, peak(y), _fraction(fraction))


def _fraction(fraction) -> float:
    f = finite_number("", "fraction", fraction, "")
    if not 0 < f < 1:
        raise InputError(f"fraction must lie strictly between 0 and 1, got {fraction!r}")
    return f


def _settle(t: np.ndarray, y: np.ndarray, pk: np.ndarray, f: float) -> np.ndarray:
    """:func:`settling_time` with the peaks ``pk`` given (those of the continuous response)."""
    outside = np.abs(y) > f * pk[..., None]
    last = y.shape[-1] - 1 - np.argmax(outside[..., ::-1], axis=-1)
    out = np.where(outside.any(axis=-1), t[last], t[0])
    return np.where(outside[..., -1], np.inf, out)


@dataclass(frozen=True, eq=False)
class EventMetrics:
    """Metrics of a batch of event responses; leading axis N (designs).

    Attributes
    ----------
    outputs : tuple of str
        Columns of ``peak`` and ``peak_to_peak``.
    peak, peak_to_peak : ndarray, shape (N, p)
        SI units of each output.
    weighted : tuple of str
        Columns of ``vdv``, ``mtvv``, ``crest``: the weighted accelerations present.
    vdv : ndarray, shape (N, w)
        m/s^1.75 (rad/s^1.75 for pitch).
    mtvv : ndarray, shape (N, w)
        m/s^2 (rad/s^2).
    crest : ndarray, shape (N, w)
        Dimensionless.
    compression, extension : ndarray, shape (N, 2)
        Largest compression and extension of the front and rear strut, m (>= 0).
    travel_limit : float or None
        Compression at which the bump stop is met, m.
    bump_stop : ndarray of bool, shape (N, 2)
        Compression reached ``travel_limit`` (False without a limit).
    tire_load_min, tire_load_max : ndarray, shape (N, 2)
        Smallest and largest dynamic load of the front and rear tyre, N.
    static_wheel_load : ndarray, shape (2,)
        N.
    lift_off : ndarray of bool, shape (N, 2)
        The dynamic load fell below ``-static_wheel_load``.
    linear_valid : ndarray of bool, shape (N,)
        No lift-off and no bump-stop contact, and the design's status is ``"ok"``: only then
        do the linear numbers describe the car.
    settling_time : ndarray, shape (N,)
        s (inf if not settled within the run).
    settle_outputs : tuple of str
        Outputs the settling time looks at.
    valid : ndarray of bool, shape (N,)
        The design's status is ``"ok"`` (otherwise every number is inf).
    window : float
        End of the measurement period every number is taken over, s (from t = 0, the
        front wheel meeting the event).
    car : {"half", "quarter"}, default "half"
        The vehicle model: a quarter car's per-axle fields have one column, its wheel.
    """

    outputs: tuple
    peak: np.ndarray
    peak_to_peak: np.ndarray
    weighted: tuple
    vdv: np.ndarray
    mtvv: np.ndarray
    crest: np.ndarray
    compression: np.ndarray
    extension: np.ndarray
    travel_limit: float | None
    bump_stop: np.ndarray
    tire_load_min: np.ndarray
    tire_load_max: np.ndarray
    static_wheel_load: np.ndarray
    lift_off: np.ndarray
    linear_valid: np.ndarray
    settling_time: np.ndarray
    settle_outputs: tuple
    valid: np.ndarray
    window: float = math.nan
    car: str = "half"

    @property
    def single(self) -> bool:
        """Whether these are one design's metrics (:meth:`design`: no leading axis)."""
        return np.ndim(self.settling_time) == 0

    def design(self, i: int) -> EventMetrics:
        """Design ``i``'s metrics: arrays without the leading axis, floats and bools.

        Parameters
        ----------
        i : int
            Index into the batch.

        Returns
        -------
        EventMetrics
            ``peak`` (p,), ``compression`` (2,) ..., ``settling_time`` a float,
            ``linear_valid`` and ``valid`` bools.
        """
        if self.single:
            raise InputError("these metrics are already one design's")
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray) and f.name != "static_wheel_load":
                v = v[i]
                v = v.item() if v.ndim == 0 else v
            out[f.name] = v
        return EventMetrics(**out)

    def to_dict(self) -> dict:
        """One design's metrics as the ``event`` command's JSON gives them (SI units).

        Returns
        -------
        dict
            ``body_acc`` and ``pitch_acc`` (``peak``, ``peak_to_peak``), each weighted
            acceleration (``peak``, ``vdv``, ``mtvv``, ``crest_factor``), per axle
            ``travel_*`` (``compression``, ``extension``), ``tire_load_*`` (``min``,
            ``max``), ``lift_off_*`` (and ``bump_stop_*`` with a travel limit), then
            ``settling_time`` and ``linear_valid``: floats and bools.
        """
        if not self.single:
            raise InputError(f"to_dict is one design's; these metrics hold "
                             f"{len(self.valid)} (take one with .design(i))")
        col = {n: k for k, n in enumerate(self.outputs)}
        wcol = {n: k for k, n in enumerate(self.weighted)}
        out: dict = {}
        body = {"half": ("body_acc", "pitch_acc"), "full": ("body_acc", "pitch_acc", "roll_acc")}
        for n in body.get(self.car, ("body_acc",)):
            out[n] = {"peak": float(self.peak[col[n]]),
                      "peak_to_peak": float(self.peak_to_peak[col[n]])}
        for n in outputs.names(("weighted",), 0.0, seat=True, car=self.car):  # the run's
            if n in wcol:
                k = wcol[n]
                out[n] = {"peak": float(self.peak[col[n]]), "vdv": float(self.vdv[k]),
                          "mtvv": float(self.mtvv[k]), "crest_factor": float(self.crest[k])}
        for a, ax in enumerate(outputs.AXLE_SUFFIXES[self.car]):
            out[f"travel{ax}"] = {"compression": float(self.compression[a]),
                                  "extension": float(self.extension[a])}
            out[f"tire_load{ax}"] = {"min": float(self.tire_load_min[a]),
                                     "max": float(self.tire_load_max[a])}
            out[f"lift_off{ax}"] = bool(self.lift_off[a])
            if self.travel_limit is not None:
                out[f"bump_stop{ax}"] = bool(self.bump_stop[a])
        out["settling_time"] = float(self.settling_time)
        out["linear_valid"] = bool(self.linear_valid)
        return out


def _options(batch, travel_limit, settle_outputs):
    if isinstance(batch, EventResponse):
        batch = batch.batch
    if not isinstance(batch, EventBatch):
        raise InputTypeError(f"result must be an EventBatch or EventResponse of lti.transient, "
                             f"got {batch!r}"[:300])
    if getattr(batch.vehicle, "kind", None) not in outputs.AXLE_SUFFIXES:
        raise InputTypeError(f"the run must carry its vehicle (EventBatch.vehicle), got "
                             f"{batch.vehicle!r}"[:300])
    if travel_limit is not None:
        travel_limit = finite_number("", "travel_limit", travel_limit, "m")
        if travel_limit <= 0:
            raise InputError(f"travel_limit must be a positive compression (m), got "
                             f"{travel_limit!r}")
    names = (outputs.raw_columns(car=batch.vehicle.kind)  # type: ignore[union-attr]
             if settle_outputs is None else tuple(settle_outputs))
    unknown = [n for n in names if n not in batch.outputs]
    if unknown or not names:
        raise InputError(f"settle_outputs must name outputs of the run "
                         f"({', '.join(batch.outputs)}), got {list(names)!r}")
    return batch, travel_limit, names


def event_metrics(result: EventBatch | EventResponse, *,
                  travel_limit: float | None = None, settle_outputs: Sequence[str] | None = None,
                  settle_fraction: float = SETTLE_FRACTION,
                  mtvv_window: float = MTVV_WINDOW) -> EventMetrics:
    """All metrics of the module docstring for a batch (or one design) of event responses.

    Parameters
    ----------
    result : EventBatch or EventResponse
        From :func:`lti.transient.event_response_batch` or :func:`~lti.transient.event_response`.
    travel_limit : float, optional
        Compression from the static position at which the bump stop is met, m.
    settle_outputs : sequence of str, optional
        Outputs for the settling time; default the six of :data:`lti.model.OUTPUTS`.
    settle_fraction : float, default 0.05
        Band of the settling time as a fraction of each output's peak.
    mtvv_window : float, default 1.0
        Running-RMS integration time, s.

    Returns
    -------
    EventMetrics
        Leading axis N, the designs of an EventBatch; for an EventResponse (one design)
        without it (:meth:`EventMetrics.design`): floats and bools per design.

    Raises
    ------
    TypeError
        If ``result`` is not an EventBatch or EventResponse (carrying its vehicle).
    ValueError
        For a ``travel_limit`` that is not positive and finite, ``settle_outputs`` naming
        no output of the run, or bad ``settle_fraction`` or ``mtvv_window``.

    References
    ----------
    ISO 2631-1:1997, clauses 6.2.1 (crest factor) and 6.3 (MTVV, VDV).

    Examples
    --------
    >>> from lti import HalfCar
    >>> from lti.events import Bump
    >>> from lti.suspension import Suspension
    >>> from lti.transient import event_response
    >>> values = {"k": 22000.0, "c": 1500.0}
    >>> design = Suspension("k | c", front=values, rear=values)
    >>> r = event_response(HalfCar(), design, Bump(0.05, 2.0), 10.0, weighted=True)
    >>> m = event_metrics(r, travel_limit=0.08)
    >>> m.weighted
    ('body_acc_wk', 'pitch_acc_we')
    >>> np.round(m.compression * 1e3, 1)  # front, rear, mm
    array([41.6, 40.5])
    >>> m.linear_valid  # no lift-off, no bump-stop contact
    True
    """
    batch, travel_limit, settle = _options(result, travel_limit, settle_outputs)
    m = _metrics(batch, travel_limit, settle, _fraction(settle_fraction), mtvv_window)
    return m.design(0) if isinstance(result, EventResponse) else m


def _metrics(batch: EventBatch, travel_limit, settle, fraction, mtvv_window) -> EventMetrics:
    vehicle = batch.vehicle
    assert vehicle is not None  # event_metrics' _options checked it
    t, values, lo, hi = _measured(batch)
    ok = batch.valid
    N = len(batch.status)
    on = ok[:, None, None]
    y = np.where(on, values, 0.0)  # rows of invalid designs: see below
    lo, hi = np.where(ok[:, None], lo, 0.0), np.where(ok[:, None], hi, 0.0)
    col = {n: batch.outputs.index(n) for n in batch.outputs}
    weighted = tuple(n for n in batch.outputs if outputs.REGISTRY[n].kind == "weighted")
    wcols = [col[n] for n in weighted]
    a_w = y[:, wcols] if weighted else np.zeros((N, 0, t.size))
    car = vehicle.kind
    axles = ([col[n] for n in outputs.per_axle("travel", car)],
             [col[n] for n in outputs.per_axle("tire_load", car)])
    pk = np.maximum(np.abs(lo), np.abs(hi))
    compression = np.clip(-lo[:, axles[0]], 0.0, None)
    static = static_wheel_loads(vehicle)
    lift = lo[:, axles[1]] < -static
    stop = compression >= travel_limit if travel_limit is not None else \
        np.zeros((N, len(axles[0])), dtype=bool)
    cols = [col[n] for n in settle]
    settle_t = _settle(t, y[:, cols], pk[:, cols], fraction).max(axis=1)
    rms = np.sqrt(np.trapezoid(a_w**2, t, axis=-1) / (t[-1] - t[0]))
    crest = np.divide(pk[:, wcols], rms, out=np.zeros_like(rms), where=rms > 0)

    def bad_inf(v):
        v = np.array(v, dtype=float)
        v[~ok] = math.inf
        return v

    return EventMetrics(
        outputs=batch.outputs, peak=bad_inf(pk), peak_to_peak=bad_inf(hi - lo),
        weighted=weighted, vdv=bad_inf(vdv(t, a_w)), mtvv=bad_inf(mtvv(t, a_w, mtvv_window)),
        crest=bad_inf(crest), compression=bad_inf(compression),
        extension=bad_inf(np.clip(hi[:, axles[0]], 0.0, None)), travel_limit=travel_limit,
        bump_stop=stop & ok[:, None], tire_load_min=bad_inf(lo[:, axles[1]]),
        tire_load_max=bad_inf(hi[:, axles[1]]), static_wheel_load=static,
        lift_off=lift & ok[:, None], linear_valid=ok & ~lift.any(axis=1) & ~stop.any(axis=1),
        settling_time=bad_inf(settle_t), settle_outputs=settle, valid=ok,
        window=float(t[-1]), car=car)


def static_wheel_loads(vehicle: HalfCar) -> np.ndarray:
    """Each wheel's static load on the road, in the order of the car's per-axle outputs.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The car.

    Returns
    -------
    ndarray
        N: the front and the rear wheel's (:attr:`lti.vehicle.HalfCar.wheel_loads`), a
        quarter car's one, a full car's four (fl, fr, rl, rr: each its axle's).
    """
    static = np.asarray(vehicle.wheel_loads, dtype=float)
    if vehicle.kind == "full":
        return vehicle.per_corner(static)  # type: ignore[attr-defined]  # a full car's
    return static


def flight_simulated(scenario: Scenario) -> bool:
    """Whether the event simulator of a wheel that leaves the road takes a scenario's car.

    Parameters
    ----------
    scenario : Scenario
        The scenario.

    Returns
    -------
    bool
        True for a half or a full car without a seat (:mod:`nonlinear.events`' one-sided
        tyre contact); False for a quarter car or a car with a seat.
    """
    return scenario.car in ("half", "full") and not scenario.seat


def _measured(batch: EventBatch):
    """The samples of the measurement period ``[0, window]`` (:attr:`EventBatch.window`),
    its end as the last sample, and each output's smallest and largest value over it (the
    continuous response's, :attr:`EventBatch.extrema`, where the run gives them)."""
    t, v = batch.times, batch.values
    end = batch.measurement_end
    if end > t[-1] * (1 + 1e-12):
        raise InputError(f"the window ({end:g} s) ends after the run ({t[-1]:g} s)")
    k = int(np.searchsorted(t, end * (1 + 1e-12), side="right"))
    ts, vs = t[:k], v[:, :, :k]
    if ts[-1] < end and k < t.size:  # (k = t.size: the run ends at the window, to rounding)
        last = batch.at_window
        if last is None:  # the nonlinear runs: linear between samples
            f = (end - t[k - 1]) / (t[k] - t[k - 1])
            last = v[:, :, k - 1] + f * (v[:, :, k] - v[:, :, k - 1])
        ts, vs = np.append(ts, end), np.concatenate([vs, last[:, :, None]], axis=2)
    with np.errstate(invalid="ignore"):
        lo, hi = vs.min(axis=2), vs.max(axis=2)
    if batch.extrema is not None:
        lo, hi = np.fmin(lo, batch.extrema[..., 0]), np.fmax(hi, batch.extrema[..., 1])
    return ts, vs, lo, hi


def after_window(batch: EventBatch, metrics: EventMetrics) -> np.ndarray:
    """How much of each design's response is left after the measurement period.

    The largest ``|y| / peak`` over the samples after the window's end, ``peak`` the
    output's peak over the measurement period (``metrics.peak``), the largest over the
    outputs of ``metrics.settle_outputs``.  A run of ``duration="auto"`` goes on until the
    designs have decayed (:mod:`lti.transient`), so this is the ringing that the
    measurement period leaves out.

    Parameters
    ----------
    batch : EventBatch
        The run (its samples after the measurement period).
    metrics : EventMetrics
        :func:`event_metrics` of ``batch``.

    Returns
    -------
    ndarray, shape (N,)
        Dimensionless; 0 when the run ends with the measurement period; inf for an
        invalid design.
    """
    later = batch.times > metrics.window * (1 + 1e-12)
    if not later.any():
        return np.where(metrics.valid, 0.0, math.inf)
    cols = [batch.outputs.index(n) for n in metrics.settle_outputs]
    pk = metrics.peak[:, [metrics.outputs.index(n) for n in metrics.settle_outputs]]
    y = np.abs(np.where(metrics.valid[:, None, None], batch.values[:, cols][:, :, later], 0.0))
    pk = np.where(metrics.valid[:, None] & (pk > 0), pk, 1.0)
    return np.where(metrics.valid, (y.max(axis=2) / pk).max(axis=1), math.inf)


def merge_metrics(parts: Sequence[tuple[npt.ArrayLike, EventMetrics]], n: int) -> EventMetrics:
    """One :class:`EventMetrics` of ``n`` designs from the metrics of groups of them.

    Parameters
    ----------
    parts : sequence of (indices, EventMetrics)
        Each group's designs (indices into the ``n``) and their metrics (the same outputs,
        options and window), as :func:`lti.transient.event_runs` groups them.
    n : int
        Number of designs; every index in ``0 .. n - 1`` exactly once.

    Returns
    -------
    EventMetrics
        The rows in index order.

    Raises
    ------
    ValueError
        If the groups do not cover ``0 .. n - 1`` once, or disagree in their outputs or
        window.
    """
    idx = np.concatenate([np.asarray(i, dtype=int) for i, _ in parts]) if parts else \
        np.zeros(0, int)
    if np.sort(idx).tolist() != list(range(n)):
        raise InputError(f"the groups must hold the designs 0 .. {n - 1} once each")
    first = parts[0][1]
    for _, m in parts[1:]:
        if m.outputs != first.outputs or m.window != first.window:
            raise InputError("the groups' metrics differ in their outputs or window")
    order = np.argsort(idx, kind="stable")
    rows: dict[str, Any] = {}
    for f in fields(EventMetrics):
        v = getattr(first, f.name)
        if isinstance(v, np.ndarray) and f.name != "static_wheel_load":
            rows[f.name] = np.concatenate([getattr(m, f.name) for _, m in parts])[order]
        else:
            rows[f.name] = v
    return EventMetrics(**rows)


def runs_metrics(runs: Sequence[tuple[npt.ArrayLike, EventBatch]],
                 **options: Any) -> EventMetrics:
    """:func:`event_metrics` of every run of :func:`lti.transient.event_runs`, merged.

    Parameters
    ----------
    runs : sequence of (indices, EventBatch)
        From :func:`lti.transient.event_runs`.
    **options : dict, optional
        Keywords of :func:`event_metrics` (``travel_limit``, ``settle_outputs``,
        ``settle_fraction``, ``mtvv_window``).

    Returns
    -------
    EventMetrics
        One row per design, in the order of the designs given to ``event_runs``.
    """
    parts = [(idx, event_metrics(b, **options)) for idx, b in runs]
    return merge_metrics(parts, sum(np.asarray(i).size for i, _ in parts))


def weighted_signal(t: npt.ArrayLike, a: npt.ArrayLike, name: str = "Wk") -> np.ndarray:
    """An acceleration sampled at uniform times, weighted by an ISO 2631-1 filter.

    The filter (:func:`lti.weighting.weighting_statespace`) is driven by the samples joined
    by straight lines and discretised exactly for that input (first-order hold, as in
    :mod:`lti.transient`), the result evaluated at the samples.  The filter starts at rest
    one step before the record with the input 0 there (the record is zero before it, as
    for :func:`running_rms`).  So it is exact for a piecewise-linear record; a sampled
    record's content near its Nyquist frequency is only as good as its samples.

    Parameters
    ----------
    t : array_like, shape (K,)
        Uniform sample times, s.
    a : array_like, shape (..., K)
        Acceleration, m/s^2 (rad/s^2 for ``We``).
    name : str, default 'Wk'
        ``"Wk"``, ``"Wd"`` or ``"We"`` (:func:`lti.weighting.weighting_parameters`).

    Returns
    -------
    ndarray, shape (..., K)
        The weighted acceleration, in the unit of ``a``.

    Raises
    ------
    ValueError
        For bad times or shapes (as :func:`vdv`), times that are not uniform, or an unknown
        weighting.

    References
    ----------
    ISO 2631-1:1997, Annex A.
    """
    from scipy.signal import lfilter  # lazy: scipy.signal only for weighting a record

    from .transient import foh_matrices  # lazy: as above (scipy.linalg)
    from .weighting import weighting_statespace  # lazy: as above

    t, a = _signal(t, a)
    h = float(t[1] - t[0])
    if not np.allclose(np.diff(t), h, rtol=1e-9, atol=0.0):
        raise InputError("t must be uniformly spaced to weight a record")
    A, B, C, D = weighting_statespace(name)
    (Phi, G0, G1), _ = foh_matrices(A[None], B[None], h)
    Phi, G0, G1 = Phi[0], G0[0], G1[0]
    # x_{k+1} = Phi x_k + (G0 - G1/h) u_k + G1/h u_{k+1}; with xi_k = x_k - G1/h u_k a
    # standard discrete system xi_{k+1} = Phi xi_k + Gam u_k, y_k = C xi_k + D' u_k, run
    # mode by mode (Phi = V diag(lam) V^-1, distinct eigenvalues): first-order recursions
    # whose poles are exactly those of Phi, robust at any step (a polynomial or
    # second-order-section form of the 8th-order filter is not: its poles crowd at 1)
    Gam = (Phi @ G1 / h + G0 - G1 / h)[:, 0]
    Dd = float((C @ G1 / h + D)[0, 0])
    lam, V = np.linalg.eig(Phi)
    beta = np.linalg.solve(V, Gam)
    gain = (C @ V)[0]
    # xi is 0 one step before the record, where x = 0 and u = 0
    u = np.concatenate([np.zeros(a.shape[:-1] + (1,)), a], axis=-1)
    y = Dd * u
    for lk, bk, gk in zip(lam, beta, gain):
        # z_{k+1} = lam z_k + beta u_k, so z = lfilter([0, beta], [1, -lam], u)
        y = y + (gk * lfilter([0.0, bk], [1.0, -lk], u, axis=-1)).real
    return y[..., 1:]


def weighting_settle_time(name: str = "Wk", fraction: float = 1e-4) -> float:
    """Time for the weighting filter's slowest mode to fall to ``fraction``.

    This is how much of a record weighted from rest (:func:`weighted_signal`) the filter's
    start-up spoils: ``ln(1/fraction) / min |Re(lambda)|``.

    Parameters
    ----------
    name : str, default 'Wk'
        ``"Wk"``, ``"Wd"`` or ``"We"``.
    fraction : float, default 1e-4
        Remaining share of the slowest mode, in (0, 1) (not checked).

    Returns
    -------
    float
        The time, s.

    Raises
    ------
    ValueError
        For an unknown weighting.

    Examples
    --------
    >>> round(weighting_settle_time("Wk"), 2)
    5.18
    """
    from .weighting import weighting_statespace  # lazy: as weighted_signal

    A = weighting_statespace(name)[0]
    return float(math.log(1.0 / fraction) / -np.linalg.eigvals(A).real.max())


def shock_measures(t: npt.ArrayLike, a_w: npt.ArrayLike) -> dict:
    """ISO 2631-1 clause 6.2.1 and 6.3.3 numbers of one weighted record (uniform or not).

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, s, strictly increasing.
    a_w : array_like, shape (K,)
        Weighted acceleration, m/s^2 (rad/s^2).

    Returns
    -------
    dict
        ``rms`` (unit of ``a_w``), ``crest_factor``, ``vdv`` (over the record), ``mtvv``
        (1 s running RMS), ``mtvv_ratio = MTVV / rms``, ``vdv_ratio = VDV / (rms T^(1/4))``,
        ``duration`` ``T`` (s) and ``additional_methods``: True when the crest factor
        exceeds :data:`CREST_LIMIT` or a ratio exceeds its limit, i.e. when the clause calls
        for VDV or MTVV beside the RMS.  The ratios are 0 for an identically zero record.

    Raises
    ------
    ValueError
        For bad times or shapes (as :func:`vdv`).

    References
    ----------
    ISO 2631-1:1997, clauses 6.2.1 and 6.3.3.
    """
    t, a_w = _signal(t, a_w)
    T = float(t[-1] - t[0])
    rms = float(np.sqrt(np.trapezoid(a_w**2, t) / T))
    cf, dose, tv = float(crest_factor(t, a_w)), float(vdv(t, a_w)), float(mtvv(t, a_w))
    mr = tv / rms if rms > 0 else 0.0
    vr = dose / (rms * T**0.25) if rms > 0 else 0.0
    return {"rms": rms, "crest_factor": cf, "vdv": dose, "mtvv": tv, "mtvv_ratio": mr,
            "vdv_ratio": vr, "duration": T,
            "additional_methods": bool(cf > CREST_LIMIT or mr > MTVV_RATIO_LIMIT
                                       or vr > VDV_RATIO_LIMIT)}


# -- the event verb: designs x cars x events -> EventResult ---------------------------------

#: A design whose response after the measurement period still reaches this fraction of its
#: peaks gets a note saying how long it rings (the JSON ``ringing`` object has it always).
RING_NOTE = 0.01

#: How the text names what gives more: a measurement period given (``duration``), the
#: simulation of a flight (``fluid``), the whole run (``files``); the command line puts its
#: options in (:attr:`EventResult.words`).
WORDS = MappingProxyType({"duration": "given", "fluid": "nonlinear.events.event_fluid",
                          "files": "EventResult.rows: times and history"})

#: The ``model`` of a row: what computed it.
MODELS = {"ideal": "the linear model, ideal inerters (exact first-order hold)",
          "fluid": "the nonlinear simulator: fluid inerters, one-sided tyre contact",
          "contact": "the nonlinear simulator: one-sided tyre contact (no inerter, so no "
                     "fluid device)"}


@dataclass(frozen=True, eq=False, repr=False)
class EventRow:
    """One design on one car over one event, by one model.

    Attributes
    ----------
    label : str
        The design's name.
    suspension : Suspension
        The design.
    car, event : int
        Indices of the load case and of the event in the scenario.
    model : str
        A key of :data:`MODELS`.
    metrics : dict
        :meth:`EventMetrics.to_dict`: floats and bools, SI units.
    times : ndarray, shape (K,)
        s, the whole run (beyond the measurement period for an ideal row).
    history : Mapping[str, ndarray]
        Output name -> its values at ``times`` (SI units).
    extra : dict
        ``ringing`` (ideal rows: ``time`` s, ``frequency`` Hz, ``damping_ratio``,
        ``after_window``, ``run_end`` s) or ``air_time`` and ``landing_load`` (simulated).
    """

    label: str
    suspension: Any
    car: int
    event: int
    model: str
    metrics: dict
    times: np.ndarray
    history: Any
    extra: dict

    def __repr__(self) -> str:
        return (f"<EventRow {self.label!r} car {self.car} event {self.event} {self.model}: "
                f"{self.times.size} samples>")


def _labelled(designs) -> dict:
    """``label -> one-design Suspension`` of a Suspension, a sequence or a mapping."""
    from .suspension import Suspension  # lazy: the verb only

    if isinstance(designs, Suspension):
        designs = [designs] if designs.single else list(designs)
    if isinstance(designs, Mapping):
        items = list(designs.items())
    elif isinstance(designs, Sequence) and not isinstance(designs, (str, bytes)):
        seen: dict[str, int] = {}  # designs per layout name
        items = []
        for s in designs:
            name = getattr(s, "layout", "")
            seen[name] = seen.get(name, 0) + 1
            items.append((name if seen[name] == 1 else f"{name} #{seen[name]}", s))
    else:
        raise InputTypeError(f"designs must be a Suspension, a sequence of them or a mapping "
                             f"label -> Suspension, got {designs!r}"[:300])
    if not items:
        raise InputError("designs must hold at least one design")
    for label, s in items:
        if not isinstance(s, Suspension):
            raise InputTypeError(f"design {label!r} must be a Suspension, got {s!r}"[:300])
        if not s.single:
            raise InputError(f"design {label!r} is a batch of {len(s)}: give one design per "
                             "label")
    return {str(k): v for k, v in items}


def _event_name(case) -> str:
    """An event case's name, else its event's ``spec`` text, else its own text."""
    return case.name or getattr(case.event, "spec", str(case.event))


def car_names(scenario: Scenario) -> tuple[str, ...]:
    """Each load case's name in an event result.

    Parameters
    ----------
    scenario : Scenario
        Its load cases (the cars).

    Returns
    -------
    tuple of str
        Per load case: its own name, else ``Table 2`` for the paper's car and ``car i`` for
        another.
    """
    return tuple(ld.name or ("Table 2" if not ld.vehicle.changes() else f"car {i + 1}")
                 for i, ld in enumerate(scenario.loads))


def event(designs: Suspension | Sequence[Suspension] | Mapping[str, Suspension],
          scenario: Scenario, *, travel_limit: float | None = None) -> EventResult:
    """Every design on every car of a scenario over each of its road events (ideal inerters).

    The one computation of the ``event`` command and of ``check``'s road events: per car and
    event,
    :func:`lti.transient.event_runs` (each design on its own grid, the run going on until
    the designs have decayed) and :func:`runs_metrics` over the event's measurement period
    (:attr:`lti.cases.EventCase.duration`, by default
    :func:`lti.transient.measurement_period`: until S0 has decayed, the largest over the
    cars), with the ISO 2631-1 weighted accelerations (and the scenario's ``point``).
    :func:`nonlinear.events.event_fluid` adds the nonlinear simulator's rows.

    Parameters
    ----------
    designs : Suspension, sequence of Suspension or mapping str -> Suspension
        The designs (one each), labelled by their layout or by the mapping's keys.
    scenario : Scenario
        Its ``events`` (at least one), ``loads`` (the cars) and ``point``.
    travel_limit : float, optional
        Strut compression at the bump stop, m: flags the contact (``bump_stop_*``).

    Returns
    -------
    EventResult
        One row per event, car and design; :attr:`EventResult.metrics` for one design.

    Raises
    ------
    InputError
        Without events, for a bad travel limit, or a design that does not decay
        (:func:`lti.norm.diagnose` says why).

    Examples
    --------
    >>> from lti.events import Bump
    >>> from lti.scenario import EventCase, Scenario
    >>> from lti.suspension import Suspension
    >>> r = event(Suspension("S1"), Scenario(events=[EventCase(Bump(0.05, 0.5), 10.0)]))
    >>> round(r.metrics["body_acc"]["peak"], 3)
    5.774
    """
    from .norm import diagnose  # lazy: the verb only
    from .scenario import Scenario  # lazy: as above
    from .suspension import Suspension  # lazy: as above
    from .transient import event_runs, measurement_period, slowest_ringing  # lazy: as above

    labelled = _labelled(designs)
    if not isinstance(scenario, Scenario):
        raise InputTypeError(f"scenario must be a Scenario, got {scenario!r}"[:300])
    if not scenario.events:
        raise InputError("scenario has no road events: give Scenario(events=[EventCase(...)])")
    if travel_limit is not None:
        travel_limit = finite_number("", "travel_limit", travel_limit, "m")
        if not travel_limit > 0:
            raise InputError(f"travel_limit must be a positive compression in metres, got "
                             f"{travel_limit!r}")
    groups: dict = {}
    for k, s in enumerate(labelled.values()):
        groups.setdefault((s.front_network.expression, s.rear_network.expression,
                           tuple((ax, net.expression) for ax, net, _ in s.anti_roll)),
                          []).append(k)
    labels, suspensions = list(labelled), list(labelled.values())
    rows, batched, auto = [], [], []
    for e, case in enumerate(scenario.events):
        auto.append(case.duration == max(measurement_period(ld.vehicle, case.event, case.speed)
                                         for ld in scenario.loads))
        per_car = []
        for c, ld in enumerate(scenario.loads):
            found, parts = {}, []
            for members in groups.values():
                first = suspensions[members[0]]
                batch = Suspension.batch(
                    first.front_network, [suspensions[k].front_values[0] for k in members],
                    [suspensions[k].rear_values[0] for k in members], first.rear_network)
                if first.anti_roll:  # a full car's anti-roll networks of the designs
                    batch = batch.with_anti_roll({
                        ax: (net, np.vstack([suspensions[k].anti_roll[i][2] for k in members]))
                        for i, (ax, net, _) in enumerate(first.anti_roll)})
                ring_t, ring_w, ring_z = slowest_ringing(ld.vehicle, batch)
                for idx, b in event_runs(ld.vehicle, batch, case.event, case.speed,
                                         window=case.duration, weighted=True,
                                         point=scenario.point, side=case.side):
                    m = event_metrics(b, travel_limit=travel_limit)
                    parts.append((np.asarray(members)[idx], m))
                    left = after_window(b, m)
                    for j, i in enumerate(idx):
                        k = members[i]
                        if b.status[j] != "ok":
                            s = suspensions[k]
                            raise InputError(f"design {labels[k]}: the design's response to "
                                             f"the event does not decay: "
                                             f"{diagnose(ld.vehicle, s.front, s.rear)}")
                        ringing = {"time": float(ring_t[i]),
                                   "frequency": float(ring_w[i]) / (2 * math.pi),
                                   "damping_ratio": float(ring_z[i]),
                                   "after_window": float(left[j]),
                                   "run_end": float(b.times[-1])}
                        found[k] = EventRow(
                            labels[k], suspensions[k], c, e, "ideal",
                            m.design(j).to_dict(), b.times,
                            {n: b.values[j, q] for q, n in enumerate(b.outputs)},
                            {"ringing": ringing})
            rows += [found[k] for k in range(len(labels))]
            per_car.append(merge_metrics(parts, len(labels)))
        batched.append(tuple(per_car))
    return EventResult(rows=tuple(rows), scenario=scenario, cars=car_names(scenario),
                       auto=tuple(auto), travel_limit=travel_limit,
                       layout=",".join(labels), batched=tuple(batched))


@dataclass(frozen=True, eq=False, repr=False)
class EventResult(Result):
    """What :func:`event` (and :func:`nonlinear.events.event_fluid`) give: the rows.

    Attributes
    ----------
    rows : tuple of EventRow
        Per event, per car, per design: the ideal row, then the simulated one (if any).
    scenario : Scenario
        The scenario run (its events carry their measurement periods).
    cars : tuple of str
        The name of each car (:func:`car_names`).
    auto : tuple of bool
        Per event: its measurement period is the automatic one (S0's decay).
    travel_limit : float or None
        The bump stop's compression, m.
    fluid : str or None
        The fluid inerters of the simulated rows (:func:`nonlinear.events.fluid_text`), None
        without them.
    layout : str
        The designs' labels, comma-separated.
    batched : tuple
        Per event, per car: the ideal rows' :class:`EventMetrics`, batched over the designs
        in order (what :func:`lti.outputs.event_values` reads).
    car_lines : tuple of str, optional
        The text's lines about the cars (the command line's own); default from
        :attr:`cars`.
    words : Mapping[str, str]
        How the text names the ways to more (:data:`WORDS`: ``duration``, ``fluid``,
        ``files``); the command line puts its options.
    """

    rows: tuple
    scenario: Any
    cars: tuple
    auto: tuple
    travel_limit: float | None = None
    fluid: str | None = None
    layout: str = ""
    batched: tuple = ()
    car_lines: tuple | None = None
    words: Mapping = field(default_factory=lambda: WORDS)

    @property
    def measurement_period(self) -> float | tuple:
        """The measurement period, s (a tuple, one per event, for several events)."""
        periods = tuple(e.duration for e in self.scenario.events)
        return periods[0] if len(periods) == 1 else periods

    @property
    def metrics(self) -> dict:
        """The ideal row's metrics of the one design on one car and one event."""
        ideal = [r for r in self.rows if r.model == "ideal"]
        if len(ideal) != 1:
            raise InputError(f"metrics is one design's on one car and event; this result has "
                             f"{len(ideal)} ideal rows: use row(label, car=, event=)")
        return ideal[0].metrics

    def row(self, label: str | None = None, *, model: str = "ideal", car: int = 0,
            event: int = 0) -> EventRow:
        """The row of a design (default the first), model, car and event.

        Parameters
        ----------
        label : str, optional
            The design's label (its layout, or its key in the mapping given to
            :func:`event`); default the first design.
        model : str, default "ideal"
            A key of :data:`MODELS`.
        car : int, default 0
            Index of the car (the scenario's load case).
        event : int, default 0
            Index of the scenario's road event.

        Returns
        -------
        EventRow
            The first row that matches.

        Raises
        ------
        InputError
            If no row matches.
        """
        for r in self.rows:
            if ((label is None or r.label == label) and r.model == model and r.car == car
                    and r.event == event):
                return r
        raise InputError(f"no {model} row for design {label!r}, car {car}, event {event}")

    def name_of(self, row: EventRow) -> str:
        """A row's design, with its car's name when there are several cars.

        Parameters
        ----------
        row : EventRow
            One of :attr:`rows`.

        Returns
        -------
        str
            E.g. ``"S1"``, or ``"S1 on car 2"`` with several cars.
        """
        return f"{row.label} on {self.cars[row.car]}" if len(self.cars) > 1 else row.label

    def to_dict(self) -> dict:
        """What the ``event`` command's JSON prints.

        Returns
        -------
        dict
            ``inputs``, ``measurement_period`` (s) and ``designs`` (one object per row:
            the design, the model, the car and its metrics, SI).
        """
        from .rendering import inputs  # lazy: the rendering only

        sc, several = self.scenario, len(self.scenario.events) > 1
        names = [_event_name(e) for e in sc.events]
        durations = ["auto" if a else e.duration for a, e in zip(self.auto, sc.events)]
        extra = ({"vehicles": [ld.vehicle.as_dict() for ld in sc.loads]}
                 if len(sc.loads) > 1 else {})
        echo = inputs("event", vehicle=sc.loads[0].vehicle.as_dict(), layout=self.layout,
                      event=names if several else names[0],
                      speed=[e.speed for e in sc.events] if several else sc.events[0].speed,
                      fluid=self.fluid, duration=durations if several else durations[0],
                      travel_limit=self.travel_limit, point=sc.point,
                      measurement_period=self.measurement_period, **extra,
                      **({"side": sc.events[0].side} if sc.car == "full" else {}))
        rear = (lambda r: {"rear": r.suspension.rear.as_dict()}) if sc.car != "quarter" else \
            (lambda r: {})  # a quarter car: one strut, the front values
        return {"inputs": echo, "measurement_period": self.measurement_period, "designs": [
            {"layout": r.label, "front": r.suspension.front.as_dict(), **rear(r),
             "model": r.model,
             "simulator": r.model != "ideal", "vehicle": self.cars[r.car],
             **({"event": names[r.event]} if several else {}), "metrics": r.metrics,
             **r.extra} for r in self.rows]}

    def to_csv(self) -> str:
        """The time histories as CSV (the ``event`` command's CSV).

        Returns
        -------
        str
            The ``inputs`` as ``#`` lines, a header and a unit row, then one line per row,
            model and sample (time in s, every output SI).
        """
        lines = [f"# {k}: {v}" for k, v in self.to_dict()["inputs"].items()]
        names = list(self.rows[0].history)
        lines += ["design,model,t," + ",".join(names),
                  "-,-,s," + ",".join(outputs.unit(n) for n in names)]
        for row in self.rows:
            label = self.name_of(row).replace(",", ";")
            cols = [row.history[n] for n in names]
            lines += [f"{label},{row.model},{t:.9g}," + ",".join(f"{c[k]:.9g}" for c in cols)
                      for k, t in enumerate(row.times)]
        return "\n".join(lines) + "\n"

    def __str__(self) -> str:
        return "\n".join(line for e in range(len(self.scenario.events))
                         for line in self._lines(e))

    def _lines(self, e: int) -> list[str]:
        case, sc = self.scenario.events[e], self.scenario
        window, rows = case.duration, [r for r in self.rows if r.event == e]
        cars = [ld.vehicle for ld in sc.loads]
        half, full = sc.car == "half", sc.car == "full"
        delay = ", ".join(f"{L / case.speed:.3g}" for L in sorted({v.input_lag for v in cars}))
        wheels = {"both": "", "left": " under the left wheels only",
                  "right": " under the right wheels only"}[case.side]
        out = [f"road event {_event_name(case)}{wheels} at {case.speed:g} m/s; "
               + (f"the rear wheel meets it {delay} s after the front" if half or full else
                  "one wheel (a quarter car)")]
        out += list(self.car_lines) if self.car_lines is not None else (
            [f"vehicle {self.cars[0]}"] if len(cars) == 1 else
            [f"car {c + 1}: {name}" for c, name in enumerate(self.cars)])
        first, last = (("the front wheel", "the rear wheel") if half or full
                       else ("the wheel",) * 2)
        how = (f"auto: until S0 has decayed to 0.1 %, at least 1 s after {last} left the "
               "event" if self.auto[e] else self.words["duration"])
        out.append(f"measurement period 0 to {window:.4g} s from {first} meeting the "
                   f"event, the same for every row ({how}); every number below is over it")
        sfx = outputs.AXLE_SUFFIXES[sc.car]
        tags = [" f", " r"] if half else [f" {x[1:]}" for x in sfx] if full else [""]
        head = ["design", "model", "body peak", "Wk VDV", "Wk MTVV", "crest",
                *(f"compr{t}" for t in tags), *(f"tyre min{t}" for t in tags), "settle"]
        units = ["", "", "m/s^2", "m/s^1.75", "m/s^2", "-", *["mm"] * len(tags),
                 *["N"] * len(tags), "s"]
        if sc.seat:  # the driver's: the seat's Wk-weighted VDV
            head.insert(6, "seat VDV")
            units.insert(6, "m/s^1.75")
        if full:  # roll, and the VDV at the seat position
            head[3:3], units[3:3] = ["roll peak", "seat VDV"], ["rad/s^2", "m/s^1.75"]
        if len(cars) > 1:
            head.insert(1, "car")
            units.insert(1, "")
        out += ["  ".join(f"{h:>11}" for h in head), "  ".join(f"{u:>11}" for u in units)]
        notes: list[str] = []
        simulated = {(r.car, r.label): r.model for r in rows if r.model != "ideal"}
        for row in rows:
            m, wk = row.metrics, row.metrics["body_acc_wk"]
            settle = m["settling_time"]
            line = [row.label[:11], row.model, f"{m['body_acc']['peak']:.4g}",
                    *([f"{m['roll_acc']['peak']:.4g}", f"{m['seat_point_acc_wk']['vdv']:.4g}"]
                      if full else []),
                    f"{wk['vdv']:.4g}", f"{wk['mtvv']:.4g}", f"{wk['crest_factor']:.3g}",
                    *([f"{m['seat_acc_wk']['vdv']:.4g}"] if sc.seat else []),
                    *(f"{m[f'travel{x}']['compression'] * 1e3:.4g}" for x in sfx),
                    *(f"{m[f'tire_load{x}']['min']:.4g}" for x in sfx),
                    f"{settle:.3g}" if math.isfinite(settle) else f">{window:.3g}"]
            if len(cars) > 1:
                line.insert(1, str(row.car + 1))
            out.append("  ".join(f"{x:>11}" for x in line))
            notes += self._notes(row, simulated, window, case.event.duration(case.speed)
                                 + cars[row.car].input_lag / case.speed)
        crest = [(r, c) for r in rows if (c := r.metrics["body_acc_wk"]["crest_factor"]) > 9
                 and math.isfinite(c)]
        if crest:
            who = ", ".join(f"{self.name_of(r)} ({r.model}) {c:.3g}" for r, c in crest)
            notes.append(f"crest factor above 9 over the measurement period: {who}; ISO "
                         "2631-1 (clause 6.2.1) then says the RMS may underestimate the shock: "
                         "judge by the VDV and MTVV (clause 6.3)")
        out += [f"note: {n}" for n in notes]
        out.append(f"Crest factor: peak over RMS of the Wk-weighted body acceleration over the "
                   f"measurement period (0 to {window:.4g} s); VDV = (int a_w^4 dt)^1/4; MTVV: "
                   "largest 1 s running RMS (ISO 2631-1 6.3); peaks of the continuous "
                   "response.")
        out += [f"{model}: {MODELS[model]}" for model in dict.fromkeys(r.model for r in rows)]
        ratios = {r.extra["damper_asymmetry"] for r in rows if "damper_asymmetry" in r.extra}
        out += [f"asymmetric dampers in the simulated rows: rebound/bump = {R:g} at the same "
                "mean coefficient (the ideal rows are linear)" for R in sorted(ratios)]
        return out

    def _notes(self, row: EventRow, simulated, window: float, event_end: float) -> list[str]:
        """The notes of one row: lift-off, bump stop, ringing beyond the period."""
        m, name, out = row.metrics, self.name_of(row), []
        axles = {"half": ("front", "rear"), "full": outputs.CORNERS}.get(self.scenario.car,
                                                                        ("",))
        lifts = [ax for ax in axles if m[f"lift_off{'_' * bool(ax)}{ax}"]]
        if lifts:
            if row.model == "ideal":
                sim = simulated.get((row.car, row.label))
                what = ("the linear model cannot leave the road: its numbers after the "
                        "lift-off are not physical; " + (
                            f"its {sim} row simulates the flight" if sim else
                            f"{self.words['fluid']} simulates the flight (one-sided tyre "
                            "contact)" if flight_simulated(self.scenario) else
                            "the simulator of the flight is the half and the full car's "
                            "without a seat (none for this car yet)"))
            else:
                what = "the simulation lets it fly until it lands"
            which = " and ".join(lifts)  # empty: a quarter car's one wheel
            out.append(f"{name} ({row.model}): the {which + ' ' if which else ''}wheel(s) "
                       f"leave the road; {what}")
        stops = [ax for ax in axles if m.get(f"bump_stop{'_' * bool(ax)}{ax}")]
        if stops:
            assert self.travel_limit is not None  # bump_stop_* only with one (EventMetrics)
            which = " and ".join(stops)
            out.append(f"{name} ({row.model}): the {which + ' ' if which else ''}strut(s) "
                       f"reach the bump stop ({self.travel_limit * 1e3:g} mm compression at "
                       "the wheel)")
        ring = row.extra.get("ringing")
        last = "the rear wheel" if axles[0] else "the wheel"
        if ring is not None and window < event_end:
            out.append(f"{name}: the measurement period ({window:.3g} s) ends before {last} "
                       f"has left the event ({event_end:.3g} s): its numbers leave part "
                       "of the event out")
        elif ring is not None and ring["time"] > 0 and ring["after_window"] >= RING_NOTE and (
                event_end + ring["time"] > window * (1 + 1e-9)):
            more = ("the run stops at MAX_DECAY_TIME after the event, before it has decayed"
                    if ring["run_end"] < event_end + ring["time"] * (1 - 1e-9) else
                    "the run is computed to the end")
            out.append(f"{name} rings for {ring['time']:.3g} s after {last} leaves "
                       f"the event: its slowest oscillation ({ring['frequency']:.3g} Hz, "
                       f"damping ratio {ring['damping_ratio']:.2g}) falls to 0.1 % only then, "
                       f"after the measurement period ({window:.3g} s) has ended; {more} "
                       f"({self.words['files']} to {ring['run_end']:.3g} s): after the measurement "
                       f"period it still swings to {100 * ring['after_window']:.2g} % of its "
                       "peaks")
        return out
