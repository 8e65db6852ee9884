//! A flush contact: the tool's face lies flat on a plane (a flat tool or a probe's base pressed
//! on a surface plate). Besides the point's distance (the plane kind's row), the face's normal
//! `u = R·f` (`f` in the tool frame) lies along the plane's normal `n`: `g = n × u = 0`, two
//! rows `e_k·g` across the plane (`e₁, e₂` the plane's first-guess frame; `g ⟂ n ≈ n₀`). With
//! `u' = u + δφ × u`: `∂(e_k·g)/∂ΔX = [0 | (n·u)·e_k − (e_k·u)·n]`, and
//! `∂(e_k·g)/∂a = e_k·(∂n/∂a × u)` for a plane unknown `a`. A rigid motion of the arm with its
//! plane, or a uniform scale, leaves both unchanged.

use nalgebra::Vector3;

/// The two orientation rows of a flush contact.
#[derive(Debug, Clone, Copy)]
pub(super) struct FaceRows {
    /// The model's values `e_k·g` (the reading is 0).
    pub value: [f64; 2],
    /// `∂(e_k·g)/∂ΔX`.
    pub map: [[f64; 6]; 2],
}

/// The rows for the face normal `u` (world frame) on the plane of normal `n` and first-guess
/// frame `e`.
pub(super) fn face_rows(u: &Vector3<f64>, n: &Vector3<f64>, e: &[Vector3<f64>; 2]) -> FaceRows {
    let g = n.cross(u);
    let mut map = [[0.0; 6]; 2];
    for (row, e) in map.iter_mut().zip(e) {
        let c = e * n.dot(u) - n * e.dot(u);
        row[3..].copy_from_slice(c.as_slice());
    }
    FaceRows {
        value: [e[0].dot(&g), e[1].dot(&g)],
        map,
    }
}

/// `∂(e_k·g)/∂(a, b)` for the normal's derivatives `dn` (`∂n/∂a`, `∂n/∂b`): `[k][unknown]`.
pub(super) fn face_setup(
    u: &Vector3<f64>,
    e: &[Vector3<f64>; 2],
    dn: &[Vector3<f64>; 2],
) -> [[f64; 2]; 2] {
    let mut out = [[0.0; 2]; 2];
    for (row, e) in out.iter_mut().zip(e) {
        for (v, d) in row.iter_mut().zip(dn) {
            *v = e.dot(&d.cross(u));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    /// The map against a finite difference of `e_k·(n × u)` under a small rotation `δφ`.
    #[test]
    fn map_is_the_derivative() {
        let n = Vector3::new(0.01, -0.02, 1.0).normalize();
        let e = [Vector3::x(), Vector3::y()];
        let u = Vector3::new(0.03, 0.01, -1.0).normalize();
        let rows = face_rows(&u, &n, &e);
        let h = 1e-7;
        for k in 0..3 {
            let mut w = Vector3::zeros();
            w[k] = h;
            let moved = UnitQuaternion::from_scaled_axis(w) * u;
            let fd = face_rows(&moved, &n, &e).value;
            for (r, (f, v)) in fd.iter().zip(rows.value).enumerate() {
                let d = (f - v) / h;
                assert!((d - rows.map[r][3 + k]).abs() < 1e-6, "row {r}, δφ{k}");
            }
        }
    }
}
