"""Node-level linear model of a car with any strut networks: the second realisation.

The half and the quarter car, and the full car: each axle's strut on both of its corners
(:func:`strut_places`), its anti-roll networks between the axle's twist and the ground.

The port admittance of :mod:`lti.network` is one realisation of a strut; here every
element keeps its own nodes (:meth:`lti.network.Network.netlist`).  The two are kept on
purpose: the tests compare their frequency responses, so each checks the other.  This one
is also the well-conditioned route for large networks (whose admittance polynomials are
ill-conditioned, :mod:`lti.norm`), and the base of the nonlinear fluid-inerter model
(:mod:`nonlinear.model`), which needs the velocity across each inerter.

With generalised coordinates ``r`` (body bounce and pitch, wheels, internal nodes of both
struts) the network gives ``M r'' + C r' + K r = f`` by element stamps (an inerter adds
``b d d^T`` to ``M``, a damper to ``C``, a spring to ``K``, with ``d`` the element's
incidence vector).  The vehicle's own mass matrix, tyre matrices, levers and output rows
come from :class:`lti.vehicle.HalfCar`.  Internal nodes can be massless, so ``M`` may be
singular; the model is reduced exactly:

* ``U1`` spans range(M): second-order coordinates ``a``;
* ``U0c`` spans the part of null(M) on which ``C`` is positive: first-order coordinates;
* ``U0n``, the rest, carries springs only and is condensed statically.

Positions that load no spring and move no vehicle coordinate (an inertial node with no
spring, e.g. between ``b`` and ``c`` in ``b - c``) are free integrators that nothing
observes; they are dropped exactly.  The state is ``x = [p, a']`` with ``p`` the loaded
part of ``[a; s_c]``; every inerter's relative velocity is ``Cv x`` and a pair of forces
``F`` across it enters as ``Bf F``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .network import Strut
from .vehicle import HalfCar, tire_damping_refusal

__all__ = ["NodalModel", "nodal_model", "elements_of", "observable_basis", "NodeCoordinates",
           "node_coordinates", "ElementIncidences", "element_incidences", "strut_places",
           "anti_roll_struts"]

#: Relative eigenvalue threshold below which a direction of M (or C) counts as null.
NULL_TOL = 1e-10
#: Relative singular value below which a position direction counts as free (unloaded).
POSITION_TOL = 1e-10
#: Relative size of the road velocity's direct feed into the body's acceleration, against the
#: wheel's, above which a tyre damper is refused (an inerter directly across the strut).
TIRE_FEED_TOL = 1e-9
#: Virtual node labels of the body's strut mounts (z_v - a phi and z_v + b phi).
TOP_FRONT, TOP_REAR = -1, -2
#: Virtual node label of the floor under a seat (z_v - x phi, x the seat's position).
SEAT_FLOOR = -3
#: Virtual node labels of a full car's four strut mounts (``TOP_CORNER - i``, corner i).
TOP_CORNER = -10
#: Virtual node labels of a full car's axles' twist (``TWIST - k``, anti-roll network k) and
#: of the ground an anti-roll network's other terminal stands on (no motion).
TWIST, GROUND = -20, -30


def elements_of(strut: Strut, top: int, bottom: int,
                new_node: Callable[[], int]) -> list[tuple[str, str, float, int, int]]:
    """Elements ``(kind, name, value, node_i, node_j)`` of a strut between two nodes.

    Parameters
    ----------
    strut : Strut
        The strut with its element values.
    top, bottom : int
        Node labels of the strut's terminals (as in :meth:`lti.network.Network.netlist`).
    new_node : callable
        Returns a fresh internal node label; called once per internal node.

    Returns
    -------
    list of (str, str, float, int, int)
        Kind (``"k"``, ``"c"``, ``"b"``), name, value (N/m, N s/m, kg) and the nodes of the
        element's top and bottom terminal, in order of appearance.

    Examples
    --------
    >>> import itertools
    >>> from lti.network import Strut
    >>> labels = itertools.count(10)
    >>> elements_of(Strut("k - b", {"k": 22000.0, "b": 100.0}), 0, 1, lambda: next(labels))
    [('k', 'k', 22000.0, 0, 10), ('b', 'b', 100.0, 10, 1)]
    """
    values = strut.as_dict()
    return [(el.kind, el.name, values[el.name], i, j)
            for el, i, j in strut.network.netlist(top, bottom, new_node)]


@dataclass(frozen=True)
class NodalModel:
    """Reduced linear model ``x' = A x + E z_w + Bf F``, ``y = C x + D z_w``, ``v = Cv x``.

    Attributes
    ----------
    A : (n, n) ndarray
        State matrix of the state ``x = [p, a']`` (reduced positions and velocities).
    E : (n, 2) ndarray
        Road elevation inputs (front, rear), m.
    C : (6, n) ndarray, (7, n) with a seat
        Output rows of :data:`lti.model.OUTPUTS` (SI units), then ``seat_acc`` for a car
        with a seat (:func:`lti.outputs.raw_columns`).
    D : (6, 2) ndarray, (7, 2) with a seat
        Direct feed of the road elevations into the outputs.
    Bf : (n, m) ndarray
        Effect of the force pair across each of the m inerters (N), positive when it
        resists the inerter's extension.
    Cv : (m, n) ndarray
        Relative velocity across each inerter, m/s.
    inerters : tuple of (str, str, float)
        ``(axle, name, b)`` of each inerter, in the order of the columns of ``Bf``: the
        axle (``"front"``, ``"rear"``), the element name and its inertance, kg.
    W : (n, n) ndarray
        Energy matrix: ``1/2 x^T W x`` is the stored (kinetic + spring) energy, J.
    Df : (6, m) ndarray, (7, m) with a seat
        Direct feed of the port forces into the outputs (body and pitch acceleration; an
        inerter across the strut pushes the body directly): ``y = C x + D z_w + Df F``.
    corners : tuple of str
        A full car's: the corner (``"fl"`` ... ``"rr"``) of each inerter, whose axle is in
        :attr:`inerters` (each axle's inerter is on both of its corners); empty for the
        half and the quarter car.  A full car's ``E`` has its four road inputs
        (:attr:`lti.full_car.FullCar.inputs`) and ``C``, ``D``, ``Df`` its eleven raw
        outputs (:attr:`lti.full_car.FullCar.outputs`).
    """

    A: np.ndarray
    E: np.ndarray
    C: np.ndarray
    D: np.ndarray
    Bf: np.ndarray
    Cv: np.ndarray
    inerters: tuple
    W: np.ndarray
    Df: np.ndarray
    corners: tuple = ()

    def energy(self, x: np.ndarray) -> np.ndarray:
        """Stored energy ``1/2 x^T W x`` (kinetic + spring).

        Parameters
        ----------
        x : ndarray, shape (..., n)
            States, one per row.

        Returns
        -------
        ndarray, shape (...)
            Energy, J.
        """
        x = np.asarray(x)
        return 0.5 * np.einsum("...i,ij,...j->...", x, self.W, x)

    @property
    def n_states(self) -> int:
        """Number of states n."""
        return self.A.shape[0]


@dataclass(frozen=True)
class _Stamped:
    """Second-order node equations ``M r'' + C r' + K r = Fw z_w - sum ports F``."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    Fw: np.ndarray
    Fv: np.ndarray  # road velocities through the tyre dampers
    ports: list  # incidence vector of each inerter
    inerters: tuple
    owners: tuple  # "vehicle" for the 4 vehicle coordinates, else the strut's axle or "seat"
    corners: tuple = ()  # a full car's: each port's corner


@dataclass(frozen=True)
class ElementIncidences:
    """Every element of a car's struts (and seat) placed on the node coordinates.

    Attributes
    ----------
    elements : tuple of (str, str, str, float, ndarray)
        ``(owner, kind, name, value, d)``: the owner (``"front"``, ``"rear"``, ``"seat"``),
        the kind (``"k"``, ``"c"``, ``"b"``), the element's name (a top mount's
        ``k_mount``/``c_mount``, the seat's ``k_seat``/``c_seat``, else the network's), its
        value (N/m, N s/m, kg) and its incidence vector ``d`` (N,): the element's extension
        is ``d . r``.
    n_nodes : int
        N: the vehicle coordinates (4 of a half car, 7 of a full car), then the internal
        nodes (front strut, rear strut, or a full car's four corners and its anti-roll
        networks, then the seat).
    owners : tuple of str, length N
        ``"vehicle"`` for the vehicle coordinates, else the strut that holds the node (an
        axle, a full car's corner or ``"<axle>_anti_roll"``) or ``"seat"``.
    struts : tuple of str
        Per element, the strut it belongs to: its axle, a full car's corner (``"fl"`` ...)
        or anti-roll network (``"front_anti_roll"``), or ``"seat"``.
    """

    elements: tuple
    n_nodes: int
    owners: tuple
    struts: tuple = ()


def element_incidences(vehicle: HalfCar, front: Strut, rear: Strut,
                       anti_roll: Sequence[tuple[str, Strut]] = ()) -> ElementIncidences:
    """Every element's incidence on the node coordinates, as the node-level model stamps it.

    Front, then rear (a full car: its corners fl, fr, rl, rr, each with its axle's strut):
    a top mount's spring and damper between the body point and the strut's own top node,
    then the strut's netlist (:meth:`lti.network.Network.netlist`); then a full car's
    anti-roll networks, each between its axle's twist ``theta - (z_l - z_r)/t`` and the
    ground; then the seat's cushion.  The strut's terminals move by its motion ratio times
    the body point and the wheel (internal nodes are strut coordinates, so every value is
    the strut's own); the seat's cushion stands on the floor point under the seat.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The car (levers, motion ratios, top mounts, seat).
    front, rear : Strut
        The struts with their element values.
    anti_roll : sequence of (axle, Strut), default ()
        A full car's anti-roll networks (:func:`anti_roll_struts`: the vehicle's own and a
        design's), on the twist (N m/rad, N m s/rad, kg m^2).

    Returns
    -------
    ElementIncidences
    """
    nq = len(vehicle.coordinates)
    counter = [nq]  # the vehicle coordinates (z_v, phi, z_f, z_r); internal nodes follow

    def new_node():
        counter[0] += 1
        return counter[0] - 1

    els: list = []
    where: list = []  # each element's strut: its axle, a full car's corner, or "seat"
    owners = ["vehicle"] * nq
    struts = strut_places(vehicle)
    tops = _tops(len(struts))
    for (name, axle_i), top, wheel in zip(struts, tops, vehicle.wheels):
        axle, strut = vehicle.axles[axle_i], (front, rear)[axle_i]
        mount = vehicle.top_mount(axle)
        start = len(els)
        if mount is not None:  # the mount between the body and the strut's own top node
            inner = new_node()
            els += [(axle, "k", "k_mount", mount[0], top, inner)]
            els += [(axle, "c", "c_mount", mount[1], top, inner)] if mount[1] else []
            top = inner
        els += [(axle,) + e for e in elements_of(strut, top, wheel, new_node)]
        where += [name] * (len(els) - start)
        owners += [name] * (counter[0] - len(owners))
    twists = {}
    for k, (axle, strut) in enumerate(anti_roll):  # on the axle's twist, against the ground
        start, twists[TWIST - k] = len(els), vehicle.twist_lever(axle)  # type: ignore[attr-defined]  # a full car
        els += [(f"{axle}_anti_roll",) + e for e in elements_of(strut, TWIST - k, GROUND,
                                                                 new_node)]
        where += [f"{axle}_anti_roll"] * (len(els) - start)
        owners += [f"{axle}_anti_roll"] * (counter[0] - len(owners))
    seat = vehicle.seat
    if seat is not None:  # the seat's own node, on the cushion over the floor
        node = new_node()
        els += [("seat", "k", "k_seat", seat.stiffness, SEAT_FLOOR, node)]
        els += [("seat", "c", "c_seat", seat.damping, SEAT_FLOOR, node)] if seat.damping else []
    N = counter[0]
    where += ["seat"] * (len(els) - len(where))
    owners += ["seat"] * (N - len(owners))
    e = np.eye(nq)
    mounts = {GROUND: np.zeros(nq), **twists}
    ratios = [vehicle.motion_ratios[i] for _, i in struts]
    for top, g, r, w in zip(tops, vehicle.levers(), ratios, vehicle.wheels):
        mounts[top], mounts[w] = r * (g + e[w]), r * e[w]  # the body point, the wheel
    if seat is not None:  # the floor under the seat, z_p = z_v - x phi
        mounts[SEAT_FLOOR] = vehicle.point_lever(seat.position)

    def inc(node):  # incidence of a node: a body mount, a wheel, or an internal node
        v = np.zeros(N)
        if node in mounts:
            v[:nq] = mounts[node]
        else:
            v[node] = 1.0
        return v

    return ElementIncidences(tuple((ax, kind, name, value, inc(i) - inc(j))
                                   for ax, kind, name, value, i, j in els), N, tuple(owners),
                             tuple(where))


def strut_places(vehicle: HalfCar) -> tuple[tuple[str, int], ...]:
    """Where a car's struts stand: each one's name and the index of its axle.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The car.

    Returns
    -------
    tuple of (str, int)
        ``(name, axle index)`` in the order of the car's levers and wheels: the axles
        (``"front"``, ``"rear"``; a quarter car's one), or a full car's corners
        (``"fl"``, ``"fr"``, ``"rl"``, ``"rr"``), each axle's strut on both of its corners.
    """
    names = getattr(vehicle, "corners", vehicle.axles)
    which = getattr(vehicle, "corner_axles", range(len(vehicle.axles)))
    return tuple(zip(names, which))


def _tops(n: int) -> tuple[int, ...]:
    """Virtual node labels of the struts' body mounts (the half car's two, or four)."""
    return (TOP_FRONT, TOP_REAR) if n <= 2 else tuple(TOP_CORNER - i for i in range(n))


def anti_roll_struts(vehicle: HalfCar, design: Sequence[tuple] = ()) -> tuple:
    """A full car's anti-roll networks as struts: the vehicle's own, then a design's.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The car (only a full car has any).
    design : sequence of (axle, Network, values)
        One design's (:attr:`lti.suspension.Suspension.anti_roll`, values of shape (1, q)
        or (q,)).

    Returns
    -------
    tuple of (str, Strut)
        ``(axle, network with its values)`` on the axle's twist (the plain bars
        ``*_anti_roll_stiffness`` are :meth:`lti.full_car.FullCar.anti_roll_matrix`).

    Raises
    ------
    ValueError
        As :func:`lti.model.anti_roll_ports`: networks on a car without them, or a
        design's beside the vehicle's own bar.
    """
    from .model import anti_roll_ports  # lazy: lti.model is the port realisation

    ports = anti_roll_ports(vehicle, [(ax, net, np.atleast_2d(v)) for ax, net, v in design], 1)
    return tuple((ax, Strut(net, dict(zip(net.names, np.asarray(v)[0].tolist())),
                            f"{ax}_anti_roll")) for ax, net, v in ports)


def _stamp(vehicle: HalfCar, front: Strut, rear: Strut, parallel,
           anti_roll: Sequence[tuple] = ()) -> _Stamped:
    """Netlists of the struts stamped into M, C, K over the node coordinates."""
    inc = element_incidences(vehicle, front, rear, anti_roll)
    N, seat, nq = inc.n_nodes, vehicle.seat, len(vehicle.coordinates)
    Kt, Tw = vehicle.tire_matrices()
    M, C, K = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
    M[:nq, :nq] = vehicle.mass_matrix()
    K[:nq, :nq] = Kt
    C[:nq, :nq] = vehicle.tire_damping_matrix()
    Fw, Fv = np.zeros((N, Tw.shape[1])), np.zeros((N, Tw.shape[1]))
    Fw[:nq] = Tw
    Fv[:nq] = vehicle.tire_road_velocity()
    if hasattr(vehicle, "anti_roll_matrix"):  # a full car's plain bars
        K[:nq, :nq] += vehicle.anti_roll_matrix()
    if seat is not None:
        M[N - 1, N - 1] = seat.total_mass
    ports, inerters, corners = [], [], []
    for (axle, kind, name, value, d), strut in zip(inc.elements, inc.struts):
        {"k": K, "c": C, "b": M}[kind][...] += value * np.outer(d, d)
        if kind == "b" and not axle.endswith("_anti_roll"):  # an anti-roll inerter: ideal
            C += parallel.get((axle, name), 0.0) * np.outer(d, d)
            ports.append(d)
            inerters.append((axle, name, value))
            corners.append(strut)
    return _Stamped(M, C, K, Fw, Fv, ports, tuple(inerters), inc.owners,
                    tuple(corners) if vehicle.kind == "full" else ())


def _split_null(st: _Stamped):
    """Bases U1 (range of M), U0c (damped part of null(M)), U0n (the rest)."""
    lam, V = np.linalg.eigh(st.M)
    U1, U0 = V[:, lam > NULL_TOL * lam.max()], V[:, lam <= NULL_TOL * lam.max()]
    if not U0.shape[1]:
        empty = np.zeros((st.M.shape[0], 0))
        return U1, empty, empty
    lc, Vc = np.linalg.eigh(U0.T @ st.C @ U0)
    tolc = NULL_TOL * max(lc.max(), 1.0) if lc.size else 0.0
    return U1, U0 @ Vc[:, lc > tolc], U0 @ Vc[:, lc <= tolc]


def nodal_model(vehicle: HalfCar, front: Strut, rear: Strut,
                parallel: Mapping[tuple, float] | None = None,
                anti_roll: Sequence[tuple] = ()) -> NodalModel:
    """Assemble and reduce the node-level model of one design.

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    front, rear : Strut
        The struts with their element values.
    parallel : mapping, optional
        ``{(axle, inerter name): c}``: a damper ``c`` (N s/m) stamped in parallel with that
        inerter (a fluid inerter's linear parasitic damping, or an equivalent damper).
    anti_roll : sequence of (axle, Network, values), default ()
        A full car's anti-roll networks of the design
        (:attr:`lti.suspension.Suspension.anti_roll`; the vehicle's own are added, their
        inerters stay ideal: no port).

    Returns
    -------
    NodalModel
        The reduced model.

    Examples
    --------
    >>> from lti.network import Strut
    >>> front = Strut("k - b", {"k": 22000.0, "b": 100.0})
    >>> model = nodal_model(HalfCar(), front, Strut("k | c", {"k": 2e4, "c": 1e3}))
    >>> model.n_states, model.inerters
    (10, (('front', 'b', 100.0),))
    """
    return node_coordinates(vehicle, front, rear, parallel, anti_roll).model


@dataclass(frozen=True)
class NodeCoordinates:
    """A :class:`NodalModel` with the node coordinates it was reduced from.

    Attributes
    ----------
    model : NodalModel
        As :func:`nodal_model` returns it.
    M, C, K : ndarray, shape (N, N)
        Stamped mass (kg, kg m^2), damping (N s/m) and stiffness (N/m; tyres included)
        matrices over the node coordinates ``r``: the 4 vehicle coordinates
        ``[z_v, phi, z_f, z_r]`` (m, rad), then the struts' internal nodes (m), then a
        seat's node (m).
    position : ndarray, shape (N, n)
        ``r = position @ x`` (m, rad): the node displacements of a state ``x``.  The free
        positions that the reduction drops (they load no spring and move no vehicle
        coordinate) are left out; ``K r`` and the vehicle coordinates are exact.
    velocity : ndarray, shape (N, n)
        ``r' = velocity @ x`` (m/s, rad/s), every node's velocity (exact).
    owners : tuple of str, length N
        ``"vehicle"`` for the 4 vehicle coordinates, else the axle (``"front"``,
        ``"rear"``) whose strut holds the node, or ``"seat"`` for a seat's node (the last).
    """

    model: NodalModel
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    owners: tuple


def node_coordinates(vehicle: HalfCar, front: Strut, rear: Strut,
                     parallel: Mapping[tuple, float] | None = None,
                     anti_roll: Sequence[tuple] = ()) -> NodeCoordinates:
    """Assemble and reduce the node-level model, keeping its node coordinates.

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    front, rear : Strut
        The struts with their element values.
    parallel : mapping, optional
        ``{(axle, inerter name): c}``: a damper ``c`` (N s/m) in parallel with that inerter,
        as for :func:`nodal_model`.
    anti_roll : sequence of (axle, Network, values), default ()
        A full car's design's anti-roll networks, as for :func:`nodal_model`.

    Returns
    -------
    NodeCoordinates
        The model with the stamped node matrices and the maps from its state to the node
        displacements and velocities.
    """
    st = _stamp(vehicle, front, rear, dict(parallel or {}),
                anti_roll_struts(vehicle, anti_roll))
    U1, U0c, U0n = _split_null(st)
    n1, nc = U1.shape[1], U0c.shape[1]
    # static condensation of the spring-only null directions: U0n^T K r = 0
    P = np.hstack([U1, U0c])  # r = P [a; s]
    if U0n.shape[1]:
        P = P + U0n @ -np.linalg.solve(U0n.T @ st.K @ U0n, U0n.T @ st.K @ P)
    Khat = st.K @ P
    M11 = U1.T @ st.M @ U1
    Mi = np.linalg.inv(M11)
    # first-order coordinates: s' = Sv a' + Sx [a; s]
    if nc:
        Ccc_inv = np.linalg.inv(U0c.T @ st.C @ U0c)
        Sv, Sx = -Ccc_inv @ (U0c.T @ st.C @ U1), -Ccc_inv @ (U0c.T @ Khat)
    else:
        Sv, Sx = np.zeros((0, n1)), np.zeros((0, n1))
    # a'' = Mi U1^T (-C U1 a' - C U0c s' - Khat [a; s] + Fw z_w - sum d F)
    acc_v = -Mi @ U1.T @ (st.C @ U1 + st.C @ U0c @ Sv)
    acc_x = -Mi @ U1.T @ (Khat + st.C @ U0c @ Sx)
    # positions that neither load a spring nor move the vehicle (an inertial node with no
    # spring, e.g. between b and c in b - c) are free integrators: keep only the span of
    # the rows of [Khat; P[:4]] (everything depends on positions through them)
    nq, wheels = len(vehicle.coordinates), list(vehicle.wheels)
    body = [i for i in range(nq) if i not in wheels]
    Wp = _position_basis(Khat, P[:nq])
    n_p = Wp.shape[1]
    pos_dot = np.vstack([np.eye(n1), Sv])  # [a; s]' from a', plus [0; Sx] [a; s]
    x_dot = np.vstack([np.zeros((n1, n1 + nc)), Sx])
    p_, da = slice(0, n_p), slice(n_p, n_p + n1)
    n = n_p + n1
    A, E = np.zeros((n, n)), np.zeros((n, st.Fw.shape[1]))
    A[p_, p_], A[p_, da] = Wp.T @ x_dot @ Wp, Wp.T @ pos_dot
    A[da, p_], A[da, da] = acc_x @ Wp, acc_v
    E[da] = Mi @ U1.T @ st.Fw
    if vehicle.tire_dampings.any():  # the road velocity through the tyre dampers
        Fv = Mi @ U1.T @ st.Fv  # enters a'' only: null(M) has no vehicle component
        if np.abs(U1[body] @ Fv).max() > TIRE_FEED_TOL * np.abs(U1[wheels] @ Fv).max():
            damped = [ax for ax, c in zip(vehicle.axles, vehicle.tire_dampings) if c > 0]
            raise tire_damping_refusal(damped[0] if vehicle.kind == "half" else "")
        E += A[:, da] @ Fv  # the state x~ = x - F z_w of HalfCar.tire_road_velocity
    m = len(st.ports)
    Bf, Cv = np.zeros((n, m)), np.zeros((m, n))
    for k, d in enumerate(st.ports):
        Bf[da, k] = -Mi @ U1.T @ d  # force F resisting extension of the inerter
        Cv[k, da] = d @ U1  # an inerter's incidence lies in range(M)
    # outputs from the vehicle coordinates q = r[:4]: positions P[:4] Wp p, and
    # accelerations U1[:4] a'' (null(M) has no q-component)
    pos = np.zeros((nq, n))
    pos[:, p_] = P[:nq] @ Wp
    acc = U1[:nq] @ A[da]
    Cy, Dy = vehicle.output_rows(pos, acc, U1[:nq] @ E[da])
    Df = np.zeros((Cy.shape[0], m))  # port forces feed the accelerations directly
    Df[:len(body)] = U1[body] @ Bf[da]  # the body's accelerations, the first output rows
    if vehicle.seat is not None:  # seat_acc, the 7th output: the seat node's acceleration
        s_ = st.M.shape[0] - 1
        Cy = np.vstack([Cy, U1[s_] @ A[da]])
        Dy = np.vstack([Dy, U1[s_] @ E[da]])
        Df = np.vstack([Df, U1[s_] @ Bf[da]])
    W = np.zeros((n, n))
    W[da, da] = M11
    W[p_, p_] = Wp.T @ P.T @ st.K @ P @ Wp
    model = NodalModel(A=A, E=E, C=Cy, D=Dy, Bf=Bf, Cv=Cv, inerters=st.inerters, W=W, Df=Df,
                       corners=st.corners)
    position = np.zeros((P.shape[0], n))
    position[:, p_] = P @ Wp
    velocity = P @ np.hstack([x_dot @ Wp, pos_dot])  # r' = P [a; s]'
    return NodeCoordinates(model=model, M=st.M, C=st.C, K=st.K, position=position,
                           velocity=velocity, owners=st.owners)


def _position_basis(Khat: np.ndarray, Pq: np.ndarray) -> np.ndarray:
    """Orthonormal columns spanning the position coordinates that forces or outputs see."""
    rows = np.vstack([Khat / max(np.linalg.norm(Khat), 1e-300),
                      Pq / max(np.linalg.norm(Pq), 1e-300)])
    _, sv, vt = np.linalg.svd(rows, full_matrices=False)
    return vt[sv > POSITION_TOL * sv[0]].T


def observable_basis(A: np.ndarray, C: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Orthonormal rows ``T`` spanning the observable subspace of ``(A, C)``.

    An internal node with inertia but no spring has a free position (eigenvalue 0) that no
    output sees; ``T A T^T`` is then the Hurwitz observable part.  Staircase iteration on
    ``[C; C A; ...]`` with relative rank tolerance ``tol``.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix.
    C : ndarray, shape (p, n)
        Output matrix.
    tol : float, default 1e-9
        Relative singular-value threshold of the rank decisions.

    Returns
    -------
    ndarray, shape (r, n)
        ``T`` with orthonormal rows, ``r`` the dimension of the observable subspace.
    """
    Q = np.linalg.qr(C.T)[0].T
    scale = np.linalg.norm(A, 2)
    while True:
        _, sv, vt = np.linalg.svd(np.vstack([Q, Q @ A / scale]), full_matrices=False)
        Qn = vt[sv > tol * sv[0]]
        if Qn.shape[0] == Q.shape[0]:
            return Qn
        Q = Qn
