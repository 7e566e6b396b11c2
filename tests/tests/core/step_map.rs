//! `ep_core::StepMap`: one fixed step as a map with its derivatives. References: central
//! differences of whole steps (only the map, none of the derivative code) for `A`, `B` and
//! `P` to 1e-8, and a one-step `run_with_sensitivity` / `run_with_param_sensitivity` (the
//! step map must be exactly that run's step and tangent, bit for bit).

use ep_core::nalgebra::{SMatrix, SVector};
use ep_core::prelude::*;
use ep_core::{EulerPoincare, StepMap};
use ep_systems::HeavyTop;

/// A rigid body with three body torques, and a parameter the force reads.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    input = [u1, u2, u3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) - mg * g3,
    force = [u1 - k * w1, u2, u3 * g3],
)]
#[derive(Clone, Copy)]
struct TorquedTop {
    i1: f64,
    i2: f64,
    i3: f64,
    mg: f64,
    k: f64,
}

const X: [f64; 6] = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964];

fn worst(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn heavy_top_step_jacobians_are_central_differences_of_whole_steps() {
    let top = HeavyTop::default();
    let x = SVector::<f64, 6>::from(X);
    for method in [
        Method::Gauss6,
        Method::Gauss4,
        Method::ImplicitMidpoint,
        Method::Rk4,
    ] {
        let map = StepMap::new(&top, method, 0.05).unwrap();
        let j = map.jacobians::<8>(&x).unwrap();
        assert_eq!(j.x_next, map.step(&x).unwrap(), "{method:?}");
        let eps = 1e-6;
        for c in 0..6 {
            let mut e = SVector::<f64, 6>::zeros();
            e[c] = eps;
            let fd = (map.step(&(x + e)).unwrap() - map.step(&(x - e)).unwrap()) / (2.0 * eps);
            let err = worst(fd.as_slice(), j.a.column(c).as_slice());
            assert!(err < 1e-8, "{method:?}: A column {c}: {err:e}");
        }
        for (k, (name, value)) in top.parameters().into_iter().enumerate() {
            let step = eps * value.abs().max(1.0);
            let moved = |d: f64| {
                let mut t = top;
                t.set_parameter(name, value + d).unwrap();
                StepMap::new(&t, method, 0.05).unwrap().step(&x).unwrap()
            };
            let fd = (moved(step) - moved(-step)) / (2.0 * step);
            let err = worst(fd.as_slice(), j.p.column(k).as_slice());
            assert!(err < 1e-8, "{method:?}: P column {name}: {err:e}");
        }
    }
}

#[test]
fn a_step_map_is_a_one_step_sensitivity_run_bit_for_bit() {
    let top = HeavyTop::default();
    let x = SVector::<f64, 6>::from(X);
    let h = 0.01;
    let map = StepMap::new(&top, Method::Gauss6, h).unwrap();
    let (traj, a) = Simulation::new(&top, x)
        .method(Method::Gauss6)
        .dt(h)
        .t_end(h)
        .run_with_sensitivity()
        .unwrap();
    assert_eq!(traj.stats().steps, 1);
    let (x1, a_map) = map.derivative(&x).unwrap();
    assert_eq!(x1, *traj.last());
    assert_eq!(a_map, a);
    let run = Simulation::new(&top, x)
        .method(Method::Gauss6)
        .dt(h)
        .t_end(h)
        .run_with_param_sensitivity::<8>()
        .unwrap();
    let j = map.jacobians::<8>(&x).unwrap();
    assert_eq!(j.a, run.dx_dx0);
    assert_eq!(j.p, run.dx_dp);
    assert_eq!(j.x_next, *run.trajectory.last());
}

#[test]
fn a_controlled_step_maps_a_b_and_p_are_central_differences() {
    let sys = TorquedTop {
        i1: 1.0,
        i2: 1.5,
        i3: 2.5,
        mg: 0.7,
        k: 0.3,
    };
    let x = SVector::<f64, 6>::from(X);
    let u = SVector::<f64, 3>::new(0.2, -0.1, 0.4);
    let map = StepMap::new(&sys, Method::Gauss6, 0.05).unwrap();
    let j = map.jacobians_controlled::<3, 5>(&x, &u).unwrap();
    assert_eq!(j.x_next, map.step_controlled(&x, &u).unwrap());
    let eps = 1e-6;
    let at = |x: &SVector<f64, 6>, u: &SVector<f64, 3>| map.step_controlled(x, u).unwrap();
    for c in 0..6 {
        let mut e = SVector::<f64, 6>::zeros();
        e[c] = eps;
        let fd = (at(&(x + e), &u) - at(&(x - e), &u)) / (2.0 * eps);
        assert!(
            worst(fd.as_slice(), j.a.column(c).as_slice()) < 1e-8,
            "A {c}"
        );
    }
    for c in 0..3 {
        let mut e = SVector::<f64, 3>::zeros();
        e[c] = eps;
        let fd = (at(&x, &(u + e)) - at(&x, &(u - e))) / (2.0 * eps);
        assert!(
            worst(fd.as_slice(), j.b.column(c).as_slice()) < 1e-8,
            "B {c}"
        );
    }
    // The torque u1 acts on p1 directly: over one step dp1/du1 is about h.
    assert!((j.b[(0, 0)] - 0.05).abs() < 0.01, "{}", j.b);
    let fields: [fn(&mut TorquedTop) -> &mut f64; 5] = [
        |s| &mut s.i1,
        |s| &mut s.i2,
        |s| &mut s.i3,
        |s| &mut s.mg,
        |s| &mut s.k,
    ];
    for (k, field) in fields.iter().enumerate() {
        let moved = |d: f64| {
            let mut s = sys;
            *field(&mut s) += d;
            StepMap::new(&s, Method::Gauss6, 0.05)
                .unwrap()
                .step_controlled(&x, &u)
                .unwrap()
        };
        let fd = (moved(eps) - moved(-eps)) / (2.0 * eps);
        assert!(
            worst(fd.as_slice(), j.p.column(k).as_slice()) < 1e-8,
            "P {k}"
        );
    }
    let _: SMatrix<f64, 6, 3> = j.b;
}

#[test]
fn step_maps_refuse_adaptive_methods_and_bad_steps() {
    let top = HeavyTop::default();
    for (method, h, what) in [
        (Method::Dopri5, 0.01, "own step sizes"),
        (Method::Gauss6, 0.0, "finite and > 0"),
        (Method::Gauss6, f64::NAN, "finite and > 0"),
        (Method::Rkmk4, 0.01, "derivative"),
    ] {
        match StepMap::<_, 6>::new(&top, method, h) {
            Ok(_) => panic!("{method:?}, h = {h}: accepted"),
            Err(e) => assert!(e.to_string().contains(what), "{method:?}: {e}"),
        }
    }
}

#[test]
fn the_torqued_top_needs_its_struct_at_run_time() {
    ep_tests::twins::refused_twin(include_str!("step_map.rs"), "TorquedTop", "ControlSystem");
}
