"""`ep.systems()` is the registry `ep list` shows: compared with `ep list --json` from the
cargo-built program when there is one, else with a subset known from the sources."""

import json
import subprocess

import pytest

import ep


def by_name():
    return {s["name"]: s for s in ep.systems()}


def test_every_entry_has_the_pinned_keys():
    systems = ep.systems()
    assert len(systems) >= 12
    for s in systems:
        for key in ("name", "algebra", "state_names", "parameters", "conserved"):
            assert key in s, (s["name"], key)
        assert len(s["default_state"]) == len(s["state_names"])
        assert all(isinstance(v, float) for v in s["parameters"].values())


def test_systems_match_ep_list_json(ep_binary):
    if ep_binary is None:
        pytest.skip("no built `ep` program (cargo build) to compare with")
    out = subprocess.run([ep_binary, "list", "--json"], check=True, capture_output=True, text=True)
    listed = json.loads(out.stdout)["systems"]
    mine = ep.systems()
    assert [s["name"] for s in mine] == [s["name"] for s in listed]
    for py, cli in zip(mine, listed):
        assert py["algebra"] == cli["algebra"]
        assert py["description"] == cli["description"]
        assert py["state_names"] == cli["state_names"]
        assert py["parameters"] == cli["parameters"]
        assert py["conserved"] == cli["invariants"]
        assert py["default_state"] == cli["default_state"]
        assert py["defaults"] == cli["defaults"]


def test_known_entries():
    """Independent of the binary: facts from ep-systems' declarations."""
    systems = by_name()
    top = systems["heavy-top"]
    assert top["algebra"] == "so(3) ⋉ R^3"
    assert top["state_names"] == ["p1", "p2", "p3", "g1", "g2", "g3"]
    assert top["conserved"] == ["gravity_norm", "spin_along_gravity"]
    assert set(top["parameters"]) == {"i1", "i2", "i3", "m", "g", "chi1", "chi2", "chi3"}
    body = systems["free-rigid-body"]
    assert body["conserved"] == ["casimir"]
    assert body["algebra"] == "so(3)"
    assert "bmt" in systems


def test_equations_of_a_builtin_render_in_a_notebook():
    eq = ep.equations("heavy-top")
    assert str(eq).startswith("\\begin{aligned}")
    assert eq._repr_latex_() == "$$\n" + str(eq).strip() + "\n$$"
    assert "\\dot{p_{1}}" in eq.latex
    assert "dp1/dt" in eq.unicode


def test_equations_match_ep_equations_latex(ep_binary):
    if ep_binary is None:
        pytest.skip("no built `ep` program (cargo build) to compare with")
    for name in ("free-rigid-body", "kirchhoff", "bmt"):
        out = subprocess.run([ep_binary, "equations", name, "--latex"], check=True, capture_output=True, text=True)
        assert ep.equations(name).latex.strip() == out.stdout.strip()
