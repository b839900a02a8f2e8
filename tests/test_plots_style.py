"""Figures say what they show: every axis a quantity with its unit (from a
registry of each model's state entries, not guessed from the names), titles
that fit and name the model with a swept parameter as a range, a legend
entry for every kind of mark, animations with axes, units, the model, the
time and two leg colours."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

import passivewalk as pw  # noqa: E402
from passivewalk import plotting  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


MODELS = [
    pw.Simplest(0.009),
    pw.RimlessWheel(0.1),
    pw.Walker2D.compass_goswami(),
    pw.Walker2D.mcgeer_kneed(),
    pw.Walker2D.garcia_tuned(release_swing_knee=True),
    pw.Walker3D.mcgeer(),
]


@pytest.mark.parametrize("model", MODELS, ids=lambda m: getattr(m, "source", "") or repr(m))
def test_every_state_entry_has_a_quantity_and_unit(model):
    rates = {n for n in model.internal_names if n.endswith("_rate")}
    time = "s" if model.gravity() != 1.0 else r"$\sqrt{l/g}$"
    for name in model.internal_names:
        what, unit = plotting.state_quantity(model, name)
        assert what and unit
        if name in rates:
            assert unit == f"rad / {time}", name
        elif name.startswith("stance_disk"):
            assert unit == "l", name
        else:
            assert unit == "rad", name
        assert plotting.state_label(model, name) == f"{name} [{unit}]"
    with pytest.raises(ValueError, match="name"):
        plotting.state_quantity(model, "no_such_entry")


def test_3d_rates_are_rates_not_angles():
    # name-substring guessing labelled these rad
    m = pw.Walker3D.mcgeer()
    assert plotting.state_label(m, "heading_rate") == r"heading_rate [rad / $\sqrt{l/g}$]"
    assert plotting.state_label(m, "pitch_stance_rate").endswith(r"[rad / $\sqrt{l/g}$]")
    assert plotting.param_label(m, "hip_spacing") == "hip_spacing [l]"
    assert plotting.param_label(pw.Walker2D.garcia_physical(), "leg.mass") == "leg.mass [kg]"
    assert plotting.param_label(m, "slope") == "slope [rad]"


def test_long_titles_wrap_between_phrases():
    title = (
        "McGeer 1990, passive walking with knees, slope 0.0456, foot radius 0.2: "
        "one step of the reference gait"
    )
    text = plotting.wrap_title(title, 50)
    lines = text.split("\n")
    assert len(lines) >= 2 and all(len(line) <= 50 for line in lines)
    assert "slope 0.0456" in text and text.replace("\n", " ") == title
    m = pw.Walker2D.mcgeer_kneed()
    traj = m.simulate(pw.find_gait(m, "reference").state, steps=1, dt=0.02)
    fig, ax = plt.subplots(figsize=(5, 3))
    plotting.plot_strobe(traj, ax=ax, title=title)
    assert "\n" in ax.get_title()


def test_angles_legend_names_heelstrikes_and_kneestrikes():
    m = pw.Walker2D.mcgeer_kneed()
    traj = m.simulate(pw.find_gait(m, "reference").state, steps=2, dt=0.02)
    ax = plotting.plot_angles(traj)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels.count("heelstrike") == 1 and labels.count("kneestrike") == 1
    assert "swing shank angle (q_swing_shank)" in labels
    assert ax.get_ylabel().endswith("[rad]") and ax.get_xlabel() == r"time [$\sqrt{l/g}$]"
    ax = plotting.plot_angles_3d(
        pw.Walker3D.mcgeer().simulate(pw.Walker3D.mcgeer().guess("reference"), 1, dt=0.1)
    )
    assert "heelstrike" in [t.get_text() for t in ax.get_legend().get_texts()]
    assert "3-D walker" in ax.get_title() and ax.get_xlabel().startswith("time [")


def test_branch_and_bifurcation_titles_show_the_swept_range():
    s = pw.Simplest(0.009)
    b = pw.continuation(s, pw.find_gait(s, "long"), "slope", stop=0.0165)
    ax = plotting.plot_branch(b)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "period doubling" in labels and "period 1, stable" in labels
    assert ax.get_xlabel() == "slope [rad]"
    assert ax.get_ylabel() == "theta [rad] after heelstrike"
    assert f"slope 0.009 to {b.values[-1]:.6g}" in ax.get_title()
    d = pw.bifurcation_diagram(pw.Simplest(0.016), "slope", [0.016, 0.017, 0.0196], 30, 5)
    ax = plotting.plot_bifurcation_diagram(d)
    title = ax.get_title()
    assert "slope 0.016 to 0.0196" in title and "slope 0.016:" not in title
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "the last 5 strides per value" in labels
    assert ax.get_xlabel() == "slope [rad]"
    # a parameter the description does not otherwise mention is added as a range
    text = plotting.describe_model(pw.Simplest(0.009), "swings", [1, 3])
    assert text.endswith("swings 1 to 3")


def test_animation_has_axes_units_model_time_and_two_leg_colours(tmp_path):
    m = pw.Walker2D.mcgeer_kneed()
    traj = m.simulate(pw.find_gait(m, "reference").state, steps=2, dt=0.02)
    anim = plotting.animate(traj, str(tmp_path / "walk.gif"), frames=12, fps=10)
    fig = anim._fig
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x, horizontal [l]" and ax.get_ylabel() == "y, vertical [l]"
    assert ax.get_title().startswith("McGeer 1990")
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[:2] == ["leg 1 (stance first)", "leg 2 (swing first)"]
    legs = [ln for ln in ax.lines if len(ln.get_xdata()) == 3]  # hip, knee, foot
    assert len(legs) == 2
    colours = []
    clock = [t for t in ax.texts if t.get_transform() is ax.transAxes][0]
    for j in (0, 11):
        anim._func(j)
        colours.append([ln.get_color() for ln in legs])
        assert clock.get_text().startswith("t = ") and r"$\sqrt{l/g}$" in clock.get_text()
    assert set(colours[0]) == {"C0", "C1"}
    # the last frame is in the second step: the legs have swapped roles
    assert colours[1] == colours[0][::-1]


def test_3d_strobe_has_units_a_legend_and_faint_feet():
    m = pw.Walker3D.mcgeer()
    traj = m.simulate(pw.find_gait(m, "reference").state, steps=2, dt=0.1)
    ax = plotting.plot_strobe_3d(traj, frames=6)
    assert ax.get_xlabel() == "x, downhill [l]" and ax.get_zlabel() == "z, slope normal [l]"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"leg 1 (stance first)", "leg 2 (swing first)", "footprints"} <= set(labels)
    disks = [ln for ln in ax.lines if len(ln.get_xdata()) > 10]
    assert disks and all((ln.get_alpha() or 1.0) < 0.5 for ln in disks)
    assert "3-D walker" in ax.get_title() and "strobe" in ax.get_title()


def test_one_title_size_everywhere():
    s = pw.Simplest(0.009)
    g = pw.find_gait(s, "long")
    traj = s.simulate(g.state, steps=1, dt=0.05)
    axes = [plotting.plot_angles(traj), plotting.plot_strobe(traj)]
    m = pw.Walker3D.mcgeer()
    t3 = m.simulate(m.guess("reference"), 1, dt=0.1)
    axes += [plotting.plot_strobe_3d(t3), plotting.plot_angles_3d(t3)]
    sizes = {ax.title.get_fontsize() for ax in axes}
    assert sizes == {plotting.TITLE_SIZE}


def test_cli_figures_title_the_swept_range(tmp_path, monkeypatch, capsys):
    from matplotlib.figure import Figure

    from passivewalk import cli

    titles: dict[str, str] = {}
    save = Figure.savefig

    def record(self, fname, *a, **kw):
        titles[str(fname).rsplit("/", 1)[-1]] = self.axes[0].get_title()
        return save(self, fname, *a, **kw)

    monkeypatch.setattr(Figure, "savefig", record)
    args = ["bifurcate", "--from", "0.013", "--to", "0.0195", "--values", "4"]
    assert cli.main([*args, "--transient", "10", "--keep", "4", "--out", str(tmp_path)]) == 0
    assert cli.main(["continue", "--stop", "0.0172", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    # the swept slope is a range, not the model's one value (0.009)
    assert titles["bifurcation.png"].startswith("simplest walker, slope 0.013 to 0.0195")
    assert "slope 0.009," not in titles["bifurcation.png"]
    assert titles["branch.png"].startswith("simplest walker, slope 0.009 to 0.0172")


def test_rimless_strobe_names_its_spokes():
    w = pw.RimlessWheel(0.1)
    traj = w.simulate(pw.find_gait(w).state, steps=2, dt=0.05)
    ax = plotting.plot_strobe(traj, frames=6)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "stance spoke, odd steps",
        "stance spoke, even steps",
    ]
