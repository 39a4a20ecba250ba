"""``make realcar``: what the real car's installation changes -> ``reports/realcar.md``.

On the paper's car (Table 2), S0-S3b and the catalogue's five best networks are tuned
again with the strut installed as on a real car (issue 25): a motion ratio of 0.7 on both
axles, tyre damping of 150 N s/m, and both; with a driver's seat, and with all three.  Each
car's J is normalised by S0 (Table 3 values) installed on that same car.  Every tuning
starts from a fixed seed; each optimum is written to 4 significant digits and every number
is computed from the design as written (:mod:`lti.app.reproducible`), with the ``halfcar
check`` command that re-checks it.
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path
from types import SimpleNamespace

import lti
from lti.presets import resolve_layout
from lti.search import check_command

from ..reproducible import printed_optimum
from .events import feasible_rows
from .markdown import Prose, code, md_table
from .output import start, write_report

__all__ = ["CARS", "TOP", "compute", "build", "main", "recheck", "label"]

#: The driver's seat: 15 kg and a 75 kg driver on a 30 kN/m, 600 N s/m cushion, 0.3 m ahead
#: of the CG (a 2.9 Hz cushion on a fixed floor).
SEAT = lti.Seat(mass=15.0, stiffness=30000.0, damping=600.0, position=0.3, driver_mass=75.0)
#: The cars: (label, vehicle file name, the installation on Table 2's car).
CARS = (("Table 2", None, {}),
        ("motion ratio 0.7", "realcar_mr07.toml",
         {"front_motion_ratio": 0.7, "rear_motion_ratio": 0.7}),
        ("tyre damping 150 N s/m", "realcar_ct150.toml",
         {"front_tire_damping": 150.0, "rear_tire_damping": 150.0}),
        ("a seat", "realcar_seat.toml", {"seat": SEAT}),
        ("all three", "realcar_all.toml",
         {"front_motion_ratio": 0.7, "rear_motion_ratio": 0.7, "front_tire_damping": 150.0,
          "rear_tire_damping": 150.0, "seat": SEAT}))
#: How many of the catalogue's best networks are tuned.
TOP = 5
#: The catalogue's best five of ``reports/catalogue_ranking.csv`` when it is absent.
KNOWN_TOP = ("k1 | (b - (c1 | (k2 - c2)))", "k1 | (b - c1 - (k2 | c2))",
             "k1 | c1 | (b - k2 - c2)", "k1 | (c1 - (c2 | (b - k2)))",
             "k1 | ((k2 | c1) - (c2 | b))")
SEED = 0
#: Largest static sag at the wheel, m: a design that sinks further cannot be built.
SAG_MAX = 0.20
#: The constraints of every tuning: the catalogue's static stiffness range at the strut and
#: the sag limit at the wheel, both axles.
CONSTRAINTS = lti.problem.DEFAULT_CONSTRAINTS + tuple(
    lti.Constraint(f"sag_{ax}", "<=", SAG_MAX) for ax in ("front", "rear"))

prose = Prose("realcar")


def top_networks(ranking: Path) -> tuple[str, ...]:
    """The :data:`TOP` best networks of the catalogue's ranking CSV (or :data:`KNOWN_TOP`)."""
    rows = tuple(itertools.islice((r["network"] for r in feasible_rows(ranking)), TOP))
    return rows if len(rows) == TOP else KNOWN_TOP


def compute(networks) -> dict:
    """``{(car label, network): (J, sag front, sag rear, design, car file, SEAT value (%) and
    seat_acc_wk (m/s^2) or None)}``: each network
    tuned on each car of :data:`CARS` under :data:`CONSTRAINTS`, as printed."""
    out = {}
    for label, name, keys in CARS:
        scenario = lti.Scenario(vehicle=lti.HalfCar(**keys))
        for net in networks:
            opt = printed_optimum(lti.optimize(net, scenario, constraints=CONSTRAINTS,
                                               seed=SEED))
            check = lti.evaluate(opt.suspension, scenario, constraints=CONSTRAINTS)
            static = check.to_dict()["static"]
            out[label, net] = (opt.J, static["front"]["sag"], static["rear"]["sag"],
                               opt.suspension, name, check.values.get("seat_value"),
                               check.values.get("seat_acc_wk"))
    return out


def recheck(net: str, design, options: tuple = (), car: str = "half") -> str:
    """The ``halfcar check`` line of a network's printed design, with ``options``."""
    row = SimpleNamespace(network=resolve_layout(net).network.expression,
                          front=dict(design.front.as_dict()), rear=dict(design.rear.as_dict()))
    return check_command(row, options, car)


def label(net: str, table: bool = True) -> str:
    """A preset's name, or the expression as inline code (its ``|`` escaped in a table)."""
    if net in lti.presets.LAYOUTS:
        return net
    expression = resolve_layout(net).network.expression
    return code(expression) if table else f"`{expression}`"


def build(out: Path, results: dict, networks) -> None:
    """Write ``realcar.md`` and the cars' vehicle files."""
    for _, name, keys in CARS[1:]:
        write_report(out / name, lti.HalfCar(**keys).to_toml())
    labels = [c[0] for c in CARS]
    lines = prose.lines("intro", top=TOP, seed=SEED, sag_mm=SAG_MAX * 1e3)
    body = []
    for net in networks:
        cells = []
        for lab in labels:
            order = sorted(networks, key=lambda n, lab=lab: results[lab, n][0])
            J, J0 = results[lab, net][0], results[lab, "S0"][0]
            cells += [f"{J:.4f} ({order.index(net) + 1})", f"{J / J0:.4f}"]
        body.append([label(net), *cells])
    lines += md_table(["network", *(h for lab in labels
                                    for h in (f"J on {lab} (rank)", "over tuned S0"))], body)
    sags = {round(results[k][i] * 1e3) for k in results for i in (1, 2)}
    binds = sags == {round(SAG_MAX * 1e3)}
    lines += prose.lines("sag_binds", sag_mm=SAG_MAX * 1e3) if binds else prose.lines("sag_table")
    if not binds:
        lines += md_table(["network", *labels],
                          [[label(net), *(f"{results[lab, net][1] * 1e3:.0f}/"
                                          f"{results[lab, net][2] * 1e3:.0f}" for lab in labels)]
                           for net in networks])
    seated = [lab for lab in labels if results[lab, "S0"][5] is not None]
    if seated:
        lines += prose.lines("seat") + md_table(
            ["network", *(f"{h} ({lab})" for lab in seated
                          for h in ("seat_acc_wk m/s²", "SEAT %"))],
            [[label(net), *(f"{results[lab, net][i]:{f}}" for lab in seated
                            for i, f in ((6, ".4f"), (5, ".1f")))] for net in networks])
    lines += prose.lines("shows")
    first = sorted(networks, key=lambda n: results[labels[0], n][0])

    def gain(lab, net):
        return 100 * (1 - results[lab, net][0] / results[lab, "S0"][0])
    for lab in labels[1:]:
        order = sorted(networks, key=lambda n, lab=lab: results[lab, n][0])
        moved = [n for n in networks if order.index(n) != first.index(n)]
        lines += prose.lines("car", car=lab, best=label(order[0], False), gain=gain(lab, order[0]),
                             first=label(first[0], False), first_gain=gain(labels[0], first[0]),
                             ranking=prose.text("moved", moved=len(moved), n=len(networks))
                             if moved else prose.text("unchanged"))
    for lab in seated:
        calm = min(networks, key=lambda n, lab=lab: results[lab, n][6])
        best = min(networks, key=lambda n, lab=lab: results[lab, n][0])
        lines += prose.lines("at_seat", car=lab, calm=label(calm, False), acc=results[lab, calm][6],
                             best=label(best, False), best_acc=results[lab, best][6],
                             s0_acc=results[lab, "S0"][6])
    lines += prose.lines("rechecks")
    for lab in labels:
        for net in networks:
            design, name = results[lab, net][3:5]
            lines += prose.lines("recheck", net=net, car=lab,
                                 command=recheck(net, design, () if name is None else
                                                 ("--vehicle", f"reports/{name}")))
    write_report(out / "realcar.md", "\n".join(lines) + "\n")


def main(argv=None) -> None:
    """``python -m lti.app.reports.realcar [--out DIR]``."""
    start()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("reports"))
    args = ap.parse_args(argv)
    networks = ("S0", "S1", "S2", "S3", "S3b",
                *top_networks(args.out / "catalogue_ranking.csv"))
    build(args.out, compute(networks), networks)


if __name__ == "__main__":  # pragma: no cover
    main()
