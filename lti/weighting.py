"""ISO 2631-1 frequency weightings Wk, Wd, We as exact linear filters, and the comfort scale.

The weightings
--------------
ISO 2631-1:1997 Annex A (identical to ISO 8041:2005 / ISO 8041-1:2017 Formulae (1)-(5) and
Table 3) defines every weighting as a product of rational factors in ``s`` (rad/s)::

    H_h(s) = s^2 / (s^2 + w1 s / Q1 + w1^2)                        band-limiting high-pass
    H_l(s) = w2^2 / (s^2 + w2 s / Q2 + w2^2)                       band-limiting low-pass
    H_t(s) = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)               acceleration-velocity
    H_s(s) = (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) * (w5/w6)^2   upward step
    W(s)   = K H_h(s) H_l(s) H_t(s) H_s(s),                        w_i = 2 pi f_i

A corner at infinity removes its factor (``f5 = f6 = inf``: no upward step).  The input is
acceleration and the output weighted acceleration, both in m/s^2 (rad/s^2 for We on
rotational axes).  Parameters (Hz only here; everything else is rad/s):

=====  ====  =====  ====  ====  ====  ====  ====  ====  ====  =====  ===
name   f1    f2     f3    f4    Q4    f5    Q5    f6    Q6    Q1,Q2  K
=====  ====  =====  ====  ====  ====  ====  ====  ====  ====  =====  ===
Wk     0.4   100    12.5  12.5  0.63  2.37  0.91  3.35  0.91  1/√2   1
Wd     0.4   100    2     2     0.63  inf   -     inf   -     1/√2   1
We     0.4   100    1     1     0.63  inf   -     inf   -     1/√2   1
=====  ====  =====  ====  ====  ====  ====  ====  ====  ====  =====  ===

Wk: vertical (z) on the seat or floor; Wd: horizontal (x, y); We: rotational (rx, ry, rz)
on the seat surface.  For the half-car, body bounce at the seat takes Wk and
pitch (rotation about the lateral y axis, ``ry``) takes We.

Sources checked (third-party copies; the ISO texts themselves could not be retrieved)
-------------------------------------------------------------------------------------
* Larson Davis, *HVM200 Reference Manual*, Table 3.1 "Parameters and transfer functions of
  the frequency weightings (source: ISO 8041)" and the MATLAB listing above it
  (https://manualshive.com/en/manual/larson-davis/hvm200/3698114?page=33 and
  https://www.easymanua.ls/larson-davis/hvm200/manual/686640?p=30): every parameter in the
  table above, second-order Butterworth band limits (Q1 = Q2 = 1/√2), ``H_t`` as
  ``[1/w3, 1] / [1/w4^2, 1/(Q4 w4), 1]`` and ``H_s`` as
  ``[1/w5^2, 1/(Q5 w5), 1] w5^2/w6^2 / [1/w6^2, 1/(Q6 w6), 1]`` (the ``(w5/w6)^2`` factor).
* jmrplens/phonometry, ``src/phonometry/vibration/human/exposure.py`` (ISO 8041-1:2017
  Formulae (1)-(5) and Table 3, the same formulas and parameters) and
  ``tests/reference_data/vibration.py`` (ISO 8041-1:2017 Annex B, Tables B.3 Wd, B.4 We,
  B.8 Wk, factors to 4 significant figures at the exact band centres ``10^(n/10)`` Hz).
  The formulas here reproduce all 111 of those factors within their print rounding.
* projectchrono/chrono, ``src/chrono/utils/ChFilters.cpp`` (``ChISO2631_1_Wk``/``_Wd``):
  the same parameters; its upward step has the DC gain ``(w5/w6)^2``, as above.
* ISO 2631-1:1997 Table 3 (Wk, Wd, 0.1-400 Hz, factor x 1000) as transcribed in public code
  in the search index (one full copy; two partial ones agree on Wk 0.5-80 Hz and, one of
  them, on Wd 1-50 Hz including the 212 below).  These values are the formulas evaluated at
  the *nominal* band labels (0.125, 0.16, ..., 160 Hz), not at ``10^(n/10)`` Hz: e.g. Wk(0.125 Hz)
  = 48.6 per mille, Wk(10^-0.9 Hz) = 49.3.  Three entries disagree with the formulas by more
  than their rounding: Wk(1.25 Hz) = 484 (formula 484.55), Wk(16 Hz) = 768 (768.70) and
  Wd(10 Hz) = 212 (formula 201.7; ISO 8041-1 Table B.3 has 0.2017), the last a misprint.
  The tests record all three.

Realisation
-----------
:func:`weighting_statespace` cascades one scaled second-order section per factor,
``x1' = w x2``, ``x2' = -w x1 - (w/Q) x2 + w u``, so every entry of ``A`` is of the order of
a corner frequency (at most ``w2/Q2 = 889`` rad/s) instead of the coefficients of one
companion form of the 8th-order product (1 to 6.8e12 for Wk).  It is exact (no bilinear
transform, no FFT), strictly proper (``D = 0``, from the low-pass) and Hurwitz.

Comfort (ISO 2631-1:1997 clause 8.2 and Annex C)
------------------------------------------------
* Vibration total value ``a_v = sqrt(sum_j k_j^2 a_wj^2)`` (Eq. (10) form).  Seated comfort
  factors :data:`SEAT_COMFORT_AXES`: seat surface x, y (Wd) and z (Wk) ``k = 1``; rotational
  rx, ry, rz (We) ``k = 0.63, 0.40, 0.20`` m/rad.  NOT VERIFIED: no retrievable source gave
  these comfort factors or their clause number (the task cites 8.2.3); the values are the
  commissioning brief's.  (Sources seen give only the health factors ``1.4, 1.4, 1``, which
  belong to clause 7.2.3 and are not used here.)
* :func:`comfort_band`: the Annex C reactions for public transport, with overlapping
  ranges, all of which are returned.  Only secondary sources were found (public
  ride-comfort codes quoting the table, partly simplified); the standard's page was not.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Real
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ._validate import nonnegative_finite, positive_finite
from .errors import InputError

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    import control

__all__ = [
    "WeightingParameters",
    "ISO2631_WEIGHTINGS",
    "SEAT_COMFORT_AXES",
    "COMFORT_REACTIONS",
    "weighting_parameters",
    "iso2631",
    "weighting_statespace",
    "weighting_response",
    "weighting_magnitude",
    "vibration_total_value",
    "comfort_band",
]

_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)
_TWO_PI = 2.0 * math.pi


def _corner(name: str, value: object) -> float:
    """A corner frequency, Hz: positive, finite or ``math.inf`` (factor absent)."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputError(f"{name} must be a positive number or math.inf, got {value!r}")
    v = float(value)
    if not v > 0.0:  # also rejects nan
        raise InputError(f"{name} must be a positive number or math.inf, got {value!r}")
    return v


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 2631-1 Annex A / ISO 8041-1 Table 3 weighting.

    Parameters
    ----------
    name : str
        Label, e.g. ``"Wk"``.
    f1, f2 : float
        Band-limiting high-pass and low-pass corners, Hz (``0 < f1 < f2 < inf``).
    q1, q2 : float
        Their quality factors (``1/sqrt(2)``: second-order Butterworth).
    f3, f4 : float
        Acceleration-velocity transition zero and pole corners, Hz; ``math.inf`` removes the
        zero (``f3``) or the whole factor (``f3 = f4 = inf``).  ``f4 = inf`` with finite
        ``f3`` would be improper and is rejected.
    q4 : float
        Quality factor of the transition pole pair.
    f5, q5, f6, q6 : float
        Upward-step zero and pole corners (Hz) and quality factors; ``f5 = f6 = inf``
        removes the step.  Both corners are finite or both infinite.
    k : float
        Gain ``K`` (dimensionless).
    """

    name: str
    f1: float
    f2: float
    f3: float = math.inf
    f4: float = math.inf
    q4: float = 1.0
    f5: float = math.inf
    q5: float = 1.0
    f6: float = math.inf
    q6: float = 1.0
    q1: float = _Q_BUTTERWORTH
    q2: float = _Q_BUTTERWORTH
    k: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"name must be a non-empty string, got {self.name!r}")
        for field in ("f1", "f2", "q1", "q2", "q4", "q5", "q6", "k"):
            object.__setattr__(self, field, positive_finite(field, getattr(self, field)))
        for field in ("f3", "f4", "f5", "f6"):
            object.__setattr__(self, field, _corner(field, getattr(self, field)))
        if not self.f1 < self.f2:
            raise InputError(f"f1 must be below f2, got f1={self.f1!r}, f2={self.f2!r}")
        if math.isinf(self.f4) and not math.isinf(self.f3):
            raise InputError(f"f3 must be math.inf when f4 is (improper transition), "
                             f"got f3={self.f3!r}")
        if math.isinf(self.f5) != math.isinf(self.f6):
            raise InputError(f"f5 and f6 must be both finite or both math.inf, "
                             f"got f5={self.f5!r}, f6={self.f6!r}")


#: ISO 2631-1:1997 Annex A (= ISO 8041-1:2017 Table 3) parameters of Wk, Wd and We.
ISO2631_WEIGHTINGS: dict[str, WeightingParameters] = {
    "Wk": WeightingParameters("Wk", f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63,
                              f5=2.37, q5=0.91, f6=3.35, q6=0.91),
    "Wd": WeightingParameters("Wd", f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63),
    "We": WeightingParameters("We", f1=0.4, f2=100.0, f3=1.0, f4=1.0, q4=0.63),
}
_BY_LOWER = {key.lower(): key for key in ISO2631_WEIGHTINGS}

#: Seated comfort, seat surface: axis -> (weighting, multiplying factor k).  ``k`` is
#: dimensionless for x, y, z and in m/rad for rx, ry, rz (so ``k a_w`` is in m/s^2).
#: Values from the commissioning brief (ISO 2631-1 clause 8.2); see the module docstring.
SEAT_COMFORT_AXES: dict[str, tuple[str, float]] = {
    "x": ("Wd", 1.0),
    "y": ("Wd", 1.0),
    "z": ("Wk", 1.0),
    "rx": ("We", 0.63),
    "ry": ("We", 0.40),
    "rz": ("We", 0.20),
}

#: ISO 2631-1:1997 Annex C, likely reactions in public transport: (label, low, high) in
#: m/s^2 of the vibration total value.  "less than" is ``[0, high)``, "greater than" is
#: ``(low, inf)``, "a to b" is the closed ``[a, b]``; the ranges overlap.
COMFORT_REACTIONS: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)


def weighting_parameters(name: str | WeightingParameters) -> WeightingParameters:
    """Look up ``"Wk"``, ``"Wd"`` or ``"We"`` (case-insensitive); parameters pass through.

    Parameters
    ----------
    name : str or WeightingParameters
        The weighting's name (a key of :data:`ISO2631_WEIGHTINGS`), or parameters that are
        returned as they are.

    Returns
    -------
    WeightingParameters
        The weighting's parameters (corner frequencies in Hz, as in ISO 8041-1 Table 3).

    Raises
    ------
    ValueError
        For any other name (or an object that is neither a str nor parameters).

    References
    ----------
    ISO 2631-1:1997, Annex A; ISO 8041-1:2017, Table 3 (the same parameters).

    Examples
    --------
    >>> weighting_parameters("wk") is weighting_parameters("Wk")
    True
    """
    if isinstance(name, WeightingParameters):
        return name
    key = _BY_LOWER.get(name.lower()) if isinstance(name, str) else None
    if key is None:
        valid = ", ".join(repr(k) for k in ISO2631_WEIGHTINGS)
        raise InputError(f"name must be one of {valid} (case-insensitive), got {name!r}")
    return ISO2631_WEIGHTINGS[key]


def _sections(p: WeightingParameters) -> list[tuple[np.ndarray, float, float]]:
    """The factors as second-order sections ``(b, w, q)``, rad/s.

    Each section is ``(b[0] s^2 + b[1] s + b[2]) / (s^2 + (w/q) s + w^2)``, exactly equal
    to one factor of Annex A (the gain ``K`` is folded into the transition's numerator).
    """
    w1, w2 = _TWO_PI * p.f1, _TWO_PI * p.f2
    out = [(np.array([1.0, 0.0, 0.0]), w1, p.q1),  # H_h
           (np.array([0.0, 0.0, w2**2]), w2, p.q2)]  # H_l
    k = p.k
    if not math.isinf(p.f4):  # H_t = w4^2 (1 + s/w3) / (s^2 + (w4/Q4) s + w4^2)
        w4 = _TWO_PI * p.f4
        b1 = 0.0 if math.isinf(p.f3) else w4**2 / (_TWO_PI * p.f3)
        out.append((k * np.array([0.0, b1, w4**2]), w4, p.q4))
        k = 1.0
    if not math.isinf(p.f5):  # H_s = (s^2 + (w5/Q5) s + w5^2) / (s^2 + (w6/Q6) s + w6^2)
        w5, w6 = _TWO_PI * p.f5, _TWO_PI * p.f6
        out.append((k * np.array([1.0, w5 / p.q5, w5**2]), w6, p.q6))
        k = 1.0
    if k != 1.0:  # no transition and no step: K multiplies the low-pass
        b, w, q = out[1]
        out[1] = (k * b, w, q)
    return out


def iso2631(name: str | WeightingParameters) -> control.TransferFunction:
    """The weighting as a python-control ``TransferFunction`` (s in rad/s).

    Parameters
    ----------
    name : str
        ``"Wk"``, ``"Wd"`` or ``"We"`` (case-insensitive), or a :class:`WeightingParameters`.

    Returns
    -------
    control.TransferFunction
        SISO, input acceleration (m/s^2), output weighted acceleration (m/s^2); the product
        of the Annex A factors, polynomials in descending powers of ``s``.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    p = weighting_parameters(name)
    import control  # lazy: python-control costs ~0.5 s to import; the H2 core never needs it

    num, den = np.array([1.0]), np.array([1.0])
    for b, w, q in _sections(p):
        num = np.polymul(num, b)
        den = np.polymul(den, [1.0, w / q, w**2])
    return control.tf(np.trim_zeros(num, "f"), den, name=p.name, inputs="a", outputs="a_w")


def weighting_statespace(
    name: str | WeightingParameters,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A well-conditioned, exact, real state-space realisation of the weighting.

    ``x' = A x + B a``, ``a_w = C x + D a`` with ``a`` the acceleration (m/s^2) and ``a_w``
    the weighted acceleration (m/s^2); ``n = 8`` for Wk and 6 for Wd and We.

    Parameters
    ----------
    name : str
        ``"Wk"``, ``"Wd"`` or ``"We"`` (case-insensitive), or a :class:`WeightingParameters`.

    Returns
    -------
    A : ndarray, shape (n, n)
        Block lower-triangular, one 2x2 block ``[[0, w], [-w, -w/Q]]`` (rad/s) per factor,
        in the order high-pass, low-pass, transition, step; Hurwitz.
    B : ndarray, shape (n, 1)
        Input column, rad/s.
    C : ndarray, shape (1, n)
        Output row (dimensionless).
    D : ndarray, shape (1, 1)
        Zero: the weighting is strictly proper.

    Raises
    ------
    ValueError
        For an unknown name.

    Notes
    -----
    Section ``(b2 s^2 + b1 s + b0) / (s^2 + (w/Q) s + w^2)`` is realised as
    ``x1' = w x2``, ``x2' = -w x1 - (w/Q) x2 + w u``, ``y = c1 x1 + c2 x2 + b2 u`` with
    ``c1 = b0/w^2 - b2`` and ``c2 = (b1 - b2 w/Q)/w``: ``x1`` is the section's low-pass
    response and ``x2 = x1'/w``, so states and entries stay of order one and of order ``w``.
    """
    p = weighting_parameters(name)
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.ones((1, 1))
    for b, w, q in _sections(p):
        Ai = np.array([[0.0, w], [-w, -w / q]])
        Bi = np.array([[0.0], [w]])
        Ci = np.array([[b[2] / w**2 - b[0], (b[1] - b[0] * w / q) / w]])
        Di = np.array([[b[0]]])
        n = A.shape[0]
        A = np.block([[A, np.zeros((n, 2))], [Bi @ C, Ai]])
        B = np.vstack([B, Bi @ D])
        C = np.hstack([Di @ C, Ci])
        D = Di @ D
    return A, B, C, D


def _frequencies(f_hz: npt.ArrayLike) -> np.ndarray:
    f = np.asarray(f_hz, dtype=float)
    if not np.all(np.isfinite(f) & (f >= 0.0)):
        raise InputError(f"f_hz must be non-negative finite frequencies (Hz), got {f_hz!r}")
    return f


def weighting_response(name: str | WeightingParameters, f_hz: npt.ArrayLike) -> np.ndarray:
    """Complex frequency response ``W(j 2 pi f)`` evaluated directly from the Annex A factors.

    Parameters
    ----------
    name : str
        ``"Wk"``, ``"Wd"`` or ``"We"`` (case-insensitive), or a :class:`WeightingParameters`.
    f_hz : array_like
        Frequencies, Hz (>= 0).

    Returns
    -------
    ndarray of complex, shape of ``f_hz``
        Dimensionless (weighted acceleration per acceleration).
    """
    p = weighting_parameters(name)
    s = 1j * _TWO_PI * _frequencies(f_hz)
    w1, w2 = _TWO_PI * p.f1, _TWO_PI * p.f2
    h = s**2 / (s**2 + w1 * s / p.q1 + w1**2)  # H_h
    h = h * w2**2 / (s**2 + w2 * s / p.q2 + w2**2)  # H_l
    if not math.isinf(p.f4):  # H_t
        w4 = _TWO_PI * p.f4
        zero = 1.0 if math.isinf(p.f3) else 1.0 + s / (_TWO_PI * p.f3)
        h = h * zero / (1.0 + s / (p.q4 * w4) + s**2 / w4**2)
    if not math.isinf(p.f5):  # H_s
        w5, w6 = _TWO_PI * p.f5, _TWO_PI * p.f6
        h = h * ((1.0 + s / (p.q5 * w5) + s**2 / w5**2)
                 / (1.0 + s / (p.q6 * w6) + s**2 / w6**2) * (w5 / w6) ** 2)
    return p.k * h


def weighting_magnitude(name: str | WeightingParameters, f_hz: npt.ArrayLike) -> np.ndarray:
    """Weighting factor ``|W(j 2 pi f)|`` from the Annex A factors (for plots and tests).

    Parameters
    ----------
    name : str
        ``"Wk"``, ``"Wd"`` or ``"We"`` (case-insensitive), or a :class:`WeightingParameters`.
    f_hz : array_like
        Frequencies, Hz (>= 0).

    Returns
    -------
    ndarray, shape of ``f_hz``
        Dimensionless weighting factor (0 at 0 Hz).
    """
    return np.abs(weighting_response(name, f_hz))


def vibration_total_value(a_w: Mapping[str, npt.ArrayLike],
                          factors: Mapping[str, float] | None = None) -> float | np.ndarray:
    """Vibration total value ``a_v = sqrt(sum_j (k_j a_wj)^2)`` over the given axes.

    This is the one implementation of ISO 2631-1 clause 8.2 in the tool: the comfort
    verdict of :func:`lti.comfort.comfort_verdict` and the ``comfort_av`` output of
    :mod:`lti.outputs` both call it.

    Parameters
    ----------
    a_w : mapping of str to float or array_like
        Frequency-weighted r.m.s. value per axis: ``"x"``, ``"y"``, ``"z"`` in m/s^2,
        ``"rx"``, ``"ry"``, ``"rz"`` in rad/s^2 (each weighted as in
        :data:`SEAT_COMFORT_AXES`), e.g. ``{"z": 0.4, "ry": 0.3}`` for a half-car seat.
        Arrays (one value per design) broadcast; an infinite r.m.s. (a design without a
        stationary response) gives an infinite ``a_v``.
    factors : mapping of str to float, optional
        Multiplying factors ``k_j`` per axis (m/rad for rotational axes); defaults to the
        seated-comfort factors of :data:`SEAT_COMFORT_AXES`.

    Returns
    -------
    float or ndarray
        ``a_v``, m/s^2 (an array when any value is an array).

    Raises
    ------
    ValueError
        If ``a_w`` is empty, has an axis without a factor, or a value is negative or NaN.

    Examples
    --------
    >>> round(vibration_total_value({"z": 0.3, "ry": 0.5}), 4)  # sqrt(0.3^2 + (0.4 0.5)^2)
    0.3606
    """
    if factors is None:
        factors = {axis: k for axis, (_, k) in SEAT_COMFORT_AXES.items()}
    if not isinstance(a_w, Mapping) or not a_w:
        raise InputError(f"a_w must be a non-empty mapping of axis to r.m.s. value, got {a_w!r}")
    total = 0.0
    scalar = True
    for axis, value in a_w.items():
        if axis not in factors:
            raise InputError(f"a_w has axis {axis!r} with no multiplying factor; "
                             f"known axes: {', '.join(map(repr, factors))}")
        k = nonnegative_finite(f"factors[{axis!r}]", factors[axis])
        v = np.asarray(value, dtype=float)
        scalar = scalar and v.ndim == 0
        if np.any(np.isnan(v) | (v < 0)):
            raise InputError(f"a_w[{axis!r}] must be a non-negative finite number, got "
                             f"{value!r}"[:200])
        total = total + (k * v) ** 2  # a float or an array
    a_v = np.sqrt(total)
    return float(a_v) if scalar else a_v


def comfort_band(a_v: float) -> tuple[str, ...]:
    """ISO 2631-1 Annex C comfort reaction(s) to a vibration total value.

    Parameters
    ----------
    a_v : float
        Vibration total value, m/s^2 (>= 0).

    Returns
    -------
    tuple of str
        Every label of :data:`COMFORT_REACTIONS` whose range contains ``a_v``, mildest
        first; one or two labels, since the printed ranges overlap (e.g. 0.55 m/s^2 is both
        "a little uncomfortable" and "fairly uncomfortable").  Range ends: "less than 0.315"
        excludes 0.315, "greater than 2" excludes 2, the "a to b" ranges include both ends.
    """
    a = nonnegative_finite("a_v", a_v)
    labels = []
    for label, low, high in COMFORT_REACTIONS:
        if low == 0.0:
            inside = a < high
        elif math.isinf(high):
            inside = a > low
        else:
            inside = low <= a <= high
        if inside:
            labels.append(label)
    return tuple(labels)
