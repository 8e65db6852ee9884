//! Hand-built DH models of the elimination's counts table (independent of the description files).

use crate::dh::{DhJoint, DhModel, JointKind};
use nalgebra::{Isometry3, Vector3};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// One DH row: angles in degrees, lengths in metres, limits in degrees (revolute) or metres.
pub fn joint(
    kind: JointKind,
    theta_deg: f64,
    d: f64,
    a: f64,
    alpha_deg: f64,
    limits: Option<(f64, f64)>,
) -> DhJoint {
    let limits = limits.map(|(lo, hi)| match kind {
        JointKind::Revolute => (lo * DEG, hi * DEG),
        JointKind::Prismatic => (lo, hi),
    });
    DhJoint {
        name: String::new(),
        kind,
        theta: theta_deg * DEG,
        d,
        a,
        alpha: alpha_deg * DEG,
        limits,
        post: None,
        mimic: None,
    }
}

pub fn model(name: &str, joints: Vec<DhJoint>, tool: Vector3<f64>) -> DhModel {
    let mut joints = joints;
    for (i, j) in joints.iter_mut().enumerate() {
        j.name = format!("j{}", i + 1);
    }
    DhModel {
        name: name.into(),
        joints,
        base: Isometry3::identity(),
        tool: Isometry3::translation(tool.x, tool.y, tool.z),
    }
}

use JointKind::{Prismatic as Pr, Revolute as Rv};

/// The TA-40's assumed nominal geometry (docs/design.md).
pub fn ta40() -> DhModel {
    model(
        "ta40",
        vec![
            joint(Rv, 0.0, 0.290, 0.140, -90.0, Some((-120.0, 120.0))),
            joint(Rv, -90.0, 0.0, 0.700, 0.0, Some((-30.0, 120.0))),
            joint(Rv, 0.0, 0.0, 0.085, -90.0, Some((-135.0, 60.0))),
            joint(Rv, 0.0, 0.650, 0.0, 90.0, Some((-180.0, 180.0))),
            joint(Rv, 0.0, 0.0, 0.0, -90.0, Some((-110.0, 110.0))),
            joint(Rv, 0.0, 0.200, 0.0, 0.0, None),
        ],
        Vector3::zeros(),
    )
}

/// PUMA 560, standard DH (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318,
/// α = 90, 0, −90, 90, −90, 0°), with the given tool offset.
pub fn puma(tool: Vector3<f64>) -> DhModel {
    model(
        "puma560",
        vec![
            joint(Rv, 0.0, 0.0, 0.0, 90.0, Some((-160.0, 160.0))),
            joint(Rv, 0.0, 0.0, 0.4318, 0.0, Some((-45.0, 225.0))),
            joint(Rv, 0.0, 0.15005, 0.0203, -90.0, Some((-225.0, 45.0))),
            joint(Rv, 0.0, 0.4318, 0.0, 90.0, Some((-110.0, 170.0))),
            joint(Rv, 0.0, 0.0, 0.0, -90.0, Some((-100.0, 100.0))),
            joint(Rv, 0.0, 0.0, 0.0, 0.0, Some((-266.0, 266.0))),
        ],
        tool,
    )
}

/// Stanford arm RRPRRR, θ⁰_3 = −90° (≠ 0), point d6 = 0.263 m along the joint-6 axis.
pub fn stanford() -> DhModel {
    model(
        "stanford",
        vec![
            joint(Rv, 0.0, 0.412, 0.0, -90.0, Some((-170.0, 170.0))),
            joint(Rv, 0.0, 0.154, 0.0, 90.0, Some((-170.0, 170.0))),
            joint(Pr, -90.0, 0.0, 0.0, 0.0, Some((0.3048, 1.27))),
            joint(Rv, 0.0, 0.0, 0.0, -90.0, Some((-170.0, 170.0))),
            joint(Rv, 0.0, 0.0, 0.0, 90.0, Some((-90.0, 90.0))),
            joint(Rv, 0.0, 0.263, 0.0, 0.0, Some((-170.0, 170.0))),
        ],
        Vector3::zeros(),
    )
}

/// SCARA RRPR (Cobra 600-like): α2 = 180°, quill down, point at frame 4's origin.
pub fn scara() -> DhModel {
    model(
        "scara",
        vec![
            joint(Rv, 0.0, 0.387, 0.325, 0.0, Some((-50.0, 50.0))),
            joint(Rv, 0.0, 0.0, 0.275, 180.0, Some((-88.0, 88.0))),
            joint(Pr, 0.0, 0.0, 0.0, 0.0, Some((0.0, 0.210))),
            joint(Rv, 0.0, 0.0, 0.0, 0.0, None),
        ],
        Vector3::zeros(),
    )
}

/// The table's models with their expected counts `(full pose, position)` and, relative to the
/// base (no E_0), the counts the rules give.
/// `(full pose, position)` independent-error counts.
pub type Counts = (usize, usize);

pub fn table() -> Vec<(DhModel, Counts, Counts)> {
    vec![
        (ta40(), (30, 25), (26, 21)),
        (puma(Vector3::new(0.0, 0.0, 0.1)), (30, 25), (26, 21)),
        (puma(Vector3::new(0.05, 0.02, 0.1)), (30, 27), (26, 23)),
        (puma(Vector3::zeros()), (30, 21), (26, 17)),
        (stanford(), (28, 23), (24, 19)),
        (scara(), (20, 15), (16, 11)),
    ]
}
