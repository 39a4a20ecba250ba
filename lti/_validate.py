"""Small validation helpers shared by the parameter dataclasses and the APIs."""

from __future__ import annotations

import math
from numbers import Real

__all__ = ["positive_finite", "nonnegative_finite"]


def _as_float(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def positive_finite(name: str, value: object) -> float:
    """Return ``value`` as float, or raise ValueError naming ``name`` unless 0 < value < inf."""
    v = _as_float(name, value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def nonnegative_finite(name: str, value: object) -> float:
    """Return ``value`` as float, or raise ValueError naming ``name`` unless 0 <= value < inf."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a non-negative finite number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v >= 0.0):
        raise ValueError(f"{name} must be a non-negative finite number, got {value!r}")
    return v
