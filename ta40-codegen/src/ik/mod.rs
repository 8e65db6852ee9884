//! Analytic IK generation: the arm's IK family ([`family::classify`]), the constants of the
//! family's generated solver (Pieper's for a spherical wrist at the end, [`three_parallel`] for
//! the UR type) and the items emitted for it.
//!
//! A description gets an analytic solver when it is a 6R arm with a spherical wrist: the axes of
//! joints 4, 5, 6 (DH z3, z4, z5) meet in one point, i.e. `a4 = a5 = 0` and `d5 = 0` (within
//! [`LENGTH_TOL`]) with `sin α4`, `sin α5` away from 0 (consecutive wrist axes not parallel).
//! The emitted `const IK_PARAMS` holds the DH constants (exact 0/±1 for multiples of 90°),
//! `B⁻¹`, `T_tool⁻¹`, the wrist centre in frame 6 and Pieper's case, decided here; the generated
//! `ik_all` passes it to the inlined runtime solver (`ta40_model`'s Pieper solver), so every
//! constant folds at compile time. The UR type gets [`three_parallel`]'s constants and
//! `ta40_model`'s three-parallel solver likewise. A spherical wrist at the start (axes 1, 2, 3
//! meeting) is solved as the reversed chain's Pieper problem ([`reversed`]); arms with axes 4
//! and 5 (or, reversed, 2 and 3) intersecting and no closed form get the 1D-search solver
//! ([`search1d`], IK-Geo's 1D search); the general 6R (no special consecutive axes) gets the
//! complete Raghavan–Roth / Manocha–Canny elimination ([`general6r`]), and so do the special
//! families left without a solver when measured complete (`general6r::special`: on the arm's
//! chain or on the chain read backwards; axes 1, 2, 3 parallel excluded). Other descriptions get
//! `HAS_ANALYTIC_IK = false` and docs that say why, and every description its `IK_FAMILY`.

use crate::dh::{DhModel, JointKind};
use crate::literal::exact_cos_sin;
use crate::literal::lit;
use nalgebra::Isometry3;
use proc_macro2::TokenStream;
use quote::quote;
use ta40_core::pieper::{PieperCase, PieperParams, Rigid};
use ta40_core::ThreeParallelParams;

pub mod family;
pub mod general6r;
pub mod nearly;
pub mod reversed;
pub mod search1d;
pub use family::{classify, Classification, IkFamily};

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
    if m.is_coupled() {
        return Err("coupled (`<mimic>`) joints".into());
    }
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
    // Scale-aware, as the classification (`family`).
    let reach = family::reach(m);
    let tol = family::REL_LENGTH_TOL * reach;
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
        // The arm's size, not its table's lengths: a solution is exact to 1e-10 per metre of reach.
        tolerance: 1e-10 * reach,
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

/// The constants of the UR-type solver (axes 2, 3, 4 parallel, axes 5 and 6 meeting); `Err`
/// says in words why the arm is not of that type or is degenerate within it.
pub fn three_parallel(m: &DhModel) -> Result<ThreeParallelParams, String> {
    let c = classify(m);
    if c.family != IkFamily::ThreeParallelUr {
        return Err(format!(
            "the arm's IK family is {}: {}",
            c.family.name(),
            c.reason
        ));
    }
    let j = &m.joints;
    let l = family::characteristic_length(m);
    let tol = family::REL_LENGTH_TOL * l;
    // The planar 2R of joints 2 and 3 needs both links.
    for k in [1, 2] {
        if j[k].a.abs() <= tol {
            return Err(format!(
                "a{} = 0: parallel axes {} and {} coincide (no planar elbow)",
                k + 1,
                k + 1,
                k + 2
            ));
        }
    }
    let cs: Vec<(f64, f64)> = j.iter().map(|j| exact_cos_sin(j.alpha)).collect();
    let mut p = ThreeParallelParams {
        theta0: [0.0; 6],
        d: [0.0; 6],
        a: [0.0; 6],
        ca: [0.0; 6],
        sa: [0.0; 6],
        cb: 0.0,
        sb: 0.0,
        h: 0.0,
        wrist_in_6: [0.0; 3],
        base_inv: snapped_rigid(&m.base.inverse()),
        base_identity: is_identity(&m.base),
        tool_inv: snapped_rigid(&m.tool.inverse()),
        tool_identity: is_identity(&m.tool),
        tolerance: 0.0,
        length: l,
    };
    for i in 0..6 {
        p.theta0[i] = j[i].theta;
        p.d[i] = snap(j[i].d);
        p.a[i] = snap(j[i].a);
        p.ca[i] = cs[i].0;
        p.sa[i] = cs[i].1;
    }
    // Exact parallel axes and the exact intersection of axes 5 and 6.
    for k in [1, 2] {
        p.sa[k] = 0.0;
        p.ca[k] = p.ca[k].signum();
    }
    p.a[4] = 0.0;
    let (cb, sb) = exact_cos_sin(
        j[3].alpha
            + if p.ca[1] * p.ca[2] < 0.0 {
                std::f64::consts::PI
            } else {
                0.0
            },
    );
    (p.cb, p.sb) = (cb, sb);
    p.h = p.d[1] + p.ca[1] * p.d[2] + p.ca[1] * p.ca[2] * p.d[3] + cb * p.d[4];
    p.wrist_in_6 = [-p.a[5], -p.sa[5] * p.d[5], -p.ca[5] * p.d[5]];
    // FK(IK) is checked against this: rounding leaves ~1e-15·reach.
    p.tolerance = 1e-11 * family::reach(m);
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

pub(crate) fn arr(v: &[f64]) -> TokenStream {
    let v = v.iter().map(|&x| lit(x));
    quote!([#(#v),*])
}

/// The analytic-IK items of one robot: inherent `IK_FAMILY`, `IK_FAMILY_REASON`,
/// `HAS_ANALYTIC_IK` (+ `IK_PARAMS`, `ik_all` when a solver is generated) and the
/// `ta40_model::ik::AnalyticIk` impl.
pub fn ik_items(ident: &syn::Ident, m: &DhModel) -> TokenStream {
    let n = m.dof();
    let c = classify(m);
    let fam = family_tokens(c.family);
    let fam_doc = format!(
        "IK family decided at compile time: {}, because {}.",
        c.family.name(),
        c.reason
    );
    let reason = &c.reason;
    let family_items = quote! {
        #[doc = #fam_doc]
        pub const IK_FAMILY: ::ta40_model::ik::IkFamily = ::ta40_model::ik::IkFamily::#fam;
        /// Why the arm is in [`Self::IK_FAMILY`] (the axes and DH values that decided it).
        pub const IK_FAMILY_REASON: &'static str = #reason;
    };
    // A closed form assumes the table's exact parallels: rows with a residual K_i (a nearly
    // parallel pair, crate::convert) are solved on the table without it (`snapped`), and each
    // solution is polished on the exact chain (`nearly::wrap`).
    let snapped = nearly::snapped(m);
    let sm = snapped.as_ref().unwrap_or(m);
    let solver = match c.family {
        IkFamily::SphericalWristEnd => pieper(sm).map(|p| pieper_solver(&p)),
        IkFamily::SphericalWristStart => reversed::wrist_start(sm),
        IkFamily::ThreeParallelUr => three_parallel(sm).map(|p| three_parallel_solver(&p)),
        IkFamily::NotSixR => Err(c.reason.clone()),
        IkFamily::General => general6r::solver(sm),
        f => search1d::solver(sm).or_else(|e| {
            general6r::special(sm).map_err(|g| {
                format!(
                    "its IK family is {} ({}); no closed form is generated for it, {e}, and {g}",
                    f.name(),
                    c.reason
                )
            })
        }),
    };
    let solver = match &snapped {
        Some(_) => solver.map(|(doc, items)| nearly::wrap(m, doc, items)),
        None => solver,
    };
    let reach = lit(family::reach(m));
    let family_items = quote! {
        #family_items
        /// The arm's reach (m): the largest distance of the tool point from DH frame 0's
        /// origin over 64 sample configurations; the IK tolerances are relative to it.
        pub const IK_REACH: f64 = #reach;
    };
    let relaxed = relaxed_starts(c.family);
    match solver {
        Ok((doc, params)) => quote! {
            #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
            #[automatically_derived]
            impl #ident {
                #family_items
                #[doc = #doc]
                pub const HAS_ANALYTIC_IK: bool = true;
                #params
            }

            #[automatically_derived]
            impl ::ta40_model::ik::AnalyticIk for #ident {
                const HAS_ANALYTIC_IK: bool = true;
                const IK_FAMILY: ::ta40_model::ik::IkFamily = ::ta40_model::ik::IkFamily::#fam;
                #[inline]
                fn ik_analytic(
                    target: &::ta40_model::nalgebra::Isometry3<f64>,
                    seed: ::core::option::Option<&[f64; 6]>,
                ) -> ::core::option::Option<::ta40_model::ik::Solutions<[f64; 6]>> {
                    ::core::option::Option::Some(#ident::ik_all(target, seed))
                }
                #[inline]
                fn ik_starts(
                    target: &::ta40_model::nalgebra::Isometry3<f64>,
                    slack: f64,
                ) -> ::core::option::Option<::ta40_model::ik::Solutions<[f64; 6]>> {
                    let _ = slack;
                    ::core::option::Option::Some(#relaxed)
                }
            }
        },
        Err(why) => {
            let doc = format!(
                "No analytic IK for this description: {why}. Use the numerical solver \
                 `ta40_model::ik::solve` (damped least squares)."
            );
            quote! {
                #[automatically_derived]
                impl #ident {
                    #family_items
                    #[doc = #doc]
                    pub const HAS_ANALYTIC_IK: bool = false;
                }

                #[automatically_derived]
                impl ::ta40_model::ik::AnalyticIk for #ident {
                    const HAS_ANALYTIC_IK: bool = false;
                    const IK_FAMILY: ::ta40_model::ik::IkFamily = ::ta40_model::ik::IkFamily::#fam;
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

/// The body of `AnalyticIk::ik_starts` (`target`, `slack` in scope): the family's solver
/// without joint limits (a calibrated solution inside the limits may continue a nominal one
/// just outside), with its residual tolerance raised to `slack` (m) so that a pair of branches
/// just out of the nominal arm's reach is returned clamped where the solver clamps (the UR
/// type's elbow; a near miss, not a solution); the families
/// whose solver takes its joints at run time get `ik_all` without a seed.
fn relaxed_starts(f: IkFamily) -> TokenStream {
    let free = quote!(&::ta40_model::ik::FREE_JOINTS_6);
    match f {
        IkFamily::SphericalWristEnd => quote! {{
            let mut p = Self::IK_PARAMS;
            p.tolerance = p.tolerance.max(slack);
            ::ta40_model::__private::pieper_solve(&p, #free, target, None)
        }},
        IkFamily::SphericalWristStart => quote! {{
            let mut p = Self::IK_PARAMS;
            p.tolerance = p.tolerance.max(slack);
            ::ta40_model::__private::reversed_pieper_solve(&p, #free, target, None)
        }},
        IkFamily::ThreeParallelUr => quote! {
            ::ta40_model::__private::three_parallel_solve_relaxed(
                &Self::IK_PARAMS, #free, target, slack,
            )
        },
        _ => quote!(Self::ik_all(target, None)),
    }
}

fn family_tokens(f: IkFamily) -> TokenStream {
    match f {
        IkFamily::SphericalWristEnd => quote!(SphericalWristEnd),
        IkFamily::SphericalWristStart => quote!(SphericalWristStart),
        IkFamily::ThreeParallelUr => quote!(ThreeParallelUr),
        IkFamily::ThreeParallel => quote!(ThreeParallel),
        IkFamily::TwoParallel => quote!(TwoParallel),
        IkFamily::TwoIntersecting => quote!(TwoIntersecting),
        IkFamily::General => quote!(General),
        IkFamily::NotSixR => quote!(NotSixR),
    }
}

/// The doc line of `HAS_ANALYTIC_IK` and the `IK_PARAMS` + `ik_all` items of Pieper's solver.
fn pieper_solver(p: &PieperParams) -> (String, TokenStream) {
    let how = p.case.explanation();
    let doc = format!(
        "Analytic IK is generated: the axes of joints 4, 5, 6 meet in one point (spherical wrist, \
         Pieper's condition); {how}; up to 8 solutions from [`Self::ik_all`]."
    );
    let params = pieper_params_tokens(p);
    let items = quote! {
        #params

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
    };
    (doc, items)
}

/// The `IK_PARAMS` const of Pieper's solver (the arm's or, for a wrist at the start, the
/// reversed arm's constants).
pub(crate) fn pieper_params_tokens(p: &PieperParams) -> TokenStream {
    let v = pieper_params_value(p);
    quote! {
        /// Constants of the generated analytic IK (DH of joints 1–6, `B⁻¹`, `T_tool⁻¹`,
        /// the wrist centre in DH frame 6, Pieper's case).
        pub const IK_PARAMS: ::ta40_model::__private::PieperParams = #v;
    }
}

/// A `PieperParams` value expression.
pub(crate) fn pieper_params_value(p: &PieperParams) -> TokenStream {
    let case = match p.case {
        PieperCase::General => quote!(General),
        PieperCase::A1Zero => quote!(A1Zero),
        PieperCase::SinAlpha1Zero => quote!(SinAlpha1Zero),
    };
    let (t0, d, a, ca, sa) = (arr(&p.theta0), arr(&p.d), arr(&p.a), arr(&p.ca), arr(&p.sa));
    let ow = p.orthogonal_wrist;
    let (bi, ti) = (rigid_tokens(&p.base_inv), rigid_tokens(&p.tool_inv));
    let (bid, tid) = (p.base_identity, p.tool_identity);
    let w6 = arr(&p.wrist_in_6);
    let tol = lit(p.tolerance);
    quote! {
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
        }
    }
}

/// The doc line of `HAS_ANALYTIC_IK` and the `IK_PARAMS` + `ik_all` items of the UR-type solver.
fn three_parallel_solver(p: &ThreeParallelParams) -> (String, TokenStream) {
    let doc = "Analytic IK is generated: axes 2, 3, 4 are parallel and axes 5, 6 meet (UR type): \
               θ1 from the height of the axis-5/6 intersection along the parallel axes, θ5 from \
               axis 6's component along them, θ6 and θ2 + θ3 + θ4 from the orientation, θ2 and θ3 \
               as a planar 2R; up to 8 solutions from [`Self::ik_all`]."
        .to_string();
    let (t0, d, a, ca, sa) = (arr(&p.theta0), arr(&p.d), arr(&p.a), arr(&p.ca), arr(&p.sa));
    let (cb, sb, h) = (lit(p.cb), lit(p.sb), lit(p.h));
    let (bi, ti) = (rigid_tokens(&p.base_inv), rigid_tokens(&p.tool_inv));
    let (bid, tid) = (p.base_identity, p.tool_identity);
    let w6 = arr(&p.wrist_in_6);
    let (tol, len) = (lit(p.tolerance), lit(p.length));
    let items = quote! {
        /// Constants of the generated analytic IK (DH of joints 1–6, `B⁻¹`, `T_tool⁻¹`, the
        /// intersection of axes 5 and 6 in DH frame 6, the folded β and height h).
        pub const IK_PARAMS: ::ta40_model::__private::ThreeParallelParams =
            ::ta40_model::__private::ThreeParallelParams {
                theta0: #t0,
                d: #d,
                a: #a,
                ca: #ca,
                sa: #sa,
                cb: #cb,
                sb: #sb,
                h: #h,
                wrist_in_6: #w6,
                base_inv: #bi,
                base_identity: #bid,
                tool_inv: #ti,
                tool_identity: #tid,
                tolerance: #tol,
                length: #len,
            };

        /// All IK solutions for the world tool pose `target` (at most 8): inside the
        /// joint limits (revolute angles shifted by 2π when that fits; the shift
        /// nearest to the seed), sorted by joint-space distance to `seed` when given.
        /// Singular poses give finite solutions (a free angle from the seed, else its θ⁰:
        /// one representative of the continuum); an unreachable pose gives an empty list.
        #[inline]
        pub fn ik_all(
            target: &::ta40_model::nalgebra::Isometry3<f64>,
            seed: ::core::option::Option<&[f64; 6]>,
        ) -> ::ta40_model::ik::Solutions<[f64; 6]> {
            ::ta40_model::__private::three_parallel_solve(&Self::IK_PARAMS, &Self::JOINTS, target, seed)
        }
    };
    (doc, items)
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

    fn urdf(file: &str, tip: Option<&str>) -> DhModel {
        model(Source::Urdf {
            path: file.into(),
            base: None,
            tip: tip.map(Into::into),
        })
    }

    /// Every description in `urdf/`, with the family it must get.
    #[test]
    fn every_description_in_urdf_is_classified() {
        use IkFamily::*;
        let cases: Vec<(&str, DhModel, IkFamily)> = vec![
            ("ta40.dh.yaml", dh("ta40.dh.yaml"), SphericalWristEnd),
            (
                "ta40.urdf",
                urdf("ta40.urdf", Some("tool0")),
                SphericalWristEnd,
            ),
            ("puma560.dh.yaml", dh("puma560.dh.yaml"), SphericalWristEnd),
            (
                "puma560_tool.dh.yaml",
                dh("puma560_tool.dh.yaml"),
                SphericalWristEnd,
            ),
            (
                "puma560_offset_tool.dh.yaml",
                dh("puma560_offset_tool.dh.yaml"),
                SphericalWristEnd,
            ),
            ("ur5.urdf", urdf("ur5.urdf", Some("tool0")), ThreeParallelUr),
            (
                "gripper_tree.urdf",
                urdf("gripper_tree.urdf", Some("tool0")),
                ThreeParallelUr,
            ),
            (
                "fixed_continuous.urdf",
                urdf("fixed_continuous.urdf", None),
                SphericalWristEnd,
            ),
            ("skew_tilted.urdf", urdf("skew_tilted.urdf", None), General),
            ("stanford.dh.yaml", dh("stanford.dh.yaml"), NotSixR),
            ("scara.dh.yaml", dh("scara.dh.yaml"), NotSixR),
            ("cobot7.urdf", urdf("cobot7.urdf", None), NotSixR),
            (
                "lift_tree.urdf",
                urdf("lift_tree.urdf", Some("tool0")),
                NotSixR,
            ),
            (
                "offset_wrist6.urdf",
                urdf("offset_wrist6.urdf", None),
                TwoParallel,
            ),
            (
                "continuous6.urdf",
                urdf("continuous6.urdf", None),
                TwoParallel,
            ),
            (
                "pi_rounded.urdf",
                urdf("pi_rounded.urdf", None),
                SphericalWristEnd,
            ),
            // Coupled (mimic) finger joints on the chain: numerical IK only.
            (
                "mimic_gripper.urdf",
                urdf("mimic_gripper.urdf", Some("left_inner_finger_pad")),
                NotSixR,
            ),
            // Axes 2, 3 anti-parallel to 2.07e-13 rad: snapped with a residual K_2.
            (
                "kinova_j2s6s200.urdf",
                urdf("kinova_j2s6s200.urdf", Some("j2s6s200_end_effector")),
                SphericalWristEnd,
            ),
            // A humanoid's sole to its gripper (up the leg, down the arm): 15 joints.
            (
                "talos_reduced.urdf",
                model(Source::Urdf {
                    path: "talos_reduced.urdf".into(),
                    base: Some("left_sole_link".into()),
                    tip: Some("gripper_left_base_link".into()),
                }),
                NotSixR,
            ),
        ];
        for (file, m, want) in &cases {
            let c = classify(m);
            println!("{file}: {} — {}", c.family.name(), c.reason);
            assert_eq!(c.family, *want, "{file}: {}", c.reason);
        }
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|f| f.ends_with(".urdf") || f.ends_with(".yaml"))
            .collect();
        files.sort();
        let mut covered: Vec<&str> = cases.iter().map(|c| c.0).collect();
        covered.sort();
        assert_eq!(
            files, covered,
            "a description in urdf/ is not classified here"
        );
        // The reasons name the deciding facts.
        let c = classify(&urdf("ur5.urdf", Some("tool0")));
        assert!(
            c.reason.contains("axes 2, 3, 4 are parallel") && c.reason.contains("axes 5, 6"),
            "{}",
            c.reason
        );
        assert!(classify(&dh("stanford.dh.yaml"))
            .reason
            .contains("prismatic"));
        assert!(classify(&dh("scara.dh.yaml")).reason.contains("4 joints"));
    }

    /// The tolerances follow the arm's size: the same geometry scaled by 1e-3 (a 1 mm arm) or
    /// 1e3 classifies alike, and a 1e-7 relative offset is not mistaken for an intersection.
    #[test]
    fn classification_is_scale_aware() {
        let base = urdf("ur5.urdf", Some("tool0"));
        for f in [1e-3, 1.0, 1e3] {
            let mut m = base.clone();
            for j in &mut m.joints {
                j.a *= f;
                j.d *= f;
            }
            assert_eq!(classify(&m).family, IkFamily::ThreeParallelUr, "scale {f}");
            let p = three_parallel(&m).expect("UR type at every scale");
            assert!((p.length / f - 0.425).abs() < 1e-12);
            // a5 = 1e-7·L: axes 5 and 6 no longer meet → only "three parallel".
            m.joints[4].a = 1e-7 * p.length;
            assert_eq!(classify(&m).family, IkFamily::ThreeParallel, "scale {f}");
            // 1e-11·L is rounding: still the UR type.
            m.joints[4].a = 1e-11 * p.length;
            assert_eq!(classify(&m).family, IkFamily::ThreeParallelUr, "scale {f}");
        }
        // A near-parallel twist (sin α3 = 1e-6) breaks the three parallel axes: two remain.
        let mut m = base.clone();
        m.joints[2].alpha = 1e-6;
        assert_eq!(classify(&m).family, IkFamily::TwoParallel);
        // Offset wrist (axis 6 passing 2 cm from the wrist point of the TA-40): not spherical.
        let mut m = dh("ta40.dh.yaml");
        m.joints[4].d = 0.02;
        assert_eq!(classify(&m).family, IkFamily::TwoParallel); // axes 2 ∥ 3 (α2 = 0)
        m.joints[1].alpha = 0.3;
        let c = classify(&m);
        assert_eq!(c.family, IkFamily::TwoIntersecting, "{}", c.reason);
        assert!(c.reason.contains("axes 4 and 5"), "{}", c.reason);
        // Wrist at the start: the TA-40 reversed in spirit (a1 = a2 = d2 = 0).
        let mut m = dh("ta40.dh.yaml");
        m.joints[0].a = 0.0;
        m.joints[1].alpha = std::f64::consts::FRAC_PI_2;
        m.joints[1].a = 0.0;
        m.joints[3].a = 0.3;
        assert_eq!(classify(&m).family, IkFamily::SphericalWristStart);
    }

    #[test]
    fn ur5_parameters_are_folded() {
        let p = three_parallel(&urdf("ur5.urdf", Some("tool0"))).expect("UR5");
        assert_eq!(p.sa[1], 0.0);
        assert_eq!(p.sa[2], 0.0);
        assert_eq!(p.a[4], 0.0);
        assert!(p.sb.abs() == 1.0 && p.cb == 0.0, "{p:?}");
        assert!(p.tolerance > 0.0 && p.tolerance < 1e-10);
        let e = three_parallel(&dh("ta40.dh.yaml")).unwrap_err();
        assert!(e.contains("spherical wrist at the end"), "{e}");
    }
}
