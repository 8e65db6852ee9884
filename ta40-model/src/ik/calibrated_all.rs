//! Every solution of the calibrated arm, by continuation from the nominal family's analytic
//! solutions ([`CalibratedIk::solve_all`]).
//!
//! # The continuation
//! `H(q, t) = T(q, t·ε) ⊖ X = 0` joins the nominal arm (t = 0, solved in closed form by the
//! family's solver, without joint limits) to the calibrated one (t = 1). Each nominal solution
//! `q₀` is followed in t with step control: from `(q, t)` the corrector runs Newton on the chain
//! `T(·, t′·ε)`, `t′ = t + h`, starting at `q` (the zero-order predictor; its first step is the
//! Euler step along the path). A step is accepted when
//! * the first Newton step is at most `r = sep/4 − moved` (max-abs, rad), where `sep` is the
//!   distance from `q₀` to the nearest other nominal solution and `moved` what the path has
//!   moved so far, and
//! * every later step is at most half the one before (contraction θ ≤ ½);
//!
//! otherwise h is halved (at most [`HALVINGS`] times). With θ ≤ ½ the Newton iterates stay
//! within `2·|Δq₀| ≤ sep/2` of the predictor and converge to the unique solution of that ball
//! (the affine-covariant Newton–Mysovskikh argument, Deuflhard 2004, Thm 2.2); since every
//! path stays within a quarter of its separation from its start, no two paths can reach the
//! same solution or swap. The certificate ([`Certificate::Tracked`]) records the steps, the
//! separation and the largest contraction. Typically one step (h = 1) and three Newton
//! iterations suffice: calibrated errors move the solutions by milliradians.
//!
//! # When two branches meet (the documented fallback)
//! Near a singularity of the nominal arm two solutions are close (`sep` small) or complex:
//! * a path whose budget `sep/4` is exhausted, or whose steps keep failing, is finished by
//!   damped Newton directly on the calibrated chain and marked [`Fallback::BranchesMeet`];
//! * a pair of branches out of the nominal arm's reach that the errors bring into reach (a
//!   fold of the nominal arm: the stretched or folded elbow) has no nominal solution to start
//!   from. Its starts are near misses — the family's solver with its tolerance raised
//!   ([`AnalyticIk::ik_starts`], clamped where the solver clamps), whose mirror image
//!   `2·q_c − q` through the solution `q` found from it is tried for the pair's other member
//!   ([`Fallback::Mirror`]) — and the nominal solutions of the target moved radially about the
//!   base by `±s` (s = slack / reach, a few per cent: the wrist centre comes back inside the
//!   elbow's outer or inner boundary, where the pair exists), each finished by damped Newton
//!   on the calibrated chain at the true target ([`Fallback::NearMiss`]) unless it lies within
//!   `2s` of a solution already found;
//! * near an aligned wrist (or any singularity of the calibrated arm: `σ_min/σ_max` of its
//!   reach-scaled Jacobian below 1e-2) the errors turn the wrist's joints far (≈ ε / sin θ5),
//!   so from such a solution steps along the Jacobian's null direction are finished too
//!   ([`Fallback::Singular`]).
//!
//! Uncertified solutions are still exact (the same FK(IK) check); what is not certified is
//! the one-to-one map to the nominal branches. Duplicates are removed (1e-6 rad), certified
//! solutions first.
//!
//! # Branch identity
//! [`Branch`]: the signs of three triple products on the *nominal* arm's frames at the
//! solution — shoulder `(w − o₀)·(z₀ × z₁)` (the wrist point in front of or behind the plane of
//! axes 1 and 2), elbow `z₁·((o₂ − o₁) × (w − o₂))` (the turn of shoulder–elbow–wrist about axis
//! 2), wrist `z₃·(z₄ × z₅)` (the sign of the wrist's determinant), with `w` the origin of DH
//! frame 5 (the wrist centre of a spherical wrist; the meeting point of axes 5, 6 on the UR
//! type). They are the shoulder / elbow / wrist flags of the Pieper and UR-type families, each
//! zero on its singular surface; the same function labels nominal solutions
//! ([`branch_of`]), so a controller keeps its configuration across the calibration.

use super::calibrated::{rigid_residual, solve6, CalibratedChain, CalibratedIk};
use super::numerical::IkOptions;
use super::pieper::Rigid;
use super::solutions::{wrap_into_limits, MAX_SOLUTIONS};
use super::AnalyticIk;
use crate::{ErrorModel, FixedVector, JointKind, Robot};
use core::f64::consts::{PI, TAU};
use nalgebra::{Isometry3, Matrix6, Vector3};

/// Most step halvings of a path (smallest step 2⁻⁶).
pub const HALVINGS: u32 = 6;
/// Newton iterations per corrector.
const CORRECTOR_ITERATIONS: usize = 8;
/// Solutions closer than this (max-abs, rad, modulo 2π) are one.
const DUPLICATE: f64 = 1e-6;
/// `σ_min / σ_max` of the reach-scaled Jacobian below which a solution gets
/// [`CalibratedIk::singular_starts`].
const SINGULAR: f64 = 1e-2;
/// Steps below this (rad) are rounding: the contraction test ignores them.
const ROUNDING_STEP: f64 = 1e-11;

/// The signs (−1, 0, +1) of the shoulder, elbow and wrist triple products (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Branch {
    /// Wrist point in front of (+1) or behind (−1) the plane of axes 1 and 2.
    pub shoulder: i8,
    /// Turn of shoulder–elbow–wrist about axis 2.
    pub elbow: i8,
    /// Sign of the wrist's determinant `z₃·(z₄ × z₅)`.
    pub wrist: i8,
}

impl Branch {
    /// From three characters `+`, `-` or `0` (shoulder, elbow, wrist), e.g. `"+-+"`.
    pub fn parse(s: &str) -> Option<Branch> {
        let v: Vec<i8> = s
            .chars()
            .map(|c| match c {
                '+' => Some(1),
                '-' => Some(-1),
                '0' => Some(0),
                _ => None,
            })
            .collect::<Option<_>>()?;
        match v[..] {
            [shoulder, elbow, wrist] => Some(Branch {
                shoulder,
                elbow,
                wrist,
            }),
            _ => None,
        }
    }
}

impl core::fmt::Display for Branch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        for v in [self.shoulder, self.elbow, self.wrist] {
            f.write_str(match v {
                1 => "+",
                -1 => "-",
                _ => "0",
            })?;
        }
        Ok(())
    }
}

/// Why a solution is not certified as the continuation of one nominal branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fallback {
    /// Its nominal solution had another one within four times the distance the path moved,
    /// or the step control gave up: finished by damped Newton on the calibrated chain.
    BranchesMeet,
    /// Found from a near miss of the nominal solver (a branch pair out of nominal reach).
    NearMiss,
    /// The mirror image, through a near miss, of a solution found from it.
    Mirror,
    /// Found from a solution near a singularity of the calibrated arm, moved along the
    /// Jacobian's null direction.
    Singular,
}

/// How a solution was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Certificate {
    /// Continued from the nominal solution with every step accepted (module docs).
    Tracked {
        /// Accepted steps in t.
        steps: u32,
        /// Distance (max-abs, rad) from its nominal solution to the nearest other one.
        separation: f64,
        /// Largest Newton contraction ratio met.
        contraction: f64,
    },
    /// Not certified (still exact on the calibrated chain).
    Uncertified(Fallback),
}

/// One solution of the calibrated arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibratedSolution<J> {
    /// Joint values (within the limits).
    pub q: J,
    /// Its branch flags on the nominal arm's frames.
    pub branch: Branch,
    /// How it was found.
    pub certificate: Certificate,
    /// `|Δp|` on the calibrated chain (m).
    pub position_residual: f64,
    /// `|δφ|` on the calibrated chain (rad).
    pub orientation_residual: f64,
}

/// Up to [`MAX_SOLUTIONS`] solutions of the calibrated arm, without heap allocation; derefs to
/// a slice.
#[derive(Debug, Clone, Copy)]
pub struct CalibratedSolutions<J: FixedVector> {
    items: [CalibratedSolution<J>; MAX_SOLUTIONS],
    len: usize,
}

impl<J: FixedVector> core::ops::Deref for CalibratedSolutions<J> {
    type Target = [CalibratedSolution<J>];
    fn deref(&self) -> &Self::Target {
        &self.items[..self.len]
    }
}

impl<J: FixedVector> CalibratedSolutions<J> {
    fn new() -> Self {
        let empty = CalibratedSolution {
            q: J::zeros(),
            branch: Branch {
                shoulder: 0,
                elbow: 0,
                wrist: 0,
            },
            certificate: Certificate::Uncertified(Fallback::BranchesMeet),
            position_residual: 0.0,
            orientation_residual: 0.0,
        };
        CalibratedSolutions {
            items: [empty; MAX_SOLUTIONS],
            len: 0,
        }
    }

    /// The solution nearest to `seed` (Euclidean joint distance), if any.
    pub fn nearest(&self, seed: &J) -> Option<&CalibratedSolution<J>> {
        let d = |q: &J| -> f64 {
            q.as_ref()
                .iter()
                .zip(seed.as_ref())
                .map(|(a, b)| (a - b) * (a - b))
                .sum()
        };
        self.iter().min_by(|a, b| d(&a.q).total_cmp(&d(&b.q)))
    }

    /// The solutions on `branch`.
    pub fn on_branch(&self, branch: Branch) -> impl Iterator<Item = &CalibratedSolution<J>> {
        self.iter().filter(move |s| s.branch == branch)
    }
}

/// Max-abs joint distance, revolute joints modulo 2π.
fn distance(a: &[f64], b: &[f64], kinds: &[crate::JointSpec]) -> f64 {
    a.iter()
        .zip(b)
        .zip(kinds)
        .map(|((x, y), j)| match j.kind {
            JointKind::Revolute => ((x - y + PI).rem_euclid(TAU) - PI).abs(),
            JointKind::Prismatic => (x - y).abs(),
        })
        .fold(0.0, f64::max)
}

fn sign(v: f64, tol: f64) -> i8 {
    if v > tol {
        1
    } else if v < -tol {
        -1
    } else {
        0
    }
}

/// The branch flags of `q` on the nominal arm `R` (module docs); zero within 1e-9·reach² of a
/// singular surface. For an arm with fewer than six DH rows all flags are 0.
pub fn branch_of<R: Robot>(q: &R::Joints, reach: f64) -> Branch {
    let frames = R::frames(q);
    let f = frames.as_ref();
    if f.len() < 7 {
        return Branch {
            shoulder: 0,
            elbow: 0,
            wrist: 0,
        };
    }
    let z = |i: usize| f[i].rotation * Vector3::z();
    let o = |i: usize| f[i].translation.vector;
    let w = o(5);
    let tol = 1e-9 * reach * reach;
    Branch {
        shoulder: sign((w - o(0)).dot(&z(0).cross(&z(1))), tol),
        elbow: sign(z(1).dot(&(o(2) - o(1)).cross(&(w - o(2)))), tol),
        wrist: sign(z(3).dot(&z(4).cross(&z(5))), 1e-9),
    }
}

/// The result of one corrector: the converged joints and the largest contraction ratio.
struct Corrected {
    q: [f64; 12],
    contraction: f64,
}

impl<R: ErrorModel + AnalyticIk> CalibratedIk<R> {
    /// Every solution of the calibrated arm for the world tool pose `target`, within the joint
    /// limits, each with FK(IK) on the calibrated chain within 1e-11 m per metre of reach and
    /// 1e-11 rad, with its branch flags and certificate (module docs), nearest to `seed` first
    /// when one is given. Empty for an arm without an analytic solver
    /// ([`AnalyticIk::HAS_ANALYTIC_IK`] false) and for an unreachable target.
    pub fn solve_all(
        &self,
        target: &Isometry3<f64>,
        seed: Option<&R::Joints>,
    ) -> CalibratedSolutions<R::Joints> {
        let mut out = CalibratedSolutions::new();
        if R::DOF != 6 {
            return out;
        }
        let Some(starts) = R::ik_starts(target, self.slack) else {
            return out;
        };
        let n = R::DOF;
        let tgt = Rigid::from_isometry(target);
        let nominal_tol = 1e-9 * self.reach;
        // Exact nominal solutions first (they get certificates), near misses after.
        let mut exact = [false; MAX_SOLUTIONS];
        for (i, s) in starts.iter().enumerate() {
            let (tool, _) = self.nominal.tool_and_jacobian(s.as_ref());
            let e = rigid_residual(&tgt, &tool);
            exact[i] = norm3(&e[..3]) <= nominal_tol && norm3(&e[3..]) <= nominal_tol / self.reach;
        }
        let joints = R::joints();
        let mut found: [([f64; 12], Certificate); 2 * MAX_SOLUTIONS] =
            [([0.0; 12], Certificate::Uncertified(Fallback::Mirror)); 2 * MAX_SOLUTIONS];
        let mut nf = 0;
        for (i, s) in starts.iter().enumerate().filter(|(i, _)| exact[*i]) {
            let sep = starts
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i && exact[*j])
                .map(|(_, o)| distance(s.as_ref(), o.as_ref(), joints))
                .fold(f64::INFINITY, f64::min);
            let mut q0 = [0.0; 12];
            q0[..n].copy_from_slice(s.as_ref());
            let r = match self.track(&q0, target, sep) {
                Some(r) => Some(r),
                None => self
                    .finish(&q0, target)
                    .map(|q| (q, Certificate::Uncertified(Fallback::BranchesMeet))),
            };
            if let Some(r) = r {
                found[nf] = r;
                nf += 1;
            }
        }
        for (_, s) in starts.iter().enumerate().filter(|(i, _)| !exact[*i]) {
            let mut qc = [0.0; 12];
            qc[..n].copy_from_slice(s.as_ref());
            let Some(qa) = self.finish(&qc, target) else {
                continue;
            };
            found[nf] = (qa, Certificate::Uncertified(Fallback::NearMiss));
            nf += 1;
            let mut qm = [0.0; 12];
            for ((m, c), a) in qm.iter_mut().zip(&qc).zip(&qa).take(n) {
                *m = 2.0 * c - a;
            }
            if let Some(qb) = self.finish(&qm, target) {
                found[nf] = (qb, Certificate::Uncertified(Fallback::Mirror));
                nf += 1;
            }
        }
        nf = self.fold_starts(target, &mut found, nf);
        nf = self.singular_starts(target, &mut found, nf);
        for (q, cert) in &found[..nf] {
            self.push(&mut out, q, *cert, target, seed);
        }
        if let Some(s) = seed {
            let d = |q: &R::Joints| -> f64 {
                q.as_ref()
                    .iter()
                    .zip(s.as_ref())
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum()
            };
            out.items[..out.len].sort_by(|a, b| d(&a.q).total_cmp(&d(&b.q)));
        }
        out
    }

    /// Starts for a pair of branches the nominal arm does not reach at `target` and the
    /// calibrated one does (a fold of the nominal arm moved by the errors; module docs): the
    /// nominal solutions of the target moved radially about the base by `±s`, `s` = slack /
    /// reach (so a wrist centre just beyond the elbow's outer or inner boundary comes back
    /// inside), each finished on the calibrated chain at `target` unless it lies within `2s` rad
    /// of a solution already found. Returns the new count.
    fn fold_starts(
        &self,
        target: &Isometry3<f64>,
        found: &mut [([f64; 12], Certificate); 2 * MAX_SOLUTIONS],
        mut nf: usize,
    ) -> usize {
        let n = R::DOF;
        let s = self.slack / self.reach;
        let o = R::base().translation.vector;
        let joints = R::joints();
        for f in [1.0 - s, 1.0 + s] {
            let mut x = *target;
            x.translation.vector = o + (x.translation.vector - o) * f;
            let Some(starts) = R::ik_starts(&x, self.slack) else {
                continue;
            };
            for st in starts.iter() {
                let near = found[..nf]
                    .iter()
                    .any(|(q, _)| distance(&q[..n], st.as_ref(), joints) <= 2.0 * s);
                if near || nf == found.len() {
                    continue;
                }
                let mut q0 = [0.0; 12];
                q0[..n].copy_from_slice(st.as_ref());
                if let Some(q) = self.finish(&q0, target) {
                    let dup = found[..nf]
                        .iter()
                        .any(|(p, _)| distance(&p[..n], &q[..n], joints) <= DUPLICATE);
                    if !dup {
                        found[nf] = (q, Certificate::Uncertified(Fallback::NearMiss));
                        nf += 1;
                    }
                }
            }
        }
        nf
    }

    /// Starts near a singularity of the calibrated arm: from each solution found whose
    /// Jacobian (lengths divided by the reach) has `σ_min < SINGULAR·σ_max`, steps of 0.5, 1, 2
    /// and π rad (max-abs) both ways along its right singular vector of `σ_min`, each finished
    /// on the calibrated chain ([`Fallback::Singular`]). Near an aligned wrist the errors turn
    /// the wrist's joints far from the nominal solution (by about ε / sin θ5), so the other
    /// member of the pair lies along that direction.
    fn singular_starts(
        &self,
        target: &Isometry3<f64>,
        found: &mut [([f64; 12], Certificate); 2 * MAX_SOLUTIONS],
        mut nf: usize,
    ) -> usize {
        let n = R::DOF;
        let joints = R::joints();
        // Only the solutions found before this step get null-direction starts.
        let originals = nf;
        for i in 0..originals {
            let q = found[i].0;
            let (_, jac) = self.chain.tool_and_jacobian(&q[..n]);
            let m = Matrix6::from_fn(|r, c| {
                let v = jac.cols[c][r];
                if r < 3 {
                    v / self.reach
                } else {
                    v
                }
            });
            let svd = m.svd(false, true);
            let Some(vt) = svd.v_t else { continue };
            let (imin, smin) = svd.singular_values.argmin();
            if smin > SINGULAR * svd.singular_values.max() {
                continue;
            }
            let v = vt.row(imin);
            let vmax = v.amax();
            for a in [0.5, 1.0, 2.0, PI, -0.5, -1.0, -2.0] {
                if nf == found.len() {
                    return nf;
                }
                let mut q0 = q;
                for (x, vk) in q0.iter_mut().zip(v.iter()).take(n) {
                    *x += a * vk / vmax;
                }
                let Some(qn) = self.finish(&q0, target) else {
                    continue;
                };
                let dup = found[..nf]
                    .iter()
                    .any(|(p, _)| distance(&p[..n], &qn[..n], joints) <= DUPLICATE);
                if !dup {
                    found[nf] = (qn, Certificate::Uncertified(Fallback::Singular));
                    nf += 1;
                }
            }
        }
        nf
    }

    /// Wraps `q` into the limits (preferring the seed's turn), labels it and appends it unless
    /// it duplicates a solution already there or leaves the limits.
    fn push(
        &self,
        out: &mut CalibratedSolutions<R::Joints>,
        q: &[f64; 12],
        certificate: Certificate,
        target: &Isometry3<f64>,
        seed: Option<&R::Joints>,
    ) {
        let joints = R::joints();
        let mut w = R::Joints::zeros();
        for (i, (v, j)) in w.as_mut().iter_mut().zip(joints).enumerate() {
            match wrap_into_limits(j, q[i], seed.map(|s| s.as_ref()[i])) {
                Some(x) => *v = x,
                None => return,
            }
        }
        let dup = out
            .iter()
            .any(|s| distance(s.q.as_ref(), w.as_ref(), joints) <= DUPLICATE);
        if dup || out.len == MAX_SOLUTIONS {
            return;
        }
        let (tool, _) = self.chain.tool_and_jacobian(w.as_ref());
        let e = rigid_residual(&Rigid::from_isometry(target), &tool);
        out.items[out.len] = CalibratedSolution {
            q: w,
            branch: branch_of::<R>(&w, self.reach),
            certificate,
            position_residual: norm3(&e[..3]),
            orientation_residual: norm3(&e[3..]),
        };
        out.len += 1;
    }

    /// The path from the nominal solution `q0` (t = 0) to t = 1 with step control (module
    /// docs); `None` when the step control gives up or the path's budget `sep/4` runs out.
    fn track(
        &self,
        q0: &[f64; 12],
        target: &Isometry3<f64>,
        sep: f64,
    ) -> Option<([f64; 12], Certificate)> {
        let (mut t, mut h, mut q) = (0.0f64, 1.0f64, *q0);
        let (mut steps, mut halvings, mut worst) = (0u32, 0u32, 0.0f64);
        let budget = 0.25 * sep;
        while t < 1.0 {
            let t1 = if t + h >= 1.0 - 1e-12 { 1.0 } else { t + h };
            let moved = distance(&q[..R::DOF], &q0[..R::DOF], R::joints());
            let corrected = if t1 == 1.0 {
                self.corrector(&self.chain, &q, target, budget - moved, true)
            } else {
                let chain = self.chain_at(t1)?;
                self.corrector(&chain, &q, target, budget - moved, false)
            };
            match corrected {
                Some(c) => {
                    q = c.q;
                    t = t1;
                    steps += 1;
                    worst = worst.max(c.contraction);
                    h = (2.0 * h).min(1.0 - t);
                }
                None if halvings < HALVINGS => {
                    halvings += 1;
                    h *= 0.5;
                }
                None => return None,
            }
        }
        Some((
            q,
            Certificate::Tracked {
                steps,
                separation: sep,
                contraction: worst,
            },
        ))
    }

    /// The calibrated chain at `t·ε`.
    fn chain_at(&self, t: f64) -> Option<CalibratedChain<R>> {
        let mut e = self.eps;
        for v in e.as_mut() {
            *v *= t;
        }
        CalibratedChain::new(&e).ok()
    }

    /// Newton on `chain` from `q` (module docs): `None` when the first step exceeds `radius`,
    /// a later one is more than half the one before, or it does not converge. `last`: the
    /// final tolerance (1e-11 per metre of reach), else 1e-8 (an intermediate point of the
    /// path only needs to lie in the next corrector's basin).
    fn corrector(
        &self,
        chain: &CalibratedChain<R>,
        q: &[f64; 12],
        target: &Isometry3<f64>,
        radius: f64,
        last: bool,
    ) -> Option<Corrected> {
        let tgt = Rigid::from_isometry(target);
        let tol = if last { 1e-11 } else { 1e-8 };
        let (tol_p, tol_o) = (tol * self.reach, tol);
        let n = R::DOF;
        let (mut q, mut prev, mut worst) = (*q, f64::INFINITY, 0.0f64);
        for it in 0..=CORRECTOR_ITERATIONS {
            let (tool, jac) = chain.tool_and_jacobian(&q[..n]);
            let e = rigid_residual(&tgt, &tool);
            if norm3(&e[..3]) <= tol_p && norm3(&e[3..]) <= tol_o {
                return Some(Corrected {
                    q,
                    contraction: worst,
                });
            }
            if it == CORRECTOR_ITERATIONS || n != 6 {
                return None;
            }
            let dq = solve6(&jac, &e)?;
            let step = dq.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if !step.is_finite() || (it == 0 && step > radius) {
                return None;
            }
            if it > 0 && step > ROUNDING_STEP {
                let theta = step / prev;
                if theta > 0.5 {
                    return None;
                }
                worst = worst.max(theta);
            }
            prev = step;
            for (v, d) in q.iter_mut().zip(dq) {
                *v += d;
            }
        }
        None
    }

    /// Damped Newton on the calibrated chain from `q` (the fallback), without joint limits.
    fn finish(&self, q: &[f64; 12], target: &Isometry3<f64>) -> Option<[f64; 12]> {
        let mut j = R::Joints::zeros();
        j.as_mut().copy_from_slice(&q[..R::DOF]);
        let opts = IkOptions {
            position_tolerance: 1e-11 * self.reach,
            max_iterations: 30,
            ..self.newton
        };
        let s = self
            .chain
            .newton(&super::FREE_JOINTS_6, target, &j, &opts)?;
        let mut o = [0.0; 12];
        o[..R::DOF].copy_from_slice(s.q.as_ref());
        Some(o)
    }
}

fn norm3(v: &[f64]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
