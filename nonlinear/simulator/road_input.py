"""What drives the road filters: the road inputs of a batch of runs, behind one small interface.

The interface (:class:`RoadInput`)
----------------------------------
A road input enters a step only through its coefficients on the four noise functions of
:func:`~nonlinear.simulator.integrator.noise_basis`, front and rear, shape (k, runs, P NB)
per chunk of k steps; the engine multiplies them by the current step matrices' gains
(``Gf``, ``Gr``, which include each friction slope level's), and several inputs add up
(:func:`combined_coefficients`).  Besides, an input may add a share to the initial state
(:meth:`RoadInput.start`).  So a new kind of road input is one new subclass, added to the
list that :func:`road_inputs` builds for a batch.

The inputs are the random road (:class:`WhiteNoiseRoad`) and a deterministic road event
(:class:`EventRoad`, e.g. a speed bump: front elevation ``z(t)`` piecewise linear in time,
rear ``z(t - tau)``).  The event needs no new gains: the road filter is ``z_w' = -alpha
z_w + sigma w``, so driving it with ``u = z' + alpha z`` adds ``z(t)`` to its state (and
so to the tyre loads, read from that state): over a step ``int_0^h e^{-alpha(h-s)} u ds =
z(h) - e^{-alpha h} z(0)``.  Within a step in which ``z`` is linear (the samples of an
:class:`lti.transient.EventGrid`, a first-order hold), ``u`` is linear too and lies in the
span of the four functions (which holds the constants and ``s``), so its coefficients
``int_0^h psi_j(s) u(s) ds / sigma`` are exact and so is the response of the linear part:
the first-order-hold response of :mod:`lti.transient`.  Its ``start`` adds nothing: every
event starts level at zero (:mod:`lti.events`).

White noise: common random numbers
----------------------------------
Every case with the same seed sees the same white noise: common random numbers across
layouts.  Per seed, one stream runs forward from t = 0 and one backward from t = 0 (the
noise before t = 0 that the rear wheel meets first), both in fine-step units
(``noise_dt``), so the road is the same whatever the batch's cases, their lags or dt.  An
independent rear road (``Case.independent``) has its own stream per seed,
``default_rng([seed, 2])`` (first its initial value).  One draw depends on the batch: the
stationary start of the road filter (the rear's, or an independent case's front), taken
from the backward stream after the history of the batch's longest delay, so a case in a
batch of other delays starts from another road value (the burn-in removes the start's
transient; every sample after it is the same road's).

A full car's second road part (the tracks' antisymmetric part, :mod:`lti.tracks`) has
streams of its own, ``default_rng([seed, 10])`` forward, ``[seed, 11]`` backward, ``[seed,
12]`` for an independent rear; the first part's are the half car's, so a full car on
identical tracks meets the half car's road, sample by sample.  Its coherence filters start
stationary given their road filter's state (the conditional Gaussian of the chain's
Lyapunov covariance, normals from ``default_rng([seed, 10 j + 3])``); the front copy's
correlation with the road history of the delay is left to the burn-in.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from lti.errors import InputError

from .case import Case
from .integrator import NB, Discrete, noise_basis

__all__ = ["RoadInput", "WhiteNoiseRoad", "EventRoad", "combined_coefficients", "road_inputs",
           "aggregation"]


class RoadInput(ABC):
    """A road input of a batch of runs (module docstring: the interface)."""

    @abstractmethod
    def start(self, X: np.ndarray) -> None:
        """Add this input's share of the initial state to ``X``, in place.

        Called once, before the first :meth:`coefficients`.

        Parameters
        ----------
        X : ndarray, shape (runs, n)
            Initial states of the runs (vehicle states, then the road filters: two per road
            part).
        """

    @abstractmethod
    def coefficients(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Return the front and rear coefficients of the next ``k`` steps.

        Parameters
        ----------
        k : int
            Number of steps (one chunk).

        Returns
        -------
        xf, xr : ndarray, shape (k, runs, P NB)
            Coefficients of the front and rear road filter's input on the noise basis
            functions, in units of the unit white noise of the filter (``u / sigma``).
        """


def combined_coefficients(inputs: Sequence[RoadInput], k: int) -> tuple[np.ndarray, np.ndarray]:
    """Return the summed front and rear coefficients of several road inputs.

    Parameters
    ----------
    inputs : sequence of RoadInput
        The inputs of one batch (at least one), each advanced by ``k`` steps.
    k : int
        Number of steps.

    Returns
    -------
    xf, xr : ndarray, shape (k, runs, P NB)
        Sums of :meth:`RoadInput.coefficients` of every input.
    """
    xf, xr = inputs[0].coefficients(k)
    for extra in inputs[1:]:
        f, r = extra.coefficients(k)
        xf, xr = xf + f, xr + r
    return xf, xr


def aggregation(alpha: float, h_fine: float, p: int, nodes: int = 24) -> np.ndarray:
    """Return the exact map from the noise coefficients of p fine steps to one coarse step's.

    The coarse basis functions restricted to each fine step lie in the span of the fine
    basis (same exponential rate, polynomials of degree <= 2), so the map is exact up to
    rounding.

    Parameters
    ----------
    alpha : float
        Road filter pole, 1/s.
    h_fine : float
        Fine step, s (the coarse step is ``p * h_fine``).
    p : int
        Fine steps per coarse step.
    nodes : int, default 24
        Gauss-Legendre nodes per fine step.

    Returns
    -------
    ndarray, shape (NB, p * NB)
        ``T`` with coarse coefficients ``= T @ fine`` (the fine steps' coefficients
        concatenated in time order).  Orthonormal bases make ``T`` have orthonormal rows,
        so independent unit normals stay independent unit normals.

    Examples
    --------
    >>> import numpy as np
    >>> from nonlinear.simulator.road_input import aggregation
    >>> T = aggregation(alpha=2.0, h_fine=5e-4, p=4)
    >>> T.shape, bool(np.allclose(T @ T.T, np.eye(4)))
    ((4, 16), True)
    """
    _, _, psic = noise_basis(alpha, p * h_fine, panels=p, nodes=nodes)
    _, wf, psif = noise_basis(alpha, h_fine, nodes=nodes)
    T = np.zeros((NB, p, NB))
    for q in range(p):
        T[:, q, :] = (psic[:, q * nodes : (q + 1) * nodes] * wf) @ psif.T
    return T.reshape(NB, p * NB)


def _aggregation_for(cases, dt, p_sub):
    if p_sub == 1:
        return None
    alphas = {c.road.pole(c.speed) for c in cases}
    if len(alphas) != 1:
        raise InputError("noise_dt needs all cases on the same road filter pole (speed)")
    return aggregation(alphas.pop(), dt / p_sub, p_sub)


class WhiteNoiseRoad(RoadInput):
    """Per-step white-noise coefficients, the same whatever the batch (common random numbers).

    Parameters
    ----------
    seeds : sequence of int
        The batch's distinct seeds; one forward, one backward (and, for independent rear
        roads, one rear) stream each.
    cases, discs : sequence of Case, of Discrete
        Per run: its case and its plain step matrices.
    seed_of : ndarray of int, shape (runs,)
        Index into ``seeds`` of each run.
    dt : float
        Step, s.
    p_sub : int
        Fine noise steps per step (``dt / noise_dt``).
    """

    def __init__(self, seeds: Sequence[int], cases: Sequence[Case], discs: Sequence[Discrete],
                 seed_of: np.ndarray, dt: float, p_sub: int) -> None:
        self.cases, self.discs, self.seed_of = list(cases), list(discs), seed_of
        self.lags = np.array([d.lag for d in discs])
        self.indep = np.array([c.independent for c in cases], dtype=bool)
        self.p_sub, self.Tagg = p_sub, _aggregation_for(cases, dt, p_sub)
        self.parts = P = max(d.parts for d in discs)
        maxlag = int(self.lags.max())
        # part 0's streams are the half car's; part j's have keys of their own
        self.fwd = [[np.random.default_rng(s if j == 0 else [s, 10 * j]) for j in range(P)]
                    for s in seeds]
        self.back = [[np.random.default_rng([s, 10 * j + 1]) for j in range(P)] for s in seeds]
        self.rear = ([[np.random.default_rng([s, 10 * j + 2]) for j in range(P)]
                      for s in seeds] if self.indep.any() else [])
        self.z0_rear = [[r.standard_normal() for r in rs] for rs in self.rear]
        self.hist = np.stack([np.concatenate(
            [self._coarse(r.standard_normal((maxlag * p_sub, NB))[::-1]
                          .reshape(maxlag, p_sub * NB)) for r in rs], axis=1)
            for rs in self.back], axis=1)  # (maxlag, seeds, P NB)
        self.maxlag = maxlag
        self.filter_start = [[np.random.default_rng([s, 10 * j + 3]) for j in range(P)]
                             for s in seeds]

    def _coarse(self, fine):  # (k, p_sub * NB) fine-step normals -> (k, NB) coefficients
        return fine if self.p_sub == 1 else fine @ self.Tagg.T

    def _draw(self, streams, k: int) -> np.ndarray:
        """(k, seeds, P NB): each seed's parts' coefficients of the next ``k`` steps."""
        return np.stack([np.concatenate([self._coarse(r.standard_normal((k, self.p_sub * NB)))
                                         for r in rs], axis=1) for rs in streams], axis=1)

    def start(self, X: np.ndarray) -> None:
        """Start the roads stationary; a delayed front road is the rear's road ``tau`` later.

        Parameters
        ----------
        X : ndarray, shape (runs, n)
            Initial states; the road filter states (``n0 + 2 j``, ``n0 + 2 j + 1`` of road
            part ``j``) and a full car's coherence filters' get the stationary draw added,
            in place.
        """
        z0 = [[r.standard_normal() for r in rs] for rs in self.back]
        # every coherence filter state of the batch's largest start (a stream's first draws
        # are the same however many are drawn: no number depends on the batch)
        need = max((sum(len(st) for _, st, _, _ in d.starts) for d in self.discs), default=0)
        zf = [[r.standard_normal(need) for r in rs] for rs in self.filter_start]
        for b, (d, case) in enumerate(zip(self.discs, self.cases)):
            sd = math.sqrt(case.road.variance())
            s = self.seed_of[b]
            for j in range(d.parts):  # part j's front and rear road filter
                i0, i1 = d.n0 + 2 * j, d.n0 + 2 * j + 1
                if case.independent:
                    X[b, i0] += sd * z0[s][j]
                    X[b, i1] += sd * self.z0_rear[s][j]
                    continue
                phi, g = d.Phi[i0, i0], d.Gf[i0, j * NB]
                xi = self.hist[self.maxlag - d.lag:, s, j * NB]
                zr = sd * z0[s][j]
                X[b, i1] += zr
                X[b, i0] += (phi**d.lag * zr
                             + g * np.sum(phi ** np.arange(d.lag - 1, -1, -1) * xi))
            used = [0] * d.parts
            for road, states, gain, L in d.starts:  # coherence filters: stationary given road
                j = (road - d.n0) // 2
                z = zf[s][j][used[j]:used[j] + len(states)]
                used[j] += len(states)
                X[b, states] += gain * X[b, road] + L @ z

    def coefficients(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Return the front and rear noise coefficients of the next ``k`` steps.

        Parameters
        ----------
        k : int
            Number of steps.

        Returns
        -------
        xf, xr : ndarray, shape (k, runs, P NB)
            Unit normal coefficients; the rear's are the front's ``lag`` steps earlier (or
            an independent stream's).
        """
        seed_of, lags, indep = self.seed_of, self.lags, self.indep
        new = self._draw(self.fwd, k)
        allxi = np.concatenate([self.hist, new], axis=0)
        xf = new[:, seed_of, :]  # front: this step's coefficients
        idx = self.maxlag - lags[None, :] + np.arange(k)[:, None]  # rear: lag steps earlier
        xr = allxi[idx, seed_of[None, :], :]
        if self.rear:
            rr = self._draw(self.rear, k)
            xr[:, indep] = rr[:, seed_of[indep], :]
        self.hist = allxi[allxi.shape[0] - self.maxlag:]
        return xf, xr


class EventRoad(RoadInput):
    """The coefficients of a road event on a grid of fine and coarse steps (module docstring).

    Parameters
    ----------
    inputs : ndarray, shape (K, 2 P)
        Front and rear road elevation at the grid's samples, m (the first row zero); with
        ``P`` road parts (a full car's two tracks), each part's front then rear column.
    coarse : ndarray of bool, shape (K - 1,)
        Whether each step is a coarse one.
    steps : tuple of float
        The fine and the coarse step, s (the step matrices' own ``h``).
    alpha, sigma : float
        Road filter pole (1/s) and noise gain (m s^-1/2) of every run.
    runs : int
        Number of runs (all see the same event).

    Raises
    ------
    ValueError
        If the first row of ``inputs`` is not zero.
    """

    def __init__(self, inputs: npt.ArrayLike, coarse: npt.ArrayLike, steps: Sequence[float],
                 alpha: float, sigma: float, runs: int) -> None:
        self.w = np.asarray(inputs, dtype=float)
        if np.any(self.w[0] != 0.0):
            raise InputError(f"a road event must start level at zero under both wheels (the car "
                             f"at rest in its static equilibrium), got {self.w[0]!r} m")
        self.coarse = np.asarray(coarse, dtype=bool)
        self.alpha, self.sigma, self.runs, self.k = alpha, sigma, runs, 0
        self.moments = []  # per step length: int psi_j ds and int psi_j s/h ds
        for h in steps:
            s, wq, psi = noise_basis(alpha, h)
            self.moments.append((h, psi @ wq, psi @ (wq * s / h)))

    def start(self, X: np.ndarray) -> None:
        """Add nothing: the road is level at zero when the run starts.

        Parameters
        ----------
        X : ndarray, shape (runs, n)
            Initial states, left unchanged.
        """

    def coefficients(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Return the front and rear coefficients of the next ``k`` steps of the event.

        Parameters
        ----------
        k : int
            Number of steps.

        Returns
        -------
        xf, xr : ndarray, shape (k, runs, P NB)
            Exact coefficients of ``(z' + alpha z) / sigma`` (read-only broadcasts: every
            run the same), each part's ``NB`` side by side.
        """
        j = slice(self.k, self.k + k)
        z0, dz = self.w[j], np.diff(self.w[self.k:self.k + k + 1], axis=0)  # (k, 2 P)
        out = np.zeros((k, self.w.shape[1], NB))
        for which, (h, a, b) in enumerate(self.moments):
            on = self.coarse[j] == bool(which)
            out[on] = (((dz[on] / h + self.alpha * z0[on])[..., None] * a
                        + self.alpha * dz[on][..., None] * b) / self.sigma)
        self.k += k
        P = self.w.shape[1] // 2
        shape = (k, self.runs, P * NB)
        return (np.broadcast_to(out[:, None, 0::2].reshape(k, 1, P * NB), shape),
                np.broadcast_to(out[:, None, 1::2].reshape(k, 1, P * NB), shape))


def road_inputs(seeds: Sequence[int], cases: Sequence[Case], discs: Sequence[Discrete],
                seed_of: np.ndarray, dt: float, p_sub: int) -> list[RoadInput]:
    """Return the road inputs of a batch: today the random road alone.

    A new kind of input is added here.

    Parameters
    ----------
    seeds : sequence of int
        The batch's distinct seeds.
    cases, discs : sequence of Case, of Discrete
        Per run: its case and its plain step matrices.
    seed_of : ndarray of int, shape (runs,)
        Index into ``seeds`` of each run.
    dt : float
        Step, s.
    p_sub : int
        Fine noise steps per step.

    Returns
    -------
    list of RoadInput
        ``[WhiteNoiseRoad(...)]``.
    """
    return [WhiteNoiseRoad(seeds, cases, discs, seed_of, dt, p_sub)]
