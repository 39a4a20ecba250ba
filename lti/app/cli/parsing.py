"""Option text -> the typed values the cores take.

The cores (:mod:`lti`, :mod:`nonlinear`) never parse command-line strings; every
``--option`` text is turned into numbers, names and small objects here, and every error
names the option, the rule and the value in one line.  Lists refuse empty items
(``--speeds 10,,20``) and repeated names (``--bounds b=50:60,b=700:800``): nothing is
silently dropped or overwritten.
"""

from __future__ import annotations

import math

import numpy as np

from lti.errors import InputError, echo
from lti.fitness import OBJECTIVES, Weights, weights_mapping

__all__ = ["split_list", "parse_number", "parse_values", "parse_speeds", "parse_objective",
           "parse_objectives", "parse_bounds", "parse_range", "parse_travel_limit",
           "parse_fluid", "parse_limit", "parse_axle_range", "constraints_of", "car_of",
           "vehicles_of", "vehicle_files",
           "parse_shares", "speeds_unit", "one_unit"]

def split_list(text: str, option: str, *, allow_empty: bool = False) -> list[str]:
    """``"a, b,c"`` -> ``["a", "b", "c"]``; an empty item (``a,,b``) is an error.

    An empty text gives ``[]`` when ``allow_empty``, else an error.
    """
    if not text.strip():
        if allow_empty:
            return []
        raise InputError(f"{option} must not be empty")
    items = [t.strip() for t in text.split(",")]
    if any(not t for t in items):
        raise InputError(f"{option}: empty item in {echo(text)} (remove the extra comma)")
    return items


def parse_number(text: str, option: str, quantity: str | None = None) -> float:
    """A finite number (with an optional unit of ``quantity``, :mod:`.units`, converted to
    SI), or an error naming ``option``."""
    if quantity is not None:
        from lti.units import parse_quantity  # lazy: light

        return parse_quantity(text, quantity, option)[0]
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"{option}: expected a number, got {echo(text)}") from None
    if not math.isfinite(v):
        raise InputError(f"{option}: expected a finite number, got {echo(text)}")
    return v


def _pairs(text: str, option: str, form: str = "name=value") -> dict[str, str]:
    """``"a=1,b=2"`` -> ``{"a": "1", "b": "2"}``, refusing repeats and items without ``=``."""
    out: dict[str, str] = {}
    for item in split_list(text, option, allow_empty=True):
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise InputError(f"{option}: expected {form}, got {echo(item)}")
        if name in out:
            raise InputError(f"{option}: {echo(name)} is given more than once")
        out[name] = value.strip()
    return out


def parse_values(text: str, option: str = "--front", quantity=None) -> dict[str, float]:
    """``"k=10000,c=1500"`` or ``"k=10kN/m,c=1.5kNs/m"`` -> ``{"k": 10000.0, "c": 1500.0}``
    (SI).  ``quantity``: the unit quantity of every value, a callable name -> quantity,
    or None for each element's own (k stiffness, c damping, b mass; :mod:`.units`)."""
    from lti.units import element_quantity  # lazy: light

    kind = element_quantity if quantity is None else (
        quantity if callable(quantity) else (lambda _: quantity))
    return {k: parse_number(v, f"{option} {k}", kind(k))
            for k, v in _pairs(text, option).items()}


def parse_speeds(text: str, max_count: int | None = None) -> list[float]:
    """``"5:40:5"`` (start:stop:step, stop included) or ``"5,10,20"`` -> speeds, m/s.

    Each number may carry a unit of speed (``30km/h:120km/h:10km/h``, ``20mph,30mph``;
    :mod:`.units`), as ``--speed`` does; a bare number is in m/s.  A range gives its start,
    stop and step in one unit, or all three as bare numbers (``30km/h:120:10`` is refused:
    :func:`one_unit`); every speed lies in :data:`lti.road.SPEED_RANGE`.
    """
    from lti.scenario import MAX_SWEEP_ROWS  # lazy: only `sweep` parses speeds

    max_count = MAX_SWEEP_ROWS if max_count is None else max_count
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"--speeds: expected start:stop:step or a list like 5,10,20 "
                             f"(m/s, or with a unit: 30km/h:120km/h:10km/h), got "
                             f"{echo(text)}")
        lo, hi, step = (parse_number(p, "--speeds", "speed") for p in parts)
        one_unit(parts, "--speeds", "speed", ("start", "stop", "step"))
        if not (step > 0 and hi >= lo > 0):
            raise InputError(f"--speeds {echo(text)}: need start > 0, stop >= start and "
                             "step > 0")
        _speeds_in_range([(parts[0], lo), (parts[1], hi)])
        n = int(np.floor((hi - lo) / step + 1e-9)) + 1
        if n > max_count:
            raise InputError(f"--speeds {echo(text)} gives {n} speeds; at most {max_count}")
        return [lo + i * step for i in range(n)]
    items = split_list(text, "--speeds")
    out = [parse_number(x, "--speeds", "speed") for x in items]
    if min(out) <= 0:
        raise InputError(f"--speeds: speeds must be positive (m/s), got {echo(text)}")
    _speeds_in_range(list(zip(items, out)))
    return out


def _speeds_in_range(speeds) -> None:
    """Refuse a ``(text, m/s)`` speed outside :data:`lti.road.SPEED_RANGE`, naming
    ``--speeds``."""
    from lti.road import SPEED_RANGE  # lazy: light

    for given, u in speeds:
        if not SPEED_RANGE[0] <= u <= SPEED_RANGE[1]:
            raise InputError(f"--speeds: a speed must lie between {SPEED_RANGE[0]:g} and "
                             f"{SPEED_RANGE[1]:g} m/s, got {echo(given.strip())}"
                             + ("" if f"{u:g}" == given.strip() else f" ({u:g} m/s)"))


def one_unit(parts, option: str, quantity: str, names=("lo", "hi")) -> None:
    """Refuse a range whose numbers mix units: ``30km/h:120:10`` would read 120 and 10 as
    m/s, a trap; give them all in one unit or all as bare SI numbers.

    Parameters
    ----------
    parts : sequence of str
        The range's numbers as typed (each already parsed, so valid).
    option : str
        The option, for the message.
    quantity : str
        The :mod:`.units` quantity of the numbers.
    names : sequence of str
        What the numbers are (``start, stop, step``), for the message.

    Raises
    ------
    lti.errors.InputError
        One line naming ``option``, the rule and the value.
    """
    from lti.units import UNITS, canonical_unit, split_unit  # lazy: light

    typed = [(p, split_unit(p)) for p in parts]
    # a bare 0 is 0 in every unit: it mixes nothing
    units = {canonical_unit(unit, quantity) for _, (num, unit) in typed
             if unit or float(num) != 0}
    if len(units) <= 1:
        return
    si = next(iter(UNITS[quantity]))
    raise InputError(f"{option} {echo(':'.join(p.strip() for p in parts))}: give "
                     f"{', '.join(names[:-1])} and {names[-1]} in one unit, or "
                     f"{'both' if len(names) == 2 else 'all'} as bare numbers in {si} (a bare "
                     f"number is in {si}, whatever unit the others have)")


def speeds_unit(text: str) -> tuple[str, float]:
    """The unit ``--speeds`` was typed in and its size in m/s: ``("km/h", 1/3.6)`` for
    ``30km/h:120km/h:10km/h``; ``("m/s", 1.0)`` for bare numbers or mixed units.

    What a table echoes the speeds back in (the rows and ``--json`` stay in m/s).
    """
    from lti.units import UNITS, canonical_unit, split_unit  # lazy: light

    items = [t for t in text.replace(":", ",").split(",") if t.strip()]
    units = {canonical_unit(split_unit(t)[1], "speed") or "m/s" for t in items}
    unit = units.pop() if len(units) == 1 else "m/s"
    return unit, UNITS["speed"][unit]


def parse_objective(text: str, point: float | None = None, option: str = "--objective",
                    car: str | None = None) -> dict[str, float]:
    """``"eq24"``, ``"comfort"``, ``"quarter"`` or ``"body_acc=0.5,tire_load_front=0.25,..."``
    -> ``{output: weight}`` on the outputs of the vehicle model ``car``; ``w1..w4=`` are eq
    (24)'s weights (the half car's)."""
    text = text.strip()
    if text in OBJECTIVES:
        return weights_mapping(text, point, car)
    try:
        pairs = _pairs(text, option, f"a name ({', '.join(OBJECTIVES)}) or output=weight "
                                     "pairs")
    except ValueError as e:
        raise InputError(str(e)) from None
    if not pairs:
        raise InputError(f"{option} must not be empty: give {', '.join(OBJECTIVES)} or "
                         "output=weight pairs")
    weights = {k: parse_number(v, f"{option} {k}") for k, v in pairs.items()}
    try:
        if set(weights) <= {"w1", "w2", "w3", "w4"}:
            return weights_mapping(Weights(**weights), point, car)
        out = weights_mapping(weights, point, car)
    except ValueError as e:
        raise InputError(f"{option}: {e}") from None
    _no_road_free_weight(out, option)
    return out


def _no_road_free_weight(weights: dict, option: str) -> None:
    """Refuse a weight on a static or modal output (it does not depend on the road, so it
    cannot enter J), naming ``option``, as :class:`lti.problem.DesignProblem` would
    without it."""
    from lti import outputs  # lazy: light

    name = next((n for n in weights if outputs.REGISTRY[n].kind in ("static", "modal")), None)
    if name is not None:
        kind = outputs.REGISTRY[name].kind  # a modal output is refused as a Pareto objective
        also = " or an objective of a Pareto front" if kind == "static" else ""
        raise InputError(f"{option}: {name} is a {kind} output (it does not depend on the "
                         f"road): it can be a constraint (--limit){also}, not a weight of J")


def parse_objectives(text: str, point: float | None = None) -> tuple[str, ...]:
    """``"body_acc,tire_load_max"`` -> validated Pareto objectives (2 or 3, distinct)."""
    from lti.pareto import check_objectives  # lazy: only `pareto` parses objectives

    try:
        return check_objectives(split_list(text, "--objectives"), point)
    except ValueError as e:
        raise InputError(f"--objectives: {str(e).removeprefix('--objectives: ')}") from None


def parse_bounds(text: str, option: str = "--bounds") -> dict[str, tuple[float, float]]:
    """``"k=10000:50000,rear.b=50:400"`` -> ``{name: (lo, hi)}`` (SI); a name given twice
    is an error."""
    out = {}
    for name, rng in _pairs(text, option, "name=lo:hi").items():
        lo, sep, hi = rng.partition(":")
        if not sep:
            raise InputError(f"{option}: expected name=lo:hi, got {echo(name + '=' + rng)}")
        from lti.units import element_quantity  # lazy: light

        q = element_quantity(name)
        out[name] = (parse_number(lo, f"{option} {name}", q),
                     parse_number(hi, f"{option} {name}", q))
        if q is not None:
            one_unit((lo, hi), f"{option} {name}", q)
    return out


def parse_range(text: str, option: str, quantity: str | None = None) -> tuple[float, float]:
    """``"0.002:0.010"`` -> ``(0.002, 0.010)``, positive, finite, ``lo <= hi`` (each with an
    optional unit of ``quantity``)."""
    lo, sep, hi = text.partition(":")
    if not sep:
        raise InputError(f"{option}: expected lo:hi, got {echo(text)}")
    a, b = parse_number(lo, option, quantity), parse_number(hi, option, quantity)
    if quantity is not None:
        one_unit((lo, hi), option, quantity)
    if not 0 < a <= b:
        raise InputError(f"{option}: need 0 < lo <= hi, got {echo(text)}")
    return a, b


def parse_travel_limit(text: str | None, option: str = "--travel-limit"):
    """``None``, ``"S0"`` (any case) or a positive number of metres."""
    if text is None:
        return None
    if text.strip().upper() == "S0":
        return "S0"
    v = parse_number(text, option, "length")
    if not v > 0:
        raise InputError(f"{option} must be a positive number of metres or S0, got "
                         f"{echo(text)}")
    return v


def parse_fluid(text: str | None, default: str | None = "geometry"):
    """``--fluid`` -> :class:`nonlinear.linearise.FluidFromB`, the one fluid spec.

    ``table4`` or ``geometry`` name the device set; ``c1=..,c2=..,f0=..`` (SI) fix those
    values for every inerter, the names not given keeping their geometry-derived values
    (eqs 14 and 21, f0 = 30 N).  ``None`` gives ``default`` (None: no fluid inerters).
    An empty text is an error, not the default.
    """
    # lazy: the nonlinear core only when a command is given --fluid
    from nonlinear.fluid_inerter import DEFAULT_F0, FLUID_SETS
    from nonlinear.linearise import FluidFromB  # lazy: as above

    if text is None:
        return None if default is None else FluidFromB(default, DEFAULT_F0)
    sets = " / ".join(FLUID_SETS)
    if text.strip() in FLUID_SETS:
        return FluidFromB(text.strip(), DEFAULT_F0)
    if not text.strip():
        raise InputError(f"--fluid must not be empty: give {sets} or c1=..,c2=..,f0=.. (SI)")
    if "=" not in text:  # a word that is no device set
        raise InputError(f"--fluid must be {sets} or c1=..,c2=..,f0=.. (SI), got {echo(text)}")
    vals = parse_values(text, "--fluid", {"c2": "damping", "f0": "force"}.get)
    bad = [k for k in vals if k not in ("c1", "c2", "f0")]
    if bad:
        raise InputError(f"--fluid: unknown name {echo(bad[0])}; use c1, c2 and f0 (SI), or "
                         f"{sets}")
    for k, v in vals.items():
        if v < 0:
            raise InputError(f"--fluid: {k} must be a non-negative finite number, got {v!r}")
    return FluidFromB("geometry", vals.get("f0", DEFAULT_F0), vals.get("c1"), vals.get("c2"))


def parse_limit(text: str, point: float | None = None, option: str = "--limit",
                car: str = "half"):
    """``"OUTPUT<=VALUE"`` or ``"OUTPUT>=VALUE"`` (VALUE in SI units, or ``S0``) ->
    :class:`lti.problem.Constraint`."""
    from lti import outputs  # lazy: light; keeps this module's import small
    from lti.problem import Constraint  # lazy: as above

    for op in ("<=", ">="):
        name, sep, value = text.partition(op)
        if sep:
            break
    else:
        raise InputError(f"{option}: expected OUTPUT<=VALUE or OUTPUT>=VALUE (VALUE in SI "
                         f"units or S0), got {echo(text)}")
    name, value = name.strip(), value.strip()
    try:
        outputs.check([name], point, car=car)
    except ValueError as e:
        raise InputError(f"{option}: {e}") from None
    if value.upper() == "S0":
        return Constraint(name, op, "S0")
    v = parse_number(value, f"{option} {name}", _unit_quantity(outputs.unit(name)))
    if not v > 0:
        raise InputError(f"{option} {name}: the limit must be positive (SI units) or S0, got "
                         f"{echo(value)}")
    return Constraint(name, op, v)


def _unit_quantity(unit: str) -> str | None:
    """The :mod:`.units` quantity of an SI unit (of :mod:`lti.outputs`), or None."""
    from lti.units import UNITS  # lazy: light

    return next((q for q, table in UNITS.items() if next(iter(table)) == unit
                 or (q == "damping" and unit == "N s/m")), None)


def parse_axle_range(text: str, option: str, quantity: str | None = None,
                     car: str = "half") -> dict[str, tuple[float, float]]:
    """``"LO:HI"`` (both axles) or ``"front=LO:HI,rear=LO:HI"`` -> ``{axle: (lo, hi)}``; a
    quarter car's one strut takes ``LO:HI`` alone."""
    if "=" in text and car == "quarter":
        raise InputError(f"{option}: a quarter car has one strut: give LO:HI, got {echo(text)}")
    if "=" not in text:
        r = parse_range(text, option, quantity)
        return {"front": r, "rear": r}
    out = {}
    for axle, rng in _pairs(text, option, "front=lo:hi or rear=lo:hi").items():
        if axle not in ("front", "rear"):
            raise InputError(f"{option}: the axle must be front or rear, got {echo(axle)}")
        out[axle] = parse_range(rng, f"{option} {axle}", quantity)
    if set(out) != {"front", "rear"}:
        raise InputError(f"{option}: give both axles, front=LO:HI,rear=LO:HI (or LO:HI for "
                         f"both), got {echo(text)}")
    return out


def vehicle_files(args) -> list[str]:
    """The files of ``--vehicle`` (one, several, or none)."""
    files = getattr(args, "vehicle", None)
    return files if isinstance(files, list) else [] if files is None else [files]


def vehicles_of(args) -> list:
    """Every car of ``--vehicle`` (one or several files) with ``--kt``; Table 2 if none."""
    from lti.quarter_car import read_vehicles  # lazy: a file is read only when given

    return read_vehicles(vehicle_files(args), getattr(args, "kt", None))


def car_of(args) -> str:
    """The vehicle model of ``--vehicle``: ``"half"`` or ``"quarter"``."""
    return vehicles_of(args)[0].kind


def constraints_of(args, point: float | None = None) -> tuple:
    """The constraints of a search command's options, in one tuple.

    ``--static-stiffness`` (default 10000:100000 N/m, ``none`` for no such constraint),
    ``--sag-max`` (m), ``--ride-frequency LO:HI`` (Hz, on the ``ride_frequency`` outputs,
    the springs-only estimate), ``--travel-limit`` (m or S0), ``--tire-load-ratio-max``,
    ``--no-lift-off`` and ``--event-travel-max`` (road events, with ``--event``) and
    every ``--limit`` are shorthands for constraints on registered outputs.
    """
    from lti import outputs  # lazy: light; keeps this module's import small
    from lti.problem import axle_constraints  # lazy: as above

    cons: list = []
    car = car_of(args)

    def add(output: str, value) -> None:
        """Each axle's ``output`` at most ``value``, or in ``{axle: (lo, hi)}``."""
        cons.extend(() if value is None else axle_constraints(output, value, car))

    text, ride = getattr(args, "static_stiffness", None), getattr(args, "ride_frequency", None)
    if text is not None and text.strip().lower() != "none":
        add("static_stiffness", parse_axle_range(text, "--static-stiffness", "stiffness", car))
    add("sag", _maximum(args, "sag_max", "length", "a positive number of metres"))
    if ride is not None:
        add("ride_frequency", parse_axle_range(ride, "--ride-frequency", car=car))
    add("travel", parse_travel_limit(getattr(args, "travel_limit", None)))
    add("tire_load_ratio", _maximum(args, "tire_load_ratio_max", None, "positive"))
    add("event_unload_ratio", 1.0 if getattr(args, "no_lift_off", False) else None)
    add("event_compression", _maximum(args, "event_travel_max", "length",
                                      "a positive number of metres"))
    for text in getattr(args, "limit", None) or ():
        cons.append(parse_limit(text, point, car=car))
    if not getattr(args, "event", None):
        ev = next((c for c in cons if outputs.REGISTRY[c.output].kind == "event"), None)
        if ev is not None:
            opt = ("--no-lift-off" if ev.output.startswith("event_unload")
                   and getattr(args, "no_lift_off", False) else
                   "--event-travel-max" if ev.output.startswith("event_compression")
                   and getattr(args, "event_travel_max", None) is not None else "--limit")
            raise InputError(f"{opt} constrains the road-event output {ev.output}: give the "
                             "events with --event")
    seen = set()
    for c in cons:
        key = (c.output, c.op)
        if key in seen:
            raise InputError(f"the constraint {c.output} {c.op} is given twice (by --limit and "
                             "a named option, or twice): give it once")
        seen.add(key)
    _check_contradictions(cons)
    return tuple(cons)


def _maximum(args, dest: str, quantity: str | None, rule: str) -> float | None:
    """The positive number of the option ``dest`` (None when not given)."""
    text, option = getattr(args, dest, None), "--" + dest.replace("_", "-")
    if text is None:
        return None
    v = parse_number(text, option, quantity)
    if not v > 0:
        raise InputError(f"{option} must be {rule}, got {v!r}")
    return v


def _check_contradictions(cons) -> None:
    """Refuse ``x >= a`` with ``x <= b`` and ``a > b`` (both numbers) in one line."""
    lo = {c.output: c.value for c in cons if c.op == ">=" and c.value != "S0"}
    for c in cons:
        if c.op == "<=" and c.value != "S0" and c.output in lo and lo[c.output] > c.value:
            raise InputError(f"the constraints contradict each other: {c.output} >= "
                             f"{lo[c.output]:g} and {c.output} <= {c.value:g}")


def parse_shares(text: str, count: int, option: str) -> list[float]:
    """``"0.5,0.3,0.2"`` -> ``count`` positive shares (normalised later)."""
    items = split_list(text, option)
    if len(items) != count:
        raise InputError(f"{option}: expected {count} shares, got {len(items)}")
    out = [parse_number(x, option) for x in items]
    if min(out) <= 0:
        raise InputError(f"{option}: shares must be positive, got {echo(text)}")
    return out
