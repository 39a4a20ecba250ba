"""``halfcar design-inerter``: design the network and its fluid inerters from their geometry.

The PSO of :func:`nonlinear.device_geometry.design_inerter` searches the network's springs
and dampers together with each inerter's device (bore, rod, helix tube diameter, helix
radius, inertance and so tube length, and the oil grade) inside manufacturable bounds, on
J of the statistical linearisation; the best design is then checked by time simulation,
its RMS with 95 % confidence intervals beside the linearised prediction.  The objective
and the operating profile are taken as ``optimize`` takes them (``--objective`` or
``--weights``; ``--profile`` or ``--road``/``--speed``, repeated ``--vehicle`` for load
cases); the simulated check runs on the first case.  The search's
time estimate is the library's own, measured on the spot before it starts (printed on
stderr); beyond its limit the command refuses unless ``--force``.  On a terminal a
progress bar on stderr follows the search over all restarts.

Only argparse and :mod:`lti.app.cli.common` are imported at module level (the command
line is built at every start-up); the nonlinear core loads when the command runs.
"""

from __future__ import annotations

import dataclasses
import math
import sys

from lti.errors import InputError

from .common import (
    COUNT,
    POSITIVE,
    SEED,
    Once,
    OnceFlag,
    add_constraint_args,
    add_design_args,
    add_profile_args,
    add_road_args,
    add_vehicle_args,
    cases_of,
    design_of,
    emit_json,
    inputs_of,
    layout_of,
    print_static,
    static_json,
    vehicle_lines,
)
from .parsing import constraints_of, parse_bounds, parse_objective, parse_range, split_list

__all__ = ["add_parsers", "cmd_design_inerter", "HELP", "restart_plan", "restart_warnings"]

HELP = "design the network and its fluid inerters (geometry, oil) together"
#: Default simulated time of the check, s.
CHECK_DURATION = 600.0


def _nonneg(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"must be a number, got {text!r}") from None
    if not (math.isfinite(v) and v >= 0):
        raise InputError(f"must be a non-negative finite number, got {text!r}")
    return v


def add_parsers(sub) -> None:
    """Add the ``design-inerter`` subparser (its options, each with help) to ``sub``."""
    p = sub.add_parser("design-inerter", help=HELP)
    add_design_args(p)
    add_vehicle_args(p, loads=True)
    add_road_args(p)
    add_profile_args(p)
    p.add_argument("--objective", default="eq24", action=Once,
                   help="eq24 or comfort, or weights on any outputs, e.g. "
                        "body_acc_wk=1,tire_load_front=0.2 (J is normalised so S0 = 1)")
    p.add_argument("--weights", default=None, action=Once,
                   help="eq (24)'s weights, e.g. w1=0.4,w2=0.2,w3=0.1,w4=0.1 (overrides "
                        "--objective)")
    p.add_argument("--travel", default="off", choices=("off", "penalty"), action=Once,
                   help="travel condition: penalty adds 10 x the relative travel excess "
                        "over S0")
    p.add_argument("--f0", default="30", action=Once,
                   help="seal friction of every device, N")
    p.add_argument("--grades", default="VG10,VG15,VG22,VG32,VG46,VG68,VG100", action=Once,
                   help="oil grades to choose from (mineral hydraulic oils, ISO VG at 40 degC)")
    p.add_argument("--bounds", default="", action=Once,
                   help="bounds of the network values, e.g. k1=10000:50000,rear.c=500:3000,"
                        "b=50:400 (SI; b bounds each device's inertance; lo = hi fixes)")
    p.add_argument("--tube", default="0.002:0.010", action=Once, metavar="LO:HI",
                   help="helix tube inner diameter range, m")
    p.add_argument("--bore", default="0.030:0.080", action=Once, metavar="LO:HI",
                   help="cylinder bore range, m (rod from 12 mm to 0.6 x bore)")
    p.add_argument("--coil-length", type=POSITIVE, default=0.25, action=Once,
                   help="largest axial length of the close-wound coil (what fits along the "
                        "strut), m")
    p.add_argument("--separate-devices", action=OnceFlag,
                   help="design the front and rear device geometry separately (default: one "
                        "device family, each axle with its own tube length)")
    add_constraint_args(p)
    p.add_argument("--particles", type=COUNT, default=40, action=Once, help="swarm size")
    p.add_argument("--iterations", type=COUNT, default=200, action=Once,
                   help="PSO iterations")
    p.add_argument("--restarts", type=COUNT, default=None, action=Once,
                   help="exactly this many independent runs from seeds seed, seed+1, ...; "
                        "the best is kept (default: runs until two agree within 0.1 %%, "
                        "2 to 4, as optimize)")
    p.add_argument("--seed", type=SEED, default=0, action=Once,
                   help="seed of the first PSO run and of the simulated check's road")
    p.add_argument("--duration", default=str(CHECK_DURATION), action=Once,
                   help="simulated time of the check after the burn-in, s (0 skips it)")
    p.add_argument("--force", action=OnceFlag,
                   help="start even when the time estimate exceeds the limit")
    p.add_argument("--json", action=OnceFlag, help="print one JSON object (SI units)")
    p.epilog = ("--front/--rear give a start design (placed as the first particle, each "
                "inerter with the paper's device).")


def _number(text: str, option: str) -> float:
    try:
        return _nonneg(text)
    except ValueError as e:
        raise InputError(f"{option} {e}") from None


def _inputs(args):
    """Everything checked before the long computation."""
    # lazy: the nonlinear core (and scipy) load only when the command runs
    from nonlinear.device_geometry import OIL_GRADES, DeviceBounds

    f0 = _number(args.f0, "--f0")
    duration = _number(args.duration, "--duration")
    grades = tuple(split_list(args.grades, "--grades"))
    bad = [g for g in grades if g not in OIL_GRADES]
    if bad or not grades:
        raise InputError(f"--grades: unknown grade {bad[0] if bad else '(none)'!r}; choose "
                         f"from {', '.join(OIL_GRADES)}")
    try:
        db = DeviceBounds(tube_diameter=parse_range(args.tube, "--tube"),
                          bore_diameter=parse_range(args.bore, "--bore"),
                          helix_length_max=args.coil_length)
    except ValueError as e:
        msg = str(e)
        raise InputError(msg if msg.startswith("--") else f"device bounds: {msg}") from None
    w = {}
    for item in (t.strip() for t in (args.weights or "").split(",") if t.strip()):
        k, sep, v = item.partition("=")
        if not sep or k.strip() not in ("w1", "w2", "w3", "w4"):
            raise InputError(f"--weights: expected w1..w4=value, got {item!r}")
        w[k.strip()] = _number(v, f"--weights {k.strip()}")
    if args.weights is not None and not w:
        raise InputError("--weights must not be empty: give w1..w4=value")
    return f0, duration, grades, db, w, parse_bounds(args.bounds)


def objective(args, w: dict):
    """The objective: eq (24)'s :class:`lti.fitness.Weights` (``--weights``, or the default
    ``--objective eq24``), else ``{output: weight}`` of ``--objective`` (as ``optimize``)."""
    from lti.fitness import Weights  # lazy: only when the command runs

    if args.weights is None and args.objective.strip() != "eq24":
        return parse_objective(args.objective, None)
    try:
        return Weights(**w)
    except ValueError as e:
        raise InputError(f"--weights: {e}") from None


def cmd_design_inerter(args) -> int:
    # lazy: the design search and the simulator load only when the command runs
    import numpy as np

    from lti.fitness import Weights  # lazy: as above
    from lti.problem import DesignProblem  # lazy: as above
    from lti.static import static_response  # lazy: as above
    from lti.swarm import PSOOptions  # lazy: as above
    from nonlinear.device_geometry import (  # lazy: as above
        OIL_GRADES,
        design_inerter,
        helix_axial_length,
    )
    from nonlinear.fluid_inerter import DEFAULT_VEPS  # lazy: as above
    from nonlinear.linearise import STUCK_RANGE  # lazy: as above
    from nonlinear.sim_check import simulate_check  # lazy: as above

    from ..progress import terminal_bar  # lazy: tqdm loads only on a terminal, when it runs

    cases = cases_of(args)
    name, net = layout_of(args.layout)
    if not net.inerters:
        raise InputError(f"--layout {args.layout!r}: the network {net.expression!r} has no "
                         "inerter, so there is no fluid inerter to design")
    f0, duration, grades, db, w, bounds = _inputs(args)
    weights = objective(args, w)
    where = DesignProblem("k | c", **cases)  # the cases, checked; the first one is simulated
    (ld, cond), profile = where.cases[0], len(where.cases) > 1
    vehicle, road, speed = ld.vehicle, cond.road, cond.speed
    start = None
    if args.front or args.rear:
        _, _, sf, sr = design_of(args)
        start = (sf, sr)
    first, most = restart_plan(args)
    ni = len(net.inerters)
    n_coord = (2 * (len(net.names) - ni) + 2 * ni + 1
               + 4 * (2 * ni if args.separate_devices else ni))

    def announce(est):
        print(f"design-inerter: {args.particles} particles x {args.iterations} iterations x "
              f"{_runs_text(first, most)}: {est.describe()}; limit {est.limit:g} s",
              file=sys.stderr)

    d = design_inerter(name or net, conditions=where.conditions, loads=where.loads,
                       aggregate=where.aggregate,
                       weights=weights, travel=args.travel, independent=args.independent,
                       f0=f0, grades=grades, device_bounds=db, bounds=bounds,
                       options=PSOOptions(args.particles, args.iterations), seed=args.seed,
                       veps=DEFAULT_VEPS, start=start, restarts=first, max_restarts=most,
                       shared=not args.separate_devices, force=args.force,
                       constraints=constraints_of(args, None),
                       progress=terminal_bar("design-inerter") or False,
                       on_estimate=announce)
    check = None
    if duration > 0:
        check = simulate_check(vehicle, d.front, d.rear, d.fluid(), road, speed,
                               duration=duration, seeds=(args.seed,), weights=weights,
                               travel=args.travel, independent=args.independent)
    lin = d.linearised
    oil = OIL_GRADES[d.grade]
    warnings = restart_warnings(args, d)
    devices = []
    for k, key in enumerate(lin.devices):
        dev = d.devices[key]
        g = dev.geometry
        coil = helix_axial_length(dev, db)
        devices.append(dict(
            axle=key[0], name=key[1], bore_diameter=g.bore_diameter,
            rod_diameter=g.rod_diameter, tube_diameter=g.tube_diameter,
            bend_radius=g.bend_radius, length=dev.length, coil_length=coil,
            turns=coil / float(db.pitch(g.tube_diameter)), b=dev.b, c1=dev.c1, c2=dev.c2,
            f0=d.f0, c_eq=float(lin.c_eq[k]), sigma_v=float(lin.sigma_v[k]),
            friction_share=float(lin.friction_share[k]),
            force_ratio=float(lin.force_ratio[k]),
            corner_hz=float(lin.c_eq[k]) / (2 * math.pi * dev.b),
            stuck=bool(lin.sigma_v[k] < STUCK_RANGE * DEFAULT_VEPS),
            binding=list(d.binding[key])))
    x = np.concatenate([d.front.vector, d.rear.vector])
    if args.json:
        out = {"layout": net.expression, "front": d.front.as_dict(), "rear": d.rear.as_dict(),
               "oil": {"grade": d.grade, "rho": oil.rho, "mu": oil.mu,
                       "nu": oil.mu / oil.rho},
               "devices": devices, "J": d.J, "J_restarts": list(d.restarts),
               "confirmed": bool(d.confirmed), "warnings": warnings,
               "network_at_bounds": list(d.network_at_bounds),
               "static": static_json(static_response(d.problem.loads[0].vehicle,
                                                     *d.problem.split(x))),
               "active_constraints": list(d.problem.active(x)),
               "trust_limited": trust_limited(devices),
               "rms_linearised": dict(zip(_outputs(), (float(x) for x in lin.rms))),
               "simulated": None if check is None else {
                   "rms": dict(zip(_outputs(), (float(x) for x in check.rms))),
                   "ci95": dict(zip(_outputs(), (float(x) for x in check.ci95))),
                   "J": check.J, "J_ci95": check.J_ci95, "duration": check.duration,
                   "dt": check.dt, "seeds": list(check.seeds)},
               "inputs": inputs_of(args, "design-inerter", vehicle, None, road,
                                   layout=args.layout,
                                   weights=(dataclasses.asdict(weights)
                                            if isinstance(weights, Weights) else None),
                                   objective=d.problem.weights,
                                   travel=args.travel, f0=f0, grades=list(grades),
                                   bounds=bounds, tube=list(db.tube_diameter),
                                   bore=list(db.bore_diameter),
                                   coil_length=db.helix_length_max,
                                   separate_devices=bool(args.separate_devices),
                                   particles=args.particles, iterations=args.iterations,
                                   restarts=first, max_restarts=most, seed=args.seed,
                                   duration=duration,
                                   **({"problem": d.problem.describe()} if profile else {}))}
        if profile:
            from .cmd_optimize import case_rows  # lazy: as above

            out["conditions"] = case_rows(d.problem, x)
            out["aggregate"] = {"J": d.J, "method": d.problem.aggregate}
        emit_json(out)
        return 0
    _print(args, net, d, devices, oil, n_coord, check, db, isinstance(weights, Weights))
    return 0


def restart_plan(args) -> tuple[int, int]:
    """``(restarts, max_restarts)``: exactly ``--restarts N`` runs, or without it the rule
    of ``optimize`` and the catalogue (:func:`lti.swarm.run_plan`: until two runs agree)."""
    from lti.swarm import run_plan  # lazy: as the rest of the search

    return run_plan() if args.restarts is None else (args.restarts, args.restarts)


def _runs_text(first: int, most: int) -> str:
    return (f"{first} restart(s)" if first == most
            else f"{first} to {most} restarts (until two agree)")


def restart_warnings(args, d) -> list[str]:
    """What keeps the design from being a confirmed optimum (as ``optimize`` says it)."""
    from lti.swarm import AGREE  # lazy: as above

    js = d.restarts
    if d.confirmed or d.result.evaluations <= 1:
        return []
    if len(js) == 1:
        return [f"one run only (--restarts {args.restarts}): no second run confirms that "
                f"J = {d.J:.6g} is the optimum; without --restarts, runs are made until "
                "two agree"]
    return [f"the {len(js)} runs disagree (J from {min(js):.6g} to {max(js):.6g}; no two "
            f"within {100 * AGREE:g} %): the best found may not be the optimum; add "
            "--restarts or --iterations"]


#: What the device table's columns mean (printed under it).
LEGEND = ("bore, rod: the cylinder's bore and piston-rod diameters; tube: the helical tube's "
          "inner diameter; helix R: the radius the tube is coiled at; tube l: the tube's "
          "length; coil: the close-wound coil's axial length and turns; b: the inertance "
          "(eq 14); c1, c2: the quadratic and linear parasitic damping (eqs 18-21); c_eq: "
          "the linear damping equivalent to c1, c2 and the seal friction at the device's "
          "RMS velocity sigma_v (statistical linearisation); inerter above: c_eq / (2 pi b), "
          "the frequency above which the device's inertial force exceeds its damping "
          "force (below it, it acts mostly as a damper)")


def trust_limited(devices: list[dict]) -> list[str]:
    """The devices whose friction share sits at the linearisation's trust cut-off
    (within 10 % below FRICTION_SHARE_MAX, where friction-dominated designs score inf):
    there the cut-off, not the physics, may have decided the optimum."""
    from nonlinear.linearise import FORCE_RATIO_MAX, FRICTION_SHARE_MAX  # lazy: as above

    return [f"{dv['axle']} {dv['name']} (friction share {dv['friction_share']:.2f} of the "
            f"{FRICTION_SHARE_MAX:g} cut-off)" for dv in devices
            if dv["friction_share"] >= 0.9 * FRICTION_SHARE_MAX
            and dv["force_ratio"] > FORCE_RATIO_MAX]


def _outputs():
    from lti.model import OUTPUTS  # lazy: light, but only needed when the command runs

    return OUTPUTS


def _where(problem) -> str:
    """``road A at 10 m/s``, or the profile's cases and how J combines them."""
    c = problem.conditions
    if len(problem.cases) == 1:
        return f"road {c[0].road.name or c[0].road.gq0} at {c[0].speed:g} m/s"
    return (f"{len(c)} condition(s) x {len(problem.loads)} load(s) ({problem.aggregate} of "
            "J over the cases)")


def _print(args, net, d, devices, oil, n_coord, check, db, eq24: bool) -> None:
    import numpy as np  # lazy: only when the command runs

    from lti import outputs  # lazy: as above
    from lti.model import OUTPUTS  # lazy: as above
    from lti.static import static_response  # lazy: as above

    from .cmd_optimize import case_rows  # lazy: as above

    profile = len(d.problem.cases) > 1
    print(f"layout {args.layout}  network {net.expression}; {_where(d.problem)}; seal "
          f"friction f0 = {d.f0:g} N")
    print("\n".join(vehicle_lines(args, d.problem.loads)))
    family = ("a device geometry per axle" if args.separate_devices
              else "one device geometry for both axles, each with its own tube length")
    print(f"PSO: {args.particles} particles x {args.iterations} iterations x "
          f"{len(d.restarts)} run(s) from seed {args.seed} over {n_coord} coordinates "
          f"(network values, {family}, oil); J of the statistical linearisation")
    print(f"oil {d.grade}: rho = {oil.rho:g} kg/m^3, nu = {oil.mu / oil.rho * 1e6:g} mm^2/s, "
          f"mu = {oil.mu:.4g} Pa s at 40 degC")
    print(f"{'device':<9}{'bore':>7}{'rod':>7}{'tube':>7}{'helix R':>9}{'tube l':>9}"
          f"{'coil':>7}{'turns':>7}{'b':>9}{'c1':>11}{'c2':>10}{'c_eq':>10}{'sigma_v':>10}"
          f"{'inerter above':>15}")
    print(f"{'':<9}{'mm':>7}{'mm':>7}{'mm':>7}{'mm':>9}{'m':>9}{'mm':>7}{'':>7}{'kg':>9}"
          f"{'N s2/m2':>11}{'N s/m':>10}{'N s/m':>10}{'m/s':>10}{'Hz':>15}")
    for dv in devices:
        print(f"{dv['axle'] + ' ' + dv['name']:<9}{dv['bore_diameter'] * 1e3:>7.1f}"
              f"{dv['rod_diameter'] * 1e3:>7.1f}{dv['tube_diameter'] * 1e3:>7.2f}"
              f"{dv['bend_radius'] * 1e3:>9.1f}{dv['length']:>9.3f}"
              f"{dv['coil_length'] * 1e3:>7.1f}{dv['turns']:>7.1f}{dv['b']:>9.1f}"
              f"{dv['c1']:>11.4g}{dv['c2']:>10.4g}{dv['c_eq']:>10.4g}{dv['sigma_v']:>10.3g}"
              f"{dv['corner_hz']:>15.3g}")
    print(f"  ({LEGEND})")
    print("front " + ", ".join(f"{k}={v:.6g}" for k, v in d.front.as_dict().items()))
    print("rear  " + ", ".join(f"{k}={v:.6g}" for k, v in d.rear.as_dict().items()))
    x = np.concatenate([d.front.vector, d.rear.vector])
    print_static(static_json(static_response(d.problem.loads[0].vehicle,
                                             *d.problem.split(x))))
    active = d.problem.active(x)
    if active:
        print("constraints active at the optimum (they, not the physics, decided it): "
              + "; ".join(active))
    limited = trust_limited(devices)
    if limited:
        print("at the linearisation's trust limit: " + ", ".join(limited) + "; designs with "
              "more friction score inf there, so the limit, not the physics, may have "
              "decided the optimum: the simulated check below (--duration) says how far "
              "to trust it")
    for dv in devices:
        if dv["binding"]:
            print(f"device {dv['axle']} {dv['name']} on a bound: {'; '.join(dv['binding'])}")
        if dv["stuck"]:
            holder = ("its seal friction (the damper f0/v_eps)" if dv["friction_share"] > 0.5
                      else "its parasitic damping")
            print(f"device {dv['axle']} {dv['name']} is stuck (sigma_v = {dv['sigma_v']:.2g} "
                  f"m/s): {holder} holds it still, so it acts as a stiff damper, not as an "
                  "inerter")
    if d.network_at_bounds:
        print("network values on a bound (widen --bounds): " + ", ".join(d.network_at_bounds))
    spread = max(d.restarts) - min(d.restarts)
    if profile:
        print("per case (condition, load, share, J): " + "; ".join(
            f"{r['condition']} {r['load']} {r['share']:.3g} {r['J']:.4f}"
            for r in case_rows(d.problem, x)))
    print(f"J ({'eq 24, ' if eq24 else ''}linearised, S0 = 1): {d.J:.4f}"
          + (f"  (restarts: {', '.join(f'{j:.4f}' for j in d.restarts)}"
             + ("; some runs got stuck: keep the best, or add restarts)"
                if spread > 1e-3 * d.J else ")") if len(d.restarts) > 1 else ""))
    for text in restart_warnings(args, d):
        print(f"warning: {text}")
    if check is None:
        return
    print(f"simulated check{' (the first case of the profile)' if profile else ''}: "
          f"{check.duration:g} s after the burn-in, step "
          f"{check.dt * 1e3:.4g} ms, seed {check.seeds[0]}, fluid inerters as designed")
    print(f"{'output':<16}{'unit':<9}{'linearised':>12}{'simulated':>12}{'95% CI':>11}"
          f"{'lin/sim':>9}")
    for j, k in enumerate(OUTPUTS):
        print(f"{k:<16}{outputs.unit(k):<9}{check.linearised[j]:>12.5g}{check.rms[j]:>12.5g}"
              f"{check.ci95[j]:>11.2g}{100 * (check.linearised[j] / check.rms[j] - 1):>8.1f}%")
    if check.J is not None:
        print(f"J simulated: {check.J:.4f} +- {check.J_ci95:.4f} (95 %), linearised "
              f"{d.J:.4f}")
