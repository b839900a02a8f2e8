"""3-D walker: a sampled search for stable gaits (beyond the thesis)

`pw.search_stable_gaits` samples parameter sets of McGeer's 3-D walker with
a hip spring (a Latin hypercube over six parameters), finds each one's gait
by continuation from the reference gait, keeps its eigenvalues, and refines
the best two by the gradient search. A small run here (48 samples); the
command in docs/stability-3d.md runs a large one on a cluster.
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
