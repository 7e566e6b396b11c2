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

use nalgebra::Complex;

use super::gauss_tableau::GaussTableau;
use super::lu::Lu;
use super::newton::{self, Monitor, NewtonSettings, Verdict};
use super::{FixedStepper, hermite_dense};
use crate::dense::StepPolynomial;
use crate::dim::VectorFieldOf;
use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, U1, zeros, zeros_square};
use crate::{Error, Stats};

/// The Gauss–Legendre stepper with `S` stages for states of dimension `D`, with every buffer
/// of a step (stage increments, their values of `f`, residuals, corrections, the Jacobian and
/// the factorizations) allocated once for the run.
pub(crate) struct Collocation<D: Dim, const S: usize>
where
    DefaultAllocator: DimAlloc<D>,
{
    tableau: GaussTableau<S>,
    settings: NewtonSettings,
    /// The previous step's stage increments, for the starting guess and the dense output.
    previous_z: [OVector<f64, D>; S],
    /// The previous step's size (`None` before the first step).
    previous_h: Option<f64>,
    /// `I - h λ J` for the real eigenvalue, refactored in place every step (if the tableau has
    /// one).
    real_lu: Lu<f64, D>,
    /// `I - h λ J` for the representative of the complex pair (if the tableau has one).
    pair_lu: Lu<Complex<f64>, D>,
    /// The Jacobian at the step's start.
    jacobian: OMatrix<f64, D, D>,
    /// The stage increments `Z_i`, the values `F_i = f(t + c_i h, x + Z_i)`, the residuals
    /// `G_i` and the corrections `ΔZ_i` of the current iteration.
    z: [OVector<f64, D>; S],
    f: [OVector<f64, D>; S],
    g: [OVector<f64, D>; S],
    dz: [OVector<f64, D>; S],
    /// A stage input `x + Z_i`, and the transformed residual and solution of the real block.
    y: OVector<f64, D>,
    rhs: OVector<f64, D>,
    w: OVector<f64, D>,
    /// The transformed residual and solution of the complex block.
    complex_rhs: OVector<Complex<f64>, D>,
    complex_w: OVector<Complex<f64>, D>,
}

impl<D: Dim, const S: usize> Collocation<D, S>
where
    DefaultAllocator: DimAlloc<D>,
{
    pub(crate) fn new(tableau: GaussTableau<S>, settings: NewtonSettings, d: D) -> Self {
        let stages = || std::array::from_fn(|_| zeros(d));
        let complex =
            || OVector::<Complex<f64>, D>::from_element_generic(d, U1, Complex::new(0.0, 0.0));
        Collocation {
            tableau,
            settings,
            previous_z: stages(),
            previous_h: None,
            real_lu: Lu::empty(d),
            pair_lu: Lu::empty(d),
            jacobian: zeros_square(d),
            z: stages(),
            f: stages(),
            g: stages(),
            dz: stages(),
            y: zeros(d),
            rhs: zeros(d),
            w: zeros(d),
            complex_rhs: complex(),
            complex_w: complex(),
        }
    }

    /// The starting guess for the stage increments of a step of size `h`, into `z`.
    #[inline]
    fn starting_guess(&mut self, h: f64) {
        match self.previous_h {
            None => {
                for zj in &mut self.z {
                    zj.fill(0.0);
                }
            }
            Some(h_prev) => {
                let r = h / h_prev;
                let e = if r == 1.0 {
                    self.tableau.extrapolate_equal
                } else {
                    self.tableau.extrapolation(r)
                };
                let n = self.y.nrows();
                for (j, acc) in self.z.iter_mut().enumerate() {
                    for c in 0..n {
                        let mut v = 0.0;
                        for (i, zi) in self.previous_z.iter().enumerate() {
                            v += zi[c] * e[j][i];
                        }
                        acc[c] = v;
                    }
                }
            }
        }
    }
}

/// `max_i |v_i|`, NaN if any component is NaN (nalgebra's `amax` skips NaNs, which would let a
/// NaN stage pass as converged).
#[inline(always)]
fn max_abs<D: Dim>(v: &OVector<f64, D>) -> f64
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut m = 0.0f64;
    let mut nan = false;
    for x in v.iter() {
        let a = x.abs();
        m = if a > m { a } else { m };
        nan |= a.is_nan();
    }
    if nan { f64::NAN } else { m }
}

/// `max(a, b)` that keeps a NaN from either side (`f64::max` drops it).
#[inline(always)]
fn nan_max(a: f64, b: f64) -> f64 {
    if b > a || b.is_nan() { b } else { a }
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

impl<D: Dim, const S: usize> FixedStepper<D> for Collocation<D, S>
where
    DefaultAllocator: DimAlloc<D>,
{
    // Index loops over stages and components: they spell out the summation order, which is the
    // order the results' bits depend on, the same at every dimension.
    #[allow(clippy::needless_range_loop)]
    fn step<F: VectorFieldOf<D> + ?Sized>(
        &mut self,
        field: &F,
        t: f64,
        h: f64,
        x: &OVector<f64, D>,
        step: usize,
        stats: &mut Stats,
        increment: &mut OVector<f64, D>,
    ) -> Result<(), Error> {
        let n = x.nrows();
        newton::jacobian_into(field, t, x, &mut self.jacobian, stats);
        let tab = &self.tableau;
        let j = &self.jacobian;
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

        let times: [f64; S] = std::array::from_fn(|i| t + self.tableau.c()[i] * h);
        let x_scale = x.amax();
        self.starting_guess(h);
        let tab = &self.tableau;
        let a = tab.a();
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
                for c in 0..n {
                    self.y[c] = x[c] + self.z[i][c];
                }
                field.derivative_into(times[i], &self.y, &mut self.f[i]);
            }
            stats.evaluations += S;
            // Residual of the stage equations, G_i = -Z_i + h sum_j a_ij F_j.
            residual = 0.0;
            for i in 0..S {
                let acc = &mut self.g[i];
                for c in 0..n {
                    let mut v = -self.z[i][c];
                    for jj in 0..S {
                        v += self.f[jj][c] * (h * a[i][jj]);
                    }
                    acc[c] = v;
                }
                residual = nan_max(residual, max_abs(acc));
            }
            if !residual.is_finite() {
                stats.newton_iterations += iterations;
                return Err(not_converged(t, step, h, residual, iterations));
            }
            // Solve (I - h A⊗J) ΔZ = G through the eigen-decomposition of A.
            for dzi in &mut self.dz {
                dzi.fill(0.0);
            }
            if let Some(m) = &tab.real {
                for c in 0..n {
                    let mut v = 0.0;
                    for (gi, &k) in self.g.iter().zip(&m.tinv_row) {
                        v += gi[c] * k;
                    }
                    self.rhs[c] = v;
                }
                self.real_lu.solve_into(&self.rhs, &mut self.w);
                for (dzi, &k) in self.dz.iter_mut().zip(&m.t_col) {
                    for c in 0..n {
                        dzi[c] += self.w[c] * k;
                    }
                }
            }
            if let Some(m) = &tab.pair {
                self.complex_rhs.fill(Complex::new(0.0, 0.0));
                for (gi, &k) in self.g.iter().zip(&m.tinv_row) {
                    for (acc, &v) in self.complex_rhs.iter_mut().zip(gi.iter()) {
                        *acc += k * v;
                    }
                }
                self.pair_lu
                    .solve_into(&self.complex_rhs, &mut self.complex_w);
                for (dzi, &k) in self.dz.iter_mut().zip(&m.t_col) {
                    for (d, wr) in dzi.iter_mut().zip(self.complex_w.iter()) {
                        // The conjugate partner contributes the conjugate: 2 Re(c w).
                        *d += 2.0 * (k.re * wr.re - k.im * wr.im);
                    }
                }
            }
            let mut step_size = 0.0f64;
            let mut z_size = 0.0f64;
            for i in 0..S {
                for c in 0..n {
                    self.z[i][c] += self.dz[i][c];
                }
                step_size = nan_max(step_size, max_abs(&self.dz[i]));
                z_size = nan_max(z_size, max_abs(&self.z[i]));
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
        std::mem::swap(&mut self.z, &mut self.previous_z);
        self.previous_h = Some(h);
        let b = tab.b();
        for c in 0..n {
            let mut v = 0.0;
            for i in 0..S {
                v += self.f[i][c] * (h * b[i]);
            }
            increment[c] = v;
        }
        Ok(())
    }

    /// The collocation polynomial (degree `S`, through `x0` and the stage values; no
    /// evaluations) for `S >= 2`; the midpoint rule's is a straight line, so it gets the cubic
    /// Hermite interpolant instead (two evaluations).
    fn dense<F: VectorFieldOf<D> + ?Sized>(
        &self,
        field: &F,
        t: f64,
        h: f64,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        stats: &mut Stats,
    ) -> StepPolynomial<D> {
        match self.previous_h {
            Some(_) if S >= 2 => {
                StepPolynomial::from_collocation(t, h, x0, &self.previous_z, self.tableau.c())
            }
            _ => hermite_dense(field, t, h, x0, x1, stats),
        }
    }
}
