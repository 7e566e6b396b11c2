//! The ring g-2 measurement in SI units: what `ep g2 --ring` runs.
//!
//! A particle of the given momentum offset and betatron amplitudes is tracked for `turns` turns
//! with BMT or the seed's model; `f_a` is the windowed mean rate of the angle between the
//! horizontal projections of the momentum direction and the rest-frame spin
//! ([`super::window`]), and it is reported beside `a e B0 / (2 pi m)` and the analytic
//! corrections of [`super::estimates`] it should fall short of it by.

use ep_core::{Error, Method};

use super::seed_particle::SeedParticleRing;
use crate::relativistic::bmt::Bmt;
use crate::relativistic::charged::ChargedSpinningParticle;
use crate::relativistic::constants::{ELEMENTARY_CHARGE, HBAR, SPEED_OF_LIGHT};
use crate::relativistic::g2::{G2Model, Particle, fastest_rate};

use super::derived::SeedColumns;
use super::estimates::{electric_correction, pitch_correction};
use super::lattice::Ring;
use super::optics::{DEFAULT_QUAD_COVERAGE, DEFAULT_QUADS, Lattice};
use super::particle::BeamParticle;
use super::track::{Loss, SAMPLES_PER_TURN, TrackPlan, Tracked, track_lattice};

/// The pinned default vertical field, tesla.
pub const DEFAULT_FIELD_TESLA: f64 = 1.4513;
/// The pinned default field index.
pub const DEFAULT_FIELD_INDEX: f64 = 0.108;
/// Default number of turns: about seven g-2 periods of the muon, enough for the windowed mean
/// to be converged to `1e-10` (test `tests/tests/relativistic/ring_convergence.rs`).
pub const DEFAULT_TURNS: usize = 200;
/// Default integration steps per turn for BMT with a fixed-step method (an adaptive method
/// starts with this step).
pub const DEFAULT_BMT_STEPS_PER_TURN: usize = 64;

/// The default relative tolerance of the adaptive integrator (the absolute one is `rtol
/// gamma_m`, the scale of the state's components: positions near `R0 = beta_m gamma_m`, the
/// 4-velocity and the spin 4-vector near `gamma_m`). In the turning frame
/// ([`RotatingFrame`](super::RotatingFrame)) DOP853 at `1e-9` measures `f_a` to `1.5e-11` relative or better
/// against `rtol = 1e-13` (test `tests/tests/relativistic/ring_convergence.rs`), in 2 to 5 steps a turn.
pub const DEFAULT_RTOL: f64 = 1e-9;

/// The tolerance the seed model runs at, at most, on a lattice of discrete stations: restarted
/// at every edge, its fast spin-boost modes cost it accuracy, and at the default `1e-9` its
/// f_a on the Fermilab lattice is off by `1.1e-9` (against `2e-11` at this tolerance, test
/// `tests/tests/relativistic/ring_lattice.rs`).
pub const SEED_LATTICE_RTOL: f64 = 1e-11;

/// The default integrator: for both models Dop853 at [`DEFAULT_RTOL`] measures `omega_a` to
/// `1e-10` relative with a fraction of the evaluations of Gauss6 (which needs an exact Jacobian
/// per step; the seed model's fast modes made it 200 times slower there, measured with the
/// hand-derived model).
pub const DEFAULT_METHOD: Method = Method::Dop853;

/// A ring run. Lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct RingConfig {
    /// The particle (its magic momentum sets the ring).
    pub particle: Particle,
    /// The vertical field `B0` in tesla (ignored when `radius_m` is set).
    pub field_tesla: f64,
    /// The nominal radius; `None`: `R0 = p_magic / (e B0)`. When set, `B0 = p_magic / (e R0)`.
    pub radius_m: Option<f64>,
    /// The field index `n`.
    pub field_index: f64,
    /// The momentum offset `delta = dp / p` (on the particle's closed orbit).
    pub momentum_offset: f64,
    /// The vertical betatron amplitude `A`, metres.
    pub vertical_amplitude_m: f64,
    /// The radial betatron amplitude about the closed orbit, metres.
    pub radial_amplitude_m: f64,
    /// Turns tracked.
    pub turns: usize,
    /// The model (`bmt` or `seed`; `reduced` is refused).
    pub model: G2Model,
    /// Steps per turn; `None`: [`DEFAULT_BMT_STEPS_PER_TURN`] for BMT, and for the seed model
    /// 32 per turn of its fastest mode ([`fastest_rate`]).
    pub steps_per_turn: Option<usize>,
    /// Samples of the observables per turn ([`SAMPLES_PER_TURN`] by default).
    pub samples_per_turn: usize,
    /// The integrator.
    pub method: Method,
    /// Relative (and absolute) tolerance of an adaptive method.
    pub rtol: f64,
    /// The number of quadrupole stations `K` ([`Lattice`]).
    pub quads: usize,
    /// The fraction `F` of the circumference they cover.
    pub quad_coverage: f64,
    /// The aperture: a circle of this radius about the nominal orbit, metres; `None`: none.
    pub aperture_m: Option<f64>,
    /// The electric dipole moment `eta` (`d = eta e hbar / (4 m c)`).
    pub edm: f64,
}

impl RingConfig {
    /// The pinned defaults for `particle`: 1.4513 T, `n = 0.108`, on the magic orbit, no
    /// betatron motion, BMT, [`DEFAULT_TURNS`] turns.
    pub fn new(particle: Particle) -> Self {
        RingConfig {
            particle,
            field_tesla: DEFAULT_FIELD_TESLA,
            radius_m: None,
            field_index: DEFAULT_FIELD_INDEX,
            momentum_offset: 0.0,
            vertical_amplitude_m: 0.0,
            radial_amplitude_m: 0.0,
            turns: DEFAULT_TURNS,
            model: G2Model::Bmt,
            steps_per_turn: None,
            samples_per_turn: SAMPLES_PER_TURN,
            method: DEFAULT_METHOD,
            rtol: DEFAULT_RTOL,
            quads: DEFAULT_QUADS,
            quad_coverage: DEFAULT_QUAD_COVERAGE,
            aperture_m: None,
            edm: 0.0,
        }
    }
}

/// The ring and its units, resolved from a configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingUnits {
    /// The ring in natural units.
    pub ring: Ring,
    /// `B0`, tesla.
    pub field_tesla: f64,
    /// The natural unit of length `m c / (|e| B0)`, metres.
    pub length_m: f64,
    /// `omega_0 = |e| B0 / m`, rad/s.
    pub omega0: f64,
}

impl RingUnits {
    /// Resolve `config`'s ring. Errors on a bad particle, field, radius or field index.
    pub fn new(config: &RingConfig) -> Result<Self, Error> {
        let p = &config.particle;
        p.validate()?;
        let gamma = p.magic_gamma()?;
        let ring = Ring::new(config.field_index, gamma, p.charge_e.signum())?
            .with_lattice(Lattice::new(config.quads, config.quad_coverage)?)?;
        let rest_ev = p.mass_mev * 1e6;
        let q = p.charge_e.abs();
        let field_tesla = match config.radius_m {
            None => config.field_tesla,
            Some(r) if r.is_finite() && r > 0.0 => {
                ring.magic_momentum() * rest_ev / (q * SPEED_OF_LIGHT * r)
            }
            Some(r) => return Err(Error::invalid("radius", r, "must be finite and > 0 (m)")),
        };
        if !(field_tesla.is_finite() && field_tesla > 0.0) {
            return Err(Error::invalid(
                "field",
                field_tesla,
                "must be finite and > 0 (tesla)",
            ));
        }
        if let Some(r) = config.aperture_m
            && !(r.is_finite() && r > 0.0)
        {
            return Err(Error::invalid("aperture", r, "must be finite and > 0 (m)"));
        }
        if !config.edm.is_finite() {
            return Err(Error::invalid("edm", config.edm, "must be finite"));
        }
        Ok(RingUnits {
            ring,
            field_tesla,
            length_m: rest_ev / (q * SPEED_OF_LIGHT * field_tesla),
            omega0: q * field_tesla * SPEED_OF_LIGHT * SPEED_OF_LIGHT / rest_ev,
        })
    }

    /// The spin `lambda = hbar omega_0 / (2 m c^2)` of the seed model in natural units.
    pub fn spin_natural(&self, mass_mev: f64) -> f64 {
        HBAR * self.omega0 / (2.0 * mass_mev * 1e6 * ELEMENTARY_CHARGE)
    }
}

/// What a ring run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct RingResult {
    /// The particle's label.
    pub particle: String,
    /// The model that ran.
    pub model: G2Model,
    /// The magic Lorentz factor.
    pub gamma: f64,
    /// `B0`, tesla.
    pub field_tesla: f64,
    /// `R0`, metres.
    pub radius_m: f64,
    /// The field index `n`.
    pub field_index: f64,
    /// The quadrupole stations `K`.
    pub quads: usize,
    /// The fraction `F` of the circumference they cover.
    pub quad_coverage: f64,
    /// The aperture radius, metres.
    pub aperture_m: Option<f64>,
    /// The electric dipole moment `eta`.
    pub edm: f64,
    /// `delta = dp / p`.
    pub momentum_offset: f64,
    /// Vertical amplitude, metres.
    pub vertical_amplitude_m: f64,
    /// Radial amplitude, metres.
    pub radial_amplitude_m: f64,
    /// The exact closed-orbit offset `rho_e`, metres.
    pub closed_orbit_m: f64,
    /// Measured `f_a`, Hz.
    pub f_a_hz: f64,
    /// `a e B0 / (2 pi m)`, Hz.
    pub f_a_theory_hz: f64,
    /// `1 - f_a / f_a_theory`: the measured fractional shift.
    pub measured_shift: f64,
    /// The estimate `C_p = n A^2 / (4 R0^2)`.
    pub pitch_correction: f64,
    /// The estimate `C_e = 2 n (1 - n) beta^2 rho_e^2 / R0^2`.
    pub electric_correction: f64,
    /// Measured radial tune (betatron frequency over revolution frequency), when the particle
    /// oscillates radially.
    pub tune_radial: Option<f64>,
    /// Measured vertical tune, when it oscillates vertically.
    pub tune_vertical: Option<f64>,
    /// The linear tunes `(radial, vertical)` of the lattice's one-turn transfer matrix
    /// (`(sqrt(1 - n), sqrt(n))` for coverage 1).
    pub tunes_theory: (f64, f64),
    /// The measured spin tune: spin rotations relative to the momentum per turn.
    pub spin_tune: f64,
    /// `a gamma_m`, the spin tune on the ideal orbit.
    pub spin_tune_theory: f64,
    /// The measured tilt of the precession plane: the arcsine of the amplitude of the vertical
    /// polarization's oscillation.
    pub spin_tilt_rad: f64,
    /// `atan(eta beta / (2 a))`, the tilt on the magic orbit.
    pub spin_tilt_theory_rad: f64,
    /// Where the particle left the aperture (then the rates are NaN: nothing was measured).
    pub loss: Option<Loss>,
    /// Turns tracked.
    pub turns: usize,
    /// The tracker's output (natural units) with the integrator's counters.
    pub tracked: Tracked,
}

/// Track one particle of `config` through the ring and report `f_a` (the windowed mean rate of
/// the angle between the horizontal projections of the momentum direction and the rest-frame
/// spin) beside `a e B0 / (2 pi m)` and the analytic corrections it should fall short of it by.
pub fn run(config: &RingConfig) -> Result<RingResult, Error> {
    let units = RingUnits::new(config)?;
    let start = BeamParticle::with_amplitudes(
        config.momentum_offset,
        config.radial_amplitude_m / units.length_m,
        config.vertical_amplitude_m / units.length_m,
    );
    let tracked = track_particle(config, &units, &start)?;
    Ok(result(config, &units, &start, tracked))
}

/// Track `start` in the ring of `config` with its model. Errors for the reduced model (it needs
/// a homogeneous field) and whatever the tracking reports.
pub fn track_particle(
    config: &RingConfig,
    units: &RingUnits,
    start: &BeamParticle,
) -> Result<Tracked, Error> {
    let ring = &units.ring;
    let p = &config.particle;
    let aperture = config.aperture_m.map(|r| r / units.length_m);
    if let Some(r) = aperture {
        let (rho_e, _) = ring.closed_orbit_at_start(start.delta)?;
        let rho = rho_e + start.x;
        if rho * rho + start.y * start.y > r * r {
            return Ok(Tracked::lost_at_start());
        }
    }
    let launch = start.launch(ring)?;
    let spin = launch.proper_velocity;
    let gamma = ring.gamma_magic;
    let plan = |default: usize| TrackPlan {
        turns: config.turns,
        steps_per_turn: config.steps_per_turn.unwrap_or(default),
        samples_per_turn: config.samples_per_turn,
        turn_duration: std::f64::consts::TAU * gamma,
        method: config.method,
        rtol: config.rtol,
        atol: config.rtol * gamma,
        aperture,
    };
    let radius = ring.radius();
    let lattice = &ring.lattice;
    match config.model {
        G2Model::Bmt => {
            let model = |field| Bmt::new(1.0, ring.charge, p.g(), field)?.with_edm(config.edm);
            let (station, arc) = (model(ring.station_field())?, model(ring.arc_field())?);
            let x0 = station.initial_state(&launch.position, &launch.proper_velocity, &spin)?;
            track_lattice(
                [&station, &arc],
                lattice,
                x0,
                radius,
                launch.closed_orbit,
                &plan(DEFAULT_BMT_STEPS_PER_TURN),
            )
        }
        G2Model::Seed => {
            // The seed's model derived by the macro; the hand model gives the initial state
            // (the same `(z, p, S / lambda)` for both, test `tests/tests/relativistic/ring_seed_derived.rs`).
            let lambda = units.spin_natural(p.mass_mev);
            let station_field = ring.station_field();
            let hand =
                ChargedSpinningParticle::new(1.0, ring.charge, p.g(), lambda, station_field)?;
            let h0 = hand.initial_state(&launch.position, &launch.proper_velocity, &spin)?;
            let derived = |field: &_| {
                SeedParticleRing::in_field(1.0, ring.charge, p.g(), lambda, field)
                    .with_edm(config.edm)
            };
            let (station, arc) = (derived(&station_field), derived(&ring.arc_field()));
            let (station, arc) = (SeedColumns::new(&station)?, SeedColumns::new(&arc)?);
            let x0 = station.state_of_spacetime(&h0)?;
            let fastest = (32.0 * fastest_rate(p.anomaly, gamma) * gamma).ceil() as usize;
            // Restarted at every edge, the seed model's fast modes cost accuracy: at most
            // SEED_LATTICE_RTOL there.
            let rtol = if lattice.is_continuous() {
                config.rtol
            } else {
                config.rtol.min(SEED_LATTICE_RTOL)
            };
            track_lattice(
                [&station, &arc],
                lattice,
                x0,
                radius,
                launch.closed_orbit,
                &TrackPlan {
                    rtol,
                    atol: rtol * gamma,
                    ..plan(fastest)
                },
            )
        }
        G2Model::Reduced => Err(Error::invalid(
            "model",
            "reduced",
            "the fully reduced model needs a homogeneous field; the ring's quadrupole is not \
             (use bmt or seed)",
        )),
    }
}

fn result(
    config: &RingConfig,
    units: &RingUnits,
    start: &BeamParticle,
    tracked: Tracked,
) -> RingResult {
    let ring = &units.ring;
    let a = config.particle.anomaly;
    let gamma = ring.gamma_magic;
    let beta = ring.magic_momentum() / gamma;
    let radius = ring.radius();
    let rho_e = ring.closed_orbit(start.delta).unwrap_or(f64::NAN);
    let tau = std::f64::consts::TAU;
    let f_a_theory_hz = (a * units.omega0).abs() / tau;
    let f_a_hz = (tracked.omega_a * units.omega0).abs() / tau;
    let lost = tracked.loss.is_some();
    // A tune is reported for a plane whose betatron motion was asked for: the radius of a
    // particle started with only a vertical amplitude also moves (its kinetic energy changes
    // with height), but as a mixture of frequencies that is not the radial betatron motion.
    let tune =
        |f: Option<f64>, excited: bool| f.filter(|_| excited).map(|f| f / tracked.revolution);
    RingResult {
        particle: config.particle.name.clone(),
        model: config.model,
        gamma,
        field_tesla: units.field_tesla,
        radius_m: radius * units.length_m,
        field_index: config.field_index,
        quads: config.quads,
        quad_coverage: config.quad_coverage,
        aperture_m: config.aperture_m,
        edm: config.edm,
        momentum_offset: start.delta,
        vertical_amplitude_m: config.vertical_amplitude_m,
        radial_amplitude_m: config.radial_amplitude_m,
        closed_orbit_m: rho_e * units.length_m,
        f_a_hz,
        f_a_theory_hz,
        measured_shift: 1.0 - f_a_hz / f_a_theory_hz,
        pitch_correction: pitch_correction(config.field_index, start.y, radius),
        electric_correction: electric_correction(config.field_index, beta, rho_e, radius),
        tune_radial: tune(
            tracked.radial,
            !lost && (start.x != 0.0 || start.x_slope != 0.0),
        ),
        tune_vertical: tune(
            tracked.vertical,
            !lost && (start.y != 0.0 || start.y_slope != 0.0),
        ),
        tunes_theory: ring.linear_tunes(),
        spin_tune: tracked.spin_tune(),
        spin_tune_theory: a * gamma,
        spin_tilt_rad: tracked.vertical_spin_amplitude.clamp(-1.0, 1.0).asin(),
        spin_tilt_theory_rad: (config.edm * beta / (2.0 * a)).atan(),
        loss: tracked.loss,
        turns: config.turns,
        tracked,
    }
}
