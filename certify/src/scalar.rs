//! The two scalar fields of the crate behind one trait: ℝ (`f64`, enclosed by [`Interval`]) and
//! ℂ (`Complex64`, enclosed by the rectangle [`ComplexInterval`]).
//!
//! Algorithms that do not depend on the field (the Krawczyk operator, ε-inflation, the
//! Gauss–Jordan preconditioner) are written once over [`Scalar`]. Every method is the field's own
//! operation, unchanged, so a generic algorithm monomorphizes to exactly the arithmetic of a
//! hand-written real or complex version: results are bit for bit the same, enclosures exactly
//! as tight.

use core::ops::{Add, MulAssign, Neg, Sub, SubAssign};

use num_complex::Complex64;

use crate::complex::ComplexInterval;
use crate::interval::Interval;
use crate::linalg::{
    self, CIMatrix, CIVector, CMidRadMatrix, IMatrix, IVector, MidRad, cimat_civec, cmat_vec,
    cpmat_civec, identity_minus_cpmat_cimat, identity_minus_pmat_imat, imat_ivec, mat_vec,
    pmat_ivec,
};

/// A number given by its real parts: `x` itself for `f64` / [`Interval`], `(Re, Im)` for
/// `Complex64` / [`ComplexInterval`]. Lets the real-part expansions of complex products be
/// written once for point and interval factors.
pub(crate) trait Parts: Copy {
    /// The type of one real part.
    type Part: Copy + Neg<Output = Self::Part>;
    /// Real part.
    fn re(self) -> Self::Part;
    /// Imaginary part.
    fn im(self) -> Self::Part;
}

/// `Parts for $t` by its fields `re` and `im` of type `$part`.
macro_rules! parts_by_fields {
    ($t:ty, $part:ty) => {
        impl Parts for $t {
            type Part = $part;
            #[inline(always)]
            fn re(self) -> $part {
                self.re
            }
            #[inline(always)]
            fn im(self) -> $part {
                self.im
            }
        }
    };
}

parts_by_fields!(Complex64, f64);
parts_by_fields!(ComplexInterval, Interval);

/// An enclosure of scalars `P`: [`Interval`] for `f64`, [`ComplexInterval`] for `Complex64`.
/// Each method is the type's inherent method of the same name.
pub(crate) trait Enclosure<P>:
    Copy + Add<Output = Self> + Sub<Output = Self> + Sub<P, Output = Self>
{
    /// The empty set.
    const EMPTY: Self;
    /// The degenerate enclosure `{p}`.
    fn point(p: P) -> Self;
    /// `true` for the empty set.
    fn is_empty(self) -> bool;
    /// `true` if non-empty and bounded.
    fn is_bounded(self) -> bool;
    /// `p ∈ self`.
    fn contains(self, p: P) -> bool;
    /// `self ⊆ interior(other)`.
    fn interior_subset(self, other: Self) -> bool;
    /// `true` if the two share no point.
    fn is_disjoint(self, other: Self) -> bool;
    /// `self ∩ other`.
    fn intersect(self, other: Self) -> Self;
    /// A point near the midpoint.
    fn mid(self) -> P;
    /// `max(m, mag of every real part)`, folded part by part.
    fn fold_mag(m: f64, x: Self) -> f64;
}

/// `Enclosure<$p> for $t` by the inherent methods of `$t`, with `fold_mag` given.
macro_rules! enclosure_by_inherent_methods {
    ($t:ident, $p:ty, $fold_mag:expr) => {
        impl Enclosure<$p> for $t {
            const EMPTY: Self = $t::EMPTY;
            #[inline(always)]
            fn point(p: $p) -> Self {
                $t::point(p)
            }
            #[inline(always)]
            fn is_empty(self) -> bool {
                $t::is_empty(self)
            }
            #[inline(always)]
            fn is_bounded(self) -> bool {
                $t::is_bounded(self)
            }
            #[inline(always)]
            fn contains(self, p: $p) -> bool {
                $t::contains(self, p)
            }
            #[inline(always)]
            fn interior_subset(self, other: Self) -> bool {
                $t::interior_subset(self, other)
            }
            #[inline(always)]
            fn is_disjoint(self, other: Self) -> bool {
                $t::is_disjoint(self, other)
            }
            #[inline(always)]
            fn intersect(self, other: Self) -> Self {
                $t::intersect(self, other)
            }
            #[inline(always)]
            fn mid(self) -> $p {
                $t::mid(self)
            }
            #[inline(always)]
            fn fold_mag(m: f64, x: Self) -> f64 {
                $fold_mag(m, x)
            }
        }
    };
}

enclosure_by_inherent_methods!(Interval, f64, |m: f64, x: Interval| m.max(x.mag()));
enclosure_by_inherent_methods!(ComplexInterval, Complex64, |m: f64, x: ComplexInterval| m
    .max(x.re.mag())
    .max(x.im.mag()));

/// ℝ or ℂ: the point arithmetic, its enclosure type [`Scalar::Iv`] and the interval
/// matrix–vector kernels of [`crate::linalg`] for that field.
pub(crate) trait Scalar:
    Copy + PartialEq + Sub<Output = Self> + MulAssign + SubAssign + core::ops::Mul<Output = Self>
{
    /// The enclosure type.
    type Iv: Enclosure<Self>;
    /// `0`.
    const ZERO: Self;
    /// `1`.
    const ONE: Self;
    /// `true` if every real part is finite.
    fn is_finite(self) -> bool;
    /// Pivot size of Gauss–Jordan elimination: `|x|`, or `|Re x| + |Im x|`.
    fn l1(self) -> f64;
    /// `1 / x` (for ℂ, `Complex64::inv`).
    fn recip(self) -> Self;
    /// `max(m, |every real part|)`, folded part by part.
    fn fold_abs(m: f64, x: Self) -> f64;
    /// The same radius `r` for every real part.
    fn splat(r: f64) -> Self;
    /// The box `y ± r` with one radius per real part (`r` holds the radii as its parts).
    fn around(y: Self, r: Self) -> Self::Iv;
    /// Radii `2·max |k − y| + floor` per real part (the ε-inflation step).
    fn inflate(k: Self::Iv, y: Self, floor: f64) -> Self;
    /// `C v` in plain floating point ([`mat_vec`] / [`cmat_vec`]).
    fn mat_vec<const N: usize>(c: &[[Self; N]; N], v: &[Self; N]) -> [Self; N];
    /// `C v` ([`pmat_ivec`] / [`cpmat_civec`]).
    fn pmat_ivec<const N: usize>(c: &[[Self; N]; N], v: &[Self::Iv; N]) -> [Self::Iv; N];
    /// `I − C A` ([`identity_minus_pmat_imat`] / [`identity_minus_cpmat_cimat`]).
    fn identity_minus_pmat_imat<const N: usize>(
        c: &[[Self; N]; N],
        a: &[[Self::Iv; N]; N],
    ) -> [[Self::Iv; N]; N];
    /// `A v` ([`imat_ivec`] / [`cimat_civec`]).
    fn imat_ivec<const N: usize>(a: &[[Self::Iv; N]; N], v: &[Self::Iv; N]) -> [Self::Iv; N];
    /// The fused mid-rad Krawczyk image from the interval Jacobian `a`, where the field has one
    /// (ℂ); `None` (the default) means "use the plain evaluation".
    #[inline(always)]
    fn fused_image<const N: usize>(
        c: &[[Self; N]; N],
        a: &[[Self::Iv; N]; N],
        z: &[Self::Iv; N],
        y: &[Self; N],
        cf: &[Self::Iv; N],
    ) -> Option<[Self::Iv; N]> {
        let _ = (c, a, z, y, cf);
        None
    }
}

/// Upper bound of `|x − y|` over `x ∈ k` (NaN-safe: NaN becomes +∞).
#[inline]
fn dist_up(k: Interval, y: f64) -> f64 {
    let d = (Interval::point(y) - k).mag();
    if d.is_nan() { f64::INFINITY } else { d }
}

// The two `Scalar` impls share their shape by design: each method forwards to its field's kernel.
impl Scalar for f64 {
    type Iv = Interval;
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn l1(self) -> f64 {
        self.abs()
    }
    #[inline(always)]
    fn recip(self) -> f64 {
        1.0 / self
    }
    #[inline(always)]
    fn fold_abs(m: f64, x: f64) -> f64 {
        m.max(x.abs())
    }
    #[inline(always)]
    fn splat(r: f64) -> f64 {
        r
    }
    #[inline(always)]
    fn around(y: f64, r: f64) -> Interval {
        Interval::mid_rad(y, r)
    }
    #[inline(always)]
    fn inflate(k: Interval, y: f64, floor: f64) -> f64 {
        2.0 * dist_up(k, y) + floor
    }
    #[inline(always)]
    fn mat_vec<const N: usize>(c: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
        mat_vec(c, v)
    }
    #[inline(always)]
    fn pmat_ivec<const N: usize>(c: &[[f64; N]; N], v: &IVector<N>) -> IVector<N> {
        pmat_ivec(c, v)
    }
    #[inline(always)]
    fn identity_minus_pmat_imat<const N: usize>(c: &[[f64; N]; N], a: &IMatrix<N>) -> IMatrix<N> {
        identity_minus_pmat_imat(c, a)
    }
    #[inline(always)]
    fn imat_ivec<const N: usize>(a: &IMatrix<N>, v: &IVector<N>) -> IVector<N> {
        imat_ivec(a, v)
    }
}

// Same shape as `Scalar for f64`: each method forwards to the complex kernel.
impl Scalar for Complex64 {
    type Iv = ComplexInterval;
    const ZERO: Complex64 = Complex64::new(0.0, 0.0);
    const ONE: Complex64 = Complex64::new(1.0, 0.0);
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    #[inline(always)]
    fn l1(self) -> f64 {
        self.l1_norm()
    }
    #[inline(always)]
    fn recip(self) -> Complex64 {
        self.inv()
    }
    #[inline(always)]
    fn fold_abs(m: f64, x: Complex64) -> f64 {
        m.max(x.re.abs()).max(x.im.abs())
    }
    #[inline(always)]
    fn splat(r: f64) -> Complex64 {
        Complex64::new(r, r)
    }
    #[inline(always)]
    fn around(y: Complex64, r: Complex64) -> ComplexInterval {
        ComplexInterval::new(Interval::mid_rad(y.re, r.re), Interval::mid_rad(y.im, r.im))
    }
    #[inline(always)]
    fn inflate(k: ComplexInterval, y: Complex64, floor: f64) -> Complex64 {
        Complex64::new(
            2.0 * dist_up(k.re, y.re) + floor,
            2.0 * dist_up(k.im, y.im) + floor,
        )
    }
    #[inline(always)]
    fn mat_vec<const N: usize>(c: &[[Complex64; N]; N], v: &[Complex64; N]) -> [Complex64; N] {
        cmat_vec(c, v)
    }
    #[inline(always)]
    fn pmat_ivec<const N: usize>(c: &[[Complex64; N]; N], v: &CIVector<N>) -> CIVector<N> {
        cpmat_civec(c, v)
    }
    #[inline(always)]
    fn identity_minus_pmat_imat<const N: usize>(
        c: &[[Complex64; N]; N],
        a: &CIMatrix<N>,
    ) -> CIMatrix<N> {
        identity_minus_cpmat_cimat(c, a)
    }
    #[inline(always)]
    fn imat_ivec<const N: usize>(a: &CIMatrix<N>, v: &CIVector<N>) -> CIVector<N> {
        cimat_civec(a, v)
    }
    #[inline(always)]
    fn fused_image<const N: usize>(
        c: &[[Complex64; N]; N],
        a: &CIMatrix<N>,
        z: &CIVector<N>,
        y: &[Complex64; N],
        cf: &CIVector<N>,
    ) -> Option<CIVector<N>> {
        let a: CMidRadMatrix<N> = a.map(|row| row.map(|v| [MidRad::of(v.re), MidRad::of(v.im)]));
        linalg::krawczyk_image_complex_mr(c, &a, z, y, cf)
    }
}
