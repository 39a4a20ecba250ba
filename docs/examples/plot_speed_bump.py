"""
A speed bump
============

A random road gives RMS values; a single bump gives a transient. :func:`lti.event_response`
computes the exact response of the linear model to a road event (here a smooth 6 cm,
1 m bump at 5 m/s, the rear wheel meeting it a wheelbase later), and
:func:`lti.event_metrics` turns it into peaks, the ISO 2631-1 vibration dose value (VDV)
and the maximum transient vibration value (MTVV), the strut travel and whether a wheel
leaves the road. Designs are compared over one measurement period
(:func:`lti.measurement_period`: until S0 on this car has decayed), the same for all three,
so that a slowly decaying design's VDV is not taken over a longer run than the others'.
"""

import matplotlib.pyplot as plt

import lti

car = lti.HalfCar()
bump = lti.Bump(height=0.06, length=1.0)
period = lti.measurement_period(car, bump, 5.0)
print(f"measurement period {period:.2f} s")
fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True, layout="constrained")
for name in ("S0", "S1", "S3b"):
    design = lti.LAYOUTS[name]
    response = lti.event_response(car, design.front, design.rear, bump, 5.0, weighted=True,
                                  window=period)
    metrics = lti.event_metrics(response, car)
    print(f"{name}: peak body_acc {metrics.peak[0, 0]:.3f} m/s^2, "
          f"VDV {metrics.vdv[0, 0]:.3f} m/s^1.75, MTVV {metrics.mtvv[0, 0]:.3f} m/s^2, "
          f"lift-off {bool(metrics.lift_off[0].any())}, run {response.times[-1]:.1f} s")
    axes[0].plot(response.times, response.outputs["body_acc"], label=name)
    axes[1].plot(response.times, response.outputs["tire_load_front"], label=name)
axes[0].set_ylabel("body_acc, m/s^2")
axes[1].set_ylabel("tire_load_front, N")
axes[1].set_xlabel("time, s")
# the run lasts until the slowest mode has decayed (S3b's inerter branch has a slow,
# overdamped internal mode, so tens of seconds); the transient itself is over in seconds
axes[1].set_xlim(0.0, 4.0)
axes[0].legend()
axes[0].set_title("6 cm x 1 m bump at 5 m/s")
plt.show()
