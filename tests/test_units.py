"""Numbers with units on the command line (lti/units.py).  Reference factors: SI
definitions (1 km/h = 1/3.6 m/s; 1 mph = 0.44704 m/s exactly, by the international yard
and pound agreement of 1959; standard gravity 9.80665 m/s^2, CGPM 1901)."""

from __future__ import annotations

import json

import pytest
from conftest import run_cli

from lti.units import UNITS, element_quantity, parse_quantity


@pytest.mark.parametrize("text, quantity, si", [
    ("90km/h", "speed", 25.0), ("25 m/s", "speed", 25.0), ("50 mph", "speed", 22.352),
    ("10kN/m", "stiffness", 1e4), ("25 N/mm", "stiffness", 2.5e4), ("0.2MN/m", "stiffness",
                                                                     2e5),
    ("1.5kNs/m", "damping", 1500.0), ("1.5 kN.s/m", "damping", 1500.0),
    ("1500 N s/m", "damping", 1500.0), ("1.5 kN·s/m", "damping", 1500.0),
    ("80mm", "length", 0.08), ("8 cm", "length", 0.08), ("0.3t", "mass", 300.0),
    ("20ms", "time", 0.02), ("2kN", "force", 2000.0), ("0.5g", "acceleration", 4.903325),
    ("3e4", "stiffness", 3e4), (" -2.5 ", "length", -2.5),
])
def test_units_convert_to_si(text, quantity, si):
    v, unit = parse_quantity(text, quantity, "--x")
    assert v == pytest.approx(si, rel=1e-15)
    assert unit == (not text.strip().lstrip("-").replace(".", "").replace("e", "").isdigit())


@pytest.mark.parametrize("text, quantity, message", [
    ("10kN/m", "speed", "--x: 'kN/m' is a unit of stiffness; a speed is expected, in m/s, "
                        "km/h, kph, mph (a bare number is in m/s)"),
    ("5 furlong", "length", "--x: unknown unit 'furlong'; a length is expected"),
    ("abc", "length", "--x: expected a number, got 'abc'"),
    ("nan", "length", "--x: expected a finite number"),
    ("1e999", "length", "--x: expected a finite number"),
    ("", "length", "--x: expected a number"),
])
def test_bad_units_are_refused(text, quantity, message):
    with pytest.raises(ValueError) as e:
        parse_quantity(text, quantity, "--x")
    assert str(e.value).startswith(message)


def test_every_quantity_has_its_si_unit_first():
    assert all(next(iter(t.values())) == 1.0 for t in UNITS.values())
    assert element_quantity("front.k2") == "stiffness" and element_quantity("c") == "damping"
    assert element_quantity("b1") == "mass" and element_quantity("x") is None



def _check(capsys, *argv):
    code, out, err = run_cli(capsys, "check", *argv, "--json")
    assert code == 0, err
    return json.loads(out), err


def test_the_command_line_takes_units(capsys):
    a, _ = _check(capsys, "--layout", "S1", "--speed", "36km/h", "--front",
                  "k=17kN/m,c=1.5kNs/m,b=0.3t", "--kt", "180kN/m")
    b, _ = _check(capsys, "--layout", "S1", "--speed", "10", "--front",
                  "k=17000,c=1500,b=300", "--kt", "180000")
    assert a["J"] == b["J"] and a["inputs"]["speed"] == 10.0
    c, _ = _check(capsys, "--layout", "S1", "--sag-max", "400mm", "--static-stiffness",
                  "9kN/m:120kN/m", "--profile", "B@50km/h:1")
    d, _ = _check(capsys, "--layout", "S1", "--sag-max", "0.4", "--static-stiffness",
                  "9000:120000", "--profile", "B@13.88888888888889:1")
    assert c["constraints"] == d["constraints"]
    assert c["J"] == pytest.approx(d["J"], rel=1e-12)  # one condition: check's own form


def test_a_motorway_speed_without_a_unit_is_questioned(capsys):
    _, err = _check(capsys, "--layout", "S1", "--speed", "90")
    assert err == "halfcar: warning: a speed of 90 m/s is 324 km/h; give 90km/h if km/h " \
                  "was meant\n"
    _, err = _check(capsys, "--layout", "S1", "--speed", "90km/h")
    assert err == ""


def test_a_wrong_unit_is_one_error_line(capsys):
    code, _, err = run_cli(capsys, "check", "--layout", "S1", "--speed", "10kN/m")
    assert code == 2 and err.count("\n") == 1 and "'kN/m' is a unit of stiffness" in err
    code, _, err = run_cli(capsys, "check", "--layout", "S1", "--front", "k=17km/h")
    assert code == 2 and "--front k: 'km/h' is a unit of speed; a stiffness is expected" in err


@pytest.mark.parametrize("text, si, echoed", [
    ("50km/h", 50 / 3.6, "50km/h"), (" 90 KM/H ", 25.0, "90km/h"), ("13.9", 13.9, "13.9"),
    ("1.5 kN s/m", 1500.0, "1.5kNs/m"),
])
def test_a_value_is_echoed_in_the_unit_it_was_given_in(text, si, echoed):
    from lti.units import as_given

    quantity = "damping" if "N" in text else "speed"
    v, shown = as_given(text, quantity, "--x")
    assert v == pytest.approx(si, rel=1e-15) and shown == echoed
