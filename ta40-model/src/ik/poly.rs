//! Real roots of low-degree polynomials and of trigonometric polynomials, for the analytic IK.
//!
//! The fast path is closed form (stable quadratic, trigonometric/Cardano cubic, Ferrari's
//! quartic through the largest root of its resolvent cubic), each root polished by Newton on the
//! original polynomial; [`companion_roots`] (eigenvalues of the companion matrix, nalgebra's
//! Schur decomposition) is the reference the tests compare it with and the fallback when the
//! closed form produces a non-finite value. [`trig_roots`] solves a degree-2 trigonometric
//! polynomial (Pieper's θ3 equation) through `u = tan(θ/2)` after a rotation of the variable
//! that keeps the root at `u = ∞` away, and polishes every root by Newton in θ itself.

// Matrix and polynomial code indexes rows and columns explicitly.
#![allow(clippy::needless_range_loop)]

use core::f64::consts::{FRAC_PI_2, PI};
use nalgebra::{Complex, DMatrix};

/// Relative size of a negative discriminant still taken as a double root: roots that the
/// rounding of a tangency turned into a complex pair with a tiny imaginary part. Callers verify
/// every candidate on their original equations.
pub const NEAR_DOUBLE: f64 = 1e-9;

/// Imaginary part (relative to max(1, |real part|)) below which [`quartic`] takes a complex
/// pair for a double root split by rounding (a tangency: elbow or shoulder singularity).
pub const NEAR_IMAG: f64 = 1e-5;

/// Real roots of `a x² + b x + c` (degree drops when `a` is negligible), near-double roots
/// included (see [`NEAR_DOUBLE`]).
#[inline]
pub fn quadratic(a: f64, b: f64, c: f64) -> ([f64; 2], usize) {
    quadratic_tol(a, b, c, NEAR_DOUBLE * (b * b + (4.0 * a * c).abs()))
}

/// As [`quadratic`], a negative discriminant down to `−neg_disc` giving the double root.
#[inline]
pub fn quadratic_tol(a: f64, b: f64, c: f64, neg_disc: f64) -> ([f64; 2], usize) {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return ([0.0; 2], 0);
    }
    if a.abs() <= 1e-14 * scale {
        if b.abs() <= 1e-14 * scale {
            return ([0.0; 2], 0);
        }
        return ([-c / b, 0.0], 1);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        if disc >= -neg_disc {
            return ([-b / (2.0 * a), 0.0], 1);
        }
        return ([0.0; 2], 0);
    }
    // Citardauq: no cancellation.
    let t = -0.5 * (b + b.signum_nonzero() * disc.sqrt());
    let r1 = t / a;
    let r2 = if t != 0.0 { c / t } else { r1 };
    ([r1, r2], 2)
}

trait SignumNonzero {
    fn signum_nonzero(self) -> f64;
}
impl SignumNonzero for f64 {
    #[inline]
    fn signum_nonzero(self) -> f64 {
        if self < 0.0 {
            -1.0
        } else {
            1.0
        }
    }
}

/// The largest real root of the monic cubic `x³ + a x² + b x + c`, Newton-polished.
#[inline]
pub fn cubic_largest(a: f64, b: f64, c: f64) -> f64 {
    let q = (a * a - 3.0 * b) / 9.0;
    let r = (2.0 * a * a * a - 9.0 * a * b + 27.0 * c) / 54.0;
    let q3 = q * q * q;
    let mut x = if r * r < q3 {
        // Three real roots −2√Q cos((θ + 2πk)/3) − a/3, θ ∈ [0, π]; the largest is k = 1
        // (its angle is in [2π/3, π], the most negative cosine).
        let th = (r / q3.sqrt()).clamp(-1.0, 1.0).acos();
        -2.0 * q.sqrt() * ((th + 2.0 * PI) / 3.0).cos() - a / 3.0
    } else {
        let big = -r.signum_nonzero() * (r.abs() + (r * r - q3).sqrt()).cbrt();
        let small = if big != 0.0 { q / big } else { 0.0 };
        big + small - a / 3.0
    };
    for _ in 0..3 {
        let f = ((x + a) * x + b) * x + c;
        let d = (3.0 * x + 2.0 * a) * x + b;
        if d == 0.0 {
            break;
        }
        let step = f / d;
        x -= step;
        if step.abs() <= 1e-16 * x.abs().max(1.0) {
            break;
        }
    }
    x
}

/// Real roots of `c[0] x⁴ + c[1] x³ + c[2] x² + c[3] x + c[4]` (lower degree when leading
/// coefficients vanish), each polished by Newton on the polynomial; near-double roots
/// included. At most 4, unordered.
pub fn quartic(c: [f64; 5]) -> ([f64; 4], usize) {
    let scale = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = [0.0; 4];
    if scale == 0.0 || !scale.is_finite() {
        return (out, 0);
    }
    if c[0].abs() <= 1e-13 * scale {
        return cubic_general([c[1], c[2], c[3], c[4]]);
    }
    let (b, cc, d, e) = (c[1] / c[0], c[2] / c[0], c[3] / c[0], c[4] / c[0]);
    // Depressed quartic y⁴ + p y² + q y + r, x = y − b/4.
    let sh = b / 4.0;
    let b2 = b * b;
    let p = cc - 3.0 * b2 / 8.0;
    let q = d - b * cc / 2.0 + b2 * b / 8.0;
    let r = e - b * d / 4.0 + b2 * cc / 16.0 - 3.0 * b2 * b2 / 256.0;
    let mut n = 0;
    let mut push = |y: f64, n: &mut usize| {
        if *n < 4 {
            out[*n] = y - sh;
            *n += 1;
        }
    };
    let pscale = p.abs().max(q.abs().powf(2.0 / 3.0)).max(r.abs().sqrt());
    // (y² + p/2 + m)² = 2m y² − q y + (m² + m p + p²/4 − r): perfect square on the right
    // when 8m³ + 8p m² + (2p² − 8r) m − q² = 0, whose largest root is > 0 unless q = 0.
    let m = if q != 0.0 {
        cubic_largest(p, p * p / 4.0 - r, -q * q / 8.0)
    } else {
        0.0
    };
    if m > 1e-14 * pscale && m.is_finite() {
        let s = (2.0 * m).sqrt();
        let t = q / (2.0 * s);
        // A factor's complex pair whose imaginary part is below NEAR_IMAG·max(1, |Re x|) is taken
        // as a double root split by rounding (callers verify every candidate).
        for (lin, cst) in [(s, p / 2.0 + m - t), (-s, p / 2.0 + m + t)] {
            let re = (-0.5 * lin - sh).abs().max(1.0);
            let neg = 4.0 * NEAR_IMAG * NEAR_IMAG * re * re;
            let (z, k) = quadratic_tol(1.0, lin, cst, neg);
            for &y in &z[..k] {
                push(y, &mut n);
            }
        }
    } else {
        // Biquadratic (q negligible): y² = z.
        let (z, k) = quadratic(1.0, p, r);
        for &zz in &z[..k] {
            if zz > 0.0 {
                let s = zz.sqrt();
                push(s, &mut n);
                push(-s, &mut n);
            } else if zz >= -NEAR_DOUBLE * pscale {
                push(0.0, &mut n);
            }
        }
    }
    // Polish on the original polynomial.
    for x in &mut out[..n] {
        *x = newton_poly(&c, *x);
    }
    if out[..n].iter().any(|v| !v.is_finite()) {
        return companion_real(&c);
    }
    (out, n)
}

/// Real roots of a cubic with general leading coefficient (degree may drop further).
fn cubic_general(c: [f64; 4]) -> ([f64; 4], usize) {
    let scale = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = [0.0; 4];
    if c[0].abs() <= 1e-13 * scale {
        let (r, k) = quadratic(c[1], c[2], c[3]);
        out[..k].copy_from_slice(&r[..k]);
        return (out, k);
    }
    let (a, b, cc) = (c[1] / c[0], c[2] / c[0], c[3] / c[0]);
    let x = cubic_largest(a, b, cc);
    // Deflate: x³ + a x² + b x + c = (x − r)(x² + (a + r) x + (b + (a + r) r)).
    let (qr, k) = quadratic(1.0, a + x, b + (a + x) * x);
    out[0] = x;
    let mut n = 1;
    for &v in &qr[..k] {
        out[n] = newton_poly(&c, v);
        n += 1;
    }
    (out, n)
}

/// Newton on a polynomial (coefficients from the highest degree), a few steps.
fn newton_poly(c: &[f64], mut x: f64) -> f64 {
    for _ in 0..4 {
        let (mut f, mut d) = (0.0, 0.0);
        for &k in c {
            d = d * x + f;
            f = f * x + k;
        }
        if d == 0.0 || !f.is_finite() {
            break;
        }
        let step = f / d;
        // A near-double root: Newton is slow and may wander; keep the closed form's value
        // unless the step is small.
        if step.abs() > 1e-3 * x.abs().max(1.0) {
            break;
        }
        x -= step;
        if step.abs() <= 1e-16 * x.abs().max(1.0) {
            break;
        }
    }
    x
}

/// All roots (complex) of `c[0] xᵏ + … + c[k]` as the eigenvalues of the companion matrix.
/// Leading zero coefficients are dropped.
pub fn companion_roots(c: &[f64]) -> Vec<Complex<f64>> {
    let scale = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let first = c.iter().position(|v| v.abs() > 1e-14 * scale);
    let Some(first) = first else {
        return Vec::new();
    };
    let c = &c[first..];
    let k = c.len() - 1;
    if k == 0 {
        return Vec::new();
    }
    let mut m = DMatrix::<f64>::zeros(k, k);
    for j in 0..k {
        m[(0, j)] = -c[j + 1] / c[0];
    }
    for i in 1..k {
        m[(i, i - 1)] = 1.0;
    }
    m.complex_eigenvalues().iter().copied().collect()
}

/// Real (and near-real) roots from [`companion_roots`], polished, at most 4.
pub fn companion_real(c: &[f64]) -> ([f64; 4], usize) {
    let mut out = [0.0; 4];
    let mut n = 0;
    for z in companion_roots(c) {
        if n < 4 && z.im.abs() <= 1e-6 * (1.0 + z.re.abs()) {
            out[n] = newton_poly(c, z.re);
            n += 1;
        }
    }
    (out, n)
}

/// The six coefficients of `P(θ) = p0 + p1 cos θ + p2 sin θ + p3 cos²θ + p4 cos θ sin θ + p5 sin²θ`.
pub type Trig2 = [f64; 6];

/// `P(θ)` and `P′(θ)` at `(cos θ, sin θ)`.
#[inline]
pub fn trig_eval(p: &Trig2, c: f64, s: f64) -> (f64, f64) {
    let f = p[0] + p[1] * c + p[2] * s + p[3] * c * c + p[4] * c * s + p[5] * s * s;
    let d = -p[1] * s + p[2] * c + 2.0 * (p[5] - p[3]) * c * s + p[4] * (c * c - s * s);
    (f, d)
}

/// The same polynomial in φ = θ − γ for γ = k·π/2 (k = 0…3): exact coefficient permutations.
#[inline]
fn trig_rotate(p: &Trig2, k: usize) -> Trig2 {
    match k % 4 {
        0 => *p,
        // θ = φ + π/2: cos θ = −sin φ, sin θ = cos φ.
        1 => [p[0], p[2], -p[1], p[5], -p[4], p[3]],
        // θ = φ + π: cos θ = −cos φ, sin θ = −sin φ.
        2 => [p[0], -p[1], -p[2], p[3], p[4], p[5]],
        // θ = φ + 3π/2: cos θ = sin φ, sin θ = −cos φ.
        _ => [p[0], -p[2], p[1], p[5], -p[4], p[3]],
    }
}

/// Roots θ ∈ (−π, π] of the trigonometric polynomial `p` (4 at most, up to [`TRIG_ROOTS`] when
/// rounding leaves near-duplicates apart by more than 1e-9 rad), polished by Newton in θ.
///
/// With `u = tan(φ/2)` the polynomial times `(1 + u²)²` is a quartic in u whose leading
/// coefficient is `P` at φ = π; the variable is first rotated by a multiple of π/2 so that this
/// value is the largest of the four, keeping every root at moderate |u|.
pub fn trig_roots(p: &Trig2) -> ([f64; TRIG_ROOTS], usize) {
    let (r, n) = trig_roots_cs(p);
    (r.map(|t| t.0), n)
}

/// [`trig_roots`] with each root's cosine and sine: `(θ, cos θ, sin θ)`, computed from
/// `u = tan(φ/2)` without trigonometric calls on the common path.
pub fn trig_roots_cs(p: &Trig2) -> ([(f64, f64, f64); TRIG_ROOTS], usize) {
    // P at θ = π, 3π/2, 0, π/2 is the u⁴ coefficient for rotations k = 0, 1, 2, 3.
    let at = [
        p[0] - p[1] + p[3],
        p[0] - p[2] + p[5],
        p[0] + p[1] + p[3],
        p[0] + p[2] + p[5],
    ];
    let mut k = 0;
    for i in 1..4 {
        if at[i].abs() > at[k].abs() {
            k = i;
        }
    }
    let r = trig_rotate(p, k);
    let quart = [
        r[0] - r[1] + r[3],
        2.0 * (r[2] - r[4]),
        2.0 * (r[0] - r[3]) + 4.0 * r[5],
        2.0 * (r[2] + r[4]),
        r[0] + r[1] + r[3],
    ];
    let (u, n) = quartic(quart);
    let mut out = [(0.0, 1.0, 0.0); TRIG_ROOTS];
    let mut m = 0;
    let pscale = p.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let gamma = k as f64 * FRAC_PI_2;
    for &ui in &u[..n] {
        // cos φ, sin φ from u, then θ = φ + kπ/2 (exact permutation).
        let w = 1.0 / (1.0 + ui * ui);
        let (cp, sp) = ((1.0 - ui * ui) * w, 2.0 * ui * w);
        let (mut c, mut s) = match k {
            0 => (cp, sp),
            1 => (-sp, cp),
            2 => (-cp, -sp),
            _ => (sp, -cp),
        };
        let mut th = 2.0 * libm::atan2(ui, 1.0) + gamma;
        let (f, d) = trig_eval(p, c, s);
        if d.abs() > NEAR_TANGENT * pscale {
            // One Newton step in θ (the root is already polished in u); cos and sin follow
            // to first order in the step (its square is below rounding).
            let step = f / d;
            if step.abs() < 1e-6 {
                th -= step;
                (c, s) = (c + s * step, s - c * step);
            }
            push_root(&mut out, &mut m, (th, c, s));
            continue;
        }
        // A double root (tangency: elbow or shoulder singularity) that rounding split or made
        // complex: P alone locates it to √ε only. Find the extremum θ* (P′ = 0, to rounding);
        // when P(θ*) is across zero the two roots are θ* ± √(−2P/P″) (then polished),
        // otherwise θ* is the double root. (At an exact tangency rounding may split it: two
        // roots ~√ε apart, both valid.)
        let th = polish(p, th);
        let mut ts = th;
        for _ in 0..4 {
            let (s, c) = ts.sin_cos();
            let d = trig_eval(p, c, s).1;
            let dd = trig_second(p, c, s);
            if dd == 0.0 || (d / dd).abs() > 1e-2 {
                break;
            }
            ts -= d / dd;
        }
        let (s, c) = ts.sin_cos();
        let f = trig_eval(p, c, s).0;
        let dd = trig_second(p, c, s);
        let (cands, nc) = if f * dd < 0.0 {
            let delta = (-2.0 * f / dd).sqrt();
            ([polish(p, ts - delta), polish(p, ts + delta)], 2)
        } else {
            ([ts, ts], 1)
        };
        // Only a refinement of this root (within 1e-5 rad) replaces it.
        let refined = cands[..nc].iter().any(|r| angle_between(*r, th) <= 1e-5);
        let roots = if refined {
            &cands[..nc]
        } else {
            core::slice::from_ref(&th)
        };
        for &r in roots {
            let (s, c) = r.sin_cos();
            push_root(&mut out, &mut m, (r, c, s));
        }
    }
    (out, m)
}

/// Newton on P in θ, a few guarded steps.
fn polish(p: &Trig2, mut th: f64) -> f64 {
    for _ in 0..3 {
        let (s, c) = th.sin_cos();
        let (f, d) = trig_eval(p, c, s);
        if d == 0.0 || (f / d).abs() > 1e-4 {
            break;
        }
        th -= f / d;
    }
    th
}

fn angle_between(a: f64, b: f64) -> f64 {
    let e = (a - b).rem_euclid(2.0 * PI);
    e.min(2.0 * PI - e)
}

/// Appends `(θ, cos θ, sin θ)` with θ wrapped into (−π, π] unless θ coincides (1e-9 rad) with a
/// root already there.
fn push_root(out: &mut [(f64, f64, f64); TRIG_ROOTS], m: &mut usize, r: (f64, f64, f64)) {
    let mut th = r.0.rem_euclid(2.0 * PI);
    if th > PI {
        th -= 2.0 * PI;
    }
    let new = out[..*m].iter().all(|o| angle_between(o.0, th) > 1e-9);
    if new && *m < TRIG_ROOTS {
        out[*m] = (th, r.1, r.2);
        *m += 1;
    }
}

/// Capacity of [`trig_roots`]' result: 4 roots, with room for rounding near-duplicates.
pub const TRIG_ROOTS: usize = 6;

/// `|P′| / max|p_i|` below which a root is treated as (part of) a double root.
pub const NEAR_TANGENT: f64 = 1e-3;

/// `P″(θ)`.
#[inline]
fn trig_second(p: &Trig2, c: f64, s: f64) -> f64 {
    -p[1] * c - p[2] * s + 2.0 * (p[5] - p[3]) * (c * c - s * s) - 4.0 * p[4] * c * s
}

/// Both solutions θ of `a cos θ + b sin θ = d` (one when tangent, none when |d| > √(a² + b²)
/// beyond [`NEAR_DOUBLE`]).
#[inline]
pub fn trig_linear(a: f64, b: f64, d: f64) -> ([f64; 2], usize) {
    let rho2 = a * a + b * b;
    if rho2 == 0.0 {
        return ([0.0; 2], 0);
    }
    let h2 = rho2 - d * d;
    if h2 < -NEAR_DOUBLE * rho2 {
        return ([0.0; 2], 0);
    }
    let phi = b.atan2(a);
    if h2 <= 0.0 {
        return ([phi, 0.0], 1);
    }
    let delta = h2.sqrt().atan2(d);
    ([phi + delta, phi - delta], 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly_from_roots(r: &[f64], lead: f64) -> [f64; 5] {
        let mut c = vec![lead];
        for &x in r {
            let mut n = vec![0.0; c.len() + 1];
            for (i, &v) in c.iter().enumerate() {
                n[i] += v;
                n[i + 1] -= v * x;
            }
            c = n;
        }
        while c.len() < 5 {
            c.insert(0, 0.0);
        }
        [c[0], c[1], c[2], c[3], c[4]]
    }

    fn sorted(v: &[f64]) -> Vec<f64> {
        let mut v = v.to_vec();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    }

    #[test]
    fn quartic_matches_roots_and_companion() {
        let cases: &[&[f64]] = &[
            &[1.0, 2.0, 3.0, 4.0],
            &[-3.0, -0.1, 0.2, 5.0],
            &[0.5, 0.5001, -2.0, 7.0],
            &[1e-3, 2e-3, 10.0, -10.0],
            &[0.0, 0.0, 1.0, -1.0],
            &[0.7, 0.7, -0.2, 3.0],
        ];
        for r in cases {
            for lead in [1.0, -2.5, 1e-3] {
                let c = poly_from_roots(r, lead);
                // Every root is found (a double root may come back once).
                for (name, (got, n)) in [
                    ("closed form", quartic(c)),
                    ("companion", companion_real(&c)),
                ] {
                    assert!(n >= 3, "{name} {r:?}: {n}");
                    for want in r.iter() {
                        let d = got[..n]
                            .iter()
                            .map(|g| (g - want).abs())
                            .fold(f64::INFINITY, f64::min);
                        assert!(
                            d < 1e-6 * (1.0 + want.abs()),
                            "{name} {r:?}: {:?}",
                            &got[..n]
                        );
                    }
                }
                if r.iter()
                    .enumerate()
                    .all(|(i, a)| r[..i].iter().all(|b| (a - b).abs() > 1e-3))
                {
                    assert_eq!(quartic(c).1, 4, "{r:?}");
                    let (got, n) = quartic(c);
                    for (a, b) in sorted(&got[..n]).iter().zip(&sorted(r)) {
                        assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{r:?}: {got:?}");
                    }
                }
            }
        }
        // Two real roots and a complex pair: (x² + 1)(x − 1)(x + 2).
        let c = [1.0, 1.0, -1.0, 1.0, -2.0];
        let (got, n) = quartic(c);
        assert_eq!(n, 2);
        assert_eq!(sorted(&got[..n]).len(), 2);
        // No real root: (x² + 1)(x² + 4).
        assert_eq!(quartic([1.0, 0.0, 5.0, 0.0, 4.0]).1, 0);
        // Degree drops.
        let (got, n) = quartic([0.0, 0.0, 1.0, -3.0, 2.0]);
        assert_eq!(sorted(&got[..n]), vec![1.0, 2.0]);
    }

    /// Angular distance from `want` to the nearest of `roots`.
    fn nearest(roots: &[f64], want: f64) -> f64 {
        roots
            .iter()
            .map(|x| angle_between(*x, want))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn trig_roots_found_everywhere_on_the_circle() {
        // P = (cos θ − cos a)(cos θ − cos b) + k·sin θ·… built from angles: use
        // P(θ) = (c − c1)(s − s2) style products with known roots.
        let mut worst = 0.0f64;
        for i in 0..200 {
            let t1 = -3.1 + 0.031 * i as f64;
            let t2 = 2.0 - 0.017 * i as f64;
            // (sin(θ − t1)) (sin(θ − t2)) = (s c1 − c s1)(s c2 − c s2)
            let (s1, c1) = t1.sin_cos();
            let (s2, c2) = t2.sin_cos();
            let p = [0.0, 0.0, 0.0, s1 * s2, -(c1 * s2 + s1 * c2), c1 * c2];
            let (r, n) = trig_roots(&p);
            for want in [t1, t2, t1 + PI, t2 + PI] {
                worst = worst.max(nearest(&r[..n], want));
            }
        }
        assert!(worst < 1e-7, "worst {worst:e}");
    }

    #[test]
    fn double_roots_are_located_to_rounding() {
        for i in 0..100 {
            let t1 = -3.0 + 0.06 * i as f64;
            let (s1, c1) = t1.sin_cos();
            // sin²(θ − t1), plus a rounding-size nudge either way.
            for nudge in [0.0, 1e-17, -1e-17] {
                let p = [nudge, 0.0, 0.0, s1 * s1, -2.0 * c1 * s1, c1 * c1];
                let (r, n) = trig_roots(&p);
                for want in [t1, t1 + PI] {
                    let d = nearest(&r[..n], want);
                    // An exact double root may come back split by rounding, ~√ε apart.
                    if nudge <= 0.0 {
                        assert!(d < 1e-8, "t1 = {t1}, nudge {nudge}: {:?} ({d:e})", &r[..n]);
                    }
                }
            }
        }
    }

    #[test]
    fn trig_linear_solves() {
        let (r, n) = trig_linear(1.0, 2.0, 1.5);
        assert_eq!(n, 2);
        for &t in &r[..n] {
            assert!((t.cos() + 2.0 * t.sin() - 1.5).abs() < 1e-14);
        }
        assert_eq!(trig_linear(1.0, 0.0, 1.5).1, 0);
        assert_eq!(trig_linear(1.0, 0.0, 1.0).1, 1);
    }
}
