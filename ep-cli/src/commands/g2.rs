//! `ep g2`: the anomalous precession frequency of a charged particle's spin relative to its
//! momentum, measured by integrating one of the three models
//! (`ep_systems::relativistic::g2`) against the closed form `a e B / (2 pi m)`: in a uniform
//! magnetic field, or in the storage ring (`ep_systems::relativistic::ring`) for one particle,
//! for a sampled beam (`--beam N` on `--threads T`, optionally one `--shard I/N` of it, whose
//! partial result `ep merge` reads), or for one particle per value of a scanned quantity
//! (`--scan`). The Python package's `ep.g2` fills the same [`G2Request`].
//!
//! [`run`] checks the request in the order the command line always has (the particle, the
//! field and energy, the ring's `--magic`, the model, then the beam or scan) and measures; the
//! [`G2Outcome`] renders as the JSON `ep g2 --json` prints ([`G2Outcome::json_text`]) and as
//! text.

use std::time::Instant;

use ep_core::ensemble::Shard;
use ep_systems::relativistic::g2::{self, Energy, G2Config, G2Model, G2Result, Particle};
use ep_systems::relativistic::ring::{
    beam_result, continue_beam_shard, run as run_ring, run_beam_shard, BeamConfig, BeamProgress,
    BeamResult, BeamSums, RingConfig, RingResult,
};
use serde_json::{json, Value};

use crate::errors::CliError;
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::numbers::short;
use crate::output::beam::{beam_result_json, partial_json, ring_result_json};
use crate::output::checkpoint;
use crate::progress::CountProgress;

/// One g-2 measurement: the particle (by name, each constant overridable), the field, the
/// energy (`gamma` or `magic`), the model, and for the storage ring its [`RingRequest`].
#[derive(Debug, Clone, PartialEq)]
pub struct G2Request {
    /// The particle: `muon` or `electron`.
    pub particle: String,
    /// Override the rest energy, in MeV.
    pub mass_mev: Option<f64>,
    /// Override the charge, in units of the elementary charge.
    pub charge: Option<f64>,
    /// Override the anomaly `a = (g - 2) / 2`.
    pub anomaly: Option<f64>,
    /// The magnetic field in tesla (required in a uniform field; the ring's default otherwise).
    pub field: Option<f64>,
    /// The Lorentz factor (excludes `magic`).
    pub gamma: Option<f64>,
    /// The magic Lorentz factor `sqrt(1 + 1/a)`.
    pub magic: bool,
    /// Which equations move the spin: `bmt`, `seed`, `reduced` (the ring takes `bmt`, `seed`).
    pub model: String,
    /// Cyclotron turns to integrate in a uniform field.
    pub periods: f64,
    /// The storage ring instead of a uniform field.
    pub ring: Option<RingRequest>,
}

impl G2Request {
    /// The muon in a uniform field of `field` tesla at `energy`, with the defaults of `ep g2`
    /// (model `bmt`, 10 periods).
    pub fn uniform(field: f64, energy: Energy) -> Self {
        let (gamma, magic) = match energy {
            Energy::Gamma(g) => (Some(g), false),
            Energy::Magic => (None, true),
        };
        G2Request {
            particle: "muon".to_string(),
            mass_mev: None,
            charge: None,
            anomaly: None,
            field: Some(field),
            gamma,
            magic,
            model: "bmt".to_string(),
            periods: DEFAULT_PERIODS,
            ring: None,
        }
    }
}

/// The default number of cyclotron turns in a uniform field.
pub const DEFAULT_PERIODS: f64 = 10.0;

/// The storage ring: a uniform vertical `B0` and a continuous electrostatic quadrupole, and one
/// particle on a betatron orbit, a beam, or a scan.
#[derive(Debug, Clone, PartialEq)]
pub struct RingRequest {
    /// The field index `n` of the quadrupole.
    pub field_index: f64,
    /// The nominal radius `R0` in metres (`B0` then follows from the magic momentum; excludes
    /// the request's `field`).
    pub radius: Option<f64>,
    /// Vertical betatron amplitude, metres.
    pub vertical_amplitude: f64,
    /// Radial betatron amplitude about the closed orbit, metres.
    pub radial_amplitude: f64,
    /// Momentum offset `dp/p` (the particle starts on its closed orbit).
    pub momentum_offset: f64,
    /// Turns tracked (the `f_a` window).
    pub turns: usize,
    /// The number of quadrupole stations `K` (1 with coverage 1: the continuous quadrupole).
    pub quads: usize,
    /// The fraction `F` of the circumference the stations cover (field index `n / F` inside).
    pub quad_coverage: f64,
    /// The aperture radius about the nominal orbit, metres (`None`: no aperture).
    pub aperture: Option<f64>,
    /// The electric dipole moment `eta` (`d = eta e hbar / (4 m c)`).
    pub edm: f64,
    /// A sampled beam instead of one particle.
    pub beam: Option<BeamRequest>,
    /// One particle per value of a quantity, `QUANTITY=V1,V2,..` with QUANTITY one of
    /// `vertical-amplitude`, `radial-amplitude`, `momentum-offset`, `quad-coverage`, `edm`
    /// (excludes `beam`).
    pub scan: Option<String>,
}

impl Default for RingRequest {
    /// The defaults of `ep g2 --ring`: `n = 0.108`, the particle on the nominal orbit, 200
    /// turns, one particle.
    fn default() -> Self {
        RingRequest {
            field_index: 0.108,
            radius: None,
            vertical_amplitude: 0.0,
            radial_amplitude: 0.0,
            momentum_offset: 0.0,
            turns: 200,
            quads: 1,
            quad_coverage: 1.0,
            aperture: None,
            edm: 0.0,
            beam: None,
            scan: None,
        }
    }
}

/// A beam of `particles` sampled about the ring's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamRequest {
    /// How many particles.
    pub particles: u64,
    /// RMS momentum offset.
    pub sigma_delta: f64,
    /// RMS height, metres.
    pub sigma_y: f64,
    /// RMS radial betatron offset from the closed orbits, metres.
    pub sigma_x: f64,
    /// The sampling seed.
    pub seed: u64,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Only shard `I/N` of the beam, whose partial result `ep merge` combines.
    pub shard: Option<String>,
    /// Where to keep the run's progress ([`crate::output::checkpoint`]).
    pub checkpoint: Option<std::path::PathBuf>,
    /// A checkpoint to continue from.
    pub resume: Option<std::path::PathBuf>,
}

impl BeamRequest {
    /// A beam of `particles` with no spread, seed 1, on all cores, whole.
    pub fn new(particles: u64) -> Self {
        BeamRequest {
            particles,
            sigma_delta: 0.0,
            sigma_y: 0.0,
            sigma_x: 0.0,
            seed: 1,
            threads: None,
            shard: None,
            checkpoint: None,
            resume: None,
        }
    }
}

/// What a g-2 measurement found.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one value per command; boxing would buy nothing
pub enum G2Outcome {
    /// In a uniform field.
    Uniform(G2Result),
    /// One particle in the ring.
    Ring(RingResult),
    /// A whole beam in the ring.
    Beam {
        /// The beam.
        config: BeamConfig,
        /// Its result.
        result: BeamResult,
        /// Wall time of the tracking, seconds.
        seconds: f64,
        /// The worker threads it ran on.
        threads: usize,
    },
    /// One shard of a beam: the partial result `ep merge` reads.
    Partial {
        /// The beam.
        config: BeamConfig,
        /// Which shard.
        shard: Shard,
        /// Its sums.
        sums: BeamSums,
        /// Wall time of the tracking, seconds.
        seconds: f64,
    },
    /// One particle per value of a quantity.
    Scan {
        /// The quantity's name (`vertical-amplitude`, ...).
        quantity: &'static str,
        /// Its axis label.
        label: &'static str,
        /// The ring the values vary.
        base: RingConfig,
        /// Each value with its result.
        points: Vec<(f64, RingResult)>,
    },
}

impl G2Outcome {
    /// The measurement as the JSON text `ep g2 --json` prints (a beam's timing, which is about
    /// this process rather than the measurement, is added by the command line).
    pub fn json_text(&self) -> String {
        match self {
            G2Outcome::Uniform(result) => result.to_json(),
            G2Outcome::Ring(result) => ring_result_json(result).to_string(),
            G2Outcome::Beam { config, result, .. } => beam_result_json(config, result).to_string(),
            G2Outcome::Partial {
                config,
                shard,
                sums,
                ..
            } => partial_json(config, *shard, sums).to_string(),
            G2Outcome::Scan {
                quantity, points, ..
            } => {
                let rows: Vec<Value> = points.iter().map(|(v, r)| point_json(*v, r)).collect();
                json!({ "scan": quantity, "points": rows }).to_string()
            }
        }
    }
}

/// The particle the request names, with its overrides applied.
pub fn particle(request: &G2Request) -> Result<Particle, CliError> {
    let mut particle = Particle::by_name(&request.particle).map_err(|_| {
        CliError::usage(format!(
            "unknown particle `{}`; known: muon, electron",
            request.particle
        ))
    })?;
    if let Some(m) = request.mass_mev {
        particle.mass_mev = m;
    }
    if let Some(q) = request.charge {
        particle.charge_e = q;
    }
    if let Some(a) = request.anomaly {
        particle.anomaly = a;
    }
    Ok(particle)
}

/// The uniform-field measurement for `particle`: the request's checks, the run, and a refusal
/// of results past double precision.
pub fn measure_uniform(request: &G2Request, particle: Particle) -> Result<G2Result, CliError> {
    let field = request
        .field
        .ok_or_else(|| CliError::usage("give --field B_TESLA (or --ring)".to_string()))?;
    let energy = match (request.gamma, request.magic) {
        (Some(g), false) => Energy::Gamma(g),
        (None, true) => Energy::Magic,
        (None, false) => return Err(CliError::usage("give --gamma G or --magic".to_string())),
        (Some(_), true) => {
            return Err(CliError::usage(
                "--gamma and --magic exclude each other".to_string(),
            ))
        }
    };
    let model: G2Model = request.model.parse()?;
    let result = g2::run(
        &G2Config::new(particle, field, energy)
            .model(model)
            .periods(request.periods),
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

/// The ring `ring` describes for `particle` (it needs `magic`).
pub fn ring_config(
    request: &G2Request,
    ring: &RingRequest,
    particle: Particle,
) -> Result<RingConfig, CliError> {
    if !request.magic || request.gamma.is_some() {
        return Err(CliError::usage(
            "--ring needs --magic (the ring is built for the magic momentum)".to_string(),
        ));
    }
    let mut config = RingConfig::new(particle);
    if let Some(b) = request.field {
        config.field_tesla = b;
    }
    config.radius_m = ring.radius;
    config.field_index = ring.field_index;
    config.momentum_offset = ring.momentum_offset;
    config.vertical_amplitude_m = ring.vertical_amplitude;
    config.radial_amplitude_m = ring.radial_amplitude;
    config.turns = ring.turns;
    config.quads = ring.quads;
    config.quad_coverage = ring.quad_coverage;
    config.aperture_m = ring.aperture;
    config.edm = ring.edm;
    config.model = request.model.parse::<G2Model>()?;
    Ok(config)
}

/// The beam `beam` samples around `ring`.
pub fn beam_config(ring: RingConfig, beam: &BeamRequest) -> BeamConfig {
    BeamConfig {
        ring,
        particles: beam.particles,
        sigma_delta: beam.sigma_delta,
        sigma_y: beam.sigma_y,
        sigma_x: beam.sigma_x,
        seed: beam.seed,
    }
}

/// Measure what the request asks for; a beam reports each tracked particle to `progress`
/// (started with the number of particles this run tracks).
pub fn run(request: &G2Request, progress: &dyn CountProgress) -> Result<G2Outcome, CliError> {
    let particle = particle(request)?;
    let Some(ring) = &request.ring else {
        return Ok(G2Outcome::Uniform(measure_uniform(request, particle)?));
    };
    let config = ring_config(request, ring, particle)?;
    if let Some(scan) = &ring.scan {
        return run_scan(&config, scan);
    }
    let Some(beam) = &ring.beam else {
        return Ok(G2Outcome::Ring(run_ring(&config)?));
    };
    let config = beam_config(config, beam);
    let shard: Shard = match &beam.shard {
        Some(s) => s.parse()?,
        None => Shard::WHOLE,
    };
    let range = shard.range(config.particles);
    progress.start(range.end - range.start);
    let start = Instant::now();
    let sums = if beam.checkpoint.is_some() || beam.resume.is_some() {
        checkpointed_run(&config, shard, beam, progress)
    } else {
        run_beam_shard(&config, shard, beam.threads, &|_| progress.advance()).map_err(Into::into)
    };
    progress.finish();
    let sums = sums?;
    let seconds = start.elapsed().as_secs_f64();
    if beam.shard.is_some() {
        return Ok(G2Outcome::Partial {
            config,
            shard,
            sums,
            seconds,
        });
    }
    let result = beam_result(&config, &sums)?;
    Ok(G2Outcome::Beam {
        config,
        result,
        seconds,
        threads: beam
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
    })
}

/// The beam's shard run in chunks, continuing from `beam.resume` if given, its progress written
/// to `beam.checkpoint` every [`CHECKPOINT_SECONDS`] and when a stop is requested
/// ([`crate::interrupt`]), which ends the run with [`CliError::interrupted`]. The sums are
/// those of an uninterrupted run bit for bit ([`continue_beam_shard`]).
fn checkpointed_run(
    config: &BeamConfig,
    shard: Shard,
    beam: &BeamRequest,
    progress: &dyn CountProgress,
) -> Result<BeamSums, CliError> {
    let mut state = match &beam.resume {
        Some(path) => checkpoint::read(path, config, shard)?,
        None => BeamProgress::start(config, shard),
    };
    for _ in 0..state.done(config) {
        progress.advance();
    }
    let threads = beam
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    // Chunks long enough to keep every thread busy, short enough that a stop waits little.
    let chunk = 8 * threads as u64;
    let mut last_written = Instant::now();
    let mut write_error = None;
    let mut write = |state: &BeamProgress| {
        if let Some(path) = &beam.checkpoint {
            if let Err(e) = checkpoint::write(path, config, state) {
                write_error = Some(e);
            }
        }
    };
    let finished = continue_beam_shard(
        config,
        &mut state,
        beam.threads,
        chunk,
        &|_| progress.advance(),
        &mut |state| {
            let stop = crate::interrupt::requested();
            if stop || last_written.elapsed().as_secs_f64() >= CHECKPOINT_SECONDS {
                write(state);
                last_written = Instant::now();
            }
            !stop
        },
    )?;
    if let Some(e) = write_error {
        return Err(e);
    }
    if !finished {
        let done = state.done(config);
        let total = shard.range(config.particles).end - shard.range(config.particles).start;
        return Err(CliError::interrupted(match &beam.checkpoint {
            Some(path) => format!(
                "interrupted after {done} of {total} particles; progress kept in `{}`: continue with --resume {}",
                path.display(),
                path.display()
            ),
            None => format!("interrupted after {done} of {total} particles (no --checkpoint to keep them)"),
        }));
    }
    if let Some(path) = &beam.checkpoint {
        checkpoint::write(path, config, &state)?;
    }
    Ok(state.sums)
}

/// The longest time between two checkpoints of a running beam, seconds.
pub const CHECKPOINT_SECONDS: f64 = 5.0;

/// One tracked particle per value of the scanned quantity.
fn run_scan(base: &RingConfig, spec: &str) -> Result<G2Outcome, CliError> {
    let (which, values) = parse(spec)?;
    let (quantity, label) = QUANTITIES[which];
    let mut points = Vec::with_capacity(values.len());
    for &v in &values {
        let r = run_ring(&with_value(base, which, v))
            .map_err(|e| CliError::from(e).context(format!("{quantity} {v}")))?;
        points.push((v, r));
    }
    Ok(G2Outcome::Scan {
        quantity,
        label,
        base: base.clone(),
        points,
    })
}

/// The quantities a scan can vary: name, axis label, and the field of the configuration.
const QUANTITIES: [(&str, &str); 5] = [
    ("vertical-amplitude", "vertical betatron amplitude A (m)"),
    ("radial-amplitude", "radial betatron amplitude (m)"),
    ("momentum-offset", "momentum offset delta = dp/p"),
    ("quad-coverage", "quadrupole coverage F"),
    ("edm", "electric dipole moment eta"),
];

/// The index of `edm` in [`QUANTITIES`] (its scan draws the tilt).
const EDM: usize = 4;

/// The most points a scan tracks (each is a full run).
const MAX_SCAN_POINTS: usize = 200;

/// `QUANTITY=V1,V2,..` parsed: the quantity's index in [`QUANTITIES`] and the values.
fn parse(spec: &str) -> Result<(usize, Vec<f64>), CliError> {
    let names: Vec<&str> = QUANTITIES.iter().map(|q| q.0).collect();
    let bad = |why: &str| {
        CliError::usage(format!(
            "--scan `{spec}`: {why} (give QUANTITY=V1,V2,.. with QUANTITY one of {})",
            names.join(", ")
        ))
    };
    let (name, list) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let which = names
        .iter()
        .position(|n| *n == name.trim())
        .ok_or_else(|| bad("unknown quantity"))?;
    let values = list
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<Vec<f64>, _>>()
        .map_err(|_| bad("a value is not a number"))?;
    if values.len() < 2 || values.len() > MAX_SCAN_POINTS {
        return Err(bad(&format!("give 2 to {MAX_SCAN_POINTS} values")));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(bad("values must be finite"));
    }
    Ok((which, values))
}

/// `base` with quantity `which` set to `value`.
fn with_value(base: &RingConfig, which: usize, value: f64) -> RingConfig {
    let mut c = base.clone();
    match which {
        0 => c.vertical_amplitude_m = value,
        1 => c.radial_amplitude_m = value,
        2 => c.momentum_offset = value,
        3 => c.quad_coverage = value,
        _ => c.edm = value,
    }
    c
}

/// One point of a scan as JSON.
fn point_json(value: f64, r: &RingResult) -> Value {
    let estimate = r.pitch_correction + r.electric_correction;
    json!({
        "value": value,
        "f_a_hz": r.f_a_hz,
        "measured_shift": r.measured_shift,
        "pitch_correction": r.pitch_correction,
        "electric_correction": r.electric_correction,
        "estimate": estimate,
        "ratio": r.measured_shift / estimate,
        "tune_radial_theory": r.tunes_theory.0,
        "tune_vertical_theory": r.tunes_theory.1,
        "spin_tune": r.spin_tune,
        "spin_tilt_rad": r.spin_tilt_rad,
        "spin_tilt_theory_rad": r.spin_tilt_theory_rad,
        "lost": r.loss.is_some(),
    })
}

/// The EDM scan's picture: the measured tilt beside `atan(eta beta / 2 a)`, and `f_a` against
/// `f_a(0) / cos(tilt)` as a ratio.
fn tilt_figure(label: &str, model: &str, points: &[(f64, RingResult)]) -> Vec<Vec<Panel>> {
    let series = |f: &dyn Fn(&RingResult) -> f64| -> Vec<(f64, f64)> {
        points.iter().map(|(v, r)| (*v, f(r))).collect()
    };
    let tilt = Panel {
        title: "tilt of the precession plane: tracked (circles) and atan(eta beta / 2a) (line)"
            .to_string(),
        x_label: label.to_string(),
        y_label: "tilt (rad)".to_string(),
        curves: vec![
            Curve {
                label: "atan(eta beta / 2a)".to_string(),
                points: series(&|r| r.spin_tilt_theory_rad),
                style: LineStyle::Solid,
            },
            Curve {
                label: format!("tracked ({model})"),
                points: series(&|r| r.spin_tilt_rad),
                style: LineStyle::Markers,
            },
        ],
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    let ratio = Panel {
        title: "tracked tilt / atan(eta beta / 2a)".to_string(),
        x_label: label.to_string(),
        y_label: "ratio".to_string(),
        curves: vec![Curve {
            label: "tracked / theory".to_string(),
            points: series(&|r| r.spin_tilt_rad / r.spin_tilt_theory_rad),
            style: LineStyle::Markers,
        }],
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    vec![vec![tilt, ratio]]
}

/// The scan's picture, two panels: shift and estimate in parts per billion, and their ratio.
pub fn scan_figure(label: &str, model: &str, points: &[(f64, RingResult)]) -> Vec<Vec<Panel>> {
    let ppb = |f: &dyn Fn(&RingResult) -> f64| -> Vec<(f64, f64)> {
        points.iter().map(|(v, r)| (*v, 1e9 * f(r))).collect()
    };
    let shifts = Panel {
        title: "shift of f_a: tracked (circles) and estimate C_p + C_e (line)".to_string(),
        x_label: label.to_string(),
        y_label: "1 - f_a / (a e B / 2 pi m)  (ppb)".to_string(),
        curves: vec![
            Curve {
                label: "estimate C_p + C_e".to_string(),
                points: ppb(&|r| r.pitch_correction + r.electric_correction),
                style: LineStyle::Solid,
            },
            Curve {
                label: format!("tracked ({model})"),
                points: ppb(&|r| r.measured_shift),
                style: LineStyle::Markers,
            },
        ],
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    let ratio = Panel {
        title: "tracked shift / estimate".to_string(),
        x_label: label.to_string(),
        y_label: "ratio".to_string(),
        curves: vec![Curve {
            label: "tracked / (C_p + C_e)".to_string(),
            points: points
                .iter()
                .map(|(v, r)| {
                    (
                        *v,
                        r.measured_shift / (r.pitch_correction + r.electric_correction),
                    )
                })
                .collect(),
            style: LineStyle::Markers,
        }],
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    vec![vec![shifts, ratio]]
}

/// Particle-turns tracked per second of wall time.
#[cfg(feature = "cli")]
fn throughput(config: &BeamConfig, sums: &BeamSums, seconds: f64) -> f64 {
    (sums.particles * config.ring.turns as u64) as f64 / seconds
}

/// What `ep g2` prints besides the measurement.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct G2Outputs {
    /// One JSON object on stdout instead of text (`--json`).
    pub json: bool,
    /// With a scan: the SVG of the shift and the estimate against the quantity (`--plot`).
    pub plot: Option<std::path::PathBuf>,
}

/// `ep g2`: measure, with a particle counter on stderr for a beam, and print the result (a
/// shard's partial result always as JSON, its throughput on stderr).
#[cfg(feature = "cli")]
pub fn main(request: &G2Request, outputs: &G2Outputs) -> Result<(), CliError> {
    use crate::output::bar::ParticleBar;
    use crate::output::plot::render_svg;

    let outcome = run(request, &ParticleBar::default())?;
    match &outcome {
        G2Outcome::Uniform(result) => {
            if outputs.json {
                say!("{}", outcome.json_text());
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
        }
        G2Outcome::Ring(result) => {
            if outputs.json {
                say!("{}", outcome.json_text());
            } else if let Some(loss) = result.loss {
                say!(
                    "{} in the ring (R0 = {:.4} m, aperture {} m): lost in turn {} at azimuth {:.4} rad; nothing measured",
                    result.particle,
                    result.radius_m,
                    result.aperture_m.unwrap_or(f64::NAN),
                    loss.turn,
                    loss.azimuth
                );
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
        }
        G2Outcome::Partial {
            config,
            shard,
            sums,
            seconds,
        } => {
            say!("{}", outcome.json_text());
            note!(
                "shard {shard}: {} particles, {:.3e} particle-turns/s",
                sums.particles,
                throughput(config, sums, *seconds)
            );
        }
        G2Outcome::Beam {
            config,
            result,
            seconds,
            threads,
        } => {
            let throughput = result.particle_turns as f64 / seconds;
            let mut value = beam_result_json(config, result);
            value["wall_seconds"] = (*seconds).into();
            value["particle_turns_per_second"] = throughput.into();
            value["threads"] = (*threads).into();
            if outputs.json {
                say!("{value}");
            } else {
                say!(
                    "beam of {} {}s ({} lost, survival {:.4}): f_a = {:.6} Hz (spread {:.3} Hz), theory {:.6} Hz, shift {:.4e} (estimates from the sampled moments: C_p {:.4e} + C_e {:.4e}); {throughput:.3e} particle-turns/s",
                    result.particles,
                    config.ring.particle.name,
                    result.lost,
                    result.survival,
                    result.f_a_hz,
                    result.f_a_spread_hz,
                    result.f_a_theory_hz,
                    result.measured_shift,
                    result.pitch_correction,
                    result.electric_correction
                );
            }
        }
        G2Outcome::Scan {
            quantity,
            label,
            base,
            points,
        } => {
            if let Some(path) = &outputs.plot {
                let title = format!(
                    "{} in the ring (n = {}, {} turns, model {})",
                    base.particle.name, base.field_index, base.turns, base.model
                );
                let figure = if *quantity == QUANTITIES[EDM].0 {
                    tilt_figure(label, base.model.name(), points)
                } else {
                    scan_figure(label, base.model.name(), points)
                };
                let svg = render_svg(&title, &figure)?;
                crate::output::files::write_atomically(path, svg.as_bytes())?;
            }
            if outputs.json {
                say!("{}", outcome.json_text());
            } else {
                say!(
                    "{quantity:>20} {:>16} {:>14} {:>14} {:>10}",
                    "f_a_hz",
                    "shift",
                    "estimate",
                    "ratio"
                );
                for (v, r) in points {
                    let estimate = r.pitch_correction + r.electric_correction;
                    say!(
                        "{v:>20} {:>16.6} {:>14.6e} {:>14.6e} {:>10.6}",
                        r.f_a_hz,
                        r.measured_shift,
                        estimate,
                        r.measured_shift / estimate
                    );
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The library path of `ep g2 --field 1.45 --magic`: the measured f_a agrees with the
    /// closed form, and the request's exclusions are the command line's.
    #[test]
    fn a_uniform_request_measures_f_a() {
        let outcome = run(&G2Request::uniform(1.45, Energy::Magic), &()).unwrap();
        let G2Outcome::Uniform(result) = &outcome else {
            panic!("{outcome:?}");
        };
        assert!(result.relative_error.unwrap().abs() < 1e-6, "{result:?}");
        // serde_json's reader may round the last digit (Python's does not): compare loosely.
        let text: Value = serde_json::from_str(&outcome.json_text()).unwrap();
        let printed = text["f_a_hz"].as_f64().unwrap();
        assert!(
            (printed - result.f_a_hz).abs() <= 1e-15 * result.f_a_hz,
            "{printed}"
        );
        let both = G2Request {
            gamma: Some(3.0),
            ..G2Request::uniform(1.45, Energy::Magic)
        };
        let e = run(&both, &()).unwrap_err();
        assert!(e.message().contains("exclude each other"), "{e}");
    }
}
