"""Scaling transitions with foot mass (thesis figs. 4.5, 4.11)

With feet of mass beta > 0 the point-foot walker's short gait has step
length ~ slope at the smallest slopes and ~ slope^(1/3), the simplest
walker's law, above a critical slope that grows like beta^1.5. The local
log-log exponent of step length crosses 2/3 at the computed transition; the
dotted lines balance the two laws.
"""

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
for k, beta in enumerate((0.005, 0.01, 0.02)):
    c = pw.foot_mass_crossover(beta)
    print(c)
    left.loglog(c.slopes, c.step_length, "o-", ms=3, color=f"C{k}", label=f"beta = {beta}")
    mids = np.sqrt(c.slopes[1:] * c.slopes[:-1])
    right.semilogx(mids, c.local_exponent, "-", color=f"C{k}", label=f"beta = {beta}")
    right.axvline(c.computed, color=f"C{k}", ls=":", lw=1)
right.axhline(1.0, color="0.6", lw=0.8)
right.axhline(1 / 3, color="0.6", lw=0.8)
for ax in (left, right):
    ax.set_xlabel("slope [rad]")
    ax.legend(fontsize=8)
left.set_ylabel("step length [l]")
right.set_ylabel("local exponent d log(length) / d log(slope)")
left.set_title("point-foot walkers with foot mass: short gait")
right.set_title("from ~slope (exponent 1) to ~slope^(1/3)")
