//! `#[answer]`: every number of an answer says its unit.

use proc_macro2::Span;
use quote::quote;
use syn::{Attribute, Fields, Ident, ItemStruct, LitStr, Meta, Type};

/// Whether values of this type are numbers, or lists of them (a `Vec<Option<f64>>`, a pair).
pub(crate) fn numeric(ty: &Type) -> bool {
    match ty {
        Type::Path(p) => {
            let Some(last) = p.path.segments.last() else {
                return false;
            };
            let name = last.ident.to_string();
            let scalar = [
                "f64", "f32", "u8", "u16", "u32", "u64", "usize", "i8", "i16", "i32", "i64",
                "isize",
            ];
            if scalar.contains(&name.as_str()) {
                return true;
            }
            if ["Option", "Vec", "Box"].contains(&name.as_str())
                && let syn::PathArguments::AngleBracketed(args) = &last.arguments
                && let Some(syn::GenericArgument::Type(inner)) = args.args.first()
            {
                return numeric(inner);
            }
            false
        }
        Type::Array(a) => numeric(&a.elem),
        Type::Tuple(t) => !t.elems.is_empty() && t.elems.iter().any(numeric),
        Type::Reference(r) => numeric(&r.elem),
        _ => false,
    }
}

/// Whether the field is left out of the schema (`#[schema(ignore)]`, `#[serde(skip)]`).
pub(crate) fn skipped(attrs: &[Attribute]) -> bool {
    attrs.iter().any(|a| {
        (a.path().is_ident("schema") || a.path().is_ident("serde"))
            && matches!(&a.meta, Meta::List(l) if l.tokens.clone().into_iter().any(|t| {
                matches!(&t, proc_macro2::TokenTree::Ident(i) if i == "ignore" || i == "skip")
            }))
    })
}

pub(crate) fn expand_answer(item: &mut ItemStruct) -> syn::Result<()> {
    let Fields::Named(fields) = &mut item.fields else {
        return Err(syn::Error::new(
            Span::call_site(),
            "#[answer] takes a struct with named fields",
        ));
    };
    for field in fields.named.iter_mut() {
        let mut unit: Option<(LitStr, Option<LitStr>)> = None;
        let mut kept = Vec::with_capacity(field.attrs.len());
        for attr in field.attrs.drain(..) {
            if !attr.path().is_ident("unit") {
                kept.push(attr);
                continue;
            }
            let mut first: Option<LitStr> = None;
            let mut torsional: Option<LitStr> = None;
            attr.parse_args_with(|input: syn::parse::ParseStream| {
                first = Some(input.parse()?);
                while !input.is_empty() {
                    input.parse::<syn::Token![,]>()?;
                    let key: Ident = input.parse()?;
                    if key != "torsional" {
                        return Err(syn::Error::new_spanned(key, "expected `torsional = \"…\"`"));
                    }
                    input.parse::<syn::Token![=]>()?;
                    torsional = Some(input.parse()?);
                }
                Ok(())
            })?;
            let Some(first) = first else {
                return Err(syn::Error::new_spanned(attr, "expected #[unit(\"…\")]"));
            };
            if first.value().trim().is_empty() {
                return Err(syn::Error::new_spanned(
                    first,
                    "a unit, or \"1\" for a pure number",
                ));
            }
            unit = Some((first, torsional));
        }
        field.attrs = kept;
        let ignored = skipped(&field.attrs);
        match unit {
            Some((u, t)) => {
                let mut ext = vec![quote!(("x-unit" = json!(#u)))];
                if let Some(t) = t {
                    ext.push(quote!(("x-unit-torsional" = json!(#t))));
                }
                field
                    .attrs
                    .push(syn::parse_quote!(#[schema(extensions(#(#ext),*))]));
            }
            None if numeric(&field.ty) && !ignored => {
                return Err(syn::Error::new_spanned(
                    &field.ident,
                    "a number of an answer says its unit: #[unit(\"m\")] (\"1\" for a pure \
                     number)",
                ));
            }
            None => {}
        }
    }
    Ok(())
}
