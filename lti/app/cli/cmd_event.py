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

import textwrap
from dataclasses import replace
from pathlib import Path

from lti.errors import InputError
from lti.outputs import AXLE_SUFFIXES

from .common import (
    checked_output,
    emit,
    labelled_designs,
    side_of,
    vehicle_lines,
    vehicles_of,
    write_atomic,
)
from .event_spec import parse_event
from .parsing import parse_fluid, parse_number

__all__ = ["cmd_event", "result_of", "scenario_of_event", "WORDS"]

#: The text's ways to more, in this command's options (:data:`lti.event_metrics.WORDS`).
WORDS = {"duration": "--duration", "fluid": "--fluid geometry", "files": "--csv, --plot"}


def _cars(args) -> list[tuple[str, object]]:
    """``(name, HalfCar)`` of every ``--vehicle`` (the file's stem; Table 2 without one)."""
    files = args.vehicle or []
    names = [Path(f).stem for f in files] or ["Table 2"]
    if len(set(names)) < len(names):  # two files of one name in different folders
        names = [str(f) for f in files]
    return list(zip(names, vehicles_of(args)))


def scenario_of_event(args, cars):
    """The :class:`lti.scenario.Scenario` of ``event``: one load case per ``--vehicle``,
    the ``--event`` at ``--speed`` over ``--duration`` (auto: the scenario's rule), the
    ``--point``."""
    from lti.scenario import EventCase, LoadCase, Scenario  # lazy: light

    auto = args.duration.strip().lower() == "auto"
    window = None if auto else _positive(args.duration, "--duration", "time",
                                         "auto or a positive number of seconds")
    case = EventCase(parse_event(args.event), args.speed, name=args.event, duration=window,
                     side=side_of(args, cars[0][1].kind))
    return Scenario(loads=[LoadCase(car, name=name) for name, car in cars], events=[case],
                    point=args.point)


def _positive(text: str, option: str, kind: str, rule: str) -> float:
    v = parse_number(text, option, kind)
    if not v > 0:
        raise InputError(f"{option} must be {rule}, got {text!r}")
    return v


def cmd_event(args) -> int:
    plot_path = checked_output(args.plot, (".png",), "--plot")
    csv_path = checked_output(args.csv, (".csv",), "--csv")
    result = result_of(args)
    if csv_path is not None:
        write_atomic(csv_path, lambda fh: fh.write(result.to_csv().encode()))
    if plot_path is not None:
        from ..reports.plotting import plt  # lazy: matplotlib only when a figure is asked for

        fig = _figure(plt, result, args)
        write_atomic(plot_path, lambda fh: fig.savefig(fh, format="png", dpi=100))
        plt.close(fig)
    emit(result, args)
    return 0


def result_of(args):
    """The :class:`lti.event_metrics.EventResult` of the options: one library call
    (:func:`lti.event_metrics.event`, or :func:`nonlinear.events.event_fluid` with
    ``--fluid``), the text's car lines the command line's own."""
    # lazy: the transient and its metrics are needed by this command alone
    from lti.app.policy import refuser  # lazy: as below
    from lti.event_metrics import event  # lazy: the transient loads for this command only

    cars = _cars(args)
    designs = dict(labelled_designs(args))
    scenario = scenario_of_event(args, cars)
    limit = None if args.travel_limit is None else _positive(
        args.travel_limit, "--travel-limit", "length", "a positive compression in metres")
    if args.fluid is None:
        if args.damper_asymmetry != 1.0 and scenario.car == "full":
            raise InputError("--damper-asymmetry is the half and the quarter car's so far "
                             "(asymmetric dampers on four corners are not built)")
        if args.damper_asymmetry != 1.0:
            raise InputError("--damper-asymmetry needs --fluid (an asymmetric damper is "
                             "nonlinear: the simulator runs it, e.g. --fluid geometry)")
        result = event(designs, scenario, travel_limit=limit)
    else:
        from nonlinear.events import event_fluid  # lazy: --fluid

        refusal = refuser(args.force, "shorten the duration, raise the speed or run fewer "
                          "designs at a time")
        try:
            result = event_fluid(designs, scenario, parse_fluid(args.fluid), travel_limit=limit,
                                 damper_asymmetry=args.damper_asymmetry, on_estimate=refusal)
        except InputError as e:  # the library's keyword, put as the option
            raise InputError(str(e).replace("damper_asymmetry", "--damper-asymmetry")) from None
    return replace(result, car_lines=tuple(_car_lines(args, cars)), words=WORDS)


def _car_lines(args, cars) -> list[str]:
    """``vehicle ...`` (one car, as the other commands say it) or ``car i: ...`` lines."""
    if len(cars) == 1:
        return vehicle_lines(args)
    kt = f" (--kt {args.kt:g} N/m)" if args.kt is not None else ""
    return [f"car {c + 1} ({name}): {car.describe(file)}{kt}"
            for c, ((name, car), file) in enumerate(zip(cars, args.vehicle))]


def _figure(plt, result, args):
    """The six panels over the measurement period; the limit lines labelled on the line."""
    limit, window, loads = result.travel_limit, result.measurement_period, result.scenario.loads
    wk = "seat" if args.point is not None else "body"
    panels = [("body_acc", "body acceleration (m/s²)"),
              (f"{'point' if wk == 'seat' else 'body'}_acc_wk",
               f"Wk-weighted {wk} acceleration (m/s²)"),
              *((q + x, f"{x[1:]} {words}".lstrip()) for q, words in (
                  ("travel", "travel at the wheel (m): + extension, − compression"),
                  ("tire_load", "dynamic tyre load (N): + more load on the road"))
                for x in AXLE_SUFFIXES[result.scenario.car])]
    fig, axes = plt.subplots(len(panels) // 2, 2, figsize=(12, 9.5), sharex=True)
    for ax, (name, title) in zip(axes.ravel(), panels):
        for row in result.rows:
            if name in row.history:
                ax.plot(row.times, row.history[name], "-" if row.model == "ideal" else "--",
                        lw=1.1, label=f"{result.name_of(row)} ({row.model})")
        if name.startswith("travel") and limit is not None:
            ax.axhline(-limit, color="k", ls=":", lw=1)
            ax.annotate(f"bump stop: {limit * 1e3:g} mm compression", (0.99, -limit),
                        xycoords=("axes fraction", "data"), ha="right", va="bottom",
                        fontsize=7)
        for c, (cname, ld) in enumerate(zip(result.cars, loads)):
            if name.startswith("tire_load"):
                rear = name.endswith("rear") or name[-3:] in ("_rl", "_rr")  # a corner
                w = ld.vehicle.wheel_loads[int(rear)]
                ax.axhline(-w, color="r", ls=":", lw=1)
                who = f" of {cname}" if len(loads) > 1 else ""
                ax.annotate(f"lift-off: minus the static wheel load{who} ({w:.0f} N)",
                            (0.99, -w), xycoords=("axes fraction", "data"), ha="right",
                            va="bottom" if c % 2 == 0 else "top", fontsize=7, color="r")
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
        ax.set_xlim(0.0, window)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=8)
    t_end = max(row.times[-1] for row in result.rows)
    more = f"; the run goes on to {t_end:.3g} s (--csv)" if t_end > window * (1 + 1e-9) else ""
    fig.supxlabel(f"time from the {'front ' * (result.scenario.car == 'half')}wheel "
                  f"meeting the event: the measurement period, 0 to "
                  f"{window:.3g} s{more}", fontsize=8)
    axes[0, 0].legend(fontsize=7)
    title = (f"halfcar event {args.event} at {args.speed:g} m/s. "
             f"{'; '.join(result.car_lines)}. "
             "Solid: linear model (ideal); dashed: simulator (fluid / contact). "
             "Values: halfcar event --json")
    fig.suptitle("\n".join(textwrap.wrap(title, 110)), fontsize=9)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.96))
    return fig
