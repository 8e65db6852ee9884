//! A telescoping ballbar: the distance from a fixed pivot to a target on the tool, one row
//! per sample.
//!
//! `d = ‖x − c‖ + b`: `x` the target ([`super::point`]), `c` the pivot (world frame), `b` the
//! bar's reading offset (0 when the bar is read as an absolute length; an unknown when only its
//! changes are trusted). With `u = (x − c)/‖x − c‖`: `∂d/∂ΔX = uᵀ·L`, `∂d/∂r = uᵀ·R`,
//! `∂d/∂c = −uᵀ`, `∂d/∂b = 1`. A ballbar cannot see a rigid motion of the arm about its pivot:
//! the base frame's errors go with the pivot (the run-time elimination names them).

use super::targets::TargetSet;
use crate::io::data::{Reading, Sample, Samples};
use crate::model::measure::{MeasurementKind, SampleRows, SetupRows, MAX_SETUP};
use crate::model::residual::Residual;
use crate::model::weights::Weights;
use crate::Error;
use nalgebra::{DMatrix, DVector, Isometry3, Vector3};
use ta40_model::{ErrorModel, Measurement, Robot};

/// The bar's length: known (the reading is the distance) or identified (the reading is the
/// distance plus an unknown constant).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BarLength {
    /// Readings are absolute distances.
    #[default]
    Known,
    /// Readings carry an unknown constant offset `b`, identified.
    Identified,
}

/// The ballbar kind (see the module documentation). Setup unknowns: the target offsets, each
/// pivot's position `pK.x, pK.y, pK.z` (world frame, corrections to [`Self::pivots`]), and
/// `bar` with [`BarLength::Identified`].
#[derive(Debug, Clone, PartialEq)]
pub struct Ballbar {
    /// The target(s) the bar's tool cup holds.
    pub targets: TargetSet,
    /// First guesses of the pivots (world frame), pivot 1 first.
    pub pivots: Vec<Vector3<f64>>,
    /// Whether the reading offset is identified.
    pub length: BarLength,
    /// The reading offset `b₀` (m): the constant for a known length, the first guess of `b`
    /// for an identified one (a calibrated campaign carries the identified value).
    pub reading_offset: f64,
}

impl Ballbar {
    /// Pivot `k` (world frame) at the full setup vector `setup`.
    pub fn pivot_at(&self, k: u16, setup: &[f64]) -> Vector3<f64> {
        self.pivot(k, setup)
    }

    /// The reading offset `b` at `setup` ([`Self::reading_offset`] for a known length).
    pub fn offset_at(&self, setup: &[f64]) -> f64 {
        self.offset(setup)
    }

    fn pivot(&self, k: u16, setup: &[f64]) -> Vector3<f64> {
        let k = usize::from(k).min(self.pivots.len().saturating_sub(1));
        let at = self.targets.unknowns() + 3 * k;
        let d = setup
            .get(at..at + 3)
            .map_or(Vector3::zeros(), Vector3::from_column_slice);
        self.pivots[k] + d
    }

    fn offset(&self, setup: &[f64]) -> f64 {
        match self.length {
            BarLength::Known => self.reading_offset,
            BarLength::Identified => {
                self.reading_offset
                    + setup
                        .get(self.targets.unknowns() + 3 * self.pivots.len())
                        .copied()
                        .unwrap_or(0.0)
            }
        }
    }

    /// The model distance and its direction `u` for `sample`.
    fn geometry<R: Robot>(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
    ) -> (super::point::TargetPoint, f64, Vector3<f64>) {
        let x = self.targets.point(sample, model, setup);
        let v = x.position - self.pivot(sample.station, setup);
        let n = v.norm();
        let u = if n > 0.0 { v / n } else { Vector3::z() };
        (x, n + self.offset(setup), u)
    }

    /// A closed-form first guess of pivot `k` from the nominal model: the sphere
    /// `‖x_i − c‖² = (d_i − b₀)²` through the samples of that pivot (`b₀` the reading offset), linear in `(c, ‖c‖²)` and
    /// solved by least squares (SVD). Errors with fewer than 4 samples of the pivot or when
    /// their points are coplanar (the sphere's centre is then undetermined).
    pub fn fit_pivot<R: ErrorModel>(
        set: &dyn Samples<R>,
        targets: &TargetSet,
        pivot: u16,
        reading_offset: f64,
    ) -> Result<Vector3<f64>, Error> {
        let mut rows: Vec<[f64; 5]> = Vec::new();
        set.for_each(&mut |_, _, s| {
            if s.station == pivot {
                if let Some(d) = s.distance {
                    let d = d - reading_offset;
                    let x = targets.point(s, &R::fk(&s.q), &[]).position;
                    rows.push([
                        2.0 * x.x,
                        2.0 * x.y,
                        2.0 * x.z,
                        -1.0,
                        x.norm_squared() - d * d,
                    ]);
                }
            }
            Ok(())
        })?;
        if rows.len() < 4 {
            return Err(Error::invalid(
                "ballbar",
                format!(
                    "pivot {}: {} distances; at least 4 are needed to place it",
                    pivot + 1,
                    rows.len()
                ),
            ));
        }
        let a = DMatrix::from_fn(rows.len(), 4, |i, j| rows[i][j]);
        let b = DVector::from_fn(rows.len(), |i, _| rows[i][4]);
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        if svd.singular_values.min() <= 1e-9 * smax {
            return Err(Error::invalid(
                "ballbar",
                format!(
                    "pivot {}: the tool points lie on one plane or line, the pivot is undetermined",
                    pivot + 1
                ),
            ));
        }
        let sol = svd
            .solve(&b, 0.0)
            .map_err(|e| Error::Numerical(format!("ballbar pivot fit: {e}")))?;
        Ok(Vector3::new(sol[0], sol[1], sol[2]))
    }
}

impl<R: ErrorModel> MeasurementKind<R> for Ballbar {
    fn name(&self) -> &str {
        "ballbar"
    }
    fn observation(&self) -> Measurement {
        Measurement::Pose
    }
    fn rows(&self) -> usize {
        1
    }
    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error> {
        super::accepts_stations(
            set,
            Reading::Distance,
            "ballbar",
            self.pivots.len(),
            "pivot",
        )
    }
    fn setup_names(&self) -> Vec<String> {
        let mut names = self.targets.names();
        for k in 1..=self.pivots.len() {
            names.extend(["x", "y", "z"].map(|c| format!("p{k}.{c}")));
        }
        if self.length == BarLength::Identified {
            names.push("bar".into());
        }
        debug_assert!(names.len() <= MAX_SETUP);
        names
    }
    fn check(&self, sample: &Sample<R>) -> Result<(), String> {
        self.targets.check(sample)?;
        super::check_station(sample, self.pivots.len(), "pivot")?;
        if sample.distance.is_none() {
            return Err("no distance".into());
        }
        Ok(())
    }
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        let (x, d, u) = self.geometry(sample, model, setup);
        let mut out = SampleRows {
            rows: 1,
            map: Some([[0.0; 6]; 6]),
            ..SampleRows::EMPTY
        };
        out.residual[0] = sample.distance.unwrap_or(d) - d;
        out.weight[0] = 1.0 / sample.sigma_position.unwrap_or(weights.position);
        if let Some(m) = out.map.as_mut() {
            m[0] = x.map_along(&u);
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
        let (x, _, u) = self.geometry(sample, model, setup);
        let row = &mut out[0];
        row.fill(0.0);
        self.targets.setup_row(sample.target, &x, &u, row);
        let k = usize::from(sample.station);
        let at = self.targets.unknowns() + 3 * k;
        for i in 0..3 {
            row[at + i] = -u[i];
        }
        if self.length == BarLength::Identified {
            row[self.targets.unknowns() + 3 * self.pivots.len()] = 1.0;
        }
    }
    fn residual(&self, sample: &Sample<R>, model: &Isometry3<f64>, setup: &[f64]) -> Residual {
        let (_, d, u) = self.geometry(sample, model, setup);
        Residual {
            position: u * (sample.distance.unwrap_or(d) - d),
            orientation: None,
        }
    }
}
