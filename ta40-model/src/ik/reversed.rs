//! The analytic IK of a 6R arm whose first three axes meet in one point (a spherical wrist at
//! the start): the chain read backwards (tool to base) has its last three axes meeting, so the
//! model compiler emits the reversed arm's DH constants (`ta40-codegen`'s `ik::reversed`) and
//! this solver runs Pieper's method (Pieper 1968, [`super::pieper`]) on the inverted target.
//!
//! `T⁻¹ = B′·A′_1(q′_1)⋯A′_6(q′_6)·T′_tool` with `q′_k = −q_{7−k}`: the reversed arm's limits
//! are the original's negated and swapped (emitted with the constants), and the map preserves
//! joint-space distances, so "nearest to the seed first" holds unchanged.

use super::pieper::{solve as pieper_solve, PieperParams};
use super::solutions::Solutions;
use crate::JointSpec;
use nalgebra::Isometry3;

/// `q′_k = −q_{7−k}` (the map is its own inverse).
#[inline(always)]
fn reverse(q: &[f64; 6]) -> [f64; 6] {
    [-q[5], -q[4], -q[3], -q[2], -q[1], -q[0]]
}

/// All solutions for the world tool pose `target`: Pieper's solver on the reversed arm
/// (`k`, `reversed_joints`: its constants and limits) for `target⁻¹`, mapped back.
#[inline(always)]
pub fn solve(
    k: &PieperParams,
    reversed_joints: &[JointSpec],
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
) -> Solutions<[f64; 6]> {
    let rseed = seed.map(reverse);
    let rs = pieper_solve(k, reversed_joints, &target.inverse(), rseed.as_ref());
    let mut out = Solutions::new();
    for (i, q) in rs.iter().enumerate() {
        out.push_free(reverse(q), rs.free_joints(i));
    }
    // Joint k′ of the reversed arm is joint 5 − k (0-based).
    out.remap_free(|k| 5 - k);
    out
}

/// The 1D-search solver (`search1d`) on the reversed arm (axes 2 and 3 of the arm
/// intersecting: axes 4′ and 5′ of the reversed one), mapped back as [`solve`].
pub fn solve_search1d(
    p: &super::search1d::Search1dParams,
    reversed_joints: &[JointSpec],
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
) -> Solutions<[f64; 6]> {
    let rseed = seed.map(reverse);
    let rs = super::search1d::solve(p, reversed_joints, &target.inverse(), rseed.as_ref());
    let mut out = Solutions::new();
    for (i, q) in rs.iter().enumerate() {
        out.push_free(reverse(q), rs.free_joints(i));
    }
    // Joint k′ of the reversed arm is joint 5 − k (0-based).
    out.remap_free(|k| 5 - k);
    out
}
