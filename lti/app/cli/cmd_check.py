"""``halfcar check``: exact RMS, ISO 2631-1 comfort and J of one design.

The numbers are :func:`lti.assessment.evaluate`'s (one :class:`~lti.assessment.Assessment`);
this module turns the options into its arguments and prints the result.  The exit status
is 0 when every constraint checked is met and 1 when one is not (2 for bad input, as
every command).

``check --fluid``: the inerters are fluid inerters, replaced by their statistical
(Gaussian-closure) linearisation (:func:`nonlinear.fluid_assessment.evaluate_fluid`, with
the simulator's friction regularisation, so the figures predict ``halfcar simulate``); the
linearised design is an ordinary linear strut (each inerter with its equivalent damper in
parallel, :func:`nonlinear.linearise.equivalent_struts`), so every output and J come from
the same exact solver as without ``--fluid``.
"""

from __future__ import annotations

import math

from lti import outputs
from lti.assessment import ROAD_HOLDING, Assessment, evaluate
from lti.errors import InputError
from lti.model import OUTPUTS
from lti.modes import BODY_DOFS, BODY_MODE_SHARE, MODE_KINDS

from .common import (
    cases_of,
    design_of,
    emit_json,
    events_of,
    inputs_of,
    print_static,
    static_json,
    vehicle_lines,
)
from .parsing import constraints_of, parse_fluid, parse_objective

__all__ = ["cmd_check", "assess", "objective_of", "profile_rows", "CASE_COLUMNS",
           "print_modes", "print_body_modes", "print_constraints", "print_events",
           "print_range_warnings", "fluid_source", "modes_json", "body_modes_json",
           "constraints_json", "events_json", "range_warnings_json", "exit_status",
           "SIMULATE_NOTE"]

#: Outputs shown per case of a profile (besides J); the JSON holds all of check's.
CASE_COLUMNS = ("body_acc", "pitch_acc", "travel_max", "tire_load_max", "comfort_av")


def objective_of(args) -> dict:
    """``{output: weight}`` from ``--weights`` (if given) or ``--objective``."""
    if args.weights is not None:
        return parse_objective(args.weights, args.point, "--weights")
    return parse_objective(args.objective, args.point)


def assess(args, cases: dict, design) -> Assessment:
    """The assessment of one design with the options: :func:`lti.assessment.evaluate`, or
    with ``--fluid`` :func:`nonlinear.fluid_assessment.evaluate_fluid`.

    The constraints are the search commands' (:func:`lti.app.cli.parsing.constraints_of`,
    by default the static stiffness 10-100 kN/m): ``check`` says whether the design meets
    them.
    """
    _, net, front, rear = design
    kw = dict(weights=objective_of(args), travel=args.travel, point=args.point,
              independent=args.independent, constraints=constraints_of(args, args.point),
              events=events_of(args), **cases)
    if args.fluid is None:
        return evaluate(front, rear, **kw)
    # lazy: the nonlinear core only with --fluid
    from nonlinear.fluid_assessment import evaluate_fluid
    from nonlinear.fluid_inerter import DEFAULT_VEPS  # lazy: as above
    from nonlinear.linearise import LinearisationError  # lazy: as above

    if not net.inerters:
        raise InputError(f"--fluid is given, but the network {net.expression!r} has no "
                         "inerter")
    try:
        return evaluate_fluid(front, rear, parse_fluid(args.fluid), veps=DEFAULT_VEPS, **kw)
    except LinearisationError as e:
        raise InputError(f"--fluid: {e}") from None


#: Where to go when the linear model is out of its range (after the range warnings).
SIMULATE_NOTE = ("halfcar simulate integrates the design's nonlinear (fluid) inerters on this "
                 "road, with the same two-sided tyre and no stops; halfcar event --fluid "
                 "simulates a wheel leaving the road and the bump stops over a discrete "
                 "obstacle")


def modes_json(modes) -> list[dict]:
    """Each mode's kind, damping ratio and kinetic-energy shares, with its frequency (Hz at
    this edge) when it oscillates or its time constant (s) when it is real (a relaxation;
    ``null`` for a zero eigenvalue, which never decays)."""
    out = []
    for i, kind in enumerate(modes.kind):
        when = ({"frequency": float(modes.omega[i]) / (2 * math.pi)} if modes.oscillatory[i]
                else {"time_constant": float(modes.time_constant[i])})
        out.append({**when, "damping_ratio": float(modes.zeta[i]), "kind": kind,
                    "shares": dict(zip(MODE_KINDS, modes.shares[i].tolist()))})
    return out


def body_modes_json(modes) -> dict:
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
    for dof in BODY_DOFS:
        j = modes.body_mode(dof)
        out[dof] = ({"frequency": 0.0, "damping_ratio": 1.0, "share": 0.0, "mode": None,
                     "kind": None}
                    if j is None else
                    {"frequency": float(modes.omega[j]) / (2 * math.pi),
                     "damping_ratio": float(modes.zeta[j]),
                     "share": float(modes.shares[j, MODE_KINDS.index(dof)]), "mode": j,
                     "kind": modes.kind[j]})
    j = modes.least_damped_body_mode()
    cands = [int(i) for i in modes.body_involved()]
    out["least_damped"] = (
        {"frequency": 0.0, "damping_ratio": 1.0, "shares": dict.fromkeys(BODY_DOFS, 0.0),
         "mode": None, "kind": None, "candidates": cands}
        if j is None else
        {"frequency": float(modes.omega[j]) / (2 * math.pi),
         "damping_ratio": float(modes.zeta[j]),
         "shares": {d: float(modes.shares[j, MODE_KINDS.index(d)]) for d in BODY_DOFS},
         "mode": j, "kind": modes.kind[j], "candidates": cands})
    return out


def range_warnings_json(a: Assessment) -> list[dict]:
    """Each case and axle where the linear model is out of its range
    (:attr:`lti.assessment.Assessment.range_warnings`), SI."""
    return [{"case": w.case, "axle": w.axle, "output": w.output, "value": w.value,
             "limit": w.limit, "message": w.message} for w in a.range_warnings]


def print_range_warnings(a: Assessment) -> None:
    """One ``warning:`` line per case and axle out of the linear model's range, then where
    to go (:data:`SIMULATE_NOTE`)."""
    warnings = a.range_warnings
    for w in warnings:
        print(f"warning: {w.message}")
    if warnings:
        print(f"  {SIMULATE_NOTE}")


def exit_status(a: Assessment) -> int:
    """0 when every constraint is met, 1 when one is not (as linters and ``diff`` do)."""
    return 0 if a.feasible else 1


def constraints_json(a: Assessment) -> list[dict]:
    """Each constraint's status: its text, the design's worst value, the limit (SI)."""
    return [{"constraint": str(c.constraint), "value": c.value, "limit": c.limit,
             "unit": c.unit, "met": c.met} for c in a.constraints]


def events_json(a: Assessment) -> dict:
    """``{"events": {"events": [...], "values": {output: {"design", "S0"}}}}``, or ``{}``
    without road events."""
    if not a.events:
        return {}
    return {"events": {"events": [e.as_dict() for e in a.events],
                       "values": {k: {"design": v, "S0": a.event_baseline[k]}
                                  for k, v in a.event_values.items()}}}


def print_events(a: Assessment) -> None:
    """The event outputs of the design beside S0's."""
    if not a.events:
        return
    print(f"road events ({len(a.events)}; the worst over them; each over its measurement "
          "period, as halfcar event: 0 to "
          + ", ".join(f"{e.duration:.4g} s" for e in a.events) + "):")
    for name in outputs.names(("event",), 0.0):
        if name not in a.event_values:
            continue
        v, b = a.event_values[name], a.event_baseline[name]
        if name == "event_settling_time" and not math.isfinite(v):
            print(f"  {name:<28}{'s':<9}{'not settled in the window':>24} (S0 {b:.5g} s)")
            continue
        change = f" {100 * (v / b - 1):>8.1f}%" if b and math.isfinite(b * v) else ""
        print(f"  {name:<28}{outputs.unit(name):<9}{v:>12.5g}{b:>12.5g}{change}")
    unload = [a.event_values.get(f"event_unload_ratio_{ax}", 0) for ax in ("front", "rear")]
    if max(unload) > 1:
        print("  a wheel leaves the road (unload ratio above 1): past that instant the "
              "linear model's numbers are not physical (halfcar event --fluid simulates the "
              "flight)")


def _zeta_text(zeta: float) -> str:
    """A damping ratio to two significant digits (0.015, not 0.01)."""
    return f"{zeta:.2g}" if abs(zeta) < 0.1 else f"{zeta:.2f}"


def _mode_text(m: dict, body: tuple = ()) -> str:
    if "frequency" in m:
        shares = ", ".join(f"{d} {100 * m['shares'][d]:.0f} %" for d in BODY_DOFS)
        mark = f" (body: {shares})" if body else ""
        return f"{m['kind']} {m['frequency']:.3g} Hz, zeta {_zeta_text(m['damping_ratio'])}{mark}"
    tau = m["time_constant"]
    if not math.isfinite(tau):
        return f"{m['kind']} drift (a zero eigenvalue: no static stiffness holds it)"
    grows = " growing" if m["damping_ratio"] < 0 else ""
    return f"{m['kind']}{grows} relaxation, time constant {tau:.3g} s"


def print_modes(modes, prefix: str = "modes") -> None:
    """One line: each mode's kind with its frequency (Hz) and damping ratio, or, for a real
    mode, its time constant (s); a mode that involves the body (a candidate of the least
    damped body mode, :mod:`lti.modes`) with the body's shares of its kinetic energy."""
    body = {int(i) for i in modes.body_involved()}
    print(f"{prefix}: " + "; ".join(_mode_text(m, (i,) if i in body else ())
                                    for i, m in enumerate(modes_json(modes))))


#: Who holds a mode's kinetic energy, by its label (to say why a body mode is labelled so).
_HOLDER = {"bounce": "bounce holds", "pitch": "pitch holds", "internal": "the inerters hold",
           "wheel_front": "the front wheel holds", "wheel_rear": "the rear wheel holds"}


def _why(modes, j: int, kind: str) -> str:
    """``; labelled internal above: the inerters hold 55 %``."""
    return (f"; labelled {kind} above: {_HOLDER[kind]} "
            f"{100 * modes.shares[j, MODE_KINDS.index(kind)]:.0f} %")


def _body_mode_text(modes, m: dict, dofs: tuple) -> str:
    """``bounce 0.587 Hz, zeta 0.015 (bounce 28 %; labelled internal above: ...)``; for a
    mode that is both body modes, ``bounce and pitch are one mode, ...``."""
    shares = ", ".join(f"{d} {100 * modes.shares[m['mode'], MODE_KINDS.index(d)]:.0f} %"
                       for d in dofs)
    kind = m["kind"]
    why = "" if kind in dofs and len(dofs) == 1 else _why(modes, m["mode"], kind)
    head = dofs[0] if len(dofs) == 1 else " and ".join(dofs) + " are one mode,"
    return (f"{head} {m['frequency']:.3g} Hz, zeta {_zeta_text(m['damping_ratio'])} "
            f"({shares}{why})")


def _least_damped_text(modes, body: dict) -> str:
    """``least damped body mode: 0.552 Hz, zeta 0.043 (bounce 22 %, pitch 15 %; labelled
    internal above: ...)``, or ``..., the bounce mode`` when it is one of those."""
    m = body["least_damped"]
    if m["mode"] is None:
        return "no mode involves the body (overdamped: body_damping_ratio taken as 1)"
    same = [d for d in BODY_DOFS if body[d]["mode"] == m["mode"]]
    head = (f"least damped body mode: {m['frequency']:.3g} Hz, zeta "
            f"{_zeta_text(m['damping_ratio'])}")
    if same:
        return f"{head}, the {' and the '.join(same)} mode"
    shares = ", ".join(f"{d} {100 * m['shares'][d]:.0f} %" for d in BODY_DOFS)
    why = "" if m["kind"] in BODY_DOFS else _why(modes, m["mode"], m["kind"])
    return f"{head} ({shares}{why})"


def print_body_modes(modes, prefix: str = "body modes") -> None:
    """One line: the body's bounce and pitch modes (the outputs ``bounce_frequency`` ...),
    each with its share of the kinetic energy in that motion and, when the ``modes:`` line
    labels it otherwise, why (a mode that is both is said to be one); then the least damped
    body mode (the output ``body_damping_ratio``)."""
    body = body_modes_json(modes)
    parts, done = [], set()
    for dof in BODY_DOFS:
        m = body[dof]
        if m["mode"] is None:
            parts.append(f"{dof} does not oscillate (overdamped: damping ratio taken as 1)")
        elif m["mode"] not in done:
            done.add(m["mode"])
            dofs = tuple(d for d in BODY_DOFS if body[d]["mode"] == m["mode"])
            parts.append(_body_mode_text(modes, m, dofs))
    parts.append(_least_damped_text(modes, body))
    print(f"{prefix}: " + "; ".join(parts) + "; the bounce (pitch) mode is the one with the "
          "largest bounce (pitch) share of the kinetic energy, the least damped body mode "
          f"(body_damping_ratio) the least damped of those with at least "
          f"{100 * BODY_MODE_SHARE:.0f} % in bounce or pitch; the springs-only ride "
          "frequencies leave the inerters out")


def print_constraints(a: Assessment, where: str = "") -> None:
    """One line per constraint: met or NOT MET, with the design's (worst) value."""
    for c in a.constraints:
        unit = "" if c.unit == "-" else f" {c.unit}"
        print(f"constraint {c.constraint}: {'met' if c.met else 'NOT MET'} (the design "
              f"has {c.value:.5g}{unit}{where})")


def profile_rows(a: Assessment) -> list[dict]:
    """One row per condition and load of an assessment on a profile: the road, speed,
    normalised share, load, every output of the case (SI) and the case's J (normalised by
    S0 on that case)."""
    return [{"road": c.condition.road.name or c.condition.road.gq0, "speed": c.condition.speed,
             "share": c.share, "condition": c.condition.label,
             "load": c.load.name or "vehicle", **c.values, "J": c.J} for c in a.cases]


def _check_profile(args, cases: dict) -> int:
    """``check`` on an operating profile: one row per condition and load, and the
    aggregate (each case's J normalised by S0 on that case)."""
    design = design_of(args)
    _, net, front, rear = design
    a = assess(args, cases, design)
    problem = a.problem
    # Static quantities and modes of the design as given (a fluid inerter's linearised
    # damping changes neither the static stiffness nor, per condition, one set of modes).
    if args.json:
        emit_json({"conditions": profile_rows(a),
                   "aggregate": {"J": a.J, "method": problem.aggregate},
                   "loads": [{"load": ld.load.name or "vehicle", "static": static_json(ld.static),
                              "modes": modes_json(ld.modes),
                              "body_modes": body_modes_json(ld.modes)} for ld in a.loads],
                   "constraints": constraints_json(a), "warnings": range_warnings_json(a),
                   **events_json(a),
                   "inputs": inputs_of(args, "check", problem.loads[0].vehicle, design,
                                       weights=problem.weights, travel=args.travel,
                                       point=args.point, fluid=args.fluid,
                                       profile=problem.describe())})
        return exit_status(a)
    print(f"layout {args.layout}  network {net.expression}")
    print(f"front {front.as_dict()}")
    print(f"rear  {rear.as_dict()}")
    print("\n".join(vehicle_lines(args, problem.loads)))
    raw = [c.share for c in problem.conditions]
    lraw = [ld.share for ld in problem.loads]
    print(f"profile: {len(problem.conditions)} condition(s) x {len(problem.loads)} load(s); "
          f"shares normalised to sum 1 (conditions given {', '.join(f'{s:g}' for s in raw)}"
          + (f"; loads given {', '.join(f'{s:g}' for s in lraw)}" if len(lraw) > 1 else "")
          + "; a case's share is the product); "
          + ("linearised fluid inerters; " if args.fluid is not None else "")
          + "J of each case normalised by S0 on that case")
    print_cases(a)
    print_range_warnings(a)
    for ld in a.loads:
        print(f"load {ld.load.name or 'vehicle'}:")
        print_static(static_json(ld.static))
        ideal = "" if args.fluid is None else " (ideal inerters)"
        print_modes(ld.modes, f"modes{ideal}")
        print_body_modes(ld.modes, f"body modes{ideal}")
    print_events(a)
    print_constraints(a, ", worst case")
    label = "share-weighted mean" if problem.aggregate == "mean" else "worst case"
    print(f"J ({label} over the cases, S0 = 1 on each): {a.J:.4f}")
    return exit_status(a)


def print_cases(a: Assessment) -> None:
    """The table of a profile's cases: condition, load, share, J and :data:`CASE_COLUMNS`."""
    head = ["condition", "load", "share", "J", *CASE_COLUMNS]
    print("  ".join(f"{h:>13}" for h in head))
    for r in profile_rows(a):
        print("  ".join([f"{r['condition']:>13}", f"{r['load']:>13}", f"{r['share']:>13.4g}",
                         f"{r['J']:>13.4f}"] + [f"{r[n]:>13.5g}" for n in CASE_COLUMNS]))


def _fluid_json(lin, veps) -> dict:
    return {"method": "statistical linearisation (Gaussian closure)", "veps": veps,
            "iterations": lin.iterations, "residual": lin.residual,
            "devices": [{"axle": ax, "name": nm, "c1": p.c1, "c2": p.c2, "f0": p.f0,
                         "c_eq": float(lin.c_eq[k]), "sigma_v": float(lin.sigma_v[k]),
                         "sigma_force": float(lin.sigma_force[k]),
                         "friction_share": float(lin.friction_share[k]),
                         "force_ratio": float(lin.force_ratio[k]),
                         "friction_dominated": bool(lin.friction_dominated[k])}
                        for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid))],
            "warnings": list(lin.warnings)}


def _print_fluid(lin, veps, args_fluid: str) -> None:
    print(f"fluid inerters ({args_fluid}) by statistical linearisation (Gaussian closure; "
          f"friction f0 tanh(v / {veps * 1e3:g} mm/s) as in `simulate`): converged in "
          f"{lin.iterations} iterations; the RMS below are linearised")
    print(f"{'device':<10}{'c1 N s2/m2':>12}{'c2 N s/m':>11}{'f0 N':>8}{'sigma_v m/s':>13}"
          f"{'c_eq N s/m':>12}{'friction':>10}{'f0/sigma_F':>12}")
    for k, ((ax, nm), p) in enumerate(zip(lin.devices, lin.fluid)):
        print(f"{ax + ' ' + nm:<10}{p.c1:>12.4g}{p.c2:>11.4g}{p.f0:>8.3g}"
              f"{lin.sigma_v[k]:>13.4g}{lin.c_eq[k]:>12.4g}{lin.friction_share[k]:>10.2f}"
              f"{lin.force_ratio[k]:>12.3g}")
    print("  friction: the seal friction's share of c_eq; f0/sigma_F: f0 over the RMS of "
          "the device's other (inertial and viscous) force; a device with a friction share "
          "above 0.5 and f0/sigma_F above 0.1 is friction-dominated, where the Gaussian "
          "linearisation is least reliable (reports/linearisation.md)")
    for w in lin.warnings:
        print(f"warning: {w}")


def fluid_source(text: str) -> str:
    """Where the devices' parameters come from, in a few words."""
    t = text.strip()
    if t == "geometry":
        return "geometry: eqs 14 and 21 from each inerter's b, f0 = 30 N"
    if t == "table4":
        return "table4: the nearest row of the paper's Table 4"
    return f"{t}; the names not given from the geometry"


def cmd_check(args) -> int:
    cases = cases_of(args)
    if "conditions" in cases:
        return _check_profile(args, cases)
    road = cases["road"]
    design = design_of(args)
    a = assess(args, cases, design)
    vehicle = a.cases[0].load.vehicle
    lin = getattr(a, "linearisation", None)
    r, base, verdict = a.values, a.baseline, a.comfort
    J, pen = a.weighted_term, a.travel_penalty
    weights = objective_of(args)
    (state,) = a.loads
    if args.json:
        shown = outputs.solved_columns(args.point) + ROAD_HOLDING
        out = {**{k: r[k] for k in shown}, "J": a.J,
               "J_terms": {"weighted": J, "travel_penalty": pen},
               "comfort": {"a_v": verdict.a_v, "bands": list(verdict.bands),
                           "factors": verdict.factors},
               "static": static_json(state.static), "modes": modes_json(state.modes),
               "body_modes": body_modes_json(state.modes),
               "constraints": constraints_json(a), "warnings": range_warnings_json(a),
               **events_json(a)}
        if lin is not None:
            out["fluid"] = _fluid_json(lin, a.veps)
        out["inputs"] = inputs_of(args, "check", vehicle, design, road, weights=weights,
                                  travel=args.travel, point=args.point, fluid=args.fluid)
        emit_json(out)
        return exit_status(a)
    _, net, front, rear = design
    print(f"layout {args.layout}  network {net.expression}")
    print(f"front {front.as_dict()}")
    print(f"rear  {rear.as_dict()}")
    print("\n".join(vehicle_lines(args)))
    print(f"road {road.name} (G_q(n0) = {road.gq0:.3g} m^3, n1 = {road.n1} 1/m), "
          f"speed {args.speed:g} m/s, kt = {vehicle.front_tire_stiffness:g} / "
          f"{vehicle.rear_tire_stiffness:g} N/m, "
          f"{'independent inputs' if args.independent else 'wheelbase delay'}")
    if lin is not None:
        _print_fluid(lin, a.veps, fluid_source(args.fluid))
    print(f"{'output':<16}{'unit':<9}{'RMS':>12}{'S0':>12}{'change':>9}")
    for k in outputs.solved_columns(args.point):
        print(f"{k:<16}{outputs.unit(k):<9}{r[k]:>12.5g}{base[k]:>12.5g}"
              f" {100 * (r[k] / base[k] - 1):>8.1f}%")
    for ax in ("front", "rear"):
        ratio, lift = r[f"tire_load_ratio_{ax}"], r[f"lift_off_{ax}"]
        print(f"road holding {ax:<5}: RMS dynamic / static wheel load {ratio:.4f} (S0 "
              f"{base[f'tire_load_ratio_{ax}']:.4f}), lift-off probability "
              + ("below 1e-12" if lift < 1e-12 else f"{lift:.3g}"))
    print_range_warnings(a)
    print_static(static_json(state.static))
    print_modes(state.modes)
    print_body_modes(state.modes)
    print_events(a)
    print_constraints(a)
    where = f"point {args.point:g} m ahead of the CG" if args.point is not None else "the CG"
    print(f"ISO 2631-1 comfort at {where}: a_v = {verdict.a_v:.3g} m/s^2 "
          f"(k_z = 1, k_ry = {verdict.factors['ry']:g} m/rad): {' / '.join(verdict.bands)}")
    label = "eq 24" if set(weights) <= set(OUTPUTS) else "weighted"
    print(f"J ({label}, normalised so S0 = 1): {J:.4f}"
          + (f"  + travel penalty {pen:.4f} = {J + pen:.4f}" if args.travel == "penalty"
             else ""))
    return exit_status(a)
