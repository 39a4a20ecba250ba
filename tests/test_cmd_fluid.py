"""The fluid-inerter commands: ``check --fluid``, ``optimize --fluid`` and ``design-inerter``
(their JSON against the library results: tests/test_cmd_optimize.py).

References: the library calls they stand for (:func:`nonlinear.linearise.linearise`, the
linearised objective, :func:`nonlinear.device_geometry.design_inerter`), the exact RMS of the
linearised design written as a linear network (an independent realisation), and the
bad-input conventions of the CLI (status 2, one line naming the option).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from conftest import dynamic_stiffness_response, frequency_rms, run_cli

from lti.app.cli.cmd_design_inerter import add_parsers, cmd_design_inerter
from lti.app.cli.parser import Parser as _Parser
from lti.fitness import baseline_rms, fitness
from lti.model import OUTPUTS
from lti.network import Network, Strut
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import FluidInerter, FluidParams, fluid_for
from nonlinear.linearise import FluidFromB, linearise
from nonlinear.simulator import DEFAULT_VEPS

V = HalfCar()
A10 = (Road.iso("A"), 10.0)



def _vec(d) -> np.ndarray:
    return np.array([d[k] for k in OUTPUTS])


# -- check --fluid ---------------------------------------------------------------------------


def test_check_fluid_json_is_the_linearisation(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S3b", "--road", "C", "--speed", "20",
                       "--fluid", "table4", "--json")
    assert code == 0
    d = json.loads(out)
    plain = json.loads(run_cli(capsys, "check", "--layout", "S3b", "--json")[1])
    assert set(plain) | {"fluid"} == set(d)  # check's keys, plus the fluid object
    lay = LAYOUTS["S3b"]
    road, speed = Road.iso("C"), 20.0
    lin = linearise(V, Suspension(lay.name), fluid_for(Suspension(lay.name), "table4"), road,
                    speed, veps=DEFAULT_VEPS)
    np.testing.assert_allclose([d[k] for k in OUTPUTS], lin.rms, rtol=1e-9)
    assert d["J"] == pytest.approx(fitness(lin.rms, baseline_rms(V, road, speed))[0],
                                   rel=1e-9)
    devs = d["fluid"]["devices"]
    assert [(x["axle"], x["name"]) for x in devs] == [("front", "b"), ("rear", "b")]
    np.testing.assert_allclose([x["c_eq"] for x in devs], lin.c_eq, rtol=1e-12)
    np.testing.assert_allclose([x["sigma_v"] for x in devs], lin.sigma_v, rtol=1e-12)
    assert d["fluid"]["iterations"] == lin.iterations and d["fluid"]["veps"] == DEFAULT_VEPS
    assert devs[0]["c1"] == 1015.0 and devs[0]["f0"] == 30.0  # Table 4 row nearest 343 kg
    assert d["inputs"]["fluid"] == "table4"


def test_check_fluid_weighted_outputs_are_those_of_the_linearised_network(capsys):
    """The comfort outputs of a fluid check: the exact solver on the linearised design
    written out as a network with explicit dampers (port admittance, not the node model)."""
    code, out, _ = run_cli(capsys, "check", "--layout", "k | c | b", "--front",
                       "k=20000,c=600,b=300", "--rear", "k=20000,c=600,b=300", "--fluid",
                       "c1=1000,c2=0,f0=20", "--point", "0.5", "--json")
    assert code == 0
    d = json.loads(out)
    s = Strut("k | c | b", dict(k=20000, c=600, b=300))
    lin = linearise(V, Suspension.of(s, s), FluidParams(c1=1000, f0=20), *A10, veps=DEFAULT_VEPS)
    cf, cr = (float(c) for c in lin.c_eq)
    net = Network("k | c | b | cx")
    ref = rms(V, Suspension.of(Strut(net, dict(k=20000, c=600, b=300, cx=cf)),
                               Strut(net, dict(k=20000, c=600, b=300, cx=cr))), *A10)
    for k, v in ref.items():
        assert d[k] == pytest.approx(v, rel=1e-9)
    assert {"body_acc_wk", "pitch_acc_we", "point_acc_wk"} <= set(d)


def test_check_fluid_text(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--fluid", "c1=1000")
    assert code == 0
    lay = LAYOUTS["S1"]
    geo = FluidInerter.for_inertance(800.0)
    fluid = {k: FluidParams(1000.0, p.c2, 30.0)
             for k, p in fluid_for(Suspension(lay.name), "geometry").items()}
    lin = linearise(V, Suspension(lay.name), fluid, *A10, veps=DEFAULT_VEPS)
    assert "by statistical linearisation" in out
    assert "fluid inerters (c1=1000; the names not given from the geometry)" in out
    row = re.search(r"^front b\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)", out, re.M).groups()
    # names not given keep their geometry-derived values (as `simulate --fluid` does)
    assert float(row[0]) == 1000 and float(row[1]) == pytest.approx(geo.c2, rel=1e-3)
    assert float(row[4]) == pytest.approx(lin.c_eq[0], rel=1e-3)
    assert f"converged in {lin.iterations} iterations" in out
    printed = float(re.search(r"^body_acc\s+\S+\s+(\S+)", out, re.M).group(1))
    assert printed == pytest.approx(lin.rms[0], rel=1e-4)


def test_check_ideal_fluid_is_the_plain_check(capsys):
    a = json.loads(run_cli(capsys, "check", "--layout", "S2", "--json")[1])
    b = json.loads(run_cli(capsys, "check", "--layout", "S2", "--fluid", "c1=0,c2=0,f0=0",
                       "--json")[1])
    for k in OUTPUTS + ("J",):
        assert b[k] == pytest.approx(a[k], rel=1e-9)
    assert b["fluid"]["iterations"] == 0


def test_check_fluid_friction_warning(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "k | c | b", "--front",
                       "k=20000,c=600,b=300", "--rear", "k=20000,c=600,b=300", "--fluid",
                       "c1=0,c2=0,f0=300")
    assert code == 0
    assert out.count("warning: device") == 2 and "friction-dominated" in out
    d = json.loads(run_cli(capsys, "check", "--layout", "k | c | b", "--front",
                       "k=20000,c=600,b=300", "--rear", "k=20000,c=600,b=300", "--fluid",
                       "c1=0,c2=0,f0=300", "--json")[1])
    assert all(x["friction_dominated"] for x in d["fluid"]["devices"])
    assert len(d["fluid"]["warnings"]) == 2


BAD = [
    (["check", "--fluid", "c1=-1"], "--fluid: c1 must be a non-negative finite number"),
    (["check", "--fluid", "f0=nan"], "--fluid f0: expected a finite number"),
    (["check", "--fluid", "c2=inf"], "--fluid c2: expected a finite number"),
    (["check", "--fluid", "c3=1"], "--fluid: unknown name 'c3'"),
    (["check", "--fluid", "tabel4"], "--fluid must be table4 / geometry or c1="),
    (["check", "--layout", "S0", "--fluid", "table4"], "--fluid is given, but the network"),
    # no stationary response: a clear message, never a silent last iterate
    (["check", "--layout", "k | b", "--front", "k=20000,b=300", "--rear", "k=20000,b=300",
      "--fluid", "c1=0,c2=0,f0=0"], "--fluid: linearisation of front"),
    (["optimize", "--fluid", "c1=-1"], "--fluid: c1 must be a non-negative finite number"),
    (["optimize", "--fluid", "x=1"], "--fluid: unknown name 'x'"),
    (["optimize", "--layout", "S0", "--fluid", "geometry"], "--fluid is given, but the"),
    (["optimize", "--fluid", "geometry", "--iterations", "100000"], "would take about"),
]


@pytest.mark.parametrize("argv, message", BAD)
def test_bad_fluid_input_exits_2_with_one_line(capsys, argv, message):
    code, _, err = run_cli(capsys, *argv)
    assert code == 2
    assert message in err, err
    assert err.count("\n") == 1 and err.startswith("halfcar: error: ")


def test_non_convergence_is_an_error_not_a_result():
    """The message names the reason; no RMS is printed."""
    p = subprocess.run([sys.executable, "-m", "lti.app.cli", "check", "--layout", "k | b",
                        "--front", "k=20000,b=300", "--rear", "k=20000,b=300", "--fluid",
                        "c1=0,c2=0,f0=0"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and p.stdout == ""
    assert "no stationary response" in p.stderr and "Traceback" not in p.stderr


# -- optimize --fluid ----------------------------------------------------------------------


def test_optimize_fluid_json(capsys):
    code, out, _ = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "8",
                       "--iterations", "6", "--fluid", "geometry", "--json")
    assert code == 0
    d = json.loads(out)
    plain = json.loads(run_cli(capsys, "optimize", "--layout", "S1", "--particles", "8",
                           "--iterations", "6", "--json")[1])
    assert set(plain) | {"fluid"} == set(d)
    front, rear = Strut("k | (b - c)", d["front"]), Strut("k | (b - c)", d["rear"])
    lin = linearise(V, Suspension.of(front, rear), FluidFromB("geometry"), *A10, veps=DEFAULT_VEPS)
    np.testing.assert_allclose(_vec(d["rms"]), lin.rms, rtol=1e-6)  # PSO tol 1e-6
    assert d["J"] == pytest.approx(fitness(lin.rms, baseline_rms(V, *A10))[0], rel=1e-6)
    np.testing.assert_allclose([x["c_eq"] for x in d["fluid"]["devices"]], lin.c_eq,
                               rtol=1e-5)
    assert d["inputs"]["fluid"] == "geometry"


def test_optimize_fluid_text_with_values(capsys):
    code, out, _ = run_cli(capsys, "optimize", "--layout", "S3b", "--particles", "6",
                       "--iterations", "4", "--fluid", "c1=500,f0=10")
    assert code == 0
    assert "fluid inerters (c1=500,f0=10) by statistical linearisation" in out
    assert re.search(r"fluid inerter front b: c1=500 N s\^2/m\^2, c2=\S+ N s/m, f0=10 N", out)
    assert ("verify by simulation: halfcar simulate --layout 'k1 | (b - (k2 | c))' "
            "--front k1=") in out
    assert "--fluid c1=500,f0=10" in out
    assert "J (normalised so S0 = 1, linearised):" in out


# -- design-inerter --------------------------------------------------------------------------


def _design(*argv):
    p = _Parser(prog="halfcar")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    add_parsers(sub)
    return p.parse_args(["design-inerter", *argv])


@pytest.mark.slow  # seconds: make test-slow (CI)
def test_design_inerter_json(capsys):
    args = _design("--layout", "S1", "--particles", "8", "--iterations", "6", "--restarts",
                   "1", "--duration", "30", "--bounds", "b=100:400", "--json")
    assert cmd_design_inerter(args) == 0
    d = json.loads(capsys.readouterr().out)
    assert {"layout", "front", "rear", "oil", "devices", "J", "J_restarts",
            "network_at_bounds", "rms_linearised", "simulated", "inputs"} <= set(d)
    assert d["oil"]["grade"].startswith("VG")
    for dev in d["devices"]:
        assert 0.002 <= dev["tube_diameter"] <= 0.010 + 1e-12
        assert 0.012 - 1e-12 <= dev["rod_diameter"] <= 0.6 * dev["bore_diameter"] + 1e-12
        assert dev["coil_length"] <= 0.25 + 1e-9 and 100 - 1e-6 <= dev["b"] <= 400 + 1e-6
        strut = d[dev["axle"]]
        assert strut["b"] == pytest.approx(dev["b"], rel=1e-12)
    front, rear = Strut("k | (b - c)", d["front"]), Strut("k | (b - c)", d["rear"])
    fluid = {(x["axle"], x["name"]): FluidParams(x["c1"], x["c2"], x["f0"])
             for x in d["devices"]}
    lin = linearise(V, Suspension.of(front, rear), fluid, *A10, veps=DEFAULT_VEPS)
    np.testing.assert_allclose(_vec(d["rms_linearised"]), lin.rms, rtol=1e-9)
    assert d["J"] == pytest.approx(fitness(lin.rms, baseline_rms(V, *A10))[0], rel=1e-9)
    sim = d["simulated"]
    assert sim["duration"] == 30.0 and sim["J"] is not None
    # a short run: the simulated RMS within a generous 4 x its 95 % interval (plus 3 %)
    for k in OUTPUTS:
        assert abs(sim["rms"][k] - d["rms_linearised"][k]) <= (4 * sim["ci95"][k]
                                                              + 0.03 * sim["rms"][k]), k


def test_design_inerter_text(capsys):
    args = _design("--layout", "S3b", "--particles", "6", "--iterations", "4",
                   "--restarts", "1", "--duration", "0", "--grades", "VG10,VG46")
    assert cmd_design_inerter(args) == 0
    out = capsys.readouterr().out
    assert re.search(r"^oil VG(10|46): rho = ", out, re.M)
    assert re.search(r"^front b\s+\d", out, re.M) and re.search(r"^rear b\s+\d", out, re.M)
    assert "J (eq 24, linearised, S0 = 1):" in out and "simulated check" not in out


def _s0_body_acc(road: Road, speed: float) -> float:
    """S0's RMS body acceleration by frequency integration (conftest), not lti.model."""
    s0 = LAYOUTS["S0"]
    return float(frequency_rms(lambda w: dynamic_stiffness_response(V, s0.front, s0.rear, w),
                               road, speed, V.wheelbase / speed)[0])


@pytest.mark.slow  # a device design, 1.2 s; test-slow (CI) runs it
def test_design_inerter_takes_a_profile_and_an_objective(capsys):
    """Issue 23, item 14: --profile and --objective as optimize takes them.  A one-case
    profile is --road/--speed bit for bit; with --objective body_acc=1 on two cases, J is
    the share-weighted mean of each case's body_acc over S0's, the design's RMS from its
    devices' own linearisation and S0's by frequency integration."""
    small = ["--layout", "S1", "--particles", "6", "--iterations", "4", "--restarts", "1",
             "--duration", "0", "--json"]
    assert cmd_design_inerter(_design(*small, "--road", "A", "--speed", "10")) == 0
    plain = json.loads(capsys.readouterr().out)
    assert cmd_design_inerter(_design(*small, "--profile", "A@10:1")) == 0
    one = json.loads(capsys.readouterr().out)
    assert (one["front"], one["rear"], one["J"]) == (plain["front"], plain["rear"], plain["J"])
    assert cmd_design_inerter(_design(*small, "--profile", "A@10:0.4,B@20:0.6",
                                      "--objective", "body_acc=1")) == 0
    d = json.loads(capsys.readouterr().out)
    front, rear = Strut("k | (b - c)", d["front"]), Strut("k | (b - c)", d["rear"])
    fluid = {(x["axle"], x["name"]): FluidParams(x["c1"], x["c2"], x["f0"])
             for x in d["devices"]}
    js = []
    for (grade, speed), row in zip((("A", 10.0), ("B", 20.0)), d["conditions"]):
        road = Road.iso(grade)
        lin = linearise(V, Suspension.of(front, rear), fluid, road, speed, veps=DEFAULT_VEPS)
        js.append(lin.rms[0] / _s0_body_acc(road, speed))
        assert row["J"] == pytest.approx(js[-1], rel=1e-6)  # the search's tolerance 1e-6
    assert d["J"] == pytest.approx(0.4 * js[0] + 0.6 * js[1], rel=1e-6)
    assert d["inputs"]["objective"] == {"body_acc": 1.0} and d["inputs"]["weights"] is None
    assert cmd_design_inerter(_design(*small[:-1], "--profile", "A@10:0.4,B@20:0.6",
                                      "--objective", "body_acc=1")) == 0
    out = capsys.readouterr().out
    assert "2 condition(s) x 1 load(s) (mean of J over the cases)" in out
    assert "per case (condition, load, share, J): A@10 vehicle 0.4 " in out
    assert "J (linearised, S0 = 1):" in out


@pytest.mark.parametrize("argv, message", [
    (["--profile", "A@10:1", "--road", "B"], "give --profile, or --road and --speed, not both"),
    (["--objective", "body_acc=-1"], "--objective"),
    (["--weights", ""], "--weights must not be empty"),
    (["--layout", "S0"], "has no inerter"),
    (["--tube", "0.01:0.002"], "--tube: need 0 < lo <= hi"),
    (["--bore", "abc"], "--bore: expected lo:hi"),
    (["--grades", "VG999"], "--grades: unknown grade 'VG999'"),
    (["--f0", "-1"], "--f0 must be a non-negative finite number"),
    (["--duration", "nan"], "--duration must be a non-negative finite number"),
    (["--weights", "w9=1"], "--weights: expected w1..w4=value"),
    (["--bounds", "q=1:2"], "bounds given for 'q'"),
    (["--particles", "5000", "--iterations", "5000"], "would take about"),
    (["--bore", "0.030:0.031", "--tube", "0.0099:0.01", "--coil-length", "0.001"],
     "device bounds:"),
])
def test_design_inerter_bad_input(argv, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        cmd_design_inerter(_design(*argv))


def test_design_inerter_options_have_help():
    p = _Parser(prog="halfcar")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    add_parsers(sub)
    dp = sub.choices["design-inerter"]
    for a in dp._actions:
        if a.option_strings and a.dest != "help":
            assert a.help, a.option_strings


def test_cmd_fluid_import_is_light():
    """Building the command line imports no nonlinear core, scipy or matplotlib."""
    code = ("import sys, lti.app.cli.cmd_design_inerter; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('nonlinear', 'scipy', 'matplotlib')))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr


# -- the report ------------------------------------------------------------------------------


@pytest.mark.slow
def test_linearisation_report_smoke(tmp_path):
    """The report in its quick configuration, written into a temporary folder."""
    from lti.app.reports.linearisation import Config, build

    md = build(tmp_path, Config.quick())
    text = (tmp_path / "linearisation.md").read_text()
    assert (tmp_path / "linearisation_1to1.png").stat().st_size > 10_000
    assert "## 1. The linearisation against the simulator" in text
    assert "## 4. The (N) rows of Tables 5–6 by linearisation" in text
    assert "nan" not in text and len(md) > 20


def test_design_inerter_constraints(capsys):
    """The feasibility constraints of the search commands hold in design-inerter: a static
    stiffness range and a sag limit, checked on the optimum by hand (strut load over k)."""
    args = _design("--layout", "S1", "--particles", "8", "--iterations", "6", "--restarts",
                   "1", "--duration", "0", "--static-stiffness", "25000:60000", "--sag-max",
                   "0.16", "--json")
    assert cmd_design_inerter(args) == 0
    d = json.loads(capsys.readouterr().out)
    for i, ax in enumerate(("front", "rear")):
        k = d[ax]["k"]  # S1 = k | (b - c): the spring alone carries the car
        assert 25000 * (1 - 1e-9) <= k <= 60000 * (1 + 1e-9)
        assert d["static"][ax]["stiffness"] == pytest.approx(k, rel=1e-12)
        assert d["static"][ax]["sag"] == pytest.approx(V.strut_loads[i] / k, rel=1e-12)
        assert d["static"][ax]["sag"] <= 0.16 * (1 + 1e-9)
    args = _design("--layout", "S1", "--particles", "6", "--iterations", "4", "--restarts",
                   "1", "--duration", "0", "--static-stiffness", "25000:60000")
    assert cmd_design_inerter(args) == 0
    out = capsys.readouterr().out
    assert "static front: stiffness" in out and "helix R: the radius the tube" in out


def test_design_inerter_confirms_by_the_rule_of_optimize(capsys):
    """audit 11: without --restarts, design-inerter runs until two runs agree
    (lti.swarm.run_plan: 2, more while no two agree within AGREE, at most 4), as optimize;
    --restarts 1 is warned about, in text and JSON (``confirmed``, ``warnings``)."""
    from lti.swarm import AGREE, run_plan

    small = ["--layout", "S1", "--particles", "4", "--iterations", "2", "--duration", "0",
             "--grades", "VG46"]
    assert cmd_design_inerter(_design(*small, "--json")) == 0
    d = json.loads(capsys.readouterr().out)
    first, most = run_plan()
    js = d["J_restarts"]
    # the rule, checked from the J of the runs: stop at the first run that makes two agree
    agree = [sorted(js[:n])[1] - sorted(js[:n])[0] <= AGREE * sorted(js[:n])[0]
             for n in range(2, len(js) + 1)]
    assert first <= len(js) <= most and d["confirmed"] == agree[-1]
    assert not any(agree[:-1]) and (agree[-1] or len(js) == most)
    assert (d["warnings"] == []) == d["confirmed"]
    assert (d["inputs"]["restarts"], d["inputs"]["max_restarts"]) == (first, most)

    assert cmd_design_inerter(_design(*small, "--restarts", "1", "--json")) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["J_restarts"]) == 1 and d["confirmed"] is False
    assert len(d["warnings"]) == 1 and d["warnings"][0].startswith(
        "one run only (--restarts 1): no second run confirms")
    assert cmd_design_inerter(_design(*small, "--restarts", "1")) == 0
    assert "warning: one run only (--restarts 1)" in capsys.readouterr().out


def test_design_inerter_library_default_is_exactly_restarts():
    """The library keeps its rule (exactly ``restarts`` runs) unless ``max_restarts`` asks
    for more; ``max_restarts < restarts`` is refused."""
    from lti.swarm import PSOOptions
    from nonlinear.device_geometry import design_inerter

    d = design_inerter("S1", options=PSOOptions(4, 2), progress=False, restarts=1,
                       grades=("VG46",))
    assert len(d.restarts) == 1 and d.confirmed is False
    with pytest.raises(ValueError, match="max_restarts must be >= restarts"):
        design_inerter("S1", restarts=3, max_restarts=2)
