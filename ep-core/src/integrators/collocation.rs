//! Gauss–Legendre collocation (implicit midpoint, Gauss4, Gauss6) with simplified Newton.
//!
//! A step from `x0` at `t0` with step `h` solves the stage equations for `Z_i = Y_i - x0`:
//!
//! ```text
//! Z_i = h sum_j a_ij f(t0 + c_j h, x0 + Z_j),      i = 1..s
//! x1  = x0 + h sum_i b_i f(t0 + c_i h, x0 + Z_i)
//! ```
//!
//! Newton's matrix `I - h A ⊗ J` is decoupled through `A = T Λ T⁻¹` (see
//! [`gauss_tableau`](super::gauss_tableau)): per iteration the residual `G = -Z + h (A ⊗ I) F` is transformed
//! with `T⁻¹`, each eigenvalue's `N x N` system `(I - h λ J) w = g` is solved with the LU computed
//! once at the step's start, and the correction is transformed back with `T`.
//!
//! The starting guess extrapolates the previous step's collocation polynomial to the new stage
//! times (rescaled when the step size changes, e.g. the shortened last step), which is accurate to
//! `O(h^{s+1})` and typically saves half the iterations; the first step starts from zero.
//!
//! The update uses the `f` values of the last iteration, which were evaluated at an iterate
//! within a few ulps of the converged one; that keeps quadratic invariants to round-off without
//! spending `s` more evaluations per step.

use nalgebra::{Complex, SVector};

use super::gauss_tableau::GaussTableau;
use super::lu::Lu;
use super::newton::{self, Monitor, NewtonSettings, Verdict};
use super::{hermite_dense, FixedStepper};
use crate::dense::StepPolynomial;
use crate::{Error, Stats, VectorField};

/// The Gauss–Legendre stepper with `S` stages for states of size `N`.
pub(crate) struct Collocation<const N: usize, const S: usize> {
    tableau: GaussTableau<S>,
    settings: NewtonSettings,
    /// The previous step's stage increments and step size, for the starting guess.
    previous: Option<([SVector<f64, N>; S], f64)>,
    /// `I - h λ J` for the real eigenvalue, refactored in place every step (if the tableau has
    /// one).
    real_lu: Lu<f64, N>,
    /// `I - h λ J` for the representative of the complex pair (if the tableau has one).
    pair_lu: Lu<Complex<f64>, N>,
}

impl<const N: usize, const S: usize> Collocation<N, S> {
    pub(crate) fn new(tableau: GaussTableau<S>, settings: NewtonSettings) -> Self {
        Collocation {
            tableau,
            settings,
            previous: None,
            real_lu: Lu::empty(),
            pair_lu: Lu::empty(),
        }
    }

    /// The starting guess for the stage increments of a step of size `h`.
    #[inline]
    fn starting_guess(&self, h: f64) -> [SVector<f64, N>; S] {
        match &self.previous {
            None => [SVector::zeros(); S],
            Some((z, h_prev)) => {
                let r = h / h_prev;
                let e = if r == 1.0 {
                    self.tableau.extrapolate_equal
                } else {
                    self.tableau.extrapolation(r)
                };
                std::array::from_fn(|j| {
                    let mut acc = SVector::<f64, N>::zeros();
                    for (i, zi) in z.iter().enumerate() {
                        acc += zi * e[j][i];
                    }
                    acc
                })
            }
        }
    }
}

/// `max_i |v_i|`, NaN if any component is NaN (nalgebra's `amax` skips NaNs, which would let a
/// NaN stage pass as converged).
#[inline(always)]
fn max_abs<const N: usize>(v: &SVector<f64, N>) -> f64 {
    let mut m = 0.0f64;
    let mut nan = false;
    for x in v.iter() {
        let a = x.abs();
        m = if a > m { a } else { m };
        nan |= a.is_nan();
    }
    if nan {
        f64::NAN
    } else {
        m
    }
}

/// `max(a, b)` that keeps a NaN from either side (`f64::max` drops it).
#[inline(always)]
fn nan_max(a: f64, b: f64) -> f64 {
    if b > a || b.is_nan() {
        b
    } else {
        a
    }
}

#[cold]
#[inline(never)]
fn singular(t: f64) -> Error {
    Error::Singular {
        what: "Newton matrix I - h*lambda*J (or a non-finite Jacobian)",
        t,
    }
}

#[cold]
#[inline(never)]
fn not_converged(t: f64, step: usize, h: f64, residual: f64, iterations: usize) -> Error {
    Error::NewtonDidNotConverge {
        t,
        step,
        h,
        residual,
        iterations,
    }
}

impl<const N: usize, const S: usize> FixedStepper<N> for Collocation<N, S> {
    fn step<F: VectorField<N> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &SVector<f64, N>,
        step: usize,
        stats: &mut Stats,
    ) -> Result<SVector<f64, N>, Error> {
        let tab = &self.tableau;
        let j = newton::jacobian(field, t, x, stats);
        if let Some(m) = &tab.real {
            let hl = h * m.lambda;
            let ok = self.real_lu.refactor(|r, c| {
                let d = if r == c { 1.0 } else { 0.0 };
                d - hl * j[(r, c)]
            });
            if !ok {
                return Err(singular(t));
            }
            stats.factorizations += 1;
        }
        if let Some(m) = &tab.pair {
            let hl = m.lambda * h;
            let ok = self.pair_lu.refactor(|r, c| {
                let d = if r == c { 1.0 } else { 0.0 };
                Complex::new(d, 0.0) - hl * j[(r, c)]
            });
            if !ok {
                return Err(singular(t));
            }
            stats.factorizations += 1;
        }

        let times: [f64; S] = std::array::from_fn(|i| t + tab.c()[i] * h);
        let a = tab.a();
        let x_scale = x.amax();
        let mut z = self.starting_guess(h);
        let mut f = [SVector::<f64, N>::zeros(); S];
        let mut monitor = Monitor::new(&self.settings);
        let mut residual = f64::INFINITY;
        let mut iterations = 0;
        loop {
            if iterations == self.settings.max_iterations {
                stats.newton_iterations += iterations;
                return Err(not_converged(t, step, h, residual, iterations));
            }
            iterations += 1;
            for i in 0..S {
                f[i] = field.derivative(times[i], &(x + z[i]));
            }
            stats.evaluations += S;
            // Residual of the stage equations, G_i = -Z_i + h sum_j a_ij F_j.
            let mut g = [SVector::<f64, N>::zeros(); S];
            residual = 0.0;
            for i in 0..S {
                let mut acc = -z[i];
                for jj in 0..S {
                    acc += f[jj] * (h * a[i][jj]);
                }
                residual = nan_max(residual, max_abs(&acc));
                g[i] = acc;
            }
            if !residual.is_finite() {
                stats.newton_iterations += iterations;
                return Err(not_converged(t, step, h, residual, iterations));
            }
            // Solve (I - h A⊗J) ΔZ = G through the eigen-decomposition of A.
            let mut dz = [SVector::<f64, N>::zeros(); S];
            if let Some(m) = &tab.real {
                let mut rhs = SVector::<f64, N>::zeros();
                for (gi, &c) in g.iter().zip(&m.tinv_row) {
                    rhs += gi * c;
                }
                let w = self.real_lu.solve(&rhs);
                for (dzi, &c) in dz.iter_mut().zip(&m.t_col) {
                    *dzi += w * c;
                }
            }
            if let Some(m) = &tab.pair {
                let mut rhs = SVector::<Complex<f64>, N>::zeros();
                for (gi, &c) in g.iter().zip(&m.tinv_row) {
                    for (acc, &v) in rhs.iter_mut().zip(gi.iter()) {
                        *acc += c * v;
                    }
                }
                let w = self.pair_lu.solve(&rhs);
                for (dzi, &c) in dz.iter_mut().zip(&m.t_col) {
                    for (d, wr) in dzi.iter_mut().zip(w.iter()) {
                        // The conjugate partner contributes the conjugate: 2 Re(c w).
                        *d += 2.0 * (c.re * wr.re - c.im * wr.im);
                    }
                }
            }
            let mut step_size = 0.0f64;
            let mut z_size = 0.0f64;
            for i in 0..S {
                z[i] += dz[i];
                step_size = nan_max(step_size, max_abs(&dz[i]));
                z_size = nan_max(z_size, max_abs(&z[i]));
            }
            let scale = x_scale.max(z_size).max(f64::MIN_POSITIVE);
            match monitor.judge(step_size / scale) {
                Verdict::Continue => {}
                Verdict::Converged => break,
                Verdict::Failed => {
                    stats.newton_iterations += iterations;
                    return Err(not_converged(t, step, h, residual, iterations));
                }
            }
        }
        stats.newton_iterations += iterations;
        stats.max_newton_iterations_per_step = stats.max_newton_iterations_per_step.max(iterations);
        self.previous = Some((z, h));
        let b = tab.b();
        let mut increment = SVector::<f64, N>::zeros();
        for i in 0..S {
            increment += f[i] * (h * b[i]);
        }
        Ok(increment)
    }

    /// The collocation polynomial (degree `S`, through `x0` and the stage values; no
    /// evaluations) for `S >= 2`; the midpoint rule's is a straight line, so it gets the cubic
    /// Hermite interpolant instead (two evaluations).
    fn dense<F: VectorField<N> + ?Sized>(
        &self,
        field: &F,
        t: f64,
        h: f64,
        x0: &SVector<f64, N>,
        x1: &SVector<f64, N>,
        stats: &mut Stats,
    ) -> StepPolynomial<N> {
        match &self.previous {
            Some((z, _)) if S >= 2 => {
                StepPolynomial::from_collocation(t, h, x0, z, self.tableau.c())
            }
            _ => hermite_dense(field, t, h, x0, x1, stats),
        }
    }
}
