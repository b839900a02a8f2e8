"""Stability studies: one-parameter eigenvalue studies along gait families,
the gradient search on the largest eigenvalue modulus, the sampled search."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

import passivewalk as pw

matplotlib.use("Agg")

# the simplest walker's long gait: first period doubling (tests/test_continuation.py)
PD1 = 0.0150884379


@pytest.fixture(scope="module")
def mcgeer() -> pw.Walker3D:
    return pw.Walker3D.mcgeer()


@pytest.fixture(scope="module")
def mcgeer_gait(mcgeer) -> pw.Gait:
    return pw.find_gait(mcgeer, "reference")


# ----- parameter studies -------------------------------------------------------


def test_study_in_slope_loses_stability_at_the_period_doubling():
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    values = np.linspace(0.009, 0.0165, 61)
    s = pw.parameter_study(m, g, "slope", values)
    assert s.end_reason == "reached every value" and np.all(np.isfinite(s.z1))
    # z1 crosses 1 where the continuation locates the period doubling
    i = int(np.nonzero(s.z1 > 1.0)[0][0])
    assert s.stable[:i].all() and not s.stable[i:].any()
    a, b = s.values[i - 1], s.values[i]
    assert a < PD1 < b
    # the definitions
    mods = np.sort(np.abs(s.eigenvalues), axis=1)[:, ::-1]
    np.testing.assert_array_equal(s.z1, mods[:, 0])
    np.testing.assert_array_equal(s.z2, mods[:, 1])
    np.testing.assert_allclose(s.stability_ratio, s.z1 / s.z2, rtol=1e-15)
    # the rows are find_gait's gaits
    for k in (0, 30, 60):
        ref = pw.find_gait(pw.Simplest(float(values[k])), "long")
        np.testing.assert_allclose(s.states[k], ref.state, atol=1e-9)
        np.testing.assert_allclose(s.eigenvalues[k], ref.section_eigenvalues, atol=1e-7)
        assert s.periods[k] == pytest.approx(ref.period, abs=1e-9)


def test_study_by_continuation_agrees_with_find_gait_and_the_values_form(mcgeer, mcgeer_gait):
    s = pw.parameter_study(mcgeer, mcgeer_gait, "hip_stiffness", 0.2, max_points=60)
    assert s.end_reason == "reached stop" and s.values[-1] == pytest.approx(0.2, abs=1e-12)
    assert s.eigenvalues.shape == (len(s), 7)
    # the hip spring improves stability somewhat: z1 falls from 4.36, stays above 1
    assert s.z1[0] == pytest.approx(mcgeer_gait.max_abs_eigenvalue, rel=1e-9)
    assert np.all(np.diff(s.z1) < 0) and s.z1[-1] > 1.0
    ref = pw.find_gait(mcgeer.replace(hip_stiffness=0.2), mcgeer_gait.state)
    np.testing.assert_allclose(s.eigenvalues[-1], ref.section_eigenvalues, atol=1e-7)
    np.testing.assert_allclose(s.states[-1], ref.state, atol=1e-9)
    grid = pw.parameter_study(mcgeer, mcgeer_gait, "hip_stiffness", [0.0, 0.1, 0.2])
    np.testing.assert_allclose(grid.z1[[0, 2]], s.z1[[0, -1]], rtol=1e-8)


def test_a_fold_in_hip_damping_has_an_eigenvalue_one(mcgeer, mcgeer_gait):
    s = pw.parameter_study(mcgeer, mcgeer_gait, "hip_damping", 0.05, step=0.002, max_points=60)
    assert len(s.folds) == 1
    f = s.folds[0]
    assert 0.0 < f.value < 0.05
    assert np.min(np.abs(f.eigenvalues - 1.0)) < 1e-6
    # the family turns back at the fold: no point lies beyond it
    assert s.values.max() <= f.value + 1e-9


def test_study_saves_loads_tabulates_and_plots(mcgeer, mcgeer_gait, tmp_path):
    s = pw.parameter_study(mcgeer, mcgeer_gait, "leg.com", [0.38, 0.37, 0.39])
    assert "leg.com" in repr(s) and len(repr(s)) < 300
    for name in ("s.json", "s.npz"):
        s.save(tmp_path / name)
        back = pw.load(tmp_path / name)
        assert isinstance(back, pw.ParameterStudy)
        np.testing.assert_array_equal(back.eigenvalues, s.eigenvalues)
        np.testing.assert_array_equal(back.stability_ratio, s.stability_ratio)
        assert back.model.params == mcgeer.params
    df = s.to_dataframe()
    assert list(df["leg.com"]) == [0.38, 0.37, 0.39] and "stability_ratio" in df
    from passivewalk.plotting import plot_parameter_study

    top, bottom = plot_parameter_study(s)
    assert "3-D walker" in top.get_title()
    assert bottom.get_xlabel() == "leg.com [l]"  # the parameter with its unit


def test_study_bad_input(mcgeer, mcgeer_gait):
    with pytest.raises(ValueError, match="param"):
        pw.parameter_study(mcgeer, mcgeer_gait, "knee", 0.1)
    with pytest.raises(ValueError, match="values_or_stop"):
        pw.parameter_study(mcgeer, mcgeer_gait, "slope", [0.03, float("nan")])
    with pytest.raises(ValueError, match="values_or_stop"):
        pw.parameter_study(mcgeer, mcgeer_gait, "slope", 0.032)
    for bad in (["a"], "0.05", [[0.03, 0.04]], []):
        with pytest.raises(ValueError, match="values_or_stop"):
            pw.parameter_study(mcgeer, mcgeer_gait, "slope", bad)
    with pytest.raises(ValueError, match="gait"):
        pw.parameter_study(mcgeer.replace(slope=0.05), mcgeer_gait, "slope", 0.06)


# ----- gradient search ---------------------------------------------------------

SIX = ["leg.com", "leg.com_forward", "leg.com_outward", "hip_stiffness", "hip_mass", "leg.mass"]


def _objective(model, z, **change):
    from passivewalk.stability import _fixed_point

    r = _fixed_point(model.replace(**change), z)
    assert r is not None
    return float(np.max(np.abs(np.linalg.eigvals(r[1]))))


def test_gradient_equals_differences_of_the_objective():
    # McGeer's walker with a hip spring (fig. 5.10's start); the objective's
    # differences re-converge the gait at p +- h, as the gradient's do
    m = pw.Walker3D.mcgeer(hip_stiffness=0.1)
    g = pw.find_gait(m, "reference")
    f, grad = pw.stability_gradient(m, g, SIX)
    assert f == pytest.approx(g.max_abs_eigenvalue, rel=1e-10)
    z = m.project(g.state)
    for i, name in enumerate(SIX):
        p = m.params[name] if "." not in name else getattr(m.leg, name.split(".")[1])
        h = 1e-4 * max(abs(p), 0.1)
        if name == "hip_mass":  # at 0, its lower limit: one-sided, second order
            f1, f2 = (_objective(m, z, **{name: p + k * h}) for k in (1, 2))
            cd = (-3 * f + 4 * f1 - f2) / (2 * h)
        else:
            cd = (_objective(m, z, **{name: p + h}) - _objective(m, z, **{name: p - h})) / (2 * h)
        assert grad[i] == pytest.approx(cd, rel=1e-5), name


def test_search_on_the_simplest_walker_lowers_the_modulus_and_stops_at_the_bound():
    # the long gait's complex pair shrinks with slope up to ~0.0128 (then splits,
    # and one real eigenvalue runs to -1 at the period doubling 0.0151): on
    # [0.004, 0.011] the minimum is the upper bound
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    r = pw.optimize_stability(m, g, ["slope"], bounds={"slope": (0.004, 0.011)})
    assert r.reason == "bound"
    assert r.params["slope"] == 0.011
    ref = pw.find_gait(pw.Simplest(0.011), "long")
    assert r.max_abs_eigenvalue == pytest.approx(ref.max_abs_eigenvalue, rel=1e-10)
    assert r.max_abs_eigenvalue < g.max_abs_eigenvalue
    assert r.gradient[0] < 0  # still falling: the bound holds it
    assert np.all(np.diff(r.history["objective"]) < 0)
    np.testing.assert_allclose(r.gait.state, ref.state, atol=1e-9)
    # two parameters: a hip spring only hurts (the gradient is positive), the corner
    r2 = pw.optimize_stability(
        m, g, ["slope", "hip_stiffness"], bounds=[(0.004, 0.011), (0.0, 1.0)]
    )
    assert r2.reason == "bound"
    assert r2.params == {"slope": 0.011, "hip_stiffness": 0.0}
    assert r2.gradient[1] > 0


def test_search_stops_at_a_vanishing_gradient_inside_the_bounds():
    # the straight-legged planar walker of tests/test_walker3d.py (stable in
    # the plane): its complex pair's modulus has a smooth minimum in hip mass
    planar = pw.Walker2D.straight(0.032, pw.Segment(1.0, 0.326, 1.0, 0.37, 0.0), foot_radius=0.3)
    g0 = pw.find_gait(planar, [0.3, -0.3, -0.4, -0.3])
    s = pw.parameter_study(planar, g0, "hip_mass", np.linspace(0.1, 0.6, 6))
    m = planar.replace(hip_mass=0.6)
    g = pw.find_gait(m, s.states[-1])
    r = pw.optimize_stability(m, g, ["hip_mass"], bounds={"hip_mass": (0.3, 2.0)})
    assert r.reason == "local minimum" and r.history["gradient_norm"][-1] < 1e-6
    assert r.max_abs_eigenvalue < g.max_abs_eigenvalue and r.gait.stable
    q = r.params["hip_mass"]
    assert 0.3 < q < 2.0
    # a minimum: the re-converged gaits on both sides are less stable
    for dq in (-0.02, 0.02):
        side = pw.find_gait(planar.replace(hip_mass=q + dq), r.gait.state)
        assert side.max_abs_eigenvalue > r.max_abs_eigenvalue
    # the dominant eigenvalues there are the complex pair (a smooth minimum)
    ev = r.gait.section_eigenvalues
    assert abs(ev[0].imag) > 0.1 and abs(ev[0]) == pytest.approx(abs(ev[1]), rel=1e-12)


def test_fig_5_10_search_and_the_conditioning_wall():
    m = pw.Walker3D.mcgeer(hip_stiffness=0.1)
    g = pw.find_gait(m, "reference")
    bounds = {
        "leg.com": (0.2, 0.6),
        "leg.com_forward": (-0.05, 0.05),
        "leg.com_outward": (-0.05, 0.05),
        "hip_stiffness": (0.0, 1.0),
        "hip_mass": (0.0, 2.0),
        "leg.mass": (0.5, 2.0),
    }
    r = pw.optimize_stability(m, g, SIX, bounds=bounds, max_iter=3)
    assert r.reason == "max_iter" and r.iterations == 3
    h = r.history["objective"]
    assert np.all(np.diff(h) < 0) and h[0] == pytest.approx(g.max_abs_eigenvalue, rel=1e-10)
    # every iterate a gait: the result's gait is a fixed point of its model
    assert r.gait.residual < 1e-10 and r.max_abs_eigenvalue == pytest.approx(h[-1], rel=1e-9)
    assert r.max_abs_eigenvalue > 1.0  # as in the thesis: no stable gait this way
    assert "max|lambda|" in repr(r)
    # a low conditioning limit stops the search at the wall
    w = pw.optimize_stability(m, g, SIX, bounds=bounds, max_condition=50.0, max_iter=10)
    assert w.reason == "conditioning wall"
    assert np.all(w.history["condition"][1:] <= 50.0)


def test_optimum_saves_loads_tabulates_and_plots(tmp_path):
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    r = pw.optimize_stability(m, g, ["slope"], bounds={"slope": (0.004, 0.011)})
    r.save(tmp_path / "r.json")
    back = pw.load(tmp_path / "r.json")
    assert back.reason == r.reason and back.params == r.params
    np.testing.assert_array_equal(back.history["objective"], r.history["objective"])
    assert back.bounds == {"slope": (0.004, 0.011)}
    df = r.to_dataframe()
    assert list(df.columns) == [
        "iteration",
        "slope",
        "objective",
        "condition",
        "step",
        "gradient_norm",
    ]
    from passivewalk.plotting import plot_optimization

    top, bottom = plot_optimization(r)
    assert "bound" in top.get_title()


def test_search_bad_input():
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    with pytest.raises(ValueError, match="param"):
        pw.optimize_stability(m, g, ["knee"])
    with pytest.raises(ValueError, match="params"):
        pw.optimize_stability(m, g, [])
    with pytest.raises(ValueError, match="bounds"):
        pw.optimize_stability(m, g, ["slope"], bounds={"slope": (0.01, 0.02)})
    with pytest.raises(ValueError, match="bounds"):
        pw.optimize_stability(m, g, ["slope"], bounds={"hip_stiffness": (0, 1)})
    with pytest.raises(ValueError, match="max_condition"):
        pw.optimize_stability(m, g, ["slope"], max_condition=-1)


# ----- sampled search ------------------------------------------------------------

RANGES = {"hip_stiffness": (0.0, 0.4), "leg.com_outward": (0.0, 0.04)}


@pytest.fixture(scope="module")
def spring_walker():
    m = pw.Walker3D.mcgeer(hip_stiffness=0.1)
    return m, pw.find_gait(m, "reference")


@pytest.fixture(scope="module")
def local_search(spring_walker):
    m, g = spring_walker
    return pw.search_stable_gaits(m, g, RANGES, 6, chunk=2, refine=1, refine_iter=2)


def _same_search(a, b):
    np.testing.assert_array_equal(a.samples, b.samples)
    np.testing.assert_array_equal(a.max_abs_eigenvalue, b.max_abs_eigenvalue)
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
    assert len(a.best) == len(b.best)
    for x, y in zip(a.best, b.best, strict=True):
        assert x.params == y.params and x.max_abs_eigenvalue == y.max_abs_eigenvalue


def test_search_samples_and_gaits(spring_walker, local_search):
    m, g = spring_walker
    s = local_search
    assert s.samples.shape == (6, 2)
    lo, hi = np.array([0.0, 0.0]), np.array([0.4, 0.04])
    assert np.all(s.samples >= lo) and np.all(s.samples < hi)
    # a Latin hypercube: one sample in each sixth of each range
    for j in range(2):
        strata = np.floor((s.samples[:, j] - lo[j]) / (hi[j] - lo[j]) * 6).astype(int)
        assert sorted(strata) == list(range(6))
    # each kept gait is find_gait's gait at its sample, with its eigenvalues
    assert s.found.sum() >= 4
    for i in np.nonzero(s.found)[0][:2]:
        mi = m.replace(**dict(zip(s.names, s.samples[i], strict=True)))
        ref = pw.find_gait(mi, s.states[i])
        np.testing.assert_allclose(ref.state, s.states[i], atol=1e-9)
        assert s.max_abs_eigenvalue[i] == pytest.approx(ref.max_abs_eigenvalue, rel=1e-8)
    # refined from the best sample, never worse
    i = int(np.nanargmin(s.max_abs_eigenvalue))
    assert s.best[0].history["objective"][0] == pytest.approx(s.max_abs_eigenvalue[i], rel=1e-9)
    assert s.best[0].max_abs_eigenvalue <= s.max_abs_eigenvalue[i]
    text = s.report()
    assert "largest |lambda|" in text and "stable gaits" in text and "heading" in text.lower()
    # the same seed, the same samples; another seed, others
    again = pw.search_stable_gaits(m, g, RANGES, 6, chunk=3, refine=0)
    np.testing.assert_array_equal(again.max_abs_eigenvalue, s.max_abs_eigenvalue)
    other = pw.search_stable_gaits(m, g, RANGES, 2, seed=1, refine=0)
    assert not np.array_equal(other.samples, s.samples[:2])


def test_search_on_dask_equals_local(spring_walker, local_search):
    distributed = pytest.importorskip("dask.distributed")
    m, g = spring_walker
    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    )
    try:
        with distributed.Client(cluster) as client:
            there = pw.search_stable_gaits(
                m, g, RANGES, 6, chunk=2, refine=1, refine_iter=2, executor=client
            )
    finally:
        cluster.close()
    _same_search(there, local_search)


def test_search_resumes_from_its_results_file(spring_walker, local_search, tmp_path, monkeypatch):
    from passivewalk import search

    m, g = spring_walker
    path = tmp_path / "search.npz"

    def stop_after_two_chunks(done, total):
        if done >= 4 and done < total:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        pw.search_stable_gaits(
            m, g, RANGES, 6, chunk=2, results_file=path, progress=stop_after_two_chunks
        )
    assert path.exists()
    calls = []
    real = search._search_chunk

    def counted(*args):
        calls.append(args[4].shape[0])
        return real(*args)

    monkeypatch.setattr(search, "_search_chunk", counted)
    s = pw.search_stable_gaits(m, g, RANGES, 6, chunk=2, refine=1, refine_iter=2, results_file=path)
    assert calls == [2]  # only the third chunk ran
    _same_search(s, local_search)
    # a file of another search is refused
    with pytest.raises(ValueError, match="results_file"):
        pw.search_stable_gaits(m, g, RANGES, 6, chunk=2, seed=5, results_file=path)


def test_search_saves_and_loads(local_search, tmp_path):
    local_search.save(tmp_path / "s.npz")
    back = pw.load(tmp_path / "s.npz")
    _same_search(back, local_search)
    assert back.names == local_search.names
    df = local_search.to_dataframe()
    assert list(df.columns) == ["hip_stiffness", "leg.com_outward", "max_abs_eigenvalue", "stable"]


def test_search_sobol_and_bad_input(spring_walker):
    pytest.importorskip("scipy")
    m, g = spring_walker
    s = pw.search_stable_gaits(m, g, {"hip_stiffness": (0.0, 0.3)}, 4, sampler="sobol", refine=0)
    assert s.samples.shape == (4, 1) and np.all(np.isfinite(s.max_abs_eigenvalue))
    with pytest.raises(ValueError, match="ranges"):
        pw.search_stable_gaits(m, g, {"hip_stiffness": (0.3, 0.1)}, 4)
    with pytest.raises(ValueError, match="param"):
        pw.search_stable_gaits(m, g, {"knee": (0.0, 1.0)}, 4)
    with pytest.raises(ValueError, match="n"):
        pw.search_stable_gaits(m, g, RANGES, 0)
    with pytest.raises(ValueError, match="sampler"):
        pw.search_stable_gaits(m, g, RANGES, 4, sampler="grid")
    with pytest.raises(ValueError, match="executor"):
        pw.search_stable_gaits(m, g, RANGES, 4, executor=object())
    with pytest.raises(ValueError, match="results_file"):
        pw.search_stable_gaits(m, g, RANGES, 4, results_file="x.json")


def test_search_plot(local_search):
    from passivewalk.plotting import plot_stable_gait_search

    left, right = plot_stable_gait_search(local_search)
    assert right.get_xlabel() == "hip_stiffness [M g l / rad]"
    assert right.get_ylabel() == "leg.com_outward [l]"
    assert "6 samples" in left.get_title()


def test_a_stable_3d_gait_found_by_the_search():
    # one of the refined optima of the 512-sample search on docs/stability-3d.md
    # (parameters rounded): every section eigenvalue inside the unit circle, by
    # the exact Jacobian and by finite differences, and perturbations decay
    m = pw.Walker3D.mcgeer(hip_stiffness=0.68).replace(
        **{
            "leg.com": 0.416,
            "leg.com_forward": -0.005,
            "leg.com_outward": 0.024,
            "hip_mass": 1.2,
            "leg.mass": 3.0,
        }
    )
    g = pw.find_gait(m, [-0.6467, 0.01715, 0.2584, -0.2436, 0.125, -0.0782, -0.3462, -0.1787])
    assert g.stable and 0.85 < g.max_abs_eigenvalue < 1.0
    fd = pw.find_gait(m, g.state, method="fd")
    np.testing.assert_allclose(
        np.abs(fd.section_eigenvalues), np.abs(g.section_eigenvalues), atol=1e-5
    )
    z = m.project(g.state)
    rng = np.random.default_rng(3)
    x = m.lift(z + 1e-4 * rng.standard_normal(7))
    d0 = float(np.max(np.abs(x - g.state)))
    for _ in range(100):
        s = m.stride(x)
        assert s.ok
        x = s.state
    assert float(np.max(np.abs(x - g.state))) < d0 / 100
    # its slowest mode is heading's (near -1 on the mirrored one-step map)
    w, vecs = np.linalg.eig(g.section_jacobian)
    i = int(np.argmax(np.abs(w)))
    vec = np.abs(vecs[:, i]) / np.max(np.abs(vecs[:, i]))
    assert w[i].real < 0 and abs(w[i].imag) < 1e-12
    assert vec[0] == 1.0 and np.all(vec[1:] < 0.2)
    # the same walker with McGeer's hip spring (k = 0.1) instead is unstable
    assert not pw.find_gait(m.replace(hip_stiffness=0.1), g.state).stable


def test_search_on_the_simplest_walker_finds_its_stable_gaits():
    # the long gait is stable below the period doubling at slope 0.0151 and
    # unstable above it: the search must see both
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    calls = []
    s = pw.search_stable_gaits(
        m,
        g,
        {"slope": (0.005, 0.0165)},
        12,
        chunk=5,
        refine=1,
        progress=lambda d, t: calls.append((d, t)),
    )
    assert s.found.all()
    np.testing.assert_array_equal(s.stable, s.samples[:, 0] < PD1)
    assert 0 < s.stable.sum() < 12
    for i in (0, 5):
        ref = pw.find_gait(pw.Simplest(float(s.samples[i, 0])), "long")
        assert s.max_abs_eigenvalue[i] == pytest.approx(ref.max_abs_eigenvalue, rel=1e-9)
    assert calls[-1] == (12, 12) and [c[0] for c in calls[:3]] == [5, 10, 12]
    assert "stable gaits: " in s.report() and "(none found)" not in s.report()


def test_the_stable_3d_gait_is_stable_for_the_independent_model_too():
    # tests/oracles/walker3d_numpy.py + walker3d_reference.py: the same walker
    # derived by Kane's method in SymPy, integrated by SciPy (shares no code
    # with the engine; see tests/test_walker3d_oracle.py)
    pytest.importorskip("scipy")
    from oracles.walker3d_reference import Walker3DReference, parameters_of

    m = pw.Walker3D.mcgeer(hip_stiffness=0.68).replace(
        **{
            "leg.com": 0.416,
            "leg.com_forward": -0.005,
            "leg.com_outward": 0.024,
            "hip_mass": 1.2,
            "leg.mass": 3.0,
        }
    )
    g = pw.find_gait(m, [-0.6467, 0.01715, 0.2584, -0.2436, 0.125, -0.0782, -0.3462, -0.1787])
    ref = Walker3DReference(parameters_of(m))
    y, period, _ = ref.stride(g.state, 1e-11)
    assert np.max(np.abs(y[:8] - g.state)) < 1e-9 and abs(period - g.period) < 1e-9
    z0 = m.project(g.state)
    jac = np.empty((7, 7))
    h = 1e-6
    for i in range(7):
        zp, zm = z0.copy(), z0.copy()
        zp[i] += h
        zm[i] -= h
        fp = m.project(ref.stride(m.lift(zp), 1e-11)[0][:8])
        fm = m.project(ref.stride(m.lift(zm), 1e-11)[0][:8])
        jac[:, i] = (fp - fm) / (2 * h)
    theirs = np.sort(np.abs(np.linalg.eigvals(jac)))[::-1]
    np.testing.assert_allclose(theirs, np.sort(np.abs(g.section_eigenvalues))[::-1], atol=1e-6)
    assert theirs[0] < 1.0
