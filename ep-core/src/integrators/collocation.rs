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
//! [`tableau`](super::tableau)): per iteration the residual `G = -Z + h (A ⊗ I) F` is transformed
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

use nalgebra::{Complex, SMatrix, SVector};

use super::lu::Lu;
use super::newton::{self, Monitor, NewtonSettings, Verdict};
use super::tableau::GaussTableau;
use super::FixedStepper;
use crate::{Error, Stats, VectorField};

/// The Gauss–Legendre stepper with `S` stages for states of size `N`.
pub(crate) struct Collocation<const N: usize, const S: usize> {
    tableau: GaussTableau<S>,
    settings: NewtonSettings,
    /// The previous step's stage increments and step size, for the starting guess.
    previous: Option<([SVector<f64, N>; S], f64)>,
}

impl<const N: usize, const S: usize> Collocation<N, S> {
    pub(crate) fn new(tableau: GaussTableau<S>, settings: NewtonSettings) -> Self {
        Collocation {
            tableau,
            settings,
            previous: None,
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

/// The Newton matrices of one step, factored: `I - h λ J` for the real eigenvalue and for the
/// representative of the complex pair (whichever the tableau has).
struct Factors<const N: usize> {
    real: Option<Lu<f64, N>>,
    pair: Option<Lu<Complex<f64>, N>>,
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
        let identity = SMatrix::<f64, N, N>::identity();
        let factors = Factors {
            real: match &tab.real {
                Some(m) => Some(Lu::factor(identity - j * (h * m.lambda)).ok_or_else(|| singular(t))?),
                None => None,
            },
            pair: match &tab.pair {
                Some(m) => {
                    let hl = m.lambda * h;
                    let mat = SMatrix::<Complex<f64>, N, N>::from_fn(|r, c| {
                        let d = if r == c { 1.0 } else { 0.0 };
                        Complex::new(d, 0.0) - hl * j[(r, c)]
                    });
                    Some(Lu::factor(mat).ok_or_else(|| singular(t))?)
                }
                None => None,
            },
        };
        stats.factorizations += usize::from(factors.real.is_some()) + usize::from(factors.pair.is_some());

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
                residual = residual.max(acc.amax());
                g[i] = acc;
            }
            if !residual.is_finite() {
                stats.newton_iterations += iterations;
                return Err(not_converged(t, step, h, residual, iterations));
            }
            // Solve (I - h A⊗J) ΔZ = G through the eigen-decomposition of A.
            let mut dz = [SVector::<f64, N>::zeros(); S];
            if let (Some(m), Some(lu)) = (&tab.real, &factors.real) {
                let mut rhs = SVector::<f64, N>::zeros();
                for i in 0..S {
                    rhs += g[i] * m.tinv_row[i];
                }
                let w = lu.solve(&rhs);
                for i in 0..S {
                    dz[i] += w * m.t_col[i];
                }
            }
            if let (Some(m), Some(lu)) = (&tab.pair, &factors.pair) {
                let mut rhs = SVector::<Complex<f64>, N>::zeros();
                for i in 0..S {
                    let c = m.tinv_row[i];
                    for r in 0..N {
                        rhs[r] += c * g[i][r];
                    }
                }
                let w = lu.solve(&rhs);
                for i in 0..S {
                    let c = m.t_col[i];
                    for r in 0..N {
                        // The conjugate partner contributes the conjugate: 2 Re(c w).
                        dz[i][r] += 2.0 * (c.re * w[r].re - c.im * w[r].im);
                    }
                }
            }
            let mut step_size = 0.0f64;
            let mut z_size = 0.0f64;
            for i in 0..S {
                z[i] += dz[i];
                step_size = step_size.max(dz[i].amax());
                z_size = z_size.max(z[i].amax());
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
}
