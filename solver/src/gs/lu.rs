//! Dense complex LU factorisation with partial pivoting for the small square systems of the
//! path tracker and the polish (`P A = L U`, unit lower `L`): [`Lu`] on row-major arrays, and
//! [`LaneLu`] on columns of [`Lanes`] for the tracker's 7 x 7 systems.

use super::lanes::Lanes;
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

/// The order of the tracker's systems ([`LaneLu`]).
pub const LANE_ORDER: usize = 7;

/// An LU factorisation with partial pivoting of a 7 x 7 complex matrix given by its columns,
/// row `i` in lane `i` (lane 7 unused and zero): the seven columns of an 8-column array other
/// than a skipped one (the path tracker's chart column).
///
/// Elimination step `k` picks as pivot row `p_k` the row of the largest `|re| + |im|` in column
/// `k` among the rows not yet pivots, and subtracts `m_i` times row `p_k` from every such row
/// `i`, `m_i = a_ik / a_(p_k)k`: Gaussian elimination with partial pivoting, the rows left in
/// place (`U` is `A` reduced, read in the row order `p_0, ..., p_6`). A column update is one
/// lane-wise operation on the whole column, with no row exchanges. The factorisation is
/// computed in place ([`LaneLu::factor`]), so one workspace serves a whole path.
#[derive(Debug, Clone, Copy)]
pub struct LaneLu {
    /// The multipliers `m_k` of step `k` (zero outside the rows not yet pivots after step `k`).
    m: [Lanes; LANE_ORDER - 1],
    /// Column `k` of `U` off the diagonal: zero outside the rows `p_0..p_(k-1)`.
    u: [Lanes; LANE_ORDER],
    /// `1 / u_(p_k)k`.
    dinv: [C; LANE_ORDER],
    /// The pivot row `p_k` of step `k`.
    piv: [usize; LANE_ORDER],
}

impl Default for LaneLu {
    fn default() -> Self {
        Self {
            m: [Lanes::ZERO; LANE_ORDER - 1],
            u: [Lanes::ZERO; LANE_ORDER],
            dinv: [C::new(0.0, 0.0); LANE_ORDER],
            piv: [0; LANE_ORDER],
        }
    }
}

impl LaneLu {
    /// Factors the matrix of the columns of `a` other than column `skip` (in their order),
    /// overwriting `a`; `false` if a pivot is zero or not finite (the matrix is singular to
    /// working precision), and then the factorisation is not usable.
    #[inline(always)]
    pub fn factor(&mut self, a: &mut [Lanes; LANE_ORDER + 1], skip: usize) -> bool {
        let col = |k: usize| if k < skip { k } else { k + 1 };
        // Rows not yet pivots (lane 7 is none of the rows).
        let mut free = [true; LANE_ORDER + 1];
        free[LANE_ORDER] = false;
        for k in 0..LANE_ORDER {
            let ck = col(k);
            // The pivot: the free row of the largest |re| + |im| (branch-free scan).
            let mut size = [0.0f64; LANE_ORDER + 1];
            for r in 0..=LANE_ORDER {
                let v = a[ck].re[r].abs() + a[ck].im[r].abs();
                size[r] = if free[r] { v } else { -1.0 };
            }
            let mut p = 0;
            let mut best = size[0];
            for (r, &v) in size.iter().enumerate().take(LANE_ORDER).skip(1) {
                let better = v > best;
                best = if better { v } else { best };
                p = if better { r } else { p };
            }
            if best <= 0.0 || !best.is_finite() {
                return false;
            }
            let mut done = [false; LANE_ORDER + 1];
            for r in 0..LANE_ORDER {
                done[r] = !free[r];
            }
            self.u[k] = a[ck].select(&done);
            free[p] = false;
            self.piv[k] = p;
            let inv = a[ck].get(p).inv();
            self.dinv[k] = inv;
            if k + 1 < LANE_ORDER {
                let mk = (a[ck] * Lanes::splat(inv)).select(&free);
                for c in k + 1..LANE_ORDER {
                    let cc = col(c);
                    a[cc] = a[cc].sub_scaled(&mk, a[cc].get(p));
                }
                self.m[k] = mk;
            }
        }
        true
    }

    /// Solves `A x = b` (row `i` of `b` and unknown `i` of `x` in lane `i`; lane 7 of `x` is
    /// zero).
    #[inline(always)]
    pub fn solve(&self, b: &Lanes) -> Lanes {
        let mut y = *b;
        for k in 0..LANE_ORDER - 1 {
            y = y.sub_scaled(&self.m[k], y.get(self.piv[k]));
        }
        let mut x = Lanes::ZERO;
        for k in (0..LANE_ORDER).rev() {
            let t = y.get(self.piv[k]) * self.dinv[k];
            x.set(k, t);
            y = y.sub_scaled(&self.u[k], t);
        }
        x
    }
}

/// The maximum modulus of a vector's entries.
#[inline(always)]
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

    #[test]
    fn lane_lu_agrees_with_the_row_lu() {
        // A matrix whose pivots need row exchanges (zero leading entries).
        let a: [[C; LANE_ORDER]; LANE_ORDER] = core::array::from_fn(|i| {
            core::array::from_fn(|k| {
                let t = (3 * i + 5 * k) as f64;
                if k < i.min(2) && i < 4 {
                    z0()
                } else {
                    C::new(t.sin(), (0.7 * t).cos() - 0.3)
                }
            })
        });
        let x: [C; LANE_ORDER] =
            core::array::from_fn(|i| C::new(1.0 - 0.3 * i as f64, 0.2 * i as f64));
        let b: [C; LANE_ORDER] =
            core::array::from_fn(|i| (0..LANE_ORDER).map(|k| a[i][k] * x[k]).sum());
        // Seven columns at 0, 1, 3, ..., 7; column 2 (skipped) is garbage.
        let cols: [Lanes; LANE_ORDER + 1] = core::array::from_fn(|c| {
            let mut v = Lanes::splat(C::new(9.0, -9.0));
            if c != 2 {
                let k = if c < 2 { c } else { c - 1 };
                for i in 0..LANE_ORDER {
                    v.set(i, a[i][k]);
                }
                v.set(7, C::new(0.0, 0.0));
            }
            v
        });
        let mut bl = Lanes::ZERO;
        for i in 0..LANE_ORDER {
            bl.set(i, b[i]);
        }
        let mut lu = LaneLu::default();
        let mut work = cols;
        assert!(lu.factor(&mut work, 2));
        let y = lu.solve(&bl);
        let r = Lu::factor(&a).unwrap().solve(&b);
        for i in 0..LANE_ORDER {
            assert!((y.get(i) - x[i]).norm() < 1e-12, "{i}");
            assert!((y.get(i) - r[i]).norm() < 1e-13, "{i}");
        }
        assert_eq!(y.get(7), z0());
        // A singular matrix (a zero column) is refused.
        let mut s = cols;
        s[4] = Lanes::ZERO;
        assert!(!lu.factor(&mut s, 2));
    }

    fn z0() -> C {
        C::new(0.0, 0.0)
    }
}
