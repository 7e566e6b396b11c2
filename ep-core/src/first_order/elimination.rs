//! The gauge-fixed solve of `K(a) xi = b(a)`: row equilibration, substitution of the gauge,
//! and Gaussian elimination with row pivoting on the free columns, kept so that further
//! right-hand sides (the velocity's derivatives, for the exact Jacobian) go through the same
//! elimination: factor once, solve many. Everything is plain arrays on the stack, because the
//! solve runs at every evaluation of a flow.

use crate::Error;
use nalgebra::{ArrayStorage, SMatrix, SVector};

/// Singular values below this fraction of the largest count as zero in the rank tests.
pub(super) const RANK_TOLERANCE: f64 = 1e-11;

/// The largest residual, relative to the equilibrated rows (unit max-norm), that the
/// equations left over after elimination may have for `K(a) xi = b(a)` to count as solvable.
const CONSISTENCY_TOLERANCE: f64 = 1e-8;

/// `max(m, v)` as one `maxsd` (a NaN `v` is skipped; `f64::max`'s NaN rules cost a few
/// instructions per entry, which shows in a loop that runs at every evaluation).
#[inline(always)]
fn larger(m: f64, v: f64) -> f64 {
    if v > m {
        v
    } else {
        m
    }
}

/// The factor scaling each row of K (column-major `cols[col][row]`) to unit max-norm, so that
/// rows whose physics is small (the spin rows carry `lambda`, about 1e-15 of the mass terms for
/// a real muon) are judged and solved on the same footing as the others. Zero rows keep 1.
#[inline(always)]
fn row_scales<const D: usize>(cols: &[[f64; D]; D]) -> [f64; D] {
    let mut row_max = [0.0f64; D];
    for col in cols {
        for (m, v) in row_max.iter_mut().zip(col) {
            *m = larger(*m, v.abs());
        }
    }
    std::array::from_fn(|r| {
        let s = row_max[r];
        if s > 0.0 && s.is_finite() {
            1.0 / s
        } else {
            1.0
        }
    })
}

/// `K` and `b` with each row scaled by [`row_scales`], as column-major arrays.
#[inline(always)]
fn scale_rows<const D: usize>(
    (k, b): (SMatrix<f64, D, D>, SVector<f64, D>),
) -> ([[f64; D]; D], [f64; D], [f64; D]) {
    let mut cols: [[f64; D]; D] = k.data.0;
    let mut rhs: [f64; D] = b.data.0[0];
    let inv = row_scales(&cols);
    for col in cols.iter_mut() {
        for (v, f) in col.iter_mut().zip(&inv) {
            *v *= f;
        }
    }
    for (v, f) in rhs.iter_mut().zip(&inv) {
        *v *= f;
    }
    (cols, rhs, inv)
}

/// `[K | b]` with every row of K at unit max-norm (zero rows stay zero).
pub(super) fn equilibrated<const D: usize>(
    constraint: (SMatrix<f64, D, D>, SVector<f64, D>),
) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
    let (cols, rhs, _) = scale_rows(constraint);
    (
        SMatrix::from_data(ArrayStorage(cols)),
        SVector::from_data(ArrayStorage([rhs])),
    )
}

/// The free columns of the equilibrated `K(a)` (those the gauge does not fix) after Gaussian
/// elimination with row pivoting (the tall `D × nf` LU factorization), with what it takes to
/// apply the same elimination to another right-hand side: the row scaling, the swaps, and the
/// pivot columns that the multipliers are computed from.
pub(super) struct GaugedElimination<const D: usize> {
    /// Column-major `cols[c][row]`: rows `0..nf` of the first `nf` columns hold the upper
    /// triangular factor; below its diagonal, column `c` keeps the entries whose quotients by
    /// the pivot (on the diagonal) are step `c`'s multipliers.
    cols: [[f64; D]; D],
    /// The row swapped with row `c` at step `c`.
    swaps: [usize; D],
    /// The equilibration factor of each row of `K`.
    row_scale: [f64; D],
    /// The free velocity components in order (the first `nf` entries).
    free: [usize; D],
    /// The number of free components.
    nf: usize,
}

impl<const D: usize> GaugedElimination<D> {
    /// Solve `K xi = b` with the gauge components fixed, keeping the elimination.
    ///
    /// The gauge values are substituted (`xi_i = v_i` for each `(i, v)`), which leaves the tall
    /// system `K_free xi_free = b - K_gauge v` of `D` equations in the `nf` free components.
    /// A free column without a pivot above `RANK_TOLERANCE` (after row equilibration) is
    /// [`Error::GaugeDoesNotFixVelocity`]; the equations left over after elimination must hold
    /// to `CONSISTENCY_TOLERANCE`, or the result is [`Error::InconsistentConstraint`].
    #[inline(always)]
    pub(super) fn solve(
        constraint: (SMatrix<f64, D, D>, SVector<f64, D>),
        gauge: &[(usize, f64)],
    ) -> Result<(Self, SVector<f64, D>), Error> {
        let (k, mut rhs, row_scale) = scale_rows(constraint);
        let mut xi = SVector::<f64, D>::repeat(f64::NAN);
        let mut fixed = [false; D];
        for &(i, v) in gauge {
            xi[i] = v;
            fixed[i] = true;
        }
        // Column-major `cols[c][row]` for the free components, in order; `rhs = b - K_gauge v`.
        let mut free = [0usize; D];
        let mut nf = 0;
        for (i, &f) in fixed.iter().enumerate() {
            if !f {
                free[nf] = i;
                nf += 1;
            }
        }
        // Plain local arrays throughout (moved into the result at the end): LLVM unrolls and
        // vectorizes loops over locals with the constant size `D` much better than over fields.
        let mut cols = [[0.0f64; D]; D];
        for (c, &i) in free[..nf].iter().enumerate() {
            cols[c] = k[i];
        }
        for (i, &f) in fixed.iter().enumerate() {
            if f {
                let v = xi[i];
                for (value, kr) in rhs.iter_mut().zip(&k[i]) {
                    *value -= kr * v;
                }
            }
        }
        // After equilibration every nonzero row of K has max-norm 1.
        let scale = k.iter().flatten().fold(0.0f64, |m, v| larger(m, v.abs()));
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(Error::GaugeDoesNotFixVelocity {
                free_directions: nf,
            });
        }
        let mut swaps = [0usize; D];
        eliminate(&mut cols, nf, scale, &mut rhs, &mut swaps)?;
        let residual = rhs[nf..].iter().fold(0.0f64, |m, r| {
            if r.is_nan() {
                f64::NAN
            } else {
                larger(m, r.abs())
            }
        });
        if residual.is_nan() || residual > CONSISTENCY_TOLERANCE {
            return Err(Error::InconsistentConstraint { residual });
        }
        let y = back_substitute(&cols, nf, &rhs);
        for (c, &i) in free[..nf].iter().enumerate() {
            xi[i] = y[c];
        }
        if xi.iter().all(|v| v.is_finite()) {
            let elimination = GaugedElimination {
                cols,
                swaps,
                row_scale,
                free,
                nf,
            };
            Ok((elimination, xi))
        } else {
            Err(Error::GaugeDoesNotFixVelocity { free_directions: 1 })
        }
    }

    /// Apply the elimination's swaps and multipliers to an (equilibrated) right-hand side:
    /// exactly the operations [`eliminate`] applied to the velocity's right-hand side.
    #[inline(always)]
    fn forward(&self, rhs: &mut [f64; D]) {
        for c in 0..self.nf {
            let p = self.swaps[c];
            if p != c {
                rhs.swap(c, p);
            }
            let column = &self.cols[c];
            let inv = 1.0 / column[c];
            let factors: [f64; D] =
                std::array::from_fn(|r| if r > c { column[r] * inv } else { 0.0 });
            let top = rhs[c];
            for (v, f) in rhs.iter_mut().zip(&factors) {
                *v -= f * top;
            }
        }
    }

    /// The velocity's derivatives `dxi/da` (`D × A`) from `∂R/∂a` (`R = K xi - b`, at the
    /// solved xi): column `l` solves `K dxi_l = -∂R/∂a_l` with the gauge components held fixed
    /// (zero), through the same elimination and pivot rows as the velocity itself. The `g`
    /// equations left over are not used: where the constraint is solvable for every `a` near
    /// this one (for the systems here `b(a)` lies in the range of `K(a)` identically), they
    /// hold for the derivative too, and the pivot rows determine it.
    pub(super) fn velocity_derivatives<const A: usize>(
        &self,
        residual_a: &SMatrix<f64, D, A>,
    ) -> SMatrix<f64, D, A> {
        let mut out = SMatrix::<f64, D, A>::zeros();
        for l in 0..A {
            let column = residual_a.column(l);
            let mut rhs: [f64; D] = std::array::from_fn(|r| -column[r] * self.row_scale[r]);
            self.forward(&mut rhs);
            let y = back_substitute(&self.cols, self.nf, &rhs);
            for (c, &i) in self.free[..self.nf].iter().enumerate() {
                out[(i, l)] = y[c];
            }
        }
        out
    }
}

/// Eliminate the free columns `cols[..nf]` with row pivoting, in place, and with them the
/// right-hand side `rhs` in the same loop (the velocity solve's hot path; further right-hand
/// sides go through [`GaugedElimination::forward`], which repeats exactly these operations).
/// The row swapped with row `c` is recorded in `swaps[c]`; the multipliers need no storage:
/// column `c` keeps its pivot on the diagonal and, below it, the entries they are computed from
/// (later steps neither update nor swap it). A column without a pivot above
/// `RANK_TOLERANCE * scale` is [`Error::GaugeDoesNotFixVelocity`].
#[inline(always)]
fn eliminate<const D: usize>(
    cols: &mut [[f64; D]; D],
    nf: usize,
    scale: f64,
    rhs: &mut [f64; D],
    swaps: &mut [usize; D],
) -> Result<(), Error> {
    for c in 0..nf {
        let mut p = c;
        for r in c + 1..D {
            if cols[c][r].abs() > cols[c][p].abs() {
                p = r;
            }
        }
        let pivot = cols[c][p];
        if pivot.is_nan() || pivot.abs() <= RANK_TOLERANCE * scale {
            return Err(Error::GaugeDoesNotFixVelocity {
                free_directions: nf - c,
            });
        }
        if p != c {
            for col in cols[c..nf].iter_mut() {
                col.swap(c, p);
            }
            rhs.swap(c, p);
        }
        swaps[c] = p;
        let inv = 1.0 / pivot;
        let (head, tail) = cols.split_at_mut(c + 1);
        let pivot_col = &head[c];
        let factors: [f64; D] =
            std::array::from_fn(|r| if r > c { pivot_col[r] * inv } else { 0.0 });
        // Full-length loops (the factors are zero at and above the pivot row) vectorize.
        for col in tail[..nf - c - 1].iter_mut() {
            let top = col[c];
            for (v, f) in col.iter_mut().zip(&factors) {
                *v -= f * top;
            }
        }
        let top = rhs[c];
        for (v, f) in rhs.iter_mut().zip(&factors) {
            *v -= f * top;
        }
    }
    Ok(())
}

/// Back substitution in the triangular factor (rows `0..nf` of `cols[..nf]`): the free
/// components from an eliminated right-hand side (its first `nf` entries; the rest are the
/// equations left over).
#[inline(always)]
fn back_substitute<const D: usize>(cols: &[[f64; D]; D], nf: usize, rhs: &[f64; D]) -> [f64; D] {
    let mut y = [0.0f64; D];
    for c in (0..nf).rev() {
        let mut s = rhs[c];
        for (cc, &yc) in y.iter().enumerate().take(nf).skip(c + 1) {
            s -= cols[cc][c] * yc;
        }
        y[c] = s / cols[c][c];
    }
    y
}
