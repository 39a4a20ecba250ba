"""
An operating profile
====================

A car is not driven on one road at one speed. An operating profile is a list of
:class:`lti.Condition` (a road, a speed and a share of the driving) and optionally of
:class:`lti.LoadCase` (a loaded car and its share). J is then the share-weighted mean
(or, with ``aggregate="max"``, the worst case) of J on every case, each normalised by S0
on that case. A :class:`lti.Scenario` holds them; ``halfcar check --profile
B@13.9:0.4,B@22.2:0.3,A@33.3:0.3`` is the same profile on the command line
(``lti.Scenario.from_profile("B@13.9:0.4,B@22.2:0.3,A@33.3:0.3")`` in Python).
"""

import matplotlib.pyplot as plt

import lti

profile = [
    lti.Condition(lti.Road.iso("B"), 13.9, share=0.4, name="town"),
    lti.Condition(lti.Road.iso("B"), 22.2, share=0.3, name="country"),
    lti.Condition(lti.Road.iso("A"), 33.3, share=0.3, name="motorway"),
]
loads = [lti.LoadCase(lti.HalfCar(), share=0.7, name="driver"),
         lti.LoadCase(lti.HalfCar(body_mass=850.0, pitch_inertia=1400.0), share=0.3,
                      name="loaded")]
scenario = lti.Scenario(conditions=profile, loads=loads)
table3 = lti.evaluate("S1", scenario)
print(table3)

# %%
# Tuning for the profile
# ----------------------
# :class:`lti.DesignProblem` holds the cases, the objective and the constraints;
# :func:`lti.tune` runs the PSO on it (a small swarm here).
problem = lti.DesignProblem("S1", scenario)
tuned = lti.tune(problem, options=lti.PSOOptions(particles=16, iterations=40), seed=0)
for axle, strut in (("front", tuned.front), ("rear", tuned.rear)):
    print(axle, ", ".join(f"{k}={v:.0f}" for k, v in strut.values))
print("on a bound:", tuned.at_bounds)
best = lti.evaluate(lti.Suspension.of(tuned.front, tuned.rear), scenario)

# %%
fig, ax = plt.subplots(figsize=(7, 3.2), layout="constrained")
labels = [f"{c.load.name}\n{c.condition.name}" for c in table3.cases]
x = range(len(labels))
ax.bar([i - 0.2 for i in x], [c.J for c in table3.cases], 0.4, label="S1, Table 3")
ax.bar([i + 0.2 for i in x], [c.J for c in best.cases], 0.4, label="S1, tuned on the profile")
ax.set_xticks(list(x), labels)
ax.axhline(1.0, color="k", lw=0.8, ls="--")
ax.set_ylim(0.85, 1.02)
ax.set_ylabel("J on the case (S0 = 1)")
ax.legend(loc="lower right")
plt.show()
