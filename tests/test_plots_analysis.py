"""Plots of the analyses draw the results they are given."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import passivewalk as pw  # noqa: E402
from passivewalk import plotting  # noqa: E402


def test_branch_plot_splits_stable_and_unstable_parts():
    m = pw.Simplest(0.009)
    b = pw.continuation(m, pw.find_gait(m, "long"), "slope", stop=0.0165)
    fig, ax = plt.subplots()
    plotting.plot_branch(b, ax=ax)
    solid, dashed = ax.lines[0], ax.lines[1]
    xs = np.asarray(solid.get_xdata())
    ys = np.asarray(solid.get_ydata())
    yd = np.asarray(dashed.get_ydata())
    pd = b.period_doublings[0]
    # the branch points plus the located period doubling, on the curve
    np.testing.assert_array_equal(np.delete(xs, pd.index + 1), b.values)
    assert xs[pd.index + 1] == pd.value and ys[pd.index + 1] == pd.state[0]
    # solid exactly up to the period doubling, dashed from it on
    assert np.all(np.isfinite(ys[xs <= pd.value])) and np.all(np.isnan(ys[xs > pd.value]))
    assert np.all(np.isfinite(yd[xs >= pd.value])) and np.all(np.isnan(yd[xs < pd.value]))
    assert any(np.allclose(ln.get_xdata(), pd.value) for ln in ax.lines[2:])
    fig2, ax2 = plt.subplots()
    plotting.plot_eigenvalue_locus(b, ax=ax2)
    off = ax2.collections[0].get_offsets()
    np.testing.assert_allclose(off[:, 0], b.eigenvalues.real.ravel())
    plt.close("all")


def test_box_counting_basin_and_diagram_plots():
    t = np.random.default_rng(0).random(5000)
    bc = pw.box_counting_dimension(np.c_[t, t])
    fig, ax = plt.subplots()
    plotting.plot_box_counting(bc, ax=ax)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), bc.counts)
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    basin = pw.basin(m, g, (0, 1), ((0.18, 0.22), (-0.21, -0.19)), 8, 10)
    fig, ax = plt.subplots()
    plotting.plot_basin(basin, ax=ax)
    np.testing.assert_array_equal(ax.images[0].get_array(), basin.codes)
    d = pw.bifurcation_diagram(pw.Simplest(0.016), "slope", [0.016, 0.0196], transient=50, keep=8)
    fig, ax = plt.subplots()
    plotting.plot_bifurcation_diagram(d, ax=ax)
    y = np.asarray(ax.lines[0].get_ydata())
    np.testing.assert_array_equal(y[:8], d.points[0, :, 0])
    ps = pw.poincare_section(pw.Simplest(0.016), g.state, 20)
    fig, ax = plt.subplots()
    plotting.plot_poincare_section(ps, ax=ax)
    np.testing.assert_array_equal(ax.lines[0].get_xdata(), ps.points[:, 0])
    plt.close("all")
