//! Seeded simulation of a measurement campaign: true geometric errors, configurations within
//! the joint limits, measurement noise (isotropic Gaussian or a laser-tracker model), optional
//! outliers and an optional unknown tracker frame — with the ground truth to check against.
//!
//! The "real" arm is `fk_with_errors(q, ε_true)` with the full error vector (exact rigid error
//! transforms, see [`ta40_model::error_transform()`]). Everything is drawn from ChaCha8 streams of
//! one seed: stream 0 for the arm (errors, tracker), stream `s + 1` for the data set `s`, so a
//! held-out set is another stream of the same arm.
//!
//! ```
//! use ta40_calib::simulate::{SimConfig, Simulator};
//! use ta40_model::{Measurement, Ta40};
//! let sim = Simulator::<Ta40>::new(SimConfig { seed: 7, ..SimConfig::default() }).unwrap();
//! let train = sim.sample(50, 0)?;
//! let holdout = sim.sample(20, 1)?;
//! assert_eq!((train.data.len(), holdout.data.len()), (50, 20));
//! assert_eq!(train.data.kind(), Measurement::Pose);
//! // Same seed and stream, same data.
//! assert_eq!(Simulator::<Ta40>::new(SimConfig { seed: 7, ..SimConfig::default() }).unwrap()
//!     .sample(50, 0)?.data, train.data);
//! # Ok::<(), ta40_calib::Error>(())
//! ```

pub mod elastic;
pub mod inertial;
pub mod setup;

use crate::io::data::{Load, MeasurementSet, Sample};
use crate::io::kind::serde_kind;
use crate::io::named::{check_robot, values_for, NamedValue};
use crate::io::output::{self, Overwrite};
use crate::io::transform::RigidTransform;
/// The sampling of configurations (shared with the experiment planning).
pub use crate::model::sampling::{joint_range, random_configuration, rng};
use crate::Error;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rand::seq::index;
use rand::{Rng, RngExt};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, UnitSphere};
use serde::{Deserialize, Serialize};
use std::path::Path;
use ta40_model::{ErrorModel, FixedVector, Measurement, Robot};

/// Laser-tracker maximum permissible error: `MPE = 15 µm + 6 µm/m · distance`.
pub fn tracker_mpe(distance: f64) -> f64 {
    15e-6 + 6e-6 * distance
}

/// σ of the true errors (each entry of ε drawn from N(0, σ²)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrueErrors {
    /// For x, y, z (m).
    pub sigma_translation: f64,
    /// For s, r, p (rad).
    pub sigma_rotation: f64,
}

/// Measurement noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum NoiseModel {
    /// Noiseless.
    None,
    /// Isotropic Gaussian: σ per position coordinate (m) and per orientation component (rad).
    Gaussian {
        /// σ per position coordinate (m).
        position: f64,
        /// σ per orientation component (rad).
        orientation: f64,
    },
    /// Laser tracker: per position coordinate `σ = MPE/2` with [`tracker_mpe`] of the point's
    /// distance from the tracker (isotropic); orientation as Gaussian with σ in rad.
    LaserTracker {
        /// σ per orientation component (rad).
        orientation: f64,
    },
}

impl NoiseModel {
    /// σ of each position coordinate at `distance` (m) from the tracker.
    pub fn position_sigma(&self, distance: f64) -> f64 {
        match *self {
            NoiseModel::None => 0.0,
            NoiseModel::Gaussian { position, .. } => position,
            NoiseModel::LaserTracker { .. } => tracker_mpe(distance) / 2.0,
        }
    }

    /// σ of each orientation component.
    pub fn orientation_sigma(&self) -> f64 {
        match *self {
            NoiseModel::None => 0.0,
            NoiseModel::Gaussian { orientation, .. } | NoiseModel::LaserTracker { orientation } => {
                orientation
            }
        }
    }
}

/// Gross errors added to a fraction of the poses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outliers {
    /// Fraction of the poses (0…1), rounded to a count.
    pub fraction: f64,
    /// Length of the position offset, random direction (m).
    pub position: f64,
    /// Angle of the orientation offset, random axis (rad).
    pub orientation: f64,
}

/// Where the tracker is and which frame the data is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "placement", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TrackerPlacement {
    /// Measurements in the world frame; the tracker (for distance-dependent noise) at `position`.
    World {
        /// The tracker's position in the world (m).
        position: [f64; 3],
    },
    /// Unknown tracker frame: a random rigid transform (uniform rotation, origin 2–4 m from the
    /// base, 0–1 m high); measurements expressed in it.
    Random,
    /// A given tracker frame; measurements expressed in it.
    Fixed {
        /// World → tracker.
        tracker_from_world: RigidTransform,
    },
}

/// Settings of a simulated campaign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// Seed of every random stream (errors, configurations, noise, tracker).
    pub seed: u64,
    /// Full pose (positions and quaternions) or position only.
    #[serde(with = "serde_kind")]
    pub kind: Measurement,
    /// The σ of the simulated arm's true errors.
    pub true_errors: TrueErrors,
    /// The measurement noise.
    pub noise: NoiseModel,
    /// Gross outliers added to some rows, if any.
    pub outliers: Option<Outliers>,
    /// Where the tracker is and which frame the data is in.
    pub tracker: TrackerPlacement,
    /// Write each row's noise σ into the data (`sigma_p`, `sigma_r` columns).
    pub write_sigma: bool,
}

impl Default for SimConfig {
    /// Seed 1, full pose, errors σ 1 mm / 1 mrad, laser-tracker noise with 10 µrad orientation
    /// noise, tracker 2.5 m in front of the base, no outliers, per-row σ written.
    fn default() -> Self {
        SimConfig {
            seed: 1,
            kind: Measurement::Pose,
            true_errors: TrueErrors {
                sigma_translation: 1e-3,
                sigma_rotation: 1e-3,
            },
            noise: NoiseModel::LaserTracker { orientation: 1e-5 },
            outliers: None,
            tracker: TrackerPlacement::World {
                position: [2.5, 0.0, 0.5],
            },
            write_sigma: true,
        }
    }
}

impl SimConfig {
    fn check(&self) -> Result<(), Error> {
        let nonneg = |what: &'static str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(what, format!("{v} must be finite and ≥ 0")))
            }
        };
        nonneg("true error σ", self.true_errors.sigma_translation)?;
        nonneg("true error σ", self.true_errors.sigma_rotation)?;
        nonneg("noise σ", self.noise.position_sigma(0.0))?;
        nonneg("noise σ", self.noise.orientation_sigma())?;
        if let Some(o) = &self.outliers {
            if !(0.0..=1.0).contains(&o.fraction) {
                return Err(Error::invalid(
                    "outlier fraction",
                    format!("{} is not in [0, 1]", o.fraction),
                ));
            }
            nonneg("outlier magnitude", o.position)?;
            nonneg("outlier magnitude", o.orientation)?;
        }
        match &self.tracker {
            TrackerPlacement::World { position } if !position.iter().all(|v| v.is_finite()) => {
                Err(Error::invalid("tracker position", "not finite"))
            }
            TrackerPlacement::Fixed {
                tracker_from_world: t,
            } if !t
                .translation
                .iter()
                .chain(&t.rotation)
                .all(|v| v.is_finite())
                || Quaternion::from(nalgebra::Vector4::from(t.rotation)).norm() == 0.0 =>
            {
                Err(Error::invalid("tracker transform", "not a finite rotation"))
            }
            _ => Ok(()),
        }
    }
}

fn normal(rng: &mut impl Rng) -> f64 {
    StandardNormal.sample(rng)
}

fn unit_vector(rng: &mut impl Rng) -> Vector3<f64> {
    Vector3::from(UnitSphere.sample(rng))
}

/// A simulated data set and the rows that received an outlier.
pub struct Simulation<R: Robot> {
    /// The simulated measurements.
    pub data: MeasurementSet<R>,
    /// Indices of the rows that got a gross outlier.
    pub outliers: Vec<usize>,
    /// The stream the configurations and noise were drawn from.
    pub stream: u64,
}

/// The simulated arm and measurement set-up.
pub struct Simulator<R: ErrorModel> {
    config: SimConfig,
    true_errors: R::Errors,
    tracker_from_world: Option<Isometry3<f64>>,
    tracker_origin: Vector3<f64>,
    elastic: Option<elastic::ElasticArm>,
}

impl<R: ErrorModel> Simulator<R> {
    /// Draws the true errors and the tracker from `config.seed`.
    pub fn new(config: SimConfig) -> Result<Self, Error> {
        config.check()?;
        let mut r = rng(config.seed, 0);
        let mut eps = R::Errors::zeros();
        for (v, id) in eps.as_mut().iter_mut().zip(R::error_ids()) {
            let s = if id.component.is_rotation() {
                config.true_errors.sigma_rotation
            } else {
                config.true_errors.sigma_translation
            };
            *v = s * normal(&mut r);
        }
        Self::build(config, eps, &mut r)
    }

    /// As [`Self::new`] with given true errors (the configured σ of the errors is not used).
    pub fn with_errors(config: SimConfig, true_errors: R::Errors) -> Result<Self, Error> {
        config.check()?;
        if !true_errors.as_ref().iter().all(|v| v.is_finite()) {
            return Err(Error::invalid("true errors", "not finite"));
        }
        let mut r = rng(config.seed, 0);
        Self::build(config, true_errors, &mut r)
    }

    fn build(config: SimConfig, eps: R::Errors, r: &mut ChaCha8Rng) -> Result<Self, Error> {
        let (tracker_from_world, tracker_origin) = match config.tracker {
            TrackerPlacement::World { position } => (None, Vector3::from(position)),
            TrackerPlacement::Fixed { tracker_from_world } => {
                let t = tracker_from_world.to_isometry();
                (Some(t), t.inverse().translation.vector)
            }
            TrackerPlacement::Random => {
                let q = Quaternion::new(normal(r), normal(r), normal(r), normal(r));
                let rot = UnitQuaternion::from_quaternion(q);
                let az = r.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                let dist = r.random_range(2.0..4.0);
                let h = r.random_range(0.0..1.0);
                let origin = Vector3::new(dist * az.cos(), dist * az.sin(), h);
                let world_from_tracker = Isometry3::from_parts(Translation3::from(origin), rot);
                (Some(world_from_tracker.inverse()), origin)
            }
        };
        Ok(Simulator {
            config,
            true_errors: eps,
            tracker_from_world,
            tracker_origin,
            elastic: None,
        })
    }

    /// The same arm, elastic: it deflects under gravity and its load
    /// ([`elastic::ElasticArm`]); errors when the model does not fit `R`.
    pub fn with_elastic(mut self, arm: elastic::ElasticArm) -> Result<Self, Error> {
        arm.check::<R>()?;
        self.elastic = Some(arm);
        Ok(self)
    }

    /// The structural model, for an elastic arm.
    pub fn elastic(&self) -> Option<&elastic::ElasticArm> {
        self.elastic.as_ref()
    }

    /// The true (noiseless) tool pose at `q` under `load` (world frame): the geometric errors
    /// plus, for an elastic arm, its deflection.
    pub fn true_pose_loaded(&self, q: &R::Joints, load: Option<&Load>) -> Isometry3<f64> {
        match &self.elastic {
            None => R::fk_with_errors(q, &self.true_errors),
            Some(arm) => {
                let mut eps = self.true_errors;
                for (e, d) in eps
                    .as_mut()
                    .iter_mut()
                    .zip(arm.deflection::<R>(q, load).as_ref())
                {
                    *e += d;
                }
                R::fk_with_errors(q, &eps)
            }
        }
    }

    /// `n` random configurations measured under payloads (kg) taken in turn: data set `stream`.
    pub fn sample_loaded(
        &self,
        n: usize,
        stream: u64,
        payloads: &[f64],
    ) -> Result<Simulation<R>, Error> {
        let mut r = rng(self.config.seed, stream.wrapping_add(1));
        let qs: Vec<R::Joints> = (0..n).map(|_| random_configuration::<R>(&mut r)).collect();
        let loads: Vec<Option<Load>> = (0..n)
            .map(|i| (!payloads.is_empty()).then(|| Load::payload(payloads[i % payloads.len()])))
            .collect();
        self.measure_with(&qs, &loads, stream, &mut r)
    }

    /// The given configurations under the given loads, measured with the noise of data set
    /// `stream` (`loads`: one per configuration, or empty for none).
    pub fn measure_loaded(
        &self,
        qs: &[R::Joints],
        loads: &[Option<Load>],
        stream: u64,
    ) -> Result<Simulation<R>, Error> {
        if !loads.is_empty() && loads.len() != qs.len() {
            return Err(Error::invalid(
                "loads",
                format!("{} loads for {} configurations", loads.len(), qs.len()),
            ));
        }
        let mut r = rng(self.config.seed, stream.wrapping_add(1));
        self.measure_with(qs, loads, stream, &mut r)
    }

    /// The configuration the simulator was built with.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The full true error vector ε.
    pub fn true_errors(&self) -> &R::Errors {
        &self.true_errors
    }

    /// `ε* = reduce(ε_true)` for a measurement kind.
    pub fn true_reduced(&self, kind: Measurement) -> Vec<f64> {
        R::reduce_dyn(kind, &self.true_errors)
    }

    /// `p_tracker = T·p_world`, when the data is expressed in a tracker frame.
    pub fn tracker_from_world(&self) -> Option<Isometry3<f64>> {
        self.tracker_from_world
    }

    /// Where the tracker is (world frame).
    pub fn tracker_origin(&self) -> Vector3<f64> {
        self.tracker_origin
    }

    /// The true (noiseless) tool pose at `q`, in the world frame.
    pub fn true_pose(&self, q: &R::Joints) -> Isometry3<f64> {
        self.true_pose_loaded(q, None)
    }

    /// `n` random configurations, measured: data set `stream`.
    ///
    /// Errors only when the settings are so extreme that a value overflows.
    pub fn sample(&self, n: usize, stream: u64) -> Result<Simulation<R>, Error> {
        let mut r = rng(self.config.seed, stream.wrapping_add(1));
        let qs: Vec<R::Joints> = (0..n).map(|_| random_configuration::<R>(&mut r)).collect();
        self.measure_with(&qs, &[], stream, &mut r)
    }

    /// The given configurations, measured with the noise of data set `stream`.
    pub fn measure(&self, qs: &[R::Joints], stream: u64) -> Result<Simulation<R>, Error> {
        let mut r = rng(self.config.seed, stream.wrapping_add(1));
        self.measure_with(qs, &[], stream, &mut r)
    }

    fn measure_with(
        &self,
        qs: &[R::Joints],
        loads: &[Option<Load>],
        stream: u64,
        r: &mut ChaCha8Rng,
    ) -> Result<Simulation<R>, Error> {
        let cfg = &self.config;
        let pose_kind = cfg.kind == Measurement::Pose;
        let frame = self.tracker_from_world.unwrap_or_else(Isometry3::identity);
        let mut samples = Vec::with_capacity(qs.len());
        for (i, q) in qs.iter().enumerate() {
            let load = loads.get(i).copied().flatten();
            let world = self.true_pose_loaded(q, load.as_ref());
            let dist = (world.translation.vector - self.tracker_origin).norm();
            let sp = cfg.noise.position_sigma(dist);
            let sr = cfg.noise.orientation_sigma();
            let mut m = frame * world;
            m.translation.vector += Vector3::from_fn(|_, _| sp * normal(r));
            if pose_kind {
                let n = Vector3::from_fn(|_, _| sr * normal(r));
                m.rotation = UnitQuaternion::new(n) * m.rotation;
            }
            let mut s = if pose_kind {
                Sample::pose(*q, &m)
            } else {
                Sample::position(*q, m.translation.vector)
            };
            s.load = load;
            if cfg.write_sigma && cfg.noise != NoiseModel::None {
                s.sigma_position = (sp > 0.0).then_some(sp);
                s.sigma_orientation = (pose_kind && sr > 0.0).then_some(sr);
            }
            samples.push(s);
        }
        let mut outliers = Vec::new();
        if let Some(o) = &cfg.outliers {
            let count = ((o.fraction * qs.len() as f64).round() as usize).min(qs.len());
            outliers = index::sample(r, qs.len(), count).into_vec();
            outliers.sort_unstable();
            for &i in &outliers {
                let s = &mut samples[i];
                s.position += o.position * unit_vector(r);
                if let Some(rot) = s.rotation() {
                    let d = UnitQuaternion::new(o.orientation * unit_vector(r));
                    s.orientation = Some(*(d * rot).quaternion());
                }
            }
        }
        let kind = cfg.kind;
        Ok(Simulation {
            data: MeasurementSet::new(kind, samples)?,
            outliers,
            stream,
        })
    }
}

/// What a simulation knows and an identification should recover (YAML).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundTruth {
    /// The robot's name.
    pub robot: String,
    /// Whether the model has the base frame's errors `E_0`.
    pub base_errors: bool,
    /// The settings, including seed and noise model.
    pub config: SimConfig,
    /// Number of poses in the data set.
    pub poses: usize,
    /// Data-set stream of the seed.
    pub stream: u64,
    /// Rows with an outlier.
    pub outliers: Vec<usize>,
    /// The full true ε.
    pub true_errors: Vec<NamedValue>,
    /// `reduce_pose(ε)`.
    pub true_reduced_pose: Vec<NamedValue>,
    /// `reduce_position(ε)`.
    pub true_reduced_position: Vec<NamedValue>,
    /// The exactly equivalent full-pose `ε*` ([`Simulator::equivalent_reduced`]).
    pub equivalent_reduced_pose: Vec<NamedValue>,
    /// The best-fitting position-only `ε*`.
    pub equivalent_reduced_position: Vec<NamedValue>,
    /// `p_tracker = T·p_world` when the data is in a tracker frame.
    pub tracker_from_world: Option<RigidTransform>,
    /// The tracker's position in the world (m).
    #[serde(deserialize_with = "crate::io::named::finite_array")]
    pub tracker_origin: [f64; 3],
    /// The structural model of an elastic arm (its deflection is not in the errors above).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elastic: Option<elastic::ElasticArm>,
    /// The true run-time setup (targets, pivots, planes) of a simulated campaign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setup: Option<setup::TrueSetup>,
}

impl GroundTruth {
    /// The YAML text.
    pub fn to_yaml(&self) -> String {
        output::to_yaml(self)
    }

    /// Writes the YAML to a new file (see [`Overwrite`]).
    pub fn write_yaml(&self, path: impl AsRef<Path>, overwrite: Overwrite) -> Result<(), Error> {
        output::write_yaml(path.as_ref(), self, overwrite)
    }

    /// Reads a ground-truth file (numbers finite, quaternion a unit one; errors give the line).
    pub fn read_yaml(path: impl AsRef<Path>) -> Result<Self, Error> {
        output::read_yaml(path.as_ref())
    }

    /// Parses ground-truth YAML (`path` only names the source in errors).
    pub fn from_yaml(text: &str, path: &Path) -> Result<Self, Error> {
        output::parse_yaml(text, path)
    }

    /// The true ε as the robot's vector, after checking robot and names.
    pub fn errors<R: ErrorModel>(&self) -> Result<R::Errors, Error> {
        check_robot::<R>(&self.robot)?;
        let v = values_for::<R>("true errors", R::error_ids(), &self.true_errors)?;
        Ok(R::Errors::from_slice(&v).expect("length checked against the ids"))
    }
}
