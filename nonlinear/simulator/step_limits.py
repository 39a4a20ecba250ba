"""Step limits: which steps a case may take, the converged default step, and the checks made
while running.

Step limits (:func:`check_step`, :func:`default_dt`)
----------------------------------------------------
The linear flow is exact, so a step is limited only by what the four noise functions drop
and by the explicit remainder.  The first is computed exactly for the linear part
(:func:`linear_bias`): the scheme's per-step noise covariance against the exact one
(``int_0^h g g^T ds``, same quadrature), propagated to the stationary covariance of the
samples with the delay (``P = sum_k Phi^k Q Phi^kT + Phi^lag X + (.)^T``, by doubling: no
ill-conditioned Lyapunov or Stein solve).  This also covers the output sampling: the
samples of a stationary process have its variance at any spacing, so no Nyquist limit
applies to the RMS (stored histories alias above ``1/(2 dt store_every)``, the caller's
choice).  A step is refused when the relative RMS bias of any output exceeds
:data:`LINEAR_BIAS_MAX`; only when the linear part has no stationary response (a design
damped by ``c1`` alone) is ``noise_residual <= NOISE_RESIDUAL_MAX`` the criterion instead
(the residual over-reports states whose kernel starts as a high power of ``h - s``: a
1.6 kHz internal node shows 2.4e-3 at 20 us where the exact bias is 2e-11).  Measured on
S1, A10 (largest bias of the six outputs, residual): 0.43, 0.86 / 4.6e-3, 1.5e-2 /
2.5e-5, 2.5e-4 / 1.3e-9, 1.2e-5 / 4e-15, 3e-10 at h = 0.28 / 0.07 / 0.035 / 0.01 /
0.002 s, and a coarse run agrees with the predicted bias (tests).  ``dt * max|lambda|`` is
reported but is not the criterion: the exactly integrated fast modes of a Table 4 ``c2``
(604 1/s) or of a locked seal (6.6e5 1/s) are harmless, while linear parts faster than
:data:`FASTEST_MAX` are refused at any step (the linear algebra loses accuracy: 2e-4 at
2e12 1/s).  The friction and ``c1`` limits come from the convergence study in
``tests/test_simulator_limits.py`` (its module docstring): at the default step the
trajectories are within 2e-3 of the RMS and the RMS within 5e-5 for any ``f0`` from
30 N to 1e9 N, and within 1e-3 / 5e-5 for ``c1`` up to a loop gain of 1.

Every friction slope level combination met during a run is checked the same way when
first visited (:func:`level_refusal`, given to the engine).  The explicit quadratic
damping's loop gain ``2 c1 |v| |diag(Cv G0)|`` is measured during the run and a run
beyond :data:`EXPLICIT_GAIN_MAX` is refused (:func:`check_run`; measured: trajectory
errors 8.5e-4 at a gain of 0.78, 3.8e-2 at 1.78; near 2 the scheme diverges, which is
reported as such).  An asymmetric damper's explicit part ``ca |v|``
(:mod:`nonlinear.asymmetric_damper`) has the fixed slope ``ca``; its loop gain ``ca
|diag(Cv G0)|`` is known before the run and a step beyond :data:`ASYMMETRY_GAIN_MAX` is
refused by :func:`limits_of` (so :func:`default_dt` picks a shorter one); the presets at
R = 3 and the default step have gains of 0.035-0.065.

Stationarity
------------
A design whose linear part (including ``c2``) has no stationary response is refused
before simulating (:class:`lti.norm.UnstableDesignError`, :func:`check_stationary`), as
:func:`lti.norm.rms` refuses it, unless every such mode is oscillatory and moved by an
inerter with nonlinear damping (``c1 > 0`` or ``f0 > 0``), which dissipates it: e.g.
``k | b`` with friction is a legitimate nonlinear case, ``k | b`` ideal, ``k1 | k2`` and
a strut without static stiffness are not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from lti._validate import positive_finite
from lti.errors import InputError, InputTypeError
from lti.norm import STAB_TOL, UnstableDesignError, diagnose, vanishing_floor

from ..fluid_inerter import DEFAULT_VEPS
from ..model import FluidNodeModel, build_fluid_model, observable_basis
from .case import Case
from .integrator import Design, Discrete, Engine

__all__ = ["DEFAULT_DT", "LINEAR_BIAS_MAX", "NOISE_RESIDUAL_MAX", "EXPLICIT_GAIN_MAX",
           "FASTEST_MAX", "MIN_DT_FRACTION", "StepCheck", "linear_bias", "check_step",
           "ASYMMETRY_GAIN_MAX", "default_dt", "check_stationary", "fastest_refusal",
           "asymmetry_refusal", "limits_of", "level_refusal",
           "check_design", "as_cases", "designs_at", "checked_designs", "converged_dt",
           "check_run"]

#: Default (largest) step, s: the friction and quadratic-damping convergence study.
DEFAULT_DT = 2e-3
#: Largest relative RMS bias of any output of the linear part from the noise representation.
LINEAR_BIAS_MAX = 1e-4
#: Largest fraction of a state's per-step noise variance the four noise functions may drop.
NOISE_RESIDUAL_MAX = 1e-3
#: Largest loop gain ``2 c1 |v| |diag(Cv G0)|`` of the explicit quadratic damping accepted.
EXPLICIT_GAIN_MAX = 1.0
#: Largest loop gain ``ca |diag(Cv G0)|`` of an asymmetric damper's explicit part accepted
#: (a kink at v = 0, as the contact ports' laws: the same limit as theirs).
ASYMMETRY_GAIN_MAX = 0.5
#: Fastest mode of a linear part (a locked seal's, a huge c2's) accepted, 1/s.
FASTEST_MAX = 1e10
#: Smallest step default_dt tries, as a fraction of DEFAULT_DT.
MIN_DT_FRACTION = 1e-3


def _nonstationary(case: Case, m: FluidNodeModel) -> str | None:
    """Why the case has no stationary response (None if it has one, or may have one)."""
    v = case.vehicle
    if not (case.front.network.has_static_stiffness
            and case.rear.network.has_static_stiffness):
        return diagnose(v, case.front, case.rear)
    nl = np.array([p.c1 > 0 or p.f0 > 0 for p in m.fluid], dtype=bool)
    lam = np.linalg.eigvals(m.A)
    if np.all(lam.real < -STAB_TOL * (1 + np.abs(lam).max())):
        return None
    # the observable part only when needed (its rank tolerance is relative to ||A||)
    T = observable_basis(m.A, np.vstack([m.C, m.Cv]) if m.Cv.size else m.C)
    lam, V = np.linalg.eig(T @ m.A @ T.T)
    mag = np.abs(lam)
    bad = lam.real >= -STAB_TOL * (1 + mag.max())
    if not np.any(bad):
        return None
    c2 = {f"{ax} {nm}": p.c2 for (ax, nm, _), p in zip(m.inerters, m.fluid) if p.c2 > 0}
    if not np.any(nl):
        if not c2:
            return diagnose(v, case.front, case.rear)
        worst = lam[np.argmax(lam.real)]
        return (f"the linear part (with the parasitic damping c2 = {c2}) has an undamped mode "
                f"at {abs(worst.imag) / (2 * math.pi):.4g} Hz (eigenvalue {worst.real:.3g} "
                f"{worst.imag:+.4g}j 1/s; the limit is Re < -{STAB_TOL:g} (1 + max|lambda|)) and "
                "no inerter has nonlinear damping (c1 = f0 = 0): no stationary RMS exists")
    Cnl = (m.Cv @ T.T)[nl]
    scale = np.linalg.norm(Cnl) + 1e-300
    for k in np.flatnonzero(bad):
        seen = np.linalg.norm(Cnl @ V[:, k]) / (scale * np.linalg.norm(V[:, k]))
        static = abs(lam[k].imag) <= 1e-9 * (1 + mag.max())
        if static or seen < 1e-8:
            what = ("a static (zero-frequency) mode" if static
                    else f"an undamped mode at {abs(lam[k].imag) / (2 * math.pi):.4g} Hz")
            why = (f"that no inerter with nonlinear damping moves (relative port velocity "
                   f"{seen:.2g} < 1e-8)" if seen < 1e-8 else
                   "that a damping of the inerters cannot hold (nothing stiff holds it)")
            return (f"the linear part has {what} (eigenvalue {lam[k].real:.3g} "
                    f"{lam[k].imag:+.4g}j 1/s) {why}: no stationary RMS exists")
    return None


def check_stationary(case: Case) -> None:
    """Refuse a case whose linear part has no stationary response (module docstring).

    A mode that is not damped by the linear part is accepted only if it is oscillatory and
    moved by an inerter with nonlinear damping (``c1 > 0`` or ``f0 > 0``).

    Parameters
    ----------
    case : Case
        The case.

    Raises
    ------
    UnstableDesignError
        If the case has no stationary response; the message names the design and why.
    """
    m = build_fluid_model(case.vehicle, case.suspension, case.fluid)
    why = _nonstationary(case, m)
    if why is not None:
        raise UnstableDesignError(
            f"case {case.label!r}: front={case.front.network.expression!r} "
            f"{case.front.as_dict()}, rear={case.rear.network.expression!r} "
            f"{case.rear.as_dict()}: {why}; not simulated")


def _smith(Phi, Q, max_iter: int = 200):
    """``sum_k Phi^k Q Phi^kT`` by doubling (no solve: exact to rounding however close the
    eigenvalues of Phi are to the unit circle); None if it does not converge."""
    P, F = Q.copy(), Phi.copy()
    stop = 1e-12 * max(1.0, np.abs(Phi).max())
    for _ in range(max_iter):
        P = P + F @ P @ F.T
        F = F @ F
        if not (np.all(np.isfinite(F)) and np.all(np.isfinite(P))):
            return None
        if np.abs(F).max() < stop:
            return P
    return None


def linear_bias(d: Discrete) -> np.ndarray:
    """Compute the relative RMS error of the six outputs of the discretised linear part, exactly.

    The scheme's per-step noise covariance ``Gf Gf^T + Gr Gr^T`` (and cross term ``Gf Gr^T``
    with the delay) against the exact one, ``int_0^h g g^T ds`` of the kernel ``g(s) =
    e^{A(h-s)} B`` (the same quadrature as the gains), propagated to the stationary state
    covariance of the samples, ``P = sum_k Phi^k Q Phi^kT + Phi^lag X + (.)^T``, by doubling.
    The samples of the exact process have exactly the continuous covariance, so this is
    the whole bias of the sampled RMS of the linear part.  On the observable part if the
    whole is not Hurwitz.

    Parameters
    ----------
    d : Discrete
        Step matrices of one case (their noise gains and exact covariances ``Q``).

    Returns
    -------
    ndarray, shape (p,)
        ``RMS_scheme / RMS_exact - 1`` of each output (the half car's six, a full car's
        eleven; 0 for an output whose exact variance vanishes to rounding,
        :func:`lti.norm.vanishing_floor`); all ``nan`` when the linear part has no stationary
        response.

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from nonlinear.simulator import Case, discretise, linear_bias
    >>> d = discretise(Case(Scenario(road="C", speed=20.0), "S1"), 2e-3)
    >>> bool(abs(linear_bias(d)).max() < 1e-4)
    True
    """

    def hurwitz(M):
        lam = np.linalg.eigvals(M)
        return bool(np.all(lam.real < -STAB_TOL * (1 + np.abs(lam).max())))

    T = np.eye(d.A.shape[0])
    if not hurwitz(d.A):
        T = observable_basis(d.A, np.vstack([d.C, d.Cv]) if d.Cv.size else d.C)
        if not hurwitz(T @ d.A @ T.T):
            return np.full(d.C.shape[0], np.nan)
    Ph, Gf, Gr = T @ d.Phi @ T.T, T @ d.Gf, T @ d.Gr
    Qf, Qr, Qfr = (T @ q @ T.T for q in d.Q)
    Qs = Gf @ Gf.T + Gr @ Gr.T
    parts = [_smith(Ph, Qs), _smith(Ph, Qs - Qf - Qr)]
    if not d.independent:
        L = np.linalg.matrix_power(Ph, d.lag)
        for i, X in enumerate((_smith(Ph, Gf @ Gr.T), _smith(Ph, Gf @ Gr.T - Qfr))):
            if X is None or parts[i] is None:
                return np.full(d.C.shape[0], np.nan)
            parts[i] = parts[i] + L @ X + (L @ X).T
    if parts[0] is None or parts[1] is None:
        return np.full(d.C.shape[0], np.nan)
    Ct = d.C @ T.T
    vs = np.einsum("pi,ij,pj->p", Ct, parts[0], Ct)  # the scheme's variances
    exact = vs - np.einsum("pi,ij,pj->p", Ct, parts[1], Ct)  # and the exact ones
    # an output that vanishes (a full car's roll on identical tracks) is rounding in both:
    # nothing to bias
    floor = vanishing_floor(Ct, np.abs(parts[0]).max())
    ok = exact > floor
    return np.sqrt(np.where(ok, np.maximum(vs, 0.0) / np.where(ok, exact, 1.0), 1.0)) - 1


@dataclass(frozen=True)
class StepCheck:
    """The limits of one case at one step (:func:`check_step`).

    Attributes
    ----------
    label : str
        The case's label.
    dt : float
        Step, s.
    linear_bias : ndarray, shape (p,)
        Relative RMS bias of each output of the linear part (worst of the plain and the
        all-levels-locked friction splitting), ``nan`` without a stationary linear part.
    noise_residual : float
        Largest fraction of a state's per-step noise variance that the four noise functions
        drop (worst of the splittings checked).
    fastest : float
        Largest ``|lambda|`` of the linear parts, 1/s (informative: integrated exactly).
    friction_levels : tuple of int
        Slope levels above 0 per inerter (0: friction fully explicit).
    ok : bool
        Whether the step passes every limit.
    reason : str
        Why not ok, naming the limit ("" when ok).
    """

    label: str
    dt: float
    linear_bias: np.ndarray
    noise_residual: float
    fastest: float
    friction_levels: tuple
    ok: bool
    reason: str


def fastest_refusal(disc: Discrete, label: str, what: str = "") -> tuple[float, str]:
    """Check the fastest mode of a linear part against :data:`FASTEST_MAX`.

    This is the limit of the exact linear algebra, whatever drives the system.

    Parameters
    ----------
    disc : Discrete
        Step matrices (their state matrix ``A``).
    label : str
        The case's label, for the message.
    what : str, default ""
        Text appended to "its linear part" in the message (e.g. the friction levels).

    Returns
    -------
    fastest : float
        Largest ``|lambda|`` of ``disc.A``, 1/s.
    why : str
        Why it is beyond :data:`FASTEST_MAX`, or "" if it is not.
    """
    fastest = float(np.abs(np.linalg.eigvals(disc.A)).max())
    if fastest > FASTEST_MAX:
        smax = float(np.max(disc.f0, initial=0.0))
        return fastest, (
            f"case {label!r} cannot be integrated: its linear part{what} has a mode at "
            f"{fastest:.3g} 1/s > FASTEST_MAX = {FASTEST_MAX:g} 1/s, beyond which the exact "
            f"linear algebra loses accuracy (a seal friction f0 = {smax:.3g} N over veps, or a "
            "c2, this stiff is a rigid link: raise veps, or model the link as rigid)")
    return fastest, ""


def asymmetry_refusal(disc: Discrete, label: str) -> str:
    """Say why the asymmetric dampers' explicit part is too stiff for the step ("" if not).

    Parameters
    ----------
    disc : Discrete
        Step matrices (their ports' ``ca``, ``Cv`` and ``G0``).
    label : str
        The case's label, for the message.

    Returns
    -------
    str
        Why the largest loop gain ``ca |diag(Cv G0)|`` exceeds
        :data:`ASYMMETRY_GAIN_MAX`, or "".
    """
    if disc.ca is None or not np.any(disc.ca):
        return ""
    gain = disc.ca * np.abs(np.einsum("ij,ji->i", disc.Cv, disc.G0))
    if gain.max() <= ASYMMETRY_GAIN_MAX:
        return ""
    return (f"the asymmetric dampers' explicit part is too stiff for dt = {disc.h:g} s in case "
            f"{label!r}: its loop gain ca |Cv G0| is {gain.max():.3g} > ASYMMETRY_GAIN_MAX = "
            f"{ASYMMETRY_GAIN_MAX:g}; reduce dt (default_dt() picks one)")


def limits_of(disc: Discrete, label: str, what: str = "") -> tuple[np.ndarray, float, str]:
    """Check one step matrix set against the step limits.

    With a stationary linear part the exact bias decides (LINEAR_BIAS_MAX); without one,
    only ``noise_residual`` is available (NOISE_RESIDUAL_MAX).  The residual is not used
    otherwise: it over-reports states whose kernel starts as a high power of ``h - s``
    (a stiff internal node at a short step: residual 2.4e-3 where the exact bias is 2e-11).

    Parameters
    ----------
    disc : Discrete
        Step matrices.
    label : str
        The case's label, for the message.
    what : str, default ""
        Text naming the splitting in the message (e.g. the friction levels).

    Returns
    -------
    bias : ndarray, shape (p,)
        :func:`linear_bias` (all ``nan`` when the fastest mode is refused).
    fastest : float
        Largest ``|lambda|`` of the linear part, 1/s.
    why : str
        Why the step fails, naming the limit, or "" if it passes.
    """
    fastest, why = fastest_refusal(disc, label, what)
    if why:
        return np.full(disc.C.shape[0], np.nan), fastest, why
    bias = linear_bias(disc)
    why = ""
    if np.all(np.isfinite(bias)):
        worst = float(np.abs(bias).max())
        if worst > LINEAR_BIAS_MAX:
            why = (f"the noise representation biases the RMS of its linear part{what} by "
                   f"{worst:.3g} > LINEAR_BIAS_MAX = {LINEAR_BIAS_MAX:g}")
    elif disc.residual > NOISE_RESIDUAL_MAX:
        why = (f"noise_residual{what} = {disc.residual:.3g} > NOISE_RESIDUAL_MAX = "
               f"{NOISE_RESIDUAL_MAX:g} (the linear part has no stationary response, so the "
               "exact bias is not available)")
    if why:
        why = (f"dt = {disc.h:g} s is too coarse for case {label!r}: {why} (fastest mode "
               f"{fastest:.4g} 1/s, dt*max|lambda| = {disc.h * fastest:.3g}); reduce dt or use "
               "default_dt()")
    return bias, fastest, why or asymmetry_refusal(disc, label)


def level_refusal(disc: Discrete, label: str, what: str = "") -> str:
    """Say why one step matrix set fails the step limits ("" if it passes).

    This is the engine's check of a friction slope level combination met for the first
    time (the ``level_check`` of :class:`~.integrator.Engine`).

    Parameters
    ----------
    disc : Discrete
        Step matrices.
    label : str
        The case's label, for the message.
    what : str, default ""
        Text naming the level combination in the message.

    Returns
    -------
    str
        The reason of :func:`limits_of`, or "".
    """
    return limits_of(disc, label, what)[2]


def check_design(d: Design) -> StepCheck:
    """Check the step limits of one design.

    Checked are its plain step and, when it has friction slope levels, the seal locked
    (every port at its top level); the worst bias of the two is reported.

    Parameters
    ----------
    d : Design
        The design at its step.

    Returns
    -------
    StepCheck
        The limits; ``reason`` is the first failure found.
    """
    discs = [(d.base, "")]
    if np.any(d.L):
        discs.append((d.level(d.top), " with the seal locked (top friction slope level)"))
    bias, fastest, reason = np.full(d.base.C.shape[0], np.nan), 0.0, ""
    label = d.case.label
    assert label is not None  # Case.__post_init__ sets it
    for disc, what in discs:
        b, f, why = limits_of(disc, label, what)
        bias = np.where(np.isnan(bias) | (np.abs(b) > np.abs(bias)), b, bias)
        fastest, reason = max(fastest, f), reason or why
    res = max(disc.residual for disc, _ in discs)
    return StepCheck(label, d.h, bias, res, fastest, tuple(int(x) for x in d.L),
                     not reason, reason)


def check_step(case: Case, dt: float, veps: float = DEFAULT_VEPS) -> StepCheck:
    """Check the step limits of one case at step ``dt`` (module docstring, "Step limits").

    Parameters
    ----------
    case : Case
        The case.
    dt : float
        Step, s; must divide the wheelbase delay unless ``case.independent``.
    veps : float, default DEFAULT_VEPS
        Friction regularisation velocity, m/s.

    Returns
    -------
    StepCheck
        The numbers, ``ok`` and, when not ok, the ``reason``.

    Raises
    ------
    UnstableDesignError
        If the design has no stationary response.
    ValueError
        If ``dt`` or ``veps`` is not positive and finite, or ``dt`` does not divide the
        delay.

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from nonlinear.simulator import Case, check_step
    >>> chk = check_step(Case(Scenario(road="C", speed=20.0), "S1"), 2e-3)
    >>> chk.ok, chk.friction_levels
    (True, (0, 0))
    """
    check_stationary(case)
    return check_design(Design(case, positive_finite("dt", dt),
                               positive_finite("veps", veps)))


def as_cases(cases: Case | Sequence[Case]) -> list:
    """Return ``cases`` (a Case or a sequence of them) as a non-empty list of Case.

    Parameters
    ----------
    cases : Case or sequence of Case
        One case or several.

    Returns
    -------
    list of Case
        The cases.

    Raises
    ------
    TypeError
        If ``cases`` is not a Case or a sequence (not a string) of Case.
    ValueError
        If the sequence is empty.
    """
    if isinstance(cases, Case):
        return [cases]
    if isinstance(cases, (str, bytes)) or not isinstance(cases, Sequence):
        raise InputTypeError(f"cases must be a Case or a sequence of Case, got {cases!r}")
    cases = list(cases)
    if not cases:
        raise InputError("cases must not be empty")
    for i, c in enumerate(cases):
        if not isinstance(c, Case):
            raise InputTypeError(f"cases[{i}] must be a Case, got {c!r}")
    return cases


def _grid(cases) -> tuple[float, int]:
    """(tau0, Q): steps tau0/(Q k), k = 1, 2, ... divide every delayed case's tau."""
    taus = [c.tau for c in cases if not c.independent]
    if not taus:
        return DEFAULT_DT, 1
    tau0, Q = taus[0], 1
    for t in taus[1:]:
        fr = Fraction(t / tau0).limit_denominator(10_000)
        if abs(float(fr) - t / tau0) > 1e-9 * t / tau0:
            raise InputError(f"the cases' wheelbase delays tau = {tau0:g} s and {t:g} s have no "
                             "common step (their ratio is not a ratio of integers up to "
                             "10000): simulate the speeds in separate batches")
        Q = Q * fr.denominator // math.gcd(Q, fr.denominator)
    return tau0, Q


def _nice(h: float) -> float:
    """``DEFAULT_DT / j`` when ``h`` is that to rounding (so the default step is exactly 2 ms)."""
    j = round(DEFAULT_DT / h)
    return DEFAULT_DT / j if j >= 1 and abs(DEFAULT_DT / j - h) <= 1e-12 * h else h


def default_dt(cases: Case | Sequence[Case], veps: float = DEFAULT_VEPS) -> float:
    """Return the largest step <= DEFAULT_DT that divides every delay and passes the limits.

    The steps tried are ``tau0 / (Q k)``, ``k = 1, 2, ...``, which divide every delayed
    case's wheelbase delay; the smallest passing ``k`` is found by doubling, then bisection
    (:func:`check_step`'s limits for every case).

    Parameters
    ----------
    cases : Case or sequence of Case
        The cases that are to share the step.
    veps : float, default DEFAULT_VEPS
        Friction regularisation velocity, m/s.

    Returns
    -------
    float
        The step, s.  A delay shorter than ``MIN_DT_FRACTION * DEFAULT_DT`` sets the step
        itself (:func:`~.cost.plan` judges its cost).

    Raises
    ------
    UnstableDesignError
        If a case has no stationary response.
    ValueError
        If no step down to ``MIN_DT_FRACTION * DEFAULT_DT`` passes, a case cannot be
        integrated at any step (:data:`FASTEST_MAX`), or the cases' delays have no common
        step.
    TypeError
        If ``cases`` is not a Case or a sequence of Case.

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from nonlinear.simulator import Case, default_dt
    >>> round(default_dt(Case(Scenario(road="C", speed=20.0), "S1")), 6)
    0.002
    """
    cases = as_cases(cases)
    veps = positive_finite("veps", veps)
    for c in cases:
        check_stationary(c)
    return converged_dt(cases, veps, {})


def designs_at(cases: Sequence[Case], h: float, veps: float, cache: dict) -> list:
    """Return the :class:`~.integrator.Design` of every case at step ``h``, memoised.

    Parameters
    ----------
    cases : sequence of Case
        The cases.
    h : float
        Step, s.
    veps : float
        Friction regularisation velocity, m/s.
    cache : dict
        ``(case index, h) -> Design``; updated in place.

    Returns
    -------
    list of Design
        One per case, in order.
    """
    out = []
    for i, c in enumerate(cases):
        if (i, h) not in cache:
            cache[(i, h)] = Design(c, h, veps)
        out.append(cache[(i, h)])
    return out


def checked_designs(cases: Sequence[Case], h: float, veps: float, cache: dict) -> list:
    """Return :func:`designs_at`, each design checked by :func:`check_design`.

    Parameters
    ----------
    cases : sequence of Case
        The cases.
    h : float
        Step, s.
    veps : float
        Friction regularisation velocity, m/s.
    cache : dict
        ``(case index, h) -> Design``; updated in place.

    Returns
    -------
    list of Design
        One per case, in order.

    Raises
    ------
    ValueError
        Naming the first limit a case exceeds.
    """
    designs = designs_at(cases, h, veps, cache)
    for d in designs:
        chk = check_design(d)
        if not chk.ok:
            raise InputError(chk.reason)
    return designs


def converged_dt(cases: Sequence[Case], veps: float, cache: dict) -> float:
    """Return :func:`default_dt` of validated, stationary cases, the designs memoised.

    Parameters
    ----------
    cases : sequence of Case
        Validated cases with a stationary response.
    veps : float
        Friction regularisation velocity, m/s.
    cache : dict
        ``(case index, h) -> Design``; updated in place.

    Returns
    -------
    float
        The step, s.

    Raises
    ------
    ValueError
        As :func:`default_dt`.
    """
    tau0, Q = _grid(cases)
    k0 = max(1, math.ceil(tau0 / (Q * DEFAULT_DT) - 1e-9))
    first = _nice(tau0 / (Q * k0))
    if first < MIN_DT_FRACTION * DEFAULT_DT:
        return first

    def failure(k):
        for d in designs_at(cases, _nice(tau0 / (Q * k)), veps, cache):
            chk = check_design(d)
            if chk.fastest > FASTEST_MAX:  # no step helps
                raise InputError(chk.reason)
            if not chk.ok:
                return chk.reason
        return ""

    if not failure(k0):
        return first
    kmax = max(k0, math.floor(tau0 / (Q * MIN_DT_FRACTION * DEFAULT_DT)))
    lo, hi, k = k0, None, k0  # k0 fails; the smallest passing k by doubling, then bisection
    while hi is None:
        k = min(2 * k, kmax)
        why = failure(k)
        if not why:
            hi = k
        elif k >= kmax:
            raise InputError(f"no step down to MIN_DT_FRACTION * DEFAULT_DT = "
                             f"{MIN_DT_FRACTION * DEFAULT_DT:g} s passes the limits: {why}")
        else:
            lo = k
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if not failure(mid) else (mid, hi)
    return _nice(tau0 / (Q * hi))


def check_run(eng: Engine, Xc: np.ndarray, labels: Sequence[str], dt: float, step: int) -> None:
    """Check a run after each chunk: divergence, and the explicit quadratic damping's loop gain.

    Parameters
    ----------
    eng : Engine
        The engine that stepped the runs (its measured :meth:`~.integrator.Engine.quadratic_gain`).
    Xc : ndarray, shape (runs, n, 1)
        The states after ``step`` steps.
    labels : sequence of str
        The case label of each run.
    dt : float
        Step, s.
    step : int
        Steps taken so far.

    Raises
    ------
    ValueError
        If a state is non-finite or beyond 1e150, or the loop gain exceeds
        :data:`EXPLICIT_GAIN_MAX`; the message names the case and the limit.
    """
    bad = ~np.all(np.abs(Xc[:, :, 0]) < 1e150, axis=1)  # non-finite, or about to overflow
    if np.any(bad):
        label = labels[np.flatnonzero(bad)[0]]
        raise InputError(f"simulation diverged: reduce dt or check the parameters (case "
                         f"{label!r}, state non-finite or beyond 1e150 by t = "
                         f"{step * dt:.4g} s, dt = {dt:g} s)")
    if eng.quadratic:
        g = eng.quadratic_gain()
        if g.max() > EXPLICIT_GAIN_MAX:
            b, p = np.unravel_index(np.argmax(g), g.shape)
            label = labels[int(b)]
            target = 0.9 * dt * EXPLICIT_GAIN_MAX / g.max()  # the gain grows with the step
            case = eng.designs[int(eng.rd[b])].case
            divides = ""
            if not case.independent:  # the largest step below it that divides the delay
                lag = math.ceil(case.tau / target)
                target, divides = case.tau / lag, f" (the wheelbase delay over {lag})"
            raise InputError(
                f"the explicit quadratic damping c1 is too stiff for dt = {dt:g} s in case "
                f"{label!r}: its loop gain 2 c1 |v| |Cv G0| reached {g.max():.3g} > "
                f"EXPLICIT_GAIN_MAX = {EXPLICIT_GAIN_MAX:g} (c1 = {eng.c1[b, p, 0]:g}, max|v| = "
                f"{eng.vmax[b, p]:.3g} m/s) by t = {step * dt:.4g} s; give dt = {target:.12g} s"
                f"{divides} or less")
