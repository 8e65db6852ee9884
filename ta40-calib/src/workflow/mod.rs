//! Whole operations on top of the solver: campaigns, simulation, experiment planning, the
//! generalized (configuration- and load-dependent) model, validation, the calibrated model's
//! files (YAML, URDF) and the calibration of one data set.
//!
//! Depends on [`crate::io`], [`crate::model`] and [`crate::solve`].

pub mod calibrate;
pub mod campaign;
pub mod export_urdf;
pub mod extrapolation;
pub mod generalized;
pub mod model_io;
pub mod model_selection;
pub mod plan;
pub mod prepare;
pub mod simulate;
pub mod truth;
pub mod validate;
pub mod warning;
