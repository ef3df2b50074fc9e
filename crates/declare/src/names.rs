//! `#[derive(Names)]`: a closed set of names, declared once by its enum.

use proc_macro2::TokenStream as Tokens;
use quote::quote;
use syn::{Expr, ExprLit, Fields, Lit, LitStr, Meta};

use crate::{doc_of, runtime};

/// `TerminalPeakSawtooth` → `terminal_peak_sawtooth`.
pub(crate) fn snake_case(ident: &str) -> String {
    let mut out = String::with_capacity(ident.len() + 4);
    for (i, c) in ident.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

pub(crate) fn expand_names(item: &syn::DeriveInput) -> syn::Result<Tokens> {
    let syn::Data::Enum(data) = &item.data else {
        return Err(syn::Error::new_spanned(
            &item.ident,
            "#[derive(Names)] takes an enum of unit variants",
        ));
    };
    let mut schema: Option<LitStr> = None;
    let mut description: Option<LitStr> = None;
    for attr in item.attrs.iter().filter(|a| a.path().is_ident("names")) {
        attr.parse_nested_meta(|meta| {
            if meta.path.is_ident("schema") {
                schema = Some(meta.value()?.parse()?);
            } else if meta.path.is_ident("description") {
                description = Some(meta.value()?.parse()?);
            } else {
                return Err(meta.error("expected `schema = \"…\"` or `description = \"…\"`"));
            }
            Ok(())
        })?;
    }
    let name = &item.ident;
    let mut variants = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for v in &data.variants {
        if !matches!(v.fields, Fields::Unit) {
            return Err(syn::Error::new_spanned(
                v,
                "a name is a unit variant (no fields)",
            ));
        }
        let mut given = None;
        for attr in v.attrs.iter().filter(|a| a.path().is_ident("name")) {
            let Meta::NameValue(nv) = &attr.meta else {
                return Err(syn::Error::new_spanned(attr, "expected #[name = \"…\"]"));
            };
            let Expr::Lit(ExprLit {
                lit: Lit::Str(s), ..
            }) = &nv.value
            else {
                return Err(syn::Error::new_spanned(&nv.value, "expected a string"));
            };
            given = Some(s.value());
        }
        let text = given.unwrap_or_else(|| snake_case(&v.ident.to_string()));
        if names.contains(&text) {
            return Err(syn::Error::new_spanned(
                v,
                format!("the name \"{text}\" twice"),
            ));
        }
        variants.push(v.ident.clone());
        names.push(text);
    }
    if variants.is_empty() {
        return Err(syn::Error::new_spanned(
            name,
            "a set of names has at least one",
        ));
    }
    let schema = schema.map_or_else(|| name.to_string(), |s| s.value());
    let description = match description {
        Some(d) => d.value(),
        None => doc_of(&item.attrs),
    };
    if description.trim().is_empty() {
        return Err(syn::Error::new_spanned(
            name,
            "a set of names says what it is: a doc comment or `#[names(description = \"…\")]`",
        ));
    }
    let d = runtime();
    Ok(quote! {
        impl #d::Named for #name {
            const ALL: &'static [Self] = &[#(Self::#variants),*];
            fn name(self) -> &'static str {
                match self {
                    #(Self::#variants => #names,)*
                }
            }
        }

        impl #d::Field for #name {
            fn read(
                r: &mut #d::Reader,
                value: &#d::serde_json::Value,
                here: &str,
                _: &#d::Spec,
                _: &#d::Ctx,
            ) -> ::core::option::Option<Self> {
                #d::read_named(r, value, here)
            }

            fn what(_: &#d::Spec) -> ::std::string::String {
                #d::named_what::<Self>()
            }
        }

        impl #d::utoipa::PartialSchema for #name {
            fn schema() -> #d::utoipa::openapi::RefOr<#d::utoipa::openapi::schema::Schema> {
                #d::names_schema(<Self as #d::Named>::ALL, #description)
            }
        }

        impl #d::utoipa::ToSchema for #name {
            fn name() -> ::std::borrow::Cow<'static, str> {
                ::std::borrow::Cow::Borrowed(#schema)
            }
        }
    })
}
