//! `ep.g2(...)`: the g-2 measurement, with keyword arguments named as `ep g2`'s flags
//! (`mass_mev` for `--mass-mev`, `n` for `--n`) and a dict with the keys of `ep g2 --json`.
//!
//! The keywords fill ep-cli's typed [`G2Request`] (the same request the command line fills
//! from its flags) and [`ep_cli::commands::g2::run`] measures, so every default, check and
//! number is the command line's. What clap checks for the command line before a request
//! exists (a ring option without `ring`, a beam option without `beam`, `radius` with `field`, a
//! number that is not finite) is checked here, each refusal naming the keyword. The result is
//! the command line's JSON text read by Python's `json` module, so the numbers are exactly
//! those a script reading `ep g2 --json` gets (for a beam without the timing keys, which
//! describe the process rather than the measurement). Not offered: `scan` (a loop over
//! `ep.g2` calls is the Python way), `shard` (for splitting a beam over processes) and the
//! ring's `plot`.

use ep_cli::commands::g2::{BeamRequest, G2Request, RingRequest, DEFAULT_PERIODS};
use pyo3::prelude::*;

use crate::arguments::finite;
use crate::errors::{bad_input, to_py_err};

/// A keyword that only means something with another one: a refusal unless it is unset or
/// `with` is on.
fn requires(given: &[(&str, bool)], with: &str, on: bool) -> PyResult<()> {
    match given.iter().find(|(_, set)| *set) {
        Some((name, _)) if !on => Err(bad_input(format!("{name} needs {with}"))),
        _ => Ok(()),
    }
}

/// The anomalous precession frequency `f_a` of a particle's spin, measured by integration,
/// with its closed form: `ep g2 --json` as a dict. Keywords mirror the flags: `particle`
/// (`"muon"`, `"electron"`), `mass_mev`, `charge`, `anomaly`, `field` (tesla), `gamma` or
/// `magic=True`, `model` (`"bmt"`, `"seed"`, `"reduced"`), `periods`; the storage ring with
/// `ring=True` and `n`, `radius`, `vertical_amplitude`, `radial_amplitude`,
/// `momentum_offset`, `turns`; a sampled beam with `beam=N` and `sigma_delta`, `sigma_y`,
/// `sigma_x`, `seed`, `threads`. `ValueError` for arguments `ep g2` refuses,
/// `ep.NumericalError` for a failed run; the GIL is released during the run.
#[pyfunction]
#[pyo3(signature = (
    *,
    particle = "muon",
    mass_mev = None,
    charge = None,
    anomaly = None,
    field = None,
    gamma = None,
    magic = false,
    model = "bmt",
    periods = None,
    ring = false,
    n = None,
    radius = None,
    vertical_amplitude = None,
    radial_amplitude = None,
    momentum_offset = None,
    turns = None,
    beam = None,
    sigma_delta = None,
    sigma_y = None,
    sigma_x = None,
    seed = None,
    threads = None,
))]
#[allow(clippy::too_many_arguments)] // one keyword per flag of `ep g2`
pub fn g2<'py>(
    py: Python<'py>,
    particle: &str,
    mass_mev: Option<f64>,
    charge: Option<f64>,
    anomaly: Option<f64>,
    field: Option<f64>,
    gamma: Option<f64>,
    magic: bool,
    model: &str,
    periods: Option<f64>,
    ring: bool,
    n: Option<f64>,
    radius: Option<f64>,
    vertical_amplitude: Option<f64>,
    radial_amplitude: Option<f64>,
    momentum_offset: Option<f64>,
    turns: Option<u64>,
    beam: Option<u64>,
    sigma_delta: Option<f64>,
    sigma_y: Option<f64>,
    sigma_x: Option<f64>,
    seed: Option<u64>,
    threads: Option<u64>,
) -> PyResult<Bound<'py, PyAny>> {
    let numbers = [
        ("mass_mev", mass_mev),
        ("charge", charge),
        ("anomaly", anomaly),
        ("field", field),
        ("gamma", gamma),
        ("periods", periods),
    ];
    for (name, value) in numbers {
        if let Some(v) = value {
            finite(name, v)?;
        }
    }
    if gamma.is_some() && magic {
        return Err(bad_input("gamma and magic exclude each other"));
    }
    let ring_only = [
        ("n", n.is_some()),
        ("radius", radius.is_some()),
        ("vertical_amplitude", vertical_amplitude.is_some()),
        ("radial_amplitude", radial_amplitude.is_some()),
        ("momentum_offset", momentum_offset.is_some()),
        ("turns", turns.is_some()),
        ("beam", beam.is_some()),
    ];
    requires(&ring_only, "ring=True", ring)?;
    let beam_only = [
        ("sigma_delta", sigma_delta.is_some()),
        ("sigma_y", sigma_y.is_some()),
        ("sigma_x", sigma_x.is_some()),
        ("seed", seed.is_some()),
        ("threads", threads.is_some()),
    ];
    requires(&beam_only, "beam=N", beam.is_some())?;
    if radius.is_some() && field.is_some() {
        return Err(bad_input(
            "radius and field exclude each other (the ring's field follows from its radius)",
        ));
    }
    let defaults = RingRequest::default();
    let ring = ring.then(|| RingRequest {
        field_index: n.unwrap_or(defaults.field_index),
        radius,
        vertical_amplitude: vertical_amplitude.unwrap_or(defaults.vertical_amplitude),
        radial_amplitude: radial_amplitude.unwrap_or(defaults.radial_amplitude),
        momentum_offset: momentum_offset.unwrap_or(defaults.momentum_offset),
        turns: turns.map_or(defaults.turns, |t| t as usize),
        beam: beam.map(|particles| {
            let whole = BeamRequest::new(particles);
            BeamRequest {
                sigma_delta: sigma_delta.unwrap_or(whole.sigma_delta),
                sigma_y: sigma_y.unwrap_or(whole.sigma_y),
                sigma_x: sigma_x.unwrap_or(whole.sigma_x),
                seed: seed.unwrap_or(whole.seed),
                threads: threads.map(|t| t as usize),
                ..whole
            }
        }),
        scan: None,
        ..defaults
    });
    let request = G2Request {
        particle: particle.to_string(),
        mass_mev,
        charge,
        anomaly,
        field,
        gamma,
        magic,
        model: model.to_string(),
        periods: periods.unwrap_or(DEFAULT_PERIODS),
        ring,
    };
    let text = py
        .detach(move || ep_cli::commands::g2::run(&request, &()).map(|o| o.json_text()))
        .map_err(to_py_err)?;
    // Python's own JSON reader: its numbers are the correctly rounded doubles of the text, as
    // a script reading `ep g2 --json` gets them.
    py.import("json")?.call_method1("loads", (text,))
}
