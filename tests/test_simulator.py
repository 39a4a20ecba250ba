import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.signal import welch

from lti.model import OUTPUTS
from lti.network import Network, Strut
from lti.norm import rms_batch
from lti.presets import LAYOUTS
from lti.road import Road
from lti.scenario import Scenario
from lti.spectrum import output_psd, to_one_sided_hz
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import FluidParams, table4_params
from nonlinear.model import build_fluid_model
from nonlinear.simulator import (
    DEFAULT_VEPS,
    Case,
    discretise,
    free_response,
    nonlinear_force,
    simulate,
)


def _with_parallel_damper(strut: Strut, c2: float) -> Strut:
    expr = strut.network.expression
    for n in strut.network.inerters:
        expr = expr.replace(n, f"({n} | cp{n})")
    return Strut(Network(expr), {**strut.as_dict(), **{f"cp{n}": c2 for n in
                                                      strut.network.inerters}})


def _ivp_reference(vehicle, front, rear, fluid, x0, times, veps=DEFAULT_VEPS):
    """Independent reference: the node-model ODE x' = A x + Bf F(Cv x) with zero road.

    A, Bf, Cv from nonlinear.model.build_fluid_model; F(v) = c1 v|v| + f0 tanh(v/veps)
    written out here; integrated by scipy's Radau (implicit, for the stiff c2) with the
    analytic Jacobian, rtol 1e-10, restarted at every time in ``times`` so each is hit
    exactly (no dense-output interpolation).  Returns the states at ``times`` (len(times), n).
    """
    m = build_fluid_model(vehicle, Suspension.of(front, rear), fluid)
    c1 = np.array([p.c1 for p in m.fluid])
    f0 = np.array([p.f0 for p in m.fluid])

    def rhs(t, x):
        v = m.Cv @ x
        return m.A @ x + m.Bf @ (c1 * v * np.abs(v) + f0 * np.tanh(v / veps))

    def jac(t, x):
        v = m.Cv @ x
        return m.A + m.Bf @ np.diag(2 * c1 * np.abs(v) + f0 / veps / np.cosh(v / veps) ** 2) @ m.Cv

    out, x, t0 = [], np.asarray(x0, dtype=float), 0.0
    for t1 in times:
        if t1 > t0:
            sol = solve_ivp(rhs, (t0, t1), x, method="Radau", jac=jac, rtol=1e-10, atol=1e-13)
            assert sol.success
            x, t0 = sol.y[:, -1], t1
        out.append(x)
    return np.array(out), m


@pytest.fixture(scope="module")
def linear_runs():
    road = Road.iso("A")
    cases = [Case(Scenario(road, 10.0), Suspension.of(LAYOUTS[n].front, LAYOUTS[n].rear),
                  label=n) for n in ("S1", "S3b")]
    cases.append(Case(Scenario(road, 10.0), "S2", FluidParams(c2=2e4), label="S2c2"))
    return cases, simulate(cases, 400.0, seeds=(11, 12))


def test_linear_limit_agrees_with_exact_rms(linear_runs):
    cases, res = linear_runs
    v = HalfCar()
    for i, c in enumerate(cases):
        f, r = c.front, c.rear
        if c.label == "S2c2":  # the linear parasitic damper as an explicit network element
            f, r = _with_parallel_damper(f, 2e4), _with_parallel_damper(r, 2e4)
        exact = rms_batch(v, Suspension.batch(f.network, f.vector, r.vector, r.network), c.road,
                          c.speed)[0]
        # the check has teeth: 95 % intervals of a few % (travel, the slowest output, ~10 %)
        assert np.all((res.ci95[i] / exact)[[0, 1, 4, 5]] < 0.03)
        assert np.all((res.ci95[i] / exact)[[2, 3]] < 0.15)
        # 18 comparisons at the 95 % level with a 1.6x margin (~3.1 sigma each)
        assert np.all(np.abs(res.rms[i] - exact) < 1.6 * res.ci95[i]), (c.label, res.rms[i],
                                                                         exact)


def test_linear_limit_welch_matches_analytic_psd(linear_runs):
    cases, res = linear_runs
    c = cases[0]
    fs = 1 / (res.t[1] - res.t[0])
    f, P = welch(res.y[0, :, :, 0], fs=fs, nperseg=1024, axis=-1)
    P = P.mean(axis=0)  # two seeds
    band = (f > 0.5) & (f < 15)
    # the samples (100 Hz) fold the spectrum: compare with sum_k S(|f + k fs|)
    k = np.arange(-60, 61)[:, None]
    fa = np.abs(f[band][None, :] + k * fs).ravel()
    S = to_one_sided_hz(output_psd(c.vehicle, c.suspension, c.road, c.speed,
                                   2 * np.pi * fa))[:, 0].reshape(k.size, -1).sum(axis=0)
    ratio = P[band] / S
    # 100 Hz samples, 2 x 77 Welch segments: per-bin scatter ~8 %.  The band power is
    # compared as an integral (the delay puts notches in S where a per-bin ratio is
    # dominated by the window's leakage), the shape by the median per-bin ratio.
    assert P[band].sum() / S.sum() == pytest.approx(1.0, abs=0.03)
    assert np.median(ratio) == pytest.approx(1.0, abs=0.05)
    assert np.median(np.abs(ratio - 1)) < 0.1


def test_common_random_road_and_delay(linear_runs):
    cases, res = linear_runs
    road_f = res.y[:, 0, :, 6]
    # same road under different cases: the same noise through each case's own road-filter
    # step (its own matrix exponential), so equal to rounding, 1e-12 of the road's range
    np.testing.assert_allclose(road_f[0], road_f[1], rtol=0, atol=1e-12 * np.abs(road_f).max())
    lag = int(round(cases[0].vehicle.wheelbase / cases[0].speed / (res.t[1] - res.t[0])))
    np.testing.assert_allclose(res.y[0, 0, lag:, 7], road_f[0, :-lag], rtol=1e-12, atol=1e-15)
    # the road is eq (22)'s: its variance is int_0^inf G_q0 n0^2/(n^2 + n1^2) dn
    # = pi G_q0 n0^2/(2 n1), grade A G_q0 = 16e-6 m^3 (Table 1), n0 = 0.1, n1 = 0.011
    # cycle/m (README): 2.285e-5 m^2.  400 s, ~ 290 correlation times per seed: ~6 % SE
    variance = math.pi * 16e-6 * 0.1**2 / (2 * 0.011)
    assert variance == pytest.approx(2.285e-5, rel=1e-3)
    assert np.var(res.y[0, :, :, 6]) == pytest.approx(variance, rel=0.25)
    assert res.noise_residual < 1e-8


def test_integrator_order_against_expm():
    """Treat a linear damper as the 'nonlinear' force: ETD2RK must converge at order 2."""
    lay = LAYOUTS["S3b"]
    road = Road.iso("A")
    c2 = 3000.0
    case = Case(Scenario(road, 10.0), Suspension.of(lay.front, lay.rear), label="x")
    exact_case = Case(Scenario(road, 10.0), Suspension.of(lay.front, lay.rear),
                      FluidParams(c2=c2), label="x")
    dL = discretise(exact_case, 1e-3)
    n = dL.Phi.shape[0]
    n0 = n - 2
    A = np.zeros((n, n))
    A[:n0, :n0], A[:n0, n0:] = dL.model.A, dL.model.E
    A[n0, n0] = A[n0 + 1, n0 + 1] = -road.pole(10.0)
    x0 = np.zeros(n)
    x0[:n0] = np.random.default_rng(0).standard_normal(n0) * 0.01
    T = 0.56
    exact = expm(A * T) @ x0
    hs = np.array([0.02, 0.01, 0.005, 0.0025])
    errs = [np.abs(free_response(case, x0, T, h, force=lambda v: c2 * v)[-1] - exact).max()
            for h in hs]
    order = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert 1.9 < order < 2.1


def test_energy_is_only_dissipated():
    """A lossless strut k1 | (b - k2) with the fluid inerter's nonlinear terms loses energy.

    The stored energy is written by hand over r = [z_v, phi, z_f, z_r, z_mf, z_mr] (z_m the
    node between b and k2): T = 1/2 r'^T M r', V = 1/2 r^T K r with M and K stamped below.
    r is read off the model's state by hand: tyre loads give z_f, z_r (-kt z), the travels
    z_v -/+ a/b phi; the wheel's equation m_w z_w'' = k1 (z_vw - z_w) + k2 (z_m - z_w) -
    kt z_w gives z_m.
    """
    k1, b, k2, c1, f0 = 1e4, 300.0, 5e3, 2000.0, 30.0
    v = HalfCar()
    s = Strut("k1 | (b - k2)", dict(k1=k1, b=b, k2=k2))
    case = Case(Scenario(Road.iso("A"), 10.0), Suspension.of(s, s), FluidParams(c1=c1, c2=0.0,
                                                                                f0=f0), label="e")
    d = discretise(case, 1e-3)
    m = d.model
    # hand-built M and K over r = [z_v, phi, z_f, z_r, z_mf, z_mr]
    kt, a, bb = v.front_tire_stiffness, v.a, v.b
    top_f, top_r = np.array([1, -a, 0, 0, 0, 0.0]), np.array([1, bb, 0, 0, 0, 0.0])
    e = np.eye(6)
    inert_f, inert_r = top_f - e[4], top_r - e[5]  # b from the body mount to z_m
    M = np.diag([690.0, 1222.0, 40.0, 45.0, 0, 0]) + b * (np.outer(inert_f, inert_f)
                                                         + np.outer(inert_r, inert_r))
    K = (np.diag([0, 0, kt, kt, 0, 0]) + k1 * np.outer(top_f - e[2], top_f - e[2])
         + k1 * np.outer(top_r - e[3], top_r - e[3])
         + k2 * np.outer(e[4] - e[2], e[4] - e[2]) + k2 * np.outer(e[5] - e[3], e[5] - e[3]))
    # r = R x from the outputs (zero road): travel_f, travel_r, tire_load_f, tire_load_r
    A, C = m.A, m.C
    zf, zr = -C[4] / kt, -C[5] / kt
    zvf, zvr = C[2] + zf, C[3] + zr
    zv, phi = (bb * zvf + a * zvr) / (a + bb), (zvr - zvf) / (a + bb)
    zmf = zf + (40.0 * zf @ A @ A + kt * zf - k1 * (zvf - zf)) / k2
    zmr = zr + (45.0 * zr @ A @ A + kt * zr - k1 * (zvr - zr)) / k2
    R = np.array([zv, phi, zf, zr, zmf, zmr])
    # positions (z_m through the wheel's acceleration) do not depend on the port force, so
    # r' = R A x
    np.testing.assert_allclose(R @ m.Bf, 0.0, atol=1e-9 * np.abs(R @ A @ m.Bf).max())
    # the port velocity is the inerter's own: body mount minus z_m
    Rd = R @ A
    np.testing.assert_allclose(m.Cv, np.array([inert_f @ Rd, inert_r @ Rd]), rtol=1e-9,
                               atol=1e-9 * np.abs(m.Cv).max())

    def energy(X):
        r, rd = X @ R.T, X @ Rd.T
        return 0.5 * np.einsum("ti,ij,tj->t", rd, M, rd) + 0.5 * np.einsum(
            "ti,ij,tj->t", r, K, r)

    x0 = np.zeros(d.Phi.shape[0])
    x0[:-2] = np.random.default_rng(1).standard_normal(x0.size - 2) * 0.05
    X = free_response(case, x0, 3.0, 1e-3)[:, :-2]
    E = energy(X)
    np.testing.assert_allclose(m.energy(X), E, rtol=1e-9)  # the model's W agrees
    assert np.all(np.diff(E) <= 1e-12 * E[0])
    assert E[-1] < 0.95 * E[0]
    # energy balance: the loss is the work of the nonlinear force, int F(v) v dt
    vel = X @ m.Cv.T
    power = (c1 * vel * np.abs(vel) + f0 * np.tanh(vel / DEFAULT_VEPS)) * vel
    work = np.sum((power[1:] + power[:-1]) / 2) * 1e-3
    assert E[0] - E[-1] == pytest.approx(work, rel=1e-4)  # trapezoid error ~ 3e-6
    # the force law: c1 v|v| + f0 sgn(v) once |v| >> v_eps (tanh(10) = 1 - 4e-9), and its
    # power F v >= 0 for every velocity (eq 9 as printed, c1 v^2, would feed energy in)
    vv = np.concatenate([-np.logspace(0, -2, 50), np.logspace(-2, 0, 50)])
    np.testing.assert_allclose(nonlinear_force(vv, c1, f0, 1e-3),
                               c1 * vv * np.abs(vv) + f0 * np.sign(vv), rtol=1e-8)
    assert nonlinear_force(0.0, c1, f0, 1e-3) == 0.0
    vs = np.linspace(-1, 1, 201)
    assert np.all(nonlinear_force(vs, c1, f0, 1e-3) * vs >= 0)


@pytest.mark.slow  # an ODE reference, 1.3 s; test-slow (CI) runs it
def test_free_response_converges_to_an_implicit_ode_solver_at_order_2():
    """ETD2RK against scipy's Radau (rtol 1e-10) on the same ODE, S1 with Table 4 inerters.

    Table 4's c2 (4.653e5 and 2.734e5 N s/m) makes the linear part stiff; with the default
    v_eps the friction is smooth but steep.  Halving dt from the default 2e-3 s must cut
    the error by ~4 (second order), and the default step must be within 1e-4 of each
    state's range.
    """
    lay = LAYOUTS["S1"]
    fl = {("front", "b"): table4_params(800.0), ("rear", "b"): table4_params(455.0)}
    case = Case(Scenario(Road.iso("C"), 20.0), Suspension.of(lay.front, lay.rear), fl, label="S1N")
    n0 = build_fluid_model(case.vehicle, Suspension.of(lay.front, lay.rear), fl).n_states
    x0 = np.zeros(n0 + 2)  # the two road-filter states stay zero: no road
    x0[:n0] = np.random.default_rng(5).standard_normal(n0) * 0.02
    times = np.linspace(0.0, 1.0, 11)
    ref, _ = _ivp_reference(case.vehicle, lay.front, lay.rear, fl, x0[:n0], times)
    scale = np.abs(ref).max(axis=0)
    errs = []
    for dt in (2e-3, 1e-3):
        X = free_response(case, x0, 1.0, dt)
        k = int(round(0.1 / dt))
        np.testing.assert_allclose(X[::k, n0:], 0.0, atol=1e-15)  # road: only rounding
        errs.append((np.abs(X[::k, :n0] - ref) / scale).max())
    assert errs[0] < 1e-4
    assert 3.0 < errs[0] / errs[1] < 5.0  # order 2: 2^2 = 4


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_converged_in_step_and_friction_regularisation():
    """Same white noise (noise_dt), same sample grid: trajectories and RMS converge.

    The step convergence here is against the run itself at dt = 2.5e-4; the independent
    reference (an implicit ODE solver) is in the test above.
    """
    lay = LAYOUTS["S1"]
    road = Road.iso("C")
    fl = {("front", "b"): table4_params(800.0), ("rear", "b"): table4_params(455.0)}
    cases = [Case(Scenario(road, 20.0), Suspension.of(lay.front, lay.rear), fl, label="S1N")]
    kw = dict(seeds=(3,), noise_dt=2.5e-4, burn_in=2.0)

    def run(dt, veps=1e-3):
        r = simulate(cases, 10.0, dt=dt, veps=veps, store_every=int(round(4e-3 / dt)), **kw)
        return r.y[0, 0, :, :6]

    ref = run(2.5e-4)
    scale = np.sqrt((ref**2).mean(axis=0))
    errs = []
    for dt in (4e-3, 2e-3, 1e-3):
        errs.append(np.abs(run(dt) - ref).max(axis=0) / scale)
    assert np.all(errs[1] < 1e-4)  # the default step: trajectories within 1e-4 of the RMS
    assert np.all(errs[0] > 2.5 * errs[1]) and np.all(errs[1] > 2.5 * errs[2])  # ~order 2
    # friction regularisation: halving v_eps twice moves the RMS by < 1e-4
    r1 = np.sqrt((run(2e-3, 1e-3) ** 2).mean(axis=0))
    r2 = np.sqrt((run(2e-3, 2.5e-4) ** 2).mean(axis=0))
    assert np.all(np.abs(r1 / r2 - 1) < 1e-4)


def test_errors():
    lay = LAYOUTS["S1"]
    c = Case(Scenario(Road.iso("A"), 10.0), Suspension.of(lay.front, lay.rear), label="x")
    with pytest.raises(ValueError, match="dt must divide the wheelbase delay tau = 0.28 s"):
        simulate([c], 1.0, dt=3e-3)
    with pytest.raises(ValueError, match="cases must not be empty"):
        simulate([], 1.0)
    with pytest.raises(ValueError, match="duration must be a positive finite number"):
        simulate([c], -1.0)
    with pytest.raises(ValueError, match="dt must be an integer multiple of noise_dt"):
        simulate([c], 1.0, dt=2e-3, noise_dt=3e-3)


def test_outputs_order():
    # the order of lti.model's module docstring table (and of `halfcar check --json`, tested
    # in test_cli); the simulator's stored columns 0-5 follow it
    keys = ("body_acc", "pitch_acc", "travel_front", "travel_rear", "tire_load_front",
            "tire_load_rear")
    assert OUTPUTS == keys


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_batched_simulation_equals_single_free_response():
    """simulate() on a road of negligible roughness from x0 follows free_response(x0)."""
    lay = LAYOUTS["S3b"]
    road = Road(1e-30)
    fl = FluidParams(c1=3e4, c2=1e3, f0=40.0)
    cases = [Case(Scenario(road, 10.0), Suspension.of(lay.front, lay.rear), fl, label="a"),
             Case(Scenario(road, 10.0), "S1", fl, label="b")]
    d = [discretise(c, 2e-3) for c in cases]
    rng = np.random.default_rng(5)
    # x0 rows are zero-padded to the largest augmented state; each case's own state is its
    # vehicle states then its two road-filter states (zero: no road)
    sizes = [di.Phi.shape[0] for di in d]
    x0 = np.zeros((2, max(sizes)))
    for b, n in enumerate(sizes):
        x0[b, : n - 2] = rng.standard_normal(n - 2) * 0.02
    res = simulate(cases, 1.0, dt=2e-3, burn_in=0.0, x0=x0, store_every=1, batches=5)
    times = np.linspace(0.1, 1.0, 10)
    idx = np.round(times / 2e-3).astype(int) - 1  # stored sample k is at t = (k + 1) dt
    for b, c in enumerate(cases):
        ref = free_response(c, x0[b, : sizes[b]], 1.0, 2e-3)[1:]
        y = ref @ d[b].C.T
        np.testing.assert_allclose(res.y[b, 0, :, :6], y[: res.y.shape[2]], rtol=1e-9,
                                   atol=1e-12)
        # and an independent integration of the same ODE (Radau, rtol 1e-10): the outputs
        # agree to the ETD2RK error at dt = 2e-3 s (< 1e-3 of each output's range)
        n0 = d[b].model.n_states
        xs, m = _ivp_reference(c.vehicle, c.front, c.rear, fl, x0[b, :n0], times)
        y_ivp = xs @ m.C.T
        err = np.abs(res.y[b, 0, idx, :6] - y_ivp).max(axis=0) / np.abs(y_ivp).max(axis=0)
        assert np.all(err < 1e-3), (c.label, err)


def test_more_errors():
    import warnings

    from lti.presets import LAYOUTS
    from nonlinear.fluid_inerter import fluid_for

    lay = LAYOUTS["S3b"]
    c = Case(Scenario(Road.iso("A"), 10.0), Suspension.of(lay.front, lay.rear), label="x")
    with pytest.raises(ValueError, match="duration must hold at least 20 steps of dt"):
        simulate([c], 0.01)
    c20 = Case(Scenario(Road.iso("A"), 20.0), Suspension.of(lay.front, lay.rear), label="y")
    with pytest.raises(ValueError, match="noise_dt needs all cases on the same road filter"):
        simulate([c, c20], 1.0, dt=2e-3, noise_dt=1e-3)
    with pytest.raises(ValueError, match="fluid mode must be one of table4, geometry"):
        fluid_for(Suspension.of(lay.front, lay.rear), "other")
    # an explicit step far too long for a huge quadratic damping diverges: a clear error
    bad = Case(Scenario(Road.iso("H"), 10.0), Suspension.of(lay.front, lay.rear),
               FluidParams(c1=1e9), label="z")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        with pytest.raises(ValueError, match="simulation diverged: reduce dt"):
            simulate([bad], 20.0, dt=0.028, burn_in=0.0)


def test_cli_simulate_json_is_the_results_to_dict(capsys):
    """``halfcar simulate --json`` prints exactly ``to_dict()`` of the library's call
    (:func:`nonlinear.sim_check.simulate_design`); nothing differs per run (the version
    is the installed one on both sides)."""
    import json

    from lti.app.cli.parser import main
    from lti.rendering import dumps
    from nonlinear.linearise import FluidFromB
    from nonlinear.sim_check import simulate_design

    argv = ["simulate", "--layout", "S1", "--road", "C", "--speed", "20", "--duration", "3",
            "--seed", "2", "--fluid", "c1=100,f0=20"]
    assert main([*argv, "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    res = simulate_design("S1", Scenario(road="C", speed=20.0), duration=3.0, seed=2,
                          fluid=FluidFromB("geometry", 20.0, c1=100.0))
    assert printed == json.loads(dumps(res.to_dict()))
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert text.startswith(str(res).splitlines()[0]) and str(res).splitlines()[-1] in text
