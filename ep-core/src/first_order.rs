//! First-order (presymplectic) Euler–Poincaré systems: Lagrangians linear in the velocity, like
//! the relativistic spinning particle.
//!
//! For `l = <mu(a), xi> + l0(a)` the Legendre map cannot be inverted; the EP equation becomes
//! the linear constraint `K(a) xi = b(a)` (derived symbolically by `#[euler_poincare]`), whose
//! kernel is the gauge freedom (reparametrization, the spin phase). The declared `gauge(...)`
//! fixes chosen velocity components; [`solve_velocity`] then finds the unique xi, and
//! [`FirstOrderFlow`] integrates the advected quantities together with the group element,
//! `da/dt = -xi.a`, `dg/dt = g xi`, as an ordinary [`VectorField`].

use crate::{Error, SystemInfo, VectorField};
use nalgebra::{ArrayStorage, SMatrix, SVector};

/// Implemented by `#[euler_poincare]` for a Lagrangian linear in the velocity. `A` is the number
/// of advected components, `D` the algebra's dimension.
pub trait FirstOrder<const A: usize, const D: usize> {
    /// The constraint `K(a) xi = b(a)`.
    fn constraint(&self, a: &SVector<f64, A>) -> (SMatrix<f64, D, D>, SVector<f64, D>);
    /// The momentum `mu(a) = dl/dxi`.
    fn momentum(&self, a: &SVector<f64, A>) -> SVector<f64, D>;
    /// The advection `-xi.a`.
    fn advection(&self, a: &SVector<f64, A>, xi: &SVector<f64, D>) -> SVector<f64, A>;
    /// The declared gauge: `(velocity index, value)`.
    fn gauge(&self) -> &'static [(usize, f64)];
    /// The declaration's metadata.
    fn info(&self) -> &'static SystemInfo;
    /// The derived equations in LaTeX.
    fn equations_latex(&self) -> &'static str;
}

/// Singular values below this fraction of the largest count as zero in the rank tests.
const RANK_TOLERANCE: f64 = 1e-11;

/// The dimension of the kernel of `K(a)` (the gauge freedom at this state).
pub fn kernel_dimension<S: FirstOrder<A, D> + ?Sized, const A: usize, const D: usize>(
    system: &S,
    a: &SVector<f64, A>,
) -> usize {
    let (k, _) = equilibrated(system.constraint(a));
    D - numerical_rank(&k)
}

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

/// Scale each row of `[K | b]` so that K's row has unit max-norm, so that rows whose physics is small (the spin
/// rows carry `lambda`, about 1e-15 of the mass terms for a real muon) are judged and solved
/// on the same footing as the others. Zero rows stay zero.
fn equilibrated<const D: usize>(
    (k, b): (SMatrix<f64, D, D>, SVector<f64, D>),
) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
    // Plain column-major arrays (`cols[col][row]`): this runs at every evaluation of a flow.
    let mut cols: [[f64; D]; D] = k.data.0;
    let mut rhs: [f64; D] = b.data.0[0];
    let mut row_max = [0.0f64; D];
    for col in &cols {
        for (m, v) in row_max.iter_mut().zip(col) {
            *m = larger(*m, v.abs());
        }
    }
    let inv: [f64; D] = std::array::from_fn(|r| {
        let s = row_max[r];
        if s > 0.0 && s.is_finite() {
            1.0 / s
        } else {
            1.0
        }
    });
    for col in cols.iter_mut() {
        for (v, f) in col.iter_mut().zip(&inv) {
            *v *= f;
        }
    }
    for (v, f) in rhs.iter_mut().zip(&inv) {
        *v *= f;
    }
    (
        SMatrix::from_data(ArrayStorage(cols)),
        SVector::from_data(ArrayStorage([rhs])),
    )
}

/// Rank by Gaussian elimination with complete pivoting: pivots below `RANK_TOLERANCE` times
/// the largest entry count as zero (adequate for the small, well-scaled constraint matrices
/// here; no allocation).
fn numerical_rank<const D: usize>(m: &SMatrix<f64, D, D>) -> usize {
    let mut a = *m;
    let scale = a.amax();
    if scale == 0.0 || !scale.is_finite() {
        return 0;
    }
    let mut rank = 0;
    let mut rows: [usize; D] = std::array::from_fn(|i| i);
    let mut cols: [usize; D] = std::array::from_fn(|i| i);
    for step in 0..D {
        let (mut pr, mut pc, mut best) = (step, step, 0.0);
        for r in step..D {
            for c in step..D {
                let v = a[(rows[r], cols[c])].abs();
                if v > best {
                    (pr, pc, best) = (r, c, v);
                }
            }
        }
        if best <= RANK_TOLERANCE * scale {
            break;
        }
        rows.swap(step, pr);
        cols.swap(step, pc);
        let (p_row, p_col) = (rows[step], cols[step]);
        let pivot = a[(p_row, p_col)];
        for &r in &rows[step + 1..] {
            let f = a[(r, p_col)] / pivot;
            for &c in &cols[step..] {
                a[(r, c)] -= f * a[(p_row, c)];
            }
        }
        rank += 1;
    }
    rank
}

/// The largest residual, relative to the equilibrated rows (unit max-norm), that the
/// equations left over after elimination may have for `K(a) xi = b(a)` to count as solvable.
const CONSISTENCY_TOLERANCE: f64 = 1e-8;

/// The velocity solving `K(a) xi = b(a)` with the gauge components fixed.
///
/// The gauge values are substituted (`xi_i = v_i` for each declared `(i, v)`), which leaves the
/// tall system `K_free xi_free = b - K_gauge v` of `D` equations in the `D - g` free components.
/// Gaussian elimination with row pivoting on it is also the rank test: a column without a pivot
/// above `RANK_TOLERANCE` (after row equilibration) means the gauge does not fix xi at this
/// state, and the result is [`Error::GaugeDoesNotFixVelocity`], never an arbitrary member of
/// the kernel. The `g` equations left over must then hold to `CONSISTENCY_TOLERANCE` (1e-8
/// of a unit row), or there is no velocity at all: [`Error::InconsistentConstraint`]. Unlike
/// the normal equations, this does not square the condition number, which matters when the
/// spin rows are 1e-15 of the mass rows (a real muon). This runs at every evaluation of the
/// flow, so it works on plain arrays without allocation.
pub fn solve_velocity<S: FirstOrder<A, D> + ?Sized, const A: usize, const D: usize>(
    system: &S,
    a: &SVector<f64, A>,
) -> Result<SVector<f64, D>, Error> {
    let (k, b) = equilibrated(system.constraint(a));
    let k: [[f64; D]; D] = k.data.0;
    let mut xi = SVector::<f64, D>::repeat(f64::NAN);
    let mut fixed = [false; D];
    for &(i, v) in system.gauge() {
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
    let mut cols = [[0.0f64; D]; D];
    for (c, &i) in free[..nf].iter().enumerate() {
        cols[c] = k[i];
    }
    let mut rhs: [f64; D] = b.data.0[0];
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
    let mut y = [0.0f64; D];
    for c in (0..nf).rev() {
        let mut s = rhs[c];
        for (cc, &yc) in y.iter().enumerate().take(nf).skip(c + 1) {
            s -= cols[cc][c] * yc;
        }
        y[c] = s / cols[c][c];
    }
    for (c, &i) in free[..nf].iter().enumerate() {
        xi[i] = y[c];
    }
    if xi.iter().all(|v| v.is_finite()) {
        Ok(xi)
    } else {
        Err(Error::GaugeDoesNotFixVelocity { free_directions: 1 })
    }
}

/// The reduced dynamics of a first-order system with the group motion: state
/// `x = (a, g)` with `g` the `G × G` group matrix in row-major order, `N = A + G*G`.
/// `da/dt = -xi(a).a`, `dg/dt = g hat(xi(a))` with `hat(xi) = sum_i xi^i E_i` from the built-in
/// algebra's defining matrices.
///
/// A state where the gauge degenerates makes the derivative NaN, which the integrators report as
/// [`Error::NonFiniteState`]; check the initial state with [`FirstOrderFlow::velocity`].
pub struct FirstOrderFlow<
    'a,
    S: ?Sized,
    const A: usize,
    const D: usize,
    const G: usize,
    const N: usize,
> {
    system: &'a S,
    basis: [SMatrix<f64, G, G>; D],
}

impl<'a, S, const A: usize, const D: usize, const G: usize, const N: usize>
    FirstOrderFlow<'a, S, A, D, G, N>
where
    S: FirstOrder<A, D> + ?Sized,
{
    /// The flow of `system`; `Err` if the sizes do not match its algebra (`G` must be its
    /// defining matrices' size and `N = A + G*G`).
    pub fn new(system: &'a S) -> Result<Self, Error> {
        let info = system.info();
        if info.group_dim != G || info.matrices.len() != D {
            return Err(Error::invalid(
                "group dimension",
                G,
                format!(
                    "the algebra `{}` has {} defining matrices of size {}",
                    info.algebra,
                    info.matrices.len(),
                    info.group_dim
                ),
            ));
        }
        if N != A + G * G {
            return Err(Error::invalid(
                "state size",
                N,
                format!("must be A + G*G = {}", A + G * G),
            ));
        }
        let basis = std::array::from_fn(|i| SMatrix::<f64, G, G>::from_row_slice(info.matrices[i]));
        Ok(FirstOrderFlow { system, basis })
    }

    /// Split a state into `(a, g)`.
    pub fn split(&self, x: &SVector<f64, N>) -> (SVector<f64, A>, SMatrix<f64, G, G>) {
        let a = SVector::<f64, A>::from_fn(|i, _| x[i]);
        let g = SMatrix::<f64, G, G>::from_fn(|r, c| x[A + r * G + c]);
        (a, g)
    }

    /// Join `(a, g)` into a state.
    pub fn join(&self, a: &SVector<f64, A>, g: &SMatrix<f64, G, G>) -> SVector<f64, N> {
        SVector::<f64, N>::from_fn(|i, _| {
            if i < A {
                a[i]
            } else {
                g[((i - A) / G, (i - A) % G)]
            }
        })
    }

    /// The velocity at state `x`.
    pub fn velocity(&self, x: &SVector<f64, N>) -> Result<SVector<f64, D>, Error> {
        let (a, _) = self.split(x);
        solve_velocity(self.system, &a)
    }

    /// `hat(xi) = sum_i xi^i E_i`.
    pub fn hat(&self, xi: &SVector<f64, D>) -> SMatrix<f64, G, G> {
        let mut m = SMatrix::<f64, G, G>::zeros();
        for (i, e) in self.basis.iter().enumerate() {
            m += e * xi[i];
        }
        m
    }
}

impl<S, const A: usize, const D: usize, const G: usize, const N: usize> VectorField<N>
    for FirstOrderFlow<'_, S, A, D, G, N>
where
    S: FirstOrder<A, D> + ?Sized,
{
    fn derivative(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let (a, g) = self.split(x);
        match solve_velocity(self.system, &a) {
            Ok(xi) => {
                let da = self.system.advection(&a, &xi);
                let dg = g * self.hat(&xi);
                self.join(&da, &dg)
            }
            Err(_) => SVector::<f64, N>::repeat(f64::NAN),
        }
    }
}
