//! The relativistic systems in the `ep` program: the free spinning particle and the fully
//! reduced charged particle (both first order on the Poincaré group, derived by the macro), the
//! seed's charged particle in spacetime variables (hand-derived, with the sign correction), and
//! the Thomas–BMT reference. None of them is a `LiePoisson` system: each is a [`Model`] ([`free`],
//! [`reduced`], [`charged`], [`bmt`]) that [`Relativistic`] makes a
//! [`CliSystem`](crate::cli::system::CliSystem); this module holds what they share ([`model`]:
//! the description and the one `CliSystem` implementation, [`frame`]: Lorentz checks and frames,
//! [`run`]: the lab-time integration and the result, [`phase`]: the spin-precession phase).
//!
//! # Time
//!
//! Every run is integrated in **lab time** `t = z⁰ − z⁰(0)` (natural units, `c = 1`), through
//! [`LabTimeField`](crate::relativistic::observe::LabTimeField): the models' own parameters
//! differ (proper time for BMT and the free particle, the gauges `u·ż = −1` and `v0 = 1` for the
//! others), and lab time is what makes them comparable and what the textbook rates are quoted
//! in: the cyclotron frequency `ω_c = e|B|/(γ m)` and the BMT precession of the spin relative to
//! the momentum, `Ω_a = −a e|B|/m` with `a = g/2 − 1` (Jackson, *Classical Electrodynamics*,
//! 3rd ed., section 11.11, for motion ⟂ B). The state still carries `z⁰` (it equals
//! `z⁰(0) + t`), so `--state` takes the model's full state, and the CSV's `t` is `z0 − z0(0)`.
//!
//! # Energy and invariants
//!
//! `energy` (and so `max_energy_deviation`) is the lab energy `p⁰ − e E·x` (kinetic plus
//! electrostatic, in the static gauge `φ = −E·x` of the uniform field), conserved by every model
//! in a static uniform field; for the free particle it is `p⁰`. It is not a Hamiltonian: these
//! first-order systems have none beyond the mass-shell constraint, which is an invariant here.
//! Invariants are each model's physical conserved quantities. Those whose exact value is a
//! nonzero number (the mass shell `p·p`, `|S|²`, ...) are judged relative to their initial
//! value; constraints that vanish identically (`S·p`, `W·u`) are stored already normalized (e.g.
//! `|S^{μν} p_ν| / (|S| |p|)`) and judged absolutely, so that a round-off initial value does not
//! blow up the relative deviation.
//!
//! # Spin-precession phase
//!
//! With `--plot` the figure adds the angle `θ` of the rest-frame spin from the momentum
//! direction, measured about an axis `n` (`observe::relative_angle`): `n = B/|B|` in a
//! magnetic field, else the normal of the plane of momentum and spin at `t = 0`. When the
//! textbook rate applies (no electric field, momentum ⟂ B at `t = 0`) the line
//! `θ(0) + Ω_a t` is drawn beside it as circles; for the free particle `θ` is constant (no
//! torque) and the constant is drawn. The fitted rates (and the closed forms, where they apply)
//! are also reported on stderr after every run (`--quiet` silences them).

pub mod bmt;
pub mod charged;
pub mod frame;
pub mod free;
pub mod model;
pub mod phase;
pub mod reduced;
pub mod run;

use super::errors::{unknown_name, CliError};
use super::output::short;
use super::system::RunDefaults;
use crate::relativistic::fields::UniformField;
use ep_core::nalgebra::{SVector, Vector3};
use ep_core::Method;

pub use bmt::BmtCli;
pub use charged::ChargedCli;
pub use frame::{
    body_frame, check_affine, check_lorentz, group_element, group_plotted, half_square, mdot,
    spatial, spin_orthogonality, GROUP_NAMES,
};
pub use free::FreeCli;
pub use model::{About, Model, Relativistic};
pub use phase::{charged_phase, PhaseSetup};
pub use reduced::ReducedCli;
pub use run::{assemble, integrate, recording, series, Recorded};

/// The four relativistic systems with their default parameters.
pub fn all() -> Vec<Box<dyn super::system::CliSystem>> {
    vec![
        Box::new(Relativistic(FreeCli::default())),
        Box::new(Relativistic(ReducedCli::default())),
        Box::new(Relativistic(ChargedCli::default())),
        Box::new(Relativistic(BmtCli::default())),
    ]
}

/// The names of the uniform field's components, appended to the charged systems' parameters.
pub const FIELD_NAMES: [&str; 6] = ["e1", "e2", "e3", "b1", "b2", "b3"];

/// `γβ` of the default initial state (`γ = 2`).
pub const DEFAULT_PROPER_SPEED: f64 = 1.732_050_807_568_877_2;

/// Cyclotron turns of the default run.
pub const DEFAULT_TURNS: f64 = 3.0;

/// How a conserved quantity's deviation is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Norm {
    /// Relative to `|q(0)|` (absolute when `q(0) = 0`).
    Initial,
    /// Absolutely: the quantity is a normalized constraint that vanishes identically.
    Absolute,
}

/// A parameter table: names (the models' field names) and current values.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    names: &'static [&'static str],
    values: Vec<f64>,
}

impl Params {
    /// The table with `values` in `names`' order.
    pub fn new(names: &'static [&'static str], values: &[f64]) -> Self {
        Params {
            names,
            values: values.to_vec(),
        }
    }

    /// The value of `name` (NaN for a name the table does not have, which the systems never ask).
    pub fn get(&self, name: &str) -> f64 {
        self.names
            .iter()
            .position(|n| *n == name)
            .map_or(f64::NAN, |k| self.values[k])
    }

    /// `(name, value)` pairs.
    pub fn pairs(&self) -> Vec<(&'static str, f64)> {
        self.names
            .iter()
            .copied()
            .zip(self.values.clone())
            .collect()
    }

    /// A copy with `name` set, or a usage error with the closest names.
    pub fn with(&self, system: &str, name: &str, value: f64) -> Result<Params, CliError> {
        let k = self
            .names
            .iter()
            .position(|n| *n == name)
            .ok_or_else(|| unknown_name("parameter", name, self.names).context(system))?;
        let mut out = self.clone();
        out.values[k] = value;
        Ok(out)
    }

    /// The uniform field from `e1..e3`, `b1..b3`.
    pub fn field(&self) -> UniformField {
        UniformField::new(
            Vector3::new(self.get("e1"), self.get("e2"), self.get("e3")),
            Vector3::new(self.get("b1"), self.get("b2"), self.get("b3")),
        )
    }
}

/// A usage error unless `value > 0`.
pub fn require_positive(system: &str, name: &str, value: f64, why: &str) -> Result<(), CliError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(CliError::usage(format!(
            "{system}: {name} = {} must be > 0 ({why})",
            short(value)
        )))
    }
}

/// A unit vector orthogonal to `b` (the default direction of motion, so that it is ⟂ B):
/// `x` made orthogonal to `b`, or `y` when `b` is along `x`; `x` when `b = 0`.
pub fn transverse(b: &Vector3<f64>) -> Vector3<f64> {
    let Some(n) = b.try_normalize(1e-300) else {
        return Vector3::x();
    };
    let trial = if n[0].abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (trial - n * n.dot(&trial)).normalize()
}

/// The default run of a charged particle: Gauss6, `dt = 0.05 / ω₀`, three cyclotron turns of
/// the default `γ = 2` state, with `ω₀ = |e| |B| / m` (`dt = 0.05`, `t_end = 12π` at the
/// defaults); `dt = 0.05`, `t_end = 40` without a magnetic field.
pub fn charged_defaults(mass: f64, charge: f64, field: &UniformField) -> RunDefaults {
    let omega0 = charge.abs() * field.b.norm() / mass;
    let gamma = (1.0 + DEFAULT_PROPER_SPEED * DEFAULT_PROPER_SPEED).sqrt();
    if omega0.is_finite() && omega0 > 0.0 {
        RunDefaults {
            method: Method::Gauss6,
            dt: 0.05 / omega0,
            t_end: DEFAULT_TURNS * std::f64::consts::TAU * gamma / omega0,
        }
    } else {
        RunDefaults {
            method: Method::Gauss6,
            dt: 0.05,
            t_end: 40.0,
        }
    }
}

/// The state as a fixed-size vector, or a usage error naming the expected size. (Errors of
/// `simulate` get the system's name from the caller.)
pub fn sized<const N: usize>(x: &[f64]) -> Result<SVector<f64, N>, CliError> {
    if x.len() != N {
        return Err(CliError::usage(format!(
            "the state has {} components, expected {N}",
            x.len()
        )));
    }
    Ok(SVector::<f64, N>::from_column_slice(x))
}
