//! Which names of a declaration are parameters, and the struct they become for the checks.
//!
//! In the macro the parameters are the struct's `f64` fields. A declaration given as text has
//! no struct: every name its expressions use that the attribute does not declare (velocity,
//! momentum, advected quantity or component, group entry, invariant, declared basis element) and that is
//! not a method (`x.sqrt()`) or part of a path (`a::b`) is a parameter. They are made the fields
//! of a synthetic struct, each with the span of its first use, so the macro's checks run
//! unchanged on exactly what the macro would see.

use std::collections::HashSet;

use ep_macros_internals::syntax::RawAttr;
use proc_macro2::{TokenStream, TokenTree};
use quote::ToTokens;

/// The struct name the checks see (it appears in no message about a valid declaration).
pub const STRUCT_NAME: &str = "Declared";

/// Names that are never parameters even when not declared (the checker reports them).
const RESERVED: &[&str] = &[
    "self", "Self", "super", "crate", "true", "false", "f64", "f32",
];

/// The parameters of `raw`, in order of first use in the text, each with the identifier of
/// that first use.
pub fn parameter_idents(raw: &RawAttr) -> Vec<syn::Ident> {
    let declared = declared_names(raw);
    let mut exprs: Vec<&syn::Expr> = Vec::new();
    exprs.extend(raw.lagrangian.as_ref());
    exprs.extend(raw.conserved.iter().map(|c| &c.expr));
    if let Some(f) = &raw.force {
        exprs.extend(f.components.iter());
    }
    let mut uses: Vec<syn::Ident> = Vec::new();
    for e in exprs {
        collect_free(quote_expr(e), &declared, &mut uses);
    }
    uses.sort_by_key(|id| {
        let start = id.span().start();
        (start.line, start.column)
    });
    let mut seen = HashSet::new();
    uses.retain(|id| seen.insert(id.to_string()));
    uses
}

/// `struct Declared { pub p: f64, .. }` with the parameters as fields, spanned at their first
/// use.
pub fn synthetic_item(params: &[syn::Ident]) -> syn::Result<syn::Item> {
    let fields: Vec<String> = (0..params.len())
        .map(|k| format!("pub __ep_param_{k}: f64"))
        .collect();
    let text = format!("struct {STRUCT_NAME} {{ {} }}", fields.join(", "));
    let mut item: syn::ItemStruct = syn::parse_str(&text)?;
    if let syn::Fields::Named(named) = &mut item.fields {
        for (field, ident) in named.named.iter_mut().zip(params) {
            field.ident = Some(ident.clone());
        }
    }
    Ok(syn::Item::Struct(item))
}

fn quote_expr(e: &syn::Expr) -> TokenStream {
    e.to_token_stream()
}

/// Every name the attribute declares ([`RawAttr::declared_names`], the checks' list), and the
/// reserved words.
fn declared_names(raw: &RawAttr) -> HashSet<String> {
    let mut names: HashSet<String> = RESERVED.iter().map(|s| s.to_string()).collect();
    names.extend(raw.declared_names().into_iter().map(ToString::to_string));
    // In a force, `t` is the time (as in the macro, where only a field named `t` shadows it),
    // not a parameter.
    if raw.force.is_some() {
        names.insert("t".to_string());
    }
    names
}

/// The identifiers of `tokens` that are not declared, not a method name (after `.`) and not a
/// path segment (beside `::`), recursively into groups.
fn collect_free(tokens: TokenStream, declared: &HashSet<String>, out: &mut Vec<syn::Ident>) {
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    let is_punct =
        |t: Option<&TokenTree>, c: char| matches!(t, Some(TokenTree::Punct(p)) if p.as_char() == c);
    for (k, tree) in trees.iter().enumerate() {
        match tree {
            TokenTree::Group(g) => collect_free(g.stream(), declared, out),
            TokenTree::Ident(id) => {
                let prev = k.checked_sub(1).and_then(|p| trees.get(p));
                let after_dot = is_punct(prev, '.');
                let in_path = is_punct(prev, ':') || is_punct(trees.get(k + 1), ':');
                let name = ep_macros_internals::checked::display_name(id);
                if !after_dot && !in_path && !declared.contains(&name) {
                    out.push(id.clone());
                }
            }
            _ => {}
        }
    }
}
