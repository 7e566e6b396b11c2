//! The item the attribute is on: a struct with named `f64` fields and no generics.

use quote::ToTokens;

use crate::ctxt::Ctxt;

/// The struct and its field names.
pub struct StructShape {
    /// The struct, unchanged.
    pub item: syn::ItemStruct,
    /// Its fields, in declaration order.
    pub fields: Vec<syn::Ident>,
}

const SHAPE: &str = "#[euler_poincare] goes on a struct with named `f64` fields (the parameters), \
                     such as `struct HeavyTop { m: f64, g: f64 }`";

/// Check the item's shape; `None` (with errors reported) if it cannot carry a system.
pub fn check_item(cx: &Ctxt, item: &syn::Item) -> Option<StructShape> {
    check_item_with_data(cx, item, false)
}

/// As [`check_item`]; with `allow_data` (a declaration with `external(..)`, whose struct
/// supplies the functions at run time, e.g. from a field map) fields of other types are allowed
/// and are not parameters.
pub fn check_item_with_data(cx: &Ctxt, item: &syn::Item, allow_data: bool) -> Option<StructShape> {
    let s = match item {
        syn::Item::Struct(s) => s,
        syn::Item::Enum(e) => {
            cx.error_spanned_by(e.enum_token, format!("{SHAPE}; found an enum"));
            return None;
        }
        syn::Item::Union(u) => {
            cx.error_spanned_by(u.union_token, format!("{SHAPE}; found a union"));
            return None;
        }
        other => {
            cx.error_spanned_by(
                item_head(other),
                format!("{SHAPE}; found another kind of item"),
            );
            return None;
        }
    };
    if !s.generics.params.is_empty() || s.generics.where_clause.is_some() {
        let mut tokens = s.generics.to_token_stream();
        if let Some(w) = &s.generics.where_clause {
            tokens.extend(w.to_token_stream());
        }
        cx.error_spanned_by(
            tokens,
            "#[euler_poincare] does not support generic structs: the parameters are plain `f64` \
             fields, so remove the generic parameters",
        );
        // The fields likely use the generic parameters; their types are not checked further,
        // so that this one mistake gives one error.
        return None;
    }
    let named = match &s.fields {
        syn::Fields::Named(named) => named,
        syn::Fields::Unnamed(u) => {
            cx.error_spanned_by(
                u,
                format!("{SHAPE}; a tuple struct has no field names to use in the Lagrangian"),
            );
            return None;
        }
        syn::Fields::Unit => {
            cx.error_spanned_by(
                &s.ident,
                "#[euler_poincare] goes on a struct with named `f64` fields; for a system without \
                 parameters write `struct Name {}`, not a unit struct",
            );
            return None;
        }
    };
    let mut fields = Vec::new();
    let mut ok = true;
    for f in &named.named {
        let Some(name) = &f.ident else { continue };
        if !is_f64(&f.ty) && allow_data {
            continue;
        }
        if !is_f64(&f.ty) {
            cx.error_spanned_by(
                &f.ty,
                format!(
                    "field `{name}` must have type `f64`: the fields of a #[euler_poincare] struct are \
                     the system's real parameters"
                ),
            );
            ok = false;
        }
        fields.push(name.clone());
    }
    ok.then(|| StructShape {
        item: s.clone(),
        fields,
    })
}

/// `f64`, also spelled `core::primitive::f64` / `std::primitive::f64`.
fn is_f64(ty: &syn::Type) -> bool {
    match ty {
        syn::Type::Path(p) if p.qself.is_none() => {
            let segs: Vec<String> = p
                .path
                .segments
                .iter()
                .map(|s| s.ident.to_string())
                .collect();
            let plain = p.path.segments.iter().all(|s| s.arguments.is_none());
            plain
                && match segs.as_slice() {
                    [t] => t == "f64",
                    [root, prim, t] => {
                        (root == "core" || root == "std") && prim == "primitive" && t == "f64"
                    }
                    _ => false,
                }
        }
        syn::Type::Group(g) => is_f64(&g.elem),
        syn::Type::Paren(p) => is_f64(&p.elem),
        _ => false,
    }
}

/// The first tokens of an item (up to its name), to point at.
fn item_head(item: &syn::Item) -> proc_macro2::TokenStream {
    let mut tokens = proc_macro2::TokenStream::new();
    for tt in item.to_token_stream() {
        let stop = matches!(&tt, proc_macro2::TokenTree::Group(_));
        if stop {
            break;
        }
        tokens.extend([tt]);
    }
    if tokens.is_empty() {
        item.to_token_stream()
    } else {
        tokens
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use syn::parse_quote;

    fn errors(item: syn::Item) -> Vec<String> {
        let cx = Ctxt::new();
        let _ = check_item(&cx, &item);
        match cx.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        }
    }

    #[test]
    fn accepts_f64_structs() {
        let cx = Ctxt::new();
        let item: syn::Item = parse_quote!(
            pub struct Top {
                pub m: f64,
                g: core::primitive::f64,
            }
        );
        let shape = check_item(&cx, &item).unwrap();
        assert_eq!(shape.fields.len(), 2);
        assert!(cx.finish().is_ok());
        assert!(errors(parse_quote!(
            struct Free {}
        ))
        .is_empty());
    }

    #[test]
    fn rejects_other_shapes() {
        for (item, expect) in [
            (
                parse_quote!(
                    enum E {
                        A,
                    }
                ),
                "found an enum",
            ),
            (
                parse_quote!(
                    struct T(f64);
                ),
                "tuple struct",
            ),
            (
                parse_quote!(
                    struct U;
                ),
                "unit struct",
            ),
            (
                parse_quote!(
                    struct G<T> {
                        m: T,
                    }
                ),
                "generic",
            ),
            (
                parse_quote!(
                    struct F {
                        m: f32,
                    }
                ),
                "`m` must have type `f64`",
            ),
            (
                parse_quote!(
                    fn f() {}
                ),
                "another kind of item",
            ),
        ] {
            let errs = errors(item);
            assert_eq!(errs.len(), 1, "{errs:?}");
            assert!(errs[0].contains(expect), "{}", errs[0]);
        }
    }
}
