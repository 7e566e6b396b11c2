//! `free-spinning-particle`: the seed's free spinning particle, a first-order system on the
//! Poincaré group declared with the macro ([`FreeSpinningParticle`]), integrated with its group
//! motion by [`FirstOrderFlow`].
//!
//! State (25): the group element `g = [[Λ, z], [0, 1]]` row by row ([`GROUP_NAMES`]). In the
//! gauge `v0 = 1, wj3 = 0` the flow is `dΛ/dτ = 0`, `dz/dτ = Λ e0`: a straight worldline with
//! `p = m Λ e0`, the spin `S = λ Λ(e1 ∧ e2)Λᵀ` and the total angular momentum `J = z ∧ p + S`
//! all conserved, as the seed finds. Nothing precesses, so the spin phase (the angle of the
//! rest-frame spin from the momentum, about the normal of their plane) must stay at `θ(0)`:
//! the picture shows exactly that, against the constant drawn in grey.
//!
//! Default: `m = 1`, `λ = 0.5`, moving with `γβ = (0.6, 0, 0.8)` (`γ = √2`) from
//! `z = (0, 0.5, −1, 0)`, the spin 60° from the momentum, for `t = 10`.

use super::frame::{
    body_frame, check_affine, group_element, group_plotted, half_square, mdot, spin_orthogonality,
    GROUP_NAMES,
};
use super::model::{About, Model, Norm, Relativistic};
use super::params::{sized, Params};
use super::phase::PhaseSetup;
use super::run::{assemble, integrate, recording};
use crate::errors::CliError;
use crate::system::{CliSystem, EquationFormat, RunDefaults, RunResult, RunSettings};
use ep_core::nalgebra::{SMatrix, SVector, Vector3, Vector4};
use ep_core::{FirstOrder, FirstOrderFlow, Method, VectorField};
use ep_systems::relativistic::observe::SpinObservables;
use ep_systems::relativistic::real::Real;
use ep_systems::relativistic::tensor::{from_matrix, from_vector, spin_vector};
use ep_systems::spinning::{split_group, FreeSpinningParticle};

/// The state size: a 5×5 group element.
pub const FREE_STATE: usize = 25;

const NAMES: [&str; 2] = ["m", "lambda"];
const DEFAULTS: [f64; 2] = [1.0, 0.5];
const INVARIANTS: [(&str, Norm); 13] = [
    ("mass_shell", Norm::Initial),
    ("spin_dot_p", Norm::Absolute),
    ("spin_norm", Norm::Initial),
    ("pauli_lubanski", Norm::Initial),
    ("p1", Norm::Initial),
    ("p2", Norm::Initial),
    ("p3", Norm::Initial),
    ("j01", Norm::Initial),
    ("j02", Norm::Initial),
    ("j03", Norm::Initial),
    ("j23", Norm::Initial),
    ("j31", Norm::Initial),
    ("j12", Norm::Initial),
];

/// The flow with the observables of the phase: the 4-velocity `Λ e0` and the spin axis `Λ e3`
/// (`S^{12} = +λ` in the rest frame, so the spin is along `+e3` for `λ > 0`).
struct FreeFlow<'a> {
    flow: FirstOrderFlow<'a, FreeSpinningParticle, 0, 10, 5, FREE_STATE>,
}

impl VectorField<FREE_STATE> for FreeFlow<'_> {
    fn derivative(&self, t: f64, x: &SVector<f64, FREE_STATE>) -> SVector<f64, FREE_STATE> {
        self.flow.derivative(t, x)
    }

    fn exact_jacobian(
        &self,
        t: f64,
        x: &SVector<f64, FREE_STATE>,
    ) -> Option<SMatrix<f64, FREE_STATE, FREE_STATE>> {
        self.flow.exact_jacobian(t, x)
    }
}

impl SpinObservables<FREE_STATE> for FreeFlow<'_> {
    fn lab_time_index(&self) -> usize {
        4
    }
    fn four_velocity<T: Real>(&self, x: &[T; FREE_STATE]) -> [T; 4] {
        std::array::from_fn(|r| x[5 * r])
    }
    fn spin_vector<T: Real>(&self, x: &[T; FREE_STATE]) -> [T; 4] {
        std::array::from_fn(|r| x[5 * r + 3])
    }
}

/// [`FreeSpinningParticle`] for the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeCli {
    params: Params,
}

impl Default for FreeCli {
    fn default() -> Self {
        FreeCli {
            params: Params::new(&NAMES, &DEFAULTS),
        }
    }
}

impl FreeCli {
    fn particle(&self) -> FreeSpinningParticle {
        FreeSpinningParticle {
            m: self.params.get("m"),
            lambda: self.params.get("lambda"),
        }
    }

    fn check(params: &Params) -> Result<(), CliError> {
        let name = "free-spinning-particle";
        super::params::require_positive(name, "m", params.get("m"), "the rest mass")?;
        super::params::require_positive(
            name,
            "lambda",
            params.get("lambda"),
            "at lambda = 0 the gauge v0 = 1, wj3 = 0 leaves the spin frame undetermined",
        )
    }
}

impl Model for FreeCli {
    const ABOUT: About = About {
        name: "free-spinning-particle",
        description: "the seed's free spinning particle on the Poincaré group (first order, derived by the macro)",
        algebra: "poincaré = so(3,1) ⋉ R^{3,1}, first order (l = −m v0 + λ wj3, gauge v0 = 1, wj3 = 0)",
        state_label: "g = [[Λ, z], [0, 1]]: drawn z1..z3, u = Λe0 (L00..L30), spin axis Λe3 (L03..L33)",
        energy_definition: "lab energy p⁰ = m Λ⁰₀",
        invariants: &INVARIANTS,
        // About 50 µs a step (measured, test profile): about ten seconds of work.
        max_steps: 200_000,
    };

    fn params(&self) -> &Params {
        &self.params
    }

    fn with_params(&self, params: Params) -> Result<Self, CliError> {
        Self::check(&params)?;
        Ok(FreeCli { params })
    }

    fn state_names(&self) -> Vec<&'static str> {
        GROUP_NAMES.to_vec()
    }

    fn plotted_state(&self) -> Vec<usize> {
        group_plotted(0)
    }

    fn default_state(&self) -> Vec<f64> {
        let velocity = Vector3::new(0.6, 0.0, 0.8);
        let (c, s) = (
            std::f64::consts::FRAC_PI_3.cos(),
            std::f64::consts::FRAC_PI_3.sin(),
        );
        let spin = velocity * c + Vector3::y() * s;
        let lambda = body_frame(&velocity, &spin, &Vector3::y());
        let g = group_element(&lambda, &Vector4::new(0.0, 0.5, -1.0, 0.0));
        // Row-major, the FirstOrderFlow layout.
        (0..FREE_STATE).map(|i| g[(i / 5, i % 5)]).collect()
    }

    fn run_defaults(&self) -> RunDefaults {
        RunDefaults {
            method: Method::Gauss4,
            dt: 0.1,
            t_end: 10.0,
        }
    }

    fn equations(&self, format: EquationFormat) -> String {
        let p = self.particle();
        match format {
            EquationFormat::Unicode => p.info().equations_unicode.to_string(),
            EquationFormat::Latex => p.equations_latex().to_string(),
        }
    }

    fn simulate(&self, x0: &[f64], st: &RunSettings) -> Result<RunResult, CliError> {
        let particle = self.particle();
        let flow = FreeFlow {
            flow: FirstOrderFlow::new(&particle)?,
        };
        let x0 = sized::<FREE_STATE>(x0)?;
        let g0 = SMatrix::<f64, 5, 5>::from_fn(|r, c| x0[5 * r + c]);
        check_affine(&g0)?;
        flow.flow
            .velocity(&x0)
            .map_err(|e| CliError::usage(e.to_string()))?;
        let d = self.run_defaults();
        let (record, notes) = recording(st, d.dt)?;
        let rec = integrate(&flow, x0, st, d.dt, record)?;
        let m = particle.m;
        let group =
            |x: &SVector<f64, FREE_STATE>| SMatrix::<f64, 5, 5>::from_fn(|r, c| x[5 * r + c]);
        let energy = |x: &SVector<f64, FREE_STATE>| m * x[0];
        let invariants = |x: &SVector<f64, FREE_STATE>| {
            let g = group(x);
            let (lambda, _) = split_group(&g);
            let p = particle.four_momentum(&lambda);
            let s = particle.spin(&lambda);
            let j = particle.total_angular_momentum(&g);
            // The seed's Pauli–Lubanski vector (1/2m) ε S p = the spin 4-vector of u = p/m.
            let w = spin_vector(&from_vector::<f64>(&(p / m)), &from_matrix::<f64>(&s));
            let w = Vector4::new(w[0], w[1], w[2], w[3]);
            vec![
                mdot(&p, &p),
                spin_orthogonality(&s, &p),
                half_square(&s),
                mdot(&w, &w),
                p[1],
                p[2],
                p[3],
                j[(0, 1)],
                j[(0, 2)],
                j[(0, 3)],
                j[(2, 3)],
                j[(3, 1)],
                j[(1, 2)],
            ]
        };
        let setup = PhaseSetup {
            closed_form: None,
            b: Vector3::zeros(),
            torque_free: true,
            cyclotron: None,
        };
        Ok(assemble(
            &flow,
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

/// The free spinning particle with its default parameters, as a system of the `ep` program.
pub fn free_spinning_particle() -> Box<dyn CliSystem> {
    Box::new(Relativistic(FreeCli::default()))
}
