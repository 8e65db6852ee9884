//! Numerical IK: damped least squares with Levenberg–Marquardt damping control, joint-limit
//! projection and deterministic restarts, over the generated FK and the geometric Jacobian.

// Matrix and polynomial code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

use super::jacobian::{geometric_jacobian, pose_residual, Jacobian, MAX_DOF};
use crate::{FixedVector, JointSpec, Robot, SplitMix64};
use core::fmt;
use nalgebra::{Isometry3, Vector3};

/// What the tool must reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// Full pose of the tool frame (world).
    Pose(Isometry3<f64>),
    /// Position of the tool point only (world); orientation free.
    Position(Vector3<f64>),
}

impl IkTarget {
    fn rows(&self) -> usize {
        match self {
            IkTarget::Pose(_) => 6,
            IkTarget::Position(_) => 3,
        }
    }

    /// `[Δp; δφ]` (δφ = 0 for a position target).
    pub fn residual(&self, actual: &Isometry3<f64>) -> [f64; 6] {
        match self {
            IkTarget::Pose(t) => pose_residual(t, actual),
            IkTarget::Position(p) => {
                let d = p - actual.translation.vector;
                [d.x, d.y, d.z, 0.0, 0.0, 0.0]
            }
        }
    }
}

/// Settings of the numerical solver. `Default` suits arms of about a metre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Converged when ‖Δp‖ ≤ this (m) …
    pub position_tolerance: f64,
    /// … and ‖δφ‖ ≤ this (rad; ignored for position targets).
    pub orientation_tolerance: f64,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Extra starts after the first, from deterministic pseudo-random configurations inside
    /// the limits (seeded by [`Self::rng_seed`]).
    pub restarts: usize,
    /// Seed of the deterministic random restarts.
    pub rng_seed: u64,
    /// Initial Levenberg–Marquardt damping λ (m²): the step solves `(J Jᵀ + λ I) y = e`, `Δq = Jᵀ y`.
    pub initial_damping: f64,
    /// Largest joint step per iteration (rad or m, max-norm); longer steps are scaled down.
    pub max_step: f64,
    /// Metres per radian when position and orientation residuals are weighed together.
    pub orientation_weight: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            position_tolerance: 1e-12,
            orientation_tolerance: 1e-12,
            max_iterations: 100,
            restarts: 16,
            rng_seed: 0x7a40_1c0d_e5ee_d001,
            initial_damping: 1e-3,
            max_step: 0.5,
            orientation_weight: 1.0,
        }
    }
}

/// A converged solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution<J> {
    /// The joint values found.
    pub q: J,
    /// ‖Δp‖ at `q` (m).
    pub position_residual: f64,
    /// ‖δφ‖ at `q` (rad; 0 for position targets).
    pub orientation_residual: f64,
    /// Iterations of the successful start.
    pub iterations: usize,
    /// Which start converged (0 = the seed).
    pub start: usize,
}

/// Why the numerical solver gave no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkError<J> {
    /// No start converged: the target is out of reach (or out of the limits). `best` is the
    /// configuration with the smallest residual found, and its residuals.
    Unreachable {
        /// The configuration with the smallest residual.
        best: J,
        /// Its position residual (m).
        position_residual: f64,
        /// Its orientation residual (rad).
        orientation_residual: f64,
    },
    /// The chain has more joints than [`MAX_DOF`].
    TooManyJoints(usize),
}

impl<J: fmt::Debug> fmt::Display for IkError<J> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::Unreachable {
                position_residual,
                orientation_residual,
                ..
            } => write!(
                f,
                "target not reached: best residual {position_residual:.3e} m, {orientation_residual:.3e} rad"
            ),
            IkError::TooManyJoints(n) => write!(f, "{n} joints: the solver handles at most {MAX_DOF}"),
        }
    }
}

impl<J: fmt::Debug> std::error::Error for IkError<J> {}

/// Numerical IK of `R` on its generated `frames` (FK and geometric Jacobian in one call).
///
/// The first start is `seed` (or the middle of the limits); then [`IkOptions::restarts`]
/// deterministic pseudo-random starts. Joint values stay inside the limits (each step is
/// projected onto them).
pub fn solve<R: Robot>(
    target: &IkTarget,
    opts: &IkOptions,
    seed: Option<&R::Joints>,
) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
    solve_with(R::joints(), geometric_jacobian::<R>, target, opts, seed)
}

/// Numerical IK over any chain: `eval(q)` returns the tool pose and the geometric Jacobian
/// (e.g. of the errored chain, see [`super::CalibratedChain`]).
pub fn solve_with<J: FixedVector>(
    joints: &[JointSpec],
    mut eval: impl FnMut(&J) -> (Isometry3<f64>, Jacobian),
    target: &IkTarget,
    opts: &IkOptions,
    seed: Option<&J>,
) -> Result<IkSolution<J>, IkError<J>> {
    let n = joints.len();
    if n > MAX_DOF {
        return Err(IkError::TooManyJoints(n));
    }
    let mut rng = SplitMix64::new(opts.rng_seed);
    let mut best: Option<(f64, J, [f64; 6])> = None;
    for start in 0..=opts.restarts {
        let q0 = match (start, seed) {
            (0, Some(s)) => *s,
            (0, None) => middle(joints),
            _ => random_q(joints, &mut rng),
        };
        let run = lm(joints, &mut eval, target, opts, project(joints, q0));
        if converged(target, opts, &run.2) {
            let (p, o) = norms(&run.2);
            return Ok(IkSolution {
                q: run.1,
                position_residual: p,
                orientation_residual: o,
                iterations: run.3,
                start,
            });
        }
        if best.as_ref().is_none_or(|b| run.0 < b.0) {
            best = Some((run.0, run.1, run.2));
        }
    }
    let (_, q, e) = best.expect("at least one start");
    let (p, o) = norms(&e);
    Err(IkError::Unreachable {
        best: q,
        position_residual: p,
        orientation_residual: o,
    })
}

fn norms(e: &[f64; 6]) -> (f64, f64) {
    let p = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    let o = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
    (p, o)
}

fn converged(target: &IkTarget, opts: &IkOptions, e: &[f64; 6]) -> bool {
    let (p, o) = norms(e);
    p <= opts.position_tolerance
        && (matches!(target, IkTarget::Position(_)) || o <= opts.orientation_tolerance)
}

fn cost(target: &IkTarget, opts: &IkOptions, e: &[f64; 6]) -> f64 {
    let w = opts.orientation_weight;
    let (p, o) = norms(e);
    match target {
        IkTarget::Pose(_) => p * p + w * w * o * o,
        IkTarget::Position(_) => p * p,
    }
}

/// One Levenberg–Marquardt run: (cost, q, residual, iterations).
fn lm<J: FixedVector>(
    joints: &[JointSpec],
    eval: &mut impl FnMut(&J) -> (Isometry3<f64>, Jacobian),
    target: &IkTarget,
    opts: &IkOptions,
    mut q: J,
) -> (f64, J, [f64; 6], usize) {
    let m = target.rows();
    let w = opts.orientation_weight;
    let (x, mut jac) = eval(&q);
    let mut e = target.residual(&x);
    let mut c = cost(target, opts, &e);
    let mut lambda = opts.initial_damping;
    let mut it = 0;
    while it < opts.max_iterations && !converged(target, opts, &e) {
        it += 1;
        // Weighted rows: orientation rows scaled by w.
        let row = |col: &[f64; 6], r: usize| if r >= 3 { w * col[r] } else { col[r] };
        let mut b = [0.0; 6];
        for r in 0..m {
            b[r] = if r >= 3 { w * e[r] } else { e[r] };
        }
        // Active set: a joint at a limit whose step points outwards is frozen and the step
        // recomputed with the others (plain clamping would stall against the limit).
        let mut free = [true; MAX_DOF];
        let mut dq = [0.0; MAX_DOF];
        let mut solved = false;
        for _ in 0..=jac.n {
            let mut a = [[0.0f64; 6]; 6];
            for (col, _) in jac.cols[..jac.n].iter().zip(&free).filter(|(_, f)| **f) {
                for r in 0..m {
                    let jr = row(col, r);
                    for s in 0..=r {
                        a[r][s] += jr * row(col, s);
                    }
                }
            }
            for r in 0..m {
                a[r][r] += lambda;
                for s in 0..r {
                    a[s][r] = a[r][s];
                }
            }
            let Some(y) = cholesky_solve(&mut a, &b, m) else {
                break;
            };
            solved = true;
            let mut blocked = false;
            for (i, col) in jac.cols[..jac.n].iter().enumerate() {
                dq[i] = if free[i] {
                    (0..m).map(|r| row(col, r) * y[r]).sum()
                } else {
                    0.0
                };
                if let (true, Some((lo, hi))) = (free[i], joints[i].limits) {
                    let v = q.as_ref()[i];
                    if (v >= hi && dq[i] > 0.0) || (v <= lo && dq[i] < 0.0) {
                        free[i] = false;
                        blocked = true;
                    }
                }
            }
            if !blocked {
                break;
            }
        }
        if !solved {
            lambda *= 10.0;
            continue;
        }
        let big = dq[..jac.n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let scale = if big > opts.max_step {
            opts.max_step / big
        } else {
            1.0
        };
        let mut qn = q;
        for (i, v) in qn.as_mut().iter_mut().enumerate() {
            *v += scale * dq[i];
        }
        let qn = project(joints, qn);
        let (xn, jn) = eval(&qn);
        let en = target.residual(&xn);
        let cn = cost(target, opts, &en);
        if cn < c {
            (q, e, c, jac) = (qn, en, cn, jn);
            lambda = (lambda * 0.1).max(1e-15);
        } else {
            lambda *= 10.0;
            if lambda > 1e6 {
                break;
            }
        }
    }
    (c, q, e, it)
}

/// Solves the damped normal equations held in the leading `m × m` block (`m` = 3 or 6, the
/// block symmetric) with nalgebra's Cholesky; `None` when not positive definite.
pub(super) fn cholesky_solve(a: &mut [[f64; 6]; 6], b: &[f64; 6], m: usize) -> Option<[f64; 6]> {
    let mut y = [0.0; 6];
    match m {
        3 => {
            let mat = nalgebra::Matrix3::from_fn(|i, j| a[i][j]);
            let x = mat
                .cholesky()?
                .solve(&nalgebra::Vector3::new(b[0], b[1], b[2]));
            y[..3].copy_from_slice(x.as_slice());
        }
        _ => {
            let mat = nalgebra::Matrix6::from_fn(|i, j| a[i][j]);
            let x = mat
                .cholesky()?
                .solve(&nalgebra::Vector6::from_column_slice(b));
            y.copy_from_slice(x.as_slice());
        }
    }
    y.iter().all(|v| v.is_finite()).then_some(y)
}

/// Clamps every joint with limits into them.
pub(super) fn project<J: FixedVector>(joints: &[JointSpec], mut q: J) -> J {
    for (v, j) in q.as_mut().iter_mut().zip(joints) {
        if let Some((lo, hi)) = j.limits {
            *v = v.clamp(lo, hi);
        }
    }
    q
}

fn middle<J: FixedVector>(joints: &[JointSpec]) -> J {
    let mut q = J::zeros();
    for (v, j) in q.as_mut().iter_mut().zip(joints) {
        *v = j.limits.map_or(0.0, |(lo, hi)| 0.5 * (lo + hi));
    }
    q
}

pub(super) fn random_q<J: FixedVector>(joints: &[JointSpec], rng: &mut SplitMix64) -> J {
    let mut q = J::zeros();
    for (v, j) in q.as_mut().iter_mut().zip(joints) {
        *v = rng.uniform(j.sample_range());
    }
    q
}
