"""`ep.section`, `ep.sensitivity` and `ep.stability`: against closed forms (the damped
spacecraft's axial spin-up, the free rigid body's steady rotations) and against the `ep`
program's own output (`ep section --out`, `ep sensitivity --json`, `ep stability --json`),
run as a separate process when cargo has built it."""

import csv
import json
import math
import subprocess

import numpy as np
import pytest

import ep


def run_ep(ep_binary, *args):
    out = subprocess.run([ep_binary, *args], check=True, capture_output=True, text=True)
    return out.stdout


def test_spacecraft_sensitivity_is_the_closed_form():
    """dp3/dt = tau - k p3 / c, so p3(T) = c tau / k + (p3(0) - c tau / k) exp(-k T / c):
    d p3(T) / d tau = (c / k)(1 - exp(-k T / c)) and d p3(T) / d p3(0) = exp(-k T / c)."""
    a, c, k, tau, t_end = 2.0, 1.0, 0.1, 0.05, 20.0
    s = ep.sensitivity("damped-spacecraft", params={"a": a, "c": c, "k": k, "tau": tau}, t_end=t_end)
    assert s["param_names"] == ["a", "c", "k", "tau"]
    assert s["dx_dx0"].shape == (3, 3) and s["dx_dp"].shape == (3, 4)
    expected = (c / k) * (1.0 - math.exp(-k * t_end / c))
    assert abs(s["dx_dp"][2, 3] - expected) < 1e-10 * expected
    assert abs(s["dx_dx0"][2, 2] - math.exp(-k * t_end / c)) < 1e-10
    # The axial motion does not see the transverse one (a symmetric body: (Pi x Omega)_3 = 0).
    assert abs(s["dx_dx0"][2, 0]) < 1e-12 and abs(s["dx_dx0"][2, 1]) < 1e-12


def test_sensitivity_equals_the_command_line(ep_binary):
    if ep_binary is None:
        pytest.skip("no ep binary built")
    s = ep.sensitivity("heavy-top", params={"m": 1.2}, method="gauss6", dt=0.02, t_end=2.0)
    cli = json.loads(run_ep(ep_binary, "sensitivity", "heavy-top", "--set", "m=1.2", "--method", "gauss6", "--dt", "0.02", "--t-end", "2"))
    assert s["param_names"] == cli["parameters"]
    assert np.array_equal(s["dx_dx0"], np.array(cli["dx_dx0"]))
    assert np.array_equal(s["dx_dp"], np.array(cli["dx_dp"]))
    for key in ["final_state", "initial_state", "steps", "method", "t_end", "dt"]:
        assert s[key] == cli[key], key


def test_steady_rotation_about_the_middle_axis_is_unstable_with_the_closed_form_rates():
    """Rotation at rate W about axis 2 of a body with I = (2, 1, 2/3): the linearized Euler
    equations give lambda^2 = W^2 (I1 - I2)(I2 - I3) / (I1 I3) = W^2 / 4, so +-W/2 and 0;
    about the largest and smallest axes lambda = +-i W sqrt(...) (stable)."""
    i1, i2, i3 = 2.0, 1.0, 2.0 / 3.0
    w = 1.5
    mid = ep.stability("free-rigid-body", "steady,axis=2", params={"spin": w})
    z = np.sort_complex(mid["eigenvalues"])
    rate = w * math.sqrt((i1 - i2) * (i2 - i3) / (i1 * i3))
    assert mid["eigenvalues"].dtype == np.complex128
    assert not mid["spectrally_stable"]
    assert np.allclose(z, [-rate, 0.0, rate], atol=1e-12)
    top = ep.stability("free-rigid-body", "steady,axis=1", params={"spin": w})
    assert top["spectrally_stable"]
    rate1 = w * math.sqrt((i1 - i2) * (i1 - i3) / (i2 * i3))
    assert np.allclose(np.sort(np.abs(top["eigenvalues"].imag)), [0.0, rate1, rate1], atol=1e-12)
    # A state given as the equilibrium: the same linearization.
    at_state = ep.stability("free-rigid-body", [0.0, i2 * w, 0.0])
    assert np.array_equal(np.sort_complex(at_state["eigenvalues"]), z)


def test_stability_equals_the_command_line(ep_binary):
    if ep_binary is None:
        pytest.skip("no ep binary built")
    for system, eq, sets in [
        ("heavy-top", "hanging", []),
        ("kovalevskaya-top", None, []),
        ("lagrange-top", None, ["spin=2"]),
        ("free-rigid-body", "steady,axis=2", []),
    ]:
        params = dict(s.split("=") for s in sets)
        py = ep.stability(system, eq, params={k: float(v) for k, v in params.items()})
        flags = (["--equilibrium", eq] if eq else []) + [x for s in sets for x in ("--set", s)]
        cli = json.loads(run_ep(ep_binary, "stability", system, *flags, "--json"))
        expected = np.array([complex(re, im) for re, im in cli["eigenvalues"]])
        assert np.array_equal(py["eigenvalues"], expected), system
        assert py["spectrally_stable"] == cli["spectrally_stable"]
        for key in ["equilibrium_state", "jacobian_norm", "largest_real_part", "equilibrium", "parameters"]:
            assert py[key] == cli[key], (system, key)


def test_section_rows_are_the_command_lines_csv(ep_binary, tmp_path):
    if ep_binary is None:
        pytest.skip("no ep binary built")
    args = dict(direction="rising", count=120, seed=0, orbits=6)
    s = ep.section("heavy-top", "p1=0", **args)
    out = tmp_path / "section.csv"
    run_ep(ep_binary, "section", "heavy-top", "--plane", "p1=0", "--count", "120", "--orbits", "6", "--seed", "0", "--out", str(out))
    with open(out) as f:
        rows = list(csv.reader(f))
    assert s.columns == rows[0]
    expected = np.array([[float(v) for v in r] for r in rows[1:]])
    assert s.crossings.shape == expected.shape
    assert np.array_equal(s.crossings, expected)
    assert s.summary["points"] == len(expected)


def test_section_crossings_lie_on_the_plane_and_the_energy_surface():
    s = ep.section("heavy-top", ("p1", 0.0), count=80, orbits=4)
    assert s.columns[:3] == ["orbit", "t", "p1"]
    assert len(s.crossings) == 80
    assert np.max(np.abs(s.crossings[:, 2])) < 1e-9
    assert s.summary["energy_drift"] < 1e-8
    assert sorted(set(s.crossings[:, 0])) == [0.0, 1.0, 2.0, 3.0]


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: ep.section("heavy-top", "q=0"), "state component"),
        (lambda: ep.section("heavy-top", "p1=0", direction="up"), "rising"),
        (lambda: ep.sensitivity("heavy-top", t_end=-1.0), "t_end"),
        (lambda: ep.stability("heavy-top", "sideways"), "equilibrium"),
    ],
)
def test_bad_arguments_are_value_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()
