//! The traits every system is integrated through, and the metadata trait beside them.
//!
//! [`LiePoisson`] is what `#[euler_poincare]` generates: the reduced equations in momentum form,
//! `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)` with `xi = xi(mu, a)`, together with their exact
//! Jacobian, the energy and the declared invariants. [`VectorField`] is what the integrators take:
//! any autonomous or time-dependent field `dx/dt = f(t, x)`, optionally with an exact Jacobian.
//! Every `LiePoisson` system is a `VectorField` through a blanket impl, so hand-written and
//! time-dependent systems are integrated by exactly the same code as generated ones.
//!
//! The method names of `VectorField` (`derivative`, `exact_jacobian`) deliberately differ from
//! those of `LiePoisson` (`rhs`, `jacobian`), so that calling `system.jacobian(&x)` stays
//! unambiguous with both traits in scope through the prelude.
//!
//! [`EulerPoincare`] is what the macro emits beside `LiePoisson`: the system's metadata
//! ([`SystemInfo`]) and direct evaluations of the declared Lagrangian, its Legendre map and
//! `ad*`, and the parameters by name, which reconstruction, stability analysis and the CLI read.

use nalgebra::{SMatrix, SVector};

use crate::{Error, SystemInfo};

/// Reduced Euler–Poincaré equations in Lie–Poisson (momentum) form. **Pinned.**
///
/// The state is `x = (mu_1..mu_n, a_1..)`: the momenta in basis order, then each advected
/// quantity's components in declaration order (see docs/ARCHITECTURE.md, "Conventions").
pub trait LiePoisson<const N: usize> {
    /// The right-hand side `dx/dt`.
    fn rhs(&self, x: &SVector<f64, N>) -> SVector<f64, N>;
    /// The exact Jacobian `d rhs / d x` (symbolic for generated systems).
    fn jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    /// The energy `h(mu, a) = <mu, xi> - l(xi, a)`.
    fn energy(&self, x: &SVector<f64, N>) -> f64;
    /// The power of the declared force, `dh/dt = <f, xi>` (Lagrange–d'Alembert): how fast the
    /// energy changes along the flow. Zero, the default, for a system without `force = [..]`,
    /// whose energy is conserved.
    fn power(&self, _x: &SVector<f64, N>) -> f64 {
        0.0
    }
    /// Whether the system has a declared force (`force = [..]`), so that its energy is not a
    /// conserved quantity but changes at [`power`](Self::power). `false`, the default, for an
    /// unforced system; `#[euler_poincare]` emits `true` for a forced one.
    fn has_force(&self) -> bool {
        false
    }
    /// The declared invariants, in declaration order.
    fn conserved(&self, x: &SVector<f64, N>) -> Vec<f64>;
    /// Names of the declared invariants, in declaration order.
    fn conserved_names(&self) -> &'static [&'static str];
    /// The velocity `xi(mu, a)`, the inverse of the Legendre map.
    fn velocity(&self, x: &SVector<f64, N>) -> Vec<f64>;
    /// The derived Euler–Poincaré equations in LaTeX.
    fn equations_latex(&self) -> &'static str;

    /// The algebra element whose action generates the flow at `x`: `(xi, then dl/da for each
    /// advected component)`, zeros for any further state entries. With it `dx/dt = A(z) x`, where
    /// `A` is the coadjoint action of the semidirect product built from
    /// [`system_info`](Self::system_info), which is what [`Method::Rkmk4`](crate::Method::Rkmk4)
    /// steps by. `#[euler_poincare]` emits it; a hand-written system keeps the default `None`
    /// (and `Rkmk4` then refuses it with a clear error).
    fn coadjoint_generator(&self, _x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        None
    }

    /// The declaration's metadata (structure constants, representations), for methods that need
    /// the algebra; `Some` for every system `#[euler_poincare]` generates.
    fn system_info(&self) -> Option<&'static SystemInfo> {
        None
    }
}

/// Implemented by `#[euler_poincare]` beside [`LiePoisson`].
pub trait EulerPoincare<const N: usize>: LiePoisson<N> {
    /// The declaration's metadata.
    fn info(&self) -> &'static SystemInfo;

    /// The reduced Lagrangian `l(xi, a)` as declared (not derived), for checks; `a` is the state
    /// after the momenta (advected components, then group entries).
    fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64;

    /// The Legendre map `mu = dl/dxi (xi, a)`.
    fn momentum(&self, xi: &[f64], a: &[f64]) -> Vec<f64>;

    /// `ad*_xi mu` from the structure constants.
    fn ad_star(&self, xi: &[f64], mu: &[f64]) -> Vec<f64>;

    /// The parameters (the struct's `f64` fields) with their current values.
    fn parameters(&self) -> Vec<(&'static str, f64)>;

    /// Set a parameter by name; [`Error::UnknownParameter`] for a name that is not a field.
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Error>;
}

/// A vector field `dx/dt = f(t, x)` on `R^N`, autonomous or time-dependent.
///
/// Implicit integrators use [`VectorField::exact_jacobian`] when it returns `Some`; otherwise they
/// fall back to a forward finite-difference Jacobian, which costs `N` extra evaluations per
/// factorization and is accurate only to about `sqrt(eps)`, so Newton converges more slowly. Give
/// an exact Jacobian whenever you can.
pub trait VectorField<const N: usize> {
    /// The derivative `f(t, x)`.
    fn derivative(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N>;

    /// The exact Jacobian `df/dx` at `(t, x)`, if this field has one.
    fn exact_jacobian(&self, _t: f64, _x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        None
    }

    /// The algebra this field is a Lie–Poisson flow on, if it is one: forwarded from
    /// [`LiePoisson::system_info`] (named differently so that both traits can be in scope).
    fn algebra_info(&self) -> Option<&'static SystemInfo> {
        None
    }

    /// The generating algebra element at `x`, if the field has one: forwarded from
    /// [`LiePoisson::coadjoint_generator`].
    fn algebra_generator(&self, _t: f64, _x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        None
    }
}

impl<S, const N: usize> VectorField<N> for S
where
    S: LiePoisson<N> + ?Sized,
{
    #[inline]
    fn derivative(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.rhs(x)
    }

    #[inline]
    fn exact_jacobian(&self, _t: f64, x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        Some(self.jacobian(x))
    }

    #[inline]
    fn algebra_info(&self) -> Option<&'static SystemInfo> {
        self.system_info()
    }

    #[inline]
    fn algebra_generator(&self, _t: f64, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        self.coadjoint_generator(x)
    }
}

/// A vector field given by a closure, for quick experiments and tests.
///
/// ```
/// use ep_core::prelude::*;
/// use ep_core::FnField;
/// // dx/dt = -x, with its exact Jacobian.
/// let decay = FnField::new(|_t, x: &SVector<f64, 1>| -x)
///     .with_jacobian(|_t, _x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::new(-1.0));
/// let traj = Simulation::new(&decay, SVector::<f64, 1>::new(1.0))
///     .method(Method::Gauss4)
///     .dt(0.01)
///     .t_end(1.0)
///     .run()
///     .unwrap();
/// assert!((traj.last()[0] - (-1.0f64).exp()).abs() < 1e-10);
/// ```
pub struct FnField<F> {
    f: F,
}

impl<F> FnField<F> {
    /// A field `dx/dt = f(t, x)` without an exact Jacobian.
    pub fn new(f: F) -> Self {
        FnField { f }
    }

    /// Attach an exact Jacobian `(t, x) -> df/dx`.
    pub fn with_jacobian<J>(self, jacobian: J) -> FnFieldWithJacobian<F, J> {
        FnFieldWithJacobian {
            f: self.f,
            jacobian,
        }
    }
}

impl<F, const N: usize> VectorField<N> for FnField<F>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    fn derivative(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (self.f)(t, x)
    }
}

/// A closure field with an exact Jacobian; see [`FnField::with_jacobian`].
pub struct FnFieldWithJacobian<F, J> {
    f: F,
    jacobian: J,
}

impl<F, J, const N: usize> VectorField<N> for FnFieldWithJacobian<F, J>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    J: Fn(f64, &SVector<f64, N>) -> SMatrix<f64, N, N>,
{
    fn derivative(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (self.f)(t, x)
    }

    fn exact_jacobian(&self, t: f64, x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        Some((self.jacobian)(t, x))
    }
}
