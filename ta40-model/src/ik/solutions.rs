//! A fixed-capacity list of IK solutions and the joint-limit wrapping they go through.

use crate::{FixedVector, JointSpec};
use core::f64::consts::{PI, TAU};

/// Most solutions an analytic solver returns: a general 6R arm has up to 16 (Raghavan & Roth
/// 1993; [`super::general6r`]), one with a spherical wrist or of UR type up to 8.
pub const MAX_SOLUTIONS: usize = 16;

/// Up to [`MAX_SOLUTIONS`] joint vectors, without heap allocation. Derefs to a slice.
///
/// A solution at a singularity where the target leaves joints free (a continuum of solutions:
/// the wrist's axes 4 and 6 aligned, the wrist centre on axis 1, …) is returned once, as one
/// representative — the free joints take the seed's value, else their θ⁰ — and says so:
/// [`Self::free_joints`] names the joints chosen freely, [`Self::is_continuum`] whether there
/// are any. [`super::continuum_tangent`] gives the continuum's direction at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solutions<J: FixedVector> {
    items: [J; MAX_SOLUTIONS],
    free: [u32; MAX_SOLUTIONS],
    len: usize,
}

impl<J: FixedVector> Default for Solutions<J> {
    fn default() -> Self {
        Self::new()
    }
}

impl<J: FixedVector> Solutions<J> {
    /// No solutions.
    pub fn new() -> Self {
        Solutions {
            items: [J::zeros(); MAX_SOLUTIONS],
            free: [0; MAX_SOLUTIONS],
            len: 0,
        }
    }

    /// Appends `q`; returns false (and drops it) when the list is full.
    pub fn push(&mut self, q: J) -> bool {
        self.push_free(q, 0)
    }

    /// Appends `q`, a representative of a continuum whose free joints are the bits of `free`
    /// (bit `i` = joint `i`, 0-based); returns false when the list is full.
    pub fn push_free(&mut self, q: J, free: u32) -> bool {
        if self.len == MAX_SOLUTIONS {
            return false;
        }
        self.items[self.len] = q;
        self.free[self.len] = free;
        self.len += 1;
        true
    }

    /// Appends `q` unless an entry already equals it within `tol` (max-abs, joint units).
    pub fn push_unique(&mut self, q: J, tol: f64) -> bool {
        self.push_unique_free(q, tol, 0)
    }

    /// [`Self::push_unique`] for a representative of a continuum ([`Self::push_free`]).
    pub fn push_unique_free(&mut self, q: J, tol: f64, free: u32) -> bool {
        let dup = self.as_slice().iter().any(|p| {
            p.as_ref()
                .iter()
                .zip(q.as_ref())
                .all(|(a, b)| (a - b).abs() <= tol)
        });
        !dup && self.push_free(q, free)
    }

    /// The joints solution `i` took freely (bit `j` = joint `j`, 0-based): non-zero when the
    /// solution is one representative of a continuum at a singularity; 0 otherwise and for an
    /// index out of range.
    pub fn free_joints(&self, i: usize) -> u32 {
        if i < self.len {
            self.free[i]
        } else {
            0
        }
    }

    /// Whether solution `i` is one representative of a continuum ([`Self::free_joints`]).
    pub fn is_continuum(&self, i: usize) -> bool {
        self.free_joints(i) != 0
    }

    /// The same solutions with joint `j`'s flag moved to joint `map(j)` (a solver on a
    /// re-indexed chain, such as the chain read backwards).
    pub fn remap_free(&mut self, map: impl Fn(usize) -> usize) {
        for f in &mut self.free[..self.len] {
            let old = *f;
            *f = (0..32)
                .filter(|j| old & (1 << j) != 0)
                .fold(0, |m, j| m | 1 << map(j));
        }
    }

    /// The solutions found.
    pub fn as_slice(&self) -> &[J] {
        &self.items[..self.len]
    }

    /// Sorts by Euclidean joint-space distance to `seed`, nearest first (stable).
    pub fn sort_by_distance(&mut self, seed: &J) {
        let mut d = [0.0f64; MAX_SOLUTIONS];
        for (di, q) in d.iter_mut().zip(&self.items[..self.len]) {
            *di = q
                .as_ref()
                .iter()
                .zip(seed.as_ref())
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
        }
        // Insertion sort on the distances computed once: at most 16 entries.
        for i in 1..self.len {
            let mut j = i;
            while j > 0 && d[j] < d[j - 1] {
                self.items.swap(j, j - 1);
                self.free.swap(j, j - 1);
                d.swap(j, j - 1);
                j -= 1;
            }
        }
    }
}

impl<J: FixedVector> core::ops::Deref for Solutions<J> {
    type Target = [J];
    fn deref(&self) -> &[J] {
        self.as_slice()
    }
}

impl<'a, J: FixedVector> IntoIterator for &'a Solutions<J> {
    type Item = &'a J;
    type IntoIter = core::slice::Iter<'a, J>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

/// Slack allowed at a joint limit (joint units) before a value counts as outside.
pub const LIMIT_SLACK: f64 = 1e-10;

/// Brings `q` inside the joint's limits, `None` when it cannot be.
///
/// A revolute angle may be shifted by a multiple of 2π: the representative inside the limits
/// nearest to `prefer` (the seed's value; without one, the angle in (−π, π] or the one nearest to
/// it). A value within `LIMIT_SLACK` outside a limit is clamped onto it. A prismatic value
/// is only checked.
#[inline(always)]
pub fn wrap_into_limits(j: &JointSpec, q: f64, prefer: Option<f64>) -> Option<f64> {
    // The common case of the analytic solvers: an atan2 value already within half a turn of the
    // preferred value (0 without one: then in (−π, π]) and inside the limits.
    let p = prefer.unwrap_or(0.0);
    if j.kind.is_periodic() && (q - p).abs() <= PI && (prefer.is_some() || q > -PI) {
        match j.limits {
            None => return Some(q),
            Some((lo, hi)) if q >= lo && q <= hi => return Some(q),
            _ => {}
        }
    }
    wrap_slow(j, q, prefer)
}

/// [`wrap_into_limits`] past its fast path.
#[inline(never)]
fn wrap_slow(j: &JointSpec, q: f64, prefer: Option<f64>) -> Option<f64> {
    if !j.kind.is_periodic() {
        return match j.limits {
            Some((lo, hi)) if q < lo - LIMIT_SLACK || q > hi + LIMIT_SLACK => None,
            Some((lo, hi)) => Some(q.clamp(lo, hi)),
            None => Some(q),
        };
    }
    // The representative nearest to the preferred value (or to 0).
    let p = prefer.unwrap_or(0.0);
    let mut best = nearest_turn(q, p);
    if prefer.is_none() && best <= -PI {
        best += TAU;
    }
    let Some((lo, hi)) = j.limits else {
        return Some(best);
    };
    let fits = |v: f64| v >= lo - LIMIT_SLACK && v <= hi + LIMIT_SLACK;
    if !fits(best) {
        // The nearest other representatives on either side.
        let (up, down) = (best + TAU, best - TAU);
        best = match (fits(up), fits(down)) {
            (true, true) if (up - p).abs() <= (down - p).abs() => up,
            (true, true) | (false, true) => down,
            (true, false) => up,
            (false, false) => {
                // Limits wider than 4π are not wrapped further than one turn from the seed.
                let k = ((lo - best) / TAU).ceil();
                let v = best + TAU * k;
                if fits(v) {
                    v
                } else {
                    return None;
                }
            }
        };
    }
    Some(best.clamp(lo, hi))
}

/// `q + 2πk` nearest to `p` (a few conditional steps for the usual few turns: no libm call).
#[inline]
fn nearest_turn(q: f64, p: f64) -> f64 {
    let d = p - q;
    if d.abs() > 8.0 * PI || !d.is_finite() {
        return q + TAU * (d / TAU).round();
    }
    let mut v = q;
    while v - p > PI {
        v -= TAU;
    }
    while v - p < -PI {
        v += TAU;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JointKind;

    fn rev(limits: Option<(f64, f64)>) -> JointSpec {
        JointSpec {
            name: "j",
            kind: JointKind::Revolute,
            limits,
        }
    }

    #[test]
    fn wraps_into_limits() {
        let j = rev(Some((-PI, PI)));
        assert!((wrap_into_limits(&j, 3.5, None).unwrap() - (3.5 - TAU)).abs() < 1e-15);
        let j = rev(Some((-0.5, 2.0)));
        assert_eq!(wrap_into_limits(&j, 2.5, None), None);
        assert!((wrap_into_limits(&j, 1.0 + TAU, None).unwrap() - 1.0).abs() < 1e-15);
        // Wide limits: the seed picks the representative.
        let j = rev(Some((-4.6, 4.6)));
        assert!((wrap_into_limits(&j, -2.8, Some(3.0)).unwrap() - (-2.8 + TAU)).abs() < 1e-15);
        assert!((wrap_into_limits(&j, -2.8, None).unwrap() + 2.8).abs() < 1e-15);
        // Continuous: nearest to the seed.
        let j = rev(None);
        assert!((wrap_into_limits(&j, 0.1, Some(12.0)).unwrap() - (0.1 + 2.0 * TAU)).abs() < 1e-12);
        // Slack at a limit is clamped.
        let j = rev(Some((0.0, 1.0)));
        assert_eq!(wrap_into_limits(&j, 1.0 + 1e-12, None), Some(1.0));
    }

    #[test]
    fn list_sorts_and_dedupes() {
        let mut s = Solutions::<[f64; 2]>::new();
        assert!(s.push([3.0, 0.0]));
        assert!(s.push([1.0, 0.0]));
        assert!(!s.push_unique([1.0, 1e-12], 1e-9));
        s.sort_by_distance(&[0.0, 0.0]);
        assert_eq!(s.as_slice(), &[[1.0, 0.0], [3.0, 0.0]]);
        for _ in 0..MAX_SOLUTIONS + 2 {
            s.push([0.0; 2]);
        }
        assert_eq!(s.len(), MAX_SOLUTIONS);
    }
}
