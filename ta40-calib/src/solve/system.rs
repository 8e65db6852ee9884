//! The stacked, weighted, column-scaled linearised system `W·G_t·δε* = W·ΔX_t` of a measurement
//! set at an error estimate (Eq. 2.4.6 with `G_e` in place of `J_e`), and its factorisation.
//!
//! Rows: for each pose, `G_e(q, ε̂)` (6 rows for full pose, 3 for position only) and
//! `ΔX = measured ⊖ fk_with_errors(q, ε̂)`, each row divided by its σ (the row's own
//! `sigma_p`/`sigma_r` or the declared [`Weights`]) and multiplied by the square root of the
//! pose's robust weight. The rows are folded into a triangular factor by incremental Householder
//! QR as they are produced (memory independent of the number of poses); the columns are then
//! scaled (`R·D⁻¹`) and the small triangle is decomposed by SVD, which gives the solution,
//! the singular values for the diagnostics and `(GᵀG)⁻¹ = D⁻¹·V·S⁻²·Vᵀ·D⁻¹` — never an explicit
//! inverse of the normal matrix.

use crate::io::data::{Sample, Samples};
use crate::model::measure::{MeasurementKind, SampleRows, SetupRows, MAX_ROWS, MAX_SETUP};
use crate::model::param::{Parametrisation, Prior};
use crate::model::residual::Residual;
/// The declared σ of the rows (defined with the measurement kinds that weight them).
pub use crate::model::weights::Weights;
use crate::solve::qr::{IncrementalQr, Triangular};
use crate::solve::robust::RobustLoss;
use crate::Error;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use ta40_model::{ErrorModel, FixedMatrix, Measurement};

/// How the columns of the stacked `G` are scaled before it is solved and analysed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ColumnScaling {
    /// Every column to unit Euclidean norm (Jacobi scaling): singular values and condition
    /// number are independent of the parameters' units. The default.
    #[default]
    UnitNorm,
    /// No scaling: singular values in the (whitened) units of the columns.
    None,
}

/// A set evaluated at one estimate: residuals, costs and (optionally) the factor.
pub(crate) struct Assembled {
    pub tri: Option<Triangular>,
    /// Poses evaluated.
    pub poses: usize,
    /// `Σ‖Δp‖²` over the poses (m²).
    pub sum_position2: f64,
    /// `Σ‖δφ‖²` (rad²) when every pose has an orientation residual.
    pub sum_orientation2: Option<f64>,
    /// The loss and scale the weights `loss.weight(u_i/scale)` were computed with.
    pub loss: RobustLoss,
    pub scale: f64,
    /// Whitened RMS residual `u_i = sqrt(‖W·ΔX_i‖²/rows)` of each pose (before the scale).
    pub u: Vec<f64>,
    /// Rows of each sample (the kind's).
    pub rows_per_sample: usize,
    /// `Σ 2·rows·s²·ρ(u_i/s)`: the weighted sum of squares without a robust loss.
    pub cost: f64,
    /// `Σ w_i·‖W·ΔX_i‖²`, the reweighted sum of squares.
    pub weighted_ss: f64,
    pub rows: usize,
}

/// Evaluates `set` at the unknowns `x = [θ; s]` — `θ` of `params`, then `kind`'s setup unknowns
/// `s` ([`MeasurementKind::setup_names`]); with `jacobian`, also factors the system. The rows of
/// each sample are `kind`'s ([`MeasurementKind::sample_rows`]), the columns the unknowns'
/// (`G_e·∂ε*/∂θ`, or `G_e` itself for [`Parametrisation::is_identity`], then `∂rows/∂s`); the
/// priors of `params` follow as one weighted row each. The robust loss is applied to `u_i/scale`
/// (`scale`: the robust σ in units of the declared σ, see [`crate::solve::robust::robust_scale`]).
pub(crate) fn assemble<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    theta: &[f64],
    weighting: &Weighting<'_>,
    jacobian: bool,
) -> Result<Assembled, Error> {
    let Weighting {
        weights,
        robust,
        scale,
    } = *weighting;
    let obs = kind.observation();
    let pk = R::independent_count(obs);
    let m = params.len();
    let e = kind.setup_names().len();
    check_unknowns(theta.len(), m, e)?;
    let (theta, setup) = theta.split_at(m);
    let mut setup_rows: SetupRows = [[0.0; MAX_SETUP]; MAX_ROWS];
    let obs_rows = obs.rows();
    let identity = params.is_identity();
    let per_sample = params.depends_on_sample();
    let mut red = vec![0.0; pk];
    let mut deriv = if identity {
        Vec::new()
    } else {
        vec![0.0; pk * m]
    };
    let mut g_theta = if identity {
        Vec::new()
    } else {
        vec![0.0; obs_rows * m]
    };
    let expand = |red: &[f64]| -> Result<R::Errors, Error> {
        R::expand_dyn(obs, red).ok_or_else(|| {
            Error::invalid(
                "parametrisation",
                format!("gave {} independent errors where {obs} has {pk}", red.len()),
            )
        })
    };
    let evaluate_map = |sample: Option<&Sample<R>>, red: &mut [f64], deriv: &mut [f64]| {
        params.reduced(theta, sample, red);
        if !identity && jacobian {
            params.derivative(theta, sample, deriv);
        }
    };
    let fixed_eps = if per_sample {
        None
    } else {
        evaluate_map(None, &mut red, &mut deriv);
        Some(expand(&red)?)
    };
    let mut qr = jacobian.then(|| IncrementalQr::new(m + e));
    let (mut poses, mut sum_position2, mut sum_orientation2) = (0, 0.0, Some(0.0));
    let mut us = Vec::with_capacity(set.len());
    let (mut cost, mut weighted_ss, mut rows) = (0.0, 0.0, 0);
    set.for_each(&mut |i, line, s| {
        kind.check(s).map_err(|m| {
            let place = match line {
                Some(l) => format!("line {l}"),
                None => format!("sample {i}"),
            };
            Error::invalid("measurements", format!("{place}: {m}"))
        })?;
        let eps = match &fixed_eps {
            Some(e) => *e,
            None => {
                evaluate_map(Some(s), &mut red, &mut deriv);
                expand(&red)?
            }
        };
        let model = R::fk_with_errors(&s.q, &eps);
        let sr = kind.sample_rows(s, &model, setup, weights);
        if e > 0 && jacobian {
            kind.setup_rows(s, &model, setup, &mut setup_rows);
        }
        let n = sr.rows.min(MAX_ROWS);
        let mut rhs = [0.0; MAX_ROWS];
        for ((r, v), w) in rhs.iter_mut().zip(&sr.residual).zip(&sr.weight).take(n) {
            *r = v * w;
        }
        let ss: f64 = rhs[..n].iter().map(|v| v * v).sum();
        let u = (ss / n.max(1) as f64).sqrt();
        let w = robust.weight(u / scale);
        cost += 2.0 * n as f64 * scale * scale * robust.rho(u / scale);
        weighted_ss += w * ss;
        rows += n;
        if let Some(qr) = qr.as_mut() {
            let mut push = |qr: &mut IncrementalQr, g: &[f64]| {
                let rows = Rows {
                    sample: &sr,
                    rhs: &rhs[..n],
                    sw: w.sqrt(),
                    setup: &setup_rows,
                    setup_len: e,
                };
                if identity {
                    push_rows(qr, g, obs_rows, m, &rows)
                } else {
                    chain_rule(g, &deriv, obs_rows, pk, &mut g_theta);
                    push_rows(qr, &g_theta, obs_rows, m, &rows)
                }
            };
            // The generated G_e of the observation, specialised per kind (no allocation).
            match obs {
                Measurement::Pose => {
                    push(qr, R::independent_jacobian_pose_at(&s.q, &eps).as_slice())
                }
                Measurement::Position => push(
                    qr,
                    R::independent_jacobian_position_at(&s.q, &eps).as_slice(),
                ),
            }
        }
        let res: Residual = kind.residual(s, &model, setup);
        poses += 1;
        sum_position2 += res.position.norm_squared();
        sum_orientation2 = match (sum_orientation2, res.orientation) {
            (Some(t), Some(o)) => Some(t + o.norm_squared()),
            _ => None,
        };
        us.push(u);
        Ok(())
    })?;
    for prior in params.priors() {
        let r = push_prior(qr.as_mut(), prior, theta, m + e);
        cost += r * r;
        weighted_ss += r * r;
        rows += 1;
    }
    Ok(Assembled {
        tri: qr.map(IncrementalQr::finish),
        poses,
        sum_position2,
        sum_orientation2: sum_orientation2.filter(|_| poses > 0),
        loss: robust,
        scale,
        u: us,
        rows_per_sample: kind.rows(),
        cost,
        weighted_ss,
        rows,
    })
}

/// How the rows of [`assemble`] are weighted: the declared σ, the robust loss and its scale.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Weighting<'a> {
    /// Declared σ (a row's own σ takes precedence).
    pub weights: &'a Weights,
    /// The loss on each pose's `u_i/scale`.
    pub robust: RobustLoss,
    /// The robust σ in units of the declared σ.
    pub scale: f64,
}

/// `theta` holds the `m` unknowns and the `e` setup unknowns (at most [`MAX_SETUP`]).
fn check_unknowns(len: usize, m: usize, e: usize) -> Result<(), Error> {
    if len != m + e || e > MAX_SETUP {
        return Err(Error::invalid(
            "unknowns",
            format!("{len} values for {m} parameters and {e} setup unknowns (at most {MAX_SETUP})"),
        ));
    }
    Ok(())
}

/// A prior's weighted row `(value − θ_j)/σ` (pushed into the factor, if any); returns it.
fn push_prior(qr: Option<&mut IncrementalQr>, prior: &Prior, theta: &[f64], columns: usize) -> f64 {
    let r = (prior.value - theta[prior.index]) / prior.sigma;
    if let Some(qr) = qr {
        let w = 1.0 / prior.sigma;
        qr.push_row(
            (0..columns).map(|c| if c == prior.index { w } else { 0.0 }),
            r,
        );
    }
    r
}

/// `G_θ = G_e·∂ε*/∂θ`: `g` is `obs_rows × pk`, `deriv` `pk × m`, `out` `obs_rows × m`, all
/// column-major.
/// Zero entries of `deriv` are skipped: the maps of subsets, joint offsets and generalized terms
/// have a few non-zeros per column.
fn chain_rule(g: &[f64], deriv: &[f64], obs_rows: usize, pk: usize, out: &mut [f64]) {
    for (c, col) in out.chunks_exact_mut(obs_rows).enumerate() {
        col.fill(0.0);
        for (k, &dk) in deriv[c * pk..(c + 1) * pk].iter().enumerate() {
            if dk != 0.0 {
                let gk = &g[k * obs_rows..(k + 1) * obs_rows];
                for (v, gv) in col.iter_mut().zip(gk) {
                    *v += gv * dk;
                }
            }
        }
    }
}

/// One sample's weighted rows: its [`SampleRows`], the weighted residuals and the square root of
/// its robust weight.
struct Rows<'a> {
    sample: &'a SampleRows,
    rhs: &'a [f64],
    sw: f64,
    /// `∂rows/∂s` and the number of setup unknowns (columns after the `p` of `g`).
    setup: &'a SetupRows,
    setup_len: usize,
}

/// Folds one sample's weighted rows into the factor: `g` is the `obs_rows × p` Jacobian of the
/// observation (column-major) for the unknowns; the setup unknowns' columns follow.
#[inline]
fn push_rows(qr: &mut IncrementalQr, g: &[f64], obs_rows: usize, p: usize, rows: &Rows<'_>) {
    let (sr, sw) = (rows.sample, rows.sw);
    for (row, b) in rows.rhs.iter().enumerate() {
        let rw = sw * sr.weight[row];
        let setup = rows.setup[row][..rows.setup_len].iter().map(|v| v * rw);
        match &sr.map {
            None => qr.push_row(
                (0..p).map(|c| g[c * obs_rows + row] * rw).chain(setup),
                b * sw,
            ),
            Some(l) => {
                let l = &l[row][..obs_rows];
                qr.push_row(
                    (0..p)
                        .map(|c| {
                            let col = &g[c * obs_rows..(c + 1) * obs_rows];
                            col.iter().zip(l).map(|(g, l)| g * l).sum::<f64>() * rw
                        })
                        .chain(setup),
                    b * sw,
                )
            }
        }
    }
}

/// `R·D⁻¹ = U·S·Vᵀ` with the transformed right-hand side `Uᵀc`.
pub(crate) struct Factor {
    /// Column scale `D` (column norms of G for [`ColumnScaling::UnitNorm`]; 1 for a zero column).
    pub scale: Vec<f64>,
    /// Singular values of the scaled G, descending.
    pub s: Vec<f64>,
    /// Right singular vectors (columns), in scaled coordinates.
    pub v: DMatrix<f64>,
    /// `Uᵀ·(Qᵀb)[..n]`.
    pub uc: DVector<f64>,
    /// `‖b‖² − ‖(Qᵀb)[..n]‖²`: the part of the residual no step can remove.
    pub rest: f64,
}

impl Factor {
    pub fn new(tri: &Triangular, scaling: ColumnScaling) -> Result<Self, Error> {
        let n = tri.r.ncols();
        // nalgebra's SVD panics on an empty matrix.
        if n == 0 {
            return Err(Error::invalid(
                "parameters",
                "the system has no unknowns: there is nothing to identify",
            ));
        }
        if !(tri.r.iter().all(|v| v.is_finite()) && tri.c.iter().all(|v| v.is_finite())) {
            return Err(Error::Numerical(
                "the stacked Jacobian or residual is not finite".into(),
            ));
        }
        let scale: Vec<f64> = (0..n)
            .map(|j| match scaling {
                ColumnScaling::None => 1.0,
                ColumnScaling::UnitNorm => {
                    let d = tri.r.column(j).norm();
                    if d > 0.0 {
                        d
                    } else {
                        1.0
                    }
                }
            })
            .collect();
        let mut rs = tri.r.clone();
        for (j, d) in scale.iter().enumerate() {
            rs.column_mut(j).unscale_mut(*d);
        }
        let svd = nalgebra::SVD::try_new(rs, true, true, f64::EPSILON, 0)
            .ok_or_else(|| Error::Numerical("the SVD did not converge".into()))?;
        let (u, vt) = match (svd.u, svd.v_t) {
            (Some(u), Some(vt)) => (u, vt),
            _ => return Err(Error::Numerical("the SVD gave no singular vectors".into())),
        };
        Ok(Factor {
            scale,
            s: svd.singular_values.iter().copied().collect(),
            v: vt.transpose(),
            uc: u.transpose() * &tri.c,
            rest: tri.rest,
        })
    }

    /// Number of singular values above `rel_tol·σ_max` (0 for an all-zero G).
    pub fn rank(&self, rel_tol: f64) -> usize {
        let smax = self.s.first().copied().unwrap_or(0.0);
        if smax <= 0.0 {
            return 0;
        }
        self.s.iter().filter(|&&s| s > rel_tol * smax).count()
    }

    /// The damped step `δ` minimising `‖Gδ − b‖² + λ‖Dδ‖²` over the first `rank` singular
    /// directions, and the predicted weighted sum of squares after it.
    pub fn step(&self, lambda: f64, rank: usize) -> (Vec<f64>, f64) {
        let n = self.scale.len();
        let mut y = DVector::zeros(n);
        let mut predicted = self.rest;
        for k in 0..n {
            let (s, c) = (self.s[k], self.uc[k]);
            if k < rank {
                let f = s / (s * s + lambda);
                y.axpy(f * c, &self.v.column(k), 1.0);
                let left = c * lambda / (s * s + lambda);
                predicted += left * left;
            } else {
                predicted += c * c;
            }
        }
        let step = y.iter().zip(&self.scale).map(|(y, d)| y / d).collect();
        (step, predicted)
    }

    /// `sqrt(diag((GᵀG)⁻¹))` in the parameters' units: the standard deviations for unit-variance
    /// whitened residuals.
    pub fn unit_sigma(&self) -> Vec<f64> {
        (0..self.scale.len())
            .map(|j| {
                let var: f64 = (0..self.s.len())
                    .map(|k| (self.v[(j, k)] / self.s[k]).powi(2))
                    .sum();
                var.sqrt() / self.scale[j]
            })
            .collect()
    }

    /// `(GᵀG)⁻¹ = D⁻¹·V·S⁻²·Vᵀ·D⁻¹` in the parameters' units (unit-variance whitened residuals).
    pub fn covariance(&self) -> DMatrix<f64> {
        let n = self.scale.len();
        DMatrix::from_fn(n, n, |i, j| {
            let v: f64 = (0..self.s.len())
                .map(|k| self.v[(i, k)] * self.v[(j, k)] / (self.s[k] * self.s[k]))
                .sum();
            v / (self.scale[i] * self.scale[j])
        })
    }

    /// For each parameter, the length of its projection onto the null space spanned by the right
    /// singular vectors beyond `rank` (scaled coordinates): 1 = not identifiable at all.
    pub fn null_weights(&self, rank: usize) -> Vec<f64> {
        (0..self.scale.len())
            .map(|j| {
                (rank..self.s.len())
                    .map(|k| self.v[(j, k)].powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect()
    }
}
