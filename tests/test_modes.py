"""Modes (lti/modes.py) against independent eigen-analyses, and their classification.

References, none of them from lti.nodal:

* the quarter-car closed form: a half-car whose pitch inertia is ``I = m a b`` is two
  independent quarter cars (its body is two point masses ``m b/(a+b)`` and ``m a/(a+b)``
  over the axles, derivation in the test); their characteristic polynomials are written
  out by hand and solved by ``numpy.roots``;
* the characteristic polynomial of the S0 half-car from its equations of motion, written
  out below in sympy (eqs (1)-(4), Laplace domain);
* the eigenvalues of the port-admittance model :func:`lti.model.build_model` and of the
  node-level model :mod:`lti.nodal` (two realisations; :func:`lti.modes.modes` uses one of
  them, the test checks it against both);
* for the energy shares: the undamped 4-DOF half-car's generalised symmetric eigenproblem
  ``K phi = omega^2 M phi`` (scipy ``eigh``), whose kinetic-energy distribution
  ``M_jj phi_j^2`` the shares must equal;
* for the kinetic-energy shares of inerter networks: the second-order equations
  ``M r'' + C r' + K r = 0`` of the half-car with its struts' nodes, stamped here by hand
  from Table 2 (levers, masses, the inertance ``b d d^T`` in ``M``), solved as the pencil
  ``[[0, I], [-K, -C]] - lambda [[I, 0], [0, M]]`` by ``scipy.linalg.eig`` (massless nodes
  give infinite eigenvalues), and the kinetic energy ``1/2 m_j |v_j|^2`` of each vehicle
  coordinate and ``1/2 b |v_b|^2`` of each inerter computed from its eigenvectors.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from scipy.linalg import eigh
from scipy.optimize import linear_sum_assignment

from lti.model import build_model
from lti.modes import MODE_KINDS, Modes, body_modes_batch, modes, modes_batch
from lti.network import Network, Strut
from lti.nodal import nodal_model, node_coordinates, observable_basis
from lti.presets import LAYOUTS
from lti.suspension import Suspension
from lti.vehicle import HalfCar


def spectrum(m: Modes) -> np.ndarray:
    """Every eigenvalue of the model: the modes with the conjugates of the pairs restored."""
    lam = m.eigenvalue
    return np.concatenate([lam, lam[lam.imag > 0].conj()])


def spectrum_error(got, want) -> float:
    """Largest relative distance of a one-to-one matching of two eigenvalue sets."""
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape, (got, want)
    D = np.abs(got[:, None] - want[None, :])
    i, j = linear_sum_assignment(D)
    return float(np.max(D[i, j] / np.abs(want[j])))


def quarter_car_s0(ms, mu, k, c, kt):
    """det [[ms s^2 + c s + k, -(c s + k)], [-(c s + k), mu s^2 + c s + k + kt]], descending:
    ms mu s^4 + (ms + mu) c s^3 + ((ms + mu) k + ms kt) s^2 + c kt s + k kt."""
    return [ms * mu, (ms + mu) * c, (ms + mu) * k + ms * kt, c * kt, k * kt]


def quarter_car_s1(ms, mu, k, b, c, kt):
    """The same determinant with the S1 strut, ``s Y = k + b c s^2/(b s + c)``, times
    ``(b s + c)``: (ms mu s^4 + ms kt s^2)(b s + c) + ((ms + mu) s^2 + kt)(k (b s + c) +
    b c s^2), a quintic."""
    pm = np.polymul
    return np.polyadd(pm([ms * mu, 0, ms * kt, 0, 0], [b, c]),
                      pm([ms + mu, 0, kt], [b * c, k * b, k * c]))


# with I = m a b the body's kinetic energy is (with z_vf = z_v - a phi, z_vr = z_v + b phi)
# m/2 ((b z_vf + a z_vr)/L)^2 + m a b/2 ((z_vr - z_vf)/L)^2
#   = (m b/L)/2 z_vf^2 + (m a/L)/2 z_vr^2, L = a + b: two independent corners
DECOUPLED = HalfCar(pitch_inertia=690.0 * 1.3 * 1.5)
CORNERS = (690.0 * 1.5 / 2.8, 690.0 * 1.3 / 2.8)  # kg


@pytest.mark.parametrize("name", ["S0", "S1"])
def test_quarter_car_closed_form(name):
    lay = LAYOUTS[name]
    v = DECOUPLED
    corners = [(CORNERS[0], v.front_unsprung_mass, lay.front.as_dict(), v.front_tire_stiffness),
               (CORNERS[1], v.rear_unsprung_mass, lay.rear.as_dict(), v.rear_tire_stiffness)]
    want = []
    for ms, mu, e, kt in corners:
        poly = (quarter_car_s0(ms, mu, e["k"], e["c"], kt) if name == "S0"
                else quarter_car_s1(ms, mu, e["k"], e["b"], e["c"], kt))
        want.extend(np.roots(poly))
    got = modes(v, Suspension.of(lay.front, lay.rear))
    assert spectrum_error(spectrum(got), want) < 1e-9


def test_s0_half_car_characteristic_polynomial():
    """sympy det of the S0 half-car's equations of motion, Table 2 and Table 3 values."""
    s, zv, phi, zf, zr = sp.symbols("s z_v phi z_f z_r")
    m, I, mf, mr = 690, 1222, 40, 45  # kg, kg m^2 (Table 2)
    a, b = sp.Rational(13, 10), sp.Rational(3, 2)  # m
    ktf = ktr = 200000  # N/m, our documented tyre
    kf, cf, kr, cr = 17000, 2500, 22000, 2000  # S0, Table 3
    xf, xr = zv - a * phi - zf, zv + b * phi - zr  # strut extensions, eq (4)
    Ff, Fr = (kf + cf * s) * xf, (kr + cr * s) * xr  # strut forces, positive in tension
    eqs = [m * s**2 * zv + Ff + Fr,  # m z_v'' = -F_f - F_r             (1)
           I * s**2 * phi - a * Ff + b * Fr,  # I phi'' = a F_f - b F_r  (2)
           mf * s**2 * zf - Ff + ktf * zf,  # m_f z_f'' = F_f - k_tf z_f (3), road at rest
           mr * s**2 * zr - Fr + ktr * zr]
    D, _ = sp.linear_eq_to_matrix(eqs, [zv, phi, zf, zr])
    coeffs = [float(c) for c in sp.Poly(D.det(), s).all_coeffs()]
    got = modes(HalfCar(), Suspension.of(LAYOUTS["S0"].front, LAYOUTS["S0"].rear))
    assert spectrum_error(spectrum(got), np.roots(coeffs)) < 1e-9


def nodal_eigenvalues(v: HalfCar, front: Strut, rear: Strut) -> np.ndarray:
    """Eigenvalues of the observable part of the node-level model (lti.nodal)."""
    m = nodal_model(v, front, rear)
    C = m.C / np.linalg.norm(m.C, axis=1, keepdims=True)
    _, sv, vt = np.linalg.svd(C, full_matrices=False)
    T = observable_basis(m.A, vt[sv > 1e-9 * sv[0]])
    return np.linalg.eigvals(T @ m.A @ T.T)


@pytest.mark.parametrize("name", list(LAYOUTS))
def test_eigenvalues_match_the_port_admittance_and_the_node_models(name):
    lay, v = LAYOUTS[name], HalfCar()
    A = build_model(v, lay.network, lay.front.vector, lay.network, lay.rear.vector).A[0]
    got = modes(v, Suspension.of(lay.front, lay.rear))
    assert spectrum_error(spectrum(got), np.linalg.eigvals(A)) < 1e-9
    assert spectrum_error(spectrum(got), nodal_eigenvalues(v, lay.front, lay.rear)) < 1e-9
    assert np.all(np.diff(got.omega) >= 0)  # sorted by frequency
    np.testing.assert_allclose(got.omega, np.abs(got.eigenvalue), rtol=1e-15)
    np.testing.assert_allclose(got.zeta, -got.eigenvalue.real / got.omega, rtol=1e-15)


def test_random_networks_match_the_port_admittance_model():
    """Random networks of 2-6 elements, with and without a static path: the same number of
    modes as the port model; the same eigenvalues (near-zero ones aside, which are
    defective without a static path and known only to ~sqrt(eps))."""
    from tests.conftest import random_network, random_values

    rng = np.random.default_rng(21)
    v = HalfCar()
    worst = {True: 0.0, False: 0.0}
    for trial in range(24):
        n = int(rng.integers(2, 7))
        expr = (random_network(rng, n) if trial % 2
                else random_network(rng, n + 2).removeprefix("k0 | c0 | "))
        net = Network(expr)
        f = Strut(net, random_values(rng, net.names))
        r = Strut(net, random_values(rng, net.names))
        got = spectrum(modes(v, Suspension.of(f, r)))
        for want in (np.linalg.eigvals(build_model(v, net, f.vector, net, r.vector).A[0]),
                     nodal_eigenvalues(v, f, r)):
            if net.has_static_stiffness:
                err = spectrum_error(got, want)
            else:
                big = np.abs(want) > 1e-3 * np.abs(want).max()
                assert len(got) == len(want), net
                err = spectrum_error(got[np.abs(got) > 1e-3 * np.abs(want).max()], want[big])
            worst[net.has_static_stiffness] = max(worst[net.has_static_stiffness], err)
    assert worst[True] < 1e-9 and worst[False] < 1e-6, worst


def test_hidden_node_velocity_is_left_out():
    # b1 - b2: the node between the inerters can glide at any constant velocity with the
    # car at rest (no force acts on it): a zero eigenvalue of the node model that no output
    # sees; the port model (Y = b1 b2/(b1 + b2) s) has 8 states, so 8 eigenvalues
    strut = Strut("k | c | (b1 - b2)", dict(k=1e4, c=1e3, b1=100.0, b2=300.0))
    v = HalfCar()
    got = spectrum(modes(v, Suspension.of(strut, strut)))
    want = np.linalg.eigvals(build_model(v, strut.network, strut.vector, strut.network,
                                         strut.vector).A[0])
    assert node_coordinates(v, strut, strut).model.A.shape == (10, 10)
    assert spectrum_error(got, want) < 1e-9


def test_undamped_shares_are_the_kinetic_energy_distribution():
    """Struts of springs only: the modes are real, the shares M_jj phi_j^2 / sum."""
    v, kf, kr = HalfCar(), 17000.0, 22000.0
    a, b, kt = v.a, v.b, v.front_tire_stiffness
    M = np.diag([690.0, 1222.0, 40.0, 45.0])
    K = np.array([[kf + kr, -a * kf + b * kr, -kf, -kr],  # from eqs (1)-(4), dampers removed
                  [-a * kf + b * kr, a * a * kf + b * b * kr, a * kf, -b * kr],
                  [-kf, a * kf, kf + kt, 0.0],
                  [-kr, -b * kr, 0.0, kr + kt]])
    w2, phi = eigh(K, M)
    kinetic = (np.diag(M)[:, None] * phi**2).T
    kinetic /= kinetic.sum(axis=1, keepdims=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = modes(v, Suspension.of(Strut("k", dict(k=kf)), Strut("k", dict(k=kr))))
    np.testing.assert_allclose(got.omega, np.sqrt(w2), rtol=1e-12)
    assert np.all(np.abs(got.zeta) < 1e-12)  # undamped, reported as it is
    np.testing.assert_allclose(got.shares[:, :4], kinetic, atol=1e-10)
    assert np.all(got.shares[:, 4] == 0)
    # labels: the largest kinetic share
    assert got.kind == tuple(MODE_KINDS[i] for i in np.argmax(kinetic, axis=1))


@pytest.mark.parametrize("name, body_hz", [("S0", (1.0, 1.5)), ("S1", (0.5, 1.0))])
def test_body_and_wheel_modes_are_labelled(name, body_hz):
    """Two body modes and two wheel-hop modes (10-12 Hz), each labelled once.

    S0's body modes lie at 1-1.5 Hz; S1's 10 kN/m springs (ride rates 0.81 and 0.87 Hz,
    tests/test_static.py) put its body modes below 1 Hz.
    """
    lay = LAYOUTS[name]
    m = modes(HalfCar(), Suspension.of(lay.front, lay.rear))
    hz = m.omega / (2 * math.pi)
    for kind, (lo, hi) in [("bounce", body_hz), ("pitch", body_hz), ("wheel_front", (10, 12)),
                           ("wheel_rear", (10, 12))]:
        i = m.of_kind(kind)
        assert len(i) == 1 and lo < hz[i[0]] < hi, (kind, hz[i])
        assert 0 < m.zeta[i[0]] < 1  # underdamped
    np.testing.assert_allclose(m.shares.sum(axis=1), 1.0, rtol=1e-12)
    if name == "S0":
        assert len(m) == 4
    else:  # the inerter-damper branch of each strut: one real, internal mode each, whose
        # kinetic energy is mostly the inerter's (77.5 % and 81.2 %, hand model below)
        internal = m.of_kind("internal")
        assert len(m) == 6 and len(internal) == 2
        assert np.all(m.eigenvalue[internal].imag == 0) and np.all(m.zeta[internal] == 1)
        assert np.all(m.shares[internal, 4] > 0.75)
        assert np.all(~m.oscillatory[internal]) and np.all(m.time_constant[internal] > 0)


def test_body_modes_of_a_large_inerter_are_labelled_by_the_body():
    """S3b tuned in reports/usage.md (front b = 294 kg): the 0.85 Hz pair keeps about 80 % of
    its kinetic energy in the inerters (internal); the 1.6 Hz pair, with 64-66 % of it in
    body bounce and pitch, holds the body modes."""
    net = "k1 | (b - (k2 | c))"
    f = Strut(net, dict(k1=30208.0, b=294.5, k2=11415.4, c=1432.0))
    r = Strut(net, dict(k1=26180.3, b=262.3, k2=10117.7, c=1398.3))
    m = modes(HalfCar(), Suspension.of(f, r))
    hz = m.omega / (2 * math.pi)
    internal = m.of_kind("internal")
    assert len(internal) == 2 and np.all((0.8 < hz[internal]) & (hz[internal] < 0.9))
    assert np.all(m.shares[internal, 4] > 0.8)
    pair = []
    for kind in ("bounce", "pitch"):
        (i,) = m.of_kind(kind)
        assert 1.5 < hz[i] < 1.7 and m.shares[i, :2].sum() > 0.6
        assert m.body_mode(kind) == i
        pair.append(i)
    # the least damped body mode: the less damped of the pair (the internal pair holds
    # under 20 % in bounce and in pitch)
    assert m.least_damped_body_mode() == pair[int(np.argmin(m.zeta[pair]))]
    assert set(m.body_involved()) == set(pair)


def test_internal_resonance_of_an_inerter_spring_branch():
    # S2's b - k2 branch (b = 800 kg, k2 = 1 kN/m): a light internal resonance
    # near sqrt(k2/b) = sqrt(1000/800) = 1.118 rad/s (0.178 Hz) on both axles
    m = modes(HalfCar(), Suspension.of(LAYOUTS["S2"].front, LAYOUTS["S2"].rear))
    internal = m.of_kind("internal")
    assert len(internal) == 2
    np.testing.assert_allclose(m.omega[internal], 1.118, rtol=0.1)
    assert np.all(m.zeta[internal] < 0.05)


def test_drift_without_static_stiffness_is_reported():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = modes(HalfCar(), Suspension.of(Strut("k | c", dict(k=1e4, c=1e3)),
                                           Strut("c", dict(c=1e3))))
    assert m.omega[0] == 0.0 and m.zeta[0] == 0.0 and m.kind[0] in ("bounce", "pitch")
    np.testing.assert_allclose(m.shares.sum(axis=1), 1.0, rtol=1e-12)


def test_node_coordinates_maps_and_energy():
    """The state-to-node maps: r' = lambda r on the vehicle, and the node energy equals the
    model's own energy matrix W (assembled separately in the reduction)."""
    for lay in LAYOUTS.values():
        v = HalfCar()
        nc = node_coordinates(v, lay.front, lay.rear)
        ref = nodal_model(v, lay.front, lay.rear)
        for field in ("A", "E", "C", "D", "W"):
            assert np.array_equal(getattr(nc.model, field), getattr(ref, field))
        lam, X = np.linalg.eig(nc.model.A)
        R, V = nc.position @ X, nc.velocity @ X
        np.testing.assert_allclose(V[:4], R[:4] * lam, atol=1e-12 * np.abs(V).max())
        node = 0.5 * (np.einsum("in,ij,jn->n", R.conj(), nc.K, R)
                      + np.einsum("in,ij,jn->n", V.conj(), nc.M, V))
        model = 0.5 * np.einsum("in,ij,jn->n", X.conj(), nc.model.W, X)
        np.testing.assert_allclose(node.real, model.real, rtol=1e-10)
        assert nc.owners[:4] == ("vehicle",) * 4 and set(nc.owners[4:]) <= {"front", "rear"}


def test_batch_equals_each_design():
    net = Network("k | (b - c)")
    fp = np.array([[1e4, 800.0, 1759.0], [2e4, 100.0, 900.0]])
    rp = np.array([[1e4, 455.0, 1325.0], [1.5e4, 50.0, 3000.0]])
    got = modes_batch(HalfCar(), Suspension.batch(net, fp, rp))
    for i in range(2):
        one = modes(HalfCar(), Suspension.batch(net, fp, rp)[i])
        np.testing.assert_array_equal(got[i].eigenvalue, one.eigenvalue)
        assert got[i].kind == one.kind


@pytest.mark.parametrize("call, error, message", [
    (lambda: modes("car", Suspension("S0")), TypeError,
     "vehicle must be a HalfCar, a QuarterCar or a FullCar, got str"),
    (lambda: modes(HalfCar(), Suspension.of("S0", LAYOUTS["S0"].rear)), TypeError,
     "front must be a Strut"),
    (lambda: modes(HalfCar(), Suspension.of(LAYOUTS["S0"].front, None)), TypeError,
     "rear must be a Strut"),
    (lambda: modes(HalfCar(), LAYOUTS["S0"].front), TypeError,
     "a design must be a Suspension or a preset name, got Strut"),
    (lambda: modes(HalfCar(), Suspension.batch("k | c", [[1e4, 1e3]] * 2, [[1e4, 1e3]] * 2)),
     ValueError, "suspension must be one design, got a batch of 2"),
    (lambda: modes_batch(HalfCar(), Suspension.batch("k | c", [[1e4, np.nan]], [[1e4, 1e3]])),
     ValueError, "front_values must hold positive finite values .* nan for 'c'"),
    (lambda: modes_batch(HalfCar(), Suspension.batch("k | c", [[1e4, 1e3]], [[1e4, -1.0]])),
     ValueError, "rear_values must hold positive finite values .* -1.0 for 'c'"),
    (lambda: modes_batch(HalfCar(), Suspension.batch("k | c", [[1e4]], [[1e4, 1e3]])),
     ValueError, r"front_values must have shape \(N, 2\)"),
    (lambda: modes_batch(HalfCar(), Suspension.batch("k | c", [[1e4, 1e3]] * 2, [[1e4, 1e3]])),
     ValueError, "same number of designs, got 2 and 1"),
    (lambda: modes_batch(HalfCar(), Suspension.batch(5, [[1e4, 1e3]], [[1e4, 1e3]],
                                                     rear_network="k | c")),
     TypeError, "layout must be a preset name .* or a network expression, got int"),
    (lambda: modes_batch(HalfCar(), "k | c"), ValueError,
     "'k \\| c' is not a preset, so front and rear must give values"),
    (lambda: modes(HalfCar(), Suspension("S0")).of_kind("heave"),
     ValueError, "kind must be one of bounce, pitch, .* got 'heave'"),
])
def test_refusals(call, error, message):
    with pytest.raises(error, match=message):
        call()


# -- kinetic-energy classification against a hand-built second-order model (issue 23) -------

#: Table 2 by hand: body mass, pitch inertia, unsprung masses (kg, kg m^2), CG to the front
#: and the rear axle (m); the tyres are our documented 200 kN/m.
M_V, I_V, M_F, M_R, A_F, B_R, K_T = 690.0, 1222.0, 40.0, 45.0, 1.3, 1.5, 200e3

#: The catalogue's best network (issue 23) and two of the paper's, as elements between the
#: strut's top ``T`` (the body mount), its bottom ``W`` (the wheel) and internal nodes.
HAND = {
    "k1 | (b - (c1 | (k2 - c2)))": lambda p: [("k", p["k1"], "T", "W"), ("b", p["b"], "T", "u"),
                                              ("c", p["c1"], "u", "W"),
                                              ("k", p["k2"], "u", "w"),
                                              ("c", p["c2"], "w", "W")],
    "k1 | (b - (k2 | c))": lambda p: [("k", p["k1"], "T", "W"), ("b", p["b"], "T", "u"),
                                      ("k", p["k2"], "u", "W"), ("c", p["c"], "u", "W")],
    "k | (b - c)": lambda p: [("k", p["k"], "T", "W"), ("b", p["b"], "T", "u"),
                              ("c", p["c"], "u", "W")],
    "k1 | (b - k2 - c)": lambda p: [("k", p["k1"], "T", "W"), ("b", p["b"], "T", "u"),
                                    ("k", p["k2"], "u", "w"), ("c", p["c"], "w", "W")],
}
CATALOGUE_BEST = ("k1 | (b - (c1 | (k2 - c2)))",
                  dict(k1=10000, b=800, c1=971.51, k2=13092.9, c2=2177.93),
                  dict(k1=10000, b=785.24, c1=972.74, k2=10301.56, c2=1451.04))
#: issue 23 item 6: a lightly damped body mode (zeta about 0.015) in an inerter-heavy design
LIGHT = ("k1 | (b - (k2 | c))", dict(k1=10000, b=300, k2=20000, c=1500),
         dict(k1=12000, b=250, k2=15000, c=1400))


def hand_modes(expr: str, front: dict, rear: dict):
    """``(lambda, shares)`` of the hand-built half-car: eigenvalues with Im >= 0 and their
    kinetic-energy shares (bounce, pitch, front wheel, rear wheel, inerters)."""
    coords = ["z", "phi", "zf", "zr"]
    elements = []
    for axle, values in (("f", front), ("r", rear)):
        for kind, value, i, j in HAND[expr](values):
            nodes = []
            for node in (i, j):
                if node not in ("T", "W") and f"{node}{axle}" not in coords:
                    coords.append(f"{node}{axle}")
                nodes.append(node if node in ("T", "W") else f"{node}{axle}")
            elements.append((kind, float(value), axle, *nodes))
    n = len(coords)

    def incidence(node, axle):
        d = np.zeros(n)
        if node == "T":  # the body mount: z_v - a phi (front), z_v + b phi (rear), eq (4)
            d[0], d[1] = 1.0, (-A_F if axle == "f" else B_R)
        elif node == "W":
            d[2 if axle == "f" else 3] = 1.0
        else:
            d[coords.index(node)] = 1.0
        return d

    M, C, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    M[:4, :4] = np.diag([M_V, I_V, M_F, M_R])
    K[2, 2] = K[3, 3] = K_T
    inerters = []
    for kind, value, axle, i, j in elements:
        d = incidence(i, axle) - incidence(j, axle)
        {"k": K, "c": C, "b": M}[kind][...] += value * np.outer(d, d)
        if kind == "b":
            inerters.append((value, d))
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    lam, X = scipy.linalg.eig(A, B)
    # finite and not the free drift of an inertial node that no spring holds (a zero
    # eigenvalue that moves nothing the road sees; these designs have static stiffness)
    keep = np.isfinite(lam) & (np.abs(lam) < 1e6) & (np.abs(lam) > 1e-6) & (lam.imag >= 0)
    lam, V = lam[keep], X[n:, keep]  # velocities: the second block of [r; lambda r]
    T = np.vstack([0.5 * np.array([M_V, I_V, M_F, M_R])[:, None] * np.abs(V[:4]) ** 2,
                   sum(0.5 * b * np.abs(d @ V) ** 2 for b, d in inerters)[None]])
    return lam, (T / T.sum(axis=0)).T


def hand_body_mode(lam: np.ndarray, shares: np.ndarray, col: int) -> int | None:
    """The documented rule (lti.modes, "The body modes") on the hand model's modes: the
    oscillating mode with the largest share in column ``col`` (0 bounce, 1 pitch), if that
    share is at least half the largest of any mode, real ones included; None if not."""
    osc = np.flatnonzero(lam.imag > 0)
    if not len(osc):
        return None
    j = int(osc[np.argmax(shares[osc, col])])
    return j if 0 < shares[j, col] >= 0.5 * shares[:, col].max() else None


def hand_involved(lam: np.ndarray, shares: np.ndarray) -> set:
    """The documented rule ("The least damped body mode"): the oscillating modes with at
    least 20 % of their kinetic energy in bounce or in pitch, and the bounce and pitch
    modes."""
    out = set(np.flatnonzero((lam.imag > 0) & (shares[:, :2].max(axis=1) >= 0.2)).tolist())
    return out | {j for c in (0, 1) if (j := hand_body_mode(lam, shares, c)) is not None}


def hand_least_damped(lam: np.ndarray, shares: np.ndarray) -> int | None:
    """The least damped of :func:`hand_involved` (zeta = -Re/|lambda|); None if none."""
    idx = sorted(hand_involved(lam, shares))
    if not idx:
        return None
    return int(idx[np.argmin([-lam[k].real / abs(lam[k]) for k in idx])])


def matched(m: Modes, lam: np.ndarray) -> np.ndarray:
    """Index into ``m`` of each hand eigenvalue (one to one)."""
    D = np.abs(m.eigenvalue[:, None] - lam[None, :])
    i, j = linear_sum_assignment(D)
    assert np.max(D[i, j] / np.abs(lam[j])) < 1e-8
    return i[np.argsort(j)]


HAND_CASES = [CATALOGUE_BEST, LIGHT,
              *((LAYOUTS[n].network.expression, LAYOUTS[n].front.as_dict(),
                 LAYOUTS[n].rear.as_dict()) for n in ("S1", "S3", "S3b"))]


@pytest.mark.parametrize("expr, front, rear", HAND_CASES)
def test_kinetic_energy_shares_match_a_hand_built_mass_matrix(expr, front, rear):
    lam, shares = hand_modes(expr, front, rear)
    m = modes(HalfCar(), Suspension.of(Strut(expr, front), Strut(expr, rear)))
    assert len(m) == len(lam)
    i = matched(m, lam)
    np.testing.assert_allclose(m.shares[i], shares, atol=1e-9)
    # the label: the largest of body (bounce + pitch), either wheel, the inerters
    groups = np.column_stack([shares[:, :2].sum(axis=1), shares[:, 2:]])
    for k, g in zip(i, np.argmax(groups, axis=1)):
        want = ("pitch" if shares[list(i).index(k), 1] > shares[list(i).index(k), 0]
                else "bounce") if g == 0 else MODE_KINDS[g + 1]
        assert m.kind[k] == want


def test_catalogue_best_network_the_audits_numbers():
    """Issue 23: 0.450 and 0.476 Hz hold 77-78 % of their kinetic energy in the inerters
    (internal); 1.362 and 1.398 Hz hold 76 % in body bounce and pitch (the body modes)."""
    lam, shares = hand_modes(*CATALOGUE_BEST)
    hz = np.abs(lam) / (2 * math.pi)
    order = np.argsort(hz)
    hz, shares = hz[order], shares[order]
    np.testing.assert_allclose(hz[:4], [0.450, 0.476, 1.362, 1.398], atol=5e-4)
    np.testing.assert_allclose(shares[:2, 4], [0.77, 0.78], atol=0.01)
    np.testing.assert_allclose(shares[2:4, :2].sum(axis=1), [0.76, 0.76], atol=0.01)
    expr, f, r = CATALOGUE_BEST
    m = modes(HalfCar(), Suspension.of(Strut(expr, f), Strut(expr, r)))
    assert m.kind[:4] == ("internal", "internal", "bounce", "pitch")
    got = body_modes_batch(HalfCar(), Suspension(expr, front=f, rear=r))
    zeta = -lam[order].real / np.abs(lam[order])
    np.testing.assert_allclose(got.frequency_hz[0], hz[2:4], rtol=1e-9)
    np.testing.assert_allclose(got.zeta[0], zeta[2:4], rtol=1e-9)
    # the internal pair holds 9-14 % in bounce or pitch, under 20 %: the least damped body
    # mode is the less damped body mode, 1.398 Hz (zeta 0.424 against 0.470)
    np.testing.assert_array_less(shares[:2, :2], 0.2)
    assert zeta[3] < zeta[2]
    assert got.least_frequency_hz[0] == pytest.approx(hz[3], rel=1e-9)
    assert got.least_zeta[0] == pytest.approx(zeta[3], rel=1e-9)


def test_s3b_as_given():
    """The paper's S3b: its 1.45 Hz mode (54 % of its kinetic energy in the body) is a body
    mode, not internal; its 0.128 Hz real mode is an internal relaxation of 1.24 s."""
    s3b = LAYOUTS["S3b"]
    lam, shares = hand_modes(s3b.network.expression, s3b.front.as_dict(), s3b.rear.as_dict())
    m = modes(HalfCar(), Suspension.of(s3b.front, s3b.rear))
    i = matched(m, lam)
    real = np.flatnonzero(lam.imag == 0)
    slow = real[np.argmin(np.abs(lam[real]))]
    assert -1 / lam[slow].real == pytest.approx(1.2387, abs=1e-4)  # s
    k = i[slow]
    assert not m.oscillatory[k] and m.kind[k] == "internal"
    assert m.time_constant[k] == pytest.approx(-1 / lam[slow].real, rel=1e-9)
    fast = int(np.argmin(np.abs(np.abs(lam) / (2 * math.pi) - 1.45)))
    assert shares[fast, :2].sum() == pytest.approx(0.537, abs=0.002)
    assert m.kind[i[fast]] in ("bounce", "pitch")
    assert m.body_mode("bounce") == m.body_mode("pitch") == i[fast]  # a coupled mode
    # ... but the body rings longer elsewhere (test_s3b_ringing_body_mode_is_found)
    assert m.least_damped_body_mode() != i[fast]
    assert np.isnan(m.time_constant[m.oscillatory]).all()


def test_s1_bounce_mode_lies_below_the_springs_only_estimate():
    """S1: the springs-only estimate sqrt(k_ride/m_corner)/2pi is 0.808 Hz at the front
    (tests/test_static.py), but the inerter adds effective mass: the body's bounce mode is
    at 0.630 Hz (the hand model's oscillating mode with the largest bounce share, 32 %), its
    pitch mode at 0.718 Hz (35 % pitch), and the least damped body mode is the pitch mode
    (zeta 0.28 against 0.39): S1 meets body_damping_ratio >= 0.2."""
    s1 = LAYOUTS["S1"]
    lam, shares = hand_modes(s1.network.expression, s1.front.as_dict(), s1.rear.as_dict())
    osc = lam.imag > 0
    j = np.flatnonzero(osc)[np.argmax(shares[osc, 0])]
    assert abs(lam[j]) / (2 * math.pi) == pytest.approx(0.630, abs=5e-4)
    assert shares[j, 0] == pytest.approx(0.32, abs=0.005)
    p = hand_body_mode(lam, shares, 1)
    assert abs(lam[p]) / (2 * math.pi) == pytest.approx(0.718, abs=5e-4)
    zeta = -lam.real / np.abs(lam)
    assert hand_least_damped(lam, shares) == p and zeta[p] == pytest.approx(0.28, abs=0.005)
    assert hand_involved(lam, shares) == {j, p}  # the real modes never count
    got = body_modes_batch(HalfCar(), Suspension.batch(s1.network, s1.front.vector, s1.rear.vector))
    assert got.frequency_hz[0, 0] == pytest.approx(abs(lam[j]) / (2 * math.pi), rel=1e-9)
    assert got.frequency_hz[0, 0] < 0.808
    assert got.frequency_hz[0, 1] == pytest.approx(abs(lam[p]) / (2 * math.pi), rel=1e-9)
    assert got.least_zeta[0] == pytest.approx(zeta[p], rel=1e-9) and got.least_zeta[0] > 0.2
    corner = M_V * B_R / (A_F + B_R)  # kg, the body mass over the front axle
    ride = 1 / (1 / 10000 + 1 / K_T)  # N/m, spring and tyre in series
    assert math.sqrt(ride / corner) / (2 * math.pi) == pytest.approx(0.808, abs=5e-4)


def test_lightly_damped_body_mode_is_the_bounce_mode():
    """Issue 23 item 6's design: its 0.587 Hz mode (zeta 0.015) keeps 55 % of its kinetic
    energy in the inerters, so it is labelled internal, but the body bounces in it more than
    in any other mode (28 %): it is the bounce mode, and bounce_damping_ratio is its 0.015."""
    lam, shares = hand_modes(*LIGHT)
    j = np.argmax(np.where(lam.imag > 0, shares[:, 0], -1))
    zeta = -lam[j].real / abs(lam[j])
    assert zeta == pytest.approx(0.0146, abs=2e-4) and shares[j, 4] > 0.5
    expr, f, r = LIGHT
    m = modes(HalfCar(), Suspension.of(Strut(expr, f), Strut(expr, r)))
    b = m.body_mode("bounce")
    assert m.kind[b] == "internal" and m.zeta[b] == pytest.approx(zeta, rel=1e-9)
    got = body_modes_batch(HalfCar(), Suspension(expr, front=f, rear=r))
    assert got.zeta[0, 0] == pytest.approx(zeta, rel=1e-9)


@pytest.mark.parametrize("expr, front, rear", HAND_CASES)
def test_body_modes_follow_the_rule_on_the_hand_built_model(expr, front, rear):
    """The bounce and pitch modes (the largest share) and the least damped body mode (the
    least damped with 20 % or more in bounce or pitch), by the documented rules applied to
    the hand model's eigenvalues and shares."""
    lam, shares = hand_modes(expr, front, rear)
    m = modes(HalfCar(), Suspension.of(Strut(expr, front), Strut(expr, rear)))
    i = matched(m, lam)
    got = body_modes_batch(HalfCar(), Suspension(expr, front=front, rear=rear))
    for c, dof in enumerate(("bounce", "pitch")):
        k = hand_body_mode(lam, shares, c)
        assert k is not None and m.body_mode(dof) == i[k]
        assert got.zeta[0, c] == pytest.approx(-lam[k].real / abs(lam[k]), rel=1e-9)
        assert got.frequency_hz[0, c] == pytest.approx(abs(lam[k]) / (2 * math.pi), rel=1e-9)
        assert got.share[0, c] == pytest.approx(shares[k, c], abs=1e-9)
    assert set(m.body_involved()) == {int(i[k]) for k in hand_involved(lam, shares)}
    k = hand_least_damped(lam, shares)
    assert m.least_damped_body_mode() == i[k]
    assert got.least_zeta[0] == pytest.approx(-lam[k].real / abs(lam[k]), rel=1e-9)
    assert got.least_frequency_hz[0] == pytest.approx(abs(lam[k]) / (2 * math.pi), rel=1e-9)
    np.testing.assert_allclose(got.least_share[0], shares[k, :2], atol=1e-9)
    assert got.least_zeta[0] <= got.zeta[0].min()


def test_light_design_rings_in_its_bounce_mode():
    """Audit finding 1 on issue 23 item 6's design: its pitch mode (the largest pitch share,
    28 %) is the 1.79 Hz one at zeta 0.34, and pitch_damping_ratio is that mode's own; but
    the 0.683 Hz mode holds 24 % in pitch at zeta 0.032 and the 0.587 Hz bounce mode 28 % in
    bounce at zeta 0.015. body_damping_ratio is the least of these, 0.015."""
    lam, shares = hand_modes(*LIGHT)
    hz, zeta = np.abs(lam) / (2 * math.pi), -lam.real / np.abs(lam)
    k = int(np.argmin(np.abs(hz - 0.683)))
    assert hz[k] == pytest.approx(0.683, abs=5e-4) and lam[k].imag > 0
    assert shares[k, 1] == pytest.approx(0.24, abs=0.005) and shares[k, 0] < 0.2
    assert zeta[k] == pytest.approx(0.032, abs=5e-4)
    b = int(np.argmin(np.abs(hz - 0.587)))
    assert shares[b, 0] == pytest.approx(0.278, abs=0.005)
    assert zeta[b] == pytest.approx(0.0146, abs=2e-4)
    p = np.argmax(np.where(lam.imag > 0, shares[:, 1], -1))
    assert hz[p] == pytest.approx(1.79, abs=0.005) and shares[p, 1] > shares[k, 1]
    assert {b, k, p} <= hand_involved(lam, shares)
    expr, f, r = LIGHT
    got = body_modes_batch(HalfCar(), Suspension(expr, front=f, rear=r))
    assert got.zeta[0, 1] == pytest.approx(zeta[p], rel=1e-9)  # the pitch mode's own
    assert got.frequency_hz[0, 1] == pytest.approx(hz[p], rel=1e-9)
    assert got.least_zeta[0] == pytest.approx(min(zeta[b], zeta[k]), rel=1e-9)
    assert got.least_zeta[0] == pytest.approx(zeta[b], rel=1e-9) and zeta[b] < 0.2
    assert got.least_frequency_hz[0] == pytest.approx(hz[b], rel=1e-9)


def test_s3b_ringing_body_mode_is_found():
    """Audit finding 1: S3b's 0.552 Hz mode (zeta 0.043) holds 22 % of its kinetic energy in
    bounce (36 % in the body); the largest bounce share, 27 %, is the 1.45 Hz mode's at zeta
    0.48, S3b's bounce and pitch mode. bounce_damping_ratio is that mode's 0.48;
    body_damping_ratio is the 0.043 at 0.552 Hz."""
    s3b = LAYOUTS["S3b"]
    lam, shares = hand_modes(s3b.network.expression, s3b.front.as_dict(), s3b.rear.as_dict())
    hz = np.abs(lam) / (2 * math.pi)
    k = int(np.argmin(np.where(lam.imag > 0, np.abs(hz - 0.552), np.inf)))
    assert hz[k] == pytest.approx(0.552, abs=5e-4)
    assert shares[k, 0] == pytest.approx(0.216, abs=0.002)
    assert shares[k, :2].sum() == pytest.approx(0.36, abs=0.005)
    zeta = -lam[k].real / abs(lam[k])
    assert zeta == pytest.approx(0.043, abs=5e-4)
    got = body_modes_batch(HalfCar(), Suspension.of(s3b.front, s3b.rear))
    np.testing.assert_allclose(got.frequency_hz[0], 1.449, atol=5e-4)
    np.testing.assert_allclose(got.zeta[0], 0.483, atol=5e-4)
    assert got.least_zeta[0] == pytest.approx(zeta, rel=1e-9)
    assert got.least_frequency_hz[0] == pytest.approx(hz[k], rel=1e-9)


def test_output_descriptions_state_the_threshold():
    from lti.modes import BODY_MODE_SHARE
    from lti.outputs import REGISTRY

    assert f"{100 * BODY_MODE_SHARE:.0f} %" in REGISTRY["body_damping_ratio"].description
    for n in ("bounce_damping_ratio", "pitch_damping_ratio"):
        assert "own" in REGISTRY[n].description
        assert "body_damping_ratio" in REGISTRY[n].description


def test_an_overdamped_body_has_no_bounce_mode():
    """k = 1 kN/m, c = 3 kN s/m: the body's bounce and pitch lie in real modes (zeta about 4
    against sqrt(k m_corner)); only the wheel hops oscillate, with a bounce share of 7-8 %
    against 80 % in the real modes: no bounce mode, damping ratio 1, frequency 0."""
    s = Strut("k | c", dict(k=1000.0, c=3000.0))
    m = modes(HalfCar(), Suspension.of(s, s))
    assert m.body_mode("bounce") is None and m.body_mode("pitch") is None
    assert max(m.shares[~m.oscillatory, 0]) > 0.75 > 0.1 > max(m.shares[m.oscillatory, 0])
    assert m.least_damped_body_mode() is None and len(m.body_involved()) == 0
    got = body_modes_batch(HalfCar(), Suspension.batch("k | c", [[1000.0, 3000.0]],
                                                       [[1000.0, 3000.0]]))
    assert np.all(got.zeta == 1) and np.all(got.frequency_hz == 0) and not got.found.any()
    assert got.least_zeta[0] == 1 and got.least_omega[0] == 0 and not got.least_found[0]


def test_body_modes_batch_equals_each_design():
    rng = np.random.default_rng(23)
    net = Network("k1 | (b - (k2 | c))")
    fp = np.column_stack([rng.uniform(1e4, 3e4, 12), rng.uniform(50, 800, 12),
                          rng.uniform(1e3, 3e4, 12), rng.uniform(500, 5000, 12)])
    rp = fp * rng.uniform(0.7, 1.3, fp.shape)
    fp[0] = rp[0] = [1000.0, 50.0, 1000.0, 5000.0]  # a heavily damped one
    got = body_modes_batch(HalfCar(), Suspension.batch(net, fp, rp))
    for i, m in enumerate(modes_batch(HalfCar(), Suspension.batch(net, fp, rp))):
        for c, dof in enumerate(("bounce", "pitch")):
            j = m.body_mode(dof)
            assert got.found[i, c] == (j is not None)
            if j is None:
                assert got.zeta[i, c] == 1 and got.omega[i, c] == 0
            else:
                assert got.omega[i, c] == m.omega[j] and got.zeta[i, c] == m.zeta[j]
                assert got.share[i, c] == m.shares[j, c]
        j = m.least_damped_body_mode()
        assert got.least_found[i] == (j is not None)
        if j is None:
            assert got.least_zeta[i] == 1 and got.least_omega[i] == 0
        else:
            assert got.least_omega[i] == m.omega[j] and got.least_zeta[i] == m.zeta[j]
            np.testing.assert_array_equal(got.least_share[i], m.shares[j, :2])


def test_frequencies_carry_their_unit():
    """``omega`` is rad/s, the ``*_hz`` names Hz (issue 24: a name says its unit)."""
    m = modes(HalfCar(), "S1")
    np.testing.assert_allclose(m.frequency_hz, m.omega / (2 * math.pi), rtol=1e-15)
    b = body_modes_batch(HalfCar(), Suspension("S1"))
    np.testing.assert_allclose(b.frequency_hz, b.omega / (2 * math.pi), rtol=1e-15)
    np.testing.assert_allclose(b.least_frequency_hz, b.least_omega / (2 * math.pi), rtol=1e-15)
    j = m.body_mode("bounce")
    assert b.frequency_hz[0, 0] == pytest.approx(m.frequency_hz[j], rel=1e-12)
