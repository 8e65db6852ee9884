//! The serial-chain intermediate form: moving joints as lines in space, as a URDF describes them.
//!
//! `T(q) = Π_j (origin_j · motion_j(q_j)) · tip` where fixed joints are already merged into the
//! neighbouring `origin`s and `tip`.

use crate::dh::{JointKind, Mimic};
use nalgebra::{Isometry3, Unit, Vector3};

/// One moving joint of the chain.
#[derive(Debug, Clone)]
pub struct ChainJoint {
    /// The joint's name in the URDF.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Pose of the joint frame in the previous moving joint's child frame (fixed joints merged).
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Limits (rad or m); `None` for a continuous joint.
    pub limits: Option<(f64, f64)>,
    /// `<mimic>` with the leader resolved to an independent joint of this chain (its index in
    /// [`Chain::joints`]); `None` for an independent joint.
    pub mimic: Option<Mimic>,
}

/// A serial chain from a base link to a tip link.
#[derive(Debug, Clone)]
pub struct Chain {
    /// The robot's name.
    pub name: String,
    /// The moving joints, base to tip.
    pub joints: Vec<ChainJoint>,
    /// Tip pose in the last moving joint's child frame (fixed joints merged).
    pub tip: Isometry3<f64>,
    /// For k = 0…n: the link that carries DH frame k (the base link, then each moving joint's
    /// child) and the chain joint leaving it towards the tip (None at the tip link).
    pub links: Vec<(String, Option<String>)>,
}

/// A joint axis as a line in the base frame at q = 0.
#[derive(Debug, Clone, Copy)]
pub struct AxisLine {
    /// A point on the axis.
    pub point: Vector3<f64>,
    /// The axis direction (the joint's positive motion).
    pub dir: Unit<Vector3<f64>>,
}

impl ChainJoint {
    /// The joint's own motion at `q`: rotation about, or translation along, its axis.
    pub fn motion(&self, q: f64) -> Isometry3<f64> {
        self.kind.motion(&self.axis, q)
    }
}

impl Chain {
    /// Tip pose in the base frame at the independent joint values `q` (coupled joints follow
    /// their `<mimic>` rule) — the URDF's own chain, evaluated directly.
    pub fn fk(&self, q: &[f64]) -> Isometry3<f64> {
        let m: Vec<Option<Mimic>> = self.joints.iter().map(|j| j.mimic).collect();
        let rows = crate::dh::row_values(&m, q);
        let mut t = Isometry3::identity();
        for (j, &qi) in self.joints.iter().zip(&rows) {
            t = t * j.origin * j.motion(qi);
        }
        t * self.tip
    }

    /// World poses at q = 0 of the links in [`Chain::links`].
    pub fn zero_link_poses(&self) -> Vec<Isometry3<f64>> {
        let mut t = Isometry3::identity();
        let mut out = vec![t];
        for j in &self.joints {
            t *= j.origin;
            out.push(t);
        }
        out
    }

    /// Joint axes as lines in the base frame at q = 0, and the tip pose at q = 0.
    pub fn zero_lines(&self) -> (Vec<AxisLine>, Isometry3<f64>) {
        let mut t = Isometry3::identity();
        let mut lines = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            t *= j.origin;
            lines.push(AxisLine {
                point: t.translation.vector,
                dir: Unit::new_normalize(t.rotation * j.axis.into_inner()),
            });
        }
        (lines, t * self.tip)
    }
}
