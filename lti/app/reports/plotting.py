"""matplotlib with the non-interactive Agg backend: the one place the app imports pyplot."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)

__all__ = ["plt", "unit_label", "design_label", "psd_unit", "statistic", "axis_name"]

_POWERS = (("^1.75", "^1.75"), ("^2", "²"), ("^3", "³"), ("^-1", "⁻¹"))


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
    single = unit.isalpha()
    return f"{unit}^2/Hz" if single else f"({unit})^2/Hz"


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


def design_label(front, rear) -> str:
    """``front k=17000, c=2500; rear k=22000, c=2000`` (SI, 4 digits) for a figure."""
    def vals(s):
        return ", ".join(f"{k}={v:.4g}" for k, v in s.as_dict().items())

    return f"front {vals(front)}; rear {vals(rear)}"
