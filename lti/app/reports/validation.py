"""``make validation``: the fluid-inerter numbers of ``make tables`` checked by time simulation.

``make tables`` computes every S_i(N) by the statistical linearisation of its fluid
inerters (:func:`nonlinear.study.linearise_study`).  This report simulates the same study
(:func:`nonlinear.study.run_study`: 600 s per case, all cases on the same white noise) and
writes

* ``reports/validation.md``: the paper's claims on S_i(N) against S_i with paired 95 %
  intervals beside the linearised change, where in frequency the nonlinearity acts (Welch
  spectra, which a linearisation cannot give), the seal friction's effect and the
  geometry-derived parameters, simulated;
* through :func:`lti.app.reports.linearisation.build`, with the same simulated study,
  ``reports/linearisation.md`` and ``reports/linearisation_1to1.png``: the linearisation
  against the simulator on 28 validation cases, fluid-aware tuning, the device designed
  from its geometry, and every (N) row linearised beside simulated.

Every sentence that states a finding is chosen from the computed values; the steps and
their wall times go to stderr, not into the reports.  Run as
``python -m lti.app.reports.validation [--out DIR] [--quick]``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.signal import welch

from lti import paper
from nonlinear.fluid_inerter import DEFAULT_F0
from nonlinear.simulator import DEFAULT_VEPS
from nonlinear.study import LinearisedStudy, Study, linearise_study, paired_difference, run_study

from ..progress import stage, terminal_bar
from . import linearisation as report_linearisation
from . import nonlinear_tables as nl
from .markdown import Prose
from .output import write_report

__all__ = ["main", "build", "claims_section", "band_section", "friction_section",
           "geometry_section", "LOW_BAND_HZ"]

#: Upper edge of the band where the paper says the nonlinearity acts, Hz.
LOW_BAND_HZ = 3.0

prose = Prose("validation")


def _pm(x: float, ci: float) -> str:
    return f"{100 * x:+.2f} ± {100 * ci:.2f} %"


def claims_section(st: Study, ls: LinearisedStudy) -> list[str]:
    """The paper's claims on S_i(N) against S_i, simulated (paired) beside linearised."""
    rows, inside, worst = [], 0, (0.0, "", "", "")
    changes, significant = {}, {}
    for name in ("S1", "S2", "S3", "S3b"):
        ch, sig = [], []
        for j, case in enumerate(paper.ROAD_CASES):
            d, ci = paired_difference(st, (name, case, "table4"), (name, case, "linear"))
            lin = ls.change(name, case, "table4")
            pb, pp = nl.paper_change(name, j)
            rows.append([name, case, _pm(d[0], ci[0]), f"{100 * lin[0]:+.2f} %", f"{pb:+.1f} %",
                         _pm(d[1], ci[1]), f"{100 * lin[1]:+.2f} %", f"{pp:+.1f} %"])
            for i in (0, 1):
                gap = abs(lin[i] - d[i])
                inside += gap <= ci[i]
                if gap > worst[0]:
                    worst = (gap, name, case, ("body", "pitch")[i])
            ch.append(d[:2])
            sig.append(np.abs(d[:2]) > ci[:2])
        changes[name], significant[name] = ch, sig
    md = prose.table("claims", rows)
    n = 2 * len(rows)
    md += prose.lines("claims_inside", inside=inside, n=n, gap=100 * worst[0], name=worst[1],
                      case=worst[2], part=worst[3])
    return md + nl.claims_lines({k: changes[k] for k in nl.CLAIM_LAYOUTS},
                                {k: significant[k] for k in nl.CLAIM_LAYOUTS},
                                "in reproduction.md")


def band_section(st: Study) -> list[str]:
    """Share of the change of the output PSD below :data:`LOW_BAND_HZ`, C20 (Welch)."""
    fs = 1 / (st.result.t[1] - st.result.t[0])
    rows = []
    for name in nl.CLAIM_LAYOUTS:
        cells = [name]
        for k in (0, 1):
            f, PN = welch(st.y(name, "C20", "table4")[:, :, k], fs=fs, nperseg=2048, axis=-1)
            _, PL = welch(st.y(name, "C20", "linear")[:, :, k], fs=fs, nperseg=2048, axis=-1)
            dP = np.abs(PN - PL).mean(axis=0)
            cells.append(f"{100 * dP[f < LOW_BAND_HZ].sum() / dP.sum():.0f} %")
        rows.append(cells)
    return prose.table("band", rows, band=LOW_BAND_HZ) + prose.lines("band_note", band=LOW_BAND_HZ)


def friction_section(st: Study, runs: dict) -> list[str]:
    """Simulated RMS on C20 with f0 = 0, the default and 100 N (``runs[f0]``: studies)."""
    runs = {**runs, DEFAULT_F0: st}
    rms = {f0: {n: r.rms(n, "C20", "table4")[0] for n in nl.CLAIM_LAYOUTS}
           for f0, r in runs.items()}
    return nl.friction_lines(rms, DEFAULT_F0, prose)


def geometry_section(st: Study) -> list[str]:
    """Simulated body / pitch RMS on C20 with Table 4 and with geometry-derived devices."""
    rms = {(n, m): st.rms(n, "C20", m)[0] for n in nl.CLAIM_LAYOUTS
           for m in ("table4", "geometry")}
    return nl.geometry_lines(rms, prose, "")


def _study(duration: float, what: str, **kw) -> Study:
    with stage(f"validation: {what}, {duration:g} s simulated per case"):
        return run_study(duration, progress=terminal_bar(what), **kw)


def build(out: Path, cfg: report_linearisation.Config = report_linearisation.Config()
          ) -> list[str]:
    """Simulate the (N) study, write validation.md, then the linearisation report."""
    out.mkdir(parents=True, exist_ok=True)
    st = _study(cfg.study_duration, "the (N) study")
    runs = {f0: _study(cfg.study_duration, f"the (N) study with f0 = {f0:g} N, C20",
                       cases=("C20",), fluid_sets=("table4",), linear=(), f0=f0)
            for f0 in nl.FRICTION_F0}
    ls = linearise_study()
    md = prose.lines("intro", duration=st.duration, dt_ms=st.result.dt * 1e3,
                     seeds=", ".join(map(str, st.seeds)), f0=DEFAULT_F0,
                     veps_mm=DEFAULT_VEPS * 1e3)
    md += (claims_section(st, ls) + band_section(st) + friction_section(st, runs)
           + geometry_section(st))
    write_report(out / "validation.md", "\n".join(md) + "\n")
    report_linearisation.build(out, cfg, study=st)
    return md


def main(argv=None) -> None:
    out, cfg = report_linearisation.report_args(__doc__.splitlines()[0], argv)
    with stage(f"validation: validation.md, linearisation.md and linearisation_1to1.png into "
               f"{out}/"):
        build(out, cfg)


if __name__ == "__main__":
    main()
