"""``halfcar simulate``: one design with fluid inerters on a random road (application layer).

Parse -> the design and the scenario -> :func:`nonlinear.sim_check.simulate_design` ->
:func:`~.common.emit`.  ``--out run.csv`` streams the stored samples into the file as they
are computed: the header (which holds the step, chosen before the run) first, then every
chunk after it, into a temporary file beside the target that is renamed over it at the
end (:func:`lti.files.atomic_writer`).  So the disk needs room for one copy of the file,
not two, a failure (a full disk, Ctrl-C, SIGTERM) leaves the old file as it was and no
temporary file behind, and the error line names the file.  ``run.npz`` is written at the
end, the same way.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from lti.app.policy import refuser
from lti.errors import InputError
from nonlinear.sim_check import STORE_EVERY, sample_columns, simulate_design
from nonlinear.simulator import DEFAULT_DT

from .common import (
    checked_output,
    emit,
    scenario_of,
    suspension_of,
    vehicle_lines,
    write_atomic,
)
from .parsing import parse_fluid

__all__ = ["cmd_simulate", "default_step"]

#: The simulator's API words and their CLI spelling, for its messages.
_CLI_WORDS = (("damper_asymmetry", "--damper-asymmetry"),
              ("default_dt() picks one", "omit --dt for a converged step"),
              ("or use default_dt()", "or omit --dt"), ("use independent=True", "--independent"))


def default_step(tau: float, target: float = DEFAULT_DT) -> float:
    """The largest step not above ``target`` that divides the wheelbase delay ``tau`` (s).

    ``simulate`` itself chooses (and validates) the step when ``--dt`` is not given; this
    is kept for scripts that want the grid without building a case.
    """
    return tau / math.ceil(tau / target - 1e-9)


def _header(inputs: dict, vehicle) -> bytes:
    names, units, _ = sample_columns(vehicle)  # the car's columns
    lines = [*(f"# {k}: {v}" for k, v in inputs.items()), ",".join(names), ",".join(units)]
    return ("\n".join(lines) + "\n").encode()


def _csv_sink(fh, inputs: dict, vehicle):
    """Write the header, then every STORE_EVERY-th step of each chunk (the run keeps every
    step, for the weighted record)."""
    fh.write(_header(inputs, vehicle))
    done = [0]

    def sink(t, y):
        keep = (done[0] + np.arange(t.size) + 1) % STORE_EVERY == 0
        done[0] += t.size
        np.savetxt(fh, np.column_stack([t[keep], y[0, 0, keep]]), delimiter=",", fmt="%.9g")

    return sink


def cmd_simulate(args) -> int:
    suspension, scenario = suspension_of(args), scenario_of(args, events=False)
    out = checked_output(args.out, (".csv", ".npz"))
    if args.fluid is not None and not (suspension.front_network.inerters
                                       + suspension.rear_network.inerters):
        raise InputError(f"--fluid is given, but the network "
                         f"{suspension.front_network.expression!r} has no inerter")
    csv = out is not None and out.suffix.lower() == ".csv"
    run = dict(fluid=parse_fluid(args.fluid), duration=args.duration, dt=args.dt,
               seed=args.seed, samples=out is not None, damper_asymmetry=args.damper_asymmetry,
               on_estimate=refuser(args.force, "shorten --duration"))
    if csv:
        res = []
        write_atomic(out, lambda fh: res.append(_translated(
            suspension, scenario, on_start=lambda inputs: _csv_sink(fh, inputs, scenario.vehicle),
            **run)))
        res = res[0]
    else:
        res = _translated(suspension, scenario, **run)
    if out is not None and not csv:
        every = slice(STORE_EVERY - 1, None, STORE_EVERY)  # the run keeps every step
        write_atomic(out, lambda fh: np.savez(fh, **res.samples(every)))
    notes = vehicle_lines(args)
    if res.fluid:
        from nonlinear.fluid_assessment import fluid_source  # lazy: the nonlinear core

        notes.append("fluid inerters: " + fluid_source(args.fluid or "geometry")
                     + ("" if args.fluid else " (the default: --fluid picks another device)"))
    emit(replace(res, notes=tuple(notes)), args)
    if out is not None and not args.json:
        print(f"time histories written to {out} (every {STORE_EVERY}th step)")
    return 0


def _translated(*a, **kw):
    """:func:`simulate_design` with the simulator's API words in an error put as options."""
    try:
        return simulate_design(*a, **kw)
    except ValueError as e:
        msg = str(e)
        for api, cli in _CLI_WORDS:
            msg = msg.replace(api, cli)
        if msg == str(e):
            raise
        raise InputError(msg) from None
