//! `ep g2 --ring`: the g-2 measurement in the storage ring
//! (`ep_systems::relativistic::ring`), for one particle or for a sampled beam (`--beam N`,
//! on `--threads T`, optionally one `--shard I/N` of it, whose partial result `ep merge` reads).

use std::time::Instant;

use ep_core::ensemble::Shard;
use ep_systems::relativistic::g2::{G2Model, Particle};
use ep_systems::relativistic::ring::{
    beam_result, run as run_ring, run_beam_shard, BeamConfig, RingConfig,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::args::G2Args;
use crate::beam_json::{beam_result_json, partial_json, ring_result_json};
use crate::errors::CliError;

/// Run `ep g2 --ring` for `particle`.
pub fn run(args: &G2Args, particle: Particle) -> Result<(), CliError> {
    let r = &args.ring;
    let config = ring_config(args, particle)?;
    if let Some(scan) = &r.scan {
        return crate::g2_scan::run(args, &config, scan, r.plot.as_deref());
    }
    match r.beam {
        None => single(args, &config),
        Some(particles) => beam(args, beam_config(args, config, particles)),
    }
}

/// The ring the flags describe for `particle` (it needs `--magic`). Shared with the Python
/// package's `ep.g2`.
pub fn ring_config(args: &G2Args, particle: Particle) -> Result<RingConfig, CliError> {
    if !args.magic || args.gamma.is_some() {
        return Err(CliError::usage(
            "--ring needs --magic (the ring is built for the magic momentum)".to_string(),
        ));
    }
    let r = &args.ring;
    let mut config = RingConfig::new(particle);
    if let Some(b) = args.field {
        config.field_tesla = b;
    }
    config.radius_m = r.radius;
    config.field_index = r.field_index;
    config.momentum_offset = r.momentum_offset;
    config.vertical_amplitude_m = r.vertical_amplitude;
    config.radial_amplitude_m = r.radial_amplitude;
    config.turns = r.turns;
    config.model = args.model.parse::<G2Model>()?;
    Ok(config)
}

/// The beam of `particles` the flags sample around `ring`.
pub fn beam_config(args: &G2Args, ring: RingConfig, particles: u64) -> BeamConfig {
    let r = &args.ring;
    BeamConfig {
        ring,
        particles,
        sigma_delta: r.sigma_delta,
        sigma_y: r.sigma_y,
        sigma_x: r.sigma_x,
        seed: r.seed,
    }
}

fn single(args: &G2Args, config: &RingConfig) -> Result<(), CliError> {
    let result = run_ring(config)?;
    if args.json {
        say!("{}", ring_result_json(&result));
    } else {
        say!(
            "{} in the ring (R0 = {:.4} m, B0 = {} T, n = {}), model {}: f_a = {:.6} Hz, theory {:.6} Hz, shift {:.4e} (estimates C_p {:.4e} + C_e {:.4e})",
            result.particle,
            result.radius_m,
            result.field_tesla,
            result.field_index,
            result.model,
            result.f_a_hz,
            result.f_a_theory_hz,
            result.measured_shift,
            result.pitch_correction,
            result.electric_correction
        );
    }
    Ok(())
}

fn beam(args: &G2Args, config: BeamConfig) -> Result<(), CliError> {
    let r = &args.ring;
    let particles = config.particles;
    let shard: Shard = match &r.shard {
        Some(s) => s.parse()?,
        None => Shard::WHOLE,
    };
    let count = shard.range(particles).end - shard.range(particles).start;
    let bar = ProgressBar::with_draw_target(Some(count), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("particles {pos}/{len} [{bar:30}] {percent:>3}% eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    let start = Instant::now();
    let sums = run_beam_shard(&config, shard, r.threads, &|_| {
        bar.inc(1);
    });
    bar.finish_and_clear();
    let sums = sums?;
    let seconds = start.elapsed().as_secs_f64();
    let particle_turns = (sums.particles * config.ring.turns as u64) as f64;
    let throughput = particle_turns / seconds;
    if r.shard.is_some() {
        say!("{}", partial_json(&config, shard, &sums));
        note!(
            "shard {shard}: {} particles, {throughput:.3e} particle-turns/s",
            sums.particles
        );
        return Ok(());
    }
    let result = beam_result(&config, &sums)?;
    let mut value = beam_result_json(&config, &result);
    value["wall_seconds"] = seconds.into();
    value["particle_turns_per_second"] = throughput.into();
    value["threads"] = r
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .into();
    if args.json {
        say!("{value}");
    } else {
        say!(
            "beam of {} {}s: f_a = {:.6} Hz (spread {:.3} Hz), theory {:.6} Hz, shift {:.4e} (estimates from the sampled moments: C_p {:.4e} + C_e {:.4e}); {throughput:.3e} particle-turns/s",
            result.particles,
            config.ring.particle.name,
            result.f_a_hz,
            result.f_a_spread_hz,
            result.f_a_theory_hz,
            result.measured_shift,
            result.pitch_correction,
            result.electric_correction
        );
    }
    Ok(())
}
