"""Walkers from descriptions (data): the planar presets described agree with
the hand-built walkers; a walker made up here, which no preset has, runs
through the gait search, continuation in a field by its dotted path, files
and the physics checks with no package code written for it."""

from __future__ import annotations

import copy
import json
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

import passivewalk as pw
from passivewalk.described import DescribedWalker, parameters, with_parameter

W = pw.Walker2D
PRESETS = {
    "compass_goswami": W.compass_goswami,
    "mcgeer_straight": W.mcgeer_straight,
    "mcgeer_kneed": W.mcgeer_kneed,
    "garcia_physical": W.garcia_physical,
}
EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "walkers"


def three_link() -> dict:
    """A walker no preset has: a compass gait walker with round feet and a
    torso (a third body on a sprung, damped hip joint, free to pitch),
    the hip mass on the stance leg, the torso's mass above the hip."""
    leg = {"mass": 0.1, "gyration": 0.2, "com": [0.0, 0.0, 0.5]}
    return {
        "name": "compass_with_torso",
        "slope": 0.02,
        "bodies": [
            dict(leg, name="stance_leg", point_masses=[{"mass": 1.0, "at": [0.0, 0.0, 1.0]}]),
            dict(
                leg,
                name="swing_leg",
                parent="stance_leg",
                joint={"origin": [0.0, 0.0, 1.0]},
                com=[0.0, 0.0, -0.5],
            ),
            {
                "name": "torso",
                "parent": "stance_leg",
                "joint": {"origin": [0.0, 0.0, 1.0], "stiffness": 0.0, "damping": 0.0},
                "mass": 0.05,
                "gyration": 0.1,
                "com": [0.0, 0.0, 0.0],
            },
        ],
        "points": [
            {"name": "stance_foot_centre", "body": "stance_leg", "local": [0.0, 0.0, 0.0]},
            {"name": "hip", "body": "stance_leg", "local": [0.0, 0.0, 1.0]},
            {"name": "swing_foot_centre", "body": "swing_leg", "local": [0.0, 0.0, -1.0]},
        ],
        "contacts": [
            {"name": "stance_foot", "body": "stance_leg", "centre": "stance_foot_centre"},
            {"name": "swing_foot", "body": "swing_leg", "centre": "swing_foot_centre"},
        ],
        "stance": "stance_foot",
        "initial_mode": "swing",
        "modes": [
            {
                "name": "swing",
                "guards": [
                    {
                        "name": "heelstrike",
                        "kind": {"type": "contact_height", "contact": "swing_foot"},
                        "direction": "falling",
                        "accept": [
                            {"point": "swing_foot_centre", "of": "hip"},
                            {"point": "hip", "of": "stance_foot_centre"},
                        ],
                        "outcome": {"type": "impact", "impact": "heelstrike"},
                    },
                    {
                        "name": "fall",
                        "kind": {"type": "point_height", "point": "hip"},
                        "direction": "falling",
                        "outcome": {"type": "fall", "reason": "hip reached the ground"},
                    },
                ],
            }
        ],
        "impacts": [{"name": "heelstrike", "contact": "swing_foot"}],
        "swap": [{"from": "swing_leg"}, {"from": "stance_leg"}, {"from": "torso"}],
        "section": {"contact": "swing_foot", "removes": "swing_leg"},
    }


def torso_walker(stiffness: float = 0.5, damping: float = 0.0) -> DescribedWalker:
    """The three-link walker, its torso balanced on the hip (centre of mass
    at the joint) and held to the stance leg by a spring."""
    d = three_link()
    d["bodies"][2]["joint"]["stiffness"] = stiffness
    d["bodies"][2]["joint"]["damping"] = damping
    return DescribedWalker(d)


# ----- the presets described ------------------------------------------------


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_described_preset_walks_the_same_gait(name):
    w = PRESETS[name]()
    d = w.describe()
    g0 = pw.find_gait(w)
    g = pw.find_gait(d)
    assert g.period == pytest.approx(g0.period, rel=1e-10, abs=0)
    e0 = np.sort_complex(np.asarray(g0.section_eigenvalues, dtype=complex))
    e = np.sort_complex(np.asarray(g.section_eigenvalues, dtype=complex))
    # the described section keeps what the planar one keeps
    assert e.shape == e0.shape
    np.testing.assert_allclose(e, e0, atol=1e-8)
    assert g.stable == g0.stable


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_described_stride_and_jacobian_agree(name):
    w = PRESETS[name]()
    d = w.describe()
    g0 = pw.find_gait(w)
    # a state off the gait, carried into the description's layout
    z = w.project(g0.state) * np.linspace(0.97, 1.02, w.section_dim)
    x = w.lift(z)
    xi = w.internal_state(x)
    from passivewalk.planar import _described_state

    xd = _described_state(xi, w.kneed, w._params["knee_stop"])
    a = w.stride(x, 1e-12, 1e-12, jacobian=True)
    b = d.stride(d.lift(d.project(xd)), 1e-12, 1e-12, jacobian=True)
    assert b.status == a.status == "ok"
    assert b.period == pytest.approx(a.period, rel=1e-11)
    end = _described_state(w.internal_state(a.state), w.kneed, w._params["knee_stop"])
    np.testing.assert_allclose(d.project(b.state), d.project(end), atol=1e-11)
    # the section Jacobian's eigenvalues (layout-free)
    ja = w.project_jacobian(a.state) @ a.jacobian @ w.lift_jacobian(z)
    jb = d.project_jacobian(b.state) @ b.jacobian @ d.lift_jacobian(d.project(xd))
    np.testing.assert_allclose(
        np.sort(np.abs(np.linalg.eigvals(jb))), np.sort(np.abs(np.linalg.eigvals(ja))), atol=1e-9
    )


def test_walker_files_reproduce_the_presets():
    """examples/walkers: each file's gait equals its preset's to 1e-10."""
    for file, preset in (
        ("compass.toml", W.compass_goswami),
        ("mcgeer_kneed.toml", W.mcgeer_kneed),
        ("mcgeer_3d.toml", pw.Walker3D.mcgeer),
    ):
        model = pw.load_model(EXAMPLES / file)
        assert isinstance(model, DescribedWalker)
        g = pw.find_gait(model)
        g0 = pw.find_gait(preset())
        assert g.period == pytest.approx(g0.period, rel=1e-10, abs=0)
        assert abs(g.step_length - g0.step_length) < 1e-10
        np.testing.assert_allclose(
            np.sort(np.abs(g.section_eigenvalues)),
            np.sort(np.abs(g0.section_eigenvalues)),
            atol=1e-9,
        )
        # and the file is what the preset describes (one source of truth)
        assert model.description == preset().describe().description


# ----- descriptions as data ------------------------------------------------------


def test_toml_round_trip_and_pickle(tmp_path):
    for walker in (torso_walker(), W.mcgeer_kneed().describe(), W.garcia_physical().describe()):
        text = walker.to_toml()
        path = tmp_path / "walker.toml"
        path.write_text(text)
        back = pw.load_model(path)
        assert back == walker
        assert back.description == walker.description
        assert back.reference_gait == walker.reference_gait
        assert pickle.loads(pickle.dumps(walker)) == walker


def test_errors_name_the_field():
    d = three_link()
    del d["bodies"][1]["mass"]
    with pytest.raises(ValueError, match=r"bodies\[1\]: missing field `mass`"):
        DescribedWalker(d)
    d = three_link()
    d["bodies"][2]["parent"] = "pelvis"
    with pytest.raises(ValueError, match=r"bodies\[2\]\.parent: no body named \"pelvis\""):
        DescribedWalker(d)
    d = three_link()
    d["modes"][0]["guards"][0]["kind"]["contact"] = "left_foot"
    with pytest.raises(ValueError, match=r"modes\[0\]\.guards\[0\]\.kind\.contact"):
        DescribedWalker(d)
    d = three_link()
    d["bodies"][0]["gyration"] = math.nan
    with pytest.raises(ValueError, match="description"):
        DescribedWalker(d)
    with pytest.raises(ValueError, match="description: must be a mapping"):
        DescribedWalker(3)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="param: 'bodies.arm.mass' is not a numeric field"):
        torso_walker().replace(**{"bodies.arm.mass": 1.0})


def test_parameters_by_dotted_path():
    d = three_link()
    p = parameters(d)
    assert p["slope"] == 0.02
    assert p["bodies.stance_leg.point_masses[0].mass"] == 1.0
    assert p["points.hip.local[2]"] == 1.0
    assert p["bodies.torso.joint.origin[2]"] == 1.0
    assert not any(k.startswith("swap") or k.endswith("sign") for k in p)
    e = with_parameter(d, "bodies.torso.joint.stiffness", 2.5)
    assert parameters(e)["bodies.torso.joint.stiffness"] == 2.5
    assert d == three_link()  # a copy: the original untouched


# ----- a walker no preset has --------------------------------------------------------


def test_made_up_walker_runs_everything(tmp_path):
    """find_gait with default arguments, continuation in a field by its
    dotted path, save and load: nothing in the package knows this walker."""
    walker = torso_walker(0.5, 0.05)
    g = pw.find_gait(walker)
    assert g.residual < 1e-9
    assert g.period > 0 and g.step_length != 0
    # a fixed point, checked by one more stride
    step = walker.stride(g.state, 1e-12, 1e-12)
    np.testing.assert_allclose(walker.project(step.state), walker.project(g.state), atol=1e-9)
    branch = pw.continuation(walker, g, "bodies.torso.joint.stiffness", stop=0.8, step=0.05)
    values = np.asarray(branch.values)
    assert values.max() >= 0.8 - 1e-9
    # the end of the branch is a gait of the walker with that stiffness
    end = walker.replace(**{"bodies.torso.joint.stiffness": float(values[-1])})
    z = np.asarray(branch.states[-1])
    x = end.lift(z) if z.shape[0] == end.section_dim else z
    s = end.stride(x, 1e-12, 1e-12)
    np.testing.assert_allclose(end.project(s.state), end.project(x), atol=1e-8)
    path = g.save(tmp_path / "gait.json")
    back = pw.load(path)
    assert back == g
    assert back.model == walker


def test_energy_is_conserved_during_swing():
    g = pw.find_gait(torso_walker(0.5, 0.05))
    walker = torso_walker(0.5, 0.0)  # from the damped walker's gait state
    traj = walker.simulate(g.state, steps=1, rtol=1e-12, atol=1e-12, dt=0.01)
    rows = [i for i in range(len(traj.times)) if traj.times[i] < traj.event_times[0]]
    e = np.array([walker.energy(traj.states[i]) for i in rows])
    assert np.ptp(e) < 1e-9 * max(1.0, np.abs(e).max())
    # a damper takes energy: the same walk with one loses it, never gains
    damped = torso_walker(0.5, 0.2)
    x = g.state.copy()
    x[3 + 2] += 0.3  # the torso turning relative to the legs
    t2 = damped.simulate(x, steps=1, rtol=1e-12, atol=1e-12, dt=0.01)
    end = t2.event_times[0] if len(t2.event_times) else np.inf
    e2 = np.array([damped.energy(s) for t, s in zip(t2.times, t2.states, strict=True) if t < end])
    assert e2[-1] < e2[0] - 1e-6
    assert np.all(np.diff(e2) <= 1e-10)


def test_angular_momentum_about_the_new_contact_through_heelstrike():
    for walker in (torso_walker(0.5, 0.05), W.mcgeer_straight().describe()):
        g = pw.find_gait(walker)
        s = walker.stride(g.state, 1e-12, 1e-12)
        before, after = s.before_impact, s.state
        foot = walker.contact_point(before, "swing_foot")
        h_before = walker.angular_momentum(before, foot)
        # after the swap the new stance foot's contact, the same point
        h_after = walker.angular_momentum(after, walker.contact_point(after, "stance_foot"))
        assert h_after == pytest.approx(h_before, rel=1e-12, abs=1e-14)
        # and the heelstrike is a real loss of kinetic energy
        assert walker.kinetic_energy(after) < walker.kinetic_energy(before)


def test_skeleton_passes_through_the_named_points():
    for walker in (torso_walker(0.5, 0.05), W.garcia_physical().describe()):
        g = pw.find_gait(walker)
        pts = np.vstack(walker.skeleton(g.state))
        for name, p in walker.points(g.state).items():
            d = np.min(np.linalg.norm(pts - p, axis=1))
            assert d < 1e-12, name
        # the body origins are the joints: a child's origin is on its parent
        o = walker.body_origins(g.state)
        np.testing.assert_allclose(
            o[0], walker.point(g.state, walker.description["points"][0]["name"])
        )


def test_plots_of_a_described_walker(tmp_path):
    from passivewalk.plotting import animate, plot_strobe

    walker = W.mcgeer_kneed().describe()
    g = pw.find_gait(walker)
    traj = walker.simulate(g.state, steps=2, dt=0.02)
    ax = plot_strobe(traj)
    ax.figure.savefig(tmp_path / "strobe.png")
    assert "kneed" in ax.get_title() or ax.get_title()
    animate(traj, tmp_path / "walk.gif")
    assert (tmp_path / "walk.gif").stat().st_size > 0


def test_describe_keeps_the_reference_gait():
    w = W.mcgeer_kneed()
    d = w.describe()
    assert d.reference_gait is not None
    g = pw.find_gait(d, "reference")
    assert g.period == pytest.approx(pw.find_gait(w, "reference").period, rel=1e-10)
    assert json.loads(json.dumps(d.description)) == d.description


def test_made_up_walker_stride_jacobian_equals_finite_differences():
    """The exact (variational) stride Jacobian of a walker no preset has,
    at a generic state and at a symmetric one (legs mirror images, the torso
    upright and still: exact values where dual numbers can lose derivatives)."""
    walker = torso_walker(0.5, 0.05)
    g = pw.find_gait(walker)
    z0 = walker.project(g.state)
    symmetric = walker.project(walker.lift(np.array([0.2, 0.0, -0.2, -0.05, 0.0])))
    for z in (z0 * np.linspace(0.98, 1.03, z0.size), symmetric):
        x = walker.lift(z)
        step = walker.stride(x, 1e-13, 1e-13, jacobian=True)
        assert step.status == "ok"
        exact = walker.project_jacobian(step.state) @ step.jacobian @ walker.lift_jacobian(z)
        h = 1e-6
        fd = np.empty_like(exact)
        for j in range(z.size):
            e = np.zeros(z.size)
            e[j] = h
            a = walker.stride(walker.lift(z + e), 1e-13, 1e-13)
            b = walker.stride(walker.lift(z - e), 1e-13, 1e-13)
            fd[:, j] = (walker.project(a.state) - walker.project(b.state)) / (2 * h)
        np.testing.assert_allclose(exact, fd, atol=2e-6 * max(1.0, np.abs(exact).max()))


def test_named_parameters_set_both_legs():
    """A description's named parameters set several fields at once (both
    feet, both legs): a study in the feet's radius keeps the legs alike,
    and each point of it is a gait of the walker with that radius."""
    w = W.mcgeer_kneed().describe()
    assert w.params["foot_radius"] == 0.2
    r = w.replace(foot_radius=0.25)
    radii = {c["name"]: c["radius"] for c in r.description["contacts"]}
    assert radii == {"stance_foot": 0.25, "swing_foot": 0.25}
    g = pw.find_gait(w)
    study = pw.parameter_study(w, g, "foot_radius", 0.25)
    end = w.replace(foot_radius=float(study.values[-1]))
    x = (
        end.lift(np.asarray(study.states[-1]))
        if len(study.states[-1]) == end.section_dim
        else study.states[-1]
    )
    s = end.stride(np.asarray(x), 1e-12, 1e-12)
    np.testing.assert_allclose(end.project(s.state), end.project(np.asarray(x)), atol=1e-8)
    # (only the radius: the feet's centres stay, so the legs get longer,
    # unlike Walker2D.replace(foot_radius=...), which keeps the leg length)
    bad = copy.deepcopy(w.description)
    bad["parameters"]["foot_radius"] = ["contacts.left_foot.radius"]
    with pytest.raises(ValueError, match="parameters.foot_radius: 'contacts.left_foot.radius'"):
        DescribedWalker(bad)


@pytest.mark.parametrize(
    ("preset", "n", "need"), [(W.mcgeer_straight, 8, 8), (W.mcgeer_kneed, 6, 5)]
)
def test_default_search_finds_gaits_of_walkers_a_user_builds(preset, n, need):
    """Defaults work: described walkers with random slopes, leg masses and
    radii of gyration, hip masses and foot radii (0.6 to 1.5 times the
    preset's) get a gait from find_gait(walker) alone; each is a fixed point
    of the stride map. (Measured: 20/20 straight, 19/20 kneed; the kneed
    failure a gait lost when the knees are freed.)"""
    base = preset().describe()
    rng = np.random.default_rng(7)
    found = 0
    for _ in range(n):
        changes = {"slope": float(rng.uniform(0.01, 0.06))}
        for name in ("leg.mass", "thigh.mass", "shank.mass", "leg.gyration", "thigh.gyration"):
            if name in base.params:
                changes[name] = float(base.params[name] * rng.uniform(0.6, 1.5))
        for name in ("shank.gyration", "hip_mass", "foot_radius"):
            if name in base.params:
                changes[name] = float(base.params[name] * rng.uniform(0.6, 1.5))
        walker = base.replace(**changes)
        try:
            g = pw.find_gait(walker)
        except pw.GaitNotFound:
            continue
        s = walker.stride(g.state, 1e-12, 1e-12)
        np.testing.assert_allclose(walker.project(s.state), walker.project(g.state), atol=1e-8)
        found += 1
    assert found >= need


def test_cli_describe_writes_a_walker_file_that_walks_like_the_preset(tmp_path, capsys):
    from passivewalk import cli

    out = tmp_path / "kneed.toml"
    assert cli.main(["describe", "--model", "mcgeer-kneed", "--out", str(out)]) == 0
    walker = pw.load_model(out)
    assert walker == W.mcgeer_kneed().describe()
    assert cli.main(["describe", "--model", str(out)]) == 0  # a walker file: itself
    assert capsys.readouterr().out.count("[[bodies]]") == 4
    assert cli.main(["describe", "--model", "simplest"]) == 2
    assert "not a walker of bodies" in capsys.readouterr().err
    out3 = tmp_path / "walker3d.toml"
    assert cli.main(["describe", "--model", "mcgeer-3d", "--out", str(out3)]) == 0
    assert pw.load_model(out3) == pw.Walker3D.mcgeer().describe()


def test_described_3d_walker_is_the_3d_preset():
    """McGeer's 3-D walker as a description (space = 3): the same strides
    and Jacobians as Walker3D; energy constant in the swing; the walker's
    angular momentum about the new contact kept through heelstrike,
    left-right mirrored (heading and bank change sign, so the momentum's x
    and z components do); a study in a named parameter."""
    w = pw.Walker3D.mcgeer()
    d = w.describe()
    assert d.space == 3 and d.state_names[:2] == ("heading", "bank")
    g = pw.find_gait(w)
    x = g.state * np.linspace(0.98, 1.02, g.state.size)
    a = w.stride(x, 1e-12, 1e-12, jacobian=True)
    b = d.stride(x, 1e-12, 1e-12, jacobian=True)
    np.testing.assert_allclose(b.state, a.state, atol=1e-12)
    np.testing.assert_allclose(b.jacobian, a.jacobian, atol=1e-10)
    traj = d.simulate(x, steps=1, rtol=1e-12, atol=1e-12, dt=0.02)
    end = traj.event_times[0]
    e = np.array([d.energy(s) for t, s in zip(traj.times, traj.states, strict=True) if t < end])
    assert np.ptp(e) < 1e-9
    s = d.stride(g.state, 1e-12, 1e-12)
    before = d.internal_state(s.before_impact)
    h_before = d.angular_momentum(before, d.contact_point(before, "swing_foot"))
    after = d.internal_state(s.state)
    h_after = d.angular_momentum(after, d.contact_point(after, "stance_foot"))
    np.testing.assert_allclose(h_after, h_before * np.array([-1.0, 1.0, -1.0]), atol=1e-12)
    study = pw.parameter_study(d, pw.find_gait(d), "foot_radius", w.params["foot_radius"] * 1.05)
    end = d.replace(foot_radius=float(study.values[-1]))
    z = np.asarray(study.states[-1])
    xe = end.lift(z) if z.size == end.section_dim else z
    se = end.stride(xe, 1e-12, 1e-12)
    np.testing.assert_allclose(end.project(se.state), end.project(xe), atol=1e-8)


def test_strobe_of_a_3d_description_keeps_the_landing_foot_in_place():
    """The side-view strobe of a described 3-D walker: the landing foot's
    contact just before heelstrike, the new stance contact just after it
    (still in the old step's frame) and at the new step's start are one
    point on the slope, for a walk of two steps and for one that ends at
    the heelstrike."""
    from passivewalk.plotting import _Placement

    d = pw.Walker3D.mcgeer().describe()
    g = pw.find_gait(d)
    for steps in (1, 2):
        traj = d.simulate(g.state, steps=steps, dt=0.25)
        place = _Placement(traj)
        t_hs = traj.event_times[0]
        at = np.nonzero(traj.times == t_hs)[0]
        before = at[0]

        def ground_x(i, contact, place=place, traj=traj):
            return place.origin(int(i))[0] + d.contact_point(traj.states[i], contact)[0]

        landing = ground_x(before, "swing_foot")
        for i in at[1:]:
            assert ground_x(i, "stance_foot") == pytest.approx(landing, abs=1e-9)


def test_3d_description_without_a_guess_finds_its_gait_from_the_plane():
    """find_gait on a 3-D description with no [gait] guess: its planar
    description's gait (from the side: no lateral offsets, the pitch
    inertia), placed in the plane, continued out of it. McGeer's 3-D gait,
    and that of a variant with heavier legs and larger feet."""
    w = pw.Walker3D.mcgeer()
    bare = DescribedWalker(w.describe().description)
    assert bare.reference_gait is None
    g = pw.find_gait(bare)
    assert g.period == pytest.approx(pw.find_gait(w).period, rel=1e-10)
    variant = bare.replace(**{"leg.mass": 1.2, "foot_radius": 0.32})
    gv = pw.find_gait(variant)
    s = variant.stride(gv.state, 1e-12, 1e-12)
    np.testing.assert_allclose(variant.project(s.state), variant.project(gv.state), atol=1e-8)
