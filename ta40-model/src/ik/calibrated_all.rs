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
//! iterations suffice: calibrated errors move the solutions by milliradians. The corrector
//! factorises the reach-scaled 6×6 Jacobian with nalgebra's LU and reuses the factors while
//! they contract by 10× or more (chord steps, under the same contraction test), turns the
//! joints' sines and cosines by a series between iterations, and polishes a converged point
//! near a singularity with fresh Newton steps (`corrector.rs`).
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
//!   elbow's outer or inner boundary, where the pair exists): each solution already found
//!   claims its nearest moved start, and the unclaimed ones farther than `2s` from every
//!   solution are finished by damped Newton on the calibrated chain at the true target
//!   ([`Fallback::NearMiss`]);
//! * near an aligned wrist (or any singularity of the calibrated arm: `σ_min/σ_max` of its
//!   reach-scaled Jacobian below 1e-2) the errors turn the wrist's joints far (≈ ε / sin θ5),
//!   so from such a solution steps along the Jacobian's null direction are finished too
//!   ([`Fallback::Singular`]) — when a branch may have been lost: a path needed the damped
//!   fallback, two paths met, or a start was a near miss (with every path certified and
//!   distinct, each nominal branch has its calibrated solution).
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

use super::calibrated::{rigid_residual, CalibratedChain, CalibratedIk};
use super::corrector::{correct, norm3};
use super::numerical::IkOptions;
use super::pieper::Rigid;
use super::solutions::{wrap_into_limits, MAX_SOLUTIONS};
use super::{AnalyticIk, IkFamily};
use crate::{ErrorModel, FixedVector, JointKind, Robot};
use core::f64::consts::{PI, TAU};
use nalgebra::{Isometry3, Matrix6, Vector3};

/// Most step halvings of a path (smallest step 2⁻⁶).
pub const HALVINGS: u32 = 6;
/// Solutions closer than this (max-abs, rad, modulo 2π) are one.
const DUPLICATE: f64 = 1e-6;
/// `σ_min / σ_max` of the reach-scaled Jacobian below which a solution gets
/// [`CalibratedIk::singular_starts`].
const SINGULAR: f64 = 1e-2;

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
            JointKind::Revolute => {
                let d = (x - y).abs();
                if d <= PI {
                    d
                } else {
                    (d - TAU * (d / TAU).round()).abs()
                }
            }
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

/// A solution before it is wrapped into the limits: the joints, how they were found, and their
/// residual on the calibrated chain when the corrector already has it.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    q: [f64; 12],
    certificate: Certificate,
    residual: Option<[f64; 6]>,
    /// A lower bound on `σ_min/σ_max` of the reach-scaled Jacobian (0 when unknown).
    conditioning: f64,
}

impl Candidate {
    fn uncertified(q: [f64; 12], why: Fallback) -> Self {
        Candidate {
            q,
            certificate: Certificate::Uncertified(why),
            residual: None,
            conditioning: 0.0,
        }
    }
}

/// The candidates found so far (at most twice [`MAX_SOLUTIONS`]).
struct Found {
    items: [Candidate; 2 * MAX_SOLUTIONS],
    len: usize,
}

impl Found {
    fn new() -> Self {
        Found {
            items: [Candidate::uncertified([0.0; 12], Fallback::Mirror); 2 * MAX_SOLUTIONS],
            len: 0,
        }
    }

    fn full(&self) -> bool {
        self.len == self.items.len()
    }

    /// Appends `c` unless full or within [`DUPLICATE`] of a candidate already there; whether
    /// it was appended.
    fn add_unique(&mut self, c: Candidate, n: usize, joints: &[crate::JointSpec]) -> bool {
        let dup = self.items[..self.len]
            .iter()
            .any(|p| distance(&p.q[..n], &c.q[..n], joints) <= DUPLICATE);
        if dup || self.full() {
            return false;
        }
        self.items[self.len] = c;
        self.len += 1;
        true
    }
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
            let cs = self.nominal.angles(s.as_ref());
            let e = rigid_residual(&tgt, &self.nominal.tool_cs(s.as_ref(), &cs));
            exact[i] = norm3(&e[..3]) <= nominal_tol && norm3(&e[3..]) <= nominal_tol / self.reach;
        }
        let joints = R::joints();
        let mut found = Found::new();
        // A branch may be lost: a path that needed the fallback, or two that met.
        let mut lost = false;
        for (i, s) in starts.iter().enumerate().filter(|(i, _)| exact[*i]) {
            let sep = starts
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i && exact[*j])
                .map(|(_, o)| distance(s.as_ref(), o.as_ref(), joints))
                .fold(f64::INFINITY, f64::min);
            let mut q0 = [0.0; 12];
            q0[..n].copy_from_slice(s.as_ref());
            let c = match self.track(&q0, &tgt, sep) {
                Some(c) => Some(c),
                None => {
                    lost = true;
                    self.finish(&q0, target)
                        .map(|q| Candidate::uncertified(q, Fallback::BranchesMeet))
                }
            };
            if let Some(c) = c {
                lost |= !found.add_unique(c, n, joints);
            }
        }
        for (_, s) in starts.iter().enumerate().filter(|(i, _)| !exact[*i]) {
            // A near miss: a pair out of the nominal arm's reach, met at a singularity.
            lost = true;
            let mut qc = [0.0; 12];
            qc[..n].copy_from_slice(s.as_ref());
            let Some(qa) = self.finish(&qc, target) else {
                continue;
            };
            found.add_unique(Candidate::uncertified(qa, Fallback::NearMiss), n, joints);
            let mut qm = [0.0; 12];
            for ((m, c), a) in qm.iter_mut().zip(&qc).zip(&qa).take(n) {
                *m = 2.0 * c - a;
            }
            if let Some(qb) = self.finish(&qm, target) {
                found.add_unique(Candidate::uncertified(qb, Fallback::Mirror), n, joints);
            }
        }
        // A closed-form family has at most eight solutions: with eight found, no pair is
        // missing at a fold.
        let closed_form = matches!(
            R::IK_FAMILY,
            IkFamily::SphericalWristEnd | IkFamily::SphericalWristStart | IkFamily::ThreeParallelUr
        );
        if !(closed_form && found.len >= 8) {
            self.fold_starts(target, &mut found);
        }
        if lost {
            self.singular_starts(target, &mut found);
        }
        for c in &found.items[..found.len] {
            self.push(&mut out, c, &tgt, seed);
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
    /// inside). Each solution found so far claims its nearest moved start (they continue the
    /// branches already found); the unclaimed ones farther than `2s` rad from every solution
    /// found are finished on the calibrated chain at `target`.
    fn fold_starts(&self, target: &Isometry3<f64>, found: &mut Found) {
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
            let mut claimed = [false; MAX_SOLUTIONS];
            for c in &found.items[..found.len] {
                let nearest = starts
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !claimed[*k])
                    .map(|(k, st)| (k, distance(&c.q[..n], st.as_ref(), joints)))
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                if let Some((k, _)) = nearest {
                    claimed[k] = true;
                }
            }
            for (k, st) in starts.iter().enumerate() {
                if claimed[k] || found.full() {
                    continue;
                }
                let near = found.items[..found.len]
                    .iter()
                    .any(|c| distance(&c.q[..n], st.as_ref(), joints) <= 2.0 * s);
                if near {
                    continue;
                }
                let mut q0 = [0.0; 12];
                q0[..n].copy_from_slice(st.as_ref());
                if let Some(q) = self.finish(&q0, target) {
                    found.add_unique(Candidate::uncertified(q, Fallback::NearMiss), n, joints);
                }
            }
        }
    }

    /// Starts near a singularity of the calibrated arm, when a branch may have been lost (a
    /// path needed the fallback, two met, or a start was a near miss): from each solution found
    /// whose Jacobian (lengths
    /// divided by the reach) has `σ_min < SINGULAR·σ_max` (checked by the SVD where the
    /// determinant bound of the corrector does not exclude it), steps of 0.5, 1, 2
    /// and π rad (max-abs) both ways along its right singular vector of `σ_min`, each finished
    /// on the calibrated chain ([`Fallback::Singular`]). Near an aligned wrist the errors turn
    /// the wrist's joints far from the nominal solution (by about ε / sin θ5), so the other
    /// member of the pair lies along that direction.
    fn singular_starts(&self, target: &Isometry3<f64>, found: &mut Found) {
        let n = R::DOF;
        let joints = R::joints();
        // Only the solutions found before this step get null-direction starts.
        let originals = found.len;
        for i in 0..originals {
            if found.items[i].conditioning >= SINGULAR {
                continue;
            }
            let q = found.items[i].q;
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
                if found.full() {
                    return;
                }
                let mut q0 = q;
                for (x, vk) in q0.iter_mut().zip(v.iter()).take(n) {
                    *x += a * vk / vmax;
                }
                if let Some(qn) = self.finish(&q0, target) {
                    found.add_unique(Candidate::uncertified(qn, Fallback::Singular), n, joints);
                }
            }
        }
    }

    /// Wraps the candidate into the limits (preferring the seed's turn), labels it and appends
    /// it unless it duplicates a solution already there or leaves the limits.
    fn push(
        &self,
        out: &mut CalibratedSolutions<R::Joints>,
        c: &Candidate,
        target: &Rigid,
        seed: Option<&R::Joints>,
    ) {
        let joints = R::joints();
        let mut w = R::Joints::zeros();
        for (i, (v, j)) in w.as_mut().iter_mut().zip(joints).enumerate() {
            match wrap_into_limits(j, c.q[i], seed.map(|s| s.as_ref()[i])) {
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
        // The corrector's residual is the one at `c.q`; wrapping by whole turns changes the
        // chain's sines and cosines by rounding only.
        let e = c.residual.unwrap_or_else(|| {
            let (tool, _) = self.chain.tool_and_jacobian(w.as_ref());
            rigid_residual(target, &tool)
        });
        out.items[out.len] = CalibratedSolution {
            q: w,
            branch: branch_of::<R>(&w, self.reach),
            certificate: c.certificate,
            position_residual: norm3(&e[..3]),
            orientation_residual: norm3(&e[3..]),
        };
        out.len += 1;
    }

    /// The path from the nominal solution `q0` (t = 0) to t = 1 with step control (module
    /// docs); `None` when the step control gives up or the path's budget `sep/4` runs out.
    fn track(&self, q0: &[f64; 12], target: &Rigid, sep: f64) -> Option<Candidate> {
        let (mut t, mut h, mut q) = (0.0f64, 1.0f64, *q0);
        let (mut steps, mut halvings, mut worst) = (0u32, 0u32, 0.0f64);
        let budget = 0.25 * sep;
        loop {
            let t1 = if t + h >= 1.0 - 1e-12 { 1.0 } else { t + h };
            let moved = distance(&q[..R::DOF], &q0[..R::DOF], R::joints());
            // The final tolerance (1e-11 per metre of reach) at t = 1; an intermediate point
            // of the path only needs to lie in the next corrector's basin (1e-8).
            let corrected = if t1 == 1.0 {
                correct(&self.chain, &q, target, self.reach, budget - moved, 1e-11)
            } else {
                let chain = self.chain_at(t1)?;
                correct(&chain, &q, target, self.reach, budget - moved, 1e-8)
            };
            match corrected {
                Some(c) => {
                    q = c.q;
                    t = t1;
                    steps += 1;
                    worst = worst.max(c.contraction);
                    h = (2.0 * h).min(1.0 - t);
                    if t == 1.0 {
                        return Some(Candidate {
                            q,
                            certificate: Certificate::Tracked {
                                steps,
                                separation: sep,
                                contraction: worst,
                            },
                            residual: Some(c.residual),
                            conditioning: c.conditioning,
                        });
                    }
                }
                None if halvings < HALVINGS => {
                    halvings += 1;
                    h *= 0.5;
                }
                None => return None,
            }
        }
    }

    /// The calibrated chain at `t·ε`.
    fn chain_at(&self, t: f64) -> Option<CalibratedChain<R>> {
        let mut e = self.eps;
        for v in e.as_mut() {
            *v *= t;
        }
        CalibratedChain::new(&e).ok()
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
        // Polished like a tracked solution (converged already: no step-size limit).
        let tgt = Rigid::from_isometry(target);
        Some(correct(&self.chain, &o, &tgt, self.reach, f64::INFINITY, 1e-11).map_or(o, |c| c.q))
    }
}
