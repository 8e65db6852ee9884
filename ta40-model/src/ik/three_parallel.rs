//! Analytic IK of a 6R arm whose axes 2, 3, 4 are parallel and whose axes 5 and 6 meet (the
//! UR3/5/10/16 type), for the solver the macro generates: the generated code passes a `const`
//! [`ThreeParallelParams`] decided by the model compiler, so the constants fold into the inlined
//! [`solve`]. Standard DH, `θ_i = q_i + θ⁰_i`.
//!
//! With `sin α2 = sin α3 = 0` (`σ_k = cos α_k = ±1`) frame 4 relative to frame 1 is
//! `Rz(φ)·Rx(β)` with `φ = θ2 + σ2 θ3 + σ2σ3 θ4` and `β = α2 + α3 + α4`, and joints 2–4 move
//! everything in planes normal to axis 2 (frame 1's z). With `a5 = 0` axes 5 and 6 meet at the
//! origin of frame 5, `o5 = p6 + R06·Rx(−α6)·(−a6, 0, −d6)`, known from the target. Then:
//!
//! * **θ1** (subproblem 4): the height of `o5` along axis 2 is a constant,
//!   `[A1⁻¹ o5]_z = h = d2 + σ2 d3 + σ2σ3 d4 + cos β·d5`, i.e.
//!   `sin α1 (s1 x − c1 y) = h − cos α1 (z − d1)`: `θ1 = ψ + asin(k/ρ)` or `ψ + π − asin(k/ρ)`;
//! * **θ5** (subproblem 4): axis 6's component along axis 2 is
//!   `M22 = cos β cos α5 − sin β sin α5 cos θ5` with `M = R01ᵀ·R06·Rx(α6)ᵀ =
//!   Rz(φ)·Rx(β)·Rz(θ5)·Rx(α5)·Rz(θ6)`; `|sin θ5|` from the length of M's third column's xy part
//!   (accurate near θ5 = 0), two signs;
//! * **θ6** from M's third row, `ẑᵀM = (0, sin β, cos β)·Rz(θ5)·Rx(α5)·Rz(θ6)` (subproblem 1),
//!   then **φ** as the rotation about z fitting `M = Rz(φ)·Q` over all three columns;
//! * **θ2, θ3** as the planar 2R reaching `o4 = o5 − d5 z4` minus `a4` along `Rz(φ)x̂`
//!   (subproblem 3, two elbows), and `θ4` from φ.
//!
//! Every candidate is checked against the target (position within `tolerance`, rotation
//! within `tolerance / length`, Frobenius), on the DH product regrouped as
//! `A1 · [Rz(φ)Rx(β), planar 2R] · A5 · A6` — exact for `sin α2 = sin α3 = 0`: the rotation once
//! per (θ1, θ5) in frame 1, the 2R's end per elbow; the height along axis 2 and θ1's equation hold
//! within the slack of their clamps. A returned solution is never an approximation; near a
//! boundary of reach the argument of asin/acos is clamped only within that slack.
//!
//! Cost (the solver is meant to take well under a microsecond): 24 atan2 for 8 solutions — θ5,
//! the elbow angle γ and its offset are computed once for both signs, θ4 = φ − θ2 − θ3 by
//! subtraction — and no full FK per candidate.
//!
//! Singular cases give finite solutions: axis 6 parallel to axes 2–4 (θ5 = 0 or π on the UR) is a
//! continuum in (θ6, φ): θ6 is the seed's (θ⁰6 without one) and φ fitted, one representative;
//! `o5` on axis 1 with `h = 0` leaves θ1 free (the seed's, else θ⁰1); `o4` on axis 2
//! (`a2 = a3`, elbow folded) leaves θ2 free likewise; double roots (stretched elbow, `|k| = ρ`)
//! are returned once.

// Matrix code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

use super::kernels::{angle, mul3, rzrx, unit};
use super::solutions::{wrap_into_limits, Solutions};
use crate::JointSpec;
use nalgebra::Isometry3;
pub use ta40_core::ik_family::ThreeParallelParams;
use ta40_core::pieper::Rigid;

/// Solutions closer than this (max-abs, rad) are one solution.
const DUPLICATE: f64 = 1e-6;
/// `|w|²` below which θ6 is free (axis 6 parallel to axes 2–4).
const WRIST_SINGULAR2: f64 = 1e-24;
/// Slack of `|cos θ5| ≤ 1` (rounding of a unit vector's entries).
const COS_SLACK: f64 = 1e-12;

/// `(cos, sin)` of `a − b` from the pairs of `a` and `b`.
#[inline(always)]
fn sub(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 + a.1 * b.1, a.1 * b.0 - a.0 * b.1)
}

/// The arcsine pair of `v` (clamped), as `(cos, sin)` of `asin v` and `π − asin v`.
#[inline(always)]
fn asin_pair(v: f64) -> [(f64, f64); 2] {
    let s = v.clamp(-1.0, 1.0);
    let c = (1.0 - s * s).max(0.0).sqrt();
    [(c, s), (-c, s)]
}

/// All solutions of the arm for `target` (world tool pose); see the module docs.
#[inline(always)]
pub fn solve(
    k: &ThreeParallelParams,
    joints: &[JointSpec],
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
) -> Solutions<[f64; 6]> {
    solve_within(k, joints, target, seed, k.tolerance)
}

/// [`solve`] with the reach checks (the clamps of θ1's arcsine and the elbow's arccosine, the
/// orientation and 2R residuals) relaxed to `slack` (m), for the starts of the calibrated arm's
/// IK (`AnalyticIk::ik_starts`): a branch pair just out of reach is returned clamped. The
/// singular cases (the wrist centre on axis 1, the elbow folded onto axis 2) keep the solver's
/// own tolerance: with a slack of centimetres they would otherwise swallow regular poses.
pub fn solve_relaxed(
    k: &ThreeParallelParams,
    joints: &[JointSpec],
    target: &Isometry3<f64>,
    slack: f64,
) -> Solutions<[f64; 6]> {
    solve_within(k, joints, target, None, k.tolerance.max(slack))
}

/// [`solve`] with the reach checks' tolerance `reach_tol` (m).
#[inline(always)]
fn solve_within(
    k: &ThreeParallelParams,
    joints: &[JointSpec],
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
    reach_tol: f64,
) -> Solutions<[f64; 6]> {
    let mut out = Solutions::new();
    if joints.len() != 6 {
        return out;
    }
    // T06 = B⁻¹ · X · T_tool⁻¹.
    let mut t = Rigid::from_isometry(target);
    if !k.tool_identity {
        t = t.then(&k.tool_inv);
    }
    if !k.base_identity {
        t = k.base_inv.then(&t);
    }
    let seed_theta = |i: usize| seed.map_or(k.theta0[i], |s| s[i] + k.theta0[i]);
    let tol = k.tolerance;
    // o5 (the intersection of axes 5 and 6) in frame 0, with the height above frame 1's origin.
    let w6 = k.wrist_in_6;
    let o5 = [0, 1, 2].map(|i| t.p[i] + t.r[i][0] * w6[0] + t.r[i][1] * w6[1] + t.r[i][2] * w6[2]);
    let (x, y, z) = (o5[0], o5[1], o5[2] - k.d[0]);
    let (ca1, sa1) = (k.ca[0], k.sa[0]);
    // θ1: s1·x − c1·y = kk.
    let kk = (k.h - ca1 * z) / sa1;
    let rho = x.hypot(y);
    let mut cs1 = [(1.0, 0.0); 2];
    // Joints chosen rather than solved (bit i = joint i): a continuum's representative.
    let free1 = u32::from(rho <= tol);
    let n1 = if rho <= tol {
        if kk.abs() > reach_tol {
            return out;
        }
        cs1[0] = seed_theta(0).sin_cos().swap();
        1
    } else {
        if kk.abs() > rho + reach_tol {
            return out;
        }
        let psi = (x / rho, y / rho);
        let pair = asin_pair(kk / rho);
        cs1[0] = add(psi, pair[0]);
        cs1[1] = add(psi, pair[1]);
        2
    };
    // Rx(α6)ᵀ folded into R06's columns.
    let (ca6, sa6) = (k.ca[5], k.sa[5]);
    let mut r06 = t.r;
    if sa6 != 0.0 || ca6 != 1.0 {
        for row in &mut r06 {
            let (yy, zz) = (row[1], row[2]);
            row[1] = ca6 * yy - sa6 * zz;
            row[2] = sa6 * yy + ca6 * zz;
        }
    }
    let (cb, sb) = (k.cb, k.sb);
    let (ca5, sa5) = (k.ca[4], k.sa[4]);
    let (s2g, s23) = (k.ca[1], k.ca[1] * k.ca[2]);
    let (d5, a4) = (k.d[4], k.a[3]);
    let (a2, a3) = (k.a[1], k.a[2]);
    let rtol2 = (reach_tol / k.length) * (reach_tol / k.length);
    for (i1, &(c1, s1)) in cs1[..n1].iter().enumerate() {
        if i1 == 1 && (cs1[1].0 - cs1[0].0).abs() + (cs1[1].1 - cs1[0].1).abs() < 1e-15 {
            continue; // double root (|k| = ρ)
        }
        // M = R01ᵀ · R06 · Rx(α6)ᵀ.
        let r01 = rzrx(c1, s1, ca1, sa1);
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = r01[0][i] * r06[0][j] + r01[1][i] * r06[1][j] + r01[2][i] * r06[2][j];
            }
        }
        let c5 = (cb * ca5 - m[2][2]) / (sb * sa5);
        if !c5.is_finite() || c5.abs() > 1.0 + COS_SLACK {
            continue;
        }
        let c5 = c5.clamp(-1.0, 1.0);
        let vy = -cb * sa5 * c5 - sb * ca5;
        let rho2 = m[0][2] * m[0][2] + m[1][2] * m[1][2];
        let s5abs = (rho2 - vy * vy).max(0.0).sqrt() / sa5.abs();
        // θ5 = ±t5: one atan2 for both signs.
        let t5 = angle(c5, s5abs);
        let th1 = angle(c1, s1);
        // o5 in frame 1.
        let ux = c1 * x + s1 * y - k.a[0];
        let uy = -s1 * x + c1 * y;
        let o5x = ux;
        let o5y = ca1 * uy + sa1 * z;
        for sign in [1.0, -1.0] {
            if sign < 0.0 && s5abs == 0.0 {
                break;
            }
            let (c5, s5) = unit(c5, sign * s5abs);
            // θ6 from M's third row.
            let w0 = sb * s5;
            let w1 = sb * c5 * ca5 + cb * sa5;
            let ww = w0 * w0 + w1 * w1;
            let free6 = free1 | if ww < WRIST_SINGULAR2 { 1 << 5 } else { 0 };
            let (c6, s6, th6) = if ww < WRIST_SINGULAR2 {
                let t = seed_theta(5);
                let (s, c) = t.sin_cos();
                (c, s, t)
            } else {
                let (c, s) = (w0 * m[2][0] + w1 * m[2][1], w1 * m[2][0] - w0 * m[2][1]);
                let t = angle(c, s);
                let (c, s) = unit(c, s);
                (c, s, t)
            };
            // φ: M = Rz(φ)·Q, Q = Rx(β)·Rz(θ5)·Rx(α5)·Rz(θ6), fitted over all columns.
            let q = mul3(
                &[[1.0, 0.0, 0.0], [0.0, cb, -sb], [0.0, sb, cb]],
                &mul3(&rzrx(c5, s5, ca5, sa5), &rzrx(c6, s6, 1.0, 0.0)),
            );
            let (mut pc, mut ps) = (0.0, 0.0);
            for j in 0..3 {
                pc += m[0][j] * q[0][j] + m[1][j] * q[1][j];
                ps += m[1][j] * q[0][j] - m[0][j] * q[1][j];
            }
            let (cphi, sphi) = unit(pc, ps);
            // The orientation check, once for both elbows: R01ᵀ·R06·Rx(α6)ᵀ = Rz(φ)·Q
            // (frame 4 relative to frame 1 is exactly Rz(φ)·Rx(β) for sin α2 = sin α3 = 0,
            // so this is the DH product's rotation, compared in frame 1).
            let mut dr2 = 0.0;
            for j in 0..3 {
                let e0 = cphi * q[0][j] - sphi * q[1][j] - m[0][j];
                let e1 = sphi * q[0][j] + cphi * q[1][j] - m[1][j];
                let e2 = q[2][j] - m[2][j];
                dr2 += e0 * e0 + e1 * e1 + e2 * e2;
            }
            if dr2.is_nan() || dr2 > rtol2 {
                continue;
            }
            let phi = angle(cphi, sphi);
            // The planar 2R: P = a2·Rz(θ2)x̂ + a3·Rz(θ2 + γ)x̂, γ = σ2 θ3.
            let px = o5x - d5 * sphi * sb - a4 * cphi;
            let py = o5y + d5 * cphi * sb - a4 * sphi;
            let p2 = px * px + py * py;
            let cg = (p2 - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
            let slack = (p2.sqrt() + reach_tol) * reach_tol / (a2 * a3).abs();
            if !cg.is_finite() || cg.abs() > 1.0 + slack {
                continue;
            }
            let cg = cg.clamp(-1.0, 1.0);
            let sg_abs = (1.0 - cg * cg).max(0.0).sqrt();
            // One atan2 each for the elbow angle and its offset, shared by both elbows.
            let gamma = angle(cg, sg_abs);
            let folded = p2 <= tol * tol;
            let free = free6 | if folded { 1 << 1 } else { 0 };
            let (cp, sp) = unit(px, py);
            let tp = if folded { 0.0 } else { angle(px, py) };
            let (ce, se) = (a2 + a3 * cg, a3 * sg_abs);
            let te = angle(ce, se);
            let (ce, se) = unit(ce, se);
            for gsign in [1.0, -1.0] {
                if gsign < 0.0 && sg_abs == 0.0 {
                    break;
                }
                let sg = gsign * sg_abs;
                let (th2, cs2) = if folded {
                    let t = seed_theta(1);
                    let (s, c) = t.sin_cos();
                    (t, (c, s))
                } else {
                    (tp - gsign * te, sub((cp, sp), (ce, gsign * se)))
                };
                // Position check: the 2R's end against P (the rest of the DH product's
                // translation, the height along axis 2 and θ1, holds by construction within the
                // reach slack above).
                let cs23 = add(cs2, (cg, sg));
                let ex = a2 * cs2.0 + a3 * cs23.0 - px;
                let ey = a2 * cs2.1 + a3 * cs23.1 - py;
                let e2 = ex * ex + ey * ey;
                if e2.is_nan() || e2 > reach_tol * reach_tol {
                    continue;
                }
                let g = gsign * gamma;
                let th = [th1, th2, s2g * g, s23 * (phi - th2 - g), sign * t5, th6];
                let mut qv = [0.0; 6];
                let inside = (0..6).all(|i| {
                    let prefer = seed.map(|s| s[i]);
                    wrap_into_limits(&joints[i], th[i] - k.theta0[i], prefer)
                        .map(|v| qv[i] = v)
                        .is_some()
                });
                if inside {
                    out.push_unique_free(qv, DUPLICATE, free);
                }
            }
        }
    }
    if let Some(s) = seed {
        out.sort_by_distance(s);
    }
    out
}

/// `(cos, sin)` of `a + b`.
#[inline(always)]
fn add(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.1 * b.0 + a.0 * b.1)
}

trait Swap {
    fn swap(self) -> (f64, f64);
}
impl Swap for (f64, f64) {
    /// `sin_cos()` gives (sin, cos); the solver keeps (cos, sin).
    #[inline(always)]
    fn swap(self) -> (f64, f64) {
        (self.1, self.0)
    }
}
