"""Walker3D against numbers recorded from the hand-written engine model
(rust/models/walker3d.rs's `Walker3D`, before Walker3D ran on its
description): a stride with its Jacobian, the gait and its eigenvalues, the
heelstrike report, the key points, the angular momenta and the total mass,
of McGeer's walker and of one with a hip mass, a hip spring and damper and
steering damping. The described walker is bit for bit the hand-written one
on the banked form, so the strides and the gait agree to 1e-13 (scaled by
the larger of 1 and the value); the eigenvalues, from NumPy, to 1e-11."""

from __future__ import annotations

import numpy as np

import passivewalk as pw

# recorded with Engine.walker3d on the hand-written Walker3D (rtol = atol = 1e-12)
MCGEER_STRIDE = {
    "state": [
        -0.4138916626215847,
        0.02289046464787283,
        0.287940212705868,
        -0.270127802555864,
        0.03236716663881683,
        0.06014925681250343,
        -0.3596245421005511,
        -0.2520623414112988,
    ],
    "period": 2.6248061626001644,
    "before_impact": [
        0.4138916626215847,
        -0.02289046464787283,
        -0.270127802555864,
        0.287940212705868,
        0.022345325714364733,
        -0.08687913829618935,
        -0.43575627244210485,
        -0.4420662146832898,
    ],
    "jacobian": [
        -0.9800992816222083,
        -0.16676850418918984,
        -2.411213216369907,
        0.8336390778656408,
        -3.511651404144,
        1.2229254486332184,
        -2.7632841524365417,
        1.5607028136905952,
        -0.21198203303588864,
        -6.2114061007552515,
        3.9539797837170223,
        -0.48782848115165534,
        -2.0188761968555777,
        -4.79896779607261,
        4.750635121219102,
        -0.46566641156764815,
        -0.11136300750184536,
        -3.948345286552506,
        0.7629474397291094,
        -0.49326520091139636,
        -1.2110662565447496,
        -3.176806084097774,
        0.8277861479420763,
        -0.1734300677620909,
        -0.05180313246999674,
        -0.7887091947735279,
        2.364828288309325,
        0.13298222697131645,
        -0.33324178409314476,
        -0.4749654720799992,
        2.935883002858186,
        -0.18957014549246032,
        0.15300812765168126,
        4.461231828189206,
        -1.779611414140541,
        -0.046689073596493394,
        0.9603338370290884,
        3.736267751751465,
        -2.3718488074279174,
        0.38820013385810354,
        -0.2912047253992452,
        -7.357245493429137,
        5.052425646172157,
        -0.515069033988091,
        -2.5298018332773786,
        -5.663543086693603,
        6.226092978473823,
        -0.595619496654908,
        -0.06128683628660739,
        -1.7306195407007652,
        1.9741908488695437,
        -0.027248594806768445,
        -0.42235594857041686,
        -1.2560886337182033,
        2.599376632395497,
        -0.30222924164052123,
        -0.050754023390255344,
        -1.5673236070790098,
        1.3868240053876986,
        -0.3830711844669051,
        -0.4499774081514033,
        -1.1363993893590196,
        1.6657278727585554,
        -0.22948580597643628,
    ],
}
MCGEER_GAIT_STATE = [
    -0.413891662621,
    0.022890464647,
    0.287940212706,
    -0.2701278025567051,
    0.032367166639,
    0.060149256811,
    -0.359624542101,
    -0.252062341412,
]
MCGEER_GAIT_PERIOD = 2.6248061625995946
MCGEER_GAIT_STEP_LENGTH = 0.4499637137908706
MCGEER_GAIT_EIGENVALUES = [
    (-4.007678919018952 - 1.7237810331745824j),
    (-4.007678919018952 + 1.7237810331745824j),
    (-0.5895890863049651 + 0j),
    (0.36261129490677124 + 0j),
    (-0.12977529850846536 - 0.1671363291354685j),
    (-0.12977529850846536 + 0.1671363291354685j),
    (-0.12700791246670248 + 0j),
]
SPRUNG_STRIDE_STATE = [
    0.1477818161018498,
    0.0023019858095022832,
    0.23789876974728782,
    -0.23579646471747714,
    0.15377827596325477,
    0.05109527695101545,
    -0.3513033506066316,
    -0.25912117690763353,
]
SPRUNG_STRIDE_PERIOD = 2.3804579386297067
REPORT = (
    [-0.0406128588283581, -0.040924122292632766, 0.3177434000972003],
    0.1275662684335184,
    0.10320652601206655,
    0.07441376288185382,
)
POINTS = [
    0.13466026043976018,
    0.15791199258470476,
    0.9726437995434718,
    0.0,
    0.0,
    0.2999214074260219,
    0.29268300108901335,
    0.2924422738654433,
    0.2999214074260219,
    0.0027615535285525528,
    -0.006286747148017557,
    0.0,
    0.2954445546175659,
    0.2861555267174257,
    0.0,
]
MOMENTA = ([-0.2424478035119934, 0.3559221071138001, 0.03207569199053087], 0.03463108918718075)
SPRUNG_REPORT = (
    [-0.042088360969100555, 0.006301964118352188, 0.29937708438126437],
    0.10799068582111346,
    0.1071833637420764,
    0.08520667952760048,
)
SPRUNG_MOMENTA = (
    [-0.045885038581884884, 0.5473097675589322, 0.0418619204035145],
    0.03605643951232101,
)
SPRUNG_POINTS = [
    0.17302376879947656,
    0.051652812960965674,
    0.9804547601393139,
    0.0,
    0.0,
    0.2999992051295509,
    0.3470011863921074,
    0.09999633190771551,
    0.299999205129551,
    -0.00010168632852030321,
    -0.0006830677332520012,
    0.0,
    0.3468995000635871,
    0.09931326417446351,
    1.1102230246251565e-16,
]
SPRUNG_TOTAL_MASS = 2.3


def close(ours, recorded, tol: float = 1e-13) -> None:
    ours = np.asarray(ours, dtype=float).ravel()
    recorded = np.asarray(recorded, dtype=float)
    assert ours.shape == recorded.shape
    scale = np.maximum(1.0, np.abs(recorded))
    worst = float(np.max(np.abs(ours - recorded) / scale))
    assert worst <= tol, f"scaled difference {worst:.3e}"


def sprung() -> pw.Walker3D:
    return pw.Walker3D.mcgeer(
        hip_mass=0.3, hip_stiffness=0.1, hip_damping=0.02, steering_damping=0.05
    )


def test_mcgeer_stride_and_its_jacobian_are_the_recorded_ones():
    w = pw.Walker3D.mcgeer()
    s = w.stride(w.guess("reference"), 1e-12, 1e-12, jacobian=True)
    assert s.ok
    close(s.state, MCGEER_STRIDE["state"])
    close([s.period], [MCGEER_STRIDE["period"]])
    close(s.before_impact, MCGEER_STRIDE["before_impact"])
    close(s.jacobian, MCGEER_STRIDE["jacobian"])


def test_mcgeer_gait_is_the_recorded_one():
    g = pw.find_gait(pw.Walker3D.mcgeer(), "reference")
    close(g.state, MCGEER_GAIT_STATE)
    close([g.period, g.step_length], [MCGEER_GAIT_PERIOD, MCGEER_GAIT_STEP_LENGTH])
    ev = sorted(g.section_eigenvalues, key=lambda e: (-abs(e), e.imag))
    assert len(ev) == len(MCGEER_GAIT_EIGENVALUES)
    for a, b in zip(ev, MCGEER_GAIT_EIGENVALUES, strict=True):
        assert abs(a - b) < 1e-11 * max(1.0, abs(b)), (a, b)


def test_a_sprung_walkers_stride_is_the_recorded_one():
    w = sprung()
    s = w.stride(pw.Walker3D.mcgeer().guess("reference"), 1e-12, 1e-12)
    assert s.ok
    close(s.state, SPRUNG_STRIDE_STATE)
    close([s.period], [SPRUNG_STRIDE_PERIOD])


def test_heelstrike_reports_points_and_momenta_are_the_recorded_ones():
    w = pw.Walker3D.mcgeer()
    x0 = w.guess("reference")
    before = w.stride(x0, 1e-12, 1e-12).before_impact
    for walker, b, report, points, momenta, about in (
        (w, before, REPORT, POINTS, MOMENTA, [0.1, 0.2, 0.0]),
        (
            sprung(),
            sprung().stride(x0, 1e-12, 1e-12).before_impact,
            SPRUNG_REPORT,
            SPRUNG_POINTS,
            SPRUNG_MOMENTA,
            [-0.3, 0.1, 0.05],
        ),
    ):
        r = walker.heelstrike_report(b)
        close(r.impulse, report[0])
        close([r.takeoff_speed, r.kinetic_before, r.kinetic_after], report[1:])
        assert r.stance_knee_impulse is None and r.swing_knee_impulse is None
        close(walker.points(b), points)
        whole, swing = walker.angular_momenta(b, about)
        close(whole, momenta[0])
        close([swing], [momenta[1]])
    assert w.total_mass() == 2.0
    assert abs(sprung().total_mass() - SPRUNG_TOTAL_MASS) < 1e-15
