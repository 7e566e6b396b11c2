//! The bounds on the work one declaration can cause. Every bound is a named constant here, and
//! exceeding one is a compile error at the user's tokens that names the bound and its value,
//! never a hang, a crash of the compiler or a silently wrong result:
//!
//! | bound | value | what it limits |
//! |---|---|---|
//! | [`MAX_ATTRIBUTE_TOKENS`] | 20 000 | tokens in the whole attribute |
//! | [`MAX_NESTING_DEPTH`] | 64 | nested `(..)`, `[..]` and runs of prefix operators (`- - x`) |
//! | [`MAX_EXPRESSION_DEPTH`] | 512 | depth of one expression's syntax tree (a sum of n terms has depth n) |
//! | [`MAX_EXPONENT`] | 1024 | `|n|` in `x.powi(n)`, also the product of nested exponents |
//! | [`MAX_LITERAL_EXPONENT`] | 1000 | `|e|` in a literal `1.5e-300` |
//! | [`MAX_DERIVATION_NODES`] | 2 000 000 | distinct expressions the derivation may build |
//! | [`MAX_PROOF_TERMS`] | 100 000 | terms of an expanded time derivative in an invariant proof |
//! | [`MAX_BUILTIN_N`] | 20 | `N` in `algebra = so(N)` and `se(N)` |
//!
//! The syntax bounds are checked on the tokens before anything parses them, so no recursive
//! walk (syn's parser, the checks, the derivation) ever meets a deeper input: the macro runs on
//! the compiler's stack. Plain Rust accepts deeper expressions; a declaration that needs one can
//! be split (group a long sum into parenthesized partial sums, name a constant as a field).

use proc_macro2::{Span, TokenStream, TokenTree};

/// Most tokens in the attribute (a 4000-term sum has 8000).
pub const MAX_ATTRIBUTE_TOKENS: usize = 20_000;
/// Deepest nesting of delimited groups and of runs of prefix operators in the attribute.
pub const MAX_NESTING_DEPTH: usize = 64;
/// Deepest syntax tree of one expression (each binary operator, call and parenthesis is one
/// level; a left-to-right sum of n terms has depth about n).
pub const MAX_EXPRESSION_DEPTH: usize = 512;
/// Largest `|n|` in `x.powi(n)`, and of the product of the exponents of nested powers.
pub const MAX_EXPONENT: i64 = 1024;
/// Largest `|e|` in the exponent of a numeric literal.
pub const MAX_LITERAL_EXPONENT: i64 = 1000;
/// Most distinct expressions the derivation of one declaration may build (the size of the
/// expressions after differentiation and expansion).
pub const MAX_DERIVATION_NODES: usize = 2_000_000;
/// Most terms in the expanded time derivative of one declared invariant.
pub const MAX_PROOF_TERMS: usize = 100_000;

/// Largest `N` in `algebra = so(N)` and `algebra = se(N)`. The structure constants are held
/// dense, `dim³` exact rationals of 32 bytes: 220 MB for `so(20)` (dim 190), 300 MB for
/// `se(20)` (dim 210); a free body on so(20) peaks at 440 MB while it is derived. Past that
/// the memory, not the arithmetic, is what grows out of hand.
pub const MAX_BUILTIN_N: usize = 20;

/// Check the attribute's tokens against [`MAX_ATTRIBUTE_TOKENS`] and [`MAX_NESTING_DEPTH`],
/// iteratively (an explicit stack), so that the check itself cannot overflow the stack.
pub fn check_tokens(tokens: &TokenStream) -> syn::Result<()> {
    let mut count = 0usize;
    let mut stack: Vec<proc_macro2::token_stream::IntoIter> = vec![tokens.clone().into_iter()];
    // The current run of prefix operators: its length and first span.
    let mut run: (usize, Option<Span>) = (0, None);
    while let Some(iter) = stack.last_mut() {
        let Some(tree) = iter.next() else {
            stack.pop();
            continue;
        };
        count += 1;
        if count > MAX_ATTRIBUTE_TOKENS {
            return Err(syn::Error::new(
                tree.span(),
                format!(
                    "the attribute has more than MAX_ATTRIBUTE_TOKENS = {MAX_ATTRIBUTE_TOKENS} tokens, \
                     the bound on the size of a declaration; this is where it passes the bound"
                ),
            ));
        }
        match tree {
            TokenTree::Group(g) => {
                run = (0, None);
                if stack.len() >= MAX_NESTING_DEPTH {
                    return Err(syn::Error::new(
                        g.span(),
                        format!(
                            "this group nests deeper than MAX_NESTING_DEPTH = {MAX_NESTING_DEPTH} levels, \
                             the bound on nested parentheses and brackets in a declaration"
                        ),
                    ));
                }
                stack.push(g.stream().into_iter());
            }
            TokenTree::Punct(p) if matches!(p.as_char(), '-' | '!' | '*' | '&') => {
                run.0 += 1;
                let first = *run.1.get_or_insert(p.span());
                if run.0 > MAX_NESTING_DEPTH {
                    return Err(syn::Error::new(
                        first,
                        format!(
                            "more than MAX_NESTING_DEPTH = {MAX_NESTING_DEPTH} operators in a row, \
                             the bound on nested prefix operators in a declaration"
                        ),
                    ));
                }
            }
            _ => run = (0, None),
        }
    }
    Ok(())
}

/// Check that `e`'s syntax tree is at most [`MAX_EXPRESSION_DEPTH`] deep, iteratively; the
/// error points at the first subexpression past the bound.
pub fn check_expression_depth(e: &syn::Expr) -> syn::Result<()> {
    let mut stack: Vec<(&syn::Expr, usize)> = vec![(e, 1)];
    while let Some((e, depth)) = stack.pop() {
        if depth > MAX_EXPRESSION_DEPTH {
            let span = first_token_span(e);
            return Err(syn::Error::new(
                span,
                format!(
                    "this expression nests deeper than MAX_EXPRESSION_DEPTH = {MAX_EXPRESSION_DEPTH} \
                     levels (a sum of n terms is n levels deep); group it into parenthesized partial \
                     sums, e.g. `(a + b + ..) + (c + d + ..)`"
                ),
            ));
        }
        let children: Vec<&syn::Expr> = match e {
            syn::Expr::Binary(b) => vec![&b.left, &b.right],
            syn::Expr::Unary(u) => vec![&u.expr],
            syn::Expr::Paren(p) => vec![&p.expr],
            syn::Expr::Group(g) => vec![&g.expr],
            syn::Expr::Cast(c) => vec![&c.expr],
            syn::Expr::Field(f) => vec![&f.base],
            syn::Expr::Index(i) => vec![&i.expr, &i.index],
            syn::Expr::MethodCall(m) => std::iter::once(&*m.receiver).chain(&m.args).collect(),
            syn::Expr::Call(c) => std::iter::once(&*c.func).chain(&c.args).collect(),
            _ => Vec::new(),
        };
        stack.extend(children.into_iter().map(|c| (c, depth + 1)));
    }
    Ok(())
}

/// The span of an expression's first token, found without walking the whole tree (which
/// `Spanned::span` does, recursively).
pub fn first_token_span(e: &syn::Expr) -> Span {
    let mut e = e;
    loop {
        e = match e {
            syn::Expr::Binary(b) => &b.left,
            syn::Expr::MethodCall(m) => &m.receiver,
            syn::Expr::Cast(c) => &c.expr,
            syn::Expr::Field(f) => &f.base,
            syn::Expr::Index(i) => &i.expr,
            syn::Expr::Call(c) => &c.func,
            syn::Expr::Unary(u) => return syn::spanned::Spanned::span(&u.op),
            syn::Expr::Paren(p) => return p.paren_token.span.open(),
            syn::Expr::Lit(l) => return l.lit.span(),
            syn::Expr::Path(p) => {
                return p
                    .path
                    .segments
                    .first()
                    .map_or_else(Span::call_site, |s| s.ident.span())
            }
            other => return syn::spanned::Spanned::span(other),
        };
    }
}
