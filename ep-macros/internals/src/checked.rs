//! The checked IR, [`CheckedSystem`]: what `#[euler_poincare]` (or a declaration read from
//! text) was asked to derive, after parsing and every compile-time check. `derive`, `methods`
//! and `emit` read only this; [`crate::check::build`] makes it.
//!
//! Every symbol keeps the `syn::Ident` the user wrote (hence its span), so later stages can
//! still point at the user's tokens. Expressions are lowered once, by [`crate::check`], to an
//! [`Ast`] whose leaves are resolved [`Symbol`]s and exact rational constants and whose
//! operations that can fail later (a division, a power) keep the span of the user's tokens.

use proc_macro2::Span;

use crate::rational::Rational;

/// A matrix, row-major, exact.
pub type Matrix = Vec<Vec<Rational>>;

/// A declaration that passed every check in [`crate::check`].
pub struct CheckedSystem {
    /// The user's struct, re-emitted unchanged.
    pub item: syn::ItemStruct,
    /// The struct's name.
    pub name: syn::Ident,
    /// The struct's fields (all `f64`), in declaration order.
    pub fields: Vec<syn::Ident>,
    /// The Lie algebra.
    pub algebra: Algebra,
    /// Names of the velocity components xi^i, in basis order.
    pub velocity: Vec<syn::Ident>,
    /// Names of the momentum components mu_i, in basis order.
    pub momentum: Vec<syn::Ident>,
    /// The advected quantities, in declaration order.
    pub advected: Vec<Advected>,
    /// The group element's entries, when the Lagrangian depends on g (`group = [..]`).
    pub group: Option<Group>,
    /// The reduced Lagrangian l(xi, a), lowered: only velocities, advected components,
    /// fields, exact constants and the allowed operations.
    pub lagrangian: Ast,
    /// The span of the user's Lagrangian expression.
    pub lagrangian_span: Span,
    /// The declared invariants, in declaration order.
    pub conserved: Vec<Invariant>,
    /// `force = [..]`, lowered: one body-frame component per momentum (over velocities,
    /// momenta, advected components, fields); empty when the system is unforced.
    pub force: Vec<Ast>,
    /// The span of the user's `[..]` after `force =` (the call site when there is none).
    pub force_span: Span,
    /// `input = [..]`: the control inputs the force reads, in order (empty without).
    pub inputs: Vec<syn::Ident>,
    /// Whether the force reads the time `t`.
    pub uses_time: bool,
    /// Velocity components fixed by `gauge(..)` (first-order Lagrangians).
    pub gauge: Vec<GaugeFix>,
    /// The run-time functions of `external(..)`, in declaration order (their index is the
    /// `function` argument of `ep_core::ExternalFunctions::external`).
    pub externals: Vec<ExternalFn>,
    /// Whether to emit the `#[cfg(test)]` self-tests (`self_tests = false` turns them off).
    pub self_tests: bool,
    /// The span of the whole attribute (`Span::call_site()` of the macro).
    pub attr_span: Span,
    /// The attribute's text (its tokens as the macro received them, raw identifiers kept),
    /// from which the run-time path derives the same equations again: recorded in
    /// `SystemInfo::declaration` so that tools can export a compiled system. Empty until the
    /// caller of [`crate::check::build`] sets it.
    pub declaration: String,
}

/// Where an algebra comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlgebraKind {
    /// A built-in, by its name in `algebra = NAME` (`so3`, `se3`, `so31`, `poincare`, `so(4)`, `se(3)`, ..).
    Builtin(&'static str),
    /// Declared in the attribute by `algebra(basis = [..], brackets = [..])`.
    Declared,
}

impl AlgebraKind {
    /// The name in `SystemInfo::algebra`: the built-in's name, or `declared`.
    pub fn name(self) -> &'static str {
        match self {
            AlgebraKind::Builtin(name) => name,
            AlgebraKind::Declared => "declared",
        }
    }

    /// How messages refer to the algebra: `` `so3` `` or `the declared algebra`.
    pub fn describe(self) -> String {
        match self {
            AlgebraKind::Builtin(name) => format!("`{name}`"),
            AlgebraKind::Declared => "the declared algebra".to_string(),
        }
    }
}

/// A Lie algebra with a basis and exact structure constants.
pub struct Algebra {
    /// A built-in or declared.
    pub kind: AlgebraKind,
    /// The span of the declaration (`so3`, or the whole `algebra(..)`).
    pub span: Span,
    /// Basis names. For built-ins they are made with [`Algebra::span`].
    pub basis: Vec<syn::Ident>,
    /// `structure[i][j][k] = c_ij^k`: `[e_i, e_j] = sum_k c_ij^k e_k`.
    pub structure: Vec<Vec<Vec<Rational>>>,
    /// The defining matrices of a built-in (one per basis element), from which `structure` was
    /// computed; `None` for a declared algebra.
    pub matrices: Option<Vec<Matrix>>,
}

impl Algebra {
    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.basis.len()
    }

    /// `[e_i, e_j]` as coefficients in the basis.
    pub fn bracket(&self, i: usize, j: usize) -> &[Rational] {
        &self.structure[i][j]
    }
}

/// An advected quantity a in a representation V of the algebra.
pub struct Advected {
    /// Its name (`gamma`).
    pub name: syn::Ident,
    /// Names of its components, in order; their number is dim V.
    pub components: Vec<syn::Ident>,
    /// Which representation.
    pub representation: Representation,
    /// `rep[i]` is rho(e_i), a dim V × dim V matrix (zero for basis elements not listed).
    /// rho([e_i, e_j]) = [rho(e_i), rho(e_j)] has been checked.
    pub rep: Vec<Matrix>,
}

/// The representation an advected quantity lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Representation {
    /// `rep = vector`: a built-in algebra's defining representation.
    Vector,
    /// `rep = adjoint`: `rho(e_i)_kj = c_ij^k`.
    Adjoint,
    /// `rep(e1 = [[..]], ..)`: matrices given in the attribute.
    Explicit,
}

impl Representation {
    /// The name in `AdvectedInfo::rep_name`.
    pub fn name(self) -> &'static str {
        match self {
            Representation::Vector => "vector",
            Representation::Adjoint => "adjoint",
            Representation::Explicit => "explicit",
        }
    }
}

/// The group element g in the algebra's defining representation, named entry by entry
/// (`group = [..]`), for a Lagrangian `l(xi, a, g)` that is not invariant.
///
/// `g` is `rows × size`; an affine representation (every generator's last row zero: `se3`,
/// `poincare`) leaves out g's constant last row `(0, .., 0, 1)`, so `rows = size - 1`.
pub struct Group {
    /// The entry names, row by row.
    pub names: Vec<syn::Ident>,
    /// The rows of g that are state (all, or all but an affine matrix's constant last row).
    pub rows: usize,
    /// The size of the defining matrices.
    pub size: usize,
    /// `generators[i]` is rho(e_i), `size × size`.
    pub generators: Vec<Matrix>,
}

impl Group {
    /// The symbol index of entry `(row, col)`.
    pub fn index(&self, row: usize, col: usize) -> usize {
        row * self.size + col
    }
}

/// A function declared in `external(NAME(ARG, ..))`, whose values and partial derivatives the
/// struct supplies at run time through `ep_core::ExternalFunctions`.
pub struct ExternalFn {
    /// Its name.
    pub name: syn::Ident,
    /// Its argument names (for messages and documentation; calls pass expressions).
    pub args: Vec<syn::Ident>,
}

/// A declared invariant.
pub struct Invariant {
    /// Its name, as given in `conserved(NAME = ..)`.
    pub name: syn::Ident,
    /// The lowered expression (momenta, advected components, fields, constants).
    pub expr: Ast,
}

/// A gauge condition `velocity component = constant`.
pub struct GaugeFix {
    /// The velocity component (checked to be one).
    pub component: syn::Ident,
    /// Its index in the velocity list.
    pub index: usize,
    /// The fixed value.
    pub value: Rational,
}

/// What a name in an expression stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Symbol {
    /// xi^i.
    Velocity(usize),
    /// mu_i.
    Momentum(usize),
    /// Component `component` of advected quantity `quantity`.
    Advected {
        /// Index into [`CheckedSystem::advected`].
        quantity: usize,
        /// Index into that quantity's components.
        component: usize,
    },
    /// Field `f` of the struct (a parameter).
    Field(usize),
    /// Entry `k` (row-major) of the group element ([`CheckedSystem::group`]).
    Group(usize),
    /// Control input `k` ([`CheckedSystem::inputs`]); forces only.
    Input(usize),
    /// The time `t`; forces only.
    Time,
}

/// The elementary functions allowed as methods (`x.sqrt()`, ...): the symbolic engine's one
/// table of them.
pub use crate::symbolic::Func;

/// A validated expression with resolved symbols and exact constants.
#[derive(Clone, Debug)]
pub enum Ast {
    /// An exact constant (literals are read exactly: `0.5` is 1/2).
    Num(Rational),
    /// A declared symbol or field.
    Sym(Symbol),
    /// `-a`
    Neg(Box<Ast>),
    /// `a + b`
    Add(Box<Ast>, Box<Ast>),
    /// `a - b`
    Sub(Box<Ast>, Box<Ast>),
    /// `a * b`
    Mul(Box<Ast>, Box<Ast>),
    /// `a / b`, with the span of the user's divisor (a divisor that simplifies to zero is an
    /// error found only after lowering).
    Div(Box<Ast>, Box<Ast>, Span),
    /// `a.powi(n)`, with the span of the user's call (`0.powi(-1)` is found after lowering).
    Powi(Box<Ast>, i32, Span),
    /// `a.sqrt()`, `a.sin()`, ..., with the span of the user's call (`(-1).sqrt()` is found
    /// after lowering).
    Call(Func, Box<Ast>, Span),
    /// `f(a, b, ..)` of the `usize`-th function of `external(..)`, one argument per declared
    /// one, with the span of the user's call.
    External(usize, Vec<Ast>, Span),
}

impl CheckedSystem {
    /// Names of the state components: the momenta in basis order, then each advected
    /// quantity's components in declaration order, then the group entries as listed
    /// (docs/ARCHITECTURE.md, "Conventions").
    pub fn state_names(&self) -> Vec<String> {
        self.momentum
            .iter()
            .chain(self.advected.iter().flat_map(|a| a.components.iter()))
            .chain(self.group_names())
            .map(display_name)
            .collect()
    }

    /// Whether the force reads inputs or the time, so that the system is a
    /// `ControlSystem<N, U>` (docs/ARCHITECTURE.md, "Inputs and time") rather than a
    /// `LiePoisson<N>`.
    pub fn is_controlled(&self) -> bool {
        !self.inputs.is_empty() || self.uses_time
    }

    /// The group entries' names (none without `group = [..]`).
    pub fn group_names(&self) -> &[syn::Ident] {
        self.group.as_ref().map_or(&[], |g| &g.names)
    }

    /// N, the length of the state x = (mu, a, g).
    pub fn state_len(&self) -> usize {
        self.momentum.len()
            + self
                .advected
                .iter()
                .map(|a| a.components.len())
                .sum::<usize>()
            + self.group_names().len()
    }
}

/// The name an identifier spells: `r#type` is `type` (what `parameters()`, `SystemInfo` and the
/// printed equations show). Raw identifiers that are not keywords never get here: the
/// attribute's `r#w1` is rewritten to `w1` before parsing ([`crate::idents`]).
pub fn display_name(ident: &syn::Ident) -> String {
    let text = ident.to_string();
    match text.strip_prefix("r#") {
        Some(name) => name.to_string(),
        None => text,
    }
}
