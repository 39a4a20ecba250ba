"""lti.full_car: the full car's mechanics, each against an independent derivation."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from lti.errors import InputError
from lti.full_car import FULL_CAR_RANGE, FullCar
from lti.vehicle import HalfCar

CAR = FullCar(front_anti_roll_stiffness=2.0e4, rear_anti_roll_stiffness=8.0e3,
              track_front=1.55, track_rear=1.45, front_tire_damping=50.0)
KS = (21000.0, 24000.0)  # a spring at each front and each rear corner, N/m (at the wheel)


def _springs_only(car: FullCar, k_front: float, k_rear: float) -> np.ndarray:
    """The stiffness matrix the levers give: tyres, a spring per corner, the bars."""
    Kt, _ = car.tire_matrices()
    ks = (k_front, k_front, k_rear, k_rear)
    return Kt + sum(k * np.outer(g, g) for k, g in zip(ks, car.levers())) \
        + car.anti_roll_matrix()


def _lagrangian(c: FullCar, kf: float, kr: float) -> tuple[np.ndarray, np.ndarray]:
    """M and K by sympy from the energies written from the geometry alone: each corner's body
    point ``z - x phi + y theta`` for the issue's corners (x forward, y left, z up: right-handed
    pitch and roll), a spring of ``kf``/``kr`` at each wheel, each wheel on its tyre, each bar
    twisted by the roll relative to its axle; differentiated twice."""
    z, phi, th, zfl, zfr, zrl, zrr = q = sp.symbols("z phi theta z_fl z_fr z_rl z_rr")
    dq = sp.symbols("dz dphi dtheta dz_fl dz_fr dz_rl dz_rr")
    T = sp.Rational(1, 2) * (c.body_mass * dq[0] ** 2 + c.pitch_inertia * dq[1] ** 2
                             + c.roll_inertia * dq[2] ** 2
                             + c.front_unsprung_mass * (dq[3] ** 2 + dq[4] ** 2)
                             + c.rear_unsprung_mass * (dq[5] ** 2 + dq[6] ** 2))
    tf, tr = c.track_front / 2, c.track_rear / 2

    def body(x, y):
        return z - x * phi + y * th
    V = sp.Rational(1, 2) * (
        kf * ((body(c.a, tf) - zfl) ** 2 + (body(c.a, -tf) - zfr) ** 2)
        + kr * ((body(-c.b, tr) - zrl) ** 2 + (body(-c.b, -tr) - zrr) ** 2)
        + c.front_tire_stiffness * (zfl ** 2 + zfr ** 2)
        + c.rear_tire_stiffness * (zrl ** 2 + zrr ** 2)
        + c.front_anti_roll_stiffness * (th - (zfl - zfr) / c.track_front) ** 2
        + c.rear_anti_roll_stiffness * (th - (zrl - zrr) / c.track_rear) ** 2)
    return (np.array(sp.hessian(T, dq), dtype=float), np.array(sp.hessian(V, q), dtype=float))


def test_the_7_dof_matrices_against_a_lagrangian():
    """M and K of the car's pieces against :func:`_lagrangian` (the assembly of the outer
    products; the sign conventions are checked by the physics tests below)."""
    M, K = _lagrangian(CAR, *KS)
    assert CAR.mass_matrix() == pytest.approx(M, rel=1e-15, abs=0)
    assert _springs_only(CAR, *KS) == pytest.approx(K, rel=1e-12, abs=1e-9)


def _modes(M, K):
    return np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real))


def test_identical_tracks_are_the_half_car_with_half_the_body():
    """Left-right symmetric motion (``theta = 0``, left wheel = right wheel) is a subspace
    the full car keeps (``M^-1 K T = T X``), and on it the full car is the half car of lti
    with half the body mass and pitch inertia and one strut per axle: the same natural
    frequencies (1e-12), the bars idle."""
    half = HalfCar(body_mass=CAR.body_mass / 2, pitch_inertia=CAR.pitch_inertia / 2,
                   a=CAR.a, b=CAR.b, front_unsprung_mass=CAR.front_unsprung_mass,
                   rear_unsprung_mass=CAR.rear_unsprung_mass)
    T = np.zeros((7, 4))  # [z, phi, z_f, z_r] -> q
    T[0, 0] = T[1, 1] = 1.0
    T[3, 2] = T[4, 2] = T[5, 3] = T[6, 3] = 1.0
    M, K = CAR.mass_matrix(), _springs_only(CAR, *KS)
    X = np.linalg.lstsq(T, np.linalg.solve(M, K) @ T, rcond=None)[0]
    assert np.linalg.norm(T @ X - np.linalg.solve(M, K) @ T) < 1e-9 * np.linalg.norm(X)
    Kh = half.tire_matrices()[0] + sum(k * np.outer(g, g) for k, g in zip(KS, half.levers()))
    assert _modes(T.T @ M @ T, T.T @ K @ T) == pytest.approx(
        _modes(half.mass_matrix(), Kh), rel=1e-12)


def test_antisymmetric_motion_is_a_roll_plane_model_derived_by_hand():
    """Left-right antisymmetric motion (``z = phi = 0``, right wheel = -left wheel ``w``) is
    the roll-plane model written out here: per axle of track ``t`` the two springs give
    ``k (t theta/2 - w)^2``, the tyres ``k_t w^2``, the bar ``K/2 (theta - 2 w/t)^2``;
    the same stiffness matrix (1e-12) and frequencies."""
    T = np.zeros((7, 3))  # [theta, w_f, w_r] -> q
    T[2, 0] = 1.0
    T[3, 1], T[4, 1], T[5, 2], T[6, 2] = 1.0, -1.0, 1.0, -1.0
    c, (kf, kr) = CAR, KS
    K = np.zeros((3, 3))
    for j, (k, kt, K_arb, t) in enumerate(
            ((kf, c.front_tire_stiffness, c.front_anti_roll_stiffness, c.track_front),
             (kr, c.rear_tire_stiffness, c.rear_anti_roll_stiffness, c.track_rear)), start=1):
        # 2 x 1/2 k (t/2 theta - w)^2 + 2 x 1/2 k_t w^2 + 1/2 K (theta - 2 w / t)^2, twice
        # differentiated
        K[0, 0] += k * t ** 2 / 2 + K_arb
        K[0, j] = K[j, 0] = -k * t - 2 * K_arb / t
        K[j, j] += 2 * k + 2 * kt + 4 * K_arb / t ** 2
    M = np.diag([c.roll_inertia, 2 * c.front_unsprung_mass, 2 * c.rear_unsprung_mass])
    full_K = T.T @ _springs_only(CAR, *KS) @ T
    assert full_K == pytest.approx(K, rel=1e-12)
    assert _modes(T.T @ CAR.mass_matrix() @ T, full_K) == pytest.approx(_modes(M, K), rel=1e-12)


def test_the_corners_and_their_static_loads():
    """Each axle's share of the weight by the balance of moments about the other axle, half
    on each wheel (the CG on the centreline); the levers point from each wheel to its body
    corner."""
    loads = CAR.per_corner(CAR.corner_loads)
    assert loads.sum() == pytest.approx(9.80665 * CAR.body_mass, rel=1e-15)
    # moments about the rear axle: front axle load x (a + b) = m g b
    assert 2 * loads[0] * (CAR.a + CAR.b) == pytest.approx(9.80665 * CAR.body_mass * CAR.b)
    g_fl = CAR.levers()[0]
    assert list(g_fl) == [1.0, -CAR.a, CAR.track_front / 2, -1.0, 0.0, 0.0, 0.0]
    assert list(CAR.point_lever(0.3, -0.4)[:3]) == [1.0, -0.3, -0.4]


def test_a_left_wheel_bump_rolls_the_body_and_the_bar_spreads_it():
    """Physics, not the code: a static rise of the front-left road lifts the body's left side
    (positive roll), and a stiffer front bar lifts the front-right wheel more (it passes the
    load across). Static equilibrium ``K q = T_w z_w``."""
    zw = np.array([0.01, 0.0, 0.0, 0.0])
    soft = FullCar()
    q_soft = np.linalg.solve(_springs_only(soft, *KS), soft.tire_matrices()[1] @ zw)
    stiff = FullCar(front_anti_roll_stiffness=5e4)
    q_stiff = np.linalg.solve(_springs_only(stiff, *KS), stiff.tire_matrices()[1] @ zw)
    assert q_soft[2] > 0 and q_stiff[4] > q_soft[4] > 0


@pytest.mark.parametrize("kwargs, match", [
    (dict(track_front=0.0), "track_front must be"),
    (dict(track_rear=-1.5), "track_rear must be"),
    (dict(roll_inertia=0.0), "roll_inertia must be"),
    (dict(roll_inertia=float("nan")), "roll_inertia must be"),
    (dict(front_anti_roll_stiffness=-1.0), "front_anti_roll_stiffness must be"),
    (dict(track_front=200.0), "track_front must lie between 0.01 and 100 m, got 200"),
    (dict(rear_motion_ratio=0.0), "rear_motion_ratio must be"),
])
def test_hostile_parameters_are_refused_by_name(kwargs, match):
    with pytest.raises((InputError, ValueError), match=match):
        FullCar(**kwargs)


def test_a_table_with_an_unknown_key_is_refused_naming_the_keys():
    with pytest.raises(InputError, match=r"\[full_car\] has no key 'track'; the keys are "):
        FullCar.from_mapping({"track": 1.5})
    assert FullCar.from_mapping({"track_front": 1.6}).track_front == 1.6
    with pytest.raises(InputError, match=r"\[full_car\]: roll_inertia must be a number, got '1'"):
        FullCar.from_mapping({"roll_inertia": "1"})
    with pytest.raises(InputError, match=r"\[full_car\]: track_rear must lie between"):
        FullCar.from_mapping({"track_rear": 1e3})
    assert set(FULL_CAR_RANGE) <= {f for f in FullCar.__dataclass_fields__}


def _response(model, w):
    """H(jw) = C (jw I - A)^-1 E + D of a one-design model, shape (len(w), p, m)."""
    A, E, C, D = model.A[0], model.E[0], model.C[0], model.D[0]
    n = A.shape[0]
    X = np.linalg.solve(1j * w[:, None, None] * np.eye(n) - A, np.broadcast_to(E, (len(w),) +
                                                                               E.shape))
    return C @ X + D


def test_the_model_on_identical_tracks_is_the_half_cars():
    """lti.model.build_model of the full car (S3b's Table 3 values on every corner, motion
    ratios 0.8/0.9, tyre dampers, both anti-roll bars), driven by the same road under the
    left and the right wheel of each axle, against build_model of the half car with half
    the body mass and pitch inertia: heave and pitch acceleration, each corner's travel and
    tyre load equal the half car's front or rear one at 50 frequencies 0.1-100 Hz (1e-9);
    the roll acceleration vanishes (bars and all)."""
    from lti.model import build_model
    from lti.presets import LAYOUTS

    s3b = LAYOUTS["S3b"]
    common = dict(a=1.25, b=1.55, front_unsprung_mass=38.0, rear_unsprung_mass=47.0,
                  front_motion_ratio=0.8, rear_motion_ratio=0.9, front_tire_damping=120.0,
                  rear_tire_damping=90.0)
    full = FullCar(body_mass=1400.0, pitch_inertia=2300.0, front_anti_roll_stiffness=3e4,
                   rear_anti_roll_stiffness=1e4, **common)
    half = HalfCar(body_mass=700.0, pitch_inertia=1150.0, **common)
    args = (s3b.network, s3b.front.vector, s3b.network, s3b.rear.vector)
    w = 2 * np.pi * np.logspace(-1, 2, 50)
    same = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])  # (u_f, u_r) -> wheels
    Hf = _response(build_model(full, *args), w) @ same
    Hh = _response(build_model(half, *args), w)
    pairs = {0: 0, 1: 1, 3: 2, 4: 2, 5: 3, 6: 3, 7: 4, 8: 4, 9: 5, 10: 5}  # full row: half row
    for i, j in pairs.items():
        scale = np.abs(Hh[:, j]).max()
        assert np.abs(Hf[:, i] - Hh[:, j]).max() <= 1e-9 * scale, full.outputs[i]
    assert np.abs(Hf[:, 2]).max() <= 1e-9 * np.abs(Hf[:, 1]).max()  # roll_acc


def test_the_model_at_rest_on_a_one_wheel_rise_is_the_lagrangians():
    """build_model's static response (``-C A^-1 E + D``) to a 10 mm rise under the front-left
    wheel, with S0's springs and dampers and both anti-roll bars (found: the bars were left
    out of the assembled model), equals the static solution ``K q = T_w z_w`` of the
    Lagrangian's K with S0's springs (1e-9): the body rolls left-up, the travel is the
    corner's ``g . q``, and the bars change it (against the same car without them)."""
    from lti.model import build_model
    from lti.presets import LAYOUTS

    s0 = LAYOUTS["S0"]
    kf, kr = s0.front.vector[0], s0.rear.vector[0]  # k | c: the springs carry it at rest
    zw = np.array([0.01, 0.0, 0.0, 0.0])
    rolls = []
    for car in (CAR, FullCar(track_front=CAR.track_front, track_rear=CAR.track_rear)):
        m = build_model(car, s0.network, s0.front.vector, s0.network, s0.rear.vector)
        q = -np.linalg.solve(m.A[0], m.E[0] @ zw)[:7]
        _, K = _lagrangian(car, kf, kr)
        expect = np.linalg.solve(K, car.tire_matrices()[1] @ zw)
        assert q == pytest.approx(expect, rel=1e-9, abs=1e-14)
        y = m.D[0] @ zw - m.C[0] @ np.linalg.solve(m.A[0], m.E[0] @ zw)
        assert y[3:7] == pytest.approx([g @ expect for g in car.levers()], rel=1e-9)
        rolls.append(q[2])
    assert rolls[0] > 0 and rolls[1] > 0 and abs(rolls[0] - rolls[1]) > 0.05 * rolls[1]


def test_a_tyre_damper_under_an_inerter_across_a_full_cars_strut_names_its_key():
    """The refusal names the full car's key (found: it named ``tire_damping``, the quarter
    car's)."""
    from lti.model import build_model

    car = FullCar(rear_tire_damping=100.0)
    with pytest.raises(InputError, match="rear_tire_damping"):
        build_model(car, "k | c | b", [2e4, 2e3, 50.0], "k | c | b", [2e4, 2e3, 50.0])
