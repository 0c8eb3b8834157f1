//! Dense quadratic systems `f : ℂᴺ → ℂᴺ`, a ready-made [`ComplexIntervalSystem`].
//!
//! ```text
//! fᵢ(z) = Σ_{j ≤ k} Qᵢⱼₖ zⱼ zₖ + Σⱼ Lᵢⱼ zⱼ + cᵢ
//! ∂fᵢ/∂zₘ = Σ_{k ≠ m} Qᵢ,min(m,k),max(m,k) zₖ + 2 Qᵢₘₘ zₘ + Lᵢₘ
//! ```
//!
//! Only the upper triangle (`j ≤ k`) of each `Qᵢ` is used, so every coefficient of `f` and of its
//! derivative is a floating-point number exactly (doubling is exact), and the interval
//! evaluation `fᵢ(Z) = cᵢ + Σⱼ Lᵢⱼ Zⱼ + Σ_{j≤k} Qᵢⱼₖ (ZⱼZₖ)` (products enclosed once, then a
//! mid-rad dot product with point coefficients) encloses the exact polynomial with these
//! coefficients. (If the coefficients were themselves rounded from some other data, the
//! proofs are about the rounded system.)

use num_complex::Complex64;

use crate::complex::ComplexInterval;
use crate::linalg::{CIMatrix, CIVector, CMrAcc, cdot, cdot_with, cmr_parts};
use crate::system::ComplexIntervalSystem;

/// A square system of `N` quadratic polynomials in `N` complex unknowns (Bézout number `2ᴺ`).
///
/// ```
/// use legsight_certify::{certify_complex, CertifyOptions, ComplexQuadraticSystem, Realness};
/// use num_complex::Complex64;
/// let c = |re| Complex64::new(re, 0.0);
/// // f₁ = z₁² + z₂² − 4, f₂ = z₁ − z₂ (a degenerate "quadratic" is fine).
/// let mut q = [[[c(0.0); 2]; 2]; 2];
/// q[0][0][0] = c(1.0);
/// q[0][1][1] = c(1.0);
/// let lin = [[c(0.0), c(0.0)], [c(1.0), c(-1.0)]];
/// let sys = ComplexQuadraticSystem::new(q, lin, [c(-4.0), c(0.0)]);
/// assert!(sys.is_real());
/// let s = 2f64.sqrt();
/// let cert = certify_complex(&sys, &[c(1.414), c(1.414)], &CertifyOptions::default());
/// assert!(cert.status.is_unique());
/// assert_eq!(cert.realness, Realness::ProvedReal);
/// assert!(cert.enclosure[0].contains(c(s)));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ComplexQuadraticSystem<const N: usize> {
    quad: [[[Complex64; N]; N]; N],
    lin: [[Complex64; N]; N],
    constant: [Complex64; N],
    /// `deriv[i][m][k]`: coefficient of `zₖ` in `∂fᵢ/∂zₘ`.
    deriv: [[[Complex64; N]; N]; N],
    real: bool,
}

impl<const N: usize> ComplexQuadraticSystem<N> {
    /// Build from `quad[i][j][k]` (only `j ≤ k` is read; the rest is ignored), `lin[i][j]` and
    /// `constant[i]`.
    pub fn new(
        quad: [[[Complex64; N]; N]; N],
        lin: [[Complex64; N]; N],
        constant: [Complex64; N],
    ) -> Self {
        let zero = Complex64::new(0.0, 0.0);
        let mut q = quad;
        for qi in q.iter_mut() {
            for (j, row) in qi.iter_mut().enumerate() {
                for v in row.iter_mut().take(j) {
                    *v = zero;
                }
            }
        }
        let deriv = core::array::from_fn(|i| {
            core::array::from_fn(|m| {
                core::array::from_fn(|k| {
                    if k == m {
                        q[i][m][m] * 2.0
                    } else {
                        q[i][m.min(k)][m.max(k)]
                    }
                })
            })
        });
        let real = q.iter().flatten().flatten().all(|v| v.im == 0.0)
            && lin.iter().flatten().all(|v| v.im == 0.0)
            && constant.iter().all(|v| v.im == 0.0);
        ComplexQuadraticSystem {
            quad: q,
            lin,
            constant,
            deriv,
            real,
        }
    }

    /// Plain interval evaluation of `fᵢ` (fallback when mid-rad values overflow).
    fn eval_slow(&self, i: usize, z: &CIVector<N>) -> ComplexInterval {
        let mut acc = ComplexInterval::point(self.constant[i]);
        for j in 0..N {
            let mut inner = ComplexInterval::point(self.lin[i][j]);
            for k in j..N {
                inner = inner + z[k].mul_point(self.quad[i][j][k]);
            }
            acc = acc + z[j] * inner;
        }
        acc
    }

    /// `true` if every coefficient is real.
    pub fn is_real(&self) -> bool {
        self.real
    }

    /// Upper-triangular quadratic coefficients `Qᵢⱼₖ` (`j ≤ k`; zero below the diagonal).
    pub fn quad(&self) -> &[[[Complex64; N]; N]; N] {
        &self.quad
    }

    /// Linear coefficients `Lᵢⱼ`.
    pub fn lin(&self) -> &[[Complex64; N]; N] {
        &self.lin
    }

    /// Constant terms `cᵢ`.
    pub fn constant(&self) -> &[Complex64; N] {
        &self.constant
    }
}

impl<const N: usize> ComplexIntervalSystem<N> for ComplexQuadraticSystem<N> {
    fn eval(&self, z: &CIVector<N>) -> CIVector<N> {
        // fᵢ = cᵢ + Σⱼ Lᵢⱼ zⱼ + Σ_{j≤k} Qᵢⱼₖ (zⱼzₖ): the products zⱼzₖ are enclosed once for all i,
        // then each fᵢ is one mid-rad dot product with point coefficients.
        let mut zz = [[(0.0, 0.0, 0.0, 0.0); N]; N];
        let mut zp = [(0.0, 0.0, 0.0, 0.0); N];
        for j in 0..N {
            zp[j] = cmr_parts(z[j]);
            for k in j..N {
                zz[j][k] = cmr_parts(cdot_with(Complex64::new(0.0, 0.0), 1, |_| (z[j], z[k])));
            }
        }
        let mut out = [ComplexInterval::ZERO; N];
        for i in 0..N {
            let mut acc = CMrAcc::new(self.constant[i]);
            for j in 0..N {
                acc.add(self.lin[i][j], zp[j]);
                for k in j..N {
                    acc.add(self.quad[i][j][k], zz[j][k]);
                }
            }
            out[i] = match acc.finish() {
                Some(v) => v,
                None => self.eval_slow(i, z),
            };
        }
        out
    }

    fn jacobian(&self, z: &CIVector<N>) -> CIMatrix<N> {
        let mut out = [[ComplexInterval::ZERO; N]; N];
        for i in 0..N {
            for m in 0..N {
                out[i][m] = cdot(self.lin[i][m], &self.deriv[i][m], z);
            }
        }
        out
    }

    fn eval_point(&self, z: &[Complex64; N]) -> [Complex64; N] {
        core::array::from_fn(|i| {
            let mut acc = self.constant[i];
            for j in 0..N {
                let mut inner = self.lin[i][j];
                for k in j..N {
                    inner += self.quad[i][j][k] * z[k];
                }
                acc += z[j] * inner;
            }
            acc
        })
    }

    fn jacobian_point(&self, z: &[Complex64; N]) -> [[Complex64; N]; N] {
        core::array::from_fn(|i| {
            core::array::from_fn(|m| {
                let mut s = self.lin[i][m];
                for k in 0..N {
                    s += self.deriv[i][m][k] * z[k];
                }
                s
            })
        })
    }

    fn has_real_coefficients(&self) -> bool {
        self.real
    }
}
