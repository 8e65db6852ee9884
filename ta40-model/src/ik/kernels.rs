//! Small 3×3 and angle kernels shared by the generated analytic IK solvers (`pieper`,
//! `three_parallel`): inlined into their straight-line code.

/// A row-major 3×3 matrix.
pub(crate) type M3 = [[f64; 3]; 3];

/// `(x, y)/‖(x, y)‖` scaled first, so that tiny (near-singular but non-zero) pairs keep their
/// direction; `(1, 0)` for an exact zero.
#[inline(always)]
pub(crate) fn unit(x: f64, y: f64) -> (f64, f64) {
    let m = x.abs().max(y.abs());
    if m == 0.0 || !m.is_finite() {
        return (1.0, 0.0);
    }
    let (x, y) = (x / m, y / m);
    let inv = 1.0 / (x * x + y * y).sqrt();
    (x * inv, y * inv)
}

/// `[[c, −s·cα, s·sα], [s, c·cα, −c·sα], [0, sα, cα]]`: Rz(θ)·Rx(α).
#[inline(always)]
pub(crate) fn rzrx(c: f64, s: f64, ca: f64, sa: f64) -> M3 {
    [[c, -s * ca, s * sa], [s, c * ca, -c * sa], [0.0, sa, ca]]
}

/// `a·b`.
#[inline(always)]
pub(crate) fn mul3(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

/// One joint angle by atan2 from an (unnormalised) cosine/sine pair.
#[inline(always)]
pub(crate) fn angle(c: f64, s: f64) -> f64 {
    libm::atan2(s, c)
}
