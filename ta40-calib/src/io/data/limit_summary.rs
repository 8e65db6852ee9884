//! One line per file for the joint values outside their limits, instead of one per value.

use super::LimitWarning;
use std::fmt::Write as _;

/// One joint's warnings: name, rows, largest excursion, limits, first place.
type JointTally = (&'static str, usize, f64, (f64, f64), String);

/// `N joint values outside their limits: torso_lift_joint on 12 rows (up to 0.004 beyond
/// [0, 0.35], first at line 7), …` — per joint in chain order of first appearance, from
/// `warnings` (the first ones collected) out of `total`; `None` when there are none.
pub fn summarise_limits(warnings: &[LimitWarning], total: usize) -> Option<String> {
    if warnings.is_empty() {
        return None;
    }
    // Per joint: rows, largest excursion beyond the limits, the first place.
    let mut joints: Vec<JointTally> = Vec::new();
    for w in warnings {
        let beyond = (w.limits.0 - w.value).max(w.value - w.limits.1).max(0.0);
        let place = match w.line {
            Some(l) => format!("line {l}"),
            None => format!("sample {}", w.sample),
        };
        match joints.iter_mut().find(|j| j.0 == w.joint) {
            Some(j) => {
                j.1 += 1;
                j.2 = j.2.max(beyond);
            }
            None => joints.push((w.joint, 1, beyond, w.limits, place)),
        }
    }
    let total = total.max(warnings.len());
    let mut s = format!(
        "{total} joint value{} outside {} limits",
        if total == 1 { "" } else { "s" },
        if total == 1 { "its" } else { "their" }
    );
    if total > warnings.len() {
        let _ = write!(s, " (the first {} by joint)", warnings.len());
    }
    s.push_str(": ");
    let parts: Vec<String> = joints
        .iter()
        .map(|(name, rows, beyond, (lo, hi), first)| {
            format!(
                "{name} on {rows} row{} (up to {beyond:.3e} beyond [{lo}, {hi}], first at {first})",
                if *rows == 1 { "" } else { "s" }
            )
        })
        .collect();
    s.push_str(&parts.join("; "));
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(line: u64, joint: &'static str, value: f64) -> LimitWarning {
        LimitWarning {
            line: Some(line),
            sample: line as usize - 2,
            joint,
            value,
            limits: (-1.0, 1.0),
        }
    }

    #[test]
    fn one_line_per_file_grouped_by_joint() {
        assert_eq!(summarise_limits(&[], 0), None);
        let ws = [w(3, "a", 1.5), w(4, "b", -1.25), w(9, "a", 2.0)];
        let s = summarise_limits(&ws, 40).unwrap();
        assert_eq!(
            s,
            "40 joint values outside their limits (the first 3 by joint): a on 2 rows (up to \
             1.000e0 beyond [-1, 1], first at line 3); b on 1 row (up to 2.500e-1 beyond [-1, 1], \
             first at line 4)"
        );
        assert!(!s.contains('\n'));
    }
}
