import numpy as np
import pytest
import sympy as sp

from lti.network import Network, Strut
from lti.presets import LAYOUTS, layout


@pytest.mark.parametrize("expr, names", [
    ("k | c", ("k", "c")),
    ("k | (b - c)", ("k", "b", "c")),
    ("k1 | c | (b - k2)", ("k1", "c", "b", "k2")),
    ("k1 | (b - k2 - c)", ("k1", "b", "k2", "c")),
    ("k1 | (b - (k2 | c))", ("k1", "b", "k2", "c")),
    ("((k))", ("k",)),
])
def test_parse(expr, names):
    assert Network(expr).names == names


def test_flattening_and_normal_form():
    assert Network("(k1 - k2) - k3").expression == "k1 - k2 - k3"
    assert Network("k|(b-c)").expression == "k | (b - c)"


@pytest.mark.parametrize("expr, message", [
    ("k | x1", r"unknown element 'x1' at position 4 .*k \(spring\), c \(damper\) or b"),
    ("k | (b - c", r"'\(' at position 4 .* is never closed"),
    ("k | c)", r"'\)' at position 5 .* has no matching '\('"),
    ("k | b - c", r"mixing series '-' and parallel '\|' at position 6 .* add parentheses"),
    ("k + c", r"unexpected character '\+' at position 2"),
    ("k |", r"expected an element name or '\(' at position 3 .* found the end"),
    ("| k", r"expected an element name or '\(' at position 0 .* found '\|'"),
    ("", r"network expression is empty"),
    ("k | k", r"element name 'k' is used twice .*positions 0 and 4"),
])
def test_parse_errors_point_at_position(expr, message):
    with pytest.raises(ValueError, match=message):
        Network(expr)


def test_non_string_expression():
    with pytest.raises(TypeError, match="must be a string"):
        Network(3)


def test_value_errors():
    net = Network("k | (b - c)")
    with pytest.raises(ValueError, match=r"parameter 'c' of network 'k \| \(b - c\)' has no value"):
        Strut(net, dict(k=1e4, b=100))
    with pytest.raises(ValueError, match=r"value given for 'k2' .* has no element of that name"):
        Strut(net, dict(k=1e4, b=100, c=1e3, k2=5))
    with pytest.raises(ValueError, match=r"b \(front\) must be a positive finite number, got -1"):
        Strut(net, dict(k=1e4, b=-1, c=1e3), "front")
    with pytest.raises(ValueError, match="params must have 3 columns"):
        net.admittance_poly(np.ones((2, 2)))


def test_symbolic_admittance_known_forms():
    s = sp.Symbol("s")
    k, c, b = (sp.Symbol(n, positive=True) for n in "kcb")
    assert sp.simplify(Network("k | c").admittance(s) - (k / s + c)) == 0
    # S1: spring plus inerter-damper series, written out by hand
    s1 = k / s + b * s * c / (b * s + c)
    assert sp.simplify(Network("k | (b - c)").admittance(s) - s1) == 0


@pytest.mark.parametrize("expr", ["k | c", "k | (b - c)", "k1 | c | (b - k2)", "k1 | (b - k2 - c)",
                                  "k1 | (b - (k2 | c))", "b | k | c", "k1 - (k2 | c) - b",
                                  "(b1 - c1) | (k1 - c2) | (b2 | k2)", "k1 - k2"])
def test_numeric_admittance_matches_sympy_and_realisation(expr):
    """Numeric polynomial Y and its split beta s + d + k0/s + C(sI-A)^-1 B equal sympy's Y.

    The symbolic Y shares the tree walk (fold) with the numeric one, so this checks the
    polynomial arithmetic and the split over many networks; the independent reference is
    the hand-written Y of the presets in test_numeric_admittance_matches_hand_written_y.
    """
    net = Network(expr)
    rng = np.random.default_rng(7)
    p = rng.uniform(0.5, 3.0, size=(3, len(net.names))) * 1e3
    s = sp.Symbol("s")
    f = sp.lambdify([s, *[sp.Symbol(n, positive=True) for n in net.names]], net.admittance(s))
    num, den = net.admittance_poly(p)
    r = net.realize(p)
    for w in (0.3, 2.0, 17.0):
        sv = 1j * w
        for i in range(3):
            ref = complex(f(sv, *p[i]))
            poly = np.polyval(num[i][::-1], sv) / np.polyval(den[i][::-1], sv)
            assert poly == pytest.approx(ref, rel=1e-10)
            rem = 0.0
            if r.order:
                rem = r.C[i] @ np.linalg.solve(sv * np.eye(r.order) - r.A[i], r.B)
            split = r.beta[i] * sv + r.d[i] + r.k0[i] / sv + rem
            assert split == pytest.approx(ref, rel=1e-9)


# Admittances Y(s) (force over port velocity) written out by hand from the series and
# parallel rules (parallel: Y adds; series: 1/Y adds), with Y_k = k/s, Y_c = c, Y_b = b s.
HAND_ADMITTANCE = {
    # S2: k1 | c | (b - k2); the branch b - k2 is 1/(1/(b s) + s/k2) = b k2 s/(b s^2 + k2)
    "k1 | c | (b - k2)": lambda s, k1, c, b, k2: k1 / s + c + b * k2 * s / (b * s**2 + k2),
    # S3: k1 | (b - k2 - c), all three in series
    "k1 | (b - k2 - c)": lambda s, k1, b, k2, c: k1 / s + 1 / (1 / (b * s) + s / k2 + 1 / c),
    # S3b: k1 | (b - (k2 | c)), the inerter in series with the pair k2 | c
    "k1 | (b - (k2 | c))": lambda s, k1, b, k2, c: k1 / s + 1 / (1 / (b * s) + 1 / (k2 / s + c)),
    # an inerter directly across the strut (improper)
    "b | k | c": lambda s, b, k, c: b * s + c + k / s,
}


@pytest.mark.parametrize("expr", list(HAND_ADMITTANCE))
def test_numeric_admittance_matches_hand_written_y(expr):
    """admittance_poly and the split beta s + d + k0/s + C(sI-A)^-1 B against Y(s) by hand."""
    net = Network(expr)
    rng = np.random.default_rng(3)
    p = rng.uniform(0.5, 3.0, size=(4, len(net.names))) * np.array(
        [{"k": 1e4, "c": 1e3, "b": 3e2}[n[0]] for n in net.names])
    num, den = net.admittance_poly(p)
    r = net.realize(p)
    # a few complex frequencies, on and off the imaginary axis
    for sv in (0.4 + 3.0j, -1.5 + 0.7j, 25j, 2.0 - 60.0j):
        for i in range(p.shape[0]):
            ref = HAND_ADMITTANCE[expr](sv, *p[i])
            poly = np.polyval(num[i][::-1], sv) / np.polyval(den[i][::-1], sv)
            assert poly == pytest.approx(ref, rel=1e-11)
            rem = 0.0
            if r.order:
                rem = r.C[i] @ np.linalg.solve(sv * np.eye(r.order) - r.A[i], r.B)
            split = r.beta[i] * sv + r.d[i] + r.k0[i] / sv + rem
            assert split == pytest.approx(ref, rel=1e-10)
    # the split's port terms by hand: a spring path across the port gives k0 = k1 (or k),
    # a damper across it d = c, an inerter across it beta = b
    if expr == "b | k | c":
        np.testing.assert_allclose(np.c_[r.beta, r.k0, r.d], p, rtol=1e-12)  # b, k, c
    else:
        np.testing.assert_allclose(r.k0, p[:, 0], rtol=1e-12)
        assert np.all(r.beta == 0)


def test_improper_admittance_has_port_inertance():
    r = Network("b | k | c").realize([100.0, 1e4, 1e3])
    assert r.beta[0] == pytest.approx(100.0)
    assert r.order == 0


def test_presets_table_3():
    # Table 3 of the paper, with b_2r = "800 g" read as 800 kg (NOTES point 5)
    assert LAYOUTS["S2"].rear.as_dict()["b"] == 800.0
    assert LAYOUTS["S0"].front.as_dict() == {"k": 17000.0, "c": 2500.0}
    assert LAYOUTS["S3"].network.expression == "k1 | (b - k2 - c)"
    assert LAYOUTS["S3b"].network.expression == "k1 | (b - (k2 | c))"
    assert LAYOUTS["S3"].front.as_dict() == LAYOUTS["S3b"].front.as_dict()
    with pytest.raises(ValueError, match="unknown layout 'S9'"):
        layout("S9")


def test_strut_replace():
    orig = LAYOUTS["S1"].front
    before = orig.as_dict()
    s = orig.replace(b=300.0)
    # the changed value, the others kept (Table 3 S1 front: k = 10000, c = 1759), the order
    # of the network's names kept, and the original untouched
    assert s.as_dict() == {"k": 10000.0, "b": 300.0, "c": 1759.0}
    assert s.network == orig.network and s.vector.tolist() == [10000.0, 300.0, 1759.0]
    assert orig.as_dict() == before == {"k": 10000.0, "b": 800.0, "c": 1759.0}
    with pytest.raises(ValueError, match="has no element of that name"):
        orig.replace(k2=5.0)


def test_positions_are_not_identity():
    assert Network("k|c") == Network("k | c")
    assert Network("k|c").tree == Network("  k |   c ").tree
    assert hash(Network("k|c").tree) == hash(Network("k | c").tree)


def test_netlist_places_series_nodes():
    fresh = iter(range(10, 20))
    nl = Network("k1 | (b - (k2 | c))").netlist(0, 1, lambda: next(fresh))
    got = sorted((e.name, i, j) for e, i, j in nl)
    # b from the top to the one internal node 10, then k2 and c from 10 to the bottom
    assert got == [("b", 0, 10), ("c", 10, 1), ("k1", 0, 1), ("k2", 10, 1)]
    fresh = iter(range(10, 20))
    nl = Network("b - k - c").netlist(0, 1, lambda: next(fresh))
    assert [(e.name, i, j) for e, i, j in nl] == [("b", 0, 10), ("k", 10, 11), ("c", 11, 1)]


def test_deep_nesting_is_refused_with_the_limit():
    from lti.network import MAX_DEPTH

    Network("(" * MAX_DEPTH + "k" + ")" * MAX_DEPTH)
    with pytest.raises(ValueError, match=f"nested deeper than {MAX_DEPTH} levels"):
        Network("(" * 2000 + "k | c" + ")" * 2000)


def test_missing_operator_is_named():
    with pytest.raises(ValueError, match="missing operator before position 2"):
        Network("k c")


# -- static stiffness k0 = lim_{s->0} s Y(s) ------------------------------------------------


def _limit_k0(net: Network):
    """Reference k0: s Y(s) from the symbolic admittance, cancelled, at s = 0."""
    s = sp.Symbol("s")
    k0 = sp.cancel(sp.cancel(s * net.admittance(s)).subs(s, 0))
    assert k0.is_finite is not False and not k0.has(sp.zoo, sp.nan), (net, k0)
    return k0


def _random_trees(rng, sizes):
    """Random networks of each size: with a static path (conftest's ``k0 | c0 | T``) and
    the bare random tree T (any kinds: series springs, k0 = 0, ...)."""
    from tests.conftest import random_network

    for n in sizes:
        yield random_network(rng, n)
        bare = random_network(rng, n + 2).removeprefix("k0 | c0 | ")
        yield bare


FIXED_K0 = ["k1 - k2", "(k1 - k2) | (k3 - c)", "k1 - (k2 | b)", "c1 | (k1 - (k2 | c2 | b))",
            "k - c", "b | c", "k1 | k2", "(k1 | b) - (k2 | c) - k3", "k1 | (b - (k2 | c))"]


def _check_static(net: Network, values: dict) -> None:
    ref = _limit_k0(net)
    syms = {sp.Symbol(n, positive=True): v for n, v in values.items()}
    want = float(ref.subs(syms))
    assert net.static_stiffness(values) == pytest.approx(want, rel=1e-12, abs=0.0)
    assert net.has_static_stiffness is (ref != 0)
    assert sp.cancel(net.static_stiffness_symbolic() - ref) == 0
    path = net.static_path()
    if path is None:  # k0 is 0 or combines several springs: not one element's symbol
        assert not isinstance(ref, sp.Symbol), (net, ref)
    else:
        assert path[0] == "k" and ref == sp.Symbol(path, positive=True), (net, ref, path)


@pytest.mark.parametrize("expr", FIXED_K0 + [lay.network.expression for lay in LAYOUTS.values()])
def test_static_stiffness_against_the_symbolic_limit_fixed(expr):
    net = Network(expr)
    _check_static(net, {n: 1e3 * (i + 1.5) for i, n in enumerate(net.names)})


def _check_random(seed: int, sizes: list) -> dict:
    from tests.conftest import random_values

    rng = np.random.default_rng(seed)
    seen = {"zero": 0, "path": 0, "combined": 0}
    for expr in _random_trees(rng, sizes):
        net = Network(expr)
        _check_static(net, random_values(rng, net.names))
        k0 = net.static_stiffness_symbolic()
        seen["zero" if k0 == 0 else "path" if net.static_path() else "combined"] += 1
    return seen


@pytest.mark.slow  # 2 s of sympy limits; test-slow (CI) runs it
def test_static_stiffness_against_the_symbolic_limit_random():
    """k0, has_static_stiffness, the symbolic k0 and static_path, 2-8 elements (9-12:
    the slow test below)."""
    seen = _check_random(11, [2, 3, 4, 5, 6, 7, 8])
    assert min(seen.values()) >= 2, seen  # every case was exercised


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_static_stiffness_against_the_symbolic_limit_large(seed):
    """As above, 9-12 elements (sympy's admittance of 12 elements takes seconds)."""
    _check_random(seed, [9, 10, 11, 12])


def test_static_path_of_the_presets_and_the_brief():
    assert [lay.network.static_path() for lay in LAYOUTS.values()] == ["k", "k", "k1", "k1", "k1"]
    assert Network("k1 | (b - (k2 | c))").static_path() == "k1"
    assert Network("c1 | (k1 - (k2 | c2 | b))").static_path() is None
    assert Network("k - c").static_path() is None


def test_static_stiffness_batched():
    net = Network("c1 | (k1 - (k2 | c2 | b))")
    p = np.array([[1e3, 2e4, 3e4, 5e2, 80.0], [7e2, 1e4, 1e4, 1e3, 300.0]])
    # k1 k2/(k1 + k2): 2e4*3e4/5e4 = 1.2e4 and 1e4*1e4/2e4 = 5e3 N/m
    np.testing.assert_allclose(net.static_stiffness(p), [1.2e4, 5e3], rtol=1e-15)
    assert net.static_stiffness(p[0]) == pytest.approx(1.2e4, rel=1e-15)
    assert isinstance(net.static_stiffness(p[0]), float)
    assert Network("k - c").static_stiffness(np.ones((3, 2))).tolist() == [0.0, 0.0, 0.0]
    assert net.static_stiffness(np.zeros((0, 5))).shape == (0,)


@pytest.mark.parametrize("values, error, message", [
    ({"k": 1e4}, ValueError, r"parameter 'c' of network 'k \| c' has no value"),
    ({"k": float("nan"), "c": 1.0}, ValueError, "k must be a positive finite number, got nan"),
    ({"k": -1.0, "c": 1.0}, ValueError, "k must be a positive finite number, got -1.0"),
    ({"k": "1e4", "c": 1.0}, TypeError, "k must be a positive finite number"),
    ([[1e4, 1e3, 5.0]], ValueError, r"values must have shape \(N, 2\) .* got \(1, 3\)"),
    ([[1e4, np.inf]], ValueError, "values must hold positive finite values .* inf for 'c'"),
    ([[1e4, 0.0]], ValueError, "values must hold positive finite values .* 0.0 for 'c'"),
    ("1e4", TypeError, "values must be an array of element values, got str"),
    (None, TypeError, "values must be an array of real numbers"),
    ([[1e4, 1e3], [1e4]], TypeError, "values must be a rectangular array"),
    (np.ones((2, 2, 2)), ValueError, r"values must have shape \(N, 2\)"),
    (np.array([True, False]), TypeError, "values must be an array of real numbers, got dtype"),
])
def test_static_stiffness_refusals(values, error, message):
    with pytest.raises(error, match=message):
        Network("k | c").static_stiffness(values)


def test_short_reprs_that_rebuild_the_object():
    # issue 24: repr(Strut) was ~230-320 characters of parse tree
    from lti import LAYOUTS, Network, Strut
    s = LAYOUTS["S3b"].front
    assert repr(s) == ("Strut('k1 | (b - (k2 | c))', "
                       "{'k1': 10000.0, 'b': 343.0, 'k2': 12469.0, 'c': 1737.0})")
    assert eval(repr(s), {"Strut": Strut}) == s
    assert repr(s.network) == "Network('k1 | (b - (k2 | c))')"
    assert eval(repr(s.network), {"Network": Network}) == s.network
    odd = Strut("k | c", {"k": 1 / 3, "c": 1234.5678901234567})
    assert eval(repr(odd), {"Strut": Strut}) == odd
