import math

import numpy as np
import pytest

from lti.suspension import Suspension
from lti.vehicle import DEFAULT_TIRE_STIFFNESS, HalfCar


def test_defaults_are_table_2():
    v = HalfCar()
    # Table 2 of the paper
    assert (v.body_mass, v.pitch_inertia, v.front_unsprung_mass, v.rear_unsprung_mass) == (
        690.0, 1222.0, 40.0, 45.0)
    assert (v.a, v.b) == (1.3, 1.5)
    # the paper gives no tyre stiffness (NOTES 6): 200 kN/m on both axles is our documented
    # default (README "Conventions", Tyre stiffness)
    assert v.front_tire_stiffness == v.rear_tire_stiffness == DEFAULT_TIRE_STIFFNESS == 200e3
    assert v.wheelbase == pytest.approx(2.8)


@pytest.mark.parametrize("field", ["body_mass", "pitch_inertia", "front_unsprung_mass",
                                   "rear_unsprung_mass", "a", "b", "front_tire_stiffness",
                                   "rear_tire_stiffness"])
@pytest.mark.parametrize("bad, error", [(0.0, ValueError), (-1.0, ValueError),
                                        (math.inf, ValueError), (math.nan, ValueError),
                                        ("690", TypeError), (True, TypeError)])
def test_every_field_validated(field, bad, error):
    with pytest.raises(error, match=f"{field} must be a positive finite number, got"):
        HalfCar(**{field: bad})


def test_frozen_and_tire_copy():
    v = HalfCar()
    with pytest.raises(AttributeError):
        v.a = 2.0
    w = v.with_tire_stiffness(150e3)
    assert w.front_tire_stiffness == w.rear_tire_stiffness == 150e3
    with pytest.raises(ValueError, match="front_tire_stiffness"):
        v.with_tire_stiffness(-5)


def test_model_pieces_from_the_equations():
    """Levers, mass and tyre matrices written out from eqs (1)-(4) by hand."""
    v = HalfCar(a=1.2, b=1.6, front_tire_stiffness=190e3, rear_tire_stiffness=210e3)
    gf, gr = v.levers()
    # z_vf - z_f = z_v - a phi - z_f ; z_vr - z_r = z_v + b phi - z_r   (eq 4)
    assert gf.tolist() == [1.0, -1.2, -1.0, 0.0] and gr.tolist() == [1.0, 1.6, 0.0, -1.0]
    assert v.point_lever(1.2).tolist() == [1.0, -1.2, 0.0, 0.0]
    assert np.diag(v.mass_matrix()).tolist() == [690.0, 1222.0, 40.0, 45.0]
    Kt, Tw = v.tire_matrices()
    assert np.diag(Kt).tolist() == [0, 0, 190e3, 210e3]
    assert Tw.tolist() == [[0, 0], [0, 0], [190e3, 0], [0, 210e3]]


def test_output_rows_by_hand():
    v = HalfCar()
    pos = np.eye(4)
    acc = 2 * np.eye(4)
    C, D = v.output_rows(pos, acc, np.ones((4, 2)))
    assert C[0].tolist() == [2, 0, 0, 0] and C[1].tolist() == [0, 2, 0, 0]
    assert C[2].tolist() == [1, -1.3, -1, 0] and C[3].tolist() == [1, 1.5, 0, -1]
    assert C[4].tolist() == [0, 0, -200e3, 0] and D[4].tolist() == [200e3, 0]
    assert D[0].tolist() == [1, 1] and D[2].tolist() == [0, 0]


def test_vehicle_file_of_table_2_reproduces_the_defaults(tmp_path):
    f = tmp_path / "car.toml"
    f.write_text(HalfCar().to_toml())
    assert HalfCar.from_toml(f) == HalfCar()
    f.write_text("[vehicle]\nbody_mass = 900\n")
    assert HalfCar.from_toml(f) == HalfCar(body_mass=900.0)


@pytest.mark.parametrize("text, msg", [
    ("[vehicle]\nmass = 3\n", "unknown key 'mass'"),
    ("[vehicle]\nbody_mass = 'heavy'\n", "body_mass must be a number"),
    ("[vehicle]\na = -1\n", "a must be a positive finite number"),
    ("[car]\na = 1\n", "exactly one \\[vehicle\\] table"),
    ("[vehicle\n", "not valid TOML"),
])
def test_bad_vehicle_files_name_the_key(tmp_path, text, msg):
    f = tmp_path / "car.toml"
    f.write_text(text)
    with pytest.raises(ValueError, match=msg):
        HalfCar.from_toml(f)


def test_changed_vehicle_against_first_principles():
    import sys

    sys.path.insert(0, str(__import__("pathlib").Path(__file__).parent))
    from conftest import dynamic_stiffness_response, frequency_rms

    from lti.norm import rms
    from lti.presets import LAYOUTS
    from lti.road import Road

    v = HalfCar(body_mass=1100, pitch_inertia=1800, a=1.1, b=1.7, front_unsprung_mass=50,
                rear_tire_stiffness=250e3)
    lay, road, u = LAYOUTS["S1"], Road.iso("B"), 20.0
    got = np.array(list(rms(v, Suspension.of(lay.front, lay.rear), road, u).values()))
    ref = frequency_rms(lambda w: dynamic_stiffness_response(v, lay.front, lay.rear, w), road,
                        u, v.wheelbase / u)
    np.testing.assert_allclose(got, ref, rtol=1e-7)


@pytest.mark.parametrize("value, shown", [(np.float64(-1.0), "-1.0"),
                                          (np.float64(1e300), "1e+300"),
                                          (np.int64(0), "0"), (np.float32(-2.5), "-2.5")])
def test_refusals_show_numpy_numbers_as_plain_numbers(value, shown):
    """issue 23 item 16: ``got -1.0``, never ``got np.float64(-1.0)`` (lti._validate)."""
    field = "a" if abs(value) > 1 else "body_mass"
    with pytest.raises(ValueError) as e:
        HalfCar(**{field: value})
    assert str(e.value).endswith(f"got {shown}") and "np." not in str(e.value)


def _file(tmp_path, name, values):
    path = tmp_path / name
    path.write_text("[vehicle]\n" + "".join(f"{k} = {v!r}\n" for k, v in values.items()))
    return str(path)


def test_the_vehicle_line_says_the_rest_as_table_2_only_when_keys_were_left_out(tmp_path):
    """audit 12 (issue 23, item 15): a file that gives every key, changing only body_mass,
    does not get "(the rest as Table 2)"."""

    given = {k: v for k, v in HalfCar().as_dict().items() if v is not None}  # TOML: no None
    every = {**given, "body_mass": 850.0}
    full = HalfCar.from_toml(_file(tmp_path, "full.toml", every))
    part = HalfCar.from_toml(_file(tmp_path, "part.toml", {"body_mass": 850.0}))
    assert full == part  # the same car; only what the files gave differs
    assert full.given_keys == frozenset(every) and part.given_keys == {"body_mass"}
    assert full.describe("full.toml") == \
        "full.toml: body_mass 850 kg (every other key given, each equal to Table 2's)"
    assert part.describe("part.toml") == "part.toml: body_mass 850 kg (the rest as " \
                                                  "Table 2)"
    table2 = HalfCar.from_toml(_file(tmp_path, "t2.toml", given))
    assert "the rest" not in table2.describe() and "our choice" not in \
        table2.describe()
    assert "our choice" in HalfCar().describe()  # the tyres: Table 2 gives none
    # --kt gives the tyres: the keys left out stay left out
    assert part.with_tire_stiffness(250e3).given_keys == {
        "body_mass", "front_tire_stiffness", "rear_tire_stiffness"}
    assert HalfCar().with_tire_stiffness(250e3).given_keys is None
