//! The chain read backwards, for the spherical wrist at the start: when axes 1, 2, 3 meet in one
//! point, the reversed arm (tool to base) has its last three axes meeting and is solved by
//! Pieper's method (Pieper 1968); the generated solver inverts the target, solves the reversed
//! arm and maps the joints back.
//!
//! With `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)` (standard DH),
//! `A_i⁻¹ = Rx(−α_i)·Tx(−a_i)·Tz(−d_i)·Rz(−θ_i)`; regrouping (`Tz` commutes with `Rz`, `Tx`
//! with `Rx`), `T⁻¹ = T_tool⁻¹·A_6⁻¹⋯A_1⁻¹·B⁻¹ = B′·A′_1⋯A′_6·T′_tool` with
//!
//! * `A′_k = DH(θ′ = −θ_{7−k}, d′ = −d_{7−k}, a′ = −a_{6−k}, α′ = −α_{6−k})` (`a_0 = α_0 = 0`),
//!   so `q′_k = −q_{7−k}`, `θ⁰′_k = −θ⁰_{7−k}` and the limits are negated and swapped;
//! * `B′ = T_tool⁻¹·Tx(−a_6)·Rx(−α_6)` and `T′_tool = B⁻¹`.

use crate::dh::{dh_transform, DhJoint, DhModel, JointKind};
use crate::literal::lit;
use proc_macro2::TokenStream;
use quote::quote;

/// The reversed arm of a chain (see the module docs); joint k of the result is joint n+1−k of
/// `m`, turning the other way.
pub fn reverse(m: &DhModel) -> DhModel {
    let n = m.joints.len();
    let j = &m.joints;
    let joints = (0..n)
        .map(|k| {
            let orig = &j[n - 1 - k];
            // a′_k, α′_k come from the row before the original joint (none for the last).
            let (a, alpha) = if k + 1 < n {
                (-j[n - 2 - k].a, -j[n - 2 - k].alpha)
            } else {
                (0.0, 0.0)
            };
            DhJoint {
                name: orig.name.clone(),
                kind: orig.kind,
                theta: -orig.theta,
                d: -orig.d,
                a,
                alpha,
                limits: orig.limits.map(|(lo, hi)| (-hi, -lo)),
                // Rows with a residual K_i get no analytic IK (see `super::generate`).
                post: None,
                mimic: None,
            }
        })
        .collect();
    let last = &j[n - 1];
    DhModel {
        name: format!("{} (reversed)", m.name),
        joints,
        base: m.tool.inverse() * dh_transform(0.0, 0.0, -last.a, -last.alpha),
        tool: m.base.inverse(),
    }
}

/// `q′` of the reversed arm from `q` (and back: the map is its own inverse).
pub fn reverse_q(q: &[f64]) -> Vec<f64> {
    q.iter().rev().map(|v| -v).collect()
}

/// The doc line of `HAS_ANALYTIC_IK` and the items of the wrist-at-the-start solver: the
/// reversed arm's Pieper constants (`IK_PARAMS`), its joints (`IK_REVERSED_JOINTS`) and `ik_all`;
/// `Err` says why the reversed arm has no Pieper solver.
pub fn wrist_start(m: &DhModel) -> Result<(String, TokenStream), String> {
    let r = reverse(m);
    let p = super::pieper(&r).map_err(|e| format!("the reversed arm (tool to base): {e}"))?;
    let how = p.case.explanation();
    let doc = format!(
        "Analytic IK is generated: the axes of joints 1, 2, 3 meet in one point (spherical \
         wrist at the start); the chain read backwards (joint k′ = joint 7 − k, q′ = −q) meets \
         Pieper's condition and is solved for the inverted target (reversed arm: {how}); up to \
         8 solutions from [`Self::ik_all`]."
    );
    let params = super::pieper_params_tokens(&p);
    let joints = joints_const(&r);
    let items = quote! {
        #params

        #joints

        /// All IK solutions for the world tool pose `target` (at most 8): inside the
        /// joint limits (revolute angles shifted by 2π when that fits; the shift
        /// nearest to the seed), sorted by joint-space distance to `seed` when given.
        /// Singular poses give finite solutions (free angles from the seed, else 0);
        /// an unreachable pose gives an empty list.
        #[inline]
        pub fn ik_all(
            target: &::ta40_model::nalgebra::Isometry3<f64>,
            seed: ::core::option::Option<&[f64; 6]>,
        ) -> ::ta40_model::ik::Solutions<[f64; 6]> {
            ::ta40_model::__private::reversed_pieper_solve(
                &Self::IK_PARAMS,
                &Self::IK_REVERSED_JOINTS,
                target,
                seed,
            )
        }
    };
    Ok((doc, items))
}

/// The `IK_REVERSED_JOINTS` const of a reversed arm `r` (joint names, kinds, limits).
pub fn joints_const(r: &DhModel) -> TokenStream {
    let n = r.joints.len();
    let joints = r.joints.iter().map(|j| {
        let name = &j.name;
        let kind = match j.kind {
            JointKind::Revolute => quote!(Revolute),
            JointKind::Prismatic => quote!(Prismatic),
        };
        let limits = match j.limits {
            Some((lo, hi)) => {
                let (lo, hi) = (lit(lo), lit(hi));
                quote!(::core::option::Option::Some((#lo, #hi)))
            }
            None => quote!(::core::option::Option::None),
        };
        quote!(::ta40_model::JointSpec {
            name: #name,
            kind: ::ta40_model::JointKind::#kind,
            limits: #limits,
        })
    });
    quote! {
        /// The reversed arm's joints (joint k′ is joint 7 − k turning the other way: limits
        /// negated and swapped), for the solver of the chain read backwards.
        pub const IK_REVERSED_JOINTS: [::ta40_model::JointSpec; #n] = [#(#joints),*];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    /// The reversed arm's FK at `q′` is the inverse of the arm's at `q`, with a base and a tool.
    #[test]
    fn reversed_fk_is_the_inverse() {
        let mut m = DhModel {
            name: "t".into(),
            joints: Vec::new(),
            base: Isometry3::from_parts(
                Translation3::new(0.1, -0.2, 0.3),
                UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            ),
            tool: Isometry3::from_parts(
                Translation3::new(0.01, 0.02, 0.13),
                UnitQuaternion::from_euler_angles(-0.3, 0.5, 0.1),
            ),
        };
        let rows = [
            (0.1, 0.3, 0.05, 1.2),
            (-0.4, 0.0, 0.4, -0.3),
            (0.2, 0.1, 0.02, std::f64::consts::FRAC_PI_2),
            (0.0, 0.35, 0.0, -1.1),
            (0.5, -0.02, 0.03, 0.7),
            (0.0, 0.1, 0.04, 0.2),
        ];
        for (i, &(theta, d, a, alpha)) in rows.iter().enumerate() {
            m.joints.push(DhJoint {
                name: format!("j{i}"),
                kind: crate::dh::JointKind::Revolute,
                theta,
                d,
                a,
                alpha,
                limits: Some((-1.0 - i as f64 * 0.1, 2.0)),
                post: None,
                mimic: None,
            });
        }
        let r = reverse(&m);
        assert_eq!(r.joints[0].limits, Some((-2.0, 1.5)));
        assert_eq!(r.joints[5].name, "j0");
        for k in 0..20 {
            let q = m.sample_q(k);
            let t = m.fk(&q);
            let tr = r.fk(&reverse_q(&q));
            let e = (t * tr).to_homogeneous() - nalgebra::Matrix4::identity();
            assert!(e.abs().max() < 1e-14, "{e}");
            assert_eq!(reverse_q(&reverse_q(&q)), q);
        }
    }
}
