//! The 14 Raghavan–Roth equations of a general 6R arm and their exact trigonometric
//! interpolation (Raghavan & Roth 1990/1993; the coefficients obtained numerically as in
//! Manocha & Canny 1994, "Efficient inverse kinematics for general 6R manipulators", IEEE T-RA
//! 10(5), rather than by symbolic expansion).
//!
//! With `T_i = Rz(θ_i)·C_i` (`C_i = Tz(d_i)·Tx(a_i)·Rx(α_i)·K_i` constant) and
//! `M = T_1⋯T_6`, the loop `T_3 T_4 T_5 = T_2⁻¹ T_1⁻¹ M T_6⁻¹` applied to `ẑ` (a direction)
//! and to the origin (a point) gives `l` and `p` on both sides, and neither right-hand side
//! depends on θ6 (`T_6⁻¹ ẑ = C_6⁻¹ ẑ`, `T_6⁻¹ o = C_6⁻¹ o`). The 14 functions [`equations`]
//! — `p`, `l`, `p·p`, `p·l`, `p×l`, `(p·p) l − 2 (p·l) p`, lengths divided by the arm's
//! length scale — are, by Raghavan and Roth's theorem, trilinear in `(1, sin, cos)` of θ3, θ4,
//! θ5 on the left and bilinear in those of θ1, θ2 on the right. A function of that form is
//! fixed by its values on the grid ψ ∈ {0, 2π/3, 4π/3} per angle, and the 3×3 matrix
//! `V = [1, sin ψ_k, cos ψ_k]` of that grid has the closed-form inverse
//! `V⁻¹ = (1/3)·[1 1 1; 2 sin ψ_k; 2 cos ψ_k]` (orthogonal rows up to scale: well conditioned),
//! so [`fit3`] and [`fit2`] invert the Kronecker product one axis at a time. The tests check
//! the interpolant against the functions at random off-grid angles (the structure itself).

use core::f64::consts::TAU;
use nalgebra::{Matrix4, Vector3};

/// Number of loop equations.
pub const EQ: usize = 14;

/// The grid ψ_k = 2πk/3.
pub const GRID: [f64; 3] = [0.0, TAU / 3.0, 2.0 * TAU / 3.0];

/// `(1, sin ψ, cos ψ)`: the basis of one angle (index 0, 1, 2).
#[inline]
pub fn basis(psi: f64) -> [f64; 3] {
    let (s, c) = psi.sin_cos();
    [1.0, s, c]
}

/// `Rz(θ)` as a homogeneous matrix.
pub fn rz(theta: f64) -> Matrix4<f64> {
    let (s, c) = theta.sin_cos();
    let mut m = Matrix4::identity();
    m[(0, 0)] = c;
    m[(0, 1)] = -s;
    m[(1, 0)] = s;
    m[(1, 1)] = c;
    m
}

/// The 14 equation values of a point `p` and a direction `l` (lengths divided by `scale`).
pub fn equations(p: &Vector3<f64>, l: &Vector3<f64>, scale: f64) -> [f64; EQ] {
    let p = p / scale;
    let pp = p.dot(&p);
    let pl = p.dot(l);
    let c = p.cross(l);
    let w = l * pp - p * (2.0 * pl);
    [
        p.x, p.y, p.z, l.x, l.y, l.z, pp, pl, c.x, c.y, c.z, w.x, w.y, w.z,
    ]
}

/// `p` and `l` of a homogeneous transform `t` applied to the point `o` and the direction `z`.
pub fn point_dir(
    t: &Matrix4<f64>,
    o: &Vector3<f64>,
    z: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let r = t.fixed_view::<3, 3>(0, 0);
    let tr = t.fixed_view::<3, 1>(0, 3);
    (r * o + tr, r * z)
}

/// Coefficients of `(1, sin, cos)` from values on [`GRID`] (the closed-form `V⁻¹`).
#[inline]
fn inv_v(v: [f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, &x) in v.iter().enumerate() {
        let b = basis(GRID[k]);
        out[0] += x / 3.0;
        out[1] += 2.0 * b[1] * x / 3.0;
        out[2] += 2.0 * b[2] * x / 3.0;
    }
    out
}

/// The trilinear coefficients of `f` in `(1, sin, cos)` of three angles ψa, ψb, ψc:
/// `f(ψ) = Σ c[e][9a + 3b + c]·basis(ψa)[a]·basis(ψb)[b]·basis(ψc)[c]`, from the 27 values
/// on the grid.
pub fn fit3(f: impl Fn(f64, f64, f64) -> [f64; EQ]) -> [[f64; 27]; EQ] {
    let mut v = [[0.0; 27]; EQ];
    for a in 0..3 {
        for b in 0..3 {
            for c in 0..3 {
                let y = f(GRID[a], GRID[b], GRID[c]);
                for e in 0..EQ {
                    v[e][9 * a + 3 * b + c] = y[e];
                }
            }
        }
    }
    for row in &mut v {
        invert_kronecker(row, &[1, 3, 9]);
    }
    v
}

/// Inverts the Kronecker product of the per-angle matrices `[1, sin, cos]` on the grid in
/// place, one axis at a time (`strides`: 1, 3, 9, … for the axes from the last).
fn invert_kronecker(row: &mut [f64], strides: &[usize]) {
    for &stride in strides {
        for base in 0..row.len() {
            if (base / stride) % 3 != 0 {
                continue;
            }
            let x = inv_v([row[base], row[base + stride], row[base + 2 * stride]]);
            for (k, xk) in x.into_iter().enumerate() {
                row[base + k * stride] = xk;
            }
        }
    }
}

/// The bilinear coefficients (index `3a + b`) of `f` in `(1, sin, cos)` of two angles.
pub fn fit2(f: impl Fn(f64, f64) -> [f64; EQ]) -> [[f64; 9]; EQ] {
    let mut v = [[0.0; 9]; EQ];
    for a in 0..3 {
        for b in 0..3 {
            let y = f(GRID[a], GRID[b]);
            for e in 0..EQ {
                v[e][3 * a + b] = y[e];
            }
        }
    }
    for row in &mut v {
        invert_kronecker(row, &[1, 3]);
    }
    v
}

/// Evaluates trilinear coefficients at `(ψa, ψb, ψc)`.
pub fn eval3(c: &[[f64; 27]; EQ], a: f64, b: f64, cc: f64) -> [f64; EQ] {
    let (ba, bb, bc) = (basis(a), basis(b), basis(cc));
    let mut out = [0.0; EQ];
    for (o, row) in out.iter_mut().zip(c) {
        for i in 0..27 {
            *o += row[i] * ba[i / 9] * bb[(i / 3) % 3] * bc[i % 3];
        }
    }
    out
}

/// Evaluates bilinear coefficients at `(ψa, ψb)`.
pub fn eval2(c: &[[f64; 9]; EQ], a: f64, b: f64) -> [f64; EQ] {
    let (ba, bb) = (basis(a), basis(b));
    let mut out = [0.0; EQ];
    for (o, row) in out.iter_mut().zip(c) {
        for i in 0..9 {
            *o += row[i] * ba[i / 3] * bb[i % 3];
        }
    }
    out
}
