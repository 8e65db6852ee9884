//! Joint kinds and their behaviour. Code that depends on the kind matches on it exhaustively or
//! calls a method here, so a new kind cannot be silently treated as another.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

/// Range (rad) used wherever configurations of a revolute joint without limits (`continuous`)
/// are drawn: the compile-time proof, IK restarts, simulated campaigns, tests. One full turn.
pub const CONTINUOUS_REVOLUTE_RANGE: (f64, f64) = (-core::f64::consts::PI, core::f64::consts::PI);

/// Range (m) drawn for a prismatic joint without limits. Descriptions must give prismatic limits
/// (both parsers require them), so this only serves hand-built joint tables.
pub const UNLIMITED_PRISMATIC_RANGE: (f64, f64) = (-1.0, 1.0);

/// Whether a joint turns or slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// θ varies: `θ_i = q_i + θ⁰_i`.
    Revolute,
    /// d varies: `d_i = q_i + d⁰_i`.
    Prismatic,
}

impl JointKind {
    /// Both kinds.
    pub const ALL: [JointKind; 2] = [JointKind::Revolute, JointKind::Prismatic];

    /// `"revolute"` / `"prismatic"`, as URDF and the DH YAML write them.
    pub const fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// `'R'` / `'P'`, as in "RRPR".
    pub const fn letter(self) -> char {
        match self {
            JointKind::Revolute => 'R',
            JointKind::Prismatic => 'P',
        }
    }

    /// Unit of the joint value: `"rad"` or `"m"`.
    pub const fn unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "rad",
            JointKind::Prismatic => "m",
        }
    }

    /// Whether joint values repeat every 2π (a revolute value may be shifted by full turns to fit
    /// its limits; a prismatic one may not).
    pub const fn is_periodic(self) -> bool {
        match self {
            JointKind::Revolute => true,
            JointKind::Prismatic => false,
        }
    }

    /// Whether a description must give limits (a slide without limits has no meaning; a
    /// revolute joint without them is `continuous`).
    pub const fn requires_limits(self) -> bool {
        match self {
            JointKind::Revolute => false,
            JointKind::Prismatic => true,
        }
    }

    /// `(θ_i, d_i)` at joint value `q` from the constant parts θ⁰ and d⁰ (Eq. 2.3.2, 2.3.4).
    #[inline]
    pub fn split(self, theta0: f64, d0: f64, q: f64) -> (f64, f64) {
        match self {
            JointKind::Revolute => (q + theta0, d0),
            JointKind::Prismatic => (theta0, q + d0),
        }
    }

    /// The joint's own motion at `q`: rotation about, or translation along, the unit `axis`.
    pub fn motion(self, axis: &Unit<Vector3<f64>>, q: f64) -> Isometry3<f64> {
        match self {
            JointKind::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(axis, q),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(axis.into_inner() * q),
                UnitQuaternion::identity(),
            ),
        }
    }

    /// The range configurations are drawn from: the limits, or the kind's default without them
    /// ([`CONTINUOUS_REVOLUTE_RANGE`], [`UNLIMITED_PRISMATIC_RANGE`]).
    pub fn sample_range(self, limits: Option<(f64, f64)>) -> (f64, f64) {
        match (limits, self) {
            (Some(l), _) => l,
            (None, JointKind::Revolute) => CONTINUOUS_REVOLUTE_RANGE,
            (None, JointKind::Prismatic) => UNLIMITED_PRISMATIC_RANGE,
        }
    }

    /// The geometric Jacobian column of this joint about/along the world axis `z` through the
    /// world point `o`, for the point `p`: `[z × (p − o); z]` or `[z; 0]`.
    #[inline]
    pub fn jacobian_column(self, z: &Vector3<f64>, o: &Vector3<f64>, p: &Vector3<f64>) -> [f64; 6] {
        match self {
            JointKind::Revolute => {
                let v = z.cross(&(p - o));
                [v.x, v.y, v.z, z.x, z.y, z.z]
            }
            JointKind::Prismatic => [z.x, z.y, z.z, 0.0, 0.0, 0.0],
        }
    }
}

impl core::fmt::Display for JointKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_moves_the_kinds_variable() {
        assert_eq!(JointKind::Revolute.split(0.5, 0.2, 0.1), (0.6, 0.2));
        assert_eq!(
            JointKind::Prismatic.split(0.5, 0.2, 0.1),
            (0.5, 0.30000000000000004)
        );
    }

    #[test]
    fn motion_turns_or_slides() {
        let z = Vector3::z_axis();
        let r = JointKind::Revolute.motion(&z, core::f64::consts::FRAC_PI_2);
        assert!(
            (r * nalgebra::Point3::new(1.0, 0.0, 0.0) - nalgebra::Point3::new(0.0, 1.0, 0.0))
                .norm()
                < 1e-15
        );
        let p = JointKind::Prismatic.motion(&z, 0.3);
        assert_eq!(p.translation.vector, Vector3::new(0.0, 0.0, 0.3));
        assert_eq!(p.rotation.angle(), 0.0);
    }

    #[test]
    fn ranges_default_per_kind() {
        assert_eq!(
            JointKind::Revolute.sample_range(None),
            CONTINUOUS_REVOLUTE_RANGE
        );
        assert_eq!(
            JointKind::Prismatic.sample_range(None),
            UNLIMITED_PRISMATIC_RANGE
        );
        assert_eq!(
            JointKind::Prismatic.sample_range(Some((0.0, 0.2))),
            (0.0, 0.2)
        );
    }

    #[test]
    fn jacobian_columns() {
        let z = Vector3::new(0.0, 0.0, 1.0);
        let o = Vector3::zeros();
        let p = Vector3::new(1.0, 0.0, 0.0);
        assert_eq!(
            JointKind::Revolute.jacobian_column(&z, &o, &p),
            [0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            JointKind::Prismatic.jacobian_column(&z, &o, &p),
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
        );
    }
}
