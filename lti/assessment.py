"""The assessment of one design: what ``halfcar check`` reports, as one library call.

:func:`evaluate` takes a design (a preset name, or a front and a rear
:class:`~lti.network.Strut`) and where and how the car is used (one road and speed, or an
operating profile of conditions and load cases), and returns one :class:`Assessment`:

* on every case (condition x load), the exact RMS of every output (the six of eq 24,
  the ISO 2631-1 weighted ones, the comfort value), road holding (the RMS dynamic over
  the static wheel load and the probability of lift-off, :mod:`lti.outputs`), S0's values
  beside them, the ISO 2631-1 comfort verdict and the case's J;
* J aggregated over the cases, with its terms (weighted term, travel penalty);
* per load case, the static quantities (:class:`~lti.static.StaticResponse`: static
  stiffness, sag, ride rate in N/m, the springs-only ride-frequency estimate in rad/s) and
  the modes (:class:`~lti.modes.Modes`, with the body's bounce and pitch modes);
* warnings where the linear model is out of its range (:attr:`Assessment.range_warnings`:
  a tyre that leaves the road, a strut that extends past its sag);
* the status of every constraint (its worst value over the cases, its limit, met or not);
* with road events, the event outputs of the design beside S0's (the worst over the
  events).

Everything is computed by one :class:`lti.problem.DesignProblem` (the object every search
tunes), so ``evaluate`` scores a design exactly as the searches do; the assessment is a
named view of its :class:`~lti.problem.Evaluation`.  All values are SI (rad/s for
frequencies).

Where the linear model stands
-----------------------------
The linear model keeps the tyre on the road (its spring pulls as well as pushes) and has no
stops on the strut.  Its random-road figures stand for the car while neither happens more
than rarely; :attr:`Assessment.range_warnings` flags a case where

* the tyre-load ratio (RMS dynamic over static wheel load) exceeds
  :data:`TIRE_LOAD_RATIO_MAX` = 1/3: the Gaussian dynamic load then cancels the static
  load within three standard deviations, so the wheel would leave the road more than
  ``Phi(-3)`` = 0.13 % of the time (``lift_off_*`` above 1.35e-3);
* the RMS travel exceeds :data:`TRAVEL_SAG_FRACTION` = 1/3 of the strut's static sag:
  past its sag the strut would extend beyond its spring's free length (top out) more than
  0.13 % of the time, three standard deviations as above.  The sag is the only travel
  range the model knows; a real car's bump-stop-free range is usually shorter, which a
  travel constraint (``travel_front <= ...``) states.
"""

from __future__ import annotations

import html
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from . import outputs
from .comfort import ComfortVerdict, comfort_verdict
from .errors import InputError, InputTypeError
from .fitness import WeightsSpec
from .modes import Modes, modes
from .network import Network, Strut
from .norm import UnstableDesignError, diagnose
from .presets import Layout, resolve_design
from .problem import DEFAULT_CONSTRAINTS, Constraint, DesignProblem, Evaluation
from .road import Road
from .scenario import Condition, EventCase, LoadCase
from .static import AXLES, StaticResponse, static_response
from .vehicle import HalfCar

__all__ = ["evaluate", "Assessment", "CaseResult", "LoadResult", "ConstraintStatus",
           "RangeWarning", "ROAD_HOLDING", "case_outputs", "MET_TOL", "TIRE_LOAD_RATIO_MAX",
           "TRAVEL_SAG_FRACTION", "range_warnings_of"]

#: Road holding beside the RMS: the RMS dynamic over the static wheel load, and the
#: probability of lift-off under the Gaussian response (:mod:`lti.outputs`).
ROAD_HOLDING = tuple(f"{q}_{ax}" for q in ("tire_load_ratio", "lift_off") for ax in AXLES)
#: Relative margin within which a constraint's value still counts as meeting its limit
#: (rounding of the limit's own computation, e.g. S0's value).
MET_TOL = 1e-12
#: Largest tyre-load ratio (RMS dynamic over static wheel load) the linear model stands for:
#: the wheel leaves the road at a three-sigma load, lift-off probability Phi(-3) = 1.35e-3.
TIRE_LOAD_RATIO_MAX = 1 / 3
#: Largest RMS travel the linear model stands for, as a fraction of the static sag: the
#: strut extends past its sag (the spring's free length) at three sigma.
TRAVEL_SAG_FRACTION = 1 / 3


def case_outputs(point: float | None = None) -> tuple[str, ...]:
    """The names of the outputs reported on every case of an assessment.

    They are the solved outputs (:func:`lti.outputs.solved_columns`), ``comfort_av``, road
    holding (:data:`ROAD_HOLDING`), and the larger travel and tyre load of the two axles.

    Parameters
    ----------
    point : float, optional
        A body point this far ahead of the CG, m, whose ISO 2631-1 weighted acceleration
        is added (``None``: none).

    Returns
    -------
    tuple of str
        Output names of the registry (:mod:`lti.outputs`), without repeats.

    Examples
    --------
    >>> from lti.assessment import case_outputs
    >>> case_outputs()[:3]
    ('body_acc', 'pitch_acc', 'travel_front')
    """
    return tuple(dict.fromkeys((*outputs.solved_columns(point), "comfort_av", *ROAD_HOLDING,
                                "travel_max", "tire_load_max")))


@dataclass(frozen=True)
class CaseResult:
    """One case (operating condition x load case) of an assessment.

    Attributes
    ----------
    condition : Condition
        The road and speed.
    load : LoadCase
        The vehicle.
    share : float
        The case's share of the use, normalised over the cases (1 for a single case).
    values : Mapping[str, float]
        Every output of :func:`case_outputs` of the design, SI (RMS for the random-road
        outputs, a probability for ``lift_off_*``).
    baseline : Mapping[str, float]
        S0's values (Table 3) on the same case.
    J : float
        The case's objective (weighted term plus travel penalty), normalised by S0 on this
        case (S0 = 1).
    comfort : ComfortVerdict
        ISO 2631-1's vibration total value and comfort band(s) of the design on this case.
    """

    condition: Condition
    load: LoadCase
    share: float
    values: Mapping[str, float]
    baseline: Mapping[str, float]
    J: float
    comfort: ComfortVerdict

    @property
    def label(self) -> str:
        """``"condition / load"``, e.g. ``"B@13.9 / laden"`` (``vehicle`` when unnamed)."""
        return f"{self.condition.label} / {self.load.name or 'vehicle'}"


@dataclass(frozen=True)
class LoadResult:
    """The design at rest and its modes on one load case.

    Attributes
    ----------
    load : LoadCase
        The load case (the car and its share of the use).
    static : StaticResponse
        Static stiffness (N/m), strut and wheel loads (N), sag (m), ride rate (N/m) and
        springs-only ride-frequency estimate (rad/s) of each axle (fields of shape (2,):
        front, rear).
    modes : Modes
        Every mode of the design on this car (rad/s, damping ratios, kinds).
    """

    load: LoadCase
    static: StaticResponse
    modes: Modes


@dataclass(frozen=True)
class ConstraintStatus:
    """Whether a design meets one constraint.

    Attributes
    ----------
    constraint : Constraint
        The constraint (output, operator, limit).
    value : float
        The design's worst value over the cases (the largest for ``<=``, the smallest for
        ``>=``), in the output's SI unit.
    limit : float
        The limit, SI (S0's own worst value for a limit of ``"S0"``).
    met : bool
        Within :data:`MET_TOL` (relative) of the limit counts as met.
    """

    constraint: Constraint
    value: float
    limit: float
    met: bool

    @property
    def unit(self) -> str:
        """The output's SI unit (``-`` for a ratio)."""
        return outputs.unit(self.constraint.output)


@dataclass(frozen=True)
class RangeWarning:
    """A case where the linear model is out of its range (module docstring).

    Attributes
    ----------
    case : str
        The case's label (:attr:`CaseResult.label`).
    axle : str
        ``"front"`` or ``"rear"``.
    output : str
        The output beyond its range: ``tire_load_ratio_{axle}`` or ``travel_{axle}``.
    value : float
        Its value (SI).
    limit : float
        The largest value the linear model stands for (SI).
    message : str
        One line saying what and why.
    """

    case: str
    axle: str
    output: str
    value: float
    limit: float
    message: str


def range_warnings_of(vehicle: HalfCar, values: Mapping[str, float],
                      sag: Sequence[float] | np.ndarray, case: str = "",
                      where: str = "") -> list[RangeWarning]:
    """Where one case's random-road figures are beyond the linear model's range.

    The one rule of the module docstring (a tyre-load ratio above
    :data:`TIRE_LOAD_RATIO_MAX`, an RMS travel above :data:`TRAVEL_SAG_FRACTION` of the
    static sag), for any command that reports such figures (``check``, ``sweep``,
    ``optimize``).

    Parameters
    ----------
    vehicle : HalfCar
        The car of the case (its static wheel loads give the tyre-load ratio).
    values : mapping of str to float
        RMS outputs of the case (SI): ``travel_front``, ``travel_rear`` (m) and either
        ``tire_load_ratio_*`` and ``lift_off_*`` or the RMS tyre loads ``tire_load_front``,
        ``tire_load_rear`` (N), from which they are derived (:mod:`lti.outputs`).
    sag : sequence of 2 floats
        The static sag of the front and the rear strut, m (:mod:`lti.static`).
    case : str, default ""
        The case's label, kept in :attr:`RangeWarning.case`.
    where : str, default ""
        Said in each message after the figure, e.g. ``" on B@20"`` (empty: nothing).

    Returns
    -------
    list of RangeWarning
        Front, then rear; tyre-load ratio, then travel; empty when the model holds.
    """
    values = dict(values)
    missing = [n for n in ROAD_HOLDING if n not in values]
    if missing:
        tl = ("tire_load_front", "tire_load_rear")
        got = outputs.derive(np.array([[values[n] for n in tl]]), tl, missing,
                             outputs.Context(vehicle))[0]
        values.update(zip(missing, got.tolist()))
    out = []
    for i, ax in enumerate(AXLES):
        ratio, lift = values[f"tire_load_ratio_{ax}"], values[f"lift_off_{ax}"]
        if ratio > TIRE_LOAD_RATIO_MAX:
            out.append(RangeWarning(
                case, ax, f"tire_load_ratio_{ax}", float(ratio), TIRE_LOAD_RATIO_MAX,
                f"{ax} tyre-load ratio {ratio:.3g} (lift-off probability {lift:.3g}){where} is "
                f"beyond the linear model's range (ratio <= 1/3, lift-off probability <= "
                f"0.00135): the model's tyre pulls the wheel down where a real one would "
                f"leave the road, so its figures here are not physical"))
        travel, limit = values[f"travel_{ax}"], TRAVEL_SAG_FRACTION * float(sag[i])
        if travel > limit:
            out.append(RangeWarning(
                case, ax, f"travel_{ax}", float(travel), limit,
                f"{ax} RMS travel {travel:.3g} m{where} is beyond the linear model's range "
                f"(RMS <= sag/3 = {limit:.3g} m; past its sag of {float(sag[i]):.3g} m the "
                f"strut would extend beyond its spring's free length, and the model has no "
                f"stops), so its figures here are not physical"))
    return out


def _range_warnings(case: CaseResult, static: StaticResponse, many: bool) -> list:
    """The range warnings of one case (module docstring)."""
    return range_warnings_of(case.load.vehicle, case.values, static.sag, case.label,
                             f" on {case.label}" if many else "")


@dataclass(frozen=True, repr=False)
class Assessment:
    """The assessment of one design (:func:`evaluate`).

    Attributes
    ----------
    front, rear : Strut
        The design as evaluated.
    J : float
        The objective aggregated over the cases (share-weighted mean or worst case), each
        case normalised by S0 on that case (S0 = 1).
    weighted_term, travel_penalty : float
        J's terms, aggregated as J is; ``J = weighted_term + travel_penalty``.
    cases : tuple of CaseResult
        Every case, loads outer, conditions inner (one for a single road and speed).
    loads : tuple of LoadResult
        Static quantities and modes on each load case.
    constraints : tuple of ConstraintStatus
        The status of every constraint asked for (reported, not enforced).
    events : tuple of EventCase
        The road events (each with its time window set), empty without.
    event_values, event_baseline : Mapping[str, float]
        Every event output of the design and of S0: the worst over the events and the
        load cases (SI); empty without events.
    problem : DesignProblem
        The problem the design was evaluated on (cases, objective, S0 baseline).
    evaluation : Evaluation
        The problem's evaluation of the design (a batch of one), which the fields above
        name.
    """

    front: Strut
    rear: Strut
    J: float
    weighted_term: float
    travel_penalty: float
    cases: tuple[CaseResult, ...]
    loads: tuple[LoadResult, ...]
    constraints: tuple[ConstraintStatus, ...]
    events: tuple[EventCase, ...]
    event_values: Mapping[str, float]
    event_baseline: Mapping[str, float]
    problem: DesignProblem
    evaluation: Evaluation

    # -- the single case -------------------------------------------------------------------
    @property
    def network(self) -> Network:
        """The network of both struts."""
        return self.front.network

    @property
    def case(self) -> CaseResult:
        """The only case of a single road and speed on one car.

        Raises
        ------
        ValueError
            For a profile of several cases (read :attr:`cases`).
        """
        if len(self.cases) != 1:
            raise InputError(f"the assessment has {len(self.cases)} cases (a profile): read "
                             "cases[k] instead of case")
        return self.cases[0]

    @property
    def values(self) -> Mapping[str, float]:
        """The outputs of the only case (:attr:`case`), SI."""
        return self.case.values

    @property
    def baseline(self) -> Mapping[str, float]:
        """S0's outputs on the only case (:attr:`case`), SI."""
        return self.case.baseline

    @property
    def comfort(self) -> ComfortVerdict:
        """The ISO 2631-1 comfort verdict on the only case (:attr:`case`)."""
        return self.case.comfort

    @property
    def feasible(self) -> bool:
        """Whether every constraint is met."""
        return all(c.met for c in self.constraints)

    @property
    def range_warnings(self) -> tuple[RangeWarning, ...]:
        """The cases and axles where the linear model is out of its range.

        A tyre-load ratio above :data:`TIRE_LOAD_RATIO_MAX`, an RMS travel above
        :data:`TRAVEL_SAG_FRACTION` of the static sag (module docstring); empty when the
        model holds everywhere.
        """
        n_cond = len(self.problem.conditions)
        many = len(self.cases) > 1
        return tuple(w for k, c in enumerate(self.cases)
                     for w in _range_warnings(c, self.loads[k // n_cond].static, many))

    # -- display ---------------------------------------------------------------------------
    def _shown(self) -> tuple[str, ...]:
        return (*outputs.solved_columns(self.problem.point), *ROAD_HOLDING)

    def __repr__(self) -> str:
        many = len(self.cases) > 1
        where = (f"{self.problem.aggregate} over {len(self.cases)} cases" if many
                 else f"case {self.cases[0].label}")
        lines = [f"Assessment of {self.network.expression}: front {self.front.as_dict()}, "
                 f"rear {self.rear.as_dict()}",
                 f"  {where}: J = {self.J:.4f} (weighted {self.weighted_term:.4f} + travel "
                 f"penalty {self.travel_penalty:.4f}; S0 = 1)"]
        if many:
            lines.append(f"  {'case':<24}{'share':>8}{'J':>9}{'body_acc m/s^2':>16}"
                         f"{'comfort_av m/s^2':>18}")
            for c in self.cases:
                lines.append(f"  {c.label:<24}{c.share:>8.3g}{c.J:>9.4f}"
                             f"{c.values['body_acc']:>16.5g}{c.values['comfort_av']:>18.5g}")
        else:
            c = self.cases[0]
            lines.append(f"  {'output':<23}{'unit':<9}{'value':>12}{'S0':>12}")
            for n in self._shown():
                lines.append(f"  {n:<23}{outputs.unit(n):<9}{c.values[n]:>12.5g}"
                             f"{c.baseline[n]:>12.5g}")
        for c in self.cases[:1] if len(self.cases) == 1 else ():
            lines.append(f"  comfort (ISO 2631-1): a_v = {c.comfort.a_v:.4g} m/s^2, "
                         + " / ".join(c.comfort.bands))
        for ld in self.loads:
            s, m, name = ld.static, ld.modes, ld.load.name or "vehicle"
            lines += [f"  static {ax:<5} ({name}): stiffness {s.stiffness[i]:.5g} N/m, sag "
                      f"{s.sag[i]:.4g} m, springs-only ride frequency {s.omega[i]:.4g} rad/s"
                      for i, ax in enumerate(AXLES)]
            lines.append(f"  modes ({name}): " + "; ".join(
                f"{m.kind[i]} {m.omega[i]:.4g} rad/s zeta {m.zeta[i]:.2f}" if m.oscillatory[i]
                else f"{m.kind[i]} relaxation, time constant {m.time_constant[i]:.4g} s"
                for i in range(len(m))))
            body = [(dof, m.body_mode(dof)) for dof in ("bounce", "pitch")]
            body.append(("least damped", m.least_damped_body_mode()))
            lines.append(f"  body modes ({name}): " + "; ".join(
                f"{dof} {m.omega[j]:.4g} rad/s zeta {m.zeta[j]:.2f}" if j is not None
                else f"{dof} does not oscillate" for dof, j in body))
        lines += [f"  warning: {w.message}" for w in self.range_warnings]
        bad = [str(c.constraint) for c in self.constraints if not c.met]
        lines.append(f"  constraints: {len(self.constraints) - len(bad)} of "
                     f"{len(self.constraints)} met" + (f"; not met: {', '.join(bad)}"
                                                      if bad else ""))
        if self.events:
            lines.append(f"  road events ({len(self.events)}): " + ", ".join(
                f"{n} {self.event_values[n]:.4g} {outputs.unit(n)}"
                for n in ("event_body_acc_peak", "event_compression_front",
                          "event_compression_rear", "event_unload_ratio_front",
                          "event_unload_ratio_rear")))
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        esc = html.escape
        head = (f"<p><b>Assessment of <code>{esc(self.network.expression)}</code></b>: "
                f"J = {self.J:.4f} (weighted {self.weighted_term:.4f} + travel penalty "
                f"{self.travel_penalty:.4f}; S0 = 1)</p>")
        cells = "".join(f"<th>{esc(c.label)}</th><th>S0</th>" for c in self.cases)
        rows = [f"<tr><th>output</th><th>unit</th>{cells}</tr>"]
        for n in (*self._shown(), "comfort_av"):
            vals = "".join(f"<td>{c.values[n]:.5g}</td><td>{c.baseline[n]:.5g}</td>"
                           for c in self.cases)
            rows.append(f"<tr><td>{esc(n)}</td><td>{esc(outputs.unit(n))}</td>{vals}</tr>")
        js = "".join(f"<td colspan='2'>{c.J:.4f}</td>" for c in self.cases)
        rows.append(f"<tr><td>J</td><td>-</td>{js}</tr>")
        table = "<table>" + "".join(rows) + "</table>"
        cons = "".join(f"<li>{esc(str(c.constraint))}: {'met' if c.met else 'NOT MET'} "
                       f"({c.value:.5g} {esc(c.unit)})</li>" for c in self.constraints)
        return head + table + (f"<ul>{cons}</ul>" if cons else "")


# ---------------------------------------------------------------------------------------
# evaluate


def _constraints(constraints: Sequence[Constraint] | None) -> tuple[Constraint, ...]:
    if constraints is None:
        return DEFAULT_CONSTRAINTS
    if isinstance(constraints, (str, bytes)) or not isinstance(constraints, Sequence):
        raise InputTypeError(f"constraints must be a sequence of Constraint, got "
                        f"{constraints!r}"[:200])
    for c in constraints:
        if not isinstance(c, Constraint):
            raise InputTypeError(f"constraints must hold Constraint objects, got {c!r}"[:200])
    return tuple(constraints)


def _status(problem: DesignProblem, ev: Evaluation,
            cons: Sequence[Constraint]) -> tuple[ConstraintStatus, ...]:
    """Each constraint's worst value over the problem's cases, its limit, met or not."""
    out = []
    for c in cons:
        value = problem.values_of(ev, c.output)[0][0]
        v = float(value.max() if c.op == "<=" else value.min())
        lim = float(problem.limit(c))
        met = v <= lim * (1 + MET_TOL) if c.op == "<=" else v >= lim * (1 - MET_TOL)
        out.append(ConstraintStatus(c, v, lim, bool(met)))
    return tuple(out)


def _events(problem: DesignProblem, ev: Evaluation) -> tuple[dict, dict]:
    """(design, S0) worst value of every event output over the events and the loads."""
    vals, base = {}, {}
    for name in problem.event_outputs:
        value, b = problem.values_of(ev, name)
        worst = np.min if outputs.REGISTRY[name].worst == "min" else np.max
        vals[name], base[name] = float(worst(value[0])), float(worst(b))
    return vals, base


def _cases(problem: DesignProblem, ev: Evaluation, names: tuple[str, ...]) -> tuple:
    out = []
    for k, ((ld, c), share) in enumerate(zip(problem.cases, problem.shares)):
        vals, base = {}, {}
        for n in names:
            v, b = problem.values_of(ev, n)
            vals[n], base[n] = float(v[0, k]), float(b[k])
        out.append(CaseResult(c, ld, float(share), MappingProxyType(vals),
                              MappingProxyType(base), float(ev.cases[0, k]),
                              comfort_verdict(vals)))
    return tuple(out)


def _refuse_unstable(problem: DesignProblem, ev: Evaluation, front: Strut, rear: Strut,
                     profile: bool) -> None:
    """UnstableDesignError naming the (first) case without a stationary response."""
    if math.isfinite(float(ev.J[0])):
        return
    k = int(np.flatnonzero(~np.all(np.isfinite(ev.values[0]), axis=1))[0])
    ld = problem.cases[k][0]
    where = f" on case {problem.case_label(k)}" if profile else ""
    raise UnstableDesignError(f"design {problem.network.expression!r}{where}: "
                              f"{diagnose(ld.vehicle, front, rear)}")


def evaluate(front: str | Layout | Strut, rear: Strut | None = None, *,
             vehicle: HalfCar | None = None, road: Road | str | None = None,
             speed: float | None = None, conditions: Sequence[Condition] | None = None,
             loads: Sequence[LoadCase] | None = None,
             weights: WeightsSpec = "eq24", travel: str = "off", point: float | None = None,
             independent: bool = False, constraints: Sequence[Constraint] | None = None,
             events: Sequence[EventCase] = (), aggregate: str = "mean",
             problem_factory: Callable[..., DesignProblem] = DesignProblem) -> Assessment:
    """Assess one design: exact RMS, road holding, comfort, J, statics, modes, constraints.

    Parameters
    ----------
    front : str, Layout or Strut
        A preset name (``"S1"``, any case; its Table 3 values on both axles) or the front
        strut.
    rear : Strut, optional
        The rear strut, with the same network as ``front`` (required with a Strut front,
        not allowed with a preset name).
    vehicle : HalfCar, optional
        The car of a single case (default Table 2's).
    road : Road or str, optional
        The road of a single case: a :class:`~lti.road.Road` or an ISO 8608 grade
        ``"A"``-``"H"`` (default ``"A"``).
    speed : float, optional
        The speed of a single case, m/s (default 10).
    conditions : sequence of Condition, optional
        An operating profile's roads and speeds, instead of ``road`` and ``speed``.
    loads : sequence of LoadCase, optional
        An operating profile's load cases, instead of ``vehicle``.
    weights : Weights, mapping of output -> weight, or "eq24" / "comfort"
        The objective (:func:`lti.fitness.weights_mapping`).
    travel : {"off", "penalty"}
        The travel condition of :mod:`lti.fitness`.
    point : float, optional
        Body point ``point`` m ahead of the CG whose Wk-weighted acceleration is added
        (and used for the comfort value).
    independent : bool
        Independent front and rear road inputs instead of the wheelbase delay.
    constraints : sequence of Constraint, optional
        Reported, not enforced; default :data:`lti.problem.DEFAULT_CONSTRAINTS` (static
        stiffness 10-100 kN/m per strut), ``()`` for none.
    events : sequence of EventCase
        Road events whose outputs are added (the worst over them).
    aggregate : {"mean", "max"}
        J over the cases: the share-weighted mean or the worst case.
    problem_factory : callable
        Builds the design problem from :class:`~lti.problem.DesignProblem`'s arguments:
        the class itself, or a subclass with another model of the struts (e.g. the fluid
        inerter's linearisation, :func:`nonlinear.fluid_assessment.evaluate_fluid`).

    Returns
    -------
    Assessment
        The RMS values, J and its terms, comfort, statics, modes and constraint status.

    Raises
    ------
    TypeError
        For an argument of the wrong kind (the message names it).
    ValueError
        For a bad value (the message names the parameter and the rule).
    UnstableDesignError
        If the design has no stationary response on some case; the message names the case
        (for a profile) and says why (:func:`lti.norm.diagnose`).

    Examples
    --------
    >>> from lti.assessment import evaluate
    >>> a = evaluate("S1", road="A", speed=10.0)
    >>> round(a.J, 4)
    0.9602
    >>> a.comfort.bands
    ('not uncomfortable',)
    """
    front_s, rear_s = resolve_design(front, rear)
    if not callable(problem_factory):
        raise InputTypeError(f"problem_factory must be a callable returning a DesignProblem, got "
                        f"{problem_factory!r}"[:200])
    cons = _constraints(constraints)
    # constraints=() in the problem: a static-stiffness constraint would become a bound
    # there and leave the constraints; here every one is reported, so each is an objective
    # (and so is every event output, with events)
    shown = (*case_outputs(point), *(c.output for c in cons),
             *(outputs.names(("event",), point) if events else ()))
    problem = problem_factory(
        front_s.network, vehicle=vehicle, road=road, speed=speed, conditions=conditions,
        loads=loads, weights=weights, travel=travel, aggregate=aggregate,
        independent=independent, point=point, constraints=(), events=events,
        objectives=tuple(dict.fromkeys(shown)))
    if not isinstance(problem, DesignProblem):
        raise InputTypeError(f"problem_factory must return a DesignProblem, got "
                        f"{type(problem).__name__}")
    outputs.check([c.output for c in cons], problem.point, what="constraint output")
    ev = problem.evaluate(np.concatenate([front_s.vector, rear_s.vector])[None])
    _refuse_unstable(problem, ev, front_s, rear_s,
                     profile=conditions is not None or loads is not None)
    event_values, event_baseline = _events(problem, ev)
    return Assessment(
        front=front_s, rear=rear_s, J=float(ev.J[0]), weighted_term=float(ev.terms[0, 0]),
        travel_penalty=float(ev.terms[0, 1]),
        cases=_cases(problem, ev, case_outputs(problem.point)),
        loads=tuple(LoadResult(ld, static_response(ld.vehicle, front_s, rear_s),
                               modes(ld.vehicle, front_s, rear_s)) for ld in problem.loads),
        constraints=_status(problem, ev, cons), events=problem.events,
        event_values=MappingProxyType(event_values),
        event_baseline=MappingProxyType(event_baseline), problem=problem, evaluation=ev)
