//! The serial-chain intermediate form: moving joints as lines in space, as a URDF describes them.
//!
//! `T(q) = Π_j (origin_j · motion_j(q_j)) · tip` where fixed joints are already merged into the
//! neighbouring `origin`s and `tip`.
//!
//! The chain may run up the URDF tree before it runs down (a humanoid's sole to its hand): a
//! joint traversed from its child link to its parent link enters inverted ([`Traversal::Up`]).
//! Its value q keeps the URDF joint's sign, limits and `<mimic>` rule; the inversion is carried
//! by the geometry alone: `(origin·motion(axis, q))⁻¹ = motion(−axis, q)·origin⁻¹`, so the chain
//! joint's axis is the URDF axis negated and the URDF `origin⁻¹` moves into the next joint's
//! origin (or the tip).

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
    /// Whether the URDF joint is traversed down (parent → child) or up the tree.
    pub traversal: Traversal,
}

/// How a chain joint's URDF joint is traversed from the base towards the tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Traversal {
    /// From the URDF parent link to the child link, as the file writes it: the frame after the
    /// motion is the child link's frame.
    Down,
    /// From the URDF child link to the parent link (the base lies below this joint in the
    /// tree): the URDF transform `origin·motion(axis, q)` inverted. q keeps the URDF joint's sign;
    /// [`ChainJoint::axis`] is the URDF axis negated. The frame after the motion is the parent
    /// link's frame moved by the URDF `<origin>`, which is kept here.
    Up {
        /// The URDF joint's `<origin>` (parent link → joint frame).
        urdf_origin: Isometry3<f64>,
    },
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
    /// For k = 0…n: the link that carries DH frame k (the base link, then the link each moving
    /// joint moves: its URDF child, or its URDF parent when traversed up) and the chain joint
    /// leaving it towards the tip (None at the tip link).
    pub links: Vec<(String, Option<String>)>,
    /// The joints of the path (moving or fixed) traversed up the tree, from the base link to the
    /// deepest common ancestor of base and tip, in chain order; empty for a chain down the tree.
    pub up_joints: Vec<String>,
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

    /// The pose of the link this joint moves (the link carried by the frame after the motion),
    /// in that frame: identity when traversed down (the child link), `origin⁻¹` when traversed
    /// up (the parent link).
    pub fn link_in_joint(&self) -> Isometry3<f64> {
        match self.traversal {
            Traversal::Down => Isometry3::identity(),
            Traversal::Up { urdf_origin } => urdf_origin.inverse(),
        }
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
            out.push(t * j.link_in_joint());
        }
        out
    }

    /// Whether any joint of the path (moving or fixed) is traversed up the URDF tree.
    pub fn runs_up(&self) -> bool {
        !self.up_joints.is_empty()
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
