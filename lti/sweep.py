"""One design over many roads and speeds, in one batched solve; or over an operating profile.

:func:`sweep` takes a :class:`~lti.suspension.Suspension` (one design) and a
:class:`~lti.scenario.Scenario`:

* a grid, :meth:`Scenario.grid(roads, speeds) <lti.scenario.Scenario.grid>`: every road at
  every speed.  The vehicle model does not depend on the road or the speed, so it is built
  once; only the road filter's pole ``2 pi n1 u``, its gain and the wheelbase delay
  ``(a + b)/u`` change from row to row, and :func:`lti.norm.output_variances` takes them
  per row: one batched Lyapunov solve for the whole grid;
* any other scenario (an operating profile, several load cases): one row per condition and
  load, with every output of :func:`lti.assessment.case_outputs` and the case's J
  (normalised by the baseline, S0 by default, on that case, eq (24)), one batched solve
  per load.

Rows beyond the linear model's range (an RMS travel above a third of the static sag, or a
tyre-load ratio above 1/3: :func:`lti.assessment.range_warnings_of`) are flagged.  The
result, :class:`SweepResult`, renders itself: ``to_dict()`` is the JSON of ``halfcar sweep``,
``str()`` its table, :meth:`SweepResult.to_csv` its CSV file.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import outputs as registry
from .assessment import (
    TIRE_LOAD_RATIO_MAX,
    TRAVEL_SAG_FRACTION,
    baseline_json,
    case_outputs,
    case_table,
    installed,
    range_warnings_of,
    road_holding,
)
from .comfort import append_weighted
from .errors import InputError, InputTypeError
from .norm import UnstableDesignError, design_arrays, diagnose, output_variances
from .rendering import Result, inputs, strut_json, vehicle_lines
from .road import Road
from .scenario import Scenario
from .static import static_response
from .suspension import Suspension, as_suspension
from .tracks import parity_of, track_variances, track_width

__all__ = ["sweep", "SweepResult", "grid_axes", "MARK"]

#: Marks a row of the text table whose figures are beyond the linear model's range.
MARK = "*"


def grid_axes(scenario: Scenario) -> tuple[tuple[Road, ...], tuple[float, ...]] | None:
    """The roads and speeds of a grid scenario (:meth:`lti.scenario.Scenario.grid`).

    Parameters
    ----------
    scenario : Scenario
        Any scenario.

    Returns
    -------
    (roads, speeds) or None
        The grid's axes (its conditions are every road at every speed, roads outer); None
        for a scenario that is not a grid.
    """
    return scenario.grid_axes()


def _road_label(road: Road):
    return road.name or road.gq0


@dataclass(frozen=True, repr=False)
class SweepResult(Result):
    """One design's outputs on every case of a scenario (:func:`sweep`).

    Attributes
    ----------
    suspension : Suspension
        The design.
    scenario : Scenario
        The cases: a grid (:meth:`lti.scenario.Scenario.grid`) or a profile.
    outputs : tuple of str
        The columns of :attr:`values` (:mod:`lti.outputs`).
    values : ndarray, shape (n_cases, len(outputs))
        SI values on every case, in the scenario's order (a grid: roads outer, speeds
        inner).
    beyond : tuple of tuple of str
        Per case, the outputs beyond the linear model's range (empty where it holds).
    warnings : tuple of RangeWarning
        Every case and axle out of the linear model's range.
    sag : ndarray, shape (n_loads, 2)
        The static sag of the front and rear strut under each load, m.
    J : ndarray or None, shape (n_cases,)
        A profile's J of each case, normalised by the baseline (S0 by default) on that
        case (None for a grid).
    aggregate_J : float or None
        A profile's J over the cases (the scenario's aggregate rule); None for a grid.
    profile : dict or None
        A profile's description (:meth:`lti.problem.DesignProblem.describe`).
    speed_unit : (str, float), default ("m/s", 1.0)
        The unit the text table gives the speeds in, and its size in m/s (the JSON stays
        in m/s).
    vehicle_lines : tuple of str, optional
        The text's lines naming the car(s); by default
        :meth:`lti.vehicle.HalfCar.describe` of each load case.
    advice : str, default ""
        A line the text adds after the range warnings (where to go beyond the linear
        model: the command line names its commands).
    baseline : dict, optional
        A profile's baseline other than S0 (:func:`lti.assessment.baseline_json`'s
        ``"baseline"``: ``name``, ``design``, ``breaks``); None for S0.
    """

    suspension: Suspension
    scenario: Scenario
    outputs: tuple
    values: np.ndarray
    beyond: tuple
    warnings: tuple
    sag: np.ndarray
    J: np.ndarray | None = None
    aggregate_J: float | None = None
    profile: dict | None = None
    speed_unit: tuple = ("m/s", 1.0)
    vehicle_lines: tuple | None = None
    advice: str = ""
    baseline: dict | None = None

    # -- reading ---------------------------------------------------------------------------
    @property
    def is_grid(self) -> bool:
        """Whether the cases are a grid of roads x speeds."""
        return grid_axes(self.scenario) is not None

    def __getitem__(self, name: str) -> np.ndarray:
        """One output's values on every case, shape (n_cases,)."""
        if name not in self.outputs:
            raise InputError(f"{name!r} is not an output of this sweep; outputs: "
                             f"{', '.join(self.outputs)}")
        return self.values[:, self.outputs.index(name)]

    def grid(self, name: str | None = None) -> np.ndarray:
        """The values on the grid of roads x speeds.

        Parameters
        ----------
        name : str, optional
            One output; every output when omitted.

        Returns
        -------
        ndarray, shape (n_roads, n_speeds) or (n_roads, n_speeds, len(outputs))
            SI values.

        Raises
        ------
        ValueError
            If the scenario is not a grid, or ``name`` is not an output of the sweep.
        """
        axes = grid_axes(self.scenario)
        if axes is None:
            raise InputError("this sweep's scenario is not a grid of roads and speeds "
                             "(Scenario.grid): read its cases with values or [name]")
        shape = (len(axes[0]), len(axes[1]))
        if name is None:
            return self.values.reshape(*shape, len(self.outputs))
        return self[name].reshape(shape)

    # -- rendering ---------------------------------------------------------------------------
    def _rows(self) -> list[dict]:
        if self.is_grid:
            return [{"speed": c.speed, "road": _road_label(c.road),
                     **dict(zip(self.outputs, v.tolist())), "beyond_range": list(b)}
                    for c, v, b in zip(self.scenario.conditions, self.values, self.beyond)]
        shares = self.scenario.shares
        assert self.J is not None  # not a grid: a profile's, with its J (_profile)
        return [{"road": _road_label(c.road), "speed": c.speed, "share": float(shares[k]),
                 "condition": c.label, "load": ld.name or "vehicle",
                 **dict(zip(self.outputs, self.values[k].tolist())), "J": float(self.J[k])}
                for k, (ld, c) in enumerate(self.scenario.cases)]

    def _inputs(self) -> dict:
        scen = self.scenario
        out = {**strut_json(inputs("sweep", suspension=self.suspension), scen.car),
               "vehicle": scen.vehicle.as_dict(), "independent": scen.independent,
               **({"coherence": str(scen.coherence)} if scen.coherence is not None else {})}
        axes = grid_axes(scen)
        if axes is None:
            return {**out, "profile": self.profile, "point": scen.point}
        n1 = sorted({r.n1 for r in axes[0]})
        return {**out, "roads": [_road_label(r) for r in axes[0]], "speeds": list(axes[1]),
                "n1": n1[0] if len(n1) == 1 else n1, "point": scen.point}

    def to_dict(self) -> dict:
        """The JSON of ``halfcar sweep``.

        Returns
        -------
        dict
            ``inputs`` (the design, the car, the grid's roads, speeds and n1, or the
            profile), ``rows`` (one per case: road, speed, every output, SI; a grid's rows
            list the outputs ``beyond_range``, a profile's give share, condition, load and
            J), a profile's ``aggregate`` (``J``, ``method``) and ``warnings`` (case, axle,
            output, value, limit, message); a profile's ``baseline`` when it is not S0.
        """
        out = {"inputs": self._inputs(), "rows": self._rows()}
        if not self.is_grid:
            out["aggregate"] = {"J": self.aggregate_J, "method": self.scenario.aggregate}
            if self.baseline is not None:
                out["baseline"] = self.baseline
        out["warnings"] = [{"case": w.case, "axle": w.axle, "output": w.output,
                            "value": w.value, "limit": w.limit, "message": w.message}
                           for w in self.warnings]
        return out

    def _vehicle_lines(self) -> list[str]:
        if self.vehicle_lines is not None:
            return list(self.vehicle_lines)
        return vehicle_lines(self.scenario.loads)

    def range_note(self) -> str:
        """One line on the grid's rows beyond the linear model's range, or ``""``.

        Returns
        -------
        str
            How many rows, and the rule (an RMS travel above sag/3, or a tyre-load ratio
            above :data:`lti.assessment.TIRE_LOAD_RATIO_MAX`).
        """
        bad = sum(1 for b in self.beyond if b)
        if not bad:
            return ""
        limits = " / ".join(f"{TRAVEL_SAG_FRACTION * x:.3g}" for x in self.sag[0])
        axles = " front / rear" if len(self.sag[0]) > 1 else ""  # a quarter car: one
        return (f"{bad} of {len(self.beyond)} rows (marked {MARK} in the table) are beyond "
                f"the linear model's range (an RMS travel above sag/3 = {limits} m{axles}, "
                f"or a tyre-load ratio above {TIRE_LOAD_RATIO_MAX:.3g}): their figures "
                "are not physical")

    def __str__(self) -> str:
        s = self.suspension
        head = f"layout {s.layout}  network {s.front_network.expression}; "
        if not self.is_grid:
            n = self.scenario.n_cases
            lines = [head + f"{n} case{'s' * (n != 1)} of the profile in one batched "
                     "solve per load", *self._vehicle_lines()]
            if self.baseline is not None:
                name = self.baseline["name"]
                named = "" if name == "baseline" else f" {name}"
                d = self.baseline["design"]
                rear = f", rear {d['rear']}" if "rear" in d else ""  # a quarter car: none
                lines.append(f"J of each case normalised by the baseline{named}"
                             f" ({d['network']}: front {d['front']}{rear})")
            lines += case_table(self._rows(), self.scenario.car)
            lines += [f"warning: {w.message}" for w in self.warnings]
            return "\n".join(lines + ([f"  {self.advice}"] if self.warnings and self.advice
                                       else []))
        unit, size = self.speed_unit
        n = len(self.beyond)
        tracks = ("" if self.scenario.coherence is None else
                  f"; two tracks of coherence {self.scenario.coherence}")
        lines = [head + f"{n} case{'s' * (n != 1)} in one batched solve{tracks}",
                 *self._vehicle_lines(),
                 "  ".join(f"{h:>13}" for h in ["road", f"speed ({unit})", *self.outputs])]
        for r in self._rows():
            lines.append("  ".join([f"{r['road']:>13}", f"{r['speed'] / size:>13.4g}"]
                                   + [f"{r[k]:>13.5g}" for k in self.outputs])
                         + (f" {MARK}" if r["beyond_range"] else ""))
        note = self.range_note()
        advice = [f"  {self.advice}"] if self.advice else []
        return "\n".join(lines + ([f"warning: {note}", *advice] if note else []))

    def to_csv(self) -> str:
        """The grid as CSV.

        ``# key: value`` lines of the inputs, then a header, a units row and one row per
        case (SI).

        Returns
        -------
        str
            The file's text (what ``halfcar sweep`` writes as CSV).

        Raises
        ------
        ValueError
            If the scenario is not a grid.
        """
        self.grid()  # a grid's table only
        buf = io.StringIO()
        for k, v in self._inputs().items():
            buf.write(f"# {k}: {v}\n")
        note = self.range_note()
        if note:
            buf.write(f"# warning: {note.replace(f'(marked {MARK} in the table) ', '')}\n")
        buf.write("road,speed," + ",".join(self.outputs) + "\n")
        buf.write("-,m/s," + ",".join(registry.unit(n) for n in self.outputs) + "\n")
        for r in self._rows():
            buf.write(f"{r['road']},{r['speed']:.10g},"
                      + ",".join(f"{r[n]:.10g}" for n in self.outputs) + "\n")
        return buf.getvalue()


def sweep(suspension: Suspension | str, scenario: Scenario, *,
          outputs: Sequence[str] | None = None,
          baseline: Suspension | str = "S0") -> SweepResult:
    """One design's outputs on every case of a scenario: a grid of roads x speeds or a profile.

    A grid (:meth:`lti.scenario.Scenario.grid`) is one batched Lyapunov solve: the vehicle
    model is built once and each (road, speed) row changes only the road filter and the
    wheelbase delay ``(a + b)/u`` (:func:`lti.norm.output_variances`).  Any other scenario
    gives one row per condition and load with its J (normalised by S0 on that case), one
    batched solve per load (:class:`lti.problem.DesignProblem`).

    Parameters
    ----------
    suspension : Suspension or str
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``, or a
        preset's name for its Table 3 values.
    scenario : Scenario
        The cases: ``Scenario.grid(["A", "B"], [10.0, 20.0])``, or a profile
        (:meth:`lti.scenario.Scenario.from_profile`).
    outputs : sequence of str, optional
        Registered outputs (:mod:`lti.outputs`) of a grid's rows, SI units (m/s^2,
        rad/s^2, m, N ...); by default the solved columns (the six of eq (24) and the
        ISO 2631-1 weighted ones, :func:`lti.outputs.solved_columns`).  A profile's rows
        hold :func:`lti.assessment.case_outputs` and these.
    baseline : Suspension or str, default "S0"
        The design a profile's J is normalised by (:class:`lti.problem.DesignProblem`);
        a grid has no J and does not read it.

    Returns
    -------
    SweepResult
        ``values`` (n_cases, n_outputs), ``grid(name)`` (n_roads, n_speeds) for a grid,
        the range warnings; ``to_dict()``, ``str()`` and ``to_csv()`` as the command line
        prints them.

    Raises
    ------
    TypeError
        If ``scenario`` is not a Scenario or ``suspension`` not a design.
    ValueError
        For a batch of designs, or an unknown output name.
    UnstableDesignError
        If the design has no stationary RMS (on some case); the message says why
        (:func:`lti.norm.diagnose`).

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration -- Road surface profiles -- Reporting of
       measured data.

    Examples
    --------
    >>> import numpy as np
    >>> from lti.scenario import Scenario
    >>> from lti.suspension import Suspension
    >>> from lti.sweep import sweep
    >>> r = sweep(Suspension("S1"), Scenario.grid(["A", "B"], [10.0, 20.0]),
    ...           outputs=["body_acc", "travel_front"])
    >>> r.values.shape
    (4, 2)
    >>> np.round(r.grid("body_acc"), 4)  # body acceleration RMS, m/s^2: grade B doubles A
    array([[0.1446, 0.2004],
           [0.2893, 0.4008]])
    """
    s = as_suspension(suspension)
    if not s.single:
        raise InputError(f"suspension must be one design, got a batch of {len(s)}")
    if not isinstance(scenario, Scenario):
        raise InputTypeError(f"scenario must be a Scenario (e.g. Scenario.grid(roads, "
                             f"speeds)), got {type(scenario).__name__}")
    if isinstance(outputs, (str, bytes)):
        raise InputTypeError(f"outputs must be a sequence of output names, got {outputs!r}")
    if grid_axes(scenario) is None:
        return _profile(s, scenario, tuple(outputs or ()), baseline)
    return _grid(s, scenario, outputs)


def _grid(s: Suspension, scenario: Scenario, names) -> SweepResult:
    """A grid's rows in one batched solve (module docstring)."""
    vehicle, point, conds = scenario.vehicle, scenario.point, scenario.conditions
    seat, car = vehicle.seat is not None, vehicle.kind
    names = tuple(registry.check(registry.solved_columns(point, seat=seat, car=car)
                                 if names is None else names, point, seat=seat, car=car))
    held = tuple(n for n in (*registry.per_axle("travel", car), *road_holding(car))
                 if n not in names)  # what the range warnings read
    cols = names + held
    (_, A, E, C, D), = design_arrays(vehicle, *s.arrays(), anti_roll=s.anti_roll)
    weighted = registry.needs_weighting(cols, point, seat=seat, car=car)
    if weighted:
        A, E, C, D = append_weighted(A, E, C, D, vehicle, point)
    rows = len(conds)
    roads, speeds = [c.road for c in conds], np.array([c.speed for c in conds])
    delays = np.array([vehicle.input_delay(c.road, c.speed) for c in conds])
    if car == "full":  # two tracks (lti.tracks): one design on every row
        var = track_variances(A, E, C, D, roads, speeds, delays, scenario.coherence,
                              track_width(vehicle),  # type: ignore[arg-type]  # a FullCar
                              independent=scenario.independent,
                              parity=parity_of(registry.solved_columns(point, weighted,
                                                                       seat=seat, car=car),
                                               vehicle))[0]  # type: ignore[arg-type]
    else:
        A, E, C, D = (np.repeat(x, rows, axis=0) for x in (A, E, C, D))
        var = output_variances(A, E, C, D, roads, speeds, delays,
                               independent=scenario.independent)
    r = registry.derive(np.sqrt(var), registry.solved_columns(point, weighted, seat=seat,
                                                              car=car), cols,
                        registry.Context(vehicle, point))
    if not np.all(np.isfinite(r)):
        raise UnstableDesignError(f"design {s.front_network.expression!r}: "
                                  f"{diagnose(vehicle, s.front, s.rear)}")
    sag = static_response(vehicle, s).sag
    found = [range_warnings_of(vehicle, dict(zip(cols, r[k].tolist())), sag,
                               f"{_road_label(c.road)}@{c.speed:g}",
                               f" on {_road_label(c.road)} at {c.speed:g} m/s")
             for k, c in enumerate(conds)]
    return SweepResult(s, scenario, names, r[:, :len(names)],
                       tuple(tuple(w.output for w in f) for f in found),
                       tuple(w for f in found for w in f), sag[None])


def _profile(s: Suspension, scenario: Scenario, extra: tuple,
             baseline: Suspension | str = "S0") -> SweepResult:
    """A profile's rows with their J: the design problem of the car's default objective (eq
    24 on the half car) on the scenario."""
    from .problem import DesignProblem  # lazy: a profile only

    names = tuple(dict.fromkeys((*case_outputs(scenario.point, seat=scenario.seat,
                                                strut=installed(scenario), car=scenario.car),
                                 *extra)))
    problem = DesignProblem(s.network, scenario, objective=None, constraints=(),
                            objectives=names, baseline=baseline)
    ev = problem.evaluate(s)
    if not np.isfinite(ev.J[0]):
        k = int(np.flatnonzero(~np.all(np.isfinite(ev.values[0]), axis=1))[0])
        raise UnstableDesignError(
            f"design {s.network.expression!r} on case {scenario.case_label(k)}: "
            f"{diagnose(scenario.cases[k][0].vehicle, s.front, s.rear)}")
    values = np.column_stack([ev.values_of(n)[0][0] for n in names])
    sags = np.array([static_response(ld.vehicle, s).sag for ld in scenario.loads])
    many, n_cond = scenario.n_cases > 1, len(scenario.conditions)
    warnings, beyond = [], []
    for k, (ld, c) in enumerate(scenario.cases):
        label = f"{c.label} / {ld.name or 'vehicle'}"
        found = range_warnings_of(ld.vehicle, dict(zip(names, values[k].tolist())),
                                  sags[k // n_cond], label, f" on {label}" if many else "")
        warnings += found
        beyond.append(tuple(w.output for w in found))
    return SweepResult(s, scenario, names, values, tuple(beyond), tuple(warnings), sags,
                       J=ev.cases[0].copy(), aggregate_J=float(ev.J[0]),
                       profile=problem.describe(),
                       baseline=baseline_json(problem).get("baseline"))
