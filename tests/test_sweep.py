"""A sweep is one batched solve; each row against an independent evaluation.  The result
renders itself: the command line prints its ``to_dict()`` and its text."""

import json

import numpy as np
import pytest
from conftest import dynamic_stiffness_response, frequency_rms, run_cli

from lti.model import OUTPUTS
from lti.norm import UnstableDesignError, rms
from lti.presets import LAYOUTS
from lti.rendering import REPR_CHARS, REPR_LINES, dumps
from lti.road import Road
from lti.scenario import MAX_CASES, MAX_SWEEP_ROWS, Scenario
from lti.suspension import Suspension
from lti.sweep import SweepResult, grid_axes, sweep
from lti.vehicle import HalfCar


@pytest.mark.slow  # frequency integration, 2 s; test-slow (CI) runs it
def test_rows_against_frequency_integration():
    v, lay = HalfCar(), LAYOUTS["S2"]
    roads, speeds = ["A", "C"], [5.0, 17.0, 40.0]
    r = sweep(Suspension("S2"), Scenario.grid(roads, speeds), outputs=OUTPUTS).grid()
    for i, g in enumerate(roads):
        for j, u in enumerate(speeds):
            ref = frequency_rms(lambda w: dynamic_stiffness_response(v, lay.front, lay.rear, w),
                                Road.iso(g), u, v.wheelbase / u, panels=1024)
            np.testing.assert_allclose(r[i, j], ref, rtol=1e-7)


def test_roughness_scaling_is_exact():
    """RMS scales with sqrt(G_q(n0)): grade C is 4x grade A (256/16 = 16)."""
    r = sweep("S1", Scenario.grid(["A", "C"], [12.0]), outputs=("body_acc", "comfort_av"))
    np.testing.assert_allclose(r.grid()[1] / r.grid()[0], 4.0, rtol=1e-12)


def test_a_row_is_the_single_design_rms():
    """Each row of the one batched solve is rms() of the design on that case; the readers
    agree: values (cases, outputs), [name] (cases,), grid(name) (roads, speeds)."""
    car = HalfCar(body_mass=800.0)
    s = Suspension("k | c", front={"k": 2e4, "c": 1500.0}, rear={"k": 2.2e4, "c": 1800.0})
    g = Scenario.grid([Road.iso("B"), "D"], [8.0, 30.0], vehicle=car, independent=True)
    r = sweep(s, g)
    assert isinstance(r, SweepResult) and r.values.shape == (4, len(r.outputs))
    assert r.outputs == ("body_acc", "pitch_acc", "travel_front", "travel_rear",
                         "tire_load_front", "tire_load_rear", "body_acc_wk", "pitch_acc_we")
    one = rms(car, s, "D", 8.0, independent=True)
    np.testing.assert_allclose([r.values[2, r.outputs.index(n)] for n in one],
                               list(one.values()), rtol=1e-12)
    assert r["travel_rear"].shape == (4,) and r.grid("travel_rear")[1, 0] == r["travel_rear"][2]
    assert r.grid().shape == (2, 2, 8)
    with pytest.raises(ValueError, match="'speed' is not an output of this sweep"):
        r["speed"]


def test_a_grid_row_with_a_point_is_the_single_case_sweep():
    """The grid's one solve over the repeated design (weighting filters and the point's
    appended) gives each row as the one-case sweep of the problem path does."""
    g = sweep("S3b", Scenario.grid(["B", "D"], [8.0, 30.0], point=0.5))
    assert "point_acc_wk" in g.outputs
    one = sweep("S3b", Scenario(road="D", speed=8.0, point=0.5), outputs=g.outputs)
    np.testing.assert_allclose(g.values[2], one.values[0, :len(g.outputs)], rtol=1e-12)


def test_grid_scenario():
    g = Scenario.grid(["A", "C"], [10.0, 20.0, 30.0], point=0.5)
    assert [c.label for c in g.conditions] == ["A@10", "A@20", "A@30", "C@10", "C@20", "C@30"]
    roads, speeds = grid_axes(g)
    assert [r.name for r in roads] == ["A", "C"] and speeds == (10.0, 20.0, 30.0)
    assert g.point == 0.5 and grid_axes(Scenario.from_profile("A@10,A@20")) is None
    big = Scenario.grid(["A"] * 5, list(np.linspace(1.0, 40.0, 250)))
    assert big.n_cases == 1250 > MAX_CASES  # a sweep's grid may pass MAX_CASES
    with pytest.raises(ValueError, match="at most MAX_SWEEP_ROWS = 20000"):
        Scenario.grid(["A"] * 3, [10.0] * (MAX_SWEEP_ROWS // 2))


@pytest.mark.parametrize("call, error, message", [
    (lambda: Scenario.grid("AB", [10.0]), TypeError, "roads must be a sequence of roads"),
    (lambda: Scenario.grid(["A"], "10"), TypeError, "speeds must be a sequence of numbers"),
    (lambda: Scenario.grid([], [10.0]), ValueError, "roads must not be empty"),
    (lambda: Scenario.grid(["A"], []), ValueError, "speeds must not be empty"),
    (lambda: Scenario.grid(["A"], [-1.0]), ValueError, "speed must be a positive"),
    (lambda: Scenario.grid(["Z"], [10.0]), ValueError, "grade"),
    (lambda: Scenario.grid(["A"], [10.0], point=5.0), ValueError, "point must lie on the body"),
    (lambda: sweep("S1", "A"), TypeError, "scenario must be a Scenario"),
    (lambda: sweep(Suspension.batch("S1", np.ones((2, 3)), np.ones((2, 3))),
                   Scenario.grid(["A"], [10.0])), ValueError, "one design, got a batch of 2"),
    (lambda: sweep("S1", Scenario.grid(["A"], [10.0]), outputs="body_acc"), TypeError,
     "outputs must be a sequence"),
    (lambda: sweep("S1", Scenario.grid(["A"], [10.0]), outputs=["speed"]), ValueError,
     "speed"),
    (lambda: sweep("S1", Scenario.from_profile("A@10")).grid(), ValueError,
     "not a grid of roads and speeds"),
])
def test_refusals(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_an_unstable_design_is_refused_with_the_reason():
    drift = Suspension("k - c", front={"k": 1e4, "c": 1e3}, rear={"k": 1e4, "c": 1e3})
    with pytest.raises(UnstableDesignError, match="'k - c'.*no static stiffness path"):
        sweep(drift, Scenario.grid(["A"], [10.0]))
    with pytest.raises(UnstableDesignError, match="on case A@10 / load 1: .*no static"):
        sweep(drift, Scenario.from_profile("A@10,B@20"))


def test_a_profile_gives_each_case_with_its_j():
    """The per-condition view: each case's J (normalised by S0 on that case) and every
    output of check's cases; the aggregate is J over them."""
    from lti.assessment import case_outputs
    from lti.problem import DesignProblem

    scen = Scenario.from_profile("B@13.9:0.4,B@22.2:0.3,A@33.3:0.3")
    r = sweep("S1", scen)
    assert r.outputs == case_outputs() and r.values.shape == (3, len(case_outputs()))
    ev = DesignProblem("S1", scen, constraints=()).evaluate(Suspension("S1"))
    np.testing.assert_allclose(r.J, ev.cases[0], rtol=1e-12)
    assert r.aggregate_J == pytest.approx(float(ev.J[0]), rel=1e-12)
    assert r.aggregate_J == pytest.approx(float(np.dot(scen.shares, r.J)), rel=1e-12)
    d = r.to_dict()
    assert [row["condition"] for row in d["rows"]] == ["B@13.9", "B@22.2", "A@33.3"]
    assert d["aggregate"] == {"J": r.aggregate_J, "method": "mean"}
    assert "cases of the profile in one batched solve per load" in str(r)


def test_text_json_and_repr_of_a_result():
    r = sweep("S1", Scenario.grid(["A", "H"], [10.0, 40.0]))
    text = str(r)
    assert text.splitlines()[0] == "layout S1  network k | (b - c); 4 cases in one batched solve"
    assert text.splitlines()[1].startswith("vehicle Table 2 car (tyres 200 kN/m")
    rep = repr(r)
    assert rep.startswith("<SweepResult>") and len(rep.splitlines()) <= REPR_LINES
    assert len(rep) <= REPR_CHARS
    assert json.loads(dumps(r.to_dict()))["inputs"]["roads"] == ["A", "H"]
    kmh = SweepResult(**{**r.__dict__, "speed_unit": ("km/h", 1 / 3.6)})
    assert "speed (km/h)" in str(kmh) and "          144" in str(kmh)
    assert r.to_csv().splitlines()[-1].startswith("H,40,35.8261558")


def test_cli_json_and_text_are_the_result_rendered(capsys):
    """halfcar sweep --json is to_dict() of the same library call, and its text is str()
    (nothing differs per run; the text adds the command line's advice after range
    warnings)."""
    argv = ["sweep", "--layout", "S3b", "--roads", "A,H", "--speeds", "10,40", "--point",
            "0.5", "--independent"]
    from dataclasses import replace

    from lti.app.cli.cmd_check import SIMULATE_NOTE

    result = sweep(Suspension("S3b"), Scenario.grid(["A", "H"], [10.0, 40.0], point=0.5,
                                                    independent=True))
    assert result.warnings and SIMULATE_NOTE not in str(result)  # the CLI names its commands
    result = replace(result, advice=SIMULATE_NOTE)
    code, out, _ = run_cli(capsys, *argv, "--json")
    assert code == 0 and json.loads(out) == json.loads(dumps(result.to_dict()))
    code, out, _ = run_cli(capsys, *argv)
    assert code == 0 and out == str(result) + "\n"
    profile = "B@13.9:0.4,B@22.2:0.3,A@33.3:0.3"
    result = sweep(Suspension("S1"), Scenario.from_profile(profile))
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--profile", profile, "--json")
    assert code == 0 and json.loads(out) == json.loads(dumps(result.to_dict()))
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--profile", profile)
    assert code == 0 and out == str(result) + "\n"
    code, _, err = run_cli(capsys, "sweep", "--profile", profile, "--csv", "x.csv")
    assert code == 2 and "--csv and --plot take a grid of --roads and --speeds" in err


def test_sweep_flags_rows_beyond_the_linear_range(capsys, tmp_path):
    """Audit finding 4: sweep printed 0.47 / 0.545 m of RMS travel on H at 40 m/s without a
    word. Rows beyond check's rule are marked, with one warning line (text), listed per row
    and as warnings (JSON), and noted in the CSV. S1's front sag by hand: the front's share
    of the body's weight over k = 10 kN/m, 690 kg 9.80665 m/s^2 1.5/2.8 / 1e4 = 0.3625 m."""
    sag_front = 690 * 9.80665 * 1.5 / 2.8 / 1e4  # m; the limit is sag/3 = 0.121 m
    csv = tmp_path / "s.csv"
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A,H", "--speeds",
                           "10,40", "--csv", str(csv))
    rows = [x for x in out.splitlines() if x.strip().startswith(("A ", "H "))]
    assert code == 0 and len(rows) == 4
    assert [x.endswith(" *") for x in rows] == [False, False, True, True]
    (line,) = [x for x in out.splitlines() if x.startswith("warning: ")]
    assert line.startswith("warning: 2 of 4 rows (marked * in the table) are beyond the "
                           f"linear model's range (an RMS travel above sag/3 = "
                           f"{sag_front / 3:.3g} / ")
    assert "halfcar simulate" in out
    assert "# warning: 2 of 4 rows are beyond the linear model's range" in csv.read_text()
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A,H", "--speeds",
                           "10,40", "--json")
    d = json.loads(out)
    h40 = d["rows"][3]
    assert (h40["road"], h40["speed"]) == ("H", 40.0) and h40["travel_front"] > sag_front / 3
    assert set(h40["beyond_range"]) == {f"{q}_{ax}" for q in ("travel", "tire_load_ratio")
                                        for ax in ("front", "rear")}
    assert d["rows"][0]["beyond_range"] == [] and d["rows"][1]["beyond_range"] == []
    assert {w["case"] for w in d["warnings"]} == {"H@10", "H@40"}
    w = next(w for w in d["warnings"] if (w["case"], w["output"]) == ("H@40", "travel_front"))
    assert abs(w["limit"] - sag_front / 3) < 1e-9 * sag_front
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A", "--speeds", "10")
    assert "warning" not in out and not out.rstrip().endswith("*")
    # the library's result says the same
    r = sweep("S1", Scenario.grid(["A", "H"], [10.0, 40.0]))
    assert r.beyond[3] == tuple(h40["beyond_range"]) and len(r.warnings) == len(d["warnings"])
