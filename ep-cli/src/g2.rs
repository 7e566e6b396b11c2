//! `ep g2`: the anomalous precession frequency of a charged particle's spin relative to its
//! momentum in a uniform magnetic field, measured by integrating one of the three models
//! (`ep_systems::relativistic::g2`), against the closed form `a e B / (2 pi m)`.

use crate::args::G2Args;
use crate::errors::CliError;
use crate::numbers::short;
use ep_systems::relativistic::g2::{self, Energy, G2Config, G2Model, G2Result, Particle};

/// Run `ep g2`.
pub fn run(args: &G2Args) -> Result<(), CliError> {
    let particle = particle(args)?;
    if args.ring.ring {
        return crate::g2_ring::run(args, particle);
    }
    let result = measure_uniform(args, particle)?;
    if args.json {
        say!("{}", result.to_json());
    } else {
        say!(
            "{} in {} T, gamma = {:.6}, model {}: f_a = {:.6} Hz (theory a e B / 2 pi m = {:.6} Hz, relative difference {:.2e})",
            result.particle,
            result.field_tesla,
            result.gamma,
            result.model,
            result.f_a_hz,
            result.f_a_theory_hz,
            result.relative_error.unwrap_or(f64::NAN)
        );
    }
    Ok(())
}

/// The particle `--particle` names, with `--mass-mev`, `--charge` and `--anomaly` applied.
pub fn particle(args: &G2Args) -> Result<Particle, CliError> {
    let mut particle = Particle::by_name(&args.particle).map_err(|_| {
        CliError::usage(format!(
            "unknown particle `{}`; known: muon, electron",
            args.particle
        ))
    })?;
    if let Some(m) = args.mass_mev {
        particle.mass_mev = m;
    }
    if let Some(q) = args.charge {
        particle.charge_e = q;
    }
    if let Some(a) = args.anomaly {
        particle.anomaly = a;
    }
    Ok(particle)
}

/// The uniform-field measurement (`ep g2` without `--ring`) for `particle`: the flags' checks,
/// the run, and a refusal of results past double precision. Shared with the Python package's
/// `ep.g2`, so both take the same arguments to the same numbers and errors.
pub fn measure_uniform(args: &G2Args, particle: Particle) -> Result<G2Result, CliError> {
    let field = args
        .field
        .ok_or_else(|| CliError::usage("give --field B_TESLA (or --ring)".to_string()))?;
    let energy = match (args.gamma, args.magic) {
        (Some(g), false) => Energy::Gamma(g),
        (None, true) => Energy::Magic,
        (None, false) => return Err(CliError::usage("give --gamma G or --magic".to_string())),
        (Some(_), true) => {
            return Err(CliError::usage(
                "--gamma and --magic exclude each other".to_string(),
            ))
        }
    };
    let model: G2Model = args.model.parse()?;
    let result = g2::run(
        &G2Config::new(particle, field, energy)
            .model(model)
            .periods(args.periods),
    )?;
    // Numbers past double precision (a field or mass at the edge of the range) must not
    // print `inf` or `NaN`, which is not JSON and no measurement.
    let values = [
        ("f_a_hz", result.f_a_hz),
        ("f_a_theory_hz", result.f_a_theory_hz),
        ("omega_a_rad_s", result.omega_a_rad_s),
        ("omega_a_theory_rad_s", result.omega_a_theory_rad_s),
        ("f_cyclotron_hz", result.f_cyclotron_hz),
        ("f_cyclotron_theory_hz", result.f_cyclotron_theory_hz),
        ("relative_error", result.relative_error.unwrap_or(0.0)),
    ];
    if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
        return Err(CliError::numerical(format!(
            "{name} = {v} is not finite in double precision for --field {}, gamma {}; use a smaller field or gamma",
            short(field),
            short(result.gamma)
        )));
    }
    Ok(result)
}
