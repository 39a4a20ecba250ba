"""The (N) rows of Tables 5-6 and the nonlinear part of ``reports/reproduction.md``.

Called by ``make tables`` (:mod:`lti.report_tables`).
"""

from __future__ import annotations

import numpy as np

from lti import paper
from lti.presets import LAYOUTS
from lti.report_tables import md_table
from lti.road import Road
from lti.vehicle import HalfCar

from .fluid_inerter import DEFAULT_F0, FluidInerter, FluidParams, viscosity_from_table4
from .model import build
from .study import FLUID_SETS, SEED, fluid_for, paired_difference, run_study

__all__ = ["nonlinear_rows", "section", "inerter_velocity_ratio", "conclusion_c20"]

PAPER_N = {"S1": "S1(N)", "S2": "S2(N)", "S3": "S3(N)", "S3b": "S3(N)"}
_STUDY = {}


def _study():
    if "s" not in _STUDY:
        _STUDY["s"] = run_study(600.0)
    return _STUDY["s"]


def nonlinear_rows(i: int):
    """Rows (label, case, rms, ci95, paper) of output ``i`` (0 body, 1 pitch) for the tables."""
    st = _study()
    ptab = paper.TABLE5_BODY_ACC if i == 0 else paper.TABLE6_PITCH_ACC
    rows = []
    for mode in FLUID_SETS:
        for name in ("S1", "S2", "S3", "S3b"):
            for j, case in enumerate(paper.ROAD_CASES):
                r, ci = st.rms(name, case, mode)
                rows.append((f"{name}(N) {mode}", case, float(r[i]), float(ci[i]),
                             ptab[PAPER_N[name]][j]))
    return rows


def conclusion_c20(name: str):
    """(body, pitch) RMS of S_i(N) on C20 with Table 4 parameters, for conclusion (1)."""
    r = _study().rms(name, "C20", "table4")[0]
    return float(r[0]), float(r[1])


def inerter_velocity_ratio(name: str, fluid, road=None, speed=10.0) -> np.ndarray:
    """RMS relative velocity across each inerter over the strut's, linear model (exact).

    The nonlinear terms are dropped (``c1 = f0 = 0``) and ``c2`` kept, so this shows what
    the parasitic damping alone does to the inerter's motion.
    """
    from lti.norm import delayed_covariance

    road = road or Road.iso("A")
    lay = LAYOUTS[name]
    v = HalfCar()
    if isinstance(fluid, dict):
        fluid = {k: FluidParams(c2=p.c2) for k, p in fluid.items()}
    m = build(v, lay.front, lay.rear, fluid)
    n0 = m.n_states
    A = np.zeros((n0 + 2, n0 + 2))
    A[:n0, :n0], A[:n0, n0:] = m.A, m.E
    A[n0, n0] = A[n0 + 1, n0 + 1] = -road.pole(speed)
    B1 = np.zeros(n0 + 2)
    B2 = np.zeros(n0 + 2)
    B1[n0] = B2[n0 + 1] = road.gain(speed)
    Cv = np.zeros((m.Cv.shape[0], n0 + 2))
    Cv[:, :n0] = m.Cv
    # strut relative velocity = derivative of travel: rows of A applied to the travel output
    Ct = np.zeros((2, n0 + 2))
    Ct[:, :n0] = m.C[2:4] @ m.A
    Ct[:, n0:] = m.C[2:4] @ m.E
    Cy = np.vstack([Cv, Ct])
    # an internal node with inertia but no spring has a free position (eigenvalue 0) that no
    # output sees: keep the observable part only, which is Hurwitz
    T = _observable_basis(A, Cy)
    P = delayed_covariance(T @ A @ T.T, T @ B1, T @ B2, road.delay(v.wheelbase, speed))
    var = np.diag(Cy @ T.T @ P @ T @ Cy.T)
    k = Cv.shape[0]
    return np.sqrt(var[:k] / var[k:])


def _observable_basis(A, C, tol=1e-9):
    """Orthonormal rows spanning the observable subspace of (A, C) (staircase iteration)."""
    Q = np.linalg.qr(C.T)[0].T
    while True:
        M = np.vstack([Q, Q @ A / np.linalg.norm(A, 2)])
        u, sv, vt = np.linalg.svd(M, full_matrices=False)
        Qn = vt[sv > tol * sv[0]]
        if Qn.shape[0] == Q.shape[0]:
            return Qn
        Q = Qn


def section() -> list[str]:
    """Markdown of the fluid-inerter study for reproduction.md."""
    st = _study()
    md = ["## The fluid inerter (issue 4)", "",
          f"Time simulation, {st.duration:.0f} s per case after a 20 s burn-in, step "
          f"{st.result.dt * 1e3:g} ms (ETD2RK, exact linear flow), seed {SEED}, all cases on "
          "the same white noise. 95 % confidence intervals from 20 batch means. Seal "
          f"friction f0 = {DEFAULT_F0:g} N, regularised with v_eps = 1 mm/s.", ""]
    # -- Table 4 against eq 21 --
    md += ["### Table 4 against eqs (14) and (21) (NOTES points 14-15)", "",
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
    md += ["", f"Table 4's c2/b is the same for all three rows ({min(c2b):.0f}–{max(c2b):.0f} "
           "1/s), as eq (21) says it must be for one geometry and oil; it implies a kinematic "
           f"viscosity of {nu * 1e6:.0f} cSt (about an ISO VG 100 oil at 40 °C, against our "
           f"VG 46). Its c1 is about {FluidInerter.for_inertance(800.0).c1 / 2500.0:.0f} times "
           "smaller than eq (21) gives for the same device, and its unit '(Ns/m)²' should be "
           f"N s²/m². The first row's c1/b = {c1b[0]:.2f} differs from the others' "
           f"({c1b[1]:.2f}, {c1b[2]:.2f}); its c1 = 2500 equals S0's front damper, probably "
           "a copy error.", ""]
    # -- what c2 does to the inerter --
    corner = np.mean(c2b) / (2 * np.pi)
    md += ["### What the parasitic damping does to each inerter (NOTES point 15)", "",
           f"Below c2/(2 pi b) = {corner:.0f} Hz the fluid inerter's force is dominated by its "
           f"parasitic damping ({min(r[2] for r in paper.TABLE4):.2g}–"
           f"{max(r[2] for r in paper.TABLE4):.2g} N s/m in Table 4, against 1–2.5·10³ N s/m "
           "for the suspension's own dampers), so the inerter hardly moves relative to its "
           "ends. RMS relative velocity across each inerter over the strut's own relative "
           "velocity (exact, linear, A10):", ""]
    rows = []
    for name in ("S1", "S2", "S3", "S3b"):
        ideal = inerter_velocity_ratio(name, FluidParams())
        t4 = inerter_velocity_ratio(name, fluid_for(name, "table4"))
        rows.append([name, "`" + LAYOUTS[name].network.expression.replace("|", "\\|") + "`",
                     f"{ideal[0]:.3f} / {ideal[1]:.3f}", f"{t4[0]:.4f} / {t4[1]:.4f}"])
    md += md_table(["layout", "network", "ideal inerter (front / rear)", "Table 4 c2"], rows)
    md += ["", "With Table 4's c2 the inerter branch is practically locked: S1's branch becomes "
           "its damper alone, S2's its 1 kN/m auxiliary spring alone, S3b's the pair k2 ∥ c. "
           "The (N) results below are therefore close to those layouts without the inerter.",
           ""]
    # -- (N) rows vs paper and the claims --
    md += ["### S_i(N) against S_i: the paper's claims", "",
           "Paired on the same road (common random numbers); relative change of RMS, "
           "S_i(N) over S_i, with 95 % CI, Table 4 fluid parameters:", ""]
    rows = []
    for name in ("S1", "S2", "S3", "S3b"):
        for case in paper.ROAD_CASES:
            d, ci = paired_difference(st, (name, case, "table4"), (name, case, "linear"))
            pn, pl = PAPER_N[name], name if name != "S3b" else "S3"
            j = list(paper.ROAD_CASES).index(case)
            pb = 100 * (paper.TABLE5_BODY_ACC[pn][j] / paper.TABLE5_BODY_ACC[pl][j] - 1)
            pp = 100 * (paper.TABLE6_PITCH_ACC[pn][j] / paper.TABLE6_PITCH_ACC[pl][j] - 1)
            rows.append([name, case, f"{100 * d[0]:+.2f} ± {100 * ci[0]:.2f} %",
                         f"{pb:+.1f} %", f"{100 * d[1]:+.2f} ± {100 * ci[1]:.2f} %",
                         f"{pp:+.1f} %"])
    md += md_table(["layout", "case", "body, ours", "body, paper", "pitch, ours", "pitch, paper"],
                 rows)
    verdict = []
    gaps = {}
    for name in ("S1", "S2", "S3b"):
        g = []
        for j, case in enumerate(paper.ROAD_CASES):
            d, _ = paired_difference(st, (name, case, "table4"), (name, case, "linear"))
            pn, pl = PAPER_N[name], name if name != "S3b" else "S3"
            for i, tab in ((0, paper.TABLE5_BODY_ACC), (1, paper.TABLE6_PITCH_ACC)):
                g.append(abs(100 * d[i] - 100 * (tab[pn][j] / tab[pl][j] - 1)))
        gaps[name] = max(g)
    for name in ("S1", "S2", "S3b"):
        signs = []
        for case in paper.ROAD_CASES:
            d, ci = paired_difference(st, (name, case, "table4"), (name, case, "linear"))
            signs.append(np.sign(d[:2]) * (np.abs(d[:2]) > ci[:2]))
        signs = np.array(signs)
        verdict.append((name, int((signs > 0).sum()), int((signs < 0).sum())))
    full = {"S1": (8, 0), "S2": (0, 8), "S3b": (8, 0)}
    claim = ("holds in every road case for both accelerations"
             if all((w, b) == full[n] for n, w, b in verdict)
             else "holds only in part (counts below)")
    p2 = sorted(abs(100 * (tab["S2(N)"][j] / tab["S2"][j] - 1))
                for tab in (paper.TABLE5_BODY_ACC, paper.TABLE6_PITCH_ACC) for j in range(4))
    p2 = (p2[0], p2[-1])
    md += ["", "Counts over the 4 road cases × (body, pitch) of significant deteriorations / "
           "improvements: " + "; ".join(f"{n}(N): {w} worse, {b} better" for n, w, b in verdict)
           + ".", "",
           "**Verdict on the paper's nonlinear claims.** 'S1(N) and S3(N) deteriorate, S2(N) "
           f"improves' {claim} (S3 read as `b - (k2 | c)`). The size of "
           f"the change also matches for S1(N) and S3b(N) (largest gap from the paper's own "
           f"relative change {gaps['S1']:.1f} and {gaps['S3b']:.1f} percentage points), which "
           "is strong evidence that the paper used Table 4's c2 in parallel with the "
           "inerter and the S3b reading. S2(N)'s improvement is real but tiny here "
           f"(largest gap {gaps['S2']:.1f} points from the paper's {p2[0]:.1f}–{p2[1]:.1f} %): "
           "its inerter is locked (velocity ratio above), so S2(N) is nearly S2 without "
           "the inerter branch, and a larger improvement would need a looser inerter than "
           "Table 4 gives. The all-series S3 reading shows no significant change.", ""]
    # -- below 3 Hz --
    md += ["### Where in frequency the nonlinearity acts", "",
           "Share of the change |PSD(S_i(N)) − PSD(S_i)| (Welch, same road) that lies below "
           "3 Hz, C20:", ""]
    from scipy.signal import welch

    rows = []
    for name in ("S1", "S2", "S3b"):
        cells = [name]
        for k in (0, 1):
            yN = st.y(name, "C20", "table4")[:, :, k]
            yL = st.y(name, "C20", "linear")[:, :, k]
            fs = 1 / (st.result.t[1] - st.result.t[0])
            f, PN = welch(yN, fs=fs, nperseg=2048, axis=-1)
            _, PL = welch(yL, fs=fs, nperseg=2048, axis=-1)
            dP = np.abs(PN - PL).mean(axis=0)
            cells.append(f"{100 * dP[f < 3].sum() / dP.sum():.0f} %")
        rows.append(cells)
    md += md_table(["layout", "body acceleration", "pitch acceleration"], rows)
    md += ["", "The paper says the nonlinearity acts 'mainly below 3 Hz' (Figs 7, 9); the "
           "shares above test that directly.", ""]
    # -- f0 sensitivity --
    md += ["### Sensitivity to the seal friction f0 (NOTES point 16), C20, Table 4", ""]
    rows = []
    sens = run_study(st.duration, cases=("C20",), fluid_sets=("table4",), linear=(), f0=0.0)
    sens100 = run_study(st.duration, cases=("C20",), fluid_sets=("table4",), linear=(),
                        f0=100.0)
    for name in ("S1", "S2", "S3b"):
        r0 = sens.rms(name, "C20", "table4")[0]
        r1 = sens100.rms(name, "C20", "table4")[0]
        r30 = st.rms(name, "C20", "table4")[0]
        rows.append([name, f"{r0[0]:.4f} / {r0[1]:.4f}", f"{r30[0]:.4f} / {r30[1]:.4f}",
                     f"{r1[0]:.4f} / {r1[1]:.4f}"])
    md += md_table(["layout", "f0 = 0 N (body / pitch)", f"f0 = {DEFAULT_F0:g} N (default)",
                  "f0 = 100 N"], rows)
    md += ["", "All three on the same road (same seed), so the differences are the friction's "
           "own effect.", ""]
    # -- geometry vs table 4 --
    md += ["### Table 4 against the geometry-derived parameters", "",
           "Body / pitch RMS on C20: "
           + "; ".join(
               f"{n}(N) {st.rms(n, 'C20', 'table4')[0][0]:.4f}/"
               f"{st.rms(n, 'C20', 'table4')[0][1]:.4f} (Table 4) vs "
               f"{st.rms(n, 'C20', 'geometry')[0][0]:.4f}/"
               f"{st.rms(n, 'C20', 'geometry')[0][1]:.4f} (geometry)"
               for n in ("S1", "S2", "S3b")) + ". The 1000× larger c1 of eq (21) changes "
           "little because the locked inerter barely moves.", ""]
    return md
