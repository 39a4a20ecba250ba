"""``halfcar pareto``: the command is :func:`lti.pareto.pareto` rendered (its ``--json`` is
the result's ``to_dict()``, its text the result's ``str``, its ``--csv`` the ``to_csv()``),
and its refusals are one line each."""

from __future__ import annotations

import json

import pytest
from conftest import run_cli
from guards import capped

from lti.app.cli import parser as cli
from lti.pareto import ParetoFront, pareto
from lti.problem import Constraint, static_stiffness_constraints
from lti.rendering import REPR_CHARS, REPR_LINES, dumps
from lti.road import Road
from lti.scenario import Condition, Scenario
from lti.swarm import PSOOptions

TINY = ["--particles", "6", "--iterations", "3", "--workers", "1", "--points", "2"]
FAST = ["--particles", "8", "--iterations", "10"]

#: The same call twice: the command line's options, and the library's arguments.
CALLS = {
    "S1": (["--layout", "S1"], dict(layouts="S1", objectives=["body_acc", "tire_load_max"])),
    "profile, travel limit, three objectives": (
        ["--layout", "k | c", "--objectives", "body_acc,tire_load_sum,travel_max",
         "--profile", "B@13.9:0.4,A@20:0.6", "--aggregate", "max", "--travel-limit", "S0",
         "--limit", "pitch_acc<=10", "--reference", "1.5", "--seed", "3"],
        dict(layouts="k | c", objectives=["body_acc", "tire_load_sum", "travel_max"],
             scenario=Scenario(conditions=[Condition(Road.iso("B"), 13.9, 0.4),
                                           Condition(Road.iso("A"), 20.0, 0.6)],
                               aggregate="max"),
             # in the command line's order (the travel limit's are not added twice)
             constraints=[*static_stiffness_constraints(), Constraint("travel_front", "<=", "S0"),
                          Constraint("travel_rear", "<=", "S0"),
                          Constraint("pitch_acc", "<=", 10.0)],
             travel_limit="S0", reference=1.5, seed=3)),
}


def library(kw: dict) -> ParetoFront:
    kw = dict(kw)
    return pareto(kw.pop("layouts"), kw.pop("objectives"), kw.pop("scenario", None),
                  points=2, options=PSOOptions(particles=6, iterations=3), **kw)


@pytest.fixture(scope="module", params=list(CALLS))
def same_call(request):
    argv, kw = CALLS[request.param]
    return argv, library(kw)


def test_the_json_is_the_results_to_dict(capsys, same_call):
    """Nothing differs per run (no timing field): the whole object is compared."""
    argv, front = same_call
    code, out, err = run_cli(capsys, "pareto", *argv, *TINY, "--json")
    assert code == 0, err
    assert json.loads(out) == json.loads(dumps(front.to_dict()))
    assert "PSO runs: about" in err  # the estimate, on stderr


def test_the_text_is_the_results_str_and_the_csv_its_to_csv(capsys, tmp_path, same_call):
    argv, front = same_call
    csv = tmp_path / "front.csv"
    code, out, err = run_cli(capsys, "pareto", *argv, *TINY, "--csv", str(csv))
    assert code == 0, err
    assert out == str(front) + "\n"
    assert csv.read_text() == front.to_csv()


def test_repr_is_short(same_call):
    _, front = same_call
    text = repr(front)
    assert text.startswith("<ParetoFront>\npareto front of ")
    assert len(text.splitlines()) <= REPR_LINES and len(text) <= REPR_CHARS


def test_the_text_of_a_front():
    front = library(CALLS["S1"][1])
    lines = str(front).splitlines()
    assert lines[0] == ("pareto front of S1 (k | (b - c)): body_acc, tire_load_max; road A at "
                        "10 m/s")
    assert lines[1] == "vehicle Table 2 car (tyres 200 kN/m, our choice: Table 2 gives none)"
    assert lines[2].startswith(f"{len(front.F)} distinct non-dominated designs from 4 PSO "
                               "runs; hypervolume ")
    assert lines[-2].startswith("S0 (Table 3): body_acc = 0.17938, tire_load_max = 143.98")
    assert lines[-1].startswith("S1 (Table 3): body_acc = 0.14463")


def test_the_command_line_refuses_a_huge_front_in_one_line(capsys):
    with capped(extra=256 * 2**20, seconds=20):
        code = cli.main(["pareto", "--points", "100000000"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "MAX_RUNS" in err[0]


def test_the_command_line_refuses_a_modal_objective_in_one_line(capsys):
    code = cli.main(["pareto", "--layout", "S1", "--objectives", "body_acc,bounce_damping_ratio"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and err == ["halfcar: error: --objectives: bounce_damping_ratio is a modal "
                                 "output: a Pareto objective is minimised; use --limit "
                                 "'bounce_damping_ratio>=0.2'"]
    assert cli.main(["pareto", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert "outputs to minimise" in help_text and "bound those with --limit" in help_text


def test_pareto_json_csv_plot(capsys, tmp_path):
    csv, png = tmp_path / "f.csv", tmp_path / "f.png"
    code, out, err = run_cli(capsys, "pareto", "--layout", "S1", "--points", "3", *FAST,
                             "--workers", "1", "--json", "--csv", str(csv), "--plot", str(png))
    assert code == 0, err
    d = json.loads(out)
    assert d["objectives"] == ["body_acc", "tire_load_max"] and d["units"] == ["m/s^2", "N"]
    assert d["hypervolume"] > 0 and d["reference"] == [2.0, 2.0]
    assert set(d["marks"]) == {"S0 (Table 3)", "S1 (Table 3)"}
    assert d["marks"]["S0 (Table 3)"]["body_acc"] == pytest.approx(d["baseline"]["body_acc"])
    pts = d["points"]
    assert len(pts) > 5 and set(pts[0]["front"]) == {"k", "b", "c"}
    lines = [x for x in csv.read_text().splitlines() if not x.startswith("#")]
    assert lines[0].startswith("body_acc,tire_load_max,body_acc_over_S0")
    assert len(lines) == 2 + len(pts)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_pareto_text_three_objectives_travel_limit_and_a_plot(capsys, tmp_path):
    png = tmp_path / "f.png"
    code, out, err = run_cli(capsys, "pareto", "--layout", "k | c", "--objectives",
                             "body_acc,tire_load_sum,travel_max", "--points", "2", *FAST,
                             "--workers", "1", "--travel-limit", "S0", "--plot", str(png))
    assert code == 0, err
    assert "hypervolume" in out and "travel limit S0" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("argv, message", [
    (["--objectives", "body_acc,grip"], "--objectives: unknown objective 'grip'"),
    (["--objectives", "body_acc"], "--objectives: give 2 or 3 objectives"),
    (["--travel-limit", "-1"], "--travel-limit must be a positive number of metres or S0"),
    (["--travel-limit", "lots"], "--travel-limit: expected a number, got 'lots'"),
    (["--workers", "0"], "--workers: workers must be a positive integer"),
    (["--reference", "0"], "reference must lie in (0, 1e+06]"),
    (["--reference", "1e300"], "reference must lie in (0, 1e+06]"),
    (["--points", "200", "--objectives", "body_acc,pitch_acc,travel_max"],
     "40003 PSO runs would take about"),
    (["--layout", "S9"], "--layout 'S9' is neither a preset"),
    (["--plot", "f.jpg"], "--plot must end in .png"),
])
def test_pareto_bad_input(capsys, argv, message):
    code, _, err = run_cli(capsys, "pareto", *argv)
    assert code == 2 and err.count("\n") == 1 and message in err, err


def test_force_starts_a_sweep_beyond_the_limit(capsys, monkeypatch):
    """The refusal is the command line's (lti.app.policy): --force starts the sweep, and the
    estimate is still shown."""
    import importlib

    module = importlib.import_module("lti.pareto")  # lti.pareto is the verb
    real = module.estimate

    def long(*args, **kwargs):
        est = real(*args, **kwargs)
        return type(est)(est.what, 10 * est.limit, est.limit, workers=est.workers)

    monkeypatch.setattr(module, "estimate", long)
    code, _, err = run_cli(capsys, "pareto", "--layout", "S0", *TINY)
    assert code == 2 and "would take about 6000 s" in err and "--force" in err
    code, out, err = run_cli(capsys, "pareto", "--layout", "S0", *TINY, "--force")
    assert code == 0 and "about 6000 s on 1 worker(s); limit 600 s" in err
    assert out.startswith("pareto front of S0")
