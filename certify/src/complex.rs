//! Rectangular complex intervals.
//!
//! A [`ComplexInterval`] `Z = X + iY` is the axis-parallel rectangle
//! `{x + iy : x ∈ X, y ∈ Y}` of the complex plane. Arithmetic is the rectangular one:
//!
//! - `(X₁ + iY₁) ± (X₂ + iY₂) = (X₁ ± X₂) + i(Y₁ ± Y₂)` (exact as a set, up to rounding);
//! - `(X₁ + iY₁)(X₂ + iY₂) = (X₁X₂ − Y₁Y₂) + i(X₁Y₂ + Y₁X₂)`, an enclosure (the exact product set
//!   is not a rectangle in general).
//!
//! Each real part is an outward-rounded [`Interval`], so the inclusion property carries over.

use core::fmt;
use core::ops::{Add, Mul, Neg, Sub};

use num_complex::Complex64;

use crate::interval::Interval;

/// A complex interval `re + i·im` (a rectangle in ℂ), see the [module docs](self).
#[derive(Clone, Copy, PartialEq, Default)]
pub struct ComplexInterval {
    /// Real part.
    pub re: Interval,
    /// Imaginary part.
    pub im: Interval,
}

impl ComplexInterval {
    /// `[0, 0] + i[0, 0]`.
    pub const ZERO: ComplexInterval = ComplexInterval {
        re: Interval::ZERO,
        im: Interval::ZERO,
    };
    /// `[1, 1] + i[0, 0]`.
    pub const ONE: ComplexInterval = ComplexInterval {
        re: Interval::ONE,
        im: Interval::ZERO,
    };
    /// The empty set.
    pub const EMPTY: ComplexInterval = ComplexInterval {
        re: Interval::EMPTY,
        im: Interval::EMPTY,
    };

    /// The rectangle `re + i·im`.
    #[inline(always)]
    pub const fn new(re: Interval, im: Interval) -> ComplexInterval {
        ComplexInterval { re, im }
    }

    /// The degenerate rectangle `{z}` (empty parts if `z` has a non-finite part).
    #[inline(always)]
    pub fn point(z: Complex64) -> ComplexInterval {
        ComplexInterval {
            re: Interval::point(z.re),
            im: Interval::point(z.im),
        }
    }

    /// `true` if either part is empty (then the rectangle is empty).
    #[inline]
    pub fn is_empty(self) -> bool {
        self.re.is_empty() || self.im.is_empty()
    }

    /// `true` if both parts are non-empty and bounded.
    #[inline]
    pub fn is_bounded(self) -> bool {
        self.re.is_bounded() && self.im.is_bounded()
    }

    /// `z ∈ self`.
    #[inline]
    pub fn contains(self, z: Complex64) -> bool {
        self.re.contains(z.re) && self.im.contains(z.im)
    }

    /// `self ⊆ other`.
    #[inline]
    pub fn is_subset(self, other: ComplexInterval) -> bool {
        self.is_empty() || (self.re.is_subset(other.re) && self.im.is_subset(other.im))
    }

    /// `self ⊆ interior(other)` (both parts strictly inside, see [`Interval::interior_subset`]).
    #[inline]
    pub fn interior_subset(self, other: ComplexInterval) -> bool {
        self.is_empty() || (self.re.interior_subset(other.re) && self.im.interior_subset(other.im))
    }

    /// `true` if the rectangles share no point.
    #[inline]
    pub fn is_disjoint(self, other: ComplexInterval) -> bool {
        self.is_empty()
            || other.is_empty()
            || self.re.is_disjoint(other.re)
            || self.im.is_disjoint(other.im)
    }

    /// Smallest rectangle containing both.
    #[inline]
    pub fn hull(self, other: ComplexInterval) -> ComplexInterval {
        if self.is_empty() {
            other
        } else if other.is_empty() {
            self
        } else {
            ComplexInterval::new(self.re.hull(other.re), self.im.hull(other.im))
        }
    }

    /// `self ∩ other`.
    #[inline]
    pub fn intersect(self, other: ComplexInterval) -> ComplexInterval {
        ComplexInterval::new(self.re.intersect(other.re), self.im.intersect(other.im))
    }

    /// Complex conjugate `re − i·im` (exact).
    #[inline]
    pub fn conj(self) -> ComplexInterval {
        ComplexInterval::new(self.re, -self.im)
    }

    /// Midpoint `mid(re) + i·mid(im)`.
    #[inline]
    pub fn mid(self) -> Complex64 {
        Complex64::new(self.re.mid(), self.im.mid())
    }

    /// Larger of the two part widths (rounded up).
    #[inline]
    pub fn width(self) -> f64 {
        self.re.width().max(self.im.width())
    }

    /// Upper bound of `|z|` over the rectangle.
    #[inline]
    pub fn mag(self) -> f64 {
        (self.re.sqr() + self.im.sqr()).sqrt().hi()
    }

    /// `{z² : z ∈ self}` enclosure: `(X² − Y²) + i·2XY`.
    #[inline]
    pub fn sqr(self) -> ComplexInterval {
        ComplexInterval::new(
            self.re.sqr() - self.im.sqr(),
            (self.re * self.im).scale(2.0),
        )
    }

    /// Multiply by a complex point `c`: `(cᵣX − cᵢY) + i(cᵣY + cᵢX)`, with point-times-interval
    /// products (cheaper and tighter than promoting `c` to a degenerate rectangle).
    #[inline(always)]
    pub fn mul_point(self, c: Complex64) -> ComplexInterval {
        ComplexInterval::new(
            self.re.scale(c.re) - self.im.scale(c.im),
            self.re.scale(c.im) + self.im.scale(c.re),
        )
    }

    /// Multiply by a real scalar.
    #[inline(always)]
    pub fn scale(self, c: f64) -> ComplexInterval {
        ComplexInterval::new(self.re.scale(c), self.im.scale(c))
    }
}

impl From<Complex64> for ComplexInterval {
    fn from(z: Complex64) -> Self {
        ComplexInterval::point(z)
    }
}

impl From<Interval> for ComplexInterval {
    /// A real interval as a rectangle with imaginary part `[0, 0]`.
    fn from(x: Interval) -> Self {
        ComplexInterval::new(x, Interval::ZERO)
    }
}

impl fmt::Debug for ComplexInterval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?} + i{:?}", self.re, self.im)
    }
}

impl fmt::Display for ComplexInterval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl Neg for ComplexInterval {
    type Output = ComplexInterval;
    #[inline(always)]
    fn neg(self) -> ComplexInterval {
        ComplexInterval::new(-self.re, -self.im)
    }
}

impl Add for ComplexInterval {
    type Output = ComplexInterval;
    #[inline(always)]
    fn add(self, rhs: ComplexInterval) -> ComplexInterval {
        ComplexInterval::new(self.re + rhs.re, self.im + rhs.im)
    }
}

impl Sub for ComplexInterval {
    type Output = ComplexInterval;
    #[inline(always)]
    fn sub(self, rhs: ComplexInterval) -> ComplexInterval {
        ComplexInterval::new(self.re - rhs.re, self.im - rhs.im)
    }
}

impl Mul for ComplexInterval {
    type Output = ComplexInterval;
    /// Rectangular product `(X₁X₂ − Y₁Y₂) + i(X₁Y₂ + Y₁X₂)`.
    #[inline(always)]
    fn mul(self, rhs: ComplexInterval) -> ComplexInterval {
        ComplexInterval::new(
            self.re * rhs.re - self.im * rhs.im,
            self.re * rhs.im + self.im * rhs.re,
        )
    }
}

// Mixed-operand operators, same shape as `Interval`'s with `f64`: one impl per operand type.
impl Add<Complex64> for ComplexInterval {
    type Output = ComplexInterval;
    #[inline(always)]
    fn add(self, c: Complex64) -> ComplexInterval {
        self + ComplexInterval::point(c)
    }
}

impl Sub<Complex64> for ComplexInterval {
    type Output = ComplexInterval;
    #[inline(always)]
    fn sub(self, c: Complex64) -> ComplexInterval {
        self - ComplexInterval::point(c)
    }
}

impl Mul<Complex64> for ComplexInterval {
    type Output = ComplexInterval;
    /// [`ComplexInterval::mul_point`].
    #[inline(always)]
    fn mul(self, c: Complex64) -> ComplexInterval {
        self.mul_point(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_enclose() {
        let a = Complex64::new(0.3, -1.7);
        let b = Complex64::new(2.1, 0.4);
        let p = ComplexInterval::point(a) * ComplexInterval::point(b);
        assert!(p.contains(a * b));
        assert!(ComplexInterval::point(a).mul_point(b).contains(a * b));
        assert!(ComplexInterval::point(a).sqr().contains(a * a));
        let i = ComplexInterval::point(Complex64::i());
        let m1 = i.sqr();
        assert!(m1.contains(Complex64::new(-1.0, 0.0)));
        assert!(m1.re.width() < 1e-15);
    }

    #[test]
    fn relations() {
        let z = ComplexInterval::new(
            Interval::new(0.0, 1.0).unwrap(),
            Interval::new(-1.0, 1.0).unwrap(),
        );
        let w = ComplexInterval::new(
            Interval::new(0.2, 0.8).unwrap(),
            Interval::new(-0.5, 0.5).unwrap(),
        );
        assert!(w.interior_subset(z) && !z.interior_subset(w));
        assert_eq!(z.conj(), z);
        assert!(z.is_disjoint(w + Complex64::new(5.0, 0.0)));
        assert!(z.contains(w.mid()));
        assert!(z.mag() >= 2f64.sqrt());
        assert!(ComplexInterval::point(Complex64::new(f64::NAN, 0.0)).is_empty());
    }
}
