"""``make catalogue``: the catalogue search, its Pareto fronts and checks -> reports/.

Writes ``catalogue.md`` (pruning counts, the top 20 feasible networks with
admittance, values, J, RMS, static stiffness, sag and ride frequency, where S0-S3b rank
and how close they come to their own optima, the comparison at equal static stiffness,
the Pareto fronts and hypervolumes, the best network checked by time simulation with the
ideal and the fluid inerter, and the conclusions computed from these numbers),
``catalogue_pareto.png``, ``catalogue_stiffness.png``, ``catalogue_ranking.csv`` (every
network), ``catalogue_stiffness.csv``, ``catalogue_pareto.csv`` (the fronts, thinned) and
``catalogue_hypervolume.csv``.  Every design must carry the car: each strut's static
stiffness within 10-100 kN/m (:data:`lti.problem.DEFAULT_CONSTRAINTS`).
Every number is computed here; the paper's values (Table 3 designs) appear only beside
ours.

What another machine reproduces (:mod:`lti.app.reproducible`): every tuned design (the
ranking, the paper layouts' own optima, the comparison at equal static stiffness) is
written to 4 significant digits, and its J, RMS, static values and rank are those of the
design as written; a spread of restarts is written to 1e-5 (below that it is rounding);
the hypervolumes to 6 significant digits.  The Pareto fronts are the archives of every
design the sweep's swarms evaluated, so another machine's rounding adds or drops a few of
their thousands of points (measured: 3087 against 3090 for S1 with J perturbed by 1e-15):
``catalogue_pareto.csv`` takes the point nearest each of fixed levels of body_acc, so it
changes only where such a point is the nearest, and ``catalogue_pareto.png`` draws every
point, so it may differ in a few pixels.
"""

from __future__ import annotations

import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lti.assessment import evaluate
from lti.catalogue import canonical_key, enumerate_networks
from lti.fitness import Weights, baseline_rms, fitness
from lti.model import OUTPUTS
from lti.network import Network
from lti.pareto import REFERENCE, evaluate_objectives, pareto, thinned, travel_constraints
from lti.presets import LAYOUTS
from lti.problem import DEFAULT_CONSTRAINTS, STATIC_STIFFNESS, static_stiffness_constraints
from lti.road import Road
from lti.scenario import Scenario
from lti.search import KIND_BOUNDS, PAPER_LAYOUTS, catalogue
from lti.suspension import Suspension
from lti.swarm import AGREE, PSOOptions, optimize
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import fluid_for
from nonlinear.simulator import Case, simulate

from ..reproducible import grid_design, printed_optimum
from .markdown import Prose, code, md_table, pct
from .output import maker_args, save_figure, write_csv, write_report

__all__ = ["compute", "build", "main", "Results", "TOLERANCE", "spread_value"]

GRADE, SPEED = "A", 10.0
#: Seed of the search (each network's seed is a hash of it and the expression).
SEARCH_SEED = 0
#: Seed of the paper layouts' own optimize runs (that of make tables).
OPT_SEED = 2024
#: A paper layout's J in the ranking must be within this (relative) of its own optimum.
TOLERANCE = 5e-3
#: Catalogue networks on the Pareto figure besides S0-S3b.
BEST_FEW = 3
#: Simulated time per case (s) and seeds of the simulation check.
SIM_DURATION, SIM_SEEDS = 600.0, (0, 1)
#: Points per front written to the CSV (the hypervolume uses all).
CSV_POINTS = 200
#: Significant digits of the Pareto CSV's objective values (an archive point is a swarm's
#: particle: another machine moves it by up to ~1e-6) and of the hypervolumes (measured to
#: move by ~1e-11).
PARETO_DIGITS, HV_DIGITS = 4, 6
#: Resolution of a spread of restarts' J (relative): below it the runs agree to rounding
#: (1e-16 to 1e-12 measured), and a constrained optimum's J moves by ~1e-7 on another
#: machine.
SPREAD_RESOLUTION = 1e-5
PARETO_2D = ("body_acc", "tire_load_max")
PARETO_3D = ("body_acc", "tire_load_max", "travel_max")
#: Static stiffnesses of the comparison at equal static stiffness (N/m, both struts).
STIFFNESSES = (10e3, 20e3, 40e3, 60e3, 80e3, 100e3)
#: Relative band around each: k0 within +-STIFFNESS_BAND (an exact equality would be an
#: equality constraint, a set of measure zero for the swarm when k0 is no single spring).
STIFFNESS_BAND = 5e-3
#: Catalogue networks compared at equal static stiffness, besides S0-S3b and the best
#: networks without an inerter.
EQUAL_BEST = 10
#: Runs per network and stiffness in that comparison.
EQUAL_RESTARTS = 2
#: The paper layouts' names by network expression.
PAPER = {LAYOUTS[p].network.expression: p for p in PAPER_LAYOUTS}

prose = Prose("catalogue")


@dataclass
class Results:
    """Everything catalogue.md is written from."""

    search: object  # the CatalogueResult (its counts: the catalogue's)
    own: dict  # paper layout -> OptimizedLayout (its own optimum)
    fronts: dict  # "free" / "travel" / "3d" -> {name: ParetoFront}
    pareto_layouts: dict  # name -> network expression
    sim: dict  # "rows": {design: {"exact_J", "ideal", "fluid"}}, "dt"
    seconds: dict
    equal: dict  # static stiffness (N/m) -> CatalogueResult of the compared networks

    @property
    def feasible(self) -> list:
        """The ranked rows that meet the constraints."""
        return [r for r in self.search.rows if math.isfinite(r.J)]

    @property
    def s3b(self) -> float:
        """S3b's J in the ranking, or at its own optimum when the catalogue does not hold
        it."""
        row = self.search.find(LAYOUTS["S3b"].network)
        return row.J if row is not None else self.own["S3b"].result.f


def _scenario() -> Scenario:
    return Scenario(road=GRADE, speed=SPEED)


def _best_paper(own: dict) -> str:
    """The paper layout (besides S0) whose own optimum is best."""
    return min((k for k in own if k != "S0"), key=lambda k: own[k].result.f)


def _simulate_best(best, own: dict) -> dict:
    """Exact and simulated J of S0, the best paper layout at its own optimum and the best
    network."""
    scen, paper = _scenario(), _best_paper(own)
    designs = {"S0 (Table 3)": Suspension("S0"), f"{paper} (its optimum)": own[paper].suspension,
               f"best: {best.network}": Suspension(best.network, front=best.front,
                                                    rear=best.rear)}
    cases = [Case(scen, s, fluid_for(s, "geometry") if mode == "fluid" else None,
                  label=f"{label}|{mode}")
             for label, s in designs.items()
             for mode in (("ideal", "fluid") if s.network.inerters else ("ideal",))]
    res = simulate(cases, SIM_DURATION, seeds=SIM_SEEDS)
    base, w = baseline_rms(HalfCar(), Road.iso(GRADE), SPEED), Weights().vector
    rows = {label: {"exact_J": evaluate(s, scen).J} for label, s in designs.items()}
    for key, r, ci in zip(res.labels, res.rms, res.ci95):
        label, mode = key.rsplit("|", 1)
        rows[label][mode] = {"rms": r, "J": float(fitness(r, base)[0]),
                             "J_ci": float(np.sum(w * ci / base) / w.sum())}
    return {"rows": rows, "dt": res.dt}


def compute(workers: int | None = None, options: PSOOptions = PSOOptions(),
            sim: bool = True, limits: tuple = (2, 2, 2, 5),
            stiffnesses: tuple = STIFFNESSES) -> Results:
    """Enumerate, search, optimise the paper layouts, compare at equal static stiffness,
    sweep the fronts and simulate.

    ``limits`` are the catalogue's (springs, dampers, inerters, max elements) and
    ``stiffnesses`` those of the comparison (N/m); smaller ones make a quick check.
    """
    seconds, scen, n = {}, _scenario(), workers or os.cpu_count() or 1

    def timed(key, fn, *args, **kwargs):
        t = time.perf_counter()
        out = fn(*args, **kwargs)
        seconds[key] = time.perf_counter() - t
        return out

    cat = timed("enumeration", enumerate_networks, *limits)
    with ProcessPoolExecutor(n) as ex:
        res = timed("search", lambda: catalogue(
            cat, scen, options=options, seed=SEARCH_SEED, executor=ex, workers=n
        ).with_designs(grid_design))
        own = timed("own optima", lambda: {name: printed_optimum(optimize(
            name, scen, options=options, seed=OPT_SEED, restarts=1, max_restarts=1,
            progress=False)) for name in PAPER_LAYOUTS})
        best = [r.network for r in res.rows if r.network not in PAPER][:BEST_FEW]
        layouts = {**{p: LAYOUTS[p].network.expression for p in ("S0", "S1", "S2", "S3b")},
                   **{f"#{res.rank(b)}": b for b in best}}
        equal = timed("equal stiffness", _equal_stiffness, res, scen, options, ex, n,
                      stiffnesses)
        fronts = {key: timed(f"pareto {key}", pareto, layouts, objs, scen,
                             constraints=(*DEFAULT_CONSTRAINTS, *travel_constraints(limit)),
                             options=options, seed=SEARCH_SEED, executor=ex)
                  for key, objs, limit in (("free", PARETO_2D, None),
                                           ("travel", PARETO_2D, "S0"), ("3d", PARETO_3D, None))}
    sim_out = timed("simulation", _simulate_best, res.rows[0], own) if sim else {}
    return Results(res, own, fronts, layouts, sim_out, seconds, equal)


def compared_networks(res) -> list[str]:
    """S0-S3b, the best feasible catalogue networks and the best ones without an inerter,
    each once (up to renaming and order)."""
    feasible = [r.network for r in res.rows if math.isfinite(r.J)]
    out: dict = {}
    for expr in (*PAPER, *feasible[:EQUAL_BEST],
                 *[n for n in feasible if not Network(n).inerters][:2]):
        out.setdefault(canonical_key(expr), expr)
    return list(out.values())


def _equal_stiffness(res, scen, options, ex, workers, stiffnesses=STIFFNESSES) -> dict:
    """Every compared network tuned at each static stiffness (N/m), designs as written."""
    nets = compared_networks(res)
    return {k: catalogue(
        nets, scen, options=options, seed=SEARCH_SEED, restarts=EQUAL_RESTARTS,
        max_restarts=2 * EQUAL_RESTARTS, executor=ex, workers=workers,
        constraints=static_stiffness_constraints(k * (1 - STIFFNESS_BAND),
                                                 k * (1 + STIFFNESS_BAND))
    ).with_designs(grid_design) for k in stiffnesses}


def spread_value(spread: float) -> float:
    """A spread of restarts' J rounded to :data:`SPREAD_RESOLUTION` (0: they agree to
    rounding); ``inf`` as it is."""
    if not math.isfinite(spread):
        return spread
    return round(spread / SPREAD_RESOLUTION) * SPREAD_RESOLUTION


# ---------------------------------------------------------------------------------------
# writing


def _values(v: dict) -> str:
    return ", ".join(f"{k}={x:.4g}" for k, x in v.items())


def _axles(static: dict, key: str, scale: float) -> str:
    v = static.get(key, {})
    return " / ".join(f"{v[ax] * scale:.3g}" for ax in ("front", "rear")) if v else "-"


def _intro(R: Results) -> list[str]:
    s, kb = R.search.settings, KIND_BOUNDS
    return prose.lines(
        "intro", grade=GRADE, speed=SPEED, particles=s["pso"]["particles"],
        iterations=s["pso"]["iterations"], restarts=s["restarts"],
        max_restarts=s["max_restarts"], agree=AGREE, k_lo=kb["spring"][0] / 1e3,
        k_hi=kb["spring"][1] / 1e3, c_lo=kb["damper"][0], c_hi=kb["damper"][1],
        b_lo=kb["inerter"][0], b_hi=kb["inerter"][1], k0_lo=STATIC_STIFFNESS[0] / 1e3,
        k0_hi=STATIC_STIFFNESS[1] / 1e3)


def _counts(R: Results) -> list[str]:
    left = list(R.search.counts.items())
    return [*prose.table("counts", [[k, v, "" if i == 0 else left[i - 1][1] - v,
                                     prose.text(f"count_{k}")] for i, (k, v) in enumerate(left)]),
            ""]


def _top(R: Results) -> list[str]:
    s, s3b, top = R.search, R.s3b, list(enumerate(R.feasible[:20], start=1))
    spread = [spread_value(r.spread) for _, r in top]
    lines = [*prose.lines("top", s3b=s3b),
             *md_table(["#", "network", "J", "gain vs S3b", *OUTPUTS, "k0 kN/m", "sag mm",
                        "ride Hz", "runs, spread"],
                       [[i, code(r.network), f"{r.J:.4f}", f"{pct(r.J, s3b):+.1f} %",
                         *[f"{r.rms[k]:.4g}" for k in OUTPUTS],
                         _axles(r.static, "static_stiffness", 1e-3), _axles(r.static, "sag", 1e3),
                         _axles(r.static, "ride_omega", 1 / (2 * math.pi)),
                         f"{len(r.restarts)}, " + (f"< {SPREAD_RESOLUTION:.0e}" if v == 0 else
                                                   f"{v:.0e}") + ("" if r.confirmed else " ⚠")]
                        for (i, r), v in zip(top, spread)]),
             *prose.lines("unconfirmed")]
    infeasible = [code(r.network) for r in s.rows if not math.isfinite(r.J)]
    if infeasible:
        lines += prose.lines("infeasible", n=len(infeasible), networks=", ".join(infeasible))
    unconf = [code(r.network) for r in s.rows if not r.confirmed]
    extra = [r for r in s.rows if len(r.restarts) > s.settings["restarts"]]
    big = max(s.rows, key=lambda r: (spread_value(r.spread)
                                     if math.isfinite(r.spread) else -1, r.network))
    return lines + [
        *prose.table("admittances", [
            [i, code(r.network), "`" + str(Network(r.network).admittance()).replace(
                "**", "^").replace("*", "·") + "`", _values(r.front), _values(r.rear)]
            for i, r in top]),
        *prose.lines("stuck", extra=len(extra), unconfirmed=len(unconf), agree=AGREE,
                     which=f"({', '.join(unconf)})" if unconf else "",
                     spread=spread_value(big.spread), network=code(big.network),
                     command=s.check_command())]


def _equal_rows(R: Results) -> tuple[list, dict]:
    """The stiffnesses of the comparison (N/m), and each compared network's J at each
    (the networks in the order of the first stiffness's ranking)."""
    ks = sorted(R.equal)
    return ks, {r.network: [R.equal[k].find(r.network).J for k in ks]
                for r in R.equal[ks[0]].rows}


def _equal(R: Results, out: Path) -> list[str]:
    """The comparison at equal static stiffness (Smith & Wang 2004 compared struts so)."""
    ks, table = _equal_rows(R)
    write_csv(out / "catalogue_stiffness.csv",
              ["layout", "network", *[f"J_k0_{k:g}" for k in ks]],
              [[PAPER.get(n, ""), n, *js] for n, js in table.items()])
    return [*prose.lines("equal", band=STIFFNESS_BAND, restarts=EQUAL_RESTARTS),
            *md_table(["", "network", *[f"{k / 1e3:g} kN/m" for k in ks]],
                      [[PAPER.get(n) or ("no inerter" if not Network(n).inerters else ""),
                        code(n), *[f"{j:.4f}" if math.isfinite(j) else "-" for j in js]]
                       for n, js in table.items()]),
            *prose.lines("equal_figure")]


def _equal_figure(R: Results, out: Path) -> None:
    from .plotting import finish, plt  # lazy: matplotlib only for the figure

    ks, table = _equal_rows(R)
    fig, ax = plt.subplots(figsize=(8, 5))
    for n, js in table.items():
        b = bool(Network(n).inerters)
        ax.plot(np.array(ks) / 1e3, js, "-o" if n in PAPER else (":." if b else "--s"), ms=4,
                lw=1.2, label=PAPER.get(n, n) + ("" if b else " (no inerter)"))
    ax.set(xlabel="static stiffness k0 of each strut (kN/m)", ylabel="J (eq 24, S0 Table 3 = 1)",
           title=f"Each network tuned at equal static stiffness; road {GRADE} at {SPEED:g} m/s, "
                 "Table 2 car")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    finish(fig, save_figure, out / "catalogue_stiffness.png", dpi=110)


def _conclusions(R: Results) -> list[str]:
    """The report's conclusions, computed from its numbers."""
    feasible, s3b = R.feasible, R.s3b
    best = feasible[0]
    no_b = next((r for r in feasible if not Network(r.network).inerters), None)
    lines = prose.lines("conclusions", network=code(best.network), J=best.J,
                        gain=pct(best.J, s3b), s3b=s3b,
                        k0=_axles(best.static, "static_stiffness", 1e-3))
    if no_b is not None:
        with_b = next(r for r in feasible if Network(r.network).inerters)
        lines += prose.lines("no_inerter", network=code(no_b.network), J=no_b.J,
                             gain=pct(no_b.J, with_b.J), with_b=code(with_b.network),
                             J_b=with_b.J)
    for k in sorted(R.equal):  # the best with an inerter and without, and k | c tuned
        rows = [r for r in R.equal[k].rows if math.isfinite(r.J)]
        w = next((r for r in rows if Network(r.network).inerters), None)
        wo = next((r for r in rows if not Network(r.network).inerters), None)
        if w is not None and wo is not None:
            lines += prose.lines("at_k0", k0_kn=k / 1e3, with_b=code(w.network), J_b=w.J,
                                 without=code(wo.network), J=wo.J, gain=-pct(w.J, wo.J),
                                 J_kc=R.equal[k].find(LAYOUTS["S0"].network).J)
    return lines + [""]


def _paper(R: Results) -> list[str]:
    s, body = R.search, []
    for name in PAPER_LAYOUTS:
        lay, own = LAYOUTS[name], R.own.get(name)
        row = s.find(lay.network)
        if row is None:  # a catalogue smaller than the default may not hold it
            continue
        d = None if own is None else pct(row.J, own.result.f)
        body.append([name, code(lay.network.expression), s.rank(lay.network), f"{row.J:.4f}",
                     "-" if own is None else f"{own.result.f:.4f}", "-" if d is None else
                     f"{d:+.3f} % ({'yes' if abs(d) <= 100 * TOLERANCE else '**no**'})",
                     f"{evaluate(Suspension(name), _scenario()).J:.4f}", _values(row.front),
                     _values(lay.front.as_dict())])
    best, pb = s.rows[0], _best_paper(R.own)
    return [*prose.table("paper", body, seed=OPT_SEED, tolerance=TOLERANCE),
            *prose.lines("paper_best", network=code(best.network), J=best.J,
                         gain=pct(best.J, R.own[pb].result.f), paper=pb,
                         J_paper=R.own[pb].result.f)]


def _pareto(R: Results, out: Path) -> list[str]:
    free, trav, d3 = R.fronts["free"], R.fronts["travel"], R.fronts["3d"]
    base = next(iter(free.values())).baseline
    fronts = [(name, expr, (free[name], trav[name], d3[name]))
              for name, expr in R.pareto_layouts.items()]
    write_csv(out / "catalogue_hypervolume.csv",
              ["layout", "network", "hv_body_tire", "hv_body_tire_travel_le_S0",
               "hv_body_tire_travel"],
              [[name, expr, *(f.hypervolume for f in fs)] for name, expr, fs in fronts],
              digits=HV_DIGITS)
    write_csv(out / "catalogue_pareto.csv",
              ["case", "layout", "network", "body_acc", "tire_load_max", "body_acc_over_S0",
               "tire_load_max_over_S0", "front", "rear"],
              [[key, name, f.problem.network.expression, *f.F[i], *f.normalised[i],
                _values(d.front.as_dict()), _values(d.rear.as_dict())]
               for key, by_name in (("free", free), ("travel_le_S0", trav))
               for name, f in by_name.items() for i in thinned(f.normalised[:, 0], CSV_POINTS)
               for d in (f.design(i),)], digits=PARETO_DIGITS)
    return [*prose.table("pareto", [[name, code(expr), *(x for f in fs for x in (
                f"{f.hypervolume:.4f}", len(f.F)))] for name, expr, fs in fronts],
                         body=base[0], tire=base[1], reference=REFERENCE),
            *prose.lines("pareto_csv", points=CSV_POINTS, digits=PARETO_DIGITS)]


def _figure(R: Results, out: Path) -> None:
    from .plotting import finish, plt  # lazy: matplotlib only for the figure

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, key, title in ((axes[0], "free", "no travel limit"),
                           (axes[1], "travel", "each axle's travel <= S0's")):
        fronts = R.fronts[key]
        for i, (name, f) in enumerate(fronts.items()):
            label = name if name in LAYOUTS else f"{name} {f.problem.network.expression}"
            ax.plot(f.normalised[:, 0], f.normalised[:, 1], "-", lw=1.6,
                    color=colours[i % len(colours)], label=f"{label} (HV {f.hypervolume:.3f})")
        first = next(iter(fronts.values()))
        for name, m in {"S0": "o", "S1": "s", "S2": "^", "S3": "v", "S3b": "D"}.items():
            v = evaluate_objectives(first.problem, name) / first.baseline
            ax.plot(v[0], v[1], m, ms=8, mfc="none", mec="k", mew=1.4,
                    label=f"{name} Table 3" if key == "free" else None)
            ax.annotate(name, v[:2], textcoords="offset points", xytext=(5, 4), fontsize=8)
        ax.set(xlabel="body_acc / S0 (Table 3)", title=f"A{SPEED:g}: {title}",
               xlim=(0.45, 1.25), ylim=(0.9, 1.7))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel("tire_load_max / S0 (Table 3)")
    fig.suptitle("Pareto fronts (epsilon-constraint PSO sweep); open markers: the paper's "
                 "Table 3 designs (S3, all in series, lies far outside)")
    finish(fig, save_figure, out / "catalogue_pareto.png", dpi=110)


def _simulation(R: Results) -> list[str]:
    if not R.sim:
        return []
    rows = R.sim["rows"]
    body = [[code(label) if label.startswith("best") else label, f"{e['exact_J']:.4f}",
             *["-" if mode not in e else f"{e[mode]['J']:.4f} ± {e[mode]['J_ci']:.4f}"
               for mode in ("ideal", "fluid")],
             *[f"{(e.get('fluid') or e['ideal'])['rms'][i]:.4g}" for i in (0, 1)]]
            for label, e in rows.items()]
    pb, best = list(rows.values())[1:3]
    fluid = (prose.text("simulation_fluid", fluid=pct(best["fluid"]["J"], pb["fluid"]["J"]))
             if "fluid" in best and "fluid" in pb else "")
    return [*prose.table("simulation", body, duration=SIM_DURATION, seeds=len(SIM_SEEDS),
                         dt_ms=R.sim["dt"] * 1e3, grade=GRADE, speed=SPEED),
            *prose.lines("simulation_best", exact=pct(best["exact_J"], pb["exact_J"]),
                         ideal=pct(best["ideal"]["J"], pb["ideal"]["J"]), fluid=fluid)]


def build(out: Path, R: Results) -> None:
    """Write catalogue.md, the figure and the CSVs from computed results."""
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "catalogue_ranking.csv",
              ["rank", "network", "J", "runs", "spread", "confirmed", "seed", "front", "rear",
               *OUTPUTS, "k0_front", "k0_rear", "sag_front", "sag_rear"],
              [[i, r.network, r.J, len(r.restarts), spread_value(r.spread), r.confirmed, r.seed,
                _values(r.front), _values(r.rear), *[r.rms.get(k, math.inf) for k in OUTPUTS],
                *[r.static.get(q, {}).get(ax, math.inf) for q in ("static_stiffness", "sag")
                  for ax in ("front", "rear")]] for i, r in enumerate(R.search.rows, start=1)])
    _figure(R, out)
    _equal_figure(R, out)
    md = (_intro(R) + _conclusions(R) + _counts(R) + _top(R) + _paper(R) + _equal(R, out)
          + _pareto(R, out) + _simulation(R)
          + prose.lines("reproduce"))
    write_report(out / "catalogue.md", "\n".join(md) + "\n")


def main(argv=None) -> None:
    args, out = maker_args(__doc__, argv, ("--workers", dict(type=int, help="worker processes")),
                           ("--no-simulation", dict(action="store_true",
                                                    help="skip the time-simulation check")),
                           out_help="folder of the report")  # one BLAS thread, first
    t0 = time.perf_counter()
    R = compute(args.workers, sim=not args.no_simulation)
    build(out, R)
    print(f"wrote {args.out}/catalogue.md, its figures and CSVs in "
          f"{time.perf_counter() - t0:.0f} s (" + ", ".join(
              f"{k} {v:.1f} s" for k, v in R.seconds.items()) + ")")


if __name__ == "__main__":
    main()
