//! A faster `atan2` for the analytic IK's inner loop (about 20 calls per all-solutions call).
//!
//! The rational approximation of atan on [0, 0.66] with the coefficients of the Cephes
//! Mathematical Library (S. L. Moshier), after the reductions atan2 → atan(t), t ∈ [0, 1], and
//! atan(t) = π/4 + atan((t − 1)/(t + 1)) above 0.66; the constants π/4, π/2, π are completed by
//! the bits f64 drops. Within a few ulp of the platform's `atan2` (tested), and without its
//! slow paths; non-finite input goes to `f64::atan2`.

// The coefficients as published (more digits than f64 keeps).
#![allow(clippy::excessive_precision)]

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

const P: [f64; 5] = [
    -8.750608600031904122785e-1,
    -1.615753718733365076637e1,
    -7.500855792314704667340e1,
    -1.228866684490136173410e2,
    -6.485021904942025371773e1,
];
const Q: [f64; 5] = [
    2.485846490142306297962e1,
    1.650270098316988542046e2,
    4.328810604912902668951e2,
    4.853903996359136964868e2,
    1.945506571482613964425e2,
];
/// π/2 − FRAC_PI_2 (the bits f64 drops).
const MOREBITS: f64 = 6.123233995736765886130e-17;

/// `atan2(y, x)`, quadrant-correct, `atan2(±0, ±0) = ±0 or ±π` as `f64::atan2`.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (hi, lo) = if swap { (ay, ax) } else { (ax, ay) };
    if !(hi > 0.0 && hi.is_finite() && lo.is_finite()) {
        return y.atan2(x);
    }
    let t = lo / hi;
    let big = t > 0.66;
    let r = if big { (t - 1.0) / (t + 1.0) } else { t };
    let z = r * r;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    let mut a = r + r * z * (p / q);
    if big {
        a = FRAC_PI_4 + (a + 0.5 * MOREBITS);
    }
    if swap {
        a = FRAC_PI_2 - (a - MOREBITS);
    }
    if x < 0.0 || (x == 0.0 && x.is_sign_negative()) {
        a = PI - (a - 2.0 * MOREBITS);
    }
    if y < 0.0 || (y == 0.0 && y.is_sign_negative()) {
        -a
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn agrees_with_libm() {
        let mut s = 0x5eed_u64;
        let mut unit = || {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0f64;
        for i in 0..400_000 {
            let scale = [1.0, 1e-12, 1e9, 1e-200][i % 4];
            let (y, x) = ((2.0 * unit() - 1.0) * scale, (2.0 * unit() - 1.0) * scale);
            let (a, b) = (super::atan2(y, x), y.atan2(x));
            worst = worst.max((a - b).abs());
        }
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (0.0, 0.0),
            (-0.0, -1.0),
            (1e-300, 1.0),
            (1.0, 0.66),
            (0.66, 1.0),
        ] {
            let (a, b) = (super::atan2(y, x), f64::atan2(y, x));
            assert!((a - b).abs() <= 4.5e-16, "atan2({y}, {x}) = {a} vs {b}");
        }
        assert!(super::atan2(f64::NAN, 1.0).is_nan());
        assert!(worst <= 4.5e-16, "worst {worst:e}");
    }
}
