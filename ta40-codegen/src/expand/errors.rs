//! Generated error model: `fk_with_errors`, `J_e`, `G_e` and the reduction `ε → ε*`.

use super::frames::{ident, q_lets, SymFrame};
use super::symbolic::{Emitter, Lin};
use crate::analysis::{Measurement, Reduction};
use crate::dh::DhModel;
use proc_macro2::TokenStream;
use quote::quote;
use ta40_core::ErrorComponent;

/// The errors that exist: frames `first..=n` (first = 0 with `E_0`, 1 without).
#[derive(Debug, Clone, Copy)]
pub struct ErrorLayout {
    /// Number of DH rows (coupled joints included).
    pub n: usize,
    /// Whether `E_0` is modelled.
    pub base_errors: bool,
}

impl ErrorLayout {
    /// The first frame with errors: 0, or 1 without base errors.
    pub fn first_frame(&self) -> usize {
        usize::from(!self.base_errors)
    }
    /// Length of the generated error vector: 6(n+1), or 6n.
    pub fn n_errors(&self) -> usize {
        6 * (self.n + 1 - self.first_frame())
    }
    /// Position in the generated vector of full-analysis index `6·frame + k`.
    pub fn slot(&self, full: usize) -> usize {
        full - 6 * self.first_frame()
    }
}

/// How a chain is unrolled for the Jacobian: the frames each error column needs.
struct JacFrames {
    e: Emitter,
    /// Per existing frame k: rotation whose columns are the translation directions (`R_pre`),
    /// the three rotation axes (p: about x, s: about y, r: about z) and the origin `o_post`.
    frames: Vec<(SymFrame, [[Lin; 3]; 3], [Lin; 3])>,
    tool_p: [Lin; 3],
}

/// Binds frame k's error rotation `exp([ω]×)` and left Jacobian to locals, as symbolic frames.
fn error_locals(e: &mut Emitter, lay: &ErrorLayout, k: usize) -> (SymFrame, [[Lin; 3]; 3]) {
    let b = 6 * (k - lay.first_frame());
    let (ix, iy, iz, is, ir, ip) = (b, b + 1, b + 2, b + 3, b + 4, b + 5);
    let er = |i: usize, j: usize| format!("er{k}_{i}{j}");
    let jl = |i: usize, j: usize| format!("jl{k}_{i}{j}");
    let er_ids: Vec<_> = (0..3)
        .map(|i| {
            let row = (0..3).map(|j| ident(&er(i, j)));
            quote!([#(#row),*])
        })
        .collect();
    let jl_ids: Vec<_> = (0..3)
        .map(|i| {
            let row = (0..3).map(|j| ident(&jl(i, j)));
            quote!([#(#row),*])
        })
        .collect();
    e.push(quote! {
        let ([#(#er_ids),*], [#(#jl_ids),*]) =
            ::ta40_model::__private::exp_and_left_jacobian([eps[#ip], eps[#is], eps[#ir]]);
    });
    let ef = SymFrame {
        cols: [0, 1, 2].map(|j| [0, 1, 2].map(|i| Lin::var(&er(i, j)))),
        p: [ix, iy, iz].map(|i| Lin::var(&format!("eps_{i}"))),
    };
    for i in [ix, iy, iz] {
        let id = ident(&format!("eps_{i}"));
        e.push(quote!(let #id: f64 = eps[#i];));
    }
    let jcols = [0, 1, 2].map(|j| [0, 1, 2].map(|i| Lin::var(&jl(i, j))));
    (ef, jcols)
}

/// World rotation `r · v` for the columns of `r` and a symbolic body vector `v`.
fn rotate(e: &mut Emitter, r: &SymFrame, v: &[Lin; 3], hint: &str) -> [Lin; 3] {
    [0, 1, 2].map(|i| {
        let mut acc = Lin::constant(0.0);
        for (k, vk) in v.iter().enumerate() {
            acc = acc.add(&r.cols[k][i].mul(vk));
        }
        e.bind(acc, hint)
    })
}

/// Unrolls the chain for `J_e`: nominal (`with_eps = false`) or with the errors applied;
/// `batch_sincos` as [`Emitter::batch_sincos`].
fn jac_frames(m: &DhModel, lay: &ErrorLayout, with_eps: bool, batch_sincos: bool) -> JacFrames {
    let mut e = Emitter::new("");
    e.batch_sincos = batch_sincos;
    q_lets(&mut e, m);
    let mut out = Vec::new();
    let mut f = SymFrame::constant(&m.base);
    for k in 0..=m.rows() {
        if k > 0 {
            let j = &m.joints[k - 1];
            f = f.dh_step(&mut e, j, &format!("q{k}"), k - 1);
        }
        if k < lay.first_frame() {
            continue;
        }
        if with_eps {
            let (ef, jcols) = error_locals(&mut e, lay, k);
            let pre = f.clone();
            f = f.then(&mut e, &ef);
            let axes = jcols.map(|c| rotate(&mut e, &pre, &c, "ax"));
            out.push((pre, axes, f.p.clone()));
        } else {
            out.push((f.clone(), f.cols.clone(), f.p.clone()));
        }
    }
    let tool = f.then_const(&mut e, &m.tool);
    JacFrames {
        e,
        frames: out,
        tool_p: tool.p,
    }
}

/// A translation column of `J_e`: `[R_pre e_j; 0]` (Eq. 2.4.5).
fn translation_column(jf: &JacFrames, lay: &ErrorLayout, full: usize) -> [Lin; 6] {
    let pre = &jf.frames[ErrorComponent::frame_of(full) - lay.first_frame()].0;
    let d = &pre.cols[ErrorComponent::of(full).index()];
    let zero = Lin::constant(0.0);
    [
        d[0].clone(),
        d[1].clone(),
        d[2].clone(),
        zero.clone(),
        zero.clone(),
        zero,
    ]
}

/// A function body returning `SMatrix<f64, rows, cols>` with the given full-index columns:
/// its AVX2 + FMA copy ([`super::fast_copy`]), then the portable code.
fn jacobian_body(
    m: &DhModel,
    lay: &ErrorLayout,
    cols: &[usize],
    rows: usize,
    with_eps: bool,
) -> TokenStream {
    let nc = cols.len();
    let body = |batch_sincos: bool| {
        let (stmts, entries) = jacobian_entries(m, lay, cols, rows, with_eps, batch_sincos);
        let entries: Vec<_> = entries.iter().map(Lin::to_tokens).collect();
        // The array literal is built in the return slot: `from_column_slice(&[…])` built it on
        // the stack and copied the 2 KB of J_e.
        let columns = entries.chunks(rows).map(|c| quote!([#(#c),*]));
        quote! {
            #(#stmts)*
            ::ta40_model::nalgebra::SMatrix::<f64, #rows, #nc>::from_array_storage(
                ::ta40_model::nalgebra::ArrayStorage([#(#columns),*]),
            )
        }
    };
    let (params, args) = signature(m, lay, with_eps);
    let ret = quote!(::ta40_model::nalgebra::SMatrix<f64, #rows, #nc>);
    let fast = super::fast_copy(&params, &args, &ret, &body(true));
    let slow = body(false);
    quote!(#fast #slow)
}

/// The parameters `q` (and `eps`) of a generated error-model function and their names.
fn signature(m: &DhModel, lay: &ErrorLayout, with_eps: bool) -> (TokenStream, TokenStream) {
    let (dof, ne) = (m.dof(), lay.n_errors());
    if with_eps {
        (quote!(q: &[f64; #dof], eps: &[f64; #ne]), quote!(q, eps))
    } else {
        (quote!(q: &[f64; #dof]), quote!(q))
    }
}

/// The statements and the symbolic entries (column-major) of the Jacobian columns `cols`.
fn jacobian_entries(
    m: &DhModel,
    lay: &ErrorLayout,
    cols: &[usize],
    rows: usize,
    with_eps: bool,
    batch_sincos: bool,
) -> (Vec<TokenStream>, Vec<Lin>) {
    let mut jf = jac_frames(m, lay, with_eps, batch_sincos);
    let mut e = std::mem::take(&mut jf.e);
    // p_t − o_k is shared by the three rotation columns of frame k: bind it once per frame.
    let mut cache: std::collections::BTreeMap<usize, [Lin; 3]> = Default::default();
    let mut entries = Vec::with_capacity(cols.len() * rows);
    for &full in cols {
        let frame = ErrorComponent::frame_of(full);
        let rotation = ErrorComponent::of(full).is_rotation();
        if rotation && !cache.contains_key(&frame) {
            let o = &jf.frames[frame - lay.first_frame()].2;
            let w = [0, 1, 2].map(|i| e.bind(jf.tool_p[i].sub(&o[i]), "w"));
            cache.insert(frame, w);
        }
        let c = match cache.get(&frame) {
            Some(w) if rotation => rotation_column(&jf, lay, full, w),
            _ => translation_column(&jf, lay, full),
        };
        entries.extend(c.into_iter().take(rows));
    }
    (e.stmts, entries)
}

/// A rotation column: `[a × (p_t − o_k); a]` with world axis `a` and `w = p_t − o_k`.
fn rotation_column(jf: &JacFrames, lay: &ErrorLayout, full: usize, w: &[Lin; 3]) -> [Lin; 6] {
    let axes = &jf.frames[ErrorComponent::frame_of(full) - lay.first_frame()].1;
    let a = &axes[ErrorComponent::of(full).axis()];
    [
        a[1].mul(&w[2]).sub(&a[2].mul(&w[1])),
        a[2].mul(&w[0]).sub(&a[0].mul(&w[2])),
        a[0].mul(&w[1]).sub(&a[1].mul(&w[0])),
        a[0].clone(),
        a[1].clone(),
        a[2].clone(),
    ]
}

/// Generated items of the error model for one robot.
pub struct ErrorItems {
    /// Items of the inherent impl.
    pub inherent: TokenStream,
    /// The `ErrorModel` impl.
    pub trait_impl: TokenStream,
}

/// The error-model items of one robot.
pub fn error_items(
    ident_ty: &syn::Ident,
    m: &DhModel,
    lay: &ErrorLayout,
    proven: &crate::prove::Proven,
) -> ErrorItems {
    let (pose, position) = (&proven.pose, &proven.position);
    let ta40_core::TargetFamilies {
        on_last_axis,
        off_axis,
        three,
    } = proven.targets;
    // DH rows (each frame has errors) and independent joints (the length of q).
    let (n, dof) = (m.rows(), m.dof());
    let ne = lay.n_errors();
    let all: Vec<usize> = (6 * lay.first_frame()..6 * (n + 1)).collect();
    let ids = all.iter().map(|&f| id_tokens(f));
    let kp = pose.kept.len();
    let kq = position.kept.len();
    let pose_ids = pose.kept.iter().map(|&f| id_tokens(f));
    let pos_ids = position.kept.iter().map(|&f| id_tokens(f));
    let pose_idx = pose.kept.iter().map(|&f| lay.slot(f));
    let pos_idx = position.kept.iter().map(|&f| lay.slot(f));

    // fk_with_errors: the chain with every E_k applied (AVX2 + FMA copy, then portable).
    let fkw_body = |batch_sincos: bool| {
        let mut e = Emitter::new("");
        e.batch_sincos = batch_sincos;
        q_lets(&mut e, m);
        let mut f = SymFrame::constant(&m.base);
        for k in 0..=n {
            if k > 0 {
                f = f.dh_step(&mut e, &m.joints[k - 1], &format!("q{k}"), k - 1);
            }
            if k >= lay.first_frame() {
                let (ef, _) = error_locals(&mut e, lay, k);
                f = f.then(&mut e, &ef);
            }
        }
        let t = f.then_const(&mut e, &m.tool);
        let stmts = e.stmts;
        let out = t.to_isometry();
        quote!(#(#stmts)* #out)
    };
    let fkw = {
        let (params, args) = signature(m, lay, true);
        let ret = quote!(::ta40_model::nalgebra::Isometry3<f64>);
        let fast = super::fast_copy(&params, &args, &ret, &fkw_body(true));
        let slow = fkw_body(false);
        quote!(#fast #slow)
    };
    let je = jacobian_body(m, lay, &all, 6, false);
    let je_at = jacobian_body(m, lay, &all, 6, true);
    let gp = jacobian_body(m, lay, &pose.kept, 6, false);
    let gp_at = jacobian_body(m, lay, &pose.kept, 6, true);
    let gq = jacobian_body(m, lay, &position.kept, 3, false);
    let gq_at = jacobian_body(m, lay, &position.kept, 3, true);
    let red_p = reduce_body(lay, pose);
    let red_q = reduce_body(lay, position);
    let exp_p = expand_body(lay, pose, ne);
    let exp_q = expand_body(lay, position, ne);
    let base_errors = lay.base_errors;
    let inherent = quote! {
        /// Whether `E_0` is modelled (false with `relative_to_base`).
        pub const BASE_ERRORS: bool = #base_errors;
        /// Length of the full error vector.
        pub const N_ERRORS: usize = #ne;
        /// Every entry of the full error vector, frame-major (x, y, z, s, r, p per frame).
        pub const ERROR_IDS: [::ta40_model::ErrorId; #ne] = [#(#ids),*];
        /// Independent errors for full-pose measurements (source §2.5).
        pub const POSE_KEPT: [::ta40_model::ErrorId; #kp] = [#(#pose_ids),*];
        /// Their positions in the full vector.
        pub const POSE_KEPT_INDICES: [usize; #kp] = [#(#pose_idx),*];
        /// Independent errors for position-only measurements (source §2.7).
        pub const POSITION_KEPT: [::ta40_model::ErrorId; #kq] = [#(#pos_ids),*];
        /// Their positions in the full vector.
        pub const POSITION_KEPT_INDICES: [usize; #kq] = [#(#pos_idx),*];

        /// Tool pose with errors, `B·E_0·A_1·E_1⋯A_n·E_n·T_tool` (Eq. 2.4.3), with the exact
        /// `E = Trans(x, y, z)·exp([ω]×)`, `ω = (p, s, r)`.
        #[allow(unused_variables, clippy::all)]
        pub fn fk_with_errors(q: &[f64; #dof], eps: &[f64; #ne]) -> ::ta40_model::nalgebra::Isometry3<f64> {
            #fkw
        }
        /// Identification Jacobian `J_e(q)` on the nominal chain (Eq. 2.4.5), unrolled.
        #[inline]
        #[allow(unused_variables, clippy::all)]
        pub fn error_jacobian(q: &[f64; #dof]) -> ::ta40_model::nalgebra::SMatrix<f64, 6, #ne> {
            #je
        }
        /// `∂X/∂ε` on the chain that includes `eps`.
        #[allow(unused_variables, clippy::all)]
        pub fn error_jacobian_at(q: &[f64; #dof], eps: &[f64; #ne]) -> ::ta40_model::nalgebra::SMatrix<f64, 6, #ne> {
            #je_at
        }
        /// `G_e(q)`, full pose: only the independent columns (Eq. 2.5.6).
        #[inline]
        #[allow(unused_variables, clippy::all)]
        pub fn independent_jacobian_pose(q: &[f64; #dof]) -> ::ta40_model::nalgebra::SMatrix<f64, 6, #kp> {
            #gp
        }
        /// `G_e` (full pose) on the chain that includes `eps`.
        #[allow(unused_variables, clippy::all)]
        pub fn independent_jacobian_pose_at(q: &[f64; #dof], eps: &[f64; #ne]) -> ::ta40_model::nalgebra::SMatrix<f64, 6, #kp> {
            #gp_at
        }
        /// `G_e(q)`, position only (rows Δp).
        #[inline]
        #[allow(unused_variables, clippy::all)]
        pub fn independent_jacobian_position(q: &[f64; #dof]) -> ::ta40_model::nalgebra::SMatrix<f64, 3, #kq> {
            #gq
        }
        /// `G_e` (position only) on the chain that includes `eps`.
        #[allow(unused_variables, clippy::all)]
        pub fn independent_jacobian_position_at(q: &[f64; #dof], eps: &[f64; #ne]) -> ::ta40_model::nalgebra::SMatrix<f64, 3, #kq> {
            #gq_at
        }
        /// `ε* = M ε`, full pose (Eq. 2.5.7–2.5.8 generalised).
        #[allow(clippy::all)]
        pub fn reduce_pose(eps: &[f64; #ne]) -> [f64; #kp] {
            #red_p
        }
        /// `ε* = M ε`, position only.
        #[allow(clippy::all)]
        pub fn reduce_position(eps: &[f64; #ne]) -> [f64; #kq] {
            #red_q
        }
        /// `ε*` (full pose) in the kept places of a zero full vector.
        pub fn expand_pose(eps: &[f64; #kp]) -> [f64; #ne] {
            #exp_p
        }
        /// `ε*` (position only) in the kept places of a zero full vector.
        pub fn expand_position(eps: &[f64; #kq]) -> [f64; #ne] {
            #exp_q
        }
    };
    let trait_impl = quote! {
        #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
        #[automatically_derived]
        impl ::ta40_model::ErrorModel for #ident_ty {
            const BASE_ERRORS: bool = #base_errors;
            const N_ERRORS: usize = #ne;
            const TARGET_FAMILIES: ::core::option::Option<::ta40_model::TargetFamilies> =
                ::core::option::Option::Some(::ta40_model::TargetFamilies {
                    on_last_axis: #on_last_axis,
                    off_axis: #off_axis,
                    three: #three,
                });
            type Errors = [f64; #ne];
            type ErrorJacobian = ::ta40_model::nalgebra::SMatrix<f64, 6, #ne>;
            type PoseErrors = [f64; #kp];
            type PoseJacobian = ::ta40_model::nalgebra::SMatrix<f64, 6, #kp>;
            type PositionErrors = [f64; #kq];
            type PositionJacobian = ::ta40_model::nalgebra::SMatrix<f64, 3, #kq>;
            fn error_ids() -> &'static [::ta40_model::ErrorId] { &Self::ERROR_IDS }
            fn kept(kind: ::ta40_model::Measurement) -> &'static [::ta40_model::ErrorId] {
                match kind {
                    ::ta40_model::Measurement::Pose => &Self::POSE_KEPT,
                    ::ta40_model::Measurement::Position => &Self::POSITION_KEPT,
                }
            }
            fn kept_indices(kind: ::ta40_model::Measurement) -> &'static [usize] {
                match kind {
                    ::ta40_model::Measurement::Pose => &Self::POSE_KEPT_INDICES,
                    ::ta40_model::Measurement::Position => &Self::POSITION_KEPT_INDICES,
                }
            }
            fn fk_with_errors(q: &[f64; #dof], eps: &[f64; #ne]) -> ::ta40_model::nalgebra::Isometry3<f64> {
                #ident_ty::fk_with_errors(q, eps)
            }
            #[inline]
            fn error_jacobian(q: &[f64; #dof]) -> Self::ErrorJacobian { #ident_ty::error_jacobian(q) }
            fn error_jacobian_at(q: &[f64; #dof], eps: &[f64; #ne]) -> Self::ErrorJacobian {
                #ident_ty::error_jacobian_at(q, eps)
            }
            fn reduce_pose(eps: &[f64; #ne]) -> [f64; #kp] { #ident_ty::reduce_pose(eps) }
            fn reduce_position(eps: &[f64; #ne]) -> [f64; #kq] { #ident_ty::reduce_position(eps) }
            fn expand_pose(eps: &[f64; #kp]) -> [f64; #ne] { #ident_ty::expand_pose(eps) }
            fn expand_position(eps: &[f64; #kq]) -> [f64; #ne] { #ident_ty::expand_position(eps) }
            #[inline]
            fn independent_jacobian_pose(q: &[f64; #dof]) -> Self::PoseJacobian {
                #ident_ty::independent_jacobian_pose(q)
            }
            #[inline]
            fn independent_jacobian_position(q: &[f64; #dof]) -> Self::PositionJacobian {
                #ident_ty::independent_jacobian_position(q)
            }
            fn independent_jacobian_pose_at(q: &[f64; #dof], eps: &[f64; #ne]) -> Self::PoseJacobian {
                #ident_ty::independent_jacobian_pose_at(q, eps)
            }
            fn independent_jacobian_position_at(q: &[f64; #dof], eps: &[f64; #ne]) -> Self::PositionJacobian {
                #ident_ty::independent_jacobian_position_at(q, eps)
            }
        }
    };
    ErrorItems {
        inherent,
        trait_impl,
    }
}

fn id_tokens(full: usize) -> TokenStream {
    let frame = ErrorComponent::frame_of(full) as u16;
    let c = quote::format_ident!("{}", format!("{:?}", ErrorComponent::of(full)));
    quote!(::ta40_model::ErrorId::new(#frame, ::ta40_model::ErrorComponent::#c))
}

/// Unrolled `ε* = M ε`.
fn reduce_body(lay: &ErrorLayout, red: &Reduction) -> TokenStream {
    let rows = red.rows.iter().map(|row| {
        let mut v = Lin::constant(0.0);
        for &(full, coef) in row {
            v = v.add(&Lin::var(&format!("e{}", lay.slot(full))).scale(coef));
        }
        v.to_tokens()
    });
    let used: std::collections::BTreeSet<usize> = red
        .rows
        .iter()
        .flatten()
        .map(|&(full, _)| lay.slot(full))
        .collect();
    let lets = used.iter().map(|&s| {
        let id = ident(&format!("e{s}"));
        quote!(let #id: f64 = eps[#s];)
    });
    quote!(#(#lets)* [#(#rows),*])
}

fn expand_body(lay: &ErrorLayout, red: &Reduction, ne: usize) -> TokenStream {
    let sets = red.kept.iter().enumerate().map(|(j, &full)| {
        let s = lay.slot(full);
        quote!(out[#s] = eps[#j];)
    });
    quote! {
        let mut out = [0.0f64; #ne];
        #(#sets)*
        out
    }
}

/// The kind a [`Reduction`] is for, as tokens (docs).
pub fn kind_name(k: Measurement) -> &'static str {
    match k {
        Measurement::Pose => "full pose",
        Measurement::Position => "position only",
    }
}
