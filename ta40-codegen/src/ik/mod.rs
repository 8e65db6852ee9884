//! Analytic IK generation: Pieper's condition on the DH table, and the items emitted for it.
//!
//! A description gets an analytic solver when it is a 6R arm with a spherical wrist: the axes of
//! joints 4, 5, 6 (DH z3, z4, z5) meet in one point, i.e. `a4 = a5 = 0` and `d5 = 0` (within
//! [`LENGTH_TOL`]) with `sin α4`, `sin α5` away from 0 (consecutive wrist axes not parallel).
//! The emitted `const IK_PARAMS` holds the DH constants (exact 0/±1 for multiples of 90°),
//! `B⁻¹`, `T_tool⁻¹`, the wrist centre in frame 6 and Pieper's case, decided here; the generated
//! `ik_all` passes it to the inlined runtime solver (`ta40_model`'s Pieper solver), so every
//! constant folds at compile time. Other descriptions get `HAS_ANALYTIC_IK = false` and docs
//! that say why.

use crate::dh::{DhModel, JointKind};
use crate::expand::frames::exact_cos_sin;
use crate::expand::symbolic::lit;
use nalgebra::Isometry3;
use proc_macro2::TokenStream;
use quote::quote;
use ta40_core::pieper::{PieperCase, PieperParams, Rigid};

/// Lengths below this (m) count as zero in Pieper's test.
pub const LENGTH_TOL: f64 = 1e-9;
/// `|sin α|` below this counts as zero (parallel consecutive axes).
pub const SIN_TOL: f64 = 1e-9;

fn snap(v: f64) -> f64 {
    if v.abs() <= LENGTH_TOL * 1e-3 {
        0.0
    } else {
        v
    }
}

/// Pieper's test and the solver's constants; `Err` says in words why there is no analytic solver.
pub fn pieper(m: &DhModel) -> Result<PieperParams, String> {
    if m.dof() != 6 {
        return Err(format!(
            "{} joints (the analytic solver is for six)",
            m.dof()
        ));
    }
    let prismatic = m.joints.iter().find(|j| match j.kind {
        JointKind::Revolute => false,
        JointKind::Prismatic => true,
    });
    if let Some(j) = prismatic {
        return Err(format!(
            "joint `{}` is prismatic (the analytic solver is for six revolute joints)",
            j.name
        ));
    }
    let j = &m.joints;
    let scale = j
        .iter()
        .map(|j| j.a.abs().max(j.d.abs()))
        .fold(1.0f64, f64::max);
    let tol = LENGTH_TOL * scale;
    let mut why = Vec::new();
    if j[3].a.abs() > tol {
        why.push(format!("a4 = {} m ≠ 0", j[3].a));
    }
    if j[4].a.abs() > tol {
        why.push(format!("a5 = {} m ≠ 0", j[4].a));
    }
    if j[4].d.abs() > tol {
        why.push(format!("d5 = {} m ≠ 0", j[4].d));
    }
    let cs: Vec<(f64, f64)> = j.iter().map(|j| exact_cos_sin(j.alpha)).collect();
    for (k, name) in [(3, "α4"), (4, "α5")] {
        if cs[k].1.abs() <= SIN_TOL {
            why.push(format!("sin {name} = 0 (parallel wrist axes)"));
        }
    }
    if !why.is_empty() {
        return Err(format!(
            "no spherical wrist: the axes of joints 4, 5, 6 do not meet in one point ({})",
            why.join(", ")
        ));
    }
    let a1_zero = j[0].a.abs() <= tol;
    let s1_zero = cs[0].1.abs() <= SIN_TOL;
    let case = match (a1_zero, s1_zero) {
        (true, true) => {
            return Err("axes 1 and 2 coincide (a1 = 0 and sin α1 = 0)".to_string());
        }
        (true, false) => PieperCase::A1Zero,
        (false, true) => PieperCase::SinAlpha1Zero,
        (false, false) => PieperCase::General,
    };
    let scale_sum = j
        .iter()
        .map(|j| j.a.abs() + j.d.abs())
        .sum::<f64>()
        .max(1.0);
    let mut p = PieperParams {
        case,
        theta0: [0.0; 6],
        d: [0.0; 6],
        a: [0.0; 6],
        ca: [0.0; 6],
        sa: [0.0; 6],
        orthogonal_wrist: cs[3].0 == 0.0 && cs[4].0 == 0.0,
        base_inv: snapped_rigid(&m.base.inverse()),
        base_identity: is_identity(&m.base),
        tool_inv: snapped_rigid(&m.tool.inverse()),
        tool_identity: is_identity(&m.tool),
        wrist_in_6: [0.0; 3],
        tolerance: 1e-10 * scale_sum,
    };
    for i in 0..6 {
        p.theta0[i] = j[i].theta;
        p.d[i] = snap(j[i].d);
        p.a[i] = snap(j[i].a);
        p.ca[i] = cs[i].0;
        p.sa[i] = cs[i].1;
    }
    p.a[0] = if a1_zero { 0.0 } else { p.a[0] };
    p.a[3] = 0.0;
    p.a[4] = 0.0;
    p.d[4] = 0.0;
    if s1_zero {
        p.sa[0] = 0.0;
        p.ca[0] = p.ca[0].signum();
    }
    // Wrist centre in frame 6: Rx(−α6)·(−a6, 0, −d6).
    let (ca6, sa6) = (p.ca[5], p.sa[5]);
    p.wrist_in_6 = [-p.a[5], -sa6 * p.d[5], -ca6 * p.d[5]];
    // Degenerate first three joints: θ3 would not move the quantity its equation reads.
    let (a2, a3, d2, d3, d4) = (p.a[1], p.a[2], p.d[1], p.d[2], p.d[3]);
    let (ca2, sa2, ca3, sa3) = (p.ca[1], p.sa[1], p.ca[2], p.sa[2]);
    let f3 = ca3 * d4 + d3;
    let g0 = [a2, -sa2 * f3, ca2 * f3 + d2];
    let gc = [a3, -ca2 * sa3 * d4, -sa2 * sa3 * d4];
    let gs = [sa3 * d4, ca2 * a3, sa2 * a3];
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (fc, fs) = (2.0 * dot(g0, gc), 2.0 * dot(g0, gs));
    match case {
        PieperCase::A1Zero if fc.hypot(fs) <= tol * tol => {
            return Err("θ3 does not change the wrist centre's distance from the shoulder".into())
        }
        PieperCase::SinAlpha1Zero if gc[2].hypot(gs[2]) <= tol => {
            return Err("θ3 does not change the wrist centre's height along axis 1".into())
        }
        _ => {}
    }
    Ok(p)
}

/// The rigid transform with rotation entries within rounding of 0 and ±1 made exact.
fn snapped_rigid(t: &Isometry3<f64>) -> Rigid {
    let mut r = Rigid::from_isometry(t);
    for v in r.r.iter_mut().flatten() {
        *v = snap_unit(*v);
    }
    r
}

fn rigid_tokens(t: &Rigid) -> TokenStream {
    let rows = t.r.iter().map(|row| arr(row));
    let p = arr(&t.p);
    quote!(::ta40_model::__private::Rigid { r: [#(#rows),*], p: #p })
}

fn snap_unit(v: f64) -> f64 {
    if v.abs() < 1e-15 {
        0.0
    } else if (v.abs() - 1.0).abs() < 1e-15 {
        v.signum()
    } else {
        v
    }
}

/// Identity up to rounding (a URDF's rpy of a multiple of 90° leaves ~1e-17).
fn is_identity(t: &Isometry3<f64>) -> bool {
    t.translation.vector.norm() <= 1e-15 && t.rotation.angle() <= 1e-15
}

fn arr(v: &[f64]) -> TokenStream {
    let v = v.iter().map(|&x| lit(x));
    quote!([#(#v),*])
}

/// The analytic-IK items of one robot: inherent `HAS_ANALYTIC_IK` (+ `IK_PARAMS`, `ik_all`) and
/// the `ta40_model::ik::AnalyticIk` impl.
pub fn ik_items(ident: &syn::Ident, m: &DhModel) -> TokenStream {
    let n = m.dof();
    match pieper(m) {
        Ok(p) => {
            let case = match p.case {
                PieperCase::General => quote!(General),
                PieperCase::A1Zero => quote!(A1Zero),
                PieperCase::SinAlpha1Zero => quote!(SinAlpha1Zero),
            };
            let how = p.case.explanation();
            let doc = format!(
                "Analytic IK is generated: the axes of joints 4, 5, 6 meet in one point (spherical wrist, \
                 Pieper's condition); {how}; up to 8 solutions from [`Self::ik_all`]."
            );
            let (t0, d, a, ca, sa) = (arr(&p.theta0), arr(&p.d), arr(&p.a), arr(&p.ca), arr(&p.sa));
            let ow = p.orthogonal_wrist;
            let (bi, ti) = (rigid_tokens(&p.base_inv), rigid_tokens(&p.tool_inv));
            let (bid, tid) = (p.base_identity, p.tool_identity);
            let w6 = arr(&p.wrist_in_6);
            let tol = lit(p.tolerance);
            quote! {
                #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
                #[automatically_derived]
                impl #ident {
                    #[doc = #doc]
                    pub const HAS_ANALYTIC_IK: bool = true;
                    /// Constants of the generated analytic IK (DH of joints 1–6, `B⁻¹`, `T_tool⁻¹`,
                    /// the wrist centre in DH frame 6, Pieper's case).
                    pub const IK_PARAMS: ::ta40_model::__private::PieperParams =
                        ::ta40_model::__private::PieperParams {
                            case: ::ta40_model::__private::PieperCase::#case,
                            theta0: #t0,
                            d: #d,
                            a: #a,
                            ca: #ca,
                            sa: #sa,
                            orthogonal_wrist: #ow,
                            base_inv: #bi,
                            base_identity: #bid,
                            tool_inv: #ti,
                            tool_identity: #tid,
                            wrist_in_6: #w6,
                            tolerance: #tol,
                        };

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
                        ::ta40_model::__private::pieper_solve(&Self::IK_PARAMS, &Self::JOINTS, target, seed)
                    }
                }

                #[automatically_derived]

                impl ::ta40_model::ik::AnalyticIk for #ident {
                    const HAS_ANALYTIC_IK: bool = true;
                    #[inline]
                    fn ik_analytic(
                        target: &::ta40_model::nalgebra::Isometry3<f64>,
                        seed: ::core::option::Option<&[f64; 6]>,
                    ) -> ::core::option::Option<::ta40_model::ik::Solutions<[f64; 6]>> {
                        ::core::option::Option::Some(#ident::ik_all(target, seed))
                    }
                }
            }
        }
        Err(why) => {
            let doc = format!(
                "No analytic IK for this description: {why}. Use the numerical solver \
                 `ta40_model::ik::solve` (damped least squares)."
            );
            quote! {
                #[automatically_derived]
                impl #ident {
                    #[doc = #doc]
                    pub const HAS_ANALYTIC_IK: bool = false;
                }

                #[automatically_derived]

                impl ::ta40_model::ik::AnalyticIk for #ident {
                    const HAS_ANALYTIC_IK: bool = false;
                    #[inline]
                    fn ik_analytic(
                        _target: &::ta40_model::nalgebra::Isometry3<f64>,
                        _seed: ::core::option::Option<&[f64; #n]>,
                    ) -> ::core::option::Option<::ta40_model::ik::Solutions<[f64; #n]>> {
                        ::core::option::Option::None
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attr::Source;
    use std::path::Path;

    fn model(src: Source) -> DhModel {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf");
        crate::load::load(&src, &dir).expect("loads").model
    }

    fn dh(file: &str) -> DhModel {
        model(Source::Dh { path: file.into() })
    }

    #[test]
    fn spherical_wrists_are_detected() {
        let p = pieper(&dh("ta40.dh.yaml")).expect("TA-40 is a Pieper arm");
        assert_eq!(p.case, PieperCase::General);
        assert!(p.orthogonal_wrist);
        assert_eq!(p.wrist_in_6, [0.0, 0.0, -0.2]);
        let p = pieper(&dh("puma560.dh.yaml")).expect("PUMA 560");
        assert_eq!(p.case, PieperCase::A1Zero);
        let urdf = model(Source::Urdf {
            path: "ta40.urdf".into(),
            base: Some("base_link".into()),
            tip: Some("tool0".into()),
        });
        assert!(pieper(&urdf).is_ok());
    }

    #[test]
    fn other_arms_are_refused_with_a_reason() {
        let e = pieper(&dh("stanford.dh.yaml")).unwrap_err();
        assert!(e.contains("prismatic"), "{e}");
        let e = pieper(&dh("scara.dh.yaml")).unwrap_err();
        assert!(e.contains("4 joints"), "{e}");
        let ur5 = model(Source::Urdf {
            path: "ur5.urdf".into(),
            base: Some("base_link".into()),
            tip: Some("tool0".into()),
        });
        let e = pieper(&ur5).unwrap_err();
        assert!(e.contains("spherical wrist"), "{e}");
    }
}
