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
//! `dF/dx = ∂F/∂x + ∂F/∂xi · dxi/dx`, with `dxi/dx` in closed form or from the implicit-function
//! theorem (`dxi/dmu = H^-1`, `dxi/da = -H^-1 ∂mu/∂a`, `H = ∂²l/∂xi²`), so it is exact either way.

mod equations;
pub mod first_order;
mod legendre;
pub mod lower;
pub mod modular;
mod proofs;

pub use first_order::FirstOrderForms;
pub use legendre::{Inverse, Legendre};

use crate::model::SystemDecl;
use crate::symbolic::{Expr, Pool, ZeroMethod};
use lower::{lower, Scope};

/// The symbols of a declaration, in state order.
pub struct Symbols {
    /// `xi^i`, basis order.
    pub velocity: Vec<Expr>,
    /// `mu_i`, basis order.
    pub momentum: Vec<Expr>,
    /// The advected components, all quantities flattened in declaration order.
    pub advected: Vec<Expr>,
    /// The struct's `f64` fields.
    pub fields: Vec<Expr>,
    /// `d xi^i / d x_l`, one symbol per entry (values bound in the generated Jacobian).
    pub dxi_dx: Vec<Vec<Expr>>,
}

impl Symbols {
    /// The state symbols: momenta then advected components.
    pub fn state(&self) -> Vec<Expr> {
        self.momentum
            .iter()
            .chain(&self.advected)
            .copied()
            .collect()
    }
}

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
    /// `∂F/∂x` at fixed xi, row-major `N × N`.
    pub drhs_dx: Vec<Vec<Expr>>,
    /// `∂F/∂xi`, row-major `N × n`.
    pub drhs_dxi: Vec<Vec<Expr>>,
    /// `h(mu, a, xi) = <mu, xi> - l(xi, a)`.
    pub energy: Expr,
    /// `ad*_xi mu` in the velocity and momentum symbols.
    pub ad_star: Vec<Expr>,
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
pub fn derive(decl: &SystemDecl) -> syn::Result<Derivation> {
    let mut pool = Pool::new();
    let n = decl.algebra.basis.len();
    let mut scope = Scope::new();
    let intern = |pool: &mut Pool, scope: &mut Scope, id: &syn::Ident| {
        let e = pool.symbol(&id.to_string());
        scope.insert(id.to_string(), e);
        e
    };
    let velocity: Vec<Expr> = decl
        .velocity
        .iter()
        .map(|i| intern(&mut pool, &mut scope, i))
        .collect();
    let momentum: Vec<Expr> = decl
        .momentum
        .iter()
        .map(|i| intern(&mut pool, &mut scope, i))
        .collect();
    let advected: Vec<Expr> = decl
        .advected
        .iter()
        .flat_map(|q| q.components.iter())
        .map(|i| intern(&mut pool, &mut scope, i))
        .collect();
    let fields: Vec<Expr> = decl
        .fields
        .iter()
        .map(|i| intern(&mut pool, &mut scope, i))
        .collect();
    let state_len = n + advected.len();
    let dxi_dx = (0..n)
        .map(|i| {
            (0..state_len)
                .map(|l| pool.symbol(&format!("__ep_dxi_{i}_{l}")))
                .collect()
        })
        .collect();
    let syms = Symbols {
        velocity,
        momentum,
        advected,
        fields,
        dxi_dx,
    };

    let lagrangian = lower(&mut pool, &scope, &decl.lagrangian)?;
    if legendre::is_first_order(&mut pool, &syms, lagrangian) {
        return derive_first_order(pool, syms, scope, decl, lagrangian).map(Derivation::FirstOrder);
    }
    if let Some(g) = decl.gauge.first() {
        return Err(syn::Error::new(
            g.component.span(),
            "`gauge(...)` fixes velocity components of a first-order Lagrangian (linear in the velocity); \
             this Lagrangian is regular, its velocity is determined by the momentum: remove the gauge",
        ));
    }
    let legendre = legendre::legendre(&mut pool, &syms, lagrangian, decl)?;
    let eq = equations::equations(&mut pool, &syms, decl, lagrangian, &legendre);

    let invariant_scope: Scope = scope
        .iter()
        .filter(|(_, e)| !syms.velocity.contains(e))
        .map(|(k, v)| (k.clone(), *v))
        .collect();
    let mut invariants = Vec::new();
    for inv in &decl.conserved {
        invariants.push(lower(&mut pool, &invariant_scope, &inv.expr)?);
    }
    let proofs = proofs::prove_all(
        &mut pool,
        &syms,
        decl,
        &legendre,
        &eq.rhs,
        eq.energy,
        &invariants,
    )?;

    Ok(Derivation::Regular(Derived {
        pool,
        syms,
        lagrangian,
        legendre,
        rhs: eq.rhs,
        drhs_dx: eq.drhs_dx,
        drhs_dxi: eq.drhs_dxi,
        energy: eq.energy,
        ad_star: eq.ad_star,
        invariants,
        proofs,
    }))
}

fn derive_first_order(
    mut pool: Pool,
    syms: Symbols,
    scope: Scope,
    decl: &SystemDecl,
    lagrangian: Expr,
) -> syn::Result<FirstOrderDerived> {
    if let Some(inv) = decl.conserved.first() {
        return Err(syn::Error::new(
            inv.name.span(),
            "declared invariants are proved along Lie–Poisson flows of regular Lagrangians; for a first-order \
             Lagrangian the conserved quantities live on the group (e.g. the spatial momentum): remove `conserved(...)`",
        ));
    }
    let _ = scope;
    let momentum: Vec<Expr> = syms
        .velocity
        .iter()
        .map(|&v| pool.diff(lagrangian, v))
        .collect();
    let eq = equations::lie_poisson(&mut pool, &syms, decl, lagrangian);
    let forms = first_order::first_order(&mut pool, &syms, decl, &momentum, &eq.rhs)?;
    Ok(FirstOrderDerived {
        pool,
        syms,
        lagrangian,
        forms,
        ad_star: eq.ad_star,
        rhs: eq.rhs,
    })
}
