"""How good can any suspension be: the ladder of limits (issue 26), ``halfcar bounds``.

For one scenario and objective the ladder has

* **the active limit** (:func:`lti.active.active_limit`): the best linear full-state
  feedback at the struts; rigorous under independent inputs, the no-preview benchmark under
  the wheelbase delay; reported alone and beside a passive spring of the passive optimum's
  static stiffness (the fair comparison);
* **the best positive-real strut of each McMillan degree**
  (:func:`lti.passive.admittance_search`: the best found by a multi-start local search,
  certified positive real), each degree's search started from the previous degree's
  optimum as well, so the ladder cannot go up;
* **its realisation** as a network of springs, dampers and inerters (:func:`realize_strut`):
  degree 1 is ``k | c``; degree 2 has a closed form
  (:func:`lti.positive_real.realize_degree2`, catalogue networks); above, network synthesis
  (:func:`lti.synthesis.realize`: Foster removals, Bott-Duffin where a minimum function is
  left), with the elements it does not need dropped, and the catalogue's smaller networks
  matched by their admittances (:func:`match_network`).  Each realisation is re-checked
  with :func:`lti.assessment.evaluate` (``halfcar check``'s J, static stiffness and sag),
  and its element values against the catalogue's ranges
  (:func:`lti.problem.default_bounds`): the positive-real class has no element bounds;
  a rung with elements beyond them also gives its network tuned within them (PSO).

Units: SI (N/m, N s/m, kg).
"""

from __future__ import annotations

import math
import re
import shlex
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from .active import ActiveLimit, active_limit
from .errors import InputError, InputTypeError
from .fitness import Objective, WeightsSpec, as_objective
from .network import Element, Network, fold, parse_network
from .passive import MAX_DEGREE, Admittance, AdmittanceSearch, admittance_search, objective_rows
from .positive_real import realize_degree2
from .problem import STATIC_STIFFNESS, default_bounds, static_stiffness_constraints
from .rendering import Result, inputs
from .scenario import Scenario
from .suspension import Suspension

__all__ = ["Bounds", "PassiveRung", "bounds", "degree_of", "match_network", "realize_strut",
           "simplify",
           "DEGREES", "MATCH_TOL"]

#: The McMillan degrees of the ladder by default.
DEGREES = (1, 2, 3, 4)
#: Largest relative admittance error at 50 frequencies of a realisation or a match.
MATCH_TOL = 1e-9
_FREQS = np.logspace(-1, 3.5, 50)  # rad/s: below the body modes to past the wheel hop


def _rel_error(net: Network, values: Mapping[str, float], y: Admittance) -> float:
    num, den = net.admittance_poly(np.array([[values[n] for n in net.names]]))
    s = 1j * _FREQS
    P = np.polynomial.polynomial
    yn = P.polyval(s, num[0]) / P.polyval(s, den[0])
    yt = y(s)
    return float(np.max(np.abs(yn - yt) / np.abs(yt)))


def match_network(y: Admittance, network: Network | str, *, starts: int = 6,
                  seed: int = 0) -> dict[str, float] | None:
    """Element values of ``network`` whose admittance is ``y``, or None.

    A least-squares fit on the elements' logarithms of the admittance at 50 frequencies
    (0.1-3000 rad/s), from seeded random starts; a match is one within :data:`MATCH_TOL`.

    Parameters
    ----------
    y : Admittance
        The admittance to realise (N s/m).
    network : Network or str
        The candidate network.
    starts : int, default 6
        Random starts (log-uniform over the catalogue's ranges).
    seed : int, default 0
        Their seed.

    Returns
    -------
    dict of str to float or None
        The values (N/m, N s/m, kg) of a match, None when none was found.
    """
    from scipy.optimize import least_squares  # lazy: heavy

    net = parse_network(network)
    s = 1j * _FREQS
    yt = y(s)
    rng = np.random.default_rng(seed)
    lo = np.log([{"k": 1e2, "c": 1e1, "b": 1e-1}[n[0]] for n in net.names])
    hi = np.log([{"k": 1e7, "c": 1e5, "b": 1e4}[n[0]] for n in net.names])
    P = np.polynomial.polynomial

    def resid(u):
        num, den = net.admittance_poly(np.exp(u)[None])
        r = (P.polyval(s, num[0]) / P.polyval(s, den[0]) - yt) / np.abs(yt)
        return np.concatenate([r.real, r.imag])

    if degree_of(net) != y.degree:
        return None
    for _ in range(starts):
        try:
            with np.errstate(all="ignore"):
                res = least_squares(resid, rng.uniform(lo, hi), bounds=(lo - 5, hi + 5),
                                    xtol=1e-15, ftol=1e-15, gtol=1e-15,
                                    max_nfev=400 * len(net.names))
        except ValueError:  # the residual overflowed on the way
            continue
        values = dict(zip(net.names, np.exp(res.x).tolist()))
        if _rel_error(net, values, y) <= MATCH_TOL:
            return values
    return None


def degree_of(network: Network | str) -> int:
    """The McMillan degree of a network's admittance at generic values.

    Parameters
    ----------
    network : Network or str
        The network.

    Returns
    -------
    int
        The degree of its polynomials with every element 1.7 times its predecessor's value
        (generic: no cancellation).
    """
    net = parse_network(network)
    num, den = net.admittance_poly(1.7 ** np.arange(1, len(net.names) + 1)[None])
    return max(num.shape[1], den.shape[1]) - 1


def realize_strut(y: Admittance, catalogue: Sequence[Network | str] = (), *,
                  seed: int = 0) -> tuple[str, dict[str, float], str]:
    """A network of springs, dampers and inerters with the admittance ``y``.

    Degree 1 is ``k | c``, degree 2 the closed form of
    :func:`lti.positive_real.realize_degree2`.  Above, network synthesis
    (:func:`lti.synthesis.realize`: Foster removals, Bott-Duffin where needed), simplified
    (:func:`simplify`); then the networks of ``catalogue`` with fewer elements are tried by
    matching admittances (:func:`match_network`), the smallest first.

    Parameters
    ----------
    y : Admittance
        Positive real, with a pole at ``s = 0``.
    catalogue : sequence of Network or str
        The catalogue's networks: a realisation that is one of them (by
        :func:`lti.catalogue.canonical_key`) or matches one is said to be the catalogue's.
    seed : int, default 0
        Seed of the matching's starts.

    Returns
    -------
    network : str
    values : dict of str to float
        Element values, N/m, N s/m, kg.
    how : str
        ``"closed form"``, ``"catalogue"`` or ``"synthesis"``.

    Raises
    ------
    ValueError
        When no realisation reproduces ``y`` within :data:`MATCH_TOL`.
    """
    from .catalogue import canonical_key  # lazy: the enumeration's module
    from .synthesis import realize  # lazy: mpmath

    if y.degree == 1:
        return "k | c", {"k": y.num[0] / y.den[1], "c": y.num[1] / y.den[1]}, "closed form"
    if y.degree == 2:
        return (*simplify(y, *realize_degree2(y.num, y.den)), "closed form")
    expr, values = simplify(y, *realize(list(y.num), list(y.den), tol=MATCH_TOL))
    keys = {canonical_key(n) for n in catalogue}
    if canonical_key(expr) in keys:
        return expr, values, "catalogue"
    size = len(parse_network(expr).names)
    for net in sorted((parse_network(n) for n in catalogue), key=lambda n: len(n.names)):
        if len(net.names) < size:
            found = match_network(y, net, seed=seed, starts=2)
            if found is not None:
                return net.expression, found, "catalogue"
    return expr, values, "synthesis"


@dataclass(frozen=True)
class PassiveRung:
    """One degree's rung of the ladder: the best PR strut found and its realisation.

    Attributes
    ----------
    search : AdmittanceSearch
        The search's optimum (J, admittances, certificate).
    network : str or None
        The realisation's network (both struts); None when the two optima have none in
        common (:attr:`how` says so).
    front, rear : dict of str to float
        Its element values, N/m, N s/m, kg (``rear`` None on a quarter car).
    how : str
        How it was realised (:func:`realize_strut`), or why it was not, or why it was not
        checked.
    J_check : float or None
        The realisation's J by :func:`lti.assessment.evaluate` (``halfcar check``); None
        when it was not realised or not checked.
    static : dict
        Per strut: the static stiffness (N/m) and the sag (m) of the check.
    out_of_range : tuple of str
        Elements outside the catalogue's ranges (:func:`lti.problem.default_bounds`).
    within_ranges : dict or None
        With elements out of range: the same network tuned by PSO within the catalogue's
        ranges (:func:`lti.swarm.optimize`), ``{"J", "front", "rear"}``.
    seconds : float
        Wall time of the rung (search and realisation), s.
    """

    search: AdmittanceSearch
    network: str | None
    front: dict
    rear: dict | None
    how: str
    J_check: float | None
    static: dict
    out_of_range: tuple
    within_ranges: dict | None
    seconds: float

    @property
    def elements(self) -> int:
        """Elements per strut of the realisation (0 without one)."""
        return 0 if self.network is None else len(parse_network(self.network).names)

    def check_command(self, options: Sequence[str] = (), car: str = "half") -> str:
        """The ``halfcar check`` command line that reproduces :attr:`J_check`.

        Parameters
        ----------
        options : sequence of str
            The scenario's and objective's option tokens, appended.
        car : {"half", "quarter"}, default "half"
            The vehicle model: a quarter car's line has its one strut's values.

        Returns
        -------
        str
            Shell-quoted, the values at full precision.
        """
        def vals(v):
            return ",".join(f"{k}={x!r}" for k, x in v.items())
        rear = ["--rear", vals(self.rear)] if car != "quarter" and self.rear is not None else []
        return shlex.join(["halfcar", "check", "--layout", str(self.network), "--front",
                           vals(self.front), *rear, *options])

    def to_dict(self) -> dict:
        """The rung as JSON.

        Returns
        -------
        dict
            ``degree``, ``J``, ``network``, ``front``, ``rear`` (the issue's fields), then
            ``elements``, ``realised_by``, ``J_check``, ``certified_positive_real``,
            ``family``, ``admittance``, ``static``, the catalogue ranges' fields,
            ``starts``, ``evaluations`` and ``seconds``.
        """
        s = self.search
        return {"degree": s.degree, "J": s.J, "network": self.network, "front": self.front,
                "rear": self.rear, "elements": self.elements, "realised_by": self.how,
                "J_check": self.J_check, "certified_positive_real": s.certified,
                "family": s.family, "admittance": {"front": s.front.to_dict(),
                                                   "rear": s.rear.to_dict()
                                                   if self.rear is not None else None},
                "static": self.static, "out_of_catalogue_ranges": list(self.out_of_range),
                "within_catalogue_ranges": self.within_ranges,
                "starts": s.starts, "evaluations": s.evaluations, "seconds": self.seconds}


@dataclass(frozen=True, repr=False, eq=False)
class Bounds(Result):
    """The ladder of :func:`bounds`.

    Attributes
    ----------
    active : ActiveLimit
        The active limit (actuators alone).
    active_spring : ActiveLimit
        The active limit beside a passive spring of the best passive rung's static
        stiffness.
    passive : tuple of PassiveRung
        One per degree, ascending.
    scenario : Scenario
        Where it was computed.
    objective : Objective
        J's weights and travel condition.
    check_options : tuple of str, optional
        The options a re-check command needs besides the design; by default the scenario's
        and the objective's (:func:`lti.search.check_command`'s).
    seconds : dict of str to float
        Wall time per rung, s (``"active"``, ``"degree 1"``, ...).
    baseline_breaks : tuple of str
        The constraints the baseline breaks (J is relative to it all the same).
    settings : dict
        ``degrees``, ``starts``, ``seed`` and ``stiffness`` (N/m) of the search.
    """

    active: ActiveLimit
    active_spring: ActiveLimit
    passive: tuple
    scenario: Scenario
    objective: Objective
    check_options: tuple | None = None
    seconds: dict = field(default_factory=dict)
    baseline_breaks: tuple = ()
    settings: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The ladder as JSON.

        Returns
        -------
        dict
            ``active`` (``J``, ``bound``, forces, powers), ``active_with_spring``,
            ``passive`` (one entry per degree, :meth:`PassiveRung.to_dict`), ``seconds``
            and ``inputs``.
        """
        return {"active": self.active.to_dict(), "active_with_spring":
                self.active_spring.to_dict(),
                "passive": [r.to_dict() for r in self.passive], "seconds": dict(self.seconds),
                "baseline_breaks": list(self.baseline_breaks),
                "inputs": inputs("bounds", scenario=self.scenario,
                                 weights=dict(self.active.weights),
                                 baseline=self.active.baseline_name, **self.settings)}

    def __str__(self) -> str:
        from .search import scenario_check_options, vehicle_file_note  # lazy: the search's

        a = self.active
        opts = (scenario_check_options(self.scenario, self.objective) if self.check_options is None
                else self.check_options)
        lines = [f"How good can any suspension be? J normalised so {a.baseline_name} = 1",
                 f"{'rung':<34}{'J':>8}  network",
                 f"{'active, ' + a.bound:<34}{a.J:>8.4f}  full state feedback"
                 f" (RMS forces {', '.join(f'{f:.0f}' for f in a.forces)} N)",
                 f"{'active beside the springs':<34}{self.active_spring.J:>8.4f}  k0 "
                 + ", ".join(f"{k:.4g}" for k in self.active_spring.stiffness) + " N/m"]
        for r in self.passive:
            s = r.search
            what = (f"{r.network} ({r.elements} elements, {r.how})" if r.network is not None
                    else r.how)
            lines.append(f"{f'passive, degree {s.degree}':<34}{s.J:>8.4f}  {what}")
        lines.append("passive J: the best found by a multi-start local search at each degree "
                     "(certified positive real), not a global optimum")
        beat = [r.search.degree for r in self.passive if r.search.J < a.J]
        if beat and a.bound != "rigorous":
            lines.append(f"degree {', '.join(map(str, beat))} beats the no-preview active "
                         "benchmark: under the wheelbase delay that benchmark is an achievable "
                         "active J, not a limit")
        if self.baseline_breaks:
            lines.append(f"the baseline {a.baseline_name} breaks "
                         f"{', '.join(self.baseline_breaks)} (J is relative to it all the same)")
        for r in self.passive:
            if r.out_of_range:
                within = r.within_ranges or {}
                tail = (f"within them the network's best is J {within['J']:.4f} (PSO)"
                        if within.get("J") is not None else
                        f"no tuning within them: {within.get('reason', '')}")
                lines.append(f"degree {r.search.degree}: outside the catalogue's ranges: "
                             + ", ".join(r.out_of_range) + "; " + tail)
                if within.get("J") is not None:
                    inside = replace(r, front=within["front"], rear=within["rear"])
                    lines.append(f"re-check degree {r.search.degree} within the ranges (J "
                                 f"{within['J']:.4f}): "
                                 + inside.check_command(opts, self.scenario.car))
            if r.J_check is not None:
                lines.append(f"re-check degree {r.search.degree} (J {r.J_check:.4f}): "
                             + r.check_command(opts, self.scenario.car))
        shown = any(ln.startswith("re-check") for ln in lines)
        return "\n".join(lines + (vehicle_file_note(opts, self.scenario) if shown else []))


def _out_of_range(network: str, front: dict, rear: dict) -> tuple:
    lo, hi = default_bounds(network)
    net = parse_network(network)
    return tuple(f"{axle} {n} = {vals[n]:.4g} (range {lo[j]:.4g}-{hi[j]:.4g})"
                 for axle, vals in (("front", front), ("rear", rear))
                 for j, n in enumerate(net.names) if not lo[j] <= vals[n] <= hi[j])


def _without(network: Network, drop: str) -> str | None:
    """The expression of ``network`` without the element ``drop`` (None if it is alone)."""
    def leaf(e: Element):
        return None if e.name == drop else (e.name, True)

    def group(op):
        def join(parts):
            kept = [p for p in parts if p is not None]
            if not kept:
                return None
            if len(kept) == 1:
                return kept[0]
            return (f" {op} ".join(t if bare else f"({t})" for t, bare in kept), False)
        return join

    out = fold(network.tree, leaf, group("-"), group("|"))
    return None if out is None else out[0]


def _renamed(network: str, values: dict) -> tuple[str, dict]:
    """Elements renamed in order of appearance: ``k1, k2 ...``, a kind's only one bare."""
    net = parse_network(network)
    count = {kind: sum(n[0] == kind for n in net.names) for kind in "kcb"}
    seen = dict.fromkeys("kcb", 0)
    new = {}
    for n in net.names:
        seen[n[0]] += 1
        new[n] = n[0] if count[n[0]] == 1 else f"{n[0]}{seen[n[0]]}"
    expr = re.sub(r"\b[kcb]\w*", lambda m: new[m.group(0)], net.expression)
    return expr, {new[n]: values[n] for n in net.names}


def simplify(y: Admittance, network: str, values: dict) -> tuple[str, dict]:
    """Drop the elements a realisation does not need, and rename the rest.

    A realisation may carry a damper of 1e-9 N s/m where the optimum's real part touches
    zero; each removal is kept only when the admittance still matches ``y`` within
    :data:`MATCH_TOL` / 10.  The rest is renamed in order of appearance (``k1, k2 ...``,
    a kind's only element bare).

    Parameters
    ----------
    y : Admittance
        The admittance realised (N s/m).
    network : str
        The realisation.
    values : dict of str to float
        Its element values (N/m, N s/m, kg).

    Returns
    -------
    network : str
    values : dict of str to float
    """
    net = parse_network(network)
    while len(net.names) > 1:
        best = None
        for n in net.names:
            expr = _without(net, n)
            if expr is None:
                continue
            cand = parse_network(expr)
            err = _rel_error(cand, values, y)
            if err <= MATCH_TOL / 10 and (best is None or err < best[0]):
                best = (err, cand)
        if best is None:
            break
        net = best[1]
    return _renamed(net.expression, {n: values[n] for n in net.names})


def _realise_pair(search: AdmittanceSearch, catalogue, seed) -> tuple[str, dict, dict, str]:
    """One network for both struts: each realised, simplified, and, where the two differ,
    the one fitted to the other's network."""
    done = [realize_strut(y, catalogue, seed=seed) for y in (search.front, search.rear)]
    (net_f, vf, how), (net_r, vr, _) = done
    if net_f == net_r:
        return net_f, vf, vr, how
    vr2 = match_network(search.rear, net_f, seed=seed)
    if vr2 is not None:
        return net_f, vf, vr2, how
    vf2 = match_network(search.front, net_r, seed=seed)
    if vf2 is None:
        raise InputError(f"the front and rear optima of degree {search.degree} have no "
                         f"common realisation ({net_f!r}, {net_r!r})")
    return net_r, vf2, vr, how


def bounds(scenario: Scenario | None = None, *,
           objective: Objective | WeightsSpec | None = None,
           degrees: Sequence[int] = DEGREES,
           stiffness: tuple[float, float] = STATIC_STIFFNESS,
           baseline: Suspension | str = "S0", starts: int = 4, seed: int = 0,
           catalogue: Sequence[Network | str] | None = None,
           seeds: Mapping[int, Sequence[tuple[Admittance, Admittance]]] | None = None,
           progress: Callable[[str], None] | None = None) -> Bounds:
    """The ladder of limits of a scenario and objective (module docstring).

    Parameters
    ----------
    scenario : Scenario, optional
        One road at one speed on one car, no events (default ``Scenario()``).
    objective : Objective, weights or str, optional
        J's weights on the car's raw outputs (default the car's).
    degrees : sequence of int, default (1, 2, 3, 4)
        The McMillan degrees of the passive rungs.
    stiffness : (float, float), default (10e3, 100e3)
        Static stiffness range of each strut, N/m.
    baseline : Suspension or str, default "S0"
        The design J is normalised by.
    starts : int, default 4
        Random starts per degree and family.
    seed : int, default 0
        Seed of the starts and of the realisation's matching.
    catalogue : sequence of Network or str, optional
        The networks a realisation is recognised as or matched against (default the
        five-element catalogue, :func:`lti.catalogue.enumerate_networks`; ``()`` none).
    seeds : mapping of int to sequence of (Admittance, Admittance), optional
        Extra start points per degree (e.g. the catalogue's optima).
    progress : callable, optional
        Called with a line as each rung starts.

    Returns
    -------
    Bounds
        The ladder.

    Raises
    ------
    ValueError
        For degrees that are not distinct integers 1-6, and as the rungs' functions.
    """
    scen = Scenario() if scenario is None else scenario
    if not isinstance(scen, Scenario):
        raise InputTypeError(f"scenario must be a Scenario, got {type(scen).__name__}")
    degs = sorted(set(int(d) for d in degrees))
    if not degs or len(degs) != len(list(degrees)):
        raise InputError(f"degrees must be distinct integers, got {list(degrees)!r}")
    bad = next((d for d in degs if not 1 <= d <= MAX_DEGREE), None)
    if bad is not None:
        raise InputError(f"degree must be an integer from 1 to MAX_DEGREE = {MAX_DEGREE}, "
                         f"got {bad!r}")
    objective_rows(scen, objective, baseline)  # refuse a weight the search cannot take now
    say = progress or (lambda line: None)
    if catalogue is None:
        from .catalogue import enumerate_networks  # lazy: the enumeration's module

        catalogue = enumerate_networks(2, 2, 2, max_elements=5).networks
    limits = static_stiffness_constraints(*stiffness, axles=(
        ("front", "rear") if scen.car != "quarter" else ("",)))
    seconds: dict[str, float] = {}
    say("the active limit")  # first: it refuses an objective without a stabilising optimum
    t = time.perf_counter()
    act = active_limit(scen, objective=objective, baseline=baseline)
    seconds["active"] = time.perf_counter() - t
    rungs: list[PassiveRung] = []
    prev: list = []
    breaks: tuple = ()
    for n in degs:
        say(f"degree {n}: searching positive-real admittances")
        t = time.perf_counter()
        found = admittance_search(scen, n, objective=objective, stiffness=stiffness,
                                  baseline=baseline, starts=starts, seed=seed,
                                  seeds=[*prev, *(seeds or {}).get(n, ())])
        prev = [(found.front, found.rear)]
        rung = _rung(found, scen, catalogue, seed, objective, baseline, limits)
        breaks = breaks or rung.pop("breaks")
        rung.pop("breaks", None)
        seconds[f"degree {n}"] = time.perf_counter() - t
        rungs.append(PassiveRung(search=found, seconds=seconds[f"degree {n}"], **rung))
    t = time.perf_counter()
    k0 = (rungs[-1].search.front.static_stiffness, rungs[-1].search.rear.static_stiffness)
    act_k = active_limit(scen, objective=objective, baseline=baseline,
                         stiffness=k0[:len(scen.vehicle.axles)])
    seconds["active"] += time.perf_counter() - t
    if not math.isfinite(act.J):  # pragma: no cover - active_limit raises instead
        raise InputError("the active limit has no finite J")
    return Bounds(active=act, active_spring=act_k, passive=tuple(rungs), scenario=scen,
                  objective=as_objective(objective, scen.car), seconds=seconds,
                  baseline_breaks=breaks,
                  settings={"degrees": degs, "starts": starts, "seed": seed,
                            "stiffness": list(stiffness)})


def _rung(found, scen, catalogue, seed, objective, baseline, limits) -> dict:
    """A rung's realisation, its check and the network within the catalogue's ranges; a
    rung that cannot be realised as one network or checked says why instead."""
    from .assessment import evaluate  # lazy: heavy
    from .swarm import optimize  # lazy: heavy

    n = found.degree
    empty: dict = {"network": None, "front": {}, "rear": {}, "how": "", "J_check": None,
             "static": {}, "out_of_range": (), "within_ranges": None, "breaks": ()}
    try:
        net, vf, vr, how = _realise_pair(found, catalogue, seed)
    except InputError as e:
        return {**empty, "how": f"not realised: {e}"}
    try:
        check = evaluate(Suspension(net, front=vf, rear=vr), scen, objective=objective,
                         baseline=baseline, constraints=limits)
    except InputError as e:
        return {**empty, "network": net, "front": vf, "rear": vr,
                "how": f"{how}; not checked: {e}"}
    if abs(check.J - found.J) > 1e-7 * found.J:
        raise InputError(f"degree {n}: the realisation {net!r} scores J = {check.J:.10g}, "
                         f"the admittance {found.J:.10g}; refusing a number that does not "
                         "reproduce")
    static = {ax: {k: v[k] for k in ("stiffness", "sag")}
              for ax, v in check.to_dict()["static"].items()}
    out = _out_of_range(net, vf, vr if scen.car != "quarter" else vf)
    if scen.car == "quarter":
        out = tuple(o for o in out if not o.startswith("rear "))
    within = None
    if out:
        try:
            tuned = optimize(net, scen, objective=objective, constraints=limits,
                             baseline=baseline, seed=seed)
            within = {"J": tuned.J, "front": dict(tuned.front.values),
                      "rear": dict(tuned.rear.values) if scen.car != "quarter" else None}
        except InputError as e:
            within = {"J": None, "reason": str(e)}
    return {"network": net, "front": vf, "rear": vr if scen.car != "quarter" else None,
            "how": how, "J_check": float(check.J), "static": static, "out_of_range": out,
            "within_ranges": within, "breaks": tuple(check.baseline_breaks)}
