//! Back-substitution of one root ψ3 (Manocha & Canny 1994, IEEE T-RA 10(5), §V): ψ4, ψ5 from
//! the null vector of `Σ(ψ3)`, θ1, θ2 from `Q·v12 = P'·v45`, θ6 from the orientation, then a
//! few Newton steps on the full forward kinematics (the elimination's rounding is ~1e-8 at
//! worst near close roots; the steps bring it to rounding of the FK), and the FK check that
//! rejects spurious roots.

use super::eliminate::{sigma_at, theta12, Eliminated};
use super::fit::{eval3, rz};
use super::General6r;
use crate::ik::jacobian::pose_residual;
use nalgebra::{Isometry3, Matrix6, Vector6};

/// Newton steps at most.
const NEWTON: usize = 12;

/// The angle whose half-tangent is the common ratio `v[k + step] / v[k]` over the `pairs`
/// index pairs: the principal axis of the pairs `(v[k], v[k + step])` (each is ∝
/// `(cos ψ/2, sin ψ/2)`), so a ratio of ∞ (ψ = π) is as well defined as any other.
fn ratio_angle(v: &[f64], pairs: impl Iterator<Item = usize>, step: usize) -> f64 {
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for k in pairs {
        let (x, y) = (v[k], v[k + step]);
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
    }
    // Principal axis angle φ = ψ/2 (mod π), so ψ mod 2π.
    (2.0 * sxy).atan2(sxx - syy)
}

/// The six angles θ (DH, θ = q + θ⁰) of the root ψ3, before polishing; `None` if the linear
/// solves fail.
pub(super) fn angles(g: &General6r, e: &Eliminated, psi3: f64) -> Option<[f64; 6]> {
    let s = sigma_at(e, psi3);
    let svd = s.svd(false, true);
    let vt = svd.v_t?;
    let k = svd.singular_values.imin();
    let v: Vec<f64> = vt.row(k).iter().copied().collect();
    // Monomial x4^i x5^j at 3i + j (i ≤ 3, j ≤ 2).
    let psi4 = ratio_angle(&v, 0..9, 3);
    let psi5 = ratio_angle(&v, (0..4).flat_map(|i| [3 * i, 3 * i + 1]), 1);
    let b = eval3(&e.p, psi3, psi4, psi5);
    let (t1, t2) = theta12(e, &b)?;
    let th3 = psi3 + g.delta[0];
    let th4 = psi4 + g.delta[1];
    let th5 = psi5 + g.delta[2];
    // Rz(θ6) = (T1⋯T5)⁻¹·M·C6⁻¹.
    let mut t = nalgebra::Matrix4::<f64>::identity();
    for (i, th) in [t1, t2, th3, th4, th5].into_iter().enumerate() {
        t *= rz(th) * g.c[i];
    }
    let r6: nalgebra::Matrix4<f64> = t.try_inverse()? * e.m * g.c6_inv;
    let th6 = r6[(1, 0)].atan2(r6[(0, 0)]);
    let th = [t1, t2, th3, th4, th5, th6];
    th.iter().all(|v| v.is_finite()).then_some(th)
}

/// Newton steps on the full FK from `q`; the polished `q` when its residual is within `tol`
/// (position, m) and `rot_tol` (rad).
pub(super) fn polish(
    g: &General6r,
    target: &Isometry3<f64>,
    mut q: [f64; 6],
    tol: f64,
    rot_tol: f64,
) -> Option<[f64; 6]> {
    let err = |r: &[f64; 6]| {
        let p = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let o = (r[3] * r[3] + r[4] * r[4] + r[5] * r[5]).sqrt();
        (p, o)
    };
    let mut best: Option<([f64; 6], f64)> = None;
    for _ in 0..=NEWTON {
        let (x, j) = (g.jacobian)(&q);
        let r = pose_residual(target, &x);
        let (p, o) = err(&r);
        let size = p / g.scale + o;
        if best.is_none_or(|b| size < b.1) {
            best = Some((q, size));
        } else if size > 1e-3 {
            // Diverging: not this branch.
            break;
        }
        if p <= tol * 1e-3 && o <= rot_tol * 1e-3 {
            break;
        }
        let jm = Matrix6::from_fn(|r, c| j.cols[c][r]);
        let Some(dq) = jm.lu().solve(&Vector6::from_column_slice(&r)) else {
            break;
        };
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi += d;
        }
    }
    let (q, _) = best?;
    let (p, o) = err(&pose_residual(target, &(g.jacobian)(&q).0));
    (p <= tol && o <= rot_tol).then_some(q)
}
