"""Fixed-step time simulation of cars with fluid inerters on random roads, batched.

The half and the quarter car, and the full car on two road tracks with their coherence
(:func:`~.integrator.two_tracks`).

One call, :func:`simulate`, integrates many cases (designs with their fluid inerters, a
road and a speed: :class:`Case`) for many seeds at once, with an exponential integrator
that is exact for the linear part, and returns RMS values with confidence intervals.

Why a package
-------------
The simulator is four subsystems with one public face.  As a package they stay together
under the name every caller imports (``from nonlinear.simulator import simulate, Case``
works as before), while each subsystem is a module of its own with its part of the
documentation; as sibling modules of ``nonlinear/`` they would mix with the fluid
inerter, the linearisation and the design modules, and the name ``nonlinear.simulator``
would have to stay behind as a re-export module anyway.  The modules, each importing only
the ones above it:

``case``
    :class:`Case`, one simulation case: a single-case scenario, a design, its fluid
    inerters.

``integrator``
    the ETD2 scheme: step matrices (one block exponential), noise basis and gains,
    :func:`discretise`, :func:`etd2_step`, friction slope levels and the batched stepper
    (``Engine``).

``step_limits``
    which steps a case may take: :func:`linear_bias`, :func:`check_step`,
    :class:`StepCheck`, :func:`default_dt`; stationarity; the checks made while running.

``road_input``
    what drives the road filters, behind one small interface (:class:`RoadInput`): the
    random road, and a road event (e.g. a speed bump, :class:`~.road_input.EventRoad`) with
    exact coefficients.

``settings``
    :class:`SimSettings`, the validated run settings, and the request resolved against its
    cases.

``batch``
    the chunk loop over a batch of runs and the outputs it gathers.

``cost``
    :func:`plan`, :class:`SimPlan`, the limits ``MAX_*``, the wall time measured on the
    spot (:func:`measure_step_cost`) and its fallback :data:`STEP_COST`.

``driver``
    :func:`simulate`, :class:`SimResult`, :func:`free_response`.

``contact``
    the unilateral tyre contact and the bump stops of a road event, and a design's
    augmented system on an event (weighting filters appended).

``event_run``
    a batch of designs over a road event's grid (:mod:`nonlinear.events` is its public
    face).

Each module's docstring holds the method and the measurements behind its part.
"""

from ..fluid_inerter import DEFAULT_VEPS  # re-exported: one value for all
from .case import Case
from .cost import (
    MAX_MEMORY,
    MAX_SECONDS,
    MAX_STEPS,
    STEP_COST,
    SimPlan,
    measure_step_cost,
    plan,
)
from .driver import SimResult, free_response, simulate
from .integrator import (
    FRICTION_GAIN_FREE,
    LEVEL_RATIO,
    discretise,
    etd2_step,
    nonlinear_force,
)
from .road_input import RoadInput
from .settings import DEFAULT_BATCHES, DEFAULT_BURN_IN, SimSettings
from .step_limits import (
    DEFAULT_DT,
    EXPLICIT_GAIN_MAX,
    FASTEST_MAX,
    LINEAR_BIAS_MAX,
    NOISE_RESIDUAL_MAX,
    StepCheck,
    check_step,
    default_dt,
    linear_bias,
)

__all__ = ["Case", "SimResult", "SimPlan", "StepCheck", "simulate", "plan", "default_dt",
           "check_step", "discretise", "DEFAULT_DT", "DEFAULT_VEPS", "DEFAULT_BURN_IN",
           "DEFAULT_BATCHES", "LINEAR_BIAS_MAX", "NOISE_RESIDUAL_MAX", "FRICTION_GAIN_FREE",
           "LEVEL_RATIO", "EXPLICIT_GAIN_MAX", "FASTEST_MAX", "MAX_STEPS", "MAX_SECONDS",
           "MAX_MEMORY", "STEP_COST", "linear_bias", "nonlinear_force", "etd2_step",
           "free_response", "SimSettings", "measure_step_cost", "RoadInput"]
