"""Small validation helpers shared by the parameter dataclasses and the APIs.

Every message names the parameter, states the rule and shows the value, a number as a
plain number (:func:`shown`: ``1e+300``, never ``np.float64(1e+300)``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Integral, Real

from .errors import InputError, InputTypeError

__all__ = ["positive_finite", "nonnegative_finite", "positive_int", "validate_fields",
           "finite_number", "shown"]

#: Longest repr of a non-number shown in a message.
MAX_SHOWN = 200


def shown(value: object) -> str:
    """A value as a message shows it: a number plain, whatever its type (``1e+300``, ``-3.0``,
    ``7``: numpy scalars as the Python number they hold, not ``np.float64(1e+300)``), any
    other value by its repr, cut beyond :data:`MAX_SHOWN` characters.

    Parameters
    ----------
    value : object
        The value to show.

    Returns
    -------
    str
        The text to put in the message.

    Examples
    --------
    >>> import numpy as np
    >>> from lti._validate import shown
    >>> shown(np.float64(1e300)), shown(np.int64(7)), shown(-3.0), shown("ab")
    ('1e+300', '7', '-3.0', "'ab'")
    """
    if isinstance(value, Integral) and not isinstance(value, bool):
        return str(int(value))
    if isinstance(value, Real) and not isinstance(value, bool):
        try:
            return repr(float(value))
        except (OverflowError, ValueError):  # a Fraction too large for a float
            pass
    text = repr(value)
    return text if len(text) <= MAX_SHOWN else text[:MAX_SHOWN] + "..."


def _as_float(name: str, value: object, rule: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputTypeError(f"{name} must be {rule}, got {shown(value)}")
    try:
        return float(value)
    except OverflowError:
        raise InputError(f"{name} must be {rule}, got a number too large for a float") from None


def positive_finite(name: str, value: object) -> float:
    """Return ``value`` as float, or raise ValueError naming ``name`` unless 0 < value < inf."""
    rule = "a positive finite number"
    v = _as_float(name, value, rule)
    if not (math.isfinite(v) and v > 0.0):
        raise InputError(f"{name} must be {rule}, got {shown(value)}")
    return v


def nonnegative_finite(name: str, value: object) -> float:
    """Return ``value`` as float, or raise ValueError naming ``name`` unless 0 <= value < inf."""
    rule = "a non-negative finite number"
    v = _as_float(name, value, rule)
    if not (math.isfinite(v) and v >= 0.0):
        raise InputError(f"{name} must be {rule}, got {shown(value)}")
    return v


def positive_int(name: str, value: object, maximum: int | None = None) -> int:
    """Return ``value`` as int: TypeError unless it is an integer, ValueError unless it is
    >= 1 (and <= ``maximum``)."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise InputTypeError(f"{name} must be a positive integer, got {shown(value)}")
    value = int(value)
    if value < 1:
        raise InputError(f"{name} must be a positive integer, got {value}")
    if maximum is not None and value > maximum:
        raise InputError(f"{name} must be at most {maximum}, got {value}")
    return int(value)


def validate_fields(obj: object, positive: Iterable[str] = (),
                    nonnegative: Iterable[str] = ()) -> None:
    """Validate and coerce fields of a frozen dataclass in place (for ``__post_init__``).

    Parameters
    ----------
    obj : dataclass instance
    positive, nonnegative : iterable of str
        Field names that must be positive finite, or non-negative finite, numbers.
    """
    for names, check in ((positive, positive_finite), (nonnegative, nonnegative_finite)):
        for name in names:
            object.__setattr__(obj, name, check(name, getattr(obj, name)))


def finite_number(owner: str, name: str, value: object, unit: str) -> float:
    """Return ``value`` as a finite float, or refuse it naming the parameter and its unit.

    Shared with :mod:`lti.transient`.

    Parameters
    ----------
    owner : str
        The object the parameter belongs to (e.g. ``"Bump"``); ``""`` for none.
    name : str
        The parameter's name; the messages say ``owner.name`` (``name`` alone for an empty
        owner).
    value : object
        The value to check: a real number (``bool`` is refused).
    unit : str
        The parameter's unit, shown in the messages (e.g. ``"m"``).

    Returns
    -------
    float
        ``value`` as a float.

    Raises
    ------
    TypeError
        If ``value`` is not a real number.
    ValueError
        If ``value`` is NaN or infinite.

    Examples
    --------
    >>> from lti._validate import finite_number
    >>> finite_number("Bump", "height", 0.05, "m")
    0.05
    >>> try:
    ...     finite_number("Bump", "height", float("nan"), "m")
    ... except ValueError as e:
    ...     print(e)
    Bump.height must be finite (m), got nan
    """
    label = f"{owner}.{name}" if owner else name
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InputTypeError(f"{label} must be a number ({unit}), got {shown(value)} "
                        f"({type(value).__name__})")
    v = float(value)
    if not math.isfinite(v):
        raise InputError(f"{label} must be finite ({unit}), got {shown(value)}")
    return v
