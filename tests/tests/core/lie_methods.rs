//! The fixed-step Lie-group methods: measured orders and the Casimirs after every step.
//!
//! Orders are the base-2 logarithms of successive error ratios at `t = 10` as the step halves,
//! on the Hairer–Lubich–Wanner free rigid body (`I = (2, 1, 2/3)`, `Pi0 = (cos 1.1, 0, sin 1.1)`;
//! reference: Euler's equations in Jacobi elliptic functions, `ep_tests::elliptic`, no
//! integrator of ep) and on a free body on so(4) declared by its brackets (reference: Dop853 at
//! `rtol = 3e-15`, a different method of order 8 on the same generated field). Expected: rkmk4 4, cfree4 4,
//! crouch-grossman3 3, lie-poisson-variational 2, lie-poisson-variational4 4, each within 0.15.
//! (Rkmk45 and Rkmk853 are adaptive; their fixed-step orders are measured in ep-core's unit
//! tests, their tolerance proportionality in `lie_adaptive`.)
//!
//! Casimirs (`tr M^2`, `tr M^4` of the so(4) body from its matrix, `|Gamma|^2` and `Pi·Gamma`
//! of the heavy top) are checked on every recorded step (every step) of every coadjoint-orbit
//! method, relative to their initial values, at 1e-13.

use ep_core::prelude::*;
use ep_systems::{FreeRigidBody, HeavyTop};
use ep_tests::elliptic::FreeBodySolution;
use ep_tests::lie_algebras::{so4_casimirs, So4Body};

const T_END: f64 = 10.0;

fn hlw() -> FreeRigidBody {
    FreeRigidBody {
        i1: 2.0,
        i2: 1.0,
        i3: 2.0 / 3.0,
    }
}

fn hlw_x0() -> SVector<f64, 3> {
    SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin())
}

/// `Pi(t)` of the HLW body in closed form. [`FreeBodySolution`] wants `I1 < I2 < I3`: the axes
/// are relabelled `(1, 2, 3) -> (3, 2, 1)`, an odd permutation that reverses time in
/// `Pi' = Pi × Omega`, so the relabelled solution is evaluated at `-t`.
fn hlw_exact(t: f64) -> SVector<f64, 3> {
    let p0 = hlw_x0();
    let solution = FreeBodySolution::new([2.0 / 3.0, 1.0, 2.0], [p0[2], p0[1], p0[0]]);
    let p = solution.pi(-t);
    SVector::<f64, 3>::new(p[2], p[1], p[0])
}

fn so4_x0() -> SVector<f64, 6> {
    SVector::<f64, 6>::from([0.9, -0.4, 0.7, -1.1, 0.5, 0.3])
}

fn top_x0() -> SVector<f64, 6> {
    SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964])
}

fn fixed<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    h: f64,
    t_end: f64,
) -> SVector<f64, N> {
    *Simulation::new(sys, x0)
        .method(method)
        .dt(h)
        .t_end(t_end)
        .record_every(usize::MAX)
        .run()
        .unwrap()
        .last()
}

fn dop853_reference<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    t_end: f64,
) -> SVector<f64, N> {
    *Simulation::new(sys, x0)
        .method(Method::Dop853)
        .tolerance(3e-15, 1e-17)
        .t_end(t_end)
        .record_every(usize::MAX)
        .run()
        .unwrap()
        .last()
}

/// The methods, their expected orders and the steps that halve within their asymptotic range
/// (above round-off, below where the leading term stops dominating).
const CASES: [(Method, f64, [f64; 3]); 5] = [
    (Method::Rkmk4, 4.0, [0.1, 0.05, 0.025]),
    (Method::Cfree4, 4.0, [0.1, 0.05, 0.025]),
    (Method::CrouchGrossman3, 3.0, [0.1, 0.05, 0.025]),
    (Method::LiePoissonVariational, 2.0, [0.1, 0.05, 0.025]),
    (Method::LiePoissonVariational4, 4.0, [0.1, 0.05, 0.025]),
];

fn check_orders(what: &str, method: Method, expected: f64, errors: &[f64]) {
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("{what} {method}: errors {errors:.3?}, orders {orders:.3?}");
    for p in orders {
        assert!(
            (p - expected).abs() <= 0.15,
            "{what} {method}: observed order {p:.3}, expected {expected} ({errors:.3?})"
        );
    }
}

#[test]
fn orders_on_the_hlw_body() {
    let body = hlw();
    let exact = hlw_exact(T_END);
    for (method, expected, steps) in CASES {
        let errors: Vec<f64> = steps
            .iter()
            .map(|&h| (fixed(&body, hlw_x0(), method, h, T_END) - exact).amax())
            .collect();
        check_orders("HLW body", method, expected, &errors);
    }
}

/// On so(4) the fourth-order explicit methods approach their order from above (rkmk4 4.59,
/// 4.43, 4.27, 4.16 from h = 0.1 down), so they are measured at smaller steps; rkmk4 by the one
/// ratio at h = 0.00625, 0.003125 (4.09): at h = 0.0015625 its error, 2e-13 over 6400 steps,
/// is round-off.
#[test]
fn orders_on_an_so4_body() {
    let body = So4Body::default();
    let exact = dop853_reference(&body, so4_x0(), T_END);
    for (method, expected, steps) in CASES {
        let steps: Vec<f64> = match method {
            Method::Rkmk4 => vec![0.00625, 0.003125],
            Method::Cfree4 => vec![0.025, 0.0125, 0.00625],
            _ => steps.to_vec(),
        };
        let errors: Vec<f64> = steps
            .iter()
            .map(|&h| (fixed(&body, so4_x0(), method, h, T_END) - exact).amax())
            .collect();
        check_orders("so(4) body", method, expected, &errors);
    }
}

/// The variational methods with advected quantities (the half kicks around the variational
/// step) keep their orders 2 and 4 on the heavy top (reference: Dop853 at rtol 1e-14).
#[test]
fn variational_orders_with_advected_quantities() {
    let top = HeavyTop::default();
    let exact = dop853_reference(&top, top_x0(), T_END);
    for (method, expected) in [
        (Method::LiePoissonVariational, 2.0),
        (Method::LiePoissonVariational4, 4.0),
    ] {
        let errors: Vec<f64> = [0.05, 0.025, 0.0125]
            .iter()
            .map(|&h| (fixed(&top, top_x0(), method, h, T_END) - exact).amax())
            .collect();
        check_orders("heavy top", method, expected, &errors);
    }
}

/// Every method that steps on the coadjoint orbit, with its setting for the Casimir runs.
fn orbit_runs() -> Vec<(Method, f64)> {
    Method::ALL
        .into_iter()
        .filter(|m| m.steps_on_coadjoint_orbit())
        .map(|m| (m, if m.is_adaptive() { 1e-8 } else { 0.05 }))
        .collect()
}

/// The worst relative change of `casimirs` over every recorded state of a run.
fn worst_casimir_drift<S: LiePoisson<N>, const N: usize, const C: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    method: Method,
    setting: f64,
    t_end: f64,
    record_every: usize,
    casimirs: impl Fn(&SVector<f64, N>) -> [f64; C],
) -> (f64, usize) {
    let sim = Simulation::new(sys, x0)
        .method(method)
        .t_end(t_end)
        .record_every(record_every);
    let sim = if method.is_adaptive() {
        sim.tolerance(setting, setting * 1e-2)
    } else {
        sim.dt(setting)
    };
    let traj = sim.run().unwrap();
    let c0 = casimirs(&x0);
    let worst = traj
        .states()
        .iter()
        .flat_map(|x| {
            let c = casimirs(x);
            (0..C).map(move |i| ((c[i] - c0[i]) / c0[i]).abs())
        })
        .fold(0.0, f64::max);
    (worst, traj.stats().steps)
}

fn top_casimirs(x: &SVector<f64, 6>) -> [f64; 2] {
    let (pi, gamma) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    [gamma.norm_squared(), pi.dot(&gamma)]
}

#[test]
fn casimirs_after_every_step_of_every_orbit_method() {
    let body = So4Body::default();
    let top = HeavyTop::default();
    for (method, setting) in orbit_runs() {
        let (so4, n1) =
            worst_casimir_drift(&body, so4_x0(), method, setting, 20.0, 1, so4_casimirs);
        let (heavy, n2) =
            worst_casimir_drift(&top, top_x0(), method, setting, 20.0, 1, top_casimirs);
        eprintln!(
            "{method}: so(4) tr M^2, tr M^4 {so4:.1e} over {n1} steps, heavy top |Gamma|^2, \
             Pi·Gamma {heavy:.1e} over {n2} steps"
        );
        assert!(so4 <= 1e-13, "{method} so(4): {so4:e}");
        assert!(heavy <= 1e-13, "{method} heavy top: {heavy:e}");
    }
}

/// After 1e5 steps of h = 0.05 (t = 5000) both variational methods still have the Casimirs of
/// the semidirect product (heavy top) and of so(4) at round-off: 1e-13 for the order-2 method;
/// the triple jump takes three exponentials a step, and its round-off walks further (measured
/// 1.2e-13 heavy top, 3.0e-13 for tr M^4 of so(4), about sqrt(3e5) ulps), so it is held to 5e-13.
#[test]
fn variational_casimirs_after_1e5_steps() {
    let body = So4Body::default();
    let top = HeavyTop::default();
    for method in [
        Method::LiePoissonVariational,
        Method::LiePoissonVariational4,
    ] {
        let (heavy, n) =
            worst_casimir_drift(&top, top_x0(), method, 0.05, 5000.0, 1000, top_casimirs);
        let (so4, _) =
            worst_casimir_drift(&body, so4_x0(), method, 0.05, 5000.0, 1000, so4_casimirs);
        eprintln!("{method} after {n} steps: heavy top {heavy:.1e}, so(4) {so4:.1e}");
        assert_eq!(n, 100_000);
        let bound = if method == Method::LiePoissonVariational {
            1e-13
        } else {
            5e-13
        };
        assert!(heavy <= bound, "{method} heavy top: {heavy:e}");
        assert!(so4 <= bound, "{method} so(4): {so4:e}");
    }
}
