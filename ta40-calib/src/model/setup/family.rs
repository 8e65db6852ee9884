//! Which compile-time target family ([`ta40_model::TargetFamilies`]) a campaign's targets
//! belong to, and whether the data reached the family's proven count.

use super::targets::TargetSet;
use nalgebra::Vector3;
use ta40_model::{ErrorModel, TargetFamily};

/// Relative distance (of the characteristic size of the offsets) under which a target counts
/// as on the last axis, or three targets as on one line.
const ON_LINE_RTOL: f64 = 1e-6;

/// A campaign's family and its proven count, when the generated model has one that applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FamilyCheck {
    /// The family of the targets.
    pub family: TargetFamily,
    /// Its count proven at compile time (arm errors + target offsets).
    pub proven: usize,
}

impl FamilyCheck {
    /// The family of `targets` on `R` (one target on or off the last axis, three targets not
    /// on a line); `None` for other sets or a model without proven families.
    pub fn of<R: ErrorModel>(targets: &TargetSet) -> Option<Self> {
        let families = R::TARGET_FAMILIES?;
        let (point, axis) = last_axis::<R>();
        let off = targets.offsets();
        let size = off
            .iter()
            .map(|o| o.norm())
            .fold(point.norm(), f64::max)
            .max(1e-3);
        let family = match off {
            [r] => {
                let d = r - point;
                if (d - axis * d.dot(&axis)).norm() <= ON_LINE_RTOL * size {
                    TargetFamily::OnLastAxis
                } else {
                    TargetFamily::OffAxis
                }
            }
            [a, b, c] => {
                if (b - a).cross(&(c - a)).norm() <= ON_LINE_RTOL * size * size {
                    return None;
                }
                TargetFamily::Three
            }
            _ => return None,
        };
        Some(FamilyCheck {
            family,
            proven: families.count(family),
        })
    }

    /// A line for the summary: the family, and what `identified` unknowns mean against it.
    pub fn describe(&self, identified: usize) -> String {
        let verdict = if identified == self.proven {
            "as proven at compile time".to_string()
        } else if identified < self.proven {
            format!(
                "the compiled model proved {} for it: the data determines {} fewer (too few or \
                 too similar poses)",
                self.proven,
                self.proven - identified
            )
        } else {
            format!("more than the {} proven at compile time", self.proven)
        };
        format!(
            "family: {}, {identified} unknowns, {verdict}",
            self.family.name()
        )
    }
}

/// The last joint's axis in the tool frame (fixed there): its point nearest the tool point and
/// its direction, from the nominal frames at the zero configuration.
fn last_axis<R: ErrorModel>() -> (Vector3<f64>, Vector3<f64>) {
    let q = <R::Joints as ta40_model::FixedVector>::zeros();
    let frames = R::frames(&q);
    let frames = frames.as_ref();
    let before = frames[frames.len().saturating_sub(2)];
    let inv = R::fk(&q).inverse();
    let origin = inv
        .transform_point(&before.translation.vector.into())
        .coords;
    let dir = inv.rotation * (before.rotation * Vector3::z());
    (origin - dir * origin.dot(&dir), dir)
}
