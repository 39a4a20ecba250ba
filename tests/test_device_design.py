"""Fluid-aware tuning, the device design space and the simulated checks
(nonlinear/fluid_tuning.py, device_geometry.py, sim_check.py, validation.py).

References: :func:`nonlinear.linearise.linearise` per design (the batched objective must
agree with it), the exact RMS of the linearised design written as a linear network, eqs
(14) and (21) through :class:`~nonlinear.fluid_inerter.FluidInerter`, the geometric rules
of the bounds written out again here, and the time simulator.
"""

from __future__ import annotations

import numpy as np
import pytest

from lti.comfort import select_rms_batch
from lti.fitness import Weights, baseline_rms, fitness
from lti.model import OUTPUTS
from lti.network import Strut
from lti.presets import LAYOUTS
from lti.problem import DesignProblem
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.swarm import PSOOptions, optimize
from lti.vehicle import HalfCar
from nonlinear.device_geometry import OIL_GRADES, DeviceBounds, design_inerter, helix_axial_length
from nonlinear.fluid_inerter import FluidInerter, FluidParams, HelixGeometry, Oil
from nonlinear.fluid_tuning import LinearisedFluid, linearised_rms
from nonlinear.linearise import (
    FluidFromB,
    equivalent_suspension,
    linearise,
)
from nonlinear.sim_check import fitness_from_batches, simulate_check
from nonlinear.simulator import DEFAULT_VEPS
from nonlinear.validation import STRESS_CASES, VALIDATION_CASES, paired_ratio, validate

V = HalfCar()
A10 = (Road.iso("A"), 10.0)
S1, S3B = LAYOUTS["S1"], LAYOUTS["S3b"]


def _swarm(net, n, seed):
    from lti.problem import default_bounds

    lo, hi = default_bounds(net)
    rng = np.random.default_rng(seed)
    return lo + (hi - lo) * rng.random((n, lo.size)), lo + (hi - lo) * rng.random((n, lo.size))


# -- the linearised objective ----------------------------------------------------------------


def test_objective_is_the_linearisation_of_each_design():
    P, R = _swarm(S3B.network, 4, 3)
    spec = FluidFromB("geometry", f0=30.0)
    obj = DesignProblem(S3B.network, Scenario(*A10, vehicle=V),
                        model=LinearisedFluid(spec, tol=1e-10))
    J = obj(np.hstack([P, R]))
    base = baseline_rms(V, *A10)
    for i in range(4):
        f = Strut(S3B.network, dict(zip(S3B.network.names, P[i])))
        r = Strut(S3B.network, dict(zip(S3B.network.names, R[i])))
        lin = linearise(V, Suspension.of(f, r), spec, *A10, veps=DEFAULT_VEPS, tol=1e-10)
        assert J[i] == pytest.approx(fitness(lin.rms, base)[0], rel=1e-9)


def test_weighted_outputs_come_from_the_equivalent_network():
    P, R = _swarm(S1.network, 3, 4)
    spec = FluidFromB("table4", f0=30.0)
    names = OUTPUTS + ("body_acc_wk", "comfort_av")
    r, lb = linearised_rms(V, Suspension.batch(S1.network, P, R), spec, *A10, names, tol=1e-10)
    np.testing.assert_allclose(r[:, :6], lb.rms, rtol=1e-8)
    for i in range(3):
        f = Strut(S1.network, dict(zip(S1.network.names, P[i])))
        q = Strut(S1.network, dict(zip(S1.network.names, R[i])))
        eq = equivalent_suspension(Suspension.of(f, q), lb.devices, lb.c_eq[i])
        ef, er = eq.front, eq.rear
        ref = select_rms_batch(V, Suspension.of(ef, er), *A10, names)[0]
        np.testing.assert_allclose(r[i], ref, rtol=1e-9)


def test_ideal_fluid_tuning_is_the_plain_pso():
    """With no fluid the linearised objective is the exact one: the same swarm, the same
    optimum as lti.swarm.optimize with the exact model."""
    opts = PSOOptions(10, 12)
    a = optimize("S1", options=opts, seed=5, progress=False)
    b = optimize("S1", model=LinearisedFluid(None), options=opts, seed=5, progress=False)
    np.testing.assert_allclose(b.result.x, a.result.x, rtol=1e-9)
    assert b.result.f == pytest.approx(a.result.f, rel=1e-9)
    assert b.at_bounds == a.at_bounds


def test_fluid_tuning_options():
    opts = PSOOptions(8, 8)
    spec = FluidFromB("geometry")
    res = optimize("S3b", model=LinearisedFluid(spec), options=opts, seed=1, progress=False,
                   bounds={"k1": (12000.0, 12000.0), "rear.b": (100.0, 300.0)},
                   same_front_rear=False, start=Suspension("S3b"), restarts=2, max_restarts=2)
    assert res.front.as_dict()["k1"] == 12000.0 and 100 <= res.rear.as_dict()["b"] <= 300
    assert len(res.restarts) == 2 and res.result.f == min(res.restarts)
    start = res.problem(np.concatenate([S3B.front.replace(k1=12000.0).vector,
                                          S3B.rear.replace(k1=12000.0, b=300.0).vector])[None])
    assert res.result.f <= start[0] + 1e-12  # the start (clipped into the bounds) is a particle
    same = optimize("S1", model=LinearisedFluid(spec), options=opts, progress=False,
                    same_front_rear=True)
    assert same.front.as_dict() == same.rear.as_dict()
    fixed = optimize("S1", model=LinearisedFluid(spec), progress=False,
                     bounds={n: (v, v) for n, v in S1.front.as_dict().items()})
    assert fixed.result.evaluations == 1
    with pytest.raises(ValueError, match="no inerter"):
        optimize("S0", model=LinearisedFluid(spec))
    with pytest.raises(ValueError, match="restarts"):
        optimize("S1", model=LinearisedFluid(spec), restarts=0)


# -- oils and the device design space -----------------------------------------------------------


def test_oil_grades():
    for name, oil in OIL_GRADES.items():
        assert oil.mu / oil.rho * 1e6 == pytest.approx(float(name[2:]), rel=1e-12)  # ISO 3448
        assert 840 <= oil.rho <= 890
    assert OIL_GRADES["VG46"].rho == Oil().rho
    assert OIL_GRADES["VG46"].mu == pytest.approx(Oil().mu, rel=0.01)  # the project's oil


def test_decoded_devices_are_buildable():
    db = DeviceBounds()
    u = np.random.default_rng(0).random((2000, 5))
    for rho, bb in ((870.0, (50.0, 800.0)), (845.0, (10.0, 3000.0))):
        d = db.decode(u, rho, bb)
        ok = d["feasible"]
        assert ok.mean() > 0.5
        D, dt, rod, R, length = (d[k][ok] for k in ("bore_diameter", "tube_diameter",
                                                    "rod_diameter", "bend_radius", "length"))
        assert np.all((0.030 <= D) & (D <= 0.080) & (0.002 <= dt) & (dt <= 0.010))
        assert np.all((rod >= 0.012 - 1e-15) & (rod <= 0.6 * D + 1e-15))
        assert np.all(R >= D / 2 + 0.005 + dt / 2 + 0.001 - 1e-15) and np.all(R <= 0.08)
        pitch = dt + 0.002
        coil = length / np.hypot(2 * np.pi * R, pitch) * pitch
        assert np.all(coil <= 0.25 * (1 + 1e-12)) and np.all(length >= 0.1 * (1 - 1e-12))
        for i in np.flatnonzero(ok)[:50]:
            dev = FluidInerter(float(d["length"][i]),
                               HelixGeometry(float(d["bore_diameter"][i]),
                                             float(d["rod_diameter"][i]),
                                             float(d["tube_diameter"][i]),
                                             float(d["bend_radius"][i])), Oil(rho, 0.04))
            assert bb[0] * (1 - 1e-9) <= dev.b <= bb[1] * (1 + 1e-9)
            assert helix_axial_length(dev, db) <= 0.25 * (1 + 1e-12)


def test_encode_inverts_decode():
    db = DeviceBounds()
    g = HelixGeometry()
    u = db.encode(g, 455.0, 870.0)
    d = db.decode(u, 870.0)
    assert d["bore_diameter"] == pytest.approx(g.bore_diameter)
    assert d["rod_diameter"] == pytest.approx(g.rod_diameter)
    assert d["tube_diameter"] == pytest.approx(g.tube_diameter)
    assert d["bend_radius"] == pytest.approx(g.bend_radius)
    assert d["length"] == pytest.approx(FluidInerter.for_inertance(455.0).length, rel=1e-9)


@pytest.mark.parametrize("kw, match", [
    (dict(tube_diameter=(0.01, 0.002)), "lo <= hi"),
    (dict(rod_ratio_max=1.2), "rod < bore"),
    (dict(rod_min=0.05), "does not fit the smallest bore"),
    (dict(bend_radius_max=0.03), "below the coil's smallest radius"),
    (dict(helix_length_max=1e-4), "no room"),
    (dict(tube_wall=-1.0), "tube_wall"),
])
def test_bad_device_bounds(kw, match):
    with pytest.raises(ValueError, match=match):
        DeviceBounds(**kw)


# -- designing the device -------------------------------------------------------------------


def test_design_is_consistent_and_inside_the_bounds():
    d = design_inerter("S3b", options=PSOOptions(12, 10), seed=2, progress=False,
                       bounds={"b": (60.0, 500.0)}, grades=("VG22", "VG68"))
    assert d.grade in ("VG22", "VG68")
    for (axle, name), dev in d.devices.items():
        strut = d.front if axle == "front" else d.rear
        assert strut.as_dict()[name] == pytest.approx(dev.b, rel=1e-12)  # eq 14
        assert 60 * (1 - 1e-9) <= dev.b <= 500 * (1 + 1e-9)
        assert dev.oil == OIL_GRADES[d.grade]
    g = [dev.geometry for dev in d.devices.values()]
    assert g[0] == g[1]  # one device family (shared geometry) by default
    lin = linearise(V, Suspension.of(d.front, d.rear), d.fluid(), *A10, veps=DEFAULT_VEPS)
    np.testing.assert_allclose(d.linearised.rms, lin.rms, rtol=1e-12)
    assert d.J == pytest.approx(fitness(lin.rms, baseline_rms(V, *A10))[0], rel=1e-9)
    assert d.J == pytest.approx(d.result.f, rel=1e-5)  # the PSO's own (tol 1e-6) value
    assert not any(lin.friction_dominated)  # only trusted designs are admitted


def test_design_start_and_separate_devices():
    d = design_inerter(Suspension("S3b"), options=PSOOptions(8, 5), progress=False,
                       shared=False, restarts=2)
    fluid = {k: FluidInerter.for_inertance(b).params(30.0) for k, b in
             (((ax, "b"), s.as_dict()["b"]) for ax, s in (("front", S3B.front),
                                                           ("rear", S3B.rear)))}
    lin = linearise(V, Suspension(S3B.name), fluid, *A10, veps=DEFAULT_VEPS)
    J_start = fitness(lin.rms, baseline_rms(V, *A10))[0]
    assert d.J <= J_start * (1 + 1e-5)  # never worse than the paper's device on its values
    assert len(d.restarts) == 2


def test_design_bad_input():
    with pytest.raises(ValueError, match="no inerter"):
        design_inerter("S0")
    with pytest.raises(ValueError, match="grades must be among"):
        design_inerter("S1", grades=("VG5",))
    with pytest.raises(ValueError, match="f0"):
        design_inerter("S1", f0=-1.0)
    with pytest.raises(ValueError, match="no buildable device"):
        # b bounds no tube of 0.1-0.25 m of coil can reach
        design_inerter("S1", bounds={"b": (1e7, 2e7)}, options=PSOOptions(4, 2),
                       progress=False)



def test_design_estimates_before_it_starts_and_never_refuses():
    """The estimate is measured on the spot (one batch of the search's own evaluations)
    and handed over before the search; the library never refuses it (run policy is the
    command line's: lti.app.policy.refuser)."""
    import inspect

    from lti.app.policy import BudgetExceeded, refuser
    from lti.budget import Estimate

    assert "force" not in inspect.signature(design_inerter).parameters
    with pytest.raises(BudgetExceeded, match="force=True") as e:
        design_inerter("S1", options=PSOOptions(1000, 100_000), progress=False,
                       on_estimate=refuser(False))
    # 1000 x 100001 designs at a measured cost of at least 10 us each (the linearisation's
    # fixed-point iteration is an eigendecomposition per design and iteration)
    assert e.value.estimate.value > 1000 * 100_001 * 1e-5
    seen = []
    d = design_inerter("S1", options=PSOOptions(8, 5), progress=False,
                       on_estimate=seen.append)
    assert len(seen) == 1 and isinstance(seen[0], Estimate) and seen[0].value > 0
    assert np.isfinite(d.J)


def test_design_progress_counts_every_swarm_evaluation_of_every_restart():
    calls = []
    design_inerter("S1", options=PSOOptions(4, 3), restarts=2,
                   progress=lambda done, total: calls.append((done, total)))
    assert calls == [(k, 8) for k in range(1, 9)]  # 2 restarts x (1 + 3 iterations)
    with pytest.raises(TypeError, match="progress"):
        design_inerter("S1", progress="yes")


# -- simulated checks and validation ------------------------------------------------------------


def test_fitness_from_batches():
    rng = np.random.default_rng(1)
    bm = np.abs(1 + 0.05 * rng.standard_normal((40, 6)))[:, :] * np.arange(1, 7) ** 2
    base = np.arange(1, 7) * 1.1
    wv = Weights().vector / Weights().vector.sum()
    J, ci = fitness_from_batches(bm, base, wv)
    assert J == pytest.approx(fitness(np.sqrt(bm.mean(axis=0)), base)[0], rel=1e-12)
    assert 0 < ci < 0.05
    J0, ci0 = fitness_from_batches(np.tile(bm[0], (10, 1)), base, wv)
    assert ci0 == pytest.approx(0.0, abs=1e-15)


def test_paired_ratio():
    rng = np.random.default_rng(2)
    b = np.abs(1 + 0.1 * rng.standard_normal((30, 6)))
    r, ci = paired_ratio(1.21 * b, b)
    np.testing.assert_allclose(r, 1.1, rtol=1e-12)
    np.testing.assert_allclose(ci, 0.0, atol=1e-12)


@pytest.mark.slow  # multi-second: make test-slow (make test under 3 minutes)
def test_simulate_check_agrees_with_the_linearisation():
    fluid = {("front", "b"): FluidParams(c1=2000.0, f0=10.0),
             ("rear", "b"): FluidParams(c1=2000.0, f0=10.0)}
    chk = simulate_check(Scenario(Road.iso("C"), 20.0, vehicle=V), Suspension(S3B.name), fluid,
                         duration=120.0)
    assert chk.J is not None and chk.J_ci95 > 0 and chk.seeds == (0,)
    lin = linearise(V, Suspension(S3B.name), fluid, Road.iso("C"), 20.0, veps=DEFAULT_VEPS)
    np.testing.assert_allclose(chk.linearised, lin.rms, rtol=1e-12)
    # 4 x the 95 % half-width (about 8 sigma) plus the closure error measured in the slow
    # validation (below 1 %)
    assert np.all(np.abs(chk.rms - lin.rms) <= 4 * chk.ci95 + 0.01 * lin.rms)
    J_lin = fitness(lin.rms, baseline_rms(V, Road.iso("C"), 20.0))[0]
    assert abs(chk.J - J_lin) <= 4 * chk.J_ci95 + 0.01
    comfort = simulate_check(Scenario(Road.iso("C"), 20.0, vehicle=V), Suspension(S3B.name),
                             fluid, duration=20.0, objective={"comfort_av": 1.0})
    assert comfort.J is None  # the simulator has no weighted outputs


def test_validation_cases_cover_the_issue():
    where = {(c.family, c.where) for c in VALIDATION_CASES}
    assert len(VALIDATION_CASES) >= 24 and len(where) == len(VALIDATION_CASES)
    assert {c.where for c in VALIDATION_CASES} == {"A10", "A20", "C10", "C20"}
    fam = {c.family for c in VALIDATION_CASES}
    assert {"parallel, c1", "parallel, f0", "parallel, mixed"} <= fam
    assert any(c.family.startswith("loose S3b") for c in VALIDATION_CASES)
    assert all(c.fluid.c1 > 0 and c.fluid.f0 > 0 for c in VALIDATION_CASES
               if c.family.endswith("mixed"))
    assert all(c.fluid.f0 >= 30 for c in STRESS_CASES)


#: Fast representative subset: one case per kind of nonlinearity, on a smooth and a rough
#: road, 200 s.
FAST = [c for c in VALIDATION_CASES
        if (c.family, c.where) in {("parallel, c1", "C20"), ("parallel, f0", "A10"),
                                   ("loose S3b, mixed", "A10"), ("S3b (Table 3), c1", "C20")}]


@pytest.mark.slow
def test_validate_subset():
    rows = validate(FAST, duration=200.0)
    assert [r.case for r in rows] == FAST
    for r in rows:
        j = list(r.case.outputs)
        # the plain comparison, at 2 x the 95 % interval plus 2 % (the slow run's closure
        # errors are below 1 % in this band); the paired closure error at 2 % + 2 ci
        assert np.all(np.abs(r.error[j]) <= 2 * r.sim_ci[j] / r.sim[j] + 0.02), r.case.label
        assert np.all(np.abs(r.closure[j]) <= 2 * r.closure_ci[j] + 0.02), r.case.label
        assert 0.08 < r.ideal_gap < 0.45, r.case.label  # the nonlinearity matters
        assert not any(r.linearised.friction_dominated)


@pytest.mark.slow  # a device design and a simulation, 1 s; test-slow (CI) runs it
def test_design_result_renders_itself_and_checks_by_simulation():
    """design_inerter(suspension or layout, scenario): one design's floats, the text and JSON
    of design-inerter, the simulated check on the first case with ``duration``."""
    d = design_inerter("S1", Scenario(road="B", speed=15.0), options=PSOOptions(4, 2),
                       grades=("VG46",), progress=False, duration=5.0, seed=3)
    out = d.to_dict()
    assert isinstance(d.J, float) and out["J"] == d.J and out["front"] == d.front.as_dict()
    assert out["simulated"]["duration"] == 5.0 and out["simulated"]["seeds"] == [3]
    assert out["inputs"]["road"]["grade"] == "B" and out["inputs"]["speed"] == 15.0
    text = str(d)
    assert text.startswith("layout S1  network k | (b - c); road B at 15 m/s")
    assert "simulated check: 5 s after the burn-in" in text
    assert repr(d).startswith("<DeviceDesign>") and repr(d).count("\n") < 20


def test_design_without_friction_regularisation_renders():
    """``veps=None`` (the exact friction law) is accepted: no device is flagged stuck
    (:func:`nonlinear.linearise.linearise` flags within ``STUCK_RANGE * veps`` only), and the
    rows, text and JSON render (``STUCK_RANGE * None`` raised a TypeError)."""
    d = design_inerter("S1", Scenario(road="A", speed=10.0), options=PSOOptions(4, 2),
                       grades=("VG46",), progress=False, veps=None)
    assert d.problem.model.veps is None
    assert [r["stuck"] for r in d.device_rows()] == [False, False]
    assert d.to_dict()["devices"] and str(d).startswith("layout S1")
