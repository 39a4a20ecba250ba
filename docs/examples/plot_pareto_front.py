"""
Pareto front of a layout
========================

Comfort and road holding pull against each other. :func:`lti.pareto_front` traces the
front of one layout for two (or three) outputs by an epsilon-constraint sweep of the PSO:
every point is a PSO optimum, and the hypervolume is exact, in units of S0's values. A
small swarm and few points keep this page fast; ``halfcar pareto`` uses more.
"""

import matplotlib.pyplot as plt

import lti

front = lti.pareto_front(
    "S1", ["body_acc", "tire_load_max"], road="A", speed=10.0,
    points=6, options=lti.PSOOptions(particles=16, iterations=40), seed=0,
)
print(f"{len(front.F)} non-dominated designs, hypervolume {front.hypervolume:.4f}")
s0 = lti.evaluate("S0", lti.Scenario(road="A", speed=10.0)).values
s1 = lti.evaluate("S1", lti.Scenario(road="A", speed=10.0)).values

# %%
fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
ax.plot(front.F[:, 0], front.F[:, 1], "o-", label="S1 front (tuned)")
ax.plot(s0["body_acc"], s0["tire_load_max"], "ks", label="S0, Table 3")
ax.plot(s1["body_acc"], s1["tire_load_max"], "k^", label="S1, Table 3")
ax.set_xlabel("body_acc RMS, m/s^2")
ax.set_ylabel("tire_load_max RMS, N")
ax.set_title("Layout S1 on grade A at 10 m/s")
ax.legend()
plt.show()
