"""Operating profiles (lti/profile.py and --profile/--vehicle/--aggregate of the CLI).

References: the share-weighted mean and the maximum of single-condition ``halfcar check``
runs (each an exact eq (24) checked in test_cli.py); S0 scores 1 on any profile by
construction of the normalisation (each case by S0 on that case).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import run_cli

from lti.profile import read_profile
from lti.vehicle import HalfCar

PROFILE = "B@13.9:0.4,B@22.2:0.3,A@33.3:0.3"
TOML = """
[[condition]]
name = "city"
road = "B"
speed = 13.9
share = 0.4
[[condition]]
road = "B"
speed = 22.2
share = 0.3
[[condition]]
road = 1.6e-05
speed = 33.3
share = 0.3
[[load]]
name = "empty"
[[load]]
name = "laden"
share = 2
body_mass = 990.0
"""



def check_json(capsys, *argv, status=0):
    code, out, err = run_cli(capsys, "check", *argv, "--json")
    assert code == status, err
    return json.loads(out)


def test_profile_J_is_the_share_weighted_mean_of_single_checks(capsys):
    d = check_json(capsys, "--layout", "S3b", "--profile", PROFILE)
    singles = [check_json(capsys, "--layout", "S3b", "--road", g, "--speed", u)["J"]
               for g, u in (("B", "13.9"), ("B", "22.2"), ("A", "33.3"))]
    shares = np.array([0.4, 0.3, 0.3])
    assert d["aggregate"] == {"J": pytest.approx(float(shares @ singles), rel=1e-12),
                              "method": "mean"}
    assert [c["J"] for c in d["conditions"]] == pytest.approx(singles, rel=1e-12)
    assert [c["share"] for c in d["conditions"]] == pytest.approx(list(shares))
    worst = check_json(capsys, "--layout", "S3b", "--profile", PROFILE, "--aggregate", "max")
    assert worst["aggregate"]["J"] == pytest.approx(max(singles), rel=1e-12)
    s0 = check_json(capsys, "--layout", "S0", "--profile", PROFILE)
    assert s0["aggregate"]["J"] == pytest.approx(1.0, rel=1e-12)


def test_a_one_condition_profile_is_todays_check(capsys):
    a = check_json(capsys, "--layout", "S2", "--profile", "C@20")
    b = check_json(capsys, "--layout", "S2", "--road", "C", "--speed", "20")
    assert a == b  # one condition, one load: the same scenario, the same result (exactly)


def test_toml_profile_with_loads(capsys, tmp_path):
    f = tmp_path / "use.toml"
    f.write_text(TOML)
    conds, loads = read_profile(f)
    assert [c.name for c in conds] == ["city", "", ""] and conds[2].road.gq0 == 1.6e-5
    assert loads[1].vehicle.body_mass == 990.0 and loads[0].vehicle == HalfCar()
    d = check_json(capsys, "--layout", "S1", "--profile", str(f))
    assert len(d["conditions"]) == 6
    assert sum(c["share"] for c in d["conditions"]) == pytest.approx(1.0)
    laden = [c for c in d["conditions"] if c["load"] == "laden"]
    assert laden[0]["share"] == pytest.approx(2 / 3 * 0.4)  # shares normalised
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--profile", str(f))
    assert code == 0 and "shares normalised" in out and "laden" in out


def test_check_shows_the_static_state_of_every_load(capsys, tmp_path):
    f = tmp_path / "use.toml"
    f.write_text(TOML)
    # S1 sags 362 mm at the front: the constraint is not met, so check exits 1
    d = check_json(capsys, "--layout", "S1", "--profile", str(f), "--sag-max", "0.3", status=1)
    empty, laden = (ld["static"] for ld in d["loads"])
    for ax in ("front", "rear"):
        # The strut carries the body only, so the sag grows by the body-mass ratio.
        assert laden[ax]["sag"] / empty[ax]["sag"] == pytest.approx(990 / 690, rel=1e-12)
        assert laden[ax]["ride_frequency"] < empty[ax]["ride_frequency"]
    sag = {c["constraint"]: c for c in d["constraints"] if c["constraint"].startswith("sag")}
    worst = max(laden["front"]["sag"], empty["front"]["sag"])
    assert sag["sag_front <= 0.3 m"]["value"] == pytest.approx(worst, rel=1e-12)
    assert sag["sag_front <= 0.3 m"]["met"] is (worst <= 0.3)
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--profile", str(f))
    assert code == 0 and "load laden:" in out and "static front" in out
    assert "constraint static_stiffness_front >= 10000 N/m" in out


def test_repeated_vehicles_are_load_cases(capsys, tmp_path):
    empty, laden = tmp_path / "empty.toml", tmp_path / "laden.toml"
    empty.write_text("[vehicle]\n")
    laden.write_text("[vehicle]\nbody_mass = 990.0\n")
    d = check_json(capsys, "--layout", "S1", "--vehicle", str(empty), "--vehicle", str(laden),
                   "--load-shares", "1,3")
    assert [c["load"] for c in d["conditions"]] == ["empty", "laden"]
    assert [c["share"] for c in d["conditions"]] == pytest.approx([0.25, 0.75])


@pytest.mark.parametrize("argv, message", [
    (["--profile", "B@13.9:0"], "share must be a positive finite number"),
    (["--profile", "B@13.9:-1"], "share must be a positive finite number"),
    (["--profile", "B@13.9:nan"],
     "--profile 'B@13.9:nan': share must be a positive finite number, got nan"),
    (["--profile", ""], "--profile must not be empty"),
    (["--profile", "B@13.9,,A@10"], "empty item"),
    (["--profile", "Z@13.9"], "road grade must be one of A-H"),
    (["--profile", "B@0"], "speed must be a positive finite number"),
    (["--profile", "B13.9"], "expected ROAD@SPEED"),
    (["--profile", "B@10", "--road", "C"], "give --profile, or --road and --speed"),
    (["--load-shares", "1,2"], "--load-shares needs two or more --vehicle files"),
    (["--profile", "/nonexistent/p.toml"], "does not exist"),
    (["--profile", ",".join(["A@10"] * 1001)], "MAX_CASES"),
])
def test_hostile_profiles(capsys, argv, message):
    code, _, err = run_cli(capsys, "check", "--layout", "S1", *argv)
    assert code == 2 and err.count("\n") == 1 and message in err, err


@pytest.mark.parametrize("text, message", [
    ("[[condition]]\nroad = 'B'\nspeed = 10\ngrip = 1\n", "unknown key 'grip'"),
    ("[[condition]]\nroad = 'B'\n", "speed is missing"),
    ("[[condition]]\nroad = 'B'\nspeed = 'fast'\n", "speed must be a number"),
    ("[[condition]]\nroad = true\nspeed = 10\n", "road must be a number"),
    ("[[load]]\nmass = 1\n", "unknown key 'mass'"),
    ("[[load]]\nbody_mass = -5\n", "body_mass must be a positive finite number"),
    ("[wrong]\n", "unknown table 'wrong'"),
    ("x = [1,\n", "not valid TOML"),
    ("", r"no \[\[condition\]\] or \[\[load\]\] table"),
])
def test_hostile_profile_files(tmp_path, text, message):
    f = tmp_path / "p.toml"
    f.write_text(text)
    with pytest.raises(ValueError, match=message):
        read_profile(f)


def test_a_load_case_that_makes_s0_unstable_is_refused_and_named(capsys, tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("[[condition]]\nroad = 'A'\nspeed = 10\n[[load]]\nname = 'ok'\n"
                 "[[load]]\nname = 'absurd'\nbody_mass = 1e6\npitch_inertia = 1e8\n"
                 "front_tire_stiffness = 1e3\nrear_tire_stiffness = 1e3\n")
    code, _, err = run_cli(capsys, "check", "--layout", "S1", "--profile", str(f))
    # S1 has no reliable RMS on the absurd car: refused in one line naming that case
    assert code == 2 and "absurd" in err and err.count("\n") == 1, err


def test_optimize_and_sweep_take_the_profile(capsys):
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--profile", PROFILE,
                         "--particles", "6", "--iterations", "3", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert len(d["conditions"]) == 3 and d["aggregate"]["method"] == "mean"
    code, out, err = run_cli(capsys, "sweep", "--layout", "S1", "--profile", PROFILE, "--json")
    assert code == 0, err
    assert len(json.loads(out)["rows"]) == 3


def test_a_profile_scenario_from_text_and_from_a_file(tmp_path):
    """Scenario.from_profile: the text and the TOML file give the same conditions; a file's
    [[load]] tables are the load cases; the sweep's J is the share-weighted mean of each
    condition's J alone (the library's path of check --profile)."""
    from lti.problem import DesignProblem
    from lti.scenario import Scenario
    from lti.suspension import Suspension
    from lti.sweep import sweep

    text = Scenario.from_profile(PROFILE)
    assert [(c.road.name, c.speed, c.share) for c in text.conditions] == [
        ("B", 13.9, 0.4), ("B", 22.2, 0.3), ("A", 33.3, 0.3)]
    f = tmp_path / "p.toml"
    f.write_text(TOML)
    fil = Scenario.from_profile(str(f))
    assert [ld.name for ld in fil.loads] == ["empty", "laden"]
    assert fil.loads[1].vehicle.body_mass == 990.0 and fil.n_cases == 6
    np.testing.assert_allclose(fil.shares, np.outer([1 / 3, 2 / 3], [0.4, 0.3, 0.3]).ravel())
    r = sweep("S3b", text)
    singles = [float(DesignProblem("S3b", Scenario(road=c.road, speed=c.speed)).evaluate(
        Suspension("S3b")).J[0]) for c in text.conditions]
    np.testing.assert_allclose(r.J, singles, rtol=1e-12)
    assert r.aggregate_J == pytest.approx(float(np.dot([0.4, 0.3, 0.3], singles)), rel=1e-12)
