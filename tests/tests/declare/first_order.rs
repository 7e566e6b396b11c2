//! First-order (gauge) declarations at run time (`ep_declare::declare`) against the macro's
//! compiled systems for the same text (their tapes and their flows bit for bit): the reduced
//! charged particle (`ReducedChargedParticle`, flow shape (10, 10, 5)), the seed particle in a
//! uniform field (`SeedParticleUniform`, `group = [..]`, shape (20, 10, 0)) and a spin in two
//! fields declared here (`SpinInTwoFields`, shape (6, 3, 3), checked against its precession in
//! closed form too). The texts are read from ep-systems' sources, so both
//! sides are exactly the declaration the macro compiled; the reference is the independent
//! path through the engine's output: compiled Rust (the macro) versus the register tapes.
//!
//! Then the exact Jacobian against central differences of the right-hand side (an independent
//! path: only the rhs), the closed-form energy of a Lagrangian homogeneous of degree one in
//! the velocity, and the refusals.

use ep_tests::at_size::at_size;
use std::collections::BTreeMap;

use ep_core::first_order::FirstOrderPartials;
use ep_core::nalgebra::{DVector, Matrix3, Matrix4, SMatrix, SVector, Vector3, Vector4};
use ep_core::prelude::*;
use ep_core::{FirstOrder, FirstOrderFlow, LegendreInversion, SimulationOf};
use ep_declare::{declare, Declaration, DeclaredFirstOrder, DeclaredSystem};
use ep_systems::relativistic::seed_particle::{group_state, SeedParticleUniform};
use ep_systems::relativistic::spinning::{field_tensor, ReducedChargedParticle, ReducedFlow};
use ep_tests::declarations;

const SPINNING: &str = include_str!("../../../ep-systems/src/relativistic/spinning.rs");
const SEED: &str = include_str!("../../../ep-systems/src/relativistic/seed_particle.rs");

fn attribute_of(source: &str, name: &str) -> String {
    declarations::attribute_of(source, name).unwrap_or_else(|| panic!("no declaration of {name}"))
}

fn declared(text: &str, params: &[(&str, f64)]) -> Declaration {
    let params: BTreeMap<String, f64> = params.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    declare(text, &params).unwrap_or_else(|e| panic!("{e}"))
}

/// Deterministic numbers in [-1, 1] (a fixed linear congruential sequence).
fn noise() -> impl FnMut() -> f64 {
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// No difference at all (`close` with this tolerance is equality).
const EXACT: f64 = 0.0;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    let scale = 1.0 + a.abs().max(b.abs());
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: declared {a:e} vs compiled {b:e}"
    );
}

fn close_matrix<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
    what: &str,
) {
    for r in 0..R {
        for c in 0..C {
            close(a[(r, c)], b[(r, c)], tol, &format!("{what}[{r},{c}]"));
        }
    }
}

/// A boost of rapidity `eta` along x, then a rotation by `phi` about z (a Lorentz matrix).
fn frame(eta: f64, phi: f64) -> Matrix4<f64> {
    let (ch, sh) = (eta.cosh(), eta.sinh());
    let boost = Matrix4::new(
        ch, sh, 0.0, 0.0, sh, ch, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    );
    let (c, s) = (phi.cos(), phi.sin());
    let rotation = Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    );
    rotation * boost
}

/// The `FirstOrder` methods of the declared `tape` and the compiled `sys` at configurations
/// `a` and velocities `xi` near `a0` (perturbed by 0.1), bit for bit: the tapes do the
/// emitted code's arithmetic in its order (`ep-declare/src/tape_builder.rs`).
fn first_order_agrees<S: FirstOrder<A, D>, const A: usize, const D: usize>(
    tape: &DeclaredFirstOrder<A, D>,
    sys: &S,
    a0: &SVector<f64, A>,
) {
    assert_eq!(tape.gauge(), sys.gauge());
    assert_eq!(tape.equations_latex(), sys.equations_latex());
    let (ti, si) = (tape.info(), sys.info());
    assert_eq!(ti.legendre, LegendreInversion::FirstOrder);
    assert_eq!(ti.legendre, si.legendre);
    assert_eq!(ti.velocity, si.velocity);
    assert_eq!(ti.momentum, si.momentum);
    assert_eq!(ti.group, si.group);
    // The same parameters; the run-time path lists them in order of first use in the text,
    // the macro in the struct's field order.
    let sorted = |p: &[&'static str]| {
        let mut v = p.to_vec();
        v.sort_unstable();
        v
    };
    assert_eq!(sorted(ti.parameters), sorted(si.parameters));
    assert_eq!(ti.equations_unicode, si.equations_unicode);
    assert_eq!(ti.matrices, si.matrices);
    assert_eq!(ti.group_dim, si.group_dim);
    let mut next = noise();
    for _ in 0..5 {
        let a = a0 + SVector::<f64, A>::from_fn(|_, _| 0.1 * next());
        let xi = SVector::<f64, D>::from_fn(|_, _| next());
        let ((tk, tb), (sk, sb)) = (tape.constraint(&a), sys.constraint(&a));
        close_matrix(&tk, &sk, EXACT, "K");
        close_matrix(&tb, &sb, EXACT, "b");
        close_matrix(&tape.momentum(&a), &sys.momentum(&a), EXACT, "momentum");
        close_matrix(
            &tape.advection(&a, &xi),
            &sys.advection(&a, &xi),
            EXACT,
            "advection",
        );
        let tp: FirstOrderPartials<A, D> = tape.partial_derivatives(&a, &xi).expect("declared");
        let sp = sys.partial_derivatives(&a, &xi).expect("compiled");
        close_matrix(&tp.constraint_a, &sp.constraint_a, EXACT, "dR/da");
        close_matrix(&tp.advection_a, &sp.advection_a, EXACT, "d(-xi.a)/da");
        close_matrix(&tp.advection_xi, &sp.advection_xi, EXACT, "d(-xi.a)/dxi");
    }
}

/// The declaration's flow (through `DeclaredSystem`, what the command line and Python run)
/// against the compiled system's `FirstOrderFlow`: rhs and exact Jacobian near `x0`, and a
/// Gauss6 trajectory from `x0` (both at the compiled size), bit for bit. The run-time flow is
/// ep-core's `FirstOrderFlowOf` at `Dyn`, the same code as the compiled `FirstOrderFlow` at
/// `Const`, over tapes that do the emitted code's arithmetic, so no rounding may differ.
fn flow_agrees<
    S: FirstOrder<A, D>,
    const A: usize,
    const D: usize,
    const G: usize,
    const N: usize,
>(
    d: &Declaration,
    sys: &S,
    x0: SVector<f64, N>,
) {
    let declared = at_size::<N>(d).expect("the flow's state size");
    let compiled = FirstOrderFlow::<_, A, D, G, N>::new(sys).expect("compiled flow");
    let mut next = noise();
    for _ in 0..5 {
        let x = x0 + SVector::<f64, N>::from_fn(|_, _| 0.05 * next());
        let (f, g) = (declared.rhs(&x), compiled.derivative(0.0, &x));
        assert!(g.iter().all(|v| v.is_finite()), "the gauge solves at {x:?}");
        close_matrix(&f, &g, EXACT, "rhs");
        let jd = declared.jacobian(&x);
        let jc = compiled.exact_jacobian(0.0, &x).expect("compiled partials");
        close_matrix(&jd, &jc, EXACT, "jacobian");
        let slice = d.rhs(x.as_slice()).expect("right length");
        assert_eq!(slice.as_slice(), f.as_slice());
    }
    let run = |f: &dyn VectorField<N>| {
        Simulation::new(f, x0)
            .method(Method::Gauss6)
            .dt(0.01)
            .t_end(1.0)
            .run()
            .expect("run")
    };
    let (a, b) = (run(&declared), run(&compiled));
    for k in 0..N {
        close(
            a.last()[k],
            b.last()[k],
            EXACT,
            &format!("final state [{k}]"),
        );
    }
}

/// The exact Jacobian against central differences of the rhs (step 1e-6 relative; the error
/// of the differences is about 1e-9 here), near `x0`.
fn jacobian_matches_differences<const N: usize>(d: &Declaration, x0: SVector<f64, N>) {
    let sys = at_size::<N>(d).expect("the flow's state size");
    let mut next = noise();
    let x = x0 + SVector::<f64, N>::from_fn(|_, _| 0.05 * next());
    let j = sys.jacobian(&x);
    let scale = 1.0 + j.amax();
    let differences = ep_tests::differences::central_jacobian(&sys, &x, 1e-6);
    for c in 0..N {
        let column = differences.column(c);
        for r in 0..N {
            assert!(
                (column[r] - j[(r, c)]).abs() <= 1e-7 * scale,
                "J[{r},{c}]: exact {:e} vs central difference {:e}",
                j[(r, c)],
                column[r]
            );
        }
    }
}

fn reduced() -> (ReducedChargedParticle, Declaration, SVector<f64, 35>) {
    let particle = ReducedChargedParticle {
        m: 1.0,
        lambda: 1e-3,
        e: 1.0,
        g_factor: 2.4,
    };
    let text = attribute_of(SPINNING, "ReducedChargedParticle");
    let d = declared(
        &text,
        &[
            ("m", particle.m),
            ("lambda", particle.lambda),
            ("e", particle.e),
            ("g_factor", particle.g_factor),
        ],
    );
    let field = field_tensor([0.1, 0.0, 0.2], [0.0, 0.3, 1.0]);
    let x0 = ReducedFlow::new(&particle)
        .expect("flow")
        .initial_state(&field, &frame(0.8, 0.3), &Vector4::new(0.0, 0.2, -0.1, 0.4))
        .expect("a state where the gauge solves");
    (particle, d, x0)
}

fn seed() -> (SeedParticleUniform, Declaration, SVector<f64, 20>) {
    let particle = SeedParticleUniform {
        m: 1.0,
        lambda: 1e-2,
        e: 1.0,
        g_factor: 2.4,
        ex: 0.1,
        ey: 0.0,
        ez: 0.2,
        bx: 0.0,
        by: 0.3,
        bz: 1.0,
    };
    let text = attribute_of(SEED, "SeedParticleUniform");
    let p = &particle;
    let params = [
        ("m", p.m),
        ("lambda", p.lambda),
        ("e", p.e),
        ("g_factor", p.g_factor),
        ("ex", p.ex),
        ("ey", p.ey),
        ("ez", p.ez),
        ("bx", p.bx),
        ("by", p.by),
        ("bz", p.bz),
    ];
    let d = declared(&text, &params);
    let x0 = group_state(&frame(0.5, -0.7), &Vector4::new(0.0, 0.1, 0.2, -0.3));
    (particle, d, x0)
}

#[test]
fn reduced_charged_particle_from_text_agrees_with_the_macro() {
    let (particle, d, x0) = reduced();
    assert!(d.is_first_order());
    assert_eq!(d.first_order_shape(), Some((10, 10, 5)));
    assert_eq!(d.dimension(), 35);
    assert_eq!(d.algebra_dimension(), 10);
    let names = d.state_names();
    assert_eq!(names.len(), 35);
    assert_eq!(&names[..10], FirstOrder::info(&particle).state);
    assert_eq!((names[10].as_str(), names[34].as_str()), ("g00", "g44"));
    assert_eq!(d.equations_latex(), particle.equations_latex());
    let tape = d.first_order_system::<10, 10>().expect("shape (10, 10)");
    let a0 = SVector::<f64, 10>::from_fn(|i, _| x0[i]);
    first_order_agrees(&tape, &particle, &a0);
    flow_agrees::<_, 10, 10, 5, 35>(&d, &particle, x0);
}

#[test]
fn seed_particle_in_a_uniform_field_from_text_agrees_with_the_macro() {
    let (particle, d, x0) = seed();
    assert_eq!(d.first_order_shape(), Some((20, 10, 0)));
    assert_eq!(d.dimension(), 20);
    assert_eq!(d.state_names(), FirstOrder::info(&particle).state);
    let tape = d.first_order_system::<20, 10>().expect("shape (20, 10)");
    first_order_agrees(&tape, &particle, &x0);
    flow_agrees::<_, 20, 10, 0, 20>(&d, &particle, x0);
}

#[test]
fn declared_flows_run_through_first_order_flow_too() {
    // The sized wrapper in ep-core's FirstOrderFlow, as a Rust user would run it, against the
    // declaration's own evaluation of the same flow.
    let (_, d, x0) = reduced();
    let tape = d.first_order_system::<10, 10>().expect("shape");
    let flow = FirstOrderFlow::<_, 10, 10, 5, 35>::new(&tape).expect("flow");
    let via_declaration = d.rhs(x0.as_slice()).expect("length");
    assert_eq!(
        flow.derivative(0.0, &x0).as_slice(),
        via_declaration.as_slice()
    );
}

#[test]
fn exact_jacobians_match_central_differences() {
    let (_, d, x0) = reduced();
    jacobian_matches_differences(&d, x0);
    let (_, d, x0) = seed();
    jacobian_matches_differences(&d, x0);
}

#[test]
fn energy_of_a_lagrangian_homogeneous_in_the_velocity_is_zero() {
    // Both Lagrangians are linear in the velocity with no velocity-free term, so
    // h = <dl/dxi, xi> - l vanishes identically (Euler's theorem): a closed form.
    let (_, d, x0) = reduced();
    let h = d.energy(x0.as_slice()).expect("length");
    assert!(h.abs() < 1e-12, "{h}");
    let (_, d, x0) = seed();
    let h = d.energy(x0.as_slice()).expect("length");
    assert!(h.abs() < 1e-12, "{h}");
    assert!(d.conserved(x0.as_slice()).expect("length").is_empty());
}

#[test]
fn energy_of_a_velocity_free_term_is_conserved() {
    // l = lambda w3 - k g3 on so3 with a vector g advected: h = <mu, xi> - l = k g3 (closed
    // form), which the flow conserves (dh/dt = -<dl/da, da/dt> - <dl/da diamond a, xi> = 0 on
    // the EP equations), although xi and g3 alone are not constant.
    let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
                advected(gamma = [g1, g2, g3], rep = vector),
                lagrangian = lambda * w3 - k * g3, gauge(w3 = 1)";
    let d = declared(text, &[("lambda", 1.0), ("k", 2.0)]);
    assert_eq!(d.first_order_shape(), Some((3, 3, 3)));
    let mut x0 = [0.0; 12];
    x0[..3].copy_from_slice(&[0.6, 0.0, 0.8]);
    for i in 0..3 {
        x0[3 + 4 * i] = 1.0;
    }
    let h = d.energy(&x0).expect("length");
    close(h, 2.0 * 0.8, 1e-14, "energy k g3");
    let sys = at_size::<12>(&d).expect("size");
    let run = Simulation::new(&sys, SVector::<f64, 12>::from_column_slice(&x0))
        .method(Method::Gauss6)
        .dt(0.05)
        .t_end(3.0)
        .run()
        .expect("run");
    let last = run.last();
    close(sys.energy(last), h, 1e-12, "energy after the run");
}

#[test]
fn a_wrong_shape_is_an_error() {
    let (_, d, _) = reduced();
    let e = d.first_order_system::<9, 10>().unwrap_err().to_string();
    assert!(e.contains("configuration has 10 components"), "{e}");
    let e = d.first_order_system::<10, 6>().unwrap_err().to_string();
    assert!(e.contains("algebra has dimension 10"), "{e}");
    assert!(at_size::<34>(&d).is_err());
    let regular = declared(
        "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
         lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3)",
        &[],
    );
    assert!(!regular.is_first_order());
    let e = regular
        .first_order_system::<0, 3>()
        .unwrap_err()
        .to_string();
    assert!(e.contains("regular"), "{e}");
}

/// A spin in two fields: `l = lambda w3 - k e3.(u + v)` on so3 with two advected vectors,
/// the body-frame images `u = g^T U`, `v = g^T V` of two fixed fields (a magnetic moment along
/// the body 3-axis with spin `lambda`, coupled to the total field `B = U + V` with strength
/// `k`). Configuration 6, algebra 3, group matrix 3: state 15, a size no other declaration here
/// has. The EP constraint `0 = e3 x (lambda xi - k (u + v))` with the spin phase `w3 = 1` as
/// gauge gives `xi = (k b1 / lambda, k b2 / lambda, 1)` (`b = u + v`), and the axis `s = g e3`
/// obeys `ds/dt = g (xi x e3) = (k / lambda) B x s`: precession about B at the rate
/// `k |B| / lambda` (closed form by Rodrigues' rotation), while U, V (so B) and the energy
/// `h = k s.B` stay constant.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(u = [u1, u2, u3], rep = vector),
    advected(v = [v1, v2, v3], rep = vector),
    lagrangian = lambda * w3 - k * (u3 + v3),
    gauge(w3 = 1),
)]
struct SpinInTwoFields {
    lambda: f64,
    k: f64,
}

const TWO_FIELDS: SpinInTwoFields = SpinInTwoFields {
    lambda: 0.8,
    k: 1.3,
};

const TWO_FIELDS_TEXT: &str = include_str!("first_order.rs");

fn two_fields_declared() -> Declaration {
    let text = ep_tests::twins::text_of(TWO_FIELDS_TEXT, "SpinInTwoFields");
    declared(&text, &[("lambda", TWO_FIELDS.lambda), ("k", TWO_FIELDS.k)])
}

/// u = U, v = V (g = 1 at t = 0) and the identity.
fn two_fields_x0() -> SVector<f64, 15> {
    SVector::<f64, 15>::from_column_slice(&[
        0.6, 0.0, 0.8, 0.0, 0.6, 0.8, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0,
    ])
}

#[test]
fn spin_in_two_fields_is_its_declared_twin() {
    ep_tests::twins::first_order_twin::<_, 6, 3>(
        TWO_FIELDS_TEXT,
        "SpinInTwoFields",
        &[("lambda", TWO_FIELDS.lambda), ("k", TWO_FIELDS.k)],
        &TWO_FIELDS,
    );
}

#[test]
fn a_first_order_declaration_of_any_shape_runs_at_run_time() {
    // (6, 3, 3) was not among the sizes the run-time path used to be compiled for.
    let d = two_fields_declared();
    assert_eq!(d.first_order_shape(), Some((6, 3, 3)));
    assert_eq!(d.dimension(), 15);
    let x0 = two_fields_x0();
    // The velocity by hand: xi = (k b1 / lambda, k b2 / lambda, 1), b = u + v = (0.6, 0.6, 1.6).
    let (lambda, k) = (TWO_FIELDS.lambda, TWO_FIELDS.k);
    let xi = d.velocity(x0.as_slice()).expect("length");
    for (got, want) in xi.iter().zip([k * 0.6 / lambda, k * 0.6 / lambda, 1.0]) {
        close(*got, want, 1e-15, "xi");
    }
    // The run-time flow is the compiled FirstOrderFlow's code at Dyn: rhs, Jacobian and a
    // Gauss6 run at the compiled size agree bit for bit.
    first_order_agrees(
        &d.first_order_system::<6, 3>().expect("shape (6, 3)"),
        &TWO_FIELDS,
        &SVector::<f64, 6>::from_fn(|i, _| x0[i]),
    );
    flow_agrees::<_, 6, 3, 3, 15>(&d, &TWO_FIELDS, x0);
    jacobian_matches_differences(&d, x0);

    // Gauss6 through DeclaredSystem at Dyn (what the command line and Python run).
    let system = DeclaredSystem::new(&d).expect("the flow runs");
    let (dt, t_end) = (0.01, 2.0);
    let run = SimulationOf::new(&system, DVector::from_column_slice(x0.as_slice()))
        .method(Method::Gauss6)
        .dt(dt)
        .t_end(t_end)
        .run()
        .expect("run");
    let compiled = FirstOrderFlow::<_, 6, 3, 3, 15>::new(&TWO_FIELDS).expect("flow");
    let reference = Simulation::new(&compiled, x0)
        .method(Method::Gauss6)
        .dt(dt)
        .t_end(t_end)
        .run()
        .expect("run");
    for (k, (a, b)) in run.last().iter().zip(reference.last().iter()).enumerate() {
        close(*a, *b, 1e-13, &format!("Dyn vs Const final state [{k}]"));
    }

    // The physics, by closed form: B = U + V fixed in space, s = g e3 precessing about B.
    let b_space = Vector3::new(0.6, 0.6, 1.6);
    let n = b_space.normalize();
    let s0 = Vector3::new(0.0, 0.0, 1.0);
    let h0 = d.energy(x0.as_slice()).expect("length");
    close(h0, k * s0.dot(&b_space), 1e-15, "energy k s.B");
    for (t, x) in run.times().iter().zip(run.states()) {
        let g = Matrix3::from_fn(|r, c| x[6 + 3 * r + c]);
        let (u, v) = (
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        );
        let theta = k * b_space.norm() * t / lambda;
        let s =
            s0 * theta.cos() + n.cross(&s0) * theta.sin() + n * n.dot(&s0) * (1.0 - theta.cos());
        let axis = g.column(2).into_owned();
        assert!(
            (axis - s).amax() < 1e-10,
            "t = {t}: s = {axis:?}, closed form {s:?}"
        );
        assert!(
            (g * u - Vector3::new(0.6, 0.0, 0.8)).amax() < 1e-12,
            "U at t = {t}"
        );
        assert!(
            (g * v - Vector3::new(0.0, 0.6, 0.8)).amax() < 1e-12,
            "V at t = {t}"
        );
        close(
            system.declaration().energy(x.as_slice()).expect("length"),
            h0,
            1e-12,
            "energy",
        );
    }
    assert!((run.last_time() - t_end).abs() < 1e-12);
}

#[test]
fn a_bad_first_order_declaration_gives_the_checks_message_at_its_position() {
    // Without a gauge the kernel of K leaves the velocity free: the engine's message, at the
    // Lagrangian.
    let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],\n\
                lagrangian = lambda * w3";
    let params = BTreeMap::from([("lambda".to_string(), 1.0)]);
    let e = declare(text, &params).unwrap_err();
    assert!(e.message.contains("linear in the velocity"), "{e}");
    assert_eq!((e.line, e.column), (2, 14), "{e}");
    // Declared invariants are refused on a first-order Lagrangian, at the invariant's name.
    let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],\n\
                lagrangian = lambda * w3, gauge(w3 = 1),\n\
                conserved(norm = p1 * p1)";
    let e = declare(text, &params).unwrap_err();
    assert!(e.message.contains("first-order"), "{e}");
    assert_eq!((e.line, e.column), (3, 11), "{e}");
}
