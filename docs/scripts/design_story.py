"""The design story of thesis section 2.13 / Table 2.1, rebuilt on our reading
of Garcia's physical walker at slope 0.036: from a kneed walker that does not
work to the final one, changing the thigh's mass distribution one step at a
time and following the gait through each change (pw.design.redesign).

Run: python docs/scripts/design_story.py  (a few seconds; prints the table of
docs/kneed-walkers.md and the period doubling in thigh mass)
"""

from __future__ import annotations

import passivewalk as pw

GAIT_036 = [0.153383231, -0.347383231, -1.0725167686, -0.7058003661]
# a thigh of 1.6 kg with its centre of mass at mid-length and the gyration of
# a uniform bar (0.35 / sqrt(12)): the "original" that does not work
ORIGINAL = {"thigh.mass": 1.6, "thigh.com": 0.175, "thigh.gyration": 0.101}
STAGES = [
    ("thigh mass up to the hip", {"thigh.com": 0.091}),
    ("thigh inertia", {"thigh.gyration": 0.099}),
    ("heavier thigh (final)", {"thigh.mass": 2.345}),
]


def main() -> None:
    final = pw.Walker2D.garcia_physical()
    g = pw.find_gait(final, GAIT_036)
    # the original's gait, followed back from the final walker's
    orig = pw.design.redesign(final, g, [("original", ORIGINAL)], substeps=12)[-1]
    stages = pw.design.redesign(orig.model, orig.gait, STAGES, substeps=10)
    print(
        "| stage | m_t | r_t | c_t | max eig | min cl (m) | min k trq (N m) | hstr imp (N m s) | works |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for i, st in enumerate(stages):
        t = st.model.params["thigh"]
        c = st.characteristics
        label = "original" if i == 0 else st.label
        print(
            f"| {label} | {t.mass:.3f} | {t.gyration:.3f} | {t.com:.3f} | {c['max_eig']:.3f} "
            f"| {c['min_foot_clearance']:.4f} | {c['min_knee_torque']:.3f} "
            f"| {c['heelstrike_knee_impulse']:.4f} | {'yes' if c['works'] else 'no'} |"
        )
    b = pw.continuation(
        final, g, "thigh.mass", stop=1.6, step=0.05, max_step=0.1, rtol=1e-10, atol=1e-10, tol=1e-9
    )
    for p in b.period_doublings:
        print(f"period doubling at thigh.mass = {p.value:.6f} kg")


if __name__ == "__main__":
    main()
