//! The operations of one generated arm behind a trait object, so that one Python class serves
//! every arm: the generic code is monomorphised once per arm here ([`Ops<R>`]) and the Python
//! layer sees only slices, strings and plain records.

use crate::calibration::{CalibrateRequest, CalibrationOutput};
use std::marker::PhantomData;
use std::path::Path;
use ta40_calib::model_io::CalibratedModel;
use ta40_calib::simulate::{SimConfig, Simulator};
use ta40_model::ik::{AnalyticIk, CalibratedIk, IkOptions};
use ta40_model::nalgebra::{Isometry3, Matrix4};
use ta40_model::{ErrorModel, FixedMatrix, FixedVector, Measurement, Robot};

/// An error for Python: the library's message, unchanged.
pub type OpResult<T> = Result<T, String>;

/// A batch's error: the 0-based row and the message about it.
pub type RowResult = Result<(), (usize, String)>;

/// A simulated campaign: the measurement CSV text and the ground truth YAML, as the CLI's
/// `simulate` writes them.
pub struct SimOutput {
    /// The measurements (the CLI's CSV format).
    pub csv: String,
    /// The true errors and the equivalent reduced vectors.
    pub truth_yaml: String,
}

/// What a Python arm object can do; implemented for every generated arm by [`Ops`].
pub trait ArmOps: Send + Sync + 'static {
    /// The description's robot name.
    fn name(&self) -> &'static str;
    /// Number of independent joints.
    fn dof(&self) -> usize;
    /// Joint names, q order.
    fn joint_names(&self) -> Vec<&'static str>;
    /// Names of the full error vector ε.
    fn error_names(&self) -> Vec<String>;
    /// Length of the full error vector ε, 6(n+1).
    fn error_count(&self) -> usize;
    /// Names of the independent errors ε* of a kind.
    fn independent_names(&self, kind: Measurement) -> Vec<String>;
    /// The tool poses `[R p; 0 1]` of the rows of `q` (`dof` values each), row-major, into
    /// `out` (16 values a row): one tight loop over the generated FK, so the batch costs one
    /// dynamic call, not one a row.
    fn fk_rows(&self, q: &[f64], out: &mut [f64]) -> RowResult;
    /// `J_e` (6 × 6(n+1)) of the rows of `q`, row-major, into `out` (6·6(n+1) values a row).
    fn error_jacobian_rows(&self, q: &[f64], out: &mut [f64]) -> RowResult;
    /// All IK solutions of the nominal arm (`model_yaml`: of the calibrated arm).
    fn ik_all(
        &self,
        target: &Matrix4<f64>,
        seed: Option<&[f64]>,
        model_yaml: Option<&str>,
    ) -> OpResult<Vec<Vec<f64>>>;
    /// A simulated campaign.
    fn simulate(&self, config: SimConfig, poses: usize, stream: u64) -> OpResult<SimOutput>;
    /// A calibration of the measurements in `request`.
    fn calibrate(&self, request: &CalibrateRequest) -> OpResult<CalibrationOutput>;
}

/// [`ArmOps`] of the arm `R`.
pub struct Ops<R>(PhantomData<fn() -> R>);

impl<R> Ops<R> {
    /// The operations of `R` (a constant: one per arm, no allocation).
    pub const NEW: Self = Ops(PhantomData);
}

/// `q` as the arm's joint array, or a message naming the expected length.
pub(crate) fn joints<R: Robot>(q: &[f64]) -> OpResult<R::Joints> {
    if let Some(bad) = q.iter().find(|v| !v.is_finite()) {
        return Err(format!("q: joint values must be finite, got {bad}"));
    }
    R::Joints::from_slice(q).ok_or_else(|| {
        format!(
            "q: {} has {} joints, got {} values",
            R::NAME,
            R::DOF,
            q.len()
        )
    })
}

/// The tool poses of the rows of `q`, row-major, into `out` (16 values a row).
#[inline(always)]
fn fk_rows<R: Robot>(q: &[f64], out: &mut [f64]) -> RowResult {
    let rows = q.chunks_exact(R::DOF).zip(out.chunks_exact_mut(16));
    for (i, (q, o)) in rows.enumerate() {
        let m = R::fk_matrix(&joints::<R>(q).map_err(|e| (i, e))?);
        // Row-major for numpy; nalgebra stores columns.
        o.copy_from_slice(m.transpose().as_slice());
    }
    Ok(())
}

/// [`fk_rows`] compiled with AVX2 and FMA, so the generated FK's AVX2 copy inlines into the
/// loop (a call to it per row, from a function without the features, was about 10 % slower).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn fk_rows_avx2_fma<R: Robot>(q: &[f64], out: &mut [f64]) -> RowResult {
    fk_rows::<R>(q, out)
}

/// A 4 × 4 homogeneous matrix as an isometry, or a message saying what is wrong with it.
pub(crate) fn isometry(t: &Matrix4<f64>) -> OpResult<Isometry3<f64>> {
    use ta40_model::nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
    if !t.iter().all(|v| v.is_finite()) {
        return Err("target: the matrix has non-finite entries".into());
    }
    let bottom = [t[(3, 0)], t[(3, 1)], t[(3, 2)], t[(3, 3)]];
    if bottom != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!(
            "target: the last row must be [0, 0, 0, 1], got {bottom:?}"
        ));
    }
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
    let off = (r.transpose() * r - Matrix3::identity()).abs().max();
    if off > 1e-6 || r.determinant() < 0.0 {
        return Err(format!(
            "target: the upper-left 3 × 3 block is not a rotation (‖RᵀR − I‖max = {off:.1e})"
        ));
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let p = t.fixed_view::<3, 1>(0, 3);
    Ok(Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        rotation,
    ))
}

impl<R: ErrorModel + AnalyticIk> ArmOps for Ops<R> {
    fn name(&self) -> &'static str {
        R::NAME
    }

    fn dof(&self) -> usize {
        R::DOF
    }

    fn joint_names(&self) -> Vec<&'static str> {
        R::joints().iter().map(|j| j.name).collect()
    }

    fn error_names(&self) -> Vec<String> {
        R::error_ids().iter().map(|id| id.to_string()).collect()
    }

    fn error_count(&self) -> usize {
        R::N_ERRORS
    }

    fn independent_names(&self, kind: Measurement) -> Vec<String> {
        R::kept(kind).iter().map(|id| id.to_string()).collect()
    }

    fn fk_rows(&self, q: &[f64], out: &mut [f64]) -> RowResult {
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            return unsafe { fk_rows_avx2_fma::<R>(q, out) };
        }
        fk_rows::<R>(q, out)
    }

    fn error_jacobian_rows(&self, q: &[f64], out: &mut [f64]) -> RowResult {
        let cols = R::N_ERRORS;
        let rows = q.chunks_exact(R::DOF).zip(out.chunks_exact_mut(6 * cols));
        for (i, (q, o)) in rows.enumerate() {
            let j = R::error_jacobian(&joints::<R>(q).map_err(|e| (i, e))?);
            let data = j.as_slice(); // column-major, 6 rows
            for (k, o) in o.iter_mut().enumerate() {
                *o = data[(k % cols) * 6 + k / cols];
            }
        }
        Ok(())
    }

    fn ik_all(
        &self,
        target: &Matrix4<f64>,
        seed: Option<&[f64]>,
        model_yaml: Option<&str>,
    ) -> OpResult<Vec<Vec<f64>>> {
        let target = isometry(target)?;
        let seed = seed.map(joints::<R>).transpose()?;
        let nominal: Vec<R::Joints> = match R::ik_analytic(&target, seed.as_ref()) {
            Some(s) => s.iter().copied().collect(),
            // No analytic solver for this arm: the numerical multi-start (64 starts).
            None => {
                ta40_model::ik::solve_all::<R>(&target, &IkOptions::default(), 64, seed.as_ref())
                    .iter()
                    .copied()
                    .collect()
            }
        };
        let Some(text) = model_yaml else {
            return Ok(nominal.iter().map(|q| q.as_ref().to_vec()).collect());
        };
        let model =
            CalibratedModel::from_yaml::<R>(text, Path::new("model")).map_err(|e| e.to_string())?;
        let eps = model.full_errors::<R>().map_err(|e| e.to_string())?;
        let ik = CalibratedIk::<R>::new(&eps).map_err(|e| e.to_string())?;
        let mut out: Vec<R::Joints> = Vec::new();
        for start in &nominal {
            if let Some(sol) = ik.chain.newton(R::joints(), &target, start, &ik.newton) {
                let distinct = out.iter().all(|q| {
                    q.as_ref()
                        .iter()
                        .zip(sol.q.as_ref())
                        .any(|(a, b)| (a - b).abs() > 1e-9)
                });
                if distinct {
                    out.push(sol.q);
                }
            }
        }
        Ok(out.iter().map(|q| q.as_ref().to_vec()).collect())
    }

    fn simulate(&self, config: SimConfig, poses: usize, stream: u64) -> OpResult<SimOutput> {
        let sim = Simulator::<R>::new(config).map_err(|e| e.to_string())?;
        let s = sim.sample(poses, stream).map_err(|e| e.to_string())?;
        let truth = sim.ground_truth(&s).map_err(|e| e.to_string())?;
        Ok(SimOutput {
            csv: s.data.to_csv_string(),
            truth_yaml: truth.to_yaml(),
        })
    }

    fn calibrate(&self, request: &CalibrateRequest) -> OpResult<CalibrationOutput> {
        crate::calibration::run::<R>(request)
    }
}
