"""``halfcar bounds``: how good can any suspension be (issue 26).

The ladder is :func:`lti.bounds.bounds`'s, which renders itself (``--json`` is its
``to_dict()``); this module defines the options and passes the re-check lines the
options that reproduce them.
"""

from __future__ import annotations

import sys
from dataclasses import replace

from lti.errors import InputError

from . import common
from .cmd_check import objective_of
from .parsing import car_of, parse_axle_range, split_list

__all__ = ["add_parser", "cmd_bounds"]


def add_parser(sub) -> None:
    """Add the ``bounds`` subparser to ``sub`` (the parser's subparsers)."""
    p = sub.add_parser("bounds", help="the ladder of limits: the active limit and the best "
                       "positive-real strut of each McMillan degree, realised as a network "
                       "(objectives on the raw outputs only: body_acc, pitch_acc, travel_*, "
                       "tire_load_*, seat_acc; one road at one speed)")
    common.add_case_args(p)
    common.add_baseline_arg(p)
    common.add_objective_args(p, travel=("off",), own_term=False, point=None,
                              on="the raw outputs only, e.g. body_acc=1")
    p.add_argument("--static-stiffness", default="10000:100000", action=common.Once,
                   metavar="LO:HI", help="each strut's static stiffness range, N/m (the "
                                         "positive-real class's residue at s = 0)")
    p.add_argument("--degrees", default="1,2,3,4", action=common.Once,
                   help="McMillan degrees of the passive rungs, 1-6, comma-separated")
    p.add_argument("--starts", type=common.COUNT, default=4, action=common.Once,
                   help="random starts of the local search per degree and family (at most "
                        "1000)")
    p.add_argument("--seed", type=common.SEED, default=0, action=common.Once,
                   help="seed of the starts")
    p.add_argument("--json", action=common.OnceFlag, help="print one JSON object (SI units)")


def _degrees(text: str) -> list[int]:
    from lti.passive import MAX_DEGREE  # lazy: the search's module

    items = [d.lstrip("0") for d in split_list(text, "--degrees")]
    if not items or len(set(items)) != len(items) or not all(
            d.isdigit() and int(d) <= MAX_DEGREE for d in items):
        raise InputError(f"--degrees must be distinct integers 1-{MAX_DEGREE}, "
                         f"comma-separated, got {text!r}")
    return [int(d) for d in items]


def cmd_bounds(args) -> int:
    from lti.bounds import bounds  # lazy: the search loads only when this command runs
    from lti.passive import MAX_STARTS  # lazy: as above

    common.not_full(args, "bounds")
    if args.starts > MAX_STARTS:
        raise InputError(f"--starts must be at most {MAX_STARTS}, got {args.starts}")
    scenario = common.scenario_of(args, events=False)
    if len(scenario.conditions) * len(scenario.loads) > 1:
        raise InputError(f"--profile/--vehicle: bounds takes one road at one speed on one car, "
                         f"got {len(scenario.conditions)} x {len(scenario.loads)} cases")
    rng = parse_axle_range(args.static_stiffness, "--static-stiffness", "stiffness",
                           car_of(args))
    if rng["front"] != rng["rear"]:
        raise InputError(f"--static-stiffness: bounds takes one range for both struts, got "
                         f"{args.static_stiffness!r}")
    res = bounds(scenario, objective=objective_of(args), degrees=_degrees(args.degrees),
                 stiffness=rng["front"], baseline=common.baseline_of(args),
                 starts=args.starts, seed=args.seed,
                 progress=lambda line: print(f"bounds: {line}", file=sys.stderr, flush=True))
    common.emit(replace(res, check_options=tuple(common.replay(args, common.CHECK_OPTIONS))),
                args)
    return 0
