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
* Canonical keys: ``tests/data/canonical_keys.txt``, computed by the catalogue's former
  parser (its header says how).
* The two former pruning steps (quarter-car stability, equal admittance), now properties of
  every survivor: an exact Routh-Hurwitz test (checked against numpy's roots) of the
  quarter-car polynomial (checked against sympy's determinant), and exact rational
  fingerprints of ``Y`` under every same-kind renaming.
"""

from __future__ import annotations

import importlib
import itertools
import random
import time
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from guards import AT_ONCE, capped

from lti.app.cli import parser as cli
from lti.app.policy import BudgetExceeded, refuser
from lti.catalogue import (
    ESTIMATE_LIMIT,
    MAX_STRUCTURES,
    STEPS,
    canonical_forms,
    canonical_key,
    dissipates,
    enumerate_networks,
    estimate_count,
    has_static_stiffness,
    same_kind_pair,
)
from lti.errors import InputError
from lti.network import Element, Network, Series, fold

#: The enumeration module (``lti.catalogue`` in lti's namespace may be the verb).
catalogue = importlib.import_module("lti.catalogue")

A000084 = [1, 2, 4, 10, 24, 66, 180]  # OEIS A000084, n = 1..7
A006351 = [1, 2, 8, 52, 472]  # OEIS A006351, n = 1..5
PAPER_LAYOUTS = ["k | (b - c)", "k1 | c | (b - k2)", "k1 | (b - k2 - c)", "k1 | (b - (k2 | c))"]


@pytest.fixture(scope="module")
def default():
    return enumerate_networks()


@pytest.fixture(scope="module")
def three_each():
    """At most three of each kind, five in all: 133 networks, a superset of the default."""
    return enumerate_networks(3, 3, 3, 5)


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


def test_the_six_element_catalogue_is_counted_independently():
    """Issue 26's six-element catalogue (at most 3 of each kind): the generator's 9,297
    structures equal the Euler-transform count (an independent computation), and each
    pruning step keeps a subset (2,423, 690, 635 as measured in reports/limits.md)."""
    cat = enumerate_networks(3, 3, 3, 6)
    assert cat.counts["generated"] == estimate_count(3, 3, 3, 6) == 9297
    steps = [cat.counts[s] for s in ("generated", "same_kind_merge", "static_stiffness",
                                     "dissipation")]
    assert steps == sorted(steps, reverse=True) and steps[-1] == len(cat) == 635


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
        if isinstance(node, Element):
            return new[node.name]
        op = "-" if isinstance(node, Series) else "|"
        parts = [write(k) if isinstance(k, Element) else f"({write(k)})" for k in node.parts]
        rng.shuffle(parts)
        if len(parts) > 2 and rng.random() < 0.5:
            parts = [f"({f' {op} '.join(parts[:2])})", *parts[2:]]
        return f" {op} ".join(parts)

    return write(Network(expression).tree)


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


def test_canonical_keys_are_those_of_the_former_parser():
    # 773 scrambled structures and 300 random expressions, keyed by the catalogue's own
    # parser before it was replaced by lti.network's tree (the file's header)
    lines = (Path(__file__).parent / "data" / "canonical_keys.txt").read_text().splitlines()
    pairs = [line.split("\t") for line in lines if not line.startswith("#")]
    assert len(pairs) == 1073
    wrong = [(e, k, canonical_key(e)) for e, k in pairs if canonical_key(e) != k]
    assert not wrong, wrong[:5]


def test_canonical_key_invariants_on_random_expressions():
    # equal keys for the same structure written differently, different keys for different
    # structures: canonical_forms lists each structure once, so their keys must all differ
    rng = random.Random(11)
    forms = [f for m in [(3, 1, 1), (1, 2, 2), (2, 2, 2), (0, 3, 3)] for f in
             canonical_forms(*m)]
    keys = {canonical_key(f) for f in forms}
    assert len(keys) == len(forms)
    for f in rng.sample(forms, 200):
        assert canonical_key(scrambled(scrambled(f, rng), rng)) == canonical_key(f)
    # redundant parentheses and nested groups of one operator change nothing
    assert canonical_key("((k1)) | ((c | (b)))") == canonical_key("k | c | b") == "k | c | b"
    assert canonical_key("k1 - (k2 - (c - b))") == "b - k - k - c"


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


#: The quarter car of the former stability step: body (kg), wheel (kg), tyre (N/m).
QUARTER_CAR = (345, 40, 200_000)
#: Full scale per kind of one integer unit times ``top`` (N/m, N s/m, kg): with s = 10 s_hat
#: the three kinds scale alike (k/s, c and b s), so Y(s) = (5000/top) Y_hat(s_hat).
FULL_SCALE = {"k": 50_000, "c": 5_000, "b": 500}


def routh_hurwitz(ascending: list) -> bool:
    """True iff every root of the real polynomial lies in the open left half-plane (exact
    in rational arithmetic)."""
    a = list(ascending)
    while a and a[-1] == 0:
        a.pop()
    a = a[::-1]
    if len(a) <= 1:
        return bool(a)
    if a[0] < 0:
        a = [-x for x in a]
    if any(x <= 0 for x in a):
        return False
    width = (len(a) + 1) // 2
    rows = [a[0::2] + [0] * (width - len(a[0::2])), a[1::2] + [0] * (width - len(a[1::2]))]
    for _ in range(len(a) - 2):
        p, q = rows[-2], rows[-1]
        if q[0] <= 0:
            return False
        rows.append([Fraction(q[0] * p[i + 1] - p[0] * q[i + 1], 1) / q[0]
                     for i in range(width - 1)] + [0])
    return all(r[0] > 0 for r in rows)


def quarter_car_polynomial(net: Network, units: dict, top: int) -> list:
    """Ascending integer coefficients in s_hat (s = 10 s_hat) of ``top`` times
    ``den (m_s m_u s^4 + m_s k_t s^2) + s num ((m_s + m_u) s^2 + k_t)`` for
    ``Y = num/den``, divided by s_hat if den(0) = 0 (a static stiffness; otherwise the
    root at 0 stays: the body sinks).  Element values ``FULL_SCALE * units / top``."""
    s = sp.Symbol("s")
    num, den = net.admittance_poly(np.array([[units[n] for n in net.names]], dtype=float))
    assert max(abs(num).max(), abs(den).max()) < 2.0**53  # the integers are exact
    n_hat, d_hat = (sp.Poly([int(x) for x in row[0][::-1]], s) for row in (num, den))
    ms, mu, kt = QUARTER_CAR
    w = 10
    body = sp.Poly(ms * mu * w**4 * s**4 + ms * kt * w**2 * s**2, s)
    load = sp.Poly((ms + mu) * w**2 * s**2 + kt, s)
    p = top * d_hat * body + w * FULL_SCALE["c"] * sp.Poly(s, s) * n_hat * load
    if d_hat.eval(0) == 0:
        p = sp.Poly(sp.quo(p.as_expr(), s), s)
    return [int(c) for c in p.all_coeffs()[::-1]]


def quarter_car_stable(expr: str | Network, trials: int = 3, seed: int = 0) -> bool:
    """The quarter car with this strut is asymptotically stable for one of ``trials``
    random integer value sets (log-uniform in 1..top), as the former step (d)."""
    net = Network(str(expr))
    top = max(2, min(1000, int(2 ** (50 / len(net.names)) / 2)))  # exact coefficients
    rng = np.random.default_rng(seed)
    for _ in range(trials):
        raw = np.exp(rng.uniform(0.0, np.log(top), len(net.names)))
        units = dict(zip(net.names, np.clip(np.rint(raw), 1, top).astype(int).tolist()))
        if routh_hurwitz(quarter_car_polynomial(net, units, top)):
            return True
    return False


@pytest.mark.parametrize("expr, expected", [
    ("k | c", True),
    ("k | c | b", True),  # an inerter across the strut only couples the masses
    *[(e, True) for e in PAPER_LAYOUTS],
    ("k | b", False),  # no damper: two undamped modes
    ("k1 | (b - k2)", False),
    ("k", False),
    ("k - c", False),  # no static stiffness: a pole at s = 0 (the body sinks)
])
def test_quarter_car_stable_on_hand_checked_examples(expr, expected):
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
        assert routh_hurwitz(a) is bool(np.all(roots.real < 0)), a
        checked += 1
    assert checked > 1500
    assert routh_hurwitz([1, 0, 1]) is False  # s^2 + 1: marginal
    assert routh_hurwitz([2, 3, 1]) is True  # (s + 1)(s + 2)


@pytest.mark.parametrize("expr", ["k | c | b", "k1 | (b - (k2 | c))"])
def test_quarter_car_polynomial_by_sympy(expr):
    # the textbook determinant of [[m_s s^2 + Z, -Z], [-Z, m_u s^2 + Z + k_t]], Z = s Y
    s = sp.Symbol("s")
    ms, mu, kt = QUARTER_CAR
    top = 50
    net = Network(expr)
    units = dict(zip(net.names, [23, 7, 31, 11]))
    y = net.admittance(s).subs({sp.Symbol(n, positive=True): sp.Rational(FULL_SCALE[n[0]]
                                * units[n], top) for n in net.names}, simultaneous=True)
    Z = s * y
    det, _ = sp.fraction(sp.cancel((ms * s**2 + Z) * (mu * s**2 + Z + kt) - Z**2))
    p = quarter_car_polynomial(net, units, top)
    hat = sum(x * (s / 10) ** i for i, x in enumerate(p))  # s = 10 s_hat
    ratio = sp.cancel(hat / det)
    assert ratio.is_number and ratio > 0  # the same roots (a positive factor apart)


def test_hidden_mode_fails_only_when_tuned():
    # two series inerter-spring branches tuned to one frequency (k2/b1 = k3/b2) have a
    # force circulating between them at zero port velocity: an undamped hidden mode, which
    # the exact test sees; random values are never tuned
    net = Network("k1 | c | (b1 - k2) | (b2 - k3)")
    tuned = {"k1": 5, "c": 3, "b1": 2, "k2": 4, "b2": 3, "k3": 6}
    for units, expected in [(tuned, False), (dict(tuned, k3=7), True)]:
        assert routh_hurwitz(quarter_car_polynomial(net, units, 20)) is expected
    assert quarter_car_stable(net)


def test_every_survivor_makes_a_stable_quarter_car(three_each, default):
    # the former step (d) removed nothing: proved here on every network of the default
    # request and of (3, 3, 3, 5), with the first random value set alone
    assert {n.expression for n in default} <= {n.expression for n in three_each}
    unstable = [n.expression for n in three_each if not quarter_car_stable(n, trials=1)]
    assert not unstable


@pytest.mark.slow  # 635 networks of up to six elements (about 10 s)
def test_six_element_survivors_are_stable_and_distinct():
    # the two former steps (d) and (e) on a larger request: nothing to remove either
    cat = enumerate_networks(3, 3, 3, 6)
    assert len(cat) == 635
    assert not [n.expression for n in cat if not quarter_car_stable(n, trials=1)]
    assert len({renaming_class(n) for n in cat}) == len(cat)


def renaming_class(net: Network, seed: int = 1) -> tuple:
    """A key of ``Y`` that is the same for two networks iff (but for a chance coincidence,
    which can only merge keys) they have the same ``Y(s)`` up to renaming elements of one
    kind: exact rational values of ``Y`` at two random points for every same-kind
    permutation of random values, blocks sorted.  Independent of admittance_poly."""
    rnd = random.Random(seed)
    groups = [[n for n in net.names if n[0] == kind] for kind in "kcb"]
    base = [(Fraction(rnd.randint(1, 10**9), rnd.randint(1, 10**6)),
             [[Fraction(rnd.randint(1, 10**9), rnd.randint(1, 10**6)) for _ in g]
              for g in groups]) for _ in range(2)]  # (s, values of each kind)
    blocks = []
    for pick in itertools.product(*(itertools.permutations(range(len(g))) for g in groups)):
        blocks.append(tuple(
            admittance_at(net, s, {n: vals[j][i] for j, (g, perm) in enumerate(zip(groups, pick))
                                   for n, i in zip(g, perm)})
            for s, vals in base))
    return tuple(len(g) for g in groups), tuple(sorted(blocks))


def admittance_at(net: Network, s: Fraction, value: dict) -> Fraction:
    """``Y(s)`` exactly, from the tree: k/s, c, b s; parallel adds, series adds inverses."""
    def leaf(e):
        v = value[e.name]
        return v / s if e.kind == "k" else v if e.kind == "c" else v * s

    return fold(net.tree, leaf, lambda ys: 1 / sum(1 / y for y in ys), sum)


@pytest.mark.parametrize("a, b, expected", [
    ("k1 | (b - k2 - c)", "(c - k1 - b) | k2", True),  # renaming and reordering
    ("k1 | (k2 - c)", "k2 | (k1 - c)", True),
    ("k1 | (b - k2 - c)", "k1 | (b - (k2 | c))", False),  # the two readings of S3
    # same set of functions (standard linear solid), different functions: kept apart
    ("k1 | (k2 - c)", "k1 - (k2 | c)", False),
    ("k | c", "k | c | b", False),
])
def test_renaming_class(a, b, expected):
    assert (renaming_class(Network(a)) == renaming_class(Network(b))) is expected


def test_no_two_survivors_have_equal_admittances(three_each):
    # the former step (e) merged nothing: proved here on every network of (3, 3, 3, 5),
    # which holds the default request's (distinct keys are distinct functions)
    classes: dict = {}
    for net in three_each:
        classes.setdefault(renaming_class(net), []).append(net.expression)
    assert [c for c in classes.values() if len(c) > 1] == []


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
                                "static_stiffness": 92, "dissipation": 84}
    assert len(cat) == 84
    print("\ncounts after each step (2, 2, 2, 5):", dict(cat.counts), f"{elapsed:.2f} s")


def test_counts_and_dropped_agree(default):
    counts = list(default.counts.values())
    for step, before, after in zip(STEPS[1:], counts, counts[1:]):
        assert before - after == len(default.dropped[step])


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
                                "dissipation": 3}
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


@pytest.mark.slow  # a large enumeration, 1 s; test-slow (CI) runs it
def test_size_limit(monkeypatch):
    """The count is reported to on_estimate before anything is enumerated; the library
    never refuses for it (the command line's refuser does, unless --force)."""
    assert estimate_count(4, 4, 4, 8) > ESTIMATE_LIMIT
    with pytest.raises(ValueError, match=r"springs=4, dampers=4, inerters=4, max_elements=8 "
                                         r"would generate \d+ structures .*, more than the limit "
                                         rf"of {ESTIMATE_LIMIT} structures.*force=True"):
        enumerate_networks(4, 4, 4, 8, on_estimate=refuser(False))
    seen = []
    enumerate_networks(2, 2, 2, 5, on_estimate=seen.append)
    assert [(e.value, e.unit, e.limit, e.basis) for e in seen] == [
        (estimate_count(2, 2, 2, 5), "structures", ESTIMATE_LIMIT, "counted exactly")]
    monkeypatch.setattr(catalogue, "ESTIMATE_LIMIT", 100)
    with pytest.raises(ValueError, match="more than the limit of 100 structures"):
        enumerate_networks(2, 2, 2, 5, on_estimate=refuser(False))
    assert len(enumerate_networks(2, 2, 2, 5, on_estimate=refuser(True))) == 84
    seen = []
    assert len(enumerate_networks(2, 2, 2, 5, on_estimate=seen.append)) == 84
    assert [(e.value, e.unit, e.limit, e.basis) for e in seen] == [
        (233, "structures", 100, "at least: those of at most 4 elements, counted exactly")]
    assert len(enumerate_networks(2, 2, 2, 5)) == 84  # no callback: not even counted


#: OEIS A000084 for n = 8..13 (https://oeis.org/A000084), beyond the seven above.
A000084_8_TO_13 = [522, 1532, 4624, 14136, 43930, 137908]


def test_a_huge_request_is_refused_from_a_lower_bound_at_once():
    """40 of each kind: the exact count took minutes and grew in memory before the limit
    could apply.  The count of fewer elements is a lower bound: refused in milliseconds,
    under a memory and time cap so that a regression fails here, not the machine; and
    refused whatever the callback (beyond MAX_STRUCTURES)."""
    for on_estimate in (None, refuser(False), refuser(True)):
        t0 = time.perf_counter()
        with capped(extra=256 * 2**20, seconds=20):
            with pytest.raises(InputError, match=r"springs=40, dampers=40, inerters=40, "
                                                 r"max_elements=40 would generate \d+ "
                                                 r"structures \(at least: those of at most "
                                                 r"\d+ elements.*at most MAX_STRUCTURES = "
                                                 r"\d+, whatever the estimate's limit"):
                enumerate_networks(40, 40, 40, 40, on_estimate=on_estimate)
        assert time.perf_counter() - t0 < AT_ONCE


def test_the_lower_bound_is_the_count_of_fewer_elements():
    """For one kind the count of at most n elements is the sum of A000084 (OEIS): it
    first exceeds ESTIMATE_LIMIT at n = 13 (202 939 structures) and MAX_STRUCTURES at
    n = 14 (640 441)."""
    one_kind = A000084 + A000084_8_TO_13 + [437502]  # A000084(14), same OEIS entry
    n = next(i for i in range(1, 15) if sum(one_kind[:i]) > ESTIMATE_LIMIT)
    with pytest.raises(BudgetExceeded) as e:
        enumerate_networks(40, 0, 0, 13, on_estimate=refuser(False))
    assert n == 13 and e.value.estimate.value == sum(one_kind[:13]) == 202_939
    assert e.value.estimate.basis == "counted exactly"
    n = next(i for i in range(1, 15) if sum(one_kind[:i]) > MAX_STRUCTURES)
    with pytest.raises(InputError, match=r"would generate 640441 structures \(at least: "
                                         r"those of at most 14 elements") as e:
        enumerate_networks(40, 0, 0, 40, on_estimate=refuser(True))
    assert n == 14 and sum(one_kind[:14]) == 640_441
    assert not isinstance(e.value, BudgetExceeded)
    # a bound never above the exact count, and the exact count where the request ends
    with pytest.raises(BudgetExceeded) as e:
        enumerate_networks(3, 3, 3, 9, on_estimate=refuser(False))
    assert "those of at most 8 elements" in e.value.estimate.basis
    assert ESTIMATE_LIMIT < e.value.estimate.value <= estimate_count(3, 3, 3, 9)
    with pytest.raises(BudgetExceeded) as e:
        enumerate_networks(4, 4, 4, 8, on_estimate=refuser(False))
    assert e.value.estimate.value == estimate_count(4, 4, 4, 8)
    assert e.value.estimate.basis == "counted exactly"


def test_max_structures_holds_even_with_force(monkeypatch):
    """The hard ceiling (a memory guard): a request of more than MAX_STRUCTURES structures
    is refused whatever the estimate callback (the command line's --force too), from the
    count, before anything is enumerated; at or below it the run starts."""
    assert ESTIMATE_LIMIT < MAX_STRUCTURES < estimate_count(4, 4, 4, 9)
    with pytest.raises(InputError, match=r"max_elements=9 would generate 2567553 structures "
                                         r"\(counted exactly\); at most MAX_STRUCTURES"):
        enumerate_networks(4, 4, 4, 9, on_estimate=refuser(True))
    monkeypatch.setattr(catalogue, "MAX_STRUCTURES", 1000)
    monkeypatch.setattr(catalogue, "_all_forms", None)  # never reached
    with pytest.raises(InputError, match="MAX_STRUCTURES = 1000, whatever the estimate's"):
        enumerate_networks(2, 2, 2, 6, on_estimate=refuser(True))  # 1 923 structures
    with pytest.raises(InputError, match="MAX_STRUCTURES = 1000, whatever the estimate's"):
        enumerate_networks(2, 2, 2, 6)  # no callback: the guard holds all the same
    monkeypatch.undo()
    monkeypatch.setattr(catalogue, "MAX_STRUCTURES", 1923)
    assert enumerate_networks(2, 2, 2, 6, on_estimate=refuser(True)).counts["generated"] \
        == 1923


def test_the_command_line_refuses_a_huge_catalogue_in_one_line(capsys):
    t0 = time.perf_counter()
    with capped(extra=256 * 2**20, seconds=20):
        code = cli.main(["catalogue", "--springs", "40", "--dampers", "40", "--inerters",
                         "40", "--max-elements", "40"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "at least" in err[0] and "--force" in err[0]
    assert time.perf_counter() - t0 < AT_ONCE


#: Runs the command line on argv in a fresh interpreter and prints the status, the error
#: lines and the seconds main() took (imports left out).
_TIMED_MAIN = """
import contextlib, io, json, sys, time
from lti.app.cli import parser as cli
err = io.StringIO()
t0 = time.perf_counter()
with contextlib.redirect_stderr(err):
    code = cli.main(sys.argv[1:])
print(json.dumps({"code": code, "err": err.getvalue(), "seconds": time.perf_counter() - t0}))
"""


def test_the_command_line_refuses_a_huge_catalogue_even_with_force():
    """``--force`` lifted every limit: 40/40/40 reached 505 MB after 15 s and still grew.
    In a fresh interpreter capped at 1 GB of address space, refused at once from the
    bound, naming MAX_STRUCTURES."""
    import json
    import os
    import resource
    import subprocess
    import sys

    def cap():
        resource.setrlimit(resource.RLIMIT_AS, (2**30, 2**30))

    out = subprocess.run([sys.executable, "-c", _TIMED_MAIN, "catalogue", "--springs", "40",
                          "--dampers", "40", "--inerters", "40", "--max-elements", "40",
                          "--force"],
                         env=dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1])),
                         preexec_fn=cap, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    row = json.loads(out.stdout.splitlines()[-1])
    err = row["err"].strip().splitlines()
    assert row["code"] == 2 and len(err) == 1, row
    assert "MAX_STRUCTURES" in err[0] and "even with --force" in err[0], err
    assert row["seconds"] < AT_ONCE, row
