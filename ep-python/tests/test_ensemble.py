"""`ep.ensemble`: every row bit for bit `ep.simulate` of that row, whatever the number of
threads, with per-run parameters, for a built-in and a declared system."""

import numpy as np
import pytest

import ep
from test_declare import HEAVY_TOP, PARAMS, STATE

RNG = np.random.default_rng(7)


def heavy_top_states(m):
    """Tops near the default state: random momenta, gravity directions on the unit sphere."""
    pi = RNG.normal(size=(m, 3))
    gamma = RNG.normal(size=(m, 3))
    gamma /= np.linalg.norm(gamma, axis=1, keepdims=True)
    return np.hstack([pi, gamma])


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_rows_are_ep_simulate_bit_for_bit(threads):
    states = heavy_top_states(9)
    masses = np.linspace(0.5, 1.5, 9)
    settings = dict(method="dop853", rtol=1e-10, t_end=2.0)
    ens = ep.ensemble("heavy-top", states, params={"m": masses}, threads=threads, **settings)
    assert ens.final_states.shape == (9, 6)
    assert len(ens.stats) == 9
    assert ens.runs is None
    for k in range(9):
        one = ep.simulate("heavy-top", state=states[k], params={"m": masses[k]}, **settings)
        assert np.array_equal(ens.final_states[k], one.final_state), k
        assert ens.stats[k]["steps"] == one.stats["steps"]


def test_a_declared_system_with_trajectories():
    top = ep.declare(HEAVY_TOP, PARAMS, state=STATE)
    states = np.array([STATE, STATE]) * np.array([[1.0], [0.9]])
    ens = ep.ensemble(top, states, params={"g": [1.0, 2.0]}, dt=0.02, t_end=1.0, threads=2, record_every=5)
    assert len(ens.runs) == 2
    for k in range(2):
        one = ep.simulate(top, state=states[k], params={"g": [1.0, 2.0][k]}, dt=0.02, t_end=1.0, record_every=5)
        assert np.array_equal(ens.runs[k].x, one.x)
        assert np.array_equal(ens.runs[k].t, one.t)
        assert np.array_equal(ens.final_states[k], one.final_state)


def test_the_defaults_are_ep_simulates():
    states = heavy_top_states(3)
    ens = ep.ensemble("heavy-top", states)
    for k in range(3):
        assert np.array_equal(ens.final_states[k], ep.simulate("heavy-top", state=states[k]).final_state)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(states=np.zeros((2, 5))), "components"),
        (dict(states=np.zeros(6)), "2-D"),
        (dict(states=np.zeros((2, 6)), params={"m": [1.0]}), "rows"),
        (dict(states=np.zeros((2, 6)), params={"mass": [1.0, 2.0]}), "mass"),
        (dict(states=np.zeros((2, 6)), threads=0), "threads"),
    ],
)
def test_bad_ensembles_are_value_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ep.ensemble("heavy-top", **kwargs)
