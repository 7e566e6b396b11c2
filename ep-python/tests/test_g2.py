"""ep.g2 returns the dict of `ep g2 --json`: the same keys (compared with the built program
when there is one) and the closed form f_a = a e B / (2 pi m) computed here from CODATA 2018
constants."""

import json
import math
import subprocess

import pytest

import ep

# CODATA 2018: e, c exact; the muon's rest energy and anomaly (BNL/FNAL world average as
# used in ep-systems' constants).
E = 1.602176634e-19
C = 299792458.0
MUON_MEV = 105.6583755
MUON_ANOMALY = 0.001165920705


def closed_form_f_a(field):
    mass_kg = MUON_MEV * 1e6 * E / C**2
    return MUON_ANOMALY * E * field / (2 * math.pi * mass_kg)


def test_uniform_field_keys_and_closed_form():
    result = ep.g2(particle="muon", field=1.45, magic=True)
    for key in ("f_a_hz", "f_a_theory_hz", "omega_a_rad_s", "f_cyclotron_hz", "relative_error", "gamma"):
        assert key in result, key
    assert result["f_a_theory_hz"] == pytest.approx(closed_form_f_a(1.45), rel=1e-12)
    assert result["f_a_hz"] == pytest.approx(closed_form_f_a(1.45), rel=1e-9)
    assert result["gamma"] == pytest.approx(math.sqrt(1 + 1 / MUON_ANOMALY), rel=1e-14)


def test_ring_keys():
    result = ep.g2(particle="muon", magic=True, ring=True, turns=20, vertical_amplitude=0.01)
    for key in ("f_a_hz", "f_a_theory_hz", "pitch_correction", "electric_correction"):
        assert key in result, key
    assert result["turns"] == 20
    assert result["vertical_amplitude_m"] == 0.01
    assert result["pitch_correction"] > 0


def test_same_keys_and_numbers_as_the_command_line(ep_binary):
    if ep_binary is None:
        pytest.skip("no built `ep` program (cargo build) to compare with")
    cases = [
        (dict(field=1.45, magic=True), ["--field", "1.45", "--magic"]),
        (dict(magic=True, ring=True, turns=20, n=0.2), ["--magic", "--ring", "--turns", "20", "--n", "0.2"]),
    ]
    for kwargs, flags in cases:
        out = subprocess.run([ep_binary, "g2", "--json", *flags], check=True, capture_output=True, text=True)
        assert ep.g2(**kwargs) == json.loads(out.stdout)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(field=1.0, magic=True, turns=5), "turns needs ring=True"),
        (dict(field=1.0, magic=True, beam=4), "beam needs ring=True"),
        (dict(magic=True, ring=True, sigma_y=0.01), "sigma_y needs beam=N"),
        (dict(magic=True, ring=True, radius=7.0, field=1.45), "radius and field exclude each other"),
        (dict(field=math.nan, magic=True), "field = NaN is not finite"),
        (dict(field=1.0, gamma=2.0, magic=True), "gamma and magic exclude each other"),
        (dict(field=1.0, gamma=2.0, model="spin"), "model"),
        (dict(magic=True, ring=True, beam=4, threads=0), "threads"),
    ],
)
def test_keywords_the_command_line_refuses_are_value_errors(kwargs, match):
    # The checks clap makes for `ep g2` before a request exists, made here on the keywords.
    with pytest.raises(ValueError, match=match) as caught:
        ep.g2(**kwargs)
    assert not isinstance(caught.value, ep.NumericalError)
    assert "--" not in str(caught.value), "messages name keywords, not command-line flags"


def test_a_beam_is_the_command_lines_beam(ep_binary):
    result = ep.g2(magic=True, ring=True, turns=20, beam=3, sigma_delta=1e-3, seed=7, threads=1)
    assert result["particles"] == 3
    assert result["seed"] == 7
    assert result["sigma_delta"] == 1e-3
    # The timing keys describe the process, not the measurement: the command line adds them.
    assert "wall_seconds" not in result
    if ep_binary is None:
        pytest.skip("no built `ep` program (cargo build) to compare with")
    flags = ["--magic", "--ring", "--turns", "20", "--beam", "3", "--sigma-delta", "1e-3", "--seed", "7", "--threads", "1"]
    out = subprocess.run([ep_binary, "g2", "--json", *flags], check=True, capture_output=True, text=True)
    printed = json.loads(out.stdout)
    for key in ("wall_seconds", "particle_turns_per_second", "threads"):
        del printed[key]
    assert result == printed
