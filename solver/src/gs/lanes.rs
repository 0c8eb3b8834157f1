//! Complex numbers in split form (`re[N]`, `im[N]`), operated on lane by lane: the path
//! tracker's vectors of equations and the columns of its Jacobians ([`Lanes`], eight lanes),
//! and the four-lane halves the homotopy evaluates them in ([`Half`]).
//!
//! The homotopy ([`super::homotopy`]) evaluates the six leg quadrics at once, one per lane,
//! with the same quaternion formulas as the scalar code (the type is a [`Ring`]), one half at a
//! time; the elimination of [`super::lu::LaneLu`] updates whole columns at once. Every
//! operation is a fixed loop over the lanes, which the compiler turns into packed arithmetic
//! (a half is one 256-bit register for the real parts and one for the imaginary parts with
//! AVX, two 128-bit ones each without); the arithmetic per lane is the scalar complex
//! arithmetic of `num_complex` (no fused multiply-add), so the results do not depend on the
//! instruction set.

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

    /// `self - m z` for a scalar `z` (the column update of an elimination step).
    #[inline(always)]
    pub fn sub_scaled(&self, m: &Self, z: C) -> Self {
        let mut out = *self;
        for k in 0..N {
            out.re[k] -= m.re[k] * z.re - m.im[k] * z.im;
            out.im[k] -= m.re[k] * z.im + m.im[k] * z.re;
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
    /// The lane-wise complex product `(a + ib)(c + id) = (ac - bd) + i(ad + bc)`.
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut out = Self::ZERO;
        for k in 0..N {
            out.re[k] = self.re[k] * o.re[k] - self.im[k] * o.im[k];
            out.im[k] = self.re[k] * o.im[k] + self.im[k] * o.re[k];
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
        for k in 0..LANES {
            assert_eq!(prod[k], a[k] * b[k]);
            assert_eq!(sum[k], a[k] + b[k]);
            assert_eq!(diff[k], a[k] - b[k]);
            assert_eq!(upd[k], a[k] - b[k] * z);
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
