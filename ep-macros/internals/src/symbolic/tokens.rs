//! Emission as Rust tokens: straight-line `f64` arithmetic, about as lean as hand-written code.
//!
//! - every temporary of the [`Program`] is one `let __tP_K: f64 = …;` (hygienic names, so they
//!   cannot clash with the user's identifiers; numbered per program, so that two programs
//!   emitted into one body cannot shadow each other), everything else is inlined where used;
//! - `x²`, `x³` are `x * x`, `x * x * x`; higher powers `x.powi(k)` (which LLVM expands into
//!   multiplications for constant `k`);
//! - negative powers become divisions `a * b / (c * d)`, unless the reciprocal is shared, when it
//!   is computed once (`let __t0 = 1.0 / i1;`) and multiplied;
//! - a negative coefficient becomes a subtraction (`a - b`, `a - 2.0_f64 * b`), positive terms
//!   first; a coefficient ±1 is not multiplied;
//! - numbers are `f64` literals with the shortest representation that round-trips
//!   (`0.3333333333333333_f64`).
//!
//! The tokens that read a symbol come from the caller (`symbol(name)`, e.g. `p1` or `self.i1`)
//! and must be a primary expression (an identifier, a field access, an index), since they are
//! used as operands and method receivers without parentheses. Each output is a complete
//! expression; parenthesize it when embedding it in a larger operator expression.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use super::cse::build;
use super::cse::ir::{Ir, Program};
use super::node::{Expr, Node};
use super::pool::Pool;
use crate::rational::Rational;

/// `let` statements for the program's temporaries, plus one expression per output.
pub fn emit(
    pool: &Pool,
    program: &Program,
    symbol: &dyn Fn(&str) -> TokenStream,
) -> (TokenStream, Vec<TokenStream>) {
    let all: Vec<usize> = (0..program.output_nodes.len()).collect();
    emit_outputs(pool, program, &all, symbol)
}

/// As [`emit`] for the outputs with indices `which` only (e.g. the right-hand side of a program
/// that also holds the Jacobian): only the temporaries those outputs need are emitted, and one
/// used only once by them is inlined. An index out of range gives a `NaN` output.
pub fn emit_outputs(
    pool: &Pool,
    program: &Program,
    which: &[usize],
    symbol: &dyn Fn(&str) -> TokenStream,
) -> (TokenStream, Vec<TokenStream>) {
    let mask = program.temp_mask(which);
    let mut em = Emitter {
        pool,
        ir: &program.ir,
        names: vec![None; program.ir.len()],
        symbol,
    };
    let mut lets = TokenStream::new();
    let mut k = 0usize;
    for (i, &is_temp) in mask.iter().enumerate() {
        if !is_temp {
            continue;
        }
        let (value, _) = em.inline(i as u32);
        let name = Ident::new(&format!("__t{}_{k}", program.id), Span::mixed_site());
        lets.extend(quote!(let #name: f64 = #value;));
        em.names[i] = Some(name);
        k += 1;
    }
    let outs = which
        .iter()
        .map(|&w| match program.output_nodes.get(w) {
            Some(&o) => em.operand(o).0,
            None => quote!(::core::f64::NAN),
        })
        .collect();
    (lets, outs)
}

/// A single expression without sharing across outputs (for small things). Subexpressions used
/// more than once inside `e` still become temporaries, in a block `{ let …; value }`.
pub fn emit_expr(pool: &Pool, e: Expr, symbol: &dyn Fn(&str) -> TokenStream) -> TokenStream {
    let (ir, output_nodes) = build(pool, &[e]);
    let program = Program {
        temps: Vec::new(),
        outputs: vec![e],
        ir,
        output_nodes,
        id: 0,
    };
    let (lets, mut outs) = emit(pool, &program, symbol);
    let out = outs.pop().unwrap_or_else(|| quote!(::core::f64::NAN));
    if lets.is_empty() {
        out
    } else {
        quote!({ #lets #out })
    }
}

/// Binding strength of an emitted expression, to parenthesize exactly where needed.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Prec {
    /// `a + b`, `a - b`
    Sum,
    /// `a * b`, `a / b`
    Product,
    /// `-a`
    Unary,
    /// identifiers, literals, calls, parenthesized
    Atom,
}

type Tok = (TokenStream, Prec);

struct Emitter<'a> {
    pool: &'a Pool,
    ir: &'a [Ir],
    names: Vec<Option<Ident>>,
    symbol: &'a dyn Fn(&str) -> TokenStream,
}

fn paren_below(t: Tok, p: Prec) -> TokenStream {
    if t.1 < p {
        let inner = t.0;
        quote!((#inner))
    } else {
        t.0
    }
}

/// The literal `|v|` (finite) as `f64`.
fn literal(v: f64) -> TokenStream {
    if !v.is_finite() {
        return quote!(::core::f64::NAN);
    }
    match format!("{v:?}_f64").parse::<Literal>() {
        Ok(l) => quote!(#l),
        Err(_) => {
            let l = Literal::f64_suffixed(v);
            quote!(#l)
        }
    }
}

fn number(r: Rational) -> Tok {
    let v = r.to_f64();
    if v < 0.0 {
        let l = literal(-v);
        (quote!(-#l), Prec::Unary)
    } else {
        (literal(v), Prec::Atom)
    }
}

fn is_unit(c: Rational) -> bool {
    c.abs().is_one()
}

impl Emitter<'_> {
    fn operand(&self, i: u32) -> Tok {
        match &self.names[i as usize] {
            Some(n) => (quote!(#n), Prec::Atom),
            None => self.inline(i),
        }
    }

    /// As a method receiver.
    fn atom(&self, i: u32) -> TokenStream {
        paren_below(self.operand(i), Prec::Atom)
    }

    /// As an operand of `*` or `/`.
    fn factor(&self, i: u32) -> Tok {
        let t = self.operand(i);
        let p = t.1.max(Prec::Unary);
        (paren_below(t, Prec::Unary), p)
    }

    fn inline(&self, i: u32) -> Tok {
        match &self.ir[i as usize] {
            Ir::Num(r) => number(*r),
            Ir::Sym(e) => {
                let name = self.pool.symbol_name(*e).unwrap_or("");
                ((self.symbol)(name), Prec::Atom)
            }
            Ir::Add(k, ts) => self.sum(*k, ts),
            Ir::Mul(_) | Ir::Recip(_) | Ir::Pow(..) => self.product(Rational::ONE, i),
            Ir::Func(f, a) => {
                let recv = self.atom(*a);
                let m = Ident::new(f.name(), Span::call_site());
                (quote!(#recv.#m()), Prec::Atom)
            }
            Ir::External(e, args) => {
                let orders = match self.pool.node(*e) {
                    Node::External {
                        function, orders, ..
                    } => Some((*function as usize, orders.clone())),
                    _ => None,
                };
                let Some((function, orders)) = orders else {
                    return (quote!(::core::f64::NAN), Prec::Atom);
                };
                let args = args.iter().map(|&a| self.operand(a).0);
                (
                    quote!(::ep_core::ExternalFunctions::external(
                        self, #function, &[#(#orders),*], &[#(#args),*]
                    )),
                    Prec::Atom,
                )
            }
        }
    }

    /// `|coef| · node i` as one product `n₁ * n₂ / (d₁ * d₂)`.
    fn product(&self, coef: Rational, i: u32) -> Tok {
        let mut num: Vec<Tok> = Vec::new();
        let mut den: Vec<Tok> = Vec::new();
        if !is_unit(coef) {
            num.push((literal(coef.to_f64().abs()), Prec::Atom));
        }
        self.collect_node(i, &mut num, &mut den);
        let n = match num.len() {
            0 => (literal(1.0), Prec::Atom),
            1 => num.pop().unwrap_or((literal(1.0), Prec::Atom)),
            _ => (join_mul(num), Prec::Product),
        };
        if den.is_empty() {
            return n;
        }
        let d = if den.len() == 1 {
            den.pop().map(|t| t.0).unwrap_or_default()
        } else {
            let j = join_mul(den);
            quote!((#j))
        };
        let nt = n.0;
        (quote!(#nt / #d), Prec::Product)
    }

    fn collect_operand(&self, o: u32, num: &mut Vec<Tok>, den: &mut Vec<Tok>) {
        match &self.names[o as usize] {
            Some(n) => num.push((quote!(#n), Prec::Atom)),
            None => self.collect_node(o, num, den),
        }
    }

    fn collect_node(&self, i: u32, num: &mut Vec<Tok>, den: &mut Vec<Tok>) {
        match &self.ir[i as usize] {
            Ir::Mul(ops) => {
                for &o in ops {
                    self.collect_operand(o, num, den);
                }
            }
            Ir::Recip(b) => self.push_power(*b, 1, den),
            Ir::Pow(b, k) => {
                if self.names[*b as usize].is_none() {
                    if let Ir::Recip(x) = &self.ir[*b as usize] {
                        self.push_power(*x, *k, den);
                        return;
                    }
                }
                self.push_power(*b, *k, num);
            }
            _ => num.push(self.factor(i)),
        }
    }

    /// `b^k` into a factor list: `b` repeated for k ≤ 3, else `b.powi(k)`.
    fn push_power(&self, b: u32, k: u32, list: &mut Vec<Tok>) {
        if k <= 3 {
            let f = self.factor(b);
            for _ in 0..k {
                list.push(f.clone());
            }
        } else {
            let recv = self.atom(b);
            // An exponent beyond i32 makes the generated `powi` fail to compile rather than
            // silently compute something else.
            let k = Literal::u32_unsuffixed(k);
            list.push((quote!(#recv.powi(#k)), Prec::Atom));
        }
    }

    /// `|c| · operand o` as a term.
    fn term(&self, c: Rational, o: u32) -> Tok {
        if is_unit(c) {
            return self.operand(o);
        }
        let inline_product = self.names[o as usize].is_none()
            && matches!(self.ir[o as usize], Ir::Mul(_) | Ir::Recip(_) | Ir::Pow(..));
        if inline_product {
            self.product(c, o)
        } else {
            let l = literal(c.to_f64().abs());
            let f = self.factor(o).0;
            (quote!(#l * #f), Prec::Product)
        }
    }

    fn sum(&self, k: Rational, ts: &[(Rational, u32)]) -> Tok {
        // Positive terms first, so that negative ones become subtractions.
        let mut pieces: Vec<(bool, Tok)> = Vec::with_capacity(ts.len() + 1);
        for &(c, o) in ts.iter().filter(|t| !t.0.is_negative()) {
            pieces.push((false, self.term(c, o)));
        }
        let kv = k.to_f64();
        if !k.is_zero() && !k.is_negative() {
            pieces.push((false, (literal(kv), Prec::Atom)));
        }
        for &(c, o) in ts.iter().filter(|t| t.0.is_negative()) {
            pieces.push((true, self.term(c, o)));
        }
        if k.is_negative() {
            pieces.push((true, (literal(-kv), Prec::Atom)));
        }
        let mut it = pieces.into_iter();
        let Some((neg, first)) = it.next() else {
            return (literal(0.0), Prec::Atom);
        };
        let mut acc: Tok = if neg {
            let t = first.0;
            match first.1 {
                Prec::Atom | Prec::Unary => (quote!(-#t), Prec::Unary),
                // `-a * b` is `(-a) * b`: the same value.
                Prec::Product => (quote!(-#t), Prec::Product),
                Prec::Sum => (quote!(-(#t)), Prec::Unary),
            }
        } else {
            first
        };
        for (neg, t) in it {
            let a = acc.0;
            let t = paren_below(t, Prec::Product);
            acc = if neg {
                (quote!(#a - #t), Prec::Sum)
            } else {
                (quote!(#a + #t), Prec::Sum)
            };
        }
        acc
    }
}

fn join_mul(items: Vec<Tok>) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, (t, _)) in items.into_iter().enumerate() {
        if i > 0 {
            out.extend(quote!(*));
        }
        out.extend(t);
    }
    out
}

/// Operation counts of a program (for benchmarks and reports).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    pub adds: usize,
    pub muls: usize,
    pub divs: usize,
    pub funcs: usize,
    pub temps: usize,
}

/// Operation counts of the code [`emit`] produces for `program` (all outputs; counted
/// on the emitted tokens: `+`/`-` as adds, `*` as muls, `/` as divisions, method calls as
/// functions).
pub fn op_count(pool: &Pool, program: &Program) -> OpCount {
    let name = |_: &str| quote::quote!(s);
    let (lets, outs) = emit(pool, program, &name);
    let mut c = OpCount {
        temps: program
            .temp_mask(&(0..program.output_nodes.len()).collect::<Vec<_>>())
            .iter()
            .filter(|&&t| t)
            .count(),
        ..OpCount::default()
    };
    fn walk(ts: proc_macro2::TokenStream, c: &mut OpCount) {
        for t in ts {
            match t {
                proc_macro2::TokenTree::Punct(p) => match p.as_char() {
                    '+' | '-' => c.adds += 1,
                    '*' => c.muls += 1,
                    '/' => c.divs += 1,
                    '.' => c.funcs += 1,
                    _ => {}
                },
                proc_macro2::TokenTree::Group(g) => walk(g.stream(), c),
                _ => {}
            }
        }
    }
    walk(lets, &mut c);
    for o in outs {
        walk(o, &mut c);
    }
    c
}
