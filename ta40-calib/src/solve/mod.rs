//! Identification: the stacked system and its QR, robust losses, the iteration, diagnostics
//! (identifiability, redundancy), registration of the tracker frame, plausibility checks and
//! the elimination of unidentifiable parameters.
//!
//! Depends on [`crate::io`] and [`crate::model`].

pub mod diagnostics;
pub mod eliminate;
pub mod frame;
pub mod identify;
pub mod plausibility;
pub(crate) mod qr;
pub mod redundancy;
pub mod register;
pub mod robust;
pub mod scale;
pub mod system;
pub mod tool_offset;
