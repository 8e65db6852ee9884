//! The per-target elimination (Raghavan & Roth 1990/1993; Manocha & Canny 1994, IEEE T-RA
//! 10(5), §III–IV): the right-hand side fitted in θ1, θ2, its constant term moved to the left,
//! θ1 and θ2 eliminated by the left null space of `Q`, the half-angle substitution and the
//! degree-24 determinant solved as a 24×24 companion eigenproblem.

use super::fit::{basis, eval2, fit2, point_dir, rz, EQ};
use super::General6r;
use nalgebra::{Complex, Matrix4, SMatrix, SVector, Schur, Vector3, SVD};

/// `(1, sin ψ, cos ψ)·(1 + x²)` with `x = tan(ψ/2)`: `(1 + x², 2x, 1 − x²)`, as coefficients of
/// `x⁰, x¹, x²` per basis function.
pub const HALF_ANGLE: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [0.0, 2.0, 0.0], [1.0, 0.0, -1.0]];

/// A leading coefficient with a reciprocal condition number below this is not inverted.
const MIN_RCOND: f64 = 1e-13;
/// An eigenvalue is taken as (nearly) real when its imaginary part is below this times
/// `1 + |λ|`: a close real root pair may come out as a complex pair under rounding, and the
/// back-substitution's FK check and Newton polish reject what is not a solution.
const REAL_TOL: f64 = 1e-3;

pub(super) type M14x14 = SMatrix<f64, EQ, EQ>;
pub(super) type M12 = SMatrix<f64, 12, 12>;

/// What the elimination leaves for the back-substitution of one target.
pub(super) struct Eliminated {
    /// The left-hand side with the right-hand side's constant moved over: `P'(ψ3, ψ4, ψ5)`,
    /// trilinear coefficients (`fit::fit3` layout).
    pub p: [[f64; 27]; EQ],
    /// The SVD of `Q`, the right-hand side's coefficients of the 8 non-constant monomials of
    /// θ1, θ2 (column `3a + b − 1` for basis indices a of θ1, b of θ2): the least-squares θ1,
    /// θ2 of every root.
    pub q_svd: SVD<f64, nalgebra::Const<EQ>, nalgebra::Const<8>>,
    /// `N·P'`: 6 equations, rows of the left null space of `Q` times `P'`.
    pub np: [[f64; 27]; 6],
    /// The target in DH frames, `M = B⁻¹·X·T_tool⁻¹`.
    pub m: Matrix4<f64>,
}

/// The right-hand side at θ1, θ2: `T_2⁻¹ T_1⁻¹ M C_6⁻¹` on the origin and `ẑ`.
fn rhs(g: &General6r, m: &Matrix4<f64>) -> [[f64; 9]; EQ] {
    let h = m * g.c6_inv;
    let (ho, hz) = point_dir(&h, &Vector3::zeros(), &Vector3::z());
    fit2(|t1, t2| {
        let t = g.c_inv[1] * rz(-t2) * g.c_inv[0] * rz(-t1);
        let (p, l) = point_dir(&t, &ho, &hz);
        super::fit::equations(&p, &l, g.scale)
    })
}

/// Steps 1–3: `P'`, `Q` and `N·P'` for the target `m` (DH frame 0 to DH frame 6).
pub(super) fn eliminate(g: &General6r, m: &Matrix4<f64>) -> Eliminated {
    let r = rhs(g, m);
    let mut p = g.lhs;
    let mut q = SMatrix::<f64, EQ, 8>::zeros();
    for e in 0..EQ {
        p[e][0] -= r[e][0];
        for k in 1..9 {
            q[(e, k - 1)] = r[e][k];
        }
    }
    // The left null space of Q (14×8, rank 8 for a general target): the left singular vectors
    // of the square [Q | 0] whose singular values are the 6 smallest (nalgebra's SVD of the
    // padded matrix gives the full 14×14 U; the order is sorted here, not assumed).
    let mut padded = M14x14::zeros();
    padded.fixed_view_mut::<EQ, 8>(0, 0).copy_from(&q);
    let svd = padded.svd(true, false);
    let u = svd.u.expect("U requested");
    let mut order: [usize; EQ] = core::array::from_fn(|i| i);
    order.sort_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]));
    let mut np = [[0.0; 27]; 6];
    for (row, &col) in np.iter_mut().zip(&order[..6]) {
        for (k, v) in row.iter_mut().enumerate() {
            *v = (0..EQ).map(|e| u[(e, col)] * p[e][k]).sum();
        }
    }
    Eliminated {
        p,
        q_svd: q.svd(true, true),
        np,
        m: *m,
    }
}

/// The 12×12 matrix of the 6 equations and the 6 multiplied by `x4`, in the monomials
/// `x4^i x5^j` (column `3i + j`, i ≤ 3, j ≤ 2), from 6 equations' coefficients `c[r][3i + j]`
/// of `x4^i x5^j` (i, j ≤ 2).
fn sylvester(c: &[[f64; 9]; 6]) -> M12 {
    let mut s = M12::zeros();
    for r in 0..6 {
        for k in 0..9 {
            s[(r, k)] = c[r][k];
            s[(r + 6, k + 3)] = c[r][k];
        }
    }
    s
}

/// `(1, sin, cos)` products of ψ4, ψ5 (index `3b + c`) to polynomials in x4, x5 (`3i + j`).
fn to_half_angle(c: &[f64; 9]) -> [f64; 9] {
    let mut out = [0.0; 9];
    for b in 0..3 {
        for cc in 0..3 {
            let v = c[3 * b + cc];
            if v == 0.0 {
                continue;
            }
            for i in 0..3 {
                for j in 0..3 {
                    out[3 * i + j] += v * HALF_ANGLE[b][i] * HALF_ANGLE[cc][j];
                }
            }
        }
    }
    out
}

/// `Σ(ψ3)`: the 12×12 matrix at a value of ψ3 (steps 4–5), from `(1, sin ψ3, cos ψ3)`.
pub(super) fn sigma_at(e: &Eliminated, psi3: f64) -> M12 {
    let b3 = basis(psi3);
    let mut c = [[0.0; 9]; 6];
    for (cr, row) in c.iter_mut().zip(&e.np) {
        let mut v = [0.0; 9];
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = (0..3).map(|a| row[9 * a + k] * b3[a]).sum();
        }
        *cr = to_half_angle(&v);
    }
    sylvester(&c)
}

/// `Σ_k`, the coefficient of `x3^k` of `Σ(x3)` (`x3 = tan(ψ3/2)`, denominators cleared).
fn sigma_coefficients(e: &Eliminated) -> [M12; 3] {
    let mut c = [[[0.0; 9]; 6]; 3];
    for (r, row) in e.np.iter().enumerate() {
        for a in 0..3 {
            let mut v = [0.0; 9];
            v.copy_from_slice(&row[9 * a..9 * a + 9]);
            let h = to_half_angle(&v);
            for k in 0..3 {
                for (m, hm) in h.iter().enumerate() {
                    c[k][r][m] += HALF_ANGLE[a][k] * hm;
                }
            }
        }
    }
    [sylvester(&c[0]), sylvester(&c[1]), sylvester(&c[2])]
}

fn rcond(m: &M12) -> f64 {
    let s = m.singular_values();
    let (lo, hi) = s.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    if hi > 0.0 {
        lo / hi
    } else {
        0.0
    }
}

/// A leading coefficient this well conditioned is used without looking at the others.
const GOOD_RCOND: f64 = 1e-6;
/// Total QR iterations allowed to nalgebra's real Schur form of the 24×24 companion (a few per
/// eigenvalue converge; without a limit a matrix it cannot deflate would loop forever).
const SCHUR_ITERATIONS: usize = 3000;

/// The eigenvalues `y` of `A0 + A1 y + A2 y²` by its companion matrix; `None` when `A2` cannot
/// be inverted or the Schur iteration does not converge. `y = s·z` with
/// `s = √(‖A0‖/‖A2‖)` first (the scaling of Fan, Lin & Van Dooren 2004: both end
/// coefficients of equal norm, which keeps the companion's entries balanced).
fn companion_roots(a0: &M12, a1: &M12, a2: &M12) -> Option<SVector<Complex<f64>, 24>> {
    let (n0, n2) = (a0.norm(), a2.norm());
    if !(n0 > 0.0 && n2 > 0.0) {
        return None;
    }
    let sc = (n0 / n2).sqrt();
    let lu = (a2 * (sc * sc)).lu();
    let b0 = lu.solve(a0)?;
    let b1 = lu.solve(&(a1 * sc))?;
    if !(b0.iter().chain(b1.iter()).all(|v| v.is_finite())) {
        return None;
    }
    let mut c = SMatrix::<f64, 24, 24>::zeros();
    c.fixed_view_mut::<12, 12>(0, 12)
        .copy_from(&M12::identity());
    c.fixed_view_mut::<12, 12>(12, 0).copy_from(&(-b0));
    c.fixed_view_mut::<12, 12>(12, 12).copy_from(&(-b1));
    let schur = Schur::try_new(c, f64::EPSILON, SCHUR_ITERATIONS)?;
    Some(schur.complex_eigenvalues() * Complex::new(sc, 0.0))
}

/// The (nearly) real roots of `det Σ(x3) = 0` as values of ψ3 (step 4), at most 24.
///
/// `Σ(x) = Σ0 + Σ1 x + Σ2 x²` is linearised as `y·[v; y v] = [0 I; −A2⁻¹A0 −A2⁻¹A1]·[v; y v]`
/// in a variable whose leading coefficient `A2` is well conditioned: `y = x3` (A2 = Σ2),
/// `y = 1/x3` (A2 = Σ0; a root at ψ3 = π is y = 0), or the Möbius shift
/// `x3 = (y + t)/(1 − t y)` (ψ3 = 2 atan y + 2 atan t) — the best conditioned first, the next
/// if the eigenvalue iteration fails. The eigenvalues are those of nalgebra's real Schur form.
pub(super) fn psi3_roots(e: &Eliminated, out: &mut Vec<f64>) {
    let [s0, s1, s2] = sigma_coefficients(e);
    let t = (0.61f64 / 2.0).tan();
    // Σ(x)(1 − t y)² with x = (y + t)/(1 − t y).
    let mobius = (
        s0 + s1 * t + s2 * (t * t),
        s0 * (-2.0 * t) + s1 * (1.0 - t * t) + s2 * (2.0 * t),
        s0 * (t * t) - s1 * t + s2,
    );
    let choices = [(s0, s1, s2), (s2, s1, s0), mobius];
    let mut order = [(rcond(&s2), 0usize), (0.0, 1), (0.0, 2)];
    if order[0].0 < GOOD_RCOND {
        order[1].0 = rcond(&s0);
        order[2].0 = rcond(&choices[2].2);
        order.sort_by(|a, b| b.0.total_cmp(&a.0));
    }
    for &(rc, best) in &order {
        if rc.is_nan() || rc <= MIN_RCOND {
            continue;
        }
        let (a0, a1, a2) = &choices[best];
        let Some(ev) = companion_roots(a0, a1, a2) else {
            continue;
        };
        for l in ev.iter() {
            if !(l.re.is_finite() && l.im.is_finite()) || l.im.abs() > REAL_TOL * (1.0 + l.norm()) {
                continue;
            }
            let y = l.re;
            out.push(match best {
                0 => 2.0 * y.atan(),
                1 => 2.0 * 1.0f64.atan2(y),
                _ => 2.0 * y.atan() + 2.0 * t.atan(),
            });
        }
        return;
    }
}

/// The right-hand side's θ1, θ2 monomials are read back by least squares (step 5).
pub(super) fn theta12(e: &Eliminated, b: &[f64; EQ]) -> Option<(f64, f64)> {
    let rhs = SVector::<f64, EQ>::from_column_slice(b);
    let v = e.q_svd.solve(&rhs, 1e-12).ok()?;
    // Basis index 3a + b − 1: s2 = 1 − 1, c2 = 2 − 1, s1 = 3 − 1, c1 = 6 − 1.
    let (s1, c1, s2, c2) = (v[2], v[5], v[0], v[1]);
    Some((s1.atan2(c1), s2.atan2(c2)))
}

/// The right-hand side's interpolant at θ1, θ2 ([`General6r::interpolation_error`] compares
/// it with the direct product).
pub(super) fn rhs_values(g: &General6r, m: &Matrix4<f64>, t1: f64, t2: f64) -> [f64; EQ] {
    eval2(&rhs(g, m), t1, t2)
}
