//! Two uses of the generated derivatives:
//!
//! - **Inertia fit.** Gauss–Newton on `run_with_param_sensitivity`: the principal inertias of a
//!   heavy top are recovered from a noisy synthetic record of its state (noise `sigma = 1e-4`,
//!   a deterministic generator), starting 15-30% off. (A free body would not do: its momentum
//!   depends on the inverse inertias only through their differences.)
//! - **LQR about the intermediate axis.** A rigid body spinning about its intermediate axis is
//!   unstable. With one torque input `u` about body axis 1 (`input = [u]`, so `B` is the
//!   generated `input_jacobian`) and `A` the generated Jacobian at the equilibrium
//!   `Pi = (0, m, 0)`, the continuous algebraic Riccati equation of the controllable block
//!   `(Pi1, Pi3)` is solved with the matrix sign function of the Hamiltonian matrix (Newton's
//!   iteration `Z <- (Z + Z^-1) / 2`, Roberts 1971), written here in a few lines of nalgebra.
//!   The residual of the Riccati equation, the closed-loop eigenvalues and a nonlinear run with
//!   the feedback `u = -K (x - x*)` closed by `ep_core::control::ClosedLoop` (which returns to
//!   the spin, where the uncontrolled body, `u = 0`, tumbles) are the checks.

use ep_core::control::{ClosedLoop, LinearFeedback};
use ep_core::nalgebra::{self, DMatrix, Matrix2};
use ep_core::prelude::*;
use ep_systems::HeavyTop;

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    input = [u],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
    force = [u, 0, 0],
)]
#[derive(Clone, Copy, Debug)]
struct TorquedBody {
    i1: f64,
    i2: f64,
    i3: f64,
}

/// A small deterministic normal generator (xorshift64* and Box–Muller).
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        ((r >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn run_to(top: &HeavyTop, x0: SVector<f64, 6>, t: f64) -> ep_core::ParamSensitivity<6, 8> {
    Simulation::new(top, x0)
        .method(Method::Gauss6)
        .dt(0.02)
        .t_end(t)
        .run_with_param_sensitivity::<8>()
        .unwrap()
}

#[test]
fn gauss_newton_recovers_the_inertia_from_a_noisy_record() {
    let truth = HeavyTop {
        i1: 1.0,
        i2: 1.7,
        i3: 2.4,
        ..HeavyTop::default()
    };
    let x0 = SVector::<f64, 6>::from([0.6, -0.5, 0.8, 0.2, 0.3, 0.9]);
    let sigma = 1e-4;
    let times: Vec<f64> = (1..=20).map(|k| 0.5 * k as f64).collect();
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    let data: Vec<SVector<f64, 6>> = times
        .iter()
        .map(|&t| {
            let clean = *run_to(&truth, x0, t).trajectory.last();
            clean + SVector::<f64, 6>::from_fn(|_, _| sigma * noise.normal())
        })
        .collect();

    let mut fit = HeavyTop {
        i1: 1.3,
        i2: 1.4,
        i3: 2.0,
        ..truth
    };
    let mut rms = f64::INFINITY;
    for _ in 0..12 {
        let mut normal = nalgebra::Matrix3::<f64>::zeros();
        let mut gradient = SVector::<f64, 3>::zeros();
        let mut squares = 0.0;
        for (&t, d) in times.iter().zip(&data) {
            let s = run_to(&fit, x0, t);
            let r = s.trajectory.last() - d;
            // The inertias are the first three fields.
            let jac = s.dx_dp.fixed_columns::<3>(0);
            normal += jac.transpose() * jac;
            gradient += jac.transpose() * r;
            squares += r.norm_squared();
        }
        rms = (squares / (6 * times.len()) as f64).sqrt();
        let step = normal.lu().solve(&(-gradient)).unwrap();
        fit.i1 += step[0];
        fit.i2 += step[1];
        fit.i3 += step[2];
        if step.amax() < 1e-9 {
            break;
        }
    }
    let err = [fit.i1 - truth.i1, fit.i2 - truth.i2, fit.i3 - truth.i3];
    assert!(
        err.iter().all(|e| e.abs() < 2e-4),
        "fitted {fit:?}, truth {truth:?}"
    );
    // At the optimum the residual is the noise: rms close to sigma.
    assert!(rms > 0.7 * sigma && rms < 1.3 * sigma, "rms {rms:e}");
}

/// The stabilizing solution of `A^T X + X A - X B R^-1 B^T X + Q = 0` by the matrix sign
/// function of the Hamiltonian `H = [[A, -B R^-1 B^T], [-Q, -A^T]]`: with `W = sign(H)`,
/// `[W12; W22 + I] X = -[W11 + I; W21]` (least squares, exact here).
fn care(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: f64) -> DMatrix<f64> {
    let n = a.nrows();
    let g = b * b.transpose() / r;
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    for _ in 0..100 {
        let next = (&z + z.clone().try_inverse().unwrap()) * 0.5;
        let change = (&next - &z).amax();
        z = next;
        if change < 1e-14 * z.amax() {
            break;
        }
    }
    let id = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &id));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &id)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let x = (lhs.transpose() * &lhs)
        .lu()
        .solve(&(lhs.transpose() * rhs))
        .unwrap();
    (&x + x.transpose()) * 0.5
}

#[test]
fn lqr_from_the_generated_jacobians_stabilizes_the_intermediate_axis() {
    let body = TorquedBody {
        i1: 1.0,
        i2: 2.0,
        i3: 3.0,
    };
    let spin = 1.0;
    let eq = SVector::<f64, 3>::new(0.0, spin, 0.0);
    let no_torque = SVector::<f64, 1>::zeros();
    assert!(
        body.rhs(0.0, &eq, &no_torque).amax() == 0.0,
        "an equilibrium"
    );
    let (full_a, full_b) = (
        body.jacobian(0.0, &eq, &no_torque),
        body.input_jacobian(0.0, &eq, &no_torque),
    );
    // `force = [u, 0, 0]`: the torque drives Pi1 alone, with unit gain.
    assert_eq!(full_b, SMatrix::<f64, 3, 1>::new(1.0, 0.0, 0.0));
    // The controllable block (Pi1, Pi3); Pi2 moves only at second order.
    let idx = [0, 2];
    let a = DMatrix::<f64>::from_fn(2, 2, |r, c| full_a[(idx[r], idx[c])]);
    let b = DMatrix::<f64>::from_fn(2, 1, |r, _| full_b[idx[r]]);
    // The open loop is a saddle: eigenvalues +-sqrt(m^2 (1/i1 - 1/i2)(1/i2 - 1/i3)).
    let growth =
        (spin * spin * (1.0 / body.i1 - 1.0 / body.i2) * (1.0 / body.i2 - 1.0 / body.i3)).sqrt();
    let open = Matrix2::new(a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]);
    assert!((open.determinant() + growth * growth).abs() < 1e-14);

    let (q, r) = (DMatrix::<f64>::identity(2, 2), 0.1);
    let x = care(&a, &b, &q, r);
    let residual = a.transpose() * &x + &x * &a - &x * &b * b.transpose() * &x / r + &q;
    assert!(residual.amax() < 1e-10, "Riccati residual {residual}");
    let k = b.transpose() * &x / r;
    let closed = &a - &b * &k;
    let closed = Matrix2::new(
        closed[(0, 0)],
        closed[(0, 1)],
        closed[(1, 0)],
        closed[(1, 1)],
    );
    // A 2x2 matrix is Hurwitz exactly when its trace is negative and its determinant positive.
    assert!(
        closed.trace() < 0.0 && closed.determinant() > 0.0,
        "{closed}"
    );

    // The gain on the full state, zero on Pi2: u = -K (x - x*).
    let gain = SMatrix::<f64, 1, 3>::new(k[(0, 0)], 0.0, k[(0, 1)]);
    let controlled = ClosedLoop::new(&body, LinearFeedback::new(gain).about(eq, no_torque));
    let uncontrolled = ClosedLoop::new(&body, move |_t: f64, _x: &SVector<f64, 3>| no_torque);
    let x0 = SVector::<f64, 3>::new(0.05, spin, -0.04);
    let settle = |field: &dyn VectorField<3>| {
        *Simulation::new(field, x0)
            .method(Method::Dop853)
            .tolerance(1e-10, 1e-12)
            .t_end(30.0)
            .run()
            .unwrap()
            .last()
    };
    let with = settle(&controlled);
    assert!(
        with[0].abs() < 1e-6 && with[2].abs() < 1e-6,
        "controlled: {with}"
    );
    assert!(with[1] > 0.9 * spin, "still spinning about axis 2: {with}");
    let without = settle(&uncontrolled);
    assert!(
        without[0].abs().max(without[2].abs()) > 0.1,
        "uncontrolled tumbles: {without}"
    );
}

/// Each declaration above is refused at run time, with the message saying why (`ep_tests::twins`;
/// the twin check of every declaration in the workspace, `declare/tape_schedule.rs`, finds
/// this one).
#[test]
fn the_controlled_declaration_here_is_refused_at_run_time() {
    // A force reading inputs makes a ControlSystem, which only a struct's generated impl
    // provides.
    let source = include_str!("sensitivity_uses.rs");
    ep_tests::twins::refused_twin(source, "TorquedBody", "ControlSystem");
}
