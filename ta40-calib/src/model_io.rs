//! The calibrated model as YAML: robot, measurement kind, the identified `ε*` with names,
//! values and σ, and the full expanded `ε` that `fk_with_errors` takes.
//!
//! Reading checks the file against the robot type: unknown fields are rejected, and the robot
//! name, the base-error option and every parameter name must match `R`.
//!
//! ```yaml
//! robot: TA-40
//! kind: pose
//! base_errors: true
//! method: levenberg-marquardt
//! poses: 200
//! sigma0: 1.01
//! converged: true
//! parameters:
//! - name: εx0
//!   value: 0.00091
//!   sigma: 2.1e-6
//! # …
//! errors:
//! - name: εx0
//!   value: 0.00091
//! # …
//! registration: null
//! ```

use crate::identify::{Identification, Method};
use crate::kind::serde_kind;
use crate::named::{check_robot, named_values, values_for, NamedValue};
use crate::output::{self, Overwrite};
use crate::transform::RigidTransform;
use crate::Error;
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use std::path::Path;
use ta40_model::{ErrorModel, FixedVector, Measurement};

/// One identified parameter in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterRecord {
    pub name: String,
    pub value: f64,
    pub sigma: f64,
}

/// A calibration result as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibratedModel {
    pub robot: String,
    #[serde(with = "serde_kind")]
    pub kind: Measurement,
    pub base_errors: bool,
    pub method: Method,
    /// Poses the identification used.
    pub poses: usize,
    /// A-posteriori σ of unit weight.
    pub sigma0: f64,
    pub converged: bool,
    /// `ε*` in the order of [`ErrorModel::kept`].
    pub parameters: Vec<ParameterRecord>,
    /// The full `ε = expand(ε*)`.
    pub errors: Vec<NamedValue>,
    /// The tracker registration applied to the data before identification, if any:
    /// `p_tracker = T·p_world`.
    pub registration: Option<RigidTransform>,
}

impl CalibratedModel {
    /// The record of an identification (an error when its public fields were made
    /// inconsistent, see [`Identification::errors`]).
    pub fn from_identification<R: ErrorModel>(id: &Identification<R>) -> Result<Self, Error> {
        Ok(CalibratedModel {
            robot: R::NAME.into(),
            kind: id.kind,
            base_errors: R::BASE_ERRORS,
            method: id.method,
            poses: id.diagnostics.poses,
            sigma0: id.sigma0,
            converged: id.converged,
            parameters: id
                .parameters()
                .iter()
                .map(|p| ParameterRecord {
                    name: p.id.name(),
                    value: p.value,
                    sigma: p.sigma,
                })
                .collect(),
            errors: named_values(R::error_ids(), id.errors()?.as_ref()),
            registration: None,
        })
    }

    /// Records the registration used.
    pub fn with_registration(mut self, tracker_from_world: &Isometry3<f64>) -> Self {
        self.registration = Some(tracker_from_world.into());
        self
    }

    pub fn to_yaml(&self) -> String {
        output::to_yaml(self)
    }

    /// Writes the YAML to a new file (see [`Overwrite`]).
    pub fn write_yaml(&self, path: impl AsRef<Path>, overwrite: Overwrite) -> Result<(), Error> {
        output::write_yaml(path.as_ref(), self, overwrite)
    }

    /// Parses and checks a model for robot `R` (`path` only names the source in errors).
    pub fn from_yaml<R: ErrorModel>(text: &str, path: &Path) -> Result<Self, Error> {
        let m: CalibratedModel = output::parse_yaml(text, path)?;
        m.check::<R>()?;
        Ok(m)
    }

    /// Reads and checks a model file for robot `R`.
    pub fn read_yaml<R: ErrorModel>(path: impl AsRef<Path>) -> Result<Self, Error> {
        let m: CalibratedModel = output::read_yaml(path.as_ref())?;
        m.check::<R>()?;
        Ok(m)
    }

    /// Robot name, base-error option and parameter names against `R`; finite values.
    pub fn check<R: ErrorModel>(&self) -> Result<(), Error> {
        check_robot::<R>(&self.robot)?;
        if self.base_errors != R::BASE_ERRORS {
            return Err(Error::ModelMismatch {
                robot: R::NAME,
                what: "base_errors",
                expected: R::BASE_ERRORS.to_string(),
                found: self.base_errors.to_string(),
            });
        }
        let named: Vec<NamedValue> = self
            .parameters
            .iter()
            .map(|p| NamedValue {
                name: p.name.clone(),
                value: p.value,
            })
            .collect();
        values_for::<R>("parameters", R::kept(self.kind), &named)?;
        values_for::<R>("errors", R::error_ids(), &self.errors)?;
        Ok(())
    }

    /// The identified `ε*` values.
    pub fn estimate(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.value).collect()
    }

    /// The full error vector for `fk_with_errors` (checked against `R`).
    pub fn full_errors<R: ErrorModel>(&self) -> Result<R::Errors, Error> {
        self.check::<R>()?;
        let v: Vec<f64> = self.errors.iter().map(|n| n.value).collect();
        Ok(R::Errors::from_slice(&v).expect("length checked"))
    }

    /// The calibrated tool pose at `q`.
    pub fn fk<R: ErrorModel>(&self, q: &R::Joints) -> Result<Isometry3<f64>, Error> {
        Ok(R::fk_with_errors(q, &self.full_errors::<R>()?))
    }
}
