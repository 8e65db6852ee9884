//! Shared by the description tests: an independent URDF chain (the `ta40-oracle` crate: urdf-rs,
//! its own tree walk and matrix product; nothing from ta40-codegen's reader or converter), an
//! independent numerical rank (central finite differences of the error model, SVD), and loading
//! helpers.
#![allow(dead_code)]

use nalgebra::{DMatrix, Isometry3, Matrix4, Rotation3, Translation3, UnitQuaternion};
use std::path::PathBuf;
use ta40_codegen::analysis::{characteristic_length, fk_with_errors};
use ta40_codegen::attr::Source;
use ta40_codegen::dh::DhModel;
use ta40_codegen::error::DescError;
use ta40_codegen::load::{load_text, Loaded};
use ta40_codegen::prove::{prove, Proven};
use ta40_core::SplitMix64;
use ta40_oracle::rank::scaled_rank;
use ta40_oracle::urdf::UrdfOracle;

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

/// The URDF's own chain from `base` to `tip` ([`ta40_oracle::urdf::UrdfOracle`]: urdf-rs, its
/// own walk up and down the tree and matrix product); it applies `<mimic>` itself
/// (`q_j = m·q_leader + o`, the leader found by name on the path), so `q` holds the independent
/// joints only.
pub struct Oracle {
    chain: UrdfOracle,
    pub dof: usize,
}

impl Oracle {
    pub fn new(text: &str, base: &str, tip: &str) -> Oracle {
        let chain = UrdfOracle::from_text(text, Some(base), Some(tip))
            .expect("the oracle reads the fixture");
        let dof = chain.dof();
        Oracle { chain, dof }
    }

    pub fn fk(&self, q: &[f64]) -> Isometry3<f64> {
        isometry(&self.chain.fk(q))
    }

    /// Random independent configurations inside the URDF's limits.
    pub fn configs(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        self.chain.configs(count, seed)
    }

    /// Identifiable errors of the URDF chain itself ([`UrdfOracle::error_rank`]).
    pub fn error_rank(&self, rows: usize, len: f64) -> usize {
        self.chain.error_rank(rows, len)
    }
}

/// A rigid 4×4 matrix as an isometry.
pub fn isometry(m: &Matrix4<f64>) -> Isometry3<f64> {
    let r = Rotation3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into_owned());
    Isometry3::from_parts(
        Translation3::from(m.fixed_view::<3, 1>(0, 3).into_owned()),
        UnitQuaternion::from_rotation_matrix(&r),
    )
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
    scaled_rank(j)
}
