//! The proof before anything is emitted: the analytic elimination and its
//! numerical proof (rank of the stacked identification Jacobian), for both measurement kinds.

use crate::analysis::{
    check_identifiability, eliminate, proof_configs, target_families, ErrorSpace, Measurement,
    Reduction,
};
use crate::dh::DhModel;
use crate::error::DescError;

/// Configurations stacked by the compile-time identifiability proof for small arms; larger ones
/// stack more ([`proof_configs`]: at least twice as many rows as error parameters).
pub const PROOF_CONFIGS: usize = crate::analysis::MIN_PROOF_CONFIGS;

/// The two reductions, proven.
#[derive(Debug, Clone)]
pub struct Proven {
    /// Full-pose reduction.
    pub pose: Reduction,
    /// Position-only reduction.
    pub position: Reduction,
    /// The run-time target families' counts (numerical rank, [`target_families`]).
    pub targets: ta40_core::TargetFamilies,
}

/// Runs the elimination for both kinds and fails when the numerical rank disagrees: the build
/// then stops with a message naming the description, the kind, both numbers and the errors
/// concerned, rather than generating a singular model.
pub fn prove(file: &str, model: &DhModel, relative_to_base: bool) -> Result<Proven, DescError> {
    let pose = eliminate(model, Measurement::Pose, relative_to_base);
    let position = eliminate(model, Measurement::Position, relative_to_base);
    let params = ErrorSpace::of(model, relative_to_base).existing().len();
    for red in [&pose, &position] {
        let configs = proof_configs(params, red.kind.rows());
        let chk = check_identifiability(model, red, relative_to_base, configs);
        if !chk.is_ok() {
            return Err(DescError::new(
                file,
                format!(
                    "identifiability proof failed: {}",
                    chk.message(&format!("robot `{}`", model.name))
                ),
            ));
        }
    }
    let targets = target_families(model, relative_to_base);
    Ok(Proven {
        pose,
        position,
        targets,
    })
}
