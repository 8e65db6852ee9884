//! Helpers shared by the integration tests.
#![allow(dead_code)]

#[cfg(feature = "cli")]
pub mod cli;
pub mod truth;

#[cfg(feature = "cli")]
pub use cli::bin;
