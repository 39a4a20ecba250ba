"""One design over many roads and speeds, in one batched solve.

The vehicle model does not depend on the road or the speed, so it is built once; only the
road filter's pole ``2 pi n1 u``, its gain and the wheelbase delay ``(a + b)/u`` change
from row to row, and :func:`lti.norm.output_variances` takes them per row.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import outputs
from .comfort import append_weighted, check_point
from .errors import InputError, InputTypeError
from .model import OUTPUTS
from .norm import as_road, design_arrays, flag, output_variances
from .road import Road, check_speed
from .suspension import Suspension
from .vehicle import HalfCar

__all__ = ["sweep", "MAX_SWEEP_ROWS"]

#: Largest number of (road, speed) rows of one sweep.
MAX_SWEEP_ROWS = 20_000


def sweep(vehicle: HalfCar, suspension: Suspension, roads: Sequence[Road | str],
          speeds: Sequence[float], names: Sequence[str] = OUTPUTS, *, point: float | None = None,
          independent: bool = False) -> np.ndarray:
    """RMS of ``names`` for every road and speed (one batched Lyapunov solve).

    The vehicle model is built once; each (road, speed) row changes only the road filter
    and the wheelbase delay ``(a + b)/u``, and all rows share one batched Lyapunov solve
    (:func:`lti.norm.output_variances`).

    Parameters
    ----------
    vehicle : HalfCar
        The vehicle (masses kg, pitch inertia kg m^2, geometry m, tire stiffness N/m).
    suspension : Suspension
        One design (:class:`lti.suspension.Suspension`), e.g. ``Suspension("S1")``.
    roads : sequence of Road or str
        The roads: :class:`lti.road.Road` objects or ISO 8608 grade letters (``"A"`` to
        ``"H"``); not empty.
    speeds : sequence of float
        Forward speeds, m/s, each positive and finite; not empty.
    names : sequence of str, default ``lti.model.OUTPUTS``
        Registered outputs (:mod:`lti.outputs`), in SI units (m/s^2, rad/s^2, m, N ...).
    point : float, optional
        Body point for ``point_acc_wk``, m ahead of the CG.
    independent : bool, default False
        Independent (uncorrelated) front and rear wheel inputs instead of the rear wheel
        following the front one with the delay ``(a + b)/u``.

    Returns
    -------
    ndarray, shape (len(roads), len(speeds), len(names))
        The RMS values; ``inf`` where the design has no stationary RMS.

    Raises
    ------
    TypeError
        If ``speeds`` is text, or an argument has the wrong type.
    ValueError
        If ``roads`` or ``speeds`` is empty, a speed is not positive and finite, an output
        name is unknown, or the sweep has more than ``MAX_SWEEP_ROWS`` rows.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration -- Road surface profiles -- Reporting of
       measured data.

    Examples
    --------
    >>> import numpy as np
    >>> from lti.presets import layout
    >>> from lti.sweep import sweep
    >>> from lti.vehicle import HalfCar
    >>> s1 = layout("S1")
    >>> r = sweep(HalfCar(), s1.front, s1.rear, ["A", "B"], [10.0, 20.0],
    ...           ["body_acc", "travel_front"])
    >>> r.shape
    (2, 2, 2)
    >>> np.round(r[:, :, 0], 4)  # body acceleration RMS, m/s^2: grade B doubles grade A
    array([[0.1446, 0.2004],
           [0.2893, 0.4008]])
    """
    front, rear = suspension.front, suspension.rear
    if isinstance(speeds, (str, bytes)) or isinstance(roads, bytes):
        raise InputTypeError("speeds must be a sequence of numbers (m/s), not text")
    grades = [as_road(r) for r in roads]
    speeds = [check_speed(u) for u in speeds]
    independent = flag("independent", independent)
    point = check_point(vehicle, point)
    names = outputs.check(names, point)
    if not roads or not speeds:
        raise InputError("roads and speeds must not be empty")
    rows = len(roads) * len(speeds)
    if rows > MAX_SWEEP_ROWS:
        raise InputError(f"the sweep has {rows} rows; at most MAX_SWEEP_ROWS = "
                         f"{MAX_SWEEP_ROWS}")
    delays = [grades[0].delay(vehicle.wheelbase, u) for u in speeds]  # validates speeds
    (idx, A, E, C, D), = design_arrays(vehicle, front.network, front.vector, rear.network,
                                       rear.vector)
    weighted = outputs.needs_weighting(names, point)
    if weighted:
        A, E, C, D = append_weighted(A, E, C, D, vehicle, point)
    At, Et, Ct, Dt = (np.repeat(x, rows, axis=0) for x in (A, E, C, D))
    row_roads = [r for r in grades for _ in speeds]
    row_speeds = np.tile(speeds, len(roads))
    var = output_variances(At, Et, Ct, Dt, row_roads, row_speeds, np.tile(delays, len(roads)),
                           independent=independent)
    columns = outputs.solved_columns(point, weighted)
    r = outputs.derive(np.sqrt(var), columns, names, outputs.Context(vehicle, point))
    return r.reshape(len(roads), len(speeds), len(names))
