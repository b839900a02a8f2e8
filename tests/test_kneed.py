"""The thesis's kneed walkers: the chosen reading of Garcia's physical walker
(docs/kneed-walkers.md), continuation in segment fields, and the design story
of thesis section 2.13 / Table 2.1."""

import differences
import numpy as np
import pytest

import passivewalk as pw

# Garcia's physical walker in the chosen reading (garcia_physical() defaults) at
# slope 0.036, the slope of thesis fig. 4.3. Measured 2026-12-14 with
# find_gait at rtol = atol = 1e-12 (docs/kneed-walkers.md, "The chosen reading").
GARCIA_036 = [0.153383231, -0.347383231, -1.0725167686, -0.7058003661]
GARCIA_036_EIG = [-0.9581649409, 0.4414004578, -0.02860034]
GARCIA_036_PERIOD = 0.8139203562
GARCIA_036_CHARS = dict(
    min_foot_clearance=0.0100504505,
    min_knee_torque=0.3749134519,
    heelstrike_knee_impulse=0.0515219426,
)
# located by continuation in slope from that gait (rtol = atol = 1e-10)
GARCIA_PD_LOW, GARCIA_PD_HIGH, GARCIA_FOLD = 0.0265650037, 0.0533827409, 0.0212482172
# continuation in thigh.mass from the same gait
GARCIA_PD_THIGH_MASS = 2.2512925859


@pytest.fixture(scope="module")
def garcia():
    w = pw.Walker2D.garcia_physical()
    return w, pw.find_gait(w, GARCIA_036)


def test_garcia_reading_gait_at_0_036_is_pinned(garcia):
    w, g = garcia
    assert w.slope == 0.036 and w.beta == pytest.approx(0.097, abs=1e-12)
    np.testing.assert_allclose(g.state, GARCIA_036, atol=1e-8)
    np.testing.assert_allclose(g.section_eigenvalues, GARCIA_036_EIG, atol=1e-6)
    assert g.period == pytest.approx(GARCIA_036_PERIOD, abs=1e-8)
    c = pw.design.characteristics(w, g)
    for k, val in GARCIA_036_CHARS.items():
        assert c[k] == pytest.approx(val, abs=1e-6), k
    # the thesis's facts at this slope: a stable gait that clears the ground,
    # its stance knee locked all step and kept locked at heelstrike
    assert c["stable"] and c["works"]
    assert c["min_foot_clearance"] > 0 and c["min_knee_torque"] > 0
    assert c["heelstrike_knee_impulse"] > 0
    # energy balance at a cycle: collision losses = weight x advance x sin(slope)
    work = w.total_mass() * w.gravity() * g.step_length * np.sin(w.slope)
    assert g.collision_loss == pytest.approx(work, rel=1e-9)


def test_garcia_reading_stable_band_and_scuffing_at_the_branch_end(garcia):
    w, g = garcia
    opts = dict(step=2e-3, max_step=4e-3, rtol=1e-10, atol=1e-10, tol=1e-9)
    down = pw.continuation(w, g, "slope", stop=0.02, **opts)
    up = pw.continuation(w, g, "slope", stop=0.06, **opts)
    pd_low = down.period_doublings[0].value
    pd_high = up.period_doublings[0].value
    assert pd_low == pytest.approx(GARCIA_PD_LOW, abs=1e-6)
    assert pd_high == pytest.approx(GARCIA_PD_HIGH, abs=1e-6)
    assert [f.value for f in down.folds] == pytest.approx([GARCIA_FOLD], abs=1e-6)
    # stable between the two period doublings, unstable outside
    for b in (down, up):
        inside = (b.values > pd_low + 1e-4) & (b.values < pd_high - 1e-4)
        outside = (b.values < pd_low - 1e-4) | (b.values > pd_high + 1e-4)
        assert np.all(b.stable[inside]) and not np.any(b.stable[outside])
    # every gait of the stable band clears the ground and keeps the stance knee locked
    for b in (down, up):
        for i in np.nonzero(b.stable)[0][::6]:
            c = w.replace(slope=float(b.values[i])).characteristics(b.states[i])
            assert c["min_foot_clearance"] > 0 and c["min_knee_torque"] > 0
            assert c["stance_knee_impulse"] > 0
    # no period-one gait below the fold; near it the swing foot scuffs
    assert down.values.min() >= GARCIA_FOLD - 1e-9
    end = w.replace(slope=float(down.values[-1])).characteristics(down.states[-1])
    assert end["min_foot_clearance"] < 0


def test_continuation_in_a_segment_field(garcia):
    w, g = garcia
    b = pw.continuation(
        w, g, "thigh.mass", stop=2.0, step=0.05, max_step=0.1, rtol=1e-10, atol=1e-10, tol=1e-9
    )
    assert b.param == "thigh.mass" and b.values[0] == pytest.approx(2.345)
    pd = b.period_doublings[0]
    assert pd.value == pytest.approx(GARCIA_PD_THIGH_MASS, abs=1e-6)
    assert np.min(np.abs(pd.eigenvalues + 1)) < 1e-6
    # a branch point is the gait of the walker built with that thigh directly
    i = len(b) - 1
    thigh = pw.Segment(float(b.values[i]), 0.099, 0.35, 0.091, 0.0)
    direct = pw.find_gait(w.replace(thigh=thigh), b.states[i])
    np.testing.assert_allclose(direct.state, b.states[i], atol=1e-8)
    with pytest.raises(ValueError, match="param"):
        pw.continuation(w, g, "thigh.colour", stop=1.0)
    with pytest.raises(ValueError, match="param"):
        pw.continuation(w, g, "foot.mass", stop=1.0)


# Table 2.1's story, rebuilt on the chosen reading at slope 0.036
# (docs/kneed-walkers.md, "The design story"): (label, changes, max eig,
# min clearance, min knee torque, heelstrike impulse, works), measured 2026-12-14.
ORIGINAL = {"thigh.mass": 1.6, "thigh.com": 0.175, "thigh.gyration": 0.101}
STAGES = [
    ("original", None, 1.024, -0.0008, 0.454, 0.0379, False),
    ("thigh mass up to the hip", {"thigh.com": 0.091}, 1.346, 0.0064, 0.313, 0.0485, False),
    ("thigh inertia", {"thigh.gyration": 0.099}, 1.332, 0.0065, 0.311, 0.0479, False),
    ("heavier thigh (final)", {"thigh.mass": 2.345}, 0.958, 0.0101, 0.375, 0.0515, True),
]


def test_design_story_stages(garcia):
    w, g = garcia
    # the original walker's gait, followed back from the final one
    orig = pw.design.redesign(w, g, [("original", ORIGINAL)], substeps=12)[-1]
    stages = pw.design.redesign(
        orig.model, orig.gait, [(s[0], s[1]) for s in STAGES[1:]], substeps=10
    )
    assert len(stages) == len(STAGES)
    for st, (_, _, eig, cl, trq, imp, works) in zip(stages, STAGES, strict=True):
        c = st.characteristics
        assert c["max_eig"] == pytest.approx(eig, abs=1e-3)
        assert c["min_foot_clearance"] == pytest.approx(cl, abs=1e-4)
        assert c["min_knee_torque"] == pytest.approx(trq, abs=1e-3)
        assert c["heelstrike_knee_impulse"] == pytest.approx(imp, abs=1e-4)
        assert c["works"] is works
    # the last stage is the preset itself
    np.testing.assert_allclose(stages[-1].gait.state, GARCIA_036, atol=1e-8)
    with pytest.raises(ValueError, match="stages"):
        pw.design.redesign(w, g, [("nothing", {})])
    with pytest.raises(ValueError, match="model"):
        pw.design.characteristics(pw.Simplest(0.01), g)


# McGeer's walker with the foot centre in the "lowest-point" reading at
# epsilon_T = 0.10 (docs/kneed-walkers.md section 4), measured 2026-12-14 with
# find_gait at rtol = atol = 1e-12
MCGEER_LP_010 = [0.25621612, -0.45621612, -0.36847968, -0.18105849]
MCGEER_LP_010_EIG = [0.03059986 + 0.42467576j, 0.03059986 - 0.42467576j, 0.04424497]


def test_mcgeer_version_whose_only_flag_is_the_new_swing_knee():
    w = pw.Walker2D.mcgeer_kneed(foot="lowest-point", epsilon_t=0.10)
    g = pw.find_gait(w, MCGEER_LP_010)
    np.testing.assert_allclose(g.state, MCGEER_LP_010, atol=1e-7)
    np.testing.assert_allclose(g.section_eigenvalues, MCGEER_LP_010_EIG, atol=1e-6)
    c = pw.design.characteristics(w, g)
    assert c["works"] and c["min_knee_torque"] > 0.01 and c["heelstrike_knee_impulse"] > 0
    assert c["min_foot_clearance"] > 0.015
    # the one flag left: the engine holds the new swing knee through heelstrike
    assert c["swing_knee_impulse"] < 0
    assert g.flags == (
        "the impulsive torque holding the new swing knee at heelstrike would unlock it",
    )
    # the default keeps its three flags
    d = pw.Walker2D.mcgeer_kneed()
    assert len(pw.find_gait(d, "reference").flags) == 3
    with pytest.raises(ValueError, match="epsilon_t"):
        pw.Walker2D.mcgeer_kneed(foot="offset")


def test_tuned_kneed_walker_stands_still_on_level_ground():
    for lab in (pw.Walker2D.garcia_physical(0.0), pw.Walker2D.mcgeer_kneed(0.0)):
        assert not lab.is_tuned()
        t = pw.design.tune_kneed(lab)
        assert t.is_tuned()
        # leg lines vertical (thigh at -beta), legs parallel, swing knee at its
        # stop but free: every acceleration vanishes, knee free or locked
        b, k = t.beta, t.params["knee_stop"]
        x = np.array([-b, -b, -b + k, 0.0, 0.0, 0.0])
        for mode in (1, 2):
            np.testing.assert_allclose(t.rhs(x, mode)[3:], 0.0, atol=1e-12)
        # the untuned walker does not stand there
        assert np.max(np.abs(lab.rhs(x, 1)[3:])) > 1e-3
    with pytest.raises(ValueError, match="model"):
        pw.design.tune_kneed(pw.Walker2D.compass_goswami())


# period doublings 1 -> 2 -> 4 -> 8 of garcia_physical(), located by continuation
# and branch switching (docs/scripts/garcia_chaos.py), measured 2026-12-14
GARCIA_DOUBLINGS = [0.0533827409, 0.0816064393, 0.0857236368]


def test_garcia_period_doubling_route_to_chaos(garcia):
    w, g = garcia
    opts = dict(rtol=1e-10, atol=1e-10, tol=1e-9)
    b = pw.continuation(w, g, "slope", stop=0.06, step=2e-3, max_step=4e-3, **opts)
    found = []
    for strides in (1, 2, 4):
        assert b.strides == strides
        pd = b.period_doublings[0]
        found.append(pd.value)
        assert np.min(np.abs(pd.eigenvalues + 1)) < 1e-6
        if strides == 4:
            break
        b = b.switch(pd, stop=0.09)
        # the doubled orbit is born stable and stays so up to the next doubling
        assert np.all(b.stable[b.values < b.period_doublings[0].value])
    np.testing.assert_allclose(found, GARCIA_DOUBLINGS, atol=1e-6)
    # past the cascade the walk is chaotic (many distinct states), then it falls
    d = pw.bifurcation_diagram(
        w, "slope", [0.07, 0.084, 0.09, 0.1], transient=600, keep=64, x0=g.state, chunk_len=4
    )
    assert [d.distinct(i, tol=1e-5) for i in range(2)] == [2, 4]
    # chaos: nearly every one of the 64 kept states is new (two may come within
    # the tolerance of each other; which ones depends on the last bits)
    assert d.distinct(2, tol=1e-5) >= 60
    assert d.fell[3]


def _detuned(f):
    lab = pw.Walker2D.garcia_physical()
    tuned = pw.design.tune_kneed(lab)
    ch = {}
    for seg in ("thigh", "shank"):
        a, b = tuned.params[seg].com_offset, lab.params[seg].com_offset
        ch[f"{seg}.com_offset"] = a + f * (b - a)
    return lab.replace(**ch)


# (de-tuning fraction, slope, a stable gait there), from docs/scripts/detuning.py;
# the lowest slope of each family (a fold) measured 2026-12-14
DETUNED = [
    (1.0, 0.036, GARCIA_036, 0.0212482172),
    (0.6, 0.03, [0.14657627, -0.34057627, -1.08342219, -0.79334989], 0.0126182967),
    (0.2, 0.006, [-0.0169622, -0.1770378, -0.39043512, -0.37970071], 0.0041525650),
]


def test_detuning_moves_the_lowest_walkable_slope_to_zero():
    opts = dict(rtol=1e-10, atol=1e-10, tol=1e-9)
    folds = []
    for f, s, x, pinned in DETUNED:
        w = _detuned(f).replace(slope=s)
        assert w.is_tuned() == (f == 0)
        g = pw.find_gait(w, x)
        b = pw.continuation(w, g, "slope", stop=1e-4, step=1e-3, max_step=2e-3, **opts)
        fold = min(p.value for p in b.folds)
        assert fold == pytest.approx(pinned, abs=1e-6)
        assert b.values.min() >= fold - 1e-9  # no period-one gait of this family below it
        folds.append(fold)
    # the lowest slope falls linearly with the de-tuning and vanishes when tuned
    slope, intercept = np.polyfit([d[0] for d in DETUNED], folds, 1)
    assert abs(intercept) < 3e-4 < slope * 0.1


# garcia_tuned(0.002): the short-step and the long-step gait, measured 2026-12-14
# with find_gait at rtol = atol = 1e-12 (docs/kneed-walkers.md, section 3)
TUNED_SHORT = [-0.0355188293, -0.1584811707, -0.2884059507, -0.2933698721]
TUNED_LONG = [0.02934338, -0.22334338, -0.5502925313, -0.5226442617]
# its section eigenvalue moduli, and the doublings 1 -> 2 -> 4 -> 8 of the long-step gait
TUNED_SHORT_EIG = [0.04798111, 0.77596756, 1.75469913]
TUNED_LONG_EIG = [0.18726124, 0.18726124, 0.85926318]
TUNED_DOUBLINGS = [0.0720431752, 0.0828278947, 0.0850104516]


@pytest.fixture(scope="module")
def tuned_gaits():
    w = pw.Walker2D.garcia_tuned(0.002)
    return w, pw.find_gait(w, TUNED_SHORT), pw.find_gait(w, TUNED_LONG)


def test_tuned_kneed_walker_has_two_gait_families_down_to_zero_slope(tuned_gaits):
    w, short, long_ = tuned_gaits
    assert w.is_tuned()
    # the lab walker, tuned the same way, is its starting point: only the thigh's
    # centre of mass and the shank's gyration differ before tuning
    lab = pw.Walker2D.garcia_physical(0.002)
    assert not lab.is_tuned()
    assert w.params["shank"].mass == lab.params["shank"].mass
    assert w.params["knee_stop"] == lab.params["knee_stop"]
    np.testing.assert_allclose(short.state, TUNED_SHORT, atol=1e-8)
    np.testing.assert_allclose(long_.state, TUNED_LONG, atol=1e-8)
    np.testing.assert_allclose(
        np.sort(np.abs(short.section_eigenvalues)), TUNED_SHORT_EIG, atol=1e-6
    )
    np.testing.assert_allclose(
        np.sort(np.abs(long_.section_eigenvalues)), TUNED_LONG_EIG, atol=1e-6
    )
    assert short.step_length == pytest.approx(0.0991963909, abs=1e-8)
    assert long_.step_length == pytest.approx(0.2035367177, abs=1e-8)
    # at a cycle the collisions take what the slope gives: m g L sin(slope)
    c = pw.design.characteristics(w, long_)
    m = 2 * (w.params["thigh"].mass + w.params["shank"].mass)
    assert c["collision_loss"] == pytest.approx(
        m * 9.81 * long_.step_length * np.sin(0.002), rel=1e-7
    )
    assert c["works"]
    opts = dict(rtol=1e-10, atol=1e-10, tol=1e-9)
    steps = {}
    for name, g, stable in (("short", short, False), ("long", long_, True)):
        b = pw.continuation(w, g, "slope", stop=1e-4, step=2e-4, max_step=1e-3, **opts)
        # both reach slope 1e-4 without a fold, the short one always unstable,
        # the long one always stable
        assert b.values.min() == pytest.approx(1e-4, abs=1e-12) and not b.folds
        assert np.all(b.stable == stable)
        i = int(np.argmin(b.values))
        steps[name] = b.gait(i).step_length
    # step length against slope from 0.002 to 1e-4 (a factor of 20): the short
    # step in proportion to the slope (thesis: ~ slope), the long one much less
    # and much longer (thesis: not necessarily ~ slope^(1/3))
    p_short = np.log(short.step_length / steps["short"]) / np.log(20)
    p_long = np.log(long_.step_length / steps["long"]) / np.log(20)
    assert 0.95 < p_short < 1.0
    assert 0.35 < p_long < 0.45
    assert steps["long"] > 10 * steps["short"]


def test_tuned_kneed_walker_period_doubling_route_to_chaos(tuned_gaits):
    w, _, long_ = tuned_gaits
    opts = dict(rtol=1e-10, atol=1e-10, tol=1e-9)
    b = pw.continuation(w, long_, "slope", stop=0.08, step=2e-3, max_step=4e-3, **opts)
    # stable from zero slope up to the first doubling
    assert np.all(b.stable[b.values < TUNED_DOUBLINGS[0] - 1e-4])
    found = []
    while b.period_doublings and len(found) < 3:
        pd = b.period_doublings[0]
        assert np.min(np.abs(pd.eigenvalues + 1)) < 1e-6
        found.append(pd.value)
        b = b.switch(pd, stop=0.12)
    np.testing.assert_allclose(found, TUNED_DOUBLINGS, atol=1e-6)
    # the intervals shrink about as Feigenbaum's constant says (4.67)
    ratio = (found[1] - found[0]) / (found[2] - found[1])
    assert 4.5 < ratio < 5.5


# de-tuning garcia_tuned() back to the lab walker (docs/scripts/detuning.py
# --walker garcia-tuned): a stable gait and the family's lowest slope (a fold)
# at 20% and 60%, measured 2026-12-14; at 100% it is the lab walker's fold
TUNED_DETUNED = [
    (0.2, 0.01, [0.10533757, -0.29933757, -0.85138132, -0.70787551], 0.0030649898),
    (0.6, 0.02, [0.1198589, -0.3138589, -0.92435341, -0.69586651], 0.0113645447),
]


def _tuned_detuned(f):
    lab, tuned = pw.Walker2D.garcia_physical(), pw.Walker2D.garcia_tuned()
    ch = {}
    for seg in ("thigh", "shank"):
        for field in ("com", "gyration", "com_offset"):
            a, b = getattr(tuned.params[seg], field), getattr(lab.params[seg], field)
            ch[f"{seg}.{field}"] = a + f * (b - a)
    return lab.replace(**ch)


def test_detuning_the_tuned_walker_opens_a_gap_at_low_slope():
    assert _tuned_detuned(0.0).is_tuned()
    assert _tuned_detuned(1.0).params == pw.Walker2D.garcia_physical().params
    opts = dict(rtol=1e-10, atol=1e-10, tol=1e-9)
    folds = [0.0]
    for f, s, x, pinned in TUNED_DETUNED:
        w = _tuned_detuned(f).replace(slope=s)
        g = pw.find_gait(w, x)
        assert g.stable
        b = pw.continuation(w, g, "slope", stop=1e-4, step=1e-3, max_step=2e-3, **opts)
        fold = min(p.value for p in b.folds)
        assert fold == pytest.approx(pinned, abs=1e-6)
        assert b.values.min() >= fold - 1e-9
        folds.append(fold)
    # the lowest walkable slope rises from zero (tuned) toward the lab's fold
    folds.append(GARCIA_FOLD)
    assert np.all(np.diff(folds) > 0)


def test_a_step_of_zero_duration_is_not_a_gait():
    # this tuned walker's Newton search from these guesses once converged to a
    # "cycle" whose heelstrike comes at once (period 0) and divided by zero
    import itertools

    tw = pw.design.tune_kneed(pw.Walker2D.garcia_physical(0.01, foot="offset"))
    for q, rs, ratio in itertools.product(
        np.geomspace(0.02, 0.35, 7), -np.geomspace(0.05, 1.5, 7), np.linspace(-0.4, 1.2, 5)
    ):
        z = np.array([q - tw.beta, rs * np.sqrt(tw.gravity()), rs * ratio])
        try:
            g = pw.find_gait(tw, z, max_iter=20, tol=1e-9, rtol=1e-9, atol=1e-9)
        except pw.GaitNotFound:
            continue
        assert g.period > 0 and np.isfinite(g.speed)


# ----- the thesis's heelstrike: the new swing knee released (fig. 2.12) -----


@pytest.fixture(scope="module")
def garcia_released(garcia):
    w0, g0 = garcia
    w = w0.replace(release_swing_knee=True)
    return w, pw.find_gait(w, np.append(g0.state, g0.state[3]))


def test_released_swing_knee_section_state_and_gait(garcia_released):
    w, g = garcia_released
    assert w.releases_swing_knee and w.dim == 5 and w.section_dim == 4
    assert w.state_names[-1] == "q_swing_shank_rate"
    # the knee was released: the new swing shank turns faster backward than
    # its thigh at the start of the step, so the step starts with the knee free
    assert g.state[4] < g.state[3] - 0.5
    # measured 2026-12-14 at rtol = atol = 1e-12 (docs/kneed-walkers.md)
    np.testing.assert_allclose(
        g.state,
        [0.1449099916, -0.3389099916, -1.0167162982, -0.2302235147, -1.4525068265],
        atol=1e-8,
    )
    assert g.period == pytest.approx(0.8062906398, abs=1e-8)
    ev = np.sort(np.real(g.section_eigenvalues))
    np.testing.assert_allclose(ev, [-0.78434435, -0.09686281, 0.0, 0.42793159], atol=1e-6)
    assert np.max(np.abs(g.section_eigenvalues)) < 1
    # the reachable section states are 3-dimensional (the knees are locked
    # just before heelstrike): one eigenvalue is exactly zero
    assert np.min(np.abs(g.section_eigenvalues)) < 1e-9
    # straight legs and locked knees keep the 4-entry state
    assert pw.Walker2D.compass_goswami().replace(release_swing_knee=True).dim == 4
    assert w.replace(lock_knees=True).dim == 4


def test_released_heelstrike_conserves_each_momentum_it_should(garcia_released):
    w, g = garcia_released
    traj = w.simulate(g.state, steps=1, rtol=1e-12, atol=1e-12)
    t = traj.event_times[list(traj.event_kinds).index("heelstrike")]
    rows = np.nonzero(traj.times == t)[0]
    a, b = traj.states[rows[0]], traj.states[rows[-1]]
    # whole walker about the new contact, trailing leg about the hip
    la = w.angular_momenta(a, w.points(a)[4])
    lb = w.angular_momenta(b, w.points(b)[3])
    assert la[0] == pytest.approx(lb[0], abs=1e-12)
    assert la[2] == pytest.approx(lb[1], abs=1e-12)
    # the released knee takes no impulsive torque: the old stance shank keeps
    # its angular momentum about its knee
    sa, sb = w.shank_momenta(a), w.shank_momenta(b)
    assert sa[0] == pytest.approx(sb[1], abs=1e-12)
    held = w.replace(release_swing_knee=False)
    hb = held.heelstrike_report(a)
    assert hb.swing_knee_impulse < -1e-3  # holding it would pull on the stop
    rep = w.heelstrike_report(a)
    assert rep.swing_knee_impulse == 0.0
    # fewer constraints, less loss
    assert rep.collision_loss < hb.kinetic_before - hb.kinetic_after


def test_released_stride_jacobian_matches_differences(garcia_released):
    w, g = garcia_released
    x = g.state + np.array([0.002, -0.002, 0.003, -0.002, 0.004])
    s = w.stride(x, rtol=1e-12, atol=1e-12, jacobian=True)
    fd = differences.stride_jacobian(w, x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s.jacobian, fd, atol=1e-6)


def test_mcgeer_with_the_released_knee_walks_without_flags():
    # the thesis's heelstrike on McGeer's walker, the foot in the lowest-point
    # reading at epsilon_T = 0.1305 (docs/kneed-walkers.md, section 4); measured
    # 2026-12-14 at rtol = atol = 1e-12
    w = pw.Walker2D.mcgeer_kneed(foot="lowest-point", epsilon_t=0.1305, release_swing_knee=True)
    ref = [0.2156109528, -0.4766109528, -0.3641778273, 0.0941044576, -0.7607093802]
    g = pw.find_gait(w, np.round(ref, 3), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(g.state, ref, atol=1e-8)
    assert g.period == pytest.approx(2.6498538815, abs=1e-8)
    ev = g.section_eigenvalues
    k = int(np.argmax(np.abs(ev)))
    # a complex pair as McGeer's (modulus 0.447 at +-0.947 rad)
    assert abs(ev[k]) == pytest.approx(0.44692, abs=1e-5)
    assert abs(np.angle(ev[k])) == pytest.approx(0.92250, abs=1e-5)
    c = w.characteristics(g.state, rtol=1e-12, atol=1e-12)
    assert c["flags"] == ()
    assert c["min_foot_clearance"] > 0.008 and c["min_knee_torque"] > 0.02
    assert c["stance_knee_impulse"] > 0.004
    # holding the new swing knee through this heelstrike would take an
    # impulse of the unlocking sign: that is the flag the release removes
    traj = w.simulate(g.state, steps=1, rtol=1e-12, atol=1e-12)
    t = traj.event_times[list(traj.event_kinds).index("heelstrike")]
    before = traj.states[np.nonzero(traj.times == t)[0][0]]
    held = w.replace(release_swing_knee=False)
    assert held.heelstrike_report(before).swing_knee_impulse < -1e-4


def test_a_swing_shank_turning_into_its_stop_locks_at_the_start(garcia_released):
    # a section state the knee does not allow (the shank turning forward into
    # its stop, faster than its thigh): the knee locks at once, plastically,
    # and the stride map stays smooth there (basins sweep such states)
    w, g = garcia_released
    x = g.state.copy()
    x[4] = x[3] + 0.5
    y = w.internal_state(x)
    assert y[5] == pytest.approx(y[4], abs=1e-14)
    # a plastic lock: the swing leg's common rate lies between its thigh's
    # and its shank's rates before it
    assert x[3] < y[4] < x[4]
    s = w.stride(x, rtol=1e-12, atol=1e-12, jacobian=True)
    assert s.ok
    fd = differences.stride_jacobian(w, x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s.jacobian, fd, atol=1e-6)
