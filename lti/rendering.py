"""How results render themselves: one dictionary, and the text, repr and HTML made from it.

Every verb's result (:class:`lti.assessment.Assessment`, :class:`lti.swarm.OptimizedLayout`,
the catalogue's, the Pareto front's, the sweep's and the event's) derives from
:class:`Result` and defines

* ``to_dict()``: a JSON-able dictionary, exactly what the command line prints as JSON
  (through :func:`json_ready`: non-finite numbers become ``null``);
* ``__str__``: the text the command line prints.

:class:`Result` gives them a short ``__repr__`` (at most :data:`REPR_LINES` lines and
:data:`REPR_CHARS` characters, for a prompt) and ``_repr_html_`` (for a notebook).
:func:`inputs` is the ``inputs`` echo of a result's dictionary: what was computed, with
which design, scenario and package version.
"""

from __future__ import annotations

import html
import json
import math
from typing import Any

import numpy as np

__all__ = ["Result", "json_ready", "dumps", "finite_or_none", "inputs", "package_version",
           "vehicle_lines", "REPR_LINES", "REPR_CHARS", "input_words", "strut_json"]

#: Most lines of a result's ``repr``.
REPR_LINES = 20
#: Most characters of a result's ``repr``.
REPR_CHARS = 1500


def finite_or_none(x: float) -> float | None:
    """A float for JSON: finite values as they are, anything else None (never NaN/Infinity).

    Parameters
    ----------
    x : float
        A number (any unit: it is kept as it is).

    Returns
    -------
    float or None
        ``float(x)`` if it is finite, else None.

    Examples
    --------
    >>> finite_or_none(2.5), finite_or_none(float("inf"))
    (2.5, None)
    """
    x = float(x)
    return x if math.isfinite(x) else None


def json_ready(obj: Any) -> Any:
    """``obj`` made JSON-able: what ``json.dumps(..., allow_nan=False)`` takes.

    Every key becomes a string, every tuple a list, numpy scalars and arrays plain Python,
    and non-finite floats None (:func:`finite_or_none`); values keep their (SI) units.

    Parameters
    ----------
    obj : object
        A value, or dictionaries, lists and tuples of them, nested.

    Returns
    -------
    object
        The same structure in plain Python types.

    Examples
    --------
    >>> import numpy as np
    >>> json_ready({1: (np.float64(0.5), np.nan), "ok": np.bool_(True)})
    {'1': [0.5, None], 'ok': True}
    """
    if isinstance(obj, dict):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, (float, np.floating)):
        return finite_or_none(float(obj))
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    return obj


def dumps(obj: Any) -> str:
    """One line of JSON of ``obj`` (:func:`json_ready`; ``allow_nan=False`` guards).

    Parameters
    ----------
    obj : object
        What :func:`json_ready` takes.

    Returns
    -------
    str
        The JSON text, one line, with ``null`` for every non-finite number.
    """
    return json.dumps(json_ready(obj), allow_nan=False)


def package_version() -> str:
    """The installed halfcar's version (``0+unknown`` if it is not installed).

    Returns
    -------
    str
        The version of the ``halfcar`` distribution.
    """
    # lazy: importlib.metadata costs ~20 ms, a third of a short command's own time
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("halfcar")
    except PackageNotFoundError:  # pragma: no cover - always installed by the Makefile
        return "0+unknown"


def inputs(command: str, *, suspension: Any = None, scenario: Any = None,
           **extra: Any) -> dict:
    """The ``inputs`` echo of a result: the command, the version, the design, the scenario.

    Parameters
    ----------
    command : str
        The command line's name of the verb (``"check"``, ``"optimize"`` ...).
    suspension : Suspension, optional
        The design: its ``layout``, ``network``, ``front`` and ``rear``.
    scenario : Scenario, optional
        A single-case scenario adds ``vehicle``, ``road`` and ``speed``; every scenario
        adds ``independent``.
    **extra : dict, optional
        Further keys, in order.

    Returns
    -------
    dict
    """
    out: dict = {"command": command, "version": package_version()}
    if suspension is not None:
        out.update(suspension.to_dict() if scenario is None else
                   strut_json(suspension.to_dict(), scenario.car))
    if scenario is not None:
        if len(scenario.loads) == 1:
            out["vehicle"] = scenario.vehicle.as_dict()
        if scenario.single:
            c = scenario.conditions[0]
            out.update(road=c.road.as_dict(), speed=c.speed)
        out["independent"] = scenario.independent
        if getattr(scenario, "coherence", None) is not None:  # a full car's two tracks
            out["coherence"] = str(scenario.coherence)
    out.update(extra)
    return out


def strut_json(design: dict, car: str) -> dict:
    """A design's JSON for a vehicle model: a quarter car's without ``rear`` (one strut).

    Parameters
    ----------
    design : dict
        With ``front`` and ``rear`` (:meth:`lti.suspension.Suspension.to_dict` or a row).
    car : {"half", "quarter"}
        The vehicle model: a quarter car's model reads the front values alone.

    Returns
    -------
    dict
        ``design``, or a copy without ``rear``.
    """
    return design if car != "quarter" else {k: v for k, v in design.items() if k != "rear"}


def input_words(car: str, independent: bool) -> str:
    """How the road reaches the wheels, in words.

    Parameters
    ----------
    car : {"half", "quarter"}
        The vehicle model.
    independent : bool
        Independent front and rear inputs instead of the wheelbase delay.

    Returns
    -------
    str
        ``"wheelbase delay"``, ``"independent inputs"``, or a quarter car's ``"one wheel"``.
    """
    if car == "quarter":
        return "one wheel"
    return "independent inputs" if independent else "wheelbase delay"


def vehicle_lines(loads: Any) -> list[str]:
    """The ``vehicle ...`` line of one load case, or a ``load i: ...`` line per load case.

    Parameters
    ----------
    loads : sequence of LoadCase
        The scenario's load cases.

    Returns
    -------
    list of str
    """
    if len(loads) == 1:
        return [f"vehicle {loads[0].vehicle.describe(loads[0].name)}"]
    return [f"load {i + 1}: {ld.vehicle.describe(ld.name)}"
            for i, ld in enumerate(loads)]


class Result:
    """A verb's result: ``to_dict()`` and ``__str__`` are the subclass's.

    The short ``__repr__`` (at most :data:`REPR_LINES` lines, :data:`REPR_CHARS`
    characters) and ``_repr_html_`` are made from ``__str__``.
    """

    def to_dict(self) -> dict:  # pragma: no cover - every subclass defines it
        """The JSON-able dictionary (what the command line prints as JSON).

        Returns
        -------
        dict
            Every value SI, non-finite numbers as None (:func:`json_ready`).
        """
        raise NotImplementedError

    def __str__(self) -> str:  # pragma: no cover - every subclass defines it
        raise NotImplementedError

    def __repr__(self) -> str:
        lines = str(self).splitlines() or [""]
        head = f"<{type(self).__name__}>"
        body = lines[:REPR_LINES - 1]
        text = "\n".join([head, *body])
        more = len(lines) > len(body)
        if len(text) > REPR_CHARS - 40 or more:
            text = text[:REPR_CHARS - 40].rsplit("\n", 1)[0] if len(text) > REPR_CHARS - 40 \
                else text
            text += "\n... (print() shows all, .to_dict() every value)"
        return text

    def _repr_html_(self) -> str:
        return f"<pre>{html.escape(str(self))}</pre>"
