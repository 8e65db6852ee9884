//! IK of a 6R arm whose axes 4 and 5 intersect but whose wrist is not spherical (an offset
//! wrist: axis 6 misses that point), by a 1D search over θ6 in the manner of IK-Geo (Elias &
//! Wen, "IK-Geo: unified robot inverse kinematics using subproblem decomposition", 2022).
//!
//! For a fixed θ6, `T05 = T06·A6(θ6)⁻¹` is known, hence the intersection `w` of axes 4 and 5
//! (DH frame 4's origin, constant in frame 5: [`Search1dParams::wrist_in_5`]). Its position
//! depends on θ1…θ3 only, exactly as a spherical wrist's centre does: Pieper's position
//! sub-problem ([`super::pieper`], Pieper 1968) gives up to four (θ1, θ2, θ3) — in closed form
//! (subproblem 4 and a planar 2R) when axes 2 and 3 are parallel, else by its quartic. Axis 5 is then
//! known twice — from frame 5 (`R05·(0, sin α5, cos α5)`) and as a direction that must make
//! the constant angle α4 with axis 4 (`z3 = R03·ẑ`) — so `e(θ6) = z3·z4 − cos α4` vanishes at
//! the solutions (Paden–Kahan subproblem 4's condition). θ6 is sampled over one turn, each
//! branch followed from sample to sample by continuity (nearest (θ1, θ2, θ3)), each sign
//! change refined by the Illinois variant of regula falsi, and θ4, θ5 read off as two
//! subproblem-1 rotations. Every candidate is checked on the full pose before it is returned.
//!
//! The grid (256 samples) only separates the branches; roots that hide between samples are
//! found by adaptive refinement where they can hide:
//! * a branch born or ending between two samples (the axis-4/5 point crossing the reach boundary
//!   of joints 1–3): the edge is found by bisection on the candidate count and the branch walked
//!   from the sample to the edge over sub-samples denser towards it (near the stretched elbow e
//!   can cross zero twice there — most misses of the plain 512-sample grid);
//! * a local minimum of |e| on a branch (two close roots, or a tangency: a double root at a
//!   singular configuration): golden-section search for the minimum of `sign·e` between the
//!   neighbouring points; a crossing gives two brackets, a touch within `TANGENT` one root;
//! * a branch that moves more than `JUMP` between samples (near a singularity of joints 1–3,
//!   where nearest-neighbour matching could swap branches): followed over halved intervals.
//!
//! Limits: two roots closer than the refinement resolves near a singularity are still missed
//! (0.05 % of random offset-wrist configurations, σ_min ≤ 6.4e-3; tests/tests/ik/search.rs).

// Matrix code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

mod refine;
use refine::{chase, dip, edge, is_dip, refine, walk_to_edge, CHASE_DEPTH, JUMP};

use super::kernels::{angle, mul3, rzrx, M3};
use super::pieper::arm_candidates;
use super::solutions::{wrap_into_limits, Solutions, MAX_SOLUTIONS};
use crate::JointSpec;
use core::f64::consts::{PI, TAU};
use nalgebra::Isometry3;
pub use ta40_core::ik_family::Search1dParams;
use ta40_core::pieper::{PieperParams, Rigid};

/// Solutions closer than this (max-abs, rad) are one solution.
const DUPLICATE: f64 = 1e-6;
/// A branch is followed to the next sample only within this joint-space step (sum of |Δθ|).
const MAX_STEP: f64 = 1.0;
/// Regula-falsi iterations per bracket (each halves the bracket at worst).
const ITERATIONS: usize = 80;
/// Accepted orientation residual of a solution (rotation-matrix entries).
const ROT_TOL: f64 = 1e-11;

/// (θ1, θ2, θ3) as `(cos, sin)` pairs: the search never needs the angles themselves.
type Arm = [(f64, f64); 3];

/// Arm candidates at one θ6: (θ1, θ2, θ3) and the residual e.
#[derive(Clone, Copy)]
struct Sample {
    th6: f64,
    n: usize,
    th: [Arm; 8],
    e: [f64; 8],
}

/// `Σ |Δθ|` measured by chords, `2 sin(|Δθ|/2)` per joint (modulo 2π by construction, no
/// trigonometric call): only compared with other distances and with [`MAX_STEP`].
#[inline(always)]
fn dist(a: &Arm, b: &Arm) -> f64 {
    let w = |x: (f64, f64), y: (f64, f64)| (x.0 - y.0).hypot(x.1 - y.1);
    w(a[0], b[0]) + w(a[1], b[1]) + w(a[2], b[2])
}

#[inline(always)]
fn r03(k: &PieperParams, th: &Arm) -> M3 {
    let m = |i: usize| rzrx(th[i].0, th[i].1, k.ca[i], k.sa[i]);
    mul3(&mul3(&m(0), &m(1)), &m(2))
}

/// Axis 4 (`z3 = R03·ẑ`) alone: three rotations of a vector instead of two matrix products.
#[inline(always)]
fn z3(k: &PieperParams, th: &Arm) -> [f64; 3] {
    let mut v = [0.0, 0.0, 1.0];
    for i in (0..3).rev() {
        let (c, s) = th[i];
        let (ca, sa) = (k.ca[i], k.sa[i]);
        // Rz(θ)·Rx(α)·v.
        let y = ca * v[1] - sa * v[2];
        let z = sa * v[1] + ca * v[2];
        v = [c * v[0] - s * y, s * v[0] + c * y, z];
    }
    v
}

/// `R05`, and the candidates with their residuals, at θ6.
#[inline(always)]
fn evaluate(p: &Search1dParams, t: &Rigid, th6: f64) -> (M3, Sample) {
    let k = &p.arm;
    let (s6, c6) = th6.sin_cos();
    let r56 = rzrx(c6, s6, k.ca[5], k.sa[5]);
    let p56 = [k.a[5] * c6, k.a[5] * s6, k.d[5]];
    // R05 = R06·R56ᵀ, p05 = p06 − R05·p56, w = p05 + R05·w5.
    let mut r05 = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r05[i][j] = t.r[i][0] * r56[j][0] + t.r[i][1] * r56[j][1] + t.r[i][2] * r56[j][2];
        }
    }
    let w5 = p.wrist_in_5;
    let mut pp = [0.0; 3];
    for i in 0..3 {
        pp[i] = t.p[i]
            + r05[i][0] * (w5[0] - p56[0])
            + r05[i][1] * (w5[1] - p56[1])
            + r05[i][2] * (w5[2] - p56[2]);
    }
    pp[2] -= k.d[0];
    let mut s = Sample {
        th6,
        n: 0,
        th: [[(1.0, 0.0); 3]; 8],
        e: [0.0; 8],
    };
    s.n = arm_candidates(k, &pp, &mut s.th);
    // z4 = R05·(0, sin α5, cos α5).
    let (sa5, ca5) = (k.sa[4], k.ca[4]);
    let z4 = [0, 1, 2].map(|i| r05[i][1] * sa5 + r05[i][2] * ca5);
    for c in 0..s.n {
        let z = z3(k, &s.th[c]);
        s.e[c] = z[0] * z4[0] + z[1] * z4[1] + z[2] * z4[2] - k.ca[3];
    }
    (r05, s)
}

/// The candidate of `s` nearest to `th` within [`MAX_STEP`].
#[inline(always)]
fn follow(s: &Sample, th: &Arm) -> Option<usize> {
    let mut best = None;
    let mut bd = MAX_STEP;
    for c in 0..s.n {
        let d = dist(&s.th[c], th);
        if d < bd {
            bd = d;
            best = Some(c);
        }
    }
    best
}

/// All solutions for the world tool pose `target`; see the module docs.
pub fn solve(
    p: &Search1dParams,
    joints: &[JointSpec],
    target: &Isometry3<f64>,
    seed: Option<&[f64; 6]>,
) -> Solutions<[f64; 6]> {
    let k = &p.arm;
    let mut out = Found {
        q: [[0.0; 6]; FOUND],
        n: 0,
    };
    let mut t = Rigid::from_isometry(target);
    if !k.tool_identity {
        t = t.then(&k.tool_inv);
    }
    if !k.base_identity {
        t = k.base_inv.then(&t);
    }
    if !t
        .p
        .iter()
        .chain(t.r.iter().flatten())
        .all(|v| v.is_finite())
    {
        return Solutions::new();
    }
    let n = p.samples.max(8);
    let step = TAU / n as f64;
    let first = evaluate(p, &t, -PI).1;
    let mut prev = first;
    // e one sample before `prev` on the branch of each of its candidates (NaN: unknown).
    let mut prev_back = [(f64::NAN, 0.0); 8];
    // One sample past the turn: a dip at the first sample is seen only there.
    for i in 1..=n + 1 {
        let cur = if i == n {
            let mut f = first;
            f.th6 = PI;
            f
        } else {
            evaluate(p, &t, -PI + step * i as f64).1
        };
        let mut cur_back = [(f64::NAN, 0.0); 8];
        for a in 0..prev.n {
            let b = follow(&cur, &prev.th[a]);
            if b.is_none_or(|b| dist(&cur.th[b], &prev.th[a]) > JUMP) {
                // The branch moves fast here (near a singularity of joints 1–3) or ends: follow
                // it over halved intervals so that its sign changes are not lost by matching
                // it to another branch (a branch's end is handled below as well).
                if i <= n {
                    let start = (prev.th6, prev.th[a], prev.e[a]);
                    chase(p, joints, seed, &t, start, cur.th6, CHASE_DEPTH, &mut out);
                }
                continue;
            }
            let Some(b) = b else { continue };
            let (ea, eb) = (prev.e[a], cur.e[b]);
            cur_back[b] = (ea, prev.th6);
            let (eback, xback) = prev_back[a];
            if is_dip(eback, ea, eb, cur.th6 - xback) {
                // |e| has a local minimum at `prev` on this branch: a pair of close roots or a
                // tangency (double root) may lie between its neighbours.
                let mid = (prev.th6, prev.th[a], ea);
                dip(p, joints, seed, &t, xback, mid, cur.th6, &mut out);
            }
            if i > n {
                continue;
            }
            if ea == 0.0 || (ea > 0.0) != (eb > 0.0) {
                let root = refine(
                    p,
                    &t,
                    (prev.th6, prev.th[a], ea),
                    (cur.th6, cur.th[b], eb),
                    None,
                );
                if let Some((th6, th)) = root {
                    finish(p, joints, seed, &t, th6, th, &mut out);
                }
            }
        }
        if i > n {
            break;
        }
        if cur.n > prev.n {
            for b in unmatched(&cur, &prev) {
                // A branch pair born between the samples: its root may lie next to the birth.
                if let Some(start) = edge(p, &t, (prev.th6, cur.th6), prev.n, &cur.th[b]) {
                    let sample = (cur.th6, cur.th[b], cur.e[b]);
                    // The walk's point next to the sample is the branch's sample before it.
                    cur_back[b] = walk_to_edge(p, joints, seed, &t, None, sample, start, &mut out);
                }
            }
        } else if cur.n < prev.n {
            for a in unmatched(&prev, &cur) {
                if let Some(end) = edge(p, &t, (cur.th6, prev.th6), cur.n, &prev.th[a]) {
                    let sample = (prev.th6, prev.th[a], prev.e[a]);
                    let back = Some(prev_back[a]).filter(|b| b.0.is_finite());
                    walk_to_edge(p, joints, seed, &t, back, sample, end, &mut out);
                }
            }
        }
        prev = cur;
        prev_back = cur_back;
    }
    out.nearest(seed)
}

/// Up to this many distinct solutions are kept before the nearest [`MAX_SOLUTIONS`] are
/// returned (a 6R arm has at most 16).
const FOUND: usize = 16;

/// The solutions found by the search, before the nearest ones are chosen.
struct Found {
    q: [[f64; 6]; FOUND],
    n: usize,
}

impl Found {
    fn push_unique(&mut self, q: [f64; 6], tol: f64) {
        let dup = self.q[..self.n]
            .iter()
            .any(|p| p.iter().zip(&q).all(|(a, b)| (a - b).abs() <= tol));
        if !dup && self.n < FOUND {
            self.q[self.n] = q;
            self.n += 1;
        }
    }

    /// The [`MAX_SOLUTIONS`] nearest to the seed (the first found without one), nearest first.
    fn nearest(mut self, seed: Option<&[f64; 6]>) -> Solutions<[f64; 6]> {
        if let Some(s) = seed {
            let d = |q: &[f64; 6]| -> f64 { q.iter().zip(s).map(|(a, b)| (a - b) * (a - b)).sum() };
            self.q[..self.n].sort_by(|a, b| d(a).total_cmp(&d(b)));
        }
        let mut out = Solutions::new();
        for q in &self.q[..self.n.min(MAX_SOLUTIONS)] {
            out.push(*q);
        }
        out
    }
}

type End = (f64, Arm, f64);

/// The candidates of `s` that have no counterpart in `o` (`s.n − o.n` of them, the farthest
/// from every candidate of `o`): the branches born or ending between the two samples.
fn unmatched(s: &Sample, o: &Sample) -> impl Iterator<Item = usize> {
    let mut far = [(0.0f64, 0usize); 8];
    for c in 0..s.n {
        let d = (0..o.n)
            .map(|k| dist(&s.th[c], &o.th[k]))
            .fold(f64::INFINITY, f64::min);
        far[c] = (d, c);
    }
    far[..s.n].sort_by(|a, b| b.0.total_cmp(&a.0));
    let extra = s.n - o.n.min(s.n);
    (0..extra).map(move |i| far[i].1)
}

/// θ4, θ5 for a root, the full-pose check and the joint limits; pushes the solution.
fn finish(
    p: &Search1dParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    t: &Rigid,
    th6: f64,
    arm: Arm,
    out: &mut Found,
) {
    let k = &p.arm;
    let (r05, s) = evaluate(p, t, th6);
    // Re-read the arm at the final θ6 (the branch nearest the refined one).
    let Some(c) = follow(&s, &arm) else {
        return;
    };
    let th123 = s.th[c];
    let r03 = r03(k, &th123);
    // R35 = R03ᵀ·R05; z4 in frame 3 = R35·(0, sα5, cα5) = (sα4 sin θ4, −sα4 cos θ4, cα4).
    let mut r35 = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r35[i][j] = r03[0][i] * r05[0][j] + r03[1][i] * r05[1][j] + r03[2][i] * r05[2][j];
        }
    }
    let (sa4, sa5, ca5) = (k.sa[3], k.sa[4], k.ca[4]);
    let v = [0, 1, 2].map(|i| r35[i][1] * sa5 + r35[i][2] * ca5);
    let th4 = angle(-v[1] * sa4.signum(), v[0] * sa4.signum());
    // x5 in frame 4 = R34ᵀ·R35·x̂ = (cos θ5, sin θ5, 0).
    let (s4, c4) = th4.sin_cos();
    let r34 = rzrx(c4, s4, k.ca[3], k.sa[3]);
    let x = [r35[0][0], r35[1][0], r35[2][0]];
    let xc = r34[0][0] * x[0] + r34[1][0] * x[1] + r34[2][0] * x[2];
    let xs = r34[0][1] * x[0] + r34[1][1] * x[1] + r34[2][1] * x[2];
    let th = [
        angle(th123[0].0, th123[0].1),
        angle(th123[1].0, th123[1].1),
        angle(th123[2].0, th123[2].1),
        th4,
        angle(xc, xs),
        th6,
    ];
    // The full pose of DH frame 6.
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut o = [0.0; 3];
    for i in 0..6 {
        let (s, c) = th[i].sin_cos();
        let local = [k.a[i] * c, k.a[i] * s, k.d[i]];
        for j in 0..3 {
            o[j] += r[j][0] * local[0] + r[j][1] * local[1] + r[j][2] * local[2];
        }
        r = mul3(&r, &rzrx(c, s, k.ca[i], k.sa[i]));
    }
    let dp = (0..3).map(|i| (o[i] - t.p[i]).abs()).fold(0.0, f64::max);
    let dr = (0..9)
        .map(|e| (r[e / 3][e % 3] - t.r[e / 3][e % 3]).abs())
        .fold(0.0, f64::max);
    if !(dp <= k.tolerance && dr <= ROT_TOL) {
        return;
    }
    let mut q = [0.0; 6];
    for i in 0..6 {
        match wrap_into_limits(&joints[i], th[i] - k.theta0[i], seed.map(|s| s[i])) {
            Some(v) => q[i] = v,
            None => return,
        }
    }
    out.push_unique(q, DUPLICATE);
}
