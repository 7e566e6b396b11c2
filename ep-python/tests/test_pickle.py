"""Every system object pickles (a built-in is its name; a declared one its text, parameter
values and default state), so process pools and Dask ship systems to workers: the same
bits come back as from the runs made here."""

import concurrent.futures
import pickle

import numpy as np
import pytest

import ep
from test_declare import HEAVY_TOP, PARAMS, STATE


def final_state(system, state, g):
    return ep.simulate(system, state=state, params={"g": g}, method="dop853", t_end=3.0).final_state


def test_a_declared_system_pickles_with_its_parameters_and_state():
    top = ep.declare(HEAVY_TOP, PARAMS, state=STATE)
    back = pickle.loads(pickle.dumps(top))
    assert back.parameters == top.parameters
    assert back.state_names == top.state_names
    assert np.array_equal(back.rhs(STATE), top.rhs(STATE))
    a = ep.simulate(top, t_end=1.0)
    b = ep.simulate(back, t_end=1.0)
    assert np.array_equal(a.x, b.x)


def test_a_process_pool_gives_the_serial_bits():
    top = ep.declare(HEAVY_TOP, PARAMS, state=STATE)
    gs = [0.5, 1.0, 1.5, 2.0]
    serial = [final_state(top, STATE, g) for g in gs]
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        parallel = list(pool.map(final_state, [top] * 4, [STATE] * 4, gs))
        builtin = list(pool.map(final_state, ["heavy-top"] * 4, [None] * 4, gs))
    for a, b in zip(serial, parallel):
        assert np.array_equal(a, b)
    for g, b in zip(gs, builtin):
        assert np.array_equal(final_state("heavy-top", None, g), b)


def test_dask_on_a_local_cluster_gives_the_serial_bits():
    distributed = pytest.importorskip("dask.distributed")
    import sys

    import cloudpickle

    # The workers are fresh processes that cannot import this test module: ship the
    # function itself (its body refers only to `ep`, which they import).
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    top = ep.declare(HEAVY_TOP, PARAMS, state=STATE)
    gs = [0.5, 1.0, 1.5]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            futures = client.map(final_state, [top] * 3, [STATE] * 3, gs)
            results = client.gather(futures)
    for g, r in zip(gs, results):
        assert np.array_equal(final_state(top, STATE, g), r)
