import numpy as np
import pytest
import sympy as sp
from conftest import dynamic_stiffness_response
from scipy.linalg import expm

from lti.model import OUTPUTS, build_model, statespace
from lti.network import Network, Strut
from lti.presets import LAYOUTS
from lti.suspension import Suspension
from lti.vehicle import HalfCar


def test_lagrange_equations_match_model():
    """Mass, damping and stiffness from Lagrange's equations (sympy) with eq (4) as printed."""
    t = sp.Symbol("t")
    zv, ph, zf, zr = (sp.Function(n)(t) for n in ("zv", "ph", "zf", "zr"))
    mv, I, mf, mr, a, b, kf, kr, cf, cr, ktf, ktr = sp.symbols(
        "mv I mf mr a b kf kr cf cr ktf ktr", positive=True)
    zvf, zvr = zv - a * ph, zv + b * ph  # eq (4)
    T = (mv * zv.diff(t) ** 2 + I * ph.diff(t) ** 2 + mf * zf.diff(t) ** 2
         + mr * zr.diff(t) ** 2) / 2
    V = (kf * (zvf - zf) ** 2 + kr * (zvr - zr) ** 2 + ktf * zf**2 + ktr * zr**2) / 2
    R = (cf * (zvf - zf).diff(t) ** 2 + cr * (zvr - zr).diff(t) ** 2) / 2  # Rayleigh
    q = [zv, ph, zf, zr]
    eqs = [sp.expand(T.diff(qi.diff(t)).diff(t) - T.diff(qi) + V.diff(qi) + R.diff(qi.diff(t)))
           for qi in q]
    dd = [qi.diff(t, 2) for qi in q]
    d1 = [qi.diff(t) for qi in q]
    Ms = sp.Matrix([[e.coeff(x) for x in dd] for e in eqs])
    Cs = sp.Matrix([[e.coeff(x) for x in d1] for e in eqs])
    Ks = sp.Matrix([[e.subs({x: 0 for x in dd + d1}).coeff(x) for x in q] for e in eqs])
    v = HalfCar()
    vals = {mv: v.body_mass, I: v.pitch_inertia, mf: v.front_unsprung_mass,
            mr: v.rear_unsprung_mass, a: v.a, b: v.b, kf: 17000, kr: 22000, cf: 2500, cr: 2000,
            ktf: v.front_tire_stiffness, ktr: v.rear_tire_stiffness}
    M, C, K = (np.array(X.subs(vals), dtype=float) for X in (Ms, Cs, Ks))
    s0 = LAYOUTS["S0"]
    m = build_model(v, s0.network, s0.front.vector, s0.network, s0.rear.vector)
    Minv = np.linalg.inv(M)
    np.testing.assert_allclose(m.A[0, 4:8, 0:4], -Minv @ K, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(m.A[0, 4:8, 4:8], -Minv @ C, rtol=1e-12, atol=1e-9)
    # and the pitch row is I phi'' = a F_f - b F_r (the sign eq 2 gets wrong)
    assert K[1, 0] == pytest.approx(-v.a * 17000 + v.b * 22000)


def test_undamped_model_conserves_energy():
    """Springs and an inerter directly across the strut: E = T + V is constant (exact expm)."""
    v = HalfCar()
    pf, pr = [15000.0, 200.0], [20000.0, 300.0]
    m = build_model(v, "k | b", pf, "k | b", pr)
    A = m.A[0]
    gf, gr = np.array([1, -v.a, -1, 0.0]), np.array([1, v.b, 0, -1.0])
    M = np.diag([v.body_mass, v.pitch_inertia, v.front_unsprung_mass, v.rear_unsprung_mass])
    M = M + pf[1] * np.outer(gf, gf) + pr[1] * np.outer(gr, gr)
    K = (pf[0] * np.outer(gf, gf) + pr[0] * np.outer(gr, gr)
         + np.diag([0, 0, v.front_tire_stiffness, v.rear_tire_stiffness]))
    x0 = np.random.default_rng(3).standard_normal(8) * 0.01

    def energy(x):
        return 0.5 * x[4:] @ M @ x[4:] + 0.5 * x[:4] @ K @ x[:4]

    E0 = energy(x0)
    for t in (0.1, 1.7, 12.3):
        assert energy(expm(A * t) @ x0) == pytest.approx(E0, rel=1e-9)
    lam = np.linalg.eigvals(A)
    assert np.abs(lam.real).max() < 1e-9 * np.abs(lam).max()


def test_undamped_network_with_internal_states_is_lossless():
    v = HalfCar()
    m = build_model(v, "k1 | (b - k2)", [1e4, 300.0, 5e3], "k1 | (b - k2)", [1e4, 300.0, 5e3])
    lam = np.linalg.eigvals(m.A[0])
    assert np.abs(lam.real).max() < 1e-9 * np.abs(lam).max()


@pytest.mark.parametrize("name", ["S0", "S1", "S2", "S3", "S3b"])
def test_any_positive_damping_is_stable(name):
    lay = LAYOUTS[name]
    rng = np.random.default_rng(11)
    n = len(lay.network.names)
    p = 10 ** rng.uniform(0, 5, size=(200, n))  # 1 .. 1e5 in every element
    q = 10 ** rng.uniform(0, 5, size=(200, n))
    m = build_model(HalfCar(), lay.network, p, lay.network, q)
    assert np.linalg.eigvals(m.A).real.max() < 0


def test_symmetric_vehicle_decouples_bounce_and_pitch():
    v = HalfCar(a=1.4, b=1.4, front_unsprung_mass=40.0, rear_unsprung_mass=40.0)
    s = LAYOUTS["S3"].front
    m = build_model(v, s.network, s.vector, s.network, s.vector)
    for w in (1.0, 8.0, 60.0):
        H = m.C[0] @ np.linalg.solve(1j * w * np.eye(m.n_states) - m.A[0], m.E[0]) + m.D[0]
        # in-phase road: no pitch; anti-phase road: no bounce
        assert abs(H[1, 0] + H[1, 1]) < 1e-12 * abs(H[1, 0])
        assert abs(H[0, 0] - H[0, 1]) < 1e-12 * abs(H[0, 0])


@pytest.mark.parametrize("expr, pf, pr", [
    ("k | c", [17000, 2500], [22000, 2000]),
    ("k | (b - c)", [1e4, 800, 1759], [1e4, 455, 1325]),
    ("k1 | (b - k2 - c)", [1e4, 343, 12469, 1737], [1e4, 445, 1000, 1588]),
    ("k1 | (b - (k2 | c))", [1e4, 343, 12469, 1737], [1e4, 445, 1000, 1588]),
    ("b | k | c", [120, 15000, 1500], [150, 20000, 1800]),  # improper: inerter across the strut
    ("(b1 - c1) | (k1 - c2) | k2", [200, 3000, 5e4, 8000, 1e4], [250, 2500, 4e4, 6000, 1.2e4]),
])
def test_state_space_matches_first_principles(expr, pf, pr):
    v = HalfCar()
    net = Network(expr)
    f = Strut(net, dict(zip(net.names, pf)))
    r = Strut(net, dict(zip(net.names, pr)))
    m = build_model(v, net, f.vector, net, r.vector)
    omega = np.array([0.5, 3.0, 12.0, 70.0, 300.0])
    ref = dynamic_stiffness_response(v, f, r, omega)
    for i, w in enumerate(omega):
        H = m.C[0] @ np.linalg.solve(1j * w * np.eye(m.n_states) - m.A[0], m.E[0]) + m.D[0]
        np.testing.assert_allclose(H, ref[i], rtol=1e-8, atol=1e-12 * np.abs(ref[i]).max())


def test_statespace_named_signals():
    lay = LAYOUTS["S2"]
    sys = statespace(HalfCar(), Suspension.of(lay.front, lay.rear))
    assert sys.input_labels == ["road_front", "road_rear"]
    assert sys.output_labels == list(OUTPUTS)
    # 12 states: 8 mechanical (z_v, phi, z_f, z_r and their velocities) plus, per axle, 2
    # for S2's (b - k2) branch, whose admittance b k2 s/(b s^2 + k2) is second order
    assert sys.nstates == 8 + 2 * 2
    # static gain: a unit road lift at both wheels lifts everything, so no travel, no tyre load
    g = sys.dcgain()
    np.testing.assert_allclose(g[2:, :].sum(axis=1), 0.0, atol=1e-9)


def test_batch_size_mismatch():
    with pytest.raises(ValueError, match="same number of designs"):
        build_model(HalfCar(), "k | c", np.ones((3, 2)), "k | c", np.ones((2, 2)))
