//! The calibrated model as YAML: robot, measurement kind, the identified `ε*` with names,
//! values and σ, and the full expanded `ε` that `fk_with_errors` takes.
//!
//! Reading checks the file against the robot type: unknown fields are rejected, and the robot
//! name, the base-error option and every parameter name must match `R`; every number must be
//! finite (σ ≥ 0) and the registration's quaternion a unit one. The file records the SHA-256 of
//! the description text the model was compiled from and the version of ta40-calib that wrote
//! it: a model of another description (or one without the fingerprint) is refused by
//! [`CalibratedModel::read_yaml`] and only warned about by [`CalibratedModel::read_yaml_with`]
//! with `force`. A model with a non-finite value is never written.
//!
//! ```yaml
//! robot: TA-40
//! description: ta40.urdf
//! description_sha256: 3f1c…
//! written_by: ta40-calib 0.1.0
//! observation: pose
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

use crate::io::kind::serde_kind;
use crate::io::named::{check_robot, finite_non_negative, named_values, values_for, NamedValue};
use crate::io::output::{self, Overwrite};
use crate::io::transform::RigidTransform;
use crate::solve::identify::{Identification, Method};
use crate::Error;
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use std::path::Path;
use ta40_model::{ErrorModel, FixedVector, Measurement};

/// One identified parameter (defined with the named values, which the campaign file uses too).
pub use crate::io::named::ParameterRecord;

/// Hex SHA-256 of a description text.
pub fn sha256_hex(text: &str) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The fingerprint of `R`'s description ([`ta40_model::Robot::DESCRIPTION`]).
pub fn description_sha256<R: ErrorModel>() -> String {
    sha256_hex(R::DESCRIPTION)
}

/// `ta40-calib <version>`: what wrote a model file.
pub const WRITTEN_BY: &str = concat!("ta40-calib ", env!("CARGO_PKG_VERSION"));

/// A calibration result as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibratedModel {
    /// The robot's name (checked on load).
    pub robot: String,
    /// The description file's name (information only).
    #[serde(default)]
    pub description: Option<String>,
    /// SHA-256 of the description text the model was compiled from.
    #[serde(default)]
    pub description_sha256: Option<String>,
    /// Program and version that wrote the file (information only).
    #[serde(default)]
    pub written_by: Option<String>,
    /// The observation the parameters are the independent errors of (`observation: pose`; the
    /// measurement kind of a run-time setup, e.g. target positions, is the setup's `kind`).
    /// Files written before the key was renamed say `kind:`, which is read the same.
    #[serde(with = "serde_kind", rename = "observation", alias = "kind")]
    pub kind: Measurement,
    /// Whether the model has the base frame's errors `E_0`.
    pub base_errors: bool,
    /// The solver used.
    pub method: Method,
    /// Poses the identification used.
    pub poses: usize,
    /// A-posteriori σ of unit weight.
    #[serde(deserialize_with = "finite_non_negative")]
    pub sigma0: f64,
    /// Whether the iteration converged.
    pub converged: bool,
    /// `ε*` in the order of [`ErrorModel::kept`].
    pub parameters: Vec<ParameterRecord>,
    /// The full `ε = expand(ε*)`.
    pub errors: Vec<NamedValue>,
    /// The tracker registration applied to the data before identification, if any:
    /// `p_tracker = T·p_world`.
    pub registration: Option<RigidTransform>,
    /// The unknowns identified when they are not `ε*` itself (`--params joint-offsets`,
    /// `--fix`, `--prior`): name, value, σ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unknowns: Option<Vec<ParameterRecord>>,
    /// The run-time setup of a campaign (targets, pivots, planes), nominal and calibrated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setup: Option<crate::workflow::campaign::SetupRecord>,
    /// Configuration- and load-dependent terms ([`crate::workflow::generalized`]): `parameters` is then
    /// their geometric part `ε*_0`, and the model's errors at (q, w) are
    /// [`crate::workflow::generalized::Evaluator`]'s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generalized: Option<crate::workflow::generalized::GeneralizedModel>,
}

impl CalibratedModel {
    /// The record of an identification (an error when its public fields were made
    /// inconsistent, see [`Identification::errors`]).
    pub fn from_identification<R: ErrorModel>(id: &Identification<R>) -> Result<Self, Error> {
        let file = std::path::Path::new(R::DESCRIPTION_FILE)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned());
        Ok(CalibratedModel {
            robot: R::NAME.into(),
            description: file,
            description_sha256: Some(description_sha256::<R>()),
            written_by: Some(WRITTEN_BY.into()),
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
            unknowns: {
                let kept: Vec<String> = R::kept(id.kind).iter().map(|k| k.name()).collect();
                let names: Vec<&String> = id.unknowns.iter().map(|u| &u.name).collect();
                (names != kept.iter().collect::<Vec<_>>()).then(|| {
                    id.unknowns
                        .iter()
                        .map(|u| ParameterRecord {
                            name: u.name.clone(),
                            value: u.value,
                            sigma: u.sigma,
                        })
                        .collect()
                })
            },
            setup: None,
            generalized: None,
        })
    }

    /// Records the registration used.
    pub fn with_registration(mut self, tracker_from_world: &Isometry3<f64>) -> Self {
        self.registration = Some(tracker_from_world.into());
        self
    }

    /// The YAML text.
    pub fn to_yaml(&self) -> String {
        output::to_yaml(self)
    }

    /// Writes the YAML to a new file (see [`Overwrite`]). A model with a non-finite value
    /// (σ̂ of a fit without redundancy, a diverged estimate) is an error and is not written.
    pub fn write_yaml(&self, path: impl AsRef<Path>, overwrite: Overwrite) -> Result<(), Error> {
        self.check_values()?;
        output::write_yaml(path.as_ref(), self, overwrite)
    }

    /// Parses and checks a model for robot `R` (`path` only names the source in errors),
    /// refusing a model of another description.
    pub fn from_yaml<R: ErrorModel>(text: &str, path: &Path) -> Result<Self, Error> {
        let (m, _) = Self::from_yaml_with::<R>(text, path, false)?;
        Ok(m)
    }

    /// [`Self::from_yaml`]; with `force`, a model of another description is accepted and the
    /// mismatch returned as a warning.
    pub fn from_yaml_with<R: ErrorModel>(
        text: &str,
        path: &Path,
        force: bool,
    ) -> Result<(Self, Option<Error>), Error> {
        let m: CalibratedModel = output::parse_yaml(text, path)?;
        let in_file = |e: Error| {
            let key = match e.root() {
                Error::ModelMismatch { what, .. } => Some(match *what {
                    "description" => "description_sha256",
                    w => w,
                }),
                Error::InvalidOption {
                    option: "model errors",
                    ..
                } => Some("errors"),
                _ => None,
            };
            Error::InFile {
                path: path.to_path_buf(),
                line: key.map(|k| output::line_of_key(text, k)),
                source: Box::new(e),
            }
        };
        m.check::<R>().map_err(in_file)?;
        match m.check_description::<R>() {
            Ok(()) => Ok((m, None)),
            Err(e) if force => Ok((m, Some(in_file(e)))),
            Err(e) => Err(in_file(e)),
        }
    }

    /// Reads and checks a model file for robot `R`, refusing a model of another description.
    pub fn read_yaml<R: ErrorModel>(path: impl AsRef<Path>) -> Result<Self, Error> {
        let (m, _) = Self::read_yaml_with::<R>(path, false)?;
        Ok(m)
    }

    /// [`Self::read_yaml`]; with `force`, a description mismatch is returned as a warning.
    pub fn read_yaml_with<R: ErrorModel>(
        path: impl AsRef<Path>,
        force: bool,
    ) -> Result<(Self, Option<Error>), Error> {
        let path = path.as_ref();
        let text = output::read_yaml_text(path)?;
        Self::from_yaml_with::<R>(&text, path, force)
    }

    /// The model was made from `R`'s description: its recorded SHA-256 is `R`'s.
    pub fn check_description<R: ErrorModel>(&self) -> Result<(), Error> {
        let expected = description_sha256::<R>();
        let short = |s: &str| crate::io::message::capped(s, 12);
        match &self.description_sha256 {
            Some(h) if *h == expected => Ok(()),
            found => Err(Error::ModelMismatch {
                robot: R::NAME,
                what: "description",
                expected: format!(
                    "{} (sha256 {}…)",
                    std::path::Path::new(R::DESCRIPTION_FILE)
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default(),
                    short(&expected)
                ),
                found: match found {
                    Some(h) => format!("sha256 {}… (another version of the description)", short(h)),
                    None => "no description fingerprint (written by an older ta40-calib)".into(),
                },
            }),
        }
    }

    /// Every number finite (σ ≥ 0), the registration a finite rigid transform.
    pub fn check_values(&self) -> Result<(), Error> {
        let bad = |what: String| {
            Err(Error::Numerical(format!(
                "the calibrated model has {what}: it is not used or written"
            )))
        };
        if !(self.sigma0.is_finite() && self.sigma0 >= 0.0) {
            return bad(format!("sigma0 = {}", self.sigma0));
        }
        let setup = self.setup.as_ref();
        let records = self
            .parameters
            .iter()
            .chain(self.unknowns.iter().flatten())
            .chain(setup.into_iter().flat_map(|s| &s.unknowns));
        for p in records {
            if !(p.value.is_finite() && p.sigma.is_finite() && p.sigma >= 0.0) {
                return bad(format!(
                    "{} = {} ± {}",
                    crate::io::message::echo(&p.name),
                    p.value,
                    p.sigma
                ));
            }
        }
        if let Some(e) = self.errors.iter().find(|e| !e.value.is_finite()) {
            return bad(format!(
                "{} = {}",
                crate::io::message::echo(&e.name),
                e.value
            ));
        }
        if let Some(r) = &self.registration {
            if let Err(e) = r.check() {
                return bad(format!("an invalid registration ({e})"));
            }
        }
        if let Some(s) = setup {
            let c = &s.calibrated;
            if c.has_unknown_targets() {
                return bad("an `unknown` target in the calibrated setup".into());
            }
            let finite = c
                .targets
                .iter()
                .filter_map(crate::workflow::campaign::TargetSpec::offset)
                .chain(c.pivots.iter().copied())
                .flatten()
                .all(|v| v.is_finite())
                && c.planes
                    .iter()
                    .all(|p| p.offset.is_finite() && p.normal.iter().all(|v| v.is_finite()))
                && s.bar_offset.is_none_or(f64::is_finite);
            if !finite {
                return bad("a non-finite calibrated setup".into());
            }
        }
        Ok(())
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
        self.check_expansion::<R>()?;
        if let Some(g) = &self.generalized {
            g.check::<R>()?;
        }
        self.check_values()
    }

    /// `errors` must be `expand(parameters)` (what `calibrate` writes): a file whose
    /// `parameters` were edited without its `errors`, or the other way round, would be used
    /// with one and reported with the other. Tolerance: 1e-9 of the largest error plus 1e-15.
    fn check_expansion<R: ErrorModel>(&self) -> Result<(), Error> {
        let Some(full) = R::expand_dyn(self.kind, &self.estimate()) else {
            return Ok(());
        };
        let full = full.as_ref().to_vec();
        let scale = self
            .errors
            .iter()
            .map(|e| e.value.abs())
            .fold(0.0, f64::max);
        let tol = 1e-9 * scale + 1e-15;
        for (e, x) in self.errors.iter().zip(&full) {
            if (e.value - x).abs() > tol || !x.is_finite() {
                return Err(Error::invalid(
                    "model errors",
                    format!(
                        "`errors` is not the expansion of `parameters`: {} is {} in `errors`, \
                         {x} from `parameters`; the file was edited: change both together, or \
                         calibrate again",
                        crate::message::echo(&e.name),
                        e.value
                    ),
                ));
            }
        }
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
