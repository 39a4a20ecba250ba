"""The report generators, into a temporary folder (never into reports/).

Besides the files being written, the numbers in them are checked: the CSV tables against the
first-principles frequency-domain RMS of conftest, and the curves drawn in the figures
(captured from each matplotlib figure as it is saved) against the dynamic-stiffness
frequency response and the road PSD written out in conftest.
"""

import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from conftest import (  # noqa: E402
    dynamic_stiffness_response,
    frequency_rms,
    road_psd_two_sided,
)

from lti.app.reports import bode as report_bode  # noqa: E402
from lti.app.reports import figures  # noqa: E402
from lti.app.reports import tables as report_tables  # noqa: E402
from lti.network import Strut  # noqa: E402
from lti.presets import LAYOUTS  # noqa: E402
from lti.road import Road  # noqa: E402
from lti.swarm import PSOOptions  # noqa: E402
from lti.vehicle import HalfCar  # noqa: E402


@pytest.fixture
def drawn(monkeypatch):
    """Capture, per saved file name, the (label, x, y) of every line of every axis.

    Report makers save through ``lti.app.reports.output.save_figure`` (an atomic writer),
    which each report module imports by name: the spy replaces every such binding."""
    import importlib

    from lti.app.reports import output

    out = {}
    save = output.save_figure

    def spy(fig, path, *args, **kwargs):
        out[Path(path).name] = [[(ln.get_label(), np.asarray(ln.get_xdata(), dtype=float),
                                  np.asarray(ln.get_ydata(), dtype=float))
                                 for ln in ax.get_lines()] for ax in fig.axes]
        return save(fig, path, *args, **kwargs)

    for name in ("bode", "catalogue", "events", "figures", "linearisation", "tables"):
        mod = importlib.import_module(f"lti.app.reports.{name}")
        monkeypatch.setattr(mod, "save_figure", spy)
    return out


def _read_csv(path):
    with open(path, newline="") as fh:
        return {(row["layout"], row["case"]): row for row in csv.DictReader(fh)}


def _one_sided_hz_psd(v, lay, road, speed, f_hz, k):
    """One-sided PSD per Hz of output k: 4 pi |H_f + H_r e^{-j w tau}|^2 S_two-sided(w)."""
    w = 2 * np.pi * f_hz
    H = dynamic_stiffness_response(v, lay.front, lay.rear, w)[:, k, :]
    tau = v.wheelbase / speed
    return 4 * np.pi * np.abs(H[:, 0] + H[:, 1] * np.exp(-1j * w * tau)) ** 2 * \
        road_psd_two_sided(road, w, speed)


def _frequency_rms_all(v, front, rear, road, speed):
    """RMS of the six outputs by frequency integration of the first-principles response."""
    return frequency_rms(lambda w: dynamic_stiffness_response(v, front, rear, w), road, speed,
                         v.wheelbase / speed)


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_bode_report(tmp_path, drawn):
    report_bode.main(["--out", str(tmp_path)])
    for name in ("bode_body_acc.png", "bode_pitch_acc.png", "bode_psd_A10.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    v = HalfCar()
    names = ("S0", "S1", "S2", "S3", "S3b")
    # Bode magnitudes: |H| in dB from each wheel's road to body (0) and pitch (1) acceleration
    for k, fname in ((0, "bode_body_acc.png"), (1, "bode_pitch_acc.png")):
        axes = drawn[fname]
        for j in (0, 1):  # front, rear road input
            assert len(axes[j]) == len(names)
            for n, (label, f_hz, db) in zip(names, axes[j]):
                assert label.startswith(f"{n}:")
                H = dynamic_stiffness_response(v, LAYOUTS[n].front, LAYOUTS[n].rear,
                                               2 * np.pi * f_hz)[:, k, j]
                np.testing.assert_allclose(db, 20 * np.log10(np.abs(H)), rtol=0, atol=1e-9)
    # analytic output PSDs on A10, one-sided per Hz
    axes = drawn["bode_psd_A10.png"]
    for k in (0, 1):
        for n, (label, f_hz, S) in zip(names, axes[k]):
            assert label == n
            ref = _one_sided_hz_psd(v, LAYOUTS[n], Road.iso("A"), 10.0, f_hz, k)
            np.testing.assert_allclose(S, ref, rtol=1e-8)


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_tables_report_linear_part(tmp_path):
    r = report_tables.build(tmp_path, options=PSOOptions(8, 5))
    text = (tmp_path / "tables.md").read_text()
    assert "Table 5: RMS body acceleration" in text and "| S1 | A10 |" in text
    rep = (tmp_path / "reproduction.md").read_text()
    assert "S3b is the reading that reproduces the paper" in rep
    for name in ("table3.csv", "table5.csv", "table6.csv", "travel.csv", "tire_load.csv",
                 "J.csv", "pso_convergence.png"):
        assert (tmp_path / name).exists()
    assert set(r.opt) == {"S1", "S2", "S3", "S3b"}

    v, road, u = HalfCar(), Road.iso("A"), 10.0

    def freq_rms(front, rear):  # all six outputs, first principles, frequency integration
        return _frequency_rms_all(v, front, rear, road, u)

    J = _read_csv(tmp_path / "J.csv")
    t5 = _read_csv(tmp_path / "table5.csv")
    t6 = _read_csv(tmp_path / "table6.csv")
    # S0 is eq (24)'s own baseline: J = 1 on every road case (NOTES 10)
    for case in ("A10", "A20", "C10", "C20"):
        assert float(J[("S0", case)]["J_table3"]) == pytest.approx(1.0, rel=1e-12)
    # S1's Table 3 design on A10 against the frequency-domain RMS (independent of lti.norm)
    s1, s0 = LAYOUTS["S1"], LAYOUTS["S0"]
    ref1 = freq_rms(s1.front, s1.rear)
    assert float(t5[("S1", "A10")]["ours_table3"]) == pytest.approx(ref1[0], rel=1e-7)
    assert float(t6[("S1", "A10")]["ours_table3"]) == pytest.approx(ref1[1], rel=1e-7)
    # the paper's column is Table 5's printed S1 A10 value (paper line 237)
    assert float(t5[("S1", "A10")]["paper"]) == 0.1456
    # J of our S1 optimum on A10 by eq (24) by hand from the frequency-domain RMS of the
    # design as table3.csv prints it (4 significant digits: every number of an optimum is
    # that of its printed design, so it can be recomputed from the report)
    ref0 = freq_rms(s0.front, s0.rear)
    printed = _printed_designs(tmp_path / "table3.csv")
    o = r.opt["S1"]
    assert (o.front.as_dict(), o.rear.as_dict()) == printed["S1"]
    ratio = freq_rms(Strut(s1.network, printed["S1"][0]),
                     Strut(s1.network, printed["S1"][1])) / ref0
    j_hand = (0.4 * ratio[0] + 0.2 * ratio[1] + 0.1 * (ratio[2] + ratio[3])
              + 0.1 * (ratio[4] + ratio[5]))
    assert float(J[("S1", "A10")]["J_opt"]) == pytest.approx(j_hand, rel=1e-7)
    assert float(t5[("S1", "A10")]["ours_opt"]) == pytest.approx(
        ratio[0] * ref0[0], rel=1e-7)


def _printed_designs(path) -> dict:
    """layout -> (front, rear) dicts of our optima in table3.csv, checking that every value
    is written with at most 4 significant digits."""
    out = {}
    with open(path, newline="") as fh:
        for row in csv.DictReader(fh):
            for key in ("ours_front", "ours_rear"):
                digits = row[key].replace(".", "").replace("-", "").strip("0")
                assert len(digits) <= 4, (row["layout"], row["element"], row[key])
            f, r = out.setdefault(row["layout"], ({}, {}))
            f[row["element"]], r[row["element"]] = float(row["ours_front"]), float(
                row["ours_rear"])
    return out


def _another_machine(monkeypatch, rel_design=1e-7, rel_rms=1e-14):
    """What another processor or BLAS does to ``make tables``: every PSO result's value off
    a bound moved by ``rel_design`` (relative, alternating signs; measured under 1e-15
    perturbations of J: 1e-7 typical, 1.4e-6 at most, lti.app.reproducible; a value on a
    bound did not move) and its J by 1e-13, and every exact RMS of a given design by
    ``rel_rms`` (pseudo-random signs; measured ~1e-15).  A value within ``rel_design`` of
    its grid point would flip (the boundary risk the module states): none is, at this
    test's seed and swarm (the nearest, S3's rear k1 = 24349.9932, is 2.8e-7 from 24350).
    The slow test in test_faults_reproducible.py perturbs J itself at make tables' own
    settings."""
    import dataclasses

    from lti import swarm

    pso = swarm.pso

    def moved_pso(func, lo, hi, *args, **kwargs):
        res = pso(func, lo, hi, *args, **kwargs)
        sign = np.where(np.arange(res.x.size) % 2 == 0, 1.0, -1.0)
        inside = (res.x > lo) & (res.x < hi)  # a value on a bound stays (as measured)
        x = np.where(inside, np.clip(res.x * (1 + sign * rel_design), lo, hi), res.x)
        return dataclasses.replace(res, x=x, f=res.f * (1 + 1e-13))

    monkeypatch.setattr(swarm, "pso", moved_pso)
    rms = report_tables.rms

    def noisy_rms(*args, **kwargs):
        out = rms(*args, **kwargs)
        return {k: v * (1 + rel_rms * math.sin(1e4 * v)) for k, v in out.items()}

    monkeypatch.setattr(report_tables, "rms", noisy_rms)


@pytest.mark.slow  # seconds: make test-slow (CI)
def test_tables_are_the_same_bytes_on_another_machine(tmp_path, monkeypatch):
    """Issue 23, item 22: the CSV files, the markdown and the figure of ``make tables`` do
    not change when another machine's rounding moves the PSO optima and the exact RMS
    (each optimum written to the digits its J determines, everything else to 9 significant
    digits, the figure without the matplotlib version)."""
    raw = {}

    def spy(where):
        printed = report_tables.printed_optimum

        def record(opt):
            raw.setdefault(where, []).append(opt.result.x)
            return printed(opt)
        return record

    from lti import swarm

    # not what this test is about, and most of its time: the tuning's time estimate (if
    # the verb still measures one without an on_estimate) and the sensitivity sweeps of
    # reproduction.md (which the slow test in test_faults_reproducible.py covers)
    monkeypatch.setattr(swarm, "estimate_tuning", lambda *a, **k: None, raising=False)
    monkeypatch.setattr(report_tables, "reproduction", lambda R: [f"J {R.opt['S1'].J!r}"])
    opts = PSOOptions(8, 5)
    for where in ("here", "there"):
        with monkeypatch.context() as m:
            if where == "there":
                _another_machine(m)
            m.setattr(report_tables, "printed_optimum", spy(where))
            (tmp_path / where).mkdir()
            report_tables.build(tmp_path / where, options=opts)
    # the optima did move, and the files are the same bytes
    moved = [np.max(np.abs(b / a - 1)) for a, b in zip(raw["here"], raw["there"])]
    assert len(moved) == 8 and max(moved) > 0.9e-7
    names = sorted(p.name for p in (tmp_path / "here").iterdir())
    assert len(names) == 9 and names == sorted(p.name for p in (tmp_path / "there").iterdir())
    for n in names:
        assert (tmp_path / "here" / n).read_bytes() == (tmp_path / "there" / n).read_bytes(), n


@pytest.mark.slow
def test_figures(tmp_path, drawn):
    figures.main(["--out", str(tmp_path), "--duration", "30"])
    for n in ("fig4_body_time", "fig5_pitch_time", "fig6_body_psd", "fig7_body_psd_N",
              "fig8_pitch_psd", "fig9_pitch_psd_N"):
        assert (tmp_path / f"{n}.png").stat().st_size > 10_000
    v = HalfCar()
    cases = {"A10": ("A", 10.0), "A20": ("A", 20.0), "C10": ("C", 10.0), "C20": ("C", 20.0)}
    # Figs 6 and 8: the analytic curves drawn over the Welch PSDs, four roads
    for k, fname in ((0, "fig6_body_psd.png"), (1, "fig8_pitch_psd.png")):
        for ax, (grade, u) in zip(drawn[fname], cases.values()):
            lines = {label: (f, y) for label, f, y in ax}
            for n in ("S0", "S1", "S2", "S3b"):
                label = "S0 analytic |H|²S" if n == "S0" else f"{n} analytic (ideal)"
                f, y = lines[label]
                ref = _one_sided_hz_psd(v, LAYOUTS[n], Road.iso(grade), u, f, k)
                np.testing.assert_allclose(y, ref, rtol=1e-8)
            # the simulated S0 (linear, 30 s: a single 20 s Welch segment, per-bin scatter
            # ~100 %) carries the analytic power over the plotted band.  With a correlation
            # time of ~0.3 s the segment holds ~60 independent samples: the band power has a
            # standard error of ~sqrt(2/60) = 18 %; bound at ~3 sigma (seed 8608: 1-9 %)
            f, P = lines["S0 simulated (Welch)"]
            _, S = lines["S0 analytic |H|²S"]
            assert np.sum(P) / np.sum(S) == pytest.approx(1.0, abs=0.5)
    # Figs 7 and 9: the analytic ideal curve of each panel, C20
    for k, fname in ((0, "fig7_body_psd_N.png"), (1, "fig9_pitch_psd_N.png")):
        for ax, n in zip(drawn[fname], ("S1", "S2", "S3b")):
            f, y = {label: (f, y) for label, f, y in ax}[f"{n} analytic |H|²S"]
            ref = _one_sided_hz_psd(v, LAYOUTS[n], Road.iso("C"), 20.0, f, k)
            np.testing.assert_allclose(y, ref, rtol=1e-8)
    # Figs 4 and 5: a 5 s window of the time histories, S0 first.  Its RMS against the
    # exact stationary RMS: 5 s is ~15 correlation times, a standard error of ~20 % on the
    # RMS; bound at ~3 sigma (seed 8608: 0.86-0.98)
    for k, fname in ((0, "fig4_body_time.png"), (1, "fig5_pitch_time.png")):
        for ax, (grade, u) in zip(drawn[fname], cases.values()):
            label, t, y = ax[0]
            assert label == "S0" and t[-1] - t[0] == pytest.approx(5.0, abs=0.02)
            s0 = LAYOUTS["S0"]
            exact = _frequency_rms_all(v, s0.front, s0.rear, Road.iso(grade), u)[k]
            assert 0.4 < math.sqrt(np.mean(y**2)) / exact < 1.6


@pytest.mark.slow  # a small catalogue search and its equal-stiffness study (about 10 s)
def test_catalogue_report_small(tmp_path):
    """The catalogue report on a tiny catalogue: feasible rows only, static columns, the
    equal-stiffness table, figures and CSVs (numbers are checked in test_search.py)."""
    from lti.app.reports import catalogue as rc
    from lti.swarm import PSOOptions

    R = rc.compute(workers=1, options=PSOOptions(6, 4), sim=False, limits=(1, 1, 1, 3),
                   stiffnesses=(10e3, 40e3))
    rc.build(tmp_path, R)
    md = (tmp_path / "catalogue.md").read_text()
    for part in ("## Conclusions", "## The top 20", "## At equal static stiffness",
                 "k0 kN/m", "sag mm", "ride Hz", "catalogue_stiffness.png"):
        assert part in md, part
    assert (tmp_path / "catalogue_stiffness.png").read_bytes()[:4] == b"\x89PNG"
    head = (tmp_path / "catalogue_ranking.csv").read_text().splitlines()[0]
    assert "k0_front" in head and "sag_rear" in head
    for r in R.search.rows:  # every ranked design carries the car
        if r.J < float("inf"):
            assert 10e3 * (1 - 1e-9) <= r.static["static_stiffness"]["front"] <= 100e3


def test_catalogue_rows_are_their_printed_designs():
    """Issue 23, item 22: a catalogue row is written as its design to 4 significant digits
    (meeting the static-stiffness constraint, springs in series), its J and RMS those of
    that design: checked against eq (24) by hand from the frequency-domain RMS; the
    ranking is redone on those J."""
    from lti.app.reports import catalogue as rc
    from lti.app.reproducible import grid_design
    from lti.fitness import Objective
    from lti.problem import DEFAULT_CONSTRAINTS
    from lti.search import CatalogueResult, Task, tune

    scen = rc._scenario()
    rows = [tune(Task(e, scen, Objective(), DEFAULT_CONSTRAINTS, PSOOptions(8, 4), seed=1,
                      restarts=1, max_restarts=1)) for e in ("k1 | (b - c)", "(k1 - k2) | c")]
    res = CatalogueResult(rows=tuple(rows), settings={}, scenario=scen).with_designs(grid_design)
    assert [r.J for r in res.rows] == sorted(r.J for r in res.rows)
    v, road = HalfCar(), Road.iso("A")
    s0 = LAYOUTS["S0"]
    ref0 = _frequency_rms_all(v, s0.front, s0.rear, road, 10.0)
    for r in res.rows:
        for value in (*r.front.values(), *r.rear.values()):
            assert float(f"{value:.4g}") == value, (r.network, value)
        ratio = _frequency_rms_all(v, Strut(r.network, r.front), Strut(r.network, r.rear),
                                   road, 10.0) / ref0
        j_hand = (0.4 * ratio[0] + 0.2 * ratio[1] + 0.1 * (ratio[2] + ratio[3])
                  + 0.1 * (ratio[4] + ratio[5]))
        assert r.J == pytest.approx(j_hand, rel=1e-7)
        assert r.rms["body_acc"] == pytest.approx(ratio[0] * ref0[0], rel=1e-7)
    series = res.find("(k1 - k2) | c")  # k0 = k1 k2 / (k1 + k2) >= 10 kN/m, a constraint
    k0 = [1 / (1 / d["k1"] + 1 / d["k2"]) for d in (series.front, series.rear)]
    assert min(k0) >= 10e3 and series.static["static_stiffness"]["front"] == pytest.approx(
        k0[0], rel=1e-12)


def test_catalogue_spread_and_thinning_ignore_rounding():
    """A spread of restarts below 1e-5 is rounding (written 0); the Pareto CSV takes the
    points nearest fixed levels, so three points added to a front of 3000 (another
    machine's swarm) change at most the rows where one of them is the nearest."""
    from lti.app.reports.catalogue import CSV_POINTS, spread_value
    from lti.pareto import thinned

    assert spread_value(1.19e-13) == 0.0 and spread_value(1.864e-5) == pytest.approx(2e-5)
    assert spread_value(0.12554884568353578) == pytest.approx(0.12555)
    assert spread_value(math.inf) == math.inf
    rng = np.random.default_rng(3)
    x = np.sort(rng.uniform(0.5, 1.2, 3000))
    x[0], x[-1] = 0.5, 1.2
    y = np.sort(np.concatenate([x, [0.61234, 0.81234, 1.01234]]))
    a, b = x[thinned(x, CSV_POINTS)], y[thinned(y, CSV_POINTS)]
    assert len(a) == len(b) == CSV_POINTS and np.all(np.diff(a) > 0)
    assert np.sum(a != b) <= 3
    by_rank = lambda z: z[np.linspace(0, len(z) - 1, CSV_POINTS).astype(int)]  # noqa: E731
    assert np.sum(by_rank(x) != by_rank(y)) > 50  # the old thinning by rank shifts


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_tables_report_nonlinear_rows_by_linearisation(tmp_path):
    """The (N) rows: the statistical linearisation in the T3 column of table5/6.csv, checked
    against a time simulation of the same designs (independent method, 200 s, within 4 x
    its 95 % interval); reproduction.md's fluid section computed from the same numbers."""
    from lti.app.reports.tables import build
    from nonlinear.study import linearise_study, run_study

    build(tmp_path, options=PSOOptions(8, 5), study=linearise_study())
    t5, t6 = _read_csv(tmp_path / "table5.csv"), _read_csv(tmp_path / "table6.csv")
    sim = run_study(200.0, fluid_sets=("table4", "geometry"), layouts=("S1", "S3b"), linear=(),
                    cases=("C20",))
    for name in ("S1", "S3b"):
        for mode in ("table4", "geometry"):
            r, ci = sim.rms(name, "C20", mode)
            for i, tab in ((0, t5), (1, t6)):
                row = tab[(f"{name}(N) {mode}", "C20")]
                assert row["ours_opt"] == "nan"
                assert abs(float(row["ours_table3"]) - r[i]) < 4 * ci[i], (name, mode, i)
    md = (tmp_path / "tables.md").read_text()
    assert "± " not in md and "statistical linearisation" in md
    rep = (tmp_path / "reproduction.md").read_text()
    assert "## The fluid inerter (issue 4)" in rep and "`make validation`" in rep
    assert "**Verdict on the paper's nonlinear claims.**" in rep and "nan" not in rep


@pytest.mark.slow  # every report maker run twice (about 5 s)
def test_report_makers_write_the_same_bytes_twice(tmp_path):
    """Bit-for-bit reports: two runs of the tables report give identical files, with no
    wall time in them (those go to stderr)."""
    import re

    from lti.app.reports.tables import build
    from nonlinear.study import linearise_study

    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        build(tmp_path / d, options=PSOOptions(8, 5), study=linearise_study())
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "b").iterdir()) and len(names) == 9
    for n in names:
        assert (tmp_path / "a" / n).read_bytes() == (tmp_path / "b" / n).read_bytes(), n
        if n.endswith(".md"):
            assert not re.search(r"[Cc]omputed in|\d s\.\*|wall time", (tmp_path / "a" / n)
                                 .read_text()), n


@pytest.mark.slow
def test_validation_report_smoke(tmp_path):
    """``make validation`` in its quick configuration, written into a temporary folder."""
    from lti.app.reports.linearisation import Config
    from lti.app.reports.validation import build

    build(tmp_path, Config.quick())
    text = (tmp_path / "validation.md").read_text()
    for heading in ("## S_i(N) against S_i: the paper's claims, simulated",
                    "## Where in frequency the nonlinearity acts",
                    "## Sensitivity to the seal friction f0"):
        assert heading in text
    assert "nan" not in text and "Computed in" not in text
    lin = (tmp_path / "linearisation.md").read_text()
    assert "## 4. The (N) rows of Tables 5–6 by linearisation" in lin
    assert "Computed in" not in lin
