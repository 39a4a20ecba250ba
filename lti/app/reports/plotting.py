"""matplotlib with the non-interactive Agg backend: the one place the app imports pyplot."""

from __future__ import annotations

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)

from lti.rendering import input_words  # noqa: E402  (after the backend, as above)

__all__ = ["plt", "finish", "unit_label", "strut_values", "design_label", "psd_unit",
           "statistic", "axis_name", "sweep_figure"]

_POWERS = (("^1.75", "^1.75"), ("^2", "²"), ("^3", "³"), ("^-1", "⁻¹"))


def finish(fig, save, path, **kwargs) -> None:
    """Lay out ``fig``, write it with ``save(fig, path, **kwargs)`` (the report module's
    :func:`~lti.app.reports.output.save_figure`) and close it."""
    fig.tight_layout()
    save(fig, path, **kwargs)
    plt.close(fig)


def unit_label(unit: str) -> str:
    """An SI unit of :mod:`lti.outputs` as a figure shows it (``m/s^2`` -> ``m/s²``): one
    notation in every figure."""
    for a, b in _POWERS:
        unit = unit.replace(a, b)
    return unit


def psd_unit(unit: str) -> str:
    """The unit of a one-sided PSD per Hz of a quantity in ``unit`` (ASCII, as in a CSV
    header): ``m`` -> ``m^2/Hz``, ``m/s^2`` -> ``(m/s^2)^2/Hz``; a unit of one symbol needs
    no brackets.  :func:`unit_label` turns it into a figure's ``m²/Hz``."""
    return f"{unit}^2/Hz" if unit.isalpha() else f"({unit})^2/Hz"


#: Kinds of :mod:`lti.outputs` whose values are RMS values of the random-road response.
_RMS_KINDS = ("raw", "weighted", "aggregate")


def statistic(name: str) -> str:
    """``"RMS"`` for an output of :mod:`lti.outputs` that is an RMS value on the random road
    (the raw, weighted and axle-aggregate outputs; ``comfort_av``, the root sum of squares
    of weighted RMS values; the RMS tyre-load ratios), ``""`` for any other (a probability,
    a static value, an event metric)."""
    from lti import outputs  # lazy: light

    o = outputs.REGISTRY[name]
    if o.kind in _RMS_KINDS:
        return "RMS"
    if o.kind != "derived" or not o.needs:
        return ""
    # derived from RMS values: a dimensioned one combines them (comfort_av); a ratio is an
    # RMS one when its description says so (a probability, lift_off, is not)
    from_rms = all(statistic(n) == "RMS" for n in o.needs)
    return "RMS" if from_rms and (o.unit != "-" or "RMS" in o.description) else ""


def axis_name(name: str) -> str:
    """An output's name as an axis shows it: ``RMS travel_max`` (:func:`statistic`)."""
    stat = statistic(name)
    return f"{stat} {name}" if stat else name


def strut_values(strut) -> str:
    """``k=17000, c=2500`` (SI, 4 digits): one strut's values."""
    return ", ".join(f"{k}={v:.4g}" for k, v in strut.as_dict().items())


def design_label(suspension, car: str = "half") -> str:
    """``front k=17000, c=2500; rear k=22000, c=2000`` (SI, 4 digits) of one design
    (:class:`lti.suspension.Suspension`) for a figure; a quarter car's ``strut ...``."""
    rear = f"; rear {strut_values(suspension.rear)}" if car != "quarter" else ""
    return f"{'front' if rear else 'strut'} {strut_values(suspension.front)}{rear}"


def sweep_figure(result, *, n1: float, vehicle_line: str):
    """``halfcar sweep --plot``: RMS against speed, one panel per output, one line per road,
    of a grid's :class:`lti.sweep.SweepResult` (speeds in its ``speed_unit``)."""
    from lti import outputs  # lazy: light
    from lti.sweep import grid_axes  # lazy: a sweep's figure only

    roads, speeds = grid_axes(result.scenario)
    unit, size = result.speed_unit
    names, point, n = result.outputs, result.scenario.point, len(result.outputs)
    fig, axes = plt.subplots((n + 2) // 3, 3, figsize=(12, 3.2 * ((n + 2) // 3)), squeeze=False)
    for k, name in enumerate(names):
        ax = axes.ravel()[k]
        for i, road in enumerate(roads):
            ax.plot(np.asarray(speeds) / size, result.grid(name)[i], marker="o", ms=3,
                    label=f"grade {road.name}")
        where = f" at {point:g} m ahead of the CG" if name == outputs.POINT else ""
        ax.set_title(name + where, fontsize=9)
        ax.set_xlabel(f"speed ({unit})")
        ax.set_ylabel(f"RMS ({unit_label(outputs.unit(name))})")
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=8)
    s = result.suspension
    fig.suptitle(f"halfcar sweep: {s.network.expression}; {design_label(s)}\nvehicle "
                 f"{vehicle_line.removeprefix('vehicle ')}; n1 = {n1:g} 1/m, "
                 f"{input_words(result.scenario.car, result.scenario.independent)}",
                 fontsize=9)
    fig.tight_layout()
    return fig
