//! `#[derive(Law)]`: a control law's plumbing, written from the declarations on its fields.
//!
//! A law of the geosmc core (`rust/src/controllers/`) declares once, on its struct, what
//! each field is:
//!
//! - `#[law(model)]`: the controller's model `M̂` (an `Inertia`, or a `Lagrangian` that
//!   holds it); `inertia` and `with_inertia` read and replace it.
//! - `#[law(param)]`, `#[law(param = "k_R")]`: a constructor parameter, by its API name
//!   (the field's name by default). Its documentation is the field's doc comment; `default`
//!   is its default as a Python literal (`"None"`, the law's `table1` value, if not given);
//!   `rule = path` is the check `path(value, name) -> Result<value, ParamError>` a given
//!   value passes; `kind = Limit` overrides the kind the field's type implies.
//! - `#[law(state)]`: an internal state variable (Python's `state`, pickling), with an
//!   optional `rule = path` called as `path(&law, value, name)`.
//!
//! and on the struct `#[law(name = …, class = …, label = …, summary = …)]`, with an
//! optional `check = path`, a check `path(law) -> Result<law, ParamError>` across fields
//! after the parameters are read.
//!
//! From that it writes the law at another SIMD width (`lanes::Packed`: a field of type `T`
//! is gathered lane by lane, an `Option<T>` too when every lane has one or none, a field
//! whose type has no `T` is shared and must be equal in every lane, any other field packs
//! itself), in another precision (`precision::Cast`), an accessor per declared field, and
//! `ControlLaw`: its constants, `PARAMS`, `from_params` (the law's `table1`, then each
//! given parameter through its rule, then `check`), `visit_params`, `visit_state`,
//! `set_state`, `inertia`, `with_inertia` and the lane forwarding. The law's file keeps
//! its math: `Controller`, its inherent `table1`, its rules.

use proc_macro::TokenStream;
use proc_macro2::{Span, TokenStream as Tokens, TokenTree};
use quote::{ToTokens, quote};
use syn::parse::ParseStream;
use syn::{
    Data, DeriveInput, Expr, Fields, GenericParam, Ident, LitStr, Path, Type, parse_macro_input,
};

/// What a field is to the law.
#[derive(Default)]
struct FieldSpec {
    model: bool,
    param: Option<Expr>,
    state: Option<Expr>,
    default: Option<LitStr>,
    rule: Option<Path>,
    kind: Option<Ident>,
    doc: Option<Expr>,
}

/// How a field's type relates to the scalar `T`.
#[derive(Clone, Copy, PartialEq)]
enum Shape {
    /// `T` itself.
    Scalar,
    /// `Option<T>`.
    Optional,
    /// A type without `T`: shared by every lane, kept as it is in another precision.
    Shared,
    /// Any other type of `T`: it packs and casts itself.
    Other,
}

fn mentions(tokens: Tokens, name: &Ident) -> bool {
    tokens.into_iter().any(|t| match t {
        TokenTree::Ident(i) => i == *name,
        TokenTree::Group(g) => mentions(g.stream(), name),
        _ => false,
    })
}

fn substitute(tokens: Tokens, name: &Ident, with: &Ident) -> Tokens {
    tokens
        .into_iter()
        .map(|t| match t {
            TokenTree::Ident(i) if i == *name => TokenTree::Ident(with.clone()),
            TokenTree::Group(g) => {
                let mut n =
                    proc_macro2::Group::new(g.delimiter(), substitute(g.stream(), name, with));
                n.set_span(g.span());
                TokenTree::Group(n)
            }
            t => t,
        })
        .collect()
}

fn shape(ty: &Type, t: &Ident) -> Shape {
    let tokens = ty.to_token_stream();
    let text: Vec<String> = tokens.clone().into_iter().map(|t| t.to_string()).collect();
    if text.len() == 1 && *t == text[0] {
        return Shape::Scalar;
    }
    if text.len() == 4 && text[0] == "Option" && *t == text[2] {
        return Shape::Optional;
    }
    if mentions(tokens, t) {
        Shape::Other
    } else {
        Shape::Shared
    }
}

/// The doc comment's lines, trimmed and joined by spaces.
fn doc_of(attrs: &[syn::Attribute]) -> String {
    let mut lines = Vec::new();
    for a in attrs {
        if let syn::Meta::NameValue(nv) = &a.meta
            && nv.path.is_ident("doc")
            && let Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
        {
            let line = s.value();
            let line = line.trim();
            if !line.is_empty() {
                lines.push(line.to_string());
            }
        }
    }
    lines.join(" ")
}

fn field_spec(attrs: &[syn::Attribute]) -> syn::Result<Option<FieldSpec>> {
    let mut spec = None;
    for a in attrs.iter().filter(|a| a.path().is_ident("law")) {
        let s = spec.get_or_insert_with(FieldSpec::default);
        a.parse_nested_meta(|m| {
            let value = |m: &syn::meta::ParseNestedMeta<'_>| -> syn::Result<Option<Expr>> {
                if m.input.peek(syn::Token![=]) {
                    Ok(Some(m.value()?.parse()?))
                } else {
                    Ok(None)
                }
            };
            if m.path.is_ident("model") {
                s.model = true;
            } else if m.path.is_ident("param") {
                s.param = Some(value(&m)?.unwrap_or(Expr::Verbatim(Tokens::new())));
            } else if m.path.is_ident("state") {
                s.state = Some(value(&m)?.unwrap_or(Expr::Verbatim(Tokens::new())));
            } else if m.path.is_ident("default") {
                s.default = Some(m.value()?.parse()?);
            } else if m.path.is_ident("rule") {
                s.rule = Some(m.value()?.parse()?);
            } else if m.path.is_ident("kind") {
                s.kind = Some(m.value()?.parse()?);
            } else if m.path.is_ident("doc") {
                s.doc = Some(m.value()?.parse()?);
            } else {
                return Err(m.error("expected model, param, state, default, rule, kind or doc"));
            }
            Ok(())
        })?;
    }
    Ok(spec)
}

/// The struct's `#[law(name = …, class = …, label = …, summary = …, check = …)]`.
#[derive(Default)]
struct LawSpec {
    name: Option<Expr>,
    class: Option<Expr>,
    label: Option<Expr>,
    summary: Option<Expr>,
    check: Option<Path>,
}

fn law_spec(attrs: &[syn::Attribute]) -> syn::Result<LawSpec> {
    let mut s = LawSpec::default();
    for a in attrs.iter().filter(|a| a.path().is_ident("law")) {
        a.parse_nested_meta(|m| {
            let input: ParseStream<'_> = m.value()?;
            if m.path.is_ident("name") {
                s.name = Some(input.parse()?);
            } else if m.path.is_ident("class") {
                s.class = Some(input.parse()?);
            } else if m.path.is_ident("label") {
                s.label = Some(input.parse()?);
            } else if m.path.is_ident("summary") {
                s.summary = Some(input.parse()?);
            } else if m.path.is_ident("check") {
                s.check = Some(input.parse()?);
            } else {
                return Err(m.error("expected name, class, label, summary or check"));
            }
            Ok(())
        })?;
    }
    Ok(s)
}

/// Writes a law's lanes, precision, accessors and `ControlLaw` from its declarations
/// (the crate documentation).
#[proc_macro_derive(Law, attributes(law))]
pub fn derive_law(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    match expand(&input) {
        Ok(t) => t.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

#[allow(clippy::too_many_lines)]
fn expand(input: &DeriveInput) -> syn::Result<Tokens> {
    let err = |msg: &str| syn::Error::new_spanned(&input.ident, msg);
    let Data::Struct(data) = &input.data else {
        return Err(err("a law is a struct"));
    };
    let Fields::Named(named) = &data.fields else {
        return Err(err("a law has named fields"));
    };
    let ty = &input.ident;
    let mut params = input.generics.type_params();
    let t = params
        .next()
        .ok_or_else(|| err("a law is generic over its scalar T"))?
        .ident
        .clone();
    // The other generic parameters (a law generic over its attitude error), with their bounds.
    let rest: Vec<&GenericParam> = input
        .generics
        .params
        .iter()
        .filter(|p| !matches!(p, GenericParam::Type(tp) if tp.ident == t))
        .collect();
    let rest_names: Vec<Tokens> = rest
        .iter()
        .map(|p| match p {
            GenericParam::Type(tp) => tp.ident.to_token_stream(),
            GenericParam::Lifetime(l) => l.lifetime.to_token_stream(),
            GenericParam::Const(c) => c.ident.to_token_stream(),
        })
        .collect();
    let spec = law_spec(&input.attrs)?;
    let need = |e: &Option<Expr>, what: &str| {
        e.clone()
            .ok_or_else(|| err(&format!("#[law({what} = …)] is missing")))
    };
    let (name, class, label, summary) = (
        need(&spec.name, "name")?,
        need(&spec.class, "class")?,
        need(&spec.label, "label")?,
        need(&spec.summary, "summary")?,
    );

    let w = Ident::new("W", Span::call_site());
    let u = Ident::new("U", Span::call_site());
    let mut shared_checks = Vec::new();
    let mut packs = Vec::new();
    let mut casts = Vec::new();
    let mut getters = Vec::new();
    let mut param_list = Vec::new();
    let mut reads = Vec::new();
    let mut visits = Vec::new();
    let mut state_visits = Vec::new();
    let mut state_sets = Vec::new();
    let mut model = None;

    for f in &named.named {
        let ident = f.ident.as_ref().expect("named fields");
        let fty = &f.ty;
        let sh = shape(fty, &t);
        match sh {
            Shape::Scalar => {
                packs.push(quote! { #ident: crate::lanes::gather(|i| lanes[i].#ident) });
                casts.push(quote! { #ident: crate::precision::round(self.#ident) });
            }
            Shape::Optional => {
                shared_checks.push(quote! { l.#ident.is_some() == first.#ident.is_some() });
                packs.push(quote! {
                    #ident: first.#ident.map(|_| crate::lanes::gather(|i| {
                        lanes[i].#ident.unwrap_or(nalgebra::zero())
                    }))
                });
                casts.push(quote! { #ident: self.#ident.map(crate::precision::round) });
            }
            Shape::Shared => {
                shared_checks.push(quote! { l.#ident == first.#ident });
                packs.push(quote! { #ident: first.#ident });
                casts.push(quote! { #ident: self.#ident });
            }
            Shape::Other => {
                let wide = substitute(fty.to_token_stream(), &t, &w);
                packs.push(quote! {
                    #ident: <#wide as crate::lanes::Packed>::from_lanes(
                        &crate::lanes::field::<#w, _, _>(lanes, |l| l.#ident)?,
                    )?
                });
                casts.push(quote! { #ident: crate::precision::Cast::cast(&self.#ident) });
            }
        }
        let Some(fs) = field_spec(&f.attrs)? else {
            continue;
        };
        let doc = doc_of(&f.attrs);
        let getter_doc = if doc.is_empty() {
            format!("`{ident}`.")
        } else {
            doc.clone()
        };
        if matches!(sh, Shape::Other) {
            getters.push(quote! {
                #[doc = #getter_doc]
                #[must_use]
                pub fn #ident(&self) -> &#fty { &self.#ident }
            });
        } else {
            getters.push(quote! {
                #[doc = #getter_doc]
                #[must_use]
                pub fn #ident(&self) -> #fty { self.#ident }
            });
        }
        if fs.model {
            if model.is_some() {
                return Err(syn::Error::new_spanned(ident, "a law has one model"));
            }
            model = Some(ident.clone());
        }
        let api_name = |e: &Expr| -> Tokens {
            if matches!(e, Expr::Verbatim(v) if v.is_empty()) {
                LitStr::new(&ident.to_string(), ident.span()).to_token_stream()
            } else {
                e.to_token_stream()
            }
        };
        if let Some(p) = &fs.param {
            let pname = api_name(p);
            let kind = match &fs.kind {
                Some(k) => quote! { crate::controllers::params::Kind::#k },
                None => quote! { <#fty as crate::controllers::params::Field<#t>>::KIND },
            };
            let default = fs
                .default
                .as_ref()
                .map_or_else(|| quote! { "None" }, ToTokens::to_token_stream);
            let pdoc = match &fs.doc {
                Some(d) => d.to_token_stream(),
                None if !doc.is_empty() => quote! { #doc },
                None => {
                    return Err(syn::Error::new_spanned(
                        ident,
                        "a parameter needs a doc comment",
                    ));
                }
            };
            param_list.push(quote! {
                crate::controllers::params::Param { name: #pname, kind: #kind, default: #default, doc: #pdoc }
            });
            let ruled = match &fs.rule {
                Some(r) => quote! { #r(v, #pname)? },
                None => quote! { v },
            };
            reads.push(quote! {
                if let Some(v) = args.value(#pname) {
                    let v = crate::controllers::params::Field::<#t>::with_value(&law.#ident, v, #pname)?;
                    law.#ident = #ruled;
                }
            });
            visits.push(quote! {
                if let Some(v) = crate::controllers::params::Field::<#t>::value(&self.#ident) {
                    visit(#pname, v);
                }
            });
        }
        if let Some(s) = &fs.state {
            let sname = api_name(s);
            let ruled = match &fs.rule {
                Some(r) => quote! { #r(self, v, #sname)? },
                None => quote! { v },
            };
            if sh == Shape::Optional {
                // A state that may be unset reports NaN for "none", and takes it back.
                state_visits.push(quote! {
                    visit(#sname, crate::controllers::Value::Scalar(
                        self.#ident.unwrap_or(nalgebra::zero::<#t>() / nalgebra::zero::<#t>()),
                    ));
                });
                state_sets.push(quote! {
                    #sname => {
                        let v = crate::controllers::params::optional_state(value, #sname)?;
                        self.#ident = match v { Some(v) => Some(#ruled), None => None };
                        Ok(())
                    }
                });
            } else {
                state_visits.push(quote! {
                    if let Some(v) = crate::controllers::params::Field::<#t>::value(&self.#ident) {
                        visit(#sname, v);
                    }
                });
                state_sets.push(quote! {
                    #sname => {
                        let v = crate::controllers::params::Field::<#t>::with_value(&self.#ident, value, #sname)?;
                        self.#ident = #ruled;
                        Ok(())
                    }
                });
            }
        }
    }
    let model = model.ok_or_else(|| err("a law needs a #[law(model)] field"))?;
    let check = spec
        .check
        .as_ref()
        .map_or_else(|| quote! { Ok(law) }, |c| quote! { #c(law) });

    let scalar_bounds = quote! { #t: nalgebra::SimdRealField + Copy };
    let real_bounds = quote! { #t: nalgebra::RealField + Copy };
    let rest_tokens = quote! { #(#rest,)* };
    let ty_t = quote! { #ty<#t, #(#rest_names),*> };
    let ty_w = quote! { #ty<#w, #(#rest_names),*> };
    let ty_u = quote! { #ty<#u, #(#rest_names),*> };
    let ty_lane = quote! { #ty<#w::Element, #(#rest_names),*> };
    let setter = if state_sets.is_empty() {
        quote! {}
    } else {
        quote! {
            fn set_state(
                &mut self,
                name: &str,
                value: crate::controllers::Value<#t>,
            ) -> Result<(), crate::error::ParamError> {
                match name {
                    #(#state_sets)*
                    _ => Err(crate::error::ParamError::new("state", crate::error::Rule::Unknown)),
                }
            }
        }
    };
    let unused_lanes = if shared_checks.is_empty() {
        quote! { let _ = first; }
    } else {
        quote! {}
    };

    Ok(quote! {
        impl<#scalar_bounds, #rest_tokens> #ty_t {
            #(#getters)*
        }

        impl<#w: nalgebra::SimdRealField + Copy, #rest_tokens> crate::lanes::Packed for #ty_w
        where
            #w::Element: nalgebra::RealField + Copy,
        {
            type Lane = #ty_lane;

            fn from_lanes(lanes: &[#ty_lane]) -> Option<Self> {
                let first = lanes
                    .first()
                    .filter(|_| lanes.len() == <#w as nalgebra::SimdValue>::LANES)?;
                #unused_lanes
                if !lanes.iter().all(|l| true #(&& #shared_checks)*) {
                    return None;
                }
                Some(Self { #(#packs,)* })
            }
        }

        impl<#real_bounds, #rest_tokens> crate::precision::Cast for #ty_t {
            type In<#u: nalgebra::RealField + Copy> = #ty_u;

            fn cast<#u: nalgebra::RealField + Copy>(&self) -> #ty_u {
                #ty { #(#casts,)* }
            }
        }

        impl<#real_bounds, #rest_tokens> crate::controllers::ControlLaw<#t> for #ty_t {
            const NAME: &'static str = #name;
            const LABEL: &'static str = #label;
            const CLASS: &'static str = #class;
            const SUMMARY: &'static str = #summary;
            const PARAMS: &'static [crate::controllers::params::Param] = &[#(#param_list),*];

            fn from_params(
                inertia: crate::inertia::Inertia<#t>,
                args: &crate::controllers::params::Args<'_, #t>,
            ) -> Result<Self, crate::error::ParamError> {
                #[allow(unused_mut)]
                let mut law = Self::table1(inertia);
                #(#reads)*
                #check
            }

            fn table1(inertia: crate::inertia::Inertia<#t>) -> Self {
                Self::table1(inertia)
            }

            fn inertia(&self) -> &crate::inertia::Inertia<#t> {
                crate::controllers::params::Model::inertia(&self.#model)
            }

            fn with_inertia(&self, inertia: crate::inertia::Inertia<#t>) -> Self {
                Self {
                    #model: crate::controllers::params::Model::with_inertia(&self.#model, inertia),
                    ..*self
                }
            }

            type Lanes<#w: nalgebra::SimdRealField<Element = #t> + Copy> = #ty_w;

            fn lanes<#w: nalgebra::SimdRealField<Element = #t> + Copy>(lanes: &[Self]) -> Option<#ty_w> {
                <#ty_w as crate::lanes::Packed>::from_lanes(lanes)
            }

            fn visit_params(
                &self,
                visit: &mut dyn FnMut(&'static str, crate::controllers::Value<#t>),
            ) {
                #(#visits)*
            }

            fn visit_state(
                &self,
                visit: &mut dyn FnMut(&'static str, crate::controllers::Value<#t>),
            ) {
                #(#state_visits)*
                let _ = visit;
            }

            #setter
        }
    })
}
