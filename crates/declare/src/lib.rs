//! `#[request]`: a request type declared once.
//!
//! Put on a struct with named fields (above its `#[derive(ToSchema)]`), it reads each field's
//! `#[field(...)]` declaration and makes, from that one statement:
//!
//! - the reader: `impl Declared` (every field read, every error recorded with its JSON Pointer,
//!   "exactly one of" groups checked, then the type's own `validate` on the typed values), and
//!   `impl Field` so that the type nests in another request;
//! - the schema: the `#[schema(...)]` attributes utoipa's derive reads (bounds, a quantity's
//!   number-or-string schema with its bounds), and the bounds and default as a sentence of the
//!   field's description, so that the spec states what the reader enforces;
//! - the field names as constants (`Type::KEYS.name`), for the messages of `validate`.
//!
//! A field's declaration (all optional):
//!
//! | key | meaning |
//! |---|---|
//! | `quantity = LENGTH` | a quantity of that `Dimension` (a number in SI, Hz for a frequency) |
//! | `torsional = TORQUE` | its dimension when the request's system is torsional (`ANGULAR_VELOCITY`: a rate, rad/s as a bare number) |
//! | `angular_velocity` | a rate in rad/s as a bare number, any frequency unit as a string |
//! | `above = 0`, `min = 0`, `below = 1`, `max = 1` | bounds (exclusive, inclusive) |
//! | `note = "…"` | why, appended to a bound's message |
//! | `default = "peak"` | the value when absent, as JSON (read like a given one) |
//! | `required = "the force amplitude"` | what the "required" message names |
//! | `one_of = "given"`, `at_most_one = "damper"` | a group: exactly one / at most one given |
//! | `min_items = 1`, `max_items = 100` | a list's length |
//! | `limit = max_sweep_points` | a count's greatest value: that limit of the service's |
//! | `max_depth = 8` | how deep the field may nest within itself (a spring of springs) |
//! | `record` | the values of a measured record: one far below the range is read as given (a subnormal as 0), the record's largest held to it |
//! | `dimension = json!("unit")` | the spec's `x-dimension` of a quantity of no one fixed dimension (a `Quantity` field: its unit says, or another field does) |
//! | `with = path` | read by `path(r, map, at, ctx) -> Option<T>` (a shared input) |
//!
//! On the struct: `#[request(validate)]` calls `validate(&mut self, r, at, ctx)` once every
//! field is valid (to refuse a combination); `#[request(into = Domain)]` calls
//! `validate(self, r, at, ctx) -> Option<Domain>` instead, and the request is read as `Domain`
//! (the type `solve` meets, with what the answer needs found once: no field filled in
//! afterwards), which stands for the request in a parent's declaration and in the schema;
//! `#[request(one_of(group = Enum))]` reads the "exactly one of" group `group` as one field
//! `group: Enum`, a variant per member (`psd` → `Enum::Psd(T)`), so that no code meets two
//! `Option`s of which one must be there (the schema keeps the members as declared);
//! `#[request(check(rule: a, b))]` calls `Self::rule(r, at, &a, &b)` as soon as `a` and `b`
//! are valid, whatever the other fields, so that a request learns every error at once
//! (`check(rule: a, ?b)` passes whether `b` is given at all, valid or not, as `&bool`).
//!
//! The runtime half (the `Field` and `Declared` traits, `Spec`) is the service's
//! `api::request::declare`. The generated code names everything it needs by one path,
//! `::vibration_api::declared` (the service's re-exports of its runtime, its `Reader`, `Ctx`,
//! `Limits`, `Dimension`, `serde_json` and `utoipa`), so that moving a module of the service
//! changes one re-export, not every declaration.

use proc_macro::TokenStream;
use proc_macro2::{Span, TokenStream as Tokens};
use quote::quote;
use syn::{Attribute, Expr, ExprLit, ItemStruct, Lit, Meta, Type, parse_macro_input};

mod answer;
mod groups;
mod names;
mod request;

use answer::expand_answer;
use names::expand_names;
use request::{expand, parse_options};

/// Declares a request type: see the crate's documentation.
#[proc_macro_attribute]
pub fn request(args: TokenStream, item: TokenStream) -> TokenStream {
    let mut item = parse_macro_input!(item as ItemStruct);
    let options = match parse_options(args.into()) {
        Ok(o) => o,
        Err(e) => return e.to_compile_error().into(),
    };
    match expand(&mut item, &options) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// Declares an answer type: each numeric field says its unit once, `#[unit("m")]` (`"1"` for
/// a pure number; `torsional = "rad"` beside it where a torsional system answers in another),
/// which becomes the spec's `x-unit` (and `x-unit-torsional`) on the field. A numeric field
/// without one does not compile, so that every number an answer carries has its unit in the
/// spec. Put it above `#[derive(ToSchema)]`.
///
/// A unit is the service's own unit syntax (`"m/s^2"`, `"N*s/m"`, `"Hz"`, `"gn^2/Hz"`); a
/// part that the request decides is a JSON Pointer into the request in braces: `"m^{/b}"`,
/// `"{/unit}^2/Hz"` (the SI unit of the quantity given there; a number there is itself).
#[proc_macro_attribute]
pub fn answer(args: TokenStream, item: TokenStream) -> TokenStream {
    if !args.is_empty() {
        return syn::Error::new(Span::call_site(), "#[answer] takes no arguments")
            .to_compile_error()
            .into();
    }
    let mut item = parse_macro_input!(item as ItemStruct);
    match expand_answer(&mut item) {
        Ok(()) => quote!(#item).into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// A closed set of names, declared once by its enum: `#[derive(Names)]` on an enum of unit
/// variants gives
///
/// - `Named` (its values in order, `ALL`, and each one's `name()`), so that a request reads it
///   by name and an answer writes it (`Named::name`), with "did you mean" for a near miss;
/// - `Field`, so that a `#[request]` field of its type is read by those names;
/// - the spec's string enum of them (`ToSchema`: its component's name is `schema = "…"`, or the
///   enum's own; its description `description = "…"`, or the enum's doc comment).
///
/// A variant's name is its identifier in snake_case (`BandLimited` → `band_limited`), or
/// `#[name = "…"]`. The names are said nowhere else: no array beside the enum.
#[proc_macro_derive(Names, attributes(names, name))]
pub fn derive_names(item: TokenStream) -> TokenStream {
    let item = parse_macro_input!(item as syn::DeriveInput);
    match expand_names(&item) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// `Option<T>`'s `T`, when the type is written as an `Option`.
pub(crate) fn option_inner(ty: &Type) -> Option<&Type> {
    let Type::Path(path) = ty else { return None };
    let last = path.path.segments.last()?;
    if last.ident != "Option" {
        return None;
    }
    let syn::PathArguments::AngleBracketed(args) = &last.arguments else {
        return None;
    };
    match args.args.first()? {
        syn::GenericArgument::Type(t) => Some(t),
        _ => None,
    }
}

/// The doc comment's lines, as utoipa joins them.
pub(crate) fn doc_of(attrs: &[Attribute]) -> String {
    let mut lines = Vec::new();
    for attr in attrs {
        if let Meta::NameValue(nv) = &attr.meta
            && nv.path.is_ident("doc")
            && let Expr::Lit(ExprLit {
                lit: Lit::Str(s), ..
            }) = &nv.value
        {
            let line = s.value();
            lines.push(line.strip_prefix(' ').unwrap_or(&line).to_string());
        }
    }
    lines.join("\n")
}

/// The path the generated code names the service's runtime by (see the crate's docs).
pub(crate) fn runtime() -> Tokens {
    quote!(::vibration_api::declared)
}

pub(crate) fn opt<T: quote::ToTokens>(value: &Option<T>) -> Tokens {
    match value {
        Some(v) => quote!(::core::option::Option::Some(#v)),
        None => quote!(::core::option::Option::None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use names::snake_case;
    use syn::Fields;

    /// What `#[request(args)]` makes of `item`: its expansion as text, or the error's message.
    fn request_of(args: Tokens, item: Tokens) -> Result<String, String> {
        let mut item: ItemStruct = syn::parse2(item).map_err(|e| e.to_string())?;
        let options = parse_options(args).map_err(|e| e.to_string())?;
        expand(&mut item, &options)
            .map(|t| t.to_string())
            .map_err(|e| e.to_string())
    }

    fn answer_of(item: Tokens) -> Result<String, String> {
        let mut item: ItemStruct = syn::parse2(item).map_err(|e| e.to_string())?;
        expand_answer(&mut item)
            .map(|()| quote!(#item).to_string())
            .map_err(|e| e.to_string())
    }

    #[test]
    fn the_generated_code_names_the_runtime_by_one_path_only() {
        let code = request_of(
            quote!(validate, check(rule: a, ?b)),
            quote! {
                pub struct R {
                    /// A force. Example: `1`.
                    #[field(quantity = FORCE, torsional = TORQUE, above = 0)]
                    pub a: f64,
                    #[field(limit = max_sweep_points, default = 100)]
                    pub b: Option<usize>,
                }
            },
        )
        .unwrap();
        // No path into the service's modules: moving one breaks no declaration.
        assert!(!code.contains("crate ::"), "{code}");
        assert!(!code.contains(":: api ::"), "{code}");
        assert!(code.contains(":: vibration_api :: declared :: Reader"));
        assert!(code.contains(":: vibration_api :: declared :: Limits"));
        assert!(code.contains(":: vibration_api :: declared :: Dimension :: FORCE"));
        assert!(code.contains(":: vibration_api :: declared :: Dimension :: TORQUE"));
        // The rule across fields and validate are called; the keys are the fields' names.
        assert!(
            code.contains("Self :: rule (r , at , a , b_given)"),
            "{code}"
        );
        assert!(code.contains("out . validate (r , at , ctx)"));
        assert!(code.contains("pub const KEYS : RKeys = RKeys { a : \"a\" , b : \"b\" }"));
    }

    #[test]
    fn a_raw_identifier_is_the_field_of_its_plain_name() {
        let code = request_of(
            quote!(),
            quote! {
                pub struct R {
                    #[field(default = "peak")]
                    pub r#type: Option<Kind>,
                }
            },
        )
        .unwrap();
        assert!(code.contains("const KNOWN : & 'static [& 'static str] = & [\"type\"]"));
        assert!(
            code.contains("(\"type\" , self . r#type . is_some ())"),
            "{code}"
        );
    }

    #[test]
    fn the_bounds_and_the_default_are_said_before_the_example() {
        let mut item: ItemStruct = syn::parse_quote! {
            pub struct R {
                /// A length.
                /// Example: `2`.
                #[field(quantity = LENGTH, above = 0, max = 10, default = 1)]
                pub x: f64,
            }
        };
        expand(&mut item, &parse_options(quote!()).unwrap()).unwrap();
        let Fields::Named(fields) = &item.fields else {
            panic!("named fields")
        };
        assert_eq!(
            doc_of(&fields.named[0].attrs),
            "A length.\nMust be > 0 and ≤ 10. Default: `1`.\nExample: `2`."
        );
    }

    #[test]
    fn a_field_read_with_a_function_refuses_what_it_would_not_enforce() {
        for key in [
            quote!(above = 0),
            quote!(quantity = LENGTH),
            quote!(default = 1),
            quote!(max_items = 3),
        ] {
            let err = request_of(
                quote!(),
                quote! {
                    pub struct R {
                        #[field(with = read_it, #key)]
                        pub x: f64,
                    }
                },
            )
            .unwrap_err();
            assert!(
                err.contains("`with` reads the field by its own function"),
                "{err}"
            );
        }
        // A group is the declaration's to check, beside `with` too.
        request_of(
            quote!(),
            quote! {
                pub struct R {
                    #[field(with = read_it, one_of = "base")]
                    pub x: Option<f64>,
                    #[field(one_of = "base")]
                    pub y: Option<f64>,
                }
            },
        )
        .unwrap();
    }

    #[test]
    fn contradictory_or_unknown_keys_do_not_compile() {
        let field = |decl: Tokens| {
            request_of(
                quote!(),
                quote! {
                    pub struct R {
                        #[field(#decl)]
                        pub x: f64,
                    }
                },
            )
            .unwrap_err()
        };
        assert!(field(quote!(above = 0, min = 0)).contains("give `above` or `min`, not both"));
        assert!(field(quote!(below = 1, max = 1)).contains("give `below` or `max`, not both"));
        assert!(field(quote!(maximum = 1)).contains("unknown key of #[field(...)]"));
        assert!(
            parse_options(quote!(validated))
                .err()
                .is_some_and(|e| e.to_string().contains("expected `validate`"))
        );
        assert!(
            request_of(
                quote!(),
                quote!(
                    pub struct R(f64);
                )
            )
            .is_err()
        );
    }

    #[test]
    fn a_field_required_with_or_unless_another_is_read_then_held_to_it() {
        let expanded = request_of(
            quote!(),
            quote! {
                pub struct R {
                    pub sweep: Option<f64>,
                    #[field(required_unless = sweep, required = "a frequency")]
                    pub frequency: Option<f64>,
                    #[field(required_with = r#type, required = "what moves")]
                    pub mass: Option<f64>,
                    pub r#type: Option<f64>,
                }
            },
        )
        .unwrap();
        let text = expanded.replace(' ', "");
        assert!(
            text.contains(
                r#"required_when(r,map,at,"frequency",("sweep",false),"afrequency",__frequency)"#
            ),
            "{expanded}"
        );
        assert!(
            text.contains(r#"required_when(r,map,at,"mass",("type",true),"whatmoves",__mass)"#),
            "{expanded}"
        );
        let refused = |fields: Tokens| {
            request_of(
                quote!(),
                quote!(pub struct R { pub other: Option<f64>, #fields }),
            )
            .unwrap_err()
        };
        assert!(
            refused(quote!(#[field(required_with = other)] pub x: Option<f64>,))
                .contains("say what the field is")
        );
        assert!(
            refused(quote!(#[field(required_unless = other, required = "x")] pub x: f64,))
                .contains("is an `Option`")
        );
        assert!(
            refused(quote!(
                #[field(required_unless = other, required_with = other, required = "x")]
                pub x: Option<f64>,
            ))
            .contains("not both")
        );
    }

    #[test]
    fn an_answer_number_without_a_unit_does_not_compile() {
        let err = answer_of(quote! {
            pub struct A {
                pub x: Vec<Option<f64>>,
            }
        })
        .unwrap_err();
        assert!(err.contains("says its unit"), "{err}");
        let code = answer_of(quote! {
            pub struct A {
                #[unit("m", torsional = "rad")]
                pub x: f64,
                /// Not a number: no unit.
                pub name: &'static str,
                #[serde(skip)]
                pub hidden: f64,
            }
        })
        .unwrap();
        assert!(code.contains("\"x-unit\" = json ! (\"m\")"), "{code}");
        assert!(code.contains("\"x-unit-torsional\" = json ! (\"rad\")"));
        assert!(
            answer_of(quote!(
                pub struct A {
                    #[unit("")]
                    pub x: f64,
                }
            ))
            .is_err()
        );
    }

    #[test]
    fn a_set_of_names_is_its_enum_alone() {
        let names = |item: Tokens| {
            expand_names(&syn::parse2(item).unwrap())
                .map(|t| t.to_string())
                .map_err(|e| e.to_string())
        };
        let code = names(quote! {
            /// How a table is read.
            #[names(schema = "ReconstructionName")]
            pub enum Reconstruction {
                Linear,
                BandLimited,
                #[name = "fft"]
                Fourier,
            }
        })
        .unwrap();
        assert!(code.contains("Self :: Linear => \"linear\""), "{code}");
        assert!(code.contains("Self :: BandLimited => \"band_limited\""));
        assert!(code.contains("Self :: Fourier => \"fft\""));
        assert!(code.contains("Cow :: Borrowed (\"ReconstructionName\")"));
        assert!(code.contains("\"How a table is read.\""));
        assert!(!code.contains("crate ::"));
        // Its own name, when the spec's is not given.
        assert!(
            names(quote!(
                #[doc = "A."]
                pub enum Spacing {
                    Linear,
                    Log,
                }
            ))
            .unwrap()
            .contains("Borrowed (\"Spacing\")")
        );
        for (bad, why) in [
            (
                quote!(
                    #[doc = "A."]
                    pub enum E {
                        A(f64),
                    }
                ),
                "unit variant",
            ),
            (
                quote!(
                    #[doc = "A."]
                    pub struct E;
                ),
                "an enum of unit variants",
            ),
            (
                quote!(
                    pub enum E {
                        A,
                    }
                ),
                "says what it is",
            ),
            (
                quote!(
                    #[doc = "A."]
                    pub enum E {
                        A,
                        #[name = "a"]
                        B,
                    }
                ),
                "the name \"a\" twice",
            ),
        ] {
            let err = names(bad).unwrap_err();
            assert!(err.contains(why), "{err}");
        }
        assert_eq!(snake_case("TerminalPeakSawtooth"), "terminal_peak_sawtooth");
    }

    #[test]
    fn a_request_read_into_its_domain_type_stands_for_it() {
        let code = request_of(
            quote!(into = Domain),
            quote! {
                pub struct R {
                    #[field(above = 0)]
                    pub x: f64,
                }
            },
        )
        .unwrap();
        assert!(code.contains("type Valid = Domain"), "{code}");
        assert!(code.contains("let __valid = out . validate (r , at , ctx)"));
        // The domain type is what a parent reads, and has the request's schema.
        assert!(code.contains("Field for Domain"));
        assert!(code.contains("ToSchema for Domain"));
        assert!(
            code.contains("< R as :: vibration_api :: declared :: utoipa :: ToSchema > :: name ()")
        );
        // Without it, the request is read as itself.
        let plain = request_of(
            quote!(),
            quote!(
                pub struct R {
                    pub x: f64,
                }
            ),
        )
        .unwrap();
        assert!(plain.contains("type Valid = Self"));
        assert!(plain.contains("Field for R"));
    }

    #[test]
    fn a_group_read_as_an_enum_is_one_field_and_the_schema_keeps_its_members() {
        let mut item: ItemStruct = syn::parse_quote! {
            #[derive(Debug, ToSchema)]
            #[schema(example = json!({"psd": {}}))]
            pub struct R {
                /// The curve.
                pub sn: Curve,
                /// A PSD.
                #[field(one_of = "input")]
                pub psd: Option<Psd>,
                /// A record.
                #[field(one_of = "input")]
                pub record: Option<Record>,
                #[field(quantity = TIME, above = 0)]
                pub duration: Option<f64>,
            }
        };
        let code = expand(
            &mut item,
            &parse_options(quote!(one_of(input = Stress))).unwrap(),
        )
        .unwrap()
        .to_string();
        // The struct: the group where its first member was, the schema derive moved off it.
        let Fields::Named(fields) = &item.fields else {
            panic!("named fields")
        };
        let names: Vec<String> = fields
            .named
            .iter()
            .map(|f| f.ident.as_ref().unwrap().to_string())
            .collect();
        assert_eq!(names, ["sn", "input", "duration"]);
        assert!(
            fields
                .named
                .iter()
                .all(|f| !f.attrs.iter().any(|a| a.path().is_ident("schema")))
        );
        assert!(code.contains("# [derive (Debug)] pub struct R"), "{code}");
        // The enum, a variant per member, built from the one given.
        assert!(code.contains("pub enum Stress {"), "{code}");
        assert!(code.contains("Psd (Psd) ,"));
        assert!(code.contains("Record (Record) ,"));
        assert!(code.contains("Stress :: Psd (__v)"));
        // The twin keeps the fields as declared, under the request's name.
        assert!(code.contains("# [schema (as = R)]"));
        assert!(code.contains("pub psd : Option < Psd >"));
        assert!(code.contains("# [derive (ToSchema)]"));
        // Every key is still known, and each member still says whether it is given.
        assert!(code.contains("& [\"sn\" , \"psd\" , \"record\" , \"duration\"]"));
        assert!(
            code.contains(
                "(\"record\" , :: core :: matches ! (self . input , Stress :: Record (_)))"
            )
        );
        // A group that names no field, or a member that is not optional, does not compile.
        let err = request_of(
            quote!(one_of(base = Base)),
            quote!(
                pub struct R {
                    pub x: Option<f64>,
                }
            ),
        )
        .unwrap_err();
        assert!(err.contains("names no group"), "{err}");
        let err = request_of(
            quote!(one_of(g = G)),
            quote!(
                pub struct R {
                    #[field(one_of = "g")]
                    pub x: f64,
                    #[field(one_of = "g")]
                    pub y: Option<f64>,
                }
            ),
        )
        .unwrap_err();
        assert!(err.contains("is an `Option`"), "{err}");
    }
}
