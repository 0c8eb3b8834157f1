//! Complex numbers in split form (`re[N]`, `im[N]`), operated on lane by lane: the path
//! tracker's vectors of equations and the columns of its Jacobians ([`Lanes`], eight lanes),
//! and the four-lane halves the homotopy evaluates them in ([`Half`]).
//!
//! The homotopy ([`super::homotopy`]) evaluates the six leg quadrics at once, one per lane,
//! with the same quaternion formulas as the scalar code (the type is a [`Ring`]), one half at a
//! time; the elimination of [`super::lu::LaneLu`] updates whole columns at once. Every
//! operation is a fixed loop over the lanes, which the compiler turns into packed arithmetic
//! (a half is one 256-bit register for the real parts and one for the imaginary parts with
//! AVX, two 128-bit ones each without). The complex products fuse their multiply-adds
//! ([`f64::mul_add`], one rounding): the processor's fused multiply-add instructions where the
//! code is compiled for them (the path tracker's copy for x86-64 with AVX2 and FMA, chosen at
//! run time; aarch64), a correctly rounded software routine elsewhere (slower, the same bits),
//! so the results do not depend on the processor.

use super::quat::Ring;
use super::study::C;
use core::ops::{Add, Mul, Neg, Sub};

/// The number of lanes.
pub const LANES: usize = 8;

/// `N` complex numbers (eight by default), lane `k` being `re[k] + i im[k]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes<const N: usize = LANES> {
    /// Real parts.
    pub re: [f64; N],
    /// Imaginary parts.
    pub im: [f64; N],
}

/// Four lanes: one 256-bit register per half, the unit of the homotopy's evaluation.
pub type Half = Lanes<4>;

impl<const N: usize> Default for Lanes<N> {
    fn default() -> Self {
        Self::ZERO
    }
}

impl<const N: usize> Lanes<N> {
    /// All lanes zero.
    pub const ZERO: Self = Self {
        re: [0.0; N],
        im: [0.0; N],
    };

    /// Every lane equal to `z`.
    #[inline(always)]
    pub fn splat(z: C) -> Self {
        Self {
            re: [z.re; N],
            im: [z.im; N],
        }
    }

    /// Lane `k`.
    #[inline(always)]
    pub fn get(&self, k: usize) -> C {
        C::new(self.re[k], self.im[k])
    }

    /// Sets lane `k` to `z`.
    #[inline(always)]
    pub fn set(&mut self, k: usize, z: C) {
        self.re[k] = z.re;
        self.im[k] = z.im;
    }

    /// Exchanges lanes `i` and `k`.
    #[inline(always)]
    pub fn swap(&mut self, i: usize, k: usize) {
        self.re.swap(i, k);
        self.im.swap(i, k);
    }

    /// A copy with the lanes where `mask` is false set to zero.
    #[inline(always)]
    pub fn select(&self, mask: &[bool; N]) -> Self {
        let mut out = *self;
        for k in 0..N {
            out.re[k] = if mask[k] { self.re[k] } else { 0.0 };
            out.im[k] = if mask[k] { self.im[k] } else { 0.0 };
        }
        out
    }

    /// `self - m z` for a scalar `z` (the column update of an elimination step):
    /// `re - m.re z.re + m.im z.im` and `im - m.re z.im - m.im z.re`, two fused multiply-adds
    /// each.
    #[inline(always)]
    pub fn sub_scaled(&self, m: &Self, z: C) -> Self {
        let mut out = *self;
        for k in 0..N {
            out.re[k] = (-m.re[k]).mul_add(z.re, m.im[k].mul_add(z.im, out.re[k]));
            out.im[k] = (-m.re[k]).mul_add(z.im, (-m.im[k]).mul_add(z.re, out.im[k]));
        }
        out
    }

    /// The lanes as complex numbers.
    pub fn to_array(&self) -> [C; N] {
        core::array::from_fn(|k| self.get(k))
    }

    /// Lanes from complex numbers.
    pub fn from_array(z: &[C; N]) -> Self {
        Self {
            re: z.map(|v| v.re),
            im: z.map(|v| v.im),
        }
    }
}

impl Lanes {
    /// Lanes `4 h..4 h + 4` (`h` = 0 or 1).
    #[inline(always)]
    pub fn half(&self, h: usize) -> Half {
        let mut out = Half::ZERO;
        out.re.copy_from_slice(&self.re[4 * h..4 * h + 4]);
        out.im.copy_from_slice(&self.im[4 * h..4 * h + 4]);
        out
    }

    /// Sets lanes `4 h..4 h + 4` (`h` = 0 or 1).
    #[inline(always)]
    pub fn set_half(&mut self, h: usize, v: &Half) {
        self.re[4 * h..4 * h + 4].copy_from_slice(&v.re);
        self.im[4 * h..4 * h + 4].copy_from_slice(&v.im);
    }
}

impl<const N: usize> Add for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let mut out = self;
        for k in 0..N {
            out.re[k] += o.re[k];
            out.im[k] += o.im[k];
        }
        out
    }
}

impl<const N: usize> Sub for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        let mut out = self;
        for k in 0..N {
            out.re[k] -= o.re[k];
            out.im[k] -= o.im[k];
        }
        out
    }
}

impl<const N: usize> Mul for Lanes<N> {
    type Output = Self;
    /// The lane-wise complex product `(a + ib)(c + id) = (ac - bd) + i(ad + bc)`, each part one
    /// product and one fused multiply-add.
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut out = Self::ZERO;
        for k in 0..N {
            out.re[k] = self.re[k].mul_add(o.re[k], -(self.im[k] * o.im[k]));
            out.im[k] = self.re[k].mul_add(o.im[k], self.im[k] * o.re[k]);
        }
        out
    }
}

impl<const N: usize> Mul<f64> for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        let mut out = self;
        for k in 0..N {
            out.re[k] *= s;
            out.im[k] *= s;
        }
        out
    }
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self * -1.0
    }
}

const _: fn() = || {
    fn ring<T: Ring>() {}
    ring::<Lanes>();
    ring::<Half>();
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_complex_arithmetic() {
        let a: [C; LANES] =
            core::array::from_fn(|k| C::new(0.3 * k as f64 - 1.0, 0.7 - 0.2 * k as f64));
        let b: [C; LANES] = core::array::from_fn(|k| C::new(1.1 - 0.4 * k as f64, 0.05 * k as f64));
        let (la, lb) = (Lanes::from_array(&a), Lanes::from_array(&b));
        let z = C::new(0.25, -1.5);
        let prod = (la * lb).to_array();
        let sum = (la + lb).to_array();
        let diff = (la - lb).to_array();
        let upd = la.sub_scaled(&lb, z).to_array();
        let neg = (-la).to_array();
        let mask: [bool; LANES] = core::array::from_fn(|k| (2..5).contains(&k));
        let kept = la.select(&mask);
        // The fused forms, one rounding per multiply-add, and the plain complex arithmetic to
        // the rounding level.
        let fused = |x: C, y: C| {
            C::new(
                x.re.mul_add(y.re, -(x.im * y.im)),
                x.re.mul_add(y.im, x.im * y.re),
            )
        };
        let close = |u: C, v: C| (u - v).norm() <= 4.0 * f64::EPSILON * (1.0 + v.norm());
        for k in 0..LANES {
            assert_eq!(prod[k], fused(a[k], b[k]));
            assert!(close(prod[k], a[k] * b[k]));
            assert_eq!(sum[k], a[k] + b[k]);
            assert_eq!(diff[k], a[k] - b[k]);
            let m = lb.get(k);
            let want = C::new(
                (-m.re).mul_add(z.re, m.im.mul_add(z.im, a[k].re)),
                (-m.re).mul_add(z.im, (-m.im).mul_add(z.re, a[k].im)),
            );
            assert_eq!(upd[k], want);
            assert!(close(upd[k], a[k] - b[k] * z));
            assert_eq!(neg[k], -a[k]);
            let expect = if (2..5).contains(&k) {
                a[k]
            } else {
                C::new(0.0, 0.0)
            };
            assert_eq!(kept.get(k), expect);
        }
        let mut s = Lanes::splat(z);
        assert!(s.to_array().iter().all(|&v| v == z));
        s.set(3, C::new(9.0, 8.0));
        s.swap(3, 6);
        assert_eq!((s.get(3), s.get(6)), (z, C::new(9.0, 8.0)));
        let h = la.half(1);
        assert_eq!(h.to_array(), [a[4], a[5], a[6], a[7]]);
        s.set_half(0, &h);
        assert_eq!(s.get(2), a[6]);
    }
}
