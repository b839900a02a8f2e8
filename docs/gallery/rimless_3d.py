"""3-D rimless wheel: stability of steady rolling against spokes and slope

The rimless wheel of Coleman, Chatterjee and Ruina (1997) as a description
(`pw.rimless_wheel_3d`, `examples/walkers/rimless_3d.toml`): a flat wheel
(gyration 0.6 about the axle) pivoting on its spokes' tips. Straight
downhill it rolls as the planar `pw.RimlessWheel`; its lean and heading
modes decide its stability. One eigenvalue is 1 (it rolls steadily at any
heading: a family); the largest other |eigenvalue| is drawn against the
slope for several numbers of spokes, the unit line marked. As the paper
reports: stable above a least slope, which falls as spokes are added; and
neutral (|lambda| -> 1) as the spokes become a disk. Last, a strobe of the
wheel rolling steadily across the slope, another gait of the family.
"""

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw
from passivewalk.plotting3d import plot_strobe_3d


def lateral(gait: pw.Gait) -> float:
    """The largest |eigenvalue| but the heading family's 1."""
    ev = np.asarray(gait.eigenvalues)
    return float(np.max(np.abs(np.delete(ev, np.argmin(np.abs(ev - 1.0))))))


slopes = np.geomspace(0.02, 0.5, 25)
fig, ax = plt.subplots(figsize=(6.5, 4))
print("spokes  least stable slope  |lambda| at slope 0.3")
for n in (6, 8, 12, 20, 40):
    z = []
    for s in slopes:
        try:
            z.append(lateral(pw.find_gait(pw.rimless_wheel_3d(n, s, 0.6))))
        except pw.GaitNotFound:  # too little energy to lift the hub over a spoke
            z.append(np.nan)
    z = np.array(z)
    ax.plot(slopes, z, "o-", ms=3, label=f"{n} spokes")
    stable = slopes[np.isfinite(z) & (z < 1.0)]
    at = lateral(pw.find_gait(pw.rimless_wheel_3d(n, 0.3, 0.6)))
    print(f"{n:6d}  {stable.min() if len(stable) else np.nan:18.3f}  {at:.4f}")
ax.axhline(1.0, color="0.3", lw=0.8, ls="--")
ax.set(
    xscale="log",
    yscale="log",
    xlabel="slope (rad)",
    ylabel="largest lateral |eigenvalue|",
    title="3-D rimless wheel, steady rolling downhill",
)
ax.legend()
fig.tight_layout()

# one of the family: from a guess turned across the slope, a steady rolling at
# a heading, the wheel's plane vertical (banked against the slope's tilt)

wheel = pw.rimless_wheel_3d(8, 0.2, 0.6)
across = pw.find_gait(wheel, guess=[0.3, 0.0, 0.0, 0.0, -0.6])
heading, bank = wheel.project(across.state)[:2]
print(f"rolling across the slope: heading {heading:.4f}, bank {bank:.4f} rad")
walk = wheel.simulate(across.state, steps=4, dt=0.05)
ax = plot_strobe_3d(walk, frames=6)
ax.figure.tight_layout()
