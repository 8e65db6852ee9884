//! Calibrated IK and error compensation (source Fig. 6): joint commands with which the arm
//! *with* errors ε (the identified real arm) reaches a target.
//!
//! [`CalibratedChain`] evaluates `T(q, ε) = B·E_0·A_1·E_1⋯A_n·E_n·T_tool` (Eq. 2.4.3, the same
//! exact `E_i` as the generated `fk_with_errors`, see [`crate::error_transform`]) together with
//! the *geometric Jacobian of the errored chain*: joint i turns or slides about the z axis of the
//! errored frame i−1 (`B·E_0·A_1⋯A_{i−1}·E_{i−1}`), the same frames `error_jacobian_at` is built
//! on. [`CalibratedIk`] starts from the nominal analytic IK (or numerical IK when the arm has no
//! analytic solver) and takes damped Newton steps on that chain; [`first_order_command`] is the
//! source's first-order scheme: command the nominal IK of `X_d − J_e ε`.
//!
//! With identified independent errors `ε*`, pass `R::expand_pose(&ε*)` (or
//! `expand_position`): the expanded vector gives the same end-effector errors to first order.

use super::jacobian::{Jacobian, MAX_DOF};
use super::numerical::{solve, solve_with, IkError, IkOptions, IkSolution, IkTarget};
use super::pieper::Rigid;
use super::AnalyticIk;
use crate::{error_transform, ErrorModel, FixedMatrix, JointKind};
use core::marker::PhantomData;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

#[derive(Debug, Clone, Copy)]
struct Link {
    kind: JointKind,
    theta0: f64,
    /// `Tz(d⁰)·Tx(a)·Rx(α)·E_i` (d⁰ = d for a revolute joint).
    tail: Rigid,
}

/// The chain of `R` with fixed errors ε, precomputed: each joint costs a rotation about (or a
/// slide along) z and one constant rigid product.
#[derive(Debug, Clone, Copy)]
pub struct CalibratedChain<R: ErrorModel> {
    start: Rigid,
    links: [Link; MAX_DOF],
    n: usize,
    tool: Rigid,
    _r: PhantomData<R>,
}

fn rigid(t: &Isometry3<f64>) -> Rigid {
    Rigid::from_isometry(t)
}

fn to_isometry(t: &Rigid) -> Isometry3<f64> {
    let m = Matrix3::from_fn(|i, j| t.r[i][j]);
    Isometry3::from_parts(
        Translation3::new(t.p[0], t.p[1], t.p[2]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
    )
}

impl<R: ErrorModel> CalibratedChain<R> {
    /// The chain with the full error vector `eps` (layout of `R::error_ids()`).
    pub fn new(eps: &R::Errors) -> Self {
        let e = eps.as_ref();
        let n = R::DOF;
        assert!(n <= MAX_DOF, "at most {MAX_DOF} joints");
        let frame_err = |k: usize| -> Option<Rigid> {
            let off = if R::BASE_ERRORS {
                6 * k
            } else if k == 0 {
                return None;
            } else {
                6 * (k - 1)
            };
            let v: [f64; 6] = e[off..off + 6].try_into().expect("6 errors per frame");
            Some(rigid(&error_transform(&v)))
        };
        let mut start = rigid(&R::base());
        if let Some(e0) = frame_err(0) {
            start = start.then(&e0);
        }
        let mut links = [Link {
            kind: JointKind::Revolute,
            theta0: 0.0,
            tail: Rigid::IDENTITY,
        }; MAX_DOF];
        for (i, row) in R::dh().iter().enumerate() {
            let (sa, ca) = row.alpha.sin_cos();
            let mut tail = Rigid {
                r: [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]],
                p: [row.a, 0.0, row.d],
            };
            if let Some(ei) = frame_err(i + 1) {
                tail = tail.then(&ei);
            }
            links[i] = Link {
                kind: row.kind,
                theta0: row.theta,
                tail,
            };
        }
        CalibratedChain {
            start,
            links,
            n,
            tool: rigid(&R::tool()),
            _r: PhantomData,
        }
    }

    /// `T · Rz(θ)` in place.
    #[inline(always)]
    fn rot_z(t: &mut Rigid, theta: f64) {
        let (s, c) = theta.sin_cos();
        for row in &mut t.r {
            let (x, y) = (row[0], row[1]);
            row[0] = c * x + s * y;
            row[1] = -s * x + c * y;
        }
    }

    /// Walks the chain; `f(i, frame before joint i's motion)` sees joint i's axis frame.
    #[inline(always)]
    fn walk(&self, q: &[f64], mut f: impl FnMut(usize, &Rigid)) -> Rigid {
        let mut t = self.start;
        for (i, l) in self.links[..self.n].iter().enumerate() {
            f(i, &t);
            match l.kind {
                JointKind::Revolute => Self::rot_z(&mut t, q[i] + l.theta0),
                JointKind::Prismatic => {
                    Self::rot_z(&mut t, l.theta0);
                    let z = [t.r[0][2], t.r[1][2], t.r[2][2]];
                    for (pk, zk) in t.p.iter_mut().zip(z) {
                        *pk += q[i] * zk;
                    }
                }
            }
            t = t.then(&l.tail);
        }
        t.then(&self.tool)
    }

    /// Tool pose of the errored arm, equal to `R::fk_with_errors(q, eps)`.
    pub fn fk(&self, q: &R::Joints) -> Isometry3<f64> {
        to_isometry(&self.walk(q.as_ref(), |_, _| {}))
    }

    /// Tool pose and geometric Jacobian of the errored chain.
    pub fn fk_and_jacobian(&self, q: &R::Joints) -> (Isometry3<f64>, Jacobian) {
        let mut axes = [([0.0; 3], [0.0; 3]); MAX_DOF];
        let tool = self.walk(q.as_ref(), |i, t| {
            axes[i] = ([t.r[0][2], t.r[1][2], t.r[2][2]], t.p);
        });
        let p = Vector3::from(tool.p);
        let mut j = Jacobian::zeros(self.n);
        for (i, (z, o)) in axes[..self.n].iter().enumerate() {
            j.set_column(
                i,
                self.links[i].kind,
                &Vector3::from(*z),
                &Vector3::from(*o),
                &p,
            );
        }
        (to_isometry(&tool), j)
    }
}

/// Calibrated IK for one error vector (build once, solve many targets).
#[derive(Debug, Clone, Copy)]
pub struct CalibratedIk<R: ErrorModel + AnalyticIk> {
    pub chain: CalibratedChain<R>,
    /// Newton settings on the errored chain (defaults: 1e-12 m / 1e-12 rad, 12 iterations).
    pub newton: IkOptions,
    /// Settings of the numerical fallback (no analytic start, or Newton did not converge).
    pub fallback: IkOptions,
}

impl<R: ErrorModel + AnalyticIk> CalibratedIk<R> {
    pub fn new(eps: &R::Errors) -> Self {
        CalibratedIk {
            chain: CalibratedChain::new(eps),
            newton: IkOptions {
                max_iterations: 12,
                restarts: 0,
                initial_damping: 1e-12,
                ..IkOptions::default()
            },
            fallback: IkOptions::default(),
        }
    }

    /// Joint values with which the errored arm reaches `target`: Newton on the errored chain from
    /// each nominal analytic solution in turn (nearest to `seed` first), else numerical IK on the
    /// errored chain from `seed`. An error reports the best residual.
    pub fn solve(
        &self,
        target: &Isometry3<f64>,
        seed: Option<&R::Joints>,
    ) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
        let t = IkTarget::Pose(*target);
        let eval = |q: &R::Joints| self.chain.fk_and_jacobian(q);
        if let Some(starts) = R::ik_analytic(target, seed) {
            for s in starts.iter() {
                if let Ok(sol) = solve_with(R::joints(), eval, &t, &self.newton, Some(s)) {
                    return Ok(sol);
                }
            }
        }
        solve_with(R::joints(), eval, &t, &self.fallback, seed)
    }
}

/// [`CalibratedIk::solve`] for a single target.
pub fn calibrated_ik<R: ErrorModel + AnalyticIk>(
    target: &Isometry3<f64>,
    eps: &R::Errors,
    seed: Option<&R::Joints>,
) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
    CalibratedIk::<R>::new(eps).solve(target, seed)
}

/// Nominal IK: the analytic solution nearest to `seed`, else numerical.
fn nominal<R: AnalyticIk>(
    target: &Isometry3<f64>,
    seed: Option<&R::Joints>,
) -> Result<R::Joints, IkError<R::Joints>> {
    if let Some(s) = R::ik_analytic(target, seed) {
        return match s.first() {
            Some(q) => Ok(*q),
            None => solve::<R>(&IkTarget::Pose(*target), &IkOptions::default(), seed).map(|s| s.q),
        };
    }
    solve::<R>(&IkTarget::Pose(*target), &IkOptions::default(), seed).map(|s| s.q)
}

/// The source's first-order compensation: with `q0` the nominal IK of `target` and
/// `ΔX = J_e(q0)·ε` (nominal identification Jacobian), command the nominal IK of the pose
/// `p_d − Δp`, `exp(−[δφ]×)·R_d`. Its residual on the errored arm is second order in ε.
pub fn first_order_command<R: ErrorModel + AnalyticIk>(
    target: &Isometry3<f64>,
    eps: &R::Errors,
    seed: Option<&R::Joints>,
) -> Result<R::Joints, IkError<R::Joints>> {
    let q0 = nominal::<R>(target, seed)?;
    let je = R::error_jacobian(&q0);
    let cols = je.as_slice();
    let mut dx = [0.0; 6];
    for (c, e) in eps.as_ref().iter().enumerate() {
        for (r, v) in dx.iter_mut().enumerate() {
            *v += cols[6 * c + r] * e;
        }
    }
    let p = target.translation.vector - Vector3::new(dx[0], dx[1], dx[2]);
    let rot =
        UnitQuaternion::from_scaled_axis(-Vector3::new(dx[3], dx[4], dx[5])) * target.rotation;
    let cmd = Isometry3::from_parts(Translation3::from(p), rot);
    nominal::<R>(&cmd, Some(&q0))
}
