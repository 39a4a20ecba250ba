"""``halfcar optimize``: tune a layout by PSO on eq (24) or any weighted objective.

The numbers, the text and the JSON are :func:`lti.swarm.optimize`'s
(:class:`~lti.swarm.OptimizedLayout`); this module turns the options into its arguments.
``--fluid`` tunes with the fluid inerters in the loop: the model strategy
:class:`nonlinear.fluid_tuning.LinearisedFluid` (J of the statistical linearisation, batched
over the swarm); each particle's devices follow its own ``b`` (``geometry``: eqs 14 and 21
with the default oil and geometry; ``table4``: the nearest Table 4 row; ``c1=..,c2=..,f0=..``:
those values, the names not given derived from the geometry as ``simulate`` does; f0 = 30 N
unless given).

Runs: without ``--restarts`` the PSO runs until two runs agree (:func:`lti.swarm.run_plan`,
the catalogue's rule: two runs, more while no two agree within 0.1 %, up to four); ``--restarts
N`` makes exactly N.  A result that no second run confirms says so in a warning (text and
JSON ``warnings``).  The time estimate (measured on the spot; beyond the limit refused
unless ``--force``) and a line per finished run go to stderr; Ctrl-C (or SIGTERM) prints
the best design found so far and exits 130 (143).  With ``--event``, the optimum's event
metrics are reported beside S0's, whether or not a constraint names them.
"""

from __future__ import annotations

import shlex
import sys
import time
from dataclasses import replace
from pathlib import Path

from lti.app.policy import refuse
from lti.errors import InputError
from lti.road import DEFAULT_N1
from lti.swarm import PSOOptions, TuningInterrupted, confirmed, optimize, run_plan, runs_text

from ..progress import progress_line
from . import common
from .cmd_check import SIMULATE_NOTE, objective_of
from .common import emit, layout_of, scenario_of, suspension_of, vehicle_lines
from .parsing import constraints_of, parse_bounds, parse_fluid

__all__ = ["cmd_optimize", "plan_of", "names_of", "simulate_command", "OPTIONS"]


def plan_of(args) -> tuple[int, int]:
    """``(restarts, max_restarts)``: exactly ``--restarts N`` runs, or without it the
    catalogue's rule (:func:`lti.swarm.run_plan`: until two runs agree)."""
    return run_plan() if args.restarts is None else (args.restarts, args.restarts)


def _stderr(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


class _Watch:
    """The estimate (refused beyond its limit unless ``--force``) and a line per finished
    run on stderr (as ``catalogue`` shows them)."""

    def __init__(self, args, opts: PSOOptions, plan: tuple[int, int]):
        self.args, self.opts, self.plan = args, opts, plan
        self.t0 = time.perf_counter()
        self.js: list[float] = []

    def estimate(self, est) -> None:
        refuse(est, self.args.force, "lower the particles, iterations or restarts")
        first, most = self.plan
        more = (f", up to about {est.value * most / first:.0f} s if the runs disagree"
                if most > first else "")
        _stderr(f"optimize: {runs_text(self.plan)} of {self.opts.particles} particles x "
                f"{self.opts.iterations} iterations: {est.describe()}{more}; limit "
                f"{est.limit:g} s")
        self.t0 = time.perf_counter()

    def run(self, done: int, result) -> None:
        self.js.append(result.f if result.violation == 0 else float("inf"))
        first, most = self.plan
        if done < first:
            total, state = first, ""
        elif confirmed(self.js):
            total, state = done, ": two runs agree"
        elif done < most:
            total, state = done + 1, ": no two runs agree yet, one more"
        else:
            total, state = done, ": no two runs agree" if most > 1 else ""
        feasible = "" if result.violation == 0 else " (infeasible)"
        if not self.args.json:
            _stderr(progress_line(done, total, time.perf_counter() - self.t0,
                                  f"run {done} (seed {self.args.seed + done - 1}): "
                                  f"J = {result.f:.6g}{feasible}{state}"))


#: The options the results' warnings name.
OPTIONS = {n: f"--{n}" for n in ("restarts", "iterations", "bounds", "duration")}


def names_of(args, scenario) -> dict:
    """How the command line names its inputs, for the result's text and echo
    (:attr:`lti.swarm.OptimizedLayout.names`): the vehicle lines, the options, ``--fluid``
    as typed, where to go beyond the linear model's range."""
    loads = scenario.loads
    if scenario.single:  # one car: described without its file's name
        loads = (replace(loads[0], name=""),)
    return {"vehicle": vehicle_lines(args, loads), "options": OPTIONS,
            "fluid": getattr(args, "fluid", None),
            "simulate_note": SIMULATE_NOTE,
            "flight": "halfcar event --fluid simulates the flight"}


def simulate_command(args, res) -> str:
    """The ``halfcar simulate`` line that checks the optimum on the first case (values in
    full precision, the same car, road, speed and fluid devices)."""
    def values(strut) -> str:
        return ",".join(f"{k}={x!r}" for k, x in strut.as_dict().items())

    ld, cond = res.problem.cases[0]
    argv = ["halfcar", "simulate", "--layout", res.problem.network.expression, "--front",
            values(res.front), "--rear", values(res.rear), "--road", cond.road.name,
            "--speed", repr(cond.speed), "--fluid", args.fluid]
    files = args.vehicle if isinstance(args.vehicle, list) else [args.vehicle]
    vehicle_file = next((f for f in files if f and Path(f).stem == ld.name), files[0])
    if vehicle_file:
        argv += ["--vehicle", vehicle_file]
    if args.kt is not None:
        argv += ["--kt", repr(args.kt)]
    if args.n1 != DEFAULT_N1:
        argv += ["--n1", repr(args.n1)]
    if args.independent:
        argv.append("--independent")
    if res.problem.scenario.coherence is not None:  # a full car's tracks
        argv += ["--coherence", str(res.problem.scenario.coherence).replace("constant ", "")]
    parts = res.suspension.anti_roll_struts()
    if parts:  # the tuned anti-roll networks, as check's --anti-roll takes them
        argv += ["--anti-roll", next(iter(parts.values())).network.expression]
        argv += [a for ax, s in parts.items() for a in (f"--anti-roll-{ax}", values(s))]
    return " ".join(shlex.quote(a) for a in argv)


def _named(args, res, names: dict):
    """The result with the command line's names (and its re-check line with ``--fluid``)."""
    res = res.named(**names)
    return res.named(recheck=simulate_command(args, res)) if args.fluid is not None else res


def cmd_optimize(args) -> int:
    scenario = scenario_of(args)
    net = layout_of(args.layout).network
    if args.fluid is not None and not net.inerters:
        raise InputError(f"--fluid is given, but the network {net.expression!r} has no "
                         "inerter")
    model = _model(args.fluid)
    try:
        opts = PSOOptions(particles=args.particles, iterations=args.iterations)
    except ValueError as e:
        raise InputError(f"--{e}") from None
    plan = plan_of(args)
    watch = _Watch(args, opts, plan)
    start = suspension_of(args) if (args.front or args.rear) else None
    names = names_of(args, scenario)
    save = common.checked_output(args.save, (".toml",), "--save", args=args)
    try:
        res = optimize(args.layout, scenario, objective=objective_of(args),
                       constraints=constraints_of(args, args.point),
                       bounds=parse_bounds(args.bounds), model=model, options=opts,
                       seed=args.seed, restarts=plan[0], max_restarts=plan[1],
                       same_front_rear=args.same_front_rear, start=start,
                       baseline=common.baseline_of(args), on_estimate=watch.estimate,
                       on_run=watch.run, anti_roll=common.anti_roll_of(args))
    except TuningInterrupted as e:
        if e.best is None:
            raise type(e.interrupt)(f"{e}, before any design met the constraints") from None
        emit(_named(args, e.best, names), args)
        raise type(e.interrupt)(f"{e}: the best design found so far is printed above "
                                "(not an optimum)") from None
    emit(_named(args, res, names), args)
    common.save_design(save, res.suspension, args)
    return 0


def _model(fluid: str | None):
    """The model strategy of ``--fluid``: exact without it, else the linearisation."""
    from lti.problem import EXACT  # lazy: light

    spec = parse_fluid(fluid, default=None)
    if spec is None:
        return EXACT
    # lazy: the fluid-aware tuning (nonlinear core and simulator constants) only with --fluid
    from nonlinear.fluid_inerter import DEFAULT_VEPS
    from nonlinear.fluid_tuning import LinearisedFluid  # lazy: as above

    return LinearisedFluid(spec, veps=DEFAULT_VEPS)
