"""The half-car of eqs (1)-(4) with a front and a rear strut network, as state space.

Coordinates and signs (NOTES point 1)
-------------------------------------
``q = [z_v, phi, z_f, z_r]``: body bounce at the centre of gravity (m, up positive), pitch
(rad), front and rear wheel (m, up positive).  Eq (4) is kept as printed:
``z_vf = z_v - a phi`` and ``z_vr = z_v + b phi`` (positive ``phi`` lowers the front).
The strut force ``F = Y(s) x'`` acts on the extension ``x = z_v{f,r} - z_{f,r}`` of the
strut; it is positive in tension, i.e. it pulls the body down and the wheel up when the
strut is being stretched.  The equations of motion follow from virtual work (and are
checked by Lagrange in the tests)::

    m_v z_v''  = -F_f - F_r                          (eq 1)
    I_v phi''  =  a F_f - b F_r                      (eq 2 corrected: the paper's sign of
                                                      a F_f - b F_r contradicts eq 4)
    m_f z_f''  =  F_f - k_tf (z_f - z_wf)            (eq 3)
    m_r z_r''  =  F_r - k_tr (z_r - z_wr)

Each strut is realised by :meth:`lti.network.Network.realize` as
``F = beta x'' + d x' + k0 x + C xi`` with ``xi' = A xi + B x'``; ``beta`` enters the mass
matrix, so an inerter directly across the strut couples the body and the wheel.

The state is ``[q, q', xi_f, xi_r]``; inputs are the road elevations under the front and the
rear wheel (m); outputs are, in this order (:data:`OUTPUTS`):

========================  =======  ====================================================
``body_acc``              m/s^2    ``z_v''`` at the centre of gravity
``pitch_acc``             rad/s^2  ``phi''``
``travel_front``          m        ``z_vf - z_f`` (suspension working space)
``travel_rear``           m        ``z_vr - z_r``
``tire_load_front``       N        ``k_tf (z_wf - z_f)`` (dynamic tyre load)
``tire_load_rear``        N        ``k_tr (z_wr - z_r)``
``seat_acc``              m/s^2    ``z_s''``, only with a seat (:class:`lti.vehicle.Seat`)
========================  =======  ====================================================

A seat (seat and driver, mass ``m_s``, on a cushion ``k_s``, ``c_s`` at the body point
``x`` m ahead of the CG, floor ``z_p = z_v - x phi``) adds the states ``z_s, z_s'`` after
the struts' and the cushion's force ``F_s = k_s (z_s - z_p) + c_s (z_s' - z_p')``::

    m_s z_s'' = -F_s,    generalised force on [z_v, phi]: F_s [1, -x]

so the model's outputs are :func:`lti.outputs.raw_columns` of the car: the six, then
``seat_acc`` with a seat.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from . import outputs
from .errors import InputError
from .network import Network, StrutRealization, parse_network
from .suspension import Suspension, as_suspension
from .vehicle import HalfCar, tire_damping_refusal

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    import control

    from .full_car import FullCar
    from .quarter_car import QuarterCar

__all__ = ["OUTPUTS", "HalfCarModel", "build_model", "assemble", "statespace", "anti_roll_ports"]

#: The model's output columns, in order: the raw outputs of the registry
#: (:data:`lti.outputs.RAW`; units by :func:`lti.outputs.unit`).
OUTPUTS = outputs.RAW


@dataclass(frozen=True)
class HalfCarModel:
    """Batched linear half-car: ``x' = A x + E u``, ``y = C x + D u``, ``u = [z_wf, z_wr]``.

    The state is ``[q, q', xi_front, xi_rear]`` (m, rad, m/s, rad/s and the strut
    remainder states); ``N`` is the number of designs.

    Attributes
    ----------
    A : ndarray, shape (N, n, n)
        State matrix (SI units; its blocks are dimensionless, 1/s or 1/s^2).
    E : ndarray, shape (N, n, 2)
        Road-elevation input matrix (inputs in m).
    C : ndarray, shape (N, 6, n), or (N, 7, n) with a seat
        Output matrix of the outputs :data:`OUTPUTS` (SI units), then ``seat_acc`` with a
        seat (:func:`lti.outputs.raw_columns`; a quarter car's three, or four).
    D : ndarray, shape (N, 6, 2), or (N, 7, 2) with a seat
        Direct feed of the road elevations into the outputs (accelerations and tyre
        loads).
    states : tuple of str
        State names: ``z_v, phi, z_f, z_r``, their derivatives ``dz_v ...``, then
        ``xi_front0 ...`` and ``xi_rear0 ...``, then ``z_s, dz_s`` with a seat.
    """

    A: np.ndarray
    E: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple

    @property
    def n_states(self) -> int:
        """Number of states n."""
        return self.A.shape[1]


def build_model(vehicle: HalfCar | QuarterCar | FullCar, front: Network | str,
                front_params: npt.ArrayLike,
                rear: Network | str, rear_params: npt.ArrayLike, *,
                anti_roll: Sequence[tuple] = ()) -> HalfCarModel:
    """Assemble the half-car (or a quarter car) for a batch of designs.

    The vehicle's pieces (:class:`lti.vehicle.HalfCar`, :class:`lti.quarter_car.QuarterCar`,
    :class:`lti.full_car.FullCar`) decide the coordinates, the struts and the outputs: a
    quarter car's model has the coordinates ``[z_b, z_u]``, its one strut (the front
    values), one road input and the outputs ``body_acc``, ``travel``, ``tire_load``
    (``seat_acc`` with a seat); a full car's has seven coordinates, each axle's strut on
    both of its corners, four road inputs and :attr:`lti.full_car.FullCar.outputs`.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The vehicle (masses, geometry, tyres).
    front, rear : Network or str
        Strut networks (a quarter car reads the front one).
    front_params, rear_params : array_like, shape (N, p) or (p,)
        Element values in the order of each network's ``names`` (N/m, N s/m, kg). The values
        are not validated here (see :func:`lti.network.design_batch`).
    anti_roll : sequence of (axle, Network, values), default ()
        A full car's anti-roll networks of the designs
        (:attr:`lti.suspension.Suspension.anti_roll`), values of shape ``(N, q)`` on the
        axle's twist; an axle's network of the design takes the place of the vehicle's bar
        (which must be absent there).

    Returns
    -------
    HalfCarModel
        The ``N`` state-space models, stacked.

    Raises
    ------
    ValueError
        For a malformed network, a wrong number of columns, different numbers of front
        and rear designs, or anti-roll networks on a car without them or beside the
        vehicle's own bar.
    """
    nets = (parse_network(front), parse_network(rear))
    fp = np.atleast_2d(np.asarray(front_params, dtype=float))
    rp = np.atleast_2d(np.asarray(rear_params, dtype=float))
    if fp.shape[0] != rp.shape[0]:
        raise InputError(f"front_params and rear_params must hold the same number of designs, "
                         f"got {fp.shape[0]} and {rp.shape[0]}")
    # each axle's strut as its wheels see it (motion ratio and top mount); a quarter car has
    # one, a full car puts each axle's on both of its corners (``corner_axles``)
    struts = [vehicle.installed(ax, net, p) for ax, net, p in zip(vehicle.axles, nets, (fp, rp))]
    reals = [net.realize(p) for net, p in struts]
    corner = getattr(vehicle, "corner_axles", range(len(struts)))
    return assemble(vehicle, [reals[i] for i in corner],
                    [struts[i][0].expression for i in corner], anti_roll)


def assemble(vehicle: HalfCar | QuarterCar | FullCar, reals: Sequence[StrutRealization],
             labels: Sequence[str], anti_roll: Sequence[tuple] = ()) -> HalfCarModel:
    """The car's state-space models from its struts' realisations at the wheel.

    :func:`build_model`'s second half: a strut given by its admittance instead of a network
    (:func:`lti.network.realize_admittance`) enters here.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The vehicle.
    reals : sequence of StrutRealization
        One per strut (``vehicle.axles``; a full car's ``corners``), as installed at the
        wheel, batched alike (N).
    labels : sequence of str
        The struts' names in messages (network expressions).
    anti_roll : sequence of (axle, Network, values), default ()
        The designs' anti-roll networks (:func:`build_model`).

    Returns
    -------
    HalfCarModel
        The ``N`` state-space models, stacked.
    """
    nq, N, seat = len(vehicle.coordinates), reals[0].beta.shape[0], vehicle.seat
    levers = list(vehicle.levers())
    names = list(_strut_names(vehicle))
    reals = list(reals)
    for axle, network, values in anti_roll_ports(vehicle, anti_roll, N):  # on the twist
        r = network.realize(values)
        if vehicle.tire_dampings.any() and np.any(r.beta):
            raise InputError(f"{axle}_anti_roll {network.expression!r} has an inerter "
                             "acting directly across the axle's twist, and the car's tyres "
                             "are damped: the roll acceleration would take the road's "
                             "velocity directly (unbounded RMS under a random road); put the "
                             "inerter in series with an element, or set the tyre damping to 0")
        reals.append(r)
        levers.append(vehicle.twist_lever(axle))  # type: ignore[union-attr]  # a full car
        names.append(f"arb_{axle}")
    orders = [r.order for r in reals]
    n_car = 2 * nq + sum(orders)
    n = n_car + (0 if seat is None else 2)
    G = [np.outer(g, g) for g in levers]
    Kt, Tw = vehicle.tire_matrices()

    def stamp(field):  # a port quantity of every strut into the coordinates
        return sum(getattr(r, field)[:, None, None] * Gi for r, Gi in zip(reals, G))

    M = vehicle.mass_matrix()[None] + stamp("beta")
    K = Kt[None] + stamp("k0")
    if hasattr(vehicle, "anti_roll_matrix"):  # a full car's bars
        K = K + vehicle.anti_roll_matrix()[None]
    Cd = stamp("d") + vehicle.tire_damping_matrix()[None]
    # generalised force of the remainder states: -g C xi
    Fx = np.concatenate([-g[None, :, None] * r.C[:, None, :] for g, r in zip(levers, reals)],
                        axis=2)
    if seat is not None:  # the cushion between the floor z_p = g_s . q and the seat z_s
        gs = vehicle.point_lever(seat.position)
        K = K + seat.stiffness * np.outer(gs, gs)
        Cd = Cd + seat.damping * np.outer(gs, gs)
    Minv = np.linalg.inv(M)
    q, dq = slice(0, nq), slice(nq, 2 * nq)
    A = np.zeros((N, n, n))
    A[:, q, dq] = np.eye(nq)
    A[:, dq, q] = -Minv @ K
    A[:, dq, dq] = -Minv @ Cd
    A[:, dq, 2 * nq:n_car] = Minv @ Fx
    start = 2 * nq
    for g, r in zip(levers, reals):  # xi' = A xi + B g . q'
        xi = slice(start, start + r.order)
        A[:, xi, dq] = r.B[None, :, None] * g[None, None, :]
        A[:, xi, xi] = r.A
        start += r.order
    if seat is not None:  # states z_s, z_s' last: m_s z_s'' = -F_s, the floor gets +F_s
        zs, vs, ms = n_car, n_car + 1, seat.total_mass
        A[:, dq, zs] = Minv @ (seat.stiffness * gs)
        A[:, dq, vs] = Minv @ (seat.damping * gs)
        A[:, zs, vs] = 1.0
        A[:, vs, q] = seat.stiffness * gs / ms
        A[:, vs, dq] = seat.damping * gs / ms
        A[:, vs, zs], A[:, vs, vs] = -seat.stiffness / ms, -seat.damping / ms
    E = np.zeros((N, n, Tw.shape[1]))
    E[:, dq, :] = Minv @ Tw
    if vehicle.tire_dampings.any():
        _refuse_road_velocity(vehicle, [r.beta for r in reals], labels)
        E += A[:, :, dq] @ (Minv @ vehicle.tire_road_velocity())  # x = x~ + F u: see below
    pos = np.zeros((N, nq, n))
    pos[:, :, q] = np.eye(nq)
    C, D = vehicle.output_rows(pos, A[:, dq, :], E[:, dq, :])
    if seat is not None:  # seat_acc, the last output: z_s''
        C = np.concatenate([C, A[:, None, n_car + 1, :]], axis=1)
        D = np.concatenate([D, E[:, None, n_car + 1, :]], axis=1)
    states = (vehicle.coordinates + tuple(f"d{c}" for c in vehicle.coordinates)
              + tuple(f"xi_{ax}{i}" for ax, o in zip(names, orders) for i in range(o))
              + (() if seat is None else ("z_s", "dz_s")))
    return HalfCarModel(A=A, E=E, C=C, D=D, states=states)


def anti_roll_ports(vehicle: HalfCar | QuarterCar | FullCar, anti_roll: Sequence[tuple],
                    N: int) -> list[tuple]:
    """Every anti-roll network on a full car's axles: the vehicle's own, then the designs'.

    Parameters
    ----------
    vehicle : HalfCar, QuarterCar or FullCar
        The car (only a full car has any).
    anti_roll : sequence of (axle, Network, values)
        The designs' (:attr:`lti.suspension.Suspension.anti_roll`), values ``(N, q)``.
    N : int
        The number of designs.

    Returns
    -------
    list of (axle, Network, ndarray of shape (N, q))
        On the axle's twist (N m/rad, N m s/rad, kg m^2); the vehicle's values repeated for
        every design.

    Raises
    ------
    ValueError
        For anti-roll networks on a car without them, or a design's beside the vehicle's
        own bar on an axle.
    """
    ports = [(axle, s.network, np.broadcast_to(s.vector[None], (N, len(s.vector))))
             for axle, s in getattr(vehicle, "anti_roll_networks", list)()]
    if anti_roll and vehicle.kind != "full":
        raise InputError(f"anti-roll networks are a full car's (the axles' twist); a "
                         f"{vehicle.kind} car has none")
    for axle, _, _ in anti_roll:
        if any(p[0] == axle for p in ports) or getattr(vehicle,
                                                      f"{axle}_anti_roll_stiffness") > 0:
            raise InputError(f"the design's {axle} anti-roll network and the vehicle's {axle} "
                             "bar: give one (set the vehicle's to 0 to tune the design's)")
    return ports + [(axle, net, np.atleast_2d(v)) for axle, net, v in anti_roll]


def _strut_names(vehicle) -> tuple[str, ...]:
    """The struts' names: the axles, or a full car's corners."""
    return getattr(vehicle, "corners", vehicle.axles)


def _refuse_road_velocity(vehicle: HalfCar | QuarterCar | FullCar, betas, labels) -> None:
    """Refuse a tyre damper under a strut with an inertance ``beta`` across its port
    (:func:`lti.vehicle.tire_damping_refusal`)."""
    which = list(getattr(vehicle, "corner_axles", range(len(vehicle.axles))))
    axles = [vehicle.axles[i] for i in which]
    for axle, beta, label, ct in zip(axles, betas, labels, vehicle.tire_dampings[which]):
        if ct > 0 and np.any(beta != 0):  # the key's axle prefix: none on a quarter car
            raise tire_damping_refusal(axle if vehicle.kind != "quarter" else "", label)


def statespace(vehicle: HalfCar, suspension: Suspension | str,
               name: str = "halfcar") -> control.StateSpace:
    """The half-car as a python-control ``StateSpace`` with named signals.

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle (masses, geometry, tyres).
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``, or a
        preset's name for its Table 3 values.
    name : str, default 'halfcar'
        The system's name.

    Returns
    -------
    control.StateSpace
        Inputs ``road_front``, ``road_rear`` (road elevations, m); outputs :data:`OUTPUTS`
        (SI units: m/s^2, rad/s^2, m, N), then ``seat_acc`` with a seat; states as in
        :attr:`HalfCarModel.states`.

    Examples
    --------
    >>> from lti.suspension import Suspension
    >>> values = {"k": 22000.0, "c": 1500.0}
    >>> sys = statespace(HalfCar(), Suspension("k | c", front=values, rear=values))
    >>> sys.nstates, sys.input_labels
    (8, ['road_front', 'road_rear'])
    >>> np.round(np.sort(np.abs(sys.poles()))[::2] / (2 * np.pi), 1)  # natural frequencies, Hz
    array([ 1.2,  1.3, 11. , 11.7])
    """
    import control  # lazy: python-control costs ~0.5 s to import; `check` never needs it

    s = as_suspension(suspension)
    front, rear = s.front, s.rear  # one design (an error for a batch)

    m = build_model(vehicle, front.network, front.vector, rear.network, rear.vector,
                    anti_roll=s.anti_roll)
    return control.ss(m.A[0], m.E[0], m.C[0], m.D[0], inputs=list(vehicle.inputs),
                      outputs=list(outputs.raw_columns(vehicle.seat is not None,
                                                       car=vehicle.kind)),
                      states=list(m.states), name=name)
