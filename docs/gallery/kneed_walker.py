"""The kneed walker's gait family and eigenvalue locus (thesis figs. 4.6, 4.12)

McGeer's nominal kneed walker (round feet, knees that lock at kneestrike),
continued in slope from its gait at 0.0456. Where every eigenvalue lies
inside the unit circle the gait is stable; the locus shows the eigenvalues
leaving through -1 (a period doubling) at the steep end.
"""

import matplotlib.pyplot as plt

import passivewalk as pw
from passivewalk.plotting import describe_model, plot_branch, plot_eigenvalue_locus

walker = pw.Walker2D.mcgeer_kneed()
gait = pw.find_gait(walker, "reference")
up = pw.continuation(walker, gait, "slope", stop=0.075, step=0.01)
down = pw.continuation(walker, gait, "slope", stop=0.012, step=0.01)
print(up, down, sep="\n")

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
for b in (down, up):
    plot_branch(b, ax=left, quantity="max_eigenvalue", color="C0")
handles, _ = left.get_legend_handles_labels()
left.legend(handles[:2], ["stable", "unstable"], fontsize=8)
left.set_title("McGeer's kneed walker: largest eigenvalue modulus")
plot_eigenvalue_locus([down, up], ax=right, title="eigenvalue locus, coloured by slope")
fig.suptitle(describe_model(walker), fontsize=10)
