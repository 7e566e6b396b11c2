//! Parsing the attribute language (docs/ARCHITECTURE.md, "The attribute language") into the
//! attribute as written ([`crate::syntax::RawAttr`]), keeping every token's span;
//! [`crate::check`] turns that into the checked IR ([`crate::checked`]).
//!
//! The attribute is split at its top-level commas into entries `key = value` or `key(..)`, and
//! each entry is parsed on its own, so a malformed entry gives one error and the others are
//! still read (their errors are reported too; nothing downstream runs until all parse).
//! Keys may come in any order; trailing commas are allowed everywhere.

use proc_macro2::{Span, TokenStream, TokenTree};
use quote::ToTokens;
use syn::parse::{ParseStream, Parser};
use syn::spanned::Spanned;
use syn::{bracketed, parenthesized, Ident, Token};

use crate::ctxt::{closest, did_you_mean, list, Ctxt};
use crate::rational::Rational;
use crate::syntax::{
    NameList, RawAdvected, RawAlgebra, RawAttr, RawBracket, RawExternal, RawForce, RawGauge,
    RawGroupRep, RawInvariant, RawMatrix, RawRep, RawRow, KEYS, REQUIRED,
};

/// Parse the attribute's tokens, reporting every malformed entry into `cx`.
pub fn parse_attr(cx: &Ctxt, tokens: TokenStream) -> RawAttr {
    let mut raw = RawAttr::default();
    let mut seen: Vec<(String, Span)> = Vec::new();
    let mut suggested: Vec<&str> = Vec::new();
    for entry in split_top_level(cx, tokens) {
        let mut iter = entry.clone().into_iter();
        let key = match iter.next() {
            Some(TokenTree::Ident(key)) => key,
            Some(other) => {
                cx.error_spanned_by(other, format!("expected a key: one of {}", list(KEYS)));
                continue;
            }
            None => continue,
        };
        let rest: TokenStream = iter.collect();
        let name = key.to_string();
        if !KEYS.contains(&name.as_str()) {
            cx.error_at(
                key.span(),
                format!(
                    "unknown key `{name}`; the keys are {}{}",
                    list(KEYS),
                    did_you_mean(&name, KEYS.iter().copied())
                ),
            );
            // A misspelt required key is one mistake: it is not also reported as missing.
            if let Some(meant) = closest(&name, KEYS.iter().copied()) {
                suggested.push(meant);
            }
            continue;
        }
        if name != "advected" && seen.iter().any(|(k, _)| *k == name) {
            let hint = match name.as_str() {
                "conserved" => "; list all invariants in one `conserved(..)`",
                "define" => "; list all definitions in one `define(..)`",
                "gauge" => "; list all gauge conditions in one `gauge(..)`",
                _ => "",
            };
            cx.error_at(
                key.span(),
                format!("duplicate key `{name}`: it was given before{hint}"),
            );
            continue;
        }
        seen.push((name.clone(), key.span()));
        let result =
            match name.as_str() {
                "algebra" => parse_with(rest, |input| parse_algebra(&key, input))
                    .map(|a| raw.algebra = Some(a)),
                "velocity" => parse_with(rest, |input| {
                    eq_then(&key, input)?;
                    parse_name_list(input, "the velocity components")
                })
                .map(|l| raw.velocity = Some(l)),
                "momentum" => parse_with(rest, |input| {
                    eq_then(&key, input)?;
                    parse_name_list(input, "the momentum components")
                })
                .map(|l| raw.momentum = Some(l)),
                "advected" => parse_with(rest, |input| parse_advected(&key, input))
                    .map(|a| raw.advected.push(a)),
                "group" => parse_with(rest, |input| parse_group(&key, input)).map(|(l, rep)| {
                    raw.group = Some(l);
                    raw.group_rep = rep;
                }),
                "external" => parse_with(rest, |input| {
                    let content = paren_body(&key, input, "external(NAME(ARG, ..), ..)")?;
                    parse_externals(&content)
                })
                .map(|e| raw.external = e),
                "lagrangian" => parse_with(rest, |input| {
                    eq_then(&key, input)?;
                    let e = input.parse::<syn::Expr>()?;
                    crate::limits::check_expression_depth(&e)?;
                    Ok(e)
                })
                .map(|e| raw.lagrangian = Some(e)),
                "force" => parse_with(rest, |input| {
                    eq_then(&key, input)?;
                    parse_force(input)
                })
                .map(|f| raw.force = Some(f)),
                "input" => parse_with(rest, |input| {
                    eq_then(&key, input)?;
                    parse_name_list(input, "the control inputs")
                })
                .map(|l| raw.input = Some(l)),
                "conserved" => parse_with(rest, |input| {
                    let content = paren_body(&key, input, "conserved(NAME = EXPR, ..)")?;
                    parse_invariants(&content)
                })
                .map(|c| raw.conserved = c),
                "define" => parse_with(rest, |input| {
                    let content = paren_body(&key, input, "define(NAME = EXPR, ..)")?;
                    parse_invariants(&content)
                })
                .map(|d| raw.defines = d),
                "gauge" => parse_with(rest, |input| {
                    let content = paren_body(&key, input, "gauge(COMPONENT = VALUE, ..)")?;
                    parse_gauge(&content)
                })
                .map(|g| raw.gauge = g),
                "self_tests" => parse_with(rest, |input| {
                    eq_then(&key, input)?;
                    if input.peek(syn::LitBool) {
                        input.parse::<syn::LitBool>()
                    } else {
                        Err(input.error("expected `true` or `false`"))
                    }
                })
                .map(|b| raw.self_tests = Some(b)),
                _ => Ok(()),
            };
        if let Err(e) = result {
            cx.syn_error(e);
        }
    }
    crate::defines::expand(cx, &mut raw);
    let missing: Vec<&str> = REQUIRED
        .iter()
        .copied()
        .filter(|k| !seen.iter().any(|(s, _)| s == k) && !suggested.contains(k))
        .collect();
    if !missing.is_empty() {
        let what = if missing.len() == 1 { "key" } else { "keys" };
        cx.error_at(
            Span::call_site(),
            format!(
                "#[euler_poincare] is missing the required {what} {}; a declaration needs \
                 `algebra = ..`, `velocity = [..]`, `momentum = [..]` and `lagrangian = ..`",
                list(&missing)
            ),
        );
    }
    raw
}

/// Split at top-level commas. Empty entries from trailing commas are dropped; `,,` is an error.
fn split_top_level(cx: &Ctxt, tokens: TokenStream) -> Vec<TokenStream> {
    let mut entries = Vec::new();
    let mut current: Vec<TokenTree> = Vec::new();
    for tt in tokens {
        match &tt {
            TokenTree::Punct(p) if p.as_char() == ',' => {
                if current.is_empty() {
                    cx.error_at(
                        p.span(),
                        "unexpected `,`: expected an entry such as `velocity = [..]`",
                    );
                }
                entries.push(current.drain(..).collect());
            }
            _ => current.push(tt),
        }
    }
    if !current.is_empty() {
        entries.push(current.into_iter().collect());
    }
    entries
}

/// Run `f` on `tokens`, requiring it to consume them all.
fn parse_with<T>(
    tokens: TokenStream,
    f: impl FnOnce(ParseStream) -> syn::Result<T>,
) -> syn::Result<T> {
    let parser = |input: ParseStream| {
        let v = f(input)?;
        if !input.is_empty() {
            return Err(input.error("unexpected tokens: entries are separated by commas"));
        }
        Ok(v)
    };
    parser.parse2(tokens)
}

/// Expect `=` after `key` (with a message pointing at `key` if nothing follows).
fn eq_then(key: &Ident, input: ParseStream) -> syn::Result<()> {
    if input.is_empty() {
        return Err(syn::Error::new(
            key.span(),
            format!("expected `{key} = ..`"),
        ));
    }
    if !input.peek(Token![=]) {
        return Err(input.error(format!("expected `=` after `{key}`")));
    }
    input.parse::<Token![=]>()?;
    if input.is_empty() {
        return Err(syn::Error::new(
            key.span(),
            format!("expected a value after `{key} =`"),
        ));
    }
    Ok(())
}

/// The body of `key(..)`.
fn paren_body<'a>(
    key: &Ident,
    input: ParseStream<'a>,
    form: &str,
) -> syn::Result<syn::parse::ParseBuffer<'a>> {
    if !input.peek(syn::token::Paren) {
        return Err(syn::Error::new(
            if input.is_empty() {
                key.span()
            } else {
                input.span()
            },
            format!("expected `{form}`"),
        ));
    }
    let content;
    parenthesized!(content in input);
    Ok(content)
}

/// `[a, b, c]`.
fn parse_name_list(input: ParseStream, what: &str) -> syn::Result<NameList> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(format!("expected a list `[a, b, ..]` of {what}")));
    }
    let content;
    let bracket = bracketed!(content in input);
    let mut names = Vec::new();
    while !content.is_empty() {
        if !content.peek(Ident) {
            return Err(content.error(format!("expected a name in the list of {what}")));
        }
        names.push(content.parse::<Ident>()?);
        if content.is_empty() {
            break;
        }
        if !content.peek(Token![,]) {
            return Err(content.error("expected `,` between names"));
        }
        content.parse::<Token![,]>()?;
    }
    Ok(NameList {
        span: bracket.span.join(),
        names,
    })
}

/// `[EXPR, ..]` after `force =`.
fn parse_force(input: ParseStream) -> syn::Result<RawForce> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(
            "expected a list `[EXPR, ..]` of force components, one per momentum component",
        ));
    }
    let content;
    let bracket = bracketed!(content in input);
    let list = content.parse_terminated(<syn::Expr as syn::parse::Parse>::parse, Token![,])?;
    let components: Vec<syn::Expr> = list.into_iter().collect();
    for e in &components {
        crate::limits::check_expression_depth(e)?;
    }
    Ok(RawForce {
        span: bracket.span.join(),
        components,
    })
}

/// `= NAME` or `(basis = [..], brackets = [..])` after `algebra`.
fn parse_algebra(key: &Ident, input: ParseStream) -> syn::Result<RawAlgebra> {
    if input.peek(syn::token::Paren) {
        let group: TokenStream = input.fork().parse::<TokenTree>()?.into_token_stream();
        let content;
        parenthesized!(content in input);
        let mut basis: Option<NameList> = None;
        let mut brackets: Option<Vec<RawBracket>> = None;
        while !content.is_empty() {
            let inner: Ident = content.parse().map_err(|_| {
                content.error("expected `basis = [..]` or `brackets = [..]` inside `algebra(..)`")
            })?;
            match inner.to_string().as_str() {
                "basis" if basis.is_none() => {
                    eq_then(&inner, &content)?;
                    basis = Some(parse_name_list(&content, "basis elements")?);
                }
                "brackets" if brackets.is_none() => {
                    eq_then(&inner, &content)?;
                    brackets = Some(parse_brackets(&content)?);
                }
                "basis" | "brackets" => {
                    return Err(syn::Error::new(inner.span(), format!("duplicate key `{inner}` in `algebra(..)`")))
                }
                other => {
                    return Err(syn::Error::new(
                        inner.span(),
                        format!(
                            "unknown key `{other}` in `algebra(..)`; expected `basis = [..]` and `brackets = [..]`{}",
                            did_you_mean(other, ["basis", "brackets"])
                        ),
                    ))
                }
            }
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        let Some(basis) = basis else {
            return Err(syn::Error::new(
                key.span(),
                "a declared algebra needs `basis = [..]`: `algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e3, ..])`",
            ));
        };
        let mut tokens = key.to_token_stream();
        tokens.extend(group);
        return Ok(RawAlgebra::Declared {
            tokens,
            basis,
            brackets: brackets.unwrap_or_default(),
        });
    }
    eq_then(key, input)?;
    if !input.peek(Ident) {
        return Err(input.error(format!(
            "expected a built-in algebra ({}) or `algebra(basis = [..], brackets = [..])`",
            list(&crate::builtins::names())
        )));
    }
    let name: Ident = input.parse()?;
    if !input.peek(syn::token::Paren) {
        return Ok(RawAlgebra::Builtin(name));
    }
    let content;
    parenthesized!(content in input);
    let size: syn::LitInt = content.parse().map_err(|_| {
        content.error(format!(
            "expected the size N of `{name}(N)`, an integer literal such as `{name}(4)`"
        ))
    })?;
    if !content.is_empty() {
        return Err(content.error(format!("`{name}(N)` takes one integer, e.g. `{name}(4)`")));
    }
    Ok(RawAlgebra::Family { name, size })
}

/// `[[a, b] = rhs, ..]`.
fn parse_brackets(input: ParseStream) -> syn::Result<Vec<RawBracket>> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error("expected a list of brackets `[[e1, e2] = e3, ..]`"));
    }
    let content;
    bracketed!(content in input);
    let mut out = Vec::new();
    while !content.is_empty() {
        if !content.peek(syn::token::Bracket) {
            return Err(content.error("expected a bracket `[a, b] = ..`"));
        }
        let start = content.fork();
        let pair;
        bracketed!(pair in content);
        let left: Ident = pair.parse()?;
        pair.parse::<Token![,]>()?;
        let right: Ident = pair.parse()?;
        if pair.peek(Token![,]) {
            pair.parse::<Token![,]>()?;
        }
        if !pair.is_empty() {
            return Err(pair.error("a bracket `[a, b]` has exactly two basis elements"));
        }
        if !content.peek(Token![=]) {
            return Err(
                content.error("expected `= ..` giving the bracket's value, e.g. `[e1, e2] = e3`")
            );
        }
        content.parse::<Token![=]>()?;
        let rhs: syn::Expr = content.parse()?;
        let mut tokens = TokenStream::new();
        let consumed = start.cursor().token_stream();
        // Keep the tokens of this entry only (up to, not including, the next comma).
        for tt in consumed {
            if matches!(&tt, TokenTree::Punct(p) if p.as_char() == ',') {
                break;
            }
            tokens.extend([tt]);
        }
        out.push(RawBracket {
            tokens,
            left,
            right,
            rhs,
        });
        if content.is_empty() {
            break;
        }
        if !content.peek(Token![,]) {
            return Err(content.error("expected `,` between brackets"));
        }
        content.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// `(NAME = [..], rep = vector)` or `(NAME = [..], rep(e1 = [[..]], ..))` after `advected`.
fn parse_advected(key: &Ident, input: ParseStream) -> syn::Result<RawAdvected> {
    let form = "advected(NAME = [components], rep = vector | adjoint | rep(e1 = [[..]], ..))";
    let content = paren_body(key, input, form)?;
    let mut quantity: Option<(Ident, NameList)> = None;
    let mut rep: Option<RawRep> = None;
    while !content.is_empty() {
        let name: Ident = content
            .parse()
            .map_err(|_| content.error(format!("expected `{form}`")))?;
        let is_rep = name == "rep"
            && (content.peek(syn::token::Paren)
                || (content.peek(Token![=]) && content.peek2(Ident)));
        if is_rep {
            if rep.is_some() {
                return Err(syn::Error::new(
                    name.span(),
                    "duplicate `rep` in `advected(..)`",
                ));
            }
            rep = Some(if content.peek(syn::token::Paren) {
                let mut tokens = name.to_token_stream();
                tokens.extend([content.fork().parse::<TokenTree>()?]);
                let body;
                parenthesized!(body in content);
                RawRep::Explicit {
                    tokens,
                    matrices: parse_rep_matrices(&body)?,
                }
            } else {
                content.parse::<Token![=]>()?;
                RawRep::Named(content.parse()?)
            });
        } else {
            if let Some((first, _)) = &quantity {
                return Err(syn::Error::new(
                    name.span(),
                    format!(
                        "one `advected(..)` declares one quantity, and it already declares `{first}`; \
                         declare `{name}` in its own `advected({name} = [..], rep = ..)`"
                    ),
                ));
            }
            eq_then(&name, &content)?;
            let comps = parse_name_list(&content, &format!("the components of `{name}`"))?;
            quantity = Some((name, comps));
        }
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    let Some((name, components)) = quantity else {
        return Err(syn::Error::new(
            key.span(),
            format!("expected `{form}`: the quantity's name and components are missing"),
        ));
    };
    let Some(rep) = rep else {
        return Err(syn::Error::new(
            name.span(),
            format!(
                "`{name}` needs a representation: add `rep = vector`, `rep = adjoint` or explicit matrices `rep(e1 = [[..], ..], ..)`"
            ),
        ));
    };
    Ok(RawAdvected {
        key: key.clone(),
        name,
        components,
        rep,
    })
}

/// `e1 = [[..], ..], e2 = ..` inside `rep(..)`.
fn parse_rep_matrices(input: ParseStream) -> syn::Result<Vec<RawMatrix>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let element: Ident = input
            .parse()
            .map_err(|_| input.error("expected `BASIS_ELEMENT = [[..], ..]` inside `rep(..)`"))?;
        eq_then(&element, input)?;
        if !input.peek(syn::token::Bracket) {
            return Err(input.error(format!(
                "expected the matrix of rho({element}) as rows `[[a, b], [c, d]]`"
            )));
        }
        let content;
        let outer = bracketed!(content in input);
        let mut rows = Vec::new();
        while !content.is_empty() {
            if !content.peek(syn::token::Bracket) {
                return Err(
                    content.error("expected a row `[a, b, ..]`: a matrix is a list of rows")
                );
            }
            let row;
            let b = bracketed!(row in content);
            let mut entries = Vec::new();
            while !row.is_empty() {
                let e: syn::Expr = row.parse()?;
                entries.push(const_value(&e)?);
                if row.is_empty() {
                    break;
                }
                row.parse::<Token![,]>()?;
            }
            rows.push(RawRow {
                span: b.span.join(),
                entries,
            });
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        out.push(RawMatrix {
            element,
            span: outer.span.join(),
            rows,
        });
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// `= [..]` (a built-in algebra's defining representation) or `(names = [..], rep(e1 = [[..]],
/// ..))` (a declared algebra, with the matrices of a faithful representation in the syntax of
/// an advected quantity's `rep(..)`) after `group`.
fn parse_group(key: &Ident, input: ParseStream) -> syn::Result<(NameList, Option<RawGroupRep>)> {
    let form = "group(names = [g11, g12, ..], rep(e1 = [[..], ..], ..))";
    if !input.peek(syn::token::Paren) {
        eq_then(key, input)?;
        return Ok((parse_name_list(input, "the group element's entries")?, None));
    }
    let content = paren_body(key, input, form)?;
    let mut names = None;
    let mut rep = None;
    while !content.is_empty() {
        let inner: Ident = content
            .parse()
            .map_err(|_| content.error(format!("expected `{form}`")))?;
        match inner.to_string().as_str() {
            "names" if names.is_none() => {
                eq_then(&inner, &content)?;
                names = Some(parse_name_list(&content, "the group element's entries")?);
            }
            "rep" if rep.is_none() && content.peek(syn::token::Paren) => {
                let mut tokens = inner.to_token_stream();
                tokens.extend([content.fork().parse::<TokenTree>()?]);
                let body;
                parenthesized!(body in content);
                rep = Some(RawGroupRep {
                    tokens,
                    matrices: parse_rep_matrices(&body)?,
                });
            }
            "names" | "rep" => {
                return Err(syn::Error::new(
                    inner.span(),
                    format!("duplicate or malformed `{inner}` in `group(..)`; expected `{form}`"),
                ))
            }
            other => {
                return Err(syn::Error::new(
                    inner.span(),
                    format!(
                        "unknown key `{other}` in `group(..)`; expected `{form}`{}",
                        did_you_mean(other, ["names", "rep"])
                    ),
                ))
            }
        }
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    match (names, rep) {
        (Some(names), Some(rep)) => Ok((names, Some(rep))),
        _ => Err(syn::Error::new(
            key.span(),
            format!("`group(..)` needs both the entry names and the representation: `{form}`"),
        )),
    }
}

/// `NAME(ARG, ..), ..` inside `external(..)`.
fn parse_externals(input: ParseStream) -> syn::Result<Vec<RawExternal>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let start = input.span();
        let name: Ident = input
            .parse()
            .map_err(|_| input.error("expected `NAME(ARG, ..)` inside `external(..)`"))?;
        if !input.peek(syn::token::Paren) {
            return Err(input.error(format!(
                "expected the argument names of `{name}`: `{name}(x, y, ..)`"
            )));
        }
        let body;
        let paren = parenthesized!(body in input);
        let args = body.parse_terminated(<Ident as syn::parse::Parse>::parse, Token![,])?;
        let args: Vec<Ident> = args.into_iter().collect();
        if args.is_empty() {
            return Err(syn::Error::new(
                paren.span.join(),
                format!("`{name}` needs at least one argument: `{name}(x, ..)`"),
            ));
        }
        out.push(RawExternal {
            name,
            args,
            span: start.join(paren.span.join()).unwrap_or(start),
        });
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// `NAME = EXPR, ..`.
fn parse_invariants(input: ParseStream) -> syn::Result<Vec<RawInvariant>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let name: Ident = input
            .parse()
            .map_err(|_| input.error("expected `NAME = EXPR` inside `conserved(..)`"))?;
        eq_then(&name, input)?;
        let expr: syn::Expr = input.parse()?;
        crate::limits::check_expression_depth(&expr)?;
        out.push(RawInvariant { name, expr });
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// `COMPONENT = VALUE, ..`.
fn parse_gauge(input: ParseStream) -> syn::Result<Vec<RawGauge>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let component: Ident = input
            .parse()
            .map_err(|_| input.error("expected `VELOCITY_COMPONENT = VALUE` inside `gauge(..)`"))?;
        eq_then(&component, input)?;
        let e: syn::Expr = input.parse()?;
        let value = const_value(&e)?;
        out.push(RawGauge { component, value });
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// A numeric literal read exactly (`0.5` is 1/2); suffixes other than `f64` are rejected.
pub fn literal_value(lit: &syn::Lit) -> syn::Result<Rational> {
    let (digits, suffix) =
        match lit {
            syn::Lit::Int(i) => (i.base10_digits(), i.suffix()),
            syn::Lit::Float(f) => (f.base10_digits(), f.suffix()),
            other => return Err(syn::Error::new(
                other.span(),
                "expected a number: expressions are over f64 and read literals as exact rationals",
            )),
        };
    if !suffix.is_empty() && suffix != "f64" {
        return Err(syn::Error::new(
            lit.span(),
            format!("the suffix `{suffix}` is not allowed: every quantity is an f64; write the number without a suffix"),
        ));
    }
    let exponent = digits
        .find(['e', 'E'])
        .and_then(|i| digits[i + 1..].parse::<i64>().ok());
    if let Some(e) = exponent.filter(|e| e.abs() > crate::limits::MAX_LITERAL_EXPONENT) {
        return Err(syn::Error::new(
            lit.span(),
            format!(
                "the exponent {e} of this literal is beyond MAX_LITERAL_EXPONENT = {}, the bound on \
                 literals (every quantity is an f64, whose range ends near 1e308)",
                crate::limits::MAX_LITERAL_EXPONENT
            ),
        ));
    }
    let value = Rational::parse_decimal(digits).ok_or_else(|| {
        syn::Error::new(lit.span(), format!("`{digits}` is not a decimal number"))
    })?;
    if !value.to_f64().is_finite() {
        return Err(syn::Error::new(
            lit.span(),
            format!(
                "`{digits}` is beyond the range of f64 (about 1.8e308): every quantity is an f64"
            ),
        ));
    }
    Ok(value)
}

/// A constant written with literals, `+ - * /`, unary minus and parentheses: `-1`, `1/2`,
/// `-3 / 4`, `0.25`.
pub fn const_value(e: &syn::Expr) -> syn::Result<Rational> {
    let overflow = || {
        syn::Error::new_spanned(
            e,
            "this constant does not fit an exact ratio of 128-bit integers",
        )
    };
    match e {
        syn::Expr::Lit(l) => literal_value(&l.lit),
        syn::Expr::Paren(p) => const_value(&p.expr),
        syn::Expr::Group(g) => const_value(&g.expr),
        syn::Expr::Unary(syn::ExprUnary {
            op: syn::UnOp::Neg(_),
            expr,
            ..
        }) => const_value(expr)?.checked_neg().ok_or_else(overflow),
        syn::Expr::Binary(b) => {
            let l = const_value(&b.left)?;
            let r = const_value(&b.right)?;
            match b.op {
                syn::BinOp::Add(_) => l.checked_add(r).ok_or_else(overflow),
                syn::BinOp::Sub(_) => l.checked_sub(r).ok_or_else(overflow),
                syn::BinOp::Mul(_) => l.checked_mul(r).ok_or_else(overflow),
                syn::BinOp::Div(_) => {
                    if r.is_zero() {
                        Err(syn::Error::new_spanned(&b.right, "division by zero"))
                    } else {
                        l.checked_div(r).ok_or_else(overflow)
                    }
                }
                _ => Err(syn::Error::new(
                    b.op.span(),
                    "expected a number such as `1`, `-2`, `0.5` or `1/2` (only `+ - * /` between literals)",
                )),
            }
        }
        other => Err(syn::Error::new_spanned(
            other,
            "expected a number such as `1`, `-2`, `0.5` or `1/2`",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn parse(tokens: TokenStream) -> (RawAttr, Vec<String>) {
        let cx = Ctxt::new();
        let raw = parse_attr(&cx, tokens);
        let errors = match cx.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        };
        (raw, errors)
    }

    fn r(n: i128, d: i128) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn heavy_top_declaration() {
        let (raw, errors) = parse(quote! {
            algebra = so3,
            velocity = [w1, w2, w3],
            momentum = [p1, p2, p3],
            advected(gamma = [g1, g2, g3], rep = vector),
            lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
                - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
            conserved(
                gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
                spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
            ),
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert!(matches!(&raw.algebra, Some(RawAlgebra::Builtin(i)) if i == "so3"));
        let v: Vec<String> = raw
            .velocity
            .unwrap()
            .names
            .iter()
            .map(|i| i.to_string())
            .collect();
        assert_eq!(v, ["w1", "w2", "w3"]);
        assert_eq!(raw.momentum.unwrap().names.len(), 3);
        assert_eq!(raw.advected.len(), 1);
        assert_eq!(raw.advected[0].name, "gamma");
        assert!(matches!(&raw.advected[0].rep, RawRep::Named(i) if i == "vector"));
        assert!(raw.lagrangian.is_some());
        let names: Vec<String> = raw.conserved.iter().map(|c| c.name.to_string()).collect();
        assert_eq!(names, ["gravity_norm", "spin_along_gravity"]);
        assert!(raw.self_tests.is_none());
    }

    #[test]
    fn declared_algebra_and_explicit_rep_in_any_order() {
        let (raw, errors) = parse(quote! {
            lagrangian = w1 * w1,
            self_tests = false,
            advected(rep(e1 = [[0, -1/2], [0.5, 0]], e2 = [[1, 0], [0, -1],]), q = [q1, q2]),
            momentum = [p1, p2, p3,],
            algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e3, [e2, e3] = 2 * e1 - e2 / 2, [e3, e1] = -e2,]),
            velocity = [w1, w2, w3],
            gauge(w1 = 1, w2 = -3/4),
        });
        assert!(errors.is_empty(), "{errors:?}");
        let Some(RawAlgebra::Declared {
            basis, brackets, ..
        }) = &raw.algebra
        else {
            panic!("declared algebra expected")
        };
        assert_eq!(basis.names.len(), 3);
        assert_eq!(brackets.len(), 3);
        assert_eq!(brackets[1].left, "e2");
        assert_eq!(brackets[1].right, "e3");
        assert_eq!(brackets[0].tokens.to_string(), "[e1 , e2] = e3");
        let RawRep::Explicit { matrices, .. } = &raw.advected[0].rep else {
            panic!("explicit rep expected")
        };
        assert_eq!(matrices.len(), 2);
        assert_eq!(matrices[0].rows[0].entries, [Rational::ZERO, r(-1, 2)]);
        assert_eq!(matrices[0].rows[1].entries, [r(1, 2), Rational::ZERO]);
        assert_eq!(raw.self_tests.as_ref().map(|b| b.value), Some(false));
        assert_eq!(raw.gauge.len(), 2);
        assert_eq!(raw.gauge[1].value, r(-3, 4));
    }

    #[test]
    fn several_advected_quantities() {
        let (raw, errors) = parse(quote! {
            algebra = poincare, velocity = [a], momentum = [b], lagrangian = a,
            advected(x = [x0, x1, x2, x3], rep = vector),
            advected(y = [y0], rep = adjoint),
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(raw.advected.len(), 2);
        assert!(matches!(&raw.advected[1].rep, RawRep::Named(i) if i == "adjoint"));
    }

    #[test]
    fn empty_attribute_gives_one_error_listing_missing_keys() {
        let (_, errors) = parse(quote! {});
        assert_eq!(errors.len(), 1);
        assert!(
            errors[0].contains("`algebra`, `velocity`, `momentum` and `lagrangian`"),
            "{}",
            errors[0]
        );
    }

    #[test]
    fn errors_are_collected_per_entry() {
        let (_, errors) = parse(quote! {
            algebra = so3,
            velocty = [w1, w2, w3],
            velocity = [w1, w2, w3],
            momentum = [p1, p2, 3],
            lagrangian = w1,
            lagrangian = w2,
        });
        assert_eq!(errors.len(), 3, "{errors:?}");
        assert!(
            errors[0].contains("unknown key `velocty`")
                && errors[0].contains("did you mean `velocity`")
        );
        assert!(errors[1].contains("expected a name"));
        assert!(errors[2].contains("duplicate key `lagrangian`"));
        // A misspelt required key is not reported missing as well.
        let (_, errors) =
            parse(quote! { algebra = so3, velocity = [w], momentum = [p], lagrangain = w });
        assert_eq!(errors.len(), 1, "{errors:?}");
    }

    #[test]
    fn malformed_entries() {
        for (tokens, expect) in [
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian },
                "expected `lagrangian = ..`",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = },
                "expected a value after",
            ),
            (
                quote! { algebra = so3, velocity = w, momentum = [p], lagrangian = w },
                "expected a list",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, self_tests = 1 },
                "expected `true` or `false`",
            ),
            (
                quote! { algebra(brackets = []), velocity = [w], momentum = [p], lagrangian = w },
                "needs `basis = [..]`",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, advected(g = [a]) },
                "needs a representation",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, advected(g = [a], h = [b], rep = vector) },
                "declares one quantity",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, gauge(w = x) },
                "expected a number",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, gauge(w = 1/0) },
                "division by zero",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, advected(g = [a], rep(e1 = [[1u8]])) },
                "suffix `u8`",
            ),
            (
                quote! { algebra = so3,, velocity = [w], momentum = [p], lagrangian = w },
                "unexpected `,`",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, group(names = [a]) },
                "needs both the entry names and the representation",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, group(nmes = [a]) },
                "did you mean `names`",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, external(f) },
                "expected the argument names of `f`",
            ),
            (
                quote! { algebra = so3, velocity = [w], momentum = [p], lagrangian = w, external(f()) },
                "needs at least one argument",
            ),
            (
                quote! { algebra = so3 so3, velocity = [w], momentum = [p], lagrangian = w },
                "unexpected tokens",
            ),
        ] {
            let (_, errors) = parse(tokens);
            assert_eq!(errors.len(), 1, "{errors:?}");
            assert!(
                errors[0].contains(expect),
                "{} does not contain {expect}",
                errors[0]
            );
        }
    }

    #[test]
    fn constants_are_exact() {
        let e: syn::Expr = syn::parse_quote!(-(3 / 4) + 0.25 * 2);
        assert_eq!(const_value(&e).unwrap(), r(-1, 4));
        let e: syn::Expr = syn::parse_quote!(1e-3);
        assert_eq!(const_value(&e).unwrap(), r(1, 1000));
        let e: syn::Expr = syn::parse_quote!(2.5f64);
        assert_eq!(const_value(&e).unwrap(), r(5, 2));
        let e: syn::Expr = syn::parse_quote!(1.0f32);
        assert!(const_value(&e).is_err());
    }
}
