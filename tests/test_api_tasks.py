"""The Python API's everyday tasks, each in at most three lines (issue 24), as the docs'
getting-started page writes them.

Each task's lines are kept as text (``TASKS``), checked to be at most three lines, executed,
and their result checked against an independent computation where one exists.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import lti

#: task -> its lines, exactly as docs/getting_started.rst shows them.
TASKS = {
    "evaluate a design": '''
a = lti.evaluate(lti.Suspension("S3b"), lti.Scenario(road="A", speed=10.0))
print(a)  # what `halfcar check --layout S3b` prints; a.to_dict() is its --json
''',
    "tune a layout under a sag limit": '''
sag = [lti.Constraint(f"sag_{axle}", "<=", 0.2) for axle in ("front", "rear")]
r = lti.optimize("S1", lti.Scenario(road="A", speed=10.0), constraints=sag, options=pso)
print(r)  # the best design found, its J, whether a second run confirmed it
''',
    "run a catalogue": '''
networks = lti.enumerate_networks(springs=1, dampers=1, inerters=1, max_elements=3)
c = lti.catalogue(networks, lti.Scenario(road="A", speed=10.0), options=pso, workers=1)
print(c)  # the networks ranked by J, and the halfcar check line of the best
''',
    "run a bump": '''
bump = lti.Scenario(events=[lti.EventCase(lti.Bump(height=0.05, length=0.5), 10.0)])
e = lti.event(lti.Suspension("S3b"), bump)
print(e)  # peaks, VDV, MTVV, lift-off, settling, beside S0's
''',
    "compare ideal and fluid": '''
road = lti.Scenario(road="A", speed=10.0)
ideal, fluid = lti.evaluate("S1", road), nonlinear.evaluate_fluid("S1", road)
print(ideal.J, fluid.J)  # J with ideal inerters, and with the fluid devices
''',
}


@pytest.mark.parametrize("task", sorted(TASKS))
def test_each_task_takes_at_most_three_lines_and_the_docs_show_it(task):
    lines = TASKS[task].strip().splitlines()
    assert len(lines) <= 3
    page = (Path(__file__).resolve().parents[1] / "docs" / "getting_started.rst").read_text()
    assert "\n".join("   " + line for line in lines) in page


def _run(task: str) -> dict:
    import nonlinear

    scope = {"lti": lti, "nonlinear": nonlinear, "pso": lti.PSOOptions(12, 25),
             "print": lambda *a: None}
    exec(TASKS[task], scope)
    return scope


def test_evaluate_a_design():
    a = _run("evaluate a design")["a"]
    # the exact RMS of the same design (lti.rms, one Lyapunov solve), over S0's (eq 24)
    s3b = lti.rms(lti.HalfCar(), lti.Suspension("S3b"), "A", 10.0)
    assert a.values["body_acc"] == pytest.approx(s3b["body_acc"], rel=1e-12)
    assert isinstance(a.J, float) and math.isfinite(a.J)


def test_tune_a_layout_under_a_sag_limit():
    r = _run("tune a layout under a sag limit")["r"]
    from lti.static import static_response

    sag = static_response(lti.HalfCar(), r.suspension).sag  # statics: load / stiffness
    assert max(sag) <= 0.2 * (1 + 1e-9) and isinstance(r.J, float)


def test_run_a_catalogue():
    c = _run("run a catalogue")["c"]
    J = [row.J for row in c.rows]
    assert J == sorted(J) and len(J) >= 2


def test_run_a_bump():
    e = _run("run a bump")["e"]
    m = e.metrics  # one design: plain floats
    assert isinstance(m["body_acc"]["peak"], float) and m["body_acc"]["peak"] > 0


def test_compare_ideal_and_fluid():
    scope = _run("compare ideal and fluid")
    ideal, fluid = scope["ideal"], scope["fluid"]
    assert ideal.J == pytest.approx(lti.evaluate(lti.Suspension("S1"), scope["road"]).J)
    assert fluid.J != ideal.J and math.isfinite(fluid.J)
