//! The Krawczyk operator and the existence-and-uniqueness test.
//!
//! For `f : ℝᴺ → ℝᴺ` with interval Jacobian `F'`, a box `X`, a point `y ∈ X` and any real
//! `N × N` matrix `C` (in practice `C ≈ f'(y)⁻¹`), the Krawczyk operator is
//!
//! ```text
//! K(X) = y − C f(y) + (I − C F'(X)) (X − y).
//! ```
//!
//! **Theorem** (Krawczyk 1969, Moore 1977; uniqueness: Rump / Neumaier, *Interval Methods for
//! Systems of Equations*, Thm 5.1.7). With `g(x) = x − C f(x)`, the mean-value theorem gives
//! `g(x) ∈ g(y) + (I − C F'(X))(x − y) ⊆ K(X)` for all `x ∈ X`, so
//! 1. every zero of `f` in `X` lies in `K(X)`;
//! 2. if `K(X) ⊆ interior(X)`, then `C` and every matrix of `F'(X)` are nonsingular, `g` is a
//!    contraction of `X` into itself, and `f` has **exactly one** zero in `X` (it lies in `K(X)`).
//!
//! The test is only sound if `f(y)` is enclosed rigorously, so `f(y)` is computed as the interval
//! evaluation on the degenerate box `[y, y]`, and if `y ∈ X`, which [`krawczyk`] checks.
//!
//! **Complex systems.** For analytic `f : ℂᴺ → ℂᴺ` the same operator with complex `y`, a complex
//! point matrix `C` and rectangular complex interval arithmetic ([`krawczyk_complex`]) is the real
//! Krawczyk operator of the real form `ℝ²ᴺ` (see [`crate::RealForm`]) with a preconditioner of
//! Cauchy–Riemann block structure `[[Re c, −Im c], [Im c, Re c]]`: expanding the rectangular
//! products gives the same real interval expressions. Working in `ℂᴺ` halves the work, and the
//! theorem transfers verbatim (exactly one zero in the rectangle box).

use num_complex::Complex64;

use crate::error::KrawczykError;
use crate::linalg::{CIVector, IVector, gauss_jordan};
use crate::scalar::{Enclosure, Scalar};
use crate::system::{ComplexIntervalSystem, IntervalSystem, SquareSystem};

// The real entry points below and their complex twins are the public API names; each only
// forwards to the one generic implementation (`*_in`, at the end of this module).

/// Enclosure of `C f(y)` from the rigorous point evaluation [`IntervalSystem::enclose_at`].
///
/// # Errors
/// [`KrawczykError::NonFinite`] if `y` or its enclosure `f(y)` is not finite.
pub fn newton_term<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    y: &[f64; N],
    c: &[[f64; N]; N],
) -> Result<IVector<N>, KrawczykError> {
    newton_term_in(sys, y, c)
}

/// `K(X) = y − C f(y) + (I − C F'(X))(X − y)` given the enclosure `cf ⊇ C f(y)` from
/// [`newton_term`] (lets callers reuse it across boxes with the same `y` and `C`).
///
/// # Errors
/// [`KrawczykError::PointOutsideBox`] if `y ∉ X`; [`KrawczykError::NonFinite`] if `X` is
/// unbounded or empty.
pub fn krawczyk_with<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    x: &IVector<N>,
    y: &[f64; N],
    c: &[[f64; N]; N],
    cf: &IVector<N>,
) -> Result<IVector<N>, KrawczykError> {
    krawczyk_with_in(sys, x, y, c, cf)
}

/// The Krawczyk operator `K(X)` for a point `y ∈ X` and preconditioner `C`.
///
/// # Errors
/// See [`newton_term`] and [`krawczyk_with`].
///
/// ```
/// use legsight_certify::{Interval, IntervalSystem, krawczyk::{krawczyk, contracts}};
/// struct Sqrt2;
/// impl IntervalSystem<1> for Sqrt2 {
///     fn eval(&self, x: &[Interval; 1]) -> [Interval; 1] { [x[0].sqr() - Interval::point(2.0)] }
///     fn jacobian(&self, x: &[Interval; 1]) -> [[Interval; 1]; 1] { [[x[0].scale(2.0)]] }
/// }
/// let x = [Interval::new(1.4, 1.5).unwrap()];
/// let y = [1.45];
/// let c = [[1.0 / 2.9]];
/// let k = krawczyk(&Sqrt2, &x, &y, &c).unwrap();
/// assert!(contracts(&k, &x));                    // exactly one zero in [1.4, 1.5] ...
/// assert!(k[0].contains(std::f64::consts::SQRT_2)); // ... and it lies in K(X)
/// ```
pub fn krawczyk<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    x: &IVector<N>,
    y: &[f64; N],
    c: &[[f64; N]; N],
) -> Result<IVector<N>, KrawczykError> {
    let cf = newton_term(sys, y, c)?;
    krawczyk_with(sys, x, y, c, &cf)
}

/// `K(X)` with `y = mid(X)` and `C = f'(y)⁻¹` (floating-point inverse).
///
/// # Errors
/// [`KrawczykError::Singular`] if `f'(y)` is numerically singular, otherwise as [`krawczyk`].
pub fn krawczyk_mid<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    x: &IVector<N>,
) -> Result<IVector<N>, KrawczykError> {
    krawczyk_mid_in(sys, x)
}

/// The uniqueness test `K ⊆ interior(X)`, with `K` non-empty and bounded.
#[inline]
pub fn contracts<const N: usize>(k: &IVector<N>, x: &IVector<N>) -> bool {
    contracts_in::<f64, N>(k, x)
}

// Complex twins of the public entry points above: named API, forwarding to the same `*_in`.

/// Enclosure of `C f(y)` for a complex system, from [`ComplexIntervalSystem::enclose_at`].
///
/// # Errors
/// [`KrawczykError::NonFinite`] if `y` or `f({y})` is not finite.
pub fn newton_term_complex<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    y: &[Complex64; N],
    c: &[[Complex64; N]; N],
) -> Result<CIVector<N>, KrawczykError> {
    newton_term_in(sys, y, c)
}

/// Complex `K(Z)` given `cf ⊇ C f(y)` from [`newton_term_complex`].
///
/// Evaluated as one fused pass of rigorous mid-rad dot products (`I − C F'(Z)` kept in mid-rad
/// form, `y − cf` folded into the product with `Z − y`); the interval-by-interval evaluation is
/// the fallback for non-finite intermediate values. Both enclose the Krawczyk image.
///
/// # Errors
/// As [`krawczyk_with`].
pub fn krawczyk_complex_with<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    z: &CIVector<N>,
    y: &[Complex64; N],
    c: &[[Complex64; N]; N],
    cf: &CIVector<N>,
) -> Result<CIVector<N>, KrawczykError> {
    krawczyk_with_in(sys, z, y, c, cf)
}

/// The complex Krawczyk operator `K(Z) = y − C f(y) + (I − C F'(Z))(Z − y)` on rectangles.
///
/// # Errors
/// As [`krawczyk`].
pub fn krawczyk_complex<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    z: &CIVector<N>,
    y: &[Complex64; N],
    c: &[[Complex64; N]; N],
) -> Result<CIVector<N>, KrawczykError> {
    let cf = newton_term_complex(sys, y, c)?;
    krawczyk_complex_with(sys, z, y, c, &cf)
}

/// Complex `K(Z)` with `y = mid(Z)` and `C = f'(y)⁻¹`.
///
/// # Errors
/// As [`krawczyk_mid`].
pub fn krawczyk_complex_mid<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    z: &CIVector<N>,
) -> Result<CIVector<N>, KrawczykError> {
    krawczyk_mid_in(sys, z)
}

/// The uniqueness test `K ⊆ interior(Z)` for rectangles (both parts, every component).
#[inline]
pub fn contracts_complex<const N: usize>(k: &CIVector<N>, z: &CIVector<N>) -> bool {
    contracts_in::<Complex64, N>(k, z)
}

/// [`newton_term`] / [`newton_term_complex`] over either field: `C · enclose_at(y)`.
#[inline]
pub(crate) fn newton_term_in<K: Scalar, S: SquareSystem<K, N>, const N: usize>(
    sys: &S,
    y: &[K; N],
    c: &[[K; N]; N],
) -> Result<[K::Iv; N], KrawczykError> {
    if !y.iter().all(|v| v.is_finite()) {
        return Err(KrawczykError::NonFinite);
    }
    let fy = sys.enclose_value(y);
    let cf = K::pmat_ivec(c, &fy);
    if cf.iter().all(|v| v.is_bounded()) {
        Ok(cf)
    } else {
        Err(KrawczykError::NonFinite)
    }
}

/// [`krawczyk_with`] / [`krawczyk_complex_with`] over either field: the fused mid-rad image
/// where the field or the system has one, else `(y − cf) + (I − C A)(X − y)` interval by
/// interval.
#[inline]
pub(crate) fn krawczyk_with_in<K: Scalar, S: SquareSystem<K, N>, const N: usize>(
    sys: &S,
    x: &[K::Iv; N],
    y: &[K; N],
    c: &[[K; N]; N],
    cf: &[K::Iv; N],
) -> Result<[K::Iv; N], KrawczykError> {
    if !x.iter().all(|v| v.is_bounded()) {
        return Err(KrawczykError::NonFinite);
    }
    if !(0..N).all(|i| x[i].contains(y[i])) {
        return Err(KrawczykError::PointOutsideBox);
    }
    if let Some(k) = sys.fused_image(c, x, y, cf) {
        return Ok(k);
    }
    let a = sys.jacobian_on(x);
    if let Some(k) = K::fused_image(c, &a, x, y, cf) {
        return Ok(k);
    }
    let m = K::identity_minus_pmat_imat(c, &a);
    let d: [K::Iv; N] = core::array::from_fn(|i| x[i] - y[i]);
    let mut k = K::imat_ivec(&m, &d);
    for i in 0..N {
        k[i] = (K::Iv::point(y[i]) - cf[i]) + k[i];
    }
    Ok(k)
}

/// [`krawczyk_mid`] / [`krawczyk_complex_mid`] over either field.
fn krawczyk_mid_in<K: Scalar, S: SquareSystem<K, N>, const N: usize>(
    sys: &S,
    x: &[K::Iv; N],
) -> Result<[K::Iv; N], KrawczykError> {
    if !x.iter().all(|v| v.is_bounded()) {
        return Err(KrawczykError::NonFinite);
    }
    let y: [K; N] = core::array::from_fn(|i| x[i].mid());
    let c = gauss_jordan(&sys.jacobian_at(&y)).ok_or(KrawczykError::Singular)?;
    let cf = newton_term_in(sys, &y, &c)?;
    krawczyk_with_in(sys, x, &y, &c, &cf)
}

/// [`contracts`] / [`contracts_complex`] over either field.
#[inline]
pub(crate) fn contracts_in<K: Scalar, const N: usize>(k: &[K::Iv; N], x: &[K::Iv; N]) -> bool {
    (0..N).all(|i| k[i].is_bounded() && x[i].is_bounded() && k[i].interior_subset(x[i]))
}
