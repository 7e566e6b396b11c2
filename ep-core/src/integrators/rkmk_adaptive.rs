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

use super::RunConfig;
use super::adaptive::{self, EmbeddedPair, Step};
use super::compensated::Compensated;
use super::controller::{self, Decision, Dop853Controller, PiController, Tolerances};
use super::dop853_tableau as d8;
use super::lie_mode::{Increment, LieMode};
use super::observer::StepObserver;
use super::rkmk_tableau::{dopri5 as d5, stages};
use crate::dense::StepPolynomial;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf, dim_of};
use crate::trajectory::TrajectoryOf;
use crate::{Error, Stats};

/// The unscaled rates (`z(x)`, or `(f_y(x), xi(x))`) at the start and at the end of the latest
/// attempt: a rejected step retries from its start, an accepted one continues from its end, and
/// either way the first stage is known.
#[derive(Debug, Clone)]
struct RateCache<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    start: Option<(OVector<f64, D>, Increment<D>)>,
    end: Option<(OVector<f64, D>, Increment<D>)>,
}

impl<D: Dim> RateCache<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    fn new() -> Self {
        RateCache {
            start: None,
            end: None,
        }
    }

    /// The rate at `x` scaled by `h`, from the cache or evaluated (and kept as the start).
    fn first<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        mode: &LieMode<D>,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> Option<Increment<D>> {
        let cached = [&self.end, &self.start]
            .into_iter()
            .flatten()
            .find(|(at, _)| at == x)
            .map(|(_, r)| r.clone());
        let rate = match cached {
            Some(r) => r,
            None => mode.rate(field, t, 1.0, x, stats).ok()?,
        };
        let scaled = rate.scaled(h);
        self.start = Some((x.clone(), rate));
        Some(scaled)
    }
}

/// The new state `exp(Theta) · x` added to the compensated `x`, or `None` if not finite.
fn updated<D: Dim>(
    mode: &LieMode<D>,
    theta: &Increment<D>,
    x: &Compensated<D>,
) -> Option<Compensated<D>>
where
    DefaultAllocator: DimAlloc<D>,
{
    let x0 = x.value();
    let moved = mode.update(theta, x0)?;
    let mut x1 = x.clone();
    x1.add(&(moved - x0));
    x1.is_finite().then_some(x1)
}

/// A failed trial step: the driver rejects it with the largest reduction.
fn rejected<D: Dim>(
    x: &Compensated<D>,
    k1: &OVector<f64, D>,
    x1: &mut Compensated<D>,
    k_next: &mut OVector<f64, D>,
) -> f64
where
    DefaultAllocator: DimAlloc<D>,
{
    x1.clone_from(x);
    k_next.copy_from(k1);
    f64::NAN
}

/// RKMK with DOPRI5's pair, controller and continuous extension.
struct Rkmk45<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    mode: LieMode<D>,
    tol: Tolerances,
    controller: PiController,
    rates: RateCache<D>,
    /// The stages of the latest attempt and its step (for the continuous extension).
    stages: [Increment<D>; d5::STAGES],
    stages_of: Option<Step>,
}

/// The order `dexp^{-1}` is truncated for in Rkmk45.
const ORDER_45: usize = 5;

/// Zero stages for a state of dimension `d`.
fn zero_stages<D: Dim, const S: usize>(d: D) -> [Increment<D>; S]
where
    DefaultAllocator: DimAlloc<D>,
{
    std::array::from_fn(|_| Increment::zero(d))
}

impl<D: Dim> Rkmk45<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The pair for `field` at the start of a run.
    fn for_field<F: VectorFieldOf<D> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
        tol: Tolerances,
    ) -> Result<Self, Error> {
        Ok(Rkmk45 {
            mode: LieMode::for_field("rkmk45", field, t0, x0)?,
            tol,
            controller: PiController::new(),
            rates: RateCache::new(),
            stages: zero_stages(dim_of(x0)),
            stages_of: None,
        })
    }

    /// The trial step: its new state and error norm, the stages left in `self.stages`.
    fn trial<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<D>,
        stats: &mut Stats,
    ) -> Option<(Compensated<D>, OVector<f64, D>, f64)> {
        let (t, h) = (step.t, step.h);
        let x0 = x.value().clone();
        let d = dim_of(&x0);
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
        let theta = Increment::combination(d, &d5::B, &k[..]);
        let x1 = updated(&self.mode, &theta, x)?;
        // FSAL: the last stage at the new state, whose rate starts the next step.
        let rate = self
            .mode
            .rate(field, step.t_new, 1.0, x1.value(), stats)
            .ok()?;
        k[last] = self.mode.dexp_inv(ORDER_45, &theta, &rate.scaled(h));
        let estimate = self
            .mode
            .tangent(&Increment::combination(d, &d5::E, &k[..]), x1.value());
        let err = controller::error_norm(&estimate, &x0, x1.value(), self.tol.rtol, self.tol.atol);
        self.stages_of = Some(step);
        let derivative = self.mode.tangent(&rate, x1.value());
        self.rates.end = Some((x1.value().clone(), rate));
        Some((x1, derivative, err))
    }
}

impl<D: Dim> EmbeddedPair<D> for Rkmk45<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    const ORDER: u32 = 5;

    fn attempt<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<D>,
        k1: &OVector<f64, D>,
        x1: &mut Compensated<D>,
        k_next: &mut OVector<f64, D>,
        stats: &mut Stats,
    ) -> f64 {
        match self.trial(field, step, x, stats) {
            Some((new, derivative, err)) => {
                *x1 = new;
                *k_next = derivative;
                err
            }
            None => rejected(x, k1, x1, k_next),
        }
    }

    fn decide(&mut self, h: f64, err: f64) -> Decision {
        self.controller.decide(h, err)
    }

    /// Shampine's extension in the algebra, `Theta(theta) = theta (Theta + (1 - theta) (b +
    /// theta (r4 + (1 - theta) r5)))` with DOPRI5's `b = k1 - Theta`, `r4 = Theta - k7 - b`,
    /// `r5 = sum d_i k_i`, mapped to the state at four nodes.
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        field: &F,
        step: Step,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        k1: &OVector<f64, D>,
        k_next: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> StepPolynomial<D> {
        let (t, h) = (step.t, step.h);
        let d = dim_of(x0);
        let recomputed;
        let k = if self.stages_of == Some(step) {
            &self.stages
        } else {
            // Not the attempt just made (the driver asks for the step it accepted): redo it.
            let mut again = Rkmk45 {
                mode: self.mode.clone(),
                tol: self.tol,
                controller: self.controller,
                rates: RateCache::new(),
                stages: zero_stages(d),
                stages_of: None,
            };
            if again
                .trial(field, step, &Compensated::new(x0.clone()), stats)
                .is_none()
            {
                return StepPolynomial::hermite(t, h, x0, x1, k1, k_next);
            }
            recomputed = again.stages;
            &recomputed
        };
        let theta = Increment::combination(d, &d5::B, &k[..]);
        let b = Increment::combination(d, &[1.0, -1.0], &[k[0].clone(), theta.clone()]);
        let r4 = Increment::combination(
            d,
            &[1.0, -1.0, -1.0],
            &[theta.clone(), k[6].clone(), b.clone()],
        );
        let r5 = Increment::combination(d, &d5::D, &k[..]);
        let at = |s: f64| {
            let inner = Increment::combination(d, &[1.0, 1.0 - s], &[r4.clone(), r5.clone()]);
            let inner = Increment::combination(d, &[1.0, s], &[b.clone(), inner]);
            Increment::combination(d, &[1.0, 1.0 - s], &[theta.clone(), inner]).scaled(s)
        };
        const NODES: [f64; 4] = [0.25, 0.5, 0.75, 1.0];
        let z: [OVector<f64, D>; 4] = std::array::from_fn(|j| {
            let s = NODES[j];
            if s == 1.0 {
                x1 - x0
            } else {
                self.mode.flow(&at(s), x0).map_or_else(
                    || OVector::<f64, D>::from_element_generic(d, nalgebra::U1, f64::NAN),
                    |v| v - x0,
                )
            }
        });
        StepPolynomial::from_collocation(t, h, x0, &z, &NODES)
    }
}

/// RKMK with DOP853's stages, error norm and controller.
struct Rkmk853<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    mode: LieMode<D>,
    tol: Tolerances,
    controller: Dop853Controller,
    rates: RateCache<D>,
    stages: [Increment<D>; d8::STAGES],
}

/// The order `dexp^{-1}` is truncated for in Rkmk853.
const ORDER_853: usize = 8;

impl<D: Dim> Rkmk853<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// The pair for `field` at the start of a run.
    fn for_field<F: VectorFieldOf<D> + ?Sized>(
        field: &F,
        t0: f64,
        x0: &OVector<f64, D>,
        tol: Tolerances,
    ) -> Result<Self, Error> {
        Ok(Rkmk853 {
            mode: LieMode::for_field("rkmk853", field, t0, x0)?,
            tol,
            controller: Dop853Controller::new(),
            rates: RateCache::new(),
            stages: zero_stages(dim_of(x0)),
        })
    }

    fn trial<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<D>,
        stats: &mut Stats,
    ) -> Option<(Compensated<D>, OVector<f64, D>, f64)> {
        let (t, h) = (step.t, step.h);
        let x0 = x.value().clone();
        let d = dim_of(&x0);
        let n = x0.nrows();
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
        let theta = Increment::combination(d, &d8::B, &k[..]);
        let x1 = updated(&self.mode, &theta, x)?;
        let x1v = x1.value().clone();
        let e5 = self
            .mode
            .tangent(&Increment::combination(d, &d8::E5, &k[..]), &x1v);
        let hat = Increment::combination(d, &d8::BHH, &k[..]);
        let e3 = self.mode.tangent(
            &Increment {
                y: &theta.y - &hat.y,
                theta: &theta.theta - &hat.theta,
            },
            &x1v,
        );
        let (mut sum5, mut sum3) = (0.0, 0.0);
        for i in 0..n {
            let sk = self.tol.atol + self.tol.rtol * x0[i].abs().max(x1v[i].abs());
            sum5 += (e5[i] / sk).powi(2);
            sum3 += (e3[i] / sk).powi(2);
        }
        // dop853.f's combination (the stages carry h already).
        let denominator = sum5 + 0.01 * sum3;
        let err = if denominator == 0.0 {
            0.0
        } else {
            sum5 / (n as f64 * denominator).sqrt()
        };
        let mut derivative = OVector::<f64, D>::from_element_generic(d, nalgebra::U1, f64::NAN);
        if err <= 1.0 {
            // Acceptable: the next step's first stage.
            let rate = self.mode.rate(field, step.t_new, 1.0, &x1v, stats).ok()?;
            derivative = self.mode.tangent(&rate, &x1v);
            self.rates.end = Some((x1v, rate));
        }
        Some((x1, derivative, err))
    }
}

impl<D: Dim> EmbeddedPair<D> for Rkmk853<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    const ORDER: u32 = 8;

    fn attempt<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        step: Step,
        x: &Compensated<D>,
        k1: &OVector<f64, D>,
        x1: &mut Compensated<D>,
        k_next: &mut OVector<f64, D>,
        stats: &mut Stats,
    ) -> f64 {
        match self.trial(field, step, x, stats) {
            Some((new, derivative, err)) => {
                *x1 = new;
                *k_next = derivative;
                err
            }
            None => rejected(x, k1, x1, k_next),
        }
    }

    fn decide(&mut self, h: f64, err: f64) -> Decision {
        self.controller.decide(h, err)
    }

    /// The cubic Hermite interpolant from the derivatives at both ends (exact derivatives of
    /// the field: the driver's first one, then the action of each accepted step's end rate).
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        _field: &F,
        step: Step,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        k1: &OVector<f64, D>,
        k_next: &OVector<f64, D>,
        _stats: &mut Stats,
    ) -> StepPolynomial<D> {
        StepPolynomial::hermite(step.t, step.h, x0, x1, k1, k_next)
    }
}

/// Run Rkmk45 over `[t0, t_end]`, watched by `observer`.
pub(crate) fn run_45<F: VectorFieldOf<D> + ?Sized, O: StepObserver<D>, D: Dim>(
    field: &F,
    cfg: &RunConfig<D>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<TrajectoryOf<D>, Error>
where
    DefaultAllocator: DimAlloc<D>,
{
    let pair = Rkmk45::for_field(field, cfg.t0, &cfg.x0, adaptive::tolerances(cfg))?;
    adaptive::run(pair, field, cfg, stats, observer)
}

/// Run Rkmk853 over `[t0, t_end]`, watched by `observer`.
pub(crate) fn run_853<F: VectorFieldOf<D> + ?Sized, O: StepObserver<D>, D: Dim>(
    field: &F,
    cfg: &RunConfig<D>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<TrajectoryOf<D>, Error>
where
    DefaultAllocator: DimAlloc<D>,
{
    let pair = Rkmk853::for_field(field, cfg.t0, &cfg.x0, adaptive::tolerances(cfg))?;
    adaptive::run(pair, field, cfg, stats, observer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::VectorField;
    use crate::orbit_algebra::tests::SO3_INFO;
    use crate::{LiePoisson, Method, Simulation, SystemInfo};
    use nalgebra::{Const, SMatrix, SVector};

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
    fn fixed_steps<P: EmbeddedPair<Const<N>>, F: VectorField<N>, const N: usize>(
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
            let (mut x1, mut k_next) = (x, k1);
            let err = pair.attempt(field, step, &x, &k1, &mut x1, &mut k_next, &mut stats);
            assert!(err.is_finite());
            x = x1;
            k1 = k_next;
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

    fn pair_45<F: VectorField<N>, const N: usize>(f: &F, x0: &SVector<f64, N>) -> Rkmk45<Const<N>> {
        Rkmk45::for_field(f, 0.0, x0, tol()).unwrap()
    }

    fn pair_853<F: VectorField<N>, const N: usize>(
        f: &F,
        x0: &SVector<f64, N>,
    ) -> Rkmk853<Const<N>> {
        Rkmk853::for_field(f, 0.0, x0, tol()).unwrap()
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
