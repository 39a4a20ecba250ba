"""
The fluid inerter's effect
==========================

A real fluid inerter is not an ideal one: the oil in its helical tube adds a quadratic
and a linear damping (``c1``, ``c2``, eqs 14 and 21) and the seals add friction ``f0``.
:func:`nonlinear.linearise` replaces each device by its statistical (Gaussian-closure)
linearisation, iterated to the fixed point; :func:`nonlinear.simulate` integrates the
nonlinear model itself. Both take the devices that :func:`nonlinear.fluid_for` derives from
each inerter's ``b`` (the paper's geometry, ISO VG 46 oil, ``f0 = 30`` N) or takes from
the paper's Table 4.
"""

import matplotlib.pyplot as plt
import numpy as np

import lti
import nonlinear

car = lti.HalfCar()
s1 = lti.Suspension("S1")
road = lti.Road.iso("A")
fluid = nonlinear.fluid_for(s1)
table4 = nonlinear.fluid_for(s1, mode="table4")
for label, devices in (("geometry", fluid), ("Table 4", table4)):
    for (axle, name), p in devices.items():
        print(f"{label:8s} {axle}.{name}: c1 = {p.c1:.3g} N s^2/m^2, c2 = {p.c2:.3g} N s/m, "
              f"f0 = {p.f0:g} N")

# %%
# Ideal against fluid, over speed
# -------------------------------
# The change of each RMS against the ideal inerter's exact value, with the devices derived
# from the geometry and with the paper's Table 4 devices (nearest ``b``).
speeds = np.array([5.0, 10.0, 15.0, 20.0, 30.0])
# the six outputs of eq (24) come first, in lti.model.OUTPUTS' order (linearise's too)
ideal = lti.sweep(lti.Suspension("S1"), lti.Scenario.grid([road], speeds, vehicle=car)).grid()[0]
fig, axes = plt.subplots(1, 2, figsize=(9, 3.2), layout="constrained")
for label, devices, style in (("geometry", fluid, "o-"), ("Table 4", table4, "s--")):
    lin = np.array([nonlinear.linearise(car, s1, devices, road, u).rms
                    for u in speeds])
    for ax, col, name in ((axes[0], 0, "body_acc"), (axes[1], 4, "tire_load_front")):
        ax.plot(speeds, 100 * (lin[:, col] / ideal[:, col] - 1), style,
                label=f"fluid inerter, {label} (linearised)")
        ax.set_title(f"{name} against the ideal inerter")
for ax in axes:
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("speed, m/s")
    ax.set_ylabel("%")
axes[0].legend()
plt.show()

# %%
# The linearisation checked by a short simulation
# -----------------------------------------------
# A 60 s run (after a 20 s burn-in) has a sampling error of a few per cent, which the 95 %
# confidence interval shows; ``reports/linearisation.md`` has the long runs.
lin = nonlinear.linearise(car, s1, fluid, road, 10.0)
case = nonlinear.Case(lti.Scenario(road, 10.0, vehicle=car), s1, fluid, label="S1 fluid")
sim = nonlinear.simulate([case], duration=60.0, seeds=(1,))
for i, name in enumerate(("body_acc", "pitch_acc", "travel_front", "travel_rear",
                          "tire_load_front", "tire_load_rear")):
    print(f"{name:16s} linearised {lin.rms[i]:.4g}   simulated {sim.rms[0, i]:.4g} "
          f"+- {sim.ci95[0, i]:.2g}")
