"""``halfcar optimize``: tune a layout by PSO on eq (24) or any weighted objective.

``--fluid`` tunes with the fluid inerters in the loop: the objective is J of the
statistical linearisation, batched over the swarm
(:func:`nonlinear.fluid_tuning.tune_with_fluid`); each particle's devices follow its own
``b`` (``geometry``: eqs 14 and 21 with the default oil and geometry; ``table4``: the
nearest Table 4 row; ``c1=..,c2=..,f0=..``: those values, the names not given derived
from the geometry as ``simulate`` does; f0 = 30 N unless given).

Runs: without ``--restarts`` the PSO runs until two runs agree (:func:`lti.swarm.run_plan`,
the catalogue's rule: two runs, more while no two agree within 0.1 %, up to four); ``--restarts
N`` makes exactly N.  A result that no second run confirms says so in a warning (text and
JSON ``warnings``).  The time estimate (measured on the spot) and a line per finished run go
to stderr; Ctrl-C (or SIGTERM) prints the best design found so far and exits 130 (143).
With ``--event``, the optimum's event metrics are reported beside S0's (the
:func:`lti.assessment.evaluate` of ``check --event``), whether or not a constraint names
them.
"""

from __future__ import annotations

import shlex
import sys
import time
from pathlib import Path

import numpy as np

from lti import outputs
from lti.assessment import evaluate, range_warnings_of
from lti.errors import InputError
from lti.road import DEFAULT_N1
from lti.static import static_response
from lti.swarm import (
    AGREE,
    PSOOptions,
    TuningInterrupted,
    confirmed,
    optimize_layout,
    run_plan,
)

from ..progress import progress_line
from .cmd_check import SIMULATE_NOTE, events_json, objective_of, print_events
from .common import (
    cases_of,
    design_of,
    emit_json,
    events_of,
    inputs_of,
    layout_of,
    print_static,
    static_json,
    vehicle_lines,
)
from .parsing import constraints_of, parse_bounds, parse_fluid

__all__ = ["cmd_optimize", "case_rows", "plan_of", "simulate_command"]


def _start(args, net):
    if not (args.front or args.rear):
        return None
    _, _, front, rear = design_of(args)
    return front, rear


def plan_of(args) -> tuple[int, int]:
    """``(restarts, max_restarts)``: exactly ``--restarts N`` runs, or without it the
    catalogue's rule (:func:`lti.swarm.run_plan`: until two runs agree)."""
    return run_plan() if args.restarts is None else (args.restarts, args.restarts)


def _stderr(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


class _Watch:
    """The estimate and a line per finished run on stderr (as ``catalogue`` shows them)."""

    def __init__(self, args, opts: PSOOptions, plan: tuple[int, int]):
        self.args, self.opts, (self.first, self.most) = args, opts, plan
        self.t0 = time.perf_counter()
        self.js: list[float] = []

    def runs_text(self) -> str:
        n = self.first
        return (f"{n} run(s)" if n == self.most else
                f"{n} to {self.most} runs (until two agree within {100 * AGREE:g} %)")

    def estimate(self, est) -> None:
        more = (f", up to about {est.value * self.most / self.first:.0f} s if the runs "
                "disagree" if self.most > self.first else "")
        _stderr(f"optimize: {self.runs_text()} of {self.opts.particles} particles x "
                f"{self.opts.iterations} iterations: {est.describe()}{more}; limit "
                f"{est.limit:g} s")
        self.t0 = time.perf_counter()

    def run(self, done: int, result) -> None:
        self.js.append(result.f if result.violation == 0 else float("inf"))
        if done < self.first:
            total, state = self.first, ""
        elif confirmed(self.js):
            total, state = done, ": two runs agree"
        elif done < self.most:
            total, state = done + 1, ": no two runs agree yet, one more"
        else:
            total, state = done, ": no two runs agree" if self.most > 1 else ""
        feasible = "" if result.violation == 0 else " (infeasible)"
        if not self.args.json:
            _stderr(progress_line(done, total, time.perf_counter() - self.t0,
                                  f"run {done} (seed {self.args.seed + done - 1}): "
                                  f"J = {result.f:.6g}{feasible}{state}"))


def _run(args, name, net, kw, opts, spec, watch):
    kwargs = dict(objective_kwargs=kw, options=opts, seed=args.seed,
                  bounds=parse_bounds(args.bounds), same_front_rear=args.same_front_rear,
                  start=_start(args, net), restarts=watch.first, max_restarts=watch.most,
                  force=args.force, on_estimate=watch.estimate, on_run=watch.run)
    if spec is None:
        return optimize_layout(name or net, **kwargs)
    # lazy: the fluid-aware tuning (nonlinear core and simulator constants) only with --fluid
    from nonlinear.fluid_inerter import DEFAULT_VEPS
    from nonlinear.fluid_tuning import tune_with_fluid  # lazy: only with --fluid

    return tune_with_fluid(name or net, spec, veps=DEFAULT_VEPS, **kwargs)


def _linearised(args, res, spec):
    """The statistical linearisation of the result on the first case (``--fluid``)."""
    if spec is None:
        return None, None
    from nonlinear.fluid_inerter import DEFAULT_VEPS  # lazy: only with --fluid
    from nonlinear.linearise import linearise  # lazy: only with --fluid

    ld, c = res.problem.cases[0]
    try:
        lin = linearise(ld.vehicle, res.front, res.rear, spec, c.road, c.speed,
                        independent=args.independent, veps=DEFAULT_VEPS)
    except ValueError as e:
        raise InputError(f"--fluid: the optimum's {e}") from None
    return lin, DEFAULT_VEPS


def case_rows(p, x) -> list[dict]:
    """J and the RMS of the design ``x`` (front then rear values) on every case of the
    problem ``p``'s profile (SI)."""
    ev = p.evaluate(np.asarray(x, dtype=float)[None])
    out = []
    for k, ((ld, c), share) in enumerate(zip(p.cases, p.shares)):
        out.append({"road": c.road.name or c.road.gq0, "speed": c.speed, "share": float(share),
                    "condition": c.label, "load": ld.name or "vehicle",
                    "J": float(ev.cases[0, k]),
                    **{n: float(ev.values[0, k, i]) for i, n in enumerate(p.outputs)}})
    return out


def _fluid_json(lin, veps) -> dict:
    return {"method": "statistical linearisation (Gaussian closure)", "veps": veps,
            "iterations": lin.iterations,
            "devices": [{"axle": ax, "name": nm, "c1": p.c1, "c2": p.c2, "f0": p.f0,
                         "c_eq": float(lin.c_eq[k]), "sigma_v": float(lin.sigma_v[k]),
                         "friction_dominated": bool(lin.friction_dominated[k])}
                        for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid))],
            "warnings": list(lin.warnings)}


def cmd_optimize(args) -> int:
    cases = cases_of(args)
    name, net = layout_of(args.layout)
    if args.fluid is not None and not net.inerters:
        raise InputError(f"--fluid is given, but the network {net.expression!r} has no "
                         "inerter")
    spec = parse_fluid(args.fluid, default=None)
    weights = objective_of(args)
    try:
        opts = PSOOptions(particles=args.particles, iterations=args.iterations)
    except ValueError as e:
        raise InputError(f"--{e}") from None
    kw = dict(**cases, weights=weights, travel=args.travel, independent=args.independent,
              point=args.point, constraints=constraints_of(args, args.point),
              events=events_of(args))
    watch = _Watch(args, opts, plan_of(args))
    try:
        res = _run(args, name, net, kw, opts, spec, watch)
    except TuningInterrupted as e:
        if e.best is None:
            raise type(e.interrupt)(f"{e}, before any design met the constraints") from None
        try:
            lin, veps = _linearised(args, e.best, spec)
        except ValueError:
            lin = veps = None
        _report(args, e.best, lin, veps, spec, kw, opts, watch, interrupted=str(e))
        raise type(e.interrupt)(f"{e}: the best design found so far is printed above "
                                "(not an optimum)") from None
    lin, veps = _linearised(args, res, spec)
    _report(args, res, lin, veps, spec, kw, opts, watch)
    return 0


def _warnings(args, res, interrupted: str | None) -> list[str]:
    """What keeps the result from being a confirmed optimum."""
    if interrupted is not None:
        return [f"{interrupted}: the best design found so far, not an optimum"]
    if res.result.evaluations == 1 or res.confirmed:  # every value fixed, or two runs agree
        return []
    js = res.restarts
    if len(js) == 1:
        return [f"one run only (--restarts {args.restarts}): no second run confirms that "
                f"J = {res.J:.6g} is the optimum; without --restarts, runs are made until "
                "two agree"]
    return [f"the {len(js)} runs disagree (J from {min(js):.6g} to {max(js):.6g}; no two "
            f"within {100 * AGREE:g} %): the best found may not be the optimum; add "
            "--restarts or --iterations"]


def _range_warnings(res) -> list[str]:
    """Each case and axle where the result's figures are beyond the linear model's range
    (:func:`lti.assessment.range_warnings_of`, the rule of ``check``)."""
    p = res.problem
    ev = p.evaluate(np.asarray(res.result.x, dtype=float)[None])
    many = len(p.cases) > 1
    out = []
    for k, (ld, c) in enumerate(p.cases):
        values = {n: float(ev.values[0, k, i]) for i, n in enumerate(p.outputs)}
        label = f"{c.label} / {ld.name or 'vehicle'}"
        sag = static_response(ld.vehicle, res.front, res.rear).sag
        out += [w.message for w in range_warnings_of(ld.vehicle, values, sag, label,
                                                     f" on {label}" if many else "")]
    return out


def _events_of(res, kw, spec):
    """The :class:`lti.assessment.Assessment` of the result on the road events (the same
    computation as ``check --event``), or None without events."""
    if spec is not None or not res.problem.events:
        return None
    return evaluate(res.front, res.rear, **{**kw, "events": res.problem.events})


def _report(args, res, lin, veps, spec, kw, opts, watch, interrupted=None) -> None:
    """Print the result (text or JSON); ``interrupted``: the best design of an interrupted
    run."""
    ld, cond = res.problem.cases[0]
    vehicle, road = ld.vehicle, cond.road
    obj, pso_res = res.problem, res.result
    r = obj.rms(pso_res.x)[0]
    if not np.all(np.isfinite(r)):
        raise InputError("no design with a stationary RMS was found inside the bounds"
                         + (" (with --fluid: none whose linearisation converged)" if spec
                            else ""))
    J, pen = (float(x[0]) for x in obj.terms(pso_res.x))
    rms_d = dict(zip(obj.outputs, (float(x) for x in r)))
    spread = max(res.restarts) - min(res.restarts) if res.restarts else 0.0
    statics = [static_json(static_response(ld.vehicle, res.front, res.rear))
               for ld in obj.loads]
    static = statics[0]
    warnings = _warnings(args, res, interrupted)
    ranges = _range_warnings(res)
    events = _events_of(res, kw, spec)
    if args.json:
        out = {"layout": obj.network.expression, "front": res.front.as_dict(),
               "rear": res.rear.as_dict(), "J": pso_res.f, "rms": rms_d,
               "J_terms": {"weighted": J, "travel_penalty": pen},
               "restarts": list(res.restarts), "confirmed": bool(res.confirmed),
               "at_bounds": list(res.at_bounds),
               "static": static, "active_constraints": list(res.active),
               "warnings": warnings + ranges}
        if interrupted is not None:
            out["interrupted"] = interrupted
        if len(obj.loads) > 1:
            out["static_by_load"] = {ld.name or f"load {i + 1}": st
                                     for i, (ld, st) in enumerate(zip(obj.loads, statics))}
        if lin is not None:
            out["fluid"] = _fluid_json(lin, veps)
        if len(res.problem.cases) > 1:
            out["conditions"] = case_rows(res.problem, res.result.x)
            out["aggregate"] = {"J": pso_res.f, "method": res.problem.aggregate}
        if events is not None:
            out.update(events_json(events))
        out["inputs"] = inputs_of(args, "optimize", vehicle, None, road, layout=args.layout,
                                  weights=kw["weights"], travel=args.travel,
                                  particles=args.particles, iterations=args.iterations,
                                  seed=args.seed, restarts=watch.first,
                                  max_restarts=watch.most,
                                  same_front_rear=args.same_front_rear,
                                  bounds=parse_bounds(args.bounds), fluid=args.fluid,
                                  constraints=obj.describe()["constraints"])
        emit_json(out)
        return
    if interrupted is not None:
        print(f"{interrupted}: the best design found so far (not an optimum)")
    print(f"layout {args.layout}  network {obj.network.expression}")
    print("\n".join(vehicle_lines(args, obj.loads)))
    print(f"PSO: {opts.particles} particles x {opts.iterations} iterations x "
          f"{watch.runs_text()} from seed {args.seed}, travel condition {args.travel}, "
          + (f"road {road.name} at {cond.speed:g} m/s" if len(res.problem.cases) == 1 else
             f"{len(res.problem.conditions)} condition(s) x {len(res.problem.loads)} load(s) "
             f"({res.problem.aggregate} of J over the cases)")
          + (f", fluid inerters ({args.fluid}) by statistical linearisation" if spec else ""))
    print("front " + ", ".join(f"{k}={v:.6g}" for k, v in res.front.as_dict().items()))
    print("rear  " + ", ".join(f"{k}={v:.6g}" for k, v in res.rear.as_dict().items()))
    if lin is not None:
        for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid)):
            print(f"fluid inerter {ax} {nm}: c1={p.c1:.4g} N s^2/m^2, c2={p.c2:.4g} N s/m, "
                  f"f0={p.f0:g} N -> c_eq={lin.c_eq[k]:.4g} N s/m at sigma_v="
                  f"{lin.sigma_v[k]:.3g} m/s")
        for w in lin.warnings:
            print(f"warning: {w}")
    if len(res.problem.cases) > 1:
        print("per case (condition, load, share, J): " + "; ".join(
            f"{r['condition']} {r['load']} {r['share']:.3g} {r['J']:.4f}"
            for r in case_rows(res.problem, res.result.x)))
        print("RMS on the first case:")
    w = max(16, *(len(k) + 2 for k in obj.outputs))
    print(f"{'output':<{w}}{'unit':<9}{'value':>12}{'S0':>12}{'change':>9}")
    for k, b in zip(obj.outputs, obj.baseline[0]):
        change = f"{100 * (rms_d[k] / b - 1):>8.1f}%" if b and np.isfinite(b * rms_d[k]) \
            else ""
        print(f"{k:<{w}}{outputs.unit(k):<9}{rms_d[k]:>12.5g}{b:>12.5g}{change}")
    if obj.event_outputs:
        print("(RMS on the random road; the event_* rows: the worst over the road events, "
              "each over a window of " + ", ".join(f"{e.duration:.3g} s" for e in obj.events)
              + ")")
    print(f"J (normalised so S0 = 1{', linearised' if spec else ''}): {J:.4f}"
          + (f"  + travel penalty {pen:.4f} = {J + pen:.4f}" if args.travel == "penalty"
             else ""))
    if len(res.restarts) > 1:
        print(f"restarts: J from {min(res.restarts):.4f} to {max(res.restarts):.4f}"
              + (" (consistent)" if spread <= AGREE * min(res.restarts) else
                 f" (spread {spread:.4f}: some runs got stuck"
                 + ("; the two best agree)" if res.confirmed else ")")))
    for text in warnings if interrupted is None else ():  # an interrupt: said on top
        print(f"warning: {text}")
    for text in ranges:
        print(f"warning: {text}")
    if ranges:
        print(f"  {SIMULATE_NOTE}")
    if events is not None:
        print_events(events)
    for ld, st in zip(obj.loads, statics):
        if len(obj.loads) > 1:
            print(f"load case {ld.name or '?'}:")
        print_static(st)
    if res.at_bounds:
        print("on a bound (the bound, not the physics, decided these; widen --bounds): "
              + ", ".join(res.at_bounds))
    if res.active:
        print("constraints active at the optimum (they, not the physics, decided it): "
              + "; ".join(res.active))
    if spec is not None:
        where = " (the first case of the profile)" if len(res.problem.cases) > 1 else ""
        print(f"verify by simulation{where}: " + simulate_command(args, res, cond, ld))


def simulate_command(args, res, cond, ld) -> str:
    """The ``halfcar simulate`` line that checks the optimum on one case (values in full
    precision, the same car, road, speed and fluid devices)."""
    def values(v):
        return ",".join(f"{k}={x!r}" for k, x in v.items())

    argv = ["halfcar", "simulate", "--layout", res.problem.network.expression, "--front",
            values(res.front.as_dict()), "--rear", values(res.rear.as_dict()), "--road",
            cond.road.name, "--speed", repr(cond.speed), "--fluid", args.fluid]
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
    return " ".join(shlex.quote(a) for a in argv)
