//! Compensation with a generalized model (source Fig. 6 with `ε(q, w)`): the joint commands with
//! which the calibrated arm, carrying its load, reaches a target pose.
//!
//! The errors depend on the configuration, so the calibrated IK ([`CalibratedIk`]) is iterated:
//! `ε_k = ε(q_k, w)`, `q_{k+1}` = the calibrated IK of the target for `ε_k` (seeded with `q_k`),
//! until the commands change by less than 1e-12 rad (the map's contraction factor is the
//! generalized errors' sensitivity to q times the lever arms, ~10⁻³, so two or three rounds
//! suffice).

use super::model::Evaluator;
use crate::io::data::Load;
use nalgebra::Isometry3;
use ta40_model::ik::{AnalyticIk, CalibratedIk, IkError, IkSolution};
use ta40_model::ErrorModel;

/// At most this many fixed-point rounds.
pub const MAX_ROUNDS: usize = 12;

/// Joint commands reaching `target` with the model's errors at the commands and `load` (see the
/// module documentation). The solution's residuals are those of the calibrated arm at the final
/// commands; an unreachable target is an error with the best residual.
pub fn command<R: ErrorModel + AnalyticIk>(
    model: &Evaluator,
    target: &Isometry3<f64>,
    load: Option<&Load>,
    seed: Option<&R::Joints>,
) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
    let start = |eps: &R::Errors, seed: Option<&R::Joints>| {
        CalibratedIk::<R>::new(eps)?.solve(target, seed)
    };
    let mut sol = start(&model.errors::<R>(&target_seed::<R>(seed), load), seed)?;
    if seed.is_none() {
        // The first errors were taken at the zero configuration: redo from the solution.
        sol = start(&model.errors::<R>(&sol.q, load), Some(&sol.q))?;
    }
    for _ in 0..MAX_ROUNDS {
        let next = start(&model.errors::<R>(&sol.q, load), Some(&sol.q))?;
        let change = next
            .q
            .as_ref()
            .iter()
            .zip(sol.q.as_ref())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        sol = next;
        if change < 1e-12 {
            break;
        }
    }
    Ok(sol)
}

fn target_seed<R: ErrorModel>(seed: Option<&R::Joints>) -> R::Joints {
    seed.copied()
        .unwrap_or_else(<R::Joints as ta40_model::FixedVector>::zeros)
}
