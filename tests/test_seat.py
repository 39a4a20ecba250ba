"""A seat on its cushion (issue 25, item 4), each against an independent computation.

References: the hand-written dynamic stiffness of ``conftest._dynamic_stiffness`` with the
seat as a 5th coordinate (``-w^2 m_s + k_s + j w c_s`` on it, the cushion between it and
the floor ``z_v - x phi``); frequency integration of it under the road PSD written from
eq (22) (``conftest.frequency_rms``), weighted by ISO 2631-1's Wk written as its
frequency response (:func:`lti.weighting.weighting_response`, not the state-space filter
of :func:`lti.comfort.append_weighted`); a car without a seat whose body carries the seat's
mass rigidly (new CG, pitch inertia by the parallel-axis theorem); the 5-DOF equations
written out by hand (modes: their eigenvalues; events: ``scipy.integrate.solve_ivp``);
hand formulas for the statics.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import dynamic_stiffness_response, frequency_rms
from scipy.integrate import solve_ivp

import lti
from lti import outputs
from lti.errors import InputError
from lti.events import Bump
from lti.model import OUTPUTS, build_model, statespace
from lti.modes import modes
from lti.network import Strut
from lti.nodal import nodal_model
from lti.norm import rms
from lti.problem import Constraint, DesignProblem
from lti.road import Road
from lti.spectrum import frequency_response
from lti.static import static_response
from lti.suspension import Suspension
from lti.transient import event_response
from lti.vehicle import GRAVITY, HalfCar, Seat
from lti.weighting import weighting_response

S0 = Strut("k | c", {"k": 22000.0, "c": 1500.0})
S1R = Strut("k | (b - c)", {"k": 22000.0, "b": 200.0, "c": 1500.0})
DESIGN = Suspension.of(S0, S1R)
#: A seat of 15 kg with a 75 kg driver on a 30 kN/m, 600 N s/m cushion, 0.3 m ahead of the
#: CG: on a fixed floor it bounces at sqrt(30e3/90)/2pi = 2.906 Hz.
SEAT = Seat(mass=15.0, stiffness=30e3, damping=600.0, position=0.3, driver_mass=75.0)
CAR = HalfCar(seat=SEAT)
#: The seat on an installed car, behind the CG, on an undamped cushion.
INSTALLED = HalfCar(seat=Seat(20.0, 45e3, 0.0, -1.1, 80.0), front_motion_ratio=0.7,
                    front_tire_damping=250.0, rear_top_mount_stiffness=5e5)
RAW7 = outputs.raw_columns(seat=True)


def _response(m, w):
    n = m.A.shape[-1]
    A, E, C, D = (x[0] if x.ndim == 3 else x for x in (m.A, m.E, m.C, m.D))
    return np.stack([C @ np.linalg.solve(1j * wk * np.eye(n) - A, E) + D for wk in w])


# -- the model: both realisations against the hand-written dynamic stiffness --------------

@pytest.mark.parametrize("car", [CAR, INSTALLED])
def test_both_realisations_equal_the_hand_written_dynamic_stiffness(car):
    w = np.array([0.5, 3.0, 8.0, 18.3, 20.0, 70.0, 300.0])
    ref = dynamic_stiffness_response(car, S0, S1R, w)
    assert ref.shape == (len(w), 7, 2)
    port = _response(build_model(car, S0.network, S0.vector, S1R.network, S1R.vector), w)
    node = _response(nodal_model(car, S0, S1R), w)
    scale = np.abs(ref).max(axis=0, keepdims=True)
    np.testing.assert_allclose(port / scale, ref / scale, atol=1e-10)
    np.testing.assert_allclose(node / scale, ref / scale, atol=1e-10)
    # the seat loads the body: its response differs from the seatless car's
    plain = dynamic_stiffness_response(replace(car, seat=None), S0, S1R, w)
    assert np.abs(plain[:, 0] - ref[:, 0]).max() > 0.01 * np.abs(ref[:, 0]).max()


def test_the_seat_acceleration_is_the_cushion_force_over_the_seat_mass():
    """From the hand-written response: m_s z_s'' = -(k_s + j w c_s)(z_s - z_p), the seat's
    transmissibility over the floor's acceleration ``(k + j w c)/(k - w^2 m + j w c)``."""
    w = np.array([1.0, 10.0, 18.26, 40.0])
    H = _response(build_model(CAR, S0.network, S0.vector, S1R.network, S1R.vector), w)
    floor = H[:, 0] - SEAT.position * H[:, 1]
    zc = SEAT.stiffness + 1j * w * SEAT.damping
    want = (zc / (zc - w**2 * SEAT.total_mass))[:, None] * floor
    np.testing.assert_allclose(H[:, 6], want, rtol=1e-10)


@pytest.mark.parametrize("delayed", [True, False])
def test_exact_rms_with_a_seat_equals_frequency_integration(delayed):
    road, u = Road.iso("B"), 15.0
    tau = CAR.wheelbase / u if delayed else None
    exact = rms(CAR, DESIGN, road, u, independent=not delayed)
    assert tuple(exact) == RAW7
    ref = frequency_rms(lambda w: dynamic_stiffness_response(CAR, S0, S1R, w), road, u, tau)
    np.testing.assert_allclose([exact[k] for k in RAW7], ref, rtol=1e-6)


def _weighted_reference(car, road, u, tau):
    """seat_acc_wk and floor_acc_wk by frequency integration of the hand response times
    Wk's frequency response."""
    def resp(w):
        H = dynamic_stiffness_response(car, S0, S1R, w)
        wk = weighting_response("Wk", w / (2 * math.pi))[:, None]
        floor = H[:, 0] - car.seat.position * H[:, 1]
        return np.stack([H[:, 6] * wk, floor * wk], axis=1)
    return frequency_rms(resp, road, u, tau)


def test_the_weighted_seat_outputs_and_the_seat_value_by_frequency_integration():
    road, u = Road.iso("C"), 20.0
    tau = CAR.wheelbase / u
    seat_wk, floor_wk = _weighted_reference(CAR, road, u, tau)
    got = lti.comfort.select_rms_batch(CAR, DESIGN, road, u,
                                       ["seat_acc_wk", "floor_acc_wk", "seat_value"])[0]
    np.testing.assert_allclose(got[:2], [seat_wk, floor_wk], rtol=1e-5)
    # the SEAT value by hand from the two RMS
    assert got[2] == pytest.approx(100.0 * seat_wk / floor_wk, rel=1e-5)
    # this cushion isolates (its 2.9 Hz mode lies below Wk's 4-8 Hz plateau's top)
    assert got[2] < 100.0
    # weighted_rms_batch's column order is solved_columns'
    cols = outputs.solved_columns(seat=True)
    row = lti.weighted_rms_batch(CAR, DESIGN, road, u)[0]
    assert len(row) == len(cols) == 11
    assert row[cols.index("floor_acc_wk")] == pytest.approx(floor_wk, rel=1e-5)


def _rigid(car: HalfCar) -> tuple[HalfCar, float]:
    """The seatless car whose body carries the seat's mass rigidly, and ``d``, how far its
    CG lies ahead of the original CG: ``d = m_s x / (m + m_s)``, pitch inertia about the
    new CG by the parallel-axis theorem, ``I + m d^2 + m_s (x - d)^2``."""
    seat, m = car.seat, car.body_mass
    ms, x = seat.total_mass, seat.position
    d = ms * x / (m + ms)
    return replace(car, seat=None, body_mass=m + ms, a=car.a - d, b=car.b + d,
                   pitch_inertia=car.pitch_inertia + m * d**2 + ms * (x - d) ** 2), d


def test_a_stiff_cushion_recovers_the_seat_fixed_to_the_body():
    """A cushion 100 times stiffer (spring and damper) makes the seat move with the floor:
    seat_acc -> the floor's acceleration, body outputs -> the car with the seat's mass added
    rigidly.  The error falls as 1/k_s (measured, road B at 15 m/s: 2.5 % on seat_acc and
    0.3 % on body_acc at 100 times, ten times less at 1000 times)."""
    road, u = Road.iso("B"), 15.0
    rigid, d = _rigid(CAR)
    x = SEAT.position

    def rigid_response(w):  # the rigid car's outputs at the original CG and the floor
        H = frequency_response(rigid, DESIGN, w)
        out = np.empty((len(w), 7, 2), complex)
        out[:, 0] = H[:, 0] + d * H[:, 1]  # the original CG lies d behind the new one
        out[:, 1:6] = H[:, 1:6]
        out[:, 6] = H[:, 0] - (x - d) * H[:, 1]
        return out

    ref = frequency_rms(rigid_response, road, u, CAR.wheelbase / u)
    errors = []
    for factor in (100.0, 1000.0):
        stiff = HalfCar(seat=replace(SEAT, stiffness=SEAT.stiffness * factor,
                                     damping=SEAT.damping * factor))
        got = rms(stiff, DESIGN, road, u)
        errors.append(np.abs(np.array([got[k] for k in RAW7]) / ref - 1))
    assert errors[0][6] < 0.03 and errors[0][:6].max() < 0.004
    np.testing.assert_array_less(errors[1], 0.15 * errors[0])  # converging as 1/k_s
    # weighted: the seat's Wk RMS -> the rigid car's point_acc_wk at the seat, SEAT -> 100 %
    stiff = HalfCar(seat=replace(SEAT, stiffness=SEAT.stiffness * 1000, damping=SEAT.damping
                                 * 1000))
    point = lti.weighted_rms_batch(rigid, DESIGN, road, u, point=x - d)[0, -1]
    got = lti.comfort.select_rms_batch(stiff, DESIGN, road, u,
                                       ["seat_acc_wk", "floor_acc_wk", "seat_value"])[0]
    assert got[0] == pytest.approx(point, rel=5e-3)  # measured: 0.32 %
    assert got[1] == pytest.approx(point, rel=5e-3)
    assert got[2] == pytest.approx(100.0, abs=0.5)  # measured: 100.37 %


# -- statics --------------------------------------------------------------------------------

def test_the_seat_weight_adds_to_the_corner_loads_by_hand():
    """Front share m_s g (b + x)/L, rear m_s g (a - x)/L (moments about either axle)."""
    L = 2.8
    ms = 90.0
    front = GRAVITY * (690.0 * 1.5 / L + ms * (1.5 + 0.3) / L)  # 4192.3 N
    rear = GRAVITY * (690.0 * 1.3 / L + ms * (1.3 - 0.3) / L)  # 3456.8 N
    np.testing.assert_allclose(CAR.corner_loads, [front, rear], rtol=1e-14)
    assert CAR.corner_loads.sum() == pytest.approx(GRAVITY * (690.0 + ms), rel=1e-14)
    st = static_response(CAR, Suspension("S0"))
    k0 = Suspension("S0").front.as_dict()["k"], Suspension("S0").rear.as_dict()["k"]
    np.testing.assert_allclose(st.sag, [front / k0[0], rear / k0[1]], rtol=1e-14)
    np.testing.assert_allclose(st.wheel_load, [front + GRAVITY * 40.0, rear + GRAVITY * 45.0],
                               rtol=1e-14)
    # the springs-only estimate carries the seat's mass too
    ride = 1 / (1 / k0[0] + 1 / 200e3)
    assert st.omega[0] == pytest.approx(math.sqrt(ride / (front / GRAVITY)), rel=1e-14)


# -- the file, the dict, the words ----------------------------------------------------------

def test_the_vehicle_file_round_trips_the_seat(tmp_path):
    for car in (CAR, INSTALLED, HalfCar(seat=Seat(12.0, 2e4, 300.0, 1.3))):
        path = tmp_path / "car.toml"
        path.write_text(car.to_toml(), encoding="utf-8")
        back = HalfCar.from_toml(path)
        assert back == car and back.seat == car.seat
        assert HalfCar.from_mapping(car.as_dict()) == car
    assert CAR.as_dict()["seat"] == {"mass": 15.0, "stiffness": 30000.0, "damping": 600.0,
                                     "position": 0.3, "driver_mass": 75.0}
    assert HalfCar().as_dict()["seat"] is None
    assert CAR.describe() == ("seat 15 kg + driver 75 kg on 30 kN/m, 600 N s/m at 0.3 m ahead "
                              "of the CG (the rest as Table 2)")
    assert "1.1 m behind the CG" in INSTALLED.describe()
    path = tmp_path / "seat.toml"
    path.write_text("[vehicle]\nbody_mass = 800.0\n[seat]\nmass = 10\nstiffness = 25e3\n"
                    "damping = 500\nposition = -0.2\n", encoding="utf-8")
    car = HalfCar.from_toml(path)
    assert car.seat == Seat(10.0, 25e3, 500.0, -0.2) and car.seat.driver_mass == 0.0
    assert car.describe(str(path)).endswith("(the rest as Table 2)")


def test_the_json_inputs_carry_the_seat():
    a = lti.evaluate("S1", lti.Scenario(vehicle=CAR))
    d = a.to_dict()
    assert d["inputs"]["vehicle"]["seat"] == SEAT.as_dict()
    for name in ("seat_acc", "seat_acc_wk", "floor_acc_wk", "seat_value"):
        assert d[name] == pytest.approx(a.values[name], rel=1e-15)
    assert d["seat_value"] == pytest.approx(100 * d["seat_acc_wk"] / d["floor_acc_wk"],
                                            rel=1e-14)
    text = str(a)
    assert "seat_value" in text and "seat 15 kg + driver 75 kg" in text
    assert "seat" not in lti.evaluate("S1").to_dict()  # no seat: no seat outputs


@pytest.mark.parametrize("values, match", [
    ({"mass": 0.0}, "seat.mass must be a positive finite number, got 0"),
    ({"mass": -5.0}, "seat.mass must be a positive finite number, got -5"),
    ({"stiffness": 0.0}, "seat.stiffness must be a positive finite number"),
    ({"damping": -1.0}, "seat.damping must be a non-negative finite number, got -1"),
    ({"driver_mass": -70.0}, "seat.driver_mass must be a non-negative finite number"),
    ({"mass": math.nan}, "seat.mass must be a positive finite number, got nan"),
    ({"position": math.inf}, "seat.position"),
    ({"mass": 2e4}, "seat.mass must lie between 0.1 and 10000 kg"),
    ({"stiffness": 1.0}, "seat.stiffness must lie between"),
])
def test_hostile_seat_values_are_refused_by_name(values, match):
    base = SEAT.as_dict()
    with pytest.raises(InputError, match=match):
        Seat(**{**base, **values})


def test_a_seat_off_the_body_is_refused():
    for x in (-1.6, 1.31, -10.0):  # behind the rear axle (b = 1.5), ahead of the front
        with pytest.raises(InputError, match=r"seat.position must lie on the body between the "
                                             r"axles.*-1.5 to 1.3 m"):
            HalfCar(seat=replace(SEAT, position=x))
    assert HalfCar(seat=replace(SEAT, position=-1.5)).seat.position == -1.5  # on the axle
    with pytest.raises(TypeError, match="seat must be a Seat or None"):
        HalfCar(seat={"mass": 10.0})  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="seat.mass must be a positive finite number, got "
                                        "'heavy'"):
        Seat("heavy", 3e4, 500.0, 0.0)  # type: ignore[arg-type]


@pytest.mark.parametrize("text, match", [
    ("[vehicle]\n[seat]\nmass = 10\nstiffness = 3e4\ndamping = 500\nposition = 0\n"
     "cushion = 3\n", "unknown seat key 'cushion'"),
    ("[vehicle]\n[seat]\nmass = 'heavy'\nstiffness = 3e4\ndamping = 500\nposition = 0\n",
     "seat.mass must be a number, got 'heavy'"),
    ("[vehicle]\n[seat]\nmass = true\nstiffness = 3e4\ndamping = 500\nposition = 0\n",
     "seat.mass must be a number, got True"),
    ("[vehicle]\n[seat]\nmass = 10\nstiffness = 3e4\nposition = 0\n", "the seat needs damping"),
    ("[vehicle]\n[seat]\nmass = 0\nstiffness = 3e4\ndamping = 500\nposition = 0\n",
     "seat.mass must be a positive finite number, got 0"),
    ("[vehicle]\n[seat]\nmass = 10\nstiffness = 3e4\ndamping = 500\nposition = -2.0\n",
     "seat.position must lie on the body between the axles"),
    ("[seat]\nmass = 10\nstiffness = 3e4\ndamping = 500\nposition = 0\n",
     r"a \[seat\] needs the \[vehicle\] it sits in"),
    ("[vehicle]\nseat = 3\n", r"the seat is a table of its own, \[seat\]"),
    ("seat = 3\n[vehicle]\n", r"seat must be a \[seat\] table"),
    ("[vehicle]\n[seat]\n[cushion]\n", "found 'cushion'"),
])
def test_hostile_seat_tables_are_refused_naming_the_key(tmp_path, text, match):
    path = tmp_path / "car.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=match) as e:
        HalfCar.from_toml(path)
    assert str(path) in str(e.value)


def test_a_seat_mapping_is_checked_like_the_table():
    with pytest.raises(InputError, match="vehicle: unknown seat key 'x'"):
        HalfCar.from_mapping({"seat": {**SEAT.as_dict(), "x": 1.0}})
    with pytest.raises(InputError, match="the seat must be a table"):
        HalfCar.from_mapping({"seat": 3.0})
    assert HalfCar.from_mapping({"seat": None}) == HalfCar()


# -- the registry: outputs only with a seat, usable as objectives and constraints -----------

def test_the_seat_outputs_exist_only_with_a_seat():
    seat_names = ("seat_acc", "seat_acc_wk", "floor_acc_wk", "seat_value",
                  "event_seat_acc_wk_vdv")
    assert outputs.SEAT == seat_names
    assert not set(seat_names) & set(outputs.names())
    assert set(seat_names) <= set(outputs.names(seat=True))
    assert outputs.raw_columns() == OUTPUTS and outputs.raw_columns(True) == (*OUTPUTS,
                                                                             "seat_acc")
    assert outputs.solved_columns() == outputs.solved_columns(seat=False)
    assert outputs.solved_columns(0.2, seat=True)[-3:] == ("point_acc_wk", "seat_acc_wk",
                                                          "floor_acc_wk")
    assert outputs.base_columns(["seat_value"], seat=True) == ("seat_acc_wk", "floor_acc_wk")
    assert outputs.needs_weighting(["seat_value"], seat=True)
    assert outputs.check(["seat_acc"]) == ("seat_acc",)  # the car not known yet: accepted
    with pytest.raises(InputError, match=r"seat_acc needs a car with a seat: a \[seat\] "):
        outputs.check(["seat_acc"], seat=False)
    assert outputs.unit("seat_value") == "%"
    assert statespace(CAR, DESIGN).output_labels == list(RAW7)


def test_the_seat_outputs_are_objectives_and_constraints():
    scen = lti.Scenario(road="B", speed=15.0, vehicle=CAR)
    p = DesignProblem("S1", scen, objective=lti.Objective({"seat_acc_wk": 1.0}),
                      constraints=[Constraint("seat_value", "<=", 70.0)])
    s1 = Suspension("S1")
    ev = p.evaluate(s1)
    mine, base = (lti.comfort.select_rms_batch(CAR, d, "B", 15.0, ["seat_acc_wk",
                                                                   "seat_value"])[0]
                  for d in (s1, Suspension("S0")))
    assert ev.J[0] == pytest.approx(mine[0] / base[0], rel=1e-12)  # J normalised by S0
    assert ev.values_of("seat_value")[0][0, 0] == pytest.approx(mine[1], rel=1e-12)
    assert (ev.violation[0] > 0) == (mine[1] > 70.0)
    # as a Pareto objective too (checked against the scenario's car)
    DesignProblem("S1", scen, objectives=("seat_value", "body_acc"))
    for bad in ({"objective": lti.Objective({"seat_acc": 1.0})},
                {"constraints": [Constraint("seat_value", "<=", 70.0)]},
                {"objectives": ("seat_value", "body_acc")}):
        with pytest.raises(InputError, match="needs a car with a seat"):
            DesignProblem("S1", lti.Scenario(road="B", speed=15.0), **bad)


def test_a_seat_on_some_loads_only_leaves_the_seatless_outputs_right():
    loads = [lti.LoadCase(CAR, 0.5, "driver"), lti.LoadCase(HalfCar(), 0.5, "empty")]
    scen = lti.Scenario(road="A", speed=10.0, loads=loads)
    assert not scen.seat
    with pytest.raises(InputError, match="on every load"):
        lti.evaluate("S1", scen, constraints=[Constraint("seat_acc", "<=", 1.0)])
    ev = DesignProblem("S1", scen).evaluate(Suspension("S1"))
    a = lti.evaluate("S1", scen)  # the weighted solve too
    for k, car in enumerate((CAR, HalfCar())):
        want = rms(car, Suspension("S1"), "A", 10.0)
        for name in OUTPUTS:
            assert ev.values_of(name)[0][0, k] == pytest.approx(want[name], rel=1e-12)
        wk = lti.comfort.select_rms_batch(car, Suspension("S1"), "A", 10.0, ["body_acc_wk"])
        assert a.cases[k].values["body_acc_wk"] == pytest.approx(wk[0, 0], rel=1e-12)
        assert "seat_acc" not in a.cases[k].values


def test_a_sweep_with_a_seat_lists_its_columns():
    r = lti.sweep("S1", lti.Scenario.grid(["A", "B"], [10.0], vehicle=CAR))
    assert {"seat_acc", "seat_acc_wk", "floor_acc_wk"} <= set(r.outputs)
    want = rms(CAR, Suspension("S1"), "B", 10.0)["seat_acc"]
    assert r.values[1, r.outputs.index("seat_acc")] == pytest.approx(want, rel=1e-12)


# -- modes and events -----------------------------------------------------------------------

def _hand_system(car: HalfCar, front: dict, rear: dict):
    """M, C, K of the 5 coordinates [z_v, phi, z_f, z_r, z_s] with k | c struts, written out."""
    a, b, seat = car.a, car.b, car.seat
    M = np.diag([car.body_mass, car.pitch_inertia, car.front_unsprung_mass,
                 car.rear_unsprung_mass, seat.mass + seat.driver_mass])
    gf, gr = np.array([1.0, -a, -1.0, 0, 0]), np.array([1.0, b, 0, -1.0, 0])
    gs = np.array([1.0, -seat.position, 0, 0, -1.0])  # floor minus seat
    K = (front["k"] * np.outer(gf, gf) + rear["k"] * np.outer(gr, gr)
         + seat.stiffness * np.outer(gs, gs) + np.diag([0, 0, car.front_tire_stiffness,
                                                        car.rear_tire_stiffness, 0]))
    C = (front["c"] * np.outer(gf, gf) + rear["c"] * np.outer(gr, gr)
         + seat.damping * np.outer(gs, gs))
    return M, C, K


def test_the_seat_mode_against_the_hand_written_eigenproblem():
    design = Suspension("S0")
    f, r = design.front.as_dict(), design.rear.as_dict()
    M, C, K = _hand_system(CAR, f, r)
    Mi = np.linalg.inv(M)
    lam, V = np.linalg.eig(np.block([[np.zeros((5, 5)), np.eye(5)], [-Mi @ K, -Mi @ C]]))
    up = lam.imag > 0
    lam, V = lam[up], V[:5, up]
    energy = np.diag(M)[:, None] * np.abs(V) ** 2
    shares = energy / energy.sum(axis=0)
    m = modes(CAR, design)
    assert len(m) == 5 and m.shares.shape == (5, 6)
    np.testing.assert_allclose(np.sort(m.eigenvalue.imag), np.sort(lam.imag), rtol=1e-9)
    i = int(np.argmax(shares[4]))  # the hand's mode with the seat's largest share
    j = int(np.argmin(np.abs(m.eigenvalue - lam[i])))
    assert m.kind[j] == "seat"
    assert m.kind.count("seat") == 1 and m.kind.count("bounce") == 1
    np.testing.assert_allclose(m.shares[j], shares[[0, 1, 2, 3], i].tolist()[:4]
                               + [0.0, shares[4, i]], atol=1e-9)
    assert 2.5 < m.frequency_hz[j] < 3.5  # near the cushion's own 2.9 Hz
    # without a seat the shares keep their five columns
    assert modes(HalfCar(), design).shares.shape[1] == 5


def test_an_event_with_a_seat_against_the_equations_written_out():
    """Measured: the largest error is 3.7e-5 of the peak on body_acc (as on the seatless car:
    the transient's own accuracy on this grid) and 1.8e-5 on seat_acc."""
    design, bump, speed = Suspension("S0"), Bump(0.05, 1.0), 10.0
    r = event_response(CAR, design, bump, speed, duration=2.0, weighted=True)
    assert "seat_acc" in r.outputs and "seat_acc_wk" in r.outputs
    M, C, K = _hand_system(CAR, design.front.as_dict(), design.rear.as_dict())
    Mi, tau = np.linalg.inv(M), CAR.wheelbase / speed
    kt = np.array([CAR.front_tire_stiffness, CAR.rear_tire_stiffness])

    def acc(t, y):
        road = np.array([bump.elevation(speed * t), bump.elevation(speed * (t - tau))])
        force = np.zeros(5)
        force[2:4] = kt * road
        return Mi @ (force - C @ y[5:] - K @ y[:5])

    sol = solve_ivp(lambda t, y: np.concatenate([y[5:], acc(t, y)]), (0.0, r.times[-1]),
                    np.zeros(10), method="DOP853", rtol=1e-11, atol=1e-14, t_eval=r.times,
                    max_step=0.002)
    assert sol.success, sol.message
    a = np.array([acc(t, y) for t, y in zip(sol.t, sol.y.T)])
    for name, want in (("body_acc", a[:, 0]), ("seat_acc", a[:, 4])):
        err = np.abs(r.outputs[name] - want).max() / np.abs(want).max()
        assert err < 1e-4, (name, err)
    m = lti.event_metrics(r)
    assert "seat_acc_wk" in m.weighted and "seat_acc_wk" in m.to_dict()


def test_event_outputs_of_a_seat_car_and_the_seat_vdv():
    scen = lti.Scenario(road="A", speed=10.0, vehicle=CAR,
                        events=[lti.EventCase(Bump(0.05, 2.0), 10.0)])
    a = lti.evaluate("S1", scen)
    assert a.event_values["event_seat_acc_wk_vdv"] > 0
    plain = lti.evaluate("S1", lti.Scenario(road="A", speed=10.0,
                                            events=[lti.EventCase(Bump(0.05, 2.0), 10.0)]))
    assert "event_seat_acc_wk_vdv" not in plain.event_values


def test_the_nonlinear_model_refuses_a_seat():
    from nonlinear.model import build_fluid_model

    with pytest.raises(InputError, match="the nonlinear model .* has no seat"):
        build_fluid_model(CAR, Suspension("S1"))
