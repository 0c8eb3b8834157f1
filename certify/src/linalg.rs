//! Fixed-size interval vectors and matrices (`[Interval; N]`, `[[Interval; N]; N]`) and the
//! point matrix inverse used as the Krawczyk preconditioner.
//!
//! Sizes are const generics: everything lives on the stack and loops unroll for the small `N`
//! (1 to 6) of the systems this crate is meant for. Matrices are row-major: `m[i][j]` is row `i`,
//! column `j`.
//!
//! Products of a point matrix `C` with interval data are computed as rigorous
//! midpoint–radius dot products ([`dot`], [`cdot`]): plain floating-point sums with one
//! a-priori error bound (Higham's `γₙ`) added at the end, which is several times faster than
//! outward rounding every operation and only marginally wider.

use num_complex::Complex64;

use crate::complex::ComplexInterval;
use crate::interval::Interval;
use crate::scalar::{Parts, Scalar};

/// Interval vector of length `N`.
pub type IVector<const N: usize> = [Interval; N];
/// `N × N` interval matrix (row-major).
pub type IMatrix<const N: usize> = [[Interval; N]; N];
/// `N × N` complex matrix in mid-rad form: entry `[i][j]` is `[re, im]`, each a [`MidRad`].
pub type CMidRadMatrix<const N: usize> = [[[MidRad; 2]; N]; N];
/// Complex interval vector of length `N`.
pub type CIVector<const N: usize> = [ComplexInterval; N];
/// `N × N` complex interval matrix (row-major).
pub type CIMatrix<const N: usize> = [[ComplexInterval; N]; N];

/// Unit roundoff `u = 2⁻⁵³` of round-to-nearest binary64.
const U: f64 = f64::EPSILON / 2.0;

/// Rigorous enclosure of `a + Σ_{j<n} cⱼ·xⱼ` (points `cⱼ`, intervals `xⱼ`) by midpoint–radius
/// accumulation, with a single outward rounding at the end instead of one per operation.
///
/// With `xⱼ ⊆ [mⱼ − rⱼ, mⱼ + rⱼ]`, the exact set lies in `μ ± ρ`, `μ = a + Σ cⱼmⱼ`,
/// `ρ = Σ|cⱼ|rⱼ`. In round-to-nearest the computed `μ̃` satisfies
/// `|μ̃ − μ| ≤ γₙ₊₁·T + n·2⁻¹⁰⁷⁴` with `T = |a| + Σ|cⱼ||mⱼ|` and `γₖ = ku/(1 − ku)`
/// (Higham, *Accuracy and Stability*, §3.1, plus underflow of the products). `T` and `ρ` are sums
/// of non-negative terms, so their computed values are low by at most a factor `(1 + γ₂ₙ₊₁)`
/// plus underflow. With `g = 4(n + 2)u ≥ γ₂ₙ₊₂ + 3u`, the radius
/// `R = fl(fl(ρ̃ + fl(T̃·g))·(1 + g)) + (n + 2)·2⁻¹⁰²²` bounds all of it, including the roundings
/// of its own evaluation. The result is `[μ̃ − R ↓, μ̃ + R ↑]`. Non-finite intermediate values
/// (unbounded or empty inputs, overflow) fall back to plain interval arithmetic.
#[inline(always)]
fn mr_dot<T: DotTerm>(a: f64, n: usize, term: impl Fn(usize) -> T) -> Interval {
    if let Some(v) = T::mr_sum(a, n, &term) {
        v
    } else {
        let mut s = Interval::point(a);
        for j in 0..n {
            s = s + term(j).product();
        }
        s
    }
}

/// A term of a real dot product that [`mr_dot`] accepts: `(c, x)` (point times interval, kernel
/// [`mr_core`]) or `(x, y)` (interval times interval, kernel [`mr_core_ii`]).
pub(crate) trait DotTerm: Copy {
    /// The mid-rad enclosure of `a + Σ_{j<n} term(j)`, `None` if a value is not finite.
    fn mr_sum(a: f64, n: usize, term: impl Fn(usize) -> Self) -> Option<Interval>;
    /// The outward-rounded interval product (the fallback).
    fn product(self) -> Interval;
}

impl DotTerm for (f64, Interval) {
    #[inline(always)]
    fn mr_sum(a: f64, n: usize, term: impl Fn(usize) -> Self) -> Option<Interval> {
        mr_core(a, n, |j| {
            let (c, x) = term(j);
            let (m, r) = x.mid_rad_parts();
            (c, m, r)
        })
    }
    #[inline(always)]
    fn product(self) -> Interval {
        self.1.scale(self.0)
    }
}

impl DotTerm for (Interval, Interval) {
    #[inline(always)]
    fn mr_sum(a: f64, n: usize, term: impl Fn(usize) -> Self) -> Option<Interval> {
        mr_core_ii(a, n, |j| {
            let (x, y) = term(j);
            (MidRad::of(x), MidRad::of(y))
        })
        .map(MidRad::to_interval)
    }
    #[inline(always)]
    fn product(self) -> Interval {
        self.0 * self.1
    }
}

/// The arithmetic of [`mr_dot`] on pre-split terms `(cⱼ, mⱼ, rⱼ)` with `xⱼ ⊆ [mⱼ ± rⱼ]`;
/// `None` if an intermediate value is not finite.
#[inline(always)]
fn mr_core(a: f64, n: usize, term: impl Fn(usize) -> (f64, f64, f64)) -> Option<Interval> {
    mr_core_mid(a, n, term).map(|v| Interval::from_mid_rad_rounded(v.m, v.r))
}

/// [`mr_core`] before the final outward rounding: `<μ̃, R>` with the exact sum in
/// `[μ̃ − R, μ̃ + R]` (the analysis of [`mr_dot`] bounds `|exact − μ̃|` by `R` in real
/// arithmetic), a valid [`MidRad`].
#[inline(always)]
fn mr_core_mid(a: f64, n: usize, term: impl Fn(usize) -> (f64, f64, f64)) -> Option<MidRad> {
    let mut mu = a;
    let mut t = a.abs();
    let mut rho = 0.0;
    for j in 0..n {
        let (c, m, r) = term(j);
        mu += c * m;
        t += c.abs() * m.abs();
        rho += c.abs() * r;
    }
    let g = 4.0 * (n as f64 + 2.0) * U;
    let rad = (rho + t * g) * (1.0 + g) + (n as f64 + 2.0) * f64::MIN_POSITIVE;
    (mu.is_finite() && rad.is_finite()).then_some(MidRad { m: mu, r: rad })
}

/// Incremental form of the complex mid-rad dot product `a + Σ cⱼ·zⱼ` (points `cⱼ`, rectangles
/// `zⱼ` given by their mid-rad parts), for callers with irregular index sets. Same error analysis
/// as [`mr_dot`], with `n` the number of real terms per part (two per complex term).
#[derive(Clone, Copy)]
pub(crate) struct CMrAcc {
    mu_re: f64,
    t_re: f64,
    rho_re: f64,
    mu_im: f64,
    t_im: f64,
    rho_im: f64,
    n: usize,
}

impl CMrAcc {
    /// Start at the point `a`.
    #[inline(always)]
    pub(crate) fn new(a: Complex64) -> Self {
        CMrAcc {
            mu_re: a.re,
            t_re: a.re.abs(),
            rho_re: 0.0,
            mu_im: a.im,
            t_im: a.im.abs(),
            rho_im: 0.0,
            n: 0,
        }
    }

    /// Add `c·z` with `z.re ⊆ [mr ± rr]`, `z.im ⊆ [mi ± ri]`.
    #[inline(always)]
    pub(crate) fn add(&mut self, c: Complex64, (mr, rr, mi, ri): (f64, f64, f64, f64)) {
        let (ar, ai) = (c.re.abs(), c.im.abs());
        self.mu_re += c.re * mr - c.im * mi;
        self.t_re += ar * mr.abs() + ai * mi.abs();
        self.rho_re += ar * rr + ai * ri;
        self.mu_im += c.re * mi + c.im * mr;
        self.t_im += ar * mi.abs() + ai * mr.abs();
        self.rho_im += ar * ri + ai * rr;
        self.n += 2;
    }

    /// The enclosure, or `None` if an intermediate value is not finite.
    #[inline(always)]
    pub(crate) fn finish(self) -> Option<ComplexInterval> {
        let g = 4.0 * (self.n as f64 + 2.0) * U;
        let e = (self.n as f64 + 2.0) * f64::MIN_POSITIVE;
        let rad_re = (self.rho_re + self.t_re * g) * (1.0 + g) + e;
        let rad_im = (self.rho_im + self.t_im * g) * (1.0 + g) + e;
        (self.mu_re.is_finite()
            && self.mu_im.is_finite()
            && rad_re.is_finite()
            && rad_im.is_finite())
        .then(|| {
            ComplexInterval::new(
                Interval::from_mid_rad_rounded(self.mu_re, rad_re),
                Interval::from_mid_rad_rounded(self.mu_im, rad_im),
            )
        })
    }
}

/// Mid-rad parts `(m_re, r_re, m_im, r_im)` of a rectangle.
#[inline(always)]
pub(crate) fn cmr_parts(z: ComplexInterval) -> (f64, f64, f64, f64) {
    let (a, b) = z.re.mid_rad_parts();
    let (c, d) = z.im.mid_rad_parts();
    (a, b, c, d)
}

/// The arithmetic of [`mr_dot_pairs`], starting from an exact float `a` instead of 0: the
/// enclosure `<μ̃, R>` of `a + Σ_{j<n} xⱼ·yⱼ` (see [`mr_dot_pairs`] for the error analysis, which
/// is written for this general form).
#[inline(always)]
fn mr_core_ii(a: f64, n: usize, term: impl Fn(usize) -> (MidRad, MidRad)) -> Option<MidRad> {
    let mut mu = a;
    let mut t = 0.0;
    let mut rho = 0.0;
    for j in 0..n {
        let (x, y) = term(j);
        let p = x.m * y.m;
        mu += p;
        t += p.abs() + mu.abs();
        rho += x.m.abs() * y.r + x.r * (y.m.abs() + y.r);
    }
    let g = 2.0 * (n as f64 + 8.0) * U;
    let rad = (rho + t * U) * (1.0 + g) + (n as f64 + 4.0) * f64::MIN_POSITIVE;
    (mu.is_finite() && rad.is_finite()).then_some(MidRad { m: mu, r: rad })
}

/// A real number in midpoint–radius form: the value `x` it stands for satisfies
/// `|x − m| ≤ r` in exact real arithmetic (`r ≥ 0`). This is the currency of the mid-rad dot
/// products ([`mr_dot_pairs`]): their result is again a valid `MidRad`, so chains of dot
/// products need no conversion to endpoints in between.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MidRad {
    /// Midpoint.
    pub m: f64,
    /// Radius (an upper bound of `|x − m|`).
    pub r: f64,
}

impl MidRad {
    /// The exact point `x` (radius 0).
    #[inline(always)]
    pub const fn point(x: f64) -> MidRad {
        MidRad { m: x, r: 0.0 }
    }

    /// A mid-rad form of a bounded interval ([`Interval::mid_rad_parts`]); `m` is not finite for
    /// unbounded or empty input.
    #[inline(always)]
    pub fn of(x: Interval) -> MidRad {
        let (m, r) = x.mid_rad_parts();
        MidRad { m, r }
    }

    /// `2x`, exactly: both parts are doubled exactly unless they overflow, which the dot
    /// products detect as a non-finite value.
    #[inline(always)]
    pub fn double(self) -> MidRad {
        MidRad {
            m: 2.0 * self.m,
            r: 2.0 * self.r,
        }
    }

    /// `[m − r ↓, m + r ↑]`, an interval holding the value; empty unless `m` and `r ≥ 0` are
    /// finite.
    #[inline(always)]
    pub fn to_interval(self) -> Interval {
        if self.m.is_finite() && self.r.is_finite() && self.r >= 0.0 {
            Interval::from_mid_rad_rounded(self.m, self.r)
        } else {
            Interval::EMPTY
        }
    }
}

impl core::ops::Neg for MidRad {
    type Output = MidRad;
    /// `−x`, exactly.
    #[inline(always)]
    fn neg(self) -> MidRad {
        MidRad {
            m: -self.m,
            r: self.r,
        }
    }
}

/// Rigorous mid-rad enclosure of `Σ_{j<K} xⱼ·yⱼ` for mid-rad factors `xⱼ ∈ <mₓ, rₓ>`,
/// `yⱼ ∈ <m_y, r_y>`, with a running error bound for the rounding of the midpoint; `None` if an
/// intermediate value is not finite. The analysis below is for `a + Σ_{j<n} xⱼ·yⱼ` with an
/// exact float `a` (here `a = 0`, `n = K`; the crate's Krawczyk code starts at `a = yᵢ`).
///
/// `<mₓ, rₓ>·<m_y, r_y> ⊆ <mₓm_y, |mₓ|r_y + rₓ(|m_y| + r_y)>`, so the exact sum lies in `μ ± ρ`
/// with `μ = a + Σ mₓm_y`, `ρ = Σ (|mₓ|r_y + rₓ(|m_y| + r_y))`. Rounding (round to nearest,
/// `u = 2⁻⁵³`, `γₖ = ku/(1 − ku)`, `η = 2⁻¹⁰⁷⁴` the underflow unit):
///
/// - Midpoint, running error analysis (Higham, *Accuracy and Stability*, §3.3): the computed
///   products `p̃ⱼ = fl(mₓm_y)` and partial sums `s̃ⱼ = fl(s̃ⱼ₋₁ + p̃ⱼ)` (`s̃₀ = a`, `μ̃ = s̃ₙ`)
///   each differ from the exact operation on their computed operands by at most `u·|result|`
///   (round to nearest: `|x − fl(x)| ≤ u|fl(x)|`; additions are exact on underflow, products
///   may lose `η` more). Summing the local errors, `|μ̃ − μ| ≤ u·t + nη` with
///   `t = Σⱼ (|p̃ⱼ| + |s̃ⱼ|)`.
/// - `t` and `ρ` are sums of non-negative terms computed in floating point: a term of `t` meets
///   at most `n + 1` additions, one of `ρ` at most `n + 4` roundings (`|mₓ|r_y`, `|m_y| + r_y`,
///   the product with `rₓ`, their sum, then at most `n` accumulations), so
///   `t ≤ (1 + γₙ₊₁)t̃` and `ρ ≤ (1 + γₙ₊₄)ρ̃ + 3nη`.
/// - With `g = 2(n + 8)u` (exact, and `1 + g = 1 + (n + 8)·2⁻⁵²` is a float), the radius
///   `R = fl(fl(fl(ρ̃ + t̃·u)·(1 + g)) + (n + 4)·2⁻¹⁰²²)` (`t̃·u` is exact up to underflow) costs
///   three roundings, a factor `(1 − u)³`, so `R ≥ (1 + g)(1 − u)³(ρ̃ + t̃u) + (n + 3)·2⁻¹⁰²²`;
///   `(1 + g)(1 − u)³ ≥ 1 + (2n + 13)u − 6(n + 8)u² ≥ 1 + γₙ₊₄` for `n < 10⁶`, and
///   `2⁻¹⁰²² = 2⁵²η` dwarfs the `(4n + 4)η` of underflow, hence `R ≥ ρ + |μ̃ − μ|`.
///
/// So the exact sum lies in `[μ̃ − R, μ̃ + R]` (real arithmetic), i.e. `<μ̃, R>` is a valid
/// [`MidRad`]. `None` if `μ̃` or `R` is not finite (then no claim is made).
///
/// ```
/// use legsight_certify::linalg::{MidRad, mr_dot_pairs};
/// let x = MidRad { m: 0.1, r: 1e-17 }; // holds the real number 1/10
/// let s = mr_dot_pairs([(x, MidRad::point(3.0)), (MidRad::point(-0.3), MidRad::point(1.0))]).unwrap();
/// // 3/10 − fl(0.3) ≈ 1.1e-17 lies in the result, whose radius is at rounding level.
/// assert!(s.to_interval().contains(0.0) && s.to_interval().contains(1.1e-17));
/// assert!(s.r < 1e-14);
/// ```
#[inline(always)]
pub fn mr_dot_pairs<const K: usize>(terms: [(MidRad, MidRad); K]) -> Option<MidRad> {
    mr_core_ii(0.0, K, |j| terms[j])
}

/// Rigorous enclosure of `a + Σⱼ cⱼ xⱼ` for points `cⱼ` and intervals `xⱼ` (mid-rad dot product,
/// see the module docs).
///
/// ```
/// use legsight_certify::{Interval, linalg::dot};
/// let x = [Interval::new(1.0, 2.0).unwrap(), Interval::point(0.1)];
/// let d = dot(0.5, &[2.0, -3.0], &x);
/// assert!(d.contains(0.5 + 2.0 * 1.0 - 0.3) && d.contains(0.5 + 2.0 * 2.0 - 0.3));
/// ```
pub fn dot<const N: usize>(a: f64, c: &[f64; N], x: &IVector<N>) -> Interval {
    mr_dot(a, N, |j| (c[j], x[j]))
}

/// Rigorous enclosure of `a + Σⱼ cⱼ zⱼ` for complex points `cⱼ` and rectangles `zⱼ`:
/// real part `Re a + Σ (Re cⱼ·Re zⱼ − Im cⱼ·Im zⱼ)`, imaginary part
/// `Im a + Σ (Re cⱼ·Im zⱼ + Im cⱼ·Re zⱼ)`, each a real mid-rad dot product of length `2N`.
pub fn cdot<const N: usize>(a: Complex64, c: &[Complex64; N], z: &CIVector<N>) -> ComplexInterval {
    cdot_with(a, N, |j| (c[j], z[j]))
}

/// Closure form of [`cdot`] over `n` terms (crate-internal, for strided data): `a + Σ cⱼ·zⱼ`
/// for complex points `cⱼ` or rectangles `cⱼ` (rectangular products) and rectangles `zⱼ`, each
/// part one real mid-rad dot product of length `2n` ([`mr_dot`]).
#[inline(always)]
pub(crate) fn cdot_with<C: Parts>(
    a: Complex64,
    n: usize,
    term: impl Fn(usize) -> (C, ComplexInterval),
) -> ComplexInterval
where
    (C::Part, Interval): DotTerm,
{
    let re = mr_dot(a.re, 2 * n, |j| {
        let (c, z) = term(j / 2);
        if j % 2 == 0 {
            (c.re(), z.re)
        } else {
            (-c.im(), z.im)
        }
    });
    let im = mr_dot(a.im, 2 * n, |j| {
        let (c, z) = term(j / 2);
        if j % 2 == 0 {
            (c.re(), z.im)
        } else {
            (c.im(), z.re)
        }
    });
    ComplexInterval::new(re, im)
}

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
    core::array::from_fn(|i| mr_dot(0.0, N, |j| (c[i][j], v[j])))
}

/// `I − C A` for a point matrix `C` and an interval matrix `A` (the Krawczyk slope factor).
#[inline]
pub fn identity_minus_pmat_imat<const N: usize>(c: &[[f64; N]; N], a: &IMatrix<N>) -> IMatrix<N> {
    let mut out = [[Interval::ZERO; N]; N];
    for i in 0..N {
        for k in 0..N {
            let d = if i == k { 1.0 } else { 0.0 };
            out[i][k] = mr_dot(d, N, |j| (-c[i][j], a[j][k]));
        }
    }
    out
}

/// `A v` for an interval matrix and an interval vector.
#[inline]
pub fn imat_ivec<const N: usize>(a: &IMatrix<N>, v: &IVector<N>) -> IVector<N> {
    core::array::from_fn(|i| mr_dot(0.0, N, |j| (a[i][j], v[j])))
}

/// `C v` for a complex point matrix and a complex interval vector.
#[inline]
pub fn cpmat_civec<const N: usize>(c: &[[Complex64; N]; N], v: &CIVector<N>) -> CIVector<N> {
    core::array::from_fn(|i| cdot_with(Complex64::new(0.0, 0.0), N, |j| (c[i][j], v[j])))
}

/// `I − C A` for a complex point matrix `C` and a complex interval matrix `A`.
#[inline]
pub fn identity_minus_cpmat_cimat<const N: usize>(
    c: &[[Complex64; N]; N],
    a: &CIMatrix<N>,
) -> CIMatrix<N> {
    // Split every entry of `a` into mid-rad parts once (not once per row of `c`).
    let mut mre = [[0.0; N]; N];
    let mut rre = [[0.0; N]; N];
    let mut mim = [[0.0; N]; N];
    let mut rim = [[0.0; N]; N];
    for j in 0..N {
        for k in 0..N {
            (mre[j][k], rre[j][k]) = a[j][k].re.mid_rad_parts();
            (mim[j][k], rim[j][k]) = a[j][k].im.mid_rad_parts();
        }
    }
    let mut out = [[ComplexInterval::ZERO; N]; N];
    for i in 0..N {
        for k in 0..N {
            let d = if i == k { 1.0 } else { 0.0 };
            // Re(−c·a) = −Re c·Re a + Im c·Im a;  Im(−c·a) = −Re c·Im a − Im c·Re a.
            let re = mr_core(d, 2 * N, |t| {
                let (j, cc) = (t / 2, c[i][t / 2]);
                if t % 2 == 0 {
                    (-cc.re, mre[j][k], rre[j][k])
                } else {
                    (cc.im, mim[j][k], rim[j][k])
                }
            });
            let im = mr_core(0.0, 2 * N, |t| {
                let (j, cc) = (t / 2, c[i][t / 2]);
                if t % 2 == 0 {
                    (-cc.re, mim[j][k], rim[j][k])
                } else {
                    (-cc.im, mre[j][k], rre[j][k])
                }
            });
            out[i][k] = match (re, im) {
                (Some(re), Some(im)) => ComplexInterval::new(re, im),
                _ => cdot_with(Complex64::new(d, 0.0), N, |j| (-c[i][j], a[j][k])),
            };
        }
    }
    out
}

/// The complex Krawczyk image `K = y − cf + (I − C A)(Z − y)` (`A` the interval Jacobian on `Z`
/// in mid-rad form, from
/// [`ComplexIntervalSystem::jacobian_mid_rad`](crate::ComplexIntervalSystem::jacobian_mid_rad)
/// or split from the interval Jacobian;
/// `cf ⊇ C f(y)`) as one fused computation in mid-rad form: `I − C A` by [`mr_core_mid`] (kept
/// as [`MidRad`] parts, not rounded to endpoints), `Z − y` split once, and each part of `Kᵢ` one
/// mid-rad dot product ([`mr_core_ii`]) starting at the exact `yᵢ` with the terms `(−1)·cfᵢ` and
/// `Mᵢⱼ·Dⱼ`; every step is a rigorous enclosure, so `K` encloses the same set as the
/// interval-by-interval evaluation. `None` if a value is not finite (the caller then falls back
/// to the plain evaluation).
#[inline]
// Parameter list shared with `Scalar::fused_image`, which forwards here.
pub(crate) fn krawczyk_image_complex_mr<const N: usize>(
    c: &[[Complex64; N]; N],
    a: &CMidRadMatrix<N>,
    z: &CIVector<N>,
    y: &[Complex64; N],
    cf: &CIVector<N>,
) -> Option<CIVector<N>> {
    let ar: [[MidRad; N]; N] = a.map(|row| row.map(|v| v[0]));
    let ai: [[MidRad; N]; N] = a.map(|row| row.map(|v| v[1]));
    // M = I − C A: Re(−c·a) = −Re c·Re a + Im c·Im a;  Im(−c·a) = −Re c·Im a − Im c·Re a.
    let mut mr = [[MidRad::point(0.0); N]; N];
    let mut mi = [[MidRad::point(0.0); N]; N];
    for i in 0..N {
        for k in 0..N {
            let d = if i == k { 1.0 } else { 0.0 };
            mr[i][k] = mr_core_mid(d, 2 * N, |t| {
                let (j, cc) = (t / 2, c[i][t / 2]);
                let v = if t % 2 == 0 { ar[j][k] } else { ai[j][k] };
                (if t % 2 == 0 { -cc.re } else { cc.im }, v.m, v.r)
            })?;
            mi[i][k] = mr_core_mid(0.0, 2 * N, |t| {
                let (j, cc) = (t / 2, c[i][t / 2]);
                let v = if t % 2 == 0 { ai[j][k] } else { ar[j][k] };
                (if t % 2 == 0 { -cc.re } else { -cc.im }, v.m, v.r)
            })?;
        }
    }
    // D = Z − y (outward rounded), split once.
    let dr: [MidRad; N] = core::array::from_fn(|j| MidRad::of(z[j].re - y[j].re));
    let di: [MidRad; N] = core::array::from_fn(|j| MidRad::of(z[j].im - y[j].im));
    let minus_one = MidRad::point(-1.0);
    let mut k = [ComplexInterval::ZERO; N];
    for i in 0..N {
        // Re and Im parts kept as two explicit sums (same shape): different terms and signs.
        // Re Kᵢ = Re yᵢ − Re cfᵢ + Σⱼ (Re Mᵢⱼ·Re Dⱼ − Im Mᵢⱼ·Im Dⱼ)
        let re = mr_core_ii(y[i].re, 2 * N + 1, |t| {
            if t == 2 * N {
                (minus_one, MidRad::of(cf[i].re))
            } else if t % 2 == 0 {
                (mr[i][t / 2], dr[t / 2])
            } else {
                (-mi[i][t / 2], di[t / 2])
            }
        })?;
        // Im Kᵢ = Im yᵢ − Im cfᵢ + Σⱼ (Re Mᵢⱼ·Im Dⱼ + Im Mᵢⱼ·Re Dⱼ)
        let im = mr_core_ii(y[i].im, 2 * N + 1, |t| {
            if t == 2 * N {
                (minus_one, MidRad::of(cf[i].im))
            } else if t % 2 == 0 {
                (mr[i][t / 2], di[t / 2])
            } else {
                (mi[i][t / 2], dr[t / 2])
            }
        })?;
        k[i] = ComplexInterval::new(re.to_interval(), im.to_interval());
    }
    Some(k)
}

/// `A v` for a complex interval matrix and vector (rectangular products).
#[inline]
pub fn cimat_civec<const N: usize>(a: &CIMatrix<N>, v: &CIVector<N>) -> CIVector<N> {
    core::array::from_fn(|i| cdot_with(Complex64::new(0.0, 0.0), N, |j| (a[i][j], v[j])))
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
    gauss_jordan(a)
}

/// Inverse of a complex point matrix (Gauss–Jordan, partial pivoting on `|Re aᵢⱼ| + |Im aᵢⱼ|`); same failure
/// rules as [`inverse`].
pub fn inverse_complex<const N: usize>(a: &[[Complex64; N]; N]) -> Option<[[Complex64; N]; N]> {
    gauss_jordan(a)
}

/// Gauss–Jordan elimination with partial pivoting on [`Scalar::l1`] over ℝ or ℂ
/// ([`inverse`], [`inverse_complex`]).
pub(crate) fn gauss_jordan<K: Scalar, const N: usize>(a: &[[K; N]; N]) -> Option<[[K; N]; N]> {
    let mut m = *a;
    let mut inv = [[K::ZERO; N]; N];
    let mut scale = 0.0f64;
    for i in 0..N {
        inv[i][i] = K::ONE;
        for j in 0..N {
            if !m[i][j].is_finite() {
                return None;
            }
            scale = scale.max(m[i][j].l1());
        }
    }
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    let tol = scale * (N as f64) * f64::EPSILON;
    for col in 0..N {
        let mut piv = col;
        for r in col + 1..N {
            if m[r][col].l1() > m[piv][col].l1() {
                piv = r;
            }
        }
        if m[piv][col].l1() <= tol {
            return None;
        }
        m.swap(col, piv);
        inv.swap(col, piv);
        let p = m[col][col].recip();
        for j in 0..N {
            m[col][j] *= p;
            inv[col][j] *= p;
        }
        for r in 0..N {
            if r != col {
                let f = m[r][col];
                if f != K::ZERO {
                    for j in 0..N {
                        let (mc, ic) = (m[col][j], inv[col][j]);
                        m[r][j] -= f * mc;
                        inv[r][j] -= f * ic;
                    }
                }
            }
        }
    }
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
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
