"""3-D walker: eigenvalues over the walker's parameters (thesis figs. 5.5-5.8)

One-parameter stability studies of McGeer's 3-D walker
(`Walker3D.mcgeer()`: h = 0.15, slope 0.032, R = 0.3, the thesis's fig. 5.10
leg) along its gait family in each of nine parameters: the eigenvalue moduli
(z1, z2 the largest two; every other modulus grey) above, the stability
ratio z1 / z2 below, the unit line marked. Then the planar gait of the same
straight-legged walker, followed into 3-D in hip spacing. See
docs/stability-3d.md for what the thesis concluded and how ours compares.
"""

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw
from passivewalk.plotting import plot_parameter_study

walker = pw.Walker3D.mcgeer()
gait = pw.find_gait(walker, "reference")
print("McGeer's walker: max |lambda| =", round(gait.max_abs_eigenvalue, 4))

# (parameter, values on both sides as a grid, or a stop for continuation)
groups = {
    "geometry: slope, hip spacing, foot radius": [
        ("slope", np.linspace(0.005, 0.08, 31)),
        ("hip_spacing", np.linspace(0.0, 0.2, 31)),
        ("foot_radius", np.linspace(0.0, 0.5, 31)),
    ],
    "the leg's centre of mass: down the leg, forward, outward": [
        ("leg.com", np.linspace(0.3, 0.45, 31)),
        ("leg.com_forward", 0.03),
        ("leg.com_outward", np.linspace(-0.03, 0.05, 31)),
    ],
    "springs and dampers: hip spring, hip damper, steering damper": [
        ("hip_stiffness", 0.5),
        ("hip_damping", 0.05),
        ("steering_damping", 0.05),
    ],
}
summary = {}
for title, studies in groups.items():
    fig, axes = plt.subplots(2, 3, figsize=(13, 5.5), sharex="col")
    for j, (param, spec) in enumerate(studies):
        # a number: continuation to it (folds located); an array: those values
        s = pw.parameter_study(walker, gait, param, spec, max_points=60)
        plot_parameter_study(s, axes=(axes[0, j], axes[1, j]), title=param, legend=j == 0)
        axes[0, j].set_yscale("log")
        ok = np.isfinite(s.z1)
        i = int(np.nanargmin(s.z1))
        summary[param] = (float(s.values[i]), float(s.z1[i]))
        print(
            f"{param:17s} z1 from {np.nanmin(s.z1):.3f} to {np.nanmax(s.z1):.3f}"
            f" (least at {s.values[i]:.4g}), folds at {[round(f.value, 5) for f in s.folds]},"
            f" {ok.sum()} gaits, stable: {int(s.stable.sum())}"
        )
    fig.suptitle(f"McGeer's 3-D walker, {title}", fontsize=11)
    fig.tight_layout()

# the planar gait in 3-D, followed out of the plane in hip spacing
planar = pw.Walker2D.straight(0.032, pw.Segment(1.0, 0.326, 1.0, 0.37, 0.0), foot_radius=0.3)
flat = pw.find_gait(planar, [0.3, -0.3, -0.4, -0.3])
w3 = pw.Walker3D.from_planar(planar, radii=(0.33, 0.06))
q, qs, r1, r2 = flat.state
g3 = pw.find_gait(w3, [0, 0, q, qs, 0, 0, r1, r2])
print(
    "planar gait: stable in the plane",
    flat.stable,
    "max |lambda|",
    round(flat.max_abs_eigenvalue, 3),
)
print("the same gait in 3-D: max |lambda|", round(g3.max_abs_eigenvalue, 3))
s = pw.parameter_study(w3, g3, "hip_spacing", 0.14, step=0.005, max_points=40)
top, bottom = plot_parameter_study(s)
top.set_yscale("log")
top.set_title(
    "planar gait (h = 0) followed into 3-D in hip spacing: unstable throughout", fontsize=10
)
