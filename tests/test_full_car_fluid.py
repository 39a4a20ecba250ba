"""The fluid inerter on the full car's four corners (issue 27, item 5): the node model, the
statistical linearisation on two tracks, the simulator on two tracks, the commands.

Every number against an independent computation: the port realisation of :mod:`lti.model`
(the full car's own exact solver, :func:`lti.tracks.track_rms`), the half car's node model,
linearisation and simulator (on identical tracks the full car is the half car with the
body doubled, and its simulation takes the same white noise), scipy's Lyapunov solve of
the augmented node model, and Monte Carlo against the exact RMS.
"""

from __future__ import annotations

import json
import math
import shlex

import numpy as np
import pytest
from conftest import run_cli
from scipy.linalg import solve_continuous_lyapunov

from lti.coherence import Coherence
from lti.errors import InputError
from lti.full_car import FullCar
from lti.model import build_model
from lti.network import Strut
from lti.nodal import nodal_model
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.tracks import augment_tracks, road_chains, track_rms, track_width
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import FluidParams
from nonlinear.linearise import SQRT_8_OVER_PI, friction_damping, linearise
from nonlinear.model import build_fluid_model
from nonlinear.simulator import Case, simulate

COMMON = dict(a=1.25, b=1.55, front_unsprung_mass=38.0, rear_unsprung_mass=47.0)
FULL = FullCar(body_mass=1400.0, pitch_inertia=2300.0, roll_inertia=600.0, **COMMON)
HALF = HalfCar(body_mass=700.0, pitch_inertia=1150.0, **COMMON)
FLUID = FluidParams(c1=2000.0, c2=300.0, f0=30.0)  # a moderate device: not friction-dominated
VEPS = 1e-3


def _response(A, E, C, D, w):
    n = A.shape[0]
    return np.array([C @ np.linalg.solve(1j * x * np.eye(n) - A, E) + D for x in w])


@pytest.mark.parametrize("layout", ["S1", "S2", "S3", "S3b"])
@pytest.mark.parametrize("bars", ["none", "plain", "network", "design"])
def test_the_node_model_against_the_port_realisation(layout, bars):
    """The full car's node model (every element on its own nodes, four corners, anti-roll
    networks on the twist) against lti.model's port realisation (the struts' admittances
    stamped on the levers): every output's frequency response to 1e-9 of its largest, over
    0.1-1000 rad/s, with motion ratios, plain bars, an anti-roll network with a rotary
    inerter, and a design's anti-roll network."""
    car = FullCar(front_motion_ratio=0.85, rear_motion_ratio=0.7, **COMMON,
                  **({"front_anti_roll_stiffness": 2e4, "rear_anti_roll_stiffness": 8e3}
                     if bars == "plain" else {}),
                  **({"front_anti_roll": Strut("k | b", {"k": 15000.0, "b": 3.0})}
                     if bars == "network" else {}))
    s = Suspension(layout)
    if bars == "design":
        s = s.with_anti_roll({"rear": ("k | (b - c)", {"k": 8000.0, "b": 2.0, "c": 500.0})})
    m = nodal_model(car, s.front, s.rear, anti_roll=s.anti_roll)
    p = build_model(car, s.front.network, s.front.vector, s.rear.network, s.rear.vector,
                    anti_roll=s.anti_roll)
    w = np.logspace(-1, 3, 40)
    H1, H2 = _response(m.A, m.E, m.C, m.D, w), _response(p.A[0], p.E[0], p.C[0], p.D[0], w)
    scale = np.abs(H2).max(axis=(0, 2))
    assert np.all(np.abs(H1 - H2).max(axis=(0, 2)) <= 1e-9 * scale)
    n_b = len(s.front_network.inerters) + len(s.rear_network.inerters)
    assert m.corners == tuple(c for c in ("fl", "fr", "rl", "rr")
                              for _ in s.front_network.inerters
                              * (c[0] == "f") + s.rear_network.inerters * (c[0] == "r"))
    assert m.Cv.shape[0] == 2 * n_b  # each axle's inerter on both corners; bars' ideal


def test_a_port_pushes_its_own_corner():
    """The force pair across the front-left inerter (``Bf``) moves the body as a force at
    the front-left corner would: its direct feed into heave, pitch and roll is the
    corner's lever over the inertias (F/m, -a F/I_y, +t/2 F/I_x, written out), with the
    inerter across the strut (k | b | c: the port acts on the body itself)."""
    s = Suspension("k | b | c", front={"k": 2e4, "b": 200.0, "c": 1500.0},
                   rear={"k": 2e4, "b": 200.0, "c": 1500.0})
    m = build_fluid_model(FULL, s)
    fl = m.corners.index("fl")
    M = FULL.mass_matrix() + sum(200.0 * np.outer(g, g) for g in FULL.levers())
    g = FULL.levers()[0]
    expected = -np.linalg.solve(M, g)[:3]  # F resists the extension: -F on g . q
    assert np.allclose(m.Df[:3, fl], expected, rtol=1e-10, atol=0)


def test_identical_tracks_linearise_as_the_half_car():
    """With gamma = 1 the full car (the half car's body doubled) linearises as the half car:
    each device's c_eq, sigma_v and RMS force, heave, pitch, every corner's travel and tyre
    load to 1e-9; roll exactly 0; one device per axle (the two corners tied)."""
    s = Suspension("S3b")
    road = Road.iso("C")
    lf = linearise(FULL, s, FLUID, road, 20.0, coherence="identical", veps=VEPS)
    lh = linearise(HALF, s, FLUID, road, 20.0, veps=VEPS)
    assert lf.devices == lh.devices
    for field in ("c_eq", "sigma_v", "sigma_force"):
        assert np.allclose(getattr(lf, field), getattr(lh, field), rtol=1e-9, atol=0)
    f, h = lf.as_dict(), lh.as_dict()
    assert f["roll_acc"] == 0.0
    for name in ("body_acc", "pitch_acc"):
        assert f[name] == pytest.approx(h[name], rel=1e-9)
    for corner, axle in (("fl", "front"), ("fr", "front"), ("rl", "rear"), ("rr", "rear")):
        assert f[f"travel_{corner}"] == pytest.approx(h[f"travel_{axle}"], rel=1e-9)
        assert f[f"tire_load_{corner}"] == pytest.approx(h[f"tire_load_{axle}"], rel=1e-9)


@pytest.mark.parametrize("coh", ["independent", "isotropic", "-0.3"])
def test_a_linear_device_linearises_to_the_exact_rms(coh):
    """c1 = f0 = 0: the linearisation is exact at its start (0 iterations), and its RMS is
    the exact RMS of the network with c2 written in parallel with each inerter, solved by
    the port realisation on both tracks (lti.tracks.track_rms: scipy's solve), to 1e-9."""
    s = Suspension("S1")
    lin = linearise(FULL, s, FluidParams(c2=2500.0), Road.iso("B"), 15.0, coherence=coh)
    assert lin.iterations == 0
    written = Suspension("k | ((b | c2) - c)", front={**s.front.as_dict(), "c2": 2500.0},
                         rear={**s.rear.as_dict(), "c2": 2500.0})
    ref = track_rms(FULL, written, "B", 15.0, Coherence.parse(coh))
    for name, value in lin.as_dict().items():
        assert value == pytest.approx(ref[name], rel=1e-9), name


def test_the_closure_holds_at_the_solution_and_both_corners_move_alike():
    """At the converged linearisation on isotropic tracks (independent front and rear inputs
    here, so scipy's plain Lyapunov solve applies), the node model with c_eq stamped across
    each corner's inerter, augmented by the tracks' filters (lti.tracks.augment_tracks) and
    solved by scipy: the left and the right port's sigma_v agree (1e-9) and equal the
    result's; c_eq is the Gaussian closure of that sigma_v (1e-7, the iteration's tol)."""
    s = Suspension("S3")
    road = Road.iso("C")
    lin = linearise(FULL, s, FLUID, road, 20.0, coherence="isotropic", veps=VEPS,
                    independent=True)
    ceq = dict(zip(lin.devices, lin.c_eq))
    m = build_fluid_model(FULL, s, {key: FluidParams(c2=float(c)) for key, c in ceq.items()})
    Aa, B1, B2, Ca = augment_tracks(m.A, m.E, m.Cv, np.zeros((m.Cv.shape[0], 4)), road, 20.0,
                                    Coherence("isotropic"), track_width(FULL))
    B = np.hstack([B1, B2])
    P = solve_continuous_lyapunov(Aa, -B @ B.T)
    sig = np.sqrt(np.einsum("pi,ij,pj->p", Ca, P, Ca))
    for k, (axle, name) in enumerate(lin.devices):
        ports = [i for i, (ax, nm, _) in enumerate(m.inerters) if (ax, nm) == (axle, name)]
        assert len(ports) == 2
        assert sig[ports[0]] == pytest.approx(sig[ports[1]], rel=1e-9)
        assert sig[ports[0]] == pytest.approx(lin.sigma_v[k], rel=1e-7)
        closure = (FLUID.c2 + SQRT_8_OVER_PI * FLUID.c1 * sig[ports[0]]
                   + float(friction_damping(FLUID.f0, sig[ports[0]], VEPS)))
        assert lin.c_eq[k] == pytest.approx(closure, rel=1e-7)


def test_coherence_is_a_full_cars_in_the_linearisation():
    with pytest.raises(InputError, match="coherence is a full car's"):
        linearise(HALF, Suspension("S1"), FLUID, Road.iso("A"), 10.0, coherence="isotropic")


# -- the simulator ---------------------------------------------------------------------------

def _exact(car, design, coherence):
    """The exact RMS of the car's raw outputs on C20 (lti.evaluate: lti.tracks.track_variances)."""
    import lti

    a = lti.evaluate(design, Scenario(road="C", speed=20.0, vehicle=car, coherence=coherence))
    return np.array([a.case.values[n] for n in car.outputs])


def test_opposite_tracks_simulate_the_antisymmetric_part_alone():
    """gamma = -1 (the left track minus the right): only the antisymmetric part, so heave and
    pitch vanish (to rounding) and roll, travels and tyre loads within three 95 % half-widths of
    the exact RMS (the part once took the symmetric part's place: identical tracks)."""
    r = simulate([_case(FULL, "-1", fluid=None)], 100.0, seeds=(0, 1), batches=8, store=())
    exact = _exact(FULL, "S1", "-1")
    assert max(r.rms[0][0], r.rms[0][1]) <= 1e-12 * r.rms[0][2]  # rounding of the mix
    assert exact[2] > 0.5  # roll: the whole road's twist
    assert np.all(np.abs(r.rms[0][2:] - exact[2:]) <= 3 * r.ci95[0][2:])


def test_full_and_other_cars_are_not_simulated_in_one_batch():
    with pytest.raises(InputError, match="all be full cars or none"):
        simulate([_case(HALF), _case(FULL, "isotropic")], 1.0)


def test_a_full_cars_linearised_batch_has_no_eq24_fitness():
    from nonlinear.linearise import linearise_batch

    s = Suspension("S1")
    lb = linearise_batch(FULL, s.front_network, s.front.vector, s.rear.vector, FLUID,
                         Road.iso("C"), 20.0, coherence="isotropic")
    with pytest.raises(InputError, match="eq \\(24\\) of the half car's six outputs"):
        lb.fitness(np.ones(6))


def test_the_advised_step_of_a_stiff_quadratic_damper_divides_the_delay():
    """A design whose explicit quadratic damping outgrows the converged step during the run
    is refused naming a step that divides the wheelbase delay, and that step runs."""
    import re

    s = Suspension("k | b", front={"k": 1e4, "b": 100.0}, rear={"k": 1e4, "b": 100.0})
    from nonlinear.linearise import FluidFromB
    from nonlinear.sim_check import simulate_design

    scen = Scenario(road="C", speed=20.0, vehicle=FULL)
    with pytest.raises(InputError, match="divides|wheelbase delay over") as e:
        simulate_design(s, scen, fluid=FluidFromB(), duration=10.0)
    dt = float(re.search(r"give dt = ([0-9.e-]+) s", str(e.value))[1])
    r = simulate_design(s, scen, fluid=FluidFromB(), duration=10.0, dt=dt)
    assert r.dt == pytest.approx(dt) and np.isfinite(r.rms["roll_acc"])


def test_a_coarse_step_gives_no_weighted_record():
    """At a step above WEIGHTING_STEP_MAX the Wk-weighted record would be low (20 % at
    35 ms): no a_w, crest factor or VDV, and the text says why."""
    from nonlinear.sim_check import WEIGHTING_STEP_MAX, simulate_design

    tau = FULL.wheelbase / 20.0
    dt = tau / math.floor(tau / (2 * WEIGHTING_STEP_MAX))
    r = simulate_design("S1", Scenario(road="C", speed=20.0, vehicle=FULL), duration=20.0,
                        dt=dt)
    assert r.iso2631 is None and "too coarse for the weighting" in str(r)

def _case(car, coherence=None, fluid=FLUID, design="S1", **kw):
    scen = Scenario(road="C", speed=20.0, vehicle=car,
                    **({} if coherence is None else {"coherence": coherence}), **kw)
    return Case(scen, Suspension(design), fluid)


def test_identical_tracks_simulate_as_the_half_car():
    """On identical tracks the full car's road is the half car's white noise (part 0's
    streams are the half car's), so with nonlinear fluid inerters (c1, f0) its simulated
    heave, pitch and corners equal the half car's run sample by sample: every RMS to 1e-9,
    roll below 1e-12 of heave, and the stored road under fl and fr is the half car's front
    road."""
    kw = dict(seeds=(3, 4), batches=4, burn_in=1.0)
    rh = simulate([_case(HALF)], 8.0, **kw)
    rf = simulate([_case(FULL, "identical")], 8.0, **kw)
    assert rf.y.shape[-1] == 15 and rh.y.shape[-1] == 8
    h, f = rh.rms[0], rf.rms[0]
    pairs = [(0, 0), (1, 1), (2, 3), (2, 4), (3, 5), (3, 6), (4, 7), (4, 8), (5, 9), (5, 10)]
    for i, j in pairs:
        assert f[j] == pytest.approx(h[i], rel=1e-9)
    assert f[2] <= 1e-12 * f[0]
    assert np.allclose(rf.y[..., 11], rh.y[..., 6], rtol=0, atol=1e-14)
    assert np.allclose(rf.y[..., 12], rh.y[..., 6], rtol=0, atol=1e-14)
    assert np.allclose(rf.y[..., 13], rh.y[..., 7], rtol=0, atol=1e-14)


def test_identical_tracks_take_the_half_cars_step():
    """On identical tracks the full car's roll vanishes; the step limit must not read its
    rounding as a bias (it did: 1.2e-3 at 2 ms, so default_dt fell to 0.25 ms, 8 x the
    steps): the converged step is the half car's, and roll's bias is exactly 0."""
    from nonlinear.simulator import check_step, default_dt

    full, half = _case(FULL, "identical"), _case(HALF)
    assert default_dt([full]) == default_dt([half])
    chk = check_step(full, default_dt([half]))
    assert chk.ok and chk.linear_bias[2] == 0.0


@pytest.mark.parametrize("coh", ["isotropic",
                                 pytest.param("independent", marks=pytest.mark.slow),
                                 pytest.param("0.5", marks=pytest.mark.slow)])
def test_ideal_inerters_simulate_to_the_exact_rms(coh):
    """Ideal inerters (the linear car) on two tracks with a coherence filter: Monte Carlo
    (200 s x 4 seeds after the burn-in, every part its own noise, the coherence filters
    started stationary) against the exact RMS of lti.evaluate (the port realisation with
    each part's coherence filter written into the car, lti.tracks.track_variances: not the
    simulator's road chains): every output within three times its 95 % half-width (33
    comparisons; the batch means' interval is itself uncertain by about 25 %), and the
    intervals within 10 %, so that a missing part or a wrong gain (a factor sqrt 2) fails."""
    car = FullCar(front_anti_roll_stiffness=2e4, **COMMON)
    r = simulate([_case(car, coh, fluid=None, design="S3b")], 200.0, seeds=(0, 1, 2, 3),
                 batches=8, store=())
    exact = _exact(car, "S3b", coh)
    assert np.all(np.abs(r.rms[0] - exact) <= 3 * r.ci95[0]), (r.rms[0] - exact) / r.ci95[0]
    assert np.all(r.ci95[0] < 0.1 * exact)  # intervals tight enough for the test to fail


def test_the_coherence_filters_start_stationary():
    """At the first step, over 300 seeds, the variance of ``road_fl - road_fr`` (twice the
    antisymmetric part, which the isotropic filter shapes) is its stationary value from the
    chains' Lyapunov solve (scipy, lti.tracks.road_chains) within the sampling error (25 %;
    its standard error is 8 %); a filter started at rest gives 3 x more here, as the
    check beside it shows."""
    road = Road.iso("C")
    r = simulate([_case(FULL, "isotropic", fluid=None)], 0.02, seeds=tuple(range(300)),
                 batches=2, burn_in=0.0, store_every=1, store=(11, 12))
    d = r.y[0, :, 0, 0] - r.y[0, :, 0, 1]
    A, B1, B2, U, _ = road_chains(road, 20.0, Coherence("isotropic"), track_width(FULL))
    B = np.hstack([B1, B2])
    P = solve_continuous_lyapunov(A, -B @ B.T)
    u = U[0] - U[1]
    exact = float(u @ P @ u)
    assert np.var(d) == pytest.approx(exact, rel=0.25)
    heads = [i for i in range(len(u)) if np.any(B1[i]) or np.any(B2[i])]
    at_rest = u[heads[2]] ** 2 * road.variance()  # the antisymmetric front copy's feed alone
    assert at_rest > 3 * exact


@pytest.mark.slow
def test_fluid_inerters_on_two_tracks_simulate_near_the_linearisation():
    """Nonlinear devices (c1, f0) on isotropic tracks: the simulated RMS of every output
    (120 s x 4 seeds) within the Gaussian closure's error (3 %, reports/linearisation.md:
    at most 1.5 % for non-friction-dominated devices) plus twice the 95 % half-width of
    the linearised prediction, roll included."""
    lin = linearise(FULL, Suspension("S1"), FLUID, Road.iso("C"), 20.0,
                    coherence="isotropic", veps=VEPS)
    r = simulate([_case(FULL, "isotropic")], 120.0, seeds=(0, 1, 2, 3), batches=8,
                 store=())
    assert not any(lin.friction_dominated)
    assert np.all(np.abs(r.rms[0] - lin.rms) <= 0.03 * lin.rms + 2 * r.ci95[0])


# -- the commands ----------------------------------------------------------------------------

def _csv(path):
    """The numeric rows of a simulate CSV (two header lines of names and units)."""
    rows = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")][2:]
    return np.array([[float(x) for x in ln.split(",")] for ln in rows])


def test_simulate_a_full_car(full_file, capsys, tmp_path):
    """halfcar simulate on a full car: the eleven outputs with their intervals, the tracks'
    coherence in the text and the JSON inputs, a CSV with time, the outputs and the road
    under each wheel, whose rear wheels meet the front wheels' road the wheelbase delay later
    (1e-9 of its RMS, after the burn-in); its roll within the closure's 3 % and twice its
    half-width of the linearised one (check --fluid geometry, the same bars)."""
    out_csv = tmp_path / "run.csv"
    code, out, err = run_cli(capsys, "simulate", "--vehicle", full_file, "--layout", "S1",
                             "--road", "C", "--speed", "20", "--duration", "10", "--json",
                             "--anti-roll", "k", "--anti-roll-front", "k=20000",
                             "--anti-roll-rear", "k=9000", "--out", str(out_csv))
    assert code == 0, err
    res = json.loads(out)
    assert list(res["rms"])[:3] == ["body_acc", "pitch_acc", "roll_acc"]
    assert res["inputs"]["coherence"] == "isotropic"
    head = [ln for ln in out_csv.read_text().splitlines() if not ln.startswith("#")][0]
    assert head.split(",")[-4:] == ["road_fl", "road_fr", "road_rl", "road_rr"]
    assert head.split(",")[:4] == ["t", "body_acc", "pitch_acc", "roll_acc"]
    data = _csv(out_csv)
    t, fl, rl = data[:, 0], data[:, -4], data[:, -2]
    lag = int(round(FullCar().wheelbase / 20.0 / (t[1] - t[0])))
    assert np.abs(rl[lag:] - fl[:-lag]).max() <= 1e-9 * np.sqrt(np.mean(fl ** 2))
    code, out2, err = run_cli(capsys, "check", "--vehicle", full_file, "--layout", "S1",
                              "--road", "C", "--speed", "20", "--fluid", "geometry", "--json",
                              "--anti-roll", "k", "--anti-roll-front", "k=20000",
                              "--anti-roll-rear", "k=9000")
    assert code == 0, err
    lin = json.loads(out2)["roll_acc"]
    roll, ci = res["rms"]["roll_acc"], res["ci95"]["roll_acc"]
    assert abs(roll - lin) <= 0.03 * lin + 2 * ci
    code, out, err = run_cli(capsys, "simulate", "--vehicle", full_file, "--layout", "S1",
                             "--duration", "5", "--coherence", "identical")
    assert code == 0 and "two tracks of coherence identical" in out


def test_check_and_optimize_with_fluid_inerters_on_a_full_car(full_file, capsys):
    """check --fluid on a full car: one device per axle in the JSON, the roll of the
    linearised design; optimize --fluid prints a simulate line with the tracks' coherence
    and the tuned bars, and that line runs (the simulated roll near the linearised one)."""
    code, out, err = run_cli(capsys, "check", "--vehicle", full_file, "--layout", "S1",
                             "--road", "C", "--speed", "20", "--fluid", "geometry", "--json")
    assert code == 0, err
    res = json.loads(out)
    assert [(d["axle"], d["name"]) for d in res["fluid"]["devices"]] == [("front", "b"),
                                                                       ("rear", "b")]
    code, out, err = run_cli(capsys, "optimize", "--vehicle", full_file, "--layout", "S1",
                             "--road", "C", "--speed", "20", "--fluid", "geometry",
                             "--anti-roll", "k", "--particles", "8", "--iterations", "4",
                             "--restarts", "1", "--coherence", "0.5")
    assert code == 0, err
    linearised = float(next(ln for ln in out.splitlines() if ln.startswith("roll_acc"))
                       .split()[2])
    line = next(ln for ln in out.splitlines() if ln.startswith("verify by simulation: "))
    argv = shlex.split(line.split(": ", 1)[1])[1:]
    assert argv[argv.index("--coherence") + 1] == "0.5"
    assert "--anti-roll-front" in argv and "--anti-roll-rear" in argv
    code, out, err = run_cli(capsys, *argv, "--duration", "30", "--json")
    assert code == 0, err
    res = json.loads(out)
    assert res["inputs"]["anti_roll"]["front"]["network"] == "k"
    roll, ci = res["rms"]["roll_acc"], res["ci95"]["roll_acc"]
    assert abs(roll - linearised) <= 0.03 * linearised + 2 * ci


@pytest.mark.parametrize("argv, match", [
    (("simulate", "--layout", "S1", "--coherence", "1.5"), "between -1 and 1"),
    (("check", "--layout", "b | c", "--front", "b=300,c=1500", "--rear", "b=300,c=1500",
      "--fluid", "geometry"), "no static stiffness path"),
    (("check", "--layout", "S1", "--anti-roll", "c", "--anti-roll-front", "c=1e9",
      "--anti-roll-rear", "c=1e9", "--fluid", "geometry"), "no stationary response to start"),
    (("simulate", "--layout", "S1", "--damper-asymmetry", "2"), "asymmetric dampers"),
    (("event", "--layout", "S1", "--event", "bump:height=0.05,length=0.5", "--fluid",
      "geometry", "--damper-asymmetry", "2"), "asymmetric dampers"),
    (("event", "--layout", "S1", "--event", "bump:height=0.05,length=0.5",
      "--damper-asymmetry", "2"), "four corners are not built"),
    (("design-inerter",), "full car"),
])
def test_what_the_full_car_still_refuses(argv, match, full_file, capsys):
    code, out, err = run_cli(capsys, *argv, "--vehicle", full_file)
    assert code == 2 and err.startswith("halfcar: error: ") and err.count("\n") <= 1, err
    assert match in err


def test_a_store_column_beyond_the_cars_is_refused():
    with pytest.raises(InputError, match="column indices 0-7"):
        simulate([_case(HALF)], 1.0, store=(8,))
    with pytest.raises(InputError, match="column indices 0-14"):
        simulate([_case(FULL, "isotropic")], 1.0, store=(15,))


def test_a_damped_tyre_is_refused_in_the_full_cars_nonlinear_model():
    car = FullCar(front_tire_damping=100.0)
    with pytest.raises(InputError, match="front_tire_damping must be 0"):
        simulate([_case(car, "isotropic")], 1.0)


# -- road events with fluid inerters ---------------------------------------------------------

def _relative(a, b):
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def test_an_event_under_both_sides_flies_as_the_half_car():
    """A 5 cm bump under all four wheels, the paper's S1 with Table 4 fluid inerters
    (c1, f0): the full car's run (four contacts, four flights) is the half car's (two) with
    the body doubled, every output sample by sample to 1e-9 of its peak, each corner's
    flight the same as its axle's to 1e-9 s, roll below 1e-10 of pitch."""
    from lti.events import Bump
    from nonlinear.events import event_simulation
    from nonlinear.fluid_inerter import fluid_for

    s = Suspension("S1")
    fluid = fluid_for(s, "table4")
    rh = event_simulation(HALF, s, fluid, Bump(0.05, 0.5), 10.0, weighted=True)
    rf = event_simulation(FULL, s, fluid, Bump(0.05, 0.5), 10.0, weighted=True)
    assert np.array_equal(rh.times, rf.times)
    pairs = {"body_acc": "body_acc", "pitch_acc": "pitch_acc", "travel_fl": "travel_front",
             "travel_rr": "travel_rear", "tire_load_fr": "tire_load_front",
             "tire_load_rl": "tire_load_rear", "body_acc_wk": "body_acc_wk"}
    for full_name, half_name in pairs.items():
        assert _relative(rf.outputs[full_name], rh.outputs[half_name]) < 1e-9, full_name
    assert np.abs(rf.outputs["roll_acc"]).max() < 1e-10 * np.abs(rf.outputs["pitch_acc"]).max()
    axle = {"fl": "front", "fr": "front", "rl": "rear", "rr": "rear"}
    half = {f.wheel: f for f in rh.flights}
    assert len(rf.flights) == 4 and len(rh.flights) == 2
    for f in rf.flights:
        assert f.lift_off == pytest.approx(half[axle[f.wheel]].lift_off, abs=1e-9)
        assert f.landing == pytest.approx(half[axle[f.wheel]].landing, abs=1e-9)


@pytest.mark.parametrize("side", ["left", "right"])
def test_a_small_one_sided_event_with_ideal_inerters_is_the_linear_transient(side):
    """A 1.5 cm pothole under one side's wheels, ideal inerters, the wheels on the road:
    every contact force is zero, so the run is the exact linear flow and reproduces
    lti.transient.event_response (the first-order-hold transient of the port realisation,
    with the car's bar) on the common samples to 1e-9 of each output's peak, roll included
    and of the sign of the side."""
    from lti.events import Pothole
    from lti.transient import event_response
    from nonlinear.events import event_simulation

    car = FullCar(front_anti_roll_stiffness=2e4, **COMMON)
    s = Suspension("S3b")
    r = event_simulation(car, s, "ideal", Pothole(0.015, 0.8), 10.0, weighted=True,
                         duration=1.2, side=side)
    lin = event_response(car, s, Pothole(0.015, 0.8), 10.0, weighted=True, duration=1.2,
                         step=r.fine_step, side=side)
    assert not r.flights
    _, i, j = np.intersect1d(r.times, lin.times, return_indices=True)
    assert i.size >= lin.times.size - 3
    for name in lin.outputs:
        assert _relative(r.outputs[name][i], lin.outputs[name][j]) < 1e-9, name
    first = np.flatnonzero(np.abs(r.outputs["roll_acc"]) > 1e-6)[0]
    assert np.sign(r.outputs["roll_acc"][first]) == (-1 if side == "left" else 1)


def test_a_pothole_under_the_left_wheels_lifts_only_those():
    """A 5 cm pothole under the left wheels at 10 m/s with fluid inerters: only fl and rl
    fly, each lands, and the bump stops at 15 mm catch only the left struts."""
    from lti.events import Pothole
    from nonlinear.events import event_simulation
    from nonlinear.fluid_inerter import fluid_for

    s = Suspension("S1")
    r = event_simulation(FULL, s, fluid_for(s, "geometry"), Pothole(0.05, 0.5), 10.0,
                         side="left", travel_limit=0.015)
    assert {f.wheel for f in r.flights} == {"fl", "rl"}
    assert all(math.isfinite(f.landing) for f in r.flights)
    force = dict(zip(("fl", "fr", "rl", "rr"), r.batch.bump_stop_force[0]))
    assert force["fl"] > 0 and force["fr"] == 0 and force["rr"] == 0


def test_a_lifted_wheel_of_a_full_car_points_to_its_flight_simulator(full_file, capsys):
    """The full car's flights are simulated (lti.event_metrics.flight_simulated): the event
    table's note and the optimum's event lines name the simulator, as the half car's do."""
    bump = ("--event", "bump:height=0.1,length=0.5", "--speed", "15", "--side", "left")
    code, out, err = run_cli(capsys, "event", "--vehicle", full_file, "--layout", "S0", *bump)
    assert code == 0, err
    assert "the fl and rl wheel(s) leave the road" in out
    assert "--fluid geometry simulates the flight (one-sided tyre contact)" in out
    assert "none for this car yet" not in out
    code, out, err = run_cli(capsys, "optimize", "--vehicle", full_file, "--layout", "S0",
                             *bump, "--particles", "4", "--iterations", "2")
    assert code == 0, err
    assert "(halfcar event --fluid simulates the flight)" in out
    assert "none for this car yet" not in out


def test_halfcar_event_with_fluid_inerters_on_a_full_car(full_file, capsys, tmp_path):
    """halfcar event --fluid --side left on a full car: an ideal and a fluid row per design,
    the fluid row's air time per corner in the JSON (left wheels only), and the CSV and the
    figure written."""
    csv = tmp_path / "ev.csv"
    png = tmp_path / "ev.png"
    code, out, err = run_cli(capsys, "event", "--vehicle", full_file, "--layout", "S1",
                             "--event", "pothole:depth=0.05,length=0.5", "--side", "left",
                             "--fluid", "geometry", "--json", "--csv", str(csv),
                             "--plot", str(png))
    assert code == 0, err
    rows = json.loads(out)["designs"]
    assert [r["model"] for r in rows] == ["ideal", "fluid"]
    air = rows[1]["air_time"]
    assert air["fl"] > 0 and air["rl"] > 0 and air["fr"] == 0 and air["rr"] == 0
    assert csv.stat().st_size > 0 and png.stat().st_size > 0
