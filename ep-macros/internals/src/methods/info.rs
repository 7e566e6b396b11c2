//! The metadata `info()` returns (`ep_core::SystemInfo`): names, structure constants,
//! representations, the defining or group matrices and the printed equations, as plain data.
//! The emitter writes it as a `static` ([`crate::emit`]); a run-time declaration builds the
//! same `SystemInfo` from it, so the two have the same fields with the same values.

use super::text;
use crate::checked::{display_name, CheckedSystem};
use crate::derive::{Derived, FirstOrderDerived, Inverse};

/// How the velocity follows from the momentum: `ep_core::LegendreInversion`'s variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inversion {
    /// A closed form.
    Explicit,
    /// A linear solve at run time (quadratic in xi, not diagonal).
    LinearSolve,
    /// Newton's method at run time (not quadratic in xi).
    Newton,
    /// None: a first-order Lagrangian's constraint with a gauge.
    FirstOrder,
}

impl Inversion {
    /// The variant's name (`Explicit`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Inversion::Explicit => "Explicit",
            Inversion::LinearSolve => "LinearSolve",
            Inversion::Newton => "Newton",
            Inversion::FirstOrder => "FirstOrder",
        }
    }
}

/// One advected quantity (`ep_core::AdvectedInfo`).
#[derive(Clone, Debug, PartialEq)]
pub struct AdvectedInfo {
    /// Its name.
    pub name: String,
    /// Its components' names.
    pub components: Vec<String>,
    /// `vector`, `adjoint` or `explicit`.
    pub rep_name: &'static str,
    /// The nonzero entries `(i, r, s, rho(e_i)_rs)`.
    pub rep: Vec<(usize, usize, usize, f64)>,
}

/// `ep_core::SystemInfo`'s fields, in its order.
#[derive(Clone, Debug, PartialEq)]
pub struct Info {
    /// The struct's name.
    pub name: String,
    /// `so3`, `se3`, `so31`, `poincare`, `so(N)`'s and `se(N)`'s names, or `declared`.
    pub algebra: &'static str,
    /// The basis names.
    pub basis: Vec<String>,
    /// The nonzero structure constants `(i, j, k, c_ij^k)`.
    pub structure_constants: Vec<(usize, usize, usize, f64)>,
    /// The velocity names.
    pub velocity: Vec<String>,
    /// The momentum names.
    pub momentum: Vec<String>,
    /// The advected quantities.
    pub advected: Vec<AdvectedInfo>,
    /// The group entries' names (`group = [..]`).
    pub group: Vec<String>,
    /// The struct's fields: the parameters.
    pub parameters: Vec<String>,
    /// The state's names (first order: the configuration alone).
    pub state: Vec<String>,
    /// The declared invariants' names.
    pub conserved: Vec<String>,
    /// How the Legendre map is inverted.
    pub legendre: Inversion,
    /// The equations in Unicode.
    pub equations_unicode: String,
    /// The Lagrangian in Unicode.
    pub lagrangian_unicode: String,
    /// The defining matrices of a built-in algebra, or the representation a declared one gave
    /// in `group(names = [..], rep(..))`, row-major, one per basis element (empty for a
    /// declared algebra without one).
    pub matrices: Vec<Vec<f64>>,
    /// Their size (0 without).
    pub group_dim: usize,
    /// The attribute's text ([`CheckedSystem::declaration`]).
    pub declaration: String,
}

fn names(ids: &[syn::Ident]) -> Vec<String> {
    ids.iter().map(display_name).collect()
}

/// The metadata of the regular `decl` as derived in `d`.
pub fn regular(decl: &CheckedSystem, d: &Derived) -> Info {
    let legendre = match d.legendre.inverse {
        Inverse::Explicit(_) => Inversion::Explicit,
        Inverse::Solve { quadratic: true } => Inversion::LinearSolve,
        Inverse::Solve { quadratic: false } => Inversion::Newton,
    };
    let unicode = text::equations_unicode(decl, d);
    let lagrangian_unicode = text::unicode(&d.pool, d.lagrangian);
    with(
        decl,
        legendre,
        unicode,
        lagrangian_unicode,
        decl.state_names(),
    )
}

/// The metadata of the first-order `decl` as derived in `d` (its state: the configuration,
/// advected components then group entries, since the momentum is a function of it).
pub fn first_order(decl: &CheckedSystem, d: &mut FirstOrderDerived) -> Info {
    let unicode = text::first_order_unicode(decl, d);
    let lagrangian_unicode = text::unicode(&d.pool, d.lagrangian);
    let state = decl.state_names().split_off(decl.momentum.len());
    with(
        decl,
        Inversion::FirstOrder,
        unicode,
        lagrangian_unicode,
        state,
    )
}

fn with(
    decl: &CheckedSystem,
    legendre: Inversion,
    equations_unicode: String,
    lagrangian_unicode: String,
    state: Vec<String>,
) -> Info {
    let n = decl.algebra.dim();
    let mut structure_constants = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for (k, c) in decl.algebra.structure[i][j].iter().enumerate() {
                if !c.is_zero() {
                    structure_constants.push((i, j, k, c.to_f64()));
                }
            }
        }
    }
    let advected = decl
        .advected
        .iter()
        .map(|q| {
            let mut rep = Vec::new();
            for (i, m) in q.rep.iter().enumerate() {
                for (r, row) in m.iter().enumerate() {
                    for (s, v) in row.iter().enumerate() {
                        if !v.is_zero() {
                            rep.push((i, r, s, v.to_f64()));
                        }
                    }
                }
            }
            AdvectedInfo {
                name: display_name(&q.name),
                components: names(&q.components),
                rep_name: q.representation.name(),
                rep,
            }
        })
        .collect();
    let from_group = decl.group.as_ref().map(|g| &g.generators);
    let (matrices, group_dim) = match decl.algebra.matrices.as_ref().or(from_group) {
        None => (Vec::new(), 0),
        Some(ms) => (
            ms.iter()
                .map(|m| m.iter().flatten().map(|v| v.to_f64()).collect())
                .collect(),
            ms.first().map_or(0, Vec::len),
        ),
    };
    Info {
        name: display_name(&decl.name),
        algebra: decl.algebra.kind.name(),
        basis: names(&decl.algebra.basis),
        structure_constants,
        velocity: names(&decl.velocity),
        momentum: names(&decl.momentum),
        advected,
        group: names(decl.group_names()),
        parameters: names(&decl.fields),
        state,
        conserved: decl
            .conserved
            .iter()
            .map(|c| display_name(&c.name))
            .collect(),
        legendre,
        equations_unicode,
        lagrangian_unicode,
        matrices,
        group_dim,
        declaration: decl.declaration.clone(),
    }
}
