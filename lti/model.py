"""The half-car of eqs (1)-(4) with a front and a rear strut network, as state space.

Coordinates and signs (NOTES point 1)
-------------------------------------
``q = [z_v, phi, z_f, z_r]``: body bounce at the centre of gravity (m, up positive), pitch
(rad), front and rear wheel (m, up positive).  Eq (4) is kept as printed:
``z_vf = z_v - a phi`` and ``z_vr = z_v + b phi`` (positive ``phi`` lowers the front).
The strut force ``F`` is positive in compression of the relative coordinate
``x = z_v{f,r} - z_{f,r}``, i.e. ``F = Y(s) x'`` pushes the body down when the strut is
stretched.  The equations of motion follow from virtual work (and are checked by Lagrange in
the tests)::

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

========================  ======  =====================================================
``body_acc``              m/s^2   ``z_v''`` at the centre of gravity
``pitch_acc``             rad/s^2 ``phi''``
``travel_front``          m       ``z_vf - z_f`` (suspension working space)
``travel_rear``           m       ``z_vr - z_r``
``tire_load_front``       N       ``k_tf (z_wf - z_f)`` (dynamic tyre load)
``tire_load_rear``        N       ``k_tr (z_wr - z_r)``
========================  ======  =====================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .network import Network, Strut, parse_network
from .vehicle import HalfCar

__all__ = ["OUTPUTS", "OUTPUT_UNITS", "HalfCarModel", "build_model", "statespace"]

OUTPUTS = (
    "body_acc",
    "pitch_acc",
    "travel_front",
    "travel_rear",
    "tire_load_front",
    "tire_load_rear",
)
OUTPUT_UNITS = dict(zip(OUTPUTS, ("m/s^2", "rad/s^2", "m", "m", "N", "N")))


@dataclass(frozen=True)
class HalfCarModel:
    """Batched linear half-car: ``x' = A x + E u``, ``y = C x + D u``, ``u = [z_wf, z_wr]``.

    Attributes
    ----------
    A : ndarray, shape (N, n, n)
    E : ndarray, shape (N, n, 2)
        Road-elevation input matrix (inputs in m).
    C : ndarray, shape (N, 6, n)
    D : ndarray, shape (N, 6, 2)
    states : tuple of str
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


def _lever(vehicle: HalfCar):
    gf = np.array([1.0, -vehicle.a, -1.0, 0.0])
    gr = np.array([1.0, vehicle.b, 0.0, -1.0])
    return gf, gr


def build_model(vehicle: HalfCar, front: Network | str, front_params, rear: Network | str,
                rear_params) -> HalfCarModel:
    """Assemble the half-car for a batch of designs.

    Parameters
    ----------
    vehicle : HalfCar
    front, rear : Network or str
        Strut networks.
    front_params, rear_params : array_like, shape (N, p) or (p,)
        Element values in the order of each network's ``names`` (N/m, N s/m, kg).

    Returns
    -------
    HalfCarModel
    """
    fnet, rnet = parse_network(front), parse_network(rear)
    fp = np.atleast_2d(np.asarray(front_params, dtype=float))
    rp = np.atleast_2d(np.asarray(rear_params, dtype=float))
    if fp.shape[0] != rp.shape[0]:
        raise ValueError(f"front_params and rear_params must hold the same number of designs, "
                         f"got {fp.shape[0]} and {rp.shape[0]}")
    fr, rr = fnet.realize(fp), rnet.realize(rp)
    N = fp.shape[0]
    mf_, mr_ = fr.order, rr.order
    n = 8 + mf_ + mr_
    gf, gr = _lever(vehicle)
    Gf, Gr = np.outer(gf, gf), np.outer(gr, gr)
    kt = np.array([vehicle.front_tire_stiffness, vehicle.rear_tire_stiffness])

    M = np.diag([vehicle.body_mass, vehicle.pitch_inertia, vehicle.front_unsprung_mass,
                 vehicle.rear_unsprung_mass])[None] + fr.beta[:, None, None] * Gf + rr.beta[
                     :, None, None] * Gr
    K = fr.k0[:, None, None] * Gf + rr.k0[:, None, None] * Gr + np.diag([0.0, 0.0, *kt])[None]
    Cd = fr.d[:, None, None] * Gf + rr.d[:, None, None] * Gr
    # generalised force of the remainder states: -g C xi
    Fx = np.zeros((N, 4, mf_ + mr_))
    Fx[:, :, :mf_] = -gf[None, :, None] * fr.C[:, None, :]
    Fx[:, :, mf_:] = -gr[None, :, None] * rr.C[:, None, :]
    Tw = np.zeros((4, 2))
    Tw[2, 0], Tw[3, 1] = kt
    Minv = np.linalg.inv(M)

    A = np.zeros((N, n, n))
    A[:, 0:4, 4:8] = np.eye(4)
    A[:, 4:8, 0:4] = -Minv @ K
    A[:, 4:8, 4:8] = -Minv @ Cd
    A[:, 4:8, 8:] = Minv @ Fx
    A[:, 8 : 8 + mf_, 4:8] = fr.B[None, :, None] * gf[None, None, :]
    A[:, 8 + mf_ :, 4:8] = rr.B[None, :, None] * gr[None, None, :]
    A[:, 8 : 8 + mf_, 8 : 8 + mf_] = fr.A
    A[:, 8 + mf_ :, 8 + mf_ :] = rr.A
    E = np.zeros((N, n, 2))
    E[:, 4:8, :] = Minv @ Tw

    C = np.zeros((N, 6, n))
    D = np.zeros((N, 6, 2))
    C[:, 0:2, :] = A[:, 4:6, :]
    D[:, 0:2, :] = E[:, 4:6, :]
    C[:, 2, 0:4] = gf
    C[:, 3, 0:4] = gr
    C[:, 4, 2], D[:, 4, 0] = -kt[0], kt[0]
    C[:, 5, 3], D[:, 5, 1] = -kt[1], kt[1]
    states = (("z_v", "phi", "z_f", "z_r", "dz_v", "dphi", "dz_f", "dz_r")
              + tuple(f"xi_front{i}" for i in range(mf_))
              + tuple(f"xi_rear{i}" for i in range(mr_)))
    return HalfCarModel(A=A, E=E, C=C, D=D, states=states)


def statespace(vehicle: HalfCar, front: Strut, rear: Strut, name: str = "halfcar"):
    """The half-car as a python-control ``StateSpace`` with named signals.

    Inputs ``road_front``, ``road_rear`` (m); outputs :data:`OUTPUTS` (SI units).
    """
    import control

    m = build_model(vehicle, front.network, front.vector, rear.network, rear.vector)
    return control.ss(m.A[0], m.E[0], m.C[0], m.D[0], inputs=["road_front", "road_rear"],
                      outputs=list(OUTPUTS), states=list(m.states), name=name)
