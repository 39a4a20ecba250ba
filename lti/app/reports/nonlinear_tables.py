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

from .markdown import code, md_table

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
    md = ["### Table 4 against eqs (14) and (21) (NOTES points 14-15)", "",
          "Geometry read as bore Ø 63 mm, rod Ø 25 mm, helix tube inner Ø 2.5 mm, bend "
          "radius 50 mm; oil ISO VG 46 at 40 °C (ρ = 870 kg/m³, μ = 0.040 Pa s).", ""]
    rows = []
    for b, c1, c2 in paper.TABLE4:
        fi = FluidInerter.for_inertance(b)
        rows.append([f"{b:g}", f"{fi.length:.3f}", f"{fi.c1:.3e}", f"{c1:g}",
                     f"{fi.c1 / c1:.0f}x", f"{fi.c2:.3e}", f"{c2:.3e}", f"{fi.c2 / c2:.2f}",
                     f"{viscosity_from_table4(b, c2) * 1e6:.0f}"])
    md += md_table(["b (kg)", "helix l (m)", "c1 eq 21 (N s²/m²)", "c1 Table 4", "ratio",
                    "c2 eq 21 (N s/m)", "c2 Table 4", "ratio", "ν implied by Table 4 (cSt)"],
                   rows)
    c2b = [c2 / b for b, _, c2 in paper.TABLE4]
    nu = np.mean([viscosity_from_table4(b, c2) for b, _, c2 in paper.TABLE4])
    c1b = [c1 / b for b, c1, _ in paper.TABLE4]
    same = max(c2b) / min(c2b) - 1 < 0.01
    md += ["", f"Table 4's c2/b is {'the same' if same else 'not the same'} for all three rows "
           f"({min(c2b):.0f}–{max(c2b):.0f} 1/s); eq (21) says it must be for one geometry "
           f"and oil. It implies a kinematic viscosity of {nu * 1e6:.0f} cSt (our oil: "
           f"{FluidInerter(1.0).oil.mu / FluidInerter(1.0).oil.rho * 1e6:.0f} cSt). Its c1 is "
           f"about {FluidInerter.for_inertance(800.0).c1 / 2500.0:.0f} times "
           "smaller than eq (21) gives for the same device, and its unit '(Ns/m)²' should be "
           f"N s²/m². The first row's c1/b = {c1b[0]:.2f} differs from the others' "
           f"({c1b[1]:.2f}, {c1b[2]:.2f}); its c1 = 2500 equals S0's front damper "
           f"({LAYOUTS['S0'].front.as_dict()['c']:g} N s/m), probably a copy error.", ""]
    return md


def _locking_section() -> list[str]:
    c2b = [c2 / b for b, _, c2 in paper.TABLE4]
    corner = np.mean(c2b) / (2 * np.pi)
    md = ["### What the parasitic damping does to each inerter (NOTES point 15)", "",
          f"Below c2/(2 pi b) = {corner:.0f} Hz the fluid inerter's force is dominated by its "
          f"parasitic damping ({min(r[2] for r in paper.TABLE4):.2g}–"
          f"{max(r[2] for r in paper.TABLE4):.2g} N s/m in Table 4, against 1–2.5·10³ N s/m "
          "for the suspension's own dampers), so the inerter hardly moves relative to its "
          "ends. RMS relative velocity across each inerter over the strut's own relative "
          "velocity (exact, linear, A10):", ""]
    rows, worst = [], 0.0
    for name in ("S1", "S2", "S3", "S3b"):
        lay = LAYOUTS[name]
        # on the Table 2 car, A10
        ideal, t4 = (inerter_velocity_ratio(HalfCar(), Suspension(name), fluid, Road.iso("A"), 10.0)
                     for fluid in (FluidParams(), fluid_for(name, "table4")))
        worst = max(worst, float(t4.max()))
        rows.append([name, code(lay.network.expression), f"{ideal[0]:.3f} / {ideal[1]:.3f}",
                     f"{t4[0]:.4f} / {t4[1]:.4f}"])
    md += md_table(["layout", "network", "ideal inerter (front / rear)", "Table 4 c2"], rows)
    if worst < 0.05:
        md += ["", f"With Table 4's c2 every inerter moves at most {100 * worst:.1f} % of its "
               "strut's velocity: the inerter branch is practically locked. S1's branch "
               "becomes its damper alone, S2's its 1 kN/m auxiliary spring alone, S3b's the "
               "pair k2 ∥ c. The (N) results below are therefore close to those layouts "
               "without the inerter.", ""]
    else:
        md += ["", f"With Table 4's c2 the inerters still move up to {100 * worst:.0f} % of "
               "their strut's velocity.", ""]
    return md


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
    claim = ("holds in every road case for both accelerations" if all(held.values())
             else "holds only for " + (", ".join(f"{n}(N)" for n in held if held[n]) or "none")
             + " (counts below)")
    close = [n for n in ("S1", "S3b") if claims[n][2] <= MAGNITUDE_AGREEMENT_PP]
    if len(close) == 2 and held["S1"] and held["S3b"]:
        magnitude = ("The size of the change also matches for S1(N) and S3b(N) (largest gaps "
                     f"{claims['S1'][2]:.1f} and {claims['S3b'][2]:.1f} percentage points, "
                     f"within {MAGNITUDE_AGREEMENT_PP:g}), which supports the reading that the "
                     "paper used Table 4's c2 in parallel with the inerter and the S3b "
                     "reading.")
    else:
        magnitude = ("The size of the change differs from the paper's (largest gaps: "
                     + ", ".join(f"{n}(N) {claims[n][2]:.1f}" for n in ("S1", "S3b"))
                     + f" percentage points, against an agreement threshold of "
                     f"{MAGNITUDE_AGREEMENT_PP:g}).")
    p2 = sorted(abs(c) for j in range(len(paper.ROAD_CASES)) for c in paper_change("S2", j))
    what = "significant " if significant is not None else ""
    return ["", f"Counts over the 4 road cases × (body, pitch) of {what}deteriorations / "
            "improvements: " + "; ".join(f"{n}(N): {w} worse, {b} better"
                                        for n, (w, b, _) in claims.items()) + ".", "",
            "**Verdict on the paper's nonlinear claims.** 'S1(N) and S3(N) deteriorate, "
            f"S2(N) improves' {claim} (S3 read as `b - (k2 | c)`). {magnitude} S2(N)'s change "
            f"here has a largest gap of {claims['S2'][2]:.1f} points from the paper's "
            f"{p2[0]:.1f}–{p2[-1]:.1f} %: with Table 4's c2 its inerter is locked (velocity "
            f"ratio {ratio_where}), so S2(N) is nearly S2 without the inerter branch.", ""]


def _claims_section(ls: LinearisedStudy) -> list[str]:
    md = ["### S_i(N) against S_i: the paper's claims", "",
          "Relative change of RMS, S_i(N) over S_i (linearised against the ideal inerter's "
          "exact RMS), Table 4 fluid parameters:", ""]
    rows = []
    for name in ("S1", "S2", "S3", "S3b"):
        for j, case in enumerate(paper.ROAD_CASES):
            d = ls.change(name, case, "table4")
            pb, pp = paper_change(name, j)
            rows.append([name, case, f"{100 * d[0]:+.2f} %", f"{pb:+.1f} %",
                         f"{100 * d[1]:+.2f} %", f"{pp:+.1f} %"])
    md += md_table(["layout", "case", "body, ours", "body, paper", "pitch, ours",
                    "pitch, paper"], rows)
    changes = {n: [ls.change(n, c, "table4")[:2] for c in paper.ROAD_CASES]
               for n in CLAIM_LAYOUTS}
    return md + claims_lines(changes, None, "above")


def friction_lines(rms: dict, default_f0: float, heading: str, note: str) -> list[str]:
    """The seal-friction table on C20 with Table 4 devices.

    ``rms[f0][name]`` is the RMS (6,) of layout ``name`` with seal friction ``f0`` (N), for
    ``f0`` in ``FRICTION_F0[0]``, ``default_f0`` and ``FRICTION_F0[1]``.
    """
    f0s = (FRICTION_F0[0], default_f0, FRICTION_F0[1])
    rows = [[name, *(f"{rms[f0][name][0]:.4f} / {rms[f0][name][1]:.4f}" for f0 in f0s)]
            for name in CLAIM_LAYOUTS]
    return ([heading, ""]
            + md_table(["layout", f"f0 = {f0s[0]:g} N (body / pitch)",
                        f"f0 = {f0s[1]:g} N (default)", f"f0 = {f0s[2]:g} N"], rows)
            + ["", note, ""])


def geometry_lines(rms: dict, heading: str, how: str) -> list[str]:
    """Body / pitch RMS on C20 with Table 4 and geometry-derived devices.

    ``rms[(name, mode)]`` is the RMS (6,) of layout ``name`` with fluid set ``mode``.
    """
    cells = []
    for n in CLAIM_LAYOUTS:
        t4, geo = rms[(n, "table4")], rms[(n, "geometry")]
        cells.append(f"{n}(N) {t4[0]:.4f}/{t4[1]:.4f} (Table 4) vs {geo[0]:.4f}/{geo[1]:.4f} "
                     "(geometry)")
    return [heading, "", f"Body / pitch RMS on C20{how}: " + "; ".join(cells)
            + ". Eq (21)'s c1 is "
            f"{FluidInerter.for_inertance(800.0).c1 / paper.TABLE4[0][1]:.0f}× Table 4's.", ""]


def _friction_section(ls: LinearisedStudy) -> list[str]:
    runs = {f0: linearise_study(cases=("C20",), fluid_sets=("table4",), layouts=CLAIM_LAYOUTS,
                                linear=(), f0=f0, veps=ls.veps) for f0 in FRICTION_F0}
    runs[ls.f0] = ls
    rms = {f0: {n: st.rms(n, "C20", "table4") for n in CLAIM_LAYOUTS} for f0, st in runs.items()}
    return friction_lines(rms, ls.f0, "### Sensitivity to the seal friction f0 (NOTES point "
                          "16), C20, Table 4", "Linearised, so the differences are the "
                          "friction's own effect (no sampling error).")


def _geometry_section(ls: LinearisedStudy) -> list[str]:
    rms = {(n, m): ls.rms(n, "C20", m) for n in CLAIM_LAYOUTS for m in ("table4", "geometry")}
    return geometry_lines(rms, "### Table 4 against the geometry-derived parameters",
                          " (linearised)")


def section(ls: LinearisedStudy) -> list[str]:
    """Markdown of the fluid-inerter study for reproduction.md."""
    md = ["## The fluid inerter (issue 4)", "",
          "Each fluid inerter of the Table 3 designs is replaced by its statistical "
          "linearisation (`nonlinear/linearise.py`: the ideal inerter with the equivalent "
          "damper `c_eq` of the Gaussian closure, iterated to its fixed point), and the "
          "linearised model is solved exactly (delayed Lyapunov equation): no time "
          f"simulation and no sampling error. Seal friction f0 = {ls.f0:g} N with the "
          f"simulator's law `f0 tanh(v / {ls.veps * 1e3:g} mm/s)`. `make validation` "
          "checks these numbers against 600 s time simulations with 95 % confidence "
          "intervals (`validation.md`; the (N) rows in `linearisation.md`, section 4), and "
          "adds where in frequency the nonlinearity acts.", ""]
    return (md + _table4_section() + _locking_section() + _claims_section(ls)
            + _friction_section(ls) + _geometry_section(ls))
