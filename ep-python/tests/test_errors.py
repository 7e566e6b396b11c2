"""Bad input raises ValueError (naming what is wrong); a run that fails numerically raises
ep.NumericalError, a RuntimeError and not a ValueError; nothing crashes the interpreter."""

import math

import pytest

import ep


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"system": "heavy-tp"}, "did you mean `heavy-top`"),
        ({"system": "free-rigid-body", "method": "gaus6"}, "did you mean `gauss6`"),
        ({"system": "free-rigid-body", "params": {"i9": 1.0}}, "unknown parameter `i9`"),
        ({"system": "free-rigid-body", "params": {"i1": -1.0}}, "i1 = -1 must be > 0"),
        ({"system": "free-rigid-body", "params": {"i1": "big"}}, "not a number"),
        ({"system": "free-rigid-body", "state": [1.0, 2.0]}, "state has 2 components but free-rigid-body has 3"),
        ({"system": "free-rigid-body", "state": [1.0, math.nan, 0.0]}, r"state\[1\] = NaN is not finite"),
        ({"system": "free-rigid-body", "state": [[1.0, 2.0, 3.0]]}, "1-D sequence"),
        ({"system": "free-rigid-body", "state": "1,2,3"}, "1-D sequence"),
        ({"system": "free-rigid-body", "dt": 0.0}, "dt = 0 must be finite and > 0"),
        ({"system": "free-rigid-body", "dt": math.inf}, "dt = inf"),
        ({"system": "free-rigid-body", "t_end": -1.0}, "t_end = -1 must be finite and >= 0"),
        ({"system": "free-rigid-body", "rtol": -1e-3}, "rtol"),
        ({"system": "free-rigid-body", "atol": math.nan}, "atol"),
        ({"system": "free-rigid-body", "record_every": 0}, "record_every = 0"),
        ({"system": "free-rigid-body", "max_steps": -5}, "max_steps = -5"),
        # Refused before the run: the keyword to change is named as Python spells it.
        ({"system": "free-rigid-body", "method": "rk4", "dt": 1e-6, "t_end": 1e6}, "raise max_steps"),
        ({"system": "free-rigid-body", "method": "dopri5", "rtol": 1e-17}, "rtol 1e-17 is below what double precision"),
    ],
)
def test_bad_input_is_a_value_error(kwargs, match):
    with pytest.raises(ValueError, match=match) as caught:
        ep.simulate(**kwargs)
    assert not isinstance(caught.value, ep.NumericalError)
    assert "--" not in str(caught.value), "messages name keywords, not command-line flags"


def test_a_system_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="ep.systems"):
        ep.simulate(42)


def test_an_exhausted_step_budget_is_a_numerical_error():
    with pytest.raises(ep.NumericalError, match="max_steps") as caught:
        ep.simulate("free-rigid-body", method="dopri5", t_end=1e6, max_steps=100)
    assert isinstance(caught.value, RuntimeError)
    assert not isinstance(caught.value, ValueError)


def test_an_overflowing_state_is_a_numerical_error():
    # Explicit RK4 with a step far beyond its stability limit: the state overflows.
    with pytest.raises(ep.NumericalError):
        ep.simulate("free-rigid-body", state=[1e3, 2e3, 3e3], method="rk4", dt=10.0, t_end=1e4)


def test_unknown_equations_and_g2_arguments_are_value_errors():
    with pytest.raises(ValueError, match="did you mean `kirchhoff`"):
        ep.equations("kirchof")
    with pytest.raises(ValueError, match="unknown particle `tau`"):
        ep.g2(particle="tau", field=1.0, magic=True)
    with pytest.raises(ValueError, match="gamma"):
        ep.g2(field=1.0, gamma=2.0, magic=True)
    with pytest.raises(ValueError, match="ring"):
        ep.g2(field=1.0, magic=True, turns=5)
