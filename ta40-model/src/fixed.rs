//! Fixed-size arrays and matrices as associated types, on stable Rust.

use nalgebra::{DMatrix, SMatrix};

/// A fixed-length `f64` array (`[f64; N]`): joint values, error vectors.
pub trait FixedVector:
    Copy + core::fmt::Debug + PartialEq + AsRef<[f64]> + AsMut<[f64]> + 'static
{
    /// Number of entries.
    const LEN: usize;
    /// All zeros.
    fn zeros() -> Self;
    /// `None` when the slice length is not [`Self::LEN`].
    fn from_slice(s: &[f64]) -> Option<Self>;
}

impl<const N: usize> FixedVector for [f64; N] {
    const LEN: usize = N;
    fn zeros() -> Self {
        [0.0; N]
    }
    fn from_slice(s: &[f64]) -> Option<Self> {
        s.try_into().ok()
    }
}

/// A fixed-size `f64` matrix (`SMatrix<f64, R, C>`): Jacobians.
pub trait FixedMatrix: Clone + core::fmt::Debug + PartialEq + 'static {
    /// Rows.
    const ROWS: usize;
    /// Columns.
    const COLS: usize;
    /// All zeros.
    fn zeros() -> Self;
    /// Entries in column-major order.
    fn as_slice(&self) -> &[f64];
    /// The same matrix with a dynamic size.
    fn to_dmatrix(&self) -> DMatrix<f64> {
        DMatrix::from_column_slice(Self::ROWS, Self::COLS, self.as_slice())
    }
}

impl<const R: usize, const C: usize> FixedMatrix for SMatrix<f64, R, C> {
    const ROWS: usize = R;
    const COLS: usize = C;
    fn zeros() -> Self {
        SMatrix::zeros()
    }
    fn as_slice(&self) -> &[f64] {
        self.as_slice()
    }
}
