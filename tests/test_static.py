"""Static stiffness, loads, sag, ride rate (k_ride, N/m) and the springs-only ride-frequency
estimate (lti/static.py) against hand arithmetic.

The reference numbers are written out below from the formulas, for the paper's Table 2
car (m = 690 kg, a = 1.3 m, b = 1.5 m, m_f = 40 kg, m_r = 45 kg; tyres 200 kN/m, our
documented choice) and standard gravity g = 9.80665 m/s^2:

* corner masses m b/(a+b) = 690*1.5/2.8 = 369.642857 kg, m a/(a+b) = 690*1.3/2.8 =
  320.357143 kg;
* strut loads g m_corner: 9.80665*369.642857 = 3624.958125 N, 9.80665*320.357143 =
  3141.630375 N;
* wheel loads g (m_corner + m_wheel): 9.80665*409.642857 = 4017.224125 N,
  9.80665*365.357143 = 3582.929625 N.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from lti.network import Network, Strut
from lti.presets import LAYOUTS
from lti.static import AXLES, StaticResponse, static_response, static_response_batch
from lti.suspension import Suspension
from lti.vehicle import HalfCar

STRUT_LOADS = [3624.958125, 3141.630375]  # N, module docstring
WHEEL_LOADS = [4017.224125, 3582.929625]  # N, module docstring


def test_s0_by_hand(vehicle):
    st = static_response(vehicle, Suspension.of(LAYOUTS["S0"].front, LAYOUTS["S0"].rear))
    assert AXLES == ("front", "rear") and isinstance(st, StaticResponse)
    # S0 springs (Table 3): k_f = 17000 N/m, k_r = 22000 N/m, all of k0 (k | c)
    np.testing.assert_allclose(st.stiffness, [17000.0, 22000.0], rtol=1e-15)
    np.testing.assert_allclose(st.strut_load, STRUT_LOADS, rtol=1e-12)
    np.testing.assert_allclose(st.wheel_load, WHEEL_LOADS, rtol=1e-12)
    # sag: 3624.958125/17000 = 0.213232831 m, 3141.630375/22000 = 0.142801381 m
    np.testing.assert_allclose(st.sag, [0.213232831, 0.142801381], rtol=1e-8)
    # ride stiffness, strut and tyre in series: 17000*200000/217000 = 15668.2028 N/m,
    # 22000*200000/222000 = 19819.8198 N/m
    np.testing.assert_allclose(st.ride_stiffness, [15668.2028, 19819.8198], rtol=1e-8)
    # springs-only estimate: sqrt(15668.2028/369.642857) = sqrt(42.38743) = 6.5105613 rad/s
    # (1.036 Hz),
    # sqrt(19819.8198/320.357143) = sqrt(61.86805) = 7.8656143 rad/s (1.252 Hz)
    np.testing.assert_allclose(st.omega, [6.5105613, 7.8656143], rtol=1e-7)


def test_s1_to_s3b_carry_the_car_on_k1(vehicle):
    # every preset but S0 has a 10 kN/m main spring as its only static path:
    # sag 3624.958125/10000 = 0.3624958 m front, 3141.630375/10000 = 0.3141630 m rear;
    # front springs-only estimate sqrt((1e4*2e5/2.1e5)/369.642857) = sqrt(25.76490)
    # = 5.0759133 rad/s
    for name in ("S1", "S2", "S3", "S3b"):
        st = static_response(vehicle, Suspension.of(LAYOUTS[name].front, LAYOUTS[name].rear))
        np.testing.assert_allclose(st.sag, [0.3624958125, 0.3141630375], rtol=1e-12)
        assert st.omega[0] == pytest.approx(5.0759133, rel=1e-7)


def test_no_spring_path_sags_without_end_and_without_warning(vehicle):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        st = static_response(vehicle, Suspension.of(
            Strut("k - c", dict(k=2e4, c=1e3)), Strut("(k1 - k2) | c", dict(k1=2e4, k2=2e4,
                                                                            c=1e3))))
    # front: the damper in series carries no static load; rear: 2e4 and 2e4 in series is
    # 1/(1/2e4 + 1/2e4) = 1e4 N/m, sag 3141.630375/1e4 = 0.3141630375 m
    assert st.stiffness.tolist() == [0.0, 1e4]
    assert st.sag[0] == np.inf and st.sag[1] == pytest.approx(0.3141630375, rel=1e-12)
    assert st.omega[0] == 0.0 and st.ride_stiffness[0] == 0.0


def test_batch_equals_each_design(vehicle):
    rng = np.random.default_rng(5)
    front, rear = Network("k1 | (b - (k2 | c))"), Network("c1 | (k1 - (k2 | c2 | b))")
    fp = rng.uniform(1e3, 3e4, size=(6, 4))
    rp = rng.uniform(1e2, 3e4, size=(6, 5))
    st = static_response_batch(vehicle, Suspension.batch(front, fp, rp, rear_network=rear))
    assert st.sag.shape == (6, 2) and st.omega.shape == (6, 2)
    for i in range(6):
        one = static_response(vehicle, Suspension.batch(front, fp, rp, rear_network=rear)[i])
        for field in ("stiffness", "sag", "omega", "wheel_load"):
            np.testing.assert_allclose(getattr(st, field)[i], getattr(one, field), rtol=1e-14)
    # rear k0 = k1 k2/(k1 + k2) (the rest carries no static load)
    k1, k2 = rp[:, 1], rp[:, 2]
    np.testing.assert_allclose(st.stiffness[:, 1], k1 * k2 / (k1 + k2), rtol=1e-14)
    empty = Suspension.batch("k | c", np.zeros((0, 2)), np.zeros((0, 2)))
    assert static_response_batch(vehicle, empty).sag.shape == (0, 2)


def test_another_car():
    car = HalfCar(body_mass=1000.0, a=1.0, b=1.0, front_tire_stiffness=1e5)
    st = static_response(car, Suspension.of(Strut("k", dict(k=1e5)), Strut("k", dict(k=1e5))))
    # corner mass 500 kg, strut load 4903.325 N, sag 4903.325/1e5 = 0.04903325 m;
    # front ride stiffness 1e5 in series with 1e5 = 5e4 N/m, omega = sqrt(5e4/500) = 10 rad/s
    np.testing.assert_allclose(st.sag, [0.04903325, 0.04903325], rtol=1e-12)
    assert st.omega[0] == pytest.approx(10.0, rel=1e-14)
    # rad/s as omega, Hz as ride_frequency_hz
    assert st.ride_frequency_hz[0] == pytest.approx(10.0 / (2 * np.pi), rel=1e-14)


@pytest.mark.parametrize("args, error, message", [
    (lambda: ("car", Suspension("S0")), TypeError, "vehicle must be a HalfCar"),
    (lambda: (HalfCar(), Suspension.of("S0", LAYOUTS["S0"].rear)), TypeError,
     "front must be a Strut"),
    (lambda: (HalfCar(), Suspension.of(LAYOUTS["S0"].front, {"k": 1.0})), TypeError,
     "rear must be a Strut"),
    (lambda: (HalfCar(), LAYOUTS["S0"].front), TypeError,
     "a design must be a Suspension or a preset name, got Strut"),
    (lambda: (HalfCar(), Suspension.batch("S0", [[1e4, 1e3]] * 2, [[1e4, 1e3]] * 2)),
     ValueError, "front is one design's; this suspension is a batch of 2"),
])
def test_single_design_refusals(args, error, message):
    with pytest.raises(error, match=message):
        static_response(*args())


@pytest.mark.parametrize("front, fp, rp, error, message", [
    (3, [[1e4, 1e3]], [[1e4, 1e3]], TypeError,
     "layout must be a preset name .* or a network expression, got int"),
    ("k | c", [[np.nan, 1e3]], [[1e4, 1e3]], ValueError,
     r"front_values must hold positive finite values .* nan for 'k' in design 0"),
    ("k | c", [[1e4, 1e3]], [[1e4, -5.0]], ValueError,
     r"rear_values must hold positive finite values .* -5.0 for 'c' in design 0"),
    ("k | c", [[1e4, 1e3, 1.0]], [[1e4, 1e3]], ValueError,
     r"front_values must have shape \(N, 2\) .* got \(1, 3\)"),
    ("k | c", [[1e4, 1e3]] * 2, [[1e4, 1e3]], ValueError,
     "the same number of designs, got 2 and 1"),
    ("k | c", "1e4, 1e3", [[1e4, 1e3]], TypeError, "front_values must be an array"),
    ("k | c", [["a", "b"]], [[1e4, 1e3]], TypeError, "front_values must be an array of real"),
    ("k |", [[1e4]], [[1e4, 1e3]], ValueError, "expected an element name"),
])
def test_batch_refusals(front, fp, rp, error, message):
    with pytest.raises(error, match=message):
        static_response_batch(HalfCar(), Suspension.batch(front, fp, rp, rear_network="k | c"))


def test_the_ride_frequency_is_named_the_springs_only_estimate_and_given_in_hz():
    """Issue 23: the ride rate is k_ride (N/m); sqrt(k_ride/m_corner) is the springs-only
    ride-frequency estimate, an output in Hz (S1 front: 5.0759133/2pi = 0.80786 Hz) that the
    command line constrains and reports in Hz."""
    import math

    from lti import outputs
    from lti.app.cli.parsing import constraints_of
    from lti.problem import Constraint

    s1 = LAYOUTS["S1"]
    got = outputs.static_values(("ride_frequency_front", "ride_omega_front"), HalfCar(),
                                Suspension.batch(s1.network, s1.front.vector, s1.rear.vector))
    assert got[0, 0] == pytest.approx(5.0759133 / (2 * math.pi), rel=1e-7)
    assert got[0, 0] == pytest.approx(got[0, 1] / (2 * math.pi), rel=1e-15)
    assert outputs.unit("ride_frequency_front") == "Hz"
    for name in ("ride_frequency_front", "ride_omega_rear"):
        assert "springs-only" in outputs.REGISTRY[name].description
        assert "ride rate" not in outputs.REGISTRY[name].description
    assert "The ride rate ``k_w k_t / (k_w + k_t)``" in StaticResponse.__doc__
    from types import SimpleNamespace

    cons = constraints_of(SimpleNamespace(static_stiffness=None, ride_frequency="0.9:1.5"))
    assert [str(c) for c in cons] == [
        "ride_frequency_front >= 0.9 Hz", "ride_frequency_front <= 1.5 Hz",
        "ride_frequency_rear >= 0.9 Hz", "ride_frequency_rear <= 1.5 Hz"]
    assert cons[0] == Constraint("ride_frequency_front", ">=", 0.9)
