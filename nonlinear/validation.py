r"""The validation study of the linearisation against the simulator (used by the reports and
the tests): :data:`VALIDATION_CASES`, :data:`STRESS_CASES`, :func:`validate`.

Validation (:data:`VALIDATION_CASES`, :func:`validate`)
-------------------------------------------------------
The regimes where the nonlinearity matters: the parallel inerter ``k | c | b`` with light
damping (``c1`` alone, ``f0`` alone, mixed), S3b with a loose inerter (the same three),
and the paper's S3b with ``c1``, each on roads A and C at 10 and 20 m/s (28 cases).  Each
family is one physical device on all four roads where one keeps the ideal inerter 10-40 %
away from the linearised RMS on every road; friction alone (which matters on smooth roads)
and the loose S3b's quadratic damping (which matters on rough ones) need one device for
the A roads and one for the C roads.  :func:`validate` reports how far the ideal inerter
is from the *simulated* RMS.  :data:`STRESS_CASES` add friction-dominated cases outside
that band: where the Gaussian closure fails.
The simulator runs every case beside its linearised counterpart (``c2 = c_eq``, ``c1 =
f0 = 0``) on the same road (common random numbers): the ratio of the two sample RMS is the
closure error with a far smaller interval than either RMS alone (:func:`paired_ratio`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import t as student

from lti.model import OUTPUTS
from lti.network import Strut
from lti.norm import rms as exact_rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.vehicle import HalfCar

from .fluid_inerter import DEFAULT_VEPS, FluidParams
from .linearise import Linearised, linearise
from .simulator import Case, default_dt, simulate
from .study import share_progress

__all__ = ["ValidationCase", "ValidationRow", "VALIDATION_CASES", "STRESS_CASES", "validate",
           "paired_ratio"]


PARALLEL = Strut("k | c | b", dict(k=20000.0, c=600.0, b=300.0))
LOOSE_S3B = Strut("k1 | (b - (k2 | c))", dict(k1=15000.0, b=300.0, k2=20000.0, c=1000.0))
#: Outputs compared: the simulator's body and pitch accelerations leave out the direct
#: feed of the nonlinear force when the inerter acts on the body itself (``k | c | b``),
#: so for the parallel inerter only travel and tyre load are compared.
ALL_OUTPUTS, NO_ACC = (0, 1, 2, 3, 4, 5), (2, 3, 4, 5)


@dataclass(frozen=True)
class ValidationCase:
    """One comparison of the linearisation with the simulator.

    Attributes
    ----------
    label : str
        Family and device, e.g. ``"parallel, c1 c1=1000"``.
    family : str
        The network and what is nonlinear, e.g. ``"parallel, c1"``.
    suspension : Suspension
        The design.
    fluid : FluidParams
        The fluid parameters of every inerter (``c1`` N s^2/m^2, ``f0`` N; ``c2 = 0``).
    grade : str
        ISO 8608 road grade, ``"A"`` or ``"C"``.
    speed : float
        Vehicle speed, m/s.
    outputs : tuple of int
        Indices into :data:`lti.model.OUTPUTS` of the outputs compared (the parallel
        inerter's accelerations are left out, module docstring).
    """

    label: str
    family: str
    suspension: Suspension
    fluid: FluidParams
    grade: str
    speed: float
    outputs: tuple

    @property
    def road(self) -> Road:
        """The ISO 8608 road."""
        return Road.iso(self.grade)

    @property
    def where(self) -> str:
        """Road and speed, e.g. ``A10``."""
        return f"{self.grade}{self.speed:g}"

    def scenario(self, vehicle: HalfCar = HalfCar()) -> Scenario:
        """The case's road and speed on ``vehicle`` (Table 2's car by default).

        Parameters
        ----------
        vehicle : HalfCar, default HalfCar()
            The car.

        Returns
        -------
        Scenario
            One condition (the ISO 8608 grade at the speed, m/s) and one load case.
        """
        return Scenario(road=self.road, speed=self.speed, vehicle=vehicle)


def _cases(family, front, rear, outputs, table):
    out = []
    for (grade, speed), (c1, f0) in table.items():
        fp = FluidParams(c1=float(c1), f0=float(f0))
        what = " ".join(p for p in (f"c1={c1:g}" if c1 else "", f"f0={f0:g}" if f0 else "") if p)
        out.append(ValidationCase(f"{family} {what}", family, Suspension.of(front, rear), fp,
                                  grade, float(speed), outputs))
    return out


_ROADS = (("A", 10.0), ("A", 20.0), ("C", 10.0), ("C", 20.0))
_A, _C = _ROADS[:2], _ROADS[2:]
S3B = LAYOUTS["S3b"]


def _on(roads, c1, f0) -> dict:
    return {r: (c1, f0) for r in roads}


#: The 28 validation cases (module docstring): one physical device (c1 N s^2/m^2, f0 N)
#: per family on all four roads where one exists, else one for the A and one for the C
#: roads (friction matters on smooth roads, quadratic damping on rough ones).
VALIDATION_CASES = (
    _cases("parallel, c1", PARALLEL, PARALLEL, NO_ACC, _on(_ROADS, 1000, 0))
    + _cases("parallel, f0", PARALLEL, PARALLEL, NO_ACC, {**_on(_A, 0, 30), **_on(_C, 0, 100)})
    + _cases("parallel, mixed", PARALLEL, PARALLEL, NO_ACC, _on(_ROADS, 600, 20))
    + _cases("loose S3b, c1", LOOSE_S3B, LOOSE_S3B, ALL_OUTPUTS,
             {**_on(_A, 1000, 0), **_on(_C, 300, 0)})
    + _cases("loose S3b, f0", LOOSE_S3B, LOOSE_S3B, ALL_OUTPUTS,
             {**_on(_A, 0, 1.5), **_on(_C, 0, 5)})
    + _cases("loose S3b, mixed", LOOSE_S3B, LOOSE_S3B, ALL_OUTPUTS, _on(_ROADS, 300, 1))
    + _cases("S3b (Table 3), c1", S3B.front, S3B.rear, ALL_OUTPUTS, _on(_ROADS, 2200, 0))
)
#: Friction-dominated cases outside the 10-40 % band: where the Gaussian closure fails.
STRESS_CASES = (
    _cases("parallel, f0 (heavy)", PARALLEL, PARALLEL, NO_ACC, _on(_A, 0, 100))
    + _cases("loose S3b, f0 (heavy)", LOOSE_S3B, LOOSE_S3B, ALL_OUTPUTS, _on(_A, 0, 30))
)


@dataclass(frozen=True)
class ValidationRow:
    """One case of :func:`validate`.

    Attributes
    ----------
    case : ValidationCase
        The case compared.
    linearised : Linearised
        Its linearisation (with the simulator's friction law).
    ideal : ndarray (6,)
        Exact RMS of the ideal inerter.
    sim, sim_ci : ndarray (6,)
        Simulated RMS of the fluid inerter and its 95 % half-width.
    error : ndarray (6,)
        ``linearised / simulated - 1``.
    closure, closure_ci : ndarray (6,)
        Paired closure error (same road, against the linearised model simulated) and its
        95 % half-width.
    """

    case: ValidationCase
    linearised: Linearised
    ideal: np.ndarray
    sim: np.ndarray
    sim_ci: np.ndarray
    error: np.ndarray
    closure: np.ndarray
    closure_ci: np.ndarray

    @property
    def ideal_gap(self) -> float:
        """Largest ``|ideal / simulated - 1|`` over the compared body, pitch and travel."""
        j = [c for c in self.case.outputs if c < 4]
        return float(np.max(np.abs(self.ideal / self.sim - 1)[j]))


def paired_ratio(bm_a: np.ndarray, bm_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the RMS ratio of two runs on the same road and its relative 95 % half-width.

    Ratio estimator on the batch mean squares (common random numbers): ``R = mean(a) /
    mean(b)``, ``se(R) = std(a - R b) / sqrt(B) / mean(b)``; the RMS ratio is ``sqrt(R)``,
    its relative half-width ``t_0.975 se(R) / (2 R)`` (Student's t, ``B - 1`` degrees of
    freedom).

    Parameters
    ----------
    bm_a, bm_b : ndarray, shape (B, p)
        Batch mean squares of the two runs, batch by batch on the same road (B >= 2).

    Returns
    -------
    ratio : ndarray, shape (p,)
        ``rms_a / rms_b`` per output.
    half_width : ndarray, shape (p,)
        Its 95 % half-width relative to the ratio.
    """
    B = bm_a.shape[0]
    R = bm_a.mean(axis=0) / bm_b.mean(axis=0)
    se = (bm_a - R * bm_b).std(axis=0, ddof=1) / math.sqrt(B) / bm_b.mean(axis=0)
    return np.sqrt(R), student.ppf(0.975, B - 1) * se / (2 * R)


def validate(cases: Sequence[ValidationCase] = VALIDATION_CASES, *, duration: float = 1200.0,
             seeds: Sequence[int] = (0,), veps: float | None = DEFAULT_VEPS,
             vehicle: HalfCar = HalfCar(),
             progress: Callable[[int, int], object] | None = None) -> list[ValidationRow]:
    """Linearise every case and simulate it beside its linearised counterpart.

    Cases are simulated in one batch per speed (each at its converged step), every case
    beside its linearised twin (``c2 = c_eq``, ``c1 = f0 = 0``) on the same road.

    Parameters
    ----------
    cases : sequence of ValidationCase, default VALIDATION_CASES
        The cases to compare.
    duration : float, default 1200.0
        Simulated time per seed, s.
    seeds : sequence of int, default (0,)
        Road seeds.
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s (the simulator's own by default).
    vehicle : HalfCar, optional
        The car (Table 2's by default).
    progress : callable, optional
        ``progress(done, total)`` counts the batches' steps as they advance, each batch
        weighted by its number of cases (in per mille); it changes no number.

    Returns
    -------
    list of ValidationRow
        One per case, in the order of ``cases``.

    Raises
    ------
    LinearisationError
        If a case's linearisation does not converge (a ValueError).
    """
    rows = {}
    speeds = sorted({c.speed for c in cases})
    weight = [sum(c.speed == s for c in cases) for s in speeds]
    for g, speed in enumerate(speeds):
        group = [c for c in cases if c.speed == speed]
        lins = [linearise(vehicle, c.suspension, c.fluid, c.road, c.speed, veps=veps)
                for c in group]
        sim = []
        for c, lin in zip(group, lins):
            twin = {d: FluidParams(c2=float(ce)) for d, ce in zip(lin.devices, lin.c_eq)}
            where = c.scenario(vehicle)
            sim += [Case(where, c.suspension, c.fluid, label=c.label),
                    Case(where, c.suspension, twin, label=c.label + " (linearised)")]
        res = simulate(sim, duration, dt=default_dt(sim), seeds=tuple(seeds), store=(),
                       progress=share_progress(progress, weight, g))
        for k, (c, lin) in enumerate(zip(group, lins)):
            rho, ci = paired_ratio(res.batch_ms[2 * k], res.batch_ms[2 * k + 1])
            ideal = np.array([exact_rms(vehicle, c.suspension, c.road, c.speed)[n]
                              for n in OUTPUTS])
            rows[id(c)] = ValidationRow(
                case=c, linearised=lin, ideal=ideal, sim=res.rms[2 * k],
                sim_ci=res.ci95[2 * k], error=lin.rms / res.rms[2 * k] - 1,
                closure=1 / rho - 1, closure_ci=ci / rho)  # ci is relative
    return [rows[id(c)] for c in cases]

