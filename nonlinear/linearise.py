r"""Statistical (equivalent) linearisation of the fluid inerter inside any strut network.

The fluid inerter's force (eq 9, NOTES point 13) across a device with relative velocity
``v`` (m/s) is::

    F = b v' + c1 v|v| + c2 v + f0 sgn(v)

The exact H2 tools of :mod:`lti` need a linear device, so each device is replaced by the
ideal inerter ``b`` with an *equivalent damper* ``c_eq`` across it, chosen per device from
the statistics of the response itself (Gaussian closure, Caughey 1963; Roberts & Spanos
1990, ch. 5).

Gaussian closure
----------------
If the response is Gaussian, ``v`` is zero-mean with standard deviation ``sigma_v``
(from the state covariance of the linearised model), density
``p(v) = exp(-v^2 / (2 sigma_v^2)) / (sigma_v sqrt(2 pi))``.  The linear damper that
minimises the mean-square force error ``E[(F_nl(v) - c v)^2]`` of the nonlinear part
``F_nl = c1 v|v| + f0 sgn(v)`` is ``c = E[v F_nl(v)] / E[v^2]``.  With
``int_0^inf v^3 exp(-v^2/2s^2) dv = 2 s^4`` and ``int_0^inf v exp(-v^2/2s^2) dv = s^2``::

    E[v c1 v|v|] = c1 E|v|^3 = 2 c1 (2 sigma_v^4) / (sigma_v sqrt(2 pi))
                 = sqrt(8/pi) c1 sigma_v^3
    E[v f0 sgn v] = f0 E|v|  = 2 f0 sigma_v^2 / (sigma_v sqrt(2 pi))
                 = sqrt(2/pi) f0 sigma_v

and ``E[v^2] = sigma_v^2``, so::

    c_eq = c2 + sqrt(8/pi) c1 sigma_v + sqrt(2/pi) f0 / sigma_v        (N s/m)

(the same as ``E[dF/dv]`` by Stein's lemma).  Because ``sigma_v`` depends on ``c_eq``,
the ``c_eq`` of all devices are found together by a fixed-point iteration on
``sigma_v``.

Regularised friction (``veps``)
-------------------------------
The simulator regularises ``sgn v`` as ``tanh(v / v_eps)`` (``v_eps = 1 mm/s`` by
default, :data:`nonlinear.simulator.DEFAULT_VEPS`).  That changes ``E[v F]`` by a relative
``-(pi^2/24) (v_eps / sigma_v)^2`` to leading order: below 1e-4 for ``sigma_v > 65 mm/s``,
below 1 % for ``sigma_v > 6.5 mm/s``.  With ``veps=None`` (default) the ideal ``sgn`` is
linearised.  With ``veps`` given, the closure is that of the regularised law (the model
the simulator integrates), ``c_f = f0 E[v tanh(v/v_eps)] / sigma_v^2``, by a fixed
Gauss-Legendre rule (:func:`friction_damping`; exact to rounding against adaptive
quadrature): for ``sigma_v >> v_eps`` it is ``sqrt(2/pi) f0 / sigma_v``, for
``sigma_v << v_eps`` it tends to the slope ``f0 / v_eps``.  It matters wherever a
parasitic ``c2`` or a series spring keeps the device's velocity near or below ``v_eps``
(the paper's own S1-S3 with Table 4 devices move at 0.1-4 mm/s), and it removes the
lock-up singularity: ``c_eq`` is bounded by ``c2 + sqrt(8/pi) c1 sigma_v + f0 / v_eps``, so
a design that ``"locked"`` under the ideal ``sgn`` has a fixed point (a stuck seal acts as
the damper ``f0 / v_eps``, which is exactly what the simulator integrates).  The
applications (``halfcar check`` and ``optimize`` with fluid inerters, ``design-inerter``
and the reports) pass the simulator's ``v_eps`` so that the linearisation predicts ``simulate``.

References: T. K. Caughey, "Equivalent linearization techniques", J. Acoust. Soc. Am. 35
(1963) 1706-1711; J. B. Roberts and P. D. Spanos, *Random Vibration and Statistical
Linearization*, Wiley, 1990.

Model
-----
Each design's node model (:func:`nonlinear.model.build_fluid_model`) is built once with
ideal inerters; the damper ``c_eq`` (which includes ``c2``) across device ``k`` adds
``Bf[:, k] c_eq[k] Cv[k, :]`` to ``A``.  When an inerter acts on the body itself
(``k | c | b``) its force also feeds the body and pitch accelerations directly, so their
output rows get ``Df[:, k] c_eq[k] Cv[k, :]`` (``Df`` of :class:`lti.nodal.NodalModel`).
The node model already drops the free position of a mass-only internal node (e.g.
between ``b`` and ``c`` in S1 ``k | (b - c)``); should a network still leave a part of
the state that no output sees, the model is projected onto the observable subspace of
``(A, [C; Cv])`` (:func:`observable_basis`).  That subspace does not depend on ``c_eq``
(the added term vanishes on the unobservable subspace, which lies in ``ker Cv``), and it
is structural: the first design of a batch decides whether any projection is needed, and
only then is it computed for each design.  The
variances of the six outputs of :data:`lti.model.OUTPUTS`, of every device velocity and
of every device's non-friction force ``b v' + (c2 + sqrt(8/pi) c1 sigma_v) v`` come from
one call of :func:`lti.norm.output_variances` per iteration for all running designs
(exact wheelbase delay; designs of different reduced order, which one network does not
normally produce, are solved in one call per order).

Iteration and relaxation
------------------------
In ``x = log sigma_v`` with the map ``g(x) = log sigma_v(c_eq(e^x))``, per device:

* start: the linear solution ``c_eq = c2`` (``sigma_v`` of the model with the parasitic
  linear damping only); where that model has no stationary response (e.g. ``k | b``
  with ``c2 = 0``), ``sigma_v = V_START``.  Designs with ``c1 = f0 = 0`` everywhere are
  exact at this point (0 iterations).
* update ``x <- x + w (g(x) - x)``, the step clipped to ``+-MAX_STEP`` (a factor e).
  With ``relax=None`` (default) ``w`` is adapted per device from a secant estimate of the
  slope ``s = dg/dx`` over the last two iterates: ``w = 1/(1 - s)`` clipped to
  ``[RELAX_MIN, RELAX_MAX]`` (the first step is plain, ``w = 1``).  Quadratic damping
  gives ``s < 0`` (more ``sigma_v`` -> more ``c_eq`` -> less ``sigma_v``): the plain
  iteration oscillates and the secant under-relaxes it, ``w < 1`` (``s = -1`` gives the
  geometric mean of the two last iterates).  Friction gives ``s > 0`` (``c_eq`` falls as
  ``sigma_v`` grows): the plain iteration creeps monotonically, slower the closer ``s`` is
  to 1, and the secant over-relaxes, ``w > 1``.  A number ``relax`` in (0, 1] fixes
  ``w = relax`` (1 is the plain iteration).  Typically 4-7 iterations to ``tol = 1e-8``.
* converged when ``max_k |g(x) - x| < tol`` (relative change of every ``sigma_v``); only
  unconverged designs are iterated further.  The reported ``c_eq`` is the one of the last
  model solved; ``sigma_v`` and the RMS are that model's (consistent to ``tol``).

Failures are reported, never returned as a silent last iterate: ``"max_iter"`` (limit
reached), ``"locked"`` (some ``sigma_v`` fell below ``SIGMA_FLOOR`` times its starting
value, or the model lost its stationary response while a friction device's ``sigma_v``
was falling: ``c_eq -> inf``, the friction locks the device and the Gaussian closure has
no sliding solution; near ``sigma_v -> 0`` the map is ``g(x) ~ x + log(sigma_F,lock /
(sqrt(2/pi) f0))``, which has no fixed point when ``f0`` exceeds ``sqrt(pi/2)`` times the
RMS force through the locked device) and ``"unstable"`` (no stationary response for
another reason).  :func:`linearise` raises ``ValueError`` naming the reason and the limit;
:func:`linearise_batch` sets the design's RMS to ``inf`` (so its fitness is ``inf``), its
per-device results to ``nan``, and gives the reason in ``status``.

Friction-dominated regime
-------------------------
Coulomb friction makes the device stick whenever the force that the rest of the system
drives through it at a velocity reversal is below ``f0``; a stuck phase puts a point mass
at ``v = 0`` into the velocity distribution, which no Gaussian closure can represent.  Two
indicators are computed per device at the solution:

* ``friction_share = c_f / c_eq``, with ``c_f = sqrt(2/pi) f0 / sigma_v`` (or its
  regularised form, :func:`friction_damping`): the friction's part of ``c_eq``;
* ``force_ratio = f0 / sigma_F``, with ``sigma_F`` the RMS of the rest of the device's
  force, ``b v' + (c2 + sqrt(8/pi) c1 sigma_v) v`` (inertial and viscous), in the
  linearised model.

A device is flagged ``friction_dominated`` when the friction term dominates ``c_eq``
(``friction_share > FRICTION_SHARE_MAX = 0.5``) **and** ``f0`` is not small against the
force the rest of the device carries (``force_ratio > FORCE_RATIO_MAX = 0.1``), or when
``f0`` exceeds that force outright (``force_ratio > 1``); locked devices are flagged too.
The share alone would flag every device with ``c1 = c2 = 0``, however small ``f0`` is
against its inertial force.  The thresholds come from the comparison with the simulator
(:func:`nonlinear.validation.validate`, paired with the linearised model on the same
road; ``reports/linearisation.md``): over the 28 validation cases (``force_ratio <=
0.06``) the closure error was at most about 1.5 %, over the friction-dominated stress
cases (``force_ratio`` 0.17-0.5) 2-12 % (RMS too low).  The flag is a field of the result
(with a message in ``warnings``), not a Python warning.

With the regularised law (``veps``), a device whose ``sigma_v`` is below
``STUCK_RANGE * veps`` (``STUCK_RANGE = 0.2``) is not flagged: its friction
``f0 tanh(v/veps)`` is then nearly the linear damper ``f0/veps`` (the closure's damper is
within 4 % of it), and the closure is exact for a linear element.  Such a
device is *stuck*: a parasitic ``c2`` or a soft series spring leaves it almost still, and
the seal is modelled as that damper (e.g. the paper's S2 with Table 4 devices, whose
``c2`` alone holds them to a few um/s; the simulator agrees to well under 1 %).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from lti._validate import nonnegative_finite, positive_finite, positive_int
from lti.coherence import Coherence
from lti.errors import InputError
from lti.fitness import Weights, fitness
from lti.model import OUTPUTS
from lti.network import Network, Strut, fold, parse_network
from lti.norm import output_variances
from lti.road import Road
from lti.suspension import Suspension, as_suspension
from lti.tracks import parity_of, track_variances, track_width
from lti.vehicle import HalfCar

from .fluid_inerter import (
    DEFAULT_F0,
    FLUID_SETS,
    FluidInerter,
    FluidParams,
    fluid_for,
    table4_params,
)
from .model import build_fluid_model, half_car_only, observable_basis

__all__ = [
    "SQRT_8_OVER_PI",
    "SQRT_2_OVER_PI",
    "V_START",
    "SIGMA_FLOOR",
    "RELAX_MIN",
    "RELAX_MAX",
    "MAX_STEP",
    "FRICTION_SHARE_MAX",
    "FORCE_RATIO_MAX",
    "STUCK_RANGE",
    "CONVERGED",
    "MAX_ITER",
    "LOCKED",
    "UNSTABLE",
    "FluidFromB",
    "FluidSpec",
    "LinearisationError",
    "Linearised",
    "LinearisedBatch",
    "equivalent_damping",
    "equivalent_network",
    "equivalent_suspension",
    "friction_damping",
    "linearise",
    "linearise_batch",
]

#: Gaussian-closure gain of the quadratic damping, ``E|v|^3 / sigma^3``.
SQRT_8_OVER_PI = math.sqrt(8.0 / math.pi)
#: Gaussian-closure gain of the friction, ``E|v| / sigma``.
SQRT_2_OVER_PI = math.sqrt(2.0 / math.pi)
#: Starting ``sigma_v`` (m/s) where the model with ``c_eq = c2`` has no stationary response.
V_START = 0.1
#: Divergence: ``sigma_v`` below this fraction of its starting value means lock-up.
SIGMA_FLOOR = 1e-3
#: Bounds of the adaptive relaxation factor.
RELAX_MIN, RELAX_MAX = 0.05, 100.0
#: Largest change of log sigma_v in one step (a trust region for the over-relaxed steps).
MAX_STEP = 1.0
#: Friction-dominated when friction_share > FRICTION_SHARE_MAX and force_ratio > FORCE_RATIO_MAX
#: (or force_ratio > 1), see the module docstring.
FRICTION_SHARE_MAX = 0.5
FORCE_RATIO_MAX = 0.1
#: With the regularised friction, devices with sigma_v < STUCK_RANGE * veps are in its
#: linear range and not flagged (module docstring).
STUCK_RANGE = 0.2

#: Status codes of a design (``LinearisedBatch.status``).
CONVERGED, MAX_ITER, LOCKED, UNSTABLE = "converged", "max_iter", "locked", "unstable"

#: Fluid parameters of a batch: one FluidParams for every device; a mapping
#: ``{(axle, inerter name): FluidParams}`` (missing devices are ideal); or a callable
#: ``f(axle, name, b)`` of the inertance ``b`` (kg, shape (N,)) returning a FluidParams or
#: ``(c1, c2, f0)`` arrays of shape (N,) (e.g. :class:`FluidFromB`).
FluidSpec = FluidParams | Mapping | Callable | None


class LinearisationError(InputError):
    """The statistical linearisation of a design did not converge.

    A :class:`ValueError`.  The message says why (no stationary response, no convergence
    within the iteration limit, or a friction that locks a device) and names the limit.
    """


def _readonly(a) -> np.ndarray:
    a = np.array(a)
    a.flags.writeable = False
    return a


#: Gauss-Legendre rule on [0, 40] (12 nodes on each of 13 panels, denser near 0) for the
#: regularised friction closure: both integrands are smooth on the scale 1 there.
_EDGES = np.array([0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.5, 7.5, 10.0, 14.0, 20.0, 40.0])
_X, _W = np.polynomial.legendre.leggauss(12)
_T = ((_EDGES[1:] + _EDGES[:-1])[:, None] / 2
      + (_EDGES[1:] - _EDGES[:-1])[:, None] / 2 * _X).ravel()
_TW = ((_EDGES[1:] - _EDGES[:-1])[:, None] / 2 * _W).ravel() * _T
_PHI = np.exp(-0.5 * _T**2) / math.sqrt(2 * math.pi)
_ONE_MINUS_TANH = 2 * np.exp(-2 * _T) / (1 + np.exp(-2 * _T))


def friction_damping(f0: npt.ArrayLike, sigma_v: npt.ArrayLike,
                     veps: float | None = None) -> np.ndarray:
    """Gaussian-closure damper of the friction alone, ``f0 E[v s(v)] / sigma_v^2``, N s/m.

    ``s(v) = sgn v`` (``veps=None``): ``sqrt(2/pi) f0 / sigma_v``.  ``s(v) = tanh(v/veps)``
    (the simulator's regularisation): with ``u = v / sigma_v``, ``r = sigma_v / veps``,

    * ``r <= 1``: ``E[v tanh(v/veps)] = 2 sigma_v int_0^inf u tanh(r u) phi(u) du``;
    * ``r > 1``: ``E|v| - 2 veps^2 int_0^inf t (1 - tanh t) phi_sigma(veps t) dt``, with
      ``E|v| = sqrt(2/pi) sigma_v`` (no cancellation in either branch),

    each integrand smooth on the scale 1 and below 1e-30 beyond 40, integrated by a fixed
    composite Gauss-Legendre rule.

    Parameters
    ----------
    f0 : array_like
        Coulomb friction, N.
    sigma_v : array_like
        RMS relative velocity across the device, m/s (> 0).
    veps : float, optional
        Regularisation velocity, m/s; None (default) for the ideal ``sgn``.

    Returns
    -------
    ndarray
        Equivalent damping of the friction, N s/m, with the broadcast shape of ``f0`` and
        ``sigma_v``.

    Examples
    --------
    >>> import numpy as np
    >>> from nonlinear.linearise import friction_damping
    >>> np.round(friction_damping(30.0, [0.01, 0.1]), 1)  # sqrt(2/pi) f0 / sigma_v
    array([2393.7,  239.4])
    >>> np.round(friction_damping(30.0, [0.01, 0.1], veps=1e-3), 1)
    array([2383.9,  239.4])
    """
    s = np.asarray(sigma_v, dtype=float)
    f0 = np.asarray(f0, dtype=float)
    if veps is None:
        return SQRT_2_OVER_PI * f0 / s
    r = (s / veps)[..., None]
    direct = 2 * s * np.sum(_TW * np.tanh(np.minimum(r, 1.0) * _T) * _PHI, axis=-1)
    corr = (2 * veps**2 / math.sqrt(2 * math.pi) / s
            * np.sum(_TW * _ONE_MINUS_TANH * np.exp(-0.5 * (_T / np.maximum(r, 1.0)) ** 2),
                     axis=-1))
    mean = np.where(r[..., 0] <= 1.0, direct, SQRT_2_OVER_PI * s - corr)
    return f0 * mean / s**2


def equivalent_damping(c1: npt.ArrayLike, c2: npt.ArrayLike, f0: npt.ArrayLike,
                       sigma_v: npt.ArrayLike, veps: float | None = None) -> np.ndarray:
    """Gaussian-closure equivalent damper of a fluid inerter (module docstring), N s/m.

    Parameters
    ----------
    c1 : array_like
        Quadratic damping, N s^2/m^2.
    c2 : array_like
        Linear damping, N s/m.
    f0 : array_like
        Coulomb friction, N.
    sigma_v : array_like
        RMS relative velocity across the device, m/s (> 0).
    veps : float, optional
        Friction regularisation ``tanh(v/veps)``, m/s; None (default) for the ideal ``sgn``.

    Returns
    -------
    ndarray
        ``c2 + sqrt(8/pi) c1 sigma_v + sqrt(2/pi) f0 / sigma_v`` (ideal ``sgn``), or with
        :func:`friction_damping` of the regularised law.
    """
    s = np.asarray(sigma_v, dtype=float)
    return c2 + SQRT_8_OVER_PI * np.asarray(c1) * s + friction_damping(f0, s, veps)


# -- fluid specification ------------------------------------------------------------------


@dataclass(frozen=True)
class FluidFromB:
    """Vectorised fluid spec from each device's own inertance (as :func:`fluid_for`).

    Parameters
    ----------
    mode : {"geometry", "table4"}, default "geometry"
        ``"geometry"``: eqs (14) and (21) with the default oil and geometry (``c1`` and
        ``c2`` are both proportional to the helix length, like ``b``, so to ``b``);
        ``"table4"``: the Table 4 row nearest each ``b``.
    f0 : float, default DEFAULT_F0
        Seal friction, N (30 N by default), nonnegative.
    c1, c2 : float, optional
        Fixed values (N s^2/m^2, N s/m) for every device instead of the derived ones, as
        ``halfcar simulate`` does for the fluid values it is given.

    Raises
    ------
    ValueError
        If ``mode`` is not one of :data:`~nonlinear.fluid_inerter.FLUID_SETS`, or ``f0``,
        ``c1`` or ``c2`` is negative or not finite.

    Notes
    -----
    Called as ``spec(axle, name, b)`` with inertances ``b`` (kg) of shape (N,), it returns
    the ``(c1, c2, f0)`` arrays (N s^2/m^2, N s/m, N), each of shape (N,).
    """

    mode: str = "geometry"
    f0: float = DEFAULT_F0
    c1: float | None = None
    c2: float | None = None

    def __post_init__(self) -> None:
        if self.mode not in FLUID_SETS:
            raise InputError(f"fluid mode must be one of {', '.join(FLUID_SETS)}, "
                             f"got {self.mode!r}")
        object.__setattr__(self, "f0", nonnegative_finite("f0", self.f0))
        for name in ("c1", "c2"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, nonnegative_finite(name, getattr(self, name)))

    def for_design(self, suspension: Suspension) -> dict:
        """Return the fluid parameters of one design, as :func:`fluid_for` gives them.

        Parameters
        ----------
        suspension : Suspension
            One design.

        Returns
        -------
        dict
            ``(axle, inerter name) -> FluidParams`` for every inerter of the design.
        """
        return fluid_for(suspension, self.mode, self.f0, c1=self.c1, c2=self.c2)

    def __call__(self, axle: str, name: str,
                 b: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(c1, c2, f0)`` arrays (N s^2/m^2, N s/m, N) for inertances ``b`` (kg), (N,)."""
        b = np.asarray(b, dtype=float)
        if self.mode == "geometry":
            unit = FluidInerter.for_inertance(1.0)  # c1/b, c2/b do not depend on the length
            c1, c2 = unit.c1 * b, unit.c2 * b
        else:
            rows = [table4_params(float(bi), self.f0) for bi in b]
            c1, c2 = np.array([r.c1 for r in rows]), np.array([r.c2 for r in rows])
        return (c1 if self.c1 is None else np.full_like(b, self.c1),
                c2 if self.c2 is None else np.full_like(b, self.c2), np.full_like(b, self.f0))


def _check_array(name: str, value, n: int) -> np.ndarray:
    a = np.broadcast_to(np.asarray(value, dtype=float), (n,))
    if not np.all(np.isfinite(a) & (a >= 0)):
        raise InputError(f"{name} must be non-negative finite numbers, got {value!r}")
    return a


def _device_fluid(spec, axle: str, name: str, b: np.ndarray) -> np.ndarray:
    """(N, 3) array of ``(c1, c2, f0)`` of one device over the batch."""
    if spec is None:
        return np.zeros((b.size, 3))
    if isinstance(spec, Mapping):
        spec = spec.get((axle, name), FluidParams())
    if callable(spec) and not isinstance(spec, FluidParams):
        spec = spec(axle, name, b.copy())
    if isinstance(spec, FluidParams):
        return np.tile([spec.c1, spec.c2, spec.f0], (b.size, 1))
    try:
        c1, c2, f0 = spec
    except (TypeError, ValueError):
        raise InputError(f"fluid for ({axle!r}, {name!r}) must be a FluidParams or "
                         f"(c1, c2, f0), got {spec!r}") from None
    return np.stack([_check_array(f"fluid {p} of ({axle!r}, {name!r})", v, b.size)
                     for p, v in zip(("c1", "c2", "f0"), (c1, c2, f0))], axis=1)


def _resolve_fluid(spec: FluidSpec, devices: tuple, b: np.ndarray) -> np.ndarray:
    """(N, m, 3) fluid parameters per design and device; validates the spec's keys."""
    if isinstance(spec, Mapping):
        unknown = [k for k in spec if k not in devices]
        if unknown:
            raise InputError(f"fluid names inerter {unknown[0]!r}, but the struts' inerters "
                             f"are {', '.join(map(str, devices))}")
        bad = [k for k, v in spec.items() if not isinstance(v, FluidParams)]
        if bad:
            raise InputError(f"fluid[{bad[0]!r}] must be a FluidParams, got {spec[bad[0]]!r}")
    elif not (spec is None or isinstance(spec, FluidParams) or callable(spec)):
        raise InputError("fluid must be a FluidParams, a mapping {(axle, name): FluidParams}, "
                         f"a callable of (axle, name, b) or None, got {spec!r}")
    return np.stack([_device_fluid(spec, ax, nm, b[:, k]) for k, (ax, nm) in enumerate(devices)],
                    axis=1)


# -- per-design reduced model --------------------------------------------------------------


@dataclass(frozen=True)
class _Reduced:
    """Observable part of one design's node model with ideal inerters (module docstring)."""

    A: np.ndarray  # T A T^T (r, r)
    Bf: np.ndarray  # T Bf (r, m)
    Cv: np.ndarray  # Cv T^T (m, r)
    E: np.ndarray  # T E (r, 2)
    C: np.ndarray  # C T^T (6, r)
    D: np.ndarray  # (6, 2)
    Df: np.ndarray  # (6, m): direct feed of the device forces into the outputs
    CvA: np.ndarray  # Cv A T^T (m, r): device acceleration from the ideal model
    CvBf: np.ndarray  # Cv Bf (m, m)
    CvE: np.ndarray  # Cv E (m, 2)
    b: np.ndarray  # (m,)


def _reduce(vehicle: HalfCar, suspension: Suspension,
            full: bool | None = None) -> tuple[_Reduced, tuple, bool]:
    """One design's reduced model, its devices, and whether ``(A, [C; Cv])`` was observable.

    ``full=True`` (known from another design of the same network) skips the basis: an
    observable node model needs no projection, and observability is structural (the node
    model already drops the free positions of mass-only nodes), so one design decides it
    for its whole batch.
    """
    linearisable(vehicle)
    m = build_fluid_model(vehicle, suspension, None)
    if full is None:
        T = observable_basis(m.A, np.vstack([m.C, m.Cv]))
        full = T.shape[0] == m.A.shape[0]
    if full:
        T = np.eye(m.A.shape[0])
    else:
        T = observable_basis(m.A, np.vstack([m.C, m.Cv]))
    red = _Reduced(A=T @ m.A @ T.T, Bf=T @ m.Bf, Cv=m.Cv @ T.T, E=T @ m.E, C=m.C @ T.T,
                   D=m.D, Df=m.Df, CvA=m.Cv @ m.A @ T.T, CvBf=m.Cv @ m.Bf, CvE=m.Cv @ m.E,
                   b=np.array([b for _, _, b in m.inerters]))
    return red, tuple((ax, nm) for ax, nm, _ in m.inerters), full


def linearisable(vehicle: HalfCar) -> None:
    """Refuse a car the linearisation does not take (a quarter car; the half and the full
    car are linearised)."""
    if vehicle.kind == "quarter":
        half_car_only(vehicle)


def _devices(ports: tuple) -> tuple[tuple, np.ndarray]:
    """The devices of a model's ports and each port's device.

    A full car has each axle's inerter on both of its corners: one device ``(axle, name)``
    with one equivalent damper on both ports (the left and the right port move alike in
    the statistics of a car symmetric left to right on two tracks of one road).
    """
    devices = tuple(dict.fromkeys(ports))
    return devices, np.array([devices.index(p) for p in ports], dtype=int)


@dataclass(frozen=True)
class _Group:
    """Designs of one reduced order, stacked."""

    idx: np.ndarray
    mats: dict


def _group(reduced: Sequence[_Reduced]) -> list[_Group]:
    orders = np.array([r.A.shape[0] for r in reduced])
    out = []
    for r in np.unique(orders):
        idx = np.flatnonzero(orders == r)
        mats = {f: np.stack([getattr(reduced[int(i)], f) for i in idx])
                for f in _Reduced.__dataclass_fields__}
        out.append(_Group(idx, mats))
    return out


@dataclass(frozen=True)
class _Problem:
    """Everything the iteration needs, for the whole batch."""

    groups: list
    fluid: np.ndarray  # (N, m, 3)
    road: Road
    speed: float
    delay: float
    independent: bool
    veps: float | None = None
    port_device: np.ndarray | None = None  # each port's device (a full car's two per axle)
    tracks: tuple | None = None  # a full car's (coherence, track width, raw outputs' parity)

    @property
    def shape(self) -> tuple[int, int]:
        return self.fluid.shape[:2]

    @property
    def p(self) -> int:
        """The number of raw outputs (6 on the half car, 11 on the full car)."""
        return self.groups[0].mats["C"].shape[1]


def _variances(pb: _Problem, active: np.ndarray, ceq: np.ndarray, crest: np.ndarray):
    """Variances (N, p + 2m) of outputs, device velocities and non-friction device forces.

    Only the designs in ``active`` are solved (other rows are nan); ``ceq`` and ``crest``
    (N, m) are the equivalent and the non-friction damping, N s/m.  A device on several
    ports (a full car's axle) has the mean of its ports' variances.
    """
    N, m = pb.shape
    pd = np.arange(m) if pb.port_device is None else pb.port_device
    ports = _port_variances(pb, active, ceq[:, pd], crest[:, pd])
    if pb.port_device is None:
        return ports
    p, mp = pb.p, len(pd)

    def mean(block):  # per device, its ports' mean (inf and nan kept, without a warning)
        return np.stack([block[:, pd == k].mean(axis=1) for k in range(m)], axis=1)
    return np.concatenate([ports[:, :p], mean(ports[:, p:p + mp]), mean(ports[:, p + mp:])],
                          axis=1)


def _port_variances(pb: _Problem, active: np.ndarray, ceq: np.ndarray, crest: np.ndarray):
    """:func:`_variances` per port: (N, p + 2 m_ports)."""
    N, m = ceq.shape
    out = np.full((N, pb.p + 2 * m), np.nan)
    for g in pb.groups:
        sel = active[g.idx]
        if not np.any(sel):
            continue
        ix = g.idx[sel]
        M = {k: v[sel] for k, v in g.mats.items()}
        scaled = ceq[ix][:, :, None] * M["Cv"]  # diag(c_eq) Cv T^T
        A = M["A"] + M["Bf"] @ scaled
        acc = M["CvA"] + M["CvBf"] @ scaled
        b = M["b"][:, :, None]
        C = np.concatenate([M["C"] + M["Df"] @ scaled, M["Cv"],
                            b * acc + crest[ix][:, :, None] * M["Cv"]], axis=1)
        D = np.concatenate([M["D"], np.zeros_like(M["CvE"]), b * M["CvE"]], axis=1)
        if pb.tracks is None:
            out[ix] = output_variances(A, M["E"], C, D, pb.road, pb.speed, pb.delay,
                                       independent=pb.independent)
            continue
        coherence, width, parity = pb.tracks  # a full car: both tracks, their coherence
        out[ix] = track_variances(A, M["E"], C, D, [pb.road], [pb.speed], [pb.delay],
                                  coherence, width, independent=pb.independent,
                                  parity=parity + ("m",) * (2 * m))[:, 0]
    return out


# -- fixed-point iteration -----------------------------------------------------------------


@dataclass
class _State:
    """Mutable iteration state of a batch (internal)."""

    x: np.ndarray  # log sigma_v at which c_eq is evaluated (N, m)
    x0: np.ndarray  # starting log sigma_v
    var: np.ndarray  # last variances (N, 6 + 2m)
    ceq: np.ndarray  # c_eq of the last solved model
    status: np.ndarray  # object array of status strings ('' while running)
    iterations: np.ndarray
    residual: np.ndarray
    w: np.ndarray  # relaxation factor per device
    prev: tuple | None = None  # (x, g) of the previous step, for the secant
    start_ok: np.ndarray | None = None  # per design: the start (c_eq = c2) was stationary


def _closure(pb: _Problem, sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``c_eq`` and the non-friction damping ``c2 + sqrt(8/pi) c1 sigma`` (N, m), N s/m."""
    c1, c2, f0 = np.moveaxis(pb.fluid, 2, 0)
    return equivalent_damping(c1, c2, f0, sigma, pb.veps), c2 + SQRT_8_OVER_PI * c1 * sigma


def _start(pb: _Problem, relax: float | None) -> _State:
    """The linear solution ``c_eq = c2``; designs without c1, f0 are done (0 iterations)."""
    N, m = pb.shape
    c2 = pb.fluid[:, :, 1]
    var = _variances(pb, np.ones(N, dtype=bool), c2, c2)
    sig = np.sqrt(var[:, pb.p : pb.p + m])
    ok = np.all(np.isfinite(sig) & (sig > 0), axis=1)
    x0 = np.where(ok[:, None], np.log(np.where(ok[:, None], sig, 1.0)), math.log(V_START))
    linear = np.all(pb.fluid[:, :, [0, 2]] == 0, axis=2).all(axis=1)
    status = np.full(N, "", dtype=object)
    status[linear] = np.where(ok[linear], CONVERGED, UNSTABLE)
    return _State(x=x0.copy(), x0=x0, var=var, ceq=c2.copy(), status=status,
                  iterations=np.zeros(N, dtype=int), residual=np.where(linear, 0.0, np.inf),
                  w=np.full((N, m), 1.0 if relax is None else relax), start_ok=ok)


def _adapt(st: _State, act: np.ndarray, g: np.ndarray) -> None:
    """Secant estimate of the slope of ``g`` per device -> relaxation ``1/(1 - s)``."""
    if st.prev is None:
        return
    px, pg = st.prev
    dx = st.x[act] - px[act]
    moved = np.abs(dx) > 1e-12
    s = np.where(moved, (g - pg[act]) / np.where(moved, dx, 1.0), 0.0)
    w = np.clip(1.0 / np.maximum(1.0 - s, 1.0 / RELAX_MAX), RELAX_MIN, RELAX_MAX)
    st.w[act] = np.where(moved, w, st.w[act])


def _step(pb: _Problem, st: _State, tol: float, adaptive: bool) -> None:
    """One fixed-point step for the running designs."""
    N, m = pb.shape
    act = st.status == ""
    ia = np.flatnonzero(act)
    ceq, crest = _closure(pb, np.exp(st.x))
    var = _variances(pb, act, ceq, crest)
    st.var[act], st.ceq[act] = var[act], ceq[act]
    st.iterations[act] += 1
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.log(np.sqrt(var[act, pb.p : pb.p + m]))
    finite = np.all(np.isfinite(g), axis=1)
    r = np.where(finite[:, None], g - st.x[act], 0.0)
    st.residual[act] = np.where(finite, np.abs(r).max(axis=1), np.inf)
    # no stationary response: a passive network with finite dampers only loses it
    # numerically, when friction has driven some c_eq -> inf (lock-up), or when the devices'
    # damping makes the model too stiff for an accurate solve (lti.norm refuses it: the
    # inerters are held to a standstill, locked, whether friction is falling yet or not)
    friction = np.any(pb.fluid[act, :, 2] > 0, axis=1)
    st.status[ia[~finite]] = np.where(friction[~finite], LOCKED, UNSTABLE)
    st.status[ia[finite & (st.residual[act] < tol)]] = CONVERGED
    if adaptive:
        _adapt(st, act, g)
    st.prev = (st.x.copy(), _fill(act, g, N, m))
    run = st.status[ia] == ""
    st.x[ia[run]] += np.clip(st.w[act] * r, -MAX_STEP, MAX_STEP)[run]
    locked = np.any(st.x[ia] - st.x0[ia] < math.log(SIGMA_FLOOR), axis=1) & run
    st.status[ia[locked]] = LOCKED


def _fill(act: np.ndarray, g: np.ndarray, N: int, m: int) -> np.ndarray:
    out = np.full((N, m), np.nan)
    out[act] = g
    return out


def _iterate(pb: _Problem, tol: float, max_iter: int, relax: float | None) -> _State:
    st = _start(pb, relax)
    while np.any(st.status == "") and st.iterations.max(initial=0) < max_iter:
        _step(pb, st, tol, relax is None)
    st.status[st.status == ""] = MAX_ITER
    return st


# -- the linearised design as a linear network ----------------------------------------------


def equivalent_network(network: Network | str,
                       inerters: Sequence[str] | None = None) -> tuple[Network, tuple]:
    """Return the network with an equivalent damper in parallel with each inerter.

    ``k | (b - c)`` becomes ``k | ((b | c_eq_b) - c)``.  With the values ``c_eq`` of
    :func:`linearise` it is the linearised design as an ordinary linear strut, so every
    linear tool (weighted outputs, PSDs, sweeps) applies to it unchanged.

    Parameters
    ----------
    network : Network or str
        The strut network.
    inerters : sequence of str, optional
        The inerters that get a damper; default (None) all of them.

    Returns
    -------
    network : Network
        The network with the added dampers.
    added : tuple of str
        Names of the added dampers (``c_eq_<inerter>``, with ``_`` appended while the name
        is taken), in the order of ``network.inerters``.

    Raises
    ------
    ValueError
        If a name in ``inerters`` is not an inerter of ``network``.

    Examples
    --------
    >>> from nonlinear.linearise import equivalent_network
    >>> net, added = equivalent_network("k | (b - c)")
    >>> net.expression, added
    ('k | ((b | c_eq_b) - c)', ('c_eq_b',))
    """
    net = parse_network(network)
    chosen = net.inerters if inerters is None else tuple(inerters)
    unknown = [n for n in chosen if n not in net.inerters]
    if unknown:
        raise InputError(f"{unknown[0]!r} is not an inerter of {net.expression!r}")
    taken = set(net.names)
    added = {}
    for n in (n for n in net.inerters if n in chosen):
        name = f"c_eq_{n}"
        while name in taken:
            name += "_"
        taken.add(name)
        added[n] = name
    expr = fold(net.tree,
                lambda el: f"({el.name} | {added[el.name]})" if el.name in added else el.name,
                lambda parts: "(" + " - ".join(parts) + ")",
                lambda parts: "(" + " | ".join(parts) + ")")
    return Network(expr), tuple(added.values())


def equivalent_suspension(suspension: Suspension, devices: tuple,
                          c_eq: npt.ArrayLike) -> Suspension:
    """Return the linearised design as a linear suspension.

    Each inerter with a positive ``c_eq`` gets a damper of that value in parallel
    (:func:`equivalent_network`); a device with ``c_eq = 0`` (an ideal inerter) gets none.

    Parameters
    ----------
    suspension : Suspension
        One design.
    devices : tuple of (axle, name)
        The fluid inerters, as in :attr:`Linearised.devices`.
    c_eq : array_like, shape (m,)
        Equivalent damper of each device, N s/m, as in :attr:`Linearised.c_eq`.

    Returns
    -------
    Suspension
        Linear struts with the added dampers (their networks may then differ).
    """
    ceq = dict(zip(devices, (float(c) for c in np.asarray(c_eq, dtype=float))))
    out = []
    for axle, strut in (("front", suspension.front), ("rear", suspension.rear)):
        names = [b for b in strut.network.inerters if ceq.get((axle, b), 0.0) > 0.0]
        net, added = equivalent_network(strut.network, names)
        vals = strut.as_dict()
        vals.update({cn: ceq[(axle, b)] for b, cn in zip(names, added)})
        out.append(Strut(net, vals, axle))
    s = Suspension.of(out[0], out[1])
    if suspension.anti_roll:  # a full car's anti-roll networks: kept, ideal
        s = s.with_anti_roll({ax: (a.network, a.as_dict())
                              for ax, a in suspension.anti_roll_struts().items()})
    return s


# -- results ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Linearised:
    """Equivalent linearisation of one design.

    One row of a :class:`LinearisedBatch` (:meth:`LinearisedBatch.design`); what
    :func:`linearise` returns.

    Attributes
    ----------
    rms : ndarray, shape (6,), a full car's (11,)
        RMS in the order of :attr:`outputs` (m/s^2, rad/s^2, m, N).
    devices : tuple of (axle, name)
        The fluid inerters, in the order of the per-device fields.
    fluid : tuple of FluidParams
        Each device's parameters.
    c_eq : ndarray, shape (m,)
        Equivalent damper across each device, including ``c2``, N s/m.
    sigma_v : ndarray, shape (m,)
        RMS relative velocity across each device, m/s.
    sigma_force : ndarray, shape (m,)
        RMS of each device's non-friction force ``b v' + (c2 + sqrt(8/pi) c1 sigma_v) v``, N.
    friction_share : ndarray, shape (m,)
        The friction's part of ``c_eq``, ``sqrt(2/pi) f0 / sigma_v / c_eq`` (or with the
        regularised closure, :func:`friction_damping`), dimensionless.
    force_ratio : ndarray, shape (m,)
        ``f0 / sigma_force`` (dimensionless).
    friction_dominated : tuple of bool
        Per device: likely stick-slip, which the Gaussian closure cannot represent.
    iterations : int
        Fixed-point iterations after the linear start.
    converged : bool
        Always True (a failed linearisation raises).
    residual : float
        Last relative change of ``sigma_v`` (max over devices).
    warnings : tuple of str
        One message per friction-dominated device.
    outputs : tuple of str
        The names of ``rms``: :data:`lti.model.OUTPUTS`, or a full car's eleven
        (:attr:`lti.full_car.FullCar.outputs`).
    """

    rms: np.ndarray
    devices: tuple
    fluid: tuple
    c_eq: np.ndarray
    sigma_v: np.ndarray
    sigma_force: np.ndarray
    friction_share: np.ndarray
    force_ratio: np.ndarray
    friction_dominated: tuple
    iterations: int
    converged: bool
    residual: float
    warnings: tuple = field(default=())
    outputs: tuple = OUTPUTS

    def as_dict(self) -> dict:
        """Return the RMS outputs by name.

        Returns
        -------
        dict
            ``{output name: rms}`` in the order of :attr:`outputs` (m/s^2, rad/s^2, m, N).
        """
        return dict(zip(self.outputs, (float(r) for r in self.rms)))


@dataclass(frozen=True)
class LinearisedBatch:
    """Equivalent linearisation of N designs of one network pair.

    What :func:`linearise_batch` returns; :meth:`design` gives one design's as a
    :class:`Linearised`.

    Attributes
    ----------
    rms : ndarray, shape (N, 6), a full car's (N, 11)
        RMS (:attr:`outputs`, SI); a row of ``inf`` marks a design that did not
        converge (see ``status``).
    devices : tuple of (axle, name)
        The m fluid inerters, in the order of the per-device columns.
    fluid : ndarray, shape (N, m, 3)
        ``(c1, c2, f0)`` of each device (N s^2/m^2, N s/m, N).
    c_eq, sigma_v, sigma_force, friction_share, force_ratio : ndarray, shape (N, m)
        As in :class:`Linearised` (``nan`` where not converged).
    friction_dominated : ndarray of bool, shape (N, m)
        Likely stick-slip (``True`` also for ``status == "locked"``).
    iterations : ndarray of int, shape (N,)
        Fixed-point iterations after the linear start, per design.
    converged : ndarray of bool, shape (N,)
        ``status == "converged"``, per design.
    status : tuple of str
        ``"converged"``, ``"max_iter"`` (no convergence within ``max_iter``), ``"locked"``
        (``sigma_v`` -> 0: the friction locks the device) or ``"unstable"`` (no
        stationary response).
    residual : ndarray, shape (N,)
        Last relative change of ``sigma_v`` (max over devices).
    outputs : tuple of str
        The names of the columns of ``rms`` (as :attr:`Linearised.outputs`).
    """

    rms: np.ndarray
    devices: tuple
    fluid: np.ndarray
    c_eq: np.ndarray
    sigma_v: np.ndarray
    sigma_force: np.ndarray
    friction_share: np.ndarray
    force_ratio: np.ndarray
    friction_dominated: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    status: tuple
    residual: np.ndarray
    outputs: tuple = OUTPUTS

    def design(self, i: int = 0) -> Linearised:
        """Return the linearisation of design ``i`` alone, as :func:`linearise` gives it.

        Parameters
        ----------
        i : int, default 0
            Row of the batch.

        Returns
        -------
        Linearised
            Design ``i``'s results, with ``warnings`` for its friction-dominated devices.

        Raises
        ------
        LinearisationError
            If design ``i`` did not converge (its ``status`` says why).
        """
        if not self.converged[i]:
            raise LinearisationError(f"design {i} of the batch did not converge: its status "
                                     f"is {self.status[i]!r}")
        return Linearised(
            rms=self.rms[i], devices=self.devices,
            fluid=tuple(FluidParams(*map(float, p)) for p in self.fluid[i]),
            c_eq=self.c_eq[i], sigma_v=self.sigma_v[i], sigma_force=self.sigma_force[i],
            friction_share=self.friction_share[i], force_ratio=self.force_ratio[i],
            friction_dominated=tuple(bool(f) for f in self.friction_dominated[i]),
            iterations=int(self.iterations[i]), converged=True,
            residual=float(self.residual[i]), warnings=_warnings(self, i),
            outputs=self.outputs)

    def fitness(self, baseline: npt.ArrayLike, weights: Weights = Weights(),
                travel: str = "off") -> np.ndarray:
        """Return the fitness of eq (24) per design (:func:`lti.fitness.fitness`).

        Parameters
        ----------
        baseline : array_like, shape (6,)
            RMS of the reference design (S0) in the order of :data:`lti.model.OUTPUTS`.
        weights : Weights, optional
            Weights of eq (24); the paper's by default.
        travel : {"off", "penalty"}, default "off"
            ``"penalty"`` adds the suspension-travel penalty of :func:`lti.fitness.fitness`.

        Returns
        -------
        ndarray, shape (N,)
            Fitness (dimensionless); ``inf`` where the design did not converge.

        Raises
        ------
        ValueError
            For a full car's batch: eq (24) weighs the half car's six outputs (a full car's
            J is its problem's, :class:`nonlinear.fluid_tuning.LinearisedFluid`).
        """
        if self.outputs != OUTPUTS:
            raise InputError("fitness is eq (24) of the half car's six outputs; this batch "
                             f"holds a full car's ({', '.join(self.outputs[:3])} ...): its J "
                             "is its problem's (lti.optimize or lti.evaluate with "
                             "model=LinearisedFluid(...))")
        return fitness(self.rms, baseline, weights, travel)


def _indicators(pb: _Problem, st: _State) -> dict:
    """Per-device results and the friction indicators (N, m) from the final state."""
    m = pb.shape[1]
    f0 = pb.fluid[:, :, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        sigma_v = np.sqrt(st.var[:, pb.p : pb.p + m])
        sigma_f = np.sqrt(st.var[:, pb.p + m :])
        share = np.where(f0 > 0, friction_damping(f0, np.exp(st.x), pb.veps) / st.ceq, 0.0)
        ratio = np.where(f0 > 0, f0 / sigma_f, 0.0)
    ok = (st.status == CONVERGED)[:, None]
    dominated = ok & (((share > FRICTION_SHARE_MAX) & (ratio > FORCE_RATIO_MAX)) | (ratio > 1.0))
    if pb.veps is not None:
        with np.errstate(invalid="ignore"):
            dominated &= ~(sigma_v < STUCK_RANGE * pb.veps)
    dominated |= (st.status == LOCKED)[:, None] & (f0 > 0)
    nan = np.nan
    return dict(c_eq=np.where(ok, st.ceq, nan), sigma_v=np.where(ok, sigma_v, nan),
                sigma_force=np.where(ok, sigma_f, nan), friction_share=np.where(ok, share, nan),
                force_ratio=np.where(ok, ratio, nan), friction_dominated=dominated)


def _batch_result(pb: _Problem, st: _State, devices: tuple,
                  outputs: tuple = OUTPUTS) -> LinearisedBatch:
    ok = st.status == CONVERGED
    rms = np.where(ok[:, None], np.sqrt(st.var[:, :pb.p]), np.inf)
    per = {k: _readonly(v) for k, v in _indicators(pb, st).items()}
    return LinearisedBatch(rms=_readonly(rms), devices=devices, fluid=_readonly(pb.fluid),
                           iterations=_readonly(st.iterations), converged=_readonly(ok),
                           status=tuple(st.status), residual=_readonly(st.residual),
                           outputs=outputs, **per)


# -- public entry points -------------------------------------------------------------------


def _check_options(speed, tol, max_iter, relax, veps) -> tuple:
    if veps is not None:
        veps = positive_finite("veps", veps)
    speed = positive_finite("speed", speed)
    tol = positive_finite("tol", tol)
    max_iter = positive_int("max_iter", max_iter)
    if relax is not None:
        relax = positive_finite("relax", relax)
        if relax > 1.0:
            raise InputError(f"relax must be in (0, 1] or None (adaptive), got {relax!r}")
    return speed, tol, max_iter, relax, veps


def _check_devices(devices: tuple, where: str) -> None:
    if not devices:
        raise InputError(f"{where} has no inerter: there is no fluid inerter to linearise")


def _solve(vehicle, reduced, ports, fluid, road, speed, independent, tol, max_iter, relax,
           veps, coherence=None):
    """The problem and its solution; the devices of the ports (:func:`_devices`)."""
    devices, pd = _devices(ports)
    b = np.stack([r.b for r in reduced])[:, [list(pd).index(k) for k in range(len(devices))]]
    tracks = None
    if vehicle.kind == "full":
        tracks = (Coherence.parse(coherence), track_width(vehicle),
                  parity_of(vehicle.outputs, vehicle))
    elif coherence is not None:
        raise InputError(f"coherence is a full car's (two road tracks); a {vehicle.kind} car "
                         f"has one track, got {coherence!r}")
    pb = _Problem(_group(reduced), _resolve_fluid(fluid, devices, b), road, speed,
                  road.delay(vehicle.wheelbase, speed), bool(independent), veps,
                  None if len(devices) == len(ports) else pd, tracks)
    return pb, devices, _iterate(pb, tol, max_iter, relax)


def linearise_batch(vehicle: HalfCar, network: Network | str | tuple, front_params: npt.ArrayLike,
                    rear_params: npt.ArrayLike, fluid_spec: FluidSpec, road: Road, speed: float, *,
                    independent: bool = False, tol: float = 1e-8, max_iter: int = 100,
                    relax: float | None = None, veps: float | None = None,
                    coherence: Coherence | str | None = None,
                    anti_roll: Sequence[tuple] = ()) -> LinearisedBatch:
    """Equivalent linearisation of many designs of one network pair at once (a PSO swarm).

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    network : Network or str, or (front, rear) pair of them
        One network for both axles, or one per axle.
    front_params, rear_params : array_like, shape (N, p_front), (N, p_rear)
        Element values in the order of each network's ``names`` (N/m, N s/m, kg).
    fluid_spec : FluidParams, mapping, callable or None
        See :data:`FluidSpec`; a callable gets each device's ``b`` over the batch, shape
        (N,), e.g. ``FluidFromB("geometry", f0=30.0)``.
    road : Road
        The random road profile (ISO 8608 class).
    speed : float
        Vehicle speed, m/s, positive.
    independent : bool, default False
        Independent front and rear road inputs instead of the wheelbase delay.
    tol : float, default 1e-8
        Convergence: relative change of every ``sigma_v`` below ``tol``.
    max_iter : int, default 100
        Iteration limit per design.
    relax : float in (0, 1], optional
        Fixed relaxation factor; default (None) adaptive (module docstring).
    veps : float, optional
        Linearise the simulator's regularised friction ``f0 tanh(v/veps)`` (m/s) instead of
        the ideal ``f0 sgn v`` (module docstring); no lock-up then.
    coherence : Coherence or str, optional
        A full car's: the left and right tracks' coherence (default
        :data:`lti.coherence.DEFAULT`); refused on a car of one track.
    anti_roll : sequence of (axle, Network, values), default ()
        A full car's anti-roll networks of the designs (values of shape (N, q);
        :attr:`lti.suspension.Suspension.anti_roll`); their inerters stay ideal.

    Returns
    -------
    LinearisedBatch
        Designs that did not converge have ``inf`` RMS and a ``status`` saying why.

    Raises
    ------
    ValueError
        If the parameter arrays do not match the networks or each other in shape, no
        network has an inerter, or an option is out of range (``speed``, ``tol``, ``veps``
        positive, ``max_iter`` a positive integer, ``relax`` in (0, 1]).

    See Also
    --------
    linearise : one design, raising :class:`LinearisationError` on failure.

    Examples
    --------
    >>> import numpy as np
    >>> from lti.presets import LAYOUTS
    >>> from lti.road import Road
    >>> from lti.vehicle import HalfCar
    >>> from nonlinear.linearise import FluidFromB, linearise_batch
    >>> s1 = LAYOUTS["S1"]  # k | (b - c), columns k, b, c
    >>> front = [[10000, 800, 1759], [10000, 600, 1759]]
    >>> rear = [[10000, 455, 1325], [10000, 455, 1325]]
    >>> res = linearise_batch(HalfCar(), s1.network, front, rear, FluidFromB("table4"),
    ...                       Road.iso("A"), 10.0)
    >>> res.status, res.rms.shape
    (('converged', 'converged'), (2, 6))
    """
    speed, tol, max_iter, relax, veps = _check_options(speed, tol, max_iter, relax, veps)
    fnet, rnet = network if isinstance(network, tuple) else (network, network)
    fnet, rnet = parse_network(fnet), parse_network(rnet)
    fp = np.atleast_2d(np.asarray(front_params, dtype=float))
    rp = np.atleast_2d(np.asarray(rear_params, dtype=float))
    for label, p, net in (("front_params", fp, fnet), ("rear_params", rp, rnet)):
        if p.ndim != 2 or p.shape[0] == 0 or p.shape[1] != len(net.names):
            raise InputError(f"{label} must have shape (N >= 1, {len(net.names)}) with columns "
                             f"{', '.join(net.names)} of {net.expression!r}, got {p.shape}")
    if fp.shape[0] != rp.shape[0]:
        raise InputError(f"front_params and rear_params must have the same number of rows, "
                         f"got {fp.shape[0]} and {rp.shape[0]}")
    _check_devices(fnet.inerters + rnet.inerters, f"network {fnet.expression!r}"
                   + ("" if fnet == rnet else f" / {rnet.expression!r}"))
    reduced, devices, full = [], (), None
    batch = Suspension.batch(fnet, fp, rp, rear_network=rnet)
    if anti_roll:
        batch = batch.with_anti_roll({ax: (net, v) for ax, net, v in anti_roll})
    for one in batch:
        red, devices, full = _reduce(vehicle, one, full)
        reduced.append(red)
    pb, devices, st = _solve(vehicle, reduced, devices, fluid_spec, road, speed, independent,
                             tol, max_iter, relax, veps, coherence)
    return _batch_result(pb, st, devices, _output_names(vehicle))


def _output_names(vehicle: HalfCar) -> tuple:
    """The raw outputs of the linearisation's RMS: the half car's six, a full car's eleven."""
    return tuple(getattr(vehicle, "outputs", OUTPUTS)) if vehicle.kind == "full" else OUTPUTS


def _failure(status: str, st: _State, devices: tuple, tol: float, max_iter: int) -> str:
    if status != MAX_ITER and st.start_ok is not None and not st.start_ok[0] \
            and st.iterations[0] <= 1:  # nothing to iterate on: the linear car itself
        return ("has no stationary response to start from: the linear model with each "
                "device's c2 alone is unstable, undamped or too ill-conditioned for an exact "
                "solve (check the design's and the car's element values, e.g. with check "
                "without fluid inerters)")
    if status == MAX_ITER:
        return (f"did not converge in max_iter={max_iter} iterations (last relative change "
                f"of sigma_v {st.residual[0]:.3g} > tol={tol:g})")
    if status == LOCKED:
        k = int(np.argmin(st.x[0] - st.x0[0]))
        return (f"locks device {' '.join(devices[k])} after {st.iterations[0]} iterations: its "
                f"sigma_v fell from {math.exp(st.x0[0, k]):.4g} to {math.exp(st.x[0, k]):.4g} "
                f"m/s (limit SIGMA_FLOOR={SIGMA_FLOOR:g} of the start, or c_eq too large for a "
                "stationary solution): the friction f0 locks the device and the Gaussian "
                "closure has no sliding solution")
    return (f"the linearised model has no stationary response (unstable or marginally "
            f"stable) after {st.iterations[0]} iterations")


def _warnings(res: LinearisedBatch, i: int) -> tuple:
    return tuple(
        f"device {ax} {nm}: friction-dominated (friction share of c_eq "
        f"{res.friction_share[i, k]:.2f}, f0 / RMS non-friction force "
        f"{res.force_ratio[i, k]:.2f}): likely stick-slip, which a Gaussian closure "
        "cannot represent"
        for k, (ax, nm) in enumerate(res.devices) if res.friction_dominated[i, k])


def linearise(vehicle: HalfCar, suspension: Suspension | str, fluid: FluidSpec, road: Road,
              speed: float, *, independent: bool = False, tol: float = 1e-8,
              max_iter: int = 100, relax: float | None = None,
              veps: float | None = None,
              coherence: Coherence | str | None = None) -> Linearised:
    """Equivalent linearisation of one design with fluid inerters.

    Each fluid inerter is replaced by the ideal inerter ``b`` with an equivalent damper
    ``c_eq`` across it, found by a fixed-point iteration on the Gaussian closure
    ``c_eq = c2 + sqrt(8/pi) c1 sigma_v + sqrt(2/pi) f0 / sigma_v`` with ``sigma_v``
    the exact stationary RMS device velocity of the linearised model (module docstring).

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    suspension : Suspension or str
        One design (a preset name: its Table 3 values); at least one strut has an inerter.
    fluid : FluidParams, mapping ``{(axle, name): FluidParams}``, callable or None
        As for :func:`linearise_batch` (a callable gets ``b`` of shape (1,)).
    road : Road
        The random road profile (ISO 8608 class).
    speed : float
        Vehicle speed, m/s, positive.
    independent : bool, default False
        Independent front and rear road inputs instead of the wheelbase delay.
    tol : float, default 1e-8
        Convergence: relative change of every ``sigma_v`` below ``tol``.
    max_iter : int, default 100
        Iteration limit.
    relax : float in (0, 1], optional
        Fixed relaxation factor; default (None) adaptive.
    veps : float, optional
        Linearise the simulator's regularised friction ``f0 tanh(v/veps)`` (m/s) instead of
        the ideal ``f0 sgn v``.
    coherence : Coherence or str, optional
        A full car's: the left and right tracks' coherence
        (:class:`lti.coherence.Coherence`; default :data:`lti.coherence.DEFAULT`); refused
        on a car of one track.

    Returns
    -------
    Linearised
        RMS outputs, the equivalent dampers and the friction indicators; ``warnings``
        names each friction-dominated device (likely stick-slip).

    Raises
    ------
    ValueError
        For bad input (the message names the parameter), or when neither strut has an
        inerter.
    LinearisationError
        If the iteration does not converge (a ValueError; the message gives the reason
        and the limit).

    See Also
    --------
    linearise_batch : many designs at once, without raising on failure.
    equivalent_suspension : the linearised design as linear struts.

    References
    ----------
    .. [1] T. K. Caughey, "Equivalent linearization techniques", J. Acoust. Soc. Am. 35,
       1963.
    .. [2] J. B. Roberts and P. D. Spanos, *Random Vibration and Statistical
       Linearization*, Wiley, 1990, ch. 5.

    Examples
    --------
    The paper's S1 with the Table 4 devices on an ISO class A road at 10 m/s:

    >>> import numpy as np
    >>> from lti.road import Road
    >>> from lti.suspension import Suspension
    >>> from lti.vehicle import HalfCar
    >>> from nonlinear.fluid_inerter import fluid_for
    >>> from nonlinear.linearise import linearise
    >>> s1 = Suspension("S1")
    >>> lin = linearise(HalfCar(), s1, fluid_for(s1, "table4"), Road.iso("A"), 10.0)
    >>> lin.devices
    (('front', 'b'), ('rear', 'b'))
    >>> round(lin.as_dict()["body_acc"], 4)  # m/s^2
    0.1462
    >>> np.round(lin.c_eq, -3)  # N s/m
    array([687000., 435000.])
    """
    speed, tol, max_iter, relax, veps = _check_options(speed, tol, max_iter, relax, veps)
    s = as_suspension(suspension)
    red, devices, _ = _reduce(vehicle, s)
    _check_devices(devices, f"front {s.front_network.expression!r} / rear "
                   f"{s.rear_network.expression!r}")
    pb, devices, st = _solve(vehicle, [red], devices, fluid, road, speed, independent, tol,
                             max_iter, relax, veps, coherence)
    res = _batch_result(pb, st, devices, _output_names(vehicle))
    if not res.converged[0]:
        raise LinearisationError(f"linearisation of front {s.front.as_dict()}, rear "
                                 f"{s.rear.as_dict()} "
                                 + _failure(res.status[0], st, devices, tol, max_iter))
    return res.design(0)
