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
    /// Names of the independent errors ε* of a kind.
    fn independent_names(&self, kind: Measurement) -> Vec<String>;
    /// The tool pose `[R p; 0 1]`, row-major, into `out` (16 values).
    fn fk_into(&self, q: &[f64], out: &mut [f64]) -> OpResult<()>;
    /// `J_e(q)` (6 × 6(n+1)), row-major, into `out`.
    fn error_jacobian_into(&self, q: &[f64], out: &mut [f64]) -> OpResult<()>;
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

    fn independent_names(&self, kind: Measurement) -> Vec<String> {
        R::kept(kind).iter().map(|id| id.to_string()).collect()
    }

    fn fk_into(&self, q: &[f64], out: &mut [f64]) -> OpResult<()> {
        let m = R::fk_matrix(&joints::<R>(q)?);
        // Row-major for numpy; nalgebra stores columns.
        for (i, o) in out.iter_mut().enumerate() {
            *o = m[(i / 4, i % 4)];
        }
        Ok(())
    }

    fn error_jacobian_into(&self, q: &[f64], out: &mut [f64]) -> OpResult<()> {
        let j = R::error_jacobian(&joints::<R>(q)?);
        let cols = R::N_ERRORS;
        let data = j.as_slice(); // column-major, 6 rows
        for (i, o) in out.iter_mut().enumerate() {
            *o = data[(i % cols) * 6 + i / cols];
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
