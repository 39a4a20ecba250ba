import math

import numpy as np
import pytest

from lti.paper import TABLE4
from nonlinear.fluid_inerter import (
    DEFAULT_F0,
    FluidInerter,
    FluidParams,
    HelixGeometry,
    Oil,
    table4_params,
    viscosity_from_table4,
)


def test_eq14_by_hand():
    g = HelixGeometry()
    A1 = math.pi / 4 * (0.063**2 - 0.025**2)  # bore 63 mm, rod 25 mm
    A2 = math.pi / 4 * 0.0025**2  # tube 2.5 mm
    fi = FluidInerter(1.0)
    assert g.piston_area == pytest.approx(A1)
    assert fi.b == pytest.approx(870.0 * 1.0 * A1**2 / A2)  # eq (14), rho = 870


def test_eq21_by_hand():
    fi = FluidInerter(2.0, oil=Oil(900.0, 0.05))
    A1, A2 = fi.geometry.piston_area, fi.geometry.tube_area
    Dh, R = 0.0025, 0.05
    assert fi.c1 == pytest.approx(0.03426 * 2 * 900 * 2 * A1 / math.sqrt(Dh * R) * (A1 / A2) ** 2)
    assert fi.c2 == pytest.approx(17.54 * 2 * 0.05 * 2 * A1 / Dh**2 * (A1 / A2))


@pytest.mark.parametrize("b", [50.0, 361.0, 800.0])
def test_inverse_length(b):
    assert FluidInerter.for_inertance(b).b == pytest.approx(b, rel=1e-12)


def test_table4_against_eq21():
    """NOTES 14-15: Table 4's c2/b is eq (21)'s with an oil of ~1.0e-4 m^2/s; its c1 is not."""
    nus = [viscosity_from_table4(b, c2) for b, _, c2 in TABLE4]
    assert np.ptp(nus) / np.mean(nus) < 0.01  # one consistent viscosity for the three rows
    assert np.mean(nus) == pytest.approx(1.03e-4, rel=0.01)
    for b, c1, _ in TABLE4:
        geo = FluidInerter.for_inertance(b)
        # eq (21) with the same geometry gives a c1 about 1000 times Table 4's
        assert 500 < geo.c1 / c1 < 2000


def test_table4_nearest_row():
    assert table4_params(455.0).c2 == pytest.approx(2.734e5)
    assert table4_params(343.0).c1 == pytest.approx(1015.0)
    assert table4_params(800.0).f0 == DEFAULT_F0


def test_validation():
    with pytest.raises(ValueError, match="rho must be a positive finite number"):
        Oil(rho=0)
    with pytest.raises(ValueError, match="rod_diameter must be less than bore_diameter"):
        HelixGeometry(bore_diameter=0.02, rod_diameter=0.025)
    with pytest.raises(ValueError, match="c1 must be a non-negative finite number, got -1"):
        FluidParams(c1=-1)
    with pytest.raises(ValueError, match="length must be a positive finite number"):
        FluidInerter(0.0)
    with pytest.raises(ValueError, match="b must be a positive finite number"):
        FluidInerter.for_inertance(-5.0)
    assert FluidParams().ideal and FluidParams(c2=3.0).linear and not FluidParams(f0=1).linear
