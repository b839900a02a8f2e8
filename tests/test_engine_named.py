"""The engine's name-keyed methods of described walkers and Walker2D (``Engine.point``,
``total_mass``, ``angular_momentum`` about a named point or contact of
named bodies, ``joint_axis``, ``impact_report``): what they give against
the other engine calls and against physics (the angular momentum about the
new contact kept through heelstrike, energy lost, the ground pushing), and
bad input as a ValueError naming the argument."""

from __future__ import annotations

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import _core


@pytest.fixture(scope="module")
def walker3d() -> pw.DescribedWalker:
    return pw.Walker3D.mcgeer(hip_mass=0.3, hip_stiffness=0.1).describe()


@pytest.fixture(scope="module")
def before(walker3d) -> np.ndarray:
    """The internal state just before a heelstrike, stance disk centre at 0."""
    s = walker3d.stride(walker3d.guess("reference"), 1e-12, 1e-12)
    assert s.ok
    return walker3d.internal_state(s.before_impact)


def test_points_and_mass_by_name(walker3d, before):
    e = walker3d._engine
    rows = np.asarray(e.named_points(before))
    for i, p in enumerate(walker3d.description["points"]):
        np.testing.assert_array_equal(e.point(before, p["name"]), rows[i])
    assert e.total_mass() == pytest.approx(walker3d.total_mass(), rel=1e-15)
    assert e.total_mass() == pytest.approx(2.3, rel=1e-15)
    planar = pw.Walker2D.mcgeer_kneed().describe()
    x = planar.internal_state(planar.guess())
    rows = np.asarray(planar._engine.named_points(x))
    for i, p in enumerate(planar.description["points"]):
        np.testing.assert_array_equal(planar._engine.point(x, p["name"]), rows[i])
    assert planar._engine.total_mass() == pytest.approx(planar.total_mass(), rel=1e-15)


def test_momenta_about_named_points_of_named_bodies(walker3d, before):
    e = walker3d._engine
    hip = e.point(before, "hip")
    whole = np.asarray(e.angular_momentum(before, hip))
    np.testing.assert_array_equal(e.angular_momentum(before, "hip"), whole)
    np.testing.assert_array_equal(e.angular_momentum(before, np.asarray(hip)), whole)
    contact = e.contact_point(before, "swing_foot")
    np.testing.assert_array_equal(
        e.angular_momentum(before, "swing_foot"), e.angular_momentum(before, contact)
    )
    # the bodies' momenta add up to the whole walker's
    st = np.asarray(e.angular_momentum(before, "hip", ["stance_leg"]))
    sw = np.asarray(e.angular_momentum(before, "hip", ["swing_leg"]))
    both = np.asarray(e.angular_momentum(before, "hip", ["stance_leg", "swing_leg"]))
    np.testing.assert_allclose(st + sw, whole, atol=1e-15)
    np.testing.assert_allclose(both, whole, atol=1e-15)
    assert np.linalg.norm(sw) > 1e-3 and np.linalg.norm(st) > 1e-3
    # the swing leg's hip axis: a unit vector along the axle (both hips and
    # the hip centre on it), the banked frame's -y
    axis = np.asarray(e.joint_axis(before, "swing_leg"))
    assert np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-15)
    psi, phi = before[0], before[1]
    np.testing.assert_allclose(
        axis, [np.sin(psi) * np.cos(phi), -np.cos(psi) * np.cos(phi), -np.sin(phi)], atol=1e-15
    )
    # moving the point along the axle leaves the momentum along it alone
    along = np.asarray(
        e.angular_momentum(before, list(np.asarray(hip) + 0.3 * axis), ["swing_leg"])
    )
    assert along @ axis == pytest.approx(sw @ axis, abs=1e-14)
    # planar described walkers: names too
    planar = pw.Walker2D.mcgeer_kneed().describe()
    x = planar.internal_state(planar.guess())
    pe = planar._engine
    assert pe.angular_momentum(x, "hip") == pe.angular_momentum(x, pe.point(x, "hip"))
    stance = planar.description["stance"]
    assert pe.angular_momentum(x, stance) == pe.angular_momentum(x, pe.contact_point(x, stance))


def test_impact_report_keeps_the_momentum_about_the_new_contact(walker3d, before):
    e = walker3d._engine
    r = e.impact_report(before, "heelstrike")
    assert r.held_impulses == []  # no knees: nothing held through the impact
    assert r.momentum_before is not None and r.momentum_after is not None
    h0 = np.asarray(r.momentum_before)
    # about the new contact point, just before: the engine's own momentum
    np.testing.assert_allclose(h0, e.angular_momentum(before, "swing_foot"), atol=1e-14)
    np.testing.assert_allclose(r.momentum_after, h0, atol=1e-12 * max(1.0, np.abs(h0).max()))
    assert np.linalg.norm(h0) > 1e-2
    # a plastic impact loses energy; the ground pushes; the old foot leaves
    assert r.kinetic_before == pytest.approx(walker3d.kinetic_energy(before), rel=1e-12)
    assert 0.0 < r.kinetic_after < r.kinetic_before
    assert r.impulse[2] > 0.0
    assert r.takeoff_speed > 0.0
    # the state after: momentum about its stance contact (the old swing
    # contact, mirrored left-right: an axial vector maps to (-x, y, -z))
    after = walker3d.internal_state(
        walker3d.stride(walker3d.guess("reference"), 1e-12, 1e-12).state
    )
    h1 = np.asarray(e.angular_momentum(after, "stance_foot"))
    np.testing.assert_allclose(h1 * [-1.0, 1.0, -1.0], r.momentum_after, atol=1e-11)
    # the planar walker's report: one momentum (about the new contact), and
    # the impulses of the knees held through it by their bodies' names
    planar = pw.Walker2D.mcgeer_kneed()
    g = pw.find_gait(planar)
    rep = planar._engine.impact_report(
        planar.internal_state(planar.stride(g.state).before_impact), "heelstrike"
    )
    assert len(rep.momentum_before) == 1 and len(rep.momentum_after) == 1
    assert sorted(dict(rep.held_impulses)) == ["stance_thigh", "swing_shank"]


def test_bad_names_and_arguments_are_value_errors(walker3d, before):
    e = walker3d._engine
    with pytest.raises(ValueError, match="name: no point named .knee."):
        e.point(before, "knee")
    with pytest.raises(ValueError, match="impact: no impact named .kneestrike."):
        e.impact_report(before, "kneestrike")
    with pytest.raises(ValueError, match="about: no point or contact named .nose."):
        e.angular_momentum(before, "nose")
    with pytest.raises(ValueError, match="about: must have 3 entries"):
        e.angular_momentum(before, [0.0, 0.0])
    with pytest.raises(ValueError, match="about: must be"):
        e.angular_momentum(before, {"x": 1.0})  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="bodies"):
        e.angular_momentum(before, "hip", ["tail"])
    with pytest.raises(ValueError, match="body: .stance_leg. is the root"):
        e.joint_axis(before, "stance_leg")
    with pytest.raises(ValueError, match="body: no body named .arm."):
        e.joint_axis(before, "arm")
    with pytest.raises(ValueError, match="x"):
        e.impact_report(before[:8], "heelstrike")
    with pytest.raises(ValueError, match="x"):
        e.point(np.full(10, np.nan), "hip")
    planar = pw.Walker2D.mcgeer_kneed().describe()
    x = planar.internal_state(planar.guess())
    # planar described walkers report their impacts too (two impulse
    # components, one momentum entry); a name they lack is a ValueError
    r = planar._engine.impact_report(x, "heelstrike")
    assert len(r.impulse) == 2 and r.momentum_before is not None and len(r.momentum_before) == 1
    with pytest.raises(ValueError, match="impact: no impact named .kneestrike."):
        planar._engine.impact_report(x, "kneestrike")
    with pytest.raises(ValueError, match="model"):
        planar._engine.joint_axis(x, "swing_thigh")
    with pytest.raises(ValueError, match="about: must have 2 entries"):
        planar._engine.angular_momentum(x, [0.0, 0.0, 0.0])
    simplest = _core.Engine.simplest(0.009)
    with pytest.raises(ValueError, match="model"):
        simplest.total_mass()
    with pytest.raises(ValueError, match="model"):
        simplest.point(np.zeros(4), "hip")


def test_a_one_body_3d_walker_reports_its_impacts():
    """The 3-D rimless wheel (one body, point pivots): its spoke strike keeps
    the angular momentum about the new pivot, loses energy, the ground
    pushes; it has no joint."""
    wheel = pw.rimless_wheel_3d(8, 0.2, 0.6)
    e = wheel._engine
    g = pw.find_gait(wheel)
    s = wheel.stride(g.state, 1e-12, 1e-12)
    assert s.ok
    before = wheel.internal_state(s.before_impact)
    r = e.impact_report(before, "spoke_strike")
    h0 = np.asarray(r.momentum_before)
    np.testing.assert_allclose(h0, e.angular_momentum(before, "next_spoke"), atol=1e-14)
    np.testing.assert_allclose(r.momentum_after, h0, atol=1e-12 * max(1.0, np.abs(h0).max()))
    assert np.linalg.norm(h0) > 1e-2
    assert 0.0 < r.kinetic_after < r.kinetic_before
    assert r.impulse[2] > 0.0
    assert e.total_mass() == pytest.approx(wheel.total_mass(), rel=1e-15)
    np.testing.assert_array_equal(e.point(before, "hub"), wheel.point(before, "hub"))
    with pytest.raises(ValueError, match="body: .wheel. is the root"):
        e.joint_axis(before, "wheel")


@pytest.mark.parametrize("preset", ["compass_goswami", "mcgeer_kneed", "garcia_physical"])
def test_walker2d_answers_by_name_in_its_own_state(preset):
    """Walker2D's engine (the described walker in Walker2D's coordinates)
    takes its own internal state in the name-keyed methods: they equal its
    planar calls, and heelstrike keeps the angular momentum about the new
    contact (the knees held through it push on inner joints only)."""
    w = getattr(pw.Walker2D, preset)()
    e = w._engine
    g = pw.find_gait(w)
    x = w.internal_state(w.stride(g.state).before_impact)
    hip, c1, c2, s, c = w.points(x)
    np.testing.assert_allclose(e.point(x, "hip"), hip, atol=1e-15)
    np.testing.assert_allclose(e.point(x, "swing_foot_centre"), c2, atol=1e-15)
    np.testing.assert_allclose(e.contact_point(x, "swing_foot"), c, atol=1e-15)
    assert e.total_mass() == pytest.approx(w.total_mass(), rel=1e-15)
    whole, swing, stance = w.angular_momenta(x, (float(c[0]), float(c[1])))
    assert e.angular_momentum(x, "swing_foot") == pytest.approx([whole], abs=1e-14)
    legs = (["swing_thigh", "swing_shank"], ["stance_shank", "stance_thigh"])
    if not w.kneed:
        legs = (["swing_leg"], ["stance_leg"])
    assert e.angular_momentum(x, "hip", legs[0]) == pytest.approx([swing], abs=1e-14)
    assert e.angular_momentum(x, "hip", legs[1]) == pytest.approx([stance], abs=1e-14)
    r = e.impact_report(x, "heelstrike")
    old = w.heelstrike_report(x)
    np.testing.assert_allclose(r.impulse, old.impulse, atol=1e-13)
    assert r.kinetic_before == pytest.approx(w.kinetic_energy(x), rel=1e-12)
    assert 0.0 < r.kinetic_after < r.kinetic_before
    assert r.takeoff_speed == pytest.approx(old.takeoff_speed, abs=1e-13)
    assert r.momentum_before == pytest.approx([whole], abs=1e-14)
    assert r.momentum_after == pytest.approx(r.momentum_before, abs=1e-12 * abs(whole))
    assert abs(whole) > 1e-3
    with pytest.raises(ValueError, match="impact"):
        e.impact_report(x, "kneestrike")
    with pytest.raises(ValueError, match="x"):
        e.point(x[:-1], "hip")


@pytest.mark.parametrize(
    "preset", ["compass_goswami", "mcgeer_kneed", "garcia_physical", "garcia_tuned"]
)
def test_walker2d_foot_line_angle_is_the_lifts_symmetry(preset):
    """Walker2D's beta (from the description's hip and foot-centre points)
    is the angle of the section's symmetric stance: the lift puts the swing
    leg at -q_stance - 2 beta, both feet on the slope."""
    w = getattr(pw.Walker2D, preset)()
    for q in (0.1, 0.25):
        z = np.array([q, -1.0, -0.5] + ([0.0] if w.section_dim == 4 else []))
        x = w.lift(z)
        assert x[1] == pytest.approx(-q - 2 * w.beta, abs=1e-12)
