"""Rigid bodies on so(7) and so(10) declared from Python (`algebra = so(N)`, states of 21 and
45 momenta: sizes no list of sizes holds), run with Gauss6.

References, independent of ep: the equation of the so(n) rigid body with the Lagrangian
`l = 1/2 sum_{i<j} (J_i + J_j) w_ij^2` is `dM/dt = [M, Omega]` with the antisymmetric matrices
`M_ij = p_ij`, `Omega_ij = p_ij / (J_i + J_j)` (i < j) in the basis
`E_ij = e_i e_j^T - e_j e_i^T` (Ratiu, "The motion of the free n-dimensional rigid body",
1980), computed here with NumPy matrices; and its Casimirs `tr M^2` and `tr M^4`, kept by the
flow (Gauss6 keeps the quadratic one to round-off and the quartic one to its truncation error,
far below 1e-12 at h = 0.01 over these runs).
"""

import numpy as np
import pytest

import ep


def pairs(n):
    return [(i, j) for i in range(1, n + 1) for j in range(i + 1, n + 1)]


def declaration(n):
    p = pairs(n)
    velocity = ", ".join(f"w{i}_{j}" for i, j in p)
    momentum = ", ".join(f"p{i}_{j}" for i, j in p)
    kinetic = " + ".join(f"{i + j} * w{i}_{j} * w{i}_{j}" for i, j in p)
    return (
        f"algebra = so({n}), velocity = [{velocity}], momentum = [{momentum}], "
        f"lagrangian = 0.5 * ({kinetic})"
    )


def matrices(n, x):
    """M and Omega (antisymmetric, n x n) from the momenta, with J_i = i."""
    m = np.zeros((n, n))
    omega = np.zeros((n, n))
    for k, (i, j) in enumerate(pairs(n)):
        m[i - 1, j - 1], m[j - 1, i - 1] = x[k], -x[k]
        w = x[k] / (i + j)
        omega[i - 1, j - 1], omega[j - 1, i - 1] = w, -w
    return m, omega


def start(n):
    size = n * (n - 1) // 2
    return np.array([0.3 + 0.7 * np.sin(1.3 * k + 0.4) for k in range(size)])


def casimirs(n, x):
    m, _ = matrices(n, x)
    m2 = m @ m
    return np.trace(m2), np.trace(m2 @ m2)


@pytest.mark.parametrize("n", [7, 10])
def test_the_declared_rhs_is_the_commutator_of_m_and_omega(n):
    body = ep.declare(declaration(n))
    assert body.dimension == n * (n - 1) // 2
    rng = np.random.default_rng(n)
    for _ in range(5):
        x = rng.uniform(-1.0, 1.0, body.dimension)
        m, omega = matrices(n, x)
        bracket = m @ omega - omega @ m
        expected = np.array([bracket[i - 1, j - 1] for i, j in pairs(n)])
        got = body.rhs(x)
        scale = np.abs(expected).max()
        assert np.abs(got - expected).max() <= 1e-13 * scale, (n, got - expected)


@pytest.mark.parametrize("n", [7, 10])
def test_gauss6_keeps_tr_m2_and_tr_m4(n):
    body = ep.declare(declaration(n))
    x0 = start(n)
    run = ep.simulate(body, state=x0, method="gauss6", dt=0.01, t_end=2.0, record_every=20)
    c2, c4 = casimirs(n, x0)
    moved = np.abs(run.final_state - x0).max()
    assert moved > 1e-2, f"so({n}): the body did not move ({moved:e})"
    for x in run.x:
        d2, d4 = casimirs(n, x)
        assert abs(d2 - c2) <= 1e-12 * abs(c2), (n, d2 - c2)
        assert abs(d4 - c4) <= 1e-12 * abs(c4), (n, d4 - c4)
