//! Contacts with fixed planes (a touch probe, or a target brought onto a surface plate): the
//! row says the target lies on its plane, one row per sample.
//!
//! Plane `k`: `n·x = h` with `n = m/‖m‖`, `m = n₀ + a·e₁ + b·e₂` (`n₀, e₁, e₂` an orthonormal
//! frame of the first guess) and `h = h₀ + δh`; the unknowns `a, b, δh` are the plane's
//! setup unknowns. The residual is `h − n·x` (the measured distance to the plane is 0); the
//! model's value `n·x − h` has `∂/∂ΔX = nᵀ·L`, `∂/∂r = nᵀ·R`, `∂/∂a = (∂n/∂a)·x` with
//! `∂n/∂a = (e₁ − n(n·e₁))/‖m‖`, and `∂/∂δh = −1`. A plane cannot see the arm's motions along itself nor about its normal: with
//! the plane's own three unknowns, the base frame's six errors are not identifiable (the
//! run-time elimination names them). Nor is the arm's scale: an arm scaled about any point
//! touches the scaled planes at the same joint values, so contacts carry no length
//! ([`MeasurementKind::scale_setup`]: the offsets and the planes' distances grow with the arm).
//! The elimination finds that direction, drops the arm's unknown that carries most of it and
//! names it; the other lengths are identified with the angles ([`crate::solve::eliminate`],
//! [`crate::solve::scale`]).

use super::flush::{face_rows, face_setup};
use super::targets::TargetSet;
use crate::io::data::{Reading, Sample, Samples};
use crate::model::measure::{MeasurementKind, SampleRows, SetupRows, MAX_SETUP};
use crate::model::residual::Residual;
use crate::model::weights::Weights;
use crate::Error;
use nalgebra::{DMatrix, Isometry3, Vector3};
use ta40_model::{ErrorModel, Measurement};

/// A first guess of a plane: `n₀·x = h₀`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneGuess {
    /// Unit normal `n₀` (world frame).
    pub normal: Vector3<f64>,
    /// Distance `h₀` from the origin along `n₀` (m).
    pub offset: f64,
}

impl PlaneGuess {
    fn frame(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let n = self.normal.normalize();
        // Any unit vector not along n, then the cross products.
        let pick = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let e1 = n.cross(&pick).normalize();
        let e2 = n.cross(&e1);
        (n, e1, e2)
    }

    /// The plane through the nominal model's target points of the samples on plane `k`: the
    /// smallest singular direction of the centred points (SVD). Errors with fewer than 3
    /// samples, or points on a line (the plane is then undetermined).
    pub fn fit<R: ErrorModel>(
        set: &dyn Samples<R>,
        targets: &TargetSet,
        plane: u16,
    ) -> Result<PlaneGuess, Error> {
        let mut pts = Vec::new();
        set.for_each(&mut |_, _, s| {
            if s.station == plane {
                pts.push(targets.point(s, &R::fk(&s.q), &[]).position);
            }
            Ok(())
        })?;
        if pts.len() < 3 {
            return Err(Error::invalid(
                "plane",
                format!(
                    "plane {}: {} contacts; at least 3 are needed",
                    plane + 1,
                    pts.len()
                ),
            ));
        }
        let c = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
        let a = DMatrix::from_fn(pts.len(), 3, |i, j| pts[i][j] - c[j]);
        let svd = a.svd(false, true);
        let vt = svd
            .v_t
            .ok_or_else(|| Error::Numerical("plane fit: no singular vectors".into()))?;
        let s = &svd.singular_values;
        let (imin, _) = s.argmin();
        if s[(imin + 1) % 3].min(s[(imin + 2) % 3]) <= 1e-9 * s.max() {
            return Err(Error::invalid(
                "plane",
                format!("plane {}: the contacts lie on a line", plane + 1),
            ));
        }
        let n = Vector3::new(vt[(imin, 0)], vt[(imin, 1)], vt[(imin, 2)]).normalize();
        Ok(PlaneGuess {
            normal: n,
            offset: n.dot(&c),
        })
    }
}

/// How the tool meets the plane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Contact {
    /// The target point touches the plane: one row, its distance.
    #[default]
    Point,
    /// The tool's face lies flat on the plane, the target point on it: three rows, the point's
    /// distance and the two components of the face's normal across the plane's
    /// (`model::setup::flush`).
    Flush {
        /// The face's unit normal in the tool frame.
        face: Vector3<f64>,
    },
}

/// The plane-contact kind (see the module documentation). Setup unknowns: the target
/// offsets, then `planeK.a, planeK.b, planeK.h` per plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneContacts {
    /// The target(s) that touch.
    pub targets: TargetSet,
    /// First guesses of the planes, plane 1 first.
    pub planes: Vec<PlaneGuess>,
    /// A point or a flush contact.
    pub contact: Contact,
}

impl PlaneContacts {
    /// `n`, `h`, `∂n/∂a`, `∂n/∂b` of plane `k` at `setup`.
    fn plane(&self, k: u16, setup: &[f64]) -> [Vector3<f64>; 4] {
        let k = usize::from(k).min(self.planes.len().saturating_sub(1));
        let g = &self.planes[k];
        let (n0, e1, e2) = g.frame();
        let at = self.targets.unknowns() + 3 * k;
        let v = |i: usize| setup.get(at + i).copied().unwrap_or(0.0);
        let m = n0 + e1 * v(0) + e2 * v(1);
        let len = m.norm();
        let n = m / len;
        let dn = |e: Vector3<f64>| (e - n * n.dot(&e)) / len;
        [n, Vector3::new(g.offset + v(2), 0.0, 0.0), dn(e1), dn(e2)]
    }

    /// The first-guess frame's directions across plane `k`'s normal.
    fn across(&self, k: u16) -> [Vector3<f64>; 2] {
        let k = usize::from(k).min(self.planes.len().saturating_sub(1));
        let (_, e1, e2) = self.planes[k].frame();
        [e1, e2]
    }

    /// The face's normal in the world frame for a flush contact on the model pose `model`.
    fn face(&self, model: &Isometry3<f64>) -> Option<Vector3<f64>> {
        match self.contact {
            Contact::Point => None,
            Contact::Flush { face } => Some(model.rotation * face.normalize()),
        }
    }

    /// The plane's current normal and offset (world frame) at `setup`.
    pub fn plane_at(&self, k: u16, setup: &[f64]) -> PlaneGuess {
        let [n, h, ..] = self.plane(k, setup);
        PlaneGuess {
            normal: n,
            offset: h.x,
        }
    }
}

impl<R: ErrorModel> MeasurementKind<R> for PlaneContacts {
    fn name(&self) -> &str {
        match self.contact {
            Contact::Point => "plane contacts",
            Contact::Flush { .. } => "flush plane contacts",
        }
    }
    fn observation(&self) -> Measurement {
        Measurement::Pose
    }
    fn rows(&self) -> usize {
        match self.contact {
            Contact::Point => 1,
            Contact::Flush { .. } => 3,
        }
    }
    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error> {
        super::accepts_stations(
            set,
            Reading::Contact,
            "plane-contact",
            self.planes.len(),
            "plane",
        )
    }
    fn scale_setup(&self, setup: &[f64]) -> Option<Vec<f64>> {
        // Scaled about the origin: each offset and each plane's distance grow with the arm,
        // the normals stay.
        let mut v: Vec<f64> = (0..self.targets.len())
            .flat_map(|t| self.targets.offset(t as u16, setup).data.0[0])
            .collect();
        for k in 0..self.planes.len() {
            v.extend([0.0, 0.0, self.plane_at(k as u16, setup).offset]);
        }
        Some(v)
    }
    fn setup_names(&self) -> Vec<String> {
        let mut names = self.targets.names();
        for k in 1..=self.planes.len() {
            names.extend(["a", "b", "h"].map(|c| format!("plane{k}.{c}")));
        }
        debug_assert!(names.len() <= MAX_SETUP);
        names
    }
    fn check(&self, sample: &Sample<R>) -> Result<(), String> {
        self.targets.check(sample)?;
        super::check_station(sample, self.planes.len(), "plane")
    }
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        let x = self.targets.point(sample, model, setup);
        let [n, h, ..] = self.plane(sample.station, setup);
        let mut out = SampleRows {
            rows: 1,
            map: Some([[0.0; 6]; 6]),
            ..SampleRows::EMPTY
        };
        out.residual[0] = h.x - n.dot(&x.position);
        out.weight[0] = 1.0 / sample.sigma_position.unwrap_or(weights.position);
        if let Some(m) = out.map.as_mut() {
            m[0] = x.map_along(&n);
        }
        if let Some(u) = self.face(model) {
            let face = face_rows(&u, &n, &self.across(sample.station));
            let w = 1.0 / sample.sigma_orientation.unwrap_or(weights.orientation);
            out.rows = 3;
            for r in 0..2 {
                out.residual[1 + r] = -face.value[r];
                out.weight[1 + r] = w;
                if let Some(m) = out.map.as_mut() {
                    m[1 + r] = face.map[r];
                }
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
        let [n, _, da, db] = self.plane(sample.station, setup);
        let row = &mut out[0];
        row.fill(0.0);
        self.targets.setup_row(sample.target, &x, &n, row);
        // The row is `h − n·x`; the rows' Jacobian is that of the model's value `n·x − h`.
        let at = self.targets.unknowns() + 3 * usize::from(sample.station);
        row[at] = da.dot(&x.position);
        row[at + 1] = db.dot(&x.position);
        row[at + 2] = -1.0;
        if let Some(u) = self.face(model) {
            let d = face_setup(&u, &self.across(sample.station), &[da, db]);
            for (r, d) in d.iter().enumerate() {
                let row = &mut out[1 + r];
                row.fill(0.0);
                row[at] = d[0];
                row[at + 1] = d[1];
            }
        }
    }
    fn residual(&self, sample: &Sample<R>, model: &Isometry3<f64>, setup: &[f64]) -> Residual {
        let x = self.targets.point(sample, model, setup);
        let [n, h, ..] = self.plane(sample.station, setup);
        Residual {
            position: n * (h.x - n.dot(&x.position)),
            orientation: self.face(model).map(|u| -n.cross(&u)),
        }
    }
}
