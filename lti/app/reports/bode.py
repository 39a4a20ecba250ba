"""``make bode``: Bode magnitudes and analytic output PSDs of S0-S3 -> reports/bode_*.png.

Frequency responses come from python-control's ``frequency_response`` on the named
``StateSpace`` of each layout; Hz and dB only at this plotting edge.
"""

from __future__ import annotations

from pathlib import Path

import control
import numpy as np

from lti import outputs
from lti.model import statespace
from lti.presets import LAYOUTS
from lti.road import Road
from lti.spectrum import output_psd, to_one_sided_hz
from lti.suspension import Suspension
from lti.vehicle import HalfCar

from .output import maker_args, save_figure
from .plotting import finish, plt

__all__ = ["main"]

NAMES = ("S0", "S1", "S2", "S3", "S3b")
#: Frequency grid of the plots, Hz: (lowest, highest, points).
F_GRID_HZ = (0.1, 50.0, 600)


def bode_figures(out: Path, v: HalfCar, f_hz: np.ndarray) -> None:
    """|H| from each wheel's road input to body and pitch acceleration, S0-S3b."""
    w = 2 * np.pi * f_hz
    systems = {n: statespace(v, Suspension(n), name=n) for n in NAMES}
    for key, label in (("body_acc", "body acceleration"), ("pitch_acc", "pitch acceleration")):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
        for ax, axle in zip(axes, ("front", "rear")):
            for n, sys in systems.items():
                resp = control.frequency_response(sys[key, f"road_{axle}"], w)
                mag = np.abs(np.asarray(resp.complex).ravel())
                ax.semilogx(f_hz, 20 * np.log10(mag), label=f"{n}: {LAYOUTS[n].network}",
                            ls="--" if n == "S3b" else "-")
            ax.set_title(f"road -> {label} ({axle} wheel road input)", fontsize=10)
            ax.set_xlabel("frequency (Hz)")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel(f"|H| (dB re 1 {outputs.unit(key)}/m)")
        axes[1].legend(fontsize=7)
        fig.suptitle(f"Table 3 designs, Table 2 vehicle, kt = {v.front_tire_stiffness / 1e3:g} "
                     "kN/m")
        finish(fig, save_figure, out / f"bode_{key}.png", dpi=110)


def psd_figure(out: Path, v: HalfCar, f_hz: np.ndarray, road: Road, speed: float) -> None:
    """Analytic one-sided output PSDs of S0-S3b on one road -> bode_psd_A10.png."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for n in NAMES:
        S = to_one_sided_hz(output_psd(v, Suspension(n), road, speed, 2 * np.pi * f_hz))
        for ax, i in zip(axes, (0, 1)):
            ax.loglog(f_hz, S[:, i], label=n, ls="--" if n == "S3b" else "-")
    for ax, t, unit in zip(axes, ("body acceleration", "pitch acceleration"),
                           ("m/s^2", "rad/s^2")):
        ax.set_ylabel(f"one-sided PSD (({unit})^2/Hz)")
        ax.set_title(f"{t}: |H|^2 S, grade {road.name}, {speed:g} m/s", fontsize=10)
        ax.set_xlabel("frequency (Hz)")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylim(bottom=1e-6)
    axes[1].legend()
    finish(fig, save_figure, out / f"bode_psd_{road.name}{speed:g}.png", dpi=110)


def main(argv=None) -> None:
    _, out = maker_args(__doc__, argv)  # one BLAS thread: the same bytes on every run
    lo, hi, npts = F_GRID_HZ
    f_hz = np.logspace(np.log10(lo), np.log10(hi), npts)
    bode_figures(out, HalfCar(), f_hz)
    psd_figure(out, HalfCar(), f_hz, Road.iso("A"), 10.0)
    print(f"wrote {out}/bode_body_acc.png, bode_pitch_acc.png, bode_psd_A10.png")


if __name__ == "__main__":
    main()
