//! Raw identifiers. `r#w1` is the identifier `w1` (Rust compares them unraw), so before the
//! attribute and the item are parsed every raw identifier that is not a keyword is rewritten to
//! its plain form: names then compare equal however they are spelled. A keyword (`r#type`) must
//! stay raw to be an identifier at all; it is written `r#type` everywhere in the user's code,
//! is bound as `r#type` in the generated code ([`ident`]) and shown as `type`
//! ([`crate::checked::display_name`]).

use proc_macro2::{Group, Ident, Span, TokenStream, TokenTree};

/// `tokens` with every raw non-keyword identifier made plain. Recursive over groups: called
/// after [`crate::limits::check_tokens`] bounded their depth.
pub fn unraw_tokens(tokens: TokenStream) -> TokenStream {
    tokens
        .into_iter()
        .map(|tree| match tree {
            TokenTree::Ident(id) => TokenTree::Ident(unraw(id)),
            TokenTree::Group(g) => {
                let mut out = Group::new(g.delimiter(), unraw_tokens(g.stream()));
                out.set_span(g.span());
                TokenTree::Group(out)
            }
            other => other,
        })
        .collect()
}

fn unraw(id: Ident) -> Ident {
    let text = id.to_string();
    match text.strip_prefix("r#") {
        Some(name) if !is_keyword(name) => Ident::new(name, id.span()),
        _ => id,
    }
}

/// Whether `name` is a Rust keyword (reserved ones included), i.e. not an identifier unless
/// written raw.
fn is_keyword(name: &str) -> bool {
    syn::parse_str::<syn::Ident>(name).is_err()
}

/// The identifier for the symbol `name` in generated code: `name`, or `r#name` for a keyword.
pub fn ident(name: &str) -> Ident {
    let name = name.strip_prefix("r#").unwrap_or(name);
    if is_keyword(name) {
        Ident::new_raw(name, Span::call_site())
    } else {
        Ident::new(name, Span::call_site())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    #[test]
    fn raw_non_keywords_become_plain() {
        let out = unraw_tokens(quote!(velocity = [r#w1, w2], f(r#type, r#match)));
        assert_eq!(
            out.to_string(),
            quote!(velocity = [w1, w2], f(r#type, r#match)).to_string()
        );
        assert_eq!(ident("type").to_string(), "r#type");
        assert_eq!(ident("r#type").to_string(), "r#type");
        assert_eq!(ident("w1").to_string(), "w1");
    }
}
