"""The 3-D straight-legged walker with disk feet: its planar limit, the
symmetry of heading on level ground, exact Jacobians, energy and momentum,
gait families continued from the planar gait, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

import passivewalk as pw


def planar_walker(slope: float = 0.032) -> pw.Walker2D:
    return pw.Walker2D.straight(
        slope, pw.Segment(1.0, 0.326, 1.0, 0.37, 0.0), hip_mass=0.0, foot_radius=0.3
    )


@pytest.fixture(scope="module")
def planar_gait() -> pw.Gait:
    return pw.find_gait(planar_walker(), [0.3, -0.3, -0.4, -0.3], rtol=1e-12, atol=1e-12)


def in_3d(x2: np.ndarray) -> np.ndarray:
    q, qs, w1, w2 = x2
    return np.array([0.0, 0.0, q, qs, 0.0, 0.0, w1, w2])


def test_the_planar_gait_is_a_3d_gait_with_the_planar_in_plane_eigenvalues(planar_gait):
    w3 = pw.Walker3D.from_planar(planar_walker(), radii=(0.33, 0.06))
    g3 = pw.find_gait(w3, in_3d(planar_gait.state), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(g3.state, in_3d(planar_gait.state), atol=1e-9)
    assert abs(g3.period - planar_gait.period) < 1e-9
    # the section eigenvalues: the three planar ones, and four out of plane
    ev = list(g3.section_eigenvalues)
    for lam in planar_gait.section_eigenvalues:
        k = int(np.argmin([abs(e - lam) for e in ev]))
        assert abs(ev.pop(k) - lam) < 1e-8
    assert len(ev) == 4
    # the planar gait is unstable in 3-D (the thesis's finding)
    assert max(abs(e) for e in ev) > 1.0
    assert g3.stable is False
    # the full 8 x 8 set has the section's exact zero
    assert min(abs(g3.eigenvalues)) < 1e-9
    # the step length is the planar one (rolling included)
    assert abs(g3.step_length - planar_gait.step_length) < 1e-9


def test_on_level_ground_heading_is_exactly_neutral():
    # rotating a step about the slope normal changes nothing but the heading,
    # which the mirror flips: d(next)/d(heading) = -e_heading
    w = pw.Walker3D.mcgeer(slope=0.0, hip_spacing=0.0)  # lateral offsets and tilted inertia
    x = w.lift(w.project([0.01, 0.0, 0.3, -0.3, 0.0, 0.0, -0.4, -0.28]))
    s = w.stride(x, jacobian=True)
    assert s.ok
    expected = np.zeros(8)
    expected[0] = -1.0
    np.testing.assert_allclose(s.jacobian[:, 0], expected, atol=1e-9)
    # and the map commutes with the rotation
    turned = x.copy()
    turned[0] += 0.3
    s2 = w.stride(turned)
    np.testing.assert_allclose(s2.state[1:], s.state[1:], atol=1e-9)
    assert abs(s2.state[0] - (s.state[0] - 0.3)) < 1e-9


def walking_3d(planar_gait: pw.Gait, **kw: float) -> tuple[pw.Walker3D, np.ndarray]:
    """A 3-D walker with hip spacing and lateral offsets, and a state from
    which it takes a step (the planar gait, slightly leaned and turned)."""
    leg = pw.Leg3D(1.0, 1.0, 0.37, 0.01, 0.02, radii=(0.33, 0.326, 0.06))
    w = pw.Walker3D(0.032, leg, hip_spacing=0.1, foot_radius=0.3, **kw)
    x = in_3d(planar_gait.state)
    x[0], x[1], x[4], x[5] = 0.02, 0.005, 0.01, -0.01
    return w, w.lift(w.project(x))


def test_variational_jacobian_matches_finite_differences(planar_gait):
    w, x = walking_3d(planar_gait, hip_stiffness=0.1, hip_damping=0.02, steering_damping=0.05)
    s = w.stride(x, jacobian=True)
    assert s.ok
    fd = np.empty((8, 8))
    h = 1e-6
    for j in range(8):
        e = np.zeros(8)
        e[j] = h
        fd[:, j] = (w.stride(x + e).state - w.stride(x - e).state) / (2 * h)
    np.testing.assert_allclose(s.jacobian, fd, atol=1e-6)


def test_energy_is_conserved_during_a_swing_and_lost_at_heelstrike(planar_gait):
    w, x = walking_3d(planar_gait, hip_stiffness=0.2)
    traj = w.simulate(x, steps=1, rtol=1e-12, atol=1e-12)
    assert traj.status == "ok"
    e = np.array([w.energy(s) for s in traj.states[:-1]])
    assert np.max(np.abs(e - e[0])) < 1e-10
    rep = w.heelstrike_report(traj.states[-2])
    assert rep.kinetic_after < rep.kinetic_before
    assert rep.collision_loss > 0
    assert rep.impulse[2] > 0  # the ground pushes
    assert rep.stance_knee_impulse is None  # straight legs


def test_angular_momentum_about_the_new_contact_is_conserved_through_heelstrike(planar_gait):
    w, x = walking_3d(planar_gait)
    step = w.stride(x, rtol=1e-12, atol=1e-12)
    assert step.ok
    # both states with the stance disk centre at the origin: momenta about
    # each one's own contact point do not depend on where the walker stands
    before, after = step.before_impact, step.state
    h_before, _ = w.angular_momenta(before, w.points(before)[4])
    h_after, _ = w.angular_momenta(after, w.points(after)[3])
    # the new state is mirrored (y -> -y): an axial vector maps to (-x, y, -z)
    np.testing.assert_allclose(h_before, [-h_after[0], h_after[1], -h_after[2]], atol=1e-12)


def test_inertia_parameters_give_the_thesis_radii():
    d = (0.562244, 0.072705, 0.070994)
    leg = pw.Leg3D.from_inertia_parameters(1.0, 1.0, 0.38, 0.0, 0.0, d, (0.0, 0.0, 0.0))
    i = leg.inertia_matrix()
    # d1 along the leg: transverse sqrt((d1^2 + d_j^2)/3), twist sqrt((d2^2 + d3^2)/3)
    # (thesis axes: down the leg, forward, -y)
    assert math.isclose(math.sqrt(i[0, 0]), math.sqrt((d[0] ** 2 + d[2] ** 2) / 3), rel_tol=1e-12)
    assert math.isclose(math.sqrt(i[1, 1]), math.sqrt((d[0] ** 2 + d[1] ** 2) / 3), rel_tol=1e-12)
    assert math.isclose(math.sqrt(i[2, 2]), math.sqrt((d[1] ** 2 + d[2] ** 2) / 3), rel_tol=1e-12)
    tilted = pw.Walker3D.mcgeer().leg.inertia_matrix()
    ev = np.sort(np.linalg.eigvalsh(tilted))
    expect = np.sort(
        [(d[1] ** 2 + d[2] ** 2) / 3, (d[0] ** 2 + d[2] ** 2) / 3, (d[0] ** 2 + d[1] ** 2) / 3]
    )
    np.testing.assert_allclose(ev, expect, rtol=1e-12)


def test_continuation_in_hip_spacing_leaves_the_plane(planar_gait):
    w3 = pw.Walker3D.from_planar(planar_walker(), radii=(0.33, 0.06))
    g3 = pw.find_gait(w3, in_3d(planar_gait.state))
    b = pw.continuation(w3, g3, "hip_spacing", stop=0.02, max_points=60)
    assert b.values[-1] >= 0.02 - 1e-12
    # heading and bank no longer zero: a 3-D gait, checked as a fixed point
    x = b.states[-1]
    assert abs(x[0]) > 1e-3 and abs(x[1]) > 1e-5
    w = w3.replace(hip_spacing=float(b.values[-1]))
    g = pw.find_gait(w, x)
    np.testing.assert_allclose(g.state, x, atol=1e-8)


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="leg"):
        pw.Walker3D(0.03, leg="thin")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="foot_radius"):
        pw.Walker3D(0.03, pw.Leg3D(), foot_radius=1.5)
    with pytest.raises(ValueError, match="steering_damping"):
        pw.Walker3D(0.03, pw.Leg3D(), steering_damping=-1.0)
    with pytest.raises(ValueError, match="inertia"):
        pw.Leg3D(inertia=((1.0, 0.5, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
    with pytest.raises(ValueError, match="x"):
        pw.Walker3D.mcgeer().stride([0.0, 0.1])
    with pytest.raises(ValueError, match="param"):
        pw.Walker3D.mcgeer().replace(**{"leg.colour": 1.0})
    # a state no walker can fall from without a status
    s = pw.Walker3D.mcgeer().stride([0.0, 1.2, 0.3, -0.3, 0.0, 0.0, -0.4, -0.3])
    assert s.status == "fell" and s.reason


def test_the_analyses_run_on_the_3d_walker():
    import pickle
    from concurrent.futures import ThreadPoolExecutor

    w = pw.Walker3D.mcgeer()
    g = pw.find_gait(w, "reference")
    one = w.stride(g.state).state
    # a diagram over the hip spring: the first kept point after no transient
    # is one stride; executors give the same numbers
    d = pw.bifurcation_diagram(
        w, "hip_stiffness", [0.0, 0.05, 0.1], transient=0, keep=2, x0=g.state
    )
    np.testing.assert_allclose(d.points[0, 0], one, atol=1e-12)
    with ThreadPoolExecutor(2) as ex:
        d2 = pw.bifurcation_diagram(
            w,
            "hip_stiffness",
            [0.0, 0.05, 0.1],
            transient=0,
            keep=2,
            x0=g.state,
            executor=ex,
            chunk_len=1,
        )
    # (the first value starts from x0 in both splits)
    np.testing.assert_array_equal(d.points[0], d2.points[0])
    # a Poincare section starts with the same stride
    sec = pw.poincare_section(w, g.state, 3)
    np.testing.assert_allclose(sec.states[0], one, atol=1e-12)
    # a basin in heading and bank: the gait is unstable, so nearby starts fall
    # or stay undecided within three strides, none converges
    b = pw.basin(w, g, ("heading", "bank"), ((-0.45, -0.38), (0.0, 0.05)), 3, 3)
    assert b.codes.shape == (3, 3)
    assert not np.any(b.codes == 1)
    # continuation in a leg field
    br = pw.continuation(w, g, "leg.com", stop=0.385, max_points=8)
    assert br.values[-1] > 0.38
    # models pickle (rebuilt from their parameters on a worker)
    w2 = pickle.loads(pickle.dumps(w))
    np.testing.assert_array_equal(w2.stride(g.state).state, one)


def test_3d_walkers_and_their_results_go_to_files_and_back(tmp_path):
    w = pw.Walker3D.mcgeer(hip_stiffness=0.1)
    g = pw.find_gait(w, "reference")
    f = tmp_path / "mcgeer3d.toml"
    f.write_text(w.to_toml())
    w2 = pw.load_model(f)
    assert w2.params == w.params
    np.testing.assert_array_equal(w2.stride(g.state).state, w.stride(g.state).state)
    # a leg given by radii of gyration round-trips too
    w3 = pw.Walker3D.from_planar(planar_walker(), hip_spacing=0.05, radii=(0.33, 0.06))
    (tmp_path / "planar3d.toml").write_text(w3.to_toml())
    assert pw.load_model(tmp_path / "planar3d.toml").params == w3.params
    g.save(tmp_path / "gait.json")
    back = pw.load(tmp_path / "gait.json")
    np.testing.assert_array_equal(back.state, g.state)
    assert back.model.params == w.params


def test_out_of_range_parameters_name_the_argument():
    # the limits the walker's description has, named by the parameter
    leg = pw.Leg3D()
    for kw, name in (
        ({"hip_mass": 1e13}, "hip_mass"),
        ({"gravity": 1e7}, "gravity"),
        ({"hip_spacing": 2e6}, "hip_spacing"),
        ({"leg": pw.Leg3D(mass=1e13)}, "leg.mass"),
        ({"leg": pw.Leg3D(com=-2e6)}, "leg.com"),
        ({"leg": pw.Leg3D(com_outward=2e6)}, "leg.com_outward"),
    ):
        with pytest.raises(ValueError, match=f"^{name}:"):
            pw.Walker3D(0.03, **{"leg": leg, **kw})
