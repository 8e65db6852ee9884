//! The arms of the comparison and their product-of-exponentials form for `ik-geo`.
//!
//! ik-geo describes an arm by its joint axes `h_i` and the offsets `p_i` between points on
//! consecutive axes, all in the base frame at q = 0, with the tool frame's rotation at q = 0
//! equal to the base's. [`Poe::of`] reads both off the generated model's DH frames at q = 0:
//! frame i−1's origin lies on joint i's axis and its z axis is that axis (standard DH), so
//! `h_i = z_{i−1}`, `p_0 = P_0`, `p_i = P_i − P_{i−1}`, `p_6 = o_tool − P_5` with `P_i` a point on
//! axis i + 1: `o_i`, or the intersection with axis i + 2 where they meet (ik-geo's convention). The tool
//! rotation at q = 0 (`R_t0`) is carried separately: ik-geo's target rotation is `R·R_t0ᵀ`.

use nalgebra32 as na32;
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;
use ta40_model::nalgebra::{Isometry3, Matrix3};
use ta40_model::Robot;

/// The UR5 of `urdf/ur5.urdf` (three parallel axes + two intersecting: closed form in both).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../../urdf/ur5.urdf", base = "base_link", tip = "tool0")]
pub struct Ur5;

/// The assumed TA-40 (spherical wrist, axes 2 ∥ 3: ik-geo's `spherical_two_parallel`).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../../urdf/ta40.dh.yaml")]
pub struct Ta40;

/// The offset wrist of `urdf/offset_wrist6.urdf` (axes 2 ∥ 3, axes 4/5 intersecting, axis 6
/// off their intersection): a 1D search in both (ik-geo's `two_parallel`).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../../urdf/offset_wrist6.urdf")]
pub struct OffsetWrist6;

/// An arm in ik-geo's form.
pub struct Poe {
    /// Joint axes (columns), base frame, q = 0.
    pub h: na32::Matrix3x6<f64>,
    /// Offsets (columns), base frame, q = 0.
    pub p: na32::SMatrix<f64, 3, 7>,
    /// The tool frame's rotation at q = 0.
    pub r_t0: Matrix3<f64>,
}

impl Poe {
    /// The POE form of `R` (module docs).
    pub fn of<R: Robot<Joints = [f64; 6]>>() -> Poe {
        let frames = R::frames(&[0.0; 6]);
        let f = frames.as_ref();
        let tool = R::fk(&[0.0; 6]);
        let mut h = na32::Matrix3x6::zeros();
        let mut p = na32::SMatrix::<f64, 3, 7>::zeros();
        let o = |x: &Isometry3<f64>| x.translation.vector;
        for i in 0..6 {
            let z = f[i].rotation * ta40_model::nalgebra::Vector3::z();
            for r in 0..3 {
                h[(r, i)] = z[r];
            }
        }
        // The point on axis i + 1: o_i, or where axes i + 1 and i + 2 meet (o_{i+1} on axis
        // i + 1) — ik-geo's solvers expect p = 0 between intersecting axes (p_45 = p_56 = 0 for
        // a spherical wrist, p_56 = 0 for the UR type).
        let mut pts = [ta40_model::nalgebra::Vector3::zeros(); 6];
        for i in 0..6 {
            pts[i] = o(&f[i]);
            if i < 5 {
                let z = f[i].rotation * ta40_model::nalgebra::Vector3::z();
                let zn = f[i + 1].rotation * ta40_model::nalgebra::Vector3::z();
                let d = o(&f[i + 1]) - o(&f[i]);
                let off_axis = (d - z * z.dot(&d)).norm();
                if off_axis < 1e-12 && z.cross(&zn).norm() > 1e-9 {
                    pts[i] = o(&f[i + 1]);
                }
            }
        }
        for i in 0..7 {
            let d = match i {
                0 => pts[0],
                6 => o(&tool) - pts[5],
                _ => pts[i] - pts[i - 1],
            };
            for r in 0..3 {
                p[(r, i)] = d[r];
            }
        }
        Poe {
            h,
            p,
            r_t0: *tool.rotation.to_rotation_matrix().matrix(),
        }
    }

    /// ik-geo's target (R_06, p_0T) for the tool pose `x`.
    pub fn target(&self, x: &Isometry3<f64>) -> (na32::Matrix3<f64>, na32::Vector3<f64>) {
        let r = x.rotation.to_rotation_matrix().matrix() * self.r_t0.transpose();
        let t = x.translation.vector;
        (
            na32::Matrix3::from_fn(|i, j| r[(i, j)]),
            na32::Vector3::new(t.x, t.y, t.z),
        )
    }
}

/// `n` seeded configurations uniformly inside the limits (±π for a joint without limits).
pub fn configs<R: Robot<Joints = [f64; 6]>>(seed: u64, n: usize) -> Vec<[f64; 6]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(R::joints()) {
                let (lo, hi) = j.limits.unwrap_or((-PI, PI));
                *v = rng.random_range(lo..hi);
            }
            q
        })
        .collect()
}

/// Position (m) and rotation (rad) error of `q` against the pose `x`, by the generated FK.
pub fn fk_error<R: Robot<Joints = [f64; 6]>>(q: &[f64; 6], x: &Isometry3<f64>) -> (f64, f64) {
    let f = R::fk(q);
    (
        (f.translation.vector - x.translation.vector).norm(),
        f.rotation.angle_to(&x.rotation),
    )
}

/// Whether `q` equals one of `sols` modulo 2π per joint (max-abs within `tol`).
pub fn among(q: &[f64; 6], sols: impl IntoIterator<Item = [f64; 6]>, tol: f64) -> bool {
    let wrap = |d: f64| (d + PI).rem_euclid(2.0 * PI) - PI;
    sols.into_iter()
        .any(|s| s.iter().zip(q).all(|(a, b)| wrap(a - b).abs() <= tol))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ik_geo::robot::IKSolver;

    /// ik-geo's FK of the converted arm equals the generated FK (the conversion is right).
    fn fk_agrees<R: Robot<Joints = [f64; 6]>>(robot: &ik_geo::robot::Robot, poe: &Poe) {
        for q in configs::<R>(3, 50) {
            let x = R::fk(&q);
            let (r, t) = robot.fk(&q);
            let (rt, tt) = poe.target(&x);
            assert!((r - rt).norm() < 1e-12 && (t - tt).norm() < 1e-12, "{q:?}");
        }
    }

    #[test]
    fn conversions_match_the_generated_fk() {
        let p = Poe::of::<Ur5>();
        fk_agrees::<Ur5>(
            &ik_geo::robot::three_parallel_two_intersecting(p.h, p.p),
            &p,
        );
        let p = Poe::of::<Ta40>();
        fk_agrees::<Ta40>(&ik_geo::robot::spherical_two_parallel(p.h, p.p), &p);
        let p = Poe::of::<OffsetWrist6>();
        fk_agrees::<OffsetWrist6>(&ik_geo::robot::two_parallel(p.h, p.p), &p);
    }

    #[test]
    fn ik_geo_solves_the_ur5() {
        let p = Poe::of::<Ur5>();
        let robot = ik_geo::robot::three_parallel_two_intersecting(p.h, p.p);
        for q in configs::<Ur5>(4, 50) {
            let x = Ur5::fk(&q);
            let (r, t) = p.target(&x);
            let sols: Vec<[f64; 6]> = robot
                .ik(r, t)
                .into_iter()
                .filter(|(_, ls)| !ls)
                .map(|(s, _)| [s[0], s[1], s[2], s[3], s[4], s[5]])
                .collect();
            assert!(among(&q, sols.iter().copied(), 1e-6), "{q:?}");
            for s in &sols {
                let (dp, dr) = fk_error::<Ur5>(s, &x);
                assert!(dp < 1e-9 && dr < 1e-9);
            }
        }
    }
}

#[cfg(test)]
mod ik_geo_own_robot {
    use ik_geo::robot::IKSolver;

    /// ik-geo's 1D search on its own hard-coded two-parallel robot: how many poses it solves
    /// exactly (printed; the comparison's offset-wrist figures are read against it).
    #[test]
    fn two_parallel_bot_round_trip() {
        let robot = ik_geo::robot::two_parallel_bot();
        let (mut found, mut n_sols, mut worst_best) = (0, 0, 0.0f64);
        let n = 20;
        for k in 0..n {
            let q: [f64; 6] =
                core::array::from_fn(|i| ((k * 7 + i * 3) as f64 * 0.731).sin() * 2.5);
            let (r, t) = robot.fk(&q);
            let sols = robot.ik(r, t);
            let err = |s: &ik_geo::robot::Robot, q: &nalgebra32::Vector6<f64>| {
                let (r2, t2) = s.fk(&[q[0], q[1], q[2], q[3], q[4], q[5]]);
                (r2 - r).norm().max((t2 - t).norm())
            };
            let ok = sols.iter().any(|(s, ls)| !ls && err(&robot, s) < 1e-8);
            let best = sols
                .iter()
                .map(|(s, _)| err(&robot, s))
                .fold(f64::INFINITY, f64::min);
            worst_best = worst_best.max(best);
            n_sols += sols.len();
            found += ok as usize;
        }
        println!(
            "ik-geo two_parallel_bot: {found}/{n} poses with an exact solution (FK ≤ 1e-8), \
             {n_sols} returned, worst best-solution FK error {worst_best:.1e}"
        );
    }
}
