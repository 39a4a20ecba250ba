"""``halfcar event``: bumps, potholes and kerbs: exact transients and their metrics.

Each layout (presets, or one expression with ``--front``/``--rear``) on each car
(``--vehicle``, repeatable: one row per design and car) meets the road event ``--event`` at
``--speed``: ideal inerters by the exact first-order-hold discretisation of
:mod:`lti.transient`, the same computation as ``check --event`` (each design on its own
grid, peaks of the continuous response); with ``--fluid``, every design also by the
nonlinear simulator (:mod:`nonlinear.events`: one-sided tyre contact, a wheel that leaves
the road flies until it lands; with ``--travel-limit`` a bump stop): model ``fluid`` with
its fluid inerters, ``contact`` for a network without an inerter (no fluid device, the
contact alone).  Metrics (:mod:`lti.event_metrics`) over one measurement period, the same
for every design and car of the run (``--duration``; auto:
:func:`lti.transient.measurement_period`): peaks, ISO 2631-1 VDV and MTVV (clause 6.3) and
crest factors of the weighted accelerations, strut compression and extension, tyre-load
extremes, lift-off, bump-stop contact, settling time.  The ideal run goes on until the
designs have decayed, so a lightly damped design's ringing is computed and said.  The
linear model cannot leave the road: after a lift-off its numbers are not physical, and the
output says so.
"""

from __future__ import annotations

import io
import math
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lti import outputs
from lti.errors import InputError
from lti.network import Strut

from .common import (
    checked_output,
    describe_vehicle,
    emit_json,
    inputs_of,
    layout_of,
    struts_of,
    vehicle_lines,
    vehicles_of,
    write_atomic,
)
from .event_spec import parse_event
from .parsing import parse_fluid, parse_number, parse_values, split_list

__all__ = ["cmd_event", "designs_of", "metrics_json", "MODELS", "RING_NOTE"]

#: A design whose response after the measurement period still reaches this fraction of its
#: peaks gets a note saying how long it rings (the JSON ``ringing`` object has it always).
RING_NOTE = 0.01

#: The ``model`` of a row: what computed it.
MODELS = {"ideal": "the linear model, ideal inerters (exact first-order hold)",
          "fluid": "the nonlinear simulator: fluid inerters, one-sided tyre contact",
          "contact": "the nonlinear simulator: one-sided tyre contact (no inerter, so no "
                     "fluid device)"}


@dataclass
class Row:
    """One design on one car by one model."""

    label: str
    car: int
    model: str
    metrics: dict
    times: np.ndarray
    history: dict
    extra: dict = field(default_factory=dict)


def designs_of(args) -> list[tuple[str, Strut, Strut]]:
    """``(label, front, rear)`` of every ``--layout`` item (comma-separated)."""
    resolved = [layout_of(t) for t in split_list(args.layout, "--layout")]
    if (args.front or args.rear) and len(resolved) > 1:
        raise InputError("--front/--rear go with a single --layout (presets use their "
                         "Table 3 values)")
    front, rear = parse_values(args.front, "--front"), parse_values(args.rear, "--rear")
    return [(r.label, *struts_of(r.name, r.network, front, rear)) for r in resolved]


def _cars(args) -> list[tuple[str, object]]:
    """``(name, HalfCar)`` of every ``--vehicle`` (the file's stem; Table 2 without one)."""
    files = args.vehicle if isinstance(args.vehicle, list) else (
        [] if args.vehicle is None else [args.vehicle])
    cars = vehicles_of(args)
    names = [Path(f).stem for f in files] or ["Table 2"]
    if len(set(names)) < len(names):  # two files of one name in different folders
        names = [str(f) for f in files]
    return list(zip(names, cars))


def _window(text: str, cars, event, speed) -> float:
    """The measurement period, s: ``--duration``, or the largest over the cars of
    :func:`lti.transient.measurement_period` (S0's decay, as ``check --event``)."""
    from lti.transient import measurement_period  # lazy: the transient loads only here

    if text.strip().lower() == "auto":
        return max(measurement_period(car, event, speed) for _, car in cars)
    v = parse_number(text, "--duration", "time")
    if not v > 0:
        raise InputError(f"--duration must be auto or a positive number of seconds, got "
                         f"{text!r}")
    return v


def metrics_json(m, i: int, point: float | None, travel_limit) -> dict:
    """The ``metrics`` object of design ``i`` of :class:`lti.event_metrics.EventMetrics`."""
    col = {n: k for k, n in enumerate(m.outputs)}
    wcol = {n: k for k, n in enumerate(m.weighted)}
    out: dict = {}
    for n in ("body_acc", "pitch_acc"):
        out[n] = {"peak": m.peak[i, col[n]], "peak_to_peak": m.peak_to_peak[i, col[n]]}
    for n in outputs.WEIGHTED + ((outputs.POINT,) if point is not None else ()):
        if n in wcol:
            k = wcol[n]
            out[n] = {"peak": m.peak[i, col[n]], "vdv": m.vdv[i, k], "mtvv": m.mtvv[i, k],
                      "crest_factor": m.crest[i, k]}
    for a, ax in enumerate(("front", "rear")):
        out[f"travel_{ax}"] = {"compression": m.compression[i, a],
                               "extension": m.extension[i, a]}
        out[f"tire_load_{ax}"] = {"min": m.tire_load_min[i, a], "max": m.tire_load_max[i, a]}
        out[f"lift_off_{ax}"] = bool(m.lift_off[i, a])
        if travel_limit is not None:
            out[f"bump_stop_{ax}"] = bool(m.bump_stop[i, a])
    out["settling_time"] = m.settling_time[i]
    out["linear_valid"] = bool(m.linear_valid[i])
    return out


def _travel_limit(args):
    if args.travel_limit is None:
        return None
    v = parse_number(args.travel_limit, "--travel-limit", "length")
    if not v > 0:
        raise InputError(f"--travel-limit must be a positive compression in metres, got "
                         f"{args.travel_limit!r}")
    return v


def _ideal(args, cars, designs, event, window, travel_limit) -> list[Row]:
    """The linear rows: per car, per network one :func:`lti.transient.event_runs` (each
    design on its own grid, the runs going on until the designs have decayed)."""
    # lazy: the transient and its metrics are needed by this command alone
    from lti.event_metrics import after_window, event_metrics
    from lti.norm import diagnose  # lazy: as above
    from lti.transient import event_runs, slowest_ringing  # lazy: as above

    rows = []
    for c, (_, car) in enumerate(cars):
        found: dict = {}
        groups: dict = {}
        for k, (_, f, _) in enumerate(designs):
            groups.setdefault(f.network.expression, []).append(k)
        for members in groups.values():
            net = designs[members[0]][1].network
            fp = np.array([designs[k][1].vector for k in members])
            rp = np.array([designs[k][2].vector for k in members])
            ring_t, ring_w, ring_z = slowest_ringing(car, net, fp, net, rp)
            for idx, b in event_runs(car, net, fp, net, rp, event, args.speed, window=window,
                                     weighted=True, point=args.point):
                m = event_metrics(b, car, travel_limit=travel_limit)
                left = after_window(b, m)
                for j, i in enumerate(idx):
                    label, f, r = designs[members[i]]
                    if b.status[j] != "ok":
                        raise InputError(f"--layout {label}: the design's response to the "
                                         f"event does not decay: {diagnose(car, f, r)}")
                    hist = {n: b.values[j, q] for q, n in enumerate(b.outputs)}
                    ringing = {"time": ring_t[i], "frequency": ring_w[i] / (2 * math.pi),
                               "damping_ratio": ring_z[i], "after_window": left[j],
                               "run_end": float(b.times[-1])}
                    found[members[i]] = Row(label, c, "ideal",
                                            metrics_json(m, j, args.point, travel_limit),
                                            b.times, hist, {"ringing": ringing})
        rows += [found[k] for k in range(len(designs))]
    return rows


def _simulated(args, cars, designs, event, window, travel_limit) -> list[Row]:
    """The simulator's rows: every design, over the measurement period."""
    from nonlinear.events import event_simulation, fluid_event_metrics  # lazy: --fluid

    spec = parse_fluid(args.fluid)
    rows = []
    for c, (_, car) in enumerate(cars):
        for label, f, r in designs:
            has = bool(f.network.inerters or r.network.inerters)
            res = event_simulation(car, f, r, spec.for_design(f, r) if has else None, event,
                                   args.speed, weighted=True, point=args.point,
                                   duration=window, window=window, travel_limit=travel_limit,
                                   force=args.force)
            m = fluid_event_metrics(res, car, travel_limit=travel_limit)
            extra = {"air_time": {ax: float(t) for ax, t in zip(("front", "rear"),
                                                                res.air_time)},
                     "landing_load": {ax: float(x) for ax, x in zip(("front", "rear"),
                                                                    res.landing_load)}}
            rows.append(Row(label, c, "fluid" if has else "contact",
                            metrics_json(m, 0, args.point, travel_limit), res.times,
                            dict(res.outputs), extra))
    return rows


def _run(args, cars, designs, event, window, travel_limit) -> list[Row]:
    """Every row, in the order printed: per car, per design, ideal then simulated."""
    ideal = _ideal(args, cars, designs, event, window, travel_limit)
    sim = _simulated(args, cars, designs, event, window, travel_limit) \
        if args.fluid is not None else []
    order = {(r.car, r.label): k for k, r in enumerate(ideal)}
    return sorted(ideal + sim, key=lambda r: (order[(r.car, r.label)], r.model != "ideal"))


def cmd_event(args) -> int:
    cars = _cars(args)
    designs = designs_of(args)
    event = parse_event(args.event)
    plot_path = checked_output(args.plot, (".png",), "--plot")
    csv_path = checked_output(args.csv, (".csv",), "--csv")
    travel_limit = _travel_limit(args)
    window = _window(args.duration, cars, event, args.speed)
    rows = _run(args, cars, designs, event, window, travel_limit)
    extra_inputs = {"vehicles": [car.as_dict() for _, car in cars]} if len(cars) > 1 else {}
    inputs = inputs_of(args, "event", cars[0][1], None, None, layout=args.layout,
                       event=args.event, speed=args.speed, fluid=args.fluid,
                       duration=args.duration, travel_limit=travel_limit, point=args.point,
                       measurement_period=window, **extra_inputs)
    if csv_path is not None:
        _write_csv(csv_path, rows, cars, inputs)
    if plot_path is not None:
        _plot(plot_path, rows, cars, travel_limit, window, args)
    if args.json:
        struts = {label: (f, r) for label, f, r in designs}
        emit_json({"inputs": inputs, "measurement_period": window, "designs": [
            {"layout": row.label, "front": struts[row.label][0].as_dict(),
             "rear": struts[row.label][1].as_dict(), "model": row.model,
             "simulator": row.model != "ideal", "vehicle": cars[row.car][0],
             "metrics": row.metrics, **row.extra} for row in rows]})
        return 0
    _print(args, cars, rows, travel_limit, window, event)
    return 0


def _car_lines(args, cars) -> list[str]:
    """``vehicle ...`` (one car, as the other commands say it) or ``car i: ...`` lines."""
    if len(cars) == 1:
        return vehicle_lines(args)
    kt = f" (--kt {args.kt:g} N/m)" if args.kt is not None else ""
    return [f"car {c + 1} ({name}): {describe_vehicle(car, file)}{kt}"
            for c, ((name, car), file) in enumerate(zip(cars, args.vehicle))]


def _name(row: Row, cars) -> str:
    return f"{row.label} on {cars[row.car][0]}" if len(cars) > 1 else row.label


def _print(args, cars, rows: list[Row], travel_limit, window: float, event) -> None:
    wheelbases = sorted({car.wheelbase for _, car in cars})
    delay = ", ".join(f"{L / args.speed:.3g}" for L in wheelbases)
    print(f"road event {args.event} at {args.speed:g} m/s; the rear wheel meets it "
          f"{delay} s after the front")
    print("\n".join(_car_lines(args, cars)))
    how = ("--duration" if args.duration.strip().lower() != "auto" else
           "auto: until S0 has decayed to 0.1 %, at least 1 s after the rear wheel left the "
           "event")
    print(f"measurement period 0 to {window:.4g} s from the front wheel meeting the event, the "
          f"same for every row ({how}); every number below is over it")
    head = ["design", "model", "body peak", "Wk VDV", "Wk MTVV", "crest", "compr f",
            "compr r", "tyre min f", "tyre min r", "settle"]
    units = ["", "", "m/s^2", "m/s^1.75", "m/s^2", "-", "mm", "mm", "N", "N", "s"]
    if len(cars) > 1:
        head.insert(1, "car")
        units.insert(1, "")
    print("  ".join(f"{h:>11}" for h in head))
    print("  ".join(f"{u:>11}" for u in units))
    notes: list[str] = []
    simulated = {(r.car, r.label): r.model for r in rows if r.model != "ideal"}
    for row in rows:
        m = row.metrics
        wk = m["body_acc_wk"]
        settle = m["settling_time"]
        line = [row.label[:11], row.model, f"{m['body_acc']['peak']:.4g}", f"{wk['vdv']:.4g}",
                f"{wk['mtvv']:.4g}", f"{wk['crest_factor']:.3g}",
                f"{m['travel_front']['compression'] * 1e3:.4g}",
                f"{m['travel_rear']['compression'] * 1e3:.4g}",
                f"{m['tire_load_front']['min']:.4g}", f"{m['tire_load_rear']['min']:.4g}",
                f"{settle:.3g}" if math.isfinite(settle) else f">{window:.3g}"]
        if len(cars) > 1:
            line.insert(1, str(row.car + 1))
        print("  ".join(f"{x:>11}" for x in line))
        notes += _row_notes(row, cars, simulated, travel_limit, window,
                            event.duration(args.speed) + cars[row.car][1].wheelbase / args.speed)
    crest = [(r, c) for r in rows if (c := r.metrics["body_acc_wk"]["crest_factor"]) > 9
             and math.isfinite(c)]
    if crest:
        who = ", ".join(f"{_name(r, cars)} ({r.model}) {c:.3g}" for r, c in crest)
        notes.append(f"crest factor above 9 over the measurement period: {who}; ISO 2631-1 "
                     "(clause 6.2.1) then says the RMS may underestimate the shock: judge by "
                     "the VDV and MTVV (clause 6.3)")
    for n in notes:
        print(f"note: {n}")
    print(f"Crest factor: peak over RMS of the Wk-weighted body acceleration over the "
          f"measurement period (0 to {window:.4g} s); VDV = (int a_w^4 dt)^1/4; MTVV: largest "
          "1 s running RMS (ISO 2631-1 6.3); peaks of the continuous response.")
    for model in dict.fromkeys(r.model for r in rows):
        print(f"{model}: {MODELS[model]}")


def _row_notes(row: Row, cars, simulated, travel_limit, window, event_end) -> list[str]:
    """The notes of one row: lift-off, bump stop, ringing beyond the measurement period."""
    m, name, out = row.metrics, _name(row, cars), []
    lifts = [ax for ax in ("front", "rear") if m[f"lift_off_{ax}"]]
    if lifts:
        if row.model == "ideal":
            sim = simulated.get((row.car, row.label))
            what = ("the linear model cannot leave the road: its numbers after the lift-off "
                    "are not physical; " + (f"its {sim} row simulates the flight" if sim else
                                            "--fluid geometry simulates the flight (one-sided "
                                            "tyre contact)"))
        else:
            what = "the simulation lets it fly until it lands"
        out.append(f"{name} ({row.model}): the {' and '.join(lifts)} wheel(s) leave the road; "
                   f"{what}")
    stops = [ax for ax in ("front", "rear") if m.get(f"bump_stop_{ax}")]
    if stops:
        out.append(f"{name} ({row.model}): the {' and '.join(stops)} strut(s) reach the bump "
                   f"stop ({travel_limit * 1e3:g} mm compression)")
    ring = row.extra.get("ringing")
    if ring is not None and window < event_end:
        out.append(f"{name}: the measurement period ({window:.3g} s) ends before the rear "
                   f"wheel has left the event ({event_end:.3g} s): its numbers leave part "
                   "of the event out")
    elif ring is not None and ring["time"] > 0 and ring["after_window"] >= RING_NOTE and (
            event_end + ring["time"] > window * (1 + 1e-9)):
        more = ("the run stops at MAX_DECAY_TIME after the event, before it has decayed"
                if ring["run_end"] < event_end + ring["time"] * (1 - 1e-9) else
                "the run is computed to the end")
        out.append(f"{name} rings for {ring['time']:.3g} s after the rear wheel leaves the "
                   f"event: its slowest oscillation ({ring['frequency']:.3g} Hz, damping "
                   f"ratio {ring['damping_ratio']:.2g}) falls to 0.1 % only then, after the "
                   f"measurement period ({window:.3g} s) has ended; {more} (--csv, --plot "
                   f"to {ring['run_end']:.3g} s): after the measurement period it still "
                   f"swings to {100 * ring['after_window']:.2g} % of its peaks")
    return out


def _write_csv(path, rows: list[Row], cars, inputs) -> None:
    buf = io.StringIO()
    for k, v in inputs.items():
        buf.write(f"# {k}: {v}\n")
    names = None
    for row in rows:
        if names is None:
            names = list(row.history)
            buf.write("design,model,t," + ",".join(names) + "\n")
            buf.write("-,-,s," + ",".join(outputs.unit(n) for n in names) + "\n")
        label = _name(row, cars).replace(",", ";")
        t = row.times
        for k in range(len(t)):
            buf.write(f"{label},{row.model},{t[k]:.9g},"
                      + ",".join(f"{row.history[n][k]:.9g}" for n in names) + "\n")
    write_atomic(path, lambda fh: fh.write(buf.getvalue().encode()))


def _plot(path, rows: list[Row], cars, travel_limit, window: float, args) -> None:
    from ..reports.plotting import plt  # lazy: matplotlib only when a figure is asked for

    fig = _figure(plt, rows, cars, travel_limit, window, args)
    write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=100))
    plt.close(fig)


def _figure(plt, rows: list[Row], cars, travel_limit, window: float, args):
    """The six panels over the measurement period; the limit lines labelled on the line."""
    seat = args.point is not None
    panels = [("body_acc", "body acceleration (m/s²)"),
              ("point_acc_wk" if seat else "body_acc_wk",
               "Wk-weighted seat acceleration (m/s²)" if seat
               else "Wk-weighted body acceleration (m/s²)"),
              ("travel_front", "front strut travel (m): + extension, − compression"),
              ("travel_rear", "rear strut travel (m): + extension, − compression"),
              ("tire_load_front", "front dynamic tyre load (N): + more load on the road"),
              ("tire_load_rear", "rear dynamic tyre load (N): + more load on the road")]
    fig, axes = plt.subplots(3, 2, figsize=(12, 9.5), sharex=True)
    for ax, (name, title) in zip(axes.ravel(), panels):
        for row in rows:
            if name in row.history:
                ax.plot(row.times, row.history[name], "-" if row.model == "ideal" else "--",
                        lw=1.1, label=f"{_name(row, cars)} ({row.model})")
        if name.startswith("travel") and travel_limit is not None:
            ax.axhline(-travel_limit, color="k", ls=":", lw=1)
            ax.annotate(f"bump stop: {travel_limit * 1e3:g} mm compression",
                        (0.99, -travel_limit), xycoords=("axes fraction", "data"),
                        ha="right", va="bottom", fontsize=7)
        if name.startswith("tire_load"):
            for c, (cname, car) in enumerate(cars):
                w = car.wheel_loads[0 if name.endswith("front") else 1]
                ax.axhline(-w, color="r", ls=":", lw=1)
                who = f" of {cname}" if len(cars) > 1 else ""
                ax.annotate(f"lift-off: minus the static wheel load{who} ({w:.0f} N)",
                            (0.99, -w), xycoords=("axes fraction", "data"), ha="right",
                            va="bottom" if c % 2 == 0 else "top", fontsize=7, color="r")
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes.ravel():
        ax.set_xlim(0.0, window)
    t_end = max(row.times[-1] for row in rows)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=8)
    more = f"; the run goes on to {t_end:.3g} s (--csv)" if t_end > window * (1 + 1e-9) else ""
    fig.supxlabel(f"time from the front wheel meeting the event: the measurement period, 0 to "
                  f"{window:.3g} s{more}", fontsize=8)
    axes[0, 0].legend(fontsize=7)
    title = (f"halfcar event {args.event} at {args.speed:g} m/s. "
             f"{'; '.join(_car_lines(args, cars))}. "
             "Solid: linear model (ideal); dashed: simulator (fluid / contact). "
             "Values: halfcar event --json")
    fig.suptitle("\n".join(textwrap.wrap(title, 110)), fontsize=9)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.96))
    return fig
