"""Sweeps on executors: a thread pool and a dask LocalCluster give exactly the
local result; a failing chunk is reported with the values it held."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import analysis

VALUES = np.linspace(0.015, 0.0192, 24)


@pytest.fixture(scope="module")
def local():
    m = pw.Simplest(0.015)
    return pw.bifurcation_diagram(m, "slope", VALUES, transient=60, keep=20, chunk_len=5)


def _same(a, b):
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.fell_at, b.fell_at)
    assert a.reasons == b.reasons


def test_models_pickle():
    import pickle

    m = pw.Simplest(0.0123, swings=2, impulse=0.01)
    m2 = pickle.loads(pickle.dumps(m))
    assert type(m2) is pw.Simplest and m2.params == m.params
    x = pw.Simplest(0.0123).guess()
    assert m2.stride(x).state.tolist() == m.stride(x).state.tolist()


def test_thread_pool_equals_local(local):
    with ThreadPoolExecutor(2) as ex:
        d = pw.bifurcation_diagram(
            pw.Simplest(0.015), "slope", VALUES, transient=60, keep=20, chunk_len=5, executor=ex
        )
    _same(d, local)
    # the fall beyond slope ~0.019 is in the data, not an exception
    assert d.fell[-1]


def test_failing_chunk_names_its_values(monkeypatch):
    real = analysis._diagram_chunk

    def flaky(model, param, values, *args):
        if values[0] > 0.017:
            raise RuntimeError("worker lost")
        return real(model, param, values, *args)

    monkeypatch.setattr(analysis, "_diagram_chunk", flaky)
    with ThreadPoolExecutor(2) as ex, pytest.raises(RuntimeError, match=r"slope values 0\.01"):
        pw.bifurcation_diagram(
            pw.Simplest(0.015), "slope", VALUES, transient=5, keep=2, chunk_len=5, executor=ex
        )


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    )
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_dask_diagram_equals_local(dask_client, local):
    d = pw.bifurcation_diagram(
        pw.Simplest(0.015),
        "slope",
        VALUES,
        transient=60,
        keep=20,
        chunk_len=5,
        executor=dask_client,
    )
    _same(d, local)


def test_dask_basin_equals_local(dask_client, simplest, gaits):
    args = (simplest, gaits["long"], (0, 1), ((0.17, 0.23), (-0.22, -0.18)), 24, 20)
    here = pw.basin(*args)
    there = pw.basin(*args, executor=dask_client, chunks=5)
    np.testing.assert_array_equal(here.codes, there.codes)
    np.testing.assert_array_equal(here.strides, there.strides)
    assert 0 < here.fraction("converged") < 1
