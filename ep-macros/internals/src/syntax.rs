//! The attribute as written: every entry of `#[euler_poincare(...)]` with the spans of its
//! tokens, before any check ([`RawAttr`] and its parts). [`crate::parse`] fills it in,
//! [`crate::defines`] substitutes the `define(..)`s in it, and [`crate::check`] turns it into
//! the checked IR ([`crate::checked::CheckedSystem`]). A leaf: it names only the exact numbers.

use proc_macro2::{Span, TokenStream};
use syn::Ident;

use crate::rational::Rational;

/// The top-level keys, in the order messages list them.
pub const KEYS: &[&str] = &[
    "algebra",
    "velocity",
    "momentum",
    "advected",
    "group",
    "external",
    "define",
    "lagrangian",
    "force",
    "input",
    "conserved",
    "gauge",
    "self_tests",
];

/// The keys a declaration must have.
pub const REQUIRED: &[&str] = &["algebra", "velocity", "momentum", "lagrangian"];

/// The attribute as written.
#[derive(Default)]
pub struct RawAttr {
    /// `algebra = ..` or `algebra(..)`.
    pub algebra: Option<RawAlgebra>,
    /// `velocity = [..]`.
    pub velocity: Option<NameList>,
    /// `momentum = [..]`.
    pub momentum: Option<NameList>,
    /// Every `advected(..)`, in order.
    pub advected: Vec<RawAdvected>,
    /// `group = [..]` or `group(names = [..], rep(..))`: the group element's entries, row by
    /// row.
    pub group: Option<NameList>,
    /// The `rep(..)` of `group(names = [..], rep(..))`: a faithful matrix representation of a
    /// declared algebra, in which g is written.
    pub group_rep: Option<RawGroupRep>,
    /// `external(f(x, y), ..)`: functions whose values the struct supplies at run time.
    pub external: Vec<RawExternal>,
    /// `define(NAME = EXPR, ..)`: named subexpressions, already substituted into the
    /// expressions below by the end of [`crate::parse::parse_attr`] ([`crate::defines`]).
    pub defines: Vec<RawInvariant>,
    /// `lagrangian = EXPR`.
    pub lagrangian: Option<syn::Expr>,
    /// `force = [EXPR, ..]`.
    pub force: Option<RawForce>,
    /// `input = [..]`: the names of the control inputs the force may read.
    pub input: Option<NameList>,
    /// `conserved(..)`.
    pub conserved: Vec<RawInvariant>,
    /// `gauge(..)`.
    pub gauge: Vec<RawGauge>,
    /// `self_tests = ..`.
    pub self_tests: Option<syn::LitBool>,
}

/// `force = [EXPR, ..]`: one expression per momentum component.
pub struct RawForce {
    /// The span of the whole `[..]`.
    pub span: Span,
    /// The components, in order.
    pub components: Vec<syn::Expr>,
}

/// The `rep(e1 = [[..]], ..)` inside `group(names = [..], rep(..))`.
pub struct RawGroupRep {
    /// `rep(..)` as written, for spans.
    pub tokens: TokenStream,
    /// One matrix per listed basis element.
    pub matrices: Vec<RawMatrix>,
}

/// One `NAME(ARG, ..)` in `external(..)`: an opaque function of named arguments.
pub struct RawExternal {
    /// The function's name.
    pub name: Ident,
    /// The argument names (only for messages and printing: the calls pass expressions).
    pub args: Vec<Ident>,
    /// The span of `NAME(ARG, ..)`.
    pub span: Span,
}

/// A bracketed list of names `[a, b, c]`.
pub struct NameList {
    /// The span of the whole `[..]`.
    pub span: Span,
    /// The names.
    pub names: Vec<Ident>,
}

/// The algebra as written.
pub enum RawAlgebra {
    /// `algebra = so3`.
    Builtin(Ident),
    /// `algebra = so(4)`: a member of a built-in family.
    Family {
        /// `so`.
        name: Ident,
        /// `4`, as written.
        size: syn::LitInt,
    },
    /// `algebra(basis = [..], brackets = [..])`.
    Declared {
        /// The `algebra` key and its parenthesized body, for spans.
        tokens: TokenStream,
        /// `basis = [..]`.
        basis: NameList,
        /// `brackets = [..]` (empty if omitted: an abelian algebra).
        brackets: Vec<RawBracket>,
    },
}

/// One declared bracket `[a, b] = rhs`.
pub struct RawBracket {
    /// The whole entry `[a, b] = rhs`, for spans.
    pub tokens: TokenStream,
    /// `a`.
    pub left: Ident,
    /// `b`.
    pub right: Ident,
    /// The right side, a linear combination of basis elements.
    pub rhs: syn::Expr,
}

/// One `advected(NAME = [..], rep ..)`.
pub struct RawAdvected {
    /// The `advected` key.
    pub key: Ident,
    /// `NAME`.
    pub name: Ident,
    /// `[..]`.
    pub components: NameList,
    /// The representation.
    pub rep: RawRep,
}

/// A representation as written.
pub enum RawRep {
    /// `rep = vector` / `rep = adjoint` (or an unknown name, rejected by the checks).
    Named(Ident),
    /// `rep(e1 = [[..], ..], ..)`.
    Explicit {
        /// `rep(..)` as written, for spans.
        tokens: TokenStream,
        /// One matrix per listed basis element.
        matrices: Vec<RawMatrix>,
    },
}

/// `e1 = [[..], ..]` in an explicit `rep(..)`.
pub struct RawMatrix {
    /// The basis element.
    pub element: Ident,
    /// The span of the outer `[..]`.
    pub span: Span,
    /// The rows.
    pub rows: Vec<RawRow>,
}

/// One row `[a, b, c]` of a matrix.
pub struct RawRow {
    /// The span of the row's `[..]`.
    pub span: Span,
    /// Its entries, read exactly.
    pub entries: Vec<Rational>,
}

/// `NAME = EXPR` in `conserved(..)`.
pub struct RawInvariant {
    /// The name.
    pub name: Ident,
    /// The expression.
    pub expr: syn::Expr,
}

/// `COMPONENT = VALUE` in `gauge(..)`.
pub struct RawGauge {
    /// The velocity component.
    pub component: Ident,
    /// The value, read exactly.
    pub value: Rational,
}

impl RawAttr {
    /// Every name the attribute itself declares, in the order the checks declare them
    /// (`check.rs`): a declared algebra's basis (a built-in's basis names may be fields),
    /// velocities, momenta, each advected quantity and its components, group entries,
    /// inputs, invariants, external functions and defines. The struct's fields come on top; a
    /// declaration without a struct (from text) makes every other name its expressions use a
    /// parameter.
    pub fn declared_names(&self) -> Vec<&Ident> {
        let mut names = Vec::new();
        if let Some(RawAlgebra::Declared { basis, .. }) = &self.algebra {
            names.extend(&basis.names);
        }
        for list in [&self.velocity, &self.momentum].into_iter().flatten() {
            names.extend(&list.names);
        }
        for a in &self.advected {
            names.push(&a.name);
            names.extend(&a.components.names);
        }
        if let Some(group) = &self.group {
            names.extend(&group.names);
        }
        if let Some(inputs) = &self.input {
            names.extend(&inputs.names);
        }
        names.extend(self.conserved.iter().map(|c| &c.name));
        names.extend(self.external.iter().map(|f| &f.name));
        names.extend(self.defines.iter().map(|d| &d.name));
        names
    }
}
