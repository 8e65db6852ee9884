//! The standard Denavit–Hartenberg model every description is compiled into (source §2.3).

use nalgebra::Isometry3;
use ta40_core::SplitMix64;
pub use ta40_core::{dh_transform, DhRow, JointKind};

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
    /// A coupled joint (URDF `<mimic>`): the row's value is `multiplier·q_leader + offset` and
    /// it is not one of the model's independent joints; `None` for an independent joint.
    pub mimic: Option<Mimic>,
}

/// A coupling `q_row = multiplier·q_leader + offset` (URDF `<mimic joint multiplier offset>`),
/// with the leader resolved to an independent row (a mimic of a mimic is composed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Row (0-based, chain order) of the independent joint followed.
    pub leader: usize,
    /// m.
    pub multiplier: f64,
    /// o (rad or m, the follower's unit).
    pub offset: f64,
}

/// Row values from the independent joint values: an independent row takes the next value of
/// `q`, a coupled row `m·q_leader + o`. `mimic[r]` is row r's coupling; `q` has one value per
/// independent row (panics otherwise: callers pass `[f64; DOF]`-sized slices).
pub fn row_values(mimic: &[Option<Mimic>], q: &[f64]) -> Vec<f64> {
    let mut own = Vec::with_capacity(mimic.len());
    let mut next = q.iter();
    for m in mimic {
        own.push(match m {
            None => *next.next().expect("one joint value per independent joint"),
            Some(_) => 0.0,
        });
    }
    assert!(
        next.next().is_none(),
        "one joint value per independent joint"
    );
    for (r, m) in mimic.iter().enumerate() {
        if let Some(m) = m {
            own[r] = m.multiplier * own[m.leader] + m.offset;
        }
    }
    own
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

    /// The row's geometry, as the runtime reads it.
    pub fn row(&self) -> DhRow {
        DhRow {
            kind: self.kind,
            theta: self.theta,
            d: self.d,
            a: self.a,
            alpha: self.alpha,
            post: self.post,
        }
    }

    /// The link transform `A_i(q)` (Eq. 2.3.3, corrected: see the errata in docs/design.md), times `K_i`
    /// when the row has one.
    pub fn transform(&self, q: f64) -> Isometry3<f64> {
        self.row().transform(q)
    }
}

impl DhModel {
    /// Number of independent joints (the length of q): the rows without [`DhJoint::mimic`].
    pub fn dof(&self) -> usize {
        self.joints.iter().filter(|j| j.mimic.is_none()).count()
    }

    /// Number of DH rows n (coupled joints included): frames 0…n carry the errors.
    pub fn rows(&self) -> usize {
        self.joints.len()
    }

    /// Whether some row is a coupled (mimic) joint.
    pub fn is_coupled(&self) -> bool {
        self.joints.iter().any(|j| j.mimic.is_some())
    }

    /// The row of each independent joint, in q order.
    pub fn independent_rows(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&r| self.joints[r].mimic.is_none())
            .collect()
    }

    /// Row values from the independent joint values `q` ([`row_values`]).
    pub fn row_values(&self, q: &[f64]) -> Vec<f64> {
        let m: Vec<Option<Mimic>> = self.joints.iter().map(|j| j.mimic).collect();
        row_values(&m, q)
    }

    /// World poses of DH frames 0…n at the independent joint values `q` (frame 0 = B).
    pub fn frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        self.frames_at_rows(&self.row_values(q))
    }

    /// World poses of DH frames 0…n with every row's value given (coupling not applied).
    pub fn frames_at_rows(&self, rows: &[f64]) -> Vec<Isometry3<f64>> {
        let mut t = self.base;
        let mut out = Vec::with_capacity(self.joints.len() + 1);
        out.push(t);
        for (j, &qi) in self.joints.iter().zip(rows) {
            t *= j.transform(qi);
            out.push(t);
        }
        out
    }

    /// Tool pose in the world at `q` — a plain runtime product, used as an internal check.
    pub fn fk(&self, q: &[f64]) -> Isometry3<f64> {
        self.frames(q).last().copied().unwrap_or(self.base) * self.tool
    }

    /// Independent joint values inside their limits for the deterministic sample `k` of a
    /// pseudo-random sequence: used by the compile-time checks (no RNG dependency in the macro).
    /// Coupled rows are derived from these ([`Self::row_values`]), so the checks see the coupled
    /// system.
    pub fn sample_q(&self, k: u64) -> Vec<f64> {
        let mut s = SplitMix64::new(k.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 0x5851_f42d_4c95_7f2d);
        self.joints
            .iter()
            .filter(|j| j.mimic.is_none())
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
