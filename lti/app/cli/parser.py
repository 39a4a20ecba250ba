"""The ``halfcar`` argument parser, and the one place where errors become exit statuses.

The options of ``check``, ``sweep``, ``optimize``, ``simulate``, ``bode``, ``psd`` and the
information commands are defined here; ``catalogue``, ``pareto`` and ``design-inerter``
define theirs in their own modules (:func:`add_parsers`), which keep their top-level
imports light.  Each command runs in its own ``cmd_*`` module, imported only when that
command is chosen (``check`` must start in well under 0.3 s, and the simulator, the plots
and the catalogue pull in scipy.linalg, matplotlib and more).

Errors (:func:`main`): bad input exits with status 2 and one ``halfcar: error: ...`` line
on stderr, never a traceback; an estimate beyond its limit is such an error that names
``--force``; a file or stream that cannot be written, or a run that could not finish,
exits with status 1 and one line; Ctrl-C exits with status 130 and one line, SIGTERM
(e.g. ``kill``, a batch system's time limit) likewise with status 143: both stop a run
the same way, keeping its finished rows where the command keeps them; a
RuntimeWarning inside a command is turned into an error instead of reaching the terminal.
An exception that halfcar did not raise itself is a bug: it exits with status 1 and a line
that says so; ``--debug`` (or ``HALFCAR_DEBUG=1``) shows its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import traceback
import warnings

from . import common
from .cmd_bounds import add_parser as add_bounds_parser
from .cmd_catalogue import add_parser as add_catalogue_parser
from .cmd_design_inerter import add_parsers as add_design_inerter_parser
from .cmd_pareto import add_parser as add_pareto_parser
from .common import SEED, SPEED, TIME, Once, OnceFlag
from .event_spec import EVENT_HELP

__all__ = ["main", "build_parser", "COMMANDS", "Terminated", "error_line", "with_options",
           "OPTION_WORDS"]

#: command -> (module in lti.app, function, one-line help)
COMMANDS = {
    "check": ("cmd_check", "cmd_check", "exact RMS, ISO 2631-1 comfort and J of one design"),
    "sweep": ("cmd_sweep", "cmd_sweep", "one design over roads and speeds (one batched solve)"),
    "optimize": ("cmd_optimize", "cmd_optimize", "tune a layout by PSO on eq (24) or an "
                 "objective"),
    "simulate": ("cmd_simulate", "cmd_simulate", "time simulation with nonlinear fluid "
                 "inerters"),
    "bode": ("cmd_plots", "cmd_bode", "magnitude and phase from each wheel's road input, "
             "of one layout or several"),
    "psd": ("cmd_plots", "cmd_psd", "output PSDs on a road, with the weighted ones, of one "
            "layout or several"),
    "presets": ("cmd_info", "cmd_presets", "the paper's layouts with their Table 3 values"),
    "roads": ("cmd_info", "cmd_roads", "the ISO 8608 grades with their G_q(n0)"),
    "vehicle": ("cmd_info", "cmd_vehicle", "print the default vehicle file (TOML)"),
    "catalogue": ("cmd_catalogue", "cmd_catalogue", "tune and rank every small "
                  "spring-damper-inerter network"),
    "pareto": ("cmd_pareto", "cmd_pareto", "Pareto fronts of a layout for chosen outputs"),
    "event": ("cmd_event", "cmd_event", "bumps, potholes, kerbs: exact transients, VDV, "
              "MTVV, lift-off; ideal and fluid inerters"),
    "design-inerter": ("cmd_design_inerter", "cmd_design_inerter", "design the fluid inerter's "
                       "geometry and oil with the network"),
    "bounds": ("cmd_bounds", "cmd_bounds", "how good any suspension can be: the active limit "
               "and the best passive strut of each degree"),
}


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread like Ctrl-C's ``KeyboardInterrupt``."""

    signum = signal.SIGTERM


def _on_sigterm(signum, frame):
    raise Terminated()


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Defaults in the help, but not an empty one (None, False) nor one the text states."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or "default" in text:
            return text
        return super()._get_help_string(action)


class VersionAction(argparse.Action):
    """``--version``: the installed version, looked up only when asked for."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help=None):
        super().__init__(option_strings, dest, nargs=0, default=default, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        parser._print_message(f"halfcar {common.package_version()}\n", sys.stdout)
        parser.exit()


def did_you_mean(word: str, choices) -> str:
    """`` (did you mean X?)`` for the closest of ``choices`` (difflib), or ``""``."""
    import difflib  # lazy: only for a misspelt word

    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]}?)" if close else ""


class Parser(argparse.ArgumentParser):
    """argparse with the project's conventions: defaults in the help, errors as one line,
    a suggestion for a misspelt command, option or choice."""

    def __init__(self, *a, **kw):
        kw.setdefault("formatter_class", HelpFormatter)
        super().__init__(*a, **kw)

    def parse_known_args(self, args=None, namespace=None):
        ns, extras = super().parse_known_args(args, namespace)
        # unknown options of a command: suggest the command's own closest option
        sub = next((a for a in self._actions if isinstance(a, argparse._SubParsersAction)),
                   None)
        if extras and sub is not None and getattr(ns, "command", None) in sub.choices:
            options = sub.choices[ns.command]._option_string_actions
            hint = next((did_you_mean(x.split("=")[0], options) for x in extras
                         if x.startswith("-") and did_you_mean(x.split("=")[0], options)), "")
            self.error(f"unrecognized arguments: {' '.join(extras)}"[:300] + hint)
        return ns, extras

    def error(self, message):  # one line, status 2
        import re  # lazy: only for an error

        m = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if m:
            message += did_you_mean(m.group(1), re.findall(r"'([^']*)'", m.group(2)))
        self.exit(2, f"halfcar: error: {error_line(message)}\n")

    def _print_message(self, message, file=None):
        # argparse drops write errors (--help > /dev/full would exit 0): let them through
        if message:
            (file or sys.stderr).write(message)


def _fluid(p) -> None:
    p.add_argument("--fluid", default=None, action=Once,
                   help="fluid inerters by statistical linearisation: geometry (eqs 14, 21 "
                        "from each inerter's b, f0 = 30 N: the device simulate uses by "
                        "default), table4 (the nearest row of Table 4), or "
                        "c1=...,c2=...,f0=... (SI; names not given keep their geometry "
                        "values); default: ideal inerters")


def _asymmetry(p) -> None:
    p.add_argument("--damper-asymmetry", type=float, default=1.0, action=Once, metavar="R",
                   help="every damper's rebound/bump coefficient ratio at the same mean "
                        "coefficient (default 1: symmetric); simulated, and the mean offset "
                        "it jacks the body by predicted beside it")


def _json(p) -> None:
    p.add_argument("--json", action=OnceFlag, help="print one JSON object (SI units)")


def _check(sub) -> None:
    c = sub.add_parser("check", help=COMMANDS["check"][2])
    common.add_design_args(c)
    common.add_anti_roll_args(c)
    common.add_case_args(c)
    common.add_baseline_arg(c)
    common.add_objective_args(c)
    common.add_constraint_args(c)
    common.add_event_args(c)
    _fluid(c)
    _json(c)


def _sweep(sub) -> None:
    s = sub.add_parser("sweep", help=COMMANDS["sweep"][2])
    common.add_design_args(s)
    common.add_vehicle_args(s, loads=True)
    common.add_profile_args(s)
    common.add_baseline_arg(s)
    s.add_argument("--roads", default="A,B,C", action=Once, help="ISO 8608 grades, e.g. A,B,C")
    s.add_argument("--speeds", default="5:40:5", action=Once,
                   help="start:stop:step (stop included) or a list, m/s or with a unit, "
                        "e.g. 30km/h:120km/h:10km/h (a range in one unit)")
    common.add_road_args(s, grade=False)
    s.add_argument("--point", type=float, default=None, action=Once,
                   help="body point for point_acc_wk, m ahead of the CG")
    s.add_argument("--csv", default=None, action=Once, metavar="FILE.csv",
                   help="write the rows with a units header")
    s.add_argument("--plot", default=None, action=Once, metavar="FILE.png",
                   help="draw each output against speed, one line per road")
    _json(s)


def _optimize(sub) -> None:
    o = sub.add_parser("optimize", help=COMMANDS["optimize"][2])
    common.add_design_args(o, design=False)
    common.add_case_args(o)
    common.add_baseline_arg(o)
    o.add_argument("--save", default=None, action=Once, metavar="FILE.toml",
                   help="write the tuned design to a design file (halfcar check --design "
                        "FILE.toml re-checks it)")
    common.add_swarm_args(o, "independent runs from seeds seed, seed+1, ...; the spread of J "
                          "shows a stuck run (default: runs until two agree within 0.1 %%, 2 "
                          "to 4, as catalogue; a result no second run confirms is flagged)",
                          "seed of the first run (a non-negative integer)")
    common.add_objective_args(o)
    o.add_argument("--bounds", default="", action=Once,
                   help="per-element bounds, e.g. k=10000:50000,rear.b=50:400 (SI; lo = hi "
                        "fixes a value)")
    o.add_argument("--same-front-rear", action=OnceFlag,
                   help="hold every value equal on both axles")
    common.add_anti_roll_args(o, values=False)
    common.add_constraint_args(o)
    common.add_event_args(o)
    o.add_argument("--force", action=OnceFlag,
                   help="start even when the time estimate exceeds the limit")
    o.epilog = "--front/--rear give a start design (placed as the first particle)."
    _fluid(o)
    _json(o)


def _simulate(sub) -> None:
    sm = sub.add_parser("simulate", help=COMMANDS["simulate"][2])
    common.add_design_args(sm)
    common.add_anti_roll_args(sm)
    common.add_vehicle_args(sm)
    common.add_road_args(sm)
    sm.add_argument("--duration", type=TIME, default=600.0, action=Once,
                    help="simulated time after the burn-in, s")
    sm.add_argument("--dt", type=TIME, default=None, action=Once,
                    help="step, s (default: the converged step for this design)")
    sm.add_argument("--fluid", default=None, action=Once,
                    help="the fluid inerters simulated: geometry (eqs 14, 21 from each "
                         "inerter's b, f0 = 30 N), table4 (the nearest row of Table 4), or "
                         "c1=...,c2=...,f0=... for every inerter (SI; names not given keep "
                         "their geometry values); default: geometry, so an inerter is always "
                         "a fluid one here (check and optimize take --fluid geometry for the "
                         "same device)")
    sm.add_argument("--seed", type=SEED, default=0, action=Once,
                    help="seed of the white noise (a non-negative integer)")
    _asymmetry(sm)
    sm.add_argument("--out", default=None, action=Once, metavar="run.csv|run.npz",
                    help="write the time histories (checked before simulating)")
    sm.add_argument("--force", action=OnceFlag,
                    help="start even when the step count or memory estimate exceeds the limit")
    _json(sm)


def _plots(sub) -> None:
    b = sub.add_parser("bode", help=COMMANDS["bode"][2])
    common.add_design_args(b, several=True)
    common.add_vehicle_args(b)
    b.add_argument("--outputs", default="body_acc,pitch_acc", action=Once,
                   help="outputs to draw, the model's: body_acc, pitch_acc, travel_front, ..., "
                        "tire_load_rear (a quarter car's body_acc, travel, tire_load; seat_acc "
                        "with a seat); default the first two")
    b.add_argument("--out", required=True, action=Once, metavar="FILE.png", help="figure")
    p = sub.add_parser("psd", help=COMMANDS["psd"][2])
    common.add_design_args(p, several=True)
    common.add_vehicle_args(p)
    common.add_road_args(p)
    p.add_argument("--out", required=True, action=Once, metavar="FILE.png|FILE.csv",
                   help="figure, or the PSDs as CSV (one row per frequency; with several "
                        "layouts, per layout and frequency, the layout in a first column)")


def _event(sub) -> None:
    e = sub.add_parser("event", help=COMMANDS["event"][2])
    common.add_design_args(e, several=True)
    from .common import STIFFNESS, Repeat  # lazy: event's own repeatable --vehicle, local

    e.add_argument("--vehicle", default=None, action=Repeat, metavar="FILE.toml",
                   help=f"vehicle file with a [vehicle] table (see `halfcar vehicle`; "
                        f"{common.VEHICLE_KEYS}); repeat it to compare cars: one row per "
                        "design and car; default: the paper's Table 2 car")
    e.add_argument("--kt", type=STIFFNESS, default=None, action=Once,
                   help="tyre stiffness of both wheels, N/m (overrides the vehicle's)")
    e.add_argument("--event", required=True, action=Once, metavar="SPEC", help=EVENT_HELP)
    common.add_side_arg(e)
    e.add_argument("--speed", type=SPEED, default=10.0, action=Once,
                   help="speed, m/s, or with a unit: 30km/h")
    e.add_argument("--point", type=float, default=None, action=Once,
                   help="body point for point_acc_wk (the seat), m ahead of the CG")
    e.add_argument("--fluid", default=None, action=Once,
                   help="also simulate the fluid inerters: c1=..,c2=..,f0=.. or table4 / "
                        "geometry (default: ideal inerters only)")
    _asymmetry(e)
    e.add_argument("--travel-limit", default=None, action=Once, metavar="METRES",
                   help="compression at the wheel at the bump stop, m (the strut's clearance "
                        "over its motion ratio; flags contact; with --fluid "
                        "a stiff stop is simulated)")
    e.add_argument("--duration", default="auto", action=Once,
                   help="measurement period of the metrics, s from the front wheel meeting "
                        "the event, the same for every design; auto: until S0 has decayed "
                        "to 0.1 %% (at least 1 s after the rear wheel left the event), as "
                        "check --event")
    e.add_argument("--plot", default=None, action=Once, metavar="FILE.png",
                   help="time histories of every design on shared axes")
    e.add_argument("--csv", default=None, action=Once, metavar="FILE.csv",
                   help="time histories, one row per design, model and time")
    e.add_argument("--force", action=OnceFlag,
                   help="start even when the time estimate exceeds the limit")
    _json(e)


#: Descriptions of the commands whose one-line help is not enough.
DESCRIPTIONS = {
    "vehicle": "Print the default vehicle file: the paper's Table 2 car (tyres 200 kN/m, "
               "our choice: Table 2 gives none) as a [vehicle] TOML table, SI units, with "
               "the unit of each key in a comment. Save it (halfcar vehicle > car.toml), "
               "change the values and give it to any command as --vehicle car.toml; keys "
               "left out keep these values. --quarter: a [quarter_car] table instead, one "
               "corner (the front of Table 2's car); --full: a [full_car] table, the car made "
               "whole on four wheels (--vehicle takes any of them).",
    "presets": "The paper's layouts S0, S1, S2, S3 and S3b: each one's network expression "
               "and its Table 3 values (N/m, N s/m, kg), front and rear; give one to any "
               "command as --layout.",
    "roads": "The ISO 8608 road grades A-H with the lower, geometric-mean and upper "
             "roughness G_q(n0) of Table 1 (m^3, n0 = 0.1 cycle/m); --road uses the mean.",
}


def _info(sub) -> None:
    for name in ("presets", "roads"):
        q = sub.add_parser(name, help=COMMANDS[name][2])
        _json(q)
    v = sub.add_parser("vehicle", help=COMMANDS["vehicle"][2])
    kind = v.add_mutually_exclusive_group()
    kind.add_argument("--quarter", action=OnceFlag, help="a quarter car's file instead")
    kind.add_argument("--full", action=OnceFlag, help="a full car's file instead (four "
                      "wheels, roll, anti-roll bars, a seat position)")


def _describe(sub) -> None:
    """Give every command a description in its ``--help``: :data:`DESCRIPTIONS`, else its
    one-line help as a sentence."""
    for name, p in sub.choices.items():
        if not p.description:
            text = DESCRIPTIONS.get(name) or COMMANDS[name][2]
            p.description = text[0].upper() + text[1:] + ("" if text.endswith(".") else ".")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    p = Parser(prog="halfcar", description="Half-car inerter suspensions: exact RMS and "
                "ISO 2631-1 comfort on ISO 8608 roads, PSO tuning and fluid-inerter "
                "simulation. SI units throughout.")
    p.add_argument("--version", action=VersionAction,
                   help="show the program's version number and exit")
    p.add_argument("--debug", action="store_true",
                   help="show the traceback of an error (also HALFCAR_DEBUG=1)")
    sub = p.add_subparsers(dest="command", parser_class=Parser, metavar="COMMAND")
    for add in (_check, _sweep, _optimize, _simulate, _plots, _event, _info,
                add_catalogue_parser, add_pareto_parser,
                add_design_inerter_parser, add_bounds_parser):
        add(sub)
    _describe(sub)
    return p


def _run(args) -> int:
    module, func, _ = COMMANDS[args.command]
    # lazy: each command's module (and what it imports) loads only when that command runs
    mod = importlib.import_module(f"lti.app.cli.{module}")
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        return getattr(mod, func)(args)


def _budget_message(e) -> str:
    est = e.estimate
    limit = f"{est.limit:g} s" if est.unit == "s" else f"{est.limit:g} {est.unit}"
    return (f"{est.what} would {est.verb} {est.describe()}, more than the limit of {limit}: "
            f"{e.advice + ', or ' if e.advice else ''}add --force to start anyway")


def _os_message(e: OSError) -> str:
    what = e.strerror or str(e)
    if e.filename is not None and str(e.filename) not in what:
        return f"{str(e.filename)!r}: {what}"
    return what


def _report_bug(e: BaseException, debug: bool) -> int:
    print(f"halfcar: internal error: {type(e).__name__}: {str(e)[:300]} -- this is a bug in "
          "halfcar, not in your input; please report it with the command line "
          "(--debug or HALFCAR_DEBUG=1 shows the traceback)", file=sys.stderr)
    if debug:
        traceback.print_exception(e)
    return 1


#: Longest run of non-blank characters other than digits printed in an error line (a
#: number is never cut; :func:`lti.errors.count_text`): an echoed value beyond
#: it (a 100,000-character name) has its middle cut out; the project's own text (a list of
#: the outputs, however long) is words and is never cut.
MAX_WORD = 120
#: Longest error line printed, a last guard (a long value with blanks in it).
MAX_MESSAGE = 4000
#: A numpy scalar's repr in a message (``np.float64(1e+300)``) -> the plain number.
_NUMPY_REPR = r"\bnp\.(?:float|int|uint|bool|complex|str)\w*\(([^()]*)\)"


#: Per command, what the cores tell a too long event run to change
#: (:data:`lti.transient.SHORTEN`), in the command's options.
_EVENT_OPTIONS = "raise --event-speed (default: --speed) or shorten the event (--event)"
OPTION_WORDS = {"event": "raise --speed, shorten --duration or the event (--event)",
                "check": _EVENT_OPTIONS, "optimize": _EVENT_OPTIONS,
                "catalogue": _EVENT_OPTIONS}


def with_options(message: str, command: str | None) -> str:
    """``message`` with the cores' words for what to change put as ``command``'s options
    (:data:`OPTION_WORDS`)."""
    if command not in OPTION_WORDS:
        return message
    from lti.transient import SHORTEN  # lazy: only for an error

    return message.replace(SHORTEN, OPTION_WORDS[command])


def _cut(text: str, keep: int) -> str:
    """``text`` with its middle cut out beyond ``keep`` characters (and the count said),
    never inside a run of digits: a number is left out whole or kept whole."""
    if len(text) <= keep:
        return text
    half = keep // 2
    head, tail = half, len(text) - half
    while 0 < head < len(text) and text[head - 1].isdigit() and text[head].isdigit():
        head -= 1
    while 0 < tail < len(text) and text[tail - 1].isdigit() and text[tail].isdigit():
        tail += 1
    return f"{text[:head]} [... {tail - head} characters left out ...] {text[tail:]}"


def error_line(message: str) -> str:
    """The one line printed for ``message``: a single line, numpy reprs as plain numbers,
    an echoed run of more than :data:`MAX_WORD` non-blank characters other than digits cut
    in its middle (and the whole beyond :data:`MAX_MESSAGE`); a number is never cut in
    half (the cores write long counts as ``5.0e+302``, :func:`lti.errors.count_text`)."""
    import re  # lazy: only for an error

    message = " ".join(message.splitlines())
    message = re.sub(_NUMPY_REPR, r"\1", message)
    message = re.sub(rf"[^\s\d]{{{MAX_WORD + 1},}}", lambda m: _cut(m.group(), MAX_WORD),
                     message)
    return _cut(message, MAX_MESSAGE)


def _error(message: str) -> None:
    """Print one ``halfcar: error:`` line (:func:`error_line`)."""
    print(f"halfcar: error: {error_line(message)}", file=sys.stderr)


def _dispatch(args, debug: bool) -> int:
    from lti.app.policy import BudgetExceeded  # lazy: light, needed only on a refusal path
    from lti.errors import InputError, RunIncomplete  # lazy: as BudgetExceeded

    try:
        code = _run(args)
        sys.stdout.flush()  # a full or closed stdout fails here, inside the handlers
        return code
    except BudgetExceeded as e:
        _error(_budget_message(e))
        return 2
    except InputError as e:  # bad input, no stationary RMS ... (lti.errors)
        if debug:
            traceback.print_exception(e)
        _error(with_options(str(e), getattr(args, "command", None)))
        return 2
    except RuntimeWarning as e:
        print(f"halfcar: error: numerical failure ({e}): check the magnitudes of the "
              "element values", file=sys.stderr)
        return 2
    except MemoryError:
        print("halfcar: error: out of memory: make the request smaller", file=sys.stderr)
        return 2
    except KeyboardInterrupt as e:
        return interrupted(e)
    except BrokenPipeError:  # e.g. `halfcar sweep ... | head`: the reader has what it wanted
        _quiet_stdout()
        return 0
    except OSError as e:  # a full disk, an unwritable file or stream: the run failed
        if debug:
            traceback.print_exception(e)
        if e.filename is None and e.errno is not None:
            return _stdout_failed(e)
        _error(_os_message(e))
        _quiet_stdout()
        return 1
    except RunIncomplete as e:  # a run that could not finish (e.g. lost workers)
        _error(str(e))
        return 1
    except Exception as e:  # anything else is our bug: say so, never as "bad input"
        return _report_bug(e, debug)


def interrupted(e: KeyboardInterrupt) -> int:
    """Print the one line of an interrupt (with what the command kept, if it says) and
    return its status: 128 + the signal number (130 for Ctrl-C, 143 for SIGTERM)."""
    signum = int(getattr(e, "signum", signal.SIGINT))
    what = "terminated" if signum == signal.SIGTERM else "interrupted"
    text = str(e)
    if text.startswith("interrupted"):
        text = text[len("interrupted"):].lstrip()
    try:
        print(f"halfcar: {what}{' ' + text if text else ''}", file=sys.stderr)
    except (OSError, ValueError, AttributeError):  # stderr closed too: the status tells
        pass
    return 128 + signum


def _quiet_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush cannot fail again."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, AttributeError, ValueError):
        pass


def main(argv=None) -> int:
    """Run the ``halfcar`` command line; returns the exit status.

    0 success; 2 bad input (one ``halfcar: error:`` line naming the option, the rule and
    the value); 1 a run that failed for other reasons (a file or stream that cannot be
    written, lost workers) or an internal error (a bug: the line says so); 130 interrupted.
    """
    previous = _catch_sigterm()
    try:
        return _main(argv)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _catch_sigterm():
    """Make SIGTERM raise :class:`Terminated` (in the main thread only, and only where it
    would kill the process); the handler it replaces, or None."""
    import threading  # lazy: cheap, needed only here

    if threading.current_thread() is not threading.main_thread():
        return None
    previous = signal.getsignal(signal.SIGTERM)
    if previous is not signal.SIG_DFL:
        return None
    signal.signal(signal.SIGTERM, _on_sigterm)
    return previous


def _main(argv) -> int:
    if sys.stdout is None:  # started with stdout closed (`halfcar check >&-`)
        print("halfcar: error: standard output is closed: nothing could be printed",
              file=sys.stderr)
        return 1
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version (printed) or a usage error (status 2)
        code = e.code if isinstance(e.code, int) else 2
        return _flushed(code)
    except OSError as e:  # --help or --version could not be printed
        return _stdout_failed(e)
    debug = bool(args.debug or os.environ.get("HALFCAR_DEBUG"))
    if args.command is None:  # the usage and the command list, as asked for
        try:
            parser.print_help()
        except OSError as e:
            return _stdout_failed(e)
        return _flushed(0)
    return _dispatch(args, debug)


def _flushed(code: int) -> int:
    """``code``, once what was printed has reached stdout; 1 and one line if it cannot."""
    try:
        sys.stdout.flush()
    except OSError as e:
        return _stdout_failed(e)
    return code


def _stdout_failed(e: OSError) -> int:
    if isinstance(e, BrokenPipeError):  # `halfcar --help | head`: the reader has enough
        _quiet_stdout()
        return 0
    print(f"halfcar: error: cannot write to standard output: {e.strerror}", file=sys.stderr)
    _quiet_stdout()
    return 1
