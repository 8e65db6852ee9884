//! Sine and cosine of all of a chain's joint angles at once, bit for bit `libm::sincos`.
//!
//! The generated FK needs `(sin, cos)` of every revolute joint; six scalar `libm::sincos` calls
//! were half of its time. [`sin_cos_array`] evaluates musl's algorithm (the one the `libm` crate
//! ports: `__rem_pio2`'s first Cody–Waite round and the `__sin`/`__cos` kernels) on four angles
//! per AVX2 register, with the same operations in the same order (no FMA, which would round
//! differently), so every lane equals `libm::sincos` to the last bit:
//!
//! * the quadrant `n` is musl's: its high-word thresholds for |x| ≤ 9π/4, `rint(x·2/π)` above
//!   (for |x| ≤ 9π/4 musl's special cases compute `x − n·π/2₁ − n·π/2₁ₜ` exactly as the first
//!   round does), and no reduction for |x| ≲ π/4, where musl's `__sin` takes its `iy = 0` form
//!   and |x| < 2⁻²⁶·⁵ returns `(x, 1)`;
//! * a lane that would need more (|x| ≥ 2²⁰, not finite, or `|y₀| < |x|·2⁻¹⁶` — a superset of
//!   musl's "second round needed" test, `e(x) − e(y₀) > 16`) is recomputed by `libm::sincos`.
//!
//! So the result never depends on the CPU: without AVX2 (or off x86-64) every lane is
//! `libm::sincos`. The tests compare all lanes with `libm::sincos` bit for bit over millions
//! of angles.

/// `(sin x_i, cos x_i)` for every entry of `x`, each equal to `libm::sincos(x_i)` bit for bit.
///
/// Uses AVX2 when the CPU has it (runtime detection; std caches the answer in a static), else
/// calls `libm::sincos` per entry.
#[inline]
pub fn sin_cos_array<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            return unsafe { sin_cos_array_avx2(x) };
        }
    }
    sin_cos_array_libm(x)
}

/// [`sin_cos_array`] by one `libm::sincos` call per entry (the reference, and the fallback).
#[inline]
pub fn sin_cos_array_libm<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    for i in 0..N {
        (s[i], c[i]) = libm::sincos(x[i]);
    }
    (s, c)
}

/// Whether the AVX2 path can run (`is_x86_feature_detected!`, answered from std's cache after
/// the first call; a compile-time answer when the crate is built with AVX2 enabled).
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx2() -> bool {
    cfg!(target_feature = "avx2") || std::arch::is_x86_feature_detected!("avx2")
}

/// [`sin_cos_array`] on AVX2, four angles per register; inlines into AVX2 callers (the
/// generated FK's AVX2 copy) so the results stay in registers.
///
/// # Safety
/// The CPU must support AVX2 ([`has_avx2`]).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2")]
pub unsafe fn sin_cos_array_avx2<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    use core::arch::x86_64::{_mm256_loadu_pd, _mm256_storeu_pd};
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    let mut k = 0;
    while k < N {
        let m = if N - k < 4 { N - k } else { 4 };
        let mut lanes = [0.0; 4];
        lanes[..m].copy_from_slice(&x[k..k + m]);
        let (vs, vc, redo) = avx2::sin_cos4(_mm256_loadu_pd(lanes.as_ptr()));
        let (mut ls, mut lc) = ([0.0; 4], [0.0; 4]);
        _mm256_storeu_pd(ls.as_mut_ptr(), vs);
        _mm256_storeu_pd(lc.as_mut_ptr(), vc);
        s[k..k + m].copy_from_slice(&ls[..m]);
        c[k..k + m].copy_from_slice(&lc[..m]);
        if redo & ((1 << m) - 1) != 0 {
            for j in 0..m {
                if redo & (1 << j) != 0 {
                    (s[k + j], c[k + j]) = libm::sincos(x[k + j]);
                }
            }
        }
        k += 4;
    }
    (s, c)
}

#[cfg(target_arch = "x86_64")]
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
mod avx2 {
    use core::arch::x86_64::*;

    // musl's constants (src/math/__rem_pio2.c, __sin.c, __cos.c), as the `libm` crate has them.
    /// 1.5·2⁵²: adding and subtracting it rounds to an integer (round to nearest).
    const TO_INT: f64 = 6755399441055744.0;
    const INV_PIO2: f64 = 6.36619772367581382433e-01;
    /// The first 33 bits of π/2 (n·PIO2_1 is exact for |n| < 2²⁰) and the rest.
    const PIO2_1: f64 = 1.57079632673412561417e+00;
    const PIO2_1T: f64 = 6.07710050650619224932e-11;
    const S1: f64 = -1.66666666666666324348e-01;
    const S2: f64 = 8.33333333332248946124e-03;
    const S3: f64 = -1.98412698298579493134e-04;
    const S4: f64 = 2.75573137070700676789e-06;
    const S5: f64 = -2.50507602534068634195e-08;
    const S6: f64 = 1.58969099521155010221e-10;
    const C1: f64 = 4.16666666666666019037e-02;
    const C2: f64 = -1.38888888888741095749e-03;
    const C3: f64 = 2.48015872894767294178e-05;
    const C4: f64 = -2.75573143513906633035e-07;
    const C5: f64 = 2.08757232129817482790e-09;
    const C6: f64 = -1.13596475577881948265e-11;
    /// Lanes at or above this |x| go to `libm::sincos` (musl's first round covers |x| < 2²⁰·π/2).
    const BOUND: f64 = 1048576.0;

    /// A broadcast constant.
    #[inline(always)]
    unsafe fn k(v: f64) -> __m256d {
        _mm256_set1_pd(v)
    }

    /// The smallest double whose high 32 bits exceed `h`: `|x| < above(h)` ⟺ high(|x|) ≤ h,
    /// musl's `ix <= h` tests as floating-point compares.
    #[inline(always)]
    unsafe fn above(h: u64) -> __m256d {
        _mm256_set1_pd(f64::from_bits((h + 1) << 32))
    }

    /// sin and cos of four lanes, and the lanes (bit i = lane i) that must be redone by libm.
    #[inline(always)]
    pub(super) unsafe fn sin_cos4(x: __m256d) -> (__m256d, __m256d, i32) {
        let sign = k(-0.0);
        let one = k(1.0);
        let ax = _mm256_andnot_pd(sign, x);
        // sincos: |x| ~<= π/4 → no reduction; |x| < 2^-27·√2 → (x, 1).
        let small = _mm256_cmp_pd::<_CMP_LT_OQ>(ax, above(0x3fe921fb));
        let tiny = _mm256_cmp_pd::<_CMP_LT_OQ>(ax, above(0x3e46a09d));
        // __rem_pio2 for |x| ~<= 9π/4: n = ±1 up to 3π/4, ±2 up to 5π/4, ±3 up to 7π/4, else ±4.
        let m1 = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(ax, above(0x4002d97c)), one);
        let m2 = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(ax, above(0x400f6a7a)), one);
        let m3 = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(ax, above(0x4015fdbc)), one);
        let table = _mm256_cmp_pd::<_CMP_LT_OQ>(ax, above(0x401c463b));
        let n_table = _mm256_add_pd(_mm256_add_pd(one, m1), _mm256_add_pd(m2, m3));
        let n_table = _mm256_andnot_pd(small, n_table);
        let n_table = _mm256_or_pd(n_table, _mm256_and_pd(x, sign));
        // medium(): n = rint(x·2/π).
        let t = _mm256_add_pd(_mm256_mul_pd(x, k(INV_PIO2)), k(TO_INT));
        let n_rint = _mm256_sub_pd(t, k(TO_INT));
        let f_n = _mm256_blendv_pd(n_rint, n_table, table);
        // First round: y0 + y1 = x − n·π/2 to 85 bits.
        let r = _mm256_sub_pd(x, _mm256_mul_pd(f_n, k(PIO2_1)));
        let w = _mm256_mul_pd(f_n, k(PIO2_1T));
        let y0 = _mm256_sub_pd(r, w);
        let y1 = _mm256_sub_pd(_mm256_sub_pd(r, y0), w);
        // __sin(y0, y1, iy).
        let z = _mm256_mul_pd(y0, y0);
        let ww = _mm256_mul_pd(z, z);
        let rs = _mm256_add_pd(
            _mm256_add_pd(
                k(S2),
                _mm256_mul_pd(z, _mm256_add_pd(k(S3), _mm256_mul_pd(z, k(S4)))),
            ),
            _mm256_mul_pd(
                _mm256_mul_pd(z, ww),
                _mm256_add_pd(k(S5), _mm256_mul_pd(z, k(S6))),
            ),
        );
        let v = _mm256_mul_pd(z, y0);
        let half = k(0.5);
        // iy = 1: y0 − ((z·(y1/2 − v·r) − y1) − v·S1).
        let a = _mm256_sub_pd(_mm256_mul_pd(half, y1), _mm256_mul_pd(v, rs));
        let a = _mm256_sub_pd(_mm256_mul_pd(z, a), y1);
        let a = _mm256_sub_pd(a, _mm256_mul_pd(v, k(S1)));
        let sin_reduced = _mm256_sub_pd(y0, a);
        // iy = 0: y0 + v·(S1 + z·r).
        let sin_small = _mm256_add_pd(
            y0,
            _mm256_mul_pd(v, _mm256_add_pd(k(S1), _mm256_mul_pd(z, rs))),
        );
        let s = _mm256_blendv_pd(sin_reduced, sin_small, small);
        let s = _mm256_blendv_pd(s, x, tiny);
        // __cos(y0, y1).
        let rc = _mm256_add_pd(
            _mm256_mul_pd(
                z,
                _mm256_add_pd(
                    k(C1),
                    _mm256_mul_pd(z, _mm256_add_pd(k(C2), _mm256_mul_pd(z, k(C3)))),
                ),
            ),
            _mm256_mul_pd(
                _mm256_mul_pd(ww, ww),
                _mm256_add_pd(
                    k(C4),
                    _mm256_mul_pd(z, _mm256_add_pd(k(C5), _mm256_mul_pd(z, k(C6)))),
                ),
            ),
        );
        let hz = _mm256_mul_pd(half, z);
        let wc = _mm256_sub_pd(one, hz);
        let c = _mm256_add_pd(
            wc,
            _mm256_add_pd(
                _mm256_sub_pd(_mm256_sub_pd(one, wc), hz),
                _mm256_sub_pd(_mm256_mul_pd(z, rc), _mm256_mul_pd(y0, y1)),
            ),
        );
        let c = _mm256_blendv_pd(c, one, tiny);
        // Quadrant n & 3 from the low bits of n + 1.5·2⁵²: odd swaps, (n & 2) negates sin,
        // ((n + 1) & 2) negates cos.
        let nb = _mm256_castpd_si256(_mm256_add_pd(f_n, k(TO_INT)));
        let odd = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(nb));
        let s_q = _mm256_blendv_pd(s, c, odd);
        let c_q = _mm256_blendv_pd(c, s, odd);
        let two = _mm256_set1_epi64x(2);
        let s_neg = _mm256_slli_epi64::<62>(_mm256_and_si256(nb, two));
        let c_neg = _mm256_slli_epi64::<62>(_mm256_and_si256(
            _mm256_add_epi64(nb, _mm256_set1_epi64x(1)),
            two,
        ));
        let sin = _mm256_xor_pd(s_q, _mm256_castsi256_pd(s_neg));
        let cos = _mm256_xor_pd(c_q, _mm256_castsi256_pd(c_neg));
        // Lanes for libm: too large or not finite (unordered compare), or cancellation.
        let big = _mm256_cmp_pd::<_CMP_NLT_UQ>(ax, k(BOUND));
        let cancel = _mm256_cmp_pd::<_CMP_LT_OQ>(
            _mm256_andnot_pd(sign, y0),
            _mm256_mul_pd(ax, k(1.0 / 65536.0)),
        );
        let redo = _mm256_movemask_pd(_mm256_or_pd(big, cancel));
        (sin, cos, redo)
    }
}

#[cfg(test)]
mod tests {
    use super::{sin_cos_array, sin_cos_array_libm};
    use core::f64::consts::{FRAC_PI_4, PI};
    use ta40_core::SplitMix64;

    /// Compares one batch with `libm::sincos` bit for bit (the AVX2 path when the CPU has it).
    fn check<const N: usize>(x: [f64; N]) {
        let (s, c) = sin_cos_array(x);
        let (ls, lc) = sin_cos_array_libm(x);
        for i in 0..N {
            assert!(
                s[i].to_bits() == ls[i].to_bits() || (s[i].is_nan() && ls[i].is_nan()),
                "sin({:e}) = {:e}, libm {:e}",
                x[i],
                s[i],
                ls[i]
            );
            assert!(
                c[i].to_bits() == lc[i].to_bits() || (c[i].is_nan() && lc[i].is_nan()),
                "cos({:e}) = {:e}, libm {:e}",
                x[i],
                c[i],
                lc[i]
            );
        }
    }

    /// `n` batches of six angles from `f`, plus the same angles in batches of 1, 4 and 7.
    fn sweep(n: usize, seed: u64, mut f: impl FnMut(&mut SplitMix64) -> f64) {
        let mut rng = SplitMix64::new(seed);
        for _ in 0..n {
            let x: [f64; 7] = core::array::from_fn(|_| f(&mut rng));
            check([x[0], x[1], x[2], x[3], x[4], x[5]]);
            check(x);
            check([x[6]]);
            check([x[0], x[2], x[4], x[6]]);
        }
    }

    #[test]
    fn avx2_path_is_tested() {
        #[cfg(target_arch = "x86_64")]
        eprintln!("AVX2 path under test: {}", super::has_avx2());
    }

    #[test]
    fn joint_ranges_equal_libm() {
        // Every revolute range of the models in urdf/ (within ±2π) and beyond.
        sweep(200_000, 1, |r| (2.0 * r.next_unit() - 1.0) * 2.0 * PI);
        sweep(50_000, 2, |r| (2.0 * r.next_unit() - 1.0) * 20.0);
    }

    #[test]
    fn multiples_of_two_pi_equal_libm() {
        // A joint angle plus 2πk (continuous joints, k up to ±10⁴).
        sweep(100_000, 3, |r| {
            let k = (r.next_unit() * 2e4).floor() - 1e4;
            (2.0 * r.next_unit() - 1.0) * PI + 2.0 * PI * k
        });
    }

    #[test]
    fn quadrant_boundaries_equal_libm() {
        // Within a few thousand ulps of m·π/4 (musl's threshold bands, the n = rint switches, and
        // the cancellation next to multiples of π/2 that sends a lane to libm).
        sweep(100_000, 4, |r| {
            let m = (r.next_unit() * 200.0).floor() - 100.0;
            let base = m * FRAC_PI_4;
            let ulps = ((r.next_unit() - 0.5) * 8192.0) as i64;
            f64::from_bits((base.to_bits() as i64 + ulps) as u64)
        });
    }

    #[test]
    fn all_magnitudes_equal_libm() {
        // Random bit patterns with exponents from 2^-1074 to 2^40: tiny, small, medium, and the
        // |x| ≥ 2^20 lanes that libm recomputes.
        sweep(100_000, 5, |r| {
            let e = (r.next_unit() * 1114.0) as u64; // biased exponent 0 ..= 1113
            let bits = (r.next_u64() & 0x800f_ffff_ffff_ffff) | (e << 52);
            f64::from_bits(bits)
        });
    }

    #[test]
    fn special_values_equal_libm() {
        let t = f64::from_bits(0x3e46_a09e_0000_0000);
        check([
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -5e-324,
            t,
            -f64::from_bits(t.to_bits() - 1),
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]);
        check([f64::NAN, 1048576.0, -1048575.9999999999, 1e300, PI, -PI]);
        check([FRAC_PI_4, -FRAC_PI_4, PI / 2.0, 3.0 * PI / 2.0, 2.0 * PI, 9.0 * FRAC_PI_4]);
    }
}
