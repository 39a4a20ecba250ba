"""Discrete road events (issue 17): bumps, potholes, kerbs, ramps and measured profiles.

Each event is a frozen dataclass describing the road elevation ``z(x)`` (m, up positive) as a
function of the distance ``x`` (m) along the road.  The front wheel meets ``z(x)``; the rear
wheel, one wheelbase ``L`` behind, meets exactly ``z(x - L)``.  Outside its :attr:`extent`
an event is level: zero before it, :attr:`final_height` after it (a kerb or a ramp leaves
the car on a higher level), so the time span of a run follows from the extent and the speed.

=========================  ==================================================================
``Bump(height, length)``   ``H/2 (1 - cos(2 pi x / l))`` on ``[0, l]``: a smooth bump (z and
                           z' continuous)
``HalfSine(height, l)``    ``H sin(pi x / l)`` on ``[0, l]`` (slope jumps at both ends)
``Pothole(depth, l)``      the Bump shape, downwards: ``-D/2 (1 - cos(2 pi x / l))``
``Step(height, smooth.)``  a kerb: ``H/2 (1 - cos(pi x / s))`` on ``[0, s]``, ``H`` after
``Ramp(height, length)``   ``H x / l`` on ``[0, l]``, ``H`` after
``MeasuredProfile``        measured ``(distance, height)`` rows, linearly interpolated
=========================  ==================================================================

Why a kerb is smoothed (:data:`DEFAULT_SMOOTHING`)
--------------------------------------------------
Under the point-contact tyre spring of the half-car an ideal step in elevation would make
the tyre force jump by ``k_t H`` (20 kN for a 0.1 m kerb on a 200 kN/m tyre) in zero time,
and the road velocity ``z'`` an impulse.  A real tyre envelops the kerb over its contact
patch, so the wheel feels the step rise over about the contact length, 0.1 m for a
passenger-car tyre.  The half-cosine rise keeps ``z`` and ``z'`` continuous, which the
first-order hold of :mod:`lti.transient` then resolves with a finite step.

Limits
------
Heights are at most :data:`MAX_HEIGHT` in magnitude (0.5 m: a 10 m "bump" is a typing
error, not a road); lengths lie between :data:`MIN_LENGTH` (1 mm, far below the tyre's
contact patch) and :data:`MAX_LENGTH` (1 km: longer is terrain, not an event).  Wrong types
raise TypeError, wrong values ValueError; the message names the field, the rule and the
value.

Measured profiles
-----------------
:meth:`MeasuredProfile.from_csv` reads two comma-separated columns, distance (m) and height
(m), an optional header line first.  The file is refused before it is read when it is
larger than :data:`PROFILE_MAX_BYTES`, and while it is read at the first bad row (not a
number, NaN or infinite, not exactly two columns, a distance not above the previous one,
more than :data:`PROFILE_MAX_ROWS` rows) with a one-line ValueError naming the file, the row
and the rule.  Resampling is linear interpolation between rows; before the first row the
first height holds, after the last row the last.  Heights are taken relative to the first
row: the car starts at rest on that level, and a constant offset of the whole road moves
the whole car without changing any output.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields

import numpy as np
import numpy.typing as npt

from ._validate import finite_number, positive_finite, shown
from .errors import InputError, InputTypeError

__all__ = ["RoadEvent", "Bump", "HalfSine", "Pothole", "Step", "Ramp", "MeasuredProfile",
           "MAX_HEIGHT", "MIN_LENGTH", "MAX_LENGTH", "DEFAULT_SMOOTHING", "PROFILE_MAX_ROWS",
           "PROFILE_MAX_BYTES", "finite_number"]

#: Largest event height or depth, m.
MAX_HEIGHT = 0.5
#: Shortest event length or smoothing length, m.
MIN_LENGTH = 1e-3
#: Longest event length, m.
MAX_LENGTH = 1000.0
#: Default rise length of a kerb, m: about a passenger-car tyre's contact length.
DEFAULT_SMOOTHING = 0.1
#: Most rows of a measured profile file.
PROFILE_MAX_ROWS = 1_000_000
#: Largest measured profile file, bytes (checked before reading).
PROFILE_MAX_BYTES = 64 * 2**20


def _length(owner: str, name: str, value: object) -> float:
    v = finite_number(owner, name, value, "m")
    if not MIN_LENGTH <= v <= MAX_LENGTH:
        raise InputError(f"{owner}.{name} must lie between MIN_LENGTH = {MIN_LENGTH:g} m and "
                         f"MAX_LENGTH = {MAX_LENGTH:g} m, got {value!r}")
    return v


def _height(owner: str, name: str, value: object, signed: bool) -> float:
    v = finite_number(owner, name, value, "m")
    ok = 0.0 < abs(v) <= MAX_HEIGHT if signed else 0.0 < v <= MAX_HEIGHT
    if not ok:
        rule = ("nonzero with |value| at most" if signed else "positive and at most")
        raise InputError(f"{owner}.{name} must be {rule} MAX_HEIGHT = {MAX_HEIGHT:g} m, "
                         f"got {value!r}")
    return v


class RoadEvent:
    """Base of the road events: an elevation profile of finite extent.

    Subclasses give :meth:`elevation`, :attr:`extent`, :attr:`final_height`,
    :attr:`height_scale` and :attr:`breakpoints`.
    """

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        """Road elevation ``z(x)`` at distances ``x``; vectorised.

        Parameters
        ----------
        x : array_like
            Distances along the road from the event's start, m.

        Returns
        -------
        ndarray
            Elevation, m (up positive), the shape of ``x``.
        """
        raise NotImplementedError

    @property
    def extent(self) -> tuple[float, float]:
        """``(start, end)`` distances, m, outside of which the road is level."""
        raise NotImplementedError

    @property
    def final_height(self) -> float:
        """Elevation after the event, m (zero before it)."""
        return 0.0

    @property
    def height_scale(self) -> float:
        """Largest ``|z|`` of the event, m (the scale of its interpolation error)."""
        raise NotImplementedError

    @property
    def breakpoints(self) -> np.ndarray:
        """Distances (m) where the slope ``z'`` may jump: the extent's ends and any kinks."""
        return np.array(self.extent)

    def duration(self, speed: float) -> float:
        """Time one wheel spends on the event at ``speed``.

        Parameters
        ----------
        speed : float
            Vehicle speed, m/s (positive and finite).

        Returns
        -------
        float
            ``(end - start) / speed`` of the :attr:`extent`, s.

        Raises
        ------
        ValueError
            If ``speed`` is not a positive finite number.
        """
        start, end = self.extent
        return (end - start) / positive_finite("speed", speed)


def _window(x: npt.ArrayLike, length: float) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(x, dtype=float)
    return x, (x >= 0.0) & (x <= length)


def _cosine_bump(x: npt.ArrayLike, amplitude: float, length: float) -> np.ndarray:
    """``amplitude/2 (1 - cos(2 pi x / length))`` on ``[0, length]``, zero elsewhere."""
    x, on = _window(x, length)
    return np.where(on, amplitude / 2 * (1.0 - np.cos(2 * np.pi * x / length)), 0.0)


class _Shape(RoadEvent):
    """An event of one amplitude field and one length field, changing on ``[0, length]``.

    Class attributes name the fields (``_amplitude``, ``_span``), say whether the amplitude
    may be negative (``_signed``) and whether the road stays at it after the event
    (``_level_after``).
    """

    _amplitude = "height"
    _span = "length"
    _signed = False
    _level_after = False

    def __post_init__(self) -> None:
        owner, amp, span = type(self).__name__, self._amplitude, self._span
        object.__setattr__(self, amp, _height(owner, amp, getattr(self, amp), self._signed))
        object.__setattr__(self, span, _length(owner, span, getattr(self, span)))

    @property
    def extent(self) -> tuple[float, float]:
        return (0.0, getattr(self, self._span))

    @property
    def final_height(self) -> float:
        return getattr(self, self._amplitude) if self._level_after else 0.0

    @property
    def height_scale(self) -> float:
        return abs(getattr(self, self._amplitude))

    @property
    def spec(self) -> str:
        """The event as the command line's event option reads it (metres), e.g.
        ``bump:height=0.08,length=0.5``."""
        return f"{type(self).__name__.lower()}:" + ",".join(
            f"{f.name}={getattr(self, f.name):g}" for f in fields(self))  # type: ignore


@dataclass(frozen=True)
class Bump(_Shape):
    """A smooth bump ``z = H/2 (1 - cos(2 pi x / l))`` on ``0 <= x <= l``, zero elsewhere.

    Parameters
    ----------
    height : float
        ``H``, m (``0 < H <= MAX_HEIGHT``).
    length : float
        ``l``, m (``MIN_LENGTH <= l <= MAX_LENGTH``).

    Raises
    ------
    TypeError
        If a field is not a real number.
    ValueError
        If a field is not finite or lies outside its range.

    Examples
    --------
    >>> bump = Bump(height=0.05, length=0.5)
    >>> bump.elevation([0.0, 0.25, 0.5, 1.0])
    array([0.  , 0.05, 0.  , 0.  ])
    >>> bump.duration(10.0)  # s at 10 m/s
    0.05
    """

    height: float
    length: float

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        return _cosine_bump(x, self.height, self.length)


@dataclass(frozen=True)
class Pothole(_Shape):
    """The Bump shape downwards: ``z = -D/2 (1 - cos(2 pi x / l))`` on ``[0, l]``.

    Parameters
    ----------
    depth : float
        ``D``, m, a positive number (``0 < D <= MAX_HEIGHT``).
    length : float
        ``l``, m.
    """

    depth: float
    length: float
    _amplitude = "depth"

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        return _cosine_bump(x, -self.depth, self.length)


@dataclass(frozen=True)
class HalfSine(_Shape):
    """A half-sine bump ``z = H sin(pi x / l)`` on ``[0, l]``, zero elsewhere.

    Parameters
    ----------
    height : float
        ``H``, m (``0 < H <= MAX_HEIGHT``).
    length : float
        ``l``, m.
    """

    height: float
    length: float

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        x, on = _window(x, self.length)
        return np.where(on, self.height * np.sin(np.pi * x / self.length), 0.0)


@dataclass(frozen=True)
class Step(_Shape):
    """A kerb: ``z = H/2 (1 - cos(pi x / s))`` on ``[0, s]``, ``H`` after, zero before.

    Parameters
    ----------
    height : float
        ``H``, m; negative for a kerb down (``0 < |H| <= MAX_HEIGHT``).
    smoothing : float
        Rise length ``s``, m; default :data:`DEFAULT_SMOOTHING` (the tyre's contact length,
        see the module docstring for why an ideal step is not offered).
    """

    height: float
    smoothing: float = DEFAULT_SMOOTHING
    _span = "smoothing"
    _signed = True
    _level_after = True

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        s = np.clip(np.asarray(x, dtype=float), 0.0, self.smoothing)
        return self.height / 2 * (1.0 - np.cos(np.pi * s / self.smoothing))


@dataclass(frozen=True)
class Ramp(_Shape):
    """A linear rise ``z = H x / l`` on ``[0, l]``, then level at ``H``.

    Parameters
    ----------
    height : float
        ``H``, m; negative for a ramp down (``0 < |H| <= MAX_HEIGHT``).
    length : float
        ``l``, m.
    """

    height: float
    length: float
    _signed = True
    _level_after = True

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return self.height * np.clip(x, 0.0, self.length) / self.length


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class MeasuredProfile(RoadEvent):
    """A measured road profile, linearly interpolated between its rows.

    Parameters
    ----------
    distance : array_like, shape (k,)
        Distances, m, strictly increasing, ``k >= 2``.
    height : array_like, shape (k,)
        Heights, m; taken relative to the first (module docstring), and within
        :data:`MAX_HEIGHT` of it.
    source : str, default 'profile'
        Where the rows came from (used in messages).

    Raises
    ------
    TypeError
        If ``distance`` or ``height`` is not a 1-D array of numbers.
    ValueError
        For different lengths, fewer than 2 or more than :data:`PROFILE_MAX_ROWS` rows, a
        value that is not finite, distances that do not increase strictly, a height more
        than :data:`MAX_HEIGHT` from the first or a span longer than :data:`MAX_LENGTH`.

    Examples
    --------
    >>> profile = MeasuredProfile([0.0, 1.0, 2.0], [0.1, 0.2, 0.1])
    >>> profile.height  # relative to the first row
    array([0. , 0.1, 0. ])
    >>> profile.elevation([-1.0, 0.5, 3.0])
    array([0.  , 0.05, 0.  ])
    """

    distance: np.ndarray
    height: np.ndarray
    source: str = "profile"

    def __post_init__(self) -> None:
        where = f"profile {self.source}"
        d, h = np.asarray(self.distance), np.asarray(self.height)
        for name, a in (("distance", d), ("height", h)):
            if a.ndim != 1 or a.dtype.kind not in "iuf":
                raise InputTypeError(f"{where}: {name} must be a 1-D array of numbers (m), got "
                                f"shape {a.shape} of {a.dtype}")
        if d.shape != h.shape or d.size < 2:
            raise InputError(f"{where}: distance and height must hold the same number of rows, "
                             f"at least 2, got {d.size} and {h.size}")
        if d.size > PROFILE_MAX_ROWS:
            raise InputError(f"{where}: at most PROFILE_MAX_ROWS = {PROFILE_MAX_ROWS} rows, "
                             f"got {d.size}")
        for name, a in (("distance", d), ("height", h)):
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise InputError(f"{where}: row {bad[0] + 1}: {name} must be finite, got "
                                 f"{shown(a[bad[0]])}")
        step = np.diff(d)
        bad = np.flatnonzero(step <= 0)
        if bad.size:
            i = bad[0] + 1
            what = "repeats" if step[bad[0]] == 0 else "is below"
            raise InputError(f"{where}: row {i + 1}: distances must increase strictly, "
                             f"{shown(d[i])} {what} the previous {shown(d[i - 1])}")
        rel = h - h[0]
        big = np.flatnonzero(np.abs(rel) > MAX_HEIGHT)
        if big.size:
            raise InputError(f"{where}: row {big[0] + 1}: heights must stay within "
                             f"MAX_HEIGHT = {MAX_HEIGHT:g} m of the first row's, got "
                             f"{shown(rel[big[0]])} m")
        if d[-1] - d[0] > MAX_LENGTH:
            raise InputError(f"{where}: the profile may span at most MAX_LENGTH = "
                             f"{MAX_LENGTH:g} m, got {shown(d[-1] - d[0])} m")
        object.__setattr__(self, "distance", _readonly(d))
        object.__setattr__(self, "height", _readonly(rel))

    @classmethod
    def from_csv(cls, path: str | os.PathLike) -> MeasuredProfile:
        """Read ``distance,height`` rows (m); a header line is allowed first.

        Parameters
        ----------
        path : str or os.PathLike
            The CSV file, UTF-8 (at most :data:`PROFILE_MAX_BYTES`).

        Returns
        -------
        MeasuredProfile
            The profile, its ``source`` the file name.

        Raises
        ------
        TypeError
            If ``path`` is not a file name.
        ValueError
            One line naming the file, the row and the rule (module docstring).
        """
        if not isinstance(path, (str, os.PathLike)):
            raise InputTypeError(f"path must be a file name, got {path!r}")
        where = f"profile file {os.fspath(path)}"
        try:
            if not os.path.exists(path):
                raise InputError(f"{where}: it does not exist")
            if not os.path.isfile(path):
                raise InputError(f"{where}: not a regular file")
            size = os.path.getsize(path)
            if size > PROFILE_MAX_BYTES:
                raise InputError(f"{where}: {size} bytes; at most PROFILE_MAX_BYTES = "
                                 f"{PROFILE_MAX_BYTES} are read")
            with open(path, "rb") as fh:
                text = fh.read().decode("utf-8-sig")
        except OSError as e:
            raise InputError(f"{where}: cannot read it ({e.strerror})") from None
        except UnicodeDecodeError:
            raise InputError(f"{where}: not UTF-8 text") from None
        d, h = _parse_rows(text, where)
        return cls(d, h, source=os.fspath(path))

    def __str__(self) -> str:
        """The profile as messages name it: its source, rows and span, not its arrays
        (``measured profile 'road.csv' (10001 rows over 1000 m)``)."""
        span = float(self.distance[-1] - self.distance[0])
        return (f"measured profile {self.source!r}"[:160]
                + f" ({self.distance.size} rows over {span:g} m)")

    def elevation(self, x: npt.ArrayLike) -> np.ndarray:
        """Road elevation ``z(x)``, linearly interpolated between the rows.

        Before the first row the first height holds, after the last row the last.

        Parameters
        ----------
        x : array_like
            Distances along the road, m (the same origin as :attr:`distance`).

        Returns
        -------
        ndarray
            Elevation relative to the first row, m, the shape of ``x``.
        """
        return np.interp(np.asarray(x, dtype=float), self.distance, self.height)

    @property
    def extent(self) -> tuple[float, float]:
        return (float(self.distance[0]), float(self.distance[-1]))

    @property
    def final_height(self) -> float:
        return float(self.height[-1])

    @property
    def height_scale(self) -> float:
        return max(float(np.abs(self.height).max()), np.finfo(float).tiny)

    @property
    def breakpoints(self) -> np.ndarray:
        return self.distance


def _parse_rows(text: str, where: str) -> tuple[np.ndarray, np.ndarray]:
    """Distances and heights of ``distance,height`` lines; a header line may come first."""
    lines = text.splitlines()
    d: list[float] = []
    h: list[float] = []
    for i, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        parts = line.split(",")
        try:
            row = [float(p) for p in parts]
        except ValueError:
            if i == 1:  # a header line
                continue
            raise InputError(f"{where}: row {i}: expected two numbers 'distance,height' (m), "
                             f"got {line.strip()[:60]!r}") from None
        if len(row) != 2:
            raise InputError(f"{where}: row {i}: expected two comma-separated columns "
                             f"(distance, height), got {len(row)}")
        if not (math.isfinite(row[0]) and math.isfinite(row[1])):
            raise InputError(f"{where}: row {i}: distance and height must be finite numbers, "
                             f"got {line.strip()[:60]!r}")
        if d and row[0] <= d[-1]:
            what = "repeats" if row[0] == d[-1] else "is below"
            raise InputError(f"{where}: row {i}: distances must increase strictly, "
                             f"{row[0]!r} {what} the previous {d[-1]!r}")
        if len(d) == PROFILE_MAX_ROWS:
            raise InputError(f"{where}: more than PROFILE_MAX_ROWS = {PROFILE_MAX_ROWS} rows")
        d.append(row[0])
        h.append(row[1])
    if len(d) < 2:
        raise InputError(f"{where}: needs at least 2 rows of distance,height, got {len(d)}")
    return np.array(d), np.array(h)
