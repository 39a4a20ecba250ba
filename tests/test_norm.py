"""Exact RMS (Lyapunov with exact delay) against independent computations."""

import math

import control
import numpy as np
import pytest
from conftest import (
    dynamic_stiffness_response,
    frequency_rms,
    gauss_nodes,
    random_network,
    random_values,
    road_psd_two_sided,
    tree_response,
)
from scipy.linalg import expm

import lti.norm as norm
from lti.model import OUTPUTS, build_model
from lti.network import Network, Strut
from lti.norm import UnstableDesignError, augment, rms, rms_batch
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar


def frequency_integral(vehicle, front, rear, road, speed, delayed, panels=256):
    """RMS by integration over frequency of the first-principles response (conftest)."""
    tau = vehicle.wheelbase / speed if delayed else None
    return frequency_rms(lambda w: dynamic_stiffness_response(vehicle, front, rear, w), road,
                         speed, tau, panels)


@pytest.mark.parametrize("name", ["S0", "S1", "S3b"])
@pytest.mark.parametrize("delayed", [True, False])
def test_lyapunov_equals_frequency_integration(name, delayed):
    v, lay, road, u = HalfCar(), LAYOUTS[name], Road.iso("A"), 10.0
    exact = rms(v, Suspension.of(lay.front, lay.rear), road, u, independent=not delayed)
    ref = frequency_integral(v, lay.front, lay.rear, road, u, delayed)
    # the quadrature itself has converged: half the panels changes nothing at this level
    coarse = frequency_integral(v, lay.front, lay.rear, road, u, delayed, panels=128)
    np.testing.assert_allclose(coarse, ref, rtol=1e-9)
    np.testing.assert_allclose([exact[k] for k in OUTPUTS], ref, rtol=1e-6)


def _h2(sys):
    return float(control.system_norm(sys, p=2))


@pytest.mark.parametrize("name", ["S0", "S2", "S3"])
def test_system_norm_agrees_without_delay(name):
    v, lay, road, u = HalfCar(), LAYOUTS[name], Road.iso("C"), 20.0
    m = build_model(v, lay.network, lay.front.vector, lay.network, lay.rear.vector)
    A, B1, B2, C, tau = augment(m, road, u, v.wheelbase)
    # independent inputs: the H2 norm of the two-input system
    ind = rms(v, Suspension.of(lay.front, lay.rear), road, u, independent=True)
    for i, k in enumerate(OUTPUTS):
        sys = control.ss(A[0], np.column_stack([B1, B2]), C[0, i : i + 1], 0)
        assert ind[k] == pytest.approx(_h2(sys), rel=1e-9)
    # zero delay: both wheels see w(t).  Our delayed formula at tau = 0 against the H2 norm of
    # the system with one road filter feeding both wheels (a second, identical filter state
    # would be uncontrollable and trips system_norm's Gramian check)
    var0 = norm.output_variances(m.A, m.E, m.C, m.D, road, u, 0.0)
    n = m.n_states
    A1 = np.zeros((n + 1, n + 1))
    A1[:n, :n], A1[:n, n], A1[n, n] = m.A[0], m.E[0].sum(axis=1), -road.pole(u)
    B = np.zeros((n + 1, 1))
    B[n, 0] = road.gain(u)
    C1 = np.column_stack([m.C[0], m.D[0].sum(axis=1)])
    for i in range(6):
        sys = control.ss(A1, B, C1[i : i + 1], 0)
        assert math.sqrt(var0[0, i]) == pytest.approx(_h2(sys), rel=1e-9)


def quarter_car_variances(ms, mu, k, c, kt, gq0, n0, u):
    """Closed form for the quarter car S0 on a white-velocity road (W = 2, n1 -> 0).

    The road velocity has the two-sided PSD pi G_q(n0) n0^2 u (rad/s), so each variance is
    2 pi S I_n, with I_n the classical table integral (James, Nichols & Phillips 1947)
    (1/2pi) int |B(jw)|^2/|A(jw)|^2 dw for A(s) = ms mu s^4 + c (ms+mu) s^3 +
    (k ms + k mu + kt ms) s^2 + c kt s + k kt, coefficients ascending a0..a4.
    """
    a0, a1, a2, a3, a4 = k * kt, c * kt, k * (ms + mu) + kt * ms, c * (ms + mu), ms * mu

    def I4(b0, b1, b2, b3):
        num = (b3**2 * (-(a0**2) * a3 + a0 * a1 * a2) + (b2**2 - 2 * b1 * b3) * a0 * a1 * a4
               + (b1**2 - 2 * b0 * b2) * a0 * a3 * a4 + b0**2 * (-a1 * a4**2 + a2 * a3 * a4))
        return num / (2 * a0 * a4 * (-a0 * a3**2 - a1**2 * a4 + a1 * a2 * a3))

    S = math.pi * gq0 * n0**2 * u
    scale = 2 * math.pi * S
    acc = scale * I4(0, kt * k, kt * c, 0)  # s kt (c s + k) / A
    travel = scale * I4(0, -ms * kt, 0, 0)  # -ms kt s / A
    tyre = scale * kt**2 * I4(0, k * (ms + mu), c * (ms + mu), ms * mu)  # kt * tyre deflection
    return acc, travel, tyre


def test_quarter_car_reduction_matches_closed_form():
    """With I = m a b the half-car splits into two quarter cars (sprung m b/L and m a/L)."""
    base = HalfCar()
    L = base.wheelbase
    v = HalfCar(pitch_inertia=base.body_mass * base.a * base.b)
    road = Road(16e-6, n1=1e-4)  # n1 -> 0 (the smallest n1 accepted): white-velocity road
    u = 10.0
    s0 = LAYOUTS["S0"]
    r = rms(v, Suspension.of(s0.front, s0.rear), road, u, independent=True)
    kf, cf = s0.front.as_dict().values()
    kr, cr = s0.rear.as_dict().values()
    af, tf, lf = quarter_car_variances(v.body_mass * v.b / L, v.front_unsprung_mass, kf, cf,
                                       v.front_tire_stiffness, road.gq0, road.n0, u)
    ar, tr, lr = quarter_car_variances(v.body_mass * v.a / L, v.rear_unsprung_mass, kr, cr,
                                       v.rear_tire_stiffness, road.gq0, road.n0, u)
    rel = 1e-5  # the n1 = 1e-4 cut-off biases by O((n1 u / f_body)^2), below 1e-5 here
    assert r["travel_front"] ** 2 == pytest.approx(tf, rel=rel)
    assert r["travel_rear"] ** 2 == pytest.approx(tr, rel=rel)
    assert r["tire_load_front"] ** 2 == pytest.approx(lf, rel=rel)
    assert r["tire_load_rear"] ** 2 == pytest.approx(lr, rel=rel)
    # body points: z_v = (b z_vf + a z_vr)/L, phi = (z_vr - z_vf)/L, independent axles
    assert r["body_acc"] ** 2 == pytest.approx((v.b**2 * af + v.a**2 * ar) / L**2, rel=rel)
    assert r["pitch_acc"] ** 2 == pytest.approx((af + ar) / L**2, rel=rel)


def monte_carlo_rms(vehicle, lay, road, u, *, replicas, steps, per_delay, seed):
    """RMS from an exact discretisation of the delayed system, over independent replicas.

    The step is h = tau / per_delay, so the rear road filter's noise over a step is exactly
    the front's noise of per_delay steps earlier.  The pair of increments that one white-noise
    segment gives the two filters is drawn jointly from its exact covariance (Van Loan).
    """
    m = build_model(vehicle, lay.network, lay.front.vector, lay.network, lay.rear.vector)
    A, B1, B2, C, tau = augment(m, road, u, vehicle.wheelbase)
    A, C = A[0], C[0]
    n = A.shape[0]
    h = tau / per_delay
    Bb = np.column_stack([B1, B2])
    # Van Loan: Q = int_0^h e^{As} [B1 B2]^T[B1 B2] e^{A^T s} ds, joint for (front, rear) paths
    Z = np.zeros((2 * n, 2 * n))
    Z[:n, :n], Z[:n, n:], Z[n:, n:] = -A, Bb @ Bb.T, A.T
    F = expm(Z * h)
    Phi = F[n:, n:].T
    Qfull = Phi @ F[:n, n:]
    # joint covariance of (d1, d2) from the same noise segment, through B1 and B2 separately
    Zj = np.zeros((4 * n, 4 * n))
    Aj = np.kron(np.eye(2), A)
    Bj = np.concatenate([B1, B2])[:, None]
    Zj[: 2 * n, : 2 * n], Zj[: 2 * n, 2 * n :], Zj[2 * n :, 2 * n :] = -Aj, Bj @ Bj.T, Aj.T
    Fj = expm(Zj * h)
    Qj = Fj[2 * n :, 2 * n :].T @ Fj[: 2 * n, 2 * n :]
    Qj = 0.5 * (Qj + Qj.T)
    lam, V = np.linalg.eigh(Qj)
    G = V * np.sqrt(np.clip(lam, 0, None))
    np.testing.assert_allclose(Qj[:n, :n] + Qj[n:, n:], Qfull, rtol=1e-9, atol=1e-14)
    rng = np.random.default_rng(seed)
    P = norm.delayed_covariance(A, B1, B2, tau)  # stationary start (only removes transients)
    x = rng.multivariate_normal(np.zeros(n), P, size=replicas, method="eigh")
    # the rear increments of the first per_delay steps belong to noise before t = 0; they are
    # independent of the front increments drawn later, so draw them fresh.
    buf = [(rng.standard_normal((replicas, 2 * n)) @ G.T)[:, n:] for _ in range(per_delay)]
    acc = np.zeros((replicas, C.shape[0]))
    for _ in range(steps):
        d = rng.standard_normal((replicas, 2 * n)) @ G.T
        x = x @ Phi.T + d[:, :n] + buf.pop(0)
        buf.append(d[:, n:])
        acc += (x @ C.T) ** 2
    ms = acc / steps  # per-replica mean square
    return np.sqrt(ms.mean(0)), ms.std(0, ddof=1) / math.sqrt(replicas) / (2 * np.sqrt(ms.mean(0)))


def test_monte_carlo_agrees_within_statistical_error():
    v, lay, road, u = HalfCar(), LAYOUTS["S1"], Road.iso("A"), 10.0
    est, se = monte_carlo_rms(v, lay, road, u, replicas=200, steps=2000, per_delay=14, seed=3)
    exact = rms_batch(v, Suspension.of(lay.front, lay.rear), road, u)[0]
    z = (est - exact) / se
    assert np.all(se / exact < 0.02)  # the check has teeth: standard errors under 2 %
    assert np.all(np.abs(z) < 4.5), z  # 6 outputs at 4.5 sigma: false alarm < 1e-4


@pytest.mark.slow
def test_monte_carlo_long_run():
    v, lay, road, u = HalfCar(), LAYOUTS["S3b"], Road.iso("C"), 20.0
    est, se = monte_carlo_rms(v, lay, road, u, replicas=500, steps=40000, per_delay=20, seed=9)
    exact = rms_batch(v, Suspension.of(lay.front, lay.rear), road, u)[0]
    # 500 replicas x 280 s: standard errors 0.1-0.6 % (travel, the slowest output, largest)
    assert np.all(se / exact < 0.008)
    assert np.all(np.abs((est - exact) / se) < 4.5)


def test_delay_matters_and_independent_option():
    v, lay, road = HalfCar(), LAYOUTS["S0"], Road.iso("A")
    d = rms(v, Suspension.of(lay.front, lay.rear), road, 10.0)
    i = rms(v, Suspension.of(lay.front, lay.rear), road, 10.0, independent=True)
    assert abs(d["pitch_acc"] / i["pitch_acc"] - 1) > 1e-3


def test_batched_equals_single_and_threads(vehicle):
    lay = LAYOUTS["S2"]
    rng = np.random.default_rng(2)
    lo = np.array([1e4, 500, 50, 1e3])
    hi = np.array([1e5, 5000, 800, 1e5])
    p = lo + (hi - lo) * rng.random((40, 4))
    q = lo + (hi - lo) * rng.random((40, 4))
    road = Road.iso("A")
    b1 = rms_batch(vehicle, Suspension.batch(lay.network, p, q), road, 10.0, threads=1)
    b2 = rms_batch(vehicle, Suspension.batch(lay.network, p, q), road, 10.0, threads=2)
    np.testing.assert_array_equal(b1, b2)
    for j in (0, 17, 39):
        one = rms(vehicle, Suspension.batch(lay.network, p, q)[j], road, 10.0)
        np.testing.assert_allclose([one[k] for k in OUTPUTS], b1[j], rtol=1e-12)


def test_bartels_stewart_fallback_agrees(monkeypatch, vehicle):
    """The eig path and scipy's Bartels-Stewart + expm path are independent algorithms."""
    lay = LAYOUTS["S3"]
    road = Road.iso("C")
    args = (vehicle, Suspension.batch(lay.network, np.vstack([lay.front.vector] * 3)
                                      * [[1], [1.3], [0.7]], np.vstack([lay.rear.vector] * 3)),
            road, 20.0)
    fast = rms_batch(*args)
    monkeypatch.setattr(norm, "COND_MAX", 0.0)
    slow = rms_batch(*args)
    np.testing.assert_allclose(fast, slow, rtol=1e-9)


def test_undamped_and_driftable_designs_are_refused_with_the_reason(vehicle):
    lossless = Strut("k1 | (b - k2)", dict(k1=1e4, b=300.0, k2=5e3))
    with pytest.raises(UnstableDesignError, match="no damper in either strut"):
        rms(vehicle, Suspension.of(lossless, lossless), Road.iso("A"), 10.0)
    drift = Strut("k - c", dict(k=1e4, c=1e3))
    with pytest.raises(UnstableDesignError, match="'k - c' has no static stiffness path"):
        rms(vehicle, Suspension.of(drift, LAYOUTS["S0"].rear), Road.iso("A"), 10.0)
    # damped somewhere, but an exactly hidden mode: two equal tanks (b | k2) - (b2 | k3)
    hidden = Strut("k | c | ((b | k2) - (b2 | k3))",
                   dict(k=2e4, c=1500, b=100, k2=2000, b2=100, k3=2000))
    with pytest.raises(UnstableDesignError, match="undamped mode at 0.7... Hz"):
        rms(vehicle, Suspension.of(hidden, hidden), Road.iso("A"), 10.0)
    # the batch gives inf rows for them (documented) and finite rows for the rest
    p = np.array([[1e4, 300.0, 5e3], [1e4, 300.0, 5e3]])
    r = rms_batch(vehicle, Suspension.batch("k1 | (b - k2)", p, p), Road.iso("A"), 10.0)
    assert np.all(np.isinf(r))


def test_non_passive_values_are_refused_in_the_batch(vehicle):
    p = np.array([[17000.0, 2500.0], [17000.0, -2500.0]])
    with pytest.raises(ValueError, match="positive finite values .*-2500.0 for 'c' in design 1"):
        rms_batch(vehicle, Suspension.batch("k | c", p, p), Road.iso("A"), 10.0)
    with pytest.raises(ValueError, match="positive finite values .*nan"):
        rms_batch(vehicle, Suspension.batch("k | c", [[np.nan, 1.0]], [[1.0, 1.0]]),
                  Road.iso("A"), 10.0)
    assert rms_batch(vehicle, Suspension.batch("k | c", np.zeros((0, 2)), np.zeros((0, 2))),
                     Road.iso("A"), 10.0).shape == (0, 6)


def _reference(vehicle, f, r, road, u, panels=512):
    return frequency_rms(lambda w: tree_response(vehicle, f, r, w), road, u,
                         vehicle.wheelbase / u, panels)


def _well_damped_random_design(rng, n, vehicle):
    """A random network of n elements whose every mode has damping ratio >= 0.02.

    The frequency-integration reference resolves resonance peaks only down to that damping
    (its panels are fixed), so lighter designs are redrawn; the damping is read from the
    node-level model's eigenvalues (selection only, never the answer).
    """
    from lti.nodal import nodal_model, observable_basis

    while True:
        net = Network(random_network(rng, n))
        f = Strut(net, random_values(rng, net.names))
        r = Strut(net, random_values(rng, net.names))
        m = nodal_model(vehicle, f, r)
        T = observable_basis(m.A, m.C)
        lam = np.linalg.eigvals(T @ m.A @ T.T)
        if np.min(-lam.real / np.abs(lam)) >= 0.02:
            return net, f, r


@pytest.mark.parametrize("n", [2, 3, 5, 8, 12, 16, 20, 26,
                               pytest.param(30, marks=pytest.mark.slow)])  # 30: 3.6 s
def test_random_networks_up_to_30_elements_against_frequency_integration(n, vehicle):
    """Property test: 3 random passive networks per size, to 1e-6 (issue 8)."""
    rng = np.random.default_rng(1000 + n)
    road, u = Road.iso("B"), 15.0
    for _ in range(3):
        net, f, r = _well_damped_random_design(rng, n, vehicle)
        got = rms_batch(vehicle, Suspension.batch(net, f.vector, r.vector), road, u)[0]
        ref = _reference(vehicle, f, r, road, u)
        np.testing.assert_allclose(got, ref, rtol=1e-6, err_msg=net.expression)


def test_the_26_element_network_of_issue_8(vehicle):
    """k | c | (b1 - c1) | ... | (b12 - c12): polynomials gave body -3 %, travel +23 %."""
    branches = " | ".join(f"(b{i} - c{i})" for i in range(1, 13))
    net = Network(f"k | c | {branches}")
    vals = {"k": 20000.0, "c": 1500.0}
    vals.update({f"b{i}": 1 + 0.37 * i for i in range(1, 13)})
    vals.update({f"c{i}": 10 * (1 + 0.21 * i) for i in range(1, 13)})
    s = Strut(net, vals)
    road, u = Road.iso("A"), 10.0
    got = np.array(list(rms(vehicle, Suspension.of(s, s), road, u).values()))
    np.testing.assert_allclose(got, _reference(vehicle, s, s, road, u), rtol=1e-6)


def test_too_many_elements_are_refused(vehicle):
    big = " | ".join(f"(b{i} - c{i})" for i in range(1, 21))
    with pytest.raises(ValueError, match="41 elements; at most MAX_ELEMENTS = 40"):
        rms_batch(vehicle, Suspension.batch(f"k | {big}", np.ones((1, 41)), [[1e4, 1e3]],
                                            rear_network="k | c"), Road.iso("A"), 10.0)


def _critical_damper(k, m_eff=None):
    """Bisect the damper value at which two real poles of S0's front coalesce (S0 rear fixed)."""
    v = HalfCar()
    rear = LAYOUTS["S0"].rear.vector

    def complex_pair(c):
        from lti.model import build_model

        lam = np.linalg.eigvals(build_model(v, "k | c", [k, c], "k | c", rear).A[0])
        return np.sum(np.abs(lam.imag) > 1e-9 * np.abs(lam))

    lo, hi = 100.0, 2e5  # the number of complex eigenvalues drops by 2 at coalescence
    n_lo = complex_pair(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if complex_pair(mid) == n_lo:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15 * hi:
            break
    return 0.5 * (lo + hi)


def test_near_critical_damping_hunted_on_purpose(vehicle):
    """Designs within 1e-13 of a pole coalescence, against frequency integration."""
    c_star = _critical_damper(17000.0)
    road, u = Road.iso("A"), 10.0
    for rel in (-1e-13, 0.0, 1e-13, 1e-9):
        f = Strut("k | c", dict(k=17000.0, c=c_star * (1 + rel)))
        got = np.array(list(rms(vehicle, Suspension.of(f, LAYOUTS["S0"].rear), road, u).values()))
        ref = _reference(vehicle, f, LAYOUTS["S0"].rear, road, u)
        np.testing.assert_allclose(got, ref, rtol=1e-7)
    # the design quoted in issue 8 (travel_front was off in the third digit)
    f = Strut("k | c", dict(k=17000, c=4660.480071763097))
    r = Strut("k | c", dict(k=22000, c=3728.384057410478))
    got = np.array(list(rms(vehicle, Suspension.of(f, r), road, u).values()))
    np.testing.assert_allclose(got, _reference(vehicle, f, r, road, u), rtol=1e-7)


def test_stiff_design_has_an_rms_and_nearly_hidden_modes_are_refused(vehicle):
    """c = 1e7 (modes from 1.7e-3 to 2.8e5 1/s) is given; c = 1e8 and damping ratio 6e-10
    are refused."""
    road, u = Road.iso("A"), 10.0
    stiff = Strut("k | c", dict(k=17000, c=1e7))
    got = rms(vehicle, Suspension.of(stiff, LAYOUTS["S0"].rear), road, u)
    ref = _reference(vehicle, stiff, LAYOUTS["S0"].rear, road, u, panels=2048)
    np.testing.assert_allclose([got[k] for k in OUTPUTS], ref, rtol=1e-6)
    # c = 1e8 (modes from 1.7e-4 to 2.8e6 1/s): the nearly rigid strut's travel is a
    # difference of nearly equal motions; its estimated error (1.4e-5 of the variance) is
    # beyond ERROR_MAX.  Before the error estimate it was answered with travel_front 9e-4
    # off frequency integration (2048 panels), behind a relative residual below 1e-10.
    rigid = Strut("k | c", dict(k=17000, c=1e8))
    with pytest.raises(UnstableDesignError, match="estimated error exceeds ERROR_MAX = 1e-06 "
                                                  ".*acts as a rigid link"):
        rms(vehicle, Suspension.of(rigid, LAYOUTS["S0"].rear), road, u)
    # two tanks whose resonances differ by 1e-4: a mode with damping ratio ~6e-10, below
    # ZETA_MIN = 1e-7 (such modes made the two exact solvers disagree by up to 20 %)
    hidden = Strut("k | c | ((b | k2) - (b2 | k3))",
                   dict(k=2e4, c=1500, b=100, k2=2000, b2=100, k3=2001))
    with pytest.raises(UnstableDesignError, match="nearly undamped mode at .*ZETA_MIN = 1e-07"):
        rms(vehicle, Suspension.of(hidden, hidden), road, u)


def _stiff_mount(km):
    """The strut of the stiff-series report: ``(k | (b - c)) - km`` (a spring-inerter-damper
    strut on a stiff spring; km -> inf is ``k | (b - c)``)."""
    return Strut("(k | (b - c)) - km", dict(k=22000.0, b=200.0, c=1500.0, km=km))


@pytest.mark.parametrize("km", [1e8, 1e9, 1e10])
def test_stiff_series_spring_against_frequency_integration(km, vehicle):
    """Both routes, :func:`rms` and :func:`lti.evaluate` (which appends the ISO 2631 filters),
    against frequency integration of the tree admittance (conftest, 512 panels; 1024 give the
    same to 1e-9).  Modes from 6.5 to 6.7e4..6.7e6 1/s; before the fallback was balanced the
    weighted route gave body_acc 0.1627518 (km = 1e9) and 0.1638225 (km = 1e10) against
    0.1627761 and 0.1627755, with Lyapunov residuals near 1e-16."""
    import lti

    s = _stiff_mount(km)
    road, u = Road.iso("A"), 10.0
    ref = _reference(vehicle, s, s, road, u)
    got = rms(vehicle, Suspension.of(s, s), road, u)
    np.testing.assert_allclose([got[k] for k in OUTPUTS], ref, rtol=1e-6)
    evaluated = lti.evaluate(Suspension.of(s, s)).values  # default Scenario: A at 10 m/s
    assert evaluated["body_acc"] == pytest.approx(ref[0], rel=1e-6)
    assert evaluated["pitch_acc"] == pytest.approx(ref[1], rel=1e-6)


def test_stiff_series_spring_tends_to_the_rigid_mount(vehicle):
    """km -> inf: the body RMS tends to that of ``k | (b - c)`` (frequency integration of
    each), the gap shrinking like 1/km."""
    road, u = Road.iso("A"), 10.0
    rigid = Strut("k | (b - c)", dict(k=22000.0, b=200.0, c=1500.0))
    limit = _reference(vehicle, rigid, rigid, road, u)[0]
    gaps = [rms(vehicle, Suspension.of(_stiff_mount(km), _stiff_mount(km)), road, u)
            ["body_acc"] - limit for km in (1e8, 1e9, 1e10)]
    assert gaps[0] == pytest.approx(10 * gaps[1], rel=0.02)
    assert gaps[1] == pytest.approx(10 * gaps[2], rel=0.02)


def test_unbalanced_fallback_is_refused_not_answered(monkeypatch, vehicle):
    """The error estimate, not the residual, guards the fallback: solved unbalanced, the
    weighted km = 1e10 model is 0.6 % off (above) and must come back as inf."""
    from lti.comfort import append_weighted

    s = _stiff_mount(1e10)
    (_, A, E, C, D), = norm.design_arrays(vehicle, s.network, s.vector, s.network, s.vector)
    model = append_weighted(A, E, C, D, vehicle)
    road, u = Road.iso("A"), 10.0
    balanced = norm.output_variances(*model, road, u, vehicle.wheelbase / u)
    ref = _reference(vehicle, s, s, road, u)
    assert math.sqrt(balanced[0, 0]) == pytest.approx(ref[0], rel=1e-6)
    monkeypatch.setattr(norm, "_balanced", lambda A: np.ones(A.shape[0]))
    assert np.all(np.isinf(norm.output_variances(*model, road, u, vehicle.wheelbase / u)))


def resolved_frequency_rms(vehicle, front, rear, road, speed, w_max=4e4, step=1.0):
    """RMS by frequency integration that resolves a sharp resonance below ``w_max`` (rad/s).

    The whole integrand 2 |H_f + H_r e^{-j w tau}|^2 S (conftest's response and road PSD)
    on 8-point Gauss panels ``step`` wide over [0, w_max]; above, only the smooth part
    |H_f|^2 + |H_r|^2 on geometric panels to 1e12 (the cross term oscillates with period
    2 pi/tau and decays).  Halving the step or doubling w_max changes the result by < 5e-8.
    """
    tau = vehicle.wheelbase / speed
    w, wt = gauss_nodes(np.linspace(0.0, w_max, int(round(w_max / step)) + 1), 8)
    H = tree_response(vehicle, front, rear, w)
    g = np.abs(H[:, :, 0] + H[:, :, 1] * np.exp(-1j * w * tau)[:, None]) ** 2
    var = 2.0 * (g * (road_psd_two_sided(road, w, speed) * wt)[:, None]).sum(axis=0)
    w, wt = gauss_nodes(np.geomspace(w_max, 1e12, 400))
    H = tree_response(vehicle, front, rear, w)
    g = np.abs(H[:, :, 0]) ** 2 + np.abs(H[:, :, 1]) ** 2
    return np.sqrt(var + 2.0 * (g * (road_psd_two_sided(road, w, speed) * wt)[:, None])
                   .sum(axis=0))


def test_top_mount_on_an_inerter_strut_against_resolved_integration(vehicle):
    """``(k | c | b) - km`` with km = 1e10: a resonance of km with the inerter at 7.1e3 rad/s
    with damping ratio 3e-5 (too sharp for conftest's panels), fast modes to 6.7e6 1/s.
    Before the balancing and the error estimate, lti.evaluate gave body_acc 1.2586 (5.5 %
    off) and rms refused it; the reference is :func:`resolved_frequency_rms`."""
    import lti

    s = Strut("(k | c | b) - km", dict(k=22000.0, c=1500.0, b=200.0, km=1e10))
    road, u = Road.iso("A"), 10.0
    ref = resolved_frequency_rms(vehicle, s, s, road, u)
    got = rms(vehicle, Suspension.of(s, s), road, u)
    np.testing.assert_allclose([got[k] for k in OUTPUTS], ref, rtol=1e-6)
    assert lti.evaluate(Suspension.of(s, s)).values["body_acc"] == pytest.approx(ref[0],
                                                                                  rel=1e-6)


def test_api_accepts_obvious_forms_and_names_the_rest(vehicle):
    a = rms(vehicle, "S1", "A", 10.0)  # a preset's name: its Table 3 values
    b = rms(vehicle, Suspension.of(LAYOUTS["S1"].front, LAYOUTS["S1"].rear), Road.iso("A"), 10.0)
    assert a == b == rms(vehicle, Suspension("s1"), "A", 10.0)
    with pytest.raises(ValueError, match="'k \\| c' is not a preset, so front and rear must"):
        rms(vehicle, "k|c", Road.iso("A"), 10.0)
    with pytest.raises(TypeError, match="a design must be a Suspension or a preset name, got "
                                        "Strut"):
        rms(vehicle, LAYOUTS["S1"].front, Road.iso("A"), 10.0)
    with pytest.raises(ValueError, match="front is one design's; this suspension is a batch"):
        rms(vehicle, Suspension.batch("S1", np.ones((2, 3)), np.ones((2, 3))), "A", 10.0)
    with pytest.raises(TypeError, match="independent must be True or False, got 'no'"):
        rms(vehicle, Suspension("S1"), "A", 10.0, independent="no")
    with pytest.raises(TypeError, match="road must be a Road or an ISO 8608 grade"):
        rms(vehicle, Suspension("S1"), 3, 10.0)
