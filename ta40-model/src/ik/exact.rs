//! Solutions of a family's solver run on a *snapped* table made exact on the arm's own chain.
//!
//! A nearly parallel pair of axes is compiled as exactly parallel with the constant residual
//! `K_i` kept in the row ([`crate::DhRow::post`]). The closed forms assume the exact parallels,
//! so the generated `ik_all` of such an arm runs its family's solver on the table without the
//! `K_i` (solutions off by about β·reach) and hands them here: Newton steps on the arm's full
//! FK (`R::fk`, `R::frames`, `K_i` included) make each one exact, or drop it.

use super::jacobian::{geometric_jacobian, pose_residual};
use super::solutions::{wrap_into_limits, Solutions};
use crate::Robot;
use nalgebra::{Isometry3, Matrix6, Vector6};

/// Newton iterations per solution (quadratic convergence from β·reach needs two or three).
const ITERATIONS: usize = 8;
/// Solutions closer than this (max-abs, rad) after polishing are one solution.
const DUPLICATE: f64 = 1e-6;

/// Each of `sols` (the family's solutions on the snapped table) polished by Newton steps on
/// the full FK of `R` until the tool is within `tol_p` m and `tol_p / reach` rad of `target`;
/// a solution that does not get there, leaves the joint limits or duplicates another is
/// dropped. The continuum flags ([`Solutions::free_joints`]) are kept; sorted by distance to
/// `seed` when given. `reach` is the arm's reach (m), which scales the orientation tolerance.
pub fn polish_exact<R: Robot<Joints = [f64; 6]>>(
    sols: &Solutions<[f64; 6]>,
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
    tol_p: f64,
    reach: f64,
) -> Solutions<[f64; 6]> {
    let tol_o = tol_p / reach.max(f64::MIN_POSITIVE);
    let mut out = Solutions::new();
    for (i, q0) in sols.iter().enumerate() {
        let Some(q) = newton::<R>(q0, target, tol_p, tol_o) else {
            continue;
        };
        let mut w = [0.0; 6];
        let inside =
            R::joints().iter().zip(&q).zip(&mut w).all(|((j, v), o)| {
                match wrap_into_limits(j, *v, Some(*v)) {
                    Some(x) => {
                        *o = x;
                        true
                    }
                    None => false,
                }
            });
        if inside {
            out.push_unique_free(w, DUPLICATE, sols.free_joints(i));
        }
    }
    if let Some(s) = seed {
        out.sort_by_distance(s);
    }
    out
}

/// Newton on `R::fk` from `q` (steps by SVD least squares, so a singular pose still moves
/// within its continuum); `None` without convergence.
fn newton<R: Robot<Joints = [f64; 6]>>(
    q: &[f64; 6],
    target: &Isometry3<f64>,
    tol_p: f64,
    tol_o: f64,
) -> Option<[f64; 6]> {
    let mut q = *q;
    for _ in 0..=ITERATIONS {
        let (tool, j) = geometric_jacobian::<R>(&q);
        let e = pose_residual(target, &tool);
        let pr = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        let or = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
        if pr <= tol_p && or <= tol_o {
            return Some(q);
        }
        if !(pr.is_finite() && or.is_finite()) {
            return None;
        }
        let m = Matrix6::from_fn(|r, c| j.cols[c][r]);
        let dq = m.svd(true, true).solve(&Vector6::from(e), 1e-12).ok()?;
        for (v, d) in q.iter_mut().zip(dq.iter()) {
            *v += d;
        }
    }
    None
}
