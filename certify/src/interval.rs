//! Closed real intervals with outward rounding.
//!
//! An [`Interval`] `[lo, hi]` stands for the set `{x ∈ ℝ : lo ≤ x ≤ hi}`. Endpoints may be
//! infinite (`[-∞, hi]`, `[lo, +∞]`, `[-∞, +∞]` = [`Interval::ENTIRE`]) but an interval never
//! contains an infinity itself. The empty set is [`Interval::EMPTY`] (both endpoints NaN).
//!
//! # Rigour
//!
//! Every operation `∘` returns an interval `Z` with `{x ∘ y : x ∈ X, y ∈ Y} ⊆ Z`
//! (*inclusion property*). The machine computes endpoints with IEEE 754 round-to-nearest, whose
//! error is at most half an ulp; widening each computed endpoint by one ulp outward with
//! [`f64::next_down`] / [`f64::next_up`] therefore yields a valid enclosure without switching the
//! rounding mode (portable, no `target-cpu` flag). The price is at most one ulp of extra width per
//! operation compared with directed rounding. `+`, `-`, `*`, `/` and `sqrt` are correctly rounded in
//! IEEE 754, which is what the one-ulp argument needs; transcendental functions are not provided.
//!
//! NaN never yields a false containment: a NaN input gives the empty interval, and the empty
//! interval contains nothing.

use core::fmt;
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::error::IntervalError;

/// A closed real interval `[lo, hi]` (or the empty set), see the [module docs](self).
///
/// Invariant: either both endpoints are NaN (empty), or `lo ≤ hi`, `lo < +∞` and `hi > -∞`.
/// The fields are private so that the invariant cannot be broken; read them with
/// [`lo`](Interval::lo) and [`hi`](Interval::hi).
#[derive(Clone, Copy, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
}

/// Round a computed lower endpoint outward (one ulp down). NaN stays NaN.
#[inline(always)]
fn down(x: f64) -> f64 {
    // Fast path (finite, nonzero): step the bit pattern one ulp towards -∞. Same result as
    // `f64::next_down`, which handles the rare cases (0, ±∞, NaN).
    if x.is_finite() && x != 0.0 {
        let b = x.to_bits();
        f64::from_bits(if x > 0.0 { b - 1 } else { b + 1 })
    } else {
        x.next_down()
    }
}

/// Round a computed upper endpoint outward (one ulp up). NaN stays NaN.
#[inline(always)]
fn up(x: f64) -> f64 {
    if x.is_finite() && x != 0.0 {
        let b = x.to_bits();
        f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
    } else {
        x.next_up()
    }
}

/// Outward rounding of a computed sum or difference, keeping a computed 0: with gradual
/// underflow, `x ± y` rounds to 0 only when it is exactly 0. Keeping exact zeros exact also
/// avoids subnormal endpoints (`next_up(0)`), which are very slow on x86.
#[inline(always)]
fn down_sum(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { down(x) }
}

/// Upward counterpart of [`down_sum`].
#[inline(always)]
fn up_sum(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { up(x) }
}

/// `true` if the computed product or quotient `p` of `x` and `y` is 0 although the exact value
/// is not (underflow): both operands nonzero (for a quotient, pass a finite divisor).
#[inline(always)]
fn underflowed(p: f64, x: f64, y: f64) -> bool {
    p == 0.0 && x != 0.0 && y != 0.0
}

/// `[min ↓, max ↑]` of the four corner values `[a, b, c, d]` of a product or quotient (rounding
/// is monotone, so the rounded minimum is the rounded exact minimum). A computed zero extreme is
/// kept exact unless `underflow()` says a corner value underflowed to 0.
#[inline(always)]
fn round_out_corners([a, b, c, d]: [f64; 4], underflow: impl FnOnce() -> bool) -> Interval {
    let lo = a.min(b).min(c.min(d));
    let hi = a.max(b).max(c.max(d));
    if lo != 0.0 && hi != 0.0 {
        return Interval {
            lo: down(lo),
            hi: up(hi),
        };
    }
    let uf = underflow();
    Interval {
        lo: if lo == 0.0 && !uf { 0.0 } else { down(lo) },
        hi: if hi == 0.0 && !uf { 0.0 } else { up(hi) },
    }
}

/// Product of two endpoints in the interval sense: `0 · ∞ = 0` (the infinite endpoint is a
/// limit, not a member, of the interval).
#[inline(always)]
fn emul(a: f64, b: f64) -> f64 {
    let p = a * b;
    if p.is_nan() { 0.0 } else { p }
}

impl Interval {
    /// The empty set.
    pub const EMPTY: Interval = Interval {
        lo: f64::NAN,
        hi: f64::NAN,
    };
    /// The whole real line `[-∞, +∞]`.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
    /// `[0, 0]`.
    pub const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };
    /// `[1, 1]`.
    pub const ONE: Interval = Interval { lo: 1.0, hi: 1.0 };

    /// The interval `[lo, hi]`.
    ///
    /// # Errors
    /// [`IntervalError::InvalidBounds`] if an endpoint is NaN, `lo > hi`, `lo = +∞` or `hi = -∞`.
    ///
    /// ```
    /// use legsight_certify::Interval;
    /// let x = Interval::new(1.0, 2.0).unwrap();
    /// assert!(x.contains(1.5));
    /// assert!(Interval::new(2.0, 1.0).is_err());
    /// assert!(Interval::new(f64::NAN, 1.0).is_err());
    /// ```
    pub fn new(lo: f64, hi: f64) -> Result<Interval, IntervalError> {
        if lo <= hi && lo < f64::INFINITY && hi > f64::NEG_INFINITY {
            Ok(Interval { lo, hi })
        } else {
            Err(IntervalError::InvalidBounds { lo, hi })
        }
    }

    /// The degenerate interval `[x, x]`; empty if `x` is NaN or infinite.
    #[inline]
    pub fn point(x: f64) -> Interval {
        if x.is_finite() {
            Interval { lo: x, hi: x }
        } else {
            Interval::EMPTY
        }
    }

    /// `[mid - rad, mid + rad]`, rounded outward; empty if an argument is not finite or `rad < 0`.
    pub fn mid_rad(mid: f64, rad: f64) -> Interval {
        if !(mid.is_finite() && rad.is_finite() && rad >= 0.0) {
            return Interval::EMPTY;
        }
        if rad == 0.0 {
            return Interval::point(mid);
        }
        Interval {
            lo: down(mid - rad),
            hi: up(mid + rad),
        }
    }

    /// `(m, r)` with `self ⊆ [m − r, m + r]` for bounded intervals (`m` is not clamped into the
    /// interval, unlike [`mid`](Interval::mid)); `m` is not finite for unbounded or empty input.
    #[inline(always)]
    pub fn mid_rad_parts(self) -> (f64, f64) {
        // Any finite m works as long as r bounds the distances: fl(m − lo) is within half an ulp
        // of the exact difference, so one ulp up bounds it (a computed 0 is exact). Infinite or
        // NaN endpoints make m non-finite, which callers detect.
        if self.lo == self.hi {
            return (self.lo, 0.0); // point intervals (the empty set fails the test: NaN ≠ NaN)
        }
        let m = 0.5 * self.lo + 0.5 * self.hi;
        let r = (m - self.lo).max(self.hi - m);
        (m, up_sum(r))
    }

    /// `[mid − rad ↓, mid + rad ↑]` for finite `mid`, `rad ≥ 0` (crate-internal, no checks).
    #[inline(always)]
    pub(crate) fn from_mid_rad_rounded(mid: f64, rad: f64) -> Interval {
        Interval {
            lo: down_sum(mid - rad),
            hi: up_sum(mid + rad),
        }
    }

    /// Build from endpoints that are known to satisfy the invariant except possibly for NaN,
    /// mapping any NaN to the empty set.
    #[inline(always)]
    fn raw(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            Interval::EMPTY
        } else {
            Interval { lo, hi }
        }
    }

    /// Lower endpoint (NaN for the empty set).
    #[inline(always)]
    pub fn lo(self) -> f64 {
        self.lo
    }

    /// Upper endpoint (NaN for the empty set).
    #[inline(always)]
    pub fn hi(self) -> f64 {
        self.hi
    }

    /// `true` for the empty set.
    #[inline(always)]
    pub fn is_empty(self) -> bool {
        self.lo.is_nan()
    }

    /// `true` if non-empty with both endpoints finite.
    #[inline(always)]
    pub fn is_bounded(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// `x ∈ self` (false for NaN, infinities and the empty set).
    #[inline]
    pub fn contains(self, x: f64) -> bool {
        x.is_finite() && self.lo <= x && x <= self.hi
    }

    /// `true` if `0 ∈ self`.
    #[inline]
    pub fn contains_zero(self) -> bool {
        self.lo <= 0.0 && 0.0 <= self.hi
    }

    /// `self ⊆ other`. The empty set is a subset of every interval.
    #[inline]
    pub fn is_subset(self, other: Interval) -> bool {
        self.is_empty() || (other.lo <= self.lo && self.hi <= other.hi)
    }

    /// `self ⊆ interior(other)`: `other.lo < self.lo` and `self.hi < other.hi`, where an infinite
    /// endpoint of `other` counts as interior (IEEE 1788 `interior`). The empty set is interior to
    /// every interval; callers that need a non-empty enclosure (Krawczyk) test that separately.
    #[inline]
    pub fn interior_subset(self, other: Interval) -> bool {
        if self.is_empty() {
            return true;
        }
        if other.is_empty() {
            return false;
        }
        let lo_ok = other.lo < self.lo || other.lo == f64::NEG_INFINITY;
        let hi_ok = self.hi < other.hi || other.hi == f64::INFINITY;
        lo_ok && hi_ok
    }

    /// `true` if the intervals share no point (true if either is empty).
    #[inline]
    pub fn is_disjoint(self, other: Interval) -> bool {
        self.is_empty() || other.is_empty() || self.hi < other.lo || other.hi < self.lo
    }

    /// Smallest interval containing both (the *interval hull* `self ∪ other`).
    #[inline]
    pub fn hull(self, other: Interval) -> Interval {
        if self.is_empty() {
            other
        } else if other.is_empty() {
            self
        } else {
            Interval {
                lo: self.lo.min(other.lo),
                hi: self.hi.max(other.hi),
            }
        }
    }

    /// `self ∩ other` (empty if disjoint).
    #[inline]
    pub fn intersect(self, other: Interval) -> Interval {
        if self.is_empty() || other.is_empty() {
            return Interval::EMPTY;
        }
        let lo = self.lo.max(other.lo);
        let hi = self.hi.min(other.hi);
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval::EMPTY
        }
    }

    /// Width `hi - lo`, rounded up (so never smaller than the true width); NaN if empty.
    #[inline]
    pub fn width(self) -> f64 {
        let w = self.hi - self.lo;
        if w == 0.0 { 0.0 } else { up(w) }
    }

    /// A finite point of the interval near its midpoint (exact midpoint up to rounding):
    /// `0` for [`ENTIRE`](Interval::ENTIRE), `±f64::MAX` for half-lines, NaN if empty.
    #[inline]
    pub fn mid(self) -> f64 {
        if self.is_empty() {
            return f64::NAN;
        }
        match (self.lo == f64::NEG_INFINITY, self.hi == f64::INFINITY) {
            (true, true) => 0.0,
            (true, false) => -f64::MAX,
            (false, true) => f64::MAX,
            (false, false) => {
                let m = 0.5 * self.lo + 0.5 * self.hi;
                // Halving can underflow for subnormal endpoints; keep the result inside.
                m.clamp(self.lo, self.hi)
            }
        }
    }

    /// Radius: an upper bound of `max(mid - lo, hi - mid)` with `mid = self.mid()`.
    #[inline]
    pub fn rad(self) -> f64 {
        let m = self.mid();
        let r = (m - self.lo).max(self.hi - m);
        if r == 0.0 { 0.0 } else { up(r) }
    }

    /// Magnitude `max{|x| : x ∈ self}` (NaN if empty).
    #[inline]
    pub fn mag(self) -> f64 {
        if self.is_empty() {
            f64::NAN
        } else {
            self.lo.abs().max(self.hi.abs())
        }
    }

    /// Mignitude `min{|x| : x ∈ self}` (0 if `0 ∈ self`, NaN if empty).
    #[inline]
    pub fn mig(self) -> f64 {
        if self.is_empty() {
            f64::NAN
        } else if self.lo > 0.0 {
            self.lo
        } else if self.hi < 0.0 {
            -self.hi
        } else {
            0.0
        }
    }

    /// `{|x| : x ∈ self}` = `[mig, mag]`.
    #[inline]
    pub fn abs(self) -> Interval {
        Interval::raw(self.mig(), self.mag())
    }

    /// `{x² : x ∈ self}`, tighter than `self * self` when `0 ∈ self`.
    ///
    /// ```
    /// use legsight_certify::Interval;
    /// let x = Interval::new(-1.0, 2.0).unwrap();
    /// assert!(x.sqr().contains(0.0) && x.sqr().lo() <= 0.0 && x.sqr().lo() > -1e-300);
    /// assert!((x * x).lo() < -1.9); // dependency problem of plain multiplication
    /// ```
    #[inline]
    pub fn sqr(self) -> Interval {
        if self.is_empty() {
            return Interval::EMPTY;
        }
        let (m, g) = (self.mig(), self.mag());
        let lo = if m == 0.0 { 0.0 } else { down(m * m).max(0.0) };
        let hi = if g == 0.0 { 0.0 } else { up(g * g) };
        Interval { lo, hi }
    }

    /// `{x^n : x ∈ self}` for an integer exponent, by binary powering of outward-rounded endpoint
    /// enclosures (`f64::powi` is not correctly rounded and is not used). Negative exponents
    /// divide `1` by the positive power (giving [`ENTIRE`](Interval::ENTIRE) when `0 ∈ self`).
    pub fn powi(self, n: i32) -> Interval {
        if self.is_empty() {
            return Interval::EMPTY;
        }
        if n == 0 {
            return Interval::ONE;
        }
        if n < 0 {
            return Interval::ONE / self.powi_pos(n.unsigned_abs());
        }
        self.powi_pos(n as u32)
    }

    fn powi_pos(self, n: u32) -> Interval {
        if n.is_multiple_of(2) {
            // Even power: monotone in |x| on [mig, mag].
            let lo = pow_nonneg(Interval::raw(self.mig(), self.mig()), n).lo;
            let hi = pow_nonneg(Interval::raw(self.mag(), self.mag()), n).hi;
            Interval::raw(lo.max(0.0), hi)
        } else {
            // Odd power: monotone increasing.
            let lo = odd_pow_endpoint(self.lo, n).lo;
            let hi = odd_pow_endpoint(self.hi, n).hi;
            Interval::raw(lo, hi)
        }
    }

    /// `{√x : x ∈ self, x ≥ 0}`; empty if `self` has no non-negative point.
    #[inline]
    pub fn sqrt(self) -> Interval {
        if self.is_empty() || self.hi < 0.0 {
            return Interval::EMPTY;
        }
        let lo = if self.lo <= 0.0 {
            0.0
        } else {
            down(self.lo.sqrt()).max(0.0)
        };
        Interval {
            lo,
            hi: if self.hi == 0.0 {
                0.0
            } else {
                up(self.hi.sqrt())
            },
        }
    }

    /// `self / rhs`, failing when `0 ∈ rhs` instead of returning [`ENTIRE`](Interval::ENTIRE)
    /// like the `/` operator does.
    ///
    /// # Errors
    /// [`IntervalError::DivisionByZero`] if `0 ∈ rhs`.
    pub fn checked_div(self, rhs: Interval) -> Result<Interval, IntervalError> {
        if rhs.contains_zero() {
            Err(IntervalError::DivisionByZero)
        } else {
            Ok(self / rhs)
        }
    }

    /// Multiply by a real scalar: `{c·x : x ∈ self}` (empty if `c` is not finite).
    #[inline(always)]
    pub fn scale(self, c: f64) -> Interval {
        if !c.is_finite() || self.is_empty() {
            return Interval::EMPTY;
        }
        if c == 0.0 {
            return Interval::ZERO;
        }
        // Branch-free on the sign of c: the extremes of {c·lo, c·hi}.
        let p = c * self.lo;
        let q = c * self.hi;
        let lo = p.min(q);
        let hi = p.max(q);
        if lo != 0.0 && hi != 0.0 {
            return Interval {
                lo: down(lo),
                hi: up(hi),
            };
        }
        // A computed 0 is exact iff it comes from a zero endpoint (c ≠ 0); else it underflowed.
        let uf = underflowed(p, c, self.lo) || underflowed(q, c, self.hi);
        Interval {
            lo: if lo == 0.0 && !uf { 0.0 } else { down(lo) },
            hi: if hi == 0.0 && !uf { 0.0 } else { up(hi) },
        }
    }
}

/// Enclosure of `x^n` for a point `x` and odd `n` (so the sign is kept).
fn odd_pow_endpoint(x: f64, n: u32) -> Interval {
    if x.is_infinite() {
        return Interval::raw(x, x); // only used as an endpoint source
    }
    if x >= 0.0 {
        pow_nonneg(Interval::raw(x, x), n)
    } else {
        -pow_nonneg(Interval::raw(-x, -x), n)
    }
}

/// `[a]^n` for `a ⊆ [0, ∞]` by square-and-multiply (each step outward rounded).
fn pow_nonneg(a: Interval, mut n: u32) -> Interval {
    let mut base = a;
    let mut acc = Interval::ONE;
    while n > 0 {
        if n & 1 == 1 {
            acc = acc * base;
        }
        n >>= 1;
        if n > 0 {
            base = base.sqr();
        }
    }
    acc
}

impl Default for Interval {
    /// `[0, 0]`.
    fn default() -> Self {
        Interval::ZERO
    }
}

impl From<f64> for Interval {
    /// The point interval `[x, x]` (empty for NaN or infinities).
    fn from(x: f64) -> Self {
        Interval::point(x)
    }
}

impl fmt::Debug for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            write!(f, "[empty]")
        } else {
            write!(f, "[{:e}, {:e}]", self.lo, self.hi)
        }
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl Neg for Interval {
    type Output = Interval;
    /// Exact: `[-hi, -lo]`.
    #[inline(always)]
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    /// `[lo₁ + lo₂ ↓, hi₁ + hi₂ ↑]`.
    #[inline(always)]
    fn add(self, rhs: Interval) -> Interval {
        // No NaN check needed: for valid operands an endpoint sum is NaN only if an operand is
        // empty, and then both are (−∞ + ∞ would need lo = +∞ or hi = −∞, which are invalid).
        Interval {
            lo: down_sum(self.lo + rhs.lo),
            hi: up_sum(self.hi + rhs.hi),
        }
    }
}

impl Sub for Interval {
    type Output = Interval;
    /// `[lo₁ - hi₂ ↓, hi₁ - lo₂ ↑]`.
    #[inline(always)]
    fn sub(self, rhs: Interval) -> Interval {
        // As for `add`, NaN arises only from empty operands (then in both endpoints).
        Interval {
            lo: down_sum(self.lo - rhs.hi),
            hi: up_sum(self.hi - rhs.lo),
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    /// `[min P ↓, max P ↑]` over the four endpoint products `P` (rounding is monotone, so the
    /// rounded minimum is the rounded exact minimum), with `0 · ∞ = 0`.
    #[inline(always)]
    fn mul(self, rhs: Interval) -> Interval {
        if self.is_empty() || rhs.is_empty() {
            return Interval::EMPTY;
        }
        let a = emul(self.lo, rhs.lo);
        let b = emul(self.lo, rhs.hi);
        let c = emul(self.hi, rhs.lo);
        let d = emul(self.hi, rhs.hi);
        // A computed zero extreme is exact (kept, no subnormal widening) unless some product of
        // nonzero endpoints underflowed to 0.
        round_out_corners([a, b, c, d], || {
            underflowed(a, self.lo, rhs.lo)
                || underflowed(b, self.lo, rhs.hi)
                || underflowed(c, self.hi, rhs.lo)
                || underflowed(d, self.hi, rhs.hi)
        })
    }
}

impl Div for Interval {
    type Output = Interval;
    /// `self · [1/hi₂, 1/lo₂]` evaluated on the four endpoint quotients; if `0 ∈ rhs` the result
    /// is [`ENTIRE`](Interval::ENTIRE) (a valid, if useless, enclosure); see
    /// [`checked_div`](Interval::checked_div) for an error instead.
    #[inline]
    fn div(self, rhs: Interval) -> Interval {
        if self.is_empty() || rhs.is_empty() {
            return Interval::EMPTY;
        }
        if rhs.contains_zero() {
            return Interval::ENTIRE;
        }
        // rhs has one sign and excludes 0, so x/y is monotone in each argument and the extremes
        // sit at the corners. A corner ∞/∞ is ambiguous; its value lies between 0 and the
        // neighbouring corners' values, so replacing it by 0 keeps the hull.
        let q = |a: f64, b: f64| {
            let r = a / b;
            if r.is_nan() { 0.0 } else { r }
        };
        let a = q(self.lo, rhs.lo);
        let b = q(self.lo, rhs.hi);
        let c = q(self.hi, rhs.lo);
        let d = q(self.hi, rhs.hi);
        // x/y = 0 is exact for x = 0 or y = ±∞ (a limit); otherwise a computed 0 underflowed.
        let fin = |y: f64| if y.is_finite() { y } else { 0.0 };
        round_out_corners([a, b, c, d], || {
            underflowed(a, self.lo, fin(rhs.lo))
                || underflowed(b, self.lo, fin(rhs.hi))
                || underflowed(c, self.hi, fin(rhs.lo))
                || underflowed(d, self.hi, fin(rhs.hi))
        })
    }
}

// Mixed-operand operators, same shape as `ComplexInterval`'s with `Complex64`: one impl per
// operand type.
impl Add<f64> for Interval {
    type Output = Interval;
    /// `self + [c, c]`.
    #[inline(always)]
    fn add(self, c: f64) -> Interval {
        self + Interval::point(c)
    }
}

impl Sub<f64> for Interval {
    type Output = Interval;
    /// `self - [c, c]`.
    #[inline(always)]
    fn sub(self, c: f64) -> Interval {
        self - Interval::point(c)
    }
}

impl Mul<f64> for Interval {
    type Output = Interval;
    /// [`Interval::scale`].
    #[inline(always)]
    fn mul(self, c: f64) -> Interval {
        self.scale(c)
    }
}

impl Mul<Interval> for f64 {
    type Output = Interval;
    /// [`Interval::scale`].
    #[inline(always)]
    fn mul(self, x: Interval) -> Interval {
        x.scale(self)
    }
}

impl Div<f64> for Interval {
    type Output = Interval;
    /// `self / [c, c]`.
    #[inline(always)]
    fn div(self, c: f64) -> Interval {
        self / Interval::point(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(a: f64, b: f64) -> Interval {
        Interval::new(a, b).unwrap()
    }

    #[test]
    fn basic_ops_enclose() {
        let x = iv(1.0, 2.0);
        let y = iv(-3.0, 0.5);
        assert!((x + y).contains(-2.0) && (x + y).contains(2.5));
        assert!((x - y).contains(0.5) && (x - y).contains(5.0));
        let p = x * y;
        assert!(p.contains(-6.0) && p.contains(1.0));
        assert!((x / y).is_subset(Interval::ENTIRE));
        assert_eq!(x / y, Interval::ENTIRE);
        assert!(x.checked_div(y).is_err());
        let q = x / iv(2.0, 4.0);
        assert!(q.contains(0.25) && q.contains(1.0) && !q.contains(1.1));
    }

    #[test]
    fn one_third_is_enclosed_strictly() {
        let t = Interval::ONE / Interval::point(3.0);
        assert!(t.lo() < t.hi());
        assert!(t.lo() < 1.0 / 3.0 && 1.0 / 3.0 < t.hi());
    }

    #[test]
    fn nan_and_infinities() {
        assert!(Interval::point(f64::NAN).is_empty());
        assert!(Interval::point(f64::INFINITY).is_empty());
        assert!(!Interval::EMPTY.contains(0.0));
        assert!(!Interval::ENTIRE.contains(f64::NAN));
        assert!(!Interval::ENTIRE.contains(f64::INFINITY));
        assert!((Interval::EMPTY + Interval::ONE).is_empty());
        assert!((Interval::EMPTY * Interval::ONE).is_empty());
        assert!((Interval::ONE * f64::NAN).is_empty());
        assert!(Interval::EMPTY.sqrt().is_empty());
        assert_eq!(Interval::ZERO * Interval::ENTIRE, Interval::ZERO);
        let tiny = Interval::point(1e-200);
        let u = tiny * -tiny; // underflows to -0: must still enclose -1e-400
        assert!(u.lo() < 0.0 && u.hi() >= 0.0);
        let v = Interval::new(0.0, 1e-200).unwrap() * Interval::new(-1e-200, 1.0).unwrap();
        assert!(v.lo() < 0.0);
        assert!((tiny / Interval::point(1e200)).lo() < (tiny / Interval::point(1e200)).hi());
        let half = iv(1.0, f64::INFINITY);
        assert!((half * iv(0.0, 1.0)).lo() <= 0.0);
        assert_eq!((half * iv(0.0, 1.0)).hi(), f64::INFINITY);
        let q = half / iv(1.0, f64::INFINITY);
        assert!(q.lo() <= 0.0 && q.hi() == f64::INFINITY);
    }

    #[test]
    fn sqrt_and_pow() {
        let s = iv(2.0, 2.0).sqrt();
        assert!(s.contains(std::f64::consts::SQRT_2) && s.width() < 1e-15);
        assert!(iv(-1.0, -0.5).sqrt().is_empty());
        assert_eq!(iv(-1.0, 4.0).sqrt().lo(), 0.0);
        let c = iv(-2.0, 1.0).powi(3);
        assert!(c.contains(-8.0) && c.contains(1.0) && !c.contains(1.01));
        let e = iv(-2.0, 1.0).powi(4);
        assert!(e.contains(16.0) && e.contains(0.0) && e.lo() >= 0.0);
        let r = iv(2.0, 4.0).powi(-2);
        assert!(r.contains(1.0 / 16.0) && r.contains(0.25));
        assert_eq!(iv(-1.0, 1.0).powi(0), Interval::ONE);
    }

    #[test]
    fn set_relations() {
        let a = iv(0.0, 1.0);
        let b = iv(-1.0, 2.0);
        assert!(a.is_subset(b) && a.interior_subset(b));
        assert!(a.is_subset(a) && !a.interior_subset(a));
        assert_eq!(a.hull(iv(3.0, 4.0)), iv(0.0, 4.0));
        assert!(a.intersect(iv(2.0, 3.0)).is_empty());
        assert!(a.is_disjoint(iv(1.5, 3.0)) && !a.is_disjoint(iv(1.0, 3.0)));
        assert_eq!(iv(-3.0, 2.0).mag(), 3.0);
        assert_eq!(iv(-3.0, 2.0).mig(), 0.0);
        assert_eq!(iv(-3.0, -2.0).mig(), 2.0);
        assert_eq!(iv(1.0, 3.0).mid(), 2.0);
        assert!(iv(1.0, 3.0).width() >= 2.0);
    }
}
