//! What `#[euler_poincare]` expands to when the declaration is rejected: the user's item
//! unchanged, the `compile_error!`s, and stub impls of `ep_core::LiePoisson<N>` and
//! `ep_core::EulerPoincare<N>` for every `N` whose bodies are `unreachable!()`.
//!
//! The stubs are what makes one mistake give one error (as thiserror-impl does): code that uses
//! the type as a system still type-checks, so the compiler reports only the `compile_error!`.
//! They are never run, since the crate does not compile.
//!
//! When the state size N is known (the algebra and the advected quantities were understood),
//! the stubs are for that N only, exactly like the real impls, so that calls whose arguments do
//! not mention N (`system.info()`, `system.conserved_names()`) still infer it. Otherwise they are
//! generic over N.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The rejected struct, the errors and the stub impls (generic over N; prefer
/// [`error_output_with_len`] when N is known).
pub fn error_output(item: &syn::ItemStruct, errors: syn::Error) -> TokenStream {
    error_output_with_len(item, errors, None)
}

/// [`error_output`] with stubs for the state size `n`, if known.
pub fn error_output_with_len(
    item: &syn::ItemStruct,
    errors: syn::Error,
    n: Option<usize>,
) -> TokenStream {
    let errors = errors.to_compile_error();
    let stubs = stub_impls(&item.ident, &item.generics, n, item.fields.len(), None);
    quote! {
        #item
        #errors
        #stubs
    }
}

/// [`error_output_item`] for a declaration with `input = [..]` (`inputs` of them): the stubs
/// are `ControlSystem<N, U>` and `ControlParamJacobian<N, U, P>`, what the real expansion
/// implements, so code driving the system through `ClosedLoop` still type-checks.
pub fn error_output_controlled(
    item: &syn::Item,
    errors: syn::Error,
    n: Option<usize>,
    inputs: usize,
) -> TokenStream {
    error_output_shaped(item, errors, n, Some(inputs))
}

/// [`error_output`] for any item: a stub is added for structs, enums and unions, which are the
/// items a user could go on to use as a system.
pub fn error_output_item(item: &syn::Item, errors: syn::Error, n: Option<usize>) -> TokenStream {
    error_output_shaped(item, errors, n, None)
}

/// The rejected item, the errors and the stubs: `LiePoisson` ones, or `ControlSystem` ones for
/// `inputs`.
fn error_output_shaped(
    item: &syn::Item,
    errors: syn::Error,
    n: Option<usize>,
    inputs: Option<usize>,
) -> TokenStream {
    let target = match item {
        syn::Item::Struct(s) => Some((&s.ident, &s.generics, s.fields.len())),
        syn::Item::Enum(e) => Some((&e.ident, &e.generics, 0)),
        syn::Item::Union(u) => Some((&u.ident, &u.generics, u.fields.named.len())),
        _ => None,
    };
    let errors = errors.to_compile_error();
    let stubs = target.map(|(ident, generics, p)| stub_impls(ident, generics, n, p, inputs));
    quote! {
        #item
        #errors
        #stubs
    }
}

/// `impl<..> LiePoisson<N> for Name<..>` (and `EulerPoincare<N>`), bodies `unreachable!()`, for
/// the given N or, if unknown, for every N through a const parameter with a name no user generic
/// will have; `ParamJacobian<N, P>` with `P` the number of fields (what a real impl would have).
fn stub_impls(
    ident: &syn::Ident,
    generics: &syn::Generics,
    len: Option<usize>,
    params: usize,
    inputs: Option<usize>,
) -> TokenStream {
    let mut impl_params = generics.clone();
    let n = match len {
        Some(len) => {
            let lit = proc_macro2::Literal::usize_unsuffixed(len);
            quote!(#lit)
        }
        None => {
            let n = format_ident!("__EP_N");
            impl_params.params.push(syn::parse_quote!(const #n: usize));
            quote!(#n)
        }
    };
    let p = proc_macro2::Literal::usize_unsuffixed(params);
    let (impl_generics, _, _) = impl_params.split_for_impl();
    let (_, ty_generics, where_clause) = generics.split_for_impl();
    let vector = quote!(::ep_core::nalgebra::SVector<f64, #n>);
    let matrix = quote!(::ep_core::nalgebra::SMatrix<f64, #n, #n>);
    if let Some(u) = inputs {
        let u = proc_macro2::Literal::usize_unsuffixed(u);
        let input = quote!(::ep_core::nalgebra::SVector<f64, #u>);
        return quote! {
            #[allow(unused_variables, clippy::all)]
            impl #impl_generics ::ep_core::ControlSystem<#n, #u> for #ident #ty_generics #where_clause {
                fn rhs(&self, t: f64, x: &#vector, u: &#input) -> #vector { ::core::unreachable!() }
                fn jacobian(&self, t: f64, x: &#vector, u: &#input) -> #matrix { ::core::unreachable!() }
                fn input_jacobian(&self, t: f64, x: &#vector, u: &#input) -> ::ep_core::nalgebra::SMatrix<f64, #n, #u> {
                    ::core::unreachable!()
                }
                fn energy(&self, x: &#vector) -> f64 { ::core::unreachable!() }
                fn power(&self, t: f64, x: &#vector, u: &#input) -> f64 { ::core::unreachable!() }
                fn conserved(&self, x: &#vector) -> ::std::vec::Vec<f64> { ::core::unreachable!() }
                fn conserved_names(&self) -> &'static [&'static str] { ::core::unreachable!() }
                fn input_names(&self) -> &'static [&'static str] { ::core::unreachable!() }
                fn velocity(&self, x: &#vector) -> ::std::vec::Vec<f64> { ::core::unreachable!() }
                fn equations_latex(&self) -> &'static str { ::core::unreachable!() }
            }

            #[allow(unused_variables, clippy::all)]
            impl #impl_generics ::ep_core::ControlParamJacobian<#n, #u, #p> for #ident #ty_generics #where_clause {
                fn param_jacobian(&self, t: f64, x: &#vector, u: &#input) -> ::ep_core::nalgebra::SMatrix<f64, #n, #p> {
                    ::core::unreachable!()
                }
            }
        };
    }
    quote! {
        #[allow(unused_variables, clippy::all)]
        impl #impl_generics ::ep_core::LiePoisson<#n> for #ident #ty_generics #where_clause {
            fn rhs(&self, x: &#vector) -> #vector { ::core::unreachable!() }
            fn jacobian(&self, x: &#vector) -> #matrix { ::core::unreachable!() }
            fn energy(&self, x: &#vector) -> f64 { ::core::unreachable!() }
            fn conserved(&self, x: &#vector) -> ::std::vec::Vec<f64> { ::core::unreachable!() }
            fn conserved_names(&self) -> &'static [&'static str] { ::core::unreachable!() }
            fn velocity(&self, x: &#vector) -> ::std::vec::Vec<f64> { ::core::unreachable!() }
            fn equations_latex(&self) -> &'static str { ::core::unreachable!() }
        }
        #[allow(unused_variables, clippy::all)]
        impl #impl_generics ::ep_core::EulerPoincare<#n> for #ident #ty_generics #where_clause {
            fn info(&self) -> &'static ::ep_core::SystemInfo { ::core::unreachable!() }
            fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 { ::core::unreachable!() }
            fn momentum(&self, xi: &[f64], a: &[f64]) -> ::std::vec::Vec<f64> { ::core::unreachable!() }
            fn ad_star(&self, xi: &[f64], mu: &[f64]) -> ::std::vec::Vec<f64> { ::core::unreachable!() }
            fn parameters(&self) -> ::std::vec::Vec<(&'static str, f64)> { ::core::unreachable!() }
            fn set_parameter(&mut self, name: &str, value: f64) -> ::core::result::Result<(), ::ep_core::Error> {
                ::core::unreachable!()
            }
        }

        #[allow(unused_variables, clippy::all)]
        impl #impl_generics ::ep_core::ParamJacobian<#n, #p> for #ident #ty_generics #where_clause {
            fn param_jacobian(&self, x: &#vector) -> ::ep_core::nalgebra::SMatrix<f64, #n, #p> {
                ::core::unreachable!()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use syn::parse_quote;

    #[test]
    fn keeps_the_item_and_adds_errors_and_stubs() {
        let item: syn::ItemStruct = parse_quote!(
            pub struct Top {
                pub m: f64,
            }
        );
        let out = error_output(
            &item,
            syn::Error::new(proc_macro2::Span::call_site(), "bad"),
        )
        .to_string();
        assert!(out.starts_with("pub struct Top"), "{out}");
        assert!(out.contains("compile_error"));
        assert!(
            out.contains(":: ep_core :: LiePoisson < __EP_N > for Top"),
            "{out}"
        );
        assert!(
            out.contains(":: ep_core :: EulerPoincare < __EP_N > for Top"),
            "{out}"
        );
        assert!(
            out.contains(":: ep_core :: ParamJacobian < __EP_N , 1 > for Top"),
            "{out}"
        );
        // The output parses as items: the struct, the error and three stub impls.
        let file: syn::File = syn::parse2(error_output(
            &item,
            syn::Error::new(proc_macro2::Span::call_site(), "bad"),
        ))
        .unwrap();
        assert_eq!(file.items.len(), 5);
    }

    #[test]
    fn generic_items_get_generic_stubs() {
        let item: syn::Item = parse_quote!(
            struct G<'a, T: Copy>
            where
                T: Clone,
            {
                m: &'a T,
            }
        );
        let out = error_output_item(
            &item,
            syn::Error::new(proc_macro2::Span::call_site(), "bad"),
            None,
        )
        .to_string();
        assert!(
            out.contains("impl < 'a , T : Copy , const __EP_N : usize >"),
            "{out}"
        );
        assert!(out.contains("for G < 'a , T > where T : Clone"), "{out}");
        let f: syn::Item = parse_quote!(
            fn f() {}
        );
        let out = error_output_item(
            &f,
            syn::Error::new(proc_macro2::Span::call_site(), "bad"),
            None,
        )
        .to_string();
        assert!(!out.contains("impl"));
    }

    #[test]
    fn declarations_with_inputs_get_control_stubs() {
        let item: syn::Item = parse_quote!(
            pub struct Craft {
                pub a: f64,
                pub k: f64,
            }
        );
        let err = syn::Error::new(proc_macro2::Span::call_site(), "bad");
        let out = error_output_controlled(&item, err, Some(3), 2).to_string();
        assert!(
            out.contains(":: ep_core :: ControlSystem < 3 , 2 > for Craft"),
            "{out}"
        );
        assert!(
            out.contains(":: ep_core :: ControlParamJacobian < 3 , 2 , 2 > for Craft"),
            "{out}"
        );
        assert!(!out.contains("LiePoisson"), "{out}");
    }

    #[test]
    fn known_state_size_gives_concrete_stubs() {
        let item: syn::ItemStruct = parse_quote!(
            pub struct Top {
                pub m: f64,
            }
        );
        let err = syn::Error::new(proc_macro2::Span::call_site(), "bad");
        let out = error_output_with_len(&item, err, Some(6)).to_string();
        assert!(
            out.contains("impl :: ep_core :: LiePoisson < 6 > for Top"),
            "{out}"
        );
        assert!(!out.contains("__EP_N"), "{out}");
    }
}
