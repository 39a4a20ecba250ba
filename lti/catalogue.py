"""Enumeration of series-parallel strut networks for a catalogue search.

:func:`enumerate_networks` lists every series-parallel one-port network made of at most
``springs`` springs, ``dampers`` dampers and ``inerters`` inerters (and at most
``max_elements`` elements in all), each structure once, and prunes the list in five counted
steps.  The survivors are :class:`~lti.network.Network` objects ready for a value search.

Canonical forms
---------------
Series ``-`` and parallel ``|`` are commutative and associative, so a structure is a tree
whose internal nodes alternate between series and parallel (a series node has no series
child) and whose children are a *multiset*.  Children are kept sorted by a total order (size
first, then the kind of node, then the children), which makes the printed form unique.  The
order of bare elements is ``k, c, b`` inside a parallel group and ``b, k, c`` inside a series
group, so the paper's layouts print as written: ``k | (b - c)``, ``k1 | c | (b - k2)``,
``k1 | (b - k2 - c)``, ``k1 | (b - (k2 | c))``.  For elements of one kind the number of
structures is OEIS A000084 (1, 2, 4, 10, 24, 66, ...).

Names
-----
A kind with a single element in a network is named by its letter alone (``k``, ``c``,
``b``), as in the presets; a kind with two or more is numbered ``k1, k2, ...`` in order of
appearance in the canonical expression.  Bare elements precede groups, so a spring directly
in the top-level group is ``k`` or ``k1``, the one :mod:`lti.swarm` treats as the main
spring.

Pruning steps (:data:`STEPS`, counted in :attr:`Catalogue.counts`)
------------------------------------------------------------------
``generated``
    All canonical structures (:func:`estimate_count` gives this number in advance).
``same_kind_merge`` (a)
    Dropped if one series or parallel group has two *bare* elements of one kind
    (``k1 | k2`` is one spring, ``c1 - c2`` one damper, ...): a smaller network is the same.
``static_stiffness`` (b)
    Kept only if ``Y(s) = F/v`` has a simple pole at ``s = 0`` with a positive residue,
    ``Y ~ k0/s`` with ``k0 > 0``, so the strut carries the static load.  Checked on
    :meth:`~lti.network.Network.admittance_poly` for ``trials`` random positive value
    sets, all of which must pass: after the common powers of ``s`` are cancelled,
    ``den[0] == 0`` and ``k0 = num[0]/den[1] > 0``.  (Structural zeros are exact in that
    arithmetic: it only adds and multiplies positive numbers.)
``dissipation`` (c)
    Kept only if the network has a damper.  In a series-parallel network every element
    moves at almost every frequency, so ``Re Y(jw) > 0`` somewhere iff there is a damper.
``stability`` (d)
    Kept only if the strut makes a quarter car (:data:`QUARTER_CAR`: 345 kg body, 40 kg
    wheel, 200 kN/m tyre) asymptotically stable, tested exactly: for ``trials`` random
    value sets the characteristic polynomial
    ``m_s m_u s^4 + m_s k_t s^2 + s Y(s) ((m_s + m_u) s^2 + k_t)`` (times the denominator
    of ``s Y``, common factors kept, as in the state-space model) goes through the
    Routh-Hurwitz test in rational arithmetic.  A network is dropped iff it fails for
    *every* value set (it is kept if one passes).  Values are integers scaled to
    ``k <= 50 kN/m``, ``c <= 5 kN s/m``, ``b <= 500 kg`` (log-uniform), with ``s`` scaled
    by 10, so that the coefficients are exact integers.

    Why "every": a positive-valued network is passive, so the quarter car is always at
    least marginally stable, and asymptotic stability fails either for all values (an
    undamped mode forced by the structure) or on a set of measure zero.  The exact test
    needs no margin, but a chance coincidence of small integers (e.g. two branches tuned
    to the same frequency) can hide an undamped mode in one trial.  No margin on the poles
    is used on purpose: how well a mode is damped depends on the values (``k | (b - c)``
    with a small ``b`` hardly damps the body; random values give damping ratios down to
    1e-12 in ``b1 | (k1 - (k2 | (b2 - c)))``), and choosing them is the search's job.

    In practice this step removes nothing after (b) and (c): an undamped mode needs every
    damper at rest, i.e. its branch blocked by an anti-resonance or shorted by a resonance
    at exactly a natural frequency of the rest of the system, which no series-parallel
    structure forces for all values.  It is kept as a cheap safeguard.
``equal_admittance`` (e)
    Networks with the same ``Y(s)`` for all values up to a renaming of elements of one kind
    form a class; one representative is kept (fewest elements, then the lexicographically
    smallest expression).  Tested numerically: same element multiset and same pattern of
    structurally non-zero coefficients, then ``Y_b(s; P v) = Y_a(s; v)`` to a relative
    1e-9 at each of four complex ``s`` for fixed random values ``v`` and some same-kind
    permutation ``P``.  A class never mixes element multisets, and no two canonical
    structures that pass (a) have been found equal (the tests confirm it symbolically for
    the default catalogue), so the step merges nothing in practice; it is a safeguard.

    This is equality of the *function*, not of the *set of functions* two networks can
    realise: ``k1 | (k2 - c)`` and ``k2 - (k1 | c)`` realise the same family of
    admittances (``k0 (1 + s T1)/(s (1 + s T2))`` with ``T1 > T2``) with different values,
    and both are kept.

Families (counted, not merged)
------------------------------
:func:`family_classes` groups networks that realise the same *set* of admittances
(:func:`same_family`: same generic pattern of non-zero coefficients of ``num/den`` and
the same :func:`family_dimension`, then random admittances of each fitted by the other,
to 1e-8 in every log-coefficient, by a batched Levenberg-Marquardt in log values).  The
default catalogue's 84 networks form 49 families (24 with two to four members, e.g. S3
``k1 | (b - k2 - c)`` and ``k1 - (k2 | (b - c))``); every network's family has as many
parameters as it has elements.  They are not merged: the catalogue search bounds the
element values, and two members of one family then reach different parts of it (the
static stiffness of ``k1 | (k2 - c)`` is ``k1 >= 10 kN/m``, that of ``k1 - (k2 | c)``
is ``k1 k2/(k1 + k2)``, which can be softer), so each is searched.

Size limit
----------
Requests whose :func:`estimate_count` exceeds :data:`ESTIMATE_LIMIT` raise ValueError
unless ``force=True``.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache
from types import MappingProxyType

import numpy as np

from .budget import Estimate, refuse
from .network import Network, parse_network

__all__ = [
    "Catalogue",
    "ESTIMATE_LIMIT",
    "QUARTER_CAR",
    "STEPS",
    "canonical_forms",
    "canonical_key",
    "dissipates",
    "enumerate_networks",
    "estimate_count",
    "family_classes",
    "family_dimension",
    "same_family",
    "has_static_stiffness",
    "quarter_car_stable",
    "same_admittance",
    "same_kind_pair",
]

#: Step names, in order, as keys of :attr:`Catalogue.counts`.
STEPS = (
    "generated",
    "same_kind_merge",
    "static_stiffness",
    "dissipation",
    "stability",
    "equal_admittance",
)

#: Largest :func:`estimate_count` accepted without ``force=True``.  Enumeration costs about
#: 0.4 ms per structure: (2, 2, 2, 6) has 1 923 (under 1 s), (3, 3, 3, 7) 42 573 (about
#: 20 s); the limit is about a minute.  One more element multiplies the count by 4-5.
ESTIMATE_LIMIT = 100_000

#: Quarter car of the stability step (d): body (kg), wheel (kg), tyre stiffness (N/m).
#: Half of the Table 2 body mass, the front wheel, the default tyre.
QUARTER_CAR = MappingProxyType({"body_mass": 345, "wheel_mass": 40, "tire_stiffness": 200_000})

_KINDS = ("k", "c", "b")
_LEAF_ORDER = {"|": {"k": 0, "c": 1, "b": 2}, "-": {"b": 0, "k": 1, "c": 2}}
_OPCODE = {"-": 0, "|": 1}
_OTHER = {"-": "|", "|": "-"}


# ---------------------------------------------------------------------------------------
# arguments


def _count_arg(name: str, value: object, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        rule = "a non-negative integer" if minimum == 0 else f"an integer >= {minimum}"
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    if value < minimum:
        rule = "non-negative" if minimum == 0 else f">= {minimum}"
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return int(value)


def _request(springs: object, dampers: object, inerters: object,
             max_elements: object) -> tuple[tuple[int, int, int], int]:
    bound = (_count_arg("springs", springs), _count_arg("dampers", dampers),
             _count_arg("inerters", inerters))
    return bound, _count_arg("max_elements", max_elements, 1)


def _multisets(bound: tuple[int, int, int], max_elements: int) -> list[tuple[int, int, int]]:
    """Element counts (k, c, b) <= bound with 1 <= total <= max_elements, by total."""
    out: list = [m for m in itertools.product(*(range(n + 1) for n in bound))
           if 1 <= sum(m) <= max_elements]
    return sorted(out, key=lambda m: (sum(m), m))


# ---------------------------------------------------------------------------------------
# size estimate: the multivariate Euler transform (independent of the generator)


def _structure_counts(bound: tuple[int, int, int], max_elements: int) -> dict:
    """Number of canonical structures for each element multiset.

    ``S(m)`` (series-rooted structures) counts multisets of two or more non-series
    structures whose counts add up to ``m``; by duality it also counts the parallel-rooted
    ones.  ``N(m) = [|m| = 1] + S(m)`` non-series structures, and the generating function of
    multisets of them is ``prod_m (1 - x^m)^(-N(m))``.  Processing ``m`` by total size,
    ``S(m)`` is that product's coefficient over the smaller sizes.
    """
    bound = tuple(min(n, max_elements) for n in bound)  # type: ignore[assignment]  # no kind has more than max_elements
    shape = tuple(n + 1 for n in bound)
    product = np.zeros(shape, dtype=object)
    product[0, 0, 0] = 1
    total = {}
    multisets = _multisets(bound, max_elements)
    for size in range(1, max_elements + 1):
        level = [m for m in multisets if sum(m) == size]
        nonseries = {}
        for m in level:
            s = int(product[m]) if size > 1 else 0
            nonseries[m] = (1 if size == 1 else 0) + s
            total[m] = 1 if size == 1 else 2 * s
        for m in level:
            product = _times_power_series(product, m, nonseries[m])
    return total


def _times_power_series(coeffs: np.ndarray, m: tuple, n: int) -> np.ndarray:
    """``coeffs * (1 - x^m)^(-n)``, truncated to the array's shape."""
    out = coeffs.copy()
    j = 1
    while all(j * mi < dim for mi, dim in zip(m, coeffs.shape)):
        weight = math.comb(n + j - 1, j)
        shift = tuple(j * mi for mi in m)
        src = tuple(slice(0, dim - sh) for dim, sh in zip(coeffs.shape, shift))
        dst = tuple(slice(sh, dim) for dim, sh in zip(coeffs.shape, shift))
        out[dst] = out[dst] + weight * coeffs[src]
        j += 1
    return out


def estimate_count(springs: int = 2, dampers: int = 2, inerters: int = 2,
                   max_elements: int = 5) -> int:
    """Number of canonical structures :func:`enumerate_networks` would generate.

    Exact (before pruning), from the multivariate Euler transform; for one kind it is the
    sum of A000084.  Milliseconds near :data:`ESTIMATE_LIMIT`, but the work grows with
    about the seventh power of the element counts (minutes for 40 of each kind), so
    :func:`enumerate_networks` refuses from a lower bound first (the count of fewer
    elements).

    Parameters
    ----------
    springs, dampers, inerters : int
        Largest number of elements of each kind (non-negative).
    max_elements : int
        Largest total number of elements (>= 1).

    Returns
    -------
    int
        The number of canonical structures (the ``generated`` count of the catalogue).

    Raises
    ------
    ValueError
        If a count is not a non-negative integer or ``max_elements < 1``.
    """
    bound, max_elements = _request(springs, dampers, inerters, max_elements)
    return sum(_structure_counts(bound, max_elements).values())


def _count_beyond(bound: tuple[int, int, int], max_elements: int,
                  limit: float) -> tuple[int, int]:
    """The structures of at most ``n`` elements, for the smallest ``n <= max_elements``
    at which they exceed ``limit`` (else ``n = max_elements``): ``(count, n)``.

    The count of a smaller request is a lower bound of the count of a larger one (every
    structure of at most ``n`` elements is one of at most ``max_elements``), and it grows
    four- to tenfold per element, so a request far beyond the limit is refused after
    counting a few elements, in milliseconds, instead of all of them (minutes, and memory,
    for 40 elements of each kind).
    """
    top = min(max_elements, sum(bound))
    count = 0
    for n in range(1, top + 1):
        count = sum(_structure_counts(bound, n).values())
        if count > limit:
            return count, n
    return count, max_elements


# ---------------------------------------------------------------------------------------
# canonical forms


@dataclass(frozen=True)
class _Form:
    """A canonical structure: a leaf of one kind or a sorted group of sub-structures."""

    op: str  # "" for a leaf, "-" or "|"
    kind: str = ""
    children: tuple = ()
    counts: tuple = (0, 0, 0)
    key: tuple = ()  # sort key of a group (a leaf's depends on its parent)


def _leaf(kind: str) -> _Form:
    return _Form("", kind, (), tuple(int(kind == x) for x in _KINDS))


def _sort_key(form: _Form, parent_op: str) -> tuple:
    return (1, _LEAF_ORDER[parent_op][form.kind]) if not form.op else form.key


def _group(op: str, children) -> _Form:
    kids = tuple(sorted(children, key=lambda f: _sort_key(f, op)))
    counts = tuple(sum(c.counts[i] for c in kids) for i in range(3))
    key = (sum(counts), _OPCODE[op], tuple(_sort_key(c, op) for c in kids))
    return _Form(op, "", kids, counts, key)


def _vector_partitions(m: tuple, largest: tuple | None = None) -> Iterator[tuple]:
    """Multisets of non-zero count vectors adding up to ``m``, non-increasing."""
    if not any(m):
        yield ()
        return
    for part in sorted(itertools.product(*(range(n + 1) for n in m)), reverse=True):
        if any(part) and (largest is None or part <= largest):
            rest = tuple(a - b for a, b in zip(m, part))
            for tail in _vector_partitions(rest, part):
                yield (part, *tail)


@cache
def _forms(m: tuple, op: str) -> tuple[_Form, ...]:
    """Canonical structures on exactly ``m`` whose root is not an ``op`` group."""
    if sum(m) == 1:
        return (_leaf(_KINDS[m.index(1)]),)
    return _groups(m, _OTHER[op])


@cache
def _groups(m: tuple, op: str) -> tuple[_Form, ...]:
    """Canonical ``op`` groups on exactly ``m`` (two or more children)."""
    out = []
    for parts in _vector_partitions(m):
        if len(parts) < 2:
            continue
        choices = [itertools.combinations_with_replacement(_forms(v, op), parts.count(v))
                   for v in sorted(set(parts))]
        for pick in itertools.product(*choices):
            out.append(_group(op, itertools.chain.from_iterable(pick)))
    return tuple(out)


def _all_forms(m: tuple) -> tuple[_Form, ...]:
    if sum(m) == 1:
        return _forms(m, "-")
    return _groups(m, "-") + _groups(m, "|")


def _render(form: _Form, names: dict | None = None) -> str:
    """Expression text; ``names`` maps a kind to an iterator of element names."""
    if not form.op:
        return form.kind if names is None else next(names[form.kind])
    parts = [_render(c, names) if not c.op else f"({_render(c, names)})"
             for c in form.children]
    return f" {form.op} ".join(parts)


def _element_names(counts: tuple) -> dict:
    return {kind: iter([kind] if n == 1 else [f"{kind}{i}" for i in range(1, n + 1)])
            for kind, n in zip(_KINDS, counts)}


def _network(form: _Form) -> Network:
    return Network(_render(form, _element_names(form.counts)))


def canonical_forms(springs: int, dampers: int, inerters: int) -> tuple[str, ...]:
    """All canonical structures with exactly these element counts, no pruning.

    Parameters
    ----------
    springs, dampers, inerters : int
        Number of elements of each kind (non-negative).

    Returns
    -------
    tuple of str
        Expressions with named elements (see the module notes), in generation order.

    Examples
    --------
    >>> from lti.catalogue import canonical_forms
    >>> canonical_forms(1, 1, 0)
    ('k - c', 'k | c')
    """
    m, _ = _request(springs, dampers, inerters, 1)
    if not any(m):
        return ()
    return tuple(_render(f, _element_names(f.counts)) for f in _all_forms(m))


_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|[-|()]")


def _parse(expression: str):
    """Nested form of a (validated) expression: a name, or ``(op, children)`` flattened."""
    tokens = _TOKEN.findall(expression)
    pos = 0

    def group():
        nonlocal pos
        parts, op = [operand()], None
        while pos < len(tokens) and tokens[pos] in "-|":
            op = tokens[pos]
            pos += 1
            parts.append(operand())
        if op is None:
            return parts[0]
        flat: list = []
        for p in parts:
            flat.extend(p[1] if isinstance(p, tuple) and p[0] == op else [p])
        return op, tuple(flat)

    def operand():
        nonlocal pos
        token = tokens[pos]
        pos += 1
        if token != "(":
            return token
        inner = group()
        pos += 1  # the closing parenthesis
        return inner

    return group()


def _from_nested(node) -> _Form:
    if isinstance(node, str):
        return _leaf(node[0])
    return _group(node[0], (_from_nested(p) for p in node[1]))


def _canonical_form(network: str | Network) -> _Form:
    return _from_nested(_parse(parse_network(network).expression))


def canonical_key(network: str | Network) -> str:
    """The canonical structure of a network with the element names dropped.

    Two networks have the same key iff they are the same up to commutativity and
    associativity of ``-`` and ``|`` and a renaming of elements of one kind.

    Parameters
    ----------
    network : str or Network
        The network, as an expression (e.g. ``"k | (b - c)"``) or a parsed
        :class:`~lti.network.Network`.

    Returns
    -------
    str
        The canonical expression with bare kind letters for names.

    Examples
    --------
    >>> from lti.catalogue import canonical_key
    >>> canonical_key("(b - k2) | c | k1")
    'k | c | (b - k)'
    """
    return _render(_canonical_form(network))


# ---------------------------------------------------------------------------------------
# pruning predicates


def same_kind_pair(network: str | Network) -> tuple[str, str] | None:
    """Step (a): two bare elements of one kind in one group, or None.

    Parameters
    ----------
    network : str or Network
        The network, as an expression (e.g. ``"k | (b - c)"``) or a parsed
        :class:`~lti.network.Network`.

    Returns
    -------
    tuple of (str, str) or None
        The names of the first such pair found, None if there is none.

    Examples
    --------
    >>> from lti.catalogue import same_kind_pair
    >>> same_kind_pair("k1 | (b - k2) | k3")
    ('k1', 'k3')
    """
    stack = [_parse(parse_network(network).expression)]
    while stack:
        node = stack.pop()
        if isinstance(node, str):
            continue
        seen: dict[str, str] = {}
        for part in node[1]:
            if not isinstance(part, str):
                stack.append(part)
            elif part[0] in seen:
                return seen[part[0]], part
            else:
                seen[part[0]] = part
    return None


def dissipates(network: str | Network) -> bool:
    """Step (c): whether the network has a damper (``Re Y(jw) > 0`` at some ``w``).

    Parameters
    ----------
    network : str or Network
        The network, as an expression (e.g. ``"k | (b - c)"``) or a parsed
        :class:`~lti.network.Network`.

    Returns
    -------
    bool
        True iff one of its elements is a damper.
    """
    return any(n[0] == "c" for n in parse_network(network).names)


# Physical value of one integer unit (the largest value is this times the integer range).
_FULL_SCALE = {"k": 50_000, "c": 5_000, "b": 500}
_S_SCALE = 10  # s = 10 s_hat makes k/s, c and b s scale alike: k_max/c_max = c_max/b_max


def _integer_range(n: int) -> int:
    """Integer range R for n elements: a coefficient of ``admittance_poly`` is a sum of at
    most 2^n products of n values, so R^n 2^n <= 2^50 keeps it exact in a float."""
    return max(2, min(1000, int(2 ** (50 / max(n, 1)) / 2)))


def _integer_values(network: Network, rng: np.random.Generator, trials: int) -> np.ndarray:
    """(trials, n) log-uniform integers in [1, R], R from :func:`_integer_range`."""
    top = _integer_range(len(network.names))
    raw = np.exp(rng.uniform(0.0, math.log(top), size=(trials, len(network.names))))
    return np.clip(np.rint(raw), 1, top)


def _exact_poly(network: Network, values: np.ndarray) -> tuple[list, list]:
    """Exact integer num/den (ascending) of ``Y_hat`` for each row of integer values."""
    num, den = network.admittance_poly(values)
    if max(np.abs(num).max(), np.abs(den).max()) >= 2.0**53:  # pragma: no cover - guarded
        raise RuntimeError(f"integer values too large for {network.expression!r}")
    return ([[int(x) for x in row] for row in num], [[int(x) for x in row] for row in den])


def has_static_stiffness(network: str | Network, *, trials: int = 3, seed: int = 0) -> bool:
    """Step (b): ``Y ~ k0/s`` with ``k0 > 0`` at ``s = 0`` for random positive values.

    Parameters
    ----------
    network : str or Network
        The network, as an expression (e.g. ``"k | (b - c)"``) or a parsed
        :class:`~lti.network.Network`.
    trials : int
        Random positive value sets, all of which must pass.
    seed : int
        Seed of the random values.

    Returns
    -------
    bool
        True iff the strut carries a static load for every value set tried.

    Examples
    --------
    >>> from lti.catalogue import has_static_stiffness
    >>> has_static_stiffness("k - c"), has_static_stiffness("k | (b - c)")
    (False, True)
    """
    net = parse_network(network)
    values = _integer_values(net, np.random.default_rng(seed), trials)
    num, den = net.admittance_poly(values)
    if den.shape[1] < 2:
        return False
    return bool(np.all(den[:, 0] == 0) and np.all(den[:, 1] > 0) and np.all(num[:, 0] > 0))


def _pmul(p: list, q: list) -> list:
    out = [0] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def _padd(p: list, q: list) -> list:
    n = max(len(p), len(q))
    return [(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(n)]


def _characteristic(num: list, den: list, top: int) -> list:
    """Quarter-car characteristic polynomial in ``s_hat`` (ascending, integers).

    ``Y(s) = g num(s_hat)/den(s_hat)`` with ``s = 10 s_hat`` and ``g = c_max/top``, so the
    strut's dynamic stiffness is ``s Y = 10 g s_hat num/den``.  Returns ``top`` times
    ``den (m_s m_u s^4 + m_s k_t s^2) + 10 g s_hat num ((m_s + m_u) s^2 + k_t)``, divided
    by ``s_hat`` when ``den(0) = 0`` (a static stiffness); otherwise the root at 0 stays
    (the body sinks) and the test fails.
    """
    ms, mu, kt = (QUARTER_CAR[k] for k in ("body_mass", "wheel_mass", "tire_stiffness"))
    w = _S_SCALE
    body = [0, 0, ms * kt * w**2, 0, ms * mu * w**4]
    load = [kt, 0, (ms + mu) * w**2]
    if den[0] == 0:
        den = den[1:]
    else:
        num = [0, *num]
    return _padd(_pmul([top * x for x in den], body),
                 _pmul([w * _FULL_SCALE["c"] * x for x in num], load))


def _routh_hurwitz(ascending: list) -> bool:
    """True iff every root of the real polynomial lies in the open left half-plane."""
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


def quarter_car_stable(network: str | Network, *, trials: int = 3, seed: int = 0) -> bool:
    """Step (d): the quarter car with this strut is asymptotically stable.

    True if, for at least one of ``trials`` random value sets, all closed-loop poles lie in
    the open left half-plane (exact Routh-Hurwitz; see the module notes).  Without a
    static stiffness (step b) the body has a pole at 0 and the answer is False.

    Parameters
    ----------
    network : str or Network
        The network, as an expression (e.g. ``"k | (b - c)"``) or a parsed
        :class:`~lti.network.Network`.
    trials : int
        Random positive value sets (integers scaled to the element ranges).
    seed : int
        Seed of the random values.

    Returns
    -------
    bool
        True iff one of the value sets makes the quarter car (:data:`QUARTER_CAR`)
        asymptotically stable.

    Examples
    --------
    >>> from lti.catalogue import quarter_car_stable
    >>> quarter_car_stable("k | (b - c)")
    True
    """
    net = parse_network(network)
    top = _integer_range(len(net.names))
    values = _integer_values(net, np.random.default_rng(seed), trials)
    nums, dens = _exact_poly(net, values)
    return any(_routh_hurwitz(_characteristic(n, d, top)) for n, d in zip(nums, dens))


# ---------------------------------------------------------------------------------------
# equal admittance (step e)

#: Evaluation points of the equal-admittance test, rad/s (scaled to the element ranges).
_TEST_POINTS = np.array([3.0j, 20.0j, 5.0 + 60.0j, 150.0 + 7.0j])
_EQUAL_RTOL = 1e-9


def _kind_permutations(names: tuple) -> np.ndarray:
    """Index arrays of all permutations of ``names`` that keep each kind in place."""
    groups = [[i for i, n in enumerate(names) if n[0] == kind] for kind in _KINDS]
    perms = []
    for pick in itertools.product(*(itertools.permutations(g) for g in groups)):
        perm = list(range(len(names)))
        for g, p in zip(groups, pick):
            for src, dst in zip(g, p):
                perm[src] = dst
        perms.append(perm)
    return np.array(perms, dtype=int)


def _values_by_name(names: tuple, rng_seed: int) -> dict:
    """A fixed random value per element name (the same for every network)."""
    out = {}
    for name in sorted(names):
        digest = sum((i + 1) * ord(ch) for i, ch in enumerate(name)) + 7919 * rng_seed
        u = np.random.default_rng(digest).uniform(0.0, 1.0)
        out[name] = _FULL_SCALE[name[0]] * 10.0 ** (-2.0 * u)
    return out


def _evaluate(network: Network, values: np.ndarray) -> np.ndarray:
    """``Y(s)`` at :data:`_TEST_POINTS` for each row of values, shape (rows, points)."""
    num, den = network.admittance_poly(values)
    powers = _TEST_POINTS[None, :] ** np.arange(max(num.shape[1], den.shape[1]))[:, None]
    return (num @ powers[: num.shape[1]]) / (den @ powers[: den.shape[1]])


def _signature(network: Network, seed: int) -> tuple:
    """Exact invariants under renaming: element counts and non-zero coefficient pattern."""
    values = np.array([[_values_by_name(network.names, seed)[n] for n in network.names]])
    num, den = network.admittance_poly(values)
    counts = tuple(sum(n[0] == k for n in network.names) for k in _KINDS)
    return counts, tuple(num[0] != 0), tuple(den[0] != 0)


def _fingerprints(network: Network, seed: int) -> np.ndarray:
    """``Y`` at the test points under every same-kind permutation, (perms, points)."""
    by_name = _values_by_name(network.names, seed)
    base = np.array([by_name[n] for n in network.names])
    return _evaluate(network, base[_kind_permutations(network.names)])


def _matches(fa: np.ndarray, fb: np.ndarray) -> bool:
    """Some permutation row of ``fb`` equals the identity row of ``fa``."""
    ref = fa[0]
    err = (np.abs(fb - ref[None, :]) / np.abs(ref)[None, :]).max(axis=1)
    return bool(err.min() <= _EQUAL_RTOL)


def same_admittance(a: str | Network, b: str | Network, *, seed: int = 0) -> bool:
    """Step (e): whether ``a`` and ``b`` have the same ``Y(s)`` up to same-kind renaming.

    Both networks are first renamed canonically (:func:`canonical_key` with the naming
    rule of the module notes), so their element names can differ.

    Parameters
    ----------
    a, b : str or Network
        The two networks (expressions or parsed).
    seed : int
        Seed of the fixed random element values of the numerical test.

    Returns
    -------
    bool
        True iff ``Y(s)`` agrees to a relative 1e-9 at four complex ``s`` for some
        same-kind renaming.

    Examples
    --------
    >>> from lti.catalogue import same_admittance
    >>> same_admittance("k1 | (b - k2 - c)", "(c - k - b) | k9")
    True
    """
    na, nb = (_network(_canonical_form(x)) for x in (a, b))
    if _signature(na, seed) != _signature(nb, seed):
        return False
    return _matches(_fingerprints(na, seed), _fingerprints(nb, seed))


def _classes(networks: list[Network], seed: int) -> list[list[Network]]:
    """Partition into equal-admittance classes (union-find within signature buckets)."""
    buckets: dict[tuple, list[int]] = {}
    for i, net in enumerate(networks):
        buckets.setdefault(_signature(net, seed), []).append(i)
    parent = list(range(len(networks)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for members in buckets.values():
        prints = [_fingerprints(networks[i], seed) for i in members]
        for x, y in itertools.combinations(range(len(members)), 2):
            if root(members[x]) != root(members[y]) and _matches(prints[x], prints[y]):
                parent[root(members[y])] = root(members[x])
    groups: dict[int, list[Network]] = {}
    for i, net in enumerate(networks):
        groups.setdefault(root(i), []).append(net)
    return list(groups.values())


def _representative(group: list[Network]) -> Network:
    return min(group, key=lambda n: (len(n.names), n.expression))


# ---------------------------------------------------------------------------------------
# the catalogue


@dataclass(frozen=True)
class Catalogue:
    """Surviving networks of :func:`enumerate_networks` and what each step removed.

    Attributes
    ----------
    networks : tuple of Network
        Survivors, canonical expressions, sorted by element count then expression.
    counts : mapping
        Step name (:data:`STEPS`, in order) -> number of networks left after that step.
    dropped : mapping
        Step name -> expressions removed by that step (``equal_admittance``: the merged
        ones).
    merged : mapping
        Expression merged in step (e) -> expression of its representative.
    request : tuple
        ``(springs, dampers, inerters, max_elements)``.
    """

    networks: tuple
    counts: Mapping[str, int] = field(hash=False)
    dropped: Mapping[str, tuple] = field(hash=False, repr=False)
    merged: Mapping[str, str] = field(hash=False, repr=False)
    request: tuple = ()

    def __len__(self) -> int:
        return len(self.networks)

    def __iter__(self) -> Iterator[Network]:
        return iter(self.networks)

    @property
    def expressions(self) -> tuple[str, ...]:
        """Expressions of the survivors."""
        return tuple(n.expression for n in self.networks)

    def find(self, network: str | Network) -> Network | None:
        """The surviving network with the same structure (up to renaming) as ``network``.

        Parameters
        ----------
        network : str or Network
            The network looked for (expression or parsed), any element names.

        Returns
        -------
        Network or None
            The survivor, or the representative it was merged into in step (e); None if
            it was pruned or is outside the request.

        Examples
        --------
        >>> from lti.catalogue import enumerate_networks
        >>> enumerate_networks(1, 1, 1, 3).find("c | k").expression
        'k | c'
        """
        key = canonical_key(network)
        for net in self.networks:
            if canonical_key(net) == key:
                return net
        for gone, kept in self.merged.items():
            if canonical_key(gone) == key:
                return self.find(kept)
        return None


def _prune(steps: dict, dropped: dict, name: str, networks: list, keep) -> list:
    kept = [n for n in networks if keep(n)]
    dropped[name] = tuple(n.expression for n in networks if not keep(n))
    steps[name] = len(kept)
    return kept


def enumerate_networks(springs: int = 2, dampers: int = 2, inerters: int = 2,
                       max_elements: int = 5, *, force: bool = False, trials: int = 3,
                       seed: int = 0) -> Catalogue:
    """Series-parallel strut networks with at most these element counts, pruned.

    Parameters
    ----------
    springs, dampers, inerters : int
        Largest number of elements of each kind (non-negative).
    max_elements : int
        Largest total number of elements (>= 1).
    force : bool
        Enumerate even if :func:`estimate_count` exceeds :data:`ESTIMATE_LIMIT` (which is
        judged from the count of the structures of fewer elements, a lower bound, as soon
        as that exceeds it).
    trials : int
        Random value sets of steps (b) and (d) (>= 1).
    seed : int
        Seed of the random values (non-negative).

    Returns
    -------
    Catalogue
        The survivors, and what each of the five steps (module notes) removed.

    Raises
    ------
    ValueError
        For a bad argument (the message names it, the rule and the value).
    lti.budget.BudgetExceeded
        If the count exceeds :data:`ESTIMATE_LIMIT` and ``force`` is false.

    Examples
    --------
    At most one element of each kind, three in all:

    >>> from lti.catalogue import enumerate_networks
    >>> cat = enumerate_networks(1, 1, 1, max_elements=3)
    >>> cat.expressions
    ('k | c', 'k | (b - c)', 'k | c | b')
    >>> dict(cat.counts)  # doctest: +NORMALIZE_WHITESPACE
    {'generated': 17, 'same_kind_merge': 17, 'static_stiffness': 5, 'dissipation': 3,
     'stability': 3, 'equal_admittance': 3}

    The default request (two of each kind, five in all) keeps 84 networks:

    >>> len(enumerate_networks())
    84
    """
    bound, max_elements = _request(springs, dampers, inerters, max_elements)
    trials = _count_arg("trials", trials, 1)
    seed = _count_arg("seed", seed)
    if not force:  # a lower bound first: counting every size of a huge request takes minutes
        count, n = _count_beyond(bound, max_elements, ESTIMATE_LIMIT)
        basis = "counted exactly" if n == max_elements else \
            f"at least: those of at most {n} elements, counted exactly"
        refuse(Estimate(f"springs={bound[0]}, dampers={bound[1]}, inerters={bound[2]}, "
                        f"max_elements={max_elements}", count, ESTIMATE_LIMIT,
                        unit="structures", basis=basis, verb="generate"),
               force, "lower a count")
    forms = [f for m in _multisets(bound, max_elements) for f in _all_forms(m)]
    steps: dict[str, int] = {"generated": len(forms)}
    dropped: dict[str, tuple] = {"generated": ()}
    nets = [_network(f) for f in forms]
    nets = _prune(steps, dropped, "same_kind_merge", nets, lambda n: same_kind_pair(n) is None)
    nets = _prune(steps, dropped, "static_stiffness", nets,
                  lambda n: has_static_stiffness(n, trials=trials, seed=seed))
    nets = _prune(steps, dropped, "dissipation", nets, dissipates)
    nets = _prune(steps, dropped, "stability", nets,
                  lambda n: quarter_car_stable(n, trials=trials, seed=seed))
    merged = {}
    survivors = []
    for group in _classes(nets, seed):
        rep = _representative(group)
        survivors.append(rep)
        merged.update({n.expression: rep.expression for n in group if n is not rep})
    survivors.sort(key=lambda n: (len(n.names), n.expression))
    steps["equal_admittance"] = len(survivors)
    dropped["equal_admittance"] = tuple(sorted(merged))
    return Catalogue(
        networks=tuple(survivors),
        counts=MappingProxyType(steps),
        dropped=MappingProxyType(dropped),
        merged=MappingProxyType(merged),
        request=(*bound, max_elements),
    )


# ---------------------------------------------------------------------------------------
# families: the same *set* of admittances with different values (reported, not merged)

#: Largest |log| coefficient mismatch of a successful family fit.
FAMILY_TOL = 1e-8
#: Decades each side of an element's full scale that a family fit may use.
_FAMILY_DECADES = 6.0


def _family_pattern(net: Network) -> tuple[np.ndarray, np.ndarray]:
    """Structurally non-zero coefficients of num and den (generic random values)."""
    values = np.array([[_values_by_name(net.names, 1)[n] for n in net.names]])
    num, den = net.admittance_poly(values)
    return num[0] != 0, den[0] != 0


def _log_coefficients(net: Network, x: np.ndarray, pattern) -> np.ndarray:
    """log of the non-zero coefficients of Y = num/den, normalised by den's leading one,
    for ``log(value/full scale) = x`` (rows)."""
    scale = np.array([_FULL_SCALE[n[0]] for n in net.names], dtype=float)
    num, den = net.admittance_poly(scale * np.exp(np.atleast_2d(x)))
    mn, md = pattern
    lead = den[:, -1:]
    if num.shape[1] != mn.size or den.shape[1] != md.size:  # a value left the generic set
        return np.full((num.shape[0], int(mn.sum() + md.sum()) - 1), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.log(np.hstack([num[:, mn], den[:, md][:, :-1]]) / lead)
    return out


def family_dimension(network: str | Network, *, seed: int = 0) -> int:
    """Number of independent parameters of the family ``{Y(s; v) : v > 0}``.

    The rank of the Jacobian of the normalised coefficients of ``Y`` with respect to the
    log values, at a random point (a value set of ``len(names)`` elements can realise a
    family of lower dimension: then some element is redundant).

    Parameters
    ----------
    network : str or Network
        The network, as an expression (e.g. ``"k | (b - c)"``) or a parsed
        :class:`~lti.network.Network`.
    seed : int
        Seed of the random point.

    Returns
    -------
    int
        The numerical rank of the Jacobian (relative tolerance 1e-6).

    Examples
    --------
    >>> from lti.catalogue import family_dimension
    >>> family_dimension("k1 | (k2 - c)"), family_dimension("k | c | b")
    (3, 3)
    """
    net = parse_network(network)
    pattern = _family_pattern(net)
    x0 = np.random.default_rng(seed).uniform(-2.0, 0.0, len(net.names))
    h = 1e-6
    f0 = _log_coefficients(net, x0, pattern)[0]
    jac = np.column_stack([(_log_coefficients(net, x0 + h * e, pattern)[0] - f0) / h
                           for e in np.eye(len(net.names))])
    sv = np.linalg.svd(jac, compute_uv=False)
    return int(np.sum(sv > 1e-6 * sv[0])) if sv.size else 0


def _family_key(net: Network, seed: int) -> tuple:
    mn, md = _family_pattern(net)
    return tuple(mn), tuple(md), family_dimension(net, seed=seed)


def _realisable(target: np.ndarray, net: Network, pattern, rng, starts: int,
                iterations: int = 60) -> bool:
    """Whether some values of ``net`` give the normalised coefficients ``target``.

    Levenberg-Marquardt in log values, batched over ``starts`` random starts (one
    admittance evaluation per iteration for all starts and their finite differences),
    at most ``iterations`` (a match converges in 10-40: measured on the default catalogue),
    values kept within :data:`_FAMILY_DECADES` of full scale.
    """
    n = len(net.names)
    h = 1e-7
    x = rng.uniform(-2.0, 0.0, (starts, n))
    lam = np.full(starts, 1e-3)

    def evaluate(x):
        rows = np.concatenate([x[:, None, :], x[:, None, :] + h * np.eye(n)[None]], axis=1)
        f = _log_coefficients(net, rows.reshape(-1, n), pattern).reshape(starts, n + 1, -1)
        r = f[:, 0] - target
        return r, np.swapaxes((f[:, 1:] - f[:, :1]) / h, 1, 2)

    r, jac = evaluate(x)
    cost = np.where(np.all(np.isfinite(r), axis=1), np.sum(r**2, axis=1), np.inf)
    for _ in range(iterations):
        if np.any(np.max(np.abs(r), axis=1) < FAMILY_TOL):
            return True
        jac = np.where(np.isfinite(jac), jac, 0.0)
        g = np.einsum("smn,sm->sn", jac, np.where(np.isfinite(r), r, 0.0))
        H = np.einsum("smn,smk->snk", jac, jac)
        diag = np.einsum("snn->sn", H) + 1e-12
        step = -np.linalg.solve(H + (lam[:, None] * diag)[:, :, None] * np.eye(n), g[..., None])
        trial = np.clip(x + step[..., 0], -_FAMILY_DECADES, _FAMILY_DECADES)
        r_new, jac_new = evaluate(trial)
        cost_new = np.where(np.all(np.isfinite(r_new), axis=1), np.sum(r_new**2, axis=1),
                            np.inf)
        better = cost_new < cost
        x[better], r[better], jac[better], cost[better] = (trial[better], r_new[better],
                                                           jac_new[better], cost_new[better])
        lam = np.where(better, lam / 3.0, np.minimum(lam * 4.0, 1e12))
    return bool(np.any(np.max(np.abs(r), axis=1) < FAMILY_TOL))


def _inside(a: Network, b: Network, pa, pb, seed: int, samples: int, starts: int) -> bool:
    """Every one of ``samples`` random admittances of ``a`` is realised by ``b``."""
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        target = _log_coefficients(a, rng.uniform(-2.0, 0.0, len(a.names)), pa)[0]
        if not _realisable(target, b, pb, rng, starts):
            return False
    return True


def same_family(a: str | Network, b: str | Network, *, samples: int = 3, starts: int = 8,
                seed: int = 0) -> bool:
    """Whether ``a`` and ``b`` realise the same *set* of admittances with positive values.

    Numerical: both must have the same generic pattern of non-zero coefficients of
    ``Y = num/den`` and the same :func:`family_dimension`; then each of ``samples``
    random admittances of ``a`` (values log-uniform over two decades below each kind's
    full scale) must be matched by ``b`` to :data:`FAMILY_TOL` in the log of every
    normalised coefficient (least squares in log values from ``starts`` random starts,
    values within six decades of full scale), and the other way round.  Equal admittances
    (step e) are the special case of the same values.

    Parameters
    ----------
    a, b : str or Network
        The two networks (expressions or parsed).
    samples : int
        Random admittances of each network that the other must realise.
    starts : int
        Random starts of each fit.
    seed : int
        Seed of the samples and the starts.

    Returns
    -------
    bool
        True iff each network realises the other's samples.

    Examples
    --------
    >>> from lti.catalogue import same_family
    >>> same_family("k1 | (k2 - c)", "k1 - (k2 | c)")
    True
    """
    na, nb = parse_network(a), parse_network(b)
    if _family_key(na, seed) != _family_key(nb, seed):
        return False
    pa, pb = _family_pattern(na), _family_pattern(nb)
    return (_inside(na, nb, pa, pb, seed, samples, starts)
            and _inside(nb, na, pb, pa, seed + 1, samples, starts))


def family_classes(networks: Iterable[str | Network], *, samples: int = 3, starts: int = 8,
                   seed: int = 0) -> list[tuple[Network, ...]]:
    """Partition networks into classes that realise the same family (:func:`same_family`).

    Only networks with the same coefficient pattern and dimension are compared (buckets),
    each against the first member of every class found so far in its bucket.  Classes
    keep the input order; the list is sorted by its first members' input order.

    Decision (module notes, :mod:`lti.search`): families are *counted and reported, not
    merged*.  With bounded element values two members of one family reach different
    parts of it (``k1 | (k2 - c)`` has a static stiffness ``k1 >= 10 kN/m``, ``k1 - (k2 |
    c)`` one of ``k1 k2/(k1 + k2)``, which can be softer), so the search tunes both.

    Parameters
    ----------
    networks : iterable of str or Network
        The networks (expressions or parsed).
    samples, starts, seed : int
        As for :func:`same_family`.

    Returns
    -------
    list of tuple of Network
        The classes, each in input order, sorted by their first members' input order.

    Examples
    --------
    >>> from lti.catalogue import family_classes
    >>> [[n.expression for n in c] for c in family_classes(["k1 | (k2 - c)", "k | c",
    ...                                                      "k1 - (k2 | c)"])]
    [['k1 | (k2 - c)', 'k1 - (k2 | c)'], ['k | c']]
    """
    nets = [parse_network(n) for n in networks]
    buckets: dict[tuple, list[list[Network]]] = {}
    order = {}
    for i, net in enumerate(nets):
        order[net.expression] = i
        classes = buckets.setdefault(_family_key(net, seed), [])
        for cls in classes:
            if same_family(cls[0], net, samples=samples, starts=starts, seed=seed):
                cls.append(net)
                break
        else:
            classes.append([net])
    out = [tuple(c) for cs in buckets.values() for c in cs]
    return sorted(out, key=lambda c: order[c[0].expression])
