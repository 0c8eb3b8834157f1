//! Dense real polynomials of degree at most 8, stored with ascending coefficients on the stack,
//! generic over the coefficient arithmetic:
//!
//! - `f64`, the fast path;
//! - [`Dd`], double-double numbers (an unevaluated sum `hi + lo`, about 106 bits), built from the
//!   error-free transforms `two_sum` and `two_prod` (`fma`), for coefficients computed with heavy
//!   cancellation;
//! - [`Mag`], magnitudes: every input replaced by its absolute value and every subtraction by an
//!   addition, so that the result bounds `sum |terms|` of each coefficient. The rounding error of
//!   an `f64` coefficient computed by the same formula is at most `gamma * Mag` with
//!   `gamma ~ (number of operations) * eps`.
//!
//! Just what the elimination of the hidden forward model needs: `+`, `-`, `*`, scaling and
//! evaluation by Horner's rule (real and complex).

use num_complex::Complex64;
use std::ops::{Add, Mul, Neg, Sub};

/// Capacity: coefficients of degree 0..=8.
pub const CAPACITY: usize = 9;

/// The arithmetic a coefficient type provides.
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The additive identity.
    const ZERO: Self;
    /// Conversion from an `f64` input.
    fn from_f64(v: f64) -> Self;
    /// Rounding to the nearest `f64`.
    fn to_f64(self) -> f64;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    #[inline]
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

/// A double-double number `hi + lo` with `|lo| <= ulp(hi)/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dd {
    /// Leading part.
    pub hi: f64,
    /// Trailing part.
    pub lo: f64,
}

/// `a + b = s + e` exactly (Knuth's two_sum).
#[inline]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// `a * b = p + e` exactly (with a fused multiply-add).
#[inline]
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

impl Add for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let r = quick_two_sum(s, e + t);
        quick_two_sum(r.hi, r.lo + f)
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        quick_two_sum(p, e)
    }
}

impl Scalar for Dd {
    const ZERO: Self = Dd { hi: 0.0, lo: 0.0 };
    #[inline]
    fn from_f64(v: f64) -> Self {
        Dd { hi: v, lo: 0.0 }
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

/// A complex double-double number, for evaluating [`Dd`] polynomials at complex points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DdComplex {
    /// Real part.
    pub re: Dd,
    /// Imaginary part.
    pub im: Dd,
}

impl DdComplex {
    /// From an `f64` complex number (exactly).
    pub fn from_complex(z: Complex64) -> Self {
        Self {
            re: Dd::from_f64(z.re),
            im: Dd::from_f64(z.im),
        }
    }

    /// Rounded to `f64`.
    pub fn to_complex(self) -> Complex64 {
        Complex64::new(self.re.to_f64(), self.im.to_f64())
    }
}

impl Mul for DdComplex {
    type Output = DdComplex;
    /// `(a + b i)(c + d i) = (ac - bd) + (ad + bc) i`.
    #[inline]
    fn mul(self, o: DdComplex) -> DdComplex {
        DdComplex {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
}

/// A magnitude: `|x|` with `a - b` evaluated as `|a| + |b|` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mag(pub f64);

impl Add for Mag {
    type Output = Mag;
    #[inline]
    fn add(self, o: Mag) -> Mag {
        Mag(self.0 + o.0)
    }
}

impl Sub for Mag {
    type Output = Mag;
    /// `|a - b| <= |a| + |b|`: the bound is the point of this type.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline]
    fn sub(self, o: Mag) -> Mag {
        Mag(self.0 + o.0)
    }
}

impl Mul for Mag {
    type Output = Mag;
    #[inline]
    fn mul(self, o: Mag) -> Mag {
        Mag(self.0 * o.0)
    }
}

impl Neg for Mag {
    type Output = Mag;
    #[inline]
    fn neg(self) -> Mag {
        self
    }
}

impl Scalar for Mag {
    const ZERO: Self = Mag(0.0);
    #[inline]
    fn from_f64(v: f64) -> Self {
        Mag(v.abs())
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self.0
    }
}

/// `p(x) = sum_k c[k] x^k`, `k <= 8`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly<T = f64> {
    /// Ascending coefficients.
    pub c: [T; CAPACITY],
    /// Nominal degree (an upper bound: the leading coefficient may be zero).
    pub deg: usize,
}

impl<T: Scalar> Poly<T> {
    /// The zero polynomial.
    pub const ZERO: Poly<T> = Poly {
        c: [T::ZERO; CAPACITY],
        deg: 0,
    };

    /// A constant.
    #[inline]
    pub fn constant(a: f64) -> Self {
        let mut p = Self::ZERO;
        p.c[0] = T::from_f64(a);
        p
    }

    /// `a + b x`.
    #[inline]
    pub fn linear(a: f64, b: f64) -> Self {
        let mut p = Self::constant(a);
        p.c[1] = T::from_f64(b);
        p.deg = 1;
        p
    }

    /// `a + b x + c x^2`.
    #[inline]
    pub fn quadratic(a: f64, b: f64, c: f64) -> Self {
        let mut p = Self::linear(a, b);
        p.c[2] = T::from_f64(c);
        p.deg = 2;
        p
    }

    /// `s p`.
    #[inline]
    pub fn scale(&self, s: f64) -> Self {
        let s = T::from_f64(s);
        let mut p = *self;
        for v in p.c[..=p.deg].iter_mut() {
            *v = *v * s;
        }
        p
    }

    /// The coefficients rounded to `f64`.
    pub fn to_f64(self) -> Poly<f64> {
        Poly {
            c: self.c.map(|v| v.to_f64()),
            deg: self.deg,
        }
    }
}

impl Poly<f64> {
    /// The coefficients `c[0..=deg]`.
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..=self.deg]
    }

    /// `p(x)` by Horner's rule.
    #[cfg(test)]
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs().iter().rev().fold(0.0, |acc, &c| acc * x + c)
    }

    /// `p(z)` by Horner's rule over the complex numbers.
    #[inline]
    #[cfg(test)]
    pub fn eval_complex(&self, z: Complex64) -> Complex64 {
        self.coeffs()
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * z + c)
    }

    /// Largest coefficient magnitude.
    pub fn max_abs(&self) -> f64 {
        self.coeffs().iter().fold(0.0, |m, c| m.max(c.abs()))
    }
}

impl Poly<Dd> {
    /// `p(z)` by Horner's rule in complex double-double arithmetic.
    pub fn eval_complex_dd(&self, z: Complex64) -> Complex64 {
        let z = DdComplex::from_complex(z);
        let mut acc = DdComplex {
            re: Dd::ZERO,
            im: Dd::ZERO,
        };
        for &c in self.c[..=self.deg].iter().rev() {
            acc = acc * z;
            acc.re = acc.re + c;
        }
        acc.to_complex()
    }

    /// `(p(z), p'(z))` by Horner's rule in complex double-double arithmetic.
    pub fn eval_with_derivative_dd(&self, z: Complex64) -> (Complex64, Complex64) {
        let z = DdComplex::from_complex(z);
        let zero = DdComplex {
            re: Dd::ZERO,
            im: Dd::ZERO,
        };
        let (mut p, mut d) = (zero, zero);
        for &c in self.c[..=self.deg].iter().rev() {
            d = d * z;
            d.re = d.re + p.re;
            d.im = d.im + p.im;
            p = p * z;
            p.re = p.re + c;
        }
        (p.to_complex(), d.to_complex())
    }
}

impl<T: Scalar> Add for Poly<T> {
    type Output = Poly<T>;
    #[inline]
    fn add(self, o: Poly<T>) -> Poly<T> {
        let mut p = Poly::ZERO;
        p.deg = self.deg.max(o.deg);
        for k in 0..=p.deg {
            p.c[k] = self.c[k] + o.c[k];
        }
        p
    }
}

impl<T: Scalar> Sub for Poly<T> {
    type Output = Poly<T>;
    #[inline]
    fn sub(self, o: Poly<T>) -> Poly<T> {
        let mut p = Poly::ZERO;
        p.deg = self.deg.max(o.deg);
        for k in 0..=p.deg {
            p.c[k] = self.c[k] - o.c[k];
        }
        p
    }
}

impl<T: Scalar> Neg for Poly<T> {
    type Output = Poly<T>;
    #[inline]
    fn neg(self) -> Poly<T> {
        let mut p = self;
        for v in p.c[..=p.deg].iter_mut() {
            *v = -*v;
        }
        p
    }
}

impl<T: Scalar> Mul for Poly<T> {
    type Output = Poly<T>;
    /// Product; the degrees must add to at most 8.
    #[inline]
    fn mul(self, o: Poly<T>) -> Poly<T> {
        debug_assert!(self.deg + o.deg < CAPACITY);
        let mut p = Poly::ZERO;
        p.deg = self.deg + o.deg;
        for i in 0..=self.deg {
            let a = self.c[i];
            for j in 0..=o.deg {
                p.c[i + j] = p.c[i + j] + a * o.c[j];
            }
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn arithmetic() {
        let a = Poly::<f64>::linear(1.0, 2.0);
        let b = Poly::<f64>::quadratic(-1.0, 0.0, 3.0);
        let p = a * b - a;
        for x in [-2.0, 0.3, 1.7] {
            let expected = (1.0 + 2.0 * x) * (-1.0 + 3.0 * x * x) - (1.0 + 2.0 * x);
            assert!((p.eval(x) - expected).abs() < 1e-12);
        }
        assert_eq!(p.deg, 3);
        let z = Complex64::new(0.2, -0.7);
        let e = (Complex64::new(1.0, 0.0) + z * 2.0) * (z * z * 3.0 - 1.0);
        assert!((b.eval_complex(z) * a.eval_complex(z) - e).norm() < 1e-12);
    }

    #[test]
    fn double_double_recovers_cancellation() {
        // (1 + 2^-40)^2 - 1 - 2^-39 = 2^-80 exactly: lost entirely in f64.
        let x = 1.0 + 2f64.powi(-40);
        let f = x * x - 1.0 - 2f64.powi(-39);
        assert_eq!(f, 0.0);
        let d =
            Dd::from_f64(x) * Dd::from_f64(x) - Dd::from_f64(1.0) - Dd::from_f64(2f64.powi(-39));
        assert_eq!(d.to_f64(), 2f64.powi(-80));
    }

    proptest! {
        #[test]
        fn error_free_transforms_are_exact(ia in -(1i64 << 52)..(1i64 << 52), ib in -(1i64 << 52)..(1i64 << 52)) {
            // a, b on the grid 2^-20, so a + b and a * b are exact integers on the grids
            // 2^-20 and 2^-40 in i128.
            let (a, b) = (ia as f64 * 2f64.powi(-20), ib as f64 * 2f64.powi(-20));
            let (s, e) = two_sum(a, b);
            prop_assert_eq!(s, a + b);
            let on = |v: f64, k: i32| (v * 2f64.powi(k)) as i128;
            prop_assert_eq!(on(s, 20) + on(e, 20), ia as i128 + ib as i128);
            let (p, f) = two_prod(a, b);
            prop_assert_eq!(p, a * b);
            prop_assert_eq!(on(p, 40) + on(f, 40), ia as i128 * ib as i128);
        }

        #[test]
        fn magnitudes_bound_the_f64_error(c in proptest::collection::vec(-10.0f64..10.0, 6)) {
            let pf = |v: &[f64]| Poly::<f64>::linear(v[0], v[1]) * Poly::<f64>::quadratic(v[2], v[3], v[4]) - Poly::<f64>::quadratic(v[5], v[0], v[1]);
            let pd = Poly::<Dd>::linear(c[0], c[1]) * Poly::<Dd>::quadratic(c[2], c[3], c[4]) - Poly::<Dd>::quadratic(c[5], c[0], c[1]);
            let pm = Poly::<Mag>::linear(c[0], c[1]) * Poly::<Mag>::quadratic(c[2], c[3], c[4]) - Poly::<Mag>::quadratic(c[5], c[0], c[1]);
            let f = pf(&c);
            for k in 0..=3 {
                let err = (f.c[k] - pd.c[k].to_f64()).abs();
                prop_assert!(err <= 8.0 * f64::EPSILON * pm.c[k].0 + 1e-300);
            }
        }
    }
}
