//! Incremental QR of a tall least-squares system `[A | b]`, row block by row block, with
//! nalgebra's Householder QR.
//!
//! Only the (n+1)×(n+1) triangular factor is kept: each block of rows is stacked under the
//! current triangle and refactorised, `[R; block] = Q'·R'`. Memory does not grow with the number
//! of rows and the work is linear in the number of measured poses. The orthogonal factor is never
//! formed. Householder QR is backward stable column by column, so the column scaling applied
//! afterwards (`R·D⁻¹` is the factor of `A·D⁻¹`) loses nothing.

use nalgebra::{DMatrix, DVector};

/// Rows buffered before they are folded into the triangle (a block of 256 × 31 f64 fits L2).
const BLOCK_ROWS: usize = 256;

/// The accumulating factor.
pub(crate) struct IncrementalQr {
    /// Columns of `[A | b]`: unknowns + 1.
    w: usize,
    /// `[R | Qᵀb]` stacked over the pending rows: the first `w` rows hold the triangle, the next
    /// `filled` rows the block not yet folded in.
    stack: DMatrix<f64>,
    filled: usize,
}

/// `[A | b] = Q·[R  c; 0  ρ]`: `R` upper triangular (n×n), `c = (Qᵀb)[..n]`,
/// `rest = ρ² = ‖b − A·x_ls‖²` for the least-squares solution `x_ls`.
pub(crate) struct Triangular {
    pub r: DMatrix<f64>,
    pub c: DVector<f64>,
    pub rest: f64,
}

impl IncrementalQr {
    pub fn new(unknowns: usize) -> Self {
        let w = unknowns + 1;
        IncrementalQr {
            w,
            stack: DMatrix::zeros(w + BLOCK_ROWS, w),
            filled: 0,
        }
    }

    /// Appends the row `a·x = b` (`a` has the number of unknowns given to [`Self::new`]).
    #[inline]
    pub fn push_row(&mut self, a: impl IntoIterator<Item = f64>, b: f64) {
        let i = self.w + self.filled;
        let mut n = 0;
        for (k, v) in a.into_iter().enumerate() {
            self.stack[(i, k)] = v;
            n = k + 1;
        }
        debug_assert_eq!(n, self.w - 1);
        self.stack[(i, self.w - 1)] = b;
        self.filled += 1;
        if self.filled == BLOCK_ROWS {
            self.flush();
        }
    }

    /// Folds the pending rows into the triangle: QR of `[R; block]`, keep the new `R`.
    fn flush(&mut self) {
        let (w, m) = (self.w, self.filled);
        if m == 0 {
            return;
        }
        let used = self.stack.rows(0, w + m).into_owned();
        let r = used.qr().r();
        self.stack.view_mut((0, 0), (w, w)).copy_from(&r);
        self.filled = 0;
    }

    pub fn finish(mut self) -> Triangular {
        self.flush();
        let (w, n) = (self.w, self.w - 1);
        let r = self.stack.view((0, 0), (n, n)).upper_triangle();
        let c = DVector::from_fn(n, |i, _| self.stack[(i, n)]);
        let rho = self.stack[(n, n)];
        debug_assert!(w == n + 1);
        Triangular {
            r,
            c,
            rest: rho * rho,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against nalgebra's dense QR and SVD solution on a random tall system.
    #[test]
    fn matches_dense_least_squares() {
        let (m, n) = (1000, 7);
        let mut seed = 1u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let a = DMatrix::from_fn(m, n, |_, _| rnd());
        let b = DVector::from_fn(m, |_, _| rnd());
        let mut qr = IncrementalQr::new(n);
        for i in 0..m {
            qr.push_row((0..n).map(|j| a[(i, j)]), b[i]);
        }
        let t = qr.finish();
        let x = t.r.clone().solve_upper_triangular(&t.c).unwrap();
        let x_ref = a.clone().svd(true, true).solve(&b, 1e-14).unwrap();
        assert!((&x - &x_ref).norm() < 1e-12 * x_ref.norm());
        let rest_ref = (&a * &x_ref - &b).norm_squared();
        assert!((t.rest - rest_ref).abs() < 1e-10 * rest_ref);
        // RᵀR = AᵀA.
        let ata = a.transpose() * &a;
        assert!((t.r.transpose() * &t.r - &ata).norm() < 1e-10 * ata.norm());
    }

    #[test]
    fn fewer_rows_than_unknowns() {
        let mut qr = IncrementalQr::new(3);
        qr.push_row([1.0, 2.0, 3.0], 1.0);
        let t = qr.finish();
        // One row: rank 1, the other diagonal entries vanish to rounding.
        assert!(t.r[(1, 1)].abs() < 1e-14 && t.r[(2, 2)].abs() < 1e-14);
        assert!((t.r[(0, 0)].abs() - 1.0).abs() < 1e-15 && (t.r[(0, 2)].abs() - 3.0).abs() < 1e-15);
        assert!(t.rest.abs() < 1e-28, "{}", t.rest);
    }
}
