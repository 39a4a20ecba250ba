"""The weighted fitness of eq (24), normalised by the traditional suspension S0.

``J = w1 A/A0 + w2 F/F0 + w3 (S_f/S_f0 + S_r/S_r0) + w4 (L_f/L_f0 + L_r/L_r0)``

with RMS body acceleration ``A``, pitch acceleration ``F``, suspension travel ``S`` and
dynamic tyre load ``L``; the ``0`` values are S0's (Table 3) on the same road and speed
(NOTES point 10).  We divide by the sum of the weights (w3 and w4 each counted twice),
``J = sum w_i r_i/r0_i / sum w_i``, so S0 scores exactly 1 for any weights; with the
default weights 0.4, 0.2, 0.1, 0.1 the sum is 1 and this is eq (24) as printed.  Any
output, also the ISO 2631-1 weighted ones of :mod:`lti.comfort`, can carry a weight.

Travel condition (NOTES point 11)
---------------------------------
"Under the condition of ensuring the suspension dynamic travel" is undefined in the paper.
We read it as: *the RMS travel of each axle may not exceed S0's*.  ``travel="penalty"``
adds ``TRAVEL_PENALTY * sum(max(0, S/S0 - 1))`` to J, so a feasible design always beats an
infeasible one of similar J; ``travel="off"`` drops the condition.  ``"off"`` is the
default everywhere, because the paper's own Table 3 designs exceed S0's travel.  Unstable
designs have ``J = inf``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from . import outputs
from ._validate import nonnegative_finite, validate_fields
from .comfort import select_rms_batch
from .errors import InputError, InputTypeError
from .model import OUTPUTS
from .road import Road
from .suspension import Suspension
from .vehicle import HalfCar

__all__ = ["Objective", "as_objective", "Weights", "WeightsSpec", "TRAVEL_MODES",
           "DEFAULT_OBJECTIVE", "TRAVEL_PENALTY", "OBJECTIVES", "fitness", "fitness_terms",
           "travel_violation", "baseline_rms", "weights_mapping"]

TRAVEL_MODES = ("penalty", "off")
#: Weight of the relative travel excess in the penalised fitness.
TRAVEL_PENALTY = 10.0


@dataclass(frozen=True)
class Weights:
    """Weights of eq (24): body, pitch, travel (each axle) and tyre load (each axle).

    Each weight is non-negative and finite, and not all are zero; only their ratios matter
    (:func:`fitness` divides by their sum, w3 and w4 counted twice).

    Attributes
    ----------
    w1 : float, default 0.4
        Weight of the RMS body (heave) acceleration ``A/A0``.
    w2 : float, default 0.2
        Weight of the RMS pitch acceleration ``F/F0``.
    w3 : float, default 0.1
        Weight of the RMS suspension travel of each axle, ``S_f/S_f0`` and ``S_r/S_r0``.
    w4 : float, default 0.1
        Weight of the RMS dynamic tyre load of each axle, ``L_f/L_f0`` and ``L_r/L_r0``.

    Raises
    ------
    TypeError
        If a weight is not a number.
    ValueError
        If a weight is negative or not finite, or all four are zero.
    """

    w1: float = 0.4
    w2: float = 0.2
    w3: float = 0.1
    w4: float = 0.1

    def __post_init__(self) -> None:
        validate_fields(self, nonnegative=("w1", "w2", "w3", "w4"))
        if self.w1 + self.w2 + self.w3 + self.w4 == 0:
            raise InputError("weights w1..w4 must not all be zero")

    @property
    def vector(self) -> np.ndarray:
        """Per-output weights in the order of :data:`lti.model.OUTPUTS`."""
        return np.array([self.w1, self.w2, self.w3, self.w3, self.w4, self.w4])

    def as_mapping(self) -> dict:
        """Return ``{output: weight}`` over the six outputs of eq (24).

        Returns
        -------
        dict of str to float
            Keys in the order of :data:`lti.model.OUTPUTS`; w3 and w4 appear once per axle.
        """
        return dict(zip(OUTPUTS, self.vector.tolist()))


#: An objective's weights: eq (24)'s :class:`Weights`, a mapping ``{output: weight}`` over
#: registered outputs (:mod:`lti.outputs`), or a name of :data:`OBJECTIVES`.
WeightsSpec = Weights | Mapping[str, float] | str

#: Largest weight accepted (only the ratios of the weights matter).
WEIGHT_MAX = 1e6
#: Named objectives: eq (24), the ISO 2631-1 vibration total value alone, and the quarter
#: car's default, comfort, tyre load and travel with equal weights (eq 24's weights are the
#: half car's: they weigh pitch and two axles).
OBJECTIVES: dict[str, Weights | Mapping[str, float]] = {
    "eq24": Weights(), "comfort": {"comfort_av": 1.0},
    "quarter": dict.fromkeys(outputs.raw_columns(car="quarter"), 1.0),  # body, travel, tyre
    # the full car's: eq 24's shape with roll, each of body, pitch and roll weight 1 and
    # each axle's pair of corners sharing the weight 1 of eq 24's one strut per axle
    "full": {**dict.fromkeys(("body_acc", "pitch_acc", "roll_acc"), 1.0),
             **dict.fromkeys(outputs.per_axle("travel", "full"), 0.5),
             **dict.fromkeys(outputs.per_axle("tire_load", "full"), 0.5)}}
#: The default objective of each vehicle model (its ``kind``).
DEFAULT_OBJECTIVE = {"half": "eq24", "quarter": "quarter", "full": "full"}
#: The weights of the full car's default objective, in words.
FULL_WEIGHTS = ("body_acc, pitch_acc, roll_acc 1; each corner's travel and tire_load 0.5")
#: The weights of the quarter car's default objective (in words, in messages).
QUARTER_WEIGHTS = ", ".join(f"{k} 1" for k in outputs.raw_columns(car="quarter"))


def weights_mapping(weights: WeightsSpec, point: float | None = None,
                    car: str | None = None) -> dict:
    """Return ``{output: weight}`` from a :class:`Weights`, a mapping, or a name in OBJECTIVES.

    Parameters
    ----------
    weights : Weights, mapping of str to float, or str
        Eq (24)'s weights, weights on registered outputs (:mod:`lti.outputs`), each
        non-negative, finite and at most ``WEIGHT_MAX``, or a name of :data:`OBJECTIVES`
        (``"eq24"``, ``"comfort"``).
    point : float, optional
        Body point, m ahead of the CG, for the outputs that need one (``point_acc_wk``).
    car : {"half", "quarter"} or None, default None
        The vehicle model whose outputs the weights are on; None: any model's (the verb
        that knows the car checks again, :class:`lti.problem.DesignProblem`).

    Returns
    -------
    dict of str to float
        Output name -> weight (not normalised).

    Raises
    ------
    ValueError
        For an unknown objective or output, a negative weight, all-zero weights, or an
        objective of another vehicle model (eq 24 on a quarter car).
    """
    if isinstance(weights, str):
        if weights not in OBJECTIVES:
            raise InputError(f"objective must be one of {', '.join(OBJECTIVES)} or weights on "
                             f"outputs, got {weights!r}")
        if weights in ("quarter", "full") and car not in (None, weights):
            raise InputError(f"objective {weights} weighs the {weights} car's outputs, not a "
                             f"{car} car's: give weights on its outputs, or objective "
                             f"{DEFAULT_OBJECTIVE[car]!r} (its default)")
        spec = OBJECTIVES[weights]
    else:
        spec = weights
    if isinstance(spec, Weights):
        if car not in ("half", None):
            raise InputError(f"objective eq24 weighs the half car's outputs (pitch, two "
                             f"axles), not a {car} car's: give weights on its outputs, or "
                             f"objective {DEFAULT_OBJECTIVE[car]!r} (its default: "
                             f"{QUARTER_WEIGHTS if car == 'quarter' else FULL_WEIGHTS})")
        return spec.as_mapping()
    out = {}
    given = dict(spec)
    outputs.check(list(given), point, car=car)
    for name, w in given.items():
        out[name] = nonnegative_finite(f"weight of {name}", w)
        if out[name] > WEIGHT_MAX:
            raise InputError(f"weight of {name} must be at most {WEIGHT_MAX:g} (J divides by "
                             f"the sum of the weights), got {out[name]:g}")
    if not out or sum(out.values()) == 0:
        raise InputError("weights must not all be zero")
    return out


@dataclass(frozen=True)
class Objective:
    """The objective J of every verb: weights on outputs and the travel condition.

    On each case J is the weighted sum of the outputs normalised by S0's on that case
    (eq 24, :func:`fitness_terms`); a scenario's aggregate rule combines the cases.

    Parameters
    ----------
    weights : Weights, mapping of str to float, or str, default "eq24"
        Eq (24)'s weights, weights on registered outputs (:mod:`lti.outputs`), or a name of
        :data:`OBJECTIVES` (``"eq24"``, ``"comfort"``).
    travel : {"off", "penalty"}, default "off"
        The travel condition: ``"penalty"`` adds :data:`TRAVEL_PENALTY` times the relative
        excess of either axle's RMS travel over S0's.

    Raises
    ------
    ValueError
        For an unknown travel mode, objective name or output, or bad weights.

    Examples
    --------
    >>> from lti.fitness import Objective
    >>> Objective("comfort").mapping()
    {'comfort_av': 1.0}
    """

    weights: WeightsSpec = "eq24"
    travel: str = "off"

    def __post_init__(self) -> None:
        if self.travel not in TRAVEL_MODES:
            raise InputError(f"travel must be one of {', '.join(TRAVEL_MODES)}, got "
                             f"{self.travel!r}")
        if isinstance(self.weights, Mapping):  # frozen and hashable: a copy of its items
            object.__setattr__(self, "weights", MappingProxyType(dict(self.weights)))

    def __reduce__(self):  # a mapping proxy does not pickle: send the plain mapping
        w = dict(self.weights) if isinstance(self.weights, Mapping) else self.weights
        return (Objective, (w, self.travel))

    def mapping(self, point: float | None = None, car: str | None = None) -> dict:
        """The objective's ``{output: weight}`` (:func:`weights_mapping`).

        Parameters
        ----------
        point : float, optional
            Body point, m ahead of the CG, for the outputs that need one
            (``point_acc_wk``).
        car : {"half", "quarter"} or None, default None
            The vehicle model (None: any, :func:`weights_mapping`).

        Returns
        -------
        dict of str to float
            Output name -> weight (not normalised).
        """
        return weights_mapping(self.weights, point, car)

    def to_dict(self, point: float | None = None, car: str | None = None) -> dict:
        """The objective as JSON: its weights and travel condition.

        Parameters
        ----------
        point : float, optional
            Body point, m ahead of the CG, for the outputs that need one
            (``point_acc_wk``).
        car : {"half", "quarter"} or None, default None
            The vehicle model (None: any, :func:`weights_mapping`).

        Returns
        -------
        dict
            ``{"weights": {output: weight}, "travel": mode}``.
        """
        return {"weights": self.mapping(point, car), "travel": self.travel}


def as_objective(objective: Objective | WeightsSpec | None, car: str = "half") -> Objective:
    """An :class:`Objective` from an objective, its weights alone, or None (the default).

    Parameters
    ----------
    objective : Objective, Weights, mapping, str or None
        The objective, or the weights of one with ``travel="off"``; None: the vehicle
        model's default (:data:`DEFAULT_OBJECTIVE`: eq 24 on the half car).
    car : {"half", "quarter"}, default "half"
        The vehicle model.

    Returns
    -------
    Objective
    """
    if objective is None:
        return Objective(DEFAULT_OBJECTIVE[car])
    if isinstance(objective, Objective):
        return objective
    if isinstance(objective, (Weights, Mapping, str)):
        return Objective(objective)
    raise InputTypeError(f"objective must be an Objective, weights or a name of OBJECTIVES, got "
                         f"{type(objective).__name__}")


def baseline_rms(vehicle: HalfCar, road: Road | str, speed: float, *, independent: bool = False,
                 outputs: Sequence[str] = OUTPUTS, point: float | None = None) -> np.ndarray:
    """Return the RMS of S0 with its Table 3 values: the denominators of eq (24).

    These are the denominators of eq (24) and of any weighted objective.

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle S0 is fitted to.
    road : Road or str
        The road, or an ISO 8608 grade letter (``"A"`` to ``"H"``).
    speed : float
        Forward speed, m/s.
    independent : bool, default False
        Independent front and rear wheel inputs instead of the wheelbase delay.
    outputs : sequence of str, default ``lti.model.OUTPUTS``
        Registered outputs (:mod:`lti.outputs`) to compute.
    point : float, optional
        Body point, m ahead of the CG, for the outputs that need one (``point_acc_wk``).

    Returns
    -------
    ndarray, shape (len(outputs),)
        S0's RMS values in the order of ``outputs``, SI units (m/s^2, rad/s^2, m, N ...).

    Raises
    ------
    ValueError
        If S0 itself has no stationary RMS on this car (the message says it is the
        baseline, not the user's design, that failed).
    """
    r = select_rms_batch(vehicle, Suspension("S0"), road, speed, outputs, point=point,
                         independent=independent)[0]
    if not np.all(np.isfinite(r)):
        raise InputError("the baseline S0 (Table 3 values, eq 24's denominators) has no "
                         "stationary RMS on this vehicle, so J cannot be normalised: check "
                         "the vehicle parameters")
    return r


def travel_violation(rms: npt.ArrayLike, baseline: npt.ArrayLike,
                     outputs: Sequence[str] = OUTPUTS) -> np.ndarray:
    """Return the relative travel excess ``sum(max(0, S/S0 - 1))`` over both axles.

    Parameters
    ----------
    rms : array_like, shape (N, p) or (p,)
        RMS values in the order of ``outputs`` (SI units).
    baseline : array_like, shape (p,) or (N, p)
        S0's RMS values in the same order (one row per design: each on its own case).
    outputs : sequence of str, default ``lti.model.OUTPUTS``
        Column names of ``rms``; must hold ``"travel_front"`` and ``"travel_rear"``.

    Returns
    -------
    ndarray, shape (N,)
        The excess (dimensionless), 0 where both axles travel no more than S0.
    """
    r = np.atleast_2d(rms)
    b = np.asarray(baseline, dtype=float)
    cols = [list(outputs).index(n) for n in ("travel_front", "travel_rear")]
    return np.maximum(r[:, cols] / b[..., cols] - 1.0, 0.0).sum(axis=1)


def fitness_terms(rms: npt.ArrayLike, baseline: npt.ArrayLike, weights: WeightsSpec = Weights(),
                  travel: str = "off", outputs: Sequence[str] = OUTPUTS,
                  point: float | None = None, *,
                  car: str = "half") -> tuple[np.ndarray, np.ndarray]:
    """Return the two terms of the fitness: the weighted ratio and the travel penalty.

    :func:`fitness` is their sum.

    Parameters
    ----------
    rms : array_like, shape (N, p) or (p,)
        RMS values in the order of ``outputs`` (SI units).
    baseline : array_like, shape (p,) or (N, p)
        S0's RMS on the same road and speed (:func:`baseline_rms`); one row per design
        scores each design against S0 on its own case.
    weights : Weights, mapping of str to float, or str, default ``Weights()``
        The objective (see :func:`weights_mapping`).
    travel : {"off", "penalty"}, default "off"
        The travel condition, see the module docstring.
    outputs : sequence of str, default ``lti.model.OUTPUTS``
        Column names of ``rms``.
    point : float, optional
        Body point, m ahead of the CG, for the outputs that need one (``point_acc_wk``).
    car : {"half", "quarter"}, default "half"
        The vehicle model whose outputs the weights are on.

    Returns
    -------
    weighted : ndarray, shape (N,)
        ``sum_i w_i r_i / r0_i / sum_i w_i`` (dimensionless); ``inf`` where a column it or
        the penalty reads is not finite.
    penalty : ndarray, shape (N,)
        ``TRAVEL_PENALTY * travel_violation(...)`` with ``travel="penalty"``, else 0; 0
        where ``weighted`` is ``inf``.

    Raises
    ------
    ValueError
        For an unknown ``travel`` mode or objective, a bad weight, or a weighted output
        (or the travel, with ``"penalty"``) that has no column in ``rms``.
    """
    if travel not in TRAVEL_MODES:
        raise InputError(f"travel must be one of {', '.join(TRAVEL_MODES)}, got {travel!r}")
    w = weights_mapping(weights, point, car)
    outputs = list(outputs)
    missing = [n for n in w if n not in outputs]
    if missing or (travel == "penalty" and "travel_front" not in outputs):
        raise InputError(f"rms has no column for {(missing or ['travel_front'])[0]!r}")
    r = np.atleast_2d(np.asarray(rms, dtype=float))
    b = np.asarray(baseline, dtype=float)
    cols = [outputs.index(n) for n in w]
    wv = np.array(list(w.values()))
    with np.errstate(invalid="ignore", divide="ignore"):
        # an output the baseline does not have (a full car's roll on identical tracks, zero
        # by symmetry) leaves the sum: its weight is dropped, and a design that has it is
        # infinitely worse (inf)
        rc, bc = r[:, cols], np.broadcast_to(b[..., cols], r[:, cols].shape)
        has = bc > 0
        ratio = np.where(has, rc / np.where(has, bc, 1.0), np.where(rc > 0, np.inf, 0.0))
        ratio = np.where(wv > 0, ratio, 0.0)  # a zero weight reads nothing (no 0 x inf)
        total = (has * wv).sum(axis=-1)
        J = np.where(total > 0, ratio @ wv / np.where(total > 0, total, 1.0), np.inf)
        pen = (TRAVEL_PENALTY * travel_violation(r, b, outputs) if travel == "penalty"
               else np.zeros(r.shape[0]))
    # a design is scored inf when a column the score reads is not finite (another column,
    # e.g. a road event's settling time past its window, may be inf by right)
    read = cols + ([outputs.index(n) for n in ("travel_front", "travel_rear")]
                   if travel == "penalty" else [])
    bad = ~np.all(np.isfinite(r[:, read]), axis=1)
    J[bad], pen[bad] = np.inf, 0.0
    return J, pen


def fitness(rms: npt.ArrayLike, baseline: npt.ArrayLike, weights: WeightsSpec = Weights(),
            travel: str = "off", outputs: Sequence[str] = OUTPUTS,
            point: float | None = None) -> np.ndarray:
    """Eq (24), normalised so that S0 scores exactly 1 for any weights, plus the penalty.

    ``J = sum_i w_i r_i / r0_i / sum_i w_i`` over the weighted outputs (eq 24's six terms by
    default; w3 and w4 each weigh two), plus ``TRAVEL_PENALTY * sum(max(0, S/S0 - 1))``
    with ``travel="penalty"``.

    Parameters
    ----------
    rms : array_like, shape (N, p) or (p,)
        RMS values in the order of ``outputs`` (SI units).
    baseline : array_like, shape (p,)
        S0's RMS on the same road and speed.
    weights : Weights, mapping of str to float, or str, default ``Weights()``
        Eq (24)'s weights, weights on registered outputs, or ``"eq24"`` / ``"comfort"``
        (see :func:`weights_mapping`).
    travel : {"off", "penalty"}, default "off"
        The travel condition, see the module docstring.
    outputs : sequence of str, default ``lti.model.OUTPUTS``
        Column names of ``rms``.
    point : float, optional
        Body point, m ahead of the CG, for the outputs that need one (``point_acc_wk``).

    Returns
    -------
    ndarray, shape (N,)
        J (dimensionless); ``inf`` where an RMS value the score reads is not finite (an
        unstable design).

    Raises
    ------
    ValueError
        As :func:`fitness_terms`.

    References
    ----------
    .. [1] "Suspension Performance Analysis of a Half Car Model with a Fluid Inerter",
       eq (24).

    Examples
    --------
    >>> from lti.fitness import baseline_rms, fitness
    >>> from lti.vehicle import HalfCar
    >>> b = baseline_rms(HalfCar(), "A", 10.0)
    >>> fitness(b, b), fitness(2 * b, b)  # S0 scores 1; twice its RMS scores 2
    (array([1.]), array([2.]))
    """
    J, pen = fitness_terms(rms, baseline, weights, travel, outputs, point)
    return J + pen
