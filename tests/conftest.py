"""Shared fixtures and independent reference helpers for the tests."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from lti.vehicle import HalfCar


@pytest.fixture(autouse=True)
def _no_measurement_warm_up(monkeypatch):
    """In-process estimates skip :func:`lti.budget.measure`'s 0.1 s warm-up: it steadies a
    timing on an idle processor (reports/bench.md checks estimates against actual times),
    and in hundreds of tests it is only waiting.  Commands run as subprocesses keep it."""
    import lti.budget

    monkeypatch.setattr(lti.budget, "MEASURE_WARM", 0.0)


@pytest.fixture
def vehicle():
    return HalfCar()


def dynamic_stiffness_response(vehicle: HalfCar, front, rear, omega):
    """Road-to-output frequency response from first principles, independent of lti.model.

    Builds the 4x4 dynamic stiffness ``-w^2 M + K_t + sum g g^T (j w) Y(j w)`` from the
    *symbolic* admittance (sympy) of each strut and the equations of motion written out by
    hand, and solves it at each frequency.  Returns H of shape (len(omega), 6, 2), or
    (len(omega), 7, 2) for a car with a seat (``seat_acc`` last).
    """
    from types import SimpleNamespace

    s = sp.Symbol("s")
    yf = sp.lambdify([s, *[sp.Symbol(n, positive=True) for n in front.network.names]],
                     front.network.admittance(s), "numpy")
    yr = sp.lambdify([s, *[sp.Symbol(n, positive=True) for n in rear.network.names]],
                     rear.network.admittance(s), "numpy")
    w = np.asarray(omega, dtype=float)
    jw = 1j * w
    return _dynamic_stiffness(vehicle, SimpleNamespace(value=yf(jw, *front.vector)),
                              SimpleNamespace(value=yr(jw, *rear.vector)), w)


def _dynamic_stiffness(vehicle, yf, yr, w):
    """Solve the hand-written 4x4 dynamic stiffness for strut admittances Y(jw) (arrays),
    with the car's installation: motion ratios, top mounts, tyre dampers; with a seat, 5x5
    (the seat's coordinate last) and a 7th output, the seat's acceleration."""
    a, b = vehicle.a, vehicle.b
    gf = np.array([1.0, -a, -1.0, 0.0])
    gr = np.array([1.0, b, 0.0, -1.0])
    ktf, ktr = vehicle.front_tire_stiffness, vehicle.rear_tire_stiffness
    M = np.diag([vehicle.body_mass, vehicle.pitch_inertia, vehicle.front_unsprung_mass,
                 vehicle.rear_unsprung_mass])
    Kt = np.diag([0, 0, ktf, ktr])
    jw = 1j * w
    ctf, ctr = vehicle.front_tire_damping, vehicle.rear_tire_damping

    def at_wheel(axle, y):
        # the strut's dynamic stiffness j w Y, in series with a top mount k_m + j w c_m
        # (1/Z = 1/Z_strut + 1/Z_mount), times the motion ratio squared (force r F at the
        # wheel for travel r x at the strut)
        z = jw * y
        km = getattr(vehicle, f"{axle}_top_mount_stiffness")
        if km is not None:
            zm = km + jw * getattr(vehicle, f"{axle}_top_mount_damping")
            z = z * zm / (z + zm)
        return getattr(vehicle, f"{axle}_motion_ratio") ** 2 * z

    jw = 1j * w
    Zf = at_wheel("front", yf.value)[:, None, None]
    Zr = at_wheel("rear", yr.value)[:, None, None]
    Ct = np.diag([0, 0, ctf, ctr])
    Z = (-(w**2)[:, None, None] * M + Kt + jw[:, None, None] * Ct + Zf * np.outer(gf, gf)
         + Zr * np.outer(gr, gr))
    F = np.zeros((len(w), 4, 2), dtype=complex)
    F[:, 2, 0], F[:, 3, 1] = ktf + jw * ctf, ktr + jw * ctr  # the tyre spring and damper
    seat = vehicle.seat
    if seat is not None:
        # a 5th coordinate z_s: the seat mass m_s on its cushion k_s + j w c_s, which stands
        # on the floor z_p = z_v - x phi = gs . q (its force pulls the floor and the seat
        # together: the stiffness of a spring between gs . q and z_s)
        gs = np.array([1.0, -seat.position, 0.0, 0.0])
        zc = (seat.stiffness + jw * seat.damping)[:, None, None]
        Z5 = np.zeros((len(w), 5, 5), dtype=complex)
        Z5[:, :4, :4] = Z + zc * np.outer(gs, gs)
        Z5[:, :4, 4] = Z5[:, 4, :4] = -zc[:, :, 0] * gs
        Z5[:, 4, 4] = -(w**2) * (seat.mass + seat.driver_mass) + zc[:, 0, 0]
        Z, F = Z5, np.concatenate([F, np.zeros((len(w), 1, 2))], axis=1)
    q = np.linalg.solve(Z, F)  # (nw, 4, 2), or (nw, 5, 2) with a seat
    H = np.zeros((len(w), 6 if seat is None else 7, 2), dtype=complex)
    H[:, 0] = -(w**2)[:, None] * q[:, 0]
    H[:, 1] = -(w**2)[:, None] * q[:, 1]
    H[:, 2] = np.einsum("i,wij->wj", gf, q[:, :4])
    H[:, 3] = np.einsum("i,wij->wj", gr, q[:, :4])
    H[:, 4] = ktf * (np.array([1, 0]) - q[:, 2])  # the tyre spring's part of the load
    H[:, 5] = ktr * (np.array([0, 1]) - q[:, 3])
    if seat is not None:
        H[:, 6] = -(w**2)[:, None] * q[:, 4]  # seat_acc
    return H


def road_psd_two_sided(road, omega, speed):
    """Two-sided temporal PSD (m^2 s/rad) written from eq (22)'s spatial PSD with the n1 cut-off.

    One-sided spatial G(n) = G_q(n0) n0^2 / (n^2 + n1^2) (m^3) -> one-sided temporal G(n)/u
    per Hz -> two-sided per rad/s divide by 4 pi.  Written here from the formula, not taken
    from lti.road.
    """
    n = omega / (2 * math.pi * speed)
    G = road.gq0 * road.n0**2 / (n**2 + road.n1**2)
    return G / speed / (4 * math.pi)


def gauss_nodes(edges, order=24):
    """Composite Gauss-Legendre nodes and weights over the panels ``edges``."""
    x, wts = np.polynomial.legendre.leggauss(order)
    mid, half = (edges[1:] + edges[:-1]) / 2, (edges[1:] - edges[:-1]) / 2
    return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * wts).ravel()


def frequency_rms(response, road, speed, tau=None, panels=256):
    """RMS of outputs with road-to-output response ``response(w) -> (nw, p, 2)``.

    ``var = 2 int_0^inf |H_f + H_r e^{-j w tau}|^2 S dw`` by composite Gauss-Legendre
    (``tau=None``: independent wheel inputs, no cross term).  The smooth part
    |H_f|^2 + |H_r|^2 is integrated in theta with w = 10 tan(theta) over [0, inf); the
    oscillating cross term 2 Re(H_f conj(H_r) e^{j w tau}), which decays fast, on linear
    grids over [0, 50] and [50, 3000] rad/s, with panels much shorter than its period
    2 pi/tau and than the road PSD's corner 2 pi n1 u.
    """
    th, wt = gauss_nodes(np.linspace(0.0, math.pi / 2, panels + 1))
    w = 10.0 * np.tan(th)
    H = response(w)
    g = np.abs(H[:, :, 0]) ** 2 + np.abs(H[:, :, 1]) ** 2
    S = road_psd_two_sided(road, w, speed) * 10.0 / np.cos(th) ** 2 * wt
    var = 2.0 * (g * S[:, None]).sum(axis=0)
    if tau is not None:
        w, wt = gauss_nodes(np.concatenate([np.linspace(0.0, 50.0, panels + 1),
                                            np.linspace(50.0, 3000.0, 2 * panels + 1)[1:]]))
        H = response(w)
        cross = 2.0 * (H[:, :, 0] * H[:, :, 1].conj() * np.exp(1j * w * tau)[:, None]).real
        var += 2.0 * (cross * (road_psd_two_sided(road, w, speed) * wt)[:, None]).sum(axis=0)
    return np.sqrt(var)


def tree_admittance(network, values, s):
    """Y(s) of a network by direct complex recursion over its tree (no polynomials, no sympy).

    Independent of lti.network's arithmetic: springs k/s, dampers c, inerters b s; parallel
    adds admittances, series adds impedances.  ``s`` is an array of complex frequencies.
    """
    from lti.network import Element, Parallel

    def y(node):
        if isinstance(node, Element):
            v = values[node.name]
            return {"k": v / s, "c": v + 0 * s, "b": v * s}[node.kind]
        parts = [y(p) for p in node.parts]
        if isinstance(node, Parallel):
            return sum(parts)
        return 1.0 / sum(1.0 / p for p in parts)

    return y(network.tree)


def tree_response(vehicle, front, rear, omega):
    """Like :func:`dynamic_stiffness_response`, with :func:`tree_admittance` (any size)."""
    from types import SimpleNamespace

    w = np.asarray(omega, dtype=float)
    jw = 1j * w
    yf = tree_admittance(front.network, front.as_dict(), jw)
    yr = tree_admittance(rear.network, rear.as_dict(), jw)
    return _dynamic_stiffness(vehicle, SimpleNamespace(value=yf), SimpleNamespace(value=yr), w)


def random_network(rng, n_elements: int) -> str:
    """A random series-parallel network of ``n_elements`` with a static path and damping.

    ``k0 | c0 | T`` where T is a random tree of the remaining elements (kinds drawn at
    random), so the strut always has static stiffness and a damper across it.
    """
    count = {"k": 0, "c": 0, "b": 0}

    def leaf():
        kind = "kcb"[rng.integers(3)]
        count[kind] += 1
        return f"{kind}{count[kind]}"

    def tree(n, op):
        if n == 1:
            return leaf()
        split = int(rng.integers(1, n))
        other = "-" if op == "|" else "|"
        return f"({tree(split, other)} {op} {tree(n - split, other)})"

    rest = n_elements - 2
    return "k0 | c0" + (f" | {tree(rest, '-')}" if rest > 0 else "")


def random_values(rng, names):
    """Log-uniform values: springs 1e3-1e5 N/m, dampers 1e2-5e3 N s/m, inerters 10-800 kg."""
    span = {"k": (1e3, 1e5), "c": (1e2, 5e3), "b": (10.0, 800.0)}
    return {n: float(np.exp(rng.uniform(*np.log(span[n[0]])))) for n in names}


def run_cli(capsys, *argv):
    """(exit status, stdout, stderr) of ``halfcar *argv`` run in this process (argparse's
    own exits, --help and usage errors, give their status too)."""
    from lti.app.cli import main  # lazy: the CLI only for the tests that run it

    try:
        code = main(list(argv))
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else 1
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def full_file(tmp_path, capsys):
    """The default full car's vehicle file, as ``halfcar vehicle --full`` prints it."""
    code, out, _ = run_cli(capsys, "vehicle", "--full")
    assert code == 0
    path = tmp_path / "full.toml"
    path.write_text(out)
    return str(path)
