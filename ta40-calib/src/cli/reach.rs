//! Position-only inverse kinematics on the calibrated chain: the joint values that bring a
//! point on the tool onto a target position, orientation free (see `compensate`).

use crate::workflow::simulate::random_configuration;
use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use ta40_model::{ErrorModel, FixedVector};

/// Converged when the point is this close (m).
const TOLERANCE: f64 = 1e-10;
/// Damping of the least-squares steps (m).
const DAMPING: f64 = 1e-3;

/// The joints bringing `offset` (tool frame) of the arm with errors `eps` onto `target`:
/// damped least squares (`Δq = Jᵀ(JJᵀ + λ²I)⁻¹e`, nalgebra's Cholesky) from `seed`, else from
/// the all-zero configuration, else from 16 fixed random configurations within the limits.
/// Returns the best joints, their position residual (m) and whether it converged.
pub(super) fn reach_point<R: ErrorModel>(
    eps: &R::Errors,
    offset: &Vector3<f64>,
    target: &Vector3<f64>,
    seed: Option<&R::Joints>,
) -> (R::Joints, f64, bool) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x7a40);
    let starts = seed
        .copied()
        .into_iter()
        .chain(std::iter::once(R::Joints::zeros()))
        .chain((0..16).map(|_| random_configuration::<R>(&mut rng)));
    let mut best = (R::Joints::zeros(), f64::INFINITY);
    for start in starts {
        let (q, r) = descend::<R>(eps, offset, target, start);
        if r < best.1 {
            best = (q, r);
        }
        if r <= TOLERANCE {
            return (q, r, true);
        }
    }
    (best.0, best.1, false)
}

fn point<R: ErrorModel>(q: &R::Joints, eps: &R::Errors, offset: &Vector3<f64>) -> Vector3<f64> {
    R::fk_with_errors(q, eps)
        .transform_point(&(*offset).into())
        .coords
}

fn descend<R: ErrorModel>(
    eps: &R::Errors,
    offset: &Vector3<f64>,
    target: &Vector3<f64>,
    mut q: R::Joints,
) -> (R::Joints, f64) {
    let joints = R::joints();
    for _ in 0..100 {
        let x = point::<R>(&q, eps, offset);
        let e = target - x;
        if e.norm() <= TOLERANCE {
            break;
        }
        // Central differences of the point (exact to ~1e-10 m at h = 1e-6).
        let h = 1e-6;
        let mut jac = vec![Vector3::zeros(); R::DOF];
        for (j, col) in jac.iter_mut().enumerate() {
            let (mut a, mut b) = (q, q);
            a.as_mut()[j] += h;
            b.as_mut()[j] -= h;
            *col = (point::<R>(&a, eps, offset) - point::<R>(&b, eps, offset)) / (2.0 * h);
        }
        let mut jjt = Matrix3::identity() * (DAMPING * DAMPING * e.norm().min(1.0));
        for c in &jac {
            jjt += c * c.transpose();
        }
        let Some(chol) = jjt.cholesky() else { break };
        let y = chol.solve(&e);
        for (j, c) in jac.iter().enumerate() {
            let v = &mut q.as_mut()[j];
            *v += c.dot(&y);
            if let Some((lo, hi)) = joints[j].limits {
                *v = v.clamp(lo, hi);
            }
        }
    }
    let r = (target - point::<R>(&q, eps, offset)).norm();
    (q, r)
}
