//! The items of the general-6R solver (no special consecutive axes): `ta40_model`'s
//! `ik::general6r` (Raghavan–Roth elimination as Manocha & Canny 1994 compute it, IEEE T-RA
//! 10(5)). Its target-free part — the left side's 14×27 coefficients, fitted by interpolation
//! over 27 evaluations of `T_3 T_4 T_5` — is built on the first call and kept in a `static`
//! `OnceLock` of the generated (non-generic) impl, so each arm has its own.

use crate::dh::{DhModel, JointKind};
use proc_macro2::TokenStream;
use quote::quote;

/// The doc line of `HAS_ANALYTIC_IK` and the `ik_all` item; `Err` says why the arm does not
/// fit the solver (it needs six independent revolute joints).
pub fn solver(m: &DhModel) -> Result<(String, TokenStream), String> {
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
    let doc = "Analytic IK is generated (general 6R, complete): no two consecutive axes are \
               parallel or intersect, so all solutions (up to 16) come from Raghavan–Roth \
               elimination as Manocha & Canny (1994) compute it — 14 loop equations free of θ6, \
               θ1 and θ2 eliminated by a left null space, the degree-24 determinant in \
               tan(θ3/2) solved as a 24×24 companion eigenproblem — each root completed, \
               polished by Newton steps and checked on the full FK; up to 16 solutions from \
               [`Self::ik_all`]."
        .to_string();
    let items = quote! {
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
            match SOLVER.get_or_init(|| ::ta40_model::ik::general6r::General6r::new::<Self>().ok()) {
                ::core::option::Option::Some(g) => g.solve(target, seed),
                ::core::option::Option::None => ::ta40_model::ik::Solutions::new(),
            }
        }
    };
    Ok((doc, items))
}
