//! Square systems `f : ℝᴺ → ℝᴺ` and `f : ℂᴺ → ℂᴺ` as seen by the Krawczyk test.
//!
//! A system supplies *interval extensions*: for every box `X`, `eval(X) ⊇ {f(x) : x ∈ X}` and
//! `jacobian(X) ⊇ {f'(x) : x ∈ X}` (component-wise). This is the only property the proofs use;
//! with the outward-rounded arithmetic of this crate, any straight-line evaluation of a polynomial
//! on intervals has it. The point methods are plain floating point and only steer the search
//! (Newton refinement, preconditioner); they never enter a proof.
//!
//! The value at the expansion point, `f(y)`, must be enclosed rigorously too: the Krawczyk
//! code obtains it from `enclose_at` (by default `eval([y, y])` on the degenerate box; a system
//! may supply a cheaper evaluation with the same guarantee), never from `eval_point`.

use num_complex::Complex64;

use crate::complex::ComplexInterval;
use crate::linalg::{
    CIMatrix, CIVector, CMidRadMatrix, IMatrix, IVector, civec_mid, civec_point, ivec_mid,
    ivec_point, krawczyk_image_complex_mr,
};
use crate::scalar::{Enclosure, Parts, Scalar};

/// Component-wise midpoint of an interval or rectangle matrix.
fn mat_mid<K: Scalar, const N: usize>(a: &[[K::Iv; N]; N]) -> [[K; N]; N] {
    core::array::from_fn(|r| core::array::from_fn(|c| a[r][c].mid()))
}

/// A square real system `f : ℝᴺ → ℝᴺ` with interval extensions of `f` and of its Jacobian.
///
/// ```
/// use legsight_certify::{Interval, IntervalSystem};
/// /// f(x) = x² − 2.
/// struct Sqrt2;
/// impl IntervalSystem<1> for Sqrt2 {
///     fn eval(&self, x: &[Interval; 1]) -> [Interval; 1] {
///         [x[0].sqr() - Interval::point(2.0)]
///     }
///     fn jacobian(&self, x: &[Interval; 1]) -> [[Interval; 1]; 1] {
///         [[x[0].scale(2.0)]]
///     }
/// }
/// let f = Sqrt2.eval(&[Interval::point(1.5)]);
/// assert!(f[0].contains(0.25));
/// ```
// Kept apart from `ComplexIntervalSystem` (same shape): callers implement one or the other;
// the shared algorithms see both through `SquareSystem`.
pub trait IntervalSystem<const N: usize> {
    /// Interval extension of `f`: must contain `f(x)` for every `x ∈ X`.
    fn eval(&self, x: &IVector<N>) -> IVector<N>;

    /// Interval extension of the Jacobian, `J[i][j] ⊇ {∂fᵢ/∂xⱼ(x) : x ∈ X}`.
    fn jacobian(&self, x: &IVector<N>) -> IMatrix<N>;

    /// Floating-point `f(x)` (not rigorous). Default: midpoint of `eval([x, x])`.
    fn eval_point(&self, x: &[f64; N]) -> [f64; N] {
        ivec_mid(&self.eval(&ivec_point(x)))
    }

    /// Floating-point Jacobian (not rigorous). Default: midpoints of `jacobian([x, x])`.
    fn jacobian_point(&self, x: &[f64; N]) -> [[f64; N]; N] {
        mat_mid(&self.jacobian(&ivec_point(x)))
    }

    /// Rigorous enclosure of `f(x)` at a point: must contain the exact value (it enters the
    /// proofs as the Newton term). Default: `eval([x, x])`; override only with an evaluation
    /// that is at least as rigorous (e.g. mid-rad dot products).
    fn enclose_at(&self, x: &[f64; N]) -> IVector<N> {
        self.eval(&ivec_point(x))
    }
}

/// A square complex-analytic system `f : ℂᴺ → ℂᴺ` (e.g. polynomial) with rectangular complex
/// interval extensions of `f` and of its complex Jacobian `∂fᵢ/∂zⱼ`.
///
/// The real form over `ℝ²ᴺ` is [`RealForm`]; the certification routines work directly in complex
/// arithmetic, which is the same operator (see [`crate::krawczyk`]).
// Kept apart from `IntervalSystem` (same shape): the public trait for ℂ, with its own extras
// (`jacobian_mid_rad`, `has_real_coefficients`).
pub trait ComplexIntervalSystem<const N: usize> {
    /// Interval extension of `f` on rectangles.
    fn eval(&self, z: &CIVector<N>) -> CIVector<N>;

    /// Interval extension of the complex Jacobian `J[i][j] ⊇ {∂fᵢ/∂zⱼ(z) : z ∈ Z}`.
    fn jacobian(&self, z: &CIVector<N>) -> CIMatrix<N>;

    /// Floating-point `f(z)` (not rigorous). Default: midpoint of `eval({z})`.
    fn eval_point(&self, z: &[Complex64; N]) -> [Complex64; N] {
        civec_mid(&self.eval(&civec_point(z)))
    }

    /// Floating-point Jacobian (not rigorous). Default: midpoints of `jacobian({z})`.
    fn jacobian_point(&self, z: &[Complex64; N]) -> [[Complex64; N]; N] {
        mat_mid(&self.jacobian(&civec_point(z)))
    }

    /// Rigorous enclosure of `f(z)` at a point: must contain the exact value (it enters the
    /// proofs as the Newton term). Default: `eval({z})`; override only with an evaluation that
    /// is at least as rigorous (e.g. mid-rad dot products).
    fn enclose_at(&self, z: &[Complex64; N]) -> CIVector<N> {
        self.eval(&civec_point(z))
    }

    /// Optional mid-rad form of the interval Jacobian on `Z`: entry `[i][j] = [re, im]` with
    /// `∂fᵢ/∂zⱼ(z) ∈ <re> + i<im>` for every `z ∈ Z` (the same inclusion as
    /// [`jacobian`](Self::jacobian), without rounding to endpoints). Default `None`: the
    /// Krawczyk code then splits `jacobian(Z)` itself. Return `None` rather than a non-finite
    /// value.
    fn jacobian_mid_rad(&self, z: &CIVector<N>) -> Option<CMidRadMatrix<N>> {
        let _ = z;
        None
    }

    /// `true` only if `f(z̄) = conj(f(z))` for all `z` (e.g. a polynomial system with real
    /// coefficients). Enables the realness proofs of [`crate::certificate`]; answering `true`
    /// wrongly makes `ProvedReal` unsound. Default `false`.
    fn has_real_coefficients(&self) -> bool {
        false
    }
}

/// The real form of a complex system: `ℂᴺ ≅ ℝᴹ` with `M = 2N`, coordinates interleaved as
/// `x = (Re z₁, Im z₁, Re z₂, Im z₂, …)` and `F = (Re f₁, Im f₁, …)`.
///
/// For analytic `f`, the Cauchy–Riemann equations give each 2×2 block of the real Jacobian as
/// `∂(Re fᵢ, Im fᵢ)/∂(Re zⱼ, Im zⱼ) = [[a, −b], [b, a]]` where `a + ib = ∂fᵢ/∂zⱼ`; the adaptor
/// builds exactly that from the complex interval Jacobian. `M ≠ 2N` is a compile-time error.
///
/// ```
/// use legsight_certify::{ComplexIntervalSystem, ComplexInterval, Interval, IntervalSystem, RealForm};
/// use num_complex::Complex64;
/// /// f(z) = z² + 1.
/// struct Zsq;
/// impl ComplexIntervalSystem<1> for Zsq {
///     fn eval(&self, z: &[ComplexInterval; 1]) -> [ComplexInterval; 1] {
///         [z[0].sqr() + Complex64::new(1.0, 0.0)]
///     }
///     fn jacobian(&self, z: &[ComplexInterval; 1]) -> [[ComplexInterval; 1]; 1] {
///         [[z[0].scale(2.0)]]
///     }
/// }
/// let real = RealForm::new(&Zsq);
/// let j = IntervalSystem::<2>::jacobian(&real, &[Interval::point(0.0), Interval::point(1.0)]);
/// assert!(j[0][1].contains(-2.0) && j[1][0].contains(2.0)); // [[0, -2], [2, 0]]
/// ```
#[derive(Debug, Clone, Copy)]
pub struct RealForm<'a, S, const N: usize> {
    sys: &'a S,
}

impl<'a, S: ComplexIntervalSystem<N>, const N: usize> RealForm<'a, S, N> {
    /// Wrap a complex system.
    pub fn new(sys: &'a S) -> Self {
        RealForm { sys }
    }

    /// The wrapped complex system.
    pub fn inner(&self) -> &'a S {
        self.sys
    }
}

/// Real coordinates `(Re z₁, Im z₁, …)` → complex point (M = 2N).
fn to_complex_point<const N: usize, const M: usize>(x: &[f64; M]) -> [Complex64; N] {
    core::array::from_fn(|k| Complex64::new(x[2 * k], x[2 * k + 1]))
}

/// Complex vector (points or rectangles) → real coordinates `(Re z₁, Im z₁, …)` (M = 2N).
fn interleave<T: Parts, const N: usize, const M: usize>(f: &[T; N]) -> [T::Part; M] {
    core::array::from_fn(|i| {
        if i % 2 == 0 {
            f[i / 2].re()
        } else {
            f[i / 2].im()
        }
    })
}

/// Complex Jacobian (points or rectangles) → the real Jacobian of the real form: each entry
/// `a + ib` becomes the Cauchy–Riemann block `[[a, −b], [b, a]]` (M = 2N).
fn real_blocks<T: Parts, const N: usize, const M: usize>(j: &[[T; N]; N]) -> [[T::Part; M]; M] {
    core::array::from_fn(|r| {
        core::array::from_fn(|c| {
            let d = j[r / 2][c / 2];
            match (r % 2, c % 2) {
                (0, 0) | (1, 1) => d.re(),
                (0, _) => -d.im(),
                _ => d.im(),
            }
        })
    })
}

/// Real coordinates `(Re z₁, Im z₁, …)` → complex vector (M = 2N).
fn to_complex_iv<const N: usize, const M: usize>(x: &IVector<M>) -> CIVector<N> {
    core::array::from_fn(|k| ComplexInterval::new(x[2 * k], x[2 * k + 1]))
}

impl<S: ComplexIntervalSystem<N>, const N: usize, const M: usize> IntervalSystem<M>
    for RealForm<'_, S, N>
{
    fn eval(&self, x: &IVector<M>) -> IVector<M> {
        const { assert!(M == 2 * N, "RealForm<N> implements IntervalSystem<2N> only") };
        let f = self.sys.eval(&to_complex_iv::<N, M>(x));
        interleave(&f)
    }

    fn jacobian(&self, x: &IVector<M>) -> IMatrix<M> {
        const { assert!(M == 2 * N, "RealForm<N> implements IntervalSystem<2N> only") };
        let j = self.sys.jacobian(&to_complex_iv::<N, M>(x));
        real_blocks(&j)
    }

    fn enclose_at(&self, x: &[f64; M]) -> IVector<M> {
        const { assert!(M == 2 * N, "RealForm<N> implements IntervalSystem<2N> only") };
        let z: [Complex64; N] = to_complex_point(x);
        let f = self.sys.enclose_at(&z);
        interleave(&f)
    }

    fn eval_point(&self, x: &[f64; M]) -> [f64; M] {
        const { assert!(M == 2 * N, "RealForm<N> implements IntervalSystem<2N> only") };
        let z: [Complex64; N] = to_complex_point(x);
        let f = self.sys.eval_point(&z);
        interleave(&f)
    }

    fn jacobian_point(&self, x: &[f64; M]) -> [[f64; M]; M] {
        const { assert!(M == 2 * N, "RealForm<N> implements IntervalSystem<2N> only") };
        let z: [Complex64; N] = to_complex_point(x);
        let j = self.sys.jacobian_point(&z);
        real_blocks(&j)
    }
}

/// Interleave a complex vector as real coordinates `(Re z₁, Im z₁, …)` for [`RealForm`]
/// (`M = 2N`, checked at compile time).
pub fn complex_to_real<const N: usize, const M: usize>(z: &[Complex64; N]) -> [f64; M] {
    const { assert!(M == 2 * N, "complex_to_real needs M = 2N") };
    interleave(z)
}

/// Inverse of [`complex_to_real`] for boxes: real intervals → rectangles.
pub fn real_box_to_complex<const N: usize, const M: usize>(x: &IVector<M>) -> CIVector<N> {
    const { assert!(M == 2 * N, "real_box_to_complex needs M = 2N") };
    to_complex_iv::<N, M>(x)
}

/// [`IntervalSystem`] and [`ComplexIntervalSystem`] as one crate-internal trait over the field
/// `K` (ℝ or ℂ), so that the Krawczyk code and the certificates are written once. Each method
/// forwards to the system's method of the same role.
pub(crate) trait SquareSystem<K: Scalar, const N: usize> {
    /// Interval extension of the Jacobian on a box.
    fn jacobian_on(&self, x: &[K::Iv; N]) -> [[K::Iv; N]; N];
    /// Rigorous enclosure of `f(y)` at a point.
    fn enclose_value(&self, y: &[K; N]) -> [K::Iv; N];
    /// Floating-point `f(y)`.
    fn value_point(&self, y: &[K; N]) -> [K; N];
    /// Floating-point Jacobian at `y`.
    fn jacobian_at(&self, y: &[K; N]) -> [[K; N]; N];
    /// A fused Krawczyk image from a system-supplied mid-rad Jacobian, where there is one;
    /// `None` (the default) means "evaluate the interval Jacobian".
    #[inline(always)]
    fn fused_image(
        &self,
        c: &[[K; N]; N],
        z: &[K::Iv; N],
        y: &[K; N],
        cf: &[K::Iv; N],
    ) -> Option<[K::Iv; N]> {
        let _ = (c, z, y, cf);
        None
    }
}

/// `SquareSystem<$k, N>` for every `$system<N>` (the two traits name these methods alike).
macro_rules! square_system_for {
    ($system:ident, $k:ty $(, $fused:item)?) => {
        impl<S: $system<N>, const N: usize> SquareSystem<$k, N> for S {
            #[inline(always)]
            fn jacobian_on(&self, x: &[<$k as Scalar>::Iv; N]) -> [[<$k as Scalar>::Iv; N]; N] {
                self.jacobian(x)
            }
            #[inline(always)]
            fn enclose_value(&self, y: &[$k; N]) -> [<$k as Scalar>::Iv; N] {
                self.enclose_at(y)
            }
            #[inline(always)]
            fn value_point(&self, y: &[$k; N]) -> [$k; N] {
                self.eval_point(y)
            }
            #[inline(always)]
            fn jacobian_at(&self, y: &[$k; N]) -> [[$k; N]; N] {
                self.jacobian_point(y)
            }
            $($fused)?
        }
    };
}

square_system_for!(IntervalSystem, f64);
square_system_for!(
    ComplexIntervalSystem,
    Complex64,
    #[inline(always)]
    fn fused_image(
        &self,
        c: &[[Complex64; N]; N],
        z: &CIVector<N>,
        y: &[Complex64; N],
        cf: &CIVector<N>,
    ) -> Option<CIVector<N>> {
        self.jacobian_mid_rad(z)
            .and_then(|a| krawczyk_image_complex_mr(c, &a, z, y, cf))
    }
);
