"""3-D walker: a gradient search on the largest eigenvalue (thesis fig. 5.10)

From McGeer's 3-D walker with a hip spring (`Walker3D.mcgeer(hip_stiffness=0.1)`),
`pw.optimize_stability` lowers the largest eigenvalue modulus over six
parameters: the leg's centre of mass in its three directions, the hip
spring's stiffness, the hip mass and the leg mass (with the leg's inertia
held, the leg mass sets its radii of gyration). Every iterate is a converged
gait; steps whose Newton problem has cond(J - I) above `max_condition` are
refused (the thesis's conditioning wall, fig. 5.9), shown by a second search
with a low limit. See docs/stability-3d.md.
"""

import numpy as np

import passivewalk as pw
from passivewalk.plotting import plot_optimization

walker = pw.Walker3D.mcgeer(hip_stiffness=0.1)
gait = pw.find_gait(walker, "reference")
six = ["leg.com", "leg.com_forward", "leg.com_outward", "hip_stiffness", "hip_mass", "leg.mass"]
bounds = {
    "leg.com": (0.2, 0.6),
    "leg.com_forward": (-0.05, 0.05),
    "leg.com_outward": (-0.05, 0.05),
    "hip_stiffness": (0.0, 1.0),
    "hip_mass": (0.0, 2.0),
    "leg.mass": (0.5, 2.0),
}
result = pw.optimize_stability(walker, gait, six, bounds=bounds, max_iter=12)
print(result)
print("eigenvalues there:", np.round(result.gait.section_eigenvalues, 4))
print("condition numbers:", np.round(result.history["condition"], 1))
plot_optimization(result)

wall = pw.optimize_stability(walker, gait, six, bounds=bounds, max_condition=100.0, max_iter=12)
print(wall)
plot_optimization(wall, title="the same search with max_condition = 100: the conditioning wall")
