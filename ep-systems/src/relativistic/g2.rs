//! The g-2 measurement: a particle in a uniform magnetic field, spin initially along the
//! momentum, and the precession of the rest-frame spin relative to the momentum measured by a
//! least-squares fit over the run. Theory: `omega_a = a e B / m` for any `gamma` (pure `B`,
//! motion orthogonal to it).
//!
//! Units. The integrator works in natural units: `c = 1`, the particle's mass `m = 1`, the
//! charge `e = sign(Q)`, `|B| = 1`, so time is measured in units of `1/omega_0` with
//! `omega_0 = |Q| e B / m = |Q| B c^2 / (m c^2 [eV])` (rad/s; `e` cancels). Lab angular rates
//! are multiplied by `omega_0` to give rad/s and divided by `2 pi` for Hz. The seed model needs
//! the spin in these units, `lambda = hbar omega_0 / (2 m c^2)` (about `4e-15` for the muon in
//! 1.45 T); the precession it measures does not depend on it.
//!
//! [`run`] is what `ep g2` calls; `model = reduced` is not available from this module yet and
//! is an error.

use crate::relativistic::spinning::{ReducedChargedParticle, ReducedFlow, field_tensor};
use ep_core::nalgebra::Matrix4;
use std::fmt;
use std::str::FromStr;

use ep_core::Error;
use ep_core::nalgebra::{Vector3, Vector4};

use super::bmt::Bmt;
use super::charged::ChargedSpinningParticle;
use super::constants::{
    ELECTRON_ANOMALY, ELECTRON_MASS_MEV, ELEMENTARY_CHARGE, HBAR, MUON_ANOMALY, MUON_MASS_MEV,
    SPEED_OF_LIGHT,
};
use super::fields::UniformField;
use super::observe::{PrecessionMeasurement, RunPlan, measure_precession};

/// The particle: rest energy, charge in units of `e`, magnetic anomaly `a = (g - 2)/2`.
#[derive(Debug, Clone, PartialEq)]
pub struct Particle {
    /// A label for reports.
    pub name: String,
    /// Rest energy `m c^2` in MeV.
    pub mass_mev: f64,
    /// Charge in units of the elementary charge (signed).
    pub charge_e: f64,
    /// Magnetic anomaly `a = (g - 2) / 2`.
    pub anomaly: f64,
}

impl Particle {
    /// The positive muon of the Fermilab and BNL experiments.
    pub fn muon() -> Self {
        Particle {
            name: "muon".into(),
            mass_mev: MUON_MASS_MEV,
            charge_e: 1.0,
            anomaly: MUON_ANOMALY,
        }
    }

    /// The electron (charge `-e`).
    pub fn electron() -> Self {
        Particle {
            name: "electron".into(),
            mass_mev: ELECTRON_MASS_MEV,
            charge_e: -1.0,
            anomaly: ELECTRON_ANOMALY,
        }
    }

    /// `muon` (or `mu`) or `electron` (or `e`).
    pub fn by_name(name: &str) -> Result<Self, Error> {
        match name.trim().to_ascii_lowercase().as_str() {
            "muon" | "mu" => Ok(Particle::muon()),
            "electron" | "e" => Ok(Particle::electron()),
            other => Err(Error::invalid(
                "particle",
                other,
                "must be `muon` or `electron` (override the constants with mass, charge, anomaly)",
            )),
        }
    }

    /// `g = 2 (1 + a)`.
    pub fn g(&self) -> f64 {
        2.0 * (1.0 + self.anomaly)
    }

    /// The magic `gamma = sqrt(1 + 1/a)`, where an electric field does not move the spin relative
    /// to the momentum; errors unless `a > 0`.
    pub fn magic_gamma(&self) -> Result<f64, Error> {
        if !(self.anomaly > 0.0 && self.anomaly.is_finite()) {
            return Err(Error::invalid(
                "anomaly",
                self.anomaly,
                "the magic gamma sqrt(1 + 1/a) needs a > 0",
            ));
        }
        Ok((1.0 + 1.0 / self.anomaly).sqrt())
    }

    pub(crate) fn validate(&self) -> Result<(), Error> {
        if !(self.mass_mev.is_finite() && self.mass_mev > 0.0) {
            return Err(Error::invalid(
                "mass_mev",
                self.mass_mev,
                "must be finite and > 0",
            ));
        }
        if !(self.charge_e.is_finite() && self.charge_e != 0.0) {
            return Err(Error::invalid(
                "charge",
                self.charge_e,
                "must be finite and nonzero",
            ));
        }
        if !self.anomaly.is_finite() {
            return Err(Error::invalid("anomaly", self.anomaly, "must be finite"));
        }
        Ok(())
    }
}

/// The beam energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Energy {
    /// A given Lorentz factor (`> 1`).
    Gamma(f64),
    /// The magic `gamma = sqrt(1 + 1/a)`.
    Magic,
}

/// Which equations move the spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum G2Model {
    /// [`Bmt`]: Thomas–BMT with the Lorentz force.
    Bmt,
    /// [`ChargedSpinningParticle`] with the corrected seed equations.
    Seed,
    /// The fully reduced particle in a homogeneous field:
    /// [`ReducedChargedParticle`], a
    /// first-order system on poincare.
    Reduced,
}

impl G2Model {
    /// `"bmt"`, `"seed"`, `"reduced"`.
    pub const fn name(self) -> &'static str {
        match self {
            G2Model::Bmt => "bmt",
            G2Model::Seed => "seed",
            G2Model::Reduced => "reduced",
        }
    }
}

impl fmt::Display for G2Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for G2Model {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim().to_ascii_lowercase().as_str() {
            "bmt" => Ok(G2Model::Bmt),
            "seed" => Ok(G2Model::Seed),
            "reduced" => Ok(G2Model::Reduced),
            other => Err(Error::invalid(
                "model",
                other,
                "must be bmt, seed or reduced",
            )),
        }
    }
}

/// A g-2 run.
#[derive(Debug, Clone, PartialEq)]
pub struct G2Config {
    /// The particle.
    pub particle: Particle,
    /// The magnetic field in tesla along `+z` (nonzero; a negative value is the field
    /// reversed, along `-z`: the same |f_a|, the precession in the other sense).
    pub field_tesla: f64,
    /// The beam energy.
    pub energy: Energy,
    /// The model.
    pub model: G2Model,
    /// Length of the run in cyclotron turns (default 10).
    pub periods: f64,
    /// Integration steps per turn of the fastest rate, [`fastest_rate`] (default 32, at least 8).
    pub steps_per_turn: usize,
}

/// Runs longer than this many steps are refused (ask for fewer periods).
pub const MAX_STEPS: f64 = 5.0e6;

impl G2Config {
    /// BMT, 10 cyclotron turns, 32 steps per turn of the fastest rate.
    pub fn new(particle: Particle, field_tesla: f64, energy: Energy) -> Self {
        G2Config {
            particle,
            field_tesla,
            energy,
            model: G2Model::Bmt,
            periods: 10.0,
            steps_per_turn: 32,
        }
    }

    /// The same run with another model.
    pub fn model(mut self, model: G2Model) -> Self {
        self.model = model;
        self
    }

    /// The same run over `periods` cyclotron turns.
    pub fn periods(mut self, periods: f64) -> Self {
        self.periods = periods;
        self
    }
}

/// What a g-2 run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct G2Result {
    /// The particle's label.
    pub particle: String,
    /// The model that ran.
    pub model: G2Model,
    /// The Lorentz factor used.
    pub gamma: f64,
    /// The field in tesla.
    pub field_tesla: f64,
    /// Measured anomalous precession frequency `|omega_a| / (2 pi)`, Hz.
    pub f_a_hz: f64,
    /// `|a e B| / (2 pi m)`, Hz.
    pub f_a_theory_hz: f64,
    /// Measured `d theta / dt` about `+B`, rad/s (signed: negative for a positive charge with
    /// `a > 0`, whose spin turns clockwise seen from `+B` like its momentum, but faster).
    pub omega_a_rad_s: f64,
    /// BMT's `-(Q e / m) a B`, rad/s (signed as [`omega_a_rad_s`](Self::omega_a_rad_s)).
    pub omega_a_theory_rad_s: f64,
    /// Measured cyclotron frequency of the momentum direction, Hz.
    pub f_cyclotron_hz: f64,
    /// `|Q| e B / (2 pi gamma m)`, Hz.
    pub f_cyclotron_theory_hz: f64,
    /// `(f_a_hz - f_a_theory_hz) / f_a_theory_hz`; `None` when `a = 0` (no precession expected).
    pub relative_error: Option<f64>,
    /// Cyclotron turns simulated.
    pub periods: f64,
    /// Integration steps.
    pub steps: usize,
    /// The spin `lambda` in natural units (seed model; 0 for BMT).
    pub spin_natural: f64,
}

impl G2Result {
    /// The result as a JSON object (keys `f_a_hz`, `f_a_theory_hz`, `gamma`, `model` are pinned).
    pub fn to_json(&self) -> String {
        format!(
            concat!(
                "{{\"particle\": \"{}\", \"model\": \"{}\", \"gamma\": {:e}, \"field_tesla\": {:e}, ",
                "\"f_a_hz\": {:e}, \"f_a_theory_hz\": {:e}, \"relative_error\": {}, ",
                "\"omega_a_rad_s\": {:e}, \"omega_a_theory_rad_s\": {:e}, ",
                "\"f_cyclotron_hz\": {:e}, \"f_cyclotron_theory_hz\": {:e}, ",
                "\"periods\": {:e}, \"steps\": {}}}"
            ),
            self.particle.replace('"', "'"),
            self.model,
            self.gamma,
            self.field_tesla,
            self.f_a_hz,
            self.f_a_theory_hz,
            self.relative_error
                .map_or_else(|| "null".to_string(), |r| format!("{r:e}")),
            self.omega_a_rad_s,
            self.omega_a_theory_rad_s,
            self.f_cyclotron_hz,
            self.f_cyclotron_theory_hz,
            self.periods,
            self.steps
        )
    }
}

/// The largest rate, per unit proper time and in units of `e B / m`, that the integration step
/// must resolve: the momentum turns at 1, the spin at `1 + a gamma`, the spin relative to the
/// momentum at `a gamma`; and the linearization of the seed model in lab components has modes
/// of rate `gamma sqrt(g/2)` (the rest-frame electric field `gamma beta B` coupling the spin
/// to the boost components of `S`; see the [`relativistic`](super) docs), which the step must
/// also resolve for Newton to converge and for the error to be small. BMT has no such mode but
/// uses the same steps, so both models are measured alike.
pub fn fastest_rate(a: f64, gamma: f64) -> f64 {
    let g = 2.0 * (1.0 + a);
    1.0f64
        .max((1.0 + a * gamma).abs())
        .max((a * gamma).abs())
        .max(gamma * (g.abs() / 2.0).sqrt())
}

/// The measurement plan for a particle with anomaly `a` and Lorentz factor `gamma` in a
/// uniform `B` along `+z` whose nonrelativistic cyclotron frequency is `omega0 = |e| B / m`
/// (in the model's units of inverse lab time): `periods` cyclotron turns, `steps_per_turn`
/// steps per turn of the [`fastest_rate`], samples every `steps_per_turn / 16` steps. Errors
/// when a setting is out of range or the run would exceed [`MAX_STEPS`].
pub fn uniform_b_plan(
    a: f64,
    gamma: f64,
    omega0: f64,
    periods: f64,
    steps_per_turn: usize,
) -> Result<RunPlan, Error> {
    if !(periods.is_finite() && periods > 0.0) {
        return Err(Error::invalid("periods", periods, "must be finite and > 0"));
    }
    if steps_per_turn < 8 {
        return Err(Error::invalid(
            "steps_per_turn",
            steps_per_turn,
            "must be >= 8",
        ));
    }
    if !(omega0.is_finite() && omega0 > 0.0 && gamma.is_finite() && gamma >= 1.0) {
        return Err(Error::invalid(
            "plan",
            format!("omega0 {omega0}, gamma {gamma}"),
            "omega0 must be finite and > 0, gamma finite and >= 1",
        ));
    }
    let fastest = fastest_rate(a, gamma);
    let per_turn = steps_per_turn as f64 * fastest;
    if per_turn > MAX_STEPS {
        // Even one turn is too long: the Lorentz factor (with the anomaly) sets the rate the
        // step must resolve, so that is the setting to change, not the number of turns.
        return Err(Error::invalid(
            "gamma",
            format!("{gamma:e}"),
            format!(
                "one cyclotron turn would take {per_turn:.3e} steps (limit {MAX_STEPS:e}) at anomaly {a}; use a smaller gamma"
            ),
        ));
    }
    let steps = periods * per_turn;
    if steps > MAX_STEPS {
        return Err(Error::invalid(
            "periods",
            periods,
            format!("the run would take {steps:.3e} steps (limit {MAX_STEPS:e}); ask for fewer"),
        ));
    }
    // One turn takes 2 pi gamma / omega0 of lab time.
    let turn = std::f64::consts::TAU * gamma / omega0;
    Ok(RunPlan::new(
        Vector3::z(),
        periods * turn,
        turn / (steps_per_turn as f64 * fastest),
        (steps_per_turn / 16).max(1),
    ))
}

/// Simulate and measure; see the [module docs](self) for units.
pub fn run(config: &G2Config) -> Result<G2Result, Error> {
    let p = &config.particle;
    p.validate()?;
    let b_signed = config.field_tesla;
    if !(b_signed.is_finite() && b_signed != 0.0) {
        return Err(Error::invalid(
            "field",
            b_signed,
            "must be finite and nonzero (tesla; negative: the field reversed, along -z)",
        ));
    }
    // The field is along +z or, for a negative value, -z: the dynamics in units of the
    // cyclotron frequency of |B| depend on its direction only.
    let (b, along) = (b_signed.abs(), b_signed.signum());
    let gamma = match config.energy {
        Energy::Gamma(g) => g,
        Energy::Magic => p.magic_gamma()?,
    };
    if !(gamma.is_finite() && gamma > 1.0) {
        return Err(Error::invalid(
            "gamma",
            gamma,
            "must be finite and > 1 (the momentum direction must be defined)",
        ));
    }
    // Natural units: omega_0 = |Q| e B / m in rad/s.
    let omega0 = p.charge_e.abs() * b * SPEED_OF_LIGHT * SPEED_OF_LIGHT / (p.mass_mev * 1e6);
    if !(omega0.is_finite() && omega0 > 0.0) {
        return Err(Error::invalid(
            "field",
            format!("{b:e}"),
            format!(
                "the cyclotron frequency |Q| e B / m = {omega0:e} rad/s is not a finite positive number in double precision (charge {:e}, mass {:e} MeV); use a smaller field",
                p.charge_e, p.mass_mev
            ),
        ));
    }
    let e_nat = p.charge_e.signum();
    let a = p.anomaly;
    let plan = uniform_b_plan(a, gamma, 1.0, config.periods, config.steps_per_turn)?;
    let field = UniformField::magnetic(Vector3::z() * along);
    let origin = Vector4::zeros();
    let velocity = Vector3::x() * (gamma * gamma - 1.0).sqrt();
    let spin = Vector3::x();
    let (m, spin_natural): (PrecessionMeasurement, f64) = match config.model {
        G2Model::Bmt => {
            let sys = Bmt::new(1.0, e_nat, p.g(), field)?;
            let x0 = sys.initial_state(&origin, &velocity, &spin)?;
            (measure_precession(&sys, x0, &plan)?, 0.0)
        }
        G2Model::Seed => {
            let lambda = HBAR * omega0 / (2.0 * p.mass_mev * 1e6 * ELEMENTARY_CHARGE);
            let sys = ChargedSpinningParticle::new(1.0, e_nat, p.g(), lambda, field)?;
            let x0 = sys.initial_state(&origin, &velocity, &spin)?;
            (measure_precession(&sys, x0, &plan)?, lambda)
        }
        G2Model::Reduced => {
            // The fully reduced particle (crate::relativistic::spinning): spin along the body e3, so the
            // frame is a boost along x after a rotation taking e3 to x (spin along x, like the
            // other models' initial state).
            let lambda = HBAR * omega0 / (2.0 * p.mass_mev * 1e6 * ELEMENTARY_CHARGE);
            let particle = ReducedChargedParticle {
                m: 1.0,
                lambda,
                e: e_nat,
                g_factor: p.g(),
            };
            let flow = ReducedFlow::new(&particle)?;
            let rapidity = gamma.acosh();
            let mut boost = Matrix4::identity();
            boost[(0, 0)] = rapidity.cosh();
            boost[(1, 1)] = rapidity.cosh();
            boost[(0, 1)] = rapidity.sinh();
            boost[(1, 0)] = rapidity.sinh();
            let mut turn = Matrix4::identity();
            turn[(1, 1)] = 0.0;
            turn[(3, 3)] = 0.0;
            turn[(1, 3)] = 1.0;
            turn[(3, 1)] = -1.0;
            let f = field_tensor([0.0; 3], [0.0, 0.0, along]);
            let x0 = flow.initial_state(&f, &(boost * turn), &origin)?;
            (measure_precession(&flow, x0, &plan)?, lambda)
        }
    };
    let tau = std::f64::consts::TAU;
    let omega_a = m.omega_a * omega0;
    let omega_a_theory = -e_nat * along * a * omega0;
    let f_a_hz = omega_a.abs() / tau;
    let f_a_theory_hz = omega_a_theory.abs() / tau;
    Ok(G2Result {
        particle: p.name.clone(),
        model: config.model,
        gamma,
        field_tesla: b_signed,
        f_a_hz,
        f_a_theory_hz,
        omega_a_rad_s: omega_a,
        omega_a_theory_rad_s: omega_a_theory,
        f_cyclotron_hz: m.omega_c.abs() * omega0 / tau,
        f_cyclotron_theory_hz: omega0 / (tau * gamma),
        relative_error: (f_a_theory_hz > 0.0).then(|| (f_a_hz - f_a_theory_hz) / f_a_theory_hz),
        periods: config.periods,
        steps: m.steps,
        spin_natural,
    })
}
