//! What is observed and what is unknown: the measurement kinds (the solver's seam), the
//! parametrisations of the unknowns, residuals, and the run-time setups (targets, ballbar,
//! plane contacts).
//!
//! Depends on [`crate::io`] only.

pub mod measure;
pub mod param;
pub mod residual;
pub mod rigid;
pub mod sampling;
pub mod setup;
pub mod weights;
