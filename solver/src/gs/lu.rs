//! Dense complex LU factorisation with partial pivoting for the small square systems of the
//! path tracker (`P A = L U`, unit lower `L`).

use num_complex::Complex64 as C;

/// An LU factorisation of an `N x N` complex matrix.
#[derive(Debug, Clone, Copy)]
pub struct Lu<const N: usize> {
    lu: [[C; N]; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factors `a`; `None` if a pivot is zero or a value is not finite (the matrix is singular
    /// to working precision).
    pub fn factor(a: &[[C; N]; N]) -> Option<Self> {
        let mut lu = *a;
        let mut perm: [usize; N] = core::array::from_fn(|i| i);
        for col in 0..N {
            let mut piv = col;
            let mut best = lu[col][col].l1_norm();
            for r in col + 1..N {
                let v = lu[r][col].l1_norm();
                if v > best {
                    best = v;
                    piv = r;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            if piv != col {
                lu.swap(col, piv);
                perm.swap(col, piv);
            }
            let inv = lu[col][col].inv();
            for r in col + 1..N {
                let f = lu[r][col] * inv;
                lu[r][col] = f;
                if f.re != 0.0 || f.im != 0.0 {
                    for k in col + 1..N {
                        let u = lu[col][k];
                        lu[r][k] -= f * u;
                    }
                }
            }
        }
        Some(Self { lu, perm })
    }

    /// Solves `A x = b`.
    pub fn solve(&self, b: &[C; N]) -> [C; N] {
        let mut y: [C; N] = core::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            let mut s = y[i];
            for k in 0..i {
                s -= self.lu[i][k] * y[k];
            }
            y[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = y[i];
            for k in i + 1..N {
                s -= self.lu[i][k] * y[k];
            }
            y[i] = s / self.lu[i][i];
        }
        y
    }

    /// A cheap estimate of the reciprocal condition number: the ratio of the smallest to the
    /// largest pivot modulus (0 for a singular matrix; 1 for a multiple of a unitary diagonal).
    pub fn pivot_ratio(&self) -> f64 {
        let mut lo = f64::INFINITY;
        let mut hi = 0.0f64;
        for i in 0..N {
            let v = self.lu[i][i].norm();
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if hi > 0.0 { lo / hi } else { 0.0 }
    }
}

/// The maximum modulus of a vector's entries.
pub fn norm_inf<const N: usize>(v: &[C; N]) -> f64 {
    v.iter()
        .fold(0.0f64, |m, z| m.max(z.re.abs().max(z.im.abs())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_refuses_singular() {
        let z = |a, b| C::new(a, b);
        let a = [
            [z(0.0, 0.0), z(2.0, 1.0), z(1.0, 0.0)],
            [z(1.0, -1.0), z(0.5, 0.0), z(0.0, 3.0)],
            [z(4.0, 0.0), z(-1.0, 2.0), z(1.0, 1.0)],
        ];
        let x = [z(1.0, 2.0), z(-0.5, 0.0), z(0.25, -1.0)];
        let b: [C; 3] = core::array::from_fn(|i| (0..3).map(|k| a[i][k] * x[k]).sum());
        let lu = Lu::factor(&a).unwrap();
        let y = lu.solve(&b);
        for i in 0..3 {
            assert!((y[i] - x[i]).norm() < 1e-14);
        }
        assert!(lu.pivot_ratio() > 0.0);
        let s = [[z(1.0, 0.0), z(2.0, 0.0)], [z(2.0, 0.0), z(4.0, 0.0)]];
        assert!(Lu::factor(&s).is_none());
    }
}
