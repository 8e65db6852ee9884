//! The items of the general-6R solver (no special consecutive axes): `ta40_model`'s
//! `ik::general6r` (Raghavan–Roth elimination as Manocha & Canny 1994 compute it, IEEE T-RA
//! 10(5)). Its target-free part — the left side's 14×27 coefficients, fitted by interpolation
//! over 27 evaluations of `T_3 T_4 T_5` — is built on the first call and kept in a `static`
//! `OnceLock` of the generated (non-generic) impl, so each arm has its own.

use super::family::relations;
use crate::dh::{DhModel, JointKind};
use proc_macro2::TokenStream;
use quote::quote;

/// Six independent revolute joints, or why not.
fn six_revolute(m: &DhModel) -> Result<(), String> {
    if m.is_coupled() {
        return Err("coupled (`<mimic>`) joints".into());
    }
    if m.dof() != 6
        || m.joints
            .iter()
            .any(|j| !matches!(j.kind, JointKind::Revolute))
    {
        return Err("the general-6R solver needs six revolute joints".into());
    }
    Ok(())
}

/// The doc line of `HAS_ANALYTIC_IK` and the `ik_all` item; `Err` says why the arm does not
/// fit the solver (it needs six independent revolute joints).
pub fn solver(m: &DhModel) -> Result<(String, TokenStream), String> {
    six_revolute(m)?;
    let doc = "Analytic IK is generated (general 6R, complete): no two consecutive axes are \
               parallel or intersect, so all solutions (up to 16) come from Raghavan–Roth \
               elimination as Manocha & Canny (1994) compute it — 14 loop equations free of θ6, \
               θ1 and θ2 eliminated by a left null space, the degree-24 determinant in \
               tan(θ3/2) solved as a 24×24 companion eigenproblem — each root completed, \
               polished by Newton steps and checked on the full FK; up to 16 solutions from \
               [`Self::ik_all`]."
        .to_string();
    Ok((doc, items(false)))
}

/// The `ik_all` item: the elimination on the arm, or on the chain read backwards
/// (`General6r::reversed`).
fn items(reversed: bool) -> TokenStream {
    let ctor = if reversed {
        quote!(reversed)
    } else {
        quote!(new)
    };
    quote! {
        /// All IK solutions for the world tool pose `target` (at most 16, general 6R:
        /// `ta40_model::ik::general6r`), each within 1e-10 of the target on the full FK,
        /// inside the joint limits (revolute angles shifted by 2π when that fits; the
        /// shift nearest to the seed), sorted by joint-space distance to `seed` when
        /// given; an unreachable pose gives an empty list. The target-free coefficients
        /// are computed on the first call.
        pub fn ik_all(
            target: &::ta40_model::nalgebra::Isometry3<f64>,
            seed: ::core::option::Option<&[f64; 6]>,
        ) -> ::ta40_model::ik::Solutions<[f64; 6]> {
            static SOLVER: ::std::sync::OnceLock<
                ::core::option::Option<::ta40_model::ik::general6r::General6r>,
            > = ::std::sync::OnceLock::new();
            match SOLVER.get_or_init(|| ::ta40_model::ik::general6r::General6r::#ctor::<Self>().ok()) {
                ::core::option::Option::Some(g) => g.solve(target, seed),
                ::core::option::Option::None => ::ta40_model::ik::Solutions::new(),
            }
        }
    }
}

/// The elimination for the special families without a dedicated solver (`ThreeParallel` not
/// of the UR type, `TwoParallel` and `TwoIntersecting` without an intersecting pair 4, 5 or
/// 2, 3): Raghavan and Roth's 14 equations keep their form for special geometry, but two
/// arrangements break the elimination, as measured on synthetic arms
/// (tests/tests/ik/fam_general6r.rs: 0 solutions at every pose):
///
/// * a special pair 1, 2 (parallel or intersecting): the right-hand side then depends on θ1,
///   θ2 through fewer monomials (θ1 + θ2 alone when parallel), `Q` is rank deficient and θ1,
///   θ2 cannot be read back;
/// * axes 4, 5, 6 parallel: the direction `l` of axis 6 no longer depends on θ4, θ5 and
///   `det Σ(x3)` vanishes identically.
///
/// So the arm's own chain is used when neither holds, else the chain read backwards (its pair
/// 1′, 2′ is the arm's 5, 6; its axes 4′, 5′, 6′ the arm's 1, 2, 3) when neither holds there.
/// Only the arrangements measured complete are accepted — exactly one special pair, or three
/// parallel axes 2–4 or 3–5 and nothing else — so that no untested combination is called
/// complete; axes 1, 2, 3 parallel fail both ways (`Err`).
pub fn special(m: &DhModel) -> Result<(String, TokenStream), String> {
    six_revolute(m)?;
    let r = relations(m);
    let special: Vec<usize> = (0..5).filter(|&k| r.parallel[k] || r.meet[k]).collect();
    let triple = (0..4).find(|&k| r.parallel[k] && r.parallel[k + 1]);
    let measured = special.len() == 1 || (special.len() == 2 && triple.is_some());
    if !measured {
        return Err(format!(
            "the general-6R elimination was measured complete only for one special pair or              one parallel triple, not for {} special pairs",
            special.len()
        ));
    }
    let pair = |k: usize| r.parallel[k] || r.meet[k];
    let (first3, last3) = (
        r.parallel[0] && r.parallel[1],
        r.parallel[3] && r.parallel[4],
    );
    let forward = !(pair(0) || last3);
    let backward = !(pair(4) || first3);
    let reversed = match (forward, backward) {
        (true, _) => false,
        (false, true) => true,
        (false, false) => {
            return Err(
                "axes 1, 2, 3 (or 4, 5, 6) are parallel: the general-6R elimination \
                        degenerates on the chain and on the chain read backwards (det Σ ≡ 0 \
                        or a rank-deficient Q)"
                    .into(),
            )
        }
    };
    let how = if reversed {
        "on the chain read backwards (joint k′ = joint 7 − k, q′ = −q; the arm's special pair \
         1, 2 would make the elimination's Q rank deficient), mapped back and polished on the \
         arm"
    } else {
        "on the arm's own chain"
    };
    let doc = format!(
        "Analytic IK is generated (complete, measured): no dedicated solver covers this \
         family, and the general-6R Raghavan–Roth elimination as Manocha & Canny (1994) \
         compute it is run {how}; each root is completed, polished by Newton steps and \
         checked on the full FK; up to 16 solutions from [`Self::ik_all`]."
    );
    Ok((doc, items(reversed)))
}
