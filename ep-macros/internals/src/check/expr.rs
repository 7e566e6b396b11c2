//! Expressions (`lagrangian = ..`, `conserved(NAME = ..)`): validated against the allowed
//! symbols, operators and functions, and lowered to an [`Ast`].
//!
//! Every problem in an expression is reported (each unknown name once per declaration), with a
//! message that says what is allowed instead.

use std::cell::{Cell, RefCell};
use std::collections::HashSet;

use quote::ToTokens;

use super::names::{Kind, Names};
use crate::checked::{Ast, Func, Symbol};
use crate::ctxt::{did_you_mean, list, Ctxt};
use crate::limits::MAX_EXPONENT;
use crate::parse::literal_value;
use crate::rational::Rational;

/// Where an expression appears, which decides the symbols it may use.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// `l(xi, a)`: velocities, advected components, fields.
    Lagrangian,
    /// A conserved quantity, a function on the state: momenta, advected components, fields.
    Invariant,
    /// A force component: velocities, momenta, advected components, fields, inputs, the time
    /// `t`.
    Force,
}

const FUNCTIONS: &[&str] = &[".powi(n)", ".sqrt()", ".sin()", ".cos()", ".exp()", ".ln()"];

const ALLOWED: &str =
    "expressions are built from the declared names, the struct's fields, numeric \
                       literals, `+ - * /`, unary minus, parentheses and the methods `.powi(n)`, \
                       `.sqrt()`, `.sin()`, `.cos()`, `.exp()` and `.ln()`";

/// Lowers expressions, reporting into a [`Ctxt`].
pub struct Lowerer<'a> {
    cx: &'a Ctxt,
    names: &'a Names,
    velocity: Vec<String>,
    momentum: Vec<String>,
    /// Components of each advected quantity, by quantity name.
    components: Vec<(String, Vec<String>)>,
    /// Basis names of a built-in algebra (a declared algebra's are in `names`).
    builtin_basis: Vec<String>,
    algebra_name: String,
    reported: RefCell<HashSet<String>>,
    /// Symbols of the wrong kind met in the expression being lowered.
    misused: RefCell<Vec<syn::Ident>>,
    /// The product of the exponents of the powers enclosing the node being lowered (bounded by
    /// [`MAX_EXPONENT`]: `x.powi(1000).powi(1000)` is `x^1000000`).
    exponent_scale: Cell<i64>,
    /// The functions of `external(..)`: name and arity, in declaration order.
    externals: Vec<(String, usize)>,
}

impl<'a> Lowerer<'a> {
    /// A lowerer for the given declaration.
    pub fn new(
        cx: &'a Ctxt,
        names: &'a Names,
        velocity: &[syn::Ident],
        momentum: &[syn::Ident],
        components: Vec<(String, Vec<String>)>,
        builtin_basis: Vec<String>,
        algebra_name: String,
    ) -> Self {
        Lowerer {
            cx,
            names,
            velocity: velocity.iter().map(|i| i.to_string()).collect(),
            momentum: momentum.iter().map(|i| i.to_string()).collect(),
            components,
            builtin_basis,
            algebra_name,
            reported: RefCell::new(HashSet::new()),
            misused: RefCell::new(Vec::new()),
            exponent_scale: Cell::new(1),
            externals: Vec::new(),
        }
    }

    /// The same lowerer, accepting calls of the functions of `external(..)`.
    pub fn with_externals(mut self, externals: &[crate::checked::ExternalFn]) -> Self {
        self.externals = externals
            .iter()
            .map(|f| (f.name.to_string(), f.args.len()))
            .collect();
        self
    }

    /// Validate and lower `e`; `None` after reporting every problem in it.
    ///
    /// Symbols of the wrong kind for `ctx` (momenta in the Lagrangian, velocities in an
    /// invariant) are one mistake per expression however often they occur, so they are reported
    /// once, at the first, naming all of them.
    pub fn lower(&self, e: &syn::Expr, ctx: Context) -> Option<Ast> {
        self.misused.borrow_mut().clear();
        let ast = self.walk(e, ctx);
        let misused = std::mem::take(&mut *self.misused.borrow_mut());
        if let Some(first) = misused.first() {
            let mut names: Vec<String> = Vec::new();
            for m in &misused {
                let m = m.to_string();
                if !names.contains(&m) {
                    names.push(m);
                }
            }
            let what = match (ctx, names.len()) {
                (Context::Lagrangian, 1) => format!("`{}` is a momentum component", names[0]),
                (Context::Lagrangian, _) => format!("{} are momentum components", list(&names)),
                (Context::Invariant, 1) => format!("`{}` is a velocity component", names[0]),
                (Context::Invariant, _) => format!("{} are velocity components", list(&names)),
                (Context::Force, _) => unreachable!("a force may use every declared symbol"),
            };
            let msg = match ctx {
                Context::Lagrangian => format!(
                    "{what}, but the Lagrangian l(xi, a) is a function of the velocity components ({}), \
                     the advected components and the fields; the momenta follow from it as mu = dl/dxi",
                    list(&self.velocity)
                ),
                Context::Invariant => format!(
                    "{what}, but a conserved quantity is a function of the state: it may use only the \
                     momentum components ({}), the advected components and the fields",
                    list(&self.momentum)
                ),
                Context::Force => unreachable!("a force may use every declared symbol"),
            };
            self.cx.error_at(first.span(), msg);
            return None;
        }
        ast
    }

    fn walk(&self, e: &syn::Expr, ctx: Context) -> Option<Ast> {
        match e {
            syn::Expr::Lit(l) => match literal_value(&l.lit) {
                Ok(r) => Some(Ast::Num(r)),
                Err(err) => {
                    self.cx.syn_error(err);
                    None
                }
            },
            syn::Expr::Path(p) => self.path(p, ctx),
            syn::Expr::Paren(p) => self.walk(&p.expr, ctx),
            syn::Expr::Group(g) => self.walk(&g.expr, ctx),
            syn::Expr::Unary(u) => {
                let inner = self.walk(&u.expr, ctx);
                match u.op {
                    syn::UnOp::Neg(_) => inner.map(|a| Ast::Neg(Box::new(a))),
                    _ => {
                        self.cx.error_spanned_by(
                            u.op,
                            format!(
                                "the operator `{}` is not supported; {ALLOWED}",
                                u.op.to_token_stream()
                            ),
                        );
                        None
                    }
                }
            }
            syn::Expr::Binary(b) => self.binary(b, ctx),
            syn::Expr::MethodCall(m) => self.method(m, ctx),
            syn::Expr::Call(c) => match self.external_index(c) {
                Some(k) => self.external(c, k, ctx),
                None => {
                    self.call(c);
                    None
                }
            },
            syn::Expr::Field(f) => {
                let msg = match (&*f.base, &f.member) {
                    (syn::Expr::Path(p), syn::Member::Named(m)) if p.path.is_ident("self") => {
                        format!("write the field as `{m}`, without `self.`: the struct's fields are in scope by name")
                    }
                    _ => format!("field access is not supported; {ALLOWED}"),
                };
                self.cx.error_spanned_by(f, msg);
                None
            }
            syn::Expr::Cast(c) => {
                self.cx.error_spanned_by(
                    c,
                    "casts are not needed: every symbol and literal is already an `f64`",
                );
                None
            }
            syn::Expr::Index(i) => {
                self.cx.error_spanned_by(
                    i,
                    "indexing is not supported: every component has its own name in `velocity`, \
                     `momentum` or `advected`",
                );
                None
            }
            syn::Expr::Macro(m) => {
                self.cx.error_spanned_by(
                    m,
                    format!("macros are not supported in an expression; {ALLOWED}"),
                );
                None
            }
            other => {
                self.cx
                    .error_spanned_by(other, format!("unsupported expression syntax; {ALLOWED}"));
                None
            }
        }
    }

    fn path(&self, p: &syn::ExprPath, ctx: Context) -> Option<Ast> {
        let Some(ident) = p.path.get_ident().filter(|_| p.qself.is_none()) else {
            let last = p
                .path
                .segments
                .last()
                .map(|s| s.ident.to_string())
                .unwrap_or_default();
            let hint = if ["PI", "E", "TAU", "SQRT_2"].contains(&last.as_str()) {
                format!(
                    "; `{last}` is irrational, and literals are exact rationals: make it a field \
                     (`{}: f64`) and set it when constructing the struct",
                    last.to_lowercase()
                )
            } else {
                String::new()
            };
            self.cx.error_spanned_by(
                p,
                format!(
                    "paths are not supported: use a declared name or a field of `{}`{hint}",
                    self.names.struct_name()
                ),
            );
            return None;
        };
        let name = ident.to_string();
        match self.names.symbols.get(&name) {
            Some(Symbol::Momentum(_)) if ctx == Context::Lagrangian => {
                self.misused.borrow_mut().push(ident.clone());
                None
            }
            Some(Symbol::Velocity(_)) if ctx == Context::Invariant => {
                self.misused.borrow_mut().push(ident.clone());
                None
            }
            Some(Symbol::Input(_)) if ctx != Context::Force => {
                self.cx.error_at(
                    ident.span(),
                    format!(
                        "`{name}` is a control input, which only a force may read; {} does not \
                         depend on the inputs",
                        self.describe_context(ctx)
                    ),
                );
                None
            }
            Some(sym) => Some(Ast::Sym(sym)),
            None if name == super::input::TIME => {
                if ctx == Context::Force {
                    return Some(Ast::Sym(Symbol::Time));
                }
                self.cx.error_at(
                    ident.span(),
                    format!(
                        "`t` is the time, which only a force may read: {} depending on time is not \
                         supported (it would make the energy and the invariants time-dependent)",
                        self.describe_context(ctx)
                    ),
                );
                None
            }
            None => {
                self.unknown(ident, ctx);
                None
            }
        }
    }

    /// "the Lagrangian", "a conserved quantity", "a force".
    fn describe_context(&self, ctx: Context) -> &'static str {
        match ctx {
            Context::Lagrangian => "the Lagrangian",
            Context::Invariant => "a conserved quantity",
            Context::Force => "a force",
        }
    }

    fn unknown(&self, ident: &syn::Ident, ctx: Context) {
        let name = ident.to_string();
        if !self.reported.borrow_mut().insert(name.clone()) {
            return;
        }
        let what = self.describe_context(ctx);
        let uses = match ctx {
            Context::Lagrangian => format!("the velocity components ({})", list(&self.velocity)),
            Context::Invariant => format!("the momentum components ({})", list(&self.momentum)),
            Context::Force => format!(
                "the velocity components ({}), the momentum components ({}), the inputs, the time `t`",
                list(&self.velocity),
                list(&self.momentum)
            ),
        };
        let msg = match self.names.kind(&name) {
            Some(Kind::Quantity) => {
                let comps = self
                    .components
                    .iter()
                    .find(|(q, _)| *q == name)
                    .map(|(_, c)| list(c))
                    .unwrap_or_default();
                format!("`{name}` names an advected quantity, not a number; use its components {comps}")
            }
            Some(Kind::Invariant) => format!(
                "`{name}` is the name of a conserved quantity; {what} cannot refer to another declared \
                 expression, so write it out"
            ),
            Some(Kind::Basis) => format!(
                "`{name}` is a basis element of the algebra, not a number; {what} uses {uses}"
            ),
            _ if self.builtin_basis.contains(&name) => format!(
                "`{name}` is a basis element of `{}`, not a number; {what} uses {uses}",
                self.algebra_name
            ),
            _ => {
                let candidates: Vec<&str> = self
                    .names
                    .symbols
                    .names()
                    .filter(|n| {
                        !matches!(
                            (ctx, self.names.symbols.get(n)),
                            (Context::Lagrangian, Some(Symbol::Momentum(_)))
                                | (Context::Invariant, Some(Symbol::Velocity(_)))
                        )
                    })
                    .collect();
                let mut sorted = candidates;
                sorted.sort_unstable();
                let kinds = match ctx {
                    Context::Lagrangian => "a velocity component, an advected component",
                    Context::Invariant => "a momentum component, an advected component",
                    Context::Force => "a velocity or momentum component, an advected component, an input",
                };
                format!(
                    "unknown symbol `{name}`: it is not {kinds} or a field of `{}`{}",
                    self.names.struct_name(),
                    did_you_mean(&name, sorted)
                )
            }
        };
        self.cx.error_at(ident.span(), msg);
    }

    fn binary(&self, b: &syn::ExprBinary, ctx: Context) -> Option<Ast> {
        let l = self.walk(&b.left, ctx);
        let r = self.walk(&b.right, ctx);
        let op = match b.op {
            syn::BinOp::Add(_) | syn::BinOp::Sub(_) | syn::BinOp::Mul(_) | syn::BinOp::Div(_) => {
                b.op
            }
            other => {
                let hint = match other {
                    syn::BinOp::BitXor(_) => {
                        "; `^` is bitwise xor in Rust: write a power as `x.powi(2)`"
                    }
                    _ => "",
                };
                self.cx.error_spanned_by(
                    other,
                    format!(
                        "the operator `{}` is not supported; {ALLOWED}{hint}",
                        other.to_token_stream()
                    ),
                );
                return None;
            }
        };
        let (l, r) = (Box::new(l?), Box::new(r?));
        Some(match op {
            syn::BinOp::Add(_) => Ast::Add(l, r),
            syn::BinOp::Sub(_) => Ast::Sub(l, r),
            syn::BinOp::Mul(_) => Ast::Mul(l, r),
            _ => {
                if matches!(*r, Ast::Num(x) if x.is_zero()) {
                    self.cx.error_spanned_by(&b.right, "division by zero");
                    return None;
                }
                Ast::Div(l, r, syn::spanned::Spanned::span(&b.right))
            }
        })
    }

    fn method(&self, m: &syn::ExprMethodCall, ctx: Context) -> Option<Ast> {
        let name = m.method.to_string();
        if name == "powi" && m.turbofish.is_none() {
            return self.power(m, ctx);
        }
        let receiver = self.walk(&m.receiver, ctx);
        if let Some(t) = &m.turbofish {
            self.cx
                .error_spanned_by(t, format!("`.{name}` takes no generic arguments"));
            return None;
        }
        let Some(func) = Func::from_name(&name) else {
            let hint = match name.as_str() {
                "powf" => {
                    "; a non-integer power is not supported: use `.sqrt()`, or `.exp()` and `.ln()`"
                }
                "log" | "log10" | "log2" => "; the natural logarithm is `.ln()`",
                "tan" => "; write `x.sin() / x.cos()`",
                _ => "",
            };
            self.cx.error_at(
                m.method.span(),
                format!(
                    "unknown function `.{name}()`; the allowed functions are the methods {}{hint}",
                    list(FUNCTIONS)
                ),
            );
            return None;
        };
        if !m.args.is_empty() {
            self.cx
                .error_spanned_by(&m.args, format!("`.{name}()` takes no arguments"));
            return None;
        }
        Some(Ast::Call(
            func,
            Box::new(receiver?),
            syn::spanned::Spanned::span(m),
        ))
    }

    /// `x.powi(n)`: the exponent is checked (and bounded) before the base is lowered, so that
    /// nested powers are bounded by the product of their exponents.
    fn power(&self, m: &syn::ExprMethodCall, ctx: Context) -> Option<Ast> {
        let args: Vec<&syn::Expr> = m.args.iter().collect();
        let [arg] = args.as_slice() else {
            self.walk(&m.receiver, ctx);
            self.cx.error_spanned_by(
                &m.method,
                format!(
                    "`.powi(n)` takes one integer exponent, e.g. `.powi(2)`; found {} arguments",
                    args.len()
                ),
            );
            return None;
        };
        let Some(n) = self.exponent(arg) else {
            self.walk(&m.receiver, ctx);
            return None;
        };
        let outer = self.exponent_scale.get();
        let scale = outer.saturating_mul(i64::from(n).abs().max(1));
        if i64::from(n).abs() > MAX_EXPONENT {
            self.cx.error_spanned_by(
                arg,
                format!(
                    "the exponent {n} is beyond MAX_EXPONENT = {MAX_EXPONENT}, the bound on powers in a \
                     declaration"
                ),
            );
            return None;
        }
        if scale > MAX_EXPONENT {
            self.cx.error_spanned_by(
                arg,
                format!(
                    "nested powers multiply their exponents to {scale}, beyond MAX_EXPONENT = \
                     {MAX_EXPONENT}, the bound on powers in a declaration"
                ),
            );
            return None;
        }
        self.exponent_scale.set(scale);
        let receiver = self.walk(&m.receiver, ctx);
        self.exponent_scale.set(outer);
        Some(Ast::Powi(
            Box::new(receiver?),
            n,
            syn::spanned::Spanned::span(m),
        ))
    }

    /// The exponent of `.powi(n)`: an integer literal, possibly negated or parenthesized.
    fn exponent(&self, e: &syn::Expr) -> Option<i32> {
        fn int(e: &syn::Expr) -> Result<i32, ()> {
            match e {
                syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Int(i),
                    ..
                }) if i.suffix().is_empty() || i.suffix() == "i32" => {
                    i.base10_parse::<i32>().map_err(|_| ())
                }
                syn::Expr::Unary(syn::ExprUnary {
                    op: syn::UnOp::Neg(_),
                    expr,
                    ..
                }) => int(expr).and_then(|n| n.checked_neg().ok_or(())),
                syn::Expr::Paren(p) => int(&p.expr),
                syn::Expr::Group(g) => int(&g.expr),
                _ => Err(()),
            }
        }
        if let Ok(n) = int(e) {
            return Some(n);
        }
        let float = |e: &syn::Expr| -> Option<Rational> {
            let mut cur = e;
            let mut neg = false;
            loop {
                match cur {
                    syn::Expr::Unary(syn::ExprUnary {
                        op: syn::UnOp::Neg(_),
                        expr,
                        ..
                    }) => {
                        neg = !neg;
                        cur = expr;
                    }
                    syn::Expr::Paren(p) => cur = &p.expr,
                    syn::Expr::Lit(syn::ExprLit {
                        lit: lit @ syn::Lit::Float(_),
                        ..
                    }) => {
                        let v = literal_value(lit).ok()?;
                        return Some(if neg { v.checked_neg()? } else { v });
                    }
                    _ => return None,
                }
            }
        };
        let text = e.to_token_stream().to_string();
        let msg = match float(e) {
            Some(v) if v.is_integer() => format!(
                "`.powi(n)` takes an integer exponent, and `{text}` is a float: write `.powi({v})`"
            ),
            Some(_) => format!(
                "`.powi(n)` takes an integer exponent, found `{text}`; a non-integer power is not \
                 supported: use `.sqrt()` (e.g. `x.powi(3).sqrt()` for x^(3/2))"
            ),
            None => format!(
                "`.powi(n)` takes an integer literal exponent such as `2` or `-1` (within i32), found `{text}`"
            ),
        };
        self.cx.error_spanned_by(e, msg);
        None
    }

    /// `sin(x)`, `f64::sqrt(x)`, `foo(x)`: never allowed, with the method form suggested.
    /// The index of the external function `c` calls, if it calls one by its bare name.
    fn external_index(&self, c: &syn::ExprCall) -> Option<usize> {
        let syn::Expr::Path(p) = &*c.func else {
            return None;
        };
        let name = p.path.get_ident()?.to_string();
        self.externals.iter().position(|(n, _)| *n == name)
    }

    /// `f(a, ..)` of an external function: one argument per declared one; in the Lagrangian
    /// the arguments may not contain velocities (the Legendre map is inverted at compile time,
    /// so how l depends on xi must be known there).
    fn external(&self, c: &syn::ExprCall, k: usize, ctx: Context) -> Option<Ast> {
        let (name, arity) = &self.externals[k];
        let args: Vec<Option<Ast>> = c.args.iter().map(|a| self.walk(a, ctx)).collect();
        if c.args.len() != *arity {
            self.cx.error_spanned_by(
                c,
                format!(
                    "`{name}` is declared in `external(..)` with {arity} argument{}, but this call passes {}",
                    if *arity == 1 { "" } else { "s" },
                    c.args.len()
                ),
            );
            return None;
        }
        let args: Vec<Ast> = args.into_iter().collect::<Option<_>>()?;
        if ctx == Context::Lagrangian {
            if let Some((arg, _)) = c.args.iter().zip(&args).find(|(_, a)| mentions_velocity(a)) {
                self.cx.error_spanned_by(
                    arg,
                    format!(
                        "an argument of the external function `{name}` in the Lagrangian may not contain \
                         velocity components: the Legendre map mu = dl/dxi is inverted at compile time, \
                         so l must depend on the velocities through written-out terms; external \
                         functions may depend on the advected components, the group entries and the fields"
                    ),
                );
                return None;
            }
        }
        Some(Ast::External(k, args, syn::spanned::Spanned::span(c)))
    }

    fn call(&self, c: &syn::ExprCall) {
        let fname = match &*c.func {
            syn::Expr::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
            _ => None,
        };
        let Some(fname) = fname else {
            self.cx
                .error_spanned_by(c, format!("unsupported expression syntax; {ALLOWED}"));
            return;
        };
        let receiver = |arg: &syn::Expr| {
            let t = arg.to_token_stream().to_string();
            match arg {
                syn::Expr::Path(_)
                | syn::Expr::Lit(_)
                | syn::Expr::Paren(_)
                | syn::Expr::MethodCall(_) => t,
                _ => format!("({t})"),
            }
        };
        let args: Vec<&syn::Expr> = c.args.iter().collect();
        let known = Func::from_name(&fname).is_some() || fname == "powi";
        let msg = if known {
            let suggestion = match (fname.as_str(), args.as_slice()) {
                ("powi", [x, n]) => format!("`{}.powi({})`", receiver(x), n.to_token_stream()),
                (f, [x]) if f != "powi" => format!("`{}.{f}()`", receiver(x)),
                ("powi", _) => "`x.powi(n)`".to_string(),
                (f, _) => format!("`x.{f}()`"),
            };
            format!("function call syntax is not supported: write the method form {suggestion}")
        } else {
            let externals: Vec<&str> = self.externals.iter().map(|(n, _)| n.as_str()).collect();
            let declared = if externals.is_empty() {
                "; a function known only at run time is declared in `external(NAME(ARG, ..))`"
                    .to_string()
            } else {
                format!(
                    "; the external functions are {}{}",
                    list(&externals),
                    did_you_mean(&fname, externals.iter().copied())
                )
            };
            format!(
                "unknown function `{fname}`; the allowed functions are the methods {} (written `x.sin()`, \
                 not `sin(x)`){declared}",
                list(FUNCTIONS)
            )
        };
        self.cx.error_spanned_by(&c.func, msg);
    }
}

/// Whether `a` uses a velocity component.
fn mentions_velocity(a: &Ast) -> bool {
    match a {
        Ast::Num(_) => false,
        Ast::Sym(s) => matches!(s, Symbol::Velocity(_)),
        Ast::Neg(x) | Ast::Powi(x, ..) | Ast::Call(_, x, _) => mentions_velocity(x),
        Ast::Add(x, y) | Ast::Sub(x, y) | Ast::Mul(x, y) | Ast::Div(x, y, _) => {
            mentions_velocity(x) || mentions_velocity(y)
        }
        Ast::External(_, args, _) => args.iter().any(mentions_velocity),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proc_macro2::Span;
    use syn::parse_quote;

    fn ident(s: &str) -> syn::Ident {
        syn::Ident::new(s, Span::call_site())
    }

    /// A heavy-top-like scope: velocities w1..w3, momenta p1..p3, gamma = [g1, g2, g3], field m.
    fn with_scope<R>(f: impl FnOnce(&Ctxt, &Lowerer) -> R) -> (R, Vec<String>) {
        let cx = Ctxt::new();
        let mut names = Names::new("Top".into());
        let w: Vec<syn::Ident> = ["w1", "w2", "w3"].iter().map(|s| ident(s)).collect();
        let p: Vec<syn::Ident> = ["p1", "p2", "p3"].iter().map(|s| ident(s)).collect();
        names.declare(&cx, &ident("m"), Kind::Field, Some(Symbol::Field(0)));
        for (i, x) in w.iter().enumerate() {
            names.declare(&cx, x, Kind::Velocity, Some(Symbol::Velocity(i)));
        }
        for (i, x) in p.iter().enumerate() {
            names.declare(&cx, x, Kind::Momentum, Some(Symbol::Momentum(i)));
        }
        names.declare(&cx, &ident("gamma"), Kind::Quantity, None);
        for (c, g) in ["g1", "g2", "g3"].iter().enumerate() {
            let sym = Symbol::Advected {
                quantity: 0,
                component: c,
            };
            names.declare(&cx, &ident(g), Kind::Component("gamma".into()), Some(sym));
        }
        names.declare(&cx, &ident("norm"), Kind::Invariant, None);
        let comps = vec![(
            "gamma".to_string(),
            vec!["g1".into(), "g2".into(), "g3".into()],
        )];
        let basis = vec!["e1".into(), "e2".into(), "e3".into()];
        let lw = Lowerer::new(&cx, &names, &w, &p, comps, basis, "so3".into());
        let out = f(&cx, &lw);
        drop(lw);
        let errors = match cx.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        };
        (out, errors)
    }

    fn lag(e: syn::Expr) -> (Option<Ast>, Vec<String>) {
        with_scope(|_, lw| lw.lower(&e, Context::Lagrangian))
    }

    fn inv(e: syn::Expr) -> (Option<Ast>, Vec<String>) {
        with_scope(|_, lw| lw.lower(&e, Context::Invariant))
    }

    fn num(n: i128, d: i128) -> Box<Ast> {
        Box::new(Ast::Num(Rational::new(n, d).unwrap()))
    }

    #[test]
    fn lowers_the_allowed_language() {
        let (ast, errors) = lag(parse_quote!(
            0.5 * m * w1.powi(-2) - (g1.sqrt() + -w2.sin()) / 4
        ));
        assert!(errors.is_empty(), "{errors:?}");
        let w1 = Box::new(Ast::Sym(Symbol::Velocity(0)));
        let expected = Ast::Sub(
            Box::new(Ast::Mul(
                Box::new(Ast::Mul(num(1, 2), Box::new(Ast::Sym(Symbol::Field(0))))),
                Box::new(Ast::Powi(w1, -2, Span::call_site())),
            )),
            Box::new(Ast::Div(
                Box::new(Ast::Add(
                    Box::new(Ast::Call(
                        Func::Sqrt,
                        Box::new(Ast::Sym(Symbol::Advected {
                            quantity: 0,
                            component: 0,
                        })),
                        Span::call_site(),
                    )),
                    Box::new(Ast::Neg(Box::new(Ast::Call(
                        Func::Sin,
                        Box::new(Ast::Sym(Symbol::Velocity(1))),
                        Span::call_site(),
                    )))),
                )),
                num(4, 1),
                Span::call_site(),
            )),
        );
        // Spans are not compared: outside a macro they print alike, unless proc-macro2's
        // `span-locations` is on (the run-time path enables it), when they print their bytes.
        assert_eq!(
            without_spans(&format!("{:?}", ast.unwrap())),
            without_spans(&format!("{expected:?}"))
        );
        let (ast, errors) = lag(parse_quote!(
            w1.cos().exp().ln() * 1e-3 * 2f64 * w3.powi((3))
        ));
        assert!(errors.is_empty(), "{errors:?}");
        assert!(ast.is_some());
        let (ast, errors) = inv(parse_quote!(p1 * g1 + m));
        assert!(errors.is_empty(), "{errors:?}");
        assert!(matches!(ast, Some(Ast::Add(..))));
    }

    /// `text` with every `bytes(A..B)` of a span's debug form written `bytes(..)`.
    fn without_spans(text: &str) -> String {
        let mut out = String::new();
        let mut rest = text;
        while let Some(k) = rest.find("bytes(") {
            out.push_str(&rest[..k]);
            out.push_str("bytes(..)");
            rest = &rest[k..];
            rest = &rest[rest.find(')').map_or(rest.len(), |e| e + 1)..];
        }
        out.push_str(rest);
        out
    }

    #[test]
    fn rejections_say_what_is_allowed() {
        for (e, expect) in [
            (parse_quote!(w1 % 2), "the operator `%` is not supported"),
            (parse_quote!(w1 ^ 2), "`^` is bitwise xor"),
            (parse_quote!(sin(w1)), "write the method form `w1.sin()`"),
            (parse_quote!(f64::sqrt(w1 + w2)), "`(w1 + w2).sqrt()`"),
            (parse_quote!(powi(w1, 2)), "`w1.powi(2)`"),
            (parse_quote!(tan(w1)), "unknown function `tan`"),
            (parse_quote!(w1.tan()), "unknown function `.tan()`"),
            (parse_quote!(w1.powf(0.5)), "a non-integer power"),
            (parse_quote!(w1.powi(2.0)), "write `.powi(2)`"),
            (parse_quote!(w1.powi(1.5)), "found `1.5`"),
            (parse_quote!(w1.powi(m)), "integer literal exponent"),
            (parse_quote!(w1.powi()), "takes one integer exponent"),
            (parse_quote!(w1.sqrt(2)), "takes no arguments"),
            (parse_quote!(w1 as f64), "casts are not needed"),
            (parse_quote!(w1[0]), "indexing is not supported"),
            (parse_quote!(self.m), "without `self.`"),
            (parse_quote!(std::f64::consts::PI), "`PI` is irrational"),
            (parse_quote!(w4), "unknown symbol `w4`"),
            (parse_quote!(p1 * w1), "`p1` is a momentum component"),
            (parse_quote!(gamma * w1), "names an advected quantity"),
            (parse_quote!(e1 * w1), "basis element of `so3`"),
            (parse_quote!(norm + w1), "name of a conserved quantity"),
            (parse_quote!(w1 / 0), "division by zero"),
            (parse_quote!(w1 * 2u32), "suffix `u32`"),
            (
                parse_quote!(if w1 { w2 } else { w3 }),
                "unsupported expression syntax",
            ),
            (parse_quote!(!w1), "the operator `!`"),
            (parse_quote!(vec![w1]), "macros are not supported"),
        ] {
            let e: syn::Expr = e;
            let (ast, errors) = lag(e.clone());
            assert!(ast.is_none());
            assert_eq!(errors.len(), 1, "{}: {errors:?}", e.to_token_stream());
            assert!(
                errors[0].contains(expect),
                "{} does not contain {expect}",
                errors[0]
            );
        }
    }

    #[test]
    fn invariants_may_not_use_velocities() {
        let (_, errors) = inv(parse_quote!(p1 * w1));
        assert_eq!(errors.len(), 1);
        assert!(
            errors[0].contains("`w1` is a velocity component"),
            "{}",
            errors[0]
        );
        // Several velocities: one error naming them all.
        let (_, errors) = inv(parse_quote!(w1 * g1 + w2 * g2 + w1 * g3));
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(
            errors[0].starts_with("`w1` and `w2` are velocity components"),
            "{}",
            errors[0]
        );
        let (_, errors) = lag(parse_quote!(p1 * p2));
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(
            errors[0].starts_with("`p1` and `p2` are momentum components"),
            "{}",
            errors[0]
        );
    }

    #[test]
    fn reports_every_problem_once() {
        // Two distinct unknown names and one bad operator: three errors; a repeated unknown
        // name is reported once.
        let (_, errors) = lag(parse_quote!(x1 * x1 + x2 % w1));
        assert_eq!(errors.len(), 3, "{errors:?}");
        assert!(errors[0].contains("did you mean") || errors[0].contains("unknown symbol `x1`"));
    }

    #[test]
    fn suggests_close_names() {
        let (_, errors) = lag(parse_quote!(ww1));
        assert!(errors[0].contains("did you mean `w1`?"), "{}", errors[0]);
    }
}
