//! First-order (presymplectic) Euler–Poincaré systems: Lagrangians linear in the velocity, like
//! the relativistic spinning particle.
//!
//! For `l = <mu(a), xi> + l0(a)` the Legendre map cannot be inverted; the EP equation becomes
//! the linear constraint `K(a) xi = b(a)` (derived symbolically by `#[euler_poincare]`), whose
//! kernel is the gauge freedom (reparametrization, the spin phase). The declared `gauge(...)`
//! fixes chosen velocity components; [`solve_velocity`] then finds the unique xi, and
//! [`FirstOrderFlow`] integrates the advected quantities together with the group element,
//! `da/dt = -xi.a`, `dg/dt = g xi`, as an ordinary [`VectorField`]. When the system provides
//! its [`FirstOrderPartials`] (generated systems do), the flow also has an exact Jacobian, by
//! the implicit-function theorem on the constraint, so implicit integrators need no finite
//! differences.

mod elimination;

use crate::{Error, SystemInfo, VectorField};
use elimination::{equilibrated, GaugedElimination, RANK_TOLERANCE};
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
    /// The partial derivatives at `(a, xi)` that the exact Jacobian of [`FirstOrderFlow`] is
    /// built from. `None` (the default, so hand-written impls need not provide them) makes the
    /// implicit integrators fall back to finite differences.
    fn partial_derivatives(
        &self,
        _a: &SVector<f64, A>,
        _xi: &SVector<f64, D>,
    ) -> Option<FirstOrderPartials<A, D>> {
        None
    }
}

/// The partial derivatives of a first-order system's equations, each with the other argument
/// held fixed (generated symbolically by `#[euler_poincare]`). With the residual
/// `R(xi, a) = K(a) xi - b(a)`, the velocity's derivative solves `K dxi/da_l = -∂R/∂a_l` with the
/// gauge components held at their values (implicit-function theorem), and the advection's
/// total derivative is `∂(-xi.a)/∂a + ∂(-xi.a)/∂xi dxi/da`; no bilinearity is assumed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderPartials<const A: usize, const D: usize> {
    /// `∂R/∂a` at fixed xi: column `l` is `(∂K/∂a_l) xi - ∂b/∂a_l`.
    pub constraint_a: SMatrix<f64, D, A>,
    /// `∂(-xi.a)/∂a` at fixed xi.
    pub advection_a: SMatrix<f64, A, A>,
    /// `∂(-xi.a)/∂xi` at fixed a.
    pub advection_xi: SMatrix<f64, A, D>,
}

impl<const A: usize, const D: usize> FirstOrderPartials<A, D> {
    /// All zeros (the generated code sets the nonzero entries).
    pub fn zeros() -> Self {
        FirstOrderPartials {
            constraint_a: SMatrix::zeros(),
            advection_a: SMatrix::zeros(),
            advection_xi: SMatrix::zeros(),
        }
    }
}

/// The dimension of the kernel of `K(a)` (the gauge freedom at this state).
pub fn kernel_dimension<S: FirstOrder<A, D> + ?Sized, const A: usize, const D: usize>(
    system: &S,
    a: &SVector<f64, A>,
) -> usize {
    let (k, _) = equilibrated(system.constraint(a));
    D - numerical_rank(&k)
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
    GaugedElimination::solve(system.constraint(a), system.gauge()).map(|(_, xi)| xi)
}

/// The reduced dynamics of a first-order system with the group motion: state
/// `x = (a, g)` with `g` the `G × G` group matrix in row-major order, `N = A + G*G`.
/// `da/dt = -xi(a).a`, `dg/dt = g hat(xi(a))` with `hat(xi) = sum_i xi^i E_i` from the built-in
/// algebra's defining matrices.
///
/// A system whose Lagrangian depends on g (`group = [..]`, [`SystemInfo::group`] not empty)
/// already carries the named group entries in its configuration `a` (advected components, then
/// the group entries in the listed order: the pinned state layout, whose momenta block is empty
/// on the first-order path), with `g rho(xi)` in its advection and the torque in its
/// constraint; its flow takes `G = 0`, `N = A`, so the state is exactly that configuration.
/// Gauss–Legendre methods keep g on the group to round-off (`g^T eta g` is a quadratic first
/// integral of `dg/dt = g rho(xi)`); explicit methods drift off it at their truncation error.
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
    /// defining matrices' size and `N = A + G*G`; for a system whose Lagrangian depends on g,
    /// which carries g in its configuration, `G = 0` and `N = A`).
    pub fn new(system: &'a S) -> Result<Self, Error> {
        let info = system.info();
        if info.matrices.len() != D {
            return Err(Error::invalid(
                "algebra dimension",
                D,
                format!(
                    "the algebra `{}` has {} defining matrices",
                    info.algebra,
                    info.matrices.len()
                ),
            ));
        }
        if !info.group.is_empty() && G != 0 {
            return Err(Error::invalid(
                "group dimension",
                G,
                format!(
                    "`{}` depends on g and carries its {} group entries in the configuration \
                     (`a`): use G = 0 and N = A",
                    info.name,
                    info.group.len()
                ),
            ));
        }
        if info.group.is_empty() && info.group_dim != G {
            return Err(Error::invalid(
                "group dimension",
                G,
                format!(
                    "the algebra `{}` has defining matrices of size {}",
                    info.algebra, info.group_dim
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
        // With G = 0 (g in the configuration) the flow multiplies no matrices.
        let basis = std::array::from_fn(|i| {
            if G == 0 {
                SMatrix::<f64, G, G>::zeros()
            } else {
                SMatrix::<f64, G, G>::from_row_slice(info.matrices[i])
            }
        });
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

    /// The exact Jacobian from the system's [`FirstOrderPartials`] (`None` without them):
    ///
    /// - `dxi/da`: column `l` solves `K dxi_l = -∂R/∂a_l` with the gauge components fixed
    ///   (implicit-function theorem on `R(xi(a), a) = 0`), through the elimination that gave xi;
    /// - `d(da/dt)/da = ∂(-xi.a)/∂a + ∂(-xi.a)/∂xi dxi/da`, and `d(da/dt)/dg = 0`;
    /// - `d(dg/dt)/da_l = g hat(dxi_l)`, and `d(dg/dt)/dg` is right multiplication by
    ///   `hat(xi)`: `d(dg/dt)_rc / dg_rk = hat(xi)_kc`.
    ///
    /// A state where the velocity solve fails gives NaN, like [`VectorField::derivative`].
    fn exact_jacobian(&self, _t: f64, x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        let (a, g) = self.split(x);
        let (elimination, xi) =
            match GaugedElimination::solve(self.system.constraint(&a), self.system.gauge()) {
                Ok(solved) => solved,
                Err(_) => return Some(SMatrix::<f64, N, N>::repeat(f64::NAN)),
            };
        let partials = self.system.partial_derivatives(&a, &xi)?;
        let dxi = elimination.velocity_derivatives(&partials.constraint_a);
        let mut j = SMatrix::<f64, N, N>::zeros();
        let advection = partials.advection_a + partials.advection_xi * dxi;
        j.fixed_view_mut::<A, A>(0, 0).copy_from(&advection);
        for l in 0..A {
            let dg = g * self.hat(&dxi.column(l).into_owned());
            for r in 0..G {
                for c in 0..G {
                    j[(A + r * G + c, l)] = dg[(r, c)];
                }
            }
        }
        let h = self.hat(&xi);
        for r in 0..G {
            for c in 0..G {
                for k in 0..G {
                    j[(A + r * G + c, A + r * G + k)] = h[(k, c)];
                }
            }
        }
        Some(j)
    }
}
