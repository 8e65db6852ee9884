//! The standard Denavit–Hartenberg model every description is compiled into (source §2.3).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
pub use ta40_core::JointKind;
use ta40_core::SplitMix64;

/// One row of the standard DH table: `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)·K_i` (Eq. 2.3.2),
/// with `θ_i = q_i + theta` (revolute) or `d_i = q_i + d` (prismatic), and `K_i` the constant
/// [`DhJoint::post`] (identity for every row but the first of a snapped nearly parallel pair).
#[derive(Debug, Clone, PartialEq)]
pub struct DhJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// θ⁰ (rad).
    pub theta: f64,
    /// d⁰ (m).
    pub d: f64,
    /// a (m).
    pub a: f64,
    /// α (rad).
    pub alpha: f64,
    /// `[lower, upper]` in radians or metres; `None` = unlimited (continuous revolute).
    pub limits: Option<(f64, f64)>,
    /// `K_i`: a constant rigid transform after `Rx(α_i)`, from the snapped frame i to the frame
    /// on the true axis i+1 of a nearly parallel pair ([`crate::convert`], module docs);
    /// `None` for a plain DH row (every row of a DH table).
    pub post: Option<Isometry3<f64>>,
}

/// `T(q) = B · A_1(q_1) ⋯ A_n(q_n) · T_tool`.
#[derive(Debug, Clone, PartialEq)]
pub struct DhModel {
    /// The robot's name.
    pub name: String,
    /// The joints, base to tip.
    pub joints: Vec<DhJoint>,
    /// `B`: world → DH frame 0.
    pub base: Isometry3<f64>,
    /// `T_tool`: DH frame n → tool.
    pub tool: Isometry3<f64>,
}

impl DhJoint {
    /// θ_i and d_i at joint value `q` (Eq. 2.3.2 and 2.3.4).
    pub fn theta_d(&self, q: f64) -> (f64, f64) {
        self.kind.split(self.theta, self.d, q)
    }

    /// The link transform `A_i(q)` (Eq. 2.3.3, corrected as in DESIGN.md §5), times `K_i`
    /// when the row has one.
    pub fn transform(&self, q: f64) -> Isometry3<f64> {
        let (theta, d) = self.theta_d(q);
        let a = dh_transform(theta, d, self.a, self.alpha);
        match &self.post {
            Some(k) => a * k,
            None => a,
        }
    }
}

/// `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` as an isometry.
pub fn dh_transform(theta: f64, d: f64, a: f64, alpha: f64) -> Isometry3<f64> {
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha);
    let p = rz * Vector3::new(a, 0.0, d);
    Isometry3::from_parts(Translation3::from(p), rz * rx)
}

impl DhModel {
    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// World poses of DH frames 0…n at `q` (frame 0 = B).
    pub fn frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut t = self.base;
        let mut out = Vec::with_capacity(self.joints.len() + 1);
        out.push(t);
        for (j, &qi) in self.joints.iter().zip(q) {
            t *= j.transform(qi);
            out.push(t);
        }
        out
    }

    /// Tool pose in the world at `q` — a plain runtime product, used as an internal check.
    pub fn fk(&self, q: &[f64]) -> Isometry3<f64> {
        self.frames(q).last().copied().unwrap_or(self.base) * self.tool
    }

    /// A point inside the limits for the deterministic sample `k` of a pseudo-random sequence:
    /// used by the compile-time checks (no RNG dependency in the macro).
    pub fn sample_q(&self, k: u64) -> Vec<f64> {
        let mut s = SplitMix64::new(k.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 0x5851_f42d_4c95_7f2d);
        self.joints
            .iter()
            .map(|j| s.uniform(j.sample_range()))
            .collect()
    }
}

impl DhJoint {
    /// Range used when sampling configurations: the limits, or the kind's default without them
    /// ([`ta40_core::joint::CONTINUOUS_REVOLUTE_RANGE`]).
    pub fn sample_range(&self) -> (f64, f64) {
        self.kind.sample_range(self.limits)
    }
}
