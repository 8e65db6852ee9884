//! Simulated run-time setups: the targets on the tool, a ballbar's pivots and contact planes
//! of a real cell, which the campaign file only guesses.
//!
//! The truth is the campaign's values moved by a random error of σ `setup_sigma` per
//! coordinate (targets and pivots, m; a plane's normal tilted by σ/1 m rad and its offset
//! moved by σ), and, for a bar read relative to an uncalibrated length, a reading offset of
//! the same σ. It is drawn from its own stream of the seed, so the arm (its errors, the
//! tracker) is the same with and without a setup. The readings:
//!
//! - **targets**: every configuration measures every target, in the tracker's frame, with the
//!   tracker's noise (one row per target, `target` column);
//! - **ballbar**: one distance per configuration, pivots and targets taken in turn, σ
//!   `sigma` (the bar's own noise; the simulated bar reads any length — a telescoping bar's
//!   short travel would need poses planned around its pivot);
//! - **plane**: a random configuration is moved along one joint (the one that moves the
//!   target fastest along the normal, Newton steps on the true arm) until the target touches
//!   the plane, the probe's trigger noise σ `sigma` along the normal; configurations that cannot
//!   touch it within the joint limits are drawn again.

use super::{normal, random_configuration, rng, Simulation, Simulator};
use crate::io::data::{MeasurementSet, Reading, Sample};
use crate::workflow::campaign::{BarSpec, Campaign, PlaneSpec};
use crate::Error;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use ta40_model::ErrorModel;

/// What a simulated setup measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum SetupReading {
    /// Positions of the targets (a laser tracker).
    Targets,
    /// Distances from the pivots (a ballbar).
    Ballbar,
    /// Contacts with the planes (a touch probe).
    Plane,
}

impl SetupReading {
    /// What a campaign measures when nothing says: pivots → ballbar, planes → plane, else the
    /// targets; both pivots and planes need `choice`.
    pub fn of(campaign: &Campaign, choice: Option<SetupReading>) -> Result<Self, Error> {
        let reading = match (
            choice,
            !campaign.pivots.is_empty(),
            !campaign.planes.is_empty(),
        ) {
            (Some(r), ..) => r,
            (None, true, true) => {
                return Err(Error::invalid(
                    "campaign",
                    "it has pivots and planes: say which one is measured (ballbar or plane)",
                ))
            }
            (None, true, false) => SetupReading::Ballbar,
            (None, false, true) => SetupReading::Plane,
            (None, false, false) => SetupReading::Targets,
        };
        let missing = match reading {
            SetupReading::Targets if campaign.targets.is_empty() => Some("targets"),
            SetupReading::Ballbar if campaign.pivots.is_empty() => Some("pivots"),
            SetupReading::Plane if campaign.planes.is_empty() => Some("planes"),
            _ => None,
        };
        match missing {
            Some(what) => Err(Error::invalid(
                "campaign",
                format!(
                    "a simulated {reading:?} campaign needs `{what}` (the cell's nominal values)"
                ),
            )),
            None => Ok(reading),
        }
    }

    fn reading(self) -> Reading {
        match self {
            SetupReading::Targets => Reading::Position,
            SetupReading::Ballbar => Reading::Distance,
            SetupReading::Plane => Reading::Contact,
        }
    }
}

/// The true setup of a simulated cell (written to the ground truth).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrueSetup {
    /// What is measured.
    pub reading: SetupReading,
    /// The targets' true offsets in the tool frame (m), target 1 first.
    pub targets: Vec<[f64; 3]>,
    /// The pivots' true positions (world frame, m).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pivots: Vec<[f64; 3]>,
    /// The bar's true reading offset (m): reading = distance + offset (the campaign's
    /// `bar_offset`, moved by the setup σ for an identified bar).
    #[serde(default)]
    pub bar_offset: f64,
    /// The true planes (unit normal, world frame).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub planes: Vec<PlaneSpec>,
    /// σ of a distance reading or of a contact along the normal (m); targets use the
    /// tracker's noise.
    pub sigma: f64,
}

impl TrueSetup {
    /// The truth of `campaign`'s cell: its values moved by σ `setup_sigma` (see the module
    /// documentation), drawn from a stream of `seed` of its own.
    pub fn draw(
        campaign: &Campaign,
        reading: SetupReading,
        setup_sigma: f64,
        sigma: f64,
        seed: u64,
    ) -> Result<Self, Error> {
        for (what, v) in [("setup σ", setup_sigma), ("reading σ", sigma)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(what, format!("{v} must be finite and ≥ 0")));
            }
        }
        let reading = SetupReading::of(campaign, Some(reading))?;
        let mut r = rng(seed, u64::MAX - 1);
        let mut moved = |v: &[f64; 3]| -> [f64; 3] {
            std::array::from_fn(|i| v[i] + setup_sigma * normal(&mut r))
        };
        let nominal: Vec<[f64; 3]> = campaign
            .targets
            .iter()
            .map(|t| {
                t.offset().ok_or_else(|| {
                    Error::invalid(
                        "targets",
                        "a simulated cell needs every target's nominal offset (not `unknown`)",
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        let targets: Vec<[f64; 3]> = if nominal.is_empty() {
            vec![[0.0; 3]]
        } else {
            nominal.iter().map(&mut moved).collect()
        };
        let pivots = campaign.pivots.iter().map(&mut moved).collect();
        let bar_offset = campaign.bar_offset.unwrap_or(0.0)
            + match campaign.bar {
                BarSpec::Known => 0.0,
                BarSpec::Identified => setup_sigma * normal(&mut r),
            };
        let planes = campaign
            .planes
            .iter()
            .map(|p| {
                let n = Vector3::from(p.normal).normalize();
                let tilt =
                    UnitQuaternion::new(Vector3::from_fn(|_, _| setup_sigma * normal(&mut r)));
                let n = tilt * n;
                PlaneSpec {
                    normal: [n.x, n.y, n.z],
                    offset: p.offset / Vector3::from(p.normal).norm()
                        + setup_sigma * normal(&mut r),
                }
            })
            .collect();
        Ok(TrueSetup {
            reading,
            targets,
            pivots,
            bar_offset,
            planes,
            sigma,
        })
    }

    fn target(&self, k: usize) -> Vector3<f64> {
        Vector3::from(self.targets[k % self.targets.len()])
    }
}

/// Most draws per requested contact before a plane counts as out of reach.
const CONTACT_ATTEMPTS: usize = 50;

impl<R: ErrorModel> Simulator<R> {
    /// The true target point `k` (world frame) at `q`.
    pub fn true_point(&self, q: &R::Joints, setup: &TrueSetup, k: usize) -> Vector3<f64> {
        self.true_pose(q)
            .transform_point(&setup.target(k).into())
            .coords
    }

    /// `n` configurations measured in the cell `setup`: data set `stream` (see the module
    /// documentation for what each reading gives). Outliers are simulated for targets only.
    pub fn sample_setup(
        &self,
        setup: &TrueSetup,
        n: usize,
        stream: u64,
    ) -> Result<Simulation<R>, Error> {
        if setup.reading != SetupReading::Targets && self.config.outliers.is_some() {
            return Err(Error::invalid(
                "outliers",
                "gross errors are simulated for positions and poses only",
            ));
        }
        let mut r = rng(self.config.seed, stream.wrapping_add(1));
        let mut samples = Vec::new();
        match setup.reading {
            SetupReading::Targets => {
                let frame = self.tracker_from_world.unwrap_or_else(Isometry3::identity);
                for _ in 0..n {
                    let q = random_configuration::<R>(&mut r);
                    let pose = self.true_pose(&q);
                    for k in 0..setup.targets.len() {
                        let world = pose.transform_point(&setup.target(k).into()).coords;
                        let sp = self
                            .config
                            .noise
                            .position_sigma((world - self.tracker_origin).norm());
                        let m = frame.transform_point(&world.into()).coords
                            + Vector3::from_fn(|_, _| sp * normal(&mut r));
                        let mut s = Sample::position(q, m).with_target(k as u16);
                        if self.config.write_sigma && sp > 0.0 {
                            s.sigma_position = Some(sp);
                        }
                        samples.push(s);
                    }
                }
            }
            SetupReading::Ballbar => {
                for i in 0..n {
                    let q = random_configuration::<R>(&mut r);
                    let (k, t) = (i % setup.pivots.len(), i / setup.pivots.len());
                    let c = Vector3::from(setup.pivots[k]);
                    let d = (self.true_point(&q, setup, t) - c).norm()
                        + setup.bar_offset
                        + setup.sigma * normal(&mut r);
                    let mut s = Sample::distance(q, d)
                        .with_station(k as u16)
                        .with_target((t % setup.targets.len()) as u16);
                    s.sigma_position = (setup.sigma > 0.0).then_some(setup.sigma);
                    samples.push(s);
                }
            }
            SetupReading::Plane => {
                let mut attempts = 0;
                while samples.len() < n {
                    attempts += 1;
                    if attempts > CONTACT_ATTEMPTS * n.max(1) {
                        return Err(Error::invalid(
                            "planes",
                            format!(
                                "only {} of {n} contacts found in {} random configurations: a \
                                 plane is out of the target's reach within the joint limits",
                                samples.len(),
                                attempts - 1
                            ),
                        ));
                    }
                    let i = samples.len();
                    let (k, t) = (i % setup.planes.len(), i / setup.planes.len());
                    let q0 = random_configuration::<R>(&mut r);
                    let h = setup.planes[k].offset + setup.sigma * normal(&mut r);
                    let n_k = Vector3::from(setup.planes[k].normal);
                    if let Some(q) = self.touch(&q0, setup, t, &n_k, h) {
                        let mut s = Sample::contact(q)
                            .with_station(k as u16)
                            .with_target((t % setup.targets.len()) as u16);
                        s.sigma_position = (setup.sigma > 0.0).then_some(setup.sigma);
                        samples.push(s);
                    }
                }
            }
        }
        Ok(Simulation {
            data: MeasurementSet::with_reading(setup.reading.reading(), samples)?,
            outliers: Vec::new(),
            stream,
        })
    }

    /// `q0` moved along one joint until target `t` lies on `n·x = h` within the limits.
    fn touch(
        &self,
        q0: &R::Joints,
        setup: &TrueSetup,
        t: usize,
        n: &Vector3<f64>,
        h: f64,
    ) -> Option<R::Joints> {
        let f = |q: &R::Joints| n.dot(&self.true_point(q, setup, t)) - h;
        // Forward difference from the known value `v = f(q)`.
        let slope = |q: &R::Joints, v: f64, j: usize| {
            let mut qh = *q;
            qh.as_mut()[j] += 1e-7;
            (f(&qh) - v) / 1e-7
        };
        let v0 = f(q0);
        let slopes: Vec<f64> = (0..R::DOF).map(|j| slope(q0, v0, j).abs()).collect();
        let joint = (0..R::DOF).max_by(|&a, &b| slopes[a].total_cmp(&slopes[b]))?;
        let mut q = *q0;
        for _ in 0..40 {
            let v = f(&q);
            if v.abs() < 1e-13 {
                let within = R::joints()
                    .iter()
                    .zip(q.as_ref())
                    .all(|(j, &v)| j.within_limits(v));
                return within.then_some(q);
            }
            let d = slope(&q, v, joint);
            if d.abs() < 1e-3 {
                return None;
            }
            q.as_mut()[joint] -= (v / d).clamp(-0.3, 0.3);
        }
        None
    }
}
