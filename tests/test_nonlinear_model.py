"""The node-level model against the LTI core, which is built a different way (port admittance)."""

import numpy as np
import pytest

from lti.model import build_model
from lti.network import Network, Strut
from lti.presets import LAYOUTS
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.fluid_inerter import FluidParams
from nonlinear.model import build_fluid_model


def _frf(A, E, C, D, w):
    return C @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, E) + D


def _par(expr, extra):
    """Rewrite each inerter bX of an expression as (bX | cpX): a parallel damper."""
    net = Network(expr)
    out = net.expression
    for n in net.inerters:
        out = out.replace(n, f"({n} | cp{n})")
    return Network(out), extra


@pytest.mark.parametrize("name", ["S0", "S1", "S2", "S3", "S3b"])
@pytest.mark.parametrize("c2", [0.0, 4.653e5])
def test_node_model_matches_port_model(name, c2):
    v = HalfCar()
    lay = LAYOUTS[name]
    nm = build_fluid_model(v, Suspension.of(lay.front, lay.rear), FluidParams(c2=c2))
    if c2 and lay.network.inerters:
        net, _ = _par(lay.network.expression, c2)
        f = Strut(net, {**lay.front.as_dict(), **{f"cp{n}": c2 for n in lay.network.inerters}})
        r = Strut(net, {**lay.rear.as_dict(), **{f"cp{n}": c2 for n in lay.network.inerters}})
    else:
        f, r = lay.front, lay.rear
    m = build_model(v, f.network, f.vector, r.network, r.vector)
    for w in (0.3, 3.0, 12.0, 80.0, 600.0):
        H1 = _frf(nm.A, nm.E, nm.C, nm.D, w)
        H2 = _frf(m.A[0], m.E[0], m.C[0], m.D[0], w)
        np.testing.assert_allclose(H1, H2, rtol=1e-8, atol=1e-10 * np.abs(H2).max())


def test_massless_nodes_are_reduced():
    # every branch of the reduction: a node with inertia (b), a massless node between a spring
    # and a damper (first order) and one between two springs (static condensation)
    v = HalfCar()
    s = Strut("k | (b - k1 - c) | (k2 - k3)", dict(k=1e4, b=300, k1=8e3, c=1500, k2=5e3, k3=7e3))
    nm = build_fluid_model(v, Suspension.of(s, s))
    m = build_model(v, s.network, s.vector, s.network, s.vector)
    for w in (1.0, 20.0):
        np.testing.assert_allclose(_frf(nm.A, nm.E, nm.C, nm.D, w),
                                   _frf(m.A[0], m.E[0], m.C[0], m.D[0], w), rtol=1e-8)


def test_inerter_ports():
    v = HalfCar()
    lay = LAYOUTS["S1"]
    nm = build_fluid_model(v, Suspension.of(lay.front, lay.rear))
    assert [i[:2] for i in nm.inerters] == [("front", "b"), ("rear", "b")]
    # a force pair F across an inerter is equivalent to adding that inerter's damping:
    # A + c Bf Cv for a port damper c equals the model with c2 = c stamped in parallel
    c = 2500.0
    lin = build_fluid_model(v, Suspension.of(lay.front, lay.rear), FluidParams(c2=c))
    np.testing.assert_allclose(nm.A + c * nm.Bf @ nm.Cv, lin.A, rtol=1e-9, atol=1e-9)


def test_fluid_mapping_per_inerter():
    v = HalfCar()
    lay = LAYOUTS["S2"]
    nm = build_fluid_model(v, Suspension.of(lay.front, lay.rear), {("rear",
                                                                    "b"): FluidParams(c1=5.0)})
    assert nm.fluid[0] == FluidParams() and nm.fluid[1].c1 == 5.0


def test_inerter_velocity_ratio_against_the_branch_transfer_function():
    """S1's branch b - c: the inerter's velocity is c/(b s + c) of the strut's (series)."""
    import math

    from conftest import dynamic_stiffness_response, frequency_rms

    from lti.road import Road
    from nonlinear.model import inerter_velocity_ratio

    v, lay, road, u = HalfCar(), LAYOUTS["S1"], Road.iso("A"), 10.0
    ratio = inerter_velocity_ratio(v, Suspension.of(lay.front, lay.rear), FluidParams(), road, u)
    tau = v.wheelbase / u
    for k, strut in enumerate((lay.front, lay.rear)):
        b, c = strut.as_dict()["b"], strut.as_dict()["c"]

        def strut_velocity(w, k=k):
            return 1j * w[:, None, None] * dynamic_stiffness_response(
                v, lay.front, lay.rear, w)[:, 2 + k : 3 + k, :]

        def inerter_velocity(w, k=k, b=b, c=c):
            return strut_velocity(w) * (c / (1j * w * b + c))[:, None, None]

        ref = frequency_rms(inerter_velocity, road, u, tau) / frequency_rms(
            strut_velocity, road, u, tau)
        assert ratio[k] == pytest.approx(ref[0], rel=1e-6)
        assert 0 < ratio[k] < 1 and math.isfinite(ratio[k])


def test_locked_inerter_has_a_tiny_velocity_ratio():
    """With Table 4's c2 (~2-5e5 N s/m) in parallel, S1's inerter is practically locked."""
    from lti.road import Road
    from nonlinear.fluid_inerter import fluid_for
    from nonlinear.model import inerter_velocity_ratio

    lay = LAYOUTS["S1"]
    r = inerter_velocity_ratio(HalfCar(), Suspension.of(lay.front, lay.rear),
                               fluid_for(Suspension.of(lay.front, lay.rear), "table4"),
                                   Road.iso("A"), 10.0)
    # S1's damper in series, Table 3: c_1f = 1759, c_1r = 1325 N s/m.  Table 4's c2 in
    # parallel with the inerter, nearest row: front b = 800 -> c2 = 4.653e5, rear b = 455
    # -> the b = 471 row, c2 = 2.734e5 N s/m.  The branch (b | c2) - c divides the strut
    # velocity: v_b/v = c/(b s + c2 + c), so |v_b/v| <= c/(c + c2) at every frequency,
    # with equality as w b << c2 (w b ~ 2 pi 1.5 Hz * 800 kg = 7.5e3 << 4.7e5)
    bound = np.array([1759 / (1759 + 4.653e5), 1325 / (1325 + 2.734e5)])  # 0.0038, 0.0048
    assert np.all(r <= bound)
    assert np.all(r > 0.98 * bound)  # practically locked (0.993 and 0.994 of the bound)
