"""The ``halfcar`` command line: outputs against the API and independent references, and a
table of hostile inputs (exit status 2, one line naming the parameter, no traceback)."""

import json
import re
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import dynamic_stiffness_response, frequency_rms, run_cli

from lti.app.cli import main
from lti.network import Strut
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar

KEYS6 = {"body_acc", "pitch_acc", "travel_front", "travel_rear", "tire_load_front",
         "tire_load_rear"}



def test_check_text_values_are_the_exact_rms(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--road", "A", "--speed", "10")
    assert code == 0
    lay = LAYOUTS["S1"]
    v = HalfCar()
    ref = frequency_rms(lambda w: dynamic_stiffness_response(v, lay.front, lay.rear, w),
                        Road.iso("A"), 10.0, v.wheelbase / 10.0)
    for k, r in zip(("body_acc", "pitch_acc", "travel_front", "travel_rear",
                     "tire_load_front", "tire_load_rear"), ref):
        printed = float(re.search(rf"^{k}\s+\S+\s+(\S+)", out, re.M).group(1))
        assert printed == pytest.approx(r, rel=1e-4)  # printed to 5 significant digits
    assert "J (eq 24, normalised so S0 = 1): 0.9602" in out
    assert "ISO 2631-1 comfort at the CG: a_v =" in out


def test_check_json_keys_and_values(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S2", "--road", "C", "--speed", "20",
                       "--point", "0.4", "--json")
    assert code == 0
    d = json.loads(out)
    assert KEYS6 | {"body_acc_wk", "pitch_acc_we", "point_acc_wk", "J", "J_terms",
                    "comfort", "inputs", "static", "modes", "constraints",
                    "tire_load_ratio_front", "tire_load_ratio_rear", "lift_off_front",
                    "lift_off_rear", "body_modes", "warnings"} == set(d)
    # road holding: RMS dynamic tyre load over the static wheel load (g m b/(a+b) + g m_f)
    v = HalfCar()
    wheel = 9.80665 * (v.body_mass * v.b / v.wheelbase + v.front_unsprung_mass)
    assert d["tire_load_ratio_front"] == pytest.approx(d["tire_load_front"] / wheel, rel=1e-12)
    assert d["static"]["front"]["wheel_load"] == pytest.approx(wheel, rel=1e-12)
    assert d["static"]["front"]["stiffness"] == LAYOUTS["S2"].front.as_dict()["k1"]
    assert {m["kind"] for m in d["modes"]} >= {"bounce", "pitch", "wheel_front", "wheel_rear"}
    assert all(c["met"] for c in d["constraints"])
    lay = LAYOUTS["S2"]
    ref = rms(HalfCar(), Suspension.of(lay.front, lay.rear), Road.iso("C"), 20.0)
    for k, v in ref.items():
        assert d[k] == pytest.approx(v, rel=1e-12)
    assert d["inputs"]["road"]["grade"] == "C" and d["inputs"]["speed"] == 20.0
    assert d["inputs"]["version"] and d["inputs"]["front"] == lay.front.as_dict()


def test_s0_scores_one_for_any_weights(capsys):
    for w in ("w1=1,w2=1,w3=1,w4=1", "w1=0.5"):
        _, out, _ = run_cli(capsys, "check", "--layout", "S0", "--weights", w, "--json")
        assert json.loads(out)["J"] == pytest.approx(1.0, rel=1e-12)
    _, out, _ = run_cli(capsys, "check", "--layout", "S0", "--objective", "comfort", "--json")
    assert json.loads(out)["J"] == pytest.approx(1.0, rel=1e-12)


def test_travel_penalty_is_its_own_term(capsys):
    _, out, _ = run_cli(capsys, "check", "--layout", "S1", "--travel", "penalty", "--json")
    d = json.loads(out)
    lay, base = LAYOUTS["S1"], LAYOUTS["S0"]
    r = rms(HalfCar(), Suspension.of(lay.front, lay.rear), "A", 10.0)
    b = rms(HalfCar(), Suspension.of(base.front, base.rear), "A", 10.0)
    pen = 10 * sum(max(0.0, r[k] / b[k] - 1) for k in ("travel_front", "travel_rear"))
    assert d["J_terms"]["travel_penalty"] == pytest.approx(pen, rel=1e-12)
    assert d["J"] == pytest.approx(d["J_terms"]["weighted"] + pen, rel=1e-12)


def test_overrides_expression_kt_and_vehicle_file(capsys, tmp_path):
    _, out, _ = run_cli(capsys, "check", "--layout", "S1", "--front", "b=300", "--json")
    lay = LAYOUTS["S1"]
    ref = rms(HalfCar(), Suspension.of(lay.front.replace(b=300.0), lay.rear), "A", 10.0)
    assert json.loads(out)["body_acc"] == pytest.approx(ref["body_acc"], rel=1e-12)
    code, out2, _ = run_cli(capsys, "check", "--layout", "k | (b - c)", "--front",
                        "k=10000,b=800,c=1759", "--rear", "k=10000,b=455,c=1325", "--json")
    _, base, _ = run_cli(capsys, "check", "--layout", "S1", "--json")
    assert code == 0 and json.loads(out2)["body_acc"] == json.loads(base)["body_acc"]
    car = tmp_path / "car.toml"
    car.write_text("[vehicle]\nbody_mass = 800\nfront_tire_stiffness = 180000\n")
    _, out3, _ = run_cli(capsys, "check", "--layout", "S1", "--vehicle", str(car), "--kt",
                     "150000", "--json")
    v = HalfCar(body_mass=800.0).with_tire_stiffness(150e3)  # --kt overrides both tyres
    ref = rms(v, Suspension.of(lay.front, lay.rear), "A", 10.0)
    assert json.loads(out3)["tire_load_front"] == pytest.approx(ref["tire_load_front"],
                                                                rel=1e-12)


def test_sweep_json_csv_and_plot(capsys, tmp_path):
    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A,C", "--speeds",
                       "10:20:10", "--csv", str(csv), "--plot", str(png), "--json")
    assert code == 0
    d = json.loads(out)
    assert [(r["road"], r["speed"]) for r in d["rows"]] == [("A", 10), ("A", 20), ("C", 10),
                                                          ("C", 20)]
    lay = LAYOUTS["S1"]
    ref = rms(HalfCar(), Suspension.of(lay.front, lay.rear), "C", 20.0)
    assert d["rows"][3]["body_acc"] == pytest.approx(ref["body_acc"], rel=1e-12)
    lines = csv.read_text().splitlines()
    header = [ln for ln in lines if not ln.startswith("#")]
    assert header[0].startswith("road,speed,body_acc") and header[1].startswith("-,m/s,m/s^2")
    assert png.stat().st_size > 10_000


def test_info_commands(capsys):
    code, out, _ = run_cli(capsys, "presets", "--json")
    d = json.loads(out)
    assert code == 0 and d["presets"]["S3b"]["network"] == "k1 | (b - (k2 | c))"
    _, out, _ = run_cli(capsys, "roads", "--json")
    assert json.loads(out)["grades"]["C"]["mean"] == pytest.approx(256e-6)  # Table 1
    _, out, _ = run_cli(capsys, "vehicle")
    assert "[vehicle]" in out and "body_mass = 690.0" in out
    code, out, _ = run_cli(capsys, "--version")
    assert code == 0 and out.startswith("halfcar ")
    code, out, _ = run_cli(capsys)
    assert code == 0 and "check" in out and "sweep" in out


def test_every_option_shows_its_default_in_help(capsys):
    from lti.app.cli import build_parser

    sub = build_parser()._subparsers._group_actions[0].choices
    for name, p in sub.items():
        for a in p._actions:
            if a.option_strings and a.dest != "help":
                assert a.help, f"{name} {a.option_strings} has no help"


def test_optimize_json_and_text(capsys):
    code, out, _ = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "10",
                       "--iterations", "15", "--seed", "3", "--json")
    assert code == 0
    d = json.loads(out)
    assert {"layout", "front", "rear", "J", "rms", "inputs", "restarts",
            "at_bounds"} <= set(d)
    r = rms(HalfCar(), Suspension("k | (b - c)", front=d["front"], rear=d["rear"]),
            Road.iso("A"), 10.0)
    for k, v in r.items():
        assert d["rms"][k] == pytest.approx(v, rel=1e-12)


def test_optimize_same_front_rear_fixed_values_start_and_restarts(capsys):
    code, out, _ = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "8",
                       "--iterations", "10", "--same-front-rear", "--bounds", "k=15000:15000",
                       "--restarts", "3", "--json")
    d = json.loads(out)
    assert code == 0 and d["front"] == d["rear"] and d["front"]["k"] == 15000.0
    assert len(d["restarts"]) == 3 and d["J"] == min(d["restarts"])
    # a start design is the first particle: J can only be at least as good as it
    _, ref, _ = run_cli(capsys, "check", "--layout", "S1", "--json")
    _, out, _ = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "4",
                    "--iterations", "2", "--front", "k=10000", "--json")
    assert json.loads(out)["J"] <= json.loads(ref)["J"] + 1e-12
    code, text, _ = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "6",
                        "--iterations", "30", "--bounds", "c=4000:5000", "--restarts", "2")
    assert code == 0 and "on a bound" in text and "restarts: J from" in text


# the constrained optimum of issue 23, item 5
ITEM5 = ["optimize", "--layout", "S3b", "--road", "A", "--speed", "10", "--sag-max", "0.2",
         "--limit", "travel_front<=S0", "--limit", "travel_rear<=S0"]


def test_optimize_runs_until_two_agree_by_default(capsys):
    """Without --restarts: two runs, and they agree (S1, a small swarm): no warning; the
    runs are those of --restarts 2 from the same seed, bit for bit."""
    small = ["--particles", "10", "--iterations", "30", "--seed", "0", "--json"]
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", *small)
    d = json.loads(out)
    assert code == 0 and len(d["restarts"]) == 2 and d["confirmed"] is True
    assert d["warnings"] == [] and (d["inputs"]["restarts"], d["inputs"]["max_restarts"]) == (2, 4)
    two = json.loads(run_cli(capsys, "optimize", "--layout", "S1", *small, "--restarts", "2")[1])
    assert two["restarts"] == d["restarts"] and two["front"] == d["front"]


@pytest.mark.slow  # four PSO runs, 2 s; test-slow (CI) runs it
def test_optimize_warns_when_no_second_run_confirms(capsys):
    """The constrained problem of item 5 with a small swarm: the runs disagree, so up to 4
    are made and the result says it may not be the optimum; --restarts 1 says that no
    second run confirms it."""
    small = ["--particles", "20", "--iterations", "60"]
    code, out, err = run_cli(capsys, *ITEM5, *small, "--json")
    d = json.loads(out)
    js = d["restarts"]
    assert code == 0 and len(js) == 4 and d["confirmed"] is False and d["J"] == min(js)
    assert sorted(js)[1] - sorted(js)[0] > 1e-3 * min(js)  # no two agree: by hand
    assert d["warnings"] == [f"the 4 runs disagree (J from {min(js):.6g} to {max(js):.6g}; "
                             "no two within 0.1 %): the best found may not be the optimum; "
                             "add --restarts or --iterations"]
    code, out, err = run_cli(capsys, *ITEM5, *small, "--restarts", "1")
    assert code == 0
    assert re.search(r"^warning: one run only \(--restarts 1\): no second run confirms that "
                     r"J = \S+ is the optimum; without --restarts, runs are made until two "
                     r"agree$", out, re.M)
    assert "PSO: 20 particles x 60 iterations x 1 run(s) from seed 0" in out


@pytest.mark.slow
def test_the_constrained_optimum_of_item_5_is_found_by_default(capsys):
    """Item 5: one run stops at J = 0.961212 with rear b on its bound; the default runs
    find J within 0.1 % of the feasible 0.95770 the audit found independently, and the
    design meets the limits, checked by hand: sag = strut load / k1 (S3b's k1 alone carries
    the car) and the RMS travel by frequency integration (conftest.frequency_rms)."""
    code, out, err = run_cli(capsys, *ITEM5, "--json")
    d = json.loads(out)
    assert code == 0 and d["confirmed"] and d["warnings"] == []
    assert d["J"] <= 0.95770 * (1 + 1e-3) and d["restarts"][0] > 0.96  # the stuck run
    v, net = HalfCar(), LAYOUTS["S3b"].network
    f, r = Strut(net, d["front"]), Strut(net, d["rear"])
    for i, ax in enumerate(("front", "rear")):
        assert v.strut_loads[i] / d[ax]["k1"] <= 0.2 * (1 + 1e-9)
    s0 = LAYOUTS["S0"]

    def travel(front, rear):
        return frequency_rms(lambda w: dynamic_stiffness_response(v, front, rear, w),
                             Road.iso("A"), 10.0, v.wheelbase / 10.0)[2:4]

    assert np.all(travel(f, r) <= travel(s0.front, s0.rear) * (1 + 1e-6))


def test_optimize_shows_its_estimate_and_progress(capsys):
    """Item 11: the measured estimate, then a line per run with the elapsed time, on stderr
    (the catalogue's way); with --json only the estimate."""
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "10",
                             "--iterations", "30")
    lines = err.splitlines()
    assert code == 0 and len(lines) == 3, err
    assert re.fullmatch(r"optimize: 2 to 4 runs \(until two agree within 0\.1 %\) of 10 "
                        r"particles x 30 iterations: about \d+ s on 1 worker\(s\) \(measured "
                        r"\d+ us per design on this machine now\), up to about \d+ s if the "
                        r"runs disagree; limit 600 s", lines[0])
    assert re.fullmatch(r"  \[1/2\] run 1 \(seed 0\): J = \S+  \([\d.]+ s elapsed, about "
                        r"[\d.]+ s left\)", lines[1])
    assert re.fullmatch(r"  \[2/2\] run 2 \(seed 1\): J = \S+: two runs agree  \([\d.]+ s "
                        r"elapsed\)", lines[2])
    assert "restarts: J from" in out and "warning" not in out
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "10",
                             "--iterations", "30", "--json")
    assert code == 0 and len(err.splitlines()) == 1 and err.startswith("optimize: 2 to 4 ")


HUMP = "bump:height=0.08,length=3.7"


def test_optimize_reports_the_event_metrics_of_its_result(capsys):
    """Item 10: --event without an event constraint is no longer dropped: the optimum's
    event metrics are printed and in the JSON, the numbers of ``check --event`` for that
    design, and within the sampling bound of lti.transient (0.12 %) of the ``event``
    command's own pipeline."""
    argv = ["--event", HUMP, "--event-speed", "8"]
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "8",
                             "--iterations", "5", "--restarts", "1", *argv, "--json")
    assert code == 0, err
    d = json.loads(out)
    vals = d["events"]["values"]
    assert {"event_body_acc_peak", "event_compression_front", "event_unload_ratio_rear"} \
        <= set(vals)
    front = ",".join(f"{k}={v!r}" for k, v in d["front"].items())
    rear = ",".join(f"{k}={v!r}" for k, v in d["rear"].items())
    design = ["--layout", "S1", "--front", front, "--rear", rear]
    c = json.loads(run_cli(capsys, "check", *design, *argv, "--json")[1])
    assert c["events"] == d["events"]
    e = json.loads(run_cli(capsys, "event", *design, "--event", HUMP, "--speed", "8",
                           "--json")[1])
    m = e["designs"][0]["metrics"]
    for ax in ("front", "rear"):
        assert vals[f"event_compression_{ax}"]["design"] == pytest.approx(
            m[f"travel_{ax}"]["compression"], rel=1.2e-3)
    code, text, _ = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "8",
                            "--iterations", "5", "--restarts", "1", *argv)
    assert code == 0 and \
        "road events (1; the worst over them; each over its measurement period" in text
    assert re.search(r"^  event_compression_front\s+m\s", text, re.M)


BAD = [
    (["check", "--layout", "k | x"], "unknown element 'x' at position 4"),
    (["check", "--layout", "S4"], "is neither a preset (S0, S1, S2, S3, S3b)"),
    (["check", "--layout", "k c", "--front", "k=1", "--rear", "k=1"], "missing operator"),
    (["check", "--layout", "(" * 2000 + "k" + ")" * 2000, "--front", "k=1", "--rear", "k=1"],
     "nested deeper than 100 levels"),
    (["check", "--layout", "k | c"], "is not a preset, so --front and --rear must give values"),
    (["check", "--front", "q=3"], "value given for 'q' (--front) but network"),
    (["check", "--front", "b=-3"], "b (--front) must be a positive finite number, got -3.0"),
    (["check", "--front", "c=1e300"], "c (--front) = 1e+300 N s/m is outside the supported"),
    (["check", "--front", "b=1e308"], "outside the supported inerter range"),
    (["check", "--road", "Q"], "--road must be ISO 8608 grade(s) A-H, got 'Q'"),
    (["check", "--speed", "0"], "argument --speed: must be a positive finite number"),
    (["check", "--kt", "-1"], "argument --kt: must be a positive finite number"),
    (["check", "--n1", "1e308", "--json"], "--n1 must be below 0.05 cycle/m"),
    (["check", "--n1", "1e-30"], "n1 must lie between 0.0001 and 0.05 cycle/m"),
    (["check", "--speed", "1e-30"], "speed must lie between 0.01 and 1000 m/s"),
    (["check", "--front", "k=5,k=6"], "'k' is given more than once"),
    (["check", "--weights", "w1=1e308,w2=1e308"], "weight of body_acc must be at most"),
    (["sweep", "--speeds", "5:inf:5"], "--speeds: expected a finite number, got 'inf'"),
    (["psd", "--layout", "k - c", "--front", "k=1e4,c=1e3", "--rear", "k=1e4,c=1e3", "--out",
      "x.csv"], "no static stiffness path"),
    (["check", "--layout", "k - c", "--front", "k=1e4,c=1e3", "--rear", "k=1e4,c=1e3"],
     "no static stiffness path"),
    (["check", "--layout", "k1 | (b - k2)", "--front", "k1=1e4,b=300,k2=5e3", "--rear",
      "k1=1e4,b=300,k2=5e3"], "no damper in either strut"),
    (["check", "--speed", "fast"], "argument --speed: must be a number, got 'fast'"),
    (["check", "--speed", "10", "--speed", "20"], "--speed given more than once"),
    (["check", "--json", "--json"], "--json given more than once"),
    (["check", "--point", "9"], "point must lie on the body between the axles"),
    (["check", "--objective", "fast"], "objective: expected a name (eq24, comfort, quarter, full)"),
    (["check", "--objective", "speed=1"], "unknown output 'speed'"),
    (["check", "--vehicle", "/nonexistent.toml"],
     "vehicle file /nonexistent.toml: it does not exist"),
    (["check", "--vehicle", "/dev/zero"], "vehicle file /dev/zero: it is not a regular file"),
    (["nonsense"], "argument COMMAND: invalid choice"),
    (["optimize", "--weights", "w5=1"], "unknown output 'w5'"),
    (["optimize", "--bounds", "k=5"], "--bounds: expected name=lo:hi, got 'k=5'"),
    (["optimize", "--bounds", "q=1:2"], "bounds given for 'q'"),
    (["optimize", "--bounds", "k=20000:10000"], "must satisfy 0 < lo <= hi < inf"),
    (["optimize", "--travel", "maybe"], "argument --travel: invalid choice: 'maybe'"),
    (["optimize", "--particles", "0"], "argument --particles: must be a positive integer"),
    (["optimize", "--particles", "10000000"], "--particles must be at most 100000"),
    (["optimize", "--iterations", "1000000"], "would take about"),
    (["optimize", "--seed", "-1"], "argument --seed: must be a non-negative integer, got '-1'"),
    (["sweep", "--speeds", "5:1:1"], "--speeds '5:1:1': need start > 0"),
    (["sweep", "--speeds", "10,,20"], "--speeds: empty item"),
    (["sweep", "--roads", ",A"], "--roads: empty item"),
    (["sweep", "--roads", "A,Z"], "--roads must be ISO 8608 grade(s) A-H, got 'Z'"),
    (["sweep", "--csv", "/nonexistent/x.csv"], "the folder '/nonexistent' does not exist"),
    (["sweep", "--plot", "x.pdf"], "--plot must end in .png"),
    (["bode", "--out", "/tmp"], "must end in .png"),
    (["bode", "--outputs", "speed", "--out", "x.png"], "--outputs: unknown output 'speed'"),
    (["psd", "--out", "x.txt"], "--out must end in .png or .csv"),
]


@pytest.mark.parametrize("argv, message", BAD)
def test_bad_input_exits_2_with_one_line(capsys, argv, message):
    t = time.perf_counter()
    code, _, err = run_cli(capsys, *argv)
    assert time.perf_counter() - t < 5.0  # a refusal, not a long computation
    assert code == 2
    assert message in err, err
    assert err.count("\n") == 1 and err.startswith("halfcar: error: ")
    assert "Traceback" not in err


def test_no_runtime_warning_and_no_traceback_in_a_real_process():
    """The installed console script, as a user runs it, on inputs that used to overflow."""
    for argv in (["check", "--front", "c=1e9"], ["check", "--front", "b=1e7"]):
        p = subprocess.run([sys.executable, "-m", "lti.app.cli", *argv], capture_output=True,
                           text=True, timeout=60)
        assert "Warning" not in p.stderr and "Traceback" not in p.stderr, p.stderr
        assert p.returncode in (0, 2)


def test_unstable_baseline_is_named_as_the_baseline(capsys, tmp_path):
    """A car on which S0 itself has no RMS: the message blames the baseline, not the design."""
    from lti.fitness import baseline_rms

    with pytest.raises(ValueError, match="the baseline S0"):
        import lti.fitness as fit

        orig = fit.select_rms_batch
        try:
            fit.select_rms_batch = lambda *a, **k: np.full((1, 6), np.inf)
            baseline_rms(HalfCar(), Road.iso("A"), 10.0)
        finally:
            fit.select_rms_batch = orig


def test_full_disk_leaves_the_target_untouched(tmp_path):
    import errno

    from lti.app.cli.common import write_atomic

    target = tmp_path / "out.csv"
    target.write_text("old")

    def full(fh):
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError, match="cannot write it: No space left on device") as e:
        write_atomic(target, full)
    assert e.value.filename == str(target)
    assert target.read_text() == "old" and len(list(tmp_path.iterdir())) == 1


def _values(text: str) -> dict:
    return {k: float(v) for k, v in (kv.split("=") for kv in text.split(", "))}


@pytest.mark.faults  # a real fault: make test-faults (CI)
def test_ctrl_c_prints_the_best_design_so_far_and_exits_130():
    """A real SIGINT to a running ``optimize`` (issue 23, item 11): the best design found so
    far on stdout, marked as not an optimum, one line on stderr, status 130.  The printed
    design re-checks: its J (``check``, to the 6 digits printed) is the J printed."""
    import select
    import signal

    p = subprocess.Popen([sys.executable, "-m", "lti.app.cli", "optimize", "--layout", "S3b",
                          "--iterations", "100000", "--force"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    if not select.select([p.stderr], [], [], 60)[0]:  # never a hang: 60 s for the estimate
        p.kill()
        p.communicate()
        pytest.fail("no estimate line on stderr within 60 s")
    first = p.stderr.readline()  # the estimate: the runs have begun
    assert first.startswith("optimize: 2 to 4 runs (until two agree within 0.1 %) of 40 "
                            "particles x 100000 iterations: about "), first
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 130
    assert err == ("halfcar: interrupted in run 1 of at most 4 (0 finished): the best design "
                   "found so far is printed above (not an optimum)\n")
    assert out.startswith("interrupted in run 1 of at most 4 (0 finished): the best design "
                          "found so far (not an optimum)\n")
    front = _values(re.search(r"^front (.*)$", out, re.M).group(1))
    rear = _values(re.search(r"^rear  (.*)$", out, re.M).group(1))
    J = float(re.search(r"^J \(normalised so S0 = 1\): (\S+)$", out, re.M).group(1))
    r = json.loads(subprocess.run(
        [sys.executable, "-m", "lti.app.cli", "check", "--layout", "S3b", "--front",
         ",".join(f"{k}={v!r}" for k, v in front.items()), "--rear",
         ",".join(f"{k}={v!r}" for k, v in rear.items()), "--json"],
        capture_output=True, text=True, timeout=60).stdout)
    assert r["J"] == pytest.approx(J, abs=6e-5) and J < 1.0
    assert all(c["met"] for c in r["constraints"])


def _interrupt_after(monkeypatch, calls: int):
    """Make the design problem's batch evaluation raise KeyboardInterrupt at its
    ``calls``-th call of the PSO, as a Ctrl-C would (the estimate is not measured)."""
    import lti.swarm
    from lti.budget import Estimate
    from lti.problem import DesignProblem

    monkeypatch.setattr(lti.swarm, "estimate_tuning",
                        lambda *a, **kw: Estimate("this optimization", 1.0))
    count, evaluate = [0], DesignProblem.evaluate

    def interrupted(self, X, **kw):
        count[0] += 1
        if count[0] == calls:
            raise KeyboardInterrupt
        return evaluate(self, X, **kw)

    monkeypatch.setattr(DesignProblem, "evaluate", interrupted)


def test_an_interrupt_keeps_the_best_feasible_design_in_json(capsys, monkeypatch):
    """The interrupt in the middle of the second run: the JSON of the best design so far,
    with ``interrupted`` and the warning; the design meets the constraint it was tuned
    under (checked by hand: S1's spring alone carries the car, sag = strut load / k)."""
    _interrupt_after(monkeypatch, 60)  # run 1 makes 1 + 30 evaluations of the swarm
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "10",
                             "--iterations", "30", "--sag-max", "0.25", "--json")
    assert code == 130 and err.endswith("halfcar: interrupted in run 2 of at most 4 (1 "
                                        "finished): the best design found so far is printed "
                                        "above (not an optimum)\n")
    d = json.loads(out)
    assert d["interrupted"] == "interrupted in run 2 of at most 4 (1 finished)"
    assert d["confirmed"] is False and len(d["restarts"]) == 1
    assert d["J"] <= d["restarts"][0] * (1 + 1e-12)  # re-evaluated: to the last bits
    assert d["warnings"] == ["interrupted in run 2 of at most 4 (1 finished): the best "
                             "design found so far, not an optimum"]
    for i, ax in enumerate(("front", "rear")):
        assert HalfCar().strut_loads[i] / d[ax]["k"] <= 0.25 * (1 + 1e-12)


def test_an_interrupt_before_any_design_says_so(capsys, monkeypatch):
    _interrupt_after(monkeypatch, 1)  # the first swarm
    code, out, err = run_cli(capsys, "optimize", "--layout", "S1", "--particles", "10",
                             "--iterations", "30")
    assert code == 130 and out == ""
    assert err.splitlines()[-1] == ("halfcar: interrupted in run 1 of at most 4 (0 "
                                    "finished), before any design met the constraints")


def test_simulate_json_and_files(capsys, tmp_path):
    csv = tmp_path / "run.csv"
    code, out, _ = run_cli(capsys, "simulate", "--layout", "S1", "--duration", "20", "--seed", "2",
                       "--out", str(csv), "--json")
    assert code == 0
    d = json.loads(out)
    assert {"rms", "ci95", "dt", "inputs"} <= set(d) and set(d["rms"]) == KEYS6
    assert d["inputs"]["dt"] == d["dt"] and 0 < d["dt"] <= 2e-3
    lines = csv.read_text().splitlines()
    body = [ln for ln in lines if not ln.startswith("#")]
    assert body[0].startswith("t,body_acc") and body[1].startswith("s,m/s^2")
    data = np.loadtxt(body[2:], delimiter=",")
    assert data.shape[1] == 9
    # the file holds the time histories the RMS came from (every 5th sample of them)
    assert np.sqrt((data[:, 1] ** 2).mean()) == pytest.approx(d["rms"]["body_acc"], rel=0.05)
    npz = tmp_path / "run.npz"
    code, text, _ = run_cli(capsys, "simulate", "--layout", "S2", "--duration", "10", "--fluid",
                        "c1=0,c2=0,f0=0", "--out", str(npz))
    assert code == 0 and "c1=0 N s^2/m^2, c2=0 N s/m, f0=0 N" in text
    assert set(np.load(npz).files) >= {"t", "body_acc", "road_front"}


@pytest.mark.slow  # a simulation, 1.4 s; test-slow (CI) runs it
def test_simulate_ideal_fluid_is_the_linear_model(capsys):
    """--fluid c1=0,c2=0,f0=0 agrees with the exact RMS within its own CI, also independent."""
    for extra, ind in (([], False), (["--independent", "--speed", "30"], True)):
        code, out, _ = run_cli(capsys, "simulate", "--layout", "S1", "--duration", "300",
                           "--fluid", "c1=0,c2=0,f0=0", "--json", *extra)
        d = json.loads(out)
        exact = rms(HalfCar(), Suspension("S1"), Road.iso("A"), 30.0 if ind else 10.0,
                    independent=ind)
        for k in ("body_acc", "pitch_acc", "tire_load_front", "tire_load_rear"):
            assert abs(d["rms"][k] - exact[k]) < 2.0 * d["ci95"][k], (k, ind)


def test_simulate_fluid_keeps_derived_values(capsys):
    from nonlinear.fluid_inerter import FluidInerter

    _, out, _ = run_cli(capsys, "simulate", "--layout", "S1", "--duration", "5", "--fluid",
                    "f0=50", "--json")
    fl = json.loads(out)["inputs"]["fluid"]["front.b"]
    ref = FluidInerter.for_inertance(800.0)  # eqs 14, 21 with S1's front b = 800 kg
    assert fl["f0"] == 50 and fl["c1"] == pytest.approx(ref.c1) and fl["c2"] == pytest.approx(
        ref.c2)


SIM_BAD = [
    (["simulate", "--fluid", "q=1"], "--fluid: unknown name 'q'; use c1, c2 and f0"),
    (["simulate", "--fluid", "c1=-1"], "c1 must be a non-negative finite number, got -1.0"),
    (["simulate", "--layout", "S0", "--fluid", "c1=1"], "has no inerter"),
    (["simulate", "--out", "x.txt"], "--out must end in .csv or .npz, got 'x.txt'"),
    (["simulate", "--out", "/nonexistent/run.csv"], "does not exist"),
    (["simulate", "--dt", "0.003"], "dt"),
    (["simulate", "--dt", "0.28"], "dt"),
    (["simulate", "--duration", "-5"], "argument --duration: must be a positive finite number"),
    (["simulate", "--duration", "1e7"], "steps"),
    (["simulate", "--speed", "1e9"], ""),
    (["simulate", "--dt", "1e-6"], ""),
    (["simulate", "--layout", "k1 | k2", "--front", "k1=1e4,k2=1e4", "--rear", "k1=1e4,k2=1e4"],
     "no damper"),
    (["simulate", "--layout", "k | b", "--front", "k=1e4,b=100", "--rear", "k=1e4,b=100",
      "--fluid", "c1=0,c2=0,f0=0"], "undamped"),
]


@pytest.mark.parametrize("argv, message", SIM_BAD)
def test_simulate_bad_input(capsys, argv, message):
    t = time.perf_counter()
    code, _, err = run_cli(capsys, *argv)
    assert time.perf_counter() - t < 10.0
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert err.startswith("halfcar: error: ")


def test_default_step_divides_delay():
    from lti.app.cli.cmd_simulate import default_step

    for u in (10.0, 13.0, 20.0, 33.3):
        tau = 2.8 / u
        h = default_step(tau)
        assert h <= 2e-3 and abs(round(tau / h) * h - tau) < 1e-12


@pytest.mark.slow  # a simulation, 1 s; test-slow (CI) runs it
def test_simulate_reports_the_iso2631_shock_measures(capsys):
    """simulate's Wk-weighted a_w (every step, weighted after the run) against the exact
    H2 value of check for the linear S0 (a second, independent path: Lyapunov on the model
    with the filter appended), within the Monte Carlo scatter of the run."""
    code = main(["simulate", "--layout", "S0", "--duration", "200", "--json"])
    sim = json.loads(capsys.readouterr().out)
    assert code == 0
    m = sim["iso2631"]
    code = main(["check", "--layout", "S0", "--json"])
    exact = json.loads(capsys.readouterr().out)["body_acc_wk"]
    rel_ci = sim["ci95"]["body_acc"] / sim["rms"]["body_acc"]
    assert m["rms"] == pytest.approx(exact, rel=2 * rel_ci)
    assert 3 < m["crest_factor"] < 6  # a Gaussian record of ~10^5 samples: about 4-5
    assert m["vdv"] == pytest.approx(m["rms"] * m["duration"] ** 0.25 * m["vdv_ratio"])
    main(["simulate", "--layout", "S0", "--duration", "60"])
    out = capsys.readouterr().out
    assert "ISO 2631-1, Wk-weighted body acceleration at the CG" in out
    assert "crest factor" in out and "VDV" in out


# -- what a new user tripped over (issue 20, item 4) -------------------------------------

@pytest.mark.parametrize("argv, hint", [
    (["check", "--vehicel", "x.toml"], "unrecognized arguments: --vehicel x.toml (did you "
                                       "mean --vehicle?)"),
    (["chek"], "invalid choice: 'chek' (choose from"),
    (["chek"], "(did you mean check?)"),
    (["check", "--travel", "penalti"], "(did you mean penalty?)"),
    (["optimize", "--particels", "9"], "(did you mean --particles?)"),
])
def test_misspelt_words_get_a_suggestion(capsys, argv, hint):
    code, _, err = run_cli(capsys, *argv)
    assert code == 2 and hint in err and err.count("\n") == 1, err


def test_no_suggestion_for_nonsense(capsys):
    code, _, err = run_cli(capsys, "check", "--zzzzzz", "1")
    assert code == 2 and "did you mean" not in err


def test_a_missing_vehicle_file_says_so(capsys, tmp_path):
    code, _, err = run_cli(capsys, "check", "--vehicle", str(tmp_path / "nope.toml"))
    assert code == 2 and "nope.toml: it does not exist" in err
    code, _, err = run_cli(capsys, "check", "--vehicle", str(tmp_path))
    assert code == 2 and "it is not a regular file" in err


def test_text_output_names_the_vehicle(capsys, tmp_path):
    f = tmp_path / "heavy.toml"
    f.write_text("[vehicle]\nbody_mass = 850.0\na = 1.2\n")
    for cmd in (["check"], ["sweep", "--speeds", "10"], ["event", "--event",
                                                          "bump:height=0.02,length=0.5"]):
        code, out, err = run_cli(capsys, *cmd, "--layout", "S1", "--vehicle", str(f))
        assert code == 0, err
        assert f"vehicle {f}: body_mass 850 kg, a 1.2 m (the rest as Table 2)" in out, cmd
    code, out, _ = run_cli(capsys, "check", "--layout", "S1")
    assert "vehicle Table 2 car (tyres 200 kN/m" in out
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--kt", "180kN/m")
    assert "front_tire_stiffness 180000 N/m, rear_tire_stiffness 180000 N/m" in out


def test_help_shows_no_empty_defaults(capsys):
    for cmd in ("check", "optimize", "simulate", "catalogue", "pareto", "event"):
        code, out, _ = run_cli(capsys, cmd, "--help")
        assert code == 0 and "(default: None)" not in out and "(default: False)" not in out
        assert "--vehicle" in out


@pytest.mark.slow  # fluid linearisations, 1 s; test-slow (CI) runs it
def test_fluid_columns_and_devices_are_explained(capsys):
    code, out, _ = run_cli(capsys, "check", "--layout", "S1", "--fluid", "geometry")
    assert code == 0
    assert "fluid inerters (geometry: eqs 14 and 21 from each inerter's b, f0 = 30 N)" in out
    assert "friction: the seal friction's share of c_eq; f0/sigma_F:" in out
    code, out, _ = run_cli(capsys, "simulate", "--layout", "S1", "--duration", "12")
    assert "fluid inerters: geometry: eqs 14 and 21" in out and "(the default" in out


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_figures_state_their_context(capsys, tmp_path, monkeypatch):
    """Every figure names the design, the vehicle and (where it matters) the road, speed and
    point, with one unit notation (m/s², not m/s^2)."""
    from lti.app.reports import plotting

    figs = []
    real_close = plotting.plt.close
    monkeypatch.setattr(plotting.plt, "close", lambda fig=None: (figs.append(fig),
                                                                  real_close(fig)))

    def texts(fig):
        out = [fig._suptitle.get_text() if fig._suptitle else ""]
        for ax in fig.axes:
            out += [ax.get_title(), ax.get_xlabel(), ax.get_ylabel()]
            for a in ax.child_axes:  # the secondary (absolute) axes too
                out += [a.xaxis.get_label().get_text(), a.yaxis.get_label().get_text()]
        return " | ".join(out)

    runs = {
        "sweep": ["sweep", "--layout", "S1", "--speeds", "10,20", "--point", "0.5",
                  "--plot", str(tmp_path / "s.png")],
        "psd": ["psd", "--layout", "S1", "--road", "B", "--speed", "15", "--out",
                str(tmp_path / "p.png")],
        "bode": ["bode", "--layout", "S1", "--out", str(tmp_path / "b.png")],
        "pareto": ["pareto", "--layout", "S1", "--objectives", "body_acc,tire_load_max",
                   "--points", "3", "--particles", "8", "--iterations", "5", "--plot",
                   str(tmp_path / "f.png")],
    }
    for name, argv in runs.items():
        figs.clear()
        code, _, err = run_cli(capsys, *argv)
        assert code == 0, err
        t = texts(figs[-1])
        assert "vehicle Table 2 car" in t, name
        assert "^2" not in t, (name, t)
        if name in ("sweep", "psd", "bode"):
            assert "front k=1e+04, b=800, c=1759" in t, name
        if name == "sweep":
            assert "point_acc_wk at 0.5 m ahead of the CG" in t and "m/s²" in t
        if name == "psd":
            assert "road grade B at 15 m/s" in t
            # one notation for a PSD per Hz: m²/Hz, (m/s²)²/Hz, never ((m)²/Hz)
            assert "PSD (m²/Hz)" in t and "PSD ((m/s²)²/Hz)" in t and "PSD (N²/Hz)" in t
            assert "((m)" not in t and "((N)" not in t
        if name == "pareto":
            assert "body_acc (m/s²)" in t and "tire_load_max (N)" in t  # absolute axes
            assert "body_acc / S0 (Table 3)" in t
            # the axes are RMS values, and say so
            assert "RMS body_acc / S0 (Table 3)" in t and "RMS tire_load_max / S0" in t
            assert "RMS body_acc (m/s²)" in t and "RMS tire_load_max (N)" in t


# -- issue 23, items 13-16: units, neighbours' options, what a new user tripped over, reprs --

def test_sweep_speeds_take_units_and_are_echoed_in_them(capsys):
    """``--speeds`` takes the units ``--speed`` takes (1 km/h = 1/3.6 m/s by definition):
    the same rows as the speeds in m/s, the table in km/h."""
    code, out, err = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A", "--speeds",
                             "30km/h:120km/h:10km/h", "--json")
    assert code == 0, err
    rows = json.loads(out)["rows"]
    assert [r["speed"] for r in rows] == pytest.approx([k * 10 / 3.6 for k in range(3, 13)],
                                                       rel=1e-14)
    lay = LAYOUTS["S1"]
    ref = rms(HalfCar(), Suspension.of(lay.front, lay.rear), "A", 90 / 3.6)
    assert rows[6]["body_acc"] == pytest.approx(ref["body_acc"], rel=1e-12)
    code, out, err = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A", "--speeds",
                             "30km/h,50km/h")
    assert code == 0, err
    assert "speed (km/h)" in out
    speeds = [float(m) for m in re.findall(r"^\s+A\s+(\S+)", out, re.M)]
    assert speeds == [30.0, 50.0]
    code, out, _ = run_cli(capsys, "sweep", "--layout", "S1", "--roads", "A", "--speeds",
                           "10,20")
    assert "speed (m/s)" in out and "km/h" not in out


def test_profile_cases_are_echoed_in_the_unit_they_were_given_in(capsys):
    code, out, err = run_cli(capsys, "check", "--layout", "S1", "--profile",
                             "B@50km/h,A@90 KM/H:2,C@12.5")
    assert code == 0, err
    assert "B@50km/h" in out and "A@90km/h" in out and "C@12.5" in out
    assert "13.8889" not in out and "B@13.9" not in out
    code, out, err = run_cli(capsys, "check", "--layout", "S1", "--profile",
                             "B@50km/h,C@12.5", "--json")
    d = json.loads(out)
    assert d["conditions"][0]["condition"] == "B@50km/h"
    assert d["conditions"][0]["speed"] == pytest.approx(50 / 3.6, rel=1e-15)
    assert d["inputs"]["profile"]["conditions"][0]["speed"] == pytest.approx(50 / 3.6)


def _figure_catcher(monkeypatch):
    """The figures ``bode`` and ``psd`` would save, kept unrendered (drawing is the slow
    part, and what is drawn is in the figure's objects)."""
    from lti.app.cli import cmd_plots

    figs = []
    monkeypatch.setattr(cmd_plots, "_save", lambda fig, path: figs.append(fig))
    return figs


def test_bode_overlays_several_layouts(capsys, tmp_path, monkeypatch):
    """``bode --layout S0,S3b`` draws both on shared axes; each curve is the first-principles
    response (conftest: the hand-written dynamic stiffness with sympy admittances)."""
    figs = _figure_catcher(monkeypatch)
    code, _, err = run_cli(capsys, "bode", "--layout", "S0,s3b", "--out",
                           str(tmp_path / "b.png"))
    assert code == 0, err
    ax = figs[-1].axes[0]  # |H| to body_acc
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    assert set(lines) == {"S0: k | c, front road input", "S0: k | c, rear road input",
                          "S3b: k1 | (b - (k2 | c)), front road input",
                          "S3b: k1 | (b - (k2 | c)), rear road input"}
    assert "S0, S3b" in figs[-1]._suptitle.get_text()
    for name in ("S0", "S3b"):
        lay = LAYOUTS[name]
        for j, wheel in enumerate(("front", "rear")):
            ln = lines[f"{name}: {lay.network.expression}, {wheel} road input"]
            f = np.asarray(ln.get_xdata())
            H = dynamic_stiffness_response(HalfCar(), lay.front, lay.rear, 2 * np.pi * f)
            assert np.asarray(ln.get_ydata()) == pytest.approx(
                20 * np.log10(np.abs(H[:, 0, j])), abs=1e-9)


@pytest.mark.slow  # seconds: make test-slow (CI)
def test_psd_overlays_several_layouts(capsys, tmp_path, monkeypatch):
    """``psd --layout S0,S3b``: one CSV block per layout, each the one-sided PSD per Hz
    4 pi |H_f + H_r e^{-j w tau}|^2 S(w) of the first-principles response and eq (22)'s
    road written out in conftest; the figure overlays both."""
    from conftest import road_psd_two_sided

    out = tmp_path / "p.csv"
    code, _, err = run_cli(capsys, "psd", "--layout", "S0,S3b", "--road", "B", "--speed",
                           "15", "--out", str(out))
    assert code == 0, err
    rows = [ln.split(",") for ln in out.read_text().splitlines() if not ln.startswith("#")]
    assert rows[0][:3] == ["layout", "frequency", "body_acc"]
    assert rows[1][:5] == ["-", "Hz", "(m/s^2)^2/Hz", "(rad/s^2)^2/Hz", "m^2/Hz"]
    v = HalfCar()
    for name in ("S0", "S3b"):
        block = np.array([[float(x) for x in r[1:]] for r in rows[2:] if r[0] == name])
        f, w = block[:, 0], 2 * np.pi * block[:, 0]
        lay = LAYOUTS[name]
        H = dynamic_stiffness_response(v, lay.front, lay.rear, w)
        tau = v.wheelbase / 15.0
        for k in (0, 2, 5):  # body_acc, travel_front, tire_load_rear
            ref = 4 * np.pi * np.abs(H[:, k, 0] + H[:, k, 1] * np.exp(-1j * w * tau)) ** 2 \
                * road_psd_two_sided(Road.iso("B"), w, 15.0)
            # 8 printed digits; near the wheelbase notches |H_f + H_r e^{-jw tau}| cancels
            assert block[:, 1 + k] == pytest.approx(ref, rel=1e-6, abs=1e-7 * ref.max()), \
                (name, k)
        assert f[0] == pytest.approx(0.1)
    figs = _figure_catcher(monkeypatch)
    code, _, err = run_cli(capsys, "psd", "--layout", "S0,S3b", "--out",
                           str(tmp_path / "p.png"))
    assert code == 0, err
    labels = [ln.get_label() for ln in figs[-1].axes[0].get_lines()]
    assert labels == ["S0: k | c", "S0 body_acc_wk", "S3b: k1 | (b - (k2 | c))",
                      "S3b body_acc_wk"]
    code, _, err = run_cli(capsys, "psd", "--layout", "S0,k | c", "--out",
                           str(tmp_path / "q.png"))
    assert code == 2 and "is not a preset, so --front and --rear must give values" in err


def test_a_limit_error_lists_every_output(capsys):
    from lti import outputs

    code, _, err = run_cli(capsys, "check", "--limit", "speed>=1")
    assert code == 2 and err.count("\n") == 1
    assert "left out" not in err
    assert all(n in err for n in outputs.names())


def test_help_quotes_the_limit_option(capsys):
    code, out, _ = run_cli(capsys, "optimize", "--help")
    assert code == 0
    assert "--limit 'body_acc>=0.2'" in " ".join(out.split())
    assert "[--limit 'OUTPUT<=VALUE']" in " ".join(out.split())


def test_every_command_has_a_description(capsys):
    from lti.app.cli import build_parser

    sub = build_parser()._subparsers._group_actions[0].choices
    for name, p in sub.items():
        assert p.description, name
    code, out, _ = run_cli(capsys, "vehicle", "--help")
    assert code == 0
    text = " ".join(out.split())
    assert "Print the default vehicle file" in text and "--vehicle car.toml" in text


def test_the_vehicle_line_says_no_rest_when_every_value_is_given(capsys, tmp_path):
    f = tmp_path / "other.toml"
    f.write_text("[vehicle]\nbody_mass = 850.0\npitch_inertia = 1400.0\n"
                 "front_unsprung_mass = 42.0\nrear_unsprung_mass = 47.0\na = 1.2\nb = 1.6\n"
                 "front_tire_stiffness = 210000.0\nrear_tire_stiffness = 220000.0\n")
    code, out, err = run_cli(capsys, "check", "--layout", "S1", "--vehicle", str(f))
    assert code == 0, err
    line = next(ln for ln in out.splitlines() if ln.startswith("vehicle "))
    assert line.endswith("front_tire_stiffness 210000 N/m, rear_tire_stiffness 220000 N/m")
    assert "the rest" not in line


def test_catalogue_progress_lines_show_elapsed_time_and_eta(capsys):
    from lti.app.cli.cmd_catalogue import Clock, duration_text

    t = iter([0.0, 10.0, 20.0, 40.0])
    c = Clock(now=lambda: next(t))
    c.start()
    assert c.lap(1, 4) == "elapsed 10 s, ETA 30 s"  # 10 s a row, 3 rows left
    assert c.lap(2, 4) == "elapsed 20 s, ETA 20 s"
    assert c.lap(4, 4) == "elapsed 40 s"
    t = iter([0.0, 12.0])
    c = Clock(now=lambda: next(t))  # 5 rows resumed: this run's rate is 12 s a row
    c.start()
    assert c.lap(6, 8) == "elapsed 12 s, ETA 24 s"
    assert [duration_text(x) for x in (0.04, 42.4, 185, 3725)] == \
        ["0.0 s", "42 s", "3 min 05 s", "1 h 02 min"]
    code, _, err = run_cli(capsys, "catalogue", "--springs", "1", "--dampers", "1",
                           "--inerters", "0", "--max-elements", "2", "--particles", "6",
                           "--iterations", "3", "--restarts", "1", "--workers", "1")
    assert code == 0, err
    lines = [ln for ln in err.splitlines() if ln.startswith("  [")]
    assert lines and all(re.search(r"\(elapsed [0-9.]+ s(, ETA [0-9.]+ s)?\)$", ln)
                         for ln in lines), lines
    assert "ETA" not in lines[-1]


def _profile_csv(path, rows):
    path.write_text("distance,height\n"
                    + "".join(f"{float(d)!r},{float(h)!r}\n" for d, h in rows))
    return str(path)


def test_a_measured_profile_is_named_not_printed(capsys, tmp_path):
    """Too many steps: the refusal names the file, its rows and span, not its arrays."""
    f = _profile_csv(tmp_path / "long.csv", [(0.1 * i, 0.01 * np.sin(0.3 * i))
                                             for i in range(10001)])
    code, _, err = run_cli(capsys, "event", "--event", f"profile:{f}", "--speed", "0.1")
    assert code == 2 and err.count("\n") == 1
    assert f"measured profile {f!r} (10001 rows over 1000 m)" in err
    assert "array(" not in err and "MAX_STEPS" in err


@pytest.mark.parametrize("rows, message", [
    ([(0.0, 0.0), (1e300, 0.0)], "may span at most MAX_LENGTH = 1000 m, got 1e+300 m"),
    ([(0.0, 0.0), (1.0, 0.6)], "of the first row's, got 0.6 m"),
])
def test_numbers_in_messages_are_plain(capsys, tmp_path, rows, message):
    f = _profile_csv(tmp_path / "p.csv", rows)
    code, _, err = run_cli(capsys, "event", "--event", f"profile:{f}")
    assert code == 2 and message in err and "np." not in err


def test_a_missing_event_file_does_not_exist(capsys, tmp_path):
    code, _, err = run_cli(capsys, "check", "--event", f"profile:{tmp_path / 'nope.csv'}")
    assert code == 2 and err.endswith("nope.csv: it does not exist\n"), err
    code, _, err = run_cli(capsys, "event", "--event", f"profile:{tmp_path}")
    assert code == 2 and "not a regular file" in err


def test_error_lines_are_plain_and_cut_only_in_echoed_values():
    from lti.app.cli.parser import MAX_WORD, error_line

    assert error_line("x must be positive, got np.float64(-1e+300) and np.int64(3)") == \
        "x must be positive, got -1e+300 and 3"
    words = ", ".join(f"output_{i}" for i in range(200))  # our own text: never cut
    assert error_line(f"unknown 'q': outputs are {words}") == f"unknown 'q': outputs are {words}"
    cut = error_line("value 'k" + "x" * 100_000 + "' is unknown")
    assert "characters left out" in cut and len(cut) < MAX_WORD + 80
    assert cut.endswith("' is unknown")


def test_an_event_speed_beyond_the_supported_range_is_refused(capsys):
    code, _, err = run_cli(capsys, "event", "--event", "bump:height=0.05,length=0.5",
                           "--speed", "1e300")
    assert code == 2 and "speed must lie between 0.01 and 1000 m/s, got '1e300'" in err


# -- audit of issue 23: findings 8 and 9 -----------------------------------------------------
def test_error_line_never_cuts_a_number_in_half():
    """audit 9: long runs of letters are cut in their middle, numbers never; the last guard
    (MAX_MESSAGE) drops a number whole rather than halve it."""
    from lti.app.cli.parser import MAX_MESSAGE, error_line

    digits = "5" + "0" * 299 + "784"
    assert error_line(f"needs {digits} steps") == f"needs {digits} steps"
    line = error_line("x" * 300 + digits)
    assert line.endswith(digits) and "characters left out" in line
    long = " ".join(["ab 12345678"] * 1000)  # beyond MAX_MESSAGE, blanks in it
    cut = error_line(long)
    assert len(cut) < MAX_MESSAGE + 80
    head, _, tail = cut.partition(" [... ")
    tail = tail.partition(" ...] ")[2]
    assert head.split()[-1] in ("ab", "12345678") and tail.split()[0] in ("ab", "12345678")


@pytest.mark.parametrize("argv, shown", [
    # 1e300 s / dt 0.002 s = 5e302 steps (+ 20 s / 0.002 s of burn-in)
    (["simulate", "--duration", "1e300"], "would need 5.0e+302 steps per run (dt = 0.002 s"),
    # 1e308 s / 1e-6 s overflows a float: counted exactly
    (["simulate", "--duration", "1e308", "--dt", "1e-6"], "needs 1.0e+314 steps of dt = 1e-06"),
    (["simulate", "--duration", "1e308"], "needs 5.0e+310 steps of dt = 0.002 s"),
    (["simulate", "--duration", "1e12"], "would need 5.0e+14 steps per run"),
])
def test_step_limit_refusals_show_huge_counts_readably(capsys, argv, shown):
    code, _, err = run_cli(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and shown in err, err
    assert "left out" not in err and len(err) < 300
    assert "MAX_STEPS" in err or "more than the limit of 1e+07 steps per run" in err


@pytest.mark.parametrize("argv, options", [
    (["event", "--event", "bump:height=0.05,length=0.5", "--duration", "1e300"],
     "raise --speed, shorten --duration or the event (--event)"),
    (["check", "--event", "bump:height=0.05,length=900", "--event-speed", "0.01"],
     "raise --event-speed (default: --speed) or shorten the event (--event)"),
])
def test_the_event_step_limit_names_the_options(capsys, argv, options):
    """audit 8: the MAX_STEPS refusal of an event run names the command's options."""
    code, _, err = run_cli(capsys, *argv)
    assert code == 2 and err.count("\n") == 1, err
    assert "at most MAX_STEPS = 2000000" in err and err.rstrip().endswith(options), err
    assert "left out" not in err


@pytest.mark.parametrize("argv, start", [
    (["optimize", "--objective", "bounce_frequency=1"],
     "--objective: bounce_frequency is a modal output"),
    (["sweep", "--speeds", "5000"], "--speeds: a speed must lie between 0.01 and 1000 m/s, "
                                    "got '5000'"),
    (["sweep", "--speeds", "30km/h:120:10"], "--speeds '30km/h:120:10': give start, stop and "
                                             "step in one unit"),
])
def test_refusals_name_the_option(capsys, argv, start):
    """audit 8 and 10: one line that starts with the option."""
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == "" and err.startswith(f"halfcar: error: {start}"), err
