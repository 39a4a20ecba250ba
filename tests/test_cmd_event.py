"""``halfcar event`` (lti/app/cli/cmd_event.py): JSON shape, numbers from the library, files,
refusals.  The numbers themselves are checked against independent references in
test_transient.py, test_event_metrics.py and test_nonlinear_events.py."""

from __future__ import annotations

import json

import pytest
from conftest import run_cli

from lti.event_metrics import event, event_metrics
from lti.events import Bump
from lti.rendering import dumps
from lti.scenario import EventCase, LoadCase, Scenario
from lti.suspension import Suspension
from lti.transient import event_response, measurement_period
from lti.vehicle import HalfCar


def test_json_shape_and_numbers(capsys):
    code, out, err = run_cli(capsys, "event", "--layout", "S0,s1", "--event",
                         "bump:height=0.03,length=0.5", "--speed", "5", "--travel-limit",
                         "0.05", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert [x["layout"] for x in d["designs"]] == ["S0", "S1"]
    m = d["designs"][1]["metrics"]
    assert set(m) >= {"body_acc", "pitch_acc", "body_acc_wk", "travel_front", "travel_rear",
                      "tire_load_front", "tire_load_rear", "lift_off_front", "lift_off_rear",
                      "bump_stop_front", "bump_stop_rear", "settling_time"}
    assert set(m["body_acc_wk"]) == {"peak", "vdv", "mtvv", "crest_factor"}
    car = HalfCar()
    T = measurement_period(car, Bump(0.03, 0.5), 5.0)
    assert d["measurement_period"] == d["inputs"]["measurement_period"] == T
    ref = event_metrics(event_response(car, Suspension("S1"), Bump(0.03, 0.5), 5.0,
                                       weighted=True, window=T), travel_limit=0.05)
    assert m["travel_front"]["compression"] == pytest.approx(ref.compression[0], rel=1e-3)
    assert m["body_acc_wk"]["vdv"] == pytest.approx(ref.vdv[0], rel=1e-3)
    assert d["designs"][1]["model"] == "ideal" and d["designs"][1]["vehicle"] == "Table 2"
    assert set(d["designs"][1]["ringing"]) == {"time", "frequency", "damping_ratio",
                                               "after_window", "run_end"}


def test_text_plot_and_csv(capsys, tmp_path):
    png, csv = tmp_path / "e.png", tmp_path / "e.csv"
    code, out, err = run_cli(capsys, "event", "--layout", "S1", "--event",
                         "pothole:depth=0.05,length=0.6", "--speed", "10", "--plot", str(png),
                         "--csv", str(csv))
    assert code == 0, err
    assert "Wk VDV" in out and "VDV = (int a_w^4 dt)^1/4" in out
    assert png.read_bytes()[:4] == b"\x89PNG"
    lines = [x for x in csv.read_text().splitlines() if not x.startswith("#")]
    assert lines[0].startswith("design,model,t,body_acc") and len(lines) > 100


def test_fluid_side_by_side(capsys):
    code, out, err = run_cli(capsys, "event", "--layout", "S1", "--event",
                         "bump:height=0.03,length=0.5", "--speed", "5", "--fluid", "geometry",
                         "--json")
    assert code == 0, err
    d = json.loads(out)
    assert [x["model"] for x in d["designs"]] == ["ideal", "fluid"]
    assert [x["simulator"] for x in d["designs"]] == [False, True]
    assert set(d["designs"][1]["air_time"]) == {"front", "rear"}


def test_lift_off_is_said(capsys):
    code, out, _ = run_cli(capsys, "event", "--layout", "S1", "--event",
                       "bump:height=0.1,length=0.4", "--speed", "10")
    assert code == 0
    assert "the linear model cannot leave the road" in out


@pytest.mark.parametrize("argv, message", [
    (["--event", "bump:height=0.08,length=0"], "length"),
    (["--event", "bump:height=-1,length=0.5"], "height"),
    (["--event", "bump:height=10,length=0.5"], "height"),
    (["--event", "bump:height=0.05,length=0.5", "--speed", "0"], "must be a positive"),
    (["--event", "bump:height=0.05,length=0.5", "--duration", "-1"], "--duration"),
    (["--event", "bump:height=0.05,length=0.5", "--duration", "1e9"], "MAX_STEPS"),
    (["--event", "wave:height=1"], "--event"),
    (["--event", "bump:height=0.05,length=0.5", "--layout", "S0,S1", "--front", "k=1"],
     "--front/--rear go with a single --layout"),
    (["--event", "bump:height=0.05,length=0.5", "--layout", "k | c"],
     "is not a preset, so --front and --rear must give values"),
    (["--event", "bump:height=0.05,length=0.5", "--travel-limit", "-0.1"], "--travel-limit"),
    (["--event", "bump:height=0.05,length=0.5", "--plot", "x.jpg"], "--plot must end in .png"),
])
def test_refusals(capsys, argv, message):
    code, _, err = run_cli(capsys, "event", *argv)
    assert code == 2 and err.count("\n") == 1 and message in err, err


# -- issue 23 ------------------------------------------------------------------------------

BUMP = "bump:height=0.05,length=0.5"
#: The issue's lightly damped design (item 6).
RINGER = ["--layout", "k1 | (b - (k2 | c))", "--front", "k1=10000,b=300,k2=20000,c=1500",
          "--rear", "k1=12000,b=250,k2=15000,c=1400"]


def test_a_lightly_damped_design_is_run_and_said_to_ring(capsys):
    """Item 6: refused before ("the design slow (no decay ...)"); now its row, and how long
    it rings: ln(1000) / (zeta omega) of its slowest oscillation (numpy's eigenvalues)."""
    import math

    import numpy as np

    from lti.network import Strut
    from lti.norm import design_arrays

    code, out, err = run_cli(capsys, "event", *RINGER, "--event", BUMP, "--speed", "10")
    assert code == 0, err
    net = "k1 | (b - (k2 | c))"
    f = Strut(net, {"k1": 10000.0, "b": 300.0, "k2": 20000.0, "c": 1500.0})
    r = Strut(net, {"k1": 12000.0, "b": 250.0, "k2": 15000.0, "c": 1400.0})
    (_, A, *_), = design_arrays(HalfCar(), net, f.vector[None], net, r.vector[None])
    lam = np.linalg.eigvals(A[0])
    ring = math.log(1e3) / -lam.real.max()
    assert f"rings for {ring:.3g} s after the rear wheel leaves the event" in out
    assert "damping ratio 0.015" in out and "the run is computed to the end" in out
    code, out, err = run_cli(capsys, "event", *RINGER, "--event", BUMP, "--speed", "10",
                             "--json")
    row = json.loads(out)["designs"][0]
    assert row["ringing"]["time"] == pytest.approx(ring, rel=1e-9)
    assert row["ringing"]["run_end"] >= ring and row["ringing"]["after_window"] > 0.01


def test_the_measurement_period_is_stated_and_the_crest_note_fires_only_past_9(capsys):
    """Item 7: S3b's crest factor over the automatic run was 25.6 (a 46.8 s run) and
    fired the note; over the measurement period (S0's decay, 2.78 s) it is 6.3, the same
    beside any design.  A measurement period the user makes long (30 s) does fire it."""
    code, out, err = run_cli(capsys, "event", "--layout", "S0,S3b", "--event", BUMP,
                             "--speed", "10")
    assert code == 0, err
    T = measurement_period(HalfCar(), Bump(0.05, 0.5), 10.0)
    assert f"measurement period 0 to {T:.4g} s from the front wheel meeting the event" in out
    assert "crest factor above 9" not in out
    code, out, _ = run_cli(capsys, "event", "--layout", "S3b", "--event", BUMP, "--speed",
                           "10", "--json")
    alone = json.loads(out)["designs"][0]["metrics"]["body_acc_wk"]["crest_factor"]
    code, out, _ = run_cli(capsys, "event", "--layout", "S0,S3b", "--event", BUMP, "--speed",
                           "10", "--json")
    pair = json.loads(out)["designs"][1]["metrics"]["body_acc_wk"]["crest_factor"]
    assert alone == pytest.approx(pair, rel=1e-12) and alone < 9
    code, out, _ = run_cli(capsys, "event", "--layout", "S3b", "--event", BUMP, "--speed",
                           "10", "--duration", "30")
    assert "crest factor above 9 over the measurement period: S3b (ideal)" in out
    assert "measurement period 0 to 30 s" in out


def test_fluid_gives_every_design_a_simulator_row(capsys):
    """Item 8: S0 has no inerter, so no fluid device: its simulator row is one-sided tyre
    contact alone (model "contact"), and its note points to that row."""
    code, out, err = run_cli(capsys, "event", "--layout", "S0,S3b", "--event", BUMP,
                             "--speed", "10", "--fluid", "geometry", "--json")
    assert code == 0, err
    rows = [(x["layout"], x["model"]) for x in json.loads(out)["designs"]]
    assert rows == [("S0", "ideal"), ("S0", "contact"), ("S3b", "ideal"), ("S3b", "fluid")]
    s0 = json.loads(out)["designs"][1]
    assert s0["simulator"] and s0["air_time"]["front"] > 0  # it flies, and lands
    assert s0["metrics"]["tire_load_front"]["min"] >= -HalfCar().wheel_loads[0] - 1e-6
    code, out, err = run_cli(capsys, "event", "--layout", "S0,S3b", "--event", BUMP,
                             "--speed", "10", "--fluid", "geometry")
    assert "simulate with --fluid" not in out
    assert "S0 (ideal): the front and rear wheel(s) leave the road; the linear model cannot " \
        "leave the road: its numbers after the lift-off are not physical; its contact row " \
        "simulates the flight" in out
    assert "contact: the nonlinear simulator: one-sided tyre contact" in out


def test_event_and_check_give_the_same_numbers(capsys):
    """Item 9: one computation.  The issue's S3b bump gave 5.76719 (event) and 5.77154
    (check --event), both sampled; now both are the continuous peak, equal to 1e-9."""
    code, out, err = run_cli(capsys, "event", "--layout", "S3b", "--event", BUMP, "--speed",
                             "10", "--json")
    assert code == 0, err
    m = json.loads(out)["designs"][0]["metrics"]
    code, out, err = run_cli(capsys, "check", "--layout", "S3b", "--event", BUMP,
                             "--speed", "10", "--json")
    assert code in (0, 1), err
    ev = json.loads(out)["events"]
    assert ev["events"][0]["duration"] == pytest.approx(
        measurement_period(HalfCar(), Bump(0.05, 0.5), 10.0), rel=1e-12)
    v = {k: x["design"] for k, x in ev["values"].items()}
    pairs = [(m["body_acc"]["peak"], v["event_body_acc_peak"]),
             (m["pitch_acc"]["peak"], v["event_pitch_acc_peak"]),
             (m["body_acc_wk"]["vdv"], v["event_body_acc_wk_vdv"]),
             (m["body_acc_wk"]["mtvv"], v["event_body_acc_wk_mtvv"]),
             (m["travel_front"]["compression"], v["event_compression_front"]),
             (m["travel_rear"]["extension"], v["event_extension_rear"]),
             (m["tire_load_front"]["min"] + HalfCar().wheel_loads[0],
              v["event_wheel_load_min_front"]),
             (m["settling_time"], v["event_settling_time"])]
    for a, b in pairs:
        assert a == pytest.approx(b, rel=1e-9)
    # the continuous response's peak, 5.771785 (DOP853 in test_transient.py), to 1e-4
    assert m["body_acc"]["peak"] == pytest.approx(5.771785, rel=1e-4)


def test_several_vehicles_give_a_row_per_design_and_car(capsys, tmp_path):
    """Item 14: --vehicle repeats, as check's load cases do; each car's rows are those of
    a run on that car alone over the same measurement period (the largest of the cars')."""
    code, out, _ = run_cli(capsys, "vehicle")
    laden = tmp_path / "laden.toml"
    laden.write_text(out.replace("body_mass = 690.0", "body_mass = 850.0"))
    assert "850" in laden.read_text()
    base = ["event", "--layout", "S0,S1", "--event", BUMP, "--speed", "10", "--json"]
    code, out, err = run_cli(capsys, *base)
    assert code == 0, err
    table2 = json.loads(out)
    two = tmp_path / "table2.toml"
    code, text, _ = run_cli(capsys, "vehicle")
    two.write_text(text)
    code, out, err = run_cli(capsys, *base, "--vehicle", str(two), "--vehicle", str(laden))
    assert code == 0, err
    d = json.loads(out)
    assert [(x["layout"], x["vehicle"]) for x in d["designs"]] == [
        ("S0", "table2"), ("S1", "table2"), ("S0", "laden"), ("S1", "laden")]
    T = max(measurement_period(HalfCar(), Bump(0.05, 0.5), 10.0),
            measurement_period(HalfCar(body_mass=850.0), Bump(0.05, 0.5), 10.0))
    assert d["measurement_period"] == pytest.approx(T, rel=1e-12)
    assert len(d["inputs"]["vehicles"]) == 2
    code, out, err = run_cli(capsys, *base, "--vehicle", str(laden), "--duration", repr(T))
    alone = json.loads(out)["designs"]
    for row, ref in zip(d["designs"][2:], alone):
        assert row["metrics"]["body_acc"]["peak"] == pytest.approx(
            ref["metrics"]["body_acc"]["peak"], rel=1e-9)
        assert row["metrics"]["body_acc_wk"]["vdv"] == pytest.approx(
            ref["metrics"]["body_acc_wk"]["vdv"], rel=1e-9)
    assert table2["designs"][0]["vehicle"] == "Table 2"


def test_the_plot_labels_its_limits_and_sign_and_keeps_its_title(capsys):
    """Item 15: the title fits the figure, the dotted limit lines say what they are, and
    the travel panels say which sign is compression."""
    import argparse

    from lti.app.cli import cmd_event
    from lti.app.reports.plotting import plt

    args = argparse.Namespace(layout="S0,S3b", front="", rear="", vehicle=None, kt=None,
                              event=BUMP, speed=10.0, point=None, fluid=None,
                              travel_limit="0.04", duration="auto", force=False,
                              damper_asymmetry=1.0)
    fig = cmd_event._figure(plt, cmd_event.result_of(args), args)
    fig.canvas.draw()
    box = fig.bbox
    title = fig._suptitle.get_window_extent()
    assert box.x0 <= title.x0 and title.x1 <= box.x1 and title.y1 <= box.y1
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert sum("bump stop: 40 mm compression" in t for t in texts) == 2
    assert sum(t.startswith("lift-off: minus the static wheel load") for t in texts) == 2
    titles = [ax.get_title() for ax in fig.axes]
    assert sum("+ extension, − compression" in t for t in titles) == 2
    plt.close(fig)


# -- issue 24: the command is the library's event verb ---------------------------------------

def test_json_and_text_are_the_library_result(capsys):
    """``halfcar event --json`` is ``dumps(event(...).to_dict())`` of the same call, and its
    text ``str`` of that result (with the command line's own car lines); nothing differs
    per run."""
    from dataclasses import replace

    argv = ["event", "--layout", "S0,S3b", "--event", BUMP, "--speed", "10", "--point", "0.4",
            "--travel-limit", "0.04"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    scenario = Scenario(events=[EventCase(Bump(0.05, 0.5), 10.0, name=BUMP)], point=0.4)
    result = event({"S0": Suspension("S0"), "S3b": Suspension("S3b")}, scenario,
                   travel_limit=0.04)
    assert json.loads(out) == json.loads(dumps(result.to_dict()))
    code, text, err = run_cli(capsys, *argv)
    lines = text.splitlines()
    assert lines[1].startswith("vehicle Table 2 car")
    from lti.app.cli.cmd_event import WORDS

    assert text == str(replace(result, car_lines=(lines[1],), words=WORDS)) + "\n"


def test_fluid_json_is_the_library_result(capsys):
    """``--fluid``: :func:`nonlinear.events.event_fluid` of the same call."""
    from nonlinear.events import event_fluid

    code, out, err = run_cli(capsys, "event", "--layout", "S0,S1", "--event",
                             "bump:height=0.03,length=0.5", "--speed", "5", "--fluid",
                             "geometry", "--duration", "2", "--json")
    assert code == 0, err
    scenario = Scenario(events=[EventCase(Bump(0.03, 0.5), 5.0, name="bump:height=0.03,"
                                          "length=0.5", duration=2.0)])
    result = event_fluid([Suspension("S0"), Suspension("S1")], scenario, "geometry")
    assert json.loads(out) == json.loads(dumps(result.to_dict()))
    assert json.loads(out)["inputs"]["duration"] == 2.0


def test_one_design_gives_scalars_and_a_short_repr():
    result = event(Suspension("S1"), Scenario(events=[EventCase(Bump(0.05, 0.5), 10.0)]))
    m = result.metrics
    assert isinstance(m["body_acc"]["peak"], float) and isinstance(m["linear_valid"], bool)
    assert m["body_acc"]["peak"] == pytest.approx(5.773781469788316, rel=1e-12)
    assert result.to_dict()["inputs"]["event"] == "bump:height=0.05,length=0.5"
    text = repr(result)
    assert len(text) <= 1500 and len(text.splitlines()) <= 20
    from lti.transient import grid_rings  # the grid of event_runs: the design's own ring

    ring = float(grid_rings(HalfCar(), Suspension("S1"), weighted=True)[0])
    one = event_metrics(event_response(HalfCar(), Suspension("S1"), Bump(0.05, 0.5), 10.0,
                                       weighted=True, window=result.measurement_period,
                                       ring=ring))
    assert isinstance(one.settling_time, float)
    assert one.to_dict() == m


def test_several_cars_and_events_in_one_scenario():
    """The library verb takes any scenario: rows per event, car and design; the JSON adds
    each row's ``event`` only when there are several."""
    laden = HalfCar(body_mass=850.0)
    scenario = Scenario(loads=[LoadCase(HalfCar()), LoadCase(laden, name="laden")],
                        events=[EventCase(Bump(0.05, 0.5), 10.0),
                                EventCase(Bump(0.03, 0.5), 5.0)])
    result = event(Suspension("S1"), scenario)
    assert [(r.event, r.car) for r in result.rows] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    d = result.to_dict()
    assert [x["vehicle"] for x in d["designs"]] == ["Table 2", "laden"] * 2
    assert [x["event"] for x in d["designs"]][::2] == ["bump:height=0.05,length=0.5",
                                                       "bump:height=0.03,length=0.5"]
    alone = event(Suspension("S1"), Scenario(vehicle=laden, events=[EventCase(
        Bump(0.03, 0.5), 5.0, duration=scenario.events[1].duration)]))
    assert result.row(car=1, event=1).metrics == alone.metrics
    assert result.batched[1][1].peak[0, 0] == alone.metrics["body_acc"]["peak"]


def test_check_event_values_are_the_event_verbs():
    """The problem's event outputs (``check --event``) and the event verb give the same
    numbers: both :func:`lti.transient.event_runs` + :func:`lti.event_metrics.runs_metrics`
    over the one measurement period."""
    from lti import outputs
    from lti.event_metrics import runs_metrics
    from lti.transient import event_runs

    scenario = Scenario(events=[EventCase(Bump(0.05, 0.5), 10.0)])
    result = event(Suspension("S3b"), scenario)
    case = scenario.events[0]
    runs = event_runs(HalfCar(), Suspension("S3b"), case.event, case.speed,
                      window=case.duration, duration=case.duration, weighted=True)
    names = ["event_body_acc_peak", "event_body_acc_wk_vdv", "event_compression_front",
             "event_settling_time"]
    v = outputs.event_values(names, [runs_metrics(runs)])[0]
    m = result.metrics
    ours = [m["body_acc"]["peak"], m["body_acc_wk"]["vdv"], m["travel_front"]["compression"],
            m["settling_time"]]
    assert v.tolist() == pytest.approx(ours, rel=1e-12)
    assert outputs.event_values(names, result.batched[0])[0].tolist() == pytest.approx(
        ours, rel=1e-15)
