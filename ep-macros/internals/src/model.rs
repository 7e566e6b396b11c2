//! The checked declaration: what `#[euler_poincare]` was asked to derive, after parsing and
//! every compile-time check. `derive` and `emit` read only this.
//!
//! Every symbol keeps the `syn::Ident` the user wrote (hence its span), so later stages can
//! still point at the user's tokens. Expressions are kept both as the user's validated
//! `syn::Expr` (for spans) and lowered to an [`Ast`] whose leaves are resolved [`Symbol`]s and
//! exact rational constants.

use std::collections::HashMap;

use proc_macro2::Span;

use crate::rational::Rational;

/// A matrix, row-major, exact.
pub type Matrix = Vec<Vec<Rational>>;

/// A declaration that passed every check in [`crate::check`].
pub struct SystemDecl {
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
    /// The reduced Lagrangian l(xi, a), validated: only velocities, advected components,
    /// fields, literals and the allowed operations.
    pub lagrangian: syn::Expr,
    /// [`SystemDecl::lagrangian`] lowered.
    pub lagrangian_ast: Ast,
    /// The declared invariants, in declaration order.
    pub conserved: Vec<Invariant>,
    /// Velocity components fixed by `gauge(..)` (first-order Lagrangians).
    pub gauge: Vec<GaugeFix>,
    /// Whether to emit the `#[cfg(test)]` self-tests (`self_tests = false` turns them off).
    pub self_tests: bool,
    /// The span of the whole attribute (`Span::call_site()` of the macro).
    pub attr_span: Span,
    /// Every declared symbol by name.
    pub symbols: SymbolTable,
}

/// A Lie algebra with a basis and exact structure constants.
pub struct Algebra {
    /// `"so3"`, `"se3"`, `"so31"`, `"poincare"` or `"declared"`.
    pub name: String,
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
    /// `"vector"`, `"adjoint"` or `"explicit"`.
    pub rep_name: String,
    /// `rep[i]` is rho(e_i), a dim V × dim V matrix (zero for basis elements not listed).
    /// rho([e_i, e_j]) = [rho(e_i), rho(e_j)] has been checked.
    pub rep: Vec<Matrix>,
}

/// A declared invariant.
pub struct Invariant {
    /// Its name, as given in `conserved(NAME = ..)`.
    pub name: syn::Ident,
    /// The validated expression (momenta, advected components, fields, literals).
    pub expr: syn::Expr,
    /// [`Invariant::expr`] lowered.
    pub ast: Ast,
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
        /// Index into [`SystemDecl::advected`].
        quantity: usize,
        /// Index into that quantity's components.
        component: usize,
    },
    /// Field `f` of the struct (a parameter).
    Field(usize),
}

/// Names of the symbols an expression can use, resolved to [`Symbol`]s.
#[derive(Clone, Debug, Default)]
pub struct SymbolTable {
    map: HashMap<String, Symbol>,
}

impl SymbolTable {
    /// Record `name` as `sym`; returns the previous meaning if the name was taken.
    pub fn insert(&mut self, name: String, sym: Symbol) -> Option<Symbol> {
        match self.map.get(&name) {
            Some(prev) => Some(*prev),
            None => {
                self.map.insert(name, sym);
                None
            }
        }
    }

    /// What `name` stands for.
    pub fn get(&self, name: &str) -> Option<Symbol> {
        self.map.get(name).copied()
    }

    /// All names (unordered).
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.map.keys().map(String::as_str)
    }
}

/// An elementary function allowed as a method (`x.sqrt()`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// `.sqrt()`
    Sqrt,
    /// `.sin()`
    Sin,
    /// `.cos()`
    Cos,
    /// `.exp()`
    Exp,
    /// `.ln()`
    Ln,
}

impl Func {
    /// The method name.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Exp => "exp",
            Func::Ln => "ln",
        }
    }

    /// The function called `name`, if allowed.
    pub fn from_name(name: &str) -> Option<Func> {
        Some(match name {
            "sqrt" => Func::Sqrt,
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            _ => return None,
        })
    }
}

/// A validated expression with resolved symbols and exact constants.
#[derive(Clone, Debug, PartialEq)]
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
    /// `a / b`
    Div(Box<Ast>, Box<Ast>),
    /// `a.powi(n)`
    Powi(Box<Ast>, i32),
    /// `a.sqrt()`, `a.sin()`, ...
    Call(Func, Box<Ast>),
}

impl Ast {
    /// Every symbol occurring in the expression, in order of first occurrence.
    pub fn symbols(&self) -> Vec<Symbol> {
        fn walk(a: &Ast, out: &mut Vec<Symbol>) {
            match a {
                Ast::Num(_) => {}
                Ast::Sym(s) => {
                    if !out.contains(s) {
                        out.push(*s);
                    }
                }
                Ast::Neg(x) | Ast::Powi(x, _) | Ast::Call(_, x) => walk(x, out),
                Ast::Add(x, y) | Ast::Sub(x, y) | Ast::Mul(x, y) | Ast::Div(x, y) => {
                    walk(x, out);
                    walk(y, out);
                }
            }
        }
        let mut out = Vec::new();
        walk(self, &mut out);
        out
    }
}

impl SystemDecl {
    /// What the identifier `ident` in an expression stands for.
    pub fn classify(&self, ident: &syn::Ident) -> Option<Symbol> {
        self.symbols.get(&ident.to_string())
    }

    /// Names of the state components: the momenta in basis order, then each advected
    /// quantity's components in declaration order (docs/ARCHITECTURE.md, "Conventions").
    pub fn state_names(&self) -> Vec<String> {
        self.momentum
            .iter()
            .chain(self.advected.iter().flat_map(|a| a.components.iter()))
            .map(|i| i.to_string())
            .collect()
    }

    /// N, the length of the state x = (mu, a).
    pub fn state_len(&self) -> usize {
        self.momentum.len()
            + self
                .advected
                .iter()
                .map(|a| a.components.len())
                .sum::<usize>()
    }

    /// The position in the state x of a momentum or advected component; `None` for velocities
    /// and fields, which are not part of the state.
    pub fn state_index(&self, sym: Symbol) -> Option<usize> {
        match sym {
            Symbol::Momentum(i) => Some(i),
            Symbol::Advected {
                quantity,
                component,
            } => {
                let before: usize = self.advected[..quantity]
                    .iter()
                    .map(|a| a.components.len())
                    .sum();
                Some(self.momentum.len() + before + component)
            }
            Symbol::Velocity(_) | Symbol::Field(_) => None,
        }
    }

    /// The name the user gave `sym`.
    pub fn symbol_ident(&self, sym: Symbol) -> &syn::Ident {
        match sym {
            Symbol::Velocity(i) => &self.velocity[i],
            Symbol::Momentum(i) => &self.momentum[i],
            Symbol::Advected {
                quantity,
                component,
            } => &self.advected[quantity].components[component],
            Symbol::Field(f) => &self.fields[f],
        }
    }
}
