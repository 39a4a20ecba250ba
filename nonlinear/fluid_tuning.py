r"""Fluid-aware tuning: the PSO with the real device in the loop, by statistical linearisation.

Designs are evaluated by the statistical linearisation of :mod:`nonlinear.linearise`
(batched over a PSO swarm); the chosen ones are verified with the time simulator
(:mod:`nonlinear.sim_check`), the reference.

Fluid-aware tuning (:func:`tune_with_fluid`)
--------------------------------------------
The PSO of :func:`lti.swarm.optimize_layout` (the same bounds, fixed values, start and
restarts, through :func:`lti.swarm.tune`) on :class:`LinearisedProblem`: eq
(24) (or any weighted objective) of the *linearised* RMS, each device's ``c1, c2, f0``
following its own ``b`` (a :data:`~nonlinear.linearise.FluidSpec`, e.g.
``FluidFromB("geometry")``).  Designs whose linearisation fails (no stationary response,
no convergence) score ``inf`` and are never chosen.  :func:`linearised_rms` is the
batched evaluation that the device design (:mod:`nonlinear.device_geometry`) shares.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from lti.budget import Estimate
from lti.comfort import select_rms_batch
from lti.errors import InputError
from lti.model import OUTPUTS
from lti.network import Network
from lti.presets import resolve_layout
from lti.problem import DesignProblem
from lti.road import Road
from lti.suspension import Suspension
from lti.swarm import OptimizedLayout, PSOOptions, PSOResult, tune
from lti.vehicle import HalfCar

from .fluid_inerter import DEFAULT_VEPS
from .linearise import (
    FluidFromB,
    FluidSpec,
    LinearisedBatch,
    equivalent_network,
    linearise_batch,
)

__all__ = ["TUNE_TOL", "linearised_rms", "Linearised", "tune_with_fluid"]

#: Convergence tolerance of the linearisation inside the PSO (relative change of sigma_v):
#: J moves by less than 1e-8 between this and 1e-8, and it saves an iteration per design.
TUNE_TOL = 1e-6


def linearised_rms(vehicle: HalfCar, designs: Suspension, fluid: FluidSpec, road: Road,
                   speed: float,
                   outputs: Sequence[str] = OUTPUTS, *, point: float | None = None,
                   independent: bool = False, veps: float | None = DEFAULT_VEPS,
                   tol: float = TUNE_TOL) -> tuple[np.ndarray, LinearisedBatch]:
    """Return the RMS outputs of linearised designs and their batch linearisation.

    The six plain outputs come from :func:`~nonlinear.linearise.linearise_batch` itself;
    any other output (ISO 2631-1 weighted ones, ``comfort_av``) from the linearised design
    written as a linear network (:func:`~nonlinear.linearise.equivalent_network`), one more
    batched solve.  Rows of designs that did not converge are ``inf``.

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle.
    designs : Suspension
        The designs (:class:`lti.suspension.Suspension`), one network on both struts.
    fluid : FluidSpec
        Each device's parameters (:data:`nonlinear.linearise.FluidSpec`).
    road : Road
        The random road profile (ISO 8608 class).
    speed : float
        Vehicle speed, m/s.
    outputs : sequence of str, default lti.model.OUTPUTS
        Output names of the registry (:mod:`lti.outputs`).
    point : float, optional
        Body point, m ahead of the CG, for ``point_acc_wk``.
    independent : bool, default False
        Independent front and rear road inputs instead of the wheelbase delay.
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s; None for the ideal ``f0 sgn v``.
    tol : float, default TUNE_TOL
        Convergence tolerance of the linearisation (relative change of ``sigma_v``).

    Returns
    -------
    rms : ndarray, shape (N, len(outputs))
        RMS of each output (SI units); ``inf`` rows where the linearisation failed.
    batch : LinearisedBatch
        The batch linearisation (per-device ``c_eq``, ``sigma_v``, status).

    Raises
    ------
    ValueError
        For bad input, as :func:`~nonlinear.linearise.linearise_batch`.
    """
    network, front_params, _, rear_params = designs.arrays()
    lb = linearise_batch(vehicle, designs.network, front_params, rear_params, fluid, road, speed,
                         independent=independent, tol=tol, veps=veps)
    outputs = tuple(outputs)
    if outputs == OUTPUTS:
        return lb.rms, lb
    net, added = equivalent_network(network)
    fp, rp = np.atleast_2d(front_params), np.atleast_2d(rear_params)
    # placeholder where not converged; an ideal device (c_eq = 0) gets a vanishing damper
    ceq = np.where(lb.converged[:, None], np.maximum(lb.c_eq, 1e-12), 1.0)
    cols = {d: k for k, d in enumerate(lb.devices)}
    params = []
    for axle, p in (("front", fp), ("rear", rp)):
        vals = dict(zip(network.names, p.T))
        vals.update({cn: ceq[:, cols[(axle, b)]] for b, cn in zip(network.inerters, added)})
        params.append(np.column_stack([vals[n] for n in net.names]))
    r = select_rms_batch(vehicle, Suspension.batch(net, params[0], params[1]), road, speed, outputs,
                         point=point, independent=independent)
    r[~lb.converged] = np.inf
    return r, lb


@dataclass(frozen=True)
class Linearised:
    """The model strategy of fluid inerters: every case's RMS by statistical linearisation.

    Passed to :class:`lti.problem.DesignProblem` (``model=Linearised(fluid)``) and so to
    every verb: each device's ``c1, c2, f0`` follow its own ``b`` (``fluid``), every
    case's RMS comes from :func:`linearised_rms`; S0's exact RMS stays the baseline.
    Designs whose linearisation fails score ``inf``.  Road events are not linearised (a
    fluid inerter's event response is simulated: ``halfcar event --fluid``).

    Parameters
    ----------
    fluid : FluidSpec, default FluidFromB()
        Each device's parameters (:data:`nonlinear.linearise.FluidSpec`).
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s; None for the ideal ``f0 sgn v``.
    tol : float, default TUNE_TOL
        Convergence tolerance of the linearisation (relative change of ``sigma_v``).
    """

    fluid: FluidSpec = FluidFromB()
    veps: float | None = DEFAULT_VEPS
    tol: float = TUNE_TOL
    name: str = "linearised"

    def rms(self, problem: DesignProblem, designs: Suspension) -> np.ndarray:
        """Linearised RMS ``(N, n_cases, len(problem.rms_outputs))`` of designs, SI; ``inf``
        rows for designs whose linearisation failed.

        Raises
        ------
        ValueError
            If the problem's scenario has road events (they are simulated, not
            linearised).
        """
        if problem.events:
            raise InputError("road events are not linearised: the fluid inerter's response "
                             "to an event is simulated (halfcar event --fluid); tune for "
                             "events with ideal inerters")
        net, fp, _, rp = designs.arrays()
        out = np.empty((fp.shape[0], len(problem.cases), len(problem.rms_outputs)))
        for k, (ld, c) in enumerate(problem.cases):
            out[:, k] = linearised_rms(ld.vehicle, Suspension.batch(net, fp, rp), self.fluid,
                                       c.road, c.speed, problem.rms_outputs,
                                       point=problem.point, independent=problem.independent,
                                       veps=self.veps, tol=self.tol)[0]
        return out

    def batch(self, problem: DesignProblem, designs: Suspension,
              case: int = 0) -> tuple[np.ndarray, LinearisedBatch]:
        """The linearised RMS and the batch linearisation of designs on one case.

        Parameters
        ----------
        problem : DesignProblem
            The scenario and the outputs.
        designs : Suspension
            Designs of the problem's network.
        case : int, default 0
            Index of the case (loads outer, conditions inner).

        Returns
        -------
        rms : ndarray, shape (N, len(problem.rms_outputs))
            RMS (SI units); ``inf`` rows where the linearisation failed.
        batch : LinearisedBatch
            The batch linearisation (per-device ``c_eq``, ``sigma_v``, status).
        """
        ld, c = problem.cases[case]
        return linearised_rms(ld.vehicle, designs, self.fluid, c.road, c.speed,
                              problem.rms_outputs, point=problem.point,
                              independent=problem.independent, veps=self.veps, tol=self.tol)


def tune_with_fluid(layout: str | Network, fluid: FluidSpec = FluidFromB(), *,
                    veps: float | None = DEFAULT_VEPS, objective_kwargs: Mapping | None = None,
                    options: PSOOptions = PSOOptions(), seed: int | None = 0,
                    bounds: Mapping[str, tuple] | None = None, progress: bool | None = None,
                    same_front_rear: bool = False, start: tuple | None = None,
                    restarts: int = 1, max_restarts: int | None = None,
                    force: bool = False, on_estimate: Callable[[Estimate], object] | None = None,
                    on_run: Callable[[int, PSOResult], object] | None = None
                    ) -> OptimizedLayout:
    """Tune a layout by PSO with its fluid inerters in the loop (the linearised objective).

    :func:`lti.swarm.optimize_layout` on a :class:`LinearisedProblem` (the same design
    problem, constraints included).

    Parameters
    ----------
    layout : str or Network
        A preset name (any case) or a network expression with at least one inerter.
    fluid : FluidSpec, default FluidFromB()
        Each device's parameters (:data:`~nonlinear.linearise.FluidSpec`); default: eqs 14
        and 21 from each design's own ``b`` with the default oil and geometry, f0 = 30 N.
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s (default the simulator's).
    objective_kwargs : mapping, optional
        Passed to :class:`LinearisedProblem` (vehicle, road, speed or conditions and
        loads, weights, travel, aggregate, independent, point, constraints).
    options : PSOOptions, optional
        Swarm size, iterations and coefficients of the PSO.
    seed : int, optional
        Seed of the first restart (default 0); restart ``i`` uses ``seed + i``.
    bounds : mapping, optional
        Per-element overrides ``{name: (lo, hi)}``; ``"front.name"`` or ``"rear.name"``
        restricts an override to one axle; ``lo == hi`` fixes the value.
    progress : bool, optional
        Show a progress bar; default only when stderr is a terminal.
    same_front_rear : bool, default False
        Hold every value equal on both axles (half the search dimensions).
    start : (Strut, Strut), optional
        A known design placed as the first particle of every restart.
    restarts : int, default 1
        Independent PSO runs; the best is returned.
    max_restarts : int, optional
        Keep adding runs while no two agree, up to this many (default ``restarts``).
    force : bool, default False
        Start even when the estimated run time exceeds :data:`lti.budget.MAX_SECONDS`.
    on_estimate, on_run : callable, optional
        Progress callbacks, as :func:`lti.swarm.tune` takes them.

    Returns
    -------
    lti.swarm.OptimizedLayout
        The best design; ``problem`` is the :class:`LinearisedProblem`.

    Raises
    ------
    ValueError
        If the network has no inerter, or for bad options.
    lti.budget.BudgetExceeded
        If the measured estimate exceeds the limit and not ``force``.
    lti.problem.Infeasible
        If no design of the search meets the constraints.
    lti.swarm.TuningInterrupted
        On a ``KeyboardInterrupt`` during the runs, with the best design so far.
    """
    net = resolve_layout(layout).network
    if not net.inerters:
        raise InputError(f"network {net.expression!r} has no inerter: there is no fluid "
                         "inerter to tune with")
    problem = LinearisedProblem(net, fluid=fluid, veps=veps, bounds=bounds,
                                **dict(objective_kwargs or {}))
    return tune(problem, options=options, seed=seed, progress=progress,
                same_front_rear=same_front_rear, start=start, restarts=restarts,
                max_restarts=max_restarts, force=force, on_estimate=on_estimate,
                on_run=on_run)
