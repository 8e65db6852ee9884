//! A point on the tool at a run-time offset: its position, and how its error depends on the
//! tool pose error and on the offset's own error.
//!
//! The model tool pose `(p, R)` (= `fk_with_errors` at the estimate) carries the target at
//! `r` in the tool frame: `x = p + R·r`. A tool pose error `ΔX = [Δp; δφ]` (world frame,
//! docs/design.md) moves it by `Δx = Δp + δφ × (R·r) = [I | −[R·r]×]·ΔX`, the row map `L`; an
//! error `δr` of the offset moves it by `R·δr`.

use nalgebra::{Isometry3, Matrix3, Vector3};

/// The target at `offset` (tool frame) against one model pose.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TargetPoint {
    /// `x = p + R·r` (world frame).
    pub position: Vector3<f64>,
    /// `R`: `∂x/∂r`.
    pub rotation: Matrix3<f64>,
    /// `R·r`.
    lever: Vector3<f64>,
}

impl TargetPoint {
    pub fn new(model: &Isometry3<f64>, offset: &Vector3<f64>) -> Self {
        let rotation = *model.rotation.to_rotation_matrix().matrix();
        let lever = rotation * offset;
        TargetPoint {
            position: model.translation.vector + lever,
            rotation,
            lever,
        }
    }

    /// Row `i` of `L = [I | −[R·r]×]` (`∂x_i/∂ΔX`), each of the pose's 6 rows.
    pub fn map_row(&self, i: usize) -> [f64; 6] {
        let v = self.lever;
        let mut row = [0.0; 6];
        row[i] = 1.0;
        // −[v]× row i.
        let cross = match i {
            0 => [0.0, v.z, -v.y],
            1 => [-v.z, 0.0, v.x],
            _ => [v.y, -v.x, 0.0],
        };
        row[3..].copy_from_slice(&cross);
        row
    }

    /// `uᵀ·L` for a direction `u` (the rows of a distance or a plane contact).
    pub fn map_along(&self, u: &Vector3<f64>) -> [f64; 6] {
        let mut out = [0.0; 6];
        for i in 0..3 {
            let r = self.map_row(i);
            for (o, v) in out.iter_mut().zip(r) {
                *o += u[i] * v;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    /// `L` against a finite difference of the exact point under a small pose change.
    #[test]
    fn map_is_the_derivative() {
        let model = Isometry3::from_parts(
            Translation3::new(0.4, -0.2, 1.1),
            UnitQuaternion::from_euler_angles(0.3, -0.7, 1.9),
        );
        let r = Vector3::new(0.1, -0.03, 0.05);
        let t = TargetPoint::new(&model, &r);
        let h = 1e-7;
        for k in 0..6 {
            let mut dx = [0.0; 6];
            dx[k] = h;
            let moved = Isometry3::from_parts(
                Translation3::from(model.translation.vector + Vector3::new(dx[0], dx[1], dx[2])),
                UnitQuaternion::from_scaled_axis(Vector3::new(dx[3], dx[4], dx[5]))
                    * model.rotation,
            );
            let fd = (TargetPoint::new(&moved, &r).position - t.position) / h;
            for i in 0..3 {
                assert!((fd[i] - t.map_row(i)[k]).abs() < 1e-6, "row {i} col {k}");
            }
        }
    }
}
