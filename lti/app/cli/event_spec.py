"""The ``--event`` option's text -> a road event of :mod:`lti.events` (issue 17).

Forms (SI units: metres)::

    bump:height=H,length=L        halfsine:height=H,length=L
    pothole:depth=D,length=L      ramp:height=H,length=L
    step:height=H[,smoothing=S]   profile:FILE.csv

Every key may be given once; unknown, missing and repeated keys, empty items and values that
are not numbers are refused with one line naming ``--event``, the rule and the value.  The
event's own checks (limits of :mod:`lti.events`) are reported the same way.  The cores never
parse strings: this module is the only place where an event is read from text.
"""

from __future__ import annotations

from lti.errors import InputError, InputTypeError
from lti.events import Bump, HalfSine, MeasuredProfile, Pothole, Ramp, RoadEvent, Step

from .parsing import parse_values

__all__ = ["parse_event", "EVENT_KINDS", "EVENT_HELP"]

#: kind -> (class, required keys, optional keys)
EVENT_KINDS = {
    "bump": (Bump, ("height", "length"), ()),
    "halfsine": (HalfSine, ("height", "length"), ()),
    "pothole": (Pothole, ("depth", "length"), ()),
    "step": (Step, ("height",), ("smoothing",)),
    "ramp": (Ramp, ("height", "length"), ()),
}

#: One-line help for the option.
EVENT_HELP = ("road event: bump:height=H,length=L | halfsine:height=H,length=L | "
              "pothole:depth=D,length=L | step:height=H[,smoothing=S] | "
              "ramp:height=H,length=L | profile:FILE.csv (distance,height rows); metres")


def parse_event(text: str, option: str = "--event") -> RoadEvent:
    """Parse one event specification (module docstring).

    Parameters
    ----------
    text : str
        E.g. ``"bump:height=0.08,length=0.5"``.
    option : str
        The option's name in messages.

    Returns
    -------
    RoadEvent

    Raises
    ------
    TypeError
        If ``text`` is not a string.
    ValueError
        One line naming ``option``, the rule and the value.
    """
    if not isinstance(text, str):
        raise InputTypeError(f"{option} must be a string such as 'bump:height=0.08,length=0.5', "
                        f"got {text!r}"[:300])
    kind, sep, rest = text.strip().partition(":")
    kind = kind.strip().lower()
    kinds = ", ".join([*EVENT_KINDS, "profile"])
    if not sep:
        raise InputError(f"{option} must be KIND:key=value,... (kinds {kinds}), got {text!r}")
    if kind == "profile":
        path = rest.strip()
        if not path:
            raise InputError(f"{option} profile: needs a file name, e.g. profile:road.csv")
        try:
            return MeasuredProfile.from_csv(path)
        except ValueError as e:
            raise InputError(f"{option}: {e}") from None
    if kind not in EVENT_KINDS:
        raise InputError(f"{option}: unknown event kind {kind!r}; the kinds are {kinds}")
    cls, required, optional = EVENT_KINDS[kind]
    items = rest.split(",")
    if any(not item.strip() for item in items):
        raise InputError(f"{option} {kind}: empty item in {rest!r}; give key=value pairs "
                         f"separated by single commas")
    values = parse_values(rest, f"{option} {kind}", "length")
    allowed = required + optional
    unknown = [k for k in values if k not in allowed]
    if unknown:
        raise InputError(f"{option} {kind}: unknown key {unknown[0]!r}; the keys are "
                         f"{', '.join(allowed)}")
    missing = [k for k in required if k not in values]
    if missing:
        raise InputError(f"{option} {kind}: missing key {missing[0]!r}; {kind} needs "
                         f"{', '.join(required)}")
    try:
        return cls(**values)
    except (TypeError, ValueError) as e:
        raise InputError(f"{option}: {e}") from None
