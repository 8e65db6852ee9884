//! A simulated real arm that the identified model did not make: the TA-40's URDF chain read by
//! the tests crate's independent oracle (urdf-rs and a plain product of joint transforms), with
//! every joint origin (fixed ones included) moved by a random rigid perturbation (σ 1 mm per
//! axis, 1 mrad per roll/pitch/yaw), targets mounted at their true offsets (the nominal ones
//! plus a placement error), and a laser tracker in its own frame 2–4 m away with σ = MPE/2 per
//! coordinate (MPE = 15 µm + 6 µm/m).

#![allow(dead_code)]

use nalgebra::{Isometry3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use ta40_calib::data::{MeasurementSet, Reading, Sample};
use ta40_calib::simulate::{random_configuration, tracker_mpe};
use ta40_model::{FixedVector, Robot, Ta40};
use ta40_tests::oracle::urdf::UrdfOracle;

pub type Joints = <Ta40 as Robot>::Joints;

pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

fn perturbation(rng: &mut ChaCha8Rng, t: f64, r: f64) -> Matrix4<f64> {
    let xyz = Vector3::new(normal(rng), normal(rng), normal(rng)) * t;
    let rpy = Vector3::new(normal(rng), normal(rng), normal(rng)) * r;
    Isometry3::from_parts(
        Translation3::from(xyz),
        UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
    )
    .to_homogeneous()
}

/// The true arm.
pub struct TrueArm {
    pub chain: UrdfOracle,
    /// The true target offsets in the true tool frame.
    pub targets: Vec<Vector3<f64>>,
    /// `p_tracker = tracker_from_world · p_world`.
    pub tracker_from_world: Isometry3<f64>,
    /// Factor on the tracker noise (1: the tracker's; 0: noise-free readings, same σ).
    pub noise_scale: f64,
    rng: std::cell::RefCell<ChaCha8Rng>,
}

impl TrueArm {
    /// The TA-40 perturbed with σ `t` (m) / `r` (rad); targets at `nominal` plus N(0, `dt`²)
    /// per axis.
    pub fn new(seed: u64, t: f64, r: f64, nominal: &[Vector3<f64>], dt: f64) -> Self {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/ta40.urdf");
        let mut chain = UrdfOracle::from_file(&path, Some("base_link"), Some("tool0")).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for s in &mut chain.steps {
            s.origin *= perturbation(&mut rng, t, r);
        }
        let targets = nominal
            .iter()
            .map(|o| o + Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * dt)
            .collect();
        let axis = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)).normalize();
        let tracker_from_world = Isometry3::from_parts(
            Translation3::new(2.6, -1.2, -0.4),
            UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 0.8),
        );
        TrueArm {
            chain,
            targets,
            tracker_from_world,
            noise_scale: 1.0,
            rng: std::cell::RefCell::new(rng),
        }
    }

    /// The same arm with joint zero offsets `dq` added (joint i at command `q_i` stands at
    /// `q_i + dq_i`): a rotation about (slide along) each moving joint's own axis after its
    /// origin.
    pub fn with_joint_offsets(mut self, dq: &[f64]) -> Self {
        use ta40_tests::oracle::OracleKind;
        let mut k = 0;
        for s in &mut self.chain.steps {
            match s.kind {
                None => {}
                Some(OracleKind::Revolute) => {
                    s.origin *= ta40_tests::oracle::mat::rodrigues(&s.axis, dq[k]);
                    k += 1;
                }
                Some(OracleKind::Prismatic) => {
                    let d = s.axis * dq[k];
                    s.origin *= ta40_tests::oracle::mat::translation(d.x, d.y, d.z);
                    k += 1;
                }
            }
        }
        self
    }

    /// Ballbar readings from `pivot` (world frame) to target `t`, σ `sigma`, one per
    /// configuration (`distance` column).
    pub fn ballbar(
        &self,
        qs: &[Joints],
        t: usize,
        pivot: &Vector3<f64>,
        sigma: f64,
    ) -> MeasurementSet<Ta40> {
        let mut rng = self.rng.borrow_mut();
        let samples = qs
            .iter()
            .map(|q| {
                let d = (self.point(q, t) - pivot).norm() + sigma * normal(&mut rng);
                let mut s = Sample::distance(*q, d).with_target(t as u16);
                s.sigma_position = Some(sigma);
                s
            })
            .collect();
        MeasurementSet::with_reading(Reading::Distance, samples).unwrap()
    }

    /// Configurations near `qs` where target `t` touches the plane `n·x = h` (world frame),
    /// found by moving joint `joint` (Newton steps on the true arm), the probe's trigger
    /// noise σ `sigma` along the normal; configurations where that fails are skipped.
    pub fn contacts(
        &self,
        qs: &[Joints],
        t: usize,
        n: &Vector3<f64>,
        h: f64,
        joint: usize,
        sigma: f64,
    ) -> MeasurementSet<Ta40> {
        let mut rng = self.rng.borrow_mut();
        let mut samples = Vec::new();
        for q0 in qs {
            let target = h + sigma * normal(&mut rng);
            let mut q = *q0;
            let f = |q: &Joints| n.dot(&self.point(q, t)) - target;
            let mut ok = false;
            for _ in 0..30 {
                let v = f(&q);
                if v.abs() < 1e-13 {
                    ok = true;
                    break;
                }
                let mut qh = q;
                qh.as_mut()[joint] += 1e-6;
                let dv = (f(&qh) - v) / 1e-6;
                if dv.abs() < 1e-3 {
                    break;
                }
                q.as_mut()[joint] -= (v / dv).clamp(-0.3, 0.3);
            }
            let within = Ta40::joints()
                .iter()
                .zip(q.as_ref())
                .all(|(j, &v)| j.within_limits(v));
            if ok && within {
                let mut s = Sample::contact(q).with_target(t as u16);
                s.sigma_position = Some(sigma);
                samples.push(s);
            }
        }
        MeasurementSet::with_reading(Reading::Contact, samples).unwrap()
    }

    /// The true tool pose (world frame).
    pub fn pose(&self, q: &Joints) -> Isometry3<f64> {
        let m = self.chain.fk(q.as_ref());
        let rot = Rotation3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into_owned());
        Isometry3::from_parts(
            Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }

    /// The true position of target `t` (world frame).
    pub fn point(&self, q: &Joints, t: usize) -> Vector3<f64> {
        self.pose(q).transform_point(&self.targets[t].into()).coords
    }

    /// σ of one coordinate of a tracker reading of `p` (world frame).
    pub fn sigma(&self, p: &Vector3<f64>) -> f64 {
        let d = (self.tracker_from_world.transform_point(&(*p).into()))
            .coords
            .norm();
        tracker_mpe(d) / 2.0
    }

    /// Tracker readings (tracker frame, noisy) of `targets` at each configuration, one row
    /// per (configuration, target), with their σ in `sigma_p`.
    pub fn measure(&self, qs: &[Joints], targets: &[usize]) -> MeasurementSet<Ta40> {
        let mut rng = self.rng.borrow_mut();
        let mut samples = Vec::new();
        for q in qs {
            for &t in targets {
                let p = self.point(q, t);
                let s = self.sigma(&p);
                let noise = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng))
                    * (s * self.noise_scale);
                let m = self.tracker_from_world.transform_point(&p.into()).coords + noise;
                let mut sample = Sample::position(*q, m).with_target(t as u16);
                sample.sigma_position = Some(s);
                samples.push(sample);
            }
        }
        MeasurementSet::with_reading(Reading::Position, samples).unwrap()
    }

    /// The noise floor of `set`: RMS over the rows of `√3·σ`.
    pub fn floor(set: &MeasurementSet<Ta40>) -> f64 {
        let n = set.len() as f64;
        (set.iter()
            .map(|s| 3.0 * s.sigma_position.unwrap().powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    }
}

/// `n` random configurations within the limits.
pub fn configurations(seed: u64, n: usize) -> Vec<Joints> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| random_configuration::<Ta40>(&mut rng))
        .collect()
}

/// A zero joint vector (for type inference in the tests).
pub fn zeros() -> Joints {
    Joints::zeros()
}
