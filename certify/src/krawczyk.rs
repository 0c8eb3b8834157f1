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

use crate::complex::ComplexInterval;
use crate::error::KrawczykError;
use crate::interval::Interval;
use crate::linalg::{
    CIVector, IVector, cimat_civec, civec_mid, cpmat_civec, identity_minus_cpmat_cimat,
    identity_minus_pmat_imat, imat_ivec, inverse, inverse_complex, ivec_mid,
    krawczyk_image_complex, krawczyk_image_complex_mr, pmat_ivec,
};
use crate::system::{ComplexIntervalSystem, IntervalSystem};

/// Enclosure of `C f(y)` from the rigorous point evaluation [`IntervalSystem::enclose_at`].
///
/// # Errors
/// [`KrawczykError::NonFinite`] if `y` or its enclosure `f(y)` is not finite.
pub fn newton_term<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    y: &[f64; N],
    c: &[[f64; N]; N],
) -> Result<IVector<N>, KrawczykError> {
    if !y.iter().all(|v| v.is_finite()) {
        return Err(KrawczykError::NonFinite);
    }
    let fy = sys.enclose_at(y);
    let cf = pmat_ivec(c, &fy);
    if cf.iter().all(|v| v.is_bounded()) {
        Ok(cf)
    } else {
        Err(KrawczykError::NonFinite)
    }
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
    if !x.iter().all(|v| v.is_bounded()) {
        return Err(KrawczykError::NonFinite);
    }
    if !(0..N).all(|i| x[i].contains(y[i])) {
        return Err(KrawczykError::PointOutsideBox);
    }
    let m = identity_minus_pmat_imat(c, &sys.jacobian(x));
    let mut d = [Interval::ZERO; N];
    for i in 0..N {
        d[i] = x[i] - y[i];
    }
    let mut k = imat_ivec(&m, &d);
    for i in 0..N {
        k[i] = (Interval::point(y[i]) - cf[i]) + k[i];
    }
    Ok(k)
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
    if !x.iter().all(|v| v.is_bounded()) {
        return Err(KrawczykError::NonFinite);
    }
    let y = ivec_mid(x);
    let c = inverse(&sys.jacobian_point(&y)).ok_or(KrawczykError::Singular)?;
    krawczyk(sys, x, &y, &c)
}

/// The uniqueness test `K ⊆ interior(X)`, with `K` non-empty and bounded.
#[inline]
pub fn contracts<const N: usize>(k: &IVector<N>, x: &IVector<N>) -> bool {
    (0..N).all(|i| k[i].is_bounded() && x[i].is_bounded() && k[i].interior_subset(x[i]))
}

/// Enclosure of `C f(y)` for a complex system, from [`ComplexIntervalSystem::enclose_at`].
///
/// # Errors
/// [`KrawczykError::NonFinite`] if `y` or `f({y})` is not finite.
pub fn newton_term_complex<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    y: &[Complex64; N],
    c: &[[Complex64; N]; N],
) -> Result<CIVector<N>, KrawczykError> {
    if !y.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
        return Err(KrawczykError::NonFinite);
    }
    let fy = sys.enclose_at(y);
    let cf = cpmat_civec(c, &fy);
    if cf.iter().all(|v| v.is_bounded()) {
        Ok(cf)
    } else {
        Err(KrawczykError::NonFinite)
    }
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
    if !z.iter().all(|v| v.is_bounded()) {
        return Err(KrawczykError::NonFinite);
    }
    if !(0..N).all(|i| z[i].contains(y[i])) {
        return Err(KrawczykError::PointOutsideBox);
    }
    if let Some(k) = sys
        .jacobian_mid_rad(z)
        .and_then(|a| krawczyk_image_complex_mr(c, &a, z, y, cf))
    {
        return Ok(k);
    }
    let a = sys.jacobian(z);
    if let Some(k) = krawczyk_image_complex(c, &a, z, y, cf) {
        return Ok(k);
    }
    let m = identity_minus_cpmat_cimat(c, &a);
    let mut d = [ComplexInterval::ZERO; N];
    for i in 0..N {
        d[i] = z[i] - y[i];
    }
    let mut k = cimat_civec(&m, &d);
    for i in 0..N {
        k[i] = (ComplexInterval::point(y[i]) - cf[i]) + k[i];
    }
    Ok(k)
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
    if !z.iter().all(|v| v.is_bounded()) {
        return Err(KrawczykError::NonFinite);
    }
    let y = civec_mid(z);
    let c = inverse_complex(&sys.jacobian_point(&y)).ok_or(KrawczykError::Singular)?;
    krawczyk_complex(sys, z, &y, &c)
}

/// The uniqueness test `K ⊆ interior(Z)` for rectangles (both parts, every component).
#[inline]
pub fn contracts_complex<const N: usize>(k: &CIVector<N>, z: &CIVector<N>) -> bool {
    (0..N).all(|i| k[i].is_bounded() && z[i].is_bounded() && k[i].interior_subset(z[i]))
}
