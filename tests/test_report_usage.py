"""``make usage`` (lti.app.reports.usage): the profile file, the aggregation of the report's
numbers and the re-check commands, with the tuning replaced by fixed designs (the real
tuning runs in ``make usage``)."""

import json
import shlex
from types import SimpleNamespace

import numpy as np
import pytest

from lti.app.cli.parser import main
from lti.app.reports import usage
from lti.presets import LAYOUTS
from lti.profile import read_profile


@pytest.fixture
def report(tmp_path, monkeypatch):
    """The report with each 'tuned' design fixed: S3b at its Table 3 values, the best
    network at round values of the size the tuning finds."""
    s3b = LAYOUTS["S3b"]

    def fake_tune(problem, **kw):
        if problem.network.expression == s3b.network.expression:
            return SimpleNamespace(front=s3b.front, rear=s3b.rear, active=())
        f = dict(k1=25000.0, b=300.0, c1=1500.0, k2=12000.0, c2=3000.0)
        r = dict(k1=22000.0, b=280.0, c1=1400.0, k2=11000.0, c2=3000.0)
        return SimpleNamespace(front=SimpleNamespace(values=f), rear=SimpleNamespace(values=r),
                               active=())

    monkeypatch.setattr(usage, "tune", fake_tune)
    monkeypatch.setattr(usage, "printed_optimum", lambda r: r)  # the values are round already
    path = tmp_path / "usage_profile.toml"
    path.write_text(usage.PROFILE_TOML)
    designs, every, loads = usage.compute(path, tmp_path / "no_ranking.csv")
    usage.build(tmp_path, designs, every, loads, path)
    return designs, every, loads, tmp_path


def test_profile_file_is_the_stated_profile(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(usage.PROFILE_TOML)
    conds, loads = read_profile(path)
    assert [(c.name, c.road.name, c.speed, c.share) for c in conds] == [
        ("city", "B", 13.9, 0.4), ("country", "B", 22.2, 0.3), ("motorway", "A", 33.3, 0.3)]
    assert [(ld.name, ld.vehicle.body_mass) for ld in loads] == [("empty", 690.0),
                                                                 ("laden", 850.0)]
    # pitch inertia scaled with the body mass (the stated assumption)
    assert loads[1].vehicle.pitch_inertia == pytest.approx(1222.0 * 850 / 690, rel=1e-4)


def test_aggregates_are_the_share_weighted_cases(report):
    designs, every, loads, _ = report
    n = len(every)
    w_c = np.array([c.share for c in every[1:]])
    w_c /= w_c.sum()
    w_l = np.array([ld.share for ld in loads]) / sum(ld.share for ld in loads)
    for d in designs:
        cases = np.array(d.cases).reshape(len(loads), n)  # loads outer, A10 first
        profile = cases[:, 1:]
        assert d.J_profile == pytest.approx(float(w_l @ profile @ w_c), rel=1e-12)
        assert d.J_worst == pytest.approx(profile.max(), rel=1e-12)
        assert d.J_a10 == d.cases[0]
    s0 = designs[0]
    assert s0.label == "S0" and np.allclose(s0.cases, 1.0)


def test_recheck_commands_reproduce_the_profile_J(report, capsys):
    designs, *_ , out = report
    text = (out / "usage.md").read_text()
    for d in designs:
        assert d.recheck in text
        argv = shlex.split(d.recheck)[1:] + ["--json"]
        assert main(argv) == 0
        got = json.loads(capsys.readouterr().out)["aggregate"]["J"]
        assert got == pytest.approx(d.J_profile, rel=1e-12), d.recheck


def test_laden_sag_is_reported_and_judged(report):
    designs, *_ , out = report
    s0 = designs[0]
    # S0's laden front sag: strut load 850 g b / (a + b) over k = 17 kN/m (Table 2, 3).
    laden_sag = 850 * 9.80665 * 1.5 / 2.8 / 17000.0
    assert max(s0.static["sag_front"]) == pytest.approx(laden_sag, rel=1e-12)
    assert laden_sag > usage.SAG_MAX and "sag_front" in s0.feasible[0]
    assert "no: sag_front" in (out / "usage.md").read_text()


def test_tuned_designs_are_written_to_four_digits_and_meet_their_constraints(
        tmp_path, monkeypatch, capsys):
    """Issue 23, item 22: each tuned design is written as another machine writes it too, to
    4 significant digits (the best such design around the optimum that meets the sag limit
    it was tuned under), and every number of the report is that design's: its re-check
    command gives its profile J exactly.  A tiny swarm stands in for the real tuning."""
    from lti.swarm import PSOOptions, tune

    tuned = []

    def small_tune(problem, **kw):
        r = tune(problem, **{**kw, "options": PSOOptions(8, 4), "max_restarts": 2})
        tuned.append(problem)
        return r

    monkeypatch.setattr(usage, "tune", small_tune)
    path = tmp_path / "usage_profile.toml"
    path.write_text(usage.PROFILE_TOML)
    designs, every, loads = usage.compute(path, tmp_path / "no_ranking.csv")
    assert len(tuned) == 4
    for d, problem in zip(designs[1:], tuned):
        x = np.array([*d.front.values(), *d.rear.values()])
        for v in x:  # at most 4 significant digits
            assert float(f"{v:.4g}") == v, (d.label, d.tuned_on, v)
        assert problem.evaluate(x[None]).violation[0] == 0  # the constraints it was tuned under
        assert all(f"={float(v)!r}" in d.recheck for v in x)
        assert main(shlex.split(d.recheck)[1:] + ["--json"]) == 0
        got = json.loads(capsys.readouterr().out)["aggregate"]["J"]
        assert got == pytest.approx(d.J_profile, rel=1e-12), d.recheck
