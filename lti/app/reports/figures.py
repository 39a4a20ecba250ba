"""``make figures``: Figs 4-9 of the paper recreated -> reports/fig4_*.png ... fig9_*.png.

Time histories and Welch PSDs of the simulated S0 and S_i(N) (Table 4 fluid parameters),
every case on the same road; the analytic linear PSDs ``|H|^2 S`` are drawn over every PSD
plot.  S3(N) is shown in the reading that reproduces the paper, ``k1 | (b - (k2 | c))``.
Hz only here, at the plotting edge.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.signal import welch

from lti.paper import ROAD_CASES
from lti.road import Road
from lti.spectrum import output_psd, to_one_sided_hz
from lti.suspension import Suspension
from lti.vehicle import HalfCar
from nonlinear.study import run_study

from .output import maker_args, save_figure
from .plotting import finish, plt

__all__ = ["main"]

SHOW = (("S1", "S1(N)"), ("S2", "S2(N)"), ("S3b", "S3(N), b - (k2 | c)"))
#: (output index, file-name part, quantity, unit) of the two accelerations drawn.
QUANT = ((0, "body", "body acceleration", "m/s^2"), (1, "pitch", "pitch acceleration", "rad/s^2"))
#: Frequency band drawn in the PSD figures, Hz.
PSD_BAND_HZ = (0.1, 30.0)
#: Length of the time-history window of Figs 4-5, s.
WINDOW_S = 5.0


def _welch(st, name: str, case: str, fluid: str, k: int):
    """(f, PSD) of output ``k`` of one study case inside :data:`PSD_BAND_HZ` (Welch, the
    mean over the seeds)."""
    f, P = welch(st.y(name, case, fluid)[:, :, k], fs=1 / (st.result.t[1] - st.result.t[0]),
                 nperseg=2048, axis=-1)
    sel = (f > PSD_BAND_HZ[0]) & (f < PSD_BAND_HZ[1])
    return f[sel], P.mean(axis=0)[sel]


def _analytic(v, name, case, f_hz, k):
    grade, u = ROAD_CASES[case]
    w = 2 * np.pi * f_hz
    return to_one_sided_hz(output_psd(v, Suspension(name), Road.iso(grade), u, w))[:, k]


def time_histories(st, out: Path) -> None:
    """Figs 4-5: 5 s of body and pitch acceleration of S0 and the S_i(N), four roads."""
    t = st.result.t
    t0 = t[0] + min(80.0, 0.5 * st.duration)
    win = (t >= t0) & (t < t0 + WINDOW_S)
    for k, short, label, unit in QUANT:
        fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
        for ax, case in zip(axes.ravel(), ROAD_CASES):
            ax.plot(t[win], st.y("S0", case, "linear")[0, win, k], "k", lw=1.2, label="S0")
            for name, lab in SHOW:
                ax.plot(t[win], st.y(name, case, "table4")[0, win, k], lw=0.9, label=lab)
            ax.set_title(f"{case}: {label}", fontsize=10)
            ax.set_ylabel(unit)
            ax.grid(alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("time (s)")
        axes[0, 0].legend(fontsize=8, ncol=2)
        fig.suptitle(f"Fig {4 + k} recreated: S0 against the fluid-inerter layouts "
                     "(Table 4 parameters, same road)")
        finish(fig, save_figure, out / f"fig{4 + k}_{short}_time.png", dpi=110)


def psd_against_s0(st, out: Path, v: HalfCar) -> None:
    """Figs 6 and 8: Welch PSDs of S0 and the S_i(N) with the analytic ones, four roads."""
    for k, short, label, unit in QUANT:
        fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
        for ax, case in zip(axes.ravel(), ROAD_CASES):
            f, P = _welch(st, "S0", case, "linear", k)
            ax.loglog(f, P, "k", lw=1.0, label="S0 simulated (Welch)")
            ax.loglog(f, _analytic(v, "S0", case, f, k), "k--", lw=0.8,
                      label="S0 analytic |H|²S")
            for name, lab in SHOW:
                f, P = _welch(st, name, case, "table4", k)
                line, = ax.loglog(f, P, lw=0.9, label=f"{lab} (Welch)")
                ax.loglog(f, _analytic(v, name, case, f, k), "--", color=line.get_color(),
                          lw=0.7, label=f"{name} analytic (ideal)")
            ax.set_title(f"{case}: {label}", fontsize=10)
            ax.set_ylabel(f"PSD (({unit})²/Hz)")
            ax.grid(True, which="both", alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("frequency (Hz)")
        axes[0, 0].legend(fontsize=6.5, ncol=2)
        fig.suptitle(f"Fig {6 + 2 * k} recreated: {label} PSD, S0 against S_i(N)")
        finish(fig, save_figure, out / f"fig{6 + 2 * k}_{short}_psd.png", dpi=110)


def psd_ideal_against_fluid(st, out: Path, v: HalfCar, case: str = "C20") -> None:
    """Figs 7 and 9: each S_i against S_i(N) on one road (dotted: 3 Hz)."""
    for k, short, label, unit in QUANT:
        fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharey=True)
        for ax, (name, lab) in zip(axes, SHOW):
            f, PL = _welch(st, name, case, "linear", k)
            ax.loglog(f, PL, lw=1.0, label=f"{name} ideal (Welch)")
            ax.loglog(f, _welch(st, name, case, "table4", k)[1], lw=1.0, label=f"{lab} (Welch)")
            ax.loglog(f, _analytic(v, name, case, f, k), "k--", lw=0.7,
                      label=f"{name} analytic |H|²S")
            ax.axvline(3.0, color="grey", lw=0.6, ls=":")
            ax.set_title(f"{lab} vs {name}, {case}", fontsize=10)
            ax.set_xlabel("frequency (Hz)")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        axes[0].set_ylabel(f"PSD (({unit})²/Hz)")
        n = 7 + 2 * k
        fig.suptitle(f"Fig {n} recreated: {label}, ideal against fluid inerter (dotted: 3 Hz)")
        finish(fig, save_figure, out / f"fig{n}_{short}_psd_N.png", dpi=110)


def main(argv=None) -> None:
    # one BLAS thread: the same bytes on every run
    args, out = maker_args(__doc__, argv, ("--duration", dict(type=float, default=600.0)))
    st = run_study(args.duration, fluid_sets=("table4",), layouts=("S1", "S2", "S3b"),
                   linear=("S0", "S1", "S2", "S3b"))
    time_histories(st, out)
    psd_against_s0(st, out, HalfCar())
    psd_ideal_against_fluid(st, out, HalfCar())
    print(f"wrote {out}/fig4_*.png ... fig9_*.png")


if __name__ == "__main__":
    main()
