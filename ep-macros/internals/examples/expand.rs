//! Print what `#[euler_poincare]` expands to, for every declaration in the given Rust files:
//!
//! ```text
//! cargo run -p ep-macros-internals --example expand -- ep-systems/src/tops/heavy.rs > heavy.txt
//! ```
//!
//! Each declaration (a struct carrying the attribute, found in the file's items, inline modules
//! and function bodies) is printed as a line `// FILE NAME`, then its expansion's tokens on
//! one line. Two runs over the same files are compared with `diff`: a change to the engine
//! that must not change the generated code (a refactoring of the emitter) shows as no diff.

use proc_macro2::TokenStream;
use quote::ToTokens;

/// The declarations among `items`: the struct's name, the attribute's tokens and the struct
/// without the attribute.
fn declarations(items: Vec<syn::Item>, out: &mut Vec<(String, TokenStream, TokenStream)>) {
    for item in items {
        match item {
            syn::Item::Struct(mut s) => {
                let Some(at) = s
                    .attrs
                    .iter()
                    .position(|a| a.path().is_ident("euler_poincare"))
                else {
                    continue;
                };
                if let syn::Meta::List(list) = s.attrs.remove(at).meta {
                    out.push((s.ident.to_string(), list.tokens, s.into_token_stream()));
                }
            }
            syn::Item::Mod(m) => {
                if let Some((_, items)) = m.content {
                    declarations(items, out);
                }
            }
            syn::Item::Fn(f) => {
                let items = f
                    .block
                    .stmts
                    .into_iter()
                    .filter_map(|stmt| match stmt {
                        syn::Stmt::Item(item) => Some(item),
                        _ => None,
                    })
                    .collect();
                declarations(items, out);
            }
            _ => {}
        }
    }
}

fn main() {
    let mut failed = false;
    for path in std::env::args().skip(1) {
        let parsed = std::fs::read_to_string(&path)
            .map_err(|e| e.to_string())
            .and_then(|text| syn::parse_file(&text).map_err(|e| e.to_string()));
        let file = match parsed {
            Ok(file) => file,
            Err(e) => {
                eprintln!("{path}: {e}");
                failed = true;
                continue;
            }
        };
        let mut found = Vec::new();
        declarations(file.items, &mut found);
        for (name, attr, item) in found {
            println!("// {path} {name}");
            println!("{}", ep_macros_internals::expand(attr, item));
        }
    }
    if failed {
        std::process::exit(1);
    }
}
