"""The paper's suspension layouts S0-S3 with the values of its Table 3.

These values are the paper's (inputs we evaluate), never results of ours.  Table 3's
``b_2r = 800 g`` is read as 800 kg (NOTES point 5: the bounds are 50-800 kg).

S3 is ambiguous (NOTES point 4): "the inerter b3 connected in series with the auxiliary
spring k32 and damping c3".  ``S3`` reads it as all three in series, ``b - k2 - c``;
``S3b`` reads it as the inerter in series with the pair ``k2 | c``.  Both carry the same
Table 3 values.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from .errors import InputError, InputTypeError
from .network import Network, Strut
from .rendering import Result, inputs

__all__ = ["Layout", "LAYOUTS", "layout", "resolve_layout", "ResolvedLayout", "preset_name",
           "PresetTable"]


@dataclass(frozen=True)
class Layout:
    """A named strut layout with front and rear element values.

    Attributes
    ----------
    name : str
        The preset's name, e.g. ``"S1"``.
    network : Network
        The strut network both axles use, e.g. ``k | (b - c)``.
    front, rear : Strut
        The paper's Table 3 values (N/m, N s/m, kg).
    description : str
        A one-line description of the layout in words.
    """

    name: str
    network: Network
    front: Strut
    rear: Strut
    description: str = ""


def _layout(name, expr, front, rear, description):
    net = Network(expr)
    return Layout(name, net, Strut(net, front, f"{name} front"), Strut(net, rear, f"{name} rear"),
                  description)


LAYOUTS = {
    lay.name: lay
    for lay in (
        _layout("S0", "k | c", dict(k=17000, c=2500), dict(k=22000, c=2000),
                "traditional: spring parallel damper"),
        _layout("S1", "k | (b - c)", dict(k=10000, b=800, c=1759),
                dict(k=10000, b=455, c=1325), "spring parallel (inerter series damper)"),
        _layout("S2", "k1 | c | (b - k2)", dict(k1=10000, c=1572, b=800, k2=1000),
                dict(k1=10000, c=1656, b=800, k2=1000),
                "spring parallel damper parallel (inerter series auxiliary spring)"),
        _layout("S3", "k1 | (b - k2 - c)", dict(k1=10000, b=343, k2=12469, c=1737),
                dict(k1=10000, b=445, k2=1000, c=1588),
                "spring parallel (inerter series spring series damper)"),
        _layout("S3b", "k1 | (b - (k2 | c))", dict(k1=10000, b=343, k2=12469, c=1737),
                dict(k1=10000, b=445, k2=1000, c=1588),
                "S3 read the other way: spring parallel (inerter series (spring parallel damper))"),
    )
}


def preset_name(text: object) -> str | None:
    """Return the canonical preset name of ``text`` in any case and spacing, else None.

    Parameters
    ----------
    text : object
        A candidate preset name, e.g. ``" s3B "``; anything but a string gives None.

    Returns
    -------
    str or None
        The canonical name (``"S3b"``), or None if ``text`` names no preset.

    Examples
    --------
    >>> from lti.presets import preset_name
    >>> preset_name(" s3B "), preset_name("k | c")
    ('S3b', None)
    """
    if not isinstance(text, str):
        return None
    key = text.strip().lower()
    return next((name for name in LAYOUTS if name.lower() == key), None)


def layout(name: str) -> Layout:
    """Look up a preset by name (``S0``, ``S1``, ``S2``, ``S3``, ``S3b``; any case).

    Parameters
    ----------
    name : str
        The preset's name, in any case, surrounding blanks ignored.

    Returns
    -------
    Layout
        The preset with its network and the paper's Table 3 values.

    Raises
    ------
    ValueError
        If ``name`` is not a preset (the message lists them).
    """
    found = preset_name(name)
    if found is None:
        raise InputError(f"unknown layout {name!r}: presets are {', '.join(LAYOUTS)}, or give a "
                         "network expression such as 'k | (b - c)'")
    return LAYOUTS[found]


class ResolvedLayout(NamedTuple):
    """A layout given as a preset name or an expression.

    Attributes
    ----------
    name : str or None
        The canonical preset name (``"S1"``), None for an expression.
    network : Network
        The strut network (the preset's, or the parsed expression).
    """

    name: str | None
    network: Network

    @property
    def preset(self) -> Layout | None:
        """The preset with its Table 3 values, or None for an expression."""
        return None if self.name is None else LAYOUTS[self.name]

    @property
    def label(self) -> str:
        """The preset's name, else the network's expression."""
        return self.name or self.network.expression


#: Longest layout text echoed in an error message.
_ECHO = 80


def resolve_layout(layout: str | Network | Layout | ResolvedLayout) -> ResolvedLayout:
    """Resolve a preset name (any case, surrounding blanks ignored) or a network expression.

    This is the one resolver every entry point uses (the command line's layout option,
    :func:`lti.swarm.optimize`, :func:`lti.pareto.pareto`, :class:`lti.suspension.Suspension`
    ...): ``"s1"``, ``"S1"`` and ``" S1 "`` all give the preset S1.

    Parameters
    ----------
    layout : str, Network, Layout or ResolvedLayout
        A preset name (``"S0"``, ``"S1"``, ``"S2"``, ``"S3"``, ``"S3b"``, any case), a
        network expression such as ``"k | (b - c)"``, a :class:`lti.network.Network`, a
        :class:`Layout`, or an already resolved layout (returned as it is).

    Returns
    -------
    ResolvedLayout
        The canonical preset name (None for an expression or a bare network) and the
        network.

    Raises
    ------
    TypeError
        If ``layout`` is none of these.
    ValueError
        If a string is neither a preset nor a well-formed expression; one message for
        every entry point.

    Examples
    --------
    >>> from lti.presets import resolve_layout
    >>> r = resolve_layout(" s1 ")
    >>> r.name, r.network.expression, r.preset.front.as_dict()
    ('S1', 'k | (b - c)', {'k': 10000.0, 'b': 800.0, 'c': 1759.0})
    >>> r = resolve_layout("k1 | (b - k2)")
    >>> r.name, r.label, r.network.names
    (None, 'k1 | (b - k2)', ('k1', 'b', 'k2'))
    """
    if isinstance(layout, ResolvedLayout):
        return layout
    if isinstance(layout, Layout):
        return ResolvedLayout(layout.name, layout.network)
    if isinstance(layout, Network):
        return ResolvedLayout(None, layout)
    if not isinstance(layout, str):
        raise InputTypeError(f"layout must be a preset name ({', '.join(LAYOUTS)}) or a network "
                        f"expression, got {type(layout).__name__}")
    name = preset_name(layout)
    if name is not None:
        return ResolvedLayout(name, LAYOUTS[name].network)
    try:
        return ResolvedLayout(None, Network(layout))
    except ValueError as e:
        shown = layout if len(layout) <= _ECHO else layout[:_ECHO] + "..."
        raise InputError(f"layout {shown!r} is neither a preset ({', '.join(LAYOUTS)}) nor a "
                         f"network expression: {e}") from None


class PresetTable(Result):
    """The paper's layouts with their Table 3 values (``halfcar presets``), as a result.

    ``to_dict()`` is its JSON, ``str()`` its text.

    Examples
    --------
    >>> print(str(PresetTable()).splitlines()[3])
    S1   k | (b - c)            spring parallel (inerter series damper)
    """

    def to_dict(self) -> dict:
        """The JSON of ``halfcar presets``.

        Returns
        -------
        dict
            ``inputs`` and, per preset, ``network``, ``description``, ``front`` and
            ``rear`` (N/m, N s/m, kg).
        """
        return {"inputs": inputs("presets"),
                "presets": {n: {"network": lay.network.expression,
                                "description": lay.description, "front": lay.front.as_dict(),
                                "rear": lay.rear.as_dict()} for n, lay in LAYOUTS.items()}}

    def __str__(self) -> str:
        lines = []
        for n, lay in LAYOUTS.items():
            lines += [f"{n:<4} {lay.network.expression:<22} {lay.description}",
                      f"     front {lay.front.as_dict()}", f"     rear  {lay.rear.as_dict()}"]
        return "\n".join(lines + ["Values are the paper's Table 3 (N/m, N s/m, kg); S3b reads "
                                  "S3 as b - (k2 | c)."])
