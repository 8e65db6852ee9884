//! A small polynomial algebra over named `f64` locals, used to fold DH constants into
//! straight-line code: exact zeros vanish, exact ±1 factors disappear, constants combine.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// `c + Σ coef · Π factors`, factors being names of `f64` locals in the generated code.
#[derive(Debug, Clone, PartialEq)]
pub struct Lin {
    /// Constant term.
    pub c: f64,
    /// Terms: coefficient times a product of variables.
    pub terms: Vec<(f64, Vec<String>)>,
}

impl Lin {
    /// A constant.
    pub fn constant(c: f64) -> Lin {
        Lin {
            c,
            terms: Vec::new(),
        }
    }
    /// A variable.
    pub fn var(name: &str) -> Lin {
        Lin {
            c: 0.0,
            terms: vec![(1.0, vec![name.to_owned()])],
        }
    }
    /// The value when constant.
    pub fn as_const(&self) -> Option<f64> {
        self.terms.is_empty().then_some(self.c)
    }
    /// Whether identically zero.
    pub fn is_zero(&self) -> bool {
        self.as_const() == Some(0.0)
    }

    /// Sum.
    pub fn add(&self, o: &Lin) -> Lin {
        let mut r = self.clone();
        r.c += o.c;
        for (k, f) in &o.terms {
            r.push_term(*k, f.clone());
        }
        r
    }
    /// Difference.
    pub fn sub(&self, o: &Lin) -> Lin {
        self.add(&o.scale(-1.0))
    }
    /// Times a constant.
    pub fn scale(&self, k: f64) -> Lin {
        if k == 0.0 {
            return Lin::constant(0.0);
        }
        Lin {
            c: self.c * k,
            terms: self.terms.iter().map(|(c, f)| (c * k, f.clone())).collect(),
        }
    }
    /// Product.
    pub fn mul(&self, o: &Lin) -> Lin {
        let mut r = Lin::constant(self.c * o.c);
        if self.c != 0.0 {
            for (k, f) in &o.terms {
                r.push_term(self.c * k, f.clone());
            }
        }
        if o.c != 0.0 {
            for (k, f) in &self.terms {
                r.push_term(o.c * k, f.clone());
            }
        }
        for (k1, f1) in &self.terms {
            for (k2, f2) in &o.terms {
                let mut f = f1.clone();
                f.extend(f2.iter().cloned());
                f.sort();
                r.push_term(k1 * k2, f);
            }
        }
        r
    }

    fn push_term(&mut self, k: f64, f: Vec<String>) {
        if k == 0.0 {
            return;
        }
        if let Some(t) = self.terms.iter_mut().find(|(_, g)| *g == f) {
            t.0 += k;
        } else {
            self.terms.push((k, f));
        }
        self.terms.retain(|(k, _)| *k != 0.0);
    }

    /// True when the value is a constant or `±name`: no local needs to hold it.
    pub fn is_atomic(&self) -> bool {
        self.terms.is_empty()
            || (self.c == 0.0
                && self.terms.len() == 1
                && self.terms[0].1.len() == 1
                && self.terms[0].0.abs() == 1.0)
    }

    /// The expression as tokens (constants folded).
    pub fn to_tokens(&self) -> TokenStream {
        let mut parts: Vec<(bool, TokenStream)> = Vec::new();
        for (k, f) in &self.terms {
            let mut prod = TokenStream::new();
            for (j, n) in f.iter().enumerate() {
                let id = Ident::new(n, Span::call_site());
                if j > 0 {
                    prod.extend(quote!(*));
                }
                prod.extend(quote!(#id));
            }
            let body = if k.abs() == 1.0 {
                prod
            } else {
                let lit = lit(k.abs());
                quote!(#lit * #prod)
            };
            parts.push((*k < 0.0, body));
        }
        if self.c != 0.0 || parts.is_empty() {
            let lit = lit(self.c.abs());
            parts.push((self.c < 0.0, quote!(#lit)));
        }
        let mut out = TokenStream::new();
        for (i, (neg, body)) in parts.into_iter().enumerate() {
            match (i, neg) {
                (0, false) => out.extend(body),
                (0, true) => out.extend(quote!(-#body)),
                (_, false) => out.extend(quote!(+ #body)),
                (_, true) => out.extend(quote!(- #body)),
            }
        }
        out
    }
}

pub use crate::literal::lit;

/// Collects `let` statements and names the locals.
#[derive(Debug, Default)]
pub struct Emitter {
    /// The statements emitted so far.
    pub stmts: Vec<TokenStream>,
    /// Bind all revolute rows' sines and cosines with one `sin_cos_array_fma` call in
    /// `q_lets` (the AVX2 + FMA copy of the FK) instead of one `sin_cos` per row in `dh_step`.
    pub batch_sincos: bool,
    counter: usize,
    prefix: String,
}

impl Emitter {
    /// An emitter whose temporaries start with `prefix`.
    pub fn new(prefix: &str) -> Self {
        Emitter {
            stmts: Vec::new(),
            batch_sincos: false,
            counter: 0,
            prefix: prefix.to_owned(),
        }
    }

    /// A fresh local name.
    pub fn fresh(&mut self, hint: &str) -> String {
        self.counter += 1;
        format!("{}{}_{}", self.prefix, hint, self.counter)
    }

    /// Binds a non-atomic value to a local and returns the local; atomic values pass through.
    pub fn bind(&mut self, v: Lin, hint: &str) -> Lin {
        if v.is_atomic() {
            return v;
        }
        let name = self.fresh(hint);
        let id = Ident::new(&name, Span::call_site());
        let e = v.to_tokens();
        self.stmts.push(quote!(let #id: f64 = #e;));
        Lin::var(&name)
    }

    /// Emits a raw statement.
    pub fn push(&mut self, s: TokenStream) {
        self.stmts.push(s);
    }
}
