"""Tuned walkers' gait families (thesis figs. 4.9, 4.13)

A tuned point-foot walker (foot mass ratio beta = 0.01, the legs' centres of
mass on the hip-to-foot line) keeps both gaits down to slope 1e-5: the long
gait's step length goes like slope^(1/3), the short gait's like slope. On
linear axes the two families look alike; on log-log axes their power laws
separate.
"""

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw

slopes = np.geomspace(0.009, 1e-5, 25)
families = {
    name: pw.gait_family(lambda s: pw.Walker2D.point_foot(0.01, s), name, slopes)
    for name in ("long", "short")
}
fig, (lin, log) = plt.subplots(1, 2, figsize=(11, 4))
for k, (name, gaits) in enumerate(families.items()):
    length = np.array([g.step_length for g in gaits])
    fit = pw.power_law_fit(slopes[-8:], length[-8:])
    print(f"{name}: step length ~ slope^{fit.exponent:.3f} below slope 1e-4")
    for ax in (lin, log):
        ax.plot(slopes, length, "o-", ms=3, color=f"C{k}", label=f"{name} gait")
    log.plot(slopes[-8:], fit(slopes[-8:]), "k:", lw=1)
    log.annotate(
        f"slope^{fit.exponent:.2f}",
        (slopes[-4], length[-4]),
        textcoords="offset points",
        xytext=(8, -12 if k else 6),
        fontsize=8,
    )
log.set_xscale("log")
log.set_yscale("log")
for ax in (lin, log):
    ax.set_xlabel("slope [rad]")
    ax.set_ylabel("step length [l]")
    ax.legend(fontsize=8)
lin.set_title("point-foot walker, beta = 0.01: linear axes")
log.set_title("the same families on log-log axes")
