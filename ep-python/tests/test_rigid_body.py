"""The free rigid body through Python against its closed form in Jacobi elliptic functions
(free_body.py: pure Python, Landau & Lifshitz section 37), on the Hairer-Lubich-Wanner body
(Geometric Numerical Integration, I = (2, 1, 2/3), Pi0 = (cos 1.1, 0, sin 1.1)) and on a body
in the other regime (rotation round the third axis)."""

import math

import numpy as np
import pytest

import ep
from free_body import FreeBody, complete_k, incomplete_f, jacobi

HLW_INERTIA = (2.0, 1.0, 2.0 / 3.0)
HLW_STATE = (math.cos(1.1), 0.0, math.sin(1.1))


def test_the_default_body_is_hairer_lubich_wanner():
    body = next(s for s in ep.systems() if s["name"] == "free-rigid-body")
    assert body["parameters"] == {"i1": 2.0, "i2": 1.0, "i3": 2.0 / 3.0}
    assert body["default_state"] == pytest.approx(HLW_STATE, abs=1e-15)


@pytest.mark.parametrize(
    "inertia, state, above_separatrix",
    [
        (HLW_INERTIA, HLW_STATE, False),  # M^2 < 2 E I2
        ((1.0, 2.0, 3.0), (0.2, 0.5, 1.0), True),  # M^2 > 2 E I2
    ],
)
def test_closed_form_is_a_solution_of_eulers_equations(inertia, state, above_separatrix):
    """The oracle itself, independently of ep: it starts at the initial state and its
    fourth-order central difference is Pi x Omega."""
    exact = FreeBody(inertia, state)
    assert exact.about_third_axis == above_separatrix
    assert exact.pi(0.0) == pytest.approx(state, abs=1e-14)
    h = 1e-3
    for t in (0.3, 2.0, 7.5):
        back2, back1, ahead1, ahead2 = (exact.pi(t + k * h) for k in (-2, -1, 1, 2))
        derivative = [(back2[i] - 8 * back1[i] + 8 * ahead1[i] - ahead2[i]) / (12 * h) for i in range(3)]
        p = exact.pi(t)
        w = [p[i] / inertia[i] for i in range(3)]
        euler = [p[1] * w[2] - p[2] * w[1], p[2] * w[0] - p[0] * w[2], p[0] * w[1] - p[1] * w[0]]
        assert derivative == pytest.approx(euler, abs=1e-10)
    # Pi has period 4 K(m) / lambda.
    assert exact.pi(exact.period()) == pytest.approx(state, abs=1e-12)


def test_elliptic_functions_agree_with_scipy():
    special = pytest.importorskip("scipy.special")
    for m in (0.0, 0.1, 0.5, 0.9, 0.999):
        assert complete_k(m) == pytest.approx(special.ellipk(m), rel=1e-14)
        for u in (-3.0, 0.0, 0.4, 1.7, 12.0):
            sn, cn, dn, _ = special.ellipj(u, m)
            assert jacobi(u, m) == pytest.approx((sn, cn, dn), abs=1e-13)
        for phi in (-2.0, 0.3, 1.5, 4.0):
            assert incomplete_f(phi, m) == pytest.approx(special.ellipkinc(phi, m), rel=1e-13)


@pytest.mark.parametrize(
    "inertia, state",
    [(HLW_INERTIA, HLW_STATE), ((1.0, 2.0, 3.0), (0.2, 0.5, 1.0))],
)
def test_gauss6_follows_the_closed_form(inertia, state):
    params = dict(zip(("i1", "i2", "i3"), inertia))
    run = ep.simulate("free-rigid-body", params=params, state=state, method="gauss6", dt=0.01, t_end=20.0)
    assert run.t.shape == (2001,)
    assert run.x.shape == (2001, 3)
    exact = FreeBody(inertia, state)
    expected = np.array([exact.pi(t) for t in run.t])
    error = np.max(np.abs(run.x - expected))
    assert error < 1e-10, error
    assert np.array_equal(run.final_state, run.x[-1])
    # The Casimir |Pi|^2 (a quadratic invariant) is kept to round-off by a Gauss method.
    casimir = run.conserved["casimir"]
    assert np.max(np.abs(casimir - casimir[0])) < 1e-13
    assert run.stats["steps"] == 2000


def test_record_every_thins_the_trajectory():
    run = ep.simulate("free-rigid-body", method="rk4", dt=0.01, t_end=1.0, record_every=10)
    assert run.t == pytest.approx(np.linspace(0.0, 1.0, 11), abs=1e-12)
    exact = FreeBody(HLW_INERTIA, HLW_STATE)
    assert run.final_state == pytest.approx(exact.pi(1.0), abs=1e-8)
