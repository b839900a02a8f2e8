"""The general planar walker (linked rigid bodies) against published numbers,
limits between models, and conservation laws."""

import math

import differences
import numpy as np
import pytest

import passivewalk as pw
from passivewalk.planar import DEG

# Goswami, Thuilot & Espiau: angles from the vertical; ours from the slope normal (+ slope)
GOSWAMI = dict(
    stance=0.21867,
    swing=-0.32339,
    stance_rate=-1.09238,
    swing_rate=-0.37737,
    period=0.73435,
    eig=[-0.19973 + 0.54448j, -0.19973 - 0.54448j, 0.13157],
)


@pytest.fixture(scope="module")
def compass():
    w = pw.Walker2D.compass_goswami(3 * DEG)
    return w, pw.find_gait(w, "reference")


@pytest.fixture(scope="module")
def mcgeer():
    w = pw.Walker2D.mcgeer_kneed()
    return w, pw.find_gait(w, MCGEER_GAIT)


# our converged McGeer nominal kneed gait (foot_offset 0.04), pinned
MCGEER_GAIT = [0.311762341, -0.411679133, -0.367128844, -0.174536353]


def test_compass_gait_matches_goswami(compass):
    w, g = compass
    s = w.slope
    assert abs(g.state[0] - (GOSWAMI["stance"] + s)) < 1e-4
    assert abs(g.state[1] - (GOSWAMI["swing"] + s)) < 1e-4
    assert abs(g.state[2] - GOSWAMI["stance_rate"]) < 1e-4
    assert abs(g.state[3] - GOSWAMI["swing_rate"]) < 1e-4
    assert abs(g.period - GOSWAMI["period"]) < 1e-4
    np.testing.assert_allclose(g.section_eigenvalues, GOSWAMI["eig"], atol=1e-4)
    assert g.stable


def test_collision_loss_is_the_work_of_gravity(compass, mcgeer):
    for w, g in (compass, mcgeer):
        work = w.total_mass() * w.gravity() * g.step_length * math.sin(w.slope)
        assert g.collision_loss == pytest.approx(work, rel=1e-9)
    # the kneed walker loses energy at kneestrike too
    assert mcgeer[1].kneestrike_loss > 0 and mcgeer[1].heelstrike_loss > 0


def test_point_foot_walker_tends_to_the_simplest_walker():
    sim = pw.find_gait(pw.Simplest(0.009), "long")
    th, thd, ph, phd = sim.state
    mapped = np.array([th, th - ph, thd, thd - phd])
    gaps = []
    for beta in (1e-3, 1e-4, 1e-5):
        g = pw.find_gait(pw.Walker2D.point_foot(beta, 0.009), "long")
        gaps.append(np.max(np.abs(g.state - mapped)))
        np.testing.assert_allclose(
            g.section_eigenvalues[:2], sim.section_eigenvalues, atol=20 * beta
        )
        assert abs(g.period - sim.period) < 60 * beta
    # the gap shrinks linearly with the foot mass
    assert gaps[2] < 2e-6
    np.testing.assert_allclose(np.array(gaps[:-1]) / np.array(gaps[1:]), 10.0, rtol=1e-2)


def test_kneed_walker_with_locked_knees_is_the_straight_walker():
    k = pw.Walker2D.mcgeer_kneed().replace(lock_knees=True)
    s = pw.Walker2D.mcgeer_straight()
    gs = pw.find_gait(s, "long")
    gk = pw.find_gait(k, gs.state)
    np.testing.assert_allclose(gk.state, gs.state, atol=1e-9)
    np.testing.assert_allclose(gk.section_eigenvalues, gs.section_eigenvalues, atol=1e-8)
    assert abs(gk.period - gs.period) < 1e-9


def test_round_feet_tend_to_point_feet(compass):
    w0, g0 = compass
    gaps = []
    for r in (1e-3, 1e-4):
        g = pw.find_gait(w0.replace(foot_radius=r), g0.state)
        gaps.append(np.max(np.abs(g.state - g0.state)))
    assert gaps[1] < 1e-3 and gaps[0] / gaps[1] == pytest.approx(10.0, rel=0.05)


def _events(traj, kind):
    t = traj.event_times[list(traj.event_kinds).index(kind)]
    rows = np.nonzero(traj.times == t)[0]
    return traj.states[rows[0]], traj.states[rows[-1]], int(traj.modes[rows[0]])


def test_energy_is_conserved_in_every_phase_of_the_swing(mcgeer):
    w, g = mcgeer
    traj = w.simulate(g.state, steps=1, rtol=1e-12, atol=1e-12, dt=0.01)
    t_knee = traj.event_times[list(traj.event_kinds).index("kneestrike")]
    t_heel = traj.event_times[list(traj.event_kinds).index("heelstrike")]
    for lo, hi in ((0.0, t_knee), (t_knee, t_heel)):
        rows = np.nonzero((traj.times > lo) & (traj.times < hi))[0]
        e = np.array([w.energy(traj.states[i], int(traj.modes[i])) for i in rows])
        assert rows.size > 50
        assert np.ptp(e) < 1e-10
    assert set(traj.modes.tolist()) >= {1, 2}  # knee free, then locked


def test_angular_momentum_is_conserved_through_kneestrike_and_heelstrike(mcgeer):
    w, g = mcgeer
    traj = w.simulate(g.state, steps=1, rtol=1e-12, atol=1e-12)
    a, b, _ = _events(traj, "kneestrike")
    contact = w.points(a)[3]
    hip = w.points(a)[0]
    la, lb = w.angular_momenta(a, contact), w.angular_momenta(b, contact)
    assert la[0] == pytest.approx(lb[0], abs=1e-12)  # whole walker about the stance contact
    assert w.angular_momenta(a, hip)[1] == pytest.approx(w.angular_momenta(b, hip)[1], abs=1e-12)
    assert abs(lb[1] - la[1]) < 1e-12
    a, b, _ = _events(traj, "heelstrike")
    new_contact_before = w.points(a)[4]
    new_contact_after = w.points(b)[3]
    la = w.angular_momenta(a, new_contact_before)
    lb = w.angular_momenta(b, new_contact_after)
    assert la[0] == pytest.approx(lb[0], abs=1e-12)  # whole walker about the new contact
    assert la[2] == pytest.approx(lb[1], abs=1e-12)  # trailing leg about the hip
    # the kinetic energy drops at both collisions
    assert w.kinetic_energy(b) < w.kinetic_energy(a)


def test_variational_jacobian_through_every_event_matches_differences(mcgeer):
    w, g = mcgeer
    x = g.state + np.array([0.003, -0.002, 0.004, -0.003])
    s = w.stride(x, rtol=1e-12, atol=1e-12, jacobian=True)
    assert [k for _, k in s.events] == ["kneestrike", "heelstrike"]
    fd = differences.stride_jacobian(w, x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s.jacobian, fd, atol=1e-6)
    gf = pw.find_gait(w, g.state, method="fd")
    np.testing.assert_allclose(gf.section_eigenvalues, g.section_eigenvalues, atol=1e-6)


def test_mcgeer_kneed_gait_is_pinned(mcgeer):
    w, g = mcgeer
    np.testing.assert_allclose(g.state, MCGEER_GAIT, atol=1e-8)
    np.testing.assert_allclose(g.section_eigenvalues, [-0.457412, -0.185834, 0.0875959], atol=1e-5)
    assert g.stable
    assert g.min_foot_clearance > 0.009  # the knee bends enough to clear the slope
    # the impulsive knee torques at heelstrike are reported, and flagged when they would unlock
    flagged = any("new swing knee" in f for f in g.flags)
    assert flagged == (g.knee_impulse < 0)


def test_hsu_chen_kneed_walker_is_pinned():
    w = pw.Walker2D.hsu_chen_kneed()
    g = pw.find_gait(w, "reference")
    # near the published gait (angles from the vertical + slope)
    assert np.max(np.abs(g.state[:3] - np.array(w.reference_gait[:3]))) < 0.01
    np.testing.assert_allclose(
        g.state, [0.23858546, -0.23858546, -1.109587331, -0.057148106], atol=1e-8
    )
    np.testing.assert_allclose(
        g.section_eigenvalues, [0.352574 + 0.552211j, 0.352574 - 0.552211j, 0.143823], atol=1e-5
    )
    work = w.total_mass() * w.gravity() * g.step_length * math.sin(w.slope)
    assert g.collision_loss == pytest.approx(work, rel=1e-9)


# the "offset" reading of Garcia's walker (straight knee stop, foot centre forward
# of the shank's end, shank mass forward): the preset before the survey of
# docs/kneed-walkers.md chose another
OFFSET_READING = dict(foot="offset", shank_com_offset=0.025)


def test_garcia_physical_walker_is_pinned():
    w = pw.Walker2D.garcia_physical(slope=0.07, **OFFSET_READING)
    g = pw.find_gait(w, [0.265, -0.459, -1.501, -0.694])
    np.testing.assert_allclose(g.state, GARCIA_070, atol=1e-7)
    np.testing.assert_allclose(
        g.section_eigenvalues,
        [0.64401417 + 0.20547625j, 0.64401417 - 0.20547625j, 0.03156987],
        atol=1e-6,
    )
    assert g.stable
    work = w.total_mass() * w.gravity() * g.step_length * math.sin(w.slope)
    assert g.collision_loss == pytest.approx(work, rel=1e-9)


# our converged stable gait of the offset reading at slope 0.07 (see docs/kneed-walkers.md)
GARCIA_070 = [0.26509684235119196, -0.459096842351192, -1.5008785475830615, -0.6940926952763149]


def _continue_down(make, family, slopes):
    w = make(slopes[0])
    zs = [w.project(pw.find_gait(w, family).state)]
    lengths = []
    for s in slopes:
        w = make(s)
        guess = zs[-1] if len(zs) < 2 else 2 * zs[-1] - zs[-2]
        g = pw.find_gait(w, guess)
        zs.append(w.project(g.state))
        lengths.append(g.step_length)
    return np.array(lengths)


def test_tuned_walker_keeps_both_gaits_down_to_small_slopes():
    def make(s):
        return pw.Walker2D.point_foot(0.01, s)

    assert make(0.01).is_tuned()
    slopes = np.geomspace(0.009, 1e-5, 31)
    small = slopes <= 1e-4
    for family, lo, hi in (("long", 0.31, 0.36), ("short", 0.9, 1.05)):
        lengths = _continue_down(make, family, slopes)
        order = np.polyfit(np.log(slopes[small]), np.log(lengths[small]), 1)[0]
        assert lo < order < hi, (family, order)


def test_tuned_construction_puts_the_leg_centre_of_mass_on_the_hip_foot_line():
    w = pw.Walker2D.tuned(
        0.01,
        pw.Segment(0.2, 0.1, 0.45, 0.2),
        pw.Segment(0.1, 0.15, 0.55, 0.25),
        hip_mass=1.0,
        foot_radius=0.3,
        foot_offset=0.05,
    )
    assert w.is_tuned()
    assert not pw.Walker2D.mcgeer_kneed().is_tuned()


@pytest.mark.parametrize(
    "kw,name",
    [
        (dict(thigh=pw.Segment(1.0, 0.1, 1.0, 0.5), shank=None, hip_mass=-1.0), "hip_mass"),
        (dict(thigh=pw.Segment(1.0, 0.1, 1.0, 0.5), shank=None, foot_radius=1.5), "foot_radius"),
        (dict(thigh=pw.Segment(1.0, 0.1, 1.0, 0.5), shank=None, gravity=0.0), "gravity"),
        (dict(thigh=pw.Segment(0.0, 0.0, 1.0, 0.5), shank=None, hip_mass=1.0), "inertia"),
        (
            dict(
                thigh=pw.Segment(1.0, 0.1, 0.5, 0.2),
                shank=pw.Segment(0.0, 0.0, 0.5, 0.2),
                hip_mass=1.0,
            ),
            "shank",
        ),
        (
            dict(
                thigh=pw.Segment(1.0, 0.1, 1.0, 0.5),
                shank=None,
                foot_radius=0.5,
                foot_offset=float("nan"),
            ),
            "foot_offset",
        ),
        (dict(thigh="leg", shank=None), "thigh"),
    ],
)
def test_bad_parameters_name_themselves(kw, name):
    with pytest.raises(ValueError, match=name):
        pw.Walker2D(0.01, **kw)


@pytest.mark.parametrize(
    "field,value", [("mass", -1.0), ("gyration", -0.1), ("length", 0.0), ("com", float("inf"))]
)
def test_bad_segments(field, value):
    args = dict(mass=1.0, gyration=0.1, length=1.0, com=0.5)
    args[field] = value
    with pytest.raises(ValueError, match=field):
        pw.Segment(**args)


def test_scuffing_and_buckling_are_reported_not_hidden():
    w = pw.Walker2D.garcia_physical(slope=0.07, **OFFSET_READING)
    g = pw.find_gait(w, [0.265, -0.459, -1.501, -0.694])
    assert g.min_knee_torque < 0
    assert any("buckle" in f for f in g.flags)


def test_strobe_and_angle_plots_draw_knees_and_feet(tmp_path, mcgeer):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from passivewalk.plotting import plot_angles, plot_strobe

    w, g = mcgeer
    traj = w.simulate(g.state, steps=2, dt=0.02)
    fig, (a, b) = plt.subplots(2, 1)
    plot_angles(traj, ax=a)
    plot_strobe(traj, ax=b, frames=8)
    # three angle curves (stance, swing thigh, swing shank) and feet arcs in the strobe
    assert len(a.lines) >= 3
    assert len(b.lines) > 8 * 4
    fig.savefig(tmp_path / "k.png")
    plt.close(fig)


def test_equivalent_legs_match_mass_centre_and_inertia():
    from passivewalk.design import Body, combined, equivalent_legs

    a = Body(1.2, (0.01, 0.31), 0.05)
    b = Body(0.9, (-0.02, 0.40), 0.03)
    eq = equivalent_legs(a, b)
    for body, add in zip((a, b), eq.additions, strict=True):
        c = combined(body, add)
        assert c.mass == pytest.approx(eq.mass, abs=1e-12)
        np.testing.assert_allclose(c.com, eq.com, atol=1e-12)
        assert c.inertia == pytest.approx(eq.inertia, abs=1e-12)
        assert all(p.mass > 0 for p in add)
    bigger = equivalent_legs(a, b, mass=2.0, inertia=eq.inertia * 3)
    assert combined(b, bigger.additions[1]).inertia == pytest.approx(eq.inertia * 3, abs=1e-12)
    with pytest.raises(ValueError, match="inertia"):
        equivalent_legs(a, b, inertia=1e-6)
    with pytest.raises(ValueError, match="mass"):
        equivalent_legs(a, b, mass=1.0)


def test_garcia_walker_with_the_shank_mass_behind_scuffs_below_about_0_04():
    # docs/planar-walkers.md: the variant whose scuffing limit matches the thesis
    x = np.array([0.1257, -0.3197, -0.9495, -0.6018])
    clearances = []
    for s in (0.036, 0.044):
        w = pw.Walker2D.garcia_physical(slope=s, foot="offset", shank_com_offset=-0.025)
        g = pw.find_gait(w, w.lift(w.project(x)))
        x = g.state
        clearances.append(g.min_foot_clearance)
        assert g.min_knee_torque > 0  # the stance knee locks
    assert clearances[0] < 0 < clearances[1]
    assert any(
        "scuffing" in f
        for f in pw.find_gait(
            pw.Walker2D.garcia_physical(slope=0.036, foot="offset", shank_com_offset=-0.025),
            [0.1257, -0.3197, -0.9495, -0.6018],
        ).flags
    )
