"""Vibration modes of a design: frequency or time constant, damping ratio, and what moves.

The modes are the eigenvalues ``lambda`` of the design's linear model, the half-car with
its two struts and without the road filter: the state matrix of
:func:`lti.norm.design_arrays` (the port-admittance model of :func:`lti.model.build_model`
for small struts, the observable part of the node-level model of :mod:`lti.nodal` for
large ones), one batched eigen-decomposition for a batch of designs.  Each mode is
reported as

* an *oscillatory* mode (a complex-conjugate pair, listed once, by its member with
  ``Im(lambda) > 0``): natural frequency ``omega = |lambda|`` (rad/s; Hz at the command
  line) and damping ratio ``zeta = -Re(lambda) / |lambda|`` (``zeta <= 0``: undamped or
  unstable, reported as it is);
* a *real* mode (a real eigenvalue: an overdamped or first-order relaxation): no
  frequency, but its time constant ``tau = 1 / |lambda|`` (s), the time in which it decays
  by ``1/e`` (``zeta = 1``; ``zeta = -1`` for a growing one); a zero eigenvalue, a rigid
  drift without static stiffness, has ``omega = 0``, ``zeta = 0`` and ``tau = inf``
  (below :data:`ZERO_TOL` times the largest ``|lambda|`` an eigenvalue is rounding noise
  of 0 and is reported as 0);
* sorted by ``omega``;
* only the modes the vehicle sees: a mode that moves no vehicle coordinate (the free
  velocity of a node between two inerters, say) exerts no strut force, so the road can
  neither excite it nor see it; it is left out (:data:`HIDDEN_TOL`).

Classification by kinetic energy: where the motion is
------------------------------------------------------
A mode is classified by where its motion is, measured by its kinetic energy: each degree
of freedom's share of the mode's kinetic energy ``T = 1/2 v^H M v`` (``v`` the velocity
amplitudes of the mode, ``M`` the mass matrix of the mechanical degrees of freedom,
inerters included).  The shares, in the order of :data:`MODE_KINDS`, are::

    bounce       1/2 m_v |z_v'|^2        pitch       1/2 I_v |phi'|^2
    wheel_front  1/2 m_f |z_f'|^2        wheel_rear  1/2 m_r |z_r'|^2
    internal     sum over the inerters of 1/2 b |v_b|^2  (v_b: the velocity across the
                                                          inerter, its flywheel's motion)

and, for a car with a seat (:class:`lti.vehicle.Seat`), ``seat 1/2 m_s |z_s'|^2`` (the seat
and its driver on the cushion), each over their sum ``T``, so every share is non-negative
and a mode's shares add up to 1 (five shares without a seat, six with one).  The inerters'
kinetic energy counts as ``internal`` (the motion of the struts' flywheels), wherever the
inerter sits; the strain energy of springs decides nothing.  A mode is labelled by the
largest of four groups, the body (``bounce + pitch``), either wheel, and ``internal`` (five
with the ``seat``); a body mode is ``bounce`` or ``pitch`` by the larger of its two
shares.  The seat's mode (the seat bouncing on its cushion, about ``sqrt(k_s/m_s)``) is
labelled ``seat``; a body mode keeps its label as long as the body holds more of its kinetic
energy than the seat.  A node between a spring and a damper in series has no mass and so no
kinetic energy: a relaxation of such a node is labelled by the masses it moves.

How the velocities are found: the vehicle coordinates ``q = [z_v, phi, z_f, z_r]`` of a
mode follow from its travel and tyre-load outputs (``travel = z_v{f,r} - z_{f,r}``,
``tire_load = -k_t z_{f,r}``, so for any realisation of the model), and the internal nodes
of each strut from its node equations at ``s = lambda``, and the seat's displacement from
its acceleration output, ``z_s = seat_acc / lambda^2`` (the floor's, ``z_v - x phi``, at
``lambda = 0``, where the cushion carries no force): ``(lambda^2 B + lambda C + K)
r = 0`` on the internal nodes, with the strut's terminals moving as ``q`` says (``B``,
``C``, ``K`` stamped from the netlist of :meth:`lti.network.Network.netlist`).  The
velocity of every node is ``lambda r``; ``|lambda|^2`` cancels from the shares, so a zero
eigenvalue is shared by its mass-weighted displacement the same way.

The body modes
--------------
The *bounce mode* is the oscillatory mode with the largest bounce share (the mode in which
the body bounces most), provided that share is at least :data:`BODY_DOMINANT_SHARE` of the
largest bounce share of any mode, real ones included; the *pitch mode* likewise.  It is
usually the mode labelled ``bounce``; in an inerter-heavy strut it may be one labelled
``internal`` (the inerters hold most of its kinetic energy, but the body bounces in it more
than in any other mode) and it may be the same mode as the pitch mode (a coupled
bounce-pitch mode).  When no oscillatory mode qualifies, the body's bounce does not
oscillate (an overdamped body, whose bounce share lies in real modes): the bounce mode is
*absent*, its damping ratio is taken as 1 and its frequency as 0.  Their frequencies and
damping ratios are the outputs ``bounce_frequency``, ``pitch_frequency`` (Hz),
``bounce_damping_ratio`` and ``pitch_damping_ratio`` of :mod:`lti.outputs`.

The least damped body mode
--------------------------
The body can ring in a mode that is neither of these: in an inerter-heavy strut a lightly
damped mode may hold most of its kinetic energy in the inerters and still move the body,
while a better-damped one holds the body's largest share (issue 23 item 6's design: its
0.683 Hz mode holds 24 % of its kinetic energy in pitch at zeta 0.032, the pitch mode is
the 1.79 Hz one, 28 %, at zeta 0.34).  A mode *involves the body* when it oscillates and
bounce or pitch holds at least :data:`BODY_MODE_SHARE` (20 %) of its kinetic energy; the
bounce and the pitch mode involve it too.  The *least damped body mode* is the least damped
of the modes that involve the body (the lower frequency on a tie); its damping ratio is the
output ``body_damping_ratio``, the guard against a ringing body whatever the mode's label
(1 when no mode involves the body: an overdamped body).

Why 20 %: a mode's kinetic energy is shared by five groups (:data:`MODE_KINDS`); a degree of
freedom that holds at least 1/5 holds at least its share of an even split, so it moves
visibly in that mode (a seat is a sixth group; the threshold stays 20 %).  The wheel hops
hold 1-4 % of their kinetic energy in bounce or pitch and the inerters' own modes (S2's 0.17
Hz) under 1 %, so they never count; the audit's ringing modes hold 22-28 % (S3b's 0.552 Hz,
zeta 0.043: bounce 22 %; item 6's 0.587 Hz, zeta 0.015: bounce 28 %, and 0.683 Hz, zeta
0.032: pitch 24 %) and do.

:meth:`Modes.body_mode`, :meth:`Modes.least_damped_body_mode` and
:meth:`Modes.body_involved` give these for one design; :func:`body_modes_batch` for a batch
of designs, vectorised.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import outputs
from .errors import InputError
from .model import anti_roll_ports
from .network import Network, design_batch
from .norm import design_arrays
from .suspension import Suspension, as_suspension
from .vehicle import HalfCar

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    from .quarter_car import QuarterCar

__all__ = ["Modes", "BodyModes", "modes", "modes_batch", "body_modes_batch", "MODE_KINDS",
           "BODY_DOFS", "BODY_MODE_SHARE", "BODY_DOMINANT_SHARE", "QUARTER_MODE_KINDS",
           "QUARTER_BODY_DOFS", "FULL_MODE_KINDS", "FULL_BODY_DOFS", "WARP_SHARE", "WARP_ROLL",
           "vocabulary"]

#: Mode labels: the four vehicle coordinates, then the struts' inerters and internal nodes,
#: then a seat (:class:`lti.vehicle.Seat`; a car without one has the first five only).
MODE_KINDS = ("bounce", "pitch", "wheel_front", "wheel_rear", "internal", "seat")
#: The body's degrees of freedom, whose modes are outputs (in this order).
BODY_DOFS = ("bounce", "pitch")
#: An oscillatory mode involves the body (a candidate of the least damped body mode, the
#: output body_damping_ratio) when bounce or pitch holds at least this share of its kinetic
#: energy: 1/5, an even split over the five groups of MODE_KINDS.
BODY_MODE_SHARE = 0.2
#: An oscillatory mode is the body's bounce (pitch) mode only if its bounce (pitch) share is
#: at least this fraction of the largest bounce (pitch) share of any mode.
BODY_DOMINANT_SHARE = 0.5
#: |lambda| relative to the largest below which an eigenvalue is taken as exactly 0 (the
#: rounding noise of a rigid drift, which would otherwise read as zeta = +-1).
ZERO_TOL = 1e-12
#: A mode whose unit eigenvector moves the (row-normalised) travel and tyre-load outputs by
#: at most this moves no vehicle coordinate: hidden, left out.
HIDDEN_TOL = 1e-9

@dataclass(frozen=True)
class Modes:
    """The modes of one design, sorted by natural frequency.

    Attributes
    ----------
    eigenvalue : ndarray, shape (m,), complex
        ``lambda`` (1/s), one per conjugate pair (``Im >= 0``).
    omega : ndarray, shape (m,)
        Natural frequency ``|lambda|``, rad/s (for a real mode: ``1 / time_constant``).
    zeta : ndarray, shape (m,)
        Damping ratio ``-Re(lambda)/|lambda|`` (0 for ``lambda = 0``; 1 for a decaying
        real mode).
    kind : tuple of str, length m
        One of :data:`MODE_KINDS`, by the kinetic-energy shares (module docstring).
    shares : ndarray, shape (m, 5), or (m, 6) for a car with a seat
        Kinetic-energy shares in the order of :data:`MODE_KINDS` (the first five without a
        seat); each row sums to 1.
    labels : tuple of str, default MODE_KINDS
        The share columns' names: :data:`MODE_KINDS` (``seat`` only with one), or a quarter
        car's :data:`QUARTER_MODE_KINDS`.
    dofs : tuple of str, default BODY_DOFS
        The body's degrees of freedom: bounce and pitch, or a quarter car's bounce.
    """

    eigenvalue: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray
    kind: tuple
    shares: np.ndarray
    labels: tuple = MODE_KINDS
    dofs: tuple = BODY_DOFS

    def __len__(self) -> int:
        return len(self.kind)

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequency ``omega / 2 pi`` of each mode, Hz, shape (m,)."""
        return self.omega / (2 * math.pi)

    @property
    def oscillatory(self) -> np.ndarray:
        """Whether each mode oscillates (a complex pair), bool array (m,)."""
        return self.eigenvalue.imag > 0

    @property
    def time_constant(self) -> np.ndarray:
        """``1/|lambda|`` of each real mode, s.

        ``inf`` for ``lambda = 0`` (a drift, which never decays); NaN for an oscillatory
        mode, which has a frequency instead.
        """
        with np.errstate(divide="ignore"):
            tau = 1.0 / self.omega
        return np.where(self.oscillatory, np.nan, tau)

    def of_kind(self, kind: str) -> np.ndarray:
        """Indices of the modes labelled ``kind``.

        Parameters
        ----------
        kind : str
            One of :data:`MODE_KINDS`.

        Returns
        -------
        ndarray of int
            Indices into the mode arrays, in order of natural frequency (empty when no mode
            has that label).

        Raises
        ------
        ValueError
            If ``kind`` is not one of :data:`MODE_KINDS`.
        """
        if kind not in self.labels:
            raise InputError(f"kind must be one of {', '.join(self.labels)}, got {kind!r}")
        return np.array([i for i, k in enumerate(self.kind) if k == kind], dtype=int)

    def body_mode(self, dof: str) -> int | None:
        """Index of the body's bounce or pitch mode (module docstring), or None.

        Parameters
        ----------
        dof : {"bounce", "pitch"}
            The body's degree of freedom.

        Returns
        -------
        int or None
            Index into the mode arrays of the oscillatory mode with the largest ``dof``
            share; None when the body's motion in ``dof`` does not oscillate (no
            oscillatory mode holds at least :data:`BODY_DOMINANT_SHARE` of the largest
            share of it).

        Raises
        ------
        ValueError
            If ``dof`` is not one of :data:`BODY_DOFS`.
        """
        if dof not in self.dofs:
            raise InputError(f"dof must be one of {', '.join(self.dofs)}, got {dof!r}")
        j, found = _body_mode(self.eigenvalue[None], self.shares[None],
                              np.ones((1, len(self)), bool), self.labels.index(dof))
        return int(j[0]) if found[0] else None

    def body_involved(self) -> np.ndarray:
        """Indices of the modes that involve the body (module docstring).

        Returns
        -------
        ndarray of int
            Indices into the mode arrays, in order of natural frequency: the oscillatory
            modes in which bounce or pitch holds at least :data:`BODY_MODE_SHARE` of the
            kinetic energy, and the bounce and the pitch mode.
        """
        return np.flatnonzero(self._least()[2][0])

    def least_damped_body_mode(self) -> int | None:
        """Index of the least damped body mode, or None.

        The module docstring defines it; the output ``body_damping_ratio`` is its damping
        ratio.

        Returns
        -------
        int or None
            The least damped of :meth:`body_involved` (the lower frequency on a tie); None
            when no mode involves the body (an overdamped body).
        """
        j, found, _ = self._least()
        return int(j[0]) if found[0] else None

    def _least(self):
        return _least_damped(self.eigenvalue[None], self.shares[None],
                             np.ones((1, len(self)), bool),
                             tuple(self.labels.index(d) for d in self.dofs))


@dataclass(frozen=True)
class BodyModes:
    """The body's bounce, pitch and least damped modes of designs (:func:`body_modes_batch`).

    Columns in the order of :data:`BODY_DOFS` (bounce, pitch).

    Attributes
    ----------
    omega : ndarray, shape (N, 2)
        Natural frequency of the bounce and the pitch mode, rad/s (0 where absent).
    zeta : ndarray, shape (N, 2)
        Their damping ratios (1 where absent: the body's motion does not oscillate).
    share : ndarray, shape (N, 2)
        The mode's kinetic-energy share of bounce (of pitch); 0 where absent.
    found : ndarray of bool, shape (N, 2)
        Whether the mode exists (an oscillatory mode qualifies).
    least_omega : ndarray, shape (N,)
        Natural frequency of the least damped body mode (module docstring), rad/s (0 where
        absent).
    least_zeta : ndarray, shape (N,)
        Its damping ratio, the output ``body_damping_ratio`` (1 where absent: no mode
        involves the body).
    least_share : ndarray, shape (N, 2)
        Its kinetic-energy shares of bounce and of pitch (0 where absent).
    least_found : ndarray of bool, shape (N,)
        Whether some mode involves the body.
    """

    omega: np.ndarray
    zeta: np.ndarray
    share: np.ndarray
    found: np.ndarray
    least_omega: np.ndarray
    least_zeta: np.ndarray
    least_share: np.ndarray
    least_found: np.ndarray

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequencies of the bounce and the pitch mode, Hz, shape (N, 2).

        0 where a mode is absent.
        """
        return self.omega / (2 * math.pi)

    @property
    def least_frequency_hz(self) -> np.ndarray:
        """Natural frequency of the least damped body mode, Hz, shape (N,).

        0 where there is none.
        """
        return self.least_omega / (2 * math.pi)


# ---------------------------------------------------------------------------------------
# the batched computation


def _strut_layout(net: Network) -> tuple[int, list]:
    """``(number of nodes, [(kind, column of the value, node_i, node_j)])`` of a strut, nodes
    0 (top) and 1 (bottom) its terminals, 2... its internal nodes."""
    count = [2]

    def new_node():
        count[0] += 1
        return count[0] - 1

    els = [(el.kind, net.names.index(el.name), i, j) for el, i, j in net.netlist(0, 1, new_node)]
    return count[0], els


def _solve(K: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``K x = rhs`` for stacks of small systems; least squares where ``K`` is singular (a
    node that no element loads at this ``lambda``, e.g. between an inerter and a damper at
    ``lambda = 0``)."""
    try:
        return np.linalg.solve(K, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        flat_k, flat_r = K.reshape(-1, *K.shape[-2:]), rhs.reshape(-1, rhs.shape[-1])
        out = np.array([np.linalg.lstsq(k, r, rcond=None)[0] for k, r in zip(flat_k, flat_r)])
        return out.reshape(rhs.shape)


def _inerter_energy(net: Network, params: np.ndarray, lam: np.ndarray, top: np.ndarray,
                    bottom: np.ndarray) -> np.ndarray:
    """``sum b |r_i - r_j|^2`` over a strut's inerters (k, n): its node displacements ``r``
    from its terminals' (k, n) by the node equations at ``s = lambda`` (k, n)."""
    n_nodes, els = _strut_layout(net)
    inerters = [(c, i, j) for kind, c, i, j in els if kind == "b"]
    if not inerters:
        return np.zeros(lam.shape)
    r = np.zeros((*lam.shape, n_nodes), complex)
    r[..., 0], r[..., 1] = top, bottom
    if n_nodes > 2:
        factor = {"b": lam ** 2, "c": lam, "k": np.ones_like(lam)}
        Kd = np.zeros((*lam.shape, n_nodes, n_nodes), complex)
        for kind, c, i, j in els:
            d = np.zeros(n_nodes)
            d[i], d[j] = 1.0, -1.0
            Kd += (params[:, c, None] * factor[kind])[..., None, None] * np.outer(d, d)
        r[..., 2:] = _solve(Kd[..., 2:, 2:], -np.einsum("...ij,...j->...i", Kd[..., 2:, :2],
                                                         r[..., :2]))
    energy = np.zeros(lam.shape)
    for c, i, j in inerters:
        energy = energy + params[:, c, None] * np.abs(r[..., i] - r[..., j]) ** 2
    return energy


#: A quarter car's mode labels (:class:`lti.quarter_car.QuarterCar`): its two coordinates,
#: the strut's inerters and internal nodes, then a seat.
QUARTER_MODE_KINDS = ("bounce", "wheel", "internal", "seat")
#: A quarter car's body degree of freedom.
QUARTER_BODY_DOFS = ("bounce",)
#: A full car's mode labels (:class:`lti.full_car.FullCar`): the body's heave, pitch and
#: roll, each axle's wheel hop (both wheels in phase) and tramp (in opposition: the
#: wheels' roll), the struts' inerters and internal nodes, then a seat (none yet).  The
#: left and right wheel of an axle have equal masses, so the hop and tramp coordinates
#: ``(z_l +- z_r)/sqrt 2`` split the wheels' kinetic energy exactly.  A tramp mode with at
#: least :data:`WARP_SHARE` of its energy in each axle's tramp and less than
#: :data:`WARP_ROLL` in the body's roll is labelled ``warp``: the front and the rear
#: wheels tramp in opposition, the car's diagonal motion, whose roll moments on the body
#: cancel (in phase they roll the body: that mode stays a tramp).
FULL_MODE_KINDS = ("heave", "pitch", "roll", "hop_front", "tramp_front", "hop_rear",
                   "tramp_rear", "internal", "seat")
#: Share of its kinetic energy in each axle's tramp above which a tramp mode is ``warp``.
WARP_SHARE = 0.25
#: Largest roll share of a warp mode.
WARP_ROLL = 0.01
#: A full car's body degrees of freedom.
FULL_BODY_DOFS = ("heave", "pitch", "roll")
#: The outputs whose rows give the vehicle coordinates of a mode: each strut's travel, then
#: each strut's tyre load.
_ROW_NAMES = {"half": ("travel_front", "travel_rear", "tire_load_front", "tire_load_rear"),
              "quarter": ("travel", "tire_load"),
              "full": (*outputs.per_axle("travel", "full"),
                       *outputs.per_axle("tire_load", "full"))}


def vocabulary(vehicle: HalfCar | QuarterCar) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """A vehicle model's mode labels and its body's degrees of freedom.

    Parameters
    ----------
    vehicle : HalfCar or lti.quarter_car.QuarterCar
        The car (its ``kind``).

    Returns
    -------
    kinds, dofs : tuple of str
        :data:`MODE_KINDS` and :data:`BODY_DOFS` for the half car;
        :data:`QUARTER_MODE_KINDS` and :data:`QUARTER_BODY_DOFS` for a quarter car.
    """
    from .quarter_car import check_vehicle  # lazy: a vehicle model beside the half car

    kind = check_vehicle(vehicle).kind
    if kind == "half":
        return MODE_KINDS, BODY_DOFS
    if kind == "full":
        return FULL_MODE_KINDS, FULL_BODY_DOFS
    return QUARTER_MODE_KINDS, QUARTER_BODY_DOFS


def _rows(vehicle) -> list[int]:
    raw = outputs.raw_columns(car=vehicle.kind)
    return [raw.index(n) for n in _ROW_NAMES[vehicle.kind]]


def _coordinates(vehicle, C: np.ndarray, X: np.ndarray):
    """``(energy, ends, floor)``: the kinetic energy of each vehicle coordinate (k, n, nq)
    of the eigenvectors X (k, n_states, n), each strut's (top, bottom) displacements at the
    wheel, and the body's displacement under the seat, from the travel and tyre-load rows
    of the output matrix C (``q = [z_v, phi, z_f, z_r]`` of the half car, ``[z_b, z_u]``
    of a quarter car)."""
    y = C[:, _rows(vehicle)] @ X  # each strut's travel, then each strut's tyre load
    kts = (vehicle.per_corner(vehicle.tire_stiffnesses) if vehicle.kind == "full"
           else vehicle.tire_stiffnesses)
    na = len(kts)
    wheels = [-y[:, na + i] / kt for i, kt in enumerate(kts)]
    tops = [y[:, i] + wheels[i] for i in range(na)]  # the body at each strut
    if vehicle.kind == "full":  # the rigid body's heave, pitch, roll from its 4 corners
        G = np.linalg.pinv(np.array([vehicle.point_lever(x, yy)[:3]
                                     for x, yy in vehicle.corner_points()]))
        body = [sum(G[r, c] * tops[c] for c in range(4)) for r in range(3)]
        s2 = np.sqrt(0.5)  # each axle's hop and tramp (equal left and right masses)
        q = [*body, s2 * (wheels[0] + wheels[1]), s2 * (wheels[0] - wheels[1]),
             s2 * (wheels[2] + wheels[3]), s2 * (wheels[2] - wheels[3])]
        floor = body[0] - vehicle.seat_x * body[1] + vehicle.seat_y * body[2]
        # the axles' twist ports (an anti-roll network's ends): the body's roll, the axle's
        twist = [(body[2], (wheels[0] - wheels[1]) / vehicle.track_front),
                 (body[2], (wheels[2] - wheels[3]) / vehicle.track_rear)]
    elif vehicle.kind == "half":
        L = vehicle.a + vehicle.b
        q = [(vehicle.b * tops[0] + vehicle.a * tops[1]) / L, (tops[1] - tops[0]) / L, *wheels]
        x = 0.0 if vehicle.seat is None else vehicle.seat.position
        floor = q[0] - x * q[1]
    else:
        q, floor = [tops[0], wheels[0]], tops[0]
    masses = np.diag(vehicle.mass_matrix())
    energy = np.stack([m * np.abs(c) ** 2 for m, c in zip(masses, q)], axis=-1)
    ends = list(zip(tops, wheels))
    return energy, ends + (twist if vehicle.kind == "full" else []), floor


def _group_modes(vehicle: HalfCar, nets: list, params: list, A: np.ndarray, C: np.ndarray,
                 arb: Sequence = ()):
    """``(lambda, shares, seen)`` of every eigenvalue of a group of state matrices A
    (k, n, n): (k, n) complex, (k, n, 5) (6 with a seat; a quarter car's 3 or 4), (k, n)
    bool (False: hidden)."""
    lam, X = np.linalg.eig(A)
    scale = np.abs(lam).max(axis=1, keepdims=True)
    lam = np.where(np.abs(lam) <= ZERO_TOL * scale, 0.0, lam)
    rows = C[:, _rows(vehicle)]
    rows = rows / np.linalg.norm(rows, axis=2, keepdims=True)
    seen = np.abs(rows @ X).max(axis=1) > HIDDEN_TOL
    energy, ends, floor = _coordinates(vehicle, C, X)
    nq, seat = energy.shape[-1], vehicle.seat
    kinds, _ = vocabulary(vehicle)
    E = np.zeros((*lam.shape, len(kinds) - (seat is None)))
    E[..., :nq] = energy
    if seat is not None:  # z_s = seat_acc / lambda^2; at lambda = 0 the floor's
        acc = C[:, len(outputs.raw_columns(car=vehicle.kind))] @ X
        with np.errstate(invalid="ignore", divide="ignore"):
            zs = np.where(lam == 0, floor, acc / np.where(lam == 0, 1.0, lam) ** 2)
        E[..., nq + 1] = seat.total_mass * np.abs(zs) ** 2
    E[..., nq] = sum(_inerter_energy(net, p, lam, top, bottom)
                     for net, p, (top, bottom) in zip(nets, params, ends))
    for axle, net, p in arb:  # a full car's anti-roll networks, on the axles' twist
        top, bottom = ends[len(nets) + ("front", "rear").index(axle)]
        E[..., nq] += _inerter_energy(net, p, lam, top, bottom)
    total = E.sum(axis=2, keepdims=True)
    seen &= total[..., 0] > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        shares = np.where(seen[..., None], E / total, 0.0)
    return lam, shares, seen


def _groups(vehicle: HalfCar, front, front_params, rear, rear_params, anti_roll=()):
    """``(index, lambda, shares, seen)`` per group of designs of equal state size."""
    from .quarter_car import check_vehicle  # lazy: a vehicle model beside the half car

    check_vehicle(vehicle)
    fnet, fp, rnet, rp = design_batch(front, front_params, rear, rear_params)
    # the inerters' energy as the wheel sees them (motion ratio, top mount): the same
    # energy as at the strut, b |r x|^2 = (r^2 b) |x|^2
    wheel = [vehicle.installed(ax, n, p) for ax, n, p in zip(vehicle.axles, (fnet, rnet),
                                                             (fp, rp))]
    # a full car's struts: each axle's on both of its corners
    wheel = [wheel[i] for i in getattr(vehicle, "corner_axles", range(len(wheel)))]
    arb = anti_roll_ports(vehicle, anti_roll, fp.shape[0])
    for idx, A, _, C, _ in design_arrays(vehicle, fnet, fp, rnet, rp, anti_roll=anti_roll):
        yield (idx, *_group_modes(vehicle, [n for n, _ in wheel], [p[idx] for _, p in wheel],
                                  A, C, [(ax, net, v[idx]) for ax, net, v in arb]))


def _zeta(lam: np.ndarray) -> np.ndarray:
    omega = np.abs(lam)
    return np.divide(-lam.real, omega, out=np.zeros_like(omega), where=omega > 0)


def _body_mode(lam: np.ndarray, shares: np.ndarray, seen: np.ndarray,
               col: int) -> tuple[np.ndarray, np.ndarray]:
    """``(index, found)`` (k,) of the body mode of share column ``col`` (module docstring)."""
    s = np.where(seen, shares[..., col], -np.inf)
    best = s.max(axis=-1)
    cand = np.where(seen & (lam.imag > 0), s, -np.inf)
    j = np.argmax(cand, axis=-1)
    cj = np.take_along_axis(cand, j[..., None], axis=-1)[..., 0]
    return j, (cj > 0) & (cj >= BODY_DOMINANT_SHARE * best)


def _least_damped(lam: np.ndarray, shares: np.ndarray, seen: np.ndarray,
                  body: tuple = (0, 1)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(index, found, involved)`` (k,), (k,), (k, n) of the least damped body mode: the
    least damped of the modes that involve the body (module docstring); ``body`` the share
    columns of the body's degrees of freedom."""
    involved = seen & (lam.imag > 0) & (shares[..., list(body)].max(axis=-1)
                                         >= BODY_MODE_SHARE)
    rows = np.arange(involved.shape[0])
    for col in body:
        j, ok = _body_mode(lam, shares, seen, col)
        involved[rows, j] |= ok
    zeta = np.where(involved, _zeta(lam), np.inf)
    j = np.lexsort((np.abs(lam), zeta), axis=-1)[..., 0]  # least damped, then lowest omega
    return j, involved.any(axis=-1), involved


def _kinds(shares: np.ndarray, kinds: tuple = MODE_KINDS,
           dofs: tuple = BODY_DOFS) -> tuple[str, ...]:
    """The largest of body, each wheel, internal (and seat); body -> the degree of freedom
    with the larger share (bounce or pitch; bounce on a tie)."""
    nb = len(dofs)
    groups = np.column_stack([shares[:, :nb].sum(axis=1), shares[:, nb:]])
    out = []
    for row, g in zip(shares, np.argmax(groups, axis=1)):
        kind = kinds[int(np.argmax(row[:nb]))] if g == 0 else kinds[g + nb - 1]
        if kind.startswith("tramp_") and min(row[kinds.index("tramp_front")],
                                             row[kinds.index("tramp_rear")]) >= WARP_SHARE \
                and row[kinds.index("roll")] < WARP_ROLL:
            kind = "warp"
        out.append(kind)
    return tuple(out)


def _package(lam: np.ndarray, shares: np.ndarray, seen: np.ndarray,
             kinds: tuple = MODE_KINDS, dofs: tuple = BODY_DOFS) -> Modes:
    """One design's Modes from its eigenvalues (n,), shares (n, 5 or 6) and seen mask (n,)."""
    keep = seen & (lam.imag >= 0)  # LAPACK returns exact conjugate pairs and exact reals
    lam, shares = lam[keep], shares[keep]
    omega, zeta = np.abs(lam), _zeta(lam)
    order = np.lexsort((zeta, omega))
    return Modes(eigenvalue=lam[order], omega=omega[order], zeta=zeta[order],
                 kind=_kinds(shares[order], kinds, dofs), shares=shares[order],
                 labels=kinds[:shares.shape[1]], dofs=dofs)


def modes(vehicle: HalfCar, suspension: Suspension | str) -> Modes:
    """Every mode of one design (the half-car with its struts, no road filter).

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``, or a
        preset's name for its Table 3 values.

    Returns
    -------
    Modes
        Sorted by natural frequency (``omega`` rad/s, ``frequency_hz`` Hz); see the module
        docstring for the method.

    Raises
    ------
    TypeError
        If ``vehicle`` is not a HalfCar or ``suspension`` is not a Suspension.
    ValueError
        If ``suspension`` is a batch (:func:`modes_batch` takes one).

    Examples
    --------
    >>> from lti.suspension import Suspension
    >>> values = {"k": 22000.0, "c": 1500.0}
    >>> m = modes(HalfCar(), Suspension("k | c", front=values, rear=values))
    >>> m.kind
    ('bounce', 'pitch', 'wheel_rear', 'wheel_front')
    >>> np.round(m.frequency_hz, 1)  # natural frequencies, Hz
    array([ 1.2,  1.3, 11. , 11.7])
    >>> np.round(m.zeta, 2)
    array([0.23, 0.25, 0.25, 0.26])
    """
    suspension = as_suspension(suspension)
    if not suspension.single:
        raise InputError(f"suspension must be one design, got a batch of {len(suspension)} "
                         "(modes_batch takes a batch)")
    return modes_batch(vehicle, suspension)[0]


def modes_batch(vehicle: HalfCar, designs: Suspension) -> list[Modes]:
    """:func:`modes` of each design of a batch (arguments as :func:`lti.norm.rms_batch`).

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.

    Returns
    -------
    list of Modes, length N
        The modes of each design, in the order of the batch.

    Raises
    ------
    TypeError, ValueError
        For arguments of the wrong kind, shape or value (the message names the parameter).
    """
    out: dict[int, Modes] = {}
    kinds, dofs = vocabulary(vehicle)
    s = as_suspension(designs)
    for idx, lam, shares, seen in _groups(vehicle, *s.arrays(), anti_roll=s.anti_roll):
        for k, i in enumerate(idx):
            out[int(i)] = _package(lam[k], shares[k], seen[k], kinds, dofs)
    return [out[i] for i in range(len(out))]


def _picked(lam: np.ndarray, shares: np.ndarray, j: np.ndarray,
            ok: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Natural frequency (rad/s), damping ratio and ``shares`` (last axis) of mode ``j[n]``
    of each design ``n``; 0, 1 and 0 where ``ok`` is false (no such mode)."""
    lj = np.take_along_axis(lam, j[:, None], axis=1)[:, 0]
    sj = np.take_along_axis(shares, j[:, None, None], axis=1)[:, 0]
    return (np.where(ok, np.abs(lj), 0.0), np.where(ok, _zeta(lj), 1.0),
            np.where(ok[:, None], sj, 0.0))


def body_modes_batch(vehicle: HalfCar, designs: Suspension) -> BodyModes:
    """The body's bounce and pitch modes and its least damped mode of a batch of designs.

    The same modes as :meth:`Modes.body_mode` and :meth:`Modes.least_damped_body_mode` of
    :func:`modes_batch`, vectorised, without building a :class:`Modes` per design: one
    batched eigen-decomposition of the state matrices.

    Parameters
    ----------
    vehicle : HalfCar
        The car (masses, geometry, tyres).
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`): a batch, or one design.

    Returns
    -------
    BodyModes
        Fields of shape (N, 2), bounce and pitch, and the least damped body mode's, (N,).

    Raises
    ------
    TypeError, ValueError
        For arguments of the wrong kind, shape or value (the message names the parameter).

    Examples
    --------
    >>> from lti.suspension import Suspension
    >>> b = body_modes_batch(HalfCar(), Suspension("S1"))
    >>> np.round(b.frequency_hz, 3), np.round(b.zeta, 2)  # bounce, pitch: Hz, damping ratio
    (array([[0.63 , 0.718]]), array([[0.39, 0.28]]))
    >>> np.round(b.least_frequency_hz, 3), np.round(b.least_zeta, 2)  # body_damping_ratio
    (array([0.718]), array([0.28]))
    """
    s = as_suspension(designs)
    parts = list(_groups(vehicle, *s.arrays(), anti_roll=s.anti_roll))
    n = sum(len(p[0]) for p in parts)
    kinds, dofs = vocabulary(vehicle)
    nb = len(dofs)
    omega, zeta, share = np.zeros((n, nb)), np.ones((n, nb)), np.zeros((n, nb))
    found = np.zeros((n, nb), bool)
    l_omega, l_zeta, l_share = np.zeros(n), np.ones(n), np.zeros((n, nb))
    l_found = np.zeros(n, bool)
    cols = [kinds.index(d) for d in dofs]
    for idx, lam, shares, seen in parts:
        for c, col in enumerate(cols):
            j, ok = _body_mode(lam, shares, seen, col)
            omega[idx, c], zeta[idx, c], picked = _picked(lam, shares[..., [col]], j, ok)
            share[idx, c], found[idx, c] = picked[:, 0], ok
        j, ok, _ = _least_damped(lam, shares, seen, tuple(cols))
        l_omega[idx], l_zeta[idx], l_share[idx] = _picked(lam, shares[..., cols], j, ok)
        l_found[idx] = ok
    return BodyModes(omega=omega, zeta=zeta, share=share, found=found, least_omega=l_omega,
                     least_zeta=l_zeta, least_share=l_share, least_found=l_found)
