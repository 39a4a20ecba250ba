"""``halfcar bode`` and ``halfcar psd``: frequency responses and output PSDs of one design or
several, overlaid (``--layout S0,S3b``, as ``event`` takes them).

Hz and dB only here, at the plotting edge; the data come from :mod:`lti.spectrum` and the
weighting filters of :mod:`lti.weighting` (rad/s inside).
"""

from __future__ import annotations

import io

import numpy as np

from lti import outputs
from lti.errors import InputError
from lti.model import OUTPUTS
from lti.norm import rms
from lti.spectrum import frequency_response, output_psd, to_one_sided_hz
from lti.weighting import weighting_response

from ..reports.plotting import design_label, plt, psd_unit, unit_label
from .common import (
    checked_output,
    road_of,
    vehicle_lines,
    vehicle_of,
    write_atomic,
)

__all__ = ["cmd_bode", "cmd_psd", "F_RANGE_HZ"]

#: Frequency range of the plots, Hz: (lowest, highest, points per decade).
F_RANGE_HZ = (0.1, 50.0, 200)


def _grid():
    lo, hi, per = F_RANGE_HZ
    return np.logspace(np.log10(lo), np.log10(hi), int(per * np.log10(hi / lo)) + 1)


def _outputs(text: str):
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in OUTPUTS]
    if bad or not names:
        raise InputError(f"--outputs: unknown output {bad[0] if bad else text!r}; outputs are "
                         f"{', '.join(OUTPUTS)}")
    return names


def _save(fig, path) -> None:
    write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=100))
    plt.close(fig)


def _designs(args):
    """``(label, front, rear)`` of every ``--layout`` item, as ``event`` reads them
    (:func:`.cmd_event.designs_of`: presets, or one expression with ``--front/--rear``)."""
    from .cmd_event import designs_of  # lazy: the one reader of a list of layouts

    return designs_of(args)


def _title(command: str, designs) -> str:
    """The first line of a figure's title: the one design with its values, or the list."""
    if len(designs) == 1:
        label, front, rear = designs[0]
        net = front.network.expression
        name = net if label == net else f"{label} ({net})"
        return f"halfcar {command}: {name}; {design_label(front, rear)}"
    return (f"halfcar {command}: {', '.join(d[0] for d in designs)} (the presets' Table 3 "
            "values: halfcar presets)")


def _legend(label: str, front) -> str:
    net = front.network.expression
    return net if label == net else f"{label}: {net}"


def cmd_bode(args) -> int:
    out = checked_output(args.out, (".png",))
    vehicle = vehicle_of(args)
    designs = _designs(args)
    names = _outputs(args.outputs)
    f = _grid()
    fig, axes = plt.subplots(2, len(names), figsize=(4.2 * len(names), 6), squeeze=False,
                             sharex=True)
    for d, (label, front, rear) in enumerate(designs):
        H = frequency_response(vehicle, front, rear, 2 * np.pi * f)
        colour = f"C{d % 10}"
        for k, name in enumerate(names):
            i = OUTPUTS.index(name)
            for j, (wheel, ls) in enumerate((("front", "-"), ("rear", "--"))):
                h = H[:, i, j]
                axes[0, k].semilogx(f, 20 * np.log10(np.abs(h)), ls, color=colour,
                                    label=f"{_legend(label, front)}, {wheel} road input")
                axes[1, k].semilogx(f, np.degrees(np.unwrap(np.angle(h))), ls, color=colour)
    for k, name in enumerate(names):
        axes[0, k].set_title(f"road -> {name}", fontsize=9)
        axes[0, k].set_ylabel(f"|H| (dB re 1 {unit_label(outputs.unit(name))}/m)")
        axes[1, k].set_ylabel("phase (deg)")
        axes[1, k].set_xlabel("frequency (Hz)")
        for ax in axes[:, k]:
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{_title('bode', designs)}\n"
                 f"{vehicle_lines(args)[0]}\neach wheel's road input alone "
                 "(no road spectrum, no speed)", fontsize=9)
    fig.tight_layout()
    _save(fig, out)
    print(f"wrote {out}")
    return 0


def _psd_columns(vehicle, front, rear, road, args, f) -> dict:
    """``{output: one-sided PSD per Hz}`` of one design: the six raw outputs and the
    weighted ones (``|W|^2 S`` of the raw acceleration each weights)."""
    rms(vehicle, front, rear, road, args.speed)  # refuses designs with no stationary PSD
    S = to_one_sided_hz(output_psd(vehicle, front, rear, road, args.speed, 2 * np.pi * f,
                                   independent=args.independent))
    cols = {n: S[:, i] for i, n in enumerate(OUTPUTS)}
    for w in outputs.WEIGHTED:
        o = outputs.REGISTRY[w]
        cols[w] = cols[o.source] * np.abs(weighting_response(o.weighting, f)) ** 2
    return cols


def _psd_csv(out, f, results, road, args) -> None:
    """One row per frequency (and design, with a leading ``layout`` column when there are
    several), SI units per Hz."""
    several = len(results) > 1
    names = list(results[0][2])
    designs = ", ".join(_legend(label, front) for label, front, _ in results)
    buf = io.StringIO()
    buf.write(f"# halfcar psd: {designs}, road {road.name}, {args.speed:g} m/s; one-sided "
              "PSD per Hz\n")
    lead, units = ("layout,", "-,") if several else ("", "")
    buf.write(f"{lead}frequency," + ",".join(names) + "\n")
    buf.write(f"{units}Hz," + ",".join(psd_unit(outputs.unit(n)) for n in names) + "\n")
    for label, _, cols in results:
        first = f"{label}," if several else ""
        for k in range(f.size):
            buf.write(f"{first}{f[k]:.8g}," + ",".join(f"{cols[n][k]:.8g}" for n in names)
                      + "\n")
    write_atomic(out, lambda fh: fh.write(buf.getvalue().encode()))


def cmd_psd(args) -> int:
    out = checked_output(args.out, (".png", ".csv"))
    vehicle, road = vehicle_of(args), road_of(args)
    designs = _designs(args)
    f = _grid()
    results = [(label, front, _psd_columns(vehicle, front, rear, road, args, f))
               for label, front, rear in designs]
    if out.suffix.lower() == ".csv":
        _psd_csv(out, f, results, road, args)
        print(f"wrote {out}")
        return 0
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    for d, (label, front, cols) in enumerate(results):
        colour = f"C{d % 10}"
        for ax, name in zip(axes.ravel(), OUTPUTS):
            ax.loglog(f, cols[name], "-", color=colour, label=_legend(label, front)
                      if len(designs) > 1 else "unweighted")
            wname = outputs.weighted_of(name)
            if wname:
                ax.loglog(f, cols[wname], "--", color=colour,
                          label=f"{label} {wname}" if len(designs) > 1 else wname)
    for ax, name in zip(axes.ravel(), OUTPUTS):
        if outputs.weighted_of(name):
            ax.legend(fontsize=7)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel(f"PSD ({unit_label(psd_unit(outputs.unit(name)))})")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("frequency (Hz)")
    fig.suptitle(f"{_title('psd', designs)}\nroad grade "
                 f"{road.name} at {args.speed:g} m/s "
                 f"({'independent inputs' if args.independent else 'wheelbase delay'}); "
                 f"{vehicle_lines(args)[0]}", fontsize=9)
    fig.tight_layout()
    _save(fig, out)
    print(f"wrote {out}")
    return 0
