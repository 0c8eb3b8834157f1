//! Fixed-size interval vectors and matrices (`[Interval; N]`, `[[Interval; N]; N]`) and the
//! point matrix inverse used as the Krawczyk preconditioner.
//!
//! Sizes are const generics: everything lives on the stack and loops unroll for the small `N`
//! (1 to 6) of the systems this crate is meant for. Matrices are row-major: `m[i][j]` is row `i`,
//! column `j`.
//!
//! Products of a point matrix `C` with interval data use point-times-interval multiplication
//! (two rounded products per entry instead of four), which is both faster and tighter than
//! promoting `C` to degenerate intervals.

use num_complex::Complex64;

use crate::complex::ComplexInterval;
use crate::interval::Interval;

/// Interval vector of length `N`.
pub type IVector<const N: usize> = [Interval; N];
/// `N × N` interval matrix (row-major).
pub type IMatrix<const N: usize> = [[Interval; N]; N];
/// Complex interval vector of length `N`.
pub type CIVector<const N: usize> = [ComplexInterval; N];
/// `N × N` complex interval matrix (row-major).
pub type CIMatrix<const N: usize> = [[ComplexInterval; N]; N];

/// The degenerate interval vector `[x, x]` (component-wise [`Interval::point`]).
#[inline]
pub fn ivec_point<const N: usize>(x: &[f64; N]) -> IVector<N> {
    core::array::from_fn(|i| Interval::point(x[i]))
}

/// The degenerate complex interval vector `{z}`.
#[inline]
pub fn civec_point<const N: usize>(z: &[Complex64; N]) -> CIVector<N> {
    core::array::from_fn(|i| ComplexInterval::point(z[i]))
}

/// Component-wise midpoint.
#[inline]
pub fn ivec_mid<const N: usize>(x: &IVector<N>) -> [f64; N] {
    core::array::from_fn(|i| x[i].mid())
}

/// Component-wise midpoint.
#[inline]
pub fn civec_mid<const N: usize>(x: &CIVector<N>) -> [Complex64; N] {
    core::array::from_fn(|i| x[i].mid())
}

/// `C v` for a point matrix `C` and an interval vector `v`.
#[inline]
pub fn pmat_ivec<const N: usize>(c: &[[f64; N]; N], v: &IVector<N>) -> IVector<N> {
    core::array::from_fn(|i| {
        let mut s = v[0].scale(c[i][0]);
        for j in 1..N {
            s = s + v[j].scale(c[i][j]);
        }
        s
    })
}

/// `I − C A` for a point matrix `C` and an interval matrix `A` (the Krawczyk slope factor).
#[inline]
pub fn identity_minus_pmat_imat<const N: usize>(c: &[[f64; N]; N], a: &IMatrix<N>) -> IMatrix<N> {
    core::array::from_fn(|i| {
        core::array::from_fn(|k| {
            let mut s = if i == k {
                Interval::ONE
            } else {
                Interval::ZERO
            };
            for j in 0..N {
                s = s - a[j][k].scale(c[i][j]);
            }
            s
        })
    })
}

/// `A v` for an interval matrix and an interval vector.
#[inline]
pub fn imat_ivec<const N: usize>(a: &IMatrix<N>, v: &IVector<N>) -> IVector<N> {
    core::array::from_fn(|i| {
        let mut s = a[i][0] * v[0];
        for j in 1..N {
            s = s + a[i][j] * v[j];
        }
        s
    })
}

/// `C v` for a complex point matrix and a complex interval vector.
#[inline]
pub fn cpmat_civec<const N: usize>(c: &[[Complex64; N]; N], v: &CIVector<N>) -> CIVector<N> {
    core::array::from_fn(|i| {
        let mut s = v[0].mul_point(c[i][0]);
        for j in 1..N {
            s = s + v[j].mul_point(c[i][j]);
        }
        s
    })
}

/// `I − C A` for a complex point matrix `C` and a complex interval matrix `A`.
#[inline]
pub fn identity_minus_cpmat_cimat<const N: usize>(
    c: &[[Complex64; N]; N],
    a: &CIMatrix<N>,
) -> CIMatrix<N> {
    core::array::from_fn(|i| {
        core::array::from_fn(|k| {
            let mut s = if i == k {
                ComplexInterval::ONE
            } else {
                ComplexInterval::ZERO
            };
            for j in 0..N {
                s = s - a[j][k].mul_point(c[i][j]);
            }
            s
        })
    })
}

/// `A v` for a complex interval matrix and vector (rectangular products).
#[inline]
pub fn cimat_civec<const N: usize>(a: &CIMatrix<N>, v: &CIVector<N>) -> CIVector<N> {
    core::array::from_fn(|i| {
        let mut s = a[i][0] * v[0];
        for j in 1..N {
            s = s + a[i][j] * v[j];
        }
        s
    })
}

/// `C v` for point data (plain floating point, not rigorous).
#[inline]
pub fn mat_vec<const N: usize>(c: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| (0..N).map(|j| c[i][j] * v[j]).sum())
}

/// `C v` for complex point data (plain floating point, not rigorous).
#[inline]
pub fn cmat_vec<const N: usize>(c: &[[Complex64; N]; N], v: &[Complex64; N]) -> [Complex64; N] {
    core::array::from_fn(|i| (0..N).map(|j| c[i][j] * v[j]).sum())
}

/// Inverse of a point matrix by Gauss–Jordan elimination with partial pivoting.
///
/// Returns `None` when `a` has a non-finite entry, is zero, or a pivot falls below
/// `N · ε · max|aᵢⱼ|` (numerically singular: the condition number is beyond about `1/(Nε)`), or the
/// result is not finite. The inverse is only an approximation: the Krawczyk test is valid for
/// any preconditioner, so no rigour is needed here.
///
/// ```
/// use legsight_certify::linalg::inverse;
/// let a = [[4.0, 7.0], [2.0, 6.0]];
/// let c = inverse(&a).unwrap();
/// assert!((c[0][0] - 0.6).abs() < 1e-15 && (c[1][0] + 0.2).abs() < 1e-15);
/// assert!(inverse(&[[1.0, 2.0], [2.0, 4.0]]).is_none());
/// ```
pub fn inverse<const N: usize>(a: &[[f64; N]; N]) -> Option<[[f64; N]; N]> {
    let mut m = *a;
    let mut inv = [[0.0; N]; N];
    let mut scale = 0.0f64;
    for i in 0..N {
        inv[i][i] = 1.0;
        for j in 0..N {
            if !m[i][j].is_finite() {
                return None;
            }
            scale = scale.max(m[i][j].abs());
        }
    }
    if scale == 0.0 {
        return None;
    }
    let tol = scale * (N as f64) * f64::EPSILON;
    for col in 0..N {
        let mut piv = col;
        for r in col + 1..N {
            if m[r][col].abs() > m[piv][col].abs() {
                piv = r;
            }
        }
        if m[piv][col].abs() <= tol {
            return None;
        }
        m.swap(col, piv);
        inv.swap(col, piv);
        let p = 1.0 / m[col][col];
        for j in 0..N {
            m[col][j] *= p;
            inv[col][j] *= p;
        }
        for r in 0..N {
            if r != col {
                let f = m[r][col];
                if f != 0.0 {
                    for j in 0..N {
                        m[r][j] -= f * m[col][j];
                        inv[r][j] -= f * inv[col][j];
                    }
                }
            }
        }
    }
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

/// Inverse of a complex point matrix (Gauss–Jordan, partial pivoting on `|aᵢⱼ|`); same failure
/// rules as [`inverse`].
pub fn inverse_complex<const N: usize>(a: &[[Complex64; N]; N]) -> Option<[[Complex64; N]; N]> {
    let zero = Complex64::new(0.0, 0.0);
    let mut m = *a;
    let mut inv = [[zero; N]; N];
    let mut scale = 0.0f64;
    for i in 0..N {
        inv[i][i] = Complex64::new(1.0, 0.0);
        for j in 0..N {
            if !(m[i][j].re.is_finite() && m[i][j].im.is_finite()) {
                return None;
            }
            scale = scale.max(m[i][j].norm());
        }
    }
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    let tol = scale * (N as f64) * f64::EPSILON;
    for col in 0..N {
        let mut piv = col;
        for r in col + 1..N {
            if m[r][col].norm_sqr() > m[piv][col].norm_sqr() {
                piv = r;
            }
        }
        if m[piv][col].norm() <= tol {
            return None;
        }
        m.swap(col, piv);
        inv.swap(col, piv);
        let p = m[col][col].inv();
        for j in 0..N {
            m[col][j] *= p;
            inv[col][j] *= p;
        }
        for r in 0..N {
            if r != col {
                let f = m[r][col];
                if f != zero {
                    for j in 0..N {
                        let (mc, ic) = (m[col][j], inv[col][j]);
                        m[r][j] -= f * mc;
                        inv[r][j] -= f * ic;
                    }
                }
            }
        }
    }
    inv.iter()
        .flatten()
        .all(|v| v.re.is_finite() && v.im.is_finite())
        .then_some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_roundtrip() {
        let a = [[2.0, -1.0, 0.5], [0.3, 4.0, 1.0], [-1.0, 0.2, 3.0]];
        let c = inverse(&a).unwrap();
        for i in 0..3 {
            for k in 0..3 {
                let s: f64 = (0..3).map(|j| c[i][j] * a[j][k]).sum();
                assert!((s - if i == k { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        assert!(inverse(&[[f64::NAN]]).is_none());
        assert!(inverse(&[[0.0]]).is_none());
    }

    #[test]
    fn complex_inverse_roundtrip() {
        let z = |a, b| Complex64::new(a, b);
        let a = [[z(1.0, 2.0), z(0.0, -1.0)], [z(3.0, 0.5), z(-2.0, 1.0)]];
        let c = inverse_complex(&a).unwrap();
        for i in 0..2 {
            for k in 0..2 {
                let s: Complex64 = (0..2).map(|j| c[i][j] * a[j][k]).sum();
                let e = if i == k { 1.0 } else { 0.0 };
                assert!((s - z(e, 0.0)).norm() < 1e-14);
            }
        }
    }

    #[test]
    fn interval_products_enclose_point_products() {
        let c = [[1.0, 2.0], [-3.0, 0.5]];
        let v = [0.1, -0.7];
        let r = pmat_ivec(&c, &ivec_point(&v));
        let p = mat_vec(&c, &v);
        assert!(r[0].contains(p[0]) && r[1].contains(p[1]));
        let m = identity_minus_pmat_imat(
            &c,
            &[
                [Interval::ONE, Interval::ZERO],
                [Interval::ZERO, Interval::ONE],
            ],
        );
        assert!(m[0][0].contains(0.0) && m[1][0].contains(3.0));
        assert!(imat_ivec(&m, &ivec_point(&v))[0].contains(-2.0 * -0.7));
    }
}
