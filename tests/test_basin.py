"""Basin of attraction of the simplest walker's stable gait at slope 0.009."""

import numpy as np
import pytest

import passivewalk as pw
from passivewalk.analysis import CONVERGED, FELL, UNDECIDED

RANGES = ((0.17, 0.23), (-0.22, -0.18))


@pytest.fixture(scope="module")
def walker_basin(simplest, gaits):
    return pw.basin(simplest, gaits["long"], ("theta", "theta_rate"), RANGES, (41, 31), 30)


def test_basin_cells_agree_with_iterating_the_map_by_hand(simplest, gaits, walker_basin):
    b = walker_basin
    assert b.codes.shape == (31, 41) and b.axes == ("theta", "theta_rate")
    # a thin band around the cycle converges, most of the square falls
    assert 0.05 < b.fraction("converged") < 0.5 and b.fraction("fell") > 0.5
    g = gaits["long"]
    rng = np.random.default_rng(3)
    for code in (CONVERGED, FELL):
        iy, ix = np.argwhere(b.codes == code)[rng.integers(0, (b.codes == code).sum())]
        x = simplest.lift([b.x[ix], b.y[iy]])
        fell_at = None
        for k in range(1, 61):
            s = simplest.stride(x, 1e-10, 1e-10)
            if not s.ok:
                fell_at = k
                break
            x = s.state
        if code == FELL:
            assert fell_at == b.strides[iy, ix]
        else:
            assert fell_at is None and np.max(np.abs(x - g.state)) < 1e-8


def test_the_unstable_gait_attracts_nothing_but_itself(simplest, gaits):
    g = gaits["short"]
    z = simplest.project(g.state)
    b = pw.basin(
        simplest, g, (0, 1), ((z[0] - 1e-3, z[0] + 1e-3), (z[1] - 1e-3, z[1] + 1e-3)), 6, 25
    )
    assert not np.any(b.codes == CONVERGED)
    assert np.any(b.codes != UNDECIDED)


def test_bad_input(simplest, gaits):
    g = gaits["long"]
    with pytest.raises(ValueError, match="resolution"):
        pw.basin(simplest, g, (0, 1), RANGES, 0, 10)
    with pytest.raises(ValueError, match="ranges"):
        pw.basin(simplest, g, (0, 1), ((0.1, float("nan")), (0, 1)), 10, 10)
    with pytest.raises(ValueError, match="axes"):
        pw.basin(simplest, g, ("theta", "speed"), RANGES, 10, 10)
    with pytest.raises(ValueError, match="gait: not a fixed point"):
        pw.basin(pw.Simplest(0.01), g, (0, 1), RANGES, 10, 10)
