"""Benchmark of the road-event responses (issue 17): rows of timings, no file written.

Measured in one run, side by side: one event for one design (in-process wall time, with and
without the metrics), and a swarm of 40 designs on one event, batched, against 40 calls of
python-control's ``forced_response`` on a uniform grid at our fine step (the step a uniform
grid needs for the same input accuracy), over the same duration.  The rows also give the
largest difference between the two on the common samples, relative to each output's peak.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from lti.event_metrics import event_metrics
from lti.events import Bump
from lti.norm import design_arrays
from lti.suspension import Suspension
from lti.transient import event_response, event_response_batch
from lti.vehicle import HalfCar

from .tools import clock, designs, timeit

__all__ = ["bench_events", "DURATION"]

#: Length of the swarm's runs, s: fixed, so that a slowly decaying random design does not
#: stretch every run (and the uniform-grid reference's memory) to its decay.
DURATION = 5.0


def _forced_all(vehicle, net, P, Q, event, u, h, t_end):
    """Outputs (N, 6, K) of each design by ``control.forced_response``, uniform step h."""
    import control  # lazy: only this benchmark's reference needs python-control

    (_, A, E, C, D), = design_arrays(vehicle, net, P, net, Q)
    t = np.arange(int(round(t_end / h)) + 1) * h
    U = np.vstack([event.elevation(u * t), event.elevation(u * t - vehicle.wheelbase)])
    return t, np.array([control.forced_response(control.ss(A[i], E[i], C[i], D[i]), t,
                                                U).outputs for i in range(len(P))])


def _row(case: str, n: int, samples: int, seconds: float, note: str = "") -> list:
    return [case, n, samples, f"{seconds * 1e3:.1f}", f"{seconds / n * 1e3:.2f}", note]


def bench_events(n_designs: int = 40, seed: int = 0) -> list[list]:
    """Timings of the event responses (module docstring).

    Parameters
    ----------
    n_designs : int
        Size of the swarm (random S1 designs inside the paper's bounds).
    seed : int
        Seed of the swarm.

    Returns
    -------
    list of list
        One row of markdown cells per case: case, designs, samples, wall time of the whole
        call (median of repeats, ms), per design (ms) and a note.
    """
    v, s1, event, u = HalfCar(), Suspension("S1"), Bump(0.08, 0.5), 10.0
    one = partial(event_response, v, s1, event, u, weighted=True, point=0.5)
    r = one()
    rows = [_row("one design, bump, 9 outputs (6 + 3 weighted)", 1, r.times.size, timeit(one)[0],
                 f"fine step {r.fine_step * 1e3:.3f} ms, coarse {r.coarse_step * 1e3:.3f} ms, "
                 f"{r.times[-1]:.2f} s"),
            _row("one design, bump, response + all metrics", 1, r.times.size,
                 timeit(lambda: event_metrics(one()))[0])]
    n = n_designs
    net, P, Q = designs(s1.network, n, seed)
    swarm = partial(event_response_batch, v, net, P, net, Q, event, u)
    t_b, b = timeit(partial(swarm, duration=DURATION), 5)[0], swarm(duration=DURATION)
    h, t_end = b.grid.fine_step, b.times[-1]
    t_u = timeit(partial(swarm, step=h, coarse=False, duration=t_end), 3)[0]
    t_fr, (t_ref, y_ref) = clock(partial(_forced_all, v, net, P, Q, event, u, h, t_end))
    k = np.round(b.times / h).astype(int)
    diff = float((np.abs(b.values - y_ref[:, :, k]).max(axis=2)
                  / np.abs(y_ref).max(axis=2)).max())
    return rows + [
        _row(f"swarm of {n} S1 designs, bump, batched", n, b.times.size, t_b,
             f"{t_end:.1f} s, fine/coarse grid"),
        _row(f"swarm of {n}, batched, uniform grid at the fine step", n,
             int(round(t_end / h)) + 1, t_u, "the same grid as the reference below"),
        _row(f"{n} calls of control.forced_response, uniform fine step", n, t_ref.size, t_fr,
             f"largest difference from the batched run {diff:.1e} of the peak; "
             f"speed-up of the batched run {t_fr / t_b:.0f}x")]
