//! Compile-time classification of a 6R arm into its IK family (IK-Geo's families), from the DH
//! table: in standard DH, row i relates joint axis i (`z_{i−1}`) to axis i+1 (`z_i`) — they are
//! parallel when `sin α_i = 0` and intersect when they are not parallel and `a_i = 0`; three
//! axes i, i+1, i+2 meet in one point when both pairs intersect and `d_{i+1} = 0`. Only
//! consecutive axes are compared: the relation of any other pair changes with the joints between.
//!
//! Tolerances are scale-aware: a length counts as zero below [`REL_LENGTH_TOL`] times the arm's
//! reach ([`reach`]: the size of the arm itself, however its table is parametrised), an angle's sine below
//! [`SIN_TOL`] (dimensionless). The URDF conversion has already snapped axes parallel or meeting
//! within 1e-12 (sine, m) to exact DH values, so these only decide what a DH table leaves near.

use crate::dh::{DhModel, JointKind};
use crate::literal::exact_cos_sin;
pub use ta40_core::IkFamily;

/// A length below this fraction of the arm's characteristic length counts as zero.
pub const REL_LENGTH_TOL: f64 = 1e-9;
/// `|sin α|` below this counts as zero (parallel consecutive axes): one tolerance for Pieper's
/// test and the family classification.
pub use super::SIN_TOL;

/// The family and, in words, why (the generated docs and `IK_FAMILY_REASON`).
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The family.
    pub family: IkFamily,
    /// Why, naming the axes and the DH values that decided it.
    pub reason: String,
}

/// The arm's characteristic length (m): the largest |a_i|, |d_i| (never 0).
pub fn characteristic_length(m: &DhModel) -> f64 {
    let l = m
        .joints
        .iter()
        .map(|j| j.a.abs().max(j.d.abs()))
        .fold(0.0f64, f64::max);
    if l > 0.0 {
        l
    } else {
        f64::MIN_POSITIVE
    }
}

/// The arm's reach (m), the length every IK tolerance is relative to: the largest distance of
/// the tool point from the origin of DH frame 0 over the 64 configurations
/// [`DhModel::sample_q`] draws (those of the FK check), never below 1e-9·L. It measures the
/// arm, not its table: a nearly parallel pair with kilometre DH offsets `d_i` (that cancel in
/// the chain) has the reach of the arm it describes. `ta40_model::ik::reach` computes the same
/// at run time.
pub fn reach(m: &DhModel) -> f64 {
    let o0 = m.base.translation.vector;
    let r = (0..64)
        .map(|k| (m.fk(&m.sample_q(k)).translation.vector - o0).norm())
        .fold(0.0f64, f64::max);
    let floor = 1e-9 * characteristic_length(m);
    if r.is_finite() && r > floor {
        r
    } else {
        floor.max(f64::MIN_POSITIVE)
    }
}

/// The special relations of consecutive axes of a 6R table (axes numbered 1–6).
pub struct AxisRelations {
    /// `parallel[k]`: axes k+1 and k+2 parallel (row k+1: `sin α = 0`), k = 0…4.
    pub parallel: [bool; 5],
    /// `meet[k]`: axes k+1 and k+2 intersect (not parallel, `a = 0`).
    pub meet: [bool; 5],
    /// `zero_d[k]`: `d_{k+1} = 0` (row k).
    pub zero_d: [bool; 6],
}

/// The relations under the scale-aware tolerances.
pub fn relations(m: &DhModel) -> AxisRelations {
    let tol = REL_LENGTH_TOL * reach(m);
    let mut r = AxisRelations {
        parallel: [false; 5],
        meet: [false; 5],
        zero_d: [false; 6],
    };
    for (k, j) in m.joints.iter().take(6).enumerate() {
        r.zero_d[k] = j.d.abs() <= tol;
        if k < 5 {
            let s = exact_cos_sin(j.alpha).1;
            r.parallel[k] = s.abs() <= SIN_TOL;
            r.meet[k] = !r.parallel[k] && j.a.abs() <= tol;
        }
    }
    r
}

/// Classifies the arm (first family that holds, in [`IkFamily`]'s order).
pub fn classify(m: &DhModel) -> Classification {
    let none = |reason: String| Classification {
        family: IkFamily::NotSixR,
        reason,
    };
    if let Some(j) = m.joints.iter().find(|j| j.mimic.is_some()) {
        return none(format!(
            "joint `{}` is coupled (`<mimic>`): numerical IK only",
            j.name
        ));
    }
    if m.dof() != 6 {
        return none(format!(
            "{} joints (the analytic families are for six)",
            m.dof()
        ));
    }
    if let Some(j) = m.joints.iter().find(|j| match j.kind {
        JointKind::Revolute => false,
        JointKind::Prismatic => true,
    }) {
        return none(format!(
            "joint `{}` is prismatic (the analytic families are for six revolute joints)",
            j.name
        ));
    }
    let r = relations(m);
    let l = reach(m);
    let scale = format!(
        "lengths below {:.1e} m = {REL_LENGTH_TOL:.0e}·reach (reach = {l:.4} m) and |sin α| below {SIN_TOL:.0e} count as zero",
        REL_LENGTH_TOL * l
    );
    let found = |family: IkFamily, why: String| Classification {
        family,
        reason: format!("{why} ({scale})"),
    };
    if r.meet[3] && r.meet[4] && r.zero_d[4] {
        return found(
            IkFamily::SphericalWristEnd,
            "axes 4, 5, 6 meet in one point (a4 = a5 = 0, d5 = 0, sin α4, sin α5 ≠ 0)".into(),
        );
    }
    if r.meet[0] && r.meet[1] && r.zero_d[1] {
        return found(
            IkFamily::SphericalWristStart,
            "axes 1, 2, 3 meet in one point (a1 = a2 = 0, d2 = 0, sin α1, sin α2 ≠ 0)".into(),
        );
    }
    if let Some(k) = (0..4).find(|&k| r.parallel[k] && r.parallel[k + 1]) {
        let axes = format!(
            "axes {}, {}, {} are parallel (sin α{} = sin α{} = 0)",
            k + 1,
            k + 2,
            k + 3,
            k + 1,
            k + 2
        );
        if k == 1 && r.meet[4] && !r.parallel[0] && !r.parallel[3] {
            return found(
                IkFamily::ThreeParallelUr,
                format!("{axes} and axes 5, 6 intersect (a5 = 0, sin α5 ≠ 0)"),
            );
        }
        return found(IkFamily::ThreeParallel, axes);
    }
    if let Some(k) = (0..5).find(|&k| r.parallel[k]) {
        return found(
            IkFamily::TwoParallel,
            format!(
                "axes {} and {} are parallel (sin α{} = 0)",
                k + 1,
                k + 2,
                k + 1
            ),
        );
    }
    if let Some(k) = (0..5).find(|&k| r.meet[k]) {
        return found(
            IkFamily::TwoIntersecting,
            format!("axes {} and {} intersect (a{} = 0)", k + 1, k + 2, k + 1),
        );
    }
    found(
        IkFamily::General,
        "no two consecutive axes are parallel or intersect".into(),
    )
}
