//! The constants of the 1D-search IK (IK-Geo's 1D search, Elias & Wen 2022) for 6R arms that
//! are not solved in closed form but have axes 4 and 5 intersecting (`a4 = 0`) — the offset
//! wrist — or, read backwards ([`super::reversed`]), axes 2 and 3 intersecting (`a2 = 0`).
//! The runtime solver is `ta40_model`'s `search1d`; the position sub-problem of joints 1–3 is
//! Pieper's, so its constants are [`PieperParams`] decided as for a spherical wrist.

use super::family::{relations, REL_LENGTH_TOL};
use super::reversed::reverse;
use crate::dh::DhModel;
use crate::literal::exact_cos_sin;
use proc_macro2::TokenStream;
use quote::quote;
use ta40_core::pieper::PieperParams;
use ta40_core::Search1dParams;

/// θ6 samples over one turn. The search refines adaptively where roots hide between samples
/// (branch births and ends walked to the edge, local minima of |e| searched, fast-moving
/// branches followed over halved intervals; ta40_model's search1d), so the grid only needs to
/// separate the branches: at 10,000 offset-wrist configurations (tests/tests/ik/search.rs)
/// 256 samples find 99.95 % (128: 99.92 %, and a continuous6 miss at σ_min 1.2e-2; 512 without
/// the adaptive refinement: 99.79 %).
pub const SAMPLES: usize = 256;

/// The search constants of an arm whose axes 4 and 5 intersect; `Err` says why not.
pub fn params(m: &DhModel) -> Result<Search1dParams, String> {
    if m.is_coupled() {
        return Err("coupled (`<mimic>`) joints".into());
    }
    if m.dof() != 6 {
        return Err(format!("{} joints", m.dof()));
    }
    let r = relations(m);
    if !r.meet[3] {
        return Err("axes 4 and 5 do not intersect".into());
    }
    // Pieper's constants of the position sub-problem: rows 1–4 are the arm's; the wrist rows
    // are set aside for the test (axes 5 and 6 need not meet) and restored after.
    let mut pm = m.clone();
    pm.joints[4].a = 0.0;
    pm.joints[4].d = 0.0;
    pm.joints[4].alpha = std::f64::consts::FRAC_PI_2;
    let mut arm: PieperParams = super::pieper(&pm)?;
    let j = &m.joints;
    let l = super::family::characteristic_length(m);
    let snap = |v: f64| {
        if v.abs() <= REL_LENGTH_TOL * l * 1e-3 {
            0.0
        } else {
            v
        }
    };
    let (ca5, sa5) = exact_cos_sin(j[4].alpha);
    arm.a[4] = snap(j[4].a);
    arm.d[4] = snap(j[4].d);
    arm.ca[4] = ca5;
    arm.sa[4] = sa5;
    arm.a[3] = 0.0;
    arm.orthogonal_wrist = false;
    arm.wrist_in_6 = [0.0; 3];
    let (a5, d5) = (arm.a[4], arm.d[4]);
    Ok(Search1dParams {
        arm,
        wrist_in_5: [-a5, -sa5 * d5, -ca5 * d5],
        samples: SAMPLES,
    })
}

/// The doc line and items (`IK_PARAMS`, `ik_all`, and for the reversed arm
/// `IK_REVERSED_JOINTS`) of the 1D-search solver; `Err` when neither the arm nor its reverse
/// has axes 4 and 5 intersecting with a solvable position sub-problem.
pub fn solver(m: &DhModel) -> Result<(String, TokenStream), String> {
    let direct = params(m);
    let (p, reversed) = match direct {
        Ok(p) => (p, None),
        Err(e1) => {
            let r = reverse(m);
            match params(&r) {
                Ok(p) => (p, Some(r)),
                Err(e2) => {
                    return Err(format!(
                        "no 1D-search solver: the arm: {e1}; read backwards: {e2}"
                    ))
                }
            }
        }
    };
    let arm = super::pieper_params_value(&p.arm);
    let w5 = super::arr(&p.wrist_in_5);
    let n = p.samples;
    let (doc, call) = match &reversed {
        None => (
            format!(
                "Analytic IK is generated (1D search): axes 4 and 5 intersect and axis 6 \
                 misses that point, so θ6 is searched over one turn ({n} samples, each sign \
                 change refined) with joints 1–3 from Pieper's position sub-problem and θ4, θ5 \
                 in closed form (IK-Geo's 1D search); up to 8 solutions from [`Self::ik_all`]."
            ),
            quote!(::ta40_model::__private::search1d_solve(
                &Self::IK_PARAMS,
                &Self::JOINTS,
                target,
                seed
            )),
        ),
        Some(_) => (
            format!(
                "Analytic IK is generated (1D search on the chain read backwards): axes 2 and 3 \
                 intersect, so the reversed arm (joint k′ = joint 7 − k, q′ = −q) has axes 4′ and \
                 5′ intersecting; θ1 is searched over one turn ({n} samples) with the reversed \
                 arm's joints 1′–3′ from Pieper's position sub-problem (IK-Geo's 1D search); up \
                 to 8 solutions from [`Self::ik_all`]."
            ),
            quote!(::ta40_model::__private::search1d_reversed_solve(
                &Self::IK_PARAMS,
                &Self::IK_REVERSED_JOINTS,
                target,
                seed
            )),
        ),
    };
    let rev_joints = reversed
        .as_ref()
        .map(super::reversed::joints_const)
        .unwrap_or_default();
    let items = quote! {
        /// Constants of the generated 1D-search IK (DH of joints 1–6, `B⁻¹`, `T_tool⁻¹`,
        /// Pieper's case of the position sub-problem, the axis-4/5 intersection in frame 5).
        pub const IK_PARAMS: ::ta40_model::__private::Search1dParams =
            ::ta40_model::__private::Search1dParams {
                arm: #arm,
                wrist_in_5: #w5,
                samples: #n,
            };

        #rev_joints

        /// All IK solutions for the world tool pose `target` found by the 1D search (at most
        /// 8), each checked on the full pose: inside the joint limits (revolute angles
        /// shifted by 2π when that fits; the shift nearest to the seed), sorted by
        /// joint-space distance to `seed` when given; an unreachable pose gives an empty
        /// list. Roots where two branches merge (singular configurations) may be missed.
        #[inline]
        pub fn ik_all(
            target: &::ta40_model::nalgebra::Isometry3<f64>,
            seed: ::core::option::Option<&[f64; 6]>,
        ) -> ::ta40_model::ik::Solutions<[f64; 6]> {
            #call
        }
    };
    Ok((doc, items))
}
