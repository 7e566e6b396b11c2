//! The JSON of the ring measurements: results, and the partial results of beam shards that
//! `ep merge` reads back (they carry the beam's configuration so the merge can check it and
//! compute the result).

use ep_core::ensemble::Shard;
use ep_core::Method;
use ep_systems::relativistic::g2::{G2Model, Particle};
use ep_systems::relativistic::ring::{
    BeamConfig, BeamPartial, BeamResult, BeamSums, RingConfig, RingResult,
};
use serde_json::{json, Value};

use crate::errors::CliError;

/// The version of ep that wrote a file: a checkpoint or partial result of another version may
/// sum other numbers, so it is refused rather than mixed in.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The marker of a partial-result file.
pub const PARTIAL_KIND: &str = "ep g2 --ring --beam partial result";

/// One particle's ring result (keys `f_a_hz`, `f_a_theory_hz`, `pitch_correction`,
/// `electric_correction` pinned).
pub fn ring_result_json(r: &RingResult) -> Value {
    json!({
        "particle": r.particle,
        "model": r.model.name(),
        "gamma": r.gamma,
        "field_tesla": r.field_tesla,
        "radius_m": r.radius_m,
        "field_index": r.field_index,
        "momentum_offset": r.momentum_offset,
        "vertical_amplitude_m": r.vertical_amplitude_m,
        "radial_amplitude_m": r.radial_amplitude_m,
        "closed_orbit_m": r.closed_orbit_m,
        "f_a_hz": r.f_a_hz,
        "f_a_theory_hz": r.f_a_theory_hz,
        "measured_shift": r.measured_shift,
        "pitch_correction": r.pitch_correction,
        "electric_correction": r.electric_correction,
        "tune_radial": r.tune_radial,
        "tune_vertical": r.tune_vertical,
        "tune_radial_theory": r.tunes_theory.0,
        "tune_vertical_theory": r.tunes_theory.1,
        "quads": r.quads,
        "quad_coverage": r.quad_coverage,
        "aperture_m": r.aperture_m,
        "edm": r.edm,
        "spin_tune": r.spin_tune,
        "spin_tune_theory": r.spin_tune_theory,
        "spin_tilt_rad": r.spin_tilt_rad,
        "spin_tilt_theory_rad": r.spin_tilt_theory_rad,
        "lost": r.loss.is_some(),
        "survival": if r.loss.is_some() { 0.0 } else { 1.0 },
        "lost_turn": r.loss.map(|l| l.turn),
        "lost_azimuth_rad": r.loss.map(|l| l.azimuth),
        "turns": r.turns,
        "steps": r.tracked.stats.steps,
        "evaluations": r.tracked.stats.evaluations,
    })
}

/// A beam's result (the same keys for a whole run and for `ep merge`).
pub fn beam_result_json(config: &BeamConfig, r: &BeamResult) -> Value {
    json!({
        "particle": config.ring.particle.name,
        "model": config.ring.model.name(),
        "particles": r.particles,
        "seed": config.seed,
        "sigma_delta": config.sigma_delta,
        "sigma_y_m": config.sigma_y,
        "sigma_x_m": config.sigma_x,
        "field_tesla": r.field_tesla,
        "radius_m": r.radius_m,
        "field_index": config.ring.field_index,
        "quads": config.ring.quads,
        "quad_coverage": config.ring.quad_coverage,
        "aperture_m": config.ring.aperture_m,
        "edm": config.ring.edm,
        "turns": config.ring.turns,
        "lost": r.lost,
        "survival": r.survival,
        "losses_by_turn": r.losses_by_turn,
        "f_a_hz": r.f_a_hz,
        "f_a_theory_hz": r.f_a_theory_hz,
        "f_a_spread_hz": r.f_a_spread_hz,
        "measured_shift": r.measured_shift,
        "pitch_correction": r.pitch_correction,
        "electric_correction": r.electric_correction,
        "particle_turns": r.particle_turns,
        "steps": r.steps,
        "evaluations": r.evaluations,
    })
}

/// The configuration as JSON (every number round-trips exactly through serde_json).
pub fn beam_config_json(c: &BeamConfig) -> Value {
    let r = &c.ring;
    json!({
        "particle": r.particle.name, "mass_mev": r.particle.mass_mev,
        "charge": r.particle.charge_e, "anomaly": r.particle.anomaly,
        "field_tesla": r.field_tesla, "radius_m": r.radius_m, "field_index": r.field_index,
        "turns": r.turns, "model": r.model.name(), "steps_per_turn": r.steps_per_turn,
        "samples_per_turn": r.samples_per_turn,
        "method": r.method.name(), "rtol": r.rtol,
        "quads": r.quads, "quad_coverage": r.quad_coverage, "aperture_m": r.aperture_m,
        "edm": r.edm,
        "particles": c.particles, "sigma_delta": c.sigma_delta, "sigma_y": c.sigma_y,
        "sigma_x": c.sigma_x,
        "seed": c.seed,
    })
}

fn bad(what: &str) -> CliError {
    CliError::usage(format!(
        "not a partial result of `ep g2 --ring --beam`: {what}"
    ))
}

fn number(v: &Value, key: &str) -> Result<f64, CliError> {
    v.get(key).and_then(Value::as_f64).ok_or_else(|| bad(key))
}

fn integer(v: &Value, key: &str) -> Result<u64, CliError> {
    v.get(key).and_then(Value::as_u64).ok_or_else(|| bad(key))
}

fn text<'a>(v: &'a Value, key: &str) -> Result<&'a str, CliError> {
    v.get(key).and_then(Value::as_str).ok_or_else(|| bad(key))
}

/// Read [`beam_config_json`] back.
pub fn beam_config_from_json(v: &Value) -> Result<BeamConfig, CliError> {
    let particle = Particle {
        name: text(v, "particle")?.to_string(),
        mass_mev: number(v, "mass_mev")?,
        charge_e: number(v, "charge")?,
        anomaly: number(v, "anomaly")?,
    };
    let model: G2Model = text(v, "model")?.parse()?;
    let method: Method = text(v, "method")?.parse()?;
    let mut ring = RingConfig::new(particle);
    ring.field_tesla = number(v, "field_tesla")?;
    ring.radius_m = v.get("radius_m").and_then(Value::as_f64);
    ring.field_index = number(v, "field_index")?;
    ring.turns = integer(v, "turns")? as usize;
    ring.model = model;
    ring.steps_per_turn = v
        .get("steps_per_turn")
        .and_then(Value::as_u64)
        .map(|s| s as usize);
    ring.samples_per_turn = integer(v, "samples_per_turn")? as usize;
    ring.method = method;
    ring.rtol = number(v, "rtol")?;
    // Partial results written before the lattice, the aperture and the EDM existed have the
    // defaults.
    ring.quads = v
        .get("quads")
        .map_or(Ok(ring.quads as u64), |_| integer(v, "quads"))? as usize;
    ring.quad_coverage = v
        .get("quad_coverage")
        .map_or(Ok(ring.quad_coverage), |_| number(v, "quad_coverage"))?;
    ring.aperture_m = v.get("aperture_m").and_then(Value::as_f64);
    ring.edm = v.get("edm").map_or(Ok(0.0), |_| number(v, "edm"))?;
    Ok(BeamConfig {
        ring,
        particles: integer(v, "particles")?,
        sigma_delta: number(v, "sigma_delta")?,
        sigma_y: number(v, "sigma_y")?,
        sigma_x: number(v, "sigma_x")?,
        seed: integer(v, "seed")?,
    })
}

/// A shard's partial result.
pub fn partial_json(config: &BeamConfig, shard: Shard, sums: &BeamSums) -> Value {
    json!({
        "kind": PARTIAL_KIND,
        "version": VERSION,
        "config": beam_config_json(config),
        "shard": shard.to_string(),
        "sums": sums.encode(),
    })
}

/// Read a partial result back: the configuration and the shard's part.
pub fn partial_from_json(v: &Value) -> Result<(BeamConfig, BeamPartial), CliError> {
    if v.get("kind").and_then(Value::as_str) != Some(PARTIAL_KIND) {
        return Err(bad("no `kind` marker"));
    }
    // Another version of ep may sum other numbers: refused, not mixed in.
    let version = v.get("version").and_then(Value::as_str).unwrap_or("none");
    if version != VERSION {
        return Err(CliError::usage(format!(
            "a partial result of ep {version} cannot be merged by ep {}",
            VERSION
        )));
    }
    let config = beam_config_from_json(v.get("config").ok_or_else(|| bad("config"))?)?;
    let shard: Shard = text(v, "shard")?.parse()?;
    let sums = BeamSums::decode(text(v, "sums")?)?;
    Ok((
        config.clone(),
        BeamPartial {
            fingerprint: config.fingerprint(),
            shard,
            sums,
        },
    ))
}
