"""``halfcar catalogue``: tune and rank every small spring-damper-inerter network.

:func:`add_parser` defines the options (the parser calls it at start-up, so this module's
top-level imports stay light: the enumeration, the search and dask load inside
:func:`cmd_catalogue`).

No finished row is lost
-----------------------
* ``--resume FILE.jsonl`` appends every finished row to a checkpoint as it finishes
  (:mod:`lti.checkpoint`: fsynced, never rewritten, a torn last line cut off, one run at a
  time per file); running the same command again resumes it.
* Without ``--resume``, a run that cannot finish (failed or stalled units, Ctrl-C,
  SIGTERM, an ``--out`` file that cannot be written) writes its finished rows to a new
  file ``halfcar-catalogue-<date>-<time>-<pid>.partial.jsonl`` in the current folder, or
  in the temporary folder when that fails, and its one error line says where: rerun with
  ``--resume`` that file.  A checkpoint that cannot be written (a full disk) stops the run
  and keeps all of its rows the same way.  No run ever replaces another run's file.
* ``--stall-timeout`` is the watchdog of a stopped or unreachable worker
  (:func:`lti.search.search`'s ``stall``): the error line names the networks still out.
* The ranking is printed before ``--out`` is written, so a failing ``--out`` (a full
  disk) loses neither.

Limits (each refused with one ``halfcar: error:`` line and status 2, unless ``--force``
where it says so): a structure count (before pruning) beyond
:data:`lti.catalogue.ESTIMATE_LIMIT`, or a PSO time estimate (measured on the spot) beyond
:data:`lti.budget.MAX_SECONDS`, unless ``--force``; a structure count beyond
:data:`lti.catalogue.MAX_STRUCTURES`, even with ``--force``; an ``--out`` or ``--resume``
that cannot be used, or a ``--resume`` file that is not a checkpoint (its first line),
before any work; ``--workers`` outside
1..:data:`lti.budget.MAX_WORKERS` (local processes; a cluster is reached with
``--scheduler``); unknown ``--objective`` names.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
import time
from pathlib import Path

from lti.errors import InputError, RunIncomplete
from lti.fitness import OBJECTIVES, TRAVEL_MODES
from lti.presets import LAYOUTS
from lti.problem import DesignProblem

from ..reports.ranking import PAPER_LAYOUTS, check_command, ranking_lines
from .cluster import Executors, add_search_args
from .common import (
    CHECK_OPTIONS,
    COUNT,
    POSITIVE,
    SEED,
    Once,
    add_constraint_args,
    add_event_args,
    add_profile_args,
    add_road_args,
    add_vehicle_args,
    cases_of,
    checked_output,
    emit_json,
    events_of,
    inputs_of,
    replay,
    vehicle_lines,
    write_atomic,
)
from .parsing import constraints_of, parse_objective

__all__ = ["add_parser", "cmd_catalogue", "partial_name", "keep_rows", "Clock",
           "duration_text"]

#: Where a search without --resume that cannot finish leaves its finished rows (in the
#: current folder, else the temporary one), e.g. halfcar-catalogue-20250101-120000-4242.
PARTIAL = "halfcar-catalogue-{stamp}-{pid}{n}.partial.jsonl"

HELP = "tune every small spring-damper-inerter network by PSO and rank them by J"


def add_parser(sub) -> None:
    """Add the ``catalogue`` subparser to ``sub`` (the parser's subparsers)."""
    c = sub.add_parser("catalogue", help=HELP)
    add_vehicle_args(c, loads=True)
    add_road_args(c)
    add_profile_args(c)
    c.add_argument("--objective", default="eq24", action=Once,
                   help=f"{' or '.join(OBJECTIVES)}, or weights on any outputs, e.g. "
                        "body_acc_wk=1,tire_load_front=0.2 (J is normalised so S0 = 1)")
    c.add_argument("--travel", default="off", choices=TRAVEL_MODES, action=Once,
                   help="travel condition: penalty adds 10 x the relative travel excess "
                        "over S0")
    c.add_argument("--point", type=float, default=None, action=Once,
                   help="body point for point_acc_wk, m ahead of the CG")
    c.add_argument("--springs", type=SEED, default=2, action=Once,
                   help="most springs per network")
    c.add_argument("--dampers", type=SEED, default=2, action=Once,
                   help="most dampers per network")
    c.add_argument("--inerters", type=SEED, default=2, action=Once,
                   help="most inerters per network")
    c.add_argument("--max-elements", type=COUNT, default=5, action=Once,
                   help="most elements per network in all")
    c.add_argument("--restarts", type=COUNT, default=3, action=Once,
                   help="PSO runs per network; more (up to twice as many) while no two agree "
                        "within 0.1 %%")
    add_constraint_args(c)
    add_event_args(c)
    add_search_args(c)
    c.add_argument("--out", default=None, action=Once, metavar="FILE.md",
                   help="write the counts and the whole ranking as markdown")
    c.add_argument("--resume", default=None, action=Once, metavar="FILE.jsonl",
                   help="checkpoint: finished rows are appended as they finish; an existing "
                        "file of the same inputs is resumed")
    c.add_argument("--top", type=COUNT, default=20, action=Once,
                   help="rows printed (text output)")
    c.add_argument("--stall-timeout", type=POSITIVE, default=None, action=Once,
                   metavar="SECONDS",
                   help="give up on the networks still out when none has finished for this "
                        "long, e.g. a stopped cluster worker; the finished rows are kept "
                        "(default: 20 x the estimated time of one network, at least 120 s)")
    c.epilog = ("A run that cannot finish keeps its finished rows: in the --resume file, or "
                "without one in a new halfcar-catalogue-*.partial.jsonl (in the current "
                "folder, else the temporary one); the error line says where and how to "
                "resume.")


def _objective_kwargs(args, cases: dict):
    weights = parse_objective(args.objective, args.point)
    return dict(**cases, weights=weights, travel=args.travel, independent=args.independent,
                point=args.point, constraints=constraints_of(args, args.point),
                events=events_of(args))


def _limits_text(args) -> str:
    return (f"--springs {args.springs} --dampers {args.dampers} --inerters {args.inerters} "
            f"--max-elements {args.max_elements}")


def _stderr(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def _static_keys(row) -> dict:
    """``static_stiffness`` (N/m), ``sag`` (m) and ``ride_frequency`` (Hz) per axle."""
    st = row.static
    if not st:
        return {"static_stiffness": None, "sag": None, "ride_frequency": None}
    return {"static_stiffness": st["static_stiffness"], "sag": st["sag"],
            "ride_frequency": {ax: w / (2 * math.pi) for ax, w in st["ride_omega"].items()}}


def duration_text(seconds: float) -> str:
    """``"4.2 s"``, ``"42 s"``, ``"3 min 05 s"`` or ``"1 h 02 min"``: a wall time as a
    person reads it."""
    if seconds < 9.95:
        return f"{max(seconds, 0.0):.1f} s"
    s = round(seconds)
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


class Clock:
    """Elapsed time and the time left of a search, for its progress lines.

    The rate is this run's own: rows resumed from a checkpoint (done before the first
    row of this run) neither count as work done in the elapsed time nor shorten the rest.
    """

    def __init__(self, now=time.monotonic):
        self.now, self.t0, self.first = now, None, None

    def start(self) -> None:
        """The search starts now (after the estimate)."""
        self.t0 = self.now()

    def lap(self, done: int, total: int) -> str:
        """``"elapsed 12 s, ETA 40 s"`` (the time left at this run's rate) after row ``done``
        of ``total``; the elapsed time alone after the last."""
        if self.t0 is None:
            self.start()
        if self.first is None:
            self.first = done - 1  # the rows finished before this run's first
        elapsed = self.now() - self.t0
        rows = done - self.first
        text = f"elapsed {duration_text(elapsed)}"
        if done >= total:
            return text
        left = elapsed / rows * (total - done)
        return f"{text}, ETA {duration_text(left)}"


def _networks(args):
    # lazy: the enumeration loads only when the command runs
    from lti.catalogue import MAX_STRUCTURES, TooManyStructures, enumerate_networks

    try:
        cat = enumerate_networks(args.springs, args.dampers, args.inerters,
                                 args.max_elements, force=args.force)
    except TooManyStructures as e:  # in the command line's words
        raise InputError(f"{_limits_text(args)} would generate {e.count} structures "
                         f"({e.basis}); at most MAX_STRUCTURES = {MAX_STRUCTURES}, even with "
                         "--force: lower a count") from None
    return cat, cat.counts["generated"]


def partial_name(n: int = 0) -> str:
    """A new partial-rows file name (:data:`PARTIAL`): the date, time and process id."""
    return PARTIAL.format(stamp=time.strftime("%Y%m%d-%H%M%S"), pid=os.getpid(),
                          n=f"-{n}" if n else "")


def keep_rows(result, write_checkpoint) -> tuple[str | None, str]:
    """Write ``result``'s rows to a new partial file; (its path, or None with the reason).

    The current folder is tried first, then the temporary folder; an existing file is
    never replaced (another run's rows), a new name is taken instead.
    """
    why = ""
    for folder in ("", tempfile.gettempdir()):
        for n in range(100):
            path = str(Path(folder) / partial_name(n)) if folder else partial_name(n)
            try:
                write_checkpoint(path, result, replace=False)
                return path, ""
            except FileExistsError:
                continue
            except OSError as e:
                why = f"{e.strerror or e}"
                break
    return None, why


def _kept(result, write_checkpoint) -> str:
    """``; they are in 'X': run again with --resume X`` (or why they could not be kept)."""
    if not result.rows:
        return ""
    path, why = keep_rows(result, write_checkpoint)
    if path is None:
        return f"; the {len(result.rows)} finished rows could not be kept ({why})"
    return f"; the {len(result.rows)} finished rows are in {path!r}: run again with " \
           f"--resume {path}"


def _search(args, cat, kw, opts, ex, progress, announce):
    """The search, its failures turned into one line that says where the rows are."""
    from lti.search import (  # lazy: as cmd_catalogue
        SearchIncomplete,
        SearchInterrupted,
        search,
        write_checkpoint,
    )
    from lti.swarm import run_plan  # lazy: as above

    first, most = run_plan(args.restarts)  # more runs while no two agree: optimize's rule too
    try:
        return search(cat, objective_kwargs=kw, options=opts, seed=args.seed,
                      restarts=first, max_restarts=most,
                      executor=ex.executor, workers=ex.workers, checkpoint=args.resume,
                      force=args.force, progress=progress, on_estimate=announce,
                      stall=args.stall_timeout)
    except SearchIncomplete as e:
        if args.resume is not None and e.checkpoint_error is None:
            raise  # the rows are in the checkpoint, and the message says so
        raise RunIncomplete(f"{e}{_kept(e.result, write_checkpoint)}") from None
    except SearchInterrupted as e:
        where = str(e) if args.resume is not None else \
            f"{e}{_kept(e.result, write_checkpoint)}"
        raise type(e.interrupt)(where) from None


def cmd_catalogue(args) -> int:
    # lazy: the search and PSO load only when this command runs
    from lti.search import check_checkpoint, write_checkpoint
    from lti.swarm import PSOOptions  # lazy: as lti.search

    cases = cases_of(args)
    kw = _objective_kwargs(args, cases)
    problem = DesignProblem("k | c", **kw)  # the inputs, checked once and described
    vehicle, road = problem.loads[0].vehicle, problem.conditions[0].road
    out = checked_output(args.out, (".md",), "--out")
    if args.resume is not None:
        checked_output(args.resume, (".jsonl",), "--resume", regular=True)
        check_checkpoint(args.resume)  # its first line: junk is refused before any work
    cat, structures = _networks(args)
    if not len(cat):
        raise InputError(f"{_limits_text(args)}: no network survives the pruning (it needs "
                         "a spring and a damper)")
    kinds = args.springs + args.dampers + args.inerters
    if args.max_elements > kinds:
        _stderr(f"catalogue: note: --max-elements {args.max_elements} is more than --springs + "
                f"--dampers + --inerters = {kinds}, so networks stop at {kinds} elements")
    opts = PSOOptions(particles=args.particles, iterations=args.iterations)

    clock = Clock()

    def announce(est):
        _stderr(f"catalogue: {structures} structures, {len(cat)} networks after pruning; "
                f"{est.what} to tune: {est.describe()}; limit {est.limit:g} s")
        clock.start()

    def progress(done, total, row):
        if not args.json:
            _stderr(f"  [{done}/{total}] J = {row.J:.4f}  {row.network}  "
                    f"({clock.lap(done, total)})")

    with Executors(args) as ex:
        workers = ex.workers
        res = _search(args, cat, kw, opts, ex, progress, announce)
    if args.json:
        _print_json(args, cat, kw, vehicle, road, res, problem)
    else:
        _print_text(args, cat, problem, res, workers)
    if out is not None:
        text = "\n".join(ranking_lines(res, cat, title="halfcar catalogue")) + "\n"
        try:
            write_atomic(out, lambda fh: fh.write(text.encode()))
        except OSError as e:
            kept = f"; the rows are in {args.resume!r}" if args.resume is not None else \
                _kept(res, write_checkpoint)
            raise OSError(e.errno, f"{e.strerror}; the ranking is printed above{kept}",
                          e.filename) from None
    return 0


def _print_json(args, cat, kw, vehicle, road, res, problem) -> None:
    profile = len(problem.cases) > 1 or bool(problem.events)
    inputs = inputs_of(args, "catalogue", vehicle, None, None if profile else road,
                       **({"problem": problem.describe()} if profile else {}),
                       weights=kw["weights"],
                       travel=args.travel, point=args.point, springs=args.springs,
                       dampers=args.dampers, inerters=args.inerters,
                       max_elements=args.max_elements, particles=args.particles,
                       iterations=args.iterations, restarts=args.restarts, seed=args.seed,
                       counts=dict(cat.counts))
    emit_json({"inputs": inputs, "networks": len(cat),
               "rows": [{"network": r.network, "J": r.J, "front": r.front,
                         "rear": r.rear, "rms": r.rms, "restarts": list(r.restarts),
                         "confirmed": r.confirmed, "at_bounds": list(r.at_bounds),
                         "seed": r.seed, **_static_keys(r),
                         "active_constraints": list(r.active),
                         "infeasible": r.infeasible or None} for r in res.rows]})


def _where(problem) -> str:
    """Where the designs are judged, in a few words."""
    c = problem.conditions
    text = (f"road {c[0].road.name or c[0].road.gq0} at {c[0].speed:g} m/s" if len(c) == 1
            else f"{len(c)} conditions")
    if len(problem.loads) > 1:
        text += f" x {len(problem.loads)} loads ({problem.aggregate} of J)"
    if problem.events:
        text += f", {len(problem.events)} road event(s)"
    return text


def _print_text(args, cat, problem, res, workers) -> None:
    print(f"catalogue: {len(cat)} networks ({_limits_text(args)}), {_where(problem)}, "
          f"{res.seconds:.1f} s on {workers} worker(s)"
          + (f", {res.resumed} resumed" if res.resumed else ""))
    print("\n".join(vehicle_lines(args, problem.loads)))
    print("pruning: " + ", ".join(f"{k} {v}" for k, v in cat.counts.items()))
    print(f"{'rank':>4}  {'J':>8}  {'spread':>8}  network")
    for i, r in enumerate(res.rows[: args.top], start=1):
        print(f"{i:>4}  {r.J:>8.4f}  {r.spread:>8.1e}  {r.network}"
              + ("" if r.confirmed else "  (restarts disagree)"))
    where = []
    for name in PAPER_LAYOUTS:
        rank = res.rank(LAYOUTS[name].network)
        if rank is not None:
            where.append(f"{name} #{rank} (J = {res.rows[rank - 1].J:.4f})")
    if where:
        print("paper's layouts: " + ", ".join(where))
    best = res.rows[0]
    print(f"re-check the best (J = {best.J:.4f}): "
          + check_command(best, replay(args, CHECK_OPTIONS)))
    sys.stdout.flush()  # the ranking is out before --out is written
