"""``halfcar sweep``: one design over many roads and speeds, in one batched solve."""

from __future__ import annotations

import io

import numpy as np

from lti import outputs
from lti.assessment import ROAD_HOLDING, TIRE_LOAD_RATIO_MAX, TRAVEL_SAG_FRACTION, range_warnings_of
from lti.errors import InputError
from lti.norm import UnstableDesignError, diagnose
from lti.static import static_response
from lti.sweep import sweep

from .common import (
    cases_of,
    checked_output,
    design_of,
    emit_json,
    inputs_of,
    road_of,
    vehicle_lines,
    vehicle_of,
    write_atomic,
)
from .parsing import parse_speeds, speeds_unit, split_list

__all__ = ["cmd_sweep", "MARK"]

#: Marks a row of the text table whose figures are beyond the linear model's range.
MARK = "*"


def cmd_sweep(args) -> int:
    if args.profile is not None or isinstance(args.vehicle, list) and len(args.vehicle) > 1:
        return _sweep_profile(args)
    vehicle = vehicle_of(args)
    design = design_of(args)
    _, net, front, rear = design
    csv_path = checked_output(args.csv, (".csv",), "--csv")
    plot_path = checked_output(args.plot, (".png",), "--plot")
    grades = split_list(args.roads, "--roads")
    roads = [road_of(args, g) for g in grades]
    speeds = parse_speeds(args.speeds)
    names = outputs.solved_columns(args.point)
    held = tuple(n for n in ROAD_HOLDING if n not in names)
    r = sweep(vehicle, front, rear, roads, speeds, names + held, point=args.point,
              independent=args.independent)
    if not np.all(np.isfinite(r)):
        raise UnstableDesignError(f"design {net.expression!r}: {diagnose(vehicle, front, rear)}")
    sag = static_response(vehicle, front, rear).sag
    rows, warnings = [], []
    for i, road in enumerate(roads):
        for j, u in enumerate(speeds):
            values = dict(zip(names + held, r[i, j].tolist()))
            found = range_warnings_of(vehicle, values, sag, f"{road.name}@{u:g}",
                                      f" on {road.name} at {u:g} m/s")
            warnings += found
            rows.append({"speed": u, "road": road.name, **{n: values[n] for n in names},
                         "beyond_range": [w.output for w in found]})
    inputs = inputs_of(args, "sweep", vehicle, design, None, roads=grades, speeds=speeds,
                       n1=args.n1, point=args.point)
    note = _range_note(rows, sag)
    if csv_path is not None:
        _write_csv(csv_path, rows, names, inputs, note)
    unit = speeds_unit(args.speeds)  # the speeds are echoed in the unit they were given in
    if plot_path is not None:
        _plot(plot_path, roads, speeds, r, names, args, design, unit)
    if args.json:
        emit_json({"inputs": inputs, "rows": rows,
                   "warnings": [{"case": w.case, "axle": w.axle, "output": w.output,
                                 "value": w.value, "limit": w.limit, "message": w.message}
                                for w in warnings]})
        return 0
    print(f"layout {args.layout}  network {net.expression}; "
          f"{len(rows)} cases in one batched solve")
    print("\n".join(vehicle_lines(args)))
    head = ["road", f"speed ({unit[0]})"] + list(names)
    print("  ".join(f"{h:>13}" for h in head))
    for row in rows:
        print("  ".join([f"{row['road']:>13}", f"{row['speed'] / unit[1]:>13.4g}"]
                        + [f"{row[k]:>13.5g}" for k in names])
              + (f" {MARK}" if row["beyond_range"] else ""))
    if note:
        from .cmd_check import SIMULATE_NOTE  # lazy: only when a row is beyond the range

        print(f"warning: {note}")
        print(f"  {SIMULATE_NOTE}")
    return 0


def _range_note(rows: list, sag) -> str:
    """One line on the rows beyond the linear model's range (:func:`lti.assessment
    .range_warnings_of`, the rule of ``check``), or ``""`` when there are none."""
    bad = [row for row in rows if row["beyond_range"]]
    if not bad:
        return ""
    limits = " / ".join(f"{TRAVEL_SAG_FRACTION * x:.3g}" for x in sag)
    return (f"{len(bad)} of {len(rows)} rows (marked {MARK} in the table) are beyond the "
            f"linear model's range (an RMS travel above sag/3 = {limits} m front / rear, or "
            f"a tyre-load ratio above {TIRE_LOAD_RATIO_MAX:.3g}): their figures are not "
            "physical")


def _write_csv(path, rows, names, inputs, note: str = "") -> None:
    buf = io.StringIO()
    for k, v in inputs.items():
        buf.write(f"# {k}: {v}\n")
    if note:
        buf.write(f"# warning: {note.replace(f'(marked {MARK} in the table) ', '')}\n")
    buf.write("road,speed," + ",".join(names) + "\n")
    buf.write("-,m/s," + ",".join(outputs.unit(n) for n in names) + "\n")
    for row in rows:
        buf.write(f"{row['road']},{row['speed']:.10g},"
                  + ",".join(f"{row[n]:.10g}" for n in names) + "\n")
    write_atomic(path, lambda fh: fh.write(buf.getvalue().encode()))


def _plot(path, roads, speeds, r, names, args, design, unit=("m/s", 1.0)) -> None:
    # lazy: matplotlib only when a figure is asked for
    from ..reports.plotting import design_label, plt, unit_label

    n = len(names)
    cols = 3
    fig, axes = plt.subplots((n + cols - 1) // cols, cols, figsize=(12, 3.2 * ((n + 2) // 3)),
                             squeeze=False)
    for k, name in enumerate(names):
        ax = axes.ravel()[k]
        for i, road in enumerate(roads):
            ax.plot(np.asarray(speeds) / unit[1], r[i, :, k], marker="o", ms=3,
                    label=f"grade {road.name}")
        where = (f" at {args.point:g} m ahead of the CG" if name == outputs.POINT
                 and args.point is not None else "")
        ax.set_title(name + where, fontsize=9)
        ax.set_xlabel(f"speed ({unit[0]})")
        ax.set_ylabel(f"RMS ({unit_label(outputs.unit(name))})")
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=8)
    _, net, front, rear = design
    fig.suptitle(f"halfcar sweep: {net.expression}; {design_label(front, rear)}\nvehicle "
                 f"{vehicle_lines(args)[0].removeprefix('vehicle ')}; n1 = {args.n1:g} 1/m, "
                 f"{'independent inputs' if args.independent else 'wheelbase delay'}",
                 fontsize=9)
    fig.tight_layout()
    write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=100))
    plt.close(fig)


def _sweep_profile(args) -> int:
    """The per-condition view of one design on an operating profile: one row per condition
    and load (as ``check --profile``, with every output)."""
    # lazy: only with --profile
    from .cmd_check import (
        assess,
        print_cases,
        print_range_warnings,
        profile_rows,
        range_warnings_json,
    )

    if {"roads", "speeds"} & getattr(args, "_seen", set()):
        raise InputError("give --profile, or --roads and --speeds, not both")
    if args.profile is None:
        raise InputError("several --vehicle files in a sweep need --profile (the roads and "
                         "speeds of each load case)")
    args.objective, args.weights, args.travel, args.fluid = "eq24", None, "off", None
    design = design_of(args)
    a = assess(args, cases_of(args), design)
    problem, rows = a.problem, profile_rows(a)
    inputs = inputs_of(args, "sweep", problem.loads[0].vehicle, design, None,
                       profile=problem.describe(), point=args.point)
    if args.json:
        emit_json({"inputs": inputs, "rows": rows,
                   "aggregate": {"J": a.J, "method": problem.aggregate},
                   "warnings": range_warnings_json(a)})
        return 0
    print(f"layout {args.layout}  network {design[1].expression}; {len(rows)} cases of the "
          "profile in one batched solve per load")
    print("\n".join(vehicle_lines(args, problem.loads)))
    print_cases(a)
    print_range_warnings(a)
    return 0
