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

__all__ = ["TUNE_TOL", "linearised_rms", "LinearisedProblem", "tune_with_fluid"]

#: Convergence tolerance of the linearisation inside the PSO (relative change of sigma_v):
#: J moves by less than 1e-8 between this and 1e-8, and it saves an iteration per design.
TUNE_TOL = 1e-6


def linearised_rms(vehicle: HalfCar, network: Network, front_params: npt.ArrayLike,
                   rear_params: npt.ArrayLike, fluid: FluidSpec, road: Road, speed: float,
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
    network : Network
        The network of both struts.
    front_params, rear_params : array_like, shape (N, p)
        Element values in the order of ``network.names`` (N/m, N s/m, kg).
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
    lb = linearise_batch(vehicle, network, front_params, rear_params, fluid, road, speed,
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


@dataclass(frozen=True, init=False)
class LinearisedProblem(DesignProblem):
    """:class:`lti.problem.DesignProblem` with fluid inerters, by statistical linearisation.

    Every case's RMS comes from :func:`linearised_rms`; S0's exact RMS is the baseline, as
    always.  Designs whose linearisation fails score ``inf``.

    Parameters
    ----------
    network : str or Network
        A preset name or a network expression, as for :class:`~lti.problem.DesignProblem`.
    fluid : FluidSpec, default FluidFromB()
        Each device's parameters, e.g. ``FluidFromB("geometry", f0=30.0)`` (from each
        design's own ``b``); see :data:`nonlinear.linearise.FluidSpec`.
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s (default: the simulator's).
    tol : float, default TUNE_TOL
        Convergence tolerance of the linearisation.

    Other Parameters
    ----------------
    **kwargs
        The keywords of :class:`~lti.problem.DesignProblem` (vehicle, road, speed,
        conditions, loads, weights, travel, aggregate, independent, point, constraints,
        bounds, objectives); not ``events``.

    Attributes
    ----------
    conditions : tuple of Condition
        The operating profile's roads and speeds.
    loads : tuple of LoadCase
        The load cases.
    weights : dict
        Output name -> weight of the objective.
    travel : str
        The travel condition, ``"off"`` or ``"penalty"``.
    aggregate : str
        J over the cases, ``"mean"`` or ``"max"``.
    independent : bool
        Independent wheel inputs instead of the wheelbase delay.
    point : float or None
        Body point for ``point_acc_wk``, m ahead of the CG.
    constraints : tuple of Constraint
        The constraints not applied as bounds.
    bounds : dict
        The per-element bound overrides as given.
    objectives : tuple of str
        Outputs reported per design as objective values.
    outputs : tuple of str
        Every output column the problem computes (RMS, then event outputs).
    static_outputs : tuple of str
        The static outputs of the objectives and constraints.
    baseline : ndarray, shape (n_cases, n_outputs)
        S0's exact values on every case (eq 24's denominators).
    static_baseline : ndarray, shape (n_cases, n_static)
        S0's static outputs on every case.
    xl, xu : ndarray, shape (2p,)
        Lower and upper bounds of the element values, front then rear.
    as_bounds : tuple of Constraint
        Static-stiffness constraints applied exactly as bounds.
    shares : ndarray, shape (n_cases,)
        Shares of the cases, loads outer, summing to 1.
    events : tuple of EventCase
        Always empty: road events are not linearised.
    rms_outputs : tuple of str
        The RMS output columns.
    event_outputs : tuple of str
        The event output columns (empty).

    Raises
    ------
    ValueError
        If ``events`` are given (the fluid inerter's event response is simulated, not
        linearised), or for what :class:`~lti.problem.DesignProblem` refuses.
    """

    fluid: FluidSpec
    veps: float | None
    tol: float

    def __init__(self, network: str | Network, *, fluid: FluidSpec = FluidFromB(),
                 veps: float | None = DEFAULT_VEPS, tol: float = TUNE_TOL, **kwargs: Any) -> None:
        object.__setattr__(self, "fluid", fluid)
        object.__setattr__(self, "veps", veps)
        object.__setattr__(self, "tol", tol)
        if kwargs.get("events"):
            raise InputError("road events are not linearised: the fluid inerter's response "
                             "to an event is simulated (halfcar event); tune for events with "
                             "ideal inerters")
        super().__init__(network, **kwargs)

    def case_rms(self, fp: np.ndarray, rp: np.ndarray) -> np.ndarray:
        """Return the linearised RMS of designs on every case.

        Parameters
        ----------
        fp, rp : ndarray, shape (N, p)
            Front and rear element values in the order of ``network.names``.

        Returns
        -------
        ndarray, shape (N, n_cases, len(rms_outputs))
            RMS (SI units); ``inf`` rows for designs whose linearisation failed.
        """
        fp, rp = np.atleast_2d(fp), np.atleast_2d(rp)
        out = np.empty((fp.shape[0], len(self.cases), len(self.rms_outputs)))
        for k, (ld, c) in enumerate(self.cases):
            out[:, k] = linearised_rms(ld.vehicle, self.network, fp, rp, self.fluid, c.road,
                                       c.speed, self.rms_outputs, point=self.point,
                                       independent=self.independent, veps=self.veps,
                                       tol=self.tol)[0]
        return out

    def linearised(self, X: npt.ArrayLike) -> tuple[np.ndarray, LinearisedBatch]:
        """Return the linearised RMS and batch linearisation of designs on the first case.

        Parameters
        ----------
        X : array_like, shape (N, 2p)
            Element values, front then rear (as :meth:`split_values` takes them).

        Returns
        -------
        rms : ndarray, shape (N, len(rms_outputs))
            RMS (SI units); ``inf`` rows where the linearisation failed.
        batch : LinearisedBatch
            The batch linearisation on the first case.
        """
        fp, rp = self.split_values(X)
        ld, c = self.cases[0]
        return linearised_rms(ld.vehicle, self.network, fp, rp, self.fluid, c.road, c.speed,
                              self.rms_outputs, point=self.point, independent=self.independent,
                              veps=self.veps, tol=self.tol)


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
