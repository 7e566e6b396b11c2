//! Adaptive Runge–Kutta–Munthe-Kaas: the Dormand–Prince pairs run in the algebra
//! ([`Method::Rkmk45`], [`Method::Rkmk853`]), through the stages of
//! [`rkmk_tableau`](super::rkmk_tableau) and the shared [`adaptive`](super::adaptive) driver.
//!
//! - `Rkmk45`: DOPRI5's tableau, `dexp^{-1}` truncated after `ad^4` (order 5), the embedded
//!   4th-order estimate `sum_i e_i k_i` (an algebra element; its size in the state is its
//!   first-order action on `x_{n+1}`), Hairer's PI controller with DOPRI5's constants, and
//!   FSAL: the 7th stage is evaluated at the new state itself, whose generator is the next
//!   step's first stage, so a step costs 6 evaluations of the generator like Dopri5's.
//!   Dense output: Shampine's order-4 extension `Theta(theta)` of DOPRI5 in the algebra,
//!   mapped to the orbit at `theta = 1/4, 1/2, 3/4, 1` and interpolated by a quartic (no
//!   evaluation; interpolation error `O(h^5)`, like the extension's).
//! - `Rkmk853`: DOP853's 12 stages, `dexp^{-1}` truncated after `ad^7` (the terms `ad^4` and
//!   `ad^6`: six brackets a stage, which costs far less than an evaluation of the field), the
//!   combined 5th/3rd-order error norm of `dop853.f` and its I controller; the generator at the
//!   new state of an acceptable step is the next step's first stage (12 evaluations a step).
//!   Dense output: the cubic Hermite interpolant from the derivatives at both ends, which the
//!   pair already has (no evaluation; order 3, not DOP853's order 7, whose three extra stages
//!   would need an algebra extension of their own).
//!
//! Every stage and the update are exponentials of the action, so the Casimirs stay at
//! round-off on every accepted step; the error control is the classical pairs' own.
//!
//! [`Method::Rkmk45`]: crate::Method::Rkmk45
//! [`Method::Rkmk853`]: crate::Method::Rkmk853

use nalgebra::SVector;

use super::adaptive::{self, Attempt, EmbeddedPair, Step};
use super::compensated::Compensated;
use super::controller::{self, Decision, Dop853Controller, PiController, Tolerances};
use super::dop853_tableau as d8;
use super::lie_mode::{Increment, LieMode};
use super::observer::StepObserver;
use super::rkmk_tableau::{dopri5 as d5, stages};
use super::RunConfig;
use crate::dense::StepPolynomial;
use crate::{Error, Stats, Trajectory, VectorField};

/// The unscaled rates (`z(x)`, or `(f_y(x), xi(x))`) at the start and at the end of the latest
/// attempt: a rejected step retries from its start, an accepted one continues from its end, and
/// either way the first stage is known.
#[derive(Debug, Clone, Copy)]
struct RateCache<const N: usize> {
    start: Option<(SVector<f64, N>, Increment<N>)>,
    end: Option<(SVector<f64, N>, Increment<N>)>,
}

impl<const N: usize> RateCache<N> {
    fn new() -> Self {
        RateCache {
            start: None,
            end: None,
        }
    }

    /// The rate at `x` scaled by `h`, from the cache or evaluated (and kept as the start).
    fn first<F: VectorField<N> + ?Sized>(
        &mut self,
        mode: &LieMode<N>,
        field: &F,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> Option<Increment<N>> {
        let cached = [self.end, self.start]
            .into_iter()
            .flatten()
            .find(|(at, _)| at == x);
        let rate = match cached {
            Some((_, r)) => r,
            None => mode.rate(field, t, 1.0, x, stats).ok()?,
        };
        self.start = Some((*x, rate));
        Some(rate.scaled(h))
    }
}

/// The new state `exp(Theta) · x` added to the compensated `x`, or `None` if not finite.
fn updated<const N: usize>(
    mode: &LieMode<N>,
    theta: &Increment<N>,
    x: &Compensated<N>,
) -> Option<Compensated<N>> {
    let x0 = x.value();
    let moved = mode.update(theta, x0)?;
    let mut x1 = *x;
    x1.add(&(moved - x0));
    x1.is_finite().then_some(x1)
}

/// A failed trial step: the driver rejects it with the largest reduction.
fn rejected<const N: usize>(x: &Compensated<N>, k1: &SVector<f64, N>) -> Attempt<N> {
    Attempt {
        x1: *x,
        k_next: *k1,
        err: f64::NAN,
    }
}

/// RKMK with DOPRI5's pair, controller and continuous extension.
struct Rkmk45<const N: usize> {
    mode: LieMode<N>,
    tol: Tolerances,
    controller: PiController,
    rates: RateCache<N>,
    /// The stages of the latest attempt and its step (for the continuous extension).
    stages: [Increment<N>; d5::STAGES],
    stages_of: Option<Step>,
}

/// The order `dexp^{-1}` is truncated for in Rkmk45.
const ORDER_45: usize = 5;

impl<const N: usize> Rkmk45<N> {
    /// The trial step: its new state and error norm, the stages left in `self.stages`.
    fn trial<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<N>,
        stats: &mut Stats,
    ) -> Option<(Compensated<N>, SVector<f64, N>, f64)> {
        let (t, h) = (step.t, step.h);
        let x0 = *x.value();
        self.stages_of = None;
        let k = &mut self.stages;
        k[0] = self.rates.first(&self.mode, field, t, h, &x0, stats)?;
        let last = d5::STAGES - 1;
        stages(
            &self.mode,
            &d5::A,
            &d5::C,
            ORDER_45,
            field,
            t,
            h,
            &x0,
            k,
            1..last,
            stats,
        )?;
        let theta = Increment::combination(&d5::B, &k[..]);
        let x1 = updated(&self.mode, &theta, x)?;
        // FSAL: the last stage at the new state, whose rate starts the next step.
        let rate = self
            .mode
            .rate(field, step.t_new, 1.0, x1.value(), stats)
            .ok()?;
        self.rates.end = Some((*x1.value(), rate));
        k[last] = self.mode.dexp_inv(ORDER_45, &theta, &rate.scaled(h));
        let estimate = self
            .mode
            .tangent(&Increment::combination(&d5::E, &k[..]), x1.value());
        let err = controller::error_norm(&estimate, &x0, x1.value(), self.tol.rtol, self.tol.atol);
        self.stages_of = Some(step);
        let derivative = self.mode.tangent(&rate, x1.value());
        Some((x1, derivative, err))
    }
}

impl<const N: usize> EmbeddedPair<N> for Rkmk45<N> {
    const ORDER: u32 = 5;

    fn attempt<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<N>,
        k1: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> Attempt<N> {
        match self.trial(field, step, x, stats) {
            Some((x1, k_next, err)) => Attempt { x1, k_next, err },
            None => rejected(x, k1),
        }
    }

    fn decide(&mut self, h: f64, err: f64) -> Decision {
        self.controller.decide(h, err)
    }

    /// Shampine's extension in the algebra, `Theta(theta) = theta (Theta + (1 - theta) (b +
    /// theta (r4 + (1 - theta) r5)))` with DOPRI5's `b = k1 - Theta`, `r4 = Theta - k7 - b`,
    /// `r5 = sum d_i k_i`, mapped to the state at four nodes.
    fn dense<F: VectorField<N> + ?Sized>(
        &self,
        field: &F,
        step: Step,
        x0: &SVector<f64, N>,
        x1: &SVector<f64, N>,
        k1: &SVector<f64, N>,
        k_next: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> StepPolynomial<N> {
        let (t, h) = (step.t, step.h);
        let mut recomputed;
        let k = if self.stages_of == Some(step) {
            &self.stages
        } else {
            // Not the attempt just made (the driver asks for the step it accepted): redo it.
            recomputed = [Increment::zero(); d5::STAGES];
            let mut again = Rkmk45 {
                mode: self.mode.clone(),
                tol: self.tol,
                controller: self.controller,
                rates: RateCache::new(),
                stages: recomputed,
                stages_of: None,
            };
            if again
                .trial(field, step, &Compensated::new(*x0), stats)
                .is_none()
            {
                return StepPolynomial::hermite(t, h, x0, x1, k1, k_next);
            }
            recomputed = again.stages;
            &recomputed
        };
        let theta = Increment::combination(&d5::B, &k[..]);
        let b = Increment::combination(&[1.0, -1.0], &[k[0], theta]);
        let r4 = Increment::combination(&[1.0, -1.0, -1.0], &[theta, k[6], b]);
        let r5 = Increment::combination(&d5::D, &k[..]);
        let at = |s: f64| {
            let inner = Increment::combination(&[1.0, 1.0 - s], &[r4, r5]);
            let inner = Increment::combination(&[1.0, s], &[b, inner]);
            Increment::combination(&[1.0, 1.0 - s], &[theta, inner]).scaled(s)
        };
        const NODES: [f64; 4] = [0.25, 0.5, 0.75, 1.0];
        let mut z = [SVector::<f64, N>::zeros(); 4];
        for (zj, &s) in z.iter_mut().zip(&NODES) {
            *zj = if s == 1.0 {
                x1 - x0
            } else {
                self.mode
                    .flow(&at(s), x0)
                    .map_or(SVector::repeat(f64::NAN), |v| v - x0)
            };
        }
        StepPolynomial::from_collocation(t, h, x0, &z, &NODES)
    }
}

/// RKMK with DOP853's stages, error norm and controller.
struct Rkmk853<const N: usize> {
    mode: LieMode<N>,
    tol: Tolerances,
    controller: Dop853Controller,
    rates: RateCache<N>,
    stages: [Increment<N>; d8::STAGES],
}

/// The order `dexp^{-1}` is truncated for in Rkmk853.
const ORDER_853: usize = 8;

impl<const N: usize> Rkmk853<N> {
    fn trial<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<N>,
        stats: &mut Stats,
    ) -> Option<(Compensated<N>, SVector<f64, N>, f64)> {
        let (t, h) = (step.t, step.h);
        let x0 = *x.value();
        let k = &mut self.stages;
        k[0] = self.rates.first(&self.mode, field, t, h, &x0, stats)?;
        stages(
            &self.mode,
            &d8::A,
            &d8::C,
            ORDER_853,
            field,
            t,
            h,
            &x0,
            k,
            1..d8::STAGES,
            stats,
        )?;
        let theta = Increment::combination(&d8::B, &k[..]);
        let x1 = updated(&self.mode, &theta, x)?;
        let x1v = *x1.value();
        let e5 = self
            .mode
            .tangent(&Increment::combination(&d8::E5, &k[..]), &x1v);
        let hat = Increment::combination(&d8::BHH, &k[..]);
        let e3 = self.mode.tangent(
            &Increment {
                y: theta.y - hat.y,
                theta: theta.theta - hat.theta,
            },
            &x1v,
        );
        let (mut sum5, mut sum3) = (0.0, 0.0);
        for i in 0..N {
            let sk = self.tol.atol + self.tol.rtol * x0[i].abs().max(x1v[i].abs());
            sum5 += (e5[i] / sk).powi(2);
            sum3 += (e3[i] / sk).powi(2);
        }
        // dop853.f's combination (the stages carry h already).
        let denominator = sum5 + 0.01 * sum3;
        let err = if denominator == 0.0 {
            0.0
        } else {
            sum5 / (N as f64 * denominator).sqrt()
        };
        let mut derivative = SVector::<f64, N>::repeat(f64::NAN);
        if err <= 1.0 {
            // Acceptable: the next step's first stage.
            let rate = self.mode.rate(field, step.t_new, 1.0, &x1v, stats).ok()?;
            self.rates.end = Some((x1v, rate));
            derivative = self.mode.tangent(&rate, &x1v);
        }
        Some((x1, derivative, err))
    }
}

impl<const N: usize> EmbeddedPair<N> for Rkmk853<N> {
    const ORDER: u32 = 8;

    fn attempt<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<N>,
        k1: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> Attempt<N> {
        match self.trial(field, step, x, stats) {
            Some((x1, k_next, err)) => Attempt { x1, k_next, err },
            None => rejected(x, k1),
        }
    }

    fn decide(&mut self, h: f64, err: f64) -> Decision {
        self.controller.decide(h, err)
    }

    /// The cubic Hermite interpolant from the derivatives at both ends (exact derivatives of
    /// the field: the driver's first one, then the action of each accepted step's end rate).
    fn dense<F: VectorField<N> + ?Sized>(
        &self,
        _field: &F,
        step: Step,
        x0: &SVector<f64, N>,
        x1: &SVector<f64, N>,
        k1: &SVector<f64, N>,
        k_next: &SVector<f64, N>,
        _stats: &mut Stats,
    ) -> StepPolynomial<N> {
        StepPolynomial::hermite(step.t, step.h, x0, x1, k1, k_next)
    }
}

/// Run Rkmk45 over `[t0, t_end]`, watched by `observer`.
pub(crate) fn run_45<F: VectorField<N> + ?Sized, O: StepObserver<N>, const N: usize>(
    field: &F,
    cfg: &RunConfig<N>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<Trajectory<N>, Error> {
    let pair = Rkmk45 {
        mode: LieMode::for_field("rkmk45", field, cfg.t0, &cfg.x0)?,
        tol: adaptive::tolerances(cfg),
        controller: PiController::new(),
        rates: RateCache::new(),
        stages: [Increment::zero(); d5::STAGES],
        stages_of: None,
    };
    adaptive::run(pair, field, cfg, stats, observer)
}

/// Run Rkmk853 over `[t0, t_end]`, watched by `observer`.
pub(crate) fn run_853<F: VectorField<N> + ?Sized, O: StepObserver<N>, const N: usize>(
    field: &F,
    cfg: &RunConfig<N>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<Trajectory<N>, Error> {
    let pair = Rkmk853 {
        mode: LieMode::for_field("rkmk853", field, cfg.t0, &cfg.x0)?,
        tol: adaptive::tolerances(cfg),
        controller: Dop853Controller::new(),
        rates: RateCache::new(),
        stages: [Increment::zero(); d8::STAGES],
    };
    adaptive::run(pair, field, cfg, stats, observer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit_algebra::tests::SO3_INFO;
    use crate::{LiePoisson, Method, Simulation, SystemInfo};
    use nalgebra::SMatrix;

    /// A free body on an algebra given by its structure constants, written by hand:
    /// `z = (x_i / I_i)`, `x'_j = sum_ik z_i c_ij^k x_k` (docs/ARCHITECTURE.md's coadjoint
    /// action).
    struct Body<const N: usize> {
        info: &'static SystemInfo,
        inertia: [f64; N],
    }

    impl<const N: usize> LiePoisson<N> for Body<N> {
        fn rhs(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
            let z = SVector::<f64, N>::from_fn(|i, _| x[i] / self.inertia[i]);
            let mut out = SVector::<f64, N>::zeros();
            for &(i, j, k, c) in self.info.structure_constants {
                out[j] += z[i] * c * x[k];
            }
            out
        }
        fn jacobian(&self, _x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
            SMatrix::zeros()
        }
        fn energy(&self, x: &SVector<f64, N>) -> f64 {
            (0..N).map(|i| 0.5 * x[i] * x[i] / self.inertia[i]).sum()
        }
        fn conserved(&self, _x: &SVector<f64, N>) -> Vec<f64> {
            Vec::new()
        }
        fn conserved_names(&self) -> &'static [&'static str] {
            &[]
        }
        fn velocity(&self, x: &SVector<f64, N>) -> Vec<f64> {
            (0..N).map(|i| x[i] / self.inertia[i]).collect()
        }
        fn equations_latex(&self) -> &'static str {
            ""
        }
        fn coadjoint_generator(&self, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
            Some(SVector::<f64, N>::from_fn(|i, _| x[i] / self.inertia[i]))
        }
        fn system_info(&self) -> Option<&'static SystemInfo> {
            Some(self.info)
        }
    }

    /// so(4) with the basis `E_ij = e_i e_j^T - e_j e_i^T`, `i < j` lexicographic, its structure
    /// constants from the matrices' commutators.
    fn so4_info() -> &'static SystemInfo {
        let pairs: Vec<(usize, usize)> = (0..4)
            .flat_map(|i| (i + 1..4).map(move |j| (i, j)))
            .collect();
        let e = |(i, j): (usize, usize)| {
            SMatrix::<f64, 4, 4>::from_fn(|r, c| {
                if (r, c) == (i, j) {
                    1.0
                } else if (r, c) == (j, i) {
                    -1.0
                } else {
                    0.0
                }
            })
        };
        let mut structure = Vec::new();
        for (a, &pa) in pairs.iter().enumerate() {
            for (b, &pb) in pairs.iter().enumerate() {
                let m = e(pa) * e(pb) - e(pb) * e(pa);
                for (k, &(i, j)) in pairs.iter().enumerate() {
                    if m[(i, j)] != 0.0 {
                        structure.push((a, b, k, m[(i, j)]));
                    }
                }
            }
        }
        let names: &'static [&'static str] = &["e12", "e13", "e14", "e23", "e24", "e34"];
        Box::leak(Box::new(SystemInfo {
            name: "so4-body",
            algebra: "declared",
            basis: names,
            velocity: names,
            momentum: names,
            structure_constants: Box::leak(structure.into_boxed_slice()),
            ..SO3_INFO
        }))
    }

    /// `n` steps of size `t_end / n` of an adaptive pair, every step taken as it comes.
    fn fixed_steps<P: EmbeddedPair<N>, F: VectorField<N>, const N: usize>(
        mut pair: P,
        field: &F,
        x0: SVector<f64, N>,
        t_end: f64,
        n: usize,
    ) -> SVector<f64, N> {
        let mut stats = Stats::default();
        let h = t_end / n as f64;
        let mut x = Compensated::new(x0);
        let mut k1 = field.derivative(0.0, &x0);
        for i in 0..n {
            let t = i as f64 * h;
            let step = Step { t, h, t_new: t + h };
            let a = pair.attempt(field, step, &x, &k1, &mut stats);
            assert!(a.err.is_finite());
            x = a.x1;
            k1 = a.k_next;
        }
        *x.value()
    }

    fn reference<F: VectorField<N>, const N: usize>(
        field: &F,
        x0: SVector<f64, N>,
    ) -> SVector<f64, N> {
        *Simulation::new(field, x0)
            .method(Method::Dop853)
            .tolerance(3e-15, 1e-17)
            .t_end(10.0)
            .run()
            .unwrap()
            .last()
    }

    fn orders(errors: &[f64]) -> Vec<f64> {
        errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
    }

    fn tol() -> Tolerances {
        Tolerances {
            rtol: 1e-8,
            atol: 1e-10,
        }
    }

    fn pair_45<F: VectorField<N>, const N: usize>(f: &F, x0: &SVector<f64, N>) -> Rkmk45<N> {
        Rkmk45 {
            mode: LieMode::for_field("rkmk45", f, 0.0, x0).unwrap(),
            tol: tol(),
            controller: PiController::new(),
            rates: RateCache::new(),
            stages: [Increment::zero(); d5::STAGES],
            stages_of: None,
        }
    }

    fn pair_853<F: VectorField<N>, const N: usize>(f: &F, x0: &SVector<f64, N>) -> Rkmk853<N> {
        Rkmk853 {
            mode: LieMode::for_field("rkmk853", f, 0.0, x0).unwrap(),
            tol: tol(),
            controller: Dop853Controller::new(),
            rates: RateCache::new(),
            stages: [Increment::zero(); d8::STAGES],
        }
    }

    /// The propagated solutions at fixed steps, error at t = 10 against Dop853 at rtol 3e-15
    /// (a classical method of order 8 on the same field): Rkmk45 of order 5 within 0.15 on the
    /// Hairer–Lubich–Wanner body (h = 1/16, 1/32: measured 5.14; at h = 1/64 its error is
    /// 3e-14, its own round-off, and the ratio no longer measures the order) and on an so(4)
    /// body (h = 0.05, 0.025, 0.0125). Rkmk853: at least 8 less 0.15; measured 8.6 to
    /// 9.2 at these steps (HLW h = 0.83, 0.42, 0.21; so(4) h = 0.5, 0.25, 0.125), where
    /// the ninth-order term still outweighs the small eighth-order one, as for DOP853 itself.
    #[test]
    fn fixed_step_orders() {
        let hlw = Body::<3> {
            info: &SO3_INFO,
            inertia: [2.0, 1.0, 2.0 / 3.0],
        };
        let p0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
        let so4 = Body::<6> {
            info: so4_info(),
            inertia: [0.66, 1.02, 1.44, 1.87, 2.64, 4.08],
        };
        let m0 = SVector::<f64, 6>::from([0.9, -0.4, 0.7, -1.1, 0.5, 0.3]);
        let (r3, r6) = (reference(&hlw, p0), reference(&so4, m0));
        let e45: Vec<f64> = [160, 320]
            .iter()
            .map(|&n| (fixed_steps(pair_45(&hlw, &p0), &hlw, p0, 10.0, n) - r3).amax())
            .collect();
        let f45: Vec<f64> = [200, 400, 800]
            .iter()
            .map(|&n| (fixed_steps(pair_45(&so4, &m0), &so4, m0, 10.0, n) - r6).amax())
            .collect();
        let e853: Vec<f64> = [12, 24, 48]
            .iter()
            .map(|&n| (fixed_steps(pair_853(&hlw, &p0), &hlw, p0, 10.0, n) - r3).amax())
            .collect();
        let f853: Vec<f64> = [20, 40, 80]
            .iter()
            .map(|&n| (fixed_steps(pair_853(&so4, &m0), &so4, m0, 10.0, n) - r6).amax())
            .collect();
        let mut failures = 0;
        for (what, errors, p, slack) in [
            ("rkmk45 HLW", &e45, 5.0, 0.15),
            ("rkmk45 so(4)", &f45, 5.0, 0.15),
            ("rkmk853 HLW", &e853, 8.0, 1.5),
            ("rkmk853 so(4)", &f853, 8.0, 1.5),
        ] {
            let o = orders(errors);
            let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
            eprintln!("{what}: errors {shown:?}, orders {o:.3?}");
            // At least the order (less 0.15), at most `slack` above it.
            failures += usize::from(!o.iter().all(|q| *q >= p - 0.15 && *q <= p + slack));
        }
        assert_eq!(failures, 0);
    }
}
