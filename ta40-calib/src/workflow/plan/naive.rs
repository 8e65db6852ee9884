//! The reference for the exchange's rank-k updates: the same DETMAX rule ([`super::detmax`])
//! with every determinant recomputed from scratch (a `p × p` Cholesky per candidate and step).
//! For the tests (same design as the fast exchange) and the benchmark's same-run ratio only.

use super::criteria::log_det;
use super::detmax::MIN_GAIN;
use super::rows::CandidateRows;
use nalgebra::DMatrix;

fn with(m: &DMatrix<f64>, rows: &CandidateRows, j: usize, sign: f64) -> DMatrix<f64> {
    let xt = rows.view_t(j);
    let mut out = m.clone();
    out.gemm(sign, &xt, &xt.transpose(), 1.0);
    out
}

/// DETMAX exchanges from `start` (no separation constraint), recomputing `log det` for every
/// trial: the design (sorted) and the number of exchanges.
pub fn exchange(
    rows: &CandidateRows,
    start: &[usize],
    max_exchanges: usize,
) -> (Vec<usize>, usize) {
    let mut design = start.to_vec();
    let mut member = vec![false; rows.len()];
    design.iter().for_each(|&d| member[d] = true);
    let mut m = rows.information(&design);
    let mut made = 0;
    while made < max_exchanges {
        let Some(base) = log_det(&m) else { break };
        let mut add: Option<(usize, f64)> = None;
        for j in (0..rows.len()).filter(|&j| !member[j]) {
            let g = log_det(&with(&m, rows, j, 1.0)).unwrap_or(f64::NEG_INFINITY);
            if add.is_none_or(|(_, b)| g > b) {
                add = Some((j, g));
            }
        }
        let Some((a, with_a)) = add else { break };
        let plus = with(&m, rows, a, 1.0);
        design.push(a);
        let mut remove: Option<(usize, f64)> = None;
        for (pos, &i) in design.iter().enumerate() {
            if let Some(l) = log_det(&with(&plus, rows, i, -1.0)) {
                if remove.is_none_or(|(_, b)| l > b) {
                    remove = Some((pos, l));
                }
            }
        }
        match remove {
            Some((pos, l)) if design[pos] != a && l - base > MIN_GAIN && with_a.is_finite() => {
                let r = design.swap_remove(pos);
                member[r] = false;
                member[a] = true;
                m = with(&plus, rows, r, -1.0);
                made += 1;
            }
            _ => {
                design.pop();
                break;
            }
        }
    }
    design.sort_unstable();
    (design, made)
}
