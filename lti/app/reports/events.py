"""``make events``: bumps and potholes, ideal and fluid inerters -> ``reports/events.md``.

S0-S3b with their Table 3 values and the best feasible catalogue network (read from
``reports/catalogue_ranking.csv`` when present) meet a cosine speed bump (80 mm high,
0.5 m long) at 5, 10 and 20 m/s, a cosine pothole (50 mm deep, 0.6 m long) at 15 m/s and a
road joint (a cosine bump 20 mm high, 0.3 m long) at 15 m/s.  The computation of
``halfcar event ... --fluid geometry``: ideal inerters by the exact transient of
:mod:`lti.transient` (:func:`lti.transient.event_runs`, peaks of the continuous response),
every design also by the nonlinear simulator of :mod:`nonlinear.events` with a one-sided
tyre contact (fluid inerters from each inerter's b, eqs 14, 21, f0 = 30 N; a design without
an inerter by the contact alone), all over the event's measurement period
(:func:`lti.transient.measurement_period`).  Metrics by :mod:`lti.event_metrics`.  Every
number is computed here.
"""

from __future__ import annotations

import csv
import math
from collections import namedtuple
from collections.abc import Iterator
from pathlib import Path

from lti.events import Bump, Pothole, RoadEvent
from lti.network import Strut
from lti.scenario import EventCase, Scenario
from lti.suspension import Suspension
from nonlinear.events import event_fluid

from .markdown import Prose, code, pct
from .output import maker_args, save_figure, write_report

__all__ = ["CASES", "compute", "build", "main", "describe_event", "best_row", "feasible_rows"]

#: (label, event, speed m/s).
CASES = (("bump 80 mm at 5 m/s", Bump(0.08, 0.5), 5.0),
         ("bump 80 mm at 10 m/s", Bump(0.08, 0.5), 10.0),
         ("bump 80 mm at 20 m/s", Bump(0.08, 0.5), 20.0),
         ("pothole 50 mm at 15 m/s", Pothole(0.05, 0.6), 15.0),
         ("joint 20 mm at 15 m/s", Bump(0.02, 0.3), 15.0))
LAYOUT_NAMES = ("S0", "S1", "S2", "S3", "S3b")

prose = Prose("events")

#: The metrics of one design on one event with one model (front, rear pairs as tuples).
Row = namedtuple("Row", "case design model body_peak vdv mtvv compression wheel_min lift_off "
                        "air_time settling window")


def _finite(text) -> bool:
    try:
        return math.isfinite(float(text))
    except (TypeError, ValueError):
        return False


def _values(text: str) -> dict:
    """``{"k1": 1e4, "c1": 971.6}`` of a ranking cell ``k1=1e+04, c1=971.6``."""
    return {k.strip(): float(v) for k, v in (p.split("=") for p in text.split(", "))}


def feasible_rows(ranking: Path) -> Iterator[dict]:
    """The feasible rows (a finite J) of a catalogue ranking CSV, best first (none without
    the file)."""
    if not ranking.exists():
        return
    with open(ranking) as fh:
        yield from (r for r in csv.DictReader(fh) if "network" in r
                    and not r.get("rank", "").startswith("#") and _finite(r.get("J")))


def best_row(ranking: Path) -> dict | None:
    """The best feasible row (a finite J) of a catalogue ranking CSV, or None (no file)."""
    return next(feasible_rows(ranking), None)


def _best_network(ranking: Path) -> tuple[str, Suspension] | None:
    """The best feasible catalogue network with its values (from the ranking CSV)."""
    r = best_row(ranking)
    if r is None:
        return None
    net = r["network"]
    return f"best: {net}", Suspension.of(*(Strut(net, _values(r[ax]))
                                           for ax in ("front", "rear")))


def _row(case: str, row, window: float, static) -> Row:
    m, ax = row.metrics, ("front", "rear")
    air = row.extra.get("air_time", dict.fromkeys(ax, 0.0))
    return Row(case, row.label, row.model, m["body_acc"]["peak"], m["body_acc_wk"]["vdv"],
               m["body_acc_wk"]["mtvv"], tuple(m[f"travel_{a}"]["compression"] for a in ax),
               tuple(w + m[f"tire_load_{a}"]["min"] for w, a in zip(static, ax)),
               tuple(m[f"lift_off_{a}"] for a in ax), tuple(air[a] for a in ax),
               m["settling_time"], window)


def describe_event(event: RoadEvent) -> str:
    """``"a cosine bump 80 mm high, 0.5 m long"``: the event's shape and size in words."""
    if isinstance(event, Pothole):
        return f"a cosine pothole {event.depth * 1e3:g} mm deep, {event.length:g} m long"
    if isinstance(event, Bump):
        return f"a cosine bump {event.height * 1e3:g} mm high, {event.length:g} m long"
    return repr(event)


def compute(ranking: Path = Path("reports/catalogue_ranking.csv")) -> list[Row]:
    """Every design on every event: linear (ideal), and simulated (fluid, or contact for a
    design without an inerter), over the event's measurement period: ``halfcar event
    --fluid geometry`` (:func:`nonlinear.events.event_fluid`)."""
    designs = {n: Suspension(n) for n in LAYOUT_NAMES}
    best = _best_network(ranking)
    if best is not None:
        designs[best[0]] = best[1]
    rows = []
    for label, event, speed in CASES:
        res = event_fluid(designs, Scenario(events=[EventCase(event, speed)]), "geometry")
        static = res.scenario.vehicle.wheel_loads
        rows += [_row(label, r, res.measurement_period, static) for r in res.rows]
    return rows


def _fmt(x: float, scale: float = 1.0, digits: str = ".3g") -> str:
    return f"{x * scale:{digits}}" if math.isfinite(x) else "-"


def _newtons(x: float) -> str:
    """A wheel load in whole newtons; a landed-and-flying 0 (round-off) prints as 0."""
    return "-" if not math.isfinite(x) else f"{round(x) + 0:d}"


def build(out: Path, rows: list[Row]) -> None:
    """Write ``events.md`` and ``events.png``."""
    out.mkdir(parents=True, exist_ok=True)
    lines = prose.lines("intro", events=_events_text())
    for label, event, speed in CASES:
        here = [r for r in rows if r.case == label]
        text = describe_event(event)
        body = [[code(r.design) if r.design.startswith("best") else r.design, r.model,
                 _fmt(r.body_peak), _fmt(r.vdv), _fmt(r.mtvv),
                 "/".join(_fmt(c, 1e3, ".3g") for c in r.compression),
                 "/".join(_newtons(w) for w in r.wheel_min),
                 "/".join("yes" if v else "no" for v in r.lift_off),
                 "/".join(f"{t * 1e3:.0f}" for t in r.air_time) if r.model != "ideal" else "-",
                 _fmt(r.settling)] for r in here]
        lines += prose.table("case", body, label=label, shape=f"{text[0].upper()}{text[1:]}",
                             speed=speed, window=here[0].window, spec=event.spec) + [""]
    lines += _findings(rows) + prose.lines("figure")
    write_report(out / "events.md", "\n".join(lines) + "\n")
    _figure(out, rows)


def _events_text() -> str:
    """``the bump: a cosine bump 80 mm high, 0.5 m long (at 5, 10 and 20 m/s); ...``."""
    seen: dict = {}
    for label, event, speed in CASES:
        seen.setdefault(event, (label.split()[0], []))[1].append(f"{speed:g}")
    return "; ".join(f"the {name}: {describe_event(event)} (at "
                     + (", ".join(v[:-1]) + " and " + v[-1] if len(v) > 1 else v[0]) + " m/s)"
                     for event, (name, v) in seen.items())


def _findings(rows: list[Row]) -> list[str]:
    """What the inerter changes, computed from the rows."""
    out = prose.lines("findings")
    for label, *_ in CASES:
        here = {(r.design, r.model): r for r in rows if r.case == label}
        s0 = here[("S0", "ideal")]
        best_ideal = min((r for r in here.values() if r.model == "ideal"), key=lambda r: r.vdv)
        parts = [prose.text("finding", label=label, vdv=s0.vdv, best=best_ideal.design,
                            best_vdv=best_ideal.vdv, gain=pct(best_ideal.vdv, s0.vdv))]
        for name in ("S1", "S3b"):
            i, f = here.get((name, "ideal")), here.get((name, "fluid"))
            if i is None or f is None:
                continue
            change = pct(f.vdv, i.vdv)
            verdict = ("changes little" if abs(change) < 0.5
                       else "helps" if change < 0 else "hurts")
            cause = "the fluid device"
            if any(f.lift_off) or any(i.lift_off):
                cause += " and the wheels' flight together"
                verdict = {"helps": "help", "hurts": "hurt"}.get(verdict, "change little")
            parts.append(prose.text("finding_fluid", name=name, fluid=f.vdv, ideal=i.vdv,
                                    change=change, cause=cause, verdict=verdict,
                                    fluid_peak=f.body_peak, ideal_peak=i.body_peak))
        out.append("* " + "; ".join(parts) + ".")
    return out + [""]


def _figure(out: Path, rows: list[Row]) -> None:
    from .plotting import finish, plt  # lazy: matplotlib only for the figure

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    labels = [c[0] for c in CASES]
    designs = list(dict.fromkeys(r.design for r in rows))
    width = 0.8 / (2 * len(designs))
    for k, design in enumerate(designs):
        for j, sim in enumerate((False, True)):
            vals = [next((r for r in rows if r.case == c and r.design == design
                          and (r.model != "ideal") == sim), None) for c in labels]
            if all(v is None for v in vals):
                continue
            model = next(v.model for v in vals if v is not None)
            x = [i + (2 * k + j) * width for i in range(len(labels))]
            for ax, attr in zip(axes, ("vdv", "body_peak")):
                ax.bar(x, [getattr(v, attr) if v else 0 for v in vals], width,
                       color=f"C{k % 10}", edgecolor="k" if sim else None, lw=0.3,
                       label=f"{design[:24]} ({model})", hatch="//" if sim else "")
    for ax, title, unit in zip(axes, ("VDV of the Wk-weighted body acceleration",
                                      "peak body acceleration"), ("m/s^1.75", "m/s²")):
        ax.set_xticks([i + 0.4 for i in range(len(labels))],
                      [lab.replace(" at ", "\nat ") for lab in labels], fontsize=7)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=6, ncol=2)
    fig.suptitle("Road events: Table 2 car, Table 3 designs, over each event's measurement "
                 "period; hatched: the nonlinear simulation (fluid inerters, or the contact "
                 "alone)", fontsize=10)
    finish(fig, save_figure, out / "events.png", dpi=100)


def main(argv=None) -> None:
    # one BLAS thread: the same bytes on every run
    args, out = maker_args(__doc__, argv, out_help="folder of the report")
    build(out, compute(out / "catalogue_ranking.csv"))
    print(f"wrote {args.out}/events.md and events.png")


if __name__ == "__main__":
    main()
