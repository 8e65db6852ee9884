//! Shared by the description tests: an independent URDF chain (urdf-rs, its own tree walk and
//! matrix product; nothing from ta40-codegen's reader or converter), an independent numerical
//! rank (central finite differences of the error model, SVD), and loading helpers.
#![allow(dead_code)]

use nalgebra::{DMatrix, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::path::PathBuf;
use ta40_codegen::analysis::{characteristic_length, fk_with_errors};
use ta40_codegen::attr::Source;
use ta40_codegen::dh::DhModel;
use ta40_codegen::error::DescError;
use ta40_codegen::load::{load_text, Loaded};
use ta40_codegen::prove::{prove, Proven};
use ta40_core::SplitMix64;

pub fn fixture(name: &str) -> (String, String) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/repro")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    (format!("repro/{name}"), text)
}

pub fn load_urdf(
    file: &str,
    text: &str,
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<Loaded, DescError> {
    let src = Source::Urdf {
        path: file.to_owned(),
        base: base.map(str::to_owned),
        tip: tip.map(str::to_owned),
    };
    load_text(&src, text, PathBuf::from(file))
}

pub fn compile(
    file: &str,
    text: &str,
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<(Loaded, Proven), DescError> {
    let l = load_urdf(file, text, base, tip)?;
    let v = prove(file, &l.model, false)?;
    Ok((l, v))
}

/// One joint of the oracle's path: origin, and for a moving joint its kind and unit axis.
pub struct Step {
    name: String,
    origin: Isometry3<f64>,
    motion: Option<(bool, Unit<Vector3<f64>>)>, // (revolute, axis)
    /// `<mimic joint multiplier offset>` as urdf-rs reads it.
    mimic: Option<(String, f64, f64)>,
    /// Sampling range of an independent joint (limits; ±π for a continuous one).
    range: (f64, f64),
}

/// The URDF's own chain from `base` to `tip`, read with urdf-rs; it applies `<mimic>` itself
/// (`q_j = m·q_leader + o`, the leader found by name on the path), so `q` holds the independent
/// joints only.
pub struct Oracle {
    steps: Vec<Step>,
    pub dof: usize,
}

impl Oracle {
    pub fn new(text: &str, base: &str, tip: &str) -> Oracle {
        let robot = urdf_rs::read_from_string(text).expect("urdf-rs reads the fixture");
        let mut path = Vec::new();
        let mut link = tip.to_owned();
        while link != base {
            let j = robot
                .joints
                .iter()
                .find(|j| j.child.link == link)
                .expect("tip below base");
            path.push(j.clone());
            link = j.parent.link.clone();
        }
        path.reverse();
        let steps: Vec<Step> = path
            .iter()
            .map(|j| {
                let [x, y, z] = j.origin.xyz.0;
                let [r, p, w] = j.origin.rpy.0;
                let origin = Isometry3::from_parts(
                    Translation3::new(x, y, z),
                    UnitQuaternion::from_euler_angles(r, p, w),
                );
                let axis = Unit::new_normalize(Vector3::from(j.axis.xyz.0));
                let motion = match j.joint_type {
                    urdf_rs::JointType::Fixed => None,
                    urdf_rs::JointType::Prismatic => Some((false, axis)),
                    _ => Some((true, axis)),
                };
                let range = match j.joint_type {
                    urdf_rs::JointType::Continuous => (-std::f64::consts::PI, std::f64::consts::PI),
                    _ => (j.limit.lower, j.limit.upper),
                };
                let mimic = j.mimic.as_ref().map(|m| {
                    (
                        m.joint.clone(),
                        m.multiplier.unwrap_or(1.0),
                        m.offset.unwrap_or(0.0),
                    )
                });
                Step {
                    name: j.name.clone(),
                    origin,
                    motion,
                    mimic,
                    range,
                }
            })
            .collect();
        let dof = steps
            .iter()
            .filter(|s| s.motion.is_some() && s.mimic.is_none())
            .count();
        Oracle { steps, dof }
    }

    /// The value of every step (0 for fixed ones) from the independent `q`.
    fn values(&self, q: &[f64]) -> Vec<f64> {
        let mut q = q.iter();
        let mut v: Vec<Option<f64>> = self
            .steps
            .iter()
            .map(|s| match (s.motion, &s.mimic) {
                (None, _) => Some(0.0),
                (Some(_), None) => Some(*q.next().expect("too few joint values")),
                (Some(_), Some(_)) => None,
            })
            .collect();
        assert!(q.next().is_none(), "too many joint values");
        // Mimics of mimics: resolve until nothing changes.
        for _ in 0..self.steps.len() {
            for (i, s) in self.steps.iter().enumerate() {
                if let (None, Some((leader, m, o))) = (v[i], &s.mimic) {
                    let l = self.steps.iter().position(|t| &t.name == leader);
                    if let Some(x) = l.and_then(|l| v[l]) {
                        v[i] = Some(m * x + o);
                    }
                }
            }
        }
        v.into_iter()
            .map(|x| x.expect("leader on the path"))
            .collect()
    }

    pub fn fk(&self, q: &[f64]) -> Isometry3<f64> {
        self.fk_err(q, None)
    }

    /// The chain with a small rigid displacement `(t, ω)` after the base, after each step's
    /// origin and at the tip (6 per slot, `6·(steps + 2)` entries): a complete error
    /// parametrisation of the URDF chain, independent of any DH table.
    pub fn fk_err(&self, q: &[f64], eps: Option<&[f64]>) -> Isometry3<f64> {
        let e = |k: usize| -> Isometry3<f64> {
            match eps {
                None => Isometry3::identity(),
                Some(e) => Isometry3::from_parts(
                    Translation3::new(e[6 * k], e[6 * k + 1], e[6 * k + 2]),
                    UnitQuaternion::from_scaled_axis(Vector3::new(
                        e[6 * k + 3],
                        e[6 * k + 4],
                        e[6 * k + 5],
                    )),
                ),
            }
        };
        let vals = self.values(q);
        let mut t = e(0);
        for (i, s) in self.steps.iter().enumerate() {
            t *= s.origin * e(i + 1);
            if let Some((rev, axis)) = s.motion {
                let v = vals[i];
                t *= if rev {
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&axis, v),
                    )
                } else {
                    Isometry3::from_parts(
                        Translation3::from(axis.into_inner() * v),
                        UnitQuaternion::identity(),
                    )
                };
            }
        }
        t * e(self.steps.len() + 1)
    }

    /// Random independent configurations inside the URDF's limits.
    pub fn configs(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut r = SplitMix64::new(seed);
        (0..count)
            .map(|_| {
                self.steps
                    .iter()
                    .filter(|s| s.motion.is_some() && s.mimic.is_none())
                    .map(|s| s.range.0 + (s.range.1 - s.range.0) * r.next_unit())
                    .collect()
            })
            .collect()
    }

    /// Identifiable errors of the URDF chain itself (its own coupling, its own complete error
    /// parametrisation [`Self::fk_err`]): numerical rank of the stacked central-difference
    /// Jacobian, `rows` = 6 (pose, orientation in metres via `len`) or 3 (position).
    pub fn error_rank(&self, rows: usize, len: f64) -> usize {
        let cols = 6 * (self.steps.len() + 2);
        let count = (2 * cols).div_ceil(rows) + 10;
        let mut j = DMatrix::zeros(rows * count, cols);
        for (k, q) in self.configs(count, 11).iter().enumerate() {
            for c in 0..cols {
                let h = 1e-6 * if c % 6 < 3 { len } else { 1.0 };
                let mut ep = vec![0.0; cols];
                let mut em = vec![0.0; cols];
                ep[c] += h;
                em[c] -= h;
                let (tp, tm) = (self.fk_err(q, Some(&ep)), self.fk_err(q, Some(&em)));
                let dp = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let dr = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h) * len;
                for r in 0..rows {
                    j[(rows * k + r, c)] = if r < 3 { dp[r] } else { dr[r - 3] };
                }
            }
        }
        scaled_rank(j)
    }
}

/// Rank after scaling columns to unit norm (columns below 1e-6 of the largest are zero),
/// singular values above 1e-6 of the largest (FD noise is ~1e-9).
fn scaled_rank(mut j: DMatrix<f64>) -> usize {
    let max = j.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    for mut c in j.column_iter_mut() {
        let n = c.norm();
        if n > 1e-6 * max {
            c /= n;
        } else {
            c.fill(0.0);
        }
    }
    let sv = j.singular_values();
    let smax = sv.max();
    sv.iter().filter(|&&s| s > 1e-6 * smax).count()
}

/// Random configurations inside the model's limits.
pub fn configs(model: &DhModel, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut r = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            model
                .joints
                .iter()
                .filter(|j| j.mimic.is_none())
                .map(|j| {
                    let (lo, hi) = j.sample_range();
                    lo + (hi - lo) * r.next_unit()
                })
                .collect()
        })
        .collect()
}

/// Largest (position m, rotation rad) difference of `a` and `b` over random configurations.
pub fn max_diff(
    model: &DhModel,
    a: impl Fn(&[f64]) -> Isometry3<f64>,
    b: impl Fn(&[f64]) -> Isometry3<f64>,
) -> (f64, f64) {
    let mut m: (f64, f64) = (0.0, 0.0);
    for q in configs(model, 500, 99) {
        let (x, y) = (a(&q), b(&q));
        m.0 =
            m.0.max((x.translation.vector - y.translation.vector).norm());
        m.1 = m.1.max(x.rotation.angle_to(&y.rotation));
    }
    m
}

/// Numerical rank of the stacked error Jacobian of the real arm (the model at its nominal
/// residual `eps0`), by central finite differences of `fk_with_errors`: `rows` = 6 (pose) or
/// 3 (position), orientation rows in metres (× the characteristic length), columns unit norm,
/// rank = singular values above 1e-6 of the largest (FD noise is ~1e-9).
pub fn fd_rank(model: &DhModel, eps0: &[f64], rows: usize) -> usize {
    let cols = eps0.len();
    let len = characteristic_length(model);
    let count = (2 * cols).div_ceil(rows) + 10;
    let qs = configs(model, count, 7);
    let mut j = DMatrix::zeros(rows * count, cols);
    for (k, q) in qs.iter().enumerate() {
        for c in 0..cols {
            let h = 1e-6 * if c % 6 < 3 { len } else { 1.0 };
            let mut ep = eps0.to_vec();
            let mut em = eps0.to_vec();
            ep[c] += h;
            em[c] -= h;
            let (tp, tm) = (fk_with_errors(model, q, &ep), fk_with_errors(model, q, &em));
            let dp = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let dr = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h) * len;
            for r in 0..rows {
                j[(rows * k + r, c)] = if r < 3 { dp[r] } else { dr[r - 3] };
            }
        }
    }
    let max = j.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    for mut c in j.column_iter_mut() {
        let n = c.norm();
        if n > 1e-6 * max {
            c /= n;
        } else {
            c.fill(0.0);
        }
    }
    let sv = j.singular_values();
    let smax = sv.max();
    sv.iter().filter(|&&s| s > 1e-6 * smax).count()
}
