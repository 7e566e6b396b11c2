//! `bmt`: the Thomas–BMT equation with the Lorentz force ([`Bmt`]) in a uniform field, the
//! reference the seed's particle must reproduce.
//!
//! State (12): the event `z`, the unit 4-velocity `u`, the spin 4-vector `W` (`W·u = 0`,
//! `W = (0, s)` in the rest frame). Default: a positive charge with `g = 2.4` (`a = 0.2`, so the
//! spin visibly gains on the momentum) at `γ = 2` ⟂ `B = (0, 0, 1)`, spin along the motion,
//! for three cyclotron turns.

use super::frame::{mdot, spatial, transverse};
use super::params::{charged_defaults, Params, DEFAULT_PROPER_SPEED};
use super::phase::charged_phase;
use super::run::{integrate, Norm, Observed};
use super::spec::Spec;
use crate::errors::CliError;
use crate::interface::{EquationFormat, RunDefaults, RunSettings};
use ep_core::nalgebra::{SVector, Vector4};
use ep_systems::relativistic::bmt::{Bmt, BMT_STATE};
use ep_systems::relativistic::fields::UniformField;

const UNICODE: &str = "\
dz^μ/dτ = u^μ
du^μ/dτ = (e/m) F^μ_ν u^ν
dW^μ/dτ = (g e/2m) F^μ_ν W^ν + (e/2m)(g − 2) u^μ (u_ρ F^ρ_ν W^ν)
F^0_i = F^i_0 = E_i, F^i_j = ε_ijk B_k (uniform); integrated in lab time t = z⁰ (d/dt = (1/u⁰) d/dτ)";

/// The Thomas–BMT reference.
pub static SPEC: Spec<BMT_STATE> = Spec {
    name: "bmt",
    description: "Thomas-BMT spin equation with the Lorentz force in a uniform field (hand-written reference)",
    algebra: "hand-written BMT (no Lie algebra: z, u, W in Minkowski space)",
    state_label: "z = event, u = 4-velocity, W = spin 4-vector; z0 = t not drawn",
    energy_definition: "lab energy m u⁰ − e E·x",
    parameters: &["mass", "charge", "g", "e1", "e2", "e3", "b1", "b2", "b3"],
    defaults: &[1.0, 1.0, 2.4, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    state_names: || {
        vec![
            "z0", "z1", "z2", "z3", "u0", "u1", "u2", "u3", "W0", "W1", "W2", "W3",
        ]
    },
    plotted: || (1..BMT_STATE).collect(),
    invariants: &[
        ("u_norm", Norm::Initial),
        ("spin_dot_u", Norm::Absolute),
        ("spin_norm", Norm::Initial),
    ],
    // About 16 µs a step (measured, test profile): about ten seconds of work.
    max_steps: 500_000,
    check: |p| model(p).map(|_| ()),
    default_state,
    run_defaults,
    equations,
    check_state,
    run,
};

fn model(p: &Params) -> Result<Bmt<UniformField>, CliError> {
    Ok(Bmt::new(
        p.get("mass"),
        p.get("charge"),
        p.get("g"),
        p.field(),
    )?)
}

fn default_state(p: &Params) -> Vec<f64> {
    let d = transverse(&p.field().b);
    let state = model(p)
        .and_then(|m| Ok(m.initial_state(&Vector4::zeros(), &(d * DEFAULT_PROPER_SPEED), &d)?));
    match state {
        Ok(x) => x.iter().copied().collect(),
        Err(_) => vec![f64::NAN; BMT_STATE],
    }
}

fn run_defaults(p: &Params) -> RunDefaults {
    charged_defaults(p.get("mass"), p.get("charge"), &p.field())
}

fn equations(p: &Params, format: EquationFormat) -> String {
    match (format, model(p)) {
        (EquationFormat::Latex, Ok(m)) => m.equations_latex().to_string(),
        _ => UNICODE.to_string(),
    }
}

/// `u·u = −1`, `u⁰ > 0` and `W·u = 0`, each to `1e-9`.
fn check_state(_: &Params, x: &SVector<f64, BMT_STATE>) -> Result<(), CliError> {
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

fn run(
    p: &Params,
    x0: SVector<f64, BMT_STATE>,
    st: &RunSettings,
    dt: f64,
    record: usize,
) -> Result<Observed<BMT_STATE>, CliError> {
    let model = model(p)?;
    let rec = integrate(&model, x0, st, dt, record)?;
    let (mass, charge, field) = (p.get("mass"), p.get("charge"), p.field());
    let setup = charged_phase(
        mass,
        charge,
        p.get("g"),
        &field,
        &[x0[4], x0[5], x0[6], x0[7]],
    );
    let energy = move |x: &SVector<f64, BMT_STATE>| {
        let z = Vector4::new(x[0], x[1], x[2], x[3]);
        mass * x[4] - charge * field.e.dot(&spatial(&z))
    };
    let invariants = |x: &SVector<f64, BMT_STATE>| {
        let u = Vector4::new(x[4], x[5], x[6], x[7]);
        let w = Vector4::new(x[8], x[9], x[10], x[11]);
        let w_size = mdot(&w, &w).abs().sqrt().max(f64::MIN_POSITIVE);
        vec![mdot(&u, &u), mdot(&w, &u) / w_size, mdot(&w, &w)]
    };
    Ok(Observed::new(
        &model,
        rec,
        &setup,
        Box::new(energy),
        Box::new(invariants),
    ))
}
