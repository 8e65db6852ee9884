//! The adaptive refinement of the 1D search (see the parent module's docs): branch edges,
//! dips of |e|, fast-moving branches, and the bracketing root finder.

use super::*;

/// Where a branch begins or ends between `absent.0` (fewer than `n_absent + 1` candidates) and
/// `absent.1` (the branch present, near `th`): bisection on the candidate count, then the
/// branch's point nearest the edge.
pub(super) fn edge(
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

/// |e| within this many times the neighbour half-span of zero at a local minimum is searched
/// for roots (e is a cosine difference; its slope is of order 1 per rad).
const NEAR: f64 = 1.0;

/// Whether the branch points `back`, `mid`, `next` (no sign change, `span` apart end to end)
/// have a local minimum of |e| at `mid` that could hide roots: the parabola through them (as if
/// evenly spaced) dips to or across zero, or `mid` is within `NEAR × span / 2` of zero (e is a
/// cosine difference; its slope is of order 1 per rad).
#[inline(always)]
pub(super) fn is_dip(back: f64, mid: f64, next: f64, span: f64) -> bool {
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
pub(super) fn dip(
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
pub(super) const JUMP: f64 = 0.3;
/// Halvings of a sample interval where a branch moves more than [`JUMP`].
pub(super) const CHASE_DEPTH: usize = 6;

/// Follows the branch from `a` to θ6 = `xb`, halving the interval (up to `depth` times) where it
/// moves more than [`JUMP`]; every sign change on the way is refined. The branch's point at
/// `xb`, `None` where it cannot be followed (it ends).
#[allow(clippy::too_many_arguments)]
pub(super) fn chase(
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
pub(super) fn walk_to_edge(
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
pub(super) fn bracket(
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
pub(super) fn refine(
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
