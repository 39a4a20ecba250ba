"""
Your real car: installation, production baseline, a tuned design saved to a file
=================================================================================

An engineer's car differs from the paper's in how its struts are installed: each sits on a
lever (a motion ratio of 0.7 here), on a top-mount bushing, over a damped tyre; and its
driver sits on a cushioned seat. The
question is the one of :doc:`../guide/real_car`: starting from a vehicle file and the car's
current (production) spring and damper, does an inerter layout ride better, within the
same sag limit, and what are its values? The answer is saved as a design file that
``halfcar check --design`` reads back.
"""

import matplotlib.pyplot as plt

import lti

# the [vehicle] table of a vehicle file, as a mapping (``lti.HalfCar.from_toml`` reads the
# file; ``car.to_toml()`` writes it)
car = lti.HalfCar.from_mapping({
    "front_motion_ratio": 0.7, "rear_motion_ratio": 0.75,
    "front_tire_damping": 150.0, "rear_tire_damping": 150.0,
    "front_top_mount_stiffness": 800000.0, "front_top_mount_damping": 300.0,
    "rear_top_mount_stiffness": 800000.0, "rear_top_mount_damping": 300.0,
    # the [seat] table: the seat and its driver on the cushion, 0.3 m ahead of the CG
    "seat": {"mass": 15.0, "stiffness": 30000.0, "damping": 600.0, "position": 0.3,
             "driver_mass": 75.0}})
print(car.describe("mycar.toml"))

# %%
# The production design, on this car
# ----------------------------------
# The strut's own values (at the strut, not at the wheel): a 62 kN/m spring and a
# 3 kN s/m damper in front. The static line shows the wheel rate (r^2 times the spring in
# series with the mount) and the sag at the wheel and at the strut.
production = lti.Suspension("k | c", front={"k": 62000.0, "c": 3000.0},
                            rear={"k": 46000.0, "c": 2600.0})
scenario = lti.Scenario(road="B", speed=20.0, vehicle=car)
limits = [lti.Constraint(f"sag_{ax}", "<=", 0.15) for ax in ("front", "rear")]
print(lti.evaluate(production, scenario, constraints=limits, baseline=production))

# %%
# S3b tuned within the same limits, against the production design
# ----------------------------------------------------------------
# J is relative to the production design (``baseline=``), which meets the same sag limit:
# J below 1 is a real gain on this car.
tuned = lti.optimize("S3b", scenario, constraints=limits, baseline=production, seed=0)
print(tuned)

# %%
# Saved, and read back exactly
# ----------------------------
# ``lti.write_design(path, tuned.suspension)`` writes this text (atomically);
# ``lti.read_design(path)`` reads it back, bit for bit (``halfcar check --design``).
text = lti.design_toml(tuned.suspension)
print(text)
again = lti.evaluate(lti.parse_design(text), scenario, constraints=limits,
                     baseline=production)
print(f"J read back from the file: {again.J:.4f} (tuned: {tuned.J:.4f})")

# %%
# The two designs over speed
# --------------------------
speeds = [10.0, 15.0, 20.0, 25.0, 30.0, 35.0]
names = ("seat_acc_wk", "travel_front", "tire_load_front")
fig, axes = plt.subplots(1, 3, figsize=(10, 3.2), layout="constrained")
for design, label in ((production, "production k | c"), (tuned.suspension, "S3b tuned")):
    grid = lti.sweep(design, lti.Scenario.grid(["B"], speeds, vehicle=car), outputs=names)
    for ax, column, name in zip(axes, grid.grid()[0].T, names):
        ax.plot(speeds, column, marker=".", label=label)
        ax.set_title(name)
        ax.set_xlabel("speed, m/s")
axes[0].set_ylabel("RMS on road B (SI)")
axes[0].legend()
plt.show()
