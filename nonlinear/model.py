"""Node-level linear model of the half-car with any strut networks, and the inerter ports.

The LTI core works with each strut's port admittance; a nonlinear fluid inerter needs the
relative velocity across each inerter and a force applied across it, so here every
element keeps its own nodes.  With generalised coordinates ``r`` (body bounce and pitch,
wheels, internal nodes of both struts) the network gives ``M r'' + C r' + K r = f`` by
element stamps (an inerter adds ``b d d^T`` to ``M``, a damper to ``C``, a spring to ``K``,
with ``d`` the element's incidence vector).  Internal nodes can be massless, so ``M`` may be
singular; the model is reduced exactly:

* ``U1`` spans range(M): second-order coordinates ``a``;
* ``U0c`` spans the part of null(M) on which ``C`` is positive: first-order coordinates;
* ``U0n``, the rest, carries springs only and is condensed statically.

The state is ``x = [a, a', s_c]``; every inerter's relative velocity is ``Cv x`` and a pair
of forces ``F`` across it (positive when it resists the inerter's extension, like the
inerter's own force) enters as ``Bf F``.  The fluid inerter's linear parasitic damping
``c2`` is stamped into ``C`` in parallel with its inerter; ``c1`` and ``f0`` are the
nonlinear part (:mod:`.simulator`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lti.network import Element, Parallel, Series, Strut
from lti.vehicle import HalfCar

from .fluid_inerter import FluidParams

__all__ = ["NodeModel", "build", "elements_of"]


def elements_of(strut: Strut, top: int, bottom: int, new_node):
    """Elements ``(kind, name, value, node_i, node_j)`` of a strut between two nodes."""
    values = strut.as_dict()
    out = []

    def walk(node, i, j):
        if isinstance(node, Element):
            out.append((node.kind, node.name, values[node.name], i, j))
        elif isinstance(node, Parallel):
            for p in node.parts:
                walk(p, i, j)
        elif isinstance(node, Series):
            nodes = [i] + [new_node() for _ in node.parts[1:]] + [j]
            for p, a, b in zip(node.parts, nodes[:-1], nodes[1:]):
                walk(p, a, b)

    walk(strut.network.tree, top, bottom)
    return out


@dataclass(frozen=True)
class NodeModel:
    """Reduced linear model ``x' = A x + E z_w + Bf F``, ``y = C x + D z_w``, ``v = Cv x``.

    Attributes
    ----------
    A : (n, n) ndarray
    E : (n, 2) ndarray
        Road elevation inputs (front, rear), m.
    C : (6, n) ndarray, D : (6, 2) ndarray
        Outputs of :data:`lti.model.OUTPUTS`.
    Bf : (n, m) ndarray
        Effect of the force pair across each of the m inerters (N).
    Cv : (m, n) ndarray
        Relative velocity across each inerter, m/s.
    inerters : tuple of (axle, name, b)
    fluid : tuple of FluidParams
        One per inerter.
    """

    A: np.ndarray
    E: np.ndarray
    C: np.ndarray
    D: np.ndarray
    Bf: np.ndarray
    Cv: np.ndarray
    inerters: tuple
    fluid: tuple
    W: np.ndarray = None

    def energy(self, x) -> np.ndarray:
        """Stored energy ``1/2 x^T W x`` (kinetic + spring), J; ``x`` (..., n)."""
        x = np.asarray(x)
        return 0.5 * np.einsum("...i,ij,...j->...", x, self.W, x)

    @property
    def n_states(self) -> int:
        """Number of states n."""
        return self.A.shape[0]


def build(vehicle: HalfCar, front: Strut, rear: Strut,
          fluid: FluidParams | dict | None = None) -> NodeModel:
    """Assemble and reduce the node-level model.

    Parameters
    ----------
    vehicle : HalfCar
    front, rear : Strut
    fluid : FluidParams, or dict mapping ``(axle, inerter name)`` to FluidParams, optional
        Parasitic terms of the inerters (the same for all when a single FluidParams).
        ``c2`` is stamped as a damper in parallel with the inerter.

    Returns
    -------
    NodeModel
    """
    n_nodes = [4]  # 0..3: z_v, phi, z_f, z_r; internal nodes follow

    def new_node():
        n_nodes[0] += 1
        return n_nodes[0] - 1

    TOP_F, TOP_R = -1, -2  # virtual nodes: body points z_v - a phi, z_v + b phi
    els = [("front",) + e for e in elements_of(front, TOP_F, 2, new_node)]
    els += [("rear",) + e for e in elements_of(rear, TOP_R, 3, new_node)]
    N = n_nodes[0]

    def inc(node):
        v = np.zeros(N)
        if node == TOP_F:
            v[0], v[1] = 1.0, -vehicle.a
        elif node == TOP_R:
            v[0], v[1] = 1.0, vehicle.b
        else:
            v[node] = 1.0
        return v

    M = np.zeros((N, N))
    M[:4, :4] = np.diag([vehicle.body_mass, vehicle.pitch_inertia, vehicle.front_unsprung_mass,
                         vehicle.rear_unsprung_mass])
    C = np.zeros((N, N))
    K = np.zeros((N, N))
    K[2, 2] += vehicle.front_tire_stiffness
    K[3, 3] += vehicle.rear_tire_stiffness
    ports, params = [], []
    for axle, kind, name, value, i, j in els:
        d = inc(i) - inc(j)
        D = np.outer(d, d)
        if kind == "k":
            K += value * D
        elif kind == "c":
            C += value * D
        else:
            M += value * D
            fp = fluid.get((axle, name), FluidParams()) if isinstance(fluid, dict) else (
                fluid or FluidParams())
            C += fp.c2 * D
            ports.append(d)
            params.append(fp)
    inerters = tuple((axle, name, value) for axle, kind, name, value, i, j in els if kind == "b")
    Fw = np.zeros((N, 2))
    Fw[2, 0], Fw[3, 1] = vehicle.front_tire_stiffness, vehicle.rear_tire_stiffness

    # ---- exact reduction of the singular mass matrix ----
    lam, V = np.linalg.eigh(M)
    tol = 1e-10 * lam.max()
    U1 = V[:, lam > tol]
    U0 = V[:, lam <= tol]
    if U0.shape[1]:
        lc, Vc = np.linalg.eigh(U0.T @ C @ U0)
        tolc = 1e-10 * max(lc.max(), 1.0) if lc.size else 0.0
        U0c = U0 @ Vc[:, lc > tolc]
        U0n = U0 @ Vc[:, lc <= tolc]
    else:
        U0c = U0n = np.zeros((N, 0))
    n1, nc = U1.shape[1], U0c.shape[1]
    # static condensation: U0n^T K (U1 a + U0c s + U0n sn) = 0
    if U0n.shape[1]:
        Knn = U0n.T @ K @ U0n
        S = -np.linalg.solve(Knn, U0n.T @ K @ np.hstack([U1, U0c]))
        P = np.hstack([U1, U0c]) + U0n @ S  # r = P [a; s]
    else:
        P = np.hstack([U1, U0c])
    Khat = K @ P  # K r as a function of [a; s]
    M11 = U1.T @ M @ U1
    Mi = np.linalg.inv(M11)
    n = 2 * n1 + nc
    A = np.zeros((n, n))
    E = np.zeros((n, 2))
    A[:n1, n1 : 2 * n1] = np.eye(n1)
    # s' = -Ccc^-1 (U0c^T C U1 a' + U0c^T Khat [a; s])
    if nc:
        Ccc_inv = np.linalg.inv(U0c.T @ C @ U0c)
        Sv = -Ccc_inv @ (U0c.T @ C @ U1)  # s' from a'
        Sx = -Ccc_inv @ (U0c.T @ Khat)  # s' from [a; s]
    else:
        Sv = np.zeros((0, n1))
        Sx = np.zeros((0, n1))
    # a'' = Mi U1^T (-C U1 a' - C U0c s' - Khat [a; s] + Fw z_w - sum d F)
    CU1, CU0c = C @ U1, C @ U0c
    acc_v = -Mi @ U1.T @ (CU1 + CU0c @ Sv)
    acc_x = -Mi @ U1.T @ (Khat + CU0c @ Sx)
    A[n1 : 2 * n1, n1 : 2 * n1] = acc_v
    A[n1 : 2 * n1, :n1] = acc_x[:, :n1]
    A[n1 : 2 * n1, 2 * n1 :] = acc_x[:, n1:]
    A[2 * n1 :, n1 : 2 * n1] = Sv
    A[2 * n1 :, :n1] = Sx[:, :n1]
    A[2 * n1 :, 2 * n1 :] = Sx[:, n1:]
    E[n1 : 2 * n1] = Mi @ U1.T @ Fw
    m = len(ports)
    Bf = np.zeros((n, m))
    Cv = np.zeros((m, n))
    for k, d in enumerate(ports):
        Bf[n1 : 2 * n1, k] = -Mi @ U1.T @ d  # force F resisting extension of the inerter
        Cv[k, n1 : 2 * n1] = d @ U1
    # outputs: q = first four coordinates of r = P [a; s]; q'' from the a'' rows
    Pq = P[:4]
    Qacc = U1[:4]  # q'' = U1[:4] a'' (null(M) has no q-component)
    Cy = np.zeros((6, n))
    Dy = np.zeros((6, 2))
    rows_acc = Qacc[0:2] @ np.hstack([acc_x[:, :n1], acc_v, acc_x[:, n1:]])
    Cy[0:2, :n1] = rows_acc[:, :n1]
    Cy[0:2, n1 : 2 * n1] = rows_acc[:, n1 : 2 * n1]
    Cy[0:2, 2 * n1 :] = rows_acc[:, 2 * n1 :]
    Dy[0:2] = Qacc[0:2] @ E[n1 : 2 * n1]
    pos = np.zeros((4, n))
    pos[:, :n1] = Pq[:, :n1]
    pos[:, 2 * n1 :] = Pq[:, n1:]
    gf = np.array([1.0, -vehicle.a, -1.0, 0.0])
    gr = np.array([1.0, vehicle.b, 0.0, -1.0])
    Cy[2] = gf @ pos
    Cy[3] = gr @ pos
    Cy[4] = -vehicle.front_tire_stiffness * pos[2]
    Cy[5] = -vehicle.rear_tire_stiffness * pos[3]
    Dy[4, 0], Dy[5, 1] = vehicle.front_tire_stiffness, vehicle.rear_tire_stiffness
    W = np.zeros((n, n))
    W[n1 : 2 * n1, n1 : 2 * n1] = M11
    cfg = np.r_[np.arange(n1), np.arange(2 * n1, n)]  # [a; s]
    W[np.ix_(cfg, cfg)] = P.T @ K @ P
    return NodeModel(A=A, E=E, C=Cy, D=Dy, Bf=Bf, Cv=Cv, inerters=inerters,
                     fluid=tuple(params), W=W)
