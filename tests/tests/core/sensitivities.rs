//! The generated parameter Jacobian and the run sensitivities, against independent references:
//!
//! - `param_jacobian` against central differences of the generated `rhs` in each field, on the
//!   heavy top (closed-form velocity `mu / I`, which depends on the parameters), a body whose
//!   Legendre map is solved at run time (`LinearSolve`: a product of inertia couples `w1, w2`),
//!   one solved by Newton (a quartic term), and a forced spacecraft;
//! - `run_with_sensitivity` / `run_with_param_sensitivity` against central differences of
//!   whole runs (the same method and steps from perturbed initial states and parameters), for
//!   every method; and against the closed form of the damped sphere,
//!   `Pi(T) = Pi0 e^{-k T / i}`: `dPi/dPi0 = e^{-kT/i} I`, `dPi/dk = -(T/i) Pi(T)`,
//!   `dPi/di = (k T / i^2) Pi(T)`.

use ep_core::prelude::*;
use ep_core::{EulerPoincare, LegendreInversion, ParamSensitivity};
use ep_systems::HeavyTop;

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) + i12 * w1 * w2,
)]
#[derive(Clone, Copy)]
struct CoupledBody {
    i1: f64,
    i2: f64,
    i3: f64,
    i12: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3) + q * w1.powi(4) / 4,
    force = [-k * w1, 0, 0],
)]
#[derive(Clone, Copy)]
struct StiffenedBody {
    i1: f64,
    i2: f64,
    i3: f64,
    q: f64,
    k: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [-k * w1 + p2 * p3 * g, -k * w2, tau - k * w3],
)]
#[derive(Clone, Copy)]
struct Spacecraft {
    a: f64,
    c: f64,
    k: f64,
    tau: f64,
    g: f64,
}

#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * i * (w1 * w1 + w2 * w2 + w3 * w3),
    force = [-k * w1, -k * w2, -k * w3],
)]
#[derive(Clone, Copy)]
struct DampedSphere {
    i: f64,
    k: f64,
}

fn heavy_top() -> (HeavyTop, SVector<f64, 6>) {
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 1.1, 0.2, 0.3, 0.9]);
    (HeavyTop::default(), x0)
}

/// Central differences of `rhs` in each parameter, relative step `1e-5`.
fn param_differences<S, const N: usize, const P: usize>(
    system: &S,
    x: &SVector<f64, N>,
) -> SMatrix<f64, N, P>
where
    S: EulerPoincare<N> + Clone,
{
    let params = system.parameters();
    assert_eq!(params.len(), P);
    let mut out = SMatrix::<f64, N, P>::zeros();
    for (k, &(name, value)) in params.iter().enumerate() {
        let h = 1e-5 * value.abs().max(1.0);
        let (mut plus, mut minus) = (system.clone(), system.clone());
        plus.set_parameter(name, value + h).unwrap();
        minus.set_parameter(name, value - h).unwrap();
        out.set_column(k, &((plus.rhs(x) - minus.rhs(x)) / (2.0 * h)));
    }
    out
}

fn assert_close<const R: usize, const C: usize>(
    what: &str,
    got: &SMatrix<f64, R, C>,
    reference: &SMatrix<f64, R, C>,
    tol: f64,
) {
    let scale = reference.amax().max(1.0);
    let err = (got - reference).amax();
    assert!(
        err <= tol * scale,
        "{what}: max error {err:e} (scale {scale}), got {got} reference {reference}"
    );
}

fn check_param_jacobian<S, const N: usize, const P: usize>(
    name: &str,
    system: &S,
    x: &SVector<f64, N>,
) where
    S: EulerPoincare<N> + ParamJacobian<N, P> + Clone,
{
    let exact = system.param_jacobian(x);
    let fd: SMatrix<f64, N, P> = param_differences(system, x);
    assert_close(name, &exact, &fd, 1e-8);
    assert!(exact.amax() > 0.0, "{name}: the parameters do move the rhs");
}

#[test]
fn param_jacobian_matches_central_differences() {
    let (top, x) = heavy_top();
    check_param_jacobian::<_, 6, 8>("heavy top", &top, &x);

    let coupled = CoupledBody {
        i1: 1.2,
        i2: 1.9,
        i3: 2.6,
        i12: 0.3,
    };
    assert_eq!(coupled.info().legendre, LegendreInversion::LinearSolve);
    let x3 = SVector::<f64, 3>::new(0.7, -0.4, 0.9);
    check_param_jacobian::<_, 3, 4>("coupled body (linear solve)", &coupled, &x3);

    let stiff = StiffenedBody {
        i1: 1.2,
        i2: 1.9,
        i3: 2.6,
        q: 0.8,
        k: 0.3,
    };
    assert_eq!(stiff.info().legendre, LegendreInversion::Newton);
    check_param_jacobian::<_, 3, 5>("stiffened body (Newton)", &stiff, &x3);

    let sc = Spacecraft {
        a: 2.0,
        c: 1.2,
        k: 0.25,
        tau: 0.4,
        g: 0.7,
    };
    check_param_jacobian::<_, 3, 5>("forced spacecraft", &sc, &x3);
}

/// The settings every sensitivity run below uses for `method`.
fn settings<F: VectorField<N> + ?Sized, const N: usize>(
    sim: Simulation<'_, F, N>,
    method: Method,
) -> Simulation<'_, F, N> {
    sim.method(method)
        .dt(0.02)
        .t_end(2.0)
        .tolerance(1e-12, 1e-14)
}

/// `dx(T)/dx0` from differences of whole runs (step `delta` in each component).
fn state_differences<F: VectorField<N>, const N: usize>(
    field: &F,
    x0: SVector<f64, N>,
    method: Method,
    delta: f64,
) -> SMatrix<f64, N, N> {
    let mut out = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let (mut xp, mut xm) = (x0, x0);
        xp[k] += delta;
        xm[k] -= delta;
        let run = |x| {
            *settings(Simulation::new(field, x), method)
                .run()
                .unwrap()
                .last()
        };
        out.set_column(k, &((run(xp) - run(xm)) / (2.0 * delta)));
    }
    out
}

/// `dx(T)/dp` from differences of whole runs.
fn parameter_differences<S, const N: usize, const P: usize>(
    system: &S,
    x0: SVector<f64, N>,
    method: Method,
    delta: f64,
) -> SMatrix<f64, N, P>
where
    S: EulerPoincare<N> + Clone,
{
    let mut out = SMatrix::<f64, N, P>::zeros();
    for (k, &(name, value)) in system.parameters().iter().enumerate() {
        let h = delta * value.abs().max(1.0);
        let run = |v: f64| {
            let mut s = system.clone();
            s.set_parameter(name, v).unwrap();
            *settings(Simulation::new(&s, x0), method)
                .run()
                .unwrap()
                .last()
        };
        out.set_column(k, &((run(value + h) - run(value - h)) / (2.0 * h)));
    }
    out
}

/// Fixed-step methods are differentiated exactly (their step map is smooth in x0); the
/// adaptive ones with their accepted steps held fixed, so there the reference differs by the
/// step-size choice's own dependence on x0, about the tolerance divided by the difference step.
fn tolerance_of(method: Method) -> (f64, f64) {
    if method.is_adaptive() {
        (1e-4, 1e-6)
    } else {
        (1e-6, 1e-9)
    }
}

fn check_runs<S, const N: usize, const P: usize>(name: &str, system: &S, x0: SVector<f64, N>)
where
    S: EulerPoincare<N> + ParamJacobian<N, P> + Clone,
{
    for method in Method::ALL {
        let (delta, tol) = tolerance_of(method);
        let sim = settings(Simulation::new(system, x0), method);
        if method.steps_on_coadjoint_orbit() {
            // The orbit methods' discrete maps are exponentials of the algebra's action, whose
            // derivative is not implemented: refused with a reason, never a wrong matrix.
            let err = sim.run_with_sensitivity().unwrap_err();
            assert!(
                matches!(err, ep_core::Error::InvalidSetting { name: "method", .. }),
                "{name} {method}: {err}"
            );
            continue;
        }
        let (traj, dx_dx0) = sim.run_with_sensitivity().unwrap();
        let plain = sim.run().unwrap();
        assert_eq!(
            traj.states(),
            plain.states(),
            "{name} {method}: same trajectory"
        );
        let reference = state_differences(system, x0, method, delta);
        assert_close(&format!("{name} {method} dx/dx0"), &dx_dx0, &reference, tol);

        let ParamSensitivity {
            dx_dx0: again,
            dx_dp,
            ..
        } = sim.run_with_param_sensitivity::<P>().unwrap();
        assert_eq!(again, dx_dx0, "{name} {method}: the same state sensitivity");
        let reference = parameter_differences::<S, N, P>(system, x0, method, delta);
        assert_close(&format!("{name} {method} dx/dp"), &dx_dp, &reference, tol);
    }
}

#[test]
fn heavy_top_sensitivities_match_differences_of_whole_runs() {
    let (top, x0) = heavy_top();
    check_runs::<_, 6, 8>("heavy top", &top, x0);
}

#[test]
fn forced_and_implicit_sensitivities_match_differences_of_whole_runs() {
    let x0 = SVector::<f64, 3>::new(0.7, -0.4, 0.9);
    let sc = Spacecraft {
        a: 2.0,
        c: 1.2,
        k: 0.25,
        tau: 0.4,
        g: 0.7,
    };
    check_runs::<_, 3, 5>("forced spacecraft", &sc, x0);
    let coupled = CoupledBody {
        i1: 1.2,
        i2: 1.9,
        i3: 2.6,
        i12: 0.3,
    };
    check_runs::<_, 3, 4>("coupled body", &coupled, x0);
}

#[test]
fn damped_sphere_sensitivities_match_the_closed_form() {
    let body = DampedSphere { i: 2.0, k: 0.3 };
    let x0 = SVector::<f64, 3>::new(0.4, -0.7, 1.1);
    let t = 2.0;
    let decay = (-body.k * t / body.i).exp();
    let end = x0 * decay;
    for method in [Method::Gauss6, Method::Gauss4, Method::Dop853] {
        let s = settings(Simulation::new(&body, x0), method)
            .run_with_param_sensitivity::<2>()
            .unwrap();
        assert_close(
            &format!("{method} dx/dx0"),
            &s.dx_dx0,
            &(SMatrix::<f64, 3, 3>::identity() * decay),
            1e-10,
        );
        let mut dx_dp = SMatrix::<f64, 3, 2>::zeros();
        dx_dp.set_column(0, &(end * (body.k * t / (body.i * body.i))));
        dx_dp.set_column(1, &(end * (-t / body.i)));
        assert_close(&format!("{method} dx/dp"), &s.dx_dp, &dx_dp, 1e-10);
    }
}

/// Each declaration above, declared at run time from its own text, computes what its generated
/// code computes, bit for bit, with the same metadata (`ep_tests::twins`; the twin check of
/// every declaration in the workspace, `declare/tape_schedule.rs`, finds this one).
#[test]
fn the_declarations_here_are_their_declared_twins() {
    let source = include_str!("sensitivities.rs");
    let coupled = CoupledBody {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        i12: 0.3,
    };
    ep_tests::twins::regular_twin(source, "CoupledBody", &coupled);
    let stiff = StiffenedBody {
        i1: 1.0,
        i2: 1.7,
        i3: 2.3,
        q: 0.4,
        k: 0.2,
    };
    ep_tests::twins::regular_twin(source, "StiffenedBody", &stiff);
    let sc = Spacecraft {
        a: 1.2,
        c: 2.0,
        k: 0.1,
        tau: 0.3,
        g: 0.05,
    };
    ep_tests::twins::regular_twin(source, "Spacecraft", &sc);
    ep_tests::twins::regular_twin(source, "DampedSphere", &DampedSphere { i: 1.3, k: 0.2 });
}
