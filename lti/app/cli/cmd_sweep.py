"""``halfcar sweep``: one design over many roads and speeds in one batched solve
(:func:`lti.sweep.sweep`), or over an operating profile."""

from __future__ import annotations

from dataclasses import replace

from lti.errors import InputError
from lti.scenario import Scenario
from lti.sweep import sweep

from . import common
from .cmd_check import SIMULATE_NOTE
from .parsing import parse_speeds, speeds_unit, split_list

__all__ = ["cmd_sweep"]


def cmd_sweep(args) -> int:
    profile = args.profile is not None or len(common.vehicles_of(args)) > 1
    suspension = common.suspension_of(args)
    csv_path = common.checked_output(args.csv, (".csv",), "--csv")
    plot_path = common.checked_output(args.plot, (".png",), "--plot")
    if profile:
        if {"roads", "speeds"} & getattr(args, "_seen", set()):
            raise InputError("give --profile, or --roads and --speeds, not both")
        if args.profile is None:
            raise InputError("several --vehicle files in a sweep need --profile (the roads "
                             "and speeds of each load case)")
        if csv_path or plot_path:
            raise InputError("--csv and --plot take a grid of --roads and --speeds, not a "
                             "--profile")
        scenario = common.scenario_of(args, events=False)
    elif "baseline" in getattr(args, "_seen", set()):
        raise InputError("--baseline takes a --profile: a grid of --roads and --speeds has no "
                         "J to normalise (its rows are absolute RMS values)")
    else:
        roads = [common.road_of(args, g) for g in split_list(args.roads, "--roads")]
        scenario = Scenario.grid(roads, parse_speeds(args.speeds), vehicle=common.vehicle_of(args),
                                 independent=args.independent, point=args.point,
                                 coherence=common.coherence_of(args))
    result = replace(sweep(suspension, scenario, baseline=common.baseline_of(args)),
                     speed_unit=speeds_unit(args.speeds),
                     vehicle_lines=tuple(common.vehicle_lines(args, scenario.loads if profile
                                                              else None)),
                     advice=SIMULATE_NOTE)
    if csv_path is not None:
        common.write_atomic(csv_path, lambda fh: fh.write(result.to_csv().encode()))
    if plot_path is not None:
        from ..reports.plotting import plt, sweep_figure  # lazy: matplotlib only for a figure

        fig = sweep_figure(result, n1=args.n1, vehicle_line=common.vehicle_lines(args)[0])
        common.write_atomic(plot_path, lambda fh: fig.savefig(fh, format="png", dpi=100))
        plt.close(fig)
    common.emit(result, args)
    return 0
