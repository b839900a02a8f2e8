"""Plots fit for a paper: legends, two-coloured strobes with a time key,
every branch of a cascade, titles naming the model and its parameters,
time in the model's units."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import passivewalk as pw  # noqa: E402
from passivewalk import plotting  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def walker_and_gait():
    w = pw.Simplest(0.009)
    return w, pw.find_gait(w, "long")


def test_basin_legend_names_every_outcome(walker_and_gait):
    w, g = walker_and_gait
    b = pw.basin(w, g, (0, 1), ((0.17, 0.23), (-0.22, -0.18)), 12, 20)
    ax = plotting.plot_basin(b)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(t.startswith("converged") for t in labels)
    assert any(t.startswith("fell") for t in labels)
    assert any(t.startswith("undecided after 20 strides") for t in labels)
    assert "gait cycle" in labels
    assert ax.get_title() == "simplest walker, slope 0.009: basin of attraction"
    assert ax.get_xlabel() == "theta [rad]"


def test_strobe_two_leg_colours_that_swap_at_heelstrike_and_a_time_key(walker_and_gait):
    w, g = walker_and_gait
    traj = w.simulate(g.state, steps=2, dt=0.01)
    ax = plotting.plot_strobe(traj, frames=12)
    legs = [ln for ln in ax.lines if len(ln.get_xdata()) == 2 and ln.get_color() != "k"]
    blue = [ln for ln in legs if ln.get_color()[2] > ln.get_color()[0]]
    orange = [ln for ln in legs if ln.get_color()[0] > ln.get_color()[2]]
    assert len(blue) == len(orange) == len(legs) // 2 > 0
    key = [t.get_text() for t in ax.get_legend().get_texts()]
    assert key == ["leg 1 (stance first)", "leg 2 (swing first)"]
    colorbars = [a for a in ax.figure.axes if a is not ax]
    assert colorbars and "time" in colorbars[0].get_ylabel()
    place = plotting._Placement(traj)
    assert place.step_index(0) == 0 and place.step_index(len(traj.times) - 2) == 1


def test_time_in_the_models_units():
    si = pw.Walker2D.compass_goswami()
    g = pw.find_gait(si, "reference")
    ax = plotting.plot_angles(si.simulate(g.state, steps=1, dt=0.01))
    assert ax.get_xlabel() == "time [s]"
    assert "Goswami" in ax.get_title() and "slope 0.0523599" in ax.get_title()
    w = pw.Simplest(0.009)
    ax = plotting.plot_angles(w.simulate(pw.find_gait(w).state, steps=1, dt=0.05))
    assert "sqrt{l/g}" in ax.get_xlabel()


def test_continuation_plot_draws_every_branch_of_a_cascade(walker_and_gait):
    w, g = walker_and_gait
    b1 = pw.continuation(w, g, "slope", stop=0.0172)
    b2 = b1.switch(b1.period_doublings[0], stop=0.0172)
    ax = plotting.plot_branch([b1, b2])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"period 1, stable", "period 1, unstable", "period 2, stable"} <= set(labels)
    drawn = [np.asarray(ln.get_xdata()) for ln in ax.lines if len(ln.get_xdata()) > 2]
    assert any(np.isclose(x.min(), b2.values.min()) for x in drawn)
    assert ax.get_title().startswith("simplest walker, slope 0.009")
    with pytest.raises(ValueError, match="branch"):
        plotting.plot_branch([])


def test_every_plot_is_titled_with_its_model():
    m = pw.Simplest(0.0189)
    sec = pw.poincare_section(m, pw.find_gait(pw.Simplest(0.0185)).state, 500)
    ax = plotting.plot_poincare_section(sec)
    assert ax.get_title() == "simplest walker, slope 0.0189: Poincare section, 500 points"
    d = pw.bifurcation_diagram(m, "slope", [0.016, 0.017], 20, 5)
    assert "simplest walker" in plotting.plot_bifurcation_diagram(d).get_title()
    ax = plotting.plot_box_counting(
        pw.box_counting_dimension(np.random.default_rng(0).random((4000, 2)))
    )
    assert "dimension" in ax.get_title()
    assert plotting.plot_angles(m.simulate(sec.states[0], 1), title="mine").get_title() == "mine"
