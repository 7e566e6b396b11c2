"""Events and dense output from Python (`ep.Event`, `events=` in `ep.simulate`,
`result.events`, `result.at(t)`), against the free rigid body's closed form in Jacobi
elliptic functions (free_body.py: pure Python, Landau & Lifshitz section 37) on the
Hairer-Lubich-Wanner body (I = (2, 1, 2/3), Pi0 = (cos 1.1, 0, sin 1.1))."""

import math
import pickle

import numpy as np
import pytest

import ep
from free_body import FreeBody

HLW_INERTIA = (2.0, 1.0, 2.0 / 3.0)
HLW_STATE = (math.cos(1.1), 0.0, math.sin(1.1))
BODY = FreeBody(HLW_INERTIA, HLW_STATE)
# Dormand-Prince 8(5,3) at a tight tolerance: its dense output is of order 7.
TIGHT = dict(method="dop853", rtol=1e-13, atol=1e-15)


def test_the_period_from_events_is_the_elliptic_closed_form():
    """p2 rises through zero once per period T = 4 K(m) / lambda: the spacing of the hits is
    T to 1e-9 (and p2 is zero at each hit)."""
    period = BODY.period()
    run = ep.simulate("free-rigid-body", t_end=3.25 * period, events=[ep.Event("up", "p2", direction="rising")], **TIGHT)
    times = [hit.t for hit in run.events]
    assert len(times) == 3
    for a, b in zip(times, times[1:]):
        assert abs((b - a) - period) < 1e-9, (b - a, period)
    for hit in run.events:
        assert hit.name == "up"
        assert abs(hit.x[1]) < 1e-12
        # The located state is the closed form's there.
        assert np.max(np.abs(hit.x - BODY.pi(hit.t))) < 1e-9


def test_hits_are_in_time_order_and_directions_count_as_asked():
    period = BODY.period()
    events = [
        ep.Event("p2 up", "p2", direction="rising"),
        ep.Event("p2 down", "p2", direction="falling"),
        ep.Event("p2 any", "p2"),
    ]
    run = ep.simulate("free-rigid-body", t_end=2.2 * period, events=events, **TIGHT)
    names = [h.name for h in run.events]
    times = [h.t for h in run.events]
    assert times == sorted(times)
    assert names.count("p2 up") + names.count("p2 down") == names.count("p2 any")
    assert names.count("p2 up") == 2 and names.count("p2 down") == 2


def test_a_terminal_event_ends_the_run_at_its_hit():
    run = ep.simulate(
        "free-rigid-body", t_end=100.0, events=[ep.Event("down", "p2", direction="falling", terminal=True)], **TIGHT
    )
    assert len(run.events) == 1
    hit = run.events[0]
    assert run.t[-1] == hit.t
    assert np.array_equal(run.final_state, hit.x)
    # The first falling crossing of p2 is half a period after the start (p2 = 0 at t = 0,
    # rising first would be the other sign; the closed form decides).
    closed = BODY.pi(hit.t)
    assert abs(closed[1]) < 1e-9


def test_expressions_read_parameters_and_time():
    """`t - 1.25` crosses zero at t = 1.25; `p1 * p1 / i1 + p2 * p2 / i2 + p3 * p3 / i3 - 2 e`
    is the energy identity, never crossing; parameters are the run's values."""
    energy2 = sum(p * p / i for p, i in zip(HLW_STATE, HLW_INERTIA))
    run = ep.simulate(
        "free-rigid-body",
        t_end=3.0,
        events=[
            ep.Event("clock", "t - 1.25", direction="rising"),
            ep.Event("inertia", "t - i1", direction="rising"),
            ep.Event("energy", f"(p1.powi(2) / i1 + p2 * p2 / i2 + p3 * p3 / i3 - {energy2!r}) * 1e6 - 1"),
        ],
        **TIGHT,
    )
    hits = {h.name: h.t for h in run.events}
    assert abs(hits["clock"] - 1.25) < 1e-12
    assert abs(hits["inertia"] - 2.0) < 1e-12
    assert "energy" not in hits
    shifted = ep.simulate("free-rigid-body", t_end=3.0, params={"i1": 2.5}, events=[ep.Event("inertia", "t - i1")], **TIGHT)
    assert abs(shifted.events[0].t - 2.5) < 1e-12


def test_a_callable_event_finds_the_same_hits_as_the_expression():
    period = BODY.period()
    seen = []

    def p2(t, x):
        seen.append(t)
        return x[1]

    compiled = ep.simulate("free-rigid-body", t_end=2.5 * period, events=[ep.Event("up", "p2", "rising")], **TIGHT)
    called = ep.simulate("free-rigid-body", t_end=2.5 * period, events=[ep.Event("up", p2, "rising")], **TIGHT)
    assert seen, "the callable was never called"
    assert [h.t for h in called.events] == [h.t for h in compiled.events]
    assert all(np.array_equal(a.x, b.x) for a, b in zip(called.events, compiled.events))


def test_events_do_not_change_the_trajectory():
    plain = ep.simulate("heavy-top", method="gauss6", dt=0.01, t_end=5.0)
    watched = ep.simulate("heavy-top", method="gauss6", dt=0.01, t_end=5.0, events=[ep.Event("g3", "g3 - 0.9")])
    assert watched.events, "the event should fire for the default top"
    assert np.array_equal(plain.x, watched.x)
    assert np.array_equal(plain.t, watched.t)


def test_a_callable_that_raises_stops_the_run_with_its_exception():
    def broken(t, x):
        if t > 0.5:
            raise ZeroDivisionError("from the event")
        return x[1]

    with pytest.raises(ZeroDivisionError, match="from the event"):
        ep.simulate("free-rigid-body", t_end=5.0, events=[ep.Event("e", broken)])
    with pytest.raises(TypeError, match="must return a float"):
        ep.simulate("free-rigid-body", t_end=1.0, events=[ep.Event("e", lambda t, x: "no")])


@pytest.mark.parametrize(
    "args, error, match",
    [
        (("e", "p2 +"), ValueError, "ends too early"),
        (("e", "p2 ) "), ValueError, "unexpected"),
        (("e", "p2.tan()"), ValueError, "unknown method"),
        (("e", "p2", "up"), ValueError, "rising"),
        (("e", 3.0), TypeError, "string or a callable"),
    ],
)
def test_bad_events_are_refused_when_made(args, error, match):
    with pytest.raises(error, match=match):
        ep.Event(*args)


def test_an_unknown_name_is_refused_with_the_names_there_are():
    with pytest.raises(ValueError, match=r"unknown name `q2`.*p1, p2, p3.*i1, i2, i3"):
        ep.simulate("free-rigid-body", t_end=1.0, events=[ep.Event("e", "q2")])


def test_events_pickle():
    e = ep.Event("up", "p2 - 0.1", direction="falling", terminal=True)
    back = pickle.loads(pickle.dumps(e))
    assert (back.name, back.expr, back.direction, back.terminal) == ("up", "p2 - 0.1", "falling", True)


def test_dense_output_follows_the_closed_form_between_steps():
    run = ep.simulate("free-rigid-body", t_end=10.0, **TIGHT)
    times = np.linspace(0.0, 10.0, 37)[1:-1] + 0.0123
    rows = run.at(times)
    assert rows.shape == (len(times), 3)
    for t, row in zip(times, rows):
        assert np.max(np.abs(row - BODY.pi(t))) < 1e-9
    one = run.at(float(times[5]))
    assert one.shape == (3,)
    assert np.array_equal(one, rows[5])
    assert np.array_equal(run.at(10.0), run.final_state)


def test_lazy_dense_output_is_the_eager_one():
    """Without dense_output=True the first `at` runs again with dense output: the same
    steps, so the same interpolants, bit for bit."""
    for method in ["gauss6", "dop853", "rk4", "dopri5"]:
        lazy = ep.simulate("heavy-top", method=method, dt=0.02, t_end=3.0)
        eager = ep.simulate("heavy-top", method=method, dt=0.02, t_end=3.0, dense_output=True)
        times = np.linspace(0.0, 3.0, 101)
        assert np.array_equal(lazy.at(times), eager.at(times)), method


def test_at_outside_the_run_is_refused():
    run = ep.simulate("free-rigid-body", t_end=1.0)
    with pytest.raises(ValueError, match="interval"):
        run.at(1.5)
    with pytest.raises(ValueError):
        run.at([0.5, float("nan")])
