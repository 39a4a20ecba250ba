"""``make fullcar``: S0-S3b and the catalogue's best network on the full car, with ideal
and with fluid inerters -> ``reports/fullcar.md``.

The paper's car made whole (:class:`lti.full_car.FullCar`'s defaults: Table 2's mass and
pitch inertia doubled, a stated roll inertia, track and seat position, no anti-roll bars)
on ISO 8608 class A at 10 m/s, each network tuned by PSO (fixed seed, runs until two agree)
under each coherence model of the two tracks, beside the half car tuned on the same
objective.  Every optimum is written to 4 significant digits and every number computed
from the design as written (:mod:`lti.app.reproducible`), with the ``halfcar check``
command that re-checks it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import lti
from lti.full_car import FullCar
from lti.presets import resolve_layout

from ..reproducible import printed_optimum
from .markdown import Prose, md_table
from .output import start, write_report
from .realcar import CONSTRAINTS, SAG_MAX, label, recheck, top_networks

__all__ = ["COHERENCES", "compute", "fluid_rows", "build", "main"]

#: The coherence models compared, in the table's order.
COHERENCES = ("identical", "isotropic", "independent")
#: The road and speed (the paper's case).
ROAD, SPEED, SEED = "A", 10.0, 0
#: The vehicle file written beside the report.
CAR_FILE = "fullcar.toml"
#: The one-sided event: a 5 cm deep, 0.5 m long pothole under the left wheels at SPEED.
POTHOLE = lti.Pothole(0.05, 0.5)
#: The half car of the same corners: the full car's body halved (one strut per axle).
HALF = lti.HalfCar(body_mass=FullCar().body_mass / 2, pitch_inertia=FullCar().pitch_inertia / 2)
#: The half car's objective that equals the full car's default on identical tracks: equal
#: weights on its six outputs (tests/test_full_car_verbs.py shows the two J agree).
HALF_OBJECTIVE = dict.fromkeys(lti.outputs.RAW, 1.0)
#: The fluid inerters' simulated time after the burn-in, s, and its seed.
FLUID_SECONDS, FLUID_SEED = 600.0, 0

prose = Prose("fullcar")


def _pothole(car, design, side: str) -> dict:
    """The pothole's metrics of one design (``halfcar event``'s, as its JSON gives them)."""
    from lti.event_metrics import event  # lazy: the transient only for the pothole

    scen = lti.Scenario(vehicle=car, events=[lti.EventCase(POTHOLE, SPEED, side=side)])
    return event({"design": design}, scen).rows[0].metrics


def compute(networks) -> dict:
    """``{(network, coherence or "half"): (J, roll_acc, comfort_av, design, pothole)}``:
    each network tuned on each case under :data:`CONSTRAINTS`, as printed, and its metrics
    over :data:`POTHOLE` (under the left wheels of the full car tuned on the isotropic road,
    under both wheels of the half car)."""
    out = {}
    for net in networks:
        scen = lti.Scenario(ROAD, SPEED, vehicle=HALF)
        opt = printed_optimum(lti.optimize(net, scen, objective=HALF_OBJECTIVE, seed=SEED,
                                           constraints=CONSTRAINTS, progress=False))
        out[net, "half"] = (opt.J, None, None, opt.suspension,
                            _pothole(HALF, opt.suspension, "both"))
        for coh in COHERENCES:
            scen = lti.Scenario(ROAD, SPEED, vehicle=FullCar(), coherence=coh)
            opt = printed_optimum(lti.optimize(net, scen, seed=SEED, constraints=CONSTRAINTS,
                                               progress=False))
            a = lti.evaluate(opt.suspension, scen, constraints=CONSTRAINTS)
            hole = _pothole(FullCar(), opt.suspension, "left") if coh == "isotropic" else None
            out[net, coh] = (a.J, a.case.values["roll_acc"], a.case.values["comfort_av"],
                             opt.suspension, hole)
        scen = lti.Scenario(ROAD, SPEED, vehicle=FullCar())  # the bars tuned too
        opt = printed_optimum(lti.optimize(net, scen, seed=SEED, constraints=CONSTRAINTS,
                                           anti_roll="k", progress=False))
        a = lti.evaluate(opt.suspension, scen, constraints=CONSTRAINTS)
        out[net, "bars"] = (a.J, a.case.values["roll_acc"], a.case.values["comfort_av"],
                            opt.suspension, None)
    return out


def fluid_rows(results: dict, networks) -> dict:
    """``{network: (J, roll_acc, body_acc, simulated RMS, their 95 % half-widths, the
    pothole's fluid metrics)}`` of each network with an inerter, its isotropic-road design
    as printed with fluid inerters (eqs 14 and 21 from each ``b``, f0 = 30 N): linearised
    (``halfcar check --fluid geometry``), simulated (``halfcar simulate``,
    :data:`FLUID_SECONDS`) and over :data:`POTHOLE` under the left wheels (``halfcar event
    --fluid geometry --side left``)."""
    from nonlinear.events import event_fluid  # lazy: the nonlinear core
    from nonlinear.fluid_assessment import evaluate_fluid  # lazy: as above
    from nonlinear.sim_check import simulate_design  # lazy: as above

    scen = lti.Scenario(ROAD, SPEED, vehicle=FullCar(), coherence="isotropic")
    out = {}
    for n in networks:
        design = results[n, "isotropic"][3]
        if not resolve_layout(n).network.inerters:
            continue
        a = evaluate_fluid(design, scen, constraints=CONSTRAINTS)
        sim = simulate_design(design, scen, duration=FLUID_SECONDS, seed=FLUID_SEED)
        hole = lti.Scenario(vehicle=FullCar(),
                            events=[lti.EventCase(POTHOLE, SPEED, side="left")])
        rows = event_fluid({"design": design}, hole, "geometry").rows
        out[n] = (a.J, a.case.values["roll_acc"], a.case.values["body_acc"], sim.rms,
                  sim.ci95, next(r.metrics for r in rows if r.model == "fluid"))
    return out


def build(out: Path, results: dict, networks, fluid: dict | None = None) -> None:
    """Write ``fullcar.md`` and its vehicle file (``fluid``: :func:`fluid_rows`)."""
    car = FullCar()
    write_report(out / CAR_FILE, car.to_toml())
    lines = prose.lines("intro", seed=SEED, road=ROAD, speed=SPEED, roll=car.roll_inertia,
                        track=car.track_front, x=car.seat_x, y=car.seat_y,
                        weights=lti.fitness.FULL_WEIGHTS, sag_mm=SAG_MAX * 1e3)
    head = ["network", "half car J", *(f"J, {c}" for c in COHERENCES),
            *(f"roll_acc rad/s², {c}" for c in COHERENCES[1:]), "comfort_av m/s², isotropic"]
    rows = [[label(n), f"{results[n, 'half'][0]:.4f}",
             *(f"{results[n, c][0]:.4f}" for c in COHERENCES),
             *(f"{results[n, c][1]:.4f}" for c in COHERENCES[1:]),
             f"{results[n, 'isotropic'][2]:.4f}"] for n in networks]
    lines += prose.lines("table") + md_table(head, rows)
    agree = max(abs(results[n, "half"][0] - results[n, "identical"][0]) for n in networks)
    best = {c: min(networks, key=lambda n, c=c: results[n, c][0]) for c in COHERENCES}
    lines += prose.lines("shows", agree=agree,
                         best_iso=label(best["isotropic"], False),
                         j_iso=results[best["isotropic"], "isotropic"][0],
                         best_ind=label(best["independent"], False),
                         j_ind=results[best["independent"], "independent"][0],
                         roll0=results["S0", "isotropic"][1],
                         roll_best=results[best["isotropic"], "isotropic"][1])
    lines += prose.lines("pothole", depth=POTHOLE.depth * 1e3, length=POTHOLE.length,
                         speed=SPEED)
    head = ["network", "roll peak rad/s²", "seat VDV m/s^1.75", "body peak m/s²",
            "tyre min fl N", "tyre min fr N", "lift-off", "half car: body peak m/s²",
            "half car: Wk VDV m/s^1.75", "half car: lift-off"]

    def lifted(m, corners):
        return ", ".join(c for c in corners if m[f"lift_off_{c}"]) or "none"
    rows = []
    for n in networks:
        m, h = results[n, "isotropic"][4], results[n, "half"][4]
        rows.append([label(n), f"{m['roll_acc']['peak']:.3f}",
                     f"{m['seat_point_acc_wk']['vdv']:.3f}", f"{m['body_acc']['peak']:.3f}",
                     f"{m['tire_load_fl']['min']:.0f}", f"{m['tire_load_fr']['min']:.0f}",
                     lifted(m, lti.outputs.CORNERS), f"{h['body_acc']['peak']:.3f}",
                     f"{h['body_acc_wk']['vdv']:.3f}", lifted(h, ("front", "rear"))])
    lines += md_table(head, rows)
    lines += prose.lines("bars", lo=lti.problem.ANTI_ROLL_BOUNDS["spring"][0] / 1e3,
                         hi=lti.problem.ANTI_ROLL_BOUNDS["spring"][1] / 1e3)

    def bar(n, ax):
        return results[n, "bars"][3].anti_roll_struts()[ax].as_dict()["k"] / 1e3
    lines += md_table(["network", "J, struts alone", "J, struts and bars", "front bar kN m/rad",
                       "rear bar kN m/rad", "roll_acc rad/s²", "comfort_av m/s²"],
                      [[label(n), f"{results[n, 'isotropic'][0]:.4f}",
                        f"{results[n, 'bars'][0]:.4f}", f"{bar(n, 'front'):.4g}",
                        f"{bar(n, 'rear'):.4g}", f"{results[n, 'bars'][1]:.4f}",
                        f"{results[n, 'bars'][2]:.4f}"] for n in networks])
    lo = lti.problem.ANTI_ROLL_BOUNDS["spring"][0] / 1e3
    worse = [n for n in networks if results[n, "bars"][0] > results[n, "isotropic"][0]]
    lines += prose.lines("bars_bound", lo=lo, worse=", ".join(label(n, False)
                                                             for n in worse) or "none") \
        if worse else []
    if fluid:
        lines += prose.lines("fluid", seconds=FLUID_SECONDS, seed=FLUID_SEED)
        lines += md_table(["network", "J, ideal", "J, fluid (linearised)", "roll_acc, ideal",
                           "roll_acc, linearised", "roll_acc, simulated", "body_acc, linearised",
                           "body_acc, simulated", "pothole: roll peak", "pothole: lift-off"],
                          [[label(n), f"{results[n, 'isotropic'][0]:.4f}", f"{J:.4f}",
                            f"{results[n, 'isotropic'][1]:.4f}", f"{roll:.4f}",
                            f"{rms['roll_acc']:.3f} ± {ci['roll_acc']:.2g}", f"{body:.4f}",
                            f"{rms['body_acc']:.3f} ± {ci['body_acc']:.2g}",
                            f"{m['roll_acc']['peak']:.3f}", lifted(m, lti.outputs.CORNERS)]
                           for n, (J, roll, body, rms, ci, m) in fluid.items()])
    lines += prose.lines("rechecks")
    for net in networks:
        lines += prose.lines("recheck", net=net, command=recheck(
            net, results[net, "isotropic"][3],
            ("--vehicle", f"reports/{CAR_FILE}", "--coherence", "isotropic"), "full"))
    write_report(out / "fullcar.md", "\n".join(lines) + "\n")


def main(argv=None) -> None:
    """``python -m lti.app.reports.fullcar [--out DIR]``."""
    start()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("reports"))
    args = ap.parse_args(argv)
    ranked = top_networks(args.out / "catalogue_ranking.csv")
    networks = ("S0", "S1", "S2", "S3", "S3b", *ranked[:1])
    results = compute(networks)
    build(args.out, results, networks, fluid_rows(results, networks))


if __name__ == "__main__":  # pragma: no cover
    main()
