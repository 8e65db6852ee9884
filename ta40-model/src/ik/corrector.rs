//! The corrector of the calibrated arm's continuation ([`super::CalibratedIk::solve_all`]):
//! Newton's method on a [`CalibratedChain`] with the 6×6 Jacobian factorised by nalgebra's LU
//! (partial pivoting), its position rows divided by the arm's reach so that metres and radians
//! weigh alike.
//!
//! The factorisation is reused while it contracts well (a chord step, the "simplified Newton"
//! iteration): a step is accepted from the old factors when it is at most a tenth of the one
//! before, otherwise the Jacobian at the current point is factorised and the step recomputed.
//! Either way the accepted steps must shrink by at least half each (the contraction θ the
//! certificate records), so they form a geometric series: the iterates stay within twice the
//! first step of the start and converge there — for full Newton steps to the only solution of
//! that ball (Newton–Mysovskikh, Deuflhard 2004 Thm 2.2). The joints' sines and cosines are turned
//! by a short series between iterations ([`CalibratedChain::turn`]), so an iteration costs one
//! walk of the chain plus, when it refactorises, one LU.
//!
//! Converged points are polished: Newton steps with fresh factors are taken while they exceed
//! [`POLISH`] rad (at most three) — near a singularity a residual of 1e-11 still leaves the
//! joints 1e-6 rad off, and the solver should return the configuration, not a neighbour.

use super::calibrated::{rigid_residual, CalibratedChain};
use super::jacobian::{Jacobian, MAX_DOF};
use super::pieper::Rigid;
use crate::ErrorModel;
use nalgebra::{Matrix6, Vector6, LU, U6};

/// Newton iterations per corrector.
pub(super) const ITERATIONS: usize = 8;
/// Steps below this (rad) are rounding: the contraction test ignores them.
const ROUNDING_STEP: f64 = 1e-11;
/// A chord step (old factors) is kept when it is at most this fraction of the step before.
const CHORD: f64 = 0.1;
/// A converged point whose next Newton step exceeds this (rad) takes it.
pub(super) const POLISH: f64 = 1e-10;
/// Most polishing steps.
const POLISH_STEPS: usize = 3;

/// A converged corrector.
#[derive(Debug, Clone, Copy)]
pub(super) struct Converged {
    /// The joints (the first `DOF` entries used).
    pub q: [f64; MAX_DOF],
    /// `[Δp; δφ]` at `q`.
    pub residual: [f64; 6],
    /// Largest contraction ratio of successive steps.
    pub contraction: f64,
    /// A lower bound on `σ_min / σ_max` of the reach-scaled Jacobian at the last factorisation
    /// ([`conditioning_bound`]).
    pub conditioning: f64,
}

/// The reach-scaled Jacobian `diag(1/reach, 1/reach, 1/reach, 1, 1, 1)·J`.
fn scaled(j: &Jacobian, reach: f64) -> Matrix6<f64> {
    Matrix6::from_fn(|r, c| {
        let v = j.cols[c][r];
        if r < 3 {
            v / reach
        } else {
            v
        }
    })
}

fn scaled_residual(e: &[f64; 6], reach: f64) -> Vector6<f64> {
    Vector6::new(e[0] / reach, e[1] / reach, e[2] / reach, e[3], e[4], e[5])
}

/// A lower bound on `σ_min/σ_max` of the 6×6 matrix `m` with determinant `det`: the five
/// largest singular values have `Σσ² ≤ ‖m‖²_F`, so their product is at most `(‖m‖²_F/5)^{5/2}`
/// (AM–GM) and `σ_min ≥ |det| / (‖m‖²_F/5)^{5/2}`; `σ_max ≤ ‖m‖_F`.
pub(super) fn conditioning_bound(m: &Matrix6<f64>, det: f64) -> f64 {
    let f2 = m.norm_squared();
    if f2 <= 0.0 {
        return 0.0;
    }
    let b = det.abs() / ((f2 / 5.0).powf(2.5) * f2.sqrt());
    if b.is_finite() {
        b
    } else {
        0.0
    }
}

fn amax(v: &Vector6<f64>) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Newton on `chain` from `q` to `target` (module docs): `None` when the first step exceeds
/// `radius` (max-abs, rad), a step is more than half the one before, a step is not finite, or
/// `|Δp| ≤ tol·reach` and `|δφ| ≤ tol` is not met within [`ITERATIONS`].
pub(super) fn correct<R: ErrorModel>(
    chain: &CalibratedChain<R>,
    q: &[f64; MAX_DOF],
    target: &Rigid,
    reach: f64,
    radius: f64,
    tol: f64,
) -> Option<Converged> {
    const N: usize = 6;
    let converged = |e: &[f64; 6]| {
        norm3(&e[..3]) <= tol * reach && norm3(&e[3..]) <= tol && e.iter().all(|v| v.is_finite())
    };
    let mut q = *q;
    let mut cs = chain.angles(&q[..N]);
    let (tool, jac) = chain.tool_and_jacobian_cs(&q[..N], &cs);
    let mut e = rigid_residual(target, &tool);
    let mut m = scaled(&jac, reach);
    let mut lu: LU<f64, U6, U6> = m.lu();
    let (mut prev, mut worst) = (f64::INFINITY, 0.0f64);
    let mut last_jac = jac;
    for it in 0..=ITERATIONS {
        if converged(&e) {
            let fresh = polish(
                chain, &lu, &last_jac, &mut q, &mut cs, &mut e, target, reach,
            );
            let conditioning = fresh.unwrap_or_else(|| conditioning_bound(&m, lu.determinant()));
            return Some(Converged {
                q,
                residual: e,
                contraction: worst,
                conditioning,
            });
        }
        if it == ITERATIONS {
            return None;
        }
        let rhs = scaled_residual(&e, reach);
        let mut dq = lu.solve(&rhs)?;
        let mut step = amax(&dq);
        // A chord step that contracts too little: refactorise at the current point.
        if it > 0 && step > CHORD * prev && step > ROUNDING_STEP {
            m = scaled(&last_jac, reach);
            lu = m.lu();
            dq = lu.solve(&rhs)?;
            step = amax(&dq);
        }
        if !step.is_finite() || (it == 0 && step > radius) {
            return None;
        }
        if it > 0 && step > ROUNDING_STEP {
            let theta = step / prev;
            if theta > 0.5 {
                return None;
            }
            worst = worst.max(theta);
        }
        prev = step;
        let before = q;
        for (v, d) in q.iter_mut().zip(dq.iter()) {
            *v += d;
        }
        chain.turn(&mut cs, &before[..N], &q[..N]);
        let (tool, jac) = chain.tool_and_jacobian_cs(&q[..N], &cs);
        e = rigid_residual(target, &tool);
        last_jac = jac;
    }
    None
}

/// Newton steps with fresh factors from a converged point while the step exceeds [`POLISH`]
/// (at most [`POLISH_STEPS`]), each kept only when it does not increase the scaled residual.
/// The stale factors `lu` decide first whether any is needed (a well-conditioned converged point
/// is left alone without a factorisation). Returns the conditioning bound at the last fresh
/// factorisation, if one was made.
#[allow(clippy::too_many_arguments)]
fn polish<R: ErrorModel>(
    chain: &CalibratedChain<R>,
    lu: &LU<f64, U6, U6>,
    jac: &Jacobian,
    q: &mut [f64; MAX_DOF],
    cs: &mut [(f64, f64); MAX_DOF],
    e: &mut [f64; 6],
    target: &Rigid,
    reach: f64,
) -> Option<f64> {
    const N: usize = 6;
    let dq = lu.solve(&scaled_residual(e, reach))?;
    if amax(&dq) <= POLISH || !dq.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut jac = *jac;
    let mut conditioning = None;
    for _ in 0..POLISH_STEPS {
        let m = scaled(&jac, reach);
        let lu = m.lu();
        conditioning = Some(conditioning_bound(&m, lu.determinant()));
        let Some(dq) = lu.solve(&scaled_residual(e, reach)) else {
            break;
        };
        if amax(&dq) <= POLISH || !dq.iter().all(|v| v.is_finite()) {
            break;
        }
        let mut p = *q;
        for (v, d) in p.iter_mut().zip(dq.iter()) {
            *v += d;
        }
        let mut pcs = *cs;
        chain.turn(&mut pcs, &q[..N], &p[..N]);
        let (tool, pj) = chain.tool_and_jacobian_cs(&p[..N], &pcs);
        let pe = rigid_residual(target, &tool);
        if scaled_residual(&pe, reach).norm() > scaled_residual(e, reach).norm() {
            break;
        }
        (*q, *cs, *e, jac) = (p, pcs, pe, pj);
    }
    conditioning
}

pub(super) fn norm3(v: &[f64]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
