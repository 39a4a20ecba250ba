"""Benchmark of the road-event responses (issue 17): rows of timings, no file written.

Measured in one run, side by side: one event for one design (in-process wall time, with and
without the metrics), and a swarm of 40 designs on one event, batched, against 40 calls of
python-control's ``forced_response`` on a uniform grid at our fine step (the step a uniform
grid needs for the same input accuracy), over the same duration.  The rows also give the
largest difference between the two on the common samples, relative to each output's peak.
"""

from __future__ import annotations

import time

import numpy as np

from lti.event_metrics import event_metrics
from lti.events import Bump
from lti.norm import design_arrays
from lti.problem import default_bounds
from lti.suspension import Suspension
from lti.transient import event_response, event_response_batch
from lti.vehicle import HalfCar

from .tools import timeit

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


def bench_events(n_designs: int = 40, seed: int = 0) -> list[dict]:
    """Timings of the event responses (module docstring).

    Parameters
    ----------
    n_designs : int
        Size of the swarm (random S1 designs inside the paper's bounds).
    seed : int
        Seed of the swarm.

    Returns
    -------
    list of dict
        One row per case: ``case``, ``designs``, ``samples``, ``seconds`` (wall time of the
        whole call, median of repeats), ``per_design`` (s) and ``note``.
    """
    v, s1, event, u = HalfCar(), Suspension("S1"), Bump(0.08, 0.5), 10.0
    rows = []
    one, _ = timeit(lambda: event_response(v, s1, event, u, weighted=True, point=0.5))
    r = event_response(v, s1, event, u, weighted=True, point=0.5)
    with_m, _ = timeit(lambda: event_metrics(event_response(v, s1, event, u, weighted=True,
                                                            point=0.5)))
    rows += [dict(case="one design, bump, 9 outputs (6 + 3 weighted)", designs=1,
                  samples=r.times.size, seconds=one, per_design=one,
                  note=f"fine step {r.fine_step * 1e3:.3f} ms, coarse "
                       f"{r.coarse_step * 1e3:.3f} ms, {r.times[-1]:.2f} s"),
             dict(case="one design, bump, response + all metrics", designs=1,
                  samples=r.times.size, seconds=with_m, per_design=with_m, note="")]
    net = s1.network
    lo, hi = default_bounds(net)
    rng = np.random.default_rng(seed)
    P = lo + (hi - lo) * rng.random((n_designs, len(lo)))
    Q = lo + (hi - lo) * rng.random((n_designs, len(lo)))
    n = n_designs
    t_b, _ = timeit(lambda: event_response_batch(v, net, P, net, Q, event, u,
                                                 duration=DURATION), 5)
    b = event_response_batch(v, net, P, net, Q, event, u, duration=DURATION)
    h, t_end = b.grid.fine_step, b.times[-1]
    t_u, _ = timeit(lambda: event_response_batch(v, net, P, net, Q, event, u, step=h,
                                                 coarse=False, duration=t_end), 3)
    start = time.perf_counter()
    t_ref, y_ref = _forced_all(v, net, P, Q, event, u, h, t_end)
    t_fr = time.perf_counter() - start
    k = np.round(b.times / h).astype(int)
    diff = float((np.abs(b.values - y_ref[:, :, k]).max(axis=2)
                  / np.abs(y_ref).max(axis=2)).max())
    rows += [dict(case=f"swarm of {n} S1 designs, bump, batched", designs=n,
                  samples=b.times.size, seconds=t_b, per_design=t_b / n,
                  note=f"{t_end:.1f} s, fine/coarse grid"),
             dict(case=f"swarm of {n}, batched, uniform grid at the fine step", designs=n,
                  samples=int(round(t_end / h)) + 1, seconds=t_u, per_design=t_u / n,
                  note="the same grid as the reference below"),
             dict(case=f"{n} calls of control.forced_response, uniform fine step",
                  designs=n, samples=t_ref.size, seconds=t_fr, per_design=t_fr / n,
                  note=f"largest difference from the batched run {diff:.1e} of the peak; "
                       f"speed-up of the batched run {t_fr / t_b:.0f}x")]
    return rows


if __name__ == "__main__":  # pragma: no cover - a manual run prints the rows
    for row in bench_events():
        print(row)
