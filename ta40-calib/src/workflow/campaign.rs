//! The campaign file: the measurement setup known only at run time — the targets on the tool
//! (laser-tracker reflectors, a ballbar cup, a probe tip), ballbar pivots, contact planes — as
//! YAML (`--campaign FILE`) or from `--target x,y,z` options.
//!
//! ```yaml
//! # Offsets in the tool frame (the frame the model's fk gives), m; target 1 first. The CSV's
//! # `target` column numbers them from 1. Absent: one target at the tool point.
//! targets:
//!   - [0.100, 0.0, 0.0]
//!   - [-0.050, 0.080, 0.020]
//!   - unknown            # first-guessed from the positions, then identified
//! # Ballbar: first guesses of the pivots (world frame, m); absent: fitted from the distances
//! # (a sphere through the nominal model's points). `bar: identified` when the readings carry
//! # an unknown constant (a bar read relative to an uncalibrated length).
//! pivots:
//!   - [0.70, 0.35, 0.25]
//! bar: known
//! # The reading offset (m, reading = distance + offset): known with `bar: known`, the first
//! # guess with `bar: identified`; absent: 0.
//! bar_offset: 0.0
//! # Plane contacts: first guesses (unit normal and offset, n·x = offset, world frame);
//! # absent: fitted to the nominal model's contact points.
//! planes:
//!   - normal: [0, 0, 1]
//!     offset: 0.45
//! ```
//!
//! What the data reads decides the kind: positions (`x, y, z`) with targets → the target
//! positions ([`TargetPositions`]), `distance` → [`Ballbar`], `plane` → [`PlaneContacts`];
//! positions without a campaign → the compiled model's own observation.

use crate::error::Setting;
use crate::io::data::{Reading, Samples};
use crate::io::output;
use crate::model::measure::MeasurementKind;
use crate::model::setup::{
    Ballbar, BarLength, Contact, PlaneContacts, PlaneGuess, TargetPositions, TargetSet,
};
use crate::Error;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::Path;
use ta40_model::ErrorModel;

/// A target's offset in the file: `[x, y, z]` (m, tool frame), or `unknown` — first-guessed
/// from the measured positions ([`crate::model::setup::guess`]), then identified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged, expecting = "an offset [x, y, z] in m or the word `unknown`")]
pub enum TargetSpec {
    /// The nominal offset.
    Offset([f64; 3]),
    /// Not known: guessed from the data.
    Unknown(UnknownWord),
}

/// The word `unknown` in a campaign file (a target offset guessed from the data).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnknownWord {
    /// `unknown`.
    Unknown,
}

impl TargetSpec {
    /// The offset, when known.
    pub fn offset(&self) -> Option<[f64; 3]> {
        match self {
            TargetSpec::Offset(v) => Some(*v),
            TargetSpec::Unknown(_) => None,
        }
    }
}

impl From<[f64; 3]> for TargetSpec {
    fn from(v: [f64; 3]) -> Self {
        TargetSpec::Offset(v)
    }
}

/// A plane's first guess in the file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    /// Normal (normalised on use).
    pub normal: [f64; 3],
    /// `n·x = offset` (m).
    pub offset: f64,
}

/// How the ballbar's readings relate to the distance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BarSpec {
    /// The reading is the distance.
    #[default]
    Known,
    /// The reading is the distance plus an unknown constant, identified.
    Identified,
}

/// The campaign's setup (see the module documentation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    /// Target offsets in the tool frame (m) or `unknown`, target 1 first.
    #[serde(default)]
    pub targets: Vec<TargetSpec>,
    /// Ballbar pivots' first guesses (world frame, m).
    #[serde(default)]
    pub pivots: Vec<[f64; 3]>,
    /// The ballbar's reading.
    #[serde(default)]
    pub bar: BarSpec,
    /// The bar's reading offset `b` (m, reading = distance + b): the constant for `bar: known`,
    /// the first guess for `bar: identified`; absent: 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bar_offset: Option<f64>,
    /// Contact planes' first guesses.
    #[serde(default)]
    pub planes: Vec<PlaneSpec>,
}

/// The kind a campaign gives for a data set.
#[derive(Debug, Clone, PartialEq)]
pub enum CampaignKind {
    /// Target positions.
    Targets(TargetPositions),
    /// Ballbar distances.
    Ballbar(Ballbar),
    /// Plane contacts.
    Planes(PlaneContacts),
}

impl CampaignKind {
    /// As a measurement kind.
    pub fn as_kind<R: ErrorModel>(&self) -> &dyn MeasurementKind<R> {
        match self {
            CampaignKind::Targets(k) => k,
            CampaignKind::Ballbar(k) => k,
            CampaignKind::Planes(k) => k,
        }
    }

    /// The targets.
    pub fn targets(&self) -> &TargetSet {
        match self {
            CampaignKind::Targets(k) => &k.targets,
            CampaignKind::Ballbar(k) => &k.targets,
            CampaignKind::Planes(k) => &k.targets,
        }
    }

    /// The calibrated targets' offsets (tool frame) at the kind's full setup vector `setup`.
    pub fn target_offsets(&self, setup: &[f64]) -> Vec<Vector3<f64>> {
        let t = self.targets();
        (0..t.len()).map(|k| t.offset(k as u16, setup)).collect()
    }
}

/// A campaign's setup in the calibrated model file: the campaign as given (with fitted first
/// guesses), as calibrated, and the identified setup unknowns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetupRecord {
    /// The kind (`target positions`, `ballbar`, `plane contacts`).
    pub kind: String,
    /// The setup before calibration (the guesses fitted from the data included).
    pub nominal: Campaign,
    /// The calibrated setup: use it as `--campaign` for data of the calibrated arm.
    pub calibrated: Campaign,
    /// The calibrated ballbar reading offset (m), when identified.
    #[serde(default)]
    pub bar_offset: Option<f64>,
    /// The identified setup unknowns.
    pub unknowns: Vec<crate::io::named::ParameterRecord>,
    /// The unknowns (arm and setup) the data did not determine, each with what it is a
    /// combination of.
    pub not_identified: Vec<String>,
}

impl CampaignKind {
    /// The campaign this kind stands for at the full setup vector `setup` (its first guesses
    /// at the kind's start).
    pub fn campaign(&self, setup: &[f64]) -> Campaign {
        let targets = self
            .target_offsets(setup)
            .iter()
            .map(|v| TargetSpec::Offset([v.x, v.y, v.z]))
            .collect();
        match self {
            CampaignKind::Targets(_) => Campaign {
                targets,
                ..Campaign::default()
            },
            CampaignKind::Ballbar(b) => Campaign {
                targets,
                pivots: (0..b.pivots.len())
                    .map(|k| {
                        let p = b.pivot_at(k as u16, setup);
                        [p.x, p.y, p.z]
                    })
                    .collect(),
                bar: match b.length {
                    BarLength::Known => BarSpec::Known,
                    BarLength::Identified => BarSpec::Identified,
                },
                bar_offset: Some(b.offset_at(setup)).filter(|&v| v != 0.0),
                ..Campaign::default()
            },
            CampaignKind::Planes(p) => Campaign {
                targets,
                planes: (0..p.planes.len())
                    .map(|k| {
                        let g = p.plane_at(k as u16, setup);
                        PlaneSpec {
                            normal: [g.normal.x, g.normal.y, g.normal.z],
                            offset: g.offset,
                        }
                    })
                    .collect(),
                ..Campaign::default()
            },
        }
    }

    /// The kind's name.
    pub fn name(&self) -> &'static str {
        match self {
            CampaignKind::Targets(_) => "target positions",
            CampaignKind::Ballbar(_) => "ballbar",
            CampaignKind::Planes(_) => "plane contacts",
        }
    }
}

impl Campaign {
    /// Reads a campaign file (errors name the file and, for YAML errors, the line).
    pub fn read_yaml(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let c: Campaign = output::parse_yaml(&text, path)?;
        c.check().map_err(|e| Error::InFile {
            path: path.to_path_buf(),
            line: None,
            source: Box::new(e),
        })?;
        Ok(c)
    }

    /// Whether the campaign says nothing (the compiled observation is used).
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty() && self.pivots.is_empty() && self.planes.is_empty()
    }

    fn check(&self) -> Result<(), Error> {
        const MAX_SETUP_COORDINATE: f64 = 1e3;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let targets: Vec<[f64; 3]> = self.targets.iter().filter_map(TargetSpec::offset).collect();
        for (what, list) in [("targets", &targets), ("pivots", &self.pivots)] {
            if let Some(k) = list.iter().position(|v| !finite(v)) {
                return Err(Error::invalid(
                    what,
                    format!("entry {} is not finite", k + 1),
                ));
            }
            // Beyond any cell: the fit would overflow and fail as a "numerical failure".
            if let Some(k) = list
                .iter()
                .position(|v| v.iter().any(|x| x.abs() > MAX_SETUP_COORDINATE))
            {
                return Err(Error::invalid(
                    what,
                    format!(
                        "entry {} = {:?}: a coordinate beyond ±{MAX_SETUP_COORDINATE} m",
                        k + 1,
                        list[k]
                    ),
                ));
            }
        }
        if self.bar_offset.is_some_and(|b| !b.is_finite()) {
            return Err(Error::invalid("bar_offset", "not finite"));
        }
        for (k, p) in self.planes.iter().enumerate() {
            let n = Vector3::from(p.normal);
            if !(finite(&p.normal) && p.offset.is_finite() && n.norm() > 1e-9) {
                return Err(Error::invalid(
                    "planes",
                    format!(
                        "plane {}: needs a finite, non-zero normal and a finite offset",
                        k + 1
                    ),
                ));
            }
        }
        Ok(())
    }

    fn target_set(&self) -> Result<TargetSet, Error> {
        if self.targets.is_empty() {
            return Ok(TargetSet::tool_point());
        }
        let offsets = self
            .targets
            .iter()
            .enumerate()
            .map(|(k, t)| {
                t.offset().map(Vector3::from).ok_or_else(|| {
                    Error::invalid(
                        "targets",
                        format!(
                            "target {} is `unknown`: its offset is first-guessed by `calibrate` \
                             (Campaign::with_guessed_targets)",
                            k + 1
                        ),
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        TargetSet::new(offsets)
    }

    /// Every target's offset (m, tool frame); errors naming the first `unknown` one.
    pub fn target_offsets(&self) -> Result<Vec<Vector3<f64>>, Error> {
        Ok(self.target_set()?.offsets().to_vec())
    }

    /// Whether a target's offset is `unknown`.
    pub fn has_unknown_targets(&self) -> bool {
        self.targets.iter().any(|t| t.offset().is_none())
    }

    /// The campaign with every `unknown` target offset replaced by its first guess from `set`'s
    /// positions (in a tracker frame when `register`; [`crate::model::setup::guess`]).
    pub fn with_guessed_targets<R: ErrorModel>(
        &self,
        set: &dyn Samples<R>,
        register: bool,
    ) -> Result<Campaign, Error> {
        if !self.has_unknown_targets() {
            return Ok(self.clone());
        }
        let given: Vec<Option<Vector3<f64>>> = self
            .targets
            .iter()
            .map(|t| t.offset().map(Vector3::from))
            .collect();
        let guessed = crate::model::setup::guess::guess_offsets::<R>(set, &given, register)?;
        Ok(Campaign {
            targets: guessed
                .iter()
                .map(|v| TargetSpec::Offset([v.x, v.y, v.z]))
                .collect(),
            ..self.clone()
        })
    }

    /// The kind for `set` (`None`: positions or poses without targets — the compiled
    /// observation). Missing first guesses are fitted from the data with the nominal model.
    pub fn kind<R: ErrorModel>(&self, set: &dyn Samples<R>) -> Result<Option<CampaignKind>, Error> {
        self.check()?;
        let targets = self.target_set()?;
        let stations = |what: &'static str| -> Result<u16, Error> {
            let mut n = 0u16;
            set.for_each(&mut |_, _, s| {
                n = n.max(s.station + 1);
                Ok(())
            })?;
            if n == 0 {
                return Err(Error::invalid(what, "the data set is empty"));
            }
            Ok(n)
        };
        Ok(match set.reading() {
            Reading::Pose | Reading::Position => {
                if self.targets.is_empty() {
                    None
                } else {
                    Some(CampaignKind::Targets(TargetPositions { targets }))
                }
            }
            Reading::Distance => {
                let n = stations("ballbar")?;
                let pivots = if self.pivots.is_empty() {
                    (0..n)
                        .map(|k| {
                            Ballbar::fit_pivot::<R>(
                                set,
                                &targets,
                                k,
                                self.bar_offset.unwrap_or(0.0),
                            )
                        })
                        .collect::<Result<Vec<_>, _>>()?
                } else {
                    self.pivots.iter().map(|&p| Vector3::from(p)).collect()
                };
                Some(CampaignKind::Ballbar(Ballbar {
                    targets,
                    pivots,
                    length: match self.bar {
                        BarSpec::Known => BarLength::Known,
                        BarSpec::Identified => BarLength::Identified,
                    },
                    reading_offset: self.bar_offset.unwrap_or(0.0),
                }))
            }
            Reading::Contact => {
                let n = stations("plane contacts")?;
                let planes = if self.planes.is_empty() {
                    (0..n)
                        .map(|k| PlaneGuess::fit::<R>(set, &targets, k))
                        .collect::<Result<Vec<_>, _>>()?
                } else {
                    self.planes
                        .iter()
                        .map(|p| {
                            let n = Vector3::from(p.normal);
                            let len = n.norm();
                            PlaneGuess {
                                normal: n / len,
                                offset: p.offset / len,
                            }
                        })
                        .collect()
                };
                Some(CampaignKind::Planes(PlaneContacts {
                    targets,
                    planes,
                    contact: Contact::Point,
                }))
            }
        })
    }
}

impl Campaign {
    /// The campaign of a command line: `file` when given, else the `--target` options (each
    /// `x,y,z` or `unknown`; none: an empty campaign, the compiled observation).
    pub fn from_options(file: Option<&Path>, targets: &[String]) -> Result<Campaign, Error> {
        match file {
            Some(p) => Campaign::read_yaml(p),
            None => Ok(Campaign {
                targets: targets
                    .iter()
                    .map(|t| parse_target(t))
                    .collect::<Result<_, _>>()?,
                ..Campaign::default()
            }),
        }
    }
}

/// Parses `x,y,z` (m) or `unknown` of a `--target` option.
pub fn parse_target(text: &str) -> Result<TargetSpec, Error> {
    if text.trim() == "unknown" {
        return Ok(TargetSpec::Unknown(UnknownWord::Unknown));
    }
    let v: Vec<f64> = text
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            Error::setting(
                Setting::Target,
                format!("`{text}`: expected x,y,z in metres or `unknown`"),
            )
        })?;
    match v.as_slice() {
        [x, y, z] if v.iter().all(|a| a.is_finite()) => Ok(TargetSpec::Offset([*x, *y, *z])),
        _ => Err(Error::setting(
            Setting::Target,
            format!("`{text}`: expected three finite numbers x,y,z in metres"),
        )),
    }
}
