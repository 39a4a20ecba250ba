import math

import pytest

from lti.vehicle import DEFAULT_TIRE_STIFFNESS, HalfCar


def test_defaults_are_table_2():
    v = HalfCar()
    # Table 2 of the paper
    assert (v.body_mass, v.pitch_inertia, v.front_unsprung_mass, v.rear_unsprung_mass) == (
        690.0, 1222.0, 40.0, 45.0)
    assert (v.a, v.b) == (1.3, 1.5)
    assert v.front_tire_stiffness == v.rear_tire_stiffness == DEFAULT_TIRE_STIFFNESS
    assert v.wheelbase == pytest.approx(2.8)


@pytest.mark.parametrize("field", ["body_mass", "pitch_inertia", "front_unsprung_mass",
                                   "rear_unsprung_mass", "a", "b", "front_tire_stiffness",
                                   "rear_tire_stiffness"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan, "690", True])
def test_every_field_validated(field, bad):
    with pytest.raises(ValueError, match=f"{field} must be a positive finite number, got"):
        HalfCar(**{field: bad})


def test_frozen_and_tire_copy():
    v = HalfCar()
    with pytest.raises(AttributeError):
        v.a = 2.0
    w = v.with_tire_stiffness(150e3)
    assert w.front_tire_stiffness == w.rear_tire_stiffness == 150e3
    with pytest.raises(ValueError, match="front_tire_stiffness"):
        v.with_tire_stiffness(-5)
