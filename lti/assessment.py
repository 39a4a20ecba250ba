"""The assessment of one design: what ``halfcar check`` reports, as one library call.

:func:`evaluate` takes a design (a :class:`~lti.suspension.Suspension`, or a preset name)
and where and how the car is used (a :class:`~lti.scenario.Scenario`: one road and speed,
or an operating profile of conditions and load cases), and returns one
:class:`Assessment`:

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
  events, by the one event computation, :func:`lti.transient.event_runs`).

The assessment renders itself (:class:`lti.rendering.Result`): ``str(a)`` is the text
``halfcar check`` prints, ``a.to_dict()`` its JSON object (frequencies in Hz there).

Everything is computed by one :class:`lti.problem.DesignProblem` (the object every search
tunes), so ``evaluate`` scores a design exactly as the searches do; the assessment is a
named view of its :class:`~lti.problem.Evaluation`.  All values are SI (rad/s for
frequencies in Python).

Examples
--------
>>> from lti.assessment import evaluate
>>> from lti.scenario import Scenario
>>> a = evaluate("S1", Scenario(road="A", speed=10.0))
>>> round(a.J, 4), a.comfort.bands
(0.9602, ('not uncomfortable',))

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

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from . import outputs
from .comfort import ComfortVerdict, comfort_verdict
from .errors import InputError, InputTypeError
from .fitness import FULL_WEIGHTS, OBJECTIVES, Objective, WeightsSpec, weights_mapping
from .modes import BODY_DOFS, BODY_MODE_SHARE, Modes, modes
from .network import Network, Strut
from .norm import UnstableDesignError, diagnose
from .problem import (
    EXACT,
    Constraint,
    DesignProblem,
    Evaluation,
    StationaryModel,
    default_constraints,
)
from .rendering import Result, input_words, inputs, strut_json, vehicle_lines
from .scenario import Condition, EventCase, LoadCase, Scenario
from .static import StaticResponse, static_json, static_lines, static_response
from .suspension import Suspension, as_suspension
from .tracks import track_width
from .vehicle import HalfCar

__all__ = ["evaluate", "Assessment", "CaseResult", "LoadResult", "ConstraintStatus",
           "RangeWarning", "ROAD_HOLDING", "case_outputs", "MET_TOL", "TIRE_LOAD_RATIO_MAX",
           "TRAVEL_SAG_FRACTION", "range_warnings_of", "SIMULATE_NOTE", "FULL_CAR_NOTE",
           "CASE_COLUMNS",
           "events_json", "event_lines", "FLIGHT", "baseline_key", "baseline_json",
           "baseline_lines",
           "range_warnings_json", "range_warning_lines", "profile_rows", "case_lines", "case_table"]

#: Road holding beside the RMS: the RMS dynamic over the static wheel load, and the
#: probability of lift-off under the Gaussian response (:mod:`lti.outputs`).
ROAD_HOLDING = (*outputs.per_axle("tire_load_ratio"), *outputs.per_axle("lift_off"))
#: Relative margin within which a constraint's value still counts as meeting its limit
#: (rounding of the limit's own computation, e.g. S0's value).
MET_TOL = 1e-12
#: Largest tyre-load ratio (RMS dynamic over static wheel load) the linear model stands for:
#: the wheel leaves the road at a three-sigma load, lift-off probability Phi(-3) = 1.35e-3.
TIRE_LOAD_RATIO_MAX = 1 / 3
#: Largest RMS travel the linear model stands for, as a fraction of the static sag: the
#: strut extends past its sag (the spring's free length) at three sigma.
TRAVEL_SAG_FRACTION = 1 / 3


def case_outputs(point: float | None = None, *, seat: bool = False,
                 strut: bool = False, car: str = "half") -> tuple[str, ...]:
    """The names of the outputs reported on every case of an assessment.

    They are the solved outputs (:func:`lti.outputs.solved_columns`), ``comfort_av``, road
    holding (:data:`ROAD_HOLDING`), and the larger travel and tyre load of the two axles;
    with a seat, the SEAT value (``seat_value``) too.

    Parameters
    ----------
    point : float, optional
        A body point this far ahead of the CG, m, whose ISO 2631-1 weighted acceleration
        is added (``None``: none).
    seat : bool, default False
        Whether the car has a seat (on every load): its outputs are added.
    strut : bool, default False
        Whether a strut is installed off the wheel (a motion ratio or a top mount,
        :func:`installed`): ``strut_travel_front``/``_rear`` are added beside the travel.
    car : {"half", "quarter"}, default "half"
        The vehicle model: a quarter car's are its raw and weighted outputs, its road
        holding, and ``strut_travel`` (no axle aggregates, no ``comfort_av``).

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
    if car == "full":
        return tuple(dict.fromkeys((*outputs.solved_columns(car=car), "comfort_av",
                                    *road_holding(car), "travel_max", "tire_load_max",
                                    *outputs.per_axle("strut_travel", car) * strut)))
    if car != "half":
        return tuple(dict.fromkeys((*outputs.solved_columns(seat=seat, car=car),
                                    *road_holding(car), *_seat_value(seat),
                                    *outputs.per_axle("strut_travel", car) * strut)))
    return tuple(dict.fromkeys((*outputs.solved_columns(point, seat=seat), "comfort_av",
                                *ROAD_HOLDING, "travel_max", "tire_load_max",
                                *_seat_value(seat), *STRUT_TRAVEL * strut)))


def road_holding(car: str = "half") -> tuple[str, ...]:
    """Each axle's tyre-load ratio, then each axle's lift-off probability: :data:`ROAD_HOLDING`
    on the half car, ``tire_load_ratio`` and ``lift_off`` on a quarter car."""
    return (*outputs.per_axle("tire_load_ratio", car), *outputs.per_axle("lift_off", car))


#: The strut's own travel, shown beside the wheel's when a strut is installed off the wheel.
STRUT_TRAVEL = ("strut_travel_front", "strut_travel_rear")


def installed(scenario) -> bool:
    """Whether any load's strut moves otherwise than its wheel (a motion ratio or a top
    mount): then the strut's travel differs from the wheel's and is shown."""
    return any(ld.vehicle.struts_off_the_wheel for ld in scenario.loads)


def _seat_value(seat: bool) -> tuple[str, ...]:
    """``("seat_value",)`` for a car with a seat, else ``()``."""
    return ("seat_value",) if seat else ()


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
        The baseline's values on the same case (S0's Table 3 design by default).
    J : float
        The case's objective (weighted term plus travel penalty), normalised by the
        baseline on this case (baseline = 1).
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
        The limit, SI (the baseline's own worst value for a limit of ``"S0"``).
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
    values, car = dict(values), vehicle.kind
    missing = [n for n in road_holding(car) if n not in values]
    if missing:
        tl = outputs.per_axle("tire_load", car)
        got = outputs.derive(np.array([[values[n] for n in tl]]), tl, missing,
                             outputs.Context(vehicle))[0]
        values.update(zip(missing, got.tolist()))
    out = []
    struts = getattr(vehicle, "corners", vehicle.axles)
    if car == "full":  # each corner's sag is its axle's (left equals right)
        sag = [sag[i] for i in vehicle.corner_axles]  # type: ignore[attr-defined]
    for i, (ax, sfx) in enumerate(zip(struts, outputs.AXLE_SUFFIXES[car])):
        who = ax if car != "quarter" else "the"  # a quarter car's one strut: "the tyre-load ..."
        ratio, lift = values[f"tire_load_ratio{sfx}"], values[f"lift_off{sfx}"]
        if ratio > TIRE_LOAD_RATIO_MAX:
            out.append(RangeWarning(
                case, ax, f"tire_load_ratio{sfx}", float(ratio), TIRE_LOAD_RATIO_MAX,
                f"{who} tyre-load ratio {ratio:.3g} (lift-off probability {lift:.3g}){where} is "
                f"beyond the linear model's range (ratio <= 1/3, lift-off probability <= "
                f"0.00135): the model's tyre pulls the wheel down where a real one would "
                f"leave the road, so its figures here are not physical"))
        travel, limit = values[f"travel{sfx}"], TRAVEL_SAG_FRACTION * float(sag[i])
        if travel > limit:
            out.append(RangeWarning(
                case, ax, f"travel{sfx}", float(travel), limit,
                f"{who} RMS travel {travel:.3g} m{where} is beyond the linear model's range "
                f"(RMS <= sag/3 = {limit:.3g} m; past its sag of {float(sag[i]):.3g} m the "
                f"strut would extend beyond its spring's free length, and the model has no "
                f"stops), so its figures here are not physical"))
    return out


def _range_warnings(case: CaseResult, static: StaticResponse, many: bool) -> list:
    """The range warnings of one case (module docstring)."""
    return range_warnings_of(case.load.vehicle, case.values, static.sag, case.label,
                             f" on {case.label}" if many else "")




# ---------------------------------------------------------------------------------------
# rendering: the pieces of ``halfcar check``'s text and JSON (also used by other commands)

#: Where to go when the linear model is out of its range (after the range warnings).
SIMULATE_NOTE = ("halfcar simulate integrates the design's nonlinear (fluid) inerters on this "
                 "road, with the same two-sided tyre and no stops; halfcar event, with fluid "
                 "inerters, simulates a wheel leaving the road and the bump stops over a discrete "
                 "obstacle")
#: The note of a full car: the same since its simulator takes both (kept for scripts).
FULL_CAR_NOTE = SIMULATE_NOTE
#: Outputs shown per case of a profile (besides J); the JSON holds all of check's.
CASE_COLUMNS = ("body_acc", "pitch_acc", "travel_max", "tire_load_max", "comfort_av")
#: A quarter car's: its raw and weighted outputs.
QUARTER_CASE_COLUMNS = outputs.solved_columns(car="quarter")
#: A full car's: its raw outputs (the weighted ones make the table too wide).
FULL_CASE_COLUMNS = outputs.raw_columns(car="full")


def _modes_json(modes: Modes) -> list[dict]:
    """Each mode's kind, damping ratio and kinetic-energy shares, with its frequency (Hz in
    the JSON) when it oscillates or its time constant (s) when it is real (a relaxation;
    ``null`` for a zero eigenvalue, which never decays)."""
    out = []
    for i, kind in enumerate(modes.kind):
        when = ({"frequency": float(modes.omega[i]) / (2 * math.pi)} if modes.oscillatory[i]
                else {"time_constant": float(modes.time_constant[i])})
        out.append({**when, "damping_ratio": float(modes.zeta[i]), "kind": kind,
                    "shares": dict(zip(modes.labels, modes.shares[i].tolist()))})
    return out


def _body_modes_json(modes: Modes) -> dict:
    """``{"bounce": {...}, "pitch": {...}, "least_damped": {...}}`` (:mod:`lti.modes`).

    ``bounce`` and ``pitch``: the body mode's frequency (Hz), damping ratio, share of its
    kinetic energy in that motion, index into ``modes`` and its label there (``kind``), as
    the outputs ``bounce_frequency`` ... define them; ``mode`` and ``kind`` null, frequency
    0 and damping ratio 1 when the body's motion does not oscillate.  ``least_damped``: the
    least damped body mode, whose damping ratio is the output ``body_damping_ratio``, with
    its ``shares`` of bounce and pitch, ``mode``, ``kind`` and the indices of the modes it
    was chosen from (``candidates``); ``mode`` null, frequency 0 and damping ratio 1 when no
    mode involves the body.
    """
    out = {}
    labels, dofs = modes.labels, modes.dofs
    for dof in dofs:
        j = modes.body_mode(dof)
        out[dof] = ({"frequency": 0.0, "damping_ratio": 1.0, "share": 0.0, "mode": None,
                     "kind": None}
                    if j is None else
                    {"frequency": float(modes.omega[j]) / (2 * math.pi),
                     "damping_ratio": float(modes.zeta[j]),
                     "share": float(modes.shares[j, labels.index(dof)]), "mode": j,
                     "kind": modes.kind[j]})
    j = modes.least_damped_body_mode()
    cands = [int(i) for i in modes.body_involved()]
    out["least_damped"] = (
        {"frequency": 0.0, "damping_ratio": 1.0, "shares": dict.fromkeys(dofs, 0.0),
         "mode": None, "kind": None, "candidates": cands}
        if j is None else
        {"frequency": float(modes.omega[j]) / (2 * math.pi),
         "damping_ratio": float(modes.zeta[j]),
         "shares": {d: float(modes.shares[j, labels.index(d)]) for d in dofs},
         "mode": j, "kind": modes.kind[j], "candidates": cands})
    return out


def _zeta_text(zeta: float) -> str:
    """A damping ratio to two significant digits (0.015, not 0.01)."""
    return f"{zeta:.2g}" if abs(zeta) < 0.1 else f"{zeta:.2f}"


def _mode_text(m: dict, body: bool, dofs: tuple = BODY_DOFS) -> str:
    if "frequency" in m:
        shares = ", ".join(f"{d} {100 * m['shares'][d]:.0f} %" for d in dofs)
        mark = f" (body: {shares})" if body else ""
        return f"{m['kind']} {m['frequency']:.3g} Hz, zeta {_zeta_text(m['damping_ratio'])}{mark}"
    tau = m["time_constant"]
    if not math.isfinite(tau):
        return f"{m['kind']} drift (a zero eigenvalue: no static stiffness holds it)"
    grows = " growing" if m["damping_ratio"] < 0 else ""
    return f"{m['kind']}{grows} relaxation, time constant {tau:.3g} s"


def _modes_line(modes: Modes, prefix: str = "modes") -> str:
    """One line: each mode's kind with its frequency (Hz) and damping ratio, or, for a real
    mode, its time constant (s); a mode that involves the body (a candidate of the least
    damped body mode, :mod:`lti.modes`) with the body's shares of its kinetic energy."""
    body = {int(i) for i in modes.body_involved()}
    return f"{prefix}: " + "; ".join(_mode_text(m, i in body, modes.dofs)
                                     for i, m in enumerate(_modes_json(modes)))


#: Who holds a mode's kinetic energy, by its label (to say why a body mode is labelled so).
_HOLDER = {"bounce": "bounce holds", "pitch": "pitch holds", "internal": "the inerters hold",
           "wheel_front": "the front wheel holds", "wheel_rear": "the rear wheel holds",
           "wheel": "the wheel holds", "seat": "the seat holds"}


def _why(modes: Modes, j: int, kind: str) -> str:
    """``; labelled internal above: the inerters hold 55 %``."""
    return (f"; labelled {kind} above: {_HOLDER[kind]} "
            f"{100 * modes.shares[j, modes.labels.index(kind)]:.0f} %")


def _body_mode_text(modes: Modes, m: dict, dofs: tuple) -> str:
    """``bounce 0.587 Hz, zeta 0.015 (bounce 28 %; labelled internal above: ...)``; for a
    mode that is both body modes, ``bounce and pitch are one mode, ...``."""
    shares = ", ".join(f"{d} {100 * modes.shares[m['mode'], modes.labels.index(d)]:.0f} %"
                       for d in dofs)
    kind = m["kind"]
    why = "" if kind in dofs and len(dofs) == 1 else _why(modes, m["mode"], kind)
    head = dofs[0] if len(dofs) == 1 else " and ".join(dofs) + " are one mode,"
    return (f"{head} {m['frequency']:.3g} Hz, zeta {_zeta_text(m['damping_ratio'])} "
            f"({shares}{why})")


def _least_damped_text(modes: Modes, body: dict) -> str:
    """``least damped body mode: 0.552 Hz, zeta 0.043 (bounce 22 %, pitch 15 %; labelled
    internal above: ...)``, or ``..., the bounce mode`` when it is one of those."""
    m = body["least_damped"]
    if m["mode"] is None:
        return "no mode involves the body (overdamped: body_damping_ratio taken as 1)"
    same = [d for d in modes.dofs if body[d]["mode"] == m["mode"]]
    head = (f"least damped body mode: {m['frequency']:.3g} Hz, zeta "
            f"{_zeta_text(m['damping_ratio'])}")
    if same:
        return f"{head}, the {' and the '.join(same)} mode"
    shares = ", ".join(f"{d} {100 * m['shares'][d]:.0f} %" for d in modes.dofs)
    why = "" if m["kind"] in modes.dofs else _why(modes, m["mode"], m["kind"])
    return f"{head} ({shares}{why})"


def _body_modes_line(modes: Modes, prefix: str = "body modes") -> str:
    """One line: the body's bounce and pitch modes (the outputs ``bounce_frequency`` ...),
    each with its share of the kinetic energy in that motion and, when the ``modes:`` line
    labels it otherwise, why (a mode that is both is said to be one); then the least damped
    body mode (the output ``body_damping_ratio``)."""
    body = _body_modes_json(modes)
    parts, done = [], set()
    for dof in modes.dofs:  # bounce and pitch; a quarter car's body only bounces
        m = body[dof]
        if m["mode"] is None:
            parts.append(f"{dof} does not oscillate (overdamped: damping ratio taken as 1)")
        elif m["mode"] not in done:
            done.add(m["mode"])
            dofs = tuple(d for d in modes.dofs if body[d]["mode"] == m["mode"])
            parts.append(_body_mode_text(modes, m, dofs))
    parts.append(_least_damped_text(modes, body))
    half = modes.dofs == BODY_DOFS
    which, ride = (" (pitch)", "frequencies leave") if half else ("", "frequency leaves")
    return (f"{prefix}: " + "; ".join(parts) + f"; the bounce{which} mode is the one with the "
            f"largest bounce{which} share of the kinetic energy, the least damped body mode "
            f"(body_damping_ratio) the least damped of those with at least "
            f"{100 * BODY_MODE_SHARE:.0f} % in {' or '.join(modes.dofs)}; the springs-only "
            f"ride {ride} the inerters out")


def _constraints_json(a: Assessment) -> list[dict]:
    """Each constraint's status: its text, the design's worst value, the limit (SI)."""
    return [{"constraint": str(c.constraint), "value": c.value, "limit": c.limit,
             "unit": c.unit, "met": c.met} for c in a.constraints]


def _constraint_lines(a: Assessment, where: str = "") -> list[str]:
    """One line per constraint: met or NOT MET, with the design's (worst) value."""
    out = []
    name = a.problem.baseline_name
    for c in a.constraints:
        unit = "" if c.unit == "-" else f" {c.unit}"
        # a limit of "S0" is the baseline's own value: say which, and what it is
        who = "the baseline" if name == "baseline" else name
        own = (f", the limit {c.limit:.5g}{unit} is {who}'s own" if c.constraint.value == "S0"
               else "")
        out.append(f"constraint {c.constraint}: {'met' if c.met else 'NOT MET'} (the design "
                   f"has {c.value:.5g}{unit}{where}{own})")
    return out


def baseline_key(problem: DesignProblem) -> str:
    """The key of the baseline's values beside a design's in JSON (``"S0"`` or ``"baseline"``).

    ``"S0"`` for the paper's S0 (as before), ``"baseline"`` for another baseline.

    Parameters
    ----------
    problem : DesignProblem
        The problem, for its baseline.

    Returns
    -------
    str
    """
    return "S0" if problem.baseline_name == "S0" else "baseline"


def baseline_json(problem: DesignProblem, breaks: Sequence[str] = ()) -> dict:
    """``{"baseline": {"name", "design", "breaks"}}``, or ``{}`` for S0 that breaks nothing.

    Parameters
    ----------
    problem : DesignProblem
        The problem, for its baseline (:attr:`~lti.problem.DesignProblem.baseline_design`).
    breaks : sequence of str
        The constraints the baseline breaks (:meth:`~lti.problem.DesignProblem.baseline_breaks`).

    Returns
    -------
    dict
        ``name`` (:attr:`~lti.problem.DesignProblem.baseline_name`), ``design``
        (:meth:`lti.suspension.Suspension.to_dict`, SI) and ``breaks`` (text); empty for
        the default S0 when it meets every constraint (the output as before).
    """
    if problem.baseline_name == "S0" and not breaks:
        return {}
    design = strut_json(problem.baseline_design.to_dict(), problem.scenario.car)
    return {"baseline": {"name": problem.baseline_name, "design": design,
                         "breaks": list(breaks)}}


def baseline_lines(problem: DesignProblem, breaks: Sequence[str] = ()) -> list[str]:
    """The text lines of the baseline: what it is (unless S0), the constraints it breaks.

    Parameters
    ----------
    problem : DesignProblem
        The problem, for its baseline.
    breaks : sequence of str
        The constraints the baseline breaks (:meth:`~lti.problem.DesignProblem.baseline_breaks`).

    Returns
    -------
    list of str
        Empty for the default S0 when it meets every constraint.
    """
    name, base = problem.baseline_name, problem.baseline_design
    out = []
    # a preset is named; any other design is "the baseline" (never "baseline baseline")
    named = "" if name == "baseline" else f" {name}"
    if name != "S0":
        rear = f", rear {base.rear.as_dict()}" if problem.scenario.car != "quarter" else ""
        out.append(f"baseline{named}: network {base.front_network.expression}, front "
                   f"{base.front.as_dict()}{rear}"
                   if not base.is_preset() else f"baseline{named} (Table 3 values)")
    if breaks:
        out.append(f"warning: the baseline{named} breaks the constraints the designs are "
                   f"held to: {'; '.join(breaks)}; J and the changes are relative to it "
                   "all the same")
    return out


def events_json(a: Assessment) -> dict:
    """The road events and their outputs, design beside the baseline, as check's JSON holds them.

    Parameters
    ----------
    a : Assessment
        The assessment.

    Returns
    -------
    dict
        ``{"events": {"events": [...], "values": {output: {"design", "S0"}}}}`` (SI), or
        ``{}`` without road events; the baseline's key is ``"baseline"`` for a baseline
        other than S0 (:func:`baseline_key`).
    """
    if not a.events:
        return {}
    key = baseline_key(a.problem)
    return {"events": {"events": [e.as_dict() for e in a.events],
                       "values": {k: {"design": v, key: a.event_baseline[k]}
                                  for k, v in a.event_values.items()}}}


#: What simulates a wheel that leaves the road, in the event table's note.
FLIGHT = "halfcar event with fluid inerters simulates the flight"
#: The note's last words for a car the flight's simulator does not take.
NO_FLIGHT = ("the flight's simulator is the half and the full car's without a seat: none for "
             "this car yet")


def flight_words(scenario, flight: str = FLIGHT) -> str:
    """``flight`` (what simulates a wheel leaving the road), or :data:`NO_FLIGHT` for a car
    the event simulator does not take (a quarter car, a seat)."""
    from .event_metrics import flight_simulated  # lazy: rendering events only

    return flight if flight_simulated(scenario) else NO_FLIGHT


def event_lines(events: Mapping | None, flight: str = FLIGHT) -> list[str]:
    """The event outputs of a design beside the baseline's, as check and optimize print them.

    Parameters
    ----------
    events : mapping or None
        ``{"events": [...], "values": {output: {"design", "S0"}}}`` (:func:`events_json`'s
        ``"events"``; ``"baseline"`` in place of ``"S0"`` for another baseline); None or
        empty for no road events.
    flight : str, default FLIGHT
        What simulates a wheel leaving the road (the note's last words).

    Returns
    -------
    list of str
        Empty without road events.
    """
    if not events:
        return []
    vals = events["values"]
    sides = sorted({e["side"] for e in events["events"] if "side" in e})
    out = [f"road events ({len(events['events'])}"
           + "".join(f", under the {sd} wheels" for sd in sides)
           + "; the worst over them; each over its measurement period, as halfcar event: 0 to "
           + ", ".join(f"{e['duration']:.4g} s" for e in events["events"]) + "):"]
    for name in (n for n in outputs.REGISTRY if n in vals):  # those of the run, in order
        key = "S0" if "S0" in vals[name] else "baseline"
        v, b = vals[name]["design"], vals[name][key]
        if name == "event_settling_time" and not math.isfinite(v):
            out.append(f"  {name:<28}{'s':<9}{'not settled in the window':>24} ({key} "
                       f"{b:.5g} s)")
            continue
        change = f" {100 * (v / b - 1):>8.1f}%" if b and math.isfinite(b * v) else ""
        out.append(f"  {name:<28}{outputs.unit(name):<9}{v:>12.5g}{b:>12.5g}{change}")
    unload = [n for car in outputs.AXLE_SUFFIXES for n in outputs.per_axle("event_unload_ratio",
                                                                          car)]
    if max(vals.get(n, {"design": 0})["design"] for n in unload) > 1:
        out.append("  a wheel leaves the road (unload ratio above 1): past that instant the "
                   f"linear model's numbers are not physical ({flight})")
    return out


def range_warnings_json(a: Assessment) -> list[dict]:
    """Each case and axle where the linear model is out of its range, as check's JSON holds them.

    Parameters
    ----------
    a : Assessment
        The assessment (:attr:`Assessment.range_warnings`).

    Returns
    -------
    list of dict
        ``case``, ``axle``, ``output``, ``value``, ``limit`` (SI) and ``message``.
    """
    return [{"case": w.case, "axle": w.axle, "output": w.output, "value": w.value,
             "limit": w.limit, "message": w.message} for w in a.range_warnings]


def range_warning_lines(a: Assessment) -> list[str]:
    """One ``warning:`` line per case and axle out of the linear model's range, then a note.

    The note is :data:`SIMULATE_NOTE` (where to go instead).

    Parameters
    ----------
    a : Assessment
        The assessment.

    Returns
    -------
    list of str
        Empty when the model holds everywhere.
    """
    out = [f"warning: {w.message}" for w in a.range_warnings]
    return out + [f"  {SIMULATE_NOTE}"] if out else []


def profile_rows(a: Assessment) -> list[dict]:
    """One row per case (condition x load) of an assessment, as check's JSON holds them.

    Parameters
    ----------
    a : Assessment
        The assessment.

    Returns
    -------
    list of dict
        The road (grade, or G_q(n0) in m^3), speed (m/s), normalised share, condition and
        load labels, every output of the case (SI) and the case's J (S0 = 1 on the case).
    """
    return [{"road": c.condition.road.name or c.condition.road.gq0, "speed": c.condition.speed,
             "share": c.share, "condition": c.condition.label,
             "load": c.load.name or "vehicle", **c.values, "J": c.J} for c in a.cases]


def case_lines(a: Assessment) -> list[str]:
    """The table of a profile's cases: condition, load, share, J and :data:`CASE_COLUMNS`.

    Parameters
    ----------
    a : Assessment
        The assessment.

    Returns
    -------
    list of str
        The heading, then one line per case (:func:`case_table`).
    """
    return case_table(profile_rows(a), a.scenario.car)


def case_table(rows: Sequence[Mapping], car: str = "half") -> list[str]:
    """The table of cases that ``check`` and ``sweep`` print for a profile.

    Parameters
    ----------
    rows : sequence of mapping
        One per case, with ``condition``, ``load``, ``share``, ``J`` and the outputs of
        :data:`CASE_COLUMNS` (SI), as :func:`profile_rows` gives them.
    car : {"half", "quarter"}, default "half"
        The vehicle model: a quarter car's columns are :data:`QUARTER_CASE_COLUMNS`.

    Returns
    -------
    list of str
        The heading, then one line per case.
    """
    columns = {"half": CASE_COLUMNS, "full": FULL_CASE_COLUMNS}.get(car, QUARTER_CASE_COLUMNS)
    head = ["condition", "load", "share", "J", *columns]
    out = ["  ".join(f"{h:>13}" for h in head)]
    for r in rows:
        out.append("  ".join([f"{r['condition']:>13}", f"{r['load']:>13}",
                              f"{r['share']:>13.4g}", f"{r['J']:>13.4f}"]
                             + [f"{r[n]:>13.5g}" for n in columns]))
    return out


# ---------------------------------------------------------------------------------------
# the assessment


@dataclass(frozen=True, repr=False, eq=False)
class Assessment(Result):
    """The assessment of one design (:func:`evaluate`).

    ``str(a)`` is what ``halfcar check`` prints, ``a.to_dict()`` its JSON object
    (the same for one case and for a profile of several); ``repr(a)`` is short.

    Attributes
    ----------
    suspension : Suspension
        The design as evaluated (one design).
    J : float
        The objective aggregated over the cases (share-weighted mean or worst case), each
        case normalised by the baseline on that case (baseline = 1; S0 by default).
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
        Every event output of the design and of the baseline: the worst over the events
        and the load cases (SI); empty without events.
    problem : DesignProblem
        The problem the design was evaluated on (scenario, objective, baseline).
    evaluation : Evaluation
        The problem's evaluation of the design (a batch of one), which the fields above
        name.
    """

    suspension: Suspension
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

    # -- reading ---------------------------------------------------------------------------
    @property
    def front(self) -> Strut:
        """The front strut of the design."""
        return self.suspension.front

    @property
    def rear(self) -> Strut:
        """The rear strut of the design."""
        return self.suspension.rear

    @property
    def network(self) -> Network:
        """The network of both struts."""
        return self.suspension.network

    @property
    def scenario(self) -> Scenario:
        """Where and how the car was used."""
        return self.problem.scenario

    @property
    def objective(self) -> Objective:
        """The objective J stands for."""
        return self.problem.objective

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
        """The baseline's outputs on the only case (:attr:`case`), SI."""
        return self.case.baseline

    @property
    def baseline_breaks(self) -> tuple[str, ...]:
        """The constraints asked for that the baseline breaks, as text (``()``: none).

        The baseline is held to the same constraints as the design
        (:meth:`lti.problem.DesignProblem.baseline_breaks`).
        """
        return self.problem.baseline_breaks(tuple(c.constraint for c in self.constraints),
                                            tol=MET_TOL)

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

    # -- the fluid inerters' parts (FluidAssessment) -----------------------------------------
    def _fluid_text(self) -> str | None:
        """The fluid spec as the command line gives it (None: ideal inerters)."""
        return None

    def _fluid_json(self) -> dict:
        return {}

    def _fluid_lines(self) -> list[str]:
        return []

    # -- rendering -------------------------------------------------------------------------
    def _head(self) -> list[str]:
        struts = ([f"front {self.front.as_dict()}", f"rear  {self.rear.as_dict()}"]
                  if self.scenario.car != "quarter" else [f"strut {self.front.as_dict()}"])
        struts += [f"anti-roll {ax} {s.network.expression!r} {s.as_dict()}"
                   for ax, s in self.suspension.anti_roll_struts().items()]
        if self.suspension.anti_roll:
            struts.append("(the anti-roll networks are the design's: the baseline rides on the "
                          "car without them)")
        return [f"layout {self.suspension.layout}  network {self.network.expression}",
                *struts, *vehicle_lines(self.scenario.loads)]

    def _inputs(self, **before) -> dict:
        p = self.problem
        return inputs("check", suspension=self.suspension, **before, weights=p.weights,
                      travel=p.travel, point=p.point, fluid=self._fluid_text())

    def to_dict(self) -> dict:
        """The JSON object of ``halfcar check``: every value SI (frequencies in Hz).

        Returns
        -------
        dict
            One case: every RMS output and road holding, ``J``, ``J_terms``, ``comfort``,
            ``static``, ``modes``, ``body_modes``, ``constraints``, ``warnings``, ``events``
            (with road events), ``fluid`` (with fluid inerters) and ``inputs``.  A profile:
            ``conditions`` (one row per case), ``aggregate``, ``loads`` (static, modes and
            body modes of each), ``constraints``, ``warnings``, ``events`` and ``inputs``.
        """
        scen = self.scenario
        tail = {"constraints": _constraints_json(self), "warnings": range_warnings_json(self),
                **events_json(self), **baseline_json(self.problem, self.baseline_breaks)}
        if not scen.single:
            cons = [str(c.constraint) for c in self.constraints]
            return {"conditions": profile_rows(self),
                    "aggregate": {"J": self.J, "method": scen.aggregate},
                    "loads": [{"load": ld.load.name or "vehicle",
                               "static": static_json(ld.static, ld.load.vehicle),
                               "modes": _modes_json(ld.modes),
                               "body_modes": _body_modes_json(ld.modes)} for ld in self.loads],
                    **tail, "inputs": {
                        **self._inputs(vehicle=scen.vehicle.as_dict(),
                                       independent=scen.independent),
                        "profile": {**self.problem.describe(), "constraints": cons}}}
        c, (ld,) = self.case, self.loads
        return {**{k: c.values[k] for k in self._shown(road_holding(scen.car))},
                "J": self.J, "J_terms": {"weighted": self.weighted_term,
                                         "travel_penalty": self.travel_penalty},
                "comfort": {"a_v": c.comfort.a_v, "bands": list(c.comfort.bands),
                            "factors": dict(c.comfort.factors)},
                "static": static_json(ld.static, ld.load.vehicle),
                "modes": _modes_json(ld.modes),
                "body_modes": _body_modes_json(ld.modes), **tail, **self._fluid_json(),
                "inputs": self._inputs(scenario=scen)}

    def __str__(self) -> str:
        return "\n".join(self._single_lines() if self.scenario.single else
                         self._profile_lines())

    def _shown(self, middle: tuple = ()) -> tuple[str, ...]:
        """The outputs of the single case's table (and JSON, with road holding ``middle``)."""
        scen = self.scenario
        return (*outputs.solved_columns(scen.point, seat=scen.seat, car=scen.car), *middle,
                *_seat_value(scen.seat),
                *outputs.per_axle("strut_travel", scen.car) * installed(scen))

    def _single_lines(self) -> list[str]:
        scen, c, (ld,) = self.scenario, self.case, self.loads
        r, base, v, road = c.values, c.baseline, ld.load.vehicle, c.condition.road
        name, half, full = self.problem.baseline_name, scen.car == "half", scen.car == "full"
        kt = (f"{v.front_tire_stiffness:g} / {v.rear_tire_stiffness:g}" if half or full else
              f"{v.tire_stiffness:g}")
        inputs = f"kt = {kt} N/m, {input_words(scen.car, scen.independent)}"
        if full:
            inputs += (f", two tracks of coherence {scen.coherence} (width "
                       f"{track_width(v):g} m)")  # type: ignore[arg-type]  # a FullCar
        lines = [*self._head(),
                 f"road {road.name} (G_q(n0) = {road.gq0:.3g} m^3, n1 = {road.n1} 1/m), speed "
                 f"{c.condition.speed:g} m/s, {inputs}",
                 *self._fluid_lines(),
                 ]
        shown = self._shown()
        w = max(16, *(len(k) + 1 for k in shown))  # 16 unless a longer name is shown
        lines += [f"{'output':<{w}}{'unit':<9}{'RMS':>12}{name:>12}{'change':>9}"]
        lines += [f"{k:<{w}}{outputs.unit(k):<9}{r[k]:>12.5g}{base[k]:>12.5g}"
                  + (f" {100 * (r[k] / base[k] - 1):>8.1f}%" if base[k] else "")
                  for k in shown]  # a zero baseline (roll on identical tracks): no change
        for ax, sfx in zip(getattr(v, "corners", v.axles), outputs.AXLE_SUFFIXES[scen.car]):
            lift = r[f"lift_off{sfx}"]
            lines.append(f"road holding{f' {ax:<5}' if half or full else ''}: RMS dynamic / static "
                         f"wheel load {r[f'tire_load_ratio{sfx}']:.4f} ({name} "
                         f"{base[f'tire_load_ratio{sfx}']:.4f}), lift-off probability "
                         + ("below 1e-12" if lift < 1e-12 else f"{lift:.3g}"))
        lines += [*range_warning_lines(self),
                  *static_lines(static_json(ld.static, ld.load.vehicle)),
                  _modes_line(ld.modes), _body_modes_line(ld.modes),
                  *event_lines(events_json(self).get("events"), flight_words(scen)),
                  *_constraint_lines(self), *baseline_lines(self.problem, self.baseline_breaks)]
        where = (f"point {scen.point:g} m ahead of the CG" if scen.point is not None
                 else f"the seat position ({v.seat_x:g}, {v.seat_y:g}) m"  # type: ignore
                 if full
                 else "the CG")
        verdict, J, pen = c.comfort, self.weighted_term, self.travel_penalty
        weights = dict(self.problem.weights)
        label = ("eq 24" if half and weights == weights_mapping("eq24") else
                 "equal weights on body_acc, travel, tire_load: the quarter car's default"
                 if weights == OBJECTIVES["quarter"] else
                 f"the full car's default: {FULL_WEIGHTS}" if weights == OBJECTIVES["full"] else
                 "weighted: " + ", ".join(f"{k} {v:g}" for k, v in weights.items()))
        axes = (f"(k_z = 1, k_ry = {verdict.factors['ry']:g} m/rad)" if half else
                f"(k_z = 1, k_ry = {verdict.factors['ry']:g}, k_rx = "
                f"{verdict.factors['rx']:g} m/rad)" if full else
                "(vertical, k_z = 1: a quarter car does not pitch)")
        return lines + [
            f"ISO 2631-1 comfort at {where if half or full else 'the body'}: "
            f"a_v = {verdict.a_v:.3g} "
            f"m/s^2 {axes}: {' / '.join(verdict.bands)}",
            f"J ({label}, normalised so {name} = 1): {J:.4f}"
            + (f"  + travel penalty {pen:.4f} = {J + pen:.4f}"
               if self.problem.travel == "penalty" else "")]

    def _profile_lines(self) -> list[str]:
        scen = self.scenario
        fluid = self._fluid_text() is not None
        raw = ", ".join(f"{c.share:g}" for c in scen.conditions)
        lraw = ", ".join(f"{ld.share:g}" for ld in scen.loads)
        lines = [*self._head(),
                 f"profile: {len(scen.conditions)} condition(s) x {len(scen.loads)} load(s); "
                 f"shares normalised to sum 1 (conditions given {raw}"
                 + (f"; loads given {lraw}" if len(scen.loads) > 1 else "")
                 + "; a case's share is the product); "
                 + ("linearised fluid inerters; " if fluid else "")
                 + f"J of each case normalised by {self.problem.baseline_name} on that case",
                 *case_lines(self), *range_warning_lines(self)]
        ideal = " (ideal inerters)" if fluid else ""
        for ld in self.loads:
            lines += [f"load {ld.load.name or 'vehicle'}:",
                      *static_lines(static_json(ld.static, ld.load.vehicle)),
                      _modes_line(ld.modes, f"modes{ideal}"),
                      _body_modes_line(ld.modes, f"body modes{ideal}")]
        label = "share-weighted mean" if scen.aggregate == "mean" else "worst case"
        return [*lines, *event_lines(events_json(self).get("events"), flight_words(scen)),
                *_constraint_lines(self, ", worst case"),
                *baseline_lines(self.problem, self.baseline_breaks),
                f"J ({label} over the cases, {self.problem.baseline_name} = 1 on each): "
                f"{self.J:.4f}"]


# ---------------------------------------------------------------------------------------
# evaluate


def _constraints(constraints: Sequence[Constraint] | None,
                 car: str = "half") -> tuple[Constraint, ...]:
    if constraints is None:
        return default_constraints(car)
    if isinstance(constraints, (str, bytes)) or not isinstance(constraints, Sequence):
        raise InputTypeError(f"constraints must be a sequence of Constraint, got "
                             f"{constraints!r}"[:200])
    for c in constraints:
        if not isinstance(c, Constraint):
            raise InputTypeError(f"constraints must hold Constraint objects, got {c!r}"[:200])
    return tuple(constraints)


def _status(ev: Evaluation, cons: Sequence[Constraint]) -> tuple[ConstraintStatus, ...]:
    """Each constraint's worst value over the problem's cases, its limit, met or not."""
    out = []
    for c in cons:
        value = ev.values_of(c.output)[0][0]
        v = float(value.max() if c.op == "<=" else value.min())
        lim = float(ev.problem.limit(c))
        met = v <= lim * (1 + MET_TOL) if c.op == "<=" else v >= lim * (1 - MET_TOL)
        out.append(ConstraintStatus(c, v, lim, bool(met)))
    return tuple(out)


def _events(ev: Evaluation) -> tuple[dict, dict]:
    """(design, S0) worst value of every event output over the events and the loads."""
    vals, base = {}, {}
    for name in ev.problem.event_outputs:
        value, b = ev.values_of(name)
        worst = np.min if outputs.REGISTRY[name].worst == "min" else np.max
        vals[name], base[name] = float(worst(value[0])), float(worst(b))
    return vals, base


def _cases(ev: Evaluation, names: tuple[str, ...]) -> tuple[CaseResult, ...]:
    problem, out = ev.problem, []
    for k, ((ld, c), share) in enumerate(zip(problem.cases, problem.shares)):
        vals, base = {}, {}
        for n in names:
            v, b = ev.values_of(n)
            vals[n], base[n] = float(v[0, k]), float(b[k])
        out.append(CaseResult(c, ld, float(share), MappingProxyType(vals),
                              MappingProxyType(base), float(ev.cases[0, k]),
                              comfort_verdict(vals)))
    return tuple(out)


def _refuse_unstable(ev: Evaluation, design: Suspension) -> None:
    """UnstableDesignError naming the (first) case without a stationary response."""
    if math.isfinite(float(ev.J[0])):
        return
    problem = ev.problem
    k = int(np.flatnonzero(~np.all(np.isfinite(ev.values[0]), axis=1))[0])
    ld = problem.cases[k][0]
    where = f" on case {problem.case_label(k)}" if not problem.scenario.single else ""
    raise UnstableDesignError(f"design {problem.network.expression!r}{where}: "
                              f"{diagnose(ld.vehicle, design.front, design.rear)}")


def evaluate(suspension: Suspension | str, scenario: Scenario | None = None, *,
             objective: Objective | WeightsSpec | None = None,
             constraints: Sequence[Constraint] | None = None,
             model: StationaryModel = EXACT,
             baseline: Suspension | str = "S0") -> Assessment:
    """Assess one design: exact RMS, road holding, comfort, J, statics, modes, constraints.

    Parameters
    ----------
    suspension : Suspension or str
        One design (:class:`~lti.suspension.Suspension`), or a preset name (``"S1"``, any
        case; its Table 3 values).
    scenario : Scenario, optional
        Where and how the car is used: conditions (roads, speeds), load cases, road
        events, the aggregate rule, the road input model and the body point (default
        ``Scenario()``: ISO 8608 grade A at 10 m/s on Table 2's car).
    objective : Objective, Weights, mapping or str, optional
        J's weights and travel condition (default eq 24, :class:`lti.fitness.Objective`).
    constraints : sequence of Constraint, optional
        Reported, not enforced; default :data:`lti.problem.DEFAULT_CONSTRAINTS` (static
        stiffness 10-100 kN/m per strut), ``()`` for none.
    model : StationaryModel, default EXACT
        How the stationary RMS is computed (:data:`lti.problem.EXACT`, or the fluid
        inerters' :class:`nonlinear.fluid_tuning.LinearisedFluid`; for their linearisation's
        details use :func:`nonlinear.fluid_assessment.evaluate_fluid`).
    baseline : Suspension or str, default "S0"
        The design J and the changes are relative to (one design of any network, or a
        preset name; :class:`lti.problem.DesignProblem`), held to the same constraints
        (:attr:`Assessment.baseline_breaks`).

    Returns
    -------
    Assessment
        The RMS values, J and its terms, comfort, statics, modes, constraint status and
        event outputs; ``str()`` is ``halfcar check``'s text, ``to_dict()`` its JSON.

    Raises
    ------
    TypeError
        For an argument of the wrong kind (the message names it).
    ValueError
        For a bad value (the message names the parameter and the rule), or a batch of
        designs.
    UnstableDesignError
        If the design has no stationary response on some case; the message names the case
        (for a profile) and says why (:func:`lti.norm.diagnose`).

    Examples
    --------
    >>> from lti.assessment import evaluate
    >>> from lti.scenario import Scenario
    >>> a = evaluate("S1", Scenario(road="A", speed=10.0))
    >>> round(a.J, 4), round(a.values["body_acc"], 5)
    (0.9602, 0.14463)
    >>> a.comfort.bands
    ('not uncomfortable',)
    """
    design = as_suspension(suspension)
    if not design.single:
        raise InputError(f"suspension must be one design, got a batch of {len(design)} (take "
                         "one with suspension[i])")
    scen = Scenario() if scenario is None else scenario
    if not isinstance(scen, Scenario):
        raise InputTypeError(f"scenario must be a Scenario, got {type(scen).__name__}")
    car = scen.car
    cons = _constraints(constraints, car)
    outputs.check([c.output for c in cons], scen.point, what="constraint output",
                  seat=scen.seat, car=car)
    # constraints=() in the problem: a static-stiffness constraint would become a bound
    # there and leave the constraints; here every one is reported, so each is an objective
    # (and so is every event output, with events)
    per_case = case_outputs(scen.point, seat=scen.seat, strut=installed(scen), car=car)
    shown = (*per_case, *(c.output for c in cons),
             *(outputs.names(("event",), scen.point, seat=scen.seat, car=car)
               if scen.events else ()))
    problem = DesignProblem(design.network, scen, objective=objective, constraints=(),
                            objectives=tuple(dict.fromkeys(shown)), model=model,
                            baseline=baseline)
    ev = problem.evaluate(design)
    _refuse_unstable(ev, design)
    event_values, event_baseline = _events(ev)
    return Assessment(
        suspension=design, J=float(ev.J[0]), weighted_term=float(ev.terms[0, 0]),
        travel_penalty=float(ev.terms[0, 1]),
        cases=_cases(ev, per_case),
        loads=tuple(LoadResult(ld, static_response(ld.vehicle, design),
                               modes(ld.vehicle, design)) for ld in scen.loads),
        constraints=_status(ev, cons), events=scen.events,
        event_values=MappingProxyType(event_values),
        event_baseline=MappingProxyType(event_baseline), problem=problem, evaluation=ev)
