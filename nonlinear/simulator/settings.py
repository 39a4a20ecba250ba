"""What a simulation request asks for: the validated run settings (:class:`SimSettings`) and
the request resolved against its cases (:class:`Request`: the step, the step counts).

:func:`~nonlinear.simulator.simulate` and :func:`~nonlinear.simulator.plan` take these
settings as keywords and validate them here, the same way for both.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from numbers import Integral

import numpy as np

from lti._validate import nonnegative_finite, positive_finite, positive_int
from lti.errors import InputError, InputTypeError, count_text

from ..fluid_inerter import DEFAULT_VEPS
from .case import Case
from .integrator import delay_steps
from .step_limits import check_stationary, converged_dt

__all__ = ["DEFAULT_BURN_IN", "DEFAULT_BATCHES", "SimSettings", "Request", "request", "flag"]

#: Default discarded initial time, s.
DEFAULT_BURN_IN = 20.0
#: Default number of batch means per seed for the confidence intervals.
DEFAULT_BATCHES = 20


def flag(name: str, value: object) -> bool:
    """Return a boolean argument as a bool, refusing anything but True or False.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        Its value.

    Returns
    -------
    bool
        ``bool(value)``.

    Raises
    ------
    TypeError
        If ``value`` is not a bool or a numpy bool.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise InputTypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def _is_int(x) -> bool:
    return isinstance(x, Integral) and not isinstance(x, bool)


def _seeds(seeds) -> tuple:
    if isinstance(seeds, (str, bytes)) or not hasattr(seeds, "__iter__"):
        raise InputTypeError(f"seeds must be a sequence of non-negative integers, got {seeds!r}")
    seeds = list(seeds)
    if not seeds:
        raise InputError("seeds must hold at least one seed, got an empty sequence")
    for s in seeds:
        if not _is_int(s):
            raise InputTypeError(f"seeds must hold non-negative integers, got {s!r}")
        if s < 0:
            raise InputError(f"seeds must hold non-negative integers, got {s!r}")
    if len(set(int(s) for s in seeds)) != len(seeds):
        raise InputError(f"seeds must be distinct (a repeated seed repeats its run and would "
                         f"shrink the confidence interval falsely), got {seeds!r}")
    return tuple(int(s) for s in seeds)


#: The samples' columns: the half (and quarter) car's six outputs and two roads, a full
#: car's eleven outputs and four roads.
COLUMNS, FULL_CAR_COLUMNS = 8, 15


def _store(store, width: int = FULL_CAR_COLUMNS) -> tuple | None:
    if store is None:
        return None
    if isinstance(store, (str, bytes)) or not hasattr(store, "__iter__"):
        raise InputTypeError(f"store must be a sequence of column indices 0-{width - 1}, got "
                             f"{store!r}")
    store = list(store)
    for j in store:
        if not _is_int(j) or not 0 <= j < width:
            raise InputError(f"store must hold column indices 0-{width - 1} ("
                             + ("six outputs, front and rear road" if width == COLUMNS else
                                "a full car's eleven outputs, then the road under its four "
                                "wheels") + f"), got {j!r}")
    if len(set(store)) != len(store):
        raise InputError(f"store must not repeat a column, got {store!r}")
    return tuple(int(j) for j in store)


@dataclass(frozen=True)
class SimSettings:
    """The settings of a :func:`~nonlinear.simulator.simulate` request, validated.

    The fields are the keywords of :func:`~nonlinear.simulator.simulate` of the same
    names, with the same defaults (its docstring gives their meaning and units), checked
    here (``duration`` first, ``dt`` last); ``seeds`` and ``store`` are kept as tuples of
    int (``store`` None: all columns, resolved by :func:`request`).

    Attributes
    ----------
    duration : float
        Simulated time after the burn-in, s.
    dt : float or None
        Step, s; None: the converged default step of the cases.
    seeds : tuple of int
        Distinct non-negative seeds, one white-noise realisation each.
    burn_in : float
        Discarded initial time, s.
    veps : float
        Friction regularisation velocity, m/s.
    store_every : int
        Keep every n-th sample of the outputs.
    batches : int
        Batch means per seed for the confidence intervals.
    noise_dt : float or None
        Finer grid the white noise is generated on, s (None: ``dt``).
    store : tuple of int
        Stored columns: of the half car's eight (six outputs, front and rear road) or a full
        car's fifteen (eleven outputs, the road under each wheel); None: all.
    sink : callable or None
        ``sink(t, y)`` receiving each chunk of stored samples instead of the result.

    Raises
    ------
    TypeError
        If ``seeds``, ``store`` or ``sink`` has the wrong type, a seed is not an int, or
        a count is not an int.
    ValueError
        If a time is not positive (``burn_in``: non-negative) and finite, a count is below
        1, ``seeds`` is empty, holds a negative seed or repeats a seed, or ``store``
        repeats a column or names one outside 0-7.
    """

    duration: float
    dt: float | None = None
    seeds: Sequence[int] = (0,)
    burn_in: float = DEFAULT_BURN_IN
    veps: float = DEFAULT_VEPS
    store_every: int = 5
    batches: int = DEFAULT_BATCHES
    noise_dt: float | None = None
    store: Sequence[int] | None = None
    sink: Callable | None = None

    def __post_init__(self) -> None:
        put = object.__setattr__
        put(self, "duration", positive_finite("duration", self.duration))
        put(self, "veps", positive_finite("veps", self.veps))
        put(self, "burn_in", nonnegative_finite("burn_in", self.burn_in))
        put(self, "seeds", _seeds(self.seeds))
        put(self, "batches", positive_int("batches", self.batches))
        put(self, "store_every", positive_int("store_every", self.store_every))
        put(self, "store", _store(self.store))
        if self.sink is not None and not callable(self.sink):
            raise InputTypeError(f"sink must be a callable sink(t, y) or None, got {self.sink!r}")
        if self.noise_dt is not None:
            put(self, "noise_dt", positive_finite("noise_dt", self.noise_dt))
        if self.dt is not None:
            put(self, "dt", positive_finite("dt", self.dt))

    @property
    def columns(self) -> tuple[int, ...]:
        """The stored columns: ``store``, or the half car's eight for None.

        :func:`request` resolves None to all of its cases' columns (a full car's fifteen).
        """
        return tuple(range(COLUMNS)) if self.store is None else tuple(self.store)


@dataclass(frozen=True)
class Request:
    """Settings resolved against the cases: the step ``dt`` (s) and the step counts.

    Attributes
    ----------
    cases : list of Case
        The validated cases.
    settings : SimSettings
        The validated settings.
    dt : float
        The step, s (``settings.dt`` or the converged default).
    n_burn : int
        Steps per run in the burn-in.
    n_run : int
        Steps per run after the burn-in.
    p_sub : int
        Fine noise steps per step (``dt / noise_dt``, 1 without ``noise_dt``).
    """

    cases: list
    settings: SimSettings
    dt: float
    n_burn: int
    n_run: int
    p_sub: int

    @property
    def total_steps(self) -> int:
        """Steps per run, burn-in included."""
        return self.n_burn + self.n_run


def request(cases: list[Case], settings: SimSettings, cache: dict | None = None) -> Request:
    """Resolve validated settings against validated cases.

    Refuses designs without a stationary response, picks the converged step when
    ``settings.dt`` is None (its designs memoised in ``cache``), and checks that the step
    divides every delay and ``noise_dt`` divides the step.

    Parameters
    ----------
    cases : list of Case
        Validated cases (:func:`~.step_limits.as_cases`).
    settings : SimSettings
        Validated settings.
    cache : dict, optional
        ``(case index, h) -> Design`` memo of :func:`~.step_limits.converged_dt`, updated in
        place (default: a fresh one).

    Returns
    -------
    Request
        The step and the step counts.

    Raises
    ------
    UnstableDesignError
        If a case has no stationary response.
    ValueError
        If the step does not divide a delay, is not an integer multiple of ``noise_dt``,
        or ``duration`` holds fewer than ``batches`` steps; or no default step passes; or
        the cases mix full cars with other cars.
    """
    s = settings
    if len({c.vehicle.kind == "full" for c in cases}) > 1:
        raise InputError("the cases of one simulation must all be full cars or none (a full "
                         "car's samples have its eleven outputs and four roads, the others' "
                         "six and two): simulate them in two calls")
    for c in cases:
        check_stationary(c)
    dt = converged_dt(cases, s.veps, {} if cache is None else cache) if s.dt is None else s.dt
    for c in cases:
        delay_steps(c, dt)
    p_sub = 1 if s.noise_dt is None else int(round(dt / s.noise_dt))
    if p_sub < 1 or abs(p_sub * (s.noise_dt or dt) - dt) > 1e-12 * dt:
        raise InputError(f"dt must be an integer multiple of noise_dt, got dt={dt!r}, "
                         f"noise_dt={s.noise_dt!r}")
    if not all(math.isfinite(float(t) / float(dt)) for t in (s.duration, s.burn_in)):
        from fractions import Fraction  # lazy: only for a request beyond the floats

        n = round(Fraction(s.duration + s.burn_in) / Fraction(dt))  # exact, an int
        raise InputError(f"the request needs {count_text(n)} steps of dt = {dt:.4g} s per "
                         f"run (duration {s.duration:g} s, burn-in {s.burn_in:g} s), beyond "
                         "the float range and MAX_STEPS")
    width = FULL_CAR_COLUMNS if any(c.vehicle.kind == "full" for c in cases) else COLUMNS
    s = replace(s, store=tuple(range(width)) if s.store is None else _store(s.store, width))
    n_burn, n_run = int(round(s.burn_in / dt)), int(round(s.duration / dt))
    if n_run < s.batches:
        raise InputError(f"duration must hold at least {s.batches} steps of dt (batches = "
                         f"{s.batches}, dt = {dt:g} s), got {s.duration!r}")
    return Request(cases, s, dt, n_burn, n_run, p_sub)
