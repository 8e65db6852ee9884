//! Numerical rank of a stacked Jacobian, as the identifiability oracles count it.

use nalgebra::DMatrix;

/// Rank after scaling columns to unit norm (columns below 1e-6 of the largest are zero),
/// singular values above 1e-6 of the largest (central-difference noise is ~1e-9).
pub fn scaled_rank(mut j: DMatrix<f64>) -> usize {
    let max = j.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    for mut c in j.column_iter_mut() {
        let n = c.norm();
        if n > 1e-6 * max {
            c /= n;
        } else {
            c.fill(0.0);
        }
    }
    let sv = j.singular_values();
    let smax = sv.max();
    sv.iter().filter(|&&s| s > 1e-6 * smax).count()
}
