"""Event metrics (lti.event_metrics) against closed forms and an independent solver.

Closed forms (derived here):

* VDV of ``A sin(w t)`` over ``T`` whole periods: ``int sin^4 = 3T/8``, so
  ``VDV = A (3T/8)^(1/4)``.
* Running RMS (linear integration, ``tau``) of a steady sine:
  ``r(t0)^2 = A^2/2 [1 - cos(2 w t0 - w tau) sin(w tau)/(w tau)]`` for ``t0 >= tau``;
  so ``MTVV = A/sqrt(2)`` when ``tau`` holds whole periods, and
  ``A/sqrt(2) sqrt(1 + |sin(w tau)|/(w tau))`` otherwise; before ``tau`` (zero signal before
  the start) ``r^2 = A^2/(2 tau) [t0 - sin(2 w t0)/(2 w)]``.
* Crest factor of a sine ``sqrt(2)``, of a triangle wave ``sqrt(3)``.
* Settling of ``e^{-t/T}`` to 5 %: ``T ln 20``.

Strut and tyre extremes of an event run are checked against python-control's
``forced_response`` of the same design (another solver), and the static wheel loads
against the statics written out by hand.
"""

from __future__ import annotations

import math
from dataclasses import replace

import control
import numpy as np
import pytest

from lti.event_metrics import (
    crest_factor,
    event_metrics,
    mtvv,
    peak,
    peak_to_peak,
    running_rms,
    settling_time,
    vdv,
)
from lti.events import Bump
from lti.norm import design_arrays
from lti.presets import LAYOUTS
from lti.suspension import Suspension
from lti.transient import event_response, event_response_batch
from lti.vehicle import HalfCar

V = HalfCar()
G = 9.80665


def _grids():
    """A uniform grid and a non-uniform one (random steps), 0 to 10 s."""
    rng = np.random.default_rng(7)
    t2 = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5e-4, 1.5e-4, 200_000))])
    return np.linspace(0.0, 10.0, 100_001), t2[t2 <= 10.0]


@pytest.mark.parametrize("which", [0, 1])
def test_vdv_of_a_sine(which):
    t = _grids()[which]
    A, f = 1.7, 3.0
    T = math.floor(t[-1] * f) / f  # whole periods
    t = t[t <= T]
    got = vdv(t, A * np.sin(2 * np.pi * f * t))
    assert got == pytest.approx(A * (3 * t[-1] / 8) ** 0.25, rel=1e-8 if which == 0 else 5e-6)


def test_mtvv_of_a_steady_sine_whole_periods_per_second():
    t = _grids()[0]
    a = 2.0 * np.sin(2 * np.pi * 4.0 * t)
    assert mtvv(t, a) == pytest.approx(2.0 / math.sqrt(2), rel=1e-9)


@pytest.mark.parametrize("which", [0, 1])
def test_running_rms_against_its_closed_form(which):
    t = _grids()[which]
    A, f, tau = 1.3, 1.3, 1.0
    w = 2 * np.pi * f
    r = running_rms(t, A * np.sin(w * t), tau)
    late = t >= tau
    ref = A**2 / 2 * (1 - np.cos(2 * w * t[late] - w * tau) * np.sin(w * tau) / (w * tau))
    rtol = 1e-6 if which == 0 else 5e-6  # the trapezoid rule's error on random steps
    np.testing.assert_allclose(r[late], np.sqrt(ref), rtol=rtol)
    early = ~late & (t > 0.05)
    ref0 = A**2 / (2 * tau) * (t[early] - np.sin(2 * w * t[early]) / (2 * w))
    np.testing.assert_allclose(r[early], np.sqrt(ref0), rtol=rtol)
    expected = A / math.sqrt(2) * math.sqrt(1 + abs(math.sin(w * tau)) / (w * tau))
    assert mtvv(t, A * np.sin(w * t), tau) == pytest.approx(expected, rel=1e-6)


def test_crest_factors():
    t = _grids()[0]
    assert crest_factor(t, np.sin(2 * np.pi * 2.0 * t)) == pytest.approx(math.sqrt(2), rel=1e-9)
    tri = 2 * np.abs(2 * ((t * 3.0) % 1.0) - 1) - 1  # triangle, 3 Hz, whole periods
    assert crest_factor(t, tri) == pytest.approx(math.sqrt(3), rel=1e-6)
    assert crest_factor(t, np.zeros_like(t)) == 0.0


def test_peak_and_peak_to_peak():
    y = np.array([[0.0, 2.0, -3.0, 1.0], [1.0, 1.0, 1.0, 1.0]])
    np.testing.assert_array_equal(peak(y), [3.0, 1.0])
    np.testing.assert_array_equal(peak_to_peak(y), [5.0, 0.0])


def test_settling_time_of_an_exponential():
    t = np.linspace(0, 10, 10_001)
    T = 0.8
    got = settling_time(t, np.exp(-t / T))
    assert T * math.log(20) - 1e-3 <= got <= T * math.log(20)
    assert settling_time(t, np.cos(t)) == math.inf  # still outside at the end
    assert settling_time(t, np.zeros_like(t)) == 0.0


@pytest.mark.parametrize("call, words", [
    (lambda: vdv([0.0, 0.0, 1.0], [1, 2, 3]), "strictly increasing"),
    (lambda: vdv([0.0, 1.0], [1, 2, 3]), "must match t"),
    (lambda: running_rms([0.0, 1.0], [1, 2], window=0.0), "window must be positive"),
    (lambda: settling_time([0.0, 1.0], [1, 2], fraction=1.5), "fraction must lie"),
])
def test_bad_signals_are_refused(call, words):
    with pytest.raises(ValueError, match=words):
        call()


def _reference_extremes(lay, event, u, t_end):
    """Travel and tyre-load extremes by python-control at a 0.1 ms uniform step."""
    (_, A, E, C, D), = design_arrays(V, lay.network, lay.front.vector, lay.network,
                                     lay.rear.vector)
    t = np.arange(0.0, t_end, 1e-4)
    U = np.vstack([event.elevation(u * t), event.elevation(u * t - V.wheelbase)])
    y = control.forced_response(control.ss(A[0], E[0], C[0], D[0]), t, U).outputs
    return y[2:4], y[4:6]


def test_strut_and_tyre_metrics_against_another_solver():
    lay, u = LAYOUTS["S1"], 10.0
    static = G * np.array([V.body_mass * V.b / V.wheelbase + V.front_unsprung_mass,
                           V.body_mass * V.a / V.wheelbase + V.rear_unsprung_mass])
    for event, lifts in ((Bump(0.01, 1.0), False), (Bump(0.08, 0.5), True)):
        r = event_response(V, Suspension.of(lay.front, lay.rear), event, u, duration=3.0)
        travel, load = _reference_extremes(lay, event, u, 3.0)
        limit = 0.5 * float(np.max(-travel))
        m = event_metrics(r, travel_limit=limit)
        # extremes within 1.5e-3: a ringing peak after the event is sampled by the coarse
        # step within 1 - cos(pi/64) = 1.2e-3 (measured: 1e-3 at most, 3e-5 on the event)
        np.testing.assert_allclose(m.static_wheel_load, static, rtol=1e-12)
        np.testing.assert_allclose(m.compression, (-travel).max(axis=1), rtol=1.5e-3)
        np.testing.assert_allclose(m.extension, travel.max(axis=1), rtol=1.5e-3)
        np.testing.assert_allclose(m.tire_load_min, load.min(axis=1), rtol=1.5e-3)
        np.testing.assert_allclose(m.tire_load_max, load.max(axis=1), rtol=1.5e-3)
        assert m.lift_off.tolist() == (load.min(axis=1) < -static).tolist()
        assert m.lift_off.any() == lifts
        assert m.bump_stop.all() and not m.linear_valid  # the limit is half the travel
        m2 = event_metrics(r)
        assert not m2.bump_stop.any() and m2.linear_valid == (not lifts)


def test_weighted_metrics_present_and_consistent():
    lay = LAYOUTS["S1"]
    r = event_response(V, Suspension("S1"), Bump(0.02, 0.5), 10.0, weighted=True, point=0.5)
    m = event_metrics(r)
    assert m.weighted == ("body_acc_wk", "pitch_acc_we", "point_acc_wk")
    a = r.outputs["body_acc_wk"]
    assert m.vdv[0] == pytest.approx(vdv(r.times, a))
    assert m.mtvv[0] <= m.peak[m.outputs.index("body_acc_wk")]
    assert np.all(m.crest > 1.0)
    assert isinstance(m.settling_time, float) and 0.0 < m.settling_time < r.times[-1]
    plain = event_metrics(event_response(V, Suspension.of(lay.front, lay.rear), Bump(0.02, 0.5),
                                         10.0))
    assert plain.weighted == () and plain.vdv.shape == (0,)


def test_invalid_designs_get_inf_and_no_validity():
    lay = LAYOUTS["S1"]
    f = np.vstack([lay.front.vector] * 2)
    r = np.vstack([lay.rear.vector] * 2)
    f[1, 2] = r[1, 2] = 1e-12  # no damping to speak of: no decay
    b = event_response_batch(V, lay.network, f, lay.network, r, Bump(0.01, 0.5), 10.0,
                             weighted=True)
    assert b.status == ("ok", "unstable")
    m = event_metrics(b, travel_limit=0.2)
    assert m.valid.tolist() == [True, False] and m.linear_valid.tolist() == [True, False]
    for v in (m.peak, m.vdv, m.mtvv, m.compression, m.tire_load_min, m.settling_time):
        assert np.all(np.isfinite(v[0])) and np.all(np.isinf(v[1]))
    assert not m.lift_off[1].any() and not m.bump_stop[1].any()


@pytest.mark.parametrize("kwargs, exc, words", [
    (dict(travel_limit=0.0), ValueError, "travel_limit must be a positive"),
    (dict(travel_limit="5cm"), TypeError, "travel_limit must be a number"),
    (dict(settle_outputs=["body_acc_wk"]), ValueError, "settle_outputs must name outputs"),
    (dict(settle_outputs=[]), ValueError, "settle_outputs"),
])
def test_metric_options_are_checked(kwargs, exc, words):
    lay = LAYOUTS["S1"]
    r = event_response(V, Suspension.of(lay.front, lay.rear), Bump(0.02, 0.5), 10.0,
                       duration=1.0)
    with pytest.raises(exc, match=words):
        event_metrics(r, **kwargs)
    with pytest.raises(TypeError, match="the run must carry its vehicle"):
        event_metrics(replace(r.batch, vehicle=None))  # the run carries its car
    with pytest.raises(TypeError, match="EventBatch or EventResponse"):
        event_metrics(r.outputs)


def test_weighted_signal_is_the_first_order_hold_filter():
    """Against a plain loop of the first-order-hold recursion of lti.transient's docstring
    (x_{k+1} = Phi x_k + G0 w_k + G1 (w_{k+1} - w_k) / h), the filter at rest with the
    input 0 one step before the record."""
    from lti.event_metrics import weighted_signal
    from lti.transient import foh_matrices
    from lti.weighting import weighting_statespace

    h = 0.004
    A, B, C, D = weighting_statespace("Wk")
    (P, G0, G1), _ = foh_matrices(A[None], B[None], h)
    u = np.random.default_rng(3).standard_normal(1500)
    x, prev, ref = np.zeros((8, 1)), 0.0, []
    for uk in u:
        x = P[0] @ x + G0[0] * prev + G1[0] * (uk - prev) / h
        prev = uk
        ref.append((C @ x + D * uk).item())
    got = weighted_signal(np.arange(u.size) * h, u)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-8 * np.abs(ref).max())


@pytest.mark.parametrize("f_hz", [0.5, 2.0, 8.0, 20.0])
def test_weighted_sine_amplitude_is_the_weighting_magnitude(f_hz):
    """Steady state of a sampled sine (0.25 ms steps): |W(j 2 pi f)| (ISO 2631-1 Table A.2
    formulae, lti.weighting) within the linear-interpolation error, (pi f h)^2 / 2 < 1e-4."""
    from lti.event_metrics import weighted_signal
    from lti.weighting import weighting_magnitude

    h = 0.00025
    t = np.arange(0.0, 30.0 + 4.0 / f_hz, h)
    y = weighted_signal(t, np.sin(2 * np.pi * f_hz * t))
    tail = t > t[-1] - 2.0 / f_hz
    assert np.abs(y[tail]).max() == pytest.approx(float(weighting_magnitude("Wk", f_hz)),
                                                 rel=3e-4)


def test_shock_measures_of_a_sine():
    """A steady sine of amplitude A over T: crest factor sqrt 2, VDV A (3T/8)^(1/4),
    MTVV A / sqrt 2 (ISO 2631-1 6.3.1, 6.3.2 closed forms for a sine)."""
    from lti.event_metrics import shock_measures

    A, f, T = 0.7, 4.0, 20.0
    t = np.linspace(0.0, T, 200_001)
    m = shock_measures(t, A * np.sin(2 * np.pi * f * t))
    assert m["rms"] == pytest.approx(A / math.sqrt(2), rel=1e-6)
    assert m["crest_factor"] == pytest.approx(math.sqrt(2), rel=1e-6)
    assert m["vdv"] == pytest.approx(A * (3 * T / 8) ** 0.25, rel=1e-6)
    assert m["mtvv"] == pytest.approx(A / math.sqrt(2), rel=1e-4)
    assert not m["additional_methods"]
    spike = A * np.sin(2 * np.pi * f * t)
    spike[100_000] = 20 * A  # one shock: crest factor above 9
    assert shock_measures(t, spike)["additional_methods"]


def test_crest_factor_is_taken_over_the_measurement_period():
    """Issue 23, item 7: the crest factor, RMS and VDV are those of the window, whatever the
    run's length: the record up to the window (plus its exact end value) run through the
    plain functions of this module, which know nothing of windows."""
    from lti.transient import measurement_period

    lay, event, u = LAYOUTS["S3b"], Bump(0.05, 0.5), 10.0
    T = measurement_period(V, event, u)
    long = event_response_batch(V, lay.network, lay.front.vector, lay.network,
                                lay.rear.vector, event, u, weighted=True, window=T)
    assert long.times[-1] > 10 * T  # S3b's run goes on for ~47 s: it rings
    m = event_metrics(long)
    assert m.window == T
    k = long.outputs.index("body_acc_wk")
    on = long.times <= T
    t = np.append(long.times[on], T)
    a = np.append(long.values[0, k, on], long.at_window[0, k])
    peak_w = max(-long.extrema[0, k, 0], long.extrema[0, k, 1])
    rms = math.sqrt(np.trapezoid(a**2, t) / T)
    assert m.crest[0, 0] == pytest.approx(peak_w / rms, rel=1e-12)
    assert m.vdv[0, 0] == pytest.approx(float(vdv(t, a)), rel=1e-12)
    assert m.crest[0, 0] < 9.0  # 6.3: over the whole 47 s run it was 25.6
    whole = crest_factor(long.times, long.values[0, k])
    assert whole > 20.0


def test_after_window_is_the_ringing_left_out():
    from lti.event_metrics import after_window

    lay = LAYOUTS["S3b"]
    b = event_response_batch(V, lay.network, lay.front.vector, lay.network, lay.rear.vector,
                             Bump(0.05, 0.5), 10.0, window=2.0)
    m = event_metrics(b)
    later = b.times > 2.0
    ratio = max(np.abs(b.output(n)[0, later]).max() / m.peak[0, m.outputs.index(n)]
                for n in m.settle_outputs)
    assert after_window(b, m)[0] == pytest.approx(ratio, rel=1e-12) and ratio > 0.01
    short = event_response_batch(V, lay.network, lay.front.vector, lay.network,
                                 lay.rear.vector, Bump(0.05, 0.5), 10.0, window=2.0,
                                 duration=2.0)
    assert after_window(short, event_metrics(short))[0] <= 1.0
