//! Complete IK of the general 6R arm (no special consecutive axes): all solutions, up to 16,
//! by Raghavan–Roth elimination (Raghavan & Roth, "Kinematic analysis of the 6R manipulator of
//! general geometry", 1990; "Inverse kinematics of the general 6R manipulator and related
//! linkages", ASME J. Mech. Des. 1993) computed as Manocha & Canny do ("Efficient inverse
//! kinematics for general 6R manipulators", IEEE T-RA 10(5), 1994): a 24×24 companion
//! eigenproblem instead of the expanded degree-16 polynomial.
//!
//! 1. `M = B⁻¹·X·T_tool⁻¹ = T_1⋯T_6`; `T_3 T_4 T_5 = T_2⁻¹ T_1⁻¹ M T_6⁻¹` on the origin and `ẑ`
//!    gives the 14 equations of `fit`, free of θ6.
//! 2. Their coefficients in `(1, sin, cos)` of θ3, θ4, θ5 (left) and θ1, θ2 (right) are
//!    obtained exactly by interpolation on a 3-point grid per angle (`fit`); the left side's
//!    are target-free and computed once in [`General6r::new`]. The angles are shifted,
//!    `θ_k = ψ_k + δ_k` (k = 3, 4, 5, [`DELTA`]), so that ψ = π — x = tan(ψ/2) = ∞ — is no
//!    special configuration such as θ = 0 or π.
//! 3. With the right side's constant moved left, `P'(θ3)·v45 = Q·v12`, `Q` 14×8; the 6 rows `N`
//!    of its left null space give `N·P'(θ3)·v45 = 0` (`eliminate`).
//! 4. Half-angle substitution and the same 6 equations times x4: `Σ(x3)·[x4^i x5^j] = 0`, 12×12,
//!    quadratic in x3; `det Σ(x3) = 0` (degree 24: up to 16 real solutions) as a companion
//!    eigenproblem.
//! 5. Per real root, x4, x5 from the null vector, θ1, θ2 by least squares, θ6 from the
//!    orientation (`back`); Newton steps on the full FK and the FK check (spurious roots fail
//!    it); duplicates removed, joint limits applied, nearest to the seed first.
//!
//! Special geometry: the equations keep their form, and the solver is also complete (measured,
//! tests/tests/ik/fam_general6r.rs) on arms with one special pair or three parallel axes 2–4 /
//! 3–5, except when axes 1, 2 are parallel or intersect (`Q` rank deficient) or axes 4, 5, 6
//! are parallel (`det Σ ≡ 0`): both give no solution at all. [`General6r::reversed`] runs on
//! the chain read backwards, which moves a special pair 1, 2 to 5′, 6′.
//!
//! Limits: two solutions whose ψ3 are nearly equal (close to a singular configuration, where
//! two branches merge) share one null vector only approximately; the Newton steps recover
//! both in most cases (tests/tests/ik/general.rs states the measured misses).

mod back;
mod eliminate;
mod fit;

use super::jacobian::{geometric_jacobian, Jacobian};
use super::solutions::{wrap_into_limits, Solutions};
use crate::{DhRow, JointKind, JointSpec, Robot};
use core::f64::consts::{PI, TAU};
use nalgebra::{Isometry3, Matrix4, Vector3};

/// The angle shifts `δ3, δ4, δ5` (rad) of step 2: not a multiple of π/2 nor near one, so
/// that ψ = π (x = ∞) is not θ = 0 or π (where arms are built to be singular or to rest).
pub const DELTA: [f64; 3] = [0.731, -1.137, 1.913];

/// Solutions closer than this (max-abs, rad, modulo 2π) are one.
const DUPLICATE: f64 = 1e-6;
/// Accepted orientation residual of a solution (rad).
const ROT_TOL: f64 = 1e-10;
/// Accepted position residual per metre of the arm's reach ([`crate::ik::reach`]).
const POS_TOL: f64 = 1e-10;

/// Why [`General6r::new`] refuses an arm.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Unsupported {
    /// Not six DH rows, six independent joints.
    NotSix,
    /// A prismatic joint or a coupled (`<mimic>`) row.
    NotRevolute,
    /// The chain read backwards was asked for an arm with a residual row `K_i` (a nearly
    /// parallel pair kept exact, `DhRow::post`), which the reversed DH table cannot carry.
    ResidualRow,
}

impl core::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Unsupported::NotSix => {
                f.write_str("the general-6R solver needs six joints, six DH rows")
            }
            Unsupported::NotRevolute => {
                f.write_str("the general-6R solver needs six independent revolute joints")
            }
            Unsupported::ResidualRow => f.write_str(
                "the chain read backwards needs a plain DH table (no residual K_i of a nearly \
                 parallel pair)",
            ),
        }
    }
}

impl std::error::Error for Unsupported {}

/// The general-6R solver of one arm: the target-free part (the left side's coefficients) and
/// the arm's constants; [`Self::solve`] per target.
#[derive(Clone)]
pub struct General6r {
    /// `C_i = Tz(d_i)·Tx(a_i)·Rx(α_i)·K_i`.
    c: [Matrix4<f64>; 6],
    /// `C_1⁻¹`, `C_2⁻¹`.
    c_inv: [Matrix4<f64>; 2],
    /// `C_6⁻¹`.
    c6_inv: Matrix4<f64>,
    theta0: [f64; 6],
    delta: [f64; 3],
    base_inv: Isometry3<f64>,
    tool_inv: Isometry3<f64>,
    /// The arm's length scale (m): the largest |a_i|, |d_i| (at least 1e-3).
    scale: f64,
    /// The arm's reach (m, [`crate::ik::reach`]): the FK tolerance is relative to it, not to
    /// the DH lengths (which nearly parallel axes make kilometres).
    reach: f64,
    /// The left side's trilinear coefficients in ψ3, ψ4, ψ5 ([`fit::fit3`]).
    lhs: [[f64; 27]; fit::EQ],
    joints: &'static [JointSpec],
    /// Whether the elimination runs on the chain read backwards ([`Self::reversed`]): `c`,
    /// `theta0`, `base_inv`, `tool_inv` are then the reversed arm's, the target is inverted
    /// and the joints mapped back (`q_k = −q′_{7−k}`) before the polish on the arm itself.
    reversed: bool,
    /// The arm's tool pose and geometric Jacobian (the Newton steps and the FK check).
    jacobian: fn(&[f64; 6]) -> (Isometry3<f64>, Jacobian),
}

impl core::fmt::Debug for General6r {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("General6r")
            .field("theta0", &self.theta0)
            .field("scale", &self.scale)
            .finish_non_exhaustive()
    }
}

impl General6r {
    /// The solver of `R`, with the target-free coefficients (27 evaluations of `T_3 T_4 T_5`).
    pub fn new<R: Robot<Joints = [f64; 6]>>() -> Result<Self, Unsupported> {
        Self::build::<R>(false)
    }

    /// The solver of `R`'s chain read backwards (tool to base): the elimination runs on the
    /// reversed DH table `A′_k = DH(θ′ = −θ_{7−k}, d′ = −d_{7−k}, a′ = −a_{6−k}, α′ = −α_{6−k})`
    /// (`a_0 = α_0 = 0`; base `B′ = T_tool⁻¹·Tx(−a6)·Rx(−α6)`, tool `T′ = B⁻¹`: the derivation
    /// of `ta40_model::ik::reversed`), for the inverted target; the joints are mapped back by
    /// `q_k = −q′_{7−k}` and polished and checked on `R` itself. This moves the arm's special
    /// pairs to the other end of the chain: a pair 1, 2 (θ1, θ2 on the right-hand side, where
    /// it makes `Q` rank deficient) becomes the pair 5′, 6′.
    pub fn reversed<R: Robot<Joints = [f64; 6]>>() -> Result<Self, Unsupported> {
        Self::build::<R>(true)
    }

    fn build<R: Robot<Joints = [f64; 6]>>(reversed: bool) -> Result<Self, Unsupported> {
        let fwd = R::dh();
        if R::DOF != 6 || fwd.len() != 6 || R::row_joints().len() != 6 {
            return Err(Unsupported::NotSix);
        }
        let coupled = R::row_joints()
            .iter()
            .enumerate()
            .any(|(i, r)| r.joint != i || r.multiplier != 1.0 || r.offset != 0.0);
        if coupled || fwd.iter().any(|r| r.kind != JointKind::Revolute) {
            return Err(Unsupported::NotRevolute);
        }
        if reversed && fwd.iter().any(|r| r.post.is_some()) {
            return Err(Unsupported::ResidualRow);
        }
        let rows: [DhRow; 6] = core::array::from_fn(|k| {
            if !reversed {
                return fwd[k];
            }
            let orig = &fwd[5 - k];
            let (a, alpha) = if k < 5 {
                (-fwd[4 - k].a, -fwd[4 - k].alpha)
            } else {
                (0.0, 0.0)
            };
            DhRow {
                kind: JointKind::Revolute,
                theta: -orig.theta,
                d: -orig.d,
                a,
                alpha,
                post: None,
            }
        });
        let (base_inv, tool_inv) = if reversed {
            // B′⁻¹ = Rx(α6)·Tx(a6)·T_tool, T′⁻¹ = B.
            let last = &fwd[5];
            let k6 = crate::spatial::dh_matrix(0.0, 0.0, last.a, last.alpha);
            let k6 = Isometry3::from_parts(
                nalgebra::Translation3::new(k6[(0, 3)], k6[(1, 3)], k6[(2, 3)]),
                nalgebra::UnitQuaternion::from_matrix(&k6.fixed_view::<3, 3>(0, 0).into_owned()),
            );
            (k6 * R::tool(), R::base())
        } else {
            (R::base().inverse(), R::tool().inverse())
        };
        let c: [Matrix4<f64>; 6] = core::array::from_fn(|i| {
            let r = &rows[i];
            let a = crate::spatial::dh_matrix(0.0, r.d, r.a, r.alpha);
            match &r.post {
                Some(k) => a * k.to_homogeneous(),
                None => a,
            }
        });
        let inv = |m: &Matrix4<f64>| {
            // Rigid: the inverse is exact as [Rᵀ, −Rᵀ t].
            let r = m.fixed_view::<3, 3>(0, 0).transpose();
            let t = -(r * m.fixed_view::<3, 1>(0, 3));
            let mut o = Matrix4::identity();
            o.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
            o.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
            o
        };
        let scale = rows
            .iter()
            .map(|r| r.a.abs().max(r.d.abs()))
            .fold(1e-3, f64::max);
        let mut g = General6r {
            c,
            c_inv: [inv(&c[0]), inv(&c[1])],
            c6_inv: inv(&c[5]),
            theta0: core::array::from_fn(|i| rows[i].theta),
            delta: DELTA,
            base_inv,
            tool_inv,
            scale,
            reach: crate::ik::reach::<R>(),
            lhs: [[0.0; 27]; fit::EQ],
            joints: R::joints(),
            reversed,
            jacobian: geometric_jacobian::<R>,
        };
        g.lhs = fit::fit3(|a, b, cc| g.lhs_direct(a, b, cc));
        Ok(g)
    }

    /// `T_3 T_4 T_5` on the origin and `ẑ`, the 14 equations, at ψ3, ψ4, ψ5.
    fn lhs_direct(&self, p3: f64, p4: f64, p5: f64) -> [f64; fit::EQ] {
        let t = fit::rz(p3 + self.delta[0])
            * self.c[2]
            * fit::rz(p4 + self.delta[1])
            * self.c[3]
            * fit::rz(p5 + self.delta[2])
            * self.c[4];
        let (p, l) = fit::point_dir(&t, &Vector3::zeros(), &Vector3::z());
        fit::equations(&p, &l, self.scale)
    }

    /// `M = B⁻¹·X·T_tool⁻¹` as a homogeneous matrix (of `X⁻¹` and the reversed arm's `B′`,
    /// `T′` on the chain read backwards).
    fn dh_target(&self, target: &Isometry3<f64>) -> Matrix4<f64> {
        if self.reversed {
            (self.base_inv * target.inverse() * self.tool_inv).to_homogeneous()
        } else {
            (self.base_inv * target * self.tool_inv).to_homogeneous()
        }
    }

    /// The structure check of step 2: the largest difference, relative to the largest value,
    /// between the interpolants of both sides and the direct products at the DH angles
    /// `th = [θ1, …, θ5]` for `target` (≈ 1e-15 when the equations have the trilinear and
    /// bilinear form the elimination assumes).
    pub fn interpolation_error(&self, target: &Isometry3<f64>, th: &[f64; 5]) -> f64 {
        let m = self.dh_target(target);
        let (p3, p4, p5) = (
            th[2] - self.delta[0],
            th[3] - self.delta[1],
            th[4] - self.delta[2],
        );
        let l_fit = fit::eval3(&self.lhs, p3, p4, p5);
        let l_dir = self.lhs_direct(p3, p4, p5);
        let r_fit = eliminate::rhs_values(self, &m, th[0], th[1]);
        let t = self.c_inv[1] * fit::rz(-th[1]) * self.c_inv[0] * fit::rz(-th[0]) * m * self.c6_inv;
        let (p, l) = fit::point_dir(&t, &Vector3::zeros(), &Vector3::z());
        let r_dir = fit::equations(&p, &l, self.scale);
        let mut worst = 0.0f64;
        for (f, d) in [(l_fit, l_dir), (r_fit, r_dir)] {
            let size = d.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            for (a, b) in f.iter().zip(&d) {
                worst = worst.max((a - b).abs() / size);
            }
        }
        worst
    }

    /// All solutions for the world tool pose `target` (at most 16), within the joint limits
    /// (revolute angles shifted by 2π when that fits, the shift nearest to the seed), each with
    /// FK residual ≤ 1e-10 (rad; m per metre of the arm's reach), nearest to `seed`
    /// first when one is given. An unreachable or non-finite target gives an empty list.
    pub fn solve(&self, target: &Isometry3<f64>, seed: Option<&[f64; 6]>) -> Solutions<[f64; 6]> {
        let mut out = Solutions::new();
        let finite = target.translation.vector.iter().all(|v| v.is_finite())
            && target.rotation.coords.iter().all(|v| v.is_finite());
        if !finite {
            return out;
        }
        let m = self.dh_target(target);
        let e = eliminate::eliminate(self, &m);
        let mut roots = Vec::with_capacity(24);
        eliminate::psi3_roots(&e, &mut roots);
        let tol = POS_TOL * self.reach;
        let mut found: Vec<[f64; 6]> = Vec::with_capacity(16);
        for psi3 in roots {
            let Some(th) = back::angles(self, &e, psi3) else {
                continue;
            };
            let mut q0: [f64; 6] = core::array::from_fn(|i| th[i] - self.theta0[i]);
            if self.reversed {
                q0 = [-q0[5], -q0[4], -q0[3], -q0[2], -q0[1], -q0[0]];
            }
            let Some(q) = back::polish(self, target, q0, tol, ROT_TOL) else {
                continue;
            };
            let same = |a: &[f64; 6]| {
                a.iter().zip(&q).all(|(x, y)| {
                    let d = (x - y + PI).rem_euclid(TAU) - PI;
                    d.abs() <= DUPLICATE
                })
            };
            if !found.iter().any(same) {
                found.push(q);
            }
        }
        for q in found {
            let mut w = [0.0; 6];
            let ok = (0..6).all(|i| {
                wrap_into_limits(&self.joints[i], q[i], seed.map(|s| s[i]))
                    .map(|v| w[i] = v)
                    .is_some()
            });
            if ok {
                out.push(w);
            }
        }
        if let Some(s) = seed {
            out.sort_by_distance(s);
        }
        out
    }
}
