"""ISO 2631-1 ride comfort by exact H2: weighting filters appended to the half-car model.

The weighted outputs come from the same Lyapunov solve as the six plain ones: each
weighting of :mod:`lti.weighting` is realised as a state-space filter and cascaded after
its output (``xi' = Aw xi + Bw y``, ``y_w = Cw xi``), so no FFT and no bilinear warping
enter.  The weighted outputs (``body_acc_wk``, ``pitch_acc_we`` and, with a body point
``x`` m ahead of the CG, ``point_acc_wk``) are registered in :mod:`lti.outputs`, after
the six raw ones.

The comfort verdict combines them as the vibration total value of ISO 2631-1 clause 8.2
(:func:`lti.weighting.vibration_total_value`): ``a_v = sqrt(a_wz^2 + (k_ry a_w,ry)^2)``
with ``k_z = 1`` and ``k_ry = 0.40`` m/rad, the seated-comfort multiplying factors; the
half-car has no x, y, rx or rz motion, so those terms are zero.  ``a_wz`` is the point's
weighted acceleration when a point is given, else the CG's.  The band is Annex C's
(:func:`lti.weighting.comfort_band`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import outputs
from .errors import InputError, InputTypeError
from .norm import as_road, design_arrays, flag, one_track, output_variances, rms_batch
from .road import Road
from .suspension import Suspension, as_suspension
from .vehicle import HalfCar
from .weighting import SEAT_COMFORT_AXES, comfort_band, vibration_total_value, weighting_statespace

__all__ = ["append_weighted", "weighted_rms_batch", "select_rms_batch", "ComfortVerdict",
           "comfort_verdict", "check_point"]


def _cascade(A, E, C, D, rows_C, rows_D, name):
    """Append one weighting filter driven by the output rows ``rows_C x + rows_D z_w``."""
    Aw, Bw, Cw, _ = weighting_statespace(name)
    N, n, m = A.shape[0], A.shape[1], Aw.shape[0]
    A2 = np.zeros((N, n + m, n + m))
    A2[:, :n, :n] = A
    A2[:, n:, :n] = Bw[None] @ rows_C[:, None, :]
    A2[:, n:, n:] = Aw
    E2 = np.concatenate([E, Bw[None] @ rows_D[:, None, :]], axis=1)
    C2 = np.concatenate([C, np.zeros((N, C.shape[1], m))], axis=2)
    C2 = np.concatenate([C2, np.concatenate([np.zeros((N, 1, n)),
                                             np.broadcast_to(Cw, (N, 1, m))], axis=2)], axis=1)
    D2 = np.concatenate([D, np.zeros((N, 1, D.shape[2]))], axis=1)
    return A2, E2, C2, D2


def append_weighted(
    A: np.ndarray, E: np.ndarray, C: np.ndarray, D: np.ndarray, vehicle: HalfCar,
    point: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Append the weighting filters of the weighted outputs (and the point's) to a batch.

    With a seat (``vehicle.seat``) the seat's Wk-weighted acceleration (``seat_acc_wk``,
    from the model's ``seat_acc`` row) and the floor's under it (``floor_acc_wk``, the
    body point at the seat's position) come last: the two RMS of the SEAT value.

    Parameters
    ----------
    A, E, C, D : ndarray, shapes (N, n, n), (N, n, 2), (N, p, n), (N, p, 2)
        A model whose first two outputs are body and pitch acceleration (m/s^2, rad/s^2),
        with the ``p`` rows of :func:`lti.outputs.raw_columns` (6, or 7 with a seat).
    vehicle : HalfCar
        The car (its seat; the point's lever arm, which the caller checks with
        :func:`check_point`).
    point : float, optional
        Distance of the body point ahead of the CG, m.

    Returns
    -------
    A : ndarray, shape (N, n + m, n + m)
        The model with the ``m`` filter states appended.
    E : ndarray, shape (N, n + m, 2)
        Its road input matrix.
    C : ndarray, shape (N, q, n + m)
        Its outputs: the raw ones, then the weighted ones, in the order of
        :func:`lti.outputs.solved_columns` (``q`` = 8, 9 with a point, 2 + 3 more with a
        seat).
    D : ndarray, shape (N, q, 2)
        Its feedthrough.

    References
    ----------
    ISO 2631-1:1997, clause 6 and Annex A: the frequency weightings Wk (vertical) and We
    (rotational).
    """
    half = vehicle.kind == "half"  # a quarter car: no pitch, its body one point
    A, E, C, D = _cascade(A, E, C, D, C[:, 0], D[:, 0], "Wk")
    if vehicle.kind == "full":  # pitch, roll, then the seat position's vertical
        A, E, C, D = _cascade(A, E, C, D, C[:, 1], D[:, 1], "We")
        A, E, C, D = _cascade(A, E, C, D, C[:, 2], D[:, 2], "We")
        x, y = vehicle.seat_x, vehicle.seat_y  # type: ignore[attr-defined]  # a full car's
        return _cascade(A, E, C, D, C[:, 0] - x * C[:, 1] + y * C[:, 2],
                        D[:, 0] - x * D[:, 1] + y * D[:, 2], "Wk")
    if half:
        A, E, C, D = _cascade(A, E, C, D, C[:, 1], D[:, 1], "We")
    if point is not None and half:
        A, E, C, D = _cascade(A, E, C, D, *_floor(C, D, point), "Wk")
    if vehicle.seat is not None:
        seat = len(outputs.raw_columns(car=vehicle.kind))  # the seat_acc row, after the car's
        if C.shape[1] <= seat:
            raise InputError("the car has a seat, but the model has no seat_acc row (build "
                             "it with this car)")
        A, E, C, D = _cascade(A, E, C, D, C[:, seat], D[:, seat], "Wk")
        floor = _floor(C, D, vehicle.seat.position) if half else (C[:, 0], D[:, 0])
        A, E, C, D = _cascade(A, E, C, D, *floor, "Wk")
    return A, E, C, D


def _floor(C: np.ndarray, D: np.ndarray, x: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the vertical acceleration of the body point ``x`` m ahead of the CG:
    ``z_p'' = z_v'' - x phi''`` (eq 4 sign: positive phi lowers the front)."""
    return C[:, 0] - x * C[:, 1], D[:, 0] - x * D[:, 1]


def check_point(vehicle: HalfCar, point: float | None) -> float | None:
    """``point`` (m ahead of the CG) as float, None as None; it must lie between the axles.

    Parameters
    ----------
    vehicle : HalfCar
        The car, whose ``a`` and ``b`` bound the point.
    point : float or None
        Distance of a body point ahead of the CG, m.

    Returns
    -------
    float or None
        ``point`` as a float, or None.

    Raises
    ------
    TypeError
        If ``point`` is not a number.
    ValueError
        If it is not finite or lies outside ``-b <= point <= a``.
    """
    if point is None:
        return None
    if isinstance(point, bool) or not isinstance(point, (int, float, np.floating)):
        raise InputTypeError(f"point must be a number of metres ahead of the CG, got {point!r}")
    if not math.isfinite(point):
        raise InputError(f"point must be a finite number of metres, got {point!r}")
    if vehicle.kind == "full":
        raise InputError(f"point is a body point of the half car (m ahead of the CG); a full "
                         f"car's comfort point is its seat_x and seat_y ([full_car] keys): "
                         f"leave point out, got {point!r}")
    if vehicle.kind != "half":
        raise InputError(f"point is a body point of the half car (m ahead of the CG); a "
                         f"{vehicle.kind} car's body is one mass: leave point out, got "
                         f"{point!r}")
    if not -vehicle.b <= point <= vehicle.a:
        raise InputError(f"point must lie on the body between the axles, -b <= point <= a "
                         f"(-{vehicle.b:g} to {vehicle.a:g} m), got {point!r}")
    return float(point)


def weighted_rms_batch(vehicle: HalfCar, designs: Suspension, road: Road | str,
                       speed: float, *, point: float | None = None, independent: bool = False,
                       threads: int | None = None) -> np.ndarray:
    """Exact RMS of the six outputs and the ISO 2631-1 weighted ones, one solve per design.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.
    road : Road or str
        A Road, or an ISO 8608 grade ``"A"``-``"H"`` (geometric mean).
    speed : float
        Vehicle speed, m/s.
    point : float, optional
        A body point this far ahead of the CG, m, between the axles, whose Wk-weighted
        vertical acceleration is added as the last column (``point_acc_wk``).
    independent : bool
        Independent front and rear road inputs instead of the wheelbase delay.
    threads : int, optional
        Worker threads, see :func:`lti.norm.output_variances`.

    Returns
    -------
    ndarray, shape (N, 8) or (N, 9); 3 more columns with a seat
        Columns :func:`lti.outputs.solved_columns`: the six of :func:`lti.norm.rms_batch`
        (and ``seat_acc`` with a seat), then ``body_acc_wk`` (m/s^2), ``pitch_acc_we``
        (rad/s^2), with a point ``point_acc_wk`` (m/s^2), and with a seat ``seat_acc_wk``
        and ``floor_acc_wk`` (m/s^2); a row of ``inf`` marks a design without a
        stationary RMS.

    Raises
    ------
    TypeError
        For a point, road or flag of the wrong kind.
    ValueError
        For bad element values or a point outside the axles.

    References
    ----------
    ISO 2631-1:1997, clause 6 (frequency weighting) and Annex A (the filters Wk and We).

    Examples
    --------
    >>> import numpy as np
    >>> from lti import HalfCar, Suspension, weighted_rms_batch
    >>> values = np.array([[40e3, 2000.0]])
    >>> r = weighted_rms_batch(HalfCar(), Suspension.batch("k | c", values, values), "A", 10.0)
    >>> print(np.round(r[0, 6:], 4))  # body_acc_wk, pitch_acc_we
    [0.1611 0.0847]
    """
    road = as_road(road)
    point = check_point(vehicle, point)
    independent = flag("independent", independent)
    delay = road.delay(vehicle.wheelbase, speed)
    s = as_suspension(designs)
    one_track(vehicle, "lti.comfort.weighted_rms_batch")
    groups = design_arrays(vehicle, *s.arrays(), anti_roll=s.anti_roll)
    n = sum(len(g[0]) for g in groups)
    var = np.zeros((n, len(outputs.solved_columns(point, seat=vehicle.seat is not None))))
    for idx, A, E, C, D in groups:
        A, E, C, D = append_weighted(A, E, C, D, vehicle, point)
        var[idx] = output_variances(A, E, C, D, road, speed, delay, independent=independent,
                                    threads=threads)
    return np.sqrt(var)


@dataclass(frozen=True)
class ComfortVerdict:
    """The vibration total value and its ISO 2631-1 Annex C comfort reaction(s).

    Attributes
    ----------
    a_v : float
        Vibration total value, m/s^2.
    a_wz : float
        Weighted vertical acceleration used (point or CG), m/s^2.
    a_wry : float
        We-weighted pitch acceleration, rad/s^2.
    factors : dict
        Multiplying factors used: ``{"z": 1.0, "ry": 0.4}`` (m/rad for ry).
    bands : tuple of str
        Every Annex C band whose range holds ``a_v`` (the ranges overlap).
    """

    a_v: float
    a_wz: float
    a_wry: float
    factors: dict
    bands: tuple


def comfort_verdict(weighted: dict) -> ComfortVerdict:
    """The comfort verdict from a row of :func:`weighted_rms_batch` as ``{name: rms}``.

    ``a_wz`` is ``point_acc_wk`` when the row has it, else ``body_acc_wk``.

    Parameters
    ----------
    weighted : dict
        Output name -> RMS, SI; must hold ``body_acc_wk`` (m/s^2), and may hold
        ``pitch_acc_we`` (rad/s^2; absent: a quarter car, which does not pitch) and
        ``point_acc_wk`` (m/s^2).

    Returns
    -------
    ComfortVerdict
        The vibration total value and its comfort band(s).

    References
    ----------
    ISO 2631-1:1997, clause 8.2 (the vibration total value and the seated comfort
    factors, :data:`lti.weighting.SEAT_COMFORT_AXES`) and Annex C (comfort reactions).

    Examples
    --------
    >>> from lti.comfort import comfort_verdict
    >>> v = comfort_verdict({"body_acc_wk": 0.5, "pitch_acc_we": 0.5})
    >>> round(v.a_v, 4), v.bands
    (0.5385, ('a little uncomfortable', 'fairly uncomfortable'))
    """
    a_wz = weighted.get("seat_point_acc_wk",  # a full car's at its seat position
                        weighted.get(outputs.POINT, weighted["body_acc_wk"]))
    axes = {"z": a_wz}
    if "pitch_acc_we" in weighted:  # a quarter car does not pitch: a_v is its a_wz
        axes["ry"] = weighted["pitch_acc_we"]
    if "roll_acc_we" in weighted:  # a full car rolls
        axes["rx"] = weighted["roll_acc_we"]
    factors = {k: SEAT_COMFORT_AXES[k][1] for k in axes}
    a_v = float(vibration_total_value(axes, factors))
    return ComfortVerdict(a_v, a_wz, axes.get("ry", 0.0), factors, comfort_band(a_v))


def select_rms_batch(vehicle: HalfCar, designs: Suspension, road: Road | str,
                     speed: float, names: Sequence[str], *, point: float | None = None,
                     independent: bool = False) -> np.ndarray:
    """RMS of any registered outputs (:mod:`lti.outputs`), one solve per design.

    The weighting filters are appended only when a weighted output (or one derived from
    them, such as ``comfort_av``) is asked for; derived and aggregate outputs are computed
    from the solved columns.

    Parameters
    ----------
    vehicle : HalfCar
        The car.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.
    road : Road or str
        A Road, or an ISO 8608 grade ``"A"``-``"H"``.
    speed : float
        Vehicle speed, m/s.
    names : sequence of str
        Registered output names (:func:`lti.outputs.names`).
    point : float, optional
        A body point this far ahead of the CG, m (needed by ``point_acc_wk``).
    independent : bool
        Independent front and rear road inputs instead of the wheelbase delay.

    Returns
    -------
    ndarray, shape (N, len(names))
        SI units; a row of ``inf`` marks a design without a stationary RMS.

    Raises
    ------
    ValueError
        For an unknown output name, or one that needs a point when none is given (or a
        seat on a car without one).

    Examples
    --------
    >>> import numpy as np
    >>> from lti import HalfCar, Suspension
    >>> from lti.comfort import select_rms_batch
    >>> values = np.array([[40e3, 2000.0]])
    >>> r = select_rms_batch(HalfCar(), Suspension.batch("k | c", values, values), "A", 10.0,
    ...                      ["body_acc", "body_acc_wk"])
    >>> print(np.round(r, 4))
    [[0.1849 0.1611]]
    """
    point = check_point(vehicle, point)
    seat = vehicle.seat is not None
    names = outputs.check(names, point, seat=seat)
    if outputs.needs_weighting(names, point, seat=seat):
        r = weighted_rms_batch(vehicle, designs, road, speed, point=point,
                               independent=independent)
        columns = outputs.solved_columns(point, seat=seat)
    else:
        r = rms_batch(vehicle, designs, road, speed, independent=independent)
        columns = outputs.raw_columns(seat)
    return outputs.derive(r, columns, names, outputs.Context(vehicle, point))
