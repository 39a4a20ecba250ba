"""ISO 2631-1 weighted RMS by H2 against integration of |W H|^2 S over frequency."""

import math

import numpy as np
import pytest
from conftest import dynamic_stiffness_response, frequency_rms

from lti.comfort import comfort_verdict, weighted_rms_batch
from lti.norm import rms_batch
from lti.outputs import solved_columns
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from lti.weighting import weighting_response


def _weighted_reference(v, lay, road, u, point):
    """|W(jw)|^2 |H(jw)|^2 S(w) integrated; W from the factor formulas, H first-principles."""

    def response(w):
        H = dynamic_stiffness_response(v, lay.front, lay.rear, w)
        f = w / (2 * math.pi)
        wk, we = weighting_response("Wk", f), weighting_response("We", f)
        rows = [H[:, 0] * wk[:, None], H[:, 1] * we[:, None],
                (H[:, 0] - point * H[:, 1]) * wk[:, None]]
        return np.stack(rows, axis=1)

    return frequency_rms(response, road, u, v.wheelbase / u, panels=512)


@pytest.mark.parametrize("name, grade, u", [("S0", "A", 10.0), ("S1", "C", 20.0),
                                            ("S3b", "B", 30.0)])
def test_weighted_rms_against_frequency_integration(name, grade, u):
    v, lay, road = HalfCar(), LAYOUTS[name], Road.iso(grade)
    point = 0.6
    got = weighted_rms_batch(v, Suspension.batch(lay.network, lay.front.vector, lay.rear.vector),
                             road, u, point=point)[0]
    ref = _weighted_reference(v, lay, road, u, point)
    np.testing.assert_allclose(got[6:], ref, rtol=1e-7)
    # the plain outputs are those of rms_batch (the same solve, filters appended after)
    plain = rms_batch(v, Suspension.batch(lay.network, lay.front.vector, lay.rear.vector), road, u)
    np.testing.assert_allclose(got[:6], plain[0], rtol=1e-9)


def test_point_at_the_cg_is_the_body_and_columns():
    v, lay, road = HalfCar(), LAYOUTS["S1"], Road.iso("A")
    got = weighted_rms_batch(v, Suspension.batch(lay.network, lay.front.vector, lay.rear.vector),
                             road, 10.0, point=0.0)[0]
    assert got[8] == pytest.approx(got[6], rel=1e-10)
    assert solved_columns(0.0)[-1] == "point_acc_wk" and len(solved_columns()) == 8


def test_weighting_lowers_the_rms_of_a_broadband_response():
    """|Wk| <= 1.05 everywhere, and well below 1 outside 4-12 Hz, so a_wk < a."""
    v, lay = HalfCar(), LAYOUTS["S0"]
    got = weighted_rms_batch(v, Suspension.batch(lay.network, lay.front.vector, lay.rear.vector),
                             Road.iso("A"), 10.0)[0]
    assert got[6] < got[0] and got[7] < got[1]


def test_comfort_verdict_by_hand():
    vd = comfort_verdict({"body_acc_wk": 0.3, "pitch_acc_we": 0.5})
    # a_v = sqrt(0.3^2 + (0.4 * 0.5)^2) = sqrt(0.09 + 0.04) = 0.3606
    assert vd.a_v == pytest.approx(math.sqrt(0.13))
    assert vd.bands == ("a little uncomfortable",)
    vd = comfort_verdict({"body_acc_wk": 0.3, "pitch_acc_we": 0.5, "point_acc_wk": 0.9})
    assert vd.a_wz == 0.9 and "uncomfortable" in vd.bands


@pytest.mark.parametrize("point, error", [(5.0, ValueError), (float("nan"), ValueError),
                                          ("x", TypeError), (True, TypeError)])
def test_bad_points(point, error):
    v, lay = HalfCar(), LAYOUTS["S0"]
    with pytest.raises(error, match="point must"):
        weighted_rms_batch(v, Suspension.batch(lay.network, lay.front.vector, lay.rear.vector),
                           Road.iso("A"), 10.0, point=point)
