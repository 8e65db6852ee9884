//! Analytic IK of a 6R arm with a spherical wrist (Pieper's method), for the solver the macro
//! generates: the generated code passes a `const` [`PieperParams`] (decided by the model compiler
//! from its DH table, `ta40_core::pieper`), so the constants fold into the inlined [`solve`].
//!
//! Standard DH. With `a4 = a5 = 0` and `d5 = 0` the axes of joints 4, 5, 6 meet at
//! the origin of DH frame 4 (= frame 5), the wrist centre `w`, which is constant in frame 6
//! (`Rx(−α6)·(−a6, 0, −d6)`), so the position of `w` depends on θ1…θ3 alone:
//!
//! * `p′ = w − d1 ẑ0 = Rz(θ1)·(Rx(α1)·Rz(θ2)·g(θ3) + a1 x̂)` with `g` linear in (cos θ3, sin θ3);
//! * `r = ‖p′‖² = ‖g‖² + a1² + 2a1(c2 g1 − s2 g2)` and `z = p′_z = sα1 (s2 g1 + c2 g2) + cα1 g3`
//!   (Craig §4.6–4.7 rewritten for standard DH); `‖g‖²` is linear in (cos θ3, sin θ3);
//! * `a1 = 0`: the r-equation alone gives θ3 (`a cos θ3 + b sin θ3 = d`, two roots), the
//!   z-equation then θ2 (two each); `sin α1 = 0`: the z-equation gives θ3, the r-equation θ2;
//!   otherwise eliminating θ2, `sα1²(r − F)² + 4a1²(z − cα1 g3)² = 4a1² sα1² (g1² + g2²)`, a
//!   degree-2 trigonometric polynomial in θ3 = a quartic in `tan(θ3/2)` ([`super::poly::trig_roots`]),
//!   and θ2 from the 2×2 linear system;
//! * θ1 by back-substitution; each arm solution is checked on the wrist-centre equation (and
//!   refined by a few damped Newton steps when rounding left more than 1e-13 m);
//! * orientation: `M = R03ᵀ·R06·Rx(α6)ᵀ = Rz(θ4)·Rx(α4)·Rz(θ5)·Rx(α5)·Rz(θ6)` for general α4, α5:
//!   cos θ5 from `M22`, θ4 from the third column, θ6 as the exact fit of the remaining rotation.
//!
//! Singularities give finite solutions: on axis 1 (shoulder) θ1, on axis 2 θ2, and with axes 4 and
//! 6 aligned (wrist, θ5 = 0 for the usual wrist) θ4 are taken from the seed (0 without one), the
//! other angles fitted; double roots (elbow stretched) are returned once.

// Matrix and polynomial code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

use super::kernels::{angle, mul3, rzrx, unit};
use super::solutions::{wrap_into_limits, Solutions};
use crate::JointSpec;
use nalgebra::Isometry3;
pub use ta40_core::pieper::{PieperCase, PieperParams, Rigid};

/// Residual (m) above which an arm solution gets Newton refinement.
const REFINE_ABOVE: f64 = 1e-13;
/// Squared norm below which a direction is taken as zero (singular configuration).
const TINY2: f64 = 1e-26;
/// Solutions closer than this (max-abs, rad) are one solution.
const DUPLICATE: f64 = 1e-6;
/// Squared distance (m²) of the wrist centre from axis 1 below which θ1 is also tried as free.
const NEAR_AXIS2: f64 = 1e-18;

/// Linear trigonometric form `k0 + kc·cos θ3 + ks·sin θ3`.
type Lin3 = [f64; 3];

#[inline(always)]
fn ev(l: &Lin3, c: f64, s: f64) -> f64 {
    l[0] + l[1] * c + l[2] * s
}

/// `l²` as a degree-2 trigonometric polynomial.
#[inline(always)]
fn sq(l: &Lin3) -> [f64; 6] {
    [
        l[0] * l[0],
        2.0 * l[0] * l[1],
        2.0 * l[0] * l[2],
        l[1] * l[1],
        2.0 * l[1] * l[2],
        l[2] * l[2],
    ]
}

/// The position sub-problem's θ3-dependent vectors: `g(θ3) = G0 + Gc cos θ3 + Gs sin θ3`
/// (rows g1, g2, g3), and `‖g‖² + a1² = F0 + Fc cos θ3 + Fs sin θ3`.
#[inline(always)]
fn g_coefficients(k: &PieperParams) -> ([Lin3; 3], Lin3) {
    let (a1, a2, a3) = (k.a[0], k.a[1], k.a[2]);
    let (d2, d3, d4) = (k.d[1], k.d[2], k.d[3]);
    let (ca2, sa2, ca3, sa3) = (k.ca[1], k.sa[1], k.ca[2], k.sa[2]);
    let f3 = ca3 * d4 + d3;
    let g = [
        [a2, a3, sa3 * d4],
        [-sa2 * f3, -ca2 * sa3 * d4, ca2 * a3],
        [ca2 * f3 + d2, -sa2 * sa3 * d4, sa2 * a3],
    ];
    let dot = |i: usize, j: usize| g[0][i] * g[0][j] + g[1][i] * g[1][j] + g[2][i] * g[2][j];
    // Σ Gc² = Σ Gs² and Σ Gc·Gs = 0 (f1² + f2² is constant): ‖g‖² is linear in (c3, s3).
    let f = [
        dot(0, 0) + dot(1, 1) + a1 * a1,
        2.0 * dot(0, 1),
        2.0 * dot(0, 2),
    ];
    (g, f)
}

/// All solutions of the arm for `target` (world tool pose); see the module docs.
#[inline(always)]
pub fn solve(
    k: &PieperParams,
    joints: &[JointSpec],
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
) -> Solutions<[f64; 6]> {
    let mut out = Solutions::new();
    // T06 = B⁻¹ · X · T_tool⁻¹.
    let mut t = Rigid::from_isometry(target);
    if !k.tool_identity {
        t = t.then(&k.tool_inv);
    }
    if !k.base_identity {
        t = k.base_inv.then(&t);
    }
    // Wrist centre and p′ = w − d1 ẑ.
    let wv = k.wrist_in_6;
    let mut pp = [0.0; 3];
    for (i, v) in pp.iter_mut().enumerate() {
        *v = t.p[i] + t.r[i][0] * wv[0] + t.r[i][1] * wv[1] + t.r[i][2] * wv[2];
    }
    pp[2] -= k.d[0];
    let r2 = pp[0] * pp[0] + pp[1] * pp[1] + pp[2] * pp[2];
    let z = pp[2];
    let (a1, ca1, sa1) = (k.a[0], k.ca[0], k.sa[0]);
    let (g, f) = g_coefficients(k);

    // θ3 candidates.
    let mut th3 = [(0.0, 1.0, 0.0); super::poly::TRIG_ROOTS];
    let n3 = match k.case {
        PieperCase::General => {
            let l1 = [r2 - f[0], -f[1], -f[2]];
            let l2 = [z - ca1 * g[2][0], -ca1 * g[2][1], -ca1 * g[2][2]];
            // g1² + g2² = (‖g‖² + a1²) − a1² − g3².
            let g3s = sq(&g[2]);
            let (s1, s2) = (sq(&l1), sq(&l2));
            let (wa, wb, wc) = (sa1 * sa1, 4.0 * a1 * a1, 4.0 * a1 * a1 * sa1 * sa1);
            let h = [f[0] - a1 * a1, f[1], f[2], 0.0, 0.0, 0.0];
            let mut p = [0.0; 6];
            for i in 0..6 {
                p[i] = wa * s1[i] + wb * s2[i] - wc * (h[i] - g3s[i]);
            }
            let (r, n) = super::poly::trig_roots_cs(&p);
            th3 = r;
            n
        }
        PieperCase::A1Zero => {
            let (r, n) = super::poly::trig_linear(f[1], f[2], r2 - f[0]);
            for i in 0..n {
                let (s, c) = r[i].sin_cos();
                th3[i] = (r[i], c, s);
            }
            n
        }
        PieperCase::SinAlpha1Zero => {
            let (r, n) = super::poly::trig_linear(g[2][1], g[2][2], z / ca1 - g[2][0]);
            for i in 0..n {
                let (s, c) = r[i].sin_cos();
                th3[i] = (r[i], c, s);
            }
            n
        }
    };

    // The rotation to match: M = R03ᵀ · R06 · Rx(α6)ᵀ; Rx(α6)ᵀ folds into R06's columns.
    let (ca6, sa6) = (k.ca[5], k.sa[5]);
    let mut rt = t.r;
    if sa6 != 0.0 || ca6 != 1.0 {
        for row in &mut rt {
            let (y, zz) = (row[1], row[2]);
            row[1] = ca6 * y - sa6 * zz;
            row[2] = sa6 * y + ca6 * zz;
        }
    }
    let seed_theta = |i: usize| seed.map_or(k.theta0[i], |s| s[i] + k.theta0[i]);

    for &(t3, c3, s3) in &th3[..n3] {
        let g1 = ev(&g[0], c3, s3);
        let g2 = ev(&g[1], c3, s3);
        let g3 = ev(&g[2], c3, s3);
        // θ2 candidates as (cos, sin).
        let mut cs2 = [(1.0, 0.0); 2];
        let n2 = match k.case {
            PieperCase::General => {
                let aa = (r2 - ev(&f, c3, s3)) / (2.0 * a1);
                let bz = (z - ca1 * g3) / sa1;
                cs2[0] = if g1 * g1 + g2 * g2 >= TINY2 {
                    unit(g1 * aa + g2 * bz, g1 * bz - g2 * aa)
                } else {
                    seed_theta(1).sin_cos().swap()
                };
                1
            }
            PieperCase::A1Zero | PieperCase::SinAlpha1Zero => {
                let (ca, cb, rhs) = if k.case == PieperCase::A1Zero {
                    (g2, g1, (z - ca1 * g3) / sa1)
                } else {
                    (g1, -g2, (r2 - ev(&f, c3, s3)) / (2.0 * a1))
                };
                if ca * ca + cb * cb < TINY2 {
                    cs2[0] = seed_theta(1).sin_cos().swap();
                    1
                } else {
                    let (r, n) = super::poly::trig_linear(ca, cb, rhs);
                    for i in 0..n {
                        cs2[i] = r[i].sin_cos().swap();
                    }
                    n
                }
            }
        };
        for &(c2, s2) in &cs2[..n2] {
            let th = [0.0, angle(c2, s2), t3];
            let h1 = c2 * g1 - s2 * g2;
            let h2 = s2 * g1 + c2 * g2;
            let kx = h1 + a1;
            let ky = ca1 * h2 - sa1 * g3;
            let kz = sa1 * h2 + ca1 * g3;
            // θ1; on axis 1 (shoulder singularity) it is free: the seed's, else 0 and the two
            // angles that turn the arm's plane towards the tool's approach direction. Within
            // rounding of the axis (1e-9 m: a near-double θ3 leaves that much) both are tried.
            let mut cs1s = [(1.0, 0.0); 4];
            let kxy2 = kx * kx + ky * ky;
            let mut n1 = 0;
            if kxy2 >= TINY2 {
                cs1s[0] = unit(kx * pp[0] + ky * pp[1], kx * pp[1] - ky * pp[0]);
                n1 = 1;
            }
            // Candidates from index `first_free` on are chosen, not solved: θ1 is free.
            let first_free = n1;
            if kxy2 < NEAR_AXIS2 {
                if seed.is_some() {
                    cs1s[n1] = seed_theta(0).sin_cos().swap();
                    n1 += 1;
                } else {
                    cs1s[n1] = k.theta0[0].sin_cos().swap();
                    // z3 (the wrist's first axis) at θ1 = 0, and the turn that aligns its
                    // horizontal direction with the tool's approach axis (smallest |θ5|), or
                    // opposes it, each moved into joint 1's limits.
                    let r13 = mul3(
                        &rzrx(1.0, 0.0, ca1, sa1),
                        &mul3(
                            &rzrx(c2, s2, k.ca[1], k.sa[1]),
                            &rzrx(c3, s3, k.ca[2], k.sa[2]),
                        ),
                    );
                    let (zx, zy) = unit(r13[0][2], r13[1][2]);
                    let (ax, ay) = unit(rt[0][2], rt[1][2]);
                    let (c, s) = (ax * zx + ay * zy, ay * zx - ax * zy);
                    let into = |c: f64, s: f64| {
                        let q1 = nearest_in_limits(&joints[0], angle(c, s) - k.theta0[0]);
                        (q1 + k.theta0[0]).sin_cos().swap()
                    };
                    cs1s[n1 + 1] = into(c, s);
                    cs1s[n1 + 2] = into(-c, -s);
                    n1 += 3;
                }
            }
            for (i1, &(c1, s1)) in cs1s[..n1].iter().enumerate() {
                let free = u32::from(i1 >= first_free);
                let mut th = th;
                th[0] = angle(c1, s1);
                let ex = c1 * kx - s1 * ky - pp[0];
                let ey = s1 * kx + c1 * ky - pp[1];
                let ez = kz - pp[2];
                let mut res = (ex * ex + ey * ey + ez * ez).sqrt();
                let (mut cs1, mut cs2v, mut cs3) = ((c1, s1), (c2, s2), (c3, s3));
                if res > REFINE_ABOVE {
                    res = refine_arm(k, &pp, &mut th);
                    cs1 = th[0].sin_cos().swap();
                    cs2v = th[1].sin_cos().swap();
                    cs3 = th[2].sin_cos().swap();
                }
                if res.is_nan() || res > k.tolerance {
                    continue;
                }
                // Joints 1–3 inside their limits before the wrist is solved.
                let mut q123 = [0.0; 3];
                let inside = (0..3).all(|i| {
                    let prefer = seed.map(|s| s[i]);
                    wrap_into_limits(&joints[i], th[i] - k.theta0[i], prefer)
                        .map(|v| q123[i] = v)
                        .is_some()
                });
                if inside {
                    wrist(k, joints, seed, &rt, q123, (cs1, cs2v, cs3), free, &mut out);
                }
            }
        }
    }
    if let Some(s) = seed {
        out.sort_by_distance(s);
    }
    out
}

/// The position sub-problem alone (for the 1D-search solver, [`super::search1d`]): the angles
/// (θ1, θ2, θ3), not joint values, as `(cos θ_i, sin θ_i)`, that put the point at DH frame 4's
/// origin at `p′` (`w − d1 ẑ0`), at most 8; generic poses only (a θ that is free at a
/// singularity, or a residual above `k.tolerance` after refinement, drops the candidate).
/// Angles are formed only for the rare refinement: the search calls this hundreds of times.
#[inline(always)]
pub(crate) fn arm_candidates(
    k: &PieperParams,
    pp: &[f64; 3],
    out: &mut [[(f64, f64); 3]; 8],
) -> usize {
    if k.sa[1] == 0.0 && k.sa[0] != 0.0 {
        return parallel_23_candidates(k, pp, out);
    }
    let r2 = pp[0] * pp[0] + pp[1] * pp[1] + pp[2] * pp[2];
    let z = pp[2];
    let (a1, ca1, sa1) = (k.a[0], k.ca[0], k.sa[0]);
    let (g, f) = g_coefficients(k);
    let mut th3 = [(0.0, 1.0, 0.0); super::poly::TRIG_ROOTS];
    let n3 = match k.case {
        PieperCase::General => {
            let l1 = [r2 - f[0], -f[1], -f[2]];
            let l2 = [z - ca1 * g[2][0], -ca1 * g[2][1], -ca1 * g[2][2]];
            let g3s = sq(&g[2]);
            let (s1, s2) = (sq(&l1), sq(&l2));
            let (wa, wb, wc) = (sa1 * sa1, 4.0 * a1 * a1, 4.0 * a1 * a1 * sa1 * sa1);
            let h = [f[0] - a1 * a1, f[1], f[2], 0.0, 0.0, 0.0];
            let mut p = [0.0; 6];
            for i in 0..6 {
                p[i] = wa * s1[i] + wb * s2[i] - wc * (h[i] - g3s[i]);
            }
            let (r, n) = super::poly::trig_roots_cs(&p);
            th3 = r;
            n
        }
        PieperCase::A1Zero | PieperCase::SinAlpha1Zero => {
            let (r, n) = if k.case == PieperCase::A1Zero {
                super::poly::trig_linear(f[1], f[2], r2 - f[0])
            } else {
                super::poly::trig_linear(g[2][1], g[2][2], z / ca1 - g[2][0])
            };
            for i in 0..n {
                let (s, c) = r[i].sin_cos();
                th3[i] = (r[i], c, s);
            }
            n
        }
    };
    let mut n_out = 0;
    for &(t3, c3, s3) in &th3[..n3] {
        let g1 = ev(&g[0], c3, s3);
        let g2 = ev(&g[1], c3, s3);
        let g3 = ev(&g[2], c3, s3);
        let mut cs2 = [(1.0, 0.0); 2];
        let n2 = match k.case {
            PieperCase::General => {
                if g1 * g1 + g2 * g2 < TINY2 {
                    continue;
                }
                let aa = (r2 - ev(&f, c3, s3)) / (2.0 * a1);
                let bz = (z - ca1 * g3) / sa1;
                cs2[0] = unit(g1 * aa + g2 * bz, g1 * bz - g2 * aa);
                1
            }
            PieperCase::A1Zero | PieperCase::SinAlpha1Zero => {
                let (ca, cb, rhs) = if k.case == PieperCase::A1Zero {
                    (g2, g1, (z - ca1 * g3) / sa1)
                } else {
                    (g1, -g2, (r2 - ev(&f, c3, s3)) / (2.0 * a1))
                };
                if ca * ca + cb * cb < TINY2 {
                    continue;
                }
                let (r, n) = super::poly::trig_linear(ca, cb, rhs);
                for i in 0..n {
                    cs2[i] = r[i].sin_cos().swap();
                }
                n
            }
        };
        for &(c2, s2) in &cs2[..n2] {
            let h1 = c2 * g1 - s2 * g2;
            let h2 = s2 * g1 + c2 * g2;
            let kx = h1 + a1;
            let ky = ca1 * h2 - sa1 * g3;
            if kx * kx + ky * ky < TINY2 {
                continue;
            }
            let (c1, s1) = unit(kx * pp[0] + ky * pp[1], kx * pp[1] - ky * pp[0]);
            let mut cs = [(c1, s1), (c2, s2), (c3, s3)];
            let ex = c1 * kx - s1 * ky - pp[0];
            let ey = s1 * kx + c1 * ky - pp[1];
            let ez = sa1 * h2 + ca1 * g3 - pp[2];
            let mut res = (ex * ex + ey * ey + ez * ez).sqrt();
            if res > REFINE_ABOVE {
                let mut th = [angle(c1, s1), angle(c2, s2), t3];
                res = refine_arm(k, pp, &mut th);
                cs = th.map(|t| t.sin_cos().swap());
            }
            if res.is_nan() || res > k.tolerance || n_out == out.len() {
                continue;
            }
            out[n_out] = cs;
            n_out += 1;
        }
    }
    n_out
}

/// [`arm_candidates`] when axes 2 and 3 are parallel (`sin α2 = 0`, σ = cos α2 = ±1) and axis 1
/// is not (`sin α1 ≠ 0`): the point's height along axis 2 in frame 1 is the constant
/// `h = d2 + σ(d3 + cos α3·d4)`, which gives θ1 by subproblem 4 (two solutions), and its
/// projection is a planar 2R — `Rz(θ2)·(a2, 0) + Rz(θ2 + σθ3)·v`, `v = (a3, −σ sin α3·d4)` —
/// two elbows. Closed form, no quartic (the 1D search evaluates this at every sample); up to 4
/// candidates, none where θ1 or θ2 is free.
#[inline(always)]
fn parallel_23_candidates(
    k: &PieperParams,
    pp: &[f64; 3],
    out: &mut [[(f64, f64); 3]; 8],
) -> usize {
    let (x, y, z) = (pp[0], pp[1], pp[2]);
    let (a1, ca1, sa1) = (k.a[0], k.ca[0], k.sa[0]);
    let sg = k.ca[1];
    let (ca3, sa3) = (k.ca[2], k.sa[2]);
    let h = k.d[1] + sg * (k.d[2] + ca3 * k.d[3]);
    let (vx, vy) = (k.a[2], -sg * sa3 * k.d[3]);
    let a2 = k.a[1];
    let l2 = vx * vx + vy * vy;
    // θ1: −s1·x + c1·y = (cos α1·z − h) / sin α1.
    let kk = (h - ca1 * z) / sa1;
    let rho2 = x * x + y * y;
    if !(rho2 > TINY2 && kk * kk <= rho2) || a2 * a2 * l2 < TINY2 {
        return 0;
    }
    let rho = rho2.sqrt();
    let (px, py) = (x / rho, y / rho);
    let sk = kk / rho;
    let ck = (1.0 - sk * sk).max(0.0).sqrt();
    let mut n = 0;
    for c in [ck, -ck] {
        if c == -ck && ck == 0.0 {
            break;
        }
        // (c1, s1) = Rz(ψ)·(c, sk): s1·x − c1·y = kk.
        let (c1, s1) = (px * c - py * sk, py * c + px * sk);
        let ux = c1 * x + s1 * y - a1;
        let uy = -s1 * x + c1 * y;
        let (qx, qy) = (ux, ca1 * uy + sa1 * z);
        let q2 = qx * qx + qy * qy;
        let cg = (q2 - a2 * a2 - l2) / (2.0 * a2 * l2.sqrt());
        if cg.is_nan() || cg.abs() > 1.0 || q2 < TINY2 {
            continue;
        }
        let sgm = (1.0 - cg * cg).max(0.0).sqrt();
        let l = l2.sqrt();
        let (cd, sd) = (vx / l, vy / l);
        for s in [sgm, -sgm] {
            if s == -sgm && sgm == 0.0 {
                break;
            }
            // γ = σθ3 + δ: θ2 = angle(q) − angle(a2 + l·cos γ, l·sin γ).
            let (ex, ey) = unit(a2 + l * cg, l * s);
            let (qc, qs) = unit(qx, qy);
            let (c2, s2) = (qc * ex + qs * ey, qs * ex - qc * ey);
            // σθ3 = γ − δ.
            let (c3, s3) = (cg * cd + s * sd, s * cd - cg * sd);
            out[n] = [(c1, s1), (c2, s2), (c3, sg * s3)];
            n += 1;
        }
    }
    n
}

/// The value inside the joint's limits nearest to `q` (a revolute angle may shift by 2π).
fn nearest_in_limits(j: &JointSpec, q: f64) -> f64 {
    let Some((lo, hi)) = j.limits else {
        return q;
    };
    let mid = 0.5 * (lo + hi);
    let tau = 2.0 * core::f64::consts::PI;
    let q = q + tau * ((mid - q) / tau).round();
    q.clamp(lo, hi)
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

/// The orientation sub-problem for one arm solution; pushes up to two full solutions.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn wrist(
    k: &PieperParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    rt: &[[f64; 3]; 3],
    q123: [f64; 3],
    ((c1, s1), (c2, s2), (c3, s3)): ((f64, f64), (f64, f64), (f64, f64)),
    free: u32,
    out: &mut Solutions<[f64; 6]>,
) {
    let r01 = rzrx(c1, s1, k.ca[0], k.sa[0]);
    let r12 = rzrx(c2, s2, k.ca[1], k.sa[1]);
    let r23 = rzrx(c3, s3, k.ca[2], k.sa[2]);
    let r03 = mul3(&mul3(&r01, &r12), &r23);
    // M = R03ᵀ · rt.
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r03[0][i] * rt[0][j] + r03[1][i] * rt[1][j] + r03[2][i] * rt[2][j];
        }
    }
    let (ca4, sa4, ca5, sa5) = (k.ca[3], k.sa[3], k.ca[4], k.sa[4]);
    let c5 = (ca4 * ca5 - m[2][2]) / (sa4 * sa5);
    if c5.is_nan() || c5.abs() > 1.0 + 1e-9 {
        return;
    }
    let c5 = c5.clamp(-1.0, 1.0);
    let rho2 = m[0][2] * m[0][2] + m[1][2] * m[1][2];
    let vy = -ca4 * sa5 * c5 - sa4 * ca5;
    let s5abs = (rho2 - vy * vy).max(0.0).sqrt() / sa5.abs();
    let singular = rho2 < TINY2;
    // Axes 4 and 6 aligned: θ4 is chosen (bit 3), only θ4 ± θ6 is determined.
    let free = free | if singular { 1 << 3 } else { 0 };
    let push = |th4: f64, th5: f64, th6: f64, out: &mut Solutions<[f64; 6]>| {
        let th = [0.0, 0.0, 0.0, th4, th5, th6];
        let mut q = [q123[0], q123[1], q123[2], 0.0, 0.0, 0.0];
        for i in 3..6 {
            let prefer = seed.map(|s| s[i]);
            match wrap_into_limits(&joints[i], th[i] - k.theta0[i], prefer) {
                Some(v) => q[i] = v,
                None => return,
            }
        }
        // Near-duplicates (the halves of a double root split by rounding) count once.
        out.push_unique_free(q, DUPLICATE, free);
    };
    // θ6 as the fit of Rz(θ6) = Qᵀ·M, Q = Rz(θ4)·Rx(α4)·Rz(θ5)·Rx(α5), first column of M.
    let fit6 = |c4: f64, s4: f64, c5: f64, s5: f64| -> (f64, f64) {
        let q0 = [c5, ca4 * s5, sa4 * s5];
        let q1 = [
            -s5 * ca5,
            ca4 * c5 * ca5 - sa4 * sa5,
            sa4 * c5 * ca5 + ca4 * sa5,
        ];
        let rot = |v: [f64; 3]| [c4 * v[0] - s4 * v[1], s4 * v[0] + c4 * v[1], v[2]];
        let (q0, q1) = (rot(q0), rot(q1));
        let n00 = q0[0] * m[0][0] + q0[1] * m[1][0] + q0[2] * m[2][0];
        let n10 = q1[0] * m[0][0] + q1[1] * m[1][0] + q1[2] * m[2][0];
        (n00, n10)
    };
    if singular {
        // Axes 4 and 6 aligned: θ4 from the seed (0 without one), θ6 fitted.
        let th4 = seed.map_or(k.theta0[3], |s| s[3] + k.theta0[3]);
        let (s4, c4) = th4.sin_cos();
        let s5 = 0.0;
        let (n00, n10) = fit6(c4, s4, c5, s5);
        push(th4, angle(c5, s5), angle(n00, n10), out);
        return;
    }
    let vx = s5abs * sa5;
    let (c4, s4) = unit(vx * m[0][2] + vy * m[1][2], vx * m[1][2] - vy * m[0][2]);
    let th5 = angle(c5, s5abs);
    let (n00, n10) = fit6(c4, s4, c5, s5abs);
    let (th4, th6) = (angle(c4, s4), angle(n00, n10));
    push(th4, th5, th6, out);
    if k.orthogonal_wrist {
        // Rz(θ4 + π)·Rx(α4)·Rz(−θ5)·Rx(α5)·Rz(θ6 + π) is the same rotation when cos α4 = cos α5 = 0.
        let flip = |a: f64| {
            if a > 0.0 {
                a - core::f64::consts::PI
            } else {
                a + core::f64::consts::PI
            }
        };
        push(flip(th4), -th5, flip(th6), out);
    } else {
        let vx = -vx;
        let (c4, s4) = unit(vx * m[0][2] + vy * m[1][2], vx * m[1][2] - vy * m[0][2]);
        let (n00, n10) = fit6(c4, s4, c5, -s5abs);
        push(angle(c4, s4), angle(c5, -s5abs), angle(n00, n10), out);
    }
}

/// A few damped Newton steps on the wrist-centre equation `w(θ1, θ2, θ3) = p′`; returns the
/// residual. Used only when the closed form left more than 1e-13 m (near-double roots).
fn refine_arm(k: &PieperParams, pp: &[f64; 3], th: &mut [f64; 3]) -> f64 {
    let eval = |th: &[f64; 3]| -> ([f64; 3], [[f64; 3]; 3]) {
        // Frames 0…3 in p′ coordinates (origin of frame 0 moved up by d1).
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut o = [0.0, 0.0, -k.d[0]];
        let mut axes = [[0.0; 3]; 3];
        let mut origins = [[0.0; 3]; 3];
        for i in 0..3 {
            axes[i] = [r[0][2], r[1][2], r[2][2]];
            origins[i] = o;
            let (s, c) = th[i].sin_cos();
            let a = rzrx(c, s, k.ca[i], k.sa[i]);
            let local = [k.a[i] * c, k.a[i] * s, k.d[i]];
            for (j, oj) in o.iter_mut().enumerate() {
                *oj += r[j][0] * local[0] + r[j][1] * local[1] + r[j][2] * local[2];
            }
            r = mul3(&r, &a);
        }
        let w = [0, 1, 2].map(|j| o[j] + r[j][2] * k.d[3]);
        let mut jac = [[0.0; 3]; 3];
        for i in 0..3 {
            let (zv, ov) = (axes[i], origins[i]);
            let d = [w[0] - ov[0], w[1] - ov[1], w[2] - ov[2]];
            let col = [
                zv[1] * d[2] - zv[2] * d[1],
                zv[2] * d[0] - zv[0] * d[2],
                zv[0] * d[1] - zv[1] * d[0],
            ];
            for j in 0..3 {
                jac[j][i] = col[j];
            }
        }
        (w, jac)
    };
    let mut res = f64::INFINITY;
    for _ in 0..8 {
        let (w, jac) = eval(th);
        let e = [pp[0] - w[0], pp[1] - w[1], pp[2] - w[2]];
        res = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        if res <= REFINE_ABOVE * 0.1 {
            return res;
        }
        // Δθ = Jᵀ (J Jᵀ + λ I)⁻¹ e, tiny λ (singular arms).
        let mut a = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = (0..3).map(|c| jac[i][c] * jac[j][c]).sum::<f64>();
            }
            a[i][i] += 1e-12;
        }
        let Some(y) = solve3(&a, &e) else {
            break;
        };
        for c in 0..3 {
            th[c] += (0..3).map(|i| jac[i][c] * y[i]).sum::<f64>();
        }
    }
    if res.is_finite() {
        let (w, _) = eval(th);
        let e = [pp[0] - w[0], pp[1] - w[1], pp[2] - w[2]];
        res = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    }
    res
}

/// `a·x = b` for a 3×3 system, by nalgebra's LU with partial pivoting.
fn solve3(a: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let m = nalgebra::Matrix3::from_fn(|i, j| a[i][j]);
    let x = m.lu().solve(&nalgebra::Vector3::new(b[0], b[1], b[2]))?;
    x.iter().all(|v| v.is_finite()).then(|| [x[0], x[1], x[2]])
}

#[cfg(test)]
#[allow(clippy::excessive_precision)]
mod tests {
    use crate::Ta40;

    /// Arm stretched (θ3 at the elbow singularity): the quartic's double root, split into a
    /// complex pair by rounding, is still found.
    #[test]
    fn stretched_elbow_double_root_is_found() {
        let q = [
            -0.4936372559670470,
            -0.1286201712790296,
            -1.4407649504532052,
            3.0038083913268796,
            -1.6327577487100422,
            -3.2681750742334077,
        ];
        let x = Ta40::fk(&q);
        let s = Ta40::ik_all(&x, Some(&q));
        assert!(!s.is_empty());
        let d = s[0]
            .iter()
            .zip(&q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-6, "{:?}", s.as_slice());
        for sol in s.iter() {
            let e = Ta40::fk(sol).translation.vector - x.translation.vector;
            assert!(e.norm() < 1e-10);
        }
    }
}
