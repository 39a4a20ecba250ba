"""
A speed bump
============

A random road gives RMS values; a single bump gives a transient. :func:`lti.event_metrics.event`
runs designs over the road events of a scenario (here a smooth 6 cm, 1 m bump at 5 m/s, the
rear wheel meeting it a wheelbase later): the exact response of the linear model
(:mod:`lti.transient`) and its metrics, the peaks, the ISO 2631-1 vibration dose value (VDV)
and the maximum transient vibration value (MTVV), the strut travel and whether a wheel
leaves the road. Designs are compared over one measurement period
(:func:`lti.transient.measurement_period`: until S0 on this car has decayed), the same for
all three, so that a slowly decaying design's VDV is not taken over a longer run than the
others'.
"""

import matplotlib.pyplot as plt

import lti

scenario = lti.Scenario(events=[lti.EventCase(lti.Bump(height=0.06, length=1.0), 5.0)])
result = lti.event({name: lti.Suspension(name) for name in ("S0", "S1", "S3b")}, scenario)
print(result)
fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True, layout="constrained")
for row in result.rows:
    m = row.metrics
    print(f"{row.label}: peak body_acc {m['body_acc']['peak']:.3f} m/s^2, "
          f"VDV {m['body_acc_wk']['vdv']:.3f} m/s^1.75, MTVV {m['body_acc_wk']['mtvv']:.3f} "
          f"m/s^2, lift-off {m['lift_off_front'] or m['lift_off_rear']}, "
          f"run {row.times[-1]:.1f} s")
    axes[0].plot(row.times, row.history["body_acc"], label=row.label)
    axes[1].plot(row.times, row.history["tire_load_front"], label=row.label)
axes[0].set_ylabel("body_acc, m/s^2")
axes[1].set_ylabel("tire_load_front, N")
axes[1].set_xlabel("time, s")
# the run lasts until the slowest mode has decayed (S3b's inerter branch has a slow,
# overdamped internal mode, so tens of seconds); the transient itself is over in seconds
axes[1].set_xlim(0.0, 4.0)
axes[0].legend()
axes[0].set_title("6 cm x 1 m bump at 5 m/s")
plt.show()
