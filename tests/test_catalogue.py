"""Tests of lti.catalogue: enumeration of series-parallel strut networks and its pruning.

Reference values and where they come from:

* OEIS A000084 (series-parallel networks with n unlabelled edges): 1, 2, 4, 10, 24, 66,
  180 for n = 1..7, https://oeis.org/A000084.
* OEIS A006351 (series-parallel networks with n labelled edges): 1, 2, 8, 52, 472 for
  n = 1..5, https://oeis.org/A006351; it checks the brute-force counter below.
* Counts of mixed multisets: the brute-force counter below (subset dynamic programming over
  labelled elements, exact rational evaluation of Y), which shares no code with the module.
* Pruning examples: worked by hand in the comments.
* Per-step counts of the default catalogue: this implementation (regression values); the
  first one is also the Euler-transform count of :func:`estimate_count`.
"""

from __future__ import annotations

import itertools
import random
import time
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from guards import capped

from lti import catalogue
from lti.app.cli import parser as cli
from lti.budget import BudgetExceeded
from lti.catalogue import (
    ESTIMATE_LIMIT,
    STEPS,
    canonical_forms,
    canonical_key,
    dissipates,
    enumerate_networks,
    estimate_count,
    has_static_stiffness,
    quarter_car_stable,
    same_admittance,
    same_kind_pair,
)
from lti.network import Network

A000084 = [1, 2, 4, 10, 24, 66, 180]  # OEIS A000084, n = 1..7
A006351 = [1, 2, 8, 52, 472]  # OEIS A006351, n = 1..5
PAPER_LAYOUTS = ["k | (b - c)", "k1 | c | (b - k2)", "k1 | (b - k2 - c)", "k1 | (b - (k2 | c))"]


@pytest.fixture(scope="module")
def default():
    return enumerate_networks()


# ---------------------------------------------------------------------------------------
# an independent counter: labelled networks by subset DP, exact rational fingerprints


def brute_force_count(springs: int, dampers: int, inerters: int, *, rename: bool = True,
                      seed: int = 1) -> int:
    """Distinct admittances, up to renaming elements of one kind, of all binary
    series/parallel trees over the labelled elements.

    Each function is fingerprinted by its exact value (Fractions) at random rational points
    ``(s, values)``; the points come in blocks, one per same-kind permutation of the values,
    so renaming a network permutes the blocks and the sorted blocks are a renaming-invariant
    key.  ``rename=False`` counts labelled networks instead.
    """
    labels = ([("k", i) for i in range(springs)] + [("c", i) for i in range(dampers)]
              + [("b", i) for i in range(inerters)])
    n = len(labels)
    rnd = random.Random(seed)
    base = [(Fraction(rnd.randint(1, 10**9), rnd.randint(1, 10**6)),
             [Fraction(rnd.randint(1, 10**9), rnd.randint(1, 10**6)) for _ in labels])
            for _ in range(2)]
    groups = [[i for i, lab in enumerate(labels) if lab[0] == kind] for kind in "kcb"]
    perms = []
    for pick in itertools.product(*(itertools.permutations(g) for g in groups)):
        perm = list(range(n))
        for g, p in zip(groups, pick):
            for src, dst in zip(g, p):
                perm[src] = dst
        perms.append(perm)
    if not rename:
        perms = perms[:1]
    points = [(s, [vals[perm[i]] for i in range(n)]) for perm in perms for s, vals in base]

    def leaf(i):
        kind = labels[i][0]
        return tuple(v[i] / s if kind == "k" else v[i] if kind == "c" else v[i] * s
                     for s, v in points)

    table = {1 << i: {leaf(i)} for i in range(n)}
    for mask in sorted(range(1, 1 << n), key=lambda m: bin(m).count("1")):
        if mask in table:
            continue
        out = set()
        low = mask & -mask
        sub = (mask - 1) & mask
        while sub:
            if sub & low:  # each unordered split once
                for fa in table[sub]:
                    for fb in table[mask ^ sub]:
                        out.add(tuple(a + b for a, b in zip(fa, fb)))
                        out.add(tuple(a * b / (a + b) for a, b in zip(fa, fb)))
            sub = (sub - 1) & mask
        table[mask] = out
    block = len(base)
    keys = {tuple(sorted(f[j:j + block] for j in range(0, len(f), block)))
            for f in table[(1 << n) - 1]}
    return len(keys)


def test_brute_force_counter_against_oeis():
    # without renaming, n springs are n labelled edges: A006351; with renaming: A000084
    assert [brute_force_count(n, 0, 0, rename=False) for n in range(1, 6)] == A006351
    assert [brute_force_count(n, 0, 0) for n in range(1, 5)] == A000084[:4]
    assert brute_force_count(1, 1, 1) == A006351[2]  # three kinds: nothing to rename


# ---------------------------------------------------------------------------------------
# raw generation


@pytest.mark.parametrize("kind", [(1, 0, 0), (0, 1, 0), (0, 0, 1)])
def test_one_kind_counts_are_A000084(kind):
    counts = [len(canonical_forms(*(n * x for x in kind))) for n in range(1, 8)]
    assert counts == A000084


@pytest.mark.parametrize("m", [(1, 1, 0), (1, 1, 1), (2, 1, 0), (2, 1, 1), (2, 2, 0),
                               (1, 1, 2), (3, 1, 0), (2, 2, 1), (3, 1, 1)])
def test_mixed_counts_match_brute_force(m):
    assert len(canonical_forms(*m)) == brute_force_count(*m)


def test_three_distinct_kinds_by_sympy_admittance():
    # the eight structures of k, c, b once each (A006351(3) = 8) have distinct admittances
    forms = canonical_forms(1, 1, 1)
    assert len(forms) == 8
    assert len({sp.srepr(Network(f).admittance()) for f in forms}) == 8


@pytest.mark.parametrize("request_", [(2, 2, 2, 5), (1, 1, 1, 3), (2, 2, 2, 6), (3, 1, 2, 4),
                                      (0, 2, 0, 3), (4, 0, 0, 4)])
def test_estimate_is_the_generated_count(request_):
    # the estimate (Euler transform) and the generator are independent computations
    assert estimate_count(*request_) == enumerate_networks(*request_).counts["generated"]


def test_estimate_sums_A000084():
    assert estimate_count(6, 0, 0, 6) == sum(A000084[:6])
    assert estimate_count(7, 7, 7, 1) == 3


def scrambled(expression: str, rng: random.Random) -> str:
    """The same network written differently: children shuffled, some regrouped with
    parentheses (associativity), and elements of one kind renamed."""
    names = Network(expression).names
    new = {}
    for kind in "kcb":
        old = [n for n in names if n[0] == kind]
        fresh = [f"{kind}{i}" for i in rng.sample(range(10, 99), len(old))]
        new.update(zip(old, fresh))

    def write(node):
        if isinstance(node, str):
            return new[node]
        op, kids = node
        parts = [write(k) if isinstance(k, str) else f"({write(k)})" for k in kids]
        rng.shuffle(parts)
        if len(parts) > 2 and rng.random() < 0.5:
            parts = [f"({f' {op} '.join(parts[:2])})", *parts[2:]]
        return f" {op} ".join(parts)

    return write(catalogue._parse(expression))


def test_forms_are_canonical_and_unique():
    rng = random.Random(5)
    forms = canonical_forms(2, 2, 1)
    keys = [canonical_key(f) for f in forms]
    assert len(set(keys)) == len(forms)
    for f, key in zip(forms, keys):
        assert Network(f).expression == f  # printed as the parser normalises it
        for _ in range(3):
            assert canonical_key(scrambled(f, rng)) == key


def test_canonical_key_ignores_order_grouping_and_names():
    assert canonical_key("(b - k2) | c | k1") == canonical_key("k9 | (k3 - b) | c") \
        == "k | c | (b - k)"
    assert canonical_key("(k1 - c) - b") == canonical_key("b - (c - k1)") == "b - k - c"
    assert canonical_key("k1 | (b - k2 - c)") != canonical_key("k1 | (b - (k2 | c))")


def test_names():
    assert canonical_forms(1, 1, 0) == ("k - c", "k | c")
    assert "k1 | c | (b - k2)" in canonical_forms(2, 1, 1)
    assert "b1 - b2" in canonical_forms(0, 0, 2)


# ---------------------------------------------------------------------------------------
# pruning steps on hand-checked examples


@pytest.mark.parametrize("expr, pair", [
    ("k1 | k2", ("k1", "k2")),  # one spring of k1 + k2
    ("k1 - k2", ("k1", "k2")),  # one spring of k1 k2 / (k1 + k2)
    ("c1 - c2", ("c1", "c2")),
    ("b1 | b2", ("b1", "b2")),
    ("k1 | c | (b - k2) | k3", ("k1", "k3")),
    ("k1 | (b - c1 - c2)", ("c1", "c2")),
    ("k1 | (b - k2)", None),
    ("(k1 - c) | k2", None),  # k1 is not bare in the parallel group
    ("(k1 | c1) - (k2 | c2)", None),
])
def test_same_kind_pair(expr, pair):
    assert same_kind_pair(expr) == pair


@pytest.mark.parametrize("expr, expected", [
    ("k | c", True),  # Y = k/s + c
    ("k - c", False),  # Y = k c/(c s + k): finite at s = 0, the strut creeps
    ("k", True),
    ("c", False),
    ("b", False),  # Y = b s -> 0
    ("k | b", True),
    ("k - b", False),  # Y = k b s/(b s^2 + k) -> 0
    ("c | b", False),
    ("k1 - (k2 | c)", True),  # Y -> k1 k2/((k1 + k2) s)
    ("(k1 - c) | (k2 - b)", False),
    *[(e, True) for e in PAPER_LAYOUTS],
])
def test_static_stiffness(expr, expected):
    assert has_static_stiffness(expr) is expected


def test_dissipation():
    assert not dissipates("k | b")
    assert not dissipates("k1 | (b - k2)")
    assert dissipates("k | c")
    assert all(dissipates(e) for e in PAPER_LAYOUTS)


@pytest.mark.parametrize("expr, expected", [
    ("k | c", True),
    ("k | c | b", True),  # an inerter across the strut only couples the masses
    *[(e, True) for e in PAPER_LAYOUTS],
    ("k | b", False),  # no damper: two undamped modes
    ("k1 | (b - k2)", False),
    ("k", False),
    ("k - c", False),  # no static stiffness: a pole at s = 0 (the body sinks)
])
def test_quarter_car_stable(expr, expected):
    assert quarter_car_stable(expr) is expected


def test_routh_hurwitz_against_numpy_roots():
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(2000):
        degree = int(rng.integers(1, 9))
        a = [int(x) for x in rng.integers(-2, 9, size=degree + 1)]
        a[-1] = int(rng.integers(1, 6))
        roots = np.roots(a[::-1])
        if np.any(np.abs(roots.real) < 1e-6):
            continue  # numpy cannot decide these
        assert catalogue._routh_hurwitz(a) is bool(np.all(roots.real < 0)), a
        checked += 1
    assert checked > 1500
    assert catalogue._routh_hurwitz([1, 0, 1]) is False  # s^2 + 1: marginal
    assert catalogue._routh_hurwitz([2, 3, 1]) is True  # (s + 1)(s + 2)


def test_quarter_car_polynomial_by_sympy():
    # the textbook determinant of [[m_s s^2 + Z, -Z], [-Z, m_u s^2 + Z + k_t]], Z = s Y
    s = sp.Symbol("s")
    ms, mu, kt = (catalogue.QUARTER_CAR[k] for k in ("body_mass", "wheel_mass",
                                                      "tire_stiffness"))
    top = 50  # integer units: k = 1000 K, c = 100 C, b = 10 B
    K, C, B = 23, 7, 31
    k, c, b = (sp.Rational(full * x, top) for full, x in ((50_000, K), (5_000, C), (500, B)))
    Z = s * (k / s + c + b * s)
    det = sp.expand((ms * s**2 + Z) * (mu * s**2 + Z + kt) - Z**2)
    net = Network("k | c | b")
    num, den = catalogue._exact_poly(net, np.array([[K, C, B]]))
    p = catalogue._characteristic(num[0], den[0], top)
    hat = sp.expand(sum(x * (s / 10) ** i for i, x in enumerate(p)))  # s = 10 s_hat
    assert sp.expand(hat - top * det) == 0


def test_hidden_mode_fails_only_when_tuned():
    # two series inerter-spring branches tuned to one frequency (k2/b1 = k3/b2) have a
    # force circulating between them at zero port velocity: an undamped hidden mode
    net = Network("k1 | c | (b1 - k2) | (b2 - k3)")
    top = 20
    tuned = {"k1": 5, "c": 3, "b1": 2, "k2": 4, "b2": 3, "k3": 6}
    detuned = dict(tuned, k3=7)
    for values, expected in [(tuned, False), (detuned, True)]:
        num, den = catalogue._exact_poly(net, np.array([[values[n] for n in net.names]]))
        p = catalogue._characteristic(num[0], den[0], top)
        assert catalogue._routh_hurwitz(p) is expected
    assert quarter_car_stable(net)  # random values are not tuned


@pytest.mark.parametrize("a, b, expected", [
    ("k1 | (b - k2 - c)", "(c - k1 - b) | k2", True),  # renaming and reordering
    ("k1 | (k2 - c)", "k2 | (k1 - c)", True),
    ("k1 | (b - k2 - c)", "k1 | (b - (k2 | c))", False),  # the two readings of S3
    # same family of functions (standard linear solid), different functions: kept apart
    ("k1 | (k2 - c)", "k1 - (k2 | c)", False),
    ("k | c", "k | c | b", False),
])
def test_same_admittance(a, b, expected):
    assert same_admittance(a, b) is expected


def test_equal_admittance_merge_on_constructed_pair():
    pair = [Network("k1 | (b - k2 - c)"), Network("(c - k1 - b) | k2"), Network("k | c")]
    classes = catalogue._classes(pair, seed=0)
    assert sorted(len(c) for c in classes) == [1, 2]
    merged = next(c for c in classes if len(c) == 2)
    # fewest elements, then the lexicographically smallest expression ('(' < 'k')
    assert catalogue._representative(merged).expression == "(c - k1 - b) | k2"


def symbolic_class(net: Network) -> str:
    """Smallest printed form of Y(s) over all same-kind renamings (sympy, exact)."""
    y = net.admittance()
    syms = {n: sp.Symbol(n, positive=True) for n in net.names}
    groups = [[n for n in net.names if n[0] == kind] for kind in "kcb"]
    forms = set()
    for pick in itertools.product(*(itertools.permutations(g) for g in groups)):
        swap = {syms[a]: syms[b] for g, p in zip(groups, pick) for a, b in zip(g, p)}
        forms.add(sp.srepr(sp.cancel(y.xreplace(swap))))
    return min(forms)


@pytest.mark.slow  # sympy over the whole default catalogue (about 5 s each)
def test_no_equal_admittances_left_by_sympy(default):
    # independent of the numerical test: symbolic Y under every same-kind renaming
    assert symbolic_class(Network("k1 | (b - k2 - c)")) == \
        symbolic_class(Network("(c - k2 - b) | k1"))  # the key does detect a renamed copy
    seen = {}
    for net in default:
        key = symbolic_class(net)
        assert key not in seen, (net.expression, seen.get(key))
        seen[key] = net.expression


# ---------------------------------------------------------------------------------------
# the catalogue


def test_default_catalogue_runs_fast_and_counts_each_step():
    start = time.perf_counter()
    cat = enumerate_networks()
    elapsed = time.perf_counter() - start
    assert elapsed < 30.0  # about 0.3 s here
    assert tuple(cat.counts) == STEPS
    # regression values of this implementation; 773 is also estimate_count(2, 2, 2, 5)
    assert dict(cat.counts) == {"generated": 773, "same_kind_merge": 335,
                                "static_stiffness": 92, "dissipation": 84,
                                "stability": 84, "equal_admittance": 84}
    assert len(cat) == 84
    print("\ncounts after each step (2, 2, 2, 5):", dict(cat.counts), f"{elapsed:.2f} s")


def test_counts_and_dropped_agree(default):
    counts = list(default.counts.values())
    for step, before, after in zip(STEPS[1:], counts, counts[1:]):
        assert before - after == len(default.dropped[step])
    assert len(default.merged) == counts[-2] - counts[-1]


@pytest.mark.parametrize("expr, step", [
    ("k1 | k2", "same_kind_merge"),
    ("k1 | c | k2", "same_kind_merge"),
    ("k - c", "static_stiffness"),
    ("k | b", "dissipation"),
])
def test_where_examples_are_dropped(default, expr, step):
    assert canonical_key(expr) in {canonical_key(e) for e in default.dropped[step]}
    assert default.find(expr) is None


@pytest.mark.parametrize("expr", [*PAPER_LAYOUTS, "k | c", "k | c | b"])
def test_paper_layouts_survive(default, expr):
    found = default.find(expr)
    assert found is not None
    assert found.expression == expr  # the canonical names and order are the paper's


def test_find_up_to_renaming(default):
    assert default.find("(b2 - k7) | c | k3").expression == "k1 | c | (b - k2)"
    assert default.find("k1 | c | (b - k2) | (b2 - k3)") is None  # 3 springs: outside


def test_survivors_are_well_formed(default):
    keys = [canonical_key(n) for n in default]
    assert len(set(keys)) == len(keys)
    for net in default:
        assert Network(net.expression).expression == net.expression
        assert "k" in net.names or "k1" in net.names  # the optimiser's main spring
        for kind in "kcb":
            names = [n for n in net.names if n[0] == kind]
            assert names in ([], [kind]) or sorted(names) == [f"{kind}{i}" for i in
                                                              range(1, len(names) + 1)]
        assert same_kind_pair(net) is None and has_static_stiffness(net) and dissipates(net)
    assert list(default) == sorted(default, key=lambda n: (len(n.names), n.expression))


def test_small_requests():
    cat = enumerate_networks(1, 1, 1, 3)
    assert dict(cat.counts) == {"generated": 17, "same_kind_merge": 17, "static_stiffness": 5,
                                "dissipation": 3, "stability": 3, "equal_admittance": 3}
    assert cat.expressions == ("k | c", "k | (b - c)", "k | c | b")  # hand count: S0, S1
    assert len(enumerate_networks(0, 0, 0, 3)) == 0
    assert enumerate_networks(1, 0, 0, 1).counts["static_stiffness"] == 1  # 'k' alone
    assert len(enumerate_networks(1, 0, 0, 1)) == 0  # but it does not dissipate


# ---------------------------------------------------------------------------------------
# arguments and the size limit


@pytest.mark.parametrize("kwargs, message", [
    (dict(springs=-1), r"springs must be non-negative, got -1"),
    (dict(dampers=1.5), r"dampers must be a non-negative integer, got 1\.5"),
    (dict(inerters=True), r"inerters must be a non-negative integer, got True"),
    (dict(max_elements=0), r"max_elements must be >= 1, got 0"),
    (dict(max_elements="5"), r"max_elements must be an integer >= 1, got '5'"),
    (dict(trials=0), r"trials must be >= 1, got 0"),
])
def test_argument_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        enumerate_networks(**kwargs)
    if "trials" not in kwargs:
        with pytest.raises(ValueError, match=message):
            estimate_count(**kwargs)


def test_size_limit(monkeypatch):
    assert estimate_count(4, 4, 4, 8) > ESTIMATE_LIMIT
    with pytest.raises(ValueError, match=r"springs=4, dampers=4, inerters=4, max_elements=8 "
                                         r"would generate \d+ structures .*, more than the limit "
                                         rf"of {ESTIMATE_LIMIT} structures.*force=True"):
        enumerate_networks(4, 4, 4, 8)
    monkeypatch.setattr(catalogue, "ESTIMATE_LIMIT", 100)
    with pytest.raises(ValueError, match="more than the limit of 100 structures"):
        enumerate_networks(2, 2, 2, 5)
    assert len(enumerate_networks(2, 2, 2, 5, force=True)) == 84


#: OEIS A000084 for n = 8..13 (https://oeis.org/A000084), beyond the seven above.
A000084_8_TO_13 = [522, 1532, 4624, 14136, 43930, 137908]


def test_a_huge_request_is_refused_from_a_lower_bound_at_once():
    """40 of each kind: the exact count took minutes and grew in memory before the limit
    could apply.  The count of fewer elements is a lower bound: refused in milliseconds,
    under a memory and time cap so that a regression fails here, not the machine."""
    t0 = time.perf_counter()
    with capped(extra=256 * 2**20, seconds=20):
        with pytest.raises(BudgetExceeded, match=r"springs=40, dampers=40, inerters=40, "
                                                 r"max_elements=40 would generate \d+ "
                                                 r"structures \(at least: those of at most "
                                                 r"\d+ elements"):
            enumerate_networks(40, 40, 40, 40)
    assert time.perf_counter() - t0 < 1


def test_the_lower_bound_is_the_count_of_fewer_elements():
    """For one kind the count of at most n elements is the sum of A000084 (OEIS), and it
    first exceeds the limit at n = 13: 202 939 structures."""
    one_kind = A000084 + A000084_8_TO_13
    n = next(i for i in range(1, 14) if sum(one_kind[:i]) > ESTIMATE_LIMIT)
    with pytest.raises(BudgetExceeded) as e:
        enumerate_networks(40, 0, 0, 40)
    assert n == 13 and e.value.estimate.value == sum(one_kind[:13]) == 202_939
    assert "those of at most 13 elements" in e.value.estimate.basis
    # a bound never above the exact count, and the exact count where the request ends
    with pytest.raises(BudgetExceeded) as e:
        enumerate_networks(4, 4, 4, 9)
    assert ESTIMATE_LIMIT < e.value.estimate.value <= estimate_count(4, 4, 4, 9)
    with pytest.raises(BudgetExceeded) as e:
        enumerate_networks(4, 4, 4, 8)
    assert e.value.estimate.value == estimate_count(4, 4, 4, 8)
    assert e.value.estimate.basis == "counted exactly"


def test_the_command_line_refuses_a_huge_catalogue_in_one_line(capsys):
    t0 = time.perf_counter()
    with capped(extra=256 * 2**20, seconds=20):
        code = cli.main(["catalogue", "--springs", "40", "--dampers", "40", "--inerters",
                         "40", "--max-elements", "40"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "at least" in err[0] and "--force" in err[0]
    assert time.perf_counter() - t0 < 1


# ---------------------------------------------------------------------------------------
# families: the same set of admittances with different values (counted, not merged)


def test_standard_linear_solid_pair_is_one_family_by_sympy():
    # independent of the numerical fit: map k1 | (k2 - c) onto K1 - (K2 | C) explicitly
    k1, k2, c, s = sp.symbols("k1 k2 c s", positive=True)
    ya = Network("k1 | (k2 - c)").admittance(s)
    k0, t1, t2 = k1, (k1 + k2) * c / (k1 * k2), c / k2  # k0 (1 + s T1)/(s (1 + s T2))
    # K1 - (K2 | C): k0 = K1 K2/(K1 + K2), T1 = C/K2, T2 = C/(K1 + K2)
    K1 = k0 * t1 / t2
    K2 = K1 * k0 / (K1 - k0)
    C = t1 * K2
    yb = Network("k1 - (k2 | c)").admittance(s).subs(
        {sp.Symbol("k1", positive=True): K1, sp.Symbol("k2", positive=True): K2,
         sp.Symbol("c", positive=True): C}, simultaneous=True)
    assert sp.simplify(ya - yb) == 0
    assert sp.simplify(K1 - (k1 + k2)) == 0 and sp.simplify(K2 - k1 * (k1 + k2) / k2) == 0
    assert catalogue.same_family("k1 | (k2 - c)", "k1 - (k2 | c)")


@pytest.mark.parametrize("a, b, expected", [
    ("k1 | (k2 - c)", "k1 - (k2 | c)", True),
    ("k1 | (b - k2 - c)", "k1 - (k2 | (b - c))", True),  # S3 has a family twin
    ("k1 | (b - k2 - c)", "k1 | (b - (k2 | c))", False),  # the two readings of S3 differ
    ("k | c", "k | (b - c)", False),
    ("k | c | b", "k | (b - c)", False),
])
def test_same_family(a, b, expected):
    assert catalogue.same_family(a, b) is expected


def test_family_dimension():
    assert catalogue.family_dimension("k | c") == 2
    assert catalogue.family_dimension("k1 | (b - (k2 | c))") == 4


def test_family_classes_on_a_small_list():
    nets = ["k1 | (k2 - c)", "k | c", "k1 - (k2 | c)", "k1 | (b - (k2 | c))",
            "k1 | (b - k2 - c)", "k1 - (k2 | (b - c))"]
    classes = [[n.expression for n in c] for c in catalogue.family_classes(nets)]
    assert classes == [["k1 | (k2 - c)", "k1 - (k2 | c)"], ["k | c"],
                       ["k1 | (b - (k2 | c))"], ["k1 | (b - k2 - c)", "k1 - (k2 | (b - c))"]]


@pytest.mark.slow  # sympy over the whole default catalogue (about 5 s each)
def test_default_catalogue_family_count(default):
    classes = catalogue.family_classes(default)
    assert sum(len(c) for c in classes) == len(default) == 84
    # regression value of this implementation (the report quotes it)
    assert len(classes) == 49
    assert max(len(c) for c in classes) == 4
