"""3-D walker: a sampled search for stable gaits (beyond the thesis)

`pw.search_stable_gaits` samples parameter sets of McGeer's 3-D walker with
a hip spring (a Latin hypercube over six parameters), finds each one's gait
by continuation from the reference gait, keeps its eigenvalues, and refines
the best two by the gradient search. A small run here (48 samples); the
command in docs/stability-3d.md runs a large one on a cluster. Then the
stable gait that large run found: a perturbation of it decays under the
full nonlinear stride map, and the gait drawn on the slope.
"""

import passivewalk as pw
from passivewalk.plotting import plot_stable_gait_search

walker = pw.Walker3D.mcgeer(hip_stiffness=0.1)
gait = pw.find_gait(walker, "reference")
ranges = {
    "leg.com": (0.3, 0.45),
    "leg.com_forward": (-0.01, 0.01),
    "leg.com_outward": (-0.01, 0.04),
    "hip_stiffness": (0.0, 0.5),
    "hip_mass": (0.0, 1.0),
    "leg.mass": (0.7, 1.5),
}
search = pw.search_stable_gaits(walker, gait, ranges, 48, seed=0, refine=2, refine_iter=4)
print(search.report())
plot_stable_gait_search(search, params=(3, 2))

# the stable gait that a larger search (512 samples, docs/stability-3d.md)
# found, parameters rounded: a perturbation decays under the nonlinear map
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from passivewalk.plotting import plot_strobe_3d  # noqa: E402

stable = pw.Walker3D.mcgeer(hip_stiffness=0.68).replace(
    **{
        "leg.com": 0.416,
        "leg.com_forward": -0.005,
        "leg.com_outward": 0.024,
        "hip_mass": 1.2,
        "leg.mass": 3.0,
    }
)
g = pw.find_gait(stable, [-0.6467, 0.01715, 0.2584, -0.2436, 0.125, -0.0782, -0.3462, -0.1787])
print("stable gait:", g)
rng = np.random.default_rng(3)
x = stable.lift(stable.project(g.state) + 1e-4 * rng.standard_normal(7))
dist = [float(np.max(np.abs(x - g.state)))]
for _ in range(150):
    x = stable.stride(x).state
    dist.append(float(np.max(np.abs(x - g.state))))
fig, ax = plt.subplots(figsize=(6, 3.2))
ax.semilogy(dist, label="distance from the gait")
n = np.arange(len(dist))
ax.semilogy(n, dist[0] * g.max_abs_eigenvalue**n, "--", label=r"max $|\lambda|^n$")
ax.set_xlabel("stride")
ax.set_ylabel("max |x - x*|")
ax.set_title("a stable 3-D gait: a 1e-4 perturbation decays", fontsize=10)
ax.legend(fontsize=8)
plot_strobe_3d(stable.simulate(g.state, steps=3, dt=0.05), frames=9)
