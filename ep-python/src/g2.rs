//! `ep.g2(...)`: the g-2 measurement, with keyword arguments named as `ep g2`'s flags
//! (`mass_mev` for `--mass-mev`, `n` for `--n`) and a dict with the keys of `ep g2 --json`.
//!
//! The result is the command line's JSON text read by Python's `json` module, so the numbers
//! are exactly those a script reading `ep g2 --json` gets.
//!
//! The keywords are turned into an `ep g2` command line and parsed by ep-cli's own clap
//! definition, so every default, domain and exclusion (`gamma` against `magic`, the ring-only
//! options without `ring`) is the command line's, and so are the configurations built from
//! them and the checks of the results (`ep_cli::g2::measure_uniform`,
//! `ep_cli::g2_ring::ring_config`). Not offered: `scan` (a loop over `ep.g2` calls is the Python way), `shard`
//! (for splitting a beam over processes) and the ring's `plot`.

use clap::FromArgMatches;
use ep_cli::args::{Cli, Command, G2Args};
use ep_cli::beam_json::{beam_result_json, ring_result_json};
use ep_cli::errors::CliError;
use ep_core::ensemble::Shard;
use ep_systems::relativistic::ring::{beam_result, run as run_ring, run_beam_shard};
use pyo3::prelude::*;

use crate::errors::to_py_err;

/// A number as the command line reads it back exactly (Rust's shortest round-trip form).
fn flag_value(v: f64) -> String {
    format!("{v}")
}

/// The `ep g2` arguments for the given keywords, parsed by ep-cli's clap definition; a usage
/// error (with the flags named as keywords) when clap refuses them.
fn parse(flags: Vec<String>) -> Result<G2Args, CliError> {
    let mut argv = vec!["ep".to_string(), "g2".to_string(), "--json".to_string()];
    argv.extend(flags);
    let refuse = |e: clap::Error| {
        // clap's first paragraph is the error (a list of missing arguments continues it on
        // indented lines); the usage line after it names flags a Python caller does not type.
        let text = e.render().to_string();
        let paragraph: Vec<&str> = text
            .lines()
            .map(str::trim)
            .take_while(|l| !l.is_empty())
            .collect();
        CliError::usage(
            paragraph
                .join(" ")
                .trim_start_matches("error: ")
                .to_string(),
        )
    };
    let matches = ep_cli::command()
        .try_get_matches_from(argv)
        .map_err(refuse)?;
    match Cli::from_arg_matches(&matches).map_err(refuse)?.command {
        Some(Command::G2(args)) => Ok(args),
        _ => Err(CliError::usage("not an ep g2 command line")),
    }
}

/// The measurement the parsed arguments ask for, as the JSON text `ep g2 --json` prints: the
/// configurations, checks and runs are ep-cli's own (`ep_cli::g2`, `ep_cli::g2_ring`).
fn measure(args: &G2Args) -> Result<String, CliError> {
    let particle = ep_cli::g2::particle(args)?;
    if !args.ring.ring {
        return Ok(ep_cli::g2::measure_uniform(args, particle)?.to_json());
    }
    let r = &args.ring;
    if r.scan.is_some() || r.shard.is_some() {
        return Err(CliError::usage(
            "ep.g2 takes neither scan nor shard: call it once per value instead",
        ));
    }
    let config = ep_cli::g2_ring::ring_config(args, particle)?;
    let Some(particles) = r.beam else {
        return Ok(ring_result_json(&run_ring(&config)?).to_string());
    };
    let beam = ep_cli::g2_ring::beam_config(args, config, particles);
    let sums = run_beam_shard(&beam, Shard::WHOLE, r.threads, &|_| {})?;
    Ok(beam_result_json(&beam, &beam_result(&beam, &sums)?).to_string())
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
    let mut flags = vec![
        "--particle".to_string(),
        particle.to_string(),
        "--model".to_string(),
        model.to_string(),
    ];
    let numbers = [
        ("--mass-mev", mass_mev),
        ("--charge", charge),
        ("--anomaly", anomaly),
        ("--field", field),
        ("--gamma", gamma),
        ("--periods", periods),
        ("--n", n),
        ("--radius", radius),
        ("--vertical-amplitude", vertical_amplitude),
        ("--radial-amplitude", radial_amplitude),
        ("--momentum-offset", momentum_offset),
        ("--sigma-delta", sigma_delta),
        ("--sigma-y", sigma_y),
        ("--sigma-x", sigma_x),
    ];
    for (flag, value) in numbers {
        if let Some(v) = value {
            flags.push(flag.to_string());
            flags.push(flag_value(v));
        }
    }
    let counts = [
        ("--turns", turns),
        ("--beam", beam),
        ("--seed", seed),
        ("--threads", threads),
    ];
    for (flag, value) in counts {
        if let Some(v) = value {
            flags.push(flag.to_string());
            flags.push(v.to_string());
        }
    }
    for (flag, on) in [("--magic", magic), ("--ring", ring)] {
        if on {
            flags.push(flag.to_string());
        }
    }
    let text = py
        .detach(move || parse(flags).and_then(|args| measure(&args)))
        .map_err(to_py_err)?;
    // Python's own JSON reader: its numbers are the correctly rounded doubles of the text, as
    // a script reading `ep g2 --json` gets them.
    py.import("json")?.call_method1("loads", (text,))
}
