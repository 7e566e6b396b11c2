//! The gauge-fixed solve of `K(a) xi = b(a)`: row equilibration, substitution of the gauge,
//! and Gaussian elimination with row pivoting on the free columns, kept so that further
//! right-hand sides (the velocity's derivatives, for the exact Jacobian) go through the same
//! elimination: factor once, solve many.
//!
//! Written once for every nalgebra dimension `D`: the matrices are `OMatrix<f64, D, D>` and the
//! loops run over their column-major slices with the length `d = D.value()`. At `Const<D>` (a
//! compiled system) the storage is a plain array on the stack and `d` a constant after inlining,
//! so the loops unroll and vectorize as over fixed arrays; at `Dyn` (a run-time declaration) the
//! same code runs on heap buffers made once per solve. Both sizes perform the same operations
//! in the same order, so they give the same velocity bit for bit.

use crate::Error;
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

/// Singular values below this fraction of the largest count as zero in the rank tests.
pub(super) const RANK_TOLERANCE: f64 = 1e-11;

/// The largest residual, relative to the equilibrated rows (unit max-norm), that the
/// equations left over after elimination may have for `K(a) xi = b(a)` to count as solvable.
const CONSISTENCY_TOLERANCE: f64 = 1e-8;

/// `max(m, v)` as one `maxsd` (a NaN `v` is skipped; `f64::max`'s NaN rules cost a few
/// instructions per entry, which shows in a loop that runs at every evaluation).
#[inline(always)]
fn larger(m: f64, v: f64) -> f64 {
    if v > m { v } else { m }
}

/// Scale each row of K (column-major, `d × d`) and b to unit max-norm, so that rows whose
/// physics is small (the spin rows carry `lambda`, about 1e-15 of the mass terms for a real
/// muon) are judged and solved on the same footing as the others; `inv` receives each row's
/// factor (zero rows keep 1).
#[inline(always)]
fn scale_rows(k: &mut [f64], b: &mut [f64], inv: &mut [f64]) {
    let d = b.len();
    if d == 0 {
        return;
    }
    inv.fill(0.0);
    for col in k.chunks_exact(d) {
        for (m, v) in inv.iter_mut().zip(col) {
            *m = larger(*m, v.abs());
        }
    }
    for s in inv.iter_mut() {
        *s = if *s > 0.0 && s.is_finite() {
            1.0 / *s
        } else {
            1.0
        };
    }
    for col in k.chunks_exact_mut(d) {
        for (v, f) in col.iter_mut().zip(inv.iter()) {
            *v *= f;
        }
    }
    for (v, f) in b.iter_mut().zip(inv.iter()) {
        *v *= f;
    }
}

/// `[K | b]` with every row of K at unit max-norm (zero rows stay zero).
pub(super) fn equilibrated<D: Dim>(
    (mut k, mut b): (OMatrix<f64, D, D>, OVector<f64, D>),
) -> (OMatrix<f64, D, D>, OVector<f64, D>)
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let mut inv = OVector::<f64, D>::zeros_generic(b.shape_generic().0, U1);
    scale_rows(k.as_mut_slice(), b.as_mut_slice(), inv.as_mut_slice());
    (k, b)
}

/// The free columns of the equilibrated `K(a)` (those the gauge does not fix) after Gaussian
/// elimination with row pivoting (the tall `D × nf` LU factorization), with what it takes to
/// apply the same elimination to another right-hand side: the row scaling, the swaps, and the
/// pivot columns that the multipliers are computed from.
pub(super) struct GaugedElimination<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Column-major: rows `0..nf` of the first `nf` columns hold the upper triangular factor;
    /// below its diagonal, column `c` keeps the entries whose quotients by the pivot (on the
    /// diagonal) are step `c`'s multipliers.
    cols: OMatrix<f64, D, D>,
    /// The row swapped with row `c` at step `c`.
    swaps: OVector<usize, D>,
    /// The equilibration factor of each row of `K`.
    row_scale: OVector<f64, D>,
    /// The free velocity components in order (the first `nf` entries).
    free: OVector<usize, D>,
    /// The number of free components.
    nf: usize,
}

impl<D: Dim> GaugedElimination<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Solve `K xi = b` with the gauge components fixed, keeping the elimination.
    ///
    /// The gauge values are substituted (`xi_i = v_i` for each `(i, v)`), which leaves the tall
    /// system `K_free xi_free = b - K_gauge v` of `D` equations in the `nf` free components.
    /// A free column without a pivot above `RANK_TOLERANCE` (after row equilibration) is
    /// [`Error::GaugeDoesNotFixVelocity`]; the equations left over after elimination must hold
    /// to `CONSISTENCY_TOLERANCE`, or the result is [`Error::InconsistentConstraint`].
    #[inline(always)]
    pub(super) fn solve(
        (mut k, mut rhs): (OMatrix<f64, D, D>, OVector<f64, D>),
        gauge: &[(usize, f64)],
    ) -> Result<(Self, OVector<f64, D>), Error> {
        let dim = rhs.shape_generic().0;
        let d = dim.value();
        let mut row_scale = OVector::<f64, D>::zeros_generic(dim, U1);
        scale_rows(
            k.as_mut_slice(),
            rhs.as_mut_slice(),
            row_scale.as_mut_slice(),
        );
        let k = k.as_slice();
        let rhs_s = rhs.as_mut_slice();
        let mut xi = OVector::<f64, D>::from_element_generic(dim, U1, f64::NAN);
        let fixed = |i: usize| gauge.iter().any(|&(g, _)| g == i);
        for &(i, v) in gauge {
            xi[i] = v;
        }
        // The free components in order, their columns first in `cols`; `rhs = b - K_gauge v`.
        let mut free = OVector::<usize, D>::from_element_generic(dim, U1, 0);
        let mut nf = 0;
        for i in 0..d {
            if !fixed(i) {
                free[nf] = i;
                nf += 1;
            }
        }
        let mut cols = OMatrix::<f64, D, D>::zeros_generic(dim, dim);
        {
            let c_s = cols.as_mut_slice();
            for (c, &i) in free.as_slice()[..nf].iter().enumerate() {
                c_s[c * d..(c + 1) * d].copy_from_slice(&k[i * d..(i + 1) * d]);
            }
        }
        for i in 0..d {
            if fixed(i) {
                let v = xi[i];
                for (value, kr) in rhs_s.iter_mut().zip(&k[i * d..(i + 1) * d]) {
                    *value -= kr * v;
                }
            }
        }
        // After equilibration every nonzero row of K has max-norm 1.
        let scale = k.iter().fold(0.0f64, |m, v| larger(m, v.abs()));
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(Error::GaugeDoesNotFixVelocity {
                free_directions: nf,
            });
        }
        let mut swaps = OVector::<usize, D>::from_element_generic(dim, U1, 0);
        let mut factors = OVector::<f64, D>::zeros_generic(dim, U1);
        eliminate(
            cols.as_mut_slice(),
            nf,
            scale,
            rhs_s,
            swaps.as_mut_slice(),
            factors.as_mut_slice(),
        )?;
        let residual = rhs_s[nf..].iter().fold(0.0f64, |m, r| {
            if r.is_nan() {
                f64::NAN
            } else {
                larger(m, r.abs())
            }
        });
        if residual.is_nan() || residual > CONSISTENCY_TOLERANCE {
            return Err(Error::InconsistentConstraint { residual });
        }
        // `factors` is free again: the back substitution's result.
        let y = factors.as_mut_slice();
        back_substitute(cols.as_slice(), nf, rhs_s, y);
        for (c, &i) in free.as_slice()[..nf].iter().enumerate() {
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
    fn forward(&self, rhs: &mut [f64], factors: &mut [f64]) {
        let d = rhs.len();
        let cols = self.cols.as_slice();
        for c in 0..self.nf {
            let p = self.swaps[c];
            if p != c {
                rhs.swap(c, p);
            }
            let column = &cols[c * d..(c + 1) * d];
            multipliers(column, c, factors);
            let top = rhs[c];
            for (v, f) in rhs.iter_mut().zip(factors.iter()) {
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
    pub(super) fn velocity_derivatives<A: Dim>(
        &self,
        residual_a: &OMatrix<f64, D, A>,
    ) -> OMatrix<f64, D, A>
    where
        DefaultAllocator: Allocator<D, A>,
    {
        let (dim, a_dim) = residual_a.shape_generic();
        let d = dim.value();
        let mut out = OMatrix::<f64, D, A>::zeros_generic(dim, a_dim);
        let mut rhs = OVector::<f64, D>::zeros_generic(dim, U1);
        let mut factors = OVector::<f64, D>::zeros_generic(dim, U1);
        let mut y = OVector::<f64, D>::zeros_generic(dim, U1);
        let free = &self.free.as_slice()[..self.nf];
        let residual = residual_a.as_slice();
        for l in 0..a_dim.value() {
            let column = &residual[l * d..(l + 1) * d];
            for ((v, r), s) in rhs
                .as_mut_slice()
                .iter_mut()
                .zip(column)
                .zip(self.row_scale.as_slice())
            {
                *v = -r * s;
            }
            self.forward(rhs.as_mut_slice(), factors.as_mut_slice());
            back_substitute(
                self.cols.as_slice(),
                self.nf,
                rhs.as_slice(),
                y.as_mut_slice(),
            );
            for (c, &i) in free.iter().enumerate() {
                out[(i, l)] = y[c];
            }
        }
        out
    }
}

/// Step `c`'s multipliers from its pivot column (length `d`): `column[r] / column[c]` below
/// the pivot row, zero at and above it (so the updates run over whole columns and vectorize).
#[inline(always)]
fn multipliers(column: &[f64], c: usize, factors: &mut [f64]) {
    let inv = 1.0 / column[c];
    for (r, (f, v)) in factors.iter_mut().zip(column).enumerate() {
        *f = if r > c { v * inv } else { 0.0 };
    }
}

/// Eliminate the free columns (the first `nf` of the column-major `d × d` `cols`, `d` the
/// length of `rhs`) with row pivoting, in place, and with them the right-hand side `rhs` in the
/// same loop (the velocity solve's hot path; further right-hand sides go through
/// [`GaugedElimination::forward`], which repeats exactly these operations). The row swapped
/// with row `c` is recorded in `swaps[c]`; the multipliers need no storage: column `c` keeps
/// its pivot on the diagonal and, below it, the entries they are computed from (later steps
/// neither update nor swap it). `factors` is scratch of length `d`. A column without a pivot
/// above `RANK_TOLERANCE * scale` is [`Error::GaugeDoesNotFixVelocity`].
#[inline(always)]
fn eliminate(
    cols: &mut [f64],
    nf: usize,
    scale: f64,
    rhs: &mut [f64],
    swaps: &mut [usize],
    factors: &mut [f64],
) -> Result<(), Error> {
    let d = rhs.len();
    for c in 0..nf {
        let pivot_col = &cols[c * d..(c + 1) * d];
        let mut p = c;
        for r in c + 1..d {
            if pivot_col[r].abs() > pivot_col[p].abs() {
                p = r;
            }
        }
        let pivot = pivot_col[p];
        if pivot.is_nan() || pivot.abs() <= RANK_TOLERANCE * scale {
            return Err(Error::GaugeDoesNotFixVelocity {
                free_directions: nf - c,
            });
        }
        if p != c {
            for col in cols[c * d..nf * d].chunks_exact_mut(d) {
                col.swap(c, p);
            }
            rhs.swap(c, p);
        }
        swaps[c] = p;
        let (head, tail) = cols.split_at_mut((c + 1) * d);
        multipliers(&head[c * d..], c, factors);
        // Full-length loops (the factors are zero at and above the pivot row) vectorize.
        for col in tail[..(nf - c - 1) * d].chunks_exact_mut(d) {
            let top = col[c];
            for (v, f) in col.iter_mut().zip(factors.iter()) {
                *v -= f * top;
            }
        }
        let top = rhs[c];
        for (v, f) in rhs.iter_mut().zip(factors.iter()) {
            *v -= f * top;
        }
    }
    Ok(())
}

/// Back substitution in the triangular factor (rows `0..nf` of the first `nf` columns of the
/// column-major `cols`): the free components, into `y[..nf]`, from an eliminated right-hand
/// side (its first `nf` entries; the rest are the equations left over).
#[inline(always)]
fn back_substitute(cols: &[f64], nf: usize, rhs: &[f64], y: &mut [f64]) {
    let d = rhs.len();
    y.fill(0.0);
    for c in (0..nf).rev() {
        let mut s = rhs[c];
        for (cc, &yc) in y.iter().enumerate().take(nf).skip(c + 1) {
            s -= cols[cc * d + c] * yc;
        }
        y[c] = s / cols[c * d + c];
    }
}
