//! Dense output: the interpolant of one step, a polynomial in `theta = (t - t0) / h`, stored in
//! the power basis `x(t0 + theta h) = sum_j a_j theta^j` (evaluated by Horner's rule).
//!
//! Every method's continuous extension is converted to this one form:
//! - Hairer's nested form (DOPRI5's and DOP853's `CONTD5`/`CONTD8`, and the cubic Hermite
//!   interpolant in the same layout) `r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + ...)))`,
//!   by [`StepPolynomial::from_nested`];
//! - the collocation polynomial of the Gauss methods, through `x0` at `theta = 0` and the stage
//!   values `x0 + Z_i` at `theta = c_i`, by [`StepPolynomial::from_collocation`].
//!
//! On `[0, 1]` the power basis of degree at most 7 loses nothing measurable against the nested
//! form: `a_0 = x0`, and the other coefficients are `O(h |f|)` increments whose rounding is far
//! below the interpolation error (tested against the nested evaluation).

use crate::dim::{DefaultAllocator, Dim, DimAlloc, OMatrix, OVector, U8};

/// The largest degree of a step's interpolant (DOP853's, 7).
pub(crate) const MAX_DEGREE: usize = 7;

/// The interpolant of one step from `t0` to `t0 + h`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StepPolynomial<D: Dim>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// Start of the step.
    pub(crate) t0: f64,
    /// The step size the method used (`theta = (t - t0) / h`).
    pub(crate) h: f64,
    /// Number of coefficients in use (degree + 1).
    len: usize,
    /// Power-basis coefficients in `theta`, lowest first: column `j` is `a_j` (one allocation
    /// for a run-time dimension).
    a: OMatrix<f64, D, U8>,
}

impl<const N: usize> Copy for StepPolynomial<nalgebra::Const<N>> {}

impl<D: Dim> StepPolynomial<D>
where
    DefaultAllocator: DimAlloc<D>,
{
    /// From Hairer's nested coefficients `r[0] + theta (r[1] + (1 - theta) (r[2] + theta (...)))`
    /// (`r.len() <= MAX_DEGREE + 1`; the factors alternate `theta`, `1 - theta`, starting with
    /// `theta` after `r[0]`).
    pub(crate) fn from_nested(t0: f64, h: f64, r: &[&OVector<f64, D>]) -> Self {
        debug_assert!(!r.is_empty() && r.len() <= MAX_DEGREE + 1);
        let m = r.len();
        let d = r[0].shape_generic().0;
        let n = r[0].nrows();
        // Inside out: p = r[m-1]; p = r[j] + w_j p with w_j = theta (j even) or 1 - theta.
        let mut a = OMatrix::<f64, D, U8>::zeros_generic(d, nalgebra::Const::<8>);
        a.set_column(0, r[m - 1]);
        let mut len = 1;
        for j in (0..m - 1).rev() {
            // p <- w p, with w = theta (shift) or 1 - theta (p - shift p), per component, with
            // the roundings of the vector expressions.
            for i in 0..n {
                let mut shifted = [0.0f64; MAX_DEGREE + 1];
                for k in 0..len {
                    shifted[k + 1] = a[(i, k)];
                }
                if j % 2 == 0 {
                    for k in 0..=len {
                        a[(i, k)] = shifted[k];
                    }
                } else {
                    for k in 0..=len {
                        a[(i, k)] -= shifted[k];
                    }
                }
                a[(i, 0)] += r[j][i];
            }
            len += 1;
        }
        StepPolynomial { t0, h, len, a }
    }

    /// The cubic Hermite interpolant of `(x0, f0)` at `t0` and `(x1, f1)` at `t0 + h`, in
    /// Hairer's layout: `r = [x0, d, h f0 - d, d - h f1 - (h f0 - d)]`, `d = x1 - x0`.
    pub(crate) fn hermite(
        t0: f64,
        h: f64,
        x0: &OVector<f64, D>,
        x1: &OVector<f64, D>,
        f0: &OVector<f64, D>,
        f1: &OVector<f64, D>,
    ) -> Self {
        let d = x1 - x0;
        let r3 = f0 * h - &d;
        let r4 = &d - f1 * h - &r3;
        Self::from_nested(t0, h, &[x0, &d, &r3, &r4])
    }

    /// The collocation polynomial of an `S`-stage method: degree `S`, through `x0` at `theta = 0`
    /// and `x0 + z[i]` at `theta = c[i]` (the nodes are distinct and nonzero).
    pub(crate) fn from_collocation<const S: usize>(
        t0: f64,
        h: f64,
        x0: &OVector<f64, D>,
        z: &[OVector<f64, D>; S],
        c: &[f64; S],
    ) -> Self {
        debug_assert!(S <= MAX_DEGREE);
        let d = x0.shape_generic().0;
        let n = x0.nrows();
        let mut a = OMatrix::<f64, D, U8>::zeros_generic(d, nalgebra::Const::<8>);
        a.set_column(0, x0);
        for i in 0..S {
            // l_i(theta) = theta prod_{j != i} (theta - c_j) / (c_i prod_{j != i} (c_i - c_j)),
            // which is 1 at c_i and 0 at 0 and at the other nodes.
            let mut l = [0.0f64; MAX_DEGREE + 1];
            l[1] = 1.0;
            let mut deg = 1;
            let mut scale = c[i];
            for (j, &cj) in c.iter().enumerate() {
                if j == i {
                    continue;
                }
                for k in (1..=deg + 1).rev() {
                    l[k] = l[k - 1] - cj * l[k];
                }
                l[0] *= -cj;
                deg += 1;
                scale *= c[i] - cj;
            }
            for k in 1..=deg {
                let w = l[k] / scale;
                for r in 0..n {
                    a[(r, k)] += z[i][r] * w;
                }
            }
        }
        StepPolynomial {
            t0,
            h,
            len: S + 1,
            a,
        }
    }

    /// The interpolated state at time `t` (meant for `t` in the step; extrapolates outside).
    #[inline]
    pub(crate) fn at(&self, t: f64) -> OVector<f64, D> {
        let theta = (t - self.t0) / self.h;
        let mut p = self.a.column(self.len - 1).into_owned();
        for k in (0..self.len - 1).rev() {
            for i in 0..p.nrows() {
                p[i] = p[i] * theta + self.a[(i, k)];
            }
        }
        p
    }

    /// End of the step.
    pub(crate) fn t1(&self) -> f64 {
        self.t0 + self.h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    type V2 = SVector<f64, 2>;

    /// The nested form evaluated directly, as DOP853's CONTD8 does.
    fn nested(r: &[V2], theta: f64) -> V2 {
        let mut p = r[r.len() - 1];
        for j in (0..r.len() - 1).rev() {
            let w = if j % 2 == 0 { theta } else { 1.0 - theta };
            p = r[j] + p * w;
        }
        p
    }

    #[test]
    fn power_basis_agrees_with_the_nested_form() {
        let r: Vec<V2> = (0..8)
            .map(|k| V2::new(1.0 / (k as f64 + 1.0), (k as f64 * 0.7).sin()))
            .collect();
        for m in 1..=8 {
            let refs: Vec<&V2> = r[..m].iter().collect();
            let p = StepPolynomial::from_nested(0.5, 0.25, &refs);
            for i in 0..=10 {
                let theta = i as f64 / 10.0;
                let d = p.at(0.5 + 0.25 * theta) - nested(&r[..m], theta);
                assert!(d.amax() < 1e-14, "m = {m}, theta = {theta}: {d}");
            }
        }
    }

    /// Hermite reproduces cubics exactly: x(t) = t^3 - 2t, over [1, 1.5].
    #[test]
    fn hermite_is_exact_for_cubics() {
        let x = |t: f64| V2::new(t * t * t - 2.0 * t, 3.0 * t);
        let f = |t: f64| V2::new(3.0 * t * t - 2.0, 3.0);
        let p = StepPolynomial::hermite(1.0, 0.5, &x(1.0), &x(1.5), &f(1.0), &f(1.5));
        for i in 0..=8 {
            let t = 1.0 + 0.5 * i as f64 / 8.0;
            assert!((p.at(t) - x(t)).amax() < 1e-14, "t = {t}");
        }
    }

    /// The collocation polynomial interpolates its nodes, and reproduces polynomials of its
    /// degree: x(t) = (t - 0.2)^3 with nodes 0.1, 0.5, 0.9 over [0, 2].
    #[test]
    fn collocation_polynomial_interpolates_the_stages() {
        let x = |t: f64| V2::new((t - 0.2).powi(3), 1.0 - t * t);
        let (t0, h) = (0.0, 2.0);
        let c = [0.1, 0.5, 0.9];
        let z: [V2; 3] = std::array::from_fn(|i| x(t0 + c[i] * h) - x(t0));
        let p = StepPolynomial::from_collocation(t0, h, &x(t0), &z, &c);
        for i in 0..=8 {
            let t = t0 + h * i as f64 / 8.0;
            assert!((p.at(t) - x(t)).amax() < 1e-13, "t = {t}");
        }
        assert_eq!(p.t1(), 2.0);
    }
}
