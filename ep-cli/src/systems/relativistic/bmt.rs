//! `bmt`: the Thomas–BMT equation with the Lorentz force ([`Bmt`]) in a uniform field, the
//! reference the seed's particle must reproduce.
//!
//! State (12): the event `z`, the unit 4-velocity `u`, the spin 4-vector `W` (`W·u = 0`,
//! `W = (0, s)` in the rest frame). Default: a positive charge with `g = 2.4` (`a = 0.2`, so the
//! spin visibly gains on the momentum) at `γ = 2` ⟂ `B = (0, 0, 1)`, spin along the motion,
//! for three cyclotron turns.

use super::frame::{mdot, spatial, transverse};
use super::model::{About, Model, Norm, Relativistic};
use super::params::{charged_defaults, sized, Params, DEFAULT_PROPER_SPEED, FIELD_NAMES};
use super::phase::charged_phase;
use super::run::{assemble, integrate, recording};
use crate::errors::CliError;
use crate::system::{CliSystem, EquationFormat, RunDefaults, RunResult, RunSettings};
use ep_core::nalgebra::{SVector, Vector4};
use ep_systems::relativistic::bmt::{Bmt, BMT_STATE};
use ep_systems::relativistic::fields::UniformField;

const NAMES: [&str; 9] = ["mass", "charge", "g", "e1", "e2", "e3", "b1", "b2", "b3"];
const DEFAULTS: [f64; 9] = [1.0, 1.0, 2.4, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
const STATE: [&str; BMT_STATE] = [
    "z0", "z1", "z2", "z3", "u0", "u1", "u2", "u3", "W0", "W1", "W2", "W3",
];
const INVARIANTS: [(&str, Norm); 3] = [
    ("u_norm", Norm::Initial),
    ("spin_dot_u", Norm::Absolute),
    ("spin_norm", Norm::Initial),
];

const UNICODE: &str = "\
dz^μ/dτ = u^μ
du^μ/dτ = (e/m) F^μ_ν u^ν
dW^μ/dτ = (g e/2m) F^μ_ν W^ν + (e/2m)(g − 2) u^μ (u_ρ F^ρ_ν W^ν)
F^0_i = F^i_0 = E_i, F^i_j = ε_ijk B_k (uniform); integrated in lab time t = z⁰ (d/dt = (1/u⁰) d/dτ)";

/// [`Bmt`] in a uniform field for the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct BmtCli {
    params: Params,
}

impl Default for BmtCli {
    fn default() -> Self {
        debug_assert_eq!(&NAMES[3..], &FIELD_NAMES);
        BmtCli {
            params: Params::new(&NAMES, &DEFAULTS),
        }
    }
}

impl BmtCli {
    fn model(&self) -> Result<Bmt<UniformField>, CliError> {
        let p = &self.params;
        Ok(Bmt::new(
            p.get("mass"),
            p.get("charge"),
            p.get("g"),
            p.field(),
        )?)
    }

    /// `u·u = −1`, `u⁰ > 0` and `W·u = 0`, each to `1e-9`.
    fn check_state(&self, x: &SVector<f64, BMT_STATE>) -> Result<(), CliError> {
        let u = Vector4::new(x[4], x[5], x[6], x[7]);
        let w = Vector4::new(x[8], x[9], x[10], x[11]);
        if !(u[0] > 0.0 && (mdot(&u, &u) + 1.0).abs() <= 1e-9 * u[0] * u[0]) {
            return Err(CliError::usage(format!(
                "u = (u0..u3) must be a future unit 4-velocity, u·u = −1 (got {:.6e})",
                mdot(&u, &u)
            )));
        }
        if mdot(&w, &u).abs() > 1e-9 * u[0] * w.norm().max(1.0) {
            return Err(CliError::usage(format!(
                "the spin 4-vector must be orthogonal to u, W·u = 0 (got {:.6e})",
                mdot(&w, &u)
            )));
        }
        Ok(())
    }
}

impl Model for BmtCli {
    const ABOUT: About = About {
        name: "bmt",
        description: "Thomas-BMT spin equation with the Lorentz force in a uniform field (hand-written reference)",
        algebra: "hand-written BMT (no Lie algebra: z, u, W in Minkowski space)",
        state_label: "z = event, u = 4-velocity, W = spin 4-vector; z0 = t not drawn",
        energy_definition: "lab energy m u⁰ − e E·x",
        invariants: &INVARIANTS,
        // About 16 µs a step (measured, test profile): about ten seconds of work.
        max_steps: 500_000,
    };

    fn params(&self) -> &Params {
        &self.params
    }

    fn with_params(&self, params: Params) -> Result<Self, CliError> {
        let candidate = BmtCli { params };
        candidate.model().map_err(|e| e.context(Self::ABOUT.name))?;
        Ok(candidate)
    }

    fn state_names(&self) -> Vec<&'static str> {
        STATE.to_vec()
    }

    fn plotted_state(&self) -> Vec<usize> {
        (1..BMT_STATE).collect()
    }

    fn default_state(&self) -> Vec<f64> {
        let field = self.params.field();
        let d = transverse(&field.b);
        let state = self.model().and_then(|m| {
            Ok(m.initial_state(&Vector4::zeros(), &(d * DEFAULT_PROPER_SPEED), &d)?)
        });
        match state {
            Ok(x) => x.iter().copied().collect(),
            Err(_) => vec![f64::NAN; BMT_STATE],
        }
    }

    fn run_defaults(&self) -> RunDefaults {
        let p = &self.params;
        charged_defaults(p.get("mass"), p.get("charge"), &p.field())
    }

    fn equations(&self, format: EquationFormat) -> String {
        match (format, self.model()) {
            (EquationFormat::Latex, Ok(m)) => m.equations_latex().to_string(),
            _ => UNICODE.to_string(),
        }
    }

    fn simulate(&self, x0: &[f64], st: &RunSettings) -> Result<RunResult, CliError> {
        let model = self.model()?;
        let x0 = sized::<BMT_STATE>(x0)?;
        self.check_state(&x0)?;
        let d = self.run_defaults();
        let (record, notes) = recording(st, d.dt)?;
        let rec = integrate(&model, x0, st, d.dt, record)?;
        let p = &self.params;
        let (mass, charge, field) = (p.get("mass"), p.get("charge"), p.field());
        let setup = charged_phase(
            mass,
            charge,
            p.get("g"),
            &field,
            &[x0[4], x0[5], x0[6], x0[7]],
        );
        let energy = |x: &SVector<f64, BMT_STATE>| {
            let z = Vector4::new(x[0], x[1], x[2], x[3]);
            mass * x[4] - charge * field.e.dot(&spatial(&z))
        };
        let invariants = |x: &SVector<f64, BMT_STATE>| {
            let u = Vector4::new(x[4], x[5], x[6], x[7]);
            let w = Vector4::new(x[8], x[9], x[10], x[11]);
            let w_size = mdot(&w, &w).abs().sqrt().max(f64::MIN_POSITIVE);
            vec![mdot(&u, &u), mdot(&w, &u) / w_size, mdot(&w, &w)]
        };
        Ok(assemble(
            &model,
            rec,
            st,
            record,
            self.state_names(),
            energy,
            &INVARIANTS,
            invariants,
            Some(setup),
            notes,
        ))
    }
}

/// The Thomas–BMT reference with its default parameters, as a system of the `ep` program.
pub fn bmt() -> Box<dyn CliSystem> {
    Box::new(Relativistic(BmtCli::default()))
}
