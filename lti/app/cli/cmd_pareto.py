"""``halfcar pareto``: Pareto fronts of a layout over two or three outputs.

The front is :func:`lti.pareto.pareto`'s (an epsilon-constraint sweep of the PSO, every
run an independent unit on the chosen executor), which renders itself
(:class:`lti.pareto.ParetoFront`: ``--json`` is its ``to_dict()``, the text its ``str``,
``--csv`` its ``to_csv()``); this module defines the options, refuses a sweep beyond the
time limit (``lti.app.policy.refuser``) and draws the figure.
"""

from __future__ import annotations

import sys

from lti.errors import InputError

from ..policy import refuser
from ..progress import terminal_bar
from . import common
from .cluster import Executors, add_search_args
from .parsing import constraints_of, parse_objectives, parse_travel_limit, split_list

__all__ = ["add_parser", "cmd_pareto"]

ADVICE = "lower the points, particles or iterations"


def add_parser(sub) -> None:
    """Add the ``pareto`` subparser to ``sub`` (the parser's subparsers)."""
    p = sub.add_parser("pareto", help="Pareto front of a layout over two or three outputs to "
                       "minimise (epsilon-constraint sweep of the PSO), with its hypervolume")
    common.add_design_args(p, layout_default="S3b", values=False, design=False)
    common.add_baseline_arg(p)
    common.add_case_args(p)
    p.add_argument("--objectives", default="body_acc,tire_load_max", action=common.Once,
                   help="two or three outputs to minimise, comma-separated: RMS outputs "
                        "(body_acc, pitch_acc, travel_front, ..., body_acc_wk, comfort_av), "
                        "axle aggregates (travel_max, travel_sum, tire_load_max, "
                        "tire_load_sum) or static ones (sag_front, ...); not the modal "
                        "outputs (bounce_damping_ratio, ...): bound those with --limit")
    p.add_argument("--point", type=float, default=None, action=common.Once,
                   help="body point for point_acc_wk, m ahead of the CG")
    p.add_argument("--points", type=common.COUNT, default=None, action=common.Once,
                   help="epsilon levels per constrained objective (default 12 for two "
                        "objectives, 5 for three)")
    p.add_argument("--reference", type=float, default=None, action=common.Once,
                   help="hypervolume reference point in every objective, in units of the "
                        "baseline's value (default 2)")
    common.add_constraint_args(p)
    add_search_args(p)
    p.add_argument("--csv", default=None, action=common.Once, metavar="FILE.csv",
                   help="write the front (values, normalised values, element values)")
    p.add_argument("--plot", default=None, action=common.Once, metavar="FILE.png",
                   help="draw the front with S0's and the paper's Table 3 designs")


def cmd_pareto(args) -> int:
    # lazy: the fronts and PSO load only when this command runs
    from lti.pareto import REFERENCE, objective_refusal, pareto
    from lti.swarm import PSOOptions  # lazy: as lti.pareto

    scenario, _ = common.scenario_of(args), common.layout_of(args.layout)  # --layout's message
    refused = [r for r in map(objective_refusal, split_list(args.objectives, "--objectives")) if r]
    if refused:
        raise InputError(f"--objectives: {refused[0][0]}; use --limit '{refused[0][1]}'")
    objectives = parse_objectives(args.objectives, args.point)
    limit, constraints = parse_travel_limit(args.travel_limit), constraints_of(args, args.point)
    csv_path = common.checked_output(args.csv, (".csv",), "--csv")
    plot_path = common.checked_output(args.plot, (".png",), "--plot")
    refusal = refuser(args.force, ADVICE, lambda est: _announce(est, args.force))
    with Executors(args) as ex:
        front = pareto(args.layout, objectives, scenario, constraints=constraints,
                       travel_limit=limit, points=args.points, seed=args.seed,
                       options=PSOOptions(particles=args.particles, iterations=args.iterations),
                       reference=REFERENCE if args.reference is None else args.reference,
                       executor=ex.executor, workers=ex.workers,
                       progress=terminal_bar("pareto"), on_estimate=refusal,
                       baseline=common.baseline_of(args))
    if csv_path is not None:
        common.write_atomic(csv_path, lambda fh: fh.write(front.to_csv().encode()))
    if plot_path is not None:
        _plot_front(plot_path, front, "; ".join(common.vehicle_lines(args, front.problem.loads)))
    common.emit(front, args)
    return 0


def _announce(est, force: bool) -> None:
    """The time estimate on stderr before the sweep starts (a refusal is one line of its
    own instead)."""
    if force or not est.exceeded:
        print(f"pareto: {est.what}: about {est.value:.0f} s on {est.workers} worker(s); "
              f"limit {est.limit:g} s", file=sys.stderr, flush=True)


def _plot_front(path, front, vehicle_text: str = "") -> None:
    # lazy: matplotlib only when a figure is asked for
    from matplotlib.ticker import MaxNLocator

    from ..reports.plotting import axis_name, plt, unit_label  # lazy: imports matplotlib

    o, Fn, base = front.objectives, front.normalised, front.baseline
    # constrained layout: the secondary axes, their labels and the colour bar all get room
    fig, ax = plt.subplots(figsize=(6.8, 4.8), layout="constrained")
    if len(o) == 2:
        ax.plot(Fn[:, 0], Fn[:, 1], ".", ms=2, label=f"{front.name} front")
    else:
        sc = ax.scatter(Fn[:, 0], Fn[:, 1], c=Fn[:, 2], s=3, cmap="viridis",
                        label=f"{front.name} front")
        fig.colorbar(sc, ax=ax, label=f"{axis_name(o[2])} / S0", pad=0.03)
    for k, v in front.marks.items():
        ax.plot(*(v / base)[:2], "k*" if k.startswith("S0") else "rs", ms=9, label=k)
    for k, (axis, side) in enumerate((("x", "top"), ("y", "right"))):  # S0's values (SI)
        name, scale = o[k], (lambda v, b=base[k]: v * b, lambda v, b=base[k]: v / b)
        getattr(ax, f"set_{axis}label")(f"{axis_name(name)} / S0 (Table 3)")
        sec = getattr(ax, f"secondary_{axis}axis")(side, functions=scale)  # the absolute axes
        getattr(sec, f"set_{axis}label")(f"{axis_name(name)} ({unit_label(front.units[k])})")
        getattr(sec, f"{axis}axis").set_major_locator(MaxNLocator(5))
    cases = len(front.problem.cases)
    where = "" if cases == 1 else f"; absolute axes: S0's values on the first of {cases} cases"
    ax.set_title(f"{front.name}: hypervolume {front.hypervolume:.4g} (reference "
                 f"{front.reference[0]:g}){where}\n{vehicle_text}", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    common.write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)
