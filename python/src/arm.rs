//! The Python classes: `Arm` (one generated arm) and `Calibration` (a finished calibration).

use crate::batch::batch;
use crate::calibration::{CalibrateRequest, CalibrationOutput, Source, Stats};
use crate::columns;
use crate::ops::ArmOps;
use crate::Ta40Error;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use ta40_calib::simulate::{NoiseModel, Outliers, SimConfig, TrackerPlacement, TrueErrors};
use ta40_model::nalgebra::Matrix4;
use ta40_model::Measurement;

pub(crate) fn error(message: impl Into<String>) -> PyErr {
    Ta40Error::new_err(message.into())
}

fn kind(name: &str) -> PyResult<Measurement> {
    match name {
        "pose" => Ok(Measurement::Pose),
        "position" => Ok(Measurement::Position),
        other => Err(error(format!(
            "kind: expected \"pose\" or \"position\", got {other:?}"
        ))),
    }
}

/// Measurements as Python gives them: a CSV path, or (name, values) columns.
#[derive(FromPyObject)]
enum DataArg {
    Path(PathBuf),
    Columns(Vec<(String, Vec<f64>)>),
}

impl DataArg {
    fn source(self, label: &'static str) -> PyResult<Source> {
        Ok(match self {
            DataArg::Path(p) => Source::File(p),
            DataArg::Columns(c) => Source::Text {
                label,
                text: columns::to_csv(&c).map_err(|e| error(format!("{label}: {e}")))?,
            },
        })
    }
}

/// One generated arm: its description's constants and every computation on it.
#[pyclass(frozen, module = "ta40", name = "Arm")]
pub struct Arm {
    ops: &'static dyn ArmOps,
}

impl Arm {
    /// The Python object of `ops`.
    pub fn new(ops: &'static dyn ArmOps) -> Self {
        Arm { ops }
    }
}

#[pymethods]
impl Arm {
    /// The robot's name from its description.
    #[getter]
    fn name(&self) -> &'static str {
        self.ops.name()
    }

    /// Number of independent joints (the length of q).
    #[getter]
    fn dof(&self) -> usize {
        self.ops.dof()
    }

    /// Joint names, in q order.
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        self.ops.joint_names()
    }

    /// Names of the full error vector ε (six per frame: x, y, z, s, r, p).
    #[getter]
    fn error_names(&self) -> Vec<String> {
        self.ops.error_names()
    }

    /// Names of the independent errors ε* for `kind` ("pose" or "position").
    #[pyo3(signature = (kind = "pose"))]
    fn independent_names(&self, kind: &str) -> PyResult<Vec<String>> {
        Ok(self.ops.independent_names(self::kind(kind)?))
    }

    /// Number of independent errors for `kind` ("pose" or "position").
    #[pyo3(signature = (kind = "pose"))]
    fn independent_count(&self, kind: &str) -> PyResult<usize> {
        Ok(self.ops.independent_names(self::kind(kind)?).len())
    }

    /// Tool pose(s) `[R p; 0 1]`: q of shape (dof,) gives (4, 4), (N, dof) gives (N, 4, 4).
    /// Long batches run without the GIL on `threads` threads (None: one per core); `out`: an
    /// array of the result's shape to write into (returned).
    #[pyo3(signature = (q, threads = None, out = None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'py, f64>,
        threads: Option<usize>,
        out: Option<Bound<'py, PyArrayDyn<f64>>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let ops = self.ops;
        batch(py, &q, ops.dof(), [4, 4], threads, out, &|q, o| {
            ops.fk_rows(q, o)
        })
    }

    /// The identification Jacobian J_e (6 × 6(n+1)): ΔX ≈ J_e ε with ΔX = [Δp; δφ] in the
    /// world frame. (dof,) gives (6, m), (N, dof) gives (N, 6, m); `threads` and `out` as
    /// for `fk`.
    #[pyo3(signature = (q, threads = None, out = None))]
    fn error_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'py, f64>,
        threads: Option<usize>,
        out: Option<Bound<'py, PyArrayDyn<f64>>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let ops = self.ops;
        let m = ops.error_count();
        batch(py, &q, ops.dof(), [6, m], threads, out, &|q, o| {
            ops.error_jacobian_rows(q, o)
        })
    }

    /// All IK solutions (k, dof) for the 4 × 4 tool pose `target`, nearest to `seed` first;
    /// with `model` (a calibrated model's YAML text) the solutions of the calibrated arm.
    #[pyo3(signature = (target, seed = None, model = None))]
    fn ik_all<'py>(
        &self,
        py: Python<'py>,
        target: PyReadonlyArrayDyn<'py, f64>,
        seed: Option<PyReadonlyArrayDyn<'py, f64>>,
        model: Option<String>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if target.shape() != [4, 4] {
            return Err(error(format!(
                "target: expected a 4 × 4 matrix, got shape {:?}",
                target.shape()
            )));
        }
        let t = target.as_array();
        let m = Matrix4::from_fn(|r, c| t[[r, c]]);
        let seed = seed
            .map(|s| s.as_slice().map(|v| v.to_vec()))
            .transpose()
            .map_err(|_| error("seed: the array must be C-contiguous"))?;
        let ops = self.ops;
        let sols = py
            .detach(move || ops.ik_all(&m, seed.as_deref(), model.as_deref()))
            .map_err(error)?;
        let dof = self.ops.dof();
        let flat: Vec<f64> = sols.iter().flatten().copied().collect();
        PyArray1::from_vec(py, flat).reshape(vec![sols.len(), dof])
    }

    /// A simulated campaign of the arm with random geometric errors; returns
    /// `(columns, truth_yaml)`: a dict of numpy columns in the measurement CSV's names and the
    /// ground truth. Options as the CLI's `simulate`.
    #[pyo3(signature = (
        poses = 200, seed = 1, stream = 0, sigma_translation = 1e-3, sigma_rotation = 1e-3,
        noise = "tracker", noise_position = 1e-5, noise_orientation = 1e-5, position_only = false,
        tracker_frame = false, outliers = 0.0, outlier_size = 1e-3
    ))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        poses: usize,
        seed: u64,
        stream: u64,
        sigma_translation: f64,
        sigma_rotation: f64,
        noise: &str,
        noise_position: f64,
        noise_orientation: f64,
        position_only: bool,
        tracker_frame: bool,
        outliers: f64,
        outlier_size: f64,
    ) -> PyResult<(Bound<'py, PyDict>, String)> {
        let noise = match noise {
            "tracker" => NoiseModel::LaserTracker {
                orientation: noise_orientation,
            },
            "gaussian" => NoiseModel::Gaussian {
                position: noise_position,
                orientation: noise_orientation,
            },
            "none" => NoiseModel::None,
            other => {
                return Err(error(format!(
                    "noise: expected \"tracker\", \"gaussian\" or \"none\", got {other:?}"
                )))
            }
        };
        let d = SimConfig::default();
        let config = SimConfig {
            seed,
            kind: if position_only {
                Measurement::Position
            } else {
                Measurement::Pose
            },
            true_errors: TrueErrors {
                sigma_translation,
                sigma_rotation,
            },
            noise,
            outliers: (outliers > 0.0).then_some(Outliers {
                fraction: outliers,
                position: outlier_size,
                orientation: outlier_size,
            }),
            tracker: if tracker_frame {
                TrackerPlacement::Random
            } else {
                d.tracker
            },
            ..d
        };
        let ops = self.ops;
        let sim = py
            .detach(move || ops.simulate(config, poses, stream))
            .map_err(error)?;
        let cols = columns::from_csv(&sim.csv).map_err(error)?;
        let dict = PyDict::new(py);
        for (name, values) in cols {
            dict.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok((dict, sim.truth_yaml))
    }

    /// Calibrates from `data` — a measurement CSV path, or a list of (column name, values)
    /// pairs in the CSV's names (the Python wrapper accepts any mapping of columns, e.g. a
    /// dict of arrays or a pandas DataFrame) — and returns a `Calibration`. Options as the
    /// CLI's `calibrate`.
    #[pyo3(signature = (
        data, holdout = None, position_only = false, register = false, loss = "huber",
        threshold = None, exclude_outliers = false, plausibility = true, params = "all",
        fix = Vec::new(), priors = Vec::new(), targets = Vec::new()
    ))]
    #[allow(clippy::too_many_arguments)]
    fn calibrate(
        &self,
        py: Python<'_>,
        data: DataArg,
        holdout: Option<DataArg>,
        position_only: bool,
        register: bool,
        loss: &str,
        threshold: Option<f64>,
        exclude_outliers: bool,
        plausibility: bool,
        params: &str,
        fix: Vec<String>,
        priors: Vec<String>,
        targets: Vec<String>,
    ) -> PyResult<PyCalibration> {
        let data = data.source("data")?;
        let holdout = holdout.map(|h| h.source("holdout")).transpose()?;
        let request = CalibrateRequest {
            data,
            holdout,
            position_only,
            register,
            loss: loss.into(),
            threshold,
            exclude_outliers,
            plausibility,
            params: params.into(),
            fixed: fix,
            priors,
            targets,
        };
        let ops = self.ops;
        let out = py.detach(move || ops.calibrate(&request)).map_err(error)?;
        Ok(PyCalibration { out })
    }

    fn __repr__(&self) -> String {
        format!(
            "<ta40.Arm {} ({} joints, {} errors)>",
            self.ops.name(),
            self.ops.dof(),
            self.ops.error_names().len()
        )
    }
}

/// A finished calibration: estimates with σ, diagnostics, before/after statistics, the
/// calibrated model and the CLI's output files.
#[pyclass(frozen, module = "ta40", name = "Calibration")]
pub struct PyCalibration {
    out: CalibrationOutput,
}

fn stats_dict<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("poses", s.poses)?;
    d.set_item("position_before", s.position_before.to_vec())?;
    d.set_item("position_after", s.position_after.to_vec())?;
    d.set_item(
        "orientation_before",
        s.orientation_before.map(|o| o.to_vec()),
    )?;
    d.set_item("orientation_after", s.orientation_after.map(|o| o.to_vec()))?;
    Ok(d)
}

#[pymethods]
impl PyCalibration {
    /// Names of the identified unknowns (arm first, then the setup's).
    #[getter]
    fn names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, &self.out.names)
    }

    /// Estimates of the unknowns (m, rad).
    #[getter]
    fn estimates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.out.estimates)
    }

    /// Standard deviations of the estimates.
    #[getter]
    fn sigma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.out.sigma)
    }

    /// The calibrated arm's full error vector ε.
    #[getter]
    fn errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.out.errors)
    }

    /// A-posteriori σ̂ (≈ 1 when the declared noise is right).
    #[getter]
    fn sigma0(&self) -> f64 {
        self.out.sigma0
    }

    /// Whether the iteration converged.
    #[getter]
    fn converged(&self) -> bool {
        self.out.converged
    }

    /// Accepted steps.
    #[getter]
    fn iterations(&self) -> usize {
        self.out.iterations
    }

    /// Condition number of the scaled identification Jacobian.
    #[getter]
    fn condition_number(&self) -> f64 {
        self.out.condition_number
    }

    /// Poses used.
    #[getter]
    fn poses(&self) -> usize {
        self.out.poses
    }

    /// 0-based indices of the flagged identification poses.
    #[getter]
    fn outliers(&self) -> Vec<usize> {
        self.out.outliers.clone()
    }

    /// Identification set before/after: poses, position [rms, mean, max] (m), orientation (rad).
    #[getter]
    fn training<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        stats_dict(py, &self.out.training)
    }

    /// Held-out set before/after (None without held-out data).
    #[getter]
    fn holdout<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.out
            .holdout
            .as_ref()
            .map(|h| stats_dict(py, h))
            .transpose()
    }

    /// The CLI's summary table.
    #[getter]
    fn summary(&self) -> &str {
        &self.out.summary
    }

    /// The calibrated model YAML (what `calibrated.yaml` holds; `validate`, `compensate` and
    /// `Arm.ik_all(model=...)` read it).
    fn model_yaml(&self) -> PyResult<String> {
        self.out.files.model_yaml().map_err(error)
    }

    /// The calibrated URDF text.
    fn urdf(&self) -> PyResult<String> {
        self.out.files.urdf().map_err(error)
    }

    /// Writes the CLI's output files into `dir` (created; must be new or empty), all or
    /// nothing; returns the file names.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<Vec<String>> {
        let files = &self.out.files;
        py.detach(|| files.write(&dir)).map_err(error)
    }

    fn __repr__(&self) -> String {
        format!(
            "<ta40.Calibration {} unknowns from {} poses, σ̂ = {:.3}, {}>",
            self.out.names.len(),
            self.out.poses,
            self.out.sigma0,
            if self.out.converged {
                "converged"
            } else {
                "NOT converged"
            }
        )
    }
}
