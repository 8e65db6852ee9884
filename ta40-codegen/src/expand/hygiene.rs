//! The emitted code's locals cannot collide with the user's items.
//!
//! The derive's output sits in the user's module, so a user's `const c1` or `static out` turns
//! an emitted `let c1 = …` into a refutable pattern against the constant (E0530) and an emitted
//! `c1` into the constant. `Span::mixed_site()` does not help: it keeps local variables apart,
//! but items (a constant) still resolve at the call site. So every binding the emitted
//! functions make — parameters, `let`, closure, `for` and lowercase `match` / `if let`
//! bindings — is renamed `__name`, with its uses (paths, struct shorthand, macro arguments), by
//! [`prefix_locals`] on the finished output. Item, type, field and method names are untouched:
//! the inherent items the derive adds keep their documented names.

use proc_macro2::{Ident, TokenStream, TokenTree};
use quote::ToTokens;
use std::collections::BTreeSet;
use syn::visit::Visit;
use syn::visit_mut::VisitMut;

/// `tokens` (the derive's whole output) with every local of every function prefixed `__`.
/// Output that does not parse as items is returned unchanged (the compiler then reports it).
pub fn prefix_locals(tokens: TokenStream) -> TokenStream {
    let Ok(mut file) = syn::parse2::<syn::File>(tokens.clone()) else {
        return tokens;
    };
    Functions.visit_file_mut(&mut file);
    file.into_token_stream()
}

/// Finds the outermost functions; each is renamed as a whole (nested items included).
struct Functions;

impl VisitMut for Functions {
    fn visit_impl_item_fn_mut(&mut self, f: &mut syn::ImplItemFn) {
        let mut c = Bindings::default();
        c.visit_impl_item_fn(f);
        Rename(c.names).visit_impl_item_fn_mut(f);
    }

    fn visit_item_fn_mut(&mut self, f: &mut syn::ItemFn) {
        let mut c = Bindings::default();
        c.visit_item_fn(f);
        Rename(c.names).visit_item_fn_mut(f);
    }
}

/// The names a function binds. In a refutable position a bare identifier may be a unit variant
/// or a constant (`None`, `MAX`), so only lowercase ones count there.
#[derive(Default)]
struct Bindings {
    names: BTreeSet<String>,
    refutable: usize,
}

impl Bindings {
    fn irrefutable(&mut self, p: &syn::Pat) {
        let saved = std::mem::replace(&mut self.refutable, 0);
        self.visit_pat(p);
        self.refutable = saved;
    }
}

impl<'a> Visit<'a> for Bindings {
    fn visit_fn_arg(&mut self, a: &'a syn::FnArg) {
        if let syn::FnArg::Typed(t) = a {
            self.irrefutable(&t.pat);
        }
    }

    fn visit_local(&mut self, l: &'a syn::Local) {
        self.irrefutable(&l.pat);
        if let Some(init) = &l.init {
            self.visit_expr(&init.expr);
            if let Some((_, e)) = &init.diverge {
                self.visit_expr(e);
            }
        }
    }

    fn visit_expr_closure(&mut self, c: &'a syn::ExprClosure) {
        for p in &c.inputs {
            self.irrefutable(p);
        }
        self.visit_expr(&c.body);
    }

    fn visit_expr_for_loop(&mut self, f: &'a syn::ExprForLoop) {
        self.irrefutable(&f.pat);
        self.visit_expr(&f.expr);
        self.visit_block(&f.body);
    }

    fn visit_arm(&mut self, a: &'a syn::Arm) {
        self.refutable += 1;
        self.visit_pat(&a.pat);
        self.refutable -= 1;
        if let Some((_, g)) = &a.guard {
            self.visit_expr(g);
        }
        self.visit_expr(&a.body);
    }

    fn visit_expr_let(&mut self, l: &'a syn::ExprLet) {
        self.refutable += 1;
        self.visit_pat(&l.pat);
        self.refutable -= 1;
        self.visit_expr(&l.expr);
    }

    fn visit_pat_ident(&mut self, p: &'a syn::PatIdent) {
        let name = p.ident.to_string();
        let lowercase = name.starts_with(|c: char| c.is_lowercase() || c == '_');
        if (self.refutable == 0 || lowercase) && name != "self" && !name.starts_with("__") {
            self.names.insert(name);
        }
        if let Some((_, sub)) = &p.subpat {
            self.visit_pat(sub);
        }
    }
}

/// Renames the bound names and their uses.
struct Rename(BTreeSet<String>);

impl Rename {
    fn renamed(&self, i: &Ident) -> Option<Ident> {
        self.0
            .contains(&i.to_string())
            .then(|| Ident::new(&format!("__{i}"), i.span()))
    }

    /// A macro's arguments: identifiers that are not a field, method or path segment after
    /// `.` or `::`.
    fn tokens(&self, ts: TokenStream) -> TokenStream {
        let mut out = Vec::new();
        // After `.` (a field or method) or `::` (a path segment) an identifier is not a local.
        let (mut blocked, mut colon) = (false, false);
        for t in ts {
            let (next_blocked, next_colon) = match &t {
                TokenTree::Punct(p) if p.as_char() == '.' => (true, false),
                TokenTree::Punct(p) if p.as_char() == ':' => (colon, true),
                _ => (false, false),
            };
            out.push(match t {
                TokenTree::Ident(i) if !blocked => TokenTree::Ident(self.renamed(&i).unwrap_or(i)),
                TokenTree::Group(g) => {
                    let mut n = proc_macro2::Group::new(g.delimiter(), self.tokens(g.stream()));
                    n.set_span(g.span());
                    TokenTree::Group(n)
                }
                t => t,
            });
            (blocked, colon) = (next_blocked, next_colon);
        }
        out.into_iter().collect()
    }
}

impl VisitMut for Rename {
    fn visit_pat_ident_mut(&mut self, p: &mut syn::PatIdent) {
        if let Some(n) = self.renamed(&p.ident) {
            p.ident = n;
        }
        if let Some((_, sub)) = &mut p.subpat {
            self.visit_pat_mut(sub);
        }
    }

    fn visit_expr_path_mut(&mut self, e: &mut syn::ExprPath) {
        let p = &mut e.path;
        if e.qself.is_none() && p.leading_colon.is_none() && p.segments.len() == 1 {
            let s = &mut p.segments[0];
            if s.arguments.is_none() {
                if let Some(n) = self.renamed(&s.ident) {
                    s.ident = n;
                }
            }
        }
    }

    fn visit_field_value_mut(&mut self, f: &mut syn::FieldValue) {
        let shorthand = f.colon_token.is_none();
        self.visit_expr_mut(&mut f.expr);
        if shorthand
            && f.expr.to_token_stream().to_string() != f.member.to_token_stream().to_string()
        {
            f.colon_token = Some(Default::default());
        }
    }

    fn visit_macro_mut(&mut self, m: &mut syn::Macro) {
        m.tokens = self.tokens(std::mem::take(&mut m.tokens));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn norm(t: TokenStream) -> String {
        t.to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    }

    #[test]
    fn locals_and_their_uses_are_prefixed_items_and_members_are_not() {
        let out = prefix_locals(quote! {
            impl Arm {
                pub fn fk(q: &[f64; 2]) -> P {
                    let (s1, c1) = q[0].sin_cos();
                    let out = P { x: c1, s1 };
                    let f = |t: f64| t * s1;
                    for k in 0..2 { debug_assert!(k < LIMIT, "{}", out.x); }
                    match Self::pick(f(1.0)) { None => out, Some(v) => v.scale(c1) }
                }
            }
        });
        let want = quote! {
            impl Arm {
                pub fn fk(__q: &[f64; 2]) -> P {
                    let (__s1, __c1) = __q[0].sin_cos();
                    let __out = P { x: __c1, s1: __s1 };
                    let __f = |__t: f64| __t * __s1;
                    for __k in 0..2 { debug_assert!(__k < LIMIT, "{}", __out.x); }
                    match Self::pick(__f(1.0)) { None => __out, Some(__v) => __v.scale(__c1) }
                }
            }
        };
        assert_eq!(norm(out), norm(want));
    }
}
