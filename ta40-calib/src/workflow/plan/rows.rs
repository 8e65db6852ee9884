//! The identification rows of every candidate configuration, evaluated once into one
//! contiguous buffer: the hot data of the exchange algorithms.
//!
//! Candidate `j` contributes the `k × p` block `X_j = W_j·G_j·S⁻¹`: `G_j` the rows the
//! measurement kind gives at the nominal model (through [`MeasurementKind::sample_rows`]: the
//! generated `G_e` of its observation, or `L·G_e` for a kind with a row map), `W_j` the rows'
//! weights `1/σ` of the tracker noise model at that configuration ([`NoiseModel`]: σ = MPE/2 of
//! the distance to the tracker for positions), and `S` a fixed column scaling — each column's
//! RMS norm over all candidates — so that the parameters' units (m, rad) do not decide the
//! E-optimal and O4 criteria. The information matrix of a design is `M = Σ X_jᵀX_j` and the
//! covariance of the unknowns `Cov(ε*) = S⁻¹·M⁻¹·S⁻¹`.
//!
//! Blocks are stored as `X_jᵀ` (`p × k`, column-major: each of the `k` rows of `X_j` is
//! contiguous), candidate after candidate, so that one pass over all candidates reads memory in
//! order and the products `X_j·U` are dot products of contiguous rows.

use crate::io::data::Sample;
use crate::model::measure::MeasurementKind;
use crate::solve::system::Weights;
use crate::workflow::simulate::NoiseModel;
use crate::Error;
use nalgebra::{Const, DMatrix, DMatrixView, Dyn, MatrixView, Vector3};

use ta40_model::{ErrorModel, FixedMatrix, Measurement};

/// The tracker noise model a plan is made for: σ of every row at a configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseSpec {
    /// The noise model (as the simulator uses it).
    pub noise: NoiseModel,
    /// Where the tracker is (world frame, m): position σ grows with the distance.
    pub tracker: Vector3<f64>,
}

impl NoiseSpec {
    /// The tracker model of the simulator's default campaign ([`crate::SimConfig::default`]):
    /// laser tracker at (2.5, 0, 0.5) m, 10 µrad orientation noise.
    pub fn tracker_default() -> Self {
        NoiseSpec {
            noise: NoiseModel::LaserTracker { orientation: 1e-5 },
            tracker: Vector3::new(2.5, 0.0, 0.5),
        }
    }

    /// σ per position coordinate and per orientation component at tool position `p`.
    pub fn sigmas(&self, p: &Vector3<f64>) -> (f64, f64) {
        (
            self.noise.position_sigma((p - self.tracker).norm()),
            self.noise.orientation_sigma(),
        )
    }
}

/// The weighted, column-scaled rows of all candidates (see the module documentation).
#[derive(Debug, Clone)]
pub struct CandidateRows {
    k: usize,
    p: usize,
    n: usize,
    x: Vec<f64>,
    x32: Vec<f32>,
    scale: Vec<f64>,
}

/// The kind's rows at `q` against the nominal model, weighted: `W·(L·)G_e` as a column-major
/// `k × p` block appended to `out`.
pub fn weighted_rows<R: ErrorModel>(
    q: &R::Joints,
    kind: &dyn MeasurementKind<R>,
    noise: &NoiseSpec,
    out: &mut Vec<f64>,
) {
    let obs = kind.observation();
    let t = R::fk(q);
    let (sp, sr) = noise.sigmas(&t.translation.vector);
    let mut s = match obs {
        Measurement::Pose => Sample::<R>::pose(*q, &t),
        Measurement::Position => Sample::<R>::position(*q, t.translation.vector),
    };
    s.sigma_position = Some(sp);
    s.sigma_orientation = obs.has_orientation().then_some(sr);
    let rows = kind.sample_rows(&s, &t, &[], &Weights::default());
    let (gp, gq);
    let g: &[f64] = match obs {
        Measurement::Pose => {
            gp = R::independent_jacobian_pose(q);
            gp.as_slice()
        }
        Measurement::Position => {
            gq = R::independent_jacobian_position(q);
            gq.as_slice()
        }
    };
    let m = obs.rows();
    let p = g.len() / m;
    for c in 0..p {
        let col = &g[c * m..(c + 1) * m];
        for r in 0..rows.rows {
            let v = match &rows.map {
                None => col[r],
                Some(l) => (0..m).map(|i| l[r][i] * col[i]).sum(),
            };
            out.push(rows.weight[r] * v);
        }
    }
}

impl CandidateRows {
    /// Evaluates the rows of every configuration once (one generated `G_e` call each).
    ///
    /// Errors: no candidates, a noise model without positive σ, or a parameter that no
    /// candidate observes (its column is zero everywhere).
    pub fn build<R: ErrorModel>(
        qs: &[R::Joints],
        kind: &dyn MeasurementKind<R>,
        noise: &NoiseSpec,
    ) -> Result<Self, Error> {
        if qs.is_empty() {
            return Err(Error::invalid("candidates", "no candidate configurations"));
        }
        let (sp, sr) = noise.sigmas(&Vector3::zeros());
        if !(sp > 0.0 && (!kind.observation().has_orientation() || sr > 0.0)) {
            return Err(Error::invalid(
                "noise model",
                "planning weighs rows by 1/σ: the noise σ must be positive",
            ));
        }
        let k = kind.rows();
        let p = R::independent_count(kind.observation());
        let mut x = Vec::with_capacity(qs.len() * k * p);
        let mut block = Vec::with_capacity(k * p);
        for q in qs {
            block.clear();
            weighted_rows::<R>(q, kind, noise, &mut block);
            // k × p column-major → p × k column-major (X_jᵀ).
            for r in 0..k {
                x.extend((0..p).map(|c| block[c * k + r]));
            }
        }
        let n = qs.len();
        let mut scale = vec![0.0; p];
        for block in x.chunks_exact(k * p) {
            for row in block.chunks_exact(p) {
                for (s, v) in scale.iter_mut().zip(row) {
                    *s += v * v;
                }
            }
        }
        let names = R::kept(kind.observation());
        for (c, s) in scale.iter_mut().enumerate() {
            *s = (*s / n as f64).sqrt();
            if !(s.is_finite() && *s > 0.0) {
                return Err(Error::invalid(
                    "candidates",
                    format!(
                        "no candidate configuration observes the parameter {} (its Jacobian \
                         column is zero at every candidate): vary the joints that move its frame",
                        names[c].name()
                    ),
                ));
            }
        }
        for row in x.chunks_exact_mut(p) {
            for (v, s) in row.iter_mut().zip(&scale) {
                *v /= s;
            }
        }
        let x32 = x.iter().map(|&v| v as f32).collect();
        Ok(CandidateRows {
            k,
            p,
            n,
            x,
            x32,
            scale,
        })
    }

    /// The candidates `idx` (in that order), with this set's column scale.
    pub fn subset(&self, idx: &[usize]) -> CandidateRows {
        let mut x = Vec::with_capacity(idx.len() * self.k * self.p);
        for &j in idx {
            x.extend_from_slice(self.block(j));
        }
        CandidateRows {
            k: self.k,
            p: self.p,
            n: idx.len(),
            x32: x.iter().map(|&v| v as f32).collect(),
            x,
            scale: self.scale.clone(),
        }
    }

    /// Number of candidates.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no candidates (never: [`Self::build`] refuses).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Rows per candidate (`k`).
    pub fn rows(&self) -> usize {
        self.k
    }

    /// Number of unknowns (`p`).
    pub fn params(&self) -> usize {
        self.p
    }

    /// The column scale `S` (each column's RMS norm over the candidates, in the weighted rows).
    pub fn scale(&self) -> &[f64] {
        &self.scale
    }

    /// Candidate `j`'s block `X_jᵀ` (`p × k`, column-major: the rows of `X_j` one after the other).
    pub fn block(&self, j: usize) -> &[f64] {
        let s = self.k * self.p;
        &self.x[j * s..(j + 1) * s]
    }

    /// `X_jᵀ` (`p × k`) as a matrix view.
    pub fn view_t(&self, j: usize) -> DMatrixView<'_, f64> {
        DMatrixView::from_slice(self.block(j), self.p, self.k)
    }

    /// `X_jᵀ` as a view with the row count `k` known at compile time (the hot loops).
    pub fn fixed<const K: usize>(&self, j: usize) -> MatrixView<'_, f64, Dyn, Const<K>> {
        debug_assert_eq!(K, self.k);
        MatrixView::from_slice_generic(self.block(j), Dyn(self.p), Const::<K>)
    }

    /// `[X_jᵀ … X_{j+len−1}ᵀ]` (`p × k·len`): adjacent candidates' blocks as one matrix.
    pub fn chunk_t(&self, j: usize, len: usize) -> DMatrixView<'_, f64> {
        let s = self.k * self.p;
        DMatrixView::from_slice(&self.x[j * s..(j + len) * s], self.p, self.k * len)
    }

    /// `X_jᵀ` in single precision (the exchange's update passes).
    pub fn fixed32<const K: usize>(&self, j: usize) -> MatrixView<'_, f32, Dyn, Const<K>> {
        let s = self.k * self.p;
        MatrixView::from_slice_generic(&self.x32[j * s..(j + 1) * s], Dyn(self.p), Const::<K>)
    }

    /// The information matrix `M = Σ X_jᵀX_j` of a design (candidate indices, repeats count).
    pub fn information(&self, design: &[usize]) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.p, self.p);
        for &j in design {
            let xt = self.view_t(j);
            m.gemm(1.0, &xt, &xt.transpose(), 1.0);
        }
        m
    }

    /// `Cov(ε*) = S⁻¹·M⁻¹·S⁻¹` from the inverse information matrix.
    pub fn unscale(&self, minv: &DMatrix<f64>) -> DMatrix<f64> {
        DMatrix::from_fn(self.p, self.p, |r, c| {
            minv[(r, c)] / (self.scale[r] * self.scale[c])
        })
    }
}
