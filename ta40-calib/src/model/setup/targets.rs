//! Targets on the tool known at run time (laser-tracker reflectors in their nests), and the
//! kind that measures their positions.

use super::point::TargetPoint;
use crate::io::data::{Sample, Samples};
use crate::model::measure::{MeasurementKind, SampleRows, SetupRows, MAX_SETUP};
use crate::model::residual::Residual;
use crate::model::weights::Weights;
use crate::Error;
use nalgebra::{Isometry3, Vector3};
use ta40_model::{ErrorModel, Measurement};

/// The nominal offsets of the targets in the tool frame (the frame the model's `fk` gives), in
/// campaign order: target 1 is `offsets[0]` (the CSV's `target` column counts from 1).
///
/// Their errors are setup unknowns `tK.dx, tK.dy, tK.dz` (tool frame) of every kind that
/// measures targets.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSet {
    offsets: Vec<Vector3<f64>>,
}

impl TargetSet {
    /// The targets at `offsets` (m, tool frame). Errors for none, more than five, or a
    /// non-finite offset.
    pub fn new(offsets: Vec<Vector3<f64>>) -> Result<Self, Error> {
        if offsets.is_empty() || offsets.len() > 5 {
            return Err(Error::invalid(
                "targets",
                format!("{} targets; 1 to 5 are supported", offsets.len()),
            ));
        }
        if let Some(k) = offsets
            .iter()
            .position(|o| !o.iter().all(|v| v.is_finite()))
        {
            return Err(Error::invalid(
                "targets",
                format!("target {}: the offset is not finite", k + 1),
            ));
        }
        Ok(TargetSet { offsets })
    }

    /// One target at the tool point itself (the compiled tool frame's origin).
    pub fn tool_point() -> Self {
        TargetSet {
            offsets: vec![Vector3::zeros()],
        }
    }

    /// The nominal offsets.
    pub fn offsets(&self) -> &[Vector3<f64>] {
        &self.offsets
    }

    /// Number of targets.
    pub fn len(&self) -> usize {
        self.offsets.len()
    }

    /// Always false (a set has at least one target).
    pub fn is_empty(&self) -> bool {
        self.offsets.is_empty()
    }

    /// The setup unknowns' names: `t1.dx, t1.dy, t1.dz, t2.dx, …`.
    pub fn names(&self) -> Vec<String> {
        (1..=self.len())
            .flat_map(|t| ["dx", "dy", "dz"].map(|c| format!("t{t}.{c}")))
            .collect()
    }

    /// Number of setup unknowns (3 per target).
    pub fn unknowns(&self) -> usize {
        3 * self.len()
    }

    /// `sample`'s target exists.
    pub(crate) fn check<R: ta40_model::Robot>(&self, sample: &Sample<R>) -> Result<(), String> {
        if usize::from(sample.target) >= self.len() {
            return Err(format!(
                "target {} does not exist (the campaign has {} target{})",
                sample.target + 1,
                self.len(),
                if self.len() == 1 { "" } else { "s" }
            ));
        }
        Ok(())
    }

    /// The offset of target `t` with its error from `setup` (the first [`Self::unknowns`]
    /// values).
    pub fn offset(&self, t: u16, setup: &[f64]) -> Vector3<f64> {
        let t = usize::from(t).min(self.len() - 1);
        let d = setup
            .get(3 * t..3 * t + 3)
            .map_or(Vector3::zeros(), Vector3::from_column_slice);
        self.offsets[t] + d
    }

    /// The measured point of `sample` on the model pose.
    pub(crate) fn point<R: ta40_model::Robot>(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
    ) -> TargetPoint {
        TargetPoint::new(model, &self.offset(sample.target, setup))
    }

    /// `∂row/∂(target offsets)` of a row `uᵀ·x` into `row` (`u = e_i` for a coordinate).
    pub(crate) fn setup_row(&self, t: u16, point: &TargetPoint, u: &Vector3<f64>, row: &mut [f64]) {
        let t = usize::from(t).min(self.len() - 1);
        let g = point.rotation.transpose() * u;
        row[3 * t..3 * t + 3].copy_from_slice(g.as_slice());
    }
}

/// The positions of one or more targets on the tool (a laser tracker and reflectors): 3 rows
/// per sample, the sample's `target` chooses the offset. Built on the full-pose `G_e` (every
/// generated model has it) through the row map of `setup::point`; the unknowns are the
/// pose's `ε*` and the targets' offsets, of which the run-time elimination
/// ([`crate::solve::eliminate`]) keeps an independent set.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetPositions {
    /// The targets.
    pub targets: TargetSet,
}

impl<R: ErrorModel> MeasurementKind<R> for TargetPositions {
    fn name(&self) -> &str {
        "target positions"
    }
    fn observation(&self) -> Measurement {
        Measurement::Pose
    }
    fn rows(&self) -> usize {
        3
    }
    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error> {
        if !set.reading().has_position() {
            return Err(Error::KindMismatch {
                requested: "target-position",
                available: set.reading().name(),
            });
        }
        Ok(())
    }
    fn setup_names(&self) -> Vec<String> {
        debug_assert!(self.targets.unknowns() <= MAX_SETUP);
        self.targets.names()
    }
    fn check(&self, sample: &Sample<R>) -> Result<(), String> {
        self.targets.check(sample)
    }
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        let x = self.targets.point(sample, model, setup);
        let w = 1.0 / sample.sigma_position.unwrap_or(weights.position);
        let mut out = SampleRows {
            rows: 3,
            map: Some([[0.0; 6]; 6]),
            ..SampleRows::EMPTY
        };
        let d = sample.position - x.position;
        for i in 0..3 {
            out.residual[i] = d[i];
            out.weight[i] = w;
            if let Some(m) = out.map.as_mut() {
                m[i] = x.map_row(i);
            }
        }
        out
    }
    fn setup_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        out: &mut SetupRows,
    ) {
        let x = self.targets.point(sample, model, setup);
        for (i, row) in out.iter_mut().take(3).enumerate() {
            row.fill(0.0);
            self.targets
                .setup_row(sample.target, &x, &Vector3::ith(i, 1.0), row);
        }
    }
    fn residual(&self, sample: &Sample<R>, model: &Isometry3<f64>, setup: &[f64]) -> Residual {
        Residual {
            position: sample.position - self.targets.point(sample, model, setup).position,
            orientation: None,
        }
    }
}
