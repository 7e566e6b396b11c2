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
//!
//! The gauge solve and the flow are written once, over nalgebra dimensions
//! ([`FirstOrderOf`], [`FirstOrderFlowOf`]): a compiled system runs them at `Const` sizes with
//! stack storage ([`FirstOrderFlow`] is that alias), a system declared at run time at `Dyn`,
//! with the same operations in the same order.

mod elimination;

use std::ops::Deref;

use crate::dim::product;
use crate::{Error, SystemInfo, VectorField, VectorFieldOf};
use elimination::{GaugedElimination, RANK_TOLERANCE, equilibrated};
use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector, SMatrix, SVector, U1};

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
/// flow: at these fixed sizes it works on arrays on the stack, without allocation (the same
/// code serves run-time sizes through [`FirstOrderFlowOf::velocity`]).
pub fn solve_velocity<S: FirstOrder<A, D> + ?Sized, const A: usize, const D: usize>(
    system: &S,
    a: &SVector<f64, A>,
) -> Result<SVector<f64, D>, Error> {
    GaugedElimination::solve(system.constraint(a), system.gauge()).map(|(_, xi)| xi)
}

/// The partial derivatives of [`FirstOrderPartials`] at any sizes: `(∂R/∂a, ∂(-xi.a)/∂a,
/// ∂(-xi.a)/∂xi)`.
pub type PartialsOf<A, D> = (OMatrix<f64, D, A>, OMatrix<f64, A, A>, OMatrix<f64, A, D>);

/// A first-order system at any nalgebra sizes: the configuration length `A` and the algebra's
/// dimension `D` are `Const` for a compiled system (every [`FirstOrder<A, D>`] is a
/// `FirstOrderOf<Const<A>, Const<D>>` through a blanket impl) or `Dyn` for one declared at run
/// time, whose sizes are known only then. [`FirstOrderFlowOf`] is written against this trait
/// once, so both run the same gauge solve and the same flow.
pub trait FirstOrderOf<A: Dim, D: Dim>
where
    DefaultAllocator: FirstOrderAlloc<A, D>,
{
    /// The sizes `(A, D)` (for `Const` the types say it; for `Dyn` the system).
    fn dimensions(&self) -> (A, D);
    /// The constraint `K(a) xi = b(a)`.
    fn constraint_of(&self, a: &OVector<f64, A>) -> (OMatrix<f64, D, D>, OVector<f64, D>);
    /// The advection `-xi.a`.
    fn advection_of(&self, a: &OVector<f64, A>, xi: &OVector<f64, D>) -> OVector<f64, A>;
    /// The partial derivatives at `(a, xi)`, if the system has them (see
    /// [`FirstOrder::partial_derivatives`]).
    fn partials_of(&self, a: &OVector<f64, A>, xi: &OVector<f64, D>) -> Option<PartialsOf<A, D>>;
    /// The declared gauge: `(velocity index, value)`.
    fn gauge_of(&self) -> &[(usize, f64)];
    /// The declaration's metadata.
    fn info_of(&self) -> &'static SystemInfo;
}

/// The storage a first-order system of sizes `(A, D)` needs: its vectors, the constraint and
/// the partial derivatives. Every pair of nalgebra dimensions has it.
pub trait FirstOrderAlloc<A: Dim, D: Dim>:
    Allocator<A> + Allocator<D> + Allocator<D, D> + Allocator<D, A> + Allocator<A, A> + Allocator<A, D>
{
}

impl<A: Dim, D: Dim> FirstOrderAlloc<A, D> for DefaultAllocator where
    DefaultAllocator: Allocator<A>
        + Allocator<D>
        + Allocator<D, D>
        + Allocator<D, A>
        + Allocator<A, A>
        + Allocator<A, D>
{
}

impl<S, const A: usize, const D: usize> FirstOrderOf<Const<A>, Const<D>> for S
where
    S: FirstOrder<A, D> + ?Sized,
{
    #[inline(always)]
    fn dimensions(&self) -> (Const<A>, Const<D>) {
        (Const, Const)
    }

    #[inline(always)]
    fn constraint_of(&self, a: &SVector<f64, A>) -> (SMatrix<f64, D, D>, SVector<f64, D>) {
        self.constraint(a)
    }

    #[inline(always)]
    fn advection_of(&self, a: &SVector<f64, A>, xi: &SVector<f64, D>) -> SVector<f64, A> {
        self.advection(a, xi)
    }

    #[inline(always)]
    fn partials_of(
        &self,
        a: &SVector<f64, A>,
        xi: &SVector<f64, D>,
    ) -> Option<PartialsOf<Const<A>, Const<D>>> {
        self.partial_derivatives(a, xi)
            .map(|p| (p.constraint_a, p.advection_a, p.advection_xi))
    }

    #[inline(always)]
    fn gauge_of(&self) -> &[(usize, f64)] {
        self.gauge()
    }

    #[inline(always)]
    fn info_of(&self) -> &'static SystemInfo {
        self.info()
    }
}

/// The storage a first-order flow of sizes `(A, D, G, N)` needs.
pub trait FirstOrderFlowAlloc<A: Dim, D: Dim, G: Dim, N: Dim>:
    FirstOrderAlloc<A, D> + Allocator<G, G> + Allocator<N> + Allocator<N, N>
{
}

impl<A: Dim, D: Dim, G: Dim, N: Dim> FirstOrderFlowAlloc<A, D, G, N> for DefaultAllocator where
    DefaultAllocator: FirstOrderAlloc<A, D> + Allocator<G, G> + Allocator<N> + Allocator<N, N>
{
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
///
/// This is [`FirstOrderFlowOf`] at `Const` sizes over a borrowed system.
pub type FirstOrderFlow<'a, S, const A: usize, const D: usize, const G: usize, const N: usize> =
    FirstOrderFlowOf<&'a S, Const<A>, Const<D>, Const<G>, Const<N>>;

/// [`FirstOrderFlow`] at any nalgebra sizes, over any handle `P` to the system (a reference, an
/// `Arc`): at `Const` sizes it is a [`VectorField<N>`], at `Dyn` (a system declared at run
/// time, whose sizes are known only then; `G` and `N` follow from its algebra) a
/// [`VectorFieldOf<Dyn>`]. Both run the code below, so they agree bit for bit.
pub struct FirstOrderFlowOf<P, A: Dim, D: Dim, G: Dim, N: Dim>
where
    DefaultAllocator: Allocator<G, G>,
{
    system: P,
    /// The algebra's defining matrices `E_i` (none when `G = 0`).
    basis: Vec<OMatrix<f64, G, G>>,
    dims: (A, D, G, N),
}

impl<P, A: Dim, D: Dim, G: Dim, N: Dim> FirstOrderFlowOf<P, A, D, G, N>
where
    P: Deref,
    P::Target: FirstOrderOf<A, D>,
    DefaultAllocator: FirstOrderFlowAlloc<A, D, G, N>,
{
    /// The flow of `system`; `Err` if the sizes do not match its algebra (`G` must be its
    /// defining matrices' size and `N = A + G*G`; for a system whose Lagrangian depends on g,
    /// which carries g in its configuration, `G = 0` and `N = A`). At `Dyn` sizes `G` and `N`
    /// are taken from the system.
    pub fn new(system: P) -> Result<Self, Error> {
        let info = system.info_of();
        let (a_dim, d_dim) = system.dimensions();
        let (a, d) = (a_dim.value(), d_dim.value());
        if info.matrices.len() != d {
            return Err(Error::invalid(
                "algebra dimension",
                d,
                format!(
                    "the algebra `{}` has {} defining matrices",
                    info.algebra,
                    info.matrices.len()
                ),
            ));
        }
        let carries_g = !info.group.is_empty();
        let g = G::try_to_usize().unwrap_or(if carries_g { 0 } else { info.group_dim });
        if carries_g && g != 0 {
            return Err(Error::invalid(
                "group dimension",
                g,
                format!(
                    "`{}` depends on g and carries its {} group entries in the configuration \
                     (`a`): use G = 0 and N = A",
                    info.name,
                    info.group.len()
                ),
            ));
        }
        if !carries_g && info.group_dim != g {
            return Err(Error::invalid(
                "group dimension",
                g,
                format!(
                    "the algebra `{}` has defining matrices of size {}",
                    info.algebra, info.group_dim
                ),
            ));
        }
        let n = N::try_to_usize().unwrap_or(a + g * g);
        if n != a + g * g {
            return Err(Error::invalid(
                "state size",
                n,
                format!("must be A + G*G = {}", a + g * g),
            ));
        }
        let g_dim = G::from_usize(g);
        // With G = 0 (g in the configuration) the flow multiplies no matrices.
        let basis = (0..d)
            .map(|i| {
                if g == 0 {
                    OMatrix::<f64, G, G>::zeros_generic(g_dim, g_dim)
                } else {
                    OMatrix::<f64, G, G>::from_row_slice_generic(g_dim, g_dim, info.matrices[i])
                }
            })
            .collect();
        Ok(FirstOrderFlowOf {
            system,
            basis,
            dims: (a_dim, d_dim, g_dim, N::from_usize(n)),
        })
    }

    /// The system this is the flow of.
    pub fn system(&self) -> &P::Target {
        &self.system
    }

    /// The sizes `(A, D, G, N)`.
    pub fn shape(&self) -> (usize, usize, usize, usize) {
        let (a, d, g, n) = self.dims;
        (a.value(), d.value(), g.value(), n.value())
    }

    /// Split a state into `(a, g)`.
    #[inline(always)]
    pub fn split(&self, x: &OVector<f64, N>) -> (OVector<f64, A>, OMatrix<f64, G, G>) {
        let (a_dim, _, g_dim, _) = self.dims;
        let (na, ng) = (a_dim.value(), g_dim.value());
        let xs = x.as_slice();
        let mut a = OVector::<f64, A>::zeros_generic(a_dim, U1);
        a.as_mut_slice().copy_from_slice(&xs[..na]);
        let mut g = OMatrix::<f64, G, G>::zeros_generic(g_dim, g_dim);
        for r in 0..ng {
            for c in 0..ng {
                g[(r, c)] = xs[na + r * ng + c];
            }
        }
        (a, g)
    }

    /// Join `(a, g)` into a state.
    #[inline(always)]
    pub fn join(&self, a: &OVector<f64, A>, g: &OMatrix<f64, G, G>) -> OVector<f64, N> {
        let (a_dim, _, g_dim, n_dim) = self.dims;
        let (na, ng) = (a_dim.value(), g_dim.value());
        let mut x = OVector::<f64, N>::zeros_generic(n_dim, U1);
        let xs = x.as_mut_slice();
        xs[..na].copy_from_slice(a.as_slice());
        for r in 0..ng {
            for c in 0..ng {
                xs[na + r * ng + c] = g[(r, c)];
            }
        }
        x
    }

    /// The velocity at state `x`.
    pub fn velocity(&self, x: &OVector<f64, N>) -> Result<OVector<f64, D>, Error> {
        let (a, _) = self.split(x);
        GaugedElimination::solve(self.system.constraint_of(&a), self.system.gauge_of())
            .map(|(_, xi)| xi)
    }

    /// `hat(xi) = sum_i xi^i E_i`.
    #[inline(always)]
    pub fn hat(&self, xi: &OVector<f64, D>) -> OMatrix<f64, G, G> {
        let g_dim = self.dims.2;
        let mut m = OMatrix::<f64, G, G>::zeros_generic(g_dim, g_dim);
        for (i, e) in self.basis.iter().enumerate() {
            let x = xi[i];
            for (v, ev) in m.as_mut_slice().iter_mut().zip(e.as_slice()) {
                *v += ev * x;
            }
        }
        m
    }

    /// `dx/dt` at `x` (NaN where the gauge solve fails).
    #[inline(always)]
    fn derivative_of(&self, x: &OVector<f64, N>) -> OVector<f64, N> {
        let (a, g) = self.split(x);
        // The elimination is dropped inside `map`, so that only the velocity leaves the solve
        // (matching on the whole result would keep the elimination in memory to drop it).
        let solved =
            GaugedElimination::solve(self.system.constraint_of(&a), self.system.gauge_of())
                .map(|(_, xi)| xi);
        match solved {
            Ok(xi) => {
                let da = self.system.advection_of(&a, &xi);
                let dg = product(&g, &self.hat(&xi));
                self.join(&da, &dg)
            }
            Err(_) => OVector::<f64, N>::from_element_generic(self.dims.3, U1, f64::NAN),
        }
    }

    /// The exact Jacobian (see [`VectorField::exact_jacobian`] on [`FirstOrderFlow`]).
    #[inline(always)]
    fn jacobian_of(&self, x: &OVector<f64, N>) -> Option<OMatrix<f64, N, N>> {
        let (a_dim, _, g_dim, n_dim) = self.dims;
        let (na, ng) = (a_dim.value(), g_dim.value());
        let (a, g) = self.split(x);
        let (elimination, xi) =
            match GaugedElimination::solve(self.system.constraint_of(&a), self.system.gauge_of()) {
                Ok(solved) => solved,
                Err(_) => {
                    return Some(OMatrix::<f64, N, N>::from_element_generic(
                        n_dim,
                        n_dim,
                        f64::NAN,
                    ));
                }
            };
        let (constraint_a, advection_a, advection_xi) = self.system.partials_of(&a, &xi)?;
        let dxi = elimination.velocity_derivatives(&constraint_a);
        let mut j = OMatrix::<f64, N, N>::zeros_generic(n_dim, n_dim);
        let mut advection = product(&advection_xi, &dxi);
        for (v, p) in advection
            .as_mut_slice()
            .iter_mut()
            .zip(advection_a.as_slice())
        {
            *v += p;
        }
        j.generic_view_mut((0, 0), (a_dim, a_dim))
            .copy_from(&advection);
        for l in 0..na {
            let dg = product(&g, &self.hat(&dxi.column(l).into_owned()));
            for r in 0..ng {
                for c in 0..ng {
                    j[(na + r * ng + c, l)] = dg[(r, c)];
                }
            }
        }
        let h = self.hat(&xi);
        for r in 0..ng {
            for c in 0..ng {
                for k in 0..ng {
                    j[(na + r * ng + c, na + r * ng + k)] = h[(k, c)];
                }
            }
        }
        Some(j)
    }
}

impl<P, const A: usize, const D: usize, const G: usize, const N: usize> VectorField<N>
    for FirstOrderFlowOf<P, Const<A>, Const<D>, Const<G>, Const<N>>
where
    P: Deref,
    P::Target: FirstOrder<A, D>,
{
    fn derivative(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.derivative_of(x)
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
        self.jacobian_of(x)
    }
}

/// The run-time flow: the same derivative and Jacobian as the `Const` one, written into the
/// integrator's buffers (the gauge solve and the group products make their own buffers per
/// evaluation at this size).
impl<P> VectorFieldOf<Dyn> for FirstOrderFlowOf<P, Dyn, Dyn, Dyn, Dyn>
where
    P: Deref,
    P::Target: FirstOrderOf<Dyn, Dyn>,
{
    fn derivative_into(&self, _t: f64, x: &OVector<f64, Dyn>, out: &mut OVector<f64, Dyn>) {
        out.copy_from(&self.derivative_of(x));
    }

    fn exact_jacobian_into(
        &self,
        _t: f64,
        x: &OVector<f64, Dyn>,
        out: &mut OMatrix<f64, Dyn, Dyn>,
    ) -> bool {
        match self.jacobian_of(x) {
            Some(j) => {
                out.copy_from(&j);
                true
            }
            None => false,
        }
    }
}
