"""Exports for optimal control: `ep.casadi` (the derived equations as C behind CasADi's
external-function interface, compiled and loaded) against ep's own evaluation, and
`ep.step_map` against central differences of whole steps.

References: a declared system's `rhs` and exact `jacobian` (ep's tapes, bit for bit the compiled
code's, checked by the Rust twin tests); for built-in systems, central differences of the
exported function itself (CasADi's Jacobian must be its derivative); for step maps, central
differences of the step (an independent path: only the map, no derivative code)."""

import shutil

import numpy as np
import pytest

import ep

casadi = pytest.importorskip("casadi")

HEAVY_TOP = """
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3),
"""
PARAMS = {"i1": 2.0, "i2": 1.6, "i3": 1.0, "m": 1.0, "g": 1.5, "chi1": 0.1, "chi2": 0.2, "chi3": 0.4}
STATES = np.random.default_rng(7).uniform(-1.5, 1.5, size=(16, 6))

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")


@needs_cc
def test_the_casadi_export_of_a_declaration_is_its_rhs_and_exact_jacobian():
    top = ep.declare(HEAVY_TOP, PARAMS)
    f = ep.casadi(top)
    assert f.name() == "declared_rhs"
    assert (f.n_in(), f.n_out()) == (2, 1)
    assert f.name_in() == ["x", "p"]
    p = [PARAMS[k] for k in ["i1", "i2", "i3", "m", "g", "chi1", "chi2", "chi3"]]
    jac = f.jacobian()
    for x in STATES:
        rhs = np.asarray(f(x, p)).ravel()
        # The same operations in the same order, compiled by gcc: equal bits.
        assert rhs.tobytes() == np.asarray(top.rhs(x)).tobytes()
        j = np.asarray(jac(x, p, rhs)[0])
        ref = np.asarray(top.jacobian(x))
        assert np.abs(j - ref).max() <= 1e-14 * max(1.0, np.abs(ref).max())


@needs_cc
def test_every_exportable_builtin_loads_in_casadi_with_the_derivative_of_its_rhs():
    exported = 0
    for info in ep.systems():
        name = info["name"]
        try:
            f = ep.casadi(name)
        except ValueError as e:
            # Hand-written models and run-time velocity solves are refused, with the reason.
            assert "hand-written" in str(e) or "solved" in str(e) or "first order" in str(e), str(e)
            continue
        n = f.size1_in(0)
        np_ = f.size1_in(f.n_in() - 1)
        rng = np.random.default_rng(n)
        x = rng.uniform(-1, 1, n)
        p = rng.uniform(0.5, 2, np_)
        jac = f.jacobian()
        rhs = np.asarray(f(x, p)).ravel()
        j = np.asarray(jac(x, p, rhs)[0])
        eps = 1e-6
        fd = np.column_stack(
            [
                (np.asarray(f(x + eps * e, p)).ravel() - np.asarray(f(x - eps * e, p)).ravel())
                / (2 * eps)
                for e in np.eye(n)
            ]
        )
        assert np.abs(j - fd).max() < 1e-6 * max(1.0, np.abs(fd).max()), name
        exported += 1
    assert exported >= 8


@needs_cc
def test_a_declaration_with_inputs_exports_with_its_input_jacobian():
    body = """
        algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
        input = [u1, u2, u3],
        lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
        force = [u1, u2, u3],
    """
    f = ep.casadi(body)
    assert f.name_in() == ["x", "u", "p"]
    x, u, p = np.array([0.3, -0.2, 0.5]), np.array([0.1, 0.2, -0.3]), np.array([1.0, 2.0, 3.0])
    w = x / p
    # dPi/dt = Pi x Omega + u (the convention's sign), by hand.
    assert np.allclose(np.asarray(f(x, u, p)).ravel(), np.cross(x, w) + u, atol=1e-15)
    jx, ju, jp = (np.asarray(b) for b in f.jacobian()(x, u, p, np.zeros(3)))
    assert np.array_equal(ju, np.eye(3))
    assert jx.shape == (3, 3) and jp.shape == (3, 3)


def test_bad_systems_are_clear_errors():
    with pytest.raises(ValueError, match="unknown system"):
        ep.casadi("heavy-tp")
    with pytest.raises(TypeError):
        ep.casadi(3)


def test_a_step_maps_jacobians_are_central_differences_of_its_steps():
    m = ep.step_map("heavy-top", method="gauss6", h=0.01)
    x = np.array([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964])
    x1, a, b, p = m.jacobians(x)
    assert np.array_equal(x1, m(x))
    assert b.shape == (6, 0)
    eps = 1e-6
    fd = np.column_stack([(m(x + eps * e) - m(x - eps * e)) / (2 * eps) for e in np.eye(6)])
    assert np.abs(a - fd).max() < 1e-8
    names = m.param_names
    assert p.shape == (6, len(names))
    defaults = next(s for s in ep.systems() if s["name"] == "heavy-top")["parameters"]
    assert list(defaults) == names
    for k, name in enumerate(names):
        step = eps * max(1.0, abs(defaults[name]))
        up = ep.step_map("heavy-top", h=0.01, params={name: defaults[name] + step})(x)
        down = ep.step_map("heavy-top", h=0.01, params={name: defaults[name] - step})(x)
        assert np.abs(p[:, k] - (up - down) / (2 * step)).max() < 1e-8, name


def test_step_map_refusals_are_value_errors():
    with pytest.raises(ValueError, match="own step sizes"):
        ep.step_map("heavy-top", method="dopri5")
    with pytest.raises(ValueError):
        ep.step_map("heavy-top", h=-1.0)
    m = ep.step_map("heavy-top")
    with pytest.raises(ValueError, match="no control inputs"):
        m(np.zeros(6), u=[1.0])
    with pytest.raises(ValueError, match="components"):
        m(np.zeros(5))
