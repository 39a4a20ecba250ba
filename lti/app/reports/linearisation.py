"""The statistical linearisation of the fluid inerter against the simulator (issue 10).

Writes ``reports/linearisation.md`` and ``reports/linearisation_1to1.png``:

1. the linearisation error against simulation, with confidence intervals, for each of the
   validation cases of :data:`nonlinear.validation.VALIDATION_CASES` and the
   friction-dominated :data:`~nonlinear.validation.STRESS_CASES`; median and worst case
   and where it fails;
2. the figure: linearised against simulated RMS with the 1:1 line;
3. fluid-aware tuning against "tune the ideal inerter, then fit the fluid device" for S1,
   S2 and S3b, both checked by simulation;
4. the device designed from its geometry and oil for the same layouts;
5. every S_i(N) row of Tables 5-6 recomputed by linearisation beside the simulated value
   (one :class:`~nonlinear.study.Study`, run here or passed in) and the paper's.

Every sentence that states a finding is chosen from the computed values; the steps and
their wall times go to stderr, not into the report.  ``make validation``
(:mod:`lti.app.reports.validation`) writes it with the simulated (N) study it shares; run
alone as ``python -m lti.app.reports.linearisation [--out DIR] [--quick]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product
from pathlib import Path

import numpy as np

from lti import outputs, paper
from lti.fitness import Weights, baseline_rms, fitness
from lti.model import OUTPUTS
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions, optimize
from lti.vehicle import HalfCar
from nonlinear.device_geometry import OIL_GRADES, design_inerter
from nonlinear.fluid_inerter import DEFAULT_F0, FLUID_SETS, fluid_for
from nonlinear.fluid_tuning import LinearisedFluid
from nonlinear.linearise import FORCE_RATIO_MAX, FRICTION_SHARE_MAX, STUCK_RANGE, linearise
from nonlinear.sim_check import fitness_from_batches, paired_fitness_difference
from nonlinear.simulator import DEFAULT_VEPS, Case, default_dt, simulate
from nonlinear.study import Study, linearise_study, paired_difference, run_study
from nonlinear.validation import STRESS_CASES, VALIDATION_CASES, validate

from ..progress import stage, terminal_bar
from .markdown import Prose, md_table
from .nonlinear_tables import PAPER_N
from .output import maker_args, save_figure, write_report
from .plotting import finish, plt, strut_values

__all__ = ["main", "build", "Config", "validation_section", "tuning_section",
           "design_section", "tables_section", "report_args"]

prose = Prose("linearisation")



@dataclass(frozen=True)
class Config:
    """Sizes of the runs (the defaults make the committed report; ``quick`` the smoke test).

    Parameters
    ----------
    duration : float
        Simulated time per validation and tuning check, s (after the burn-in).
    seeds : tuple
        White-noise seeds of those simulations.
    options : PSOOptions
        PSO of the tuning and the design.
    restarts : int
        Restarts of the device design.
    cases : tuple
        Validation cases; stress cases.
    layouts : tuple
        Layouts tuned and designed.
    study_duration : float
        Simulated time of the (N) study when it is run here, s.
    """

    duration: float = 1200.0
    seeds: tuple = (0,)
    options: PSOOptions = PSOOptions(40, 200)
    restarts: int = 2
    cases: tuple = tuple(VALIDATION_CASES)
    stress: tuple = tuple(STRESS_CASES)
    layouts: tuple = ("S1", "S2", "S3b")
    study_duration: float = 600.0

    @classmethod
    def quick(cls) -> Config:
        """A few cases, short runs, a small swarm: for the smoke test."""
        pick = [c for c in VALIDATION_CASES if c.where == "A10"][:3]
        return cls(duration=60.0, options=PSOOptions(8, 6), restarts=1, cases=tuple(pick),
                   stress=tuple(STRESS_CASES[:1]), layouts=("S1",), study_duration=30.0)


def _pm(x: float, ci: float, scale: float = 100.0, nd: int = 1) -> str:
    return f"{scale * x:+.{nd}f} ± {scale * ci:.{nd}f}"


# -- 1. validation ---------------------------------------------------------------------------


def _flat(rows, attr_err="error", attr_ci=None):
    """(|error|, error, 95 % interval, row, output) over every compared output of ``rows``."""
    return [(abs(float(getattr(r, attr_err)[j])), float(getattr(r, attr_err)[j]),
             float(r.sim_ci[j] / r.sim[j] if attr_ci is None else getattr(r, attr_ci)[j]), r,
             OUTPUTS[j]) for r in rows for j in r.case.outputs]


def _worst(flat) -> tuple:
    """The entry of :func:`_flat` with the largest |error|."""
    return max(flat, key=lambda t: t[0])


def _where(t) -> str:
    """``body_acc of *case* on A10`` of an entry of :func:`_flat`."""
    return f"{t[4]} of *{t[3].case.label}* on {t[3].case.where}"


def _force_ratio(r) -> float:
    """The largest friction force ratio of a validation row's devices."""
    return float(np.max(r.linearised.force_ratio))


def _case_table(rows) -> list[str]:
    head = (["case", "road", "ideal vs sim.", "force ratio", "flag"]
            + [f"{outputs.label(o)} (%)" for o in OUTPUTS])
    body = [[r.case.label, r.case.where, f"{100 * r.ideal_gap:.0f} %", f"{_force_ratio(r):.2f}",
             "friction-dominated" if any(r.linearised.friction_dominated) else ""]
            + [f"{_pm(r.error[j], r.sim_ci[j] / r.sim[j])} "
               f"[{_pm(r.closure[j], r.closure_ci[j], nd=2)}]" if j in r.case.outputs else "–"
               for j in range(6)] for r in rows]
    return md_table(head, body)


def validation_section(rows, stress_rows, cfg: Config, figure: str) -> list[str]:
    """Lines of the validation section (tables, summary, figure link)."""
    allv, clos = _flat(rows), _flat(rows, "closure", "closure_ci")
    med, cmed = (float(np.median([a for a, *_ in f])) for f in (allv, clos))
    worst, cworst = _worst(allv), _worst(clos)
    within = sum(a <= 2 * ci for a, _, ci, *_ in allv)
    gaps, n_out = [r.ideal_gap for r in rows], len(allv)
    md = prose.lines(
        "validation", n_cases=len(rows), families="; ".join(sorted({r.case.family for r in rows})),
        roads=", ".join(sorted({r.case.where for r in rows})), duration=cfg.duration,
        plural="s" if len(cfg.seeds) > 1 else "", seeds=", ".join(map(str, cfg.seeds)),
        veps_mm=DEFAULT_VEPS * 1e3, gap_lo=100 * min(gaps), gap_hi=100 * max(gaps))
    md += _case_table(rows)
    md += prose.lines("summary", n_out=n_out, n_cases=len(rows), med=100 * med,
                      worst=100 * worst[1], worst_ci=100 * worst[2], worst_where=_where(worst),
                      within=within, cmed=100 * cmed, cworst=100 * cworst[1],
                      cworst_ci=100 * cworst[2], cworst_where=_where(cworst),
                      negative=sum(e < 0 for _, e, *_ in clos))
    if stress_rows:
        sw = _worst(_flat(stress_rows, "closure", "closure_ci"))
        flagged = [r for r in stress_rows if any(r.linearised.friction_dominated)]
        f0s, frs = [r.case.fluid.f0 for r in stress_rows], [_force_ratio(r) for r in stress_rows]
        md += prose.lines("stress", n=len(stress_rows), f0_lo=min(f0s), f0_hi=max(f0s),
                          fr_lo=min(frs), fr_hi=max(frs), worst=100 * sw[1],
                          worst_ci=100 * sw[2], where=_where(sw), flagged=len(flagged),
                          share_max=FRICTION_SHARE_MAX, ratio_max=FORCE_RATIO_MAX,
                          plain=100 * _worst(_flat(stress_rows))[1])
        md += _case_table(stress_rows)
    md += prose.lines("figure", figure=figure)
    return md


def figure_1to1(rows, stress_rows, path: Path) -> None:
    """Left: linearised against simulated RMS (both over the ideal inerter's), 1:1 line.
    Right: the paired closure error against the friction's force ratio."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11.5, 5.6),
                                 gridspec_kw=dict(width_ratios=(1.1, 1.0)))
    groups = [(fam, [r for r in rows if r.case.family == fam])
              for fam in sorted({r.case.family for r in rows})]
    groups += [("stress", stress_rows)] if stress_rows else []
    lo, hi = 1.0, 1.0
    for k, (fam, sel) in enumerate(groups):
        x, y, e, fr, ce, cci = (np.array(v) for v in zip(*[
            (r.sim[j] / r.ideal[j], r.linearised.rms[j] / r.ideal[j], r.sim_ci[j] / r.ideal[j],
             _force_ratio(r), 100 * r.closure[j], 100 * r.closure_ci[j])
            for r in sel for j in r.case.outputs]))
        lo, hi = min(lo, x.min(), y.min()), max(hi, x.max(), y.max())
        stress = fam == "stress"
        style = dict(fmt="osD^v<>ph"[k % 9], ms=4, lw=0.6, capsize=1.5,
                     label="friction-dominated (stress)" if stress else fam,
                     color="k" if stress else f"C{k}", mfc="none" if stress else None)
        ax.errorbar(x, y, xerr=e, **style)
        bx.errorbar(fr, ce, yerr=cci, **style)
    pad = 0.05 * (hi - lo)
    lim = [lo - pad, hi + pad]
    ax.plot(lim, lim, "k-", lw=0.8, label="1:1")
    ax.set(xlim=lim, ylim=lim, aspect="equal", xlabel="simulated RMS / ideal-inerter RMS",
           ylabel="linearised RMS / ideal-inerter RMS")
    ax.set_title("linearised against simulated RMS (bars: 95 % of the simulation)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    bx.axhline(0.0, color="k", lw=0.8)
    bx.set(xlabel="force ratio f0 / RMS non-friction force of the device (largest)",
           ylabel="closure error, linearised / simulated − 1 (%), paired")
    bx.set_title("the closure's own error (same road; bars: 95 %)", fontsize=9)
    bx.grid(alpha=0.3)
    fig.suptitle("Fluid inerter: statistical linearisation against simulation", fontsize=10)
    finish(fig, save_figure, path, dpi=110)


# -- 3. fluid-aware tuning -------------------------------------------------------------------


def _sim_pair(designs, road, speed, cfg):
    """Simulate designs [(suspension, fluid)] in one batch (common random numbers)."""
    where = Scenario(road, speed)
    cases = [Case(where, s, fl, label=f"d{i}") for i, (s, fl) in enumerate(designs)]
    return simulate(cases, cfg.duration, dt=default_dt(cases), seeds=cfg.seeds, store=(),
                    progress=terminal_bar("simulated check"))


def _a10(vehicle: HalfCar):
    """(road, speed, S0's RMS there, eq (24)'s weights summing to 1) of A10."""
    road, speed, w = Road.iso("A"), 10.0, Weights().vector
    return road, speed, baseline_rms(vehicle, road, speed), w / w.sum()


def tuning_section(cfg: Config, vehicle: HalfCar = HalfCar()):
    """(lines, results) of the fluid-aware tuning against ideal-then-fluid on A10."""
    road, speed, base, wv = _a10(vehicle)
    rows, res, summary = [], {}, []
    for name in cfg.layouts:
        one = dict(options=cfg.options, seed=1, restarts=1, max_restarts=1, progress=False)
        opts = (optimize(name, **one), optimize(name, model=LinearisedFluid(), **one))
        designs = [Suspension.of(o.front, o.rear) for o in opts]
        fluids = [fluid_for(s, "geometry", DEFAULT_F0) for s in designs]
        lins = [linearise(vehicle, s, fl, road, speed, veps=DEFAULT_VEPS)
                for s, fl in zip(designs, fluids)]
        J_itf, J_aw = (float(fitness(lin.rms, base)[0]) for lin in lins)
        bm = _sim_pair(list(zip(designs, fluids)), road, speed, cfg).batch_ms
        res[name] = dict(J_ideal=opts[0].result.f, J_aware=J_aw)
        for label, o, lin, J, b in zip(("ideal, then fluid", "fluid-aware"), opts, lins,
                                       (J_itf, J_aw), bm):
            Jsim, ci = fitness_from_batches(b, base, wv)
            rows.append([name, label, f"{strut_values(o.front)} / {strut_values(o.rear)}",
                         " / ".join(f"{c:.3g}" for c in lin.c_eq), f"{J:.4f}",
                         f"{Jsim:.4f} ± {ci:.4f}"])
        dJ, dci = paired_fitness_difference(bm[0], bm[1], base, wv)
        sig = abs(dJ) > dci
        stuck = np.all(lins[1].sigma_v < STUCK_RANGE * DEFAULT_VEPS)
        summary.append(prose.text(
            "tuned", name=name, J_ideal=opts[0].result.f, J_itf=J_itf, J_aw=J_aw,
            gain=J_itf - J_aw, gain_pct=100 * (J_itf - J_aw) / J_itf, dJ=dJ, dci=dci,
            verdict=prose.text("gain_real" if sig and dJ > 0 else
                               "gain_noise" if not sig else "gain_against"),
            stuck=prose.text("tuned_stuck", below=STUCK_RANGE * DEFAULT_VEPS * 1e3)
            if stuck else ""))
    md = prose.table("tuning", rows, particles=cfg.options.particles,
                     iterations=cfg.options.iterations, f0=DEFAULT_F0, duration=cfg.duration)
    return md + [""] + summary + [""], res


# -- 4. designing the device -------------------------------------------------------------------


def design_section(cfg: Config, tuned: dict, vehicle: HalfCar = HalfCar()):
    """(lines, designs) of the device designed from its geometry for each layout (A10)."""
    road, speed, base, wv = _a10(vehicle)
    rows, summary, out = [], [], {}
    for name in cfg.layouts:
        d = design_inerter(name, options=cfg.options, seed=1, restarts=cfg.restarts,
                           progress=terminal_bar(f"design {name}"))
        sim = _sim_pair([(Suspension.of(d.front, d.rear), d.fluid())], road, speed, cfg)
        Jsim, ci = fitness_from_batches(sim.batch_ms[0], base, wv)
        out[name] = (d, Jsim, ci)
        devs = d.device_rows()
        rows += [[name, f"{r['axle']} {r['name']}", f"{r['bore_diameter'] * 1e3:.1f}",
                  f"{r['rod_diameter'] * 1e3:.1f}", f"{r['tube_diameter'] * 1e3:.2f}",
                  f"{r['bend_radius'] * 1e3:.1f}", f"{r['length']:.2f}",
                  f"{r['coil_length'] * 1e3:.0f}", d.grade, f"{r['b']:.0f}", f"{r['c1']:.3g}",
                  f"{r['c2']:.3g}", f"{r['c_eq']:.3g}", f"{r['sigma_v'] * 1e3:.3g}",
                  "; ".join(r["binding"]) or "–"] for r in devs]
        t = tuned.get(name)
        ref = prose.text("designed_ref", **t) if t else ""
        lo, hi = (f"{f(r['corner_hz'] for r in devs):.2g}" for f in (min, max))
        held = prose.text("held_friction" if all(r["friction_share"] > 0.5 for r in devs)
                          else "held_damping")
        verdict = (prose.text("designed_stuck", sigma=1e3 * max(r["sigma_v"] for r in devs),
                              held=held)
                   if all(r["stuck"] for r in devs) else
                   prose.text("designed_inerter", band=lo if lo == hi else f"{lo}–{hi}"))
        summary.append(prose.text("designed", name=name, J=d.J, Jsim=Jsim, ci=ci, ref=ref,
                                  verdict=verdict))
    md = prose.table("design", rows, f0=DEFAULT_F0, oils=", ".join(g[2:] for g in OIL_GRADES),
                     particles=cfg.options.particles, iterations=cfg.options.iterations,
                     restarts=cfg.restarts, duration=cfg.duration)
    return md + [""] + summary + [""], out


# -- 5. Tables 5-6 -----------------------------------------------------------------------------


def tables_section(study: Study, vehicle: HalfCar = HalfCar()) -> list[str]:
    """Every S_i(N) row of Tables 5-6: linearised, simulated (the study) and the paper's.

    Beside the RMS, the change from the ideal inerter (S_i(N)/S_i - 1): linearised against
    the exact ideal RMS, simulated against the study's own ideal run on the same road
    (paired, :func:`nonlinear.study.paired_difference`), which cancels the sampling error
    that the slow modes of some layouts leave in a 600 s run.
    """
    md = prose.lines("rows", f0=DEFAULT_F0, duration=study.duration,
                     seeds=", ".join(map(str, study.seeds)))
    diffs, changes, selfcheck = [], [], {}
    ls = linearise_study(vehicle=vehicle)
    for i, (part, what, tab) in enumerate(
            (("body", "body acceleration (m/s²), Table 5", paper.TABLE5_BODY_ACC),
             ("pitch", "pitch acceleration (rad/s²), Table 6", paper.TABLE6_PITCH_ACC))):
        rows = []
        for mode, name in product(FLUID_SETS, ("S1", "S2", "S3", "S3b")):
            cells, cc = [f"{name}(N)", mode], []
            for j, case in enumerate(paper.ROAD_CASES):
                lin = ls.linearised[(name, case, mode)].rms[i]
                exact = ls.ideal[(name, case)][i]
                r, ci = (x[i] for x in study.rms(name, case, mode))
                rl, cil = (x[i] for x in study.rms(name, case, "linear"))
                # the simulator's own error on the ideal inerter, whose RMS is known
                selfcheck[(name, case)] = (rl / exact - 1, cil / exact)
                dch, dci = (x[i] for x in paired_difference(study, (name, case, mode),
                                                            (name, case, "linear")))
                lch = lin / exact - 1
                diffs.append((abs(lin / r - 1), lin / r - 1, ci / r, name, mode, case, part))
                changes.append((abs(lch - dch), lch - dch, dci, name, mode, case, part))
                cells.append(f"{lin:.4f} / {r:.4f} ± {ci:.4f} / {tab[PAPER_N[name]][j]}")
                cc.append(f"{100 * lch:+.2f} / {_pm(dch, dci, nd=2)}")
            rows.append(cells + ["; ".join(cc)])
        md += prose.table("rows_table", rows, what=what) + [""]
    bad = sorted({n for (n, c), (e, ci) in selfcheck.items() if abs(e) > 2 * ci})
    if bad:
        worst = max(((k, v) for k, v in selfcheck.items() if k[0] in bad),
                    key=lambda kv: abs(kv[1][0]))
        md += prose.lines("selfcheck", bad=", ".join(bad), worst=100 * worst[1][0],
                          name=worst[0][0], case=worst[0][1], ci=100 * worst[1][1],
                          duration=study.duration)
    keep = [d for d in diffs if d[3] not in bad]
    keep.sort(reverse=True)
    changes.sort(reverse=True)
    med = float(np.median([d[0] for d in keep]))
    within = sum(d[0] <= d[2] for d in keep)
    w, cw = keep[0], changes[0]
    cwithin = sum(c[0] <= 2 * c[2] for c in changes)
    md += prose.lines(
        "rows_summary", without=" (without " + ", ".join(bad) + ")" if bad else "",
        n=len(keep), med=100 * med, within=within, w=100 * w[1], w_name=w[3], w_mode=w[4],
        w_case=w[5], w_part=w[6], w_ci=100 * w[2], nc=len(changes), cw=100 * cw[1],
        cw_name=cw[3], cw_mode=cw[4], cw_case=cw[5], cw_part=cw[6], cw_ci=100 * cw[2],
        cwithin=cwithin)
    return md


# -- the report --------------------------------------------------------------------------------


def build(out: Path, cfg: Config = Config(), study: Study | None = None) -> list[str]:
    """Compute everything and write linearisation.md and linearisation_1to1.png to ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    with stage(f"linearisation: {len(cfg.cases)} validation cases, {cfg.duration:g} s "
               "simulated each beside their linearisation"):
        rows = validate(cfg.cases, duration=cfg.duration, seeds=cfg.seeds,
                        progress=terminal_bar("validation cases"))
    stress = []
    if cfg.stress:
        with stage(f"linearisation: {len(cfg.stress)} friction-dominated stress cases"):
            stress = validate(cfg.stress, duration=cfg.duration, seeds=cfg.seeds,
                              progress=terminal_bar("stress cases"))
    fig = "linearisation_1to1.png"
    figure_1to1(rows, stress, out / fig)
    with stage(f"linearisation: fluid-aware tuning of {', '.join(cfg.layouts)} and its "
               "simulated check"):
        tune_md, tuned = tuning_section(cfg)
    with stage(f"linearisation: device design of {', '.join(cfg.layouts)} and its simulated "
               "check"):
        design_md, _ = design_section(cfg, tuned)
    if study is None:
        with stage(f"linearisation: the (N) study, {cfg.study_duration:g} s simulated per "
                   "case"):
            study = run_study(cfg.study_duration, progress=terminal_bar("(N) study"))
    md = prose.lines("intro")
    md += validation_section(rows, stress, cfg, fig)
    md += tune_md + design_md + tables_section(study)
    write_report(out / "linearisation.md", "\n".join(md) + "\n")
    return md


def report_args(description: str, argv=None) -> tuple[Path, Config]:
    """(output folder, :class:`Config`) from the command line of a report maker, after
    :func:`~lti.app.reports.output.start` (one BLAS thread: the same bytes on every run)."""
    args, out = maker_args(description, argv, ("--quick", dict(
        action="store_true", help="a few cases, short runs, a small swarm (a smoke test, not a "
                                  "report)")), out_help="output folder")
    return out, Config.quick() if args.quick else Config()


def main(argv=None) -> None:
    out, cfg = report_args(__doc__.splitlines()[0], argv)
    with stage(f"linearisation: linearisation.md and linearisation_1to1.png into {out}/"):
        build(out, cfg)


if __name__ == "__main__":
    main()
