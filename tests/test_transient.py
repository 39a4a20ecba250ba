"""Exact event responses (lti.transient) against independent references.

References, each built without lti.transient's discretisation:

* python-control ``forced_response`` on a uniform grid 4 times finer than our fine step
  (its own first-order hold, error 1/16 of ours): agreement 2.2e-5 of each output's peak
  for the bump (the interpolation error of our step; at 8 times finer, over the whole run,
  2.3e-5 bump, 7e-6 kerb, 3e-6 ramp, 3e-7 half-sine, 1e-5 pothole), and 1e-10 on the same
  grid (the implementation itself, including the regrouped level tail).
* Frequency-domain convolution: FFT of the sampled front input times the first-principles
  frequency response of tests/conftest.py (``tree_response``, hand-written dynamic
  stiffness; the rear by ``e^{-j w tau}``) and the weightings' Annex A factors
  (``weighting_response``), 2^18 samples (45 s, the response decays to 1e-20 first):
  agreement 2.3e-5 of the peak for all nine outputs.
* Closed forms of a one-mass quarter car (spring and damper to the road): the ramp response
  ``x = H/T (rho(t) - rho(t - T))``, ``rho = t - e^{-zeta w t} sin(w_d t)/w_d``, exact for a
  piecewise-linear input whose kinks are samples (1e-12), and off the samples for the rear
  wheel (fractional delay, 1e-6); the half-cosine kerb by partial fractions (residues,
  numpy polynomials) to 1e-5 of its height.
* ISO 2631-1 weightings: the steady-state amplitude of the weighted response to a sine
  against ``|W(j w)|`` of lti.weighting (Annex A factors), within the rule's 1e-4.
* Peaks between samples (issue 23): the continuous response to the true road by DOP853
  (rtol 1e-12) every 10 us, within 2e-5 of each output's range; the ramp's closed-form
  overshoot, where the first-order hold is exact, to 1e-10.
* The long tail of a lightly damped design: the free decay of its two slowest modes
  (numpy's eigenvalues), fitted on 20-40 s, predicts its last 30 s to 1e-7 of the peak.

Slow (``-m slow``): every layout S0-S3b and event kind against ``forced_response`` at h/8
over the whole automatic run (5 s for S2, S3 and S3b, which ring on for minutes; worst of
the 25 cases 2.7e-5 of the peak), and a 12-element
strut on the node-level route against the FFT convolution with ``tree_response``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
import pytest
from conftest import tree_response

from lti.comfort import append_weighted
from lti.events import Bump, HalfSine, Pothole, Ramp, RoadEvent, Step
from lti.network import Strut
from lti.norm import UnstableDesignError, design_arrays
from lti.presets import LAYOUTS
from lti.suspension import Suspension
from lti.transient import (
    INPUT_TOL,
    MAX_DECAY_TIME,
    MAX_STEPS,
    MIN_TAIL,
    event_extrema,
    event_grid,
    event_response,
    event_response_batch,
    event_runs,
    measurement_period,
    mode_summary,
    simulate_event,
)
from lti.vehicle import HalfCar
from lti.weighting import weighting_magnitude, weighting_response

V = HalfCar()


def _arrays(lay):
    (_, A, E, C, D), = design_arrays(V, lay.network, lay.front.vector, lay.network,
                                     lay.rear.vector)
    return A, E, C, D


def _forced(A, E, C, D, event, u, h, t_end):
    """python-control's response on a uniform grid of step h (inputs evaluated here)."""
    t = np.arange(int(round(t_end / h)) + 1) * h
    x0 = event.extent[0]
    U = np.vstack([event.elevation(x0 + u * t), event.elevation(x0 + u * t - V.wheelbase)])
    return t, control.forced_response(control.ss(A, E, C, D), t, U).outputs


@pytest.mark.parametrize("event, u", [(Bump(0.05, 0.5), 10.0), (Step(0.1), 5.0),
                                      (Ramp(0.1, 1.0), 5.0)])
def test_against_forced_response_at_a_finer_step(event, u):
    """Our grid (fine on the event, coarse after) against python-control at h/4, first 2 s."""
    lay = LAYOUTS["S1"]
    b = event_response_batch(V, lay.network, lay.front.vector, lay.network, lay.rear.vector,
                             event, u, duration=2.0)
    assert b.grid.coarse.any()
    A, E, C, D = _arrays(lay)
    h = b.grid.fine_step / 4
    t, y = _forced(A[0], E[0], C[0], D[0], event, u, h, b.times[-1])
    k = np.round(b.times / h).astype(int)
    np.testing.assert_allclose(t[k], b.times, rtol=0, atol=1e-9)
    err = np.abs(b.values[0] - y[:, k]).max(axis=1) / np.abs(y).max(axis=1)
    assert err.max() < 5e-5, err


def test_same_grid_as_forced_response_to_rounding():
    """Uniform grid, same step: the two first-order holds agree to rounding (incl. the tail)."""
    lay = LAYOUTS["S3b"]
    event, u = HalfSine(0.04, 0.8), 15.0
    b = event_response_batch(V, lay.network, lay.front.vector, lay.network, lay.rear.vector,
                             event, u, step=5e-4, coarse=False, duration=3.0)
    assert not b.grid.coarse.any()
    A, E, C, D = _arrays(lay)
    t, y = _forced(A[0], E[0], C[0], D[0], event, u, 5e-4, b.times[-1])
    np.testing.assert_allclose(b.times, t, atol=1e-12)
    err = np.abs(b.values[0] - y).max(axis=1) / np.abs(y).max(axis=1)
    assert err.max() < 1e-10, err


def test_against_frequency_domain_convolution():
    """All nine outputs (weighted ones too) against FFT(z) H(jw) (conftest, first principles)."""
    lay, event, u, point = LAYOUTS["S1"], Bump(0.05, 0.5), 10.0, 0.5
    r = event_response(V, Suspension.of(lay.front, lay.rear), event, u, weighted=True, point=point)
    dt, n = r.fine_step, 2**18  # our samples are multiples of the fine step
    Z = np.fft.rfft(event.elevation(u * dt * np.arange(n)))
    w = 2 * np.pi * np.fft.rfftfreq(n, dt)
    H = np.zeros((w.size, 6, 2), dtype=complex)  # at w = 0 every output is 0 (rigid lift)
    H[1:] = tree_response(V, lay.front, lay.rear, w[1:])
    Ht = H[:, :, 0] + H[:, :, 1] * np.exp(-1j * w * V.wheelbase / u)[:, None]
    wk, we = weighting_response("Wk", w / (2 * np.pi)), weighting_response("We", w / (2 * np.pi))
    rows = np.column_stack([Ht, Ht[:, 0] * wk, Ht[:, 1] * we, (Ht[:, 0] - point * Ht[:, 1]) * wk])
    y = np.fft.irfft(rows * Z[:, None], n=n, axis=0)
    # decayed (to the band-limited input's ringing) before the window ends: no wrap-around
    assert np.all(np.abs(y[n // 2:]).max(axis=0) < 1e-7 * np.abs(y).max(axis=0))
    k = np.round(r.times / dt).astype(int)
    for i, name in enumerate(r.outputs):
        ref = y[k, i]
        err = np.abs(r.outputs[name] - ref).max() / np.abs(ref).max()
        assert err < 5e-5, (name, err)


# -- a one-mass quarter car: m x'' = -k (x - z) - c (x' - z') ----------------------------------
M_Q, K_Q, C_Q = 300.0, 20000.0, 1500.0


def _quarter(n_wheels=1):
    """State [x, x' - (c/m) z] per wheel; outputs x and x - z (m); block diagonal."""
    a = np.array([[0.0, 1.0], [-K_Q / M_Q, -C_Q / M_Q]])
    e = np.array([C_Q / M_Q, K_Q / M_Q - (C_Q / M_Q) ** 2])
    A = np.zeros((1, 2 * n_wheels, 2 * n_wheels))
    E = np.zeros((1, 2 * n_wheels, 2))
    C = np.zeros((1, 2 * n_wheels, 2 * n_wheels))
    D = np.zeros((1, 2 * n_wheels, 2))
    for j in range(n_wheels):
        s = slice(2 * j, 2 * j + 2)
        A[0, s, s], E[0, s, j] = a, e
        C[0, 2 * j, 2 * j] = C[0, 2 * j + 1, 2 * j] = 1.0
        D[0, 2 * j + 1, j] = -1.0
    return A, E, C, D


def _ramp_closed_form(t, H, T):
    """x(t) for the ramp of height H over time T (module docstring), by hand."""
    w = math.sqrt(K_Q / M_Q)
    zeta = C_Q / (2 * math.sqrt(K_Q * M_Q))
    wd = w * math.sqrt(1 - zeta**2)

    def rho(s):
        s = np.clip(s, 0.0, None)
        return s - np.exp(-zeta * w * s) * np.sin(wd * s) / wd

    return H / T * (rho(t) - rho(t - T))


def _grid_and_response(A, event, u, wheelbase, duration):
    stable, decay, ring = mode_summary(A)
    assert stable.all()
    return event_grid(event, u, wheelbase, duration=duration, decay=decay.max(),
                      ring=ring.max())


def test_quarter_car_ramp_closed_form_front_exact_rear_delayed():
    A, E, C, D = _quarter(2)
    event, u, L = Ramp(0.1, 0.5), 5.0, 2.8  # tau = 0.56 s: not a whole number of fine steps
    grid = _grid_and_response(A, event, u, L, "auto")
    assert (L / u / grid.fine_step) % 1 > 0.01
    y = simulate_event(A, E, C, D, grid)[0]
    T = 0.5 / u
    xf, xr = _ramp_closed_form(grid.times, 0.1, T), _ramp_closed_form(grid.times - L / u, 0.1, T)
    np.testing.assert_allclose(y[0], xf, rtol=0, atol=1e-12)  # kinks on samples: exact
    np.testing.assert_allclose(y[1], xf - grid.inputs[:, 0], rtol=0, atol=1e-12)
    assert np.abs(y[2] - xr).max() < 1e-6 * 0.1  # kinks between samples: the rule's error
    assert np.abs(y[3] - (xr - grid.inputs[:, 1])).max() < 1e-6 * 0.1
    # the rear input is z(x - L) at every sample, not a delayed sample
    np.testing.assert_array_equal(grid.inputs[:, 1], event.elevation(u * grid.times - L))


def _residue_response(num, den, t):
    """Inverse Laplace of num(s)/den(s) (simple poles) at times t >= 0, by residues."""
    poles = np.roots(den)
    res = np.polyval(num, poles) / np.polyval(np.polyder(den), poles)
    return (res[None, :] * np.exp(np.outer(np.clip(t, 0, None), poles))).sum(axis=1).real \
        * (t >= 0)


def test_quarter_car_smoothed_kerb_by_residues():
    """Half-cosine kerb z = H/2 (f(t) + f(t - T)), f = 1 - cos(pi t/T): X = G F by residues."""
    A, E, C, D = _quarter(1)
    H, S, u = 0.1, 0.1, 10.0
    event = Step(H, S)
    grid = _grid_and_response(A, event, u, 2.8, 2.5)
    y = simulate_event(A, E, C, D, grid)[0]
    T = S / u
    Om = math.pi / T
    # F(s) = Om^2 / (s (s^2 + Om^2)); G(s) = (c s + k) / (m s^2 + c s + k)
    num = Om**2 * np.array([C_Q, K_Q])
    den = np.polymul(np.polymul([1.0, 0.0], [1.0, 0.0, Om**2]), [M_Q, C_Q, K_Q])
    t = grid.times
    x = H / 2 * (_residue_response(num, den, t) + _residue_response(num, den, t - T))
    assert np.abs(y[0] - x).max() < 1e-5 * H
    assert abs(x[-1] - H) < 0.01 * H  # the reference climbs onto the kerb


@dataclass(frozen=True)
class _SineRoad(RoadEvent):
    """A test road ``A sin(2 pi x / wavelength)`` on ``[0, length]``."""

    amplitude: float
    wavelength: float
    length: float

    def elevation(self, x):
        x = np.asarray(x, dtype=float)
        on = (x >= 0) & (x <= self.length)
        return np.where(on, self.amplitude * np.sin(2 * np.pi * x / self.wavelength), 0.0)

    @property
    def extent(self):
        return (0.0, self.length)

    @property
    def height_scale(self):
        return self.amplitude


@pytest.mark.parametrize("f_hz", [1.0, 4.0, 12.0])
def test_weighted_steady_state_amplitude_is_the_weighting(f_hz):
    """A plant whose 'accelerations' are the road input: a_w amplitude = A |W(j w)|."""
    A = -np.ones((1, 1, 1))  # a dummy decoupled state
    E, C, D = np.zeros((1, 1, 2)), np.zeros((1, 6, 1)), np.zeros((1, 6, 2))
    D[0, 0, 0] = D[0, 1, 0] = 1.0
    A, E, C, D = append_weighted(A, E, C, D, V)
    road = _SineRoad(0.01, 1.0 / f_hz, 12.0)  # at 1 m/s: f_hz, for 12 s
    grid = _grid_and_response(A, road, 1.0, 2.8, 12.0)
    y = simulate_event(A, E, C, D, grid)[0]
    t = grid.times
    sel = (t >= 9.0) & (t <= 12.0)  # whole periods after the 0.4 Hz high-pass has settled
    w = 2 * np.pi * f_hz
    basis = np.column_stack([np.sin(w * t[sel]), np.cos(w * t[sel])])
    for row, name in ((6, "Wk"), (7, "We")):
        coef = np.linalg.lstsq(basis, y[row, sel], rcond=None)[0]
        amp = math.hypot(*coef) / 0.01
        assert amp == pytest.approx(float(weighting_magnitude(name, f_hz)), rel=INPUT_TOL)


def test_halving_the_step_moves_the_outputs_little_and_at_second_order():
    """Uniform grids h, h/2, h/4 (nested samples) at the rule's fine step h."""
    lay, event, u = LAYOUTS["S1"], Bump(0.05, 0.5), 10.0
    args = (V, lay.network, lay.front.vector, lay.network, lay.rear.vector, event, u)
    h = event_response_batch(*args).grid.fine_step
    runs = [event_response_batch(*args, step=h / 2**j, duration=1.5, coarse=False)
            for j in range(3)]
    y = [r.values[0][:, :: 2**j] for j, r in enumerate(runs)]
    k = min(v.shape[1] for v in y)
    y = [v[:, :k] for v in y]
    peak = np.abs(y[2]).max(axis=1)
    d12 = np.abs(y[0] - y[1]).max(axis=1) / peak
    d24 = np.abs(y[1] - y[2]).max(axis=1) / peak
    assert d12.max() < 5e-5
    assert np.all((d12 / d24 > 3.0) & (d12 / d24 < 5.0))  # second order: ratio 4


def test_grid_covers_the_event_and_the_decay():
    lay, event, u = LAYOUTS["S1"], Pothole(0.05, 0.4), 20.0
    r = event_response(V, Suspension.of(lay.front, lay.rear), event, u)
    g = r.batch.grid
    assert r.times[0] == 0.0 and np.all(np.diff(r.times) > 0)
    assert g.event_end == pytest.approx((0.4 + V.wheelbase) / u)
    assert r.times[-1] >= g.event_end + max(MIN_TAIL, r.batch.decay_time[0])
    assert g.input_error <= INPUT_TOL
    assert g.coarse_step / g.fine_step == 2**g.squarings and g.coarse.any()
    # the front meets the pothole first: tyre unloads, strut extends (sign conventions)
    first = np.flatnonzero(np.abs(r.outputs["tire_load_front"]) > 1.0)[0]
    assert r.outputs["tire_load_front"][first] < 0 and r.outputs["travel_front"][first] > 0
    assert set(r.outputs) == set(r.units) and r.units["tire_load_rear"] == "N"


def test_batch_marks_unstable_designs_and_runs_slow_ones_to_the_limit():
    lay = LAYOUTS["S1"]
    f = np.vstack([lay.front.vector] * 3)
    r = np.vstack([lay.rear.vector] * 3)
    f[1, 2] = r[1, 2] = 1e-6  # dampers almost gone: rings far longer than MAX_DECAY_TIME
    b = event_response_batch(V, lay.network, f, lay.network, r, Bump(0.05, 0.5), 10.0,
                             window=3.0)
    assert b.status == ("ok", "ok", "ok")  # legal designs: their metrics are valid
    np.testing.assert_allclose(b.values[0], b.values[2])
    assert np.all(np.isfinite(b.values[1]))
    assert b.times[-1] == pytest.approx(b.grid.event_end + MAX_DECAY_TIME, abs=0.011)
    assert b.decayed.tolist() == [True, False, True]
    b = event_response_batch(V, "k", [[1e4], [2e4]], "k", [[1e4], [2e4]], Bump(0.05, 0.5), 10.0)
    assert b.status == ("unstable", "unstable") and np.isnan(b.values).all()


def test_single_design_refuses_an_unstable_one_with_the_reason():
    s = Strut("k", {"k": 1e4})
    with pytest.raises(UnstableDesignError, match="no damper"):
        event_response(V, Suspension.of(s, s), Bump(0.05, 0.5), 10.0)


@pytest.mark.parametrize("kwargs, exc, words", [
    (dict(speed=0.0), ValueError, "speed must be positive"),
    (dict(speed=-3.0), ValueError, "speed"),
    (dict(speed="10"), TypeError, "speed must be a number"),
    (dict(speed=float("nan")), ValueError, "speed must be finite"),
    (dict(duration=1e5), ValueError, "MAX_STEPS"),
    (dict(duration="long"), ValueError, "duration must be 'auto'"),
    (dict(duration=-1.0), ValueError, "duration must be positive"),
    (dict(speed=1e-4), ValueError, "MAX_STEPS"),
    (dict(step=0.0), ValueError, "step must be positive"),
    (dict(weighted="yes"), TypeError, "weighted must be True or False"),
    (dict(event="bump"), TypeError, "event must be a RoadEvent"),
])
def test_refusals_are_one_line_and_name_the_parameter(kwargs, exc, words):
    lay = LAYOUTS["S1"]
    args = dict(event=Bump(0.05, 0.5), speed=10.0)
    args.update(kwargs)
    with pytest.raises(exc) as info:
        event_response(V, Suspension.of(lay.front, lay.rear), args.pop("event"),
                       args.pop("speed"), **args)
    assert words in str(info.value) and "\n" not in str(info.value)


def test_memory_refused_by_the_estimate(monkeypatch):
    import lti.transient as tr

    monkeypatch.setattr(tr, "MAX_MEMORY", 2**18)
    lay = LAYOUTS["S1"]
    with pytest.raises(ValueError, match="MAX_MEMORY = 0.25 MiB"):
        event_response(V, Suspension.of(lay.front, lay.rear), Bump(0.05, 0.5), 10.0)


def test_step_limit_is_checked_before_integrating():
    assert MAX_STEPS >= 10**6
    with pytest.raises(ValueError, match="MAX_STEPS") as info:
        event_grid(Ramp(0.1, 1000.0), 0.01, 2.8)
    assert "steps" in str(info.value)


#: The issue's lightly damped design (issue 23, item 6): its bounce mode has zeta 0.015.
RINGER = ("k1 | (b - (k2 | c))", {"k1": 10000.0, "b": 300.0, "k2": 20000.0, "c": 1500.0},
          {"k1": 12000.0, "b": 250.0, "k2": 15000.0, "c": 1400.0})


def _ringer():
    net, fv, rv = RINGER
    return Strut(net, fv), Strut(net, rv)


def test_a_lightly_damped_design_is_run_until_it_has_decayed():
    """Refused before (decay beyond the old 120 s limit); now computed to the end of its
    ringing.  The decay time and the slowest oscillation are the eigenvalues' (numpy here),
    and the long tail is the free decay of the two slowest modes: fitted on 20-40 s, it
    predicts the last 30 s of the run to 1e-7 of the run's peak."""
    from lti.transient import slowest_ringing

    f, r = _ringer()
    res = event_response(V, Suspension.of(f, r), Bump(0.05, 0.5), 10.0)
    (_, A, *_), = design_arrays(V, f.network, f.vector[None], r.network, r.vector[None])
    lam = np.linalg.eigvals(A[0])
    slow = lam[np.argmax(lam.real)]
    decay = math.log(1e3) / -slow.real
    assert res.batch.decay_time[0] == pytest.approx(decay, rel=1e-9) and decay > 120.0
    assert res.batch.decayed[0] and res.times[-1] >= res.batch.grid.event_end + decay
    t_ring, omega, zeta = slowest_ringing(V, Suspension.of(f, r))
    assert t_ring[0] == pytest.approx(decay, rel=1e-9)
    assert omega[0] == pytest.approx(abs(slow), rel=1e-9)
    assert zeta[0] == pytest.approx(-slow.real / abs(slow), rel=1e-9) and zeta[0] < 0.02
    pair = lam[np.argsort(-lam.real)[:4]]  # the two slowest pairs; the next decays at 3.8/s
    t = res.times
    fit, late = (t >= 20.0) & (t <= 40.0), t >= t[-1] - 30.0
    modes = np.exp(np.outer(t, pair[pair.imag > 0]))
    basis = np.column_stack([modes.real, modes.imag])
    for name in ("travel_front", "body_acc"):
        y = res.outputs[name]
        coef = np.linalg.lstsq(basis[fit], y[fit], rcond=None)[0]
        assert np.abs(basis[late] @ coef - y[late]).max() < 1e-7 * np.abs(y).max(), name


def test_a_measured_profile_of_a_bump_responds_like_the_bump():
    """1 mm rows of the bump, shifted to start at 100 m and lifted by 0.3 m: the same car
    response (outputs are invariant to a road offset), up to the rows' interpolation."""
    from lti.events import MeasuredProfile

    lay, bump, u = LAYOUTS["S1"], Bump(0.05, 0.5), 10.0
    x = np.linspace(0.0, 0.5, 501)
    prof = MeasuredProfile(100.0 + x, 0.3 + bump.elevation(x))
    a = event_response(V, Suspension.of(lay.front, lay.rear), bump, u, duration=2.0)
    b = event_response(V, Suspension.of(lay.front, lay.rear), prof, u, duration=2.0)
    for name in a.outputs:
        ref = np.interp(b.times, a.times, a.outputs[name])
        err = np.abs(b.outputs[name] - ref).max() / np.abs(a.outputs[name]).max()
        assert err < 2e-3, (name, err)  # includes resampling ours onto the other grid


@pytest.mark.slow
@pytest.mark.parametrize("name", ["S0", "S2", "S3", "S3b"])
@pytest.mark.parametrize("event, u", [(Bump(0.05, 0.5), 10.0), (Step(-0.08), 15.0),
                                      (Pothole(0.04, 0.3), 25.0), (HalfSine(0.05, 2.0), 5.0),
                                      (Ramp(0.1, 3.0), 8.0)])
def test_every_layout_and_event_against_forced_response_over_the_whole_run(name, event, u):
    """Over the automatic run; 5 s for S2 and S3, which ring on for minutes (their runs go
    to MAX_DECAY_TIME, too long for the reference at h/8)."""
    lay = LAYOUTS[name]
    a = mode_summary(_arrays(lay)[0])[1][0]
    b = event_response_batch(V, lay.network, lay.front.vector, lay.network, lay.rear.vector,
                             event, u, duration="auto" if a < 15.0 else 5.0)
    A, E, C, D = _arrays(lay)
    h = b.grid.fine_step / 8
    t, y = _forced(A[0], E[0], C[0], D[0], event, u, h, b.times[-1])
    k = np.round(b.times / h).astype(int)
    err = np.abs(b.values[0] - y[:, k]).max(axis=1) / np.abs(y).max(axis=1)
    assert err.max() < 1e-4, err


@pytest.mark.slow
def test_large_network_node_level_route_against_fft_convolution():
    """A 12-element strut (remainder order > 4: lti.nodal route) against tree_response."""
    expr = "k | c | " + " | ".join(f"(b{i} - c{i})" for i in range(1, 6))
    vals = {"k": 2e4, "c": 1500.0}
    vals.update({f"b{i}": 20.0 * i for i in range(1, 6)})
    vals.update({f"c{i}": 300.0 + 50 * i for i in range(1, 6)})
    s = Strut(expr, vals)
    event, u = Bump(0.05, 0.5), 10.0
    r = event_response(V, Suspension.of(s, s), event, u)
    dt, n = r.fine_step, 2**18
    Z = np.fft.rfft(event.elevation(u * dt * np.arange(n)))
    w = 2 * np.pi * np.fft.rfftfreq(n, dt)
    H = np.zeros((w.size, 6, 2), dtype=complex)
    H[1:] = tree_response(V, s, s, w[1:])
    Ht = H[:, :, 0] + H[:, :, 1] * np.exp(-1j * w * V.wheelbase / u)[:, None]
    y = np.fft.irfft(Ht * Z[:, None], n=n, axis=0)
    k = np.round(r.times / dt).astype(int)
    for i, name in enumerate(r.outputs):
        err = np.abs(r.outputs[name] - y[k, i]).max() / np.abs(y[:, i]).max()
        assert err < 1e-4, (name, err)


def test_ring_rates_and_a_fixed_ring():
    """ring_rates is each design's fastest lightly damped |lambda| (the eigenvalues of its
    model, by numpy here); a given ring fixes the grid, and one below a design's is refused."""
    from lti.transient import event_response_batch, ring_rates

    car, lay = HalfCar(), LAYOUTS["S1"]
    rates = ring_rates(car, Suspension.of(lay.front, lay.rear))
    from lti.norm import design_arrays
    (_, A, *_), = design_arrays(car, lay.network, lay.front.vector[None], lay.network,
                                lay.rear.vector[None])
    lam = np.linalg.eigvals(A[0])
    zeta = -lam.real / np.abs(lam)
    assert rates[0] == pytest.approx(np.abs(lam[zeta <= 0.5]).max(), rel=1e-12)
    ev = Bump(0.05, 0.5)
    a = event_response_batch(car, lay.network, lay.front.vector[None], lay.network,
                             lay.rear.vector[None], ev, 5.0, duration=3.0, ring=128.0)
    b = event_response_batch(car, lay.network, np.vstack([lay.front.vector] * 2), lay.network,
                             np.vstack([lay.rear.vector] * 2), ev, 5.0, duration=3.0,
                             ring=128.0)
    np.testing.assert_array_equal(a.times, b.times)
    with pytest.raises(ValueError, match="ring must be at least the batch's fastest"):
        event_response_batch(car, lay.network, lay.front.vector[None], lay.network,
                             lay.rear.vector[None], ev, 5.0, ring=rates[0] / 2)


# -- peaks between samples, the measurement period, one computation (issue 23, items 7, 9) --

def _continuous(A, E, C, D, event, u, t_end, dt=1e-5):
    """The continuous response to the true road (not its first-order hold), by DOP853
    (rtol 1e-12) restarted where a wheel's input changes form; outputs every ``dt``."""
    from scipy.integrate import solve_ivp

    x0 = event.extent[0]

    def w(t):
        return np.array([event.elevation(x0 + u * t), event.elevation(x0 + u * t - V.wheelbase)])

    T_e, tau = event.duration(u), V.wheelbase / u
    cuts = sorted({0.0, T_e, tau, tau + T_e, t_end})
    cuts = [c for c in cuts if c <= t_end]
    t = np.arange(0.0, t_end, dt)
    ys, x = [], np.zeros(A.shape[0])
    for a, b in zip(cuts, cuts[1:]):
        sol = solve_ivp(lambda s, x: A @ x + E @ w(s), (a, b), x, method="DOP853",
                        rtol=1e-12, atol=1e-14, dense_output=True)
        sel = (t >= a) & (t < b)
        ys.append(C @ sol.sol(t[sel]) + D @ w(t[sel]))
        x = sol.y[:, -1]
    return t, np.concatenate(ys, axis=1)


def test_peaks_are_the_continuous_responses_to_1e_4():
    """S3b on the issue's bump (issue 23, item 9): every output's smallest and largest value
    over the measurement period against the continuous response to the true cosine bump
    (DOP853, every 10 us): within 2e-5 of each output's range, where the sampled extremes
    miss by up to 8e-4 (the coarse step samples a ringing peak within 0.12 %)."""
    lay, event, u = LAYOUTS["S3b"], Bump(0.05, 0.5), 10.0
    T = measurement_period(V, event, u)
    b = event_response_batch(V, lay.network, lay.front.vector, lay.network, lay.rear.vector,
                             event, u, window=T)
    A, E, C, D = _arrays(lay)
    t, y = _continuous(A[0], E[0], C[0], D[0], event, u, T)
    span = y.max(axis=1) - y.min(axis=1)
    ref = np.stack([y.min(axis=1), y.max(axis=1)], axis=1)
    err = np.abs(b.extrema[0] - ref) / span[:, None]
    assert err.max() < 2e-5, err
    on = b.times <= T
    sampled = np.stack([b.values[0][:, on].min(axis=1), b.values[0][:, on].max(axis=1)], 1)
    assert (np.abs(sampled - ref) / span[:, None]).max() > 1e-4  # what the refinement adds
    i = b.outputs.index("body_acc")
    # the sampled body peaks, 5.76719 (event) and 5.77154 (check), fall short of it
    assert -b.extrema[0, i, 0] > 5.7716 and -ref[i, 0] == pytest.approx(5.771785, abs=1e-6)


def test_peak_between_samples_is_exact_where_the_hold_is():
    """A quarter car on a ramp whose kinks are samples: the first-order hold is the exact
    response, so the refined overshoot equals the closed form's (1e-10), while the coarse
    samples miss it by far more."""
    from scipy.optimize import minimize_scalar

    A, E, C, D = _quarter(1)
    event, u = Ramp(0.1, 0.5), 5.0
    grid = _grid_and_response(A, event, u, 2.8, 3.0)
    ext, end = event_extrema(A, E, C, D, grid, window=2.9)
    T = 0.5 / u
    t = np.linspace(0.0, 2.9, 290001)
    x = _ramp_closed_form(t, 0.1, T)
    k = np.argmax(x)
    opt = minimize_scalar(lambda s: -_ramp_closed_form(np.array([s]), 0.1, T)[0],
                          bounds=(t[k - 1], t[k + 1]), method="bounded",
                          options={"xatol": 1e-12})
    assert ext[0, 0, 1] == pytest.approx(-opt.fun, rel=1e-10)
    y = simulate_event(A, E, C, D, grid)[0]
    assert -opt.fun - y[0, grid.times <= 2.9].max() > 1e-7
    assert end[0, 0] == pytest.approx(_ramp_closed_form(np.array([2.9]), 0.1, T)[0],
                                      abs=1e-13)
    with pytest.raises(ValueError, match="window must lie within the grid"):
        event_extrema(A, E, C, D, grid, window=10.0)


def test_measurement_period_is_s0s_decay_from_its_eigenvalues():
    event, u = Bump(0.05, 0.5), 10.0
    s0 = LAYOUTS["S0"]
    A = _arrays(s0)[0][0]
    s = -np.linalg.eigvals(A).real.max()
    expected = (0.5 + V.wheelbase) / u + max(MIN_TAIL, math.log(1e3) / s)
    assert measurement_period(V, event, u) == pytest.approx(expected, rel=1e-12)
    assert measurement_period(V, event, u) == pytest.approx(2.78323, abs=1e-5)
    fast = Bump(0.05, 0.5)  # at 40 m/s S0 has decayed long before: the 1 s tail rules
    assert measurement_period(V, fast, 40.0) > (0.5 + V.wheelbase) / 40.0 + MIN_TAIL - 1e-12


def test_a_designs_numbers_depend_on_nothing_but_the_design():
    """event_runs: S3b's metrics are the same alone, beside a lightly damped design (whose
    ringing makes the run ~40 times longer), and over a run that stops with the window."""
    from lti.event_metrics import runs_metrics

    lay, event, u = LAYOUTS["S3b"], Bump(0.05, 0.5), 10.0
    T = measurement_period(V, event, u)
    x = np.concatenate([lay.front.vector, lay.rear.vector])
    other = x.copy()
    other[[3, 7]] = 30.0  # the series damper of both struts almost gone
    fp, rp = np.vstack([x[:4], other[:4]]), np.vstack([x[4:], other[4:]])
    alone = Suspension.batch(lay.network, x[None, :4], x[None, 4:])
    runs = {"alone": event_runs(V, alone, event, u, window=T, weighted=True),
            "pair": event_runs(V, Suspension.batch(lay.network, fp, rp), event, u, window=T,
                               weighted=True),
            "short": event_runs(V, alone, event, u, window=T, duration=T, weighted=True)}
    lengths = {k: max(b.times[-1] for _, b in v) for k, v in runs.items()}
    assert lengths["pair"] > 10 * lengths["short"]
    m = {k: runs_metrics(v) for k, v in runs.items()}
    for f in ("peak", "peak_to_peak", "vdv", "mtvv", "crest", "compression", "extension",
              "tire_load_min", "tire_load_max", "settling_time"):
        ref = getattr(m["alone"], f)[0]
        for k in ("pair", "short"):
            np.testing.assert_allclose(getattr(m[k], f)[0], ref, rtol=1e-9, err_msg=(k, f))
    assert m["alone"].window == m["pair"].window == T
