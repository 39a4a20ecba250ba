"""The ETD2 integrator: step matrices of a case (block exponentials, noise gains) and the
batched stepper with friction slope levels.

Integrator
----------
The state of each case is the node-level model of :mod:`nonlinear.model` plus the two
road filters of eq (23) (rear = front delayed by ``tau = (a+b)/u``, or an independent road
with ``Case.independent``).  A full car (:func:`two_tracks`) has a pair of road filters
per road part of :mod:`lti.tracks` (the tracks' symmetric part, and their antisymmetric
part unless they are identical), each part driven by its own white noise and followed by
its coherence filter (:func:`lti.coherence.shaping_filters`, states appended to the
car's); the noise gains of the parts stand side by side (``P * NB`` columns).

Writing the nonlinear force of the inerters as ``F(v) = c1 v|v| + f0 tanh(v/v_eps)`` (``v =
Cv x``), the system is ``x' = A x + Bf F(Cv x) + B1 w(t)
+ B2 w(t - tau)``.  One step of length ``h`` is the exponential Runge-Kutta scheme ETD2RK
of Cox & Matthews (2002) for the splitting ``x' = (A + Bf S Cv) x + Bf R(Cv x) + noise``
with ``R(v) = F(v) - S v``::

    p       = Phi x_k + G0 R(x_k) + noise_k
    x_{k+1} = p + G1/h (R(p) - R(x_k))

with ``Phi = e^{A_S h}``, ``G0 = int_0^h e^{A_S s} ds Bf`` and ``G1 = int_0^h e^{A_S (h-s)}
s ds Bf``, ``A_S = A + Bf S Cv``, all from one block matrix exponential.  The linear part,
including the stiff parasitic damping ``c2`` and every spring and damper, is integrated
exactly; only ``R`` carries a (second-order) error.  ``h`` is chosen so that ``tau/h`` is
an integer (delayed rear road only).

Friction slope levels (stiff seal friction)
-------------------------------------------
The regularised friction's slope ``f0/v_eps sech^2(v/v_eps)`` is ``3e4 N s/m`` for the
default 30 N and ``3e8 N s/m`` for a 300 kN seal: explicitly, the step would need
``h |Cv G0| f0/v_eps`` below about 1, i.e. a few microseconds.  So ``S`` is chosen per port
and per step from the local slope at ``x_k`` (an exponential Rosenbrock-type splitting):
``S = 0`` while the explicit loop gain ``g0 * slope`` stays below :data:`FRICTION_GAIN_FREE`
(``g0 = |diag(Cv G0)|`` of the plain step, s/kg), otherwise the nearest of the geometric
levels ``f0/v_eps * LEVEL_RATIO**-j``.  The remainder's slope is then within a factor
``sqrt(LEVEL_RATIO) - 1 = 0.41`` of the exact part's, which ETD2RK damps unconditionally
(scalar amplification ``~ 0.41^2`` per step for a stiff port).  A locked inerter (``f0``
far above the force it carries, ``|v| << v_eps``) is then integrated as the linear
network with a ``f0/v_eps`` damper across it, exactly; default designs (30 N) never leave
``S = 0``, i.e. the plain scheme.  The step matrices of each level combination are
computed when first visited and cached per case (:class:`Design`); the :class:`Engine`
has each new combination checked against the step limits by the ``level_check`` it is
given (:func:`nonlinear.simulator.step_limits.level_refusal`).  ``c1 v|v|`` stays
explicit; its loop gain ``2 c1 |v| |diag(Cv G0)|`` is measured during the run
(:meth:`Engine.quadratic_gain`) and limited in :mod:`.step_limits`.

Noise basis
-----------
The white noise over each step is represented by four orthonormal functions on ``[0, h]``
(:func:`noise_basis`): the road filter's own kernel ``e^{-alpha(h-s)}`` (so the road
elevation is the exact AR(1) of :func:`lti.road.generate_profile`) and the next three
polynomial modes.  The vehicle states' share of the noise within a step is projected onto
these (the gains ``Gf``, ``Gr`` of :class:`Discrete`); the fraction of it that this drops
is computed for every state that receives noise (more than 1e-9 of the largest) and
reported as ``noise_residual`` (3e-10 for S1 at the default step, 1e-4 with Table 4's
stiff ``c2``).  Whatever drives the road filters enters a step only through its
coefficients on these four functions (:mod:`.road_input`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy.linalg import expm, solve_continuous_lyapunov

from lti._validate import positive_finite
from lti.errors import InputError, InputTypeError
from lti.norm import augment_arrays
from lti.tracks import road_chains, track_width, with_chains

from ..asymmetric_damper import damper_ports
from ..fluid_inerter import DEFAULT_VEPS
from ..model import FluidNodeModel, build_fluid_model
from .case import Case

__all__ = ["NB", "FRICTION_GAIN_FREE", "LEVEL_RATIO", "KERNEL_TOL", "nonlinear_force",
           "Discrete", "System", "noise_basis", "delay_steps", "step_matrices", "discretise",
           "two_tracks", "etd2_step", "Design", "Engine"]

NB = 4  # noise basis functions per step
#: Explicit friction loop gain ``g0 * slope`` below which the friction stays fully explicit.
FRICTION_GAIN_FREE = 0.2
#: Ratio of two neighbouring friction slope levels.
LEVEL_RATIO = 2.0


def nonlinear_force(v: np.ndarray, c1: np.ndarray | float, f0: np.ndarray | float,
                    veps: float, ca: np.ndarray | None = None) -> np.ndarray:
    """Evaluate the fluid inerter's nonlinear parasitic force ``c1 v|v| + f0 tanh(v/v_eps)``.

    With ``ca``, the asymmetric dampers' nonlinear part ``ca |v|`` is added
    (:mod:`nonlinear.asymmetric_damper`).

    Parameters
    ----------
    v : ndarray
        Relative velocity across each inerter, m/s.
    c1 : ndarray or float
        Quadratic (turbulent) damping coefficient, N s^2/m^2; broadcast against ``v``.
    f0 : ndarray or float
        Seal friction force, N; broadcast against ``v``.
    veps : float
        Friction regularisation velocity, m/s.
    ca : ndarray, optional
        Coefficient of the asymmetric dampers' ``|v|`` term, N s/m; broadcast against
        ``v`` (default: none).

    Returns
    -------
    ndarray
        The force, N, of the broadcast shape of ``v``, ``c1`` and ``f0``.

    Examples
    --------
    >>> import numpy as np
    >>> from nonlinear.simulator.integrator import nonlinear_force
    >>> np.round(nonlinear_force(np.array([-0.1, 0.0, 0.1]), 500.0, 30.0, 1e-3), 4)
    array([-35.,   0.,  35.])
    """
    F = c1 * v * np.abs(v) + f0 * np.tanh(v / veps)
    return F if ca is None else F + ca * np.abs(v)


@dataclass
class Discrete:
    """Step matrices of one case for a fixed step (see :func:`discretise`).

    ``slope`` (m,) is the friction slope ``S`` moved into the exact linear part ``A``
    (augmented, ``A + Bf S Cv``); the step integrates ``F(v) - S v`` explicitly.  ``n`` is
    the number of states (vehicle, appended states, then two road filters per road part), ``m`` the
    number of nonlinear ports (inerters, then any asymmetric dampers), ``p`` the number of
    outputs.

    Attributes
    ----------
    Phi : ndarray, shape (n, n)
        Exact linear flow ``e^{A_S h}`` over one step.
    G0 : ndarray, shape (n, m)
        ``int_0^h e^{A_S s} ds Bf``: the state's response to a constant port force over the
        step.
    G1h : ndarray, shape (n, m)
        ``G1/h`` with ``G1 = int_0^h e^{A_S (h-s)} s ds Bf``: the response to a force that
        ramps up linearly over the step, divided by ``h``.
    Gf, Gr : ndarray, shape (n, 4)
        Gains of the front and rear road noise's coefficients on the four noise basis
        functions (:func:`noise_basis`).
    C : ndarray, shape (p, n)
        Output matrix of the augmented system.
    Cv : ndarray, shape (m, n)
        Port velocities ``v = Cv x``, m/s.
    c1 : ndarray, shape (m,)
        Quadratic damping of each port, N s^2/m^2.
    f0 : ndarray, shape (m,)
        Seal friction of each port, N.
    lag : int
        Wheelbase delay in steps (0 for an independent rear road).
    h : float
        Step, s.
    residual : float
        Largest fraction of a state's per-step noise variance that the four-function noise
        basis drops (the ``noise_residual``).
    model : FluidNodeModel
        The node-level model the matrices were made from.
    slope : ndarray, shape (m,)
        Friction slope ``S`` moved into the linear part, N s/m.
    A : ndarray, shape (n, n)
        The augmented state matrix with the slope moved in, ``A_S = A + Bf S Cv``.
    B1, B2 : ndarray, shape (n,)
        Unit white noise inputs of the front and rear road filter, m s^-1/2.
    tau : float
        Wheelbase delay, s.
    independent : bool
        Whether the rear road is independent of the front one.
    Q : tuple of three ndarray, shape (n, n)
        Exact per-step covariances of the noise's effect on the state: front, rear,
        front-rear.
    ca : ndarray, shape (m,) or None
        Coefficient of each port's asymmetric-damper term ``ca |v|``, N s/m (None: no
        port has one).
    feed : ndarray, shape (p, m) or None
        Direct feed of the port forces into the p outputs (None: the model's ``Df``,
        the inerters alone).
    n0 : int
        Index of the first road filter state (default: after the model's states).
    parts : int
        Independent road parts P (1; a full car's symmetric and antisymmetric parts, 2):
        ``Gf``, ``Gr`` have ``P * NB`` columns, part ``j``'s ``NB`` after part ``j-1``'s,
        and its front and rear road filter are the states ``n0 + 2j``, ``n0 + 2j + 1``.
    road_rows : ndarray, shape (r, n)
        The road elevation under each wheel (m) on the state: the front and the rear
        road filter (``r = 2``), or a full car's four wheels' (the parts through their
        coherence filters, :data:`lti.tracks.WHEEL_MIX`).
    starts : tuple of (int, ndarray, ndarray, ndarray)
        A full car's coherence filter states' stationary start given their road filter
        state: ``(road state, filter states, gain, cholesky factor)`` per copy.
    """

    Phi: np.ndarray
    G0: np.ndarray
    G1h: np.ndarray
    Gf: np.ndarray  # (n, 4) front noise gains
    Gr: np.ndarray  # (n, 4) rear noise gains
    C: np.ndarray
    Cv: np.ndarray
    c1: np.ndarray
    f0: np.ndarray
    lag: int
    h: float
    residual: float
    model: FluidNodeModel = field(repr=False)
    slope: np.ndarray
    A: np.ndarray = field(repr=False)
    B1: np.ndarray = field(repr=False)
    B2: np.ndarray = field(repr=False)
    tau: float
    independent: bool
    Q: tuple = field(repr=False)  # exact per-step noise covariances
    ca: np.ndarray | None = None
    feed: np.ndarray | None = field(default=None, repr=False)
    n0: int = -1
    parts: int = 1
    road_rows: np.ndarray | None = field(default=None, repr=False)
    starts: tuple = field(default=(), repr=False)

    def __post_init__(self) -> None:
        if self.n0 < 0:  # the half car's layout: the vehicle states, then the two roads
            self.n0 = self.model.n_states
        if self.road_rows is None:
            self.road_rows = np.zeros((2, self.Phi.shape[0]))
            self.road_rows[0, self.n0] = self.road_rows[1, self.n0 + 1] = 1.0


def noise_basis(alpha: float, h: float, panels: int = 1,
                nodes: int = 24) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return Gauss nodes and weights on ``[0, h]`` and the four orthonormal noise functions.

    The raw functions are the road kernel ``e^{-alpha(h-s)}`` and the Legendre polynomials
    P0..P2 on [0, h]; modified Gram-Schmidt with re-orthogonalisation keeps them
    orthonormal to rounding even though the kernel is nearly constant over a short step.

    Parameters
    ----------
    alpha : float
        Road filter pole, 1/s.
    h : float
        Step, s.
    panels : int, default 1
        Number of equal panels of the composite Gauss-Legendre rule.
    nodes : int, default 24
        Gauss-Legendre nodes per panel.

    Returns
    -------
    s : ndarray, shape (panels * nodes,)
        Quadrature nodes, s.
    w : ndarray, shape (panels * nodes,)
        Quadrature weights, s.
    psi : ndarray, shape (NB, panels * nodes)
        The :data:`NB` = 4 functions at the nodes, orthonormal under the weights
        (``psi * w @ psi.T`` is the identity), 1/sqrt(s).

    Examples
    --------
    >>> import numpy as np
    >>> from nonlinear.simulator.integrator import noise_basis
    >>> s, w, psi = noise_basis(alpha=2.0, h=1e-3)
    >>> psi.shape, round(float(w.sum()), 12)
    ((4, 24), 0.001)
    >>> bool(np.allclose(psi * w @ psi.T, np.eye(4)))
    True
    """
    x, wq = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(0.0, h, panels + 1)
    half = (edges[1:] - edges[:-1]) / 2
    s = ((edges[:-1] + edges[1:]) / 2)[:, None] + half[:, None] * x
    w = (half[:, None] * wq).ravel()
    s = s.ravel()
    u = 2 * s / h - 1
    raw = [np.exp(-alpha * (h - s)), np.ones_like(s), u, (3 * u**2 - 1) / 2]
    out: list[np.ndarray] = []
    for f in raw:
        g = f.copy()
        for _ in range(2):
            for q in out:
                g = g - np.sum(w * g * q) * q
        out.append(g / math.sqrt(np.sum(w * g * g)))
    return s, w, np.array(out)


#: Largest relative error of the eigen-decomposition route to the noise kernel, checked
#: against expm at the step's ends (beyond it, expm at every quadrature node).
KERNEL_TOL = 1e-12


def _kernel_columns(A, cols, t) -> np.ndarray:
    """``e^{A t_k}[:, cols]`` for every ``t_k``, shape (len(t), n, len(cols)).

    By the eigen-decomposition of ``A`` (one instead of 24 matrix exponentials), accepted
    only if it agrees with :func:`scipy.linalg.expm` at the smallest and largest ``t`` to
    :data:`KERNEL_TOL` of each column's largest entry (a nearly defective ``A`` fails this
    and takes expm at every node).
    """
    n = A.shape[0]
    ends = [int(np.argmin(t)), int(np.argmax(t))]
    refs = [expm(A * t[k])[:, cols] for k in ends]
    try:
        lam, V = np.linalg.eig(A)
        W = np.linalg.solve(V, np.eye(n)[:, cols])
        K = np.einsum("ij,kj,jc->kic", V, np.exp(np.outer(t, lam)), W)
        ok = np.all(np.isfinite(K)) and np.abs(K.imag).max() <= KERNEL_TOL * np.abs(K).max()
        for k, ref in zip(ends, refs):
            ok = ok and np.all(np.abs(K[k].real - ref) <= KERNEL_TOL * np.abs(ref).max(axis=0))
        if ok:
            return K.real
    except np.linalg.LinAlgError:
        pass
    return np.array([expm(A * tk)[:, cols] for tk in t])


def _flow(A, Bf, sigma, n0, alpha, h, parts=1):
    """Phi, G0, G1/h, noise gains Gf, Gr, the noise residual of ``A`` for step ``h``, and
    the exact per-step covariances (front, rear, front-rear) of the noise's effect on the
    state, by the same Gauss quadrature; ``parts`` independent road parts, part ``j``'s
    front and rear road filter at ``n0 + 2j``, ``n0 + 2j + 1`` (their gains side by side,
    their covariances summed)."""
    n, mi = Bf.shape
    Z = np.zeros((n + 2 * mi, n + 2 * mi))
    Z[:n, :n], Z[:n, n : n + mi] = A, Bf
    Z[n : n + mi, n + mi :] = np.eye(mi)
    F = expm(Z * h)
    Phi, G0, G1 = F[:n, :n], F[:n, n : n + mi], F[:n, n + mi :]
    s, w, psi = noise_basis(alpha, h)
    kern = _kernel_columns(A, list(range(n0, n0 + 2 * parts)), h - s)  # (nodes, n, 2P)
    gf, gr, qs = [], [], [np.zeros((n, n)) for _ in range(3)]
    for j in range(parts):
        g1 = kern[:, :, 2 * j] * sigma  # response to the front road-filter noise, (nodes, n)
        g2 = kern[:, :, 2 * j + 1] * sigma
        gf.append(np.einsum("k,jk,kn->nj", w, psi, g1))
        gr.append(np.einsum("k,jk,kn->nj", w, psi, g2))
        for q, (a, b) in zip(qs, ((g1, g1), (g2, g2), (g1, g2))):  # exact per-step covariances
            q += np.einsum("k,ki,kj->ij", w, a, b)
    Gf, Gr, Q = np.hstack(gf), np.hstack(gr), tuple(qs)
    total = np.diag(Q[0])
    kept = (Gf**2).sum(axis=1)
    live = total > 1e-9 * total.max()
    residual = float(max(np.max((total[live] - kept[live]) / total[live]), 0.0))
    return Phi, G0, G1 / h, Gf, Gr, residual, Q


def delay_steps(case: Case, h: float) -> int:
    """Return the number of steps of ``h`` in a case's wheelbase delay.

    Parameters
    ----------
    case : Case
        The case; its :attr:`Case.tau` is the delay.
    h : float
        Step, s.

    Returns
    -------
    int
        ``tau / h`` (at least 1), or 0 for an independent rear road.

    Raises
    ------
    ValueError
        If ``h`` does not divide ``tau`` (to a relative 1e-9).
    """
    if case.independent:
        return 0
    tau = case.tau
    lag = int(round(tau / h))
    if lag < 1 or abs(lag * h - tau) > 1e-9 * tau:
        raise InputError(f"dt must divide the wheelbase delay tau = {tau:g} s, got {h!r} "
                         f"(case {case.label!r}; default_dt() picks one, or use "
                         "independent=True)")
    return lag


@dataclass(frozen=True, eq=False)
class System:
    """Augmented continuous system that step matrices are made from (:func:`discretise`).

    ``x' = A x + Bf F(Cv x) + B1 w_f + B2 w_r``, outputs ``C x``: the vehicle states (and any
    states appended to them), then the front and rear road filter at ``n0`` and ``n0 + 1``,
    driven by unit white noise (or by a road input's coefficients, :mod:`.road_input`)
    through ``sigma = B1[n0]``; ``c1``, ``f0`` (per port, N s^2/m^2 and N) are the fluid law
    of each port (zero for a port whose force law is not the fluid inerter's).

    Attributes
    ----------
    A : ndarray, shape (n, n)
        State matrix, SI (1/s, 1/s^2 ...).
    B1, B2 : ndarray, shape (n,)
        Unit white noise inputs of the front and rear road filter, m s^-1/2.
    C : ndarray, shape (p, n)
        Output matrix.
    Bf : ndarray, shape (n, m)
        Input matrix of the port forces (N).
    Cv : ndarray, shape (m, n)
        Port velocities ``v = Cv x``, m/s.
    c1, f0 : ndarray, shape (m,)
        Quadratic damping (N s^2/m^2) and seal friction (N) of each port.
    n0 : int
        Index of the front road filter state.
    alpha : float
        Road filter pole, 1/s.
    lag : int
        Wheelbase delay in steps of the step it was made for (0: the rear input is its own).
    tau : float
        Wheelbase delay, s.
    independent : bool
        Whether the rear road is independent of the front one.
    model : FluidNodeModel
        The node-level model the system was built from.
    ca : ndarray, shape (m,) or None, default None
        Coefficient of each port's asymmetric-damper term ``ca |v|``, N s/m
        (:mod:`nonlinear.asymmetric_damper`; None: no port has one).
    feed : ndarray, shape (p, m) or None, default None
        Direct feed of the port forces into the p outputs, when it is not the model's
        ``Df`` (asymmetric damper ports appended).
    parts : int, default 1
        Independent road parts P (a full car's two: :class:`Discrete`); ``B1``, ``B2``
        then have shape (n, P) and the road filters are the states ``n0 .. n0 + 2P - 1``.
    road_rows : ndarray, shape (r, n), optional
        The road under each wheel on the state (default the two road filters).
    starts : tuple, default ()
        A full car's coherence filter states' stationary start (:class:`Discrete`).
    """

    A: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    C: np.ndarray
    Bf: np.ndarray
    Cv: np.ndarray
    c1: np.ndarray
    f0: np.ndarray
    n0: int
    alpha: float
    lag: int
    tau: float
    independent: bool
    model: FluidNodeModel = field(repr=False)
    ca: np.ndarray | None = None
    feed: np.ndarray | None = field(default=None, repr=False)
    parts: int = 1
    road_rows: np.ndarray | None = field(default=None, repr=False)
    starts: tuple = field(default=(), repr=False)


def step_matrices(system: System, h: float, slope: np.ndarray | None = None) -> Discrete:
    """Compute the exact linear flow, ETD2 force integrals and noise gains of a system.

    The flow and both force integrals come from one block matrix exponential of ``A_S = A
    + Bf S Cv``; the noise gains from Gauss quadrature of the road filters' kernels against
    :func:`noise_basis`.

    Parameters
    ----------
    system : System
        The augmented continuous system.
    h : float
        Step, s.
    slope : ndarray, shape (m,), optional
        Friction slope ``S`` of each port moved into the exact linear part, N s/m
        (default: zero, the plain scheme).

    Returns
    -------
    Discrete
        The step matrices.
    """
    A, Bf, Cv = system.A, system.Bf, system.Cv
    mi = Bf.shape[1]
    slope = np.zeros(mi) if slope is None else np.asarray(slope, dtype=float).reshape(mi)
    AS = A + Bf @ (slope[:, None] * Cv) if mi else A
    n0 = system.n0
    sigma = float(np.reshape(system.B1, (A.shape[0], -1))[n0, 0])
    Phi, G0, G1h, Gf, Gr, residual, Q = _flow(AS, Bf, sigma, n0, system.alpha, h, system.parts)
    return Discrete(Phi, G0, G1h, Gf, Gr, system.C, Cv, system.c1, system.f0, system.lag, h,
                    residual, system.model, slope, AS, system.B1, system.B2, system.tau,
                    system.independent, Q, system.ca, system.feed, n0, system.parts,
                    system.road_rows, system.starts)


def discretise(case: Case, h: float, veps: float = DEFAULT_VEPS,
               slope: np.ndarray | None = None) -> Discrete:
    """Compute the exact linear flow, ETD2 force integrals and noise gains of one case.

    Builds the case's node-level model with its fluid inerters
    (:func:`nonlinear.model.build_fluid_model`), appends the two road filters of eq (23)
    (:func:`lti.norm.augment_arrays`; a full car's road parts and coherence filters:
    :func:`two_tracks`) and makes the step matrices (:func:`step_matrices`).
    With ``case.damper_asymmetry != 1`` every damper is a port too, after the inerters
    (:func:`nonlinear.asymmetric_damper.damper_ports`).

    Parameters
    ----------
    case : Case
        The simulation case.
    h : float
        Step, s; must divide the wheelbase delay unless ``case.independent``.
    veps : float, default DEFAULT_VEPS
        Friction regularisation velocity, m/s (validated here; the matrices do not depend
        on it).
    slope : ndarray, shape (m,), optional
        Friction slope of each port moved into the exact linear part, N s/m (default:
        zero; zero for the damper ports).

    Returns
    -------
    Discrete
        The step matrices.

    Raises
    ------
    TypeError
        If ``case`` is not a :class:`Case`.
    ValueError
        If ``h`` or ``veps`` is not positive and finite, or ``h`` does not divide the
        wheelbase delay.

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from nonlinear.simulator import Case, discretise
    >>> d = discretise(Case(Scenario(road="C", speed=20.0), "S1"), 1e-3)
    >>> d.Phi.shape, d.Cv.shape, d.lag
    ((12, 12), (2, 12), 140)
    """
    if not isinstance(case, Case):
        raise InputTypeError(f"case must be a Case, got {case!r}")
    h = positive_finite("dt", h)
    positive_finite("veps", veps)
    m = build_fluid_model(case.vehicle, case.suspension, case.fluid)
    lag = delay_steps(case, h)
    mi = m.Bf.shape[1]
    if case.vehicle.kind == "full":  # both tracks: each part's road filters and coherence
        A, B1, B2, Cy, n0, rows, starts = two_tracks(m, case)
        parts = B1.shape[1]
    else:
        A, B1, B2, Cy = augment_arrays(m.A, m.E, m.C, m.D, case.road, case.speed)
        n0, parts, rows, starts = m.n_states, 1, None, ()
    n, nm = A.shape[0], m.n_states
    Bf = np.zeros((n, mi))
    Bf[:nm] = m.Bf
    Cv = np.zeros((mi, n))
    Cv[:, :nm] = m.Cv
    c1 = np.array([p.c1 for p in m.fluid])
    f0 = np.array([p.f0 for p in m.fluid])
    ca = feed = None
    if case.damper_asymmetry != 1.0:  # R = 1 adds nothing: bit-identical to the linear damper
        ports = damper_ports(case.vehicle, case.suspension, case.parallel,
                             case.damper_asymmetry)
        k = ports.ca.size
        Bf = np.hstack([Bf, np.vstack([ports.Bf, np.zeros((2, k))])])
        Cv = np.vstack([Cv, np.hstack([ports.Cv, np.zeros((k, 2))])])
        c1, f0 = np.concatenate([c1, np.zeros(k)]), np.concatenate([f0, np.zeros(k)])
        ca = np.concatenate([np.zeros(mi), ports.ca])
        feed = np.hstack([m.Df, ports.Df])
    system = System(A, B1, B2, Cy, Bf, Cv, c1, f0, n0, case.road.pole(case.speed), lag,
                    case.tau, case.independent, m, ca, feed, parts, rows, starts)
    return step_matrices(system, h, slope)


def two_tracks(m: FluidNodeModel, case: Case) -> tuple:
    """A full car's model on two road tracks: the states the simulator integrates.

    The road parts of :mod:`lti.tracks` (symmetric, and antisymmetric unless the tracks are
    identical), each eq (23)'s road filter then its coherence filter
    (:func:`lti.coherence.shaping_filters`), front and delayed rear copies
    (:func:`lti.tracks.road_chains`), ordered: the model's states, the coherence filters'
    states, then the road filters ``[part 0 front, part 0 rear, part 1 front, part 1
    rear]``, each part driven by its own white noise.

    Parameters
    ----------
    m : FluidNodeModel
        The full car's node model (four road inputs).
    case : Case
        The case (road, speed, coherence).

    Returns
    -------
    A : ndarray, shape (n, n)
    B1, B2 : ndarray, shape (n, P)
        Unit white noise of each part's front and rear road filter, m s^-1/2.
    C : ndarray, shape (11, n)
        The raw outputs on the state.
    n0 : int
        The first road filter state.
    road_rows : ndarray, shape (4, n)
        The road under each wheel (fl, fr, rl, rr), m.
    starts : tuple
        Per copy with a coherence filter: ``(road state, filter states, gain, cholesky)``
        of the filter states' stationary distribution given the road filter's state.
    """
    n, coherence = m.n_states, case.scenario.coherence
    assert coherence is not None  # a full car's scenario sets it
    Ar, B1, B2, U, heads = road_chains(case.road, case.speed, coherence,
                                       track_width(case.vehicle), n)  # type: ignore[arg-type]  # a FullCar
    N = Ar.shape[0]
    filters = [i for i in range(n, N) if i not in heads]
    order = list(range(n)) + filters + heads
    new = {old: i for i, old in enumerate(order)}
    Aa, Ca = with_chains(m.A, m.E, m.C, m.D, Ar, U)
    T = np.eye(N)[order]  # the new state is T times the old
    starts = []
    for r0, r1 in zip(heads, [*heads[1:], N]):  # a copy: its road filter, its filter states
        if r1 - r0 == 1:
            continue
        Ac, Bc = Ar[r0:r1, r0:r1], (B1 + B2)[r0:r1].sum(axis=1)
        S = solve_continuous_lyapunov(Ac, -np.outer(Bc, Bc))
        gain = S[1:, 0] / S[0, 0]
        cov = S[1:, 1:] - np.outer(gain, S[0, 1:])
        lam, V = np.linalg.eigh(0.5 * (cov + cov.T))
        L = V * np.sqrt(np.maximum(lam, 0.0))  # L L^T = cov (rounding's negatives dropped)
        starts.append((new[r0], np.array([new[i] for i in range(r0 + 1, r1)]), gain, L))
    return (T @ Aa @ T.T, T @ B1, T @ B2, Ca @ T.T, n + len(filters), U @ T.T, tuple(starts))


def etd2_step(X: np.ndarray, Phi: np.ndarray, G0: np.ndarray, G1h: np.ndarray, Cv: np.ndarray,
              force: Callable[[np.ndarray], np.ndarray],
              noise: np.ndarray | None = None) -> np.ndarray:
    """Take one ETD2RK step (Cox & Matthews 2002) for a batch of column states.

    ``p = Phi x + G0 F(Cv x) + noise``, then ``x' = p + G1h (F(Cv p) - F(Cv x))``.

    Parameters
    ----------
    X : ndarray, shape (B, n, 1)
        States at the start of the step.
    Phi, G0, G1h, Cv : ndarray, shapes (B, n, n), (B, n, m), (B, n, m), (B, m, n)
        Step matrices of each run (:class:`Discrete`).
    force : callable
        ``F(v)`` with ``v`` and the result of shape (B, m, 1), N.
    noise : ndarray, shape (B, n, 1), optional
        The noise's effect on the state over the step (default: none).

    Returns
    -------
    ndarray, shape (B, n, 1)
        States at the end of the step.

    References
    ----------
    S. M. Cox and P. C. Matthews, "Exponential time differencing for stiff systems",
    J. Comput. Phys. 176 (2002) 430-455.
    """
    F = force(Cv @ X)
    P = Phi @ X + G0 @ F
    if noise is not None:
        P += noise
    return P + G1h @ (force(Cv @ P) - F)


class Design:
    """One case's step matrices at every friction slope level combination (lazily).

    Level 0 is the plain step (``S = 0``); level ``j >= 1`` of a port is the slope
    ``f0/v_eps * LEVEL_RATIO**(j - L)``, with ``L`` the port's top level (the full slope).

    Parameters
    ----------
    case : Case
        The case.
    h : float
        Step, s.
    veps : float
        Friction regularisation velocity, m/s.
    system : System, optional
        Step matrices of this system instead of the case's own (:func:`discretise`); the
        case then only names the run.

    Attributes
    ----------
    base : Discrete
        The plain step matrices (every port at level 0).
    m : int
        Number of ports.
    smax : ndarray, shape (m,)
        Full friction slope ``f0/v_eps`` of each port, N s/m.
    g0 : ndarray, shape (m,)
        ``|diag(Cv G0)|`` of the plain step, s/kg.
    L : ndarray of int, shape (m,)
        Top level of each port (0: the friction always stays explicit).
    cache : dict
        Level combination (tuple of int) -> :class:`Discrete`.
    """

    def __init__(self, case: Case, h: float, veps: float, system: System | None = None):
        self.case, self.h, self.veps, self.system = case, h, veps, system
        self.base = discretise(case, h, veps) if system is None else step_matrices(system, h)
        d = self.base
        self.m = d.Cv.shape[0]
        self.smax = d.f0 / veps
        cg = np.abs(np.diag(d.Cv @ d.G0)) if self.m else np.zeros(0)
        self.g0 = cg
        gain = self.g0 * self.smax
        with np.errstate(divide="ignore"):
            D = np.log(np.maximum(gain, 1e-300) / FRICTION_GAIN_FREE) / math.log(LEVEL_RATIO)
        self.L = np.where(gain > FRICTION_GAIN_FREE, np.ceil(D) + 1, 0).astype(int)
        self.cache = {tuple([0] * self.m): d}

    def slopes(self, levels: npt.ArrayLike) -> np.ndarray:
        """Return the friction slope of each port at the given levels.

        Parameters
        ----------
        levels : array_like of int, shape (m,)
            Level of each port (0: no slope moved).

        Returns
        -------
        ndarray, shape (m,)
            Slopes, N s/m.
        """
        lv = np.asarray(levels)
        return np.where(lv > 0, self.smax * LEVEL_RATIO ** (lv - self.L).astype(float), 0.0)

    def level(self, levels: tuple) -> Discrete:
        """Return the step matrices at a level combination, computed when first asked.

        Parameters
        ----------
        levels : tuple of int
            Level of each port.

        Returns
        -------
        Discrete
            The step matrices with :meth:`slopes` of ``levels`` moved into the linear part.
        """
        d = self.cache.get(levels)
        if d is None:
            d = (discretise(self.case, self.h, self.veps, self.slopes(levels))
                 if self.system is None else step_matrices(self.system, self.h,
                                                           self.slopes(levels)))
            self.cache[levels] = d
        return d

    @property
    def top(self) -> tuple:
        """Top level of each port (the full slope ``f0/v_eps``), tuple of int."""
        return tuple(int(x) for x in self.L)


class Engine:
    """Batched ETD2RK stepping of many runs, each with its own friction slope levels.

    Parameters
    ----------
    designs : list of Design
        The designs the runs take their step matrices from.
    run_design : ndarray of int, shape (B,)
        The design of each run.
    veps : float
        Friction regularisation velocity, m/s.
    level_check : callable
        ``level_check(disc, label, what) -> str``: why a friction slope level combination
        met for the first time fails the step limits ("" if it passes); a failure is
        raised as ValueError.
    """

    def __init__(self, designs: list, run_design: np.ndarray, veps: float,
                 level_check: Callable[[Discrete, str, str], str]):
        self.designs, self.rd, self.veps = designs, run_design, veps
        self.level_check = level_check
        B = len(run_design)
        self.n = n = max(d.base.Phi.shape[0] for d in designs)
        self.mi = mi = max(d.m for d in designs)
        self.Phi = np.zeros((B, n, n))
        self.G0, self.G1h = np.zeros((B, n, mi)), np.zeros((B, n, mi))
        nb = max(d.base.Gf.shape[1] for d in designs)  # NB per road part
        self.Gf, self.Gr = np.zeros((B, n, nb)), np.zeros((B, n, nb))
        self.Cv = np.zeros((B, mi, n))
        self.c1, self.f0 = np.zeros((B, mi, 1)), np.zeros((B, mi, 1))
        self.ca = np.zeros((B, mi, 1))  # asymmetric dampers' |v| coefficients, N s/m
        self.S = np.zeros((B, mi, 1))
        self.gcur = np.zeros((B, mi))  # |diag(Cv G0)| of each run's current step matrices
        self.L = np.zeros((B, mi), dtype=int)
        self.g0 = np.zeros((B, mi))
        self.lgs = np.full((B, mi), -np.inf)  # log(g0 smax)
        for b, j in enumerate(run_design):
            d = designs[j]
            self._load(b, d.base, np.zeros(d.m))
            nj, mj = d.base.Phi.shape[0], d.m
            self.Cv[b, :mj, :nj] = d.base.Cv
            self.c1[b, :mj, 0], self.f0[b, :mj, 0] = d.base.c1, d.base.f0
            if d.base.ca is not None:
                self.ca[b, :mj, 0] = d.base.ca
            self.L[b, :mj], self.g0[b, :mj] = d.L, d.g0
            with np.errstate(divide="ignore"):
                self.lgs[b, :mj] = np.log(d.g0 * d.smax)
        self.lev = np.zeros((B, mi), dtype=int)
        self.adaptive = bool(np.any(self.L > 0))
        self.asymmetric = bool(np.any(self.ca))
        self.nonlinear = bool(np.any(self.c1) or np.any(self.f0) or self.asymmetric) and mi > 0
        self.quadratic = bool(np.any(self.c1))
        self.vmax = np.zeros((B, mi))
        self.gmax = np.zeros((B, mi))
        self.residual = max(d.base.residual for d in designs)
        self.level_seconds = 0.0  # wall time spent on new level combinations, s
        self.level_cpu = 0.0  # and this thread's CPU time, s

    def _load(self, b: int, d: Discrete, slope) -> None:
        nj, mj = d.Phi.shape[0], d.Cv.shape[0]
        self.Phi[b, :nj, :nj] = d.Phi
        self.G0[b, :nj, :mj], self.G1h[b, :nj, :mj] = d.G0, d.G1h
        self.Gf[b, :nj, :d.Gf.shape[1]], self.Gr[b, :nj, :d.Gr.shape[1]] = d.Gf, d.Gr
        self.S[b, :mj, 0] = slope
        self.gcur[b, :mj] = np.abs(np.einsum("ij,ji->i", d.Cv, d.G0))

    def _levels(self, V) -> None:
        """Pick each port's slope level from its velocity at the start of the step."""
        u = np.abs(V[..., 0]) / self.veps
        lsech2 = -2.0 * (u + np.log1p(np.exp(-2.0 * u)) - math.log(2.0))
        lev = self.L + np.rint(lsech2 / math.log(LEVEL_RATIO)).astype(int)
        lev = np.clip(lev, 1, None)
        lev[(self.L == 0) | (self.lgs + lsech2 <= math.log(FRICTION_GAIN_FREE))] = 0
        changed = np.flatnonzero(np.any(lev != self.lev, axis=1))
        for b in changed:
            d = self.designs[self.rd[b]]
            key = tuple(int(x) for x in lev[b, : d.m])
            new = key not in d.cache
            if new:  # a level combination met for the first time: check its step limits
                t, c = time.perf_counter(), time.thread_time()
                disc = d.level(key)
                why = self.level_check(disc, d.case.label,
                                       f" at friction slope levels {key}")
                self.level_seconds += time.perf_counter() - t
                self.level_cpu += time.thread_time() - c
                if why:
                    raise InputError(why)
            else:
                disc = d.level(key)
            self.residual = max(self.residual, disc.residual)
            self._load(int(b), disc, d.slopes(key))
        self.lev = lev

    def force(self, V: np.ndarray) -> np.ndarray:
        """Evaluate the explicit remainder ``c1 v|v| + f0 tanh(v/v_eps) - S v``.

        With asymmetric dampers, ``+ ca |v|`` (:mod:`nonlinear.asymmetric_damper`).

        Parameters
        ----------
        V : ndarray, shape (B, m, 1)
            Port velocities of every run, m/s.

        Returns
        -------
        ndarray, shape (B, m, 1)
            The force, N.
        """
        F = self.c1 * V * np.abs(V) + self.f0 * np.tanh(V / self.veps) - self.S * V
        return F + self.ca * np.abs(V) if self.asymmetric else F

    def step(self, X: np.ndarray, noise: np.ndarray | None = None, xf: np.ndarray | None = None,
             xr: np.ndarray | None = None) -> np.ndarray:
        """Advance every run by one step.

        Each run's friction slope levels are picked from its port velocities at the start
        of the step (a new level combination is checked by ``level_check``).

        Parameters
        ----------
        X : ndarray, shape (B, n, 1)
            States at the start of the step.
        noise : ndarray, shape (B, n, 1), optional
            The noise's effect on the state over the step.
        xf, xr : ndarray, shape (B, NB), optional
            Coefficients of the front and rear road filter's input on the noise basis
            functions (:mod:`.road_input`), given together, used when ``noise`` is not.

        Returns
        -------
        ndarray, shape (B, n, 1)
            States at the end of the step.

        Raises
        ------
        ValueError
            If a friction slope level combination met for the first time fails the step
            limits.
        """
        if not self.nonlinear:
            return self.Phi @ X + noise if noise is not None else self.Phi @ X
        V = self.Cv @ X
        if self.adaptive:
            self._levels(V)
        if self.quadratic:
            av = np.abs(V[..., 0])
            np.maximum(self.vmax, av, out=self.vmax)
            np.maximum(self.gmax, av * self.gcur, out=self.gmax)
        F = self.force(V)
        P = self.Phi @ X + self.G0 @ F
        if noise is not None:
            P += noise
        elif xf is not None:
            P += self.Gf @ xf[..., None] + self.Gr @ xr[..., None]  # type: ignore[index]  # xf and xr come together
        return P + self.G1h @ (self.force(self.Cv @ P) - F)

    def quadratic_gain(self) -> np.ndarray:
        """Return the largest explicit loop gain ``2 c1 |v| |diag(Cv G0)|`` met so far.

        ``G0`` is that of the step's own friction level: a locked seal takes the force
        off the explicit quadratic term.

        Returns
        -------
        ndarray, shape (B, m)
            The gain per run and port, dimensionless.
        """
        return 2.0 * self.c1[..., 0] * self.gmax
