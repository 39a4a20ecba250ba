"""``make tables``: the paper's Tables 3, 5 and 6 regenerated beside the paper's own numbers.

Writes ``reports/tables.md``, ``reports/reproduction.md``, CSV files and
``reports/pso_convergence.png``.  Everything is recomputed from fixed seeds; the paper's
values come from :mod:`lti.paper` and are only ever shown beside ours.  The (N) rows
(fluid inerters) are the statistical linearisation of each design, solved exactly
(:func:`nonlinear.study.linearise_study`); ``make validation`` checks them by time
simulation.  Nothing that changes from run to run (such as wall times) goes into the
files: the steps and their times go to stderr.  Nothing that changes from machine to
machine either (:mod:`lti.app.reproducible`): each optimum is written to 4 significant
digits, and its RMS and J are those of the design as written; every CSV number has 9.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import minimize_scalar

from lti import paper
from lti.fitness import Objective, fitness
from lti.model import OUTPUTS
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.road import DEFAULT_N1, Road
from lti.scenario import Scenario
from lti.suspension import Suspension, as_suspension
from lti.swarm import PSOOptions, optimize
from lti.vehicle import DEFAULT_TIRE_STIFFNESS, HalfCar
from nonlinear.study import LinearisedStudy, linearise_study

from ..progress import stage
from ..reproducible import printed_optimum
from . import nonlinear_tables as report_nonlinear
from .markdown import Prose, md_table, pct
from .markdown import fmt as _fmt
from .output import maker_args, save_figure, write_csv, write_report
from .plotting import finish, plt

__all__ = ["main", "Config", "evaluate", "build", "optimise_all"]

SEED = 2024
OPT_LAYOUTS = ("S1", "S2", "S3", "S3b")
#: which paper row each of our layouts is compared with
PAPER_ROW = {"S0": "S0", "S1": "S1", "S2": "S2", "S3": "S3", "S3b": "S3"}
#: tyre stiffnesses (N/m) and cut-offs n1 (cycle/m) of the sensitivity sweep
KT_SWEEP = (100e3, 150e3, 250e3, 300e3, 400e3)
N1_SWEEP = (0.005, 0.01, 0.02, 0.05)
#: the paper's designs whose Tables 5-6 rows we compare (S3 read as S3b)
COMPARED = ("S0", "S1", "S2", "S3b")
#: (column of OUTPUTS, name, the paper's table) of body and pitch acceleration
ACCEL = ((0, "body", paper.TABLE5_BODY_ACC), (1, "pitch", paper.TABLE6_PITCH_ACC))

prose = Prose("tables")


@dataclass(frozen=True)
class Config:
    """The modelling choices that the paper leaves open (defaults = ours).

    Parameters
    ----------
    kt : float
        Tyre stiffness of both axles, N/m.
    n1 : float
        Road filter cut-off, cycle/m.
    independent : bool
        Independent wheel inputs instead of the wheelbase delay.
    gain : float
        Factor on every RMS (the road is linear in its noise gain): ``sqrt(2)`` is eq (23)
        read literally with unit-intensity noise.
    """

    kt: float = DEFAULT_TIRE_STIFFNESS
    n1: float = DEFAULT_N1
    independent: bool = False
    gain: float = 1.0

    @property
    def vehicle(self) -> HalfCar:
        """The Table 2 car with this tyre stiffness."""
        return HalfCar().with_tire_stiffness(self.kt)

    def road(self, grade: str) -> Road:
        """The ISO grade with this cut-off."""
        return Road.iso(grade, n1=self.n1)


def evaluate(cfg: Config, suspension: Suspension | str, case: str) -> np.ndarray:
    """RMS vector (6,) of a design on one of the paper's road cases under ``cfg``."""
    grade, u = paper.ROAD_CASES[case]
    r = rms(cfg.vehicle, as_suspension(suspension), cfg.road(grade), u,
            independent=cfg.independent)
    return cfg.gain * np.array([r[k] for k in OUTPUTS])


def optimise_all(cfg: Config, options=PSOOptions(), travel="off", seed=SEED,
                 progress: bool | None = False):
    """PSO of every layout in :data:`OPT_LAYOUTS` on A10 under ``cfg``.

    ``progress`` as for :func:`lti.swarm.pso` (None: a bar per layout on a terminal).
    """
    a10 = Scenario(cfg.road("A"), 10.0, vehicle=cfg.vehicle, independent=cfg.independent)
    # one run per layout, as the paper's single PSO (its convergence figure, and the same
    # bytes on another machine: lti.app.reproducible)
    return {name: optimize(name, a10, objective=Objective(travel=travel), options=options,
                           seed=seed, restarts=1, max_restarts=1, progress=progress)
            for name in OPT_LAYOUTS}


def paper_differences(cfg: Config, names=COMPARED) -> list[tuple]:
    """(|difference| %, layout, case, "body" or "pitch", ours, paper) of every Table 5-6
    value of the paper's Table 3 designs ``names`` under ``cfg``."""
    out = []
    for n in names:
        for j, case in enumerate(paper.ROAD_CASES):
            r = evaluate(cfg, n, case)
            out += [(abs(pct(r[i], tab[PAPER_ROW[n]][j])), n, case, what, r[i],
                     tab[PAPER_ROW[n]][j]) for i, what, tab in ACCEL]
    return out


def paper_error(cfg: Config, names=COMPARED) -> dict:
    """Mean |difference| (%) from Tables 5-6 of body and pitch RMS, Table 3 designs."""
    d = paper_differences(cfg, names)
    return {n: float(np.mean([e[0] for e in d if e[1] == n])) for n in names}


@dataclass(frozen=True)
class Results:
    """Everything the tables and the reproduction report are written from."""

    cfg: Config
    options: PSOOptions
    opt: dict  # layout -> OptimizedLayout (eq 24, A10)
    opt_pen: dict  # the same with the travel penalty
    res_paper: dict  # layout -> case -> RMS (6,) of the Table 3 design
    res_opt: dict  # layout -> case -> RMS (6,) of our optimum
    study: LinearisedStudy | None = None  # the (N) rows

    @property
    def base(self) -> dict:
        """S0's RMS per case: eq (24)'s denominators."""
        return self.res_paper["S0"]

    def J(self, r, case) -> float:
        """Eq (24) of an RMS vector on a case."""
        return float(fitness(r, self.base[case])[0])


def compute(options: PSOOptions = PSOOptions(),
            study: LinearisedStudy | None = None) -> Results:
    """Run the optimisations and evaluate every design on every road case."""
    cfg = Config()
    with stage(f"tables: PSO of {', '.join(OPT_LAYOUTS)}, without and with the travel "
               "penalty"):
        # each optimum as the report writes it (lti.app.reproducible: 4 significant
        # digits, and its J that of the design as written)
        opt, opt_pen = ({n: printed_optimum(o) for n, o in
                         optimise_all(cfg, options, travel=t, progress=None).items()}
                        for t in ("off", "penalty"))
    res_paper = {n: {c: evaluate(cfg, n, c) for c in paper.ROAD_CASES}
                 for n in ("S0",) + OPT_LAYOUTS}
    res_opt = {n: {c: evaluate(cfg, o.suspension, c) for c in paper.ROAD_CASES}
               for n, o in opt.items()}
    return Results(cfg, options, opt, opt_pen, res_paper, res_opt, study)


def _intro(R: Results) -> list[str]:
    return prose.lines("intro", seed=SEED, particles=R.options.particles,
                       iterations=R.options.iterations, kt_kn=R.cfg.kt / 1e3, n1=R.cfg.n1)


def _table(out: Path, name: str, csv_header, rows) -> list[str]:
    """A section of tables.md (its title and header: the template's block ``section_<name>``)
    and its CSV file ``name``.csv: ``rows`` are pairs (the table's cells, the CSV's
    values)."""
    rows = list(rows)
    write_csv(out / f"{name}.csv", csv_header, [r[1] for r in rows])
    return prose.table(f"section_{name}", [r[0] for r in rows])


def _cases(R: Results):
    """(layout, index, case, our optimum's RMS (None for S0), the Table 3 design's RMS) of
    every layout on every road case."""
    for n in R.res_paper:
        for j, case in enumerate(paper.ROAD_CASES):
            yield n, j, case, R.res_opt.get(n, {}).get(case), R.res_paper[n][case]


def _accel_row(n, case, o, t3, pv):
    ocells = ["", ""] if math.isnan(o) else [_fmt(o), f"{pct(o, pv):+.1f}%"]
    return [n, case, *ocells, _fmt(t3), f"{pct(t3, pv):+.1f}%", _fmt(pv)], [n, case, o, t3, pv]


def _accel_rows(R: Results, i: int, tab) -> list:
    rows = [_accel_row(n, case, math.nan if o is None else o[i], t3[i], tab[PAPER_ROW[n]][j])
            for n, j, case, o, t3 in _cases(R)]
    if R.study is not None:
        rows += [_accel_row(n, case, math.nan, lin, pv)
                 for n, case, lin, pv in report_nonlinear.nonlinear_rows(R.study, i)]
    return rows


def _pair_row(n, case, o, t3, idx):
    def text(r):
        return "" if r is None else " / ".join(_fmt(r[i]) for i in idx)

    return ([n, case, text(o), text(t3)],
            [n, case, *(["", ""] if o is None else [o[i] for i in idx]), *(t3[i] for i in idx)])


def _j_row(R: Results, n, case, o, t3):
    jo, jt = math.nan if o is None else R.J(o, case), R.J(t3, case)
    return [n, case, "" if o is None else f"{jo:.4f}", f"{jt:.4f}"], [n, case, jo, jt]


def _tables(R: Results, out: Path) -> list[str]:
    """Tables 3, 5 and 6, travel, tyre load and J: tables.md's sections and the CSV files."""
    def t3_row(n, k):
        v = [s.as_dict()[k] for s in (R.opt[n].front, R.opt[n].rear, LAYOUTS[n].front,
                                      LAYOUTS[n].rear)]
        return [n, k, f"{v[0]:.0f} / {v[1]:.0f}", f"{v[2]:.0f} / {v[3]:.0f}"], [n, k, *v]

    md = _table(out, "table3",
                ["layout", "element", "ours_front", "ours_rear", "paper_front", "paper_rear"],
                (t3_row(n, k) for n in OPT_LAYOUTS for k in LAYOUTS[n].network.names))
    md += prose.table("penalty", [
        [n, ", ".join(f"{k}={o.front.as_dict()[k]:.0f}/{o.rear.as_dict()[k]:.0f}"
                      for k in LAYOUTS[n].network.names), f"{o.result.f:.4f}"]
        for n, o in R.opt_pen.items()])
    for name, (i, _, tab) in (("table5", ACCEL[0]), ("table6", ACCEL[1])):
        md += _table(out, name, ["layout", "case", "ours_opt", "ours_table3", "paper"],
                     _accel_rows(R, i, tab))
    for name, idx in (("travel", (2, 3)), ("tire_load", (4, 5))):
        md += _table(out, name,
                     ["layout", "case", "opt_front", "opt_rear", "table3_front", "table3_rear"],
                     (_pair_row(n, case, o, t3, idx) for n, _, case, o, t3 in _cases(R)))
    return md + _table(out, "J", ["layout", "case", "J_opt", "J_table3"],
                       (_j_row(R, n, case, o, t3) for n, _, case, o, t3 in _cases(R)))


def _conclusion(R: Results) -> list[str]:
    md = prose.lines("conclusion")
    base, j = R.base["C20"], list(paper.ROAD_CASES).index("C20")

    def gain(r):
        return " / ".join(f"{100 * (1 - r[i] / base[i]):.1f}" for i in (0, 1))

    rows = []
    for n in OPT_LAYOUTS:
        pN = PAPER_ROW[n] + "(N)"
        claimed = paper.CONCLUSION_1[pN]
        row = [n, f"{claimed[0]:.1f} / {claimed[1]:.1f} ({pN})",
               " / ".join(f"{100 * (1 - tab[pN][j] / tab['S0'][j]):.1f}" for _, _, tab in ACCEL),
               gain(R.res_opt[n]["C20"]), gain(R.res_paper[n]["C20"])]
        if R.study is not None:
            row.append(gain(report_nonlinear.conclusion_c20(R.study, n)))
        rows.append(row)
    md += prose.table("c20" if R.study is None else "c20_fluid", rows)
    if R.study is not None:
        md += prose.lines("conclusion_fluid", f0=R.study.f0)
    return md


def build(out: Path, options: PSOOptions = PSOOptions(),
          study: LinearisedStudy | None = None) -> Results:
    """Write tables.md, the CSV files, the convergence figure and reproduction.md."""
    R = compute(options, study)
    md = _intro(R) + _tables(R, out) + _conclusion(R)
    write_report(out / "tables.md", "\n".join(md) + "\n")
    figure_convergence(out, R.opt)
    with stage("tables: reproduction.md (assumptions, their sensitivity, the fluid inerter)"):
        text = "\n".join(reproduction(R)) + "\n"
    write_report(out / "reproduction.md", text)
    return R


def figure_convergence(out: Path, opt) -> None:
    """PSO convergence history of every optimised layout -> pso_convergence.png."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for n, o in opt.items():
        ax.plot(o.result.history, label=f"{n}: J = {o.result.f:.4f}")
    ax.set_xlabel("iteration")
    ax.set_ylabel("global best J (eq 24)")
    ax.set_yscale("log")
    ax.set_title(f"PSO convergence, grade A, 10 m/s, seed {SEED}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    finish(fig, save_figure, out / "pso_convergence.png", dpi=110)


def _travel_vs_s0(R: Results) -> list[float]:
    """Front and rear RMS travel (% more than S0's) of the Table 3 designs S1, S2, S3b, A10."""
    base = R.base["A10"]
    return [pct(R.res_paper[n]["A10"][i], base[i]) for n in ("S1", "S2", "S3b") for i in (2, 3)]


def _assumptions(R: Results) -> list[str]:
    tr = _travel_vs_s0(R)
    return prose.lines("assumptions", kt_kn=R.cfg.kt / 1e3, n1=R.cfg.n1, tr_lo=min(tr),
                       tr_hi=max(tr))


def _sensitivity(R: Results) -> list[str]:
    md = prose.lines("sensitivity")
    variants = [("defaults", Config())]
    variants += [(f"kt = {k / 1e3:g} kN/m", Config(kt=k)) for k in KT_SWEEP]
    variants += [(f"n1 = {n1}", Config(n1=n1)) for n1 in N1_SWEEP]
    variants += [("independent wheel inputs (no delay)", Config(independent=True)),
                 ("eq (23) literal with unit-intensity noise (RMS × √2)",
                  Config(gain=math.sqrt(2)))]
    names = ("S0", "S1", "S2", "S3", "S3b")
    errors = [(label, paper_error(c, names)) for label, c in variants]
    md += md_table(["variant", *names, "mean S0–S2, S3b"],
                   [[label, *(f"{e[n]:.1f}" for n in names),
                     f"{np.mean([e[n] for n in COMPARED]):.1f}"] for label, e in errors])

    # best-fit tyre stiffness for S0's row (body and pitch, all four road cases); a
    # diagnostic, not used anywhere
    best = minimize_scalar(lambda logk: paper_error(Config(kt=10**logk), ("S0",))["S0"],
                           bounds=(4.5, 6.5), method="bounded", options=dict(xatol=1e-3))
    md += prose.lines("kt_fit", kt_kn=10**best.x / 1e3, error=best.fun)
    return md


def _delay_effect(R: Results) -> list[str]:
    rows = []
    for n in COMPARED:
        for case in ("A10", "C20"):
            d, i = R.res_paper[n][case], evaluate(Config(independent=True), n, case)
            rows.append([n, case, *(f"{pct(i[k], d[k]):+.1f}%" for k in (0, 1))])
    return prose.table("delay", rows)


def _s3_reading(R: Results) -> list[str]:
    e3 = paper_error(R.cfg, ("S3", "S3b"))
    s3 = R.res_paper["S3"]["A10"]
    return prose.lines("s3", how_far="far from" if e3["S3"] > 10 else "close to", e3=e3["S3"],
                       body=s3[0], paper_body=paper.TABLE5_BODY_ACC["S3"][0],
                       k2_kn=LAYOUTS["S3"].rear.as_dict()["k2"] / 1e3, J=R.J(s3, "A10"),
                       e3b=e3["S3b"], reading="S3b" if e3["S3b"] < e3["S3"] else "S3")


def _travel(R: Results) -> list[str]:
    tr = _travel_vs_s0(R)
    all_more = prose.text("travel_all_more") + " " if all(t > 0 for t in tr) else ""
    return (prose.table("travel", [[n, f"{tr[2 * k]:+.1f}%", f"{tr[2 * k + 1]:+.1f}%"]
                                   for k, n in enumerate(("S1", "S2", "S3b"))])
            + prose.lines("travel_note", all_more=all_more))


def _verdict(R: Results) -> list[str]:
    s0b = [pct(paper.TABLE5_BODY_ACC["S0"][j], R.res_paper["S0"][c][0])
           for j, c in enumerate(paper.ROAD_CASES)]
    s0_low, s0_rng = -float(np.mean(s0b)), (-max(s0b), -min(s0b))
    s2_pitch = -pct(R.res_paper["S2"]["A10"][1], paper.TABLE6_PITCH_ACC["S2"][0])
    errs = paper_error(R.cfg)
    worst = sorted(paper_differences(R.cfg), reverse=True)
    beaten = all(R.opt[n].result.f < R.J(R.res_paper[n]["A10"], "A10") for n in OPT_LAYOUTS)
    md = prose.lines("verdict", errors=", ".join(f"{n} {e:.1f} %" for n, e in errs.items()),
                     largest="; ".join(f"{n} {case} {what} {ours:.4f} vs {pv} ({d:.1f} %)"
                                       for d, n, case, what, ours, pv in worst[:4]),
                     s0_low=s0_low, s0_lo=s0_rng[0], s0_hi=s0_rng[1], s2_pitch=s2_pitch)
    md += prose.lines("beaten" if beaten else "not_beaten")
    rows = [[n, f"{R.opt[n].result.f:.4f}", f"{R.J(R.res_paper[n]['A10'], 'A10'):.4f}"]
            for n in OPT_LAYOUTS]
    return md + prose.table("verdict_table", rows) + prose.lines("convergence")


def reproduction(R: Results) -> list[str]:
    """Lines of reproduction.md."""
    md = prose.lines("reproduction")
    md += (_assumptions(R) + _sensitivity(R) + _delay_effect(R) + _s3_reading(R) + _travel(R)
           + _verdict(R))
    if R.study is not None:
        md += report_nonlinear.section(R.study)
    return md


def main(argv=None) -> None:
    args, out = maker_args(__doc__, argv, ("--no-nonlinear", dict(  # one BLAS thread
        action="store_true", help="skip the fluid-inerter study (the (N) rows and its report "
                                  "section)")))
    with stage(f"tables: tables.md, reproduction.md, CSV files and pso_convergence.png "
               f"into {out}/"):
        study = None
        if not args.no_nonlinear:
            with stage("tables: the (N) rows by statistical linearisation"):
                study = linearise_study()
        build(out, study=study)


if __name__ == "__main__":
    main()
