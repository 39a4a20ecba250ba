"""A batch of runs being integrated: the chunk loop (:class:`BatchRun`) and the outputs it
gathers as it goes (:class:`OutputSums`).

The runs are cases x seeds, case-major (all seeds of the first case first).  Each chunk of
at most ``chunk_steps`` steps draws the road inputs' coefficients at once
(:mod:`.road_input`), steps every run with the :class:`~.integrator.Engine`, checks the
run (:func:`.step_limits.check_run`) and adds the outputs after the burn-in to the batch
sums of squares and the stored samples (or streams them to a ``sink``).  Both
:func:`~nonlinear.simulator.simulate` and the on-the-spot cost measurement
(:func:`~nonlinear.simulator.cost.measure_step_cost`) run this loop.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from lti.errors import InputError

from .integrator import Engine, nonlinear_force
from .road_input import combined_coefficients, road_inputs
from .settings import Request
from .step_limits import check_run, level_refusal

__all__ = ["OutputSums", "BatchRun"]


def sample_width(discs) -> tuple[int, int]:
    """The outputs p and the roads r of a batch's samples: the half car's 6 and 2 (a
    quarter car's in the same rows), a full car's 11 and 4."""
    return (max(d.C.shape[0] for d in discs), max(d.road_rows.shape[0] for d in discs))


def _output_matrix(disc, n_seeds: int, n: int, mi: int):
    """Per run: C8 (B, p + r, n), the p outputs, then the road elevation under the wheels
    (:func:`sample_width`), and Df (B, p, mi), the direct feed of the port forces into the
    outputs (nonzero for the body's accelerations when an inerter acts on the body itself,
    ``k | c | b``, or an asymmetric damper does)."""
    runs = [d for d in disc for _ in range(n_seeds)]
    p, r = sample_width(disc)
    C8 = np.zeros((len(runs), p + r, n))
    Df = np.zeros((len(runs), p, mi))
    feeds = [(d.model.Df if d.feed is None else d.feed) if d.Cv.shape[0] else None
             for d in disc]
    for b, d in enumerate(runs):
        C8[b, :d.C.shape[0], : d.C.shape[1]] = d.C
        C8[b, p:p + d.road_rows.shape[0], : d.road_rows.shape[1]] = d.road_rows
        f = feeds[b // n_seeds]
        if f is not None:
            Df[b, :f.shape[0], : f.shape[1]] = f
    return C8, Df


class OutputSums:
    """The outputs of a batch so far: per-batch sums of squares and the stored samples.

    Parameters
    ----------
    rq : Request
        The request (its settings: seeds, batches, store, store_every, sink).
    eng : Engine
        The batch's engine (its port matrices and fluid law, for the direct feed).
    discs : list of Discrete
        The plain step matrices of each case (their output matrices).

    Attributes
    ----------
    batch_ms : ndarray, shape (runs, batches, p)
        Sums of the squared p outputs (the half car's six, a full car's eleven) over each
        batch of ``per_batch`` steps.
    batch_sum : ndarray, shape (runs, batches, p)
        Sums of the outputs over each batch (their means: a mean strut deflection, the
        jacking of asymmetric dampers).
    y : ndarray, shape (runs, stored samples, len(store))
        Samples of the p + r columns picked by ``store`` (the outputs, then the road under
        the wheels), every ``store_every`` steps (none when a sink receives them).
    """

    def __init__(self, rq: Request, eng: Engine, discs: list):
        s = rq.settings
        self.rq, self.ns = rq, len(s.seeds)
        self.C8, Df = _output_matrix(discs, self.ns, eng.n, eng.mi)
        self.feed = ((eng, Df) if eng.nonlinear
                     and np.any(np.abs(Df) > 1e-12 * (np.abs(self.C8).max())) else None)
        runs = self.C8.shape[0]
        self.n_store = rq.n_run // s.store_every
        self.y = np.zeros((runs, 0 if s.sink else self.n_store, len(s.columns)))
        self.per_batch = rq.n_run // s.batches
        self.p = p = sample_width(discs)[0]
        self.batch_ms = np.zeros((runs, s.batches, p))
        self.batch_sum = np.zeros((runs, s.batches, p))

    def add(self, Xs: np.ndarray, j0: int) -> None:
        """Add a chunk's outputs after the burn-in to the batch sums and the stored samples.

        With a feed, the direct feed ``Df F(Cv x)`` of the inerter forces is added to the
        outputs.  Stored samples go to the settings' ``sink`` when there is one.

        Parameters
        ----------
        Xs : ndarray, shape (k, B, n)
            States after each of the chunk's steps.
        j0 : int
            Step ``i`` of the chunk is step ``j0 + i`` after the burn-in (negative during
            the burn-in, whose steps are not counted).
        """
        rq, s = self.rq, self.rq.settings
        keep = np.arange(Xs.shape[0]) + j0 >= 0
        if not np.any(keep):
            return
        js = np.arange(Xs.shape[0])[keep] + j0
        Y = np.einsum("bpn,kbn->kbp", self.C8, Xs[keep])
        if self.feed is not None:
            eng, Df = self.feed
            V = np.einsum("bmn,kbn->kbm", eng.Cv, Xs[keep])
            F = nonlinear_force(V, eng.c1[..., 0], eng.f0[..., 0], eng.veps,
                                eng.ca[..., 0] if eng.asymmetric else None)
            Y[:, :, :self.p] += np.einsum("bpm,kbm->kbp", Df, F)
        q, p = js // self.per_batch, self.p
        for qq in np.unique(q[q < s.batches]):
            self.batch_ms[:, qq] += (Y[q == qq, :, :p] ** 2).sum(axis=0)
            self.batch_sum[:, qq] += Y[q == qq, :, :p].sum(axis=0)
        sidx = (js + 1) % s.store_every == 0
        dest = (js[sidx] + 1) // s.store_every - 1
        good = dest < self.n_store
        if not np.any(good):
            return
        ys = Y[sidx][good][:, :, list(s.columns)].transpose(1, 0, 2)  # (B, k', columns)
        if s.sink is not None:
            t = rq.n_burn * rq.dt + (dest[good] + 1) * s.store_every * rq.dt
            s.sink(t, ys.reshape(len(rq.cases), self.ns, ys.shape[1], ys.shape[2]))
        else:
            self.y[:, dest[good]] = ys


class BatchRun:
    """Cases x seeds integrated together, chunk by chunk (module docstring).

    Parameters
    ----------
    rq : Request
        The resolved request.
    designs : list of Design
        One per case, at the request's step, already checked.
    x0 : ndarray, optional
        Initial state, (cases x seeds, n) values, case-major; default: the vehicle at rest
        and each road input's start (stationary random roads).
    chunk_steps : int
        Most steps per chunk.
    probe : bool
        A throwaway run (the cost measurement, repeated by the real one): a failed run
        check (divergence, explicit gain) stops it, ``stopped`` True, instead of raising
        (the real run raises it after its first chunk).

    Raises
    ------
    ValueError
        If ``x0`` does not hold cases x seeds x n finite values.
    """

    def __init__(self, rq: Request, designs: list, x0: np.ndarray | None = None,
                 chunk_steps: int = 5000, probe: bool = False) -> None:
        s = rq.settings
        ns = len(s.seeds)
        self.rq, self.chunk_steps, self.probe, self.stopped = rq, chunk_steps, probe, False
        self.run_design = np.repeat(np.arange(len(designs)), ns)
        self.eng = Engine(designs, self.run_design, s.veps, level_refusal)
        discs = [d.base for d in designs]
        nb, n = len(self.run_design), self.eng.n
        seed_of = np.tile(np.arange(ns), len(designs))
        cases = [rq.cases[j] for j in self.run_design]
        self.labels = [c.label for c in cases]
        self.inputs = road_inputs(s.seeds, cases, [discs[j] for j in self.run_design],
                                  seed_of, rq.dt, rq.p_sub)
        if x0 is None:
            X = np.zeros((nb, n))
            for source in self.inputs:
                source.start(X)
        else:
            X = np.asarray(x0, dtype=float)
            if X.size != nb * n or not np.all(np.isfinite(X)):
                raise InputError(f"x0 must hold {nb} x {n} finite values (cases x seeds, "
                                 f"largest augmented state), got shape {np.shape(x0)}")
            X = X.reshape(nb, n)
        self.outputs = OutputSums(rq, self.eng, discs)
        self.X = X[:, :, None]
        self.step = 0

    @property
    def total_steps(self) -> int:
        """Steps per run, burn-in included."""
        return self.rq.total_steps

    @property
    def level_seconds(self) -> float:
        """Wall time spent on friction slope levels met for the first time, s."""
        return self.eng.level_seconds

    @property
    def level_cpu(self) -> float:
        """And this thread's CPU time for them, s."""
        return self.eng.level_cpu

    def advance(self, steps: int, progress: Callable[[int, int], object] | None = None) -> None:
        """Integrate ``steps`` more steps (at most to the end of the run).

        Parameters
        ----------
        steps : int
            Steps to take per run.
        progress : callable, optional
            ``progress(done_steps, total_steps)`` (per run, burn-in included), called after
            each chunk.

        Raises
        ------
        ValueError
            If a run check fails (:func:`~.step_limits.check_run`: divergence, the explicit
            loop gain) or a new friction slope level combination fails the step limits; a
            probe's failed run check sets ``stopped`` instead.
        """
        rq, eng = self.rq, self.eng
        total = rq.total_steps
        end = min(self.step + steps, total)
        nb, n = self.X.shape[0], eng.n
        Xc = self.X
        while self.step < end and not self.stopped:
            k = min(self.chunk_steps, end - self.step)
            xf, xr = combined_coefficients(self.inputs, k)
            w = None
            if not eng.adaptive:
                w = (np.einsum("bnj,kbj->kbn", eng.Gf, xf)
                     + np.einsum("bnj,kbj->kbn", eng.Gr, xr))[..., None]
            Xs = np.empty((k, nb, n))
            with np.errstate(over="ignore", invalid="ignore"):
                for i in range(k):
                    if w is not None:
                        Xc = eng.step(Xc, noise=w[i])
                    else:
                        Xc = eng.step(Xc, xf=xf[i], xr=xr[i])
                    Xs[i] = Xc[:, :, 0]
            self.X = Xc
            try:
                check_run(eng, Xc, self.labels, rq.dt, self.step + k)
            except ValueError:
                if not self.probe:
                    raise
                self.stopped = True
                return
            self.outputs.add(Xs, self.step - rq.n_burn)
            self.step += k
            if progress is not None:
                progress(self.step, total)
