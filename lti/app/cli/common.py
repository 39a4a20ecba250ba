"""What every ``halfcar`` command shares: options, the design, the car, the road, output.

Conventions: SI units in and out (Hz only in plots); every option may be given once; every
``--json`` object echoes its ``inputs`` (with the package version) beside its results and
never holds NaN or Infinity; files are checked before any long computation and written
atomically (a temporary file in the same folder, then renamed).
"""

from __future__ import annotations

import argparse
import math
import os
import shlex
from pathlib import Path

from lti import files
from lti.design_file import read_design, write_design
from lti.errors import InputError, echo
from lti.files import resolved
from lti.fitness import OBJECTIVES, TRAVEL_MODES
from lti.network import Strut
from lti.presets import ResolvedLayout, resolve_layout
from lti.rendering import dumps, finite_or_none, package_version
from lti.rendering import vehicle_lines as rendering_vehicle_lines
from lti.road import DEFAULT_N1, ISO8608_GRADES, N0, Road
from lti.scenario import Condition, LoadCase, Scenario
from lti.suspension import Suspension
from lti.vehicle import HalfCar

from .parsing import car_of, parse_values, split_list, vehicle_files, vehicles_of

__all__ = ["Once", "OnceFlag", "Repeat", "add_constraint_args", "add_objective_args",
           "add_design_args", "add_baseline_arg", "baseline_of", "labelled_designs",
           "save_design", "add_event_args", "events_of", "replay", "CHECK_OPTIONS",
           "vehicle_lines",
           "add_case_args", "add_profile_args", "scenario_of", "vehicles_of", "check_n1",
           "add_vehicle_args", "add_road_args", "vehicle_of", "road_of", "suspension_of",
           "coherence_of", "add_side_arg", "side_of", "add_anti_roll_args", "with_anti_roll",
           "not_full", "anti_roll_of",
           "layout_of", "emit", "emit_json", "checked_output", "write_atomic",
           "package_version", "finite_or_none"]

#: Longest output file name accepted (the temporary file beside it needs room too).
MAX_NAME = 200
#: n1 must stay well below n0 for eq (22) to describe the road (cycle/m).
N1_MAX = 0.5 * N0


class Once(argparse.Action):
    """Store an option's value, refusing a second occurrence (no silent last-one-wins)."""

    def __call__(self, parser, namespace, values, option_string=None):
        seen = getattr(namespace, "_seen", set())
        if self.dest in seen:
            parser.error(f"{option_string} given more than once")
        seen.add(self.dest)
        namespace._seen = seen
        _record(namespace, self.dest, option_string, values)
        setattr(namespace, self.dest, values)


class OnceFlag(Once):
    """A ``store_true`` flag that may be given once."""

    def __init__(self, option_strings, dest, default=False, required=False, help=None):
        super().__init__(option_strings, dest, nargs=0, default=default, required=required,
                         help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        super().__call__(parser, namespace, True, option_string)


class Repeat(argparse.Action):
    """An option that may be given several times, each value appended (``--limit``)."""

    def __call__(self, parser, namespace, values, option_string=None):
        items = list(getattr(namespace, self.dest, None) or [])
        items.append(values)
        _record(namespace, self.dest, option_string, values)
        setattr(namespace, self.dest, items)


def _record(namespace, dest: str, option: str | None, value) -> None:
    """Remember an option as given (``replay``)."""
    given = getattr(namespace, "_given", [])
    given.append((dest, option, value))
    namespace._given = given


def replay(args, dests) -> list[str]:
    """The command-line tokens of the options among ``dests`` that were given, in the
    order given (numbers in full precision, flags alone): what reproduces them in
    another command."""
    out: list[str] = []
    for dest, option, value in getattr(args, "_given", []):
        if dest not in dests or option is None:
            continue
        if value is True:
            out.append(option)
        else:
            out += [option, repr(value) if isinstance(value, float) else str(value)]
    return out


#: Options that change what ``check`` computes for a design: the car, where and how it is
#: used, the objective, the constraints and the road events (for printed re-check lines).
CHECK_OPTIONS = ("vehicle", "kt", "road", "speed", "n1", "independent", "coherence", "profile",
                 "baseline",
                 "load_shares", "aggregate", "objective", "weights", "travel", "point",
                 "static_stiffness", "sag_max", "ride_frequency", "travel_limit",
                 "tire_load_ratio_max", "limit", "event", "event_speed", "no_lift_off",
                 "event_travel_max", "side")


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text!r}")
    return v


def _integer(low: int, what: str):
    """An option type: an integer of at least ``low`` (``what`` says which, in errors)."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            v = low - 1
        if v < low:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
        return v
    return parse


POSITIVE, SEED, COUNT = _positive, _integer(0, "a non-negative integer"), \
    _integer(1, "a positive integer")


def quantity(kind: str):
    """An argparse type: a positive number with an optional unit of ``kind``
    (:mod:`.units`), in SI; a speed within :data:`lti.road.SPEED_RANGE`, and one above
    :data:`.units.SPEED_WARN` without a unit gets a warning line asking whether km/h was
    meant."""
    from lti.road import SPEED_RANGE  # lazy: light
    from lti.units import SPEED_WARN, parse_quantity  # lazy: light

    def convert(text: str) -> float:
        try:
            v, unit = parse_quantity(text, kind, "")
        except ValueError as e:
            msg = str(e)
            if msg.startswith("expected a finite"):
                msg = f"must be a positive finite number, got {text!r}"
            elif msg.startswith("expected a number"):
                msg = f"must be a number, got {text!r}"
            raise argparse.ArgumentTypeError(msg) from None
        if not v > 0:
            raise argparse.ArgumentTypeError(f"must be a positive finite number, got {text!r}")
        if kind == "speed" and not SPEED_RANGE[0] <= v <= SPEED_RANGE[1]:
            raise argparse.ArgumentTypeError(
                f"speed must lie between {SPEED_RANGE[0]:g} and {SPEED_RANGE[1]:g} m/s, got "
                f"{text!r}")
        if kind == "speed" and not unit and SPEED_WARN < v:
            import sys  # lazy: only for the warning

            print(f"halfcar: warning: a speed of {v:g} m/s is {v * 3.6:.0f} km/h; give "
                  f"{text.strip()}km/h if km/h was meant", file=sys.stderr)
        return v

    convert.__name__ = kind
    return convert


SPEED, STIFFNESS, TIME = (quantity(k) for k in ("speed", "stiffness", "time"))


def add_design_args(p, layout_default: str = "S1", values: bool = True,
                    several: bool = False, design: bool = True) -> None:
    """``--layout``, ``--front``, ``--rear`` and ``--design``; with ``several``,
    ``--layout`` takes a comma-separated list (as ``event``: presets, or one expression with
    the values)."""
    if design:
        p.add_argument("--design", default=None, action=Once, metavar="FILE.toml",
                       help="a design file ([design] layout, [design.front], [design.rear]: "
                            "what optimize --save writes) instead of --layout/--front/--rear")
    p.add_argument("--layout", default=layout_default, action=Once,
                   help="layouts, comma-separated: presets (S0, S1, S2, S3, S3b; any case) "
                        "or one network expression with --front/--rear, e.g. S0,S3b"
                   if several else
                        "preset (S0, S1, S2, S3, S3b; any case) or a network expression, "
                        "e.g. 'k | (b - c)'")
    if values:
        p.add_argument("--front", "--strut", default="", action=Once, dest="front",
                       help="front values, e.g. k=10000,c=1500,b=300 (N/m, N s/m, kg); "
                            "override a preset's, required for an expression; on a quarter "
                            "car the one strut's (alias --strut)")
        p.add_argument("--rear", default="", action=Once, help="rear values, same form (half car)")


def add_swarm_args(p, restarts: str, seed: str) -> None:
    """``--particles``, ``--iterations``, ``--restarts`` and ``--seed`` of one PSO search
    (``optimize``, ``design-inerter``), with the help of the last two."""
    p.add_argument("--particles", type=COUNT, default=40, action=Once, help="swarm size")
    p.add_argument("--iterations", type=COUNT, default=200, action=Once,
                   help="PSO iterations")
    p.add_argument("--restarts", type=COUNT, default=None, action=Once, help=restarts)
    p.add_argument("--seed", type=SEED, default=0, action=Once, help=seed)


def add_baseline_arg(p) -> None:
    """``--baseline``: the design J and every change column are relative to."""
    p.add_argument("--baseline", default="S0", action=Once, metavar="PRESET|FILE.toml",
                   help="the reference of J and of every change: a preset (its Table 3 "
                        "values) or a design file, e.g. your production design; it is held "
                        "to the same constraints (the output says if it breaks one)")


def baseline_of(args) -> Suspension | str:
    """``--baseline``: a preset's name or the design of a design file."""
    text = args.baseline
    if text.lower().endswith(".toml"):
        return read_design(text, one_strut=car_of(args) == "quarter")
    try:
        layout = resolve_layout(text)
    except ValueError:
        layout = None
    if layout is None or layout.name is None:
        raise InputError(f"--baseline must be a preset (S0, S1, S2, S3, S3b) or a design "
                         f"file FILE.toml, got {text!r}")
    return layout.name


#: What a vehicle file holds, for ``--vehicle``'s help.
VEHICLE_KEYS = ("masses, geometry, tyres, motion ratios, tyre damping, top mounts; tire_load_* "
                "is the tyre spring's part k_t (z_w - z)), a [quarter_car] table (--quarter) "
                "or a [full_car] table (--full")


def add_vehicle_args(p, loads: bool = False) -> None:
    """``--vehicle`` and ``--kt``; with ``loads``, ``--vehicle`` may be repeated (one load
    case each) and ``--load-shares`` weighs them."""
    if loads:
        p.add_argument("--vehicle", default=None, action=Repeat, metavar="FILE.toml",
                       help=f"vehicle file with a [vehicle] table (see `halfcar vehicle`; "
                            f"{VEHICLE_KEYS}); repeat it for several load cases (equal shares "
                            "unless --load-shares); default: the paper's Table 2 car")
        p.add_argument("--load-shares", default=None, action=Once, metavar="S1,S2,...",
                       help="shares of the --vehicle load cases (normalised)")
    else:
        p.add_argument("--vehicle", default=None, action=Once, metavar="FILE.toml",
                       help=f"vehicle file with a [vehicle] table (see `halfcar vehicle`; "
                            f"{VEHICLE_KEYS}); default: the paper's Table 2 car")
    p.add_argument("--kt", type=STIFFNESS, default=None, action=Once,
                   help="tyre stiffness of both wheels, N/m (overrides the vehicle's)")


def add_case_args(p) -> None:
    """The cars and where they are used: a repeatable ``--vehicle`` (load cases),
    ``--road``/``--speed`` and ``--profile`` (as every search and ``check`` take them)."""
    add_vehicle_args(p, loads=True)
    add_road_args(p)
    add_profile_args(p)


def add_profile_args(p) -> None:
    """``--profile`` and ``--aggregate`` (operating conditions and load cases)."""
    p.add_argument("--profile", default=None, action=Once,
                   metavar="GRADE@SPEED:SHARE,...|FILE.toml",
                   help="operating profile: road@speed:share items, e.g. "
                        "B@13.9:0.4,B@22.2:0.3,A@33.3:0.3 (grade A-H or G_q(n0) in m^3; m/s; "
                        "shares normalised), or a TOML file of [[condition]] and [[load]] "
                        "tables; replaces --road and --speed")
    p.add_argument("--aggregate", default="mean", choices=("mean", "max"), action=Once,
                   help="J over conditions x loads: the share-weighted mean, or the worst "
                        "case (each case normalised by S0 on that case)")


def add_objective_args(p, weights: bool = True, travel=TRAVEL_MODES, own_term: bool = True,
                       point: str | None = "m ahead of the CG (negative behind), e.g. the "
                                           "driver's seat",
                       on: str = "any outputs, e.g. body_acc_wk=1") -> None:
    """``--objective`` (weights ``on`` which outputs), ``--weights`` (eq 24's), ``--travel``
    and ``--point`` (the body point's help after ``m``), each but the first left out where a
    command has none."""
    p.add_argument("--objective", default="eq24", action=Once,
                   help=f"{' or '.join(OBJECTIVES)}, or weights on {on},"
                        "tire_load_front=0.2 (J is normalised so the baseline, S0 by "
                        "default, = 1); default eq24 on the half car, and on a quarter car "
                        "'quarter': comfort, tyre load and travel with equal weights "
                        "(body_acc=1,travel=1,tire_load=1)")
    if weights:
        p.add_argument("--weights", default=None, action=Once,
                       help="eq (24)'s weights, e.g. w1=0.4,w2=0.2,w3=0.1,w4=0.1 (overrides "
                            "--objective)")
    p.add_argument("--travel", default="off", choices=travel, action=Once,
                   help="travel condition: penalty adds 10 x the relative travel excess "
                        "over the baseline" + " as its own term" * own_term)
    if point is not None:
        p.add_argument("--point", type=float, default=None, action=Once,
                       help=f"body point for point_acc_wk, {point}")


def add_constraint_args(p) -> None:
    """The constraints of every search (one set, :func:`lti.app.cli.parsing.constraints_of`)."""
    p.add_argument("--static-stiffness", default="10000:100000", action=Once,
                   metavar="LO:HI",
                   help="each strut's static stiffness range, N/m (front=LO:HI,rear=LO:HI "
                        "per axle; none for no such constraint)")
    p.add_argument("--sag-max", default=None, action=Once, metavar="METRES",
                   help="largest static sag at each wheel under the car's weight, m (the strut "
                        "itself compresses motion_ratio times less: strut_sag_*)")
    p.add_argument("--ride-frequency", default=None, action=Once, metavar="LO:HI",
                   help="range of each axle's springs-only ride-frequency estimate "
                        "sqrt(k_ride/m_corner)/2pi, Hz (front=LO:HI,rear=LO:HI per axle); "
                        "the body's modes are --limit 'bounce_frequency<=HZ' and the like; "
                        "--limit 'body_damping_ratio>=0.2' keeps out a ringing body")
    p.add_argument("--travel-limit", default=None, action=Once, metavar="METRES|S0",
                   help="each axle's RMS travel at most this (m), or S0 for the baseline's own (S0 "
                        "unless --baseline)")
    p.add_argument("--tire-load-ratio-max", default=None, action=Once, metavar="X",
                   help="largest RMS dynamic tyre load over the static wheel load, each axle")
    p.add_argument("--limit", default=None, action=Repeat, metavar="'OUTPUT<=VALUE'",
                   help="a constraint on any output: 'OUTPUT<=VALUE' or 'OUTPUT>=VALUE', VALUE "
                        "in SI units or S0 (the baseline's value on the same case), in quotes "
                        "(a shell reads < and > as redirections), e.g. --limit "
                        "'body_acc>=0.2'; may be repeated")


def add_event_args(p) -> None:
    """Road events inside the design problem: ``--event`` (repeatable), ``--event-speed``
    and the event constraints ``--no-lift-off`` and ``--event-travel-max``."""
    from .event_spec import EVENT_HELP  # lazy: light, keeps the import order simple

    p.add_argument("--event", default=None, action=Repeat, metavar="SPEC",
                   help=EVENT_HELP + "; may be repeated: the event_* outputs are the worst "
                        "over the events")
    add_side_arg(p)
    p.add_argument("--event-speed", type=SPEED, default=None, action=Once,
                   metavar="SPEED", help="speed over the events, m/s or with a unit "
                                         "(30km/h) (default: --speed)")
    p.add_argument("--no-lift-off", action=OnceFlag,
                   help="no wheel may leave the road in the events (event_unload_ratio <= 1)")
    p.add_argument("--event-travel-max", default=None, action=Once, metavar="METRES",
                   help="largest compression in the events at the wheel (the bump-stop clearance "
                        "over the motion ratio), m")


def add_side_arg(p) -> None:
    """``--side left|right|both``: a full car's wheels that meet the events."""
    p.add_argument("--side", default="both", choices=("left", "right", "both"), action=Once,
                   help="the wheels that meet every event: a full car's left wheels, its "
                        "right ones or both (every other car meets an event on its one "
                        "track)")


def side_of(args, car: str) -> str:
    """``--side``, refused on a car with one track unless it is ``both``."""
    side = getattr(args, "side", "both")
    if side != "both" and car != "full":
        raise InputError(f"--side {side} is a full car's (its {side} wheels); the {car} car "
                         "meets an event on its one track (a [full_car] vehicle file: "
                         "halfcar vehicle --full)")
    return side


def events_of(args) -> tuple:
    """The :class:`lti.cases.EventCase` tuple of ``--event`` and ``--event-speed``
    (``()`` without ``--event``)."""
    texts = getattr(args, "event", None) or ()
    if not texts:
        if getattr(args, "event_speed", None) is not None:
            raise InputError("--event-speed is given without --event")
        if getattr(args, "side", "both") != "both":
            raise InputError(f"--side {args.side} is given without --event")
        return ()
    from lti.scenario import EventCase  # lazy: events only when given

    from .event_spec import parse_event  # lazy: as above

    speed = args.event_speed if args.event_speed is not None else args.speed
    side = side_of(args, vehicles_of(args)[0].kind)
    label = "" if side == "both" else f" under the {side} wheels"
    return tuple(EventCase(parse_event(t), speed, name=t + label, side=side) for t in texts)


def add_road_args(p, grade: bool = True) -> None:
    """``--road``, ``--speed``, ``--n1``, ``--independent``."""
    if grade:
        p.add_argument("--road", default="A", action=Once,
                       help="ISO 8608 grade A-H (geometric mean of Table 1)")
        p.add_argument("--speed", type=SPEED, default=10.0, action=Once,
                       help="speed, m/s, or with a unit: 36km/h, 22mph")
    p.add_argument("--n1", type=POSITIVE, default=DEFAULT_N1, action=Once,
                   help=f"road filter cut-off, cycle/m (below {N1_MAX:g})")
    p.add_argument("--independent", action=OnceFlag,
                   help="independent front/rear road inputs instead of the wheelbase delay")
    p.add_argument("--coherence", default=None, action=Once,
                   metavar="identical|independent|isotropic|GAMMA",
                   help="a full car's left-right road coherence: identical tracks, "
                        "independent ones, the isotropic road's x K1(x) (the default), or a "
                        "constant GAMMA in [-1, 1]")


def vehicle_lines(args, loads=None) -> list[str]:
    """``vehicle ...`` line(s) for a command's text output (:func:`lti.rendering.vehicle_lines`):
    the file (or Table 2) and the values that differ from Table 2; one per load case."""
    if loads is None:
        loads = [LoadCase(car, 1.0, f or "")
                 for f, car in zip(vehicle_files(args) or [""], vehicles_of(args))]
    return rendering_vehicle_lines(loads)


def vehicle_of(args) -> HalfCar:
    """The car from ``--vehicle`` and ``--kt`` (the first, for several load cases)."""
    return vehicles_of(args)[0]


def scenario_of(args, events: bool = True) -> Scenario:
    """The :class:`lti.scenario.Scenario` of the options: ``--road``/``--speed`` or
    ``--profile`` (text or TOML file), repeated ``--vehicle`` with ``--load-shares``,
    ``--aggregate``, ``--independent``, ``--point`` and (with ``events``) ``--event``."""
    # lazy: profiles are read only when given
    from lti.profile import parse_profile, read_profile  # lazy: as above
    from lti.scenario import LoadCase  # lazy: as above

    from .parsing import parse_shares  # lazy: as above

    cars = vehicles_of(args)
    seen = getattr(args, "_seen", set())
    profile = getattr(args, "profile", None)
    if profile is not None and {"road", "speed"} & seen:
        raise InputError("give --profile, or --road and --speed, not both")
    shares_text = getattr(args, "load_shares", None)
    if shares_text is not None and len(cars) < 2:
        raise InputError("--load-shares needs two or more --vehicle files")
    shares = parse_shares(shares_text, len(cars), "--load-shares") if shares_text \
        else [1.0] * len(cars)
    files = args.vehicle if isinstance(args.vehicle, list) else []
    # one car is named by its file as typed (the vehicle line), several by their stems
    loads = tuple(LoadCase(v, s, (f if len(cars) == 1 else Path(f).stem) if f else "")
                  for v, s, f in zip(cars, shares, files or [None]))
    conditions = None
    if profile is not None:
        check_n1(args)
        if profile.strip().lower().endswith(".toml"):
            conditions, file_loads = read_profile(profile, cars[0], n1=args.n1)
            if file_loads:
                if len(cars) > 1:
                    raise InputError("give the load cases as [[load]] tables in the profile "
                                     "file or as repeated --vehicle, not both")
                loads = file_loads
            conditions = conditions or None
        else:
            try:
                conditions = parse_profile(profile, args.n1)
            except InputError as e:  # the library's "profile ..." is this option's
                raise InputError(f"--{e}") from None
    if conditions is None:
        conditions = (Condition(road_of(args), args.speed),)
    return Scenario(conditions=tuple(conditions), loads=loads,
                    events=events_of(args) if events else (),
                    aggregate=getattr(args, "aggregate", "mean"),
                    independent=bool(getattr(args, "independent", False)),
                    point=getattr(args, "point", None), coherence=coherence_of(args))


def coherence_of(args):
    """``--coherence`` (None when not given), refused on a car that is not a full car."""
    text = getattr(args, "coherence", None)
    if text is not None and vehicles_of(args)[0].kind != "full":
        raise InputError(f"--coherence is a full car's left-right road coherence; the "
                         f"{vehicles_of(args)[0].kind} car runs on one track (a [full_car] "
                         f"vehicle file: halfcar vehicle --full), got {echo(text)}")
    if text is not None:
        from lti.coherence import Coherence  # lazy: a full car's only

        try:
            return Coherence.parse(text)
        except (InputError, TypeError) as e:
            raise InputError(f"--coherence: {e}") from None
    return text


def check_n1(args) -> None:
    """``--n1`` below :data:`N1_MAX`."""
    if args.n1 >= N1_MAX:
        raise InputError(f"--n1 must be below {N1_MAX:g} cycle/m (well below n0 = {N0:g}, "
                         f"or eq (22) no longer describes the road), got {args.n1:g}")


def road_of(args, grade: str | None = None) -> Road:
    """The road from ``--road`` (or ``grade``) and ``--n1``."""
    check_n1(args)
    g = args.road if grade is None else grade
    if str(g).strip().upper() not in ISO8608_GRADES:
        raise InputError(f"--road{'s' if grade is not None else ''} must be ISO 8608 grade(s) "
                         f"A-H, got {g!r}")
    try:
        return Road.iso(g, n1=args.n1)
    except ValueError as e:
        raise InputError(f"--n1: {e}") from None


def layout_of(text: str) -> ResolvedLayout:
    """``--layout``: a preset in any case, or an expression (:func:`lti.presets.resolve_layout`).

    Returns ``(preset name or None, Network)``.
    """
    try:
        return resolve_layout(text)
    except ValueError as e:  # the resolver's one message, with the option's name
        raise InputError(f"--{e}") from None


def suspension_of(args) -> Suspension:
    """The :class:`lti.suspension.Suspension` of ``--design``, or of ``--layout``,
    ``--front`` and ``--rear``: a preset's Table 3 values with the given ones over them, or
    an expression's values, which both options must give."""
    if getattr(args, "design", None) is not None:
        given = sorted({"layout", "front", "rear"} & getattr(args, "_seen", set()))
        if given:
            raise InputError(f"give --design or --{given[0]}, not both (the file holds the "
                             "layout and its values)")
        design = read_design(args.design, one_strut=car_of(args) == "quarter")
        if design.anti_roll and getattr(args, "anti_roll", None) is not None:
            raise InputError("give --design (its file holds the anti-roll networks) or "
                             "--anti-roll, not both")
        return with_anti_roll(design, args)
    layout = layout_of(args.layout)
    one = car_of(args) == "quarter"
    if one and "rear" in getattr(args, "_seen", set()):
        raise InputError("--rear: a quarter car has one strut, given by --front (or --strut)")
    front, rear = parse_values(args.front, "--front"), parse_values(args.rear, "--rear")
    if layout.name is None and (not front or not (rear or one)):
        raise InputError(f"--layout {layout.network.expression!r} is not a preset, so --front"
                         f"{'' if one else ' and --rear'} must give values for "
                         f"{', '.join(layout.network.names)}")
    fs = Strut(layout.network, {**(layout.preset.front.as_dict() if layout.preset else {}),
                                **front}, "--front")
    rs = fs if one else Strut(layout.network, {  # a quarter car's model reads the front
        **(layout.preset.rear.as_dict() if layout.preset else {}), **rear}, "--rear")
    return with_anti_roll(Suspension.of(fs, rs), args)


def not_full(args, command: str) -> None:
    """Refuse a full car on a command that is the half and the quarter car's so far."""
    if car_of(args) == "full":
        raise InputError(f"halfcar {command} takes a half or a quarter car so far; a full "
                         "car takes check, optimize, sweep, catalogue, pareto and event")


def add_anti_roll_args(p, values: bool = True) -> None:
    """``--anti-roll NETWORK`` (a full car's anti-roll network on both axles) and, with
    ``values``, ``--anti-roll-front`` and ``--anti-roll-rear`` (its values)."""
    p.add_argument("--anti-roll", default=None, action=Once, metavar="NETWORK",
                   help="a full car's anti-roll network on both axles' twist, e.g. k (a bar) "
                        "or 'k | b' (with a rotary inerter); " + (
                            "its values by --anti-roll-front/--anti-roll-rear (N m/rad, "
                            "N m s/rad, kg m^2)" if values else
                            "tuned with the struts (the car must have no bar of its own)"))
    if values:
        for ax in ("front", "rear"):
            p.add_argument(f"--anti-roll-{ax}", default=None, action=Once, metavar="VALUES",
                           help=f"the {ax} anti-roll network's values, e.g. k=15000")


def with_anti_roll(design: Suspension, args) -> Suspension:
    """``design`` with ``--anti-roll`` and its ``--anti-roll-front``/``--anti-roll-rear``
    values (as it is without them)."""
    net = anti_roll_of(args)
    given = [ax for ax in ("front", "rear") if getattr(args, f"anti_roll_{ax}", None)]
    if net is None:
        if given:
            raise InputError(f"--anti-roll-{given[0]} needs --anti-roll NETWORK")
        return design
    if not hasattr(args, "anti_roll_front"):  # optimize: the network is tuned, not given
        return design
    if len(given) < 2:
        raise InputError("--anti-roll needs the values of both axles: --anti-roll-front and "
                         "--anti-roll-rear")
    return design.with_anti_roll({ax: (net, parse_values(getattr(args, f"anti_roll_{ax}"),
                                                         f"--anti-roll-{ax}"))
                                  for ax in ("front", "rear")})


def anti_roll_of(args) -> str | None:
    """``--anti-roll`` (None when not given), refused on a car that is not a full car."""
    net = getattr(args, "anti_roll", None)
    car = car_of(args)
    if net is not None and car != "full":
        raise InputError(f"--anti-roll is a full car's anti-roll network (the axles' twist); "
                         f"the {car} car has none (a [full_car] vehicle file: halfcar vehicle "
                         "--full)")
    return net



def labelled_designs(args) -> list[tuple[str, Suspension]]:
    """``(label, Suspension)`` of every ``--layout`` item (comma-separated: presets, or one
    expression with ``--front``/``--rear``), or of ``--design``."""
    if getattr(args, "design", None) is not None:
        design = suspension_of(args)
        return [(design.layout, design)]
    items = split_list(args.layout, "--layout")
    if (args.front or args.rear) and len(items) > 1:
        raise InputError("--front/--rear go with a single --layout (presets use their "
                         "Table 3 values)")
    return [(layout_of(t).label, suspension_of(argparse.Namespace(**{**vars(args), "layout": t})))
            for t in items]


def save_design(path: Path | None, suspension: Suspension, args) -> None:
    """``--save``: write the design file (atomically), and say so in the text."""
    if path is not None:
        try:
            write_design(path, suspension)
        except OSError as e:  # the design is printed above: the run's work is not lost
            raise OSError(e.errno, f"--save {path}: cannot write it ({e.strerror}); the "
                          "design is printed above") from None
        if not getattr(args, "json", False):
            files = vehicle_files(args)
            car = "".join(f" --vehicle {shlex.quote(str(f))}" for f in files)
            print(f"saved the design to {path} (halfcar check --design {path}{car} re-checks "
                  "it)")


def emit(result, args) -> None:
    """Print a verb's result: its ``to_dict()`` as one JSON line with ``--json``, else its
    text (``str``)."""
    if getattr(args, "json", False):
        print(dumps(result.to_dict()))
    else:
        print(result)


def emit_json(obj) -> None:
    """Print one JSON object; non-finite numbers become null (:func:`lti.rendering.dumps`)."""
    print(dumps(obj))


def checked_output(path: str | None, suffixes: tuple[str, ...], option: str = "--out",
                   regular: bool = False, args=None):
    """A writable output path with one of ``suffixes``, checked before any computation.

    Everything the writer would find is found here, so that a bad target is refused
    (:class:`lti.errors.InputError`, status 2, one line) before the work starts, never
    after it: a directory, a missing folder or a folder that is a file, a socket or a
    block device, a FIFO that nobody reads (opened as the writer will,
    :func:`lti.files.check_target`), what is not writable.  A failure while writing (a
    full disk) remains an ``OSError`` (status 1).

    A symlink is followed (:func:`lti.files.resolved`): the file it points to is the one
    written, so its folder is the one that must be writable.  A stream written in place
    (:func:`lti.files.in_place`: a FIFO, ``/dev/null``, ``/dev/stdout``) must be writable
    itself; what is neither a file nor a stream is refused.  With ``regular`` (a
    checkpoint, which is read back and appended to) only a regular file or a new one is
    accepted.  With ``args``, a file the command reads (its vehicle, profile, baseline or
    design file) is refused: writing there would destroy an input.
    """
    if path is None:
        return None
    p = Path(path)
    if len(p.name) > MAX_NAME:
        raise InputError(f"{option}: the file name has {len(p.name)} characters; at most "
                         f"{MAX_NAME}")
    if p.suffix.lower() not in suffixes:
        raise InputError(f"{option} must end in {' or '.join(suffixes)}, got {path!r}")
    if p.is_dir():
        raise InputError(f"{option} {path!r} is a directory; give a file name")
    try:
        target = resolved(p)
        kind = files.kind_of(target)
        if kind is None:  # a new file: its folder must be there
            _check_folder(path, target, option)
        if regular and kind not in (None, "a regular file"):
            raise InputError(f"{option} {path!r} is not a regular file (it is {kind}): "
                             f"{option} must be a regular file")
        reads = [*vehicle_files(args), *(getattr(args, k, None) or "" for k in
                                         ("profile", "baseline", "design"))] if args else []
        if any(Path(f).exists() and resolved(Path(f)) == target for f in reads if f):
            raise InputError(f"{option} {path!r} is a file this command reads: write "
                             "elsewhere (it would be replaced)")
        stream = files.check_target(p)
    except PermissionError:
        raise InputError(f"{option} {path!r} is not writable") from None
    except OSError as e:
        raise InputError(f"{option} {path!r}: {e.strerror or e}") from None
    if stream:
        if not os.access(p, os.W_OK):
            raise InputError(f"{option} {path!r} is not writable")
        return p
    parent = target.parent if str(target.parent) else Path(".")
    if not os.access(parent, os.W_OK) or (target.exists() and not os.access(target, os.W_OK)):
        raise InputError(f"{option} {path!r} is not writable")
    return p


def _check_folder(path: str, target: Path, option: str) -> None:
    """The folder of a new file ``target`` exists and is a folder."""
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        what = "is not a folder" if parent.exists() or parent.is_symlink() else \
            "does not exist"
        for above in parent.parents:  # the first of its folders that is a file
            if above.exists() and not above.is_dir():
                parent, what = above, "is not a folder"
        raise InputError(f"{option} {path!r}: the folder {str(parent)!r} {what}")


def write_atomic(path: Path, write) -> None:
    """Call ``write(file_object)`` on a temporary file beside ``path`` (beside a symlink's
    target), then rename it over it (:func:`lti.files.write_atomic`).

    On any failure (a full disk, an interrupt) the temporary file is removed and ``path``
    is left untouched; an ``OSError`` is raised again with ``path`` as its file name, so
    the command prints one line that names the file.  An existing file keeps its mode; a
    new one follows the umask.
    """
    try:
        files.write_atomic(path, write)
    except OSError as e:
        raise OSError(e.errno, f"cannot write it: {e.strerror}", e.filename) from None
