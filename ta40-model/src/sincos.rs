//! Sine and cosine of all of a chain's joint angles at once (AVX2 + FMA), within 1 ulp of
//! `libm::sincos`.
//!
//! The generated FK needs `(sin, cos)` of every revolute joint; six scalar `libm::sincos` calls
//! were about three quarters of its time (`perf record`). [`sin_cos_array_fma`] evaluates four
//! angles per AVX2 register with musl's method and constants (the one the `libm` crate ports):
//! `n = rint(x·2/π)`, the first Cody–Waite round of `__rem_pio2` (`y₀ + y₁ = x − n·π/2` to 85
//! bits; with FMA, `x − n·π/2₁` is the same exact value), and the `__sin`/`__cos` minimax
//! polynomials, here in Estrin form with FMA (shorter dependency chains: the FK is
//! latency-bound), ending like musl's kernels with one rounding of `y₀ + small` (`1 − z/2 +
//! small` with musl's compensation for the cosine). Lanes it does not handle go to
//! `libm::sincos`: |x| ≥ 2²⁰, not finite, or `|y₀| < |x|·2⁻¹⁶` (cancellation next to a multiple
//! of π/2, where musl runs further rounds). |x| < 2⁻²⁶·⁵ gives `(x, 1)` as musl does.
//!
//! Accuracy: the tests compare every lane with `libm::sincos` (musl's own error is below 1 ulp)
//! over about 13 million angles — joint ranges, ±2πk, the neighbourhoods of m·π/4, all binary
//! exponents, special values — and require at most 1 ulp difference (about 1 % of the lanes
//! differ, by exactly 1 ulp).
//!
//! Without AVX2 and FMA (or off x86-64) the generated FK calls `libm::sincos` per joint
//! instead, so FK results may differ between machines by 1 ulp of a sine or cosine (≈ 1e-16 m).

/// Whether [`sin_cos_array_fma`] can run: AVX2 and FMA (`is_x86_feature_detected!`, answered
/// from std's cache after the first call; a compile-time `true` when built with both enabled).
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx2_fma() -> bool {
    cfg!(all(target_feature = "avx2", target_feature = "fma"))
        || (std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma"))
}

/// The entries of `q`, each read by its own 8-byte load (volatile, so the optimiser does not
/// merge them into one 256-bit read). A caller commonly writes a joint value just before the
/// call (`q[0] = …; fk(&q)`); a 256-bit load that overlaps that narrower store cannot take its
/// value from the store buffer and waits until the store has reached the cache (a
/// store-forwarding stall, about 15 ns per call of the FK in that pattern). Scalar loads forward;
/// the lanes are then assembled in registers.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub fn load_scalars<const N: usize>(q: &[f64; N]) -> [f64; N] {
    // SAFETY: `&q[i]` is a valid, aligned reference to an initialised f64.
    core::array::from_fn(|i| unsafe { core::ptr::read_volatile(&q[i]) })
}

/// `(sin x_i, cos x_i)` for every entry of `x`, within 1 ulp of `libm::sincos(x_i)`, four
/// angles per AVX2 register. It always inlines, so in an AVX2 + FMA caller (the generated FK's
/// fast copy) the angles and results stay in registers. (As a `#[target_feature]` function of
/// its own, which cannot be `#[inline(always)]`, LLVM kept it out of line: the arrays went
/// through memory and the TA-40's `fk_matrix` took about 20 % longer.)
///
/// # Safety
/// The CPU must support AVX2 and FMA ([`has_avx2_fma`]). Call it from a function compiled with
/// both (`#[target_feature(enable = "avx2,fma")]`); elsewhere it is correct but its intrinsics
/// are calls.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub unsafe fn sin_cos_array_fma<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    // SAFETY: the caller guarantees AVX2 and FMA (the function's contract).
    unsafe {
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
}

#[cfg(target_arch = "x86_64")]
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
mod avx2 {
    use core::arch::x86_64::*;

    // musl's constants (src/math/__rem_pio2.c, __sin.c, __cos.c), as the `libm` crate has them.
    /// 1.5·2⁵²: adding and subtracting it rounds to an integer (round to nearest).
    const TO_INT: f64 = 6755399441055744.0;
    /// 2/π rounded to nearest (musl's `invpio2`, 0x3FE45F306DC9C883).
    const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
    const _: () = assert!(INV_PIO2.to_bits() == 0x3FE4_5F30_6DC9_C883);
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
    /// Lanes at or above this |x| go to `libm::sincos` (n·π/2₁ is exact for |n| < 2²⁰).
    const BOUND: f64 = 1048576.0;

    /// A broadcast constant.
    #[inline(always)]
    unsafe fn k(v: f64) -> __m256d {
        // SAFETY: the caller guarantees AVX2 and FMA (the function's contract).
        unsafe { _mm256_set1_pd(v) }
    }

    /// The smallest double whose high 32 bits exceed `h`: `|x| < above(h)` ⟺ high(|x|) ≤ h,
    /// musl's `ix <= h` tests as floating-point compares.
    #[inline(always)]
    unsafe fn above(h: u64) -> __m256d {
        // SAFETY: the caller guarantees AVX2 and FMA (the function's contract).
        unsafe { _mm256_set1_pd(f64::from_bits((h + 1) << 32)) }
    }

    /// sin and cos of four lanes, and the lanes (bit i = lane i) that must be redone by libm.
    #[inline(always)]
    pub(super) unsafe fn sin_cos4(x: __m256d) -> (__m256d, __m256d, i32) {
        // SAFETY: the caller guarantees AVX2 and FMA (the function's contract).
        unsafe {
            let sign = k(-0.0);
            let one = k(1.0);
            let ax = _mm256_andnot_pd(sign, x);
            // musl's sincos: |x| < 2^-27·√2 → (x, 1) (this also keeps sin(−0) = −0).
            let tiny = _mm256_cmp_pd::<_CMP_LT_OQ>(ax, above(0x3e46a09d));
            // n = rint(x·2/π) in the low bits of t (1.5·2⁵² + n).
            let t = _mm256_fmadd_pd(x, k(INV_PIO2), k(TO_INT));
            let f_n = _mm256_sub_pd(t, k(TO_INT));
            // First round: r = x − n·π/2₁ is exact (n·π/2₁ is), y0 + y1 = r − n·π/2₁ₜ.
            let r = _mm256_fnmadd_pd(f_n, k(PIO2_1), x);
            let y0 = _mm256_fnmadd_pd(f_n, k(PIO2_1T), r);
            let y1 = _mm256_fnmadd_pd(f_n, k(PIO2_1T), _mm256_sub_pd(r, y0));
            let z = _mm256_mul_pd(y0, y0);
            let z2 = _mm256_mul_pd(z, z);
            // sin(y0 + y1) = y0 + y0·z·(S1 + S2 z + … + S6 z⁵) + y1 (y1·z/2 is below 2⁻⁵⁵ y0).
            let p = _mm256_fmadd_pd(
                z2,
                _mm256_fmadd_pd(
                    z2,
                    _mm256_fmadd_pd(z, k(S6), k(S5)),
                    _mm256_fmadd_pd(z, k(S4), k(S3)),
                ),
                _mm256_fmadd_pd(z, k(S2), k(S1)),
            );
            let v = _mm256_mul_pd(z, y0);
            let s = _mm256_add_pd(y0, _mm256_fmadd_pd(v, p, y1));
            // cos(y0 + y1) = 1 − z/2 + z²·(C1 + C2 z + … + C6 z⁵) − y0·y1, with musl's
            // compensation: w = 1 − z/2 rounded, ((1 − w) − z/2) its error.
            let qc = _mm256_fmadd_pd(
                z2,
                _mm256_fmadd_pd(
                    z2,
                    _mm256_fmadd_pd(z, k(C6), k(C5)),
                    _mm256_fmadd_pd(z, k(C4), k(C3)),
                ),
                _mm256_fmadd_pd(z, k(C2), k(C1)),
            );
            let hz = _mm256_mul_pd(k(0.5), z);
            let w = _mm256_sub_pd(one, hz);
            let small = _mm256_add_pd(
                _mm256_sub_pd(_mm256_sub_pd(one, w), hz),
                _mm256_fmsub_pd(z2, qc, _mm256_mul_pd(y0, y1)),
            );
            let c = _mm256_add_pd(w, small);
            let s = _mm256_blendv_pd(s, x, tiny);
            let c = _mm256_blendv_pd(c, one, tiny);
            // Quadrant n & 3: odd swaps, (n & 2) negates sin, ((n + 1) & 2) negates cos.
            let nb = _mm256_castpd_si256(t);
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
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::{has_avx2_fma, sin_cos_array_fma};
    use core::f64::consts::{FRAC_PI_4, PI};
    use std::cell::Cell;
    use ta40_core::SplitMix64;

    /// Distance in ulps between two results of the same sign (a sign difference, a zero of the
    /// wrong sign included, counts as infinitely far); NaN only matches NaN.
    fn ulps(a: f64, b: f64) -> u64 {
        if a.is_nan() || b.is_nan() {
            return if a.is_nan() && b.is_nan() {
                0
            } else {
                u64::MAX
            };
        }
        if a.is_sign_negative() != b.is_sign_negative() {
            return u64::MAX;
        }
        a.to_bits().abs_diff(b.to_bits())
    }

    thread_local! {
        /// (lanes compared, lanes differing from libm) in this test thread.
        static COUNT: Cell<(u64, u64)> = const { Cell::new((0, 0)) };
    }

    /// Every lane of one batch within 1 ulp of `libm::sincos`.
    fn check<const N: usize>(x: [f64; N]) {
        // SAFETY: only called after `has_avx2_fma()` returned true (see `sweep`, `special`).
        let (s, c) = unsafe { sin_cos_array_fma(x) };
        for i in 0..N {
            let (ls, lc) = libm::sincos(x[i]);
            let (us, uc) = (ulps(s[i], ls), ulps(c[i], lc));
            assert!(us <= 1, "sin({:e}) = {:e}, libm {:e}", x[i], s[i], ls);
            assert!(uc <= 1, "cos({:e}) = {:e}, libm {:e}", x[i], c[i], lc);
            COUNT.with(|k| {
                let (n, d) = k.get();
                k.set((n + 2, d + (us != 0) as u64 + (uc != 0) as u64));
            });
        }
    }

    /// `n` batches of seven angles from `f`, also split into batches of 6, 4 and 1 lanes.
    /// Returns whether the CPU could run the AVX2 + FMA path at all.
    fn sweep(n: usize, seed: u64, mut f: impl FnMut(&mut SplitMix64) -> f64) -> bool {
        if !has_avx2_fma() {
            eprintln!("no AVX2 + FMA on this CPU: the generated FK uses libm::sincos only");
            return false;
        }
        let mut rng = SplitMix64::new(seed);
        for _ in 0..n {
            let x: [f64; 7] = core::array::from_fn(|_| f(&mut rng));
            check(x);
            check([x[0], x[1], x[2], x[3], x[4], x[5]]);
            check([x[0], x[2], x[4], x[6]]);
            check([x[6]]);
        }
        let (lanes, differ) = COUNT.with(|k| k.get());
        eprintln!("{lanes} sin/cos values, {differ} differ from libm by 1 ulp, none by more");
        true
    }

    #[test]
    fn joint_ranges_within_one_ulp_of_libm() {
        // Every revolute range of the models in urdf/ (within ±2π) and beyond.
        sweep(300_000, 1, |r| (2.0 * r.next_unit() - 1.0) * 2.0 * PI);
        sweep(100_000, 2, |r| (2.0 * r.next_unit() - 1.0) * 20.0);
    }

    #[test]
    fn multiples_of_two_pi_within_one_ulp_of_libm() {
        // A joint angle plus 2πk (continuous joints, |k| up to 10⁴).
        sweep(100_000, 3, |r| {
            let k = (r.next_unit() * 2e4).floor() - 1e4;
            (2.0 * r.next_unit() - 1.0) * PI + 2.0 * PI * k
        });
    }

    #[test]
    fn quadrant_boundaries_within_one_ulp_of_libm() {
        // Within a few thousand ulps of m·π/4: the n = rint switches (|y0| ≈ π/4) and the
        // cancellation next to multiples of π/2 that sends a lane to libm.
        sweep(100_000, 4, |r| {
            let m = (r.next_unit() * 200.0).floor() - 100.0;
            let base = m * FRAC_PI_4;
            let ulps = ((r.next_unit() - 0.5) * 8192.0) as i64;
            f64::from_bits((base.to_bits() as i64 + ulps) as u64)
        });
    }

    #[test]
    fn all_magnitudes_within_one_ulp_of_libm() {
        // Random bit patterns with exponents from 2^-1074 to 2^40: subnormal, tiny, small,
        // medium, and the |x| ≥ 2^20 lanes that libm recomputes.
        sweep(100_000, 5, |r| {
            let e = (r.next_unit() * 1114.0) as u64; // biased exponent 0 ..= 1113
            let bits = (r.next_u64() & 0x800f_ffff_ffff_ffff) | (e << 52);
            f64::from_bits(bits)
        });
    }

    #[test]
    fn special_values_within_one_ulp_of_libm() {
        if !has_avx2_fma() {
            return;
        }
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
        check([
            FRAC_PI_4,
            -FRAC_PI_4,
            PI / 2.0,
            3.0 * PI / 2.0,
            2.0 * PI,
            9.0 * FRAC_PI_4,
        ]);
        // sin(−0) = −0 exactly.
        // SAFETY: checked above.
        let (s, c) = unsafe { sin_cos_array_fma([-0.0]) };
        assert!(s[0] == 0.0 && s[0].is_sign_negative() && c[0] == 1.0);
    }
}
