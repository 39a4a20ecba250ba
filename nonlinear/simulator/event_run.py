"""A batch of designs integrated over a road event: the ETD2 engines with the contact ports
(:class:`EventEngine`) and the chunk loop over an event grid (:class:`EventRun`).

The grid is :func:`lti.transient.event_grid`'s: fine steps while a wheel is on the event,
coarse steps (a power of two of the fine one) where the road is level.  Each step length
has its own step matrices, so the run holds one engine per step length (the same designs;
each engine keeps its own friction slope levels, picked afresh from the state at every
step) and steps each sample with the engine of its length.  The road enters through the
event's exact coefficients (:class:`~.road_input.EventRoad`), the contact and bump-stop
forces through the first four ports (:mod:`.contact`).  After every chunk the run is
checked as a random-road run is (:func:`~.step_limits.check_run`: divergence, the explicit
quadratic damping's loop gain), and the outputs of its samples are stored: ``C x`` plus the
direct feed of every port force (the fluid law and the contact laws, not the splitting).

An :class:`EventRun` has the interface of :func:`~.cost.timed_chunks` (``step``,
``total_steps``, ``stopped``, ``level_seconds``, ``level_cpu``, ``advance``), so its wall
time is measured on its own first chunks, as :func:`~nonlinear.simulator.simulate`'s is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .case import Case
from .contact import WHEEL_ROADS, ContactLaw, EventSystem, contact_gains
from .integrator import Design, Discrete, Engine, nonlinear_force
from .road_input import EventRoad
from .step_limits import asymmetry_refusal, check_run, fastest_refusal

if TYPE_CHECKING:  # pragma: no cover - for type checkers only
    from lti.transient import EventGrid

__all__ = ["EventEngine", "EventRun", "event_level_check"]


def event_level_check(disc: Discrete, label: str, what: str) -> str:
    """Say why a friction slope level combination of an event run cannot be integrated.

    Only :data:`~.step_limits.FASTEST_MAX` applies (the event's input is exact, so the
    random road's noise-representation limit does not).

    Parameters
    ----------
    disc : Discrete
        Step matrices at the level combination.
    label : str
        The case's label, for the message.
    what : str
        Text naming the level combination in the message.

    Returns
    -------
    str
        The reason, or "" if it can be integrated.
    """
    return fastest_refusal(disc, label, what)[1]


class EventEngine(Engine):
    """Batched ETD2RK stepper whose first ports are the contact and bump-stop forces.

    One engine per step length; every design is one run.  The first
    :attr:`~.contact.ContactLaw.n_ports` ports follow ``law``, the rest are the inerters
    (and any asymmetric dampers).

    Parameters
    ----------
    designs : list of Design
        One per design, at this engine's step, made from the designs' event systems.
    veps : float
        Friction regularisation velocity, m/s.
    law : ContactLaw
        The contact and bump-stop laws.
    """

    def __init__(self, designs: list, veps: float, law: ContactLaw):
        super().__init__(designs, np.arange(len(designs)), veps, event_level_check)
        self.law = law
        self.fluid = self.nonlinear  # some inerter has c1 or f0, or a damper is asymmetric
        self.nonlinear = True  # the contact ports are nonlinear whatever the inerters

    def force(self, V: np.ndarray) -> np.ndarray:
        """Evaluate the explicit remainder: the inerters' (:meth:`Engine.force`) and the contacts'.

        Parameters
        ----------
        V : ndarray, shape (B, m, 1)
            Port readings of every run: the dynamic tyre loads (N) and strut travels (m) of
            the contact ports, then the inerters' velocities (m/s).

        Returns
        -------
        ndarray, shape (B, m, 1)
            The forces, N.
        """
        F = super().force(V) if self.fluid else np.zeros(V.shape)
        n = self.law.n_ports
        F[:, :n, 0] += self.law.forces(V[:, :n, 0])
        return F

    def drive(self, xf: np.ndarray, xr: np.ndarray) -> np.ndarray | None:
        """Return the road's share ``Gf xf + Gr xr`` of ``k`` steps.

        Parameters
        ----------
        xf, xr : ndarray, shape (k, B, P NB)
            The front and rear road coefficients (:meth:`~.road_input.EventRoad.coefficients`;
            a full car's two tracks side by side).

        Returns
        -------
        ndarray, shape (k, B, n, 1), or None
            The share, or None when the gains may change from step to step (friction slope
            levels): the engine then takes the coefficients step by step.
        """
        if self.adaptive:
            return None
        return (np.einsum("bnj,kbj->kbn", self.Gf, xf)
                + np.einsum("bnj,kbj->kbn", self.Gr, xr))[..., None]


class EventRun:
    """Designs integrated together over an event grid, chunk by chunk (module docstring).

    Parameters
    ----------
    cases : sequence of Case
        One per design (their labels name the runs in messages).
    systems : sequence of EventSystem
        One per design (:func:`~.contact.event_system`), on the same road filter.
    grid : lti.transient.EventGrid
        The event's samples: fine and coarse steps and the road elevations.
    law : ContactLaw
        The contact and bump-stop laws.
    veps : float
        Friction regularisation velocity, m/s.
    chunk_steps : int
        Most steps per chunk.
    inputs : ndarray, shape (K, w), optional
        The road under each wheel (m; default the grid's front and rear inputs): a full
        car's four in its corner order (:func:`lti.transient.side_inputs`).

    Attributes
    ----------
    values : ndarray, shape (N, p, K)
        Outputs at the grid's samples (filled as the run advances), SI units.
    ports : ndarray, shape (N, 2 w, K)
        What the contact laws read at the samples: the linear dynamic tyre loads (N) and
        the strut travels (m), each in the order of the law's wheels.
    """

    def __init__(self, cases: Sequence[Case], systems: Sequence[EventSystem], grid: EventGrid, law:
                 ContactLaw, veps: float, chunk_steps: int = 1000,
                 inputs: np.ndarray | None = None) -> None:
        self.grid, self.law, self.veps, self.chunk_steps = grid, law, veps, chunk_steps
        self.labels: list[str] = []
        for c in cases:
            assert c.label is not None  # Case.__post_init__ sets every label
            self.labels.append(c.label)
        steps = [grid.fine_step] + ([grid.coarse_step] if np.any(grid.coarse) else [])
        self.engines = [EventEngine([Design(c, h, veps, es.system) for c, es in
                                     zip(cases, systems)], veps, law) for h in steps]
        self.steps = steps
        eng = self.engines[0]
        B, n, mi = len(cases), eng.n, eng.mi
        p = len(systems[0].names)
        self.C, self.feed = np.zeros((B, p, n)), np.zeros((B, p, mi))
        for b, es in enumerate(systems):
            self.C[b, :, :es.system.C.shape[1]] = es.system.C
            self.feed[b, :, :es.feed.shape[1]] = es.feed
        s0 = systems[0].system
        wheels = grid.inputs if inputs is None else np.asarray(inputs, dtype=float)
        if wheels.shape[1] == 4:  # a full car: each track's front and rear wheel, a part
            wheels = wheels[:, list(WHEEL_ROADS)]
        sigma = float(np.reshape(s0.B1, (s0.A.shape[0], -1))[s0.n0, 0])
        self.road = EventRoad(wheels, grid.coarse, (steps + steps)[:2], s0.alpha, sigma, B)
        X = np.zeros((B, n))
        self.road.start(X)
        self.X = X[:, :, None]
        K = grid.times.size
        self.values, self.ports = np.empty((B, p, K)), np.empty((B, law.n_ports, K))
        self._store(self.X[None, :, :, 0], 0)
        self.step, self.stopped = 0, False

    @property
    def total_steps(self) -> int:
        """Steps of the run."""
        return self.grid.times.size - 1

    @property
    def level_seconds(self) -> float:
        """Wall time spent on friction slope levels met for the first time, s."""
        return sum(e.level_seconds for e in self.engines)

    @property
    def level_cpu(self) -> float:
        """And this thread's CPU time for them, s."""
        return sum(e.level_cpu for e in self.engines)

    def asymmetry_refusal(self) -> str:
        """Say why an asymmetric damper's explicit part is too stiff for a step ("" if not).

        Returns
        -------
        str
            :func:`~.step_limits.asymmetry_refusal` of the first design and step length
            that fails, or "".
        """
        for e in self.engines:
            for d, label in zip(e.designs, self.labels):
                why = asymmetry_refusal(d.base, label)
                if why:
                    return why
        return ""

    def contact_gains(self) -> np.ndarray:
        """Return the largest explicit loop gain of each contact port over the step lengths.

        Returns
        -------
        ndarray, shape (N, 2 w)
            :func:`~.contact.contact_gains` per design, worst of the step lengths.
        """
        return np.max([[contact_gains(d.base, self.law) for d in e.designs]
                       for e in self.engines], axis=0)

    def quadratic_gain(self) -> np.ndarray:
        """Return the largest loop gain of the explicit quadratic damping met, per design.

        Returns
        -------
        ndarray, shape (N,)
            The gain ``2 c1 |v| |diag(Cv G0)|``, worst of the ports and the step lengths.
        """
        return np.max([e.quadratic_gain().max(axis=1, initial=0.0) for e in self.engines],
                      axis=0)

    def _store(self, Xs: np.ndarray, k0: int) -> None:
        """Outputs and contact readings of the states ``Xs`` (k, N, n) at samples k0..."""
        eng = self.engines[0]
        V = np.einsum("bmn,kbn->kbm", eng.Cv, Xs)
        F = nonlinear_force(V, eng.c1[..., 0], eng.f0[..., 0], self.veps,
                            eng.ca[..., 0] if eng.asymmetric else None)
        n = self.law.n_ports
        F[:, :, :n] = self.law.forces(V[:, :, :n])
        j = slice(k0, k0 + Xs.shape[0])
        self.values[:, :, j] = (np.einsum("bpn,kbn->bpk", self.C, Xs)
                                + np.einsum("bpm,kbm->bpk", self.feed, F))
        self.ports[:, :, j] = V[:, :, :n].transpose(1, 2, 0)

    def advance(self, steps: int, progress: Callable[[int, int], object] | None = None) -> None:
        """Integrate ``steps`` more steps (at most to the end of the run).

        Parameters
        ----------
        steps : int
            Steps to take.
        progress : callable, optional
            ``progress(done, total)``, called after each chunk.

        Raises
        ------
        ValueError
            If a run check fails (:func:`~.step_limits.check_run`) or a new friction slope
            level combination cannot be integrated (:func:`event_level_check`).
        """
        end = min(self.step + steps, self.total_steps)
        coarse = self.grid.coarse.astype(int)
        Xc = self.X
        while self.step < end:
            k = min(self.chunk_steps, end - self.step)
            xf, xr = self.road.coefficients(k)
            which = coarse[self.step:self.step + k]
            drives = [e.drive(xf, xr) if np.any(which == j) else None
                      for j, e in enumerate(self.engines)]
            Xs = np.empty((k,) + Xc.shape[:2])
            with np.errstate(over="ignore", invalid="ignore"):
                for i in range(k):
                    j = which[i]
                    w = drives[j]
                    Xc = (self.engines[j].step(Xc, xf=xf[i], xr=xr[i]) if w is None
                          else self.engines[j].step(Xc, noise=w[i]))
                    Xs[i] = Xc[:, :, 0]
            self.X = Xc
            for e in np.unique(which):
                check_run(self.engines[e], Xc, self.labels, self.steps[e], self.step + k)
            self._store(Xs, self.step + 1)
            self.step += k
            if progress is not None:
                progress(self.step, self.total_steps)
