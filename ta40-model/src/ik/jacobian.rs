//! The geometric (manipulator) Jacobian from the DH frames, and the pose residual.

use crate::{JointKind, Robot};
use nalgebra::{Isometry3, Vector3};

/// Most joints the numerical solvers handle (stack storage).
pub const MAX_DOF: usize = 12;

/// Geometric Jacobian `∂[p; φ]/∂q` of the tool point, world frame, one 6-column per joint:
/// revolute `[z_{i−1} × (p − o_{i−1}); z_{i−1}]`, prismatic `[z_{i−1}; 0]`, with `z_{i−1}` and
/// `o_{i−1}` the axis and origin of DH frame i−1 (joint i's axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobian {
    /// Columns `[v; ω]` per joint (the first `n` are used).
    pub cols: [[f64; 6]; MAX_DOF],
    /// Number of joints.
    pub n: usize,
}

impl Jacobian {
    /// All zero, for `n` ≤ [`MAX_DOF`] joints (panics above: callers check the DOF first).
    pub fn zeros(n: usize) -> Self {
        assert!(n <= MAX_DOF, "at most {MAX_DOF} joints");
        Jacobian {
            cols: [[0.0; 6]; MAX_DOF],
            n,
        }
    }

    /// Fills column `i` for a joint of `kind` whose axis is `z` through `o`, tool point `p`.
    #[inline]
    pub fn set_column(
        &mut self,
        i: usize,
        kind: JointKind,
        z: &Vector3<f64>,
        o: &Vector3<f64>,
        p: &Vector3<f64>,
    ) {
        self.cols[i] = kind.jacobian_column(z, o, p);
    }

    /// Fills all columns from the world frames 0…n−1 (frame i−1 carries joint i's axis).
    pub fn from_frames(frames: &[Isometry3<f64>], kinds: &[JointKind], p: &Vector3<f64>) -> Self {
        let mut j = Jacobian::zeros(kinds.len());
        for (i, (f, &k)) in frames.iter().zip(kinds).enumerate() {
            let z = f.rotation * Vector3::z();
            j.set_column(i, k, &z, &f.translation.vector, p);
        }
        j
    }

    /// As an `6 × n` nalgebra matrix.
    pub fn to_dmatrix(&self) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(6, self.n, |r, c| self.cols[c][r])
    }
}

/// The tool pose and the geometric Jacobian of `R` at `q`, from one `R::frames(q)` call.
pub fn geometric_jacobian<R: Robot>(q: &R::Joints) -> (Isometry3<f64>, Jacobian) {
    let frames = R::frames(q);
    let frames = frames.as_ref();
    let n = frames.len() - 1;
    let tool = frames[n] * R::tool();
    let p = tool.translation.vector;
    let mut j = Jacobian::zeros(R::DOF);
    // One column per independent joint; a coupled (`<mimic>`) row adds m × its own column to
    // its leader's (q_row = m·q_leader + o).
    for (f, row) in frames[..n].iter().zip(R::row_joints()) {
        let z = f.rotation * Vector3::z();
        let col = row.kind.jacobian_column(&z, &f.translation.vector, &p);
        for (c, v) in j.cols[row.joint].iter_mut().zip(col) {
            *c += row.multiplier * v;
        }
    }
    (tool, j)
}

/// `[Δp; δφ]` from `actual` to `target`: `Δp = p_target − p`, `R_target = exp([δφ]×)·R`.
#[inline]
pub fn pose_residual(target: &Isometry3<f64>, actual: &Isometry3<f64>) -> [f64; 6] {
    let dp = target.translation.vector - actual.translation.vector;
    let w = (target.rotation * actual.rotation.inverse()).scaled_axis();
    [dp.x, dp.y, dp.z, w.x, w.y, w.z]
}
