//! IK of a 6R arm whose axes 4 and 5 intersect but whose wrist is not spherical (an offset
//! wrist: axis 6 misses that point), by a 1D search over θ6 in the manner of IK-Geo (Elias &
//! Wen, "IK-Geo: unified robot inverse kinematics using subproblem decomposition", 2022).
//!
//! For a fixed θ6, `T05 = T06·A6(θ6)⁻¹` is known, hence the intersection `w` of axes 4 and 5
//! (DH frame 4's origin, constant in frame 5: [`Search1dParams::wrist_in_5`]). Its position
//! depends on θ1…θ3 only, exactly as a spherical wrist's centre does: Pieper's position
//! sub-problem ([`super::pieper`], Pieper 1968) gives up to four (θ1, θ2, θ3). Axis 5 is then
//! known twice — from frame 5 (`R05·(0, sin α5, cos α5)`) and as a direction that must make
//! the constant angle α4 with axis 4 (`z3 = R03·ẑ`) — so `e(θ6) = z3·z4 − cos α4` vanishes at
//! the solutions (Paden–Kahan subproblem 4's condition). θ6 is sampled over one turn, each
//! branch followed from sample to sample by continuity (nearest (θ1, θ2, θ3)), each sign
//! change refined by the Illinois variant of regula falsi, and θ4, θ5 read off as two
//! subproblem-1 rotations. Every candidate is checked on the full pose before it is returned.
//!
//! Where a branch is born or ends between two samples (the axis-4/5 point crossing the reach
//! boundary of joints 1–3) the edge is found by bisection on the candidate count and the
//! branch's two halves are searched from it; an interval whose ends are both near zero is
//! subdivided for a pair of close roots. Limits of the method: a root where `e` touches zero
//! without changing sign (a double root: a singular configuration) and two roots closer than
//! one sub-sample are not found.

// Matrix code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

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
            } else if ea.abs() < NEAR * step && eb.abs() < NEAR * step {
                // Both ends near zero: two close roots may hide in the interval.
                let (a, b) = ((prev.th6, prev.th[a], ea), (cur.th6, cur.th[b], eb));
                subdivide(p, joints, seed, &t, a, b, &mut out);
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

/// Where a branch begins or ends between `absent.0` (fewer than `n_absent + 1` candidates) and
/// `absent.1` (the branch present, near `th`): bisection on the candidate count, then the
/// branch's point nearest the edge.
fn edge(
    p: &Search1dParams,
    t: &Rigid,
    absent: (f64, f64),
    n_absent: usize,
    th: &Arm,
) -> Option<End> {
    let (mut out, mut inside) = absent;
    for _ in 0..48 {
        let mid = 0.5 * (out + inside);
        if evaluate(p, t, mid).1.n > n_absent {
            inside = mid;
        } else {
            out = mid;
        }
    }
    let s = evaluate(p, t, inside).1;
    let c = follow(&s, th)?;
    Some((inside, s.th[c], s.e[c]))
}

/// An interval whose ends are both within `NEAR × step` of zero (e is a cosine difference; its
/// slope is of order 1 per rad) without a sign change is subdivided.
const NEAR: f64 = 1.0;
/// Sub-intervals of an interval whose ends are both near zero without a sign change.
const SUBDIVISIONS: usize = 16;

/// Follows the branch from `a` to `b` over [`SUBDIVISIONS`] sub-samples and refines every sign
/// change found (a pair of roots closer than one sample).
fn subdivide(
    p: &Search1dParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    t: &Rigid,
    a: End,
    b: End,
    out: &mut Found,
) {
    let mut last = a;
    for k in 1..=SUBDIVISIONS {
        let next = if k == SUBDIVISIONS {
            b
        } else {
            let x = a.0 + (b.0 - a.0) * k as f64 / SUBDIVISIONS as f64;
            let s = evaluate(p, t, x).1;
            let Some(c) = follow(&s, &last.1) else {
                return;
            };
            (x, s.th[c], s.e[c])
        };
        if (last.2 > 0.0) != (next.2 > 0.0) {
            if let Some((th6, th)) = refine(p, t, last, next, None) {
                finish(p, joints, seed, t, th6, th, out);
            }
        }
        last = next;
    }
}

/// Whether the branch points `back`, `mid`, `next` (no sign change, `span` apart end to end)
/// have a local minimum of |e| at `mid` that could hide roots: the parabola through them (as if
/// evenly spaced) dips to or across zero, or `mid` is within `NEAR × span / 2` of zero (e is a
/// cosine difference; its slope is of order 1 per rad).
#[inline(always)]
fn is_dip(back: f64, mid: f64, next: f64, span: f64) -> bool {
    if !(back.is_finite() && mid != 0.0) {
        return false;
    }
    let s = mid.signum();
    let (gb, gm, gn) = (s * back, s * mid, s * next);
    if !(gb > 0.0 && gn > 0.0 && gm <= gb && gm <= gn) {
        return false;
    }
    let curv = gb - 2.0 * gm + gn;
    let low = if curv > 0.0 {
        gm - (gn - gb) * (gn - gb) / (8.0 * curv)
    } else {
        gm
    };
    gm < 0.5 * NEAR * span || low < 0.5 * gm
}

/// Golden-section steps of a dip search (the bracket of two samples shrinks by 0.618 each).
const DIP_STEPS: usize = 40;
/// A minimum of |e| this small without a sign change is taken as a double root (tangency);
/// [`finish`] still checks the full pose.
const TANGENT: f64 = 1e-12;

/// Searches the branch through `mid` over `[lo, hi]` (its neighbours) for the minimum of `s·e`
/// (`s` the sign of e there) by golden section: where it crosses zero, both roots are refined
/// from the crossing; where it only touches zero, the touching point is a double root.
#[allow(clippy::too_many_arguments)]
fn dip(
    p: &Search1dParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    t: &Rigid,
    lo: f64,
    mid: End,
    hi: f64,
    out: &mut Found,
) {
    let at = |x: f64, near: &Arm| -> Option<End> {
        let s = evaluate(p, t, x).1;
        let c = follow(&s, near)?;
        Some((x, s.th[c], s.e[c]))
    };
    let arm = mid.1;
    let sg = mid.2.signum();
    let (Some(lo), Some(hi)) = (at(lo, &arm), at(hi, &arm)) else {
        return;
    };
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (lo.0, hi.0);
    let mut x1 = b - INV_PHI * (b - a);
    let mut x2 = a + INV_PHI * (b - a);
    let (Some(mut f1), Some(mut f2)) = (at(x1, &arm), at(x2, &arm)) else {
        return;
    };
    let mut best = if sg * f1.2 < sg * f2.2 { f1 } else { f2 };
    for _ in 0..DIP_STEPS {
        if sg * best.2 <= 0.0 {
            break;
        }
        if sg * f1.2 < sg * f2.2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - INV_PHI * (b - a);
            let Some(f) = at(x1, &f2.1) else { return };
            f1 = f;
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + INV_PHI * (b - a);
            let Some(f) = at(x2, &f1.1) else { return };
            f2 = f;
        }
        for f in [f1, f2] {
            if sg * f.2 < sg * best.2 {
                best = f;
            }
        }
    }
    if sg * best.2 <= 0.0 {
        // Two roots, one on either side of the crossing.
        bracket(p, joints, seed, t, lo, best, best.1, out);
        bracket(p, joints, seed, t, best, hi, best.1, out);
    } else if sg * best.2 < TANGENT {
        finish(p, joints, seed, t, best.0, best.1, out);
    }
}

/// A branch is followed between samples without subdividing only when it moves less than
/// this (chord sum, rad) from one to the next.
const JUMP: f64 = 0.3;
/// Halvings of a sample interval where a branch moves more than [`JUMP`].
const CHASE_DEPTH: usize = 6;

/// Follows the branch from `a` to θ6 = `xb`, halving the interval (up to `depth` times) where it
/// moves more than [`JUMP`]; every sign change on the way is refined. The branch's point at
/// `xb`, `None` where it cannot be followed (it ends).
#[allow(clippy::too_many_arguments)]
fn chase(
    p: &Search1dParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    t: &Rigid,
    a: End,
    xb: f64,
    depth: usize,
    out: &mut Found,
) -> Option<End> {
    let s = evaluate(p, t, xb).1;
    if let Some(c) = follow(&s, &a.1).filter(|&c| dist(&s.th[c], &a.1) <= JUMP) {
        let b = (xb, s.th[c], s.e[c]);
        bracket(p, joints, seed, t, a, b, b.1, out);
        return Some(b);
    }
    if depth == 0 {
        return None;
    }
    let m = chase(p, joints, seed, t, a, 0.5 * (a.0 + xb), depth - 1, out)?;
    chase(p, joints, seed, t, m, xb, depth - 1, out)
}

/// Sub-samples between a sample and the edge where its branch is born or ends.
const EDGE_STEPS: usize = 16;

/// Follows a branch from `sample` to its `edge` (birth or end, found by [`edge`]) over
/// [`EDGE_STEPS`] sub-samples, denser towards the edge (`(k/K)²` of the way: the arm angles
/// move like a square root there), and refines every sign change. Near the reach boundary of
/// joints 1–3 (the elbow stretched) e can cross zero twice between the last sample and the
/// edge: a bracket of the two ends alone missed such pairs (most of the misses of the
/// 512-sample search at 10,000 configurations).
#[allow(clippy::too_many_arguments)]
fn walk_to_edge(
    p: &Search1dParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    t: &Rigid,
    back: Option<(f64, f64)>,
    sample: End,
    edge: End,
    out: &mut Found,
) -> (f64, f64) {
    // (e, θ6) of the point before `last` on the walk, for the dip test.
    let mut before = back.unwrap_or((f64::NAN, 0.0));
    let mut last = sample;
    let mut first = (f64::NAN, 0.0);
    for k in (0..EDGE_STEPS).rev() {
        let next = if k == 0 {
            edge
        } else {
            let f = (k as f64 / EDGE_STEPS as f64).powi(2);
            let x = edge.0 + (sample.0 - edge.0) * f;
            let s = evaluate(p, t, x).1;
            let Some(c) = follow(&s, &last.1) else {
                return first;
            };
            (x, s.th[c], s.e[c])
        };
        if k == EDGE_STEPS - 1 {
            first = (next.2, next.0);
        }
        if is_dip(before.0, last.2, next.2, (next.0 - before.1).abs()) {
            dip(p, joints, seed, t, before.1, last, next.0, out);
        }
        bracket(p, joints, seed, t, last, next, next.1, out);
        before = (last.2, last.0);
        last = next;
    }
    first
}

/// Refines and finishes a bracket whose ends differ in sign.
#[allow(clippy::too_many_arguments)]
fn bracket(
    p: &Search1dParams,
    joints: &[JointSpec],
    seed: Option<&[f64; 6]>,
    t: &Rigid,
    a: End,
    b: End,
    anchor: Arm,
    out: &mut Found,
) {
    if a.2 == 0.0 || (a.2 > 0.0) != (b.2 > 0.0) {
        if let Some((th6, th)) = refine(p, t, a, b, Some(anchor)) {
            finish(p, joints, seed, t, th6, th, out);
        }
    }
}

/// Illinois regula falsi on one branch between two samples of opposite sign.
///
/// `anchor`: the arm to follow the branch by (the sample end when the other end is a branch's
/// birth or end, where its two halves meet); otherwise the moving end nearest the new point.
fn refine(
    p: &Search1dParams,
    t: &Rigid,
    mut a: End,
    mut b: End,
    anchor: Option<Arm>,
) -> Option<(f64, Arm)> {
    if a.2 == 0.0 {
        return Some((a.0, a.1));
    }
    let mut side = 0i8;
    for _ in 0..ITERATIONS {
        let mut x = (a.0 * b.2 - b.0 * a.2) / (b.2 - a.2);
        if !(x > a.0.min(b.0) && x < a.0.max(b.0)) {
            x = 0.5 * (a.0 + b.0);
        }
        let s = evaluate(p, t, x).1;
        let c = match anchor {
            Some(r) => follow(&s, &r)?,
            None => follow(&s, &a.1).or_else(|| follow(&s, &b.1))?,
        };
        let m: End = (x, s.th[c], s.e[c]);
        if m.2 == 0.0 || (b.0 - a.0).abs() < 1e-15 {
            return Some((m.0, m.1));
        }
        if (m.2 > 0.0) == (a.2 > 0.0) {
            a = m;
            if side == -1 {
                b.2 *= 0.5;
            }
            side = -1;
        } else {
            b = m;
            if side == 1 {
                a.2 *= 0.5;
            }
            side = 1;
        }
    }
    let best = if a.2.abs() < b.2.abs() { a } else { b };
    Some((best.0, best.1))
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

#[cfg(test)]
mod diag {
    use super::*;
    use crate::Robot;

    #[derive(crate::Robot, Debug, Clone, Copy, Default)]
    #[robot(urdf = "../urdf/offset_wrist6.urdf")]
    struct Ow;

    #[test]
    #[ignore = "diagnostic"]
    fn diag_misses() {
        let mut rng = crate::SplitMix64::new(5);
        let p = Ow::IK_PARAMS;
        let k = &p.arm;
        let mut shown = 0;
        for _ in 0..20000 {
            let q: [f64; 6] = core::array::from_fn(|i| rng.uniform(Ow::joints()[i].sample_range()));
            let x = Ow::fk(&q);
            let sols = Ow::ik_all(&x, Some(&q));
            let found = sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| ((a - b + PI).rem_euclid(TAU) - PI).abs() < 1e-8));
            if found { continue; }
            shown += 1;
            if shown > 4 { break; }
            let mut t = Rigid::from_isometry(&x);
            if !k.tool_identity { t = t.then(&k.tool_inv); }
            if !k.base_identity { t = k.base_inv.then(&t); }
            let th: Vec<f64> = (0..6).map(|i| q[i] + k.theta0[i]).collect();
            let truth: Arm = [0, 1, 2].map(|i| (th[i].cos(), th[i].sin()));
            let t6 = (th[5] + PI).rem_euclid(TAU) - PI;
            println!("MISS q {q:?} th6 {t6} ({} sols)", sols.len());
            let step = TAU / p.samples as f64;
            let i0 = ((t6 + PI) / step).floor();
            for j in -2..=3 {
                let x6 = -PI + (i0 + j as f64) * step;
                let s = evaluate(&p, &t, x6).1;
                let es: Vec<String> = (0..s.n).map(|c| format!("{:.2e}@{:.3}", s.e[c], dist(&s.th[c], &truth))).collect();
                println!("  θ6 {x6:.5}: n {} {:?}", s.n, es);
            }
            for j in -6..=6 {
                let x6 = t6 + j as f64 * step / 6.0;
                let s = evaluate(&p, &t, x6).1;
                let es: Vec<String> = (0..s.n).map(|c| format!("{:.2e}@{:.3}", s.e[c], dist(&s.th[c], &truth))).collect();
                println!("  fine θ6 {x6:.5}: n {} {:?}", s.n, es);
            }
        }
    }
}
