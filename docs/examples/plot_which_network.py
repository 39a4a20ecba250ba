"""
Which network is best?
======================

First the paper's five layouts with their Table 3 values, scored by J of eq (24) (S0 = 1,
lower is better) on grade A at 10 m/s. Then a tiny catalogue: every series-parallel
network of at most one spring, one damper and one inerter, each tuned by PSO and ranked.
The full catalogue (84 networks by default) is ``halfcar catalogue`` or ``make
catalogue``; here the swarm is small so that the page builds in seconds.
"""

import matplotlib.pyplot as plt

import lti

presets = ["S0", "S1", "S2", "S3", "S3b"]
J = [lti.evaluate(name, lti.Scenario(road="A", speed=10.0)).J for name in presets]
for name, j in zip(presets, J):
    print(f"{name:4s} {lti.LAYOUTS[name].network.expression:22s} J = {j:.4f}")

# %%
# A tiny catalogue
# ----------------
# :func:`lti.enumerate_networks` lists the networks and prunes the ones that cannot work
# (no static stiffness, no damper, unstable, or equal to another up to renaming);
# :func:`lti.search` tunes each one with the paper's bounds per element kind.
catalogue = lti.enumerate_networks(1, 1, 1, max_elements=3)
print(catalogue.expressions)
result = lti.search(
    catalogue,
    objective_kwargs={"road": "A", "speed": 10.0},
    options=lti.PSOOptions(particles=20, iterations=80),
    restarts=2,
    max_restarts=2,
    workers=1,
)
for row in result.rows:
    front = ", ".join(f"{k}={v:.0f}" for k, v in dict(row.front).items())
    print(f"{row.network:14s} J = {row.J:.4f}  front {front}")

# %%
# On these three networks this small swarm reaches the J of ``halfcar catalogue``'s
# defaults (40 particles x 200 iterations, 3 to 6 runs per network; compare
# ``halfcar catalogue --springs 1 --dampers 1 --inerters 1 --max-elements 3`` in the user
# guide). Use the defaults on larger networks; ``reports/catalogue.md`` has the ranking of
# all 84 default networks. With the paper's bounds the tuned ``k | c`` beats the tuned
# ``k | (b - c)``: its inerter ends on its 800 kg bound and the spring on its 10 kN/m one.

# %%
fig, ax = plt.subplots(figsize=(7, 3.2), layout="constrained")
labels = presets + [f"tuned\n{row.network}" for row in result.rows]
values = J + [row.J for row in result.rows]
ax.bar(labels, values, color=["C0"] * len(presets) + ["C1"] * len(result.rows))
ax.axhline(1.0, color="k", lw=0.8, ls="--")
# S3 read as all in series (b - k2 - c) with Table 3's values is far off the scale
top = 1.3
ax.set_ylim(0.8, top)
for i, v in enumerate(values):
    if v > top:
        ax.annotate(f"J = {v:.1f}", (i, top), xytext=(0, -14), textcoords="offset points",
                    ha="center", color="white", fontsize=8)
ax.set_ylabel("J (S0 = 1)")
ax.set_title("Grade A, 10 m/s: Table 3 values (blue), tuned networks (orange)")
plt.show()
