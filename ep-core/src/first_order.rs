//! First-order (presymplectic) Euler–Poincaré systems: Lagrangians linear in the velocity, like
//! the relativistic spinning particle.
//!
//! For `l = <mu(a), xi> + l0(a)` the Legendre map cannot be inverted; the EP equation becomes
//! the linear constraint `K(a) xi = b(a)` (derived symbolically by `#[euler_poincare]`), whose
//! kernel is the gauge freedom (reparametrization, the spin phase). The declared `gauge(...)`
//! fixes chosen velocity components; [`solve_velocity`] then finds the unique xi, and
//! [`FirstOrderFlow`] integrates the advected quantities together with the group element,
//! `da/dt = -xi.a`, `dg/dt = g xi`, as an ordinary [`VectorField`].

use crate::integrators::lu::Lu;
use crate::{Error, SystemInfo, VectorField};
use nalgebra::{SMatrix, SVector};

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

/// Scale each row of `[K | b]` to unit max-norm, so that rows whose physics is small (the spin
/// rows carry `lambda`, about 1e-15 of the mass terms for a real muon) are judged and solved
/// on the same footing as the others. Zero rows stay zero.
fn equilibrated<const D: usize>(
    (mut k, mut b): (SMatrix<f64, D, D>, SVector<f64, D>),
) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
    for j in 0..D {
        let scale = k.row(j).amax();
        if scale > 0.0 && scale.is_finite() {
            k.row_mut(j).unscale_mut(scale);
            b[j] /= scale;
        }
    }
    (k, b)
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

/// The velocity solving `K(a) xi = b(a)` with the gauge components fixed.
///
/// The stacked system `[K; G] xi = [b; v]` is solved through its normal equations
/// `(K^T K + G^T G) xi = K^T b + G^T v` (a `D × D` solve, no allocation), after checking that the
/// normal matrix has full rank: otherwise the gauge does not fix xi at this state and the result
/// is [`Error::GaugeDoesNotFixVelocity`], never an arbitrary member of the kernel.
pub fn solve_velocity<S: FirstOrder<A, D> + ?Sized, const A: usize, const D: usize>(
    system: &S,
    a: &SVector<f64, A>,
) -> Result<SVector<f64, D>, Error> {
    let (k, b) = equilibrated(system.constraint(a));
    let mut normal = k.transpose() * k;
    let mut rhs = k.transpose() * b;
    // The rows of K are equilibrated to unit size; the gauge rows get the same weight.
    let weight = 1.0;
    for &(i, v) in system.gauge() {
        normal[(i, i)] += weight * weight;
        rhs[i] += weight * weight * v;
    }
    let rank = numerical_rank(&normal);
    if rank < D {
        return Err(Error::GaugeDoesNotFixVelocity {
            free_directions: D - rank,
        });
    }
    let mut lu = Lu::<f64, D>::empty();
    if !lu.refactor(|i, j| normal[(i, j)]) {
        return Err(Error::GaugeDoesNotFixVelocity { free_directions: 1 });
    }
    let xi = lu.solve(&rhs);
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
