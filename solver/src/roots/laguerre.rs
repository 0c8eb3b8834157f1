//! Polynomial roots by Laguerre's method with deflation: the fast root finder of the hidden
//! forward model, with the companion eigensolver ([`crate::roots::companion`]) as its fallback.
//!
//! # Laguerre's method
//!
//! For `p` of degree `n`, with `G = p'(z) / p(z)` and `H = G^2 - p''(z) / p(z)`, one step is
//!
//! `z <- z - n / (G +- sqrt((n - 1) (n H - G^2)))`,
//!
//! the sign taken to maximise the modulus of the denominator. It converges cubically to simple
//! roots and, from `z = 0` (the start of the first search), almost always to a root of smallest
//! modulus (it is globally convergent when all roots are real). Every 10th step is shortened by
//! a varying fraction to break the rare limit cycles (Numerical Recipes' `laguer`). The
//! iteration stops when `|p(z)|` is below the running rounding-error bound of its evaluation
//! (`|p(z)| <= eps sum_k |b_k| |z|^k` for Horner's rule, `b_k` the partial values; per chain
//! for the split form below), after a step of
//! relative size at most `1e-6` (the next error is of the order of its cube), or when the step
//! does not move `z`.
//!
//! # Evaluation
//!
//! Each step needs `p`, `p'` and `p''/2` at the iterate. The coefficients of `p'` and `p''/2`
//! are formed once per search, and each of the three polynomials is evaluated as
//! `E(w) + z O(w)`, `w = z^2`, with `E` and `O` its even and odd parts: two independent Horner
//! chains of half the length, so the latency of an evaluation (the iteration is a chain of
//! dependent evaluations) is about half that of Horner's rule on `p` with its derivatives
//! carried along. Near a root (after a step shorter than `1e-2 |z|`) `p` itself is evaluated
//! by Horner's rule instead: where `E(w)` and `z O(w)` cancel, the split form carries more
//! rounding error, and the last steps decide the accuracy of the root. The searches are
//! compiled for each degree from 3 to 8 (the degree is a constant there and the evaluations
//! are unrolled).
//!
//! Near a simple root, where `alpha = |p p''| / 2|p'|^2 <= 1e-2`, the step is Halley's instead,
//! `z <- z - p p' / (p'^2 - p p''/2)` (equal to Laguerre's up to `O(alpha^2)`, also cubically
//! convergent, no square root).
//!
//! The Laguerre step is computed in the equivalent product form (numerator and denominator
//! multiplied by `p`): `z <- z - n p / (p' +- sqrt(w))`, `w = (n - 1)((n - 1) p'^2 - n p p'')`,
//! with one division instead of three (`G`, `p'' / p`, the step) and the sign `+` iff
//! `Re(conj(p') sqrt(w)) >= 0`. The ratio form above is the fallback where `p`, `w` or the
//! denominator leave the range in which the product form can neither overflow nor lose
//! accuracy to underflow.
//!
//! # Deflation
//!
//! Each root found is divided out: a real root `r` by synthetic division by `x - r`, a complex
//! root `z` together with its conjugate by division by the real quadratic
//! `x^2 - 2 Re(z) x + |z|^2`, so the deflated polynomial stays real and conjugate pairs come out
//! exactly conjugate. The first search starts at 0 and finds (almost always) a root of smallest
//! modulus, the order in which forward deflation is stable; every later search starts at the
//! real part of the root found last, which reaches the next root in fewer steps. The roots then
//! come roughly by proximity rather than by modulus; the deflation
//! error this admits stays far below what the subsequent polishing removes (the accuracy
//! property tests against exact roots bound it). An iterate converged off the real line with
//! `|Im z| <= 1e-5 |z|` may be a real root approached through the complex plane: it counts as
//! real when real Laguerre steps from `Re z` converge without leaving the real line (a genuine
//! complex pair sends them off it). The last quadratic is solved in closed form
//! (cancellation-free).
//!
//! # The last quartic
//!
//! When the deflation reaches degree 4, the quartic is factored into two real quadratics in
//! closed form instead of searched: Ferrari's resolvent cubic gives the sum of the two constant
//! terms, one Newton step on Vieta's four equations refines the factors, and each quadratic is
//! solved in closed form (the function `quartic` has the formulas). The factorisation
//! declines, and the searches go on, when Vieta's equations are not met to `1e-13` (relative)
//! after that step, e.g. when the two factors share a root. The factorisation is one short
//! dependent chain where the searches would take several steps, each an evaluation, a square
//! root and a division.
//!
//! # Polishing
//!
//! On request, all roots are then polished on the original polynomial by the same guarded
//! Newton steps as the companion roots (at most a quarter of the distance to the nearest other
//! root each, so two roots are never pulled onto one another), which removes the deflation
//! error.
//!
//! On a typical octic Laguerre's method is several times cheaper than the QR iteration on the
//! companion matrix (figures in docs/performance.md), but it can fail where the QR does not (e.g. on `x^8 - 1` from 0 every derivative vanishes):
//! [`roots_into`] then returns [`LaguerreError::NoConvergence`] and the caller falls back to the
//! eigensolver.

use crate::roots::companion::{self, CompanionError, MAX_DEGREE};
use num_complex::Complex64;

/// Laguerre steps allowed per root.
pub(crate) const MAX_ITERATIONS: usize = 80;

/// Relative step size after which an iterate counts as converged. Near a simple root `r` the
/// error after a step of relative size `delta` is about `C delta^3`, `C ~ (|r| / gap)^2` with
/// `gap` the distance to the nearest other root: at `1e-6` that is below `1e-14` relative for
/// `gap >= |r| / 100`, well within what the hidden forward model needs (about `1e-10` for its
/// single Newton step on the quadrics).
const CONVERGED_STEP: f64 = 1e-6;

/// Below this value of `alpha = |p p''/2| / |p'|^2` (Smale's `alpha` with `p''` alone: the
/// iterate is well inside the region of quadratic Newton convergence of a simple root) the step
/// is Halley's, `dx = p p' / (p'^2 - p p''/2)`, instead of Laguerre's: also cubically
/// convergent, one product and one division after the evaluation instead of a (complex) square
/// root and a division. With `a = p p''/2 / p'^2`, the root of the sign taken is
/// `(n - 1) p' (1 - n a / (n - 1) + O(a^2))`, so Laguerre's step is
/// `n p / (n p' (1 - a + O(a^2))) = (1 + O(a^2)) p p' / (p'^2 - p p''/2)`.
const HALLEY: f64 = 1e-2;

/// Ranges of `|p|` and of `|p'^2 - p p''/2|^2` in which the Halley quotient neither overflows
/// nor loses accuracy to underflow (`|p p' conj(den)|` stays within `[1e-250, 1e250]`).
const HALLEY_P: std::ops::RangeInclusive<f64> = 1e-100..=1e100;
const HALLEY_D: std::ops::RangeInclusive<f64> = 1e-200..=1e200;

/// Step fractions used every 10th step to break limit cycles.
const FRACTIONS: [f64; 8] = [0.5, 0.25, 0.75, 0.13, 0.38, 0.62, 0.88, 1.0];

/// Errors of the Laguerre root finder.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LaguerreError {
    /// The coefficients were rejected (same checks as the companion eigensolver).
    #[error(transparent)]
    Input(#[from] CompanionError),
    /// A root search did not converge within 80 steps.
    #[error("Laguerre's method did not converge on the deflated polynomial of degree {degree}")]
    NoConvergence {
        /// Degree of the (deflated) polynomial on which the search failed.
        degree: usize,
    },
}

/// All `n` complex roots of `sum_{k=0..n} c[k] x^k` (coefficients ascending, `c[n] != 0`,
/// `n <= MAX_DEGREE`), written to `out[..n]`; returns `n`.
///
/// The output convention is that of [`companion::roots_into`]: real roots have an imaginary
/// part of exactly zero, complex roots come in adjacent exact conjugate pairs (positive
/// imaginary part first), exact zero roots are listed last. With `polish`, every root gets the
/// guarded Newton steps on the original polynomial (module docs); without, the roots carry the
/// deflation error (below `1e-9` on the random octics with separated roots of the tests), which
/// suits a caller that polishes on its own equations, as the hidden forward model does on its
/// quadrics.
///
/// ```
/// use legsight_solver::roots::laguerre::roots_into;
/// use num_complex::Complex64;
/// // (x - 1)(x - 2)(x^2 + 1) = x^4 - 3x^3 + 3x^2 - 3x + 2
/// let mut out = [Complex64::new(0.0, 0.0); 4];
/// let n = roots_into(&[2.0, -3.0, 3.0, -3.0, 1.0], &mut out, true).unwrap();
/// assert_eq!(n, 4);
/// let mut re: Vec<f64> = out.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
/// re.sort_by(f64::total_cmp);
/// assert!((re[0] - 1.0).abs() < 1e-14 && (re[1] - 2.0).abs() < 1e-14);
/// assert!(out.iter().any(|z| (z - Complex64::i()).norm() < 1e-14));
/// ```
pub fn roots_into(
    coeffs: &[f64],
    out: &mut [Complex64],
    polish: bool,
) -> Result<usize, LaguerreError> {
    let (n, nz) = companion::check_coefficients(coeffs, out.len())?;
    let b = &coeffs[nz..];
    let d = n - nz;
    for z in out[d..n].iter_mut() {
        *z = Complex64::new(0.0, 0.0);
    }
    // The deflated polynomial, ascending, degree `deg`.
    let mut a = [0.0f64; MAX_DEGREE + 1];
    a[..=d].copy_from_slice(b);
    let mut deg = d;
    let mut found = 0;
    while deg > 2 {
        // The last quartic in closed form, unless its factorisation declines (module docs).
        if deg == 4
            && let Some(r) = quartic(&a[..=4])
        {
            out[found..found + 4].copy_from_slice(&r);
            found += 4;
            deg = 0;
            break;
        }
        // The first search starts at 0, every later one at the real part of the root found
        // last (module docs).
        let start = if found == 0 { 0.0 } else { out[found - 1].re };
        let (z, real) = match deg {
            8 => search::<8>(&a, start),
            7 => search::<7>(&a, start),
            6 => search::<6>(&a, start),
            5 => search::<5>(&a, start),
            4 => search::<4>(&a, start),
            3 => search::<3>(&a, start),
            _ => search_dynamic(&a, deg, start),
        };
        let z = z.ok_or(LaguerreError::NoConvergence { degree: deg })?;
        if let Some(r) = real {
            out[found] = Complex64::new(r, 0.0);
            found += 1;
            // a(x) = (x - r) q(x) + rem: q_{k-1} = a_k + r q_k, from the top.
            let mut carry = a[deg];
            for k in (0..deg).rev() {
                let next = a[k] + r * carry;
                a[k] = carry;
                carry = next;
            }
            a[deg] = 0.0;
            deg -= 1;
        } else {
            let z = if z.im > 0.0 { z } else { z.conj() };
            out[found] = z;
            out[found + 1] = z.conj();
            found += 2;
            // a(x) = (x^2 + u x + v) q(x) + rem, u = -2 Re z, v = |z|^2:
            // q_{k-2} = a_k - u q_{k-1} - v q_k, from the top.
            let (u, v) = (-2.0 * z.re, z.norm_sqr());
            let mut q = [0.0f64; MAX_DEGREE + 1];
            q[deg - 2] = a[deg];
            q[deg - 3] = a[deg - 1] - u * q[deg - 2];
            for k in (0..deg - 3).rev() {
                q[k] = a[k + 2] - u * q[k + 1] - v * q[k + 2];
            }
            a = q;
            deg -= 2;
        }
    }
    match deg {
        2 => {
            let (r1, r2) = quadratic(a[2], a[1], a[0]);
            out[found] = r1;
            out[found + 1] = r2;
        }
        1 => out[found] = Complex64::new(-a[0] / a[1], 0.0),
        _ => {}
    }
    if out[..d].iter().any(|z| !z.is_finite()) {
        // A root beyond the range of f64 (e.g. a tiny leading coefficient).
        return Err(LaguerreError::Input(CompanionError::Overflow));
    }
    if polish {
        companion::polish_roots(b, &mut out[..d]);
    }
    Ok(n)
}

/// One root search on the polynomial `a[..=N]` of degree `N`: [`laguerre`] from `start`, and
/// the real root the converged iterate stands for ([`real_root_near`]), if any. Compiled for
/// each degree, so the evaluations are unrolled.
#[inline(never)]
fn search<const N: usize>(
    a: &[f64; MAX_DEGREE + 1],
    start: f64,
) -> (Option<Complex64>, Option<f64>) {
    search_any(a, N, start)
}

/// [`search`] for a degree known at run time only.
#[inline(always)]
fn search_any(
    a: &[f64; MAX_DEGREE + 1],
    deg: usize,
    start: f64,
) -> (Option<Complex64>, Option<f64>) {
    let t = Derivatives::of(&a[..=deg]);
    let z = laguerre(&t, start);
    (z, z.and_then(|z| real_root_near(&t, z)))
}

/// [`search_any`] compiled once for every degree.
#[inline(never)]
fn search_dynamic(
    a: &[f64; MAX_DEGREE + 1],
    deg: usize,
    start: f64,
) -> (Option<Complex64>, Option<f64>) {
    search_any(a, deg, start)
}

/// The four roots of `a_0 + a_1 x + ... + a_4 x^4` (`a_4 != 0`) from its factorisation into two
/// real quadratics, `x^4 + A x^3 + B x^2 + C x + D = (x^2 + al x + be)(x^2 + ga x + de)`:
/// `be + de = y` for the largest real root `y` of the resolvent cubic
/// `y^3 - B y^2 + (A C - 4 D) y - (A^2 D - 4 B D + C^2)` (Cardano's formula or the trigonometric
/// one, then two Newton steps on the cubic), `al, ga = (A +- e) / 2`, `e^2 = A^2 - 4 B + 4 y`,
/// `be, de = (y -+ f) / 2`, `f^2 = y^2 - 4 D`, `e f = 2 C - A y` (the larger of each pair
/// directly, the other from its product `al ga = B - y`, `be de = D`); one Newton step on
/// Vieta's four equations `al + ga = A`, `be + de + al ga = B`, `al de + be ga = C`,
/// `be de = D`; then each quadratic in closed form ([`quadratic`]). `None` when a step is not
/// finite or Vieta's equations are not met to `1e-13` relative after the step: the caller
/// searches instead.
fn quartic(a: &[f64]) -> Option<[Complex64; 4]> {
    let inv = a[4].recip();
    let (ca, cb, cc, cd) = (a[3] * inv, a[2] * inv, a[1] * inv, a[0] * inv);
    // Resolvent y^3 + b2 y^2 + b1 y + b0, depressed by y = s - b2 / 3 to s^3 + p s + q.
    let (b2, b1, b0) = (
        -cb,
        ca * cc - 4.0 * cd,
        -(ca * ca * cd - 4.0 * cb * cd + cc * cc),
    );
    let third = b2 * (1.0 / 3.0);
    let p = b1 - b2 * third;
    let q = b0 - b1 * third + 2.0 * third * third * third;
    let half_q = 0.5 * q;
    let p3 = p * (1.0 / 3.0);
    let disc = half_q * half_q + p3 * p3 * p3;
    let s = if disc > 0.0 {
        let t = (-half_q - disc.sqrt().copysign(half_q)).cbrt();
        if t == 0.0 { 0.0 } else { t - p3 / t }
    } else {
        let r = (-p3).sqrt();
        let c = (-half_q / (r * r * r)).clamp(-1.0, 1.0);
        2.0 * r * (c.acos() * (1.0 / 3.0)).cos()
    };
    let mut y = s - third;
    for _ in 0..2 {
        let f = ((y + b2) * y + b1) * y + b0;
        let d = (3.0 * y + 2.0 * b2) * y + b1;
        if d != 0.0 {
            y -= f / d;
        }
    }
    let e2 = (ca * ca - 4.0 * cb + 4.0 * y).max(0.0);
    let f2 = (y * y - 4.0 * cd).max(0.0);
    let ef = 2.0 * cc - ca * y;
    let (e, f) = if e2 >= f2 {
        let e = e2.sqrt();
        (e, if e > 0.0 { ef / e } else { 0.0 })
    } else {
        let f = f2.sqrt();
        (ef / f, f)
    };
    // The larger of each pair directly, the other from the product (no cancellation).
    let pair = |sum: f64, diff: f64, prod: f64| {
        let big = 0.5 * (sum + diff.abs().copysign(sum));
        let small = if big != 0.0 {
            prod / big
        } else {
            0.5 * (sum - diff.abs().copysign(sum))
        };
        (big, small)
    };
    let (al, ga) = pair(ca, e, cb - y);
    // The pairing of (be, de) with (al, ga) from `e f = 2 C - A y`: `al - ga` has the sign of
    // `e` and `de - be` that of `f`.
    let (be_big, be_small) = pair(y, f, cd);
    let swap_ab = (al - ga) * e < 0.0;
    let (al, ga) = if swap_ab { (ga, al) } else { (al, ga) };
    let (be, de) = if (be_big - be_small) * f > 0.0 {
        (be_small, be_big)
    } else {
        (be_big, be_small)
    };
    // One Newton step on Vieta's equations `V(x) = 0`, `x = (al, be, ga, de)`: with
    // `d_ga = V_1 - d_al` from the first, the other three are the 3x3 system
    // `[[ga - al, 1, 1], [de - be, ga, al], [0, de, be]] (d_al, d_be, d_de)
    //  = (V_2 - al V_1, V_3 - be V_1, V_4)`, solved by Cramer's rule (one division).
    let vieta = |x: &[f64; 4]| {
        let [al, be, ga, de] = *x;
        [
            al + ga - ca,
            be + de + al * ga - cb,
            al * de + be * ga - cc,
            be * de - cd,
        ]
    };
    let mut x = [al, be, ga, de];
    let v = vieta(&x);
    let (r1, r2, r3) = (v[1] - al * v[0], v[2] - be * v[0], v[3]);
    let (m00, m10) = (ga - al, de - be);
    // The determinant, expanded along the first column.
    let k0 = ga * be - al * de;
    let det = m00 * k0 - m10 * (be - de);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv_det = det.recip();
    // Cramer: each unknown is a determinant with its column replaced, over the determinant.
    let d_al = (r1 * k0 - r2 * (be - de) + r3 * (al - ga)) * inv_det;
    let d_be = (m00 * (r2 * be - r3 * al) - m10 * (r1 * be - r3)) * inv_det;
    let d_de = (m00 * (ga * r3 - de * r2) - m10 * (r3 - de * r1)) * inv_det;
    let d_ga = v[0] - d_al;
    x[0] -= d_al;
    x[1] -= d_be;
    x[2] -= d_ga;
    x[3] -= d_de;
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    let scale = 1.0 + ca.abs() + cb.abs() + cc.abs() + cd.abs();
    // (A NaN residual declines too.)
    if !vieta(&x).iter().all(|r| r.abs() <= 1e-13 * scale) {
        return None;
    }
    let (r1, r2) = quadratic(1.0, x[0], x[1]);
    let (r3, r4) = quadratic(1.0, x[2], x[3]);
    Some([r1, r2, r3, r4])
}

/// The two roots of `a x^2 + b x + c` (`a != 0`): real ones by the cancellation-free
/// `q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2`, `x = q / a, c / q`, or a conjugate pair
/// `-b / 2a +- i sqrt(4ac - b^2) / 2|a|` (positive imaginary part first).
fn quadratic(a: f64, b: f64, c: f64) -> (Complex64, Complex64) {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        if q == 0.0 {
            return (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        }
        (Complex64::new(q / a, 0.0), Complex64::new(c / q, 0.0))
    } else {
        let re = -b / (2.0 * a);
        let im = (-disc).sqrt() / (2.0 * a.abs());
        (Complex64::new(re, im), Complex64::new(re, -im))
    }
}

/// Relative imaginary size below which a converged complex iterate is tested for being a real
/// root reached through the complex plane.
const NEARLY_REAL: f64 = 1e-5;

/// The real root that the converged iterate `z` stands for, if any: `z` itself when real, else,
/// when `|Im z| <= NEARLY_REAL |z|`, the limit of real Laguerre steps from `Re z` provided they
/// converge without leaving the real line (a genuine complex pair sends them off it).
#[inline(always)]
fn real_root_near(a: &Derivatives, z: Complex64) -> Option<f64> {
    if z.im == 0.0 {
        return Some(z.re);
    }
    if z.im.abs() > NEARLY_REAL * l1(z) {
        return None;
    }
    let nf = a.n as f64;
    let mut x = z.re;
    for _ in 0..8 {
        match real_step(a, x, nf, true) {
            Step::Converged => return Some(x),
            Step::Move(dx) if dx.im == 0.0 && dx.re.is_finite() => {
                if x - dx.re == x {
                    return Some(x);
                }
                x -= dx.re;
            }
            _ => return None,
        }
    }
    None
}

/// `|re| + |im|`, within a factor sqrt(2) of the modulus.
#[inline]
fn l1(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Principal square root without trigonometry: with `r = |w|`, `s = sqrt((r + |x|) / 2)`,
/// `sqrt(x + iy) = s + i y / 2s` for `x >= 0`, and `|y| / 2s + i sign(y) s` for `x < 0`.
#[inline]
fn csqrt(w: Complex64) -> Complex64 {
    let (x, y) = (w.re, w.im);
    if x == 0.0 && y == 0.0 {
        return Complex64::new(0.0, 0.0);
    }
    // Scaled modulus: no overflow for |w| up to f64::MAX / 2.
    let m = x.abs().max(y.abs());
    let r = m * ((x / m).powi(2) + (y / m).powi(2)).sqrt();
    let s = (0.5 * (r + x.abs())).sqrt();
    if x >= 0.0 {
        Complex64::new(s, 0.5 * y / s)
    } else {
        Complex64::new(0.5 * y.abs() / s, s.copysign(y))
    }
}

/// `sqrt(2 v)` for `v = (x + iy) / 2` given as `v`: with `u = |v| + |Re v|` (that is
/// `(r + |x|) / 2`), `s = sqrt(u)` and `t = Im v * s / u` (that is `y / 2s`), the root is
/// `s + i t` for `x >= 0` and `|t| + i sign(y) s` for `x < 0`, as in [`csqrt`]. The
/// quotient `Im v / u` is independent of the square root `s`, so the two run in parallel. When
/// `max(|Re v|, |Im v|)` is outside `[1e-150, 1e150]` (where `|v|^2` could underflow or
/// overflow, or `u` vanish) it falls back to the scaled [`csqrt`].
#[inline]
fn csqrt_of_twice(v: Complex64) -> Complex64 {
    let m = v.re.abs().max(v.im.abs());
    if !(1e-150..=1e150).contains(&m) {
        return csqrt(v) * std::f64::consts::SQRT_2;
    }
    let u = (v.re * v.re + v.im * v.im).sqrt() + v.re.abs();
    let s = u.sqrt();
    let t = v.im / u * s;
    if v.re >= 0.0 {
        Complex64::new(s, t)
    } else {
        Complex64::new(t.abs(), s.copysign(v.im))
    }
}

/// One root of the polynomial `a` (ascending, degree `n >= 1`) by Laguerre steps from the real
/// point `start`; `None` when [`MAX_ITERATIONS`] steps do not converge. While the iterate is
/// real the step is taken in real arithmetic; it leaves the real line when
/// `(n - 1)(n H - G^2) < 0`.
#[inline(always)]
fn laguerre(a: &Derivatives, start: f64) -> Option<Complex64> {
    let n = a.n;
    let nf = n as f64;
    let mut z = Complex64::new(start, 0.0);
    let mut near = false;
    for it in 1..=MAX_ITERATIONS {
        let step = if z.im == 0.0 {
            real_step(a, z.re, nf, near)
        } else {
            complex_step(a, z, nf, near)
        };
        let dx = match step {
            Step::Converged => return Some(z),
            Step::Move(dx) => dx,
            Step::Stalled => {
                // Every derivative vanishes here: a step of varying direction.
                let t = it as f64;
                Complex64::new(t.cos(), t.sin()) * (1.0 + l1(z))
            }
        };
        let z1 = z - dx;
        if !z1.is_finite() {
            return None;
        }
        if z1 == z {
            return Some(z);
        }
        // Cubic convergence: after a step this small the error of `z1` is far below rounding.
        if l1(dx) <= CONVERGED_STEP * l1(z1) {
            return Some(z1);
        }
        near = l1(dx) <= NEAR_STEP * l1(z1);
        z = if it % 10 == 0 {
            z - dx * FRACTIONS[(it / 10) % FRACTIONS.len()]
        } else {
            z1
        };
    }
    None
}

/// Outcome of one Laguerre step.
enum Step {
    /// `|p(z)|` is at its rounding-error bound.
    Converged,
    /// The Laguerre correction `dx` (the new iterate is `z - dx`).
    Move(Complex64),
    /// The denominator vanished (`G = H = 0`).
    Stalled,
}

/// A polynomial `p` (ascending, degree `n >= 1`) with the coefficients of `p'` and `p''/2`:
/// `p'_k = (k + 1) p_{k+1}`, `(p''/2)_k = (k + 1)(k + 2)/2 p_{k+2}`.
#[derive(Clone, Copy)]
struct Derivatives {
    /// `p_0 ..= p_n`.
    p: [f64; MAX_DEGREE + 1],
    /// `p'` (degree `n - 1`).
    d1: [f64; MAX_DEGREE + 1],
    /// `p''/2` (degree `n - 2`).
    d2: [f64; MAX_DEGREE + 1],
    /// The degree.
    n: usize,
}

impl Derivatives {
    /// The derivatives of `a` (`a.len() >= 2`).
    #[inline(always)]
    fn of(a: &[f64]) -> Self {
        let n = a.len() - 1;
        let mut t = Self {
            p: [0.0; MAX_DEGREE + 1],
            d1: [0.0; MAX_DEGREE + 1],
            d2: [0.0; MAX_DEGREE + 1],
            n,
        };
        t.p[..=n].copy_from_slice(a);
        for k in 0..n {
            t.d1[k] = (k + 1) as f64 * a[k + 1];
        }
        for k in 0..n.saturating_sub(1) {
            t.d2[k] = ((k + 1) * (k + 2) / 2) as f64 * a[k + 2];
        }
        t
    }
}

/// `sum_k c_k z^k` as `E(w) + z O(w)`, `w = z^2`, with `E` and `O` the even and odd parts:
/// two independent Horner chains of half the length. [`split_bounded`] runs the same chains
/// with an error bound beside them; the two are kept apart so that the derivative evaluations
/// do not pay for the bound (the test `split_and_split_bounded_agree` pins them together).
#[inline(always)]
fn split<T>(c: &[f64], z: T, w: T) -> T
where
    T: Copy
        + std::ops::Mul<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Add<f64, Output = T>
        + From<f64>,
{
    let n = c.len() - 1;
    if n == 0 {
        return T::from(c[0]);
    }
    let (mut hi, mut lo) = (T::from(c[n]), T::from(c[n - 1]));
    let mut k = n;
    while k >= 3 {
        hi = hi * w + c[k - 2];
        lo = lo * w + c[k - 3];
        k -= 2;
    }
    if k == 2 {
        hi = hi * w + c[0];
        hi + z * lo
    } else {
        lo + z * hi
    }
}

/// [`split`] of a polynomial of degree `n >= 1` with a running rounding-error bound: returns
/// `(p, mu)`, `mu = mu_E + |z| mu_O + |z O|` with `mu_X = sum_j |x_j| |w|^j` over the partial
/// values `x_j` of each chain (the bound of Horner's rule applied to each chain; the rounding of
/// `w` itself is left out: it only decides when the iteration stops). The same chains as
/// [`split`], kept as a separate copy: the bound adds two chains of absolute values that the
/// derivative evaluations, which call [`split`], do not need.
#[inline(always)]
fn split_bounded<T>(c: &[f64], z: T, w: T, abs: impl Fn(T) -> f64) -> (T, f64)
where
    T: Copy
        + std::ops::Mul<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Add<f64, Output = T>
        + From<f64>,
{
    let n = c.len() - 1;
    let (az, aw) = (abs(z), abs(w));
    let (mut hi, mut lo) = (T::from(c[n]), T::from(c[n - 1]));
    let (mut mhi, mut mlo) = (c[n].abs(), c[n - 1].abs());
    let mut k = n;
    while k >= 3 {
        hi = hi * w + c[k - 2];
        lo = lo * w + c[k - 3];
        mhi = mhi * aw + abs(hi);
        mlo = mlo * aw + abs(lo);
        k -= 2;
    }
    if k == 2 {
        hi = hi * w + c[0];
        mhi = mhi * aw + abs(hi);
        let zo = z * lo;
        (hi + zo, mhi + az * mlo + abs(zo))
    } else {
        let zo = z * hi;
        (lo + zo, mlo + az * mhi + abs(zo))
    }
}

/// Horner's rule with the running error bound `sum_k |b_k| |z|^k` (`b_k` the partial values).
#[inline(always)]
fn horner_bounded<T>(c: &[f64], z: T, abs: impl Fn(T) -> f64) -> (T, f64)
where
    T: Copy
        + std::ops::Mul<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Add<f64, Output = T>
        + From<f64>,
{
    let n = c.len() - 1;
    let az = abs(z);
    let mut p = T::from(c[n]);
    let mut bound = c[n].abs();
    for &v in c[..n].iter().rev() {
        p = p * z + v;
        bound = bound * az + abs(p);
    }
    (p, bound)
}

/// Relative step below which the next evaluation of `p` is by Horner's rule (module docs).
const NEAR_STEP: f64 = 1e-2;

/// `p`, `p'`, `p''/2` at a real `x` (`p` by Horner's rule when `accurate`, else split; the
/// derivatives split), or `None` when `|p(x)|` is below the rounding-error bound of its
/// evaluation, `eps mu` ([`horner_bounded`], [`split_bounded`]).
#[inline(always)]
fn eval_real(a: &Derivatives, x: f64, accurate: bool) -> Option<(f64, f64, f64)> {
    let n = a.n;
    let w = x * x;
    let (p, bound) = if accurate {
        horner_bounded(&a.p[..=n], x, f64::abs)
    } else {
        split_bounded(&a.p[..=n], x, w, f64::abs)
    };
    let dp = split(&a.d1[..n], x, w);
    let half_ddp = if n >= 2 {
        split(&a.d2[..n - 1], x, w)
    } else {
        0.0
    };
    if p.abs() <= f64::EPSILON * bound {
        return None;
    }
    Some((p, dp, half_ddp))
}

/// [`eval_real`] at a complex `z`, with `|w|_1 = |Re w| + |Im w|` for the moduli.
#[inline(always)]
fn eval_complex(
    a: &Derivatives,
    z: Complex64,
    accurate: bool,
) -> Option<(Complex64, Complex64, Complex64)> {
    let n = a.n;
    let w = z * z;
    let (p, bound) = if accurate {
        horner_bounded(&a.p[..=n], z, l1)
    } else {
        split_bounded(&a.p[..=n], z, w, l1)
    };
    let dp = split(&a.d1[..n], z, w);
    let half_ddp = if n >= 2 {
        split(&a.d2[..n - 1], z, w)
    } else {
        Complex64::new(0.0, 0.0)
    };
    if l1(p) <= f64::EPSILON * bound {
        return None;
    }
    Some((p, dp, half_ddp))
}

/// Laguerre step at a real `x`.
///
/// Multiplying numerator and denominator of `n / (G +- sqrt((n - 1)(n H - G^2)))` by `p` gives
/// the product form `dx = n p / (p' +- sqrt(w))`, `w = (n - 1)((n - 1) p'^2 - n p p'')`
/// (`p^2 (n H - G^2) = (n - 1) p'^2 - n p p''`), one division instead of three. For `w >= 0`
/// the sign is that of `p'`; for `w < 0`, `dx = n p / (p' + i sign(p) sqrt(-w))
/// = n (p p' - i |p| sqrt(-w)) / (p'^2 - w)` (the ratio form's `G + i sqrt(-disc)`). It is used
/// when `|p|` is in `[1e-150, 1e150]` and `|den|` in `[1e-140, 1e140]` (nothing in it overflows,
/// and an underflow in `w` moves `den` by a relative `1e-21` at most); else the ratio form.
#[inline(always)]
fn real_step(a: &Derivatives, x: f64, nf: f64, accurate: bool) -> Step {
    let n = a.n;
    let (p, dp, half_ddp) = if x == 0.0 {
        // The first search starts at 0, where the Taylor coefficients are the coefficients.
        (a.p[0], a.p[1], if n >= 2 { a.p[2] } else { 0.0 })
    } else {
        match eval_real(a, x, accurate) {
            Some(t) => t,
            None => return Step::Converged,
        }
    };
    if p == 0.0 {
        return Step::Converged;
    }
    let (dp2, ph) = (dp * dp, p * half_ddp);
    if ph.abs() <= HALLEY * dp2 && HALLEY_P.contains(&p.abs()) && HALLEY_D.contains(&dp2) {
        return Step::Move(Complex64::new(p * dp / (dp2 - ph), 0.0));
    }
    let w = (nf - 1.0) * ((nf - 1.0) * dp2 - 2.0 * nf * ph);
    let p_ok = (1e-150..=1e150).contains(&p.abs());
    if w >= 0.0 {
        let den = dp + w.sqrt().copysign(dp);
        if p_ok && (1e-140..=1e140).contains(&den.abs()) {
            return Step::Move(Complex64::new(nf * p / den, 0.0));
        }
    } else {
        let s = (-w).sqrt();
        let d2 = dp * dp - w;
        if p_ok && (1e-280..=1e280).contains(&d2) {
            let k = nf / d2;
            return Step::Move(Complex64::new(k * (p * dp), -k * (p.abs() * s)));
        }
    }
    real_ratio_step(p, dp, half_ddp, nf)
}

/// The ratio form of the real step: `G = p'/p`, `H = G^2 - 2 (p''/2) / p`,
/// `disc = (n - 1)(n H - G^2)`, `dx = n / (G + sign(G) sqrt(disc))` for `disc >= 0`, else
/// `n / (G + i sqrt(-disc))` (both signs have the same modulus and leave the real line).
fn real_ratio_step(p: f64, dp: f64, half_ddp: f64, nf: f64) -> Step {
    let g = dp / p;
    let h = g * g - 2.0 * half_ddp / p;
    let disc = (nf - 1.0) * (nf * h - g * g);
    if disc >= 0.0 {
        let den = g + disc.sqrt().copysign(g);
        if den == 0.0 {
            Step::Stalled
        } else {
            Step::Move(Complex64::new(nf / den, 0.0))
        }
    } else {
        Step::Move(nf / Complex64::new(g, (-disc).sqrt()))
    }
}

/// Laguerre step at a complex `z`, in the product form of [`real_step`]:
/// `dx = n p / den`, `den = p' +- sqrt(w)`, `w = (n - 1)((n - 1) p'^2 - n p p'')`, the sign
/// maximising `|den|`, i.e. `+` iff `Re(conj(p') sqrt(w)) >= 0`
/// (`|p' + s|^2 - |p' - s|^2 = 4 Re(conj(p') s)`), and `dx = n p conj(den) / |den|^2`. Used
/// when `|p|_1` is in `[1e-150, 1e150]` and `|den|^2` in `[1e-280, 1e280]`; else the ratio form.
#[inline(always)]
fn complex_step(a: &Derivatives, z: Complex64, nf: f64, accurate: bool) -> Step {
    let Some((p, dp, half_ddp)) = eval_complex(a, z, accurate) else {
        return Step::Converged;
    };
    let (dp2, ph) = (dp * dp, p * half_ddp);
    if l1(ph) <= HALLEY * l1(dp2) && HALLEY_P.contains(&l1(p)) {
        let den = dp2 - ph;
        let d2 = den.norm_sqr();
        if HALLEY_D.contains(&d2) {
            let num = p * dp * den.conj();
            return Step::Move(Complex64::new(num.re / d2, num.im / d2));
        }
    }
    // w / 2, so that its root is taken by `csqrt_of_twice`.
    let half_w = dp * dp * (0.5 * (nf - 1.0) * (nf - 1.0)) - p * half_ddp * ((nf - 1.0) * nf);
    let sq = csqrt_of_twice(half_w);
    let den = if dp.re * sq.re + dp.im * sq.im >= 0.0 {
        dp + sq
    } else {
        dp - sq
    };
    let d2 = den.norm_sqr();
    if (1e-150..=1e150).contains(&l1(p)) && (1e-280..=1e280).contains(&d2) {
        let num = p * den.conj() * nf;
        return Step::Move(Complex64::new(num.re / d2, num.im / d2));
    }
    complex_ratio_step(p, dp, half_ddp, nf)
}

/// The ratio form of the complex step: `G = p'/p`, `H = G^2 - 2 (p''/2) / p`,
/// `dx = n / (G +- sqrt((n - 1)(n H - G^2)))`, the sign maximising the modulus.
fn complex_ratio_step(p: Complex64, dp: Complex64, half_ddp: Complex64, nf: f64) -> Step {
    let g = dp / p;
    let h = g * g - half_ddp * 2.0 / p;
    let sq = csqrt((h * nf - g * g) * (nf - 1.0));
    let (gp, gm) = (g + sq, g - sq);
    let den = if gp.norm_sqr() >= gm.norm_sqr() {
        gp
    } else {
        gm
    };
    if den.norm_sqr() > 0.0 {
        Step::Move(nf / den)
    } else {
        Step::Stalled
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn split_and_split_bounded_agree() {
        for n in 1..=MAX_DEGREE {
            let c: Vec<f64> = (0..=n).map(|k| (k as f64 * 0.7).sin() + 0.1).collect();
            for z in [0.3, -1.7, 2.5] {
                let (p, mu) = split_bounded(&c, z, z * z, f64::abs);
                assert_eq!(p.to_bits(), split(&c, z, z * z).to_bits(), "degree {n}");
                assert!(mu.is_finite() && mu >= 0.0);
                let zc = Complex64::new(z, 0.4);
                let (pc, _) = split_bounded(&c, zc, zc * zc, |v: Complex64| v.norm());
                assert_eq!(pc, split(&c, zc, zc * zc), "degree {n}");
            }
        }
    }

    fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    /// Largest distance from a root of `a` to its match in `b` (greedy nearest-unused
    /// matching; infinite if the lengths differ).
    fn match_distance(a: &[Complex64], b: &[Complex64]) -> f64 {
        if a.len() != b.len() {
            return f64::INFINITY;
        }
        let mut used = vec![false; b.len()];
        let mut worst = 0.0f64;
        for x in a {
            let (k, d) = b
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, y)| (k, (x - y).norm()))
                .min_by(|p, q| p.1.total_cmp(&q.1))
                .unwrap();
            used[k] = true;
            worst = worst.max(d);
        }
        worst
    }

    /// Monic polynomial with the given roots (ascending coefficients, real when the roots are
    /// closed under conjugation).
    fn from_roots(roots: &[Complex64]) -> Vec<f64> {
        let mut c = vec![Complex64::new(1.0, 0.0)];
        for r in roots {
            let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
            for (k, ck) in c.iter().enumerate() {
                next[k + 1] += ck;
                next[k] -= ck * r;
            }
            c = next;
        }
        c.iter().map(|z| z.re).collect()
    }

    #[test]
    fn quartic_factorisation_finds_separated_roots_and_declines_double_ones() {
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let mut g = crate::testutil::Lcg(3);
        let mut next = move || g.range(-2.0, 2.0);
        let mut kinds = [0usize; 3];
        for case in 0..3000 {
            // Four real roots, two real and a pair, or two pairs, scaled by up to 1e3.
            let s = 10f64.powf(1.5 * (next() + 2.0) - 3.0);
            let roots: Vec<Complex64> = match case % 3 {
                0 => (0..4).map(|_| c(next() * s, 0.0)).collect(),
                1 => {
                    let z = c(next() * s, (next().abs() + 0.05) * s);
                    vec![c(next() * s, 0.0), c(next() * s, 0.0), z, z.conj()]
                }
                _ => {
                    let z = c(next() * s, (next().abs() + 0.05) * s);
                    let w = c(next() * s, (next().abs() + 0.05) * s);
                    vec![z, z.conj(), w, w.conj()]
                }
            };
            let gap = (0..4)
                .flat_map(|i| (i + 1..4).map(move |j| (i, j)))
                .map(|(i, j)| (roots[i] - roots[j]).norm())
                .fold(f64::INFINITY, f64::min);
            if gap < 1e-2 * s {
                continue;
            }
            let a = from_roots(&roots);
            let got = quartic(&a).unwrap_or_else(|| panic!("declined {roots:?}"));
            // Output convention: reals exactly real, pairs adjacent and exactly conjugate.
            for k in [0, 2] {
                let (u, v) = (got[k], got[k + 1]);
                assert!(u.im >= 0.0 && (u.im == 0.0 && v.im == 0.0 || v == u.conj()));
            }
            kinds[case % 3] += 1;
            let err = match_distance(&got, &roots) / s;
            assert!(err < 1e-9, "{roots:?}: {got:?}, error {err:e}");
        }
        assert!(kinds.iter().all(|&k| k > 500), "{kinds:?}");
        // A double pair: the two factors share their roots, Vieta's Jacobian is singular and
        // the factorisation declines (the searches then take over); roots_into still finds
        // the roots.
        let want = [c(0.0, 1.0), c(0.0, -1.0), c(0.0, 1.0), c(0.0, -1.0)];
        let a = from_roots(&want);
        assert!(quartic(&a).is_none());
        let mut out = [c(0.0, 0.0); 4];
        assert_eq!(roots_into(&a, &mut out, true).unwrap(), 4);
        assert!(match_distance(&out, &want) < 1e-6, "{out:?}");
        // A double real root inside one factor: found to the accuracy its conditioning allows.
        let want = [c(1.0, 0.0), c(1.0, 0.0), c(-2.0, 0.5), c(-2.0, -0.5)];
        let got = quartic(&from_roots(&want)).unwrap();
        assert!(match_distance(&got, &want) < 1e-6, "{got:?}");
    }

    #[test]
    fn conjugate_pairs_are_exact_and_reals_have_zero_imaginary_part() {
        let roots = [
            Complex64::new(0.3, 0.0),
            Complex64::new(-1.2, 0.0),
            Complex64::new(0.5, 0.7),
            Complex64::new(0.5, -0.7),
            Complex64::new(-2.0, 1.5),
            Complex64::new(-2.0, -1.5),
            Complex64::new(3.0, 0.0),
            Complex64::new(1.1, 0.0),
        ];
        let c = from_roots(&roots);
        let mut out = [Complex64::new(0.0, 0.0); 8];
        assert_eq!(roots_into(&c, &mut out, true).unwrap(), 8);
        let mut i = 0;
        while i < 8 {
            if out[i].im == 0.0 {
                i += 1;
            } else {
                assert!(out[i].im > 0.0);
                assert_eq!(out[i + 1], out[i].conj());
                i += 2;
            }
        }
        for (a, b) in sorted(out.to_vec()).iter().zip(sorted(roots.to_vec())) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn csqrt_and_csqrt_of_twice_match_the_principal_root() {
        for (x, y) in [
            (4.0, 0.0),
            (-4.0, 0.0),
            (0.0, 2.0),
            (0.0, -2.0),
            (-3.0, -4.0),
            (3.0, -4.0),
            (-3.0, 4e-9),
            (1e-300, 1e300),
            (-1e-200, 1e-200),
            (1e160, -1e140),
            (0.0, 0.0),
        ] {
            let w = Complex64::new(x, y);
            let (a, b) = (csqrt(w), w.sqrt());
            assert!((a - b).norm() <= 1e-15 * b.norm(), "csqrt {w}: {a} vs {b}");
            let (a, b) = (csqrt_of_twice(w), (w * 2.0).sqrt());
            assert!(
                (a - b).norm() <= 1e-15 * b.norm(),
                "csqrt_of_twice {w}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn real_root_reached_through_the_complex_plane_stays_real() {
        let c = [
            30.241347889176506,
            -131.16430487465294,
            269.7575408486761,
            -338.7204076878438,
            279.95523147321626,
            -154.54618209667225,
            55.38425785972551,
            -11.749629521755391,
            1.1284632767604483,
        ];
        let mut out = [Complex64::new(0.0, 0.0); 8];
        roots_into(&c, &mut out, true).unwrap();
        let mut eig = [Complex64::new(0.0, 0.0); 8];
        companion::roots_into(&c, &mut eig).unwrap();
        assert_eq!(out.iter().filter(|z| z.im == 0.0).count(), 2, "{out:?}");
        for (a, b) in sorted(out.to_vec()).iter().zip(sorted(eig.to_vec())) {
            assert!((a - b).norm() < 1e-10, "{a} vs {b}");
        }
    }

    #[test]
    fn zero_roots_are_split_off() {
        // x^2 (x - 2)(x + 3) = x^4 + x^3 - 6 x^2
        let mut out = [Complex64::new(9.0, 9.0); 4];
        assert_eq!(
            roots_into(&[0.0, 0.0, -6.0, 1.0, 1.0], &mut out, false).unwrap(),
            4
        );
        assert_eq!(&out[2..], &[Complex64::new(0.0, 0.0); 2]);
        let re = sorted(out[..2].to_vec());
        assert!((re[0].re + 3.0).abs() < 1e-14 && (re[1].re - 2.0).abs() < 1e-14);
    }

    #[test]
    fn bad_input_is_refused() {
        let mut out = [Complex64::new(0.0, 0.0); 4];
        assert!(roots_into(&[], &mut out, true).is_err());
        assert!(roots_into(&[1.0, f64::NAN], &mut out, true).is_err());
        assert!(roots_into(&[1.0, 0.0], &mut out, true).is_err());
        assert_eq!(
            roots_into(&[1e300, 1e-300], &mut out, false),
            Err(LaguerreError::Input(CompanionError::Overflow))
        );
    }

    /// The octics on which nalgebra's eigensolver hangs (docs/solver.md): Laguerre either finds every
    /// root or reports non-convergence (the caller then uses the companion eigensolver); it
    /// never returns wrong roots and never hangs.
    #[test]
    fn hang_prone_octics_give_correct_roots_or_an_error() {
        let cases: [[f64; 9]; 5] = [
            [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 4.0, 0.0, 6.0, 0.0, 4.0, 0.0, 1.0],
            [0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0],
            [-1.7748, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        ];
        for c in cases {
            let mut out = [Complex64::new(0.0, 0.0); 8];
            if let Ok(n) = roots_into(&c, &mut out, false) {
                let mut eig = [Complex64::new(0.0, 0.0); 8];
                companion::roots_into(&c, &mut eig).unwrap();
                // (x^2 + 1)^4 has fourfold roots: accuracy eps^(1/4).
                let d = match_distance(&out[..n], &eig);
                assert!(d < 1e-3, "{c:?}: {out:?} vs {eig:?}");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            max_global_rejects: 100_000,
            ..ProptestConfig::default()
        })]

        /// Random real octics with separated roots: Laguerre's roots are about as accurate as
        /// the companion eigensolver's. Both are compared with the exact roots the octic was
        /// built from (its rounded coefficients move ill-conditioned roots by up to 3e-7):
        /// `err <= K err_eig + 1e-10` with `K = 1000` unpolished and `100` polished. Measured
        /// over 200,000 such octics: the worst factors were 34 and 3.9.
        #[test]
        fn agrees_with_the_companion_eigensolver(
            re in proptest::collection::vec(-3.0f64..3.0, 8),
            im in proptest::collection::vec(0.05f64..2.0, 4),
            n_pairs in 0usize..=4,
        ) {
            let mut roots = Vec::new();
            for k in 0..n_pairs {
                roots.push(Complex64::new(re[k], im[k]));
                roots.push(Complex64::new(re[k], -im[k]));
            }
            for r in &re[2 * n_pairs..] {
                roots.push(Complex64::new(*r, 0.0));
            }
            let min_gap = roots.iter().enumerate().flat_map(|(i, a)| {
                roots[i + 1..].iter().map(move |b| (a - b).norm())
            }).fold(f64::INFINITY, f64::min);
            prop_assume!(min_gap > 0.05);
            let c = from_roots(&roots);
            let mut eig = [Complex64::new(0.0, 0.0); 8];
            companion::roots_into(&c, &mut eig).unwrap();
            let err_eig = match_distance(&eig, &roots);
            for (polish, k) in [(false, 1000.0), (true, 100.0)] {
                let mut out = [Complex64::new(0.0, 0.0); 8];
                let n = roots_into(&c, &mut out, polish).unwrap();
                prop_assert_eq!(n, 8);
                let err = match_distance(&out, &roots);
                prop_assert!(
                    err <= k * err_eig + 1e-10,
                    "polish {}: error {:e} against {:e} for the eigensolver; {:?} vs {:?}",
                    polish, err, err_eig, out, eig
                );
            }
        }
    }
}
