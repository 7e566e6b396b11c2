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
use super::params::{require_mass_and_spin, Params};
use super::phase::PhaseSetup;
use super::run::{integrate, Norm, Observed};
use super::spec::Spec;
use crate::errors::CliError;
use crate::interface::{EquationFormat, RunDefaults, RunSettings};
use ep_core::nalgebra::{SMatrix, SVector, Vector3, Vector4};
use ep_core::{FirstOrder, FirstOrderFlow, Method, VectorField};
use ep_systems::relativistic::observe::SpinObservables;
use ep_systems::relativistic::real::Real;
use ep_systems::relativistic::spinning::{split_group, FreeSpinningParticle};
use ep_systems::relativistic::tensor::{from_matrix, from_vector, spin_vector};

/// The state size: a 5×5 group element.
pub const FREE_STATE: usize = 25;

/// The seed's free spinning particle.
pub static SPEC: Spec<FREE_STATE> = Spec {
    name: "free-spinning-particle",
    description: "the seed's free spinning particle on the Poincaré group (first order, derived by the macro)",
    algebra: "poincaré = so(3,1) ⋉ R^{3,1}, first order (l = −m v0 + λ wj3, gauge v0 = 1, wj3 = 0)",
    state_label: "g = [[Λ, z], [0, 1]]: drawn z1..z3, u = Λe0 (L00..L30), spin axis Λe3 (L03..L33)",
    energy_definition: "lab energy p⁰ = m Λ⁰₀",
    parameters: &["m", "lambda"],
    defaults: &[1.0, 0.5],
    state_names: || GROUP_NAMES.to_vec(),
    plotted: || group_plotted(0),
    invariants: &[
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
    ],
    // About 50 µs a step (measured, test profile): about ten seconds of work.
    max_steps: 200_000,
    check: require_mass_and_spin,
    default_state,
    run_defaults: |_| RunDefaults::new(Method::Gauss4, 0.1, 10.0),
    equations,
    check_state,
    run,
};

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

fn particle(p: &Params) -> FreeSpinningParticle {
    FreeSpinningParticle {
        m: p.get("m"),
        lambda: p.get("lambda"),
    }
}

fn group(x: &SVector<f64, FREE_STATE>) -> SMatrix<f64, 5, 5> {
    SMatrix::<f64, 5, 5>::from_fn(|r, c| x[5 * r + c])
}

fn default_state(_: &Params) -> Vec<f64> {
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

fn equations(p: &Params, format: EquationFormat) -> String {
    let particle = particle(p);
    match format {
        EquationFormat::Unicode => particle.info().equations_unicode.to_string(),
        EquationFormat::Latex => particle.equations_latex().to_string(),
    }
}

/// A Poincaré group element at which the gauge solves for the velocity.
fn check_state(p: &Params, x: &SVector<f64, FREE_STATE>) -> Result<(), CliError> {
    let particle = particle(p);
    let flow = FirstOrderFlow::<FreeSpinningParticle, 0, 10, 5, FREE_STATE>::new(&particle)?;
    check_affine(&group(x))?;
    flow.velocity(x)
        .map_err(|e| CliError::usage(e.to_string()))?;
    Ok(())
}

fn run(
    p: &Params,
    x0: SVector<f64, FREE_STATE>,
    st: &RunSettings,
    dt: f64,
    record: usize,
) -> Result<Observed<FREE_STATE>, CliError> {
    let particle = particle(p);
    let flow = FreeFlow {
        flow: FirstOrderFlow::new(&particle)?,
    };
    let rec = integrate(&flow, x0, st, dt, record)?;
    let m = particle.m;
    let energy = move |x: &SVector<f64, FREE_STATE>| m * x[0];
    let invariants = move |x: &SVector<f64, FREE_STATE>| {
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
    Ok(Observed::new(
        &flow,
        rec,
        &setup,
        Box::new(energy),
        Box::new(invariants),
    ))
}
