"""
Your own car
============

The paper's car (Table 2) is a small one. Here a heavier car with a shorter front lever
arm gets the same question: how does layout S3b with the paper's values ride on it, over
speed, and does it still meet the constraints?

A vehicle is a :class:`lti.HalfCar`; every field is SI and has Table 2's value unless you
give another. The command-line equivalent is a vehicle file (``halfcar vehicle >
mycar.toml``, edit, then ``--vehicle mycar.toml``).
"""

import matplotlib.pyplot as plt
import numpy as np

import lti

paper_car = lti.HalfCar()
my_car = lti.HalfCar(body_mass=820.0, pitch_inertia=1500.0, a=1.2, b=1.6)
print(my_car)

# %%
# One design, checked on the new car
# ----------------------------------
# :func:`lti.evaluate` is what ``halfcar check`` prints: the exact RMS of every output,
# J of eq (24) against S0 on the same car and road, the ISO 2631-1 comfort verdict, the
# static quantities, the modes and the constraints (``print`` gives check's text,
# ``assessment.to_dict()`` its ``--json``).
assessment = lti.evaluate("S3b", lti.Scenario(road="B", speed=20.0, vehicle=my_car))
print(assessment)

# %%
# Over speed, beside the paper's car
# ----------------------------------
# :func:`lti.sweep` solves every road and speed in one batched Lyapunov solve.
s3b = lti.Suspension("S3b")
speeds = np.arange(5.0, 40.1, 2.5)
names = ("body_acc_wk", "travel_front", "tire_load_rear")
fig, axes = plt.subplots(1, 3, figsize=(10, 3.2), layout="constrained")
for car, label in ((paper_car, "Table 2 car"), (my_car, "my car")):
    values = lti.sweep(s3b, lti.Scenario.grid(["B"], speeds, vehicle=car), outputs=names).grid()[0]
    for ax, column, name in zip(axes, values.T, names):
        ax.plot(speeds, column, marker=".", label=label)
        ax.set_title(name)
        ax.set_xlabel("speed, m/s")
axes[0].set_ylabel("RMS on road B (SI)")
axes[0].legend()
plt.show()
