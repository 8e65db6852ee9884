//! Postures outside the identification range: a calibration fitted on one region of the joint
//! space is an extrapolation elsewhere, and its error there is larger (a non-geometric floor
//! fitted into geometric parameters grows away from the data). The held-out set is split into
//! the postures inside the training set's per-joint range (widened by a margin) and those
//! outside, each stratum with its own RMS.

use crate::data::MeasurementSet;
use crate::residual::Residual;
use std::fmt;
use ta40_model::Robot;

/// Margin added on each side of a joint's identification range, as a fraction of its width.
pub const MARGIN: f64 = 0.05;

/// The per-joint range `[lo, hi]` of a set's joint values.
#[derive(Debug, Clone, PartialEq)]
pub struct JointRange {
    /// Smallest value of each joint.
    pub lo: Vec<f64>,
    /// Largest value of each joint.
    pub hi: Vec<f64>,
}

impl JointRange {
    /// The range of `set` (empty set: every posture is outside).
    pub fn of<R: Robot>(set: &MeasurementSet<R>) -> Self {
        let mut lo = vec![f64::INFINITY; R::DOF];
        let mut hi = vec![f64::NEG_INFINITY; R::DOF];
        for s in set.iter() {
            for (j, &q) in s.q.as_ref().iter().enumerate() {
                lo[j] = lo[j].min(q);
                hi[j] = hi[j].max(q);
            }
        }
        JointRange { lo, hi }
    }

    /// The joints (0-based) of `q` outside the range widened by `margin` of its width.
    pub fn outside(&self, q: &[f64], margin: f64) -> Vec<usize> {
        q.iter()
            .enumerate()
            .filter(|&(j, &v)| {
                let w = (self.hi[j] - self.lo[j]).max(0.0) * margin;
                !(v >= self.lo[j] - w && v <= self.hi[j] + w)
            })
            .map(|(j, _)| j)
            .collect()
    }
}

/// The held-out set split by the identification range.
#[derive(Debug, Clone, PartialEq)]
pub struct Strata {
    /// Postures inside and their position RMS after calibration (m).
    pub inside: (usize, f64),
    /// Postures outside and their position RMS (m).
    pub outside: (usize, f64),
    /// Per joint name: how many held-out postures are outside on it.
    pub joints: Vec<(&'static str, usize)>,
}

/// Splits `holdout` (with its residuals after calibration) by the range of `train`.
pub fn strata<R: Robot>(
    train: &MeasurementSet<R>,
    holdout: &MeasurementSet<R>,
    after: &[Residual],
) -> Strata {
    let range = JointRange::of(train);
    let (mut ins, mut outs) = ((0, 0.0), (0, 0.0));
    let mut per_joint = vec![0usize; R::DOF];
    for (s, r) in holdout.iter().zip(after) {
        let out = range.outside(s.q.as_ref(), MARGIN);
        let e2 = r.position.norm_squared();
        let slot = if out.is_empty() { &mut ins } else { &mut outs };
        slot.0 += 1;
        slot.1 += e2;
        for j in out {
            per_joint[j] += 1;
        }
    }
    let rms = |(n, ss): (usize, f64)| (n, if n > 0 { (ss / n as f64).sqrt() } else { 0.0 });
    Strata {
        inside: rms(ins),
        outside: rms(outs),
        joints: R::joints()
            .iter()
            .zip(per_joint)
            .filter(|(_, n)| *n > 0)
            .map(|(j, n)| (j.name, n))
            .collect(),
    }
}

impl fmt::Display for Strata {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "held-out postures inside the identification range (±{:.0} % per joint): {}, \
             position RMS {:.1} µm; outside: {}",
            MARGIN * 100.0,
            self.inside.0,
            self.inside.1 * 1e6,
            self.outside.0
        )?;
        if self.outside.0 > 0 {
            let joints: Vec<String> = self
                .joints
                .iter()
                .map(|(name, n)| format!("{name} {n}"))
                .collect();
            write!(
                f,
                ", position RMS {:.1} µm (an extrapolation; outside on {})",
                self.outside.1 * 1e6,
                joints.join(", ")
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outside_with_margin() {
        let r = JointRange {
            lo: vec![0.0, -1.0],
            hi: vec![1.0, 1.0],
        };
        assert!(r.outside(&[0.5, 0.0], MARGIN).is_empty());
        assert!(r.outside(&[1.04, -1.09], MARGIN).is_empty());
        assert_eq!(r.outside(&[1.06, 0.0], MARGIN), vec![0]);
        assert_eq!(r.outside(&[-0.1, 1.2], MARGIN), vec![0, 1]);
        assert_eq!(r.outside(&[f64::NAN, 0.0], MARGIN), vec![0]);
    }
}
