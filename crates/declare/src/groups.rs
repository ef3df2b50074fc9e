//! An "exactly one of" group read as one field of an enum (`#[request(one_of(group = Enum))]`),
//! and the schema's twin that keeps the group's members as declared.

use proc_macro2::{Span, TokenStream as Tokens};
use quote::{format_ident, quote};
use syn::{Attribute, Ident, Type};

use crate::runtime;

/// A member of a group read as an enum.
pub(crate) struct Member {
    pub(crate) group: String,
    pub(crate) field: Ident,
    pub(crate) key: String,
    pub(crate) payload: Type,
    pub(crate) doc: String,
}

/// `band_limited` → `BandLimited`: a group member's variant.
pub(crate) fn variant_of(key: &str) -> Ident {
    let name: String = key
        .split('_')
        .map(|part| {
            let mut chars = part.chars();
            chars
                .next()
                .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
        })
        .collect();
    Ident::new(&name, Span::call_site())
}

/// What reading the groups as enums adds to the expansion.
pub(crate) struct Grouped {
    /// The enums.
    pub(crate) enum_items: Vec<Tokens>,
    /// Each group's enum value, from the one member given (after the group has found it).
    pub(crate) enum_builds: Vec<Tokens>,
    /// Each member's entry of `given()`: whether it is the variant given.
    pub(crate) given_of_members: Vec<Tokens>,
}

/// Rewrites the struct's `fields` so that each group named in `enums` is one field of its
/// enum, where its first member was, and its reading (`builds`) with it.
pub(crate) fn read_as_enums(
    vis: &syn::Visibility,
    name: &Ident,
    enums: &[(String, Ident)],
    members: &[Member],
    fields: &mut syn::FieldsNamed,
    builds: &mut Vec<(Ident, Tokens)>,
) -> Grouped {
    let mut enum_items = Vec::new();
    let mut enum_builds = Vec::new();
    let mut given_of_members = Vec::new();
    for (group, enum_name) in enums {
        let of: Vec<&Member> = members.iter().filter(|m| m.group == *group).collect();
        let group_ident = Ident::new(group, Span::call_site());
        let variants: Vec<Ident> = of.iter().map(|m| variant_of(&m.key)).collect();
        let payloads = of.iter().map(|m| &m.payload);
        let docs = of.iter().map(|m| {
            let keys: Vec<String> = of.iter().map(|o| format!("`{}`", o.key)).collect();
            format!(
                " `{}`: {} (one of {}).",
                m.key,
                m.doc.lines().next().unwrap_or(""),
                keys.join(", ")
            )
        });
        let enum_doc = format!(
            " The `{group}` group of [`{name}`]: exactly one of its fields, as the variant of that name."
        );
        enum_items.push(quote! {
            #[doc = #enum_doc]
            #vis enum #enum_name {
                #(#[doc = #docs] #variants(#payloads),)*
            }
        });
        // Read after the group found exactly one, so one of them is given.
        let vars: Vec<Ident> = of.iter().map(|m| format_ident!("__{}", m.field)).collect();
        enum_builds.push(quote! {
            let #group_ident = #(if let ::core::option::Option::Some(__v) = #vars? {
                #enum_name::#variants(__v)
            } else)* {
                return ::core::option::Option::None;
            };
        });
        for (m, v) in of.iter().zip(&variants) {
            let key = &m.key;
            given_of_members
                .push(quote!((#key, ::core::matches!(self.#group_ident, #enum_name::#v(_)))));
        }
        // The struct holds the group as one field of the enum, where its first member was.
        let first = fields
            .named
            .iter()
            .position(|f| f.ident.as_ref() == Some(&of[0].field))
            .unwrap_or(0);
        let doc = format!(
            " The `{group}` group: one of {}.",
            of.iter()
                .map(|m| format!("`{}`", m.key))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let enum_field: syn::Field = syn::parse_quote!(#[doc = #doc] pub #group_ident: #enum_name);
        let kept: Vec<syn::Field> = fields
            .named
            .iter()
            .filter(|f| !of.iter().any(|m| f.ident.as_ref() == Some(&m.field)))
            .cloned()
            .collect();
        let mut rebuilt: syn::punctuated::Punctuated<syn::Field, syn::Token![,]> =
            syn::punctuated::Punctuated::new();
        let before_first = fields
            .named
            .iter()
            .take(first)
            .filter(|f| !of.iter().any(|m| f.ident.as_ref() == Some(&m.field)))
            .count();
        for (i, f) in kept.into_iter().enumerate() {
            if i == before_first {
                rebuilt.push(enum_field.clone());
            }
            rebuilt.push(f);
        }
        if rebuilt.len() == before_first {
            rebuilt.push(enum_field);
        }
        fields.named = rebuilt;
        builds.retain(|(ident, _)| !of.iter().any(|m| *ident == m.field));
        builds.push((group_ident.clone(), quote!(#group_ident)));
    }
    Grouped {
        enum_items,
        enum_builds,
        given_of_members,
    }
}

/// The schema of a struct whose groups were rewritten: a twin with the fields as declared
/// (`declared_fields`, their schema attributes in place) takes the struct's `ToSchema` derive
/// and `#[schema]` attributes off `attrs`, and the struct's schema is the twin's.
pub(crate) fn schema_twin(
    attrs: &mut Vec<Attribute>,
    name: &Ident,
    declared_fields: &syn::punctuated::Punctuated<syn::Field, syn::Token![,]>,
    fields: &mut syn::FieldsNamed,
) -> syn::Result<Tokens> {
    let twin = format_ident!("__{}Schema", name);
    let mut twin_attrs = Vec::new();
    let mut kept_attrs = Vec::new();
    for attr in attrs.drain(..) {
        if attr.path().is_ident("schema") {
            twin_attrs.push(attr);
        } else if attr.path().is_ident("doc") {
            twin_attrs.push(attr.clone());
            kept_attrs.push(attr);
        } else if attr.path().is_ident("derive") {
            let paths = attr.parse_args_with(
                syn::punctuated::Punctuated::<syn::Path, syn::Token![,]>::parse_terminated,
            )?;
            let (schema, others): (Vec<syn::Path>, Vec<syn::Path>) = paths
                .into_iter()
                .partition(|p| p.segments.last().is_some_and(|s| s.ident == "ToSchema"));
            if let Some(path) = schema.first() {
                twin_attrs.push(syn::parse_quote!(#[derive(#path)]));
            }
            if !others.is_empty() {
                kept_attrs.push(syn::parse_quote!(#[derive(#(#others),*)]));
            }
        } else {
            kept_attrs.push(attr);
        }
    }
    *attrs = kept_attrs;
    for field in fields.named.iter_mut() {
        field.attrs.retain(|a| !a.path().is_ident("schema"));
    }
    let twin_fields = declared_fields.iter();
    let delegated = delegate_schema(&quote!(#name), &quote!(#twin));
    Ok(quote! {
        #(#twin_attrs)*
        #[schema(as = #name)]
        #[allow(dead_code, non_camel_case_types)]
        struct #twin { #(#twin_fields),* }

        #delegated
    })
}

/// `ToSchema` (and `PartialSchema`) for `ty` as `to`'s: a domain type stands for its request
/// in a parent's schema, a rewritten request for its twin.
pub(crate) fn delegate_schema(ty: &Tokens, to: &Tokens) -> Tokens {
    let d = runtime();
    quote! {
        impl #d::utoipa::PartialSchema for #ty {
            fn schema() -> #d::utoipa::openapi::RefOr<#d::utoipa::openapi::schema::Schema> {
                <#to as #d::utoipa::PartialSchema>::schema()
            }
        }

        impl #d::utoipa::ToSchema for #ty {
            fn name() -> ::std::borrow::Cow<'static, str> {
                <#to as #d::utoipa::ToSchema>::name()
            }
            fn schemas(
                schemas: &mut ::std::vec::Vec<(
                    ::std::string::String,
                    #d::utoipa::openapi::RefOr<#d::utoipa::openapi::schema::Schema>,
                )>,
            ) {
                <#to as #d::utoipa::ToSchema>::schemas(schemas);
            }
        }
    }
}
