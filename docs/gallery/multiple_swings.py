"""Multiple-swing gaits (thesis figs. 3.8-3.9)

At very small slopes the swing leg can swing forward, back and forward again
before heelstrike. ``swings=2`` counts heelstrike at the second crossing of
the heelstrike surface; the gait found at slope 1e-5 has a step period of
about 3 pi.
"""

import matplotlib.pyplot as plt

import passivewalk as pw
from passivewalk.plotting import describe_model, plot_angles, plot_strobe

one = pw.find_gait(pw.Simplest(1e-5), "long")
two = pw.find_gait(pw.Simplest(1e-5), "short", swings=2)
print("one swing :", one)
print("two swings:", two)

fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
for ax, g in zip(axes, (one, two), strict=True):
    traj = g.model.simulate(g.state, steps=1, dt=0.01)
    plot_angles(traj, ax=ax, title=f"{describe_model(g.model)}: period {g.period:.4f}")

fig, ax = plt.subplots(figsize=(9, 3))
plot_strobe(
    two.model.simulate(two.state, steps=1, dt=0.01),
    ax=ax,
    frames=14,
    title=f"{describe_model(two.model)}: one step",
)
ax.set_ylim(0.9, 1.05)
