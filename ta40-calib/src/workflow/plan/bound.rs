//! The best accuracy any set of `N` poses chosen from the candidates can be predicted to give:
//! a certified lower bound on the test-pose criterion `trace(W_t M⁻¹)` of every exact design.
//!
//! An exact design of `N` candidates (repeats allowed) has information `M_N = N·M(w)` with
//! `M(w) = Σ_j w_j X_jᵀX_j` for the empirical weights `w` (`Σ w_j = 1`), so
//! `trace(W_t M_N⁻¹) = φ(w)/N` with `φ(w) = trace(W_t M(w)⁻¹)`, and no exact design does better
//! than `φ*/N`, `φ*` the minimum over all weights (the approximate, or continuous, design:
//! Kiefer 1974; Pukelsheim, *Optimal Design of Experiments*, 1993, ch. 5–7). `φ` is convex,
//! and its gradient towards candidate `j` gives `d_j(w) = trace(X_j M⁻¹W_tM⁻¹ X_jᵀ)` with
//! `Σ_j w_j d_j = φ(w)`; convexity applied to the scaled information `t·M(w)`, optimised over
//! `t`, gives for any weights
//!
//! `φ* ≥ φ(w)² / max_j d_j(w)` (the equivalence theorem's efficiency bound),
//!
//! so the bound holds whether or not the iteration below has converged; at the optimum
//! `max_j d_j = φ*` and the bound is tight. The weights are improved by the multiplicative
//! algorithm `w_j ← w_j·(d_j/φ)^½` renormalised (Fellman 1974; Torsney 1983; monotone for this
//! criterion: Yu 2010, *Ann. Statist.* 38(3)).
//!
//! The bound is what makes a planning goal checkable: if `√(φ*/N)` is above the accuracy that
//! some number of random poses reaches, no planner choosing `N` of these candidates can reach
//! it either (to the accuracy of the first-order prediction, which `plan::check` measures).

use super::criteria::TestWeights;
use super::rows::CandidateRows;
use crate::Error;
use nalgebra::DMatrix;

/// The continuous test-pose-optimal design over a candidate set, and its certified bound.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignBound {
    /// `φ(w)` of the final weights: a design that attains it exists (m², per unit total weight).
    pub achieved: f64,
    /// The certified lower bound `φ(w)²/max_j d_j(w)` on `φ*` (m²).
    pub lower: f64,
    /// Iterations run.
    pub iterations: usize,
    /// The final weights (sum 1), in candidate order.
    pub weights: Vec<f64>,
}

impl DesignBound {
    /// The best predicted RMS tool-position error (m) any `n` poses from the candidates can
    /// give: `√(lower/n)`.
    pub fn best_rms(&self, n: usize) -> f64 {
        (self.lower / n as f64).sqrt()
    }

    /// The relative gap `(achieved − lower)/achieved` (0 at the optimum).
    pub fn gap(&self) -> f64 {
        (self.achieved - self.lower) / self.achieved
    }
}

/// Runs the multiplicative algorithm from uniform weights until the certified gap is below
/// `tolerance` or `max_iterations` pass (the bound is valid at every iteration).
///
/// Errors: the test weights do not match the candidates' unknowns, or the candidates together
/// do not determine every unknown.
pub fn test_pose_bound(
    rows: &CandidateRows,
    test: &TestWeights,
    tolerance: f64,
    max_iterations: usize,
) -> Result<DesignBound, Error> {
    let (n, p, k) = (rows.len(), rows.params(), rows.rows());
    if test.matrix.nrows() != p || test.matrix.ncols() != p {
        return Err(Error::invalid(
            "test weights",
            format!(
                "{}×{} does not match the candidates' {p} unknowns",
                test.matrix.nrows(),
                test.matrix.ncols()
            ),
        ));
    }
    let mut w = vec![1.0 / n as f64; n];
    let mut d = vec![0.0; n];
    let mut best: Option<DesignBound> = None;
    for it in 1..=max_iterations {
        let m = weighted_information(rows, &w);
        let minv = m
            .cholesky()
            .ok_or_else(|| {
                Error::Numerical("the candidates do not determine every parameter".into())
            })?
            .inverse();
        let phi = minv.component_mul(&test.matrix).sum();
        // C = M⁻¹ W M⁻¹; d_j = Σ over X_j's k rows x ᵀC x.
        let c = &minv * &test.matrix * &minv;
        let mut dmax = 0.0f64;
        for (j, dj) in d.iter_mut().enumerate() {
            let xt = rows.view_t(j);
            let cx = &c * xt;
            *dj = (0..k).map(|r| xt.column(r).dot(&cx.column(r))).sum();
            dmax = dmax.max(*dj);
        }
        let lower = phi * phi / dmax;
        if best.as_ref().is_none_or(|b| lower > b.lower) {
            best = Some(DesignBound {
                achieved: phi,
                lower,
                iterations: it,
                weights: w.clone(),
            });
        }
        if (phi - lower) / phi <= tolerance {
            break;
        }
        let mut sum = 0.0;
        for (wj, dj) in w.iter_mut().zip(&d) {
            *wj *= (dj / phi).sqrt();
            sum += *wj;
        }
        w.iter_mut().for_each(|v| *v /= sum);
    }
    best.ok_or_else(|| Error::invalid("max_iterations", "must be at least 1"))
}

/// `M(w) = Σ_j w_j X_jᵀX_j`, skipping weights that no longer matter.
fn weighted_information(rows: &CandidateRows, w: &[f64]) -> DMatrix<f64> {
    let p = rows.params();
    let mut m = DMatrix::zeros(p, p);
    let wmax = w.iter().cloned().fold(0.0, f64::max);
    for (j, &wj) in w.iter().enumerate() {
        if wj > 1e-14 * wmax {
            let xt = rows.view_t(j);
            m.gemm(wj, &xt, &xt.transpose(), 1.0);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workflow::plan::criteria;
    use rand::RngExt;
    use ta40_model::{Measurement, Ta40};

    /// The bound holds against exact designs: the planner's own test-pose plan and random
    /// subsets all have `trace(W M_N⁻¹) ≥ lower/N`, and the continuous optimum's `achieved`
    /// is not above the uniform design's.
    #[test]
    fn bound_is_below_every_exact_design() {
        let cands = crate::workflow::plan::candidates::random::<Ta40>(600, 0.0, 3).unwrap();
        let noise = crate::workflow::plan::NoiseSpec::tracker_default();
        let rows = CandidateRows::build::<Ta40>(&cands, &Measurement::Position, &noise).unwrap();
        let working = crate::workflow::plan::check::fresh::<Ta40>(200, 9);
        let test = TestWeights::build::<Ta40>(&working, Measurement::Position, rows.scale());
        let b = test_pose_bound(&rows, &test, 1e-3, 300).unwrap();
        assert!(b.lower <= b.achieved && b.lower > 0.0, "{b:?}");
        let all: Vec<usize> = (0..cands.len()).collect();
        let uniform = criteria::design_values(&rows, &all, Some(&test))
            .test_pose
            .unwrap()
            .powi(2)
            * cands.len() as f64;
        assert!(
            b.achieved <= uniform * (1.0 + 1e-12),
            "{} {uniform}",
            b.achieved
        );
        // The gap closes: the certificate is useful, not just valid.
        assert!(b.gap() < 0.02, "gap {}", b.gap());
        let mut rng = crate::model::sampling::rng(5, 1);
        for n in [30usize, 60] {
            for _ in 0..20 {
                let idx: Vec<usize> = (0..n).map(|_| rng.random_range(0..cands.len())).collect();
                let v = criteria::design_values(&rows, &idx, Some(&test));
                let t = v.test_pose.unwrap().powi(2);
                assert!(
                    t >= b.lower / n as f64,
                    "n {n}: {t} < {}",
                    b.lower / n as f64
                );
            }
        }
        // The planner's exchange for the criterion itself cannot beat the bound either.
        let opts = crate::workflow::plan::PlanOptions {
            poses: 30,
            criterion: criteria::Criterion::TestPose,
            ..Default::default()
        };
        let p = crate::workflow::plan::plan::<Ta40>(
            cands,
            &Measurement::Position,
            Some(&working),
            &opts,
        )
        .unwrap();
        let t = p.values.test_pose.unwrap().powi(2);
        assert!(t >= b.lower / 30.0, "{t} {}", b.lower / 30.0);
    }
}
