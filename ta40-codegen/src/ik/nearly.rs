//! Arms with a snapped nearly parallel pair (a row with a residual `K_i`, `crate::convert`):
//! the family's solver is generated for the table without the residuals, where the pair is
//! exactly parallel as the closed forms assume, and the generated `ik_all` polishes each of its
//! solutions by Newton steps on the exact chain (`ta40_model::ik::polish_exact`: `R::fk` with
//! every `K_i`). The residual moves the solutions by about β·reach (2e-13 m on the Kinova
//! j2s6s200), so two or three steps make them exact; the family is never lost to it.

use super::family::reach;
use crate::dh::DhModel;
use crate::literal::lit;
use proc_macro2::{Group, TokenStream, TokenTree};
use quote::quote;

/// The table with every residual `K_i` dropped, or `None` when no row has one.
pub fn snapped(m: &DhModel) -> Option<DhModel> {
    if m.joints.iter().all(|j| j.post.is_none()) {
        return None;
    }
    let mut s = m.clone();
    for j in &mut s.joints {
        j.post = None;
    }
    Some(s)
}

/// The family's items with its `fn ik_all` renamed `ik_snapped`, and an `ik_all` that
/// polishes `ik_snapped`'s solutions on the exact chain of `m`.
pub fn wrap(m: &DhModel, doc: String, items: TokenStream) -> (String, TokenStream) {
    let pairs: Vec<String> = m
        .joints
        .iter()
        .enumerate()
        .filter_map(|(i, j)| {
            let k = j.post?;
            Some(format!(
                "`{}`–`{}` ({:.1e} rad)",
                j.name,
                m.joints.get(i + 1).map_or("", |n| n.name.as_str()),
                k.rotation.angle()
            ))
        })
        .collect();
    let doc = format!(
        "{doc} The axes of joints {} are parallel only to within the angle given (the row \
         carries the residual K_i): the solver runs on the table with them exactly parallel \
         and every solution is polished by Newton steps on the exact chain.",
        pairs.join(", ")
    );
    let r = reach(m);
    let (tol, reach) = (lit(1e-10 * r), lit(r));
    let renamed = rename_fn(items, "ik_all", "ik_snapped");
    let items = quote! {
        #renamed

        /// All IK solutions for the world tool pose `target`: the family's solutions on the
        /// table with the nearly parallel axes taken exactly parallel ([`Self::ik_snapped`]),
        /// each polished by Newton steps on the exact chain (the rows' residuals `K_i`
        /// included) to 1e-10 m per metre of reach, inside the joint limits, sorted by
        /// joint-space distance to `seed` when given; an unreachable pose gives an empty list.
        #[inline]
        pub fn ik_all(
            target: &::ta40_model::nalgebra::Isometry3<f64>,
            seed: ::core::option::Option<&[f64; 6]>,
        ) -> ::ta40_model::ik::Solutions<[f64; 6]> {
            let snapped = Self::ik_snapped(target, seed);
            ::ta40_model::ik::polish_exact::<Self>(&snapped, target, seed, #tol, #reach)
        }
    };
    (doc, items)
}

/// `items` with the function named `from` (the identifier after `fn`) renamed `to`; the
/// family generators all name their solver `ik_all`, and the wrapper needs that name.
fn rename_fn(items: TokenStream, from: &str, to: &str) -> TokenStream {
    let mut after_fn = false;
    items
        .into_iter()
        .map(|t| {
            let out = match t {
                TokenTree::Ident(i) if after_fn && i == from => {
                    TokenTree::Ident(proc_macro2::Ident::new(to, i.span()))
                }
                TokenTree::Group(g) => {
                    let mut n = Group::new(g.delimiter(), rename_fn(g.stream(), from, to));
                    n.set_span(g.span());
                    TokenTree::Group(n)
                }
                other => other,
            };
            after_fn = matches!(&out, TokenTree::Ident(i) if i == "fn");
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_definition_is_renamed() {
        let ts = quote! {
            /// Calls [`Self::ik_all`].
            pub fn ik_all(x: f64) -> f64 { let ik_all = x; ik_all }
        };
        let out = rename_fn(ts, "ik_all", "ik_snapped").to_string();
        assert!(out.contains("fn ik_snapped"), "{out}");
        assert!(out.contains("let ik_all = x"), "{out}");
        assert!(!out.contains("fn ik_all"), "{out}");
    }
}
