//! `charged-spinning-particle`: the seed's charged spinning particle in a uniform field,
//! derived by the macro from the seed's Lagrangian
//! ([`SeedParticleUniform`], group-dependent and first order on the Poincaré group) and shown
//! in spacetime variables. The hand-derived [`ChargedSpinningParticle`] (with the corrected
//! torque sign) stays beside it as the oracle of the tests and for the state's checks and
//! the spacetime picture (`M`, the constraints).
//!
//! State (14, as shown and as `--state` takes it): the event `z`, the momentum `p = M u`, and
//! `s = S/λ` in so(3,1) order `(s23, s31, s12, s01, s02, s03)`; the run integrates the group
//! element `g = (Lambda, z)` it maps to ([`seed_particle::group_state_of_spacetime`]) and maps
//! every recorded state back ([`seed_particle::spacetime_state`]). The default spin `λ = 1e-3`
//! is small against `m²/(e|B|)`, the regime of every real particle (about `4e-15` for the muon
//! in 1.45 T), where the model agrees with BMT; a larger `λ` shows its `O(λ e F / m²)`
//! departures (`--set spin=0.5`).

use super::frame::{half_square, mdot, spatial, spin_orthogonality, transverse};
use super::params::{charged_defaults, Params, DEFAULT_PROPER_SPEED};
use super::phase::charged_phase;
use super::run::{integrate, Norm, Observed, Recorded};
use super::spec::Spec;
use crate::errors::CliError;
use crate::interface::{EquationFormat, RunDefaults, RunSettings};
use ep_core::nalgebra::{SVector, Vector4};
use ep_systems::relativistic::charged::{ChargedSpinningParticle, CHARGED_STATE};
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::observe::SpinObservables;
use ep_systems::relativistic::seed_particle::{self, SeedObserved, SeedParticleUniform};
use ep_systems::relativistic::tensor::{antisym, to_matrix};

/// The seed's charged spinning particle in spacetime variables.
pub static SPEC: Spec<CHARGED_STATE> = Spec {
    name: "charged-spinning-particle",
    description: "the seed's charged spinning particle in a uniform field, derived by the macro from the seed's Lagrangian",
    algebra: "poincaré, group-dependent first order (derived by the macro); shown in spacetime (z, p, S) with S ∈ so(3,1)*",
    state_label: "z = event, p = momentum, s = S/λ; z0 = t not drawn",
    energy_definition: "lab energy p⁰ − e E·x",
    parameters: &[
        "mass", "charge", "g", "spin", "e1", "e2", "e3", "b1", "b2", "b3",
    ],
    defaults: &[1.0, 1.0, 2.4, 1e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    state_names: || {
        vec![
            "z0", "z1", "z2", "z3", "p0", "p1", "p2", "p3", "s23", "s31", "s12", "s01", "s02",
            "s03",
        ]
    },
    plotted: || (1..CHARGED_STATE).collect(),
    invariants: &[
        ("mass_shell", Norm::Absolute),
        ("spin_dot_p", Norm::Absolute),
        ("spin_norm", Norm::Initial),
        ("pauli_lubanski", Norm::Initial),
    ],
    // About 55 µs a step (measured, test profile): about ten seconds of work.
    max_steps: 200_000,
    check: |p| model(p).map(|_| ()),
    default_state,
    run_defaults,
    equations,
    check_state,
    run,
};

fn model(p: &Params) -> Result<ChargedSpinningParticle<UniformField>, CliError> {
    Ok(ChargedSpinningParticle::new(
        p.get("mass"),
        p.get("charge"),
        p.get("g"),
        p.get("spin"),
        p.field(),
    )?)
}

/// The derived model with the same parameters.
fn derived(p: &Params) -> SeedParticleUniform {
    let field = p.field();
    SeedParticleUniform {
        m: p.get("mass"),
        lambda: p.get("spin"),
        e: p.get("charge"),
        g_factor: p.get("g"),
        ex: field.e[0],
        ey: field.e[1],
        ez: field.e[2],
        bx: field.b[0],
        by: field.b[1],
        bz: field.b[2],
    }
}

/// The default state of `model` (an error when the field is too strong for the spin).
fn initial_state(
    p: &Params,
    model: &ChargedSpinningParticle<UniformField>,
) -> Result<SVector<f64, CHARGED_STATE>, CliError> {
    let d = transverse(&p.field().b);
    Ok(model.initial_state(&Vector4::zeros(), &(d * DEFAULT_PROPER_SPEED), &d)?)
}

fn default_state(p: &Params) -> Vec<f64> {
    match model(p).and_then(|m| initial_state(p, &m)) {
        Ok(x) => x.iter().copied().collect(),
        // M <= 0: the run reports it when it checks the state.
        Err(_) => vec![f64::NAN; CHARGED_STATE],
    }
}

fn run_defaults(p: &Params) -> RunDefaults {
    charged_defaults(p.get("mass"), p.get("charge"), &p.field())
}

/// The macro's derivation: the Lagrangian, its momentum, and the EP equation with the torque
/// as the constraint `K(g) ξ = b(g)`, whose rows are the torque (rotations) and the force
/// (translations) in the body frame.
fn equations(p: &Params, format: EquationFormat) -> String {
    let derived = derived(p);
    match format {
        EquationFormat::Latex => ep_core::FirstOrder::equations_latex(&derived).to_string(),
        EquationFormat::Unicode => ep_core::FirstOrder::info(&derived)
            .equations_unicode
            .to_string(),
    }
}

/// `p` future timelike, `M > 0`, the mass shell `p·p = −M²` and `S p = 0` to `1e-9`; a
/// default state that could not be made (NaN) says why.
fn check_state(p: &Params, x: &SVector<f64, CHARGED_STATE>) -> Result<(), CliError> {
    let model = model(p)?;
    if x.iter().any(|v| v.is_nan()) {
        // Only the default state can be NaN (command-line numbers are finite).
        initial_state(p, &model)?;
    }
    let momentum = Vector4::new(x[4], x[5], x[6], x[7]);
    if !(momentum[0] > 0.0 && mdot(&momentum, &momentum) < 0.0) {
        return Err(CliError::usage(
            "p = (p0..p3) must be future timelike (p0 > 0, p·p < 0)".to_string(),
        ));
    }
    let mm = model.dynamical_mass(x);
    if mm.is_nan() || mm <= 0.0 {
        return Err(CliError::usage(format!(
            "M = m − α S·F = {mm:.6e} must be positive: the field is too strong for this spin"
        )));
    }
    let (sp, shell) = model.constraint_residuals(x);
    if shell.is_nan() || shell > 1e-9 {
        return Err(CliError::usage(format!(
            "the state is off the mass shell p·p = −M² (relative residual {shell:.3e})"
        )));
    }
    if sp.is_nan() || sp > 1e-9 {
        return Err(CliError::usage(format!(
            "the spin tensor must be orthogonal to p, S^μν p_ν = 0 (relative residual {sp:.3e})"
        )));
    }
    Ok(())
}

/// The derived flow on the group, every recorded group element mapped back to spacetime.
fn run(
    p: &Params,
    x0: SVector<f64, CHARGED_STATE>,
    st: &RunSettings,
    dt: f64,
    record: usize,
) -> Result<Observed<CHARGED_STATE>, CliError> {
    let model = model(p)?;
    let derived = derived(p);
    let observed = SeedObserved::new(&derived)?;
    let g0 = seed_particle::group_state_of_spacetime(&x0)?;
    observed.flow().velocity(&g0)?;
    let on_group = integrate(&observed, g0, st, dt, record)?;
    let rec = Recorded {
        times: on_group.times,
        states: on_group
            .states
            .iter()
            .map(|g| seed_particle::spacetime_state(&model, g))
            .collect(),
        stats: on_group.stats,
    };
    let (charge, field) = (p.get("charge"), p.field());
    let a0: [f64; CHARGED_STATE] = std::array::from_fn(|i| x0[i]);
    let setup = charged_phase(
        p.get("mass"),
        charge,
        p.get("g"),
        &field,
        &model.four_velocity(&a0),
    );
    let energy = move |x: &SVector<f64, CHARGED_STATE>| {
        let z = Vector4::new(x[0], x[1], x[2], x[3]);
        x[4] - charge * field.e.dot(&spatial(&z))
    };
    let oracle = model.clone();
    let invariants = move |x: &SVector<f64, CHARGED_STATE>| {
        let p = Vector4::new(x[4], x[5], x[6], x[7]);
        let mm = oracle.dynamical_mass(x);
        let a: [f64; CHARGED_STATE] = std::array::from_fn(|i| x[i]);
        let s = to_matrix(&antisym(&[a[8], a[9], a[10]], &[a[11], a[12], a[13]]));
        let w = oracle.spin_vector(&a);
        let w = Vector4::new(w[0], w[1], w[2], w[3]);
        vec![
            (mdot(&p, &p) + mm * mm) / (mm * mm),
            spin_orthogonality(&s, &p),
            half_square(&s),
            mdot(&w, &w),
        ]
    };
    Ok(Observed::new(
        &model,
        rec,
        &setup,
        Box::new(energy),
        Box::new(invariants),
    ))
}
