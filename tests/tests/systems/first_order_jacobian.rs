//! The exact Jacobian of first-order flows (`FirstOrderFlow::exact_jacobian`, from the generated
//! `FirstOrder::partial_derivatives` and the implicit-function theorem on `K(a) xi = b(a)`)
//! against central finite differences of the flow's own `derivative`, for the free and the
//! fully reduced charged spinning particle at random states on the constraint; the generated
//! partial derivatives against central differences of the generated `constraint` and
//! `advection`; a Gauss6 run of the reduced particle that forms no finite-difference
//! Jacobian and reproduces the finite-difference run to round-off; and no heap allocation in
//! the flow's `derivative` and `exact_jacobian`.
//!
//! The reference is independent of the symbolic derivatives: central differences of functions
//! that never use them, with step `1e-5` (truncation error `~h^2 |f'''|`, about 1e-10 here,
//! round-off `~eps / h`, about 1e-11).

use ep_core::nalgebra::{Matrix4, SMatrix, SVector, Vector4};
use ep_core::prelude::*;
use ep_core::self_test::SplitMix;
use ep_core::{first_order, FirstOrder, FirstOrderFlow, SystemInfo};
use ep_systems::relativistic::spinning::{field_tensor, ReducedFlow};
use ep_systems::{FreeSpinningParticle, ReducedChargedParticle};
use ep_tests::alloc_count::allocations_during;

/// Central-difference step.
const STEP: f64 = 1e-5;

/// A system's `FirstOrder` impl without its partial derivatives (the trait's default `None`):
/// what a hand-written impl gets, and the finite-difference path the integrators took before.
struct WithoutPartials<S>(S);

impl<S: FirstOrder<A, D>, const A: usize, const D: usize> FirstOrder<A, D> for WithoutPartials<S> {
    fn constraint(&self, a: &SVector<f64, A>) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
        self.0.constraint(a)
    }
    fn momentum(&self, a: &SVector<f64, A>) -> SVector<f64, D> {
        self.0.momentum(a)
    }
    fn advection(&self, a: &SVector<f64, A>, xi: &SVector<f64, D>) -> SVector<f64, A> {
        self.0.advection(a, xi)
    }
    fn gauge(&self) -> &'static [(usize, f64)] {
        self.0.gauge()
    }
    fn info(&self) -> &'static SystemInfo {
        self.0.info()
    }
    fn equations_latex(&self) -> &'static str {
        self.0.equations_latex()
    }
}

/// A Lorentz transformation in closed form (independent of ep's exponentials): a boost of
/// rapidity `r` along `n`, then a rotation by `theta` about the unit axis `u` (Rodrigues).
fn frame(r: f64, n: [f64; 3], theta: f64, u: [f64; 3]) -> Matrix4<f64> {
    let unit = |v: [f64; 3]| {
        let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / s, v[1] / s, v[2] / s]
    };
    let (n, u) = (unit(n), unit(u));
    let (ch, sh) = (r.cosh(), r.sinh());
    let mut boost = Matrix4::identity();
    boost[(0, 0)] = ch;
    for i in 0..3 {
        boost[(0, i + 1)] = sh * n[i];
        boost[(i + 1, 0)] = sh * n[i];
        for j in 0..3 {
            boost[(i + 1, j + 1)] += (ch - 1.0) * n[i] * n[j];
        }
    }
    let (c, s) = (theta.cos(), theta.sin());
    let cross = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
    let mut rot = Matrix4::identity();
    for i in 0..3 {
        for j in 0..3 {
            let delta = if i == j { 1.0 } else { 0.0 };
            rot[(i + 1, j + 1)] = c * delta + s * cross[i][j] + (1.0 - c) * u[i] * u[j];
        }
    }
    boost * rot
}

fn random_frame(rng: &mut SplitMix) -> Matrix4<f64> {
    let mut v = || [0; 3].map(|_| rng.uniform(-1.0, 1.0));
    let (n, u) = (v(), v());
    frame(rng.uniform(0.0, 1.2), n, rng.uniform(-3.0, 3.0), u)
}

fn random_vector<const K: usize>(rng: &mut SplitMix, scale: f64) -> [f64; K] {
    [0; K].map(|_| rng.uniform(-scale, scale))
}

/// `d derivative / dx` by central differences with step `STEP * max(1, |x_k|)`.
fn central_jacobian<F: VectorField<N>, const N: usize>(
    field: &F,
    x: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = STEP * x[k].abs().max(1.0);
        let (mut xp, mut xm) = (*x, *x);
        xp[k] += h;
        xm[k] -= h;
        let col = (field.derivative(0.0, &xp) - field.derivative(0.0, &xm)) / (xp[k] - xm[k]);
        assert!(
            col.iter().all(|v| v.is_finite()),
            "the perturbed states stay on the solvable constraint"
        );
        j.set_column(k, &col);
    }
    j
}

/// The largest entry of `exact - reference`, relative to the largest entry of `reference`.
fn relative_error<const R: usize, const C: usize>(
    exact: &SMatrix<f64, R, C>,
    reference: &SMatrix<f64, R, C>,
) -> f64 {
    (exact - reference).amax() / reference.amax().max(1.0)
}

fn reduced_particles() -> [ReducedChargedParticle; 2] {
    [
        ReducedChargedParticle::default(),
        ReducedChargedParticle {
            m: 1.7,
            lambda: 0.3,
            e: -0.8,
            g_factor: 2.0023,
        },
    ]
}

/// A state of the reduced particle on the constraint: `a = g^-1.(F, c)` for a random uniform
/// field, frame and position (built by `ReducedFlow::initial_state`, which checks the solve).
fn reduced_state(flow: &ReducedFlow, rng: &mut SplitMix) -> SVector<f64, 35> {
    let f = field_tensor(random_vector(rng, 0.3), random_vector(rng, 0.3));
    let l = random_frame(rng);
    let z = Vector4::from(random_vector::<4>(rng, 1.0));
    flow.initial_state(&f, &l, &z).expect("a solvable state")
}

#[test]
fn free_particle_jacobian_matches_central_differences() {
    let particle = FreeSpinningParticle {
        m: 1.3,
        lambda: 0.7,
    };
    let flow = FirstOrderFlow::<_, 0, 10, 5, 25>::new(&particle).unwrap();
    let mut rng = SplitMix::new(11);
    let mut worst = 0.0f64;
    for _ in 0..10 {
        let l = random_frame(&mut rng);
        let z = Vector4::from(random_vector::<4>(&mut rng, 2.0));
        let mut g = SMatrix::<f64, 5, 5>::identity();
        g.fixed_view_mut::<4, 4>(0, 0).copy_from(&l);
        g.fixed_view_mut::<4, 1>(0, 4).copy_from(&z);
        let x = flow.join(&SVector::<f64, 0>::zeros(), &g);
        let exact = flow
            .exact_jacobian(0.0, &x)
            .expect("generated systems have one");
        let reference = central_jacobian(&flow, &x);
        assert!(reference.amax() > 0.5, "the field depends on g");
        let err = relative_error(&exact, &reference);
        assert!(err < 1e-7, "relative error {err:e}");
        worst = worst.max(err);
    }
    println!("largest relative error {worst:e}");
}

#[test]
fn reduced_particle_jacobian_matches_central_differences() {
    let mut rng = SplitMix::new(5);
    let mut worst = 0.0f64;
    for particle in reduced_particles() {
        let flow = ReducedFlow::new(&particle).unwrap();
        for _ in 0..8 {
            let x = reduced_state(&flow, &mut rng);
            let exact = flow
                .exact_jacobian(0.0, &x)
                .expect("forwarded from the flow");
            let reference = central_jacobian(&flow, &x);
            // Both blocks that go through dxi/da are exercised.
            let da_da = reference.fixed_view::<10, 10>(0, 0).amax();
            let dg_da = reference.fixed_view::<25, 10>(10, 0).amax();
            assert!(
                da_da > 1e-3 && dg_da > 1e-3,
                "the a-blocks are nonzero: {da_da:e}, {dg_da:e}"
            );
            let err = relative_error(&exact, &reference);
            assert!(err < 1e-7, "relative error {err:e}");
            worst = worst.max(err);
            // The field does not depend on g through a or xi: exactly zero there.
            assert_eq!(exact.fixed_view::<10, 25>(0, 10).amax(), 0.0);
        }
    }
    println!("largest relative error {worst:e}");
}

#[test]
fn generated_partial_derivatives_match_central_differences() {
    let mut rng = SplitMix::new(23);
    let mut worst = 0.0f64;
    for particle in reduced_particles() {
        let flow = ReducedFlow::new(&particle).unwrap();
        for _ in 0..8 {
            let x = reduced_state(&flow, &mut rng);
            let (a, _) = flow.flow().split(&x);
            let xi = first_order::solve_velocity(&particle, &a).unwrap();
            let p = particle.partial_derivatives(&a, &xi).expect("generated");
            // R(xi, a) = K(a) xi - b(a) at fixed xi, and the advection in a and in xi.
            let residual = |a: &SVector<f64, 10>| {
                let (k, b) = particle.constraint(a);
                k * xi - b
            };
            let mut r_a = SMatrix::<f64, 10, 10>::zeros();
            let mut adv_a = SMatrix::<f64, 10, 10>::zeros();
            let mut adv_xi = SMatrix::<f64, 10, 10>::zeros();
            for l in 0..10 {
                let mut e = SVector::<f64, 10>::zeros();
                e[l] = STEP;
                r_a.set_column(
                    l,
                    &((residual(&(a + e)) - residual(&(a - e))) / (2.0 * STEP)),
                );
                adv_a.set_column(
                    l,
                    &((particle.advection(&(a + e), &xi) - particle.advection(&(a - e), &xi))
                        / (2.0 * STEP)),
                );
                adv_xi.set_column(
                    l,
                    &((particle.advection(&a, &(xi + e)) - particle.advection(&a, &(xi - e)))
                        / (2.0 * STEP)),
                );
            }
            for (exact, reference) in [
                (&p.constraint_a, &r_a),
                (&p.advection_a, &adv_a),
                (&p.advection_xi, &adv_xi),
            ] {
                assert!(reference.amax() > 1e-3, "a nonzero block");
                let err = relative_error(exact, reference);
                assert!(err < 1e-8, "relative error {err:e}");
                worst = worst.max(err);
            }
        }
    }
    println!("largest relative error {worst:e}");
}

#[test]
fn without_partial_derivatives_there_is_no_exact_jacobian() {
    let particle = WithoutPartials(ReducedChargedParticle::default());
    let flow = FirstOrderFlow::<_, 10, 10, 5, 35>::new(&particle).unwrap();
    let x = flow.join(
        &SVector::<f64, 10>::zeros(),
        &SMatrix::<f64, 5, 5>::identity(),
    );
    assert!(flow.velocity(&x).is_ok());
    assert!(flow.exact_jacobian(0.0, &x).is_none());
}

#[test]
fn gauss6_uses_the_exact_jacobian_and_reproduces_the_finite_difference_run() {
    let particle = ReducedChargedParticle::default();
    let flow = ReducedFlow::new(&particle).unwrap();
    let mut rng = SplitMix::new(31);
    let x0 = reduced_state(&flow, &mut rng);
    let plain = WithoutPartials(particle);
    let fd_flow = FirstOrderFlow::<_, 10, 10, 5, 35>::new(&plain).unwrap();
    let run = |field: &dyn VectorField<35>| {
        Simulation::new(field, x0)
            .method(Method::Gauss6)
            .dt(0.05)
            .t_end(10.0)
            .run()
            .unwrap()
    };
    let exact = run(&flow);
    let fd = run(&fd_flow);
    let (se, sf) = (exact.stats(), fd.stats());
    println!("exact: {se}\nfinite differences: {sf}");
    assert_eq!(se.steps, 200);
    assert_eq!(se.jacobian_evaluations, se.steps);
    assert_eq!(se.finite_difference_jacobians, 0);
    assert_eq!(sf.finite_difference_jacobians, sf.steps);
    // Newton converges to the same collocation solution (to a few ulps) either way.
    let mut worst = 0.0f64;
    for (a, b) in exact.states().iter().zip(fd.states()) {
        worst = worst.max((a - b).amax() / a.amax());
    }
    println!("largest relative difference {worst:e}");
    assert!(worst < 1e-12, "relative difference {worst:e}");
}

#[test]
fn derivative_and_exact_jacobian_do_not_allocate() {
    let particle = ReducedChargedParticle::default();
    let flow = ReducedFlow::new(&particle).unwrap();
    let x = reduced_state(&flow, &mut SplitMix::new(3));
    let mut sink = 0.0;
    let n = allocations_during(|| {
        for _ in 0..100 {
            sink += flow.derivative(0.0, &x).sum();
            sink += flow.exact_jacobian(0.0, &x).map_or(f64::NAN, |j| j.sum());
        }
    });
    assert!(sink.is_finite());
    assert_eq!(n, 0, "allocated {n} times");
    // The counter does count: a Vec allocates.
    let counted = allocations_during(|| {
        let v: Vec<f64> = x.iter().copied().collect();
        assert_eq!(v.len(), 35);
    });
    assert!(counted > 0);
}
