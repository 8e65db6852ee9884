//! Validation before anything is emitted: the analytic elimination (DESIGN.md §4) and its
//! numerical proof (rank of the stacked identification Jacobian), for both measurement kinds.

use crate::analysis::{check_identifiability, eliminate, error_name, Measurement, Reduction};
use crate::dh::DhModel;
use crate::error::DescError;

/// Configurations stacked by the compile-time identifiability proof.
pub const PROOF_CONFIGS: usize = 30;

/// The two reductions, proven.
#[derive(Debug, Clone)]
pub struct Validated {
    pub pose: Reduction,
    pub position: Reduction,
}

/// Runs the elimination for both kinds and fails when the numerical rank disagrees.
pub fn validate(
    file: &str,
    model: &DhModel,
    relative_to_base: bool,
) -> Result<Validated, DescError> {
    let pose = eliminate(model, Measurement::Pose, relative_to_base);
    let position = eliminate(model, Measurement::Position, relative_to_base);
    for red in [&pose, &position] {
        let chk = check_identifiability(model, red, relative_to_base, PROOF_CONFIGS);
        if chk.numerical_rank != chk.analytic || chk.g_rank != chk.analytic {
            let kind = match red.kind {
                Measurement::Pose => "full-pose",
                Measurement::Position => "position-only",
            };
            let names: Vec<String> = chk.suspects.iter().map(|&i| error_name(i)).collect();
            return Err(DescError::new(
                file,
                format!(
                    "identifiability proof failed for {kind} measurements: the analytic elimination keeps {} errors, \
                     but the stacked identification Jacobian over {PROOF_CONFIGS} configurations has numerical rank {} \
                     (the kept columns G_e: rank {}); parameters concerned: {}",
                    chk.analytic,
                    chk.numerical_rank,
                    chk.g_rank,
                    if names.is_empty() { "(none singled out)".to_string() } else { names.join(", ") }
                ),
            ));
        }
    }
    Ok(Validated { pose, position })
}
