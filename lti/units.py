"""Numbers with units on the command line: ``90km/h``, ``25m/s``, ``10kN/m``, ``1.5kNs/m``.

A value is a number, optionally followed by a unit of the quantity the option expects
(:data:`UNITS`); without a unit it is in SI (m/s, m, N/m, N s/m, kg, s, N).  Units are
matched without regard to case or to spaces, ``.``, ``*`` or ``·`` between their symbols
(``N s/m``, ``N.s/m`` and ``Ns/m`` are one unit).  A unit of another quantity, or an unknown
one, is refused in one line that names the option and lists the units it takes.  A small
table of the few units a suspension engineer types, rather than a units library: the
command line needs no more, and the cores see SI only.
"""

from __future__ import annotations

import math
import re

from lti.errors import InputError

__all__ = ["UNITS", "parse_quantity", "split_unit", "quantity_of_unit", "SPEED_WARN",
           "ELEMENT_QUANTITY", "element_quantity", "as_given", "canonical_unit"]

#: quantity -> {unit as typed (canonical spelling): factor to SI}
UNITS: dict[str, dict[str, float]] = {
    "speed": {"m/s": 1.0, "km/h": 1 / 3.6, "kph": 1 / 3.6, "mph": 0.44704},
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2},
    "stiffness": {"N/m": 1.0, "kN/m": 1e3, "N/mm": 1e3, "MN/m": 1e6},
    "damping": {"N s/m": 1.0, "kN s/m": 1e3, "N s/mm": 1e3},
    "mass": {"kg": 1.0, "t": 1e3},
    "time": {"s": 1.0, "ms": 1e-3},
    "force": {"N": 1.0, "kN": 1e3},
    "acceleration": {"m/s^2": 1.0, "g": 9.80665},
}
#: A speed above this (m/s) without a unit gets a line asking whether km/h was meant.
SPEED_WARN = 70.0

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


def _key(unit: str) -> str:
    return re.sub(r"[\s.*·]", "", unit).lower().replace("²", "^2")


_LOOKUP = {q: {_key(u): f for u, f in table.items()} for q, table in UNITS.items()}


def split_unit(text: str) -> tuple[str, str]:
    """Split a value as typed into its number and its unit.

    Parameters
    ----------
    text : str
        A number with an optional unit, e.g. ``"90km/h"``.

    Returns
    -------
    tuple of (str, str)
        The number and the unit as typed (``""`` without one); ``("", "")`` if ``text``
        does not start with a number.

    Examples
    --------
    >>> split_unit("90km/h"), split_unit("fast")
    (('90', 'km/h'), ('', ''))
    """
    m = _NUMBER.match(text)
    return (m.group(1), m.group(2)) if m else ("", "")


def quantity_of_unit(unit: str) -> str | None:
    """The quantity a unit belongs to (the first in :data:`UNITS`), or None.

    Parameters
    ----------
    unit : str
        A unit as typed (any case; spaces, ``.``, ``*`` or ``·`` between its symbols).

    Returns
    -------
    str or None
        A key of :data:`UNITS`, or None for an unknown unit.

    Examples
    --------
    >>> quantity_of_unit("kN/m"), quantity_of_unit("furlong")
    ('stiffness', None)
    """
    k = _key(unit)
    return next((q for q, t in _LOOKUP.items() if k in t), None)


def parse_quantity(text: str, quantity: str, option: str) -> tuple[float, bool]:
    """``(value in SI, whether a unit was given)`` of one option value.

    Parameters
    ----------
    text : str
        A number with an optional unit of ``quantity``.
    quantity : str
        A key of :data:`UNITS`.
    option : str
        The option's name in messages ("" for none: argparse adds it).

    Returns
    -------
    tuple of (float, bool)
        The value in SI (m/s, m, N/m, N s/m, kg, s, N, m/s^2), and whether a unit was
        given.

    Raises
    ------
    ValueError
        One line naming ``option``: not a number, not finite, or a unit that is not one of
        ``quantity``'s.

    Examples
    --------
    >>> parse_quantity("90km/h", "speed", "speed"), parse_quantity("25", "speed", "speed")
    ((25.0, True), (25.0, False))
    """
    if quantity not in UNITS:
        raise InputError(f"quantity must be one of {', '.join(UNITS)}, got {quantity!r}")
    prefix = f"{option}: " if option else ""
    number, unit = split_unit(str(text))
    if not number:
        special = str(text).strip().lower()
        if special in ("inf", "+inf", "-inf", "nan", "infinity", "-infinity"):
            raise InputError(f"{prefix}expected a finite number, got {str(text)[:40]!r}")
        raise InputError(f"{prefix}expected a number, got {str(text)[:40]!r}")
    v = float(number)
    if not math.isfinite(v):
        raise InputError(f"{prefix}expected a finite number, got {str(text)[:40]!r}")
    if not unit:
        return v, False
    factor = _LOOKUP[quantity].get(_key(unit))
    if factor is None:
        other = quantity_of_unit(unit)
        known = ", ".join(UNITS[quantity])
        why = f"{unit!r} is a unit of {other}" if other else f"unknown unit {unit[:20]!r}"
        raise InputError(f"{prefix}{why}; a {quantity} is expected, in {known} (a bare "
                         f"number is in {next(iter(UNITS[quantity]))})")
    return v * factor, True


def as_given(text: str, quantity: str, option: str) -> tuple[float, str]:
    """The value in SI, and the value as typed in its unit's canonical spelling.

    ``"50 KM/H"`` -> ``(13.88..., "50km/h")``; a bare number is echoed as a number
    (``"13.9"`` -> ``(13.9, "13.9")``): what a report echoes back, in the unit the user
    chose (SI inside).

    Parameters
    ----------
    text : str
        A number with an optional unit of ``quantity``.
    quantity : str
        A key of :data:`UNITS`.
    option : str
        The option's name in messages ("" for none).

    Returns
    -------
    tuple of (float, str)
        The value in SI, and the echo (the number and the unit's spelling in
        :data:`UNITS`, without spaces).

    Raises
    ------
    ValueError
        As :func:`parse_quantity`.

    Examples
    --------
    >>> as_given("50 KM/H", "speed", "speed")[1], as_given("13.9", "speed", "speed")
    ('50km/h', (13.9, '13.9'))
    """
    v, has_unit = parse_quantity(text, quantity, option)
    number, unit = split_unit(str(text))
    return v, f"{float(number):g}" + (canonical_unit(unit, quantity).replace(" ", "")
                                      if has_unit else "")


def canonical_unit(unit: str, quantity: str) -> str:
    """The spelling in :data:`UNITS` of a unit of ``quantity`` as typed.

    Parameters
    ----------
    unit : str
        A unit as typed, e.g. ``"KM/H"``.
    quantity : str
        A key of :data:`UNITS`.

    Returns
    -------
    str
        E.g. ``"km/h"``; ``""`` for an empty unit or one that is not ``quantity``'s.

    Examples
    --------
    >>> canonical_unit("KM/H", "speed"), canonical_unit("kg", "speed")
    ('km/h', '')
    """
    k = _key(unit)
    return next((u for u in UNITS.get(quantity, {}) if k and _key(u) == k), "")


#: Element name's first letter -> quantity (k springs, c dampers, b inerters).
ELEMENT_QUANTITY = {"k": "stiffness", "c": "damping", "b": "mass"}


def element_quantity(name: str) -> str | None:
    """The quantity of a network element's value from its name.

    Parameters
    ----------
    name : str
        An element's name, optionally qualified by its strut (``front.k1``).

    Returns
    -------
    str or None
        ``"stiffness"`` (``k``, N/m), ``"damping"`` (``c``, N s/m) or ``"mass"`` (``b``,
        kg): a key of :data:`UNITS`; None for a name of no known kind.

    Examples
    --------
    >>> element_quantity("front.k1"), element_quantity("b"), element_quantity("x")
    ('stiffness', 'mass', None)
    """
    base = name.rpartition(".")[2].strip()
    return ELEMENT_QUANTITY.get(base[:1].lower()) if base else None
