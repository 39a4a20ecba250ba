"""Design files: one suspension design saved as TOML, and read back exactly.

A design file holds one ``[design]`` table: the layout (a preset name or a network
expression, as :attr:`lti.suspension.Suspension.layout` keeps it) and the element values of
the front and the rear strut, SI units (springs ``k...`` N/m, dampers ``c...`` N s/m,
inerters ``b...`` kg)::

    # halfcar design file: element values in SI units (k: N/m, c: N s/m, b: kg)
    [design]
    layout = "S1"

    [design.front]
    k = 10000.0  # N/m
    b = 800.0  # kg
    c = 1759.0  # N s/m

    [design.rear]
    k = 22000.0  # N/m
    b = 700.0  # kg
    c = 1500.0  # N s/m

* **Round trip.**  :func:`design_toml` writes every value by ``repr`` (the shortest text
  that reads back as the same float), so ``read_design`` of a written file is equal to the
  design, value for value, bit for bit.
* **A preset's values.**  With a preset's name as the layout, ``[design.front]`` and
  ``[design.rear]`` may be left out, or give some values only: the others keep the
  preset's Table 3 values, as ``Suspension("S1", front={...})`` does.  A network
  expression needs every value of both struts.
* **Validated like a vehicle file.**  A regular file of at most :data:`DESIGN_FILE_MAX`
  bytes, read through :func:`lti.files.read_toml`.  An unknown table or key, a missing
  value, a value that is not a positive finite number, and a file written for another
  layout (its values' names are not the layout's elements: both lists are named) are
  refused, each in one line naming the file and the key.
* **Written atomically** (:func:`lti.files.write_atomic`): a reader sees the old file or
  the new one.

Examples
--------
>>> from lti.design_file import design_toml, parse_design
>>> from lti.suspension import Suspension
>>> text = design_toml(Suspension("k | c", front={"k": 2e4, "c": 1500.0},
...                               rear={"k": 2.2e4, "c": 1800.0}))
>>> print(text)
# halfcar design file: element values in SI units (k: N/m, c: N s/m, b: kg)
[design]
layout = "k | c"
<BLANKLINE>
[design.front]
k = 20000.0  # N/m
c = 1500.0  # N s/m
<BLANKLINE>
[design.rear]
k = 22000.0  # N/m
c = 1800.0  # N s/m
<BLANKLINE>
>>> parse_design(text).to_dict()["rear"]
{'k': 22000.0, 'c': 1800.0}
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping

from .errors import InputError, InputTypeError
from .files import load_toml, read_toml, write_atomic
from .network import ELEMENT_KINDS
from .presets import resolve_layout
from .suspension import Suspension

__all__ = ["DESIGN_FILE_MAX", "design_toml", "parse_design", "read_design", "write_design"]

#: Largest design file read, bytes.
DESIGN_FILE_MAX = 1_000_000
#: The keys of the ``[design]`` table.
_KEYS = ("layout", "front", "rear", "anti_roll_front", "anti_roll_rear")
_HEADER = ("# halfcar design file: element values in SI units (k: N/m, c: N s/m, b: kg)")


def design_toml(suspension: Suspension) -> str:
    """Return the text of a design file of one design.

    Parameters
    ----------
    suspension : Suspension
        One design whose front and rear struts share a network.

    Returns
    -------
    str
        The TOML text (module docstring): a header comment with the units, ``[design]``
        with ``layout``, then ``[design.front]`` and ``[design.rear]`` with every value
        written by ``repr`` (exact on reading back), each with its unit.

    Raises
    ------
    TypeError
        If ``suspension`` is not a :class:`~lti.suspension.Suspension`.
    ValueError
        For a batch of designs, or front and rear struts of different networks.
    """
    if not isinstance(suspension, Suspension):
        raise InputTypeError(f"a design file holds a Suspension, got "
                             f"{type(suspension).__name__}")
    if not suspension.single:
        raise InputError(f"a design file holds one design, got a batch of {len(suspension)} "
                         "(take one with suspension[i])")
    net = suspension.network  # refuses two networks
    lines = [_HEADER, "[design]", f"layout = {json.dumps(suspension.layout)}"]
    for axle, values in (("front", suspension.front_values[0]),
                         ("rear", suspension.rear_values[0])):
        lines += ["", f"[design.{axle}]"]
        lines += [f"{n} = {float(v)!r}  # {ELEMENT_KINDS[n[0]][1]}"
                  for n, v in zip(net.names, values)]
    units = {"k": "N m/rad", "c": "N m s/rad", "b": "kg m^2"}
    for axle, strut in suspension.anti_roll_struts().items():  # a full car's, on the twist
        lines += ["", f"[design.anti_roll_{axle}]",
                  f"network = {json.dumps(strut.network.expression)}"]
        lines += [f"{n} = {float(v)!r}  # {units[n[0]]}" for n, v in strut.as_dict().items()]
    return "\n".join(lines) + "\n"


def parse_design(text: str, where: str = "design file") -> Suspension:
    """Return the design of a design file's text.

    Parameters
    ----------
    text : str
        The TOML text (module docstring).
    where : str, default "design file"
        How messages name the file.

    Returns
    -------
    Suspension
        One design.

    Raises
    ------
    ValueError
        For text that is not TOML, an unknown table or key, a missing ``layout`` or value,
        a value that is not a positive finite number, or values of another layout (the
        message names ``where`` and the key).
    """
    import tomllib  # lazy: only design files need it

    try:
        data = load_toml(text, where)
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"{where}: not valid TOML ({str(e)[:120]})") from None
    return _design(data, where)


def read_design(path: str | os.PathLike, one_strut: bool = False) -> Suspension:
    """Read a design file.

    Parameters
    ----------
    path : str or os.PathLike
        The file (at most :data:`DESIGN_FILE_MAX` bytes, UTF-8 with or without BOM).
    one_strut : bool, default False
        For a quarter car: ``[design.front]`` is its one strut, and ``[design.rear]`` may
        be left out or must equal it (the design's rear is then its front).

    Returns
    -------
    Suspension
        The design, equal to the one written (:func:`write_design`).

    Raises
    ------
    TypeError
        If ``path`` is not a str or path-like.
    ValueError
        If the file cannot be read or parsed, or its content is refused
        (:func:`parse_design`; with ``one_strut``, a ``[design.rear]`` that differs from
        ``[design.front]``); the message names the file and the key.
    """
    what = f"design file {os.fspath(path) if isinstance(path, (str, os.PathLike)) else path}"
    return _design(read_toml(path, DESIGN_FILE_MAX, what), what, one_strut)


def write_design(path: str | os.PathLike, suspension: Suspension) -> None:
    """Write a design file atomically (:func:`lti.files.write_atomic`).

    Parameters
    ----------
    path : str or os.PathLike
        The file (replaced if it exists: the old one or the new one, never half).
    suspension : Suspension
        One design whose struts share a network.

    Raises
    ------
    TypeError, ValueError
        As :func:`design_toml`.
    OSError
        If the file cannot be written (the error names it).
    """
    text = design_toml(suspension).encode()
    write_atomic(os.fspath(path), lambda fh: fh.write(text))


# ---------------------------------------------------------------------------------------

def _design(data: Mapping, where: str, one_strut: bool = False) -> Suspension:
    extra = [k for k in data if k != "design"]
    if extra:
        raise InputError(f"{where}: unknown table or key {extra[0]!r}; a design file holds "
                         "one [design] table")
    table = data.get("design")
    if not isinstance(table, dict):
        raise InputError(f"{where}: no [design] table (a design file holds [design] with "
                         "layout, [design.front] and [design.rear])")
    unknown = [k for k in table if k not in _KEYS]
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r} in [design]; the keys are "
                         f"{', '.join(_KEYS)}")
    layout = table.get("layout")
    if layout is None:
        raise InputError(f"{where}: [design] has no layout (a preset name or a network "
                         "expression)")
    if not isinstance(layout, str):
        raise InputError(f"{where}: layout must be a string (a preset name or a network "
                         f"expression), got {layout!r}"[:200])
    try:
        resolved = resolve_layout(layout)
    except InputError as e:
        raise InputError(f"{where}: layout: {e}") from None
    names = resolved.network.names
    if one_strut and "rear" in table and table["rear"] != table.get("front", {}):
        raise InputError(f"{where}: a quarter car has one strut, [design.front]; the file's "
                         "[design.rear] differs from it: leave it out, or make it equal")
    axles = {}
    for axle in ("front", "rear")[:1 if one_strut else 2]:
        values = table.get(axle, {})
        if not isinstance(values, dict):
            raise InputError(f"{where}: design.{axle} must be a table [design.{axle}] of "
                             f"element values, got {values!r}"[:200])
        other = [k for k in values if k not in names]
        if other:
            raise InputError(f"{where}: [design.{axle}] has values for "
                             f"{', '.join(values)} but layout {layout!r} has the elements "
                             f"{', '.join(names)} (a file for another layout?); unknown: "
                             f"{', '.join(other)}")
        missing = [n for n in names if n not in values]
        if missing and resolved.preset is None:
            raise InputError(f"{where}: [design.{axle}] has no value for "
                             f"{', '.join(missing)} (layout {layout!r} is not a preset, so "
                             f"every value of {', '.join(names)} is needed)")
        for k, v in values.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise InputError(f"{where}: design.{axle}.{k} must be a number "
                                 f"({ELEMENT_KINDS[k[0]][1]}), got {v!r}"[:200])
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"{where}: design.{axle}.{k} must be positive and finite "
                                 f"({ELEMENT_KINDS[k[0]][1]}), got {v!r}")
        axles[axle] = {k: float(v) for k, v in values.items()}
    try:
        design = Suspension(layout, front=axles["front"],
                            rear=axles["front"] if one_strut else axles["rear"])
        parts = {}
        for axle in ("front", "rear"):
            t = table.get(f"anti_roll_{axle}")
            if t is None:
                continue
            if not isinstance(t, dict) or not isinstance(t.get("network"), str):
                raise InputError(f"design.anti_roll_{axle} must be a table with network = "
                                 f"'...' and its values, got {str(t)[:60]!r}")
            parts[axle] = (t["network"], {k: v for k, v in t.items() if k != "network"})
        return design.with_anti_roll(parts) if parts else design
    except (InputError, TypeError) as e:
        raise InputError(f"{where}: {e}") from None
