"""``halfcar bode`` and ``halfcar psd``: frequency responses and output PSDs of one design or
several, overlaid (``--layout S0,S3b``, as ``event`` takes them).

Hz and dB only here, at the plotting edge; the data come from :mod:`lti.spectrum` (rad/s
inside; :func:`lti.spectrum.output_psd_hz` gives the PSDs per Hz, the weighted ones too).
"""

from __future__ import annotations

import io

import numpy as np

from lti import outputs
from lti.errors import InputError
from lti.rendering import input_words
from lti.spectrum import frequency_response, output_psd_hz

from ..reports.plotting import design_label, plt, psd_unit, unit_label
from . import common

__all__ = ["cmd_bode", "cmd_psd", "F_RANGE_HZ"]

#: Frequency range of the plots, Hz: (lowest, highest, points per decade).
F_RANGE_HZ = (0.1, 50.0, 200)


def _grid_hz() -> np.ndarray:
    lo, hi, per = F_RANGE_HZ
    return np.logspace(np.log10(lo), np.log10(hi), int(per * np.log10(hi / lo)) + 1)


def _save(fig, path) -> None:
    common.write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=100))
    plt.close(fig)


def _legend(label: str, s) -> str:
    net = s.network.expression
    return net if label == net else f"{label}: {net}"


def _title(command: str, designs, car: str = "half") -> str:
    """The first line of a figure's title: the one design with its values, or the list."""
    if len(designs) > 1:
        return (f"halfcar {command}: {', '.join(d[0] for d in designs)} (the presets' Table 3 "
                "values: halfcar presets)")
    label, s = designs[0]
    net = s.network.expression
    return (f"halfcar {command}: {net if label == net else f'{label} ({net})'}; "
            f"{design_label(s, car)}")


def cmd_bode(args) -> int:
    common.not_full(args, "bode")
    out = common.checked_output(args.out, (".png",))
    vehicle, designs = common.vehicle_of(args), common.labelled_designs(args)
    rows = outputs.raw_columns(vehicle.seat is not None, vehicle.kind)  # a seat: seat_acc
    names = common.split_list(args.outputs, "--outputs") if "outputs" in args._seen else rows[:2]
    bad = [n for n in names if n not in rows]
    if bad or not names:
        raise InputError(f"--outputs: unknown output {bad[0] if bad else args.outputs!r}; "
                         f"outputs are {', '.join(rows)}")
    f = _grid_hz()
    fig, axes = plt.subplots(2, len(names), figsize=(4.2 * len(names), 6), squeeze=False,
                             sharex=True)
    for d, (label, s) in enumerate(designs):
        H = frequency_response(vehicle, s, 2 * np.pi * f)
        for k, name in enumerate(names):
            for j, (wheel, ls) in enumerate(zip(vehicle.inputs, ("-", "--"))):
                h = H[:, rows.index(name), j]
                axes[0, k].semilogx(f, 20 * np.log10(np.abs(h)), ls, color=f"C{d % 10}",
                                    label=f"{_legend(label, s)}, "
                                          f"{' '.join(wheel.split('_')[::-1])} input")
                axes[1, k].semilogx(f, np.degrees(np.unwrap(np.angle(h))), ls,
                                    color=f"C{d % 10}")
    for k, name in enumerate(names):
        axes[0, k].set_title(f"road -> {name}", fontsize=9)
        axes[0, k].set_ylabel(f"|H| (dB re 1 {unit_label(outputs.unit(name))}/m)")
        axes[1, k].set_ylabel("phase (deg)")
        axes[1, k].set_xlabel("frequency (Hz)")
        for ax in axes[:, k]:
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{_title('bode', designs, vehicle.kind)}\n{common.vehicle_lines(args)[0]}"
                 "\neach wheel's road input alone (no road spectrum, no speed)", fontsize=9)
    fig.tight_layout()
    _save(fig, out)
    print(f"wrote {out}")
    return 0


def _psd_csv(out, f, results, road, args) -> None:
    """One row per frequency (and design, with a leading ``layout`` column when there are
    several), SI units per Hz."""
    lead = len(results) > 1
    names = list(results[0][2])
    buf = io.StringIO()
    buf.write(f"# halfcar psd: {', '.join(_legend(lb, s) for lb, s, _ in results)}, road "
              f"{road.name}, {args.speed:g} m/s; one-sided PSD per Hz\n")
    buf.write(f"{'layout,' * lead}frequency," + ",".join(names) + "\n")
    buf.write(f"{'-,' * lead}Hz," + ",".join(psd_unit(outputs.unit(n)) for n in names) + "\n")
    for label, _, cols in results:
        for k in range(f.size):
            buf.write(f"{f'{label},' * lead}{f[k]:.8g},"
                      + ",".join(f"{cols[n][k]:.8g}" for n in names) + "\n")
    common.write_atomic(out, lambda fh: fh.write(buf.getvalue().encode()))


def cmd_psd(args) -> int:
    common.not_full(args, "psd")
    out = common.checked_output(args.out, (".png", ".csv"))
    vehicle, road = common.vehicle_of(args), common.road_of(args)
    designs, f = common.labelled_designs(args), _grid_hz()
    results = [(label, s, output_psd_hz(vehicle, s, road, args.speed, f,
                                        independent=args.independent))
               for label, s in designs]
    if out.suffix.lower() == ".csv":
        _psd_csv(out, f, results, road, args)
        print(f"wrote {out}")
        return 0
    rows = outputs.raw_columns(car=vehicle.kind)  # OUTPUTS on the half car
    fig, axes = plt.subplots(len(rows) // 3, 3, figsize=(13, 3.5 * len(rows) // 3 or 1),
                             sharex=True, squeeze=False)
    several = len(designs) > 1
    for d, (label, s, cols) in enumerate(results):
        for ax, name in zip(axes.ravel(), rows):
            ax.loglog(f, cols[name], "-", color=f"C{d % 10}",
                      label=_legend(label, s) if several else "unweighted")
            wname = outputs.weighted_of(name)
            if wname:
                ax.loglog(f, cols[wname], "--", color=f"C{d % 10}",
                          label=f"{label} {wname}" if several else wname)
    for ax, name in zip(axes.ravel(), rows):
        if outputs.weighted_of(name):
            ax.legend(fontsize=7)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel(f"PSD ({unit_label(psd_unit(outputs.unit(name)))})")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("frequency (Hz)")
    fig.suptitle(f"{_title('psd', designs, vehicle.kind)}\nroad grade {road.name} at "
                 f"{args.speed:g} m/s ({input_words(vehicle.kind, args.independent)}); "
                 f"{common.vehicle_lines(args)[0]}", fontsize=9)
    fig.tight_layout()
    _save(fig, out)
    print(f"wrote {out}")
    return 0
