"""Shared fixtures and independent reference helpers for the tests."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from lti.vehicle import HalfCar


@pytest.fixture
def vehicle():
    return HalfCar()


def dynamic_stiffness_response(vehicle: HalfCar, front, rear, omega):
    """Road-to-output frequency response from first principles, independent of lti.model.

    Builds the 4x4 dynamic stiffness ``-w^2 M + K_t + sum g g^T (j w) Y(j w)`` from the
    *symbolic* admittance (sympy) of each strut and the equations of motion written out by
    hand, and solves it at each frequency.  Returns H of shape (len(omega), 6, 2).
    """
    s = sp.Symbol("s")
    yf = sp.lambdify([s, *[sp.Symbol(n, positive=True) for n in front.network.names]],
                     front.network.admittance(s), "numpy")
    yr = sp.lambdify([s, *[sp.Symbol(n, positive=True) for n in rear.network.names]],
                     rear.network.admittance(s), "numpy")
    a, b = vehicle.a, vehicle.b
    gf = np.array([1.0, -a, -1.0, 0.0])
    gr = np.array([1.0, b, 0.0, -1.0])
    ktf, ktr = vehicle.front_tire_stiffness, vehicle.rear_tire_stiffness
    M = np.diag([vehicle.body_mass, vehicle.pitch_inertia, vehicle.front_unsprung_mass,
                 vehicle.rear_unsprung_mass])
    Kt = np.diag([0, 0, ktf, ktr])
    w = np.asarray(omega, dtype=float)
    jw = 1j * w
    Zf = (jw * yf(jw, *front.vector))[:, None, None]
    Zr = (jw * yr(jw, *rear.vector))[:, None, None]
    Z = -(w**2)[:, None, None] * M + Kt + Zf * np.outer(gf, gf) + Zr * np.outer(gr, gr)
    F = np.zeros((4, 2), dtype=complex)
    F[2, 0], F[3, 1] = ktf, ktr
    q = np.linalg.solve(Z, np.broadcast_to(F, Z.shape[:1] + F.shape))  # (nw, 4, 2)
    H = np.zeros((len(w), 6, 2), dtype=complex)
    H[:, 0] = -(w**2)[:, None] * q[:, 0]
    H[:, 1] = -(w**2)[:, None] * q[:, 1]
    H[:, 2] = np.einsum("i,wij->wj", gf, q)
    H[:, 3] = np.einsum("i,wij->wj", gr, q)
    H[:, 4] = ktf * (np.array([1, 0]) - q[:, 2])
    H[:, 5] = ktr * (np.array([0, 1]) - q[:, 3])
    return H
