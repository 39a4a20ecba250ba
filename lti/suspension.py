"""The suspension: the front and rear struts of one design, or of a batch of designs.

A :class:`Suspension` is the one way a design is passed above the numerical kernels: a
preset by name (``Suspension("S3b")``, the paper's Table 3 values), a preset with some
values changed, an expression with its values, two :class:`~lti.network.Strut` objects,
or a batch of designs sharing the front and the rear network (a search's population).

One design gives scalars and :class:`~lti.network.Strut` objects (:attr:`front`,
:attr:`rear`); a batch gives arrays of shape ``(N, p)`` (:attr:`front_values`,
:attr:`rear_values`).  Values are SI: N/m, N s/m, kg.

Examples
--------
>>> from lti.suspension import Suspension
>>> s = Suspension("S1")
>>> s
Suspension('S1')
>>> s.front.as_dict()
{'k': 10000.0, 'b': 800.0, 'c': 1759.0}
>>> Suspension("S1", front={"c": 2000.0}).front.as_dict()
{'k': 10000.0, 'b': 800.0, 'c': 2000.0}
>>> t = Suspension("k | c", front={"k": 2e4, "c": 1500.0}, rear={"k": 2.2e4, "c": 1800.0})
>>> t.network.expression, t.vector.tolist()
('k | c', [20000.0, 1500.0, 22000.0, 1800.0])
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .errors import InputError, InputTypeError
from .network import Network, Strut
from .presets import LAYOUTS, Layout, resolve_layout

__all__ = ["Suspension", "as_suspension"]


def _values(axle: str, given, preset: Strut | None, net: Network) -> dict:
    """One axle's values: a preset's with ``given`` over them, or ``given`` alone."""
    if isinstance(given, Strut):
        return given.as_dict()
    if given is not None and not isinstance(given, Mapping):
        raise InputTypeError(f"{axle} must be a mapping of element name -> value (or a Strut), "
                             f"got {type(given).__name__}")
    given = dict(given or {})
    if preset is not None:
        return {**preset.as_dict(), **given}
    if not given:
        raise InputError(f"layout {net.expression!r} is not a preset, so front and rear must "
                         f"give values for {', '.join(net.names)}")
    return given


@dataclass(frozen=True, init=False, eq=False, repr=False)
class Suspension:
    """The front and rear struts of one design, or of a batch of designs.

    Parameters
    ----------
    layout : str, Network or Layout, default "S1"
        A preset name (any case; its Table 3 values unless ``front``/``rear`` change
        some), or a network expression (then ``front`` and ``rear`` give every value).
    front, rear : mapping of str to float, or Strut, optional
        Element values by name, N/m, N s/m, kg; over a preset's values, or all of an
        expression's.

    Attributes
    ----------
    front_network, rear_network : Network
        The networks of the two struts (one network for both, except from :meth:`batch`
        or :meth:`of` with two).
    front_values, rear_values : ndarray, shape (N, p)
        The element values of the N designs, in the order of each network's ``names``.
    name : str or None
        The preset's name when the design is a preset's network (values may differ).
    single : bool
        One design (not a batch): :attr:`front` and :attr:`rear` are its struts.
    anti_roll : tuple
        A full car's anti-roll networks of the design (:meth:`with_anti_roll`): ``(axle,
        Network, values (N, q))`` per axle that has one, on the axle's twist (N m/rad,
        N m s/rad, kg m^2); ``()`` for none (the vehicle's own bars then act).

    Raises
    ------
    TypeError
        For a layout or values of the wrong kind.
    ValueError
        For an unknown element, a missing value, a value that is not positive and finite,
        or an expression without values.
    """

    front_network: Network
    rear_network: Network
    front_values: np.ndarray
    rear_values: np.ndarray
    name: str | None
    single: bool
    anti_roll: tuple

    def __init__(self, layout: str | Network | Layout = "S1",
                 front: Mapping[str, float] | Strut | None = None,
                 rear: Mapping[str, float] | Strut | None = None) -> None:
        resolved = resolve_layout(layout)
        preset = resolved.preset if not isinstance(layout, Layout) else layout
        net = resolved.network
        fs = Strut(net, _values("front", front, preset.front if preset else None, net), "front")
        rs = Strut(net, _values("rear", rear, preset.rear if preset else None, net), "rear")
        self._set(net, fs.vector[None], net, rs.vector[None], resolved.name, True)

    def _set(self, fnet, fvals, rnet, rvals, name, single, anti_roll=()) -> None:
        for k, v in (("front_values", fvals), ("rear_values", rvals)):
            v = np.array(v, dtype=float)
            v.setflags(write=False)
            object.__setattr__(self, k, v)
        for k, v in (("front_network", fnet), ("rear_network", rnet), ("name", name),
                     ("single", single), ("anti_roll", tuple(anti_roll))):
            object.__setattr__(self, k, v)

    # -- other constructors ----------------------------------------------------------------
    @classmethod
    def _make(cls, fnet, fvals, rnet, rvals, name=None, single=False,
              anti_roll=()) -> Suspension:
        s = cls.__new__(cls)
        s._set(fnet, fvals, rnet, rvals, name, single, anti_roll)
        return s

    def with_anti_roll(self, parts: Mapping[str, tuple]) -> Suspension:
        """A copy with a full car's anti-roll networks as part of the design.

        Parameters
        ----------
        parts : mapping of str to (network, values)
            ``{axle: (network, values)}`` for ``"front"`` and/or ``"rear"``: a network
            expression (or Network) on the axle's twist and its values, a mapping of
            element name to value for one design or an array ``(N, q)`` for a batch
            (N m/rad, N m s/rad, kg m^2).  An empty mapping removes them.

        Returns
        -------
        Suspension
            The same struts with these anti-roll networks.

        Raises
        ------
        ValueError
            For an unknown axle, bad values, or a batch of another size.

        Examples
        --------
        >>> s = Suspension("S1").with_anti_roll({"front": ("k", {"k": 15000.0})})
        >>> s.anti_roll_struts()
        {'front': Strut('k', {'k': 15000.0})}
        """
        out = []
        for axle, (network, values) in dict(parts).items():
            if axle not in ("front", "rear"):
                raise InputError(f"anti-roll axle must be front or rear, got {axle!r}")
            net = resolve_layout(network).network
            if isinstance(values, Mapping):
                vals = Strut(net, values, f"{axle} anti-roll").vector[None]
            else:
                vals = net.batch(values, f"{axle} anti-roll values")
            if vals.shape[0] != len(self):
                raise InputError(f"{axle} anti-roll values must hold {len(self)} design(s), "
                                 f"got {vals.shape[0]}")
            vals = np.array(vals, dtype=float)
            vals.setflags(write=False)
            out.append((axle, net, vals))
        out.sort(key=lambda part: ("front", "rear").index(part[0]))
        return self._make(self.front_network, self.front_values, self.rear_network,
                          self.rear_values, self.name, self.single, out)

    def anti_roll_struts(self) -> dict:
        """One design's anti-roll networks with their values.

        Returns
        -------
        dict of str to Strut
            ``{axle: Strut}``; empty for a design without anti-roll networks.
        """
        self._one("anti_roll_struts")
        return {ax: Strut(net, dict(zip(net.names, v[0].tolist())))
                for ax, net, v in self.anti_roll}

    @classmethod
    def of(cls, front: Strut, rear: Strut) -> Suspension:
        """One design from its front and rear struts.

        Parameters
        ----------
        front, rear : Strut
            The two struts (their networks may differ).

        Returns
        -------
        Suspension

        Raises
        ------
        TypeError
            If either is not a :class:`~lti.network.Strut`.
        """
        for axle, s in (("front", front), ("rear", rear)):
            if not isinstance(s, Strut):
                raise InputTypeError(f"{axle} must be a Strut (a network with values), got "
                                     f"{type(s).__name__}")
        name = resolve_layout(front.network).name if front.network == rear.network else None
        return cls._make(front.network, front.vector[None], rear.network, rear.vector[None],
                         _preset_of(front.network) if name is None else name, True)

    @classmethod
    def batch(cls, network: str | Network, front_values: npt.ArrayLike,
              rear_values: npt.ArrayLike, rear_network: str | Network | None = None
              ) -> Suspension:
        """A batch of designs sharing the front and the rear network.

        Parameters
        ----------
        network : str or Network
            The front network (a preset name or an expression), and the rear one unless
            ``rear_network`` is given.
        front_values, rear_values : array_like, shape (N, p) or (p,)
            Element values of every design, in the order of each network's ``names``.
        rear_network : str or Network, optional
            The rear network when it differs.

        Returns
        -------
        Suspension
            ``single`` is False, even for N = 1.

        Raises
        ------
        ValueError
            For a wrong shape, a value that is not positive and finite, or different
            numbers of front and rear designs.
        """
        fnet = resolve_layout(network).network
        rnet = fnet if rear_network is None else resolve_layout(rear_network).network
        fv, rv = fnet.batch(front_values, "front_values"), rnet.batch(rear_values, "rear_values")
        if fv.shape[0] != rv.shape[0]:
            raise InputError(f"front_values and rear_values must hold the same number of "
                             f"designs, got {fv.shape[0]} and {rv.shape[0]}")
        return cls._make(fnet, fv, rnet, rv, _preset_of(fnet) if fnet == rnet else None)

    @classmethod
    def from_vector(cls, network: str | Network, X: npt.ArrayLike) -> Suspension:
        """A batch from flat vectors, front then rear values (a search's variables).

        Parameters
        ----------
        network : str or Network
            The network of both struts.
        X : array_like, shape (N, 2p) or (2p,)
            Front then rear values of every design.

        Returns
        -------
        Suspension
            A batch; ``X`` of shape ``(2p,)`` gives one design (``single``).

        Raises
        ------
        ValueError
            If ``X`` does not have ``2p`` columns.
        """
        net = resolve_layout(network).network
        arr = np.asarray(X, dtype=float)
        one = arr.ndim == 1
        arr = np.atleast_2d(arr)
        p = len(net.names)
        if arr.ndim != 2 or arr.shape[1] != 2 * p:
            raise InputError(f"designs must have shape (N, {2 * p}) (front then rear values of "
                             f"{', '.join(net.names)}), got {np.shape(X)}")
        s = cls.batch(net, arr[:, :p], arr[:, p:])
        if one:
            object.__setattr__(s, "single", True)
        return s

    # -- reading ---------------------------------------------------------------------------
    def __len__(self) -> int:
        return int(self.front_values.shape[0])

    def __getitem__(self, i: int) -> Suspension:
        """Design ``i`` of a batch, as one design."""
        n = len(self)
        if not isinstance(i, (int, np.integer)) or not -n <= i < n:
            raise InputError(f"design index must be an integer in [-{n}, {n}), got {i!r}")
        return self._make(self.front_network, self.front_values[i][None], self.rear_network,
                          self.rear_values[i][None], self.name, True,
                          [(ax, net, v[i][None]) for ax, net, v in self.anti_roll])

    def __iter__(self) -> Iterator[Suspension]:
        return (self[i] for i in range(len(self)))

    def arrays(self) -> tuple[Network, np.ndarray, Network, np.ndarray]:
        """The struts as the numerical kernels take them.

        Returns
        -------
        tuple of (Network, ndarray, Network, ndarray)
            ``(front_network, front_values, rear_network, rear_values)``, values of shape
            ``(N, p)`` (N/m, N s/m, kg).
        """
        return self.front_network, self.front_values, self.rear_network, self.rear_values

    @property
    def network(self) -> Network:
        """The network of both struts (an error if they differ)."""
        if self.front_network != self.rear_network:
            raise InputError(f"the front ({self.front_network.expression!r}) and rear "
                             f"({self.rear_network.expression!r}) networks differ")
        return self.front_network

    @property
    def layout(self) -> str:
        """The preset's name, else the network's expression (front's, if they differ)."""
        return self.name or self.front_network.expression

    def _one(self, what: str) -> None:
        if not self.single:
            raise InputError(f"{what} is one design's; this suspension is a batch of "
                             f"{len(self)} (take one with suspension[i])")

    @property
    def front(self) -> Strut:
        """The front strut of one design."""
        self._one("front")
        return Strut(self.front_network, dict(zip(self.front_network.names,
                                                  self.front_values[0].tolist())))

    @property
    def rear(self) -> Strut:
        """The rear strut of one design."""
        self._one("rear")
        return Strut(self.rear_network, dict(zip(self.rear_network.names,
                                                 self.rear_values[0].tolist())))

    @property
    def vector(self) -> np.ndarray:
        """One design's front then rear values, shape ``(p_front + p_rear,)``."""
        self._one("vector")
        return np.concatenate([self.front_values[0], self.rear_values[0]])

    @property
    def X(self) -> np.ndarray:
        """Every design's front then rear values, shape ``(N, p_front + p_rear)``."""
        return np.concatenate([self.front_values, self.rear_values], axis=1)

    def is_preset(self) -> bool:
        """Whether this is one design with exactly its preset's Table 3 values.

        Returns
        -------
        bool
            False for a batch, a design of no preset, or other values.
        """
        if not self.single or self.name is None or self.anti_roll:
            return False
        lay = LAYOUTS[self.name]
        return (lay.network == self.front_network == self.rear_network
                and np.array_equal(lay.front.vector, self.front_values[0])
                and np.array_equal(lay.rear.vector, self.rear_values[0]))

    def to_dict(self) -> dict:
        """A JSON-able description: ``layout``, ``network``, ``front``, ``rear``.

        Returns
        -------
        dict
            For one design ``front``/``rear`` map names to values (SI); for a batch they
            hold lists of values per element; with two networks ``network`` is the front's
            and ``rear_network`` is added.
        """
        out: dict[str, object] = {"layout": self.layout,
                                  "network": self.front_network.expression}
        if self.rear_network != self.front_network:
            out["rear_network"] = self.rear_network.expression
        for axle, net, vals in (("front", self.front_network, self.front_values),
                                ("rear", self.rear_network, self.rear_values)):
            out[axle] = (dict(zip(net.names, vals[0].tolist())) if self.single else
                         {n: vals[:, j].tolist() for j, n in enumerate(net.names)})
        if self.anti_roll:  # a full car's anti-roll networks
            out["anti_roll"] = {
                ax: {"network": net.expression,
                     **(dict(zip(net.names, v[0].tolist())) if self.single else
                        {n: v[:, j].tolist() for j, n in enumerate(net.names)})}
                for ax, net, v in self.anti_roll}
        return out

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Suspension):
            return NotImplemented
        return (self.front_network == other.front_network
                and self.rear_network == other.rear_network and self.single == other.single
                and np.array_equal(self.front_values, other.front_values)
                and np.array_equal(self.rear_values, other.rear_values)
                and len(self.anti_roll) == len(other.anti_roll)
                and all(a[0] == b[0] and a[1] == b[1] and np.array_equal(a[2], b[2])
                        for a, b in zip(self.anti_roll, other.anti_roll)))

    __hash__ = None  # type: ignore[assignment]  # mutable-looking arrays: not hashable

    def __repr__(self) -> str:
        if not self.single:
            nets = repr(self.front_network.expression)
            if self.rear_network != self.front_network:
                nets += f", rear_network={self.rear_network.expression!r}"
            return f"<Suspension.batch({nets}): {len(self)} designs>"
        arb = "" if not self.anti_roll else ".with_anti_roll({" + ", ".join(
            f"{ax!r}: ({s.network.expression!r}, {s.as_dict()!r})"
            for ax, s in self.anti_roll_struts().items()) + "})"
        if self.is_preset():
            return f"Suspension({self.name!r}){arb}"
        if self.front_network != self.rear_network:
            return f"Suspension.of({self.front!r}, {self.rear!r}){arb}"
        return (f"Suspension({self.layout!r}, front={self.front.as_dict()!r}, "
                f"rear={self.rear.as_dict()!r}){arb}")


def _preset_of(net: Network) -> str | None:
    """The preset whose network this is, if any."""
    return next((name for name, lay in LAYOUTS.items() if lay.network == net), None)


def as_suspension(design: Suspension | str | Layout) -> Suspension:
    """A :class:`Suspension` from a suspension, a preset name or a layout.

    Parameters
    ----------
    design : Suspension, str or Layout
        A suspension (returned as it is), or a preset with its Table 3 values.

    Returns
    -------
    Suspension

    Raises
    ------
    TypeError
        For anything else (a pair of struts is ``Suspension.of(front, rear)``).
    """
    if isinstance(design, Suspension):
        return design
    if isinstance(design, (str, Layout)):
        return Suspension(design)
    raise InputTypeError(f"a design must be a Suspension or a preset name, got "
                         f"{type(design).__name__}")
