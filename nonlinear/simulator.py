"""Fixed-step time simulation of half-cars with fluid inerters on random roads, batched.

Integrator
----------
The state of each case is the node-level model of :mod:`.model` plus the two road filters
of eq (23) (rear = front delayed by ``tau = (a+b)/u``).  Writing the nonlinear force of the
inerters as ``F(v) = c1 v|v| + f0 tanh(v/v_eps)`` (``v = Cv x``), the system is
``x' = A x + Bf F(Cv x) + B1 w(t) + B2 w(t - tau)``.  One step of length ``h`` is the
exponential Runge-Kutta scheme ETD2RK of Cox & Matthews (2002)::

    p       = Phi x_k + G0 F(x_k) + noise_k
    x_{k+1} = p + G1/h (F(p) - F(x_k))

with ``Phi = e^{Ah}``, ``G0 = int_0^h e^{As} ds Bf`` and ``G1 = int_0^h e^{A(h-s)} s ds Bf``,
all from one block matrix exponential.  The linear part, including the stiff parasitic
damping ``c2`` and every spring and damper, is integrated exactly; only the nonlinear force
carries a (second-order) error.  ``h`` is chosen so that ``tau/h`` is an integer.

Road noise: the white noise over each step is represented by four orthonormal functions
on ``[0, h]``: the road filter's own kernel ``e^{-alpha(h-s)}`` (so the road elevation is
the exact AR(1) of :func:`lti.road.generate_profile`) and the next three polynomial modes.
The vehicle states' share of the noise within a step is projected onto these; the fraction
of it that this drops is computed for every state that receives noise (more than 1e-9 of
the largest) and reported as ``noise_residual`` (about 1e-7 at the default step).  Every
case with the same seed sees the same white noise: common random numbers across layouts.

Friction: ``sgn`` is regularised as ``tanh(v/v_eps)``; the convergence of the RMS in
``v_eps`` and ``h`` is shown in the tests and in ``reports/reproduction.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from lti.network import Strut
from lti.road import Road
from lti.vehicle import HalfCar

from .model import NodeModel, build

NB = 4  # noise basis functions per step

__all__ = ["Case", "SimResult", "simulate", "discretise", "DEFAULT_DT", "DEFAULT_VEPS",
           "nonlinear_force", "etd2_step", "free_response"]

#: Default step, s (see the convergence study in reports/reproduction.md).
DEFAULT_DT = 2e-3
#: Default friction regularisation velocity, m/s.
DEFAULT_VEPS = 1e-3


@dataclass(frozen=True)
class Case:
    """One simulation case: a design, its fluid inerters and a road.

    ``fluid`` is a FluidParams for every inerter, or a dict ``{(axle, name): FluidParams}``.
    """

    label: str
    front: Strut
    rear: Strut
    road: Road
    speed: float
    fluid: object = None
    vehicle: HalfCar = HalfCar()


def nonlinear_force(v, c1, f0, veps):
    """``c1 v|v| + f0 tanh(v/v_eps)``, N: the fluid inerter's nonlinear parasitic force."""
    return c1 * v * np.abs(v) + f0 * np.tanh(v / veps)


@dataclass
class Discrete:
    """Step matrices of one case for a fixed step (see :func:`discretise`)."""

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
    model: NodeModel = field(repr=False, default=None)


def _basis(alpha, h, panels=1, nodes=24):
    """Composite Gauss nodes/weights on [0, h] and the four orthonormal noise functions.

    The raw functions are the road kernel ``e^{-alpha(h-s)}`` and the Legendre polynomials
    P0..P2 on [0, h]; modified Gram-Schmidt with re-orthogonalisation keeps them
    orthonormal to rounding even though the kernel is nearly constant over a short step.
    Returns (s, w, psi) with psi of shape (NB, panels * nodes).
    """
    x, wq = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(0.0, h, panels + 1)
    half = (edges[1:] - edges[:-1]) / 2
    s = ((edges[:-1] + edges[1:]) / 2)[:, None] + half[:, None] * x
    w = (half[:, None] * wq).ravel()
    s = s.ravel()
    u = 2 * s / h - 1
    raw = [np.exp(-alpha * (h - s)), np.ones_like(s), u, (3 * u**2 - 1) / 2]
    out = []
    for f in raw:
        g = f.copy()
        for _ in range(2):
            for q in out:
                g = g - np.sum(w * g * q) * q
        out.append(g / math.sqrt(np.sum(w * g * g)))
    return s, w, np.array(out)


def discretise(case: Case, h: float) -> Discrete:
    """Exact linear flow, ETD2 force integrals and noise gains of one case for step ``h``."""
    m = build(case.vehicle, case.front, case.rear, case.fluid)
    alpha, sigma = case.road.pole(case.speed), case.road.gain(case.speed)
    tau = case.road.delay(case.vehicle.wheelbase, case.speed)
    lag = int(round(tau / h))
    if lag < 1 or abs(lag * h - tau) > 1e-9 * tau:
        raise ValueError(f"dt must divide the wheelbase delay tau = {tau:g} s, got {h!r}")
    n0, mi = m.n_states, m.Bf.shape[1]
    n = n0 + 2
    A = np.zeros((n, n))
    A[:n0, :n0], A[:n0, n0:] = m.A, m.E
    A[n0, n0] = A[n0 + 1, n0 + 1] = -alpha
    Bf = np.zeros((n, mi))
    Bf[:n0] = m.Bf
    Z = np.zeros((n + 2 * mi, n + 2 * mi))
    Z[:n, :n], Z[:n, n : n + mi] = A, Bf
    Z[n : n + mi, n + mi :] = np.eye(mi)
    F = expm(Z * h)
    Phi, G0, G1 = F[:n, :n], F[:n, n : n + mi], F[:n, n + mi :]
    s, w, psi = _basis(alpha, h)
    kern = np.array([expm(A * (h - si)) for si in s])  # (nodes, n, n)
    g1 = kern[:, :, n0] * sigma  # response to the front road-filter noise, (nodes, n)
    g2 = kern[:, :, n0 + 1] * sigma
    Gf = np.einsum("k,jk,kn->nj", w, psi, g1)
    Gr = np.einsum("k,jk,kn->nj", w, psi, g2)
    total = np.einsum("k,kn->n", w, g1**2)
    kept = (Gf**2).sum(axis=1)
    live = total > 1e-9 * total.max()
    residual = float(np.max((total[live] - kept[live]) / total[live]))
    Cy = np.zeros((6, n))
    Cy[:, :n0], Cy[:, n0:] = m.C, m.D
    Cv = np.zeros((mi, n))
    Cv[:, :n0] = m.Cv
    c1 = np.array([p.c1 for p in m.fluid])
    f0 = np.array([p.f0 for p in m.fluid])
    return Discrete(Phi, G0, G1 / h, Gf, Gr, Cy, Cv, c1, f0, lag, h, residual, m)


def etd2_step(X, Phi, G0, G1h, Cv, force, noise=None):
    """One ETD2RK step for a batch of column states.

    Parameters
    ----------
    X : ndarray, shape (B, n, 1)
    Phi, G0, G1h, Cv : ndarray, shapes (B, n, n), (B, n, m), (B, n, m), (B, m, n)
    force : callable
        ``F(v)`` with ``v`` and the result of shape (B, m, 1), N.
    noise : ndarray, shape (B, n, 1), optional

    Returns
    -------
    ndarray, shape (B, n, 1)
    """
    F = force(Cv @ X)
    P = Phi @ X + G0 @ F
    if noise is not None:
        P += noise
    return P + G1h @ (force(Cv @ P) - F)


def free_response(case: Case, x0, t_end: float, dt: float, force=None) -> np.ndarray:
    """Deterministic ETD2RK integration without road noise (for convergence checks).

    Parameters
    ----------
    case : Case
    x0 : ndarray, shape (n,)
        Initial state of the augmented model (vehicle states, then the two road filters).
    t_end, dt : float
        s.
    force : callable, optional
        ``F(v)`` for the inerter ports, N; default the case's fluid law with
        :data:`DEFAULT_VEPS`.

    Returns
    -------
    ndarray, shape (steps + 1, n)
    """
    d = discretise(case, dt)
    if force is None:
        c1, f0 = d.c1[None, :, None], d.f0[None, :, None]
        force = lambda v: nonlinear_force(v, c1, f0, DEFAULT_VEPS)  # noqa: E731
    steps = int(round(t_end / dt))
    X = np.asarray(x0, dtype=float)[None, :, None]
    out = [X[0, :, 0]]
    for _ in range(steps):
        X = etd2_step(X, d.Phi[None], d.G0[None], d.G1h[None], d.Cv[None], force)
        out.append(X[0, :, 0])
    return np.array(out)


@dataclass
class SimResult:
    """Simulation output for a batch of cases.

    Attributes
    ----------
    labels : list of str
    rms : ndarray, shape (cases, 6)
        RMS over all seeds after the burn-in (the last ``n_run mod batches`` steps are not
        counted), SI units (:data:`lti.model.OUTPUTS`).
    ci95 : ndarray, shape (cases, 6)
        Half-width of the 95 % confidence interval of ``rms`` (batch means).
    t : ndarray
        Times of the stored samples, s (from the start, burn-in included; runs with
        different ``dt`` and the same ``store_every * dt`` share this grid).
    y : ndarray, shape (cases, seeds, len(t), len(store))
        Stored samples (every ``store_every`` steps) of the six outputs, then the road
        elevation under the front and the rear wheel (m), the columns picked by ``store``.
    dt : float
        Integration step, s.
    noise_residual : float
        Largest fraction of a state's per-step noise variance not represented (module doc).
    """

    labels: list
    rms: np.ndarray
    ci95: np.ndarray
    t: np.ndarray
    y: np.ndarray
    dt: float
    noise_residual: float
    batch_ms: np.ndarray = field(repr=False, default=None)


def _aggregation(alpha, h_fine, p, nodes=24):
    """Exact map from the noise coefficients of p fine steps to those of one coarse step.

    The coarse basis functions restricted to each fine step lie in the span of the fine
    basis (same exponential rate, polynomials of degree <= 2), so the map is exact up to
    rounding.  Returns T of shape (NB, p * NB).
    """
    _, _, psic = _basis(alpha, p * h_fine, panels=p, nodes=nodes)
    _, wf, psif = _basis(alpha, h_fine, nodes=nodes)
    T = np.zeros((NB, p, NB))
    for q in range(p):
        T[:, q, :] = (psic[:, q * nodes : (q + 1) * nodes] * wf) @ psif.T
    return T.reshape(NB, p * NB)


def simulate(cases: list[Case], duration: float, *, dt: float = DEFAULT_DT, seeds=(0,),
             burn_in: float = 20.0, veps: float = DEFAULT_VEPS, store_every: int = 5,
             batches: int = 20, x0=None, noise_dt: float | None = None,
             store=None) -> SimResult:
    """Simulate every case for every seed, batched, with common random numbers.

    Parameters
    ----------
    cases : list of Case
        All cases must share the speed's delay grid: ``tau/dt`` integer for each.
    duration : float
        Simulated time after the burn-in, s.
    dt : float
        Step, s.
    seeds : sequence of int
        One white-noise realisation per seed, shared by all cases.
    burn_in : float
        Discarded initial time, s (the vehicle starts at rest, the road stationary).
    veps : float
        Friction regularisation velocity, m/s.
    store_every : int
        Keep every n-th sample of the outputs.
    batches : int
        Batch means per seed for the confidence intervals.
    x0 : ndarray, optional
        Initial state (cases, n); for deterministic checks.
    noise_dt : float, optional
        Generate the white noise on this finer grid (``dt`` must be a power-of-two multiple)
        and aggregate it exactly, so that runs with different ``dt`` see the same road.
    store : sequence of int, optional
        Which of the 8 columns to keep in ``y`` (six outputs, front and rear road);
        default all.

    Returns
    -------
    SimResult
    """
    from lti._validate import positive_finite

    duration = positive_finite("duration", duration)
    dt = positive_finite("dt", dt)
    veps = positive_finite("veps", veps)
    if not cases:
        raise ValueError("cases must not be empty")
    seeds = list(seeds)
    disc = [discretise(c, dt) for c in cases]
    nb = len(cases) * len(seeds)
    n = max(d.Phi.shape[0] for d in disc)
    mi = max(d.Cv.shape[0] for d in disc)

    def pad(mat, rows, cols):
        out = np.zeros((rows, cols))
        out[: mat.shape[0], : mat.shape[1]] = mat
        return out

    def stack(attr, rows, cols):
        return np.stack([pad(getattr(d, attr), rows, cols) for d in disc for _ in seeds])

    Phi = stack("Phi", n, n)
    G0, G1h = stack("G0", n, mi), stack("G1h", n, mi)
    Gf, Gr = stack("Gf", n, NB), stack("Gr", n, NB)
    C, Cv = stack("C", 6, n), stack("Cv", mi, n)
    # (B, m, 1) like the port velocities
    c1 = np.stack([np.pad(d.c1, (0, mi - d.c1.size)) for d in disc for _ in seeds])[..., None]
    f0 = np.stack([np.pad(d.f0, (0, mi - d.f0.size)) for d in disc for _ in seeds])[..., None]
    lags = np.array([d.lag for d in disc for _ in seeds])
    road_idx = [(d.model.n_states, d.model.n_states + 1) for d in disc for _ in seeds]
    nonlinear = bool(np.any(c1) or np.any(f0)) and mi > 0

    def force(v):
        return nonlinear_force(v, c1, f0, veps)
    seed_of = np.array([k for _ in disc for k in range(len(seeds))])

    n_burn = int(round(burn_in / dt))
    n_run = int(round(duration / dt))
    if n_run < batches:
        raise ValueError(f"duration must hold at least {batches} steps of dt, got {duration!r}")
    total = n_burn + n_run
    maxlag = int(lags.max())
    p_sub = 1 if noise_dt is None else int(round(dt / noise_dt))
    if p_sub < 1 or abs(p_sub * (noise_dt or dt) - dt) > 1e-12 * dt:
        raise ValueError(f"dt must be an integer multiple of noise_dt, got dt={dt!r}, "
                         f"noise_dt={noise_dt!r}")
    if p_sub > 1:
        alphas = {c.road.pole(c.speed) for c in cases}
        if len(alphas) != 1:
            raise ValueError("noise_dt needs all cases on the same road filter pole (speed)")
        Tagg = _aggregation(alphas.pop(), noise_dt, p_sub)

    def coarse(fine):  # (k, p_sub * NB) fine-step normals -> (k, NB) step coefficients
        return fine if p_sub == 1 else fine @ Tagg.T

    # Per seed, one stream runs forward from t = 0 and one backward from t = 0 (the noise
    # before t = 0 that the rear wheel meets first), both in fine-step units, so the road
    # is the same whatever the batch's cases, their lags or dt (common random numbers).
    fwd = [np.random.default_rng(s) for s in seeds]
    back = [np.random.default_rng([s, 1]) for s in seeds]
    hist = np.stack([coarse(r.standard_normal((maxlag * p_sub, NB))[::-1].reshape(
        maxlag, p_sub * NB)) for r in back], axis=1)  # (maxlag, seeds, NB)
    X = np.zeros((nb, n)) if x0 is None else np.array(x0, dtype=float).reshape(nb, n)
    if x0 is None:
        # the rear road at t = 0 is stationary; the front one is the rear's road tau later,
        # driven by the same noise the rear wheel meets in its first lag steps
        z0 = [r.standard_normal() for r in back]
        for b, (i0, i1) in enumerate(road_idx):
            d = disc[b // len(seeds)]
            lag = d.lag
            phi, g = d.Phi[i0, i0], d.Gf[i0, 0]
            xi = hist[maxlag - lag :, seed_of[b], 0]
            zr = math.sqrt(cases[b // len(seeds)].road.variance()) * z0[seed_of[b]]
            X[b, i1] = zr
            X[b, i0] = phi**lag * zr + g * np.sum(phi ** np.arange(lag - 1, -1, -1) * xi)
    store = list(range(8)) if store is None else list(store)
    chunk = 5000
    n_store = n_run // store_every
    y_store = np.zeros((nb, n_store, len(store)))
    road_rows = np.zeros((nb, 2, n))
    for b, (i0, i1) in enumerate(road_idx):
        road_rows[b, 0, i0] = road_rows[b, 1, i1] = 1.0
    C8 = np.concatenate([C, road_rows], axis=1)
    per_batch = n_run // batches
    batch_ms = np.zeros((nb, batches, 6))
    Xc = X[:, :, None]
    step = 0
    while step < total:
        k = min(chunk, total - step)
        new = np.stack([coarse(r.standard_normal((k, p_sub * NB))) for r in fwd], axis=1)
        allxi = np.concatenate([hist, new], axis=0)
        # front uses the new coefficients; rear those of lag steps earlier
        xf = new[:, seed_of, :]  # (k, nb, NB)
        idx = maxlag - lags[None, :] + np.arange(k)[:, None]  # (k, nb)
        xr = allxi[idx, seed_of[None, :], :]
        noise = (np.einsum("bnj,kbj->kbn", Gf, xf)
                 + np.einsum("bnj,kbj->kbn", Gr, xr))[..., None]
        hist = allxi[-maxlag:]
        Xs = np.empty((k, nb, n))
        for i in range(k):
            if nonlinear:
                Xc = etd2_step(Xc, Phi, G0, G1h, Cv, force, noise[i])
            else:
                Xc = Phi @ Xc + noise[i]
            Xs[i] = Xc[:, :, 0]
        # outputs of the chunk's steps after the burn-in
        j0 = step - n_burn
        keep = np.arange(k) + j0 >= 0
        if np.any(keep):
            js = np.arange(k)[keep] + j0
            Y = np.einsum("bpn,kbn->kbp", C8, Xs[keep])
            q = js // per_batch
            for qq in np.unique(q[q < batches]):
                batch_ms[:, qq] += (Y[q == qq, :, :6] ** 2).sum(axis=0)
            sidx = (js + 1) % store_every == 0
            dest = (js[sidx] + 1) // store_every - 1
            good = dest < n_store
            y_store[:, dest[good]] = Y[sidx][good][:, :, store].transpose(1, 0, 2)
        step += k
    X = Xc[:, :, 0]
    if not np.all(np.isfinite(X)):
        raise ValueError("simulation diverged: reduce dt or check the parameters")
    batch_ms /= per_batch
    ncase, ns = len(cases), len(seeds)
    ms = batch_ms.reshape(ncase, ns * batches, 6).mean(axis=1)
    bm = batch_ms.reshape(ncase, ns * batches, 6)
    from scipy.stats import t as student

    se_ms = bm.std(axis=1, ddof=1) / math.sqrt(bm.shape[1])
    rms = np.sqrt(ms)
    ci = student.ppf(0.975, bm.shape[1] - 1) * se_ms / (2 * rms)
    t = n_burn * dt + (np.arange(n_store) + 1) * store_every * dt
    return SimResult(labels=[c.label for c in cases], rms=rms, ci95=ci, t=t,
                     y=y_store.reshape(ncase, ns, n_store, len(store)), dt=dt,
                     noise_residual=max(d.residual for d in disc), batch_ms=bm)


