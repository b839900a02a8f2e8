"""3-D walker: the planar gait leaves the plane (thesis ch. 5)

The straight-legged walker with disk feet (R = 0.3, slope 0.032): its planar
gait is a 3-D gait at zero hip spacing, unstable out of the plane. Continuing
in hip spacing gives 3-D gaits, with heading and bank growing with h. Then
McGeer's walker at h = 0.15 (the thesis's fig. 5.10 leg), its gait drawn on
the slope, and the largest eigenvalue modulus against a hip spring's
stiffness: the spring helps, but not enough.
"""

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw
from passivewalk.plotting import plot_angles_3d, plot_strobe_3d

planar = pw.Walker2D.straight(0.032, pw.Segment(1.0, 0.326, 1.0, 0.37, 0.0), foot_radius=0.3)
flat = pw.find_gait(planar, [0.3, -0.3, -0.4, -0.3])
w3 = pw.Walker3D.from_planar(planar, radii=(0.33, 0.06))
q, qs, r1, r2 = flat.state
g3 = pw.find_gait(w3, [0, 0, q, qs, 0, 0, r1, r2])
print("planar eigenvalues      ", np.round(flat.section_eigenvalues, 4))
print("3-D eigenvalues at h = 0", np.round(g3.section_eigenvalues, 4))

branch = pw.continuation(w3, g3, "hip_spacing", stop=0.145, max_points=120)
h = np.asarray(branch.values)
states = np.asarray(branch.states)
maxeig = [float(np.max(np.abs(e))) for e in branch.eigenvalues]
fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
a.plot(h, states[:, 0], label="heading")
a.plot(h, states[:, 1], label="bank")
a.plot(h, states[:, 2], label="stance pitch")
a.set_ylabel("rad")
a.legend(fontsize=8)
a.set_title("3-D gaits continued from the planar gait in hip spacing")
b.semilogy(h, maxeig)
b.axhline(1.0, color="k", lw=0.8, ls="--")
b.set_xlabel("hip spacing h (leg lengths)")
b.set_ylabel("largest |eigenvalue|")

mcgeer = pw.Walker3D.mcgeer()
gait = pw.find_gait(mcgeer, "reference")
print("McGeer's walker, h = 0.15: period", round(gait.period, 5))
print("section eigenvalues", np.round(gait.section_eigenvalues, 4))
traj = mcgeer.simulate(gait.state, steps=3, dt=0.05)
plot_strobe_3d(traj, frames=9)
fig, ax = plt.subplots(figsize=(7, 3.2))
plot_angles_3d(traj, ax=ax)

ks = [0.0, 0.05, 0.1, 0.2, 0.35, 0.5]
mods = []
g = gait
for k in ks:
    g = pw.find_gait(mcgeer.replace(hip_stiffness=k), g.state)
    mods.append(g.max_abs_eigenvalue)
print(
    "largest |eigenvalue| with a hip spring:",
    {k: round(float(m), 3) for k, m in zip(ks, mods, strict=True)},
)
fig, ax = plt.subplots(figsize=(6, 3.2))
ax.plot(ks, mods, "o-")
ax.axhline(1.0, color="k", lw=0.8, ls="--")
ax.set_xlabel("hip spring stiffness k")
ax.set_ylabel("largest |eigenvalue|")
ax.set_title("McGeer's 3-D walker: a hip spring improves stability somewhat")
