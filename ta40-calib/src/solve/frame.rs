//! The registration inside the fit: the measurement frame's six unknowns estimated together
//! with the chosen parameters.
//!
//! [`crate::register`] fits the tracker frame to the *nominal* model. When the parameters are
//! the full `ε*`, the base frame's errors `E_0` absorb what that fit leaves. A smaller
//! parametrisation (joint offsets, a subset, fixed values) has no such room: holding the
//! registration fixed then lets a parameter that moves the measurements like a frame move
//! (joint 1's offset rotates everything about axis 1) take up the registration's error, and it
//! would be reported as identified. [`FrameKind`] wraps a measurement kind with a small rigid
//! correction `F` of the world frame, left-multiplied on the model pose (`F·T(q, ε)`):
//! translation `(x, y, z)` and rotation vector `(p, s, r)` (about x, y, z, the error model's
//! naming). Its six unknowns are setup unknowns, so the run-time elimination
//! ([`crate::eliminate`], setup unknowns first) keeps them and drops — with a name and the
//! combination of frame unknowns it equals — every parameter the data cannot tell from the
//! frame. The fitted `F` then folds into the registration ([`fold`]).

use crate::data::{Sample, Samples};
use crate::error::Setting;
use crate::measure::{MeasurementKind, SampleRows, SetupRows, MAX_ROWS, MAX_SETUP};
use crate::residual::Residual;
use crate::system::Weights;
use crate::Error;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use ta40_model::{ErrorModel, Measurement};

/// Names of the frame unknowns, in the order of the vector (`frame_x` … `frame_r`).
pub const FRAME_NAMES: [&str; 6] = [
    "frame_x", "frame_y", "frame_z", "frame_s", "frame_r", "frame_p",
];

/// Number of frame unknowns.
pub const FRAME_UNKNOWNS: usize = 6;

/// The rigid correction of the six frame unknowns `(x, y, z, s, r, p)`: translation `(x, y, z)`
/// and the rotation `exp([p, s, r])` (rotation vector about x, y, z).
pub fn correction(v: &[f64]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::from_scaled_axis(Vector3::new(v[5], v[3], v[4])),
    )
}

/// `inner` with the measurement frame's six unknowns after its own setup unknowns.
pub struct FrameKind<'a, R: ErrorModel> {
    inner: &'a dyn MeasurementKind<R>,
    own: usize,
}

impl<'a, R: ErrorModel> FrameKind<'a, R> {
    /// Errors when `inner` has too many setup unknowns to add six.
    pub fn new(inner: &'a dyn MeasurementKind<R>) -> Result<Self, Error> {
        let own = inner.setup_names().len();
        if own + FRAME_UNKNOWNS > MAX_SETUP {
            return Err(Error::setting(
                Setting::Register,
                format!(
                    "registration inside the fit: `{}` has {own} setup unknowns; with the \
                     measurement frame's six that is more than {MAX_SETUP}",
                    inner.name()
                ),
            ));
        }
        Ok(FrameKind { inner, own })
    }

    /// The frame unknowns of a full setup vector (the last six).
    pub fn frame_of<'v>(&self, setup: &'v [f64]) -> &'v [f64] {
        &setup[self.own..self.own + FRAME_UNKNOWNS]
    }

    /// `F·model` and `inner`'s part of `setup`.
    fn moved<'s>(&self, model: &Isometry3<f64>, setup: &'s [f64]) -> (Isometry3<f64>, &'s [f64]) {
        (correction(self.frame_of(setup)) * model, &setup[..self.own])
    }
}

/// `∂(twist of the observation at p)/∂(frame)`: a world twist `[t; φ]` moves the point `p` by
/// `t + φ × p` and turns the frame by `φ`. Rows: observation rows (3 or 6); columns
/// `(x, y, z, s, r, p)`.
fn twist_rows(p: &Vector3<f64>, rows: usize) -> [[f64; FRAME_UNKNOWNS]; 6] {
    let mut out = [[0.0; FRAME_UNKNOWNS]; 6];
    // −[p]× in the (about-x, about-y, about-z) rotation order.
    let cross = -Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0);
    // Columns of the frame vector (x, y, z, s, r, p): rotation components about y, z, x.
    let rot_axis = [1usize, 2, 0];
    for i in 0..3 {
        out[i][i] = 1.0;
        for (c, &axis) in rot_axis.iter().enumerate() {
            out[i][3 + c] = cross[(i, axis)];
        }
    }
    if rows == 6 {
        for (c, &axis) in rot_axis.iter().enumerate() {
            out[3 + axis][3 + c] = 1.0;
        }
    }
    out
}

impl<R: ErrorModel> MeasurementKind<R> for FrameKind<'_, R> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn observation(&self) -> Measurement {
        self.inner.observation()
    }
    fn rows(&self) -> usize {
        self.inner.rows()
    }
    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error> {
        self.inner.accepts(set)
    }
    fn setup_names(&self) -> Vec<String> {
        let mut names = self.inner.setup_names();
        names.extend(FRAME_NAMES.iter().map(|n| n.to_string()));
        names
    }
    fn setup_initial(&self) -> Vec<f64> {
        let mut v = self.inner.setup_initial();
        v.extend([0.0; FRAME_UNKNOWNS]);
        v
    }
    fn check(&self, sample: &Sample<R>) -> Result<(), String> {
        self.inner.check(sample)
    }
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        let (moved, own) = self.moved(model, setup);
        self.inner.sample_rows(sample, &moved, own, weights)
    }
    fn setup_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        out: &mut SetupRows,
    ) {
        let (moved, own) = self.moved(model, setup);
        for row in out.iter_mut() {
            row.fill(0.0);
        }
        if self.own > 0 {
            self.inner.setup_rows(sample, &moved, own, out);
        }
        // The frame's columns: the observation's twist, through the kind's row map if any.
        let obs_rows = self.observation().rows();
        let twist = twist_rows(&moved.translation.vector, obs_rows);
        let sr = self
            .inner
            .sample_rows(sample, &moved, own, &Weights::default());
        for (r, row) in out.iter_mut().enumerate().take(sr.rows.min(MAX_ROWS)) {
            for c in 0..FRAME_UNKNOWNS {
                row[self.own + c] = match &sr.map {
                    None => twist[r][c],
                    Some(l) => (0..obs_rows).map(|k| l[r][k] * twist[k][c]).sum(),
                };
            }
        }
    }
    fn residual(&self, sample: &Sample<R>, model: &Isometry3<f64>, setup: &[f64]) -> Residual {
        let (moved, own) = self.moved(model, setup);
        self.inner.residual(sample, &moved, own)
    }
}

/// The registration with the fitted frame folded in: data in the tracker frame satisfy
/// `p_tracker = tracker_from_world·F·T(q, ε)`, so the new `tracker_from_world` is the old one
/// times `F`.
pub fn fold(tracker_from_world: &Isometry3<f64>, frame: &[f64]) -> Isometry3<f64> {
    tracker_from_world * correction(frame)
}

/// The measurement frame as fitted with the parameters, and the parameters it hides.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameEstimate {
    /// The six frame unknowns `(x, y, z, s, r, p)` at the estimate (m, rad).
    pub values: [f64; FRAME_UNKNOWNS],
    /// Their standard deviations (NaN for one the data did not determine).
    pub sigma: [f64; FRAME_UNKNOWNS],
    /// The parameters the elimination dropped, each with the combination (of frame unknowns,
    /// mostly) it moves the measurements like: held at their start, never reported.
    pub dropped: Vec<crate::eliminate::Dropped>,
}

impl FrameEstimate {
    /// From the frame part of the fitted setup vector, the identification (σ of the frame
    /// unknowns) and the elimination; `all`: keep every dropped unknown, else only those that
    /// are combinations of frame unknowns.
    pub fn new<R: ErrorModel>(
        frame: &[f64],
        id: &crate::identify::Identification<R>,
        elimination: &crate::eliminate::Elimination,
        all: bool,
    ) -> Self {
        let mut values = [0.0; FRAME_UNKNOWNS];
        values.copy_from_slice(&frame[..FRAME_UNKNOWNS]);
        let mut sigma = [f64::NAN; FRAME_UNKNOWNS];
        for (k, name) in FRAME_NAMES.iter().enumerate() {
            if let Some(u) = id.setup.iter().find(|u| u.name == *name) {
                sigma[k] = u.sigma;
            }
        }
        let dropped = elimination
            .dropped
            .iter()
            .filter(|d| {
                !d.name.starts_with("frame_")
                    && (all || d.like.iter().any(|(n, _)| n.starts_with("frame_")))
            })
            .cloned()
            .collect();
        FrameEstimate {
            values,
            sigma,
            dropped,
        }
    }

    /// `registration` with this frame folded in ([`fold`]).
    pub fn registration(
        &self,
        registration: &crate::register::Registration,
    ) -> crate::register::Registration {
        crate::register::Registration {
            tracker_from_world: fold(&registration.tracker_from_world, &self.values),
            fit: registration.fit,
        }
    }

    /// The summary lines: the correction's size and the parameters not reported.
    pub fn summary(&self) -> String {
        let t = Vector3::new(self.values[0], self.values[1], self.values[2]).norm();
        let r = Vector3::new(self.values[3], self.values[4], self.values[5]).norm();
        let mut s = format!(
            "measurement frame fitted with the parameters (registration inside the fit): correction {:.3} mm, \
             {:.3} mrad from the nominal registration",
            t * 1e3,
            r * 1e3
        );
        if !self.dropped.is_empty() {
            s.push_str(
                "\nnot identifiable apart from the measurement frame (held at 0, not reported):",
            );
            for d in &self.dropped {
                s.push_str(&format!("\n  {d}"));
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twist_rows_match_finite_differences() {
        let p = Vector3::new(0.3, -0.7, 1.1);
        let rows = twist_rows(&p, 6);
        let h = 1e-7;
        for c in 0..FRAME_UNKNOWNS {
            let mut v = [0.0; 6];
            v[c] = h;
            let f = correction(&v);
            let dp = (f * nalgebra::Point3::from(p)).coords - p;
            let dphi = f.rotation.scaled_axis();
            for i in 0..3 {
                assert!((dp[i] / h - rows[i][c]).abs() < 1e-6, "row {i} col {c}");
                assert!(
                    (dphi[i] / h - rows[3 + i][c]).abs() < 1e-6,
                    "row {} col {c}",
                    3 + i
                );
            }
        }
    }
}
