//! The run-time tapes' schedule (`ep-declare/src/schedule.rs`): the heavy top's operations run
//! in a few runs of one kind, and the scheduled tape does the compiled code's arithmetic, so
//! its right-hand side and Jacobian are the macro's bit for bit (the reference is the
//! compiled `HeavyTop` of ep-systems, an independent path: generated Rust, not the tape).

use std::collections::BTreeMap;

use ep_core::nalgebra::SVector;
use ep_core::{EulerPoincare, LiePoisson};
use ep_declare::{declare, sized};
use ep_systems::{
    DampedSpacecraft, FreeRigidBody, FrictionTop, GravityGradientBody, HeavyTop, HeavyTopInSpace,
    Kirchhoff, ManakovTop, RigidBodySo4,
};

fn heavy_top() -> ep_declare::Declaration {
    let source = include_str!("../../../ep-systems/src/tops/heavy.rs");
    let text = ep_tests::declarations::attribute_of(source, "HeavyTop").expect("HeavyTop");
    let params: BTreeMap<String, f64> = HeavyTop::default()
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    declare(&text, &params).expect("the heavy top declares")
}

#[test]
fn the_heavy_tops_tapes_run_in_few_dispatches() {
    let d = heavy_top();
    let (rhs_ops, jacobian_ops) = d.op_counts();
    let (rhs_runs, jacobian_runs) = d.run_counts();
    println!(
        "rhs {rhs_ops} ops in {rhs_runs} runs, Jacobian {jacobian_ops} ops in {jacobian_runs} runs"
    );
    assert!(
        rhs_runs * 2 <= rhs_ops,
        "rhs: {rhs_ops} ops in {rhs_runs} runs"
    );
    assert!(
        jacobian_runs * 4 <= jacobian_ops,
        "Jacobian: {jacobian_ops} ops in {jacobian_runs} runs"
    );
}

/// The declaration of `name` in `source` with the parameter values of `sys`.
fn declared_like<S: EulerPoincare<N>, const N: usize>(
    source: &str,
    name: &str,
    sys: &S,
) -> ep_declare::Declaration {
    let text = ep_tests::declarations::attribute_of(source, name).expect("the declaration");
    let params: BTreeMap<String, f64> = sys
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    declare(&text, &params).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The tape's rhs and Jacobian against the compiled `sys` at 200 states in [-2, 2]^N, bit for
/// bit.
fn bitwise<S: LiePoisson<N>, const N: usize>(name: &str, d: &ep_declare::Declaration, sys: &S) {
    let tape = sized::<N>(d).expect("the dimension matches");
    let mut s: u64 = 0x2545_f491_4f6c_dd1d;
    for _ in 0..200 {
        let x = SVector::<f64, N>::from_fn(|_, _| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        });
        let what = format!("{name} at {x:?}");
        same_bits(
            &what,
            "rhs",
            tape.rhs(&x).as_slice(),
            sys.rhs(&x).as_slice(),
        );
        same_bits(
            &what,
            "Jacobian",
            tape.jacobian(&x).as_slice(),
            sys.jacobian(&x).as_slice(),
        );
    }
}

/// `tape` and `compiled` equal bit for bit, entry by entry.
fn same_bits(what: &str, method: &str, tape: &[f64], compiled: &[f64]) {
    for (k, (a, b)) in tape.iter().zip(compiled).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{what}: {method} entry {k}: {a} vs {b}"
        );
    }
}

#[test]
fn the_scheduled_tapes_are_the_compiled_code_bit_for_bit() {
    bitwise("HeavyTop", &heavy_top(), &HeavyTop::default());
    let free = FreeRigidBody::default();
    bitwise(
        "FreeRigidBody",
        &declared_like(
            include_str!("../../../ep-systems/src/rigid_body.rs"),
            "FreeRigidBody",
            &free,
        ),
        &free,
    );
    let k = Kirchhoff::default();
    bitwise(
        "Kirchhoff",
        &declared_like(
            include_str!("../../../ep-systems/src/kirchhoff.rs"),
            "Kirchhoff",
            &k,
        ),
        &k,
    );
    let so4 = RigidBodySo4::default();
    bitwise(
        "RigidBodySo4",
        &declared_like(
            include_str!("../../../ep-systems/src/so4.rs"),
            "RigidBodySo4",
            &so4,
        ),
        &so4,
    );
    let m = ManakovTop::default();
    bitwise(
        "ManakovTop",
        &declared_like(
            include_str!("../../../ep-systems/src/so4.rs"),
            "ManakovTop",
            &m,
        ),
        &m,
    );
    let r = HeavyTopInSpace::default();
    bitwise(
        "HeavyTopInSpace",
        &declared_like(
            include_str!("../../../ep-systems/src/tops/heavy_in_space.rs"),
            "HeavyTopInSpace",
            &r,
        ),
        &r,
    );
    let forced = include_str!("../../../ep-systems/src/forced.rs");
    let sc = DampedSpacecraft::default();
    bitwise(
        "DampedSpacecraft",
        &declared_like(forced, "DampedSpacecraft", &sc),
        &sc,
    );
    let ft = FrictionTop::default();
    bitwise(
        "FrictionTop",
        &declared_like(forced, "FrictionTop", &ft),
        &ft,
    );
    let gg = GravityGradientBody::default();
    bitwise(
        "GravityGradientBody",
        &declared_like(
            include_str!("../../../ep-systems/src/gravity_gradient.rs"),
            "GravityGradientBody",
            &gg,
        ),
        &gg,
    );
}

/// The `'static` metadata is interned: declaring the same text again, with other parameter
/// values, gives the very same `SystemInfo` and LaTeX (nothing more is leaked), while a
/// different declaration gets its own.
#[test]
fn declaring_the_same_text_again_shares_its_static_metadata() {
    let first = heavy_top();
    let source = include_str!("../../../ep-systems/src/tops/heavy.rs");
    let text = ep_tests::declarations::attribute_of(source, "HeavyTop").expect("HeavyTop");
    let mut params: BTreeMap<String, f64> = HeavyTop::default()
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    params.insert("m".to_string(), 7.0);
    let again = declare(&text, &params).expect("declares");
    assert!(std::ptr::eq(first.system_info(), again.system_info()));
    let (a, b) = (sized::<6>(&first).unwrap(), sized::<6>(&again).unwrap());
    assert!(std::ptr::eq(a.equations_latex(), b.equations_latex()));
    assert_ne!(
        a.rhs(&SVector::from([0.1, 0.2, 0.3, 0.0, 0.6, 0.8])),
        b.rhs(&SVector::from([0.1, 0.2, 0.3, 0.0, 0.6, 0.8]))
    );
    let free = FreeRigidBody::default();
    let other = declared_like(
        include_str!("../../../ep-systems/src/rigid_body.rs"),
        "FreeRigidBody",
        &free,
    );
    assert!(!std::ptr::eq(first.system_info(), other.system_info()));
}
