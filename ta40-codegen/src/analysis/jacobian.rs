//! The error chain and its analytic identification Jacobian (Eq. 2.4.5).
//!
//! Exact error transform (agrees with Eq. 2.4.2 to first order):
//! `E_i = Trans(x, y, z) · Rot(exp([ω]×))`, `ω = (p, s, r)` — translate first, then rotate about the
//! translated origin, both in frame i. To first order this is `I + [ω]×` with translation (x, y, z).
//!
//! `J_e(q, ε)` is the exact derivative of the end-effector pose at `ε` with respect to `ε`, in the
//! world frame: `Δp = p(ε + δ) − p(ε)`, `R(ε + δ) = exp([δφ]×)·R(ε)`, `[Δp; δφ] = J_e δ + O(δ²)`.
//! At ε = 0 it is the nominal formula (translation column `[R_k e_j; 0]`, rotation column
//! `[(R_k e_j) × (p_t − o_k); R_k e_j]`). At ε ≠ 0, with `F_k = B·E_0·A_1⋯A_k` the frame *before* its
//! error (rotation `R_k`, origin `o_k`) and `(t_k, ω_k)` its error: translation column `[R_k e_j; 0]`,
//! rotation column `[u × (p_t − (o_k + R_k t_k)); u]` with `u = R_k·J_l(ω_k)·e_j`, where `J_l` is the
//! left Jacobian of SO(3) (`exp(ω + δ) = exp([J_l(ω) δ]×)·exp(ω) + O(δ²)`).

use super::ErrorComponent;
use crate::dh::DhModel;
use nalgebra::{DMatrix, Isometry3, Matrix3, Vector3};
pub use ta40_core::error_transform::rotation_vector;

/// The exact error transform of one frame (shared with the runtime: [`ta40_core::error_transform()`]).
/// `e` holds the frame's six entries `(x, y, z, s, r, p)`.
pub fn error_transform(e: &[f64]) -> Isometry3<f64> {
    ta40_core::error_transform(six(e))
}

/// One frame's six entries as an array (the callers slice `6k..6k + 6`).
fn six(e: &[f64]) -> &[f64; 6] {
    e.try_into().expect("a frame has six errors")
}

/// `T(q, ε) = B·E_0·A_1·E_1⋯A_n·E_n·T_tool` — the runtime reference for the generated code.
/// `q` holds the independent joints ([`DhModel::sample_q`]); `eps` is the full vector (6(n+1) entries, n = DH rows, frame-major; zeros in frame 0 for `relative_to_base`).
pub fn fk_with_errors(model: &DhModel, q: &[f64], eps: &[f64]) -> Isometry3<f64> {
    let n = model.rows();
    assert_eq!(
        q.len(),
        model.dof(),
        "fk_with_errors: q has {} entries, expected {}",
        q.len(),
        model.dof()
    );
    // One value per DH row, coupled rows derived (`q` holds the independent joints).
    let q = &model.row_values(q)[..];
    assert_eq!(
        eps.len(),
        6 * (n + 1),
        "fk_with_errors: ε must have 6(n+1) entries"
    );
    let mut t = model.base * error_transform(&eps[0..6]);
    for (i, (joint, &qi)) in model.joints.iter().zip(q).enumerate() {
        t = t * joint.transform(qi) * error_transform(&eps[6 * (i + 1)..6 * (i + 2)]);
    }
    t * model.tool
}

/// Left Jacobian of SO(3) (shared with the runtime: [`ta40_core::left_jacobian`]).
pub fn left_jacobian_so3(w: &Vector3<f64>) -> Matrix3<f64> {
    ta40_core::left_jacobian(w)
}

/// Analytic `J_e` (6 × 6(n+1), the columns of docs/design.md, rows `[Δp; δφ]` in the world frame), evaluated on
/// the chain `T(q, ε)` with `eps` (`None` = nominal). See the module documentation for the exact
/// error transform and the columns at ε ≠ 0.
pub fn error_jacobian(model: &DhModel, q: &[f64], eps: Option<&[f64]>) -> DMatrix<f64> {
    let n = model.rows();
    assert_eq!(
        q.len(),
        model.dof(),
        "error_jacobian: q has {} entries, expected {}",
        q.len(),
        model.dof()
    );
    // One value per DH row, coupled rows derived (`q` holds the independent joints).
    let q = &model.row_values(q)[..];
    if let Some(e) = eps {
        assert_eq!(
            e.len(),
            6 * (n + 1),
            "error_jacobian: ε must have 6(n+1) entries"
        );
    }
    let frame_eps = |k: usize| eps.map(|e| &e[6 * k..6 * k + 6]);

    // Frames before their errors, F_k, and the tool point.
    let mut pre = Vec::with_capacity(n + 1);
    let mut t = model.base;
    pre.push(t);
    for (k, (joint, &qk)) in model.joints.iter().zip(q).enumerate() {
        if let Some(e) = frame_eps(k) {
            t *= error_transform(e);
        }
        t *= joint.transform(qk);
        pre.push(t);
    }
    if let Some(e) = frame_eps(n) {
        t *= error_transform(e);
    }
    let p_t = (t * model.tool).translation.vector;

    let mut j = DMatrix::zeros(6, 6 * (n + 1));
    for (k, f) in pre.iter().enumerate() {
        let r = f.rotation.to_rotation_matrix();
        let r = r.matrix();
        let (centre, jl) = match frame_eps(k) {
            Some(e) => (
                f.translation.vector + r * Vector3::new(e[0], e[1], e[2]),
                r * left_jacobian_so3(&rotation_vector(six(e))),
            ),
            None => (f.translation.vector, *r),
        };
        let lever = p_t - centre;
        for c in ErrorComponent::ALL {
            let col = 6 * k + c.index();
            if c.is_rotation() {
                let u = jl.column(c.axis()).into_owned();
                let dp = u.cross(&lever);
                j.fixed_view_mut::<3, 1>(0, col).copy_from(&dp);
                j.fixed_view_mut::<3, 1>(3, col).copy_from(&u);
            } else {
                j.fixed_view_mut::<3, 1>(0, col)
                    .copy_from(&r.column(c.axis()));
            }
        }
    }
    j
}
