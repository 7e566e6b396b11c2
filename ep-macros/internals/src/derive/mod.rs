//! The Euler–Poincaré derivation: from the declared reduced Lagrangian `l(xi, a)` to the
//! Lie–Poisson equations, their exact Jacobian, the energy, and proofs of the declared invariants.
//!
//! Conventions (docs/ARCHITECTURE.md, pinned): `(ad*_xi mu)_j = sum_{i,k} xi^i c_ij^k mu_k`,
//! `(b ◇ a)_i = -b^T rho(e_i) a`, `da/dt = -xi.a`, and the EP equation
//! `d/dt dl/dxi = ad*_xi dl/dxi + dl/da ◇ a`, written in momentum form with `mu = dl/dxi`.
//!
//! The right-hand side is kept as `F(mu, a, xi)` with the velocity `xi` as its own symbols: the
//! generated code first computes `xi` (a closed form, or a run-time solve of `mu = dl/dxi`), then
//! `F`, exactly as one writes it by hand. The Jacobian is the chain rule
//! `dF/dx = ∂F/∂x + ∂F/∂xi · dxi/dx` ([`jacobian`](mod@jacobian)), with `dxi/dx` in closed form
//! or from the implicit-function theorem (`dxi/dmu = H^-1`, `dxi/da = -H^-1 ∂mu/∂a`,
//! `H = ∂²l/∂xi²`), so it is exact either way.
//!
//! The derivation reads only the checked declaration ([`crate::checked`]): the expressions are
//! lowered from its IR ([`lower`](mod@lower)), never from the user's syntax.

mod equations;
pub mod first_order;
mod forces;
mod group;
pub mod inputs;
pub mod jacobian;
mod legendre;
pub mod lower;
pub mod modular;
mod on_group;
pub mod params;
mod proofs;
pub mod symbols;

pub use first_order::FirstOrderForms;
pub use jacobian::Jacobian;
pub use legendre::{Inverse, Legendre};
pub use params::ParamJacobian;
pub use symbols::Symbols;

use crate::checked::CheckedSystem;
use crate::limits::MAX_DERIVATION_NODES;
use crate::symbolic::{Expr, Pool, ZeroMethod};
use lower::lower;

/// Everything the emitter needs.
pub struct Derived {
    /// The expression pool all of the below live in.
    pub pool: Pool,
    /// The declaration's symbols.
    pub syms: Symbols,
    /// `l(xi, a)` as declared.
    pub lagrangian: Expr,
    /// The Legendre map and its inverse.
    pub legendre: Legendre,
    /// `F(mu, a, xi)`: the right-hand side with the velocity as symbols, state order.
    pub rhs: Vec<Expr>,
    /// `dF/dx`, the exact Jacobian's nonzero entries.
    pub jacobian: Jacobian,
    /// `h(mu, a, xi) = <mu, xi> - l(xi, a)`.
    pub energy: Expr,
    /// `<f, xi>`, the power of the declared force: `dh/dt` (zero for an unforced system).
    pub power: Expr,
    /// `dF/dp` for the struct's fields.
    pub param_jacobian: ParamJacobian,
    /// `dF/du` for the inputs (no entries without `input = [..]`).
    pub input_jacobian: Jacobian,
    /// `ad*_xi mu` in the velocity and momentum symbols.
    pub ad_star: Vec<Expr>,
    /// `dl/da` at fixed xi, every advected component in state order.
    pub advected_gradient: Vec<Expr>,
    /// The declared invariants, in `(mu, a)` and fields.
    pub invariants: Vec<Expr>,
    /// How each invariant was proved conserved.
    pub proofs: Vec<ZeroMethod>,
}

/// A first-order system: the constraint instead of an evolution equation for the momentum.
pub struct FirstOrderDerived {
    /// The expression pool.
    pub pool: Pool,
    /// The declaration's symbols.
    pub syms: Symbols,
    /// `l(xi, a)` as declared.
    pub lagrangian: Expr,
    /// The constraint, momentum and advection.
    pub forms: FirstOrderForms,
    /// `ad*_xi mu` in the velocity and momentum symbols.
    pub ad_star: Vec<Expr>,
    /// `F(mu, a, xi)` of the regular derivation, for printing the EP equation.
    pub rhs: Vec<Expr>,
}

/// What the derivation produced.
pub enum Derivation {
    /// A regular Lagrangian: Lie–Poisson equations.
    Regular(Derived),
    /// A first-order Lagrangian: the constraint `K(a) xi = b(a)` with a gauge.
    FirstOrder(FirstOrderDerived),
}

/// Derive the equations of `decl`; every failure is a `syn::Error` at the user's tokens.
pub fn derive(decl: &CheckedSystem) -> syn::Result<Derivation> {
    let mut pool = Pool::new();
    let syms = Symbols::new(&mut pool, decl);
    let lagrangian = lower(&mut pool, &syms, &decl.lagrangian)?;
    if legendre::is_first_order(&mut pool, &syms, lagrangian) {
        return derive_first_order(pool, syms, decl, lagrangian).map(Derivation::FirstOrder);
    }
    if let Some(g) = decl.gauge.first() {
        return Err(syn::Error::new(
            g.component.span(),
            "`gauge(...)` fixes velocity components of a first-order Lagrangian (linear in the velocity); \
             this Lagrangian is regular, its velocity is determined by the momentum: remove the gauge",
        ));
    }
    let legendre = legendre::legendre(&mut pool, &syms, lagrangian, decl)?;
    within_budget(&pool, decl)?;
    let mut eq = equations::lie_poisson(&mut pool, &syms, decl, lagrangian);
    let power = forces::add_force(&mut pool, &syms, decl, &mut eq.rhs)?;
    let jacobian = jacobian::jacobian(&mut pool, &syms, &legendre, &eq.rhs);
    let param_jacobian = params::param_jacobian(&mut pool, &syms, &legendre, &eq.rhs);
    let input_jacobian = inputs::input_jacobian(&mut pool, &syms, &legendre, &eq.rhs);
    within_budget(&pool, decl)?;
    let invariants = decl
        .conserved
        .iter()
        .map(|inv| lower(&mut pool, &syms, &inv.expr))
        .collect::<syn::Result<Vec<Expr>>>()?;
    let mut outputs = vec![lagrangian, eq.energy];
    outputs.extend(&eq.rhs);
    outputs.extend(&invariants);
    outputs.extend(&legendre.momentum_map);
    outputs.extend(legendre.hessian.iter().flatten());
    outputs.extend(jacobian.entries.iter().map(|e| e.2));
    outputs.extend(param_jacobian.entries.iter().map(|e| e.2));
    outputs.extend(input_jacobian.entries.iter().map(|e| e.2));
    outputs.push(power);
    if let Inverse::Explicit(xi) = &legendre.inverse {
        outputs.extend(xi);
    }
    finite_constants(&pool, &outputs, decl)?;
    let proofs = proofs::prove_all(
        &mut pool,
        &syms,
        decl,
        &legendre,
        &eq.rhs,
        proofs::EnergyBalance {
            energy: eq.energy,
            power,
        },
        &invariants,
    )?;
    within_budget(&pool, decl)?;

    Ok(Derivation::Regular(Derived {
        pool,
        syms,
        lagrangian,
        legendre,
        rhs: eq.rhs,
        jacobian,
        energy: eq.energy,
        power,
        param_jacobian,
        input_jacobian,
        ad_star: eq.ad_star,
        advected_gradient: eq.advected_gradient,
        invariants,
        proofs,
    }))
}

/// The derivation may build at most [`MAX_DERIVATION_NODES`] distinct expressions (checked
/// between its stages, each of which is bounded by the declaration's size).
fn within_budget(pool: &Pool, decl: &CheckedSystem) -> syn::Result<()> {
    if pool.len() <= MAX_DERIVATION_NODES {
        return Ok(());
    }
    Err(syn::Error::new(
        decl.lagrangian_span,
        format!(
            "deriving these equations needs {} distinct expressions, more than \
             MAX_DERIVATION_NODES = {MAX_DERIVATION_NODES}, the bound on the work of one declaration",
            pool.len()
        ),
    ))
}

/// Every constant of the generated code must be a finite f64 (`1e300 * w1 * w1` has the
/// momentum `2e300 w1`, but `1e308 * w1 * w1` would have `2e308 w1`).
fn finite_constants(pool: &Pool, outputs: &[Expr], decl: &CheckedSystem) -> syn::Result<()> {
    match pool.non_finite_constant(outputs) {
        None => Ok(()),
        Some(c) => Err(syn::Error::new(
            decl.lagrangian_span,
            format!(
                "the derived equations contain a constant beyond the range of f64 (about 1.8e308, \
                 here {}): rescale the Lagrangian's constants",
                c.to_f64()
            ),
        )),
    }
}

fn derive_first_order(
    mut pool: Pool,
    syms: Symbols,
    decl: &CheckedSystem,
    lagrangian: Expr,
) -> syn::Result<FirstOrderDerived> {
    if !decl.force.is_empty() {
        return Err(syn::Error::new(
            decl.force_span,
            "`force` is added to the momentum equation of a regular Lagrangian; this Lagrangian is \
             first order (linear in the velocity), whose momentum is fixed by the constraint: remove `force`",
        ));
    }
    if let Some(inv) = decl.conserved.first() {
        return Err(syn::Error::new(
            inv.name.span(),
            "declared invariants are proved along Lie–Poisson flows of regular Lagrangians; for a first-order \
             Lagrangian the conserved quantities live on the group (e.g. the spatial momentum): remove `conserved(...)`",
        ));
    }
    let momentum: Vec<Expr> = syms
        .velocity
        .iter()
        .map(|&v| pool.diff(lagrangian, v))
        .collect();
    let eq = equations::lie_poisson(&mut pool, &syms, decl, lagrangian);
    let forms = first_order::first_order(&mut pool, &syms, decl, &momentum, &eq.rhs)?;
    let mut outputs = vec![lagrangian];
    outputs.extend(&forms.momentum);
    outputs.extend(forms.constraint.iter().flatten());
    outputs.extend(&forms.offset);
    outputs.extend(&forms.advection);
    for m in [
        &forms.residual_da,
        &forms.advection_da,
        &forms.advection_dxi,
    ] {
        outputs.extend(m.iter().flatten());
    }
    finite_constants(&pool, &outputs, decl)?;
    Ok(FirstOrderDerived {
        pool,
        syms,
        lagrangian,
        forms,
        ad_star: eq.ad_star,
        rhs: eq.rhs,
    })
}
