"""Frequency responses and analytic output PSDs ``|H(jw)|^2 S(w)`` of the half-car.

:func:`frequency_response` and :func:`output_psd` work in rad/s; :func:`to_one_sided_hz`
converts a two-sided PSD in rad/s to the one-sided PSD per Hz that Welch's method and the
plots use, and :func:`output_psd_hz` gives that PSD at frequencies in Hz for the raw
outputs and their ISO 2631-1 weighted ones (``halfcar psd``).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import outputs
from .model import build_model
from .norm import as_road, rms
from .road import Road
from .suspension import Suspension, as_suspension
from .vehicle import HalfCar
from .weighting import weighting_response

__all__ = ["frequency_response", "output_psd", "output_psd_hz", "to_one_sided_hz"]


def frequency_response(vehicle: HalfCar, suspension: Suspension | str,
                       omega: npt.ArrayLike) -> np.ndarray:
    """Road-elevation to output frequency response.

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), or a preset's name.
    omega : array_like
        Angular frequencies, rad/s.

    Returns
    -------
    ndarray, shape (len(omega), 6, 2), complex; (len(omega), 7, 2) with a seat
        ``H[:, i, j]`` from the road under wheel ``j`` (front, rear; m) to output ``i`` of
        :func:`lti.outputs.raw_columns` (units of the output per m); a quarter car's
        (len(omega), 3 or 4, 1), its one wheel.

    Examples
    --------
    >>> from lti.suspension import Suspension
    >>> H = frequency_response(HalfCar(), Suspension("S1"), [1.0, 10.0])
    >>> H.shape
    (2, 6, 2)
    """
    s = as_suspension(suspension)
    front, rear = s.front, s.rear  # one design (an error for a batch)
    m = build_model(vehicle, front.network, front.vector, rear.network, rear.vector,
                    anti_roll=s.anti_roll)
    w = np.asarray(omega, dtype=float)
    n = m.n_states
    X = np.linalg.solve(1j * w[:, None, None] * np.eye(n) - m.A[0], np.broadcast_to(
        m.E[0], (len(w), *m.E[0].shape)))
    return m.C[0] @ X + m.D[0]


def output_psd(vehicle: HalfCar, suspension: Suspension | str, road: Road | str, speed: float,
               omega: npt.ArrayLike, *, independent: bool = False) -> np.ndarray:
    """Two-sided PSD of each output on a random road, ``S_y(w) = |H_f + H_r e^{-jw tau}|^2 S(w)``.

    The rear wheel sees the front road delayed by ``tau = (a + b)/u``
    (:meth:`lti.road.Road.delay`).

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), or a preset's name.
    road : Road or str
        The random road, or an ISO 8608 grade ``"A"``-``"H"``.
    speed : float
        Vehicle speed, m/s.
    omega : array_like
        Angular frequencies, rad/s.
    independent : bool, default False
        Independent wheel inputs, each with the road's PSD: ``(|H_f|^2 + |H_r|^2) S(w)``.

    Returns
    -------
    ndarray, shape (len(omega), 6), or (len(omega), 7) with a seat
        Units (output unit)^2 s/rad; ``int_-inf^inf S_y dw`` is the variance.

    Raises
    ------
    ValueError
        If ``speed`` lies outside :data:`lti.road.SPEED_RANGE`.
    """
    w = np.asarray(omega, dtype=float)
    road = as_road(road)
    H = frequency_response(vehicle, suspension, w)
    S = road.temporal_psd(w, speed)[:, None]
    if H.shape[2] == 1:  # a quarter car's one wheel
        return np.abs(H[:, :, 0]) ** 2 * S
    if independent:
        return (np.abs(H[:, :, 0]) ** 2 + np.abs(H[:, :, 1]) ** 2) * S
    tau = vehicle.input_delay(road, speed)
    return np.abs(H[:, :, 0] + H[:, :, 1] * np.exp(-1j * w * tau)[:, None]) ** 2 * S


def output_psd_hz(vehicle: HalfCar, suspension: Suspension | str, road: Road | str,
                  speed: float, frequency_hz: npt.ArrayLike, *,
                  independent: bool = False) -> dict[str, np.ndarray]:
    """One-sided PSD per Hz of the six outputs and of their ISO 2631-1 weighted ones.

    The weighted PSD of an acceleration is ``|W(j 2 pi f)|^2`` times its PSD
    (:func:`lti.weighting.weighting_response`).

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), or a preset's name.
    road : Road or str
        The random road, or an ISO 8608 grade ``"A"``-``"H"``.
    speed : float
        Vehicle speed, m/s.
    frequency_hz : array_like
        Frequencies, Hz.
    independent : bool, default False
        Independent wheel inputs instead of the wheelbase delay.

    Returns
    -------
    dict of str to ndarray
        ``{output: PSD}``, each of the shape of ``frequency_hz``, (output unit)^2/Hz: the
        outputs of :data:`lti.model.OUTPUTS`, then :data:`lti.outputs.WEIGHTED` (with a
        seat, ``seat_acc`` and ``seat_acc_wk`` too).

    Raises
    ------
    UnstableDesignError
        If the design has no stationary response (:func:`lti.norm.rms`).

    Examples
    --------
    >>> from lti.suspension import Suspension
    >>> S = output_psd_hz(HalfCar(), Suspension("S1"), "A", 10.0, [1.0, 2.0])
    >>> list(S)[:2], S["body_acc_wk"].shape
    (['body_acc', 'pitch_acc'], (2,))
    """
    rms(vehicle, suspension, road, speed)  # refuses a design with no stationary PSD
    f = np.asarray(frequency_hz, dtype=float)
    S = to_one_sided_hz(output_psd(vehicle, suspension, road, speed, 2 * np.pi * f,
                                   independent=independent))
    seat, car = vehicle.seat is not None, vehicle.kind
    cols = {n: S[:, i] for i, n in enumerate(outputs.raw_columns(seat, car))}
    for w in outputs.names(("weighted",), seat=seat, car=car):
        o = outputs.REGISTRY[w]
        if not o.source:  # the floor's: a body point, not a column's weighting
            continue
        cols[w] = cols[o.source] * np.abs(weighting_response(o.weighting, f)) ** 2
    return cols


def to_one_sided_hz(psd_rad: npt.ArrayLike) -> np.ndarray:
    """Two-sided PSD per rad/s -> one-sided PSD per Hz (multiply by 4 pi).

    Parameters
    ----------
    psd_rad : array_like
        Two-sided PSD, (unit)^2 s/rad.

    Returns
    -------
    ndarray
        One-sided PSD, (unit)^2/Hz, the shape of ``psd_rad``.
    """
    return 4.0 * np.pi * np.asarray(psd_rad)
