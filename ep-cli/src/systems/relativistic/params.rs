//! What the relativistic systems' parameters share: the parameter table [`Params`] (the
//! models' field names and values), the uniform field's component names, the default run of a
//! charged particle, and the checks of values and states' sizes.

use crate::errors::{unknown_name, CliError};
use crate::interface::RunDefaults;
use crate::numbers::short;
use ep_core::nalgebra::{SVector, Vector3};
use ep_core::Method;
use ep_systems::relativistic::fields::UniformField;

/// The names of the uniform field's components, appended to the charged systems' parameters.
pub const FIELD_NAMES: [&str; 6] = ["e1", "e2", "e3", "b1", "b2", "b3"];

/// `γβ` of the default initial state (`γ = 2`).
pub const DEFAULT_PROPER_SPEED: f64 = 1.732_050_807_568_877_2;

/// Cyclotron turns of the default run.
pub const DEFAULT_TURNS: f64 = 3.0;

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

/// A usage error unless `value > 0` (the caller adds the system's name).
pub fn require_positive(name: &str, value: f64, why: &str) -> Result<(), CliError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(CliError::usage(format!(
            "{name} = {} must be > 0 ({why})",
            short(value)
        )))
    }
}

/// The free and reduced particles' condition on `m` and `lambda`.
pub fn require_mass_and_spin(params: &Params) -> Result<(), CliError> {
    require_positive("m", params.get("m"), "the rest mass")?;
    require_positive(
        "lambda",
        params.get("lambda"),
        "at lambda = 0 the gauge v0 = 1, wj3 = 0 leaves the spin frame undetermined",
    )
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
