//! Krawczyk certificates for the solutions of the Study system ([`super::study`]), with
//! rigorous interval coefficients.
//!
//! The system is certified in a *real* chart `r.e = 1` (`r` a real vector chosen so that no
//! solution is near `r.e = 0`), so that its coefficients are real and the certify crate can
//! prove realness: a real solution's box is shown to contain exactly one solution and to be
//! symmetric under conjugation ([`legsight_certify::Realness::ProvedReal`]); a non-real one's
//! box excludes the real subspace ([`legsight_certify::Realness::ProvedNonReal`]).
//!
//! **Coefficients.** The problem is posed in normalised coordinates (leg points shifted by
//! floating-point vectors and divided by a power of two, see [`super::problem`]); the shifts
//! are not exact, so every coefficient is an interval computed with outward rounding from the
//! user's numbers. The interval extensions below hold for every coefficient value in those
//! intervals, hence for the exact system of the user's input.
//!
//! **Evaluation.** Each equation is `f_i(z) = c_i + sum_j L_ij z_j + sum_{j<=k} Q_ijk z_j z_k`
//! with real mid-rad coefficients ([`MidRad`]); the monomials `z_j z_k` of a box are enclosed
//! once, then each real and imaginary part is one rigorous mid-rad dot product
//! ([`mr_dot_pairs`]). The Jacobian entries `L_im + sum_k D_imk z_k` (`D_imm = 2 Q_imm`,
//! `D_imk = Q_i,min,max`) likewise.

use super::quat::Mat4;
use super::study::{C, DIM, LegQuadric};
use legsight_certify::linalg::{CIMatrix, CIVector, CMidRadMatrix, MidRad, mr_dot_pairs};
use legsight_certify::{ComplexInterval, ComplexIntervalSystem, Interval};

/// Number of monomials `z_j z_k`, `j <= k`, of eight unknowns.
const MONOMIALS: usize = DIM * (DIM + 1) / 2;
/// Terms of an equation's mid-rad dot product: constant, 8 linear, 36 quadratic.
const TERMS: usize = 1 + DIM + MONOMIALS;

/// The eight quadrics in dense form: `quad[i][j][k]` (`j <= k`, zero below the diagonal),
/// `lin[i][j]`, `cst[i]`, over a coefficient ring `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseQuadrics<T> {
    /// Quadratic coefficients, upper triangle.
    pub quad: [[[T; DIM]; DIM]; DIM],
    /// Linear coefficients.
    pub lin: [[T; DIM]; DIM],
    /// Constants.
    pub cst: [T; DIM],
}

/// The dense form of the chart `h.e - 1`, the Study quadric `e.g` and the six leg quadrics
/// `c (e.e) + 4 (g.g) + g^T K e + e^T S e`: `Q[e_j][e_j] = c + S_jj`,
/// `Q[e_j][e_k] = S_jk + S_kj` (`j < k`), `Q[g_j][g_j] = 4`, `Q[e_k][g_j] = K_jk`,
/// `Q[e_k][g_k] = 1` in the Study row.
pub fn dense_quadrics<T>(
    legs: &[LegQuadric<T>; 6],
    chart: &[T; 4],
    zero: T,
    one: T,
) -> DenseQuadrics<T>
where
    T: super::quat::Ring,
{
    let mut quad = [[[zero; DIM]; DIM]; DIM];
    let mut lin = [[zero; DIM]; DIM];
    let mut cst = [zero; DIM];
    lin[0][..4].copy_from_slice(chart);
    cst[0] = -one;
    for k in 0..4 {
        quad[1][k][4 + k] = one;
    }
    for (n, leg) in legs.iter().enumerate() {
        let q = &mut quad[2 + n];
        let s: &Mat4<T> = &leg.s;
        for j in 0..4 {
            q[j][j] = leg.c + s[j][j];
            for k in j + 1..4 {
                q[j][k] = s[j][k] + s[k][j];
            }
            q[4 + j][4 + j] = one * 4.0;
            for k in 0..4 {
                q[k][4 + j] = leg.k[j][k];
            }
        }
    }
    DenseQuadrics { quad, lin, cst }
}

/// The Study system with rigorous (mid-rad) real coefficients: a
/// [`ComplexIntervalSystem<8>`] with real coefficients (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct IntervalStudySystem {
    /// `(coefficient, j, k)` of each equation's monomials, constant first (`j = k = DIM`),
    /// then linear (`k = DIM`), then quadratic.
    terms: [[(MidRad, u8, u8); TERMS]; DIM],
    /// `lin[i][m]`: the constant part of `df_i/dz_m`.
    dlin: [[MidRad; DIM]; DIM],
    /// `d[i][m][k]`: the coefficient of `z_k` in `df_i/dz_m`.
    d: [[[MidRad; DIM]; DIM]; DIM],
    /// Midpoints of `quad`, `lin`, `cst` for the floating-point evaluations.
    mid: DenseQuadrics<f64>,
}

fn mr_of(x: Interval) -> MidRad {
    MidRad::of(x)
}

fn entire() -> Interval {
    Interval::ENTIRE
}

fn to_iv(v: Option<MidRad>) -> Interval {
    match v {
        Some(m) => {
            let i = m.to_interval();
            if i.is_empty() { entire() } else { i }
        }
        None => entire(),
    }
}

impl IntervalStudySystem {
    /// The system of the interval leg quadrics in the real chart `r.e = 1`.
    pub fn new(legs: &[LegQuadric<Interval>; 6], chart: &[f64; 4]) -> Self {
        Self::with_g_scale(legs, chart, 1.0)
    }

    /// The system in the unknowns `(e, g')` with `g = sigma g'` for a power of two `sigma`
    /// (exact scaling of the coefficients: a coefficient of a monomial of degree `k` in `g` is
    /// multiplied by `sigma^k`). Solutions far from the origin in `g` (poses far away) are
    /// better conditioned in these unknowns.
    pub fn with_g_scale(legs: &[LegQuadric<Interval>; 6], chart: &[f64; 4], sigma: f64) -> Self {
        let mut dense = dense_quadrics(
            legs,
            &chart.map(Interval::point),
            Interval::ZERO,
            Interval::ONE,
        );
        if sigma != 1.0 {
            let w = |j: usize| if j >= 4 { sigma } else { 1.0 };
            for i in 0..DIM {
                for j in 0..DIM {
                    dense.lin[i][j] = dense.lin[i][j].scale(w(j));
                    for k in j..DIM {
                        dense.quad[i][j][k] = dense.quad[i][j][k].scale(w(j) * w(k));
                    }
                }
            }
        }
        let zero = MidRad::point(0.0);
        let mut terms = [[(zero, 0u8, 0u8); TERMS]; DIM];
        let mut d = [[[zero; DIM]; DIM]; DIM];
        let mut dlin = [[zero; DIM]; DIM];
        for i in 0..DIM {
            let mut t = 0;
            terms[i][t] = (mr_of(dense.cst[i]), DIM as u8, DIM as u8);
            t += 1;
            for j in 0..DIM {
                terms[i][t] = (mr_of(dense.lin[i][j]), j as u8, DIM as u8);
                dlin[i][j] = mr_of(dense.lin[i][j]);
                t += 1;
            }
            for j in 0..DIM {
                for k in j..DIM {
                    let q = mr_of(dense.quad[i][j][k]);
                    terms[i][t] = (q, j as u8, k as u8);
                    t += 1;
                    if j == k {
                        d[i][j][j] = q.double();
                    } else {
                        d[i][j][k] = q;
                        d[i][k][j] = q;
                    }
                }
            }
        }
        let mid = DenseQuadrics {
            quad: dense.quad.map(|m| m.map(|r| r.map(|v| v.mid()))),
            lin: dense.lin.map(|r| r.map(|v| v.mid())),
            cst: dense.cst.map(|v| v.mid()),
        };
        Self {
            terms,
            dlin,
            d,
            mid,
        }
    }

    /// Rigorous `f(Z)` from the mid-rad parts `(re, im)` of the box.
    fn eval_mr(&self, z: &[(MidRad, MidRad); DIM]) -> CIVector<DIM> {
        let one = MidRad::point(1.0);
        let zero = MidRad::point(0.0);
        // Monomials z_j z_k (rectangular products), indexed [j][k], j <= k.
        let mut w = [[(zero, zero); DIM]; DIM];
        for j in 0..DIM {
            for k in j..DIM {
                let (a, b) = z[j];
                let (c, e) = z[k];
                let re = mr_dot_pairs([(a, c), (-b, e)]);
                let im = mr_dot_pairs([(a, e), (b, c)]);
                match (re, im) {
                    (Some(re), Some(im)) => w[j][k] = (re, im),
                    _ => return [ComplexInterval::new(entire(), entire()); DIM],
                }
            }
        }
        core::array::from_fn(|i| {
            let parts = |imag: bool| {
                let terms: [(MidRad, MidRad); TERMS] = core::array::from_fn(|t| {
                    let (q, j, k) = self.terms[i][t];
                    let (j, k) = (j as usize, k as usize);
                    let v = if j == DIM {
                        if imag { zero } else { one }
                    } else if k == DIM {
                        if imag { z[j].1 } else { z[j].0 }
                    } else if imag {
                        w[j][k].1
                    } else {
                        w[j][k].0
                    };
                    (q, v)
                });
                to_iv(mr_dot_pairs(terms))
            };
            ComplexInterval::new(parts(false), parts(true))
        })
    }

    /// Rigorous mid-rad Jacobian from the mid-rad parts of the box; `None` on overflow.
    fn jacobian_mr(&self, z: &[(MidRad, MidRad); DIM]) -> Option<CMidRadMatrix<DIM>> {
        let one = MidRad::point(1.0);
        let zero = MidRad::point(0.0);
        let mut out = [[[zero; 2]; DIM]; DIM];
        for i in 0..DIM {
            for m in 0..DIM {
                let re = mr_dot_pairs::<{ DIM + 1 }>(core::array::from_fn(|t| {
                    if t == DIM {
                        (self.dlin[i][m], one)
                    } else {
                        (self.d[i][m][t], z[t].0)
                    }
                }))?;
                let im = mr_dot_pairs::<DIM>(core::array::from_fn(|t| (self.d[i][m][t], z[t].1)))?;
                out[i][m] = [re, im];
            }
        }
        Some(out)
    }
}

fn split_box(z: &CIVector<DIM>) -> [(MidRad, MidRad); DIM] {
    z.map(|v| (MidRad::of(v.re), MidRad::of(v.im)))
}

fn split_point(z: &[C; DIM]) -> [(MidRad, MidRad); DIM] {
    z.map(|v| (MidRad::point(v.re), MidRad::point(v.im)))
}

impl ComplexIntervalSystem<DIM> for IntervalStudySystem {
    fn eval(&self, z: &CIVector<DIM>) -> CIVector<DIM> {
        if !z.iter().all(|v| v.is_bounded()) {
            return [ComplexInterval::new(entire(), entire()); DIM];
        }
        self.eval_mr(&split_box(z))
    }

    fn jacobian(&self, z: &CIVector<DIM>) -> CIMatrix<DIM> {
        let full = ComplexInterval::new(entire(), entire());
        if !z.iter().all(|v| v.is_bounded()) {
            return [[full; DIM]; DIM];
        }
        match self.jacobian_mr(&split_box(z)) {
            Some(j) => j.map(|row| {
                row.map(|[re, im]| ComplexInterval::new(to_iv(Some(re)), to_iv(Some(im))))
            }),
            None => [[full; DIM]; DIM],
        }
    }

    fn enclose_at(&self, z: &[C; DIM]) -> CIVector<DIM> {
        if !z.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
            return [ComplexInterval::new(entire(), entire()); DIM];
        }
        self.eval_mr(&split_point(z))
    }

    fn jacobian_mid_rad(&self, z: &CIVector<DIM>) -> Option<CMidRadMatrix<DIM>> {
        if !z.iter().all(|v| v.is_bounded()) {
            return None;
        }
        self.jacobian_mr(&split_box(z))
    }

    fn eval_point(&self, z: &[C; DIM]) -> [C; DIM] {
        let m = &self.mid;
        core::array::from_fn(|i| {
            let mut acc = C::new(m.cst[i], 0.0);
            for j in 0..DIM {
                let mut inner = C::new(m.lin[i][j], 0.0);
                for k in j..DIM {
                    inner += z[k] * m.quad[i][j][k];
                }
                acc += z[j] * inner;
            }
            acc
        })
    }

    fn jacobian_point(&self, z: &[C; DIM]) -> [[C; DIM]; DIM] {
        core::array::from_fn(|i| {
            core::array::from_fn(|m| {
                let mut s = C::new(self.dlin[i][m].m, 0.0);
                for k in 0..DIM {
                    s += z[k] * self.d[i][m][k].m;
                }
                s
            })
        })
    }

    fn has_real_coefficients(&self) -> bool {
        // The coefficient intervals enclose the real coefficients of the exact system.
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gs::study::{StudySystem, ZERO};

    fn legs_f64() -> [LegQuadric<f64>; 6] {
        core::array::from_fn(|n| {
            let t = n as f64;
            let a = [0.3 * t.sin(), 0.5 * t.cos(), 0.05 * t];
            let b = [0.2 * (t + 1.0).cos(), -0.1 * t, 0.3 * t.sin()];
            LegQuadric::new(&a, &b, 0.1 * t - 0.4, 0.0)
        })
    }

    #[test]
    fn interval_evaluations_enclose_the_point_system() {
        let legs = legs_f64();
        let chart = [0.9, 0.1, -0.3, 0.2];
        let ilegs: [LegQuadric<Interval>; 6] = legs.map(|l| LegQuadric {
            c: Interval::point(l.c),
            k: l.k.map(|r| r.map(Interval::point)),
            s: l.s.map(|r| r.map(Interval::point)),
        });
        let sys = IntervalStudySystem::new(&ilegs, &chart);
        let point = StudySystem {
            chart: chart.map(|v| C::new(v, 0.0)),
            legs: legs.map(|l| LegQuadric {
                c: C::new(l.c, 0.0),
                k: l.k.map(|r| r.map(|v| C::new(v, 0.0))),
                s: l.s.map(|r| r.map(|v| C::new(v, 0.0))),
            }),
        };
        let x: [C; DIM] = core::array::from_fn(|k| C::new(0.3 - 0.1 * k as f64, 0.02 * k as f64));
        let (f, j) = point.eval_jacobian(&x);
        let fe = sys.enclose_at(&x);
        let fp = sys.eval_point(&x);
        let jp = sys.jacobian_point(&x);
        for i in 0..DIM {
            assert!(fe[i].re.contains(f[i].re) || (fe[i].re.mid() - f[i].re).abs() < 1e-15);
            assert!((fp[i] - f[i]).norm() < 1e-14);
            for m in 0..DIM {
                assert!((jp[i][m] - j[i][m]).norm() < 1e-14, "J[{i}][{m}]");
            }
        }
        // A box around x encloses f and f' at points inside it.
        let r = 1e-3;
        let b: CIVector<DIM> =
            x.map(|v| ComplexInterval::new(Interval::mid_rad(v.re, r), Interval::mid_rad(v.im, r)));
        let fb = sys.eval(&b);
        let jb = sys.jacobian(&b);
        let y: [C; DIM] = core::array::from_fn(|k| x[k] + C::new(0.7 * r, -0.4 * r));
        let (fy, jy) = point.eval_jacobian(&y);
        for i in 0..DIM {
            assert!(fb[i].contains(fy[i]), "f[{i}]");
            for m in 0..DIM {
                assert!(jb[i][m].contains(jy[i][m]), "J[{i}][{m}]");
            }
        }
        let _ = ZERO;
    }
}
