"""Unilateral tyre contact and bump stops: the position-dependent forces of a road event, and
the augmented system of a design on an event (:func:`event_system`).

The forces (:class:`ContactLaw`)
--------------------------------
The linear model's tyre is a spring ``k_t`` that pulls as well as pushes.  A real tyre only
pushes: the load on the road is ``max(0, W + d)`` with ``W`` the static wheel load
(:attr:`lti.vehicle.HalfCar.wheel_loads`) and ``d = k_t (z_road - z_wheel)`` the linear
model's dynamic tyre load.  The difference is the force ``F_c = max(0, -(W + d))`` upward
on the wheel, zero while the wheel is on the road and equal to the pull of the linear tyre
spring while it is in the air (the wheel flies under its strut and its weight until ``W +
d`` is positive again: it lands).  The dynamic tyre load on the road is ``d + F_c >= -W``.

A full car has a contact at each of its four wheels and a bump stop on each of its four
struts (:attr:`ContactLaw.wheels`: ``fl, fr, rl, rr``), and a road filter under each
wheel (:func:`event_system`; the event on the wheels of one side or both,
:func:`lti.transient.side_inputs`).

The bump stop is a one-sided spring across the strut: ``F_b = k_b max(0, -x - x_lim)``
pushing the strut apart once its compression ``-x`` (from the static position; ``x`` is
the travel output) exceeds the travel limit ``x_lim``.  :data:`DEFAULT_BUMP_STOP_STIFFNESS`
(300 kN/m) is the secant stiffness of a microcellular polyurethane jounce bumper over its
working stroke, reasoned from what it must do: carry two to three corner loads (the front
strut's static load is 3.2 kN here) within about 25 mm, i.e. 260-400 kN/m, and take up the
corner's kinetic energy at a strut speed of about 1 m/s (``1/2 350 kg (1 m/s)^2 = 175 J``)
within about 30 mm, ``k = 2 E / s^2 = 390 kN/m``.  A real bumper is progressive (soft in
its first millimetres, several times stiffer at the end); a linear one-sided spring with
the secant stiffness keeps its energy and its stroke.

How they are integrated, and the step limit
-------------------------------------------
Both forces are ports of the ETD2 scheme like the inerters' (:mod:`.integrator`): the first
four ports of an event system, force ``F`` entering the state as ``Bf F`` and "velocity"
``Cv x`` the quantity the law reads (``d`` for the contacts, the travel ``x`` for the bump
stops), integrated by the same explicit remainder (their linear part is zero: in contact and
off the stop the scheme is the exact linear flow).  The alternative, switching between the
step matrices with and without the tyre spring (as the friction slope levels do), would
integrate a flight exactly but needs a matrix set per contact state; the explicit
remainder's loop gain is small instead: ``|Cv G0|`` times the law's slope (1 for the contact,
``k_b`` for the stop) is about ``(omega h)^2 / 2`` with ``omega^2 = k_t / m_wheel`` (``k_b /
m_wheel``): 0.01 for a 200 kN/m tyre on 40 kg and 0.015 for the default stop at ``h = 2 ms``.
It is computed for every design and step and refused above :data:`CONTACT_GAIN_MAX`.  What
limits the step is accuracy, not stability: a lift-off, a landing or a stop contact inside
a step is a kink of the remainder, which the scheme's linear-in-time remainder does not
resolve.  Measured against ``scipy.integrate.solve_ivp`` (``tests/test_nonlinear_events.py``:
an 8 cm bump at 8 m/s, three flights of each wheel, fluid inerters), the largest output
error is 1.8e-3 / 4.6e-4 / 9.1e-5 / 1.7e-5 of the peaks at steps of 2 / 1 / 0.5 / 0.25 ms
(second order through the kinks), the lift-off and landing times within 2.1e-5 s and the
landing loads within 9e-5 at 1 ms, the bump-stop force within 1.5e-5 and its contact time
within 3.5e-6 s.  :data:`nonlinear.events.EVENT_STEP_MAX` (1 ms) is the default largest
step for that reason.

The system (:func:`event_system`)
---------------------------------
The node-level model of :mod:`nonlinear.model`, then (optionally) the ISO 2631-1 weighting
filters (:func:`lti.comfort.append_weighted`, driven by the body and pitch accelerations
including the ports' direct feed), then the two road filters (:func:`lti.norm.augment_arrays`;
a full car's four, one under each wheel).
A generalised force ``f`` on the vehicle coordinates ``q`` enters the node states as ``Bq f``
with ``Bq = (V^T M V)^+ V_q^T`` (``V`` the node velocity map of
:func:`lti.nodal.node_coordinates`, ``M`` its mass matrix: the Lagrange equations of the
reduced coordinates, whose kinetic energy is ``1/2 x^T V^T M V x``); a contact pushes its
wheel (``f = e_wheel F_c``) and a stop extends its strut (``f = g F_b``, ``g`` the strut's
lever vector of :meth:`lti.vehicle.HalfCar.levers`).  The same ``V`` gives the direct feed
of every port force into the body and pitch accelerations (``q'' = V_q x'``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lti import outputs
from lti.comfort import append_weighted
from lti.nodal import node_coordinates
from lti.norm import augment_arrays

from ..asymmetric_damper import damper_ports
from ..model import build_fluid_model
from .case import Case
from .integrator import Discrete, System

__all__ = ["ContactLaw", "EventSystem", "event_system", "PORTS", "N_PORTS",
           "DEFAULT_BUMP_STOP_STIFFNESS", "MAX_BUMP_STOP_STIFFNESS", "CONTACT_GAIN_MAX",
           "contact_gains"]

#: The contact ports of a half car's event system, first in its port order (a full car's
#: are per corner: :attr:`ContactLaw.ports`).
PORTS = ("contact_front", "contact_rear", "bump_stop_front", "bump_stop_rear")
#: Number of a half car's contact ports.
N_PORTS = len(PORTS)
#: Default bump-stop stiffness, N/m (module docstring: a polyurethane jounce bumper).
DEFAULT_BUMP_STOP_STIFFNESS = 3.0e5
#: Stiffest bump stop accepted, N/m (a steel stop is about 1e8; beyond, a rigid limit).
MAX_BUMP_STOP_STIFFNESS = 1.0e9
#: Largest explicit loop gain ``|Cv G0| * slope`` of a contact or bump-stop port accepted.
CONTACT_GAIN_MAX = 0.5
#: Relative singular value below which the reduced kinetic-energy matrix counts as null.
_PINV_RCOND = 1e-10


@dataclass(frozen=True, eq=False)
class ContactLaw:
    """The force laws of the contact ports (module docstring).

    Attributes
    ----------
    static_load : ndarray, shape (w,)
        Static load ``W`` of each wheel, N: the front and the rear one, or a full car's
        four (fl, fr, rl, rr).
    unilateral : bool
        The tyre only pushes (False: the linear, bilateral tyre; the contact forces are zero).
    travel_limit : float or None
        Compression from the static position at which the bump stop engages, m (None: no
        bump stop).
    bump_stop_stiffness : float
        ``k_b``, N/m.
    wheels : tuple of str
        The wheels' names, in the order of ``static_load`` (``"front"``, ``"rear"``, or a
        full car's corners).
    """

    static_load: np.ndarray
    unilateral: bool = True
    travel_limit: float | None = None
    bump_stop_stiffness: float = DEFAULT_BUMP_STOP_STIFFNESS
    wheels: tuple = ("front", "rear")

    @property
    def ports(self) -> tuple[str, ...]:
        """The contact ports' names: each wheel's contact, then each strut's bump stop."""
        return (*(f"contact_{w}" for w in self.wheels),
                *(f"bump_stop_{w}" for w in self.wheels))

    @property
    def n_ports(self) -> int:
        """Number of contact ports, ``2 w``."""
        return 2 * len(self.wheels)

    @property
    def slopes(self) -> np.ndarray:
        """Largest ``|dF/dv|`` of each port's law (1 per contact, ``k_b`` per stop; 0 off)."""
        c = 1.0 if self.unilateral else 0.0
        b = self.bump_stop_stiffness if self.travel_limit is not None else 0.0
        return np.repeat([c, b], len(self.wheels))

    def forces(self, v: np.ndarray) -> np.ndarray:
        """Evaluate the port forces from what the laws read.

        Parameters
        ----------
        v : ndarray, shape (..., 2 w)
            The linear dynamic tyre loads ``d`` (N) and the strut travels ``x`` (m), each in
            the order of :attr:`wheels`.

        Returns
        -------
        ndarray, shape (..., 2 w)
            Contact forces ``max(0, -(W + d))`` and bump-stop forces ``k_b max(0, -x -
            x_lim)``, N (zero for a law that is off).

        Examples
        --------
        >>> import numpy as np
        >>> from nonlinear.simulator.contact import ContactLaw
        >>> law = ContactLaw(np.array([3000.0, 2500.0]), travel_limit=0.05)
        >>> law.forces(np.array([-3500.0, 100.0, -0.06, 0.0])).round(1).tolist()
        [500.0, 0.0, 3000.0, 0.0]
        """
        f = np.zeros(v.shape)
        w = len(self.wheels)
        if self.unilateral:
            np.maximum(-self.static_load - v[..., :w], 0.0, out=f[..., :w])
        if self.travel_limit is not None:
            np.maximum(-self.travel_limit - v[..., w:], 0.0, out=f[..., w:])
            f[..., w:] *= self.bump_stop_stiffness
        return f


@dataclass(frozen=True, eq=False)
class EventSystem:
    """A design's augmented system on a road event.

    Attributes
    ----------
    system : System
        Ports: the contact law's (:attr:`ContactLaw.ports`; a half car's :data:`PORTS`), then
        the inerters of the fluid model, then (with ``damper_asymmetry != 1``) every damper
        (:mod:`nonlinear.asymmetric_damper`).
    feed : ndarray, shape (p, 2 w + m)
        Direct feed of the port forces into the outputs: the body's accelerations
        (and the contacts' share of the dynamic tyre loads, 1).
    linear_A : ndarray, shape (n', n')
        The linear part without the road filters (vehicle and weighting states), for the
        decay and the ringing modes (:func:`lti.transient.mode_summary`).
    names : tuple of str
        The outputs, in the order of :func:`lti.outputs.solved_columns` (or the six raw).
    """

    system: System
    feed: np.ndarray
    linear_A: np.ndarray
    names: tuple


def _force_inputs(case: Case, m) -> tuple[np.ndarray, np.ndarray]:
    """Node-state inputs (n, 2 w) of the contact ports (each wheel's contact, then each
    strut's stop) and the body rows of ``V`` (heave and pitch, and a full car's roll)."""
    parallel = {(ax, nm): p.c2 for (ax, nm, _), p in zip(m.inerters, m.fluid)}
    v = case.vehicle
    nc = node_coordinates(v, case.front, case.rear, parallel, case.suspension.anti_roll)
    V, nq = nc.velocity, len(v.coordinates)
    Bq = np.linalg.pinv(V.T @ nc.M @ V, rcond=_PINV_RCOND, hermitian=True) @ V[:nq].T
    body = nq - len(v.wheels)
    return (np.column_stack([*(Bq[:, w] for w in v.wheels), *(Bq @ g for g in v.levers())]),
            V[0:body])


def event_system(case: Case, weighted: bool = False, point: float | None = None) -> EventSystem:
    """The augmented system of a case on a road event (module docstring).

    Parameters
    ----------
    case : Case
        The design; its road sets only the road filters' pole and gain (the event drives
        them, :class:`~.road_input.EventRoad`); ``independent`` must be True (each wheel's
        input is its own).
    weighted : bool
        Append the ISO 2631-1 weighting filters (``body_acc_wk``, ``pitch_acc_we``).
    point : float, optional
        Body point ``x`` m ahead of the CG for ``point_acc_wk`` (implies ``weighted``).

    Returns
    -------
    EventSystem
    """
    m = build_fluid_model(case.vehicle, case.suspension, case.fluid)
    Bc, Vb = _force_inputs(case, m)
    Bd, Cd, ca = np.zeros((m.n_states, 0)), np.zeros((0, m.n_states)), np.zeros(0)
    if case.damper_asymmetry != 1.0:
        ports = damper_ports(case.vehicle, case.suspension, case.parallel,
                             case.damper_asymmetry)
        Bd, Cd, ca = ports.Bf, ports.Cv, ports.ca
    Bp = np.hstack([Bc, m.Bf, Bd])
    mi, v = Bp.shape[1], case.vehicle
    names = outputs.raw_columns(car=v.kind)
    wheels = wheel_names(v)
    travel = [names.index(n) for n in outputs.per_axle("travel", v.kind)]
    load = [names.index(n) for n in outputs.per_axle("tire_load", v.kind)]
    feed = np.zeros((len(names), mi))
    feed[0:Vb.shape[0]] = Vb @ Bp  # the body's accelerations
    feed[load, range(len(wheels))] = 1.0  # the contacts' share of the load on the road
    A, E, C, D = m.A[None], m.E[None], m.C[None], m.D[None]
    weighted = weighted or point is not None
    if weighted:
        names = outputs.solved_columns(point, car=v.kind)
        cols = np.hstack([Bp, np.zeros((Bp.shape[0], mi % 2))])  # pairs of force inputs
        dcols = np.hstack([feed, np.zeros((feed.shape[0], mi % 2))])
        parts = [append_weighted(A, cols[None, :, j:j + 2], C, dcols[None, :, j:j + 2],
                                 case.vehicle, point) for j in range(0, cols.shape[1], 2)]
        Bp = np.concatenate([p[1][0] for p in parts], axis=1)[:, :mi]
        feed = np.concatenate([p[3][0] for p in parts], axis=1)[:, :mi]
        A, E, C, D = append_weighted(A, E, C, D, case.vehicle, point)
    if v.kind == "full":  # a road filter per wheel: the left track's pair, then the right's
        Aa, B1, B2, Cy = _wheel_roads(A[0], E[0], C[0], D[0], case.road.pole(case.speed),
                                      case.road.gain(case.speed))
        n_parts = 2
    else:
        Aa, B1, B2, Cy = (a[0] if a.ndim == 3 else a for a in
                          augment_arrays(A, E, C, D, case.road, case.speed))
        B1, B2, n_parts = np.ravel(B1), np.ravel(B2), 1
    n0, nc = A.shape[1], 2 * len(wheels)
    Bf = np.zeros((Aa.shape[0], mi))
    Bf[:n0] = Bp
    Cv = np.zeros((mi, Aa.shape[0]))
    Cv[:len(wheels)], Cv[len(wheels):nc] = Cy[load], Cy[travel]  # tyre loads, strut travels
    Cv[nc:, :m.n_states] = np.vstack([m.Cv, Cd])
    zero = np.zeros(nc + ca.size)
    c1 = np.concatenate([zero[:nc], [p.c1 for p in m.fluid], zero[nc:]])
    f0 = np.concatenate([zero[:nc], [p.f0 for p in m.fluid], zero[nc:]])
    cas = np.concatenate([np.zeros(nc + len(m.fluid)), ca]) if ca.size else None
    system = System(Aa, B1, B2, Cy, Bf, Cv, c1, f0, n0, case.road.pole(case.speed), 0,
                    case.tau, True, m, cas, parts=n_parts)
    return EventSystem(system=system, feed=feed, linear_A=A[0], names=tuple(names))


#: A full car's wheels in the order of its event system's road filters: each track's front
#: and rear wheel (the two parts of :class:`~.integrator.System`), left then right.
WHEEL_ROADS = (0, 2, 1, 3)


def wheel_names(vehicle) -> tuple[str, ...]:
    """The wheels of a car's event system: ``("front", "rear")`` or a full car's corners
    (the registry's per-axle suffixes, :data:`lti.outputs.AXLE_SUFFIXES`)."""
    return tuple(s.lstrip("_") for s in outputs.AXLE_SUFFIXES[vehicle.kind])


def _wheel_roads(A, E, C, D, alpha, sigma) -> tuple:
    """A full car's model with a road filter ``z' = -alpha z + sigma w`` under each wheel, the
    filters in :data:`WHEEL_ROADS` order: an event drives each to its wheel's elevation."""
    n = A.shape[0]
    N = n + 4
    Aa, B1, B2 = np.zeros((N, N)), np.zeros((N, 2)), np.zeros((N, 2))
    Aa[:n, :n] = A
    Ca = np.zeros((C.shape[0], N))
    Ca[:, :n] = C
    for k, wheel in enumerate(WHEEL_ROADS):  # state n + k is that wheel's road
        Aa[:n, n + k], Ca[:, n + k] = E[:, wheel], D[:, wheel]
        Aa[n + k, n + k] = -alpha
        (B1 if k % 2 == 0 else B2)[n + k, k // 2] = sigma
    return Aa, B1, B2, Ca


def contact_gains(disc: Discrete, law: ContactLaw) -> np.ndarray:
    """Compute the explicit loop gains ``|diag(Cv G0)| * slope`` of the contact ports.

    Parameters
    ----------
    disc : Discrete
        Step matrices of an event system (the contact ports first).
    law : ContactLaw
        The contact laws (their :attr:`ContactLaw.slopes`).

    Returns
    -------
    ndarray, shape (2 w,)
        The gains of the :attr:`ContactLaw.ports`, dimensionless (refused above
        :data:`CONTACT_GAIN_MAX` by the caller).
    """
    n = law.n_ports
    g = np.abs(np.einsum("ij,ji->i", disc.Cv[:n], disc.G0[:, :n]))
    return g * law.slopes
