//! Quaternion algebra of the Study formulation: products, the matrices of left and right
//! multiplication by a pure quaternion, and the leg-quadric coefficient matrices built from them.
//!
//! Quaternions are `[x0, x1, x2, x3]`, scalar first; a point or vector `v` of space is the pure
//! quaternion `(0, v)`. The product is
//! `(a0, a)(b0, b) = (a0 b0 - a.b, a0 b + b0 a + a x b)`. The formulas are generic over the
//! scalar ([`Ring`]): `f64`, `Complex64` (tracking) and `Interval` (certification) all run
//! through the same code.

use core::ops::{Add, Mul, Neg, Sub};

/// The scalar operations the formulas need: a commutative ring with scaling by `f64`.
pub trait Ring:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
{
}

impl<T> Ring for T where
    T: Copy
        + Add<Output = T>
        + Sub<Output = T>
        + Mul<Output = T>
        + Neg<Output = T>
        + Mul<f64, Output = T>
{
}

/// A 4 x 4 matrix, row-major.
pub type Mat4<T> = [[T; 4]; 4];

/// The quaternion product `a b`.
pub fn qmul<T: Ring>(a: &[T; 4], b: &[T; 4]) -> [T; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// `a q` for the pure quaternion `a = (0, a1, a2, a3)`: `(-a.q, q0 a + a x q)`.
#[inline(always)]
pub fn pure_mul<T: Ring>(a: &[T; 3], q: &[T; 4]) -> [T; 4] {
    [
        -(a[0] * q[1] + a[1] * q[2] + a[2] * q[3]),
        q[0] * a[0] + a[1] * q[3] - a[2] * q[2],
        q[0] * a[1] + a[2] * q[1] - a[0] * q[3],
        q[0] * a[2] + a[0] * q[2] - a[1] * q[1],
    ]
}

/// `q b` for the pure quaternion `b = (0, b1, b2, b3)`: `(-q.b, q0 b + q x b)`.
#[inline(always)]
pub fn mul_pure<T: Ring>(q: &[T; 4], b: &[T; 3]) -> [T; 4] {
    [
        -(q[1] * b[0] + q[2] * b[1] + q[3] * b[2]),
        q[0] * b[0] + q[2] * b[2] - q[3] * b[1],
        q[0] * b[1] + q[3] * b[0] - q[1] * b[2],
        q[0] * b[2] + q[1] * b[1] - q[2] * b[0],
    ]
}

/// The conjugate `(x0, -x)`.
#[inline(always)]
pub fn conj<T: Ring>(x: &[T; 4]) -> [T; 4] {
    [x[0], -x[1], -x[2], -x[3]]
}

/// The bilinear dot product `x.y = x0 y0 + x1 y1 + x2 y2 + x3 y3` (no complex conjugation).
#[inline(always)]
pub fn dot4<T: Ring>(x: &[T; 4], y: &[T; 4]) -> T {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3]
}

/// `L(a)` with `a y = L(a) y` for the pure quaternion `a = (0, a1, a2, a3)` (antisymmetric).
pub fn left_pure<T: Ring>(a: &[T; 3], zero: T) -> Mat4<T> {
    let [a1, a2, a3] = *a;
    [
        [zero, -a1, -a2, -a3],
        [a1, zero, -a3, a2],
        [a2, a3, zero, -a1],
        [a3, -a2, a1, zero],
    ]
}

/// `R(b)` with `y b = R(b) y` for the pure quaternion `b = (0, b1, b2, b3)` (antisymmetric).
pub fn right_pure<T: Ring>(b: &[T; 3], zero: T) -> Mat4<T> {
    let [b1, b2, b3] = *b;
    [
        [zero, -b1, -b2, -b3],
        [b1, zero, b3, -b2],
        [b2, -b3, zero, b1],
        [b3, b2, -b1, zero],
    ]
}

/// The product of two 4 x 4 matrices.
pub fn mat_mul<T: Ring>(x: &Mat4<T>, y: &Mat4<T>) -> Mat4<T> {
    core::array::from_fn(|i| {
        core::array::from_fn(|k| {
            x[i][0] * y[0][k] + x[i][1] * y[1][k] + x[i][2] * y[2][k] + x[i][3] * y[3][k]
        })
    })
}

/// `K(a, b) = 4 (R(b) - L(a))`: the bilinear part `g^T K e = 4 Re(e b conj(g)) + 4 Re(a g conj(e))`
/// of a leg quadric (see [`super::study`]). Linear in `(a, b)`.
pub fn k_matrix<T: Ring>(a: &[T; 3], b: &[T; 3], zero: T) -> Mat4<T> {
    let l = left_pure(a, zero);
    let r = right_pure(b, zero);
    core::array::from_fn(|i| core::array::from_fn(|k| (r[i][k] - l[i][k]) * 4.0))
}

/// `2 L(a) R(b)`: the quadratic form `e^T (2 L(a) R(b)) e = 2 Re(a e b conj(e))` of a leg
/// quadric. `L(a)` and `R(b)` commute, so the product is symmetric; bilinear in `(a, b)`.
pub fn s_matrix<T: Ring>(a: &[T; 3], b: &[T; 3], zero: T) -> Mat4<T> {
    let p = mat_mul(&left_pure(a, zero), &right_pure(b, zero));
    p.map(|row| row.map(|v| v * 2.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pure(v: [f64; 3]) -> [f64; 4] {
        [0.0, v[0], v[1], v[2]]
    }

    fn apply(m: &Mat4<f64>, y: &[f64; 4]) -> [f64; 4] {
        core::array::from_fn(|i| dot4(&m[i], y))
    }

    #[test]
    fn multiplication_matrices_match_products() {
        let a = [0.3, -1.2, 0.7];
        let b = [-0.4, 0.9, 2.1];
        let y = [0.5, -0.25, 1.5, -2.0];
        let ay = qmul(&pure(a), &y);
        let yb = qmul(&y, &pure(b));
        let la = apply(&left_pure(&a, 0.0), &y);
        let rb = apply(&right_pure(&b, 0.0), &y);
        for i in 0..4 {
            assert!((ay[i] - la[i]).abs() < 1e-14);
            assert!((yb[i] - rb[i]).abs() < 1e-14);
        }
        // 2 L(a) R(b) is symmetric and is the quadratic form 2 Re(a y b conj(y)).
        let s = s_matrix(&a, &b, 0.0);
        for i in 0..4 {
            for k in 0..4 {
                assert!((s[i][k] - s[k][i]).abs() < 1e-14);
            }
        }
        let ayb = qmul(&qmul(&pure(a), &y), &pure(b));
        let form = dot4(&y, &apply(&s, &y));
        assert!((form - 2.0 * qmul(&ayb, &conj(&y))[0]).abs() < 1e-13);
        // The pure products.
        let q = [0.3, -0.7, 1.1, 0.4];
        let x = pure_mul(&a, &q);
        let y = qmul(&pure(a), &q);
        let z = mul_pure(&q, &b);
        let w = qmul(&q, &pure(b));
        for i in 0..4 {
            assert!((x[i] - y[i]).abs() < 1e-15 && (z[i] - w[i]).abs() < 1e-15);
        }
        // The unit i: i i = -1, i j = k.
        let q = qmul(&[0.0, 1.0, 0.0, 0.0], &[0.0, 0.0, 1.0, 0.0]);
        assert_eq!(q, [0.0, 0.0, 0.0, 1.0]);
    }
}
