//! Invariant proofs through `external(..)` calls: a top on so(3) ⋉ R^3 whose potential is an
//! arbitrary run-time function `f` of the advected vertical Gamma. The macro proves at compile
//! time (each distinct partial-derivative call an independent symbol, see the zero test) that
//! `Pi · Gamma`, `|Gamma|^2` and the energy written with `f` are conserved for every `f`; here
//! they are checked along a Gauss6 run with a concrete `f` supplied with its exact derivatives,
//! and the rhs against the equations written by hand: `dPi/dt = Pi × Omega + grad f × Gamma` (the heavy top's `m g Gamma × chi` for `f = -m g chi · Gamma`),
//! `dGamma/dt = Gamma × Omega`. Last, an external function in a force, against the torque
//! written by hand.

use ep_core::nalgebra::{SVector, Vector3};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    external(f(x, y, z)),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) + f(g1, g2, g3),
    conserved(
        spin = p1 * g1 + p2 * g2 + p3 * g3,
        norm = g1 * g1 + g2 * g2 + g3 * g3,
        total = 0.5 * (p1 * p1 / i1 + p2 * p2 / i2 + p3 * p3 / i3) - f(g1, g2, g3),
    ),
)]
struct TopInRunTimePotential {
    i1: f64,
    i2: f64,
    i3: f64,
    k: f64,
}

/// `f(x, y, z) = k (x y + sin z)`, with every partial derivative exactly.
impl ExternalFunctions for TopInRunTimePotential {
    fn external(&self, _function: usize, orders: &[u8], args: &[f64]) -> f64 {
        let (x, y, z) = (args[0], args[1], args[2]);
        let k = self.k;
        match (orders[0], orders[1], orders[2]) {
            (0, 0, 0) => k * (x * y + z.sin()),
            (1, 0, 0) => k * y,
            (0, 1, 0) => k * x,
            (1, 1, 0) => k,
            (0, 0, n) => {
                let d = [z.sin(), z.cos(), -z.sin(), -z.cos()][usize::from(n) % 4];
                k * d
            }
            _ => 0.0,
        }
    }
}

fn top() -> TopInRunTimePotential {
    TopInRunTimePotential {
        i1: 1.0,
        i2: 1.6,
        i3: 2.4,
        k: 0.7,
    }
}

#[test]
fn rhs_equals_the_hand_written_equations() {
    let top = top();
    let mut rng = SplitMix::new(4);
    for sample in 0..30 {
        let x = SVector::<f64, 6>::from_fn(|_, _| rng.uniform(-1.5, 1.5));
        let pi = Vector3::new(x[0], x[1], x[2]);
        let gamma = Vector3::new(x[3], x[4], x[5]);
        let omega = Vector3::new(pi.x / top.i1, pi.y / top.i2, pi.z / top.i3);
        let grad = top.k * Vector3::new(gamma.y, gamma.x, gamma.z.cos());
        let dpi = pi.cross(&omega) + grad.cross(&gamma);
        let dgamma = gamma.cross(&omega);
        let f = top.rhs(&x);
        let err = (Vector3::new(f[0], f[1], f[2]) - dpi)
            .amax()
            .max((Vector3::new(f[3], f[4], f[5]) - dgamma).amax());
        assert!(err < 1e-13, "sample {sample}: rhs differs by {err:e}");
    }
}

#[test]
fn proved_invariants_hold_along_a_run() {
    let top = top();
    let x0 = SVector::<f64, 6>::from([0.3, -0.8, 1.1, 0.2, 0.5, -0.84]);
    let traj = Simulation::new(&top, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(20.0)
        .run()
        .unwrap();
    let (c0, c1) = (top.conserved(&x0), top.conserved(traj.last()));
    assert_eq!(top.conserved_names(), ["spin", "norm", "total"]);
    for (i, (a, b)) in c0.iter().zip(&c1).enumerate() {
        assert!((a - b).abs() < 1e-11, "invariant {i}: {a} -> {b}");
    }
    // `total` is the energy <mu, xi> - L.
    assert!((c0[2] - top.energy(&x0)).abs() < 1e-14);
}

/// An external function in a force: a torque `c(Gamma)` about body axis 1, with `c` supplied
/// at run time; the rhs adds it to the free top's `Pi × Omega`, and the power is `c w1`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    external(c(x, y, z)),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
    force = [c(g1, g2, g3), 0, 0],
)]
struct TopWithRunTimeTorque {
    i1: f64,
    i2: f64,
    i3: f64,
}

/// `c(x, y, z) = x + y z`.
impl ExternalFunctions for TopWithRunTimeTorque {
    fn external(&self, _function: usize, orders: &[u8], args: &[f64]) -> f64 {
        match (orders[0], orders[1], orders[2]) {
            (0, 0, 0) => args[0] + args[1] * args[2],
            (1, 0, 0) | (0, 1, 1) => 1.0,
            (0, 1, 0) => args[2],
            (0, 0, 1) => args[1],
            _ => 0.0,
        }
    }
}

#[test]
fn external_torque_enters_the_momentum_equation() {
    let top = TopWithRunTimeTorque {
        i1: 1.0,
        i2: 1.6,
        i3: 2.4,
    };
    let mut rng = SplitMix::new(9);
    for sample in 0..20 {
        let x = SVector::<f64, 6>::from_fn(|_, _| rng.uniform(-1.5, 1.5));
        let pi = Vector3::new(x[0], x[1], x[2]);
        let omega = Vector3::new(pi.x / top.i1, pi.y / top.i2, pi.z / top.i3);
        let torque = x[3] + x[4] * x[5];
        let dpi = pi.cross(&omega) + Vector3::new(torque, 0.0, 0.0);
        let f = top.rhs(&x);
        let err = (Vector3::new(f[0], f[1], f[2]) - dpi).amax();
        assert!(err < 1e-13, "sample {sample}: rhs differs by {err:e}");
        let power = top.power(&x) - torque * omega.x;
        assert!(
            power.abs() < 1e-13,
            "sample {sample}: power differs by {power:e}"
        );
    }
}

/// Each declaration above is refused at run time, with the message saying why (`ep_tests::twins`;
/// the twin check of every declaration in the workspace, `declare/tape_schedule.rs`, finds
/// this one).
#[test]
fn the_declarations_here_are_refused_at_run_time() {
    // `external(..)` functions are values a struct supplies at run time: text has none.
    let source = include_str!("external_invariants.rs");
    let why = "`external(..)` functions";
    ep_tests::twins::refused_twin(source, "TopInRunTimePotential", why);
    ep_tests::twins::refused_twin(source, "TopWithRunTimeTorque", why);
}
