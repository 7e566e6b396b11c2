"""Systems declared from Python at run time (`ep.declare`): the heavy top's text from
ep-systems, evaluated against the heavy top's equations written out by hand here
(dPi/dt = Pi x Omega + m g Gamma x chi, dGamma/dt = Gamma x Omega, Holm, Geometric Mechanics
I, section 7.5), its invariants proved and kept along a run, its run against the compiled
built-in; and declarations the checker refuses."""

import math

import numpy as np
import pytest

import ep

HEAVY_TOP = """
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
    ),
"""
PARAMS = {"i1": 2.0, "i2": 1.6, "i3": 1.0, "m": 1.0, "g": 1.5, "chi1": 0.1, "chi2": 0.2, "chi3": 0.4}
STATE = [0.3, -0.2, 1.1, 0.2, 0.5, math.sqrt(1 - 0.29)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def heavy_top_rhs(x, p=PARAMS):
    pi, gamma = x[:3], x[3:]
    omega = [pi[0] / p["i1"], pi[1] / p["i2"], pi[2] / p["i3"]]
    chi = [p["chi1"], p["chi2"], p["chi3"]]
    torque = [p["m"] * p["g"] * c for c in cross(gamma, chi)]
    return [a + b for a, b in zip(cross(pi, omega), torque)] + cross(gamma, omega)


def heavy_top_energy(x, p=PARAMS):
    kinetic = 0.5 * (x[0] ** 2 / p["i1"] + x[1] ** 2 / p["i2"] + x[2] ** 2 / p["i3"])
    return kinetic + p["m"] * p["g"] * (p["chi1"] * x[3] + p["chi2"] * x[4] + p["chi3"] * x[5])


@pytest.fixture(scope="module")
def top():
    return ep.declare(HEAVY_TOP, PARAMS, state=STATE)


def test_the_declaration_describes_itself(top):
    assert top.state_names == ["p1", "p2", "p3", "g1", "g2", "g3"]
    assert top.conserved_names == ["gravity_norm", "spin_along_gravity"]
    assert top.parameters == PARAMS
    assert top.dimension == 6
    assert top.algebra == "so3"
    latex = top.equations
    assert str(latex).startswith("\\begin{aligned}")
    assert latex._repr_latex_().startswith("$$")
    # The same derivation as the macro's for the same text.
    assert latex.latex.strip() == ep.equations("heavy-top").latex.strip()


def test_rhs_energy_and_invariants_match_the_hand_written_equations(top):
    for x in (STATE, [1.0, 2.0, -0.5, -0.3, 0.1, 0.9]):
        assert top.rhs(x) == pytest.approx(heavy_top_rhs(x), abs=1e-14)
        assert top.energy(x) == pytest.approx(heavy_top_energy(x), abs=1e-14)
        conserved = top.conserved(np.array(x))
        assert conserved["gravity_norm"] == pytest.approx(x[3] ** 2 + x[4] ** 2 + x[5] ** 2, abs=1e-15)
        assert conserved["spin_along_gravity"] == pytest.approx(sum(a * b for a, b in zip(x[:3], x[3:])), abs=1e-15)


def assert_jacobian_matches_central_differences(jac, rhs, x, h=1e-6):
    """`jac` (at `x`) against central differences of the hand-written `rhs`."""
    n = len(x)
    assert jac.shape == (n, n)
    for c in range(n):
        e = np.zeros(n)
        e[c] = h
        column = (np.array(rhs(list(x + e))) - np.array(rhs(list(x - e)))) / (2 * h)
        assert jac[:, c] == pytest.approx(column, abs=1e-8)


def test_jacobian_matches_central_differences_of_the_hand_written_rhs(top):
    x = np.array(STATE)
    assert_jacobian_matches_central_differences(top.jacobian(x), heavy_top_rhs, x)


def test_proved_invariants_are_kept_along_a_run(top):
    run = ep.simulate(top, method="gauss6", dt=0.01, t_end=10.0)
    assert run.x[0] == pytest.approx(STATE, abs=0)
    assert set(run.conserved) == {"gravity_norm", "spin_along_gravity"}
    for name, values in run.conserved.items():
        assert np.max(np.abs(values - values[0])) < 1e-12, name
    # The energy is not quadratic-invariant for Gauss6 but is kept to the method's accuracy.
    assert np.max(np.abs(run.energy - heavy_top_energy(STATE))) < 1e-9


def test_declared_run_agrees_with_the_compiled_builtin(top):
    """Two independent paths: the register tapes against the macro's compiled code."""
    declared = ep.simulate(top, method="gauss6", dt=0.01, t_end=3.0)
    compiled = ep.simulate("heavy-top", params=PARAMS, state=STATE, method="gauss6", dt=0.01, t_end=3.0)
    assert np.max(np.abs(declared.x - compiled.x)) < 1e-11
    assert np.max(np.abs(declared.energy - compiled.energy)) < 1e-12


def test_simulate_params_override_the_declared_values(top):
    heavier = ep.simulate(top, params={"m": 2.0}, method="rk4", dt=0.01, t_end=0.01)
    # One classical Runge-Kutta step of the hand-written equations with m = 2.
    p = {**PARAMS, "m": 2.0}
    f = lambda x: np.array(heavy_top_rhs(list(x), p))
    x0, h = np.array(STATE), 0.01
    k1 = f(x0)
    k2 = f(x0 + h / 2 * k1)
    k3 = f(x0 + h / 2 * k2)
    k4 = f(x0 + h * k3)
    assert heavier.x[1] == pytest.approx(x0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), abs=1e-15)
    # The declared system itself is unchanged.
    assert top.parameters["m"] == 1.0


RIGID_BODY_WITH_A_FALSE_INVARIANT = """algebra = so3,
velocity = [w1, w2, w3],
momentum = [p1, p2, p3],
lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3, bogus = p1 * p1)"""


def position(text, needle):
    """1-based line and column (in characters) of `needle`'s first occurrence."""
    at = text.index(needle)
    line = text.count("\n", 0, at) + 1
    column = at - (text.rfind("\n", 0, at) + 1) + 1
    return line, column


def test_a_false_invariant_is_rejected_with_the_checkers_message():
    with pytest.raises(ValueError) as caught:
        ep.declare(RIGID_BODY_WITH_A_FALSE_INVARIANT, {"i1": 1.0, "i2": 2.0, "i3": 3.0})
    e = caught.value
    assert isinstance(e, ep.DeclarationError)
    assert "the declared invariant `bogus` is not conserved by the derived equations" in str(e)
    line, column = position(RIGID_BODY_WITH_A_FALSE_INVARIANT, "bogus")
    assert (e.line, e.column) == (line, column)
    assert str(e).startswith(f"line {line}, column {column}: ")
    assert e.message in str(e)


def test_every_independent_mistake_is_reported():
    # Two names used twice: the checks report both (the macro prints two compile errors).
    text = """algebra = so3,
velocity = [w1, w2, w2],
momentum = [p1, p1, p3],
lagrangian = 0.5 * (w1 * w1 + w2 * w2)"""
    with pytest.raises(ep.DeclarationError) as caught:
        ep.declare(text)
    e = caught.value
    assert len(e.errors) == 2
    assert e.errors[0] == (e.message, e.line, e.column)
    # Each at the second use of its name.
    assert e.errors[0][1:] == position(text, "w2]")
    assert "`w2` is used twice" in e.errors[0][0]
    assert e.errors[1][1:] == position(text, "p1, p3")
    assert "`p1` is used twice" in e.errors[1][0]
    line, column = position(text, "p1, p3")
    assert f"(and 1 more: line {line}, column {column}: " in str(e)


def test_the_true_invariant_alone_is_accepted():
    text = RIGID_BODY_WITH_A_FALSE_INVARIANT.replace(", bogus = p1 * p1", "")
    body = ep.declare(text, {"i1": 1.0, "i2": 2.0, "i3": 3.0})
    assert body.conserved_names == ["casimir"]


def test_a_missing_parameter_is_named():
    with pytest.raises(ValueError, match="i3"):
        ep.declare(RIGID_BODY_WITH_A_FALSE_INVARIANT.replace(", bogus = p1 * p1", ""), {"i1": 1.0, "i2": 2.0})


def test_a_syntax_error_points_into_the_text():
    text = "algebra = so3,\nvelocity = [w1, w2, w3],\nmomentum = [p1, p2 p3],\nlagrangian = 0.5 * w1 * w1"
    with pytest.raises(ValueError) as caught:
        ep.declare(text)
    assert caught.value.line == 3


def test_evaluations_refuse_a_state_of_the_wrong_length(top):
    with pytest.raises(ValueError, match="6 components"):
        top.rhs([1.0, 2.0])
    with pytest.raises(ValueError, match="1-D sequence of numbers"):
        top.energy("abc")
    with pytest.raises(ValueError, match="state has 2 components"):
        ep.declare(HEAVY_TOP, PARAMS, state=[1.0, 2.0])


# A first-order (gauge) Lagrangian on so3 with an advected vector: l = lambda w3 - k g3, the
# gauge w3 = 1. By hand (the heavy top's conventions above with Pi = dl/dw = (0, 0, lambda)
# constant and the potential k e3 . Gamma): 0 = Pi x Omega + Gamma x (k e3) gives
# Omega = (k g1 / lambda, k g2 / lambda, 1); dGamma/dt = Gamma x Omega, and the rotation the
# flow carries moves by dR/dt = R hat(Omega). The energy <Pi, Omega> - l = k g3 is conserved.
FIRST_ORDER = """algebra = so3,
velocity = [w1, w2, w3],
momentum = [p1, p2, p3],
advected(gamma = [g1, g2, g3], rep = vector),
lagrangian = lambda * w3 - k * g3,
gauge(w3 = 1)"""
FIRST_ORDER_PARAMS = {"lambda": 0.5, "k": 2.0}
FIRST_ORDER_STATE = [0.6, 0.0, 0.8] + [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]


def hat(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def first_order_rhs(x, p=FIRST_ORDER_PARAMS):
    gamma = list(x[:3])
    omega = [p["k"] * gamma[0] / p["lambda"], p["k"] * gamma[1] / p["lambda"], 1.0]
    rotation = np.array(x[3:]).reshape(3, 3)
    return cross(gamma, omega) + list((rotation @ hat(omega)).reshape(9))


@pytest.fixture(scope="module")
def gauge_top():
    return ep.declare(FIRST_ORDER, FIRST_ORDER_PARAMS, state=FIRST_ORDER_STATE)


def test_a_first_order_declaration_describes_its_flow(gauge_top):
    assert gauge_top.dimension == 12
    assert gauge_top.state_names == ["g1", "g2", "g3"] + [f"g{r}{c}" for r in range(3) for c in range(3)]
    assert gauge_top.conserved_names == []
    assert "K" in gauge_top.equations.latex


def test_first_order_rhs_jacobian_and_energy_match_the_hand_derivation(gauge_top):
    x = np.array([0.3, -0.4, 0.5, 0.8, 0.0, 0.6, 0.0, 1.0, 0.0, -0.6, 0.0, 0.8])
    for state in (FIRST_ORDER_STATE, list(x)):
        assert gauge_top.rhs(state) == pytest.approx(first_order_rhs(state), abs=1e-14)
        assert gauge_top.energy(state) == pytest.approx(FIRST_ORDER_PARAMS["k"] * state[2], abs=1e-15)
        assert gauge_top.conserved(state) == {}
    assert_jacobian_matches_central_differences(gauge_top.jacobian(x), first_order_rhs, x)


def test_a_first_order_declaration_simulates_and_keeps_its_energy(gauge_top):
    run = ep.simulate(gauge_top, method="gauss6", dt=0.01, t_end=5.0)
    assert run.x[0] == pytest.approx(FIRST_ORDER_STATE, abs=0)
    assert np.max(np.abs(run.energy - FIRST_ORDER_PARAMS["k"] * 0.8)) < 1e-12
    # Gauss-Legendre keeps the rotation on SO(3) to round-off (R^T R is a quadratic invariant).
    rotation = run.x[-1][3:].reshape(3, 3)
    assert np.max(np.abs(rotation.T @ rotation - np.eye(3))) < 1e-12


# A spin in two fields: l = lambda w3 - k e3.(u + v) with two advected vectors (configuration
# 6, group matrix 3: state 15, a shape no built-in has). With B = U + V fixed in space (u0 + v0
# here, R0 = 1), the axis s = R e3 obeys ds/dt = (k / lambda) B x s: it precesses about B at
# the rate k |B| / lambda (closed form by Rodrigues' rotation), and U = R u, V = R v stay put.
TWO_FIELDS = """algebra = so3,
velocity = [w1, w2, w3],
momentum = [p1, p2, p3],
advected(u = [u1, u2, u3], rep = vector),
advected(v = [v1, v2, v3], rep = vector),
lagrangian = lambda * w3 - k * (u3 + v3),
gauge(w3 = 1)"""


def test_a_first_order_declaration_of_any_shape_precesses_in_closed_form():
    params = {"lambda": 0.8, "k": 1.3}
    u0, v0 = np.array([0.6, 0.0, 0.8]), np.array([0.0, 0.6, 0.8])
    state = list(u0) + list(v0) + [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    spin = ep.declare(TWO_FIELDS, params, state=state)
    assert spin.dimension == 15
    run = ep.simulate(spin, method="gauss6", dt=0.01, t_end=2.0)
    b = u0 + v0
    n = b / np.linalg.norm(b)
    e3 = np.array([0.0, 0.0, 1.0])
    for t, x in zip(run.t, run.x):
        theta = params["k"] * np.linalg.norm(b) * t / params["lambda"]
        s = e3 * math.cos(theta) + np.cross(n, e3) * math.sin(theta) + n * (n @ e3) * (1 - math.cos(theta))
        rotation = x[6:].reshape(3, 3)
        assert np.max(np.abs(rotation[:, 2] - s)) < 1e-9
        assert np.max(np.abs(rotation @ x[:3] - u0)) < 1e-12
        assert np.max(np.abs(rotation @ x[3:6] - v0)) < 1e-12
