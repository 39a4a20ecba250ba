"""``halfcar simulate``: one design with fluid inerters on a random road (application layer).

``--out run.csv`` streams the stored samples into the file as they are computed: the
header (which holds the step, chosen before the run) first, then every chunk after it,
into a temporary file beside the target that is renamed over it at the end
(:func:`lti.files.atomic_writer`).  So the disk needs room for one copy of the file, not
two, a failure (a full disk, Ctrl-C, SIGTERM) leaves the old file as it was and no
temporary file behind, and the error line names the file.  ``run.npz`` is written at the
end, the same way.
"""

from __future__ import annotations

import math

import numpy as np

from lti import outputs
from lti.errors import InputError
from lti.event_metrics import CREST_LIMIT, MTVV_RATIO_LIMIT, VDV_RATIO_LIMIT
from lti.model import OUTPUTS
from nonlinear.simulator import DEFAULT_DT, Case, default_dt, simulate

from .common import (
    checked_output,
    design_of,
    emit_json,
    inputs_of,
    road_of,
    vehicle_lines,
    vehicle_of,
    write_atomic,
)
from .parsing import parse_fluid

__all__ = ["cmd_simulate", "default_step"]

#: Every n-th step is stored and written with --out.
STORE_EVERY = 5


def default_step(tau: float, target: float = DEFAULT_DT) -> float:
    """The largest step not above ``target`` that divides the wheelbase delay ``tau`` (s).

    ``simulate`` itself chooses (and validates) the step when ``--dt`` is not given; this
    is kept for scripts that want the grid without building a case.
    """
    return tau / math.ceil(tau / target - 1e-9)


def _header(inputs) -> str:
    cols = ["t"] + list(OUTPUTS) + ["road_front", "road_rear"]
    lines = [f"# {k}: {v}" for k, v in inputs.items()]
    lines += [",".join(cols), ",".join(["s"] + [outputs.unit(k) for k in OUTPUTS] + ["m", "m"])]
    return "\n".join(lines) + "\n"


def _write_npz(out, res) -> None:
    cols = ["t"] + list(OUTPUTS) + ["road_front", "road_rear"]
    every = slice(STORE_EVERY - 1, None, STORE_EVERY)  # the run keeps every step
    data = np.column_stack([res.t[every], res.y[0, 0, every]])
    write_atomic(out, lambda fh: np.savez(fh, **{c: data[:, i] for i, c in enumerate(cols)}))


def cmd_simulate(args) -> int:
    vehicle, road = vehicle_of(args), road_of(args)
    design = design_of(args)
    _, _, front, rear = design
    out = checked_output(args.out, (".csv", ".npz"))
    if args.fluid is not None and not design[1].inerters:
        raise InputError(f"--fluid is given, but the network {design[1].expression!r} has no "
                         "inerter")
    fluid = parse_fluid(args.fluid).for_design(front, rear)
    case = Case(args.layout, front, rear, road, args.speed, fluid=fluid, vehicle=vehicle,
                independent=args.independent)
    if out is not None and out.suffix.lower() == ".csv":
        return _stream_csv(args, vehicle, road, design, fluid, case, out)
    res = _run(case, args, None, args.dt)
    return _report(args, vehicle, road, design, fluid, res, out, (res.t, res.y[0, 0, :, 0]))


def _stream_csv(args, vehicle, road, design, fluid, case, out) -> int:
    """Simulate with the samples streamed behind the header (the module docstring)."""
    dt = args.dt if args.dt is not None else _translated(default_dt, [case])
    header = _header(_inputs(args, vehicle, road, design, fluid, dt))
    runs, times, body, done = [], [], [], [0]

    def stream(fh):
        fh.write(header.encode())

        def sink(t, y):
            # the run keeps every step (for the weighted record); the file every STORE_EVERY-th
            keep = (done[0] + np.arange(t.size) + 1) % STORE_EVERY == 0
            done[0] += t.size
            np.savetxt(fh, np.column_stack([t[keep], y[0, 0, keep]]), delimiter=",",
                       fmt="%.9g")
            times.append(np.array(t))
            body.append(np.array(y[0, 0, :, 0]))

        runs.append(_run(case, args, sink, dt))

    write_atomic(out, stream)
    return _report(args, vehicle, road, design, fluid, runs[0], out,
                   (np.concatenate(times), np.concatenate(body)))


#: The simulator's API words and their CLI spelling, for its messages.
_CLI_WORDS = (("force=True runs it anyway", "--force runs it anyway"),
              ("default_dt() picks one", "omit --dt for a converged step"),
              ("or use default_dt()", "or omit --dt"), ("use independent=True", "--independent"),
              ("plan() gives the estimate; ", ""))


def _translated(call, *a, **kw):
    """``call(*a, **kw)`` with the simulator's API words in a ValueError put as options."""
    try:
        return call(*a, **kw)
    except ValueError as e:
        msg = str(e)
        for api, cli in _CLI_WORDS:
            msg = msg.replace(api, cli)
        raise InputError(msg) from None


def _run(case, args, sink, dt):
    return _translated(simulate, [case], args.duration, dt=dt, seeds=(args.seed,),
                       store_every=1, store=None if args.out is not None else (0,),
                       sink=sink, force=args.force)


def shock_of(record) -> dict | None:
    """ISO 2631-1's shock measures of the Wk-weighted body acceleration at the CG, from
    every step of the run after the burn-in, the filter's own start-up
    (:func:`lti.event_metrics.weighting_settle_time`) left out; None for a run too short
    to leave as much again."""
    # lazy: scipy.signal only for the weighting
    from lti.event_metrics import shock_measures, weighted_signal, weighting_settle_time

    t, a = record
    settle = weighting_settle_time("Wk")
    if t.size < 3 or t[-1] - t[0] < 2 * settle:
        return None
    a_w = weighted_signal(t, a, "Wk")
    keep = t >= t[0] + settle
    return {**shock_measures(t[keep], a_w[keep]), "sample_step": float(t[1] - t[0]),
            "filter_settle": settle}


def _fluid_json(fluid) -> dict:
    return {f"{axle}.{n}": {"c1": p.c1, "c2": p.c2, "f0": p.f0}
            for (axle, n), p in fluid.items()}


def _inputs(args, vehicle, road, design, fluid, dt) -> dict:
    return inputs_of(args, "simulate", vehicle, design, road, duration=args.duration,
                     dt=dt, seed=args.seed, fluid=_fluid_json(fluid))


def _print_shock(m: dict | None) -> None:
    if m is None:
        print("ISO 2631-1 crest factor and VDV: the run is too short for the weighting filter "
              "to settle (give a longer --duration)")
        return
    print(f"ISO 2631-1, Wk-weighted body acceleration at the CG (every step, after the "
          f"burn-in and the filter's {m['filter_settle']:.2g} s start): a_w = "
          f"{m['rms']:.4g} m/s^2, "
          f"crest factor {m['crest_factor']:.3g}, VDV {m['vdv']:.4g} m/s^1.75 over "
          f"{m['duration']:g} s, MTVV {m['mtvv']:.4g} m/s^2 (MTVV/a_w {m['mtvv_ratio']:.3g}, "
          f"VDV/(a_w T^1/4) {m['vdv_ratio']:.3g})")
    if m["additional_methods"]:
        print(f"  the crest factor exceeds {CREST_LIMIT:g} or a ratio exceeds "
              f"{MTVV_RATIO_LIMIT:g} / {VDV_RATIO_LIMIT:g}: ISO 2631-1 (6.2.1, 6.3.3) calls "
              "for the VDV or the MTVV beside a_w; the RMS alone understates the shocks")
    else:
        print(f"  crest factor at most {CREST_LIMIT:g} and ratios at most "
              f"{MTVV_RATIO_LIMIT:g} / {VDV_RATIO_LIMIT:g}: ISO 2631-1's basic RMS method "
              "applies (6.2.1, 6.3.3)")


def _report(args, vehicle, road, design, fluid, res, out, record) -> int:
    net = design[1]
    rms = dict(zip(OUTPUTS, (float(x) for x in res.rms[0])))
    ci = dict(zip(OUTPUTS, (float(x) for x in res.ci95[0])))
    fl = _fluid_json(fluid)
    inputs = _inputs(args, vehicle, road, design, fluid, res.dt)
    if out is not None and out.suffix.lower() == ".npz":
        _write_npz(out, res)
    shock = shock_of(record)
    if args.json:
        emit_json({"rms": rms, "ci95": ci, "dt": res.dt, "iso2631": shock, "inputs": inputs})
        return 0
    print(f"layout {args.layout}  network {net.expression}, road {road.name} at "
          f"{args.speed:g} m/s, {args.duration:g} s, step {res.dt * 1e3:.4g} ms, seed "
          f"{args.seed}, {'independent inputs' if args.independent else 'wheelbase delay'}")
    print("\n".join(vehicle_lines(args)))
    if fl:
        from .cmd_check import fluid_source  # lazy: light

        print("fluid inerters: " + fluid_source(args.fluid or "geometry")
              + ("" if args.fluid else " (the default: --fluid picks another device)"))
    for key, p in fl.items():
        print(f"fluid inerter {key}: c1={p['c1']:.4g} N s^2/m^2, c2={p['c2']:.4g} N s/m, "
              f"f0={p['f0']:g} N")
    print(f"{'output':<16}{'unit':<9}{'RMS':>12}{'95% CI':>14}")
    for k in OUTPUTS:
        print(f"{k:<16}{outputs.unit(k):<9}{rms[k]:>12.5g}   ± {ci[k]:<10.3g}")
    _print_shock(shock)
    if out is not None:
        print(f"time histories written to {out} (every {STORE_EVERY}th step)")
    return 0
