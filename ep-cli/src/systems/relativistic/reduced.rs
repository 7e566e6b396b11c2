//! `reduced-charged-particle`: the charged spinning particle fully reduced in a homogeneous
//! field ([`ReducedChargedParticle`], first order on the Poincaré group with the field and the
//! potential as a 10-component advected quantity), integrated with its group motion by
//! [`ReducedFlow`].
//!
//! State (35): the advected `a = (fj1..fj3, fk1..fk3, c0..c3)`, the body-frame field
//! `Λ⁻¹FΛ = Σ fj_k J_k + fk_k K_k` (so `B_body = −fj`, `E_body = fk`) and potential, then the
//! group element `[[Λ, z], [0, 1]]` row by row. The lab field is a parameter (`e1..e3`,
//! `b1..b3`); a `--state` must carry the same field, `Λ a_F Λ⁻¹ = F`, which the flow then keeps
//! (the `lab_field_defect` invariant). Default: as `bmt`, a positive charge with `g = 2.4` at
//! `γ = 2` ⟂ `B = (0, 0, 1)`, spin along the motion, `λ = 1e-3` (see `charged-spinning-particle`
//! for why small).

use super::frame::{
    body_frame, check_affine, group_element, group_plotted, mdot, spin_orthogonality, transverse,
    GROUP_NAMES,
};
use super::params::{charged_defaults, require_mass_and_spin, Params, DEFAULT_PROPER_SPEED};
use super::phase::charged_phase;
use super::run::{integrate, Norm, Observed};
use super::spec::Spec;
use crate::errors::CliError;
use crate::interface::{EquationFormat, RunSettings};
use ep_core::nalgebra::{Matrix4, SMatrix, SVector, Vector3, Vector4};
use ep_core::FirstOrder;
use ep_systems::relativistic::spinning::{
    field_tensor, split_group, ReducedChargedParticle, ReducedFlow,
};

/// The state size: 10 advected components and a 5×5 group element.
pub const REDUCED_STATE: usize = 35;

/// The charged spinning particle fully reduced in a homogeneous field.
pub static SPEC: Spec<REDUCED_STATE> = Spec {
    name: "reduced-charged-particle",
    description: "the charged spinning particle fully reduced in a homogeneous field (first order, derived by the macro)",
    algebra: "poincaré ⋉ R^10 (field F and potential c advected), first order, gauge v0 = 1, wj3 = 0",
    state_label: "drawn z1..z3, u = Λe0 (L00..L30), spin axis Λe3 (L03..L33); all 35 in the CSV",
    energy_definition: "lab energy p⁰ − e E·x, p = M Λe0, M = m + e g λ fj3 / (2m)",
    parameters: &[
        "m", "lambda", "e", "g_factor", "e1", "e2", "e3", "b1", "b2", "b3",
    ],
    defaults: &[1.0, 1e-3, 1.0, 2.4, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    state_names,
    plotted: || group_plotted(10),
    invariants: &[
        ("mass_shell", Norm::Initial),
        ("spin_dot_u", Norm::Absolute),
        ("spin_dot_p", Norm::Absolute),
        ("spin_norm", Norm::Initial),
        ("field_b2_minus_e2", Norm::Initial),
        ("field_e_dot_b", Norm::Initial),
        ("lab_field_defect", Norm::Absolute),
    ],
    // About 210 µs a step (measured, test profile): about ten seconds of work.
    max_steps: 50_000,
    check: require_mass_and_spin,
    default_state,
    run_defaults: |p| charged_defaults(p.get("m"), p.get("e"), &p.field()),
    equations,
    check_state,
    run,
};

/// The advected names (from the declaration) then the group's.
fn state_names() -> Vec<&'static str> {
    let info = ReducedChargedParticle::default().info();
    let mut names: Vec<&'static str> = info
        .advected
        .iter()
        .flat_map(|a| a.components.iter().copied())
        .collect();
    names.extend(GROUP_NAMES);
    names
}

/// The body-frame field tensor of a state's advected `(fj, fk)`.
fn body_field(x: &SVector<f64, REDUCED_STATE>) -> Matrix4<f64> {
    field_tensor([x[3], x[4], x[5]], [-x[0], -x[1], -x[2]])
}

fn group(x: &SVector<f64, REDUCED_STATE>) -> SMatrix<f64, 5, 5> {
    SMatrix::<f64, 5, 5>::from_fn(|r, c| x[10 + 5 * r + c])
}

/// `max |Λ F_body Λ⁻¹ − F| / max(1, max |F|)`.
fn field_defect(x: &SVector<f64, REDUCED_STATE>, lab: &Matrix4<f64>) -> f64 {
    let (lambda, _) = split_group(&group(x));
    match lambda.try_inverse() {
        Some(inv) => (lambda * body_field(x) * inv - lab).amax() / lab.amax().max(1.0),
        None => f64::INFINITY,
    }
}

fn particle(p: &Params) -> ReducedChargedParticle {
    ReducedChargedParticle {
        m: p.get("m"),
        lambda: p.get("lambda"),
        e: p.get("e"),
        g_factor: p.get("g_factor"),
    }
}

/// The lab field tensor of the parameters.
fn lab_field(p: &Params) -> Matrix4<f64> {
    let f = p.field();
    field_tensor([f.e[0], f.e[1], f.e[2]], [f.b[0], f.b[1], f.b[2]])
}

fn default_state(p: &Params) -> Vec<f64> {
    let particle = particle(p);
    let b = p.field().b;
    let d = transverse(&b);
    let up = if b.norm() > 0.0 { b } else { Vector3::z() };
    let frame = body_frame(&(d * DEFAULT_PROPER_SPEED), &d, &up);
    let state = ReducedFlow::new(&particle)
        .and_then(|flow| flow.initial_state(&lab_field(p), &frame, &Vector4::zeros()));
    match state {
        Ok(x) => x.iter().copied().collect(),
        Err(_) => {
            // The gauge degenerates (a field too strong for this spin): the run reports it.
            let mut x = vec![0.0; REDUCED_STATE];
            let g = group_element(&frame, &Vector4::zeros());
            for i in 0..25 {
                x[10 + i] = g[(i / 5, i % 5)];
            }
            x
        }
    }
}

fn equations(p: &Params, format: EquationFormat) -> String {
    let particle = particle(p);
    match format {
        EquationFormat::Unicode => particle.info().equations_unicode.to_string(),
        EquationFormat::Latex => particle.equations_latex().to_string(),
    }
}

/// A Poincaré group element carrying the lab field of the parameters, at which the gauge
/// solves for the velocity.
fn check_state(p: &Params, x: &SVector<f64, REDUCED_STATE>) -> Result<(), CliError> {
    let particle = particle(p);
    let flow = ReducedFlow::new(&particle)?;
    check_affine(&group(x))?;
    let defect = field_defect(x, &lab_field(p));
    if defect.is_nan() || defect > 1e-9 {
        return Err(CliError::usage(format!(
            "the state's field (fj, fk) is not the lab field of e1..e3, b1..b3 seen in the frame Λ (Λ a Λ⁻¹ − F = {defect:.3e}); set the field parameters to match"
        )));
    }
    flow.flow()
        .velocity(x)
        .map_err(|e| CliError::usage(e.to_string()))?;
    Ok(())
}

fn run(
    p: &Params,
    x0: SVector<f64, REDUCED_STATE>,
    st: &RunSettings,
    dt: f64,
    record: usize,
) -> Result<Observed<REDUCED_STATE>, CliError> {
    let particle = particle(p);
    let flow = ReducedFlow::new(&particle)?;
    let rec = integrate(&flow, x0, st, dt, record)?;
    let (m, e, g, lambda) = (particle.m, particle.e, particle.g_factor, particle.lambda);
    let lab = lab_field(p);
    let e_lab = p.field().e;
    let u0 = [x0[10], x0[15], x0[20], x0[25]];
    let setup = charged_phase(m, e, g, &p.field(), &u0);
    let energy = move |x: &SVector<f64, REDUCED_STATE>| {
        let mm = m + e * g * lambda * x[2] / (2.0 * m);
        let (frame, z) = split_group(&group(x));
        mm * frame[(0, 0)] - e * e_lab.dot(&Vector3::new(z[1], z[2], z[3]))
    };
    let invariants = move |x: &SVector<f64, REDUCED_STATE>| {
        let (frame, _) = split_group(&group(x));
        let col = |k: usize| frame.column(k).into_owned();
        let (u, s_axis) = (col(0), col(3));
        let (e1, e2) = (col(1), col(2));
        let s = e1 * e2.transpose() - e2 * e1.transpose();
        let fj = Vector3::new(x[0], x[1], x[2]);
        let fk = Vector3::new(x[3], x[4], x[5]);
        vec![
            mdot(&u, &u),
            mdot(&s_axis, &u),
            spin_orthogonality(&s, &u),
            mdot(&s_axis, &s_axis),
            fj.norm_squared() - fk.norm_squared(),
            -fj.dot(&fk),
            field_defect(x, &lab),
        ]
    };
    Ok(Observed::new(
        &flow,
        rec,
        &setup,
        Box::new(energy),
        Box::new(invariants),
    ))
}
