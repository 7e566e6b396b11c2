//! `Method::LiePoissonVariational`, the discrete Euler–Poincaré integrator with the exponential
//! retraction: a Poisson map on the coadjoint orbit of order 2.
//!
//! The Poisson tensor `B(x)_pq = sum_r c_pq^r x_r` of so(5) is computed here from commutators of
//! the 5x5 matrices `E_ab`, not from ep; the Casimirs `tr M^2`, `tr M^4` from the matrix `M`.
//! References for the order: Dop853 at `rtol = 1e-13`.

use ep_core::nalgebra::SMatrix;
use ep_core::prelude::*;
use ep_systems::{FreeRigidBody, HeavyTop};
use ep_tests::lie_algebras::{so5_matrix, So5Body};

fn one_run<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    h: f64,
    t_end: f64,
    every: usize,
) -> Trajectory<N> {
    Simulation::new(sys, x0)
        .method(method)
        .dt(h)
        .t_end(t_end)
        .record_every(every)
        .run()
        .unwrap()
}

fn so5_state() -> SVector<f64, 10> {
    let x = SVector::<f64, 10>::from([0.9, -0.4, 0.7, 0.2, -1.1, 0.5, 0.3, -0.8, 0.6, 1.0]);
    x * (3.0 / x.norm())
}

/// so(5)'s Poisson tensor from the matrices: `[E_p, E_q] = sum_r c_pq^r E_r`, with
/// `c_pq^r = <[E_p, E_q], E_r> / 2` (Frobenius product; `<E_ab, E_cd> = 2 delta`).
fn so5_poisson_tensor(x: &SVector<f64, 10>) -> SMatrix<f64, 10, 10> {
    let basis: Vec<SMatrix<f64, 5, 5>> = (0..10)
        .map(|p| {
            let mut e = SVector::<f64, 10>::zeros();
            e[p] = 1.0;
            so5_matrix(&e)
        })
        .collect();
    SMatrix::<f64, 10, 10>::from_fn(|p, q| {
        let c = basis[p] * basis[q] - basis[q] * basis[p];
        (0..10)
            .map(|r| c.component_mul(&basis[r]).sum() / 2.0 * x[r])
            .sum()
    })
}

#[test]
fn so5_casimirs_are_kept_to_round_off() {
    let body = So5Body::default();
    let traj = one_run(
        &body,
        so5_state(),
        Method::LiePoissonVariational,
        0.2,
        50.0,
        5,
    );
    for (name, power) in [("tr M^2", 2), ("tr M^4", 4)] {
        let c = |x: &SVector<f64, 10>| so5_matrix(x).pow(power).trace();
        let c0 = c(&so5_state());
        let worst = traj
            .states()
            .iter()
            .map(|x| ((c(x) - c0) / c0).abs())
            .fold(0.0, f64::max);
        eprintln!("lie-poisson-variational so(5) {name}: {worst:.2e}");
        assert!(worst < 1e-13, "{name}: {worst:e}");
    }
}

#[test]
fn order_is_two() {
    let body = So5Body::default();
    let x0 = so5_state();
    let exact = *Simulation::new(&body, x0)
        .method(Method::Dop853)
        .tolerance(1e-13, 1e-15)
        .t_end(5.0)
        .run()
        .unwrap()
        .last();
    let errors: Vec<f64> = [0.05, 0.025, 0.0125]
        .iter()
        .map(|&h| {
            let traj = one_run(&body, x0, Method::LiePoissonVariational, h, 5.0, usize::MAX);
            (traj.last() - exact).norm()
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("lie-poisson-variational so(5): errors {errors:?}, orders {orders:.3?}");
    for p in orders {
        assert!((1.85..2.2).contains(&p), "observed order {p}");
    }
}

/// The one-step map `Phi` is Poisson: `D Phi(x) B(x) D Phi(x)^T = B(Phi(x))`, with `D Phi` by
/// central differences (error ~1e-9 here). Rkmk4 keeps the orbit but is not Poisson: the same
/// defect is of the size of its local error, which shows that the check can fail.
#[test]
fn the_step_is_a_poisson_map_and_rkmk4_is_not() {
    let body = So5Body::default();
    let x = so5_state();
    let h = 0.2;
    let defect = |method: Method| {
        let step = |y: SVector<f64, 10>| *one_run(&body, y, method, h, h, 1).last();
        let delta = 1e-5;
        let mut d = SMatrix::<f64, 10, 10>::zeros();
        for k in 0..10 {
            let mut e = SVector::<f64, 10>::zeros();
            e[k] = delta;
            d.set_column(k, &((step(x + e) - step(x - e)) / (2.0 * delta)));
        }
        let lhs = d * so5_poisson_tensor(&x) * d.transpose();
        (lhs - so5_poisson_tensor(&step(x))).amax()
    };
    let (variational, rkmk) = (defect(Method::LiePoissonVariational), defect(Method::Rkmk4));
    eprintln!(
        "Poisson defect at h = {h}: lie-poisson-variational {variational:.2e}, rkmk4 {rkmk:.2e}"
    );
    assert!(variational < 1e-7, "{variational:e}");
    assert!(rkmk > 100.0 * variational, "{rkmk:e} vs {variational:e}");
}

/// Bounded energy error: over t = 1000 on the HLW rigid body at h = 0.1 the worst energy error
/// is no larger than over the first 100 (no drift), and small.
#[test]
fn energy_error_stays_bounded() {
    let body = FreeRigidBody::default();
    let x0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
    let e0 = body.energy(&x0);
    let traj = one_run(&body, x0, Method::LiePoissonVariational, 0.1, 1000.0, 1);
    let worst_until = |t_max: f64| {
        traj.times()
            .iter()
            .zip(traj.states())
            .filter(|(t, _)| **t <= t_max)
            .map(|(_, x)| ((body.energy(x) - e0) / e0).abs())
            .fold(0.0, f64::max)
    };
    let (early, all) = (worst_until(100.0), worst_until(1000.0));
    eprintln!("lie-poisson-variational energy: t <= 100 {early:.2e}, t <= 1000 {all:.2e}");
    assert!(all < 1.2 * early && all < 1e-2, "{early:e} {all:e}");
}

/// With advected quantities the method runs (half kicks of the potential around the
/// variational step; `lie_variational_advected` and `lie_methods` test it) and keeps the
/// semidirect product's Casimirs; only a Lagrangian coupling velocity and advected quantities is
/// refused.
#[test]
fn advected_quantities_run_on_the_orbit() {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let traj = Simulation::new(&top, x0)
        .method(Method::LiePoissonVariational)
        .dt(0.1)
        .t_end(1.0)
        .run()
        .unwrap();
    let (c0, c1) = (top.conserved(&x0), top.conserved(traj.last()));
    assert!((c0[0] - c1[0]).abs() < 1e-14 && (c0[1] - c1[1]).abs() < 1e-14);
}
