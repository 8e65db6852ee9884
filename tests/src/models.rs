//! One derived model for every description in `urdf/`.
//!
//! Each model is what a user crate that swaps the description writes: `#[derive(Robot)]` and a
//! path, with `ta40-model` as the only dependency the derive needs. Next to each derive, a
//! [`Model`] impl records the same description for the independent oracles in [`crate::oracle`].
//!
//! [`for_each_model!`](crate::for_each_model) runs a generic function over all of them;
//! [`NAMES`] lists them; a test checks that every file in `urdf/` has a model here.

use std::path::PathBuf;
use ta40_model::Robot;

/// Which description a model was derived from, as written in its `#[robot(...)]` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Description {
    /// A URDF and the chain selected in it (`None` = the macro's default: root / unique leaf).
    Urdf {
        path: &'static str,
        base: Option<&'static str>,
        tip: Option<&'static str>,
    },
    /// A DH table in YAML (`urdf/SCHEMA.md`).
    DhYaml { path: &'static str },
}

impl Description {
    /// The path as written in the attribute, relative to this crate's manifest directory.
    pub fn path(&self) -> &'static str {
        match self {
            Description::Urdf { path, .. } | Description::DhYaml { path } => path,
        }
    }

    /// The absolute path of the file.
    pub fn file(&self) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(self.path())
    }
}

/// A derived model together with the description it came from.
pub trait Model: Robot {
    /// The model's Rust name, for messages.
    const RUST_NAME: &'static str;
    const SOURCE: Description;
}

macro_rules! describe {
    ($ty:ident, urdf = $path:literal $(, base = $base:literal)? $(, tip = $tip:literal)?) => {
        impl Model for $ty {
            const RUST_NAME: &'static str = stringify!($ty);
            const SOURCE: Description = Description::Urdf {
                path: $path,
                base: describe!(@opt $($base)?),
                tip: describe!(@opt $($tip)?),
            };
        }
    };
    ($ty:ident, dh = $path:literal) => {
        impl Model for $ty {
            const RUST_NAME: &'static str = stringify!($ty);
            const SOURCE: Description = Description::DhYaml { path: $path };
        }
    };
    (@opt) => { None };
    (@opt $v:literal) => { Some($v) };
}

/// The TA-40 (assumed geometry) from its URDF — the same derive as `ta40_model::Ta40`.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/ta40.urdf", base = "base_link", tip = "tool0")]
pub struct Ta40Urdf;
describe!(
    Ta40Urdf,
    urdf = "../urdf/ta40.urdf",
    base = "base_link",
    tip = "tool0"
);

/// The TA-40 (assumed geometry) from its DH table.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/ta40.dh.yaml")]
pub struct Ta40Dh;
describe!(Ta40Dh, dh = "../urdf/ta40.dh.yaml");

/// PUMA 560, standard DH, no tool (end point at the wrist centre).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/puma560.dh.yaml")]
pub struct Puma560;
describe!(Puma560, dh = "../urdf/puma560.dh.yaml");

/// PUMA 560 with a tool 0.1 m along z6 (on the joint-6 axis).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/puma560_tool.dh.yaml")]
pub struct Puma560Tool;
describe!(Puma560Tool, dh = "../urdf/puma560_tool.dh.yaml");

/// PUMA 560 with a tool off the joint-6 axis.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/puma560_offset_tool.dh.yaml")]
pub struct Puma560OffsetTool;
describe!(
    Puma560OffsetTool,
    dh = "../urdf/puma560_offset_tool.dh.yaml"
);

/// Stanford arm, RRPRRR (prismatic joint with θ⁰ = −90°).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/stanford.dh.yaml")]
pub struct Stanford;
describe!(Stanford, dh = "../urdf/stanford.dh.yaml");

/// SCARA, RRPR (α₂ = 180°, quill down).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/scara.dh.yaml")]
pub struct Scara;
describe!(Scara, dh = "../urdf/scara.dh.yaml");

/// UR5 (vendor URDF values; three consecutive parallel axes); the tree has three leaves.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/ur5.urdf", base = "base_link", tip = "tool0")]
pub struct Ur5;
describe!(
    Ur5,
    urdf = "../urdf/ur5.urdf",
    base = "base_link",
    tip = "tool0"
);

/// Tilted base, rpy-rotated origins, skew consecutive axes, non-unit axes (default chain).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/skew_tilted.urdf")]
pub struct SkewTilted;
describe!(SkewTilted, urdf = "../urdf/skew_tilted.urdf");

/// A 6R arm with a two-finger gripper: the chain to `tool0`, without the finger joints.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/gripper_tree.urdf", tip = "tool0")]
pub struct GripperTree;
describe!(
    GripperTree,
    urdf = "../urdf/gripper_tree.urdf",
    tip = "tool0"
);

/// Fixed joints between moving joints, and continuous joints (default chain).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/fixed_continuous.urdf")]
pub struct FixedContinuous;
describe!(FixedContinuous, urdf = "../urdf/fixed_continuous.urdf");

/// A 7R collaborative arm (Franka-Panda layout, flange tip; default chain).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/cobot7.urdf")]
pub struct Cobot7;
describe!(Cobot7, urdf = "../urdf/cobot7.urdf");

/// A 6R industrial arm with an offset wrist (IRB 140 layout, axis 6 2 cm off).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/offset_wrist6.urdf")]
pub struct OffsetWrist6;
describe!(OffsetWrist6, urdf = "../urdf/offset_wrist6.urdf");

/// A prismatic torso lift and a 6R arm in a mobile manipulator's tree (several leaves).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/lift_tree.urdf", tip = "tool0")]
pub struct LiftTree;
describe!(LiftTree, urdf = "../urdf/lift_tree.urdf", tip = "tool0");

/// A 6R arm with continuous joints 1, 4 and 6.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/continuous6.urdf")]
pub struct Continuous6;
describe!(Continuous6, urdf = "../urdf/continuous6.urdf");

/// A 6R arm (KUKA KR 6 layout) with π written to 9 digits in every `rpy`.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/pi_rounded.urdf")]
pub struct PiRounded;
describe!(PiRounded, urdf = "../urdf/pi_rounded.urdf");

/// A UR5-like arm with a parallel-link finger on the chain: `left_inner_finger_joint` mimics
/// `finger_joint` (×−1), so 7 independent joints drive 8 DH rows.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/mimic_gripper.urdf", tip = "left_inner_finger_pad")]
pub struct MimicGripper;
describe!(
    MimicGripper,
    urdf = "../urdf/mimic_gripper.urdf",
    tip = "left_inner_finger_pad"
);

/// Kinova JACO2 j2s6s200 (example-robot-data): spherical wrist, axes 2 and 3 anti-parallel to
/// 2.07e-13 rad (snapped, with a residual `K_2`); the tree has the hand's finger links.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/kinova_j2s6s200.urdf", tip = "j2s6s200_end_effector")]
pub struct KinovaJ2s6s200;
describe!(
    KinovaJ2s6s200,
    urdf = "../urdf/kinova_j2s6s200.urdf",
    tip = "j2s6s200_end_effector"
);

/// The TALOS humanoid from its left sole to its left gripper: the six leg joints traversed up
/// the URDF tree (inverted), then the torso and the left arm down (15 joints).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(
    urdf = "../urdf/talos_reduced.urdf",
    base = "left_sole_link",
    tip = "gripper_left_base_link"
)]
pub struct TalosSoleGripper;
describe!(
    TalosSoleGripper,
    urdf = "../urdf/talos_reduced.urdf",
    base = "left_sole_link",
    tip = "gripper_left_base_link"
);

/// The Rust names of all models, in the order [`for_each_model!`](crate::for_each_model) visits them.
pub const NAMES: &[&str] = &[
    "Ta40Urdf",
    "Ta40Dh",
    "Puma560",
    "Puma560Tool",
    "Puma560OffsetTool",
    "Stanford",
    "Scara",
    "Ur5",
    "SkewTilted",
    "GripperTree",
    "FixedContinuous",
    "Cobot7",
    "OffsetWrist6",
    "LiftTree",
    "Continuous6",
    "PiRounded",
    "MimicGripper",
    "KinovaJ2s6s200",
    "TalosSoleGripper",
];

/// Calls `f::<M>()` for every model `M` (a generic `fn f<M: Model>()` in scope), in [`NAMES`]
/// order. Extra arguments are passed on: `for_each_model!(check, &mut rng)` calls
/// `check::<M>(&mut rng)`.
///
/// ```
/// use ta40_tests::{for_each_model, Model};
/// fn dof<M: Model>(total: &mut usize) {
///     *total += M::DOF;
/// }
/// let mut total = 0;
/// for_each_model!(dof, &mut total);
/// assert_eq!(total, 6 * 10 + 6 + 4 + 7 + 6 + 7 + 6 + 6 + 7 + 15);
/// ```
#[macro_export]
macro_rules! for_each_model {
    ($f:ident $(, $arg:expr)* $(,)?) => {{
        $f::<$crate::models::Ta40Urdf>($($arg),*);
        $f::<$crate::models::Ta40Dh>($($arg),*);
        $f::<$crate::models::Puma560>($($arg),*);
        $f::<$crate::models::Puma560Tool>($($arg),*);
        $f::<$crate::models::Puma560OffsetTool>($($arg),*);
        $f::<$crate::models::Stanford>($($arg),*);
        $f::<$crate::models::Scara>($($arg),*);
        $f::<$crate::models::Ur5>($($arg),*);
        $f::<$crate::models::SkewTilted>($($arg),*);
        $f::<$crate::models::GripperTree>($($arg),*);
        $f::<$crate::models::FixedContinuous>($($arg),*);
        $f::<$crate::models::Cobot7>($($arg),*);
        $f::<$crate::models::OffsetWrist6>($($arg),*);
        $f::<$crate::models::LiftTree>($($arg),*);
        $f::<$crate::models::Continuous6>($($arg),*);
        $f::<$crate::models::PiRounded>($($arg),*);
        $f::<$crate::models::MimicGripper>($($arg),*);
        $f::<$crate::models::KinovaJ2s6s200>($($arg),*);
        $f::<$crate::models::TalosSoleGripper>($($arg),*);
    }};
}
