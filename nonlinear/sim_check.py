r"""Checking a design by simulation: one design simulated with its fluid inerters
(:func:`simulate_design`, ``halfcar simulate``), beside its linearised prediction
(:func:`simulate_check`), and the fitness of simulated batch means.

The time simulator (:mod:`nonlinear.simulator`) is the reference for the linearised
designs of :mod:`nonlinear.fluid_tuning` and :mod:`nonlinear.device_geometry`.
:func:`fitness_from_batches` gives eq (24) (or a weighted objective) of a simulation with
its 95 % half-width by the delta method on the batch mean squares;
:func:`paired_fitness_difference` the difference of two designs simulated on the same
road (common random numbers), far tighter than either alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import t as student

from lti import outputs
from lti.fitness import Objective, WeightsSpec, as_objective, baseline_rms, fitness_terms
from lti.model import OUTPUTS
from lti.rendering import Result, input_words, inputs
from lti.scenario import Scenario
from lti.suspension import Suspension, as_suspension
from lti.vehicle import HalfCar

from .asymmetric_damper import Jacking, jacking
from .fluid_inerter import DEFAULT_VEPS, FluidParams
from .linearise import FluidFromB, LinearisationError, linearise
from .model import output_rows
from .simulator import Case, SimResult, default_dt, simulate

__all__ = ["SimCheck", "simulate_check", "fitness_from_batches", "paired_fitness_difference",
           "Simulation", "simulate_design", "shock_of", "STORE_EVERY", "sample_columns",
           "WEIGHTING_STEP_MAX"]


@dataclass(frozen=True)
class SimCheck:
    """A design simulated with its fluid inerters beside its linearised prediction.

    Attributes
    ----------
    rms, ci95 : ndarray, shape (6,)
        Simulated RMS and its 95 % half-width (SI, :data:`lti.model.OUTPUTS`).
    linearised : ndarray, shape (6,)
        The linearised prediction.
    J, J_ci95 : float or None
        Eq (24) (or the weighted objective) of the simulated RMS against S0's exact RMS,
        and its 95 % half-width (delta method on the batch means); None when the objective
        weighs outputs the simulator does not give (ISO 2631-1 weighted ones).
    duration : float
        Simulated time per seed, s.
    seeds : tuple
        The road seeds simulated (one independent road each).
    dt : float
        The simulator's time step, s.
    """

    rms: np.ndarray
    ci95: np.ndarray
    linearised: np.ndarray
    J: float | None
    J_ci95: float | None
    duration: float
    seeds: tuple
    dt: float


def _weight_vector(objective: Objective) -> np.ndarray | None:
    w = objective.mapping(None)
    if not set(w) <= set(OUTPUTS):
        return None
    return np.array([w.get(n, 0.0) for n in OUTPUTS]) / sum(w.values())


def fitness_from_batches(batch_ms: np.ndarray, baseline: np.ndarray,
                         wv: np.ndarray) -> tuple[float, float]:
    """Return the weighted fitness and its 95 % half-width from batch mean squares.

    ``J = sum_i w_i sqrt(m_i) / r0_i`` with ``m_i`` the mean of the batch mean squares;
    its standard error by the delta method on the per-batch values ``sum_i w_i bm_i /
    (2 sqrt(m_i) r0_i)``, the half-width from Student's t with ``B - 1`` degrees of
    freedom.

    Parameters
    ----------
    batch_ms : ndarray, shape (B, 6)
        Mean square of every output per batch (the simulator's ``batch_ms`` of one
        case; :data:`lti.model.OUTPUTS`, SI units squared); B >= 2.
    baseline : ndarray, shape (6,)
        S0's exact RMS ``r0`` (:func:`lti.fitness.baseline_rms`).
    wv : ndarray, shape (6,)
        Weight of each output (normalised to sum 1 for eq 24).

    Returns
    -------
    J : float
        The fitness (dimensionless; S0 = 1).
    half_width : float
        Its 95 % confidence half-width.
    """
    m = batch_ms.mean(axis=0)
    J = float(np.sum(wv * np.sqrt(m) / baseline))
    z = batch_ms @ (wv / (2 * np.sqrt(m) * baseline))
    B = batch_ms.shape[0]
    return J, float(student.ppf(0.975, B - 1) * z.std(ddof=1) / math.sqrt(B))


def paired_fitness_difference(bm_a: np.ndarray, bm_b: np.ndarray, baseline: np.ndarray,
                              wv: np.ndarray) -> tuple[float, float]:
    """Return the fitness difference of two designs simulated on the same road, with its CI.

    Delta method as in :func:`fitness_from_batches`, on the per-batch difference of the
    delta-method (first-order) J (common random numbers make it far tighter than either
    J alone).

    Parameters
    ----------
    bm_a, bm_b : ndarray, shape (B, 6)
        Batch mean squares of designs a and b, batch by batch on the same road.
    baseline : ndarray, shape (6,)
        S0's exact RMS.
    wv : ndarray, shape (6,)
        Weight of each output.

    Returns
    -------
    difference : float
        ``J_a - J_b``.
    half_width : float
        Its 95 % confidence half-width.
    """
    Ja, _ = fitness_from_batches(bm_a, baseline, wv)
    Jb, _ = fitness_from_batches(bm_b, baseline, wv)
    za = bm_a @ (wv / (2 * np.sqrt(bm_a.mean(axis=0)) * baseline))
    zb = bm_b @ (wv / (2 * np.sqrt(bm_b.mean(axis=0)) * baseline))
    B = bm_a.shape[0]
    return Ja - Jb, float(student.ppf(0.975, B - 1) * (za - zb).std(ddof=1) / math.sqrt(B))


def simulate_check(scenario: Scenario, suspension: Suspension | str, fluid: Mapping, *,
                   duration: float = 600.0, seeds: Sequence[int] = (0,),
                   objective: Objective | WeightsSpec | None = None,
                   veps: float | None = DEFAULT_VEPS) -> SimCheck:
    """Simulate a design with its fluid inerters beside its linearised prediction.

    The simulated RMS (95 % CI) and J are put beside the linearisation
    (:func:`~nonlinear.linearise.linearise`).  The step is
    :func:`nonlinear.simulator.default_dt` of the case (the converged one).

    Parameters
    ----------
    scenario : Scenario
        One road at one speed on one vehicle (its ``independent`` road input model).
    suspension : Suspension or str
        One design.
    fluid : mapping
        ``{(axle, inerter name): FluidParams}`` of the fluid inerters.
    duration : float, default 600.0
        Simulated time per seed, s.
    seeds : sequence of int, default (0,)
        Road seeds, one independent road realisation each.
    objective : Objective, weights or None
        The objective (:func:`lti.fitness.as_objective`; eq 24 by default); a travel
        ``"penalty"`` is added to J (not to its half-width).
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the linearisation, m/s (the simulator's own law).

    Returns
    -------
    SimCheck
        Simulated RMS and CI, the linearised RMS, J and its half-width (None for weights
        on outputs the simulator does not give).

    Raises
    ------
    LinearisationError
        If the linearisation does not converge (a ValueError).
    ValueError
        For bad input (:func:`~nonlinear.linearise.linearise`,
        :func:`~nonlinear.simulator.simulate`).
    """
    obj = as_objective(objective)
    case = Case(scenario, as_suspension(suspension), fluid=dict(fluid), label="check")
    vehicle, road, speed, independent = case.vehicle, case.road, case.speed, case.independent
    lin = linearise(vehicle, case.suspension, fluid, road, speed, independent=independent,
                    veps=veps, coherence=scenario.coherence)
    dt = default_dt([case])
    res = simulate([case], duration, dt=dt, seeds=tuple(seeds), store=())
    J = Jci = None
    wv = _weight_vector(obj) if vehicle.kind != "full" else None  # eq 24: the half car's
    if wv is not None:
        base = baseline_rms(vehicle, road, speed, independent=independent)
        J, Jci = fitness_from_batches(res.batch_ms[0], base, wv)
        if obj.travel == "penalty":
            J += float(fitness_terms(res.rms[0], base, obj.weights, obj.travel)[1][0])
    return SimCheck(rms=res.rms[0], ci95=res.ci95[0], linearised=lin.rms, J=J, J_ci95=Jci,
                    duration=float(duration), seeds=tuple(seeds), dt=res.dt)


# -- one design simulated: halfcar simulate ---------------------------------------------------

#: Every n-th step is stored and written by ``halfcar simulate --out``.
STORE_EVERY = 5
#: Largest step at which the Wk-weighted record (a_w, crest factor, VDV, MTVV) of
#: :func:`shock_of` is given, s: the weighting filter reads the samples joined by straight
#: lines, which cut the wheel hop's content.  Measured on the paper's S1 with fluid
#: inerters on C20 (the same road at every step): a_w within 0.13 % of its 0.25 ms value at
#: 2 ms, 0.4 % at 3.5 ms, 0.8 % at 5 ms, 1.6 % at 7 ms, about 20 % low at 35 ms.
WEIGHTING_STEP_MAX = 0.004
#: The columns of a simulation's samples: time, the six outputs, the road under each wheel.
COLUMNS = ("t", *OUTPUTS, "road_front", "road_rear")


def _too_coarse(dt: float) -> bool:
    """Whether a step is above :data:`WEIGHTING_STEP_MAX` (beyond the rounding of a step
    that divides a delay)."""
    return dt > WEIGHTING_STEP_MAX * 1.000001


def sample_columns(vehicle: HalfCar) -> tuple[tuple[str, ...], tuple[str, ...], list[int]]:
    """The columns of a simulation's samples of a car: names, units, and where they are.

    Parameters
    ----------
    vehicle : HalfCar or lti.quarter_car.QuarterCar
        The car.

    Returns
    -------
    names, units : tuple of str
        :data:`COLUMNS` and their units (``s``, SI) on the half car; a quarter car's time,
        ``body_acc``, ``travel``, ``tire_load`` and ``road``; a full car's time, its eleven
        outputs (:attr:`lti.full_car.FullCar.outputs`) and ``road_fl`` ... ``road_rr``.
    index : list of int
        The columns of the simulator's samples (its output rows, then the roads) that they
        are, without the time.
    """
    rows = output_rows(vehicle)
    p = len(rows) if vehicle.kind == "full" else len(OUTPUTS)  # the simulator's output rows
    index = [*rows.values(), *range(p, p + len(vehicle.inputs))]
    roads = {"half": ("road_front", "road_rear"), "quarter": ("road",)}.get(
        vehicle.kind, tuple(vehicle.inputs))
    return _names_units(rows, roads, len(vehicle.inputs)) + (index,)


def _names_units(rows, roads, n_roads) -> tuple:
    """The samples' column names and units: time, the outputs, the roads."""
    return (("t", *rows, *roads),
            ("s", *(outputs.unit(n) for n in rows), *("m",) * n_roads))


def shock_of(t: np.ndarray, a: np.ndarray) -> dict | None:
    """ISO 2631-1's shock measures of the Wk-weighted body acceleration at the CG.

    Parameters
    ----------
    t : ndarray
        Every step's time after the burn-in, s.
    a : ndarray
        The body acceleration at those times, m/s^2.

    Returns
    -------
    dict or None
        :func:`lti.event_metrics.shock_measures` of the weighted signal, the filter's own
        start-up (:func:`lti.event_metrics.weighting_settle_time`) left out, with
        ``sample_step`` and ``filter_settle`` (s); None for a run too short to leave as
        much again, or sampled more coarsely than :data:`WEIGHTING_STEP_MAX`.
    """
    # lazy: scipy.signal only for the weighting
    from lti.event_metrics import shock_measures, weighted_signal, weighting_settle_time

    settle = weighting_settle_time("Wk")
    if t.size < 3 or t[-1] - t[0] < 2 * settle or _too_coarse(t[1] - t[0]):
        return None
    a_w = weighted_signal(t, a, "Wk")
    keep = t >= t[0] + settle
    return {**shock_measures(t[keep], a_w[keep]), "sample_step": float(t[1] - t[0]),
            "filter_settle": settle}


def _fluid_json(fluid: Mapping) -> dict:
    return {f"{axle}.{n}": {"c1": p.c1, "c2": p.c2, "f0": p.f0}
            for (axle, n), p in fluid.items()}


@dataclass(frozen=True, repr=False)
class Simulation(Result):
    """One design simulated with its fluid inerters on a random road (``halfcar simulate``).

    Attributes
    ----------
    suspension : Suspension
        The design.
    scenario : Scenario
        Its road, speed and vehicle.
    fluid : dict
        ``{(axle, inerter name): FluidParams}`` of the simulated devices.
    duration : float
        Simulated time after the burn-in, s.
    seed : int
        The white noise's seed.
    run : SimResult
        The simulator's result (``t``/``y``: every step of every column, or of the body
        acceleration alone, empty when streamed to a sink).
    iso2631 : dict or None
        :func:`shock_of` the body acceleration of every step after the burn-in.
    notes : tuple of str
        Lines the caller adds under the heading (where the car and the devices come from).
    damper_asymmetry : float
        Rebound/bump ratio of every damper (1: linear dampers).
    jacking : Jacking or None
        With ``damper_asymmetry != 1``, the statistical linearisation's mean offset
        (:func:`nonlinear.asymmetric_damper.jacking`), beside the simulated means.
    """

    suspension: Suspension
    scenario: Scenario
    fluid: dict
    duration: float
    seed: int
    run: SimResult
    iso2631: dict | None
    notes: tuple = ()
    damper_asymmetry: float = 1.0
    jacking: Jacking | None = None

    def samples(self, every: slice = slice(None)) -> dict:
        """The stored samples by column, SI.

        The columns of :func:`sample_columns`: time, the car's outputs, the road.

        Parameters
        ----------
        every : slice, default every step
            Which steps.

        Returns
        -------
        dict of str to ndarray
            ``{column: samples}``.
        """
        names, _, index = sample_columns(self.scenario.vehicle)
        return dict(zip(names, [self.run.t[every],
                                *(self.run.y[0, 0, every, i] for i in index)]))

    def _of(self, values: np.ndarray) -> dict:
        """``{output: value}`` of the car's outputs from the simulator's six rows."""
        return {n: float(values[i]) for n, i in output_rows(self.scenario.vehicle).items()}

    @property
    def rms(self) -> dict:
        """``{output: RMS}`` after the burn-in, SI (:data:`lti.model.OUTPUTS`, a quarter car's)."""
        return self._of(self.run.rms[0])

    @property
    def ci95(self) -> dict:
        """``{output: half-width}`` of the 95 % confidence interval of :attr:`rms`."""
        return self._of(self.run.ci95[0])

    @property
    def dt(self) -> float:
        """The integration step, s."""
        return self.run.dt

    @property
    def mean(self) -> dict:
        """``{output: mean}`` over the run after the burn-in, SI.

        The travels' mean is the strut's mean deflection: the jacking of asymmetric dampers.
        """
        assert self.run.mean is not None  # simulate() fills it
        return self._of(self.run.mean[0])

    @property
    def mean_ci95(self) -> dict:
        """``{output: half-width}`` of the 95 % confidence interval of :attr:`mean`."""
        assert self.run.mean_ci95 is not None
        return self._of(self.run.mean_ci95[0])

    def inputs(self) -> dict:
        """The ``inputs`` echo: the design, the road, the car and the run's settings.

        Returns
        -------
        dict
            As :func:`lti.rendering.inputs` gives it for ``simulate``, with ``duration``
            and ``dt`` (s), ``seed`` and ``fluid`` (the devices' parameters, SI), and
            ``damper_asymmetry`` when it is not 1.
        """
        out = _inputs(self.suspension, self.scenario, self.fluid, self.duration, self.dt,
                      self.seed)
        return out if self.damper_asymmetry == 1.0 else {
            **out, "damper_asymmetry": self.damper_asymmetry}

    def to_dict(self) -> dict:
        """What ``halfcar simulate`` prints as JSON.

        Returns
        -------
        dict
            ``{"rms", "ci95", "dt", "iso2631", "inputs"}``: :attr:`rms` and :attr:`ci95`
            (SI), the step (s), :attr:`iso2631` and :meth:`inputs`; with asymmetric
            dampers also ``damper_asymmetry``, ``mean`` and ``mean_ci95`` (SI) and
            ``jacking`` (:meth:`~nonlinear.asymmetric_damper.Jacking.to_dict`).
        """
        out = {"rms": self.rms, "ci95": self.ci95, "dt": self.dt, "iso2631": self.iso2631,
               "inputs": self.inputs()}
        if self.damper_asymmetry != 1.0:
            out.update(damper_asymmetry=self.damper_asymmetry, mean=self.mean,
                       mean_ci95=self.mean_ci95,
                       jacking=None if self.jacking is None else self.jacking.to_dict())
        return out

    def __str__(self) -> str:
        c = self.scenario.conditions[0]
        lines = [f"layout {self.suspension.layout}  network "
                 f"{self.suspension.front_network.expression}, road {c.road.name} at "
                 f"{c.speed:g} m/s, {self.duration:g} s, step {self.dt * 1e3:.4g} ms, seed "
                 f"{self.seed}, "
                 f"{input_words(self.scenario.car, self.scenario.independent)}"
                 + ("" if self.scenario.coherence is None else
                    f", two tracks of coherence {self.scenario.coherence}"),
                 *self.notes]
        lines += [f"anti-roll {ax} {s.network.expression!r}: "
                  + ", ".join(f"{k}={v:g}" for k, v in s.as_dict().items())
                  for ax, s in self.suspension.anti_roll_struts().items()]
        lines += [f"fluid inerter {key}: c1={p['c1']:.4g} N s^2/m^2, c2={p['c2']:.4g} N s/m, "
                  f"f0={p['f0']:g} N" for key, p in _fluid_json(self.fluid).items()]
        lines.append(f"{'output':<16}{'unit':<9}{'RMS':>12}{'95% CI':>14}")
        rms, ci = self.rms, self.ci95
        lines += [f"{k:<16}{outputs.unit(k):<9}{rms[k]:>12.5g}   ± {ci[k]:<10.3g}"
                  for k in rms]
        return "\n".join(lines + self._asymmetry_lines() + _shock_lines(self.iso2631, self.dt))

    def _asymmetry_lines(self) -> list[str]:
        if self.damper_asymmetry == 1.0:
            return []
        mean, ci = self.mean, self.mean_ci95
        lines = [f"asymmetric dampers, rebound/bump = {self.damper_asymmetry:g}: mean "
                 f"travel (simulated, 95% CI) front {mean['travel_front'] * 1e3:.4g} ± "
                 f"{ci['travel_front'] * 1e3:.2g} mm, rear {mean['travel_rear'] * 1e3:.4g} ± "
                 f"{ci['travel_rear'] * 1e3:.2g} mm"]
        if self.jacking is not None:
            j = self.jacking
            how = (f" (inerters by their equivalent dampers {_damping_text(j.parallel)})"
                   if j.parallel else "")
            lines.append(f"  predicted by statistical linearisation{how}: front "
                         f"{j.travel['front'] * 1e3:.4g} mm, "
                         f"rear {j.travel['rear'] * 1e3:.4g} mm; body {j.body * 1e3:.4g} mm, pitch "
                         f"{j.pitch * 1e3:.4g} mrad")
        return lines


def _damping_text(parallel: dict) -> str:
    return ", ".join(f"{ax}.{n} {c:.4g} N s/m" for (ax, n), c in parallel.items()) or "none"


def _inputs(suspension, scenario, fluid, duration, dt, seed) -> dict:
    return inputs("simulate", suspension=suspension, scenario=scenario, duration=duration,
                  dt=dt, seed=seed, fluid=_fluid_json(fluid))


def _shock_lines(m: dict | None, dt: float) -> list[str]:
    from lti.event_metrics import CREST_LIMIT, MTVV_RATIO_LIMIT, VDV_RATIO_LIMIT  # lazy: light

    if m is None and _too_coarse(dt):
        return [f"ISO 2631-1 a_w, crest factor and VDV: not given, the step {dt * 1e3:.4g} ms "
                f"is too coarse for the weighting (at most WEIGHTING_STEP_MAX = "
                f"{WEIGHTING_STEP_MAX * 1e3:g} ms; the converged default step is finer)"]
    if m is None:
        return ["ISO 2631-1 crest factor and VDV: the run is too short for the weighting "
                "filter to settle (simulate for longer)"]
    limits = f"{MTVV_RATIO_LIMIT:g} / {VDV_RATIO_LIMIT:g}"
    return [f"ISO 2631-1, Wk-weighted body acceleration at the CG (every step, after the "
            f"burn-in and the filter's {m['filter_settle']:.2g} s start): a_w = "
            f"{m['rms']:.4g} m/s^2, crest factor {m['crest_factor']:.3g}, VDV "
            f"{m['vdv']:.4g} m/s^1.75 over {m['duration']:g} s, MTVV {m['mtvv']:.4g} m/s^2 "
            f"(MTVV/a_w {m['mtvv_ratio']:.3g}, VDV/(a_w T^1/4) {m['vdv_ratio']:.3g})",
            f"  the crest factor exceeds {CREST_LIMIT:g} or a ratio exceeds {limits}: ISO "
            "2631-1 (6.2.1, 6.3.3) calls for the VDV or the MTVV beside a_w; the RMS alone "
            "understates the shocks" if m["additional_methods"] else
            f"  crest factor at most {CREST_LIMIT:g} and ratios at most {limits}: ISO "
            "2631-1's basic RMS method applies (6.2.1, 6.3.3)"]


def simulate_design(suspension: Suspension | str, scenario: Scenario | None = None, *,
                    fluid: FluidFromB | Mapping | FluidParams | None = None,
                    duration: float = 60.0, dt: float | None = None, seed: int = 0,
                    samples: bool = False, damper_asymmetry: float = 1.0,
                    on_start: Callable | None = None,
                    progress: Callable[[int, int], object] | None = None,
                    on_estimate: Callable | None = None) -> Simulation:
    """Simulate one design with its fluid inerters on a random road (``halfcar simulate``).

    Parameters
    ----------
    suspension : Suspension or str
        One design (a preset name: its Table 3 values).
    scenario : Scenario, optional
        One road at one speed on one vehicle (default ``Scenario()``: grade A at 10 m/s,
        Table 2's car).
    fluid : FluidFromB, mapping, FluidParams or None
        The devices: a :class:`~nonlinear.linearise.FluidFromB` resolved for the design
        (default ``FluidFromB()``: eqs 14 and 21 from each inerter's ``b``, f0 = 30 N), a
        mapping ``{(axle, inerter name): FluidParams}``, or one FluidParams for every
        inerter.
    duration : float, default 60.0
        Simulated time after the burn-in, s.
    dt : float, optional
        The step, s (default :func:`~nonlinear.simulator.default_dt`, the converged one).
    seed : int, default 0
        The white noise's seed.
    samples : bool, default False
        Keep every column of every step in ``run.y`` (else the body acceleration alone).
    damper_asymmetry : float, default 1.0
        Rebound/bump ratio ``c_reb / c_bump`` of every damper at the same mean
        coefficient (:mod:`nonlinear.asymmetric_damper`); 1: linear dampers (bit-identical
        to a run without it).  Otherwise the result holds the simulated means and the
        predicted jacking.
    on_start : callable, optional
        ``on_start(inputs)`` with the result's ``inputs`` (the step chosen) before the run;
        it may return a ``sink(t, y)`` that receives every chunk of samples (every column)
        instead of the result (:func:`~nonlinear.simulator.simulate`).
    progress : callable, optional
        ``progress(done_steps, total_steps)`` after each chunk.
    on_estimate : callable, optional
        Called with each :class:`lti.budget.Estimate` (the step count, then the wall time)
        before the long work (:func:`~nonlinear.simulator.simulate`).

    Returns
    -------
    Simulation
        RMS and their 95 % intervals, the step, ISO 2631-1's shock measures.

    Raises
    ------
    ValueError, TypeError
        For bad input (:func:`~nonlinear.simulator.simulate`).

    Examples
    --------
    >>> from lti.scenario import Scenario
    >>> from nonlinear.sim_check import simulate_design
    >>> r = simulate_design("S1", Scenario(road="C", speed=20.0), duration=4.0)
    >>> f"{r.rms['body_acc']:.3g}", r.dt
    ('0.809', 0.002)
    """
    s = as_suspension(suspension)
    scenario = Scenario() if scenario is None else scenario
    fluid = FluidFromB() if fluid is None else fluid
    if isinstance(fluid, FluidFromB):
        fluid = fluid.for_design(s)
    elif isinstance(fluid, FluidParams):
        fluid = {(ax, n): fluid for ax, net in (("front", s.front_network),
                                                ("rear", s.rear_network))
                 for n in net.inerters}
    axles = getattr(getattr(scenario, "vehicle", None), "axles", ("front", "rear"))
    fluid = {k: v for k, v in dict(fluid).items() if k[0] in axles}  # a quarter car's one
    case = Case(scenario, s, fluid=fluid, damper_asymmetry=damper_asymmetry)
    sink, times, body = None, [], []
    if on_start is not None:
        step = default_dt([case]) if dt is None else dt
        user = on_start(_inputs(s, scenario, case.fluid or {}, duration, step, seed))
        dt = step
        if user is not None:
            index = sample_columns(scenario.vehicle)[2]  # the car's columns

            def sink(t, y):
                user(t, y[..., index])
                times.append(np.array(t))
                body.append(np.array(y[0, 0, :, 0]))
    res = simulate([case], duration, dt=dt, seeds=(seed,), store_every=1,
                   store=None if samples or sink is not None else (0,), sink=sink,
                   progress=progress, on_estimate=on_estimate)
    t, a = ((np.concatenate(times), np.concatenate(body)) if sink is not None
            else (res.t, res.y[0, 0, :, 0]))
    assert isinstance(case.fluid, dict)  # Case keeps the dict it was given
    r = case.damper_asymmetry
    return Simulation(s, scenario, dict(case.fluid or {}), float(duration), int(seed), res,
                      shock_of(t, a), damper_asymmetry=r,
                      jacking=_jacking(case) if r != 1.0 else None)


def _jacking(case: Case) -> Jacking:
    """The predicted jacking of a case, its fluid inerters by their equivalent dampers."""
    par = case.parallel
    fluid = case.fluid if isinstance(case.fluid, dict) else {}
    if any(p.c1 > 0 or p.f0 > 0 for p in fluid.values()):
        try:
            lin = linearise(case.vehicle, case.suspension, fluid, case.road, case.speed,
                            independent=case.independent, veps=DEFAULT_VEPS)
            par = {key: float(c) for key, c in zip(lin.devices, lin.c_eq)}
        except LinearisationError:  # the prediction keeps c2 (its inerter_damping says so)
            pass
    return jacking(case.suspension, case.scenario, case.damper_asymmetry, parallel=par)
