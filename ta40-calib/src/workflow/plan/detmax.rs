//! D-optimal exact designs: the exchange algorithm of Fedorov (1972, *Theory of Optimal
//! Experiments*, ch. 3) in the sequential add-then-remove form of Mitchell's DETMAX (1974,
//! *Technometrics* 16, "An algorithm for the construction of D-optimal experimental designs",
//! excursions of length one), with a greedy sequential start and random multi-starts.
//!
//! A candidate adds a `k`-row block `X` (3 rows for a position, 6 for a pose), so the updates
//! are the rank-k forms of the matrix determinant lemma and of Sherman–Morrison (Woodbury):
//!
//! - `det(M + XᵀX) = det M · det(I + X M⁻¹ Xᵀ)`, `det(M − XᵀX) = det M · det(I − X M⁻¹ Xᵀ)`;
//! - `(M ± XᵀX)⁻¹ = M⁻¹ ∓ U (I ± X M⁻¹ Xᵀ)⁻¹ Uᵀ` with `U = M⁻¹Xᵀ`.
//!
//! The exchange keeps `Q_j = X_j M⁻¹ X_jᵀ` (`k × k`) of every candidate: the add step is then a
//! `k × k` Cholesky per candidate, and after an exchange every `Q_j` is updated with the two
//! rank-k corrections of `M⁻¹` (`2k²p` flops per candidate, one pass over the contiguous rows)
//! instead of being recomputed (`kp²`). `M⁻¹` and every `Q_j` are recomputed from scratch every
//! [`REFRESH`] exchanges and at the end, so rounding does not accumulate.
//!
//! Each candidate is used at most once (no replicated poses) and, with a minimum joint-space
//! distance, a candidate enters only when it is that far from every pose of the design.

use super::constraints::Separation;
use super::criteria::log_det;
use super::rows::CandidateRows;
use crate::error::Setting;
use crate::model::sampling::rng;
use crate::Error;
use nalgebra::{Const, DMatrix, Dyn, OMatrix, SMatrix};
use rand::seq::index;

/// Exchanges between two recomputations of `M⁻¹` and the `Q_j` from scratch.
pub const REFRESH: usize = 25;

/// Candidates above `1.5 ×` this many: each start is first optimised on this many of them,
/// evenly spread over the set, then polished over all.
pub const POOL: usize = 10_000;

/// Candidates per matrix product when every `Q_j` is recomputed.
const CHUNK: usize = 2048;

/// Smallest improvement of `log det M` an exchange must bring.
pub const MIN_GAIN: f64 = 1e-10;

/// Options of [`d_optimal`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExchangeOptions {
    /// Poses of the design (N).
    pub poses: usize,
    /// Starts: the greedy sequential design, then `starts − 1` random designs.
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Most exchanges per start.
    pub max_exchanges: usize,
}

impl Default for ExchangeOptions {
    /// 30 poses, 4 starts, seed 1, at most 1,000 exchanges per start.
    fn default() -> Self {
        ExchangeOptions {
            poses: 30,
            starts: 4,
            seed: 1,
            max_exchanges: 1000,
        }
    }
}

/// A design and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Candidate indices, sorted.
    pub indices: Vec<usize>,
    /// `log det M` of the design (recomputed from scratch).
    pub log_det: f64,
    /// Exchanges made from its start.
    pub exchanges: usize,
    /// The start it came from (0: greedy).
    pub start: usize,
    /// `log det M` reached from every start, in order (random starts of a candidate set
    /// larger than 1.5 × [`POOL`]: on the pool, before the best is polished over all).
    pub start_log_dets: Vec<f64>,
    /// `log det M` of the greedy sequential design before any exchange.
    pub greedy_log_det: f64,
}

type Block<const K: usize> = SMatrix<f64, K, K>;
type Tall<const K: usize> = OMatrix<f64, Dyn, Const<K>>;

/// `det A` of a small symmetric matrix by Cholesky (nalgebra); 0 when it is not positive
/// definite.
fn det<const K: usize>(a: Block<K>) -> f64 {
    if K == 3 {
        // nalgebra's closed form for 3 × 3.
        return nalgebra::Matrix3::from_iterator(a.iter().copied()).determinant();
    }
    a.cholesky().map_or(0.0, |c| {
        c.l_dirty().diagonal().iter().product::<f64>().powi(2)
    })
}

struct State<'a, const K: usize> {
    rows: &'a CandidateRows,
    sep: Option<&'a Separation>,
    design: Vec<usize>,
    member: Vec<bool>,
    blocked: Vec<u32>,
    ridge: f64,
    minv: DMatrix<f64>,
    q: Vec<Block<K>>,
}

impl<'a, const K: usize> State<'a, K> {
    fn new(
        rows: &'a CandidateRows,
        sep: Option<&'a Separation>,
        design: Vec<usize>,
        ridge: f64,
        with_q: bool,
    ) -> Result<Self, Error> {
        let mut member = vec![false; rows.len()];
        let mut blocked = vec![0; rows.len()];
        for &d in &design {
            member[d] = true;
            if let Some(s) = sep {
                s.mark(d, &mut blocked, 1);
            }
        }
        let mut s = State {
            rows,
            sep,
            design,
            member,
            blocked,
            ridge,
            minv: DMatrix::zeros(0, 0),
            q: Vec::new(),
        };
        if with_q {
            s.refresh()?;
        } else {
            s.minv = s.inverse_information()?;
        }
        Ok(s)
    }

    /// `(M + δI)⁻¹` from scratch.
    fn inverse_information(&self) -> Result<DMatrix<f64>, Error> {
        let mut m = self.rows.information(&self.design);
        for i in 0..self.rows.params() {
            m[(i, i)] += self.ridge;
        }
        m.cholesky()
            .map(|c| c.inverse())
            .ok_or_else(|| Error::Numerical("the design's information matrix is singular".into()))
    }

    /// `M⁻¹` and every `Q_j` from scratch.
    fn refresh(&mut self) -> Result<(), Error> {
        let p = self.rows.params();
        let mut m = self.rows.information(&self.design);
        for i in 0..p {
            m[(i, i)] += self.ridge;
        }
        let chol = m.cholesky().ok_or_else(|| {
            Error::Numerical("the design's information matrix is singular".into())
        })?;
        self.minv = chol.inverse();
        // Q_j = Z_jᵀZ_j with Z = L⁻¹·[X_1ᵀ … X_nᵀ]: one matrix product per chunk of
        // candidates (their blocks are adjacent columns of the buffer).
        let linv = chol
            .l()
            .solve_lower_triangular(&DMatrix::identity(p, p))
            .ok_or_else(|| Error::Numerical("singular Cholesky factor".into()))?;
        self.q.clear();
        self.q.reserve(self.rows.len());
        let n = self.rows.len();
        for start in (0..n).step_by(CHUNK) {
            let len = CHUNK.min(n - start);
            let z = &linv * self.rows.chunk_t(start, len);
            for i in 0..len {
                let zj = z.fixed_columns::<K>(i * K);
                self.q.push(zj.tr_mul(&zj));
            }
        }
        Ok(())
    }

    fn quad(&self, j: usize, minv: &DMatrix<f64>) -> Block<K> {
        let xt = self.rows.fixed::<K>(j);
        let u: Tall<K> = minv * xt;
        xt.tr_mul(&u)
    }

    /// The best allowed candidate to add and `ln det(I + Q_a)`.
    fn best_add(&self) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (j, q) in self.q.iter().enumerate() {
            if self.member[j] || self.blocked[j] > 0 {
                continue;
            }
            let g = det(Block::<K>::identity() + q);
            if best.is_none_or(|(_, b)| g > b) {
                best = Some((j, g));
            }
        }
        best.map(|(j, g)| (j, g.ln()))
    }

    /// Adds candidate `a`: `M⁻¹ −= U S Uᵀ`; returns `(U, S)`.
    fn add(&mut self, a: usize, qa: Block<K>) -> (Tall<K>, Block<K>) {
        let s = (Block::<K>::identity() + qa)
            .try_inverse()
            .unwrap_or_else(Block::<K>::zeros);
        let u: Tall<K> = &self.minv * self.rows.fixed::<K>(a);
        self.minv -= &u * s * u.transpose();
        self.include(a, 1);
        self.design.push(a);
        (u, s)
    }

    fn include(&mut self, j: usize, sign: i32) {
        self.member[j] = sign > 0;
        if let Some(sep) = self.sep {
            sep.mark(j, &mut self.blocked, sign);
        }
    }

    /// Every `Q_j` after `M⁻¹ += Σ sign·U S Uᵀ`: `Y = X_j U` from the single-precision copy
    /// of the rows (half the memory traffic of the pass; `Q_j` itself accumulates in double
    /// precision and is recomputed from the double rows every [`REFRESH`] exchanges), or from
    /// the double rows while `M` is still dominated by the greedy start's ridge (`precise`),
    /// where the updates cancel by many orders of magnitude.
    fn update_all(&mut self, terms: &[(&Tall<K>, &Block<K>, f64)], precise: bool) {
        if precise {
            for (j, q) in self.q.iter_mut().enumerate() {
                let xt = self.rows.fixed::<K>(j);
                for &(u, s, sign) in terms {
                    let y = Block::<K>::from_fn(|a, b| xt.column(a).dot(&u.column(b)));
                    *q += (y * s * y.transpose()) * sign;
                }
            }
            return;
        }
        let t32: Vec<(OMatrix<f32, Dyn, Const<K>>, Block<K>, f64)> = terms
            .iter()
            .map(|&(u, s, sign)| (u.clone().cast::<f32>(), *s, sign))
            .collect();
        for (j, q) in self.q.iter_mut().enumerate() {
            let xt = self.rows.fixed32::<K>(j);
            for (u, s, sign) in &t32 {
                let y: Block<K> =
                    SMatrix::<f32, K, K>::from_fn(|a, b| xt.column(a).dot(&u.column(b))).cast();
                *q += (y * s * y.transpose()) * *sign;
            }
        }
    }

    /// DETMAX exchanges until none improves `log det M`; the number made.
    fn exchange(&mut self, max: usize) -> Result<usize, Error> {
        let mut made = 0;
        while made < max {
            let Some((a, gain_add)) = self.best_add() else {
                break;
            };
            let minv0 = self.minv.clone();
            let (ua, sa) = self.add(a, self.q[a]);
            // The point whose removal loses least, the new one included.
            let mut best: Option<(usize, f64)> = None;
            for (pos, &i) in self.design.iter().enumerate() {
                let qi = self.quad(i, &self.minv);
                let d = det(Block::<K>::identity() - qi);
                // d ≤ 0: removing it would leave M singular.
                if d > 0.0 && best.is_none_or(|(_, b)| d.ln() > b) {
                    best = Some((pos, d.ln()));
                }
            }
            let improved =
                best.filter(|&(pos, l)| self.design[pos] != a && gain_add + l > MIN_GAIN);
            let Some((pos, _)) = improved else {
                // Undo the addition: the design is a local optimum.
                self.design.pop();
                self.include(a, -1);
                self.minv = minv0;
                break;
            };
            let r = self.design.swap_remove(pos);
            let qr = self.quad(r, &self.minv);
            let sr = (Block::<K>::identity() - qr)
                .try_inverse()
                .ok_or_else(|| Error::Numerical("exchange: singular removal".into()))?;
            let ur: Tall<K> = &self.minv * self.rows.fixed::<K>(r);
            self.minv += &ur * sr * ur.transpose();
            self.include(r, -1);
            made += 1;
            if made % REFRESH == 0 {
                self.refresh()?;
            } else {
                self.update_all(&[(&ua, &sa, -1.0), (&ur, &sr, 1.0)], false);
            }
        }
        Ok(made)
    }

    /// Greedy sequential design: `n` times the candidate that raises `det M` most, from
    /// `M = δI` (a lazy evaluation after Minoux 1978 re-evaluates nearly every candidate per
    /// step here, as every gain shrinks by a similar factor; the full pass is faster).
    fn greedy(&mut self, n: usize) -> Result<(), Error> {
        // Once the rows determine every parameter (with a margin), M⁻¹ and Q_j are
        // recomputed without the ridge's large terms and the passes use the single rows.
        let full_rank = self.rows.params().div_ceil(K) + 2;
        while self.design.len() < n {
            let Some((a, _)) = self.best_add() else {
                return Err(separation_error(self.sep, self.design.len(), n));
            };
            let (u, s) = self.add(a, self.q[a]);
            let precise = self.design.len() < full_rank;
            if self.design.len() == full_rank {
                self.refresh()?;
            } else {
                self.update_all(&[(&u, &s, -1.0)], precise);
            }
        }
        Ok(())
    }
}

fn separation_error(sep: Option<&Separation>, found: usize, n: usize) -> Error {
    match sep {
        Some(s) => Error::setting(
            Setting::MinDistance,
            format!(
                "only {found} of the {n} poses can be chosen at least {} apart in joint space \
                 among the candidates: lower the minimum joint distance, allow more candidates \
                 or plan fewer poses",
                s.min
            ),
        ),
        None => Error::invalid(
            "poses",
            format!("only {found} of the {n} poses could be chosen: too few candidates"),
        ),
    }
}

/// Ridge of the greedy start (`M = δI` before the first pose), relative to a candidate's
/// information (each scaled column has unit mean square per candidate).
pub const GREEDY_RIDGE: f64 = 1e-6;

macro_rules! by_rows {
    ($k:expr, $f:ident($($a:expr),*)) => {
        match $k {
            1 => $f::<1>($($a),*),
            2 => $f::<2>($($a),*),
            3 => $f::<3>($($a),*),
            4 => $f::<4>($($a),*),
            5 => $f::<5>($($a),*),
            6 => $f::<6>($($a),*),
            k => Err(Error::invalid("measurement kind", format!("{k} rows per pose (at most 6)"))),
        }
    };
}

fn greedy_k<const K: usize>(
    rows: &CandidateRows,
    n: usize,
    sep: Option<&Separation>,
) -> Result<Vec<usize>, Error> {
    let mut s = State::<K>::new(rows, sep, Vec::new(), GREEDY_RIDGE, true)?;
    s.greedy(n)?;
    Ok(s.design)
}

fn exchange_k<const K: usize>(
    rows: &CandidateRows,
    start: Vec<usize>,
    sep: Option<&Separation>,
    max: usize,
) -> Result<(Vec<usize>, usize), Error> {
    let mut s = match State::<K>::new(rows, sep, start.clone(), 0.0, true) {
        Ok(s) => s,
        // A rank-deficient start: a tiny ridge until the exchanges fix it.
        Err(_) => State::<K>::new(rows, sep, start, GREEDY_RIDGE, true)?,
    };
    let made = s.exchange(max)?;
    Ok((s.design, made))
}

/// The greedy sequential D-optimal choice of `n` candidates.
pub fn greedy(
    rows: &CandidateRows,
    n: usize,
    sep: Option<&Separation>,
) -> Result<Vec<usize>, Error> {
    check_count(rows, n)?;
    let mut d = by_rows!(rows.rows(), greedy_k(rows, n, sep))?;
    d.sort_unstable();
    Ok(d)
}

/// DETMAX exchanges from `start` until no exchange improves `log det M`: the design and the
/// number of exchanges made.
pub fn exchange(
    rows: &CandidateRows,
    start: &[usize],
    sep: Option<&Separation>,
    max_exchanges: usize,
) -> Result<(Vec<usize>, usize), Error> {
    let (mut d, made) = by_rows!(
        rows.rows(),
        exchange_k(rows, start.to_vec(), sep, max_exchanges)
    )?;
    d.sort_unstable();
    Ok((d, made))
}

/// `n` distinct random candidates (stream `stream` of `seed`), respecting the separation.
pub fn random_start(
    rows: &CandidateRows,
    n: usize,
    seed: u64,
    stream: u64,
    sep: Option<&Separation>,
) -> Result<Vec<usize>, Error> {
    check_count(rows, n)?;
    let mut r = rng(seed, stream);
    let order = index::sample(&mut r, rows.len(), rows.len());
    let mut out: Vec<usize> = Vec::with_capacity(n);
    for j in order.iter() {
        if out.len() == n {
            break;
        }
        if sep.is_none_or(|s| out.iter().all(|&d| !s.near(d, j))) {
            out.push(j);
        }
    }
    if out.len() < n {
        return Err(separation_error(sep, out.len(), n));
    }
    Ok(out)
}

fn check_count(rows: &CandidateRows, n: usize) -> Result<(), Error> {
    if n * rows.rows() <= rows.params() {
        return Err(Error::invalid(
            "poses",
            format!(
                "{n} poses give {} rows for {} parameters: plan at least {} poses",
                n * rows.rows(),
                rows.params(),
                rows.params() / rows.rows() + 1
            ),
        ));
    }
    if n > rows.len() {
        return Err(Error::invalid(
            "poses",
            format!("{n} poses asked from {} candidates", rows.len()),
        ));
    }
    Ok(())
}

/// The D-optimal plan: the greedy design and `starts − 1` random designs, each improved by
/// exchanges; the best by `log det M`. Deterministic for `options.seed`.
///
/// The greedy start and the random starts are independent searches: they run on two threads
/// (`std::thread::scope`), the random starts one after the other on the second, and the result
/// is the one the sequential order gives (the greedy design wins ties).
pub fn d_optimal(
    rows: &CandidateRows,
    options: &ExchangeOptions,
    sep: Option<&Separation>,
) -> Result<Design, Error> {
    check_count(rows, options.poses)?;
    let (greedy_start, random) = std::thread::scope(|scope| {
        let random =
            (options.starts > 1).then(|| scope.spawn(|| random_starts(rows, options, sep)));
        let greedy_start = greedy_exchange(rows, options, sep);
        let random = random.map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        (greedy_start, random)
    });
    let mut best = greedy_start?;
    let mut lds = vec![best.log_det];
    if let Some(random) = random {
        let (start_lds, polished) = random?;
        lds.extend(start_lds);
        if let Some(d) = polished.filter(|d| d.log_det > best.log_det) {
            best = Design {
                greedy_log_det: best.greedy_log_det,
                ..d
            };
        }
    }
    best.start_log_dets = lds;
    Ok(best)
}

/// Start 0: the greedy design over all candidates, improved by exchanges over all.
fn greedy_exchange(
    rows: &CandidateRows,
    options: &ExchangeOptions,
    sep: Option<&Separation>,
) -> Result<Design, Error> {
    let g = greedy(rows, options.poses, sep)?;
    let greedy_ld = log_det(&rows.information(&g)).unwrap_or(f64::NEG_INFINITY);
    let (indices, exchanges) = exchange(rows, &g, sep, options.max_exchanges)?;
    let ld = log_det(&rows.information(&indices)).unwrap_or(f64::NEG_INFINITY);
    Ok(Design {
        indices,
        log_det: ld,
        exchanges,
        start: 0,
        start_log_dets: Vec::new(),
        greedy_log_det: greedy_ld,
    })
}

/// Starts 1 … `starts − 1`: random designs improved by exchanges; `log det M` reached from each,
/// and the best of them polished (its `greedy_log_det` is left NaN for the caller to fill).
///
/// For a large candidate set they are exchanged on a pool of [`POOL`] candidates spread evenly
/// over it (cheap passes), and only the best of them is then polished by exchanges over all
/// candidates.
fn random_starts(
    rows: &CandidateRows,
    options: &ExchangeOptions,
    sep: Option<&Separation>,
) -> Result<(Vec<f64>, Option<Design>), Error> {
    let pool: Option<Vec<usize>> =
        (rows.len() > POOL + POOL / 2).then(|| (0..POOL).map(|i| i * rows.len() / POOL).collect());
    let pooled = pool
        .as_ref()
        .map(|idx| (rows.subset(idx), sep.map(|s| s.subset(idx))));
    let (r0, s0) = match &pooled {
        Some((r, s)) => (r, s.as_ref()),
        None => (rows, sep),
    };
    let mut lds = Vec::with_capacity(options.starts.saturating_sub(1));
    let mut best_random: Option<(f64, Vec<usize>, usize, usize)> = None;
    for s in 1..options.starts.max(1) {
        let start = random_start(r0, options.poses, options.seed, 1000 + s as u64, s0)?;
        let (d, made) = exchange(r0, &start, s0, options.max_exchanges)?;
        let ld = log_det(&r0.information(&d)).unwrap_or(f64::NEG_INFINITY);
        lds.push(ld);
        if best_random.as_ref().is_none_or(|b| ld > b.0) {
            best_random = Some((ld, d, made, s));
        }
    }
    let Some((_, d, made, s)) = best_random else {
        return Ok((lds, None));
    };
    let (indices, more) = match &pool {
        Some(idx) => {
            let full: Vec<usize> = d.iter().map(|&i| idx[i]).collect();
            exchange(rows, &full, sep, options.max_exchanges)?
        }
        None => (d, 0),
    };
    let ld = log_det(&rows.information(&indices)).unwrap_or(f64::NEG_INFINITY);
    let design = Design {
        indices,
        log_det: ld,
        exchanges: made + more,
        start: s,
        start_log_dets: Vec::new(),
        greedy_log_det: f64::NAN,
    };
    Ok((lds, Some(design)))
}
