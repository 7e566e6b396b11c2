"""The Lie-group methods through Python by name: rkmk45 (adaptive, on the coadjoint orbit)
follows the Hairer-Lubich-Wanner body's closed form (free_body.py) to its tolerance, and every
orbit method keeps the heavy top's Casimirs |Gamma|^2 and Pi.Gamma at round-off."""

import math

import numpy as np
import pytest

import ep
from free_body import FreeBody

HLW_INERTIA = (2.0, 1.0, 2.0 / 3.0)
HLW_STATE = (math.cos(1.1), 0.0, math.sin(1.1))


def test_rkmk45_follows_the_closed_form():
    run = ep.simulate("free-rigid-body", method="rkmk45", t_end=10.0, rtol=1e-9, atol=1e-11)
    assert run.method == "rkmk45"
    exact = FreeBody(HLW_INERTIA, HLW_STATE)
    assert np.max(np.abs(run.final_state - np.array(exact.pi(10.0)))) < 1e-8


@pytest.mark.parametrize(
    "method", ["rkmk4", "rkmk45", "rkmk853", "cfree4", "crouch-grossman3", "lie-poisson-variational", "lie-poisson-variational4"]
)
def test_orbit_methods_keep_the_heavy_top_casimirs(method):
    run = ep.simulate("heavy-top", method=method, dt=0.05, t_end=20.0)
    pi, gamma = run.x[:, :3], run.x[:, 3:]
    norm = np.sum(gamma * gamma, axis=1)
    spin = np.sum(pi * gamma, axis=1)
    assert np.max(np.abs(norm / norm[0] - 1.0)) < 1e-13
    assert np.max(np.abs(spin / spin[0] - 1.0)) < 1e-13


def test_an_unknown_method_lists_the_new_ones():
    with pytest.raises(ValueError, match="rkmk45"):
        ep.simulate("heavy-top", method="rkmk99", dt=0.05, t_end=1.0)
