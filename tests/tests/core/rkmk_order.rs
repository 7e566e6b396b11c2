//! `Method::Rkmk4` is of order 4, and the coadjoint update has the sign of the exact flow.
//!
//! References are independent paths through the code: Dop853 at `rtol = 1e-13` (a different
//! method, of order 8, on the same generated right-hand side). Observed orders are the base-2
//! logarithms of successive error ratios at `h, h/2, h/4`.

use ep_core::prelude::*;
use ep_systems::{HeavyTop, Kirchhoff};
use ep_tests::lie_algebras::So5Body;

fn reference<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    t_end: f64,
) -> SVector<f64, N> {
    *Simulation::new(sys, x0)
        .method(Method::Dop853)
        .tolerance(1e-13, 1e-15)
        .t_end(t_end)
        .run()
        .unwrap()
        .last()
}

fn rkmk4<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    h: f64,
    t_end: f64,
) -> SVector<f64, N> {
    *Simulation::new(sys, x0)
        .method(Method::Rkmk4)
        .dt(h)
        .t_end(t_end)
        .record_every(usize::MAX)
        .run()
        .unwrap()
        .last()
}

/// `[1.234e-5, ..]`, for messages.
fn sci(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", parts.join(", "))
}

/// log2 of the ratios of successive errors as `h` halves.
fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn assert_order_four(what: &str, errors: &[f64]) {
    let orders = observed_orders(errors);
    eprintln!(
        "{what}: errors {}, observed orders {orders:.3?}",
        sci(errors)
    );
    for p in orders {
        assert!(
            (3.7..4.4).contains(&p),
            "{what}: observed order {p} ({})",
            sci(errors)
        );
    }
}

const STEPS: [f64; 3] = [0.1, 0.05, 0.025];

#[test]
fn state_error_is_fourth_order() {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let exact = reference(&top, x0, 5.0);
    let errors: Vec<f64> = STEPS
        .iter()
        .map(|&h| (rkmk4(&top, x0, h, 5.0) - exact).norm())
        .collect();
    assert_order_four("heavy top state", &errors);

    let body = So5Body::default();
    let x0 = SVector::<f64, 10>::from([0.9, -0.4, 0.7, 0.2, -1.1, 0.5, 0.3, -0.8, 0.6, 1.0]);
    let exact = reference(&body, x0, 5.0);
    let errors: Vec<f64> = STEPS
        .iter()
        .map(|&h| (rkmk4(&body, x0, h, 5.0) - exact).norm())
        .collect();
    assert_order_four("so(5) state", &errors);
}

/// The largest energy error over a run of `rkmk4` with step `h` to `t_end`.
fn worst_energy_error<S: LiePoisson<N>, const N: usize>(
    sys: &S,
    x0: SVector<f64, N>,
    h: f64,
    t_end: f64,
) -> f64 {
    let e0 = sys.energy(&x0);
    Simulation::new(sys, x0)
        .method(Method::Rkmk4)
        .dt(h)
        .t_end(t_end)
        .run()
        .unwrap()
        .states()
        .iter()
        .map(|x| (sys.energy(x) - e0).abs())
        .fold(0.0, f64::max)
}

/// The energy is not kept exactly (only the Casimirs are): its largest error over the run is of
/// the method's order.
#[test]
fn energy_error_is_fourth_order() {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let errors: Vec<f64> = STEPS
        .iter()
        .map(|&h| worst_energy_error(&top, x0, h, 10.0))
        .collect();
    assert_order_four("heavy top energy", &errors);

    let body = Kirchhoff::default();
    let x0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
    let errors: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| worst_energy_error(&body, x0, h, 10.0))
        .collect();
    assert_order_four("kirchhoff energy", &errors);
}

/// One small step against the exact flow: the coadjoint update and the advected update have the
/// sign of the flow. With `exp(-Theta)` instead of `exp(Theta)` the step would go backwards, an
/// error of twice the displacement `|x(h) - x0| ~ h |f|`; the local error of an order-4 method is
/// `O(h^5)`, so at `h = 1e-2` it is below `1e-7` of the displacement.
#[test]
fn one_step_follows_the_exact_flow() {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let body = So5Body::default();
    let y0 = SVector::<f64, 10>::from([0.9, -0.4, 0.7, 0.2, -1.1, 0.5, 0.3, -0.8, 0.6, 1.0]);
    let h = 1e-2;
    let (exact, step) = (reference(&top, x0, h), rkmk4(&top, x0, h, h));
    let moved = (exact - x0).norm();
    // Both the momentum and the advected Gamma move.
    assert!((exact - x0).fixed_rows::<3>(3).norm() > 1e-4 * moved);
    let ratio = (step - exact).norm() / moved;
    eprintln!("heavy top: displacement {moved:.2e}, relative local error {ratio:.2e}");
    assert!(ratio < 1e-7, "{ratio:e}");
    let (exact, step) = (reference(&body, y0, h), rkmk4(&body, y0, h, h));
    let ratio = (step - exact).norm() / (exact - y0).norm();
    eprintln!("so(5): relative local error {ratio:.2e}");
    assert!(ratio < 1e-7, "{ratio:e}");
}
