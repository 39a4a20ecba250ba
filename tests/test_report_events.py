"""Smoke and consistency test of ``make events`` (lti.app.reports.events) on a small case."""

import csv

import pytest

from lti.app.reports import events as report
from lti.events import Bump
from lti.transient import measurement_period
from lti.vehicle import HalfCar


@pytest.fixture
def small(monkeypatch):
    monkeypatch.setattr(report, "CASES", (("joint 20 mm at 15 m/s", Bump(0.02, 0.3), 15.0),))
    monkeypatch.setattr(report, "LAYOUT_NAMES", ("S0", "S1"))


def test_report_rows_and_files(small, tmp_path):
    rows = report.compute(tmp_path / "missing.csv")  # no ranking: the layouts only
    # every design also simulated: S0 has no inerter, so the contact alone (issue 23, item 8)
    assert [(r.design, r.model) for r in rows] == [("S0", "ideal"), ("S0", "contact"),
                                                    ("S1", "ideal"), ("S1", "fluid")]
    s1_ideal, s1_fluid = rows[2], rows[3]
    # A 20 mm joint keeps the wheels on the road, so the fluid run never flies ...
    assert s1_fluid.air_time == (0.0, 0.0) and not any(s1_fluid.lift_off)
    # ... and the smallest wheel load is positive and below the static load (Table 2 car:
    # front static wheel load m g b / (a + b) / ... > 0, so only the sign is checked here).
    assert all(w > 0 for w in s1_ideal.wheel_min)
    report.build(tmp_path, rows)
    text = (tmp_path / "events.md").read_text()
    assert "joint 20 mm at 15 m/s" in text and (tmp_path / "events.png").stat().st_size > 0
    # the event's size in the text, so its numbers can be reproduced (issue 23, item 15)
    assert "a cosine bump 20 mm high, 0.3 m long" in text
    assert "`--event bump:height=0.02,length=0.3 --speed 15`" in text
    window = measurement_period(HalfCar(), Bump(0.02, 0.3), 15.0)
    assert f"measurement period 0 to {window:.3g} s" in text
    assert all(r.window == window for r in rows)
    assert "e-13" not in text  # round-off wheel loads print as whole newtons


def test_best_network_from_ranking(tmp_path):
    path = tmp_path / "ranking.csv"
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, ["rank", "network", "J", "front", "rear"])
        w.writeheader()
        w.writerow({"rank": "1", "network": "k1 | c1", "J": "inf", "front": "k1=1, c1=2",
                    "rear": "k1=1, c1=2"})
        w.writerow({"rank": "2", "network": "k1 | c1", "J": "0.95",
                    "front": "k1=20000, c1=1500", "rear": "k1=22000, c1=1600"})
    name, design = report._best_network(path)
    front, rear = design.front, design.rear
    assert name == "best: k1 | c1"
    assert dict(front.values) == {"k1": 20000.0, "c1": 1500.0}
    assert dict(rear.values)["k1"] == 22000.0


def test_newtons_round_off():
    assert report._newtons(-4.547e-13) == "0"
    assert report._newtons(float("nan")) == "-"
    assert report._newtons(-7042.4) == "-7042"


def test_the_report_states_every_events_length():
    text = " ".join(report.describe_event(e) for _, e, _ in report.CASES)
    assert "a cosine bump 80 mm high, 0.5 m long" in text
    assert "a cosine pothole 50 mm deep, 0.6 m long" in text
    assert "a cosine bump 20 mm high, 0.3 m long" in text
