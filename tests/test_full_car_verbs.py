"""The full car in the verbs (issue 27): the batched two-track RMS, evaluate's outputs and
comfort at the seat position, the coherence in the scenario, the CLI, hostile inputs.

Every number against an independent computation: scipy's Bartels-Stewart solve of the
augmented system (:func:`lti.tracks.track_rms`, its own augmentation), the half car's
evaluation (another model and solve), the exact scaling of each part's power with a
constant coherence, and ISO 2631-1's sum written out.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from conftest import run_cli

import lti
from lti.coherence import Coherence
from lti.errors import InputError
from lti.full_car import FullCar
from lti.model import build_model
from lti.scenario import Scenario
from lti.suspension import as_suspension
from lti.tracks import track_rms, track_variances, track_width
from lti.vehicle import HalfCar

COMMON = dict(a=1.25, b=1.55, front_unsprung_mass=38.0, rear_unsprung_mass=47.0,
              front_motion_ratio=0.8, rear_motion_ratio=0.9)
FULL = FullCar(body_mass=1400.0, pitch_inertia=2300.0, roll_inertia=600.0,
               front_anti_roll_stiffness=2e4, rear_anti_roll_stiffness=5e3,
               seat_x=0.3, seat_y=0.4, **COMMON)
HALF = HalfCar(body_mass=700.0, pitch_inertia=1150.0, **COMMON)
COHERENCES = [Coherence("identical"), Coherence("independent"), Coherence("isotropic"),
              Coherence("constant", 0.4), Coherence("constant", -0.5),
              Coherence("constant", -1.0)]


def _batched(car, design, road, speed, coh, independent=False):
    s = as_suspension(design)
    m = build_model(car, s.front.network, s.front.vector, s.rear.network, s.rear.vector)
    rd = lti.Road.iso(road)
    v = track_variances(m.A, m.E, m.C, m.D, [rd], [speed], [car.input_delay(rd, speed)],
                        coh, track_width(car), independent=independent)
    return dict(zip(car.outputs, np.sqrt(v[0, 0])))


@pytest.mark.parametrize("coh", COHERENCES, ids=str)
@pytest.mark.parametrize("independent", [False, True])
def test_the_batched_solve_against_scipys(coh, independent):
    """lti.tracks.track_variances (the eigen-solver of lti.norm, each part's coherence filter
    written into the car) against track_rms (the augmented system of augment_tracks solved
    by scipy's Bartels-Stewart and expm): every output to 1e-8 of the output's scale
    (measured 3e-10); roll vanishes on identical tracks in both."""
    got = _batched(FULL, "S3b", "B", 18.0, coh, independent)
    ref = track_rms(FULL, "S3b", "B", 18.0, coh, independent)
    kind = {n: "acc" if n.endswith("_acc") else n.split("_")[0] for n in ref}
    scale = {n: max(ref[m] for m in ref if kind[m] == kind[n]) for n in ref}
    for n in ref:
        assert abs(got[n] - ref[n]) <= 1e-8 * scale[n], n


def _full(coherence, **kw):
    return lti.evaluate("S3b", Scenario("B", 18.0, vehicle=FULL, coherence=coherence), **kw)


def _half(point=None):
    return lti.evaluate("S3b", Scenario("B", 18.0, vehicle=HALF, point=point))


def test_identical_tracks_evaluate_as_the_half_car():
    """evaluate on a full car with gamma = 1 equals evaluate on the half car with half the
    body (another model, realisation and solve): heave, pitch, every corner's travel and tyre
    load, the weighted body and pitch accelerations (1e-9); the seat position's Wk-weighted
    acceleration equals the half car's point_acc_wk at seat_x (roll is zero); roll is zero."""
    f = _full("identical").case.values
    h = _half(point=FULL.seat_x).case.values
    pairs = {"body_acc": "body_acc", "pitch_acc": "pitch_acc", "travel_fl": "travel_front",
             "travel_rr": "travel_rear", "tire_load_fr": "tire_load_front",
             "tire_load_rl": "tire_load_rear", "body_acc_wk": "body_acc_wk",
             "pitch_acc_we": "pitch_acc_we", "seat_point_acc_wk": "point_acc_wk",
             "tire_load_ratio_fl": "tire_load_ratio_front"}
    for a, b in pairs.items():
        assert f[a] == pytest.approx(h[b], rel=1e-9), a
    assert f["roll_acc"] <= 1e-7 * f["pitch_acc"] and f["roll_acc_we"] <= 1e-7


def test_independent_tracks_halve_heave_and_pitch_power():
    """gamma = 0: the symmetric part carries half the road's power, so heave, pitch and their
    weighted values are the half car's over sqrt 2 (1e-9)."""
    f, h = _full("independent").case.values, _half().case.values
    for n in ("body_acc", "pitch_acc", "body_acc_wk", "pitch_acc_we"):
        assert f[n] == pytest.approx(h[n] / math.sqrt(2), rel=1e-9), n


@pytest.mark.parametrize("gamma", [-0.6, 0.25, 0.9])
def test_a_constant_coherence_splits_the_power_exactly(gamma):
    """A constant gamma: the symmetric part has (1 + gamma)/2 of the road's spectrum and the
    antisymmetric one (1 - gamma)/2, so heave's variance is (1 + gamma) times its value on
    independent tracks and roll's (1 - gamma) times (exact, 1e-9); a corner's travel
    variance is the sum of both parts' weighted by the same factors."""
    f = _full(str(gamma)).case.values
    ind = _full("independent").case.values
    same = _full("identical").case.values  # 2 x the symmetric part's power
    for n in ("body_acc", "pitch_acc", "body_acc_wk"):
        assert f[n] ** 2 == pytest.approx((1 + gamma) * ind[n] ** 2, rel=1e-9), n
    for n in ("roll_acc", "roll_acc_we"):
        assert f[n] ** 2 == pytest.approx((1 - gamma) * ind[n] ** 2, rel=1e-9), n
    for n in ("travel_fl", "tire_load_rr"):
        anti = ind[n] ** 2 - same[n] ** 2 / 2  # the antisymmetric part's, at gamma = 0
        want = (1 + gamma) / 2 * same[n] ** 2 + (1 - gamma) * anti
        assert f[n] ** 2 == pytest.approx(want, rel=1e-9), n


def test_the_isotropic_default_lies_between_the_limits():
    """The default coherence is the isotropic road's: it rolls the car less than independent
    tracks and more than identical ones, and heaves it between them."""
    iso, ind, same = (_full(c).case.values for c in (None, "independent", "identical"))
    assert Scenario("B", 18.0, vehicle=FULL).coherence == Coherence("isotropic")
    assert same["roll_acc"] < iso["roll_acc"] < ind["roll_acc"]
    assert ind["body_acc"] < iso["body_acc"] < same["body_acc"]


def test_comfort_at_the_seat_is_iso_2631s_sum():
    """comfort_av = sqrt(a_z^2 + (0.4 a_ry)^2 + (0.63 a_rx)^2) at the seat position
    (ISO 2631-1 clause 8.2, seated: k_ry = 0.4, k_rx = 0.63 m/rad), written out."""
    a = _full("isotropic", objective={"comfort_av": 1.0})
    v = a.case.values
    want = math.sqrt(v["seat_point_acc_wk"] ** 2 + (0.4 * v["pitch_acc_we"]) ** 2
                     + (0.63 * v["roll_acc_we"]) ** 2)
    assert a.case.comfort.a_v == pytest.approx(want, rel=1e-12)
    assert a.J == pytest.approx(want / a.case.baseline["comfort_av"], rel=1e-12)


def test_the_full_objective_weighs_roll_and_each_corner():
    """The full car's default J: body, pitch and roll weight 1, each corner's travel and tyre
    load 0.5, normalised by S0 and divided by the weights' sum (7), written out."""
    a = _full("isotropic")
    v, b = a.case.values, a.case.baseline
    w = {"body_acc": 1, "pitch_acc": 1, "roll_acc": 1,
         **{f"{q}_{c}": 0.5 for q in ("travel", "tire_load") for c in ("fl", "fr", "rl", "rr")}}
    assert a.J == pytest.approx(sum(x * v[n] / b[n] for n, x in w.items()) / 7, rel=1e-12)


def test_optimize_tunes_a_full_car():
    """A short search on the full car finds a design at least as good as Table 3's S1 on
    the same problem, and the design's J re-evaluates to the reported one."""
    scen = Scenario("B", 18.0, vehicle=FULL)
    from lti.swarm import PSOOptions

    r = lti.optimize("S1", scen, options=PSOOptions(particles=16, iterations=40), seed=1,
                     restarts=1, max_restarts=1, progress=False)
    again = lti.evaluate(r.suspension, scen)
    assert again.J == pytest.approx(r.J, rel=1e-9)
    assert r.J <= lti.evaluate("S1", scen).J * (1 + 1e-9)


@pytest.mark.parametrize("kw, match", [
    (dict(coherence="1.5"), "between -1 and 1"),
    (dict(coherence="-2"), "between -1 and 1"),
    (dict(coherence="nan"), "between -1 and 1"),
    (dict(coherence="rough"), "coherence must be one of"),
    (dict(point=0.2), "seat_x and seat_y"),
])
def test_hostile_scenarios_are_refused(kw, match):
    with pytest.raises(InputError, match=match):
        Scenario("B", 18.0, vehicle=FULL, **kw)


def test_a_coherence_on_a_car_with_one_track_is_refused():
    with pytest.raises(InputError, match="a half car runs on one track"):
        Scenario("B", 18.0, coherence="isotropic")


@pytest.mark.parametrize("kw, match", [
    (dict(seat_y=0.9), "the seat must lie on the body"),
    (dict(seat_x=2.0), "the seat must lie on the body"),
    (dict(seat_x=float("inf")), "seat_x must be finite"),
    (dict(track_front=0.0), "track_front"),
    (dict(roll_inertia=-5.0), "roll_inertia"),
])
def test_hostile_cars_are_refused(kw, match):
    with pytest.raises(InputError, match=match):
        FullCar(**kw)


def test_a_large_network_on_the_full_car_takes_the_node_route():
    """A strut of admittance order 6 (above POLY_MAX_ORDER) on the full car is realised node
    by node (lti.nodal on four corners, with the car's bars); on identical tracks its RMS
    equals the half car's (its own node route, half the body) to 1e-8, roll 0; with
    independent tracks heave is the half car's over sqrt 2."""
    from lti.network import parse_network
    from lti.norm import POLY_MAX_ORDER, rms_batch

    big = "k1 | (b1 - (k2 | c1)) | (b2 - (k3 | c2)) | (b3 - c3)"
    net = parse_network(big)
    vals = {"k1": 2e4, "b1": 150.0, "k2": 8e3, "c1": 900.0, "b2": 90.0, "k3": 12e3,
            "c2": 700.0, "b3": 60.0, "c3": 1200.0}
    assert net.realize(np.array([[vals[n] for n in net.names]])).order > POLY_MAX_ORDER
    s = lti.Suspension(big, vals, vals)
    half = dict(zip(lti.model.OUTPUTS, rms_batch(HALF, s, "B", 15.0)[0]))
    full = FullCar(**{k: getattr(FULL, k) for k in ("body_mass", "pitch_inertia",
                                                    "roll_inertia", "seat_x", "seat_y")},
                   front_anti_roll_stiffness=2e4, **COMMON)
    for coh, scale in (("identical", 1.0), ("independent", math.sqrt(0.5))):
        a = lti.evaluate(s, Scenario("B", 15.0, vehicle=full, coherence=coh))
        got = a.case.values
        assert got["body_acc"] == pytest.approx(scale * half["body_acc"], rel=1e-8)
        assert got["pitch_acc"] == pytest.approx(scale * half["pitch_acc"], rel=1e-8)
        if coh == "identical":
            assert got["roll_acc"] == 0.0
            assert got["travel_fl"] == pytest.approx(half["travel_front"], rel=1e-8)
            assert got["tire_load_rr"] == pytest.approx(half["tire_load_rear"], rel=1e-8)


# -- the command line ---------------------------------------------------------------------

def test_the_full_cars_file_reads_back(full_file):
    assert lti.read_vehicle(full_file) == FullCar()


def test_check_on_a_full_car_end_to_end(full_file, capsys):
    """check's JSON has the full car's outputs under their names; the text names the
    coherence and each corner's road holding; --coherence changes roll as the library
    does."""
    code, out, err = run_cli(capsys, "check", "--vehicle", full_file, "--layout", "S1",
                             "--road", "B", "--speed", "20", "--coherence", "independent",
                             "--json")
    assert code == 0, err
    d = json.loads(out)
    lib = lti.evaluate("S1", Scenario("B", 20.0, vehicle=FullCar(),
                                      coherence="independent")).case.values
    for n in ("roll_acc", "travel_fl", "tire_load_rr", "seat_point_acc_wk",
              "lift_off_rl"):
        assert d[n] == pytest.approx(lib[n], rel=1e-12), n
    code, out, err = run_cli(capsys, "check", "--vehicle", full_file, "--layout", "S1")
    assert code == 0, err
    assert "two tracks of coherence isotropic" in out
    assert "road holding rr" in out and "seat position (0.2, 0.37) m" in out


@pytest.mark.parametrize("argv, match", [
    (("check", "--coherence", "0.5"), "--coherence is a full car's"),
    (("check", "--coherence", "2", "--vehicle", "FULL"), "between -1 and 1"),
    (("check", "--coherence", "wavy", "--vehicle", "FULL"), "coherence must be one of"),
    (("check", "--point", "0.1", "--vehicle", "FULL"), "seat_x and seat_y"),
    (("check", "--objective", "eq24", "--vehicle", "FULL"), "eq24 weighs the half car"),
    (("check", "--limit", "travel_front<=0.01", "--vehicle", "FULL"), "full car"),
])
def test_hostile_command_lines_get_one_line(argv, match, full_file, capsys):
    argv = [full_file if a == "FULL" else a for a in argv]
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == ""
    assert err.startswith("halfcar: error: ") and err.count("\n") <= 1, err
    assert match in err


def test_a_bad_full_car_file_gets_one_line(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text("[full_car]\nroll_inertia = -1.0\n")
    code, _, err = run_cli(capsys, "check", "--vehicle", str(p))
    assert code == 2 and "roll_inertia" in err and "[full_car]" in err
    p.write_text("[full_car]\nwheel_count = 4\n")
    code, _, err = run_cli(capsys, "check", "--vehicle", str(p))
    assert code == 2 and "no key 'wheel_count'" in err


def test_on_identical_tracks_roll_leaves_j():
    """gamma = 1: roll is exactly zero for every design (not a rounding residue that J would
    divide by), so the full car's default J drops roll's weight and equals the half car's J
    with equal weights on its six outputs (each axle's pair of corners weighs 1): 1e-9."""
    f = lti.evaluate("S1", Scenario("A", 10.0, vehicle=FullCar(), coherence="identical"))
    assert f.case.values["roll_acc"] == 0.0 == f.case.baseline["roll_acc"]
    assert f.case.values["roll_acc_we"] == 0.0
    half = HalfCar(body_mass=690.0, pitch_inertia=1222.0)
    h = lti.evaluate("S1", Scenario("A", 10.0, vehicle=half),
                     objective=dict.fromkeys(lti.outputs.RAW, 1.0))
    assert f.J == pytest.approx(h.J, rel=1e-9)


# -- road events on one side --------------------------------------------------------------

def _event(side, design="S1", car=FULL, **kw):
    from lti.events import Pothole
    from lti.transient import event_response

    return event_response(car, lti.Suspension(design), Pothole(0.05, 0.5), 10.0,
                          weighted=True, side=side, duration=3.0, **kw)


def test_left_plus_right_is_both_sides():
    """Superposition (the model is linear): the left-only and the right-only responses add
    up to the both-sides one, sample by sample, for every output (1e-10 of its scale); the
    peak of the sum is the both-sides run's peak, not the sum of the peaks (roll: the two
    sides' cancel)."""
    left, right, both = (_event(s) for s in ("left", "right", "both"))
    for n, y in both.outputs.items():
        scale = max(np.abs(left.outputs[n]).max(), 1e-300)
        assert np.abs(left.outputs[n] + right.outputs[n] - y).max() <= 1e-10 * scale, n
    roll_l, roll_b = np.abs(left.outputs["roll_acc"]).max(), np.abs(both.outputs["roll_acc"]).max()
    assert roll_b <= 1e-9 * roll_l  # both sides: no roll
    assert np.abs(both.outputs["body_acc"]).max() < (np.abs(left.outputs["body_acc"]).max()
                                                     + np.abs(right.outputs["body_acc"]).max())


def test_a_left_pothole_is_the_mirror_of_a_right_one():
    """The car is left-right symmetric: a right-side pothole gives the left one's corner
    histories with left and right swapped and the roll reversed (1e-12)."""
    left, right = _event("left"), _event("right")
    for a, b in (("travel_fl", "travel_fr"), ("tire_load_rl", "tire_load_rr")):
        assert np.abs(left.outputs[a] - right.outputs[b]).max() <= 1e-12 * np.abs(
            left.outputs[a]).max()
    assert np.abs(left.outputs["roll_acc"] + right.outputs["roll_acc"]).max() <= 1e-12 * \
        np.abs(left.outputs["roll_acc"]).max()


def test_both_sides_on_the_full_car_is_the_half_cars_event():
    """Both wheels of each axle on the event: the full car's heave, pitch and corners equal
    the half car's event with half the body (another model and run, on the same grid: one
    ringing rate for both), 1e-9 of each scale."""
    full = _event("both", "S3b", ring=2000.0)
    from lti.events import Pothole
    from lti.transient import event_response

    half = event_response(HALF, lti.Suspension("S3b"), Pothole(0.05, 0.5), 10.0,
                          weighted=True, duration=3.0, ring=2000.0)
    assert np.array_equal(full.times, half.times)
    for f, h in (("body_acc", "body_acc"), ("pitch_acc", "pitch_acc"),
                 ("travel_fl", "travel_front"), ("tire_load_rr", "tire_load_rear")):
        scale = np.abs(half.outputs[h]).max()
        assert np.abs(full.outputs[f] - half.outputs[h]).max() <= 1e-9 * scale, f


def test_the_event_metrics_per_corner():
    """A left pothole: the metrics name each corner; the left wheels compress, the right ones
    hardly; the wheel-load minimum is the corner's static load plus its dynamic minimum."""
    from lti.event_metrics import event_metrics

    m = event_metrics(_event("left"), travel_limit=0.08)
    d = m.to_dict()
    assert {"roll_acc", "seat_point_acc_wk", "travel_fl", "lift_off_rr"} <= set(d)
    assert d["travel_fl"]["compression"] > 10 * d["travel_fr"]["compression"]
    static = FULL.per_corner(FULL.wheel_loads)
    assert m.static_wheel_load.tolist() == static.tolist()


def test_a_one_sided_event_in_the_design_problem():
    """check/optimize's event outputs on a full car: a left pothole's roll peak and each
    corner's wheel-load minimum, against the transient run directly."""
    from lti.cases import EventCase
    from lti.events import Pothole

    case = EventCase(Pothole(0.05, 0.5), 10.0, side="left", duration=3.0)
    scen = Scenario("A", 10.0, vehicle=FULL, events=[case])
    a = lti.evaluate("S1", scen, objective={"event_roll_acc_peak": 1.0})
    run = _event("left")
    sampled = np.abs(run.outputs["roll_acc"]).max()
    # the problem's peak is the continuous response's, refined between its own grid's
    # samples: at least the samples' and within the grid rule's 0.12 % of them
    assert sampled * (1 - 1e-9) <= a.event_values["event_roll_acc_peak"] <= sampled * 1.0013


@pytest.mark.parametrize("argv, match", [
    (("event", "--layout", "S1", "--event", "bump:height=0.05,length=0.5", "--side", "left"),
     "--side left is a full car's"),
    (("check", "--event", "bump:height=0.05,length=0.5", "--side", "right"),
     "--side right is a full car's"),
    (("event", "--layout", "S1", "--event", "bump:height=0.05,length=0.5", "--side", "top",
      "--vehicle", "FULL"), "invalid choice"),
])
def test_one_sided_events_on_a_car_with_one_track_are_refused(argv, match, full_file, capsys):
    argv = [full_file if a == "FULL" else a for a in argv]
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == "" and match in err


def test_the_event_command_on_a_full_car(full_file, capsys):
    code, out, err = run_cli(capsys, "event", "--vehicle", full_file, "--layout", "S1",
                             "--event", "pothole:depth=0.05,length=0.5", "--side", "left",
                             "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["inputs"]["side"] == "left"
    m = d["designs"][0]["metrics"]
    assert m["roll_acc"]["peak"] > 1.0 and m["lift_off_fl"] and not m["lift_off_fr"]
    code, out, err = run_cli(capsys, "event", "--vehicle", full_file, "--layout", "S1",
                             "--event", "pothole:depth=0.05,length=0.5", "--side", "left")
    assert "under the left wheels only" in out and "roll peak" in out


# -- anti-roll networks --------------------------------------------------------------------

def test_an_anti_roll_network_k_is_the_plain_bar():
    """The network 'k' on an axle's twist (a port of lti.model) equals the plain bar of the
    same stiffness (the anti-roll matrix): every RMS to 1e-12."""
    from lti.network import Strut

    bar = FullCar(front_anti_roll_stiffness=2e4, rear_anti_roll_stiffness=8e3)
    net = FullCar(front_anti_roll=Strut("k", {"k": 2e4}), rear_anti_roll=Strut("k", {"k": 8e3}))
    a, b = (track_rms(c, "S3b", "B", 18.0, "isotropic") for c in (bar, net))
    for n in a:
        assert b[n] == pytest.approx(a[n], rel=1e-12, abs=1e-15), n


def test_an_anti_roll_inerter_against_the_lagrangian():
    """A bar with a rotary inerter across it ('k | b') on a car of springs only: the model's
    natural frequencies equal those of M + b h h^T and K + k h h^T written by hand (the
    inerter's kinetic energy b (h . q')^2 / 2 on the twist h . q = theta - (z_l - z_r)/t):
    1e-10."""
    from lti.model import build_model
    from lti.network import Strut

    kf, bf, ks = 2e4, 6.0, 25e3
    car = FullCar(front_anti_roll=Strut("k | b", {"k": kf, "b": bf}))
    m = build_model(car, "k", [[ks]], "k", [[ks]])
    got = np.sort(np.abs(np.linalg.eigvals(m.A[0])))
    Kt, _ = car.tire_matrices()
    K = Kt + sum(ks * np.outer(g, g) for g in car.levers()) + kf * np.outer(*[car.twist_lever(
        "front")] * 2)
    M = car.mass_matrix() + bf * np.outer(*[car.twist_lever("front")] * 2)
    w = np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    want = np.sort(np.concatenate([w, w]))
    assert got == pytest.approx(want, rel=1e-10)


def test_an_anti_roll_damper_acts_on_roll_alone():
    """Physics: a damper across the front bar changes roll and leaves heave and pitch
    unchanged (symmetric motion does not twist an axle: 1e-9), and it damps the body's roll
    mode (its damping ratio rises)."""
    from lti.modes import modes
    from lti.network import Strut

    bar = FullCar(front_anti_roll=Strut("k", {"k": 2e4}))
    damped = FullCar(front_anti_roll=Strut("k | c", {"k": 2e4, "c": 800.0}))
    a, b = (track_rms(c, "S1", "B", 18.0, "independent") for c in (bar, damped))
    assert abs(b["roll_acc"] / a["roll_acc"] - 1) > 0.01
    for n in ("body_acc", "pitch_acc"):
        assert b[n] == pytest.approx(a[n], rel=1e-9), n
    ms = [modes(c, lti.Suspension("S1")) for c in (bar, damped)]
    zeta = [m.zeta[m.body_mode("roll")] for m in ms]
    assert zeta[1] > zeta[0] + 0.01


def test_an_anti_roll_network_in_a_file_round_trips(tmp_path):
    from lti.network import Strut

    car = FullCar(rear_anti_roll=Strut("k | (b - c)", {"k": 9e3, "b": 4.0, "c": 300.0}))
    p = tmp_path / "car.toml"
    p.write_text(car.to_toml())
    assert lti.read_vehicle(p) == car


@pytest.mark.parametrize("text, match", [
    ("front_anti_roll_stiffness = 1e4\n[full_car.front_anti_roll]\nnetwork = 'k'\nk = 1e4\n",
     "not both"),
    ("[full_car.front_anti_roll]\nnetwork = 'k | q'\nk = 1e4\n", "front_anti_roll"),
    ("[full_car.front_anti_roll]\nk = 1e4\n", "network = "),
    ("front_tire_damping = 100.0\n[full_car.front_anti_roll]\nnetwork = 'k | b'\nk = 1e4\n"
     "b = 2.0\n", None),
])
def test_hostile_anti_roll_networks(tmp_path, capsys, text, match):
    p = tmp_path / "car.toml"
    p.write_text("[full_car]\n" + text)
    code, out, err = run_cli(capsys, "check", "--vehicle", str(p))
    assert code == 2 and err.startswith("halfcar: error: ") and err.count("\n") <= 1, err
    assert match is None or match in err
    if match is None:
        assert "inerter acting directly across the axle's twist" in err


# -- anti-roll networks as design variables -------------------------------------------------

def test_anti_roll_variables_are_the_vehicles_bars():
    """DesignProblem(anti_roll='k'): the design's anti-roll stiffnesses (ports on the twist,
    per design) give the RMS of the same car with those bars in its vehicle file (the
    anti-roll matrix, another path): 1e-12, in one batch of three designs (J differs: S0's
    baseline is the car without bars)."""
    from lti.problem import DesignProblem

    scen = Scenario("B", 18.0, vehicle=FullCar())
    p = DesignProblem("S1", scen, anti_roll="k")
    assert p.variables[-2:] == ("anti_roll_front.k", "anti_roll_rear.k")
    X = np.array([[1.2e4, 700.0, 1800.0, 1.1e4, 600.0, 1600.0, kf, kr]
                  for kf, kr in ((2e4, 8e3), (5e3, 3e4), (1e3, 1e3))])
    values = p.evaluate(X).values[:, 0]
    for x, v in zip(X, values):
        car = FullCar(front_anti_roll_stiffness=x[6], rear_anti_roll_stiffness=x[7])
        design = lti.Suspension("S1", dict(zip("kbc", x[:3])), dict(zip("kbc", x[3:6])))
        ref = lti.evaluate(design, Scenario("B", 18.0, vehicle=car)).case.values
        for n, got in zip(p.outputs, v):
            assert got == pytest.approx(ref[n], rel=1e-12), n


def test_tuning_the_bars_for_roll_drives_them_soft():
    """Physics: on the isotropic road a stiffer bar passes more of the tracks' difference to
    the body, so tuning on roll acceleration alone puts both bars on their lower bound; a
    bound lo = hi fixes one; the reported J re-evaluates."""
    from lti.swarm import PSOOptions

    scen = Scenario("B", 18.0, vehicle=FullCar())
    r = lti.optimize("S0", scen, objective={"roll_acc": 1.0}, anti_roll="k",
                     options=PSOOptions(16, 30), restarts=1, max_restarts=1, progress=False,
                     bounds={"anti_roll_rear.k": (5e3, 5e3)})
    arb = r.suspension.anti_roll_struts()
    assert arb["front"].as_dict()["k"] == pytest.approx(1e3)
    assert arb["rear"].as_dict()["k"] == 5e3
    assert "anti_roll_front.k" in r.at_bounds
    assert lti.evaluate(r.suspension, scen, objective={"roll_acc": 1.0}).J == pytest.approx(
        r.J, rel=1e-9)


@pytest.mark.parametrize("kw, match", [
    (dict(vehicle=FullCar(front_anti_roll_stiffness=1e4)), "its own front bar"),
    (dict(vehicle=HalfCar()), "a half car has none"),
    (dict(bounds={"anti_roll.q": (1.0, 2.0)}), "names no element"),
])
def test_hostile_anti_roll_problems(kw, match):
    from lti.problem import DesignProblem

    vehicle = kw.pop("vehicle", FullCar())
    with pytest.raises(InputError, match=match):
        DesignProblem("S1", Scenario("A", 10.0, vehicle=vehicle), anti_roll="k", **kw)


def test_the_anti_roll_options_end_to_end(full_file, capsys):
    """optimize --anti-roll k tunes the bars (JSON anti_roll); check --anti-roll with the
    printed values re-checks its J."""
    code, out, err = run_cli(capsys, "optimize", "--vehicle", full_file, "--layout", "S0",
                             "--anti-roll", "k", "--particles", "12", "--iterations", "20",
                             "--restarts", "1", "--json")
    assert code == 0, err
    d = json.loads(out)
    f, r = d["anti_roll"]["front"], d["anti_roll"]["rear"]
    argv = ["check", "--vehicle", full_file, "--layout", "k | c",
            "--front", ",".join(f"{k}={v!r}" for k, v in d["front"].items()),
            "--rear", ",".join(f"{k}={v!r}" for k, v in d["rear"].items()),
            "--anti-roll", "k", "--anti-roll-front", f"k={f['k']!r}",
            "--anti-roll-rear", f"k={r['k']!r}", "--json"]
    code, out, err = run_cli(capsys, *argv)
    assert code == 0, err
    assert json.loads(out)["J"] == pytest.approx(d["J"], rel=1e-9)
    code, _, err = run_cli(capsys, *argv[:-5], "--anti-roll-front", "k=1e4")
    assert code == 2 and "both axles" in err
    code, _, err = run_cli(capsys, "optimize", "--layout", "S1", "--anti-roll", "k")
    assert code == 2 and "--anti-roll is a full car's" in err


# -- modes -------------------------------------------------------------------------------

def _mode_table(car, design="S1"):
    from lti.modes import modes

    m = modes(car, lti.Suspension(design) if isinstance(design, str) else design)
    return m, dict(zip(m.labels, range(len(m.labels))))


def test_the_full_cars_modes_are_heave_pitch_roll_hops_and_tramps():
    """The default car's eleven oscillatory and relaxation modes: one each of heave, pitch
    and roll, each axle's hop (in-phase wheels: no roll energy) and tramp (wheels in
    opposition: no heave or pitch energy), the rest internal; the hop and tramp energies
    come from the wheel coordinates (they sum to the wheels' share)."""
    m, col = _mode_table(FullCar())
    kinds = [k for k in m.kind if k != "internal"]
    assert sorted(kinds) == sorted(["heave", "pitch", "roll", "hop_front", "tramp_front",
                                    "hop_rear", "tramp_rear"])
    for k, sh in zip(m.kind, m.shares):
        if k.startswith("hop_"):
            assert sh[col["roll"]] < 1e-9 and sh[col["tramp_front"]] < 1e-9
        if k.startswith("tramp_"):
            assert sh[col["heave"]] < 1e-9 and sh[col["pitch"]] < 1e-9


def test_a_front_rear_symmetric_car_has_a_warp_mode():
    """Equal corners front and rear (a = b, equal unsprung masses and bars): the two axles'
    tramps mix; the combination in opposition (the diagonal warp) leaves the body's roll
    alone and is labelled warp, the one in phase rolls the body and stays a tramp."""
    car = FullCar(a=1.4, b=1.4, front_unsprung_mass=42.0, rear_unsprung_mass=42.0,
                  front_anti_roll_stiffness=2e4, rear_anti_roll_stiffness=2e4)
    v = {"k": 1e4, "b": 800.0, "c": 1700.0}
    m, col = _mode_table(car, lti.Suspension("S1", v, v))
    warp = [j for j, k in enumerate(m.kind) if k == "warp"]
    assert len(warp) == 1
    sh = m.shares[warp[0]]
    assert sh[col["roll"]] < 1e-3 and min(sh[col["tramp_front"]], sh[col["tramp_rear"]]) > 0.4


# -- defects found by a new-user trial, each pinned ------------------------------------------

def test_identical_tracks_print_without_a_change_column_for_a_zero_baseline(full_file,
                                                                            capsys):
    code, out, err = run_cli(capsys, "check", "--vehicle", full_file, "--coherence",
                             "identical", "--road", "B", "--speed", "20")
    assert code == 0, err
    roll = next(ln for ln in out.splitlines() if ln.startswith("roll_acc "))
    assert roll.split()[-2:] == ["0", "0"]  # no change column: S0 has none


def test_an_objective_on_outputs_the_baseline_lacks_is_refused(full_file, capsys):
    code, out, err = run_cli(capsys, "check", "--vehicle", full_file, "--coherence",
                             "identical", "--objective", "roll_acc=1")
    assert code == 2 and "cannot be normalised" in err and err.count("\n") <= 1


@pytest.mark.parametrize("argv", [("psd", "--layout", "S1", "--out", "p.png"),
                                  ("bode", "--layout", "S1", "--out", "b.png"),
                                  ("bounds",), ("design-inerter",)])
def test_commands_without_a_full_car_refuse_it(argv, full_file, capsys, tmp_path,
                                               monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, *argv, "--vehicle", full_file)
    assert code == 2 and err.startswith("halfcar: error: ") and err.count("\n") <= 1, err
    assert "full car" in err


def test_a_saved_anti_roll_design_re_checks(full_file, capsys, tmp_path):
    """optimize --anti-roll --save writes the bars into the design file, and check --design
    (with the vehicle the saved line names) reproduces J."""
    path = tmp_path / "opt.toml"
    code, out, err = run_cli(capsys, "optimize", "--vehicle", full_file, "--layout", "S0",
                             "--anti-roll", "k", "--particles", "10", "--iterations", "10",
                             "--restarts", "1", "--save", str(path))
    assert code == 0, err
    assert "[design.anti_roll_front]" in path.read_text()
    line = next(ln for ln in out.splitlines() if ln.startswith("saved the design"))
    assert f"--vehicle {full_file}" in line
    J = float(re.search(r"^J \(.*\): ([0-9.]+)$", out, flags=re.M)[1])
    code, out, err = run_cli(capsys, "check", "--vehicle", full_file, "--design", str(path))
    assert code == 0, err
    assert float(re.search(r"^J \(.*\): ([0-9.]+)$", out, flags=re.M)[1]) == pytest.approx(J)
    assert "the baseline rides on the car without them" in out


def test_the_catalogue_recheck_keeps_side_and_coherence(full_file, capsys):
    code, out, err = run_cli(capsys, "catalogue", "--vehicle", full_file, "--springs", "1",
                             "--dampers", "1", "--inerters", "0", "--particles", "8",
                             "--iterations", "6", "--event", "pothole:depth=0.05,length=0.5",
                             "--side", "left", "--coherence", "independent")
    assert code == 0, err
    line = next(ln for ln in out.splitlines() if ln.startswith("re-check"))
    assert "--side left" in line and "--coherence independent" in line


@pytest.mark.parametrize("argv", [
    ("optimize", "--layout", "S1", "--particles", "6", "--iterations", "4", "--restarts",
     "1"),
    ("sweep", "--layout", "S1", "--roads", "A", "--speeds", "10"),
    ("pareto", "--layout", "S1", "--objectives", "roll_acc,tire_load_max", "--points", "2",
     "--particles", "6", "--iterations", "4"),
])
def test_the_coherence_is_in_every_json(argv, full_file, capsys):
    code, out, err = run_cli(capsys, *argv, "--vehicle", full_file, "--coherence", "0.3",
                             "--json")
    assert code == 0, err
    assert json.loads(out)["inputs"]["coherence"] == "constant 0.3"


def test_a_both_sides_event_has_exactly_no_roll():
    both = _event("both")
    assert not np.any(both.outputs["roll_acc"]) and not np.any(both.outputs["roll_acc_we"])


@pytest.mark.parametrize("argv, match", [
    (("check", "--side", "right"), "--side right is given without --event"),
    (("check", "--objective", "quarter", "--vehicle", "FULL"), "objective quarter weighs"),
    (("check", "--travel", "penalty", "--vehicle", "FULL"), "on a full car bound travel"),
    (("check", "--coherence", "3", "--vehicle", "FULL"), "--coherence: "),
])
def test_messages_name_the_option_and_the_car(argv, match, full_file, capsys):
    argv = [full_file if a == "FULL" else a for a in argv]
    code, _, err = run_cli(capsys, *argv)
    assert code == 2 and match in err


def test_statics_per_corner():
    """check's static block of a full car is per corner, each its axle's (hand statics: the
    corner load over the wheel rate, g m b / (2 (a + b)) on a front wheel)."""
    a = lti.evaluate("S1", Scenario("A", 10.0, vehicle=FullCar()))
    st = a.to_dict()["static"]
    assert list(st) == ["fl", "fr", "rl", "rr"]
    car = FullCar()
    load = 9.80665 * car.body_mass * car.b / (2 * (car.a + car.b))
    assert st["fl"]["sag"] == pytest.approx(load / 10000.0, rel=1e-12) == st["fr"]["sag"]
    assert st["rl"] == st["rr"] and st["rl"]["strut_load"] < st["fl"]["strut_load"]


# -- defects found by a review, each pinned -------------------------------------------------

def _with_bars(design="S1", kf=6e4, kr=2e4):
    return lti.Suspension(design).with_anti_roll({"front": ("k", {"k": kf}),
                                                  "rear": ("k", {"k": kr})})


def test_the_event_verb_keeps_a_designs_anti_roll_networks():
    """lti.event (halfcar event) on a design with its own bars: the same metrics as the car
    with those bars in its vehicle file, not the bare design's."""
    from lti.cases import EventCase
    from lti.event_metrics import event
    from lti.events import Bump

    case = EventCase(Bump(0.05, 0.5), 10.0, side="left", duration=3.0)
    mine = event({"with": _with_bars(), "plain": lti.Suspension("S1")},
                 Scenario(vehicle=FullCar(), events=[case]))
    car = FullCar(front_anti_roll_stiffness=6e4, rear_anti_roll_stiffness=2e4)
    ref = event({"S1": lti.Suspension("S1")}, Scenario(vehicle=car, events=[case]))
    peak = {r.label: r.metrics["roll_acc"]["peak"] for r in mine.rows}
    assert peak["with"] == pytest.approx(ref.rows[0].metrics["roll_acc"]["peak"], rel=1e-9)
    assert abs(peak["with"] / peak["plain"] - 1) > 0.05


def test_a_zero_weight_does_not_make_j_nan():
    """Weights {roll_acc: 1, body_acc: 0} on identical tracks: the only positive weight is
    on an output S0 lacks: refused, not J = nan; a zero weight on an inf ratio reads 0."""
    from lti.fitness import fitness_terms

    with pytest.raises(InputError, match="cannot be normalised"):
        lti.evaluate("S1", Scenario("A", 10.0, vehicle=FullCar(), coherence="identical"),
                     objective={"roll_acc": 1.0, "body_acc": 0.0})
    J, _ = fitness_terms([[0.5, 0.0]], [0.4, 0.0], {"body_acc": 1.0, "pitch_acc": 0.0},
                         outputs=["body_acc", "pitch_acc"])
    assert J[0] == pytest.approx(0.5 / 0.4)
    J, _ = fitness_terms([[0.5, 0.0]], [0.4, 0.0], {"body_acc": 0.0, "pitch_acc": 1.0},
                         outputs=["body_acc", "pitch_acc"])
    assert J[0] == np.inf


def test_one_design_paths_take_the_designs_anti_roll_networks():
    """frequency_response, statespace and track_rms of a design with bars equal those of
    the car with the same bars (1e-12)."""
    from lti.model import statespace
    from lti.spectrum import frequency_response

    car = FullCar(front_anti_roll_stiffness=6e4, rear_anti_roll_stiffness=2e4)
    w = [1.0, 10.0, 60.0]
    assert frequency_response(FullCar(), _with_bars(), w) == pytest.approx(
        frequency_response(car, lti.Suspension("S1"), w), rel=1e-12)
    assert statespace(FullCar(), _with_bars()).nstates == statespace(car, "S1").nstates
    a = track_rms(FullCar(), _with_bars(), "B", 20.0, "isotropic")
    b = track_rms(car, "S1", "B", 20.0, "isotropic")
    assert all(a[n] == pytest.approx(b[n], rel=1e-10, abs=1e-14) for n in a)


def test_the_one_track_rms_refuses_a_full_car():
    from lti.comfort import weighted_rms_batch

    with pytest.raises(InputError, match="a full car's RMS is on two"):
        lti.rms(FullCar(), "S1", "A", 10.0)
    with pytest.raises(InputError, match="weighted_rms_batch: a car on one road track"):
        weighted_rms_batch(FullCar(), lti.Suspension("S1"), "A", 10.0)


def test_anti_roll_order_bounds_and_coherence_text():
    a = lti.Suspension("S1").with_anti_roll({"rear": ("k", {"k": 2e4}),
                                             "front": ("k", {"k": 6e4})})
    assert a == _with_bars()
    from lti.problem import DesignProblem

    p = DesignProblem("S1", Scenario("A", 10.0, vehicle=FullCar()), anti_roll="k",
                      bounds={"anti_roll.k": (5e3, 5e3)})
    assert p.bounds == {"anti_roll.k": (5e3, 5e3)}
    assert p.with_network("S0").xl[-1] == 5e3
    from lti.coherence import Coherence

    c = Coherence.parse("0.123456789")
    assert Coherence.parse(str(c).replace("constant ", "")) == c


def test_an_anti_roll_networks_internal_mode_is_internal():
    """A bar with an inerter in series with a damper on each axle ('k | (b - c)'): its
    relaxation (lambda near -c/b) is the network's internal node, labelled internal (it was
    labelled warp when the anti-roll inerters' energy was left out)."""
    v = {"k": 2e4, "c": 1500.0}
    arb = ("k | (b - c)", {"k": 2e4, "b": 10.0, "c": 300.0})
    m, _ = _mode_table(FullCar(), lti.Suspension("k | c", v, v).with_anti_roll(
        {"front": arb, "rear": arb}))
    relax = [k for k, lam in zip(m.kind, m.eigenvalue)
             if abs(lam.imag) < 1e-9 and abs(lam.real + 30.0) < 5.0]
    assert relax and set(relax) == {"internal"}
    assert "warp" not in m.kind


def test_roll_on_identical_tracks_is_zero_by_parity_even_at_extreme_values():
    """The review's case: a 5e6 N m s/rad damper in an anti-roll network, a 1e9 N/m spring
    and the seat at the track's edge send the solve to the Schur fallback, whose rounding in
    roll (4e-6) beat the relative floor; the rows' parity (roll has no symmetric part) makes
    it exactly 0, and J finite."""
    from lti.network import Strut
    from lti.tracks import parity_of

    car = FullCar(front_anti_roll=Strut("k | (b - c)", {"k": 2e4, "b": 10.0, "c": 5e6}),
                  seat_y=0.7)
    v = {"k": 2e4, "c": 1500.0, "k2": 1e9, "b": 300.0}
    a = lti.evaluate(lti.Suspension("k | c | (k2 - b)", v, v),
                     Scenario("A", 10.0, vehicle=car, coherence="identical"))
    assert a.case.values["roll_acc"] == 0.0 and math.isfinite(a.J)
    assert parity_of(("body_acc", "roll_acc_we", "travel_fl", "seat_point_acc_wk"), car) == (
        "s", "a", "m", "m")
    assert parity_of(("seat_point_acc_wk",), FullCar(seat_y=0.0)) == ("s",)


def test_optimize_with_a_start_of_struts_alone_tunes_the_bars(full_file, capsys):
    """optimize --front (a start design) with --anti-roll: the start's bars are mid-range,
    not a refusal (found on a re-read)."""
    code, out, err = run_cli(capsys, "optimize", "--vehicle", full_file, "--layout", "S1",
                             "--front", "k=12000", "--anti-roll", "k", "--particles", "8",
                             "--iterations", "5", "--restarts", "1", "--json")
    assert code == 0, err
    assert set(json.loads(out)["anti_roll"]) == {"front", "rear"}
