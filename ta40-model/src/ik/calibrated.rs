//! Calibrated IK and error compensation (source Fig. 6): joint commands with which the arm
//! *with* errors ε (the identified real arm) reaches a target.
//!
//! [`CalibratedChain`] evaluates `T(q, ε) = B·E_0·A_1·E_1⋯A_n·E_n·T_tool` (Eq. 2.4.3, the same
//! exact `E_i` as the generated `fk_with_errors`, see [`crate::error_transform()`]) together with
//! the *geometric Jacobian of the errored chain*: joint i turns or slides about the z axis of the
//! errored frame i−1 (`B·E_0·A_1⋯A_{i−1}·E_{i−1}`), the same frames `error_jacobian_at` is built
//! on. [`CalibratedIk`] starts from the nominal analytic IK (or numerical IK when the arm has no
//! analytic solver) and takes damped Newton steps on that chain; [`first_order_command`] is the
//! source's first-order scheme: command the nominal IK of `X_d − J_e ε`.
//!
//! With identified independent errors `ε*`, pass `R::expand_pose(&ε*)` (or
//! `expand_position`): the expanded vector gives the same end-effector errors to first order.

// Matrix code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

use super::jacobian::{Jacobian, MAX_DOF};
use super::numerical::{
    cholesky_solve, project, solve, solve_with, IkError, IkOptions, IkSolution, IkTarget,
};
use super::pieper::Rigid;
use super::AnalyticIk;
use crate::{
    error_transform, ErrorComponent, ErrorId, ErrorModel, FixedMatrix, FixedVector, JointKind,
};
use core::marker::PhantomData;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

#[derive(Debug, Clone, Copy)]
struct Link {
    kind: JointKind,
    theta0: f64,
    /// `Tz(d⁰)·Tx(a)·Rx(α)·K_i·E_i` (d⁰ = d for a revolute joint; `K_i` = [`crate::DhRow::post`]).
    tail: Rigid,
}

/// The chain of `R` with fixed errors ε, precomputed: each joint costs a rotation about (or a
/// slide along) z and one constant rigid product.
#[derive(Debug, Clone, Copy)]
pub struct CalibratedChain<R: ErrorModel> {
    start: Rigid,
    links: [Link; MAX_DOF],
    /// DH rows.
    n: usize,
    /// Per row: the q index, multiplier and offset of its value ([`crate::RowJoint`]; `(i, 1, 0)`
    /// without `<mimic>` joints).
    src: [(usize, f64, f64); MAX_DOF],
    /// Independent joints (the Jacobian's columns).
    dof: usize,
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

/// `J x = e` for a 6×6 Jacobian by Gaussian elimination with partial pivoting; `None` when a
/// pivot is below 1e-9 of the largest column entry (near-singular: use damped least squares).
pub(super) fn solve6(j: &Jacobian, e: &[f64; 6]) -> Option<[f64; 6]> {
    // Row-major augmented matrix.
    let mut a = [[0.0f64; 7]; 6];
    let mut scale = 0.0f64;
    for r in 0..6 {
        for c in 0..6 {
            a[r][c] = j.cols[c][r];
            scale = scale.max(a[r][c].abs());
        }
        a[r][6] = e[r];
    }
    for c in 0..6 {
        let mut p = c;
        for r in c + 1..6 {
            if a[r][c].abs() > a[p][c].abs() {
                p = r;
            }
        }
        if a[p][c].abs() <= 1e-9 * scale {
            return None;
        }
        a.swap(c, p);
        let inv = 1.0 / a[c][c];
        for r in c + 1..6 {
            let f = a[r][c] * inv;
            if f != 0.0 {
                for k in c..7 {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
    }
    let mut x = [0.0; 6];
    for r in (0..6).rev() {
        let mut v = a[r][6];
        for k in r + 1..6 {
            v -= a[r][k] * x[k];
        }
        x[r] = v / a[r][r];
    }
    Some(x)
}

/// `[Δp; δφ]` from `actual` to `target` on rotation matrices: `δφ = log(R_t·R_aᵀ)`.
#[inline]
pub(super) fn rigid_residual(t: &Rigid, a: &Rigid) -> [f64; 6] {
    // E = R_t · R_aᵀ.
    let mut e = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            e[i][j] = t.r[i][0] * a.r[j][0] + t.r[i][1] * a.r[j][1] + t.r[i][2] * a.r[j][2];
        }
    }
    let v = [
        0.5 * (e[2][1] - e[1][2]),
        0.5 * (e[0][2] - e[2][0]),
        0.5 * (e[1][0] - e[0][1]),
    ];
    let sn = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let cs = 0.5 * (e[0][0] + e[1][1] + e[2][2] - 1.0);
    let k = if sn < 1e-300 {
        1.0
    } else {
        libm::atan2(sn, cs) / sn
    };
    [
        t.p[0] - a.p[0],
        t.p[1] - a.p[1],
        t.p[2] - a.p[2],
        k * v[0],
        k * v[1],
        k * v[2],
    ]
}

impl<R: ErrorModel> CalibratedChain<R> {
    /// The chain with the full error vector `eps` (layout of `R::error_ids()`).
    ///
    /// Errors with [`IkError::TooManyJoints`] for an arm with more than [`MAX_DOF`] joints.
    pub fn new(eps: &R::Errors) -> Result<Self, IkError<R::Joints>> {
        let e = eps.as_ref();
        let n = R::DH_ROWS;
        if n > MAX_DOF {
            return Err(IkError::TooManyJoints(n));
        }
        let mut src = [(0, 1.0, 0.0); MAX_DOF];
        for (i, r) in R::row_joints().iter().enumerate() {
            src[i] = (r.joint, r.multiplier, r.offset);
        }
        let frame_err = |k: usize| -> Option<Rigid> {
            let first = ErrorId::new(k as u16, ErrorComponent::X).index(R::BASE_ERRORS)?;
            let v: &[f64; 6] = e.get(first..first + 6)?.try_into().ok()?;
            Some(rigid(&error_transform(v)))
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
            if let Some(k) = &row.post {
                tail = tail.then(&rigid(k));
            }
            if let Some(ei) = frame_err(i + 1) {
                tail = tail.then(&ei);
            }
            links[i] = Link {
                kind: row.kind,
                theta0: row.theta,
                tail,
            };
        }
        Ok(CalibratedChain {
            start,
            links,
            n,
            src,
            dof: R::DOF,
            tool: rigid(&R::tool()),
            _r: PhantomData,
        })
    }

    /// `T · Rz(θ)` in place, from cos θ and sin θ.
    #[inline(always)]
    fn rot_z(t: &mut Rigid, (c, s): (f64, f64)) {
        for row in &mut t.r {
            let (x, y) = (row[0], row[1]);
            row[0] = c * x + s * y;
            row[1] = -s * x + c * y;
        }
    }

    /// Row i's joint value from the independent `q` (`q[i]` without coupled rows).
    #[inline(always)]
    fn value(&self, q: &[f64], i: usize) -> f64 {
        let (j, m, o) = self.src[i];
        m * q[j] + o
    }

    /// (cos, sin) of each row's rotation about z: `q_i + θ⁰_i` (revolute) or `θ⁰_i`.
    #[inline(always)]
    pub(super) fn angles(&self, q: &[f64]) -> [(f64, f64); MAX_DOF] {
        let mut cs = [(1.0, 0.0); MAX_DOF];
        for (i, l) in self.links[..self.n].iter().enumerate() {
            let a = match l.kind {
                JointKind::Revolute => self.value(q, i) + l.theta0,
                JointKind::Prismatic => l.theta0,
            };
            let (s, c) = a.sin_cos();
            cs[i] = (c, s);
        }
        cs
    }

    /// Walks the chain; `f(i, frame before joint i's motion)` sees joint i's axis frame.
    #[inline(always)]
    fn walk(&self, q: &[f64], f: impl FnMut(usize, &Rigid)) -> Rigid {
        self.walk_cs(q, &self.angles(q), f)
    }

    /// [`Self::walk`] with the joints' (cos, sin) given.
    #[inline(always)]
    fn walk_cs(
        &self,
        q: &[f64],
        cs: &[(f64, f64); MAX_DOF],
        mut f: impl FnMut(usize, &Rigid),
    ) -> Rigid {
        let mut t = self.start;
        for (i, l) in self.links[..self.n].iter().enumerate() {
            f(i, &t);
            Self::rot_z(&mut t, cs[i]);
            match l.kind {
                // θ was applied by rot_z (from `cs`).
                JointKind::Revolute => {}
                JointKind::Prismatic => {
                    let z = [t.r[0][2], t.r[1][2], t.r[2][2]];
                    for (pk, zk) in t.p.iter_mut().zip(z) {
                        *pk += self.value(q, i) * zk;
                    }
                }
            }
            t = t.then(&l.tail);
        }
        t.then(&self.tool)
    }

    /// Tool frame and geometric Jacobian of the errored chain, as a [`Rigid`].
    pub(super) fn tool_and_jacobian(&self, q: &[f64]) -> (Rigid, Jacobian) {
        self.tool_and_jacobian_cs(q, &self.angles(q))
    }

    /// Tool frame alone, with the joints' (cos, sin) given.
    #[inline]
    pub(super) fn tool_cs(&self, q: &[f64], cs: &[(f64, f64); MAX_DOF]) -> Rigid {
        self.walk_cs(q, cs, |_, _| {})
    }

    /// Turns the joints' (cos, sin) `cs` from `before` to `after`: a short series for small
    /// steps (error below Δ⁶/720), `sin_cos` otherwise (Newton's later steps are small: the
    /// series saves the six `sin_cos` per iteration).
    #[inline]
    pub(super) fn turn(&self, cs: &mut [(f64, f64); MAX_DOF], before: &[f64], after: &[f64]) {
        for (i, l) in self.links[..self.n].iter().enumerate() {
            match l.kind {
                JointKind::Revolute => {}
                // θ is constant: its (cos, sin) never changes.
                JointKind::Prismatic => continue,
            }
            let d = self.value(after, i) - self.value(before, i);
            if d.abs() < 1e-3 {
                let d2 = d * d;
                let cd = 1.0 - d2 * (0.5 - d2 / 24.0);
                let sd = d * (1.0 - d2 * (1.0 / 6.0 - d2 / 120.0));
                let (c, s) = cs[i];
                cs[i] = (c * cd - s * sd, s * cd + c * sd);
            } else {
                let (s, c) = (self.value(after, i) + l.theta0).sin_cos();
                cs[i] = (c, s);
            }
        }
    }

    /// [`Self::tool_and_jacobian`] with the joints' (cos, sin) given.
    pub(super) fn tool_and_jacobian_cs(
        &self,
        q: &[f64],
        cs: &[(f64, f64); MAX_DOF],
    ) -> (Rigid, Jacobian) {
        let mut axes = [([0.0; 3], [0.0; 3]); MAX_DOF];
        let tool = self.walk_cs(q, cs, |i, t| {
            axes[i] = ([t.r[0][2], t.r[1][2], t.r[2][2]], t.p);
        });
        let p = Vector3::from(tool.p);
        let mut j = Jacobian::zeros(self.dof);
        for (i, (z, o)) in axes[..self.n].iter().enumerate() {
            // A coupled row moves with its leader: m × its column adds to the leader's.
            let col =
                self.links[i]
                    .kind
                    .jacobian_column(&Vector3::from(*z), &Vector3::from(*o), &p);
            let (k, m, _) = self.src[i];
            for (jr, c) in j.cols[k].iter_mut().zip(col) {
                *jr += m * c;
            }
        }
        (tool, j)
    }

    /// Tool pose of the errored arm, equal to `R::fk_with_errors(q, eps)`.
    pub fn fk(&self, q: &R::Joints) -> Isometry3<f64> {
        to_isometry(&self.walk(q.as_ref(), |_, _| {}))
    }

    /// Tool pose and geometric Jacobian of the errored chain.
    pub fn fk_and_jacobian(&self, q: &R::Joints) -> (Isometry3<f64>, Jacobian) {
        let (tool, j) = self.tool_and_jacobian(q.as_ref());
        (to_isometry(&tool), j)
    }

    /// Newton on the errored chain from `q`: `J Δq = e` by damped least squares with a tiny
    /// damping (1e-12 m²), steps limited to `opts.max_step`, joint limits projected. `None`
    /// when `opts` tolerances are not met within `opts.max_iterations`.
    pub fn newton(
        &self,
        joints: &[crate::JointSpec],
        target: &Isometry3<f64>,
        q: &R::Joints,
        opts: &IkOptions,
    ) -> Option<IkSolution<R::Joints>> {
        let tgt = Rigid::from_isometry(target);
        let mut q = *q;
        let mut cs = self.angles(q.as_ref());
        for it in 0..=opts.max_iterations {
            let (tool, jac) = self.tool_and_jacobian_cs(q.as_ref(), &cs);
            let e = rigid_residual(&tgt, &tool);
            let pr = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
            let or = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
            if pr <= opts.position_tolerance && or <= opts.orientation_tolerance {
                return Some(IkSolution {
                    q,
                    position_residual: pr,
                    orientation_residual: or,
                    iterations: it,
                    start: 0,
                });
            }
            if it == opts.max_iterations || !(pr.is_finite() && or.is_finite()) {
                return None;
            }
            let mut dq = [0.0; MAX_DOF];
            // Six joints and a well-conditioned J: solve J Δq = e directly; otherwise (or near a
            // singularity) damped least squares Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e.
            let square = if jac.n == 6 { solve6(&jac, &e) } else { None };
            if let Some(x) = square {
                dq[..6].copy_from_slice(&x);
            } else {
                let mut a = [[0.0f64; 6]; 6];
                for col in &jac.cols[..jac.n] {
                    for r in 0..6 {
                        for c in 0..=r {
                            a[r][c] += col[r] * col[c];
                        }
                    }
                }
                for r in 0..6 {
                    a[r][r] += 1e-12;
                    for c in 0..r {
                        a[c][r] = a[r][c];
                    }
                }
                let y = cholesky_solve(&mut a, &e, 6)?;
                for (i, col) in jac.cols[..jac.n].iter().enumerate() {
                    dq[i] = (0..6).map(|r| col[r] * y[r]).sum();
                }
            }
            let big = dq[..jac.n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let scale = if big > opts.max_step {
                opts.max_step / big
            } else {
                1.0
            };
            let before = q;
            for (i, v) in q.as_mut().iter_mut().enumerate() {
                *v += scale * dq[i];
            }
            q = project(joints, q);
            self.turn(&mut cs, before.as_ref(), q.as_ref());
        }
        None
    }
}

/// Calibrated IK for one error vector (build once, solve many targets).
#[derive(Debug, Clone, Copy)]
pub struct CalibratedIk<R: ErrorModel + AnalyticIk> {
    /// The errored chain the Newton steps run on.
    pub chain: CalibratedChain<R>,
    /// Newton settings on the errored chain (1e-11 m / 1e-11 rad, 12 iterations; the damping
    /// and restart fields are not used there).
    pub newton: IkOptions,
    /// Settings of the numerical fallback (no analytic start, or Newton did not converge).
    pub fallback: IkOptions,
    /// The nominal chain (ε = 0): where the continuation of [`Self::solve_all`] starts.
    pub(super) nominal: CalibratedChain<R>,
    /// The errors (the continuation scales them by t ∈ [0, 1]).
    pub(super) eps: R::Errors,
    /// The arm's reach ([`super::reach`]), the tolerances' length.
    pub(super) reach: f64,
    /// The tolerance of the nominal solver's near misses ([`AnalyticIk::ik_starts`]): twice
    /// the errors' largest effect on the tool, `Σ_k (|t_k| + reach·|r_k|)` over the frames'
    /// translations and rotations, at most 5 % of the reach.
    pub(super) slack: f64,
}

impl<R: ErrorModel + AnalyticIk> CalibratedIk<R> {
    /// Errors with [`IkError::TooManyJoints`] for an arm with more than [`MAX_DOF`] joints.
    pub fn new(eps: &R::Errors) -> Result<Self, IkError<R::Joints>> {
        let reach = super::reach::<R>();
        let e = eps.as_ref();
        let mut effect = 0.0;
        for k in 0..e.len() / 6 {
            let f = &e[6 * k..6 * k + 6];
            effect += f[..3].iter().map(|v| v * v).sum::<f64>().sqrt()
                + reach * f[3..].iter().map(|v| v * v).sum::<f64>().sqrt();
        }
        Ok(CalibratedIk {
            chain: CalibratedChain::new(eps)?,
            nominal: CalibratedChain::new(&R::Errors::zeros())?,
            eps: *eps,
            reach,
            slack: (2.0 * effect).min(0.05 * reach),
            newton: IkOptions {
                position_tolerance: 1e-11,
                orientation_tolerance: 1e-11,
                max_iterations: 12,
                restarts: 0,
                initial_damping: 1e-12,
                ..IkOptions::default()
            },
            fallback: IkOptions::default(),
        })
    }

    /// Joint values with which the errored arm reaches `target`: Newton on the errored chain from
    /// each nominal analytic solution in turn (nearest to `seed` first), else numerical IK on the
    /// errored chain from `seed`. An error reports the best residual.
    pub fn solve(
        &self,
        target: &Isometry3<f64>,
        seed: Option<&R::Joints>,
    ) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
        if let Some(starts) = R::ik_analytic(target, seed) {
            for s in starts.iter() {
                if let Some(sol) = self.chain.newton(R::joints(), target, s, &self.newton) {
                    return Ok(sol);
                }
            }
        }
        let t = IkTarget::Pose(*target);
        let eval = |q: &R::Joints| self.chain.fk_and_jacobian(q);
        solve_with(R::joints(), eval, &t, &self.fallback, seed)
    }
}

/// [`CalibratedIk::solve`] for a single target.
pub fn calibrated_ik<R: ErrorModel + AnalyticIk>(
    target: &Isometry3<f64>,
    eps: &R::Errors,
    seed: Option<&R::Joints>,
) -> Result<IkSolution<R::Joints>, IkError<R::Joints>> {
    CalibratedIk::<R>::new(eps)?.solve(target, seed)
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
