//! Token generation: constants, straight-line FK and frames, the `Robot` impl.

pub mod errors;
pub mod frames;
pub mod hygiene;
pub mod symbolic;

use crate::attr::RobotAttr;
use crate::dh::{DhModel, JointKind};
use crate::load::Loaded;
use crate::prove::Proven;
use errors::{error_items, ErrorLayout};
use frames::unroll;
use nalgebra::Isometry3;
use proc_macro2::TokenStream;
use quote::quote;
use symbolic::lit;

/// Everything generated for one `#[derive(Robot)]`.
pub fn expand_robot(
    ident: &syn::Ident,
    attr: &RobotAttr,
    loaded: &Loaded,
    proven: &Proven,
) -> TokenStream {
    let m = &loaded.model;
    // Independent joints (the length of q) and DH rows (coupled `<mimic>` joints included).
    let (n, rows_n) = (m.dof(), m.rows());
    let layout = ErrorLayout {
        n: rows_n,
        base_errors: !attr.relative_to_base,
    };
    let errs = error_items(ident, m, &layout, proven);
    let (err_inherent, err_impl) = (errs.inherent, errs.trait_impl);
    let ik = crate::ik::ik_items(ident, m);
    let name = &m.name;
    // Embedding the file makes cargo rebuild when it changes; a failed derive's placeholder
    // (crate::fallback) may have no file to embed.
    let description = if loaded.abs_path.is_file() {
        let path = loaded.abs_path.to_string_lossy().into_owned();
        quote!(::core::include_str!(#path))
    } else {
        quote!("")
    };
    let joints = m.joints.iter().filter(|j| j.mimic.is_none()).map(|j| {
        let jn = &j.name;
        let kind = kind_tokens(j.kind);
        let limits = match j.limits {
            Some((lo, hi)) => {
                let (lo, hi) = (lit(lo), lit(hi));
                quote!(::core::option::Option::Some((#lo, #hi)))
            }
            None => quote!(::core::option::Option::None),
        };
        quote!(::ta40_model::JointSpec { name: #jn, kind: #kind, limits: #limits })
    });
    let independent = m.independent_rows();
    let row_joints = m.joints.iter().enumerate().map(|(r, j)| {
        let jn = &j.name;
        let kind = kind_tokens(j.kind);
        let (joint, mul, off) = match &j.mimic {
            Some(c) => (
                independent.iter().position(|&i| i == c.leader).unwrap_or(0),
                c.multiplier,
                c.offset,
            ),
            None => (
                independent.iter().position(|&i| i == r).unwrap_or(0),
                1.0,
                0.0,
            ),
        };
        let (mul, off) = (lit(mul), lit(off));
        let coupled = j.mimic.is_some();
        quote!(::ta40_model::RowJoint { name: #jn, kind: #kind, joint: #joint, multiplier: #mul, offset: #off, coupled: #coupled })
    });
    let rows = m.joints.iter().map(|j| {
        let kind = kind_tokens(j.kind);
        let (t, d, a, al) = (lit(j.theta), lit(j.d), lit(j.a), lit(j.alpha));
        let post = match &j.post {
            Some(k) => {
                let k = iso_tokens(k);
                quote!(::core::option::Option::Some(#k))
            }
            None => quote!(::core::option::Option::None),
        };
        quote!(::ta40_model::DhRow { kind: #kind, theta: #t, d: #d, a: #a, alpha: #al, post: #post })
    });
    let base = iso_tokens(&m.base);
    let tool = iso_tokens(&m.tool);
    let mut table_doc = dh_table_doc(m, &loaded.abs_path.to_string_lossy());
    // Say so wherever the table is not the URDF exactly (see crate::convert's snapping).
    for s in &loaded.snapped {
        let kept = match m.joints.get(s.frame - 1).and_then(|j| j.post) {
            Some(k) => format!(
                "the row of `{}` ends with the constant residual K_{} (a rotation of {:.3e} rad \
                 and {:.3e} m), so `fk`, `frames` and the error model equal the URDF exactly; \
                 DH frame {} is the frame after it, on the axis of `{}`",
                s.joints.0,
                s.frame,
                k.rotation.angle(),
                k.translation.vector.norm(),
                s.frame,
                s.joints.1
            ),
            None => "the residual is the identity to rounding".to_string(),
        };
        table_doc.push_str(&format!(
            "\n**Nearly parallel axes:** joints `{}` and `{}` are parallel within {:.3e} rad; the \
             DH table takes them as exactly parallel and {kept}.\n",
            s.joints.0, s.joints.1, s.angle
        ));
    }

    let fk = unroll(m, false, false);
    let fk_stmts = &fk.emitter.stmts;
    let fk_out = fk.tool.to_isometry();
    let fk_hom = fk.tool.to_homogeneous();
    let fast = unroll(m, false, true);
    let fast_stmts = &fast.emitter.stmts;
    let q_param = quote!(q: &[f64; #n]);
    let fast_fk = fast_copy(
        &q_param,
        &quote!(q),
        &quote!(::ta40_model::nalgebra::Isometry3<f64>),
        &fast_body(fast_stmts, &fast.tool.to_isometry()),
    );
    let fast_hom = fast_copy(
        &q_param,
        &quote!(q),
        &quote!(::ta40_model::nalgebra::Matrix4<f64>),
        &fast_body(fast_stmts, &fast.tool.to_homogeneous()),
    );

    let fr = unroll(m, true, false);
    let fr_stmts = &fr.emitter.stmts;
    let fr_out = fr.frames.iter().map(|f| f.to_isometry());
    let fast_fr = {
        let f = unroll(m, true, true);
        let out = f.frames.iter().map(|f| f.to_isometry());
        fast_copy(
            &q_param,
            &quote!(q),
            &quote!([::ta40_model::nalgebra::Isometry3<f64>; #rows_n + 1]),
            &fast_body(&f.emitter.stmts, &quote!([#(#out),*])),
        )
    };

    let file = attr.source.path();
    let kind = match attr.source {
        crate::attr::Source::Urdf { .. } => quote!(::ta40_model::DescriptionKind::Urdf),
        crate::attr::Source::Dh { .. } => quote!(::ta40_model::DescriptionKind::DhYaml),
    };
    let urdf_frames = urdf_frames_tokens(loaded);
    let n_urdf = if loaded.chain.is_some() {
        rows_n + 1
    } else {
        0
    };

    hygiene::prefix_locals(quote! {

        #[doc = #table_doc]
        #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
        #[automatically_derived]
        impl #ident {
            /// The robot's name from its description.
            pub const NAME: &'static str = #name;
            /// Number of independent joints (the length of q).
            pub const DOF: usize = #n;
            /// Number of DH rows: the moving joints of the chain, coupled (`<mimic>`) ones
            /// included; equal to `DOF` without them.
            pub const DH_ROWS: usize = #rows_n;
            /// The description file as the attribute names it.
            pub const DESCRIPTION_FILE: &'static str = #file;
            /// The description's text (embedded, so cargo rebuilds when the file changes).
            pub const DESCRIPTION: &'static str = #description;
            /// Where each DH frame sits in the source URDF (empty for a DH table).
            pub const URDF_FRAMES: [::ta40_model::UrdfFrame; #n_urdf] = [#(#urdf_frames),*];
            /// The independent joints' names, kinds and limits, base to tip (q order).
            pub const JOINTS: [::ta40_model::JointSpec; #n] = [#(#joints),*];
            /// Where each DH row's value comes from: `q_row = multiplier·q[joint] + offset`.
            pub const ROW_JOINTS: [::ta40_model::RowJoint; #rows_n] = [#(#row_joints),*];
            /// The standard DH table (θ⁰, d⁰, a, α in metres and radians; `post` = the constant
            /// residual `K_i` of a nearly parallel pair, else `None`).
            pub const DH: [::ta40_model::DhRow; #rows_n] = [#(#rows),*];
            /// Base transform B: world → DH frame 0.
            pub const BASE: ::ta40_model::nalgebra::Isometry3<f64> = #base;
            /// Tool transform T_tool: DH frame n → tool.
            pub const TOOL: ::ta40_model::nalgebra::Isometry3<f64> = #tool;

            /// Tool pose in the world, `B·A_1(q_1)⋯A_n(q_n)·T_tool` (Eq. 2.3.1), unrolled.
            ///
            /// On a CPU with AVX2 and FMA the joints' sines and cosines come from one
            /// `sin_cos_array_fma` call (within 1 ulp of `libm::sincos`), else from `libm`.
            #[inline]
            #[allow(unused_variables, clippy::all)]
            pub fn fk(q: &[f64; #n]) -> ::ta40_model::nalgebra::Isometry3<f64> {
                #fast_fk
                #(#fk_stmts)*
                #fk_out
            }

            /// The tool pose of [`Self::fk`] as the homogeneous matrix `[R p; 0 1]`: the same
            /// straight-line chain, without the rotation-matrix-to-quaternion conversion (a
            /// rotation matrix and a translation, what Pinocchio's `forwardKinematics` stores
            /// per joint).
            #[inline]
            #[allow(unused_variables, clippy::all)]
            pub fn fk_matrix(q: &[f64; #n]) -> ::ta40_model::nalgebra::Matrix4<f64> {
                #fast_hom
                #(#fk_stmts)*
                #fk_hom
            }

            /// World poses of DH frames 0…n (frame 0 = B), unrolled (sines and cosines as
            /// [`Self::fk`]'s).
            #[inline]
            #[allow(unused_variables, clippy::all)]
            pub fn frames(q: &[f64; #n]) -> [::ta40_model::nalgebra::Isometry3<f64>; #rows_n + 1] {
                #fast_fr
                #(#fr_stmts)*
                [#(#fr_out),*]
            }

            #err_inherent
        }

        #err_impl

        #ik

        #[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
        #[automatically_derived]
        impl ::ta40_model::Robot for #ident {
            const NAME: &'static str = #name;
            const DOF: usize = #n;
            const DH_ROWS: usize = #rows_n;
            const DESCRIPTION_KIND: ::ta40_model::DescriptionKind = #kind;
            const DESCRIPTION_FILE: &'static str = #file;
            const DESCRIPTION: &'static str = Self::DESCRIPTION;
            type Joints = [f64; #n];
            type Frames = [::ta40_model::nalgebra::Isometry3<f64>; #rows_n + 1];
            fn joints() -> &'static [::ta40_model::JointSpec] {
                &Self::JOINTS
            }
            fn dh() -> &'static [::ta40_model::DhRow] {
                &Self::DH
            }
            fn row_joints() -> &'static [::ta40_model::RowJoint] {
                &Self::ROW_JOINTS
            }
            fn base() -> ::ta40_model::nalgebra::Isometry3<f64> {
                Self::BASE
            }
            fn urdf_frames() -> &'static [::ta40_model::UrdfFrame] {
                &Self::URDF_FRAMES
            }
            fn tool() -> ::ta40_model::nalgebra::Isometry3<f64> {
                Self::TOOL
            }
            #[inline]
            fn fk(q: &[f64; #n]) -> ::ta40_model::nalgebra::Isometry3<f64> {
                #ident::fk(q)
            }
            #[inline]
            fn fk_matrix(q: &[f64; #n]) -> ::ta40_model::nalgebra::Matrix4<f64> {
                #ident::fk_matrix(q)
            }
            #[inline]
            fn frames(q: &[f64; #n]) -> Self::Frames {
                #ident::frames(q)
            }
        }
    })
}

/// The AVX2 + FMA copy of a generated function's body, run when the CPU has both: the same
/// straight-line code with all joint sines and cosines from one `sin_cos_array_fma` call at the
/// start (an [`Emitter::batch_sincos`](symbolic::Emitter::batch_sincos) unrolling). The body
/// is compiled inside a `#[target_feature]` function so that call inlines and its results stay
/// in registers (a plain call to it was slower than six `libm` calls: the FK is
/// latency-bound). `params` and `args` are the enclosing function's parameters and their names.
pub(crate) fn fast_copy(
    params: &TokenStream,
    args: &TokenStream,
    ret: &TokenStream,
    body: &TokenStream,
) -> TokenStream {
    quote! {
        #[cfg(target_arch = "x86_64")]
        {
            #[target_feature(enable = "avx2,fma")]
            #[allow(unused_variables, clippy::all)]
            #[allow(unused_unsafe)]
            unsafe fn fast(#params) -> #ret {
                // An explicit block: a user crate may deny `unsafe_op_in_unsafe_fn`.
                unsafe {
                    #body
                }
            }
            if ::ta40_model::__private::has_avx2_fma() {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                return unsafe { fast(#args) };
            }
        }
    }
}

/// Statements followed by the result expression.
pub(crate) fn fast_body(stmts: &[TokenStream], out: &TokenStream) -> TokenStream {
    quote!(#(#stmts)* #out)
}

/// `G_k` for every DH frame of a URDF-derived model: link frame in DH frame k, at q = 0.
fn urdf_frames_tokens(loaded: &Loaded) -> Vec<TokenStream> {
    let Some(chain) = &loaded.chain else {
        return Vec::new();
    };
    // Every row at 0, as the URDF's links at q = 0 (a coupled row's offset not applied).
    let zero = vec![0.0; loaded.model.rows()];
    let dh = loaded.model.frames_at_rows(&zero);
    chain
        .links
        .iter()
        .zip(chain.zero_link_poses())
        .zip(dh)
        .map(|(((link, out), l), f)| {
            let g = iso_tokens(&(f.inverse() * l));
            let up = out.as_ref().is_some_and(|j| chain.up_joints.contains(j));
            let out = match out {
                Some(j) => quote!(::core::option::Option::Some(#j)),
                None => quote!(::core::option::Option::None),
            };
            quote!(::ta40_model::UrdfFrame {
                link: #link,
                outgoing_joint: #out,
                outgoing_up: #up,
                link_in_dh: #g,
            })
        })
        .collect()
}

/// The joint kind as a path into the runtime.
fn kind_tokens(k: JointKind) -> TokenStream {
    match k {
        JointKind::Revolute => quote!(::ta40_model::JointKind::Revolute),
        JointKind::Prismatic => quote!(::ta40_model::JointKind::Prismatic),
    }
}

/// A `const` isometry expression.
fn iso_tokens(t: &Isometry3<f64>) -> TokenStream {
    let v = t.translation.vector;
    let q = t.rotation.quaternion();
    let (x, y, z) = (lit(v.x), lit(v.y), lit(v.z));
    let (w, i, j, k) = (lit(q.w), lit(q.i), lit(q.j), lit(q.k));
    quote! {
        ::ta40_model::nalgebra::Isometry3::from_parts(
            ::ta40_model::nalgebra::Translation3::new(#x, #y, #z),
            ::ta40_model::nalgebra::Unit::new_unchecked(
                ::ta40_model::nalgebra::Quaternion::new(#w, #i, #j, #k),
            ),
        )
    }
}

/// The generated docs: the DH table the description compiled into.
fn dh_table_doc(m: &DhModel, path: &str) -> String {
    let mut s = format!(
        "Generated from `{path}` (robot `{}`, {} joints, {} DH rows).\n\n| joint | type | θ⁰ (deg) | d (m) | a (m) | α (deg) | limits |\n|---|---|---|---|---|---|---|\n",
        m.name,
        m.dof(),
        m.rows()
    );
    for j in &m.joints {
        let kind = match j.kind {
            JointKind::Revolute => "R",
            JointKind::Prismatic => "P",
        };
        let lim = match (j.limits, j.kind) {
            _ if j.mimic.is_some() => {
                let c = j
                    .mimic
                    .as_ref()
                    .map_or((0, 1.0, 0.0), |c| (c.leader, c.multiplier, c.offset));
                format!("coupled: {}·q({}) + {}", c.1, m.joints[c.0].name, c.2)
            }
            (None, _) => "continuous".to_string(),
            (Some((lo, hi)), JointKind::Revolute) => {
                format!("{:.3}° … {:.3}°", lo.to_degrees(), hi.to_degrees())
            }
            (Some((lo, hi)), JointKind::Prismatic) => format!("{lo} m … {hi} m"),
        };
        s.push_str(&format!(
            "| {} | {kind} | {:.6} | {} | {} | {:.6} | {lim} |\n",
            j.name,
            j.theta.to_degrees(),
            j.d,
            j.a,
            j.alpha.to_degrees()
        ));
    }
    s
}
