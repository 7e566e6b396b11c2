//! A declaration runs at its run-time dimension (`Dyn`) through the same generic integrators a
//! compiled system runs at `Const<N>`: the heavy top declared from ep-systems' own text against
//! the compiled `HeavyTop` (the reference: the macro's generated code, an independent path to
//! the same operations), every method, events, dense output, `dx/dx0` and the stability
//! spectrum, **bit for bit** — the tapes give the compiled code's values bit for bit
//! (`tape_schedule.rs`) and the integrators do the same arithmetic at every dimension.

use std::collections::BTreeMap;

use ep_core::dim::Dyn;
use ep_core::nalgebra::{DVector, SVector};
use ep_core::prelude::*;
use ep_core::stability;
use ep_core::{EulerPoincare, Event, EventOf, SimulationOf};
use ep_declare::{declare, DeclaredSystem};
use ep_systems::HeavyTop;
use ep_tests::declarations::attribute_of;

fn declared_top(top: &HeavyTop) -> DeclaredSystem {
    let text = attribute_of(
        include_str!("../../../ep-systems/src/tops/heavy.rs"),
        "HeavyTop",
    )
    .expect("HeavyTop's declaration");
    let params: BTreeMap<String, f64> = top
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    DeclaredSystem::new(&declare(&text, &params).expect("declares")).expect("regular")
}

const X0: [f64; 6] = [0.4, -0.3, 2.0, 0.1, 0.2, 0.974_679_434_480_896_4];

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn every_method_runs_a_declaration_at_dyn_bit_for_bit_like_the_compiled_system() {
    let top = HeavyTop::default();
    let tape = declared_top(&top);
    let (xs, xd) = (SVector::<f64, 6>::from(X0), DVector::from_column_slice(&X0));
    for method in [
        Method::Rk4,
        Method::Dopri5,
        Method::Dop853,
        Method::ImplicitMidpoint,
        Method::Gauss4,
        Method::Gauss6,
        Method::Rkmk4,
    ] {
        let a = Simulation::new(&top, xs)
            .method(method)
            .dt(0.01)
            .t_end(2.0)
            .tolerance(1e-10, 1e-12)
            .run()
            .expect("compiled run");
        let b = SimulationOf::new(&tape, xd.clone())
            .method(method)
            .dt(0.01)
            .t_end(2.0)
            .tolerance(1e-10, 1e-12)
            .run()
            .expect("declared run");
        assert_eq!(a.len(), b.len(), "{method}: recorded states");
        assert_eq!(a.times(), b.times(), "{method}: times");
        for (p, q) in a.states().iter().zip(b.states()) {
            assert_eq!(bits(p.as_slice()), bits(q.as_slice()), "{method}: states");
        }
        let (sa, sb) = (a.stats(), b.stats());
        assert_eq!(
            (
                sa.steps,
                sa.evaluations,
                sa.rejections,
                sa.newton_iterations
            ),
            (
                sb.steps,
                sb.evaluations,
                sb.rejections,
                sb.newton_iterations
            ),
            "{method}: stats"
        );
    }
}

#[test]
fn events_dense_output_sensitivity_and_stability_at_dyn_equal_the_compiled_ones() {
    let top = HeavyTop::default();
    let tape = declared_top(&top);
    let (xs, xd) = (SVector::<f64, 6>::from(X0), DVector::from_column_slice(&X0));
    for method in [Method::Dop853, Method::Gauss6] {
        let a = Simulation::new(&top, xs)
            .method(method)
            .dt(0.01)
            .t_end(10.0)
            .dense_output(true)
            .event(Event::new("p1", |_t, x: &SVector<f64, 6>| x[0]))
            .run()
            .expect("compiled run");
        let b = SimulationOf::new(&tape, xd.clone())
            .method(method)
            .dt(0.01)
            .t_end(10.0)
            .dense_output(true)
            .event(EventOf::<Dyn>::new("p1", |_t, x: &DVector<f64>| x[0]))
            .run()
            .expect("declared run");
        assert!(!a.events().is_empty(), "{method}: p1 changes sign");
        assert_eq!(a.events().len(), b.events().len(), "{method}: hits");
        for (p, q) in a.events().iter().zip(b.events()) {
            assert_eq!(p.t.to_bits(), q.t.to_bits(), "{method}: hit time");
            assert_eq!(
                bits(p.x.as_slice()),
                bits(q.x.as_slice()),
                "{method}: hit state"
            );
        }
        for t in [0.123, 4.5, 9.99] {
            let (p, q) = (a.at(t).expect("in range"), b.at(t).expect("in range"));
            assert_eq!(bits(p.as_slice()), bits(q.as_slice()), "{method}: at({t})");
        }
        let (ta, phi_a) = Simulation::new(&top, xs)
            .method(method)
            .dt(0.01)
            .t_end(1.0)
            .run_with_sensitivity()
            .expect("compiled tangent");
        let (tb, phi_b) = SimulationOf::new(&tape, xd.clone())
            .method(method)
            .dt(0.01)
            .t_end(1.0)
            .run_with_sensitivity()
            .expect("declared tangent");
        assert_eq!(bits(ta.last().as_slice()), bits(tb.last().as_slice()));
        assert_eq!(
            bits(phi_a.as_slice()),
            bits(phi_b.as_slice()),
            "{method}: dx/dx0"
        );
    }
    // The sleeping top (spin about the vertical, gravity along it) is an equilibrium.
    let sleeping = [0.0, 0.0, 3.0, 0.0, 0.0, 1.0];
    let top = HeavyTop {
        chi1: 0.0,
        chi2: 0.0,
        ..HeavyTop::default()
    };
    let tape = declared_top(&top);
    let a = stability::spectrum(&top, &SVector::<f64, 6>::from(sleeping)).expect("equilibrium");
    let b = stability::field_spectrum(&tape, 0.0, &DVector::from_column_slice(&sleeping))
        .expect("equilibrium");
    assert_eq!(a, b);
}
