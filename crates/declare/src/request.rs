//! `#[request]`: each field's declaration read, and the reader, the schema and the names
//! made from it.

use proc_macro2::{Span, TokenStream as Tokens};
use quote::{format_ident, quote};
use syn::{Attribute, Expr, Fields, Ident, ItemStruct, LitStr, Meta, Type};

use crate::groups::{self, Member};
use crate::{doc_of, opt, option_inner, runtime};

/// The attribute's own arguments: `#[request(validate, check(rule: field, field))]`.
pub(crate) struct Options {
    /// Call `validate(&mut self, r, at, ctx)` once every field is valid.
    validate: bool,
    /// Rules across fields, each run as soon as the fields it names are valid (whatever
    /// the others): `Self::rule(r, at, &field, &field)`; a field named `?field` is passed as
    /// whether it is given at all (`&bool`, valid or not).
    checks: Vec<(Ident, Vec<(bool, Ident)>)>,
    /// `into = Type`: `validate(self, r, at, ctx) -> Option<Type>` makes the type that the
    /// request is read as (its domain type).
    into: Option<Type>,
    /// `one_of(group = Enum, …)`: an "exactly one of" group read as one field of a generated
    /// enum, named as the group, with a variant per member.
    enums: Vec<(String, Ident)>,
}

pub(crate) fn parse_options(args: Tokens) -> syn::Result<Options> {
    let mut options = Options {
        validate: false,
        checks: Vec::new(),
        into: None,
        enums: Vec::new(),
    };
    let parser = syn::meta::parser(|meta| {
        if meta.path.is_ident("validate") {
            options.validate = true;
            Ok(())
        } else if meta.path.is_ident("check") {
            let content;
            syn::parenthesized!(content in meta.input);
            let rule: Ident = content.parse()?;
            content.parse::<syn::Token![:]>()?;
            let mut fields = Vec::new();
            while !content.is_empty() {
                let given = content.parse::<Option<syn::Token![?]>>()?.is_some();
                fields.push((given, content.parse::<Ident>()?));
                if !content.is_empty() {
                    content.parse::<syn::Token![,]>()?;
                }
            }
            options.checks.push((rule, fields));
            Ok(())
        } else if meta.path.is_ident("into") {
            options.into = Some(meta.value()?.parse()?);
            options.validate = true;
            Ok(())
        } else if meta.path.is_ident("one_of") {
            meta.parse_nested_meta(|group| {
                let name = group
                    .path
                    .get_ident()
                    .ok_or_else(|| group.error("expected `group = Enum`"))?
                    .to_string();
                options.enums.push((name, group.value()?.parse()?));
                Ok(())
            })
        } else {
            Err(meta.error(
                "expected `validate`, `into = Type`, `one_of(group = Enum)` or `check(rule: field, …)`",
            ))
        }
    });
    syn::parse::Parser::parse2(parser, args)?;
    Ok(options)
}

/// One field's declaration.
#[derive(Default)]
pub(crate) struct Decl {
    quantity: Option<Ident>,
    torsional: Option<Ident>,
    angular_velocity: bool,
    above: Option<Expr>,
    min: Option<Expr>,
    below: Option<Expr>,
    max: Option<Expr>,
    note: Option<LitStr>,
    default: Option<Expr>,
    required: Option<LitStr>,
    /// `required_with = other`: an optional field required when `other` is given (valid or
    /// not), its `required = "…"` saying what it is.
    required_with: Option<Ident>,
    /// `required_unless = other`: an optional field required when `other` is not given.
    required_unless: Option<Ident>,
    one_of: Option<LitStr>,
    at_most_one: Option<LitStr>,
    min_items: Option<Expr>,
    max_items: Option<Expr>,
    with: Option<Expr>,
    limit: Option<Ident>,
    max_depth: Option<Expr>,
    dimension: Option<Expr>,
    record: bool,
}

impl Decl {
    /// The first key that the generated reader enforces (and the docs state), if any: what a
    /// field read `with` a function of its own cannot have.
    fn read_by_the_declaration(&self) -> Option<&'static str> {
        [
            ("quantity", self.quantity.is_some()),
            ("torsional", self.torsional.is_some()),
            ("angular_velocity", self.angular_velocity),
            ("above", self.above.is_some()),
            ("min", self.min.is_some()),
            ("below", self.below.is_some()),
            ("max", self.max.is_some()),
            ("note", self.note.is_some()),
            ("default", self.default.is_some()),
            ("required", self.required.is_some()),
            ("required_with", self.required_with.is_some()),
            ("required_unless", self.required_unless.is_some()),
            ("min_items", self.min_items.is_some()),
            ("max_items", self.max_items.is_some()),
            ("limit", self.limit.is_some()),
            ("max_depth", self.max_depth.is_some()),
            ("dimension", self.dimension.is_some()),
            ("record", self.record),
        ]
        .into_iter()
        .find_map(|(key, given)| given.then_some(key))
    }
}

pub(crate) fn parse_decl(attrs: &mut Vec<Attribute>) -> syn::Result<Decl> {
    let mut decl = Decl::default();
    let mut kept = Vec::with_capacity(attrs.len());
    for attr in attrs.drain(..) {
        if !attr.path().is_ident("field") {
            kept.push(attr);
            continue;
        }
        attr.parse_nested_meta(|meta| {
            let key = meta
                .path
                .get_ident()
                .map(Ident::to_string)
                .unwrap_or_default();
            match key.as_str() {
                "quantity" => decl.quantity = Some(meta.value()?.parse()?),
                "torsional" => decl.torsional = Some(meta.value()?.parse()?),
                "angular_velocity" => decl.angular_velocity = true,
                "above" => decl.above = Some(meta.value()?.parse()?),
                "min" => decl.min = Some(meta.value()?.parse()?),
                "below" => decl.below = Some(meta.value()?.parse()?),
                "max" => decl.max = Some(meta.value()?.parse()?),
                "note" => decl.note = Some(meta.value()?.parse()?),
                "default" => decl.default = Some(meta.value()?.parse()?),
                "required" => decl.required = Some(meta.value()?.parse()?),
                "required_with" => decl.required_with = Some(meta.value()?.parse()?),
                "required_unless" => decl.required_unless = Some(meta.value()?.parse()?),
                "one_of" => decl.one_of = Some(meta.value()?.parse()?),
                "at_most_one" => decl.at_most_one = Some(meta.value()?.parse()?),
                "min_items" => decl.min_items = Some(meta.value()?.parse()?),
                "max_items" => decl.max_items = Some(meta.value()?.parse()?),
                "with" => decl.with = Some(meta.value()?.parse()?),
                "limit" => decl.limit = Some(meta.value()?.parse()?),
                "max_depth" => decl.max_depth = Some(meta.value()?.parse()?),
                "dimension" => decl.dimension = Some(meta.value()?.parse()?),
                "record" => decl.record = true,
                _ => return Err(meta.error("unknown key of #[field(...)]")),
            }
            Ok(())
        })?;
    }
    *attrs = kept;
    Ok(decl)
}

/// The declaration's bounds, default and length as a sentence of the field's doc, before its
/// ``Example: `…`.`` line (which must stay last): "Must be > 0. Default: `peak`."
fn add_rule_to_doc(attrs: &mut Vec<Attribute>, decl: &Decl) {
    let text = |e: &Expr| {
        let t = quote!(#e).to_string().replace(' ', "");
        match t.strip_prefix("json!(").and_then(|t| t.strip_suffix(')')) {
            Some(inner) => inner.to_string(),
            None => t,
        }
    };
    let mut bounds = Vec::new();
    if let Some(v) = &decl.above {
        bounds.push(format!("> {}", text(v)));
    }
    if let Some(v) = &decl.min {
        bounds.push(format!("≥ {}", text(v)));
    }
    if let Some(v) = &decl.below {
        bounds.push(format!("< {}", text(v)));
    }
    if let Some(v) = &decl.max {
        bounds.push(format!("≤ {}", text(v)));
    }
    let mut sentence = Vec::new();
    if !bounds.is_empty() {
        let note = decl
            .note
            .as_ref()
            .map(|n| format!(" ({})", n.value()))
            .unwrap_or_default();
        sentence.push(format!("Must be {}{note}.", bounds.join(" and ")));
    }
    match (&decl.min_items, &decl.max_items) {
        (Some(a), Some(b)) => sentence.push(format!("{} to {} values.", text(a), text(b))),
        (None, Some(b)) => sentence.push(format!("At most {} values.", text(b))),
        (Some(a), None) => sentence.push(format!("At least {} values.", text(a))),
        (None, None) => {}
    }
    if let Some(v) = &decl.default {
        sentence.push(format!("Default: `{}`.", text(v).trim_matches('"')));
    }
    if sentence.is_empty() {
        return;
    }
    let line = format!(" {}", sentence.join(" "));
    let docs: Vec<usize> = attrs
        .iter()
        .enumerate()
        .filter(|(_, a)| a.path().is_ident("doc"))
        .map(|(i, _)| i)
        .collect();
    let last_is_example = docs
        .last()
        .is_some_and(|&i| doc_of(&attrs[i..=i]).starts_with("Example:"));
    let at = match (docs.last(), last_is_example) {
        (Some(&i), true) => i,
        (Some(&i), false) => i + 1,
        (None, _) => 0,
    };
    attrs.insert(at, syn::parse_quote!(#[doc = #line]));
}

/// Takes the field's `#[schema(...)]` attributes off it (a schema made whole by a function
/// replaces them), and gives their `example = …` as an `Option<serde_json::Value>` expression.
fn take_schema_example(attrs: &mut Vec<Attribute>) -> Tokens {
    let d = runtime();
    let mut example = quote!(::core::option::Option::None);
    attrs.retain(|attr| {
        if !attr.path().is_ident("schema") {
            return true;
        }
        let Meta::List(list) = &attr.meta else {
            return false;
        };
        let tokens: Vec<proc_macro2::TokenTree> = list.tokens.clone().into_iter().collect();
        let mut i = 0;
        while i + 1 < tokens.len() {
            let is_example = matches!(&tokens[i], proc_macro2::TokenTree::Ident(id) if id == "example")
                && matches!(&tokens[i + 1], proc_macro2::TokenTree::Punct(p) if p.as_char() == '=');
            if is_example {
                let value: Tokens = tokens[i + 2..]
                    .iter()
                    .take_while(|t| !matches!(t, proc_macro2::TokenTree::Punct(p) if p.as_char() == ','))
                    .cloned()
                    .collect();
                example = match syn::parse2::<Expr>(value.clone()) {
                    Ok(Expr::Macro(m)) if m.mac.path.is_ident("json") => {
                        let inner = &m.mac.tokens;
                        quote!(::core::option::Option::Some(#d::serde_json::json!(#inner)))
                    }
                    _ => quote!(::core::option::Option::Some(#d::serde_json::json!(#value))),
                };
            }
            i += 1;
        }
        false
    });
    example
}

fn dimension(ident: &Option<Ident>) -> Tokens {
    match ident {
        Some(d) => {
            let rt = runtime();
            quote!(::core::option::Option::Some(#rt::Dimension::#d))
        }
        None => quote!(::core::option::Option::None),
    }
}

pub(crate) fn expand(item: &mut ItemStruct, options: &Options) -> syn::Result<Tokens> {
    let name = item.ident.clone();
    let Fields::Named(fields) = &mut item.fields else {
        return Err(syn::Error::new(
            Span::call_site(),
            "#[request] takes a struct with named fields",
        ));
    };
    let d = runtime();
    let keys_type = format_ident!("{}Keys", name);
    let mut reads = Vec::new();
    let mut builds = Vec::new();
    let mut keys = Vec::new();
    let mut key_fields = Vec::new();
    let mut key_values = Vec::new();
    // The optional fields, for `given()`: (key, field).
    let mut optionals = Vec::new();
    let mut schema_fns = Vec::new();
    // Groups: (name, exactly one, keys).
    let mut groups: Vec<(String, bool, Vec<String>)> = Vec::new();
    // The members of the groups read as enums (`one_of(group = Enum)`), in order.
    let mut members: Vec<Member> = Vec::new();
    for field in fields.named.iter_mut() {
        let Some(ident) = field.ident.clone() else {
            continue;
        };
        let decl = parse_decl(&mut field.attrs)?;
        // `r#type` is the field "type".
        let key = syn::ext::IdentExt::unraw(&ident).to_string();
        keys.push(key.clone());
        key_fields.push(quote!(pub #ident: &'static str));
        key_values.push(quote!(#ident: #key));
        for (group, exactly) in [(&decl.one_of, true), (&decl.at_most_one, false)] {
            if let Some(g) = group {
                match groups.iter_mut().find(|(n, ..)| *n == g.value()) {
                    Some((_, _, members)) => members.push(key.clone()),
                    None => groups.push((g.value(), exactly, vec![key.clone()])),
                }
            }
        }
        let doc = doc_of(&field.attrs);
        add_rule_to_doc(&mut field.attrs, &decl);
        if let Some(group) = decl.one_of.as_ref().map(LitStr::value)
            && options.enums.iter().any(|(g, _)| *g == group)
        {
            let Some(payload) = option_inner(&field.ty) else {
                return Err(syn::Error::new_spanned(
                    &field.ty,
                    "a member of a `one_of` enum is an `Option` (the group says which is given)",
                ));
            };
            members.push(Member {
                group,
                field: ident.clone(),
                key: key.clone(),
                payload: payload.clone(),
                doc,
            });
        }
        let optional = option_inner(&field.ty).is_some();
        if optional {
            optionals.push((key.clone(), ident.clone()));
        }
        let inner = option_inner(&field.ty).unwrap_or(&field.ty).clone();
        let var = format_ident!("__{}", ident);
        if let Some(with) = &decl.with {
            if let Some(key) = decl.read_by_the_declaration() {
                return Err(syn::Error::new_spanned(
                    with,
                    format!(
                        "`with` reads the field by its own function, which would not enforce \
                         `{key}`: state it there (only `one_of` and `at_most_one` go beside `with`)"
                    ),
                ));
            }
            reads.push(quote!(let #var = (#with)(r, map, at, ctx);));
            builds.push((ident.clone(), quote!(#ident: #var?)));
            continue;
        }
        let bound = |e: &Option<Expr>, inclusive: bool| match e {
            Some(v) => {
                quote!(::core::option::Option::Some(#d::Bound { value: (#v) as f64, inclusive: #inclusive }))
            }
            None => quote!(::core::option::Option::None),
        };
        let lower = match (&decl.above, &decl.min) {
            (Some(_), Some(_)) => {
                return Err(syn::Error::new_spanned(
                    &ident,
                    "give `above` or `min`, not both",
                ));
            }
            (Some(_), None) => bound(&decl.above, false),
            (None, _) => bound(&decl.min, true),
        };
        let upper = match (&decl.below, &decl.max) {
            (Some(_), Some(_)) => {
                return Err(syn::Error::new_spanned(
                    &ident,
                    "give `below` or `max`, not both",
                ));
            }
            (Some(_), None) => bound(&decl.below, false),
            (None, _) => bound(&decl.max, true),
        };
        let x_dimension = match &decl.dimension {
            Some(Expr::Macro(m)) if m.mac.path.is_ident("json") => {
                let tokens = &m.mac.tokens;
                quote!(::core::option::Option::Some(
                    || #d::serde_json::json!(#tokens)
                ))
            }
            Some(v) => quote!(::core::option::Option::Some(|| #v)),
            None => quote!(::core::option::Option::None),
        };
        let default = match &decl.default {
            // `json!({...})` as utoipa takes it: its tokens are the JSON.
            Some(Expr::Macro(m)) if m.mac.path.is_ident("json") => {
                let tokens = &m.mac.tokens;
                quote!(::core::option::Option::Some(
                    || #d::serde_json::json!(#tokens)
                ))
            }
            Some(v) => quote!(::core::option::Option::Some(|| #d::serde_json::json!(#v))),
            None => quote!(::core::option::Option::None),
        };
        // `torsional = ANGULAR_VELOCITY`: a rate in rad/s (as `angular_velocity`) when the
        // system is torsional.
        let torsional_angular = decl
            .torsional
            .as_ref()
            .is_some_and(|t| t == "ANGULAR_VELOCITY");
        let torsional_dim = if torsional_angular {
            None
        } else {
            decl.torsional.clone()
        };
        let (dim, torsional) = (dimension(&decl.quantity), dimension(&torsional_dim));
        let (note, required) = (opt(&decl.note), opt(&decl.required));
        let (min_items, max_items) = (
            opt(&decl.min_items.as_ref().map(|e| quote!((#e) as usize))),
            opt(&decl.max_items.as_ref().map(|e| quote!((#e) as usize))),
        );
        let angular = decl.angular_velocity;
        let record = decl.record;
        let max_depth = opt(&decl.max_depth.as_ref().map(|e| quote!((#e) as usize)));
        let limit = match &decl.limit {
            Some(l) => {
                quote!(::core::option::Option::Some(|l: &#d::Limits| l.#l as u64))
            }
            None => quote!(::core::option::Option::None),
        };
        let spec = quote! {
            #d::Spec {
                dimension: #dim,
                torsional: #torsional,
                angular_velocity: #angular,
                torsional_angular_velocity: #torsional_angular,
                lower: #lower,
                upper: #upper,
                note: #note,
                default: #default,
                required: #required,
                min_items: #min_items,
                max_items: #max_items,
                limit: #limit,
                max_depth: #max_depth,
                x_dimension: #x_dimension,
                record: #record,
            }
        };
        let spec_name = format_ident!("__SPEC_{}_{}", name, ident);
        schema_fns.push(quote! {
            #[allow(non_upper_case_globals)]
            const #spec_name: #d::Spec = #spec;
        });
        let condition = match (&decl.required_with, &decl.required_unless) {
            (Some(_), Some(_)) => {
                return Err(syn::Error::new_spanned(
                    &ident,
                    "give `required_with` or `required_unless`, not both",
                ));
            }
            (Some(other), None) => Some((other, true)),
            (None, Some(other)) => Some((other, false)),
            (None, None) => None,
        };
        if let Some((other, given)) = condition {
            let Some(why) = &decl.required else {
                return Err(syn::Error::new_spanned(
                    other,
                    "say what the field is when it is required: `required = \"…\"`",
                ));
            };
            if !optional {
                return Err(syn::Error::new_spanned(
                    &field.ty,
                    "a field required only with (or unless) another is an `Option`",
                ));
            }
            let other = syn::ext::IdentExt::unraw(other).to_string();
            reads.push(quote! {
                let #var = #d::optional::<#inner>(r, map, at, #key, &#spec_name, ctx);
                let #var = #d::required_when(r, map, at, #key, (#other, #given), #why, #var);
            });
        } else if optional {
            reads.push(
                quote!(let #var = #d::optional::<#inner>(r, map, at, #key, &#spec_name, ctx);),
            );
        } else {
            reads.push(
                quote!(let #var = #d::required::<#inner>(r, map, at, #key, &#spec_name, ctx);),
            );
        }
        builds.push((ident.clone(), quote!(#ident: #var?)));
        // The schema: a quantity's whole property from the declaration; bounds and defaults
        // of any other field as utoipa attributes (a column of quantities keeps its own
        // `#[schema(value_type = Vec<Qty>)]`).
        let scalar = matches!(&inner, Type::Path(p) if p.path.is_ident("f64"));
        let column = matches!(&inner, Type::Path(p) if p.path.is_ident("Column"));
        // A list of plain numbers whose dimension another field says (a record's samples).
        let samples = matches!(&inner, Type::Path(p) if p.path.is_ident("Samples"));
        if (column && decl.quantity.is_some()) || (samples && decl.dimension.is_some()) {
            // A column of quantities: its whole schema from the declaration (utoipa drops a
            // field's extensions on a `value_type` of a component), its example taken from the
            // field's `#[schema(example = …)]`.
            let doc = doc_of(&field.attrs);
            let example = take_schema_example(&mut field.attrs);
            let fn_name = format_ident!("__schema_{}_{}", name, ident);
            schema_fns.push(quote! {
                #[allow(non_snake_case)]
                fn #fn_name() -> #d::utoipa::openapi::RefOr<#d::utoipa::openapi::schema::Schema> {
                    #d::column_schema(#doc, #optional, &#spec_name, #example, #column)
                }
            });
            field
                .attrs
                .push(syn::parse_quote!(#[schema(schema_with = #fn_name)]));
        } else if (scalar && (decl.quantity.is_some() || decl.angular_velocity))
            || decl.dimension.is_some()
        {
            let doc = doc_of(&field.attrs);
            // A field with a default takes null as left out (so its schema admits null).
            let nullable = optional || decl.default.is_some();
            let fn_name = format_ident!("__schema_{}_{}", name, ident);
            schema_fns.push(quote! {
                #[allow(non_snake_case)]
                fn #fn_name() -> #d::utoipa::openapi::RefOr<#d::utoipa::openapi::schema::Schema> {
                    #d::quantity_schema(#doc, #nullable, &#spec_name)
                }
            });
            field
                .attrs
                .push(syn::parse_quote!(#[schema(schema_with = #fn_name)]));
            if decl.default.is_some() && !optional {
                field
                    .attrs
                    .push(syn::parse_quote!(#[schema(required = false)]));
            }
        } else {
            let mut schema = Vec::new();
            if let Some(v) = decl.above.as_ref().or(decl.min.as_ref()) {
                let k = if decl.above.is_some() {
                    quote!(exclusive_minimum)
                } else {
                    quote!(minimum)
                };
                schema.push(quote!(#k = #v));
            }
            if let Some(v) = decl.below.as_ref().or(decl.max.as_ref()) {
                let k = if decl.below.is_some() {
                    quote!(exclusive_maximum)
                } else {
                    quote!(maximum)
                };
                schema.push(quote!(#k = #v));
            }
            // The default is said in the description ("Default: `200`."), not as the schema's
            // `default` keyword: openapi-typescript 7 makes a property with a `default` a
            // required one in the types it generates (openapi-ts/openapi-typescript#2489),
            // so a client would have to send what it may leave out.
            if decl.default.is_some() && !optional {
                schema.push(quote!(required = false));
            }
            if let Some(v) = &decl.min_items {
                schema.push(quote!(min_items = #v));
            }
            if let Some(v) = &decl.max_items {
                schema.push(quote!(max_items = #v));
            }
            // A column of quantities: its dimension as the scalar's schema states it.
            if let Some(q) = &decl.quantity {
                let of = |dim: &Ident| {
                    let dim = if dim == "ANGULAR_VELOCITY" {
                        format_ident!("FREQUENCY")
                    } else {
                        dim.clone()
                    };
                    quote!(#d::dimension_json(#d::Dimension::#dim))
                };
                let mut ext = vec![{
                    let v = of(q);
                    quote!(("x-dimension" = json!(#v)))
                }];
                if let Some(t) = decl.torsional.as_ref().filter(|t| *t != q) {
                    let v = of(t);
                    ext.push(quote!(("x-dimension-torsional" = json!(#v))));
                }
                schema.push(quote!(extensions(#(#ext),*)));
            }
            if !schema.is_empty() {
                field.attrs.push(syn::parse_quote!(#[schema(#(#schema),*)]));
            }
        }
    }
    let group_checks = groups.iter().map(|(_, exactly, members)| {
        if *exactly {
            quote!(let __group_ok = r.one_of(map, at, &[#(#members),*]).is_some() && __group_ok;)
        } else {
            quote!(let __group_ok = r.at_most_one(map, at, &[#(#members),*]).is_ok() && __group_ok;)
        }
    });
    let checks = options.checks.iter().map(|(rule, fields)| {
        // `?field` binds `field_given`.
        let names: Vec<Ident> = fields
            .iter()
            .map(|(given, f)| {
                if *given {
                    format_ident!("{}_given", f)
                } else {
                    f.clone()
                }
            })
            .collect();
        let values = fields.iter().map(|(given, f)| {
            let var = format_ident!("__{}", f);
            if *given {
                let key = syn::ext::IdentExt::unraw(f).to_string();
                quote!(::core::option::Option::Some(&map.get(#key).is_some_and(|v| !v.is_null())))
            } else {
                quote!(#var.as_ref())
            }
        });
        quote! {
            if let (#(::core::option::Option::Some(#names),)*) = (#(#values,)*) {
                Self::#rule(r, at, #(#names),*);
            }
        }
    });
    for (group, _) in &options.enums {
        if !groups.iter().any(|(g, exactly, _)| g == group && *exactly) {
            return Err(syn::Error::new(
                Span::call_site(),
                format!(
                    "`one_of({group} = …)` names no group: no field has `one_of = \"{group}\"`"
                ),
            ));
        }
    }
    // The struct as declared, its fields' schema attributes in place: the schema's twin, when
    // the struct itself is rewritten below.
    let declared_fields = fields.named.clone();
    let groups::Grouped {
        enum_items,
        enum_builds,
        given_of_members,
    } = groups::read_as_enums(
        &item.vis,
        &name,
        &options.enums,
        &members,
        fields,
        &mut builds,
    );
    let builds: Vec<&Tokens> = builds.iter().map(|(_, b)| b).collect();
    let optionals: Vec<&(String, Ident)> = optionals
        .iter()
        .filter(|(_, ident)| {
            !members
                .iter()
                .any(|m| m.field == *ident && options.enums.iter().any(|(g, _)| *g == m.group))
        })
        .collect();
    // The schema: the struct's own derive, or, when the struct was rewritten, a twin with the
    // fields as declared (the spec is the same either way).
    let mut schema_items = Vec::new();
    if !options.enums.is_empty() {
        schema_items.push(groups::schema_twin(
            &mut item.attrs,
            &name,
            &declared_fields,
            fields,
        )?);
    }
    // What the request is read as: itself, or the domain type its `validate` makes.
    let (valid, validate) = match (&options.into, options.validate) {
        (Some(domain), _) => (
            quote!(#domain),
            quote! {
                let __before = r.error_count();
                let __valid = out.validate(r, at, ctx);
                if r.error_count() == __before { __valid } else { ::core::option::Option::None }
            },
        ),
        (None, true) => (
            quote!(Self),
            quote! {
                let __before = r.error_count();
                out.validate(r, at, ctx);
                (r.error_count() == __before).then_some(out)
            },
        ),
        (None, false) => (quote!(Self), quote!(::core::option::Option::Some(out))),
    };
    let read_as = options
        .into
        .as_ref()
        .map_or_else(|| quote!(#name), |t| quote!(#t));
    if let Some(domain) = &options.into {
        // The domain type stands for the request in a parent's declaration and schema.
        schema_items.push(groups::delegate_schema(&quote!(#domain), &quote!(#name)));
    }
    let vis = &item.vis;
    let optional_count = optionals.len() + given_of_members.len();
    let optional_keys = optionals.iter().map(|(k, _)| k);
    let optional_idents = optionals.iter().map(|(_, i)| i);
    Ok(quote! {
        #item

        #(#enum_items)*

        #(#schema_items)*

        #(#schema_fns)*

        /// The names of the fields of its request type, for messages.
        #[allow(dead_code)]
        #vis struct #keys_type { #(#key_fields),* }

        impl #name {
            /// The names of its fields.
            #[allow(dead_code)]
            pub const KEYS: #keys_type = #keys_type { #(#key_values),* };

            /// Its optional fields by name, and whether each is given.
            #[allow(dead_code)]
            pub fn given(&self) -> [(&'static str, bool); #optional_count] {
                [#((#optional_keys, self.#optional_idents.is_some()),)* #(#given_of_members),*]
            }
        }

        impl #d::Declared for #name {
            const KNOWN: &'static [&'static str] = &[#(#keys),*];
            type Valid = #valid;

            fn read_fields(
                r: &mut #d::Reader,
                map: &#d::serde_json::Map<::std::string::String, #d::serde_json::Value>,
                at: &str,
                ctx: &#d::Ctx,
            ) -> ::core::option::Option<#valid> {
                let _ = (&map, &ctx);
                #(#reads)*
                let __group_ok = true;
                #(#group_checks)*
                let __before_checks = r.error_count();
                #(#checks)*
                if !(__group_ok && r.error_count() == __before_checks) {
                    return ::core::option::Option::None;
                }
                #(#enum_builds)*
                #[allow(unused_mut)]
                let mut out = #name { #(#builds),* };
                #validate
            }
        }

        impl #d::Field for #read_as {
            fn read(
                r: &mut #d::Reader,
                value: &#d::serde_json::Value,
                here: &str,
                _: &#d::Spec,
                ctx: &#d::Ctx,
            ) -> ::core::option::Option<Self> {
                let map = r.object(value, here, <#name as #d::Declared>::KNOWN)?;
                <#name as #d::Declared>::read_fields(r, map, here, ctx)
            }
        }
    })
}
