//! The analytic redundancy elimination (source §2.5–2.7, generalised; the rules and their
//! proof are stated in docs/design.md, "Elimination rules").
//!
//! The reduction is kept as one linear row per full-vector index, `ε*_j = Σ c·ε_i`, starting from
//! the identity. Removing an error whose column satisfies `J_j = Σ_k a_k J_k` (the kept columns
//! `J_k`) adds `a_k · row_j` to every `row_k`, so `Σ_j J_j ε*_j` is unchanged at every step and at
//! the end `J_e ε = G_e ε*` holds exactly (to rounding) for every ε and q — Eq. 2.5.6.
//!
//! Column identities used (frame i−1 in terms of frame i, `c = cos α_i`, `s = sin α_i`, `a = a_i`;
//! they follow from `z_{i−1} = s·y_i + c·z_i` and `o_i − o_{i−1} = a·x_i + d_i·z_{i−1}`):
//! * `J_z,(i−1) = s·J_y,i + c·J_z,i` (Eq. 2.5.2), every joint;
//! * `J_r,(i−1) = a·c·J_y,i − a·s·J_z,i + s·J_s,i + c·J_r,i` (Eq. 2.5.3), every joint;
//! * prismatic joint i (θ_i constant): `x_{i−1} = cθ·x_i − sθ·c·y_i + sθ·s·z_i` and
//!   `y_{i−1} = sθ·x_i + cθ·c·y_i − cθ·s·z_i`, hence the same for the translation columns.
//!
//! A row with a constant `K_i = (R, t)` after `Rx(α_i)` (a snapped nearly parallel pair,
//! [`crate::dh::DhJoint::post`]): the identities above give frame i−1's columns in terms of the
//! frame *before* `K_i` (call it frame i′), and frame i′'s columns are those of frame i through the
//! adjoint of `K_i⁻¹`: an error `(v, ω)` of frame i′ is the error `(Rᵀ(v + ω × t), Rᵀω)` of frame
//! i (`F_i′·E·K = F_i′·K·(K⁻¹·E·K)`), so `J_c,i′ = Σ_k R_jk J_k,i` for a translation along
//! axis j, plus `Σ_k (Rᵀ(e_j × t))_k J_{translation k},i` for a rotation about axis j. The walk
//! back below maps the point through `K_i` likewise.
//!
//! Position only, measured point `P` (tool origin, `p_tool` in frame n):
//! * rotation column of frame n, position rows: `R_n (e_j × p_tool)`, i.e. `t*_n += ω_n × p_tool`;
//! * while joint i is revolute and `P` — constant in frame i — is on joint i's axis, `P = h·z_{i−1}`
//!   from `o_{i−1}` and `J_s,(i−1) = h·J_x,(i−1)`, `J_p,(i−1) = −h·J_y,(i−1)` (Eq. 2.6.2–2.6.3).

use super::{ErrorComponent, ErrorSpace, Measurement, Reduction};
use crate::dh::{DhModel, JointKind};
use nalgebra::{Isometry3, Vector3};
use std::collections::BTreeMap;

/// Distance, as a fraction of the arm's [`super::characteristic_length`] L (so: metres for an
/// arm of metre size), within which the measured point counts as lying on a joint axis in the
/// position-only walk back: far above the rounding of a converted URDF (the converter snaps to
/// 1e-13·L) and far below any offset a real arm is built with. It matches [`super::RANK_RTOL`]:
/// an offset δ leaves the folded columns independent only by about δ/L. Relative, so that an arm
/// scaled by 1e-9 or 3e5 gets the same counts.
pub const ON_AXIS_TOL: f64 = 1e-9;

/// Fold coefficients smaller than this are rounding noise (e.g. `cos(π/2) ≈ 6e-17`) and dropped,
/// as are trigonometric values of that size.
pub const COEF_EPS: f64 = 1e-14;

/// `(sin, cos)` with rounding noise at multiples of π/2 snapped to exact 0 / ±1.
fn sin_cos(x: f64) -> (f64, f64) {
    let snap = |v: f64| {
        if v.abs() < COEF_EPS {
            0.0
        } else if (v.abs() - 1.0).abs() < COEF_EPS {
            v.signum()
        } else {
            v
        }
    };
    let (s, c) = x.sin_cos();
    (snap(s), snap(c))
}

/// Linear rows over the full vector, one per full index; `None` = removed or not a parameter.
struct Rows(Vec<Option<BTreeMap<usize, f64>>>);

impl Rows {
    fn new(space: &ErrorSpace) -> Rows {
        Rows(
            (0..space.len())
                .map(|i| space.exists(i).then(|| BTreeMap::from([(i, 1.0)])))
                .collect(),
        )
    }

    /// Removes error `from` (if it is still a parameter), folding `coef · row(from)` into each
    /// target row: `J_from = Σ coef·J_to`. A zero coefficient adds nothing (a zero column, such as
    /// a frame-n rotation with the point at frame n's origin, is simply removed).
    fn fold(&mut self, from: usize, targets: &[(usize, f64)]) {
        let Some(src) = self.0[from].take() else {
            return;
        };
        for &(to, coef) in targets {
            if coef == 0.0 {
                continue;
            }
            let dst = self.0[to]
                .as_mut()
                .expect("fold target must be a kept error (rules fold only into kept columns)");
            for (&i, &v) in &src {
                *dst.entry(i).or_insert(0.0) += coef * v;
            }
        }
    }

    fn into_reduction(self, kind: Measurement) -> Reduction {
        let mut kept = Vec::new();
        let mut rows = Vec::new();
        for (i, row) in self.0.into_iter().enumerate() {
            if let Some(row) = row {
                kept.push(i);
                rows.push(
                    row.into_iter()
                        .filter(|&(j, c)| j == i || c.abs() >= COEF_EPS)
                        .collect(),
                );
            }
        }
        Reduction { kind, kept, rows }
    }
}

/// The analytic elimination rules for `kind`; with `relative_to_base`, frame 0 has no errors and
/// nothing is folded from it.
pub fn eliminate(model: &DhModel, kind: Measurement, relative_to_base: bool) -> Reduction {
    let space = ErrorSpace::of(model, relative_to_base);
    let n = model.rows();
    let mut rows = Rows::new(&space);
    use ErrorComponent::{P, R, S, X, Y, Z};

    // Full-pose sweep, base to tip: fold frame i−1 into frame i (through K_i when the row has
    // one).
    for (idx, joint) in model.joints.iter().enumerate() {
        let (prev, cur) = (idx, idx + 1);
        let (s, c) = sin_cos(joint.alpha);
        let a = joint.a;
        let fold = |rows: &mut Rows, from: usize, to: &[(ErrorComponent, f64)]| {
            let to: Vec<(usize, f64)> = through_post(joint.post.as_ref(), to)
                .into_iter()
                .map(|(comp, v)| (comp.at(cur), v))
                .collect();
            rows.fold(from, &to);
        };
        fold(&mut rows, Z.at(prev), &[(Y, s), (Z, c)]);
        fold(
            &mut rows,
            R.at(prev),
            &[(Y, a * c), (Z, -a * s), (S, s), (R, c)],
        );
        match joint.kind {
            JointKind::Revolute => {}
            // A slide also absorbs frame i−1's translations across its axis (for a general θ_i).
            JointKind::Prismatic => {
                let (st, ct) = sin_cos(joint.theta);
                fold(&mut rows, X.at(prev), &[(X, ct), (Y, -st * c), (Z, st * s)]);
                fold(&mut rows, Y.at(prev), &[(X, st), (Y, ct * c), (Z, -ct * s)]);
            }
        }
    }

    if !kind.has_orientation() {
        // Frame n's rotations act on the point only through ω_n × p_tool.
        let p = model.tool.translation.vector;
        rows.fold(S.at(n), &[(X.at(n), p.z), (Z.at(n), -p.x)]);
        rows.fold(R.at(n), &[(X.at(n), -p.y), (Y.at(n), p.x)]);
        rows.fold(P.at(n), &[(Y.at(n), -p.z), (Z.at(n), p.y)]);

        // Walk back while the point is on a revolute joint's axis.
        let mut point = p; // P in frame i
        let tol = ON_AXIS_TOL * super::characteristic_length(model);
        for (idx, joint) in model.joints.iter().enumerate().rev() {
            let Some(h) = on_axis_height(joint, &point, tol) else {
                break;
            };
            // Frame i−1 = idx. With relative_to_base and i = 1 these do not exist: fold() does
            // nothing.
            let prev = idx;
            rows.fold(S.at(prev), &[(X.at(prev), h)]);
            rows.fold(P.at(prev), &[(Y.at(prev), -h)]);
            point = Vector3::new(0.0, 0.0, h);
        }
    }
    let red = rows.into_reduction(kind);
    if model.is_coupled() {
        super::coupled::fold_coupled(model, red, space.existing().len())
    } else {
        red
    }
}

/// Columns of the frame before `K` (module docs), given as `(component, coefficient)`, in terms
/// of the frame after it: unchanged without `K`.
fn through_post(
    post: Option<&Isometry3<f64>>,
    targets: &[(ErrorComponent, f64)],
) -> Vec<(ErrorComponent, f64)> {
    let Some(k) = post else {
        return targets.to_vec();
    };
    let r = k.rotation.to_rotation_matrix().into_inner();
    let t = k.translation.vector;
    // Coefficients by axis: translations (v) and rotations (ω) of the frame after K.
    let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
    for &(comp, coef) in targets {
        let e = Vector3::ith(comp.axis(), 1.0);
        if comp.is_rotation() {
            w += r.transpose() * e * coef;
            v += r.transpose() * e.cross(&t) * coef;
        } else {
            v += r.transpose() * e * coef;
        }
    }
    ErrorComponent::ALL
        .into_iter()
        .map(|comp| {
            let c = if comp.is_rotation() { w } else { v };
            (comp, c[comp.axis()])
        })
        .filter(|&(_, c)| c != 0.0)
        .collect()
}

/// For a revolute joint i and a point `p` fixed in frame i: if the point lies on joint i's axis
/// (z_{i−1} through o_{i−1}) within `tol` ([`ON_AXIS_TOL`]·L), its coordinate h along that axis
/// from o_{i−1}.
fn on_axis_height(joint: &crate::dh::DhJoint, p: &Vector3<f64>, tol: f64) -> Option<f64> {
    match joint.kind {
        JointKind::Revolute => {}
        // A slide moves the point along its axis: the walk stops.
        JointKind::Prismatic => return None,
    }
    // Frame i−1 coordinates at θ = 0: Tz(d)·Tx(a)·Rx(α)·K_i·p; the axis test does not depend
    // on θ.
    let p = &match &joint.post {
        Some(k) => k * nalgebra::Point3::from(*p),
        None => nalgebra::Point3::from(*p),
    }
    .coords;
    let (s, c) = sin_cos(joint.alpha);
    let v = Vector3::new(
        joint.a + p.x,
        c * p.y - s * p.z,
        joint.d + s * p.y + c * p.z,
    );
    (v.x.hypot(v.y) <= tol).then_some(v.z)
}
