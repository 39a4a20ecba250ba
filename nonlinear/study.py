"""The paper's nonlinear study: S1(N)-S3(N) (both S3 readings) on A10, A20, C10, C20.

Two ways to the same rows:

* :func:`run_study` simulates every case of one study in one batch with the same white
  noise (common random numbers), so an S_i(N) and its ideal S_i, or S0, differ only by the
  suspension (:class:`Study`, with 95 % confidence intervals);
* :func:`linearise_study` replaces each fluid inerter by its statistical linearisation
  (:func:`nonlinear.linearise.linearise` with the simulator's friction law) and solves
  every case exactly (:class:`LinearisedStudy`: no seed, no sampling error, a fraction of
  a second per case); ``make validation`` checks it against :func:`run_study`.

Fluid parameters come either from Table 4 (the row nearest each inerter's b, as the paper
evidently did) or from the geometry and oil via eqs (14) and (21).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.stats import t as student

from lti.errors import InputError
from lti.model import OUTPUTS
from lti.norm import rms as exact_rms
from lti.paper import ROAD_CASES
from lti.road import Road
from lti.scenario import Scenario
from lti.suspension import Suspension
from lti.vehicle import HalfCar

from .fluid_inerter import DEFAULT_F0, DEFAULT_VEPS, FLUID_SETS, fluid_for
from .linearise import linearise
from .simulator import DEFAULT_DT, Case, SimResult, simulate

__all__ = ["Study", "run_study", "SEED", "paired_difference", "LinearisedStudy",
           "linearise_study", "share_progress"]

#: Seed of the study's white noise (all cases share it: common random numbers).
SEED = 8608
NONLINEAR_LAYOUTS = ("S1", "S2", "S3", "S3b")
LINEAR_LAYOUTS = ("S0", "S1", "S2", "S3", "S3b")


@dataclass(frozen=True)
class Study:
    """Results of :func:`run_study`: ``index[(layout, case, fluid)]`` is a row of ``result``.

    ``fluid`` is ``"linear"`` for the ideal-inerter runs.

    Attributes
    ----------
    result : SimResult
        The simulation of every run (rows in the order of ``index``).
    index : dict
        ``(layout, case, fluid) -> row`` of ``result``; ``layout`` e.g. ``"S1"``, ``case`` a
        key of :data:`lti.paper.ROAD_CASES`, ``fluid`` ``"linear"`` or a fluid set of
        :data:`~nonlinear.fluid_inerter.FLUID_SETS`.
    duration : float
        Simulated time per seed, s.
    seeds : tuple
        The white-noise seeds (shared by all runs).
    """

    result: SimResult
    index: dict
    duration: float
    seeds: tuple

    def rms(self, layout: str, case: str, fluid: str) -> tuple[np.ndarray, np.ndarray]:
        """Return the RMS of one run and its 95 % confidence half-width.

        Parameters
        ----------
        layout : str
            Layout name, e.g. ``"S1"``.
        case : str
            Road case, e.g. ``"A10"``.
        fluid : str
            ``"linear"`` (ideal inerters) or a fluid set (``"table4"``, ``"geometry"``).

        Returns
        -------
        rms, ci95 : ndarray, shape (6,)
            In the order of :data:`lti.model.OUTPUTS`, SI units.

        Raises
        ------
        ValueError
            If the run is not part of the study (the message lists the runs).
        """
        i = _run(self.index, (layout, case, fluid))
        return self.result.rms[i], self.result.ci95[i]

    def y(self, layout: str, case: str, fluid: str) -> np.ndarray:
        """Return the stored samples of one run.

        Parameters
        ----------
        layout : str
            Layout name, e.g. ``"S1"``.
        case : str
            Road case, e.g. ``"A10"``.
        fluid : str
            ``"linear"`` or a fluid set.

        Returns
        -------
        ndarray, shape (seeds, samples, columns)
            The columns chosen by :func:`run_study`'s ``store``, in that order (SI).

        Raises
        ------
        ValueError
            If the run is not part of the study (the message lists the runs).
        """
        return self.result.y[_run(self.index, (layout, case, fluid))]


def _run(runs: Mapping, key: tuple):
    """``runs[key]``, or a ValueError naming the run asked for and the runs there are."""
    try:
        return runs[key]
    except KeyError:
        have = ", ".join("/".join(k) for k in runs)
        raise InputError(f"no run {'/'.join(key)} (layout/case/fluid) in this study; it has "
                         f"{have}") from None


def run_study(duration: float = 600.0, *, seeds: Sequence[int] = (SEED,), dt: float = DEFAULT_DT,
              fluid_sets: Sequence[str] = FLUID_SETS, layouts: Sequence[str] = NONLINEAR_LAYOUTS,
              linear: Sequence[str] = LINEAR_LAYOUTS, cases: Sequence[str] = tuple(ROAD_CASES),
              f0: float = DEFAULT_F0, store_every: int = 5,
              store: Sequence[int] = (0, 1, 6),
              progress: Callable[[int, int], object] | None = None) -> Study:
    """Simulate the nonlinear layouts and their linear counterparts on the road cases.

    Every run of one call sees the same white noise (common random numbers): the linear
    runs and the fluid-inerter runs are two batches of :func:`nonlinear.simulator.simulate`.

    Parameters
    ----------
    duration : float, default 600.0
        Simulated time per seed, s.
    seeds : sequence of int, default (SEED,)
        White-noise seeds.
    dt : float, default DEFAULT_DT
        Time step, s.
    fluid_sets : sequence of str, default FLUID_SETS
        How the fluid parameters follow each inerter's b (``"table4"``, ``"geometry"``;
        :func:`~nonlinear.fluid_inerter.fluid_for`).
    layouts : sequence of str, default ("S1", "S2", "S3", "S3b")
        Layouts simulated with fluid inerters, S_i(N).
    linear : sequence of str, default ("S0", "S1", "S2", "S3", "S3b")
        Layouts simulated with ideal inerters.
    cases : sequence of str
        Road cases, keys of :data:`lti.paper.ROAD_CASES` (all four by default).
    f0 : float, default DEFAULT_F0
        Seal friction of every device, N.
    store_every : int, default 5
        Store every ``store_every``-th sample.
    store : sequence of int, default (0, 1, 6)
        Stored columns (default body and pitch acceleration and the front road);
        :meth:`Study.y` returns them in that order.
    progress : callable, optional
        ``progress(done, total)`` as the simulation advances (both batches together, in
        per mille, :func:`share_progress`); it changes no number.

    Returns
    -------
    Study
        The results, indexed by ``(layout, case, fluid)``.
    """
    lin_runs: list[Case] = []
    nl_runs: list[Case] = []
    lin_idx, nl_idx = {}, {}
    for case in cases:
        grade, u = ROAD_CASES[case]
        where = Scenario(road=Road.iso(grade), speed=u)
        for name in linear:
            lin_idx[(name, case, "linear")] = len(lin_runs)
            lin_runs.append(Case(where, Suspension(name), label=f"{name} {case}"))
        for mode in fluid_sets:
            for name in layouts:
                s = Suspension(name)
                nl_idx[(name, case, mode)] = len(nl_runs)
                nl_runs.append(Case(where, s, fluid_for(s, mode, f0),
                                    label=f"{name}(N) {case} {mode}"))
    # two batches (the linear one needs no force evaluations); the noise streams do not
    # depend on the batch, so both see the same roads
    kw: dict[str, Any] = dict(dt=dt, seeds=seeds, store_every=store_every, store=store)
    batches = [r for r in (lin_runs, nl_runs) if r]
    weights = [len(r) for r in batches]
    parts = [simulate(r, duration, progress=share_progress(progress, weights, k), **kw)
             for k, r in enumerate(batches)]
    res = parts[0] if len(parts) == 1 else _concat(parts)
    index = dict(lin_idx)
    off = len(lin_runs)
    index.update({k: v + off for k, v in nl_idx.items()})
    if not lin_runs:
        index = nl_idx
    return Study(res, index, duration, tuple(seeds))


def share_progress(progress: Callable[[int, int], object] | None, weights: Sequence[int],
                   k: int) -> Callable[[int, int], object] | None:
    """Make the ``progress(done, total)`` of part ``k`` of a run whose parts weigh ``weights``.

    The returned callback turns part ``k``'s own ``(done, total)`` into one count over the
    whole run, in per mille (``progress(permille, 1000)``), each part weighted by its
    ``weights`` entry (e.g. its number of cases).

    Parameters
    ----------
    progress : callable or None
        The whole run's callback ``progress(permille, 1000)``.
    weights : sequence of int
        Weight of every part.
    k : int
        The part this callback reports for.

    Returns
    -------
    callable or None
        ``share(done, total)`` for part ``k``; None when ``progress`` is None.

    Examples
    --------
    >>> from nonlinear.study import share_progress
    >>> seen = []
    >>> part = share_progress(lambda done, total: seen.append((done, total)), [1, 3], 1)
    >>> part(5, 10)  # half of the second part, which weighs 3 of 4
    >>> seen
    [(625, 1000)]
    """
    if progress is None:
        return None
    whole, before = sum(weights), sum(weights[:k])

    def share(done: int, total: int) -> None:
        progress(round(1000 * (before + weights[k] * done / total) / whole), 1000)

    return share


def _concat(parts):
    a, b = parts
    return SimResult(labels=a.labels + b.labels, rms=np.vstack([a.rms, b.rms]),
                     ci95=np.vstack([a.ci95, b.ci95]), t=a.t, y=np.concatenate([a.y, b.y]),
                     dt=a.dt, noise_residual=max(a.noise_residual, b.noise_residual),
                     batch_ms=np.concatenate([a.batch_ms, b.batch_ms]))


def paired_difference(study: Study, a: tuple[str, str, str],
                      b: tuple[str, str, str]) -> tuple[np.ndarray, np.ndarray]:
    """Relative RMS difference ``a/b - 1`` of two runs on the same road, with a 95 % CI.

    Uses the batch means of both runs (common random numbers make the pair precise): the
    half-width is the delta method on the per-batch log ratio of mean squares, Student's t
    with ``B - 1`` degrees of freedom.

    Parameters
    ----------
    study : Study
        A study holding both runs.
    a, b : (str, str, str)
        The runs, as ``(layout, case, fluid)`` keys of ``study.index``.

    Returns
    -------
    diff : ndarray, shape (6,)
        ``rms_a / rms_b - 1`` in the order of :data:`lti.model.OUTPUTS` (dimensionless).
    ci95 : ndarray, shape (6,)
        Its 95 % confidence half-width.
    """
    ba = study.result.batch_ms[study.index[a]]
    bb = study.result.batch_ms[study.index[b]]
    ra, rb = np.sqrt(ba.mean(axis=0)), np.sqrt(bb.mean(axis=0))
    diff = ra / rb - 1
    # delta method on the per-batch log ratio of mean squares
    d = 0.5 * (np.log(ba) - np.log(bb))
    se = d.std(axis=0, ddof=1) / math.sqrt(d.shape[0])
    return diff, student.ppf(0.975, d.shape[0] - 1) * se * (1 + diff)


@dataclass(frozen=True)
class LinearisedStudy:
    """Results of :func:`linearise_study`: the (N) study by statistical linearisation.

    Attributes
    ----------
    linearised : dict
        ``(layout, case, fluid) -> Linearised``: the linearised design of an S_i(N)
        (:class:`~nonlinear.linearise.Linearised`).
    ideal : dict
        ``(layout, case) -> ndarray, shape (6,)``: the exact RMS of the ideal S_i, in the
        order of :data:`lti.model.OUTPUTS`, SI units.
    f0 : float
        Seal friction of every device, N.
    veps : float or None
        Friction regularisation of the closure, m/s (None: the ideal ``f0 sgn v``).
    """

    linearised: dict
    ideal: dict
    f0: float
    veps: float | None

    def rms(self, layout: str, case: str, fluid: str) -> np.ndarray:
        """Return the RMS of one run.

        Parameters
        ----------
        layout : str
            Layout name, e.g. ``"S1"``.
        case : str
            Road case, e.g. ``"A10"``.
        fluid : str
            A fluid set, or ``"linear"`` for the ideal inerter's exact RMS.

        Returns
        -------
        ndarray, shape (6,)
            In the order of :data:`lti.model.OUTPUTS`, SI units.

        Raises
        ------
        ValueError
            If the run is not part of the study (the message lists the runs).
        """
        if fluid == "linear":
            return _run({k + ("linear",): v for k, v in self.ideal.items()},
                        (layout, case, fluid))
        return _run(self.linearised, (layout, case, fluid)).rms

    def change(self, layout: str, case: str, fluid: str) -> np.ndarray:
        """Return the relative change ``S_i(N) / S_i - 1`` of every RMS, against the ideal.

        Parameters
        ----------
        layout : str
            Layout name, e.g. ``"S1"``.
        case : str
            Road case, e.g. ``"A10"``.
        fluid : str
            A fluid set (``"linear"`` gives zeros).

        Returns
        -------
        ndarray, shape (6,)
            Dimensionless, in the order of :data:`lti.model.OUTPUTS`.
        """
        return self.rms(layout, case, fluid) / self.ideal[(layout, case)] - 1


def linearise_study(*, fluid_sets: Sequence[str] = FLUID_SETS,
                    layouts: Sequence[str] = NONLINEAR_LAYOUTS,
                    linear: Sequence[str] = LINEAR_LAYOUTS,
                    cases: Sequence[str] = tuple(ROAD_CASES), f0: float = DEFAULT_F0,
                    veps: float | None = DEFAULT_VEPS,
                    vehicle: HalfCar = HalfCar()) -> LinearisedStudy:
    """Compute the runs of :func:`run_study` by statistical linearisation, exactly.

    Each S_i(N) (``layouts`` x ``cases`` x ``fluid_sets``) is linearised
    (:func:`~nonlinear.linearise.linearise`) and solved exactly; every layout of
    ``linear`` and ``layouts`` gets its ideal inerter's exact RMS.

    Parameters
    ----------
    fluid_sets : sequence of str, default FLUID_SETS
        How the fluid parameters follow each inerter's b (``"table4"``, ``"geometry"``).
    layouts : sequence of str, default ("S1", "S2", "S3", "S3b")
        Layouts with fluid inerters.
    linear : sequence of str, default ("S0", "S1", "S2", "S3", "S3b")
        Layouts with ideal inerters.
    cases : sequence of str
        Road cases, keys of :data:`lti.paper.ROAD_CASES` (all four by default).
    f0 : float, default DEFAULT_F0
        Seal friction of every device, N.
    veps : float or None, default DEFAULT_VEPS
        Friction regularisation of the closure, m/s (default the simulator's, so that it
        predicts :func:`run_study`); None for the ideal ``f0 sgn v``.
    vehicle : HalfCar, optional
        The car (Table 2's by default).

    Returns
    -------
    LinearisedStudy
        The linearised S_i(N) and the ideal S_i's exact RMS.

    Raises
    ------
    LinearisationError
        If a design's linearisation does not converge (a ValueError).

    Examples
    --------
    >>> import numpy as np
    >>> from nonlinear.study import linearise_study
    >>> st = linearise_study(layouts=("S1",), linear=("S1",), cases=("A10",),
    ...                      fluid_sets=("table4",))
    >>> np.round(st.change("S1", "A10", "table4"), 2)  # S1(N) / S1 - 1
    array([ 0.01,  0.03, -0.07, -0.1 , -0.01, -0.01])
    """
    ideal, lin = {}, {}
    for case in cases:
        grade, u = ROAD_CASES[case]
        road = Road.iso(grade)
        for name in dict.fromkeys(tuple(linear) + tuple(layouts)):
            r = exact_rms(vehicle, Suspension(name), road, u)
            ideal[(name, case)] = np.array([r[k] for k in OUTPUTS])
        for mode in fluid_sets:
            for name in layouts:
                s = Suspension(name)
                lin[(name, case, mode)] = linearise(vehicle, s, fluid_for(s, mode, f0), road, u,
                                                    veps=veps)
    return LinearisedStudy(lin, ideal, float(f0), veps)
