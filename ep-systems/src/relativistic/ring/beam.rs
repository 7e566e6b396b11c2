//! A beam in the ring: sampled particles tracked in parallel ([`ep_core::ensemble`]), each
//! reduced at once to a few exact sums ([`BeamSums`]), so memory does not grow with the beam and
//! the result is the same bit for bit on any number of threads and for any sharding.
//!
//! Sampling (particle `i` of seed `s` draws from `SplitMix64::for_particle(s, i)`): the momentum
//! offset `delta ~ N(0, sigma_delta)`, each particle on its closed orbit; the vertical phase space
//! matched to the linear optics, `y ~ N(0, sigma_y)` and `y' ~ N(0, sigma_y sqrt(n) / R0)`, so
//! the betatron amplitude `A^2 = y^2 + (y' R0 / sqrt(n))^2` has `<A^2> = 2 sigma_y^2`; the
//! radial phase space about the closed orbit likewise, `x ~ N(0, sigma_x)` and `x' ~ N(0,
//! sigma_x sqrt(1 - n) / R0)` (drawn after the vertical numbers, so a beam without radial
//! spread samples exactly what it did before `sigma_x` existed). The corrections are estimated
//! from the sampled moments: `C_p = n <A^2> / (4 R0^2)`, `C_e = 2 n (1 - n) beta^2 <rho_e^2> /
//! R0^2` (the radial betatron motion about the closed orbit has no first-order estimate of its
//! own: the electric term averages over it; what tracking measures beyond that is its own
//! answer).
//!
//! With an aperture, a lost particle counts in `particles`, `lost` and `losses_by_turn` only:
//! the rates and moments are sums over the survivors. With discrete quadrupole stations the
//! phase space is matched to the lattice's Twiss functions at the start.

use ep_core::Error;
use ep_core::ensemble::{ExactSum, Reduction, Shard, SplitMix64, run_ensemble};

use super::estimates::{electric_correction, pitch_correction};
use super::measure::{RingConfig, RingUnits, track_particle};
use super::optics::PlaneOptics;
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
    /// RMS radial betatron offset from the closed orbit, metres.
    pub sigma_x: f64,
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
        for (name, sigma) in [("sigma_y", self.sigma_y), ("sigma_x", self.sigma_x)] {
            if !(sigma.is_finite() && sigma >= 0.0) {
                return Err(Error::invalid(name, sigma, "must be finite and >= 0 (m)"));
            }
        }
        Ok(())
    }

    /// The sampled offsets of particle `index` (natural units) and its squared vertical
    /// amplitude.
    pub fn sample(&self, units: &RingUnits, index: u64) -> (BeamParticle, f64) {
        let mut rng = SplitMix64::for_particle(self.seed, index);
        let ring = &units.ring;
        let sigma_y = self.sigma_y / units.length_m;
        let sigma_x = self.sigma_x / units.length_m;
        let (nu_x, nu_y) = ring.linear_tunes();
        let delta = self.sigma_delta * rng.standard_normal();
        let (y, y_slope, amplitude_sq, x, x_slope);
        match ring.optics().ok().filter(|_| !ring.lattice.is_uniform()) {
            None => {
                y = sigma_y * rng.standard_normal();
                y_slope = sigma_y * nu_y / ring.radius() * rng.standard_normal();
                amplitude_sq = y * y + (y_slope * ring.radius() / nu_y).powi(2);
                x = sigma_x * rng.standard_normal();
                x_slope = sigma_x * nu_x / ring.radius() * rng.standard_normal();
            }
            Some((radial, vertical)) => {
                // Matched to the lattice's Twiss functions at the start: y = sigma a,
                // y' = (sigma / beta) (b - alpha a); the amplitude of the smooth approximation,
                // A^2 = eps R0 / nu with the invariant eps = (y^2 + (alpha y + beta y')^2) / beta.
                let matched = |sigma: f64, a: f64, b: f64, plane: &PlaneOptics| {
                    let (u, slope) = (sigma * a, sigma / plane.beta * (b - plane.alpha * a));
                    let eps = (u * u + (plane.alpha * u + plane.beta * slope).powi(2)) / plane.beta;
                    (u, slope, eps * ring.radius() / plane.tune)
                };
                let (a, b) = (rng.standard_normal(), rng.standard_normal());
                (y, y_slope, amplitude_sq) = matched(sigma_y, a, b, &vertical);
                let (a, b) = (rng.standard_normal(), rng.standard_normal());
                (x, x_slope, _) = matched(sigma_x, a, b, &radial);
            }
        }
        (
            BeamParticle {
                delta,
                x,
                x_slope,
                y,
                y_slope,
            },
            amplitude_sq,
        )
    }

    /// A fingerprint of everything that determines the physics (the configuration's debug
    /// form, which names every field), for checking that partial results belong together.
    pub fn fingerprint(&self) -> String {
        format!("{self:?}")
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
    /// Particles lost on the aperture (their rates are not in the sums).
    pub lost: u64,
    /// The lost particles by the turn they were lost in (index = turn; trailing zeros
    /// dropped).
    pub losses_by_turn: Vec<u64>,
}

impl Reduction for BeamSums {
    fn merge(&mut self, other: Self) {
        self.particles += other.particles;
        self.lost += other.lost;
        if self.losses_by_turn.len() < other.losses_by_turn.len() {
            self.losses_by_turn.resize(other.losses_by_turn.len(), 0);
        }
        for (mine, theirs) in self.losses_by_turn.iter_mut().zip(&other.losses_by_turn) {
            *mine += theirs;
        }
        self.omega_a.merge(&other.omega_a);
        self.omega_a_sq.merge(&other.omega_a_sq);
        self.amplitude_sq.merge(&other.amplitude_sq);
        self.closed_orbit_sq.merge(&other.closed_orbit_sq);
        self.steps += other.steps;
        self.evaluations += other.evaluations;
    }
}

impl BeamSums {
    /// A one-line text form that [`decode`](Self::decode) reads back exactly:
    /// `particles:N steps:N evaluations:N omega_a:SUM omega_a_sq:SUM amplitude_sq:SUM
    /// closed_orbit_sq:SUM lost:N losses:TURN=N,TURN=N..` with [`ExactSum::encode`]'s sums
    /// (`lost` and `losses` optional when reading: a beam without losses).
    pub fn encode(&self) -> String {
        let losses: Vec<String> = self
            .losses_by_turn
            .iter()
            .enumerate()
            .filter(|&(_, &n)| n > 0)
            .map(|(turn, n)| format!("{turn}={n}"))
            .collect();
        format!(
            "particles:{} steps:{} evaluations:{} omega_a:{} omega_a_sq:{} amplitude_sq:{} closed_orbit_sq:{} lost:{} losses:{}",
            self.particles,
            self.steps,
            self.evaluations,
            self.omega_a.encode(),
            self.omega_a_sq.encode(),
            self.amplitude_sq.encode(),
            self.closed_orbit_sq.encode(),
            self.lost,
            losses.join(",")
        )
    }

    /// Read [`encode`](Self::encode)'s form. Errors on anything else.
    pub fn decode(text: &str) -> Result<Self, Error> {
        let bad = || Error::invalid("beam sums", text, "is not an encoded BeamSums");
        let fields: Vec<(&str, &str)> = text
            .split_whitespace()
            .map(|f| f.split_once(':').ok_or_else(bad))
            .collect::<Result<_, _>>()?;
        let get = |k: &str| {
            fields
                .iter()
                .find(|(name, _)| *name == k)
                .map(|(_, v)| *v)
                .ok_or_else(bad)
        };
        let int = |k: &str| get(k)?.parse::<u64>().map_err(|_| bad());
        let sum = |k: &str| ExactSum::decode(get(k)?);
        let lost = get("lost").map_or(Ok(0), |v| v.parse::<u64>().map_err(|_| bad()))?;
        let mut losses_by_turn: Vec<u64> = Vec::new();
        for pair in get("losses")
            .unwrap_or("")
            .split(',')
            .filter(|p| !p.is_empty())
        {
            let (turn, n) = pair.split_once('=').ok_or_else(bad)?;
            let turn = turn.parse::<usize>().map_err(|_| bad())?;
            let n = n.parse::<u64>().map_err(|_| bad())?;
            if turn >= 1 << 32 {
                return Err(bad());
            }
            if losses_by_turn.len() <= turn {
                losses_by_turn.resize(turn + 1, 0);
            }
            losses_by_turn[turn] += n;
        }
        if losses_by_turn.iter().sum::<u64>() != lost {
            return Err(bad());
        }
        Ok(BeamSums {
            lost,
            losses_by_turn,
            particles: int("particles")?,
            steps: int("steps")?,
            evaluations: int("evaluations")?,
            omega_a: sum("omega_a")?,
            omega_a_sq: sum("omega_a_sq")?,
            amplitude_sq: sum("amplitude_sq")?,
            closed_orbit_sq: sum("closed_orbit_sq")?,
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
    run_beam_particles(config, shard.range(config.particles), threads, progress)
}

/// Track the beam's particles `range` (indices into the whole beam) on `threads` threads. The
/// sums are exact, so splitting a shard's range into pieces and merging their sums gives the
/// whole range's sums bit for bit (what [`continue_beam_shard`](super::continue_beam_shard)
/// relies on).
pub fn run_beam_particles(
    config: &BeamConfig,
    range: std::ops::Range<u64>,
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
        if let Some(loss) = tracked.loss {
            s.lost = 1;
            s.losses_by_turn = vec![0; loss.turn + 1];
            s.losses_by_turn[loss.turn] = 1;
            return Ok(s);
        }
        s.omega_a.add(tracked.omega_a);
        s.omega_a_sq.add(tracked.omega_a * tracked.omega_a);
        s.amplitude_sq.add(amplitude_sq);
        s.closed_orbit_sq.add(rho * rho);
        Ok(s)
    };
    run_ensemble(range, threads, per_particle, progress)
}

/// The partial result of one shard: what `ep g2 --ring --beam N --shard I/N` writes.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamPartial {
    /// [`BeamConfig::fingerprint`] of the run.
    pub fingerprint: String,
    /// The shard.
    pub shard: Shard,
    /// Its sums.
    pub sums: BeamSums,
}

/// Merge partial results: they must share one configuration and together be shards `1..N` of
/// one `N`, each once. The merged sums are exactly those of the unsharded run.
pub fn merge_partials(parts: &[BeamPartial]) -> Result<BeamSums, Error> {
    let first = parts
        .first()
        .ok_or_else(|| Error::invalid("merge", "no parts", "give at least one partial result"))?;
    let count = first.shard.count;
    let mut seen: Vec<u64> = Vec::new();
    let mut total = BeamSums::default();
    for (k, part) in parts.iter().enumerate() {
        if part.fingerprint != first.fingerprint {
            return Err(Error::invalid(
                "merge",
                format!("part {} (shard {})", k + 1, part.shard),
                "was run with another configuration than part 1",
            ));
        }
        if part.shard.count != count {
            return Err(Error::invalid(
                "merge",
                part.shard,
                format!(
                    "the parts split the beam into different numbers of shards ({count} in part 1)"
                ),
            ));
        }
        if seen.contains(&part.shard.index) {
            return Err(Error::invalid("merge", part.shard, "is given twice"));
        }
        seen.push(part.shard.index);
        total.merge(part.sums.clone());
    }
    if seen.len() as u64 != count {
        let missing: Vec<String> = (1..=count)
            .filter(|i| !seen.contains(i))
            .map(|i| format!("{i}/{count}"))
            .collect();
        return Err(Error::invalid(
            "merge",
            format!("missing {}", missing.join(", ")),
            "every shard must be given",
        ));
    }
    Ok(total)
}

/// A beam's result, from its (merged) sums: the same numbers for a whole run and for merged
/// shards.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamResult {
    /// Particles tracked.
    pub particles: u64,
    /// Particles lost on the aperture.
    pub lost: u64,
    /// The fraction that survived, `1 - lost / particles`.
    pub survival: f64,
    /// The losses by turn (index = turn, one entry per turn tracked).
    pub losses_by_turn: Vec<u64>,
    /// The mean `f_a` over the surviving particles, Hz (NaN when none survived).
    pub f_a_hz: f64,
    /// `a e B0 / (2 pi m)`, Hz.
    pub f_a_theory_hz: f64,
    /// RMS spread of the particles' `f_a`, Hz.
    pub f_a_spread_hz: f64,
    /// `1 - f_a / f_a_theory`.
    pub measured_shift: f64,
    /// `C_p = n <A^2> / (4 R0^2)` from the surviving particles' sampled amplitudes.
    pub pitch_correction: f64,
    /// `C_e = 2 n (1 - n) beta^2 <rho_e^2> / R0^2` from the sampled closed orbits.
    pub electric_correction: f64,
    /// `B0`, tesla.
    pub field_tesla: f64,
    /// `R0`, metres.
    pub radius_m: f64,
    /// Particles times turns.
    pub particle_turns: u64,
    /// Integration steps, all particles.
    pub steps: u64,
    /// Right-hand-side evaluations, all particles.
    pub evaluations: u64,
}

/// The beam's result from its merged sums.
pub fn beam_result(config: &BeamConfig, sums: &BeamSums) -> Result<BeamResult, Error> {
    let units = RingUnits::new(&config.ring)?;
    let ring = &units.ring;
    let n = (sums.particles - sums.lost.min(sums.particles)) as f64;
    let tau = std::f64::consts::TAU;
    let mut losses_by_turn = sums.losses_by_turn.clone();
    losses_by_turn.resize(config.ring.turns.max(losses_by_turn.len()), 0);
    let mean = sums.omega_a.value() / n;
    let spread = (sums.omega_a_sq.value() / n - mean * mean).max(0.0).sqrt();
    let f_a_theory_hz = (config.ring.particle.anomaly * units.omega0).abs() / tau;
    let f_a_hz = (mean * units.omega0).abs() / tau;
    let radius = ring.radius();
    let beta = ring.magic_momentum() / ring.gamma_magic;
    let amplitude_rms = (sums.amplitude_sq.value() / n).sqrt();
    let rho_rms = (sums.closed_orbit_sq.value() / n).sqrt();
    Ok(BeamResult {
        particles: sums.particles,
        lost: sums.lost,
        survival: n / sums.particles as f64,
        losses_by_turn,
        f_a_hz,
        f_a_theory_hz,
        f_a_spread_hz: spread * units.omega0 / tau,
        measured_shift: 1.0 - f_a_hz / f_a_theory_hz,
        pitch_correction: pitch_correction(config.ring.field_index, amplitude_rms, radius),
        electric_correction: electric_correction(config.ring.field_index, beta, rho_rms, radius),
        field_tesla: units.field_tesla,
        radius_m: radius * units.length_m,
        particle_turns: sums.particles * config.ring.turns as u64,
        steps: sums.steps,
        evaluations: sums.evaluations,
    })
}
