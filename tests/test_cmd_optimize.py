"""``halfcar optimize`` and ``halfcar design-inerter`` are one library call each.

The CLI's ``--json`` is exactly ``to_dict()`` of :func:`lti.swarm.optimize` (and of
:func:`nonlinear.device_geometry.design_inerter`) for the same call, and its text is the
result's ``str``.  Nothing is excluded from the comparison: the JSON holds no timing (the
estimate and the progress lines go to stderr), and the runs are seeded.  The text's one
line the library cannot know, how the command line names the car (its file, ``--kt``), is
given to the result by :meth:`~lti.swarm.OptimizedLayout.named`, as the command does.
"""

from __future__ import annotations

import json

import pytest
from conftest import run_cli

from lti.fitness import Objective, Weights
from lti.problem import DEFAULT_CONSTRAINTS, Constraint
from lti.rendering import dumps
from lti.scenario import EventCase, Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions, optimize

CAR = "vehicle Table 2 car (tyres 200 kN/m, our choice: Table 2 gives none)"
SAG = (Constraint("sag_front", "<=", 0.2), Constraint("sag_rear", "<=", 0.2))


def _cli(result, **names):
    """The result with the command line's names (:func:`lti.app.cli.cmd_optimize.names_of`)."""
    from lti.app.cli.cmd_check import SIMULATE_NOTE
    from lti.app.cli.cmd_optimize import OPTIONS

    return result.named(vehicle=[CAR], options=OPTIONS, simulate_note=SIMULATE_NOTE,
                        flight="halfcar event --fluid simulates the flight", **names)


def _same(cli_json: str, result) -> None:
    assert json.loads(cli_json) == json.loads(dumps(_cli(result).to_dict()))


def test_optimize_json_and_text_are_the_library_result(capsys):
    argv = ["optimize", "--layout", "S3b", "--road", "B", "--speed", "15", "--sag-max", "0.2",
            "--particles", "6", "--iterations", "4", "--front", "k1=20000"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    res = optimize("S3b", Scenario(road="B", speed=15.0), objective=Objective("eq24"),
                   constraints=(*DEFAULT_CONSTRAINTS, *SAG), options=PSOOptions(6, 4),
                   start=Suspension("S3b", front={"k1": 20000.0}), progress=False)
    _same(out, res)
    code, text, _ = run_cli(capsys, *argv)
    assert code == 0 and text == str(_cli(res)) + "\n"
    assert "vehicle" not in str(res) and "--" not in str(res)  # the library's own words


def test_optimize_exactly_n_runs_and_a_profile(capsys):
    argv = ["optimize", "--layout", "S1", "--profile", "A@10:0.3,C@20:0.7", "--restarts", "1",
            "--particles", "5", "--iterations", "3", "--objective", "comfort", "--travel",
            "penalty", "--same-front-rear", "--bounds", "b=100:400"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    scen = Scenario.from_profile("A@10:0.3,C@20:0.7")
    res = optimize("S1", scen, objective=Objective("comfort", travel="penalty"),
                   options=PSOOptions(5, 3), restarts=1, max_restarts=1,
                   same_front_rear=True, bounds={"b": (100.0, 400.0)}, progress=False)
    _same(out, res)
    assert len(res.restarts) == 1
    assert res.to_dict()["warnings"][0].startswith("one run only (restarts 1)")
    assert run_cli(capsys, *argv)[1] == str(_cli(res)) + "\n"


@pytest.mark.slow  # a fluid tuning, 1 s; test-slow (CI) runs it
def test_optimize_fluid_is_the_linearised_model(capsys):
    from nonlinear.fluid_inerter import DEFAULT_VEPS
    from nonlinear.fluid_tuning import LinearisedFluid
    from nonlinear.linearise import FluidFromB

    argv = ["optimize", "--layout", "S1", "--particles", "6", "--iterations", "3", "--fluid",
            "geometry"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    res = optimize("S1", model=LinearisedFluid(FluidFromB("geometry"), veps=DEFAULT_VEPS),
                   options=PSOOptions(6, 3), progress=False)
    _same(out, res)
    assert res.to_dict()["inputs"]["fluid"] == "geometry"  # the model's own label
    from types import SimpleNamespace

    from lti.app.cli.cmd_optimize import simulate_command
    given = SimpleNamespace(fluid="geometry", vehicle=None, kt=None, n1=0.011,
                            independent=False)
    text = run_cli(capsys, *argv)[1]
    assert text == str(_cli(res, recheck=simulate_command(given, res))) + "\n"
    assert "verify by simulation: halfcar simulate --layout 'k | (b - c)'" in text


def test_optimize_event_metrics_are_the_library_result(capsys):
    from lti.app.cli.event_spec import parse_event

    hump = "bump:height=0.08,length=3.7"
    argv = ["optimize", "--layout", "S1", "--event", hump, "--event-speed", "8",
            "--particles", "4", "--iterations", "2", "--restarts", "1"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    res = optimize("S1", Scenario(events=(EventCase(parse_event(hump), 8.0, name=hump),)),
                   options=PSOOptions(4, 2), restarts=1, max_restarts=1, progress=False)
    _same(out, res)
    assert set(res.to_dict()["events"]["values"]) >= {"event_body_acc_peak",
                                                     "event_unload_ratio_front"}
    assert run_cli(capsys, *argv)[1] == str(_cli(res)) + "\n"


def test_design_inerter_json_and_text_are_the_library_result(capsys):
    from nonlinear.device_geometry import design_inerter
    from nonlinear.fluid_inerter import DEFAULT_VEPS

    argv = ["design-inerter", "--layout", "S1", "--particles", "4", "--iterations", "2",
            "--restarts", "1", "--duration", "0", "--grades", "VG22,VG46"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    d = design_inerter("S1", objective=Objective(Weights()), grades=("VG22", "VG46"),
                       options=PSOOptions(4, 2), veps=DEFAULT_VEPS, progress=False)
    _same(out, d)
    assert run_cli(capsys, *argv)[1] == str(_cli(d)) + "\n"
