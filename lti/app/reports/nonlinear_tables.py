"""The (N) rows of Tables 5-6 and the fluid-inerter part of ``reports/reproduction.md``.

Called by ``make tables`` (:mod:`lti.app.reports.tables`) with one
:class:`~nonlinear.study.LinearisedStudy` that the caller computes once and passes in (no
module-level cache): every S_i(N) by the statistical linearisation of its fluid inerters,
solved exactly (no time simulation, no sampling error).  ``make validation``
(:mod:`lti.app.reports.validation`) checks the same numbers by time simulation.  Every
sentence that states a finding is chosen from the computed values.
"""

from __future__ import annotations

import numpy as np

from lti import paper
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import (
    FLUID_SETS,
    FluidInerter,
    FluidParams,
    fluid_for,
    viscosity_from_table4,
)
from nonlinear.model import inerter_velocity_ratio
from nonlinear.study import LinearisedStudy, linearise_study

from .markdown import Prose, code

__all__ = ["nonlinear_rows", "section", "conclusion_c20", "paper_change",
           "claims_lines", "friction_lines", "geometry_lines", "PAPER_N", "CLAIM_LAYOUTS",
           "FRICTION_F0", "MAGNITUDE_AGREEMENT_PP"]

PAPER_N = {"S1": "S1(N)", "S2": "S2(N)", "S3": "S3(N)", "S3b": "S3(N)"}
#: Largest gap (percentage points) between our and the paper's relative change that we
#: still call a reproduction of the magnitude.
MAGNITUDE_AGREEMENT_PP = 2.0
#: The layouts whose (N) claims are judged (S3 read as ``b - (k2 | c)``).
CLAIM_LAYOUTS = ("S1", "S2", "S3b")
#: Seal frictions of the sensitivity study beside the default, N.
FRICTION_F0 = (0.0, 100.0)

prose = Prose("nonlinear_tables")


def nonlinear_rows(ls: LinearisedStudy, i: int):
    """Rows (label, case, rms, paper) of output ``i`` (0 body, 1 pitch) for the tables."""
    ptab = paper.TABLE5_BODY_ACC if i == 0 else paper.TABLE6_PITCH_ACC
    return [(f"{name}(N) {mode}", case, float(ls.rms(name, case, mode)[i]),
             ptab[PAPER_N[name]][j]) for mode in FLUID_SETS for name in ("S1", "S2", "S3", "S3b")
            for j, case in enumerate(paper.ROAD_CASES)]


def conclusion_c20(ls: LinearisedStudy, name: str):
    """(body, pitch) RMS of S_i(N) on C20 with Table 4 parameters, for conclusion (1)."""
    return tuple(float(x) for x in ls.rms(name, "C20", "table4")[:2])


def paper_change(name, j):
    """The paper's own relative change S_i(N)/S_i - 1 (%), body and pitch, case j."""
    pn, pl = PAPER_N[name], name if name != "S3b" else "S3"
    return [100 * (tab[pn][j] / tab[pl][j] - 1)
            for tab in (paper.TABLE5_BODY_ACC, paper.TABLE6_PITCH_ACC)]


def _table4_section() -> list[str]:
    rows = []
    for b, c1, c2 in paper.TABLE4:
        fi = FluidInerter.for_inertance(b)
        rows.append([f"{b:g}", f"{fi.length:.3f}", f"{fi.c1:.3e}", f"{c1:g}",
                     f"{fi.c1 / c1:.0f}x", f"{fi.c2:.3e}", f"{c2:.3e}", f"{fi.c2 / c2:.2f}",
                     f"{viscosity_from_table4(b, c2) * 1e6:.0f}"])
    c2b = [c2 / b for b, _, c2 in paper.TABLE4]
    nu = np.mean([viscosity_from_table4(b, c2) for b, _, c2 in paper.TABLE4])
    c1b = [c1 / b for b, c1, _ in paper.TABLE4]
    same = max(c2b) / min(c2b) - 1 < 0.01
    return prose.table("table4", rows) + prose.lines(
        "table4_note", same="the same" if same else "not the same", lo=min(c2b), hi=max(c2b),
        nu=nu * 1e6, oil=FluidInerter(1.0).oil.mu / FluidInerter(1.0).oil.rho * 1e6,
        c1_ratio=FluidInerter.for_inertance(800.0).c1 / 2500.0, c1b0=c1b[0], c1b1=c1b[1],
        c1b2=c1b[2], s0_c=LAYOUTS["S0"].front.as_dict()["c"])


def _locking_section() -> list[str]:
    c2b = [c2 / b for b, _, c2 in paper.TABLE4]
    corner = np.mean(c2b) / (2 * np.pi)
    rows, worst = [], 0.0
    for name in ("S1", "S2", "S3", "S3b"):
        lay = LAYOUTS[name]
        # on the Table 2 car, A10
        ideal, t4 = (inerter_velocity_ratio(HalfCar(), Suspension(name), fluid, Road.iso("A"), 10.0)
                     for fluid in (FluidParams(), fluid_for(name, "table4")))
        worst = max(worst, float(t4.max()))
        rows.append([name, code(lay.network.expression), f"{ideal[0]:.3f} / {ideal[1]:.3f}",
                     f"{t4[0]:.4f} / {t4[1]:.4f}"])
    return (prose.table("locking", rows, corner=corner, c2_lo=min(r[2] for r in paper.TABLE4),
                        c2_hi=max(r[2] for r in paper.TABLE4))
            + prose.lines("locked" if worst < 0.05 else "moving", worst=100 * worst))


def claims_lines(changes: dict, significant: dict | None, ratio_where: str) -> list[str]:
    """Counts and verdict on 'S1(N) and S3(N) deteriorate, S2(N) improves'.

    ``changes[name]`` is the relative change S_i(N)/S_i - 1 (cases, 2) of body and pitch
    with Table 4 devices, per road case of :data:`lti.paper.ROAD_CASES`; ``significant``
    the same shape of bools (a simulated change outside its 95 % interval), or None when
    every change counts (the linearisation has no sampling error).  ``ratio_where`` names
    where the velocity ratios are tabulated.
    """
    claims = {}
    for name in CLAIM_LAYOUTS:
        d = np.asarray(changes[name])
        sig = np.ones(d.shape, bool) if significant is None else np.asarray(significant[name])
        signs = np.sign(d) * sig
        gaps = [abs(100 * d[j, i] - p) for j in range(d.shape[0])
                for i, p in enumerate(paper_change(name, j))]
        claims[name] = (int((signs > 0).sum()), int((signs < 0).sum()), max(gaps))
    n_cells = 2 * len(paper.ROAD_CASES)
    expected = {"S1": (n_cells, 0), "S2": (0, n_cells), "S3b": (n_cells, 0)}
    held = {n: claims[n][:2] == expected[n] for n in claims}
    claim = (prose.text("claim_holds") if all(held.values()) else prose.text(
        "claim_partly", held=", ".join(f"{n}(N)" for n in held if held[n]) or "none"))
    close = [n for n in ("S1", "S3b") if claims[n][2] <= MAGNITUDE_AGREEMENT_PP]
    if len(close) == 2 and held["S1"] and held["S3b"]:
        magnitude = prose.text("magnitude_matches", s1=claims["S1"][2], s3b=claims["S3b"][2],
                               limit=MAGNITUDE_AGREEMENT_PP)
    else:
        magnitude = prose.text("magnitude_differs", limit=MAGNITUDE_AGREEMENT_PP, gaps=", ".join(
            f"{n}(N) {claims[n][2]:.1f}" for n in ("S1", "S3b")))
    p2 = sorted(abs(c) for j in range(len(paper.ROAD_CASES)) for c in paper_change("S2", j))
    return prose.lines("verdict", what="significant " if significant is not None else "",
                       counts="; ".join(f"{n}(N): {w} worse, {b} better"
                                        for n, (w, b, _) in claims.items()),
                       claim=claim, magnitude=magnitude, s2_gap=claims["S2"][2], p2_lo=p2[0],
                       p2_hi=p2[-1], ratio_where=ratio_where)


def _claims_section(ls: LinearisedStudy) -> list[str]:
    rows = []
    for name in ("S1", "S2", "S3", "S3b"):
        for j, case in enumerate(paper.ROAD_CASES):
            d = ls.change(name, case, "table4")
            pb, pp = paper_change(name, j)
            rows.append([name, case, f"{100 * d[0]:+.2f} %", f"{pb:+.1f} %",
                         f"{100 * d[1]:+.2f} %", f"{pp:+.1f} %"])
    md = prose.table("claims", rows)
    changes = {n: [ls.change(n, c, "table4")[:2] for c in paper.ROAD_CASES]
               for n in CLAIM_LAYOUTS}
    return md + claims_lines(changes, None, "above")


def friction_lines(rms: dict, default_f0: float, text: Prose) -> list[str]:
    """The seal-friction table on C20 with Table 4 devices, under the heading and above the
    note of ``text``'s blocks ``friction`` and ``friction_note``.

    ``rms[f0][name]`` is the RMS (6,) of layout ``name`` with seal friction ``f0`` (N), for
    ``f0`` in ``FRICTION_F0[0]``, ``default_f0`` and ``FRICTION_F0[1]``.
    """
    f0s = (FRICTION_F0[0], default_f0, FRICTION_F0[1])
    rows = [[name, *(f"{rms[f0][name][0]:.4f} / {rms[f0][name][1]:.4f}" for f0 in f0s)]
            for name in CLAIM_LAYOUTS]
    return ([text.text("friction"), ""]
            + prose.table("friction_table", rows, lo=f0s[0], f0=f0s[1], hi=f0s[2])
            + ["", text.text("friction_note"), ""])


def geometry_lines(rms: dict, text: Prose, how: str) -> list[str]:
    """Body / pitch RMS on C20 with Table 4 and geometry-derived devices, under the heading
    of ``text``'s block ``geometry``.

    ``rms[(name, mode)]`` is the RMS (6,) of layout ``name`` with fluid set ``mode``.
    """
    cells = []
    for n in CLAIM_LAYOUTS:
        t4, geo = rms[(n, "table4")], rms[(n, "geometry")]
        cells.append(f"{n}(N) {t4[0]:.4f}/{t4[1]:.4f} (Table 4) vs {geo[0]:.4f}/{geo[1]:.4f} "
                     "(geometry)")
    ratio = FluidInerter.for_inertance(800.0).c1 / paper.TABLE4[0][1]
    return [text.text("geometry"), "",
            prose.text("geometry_rms", how=how, cells="; ".join(cells), c1_ratio=ratio), ""]


def _friction_section(ls: LinearisedStudy) -> list[str]:
    runs = {f0: linearise_study(cases=("C20",), fluid_sets=("table4",), layouts=CLAIM_LAYOUTS,
                                linear=(), f0=f0, veps=ls.veps) for f0 in FRICTION_F0}
    runs[ls.f0] = ls
    rms = {f0: {n: st.rms(n, "C20", "table4") for n in CLAIM_LAYOUTS} for f0, st in runs.items()}
    return friction_lines(rms, ls.f0, prose)


def _geometry_section(ls: LinearisedStudy) -> list[str]:
    rms = {(n, m): ls.rms(n, "C20", m) for n in CLAIM_LAYOUTS for m in ("table4", "geometry")}
    return geometry_lines(rms, prose, " (linearised)")


def section(ls: LinearisedStudy) -> list[str]:
    """Markdown of the fluid-inerter study for reproduction.md."""
    md = prose.lines("section", f0=ls.f0, veps_mm=ls.veps * 1e3)
    return (md + _table4_section() + _locking_section() + _claims_section(ls)
            + _friction_section(ls) + _geometry_section(ls))
