//! The Rust back end of the lowering ([`super::lowering`]): a straight-line [`Program`] as
//! `f64` arithmetic tokens, about as lean as hand-written code. The lowering decides the
//! operations and their order; this module only writes each one, parenthesized exactly where
//! Rust's precedence needs it:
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

use std::convert::Infallible;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use super::cse::build;
use super::cse::ir::Program;
use super::lowering::{lower, Backend};
use super::node::{Expr, Func};
use super::pool::Pool;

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
    let mut rust = Rust {
        symbol,
        program: program.id,
        lets: TokenStream::new(),
        temps: 0,
    };
    let outs = match lower(pool, program, which, &mut rust) {
        Ok(outs) => outs,
        Err(never) => match never {},
    };
    (rust.lets, outs.into_iter().map(|t| t.0).collect())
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

/// An emitted expression and how strongly it binds.
type Tok = (TokenStream, Prec);

/// The Rust back end of the lowering: each operation as an operator expression, each
/// temporary a `let`. Rust evaluates `a * b * c` as `(a * b) * c` and `a - b + c` left to
/// right, which is the [`Backend`]'s contract.
struct Rust<'a> {
    symbol: &'a dyn Fn(&str) -> TokenStream,
    /// The program's id, in its temporaries' names.
    program: u32,
    lets: TokenStream,
    temps: usize,
}

fn paren_below(t: Tok, p: Prec) -> TokenStream {
    if t.1 < p {
        let inner = t.0;
        quote!((#inner))
    } else {
        t.0
    }
}

/// As an operand of `*` or `/`.
fn factor(t: Tok) -> Tok {
    let p = t.1.max(Prec::Unary);
    (paren_below(t, Prec::Unary), p)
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

impl Backend for Rust<'_> {
    type Value = Tok;
    type Error = Infallible;

    fn constant(&mut self, v: f64) -> Tok {
        if v < 0.0 {
            let l = literal(-v);
            (quote!(-#l), Prec::Unary)
        } else {
            (literal(v), Prec::Atom)
        }
    }

    fn symbol(&mut self, _: Expr, name: &str) -> Result<Tok, Infallible> {
        Ok(((self.symbol)(name), Prec::Atom))
    }

    fn product(&mut self, num: Vec<Tok>, den: Vec<Tok>) -> Tok {
        let mut num: Vec<Tok> = num.into_iter().map(factor).collect();
        let mut den: Vec<Tok> = den.into_iter().map(factor).collect();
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

    fn sum(&mut self, pieces: Vec<(bool, Tok)>) -> Tok {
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

    fn powi(&mut self, base: Tok, k: u32) -> Result<Tok, Infallible> {
        let recv = paren_below(base, Prec::Atom);
        // An exponent beyond i32 makes the generated `powi` fail to compile rather than
        // silently compute something else.
        let k = Literal::u32_unsuffixed(k);
        Ok((quote!(#recv.powi(#k)), Prec::Atom))
    }

    fn call(&mut self, f: Func, a: Tok) -> Tok {
        let recv = paren_below(a, Prec::Atom);
        let m = Ident::new(f.name(), Span::call_site());
        (quote!(#recv.#m()), Prec::Atom)
    }

    fn external(
        &mut self,
        function: usize,
        orders: &[u8],
        args: Vec<Tok>,
    ) -> Result<Tok, Infallible> {
        let args = args.into_iter().map(|a| a.0);
        Ok((
            quote!(::ep_core::ExternalFunctions::external(
                self, #function, &[#(#orders),*], &[#(#args),*]
            )),
            Prec::Atom,
        ))
    }

    fn temporary(&mut self, value: Tok) -> Tok {
        let name = Ident::new(
            &format!("__t{}_{}", self.program, self.temps),
            Span::mixed_site(),
        );
        let value = value.0;
        self.lets.extend(quote!(let #name: f64 = #value;));
        self.temps += 1;
        (quote!(#name), Prec::Atom)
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
