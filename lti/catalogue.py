"""Enumeration of series-parallel strut networks for a catalogue search.

:func:`enumerate_networks` lists every series-parallel one-port network made of at most
``springs`` springs, ``dampers`` dampers and ``inerters`` inerters (and at most
``max_elements`` elements in all), each structure once, and prunes the list in three counted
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

Two checks that were pruning steps, but removed nothing, are tests now
(``tests/test_catalogue.py``), on every network of the default request and of
``(3, 3, 3, 5)``:

* The quarter car (345 kg body, 40 kg wheel, 200 kN/m tyre) with any survivor is
  asymptotically stable for random positive values (exact Routh-Hurwitz).  A
  positive-valued network is passive, so the quarter car is at least marginally stable;
  an undamped mode needs every damper at rest, i.e. its branch blocked by an
  anti-resonance or shorted by a resonance at exactly a natural frequency of the rest of
  the system, which no series-parallel structure forces for all values (only tuned values
  do, e.g. two inerter-spring branches at one frequency: a set of measure zero).
* No two survivors have the same ``Y(s)`` for all values up to a renaming of elements of
  one kind: the count of distinct admittances of all labelled networks of each element
  multiset (an independent counter, exact rational arithmetic) equals the number of
  canonical structures.  Equal *functions*, not equal *sets of functions*: ``k1 | (k2 - c)``
  and ``k1 - (k2 | c)`` realise the same set of admittances with different values, and
  both are kept, since bounded element values reach different parts of it.

Size limit
----------
With ``on_estimate``, :func:`enumerate_networks` reports the structure count
(:func:`estimate_count`, against :data:`ESTIMATE_LIMIT`) before it enumerates; the caller
may refuse there (the command line does beyond the limit, unless forced).  Beyond
:data:`MAX_STRUCTURES` a request is always refused (:class:`TooManyStructures`, a memory
guard): its structures alone would take minutes and gigabytes.  Both are judged from a
lower bound computed first (the count of fewer elements), in milliseconds, before
anything is enumerated.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import cache
from types import MappingProxyType

import numpy as np

from .budget import Estimate
from .errors import InputError
from .network import Element, Network, fold, parse_network

__all__ = [
    "Catalogue",
    "ESTIMATE_LIMIT",
    "MAX_STRUCTURES",
    "TooManyStructures",
    "STEPS",
    "canonical_forms",
    "canonical_key",
    "dissipates",
    "enumerate_networks",
    "estimate_count",
    "has_static_stiffness",
    "same_kind_pair",
]

#: Step names, in order, as keys of :attr:`Catalogue.counts`.
STEPS = (
    "generated",
    "same_kind_merge",
    "static_stiffness",
    "dissipation",
)

#: The limit of the estimate :func:`enumerate_networks` reports (the command line refuses
#: beyond it without ``--force``).  Enumeration costs about
#: 0.4 ms per structure: (2, 2, 2, 6) has 1 923 (under 1 s), (3, 3, 3, 7) 42 573 (about
#: 20 s); the limit is about a minute.  One more element multiplies the count by 4-5.
ESTIMATE_LIMIT = 100_000
#: Largest structure count ever enumerated (a memory guard): about 2.5 KB and 0.3 ms per
#: structure, so 500 000 take some 1.2 GB and 2-3 minutes ((4, 4, 4, 8), 471 213, fits).
MAX_STRUCTURES = 500_000

_KINDS = ("k", "c", "b")
_LEAF_ORDER = {"|": {"k": 0, "c": 1, "b": 2}, "-": {"b": 0, "k": 1, "c": 2}}
_OPCODE = {"-": 0, "|": 1}
_OTHER = {"-": "|", "|": "-"}


# ---------------------------------------------------------------------------------------
# arguments


def _count_arg(name: str, value: object, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        rule = "a non-negative integer" if minimum == 0 else f"an integer >= {minimum}"
        raise InputError(f"{name} must be {rule}, got {value!r}")
    if value < minimum:
        rule = "non-negative" if minimum == 0 else f">= {minimum}"
        raise InputError(f"{name} must be {rule}, got {value!r}")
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


class TooManyStructures(InputError):
    """A request of more than :data:`MAX_STRUCTURES` structures: always refused.

    Parameters
    ----------
    request : str
        The request, e.g. ``"springs=40, dampers=40, inerters=40, max_elements=40"``.
    count : int
        Its structure count, or a lower bound of it (see ``basis``).
    basis : str
        How ``count`` was found, e.g. ``"counted exactly"``.
    """

    def __init__(self, request: str, count: int, basis: str):
        self.request, self.count, self.basis = request, count, basis
        super().__init__(f"{request} would generate {count} structures ({basis}); at most "
                         f"MAX_STRUCTURES = {MAX_STRUCTURES}, whatever the estimate's limit: "
                         "lower a count")


def _refuse_beyond_ceiling(bound: tuple[int, int, int], max_elements: int) -> None:
    """Raise :class:`TooManyStructures` if the request has more than
    :data:`MAX_STRUCTURES` structures (judged from the lower bound of
    :func:`_count_beyond`), always."""
    count, n = _count_beyond(bound, max_elements, MAX_STRUCTURES)
    if count <= MAX_STRUCTURES:
        return
    basis = "counted exactly" if n == max_elements else \
        f"at least: those of at most {n} elements, counted exactly"
    raise TooManyStructures(f"springs={bound[0]}, dampers={bound[1]}, inerters={bound[2]}, "
                            f"max_elements={max_elements}", count, basis)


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


def _canonical_form(network: str | Network) -> _Form:
    """The canonical form of a network, from :class:`~lti.network.Network`'s parse tree
    (whose groups of one operator are already flattened)."""
    return fold(parse_network(network).tree, lambda e: _leaf(e.kind),
                lambda parts: _group("-", parts), lambda parts: _group("|", parts))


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
    stack: list = [parse_network(network).tree]  # Element, Series or Parallel nodes
    while stack:
        node = stack.pop()
        if isinstance(node, Element):
            continue
        seen: dict[str, str] = {}
        for part in node.parts:
            if not isinstance(part, Element):
                stack.append(part)
            elif part.kind in seen:
                return seen[part.kind], part.name
            else:
                seen[part.kind] = part.name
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


def _integer_range(n: int) -> int:
    """Integer range R for n elements: a coefficient of ``admittance_poly`` is a sum of at
    most 2^n products of n values, so R^n 2^n <= 2^50 keeps it exact in a float."""
    return max(2, min(1000, int(2 ** (50 / max(n, 1)) / 2)))


def _integer_values(network: Network, rng: np.random.Generator, trials: int) -> np.ndarray:
    """(trials, n) log-uniform integers in [1, R], R from :func:`_integer_range`."""
    top = _integer_range(len(network.names))
    raw = np.exp(rng.uniform(0.0, math.log(top), size=(trials, len(network.names))))
    return np.clip(np.rint(raw), 1, top)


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
        Step name -> expressions removed by that step.
    request : tuple
        ``(springs, dampers, inerters, max_elements)``.
    """

    networks: tuple
    counts: Mapping[str, int] = field(hash=False)
    dropped: Mapping[str, tuple] = field(hash=False, repr=False)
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
            The survivor, or None if it was pruned or is outside the request.

        Examples
        --------
        >>> from lti.catalogue import enumerate_networks
        >>> enumerate_networks(1, 1, 1, 3).find("c | k").expression
        'k | c'
        """
        key = canonical_key(network)
        return next((net for net in self.networks if canonical_key(net) == key), None)


def _prune(steps: dict, dropped: dict, name: str, networks: list, keep) -> list:
    kept = [n for n in networks if keep(n)]
    dropped[name] = tuple(n.expression for n in networks if not keep(n))
    steps[name] = len(kept)
    return kept


def enumerate_networks(springs: int = 2, dampers: int = 2, inerters: int = 2,
                       max_elements: int = 5, *,
                       on_estimate: Callable[[Estimate], object] | None = None,
                       trials: int = 3, seed: int = 0) -> Catalogue:
    """Series-parallel strut networks with at most these element counts, pruned.

    Parameters
    ----------
    springs, dampers, inerters : int
        Largest number of elements of each kind (non-negative).
    max_elements : int
        Largest total number of elements (>= 1).
    on_estimate : callable, optional
        Called with the structure count (an :class:`lti.budget.Estimate` against
        :data:`ESTIMATE_LIMIT`, in ``"structures"``) before anything is enumerated; it may
        raise to refuse (``lti.app.policy.refuser``).  Beyond the limit the count is a
        lower bound (that of fewer elements: counting every size of a huge request takes
        minutes), as its ``basis`` says.
    trials : int
        Random value sets of step (b) (>= 1).
    seed : int
        Seed of the random values (non-negative).

    Returns
    -------
    Catalogue
        The survivors, and what each of the three steps (module notes) removed.

    Raises
    ------
    ValueError
        For a bad argument (the message names it, the rule and the value).
    TooManyStructures
        If the count exceeds :data:`MAX_STRUCTURES`.

    Examples
    --------
    At most one element of each kind, three in all:

    >>> from lti.catalogue import enumerate_networks
    >>> cat = enumerate_networks(1, 1, 1, max_elements=3)
    >>> cat.expressions
    ('k | c', 'k | (b - c)', 'k | c | b')
    >>> dict(cat.counts)  # doctest: +NORMALIZE_WHITESPACE
    {'generated': 17, 'same_kind_merge': 17, 'static_stiffness': 5, 'dissipation': 3}

    The default request (two of each kind, five in all) keeps 84 networks:

    >>> len(enumerate_networks())
    84
    """
    bound, max_elements = _request(springs, dampers, inerters, max_elements)
    trials = _count_arg("trials", trials, 1)
    seed = _count_arg("seed", seed)
    _refuse_beyond_ceiling(bound, max_elements)
    if on_estimate is not None:  # a lower bound first: counting a huge request takes minutes
        count, n = _count_beyond(bound, max_elements, ESTIMATE_LIMIT)
        basis = "counted exactly" if n == max_elements else \
            f"at least: those of at most {n} elements, counted exactly"
        on_estimate(Estimate(f"springs={bound[0]}, dampers={bound[1]}, inerters={bound[2]}, "
                             f"max_elements={max_elements}", count, ESTIMATE_LIMIT,
                             unit="structures", basis=basis, verb="generate"))
    forms = [f for m in _multisets(bound, max_elements) for f in _all_forms(m)]
    steps: dict[str, int] = {"generated": len(forms)}
    dropped: dict[str, tuple] = {"generated": ()}
    nets = [_network(f) for f in forms]
    nets = _prune(steps, dropped, "same_kind_merge", nets, lambda n: same_kind_pair(n) is None)
    nets = _prune(steps, dropped, "static_stiffness", nets,
                  lambda n: has_static_stiffness(n, trials=trials, seed=seed))
    nets = _prune(steps, dropped, "dissipation", nets, dissipates)
    return Catalogue(
        networks=tuple(sorted(nets, key=lambda n: (len(n.names), n.expression))),
        counts=MappingProxyType(steps),
        dropped=MappingProxyType(dropped),
        request=(*bound, max_elements),
    )
