//! Certificates: from an approximate zero to a box proved to hold exactly one zero.
//!
//! # Procedure ([`certify`], [`certify_complex`])
//!
//! 1. Up to [`CertifyOptions::newton_steps`] floating-point Newton steps refine the
//!    approximation to `y` (a step is kept only if it is finite).
//! 2. `C ≈ f'(y)⁻¹` by Gauss–Jordan elimination (the inverse of the last Newton step is reused:
//!    the test is valid for any `C`); failure gives [`NotProvedReason::Singular`]. `c ⊇ C f(y)` is enclosed from the rigorous point evaluation `enclose_at(y)`.
//! 3. *ε-inflation*: the first box is `X₀ = y + [−r, r]ᴺ` with
//!    `r = radius_factor · ‖c‖∞ + abs_floor + rel_floor · ‖y‖∞` (the Newton step size times a
//!    factor plus a tiny floor). While `K(Xₖ) ⊄ interior(Xₖ)`, the next box is
//!    `Xₖ₊₁ = y + [−ρ, ρ]` per component, `ρᵢ = 2 · max |Kᵢ(Xₖ) − yᵢ| + floor`, for at most
//!    [`CertifyOptions::max_iterations`] Krawczyk evaluations. Failure gives
//!    [`NotProvedReason::NoContraction`].
//! 4. On success `f` has exactly one zero in `X` and it lies in `K(X) ⊆ X`; the certificate's
//!    enclosure is `K(X)`, which therefore also holds exactly one zero. Optionally
//!    [`CertifyOptions::tighten_steps`] further steps `B ← K(B) ∩ B` (with `y = mid(B)`) shrink it;
//!    each keeps the zero and, being inside `X`, uniqueness.
//!
//! A certificate is never `Unique` unless step 4 was reached: every path that cannot conclude
//! returns [`CertStatus::NotProved`] with its reason. Nothing panics on NaN or infinite input.
//!
//! # Realness of complex zeros ([`Realness`])
//!
//! - [`Realness::ProvedNonReal`]: the certified rectangle's imaginary interval of some
//!   component excludes 0, so the unique zero in it is not real. No assumption on `f`.
//! - [`Realness::ProvedReal`] needs `f(z̄) = conj f(z)` (real coefficients, declared by
//!   [`ComplexIntervalSystem::has_real_coefficients`]). Then `z*` zero ⇒ `z̄*` zero. Argument used:
//!   *uniqueness in a box that contains its own conjugate forces the zero to be real*:
//!   (a) if `conj(B) ⊆ X`, where `B = K(X)` holds the zero `z*` and `X` is the uniqueness box,
//!   then `z̄* ∈ X` is a zero, so `z̄* = z*`; otherwise (b) the conjugation-symmetric box
//!   `S = X ∪ conj(X)` (hull; real part `Re X`, imaginary part symmetric about 0) is tested with
//!   `y = Re y`: if `K(S) ⊆ interior(S)`, `S` holds exactly one zero, and since `S = conj(S)` that
//!   zero equals its conjugate; `z* ∈ X ⊆ S` is it. For a proved-real zero the reported
//!   enclosure has imaginary parts `[0, 0]`.
//! - [`Realness::Unknown`] otherwise (and always when the status is not `Unique`).
//!
//! # Solution sets ([`check_solution_set`])
//!
//! The crate proves statements of the form "these `n` boxes are pairwise disjoint and each
//! holds exactly one zero", hence `f` has at least `n` distinct zeros, all simple (the Jacobian
//! is nonsingular on each box). If the caller knows an upper bound on the number of isolated
//! zeros (for a square polynomial system, the Bézout number `∏ deg fᵢ`, which counts zeros in
//! projective space with multiplicity) and `n` equals it, there is no other zero: the set is
//! complete. The bound is the caller's knowledge and is passed in.

use num_complex::Complex64;

use crate::interval::Interval;
use crate::krawczyk::{
    contracts_complex, contracts_in, krawczyk_complex_with, krawczyk_with_in, newton_term_complex,
    newton_term_in,
};
use crate::linalg::{CIVector, IVector, gauss_jordan};
use crate::scalar::{Enclosure, Scalar};
use crate::system::{ComplexIntervalSystem, IntervalSystem, SquareSystem};

/// Tuning of [`certify`] and [`certify_complex`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// Floating-point Newton refinement steps before the proof (default 1).
    pub newton_steps: u32,
    /// Initial box radius as a multiple of the Newton step size `‖C f(y)‖∞` (default 8).
    pub radius_factor: f64,
    /// Absolute floor added to every radius (default `2⁻⁴⁶ ≈ 1.4e-14`).
    pub abs_floor: f64,
    /// Floor relative to `‖y‖∞` added to every radius (default `2⁻⁴⁶`).
    pub rel_floor: f64,
    /// Maximal number of Krawczyk evaluations during ε-inflation (default 8).
    pub max_iterations: u32,
    /// Extra `B ← K(B) ∩ B` steps after success to tighten the enclosure (default 0).
    pub tighten_steps: u32,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        CertifyOptions {
            newton_steps: 1,
            radius_factor: 8.0,
            abs_floor: 2f64.powi(-46),
            rel_floor: 2f64.powi(-46),
            max_iterations: 8,
            tighten_steps: 0,
        }
    }
}

/// Why a certificate could not be proved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotProvedReason {
    /// The point Jacobian is numerically singular: no preconditioner (double or clustered root,
    /// or a singular system).
    Singular,
    /// No box passed the Krawczyk test within the bounded number of inflations (cluster,
    /// near-singular root, or too poor an approximation).
    NoContraction,
    /// The approximation, `f(y)` or the Jacobian is NaN or infinite.
    NonFinite,
}

/// Outcome of a certification.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CertStatus {
    /// Proved: the enclosure contains exactly one zero of the system, and the Jacobian is
    /// nonsingular on it (the zero is simple).
    Unique,
    /// Not proved; the enclosure carries no guarantee.
    NotProved(NotProvedReason),
}

impl CertStatus {
    /// `true` for [`CertStatus::Unique`].
    pub fn is_unique(self) -> bool {
        matches!(self, CertStatus::Unique)
    }
}

/// What is proved about the realness of a certified complex zero (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Realness {
    /// The unique zero in the enclosure is real.
    ProvedReal,
    /// The unique zero in the enclosure is not real.
    ProvedNonReal,
    /// Neither could be proved.
    Unknown,
}

/// Certificate for a real system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate<const N: usize> {
    /// Box holding exactly one zero when `status` is `Unique`; otherwise the last box tried
    /// (empty components for `NonFinite`), with no guarantee.
    pub enclosure: IVector<N>,
    /// Proof outcome.
    pub status: CertStatus,
    /// Krawczyk evaluations used.
    pub iterations: u32,
}

/// Certificate for a complex system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexCertificate<const N: usize> {
    /// Rectangle box holding exactly one zero when `status` is `Unique` (with imaginary parts
    /// `[0, 0]` when `realness` is `ProvedReal`); otherwise no guarantee.
    pub enclosure: CIVector<N>,
    /// Proof outcome.
    pub status: CertStatus,
    /// Realness of the zero (always `Unknown` unless `status` is `Unique`).
    pub realness: Realness,
    /// Krawczyk evaluations used (including the realness test).
    pub iterations: u32,
}

/// What steps 1–4 of the procedure reach, in either field.
enum Search<K: Scalar, const N: usize> {
    /// Step 4 reached: exactly one zero in `x`, and it lies in `b ⊆ x`.
    Proved {
        /// The box that passed the Krawczyk test.
        x: [K::Iv; N],
        /// `K(x)`, tightened.
        b: [K::Iv; N],
        /// The expansion point.
        y: [K; N],
        /// The preconditioner.
        c: [[K; N]; N],
        /// Krawczyk evaluations used.
        iterations: u32,
    },
    /// Stopped: the last box tried (no guarantee) and why.
    Failed {
        /// Last box tried (empty components for `NonFinite`).
        enclosure: [K::Iv; N],
        /// Why.
        reason: NotProvedReason,
        /// Krawczyk evaluations used.
        iterations: u32,
    },
}

impl<K: Scalar, const N: usize> Search<K, N> {
    fn failed(enclosure: [K::Iv; N], reason: NotProvedReason, iterations: u32) -> Self {
        Search::Failed {
            enclosure,
            reason,
            iterations,
        }
    }
}

/// Steps 1–2: Newton refinement of `approx` to `y`, and `C` from the last Jacobian evaluated.
fn refine<K: Scalar, S: SquareSystem<K, N>, const N: usize>(
    sys: &S,
    approx: &[K; N],
    newton_steps: u32,
) -> Result<([K; N], [[K; N]; N]), NotProvedReason> {
    if !approx.iter().all(|v| v.is_finite()) {
        return Err(NotProvedReason::NonFinite);
    }
    let mut y = *approx;
    let mut c;
    let mut step = 0;
    loop {
        let j = sys.jacobian_at(&y);
        if !j.iter().flatten().all(|v| v.is_finite()) {
            return Err(NotProvedReason::NonFinite);
        }
        c = gauss_jordan(&j).ok_or(NotProvedReason::Singular)?;
        if step >= newton_steps {
            break;
        }
        step += 1;
        let f = sys.value_point(&y);
        let d = K::mat_vec(&c, &f);
        let ny: [K; N] = core::array::from_fn(|i| y[i] - d[i]);
        if !ny.iter().all(|v| v.is_finite()) {
            break;
        }
        y = ny;
        if step >= newton_steps {
            break; // keep C from the last Jacobian: saves a Jacobian and an inverse
        }
    }
    Ok((y, c))
}

/// Steps 1–4 of the procedure (see the [module docs](self)) in either field.
fn search<K: Scalar, S: SquareSystem<K, N>, const N: usize>(
    sys: &S,
    approx: &[K; N],
    opts: &CertifyOptions,
) -> Search<K, N> {
    let empty = [K::Iv::EMPTY; N];
    let (y, c) = match refine(sys, approx, opts.newton_steps) {
        Ok(yc) => yc,
        Err(reason) => return Search::failed(empty, reason, 0),
    };
    let Ok(cf) = newton_term_in(sys, &y, &c) else {
        return Search::failed(empty, NotProvedReason::NonFinite, 0);
    };
    // 3. ε-inflation.
    let ynorm = y.iter().fold(0.0f64, |m, v| K::fold_abs(m, *v));
    let floor = opts.abs_floor.abs() + opts.rel_floor.abs() * ynorm;
    let step_size = cf.iter().fold(0.0f64, |m, v| K::Iv::fold_mag(m, *v));
    let r0 = opts.radius_factor.abs() * step_size + floor;
    let mut rad = [K::splat(r0); N];
    let mut x: [K::Iv; N] = core::array::from_fn(|i| K::around(y[i], rad[i]));
    for it in 1..=opts.max_iterations {
        let Ok(k) = krawczyk_with_in(sys, &x, &y, &c, &cf) else {
            return Search::failed(x, NotProvedReason::NoContraction, it);
        };
        if contracts_in::<K, N>(&k, &x) {
            let (b, used) = tighten(sys, k, &c, opts.tighten_steps);
            return Search::Proved {
                x,
                b,
                y,
                c,
                iterations: it + used,
            };
        }
        for i in 0..N {
            rad[i] = K::inflate(k[i], y[i], floor);
        }
        if !rad.iter().all(|r| r.is_finite()) {
            return Search::failed(x, NotProvedReason::NoContraction, it);
        }
        x = core::array::from_fn(|i| K::around(y[i], rad[i]));
    }
    Search::failed(x, NotProvedReason::NoContraction, opts.max_iterations)
}

/// Step 4's optional tightening: up to `steps` times `B ← K(B) ∩ B` with `y = mid(B)`; returns
/// the box and the number of Krawczyk evaluations used.
fn tighten<K: Scalar, S: SquareSystem<K, N>, const N: usize>(
    sys: &S,
    k: [K::Iv; N],
    c: &[[K; N]; N],
    steps: u32,
) -> ([K::Iv; N], u32) {
    let mut b = k;
    let mut used = 0;
    for _ in 0..steps {
        let ym: [K; N] = core::array::from_fn(|i| b[i].mid());
        let Ok(cfm) = newton_term_in(sys, &ym, c) else {
            break;
        };
        let Ok(kb) = krawczyk_with_in(sys, &b, &ym, c, &cfm) else {
            break;
        };
        used += 1;
        let nb: [K::Iv; N] = core::array::from_fn(|i| kb[i].intersect(b[i]));
        if nb.iter().any(|v| v.is_empty()) {
            // Cannot happen for a true enclosure; keep the proved box.
            break;
        }
        b = nb;
    }
    (b, used)
}

/// Certify an approximate zero of a real square system.
///
/// ```
/// use legsight_certify::{certify, CertifyOptions, Interval, IntervalSystem};
/// struct Sqrt2;
/// impl IntervalSystem<1> for Sqrt2 {
///     fn eval(&self, x: &[Interval; 1]) -> [Interval; 1] { [x[0].sqr() - Interval::point(2.0)] }
///     fn jacobian(&self, x: &[Interval; 1]) -> [[Interval; 1]; 1] { [[x[0].scale(2.0)]] }
/// }
/// let cert = certify(&Sqrt2, &[1.4142], &CertifyOptions::default());
/// assert!(cert.status.is_unique());
/// assert!(cert.enclosure[0].contains(std::f64::consts::SQRT_2));
/// assert!(cert.enclosure[0].width() < 1e-12);
/// ```
pub fn certify<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    approx: &[f64; N],
    opts: &CertifyOptions,
) -> Certificate<N> {
    match search(sys, approx, opts) {
        Search::Proved { b, iterations, .. } => Certificate {
            enclosure: b,
            status: CertStatus::Unique,
            iterations,
        },
        // Same shape as in `certify_complex`: the two certificates are distinct public types.
        Search::Failed {
            enclosure,
            reason,
            iterations,
        } => Certificate {
            enclosure,
            status: CertStatus::NotProved(reason),
            iterations,
        },
    }
}

/// Certify an approximate zero of a complex square system, and decide its realness.
///
/// ```
/// use legsight_certify::{certify_complex, CertifyOptions, ComplexInterval, ComplexIntervalSystem, Realness};
/// use num_complex::Complex64;
/// /// f(z) = z² + 1, real coefficients.
/// struct Zsq;
/// impl ComplexIntervalSystem<1> for Zsq {
///     fn eval(&self, z: &[ComplexInterval; 1]) -> [ComplexInterval; 1] {
///         [z[0].sqr() + Complex64::new(1.0, 0.0)]
///     }
///     fn jacobian(&self, z: &[ComplexInterval; 1]) -> [[ComplexInterval; 1]; 1] {
///         [[z[0].scale(2.0)]]
///     }
///     fn has_real_coefficients(&self) -> bool { true }
/// }
/// let cert = certify_complex(&Zsq, &[Complex64::new(1e-9, 0.9999999)], &CertifyOptions::default());
/// assert!(cert.status.is_unique());
/// assert_eq!(cert.realness, Realness::ProvedNonReal);
/// assert!(cert.enclosure[0].contains(Complex64::i()));
/// ```
pub fn certify_complex<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    approx: &[Complex64; N],
    opts: &CertifyOptions,
) -> ComplexCertificate<N> {
    match search(sys, approx, opts) {
        Search::Proved {
            x,
            mut b,
            y,
            c,
            iterations,
        } => {
            let (realness, extra) = realness_of(sys, &x, &b, &y, &c);
            if realness == Realness::ProvedReal {
                for v in b.iter_mut() {
                    v.im = Interval::ZERO;
                }
            }
            ComplexCertificate {
                enclosure: b,
                status: CertStatus::Unique,
                realness,
                iterations: iterations + extra,
            }
        }
        // Same shape as in `certify`: the two certificates are distinct public types.
        Search::Failed {
            enclosure,
            reason,
            iterations,
        } => ComplexCertificate {
            enclosure,
            status: CertStatus::NotProved(reason),
            realness: Realness::Unknown,
            iterations,
        },
    }
}

/// Realness of the unique zero in `x` (which lies in `b ⊆ x`); returns the number of extra
/// Krawczyk evaluations used.
fn realness_of<S: ComplexIntervalSystem<N>, const N: usize>(
    sys: &S,
    x: &CIVector<N>,
    b: &CIVector<N>,
    y: &[Complex64; N],
    c: &[[Complex64; N]; N],
) -> (Realness, u32) {
    if b.iter().any(|v| !v.im.contains_zero()) {
        return (Realness::ProvedNonReal, 0);
    }
    if !sys.has_real_coefficients() {
        return (Realness::Unknown, 0);
    }
    // (a) conj(B) ⊆ X.
    if (0..N).all(|i| b[i].conj().is_subset(x[i])) {
        return (Realness::ProvedReal, 0);
    }
    // (b) Krawczyk on the conjugation-symmetric hull S = X ∪ conj(X), expanded at Re y.
    let s: CIVector<N> = core::array::from_fn(|i| x[i].hull(x[i].conj()));
    let yr: [Complex64; N] = core::array::from_fn(|i| Complex64::new(y[i].re, 0.0));
    let Ok(cf) = newton_term_complex(sys, &yr, c) else {
        return (Realness::Unknown, 0);
    };
    match krawczyk_complex_with(sys, &s, &yr, c, &cf) {
        Ok(k) if contracts_complex(&k, &s) => (Realness::ProvedReal, 1),
        _ => (Realness::Unknown, 1),
    }
}

/// `true` if the two boxes share no point (some component intervals are disjoint).
pub fn boxes_disjoint<const N: usize>(a: &IVector<N>, b: &IVector<N>) -> bool {
    disjoint_in::<f64, N>(a, b)
}

/// `true` if the two rectangle boxes share no point.
pub fn complex_boxes_disjoint<const N: usize>(a: &CIVector<N>, b: &CIVector<N>) -> bool {
    disjoint_in::<Complex64, N>(a, b)
}

/// [`boxes_disjoint`] / [`complex_boxes_disjoint`] over either field.
fn disjoint_in<K: Scalar, const N: usize>(a: &[K::Iv; N], b: &[K::Iv; N]) -> bool {
    (0..N).any(|i| a[i].is_disjoint(b[i]))
}

/// A certificate that can take part in a solution-set check.
pub trait CertifiedBox {
    /// `true` if the certificate proves exactly one zero in its enclosure.
    fn is_unique(&self) -> bool;
    /// `true` if the two enclosures are disjoint.
    fn disjoint_from(&self, other: &Self) -> bool;
}

impl<const N: usize> CertifiedBox for Certificate<N> {
    fn is_unique(&self) -> bool {
        self.status.is_unique()
    }
    fn disjoint_from(&self, other: &Self) -> bool {
        boxes_disjoint(&self.enclosure, &other.enclosure)
    }
}

impl<const N: usize> CertifiedBox for ComplexCertificate<N> {
    fn is_unique(&self) -> bool {
        self.status.is_unique()
    }
    fn disjoint_from(&self, other: &Self) -> bool {
        complex_boxes_disjoint(&self.enclosure, &other.enclosure)
    }
}

/// Result of [`check_solution_set`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SolutionSetReport {
    /// Number of certificates passed in.
    pub total: usize,
    /// Number with status `Unique`.
    pub certified: usize,
    /// Pairs `(i, j)`, `i < j`, of `Unique` certificates whose enclosures intersect (they may
    /// hold the same zero).
    pub overlapping: Vec<(usize, usize)>,
    /// `true` if all `Unique` enclosures are pairwise disjoint (so they hold `certified`
    /// distinct zeros).
    pub pairwise_disjoint: bool,
    /// `true` if more distinct zeros were certified than `bezout_bound` allows: the bound
    /// passed in is wrong for this system.
    pub exceeds_bound: bool,
    /// Proved complete: every certificate is `Unique`, pairwise disjoint, and
    /// `certified == bezout_bound`; then the system has no zeros besides these.
    pub complete: bool,
}

/// Check a set of certificates (one per approximate solution) against a caller-supplied bound
/// on the number of zeros (the Bézout number for polynomial systems).
///
/// ```
/// use legsight_certify::{certify, check_solution_set, CertifyOptions, Interval, IntervalSystem};
/// struct Sqrt2;
/// impl IntervalSystem<1> for Sqrt2 {
///     fn eval(&self, x: &[Interval; 1]) -> [Interval; 1] { [x[0].sqr() - Interval::point(2.0)] }
///     fn jacobian(&self, x: &[Interval; 1]) -> [[Interval; 1]; 1] { [[x[0].scale(2.0)]] }
/// }
/// let o = CertifyOptions::default();
/// let both = [certify(&Sqrt2, &[1.41], &o), certify(&Sqrt2, &[-1.41], &o)];
/// assert!(check_solution_set(&both, 2).complete);
/// let twice = [certify(&Sqrt2, &[1.41], &o), certify(&Sqrt2, &[1.42], &o)];
/// let r = check_solution_set(&twice, 2);
/// assert!(!r.pairwise_disjoint && !r.complete);
/// ```
pub fn check_solution_set<C: CertifiedBox>(certs: &[C], bezout_bound: usize) -> SolutionSetReport {
    let unique: Vec<usize> = (0..certs.len()).filter(|&i| certs[i].is_unique()).collect();
    let mut overlapping = Vec::new();
    for (a, &i) in unique.iter().enumerate() {
        for &j in &unique[a + 1..] {
            if !certs[i].disjoint_from(&certs[j]) {
                overlapping.push((i, j));
            }
        }
    }
    let pairwise_disjoint = overlapping.is_empty();
    let certified = unique.len();
    SolutionSetReport {
        total: certs.len(),
        certified,
        pairwise_disjoint,
        exceeds_bound: pairwise_disjoint && certified > bezout_bound,
        complete: pairwise_disjoint && certified == certs.len() && certified == bezout_bound,
        overlapping,
    }
}
