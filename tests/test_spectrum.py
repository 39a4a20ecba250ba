"""Frequency responses and PSDs against the first-principles dynamic-stiffness solve."""

import math

import numpy as np
import pytest
from conftest import dynamic_stiffness_response, gauss_nodes, road_psd_two_sided

from lti.model import OUTPUTS
from lti.norm import rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.spectrum import frequency_response, output_psd, to_one_sided_hz
from lti.suspension import Suspension
from lti.vehicle import HalfCar


@pytest.mark.parametrize("name", ["S0", "S1", "S2", "S3b"])
def test_frequency_response_matches_dynamic_stiffness(name):
    v, lay = HalfCar(), LAYOUTS[name]
    w = np.logspace(-1, 3, 200)
    H = frequency_response(v, Suspension.of(lay.front, lay.rear), w)
    ref = dynamic_stiffness_response(v, lay.front, lay.rear, w)
    np.testing.assert_allclose(H, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_output_psd_is_the_delayed_combination():
    v, lay, road, u = HalfCar(), LAYOUTS["S1"], Road.iso("B"), 15.0
    w = np.linspace(0.1, 200.0, 500)
    ref_H = dynamic_stiffness_response(v, lay.front, lay.rear, w)
    tau = v.wheelbase / u
    ref = (np.abs(ref_H[:, :, 0] + ref_H[:, :, 1] * np.exp(-1j * w * tau)[:, None]) ** 2
           * road_psd_two_sided(road, w, u)[:, None])
    np.testing.assert_allclose(output_psd(v, Suspension.of(lay.front, lay.rear), road, u, w),
                               ref, rtol=1e-8)
    ind = ((np.abs(ref_H) ** 2).sum(axis=2) * road_psd_two_sided(road, w, u)[:, None])
    np.testing.assert_allclose(output_psd(v, Suspension.of(lay.front, lay.rear), road, u, w,
                                          independent=True), ind, rtol=1e-8)


def test_psd_integrates_to_the_lyapunov_variance():
    """Parseval: 2 int_0^inf S_y dw equals the exact (Lyapunov) variance."""
    v, lay, road, u = HalfCar(), LAYOUTS["S3b"], Road.iso("A"), 10.0
    th, wt = gauss_nodes(np.linspace(0.0, math.pi / 2, 2049), order=8)
    w = 10.0 * np.tan(th)
    S = output_psd(v, Suspension.of(lay.front, lay.rear), road, u, w, independent=True)
    var = 2.0 * (S * (10.0 / np.cos(th) ** 2 * wt)[:, None]).sum(axis=0)
    exact = np.array(list(rms(v, Suspension.of(lay.front, lay.rear), road, u,
                              independent=True).values()))
    np.testing.assert_allclose(np.sqrt(var), exact, rtol=1e-7)


def test_one_sided_hz_conserves_power():
    w = np.linspace(0.0, 100.0, 20001)
    S = 1.0 / (1.0 + w**2)  # two-sided per rad/s: int_-inf^inf = pi (to the truncation)
    f = w / (2 * math.pi)
    G = to_one_sided_hz(S)
    assert np.trapezoid(G, f) == pytest.approx(2 * np.trapezoid(S, w), rel=1e-12)


def test_output_psd_hz_is_the_one_sided_psd_with_the_weighted_ones():
    """``output_psd_hz`` (``halfcar psd``): the six outputs' one-sided PSD per Hz at Hz
    frequencies, and each weighted acceleration's |W(j 2 pi f)|^2 times its source's."""
    from lti import outputs
    from lti.spectrum import output_psd_hz
    from lti.weighting import weighting_response

    v, road, u, f = HalfCar(), Road.iso("B"), 15.0, np.array([0.5, 1.0, 4.0, 12.0])
    got = output_psd_hz(v, "S1", road, u, f, independent=True)
    raw = to_one_sided_hz(output_psd(v, Suspension("S1"), road, u, 2 * np.pi * f,
                                     independent=True))
    assert list(got) == [*OUTPUTS, *outputs.WEIGHTED]
    for i, n in enumerate(OUTPUTS):
        np.testing.assert_allclose(got[n], raw[:, i], rtol=1e-15)
    np.testing.assert_allclose(got["body_acc_wk"], raw[:, 0] * np.abs(
        weighting_response("Wk", f)) ** 2, rtol=1e-14)
    with pytest.raises(ValueError, match="no static stiffness path"):
        output_psd_hz(v, Suspension("k - c", front={"k": 1e4, "c": 1e3},
                                    rear={"k": 1e4, "c": 1e3}), road, u, f)
