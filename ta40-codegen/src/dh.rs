//! The standard Denavit–Hartenberg model every description is compiled into (source §2.3).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Whether a joint turns (θ varies) or slides (d varies).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
}

/// One row of the standard DH table: `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)` (Eq. 2.3.2),
/// with `θ_i = q_i + theta` (revolute) or `d_i = q_i + d` (prismatic).
#[derive(Debug, Clone, PartialEq)]
pub struct DhJoint {
    pub name: String,
    pub kind: JointKind,
    pub theta: f64,
    pub d: f64,
    pub a: f64,
    pub alpha: f64,
    /// `[lower, upper]` in radians or metres; `None` = unlimited (continuous revolute).
    pub limits: Option<(f64, f64)>,
}

/// `T(q) = B · A_1(q_1) ⋯ A_n(q_n) · T_tool`.
#[derive(Debug, Clone, PartialEq)]
pub struct DhModel {
    pub name: String,
    pub joints: Vec<DhJoint>,
    pub base: Isometry3<f64>,
    pub tool: Isometry3<f64>,
}

impl DhJoint {
    /// θ_i and d_i at joint value `q` (Eq. 2.3.2 and 2.3.4).
    pub fn theta_d(&self, q: f64) -> (f64, f64) {
        match self.kind {
            JointKind::Revolute => (q + self.theta, self.d),
            JointKind::Prismatic => (self.theta, q + self.d),
        }
    }

    /// The link transform `A_i(q)` (Eq. 2.3.3, corrected as in DESIGN.md §5).
    pub fn transform(&self, q: f64) -> Isometry3<f64> {
        let (theta, d) = self.theta_d(q);
        dh_transform(theta, d, self.a, self.alpha)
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
        let mut s = Lcg::new(k.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 0x5851_f42d_4c95_7f2d);
        self.joints
            .iter()
            .map(|j| {
                let (lo, hi) = j.sample_range();
                lo + (hi - lo) * s.next_unit()
            })
            .collect()
    }
}

impl DhJoint {
    /// Range used when sampling configurations: the limits, or a full turn / ±1 m without them.
    pub fn sample_range(&self) -> (f64, f64) {
        match (self.limits, self.kind) {
            (Some(l), _) => l,
            (None, JointKind::Revolute) => (-std::f64::consts::PI, std::f64::consts::PI),
            (None, JointKind::Prismatic) => (-1.0, 1.0),
        }
    }
}

/// A tiny deterministic generator (SplitMix64): reproducible samples in the macro without an RNG crate.
#[derive(Debug, Clone)]
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Self {
        Lcg(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
