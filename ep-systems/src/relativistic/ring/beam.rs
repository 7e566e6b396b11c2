//! A beam in the ring: sampled particles tracked in parallel ([`ep_core::ensemble`]), each
//! reduced at once to a few exact sums ([`BeamSums`]), so memory does not grow with the beam and
//! the result is the same bit for bit on any number of threads and for any sharding.
//!
//! Sampling (particle `i` of seed `s` draws from `SplitMix64::for_particle(s, i)`): the momentum
//! offset `delta ~ N(0, sigma_delta)`, each particle on its closed orbit; the vertical phase space
//! matched to the linear optics, `y ~ N(0, sigma_y)` and `y' ~ N(0, sigma_y sqrt(n) / R0)`, so
//! the betatron amplitude `A^2 = y^2 + (y' R0 / sqrt(n))^2` has `<A^2> = 2 sigma_y^2`. The
//! corrections are estimated from the sampled moments: `C_p = n <A^2> / (4 R0^2)`, `C_e =
//! 2 n (1 - n) beta^2 <rho_e^2> / R0^2`.

use ep_core::ensemble::{run_ensemble, ExactSum, Reduction, Shard, SplitMix64};
use ep_core::Error;
use serde_json::{json, Value};

use super::estimates::{electric_correction, pitch_correction};
use super::measure::{track_particle, RingConfig, RingUnits};
use super::particle::BeamParticle;

/// A beam run.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamConfig {
    /// The ring and the tracking (its amplitudes and offset are ignored: they are sampled).
    pub ring: RingConfig,
    /// Particles in the whole beam.
    pub particles: u64,
    /// RMS momentum offset.
    pub sigma_delta: f64,
    /// RMS height, metres.
    pub sigma_y: f64,
    /// The sampling seed.
    pub seed: u64,
}

impl BeamConfig {
    fn validate(&self) -> Result<(), Error> {
        if self.particles == 0 {
            return Err(Error::invalid("beam", 0, "needs at least one particle"));
        }
        if !(self.sigma_delta.is_finite() && self.sigma_delta >= 0.0) {
            return Err(Error::invalid(
                "sigma_delta",
                self.sigma_delta,
                "must be finite and >= 0",
            ));
        }
        if !(self.sigma_y.is_finite() && self.sigma_y >= 0.0) {
            return Err(Error::invalid(
                "sigma_y",
                self.sigma_y,
                "must be finite and >= 0 (m)",
            ));
        }
        Ok(())
    }

    /// The sampled offsets of particle `index` (natural units) and its squared vertical
    /// amplitude.
    pub fn sample(&self, units: &RingUnits, index: u64) -> (BeamParticle, f64) {
        let mut rng = SplitMix64::for_particle(self.seed, index);
        let ring = &units.ring;
        let sigma_y = self.sigma_y / units.length_m;
        let nu = ring.field_index.sqrt();
        let delta = self.sigma_delta * rng.standard_normal();
        let y = sigma_y * rng.standard_normal();
        let y_slope = sigma_y * nu / ring.radius() * rng.standard_normal();
        let amplitude_sq = y * y + (y_slope * ring.radius() / nu).powi(2);
        (
            BeamParticle {
                delta,
                y,
                y_slope,
                ..BeamParticle::default()
            },
            amplitude_sq,
        )
    }

    /// A fingerprint of everything that determines the physics, for checking that partial
    /// results belong together.
    pub fn fingerprint(&self) -> Value {
        let r = &self.ring;
        json!({
            "particle": r.particle.name, "mass_mev": r.particle.mass_mev,
            "charge": r.particle.charge_e, "anomaly": r.particle.anomaly,
            "field_tesla": r.field_tesla, "radius_m": r.radius_m, "field_index": r.field_index,
            "turns": r.turns, "model": r.model.name(), "steps_per_turn": r.steps_per_turn,
            "method": r.method.name(), "rtol": r.rtol,
            "particles": self.particles, "sigma_delta": self.sigma_delta,
            "sigma_y": self.sigma_y, "seed": self.seed,
        })
    }
}

/// The exact per-beam sums (natural units).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BeamSums {
    /// Particles tracked.
    pub particles: u64,
    /// Sum of the measured `omega_a`.
    pub omega_a: ExactSum,
    /// Sum of `omega_a^2`.
    pub omega_a_sq: ExactSum,
    /// Sum of the squared vertical amplitudes.
    pub amplitude_sq: ExactSum,
    /// Sum of the squared closed-orbit offsets.
    pub closed_orbit_sq: ExactSum,
    /// Integration steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

impl Reduction for BeamSums {
    fn merge(&mut self, other: Self) {
        self.particles += other.particles;
        self.omega_a.merge(&other.omega_a);
        self.omega_a_sq.merge(&other.omega_a_sq);
        self.amplitude_sq.merge(&other.amplitude_sq);
        self.closed_orbit_sq.merge(&other.closed_orbit_sq);
        self.steps += other.steps;
        self.evaluations += other.evaluations;
    }
}

const SUM_KEYS: [&str; 4] = ["omega_a", "omega_a_sq", "amplitude_sq", "closed_orbit_sq"];

impl BeamSums {
    fn sums(&self) -> [&ExactSum; 4] {
        [
            &self.omega_a,
            &self.omega_a_sq,
            &self.amplitude_sq,
            &self.closed_orbit_sq,
        ]
    }

    fn to_json(&self) -> Value {
        let mut m = serde_json::Map::new();
        for (k, s) in SUM_KEYS.iter().zip(self.sums()) {
            m.insert((*k).into(), s.encode().into());
        }
        m.insert("particles".into(), self.particles.into());
        m.insert("steps".into(), self.steps.into());
        m.insert("evaluations".into(), self.evaluations.into());
        Value::Object(m)
    }

    fn from_json(v: &Value) -> Result<Self, Error> {
        let bad = |k: &str| Error::invalid("partial result", k.to_string(), "missing or malformed");
        let sum = |k: &str| {
            v.get(k)
                .and_then(Value::as_str)
                .ok_or_else(|| bad(k))
                .and_then(ExactSum::decode)
        };
        let int = |k: &str| v.get(k).and_then(Value::as_u64).ok_or_else(|| bad(k));
        Ok(BeamSums {
            particles: int("particles")?,
            omega_a: sum(SUM_KEYS[0])?,
            omega_a_sq: sum(SUM_KEYS[1])?,
            amplitude_sq: sum(SUM_KEYS[2])?,
            closed_orbit_sq: sum(SUM_KEYS[3])?,
            steps: int("steps")?,
            evaluations: int("evaluations")?,
        })
    }
}

/// Track the particles of `shard` of the beam on `threads` threads (`None`: all cores);
/// `progress` is called once per finished particle.
pub fn run_beam_shard(
    config: &BeamConfig,
    shard: Shard,
    threads: Option<usize>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<BeamSums, Error> {
    config.validate()?;
    let units = RingUnits::new(&config.ring)?;
    let per_particle = |i: u64| -> Result<BeamSums, Error> {
        let (start, amplitude_sq) = config.sample(&units, i);
        let tracked = track_particle(&config.ring, &units, &start)?;
        let rho = units.ring.closed_orbit(start.delta)?;
        let mut s = BeamSums {
            particles: 1,
            steps: tracked.stats.steps as u64,
            evaluations: tracked.stats.evaluations as u64,
            ..BeamSums::default()
        };
        s.omega_a.add(tracked.omega_a);
        s.omega_a_sq.add(tracked.omega_a * tracked.omega_a);
        s.amplitude_sq.add(amplitude_sq);
        s.closed_orbit_sq.add(rho * rho);
        Ok(s)
    };
    run_ensemble(
        shard.range(config.particles),
        threads,
        per_particle,
        progress,
    )
}

/// The partial result of a shard, as written to a file by `ep g2 --ring --beam N --shard I/N`.
pub fn partial_json(config: &BeamConfig, shard: Shard, sums: &BeamSums) -> Value {
    json!({
        "ep_partial": "g2-ring-beam",
        "config": config.fingerprint(),
        "shard": shard.to_string(),
        "sums": sums.to_json(),
    })
}

/// Merge partial results: they must share one configuration and together be shards `1..N` of
/// one `N`, each once. Returns the configuration fingerprint and the merged sums.
pub fn merge_partials(parts: &[Value]) -> Result<(Value, BeamSums), Error> {
    let first = parts
        .first()
        .ok_or_else(|| Error::invalid("merge", "no parts", "give at least one partial result"))?;
    let config = first.get("config").cloned().unwrap_or(Value::Null);
    let mut seen: Vec<u64> = Vec::new();
    let mut count = None;
    let mut total = BeamSums::default();
    for (k, part) in parts.iter().enumerate() {
        if part.get("ep_partial").and_then(Value::as_str) != Some("g2-ring-beam") {
            return Err(Error::invalid(
                "merge",
                format!("part {}", k + 1),
                "is not a g2 beam partial result",
            ));
        }
        if part.get("config") != Some(&config) {
            return Err(Error::invalid(
                "merge",
                format!("part {}", k + 1),
                "was run with another configuration",
            ));
        }
        let shard: Shard = part
            .get("shard")
            .and_then(Value::as_str)
            .ok_or_else(|| Error::invalid("merge", format!("part {}", k + 1), "has no shard"))?
            .parse()?;
        if *count.get_or_insert(shard.count) != shard.count {
            return Err(Error::invalid(
                "merge",
                shard,
                "the parts split the beam into different numbers of shards",
            ));
        }
        if seen.contains(&shard.index) {
            return Err(Error::invalid("merge", shard, "is given twice"));
        }
        seen.push(shard.index);
        total.merge(BeamSums::from_json(
            part.get("sums").unwrap_or(&Value::Null),
        )?);
    }
    let n = count.unwrap_or(1);
    if seen.len() as u64 != n {
        let missing: Vec<String> = (1..=n)
            .filter(|i| !seen.contains(i))
            .map(|i| format!("{i}/{n}"))
            .collect();
        return Err(Error::invalid(
            "merge",
            format!("missing {}", missing.join(", ")),
            "every shard must be given",
        ));
    }
    Ok((config, total))
}

/// The beam's result from its merged sums (the same numbers for a whole run and for merged
/// shards): `f_a_hz` is the beam mean, the corrections the estimates from the sampled moments.
pub fn beam_result(config: &BeamConfig, sums: &BeamSums) -> Result<Value, Error> {
    let units = RingUnits::new(&config.ring)?;
    let ring = &units.ring;
    let n = sums.particles as f64;
    let tau = std::f64::consts::TAU;
    let mean = sums.omega_a.value() / n;
    let spread = (sums.omega_a_sq.value() / n - mean * mean).max(0.0).sqrt();
    let f_a_theory_hz = (config.ring.particle.anomaly * units.omega0).abs() / tau;
    let f_a_hz = (mean * units.omega0).abs() / tau;
    let radius = ring.radius();
    let beta = ring.magic_momentum() / ring.gamma_magic;
    let amplitude_rms = (sums.amplitude_sq.value() / n).sqrt();
    let rho_rms = (sums.closed_orbit_sq.value() / n).sqrt();
    Ok(json!({
        "particle": config.ring.particle.name,
        "model": config.ring.model.name(),
        "particles": sums.particles,
        "seed": config.seed,
        "sigma_delta": config.sigma_delta,
        "sigma_y_m": config.sigma_y,
        "field_tesla": units.field_tesla,
        "radius_m": radius * units.length_m,
        "field_index": config.ring.field_index,
        "turns": config.ring.turns,
        "f_a_hz": f_a_hz,
        "f_a_theory_hz": f_a_theory_hz,
        "f_a_spread_hz": spread * units.omega0 / tau,
        "measured_shift": 1.0 - f_a_hz / f_a_theory_hz,
        "pitch_correction": pitch_correction(config.ring.field_index, amplitude_rms, radius),
        "electric_correction": electric_correction(config.ring.field_index, beta, rho_rms, radius),
        "particle_turns": sums.particles * config.ring.turns as u64,
        "steps": sums.steps,
        "evaluations": sums.evaluations,
    }))
}
