//! `F64x4`: four `f64` lanes, one per configuration, for the generated batch functions
//! (`*_x4`). Every operation is the scalar one lane by lane, in the same order the scalar code
//! uses, so a batch result equals the per-configuration result bit for bit; the gain is that the
//! compiler evaluates the lanes with vector instructions.

use core::ops::{Add, Mul, Neg, Sub};

/// Four lanes of `f64` (structure of arrays over four configurations).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; 4]);

impl F64x4 {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F64x4([v; 4])
    }

    /// Lane `i` of `q[0..4]`: the joint value `i` of four configurations.
    #[inline(always)]
    pub fn gather<const N: usize>(q: &[[f64; N]; 4], i: usize) -> Self {
        F64x4([q[0][i], q[1][i], q[2][i], q[3][i]])
    }

    /// `(sin, cos)` lane by lane, with the scalar code's function (`crate::pose::sin_cos`).
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let [a, b, c, d] = self.0.map(crate::pose::sin_cos);
        (F64x4([a.0, b.0, c.0, d.0]), F64x4([a.1, b.1, c.1, d.1]))
    }
}

impl From<f64> for F64x4 {
    #[inline(always)]
    fn from(v: f64) -> Self {
        F64x4::splat(v)
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                let (a, b) = (self.0, o.0);
                F64x4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
        impl $tr<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: f64) -> F64x4 {
                let a = self.0;
                F64x4([a[0] $op o, a[1] $op o, a[2] $op o, a[3] $op o])
            }
        }
        impl $tr<F64x4> for f64 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                let b = o.0;
                F64x4([self $op b[0], self $op b[1], self $op b[2], self $op b[3]])
            }
        }
    };
}

binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4(self.0.map(|v| -v))
    }
}

#[cfg(test)]
mod tests {
    use super::F64x4;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F64x4([0.1, -2.0, 3.5, 1e-9]);
        let b = F64x4([0.7, 0.3, -1.25, 4.0]);
        let r = -(0.3 * a * b + a - b * 2.0) - 0.5;
        for i in 0..4 {
            let (x, y) = (a.0[i], b.0[i]);
            assert_eq!(
                r.0[i].to_bits(),
                (-(0.3 * x * y + x - y * 2.0) - 0.5).to_bits()
            );
        }
        let (s, c) = a.sin_cos();
        for i in 0..4 {
            let (ss, cc) = crate::pose::sin_cos(a.0[i]);
            assert_eq!(
                (s.0[i].to_bits(), c.0[i].to_bits()),
                (ss.to_bits(), cc.to_bits())
            );
        }
    }
}
