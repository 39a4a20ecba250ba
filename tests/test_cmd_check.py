"""``halfcar check`` is one library call: its ``--json`` is ``to_dict()`` and its text is
``str()`` of :func:`lti.assessment.evaluate` (or :func:`nonlinear.fluid_assessment.
evaluate_fluid` with ``--fluid``) on the same design and scenario.

Nothing differs from run to run (no timing fields), so the whole objects are compared.
"""

import json

import pytest
from conftest import run_cli

from lti.assessment import evaluate
from lti.events import Bump
from lti.fitness import Objective
from lti.outputs import event_values
from lti.problem import Constraint
from lti.rendering import REPR_CHARS, REPR_LINES, dumps
from lti.scenario import Condition, EventCase, LoadCase, Scenario
from lti.suspension import Suspension
from lti.vehicle import HalfCar


def same(capsys, argv, result):
    """``check argv --json`` is ``result.to_dict()``, and ``check argv`` prints ``str(result)``;
    returns the exit status."""
    code, out, err = run_cli(capsys, "check", *argv, "--json")
    assert code in (0, 1), err
    assert json.loads(out) == json.loads(dumps(result.to_dict()))
    code2, text, _ = run_cli(capsys, "check", *argv)
    assert code2 == code and text == str(result) + "\n"
    return code


def test_a_preset_on_one_road(capsys):
    a = evaluate("S3b", Scenario(road="B", speed=15.0))
    assert same(capsys, ["--layout", "S3b", "--road", "B", "--speed", "15"], a) == 0
    # the objective, the travel condition, a body point and a constraint not met: exit 1
    a = evaluate(Suspension("S1", front={"c": 2000.0}), Scenario(road="C", speed=20.0,
                                                                 point=0.4),
                 objective=Objective("comfort", travel="penalty"),
                 constraints=[Constraint(f"sag_{ax}", "<=", 0.3) for ax in ("front", "rear")])
    assert same(capsys, ["--layout", "S1", "--front", "c=2000", "--road", "C", "--speed", "20",
                         "--point", "0.4", "--objective", "comfort", "--travel", "penalty",
                         "--static-stiffness", "none", "--sag-max", "0.3"], a) == 1
    assert not a.feasible


def test_a_profile(capsys, tmp_path):
    """Conditions x load cases (two vehicle files, shares 1:3), the worst case."""
    (tmp_path / "light.toml").write_text("[vehicle]\n")
    (tmp_path / "heavy.toml").write_text("[vehicle]\nbody_mass = 850.0\n")
    conds = (Condition("B", 13.9, 0.4), Condition("A", 33.3, 0.6))
    loads = tuple(LoadCase(HalfCar.from_toml(tmp_path / f"{n}.toml"), s, n)
                  for n, s in (("light", 1.0), ("heavy", 3.0)))
    a = evaluate("S1", Scenario(conditions=conds, loads=loads, aggregate="max"))
    argv = ["--layout", "S1", "--profile", "B@13.9:0.4,A@33.3:0.6", "--vehicle",
            str(tmp_path / "light.toml"), "--vehicle", str(tmp_path / "heavy.toml"),
            "--load-shares", "1,3", "--aggregate", "max"]
    assert same(capsys, argv, a) == 0
    assert len(a.cases) == 4 and "J (worst case over the cases" in str(a)


def test_road_events(capsys):
    spec = "bump:height=0.02,length=0.5"
    event = EventCase(Bump(height=0.02, length=0.5), 10.0, name=spec)
    a = evaluate("S1", Scenario(events=(event,)))
    assert same(capsys, ["--layout", "S1", "--event", spec], a) == 0
    # the event outputs are the one event computation (lti.transient.event_runs), on the
    # event's measurement period
    from lti.event_metrics import runs_metrics
    from lti.transient import event_runs

    (e,) = a.events
    runs = event_runs(HalfCar(), Suspension("S1"), e.event, e.speed, window=e.duration,
                      duration=e.duration, weighted=True)
    want = event_values(tuple(a.event_values), [runs_metrics(runs)])[0]
    assert list(a.event_values.values()) == pytest.approx(want.tolist(), rel=1e-12)
    assert "road events (1; the worst over them" in str(a)


def test_fluid_inerters(capsys):
    from nonlinear.fluid_assessment import evaluate_fluid
    from nonlinear.linearise import FluidFromB

    a = evaluate_fluid("S3b", Scenario(road="B", speed=15.0), fluid=FluidFromB("table4"))
    same(capsys, ["--layout", "S3b", "--road", "B", "--speed", "15", "--fluid", "table4"], a)
    assert a.to_dict()["fluid"]["devices"][0]["c1"] == 1015.0  # Table 4's row near 343 kg
    a = evaluate_fluid("S1", fluid=FluidFromB(c1=1000.0))
    same(capsys, ["--layout", "S1", "--fluid", "c1=1000"], a)
    a = evaluate_fluid("S1", Scenario.from_profile("A@10:0.7,C@25:0.3"))
    same(capsys, ["--layout", "S1", "--profile", "A@10:0.7,C@25:0.3", "--fluid",
                  "geometry"], a)


def test_short_repr_and_python_floats():
    for a in (evaluate("S3b"), evaluate("S1", Scenario.from_profile("A@10:0.7,C@25:0.3"))):
        text = repr(a)
        assert len(text.splitlines()) <= REPR_LINES and len(text) <= REPR_CHARS
    a = evaluate("S3b")
    assert type(a.J) is float and all(type(v) is float for v in a.values.values())
    d = a.to_dict()
    assert all(type(d[k]) is float for k in ("J", "body_acc", "lift_off_rear"))


def test_exit_status_and_input_errors(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--sag-max", "0.3")
    assert code == 1 and "constraint sag_front <= 0.3 m: NOT MET" in out
    code, _, err = run_cli(capsys, "check", "--layout", "S0", "--fluid", "table4")
    assert code == 2 and "--fluid is given, but the network 'k | c' has no inerter" in err
    code, _, err = run_cli(capsys, "check", "--layout", "k | b", "--front", "k=2e4,b=300",
                           "--rear", "k=2e4,b=300", "--fluid", "c1=0,c2=0,f0=0")
    assert code == 2 and "--fluid: linearisation of front" in err
    code, _, err = run_cli(capsys, "check", "--layout", "k - c", "--front", "k=1e4,c=1e3",
                           "--rear", "k=1e4,c=1e3")
    assert code == 2 and "no static stiffness path" in err


def test_objective_of_is_an_objective():
    from lti.app.cli.cmd_check import objective_of
    from lti.app.cli.parser import build_parser

    args = build_parser().parse_args(["check", "--weights", "body_acc=1", "--travel",
                                      "penalty"])
    assert objective_of(args) == Objective({"body_acc": 1.0}, travel="penalty")
    args = build_parser().parse_args(["check", "--objective", "comfort"])
    assert objective_of(args).mapping() == Objective("comfort").mapping()
