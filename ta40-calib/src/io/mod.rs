//! Reading and writing: measurement data (CSV, streamed or loaded), all-or-nothing outputs,
//! named values and rigid transforms in files, measurement-kind names, quoted messages.
//!
//! The bottom of the crate: depends on no other group.

pub mod atomic;
pub mod data;
pub mod kind;
pub mod message;
pub mod named;
pub mod output;
pub mod transform;
