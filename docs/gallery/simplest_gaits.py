"""Simplest walker: the two gait cycles (thesis figs. 3.2-3.4)

The long- and short-period gaits at slope 0.009: leg angles over one step,
a strobe of the long step going down the slope, and both families of gaits
followed by continuation from slope 1e-4 to where the long gait loses
stability and beyond.
"""

import matplotlib.pyplot as plt

import passivewalk as pw
from passivewalk.plotting import describe_model, plot_angles, plot_branch, plot_strobe

walker = pw.Simplest(slope=0.009)
gaits = {name: pw.find_gait(walker, name) for name in ("long", "short")}
for name, g in gaits.items():
    print(
        f"{name:5s} gait: theta* = {g.state[0]:.9f}, period {g.period:.7f}, max|lambda| {g.max_abs_eigenvalue:.5f}"
    )

# fig. 3.2: leg angles over one step of each gait
fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
for ax, (name, g) in zip(axes, gaits.items(), strict=True):
    plot_angles(
        walker.simulate(g.state, steps=1, dt=0.01),
        ax=ax,
        title=f"{describe_model(walker)}: {name}-period gait",
    )

# a strobe of one step of the long gait
fig, ax = plt.subplots(figsize=(9, 3))
plot_strobe(
    walker.simulate(gaits["long"].state, steps=1, dt=0.01),
    ax=ax,
    frames=9,
    title=f"{describe_model(walker)}: one step of the long-period gait",
)

# figs. 3.3-3.4: both families against slope, stance angle and stability
fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
for name, g in gaits.items():
    for stop in (1e-4, 0.0185):
        b = pw.continuation(walker, g, "slope", stop=stop)
        plot_branch(b, ax=top, color="C0" if name == "long" else "C1")
        plot_branch(b, ax=bottom, quantity="max_eigenvalue", color="C0" if name == "long" else "C1")
top.set_title("simplest walker: long (blue) and short (orange) gait families")
bottom.set_xscale("log")
handles, labels = top.get_legend_handles_labels()
top.legend(handles[:2], ["stable", "unstable"], fontsize=8)
bottom.legend(handles[:2], ["stable", "unstable"], fontsize=8)
