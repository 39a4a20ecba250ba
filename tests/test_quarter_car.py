"""The quarter car (issue 25 item 8), each number against an independent computation.

References used here, none of them ``lti``'s own arithmetic for the quantity checked:

* ``tests/quarter_reference.py``: the sympy-derived closed-form stationary variances of the
  2-DOF quarter car (``k | c`` strut, tyre spring and damper) under a white road *velocity*
  of intensity ``q``.
* Our own Lyapunov solves (``scipy.linalg.solve_continuous_lyapunov``) on the matrices of
  ``lti.statespace``: the integrator that turns a road velocity into the model's road
  elevation is put in series by hand, and the ISO 8608 shaping filter of eq (23) is
  appended by hand from its formula (pole ``2 pi n1 u``, gain ``pi n0 sqrt(2 G_q(n0) u)``,
  the lti/road.py module docstring), not through ``lti.norm``.
* Hand-written equations of motion (2x2 and 3x3 dynamic stiffness matrices, a strut's
  admittance by direct complex recursion over its network tree,
  ``conftest.tree_admittance``) solved at each frequency, and their RMS by frequency
  integration against the road PSD written from eq (22) (``conftest.frequency_rms``).
* numpy's eigenvalues of hand-written ``M``, ``K``; hand formulas of statics
  (``g = 9.80665 m/s^2``, the standard gravity of ISO 80000-3).

Each test says what independent computation it checks against.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import quarter_reference as qr
from conftest import frequency_rms, run_cli, tree_admittance
from scipy.linalg import solve_continuous_lyapunov

import lti
from lti import outputs
from lti.road import N1_RANGE
from lti.static import static_response

G = 9.80665  # standard gravity, m/s^2 (ISO 80000-3), for the hand formulas of statics
MS, MU, K, C, KT = (qr.EXAMPLE_CAR[n] for n in ("ms", "mu", "k", "c", "kt"))
S2_NET = "k1 | c | (b - k2)"
S2_VALUES = {"k1": 10000.0, "c": 1572.0, "b": 800.0, "k2": 1000.0}  # Table 3's S2, front
#: The half car's output names that a quarter car must never print (pitch, two axles).
HALF_ONLY = tuple(n for n in outputs.names(car="half")
                  if n not in outputs.names(car="quarter"))


def one(network: str, values: dict) -> lti.Suspension:
    """A design whose rear equals its front (a quarter car reads the front only)."""
    return lti.Suspension(network, front=values, rear=values)


def kc(k: float = K, c: float = C) -> lti.Suspension:
    return one("k | c", {"k": k, "c": c})


def abcd(car, design):
    s = lti.statespace(car, design)
    return [np.asarray(m, dtype=float) for m in (s.A, s.B, s.C, s.D)]


def response(A, B, C, D, w):
    """``C (j w I - A)^-1 B + D`` by a linear solve at each frequency, shape (nw, p, m)."""
    eye = np.eye(len(A))
    return np.array([C @ np.linalg.solve(1j * x * eye - A, B) + D for x in w])


def road_filter_rms(A, B, C, D, road: lti.Road, speed: float) -> np.ndarray:
    """RMS of the outputs with every road input an independent ISO 8608 road.

    Each elevation input is ``z' = -alpha z + sigma w`` with unit-intensity white ``w``,
    ``alpha = 2 pi n1 u`` and ``sigma = pi n0 sqrt(2 G_q(n0) u)`` (eq 23 with the gain of
    the lti/road.py module docstring, written here from the formula), appended by hand and
    solved with scipy's Lyapunov solver.
    """
    alpha = 2 * math.pi * road.n1 * speed
    sigma = math.pi * road.n0 * math.sqrt(2 * road.gq0 * speed)
    n, m = B.shape
    Aa = np.block([[A, B], [np.zeros((m, n)), -alpha * np.eye(m)]])
    Ba = np.vstack([np.zeros((n, m)), sigma * np.eye(m)])
    Ca = np.hstack([C, D])
    P = solve_continuous_lyapunov(Aa, -Ba @ Ba.T)
    return np.sqrt(np.diag(Ca @ P @ Ca.T))


def hand_response(car: lti.QuarterCar, network: str, values: dict, w, strut: bool = False):
    """Road elevation -> ``[body_acc, travel, tire_load(, seat_acc)]``, by hand.

    The equations of motion in ``q = [z_b, z_u(, z_s)]``, written out here: the strut's
    dynamic stiffness ``Z_s = j w Y(j w)`` (``Y`` by ``conftest.tree_admittance``), in
    series with a top mount ``Z_m = k_m + j w c_m`` (``1/Z = 1/Z_s + 1/Z_m``), acts at the
    wheel as ``r^2 Z`` (a strut moving ``r x`` with force ``F`` pushes the wheel with
    ``r F``); the tyre ``k_t + j w c_t`` to the road; a seat of mass ``m`` on a cushion
    ``k + j w c`` standing on the body.  ``strut=True`` appends the strut's own extension,
    ``r x Z_m / (Z_s + Z_m)`` (the mount takes the rest of the strut-axis travel ``r x``).
    Returns shape (nw, p) complex.
    """
    w = np.asarray(w, dtype=float)
    jw = 1j * w
    zs = jw * tree_admittance(lti.parse_network(network), values, jw)
    if car.top_mount_stiffness is None:
        z, share = zs, np.ones_like(zs)
    else:
        zm = car.top_mount_stiffness + jw * car.top_mount_damping
        z, share = zs * zm / (zs + zm), zm / (zs + zm)
    zw = car.motion_ratio ** 2 * z
    tyre = car.tire_stiffness + jw * car.tire_damping
    n = 2 if car.seat is None else 3
    Z = np.zeros((len(w), n, n), dtype=complex)
    Z[:, 0, 0] = -w**2 * car.sprung_mass + zw
    Z[:, 0, 1] = Z[:, 1, 0] = -zw
    Z[:, 1, 1] = -w**2 * car.unsprung_mass + zw + tyre
    if car.seat is not None:
        zc = car.seat.stiffness + jw * car.seat.damping
        Z[:, 0, 0] += zc
        Z[:, 0, 2] = Z[:, 2, 0] = -zc
        Z[:, 2, 2] = -w**2 * car.seat.total_mass + zc
    F = np.zeros((len(w), n), dtype=complex)
    F[:, 1] = tyre
    q = np.linalg.solve(Z, F[..., None])[..., 0]
    out = [-w**2 * q[:, 0], q[:, 0] - q[:, 1], car.tire_stiffness * (1 - q[:, 1])]
    if car.seat is not None:
        out.append(-w**2 * q[:, 2])
    if strut:
        out.append(car.motion_ratio * (q[:, 0] - q[:, 1]) * share)
    return np.stack(out, axis=1)


def hand_rms(car, network, values, road, speed, strut=False):
    """RMS of :func:`hand_response` by frequency integration (``conftest.frequency_rms``,
    composite Gauss-Legendre against eq (22)'s PSD with the n1 cut-off)."""
    def resp(w):
        h = hand_response(car, network, values, w, strut)
        return np.stack([h, np.zeros_like(h)], axis=2)
    return frequency_rms(resp, road, speed)


# -- 1. the closed form under a white road velocity -------------------------------------------

def white_velocity_variances(A, B, C, D, order: int = 1) -> np.ndarray:
    """Output variances for a white road velocity (``order=1``) or acceleration (2), q = 1.

    The model's input is the road elevation: ``G(s) = C (sI - A)^-1 B + D``.  A road
    velocity ``v`` gives the elevation ``v / s``; with ``G(0) = 0`` the pole at ``s = 0``
    cancels: ``(G(s) - G(0)) / s = C (sI - A)^-1 A^-1 B``, so the series connection is the
    strictly proper ``(A, A^-1 B, C, 0)``, and ``order = 2`` (``G'(0) = 0`` too) gives
    ``(A, A^-2 B, C, 0)``.  Lyapunov: ``A P + P A^T + B_v B_v^T = 0``, variances
    ``diag(C P C^T)``.
    """
    Ai = np.linalg.inv(A)
    # every output is zero at DC (a constant road height lifts the car rigidly) and, for a
    # k | c strut, its slope too (a constant road velocity: no force, no acceleration)
    assert np.allclose(D - C @ Ai @ B, 0.0, atol=1e-9 * np.abs(D).max())
    if order == 2:
        assert np.allclose(C @ Ai @ Ai @ B, 0.0, atol=1e-12)
    Bv = np.linalg.matrix_power(Ai, order) @ B
    P = solve_continuous_lyapunov(A, -Bv @ Bv.T)
    return np.diag(C @ P @ C.T)


@pytest.mark.parametrize("ct", [0.0, 150.0])
def test_white_velocity_input_matches_the_closed_form(ct):
    """lti.statespace + our integrator in series + our Lyapunov solve vs the sympy closed
    form of tests/quarter_reference.py (EXAMPLE_CAR, with and without tyre damping).
    Agreement measured ~1e-13; asserted 1e-9.  (The first lti.statespace call imports
    python-control, ~1.4 s of this test's time when it runs first; the test itself is
    fast.)"""
    car = lti.QuarterCar(sprung_mass=MS, unsprung_mass=MU, tire_stiffness=KT, tire_damping=ct)
    sys_ = lti.statespace(car, kc())
    assert tuple(sys_.input_labels) == ("road",)
    assert tuple(sys_.output_labels) == qr.KEYS
    got = white_velocity_variances(*abcd(car, kc()))
    ref = qr.quarter_car_variances(MS, MU, K, C, KT, ct, 1.0)
    for i, key in enumerate(qr.KEYS):
        assert got[i] == pytest.approx(ref[key], rel=1e-9), key


@pytest.mark.parametrize("ct", [0.0, 150.0])
def test_lti_exact_rms_converges_to_the_white_velocity_closed_form(ct):
    """lti.rms with the road filter's smallest cut-off against the closed form.

    The shaping filter makes the road velocity ``sigma w - alpha z``, of PSD ``q w^2 /
    (w^2 + alpha^2)``, ``q = sigma^2`` (quarter_reference.iso8608_intensity).  The deficit
    against white velocity is ``q/2pi int |V|^2 alpha^2 / (w^2 + alpha^2) dw``, ``V`` the
    road-velocity response; every ``V(0) = 0`` (k | c strut), so it is ``alpha^2`` times
    the variance under a white road *acceleration* to leading order, and never more:
    ``0 <= 1 - var/var_white <= alpha^2 R``, ``R`` = var(white acc)/var(white vel) from our
    own Lyapunov solves.  At n1 = 1e-4 cycle/m (the smallest lti.Road accepts) and
    10 m/s, ``alpha = 6.3e-3`` 1/s and the predicted deficit is 1e-7 to 1e-6 (checked to 1 %
    of itself: measured 0.9996 of the prediction); at 0.01 m/s it is ~1e-13, so the RMS^2
    equals the closed form to 1e-9.
    """
    n1 = N1_RANGE[0]
    assert n1 == 1e-4
    with pytest.raises(ValueError, match="n1 must lie between"):
        lti.Road(16e-6, n1=0.99e-4)
    road = lti.Road(16e-6, n1=n1)
    car = lti.QuarterCar(sprung_mass=MS, unsprung_mass=MU, tire_stiffness=KT, tire_damping=ct)
    mats = abcd(car, kc())
    ratio = white_velocity_variances(*mats, order=2) / white_velocity_variances(*mats)
    for speed in (10.0, 0.01):
        alpha = 2 * math.pi * n1 * speed
        q = qr.iso8608_intensity(16e-6, speed)
        ref = qr.quarter_car_variances(MS, MU, K, C, KT, ct, q)
        got = lti.rms(car, kc(), road, speed)
        for i, key in enumerate(qr.KEYS):
            deficit = 1.0 - got[key] ** 2 / ref[key]
            predicted = alpha**2 * ratio[i]
            if speed == 10.0:
                assert 0.99 * predicted < deficit < 1.001 * predicted, (key, deficit, predicted)
            else:
                assert predicted < 1e-12
                assert got[key] ** 2 == pytest.approx(ref[key], rel=1e-9), key


# -- 2. the half car decouples into two quarter cars --------------------------------------------

INSTALLED = dict(front_motion_ratio=0.7, rear_motion_ratio=0.9, front_tire_damping=100.0,
                 rear_tire_damping=150.0, front_top_mount_stiffness=3e5)


@pytest.mark.parametrize("install", [{}, INSTALLED], ids=["plain", "installed"])
def test_half_car_with_pitch_inertia_mab_is_two_quarter_cars(install):
    """A half car with ``I = m a b`` and independent road inputs against two quarter cars
    (sprung masses ``m b/(a+b)`` front, ``m a/(a+b)`` rear; each axle's unsprung mass, tyre
    and installation), S2's struts.  With ``I = m a b`` the front body point's acceleration
    ``z_v'' - a phi'' = -F_f (a+b)/(m b)`` feels the front strut only.  The half car's
    travel and tyre load come from lti.rms_batch(independent=True); its body point's
    acceleration from its statespace rows ``body_acc - a pitch_acc`` (``+ b`` at the rear)
    and our own road-filter Lyapunov solve (road_filter_rms).  Measured ~1e-13;
    asserted 1e-9."""
    m, a, b = 690.0, 1.3, 1.5
    half = lti.HalfCar(body_mass=m, pitch_inertia=m * a * b, a=a, b=b, **install)
    design = lti.Suspension("S2")
    road = lti.Road.iso("A")
    names = outputs.raw_columns(False, "half")
    hr = dict(zip(names, lti.rms_batch(half, design, road, 10.0, independent=True)[0]))
    A, B, Cm, D = abcd(half, design)
    spec = design.to_dict()
    for axle, ms, mu, lever in (("front", m * b / (a + b), 40.0, -a),
                                ("rear", m * a / (a + b), 45.0, b)):
        own = {k[len(axle) + 1:]: v for k, v in install.items() if k.startswith(axle)}
        quarter = lti.QuarterCar(sprung_mass=ms, unsprung_mass=mu, tire_stiffness=200e3, **own)
        q = lti.rms(quarter, one(spec["network"], spec[axle]), road, 10.0)
        assert q["travel"] == pytest.approx(hr[f"travel_{axle}"], rel=1e-9)
        assert q["tire_load"] == pytest.approx(hr[f"tire_load_{axle}"], rel=1e-9)
        point = road_filter_rms(A, B, (Cm[0] + lever * Cm[1])[None], (D[0] + lever * D[1])[None],
                                road, 10.0)[0]
        assert q["body_acc"] == pytest.approx(point, rel=1e-9)


# -- 3. the motion ratio ----------------------------------------------------------------------

def test_motion_ratio_equals_the_network_scaled_by_r_squared():
    """A strut at ratio r = 0.7 against the same network at r = 1 with every element times
    r^2 (the identity the issue asks for: a strut moving r x with force F pushes the wheel
    with r F, so its admittance at the wheel is r^2 Y, and r^2 times every k, c, b scales
    Y by r^2): the RMS of body_acc, travel, tire_load and the modes' frequencies and
    damping ratios, S2's network (an inerter, an internal mode).  Exact in exact
    arithmetic; asserted 1e-12 (measured ~1e-15)."""
    r = 0.7
    at_r, at_1 = lti.QuarterCar(motion_ratio=r), lti.QuarterCar()
    scaled = {k: v * r**2 for k, v in S2_VALUES.items()}
    a = lti.rms(at_r, one(S2_NET, S2_VALUES), "A", 10.0)
    b = lti.rms(at_1, one(S2_NET, scaled), "A", 10.0)
    for key in ("body_acc", "travel", "tire_load"):
        assert a[key] == pytest.approx(b[key], rel=1e-12), key
    ma, mb = lti.modes(at_r, one(S2_NET, S2_VALUES)), lti.modes(at_1, one(S2_NET, scaled))
    assert ma.kind == mb.kind and {"bounce", "wheel"} <= set(ma.kind)
    np.testing.assert_allclose(ma.omega, mb.omega, rtol=1e-12)
    np.testing.assert_allclose(ma.zeta, mb.zeta, rtol=1e-10)


def test_motion_ratio_against_the_closed_form_at_the_wheel():
    """A k | c strut at r = 0.7 with values k/r^2, c/r^2 at the strut is the closed form's
    k, c at the wheel (tests/quarter_reference.py), through lti's exact pipeline at the
    smallest n1 and speed (deficit ~1e-13, see the test above), with tyre damping 80 N s/m.
    Asserted 1e-9 on the variances (measured ~1e-12)."""
    r, ct = 0.7, 80.0
    car = lti.QuarterCar(sprung_mass=MS, unsprung_mass=MU, tire_stiffness=KT, tire_damping=ct,
                         motion_ratio=r)
    got = lti.rms(car, kc(K / r**2, C / r**2), lti.Road(16e-6, n1=N1_RANGE[0]), 0.01)
    ref = qr.quarter_car_variances(MS, MU, K, C, KT, ct, qr.iso8608_intensity(16e-6, 0.01))
    for key in qr.KEYS:
        assert got[key] ** 2 == pytest.approx(ref[key], rel=1e-9), key


def test_strut_travel_and_sag_by_hand():
    """strut_travel = r x travel (lti.evaluate's values); statics by hand formula with
    the sprung weight W = m_s g: strut load W/r, wheel rate r^2 k, sag at the wheel
    W/(r^2 k), the strut's own compression (W/r)/k."""
    r, k = 0.7, S2_VALUES["k1"]
    car = lti.QuarterCar(motion_ratio=r)
    design = one(S2_NET, S2_VALUES)
    values = lti.evaluate(design, lti.Scenario(vehicle=car)).values
    assert values["strut_travel"] == pytest.approx(r * values["travel"], rel=1e-14)
    s = static_response(car, design)
    W = car.sprung_mass * G
    assert s.sag.shape == (1,)
    assert s.strut_load[0] == pytest.approx(W / r, rel=1e-14)
    assert s.wheel_rate[0] == pytest.approx(r**2 * k, rel=1e-14)
    assert s.sag[0] == pytest.approx(W / (r**2 * k), rel=1e-14)
    assert s.strut_sag[0] == pytest.approx((W / r) / k, rel=1e-14)
    assert s.wheel_load[0] == pytest.approx(W + car.unsprung_mass * G, rel=1e-14)


# -- 4. the model against hand-written equations of motion; top mounts --------------------------

CASES = {
    "plain": (lti.QuarterCar(), S2_NET, S2_VALUES),
    "ratio+tyre damper": (lti.QuarterCar(motion_ratio=0.8, tire_damping=120.0), "k | c",
                          {"k": K, "c": C}),
    "mount spring": (lti.QuarterCar(top_mount_stiffness=5e4), S2_NET, S2_VALUES),
    "mount k|c, ratio": (lti.QuarterCar(top_mount_stiffness=2e5, top_mount_damping=400.0,
                                        motion_ratio=0.9), "k | c", {"k": K, "c": C}),
}


@pytest.mark.parametrize("case", CASES, ids=list(CASES))
def test_frequency_response_matches_the_hand_model(case):
    """lti.statespace's H(jw) (our own linear solve of its A, B, C, D) against
    hand_response's 2-DOF dynamic stiffness, 0.05-500 Hz.  Measured 2e-12; asserted
    1e-8."""
    car, net, values = CASES[case]
    w = 2 * math.pi * np.geomspace(0.05, 500.0, 120)
    got = response(*abcd(car, one(net, values)), w)[:, :, 0]
    ref = hand_response(car, net, values, w)
    np.testing.assert_allclose(got, ref, rtol=1e-8, atol=0.0)


@pytest.mark.parametrize("case", ["plain", "mount spring", "mount k|c, ratio"])
def test_rms_matches_frequency_integration_of_the_hand_model(case):
    """lti.rms against the RMS of hand_response by Gauss-Legendre frequency integration of
    ``|H|^2`` times eq (22)'s road PSD with its n1 cut-off (conftest.frequency_rms).
    Asserted 1e-7 (measured 4e-10 at worst, on travel)."""
    car, net, values = CASES[case]
    got = lti.rms(car, one(net, values), "A", 10.0)
    ref = hand_rms(car, net, values, lti.Road.iso("A"), 10.0)
    for i, key in enumerate(("body_acc", "travel", "tire_load")):
        assert got[key] == pytest.approx(ref[i], rel=1e-7), key


@pytest.mark.parametrize("net, values", [("k | c", {"k": K, "c": C}), (S2_NET, S2_VALUES)])
def test_a_stiff_top_mount_is_the_rigid_result(net, values):
    """A 1e10 N/m mount against the rigid car.  The mount changes the strut's impedance Z
    to Z k_m/(Z + k_m), relatively by |Z|/k_m: |k + j w c| / k_m < 5e-5 up to 50 Hz for these
    struts (4.7e-5 and 4.9e-5 at 50 Hz), the band that carries the RMS, so the RMS agree to
    5e-5 (measured: at most 2e-9 on body_acc, 2e-6 on travel and tire_load)."""
    stiff = lti.rms(lti.QuarterCar(top_mount_stiffness=1e10), one(net, values), "A", 10.0)
    rigid = lti.rms(lti.QuarterCar(), one(net, values), "A", 10.0)
    for key in ("body_acc", "travel", "tire_load"):
        assert stiff[key] == pytest.approx(rigid[key], rel=5e-5), key


@pytest.mark.parametrize("ratio", [1.0, 0.8])
@pytest.mark.parametrize("cm", [0.0, 300.0])
def test_a_mount_is_the_network_with_the_spring_written_in(ratio, cm):
    """QuarterCar(top_mount_stiffness=k_m[, top_mount_damping=c_m]) with S2's strut against
    the rigid-mount car with the strut ``(S2) - k3`` (``(S2) - (k3 | c3)``), k3 = k_m, c3 =
    c_m: the mount in series on the strut's axis (so, at a ratio, scaled by r^2 with the
    rest).  The statement of issue 25; asserted 1e-10 on the RMS (measured exact)."""
    mount = dict(top_mount_stiffness=5e4, top_mount_damping=cm)
    tail, extra = ("k3", {"k3": 5e4}) if cm == 0 else ("(k3 | c3)", {"k3": 5e4, "c3": cm})
    a = lti.rms(lti.QuarterCar(motion_ratio=ratio, **mount), one(S2_NET, S2_VALUES), "A", 10.0)
    b = lti.rms(lti.QuarterCar(motion_ratio=ratio), one(f"({S2_NET}) - {tail}",
                                                       {**S2_VALUES, **extra}), "A", 10.0)
    for key in ("body_acc", "travel", "tire_load"):
        assert a[key] == pytest.approx(b[key], rel=1e-10), key


def test_strut_travel_is_the_strut_and_its_mount_together():
    """``strut_travel`` is defined (lti.outputs, the issue's test) as r x the wheel travel:
    the strut and its top mount together.  With a 50 kN/m mount on a k | c strut that is
    r times the hand model's wheel travel (hand_rms, frequency integration), and more than
    the strut's own stroke ``r x Z_m / (Z_s + Z_m)`` (hand_response, strut=True: 2.06 mm
    against 3.19 mm here), which the static strut_sag is the analogue of and which is not
    an output (docs/guide/real_car.rst says so)."""
    car = lti.QuarterCar(top_mount_stiffness=5e4, motion_ratio=0.8)
    values = {"k": K, "c": C}
    got = lti.evaluate(kc(), lti.Scenario(vehicle=car)).values
    wheel = hand_rms(car, "k | c", values, lti.Road.iso("A"), 10.0)
    own = hand_rms(car, "k | c", values, lti.Road.iso("A"), 10.0, strut=True)[3]
    assert got["strut_travel"] == pytest.approx(0.8 * got["travel"], rel=1e-12)
    assert got["travel"] == pytest.approx(wheel[1], rel=1e-6)
    assert own < got["strut_travel"]


# -- 5. the seat ------------------------------------------------------------------------------

SEAT = lti.Seat(mass=15.0, stiffness=30e3, damping=600.0, position=0.0, driver_mass=75.0)


def test_seat_response_against_a_hand_3dof_model():
    """seat_acc (and the other outputs) of lti.statespace against a 3-DOF model written
    here with its matrices: q = [z_b, z_u, z_s], M = diag(m_b, m_u, m_seat),
    K = [[k + k_s, -k, -k_s], [-k, k + k_t, 0], [-k_s, 0, k_s]], C alike with c, c_t, c_s,
    road force [0, k_t + j w c_t, 0]; H(jw) by a linear solve.  Asserted 1e-8 (measured
    1e-10); and the seat's RMS against frequency integration of the hand model, 1e-7
    (measured 1e-14)."""
    ct = 120.0
    car = lti.QuarterCar(sprung_mass=MS, unsprung_mass=MU, tire_stiffness=KT, tire_damping=ct,
                         seat=SEAT)
    design = kc()
    sys_ = lti.statespace(car, design)
    assert tuple(sys_.output_labels) == ("body_acc", "travel", "tire_load", "seat_acc")
    ms_, ks, cs = SEAT.mass + SEAT.driver_mass, SEAT.stiffness, SEAT.damping
    M = np.diag([MS, MU, ms_])
    Km = np.array([[K + ks, -K, -ks], [-K, K + KT, 0.0], [-ks, 0.0, ks]])
    Cm = np.array([[C + cs, -C, -cs], [-C, C + ct, 0.0], [-cs, 0.0, cs]])
    w = 2 * math.pi * np.geomspace(0.05, 500.0, 120)
    ref = []
    for x in w:
        qv = np.linalg.solve(-x * x * M + 1j * x * Cm + Km, np.array([0.0, KT + 1j * x * ct, 0.0]))
        ref.append([-x * x * qv[0], qv[0] - qv[1], KT * (1 - qv[1]), -x * x * qv[2]])
    got = response(*abcd(car, design), w)[:, :, 0]
    np.testing.assert_allclose(got, np.array(ref), rtol=1e-8, atol=0.0)
    rms = lti.rms(car, design, "A", 10.0)
    integ = hand_rms(car, "k | c", {"k": K, "c": C}, lti.Road.iso("A"), 10.0)
    assert rms["seat_acc"] == pytest.approx(integ[3], rel=1e-7)


def test_a_stiff_seat_cushion_recovers_the_rigid_seat():
    """Cushion stiffness x f (damping x sqrt f: the same damping ratio) against a car
    without a seat whose sprung mass carries the seat's 90 kg.  The seat's transmissibility
    from the floor differs from 1 by about (w/w_s)^2, w_s = sqrt(f k_s/m_seat): its
    frequency response agrees with the rigid car's body_acc to 2 (w/w_s)^2 below w_s/5
    (measured constant 1.22), and the RMS converge like 1/f: 10.6 % off at f = 100 (the
    wheel hop at 11 Hz against a seat mode at 29 Hz), 0.088 % at f = 1e4."""
    rigid = lti.QuarterCar(sprung_mass=MS + SEAT.total_mass)
    ref_rms = lti.rms(rigid, kc(), "A", 10.0)["body_acc"]
    w = 2 * math.pi * np.geomspace(0.05, 500.0, 200)
    h_rigid = response(*abcd(rigid, kc()), w)[:, 0, 0]
    errors = []
    for f in (100.0, 1e4):
        seat = lti.Seat(mass=SEAT.mass, stiffness=SEAT.stiffness * f,
                        damping=SEAT.damping * math.sqrt(f), position=0.0,
                        driver_mass=SEAT.driver_mass)
        car = lti.QuarterCar(sprung_mass=MS, seat=seat)
        ws = math.sqrt(seat.stiffness / seat.total_mass)
        h = response(*abcd(car, kc()), w)[:, 3, 0]
        band = w < ws / 5
        assert np.all(np.abs(h[band] / h_rigid[band] - 1) < 2 * (w[band] / ws) ** 2)
        errors.append(abs(lti.rms(car, kc(), "A", 10.0)["seat_acc"] / ref_rms - 1))
    assert errors[0] < 0.15 and errors[1] < 2e-3
    assert errors[1] < errors[0] / 50  # ~1/f


# -- 6. modes ---------------------------------------------------------------------------------

def test_modes_are_the_undamped_2dof_frequencies():
    """lti.modes of a k | c strut with c = 1 N s/m (zeta ~ 2e-4; the frequencies shift by
    O(zeta^2)) against sqrt(eig(M^-1 K)) from numpy, M = diag(m_s, m_u),
    K = [[k, -k], [-k, k + k_t]].  Asserted 1e-7 (measured 5e-9); and with a seat (c_s =
    0 N s/m) against the 3-DOF eigenvalues."""
    car = lti.QuarterCar(sprung_mass=MS, unsprung_mass=MU, tire_stiffness=KT)
    m = lti.modes(car, kc(c=1.0))
    Mm, Km = np.diag([MS, MU]), np.array([[K, -K], [-K, K + KT]])
    ref = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(Mm, Km)).real))
    np.testing.assert_allclose(np.sort(m.omega), ref, rtol=1e-7)
    assert set(m.kind) == {"bounce", "wheel"}
    assert m.kind[int(np.argmin(m.omega))] == "bounce"
    assert set(m.labels) >= {"bounce", "wheel"} and not {"pitch"} & set(m.labels)
    seat = lti.Seat(mass=15.0, stiffness=30e3, damping=0.0, position=0.0, driver_mass=75.0)
    m3 = lti.modes(lti.QuarterCar(sprung_mass=MS, unsprung_mass=MU, tire_stiffness=KT,
                                  seat=seat), kc(c=1.0))
    ks, mseat = seat.stiffness, seat.total_mass
    M3 = np.diag([MS, MU, mseat])
    K3 = np.array([[K + ks, -K, -ks], [-K, K + KT, 0.0], [-ks, 0.0, ks]])
    ref3 = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M3, K3)).real))
    np.testing.assert_allclose(np.sort(m3.omega), ref3, rtol=1e-7)
    assert set(m3.kind) == {"bounce", "wheel", "seat"}


# -- 7. the objective, the baseline, design files --------------------------------------------

def test_default_objective_is_equal_weights_over_s0():
    """DesignProblem on a quarter car: n_var = the elements of one strut; J (default
    'quarter') = the mean of body_acc, travel, tire_load over S0's (the front values of
    Table 3's S0: k = 17000 N/m, c = 2500 N s/m), each RMS from lti.rms."""
    car = lti.QuarterCar(motion_ratio=0.8)
    scen = lti.Scenario(vehicle=car)
    assert lti.DesignProblem("k | c", scen).n_var == 2
    assert lti.DesignProblem(S2_NET, scen).n_var == 4
    a = lti.evaluate(kc(), scen)
    d = lti.rms(car, kc(), "A", 10.0)
    s0 = lti.rms(car, kc(17000.0, 2500.0), "A", 10.0)
    keys = ("body_acc", "travel", "tire_load")
    assert a.J == pytest.approx(sum(d[k] / s0[k] for k in keys) / 3, rel=1e-12)
    assert "equal weights on body_acc, travel, tire_load" in str(a)


def test_the_design_as_its_own_baseline_gives_one_and_files_round_trip(tmp_path):
    """J = 1 exactly with the design itself as the baseline; a design written with
    lti.write_design and read with lti.read_design gives the same values and the same J,
    bit for bit (repr-written floats)."""
    car = lti.QuarterCar(motion_ratio=0.9, tire_damping=50.0, top_mount_stiffness=2e5)
    scen = lti.Scenario(vehicle=car)
    design = one(S2_NET, {"k1": 12000.0, "c": 1888.123456789, "b": 321.0, "k2": 1500.0})
    assert lti.evaluate(design, scen, baseline=design).J == 1.0
    path = tmp_path / "d.toml"
    lti.write_design(path, design)
    back = lti.read_design(path)
    assert back.front.as_dict() == design.front.as_dict()
    assert lti.evaluate(back, scen).J == lti.evaluate(design, scen).J
    assert lti.evaluate(design, scen, baseline=back).J == 1.0


# -- 8. hostile input -------------------------------------------------------------------------

def _qc(**kw):
    return lambda: lti.QuarterCar(**kw)


HOSTILE = [
    (_qc(sprung_mass=0.0), ValueError, r"sprung_mass must be a positive finite number, got 0"),
    (_qc(sprung_mass=-300.0), ValueError, r"sprung_mass must be a positive"),
    (_qc(unsprung_mass=0.0), ValueError, r"unsprung_mass must be a positive"),
    (_qc(unsprung_mass=-40.0), ValueError, r"unsprung_mass must be a positive"),
    (_qc(tire_stiffness=0.0), ValueError, r"tire_stiffness must be a positive"),
    (_qc(motion_ratio=-1.0), ValueError, r"motion_ratio must be a positive finite number"),
    (_qc(motion_ratio=0.0), ValueError, r"motion_ratio must be a positive finite number"),
    (_qc(motion_ratio=20.0), ValueError, r"motion_ratio must lie between 0.1 and 10"),
    (_qc(tire_damping=-1.0), ValueError, r"tire_damping must be a non-negative"),
    (_qc(sprung_mass=float("nan")), ValueError, r"sprung_mass must be a positive finite"),
    (_qc(sprung_mass="369"), TypeError, r"sprung_mass"),
    (_qc(top_mount_damping=100.0), ValueError, r"top_mount_damping needs top_mount_stiffness"),
    (_qc(top_mount_stiffness=-1.0), ValueError, r"top_mount_stiffness must be a positive"),
    (_qc(seat=lti.Seat(15.0, 3e4, 600.0, 0.3)), ValueError,
     r"seat.position must be 0 on a quarter car.*got 0.3 m"),
    (_qc(seat={"mass": 15.0}), TypeError, r"seat must be a Seat or None"),
    (lambda: lti.Scenario(point=0.3, vehicle=lti.QuarterCar()), ValueError,
     r"point is a body point of the half car.*got 0.3"),
    (lambda: lti.evaluate("S0", lti.Scenario(vehicle=lti.QuarterCar()), objective="eq24"),
     ValueError, r"objective eq24 weighs the half car's outputs"),
    (lambda: lti.DesignProblem("k | c", lti.Scenario(vehicle=lti.QuarterCar()),
                               objective="eq24"), ValueError, r"objective eq24"),
]


@pytest.mark.parametrize("make, exc, match", HOSTILE)
def test_hostile_arguments_are_refused_naming_the_parameter(make, exc, match):
    with pytest.raises(exc, match=match):
        make()


FILES = [
    ("[quarter_car]\nsprung_mass = 300.0\n[vehicle]\nbody_mass = 600.0\n",
     r"holds one \[quarter_car\] table.*found 'vehicle'"),
    ("[quarter_car]\nsprung_mas = 300.0\n", r"\[quarter_car\]: unknown key 'sprung_mas'"),
    ("[quarter_car]\nsprung_mass = 'heavy'\n", r"sprung_mass must be a number, got 'heavy'"),
    ("[quarter_car]\nsprung_mass = true\n", r"sprung_mass must be a number, got True"),
    ("[quarter_car]\nsprung_mass = 0\n", r"sprung_mass must be a positive finite number"),
    ("[quarter_car]\nunsprung_mass = -40.0\n", r"unsprung_mass must be a positive"),
    ("[quarter_car]\nmotion_ratio = -1\n", r"motion_ratio must be a positive"),
    ("[quarter_car]\ntire_damping = -1\n", r"tire_damping must be a non-negative"),
    ("[quarter_car]\ntop_mount_damping = 100.0\n", r"top_mount_damping needs top_mount_stiff"),
    ("[quarter_car]\nseat = 1\n", r"the seat is a table of its own, \[seat\]"),
    ("[quarter_car]\n[seat]\nmass = 15.0\nstiffness = 3e4\ndamping = 600.0\nposition = 0.3\n",
     r"seat.position must be 0 on a quarter car"),
    ("[quarter_car]\n[seat]\nmass = 15.0\nstiffness = 3e4\n", r"the seat needs damping"),
    ("[quarter_car]\n[seat]\nmass = 15.0\nstiffness = 3e4\ndamping = 600.0\ncolour = 1\n",
     r"unknown seat key 'colour'"),
]


@pytest.mark.parametrize("text, match", FILES)
def test_hostile_vehicle_files_are_refused_naming_the_key(tmp_path, text, match):
    path = tmp_path / "car.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        lti.read_vehicle(path)


def test_a_quarter_car_file_reads_every_key_and_a_seat_without_position(tmp_path):
    """Every [quarter_car] key reaches the car; a [seat] without position stands at 0."""
    path = tmp_path / "car.toml"
    path.write_text("[quarter_car]\nsprung_mass = 300.0\nunsprung_mass = 35.0\n"
                    "tire_stiffness = 250e3\ntire_damping = 50.0\nmotion_ratio = 0.8\n"
                    "top_mount_stiffness = 1e5\ntop_mount_damping = 100.0\n"
                    "[seat]\nmass = 15.0\nstiffness = 3e4\ndamping = 600.0\n")
    car = lti.read_vehicle(path)
    assert car == lti.QuarterCar(300.0, 35.0, 250e3, 50.0, 0.8, 1e5, 100.0,
                                 lti.Seat(15.0, 3e4, 600.0, 0.0))


@pytest.mark.parametrize("seat", ["mass = 15.0\nstiffness = 3e4\n",
                                  "mass = 15.0\nstiffness = 3e4\ndamping = 600.0\ncolour = 1\n"])
def test_seat_errors_of_a_quarter_car_file_name_the_seat_table(tmp_path, seat):
    path = tmp_path / "car.toml"
    path.write_text(f"[quarter_car]\n[seat]\n{seat}")
    with pytest.raises(ValueError) as e:
        lti.read_vehicle(path)
    assert "[seat]" in str(e.value) and "[quarter_car]" not in str(e.value), str(e.value)


# -- 9. the command line ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def qfile(tmp_path_factory):
    path = tmp_path_factory.mktemp("quarter") / "quarter.toml"
    path.write_text(f"[quarter_car]\nsprung_mass = {MS!r}\nunsprung_mass = {MU!r}\n"
                    f"tire_stiffness = {KT!r}\n")
    return str(path)


CLI_BAD = [
    (["check", "--layout", "S0", "--rear", "k=20000"], "--rear: a quarter car has one strut"),
    (["optimize", "--layout", "k | c", "--rear", "k=20000,c=1000"], "--rear"),
    (["check", "--layout", "S0", "--objective", "eq24"], "objective eq24 weighs the half car"),
    (["optimize", "--layout", "S0", "--objective", "eq24"], "objective eq24"),
    (["check", "--layout", "S0", "--point", "0.3"], "point is a body point of the half car"),
    (["simulate", "--layout", "S0", "--duration", "1", "--damper-asymmetry", "2"],
     "are the half car's so far"),
    (["check", "--layout", "S2", "--fluid", "geometry"], "are the half car's so far"),
    (["design-inerter", "--objective", "quarter", "--particles", "4", "--iterations", "2"],
     "are the half car's so far"),
    (["optimize", "--layout", "S0", "--same-front-rear"], "same_front_rear: a quarter car"),
    (["bode", "--layout", "S0", "--outputs", "pitch_acc", "--out", "x.png"],
     "--outputs: unknown output 'pitch_acc'"),
]


@pytest.mark.parametrize("argv, message", CLI_BAD)
def test_cli_refusals_exit_2_with_one_line(capsys, qfile, argv, message):
    code, out, err = run_cli(capsys, *argv, "--vehicle", qfile)
    assert code == 2
    assert message in err, err
    assert err.count("\n") == 1 and err.startswith("halfcar: error: "), err
    assert "Traceback" not in err


def test_a_lifted_wheel_says_no_flight_simulator_takes_a_quarter_car(capsys, qfile):
    """The event table's note and the optimum's event lines say that the flight's simulator
    is the half and the full car's only (lti.event_metrics.flight_simulated)."""
    bump = ("--event", "bump:height=0.1,length=0.5", "--speed", "15")
    code, out, err = run_cli(capsys, "event", "--vehicle", qfile, "--layout", "S0", *bump)
    assert code == 0, err
    assert "the wheel(s) leave the road" in out
    assert "the simulator of the flight is the half and the full car's without a seat (none " \
        "for this car yet)" in out and "simulates the flight" not in out
    code, out, err = run_cli(capsys, "optimize", "--vehicle", qfile, "--layout", "S0", *bump,
                             "--particles", "4", "--iterations", "2")
    assert code == 0, err
    assert "(the flight's simulator is the half and the full car's without a seat: none for " \
        "this car yet)" in out


def test_design_inerter_refuses_a_quarter_car_for_what_it_is(capsys, qfile):
    code, _, err = run_cli(capsys, "design-inerter", "--vehicle", qfile)
    assert code == 2
    assert "device design" in err and "are the half car's so far" in err, err


def _no_half_car_names(text: str, skip: tuple[str, ...] = ()) -> None:
    found = [n for n in HALF_ONLY if n not in skip and re.search(rf"\b{n}\b", text)]
    assert not found, found


FAST = ("--particles", "6", "--iterations", "3", "--seed", "1")
COMMANDS = {
    "check": ["check", "--layout", "S2"],
    "optimize": ["optimize", "--layout", "k | c", "--restarts", "1", *FAST],
    "sweep": ["sweep", "--layout", "S2", "--roads", "A,B", "--speeds", "10,20"],
    "catalogue": ["catalogue", "--max-elements", "2", "--restarts", "1", *FAST],
    "pareto": ["pareto", "--layout", "k | c", "--objectives", "body_acc,travel", *FAST],
}


@pytest.mark.parametrize("command", COMMANDS)
def test_cli_commands_run_and_say_only_quarter_car_names(capsys, qfile, command):
    """Each command on a [quarter_car] file exits 0, its text and JSON name only the
    quarter car's outputs (none of pitch_acc, travel_rear, ...), and the JSON's RMS values
    are lti.rms's for the design it reports."""
    argv = [*COMMANDS[command], "--vehicle", qfile]
    code, text, err = run_cli(capsys, *argv)
    assert code == 0, err
    _no_half_car_names(text)
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    _no_half_car_names(out)
    d = json.loads(out)
    if command == "check":
        ref = lti.rms(lti.read_vehicle(qfile), lti.Suspension("S2"), "A", 10.0)
        for key in ("body_acc", "travel", "tire_load"):
            assert d[key] == pytest.approx(ref[key], rel=1e-12)
        assert "rear" not in d["inputs"]
    if command == "optimize":
        ref = lti.rms(lti.read_vehicle(qfile), kc(**d["front"]), "A", 10.0)
        assert d["rms"]["body_acc"] == pytest.approx(ref["body_acc"], rel=1e-9)


def test_cli_check_text_names_no_output_the_quarter_car_refuses(capsys, qfile):
    code, text, _ = run_cli(capsys, "check", "--layout", "S2", "--vehicle", qfile)
    assert code == 0
    assert "body_damping_ratio" in text  # the text names it, so it is an output ...
    code, out, err = run_cli(capsys, "check", "--layout", "S2", "--vehicle", qfile,
                             "--limit", "body_damping_ratio>=0.2")
    assert code in (0, 1), err  # ... that a quarter car's constraint may bound
    assert "constraint body_damping_ratio >= 0.2" in out
    _no_half_car_names(text)


@pytest.mark.parametrize("command", ["sweep", "catalogue", "pareto"])
def test_cli_json_of_a_quarter_car_has_no_rear_strut(capsys, qfile, command):
    code, out, _ = run_cli(capsys, *COMMANDS[command], "--vehicle", qfile, "--json")
    assert code == 0
    assert not re.search(r'"rear"', out)


@pytest.mark.parametrize("command", ["sweep", "pareto"])
def test_cli_csv_of_a_quarter_car_has_no_rear_strut(capsys, qfile, tmp_path, command):
    path = tmp_path / "out.csv"
    code, _, err = run_cli(capsys, *COMMANDS[command], "--vehicle", qfile, "--csv", str(path))
    assert code == 0, err
    assert not re.search(r"\brear\b", path.read_text())


def test_cli_baseline_line_of_a_quarter_car_has_no_rear(capsys, qfile, tmp_path):
    path = tmp_path / "d.toml"
    lti.write_design(path, kc())
    code, out, _ = run_cli(capsys, "check", "--layout", "k | c", "--front", f"k={K},c={C}",
                           "--vehicle", qfile, "--baseline", str(path))
    assert code == 0
    assert not re.search(r"\brear\b", out), out


def test_cli_strut_is_an_alias_of_front_and_baseline_and_design_files(capsys, qfile, tmp_path):
    """--strut gives the same JSON as --front; --baseline the design's own file gives J = 1
    exactly; check --design FILE gives the J of the same values typed in, exactly, and
    optimize --save writes a file whose check reproduces optimize's printed J."""
    values = f"k={K!r},c={C!r}"
    base = ["check", "--layout", "k | c", "--vehicle", qfile, "--json"]
    _, by_front, _ = run_cli(capsys, *base, "--front", values)
    _, by_strut, _ = run_cli(capsys, *base, "--strut", values)
    assert json.loads(by_front) == json.loads(by_strut)
    path = tmp_path / "d.toml"
    lti.write_design(path, kc())
    _, own, _ = run_cli(capsys, *base, "--front", values, "--baseline", str(path))
    assert json.loads(own)["J"] == 1.0
    code, by_file, err = run_cli(capsys, "check", "--design", str(path), "--vehicle", qfile,
                                 "--json")
    assert code == 0, err
    assert json.loads(by_file)["J"] == json.loads(by_front)["J"]
    saved = tmp_path / "saved.toml"
    code, text, err = run_cli(capsys, "optimize", "--layout", "k | c", "--restarts", "1", *FAST,
                              "--vehicle", qfile, "--save", str(saved))
    assert code == 0, err
    printed = re.search(r"J \(normalised so S0 = 1\): (\S+)", text).group(1)
    _, again, _ = run_cli(capsys, "check", "--design", str(saved), "--vehicle", qfile)
    assert re.search(r"normalised so S0 = 1\): (\S+)", again).group(1) == printed


def test_cli_psd_csv_is_the_hand_models_psd(capsys, qfile, tmp_path):
    """psd --out FILE.csv on a quarter car: the columns are the quarter car's outputs and
    each value is |H(j 2 pi f)|^2 G(f), H from hand_response and G the one-sided temporal
    road PSD per Hz, G_q(n0) n0^2 / (n^2 + n1^2) / u at n = f/u (eq 22 with the cut-off),
    to the 8 printed digits (asserted 1e-6; measured: median 2e-8)."""
    path = tmp_path / "psd.csv"
    code, _, err = run_cli(capsys, "psd", "--layout", "S2", "--vehicle", qfile,
                           "--out", str(path))
    assert code == 0, err
    lines = path.read_text().splitlines()
    assert lines[1] == "frequency,body_acc,travel,tire_load,body_acc_wk"
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[3:]])
    f = rows[::25, 0]
    road, u = lti.Road.iso("A"), 10.0
    n = f / u
    g = road.gq0 * road.n0**2 / (n**2 + road.n1**2) / u
    h = hand_response(lti.read_vehicle(qfile), S2_NET, S2_VALUES, 2 * math.pi * f)
    ref = np.abs(h) ** 2 * g[:, None]
    # near an antiresonance of travel (1e-12 against a peak of 1e-8 m^2/Hz) both sides lose
    # digits to cancellation: 1e-9 of each column's largest value besides the 1e-6
    err = np.abs(rows[::25, 1:4] - ref)
    assert np.all(err <= 1e-6 * ref + 1e-9 * ref.max(axis=0)), err / ref


def test_cli_bode_figure(capsys, qfile, tmp_path):
    """bode --out FILE.png on a quarter car exits 0 and writes a figure (~0.6 s)."""
    out = tmp_path / "bode.png"
    code, text, err = run_cli(capsys, "bode", "--layout", "S2", "--vehicle", qfile,
                              "--out", str(out))
    assert code == 0, err
    assert out.stat().st_size > 10_000
    _no_half_car_names(text)


@pytest.mark.slow  # two more matplotlib figures, two layouts overlaid: ~1.5 s on this machine
def test_cli_bode_of_two_layouts_and_psd_figures(capsys, qfile, tmp_path):
    for argv in (["bode", "--layout", "S0,S2"], ["psd", "--layout", "S2", "--strut",
                                                 "k1=12000"]):
        out = tmp_path / f"{argv[0]}.png"
        code, text, err = run_cli(capsys, *argv, "--vehicle", qfile, "--out", str(out))
        assert code == 0, err
        assert out.stat().st_size > 10_000
        _no_half_car_names(text)


# -- 10. the nonlinear simulator ----------------------------------------------------------------

def test_simulated_quarter_car_is_the_decoupled_half_cars_front_corner():
    """The simulator (fluid inerters, eqs 14 and 21 from b, f0 = 30 N) on a quarter car
    against a half car with pitch_inertia = m a b and independent inputs, whose front corner
    is that quarter car (the body is two point masses: nothing of the rear reaches the
    front, nonlinear forces included) and whose front road is the same stream for the same
    seed: the time histories agree sample by sample (measured 5e-14 relative; asserted
    1e-9), the quarter car's body acceleration with the half car's front body point
    ``z_v'' - a phi''``."""
    from nonlinear.sim_check import simulate_design

    m, a, b = 690.0, 1.3, 1.5
    half = lti.HalfCar(pitch_inertia=m * a * b)
    quarter = lti.QuarterCar(sprung_mass=m * b / (a + b), unsprung_mass=40.0)
    run = dict(duration=2.0, seed=3, samples=True, dt=2e-3)
    q = simulate_design("S1", lti.Scenario(vehicle=quarter), **run)
    h = simulate_design("S1", lti.Scenario(vehicle=half, independent=True), **run)
    Q, H = q.samples(), h.samples()
    assert list(Q) == ["t", "body_acc", "travel", "tire_load", "road"]
    pairs = [(Q["travel"], H["travel_front"]), (Q["tire_load"], H["tire_load_front"]),
             (Q["road"], H["road_front"]), (Q["body_acc"], H["body_acc"] - a * H["pitch_acc"])]
    for got, ref in pairs:
        assert np.max(np.abs(got - ref)) <= 1e-9 * np.max(np.abs(ref))
    assert set(q.rms) == {"body_acc", "travel", "tire_load"}
    assert "rear" not in str(q) and "pitch" not in str(q)


def test_simulated_linear_quarter_car_within_its_interval_of_the_exact_rms():
    """With ideal inerters (c1 = c2 = f0 = 0: the linear model) the simulated RMS of every
    output lies within 4 of its 95 % half-widths (absolute: m/s^2, m, N) of lti's exact RMS
    (Lyapunov): the simulator's own statistics, checked against the exact linear answer."""
    from nonlinear.fluid_inerter import FluidParams
    from nonlinear.sim_check import simulate_design

    car = lti.QuarterCar()
    r = simulate_design("S1", lti.Scenario(vehicle=car), fluid=FluidParams(0.0, 0.0, 0.0),
                        duration=60.0, seed=1)
    exact = lti.rms(car, lti.Suspension("S1"), "A", 10.0)
    for k, v in exact.items():
        assert abs(r.rms[k] - v) <= 4 * r.ci95[k], (k, r.rms[k], v, r.ci95[k])


def test_cli_simulate_a_quarter_car(capsys, qfile, tmp_path):
    """``simulate --out run.csv`` on a quarter car: its own columns, its own outputs."""
    out = tmp_path / "run.csv"
    code, text, err = run_cli(capsys, "simulate", "--layout", "S1", "--vehicle", qfile,
                              "--duration", "2", "--out", str(out))
    assert code == 0, err
    _no_half_car_names(text)
    rows = [line for line in out.read_text().splitlines() if not line.startswith("#")]
    assert rows[0] == "t,body_acc,travel,tire_load,road" and rows[1] == "s,m/s^2,m,N,m"
    for argv in (["--damper-asymmetry", "2"], ["--fluid", "c1=1,c2=1"]):
        cmd = "simulate" if argv[0].startswith("--damper") else "check"
        code, _, err = run_cli(capsys, cmd, "--layout", "S1", "--vehicle", qfile, *argv)
        assert code == 2 and "are the half car's so far" in err


# -- 11. what a first try of the quarter car found (a review as a new user) ------------------

def test_profile_loads_change_a_quarter_car_by_its_own_keys(tmp_path, capsys, qfile):
    """A profile file's ``[[load]]`` tables change the quarter car with its keys (a laden
    corner's ``sprung_mass``); a half-car key there is refused naming it."""
    from lti.profile import read_profile

    prof = tmp_path / "p.toml"
    prof.write_text('[[condition]]\nroad = "A"\nspeed = 10.0\n[[load]]\nname = "laden"\n'
                    "sprung_mass = 450.0\n")
    conds, loads = read_profile(prof, lti.QuarterCar())
    assert loads[0].vehicle == lti.QuarterCar(sprung_mass=450.0)
    code, out, err = run_cli(capsys, "sweep", "--layout", "S1", "--vehicle", qfile,
                             "--profile", str(prof))
    assert code == 0, err
    assert "laden" in out
    prof.write_text('[[condition]]\nroad = "A"\nspeed = 10.0\n[[load]]\nbody_mass = 800.0\n')
    with pytest.raises(ValueError, match="unknown key 'body_mass'"):
        read_profile(prof, lti.QuarterCar())


def test_comfort_and_the_axle_aggregates_on_a_quarter_car():
    """``comfort_av`` of a quarter car is its ``body_acc_wk`` (k_z = 1, no pitch: ISO 2631-1
    8.2 with one axis), and ``travel_max``/``tire_load_max`` its one axle's values: the
    named objective ``comfort`` and pareto's default objectives work on it."""
    car = lti.QuarterCar()
    a = lti.evaluate(kc(), lti.Scenario(vehicle=car), objective="comfort")
    p = lti.DesignProblem("k | c", lti.Scenario(vehicle=car),
                          objectives=("comfort_av", "travel_max", "tire_load_max"))
    ev = p.evaluate(kc())
    got = dict(zip(p.outputs, ev.values[0, 0]))
    assert got["comfort_av"] == pytest.approx(a.values["body_acc_wk"], rel=1e-14)
    assert got["travel_max"] == a.values["travel"] and got["tire_load_max"] == a.values[
        "tire_load"]


def test_a_quarter_car_design_file_is_one_strut(tmp_path, capsys, qfile):
    """A quarter car reads ``[design.front]``; ``[design.rear]`` may be left out and, if
    given, must equal it (a different rear was ignored without a word)."""
    d = tmp_path / "d.toml"
    d.write_text('[design]\nlayout = "k | c"\n[design.front]\nk = 20000.0\nc = 1500.0\n')
    assert lti.read_design(d, one_strut=True).rear.as_dict() == {"k": 2e4, "c": 1500.0}
    code, out, err = run_cli(capsys, "check", "--vehicle", qfile, "--design", str(d))
    assert code == 0, err
    d.write_text('[design]\nlayout = "S0"\n[design.rear]\nk = 20000.0\n')
    code, out, err = run_cli(capsys, "check", "--vehicle", qfile, "--design", str(d))
    assert code == 2 and "[design.rear] differs" in err


def test_half_car_options_a_quarter_car_cannot_take_are_refused(capsys, qfile):
    """``rear.*`` bounds and independent inputs mean nothing on one strut and one wheel."""
    with pytest.raises(ValueError, match="bounds: a quarter car has one strut, got 'rear.c'"):
        lti.DesignProblem("k | c", lti.Scenario(vehicle=lti.QuarterCar()),
                          bounds={"rear.c": (100.0, 900.0)})
    with pytest.raises(ValueError, match="independent=True is the half car's"):
        lti.Scenario(vehicle=lti.QuarterCar(), independent=True)
    code, _, err = run_cli(capsys, "check", "--layout", "S0", "--vehicle", qfile,
                           "--independent")
    assert code == 2 and "a quarter car has one" in err


def test_check_with_an_event_shows_the_quarter_cars_event_outputs(capsys, qfile):
    code, out, err = run_cli(capsys, "check", "--layout", "S1", "--vehicle", qfile,
                             "--event", "bump:height=0.05,length=1")
    assert code == 0, err
    for name in ("event_compression", "event_extension", "event_wheel_load_min",
                 "event_unload_ratio"):
        assert re.search(rf"^  {name} ", out, re.M), name
    _no_half_car_names(out)


def test_the_quarter_car_file_reads_back_and_its_seat_template_works(tmp_path):
    """``halfcar vehicle --quarter``'s text (``QuarterCar.to_toml``) reads back as the car,
    with and without a seat; uncommenting its seat template gives a car with that seat."""
    seat = lti.Seat(mass=15.0, stiffness=3e4, damping=600.0, position=0.0, driver_mass=75.0)
    for car in (lti.QuarterCar(), lti.QuarterCar(motion_ratio=0.7, top_mount_stiffness=1e6,
                                                 seat=seat)):
        f = tmp_path / "q.toml"
        f.write_text(car.to_toml())
        assert lti.read_vehicle(f) == car
    text = lti.QuarterCar().to_toml()
    f.write_text(re.sub(r"^# (\[seat\]|\w+ = [\d.]+  #)", r"\1", text, flags=re.M))
    assert lti.read_vehicle(f).seat == seat
