"""ISO 8608 random roads: grades (Table 1), PSD (eq 22) and shaping filter (eq 23).

Conventions (NOTES point 7)
---------------------------
* ``G_q(n)`` is the **one-sided spatial** displacement PSD, m^3 (m^2 per cycle/m), so that
  the profile variance is ``int_0^inf G_q(n) dn``.  Eq (22) with ``W = 2``:
  ``G_q(n) = G_q(n0) (n/n0)^-2``, ``n0 = 0.1`` cycle/m.
* The shaping filter of eq (23) is ``z' = -2 pi n1 u z + sigma w(t)``, where ``w`` is
  **unit-intensity** white noise, ``E[w(t) w(t')] = delta(t - t')`` (two-sided PSD 1 per Hz,
  one-sided 2 per Hz).  For the generated road to have the one-sided PSD of eq (22), the
  gain must be ``sigma = pi n0 sqrt(2 G_q(n0) u)``, i.e. eq (23)'s ``2 pi n0 sqrt(G_q(n0) u)``
  divided by sqrt(2).  Equivalently, eq (23) as printed is right when ``w`` has a one-sided
  PSD of 1 (intensity 1/2).  With this gain the spatial PSD of the filtered road is
  ``G_q(n0) n0^2 / (n^2 + n1^2)``, which is eq (22) for ``n >> n1``.
* ``n1`` (cycle/m) is the lower cut-off; its default ``0.011`` is the value used with this
  filter in the GB 7031 / ISO 8608 literature.  The reports show its effect.
* The rear wheel sees the front road delayed by ``tau = (a + b)/u``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._validate import positive_finite, validate_fields
from .errors import InputError

__all__ = [
    "ISO8608_GRADES",
    "N0",
    "DEFAULT_N1",
    "Road",
    "spatial_psd",
    "generate_profile",
    "check_speed",
    "N1_RANGE",
    "SPEED_RANGE",
]

#: Reference spatial frequency n0, cycle/m.
N0 = 0.1
#: Default lower cut-off spatial frequency n1 of the shaping filter, cycle/m.
DEFAULT_N1 = 0.011

#: Table 1: G_q(n0) in m^3 (lower limit, geometric mean, upper limit) for grades A-H.
ISO8608_GRADES = {
    g: (lo * 1e-6, mid * 1e-6, hi * 1e-6)
    for g, (lo, mid, hi) in {
        "A": (8, 16, 32),
        "B": (32, 64, 128),
        "C": (128, 256, 512),
        "D": (512, 1024, 2048),
        "E": (2048, 4096, 8192),
        "F": (8192, 16384, 32768),
        "G": (32768, 65536, 131072),
        "H": (131072, 262144, 524288),
    }.items()
}
_LEVELS = {"lower": 0, "mean": 1, "upper": 2}


def spatial_psd(n: npt.ArrayLike, gq0: float, n0: float = N0, w: float = 2.0) -> np.ndarray:
    """Eq (22): one-sided spatial PSD ``G_q(n) = G_q(n0) (n/n0)^-W``.

    Parameters
    ----------
    n : array_like
        Spatial frequency, cycle/m (> 0).
    gq0 : float
        ``G_q(n0)``, m^3.
    n0 : float, default 0.1
        Reference spatial frequency, cycle/m.
    w : float, default 2.0
        Waviness exponent ``W`` (ISO 8608 uses 2).

    Returns
    -------
    ndarray
        PSD in m^3, the shape of ``n``.

    References
    ----------
    ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured data.
    """
    n = np.asarray(n, dtype=float)
    return gq0 * (n / n0) ** (-w)


#: Accepted cut-off n1, cycle/m (the upper end scales with n0).
N1_RANGE = (1e-4, 0.05)
#: Roughest accepted G_q(n0), m^3 (grade H's upper limit is 5.2e-4).
GQ0_MAX = 1.0
#: Accepted vehicle speeds, m/s.
SPEED_RANGE = (0.01, 1000.0)


def check_speed(speed: float) -> float:
    """Check a vehicle speed against :data:`SPEED_RANGE`.

    Parameters
    ----------
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    float
        ``speed`` as a float, m/s.

    Raises
    ------
    TypeError
        If ``speed`` is not a real number.
    ValueError
        If ``speed`` is not positive and finite, or lies outside :data:`SPEED_RANGE`.
    """
    u = positive_finite("speed", speed)
    if not SPEED_RANGE[0] <= u <= SPEED_RANGE[1]:
        raise InputError(f"speed must lie between {SPEED_RANGE[0]:g} and {SPEED_RANGE[1]:g} "
                         f"m/s, got {u:g}")
    return u


@dataclass(frozen=True)
class Road:
    """A random road: roughness ``G_q(n0)`` and the shaping filter's cut-off ``n1``.

    Parameters
    ----------
    gq0 : float
        Roughness coefficient ``G_q(n0)``, m^3.
    n1 : float
        Lower cut-off spatial frequency, cycle/m.
    n0 : float
        Reference spatial frequency, cycle/m.
    name : str
        Label used in reports (the grade letter for :meth:`iso`).

    Raises
    ------
    TypeError
        If ``gq0``, ``n1`` or ``n0`` is not a real number.
    ValueError
        If one of them is not positive and finite, ``n1`` lies outside :data:`N1_RANGE`
        (its upper end scaled by ``n0 / 0.1``) or ``gq0`` exceeds 1 m^3.

    References
    ----------
    ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured data.
    """

    gq0: float
    n1: float = DEFAULT_N1
    n0: float = N0
    name: str = ""

    def __post_init__(self) -> None:
        validate_fields(self, positive=("gq0", "n1", "n0"))
        if not N1_RANGE[0] <= self.n1 <= N1_RANGE[1] * self.n0 / N0:
            raise InputError(f"n1 must lie between {N1_RANGE[0]:g} and {N1_RANGE[1]:g} cycle/m "
                             f"(well below n0, or eq (22) no longer describes the road; below "
                             f"1e-4 the road variance swamps the response), got {self.n1:g}")
        if self.gq0 > GQ0_MAX:
            raise InputError(f"gq0 must be at most {GQ0_MAX:g} m^3 (far rougher than ISO 8608 "
                             f"grade H), got {self.gq0:g}")

    @classmethod
    def iso(cls, grade: str, level: str = "mean", n1: float = DEFAULT_N1) -> Road:
        """ISO 8608 grade ``'A'``..``'H'`` at its ``'lower'``, ``'mean'`` or ``'upper'`` value.

        "Class A" in the paper's tables is the geometric mean (NOTES point 9).

        Parameters
        ----------
        grade : str
            Road class ``'A'`` to ``'H'`` (case-insensitive).
        level : {'mean', 'lower', 'upper'}, default 'mean'
            Which value of Table 1 to take: the geometric mean or a class limit.
        n1 : float, default 0.011
            Lower cut-off spatial frequency of the shaping filter, cycle/m.

        Returns
        -------
        Road
            The road, named after its grade letter.

        Raises
        ------
        ValueError
            If ``grade`` or ``level`` is not one of the allowed values, or ``n1`` is out of
            range.

        References
        ----------
        ISO 8608:2016, Table 1.

        Examples
        --------
        >>> road = Road.iso("C")
        >>> road.gq0, road.name
        (0.000256, 'C')
        >>> f"{road.variance():.4g}"
        '0.0003656'
        """
        key = str(grade).upper()
        if key not in ISO8608_GRADES:
            raise InputError(f"road grade must be one of A-H, got {grade!r}")
        if level not in _LEVELS:
            raise InputError(f"road level must be 'lower', 'mean' or 'upper', got {level!r}")
        return cls(ISO8608_GRADES[key][_LEVELS[level]], n1=n1, name=key)

    def as_dict(self) -> dict:
        """Serialise the road: the one form used for JSON inputs and checkpoints.

        Returns
        -------
        dict
            ``{"grade", "gq0", "n1", "n0"}`` in SI units (m^3, cycle/m); ``grade`` is the
            label, ``""`` for a custom roughness.
        """
        return {"grade": self.name, "gq0": self.gq0, "n1": self.n1, "n0": self.n0}

    # -- shaping filter, eq (23) -----------------------------------------------------------
    def pole(self, speed: float) -> float:
        """Pole of the shaping filter of eq (23), ``alpha = 2 pi n1 u``.

        Parameters
        ----------
        speed : float
            Vehicle speed ``u``, m/s.

        Returns
        -------
        float
            ``alpha``, 1/s.

        Raises
        ------
        ValueError
            If ``speed`` lies outside :data:`SPEED_RANGE`.
        """
        return 2.0 * math.pi * self.n1 * check_speed(speed)

    def gain(self, speed: float) -> float:
        """Gain of the shaping filter, ``sigma = pi n0 sqrt(2 G_q(n0) u)``.

        The gain is for unit-intensity white noise (see the module notes: eq (23)'s gain
        divided by sqrt(2)).

        Parameters
        ----------
        speed : float
            Vehicle speed ``u``, m/s.

        Returns
        -------
        float
            ``sigma``, m s^-1/2.

        Raises
        ------
        ValueError
            If ``speed`` lies outside :data:`SPEED_RANGE`.
        """
        return math.pi * self.n0 * math.sqrt(2.0 * self.gq0 * check_speed(speed))

    def variance(self) -> float:
        """Profile variance of the filtered road, ``pi G_q(n0) n0^2 / (2 n1)``.

        Returns
        -------
        float
            Variance of the road elevation, m^2 (independent of speed).
        """
        return math.pi * self.gq0 * self.n0**2 / (2.0 * self.n1)

    def filtered_spatial_psd(self, n: npt.ArrayLike) -> np.ndarray:
        """One-sided spatial PSD of the filtered road, ``G_q(n0) n0^2/(n^2 + n1^2)``.

        Parameters
        ----------
        n : array_like
            Spatial frequency, cycle/m.

        Returns
        -------
        ndarray
            PSD, m^3, the shape of ``n``.
        """
        n = np.asarray(n, dtype=float)
        return self.gq0 * self.n0**2 / (n**2 + self.n1**2)

    def temporal_psd(self, omega: npt.ArrayLike, speed: float) -> np.ndarray:
        """Two-sided temporal PSD of the filtered road, ``sigma^2 / (2 pi (w^2 + alpha^2))``.

        ``int_-inf^inf S dw`` is the variance.

        Parameters
        ----------
        omega : array_like
            Angular frequency, rad/s.
        speed : float
            Vehicle speed, m/s.

        Returns
        -------
        ndarray
            PSD, m^2 s/rad, the shape of ``omega``.

        Raises
        ------
        ValueError
            If ``speed`` lies outside :data:`SPEED_RANGE`.
        """
        omega = np.asarray(omega, dtype=float)
        a, s = self.pole(speed), self.gain(speed)
        return s**2 / (2.0 * math.pi * (omega**2 + a**2))

    def delay(self, wheelbase: float, speed: float) -> float:
        """Rear-wheel delay ``tau = (a + b)/u``.

        Parameters
        ----------
        wheelbase : float
            Wheelbase ``a + b``, m.
        speed : float
            Vehicle speed ``u``, m/s.

        Returns
        -------
        float
            Delay of the rear road input behind the front, s.

        Raises
        ------
        TypeError
            If ``wheelbase`` or ``speed`` is not a real number.
        ValueError
            If ``wheelbase`` is not positive and finite, or ``speed`` lies outside
            :data:`SPEED_RANGE`.
        """
        return positive_finite("wheelbase", wheelbase) / check_speed(speed)


def generate_profile(road: Road, speed: float, dt: float, n_steps: int, *,
                     rng: np.random.Generator | None = None, seed: int | None = None,
                     x0: float | None = None) -> np.ndarray:
    """Sample the filtered road of eq (23) at times ``k dt``, exactly discretised.

    ``z[k+1] = e^{-alpha dt} z[k] + sqrt(sigma^2 (1 - e^{-2 alpha dt}) / (2 alpha)) N(0, 1)``,
    which is the exact transition of the continuous filter (no discretisation error).

    Parameters
    ----------
    road : Road
        The random road (roughness and cut-off).
    speed : float
        Vehicle speed u, m/s.
    dt : float
        Sample interval, s.
    n_steps : int
        Number of samples.
    rng : numpy.random.Generator, optional
        Source of the white noise; takes precedence over ``seed``.
    seed : int, optional
        Seed of a new generator, used when ``rng`` is not given.
    x0 : float, optional
        Initial value, m; drawn from the stationary distribution when omitted.

    Returns
    -------
    ndarray, shape (n_steps,)
        Road elevation, m.

    Raises
    ------
    ValueError
        If ``dt`` is not positive and finite, ``n_steps`` is not a positive integer or
        ``speed`` lies outside :data:`SPEED_RANGE`.

    Examples
    --------
    >>> z = generate_profile(Road.iso("C"), speed=20.0, dt=0.01, n_steps=5, seed=1)
    >>> z.shape
    (5,)
    """
    dt = positive_finite("dt", dt)
    if not isinstance(n_steps, (int, np.integer)) or n_steps < 1:
        raise InputError(f"n_steps must be a positive integer, got {n_steps!r}")
    rng = np.random.default_rng(seed) if rng is None else rng
    a, s = road.pole(speed), road.gain(speed)
    phi = math.exp(-a * dt)
    q = math.sqrt(s**2 * (1.0 - phi**2) / (2.0 * a))
    e = rng.standard_normal(n_steps)
    z = np.empty(n_steps)
    z[0] = math.sqrt(road.variance()) * e[0] if x0 is None else x0
    # z[k] = phi z[k-1] + q e[k], a first-order recursion (scipy.signal.lfilter is exact)
    from scipy.signal import lfilter  # lazy: scipy.signal is slow to import

    z[1:] = lfilter([q], [1.0, -phi], e[1:], zi=[phi * z[0]])[0]
    return z
