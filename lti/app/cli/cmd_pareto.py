"""``halfcar pareto``: Pareto fronts of a layout over two or three outputs.

The fronts come from :func:`lti.pareto.pareto_fronts` (an epsilon-constraint sweep of the
PSO, every run an independent unit on the chosen executor); this module defines the
options, formats the front and writes its CSV and figure.
"""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np

from lti import outputs
from lti.errors import InputError
from lti.network import ELEMENT_KINDS
from lti.presets import LAYOUTS

from ..progress import terminal_bar
from .cluster import Executors, add_search_args
from .common import (
    COUNT,
    Once,
    add_constraint_args,
    add_design_args,
    add_profile_args,
    add_road_args,
    add_vehicle_args,
    cases_of,
    checked_output,
    emit_json,
    inputs_of,
    layout_of,
    vehicle_lines,
    write_atomic,
)
from .parsing import constraints_of, parse_objectives, parse_travel_limit, split_list

__all__ = ["add_parser", "cmd_pareto"]

HELP = ("Pareto front of a layout over two or three outputs to minimise (epsilon-constraint "
        "sweep of the PSO), with its hypervolume")


def add_parser(sub) -> None:
    """Add the ``pareto`` subparser to ``sub`` (the parser's subparsers)."""
    p = sub.add_parser("pareto", help=HELP)
    add_design_args(p, layout_default="S3b", values=False)
    add_vehicle_args(p, loads=True)
    add_road_args(p)
    add_profile_args(p)
    p.add_argument("--objectives", default="body_acc,tire_load_max", action=Once,
                   help="two or three outputs to minimise, comma-separated: RMS outputs "
                        "(body_acc, pitch_acc, travel_front, ..., body_acc_wk, comfort_av), "
                        "axle aggregates (travel_max, travel_sum, tire_load_max, "
                        "tire_load_sum) or static ones (sag_front, ...); not the modal "
                        "outputs (bounce_damping_ratio, ...): bound those with --limit")
    p.add_argument("--point", type=float, default=None, action=Once,
                   help="body point for point_acc_wk, m ahead of the CG")
    p.add_argument("--points", type=COUNT, default=None, action=Once,
                   help="epsilon levels per constrained objective (default 12 for two "
                        "objectives, 5 for three)")
    p.add_argument("--reference", type=float, default=None, action=Once,
                   help="hypervolume reference point in every objective, in units of S0's "
                        "value (default 2)")
    add_constraint_args(p)
    add_search_args(p)
    p.add_argument("--csv", default=None, action=Once, metavar="FILE.csv",
                   help="write the front (values, normalised values, element values)")
    p.add_argument("--plot", default=None, action=Once, metavar="FILE.png",
                   help="draw the front with S0's and the paper's Table 3 designs")


def cmd_pareto(args) -> int:
    # lazy: the fronts and PSO load only when this command runs
    from lti.pareto import REFERENCE, evaluate_objectives, objective_refusal, pareto_fronts
    from lti.swarm import PSOOptions  # lazy: as lti.pareto

    cases = cases_of(args)
    name, net = layout_of(args.layout)
    for n in split_list(args.objectives, "--objectives"):
        refused = objective_refusal(n)
        if refused is not None:
            raise InputError(f"--objectives: {refused[0]}; use --limit '{refused[1]}'")
    objectives = parse_objectives(args.objectives, args.point)
    limit = parse_travel_limit(args.travel_limit)
    constraints = constraints_of(args, args.point)
    csv_path = checked_output(args.csv, (".csv",), "--csv")
    plot_path = checked_output(args.plot, (".png",), "--plot")
    reference = REFERENCE if args.reference is None else args.reference
    m = len(objectives)
    points = args.points or (12 if m == 2 else 5)
    label = name or net.expression
    with Executors(args) as ex:
        fronts = pareto_fronts({label: net}, objectives, **cases,
                               independent=args.independent,
                               point=args.point, constraints=constraints, points=points,
                               options=PSOOptions(particles=args.particles,
                                                  iterations=args.iterations),
                               seed=args.seed, reference=reference, executor=ex.executor,
                               workers=ex.workers if ex.executor is not None else None,
                               force=args.force, progress=terminal_bar("pareto"),
                               on_estimate=lambda est: _announce(est, args.force))
    front = fronts[label]
    prob = front.problem
    marks = {}
    s0 = LAYOUTS["S0"]
    marks["S0 (Table 3)"] = evaluate_objectives(prob, s0.front, s0.rear)
    if name is not None and name != "S0":
        marks[f"{name} (Table 3)"] = evaluate_objectives(prob, LAYOUTS[name].front,
                                                         LAYOUTS[name].rear)
    units = [outputs.unit(o) for o in objectives]
    ld, cond = front.problem.cases[0]
    vehicle, road = ld.vehicle, cond.road
    inputs = inputs_of(args, "pareto", vehicle, None, road, layout=args.layout,
                       profile=front.problem.describe(),
                       network=net.expression, objectives=list(objectives),
                       travel_limit=limit, points=points, particles=args.particles,
                       iterations=args.iterations, seed=args.seed, reference=reference,
                       point=args.point)
    if csv_path is not None:
        _write_front_csv(csv_path, front, inputs)
    if plot_path is not None:
        _plot_front(plot_path, front, marks, label, "; ".join(vehicle_lines(args,
                                                                            prob.loads)))
    if args.json:
        emit_json({"inputs": inputs, "objectives": list(objectives), "units": units,
                   "baseline": dict(zip(objectives, front.baseline.tolist())),
                   "reference": front.reference.tolist(), "hypervolume": front.hypervolume,
                   "marks": {k: dict(zip(objectives, v.tolist())) for k, v in marks.items()},
                   "points": [{"values": dict(zip(objectives, f.tolist())),
                               "front": front.design(i)[0].as_dict(),
                               "rear": front.design(i)[1].as_dict()}
                              for i, f in enumerate(front.F)]})
        return 0
    print(f"pareto front of {label} ({net.expression}): {', '.join(objectives)}; "
          + (f"road {road.name} at {cond.speed:g} m/s" if len(front.problem.cases) == 1 else
             f"{len(front.problem.cases)} cases, {front.problem.aggregate} of the normalised "
             "values")
          + ("" if limit is None else ", travel limit "
             + ("S0 (each axle)" if limit == "S0" else f"{limit:g} m")))
    print("\n".join(vehicle_lines(args, front.problem.loads)))
    print(f"{len(front.F)} distinct non-dominated designs from {len(front.runs)} PSO runs; "
          f"hypervolume {front.hypervolume:.5g} (normalised by S0's values, reference "
          f"{reference:g})")
    print("  ".join(f"{o + ' (' + u + ')':>22}" for o, u in zip(objectives, units)))
    idx = np.unique(np.linspace(0, len(front.F) - 1, min(12, len(front.F))).astype(int))
    shown = []
    for i in idx:  # distinct designs only: neighbours can agree to the printed digits
        line = "  ".join(f"{v:>22.5g}" for v in front.F[i])
        if line not in shown:
            shown.append(line)
            print(line)
    for k, v in marks.items():
        print(f"{k}: " + ", ".join(f"{o} = {x:.5g}" for o, x in zip(objectives, v)))
    return 0


def _announce(est, force: bool) -> None:
    """The time estimate on stderr before the sweep starts (a run beyond the limit is
    refused in its own one line instead)."""
    if est.value <= est.limit or force:
        print(f"pareto: {est.what}: about {est.value:.0f} s on {est.workers} worker(s); "
              f"limit {est.limit:g} s", file=sys.stderr, flush=True)


def _write_front_csv(path: Path, front, inputs) -> None:
    prob = front.problem
    names = prob.network.names
    buf = io.StringIO()
    for k, v in inputs.items():
        buf.write(f"# {k}: {v}\n")
    buf.write(f"# hypervolume: {front.hypervolume!r} (normalised, reference "
              f"{front.reference.tolist()})\n")
    head = (list(prob.objectives) + [f"{o}_over_S0" for o in prob.objectives]
            + [f"front.{n}" for n in names] + [f"rear.{n}" for n in names])
    buf.write(",".join(head) + "\n")
    buf.write(",".join([outputs.unit(o) for o in prob.objectives] + ["-"] * len(
        prob.objectives) + [ELEMENT_KINDS[n[0]][1] for n in names] * 2) + "\n")
    for f, fn, x in zip(front.F, front.normalised, front.X):
        buf.write(",".join(f"{v:.10g}" for v in (*f, *fn, *x)) + "\n")
    write_atomic(path, lambda fh: fh.write(buf.getvalue().encode()))


def _plot_front(path: Path, front, marks: dict, label: str, vehicle_text: str = "") -> None:
    # lazy: matplotlib only when a figure is asked for
    from matplotlib.ticker import MaxNLocator

    from ..reports.plotting import axis_name, plt, unit_label  # lazy: imports matplotlib

    prob = front.problem
    o = prob.objectives
    # constrained layout: the secondary axes, their labels and the colour bar all get room
    fig, ax = plt.subplots(figsize=(6.8, 4.8), layout="constrained")
    Fn = front.normalised
    if len(o) == 2:
        ax.plot(Fn[:, 0], Fn[:, 1], ".", ms=2, label=f"{label} front")
    else:
        sc = ax.scatter(Fn[:, 0], Fn[:, 1], c=Fn[:, 2], s=3, cmap="viridis",
                        label=f"{label} front")
        fig.colorbar(sc, ax=ax, label=f"{axis_name(o[2])} / S0", pad=0.03)
    for k, v in marks.items():
        vn = v / front.baseline
        ax.plot(vn[0], vn[1], "k*" if k.startswith("S0") else "rs", ms=9, label=k)
    ax.set_xlabel(f"{axis_name(o[0])} / S0 (Table 3)")
    ax.set_ylabel(f"{axis_name(o[1])} / S0 (Table 3)")
    base = front.baseline  # S0's values (SI) on the first case: the absolute axes
    for k, (axis, name) in enumerate((("x", o[0]), ("y", o[1]))):
        unit = unit_label(outputs.unit(name))
        sec = (ax.secondary_xaxis("top", functions=(lambda v, b=base[k]: v * b,
                                                    lambda v, b=base[k]: v / b))
               if axis == "x" else
               ax.secondary_yaxis("right", functions=(lambda v, b=base[k]: v * b,
                                                      lambda v, b=base[k]: v / b)))
        sec.set_xlabel(f"{axis_name(name)} ({unit})") if axis == "x" else sec.set_ylabel(
            f"{axis_name(name)} ({unit})")
        (sec.xaxis if axis == "x" else sec.yaxis).set_major_locator(MaxNLocator(5))
    cases = len(prob.cases)
    where = ("" if cases == 1 else f"; absolute axes: S0's values on the first of {cases} "
             "cases")
    ax.set_title(f"{label}: hypervolume {front.hypervolume:.4g} (reference "
                 f"{front.reference[0]:g}){where}\n{vehicle_text}", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)
