"""
Pareto front of a layout
========================

Comfort and road holding pull against each other. :func:`lti.pareto.pareto` traces the
front of one layout for two (or three) outputs by an epsilon-constraint sweep of the PSO:
every point is a PSO optimum, and the hypervolume is exact, in units of S0's values. A
small swarm and few points keep this page fast; ``halfcar pareto`` uses more.
"""

import matplotlib.pyplot as plt

import lti

front = lti.pareto("S1", ["body_acc", "tire_load_max"], lti.Scenario(road="A", speed=10.0),
                   points=6, options=lti.PSOOptions(particles=16, iterations=40), seed=0)
print(front)  # the text of `halfcar pareto`; front.to_dict() is its --json

# %%
# ``front.F`` holds the objectives of the front's designs (SI), ``front.marks`` those of
# the paper's Table 3 designs (S0, and S1 itself), ``front.design(i)`` the i-th design.
s0, s1 = front.marks["S0 (Table 3)"], front.marks["S1 (Table 3)"]
fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
ax.plot(front.F[:, 0], front.F[:, 1], "o-", label="S1 front (tuned)")
ax.plot(*s0, "ks", label="S0, Table 3")
ax.plot(*s1, "k^", label="S1, Table 3")
ax.set_xlabel("body_acc RMS, m/s^2")
ax.set_ylabel("tire_load_max RMS, N")
ax.set_title("Layout S1 on grade A at 10 m/s")
ax.legend()
plt.show()
