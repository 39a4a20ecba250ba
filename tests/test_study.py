"""The paper's nonlinear study: indexing, common random numbers and paired differences, and
the same study by statistical linearisation against the simulated one."""

import numpy as np
import pytest

from lti.norm import rms
from lti.presets import LAYOUTS
from lti.road import Road
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.study import linearise_study, paired_difference, run_study, share_progress


@pytest.fixture(scope="module")
def study():
    return run_study(200.0, fluid_sets=("table4",), layouts=("S1",), linear=("S0", "S1"),
                     cases=("A10", "C20"))


@pytest.mark.slow
def test_linear_runs_agree_with_the_exact_rms(study):
    """The study's ideal-inerter runs against the Lyapunov RMS (independent method)."""
    for name in ("S0", "S1"):
        for case, (grade, u) in (("A10", ("A", 10.0)), ("C20", ("C", 20.0))):
            r, ci = study.rms(name, case, "linear")
            exact = np.array(list(rms(HalfCar(), Suspension(name), Road.iso(grade),
                                      u).values()))
            z = np.abs(r - exact) / ci  # ci95 is the absolute half-width
            assert np.all(z[:2] < 4.0), (name, case, r[:2], exact[:2], ci[:2])


@pytest.mark.slow
def test_common_random_numbers_give_every_run_the_same_road(study):
    """Two different designs (S0, S1) on A10 are driven by the same front road profile.

    ``run_study`` stores columns (0, 1, 6) by default: body and pitch acceleration and the
    road under the front wheel, so column 2 of ``Study.y`` is the front road (m).
    """
    road_s0 = study.y("S0", "A10", "linear")[..., 2]
    road_s1 = study.y("S1", "A10", "linear")[..., 2]
    road_s1n = study.y("S1", "A10", "table4")[..., 2]  # the nonlinear batch, same road too
    scale = np.abs(road_s0).max()
    assert scale > 0
    np.testing.assert_allclose(road_s1, road_s0, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(road_s1n, road_s0, rtol=0, atol=1e-12 * scale)
    # while the designs' responses differ (S1 is gentler on the body than S0)
    body_s0, body_s1 = study.y("S0", "A10", "linear")[..., 0], study.y("S1", "A10", "linear")[
        ..., 0]
    assert np.sqrt(np.mean(body_s1**2)) < 0.95 * np.sqrt(np.mean(body_s0**2))


@pytest.mark.slow
def test_paired_difference_is_tighter_than_independent_cis(study):
    """Common random numbers: the CI of a paired difference is far below the sum of CIs."""
    d, ci = paired_difference(study, ("S1", "C20", "table4"), ("S1", "C20", "linear"))
    _, ci_a = study.rms("S1", "C20", "table4")
    _, ci_b = study.rms("S1", "C20", "linear")
    assert np.all(ci[:2] < 0.5 * (ci_a[:2] + ci_b[:2]))
    # the ratio of the two runs' RMS is the point estimate
    ra, rb = study.rms("S1", "C20", "table4")[0], study.rms("S1", "C20", "linear")[0]
    np.testing.assert_allclose(d, ra / rb - 1, rtol=1e-12)


@pytest.mark.slow
def test_index_holds_every_run(study):
    keys = set(study.index)
    assert keys == {(n, c, "linear") for n in ("S0", "S1") for c in ("A10", "C20")} | {
        ("S1", c, "table4") for c in ("A10", "C20")}
    assert len(set(study.index.values())) == len(keys) == study.result.rms.shape[0]


# -- the same study by statistical linearisation (what `make tables` reports) ---------------


@pytest.fixture(scope="module")
def linearised():
    return linearise_study(fluid_sets=("table4",), layouts=("S1",), linear=("S0", "S1"),
                           cases=("A10", "C20"))


@pytest.mark.slow
def test_linearised_study_predicts_the_simulated_one(study, linearised):
    """The linearised S1(N) against the 200 s simulation of the same design (independent
    method: the nonlinear force integrated in time), body and pitch, within 4 x the
    simulation's 95 % half-width; the change from the ideal inerter against the paired
    simulated change likewise (its interval is far tighter: common random numbers)."""
    for case in ("A10", "C20"):
        r, ci = study.rms("S1", case, "table4")
        lin = linearised.rms("S1", case, "table4")
        assert np.all(np.abs(lin[:2] - r[:2]) < 4 * ci[:2]), (case, lin[:2], r[:2], ci[:2])
        d, dci = paired_difference(study, ("S1", case, "table4"), ("S1", case, "linear"))
        ch = linearised.change("S1", case, "table4")
        # S1's inerter with Table 4's c2 raises body and pitch RMS by ~1-3 % (both methods)
        assert np.all(ch[:2] > 0) and np.all(d[:2] > 0)
        assert np.all(np.abs(ch[:2] - d[:2]) < 4 * dci[:2] + 2e-3), (case, ch[:2], d[:2])


def test_linearised_study_ideal_runs_are_the_exact_rms(linearised):
    """``fluid == "linear"`` is the ideal inerter: against the frequency-domain RMS of the
    first-principles response (conftest, independent of lti.norm)."""
    from conftest import dynamic_stiffness_response, frequency_rms

    v, lay = HalfCar(), LAYOUTS["S1"]
    ref = frequency_rms(lambda w: dynamic_stiffness_response(v, lay.front, lay.rear, w),
                        Road.iso("C"), 20.0, v.wheelbase / 20.0)
    np.testing.assert_allclose(linearised.rms("S1", "C20", "linear"), ref, rtol=1e-6)
    assert set(linearised.linearised) == {("S1", c, "table4") for c in ("A10", "C20")}
    assert set(linearised.ideal) == {(n, c) for n in ("S0", "S1") for c in ("A10", "C20")}


def test_study_progress_counts_both_batches_to_the_end():
    calls = []
    run_study(20.0, fluid_sets=("table4",), layouts=("S1",), linear=("S0",), cases=("A10",),
              progress=lambda done, total: calls.append((done, total)))
    done = [d for d, _ in calls]
    assert calls and all(t == 1000 for _, t in calls)
    assert done == sorted(done) and done[-1] == 1000
    # the linear batch (1 run) is half of the weight, the nonlinear one (1 run) the rest
    assert any(400 <= d <= 600 for d in done)


def test_share_progress_weights_the_parts():
    seen = []
    first = share_progress(lambda d, t: seen.append(d), [1, 3], 0)
    second = share_progress(lambda d, t: seen.append(d), [1, 3], 1)
    first(5, 10), first(10, 10), second(1, 2), second(2, 2)
    assert seen == [125, 250, 625, 1000]
    assert share_progress(None, [1], 0) is None


def test_a_run_not_in_the_study_is_named():
    """Asking for a run the study does not hold names it and lists the runs (not a bare
    KeyError)."""
    from nonlinear.study import _run

    with pytest.raises(ValueError, match=r"no run S2/A10/table4 .* it has S1/A10/table4"):
        _run({("S1", "A10", "table4"): 0}, ("S2", "A10", "table4"))
