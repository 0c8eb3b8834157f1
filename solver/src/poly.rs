//! Dense real polynomials of degree at most 8, stored with ascending coefficients on the stack.
//! Just what the elimination of the hidden forward model needs: `+`, `-`, `*`, scaling and
//! evaluation by Horner's rule (real and complex).

use num_complex::Complex64;
use std::ops::{Add, Mul, Neg, Sub};

/// Capacity: coefficients of degree 0..=8.
pub const CAPACITY: usize = 9;

/// `p(x) = sum_k c[k] x^k`, `k <= 8`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly {
    /// Ascending coefficients.
    pub c: [f64; CAPACITY],
    /// Nominal degree (an upper bound: the leading coefficient may be zero).
    pub deg: usize,
}

impl Poly {
    /// The zero polynomial.
    pub const ZERO: Poly = Poly {
        c: [0.0; CAPACITY],
        deg: 0,
    };

    /// A constant.
    pub fn constant(a: f64) -> Self {
        let mut p = Self::ZERO;
        p.c[0] = a;
        p
    }

    /// `a + b x`.
    pub fn linear(a: f64, b: f64) -> Self {
        let mut p = Self::constant(a);
        p.c[1] = b;
        p.deg = 1;
        p
    }

    /// `a + b x + c x^2`.
    pub fn quadratic(a: f64, b: f64, c: f64) -> Self {
        let mut p = Self::linear(a, b);
        p.c[2] = c;
        p.deg = 2;
        p
    }

    /// The coefficients `c[0..=deg]`.
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..=self.deg]
    }

    /// `s p`.
    pub fn scale(&self, s: f64) -> Self {
        let mut p = *self;
        for v in p.c.iter_mut() {
            *v *= s;
        }
        p
    }

    /// `p(x)` by Horner's rule.
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs().iter().rev().fold(0.0, |acc, &c| acc * x + c)
    }

    /// `p(z)` by Horner's rule over the complex numbers.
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

impl Add for Poly {
    type Output = Poly;
    fn add(self, o: Poly) -> Poly {
        let mut p = Poly::ZERO;
        p.deg = self.deg.max(o.deg);
        for k in 0..=p.deg {
            p.c[k] = self.c[k] + o.c[k];
        }
        p
    }
}

impl Sub for Poly {
    type Output = Poly;
    fn sub(self, o: Poly) -> Poly {
        self + (-o)
    }
}

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

impl Mul for Poly {
    type Output = Poly;
    /// Product; the degrees must add to at most 8.
    fn mul(self, o: Poly) -> Poly {
        debug_assert!(self.deg + o.deg < CAPACITY);
        let mut p = Poly::ZERO;
        p.deg = self.deg + o.deg;
        for i in 0..=self.deg {
            let a = self.c[i];
            for j in 0..=o.deg {
                p.c[i + j] += a * o.c[j];
            }
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic() {
        let a = Poly::linear(1.0, 2.0);
        let b = Poly::quadratic(-1.0, 0.0, 3.0);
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
}
