"""Period doubling to chaos (thesis figs. 3.6-3.7, 3.12-3.14)

The long-period gait loses stability at slope 0.0150884 through an
eigenvalue -1; continuation switches onto the period-2, 4 and 8 branches
born at each doubling. The brute-force bifurcation diagram iterates the
stride map at 2,000 slopes; at slope 0.0189 the walk is chaotic, on a
strange attractor of box-counting dimension about 1.2 (30,000 section
points).
"""

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw
from passivewalk.plotting import (
    plot_bifurcation_diagram,
    plot_box_counting,
    plot_branch,
    plot_poincare_section,
)

walker = pw.Simplest(slope=0.009)
branches = [pw.continuation(walker, pw.find_gait(walker, "long"), "slope", stop=0.0185)]
while branches[-1].period_doublings and branches[-1].strides < 8:
    b = branches[-1]
    branches.append(b.switch(b.period_doublings[0], stop=0.0185))
for b in branches:
    print(f"period {b.strides}: doubling at slope", [f"{p.value:.7f}" for p in b.period_doublings])

# fig. 3.6: the branches of the cascade
fig, ax = plt.subplots(figsize=(8, 4.5))
for b in branches:
    plot_branch(b, ax=ax)
ax.set_xlim(0.0145, 0.0186)
ax.set_ylim(0.17, 0.25)
ax.set_title("simplest walker: period 1, 2, 4 and 8 branches (stable solid)")

# fig. 3.7: the brute-force diagram
d = pw.bifurcation_diagram(walker, "slope", np.linspace(0.014, 0.0192, 2000))
fig, ax = plt.subplots(figsize=(8, 4.5))
plot_bifurcation_diagram(
    d, ax=ax, title="simplest walker: stance angle after heelstrike, 200 strides per slope"
)

# figs. 3.12-3.14: the attractor at slope 0.0189 and its dimension
chaotic = pw.Simplest(0.0189)
start = pw.find_gait(pw.Simplest(0.0185), "long").state
sec = pw.poincare_section(chaotic, start, 30000, transient=500)
dim = pw.box_counting_dimension(sec)
ly = pw.lyapunov_exponent(chaotic, sec.states[-1], 2000)
print(sec, dim, f"largest Lyapunov exponent {ly.largest:+.3f} per stride", sep="\n")
fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
plot_poincare_section(sec, ax=left, title="simplest walker, slope 0.0189: 30,000 section points")
plot_box_counting(dim, ax=right, title=f"box counting: dimension {dim.dimension:.3f}")
