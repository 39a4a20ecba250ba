"""``make usage``: tune for how the car is used -> ``reports/usage.md``.

S3b and the best feasible catalogue network are tuned twice: on class A at 10 m/s with the
empty Table 2 car, as the paper does, and on a mixed operating profile (city, country and
motorway roads; empty and laden car).  Every tuned design is then evaluated on every
condition and load, each normalised by S0 on that same condition and load.  The profile is
written to ``reports/usage_profile.toml`` and read back with :func:`lti.profile.read_profile`,
so the report's profile and the file that re-checks it are one; every design row prints the
``halfcar check`` command that reproduces its profile J.  Every number is computed here,
from each tuned design as written (4 significant digits, :mod:`lti.app.reproducible`), so
that another machine writes the same report.
"""

from __future__ import annotations

import json
from collections import namedtuple
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from lti.presets import LAYOUTS, resolve_layout
from lti.problem import DEFAULT_CONSTRAINTS, Constraint, DesignProblem
from lti.profile import read_profile
from lti.scenario import Condition, Scenario
from lti.search import check_command
from lti.swarm import tune

from ..reproducible import printed_optimum
from .events import best_row
from .markdown import Prose, code, md_table, pct
from .output import maker_args, write_report

__all__ = ["PROFILE_TOML", "SAG_MAX", "SEED", "Design", "compute", "build", "main"]

#: The stated profile: the issue's example (city B at 50 km/h 40 %, country B at 80 km/h
#: 30 %, motorway A at 120 km/h 30 %) with an empty and a laden car, half the time each.
#: The laden half-car carries 160 kg more sprung mass (two of four passengers and
#: luggage on this half of the car), pitch inertia scaled with the mass, a and b unchanged.
#: Each entry: (TOML table, its keys).
PROFILE = (("condition", dict(name="city", road="B", speed=13.9, share=0.4)),
           ("condition", dict(name="country", road="B", speed=22.2, share=0.3)),
           ("condition", dict(name="motorway", road="A", speed=33.3, share=0.3)),
           ("load", dict(name="empty", share=0.5)),
           ("load", dict(name="laden", share=0.5, body_mass=850.0, pitch_inertia=1505.4)))
#: The text of ``usage_profile.toml``: :data:`PROFILE` as TOML.
PROFILE_TOML = "# The operating profile of reports/usage.md (written by make usage).\n" + "\n".join(
    f"[[{table}]]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items())
    for table, keys in PROFILE)
#: Largest static sag of either strut in every load case, m (a bump-stop clearance).
SAG_MAX = 0.20
#: Seed of every tuning (restarts from SEED, SEED + 1, ...).
SEED = 0
#: The best feasible network of ``make catalogue`` when its ranking is absent.
KNOWN_BEST = "k1 | (b - (c1 | (k2 - c2)))"
#: The static outputs shown per load case.
STATIC = ("sag_front", "sag_rear", "ride_omega_front", "static_stiffness_front",
          "static_stiffness_rear")


#: One tuned design and its evaluation on every case: its network's values per strut
#: (``front``, ``rear``), J on A10, on the profile and in its worst case, the constraints it
#: breaks on the profile (``feasible``, empty if none), J per case (``cases``, loads outer,
#: A10 first), the :data:`STATIC` outputs per load (``static``), the constraints active
#: where it was tuned and the ``halfcar check`` command that re-checks its profile J.
Design = namedtuple("Design", "label network tuned_on front rear J_a10 J_profile J_worst "
                              "feasible cases static active recheck")

prose = Prose("usage")


def constraints() -> tuple:
    """The catalogue's static stiffness range and the sag limit on both struts."""
    return DEFAULT_CONSTRAINTS + tuple(Constraint(f"sag_{ax}", "<=", SAG_MAX)
                                       for ax in ("front", "rear"))


def best_network(ranking: Path) -> str:
    """The best feasible network of the catalogue ranking CSV (or the known best)."""
    row = best_row(ranking)
    return KNOWN_BEST if row is None else row["network"]


def compute(profile_file: Path, ranking: Path) -> tuple[list[Design], tuple, tuple]:
    """(designs, conditions, loads): S0, then each network tuned on A10 and on the profile."""
    conds, loads = read_profile(profile_file)
    cons = constraints()
    mixed = Scenario(conditions=conds, loads=loads)
    # The evaluation problem: A10 empty first, then every condition x load.
    every = (Condition("A", 10.0, 1.0, "A10"),) + conds
    designs = []
    for net in ("S0", "S3b", best_network(ranking)):
        network = resolve_layout(net).network
        tuned = [("Table 3", LAYOUTS["S0"])] if net == "S0" else [
            (on, printed_optimum(tune(DesignProblem(network, where, constraints=cons),
                                      seed=SEED, restarts=2, max_restarts=4)))
            for on, where in (("A10 empty", Scenario(road="A", speed=10.0)), ("profile", mixed))]
        on_every = DesignProblem(network, Scenario(conditions=every, loads=loads),
                                 constraints=cons)
        # the profile with the static outputs; its worst case is that of aggregate="max"
        prof = DesignProblem(network, mixed, constraints=cons, objectives=STATIC)
        for on, design in tuned:
            front, rear = dict(design.front.values), dict(design.rear.values)
            x = np.array([*front.values(), *rear.values()])[None]
            ev, pev = on_every.evaluate(x), prof.evaluate(x)
            static = {name: tuple(float(v) for v in pev.values_of(name)[0][0])
                      for name in STATIC}
            broken = tuple(str(c) for c, g in zip(prof.constraints, pev.G[0]) if g > 0)
            recheck = check_command(SimpleNamespace(network=network.expression, front=front,
                                                    rear=rear), ("--profile", str(profile_file)))
            designs.append(Design(net if net in LAYOUTS else "best", network.expression, on,
                                  front, rear, float(ev.cases[0, 0]), float(pev.J[0]),
                                  float(pev.cases[0].max()), broken, tuple(ev.cases[0]),
                                  static, () if net == "S0" else tuple(design.active),
                                  recheck))
    return designs, every, loads


def _findings(designs: list[Design]) -> list[str]:
    out = prose.lines("findings")
    for label in ("S3b", "best"):
        a, p = (next(d for d in designs if d.label == label and d.tuned_on == on)
                for on in ("A10 empty", "profile"))
        kept = (1 - a.J_profile) / (1 - a.J_a10) * 100 if a.J_a10 < 1 else float("nan")
        broken = prose.text("broken", broken=", ".join(a.feasible)) if a.feasible else ""
        out += prose.lines("finding", label=label, network=a.network,
                           a10_gain=100 * (1 - a.J_a10), profile_gain=100 * (1 - a.J_profile),
                           kept=kept, broken=broken, tuned_gain=100 * (1 - p.J_profile),
                           against=pct(p.J_profile, a.J_profile),
                           given_up=100 * (p.J_a10 - a.J_a10), J_p=p.J_a10, J_a=a.J_a10)
    return out + [""]


def build(out: Path, designs: list[Design], every, loads, profile_file: Path) -> None:
    """Write ``usage.md``."""
    conds = every[1:]
    shares, lshares = (np.array([c.share for c in g]) / sum(c.share for c in g)
                       for g in (conds, loads))
    lines = prose.table("intro", [[c.name, f"{c.road.name} ({c.road.gq0:.3g} m³)",
                                   f"{c.speed:g}", f"{c.speed * 3.6:.0f}", f"{s:.2f}"]
                                  for c, s in zip(conds, shares)],
                        sag_mm=SAG_MAX * 1e3, seed=SEED, profile=profile_file.name)
    lines += prose.table("loads", [[ld.name, f"{ld.vehicle.body_mass:g}",
                                    f"{ld.vehicle.pitch_inertia:g}", f"{s:.2f}"]
                                   for ld, s in zip(loads, lshares)])
    body = []
    for d in designs:
        st = d.static
        sag = "/".join(f"{1e3 * max(st[f'sag_{ax}']):.0f}" for ax in ("front", "rear"))
        k = "/".join(f"{st[f'static_stiffness_{ax}'][0] / 1e3:.1f}" for ax in ("front", "rear"))
        fr = "/".join(f"{w / (2 * np.pi):.2f}" for w in st["ride_omega_front"])
        body.append([d.label, code(d.network), d.tuned_on, f"{d.J_a10:.4f}",
                     f"{d.J_profile:.4f}", f"{d.J_worst:.4f}", k, sag, fr,
                     "yes" if not d.feasible else "no: " + ", ".join(d.feasible),
                     ", ".join(d.active) or "-"])
    lines += prose.table("designs", body)
    lines += prose.lines("every")
    lines += md_table(["design", "tuned on", *(f"{c.name} {ld.name}" for ld in loads
                                               for c in every)],
                      [[d.label, d.tuned_on, *(f"{v:.4f}" for v in d.cases)] for d in designs])
    lines += [""] + _findings(designs)
    lines += prose.lines("values")
    for d in designs:
        vals, rvals = (", ".join(f"{k}={v:.6g}" for k, v in s.items()) for s in (d.front, d.rear))
        lines += prose.lines("recheck", label=d.label, tuned_on=d.tuned_on, front=vals,
                             rear=rvals, command=d.recheck)
    write_report(out / "usage.md", "\n".join(lines) + "\n")


def main(argv=None) -> None:
    # one BLAS thread: the same bytes on every run
    _, out = maker_args(__doc__, argv, out_help="folder of the report")
    profile_file = out / "usage_profile.toml"
    write_report(profile_file, PROFILE_TOML)
    designs, every, loads = compute(profile_file, out / "catalogue_ranking.csv")
    build(out, designs, every, loads, profile_file)
    print(f"wrote {out}/usage.md and {profile_file}")


if __name__ == "__main__":
    main()
