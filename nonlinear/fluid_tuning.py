r"""Fluid-aware tuning: the PSO with the real device in the loop, by statistical linearisation.

Designs are evaluated by the statistical linearisation of :mod:`nonlinear.linearise`
(batched over a PSO swarm); the chosen ones are verified with the time simulator
(:mod:`nonlinear.sim_check`), the reference.

Fluid-aware tuning
------------------
:func:`lti.swarm.optimize` with ``model=LinearisedFluid(fluid)``.
The PSO of :func:`lti.swarm.optimize` (the same bounds, fixed values, start and restarts)
with the :class:`LinearisedFluid` model strategy: eq (24) (or any weighted objective) of the
*linearised* RMS, each device's ``c1, c2, f0`` following its own ``b`` (a
:data:`~nonlinear.linearise.FluidSpec`, e.g. ``FluidFromB("geometry")``).  Designs whose
linearisation fails (no stationary response, no convergence) score ``inf`` and are never
chosen.  :func:`linearised_rms` is the batched evaluation that the device design
(:mod:`nonlinear.device_geometry`) shares.

>>> from lti.swarm import PSOOptions, optimize
>>> from nonlinear.fluid_tuning import LinearisedFluid
>>> r = optimize("S1", model=LinearisedFluid(), options=PSOOptions(6, 3), progress=False)
>>> sorted(r.to_dict()["fluid"])
['devices', 'iterations', 'method', 'veps', 'warnings']
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lti.comfort import select_rms_batch
from lti.errors import InputError
from lti.model import OUTPUTS
from lti.problem import DesignProblem
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar

from .fluid_inerter import DEFAULT_VEPS
from .linearise import (
    FluidFromB,
    FluidSpec,
    Linearised,
    LinearisedBatch,
    equivalent_network,
    linearise,
    linearise_batch,
)

__all__ = ["TUNE_TOL", "linearised_rms", "equivalent_batch", "LinearisedFluid", "FluidDetails"]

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
    r = select_rms_batch(vehicle, equivalent_batch(designs, lb), road, speed, outputs,
                         point=point, independent=independent)
    r[~lb.converged] = np.inf
    return r, lb


def equivalent_batch(designs: Suspension, lb: LinearisedBatch) -> Suspension:
    """The linearised designs of a batch as linear struts (each inerter with its ``c_eq``).

    The batch form of :func:`~nonlinear.linearise.equivalent_suspension`: every inerter gets
    a damper in parallel (:func:`~nonlinear.linearise.equivalent_network`), an ideal one
    (``c_eq = 0``) a vanishing one (1e-12 N s/m), a design that did not converge a
    placeholder of 1 N s/m (its RMS is to be set to ``inf``).  A full car's anti-roll
    networks are kept.

    Parameters
    ----------
    designs : Suspension
        The designs, one network on both struts.
    lb : LinearisedBatch
        Their linearisation.

    Returns
    -------
    Suspension
        The batch of linear designs.
    """
    network, front_params, _, rear_params = designs.arrays()
    net, added = equivalent_network(network)
    fp, rp = np.atleast_2d(front_params), np.atleast_2d(rear_params)
    ceq = np.where(lb.converged[:, None], np.maximum(lb.c_eq, 1e-12), 1.0)
    cols = {d: k for k, d in enumerate(lb.devices)}
    params = []
    for axle, p in (("front", fp), ("rear", rp)):
        vals = dict(zip(network.names, p.T))
        vals.update({cn: ceq[:, cols[(axle, b)]] for b, cn in zip(network.inerters, added)})
        params.append(np.column_stack([vals[n] for n in net.names]))
    out = Suspension.batch(net, params[0], params[1])
    if designs.anti_roll:
        out = out.with_anti_roll({ax: (n, v) for ax, n, v in designs.anti_roll})
    return out


def _full_car_rms(model: LinearisedFluid, problem: DesignProblem, designs: Suspension,
                  case: int) -> tuple[np.ndarray, LinearisedBatch]:
    """A full car's linearised RMS on one case: the batch linearised on both tracks, then
    the exact RMS of the linearised designs (:func:`lti.problem.exact_rms`)."""
    from lti.problem import exact_rms  # lazy: as the problem's own exact model

    ld, c = problem.cases[case]
    net, fp, _, rp = designs.arrays()
    lb = linearise_batch(ld.vehicle, net, fp, rp, model.fluid, c.road, c.speed,
                         independent=problem.independent, tol=model.tol, veps=model.veps,
                         coherence=problem.scenario.coherence, anti_roll=designs.anti_roll)
    r = exact_rms(problem, equivalent_batch(designs, lb))[:, case]
    r[~lb.converged] = np.inf
    return r, lb


@dataclass(frozen=True)
class LinearisedFluid:
    """The model strategy of fluid inerters: every case's RMS by statistical linearisation.

    Passed to :class:`lti.problem.DesignProblem` (``model=LinearisedFluid(fluid)``) and so to
    every verb: each device's ``c1, c2, f0`` follow its own ``b`` (``fluid``), every
    case's RMS comes from :func:`linearised_rms`; S0's exact RMS stays the baseline.
    Designs whose linearisation fails score ``inf``.  Road events are not linearised (a
    fluid inerter's event response is simulated: :mod:`nonlinear.event_simulation`).

    Parameters
    ----------
    fluid : FluidSpec, default FluidFromB()
        Each device's parameters (:data:`nonlinear.linearise.FluidSpec`).
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s; None for the ideal ``f0 sgn v``.
    tol : float, default TUNE_TOL
        Convergence tolerance of the linearisation (relative change of ``sigma_v``).
    name : str, default "linearised"
        The model's name in results and messages (:class:`lti.problem.StationaryModel`).
    """

    fluid: FluidSpec = FluidFromB()
    veps: float | None = DEFAULT_VEPS
    tol: float = TUNE_TOL
    name: str = "linearised"

    @property
    def label(self) -> str:
        """The fluid devices as the command line names them.

        The device set (``geometry``, ``table4``; with ``,f0=..`` for another seal
        friction, N) or ``c1=..,c2=..,f0=..`` (N s^2/m^2, N s/m, N); ``given`` for devices
        given otherwise.
        """
        f = self.fluid
        if not isinstance(f, FluidFromB):
            return "given"
        fixed = {k: v for k, v in (("c1", f.c1), ("c2", f.c2)) if v is not None}
        if not fixed:
            return f.mode if f.f0 == FluidFromB().f0 else f"{f.mode},f0={f.f0:g}"
        return ",".join(f"{k}={v:g}" for k, v in {**fixed, "f0": f.f0}.items())

    def details(self, problem: DesignProblem, design: Suspension) -> FluidDetails:
        """The linearisation of one design on the problem's first case.

        It is computed as :func:`~nonlinear.linearise.linearise` computes it (its default
        tolerance).

        Parameters
        ----------
        problem : DesignProblem
            The scenario (its first case: car, road, speed) and the road input model.
        design : Suspension
            One design of the problem's network.

        Returns
        -------
        FluidDetails
            The linearisation (per device ``c_eq``, N s/m, and ``sigma_v``, m/s) and
            :attr:`veps`.

        Raises
        ------
        lti.errors.InputError
            If the design has no converged linearisation.
        """
        ld, c = problem.cases[0]
        try:
            lin = linearise(ld.vehicle, design, self.fluid, c.road, c.speed,
                            independent=problem.independent, veps=self.veps,
                            coherence=problem.scenario.coherence)
        except ValueError as e:
            raise InputError(f"fluid inerters: the optimum's {e}") from None
        return FluidDetails(lin, self.veps)

    def rms(self, problem: DesignProblem, designs: Suspension) -> np.ndarray:
        """Linearised RMS of designs on every case of the problem, SI units.

        Parameters
        ----------
        problem : DesignProblem
            The scenario (its cases) and the outputs (:attr:`DesignProblem.rms_outputs`).
        designs : Suspension
            The designs (a batch or one).

        Returns
        -------
        ndarray, shape (N, n_cases, len(problem.rms_outputs))
            SI units (m/s^2, rad/s^2, m, N ...); ``inf`` rows for designs whose
            linearisation failed.

        Raises
        ------
        ValueError
            If the problem's scenario has road events (they are simulated, not
            linearised).
        """
        if problem.events:
            raise InputError("road events are not linearised: the fluid inerter's response "
                             "to an event is simulated (nonlinear.event_simulation); tune for "
                             "events with ideal inerters")
        net, fp, _, rp = designs.arrays()
        out = np.empty((fp.shape[0], len(problem.cases), len(problem.rms_outputs)))
        if problem.scenario.car == "full":  # both tracks, the anti-roll networks
            for k in range(len(problem.cases)):
                out[:, k] = _full_car_rms(self, problem, designs, k)[0]
            return out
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
        if problem.scenario.car == "full":
            return _full_car_rms(self, problem, designs, case)
        ld, c = problem.cases[case]
        return linearised_rms(ld.vehicle, designs, self.fluid, c.road, c.speed,
                              problem.rms_outputs, point=problem.point,
                              independent=problem.independent, veps=self.veps, tol=self.tol)


@dataclass(frozen=True)
class FluidDetails:
    """A design's fluid devices, linearised: what the fluid-aware optimum reports of them.

    Attributes
    ----------
    linearisation : nonlinear.linearise.Linearised
        Per device ``c_eq``, ``sigma_v``, ``friction_dominated``; the iterations, warnings.
    veps : float or None
        Friction regularisation of the closure, m/s.
    """

    linearisation: Linearised
    veps: float | None

    def to_dict(self) -> dict:
        """The linearisation as JSON (``fluid`` in what ``halfcar optimize`` prints as JSON).

        Returns
        -------
        dict
            ``{"method", "veps", "iterations", "devices": [...], "warnings"}``; per device
            ``c1`` (N s^2/m^2), ``c2`` (N s/m), ``f0`` (N), ``c_eq`` (N s/m), ``sigma_v``
            (m/s) and ``friction_dominated``.
        """
        lin = self.linearisation
        return {"method": "statistical linearisation (Gaussian closure)", "veps": self.veps,
                "iterations": lin.iterations,
                "devices": [{"axle": ax, "name": nm, "c1": p.c1, "c2": p.c2, "f0": p.f0,
                             "c_eq": float(lin.c_eq[k]), "sigma_v": float(lin.sigma_v[k]),
                             "friction_dominated": bool(lin.friction_dominated[k])}
                            for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid))],
                "warnings": list(lin.warnings)}

    def lines(self) -> list[str]:
        """One text line per device, then the linearisation's warnings.

        Returns
        -------
        list of str
            Per device its ``c1``, ``c2``, ``f0`` and ``c_eq`` at ``sigma_v``, with units;
            then ``warning: ...`` lines.
        """
        lin = self.linearisation
        return ([f"fluid inerter {ax} {nm}: c1={p.c1:.4g} N s^2/m^2, c2={p.c2:.4g} N s/m, "
                 f"f0={p.f0:g} N -> c_eq={lin.c_eq[k]:.4g} N s/m at sigma_v="
                 f"{lin.sigma_v[k]:.3g} m/s"
                 for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid))]
                + [f"warning: {w}" for w in lin.warnings])
