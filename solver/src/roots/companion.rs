//! Polynomial roots as eigenvalues of the balanced companion matrix.
//!
//! # Companion matrix
//!
//! For `p(x) = sum_{k=0..n} c[k] x^k` with `c[n] != 0`, let `a_k = c[k] / c[n]` so that
//! `p(x) / c[n] = x^n + a_{n-1} x^{n-1} + ... + a_0`. The (Frobenius) companion matrix
//!
//! ```text
//!     [ -a_{n-1}  -a_{n-2}  ...  -a_1  -a_0 ]
//!     [    1         0      ...    0     0  ]
//! C = [    0         1      ...    0     0  ]
//!     [   ...                ...         ...]
//!     [    0         0      ...    1     0  ]
//! ```
//!
//! has characteristic polynomial `det(x I - C) = p(x) / c[n]`, so its eigenvalues are exactly
//! the roots of `p`. `C` is already upper Hessenberg, so no Hessenberg reduction is needed.
//!
//! # Algorithm
//!
//! 1. Exact zero roots (zero trailing coefficients `c[0] = c[1] = ... = 0`) are split off first,
//!    and degree one is solved directly.
//! 2. **Balancing** (Parlett & Reinsch): a diagonal similarity `D^{-1} C D` with `D` made of
//!    powers of two (so it is exact in floating point) equalises the off-diagonal row and column
//!    norms. It keeps the Hessenberg form and reduces the norm of the matrix, which is what
//!    bounds the error of the eigenvalues computed by QR.
//! 3. **Francis double-shift implicit QR** on the active window `H[l..=e, l..=e]`: with the
//!    shifts `s1, s2` the eigenvalues of the trailing 2x2 block, the first column of
//!    `M = (H - s1 I)(H - s2 I) = H^2 - (s1 + s2) H + s1 s2 I` has only three non-zeros; it is
//!    computed from real quantities only (`s1 + s2` and `s1 s2` are real even when the shifts are a
//!    complex pair). When both shifts are real, the one closer to the last diagonal entry is used
//!    twice (as LAPACK `dlahqr` does). A 3x3 Householder reflector
//!    `P0 = I - beta u u^T` (`u = (p + s, q, r)`, `s = sign(p) |(p, q, r)|`, `beta = 1 / (s u_1)`)
//!    mapping that column onto a multiple of `e1` is applied as a similarity, which creates a
//!    bulge below the subdiagonal; further 3x3 (last: 2x2) reflectors chase the bulge down and off
//!    the matrix, restoring Hessenberg form. By the implicit-Q theorem the result equals two
//!    explicit shifted QR steps, `H' = Q^T H Q` with `Q R = M`. Only the active window is updated
//!    (eigenvalues only, no Schur vectors).
//! 4. **Deflation**: a subdiagonal `h[k][k-1]` is set to zero when
//!    `|h[k][k-1]| <= eps (|h[k-1][k-1]| + |h[k][k]|)` (standard test). A 1x1 block at the bottom
//!    gives a real eigenvalue, a 2x2 block gives two real eigenvalues or a complex conjugate pair,
//!    computed with a cancellation-free formula. A double step may also start in the middle of the
//!    window when two consecutive subdiagonal products are negligible.
//! 5. **Exceptional shifts** every 10 iterations without deflation (ad hoc shifts as in EISPACK
//!    `hqr` / LAPACK `dlahqr`, alternately built from the bottom and the top of the window) break
//!    the cycles that standard shifts fall into, e.g. on the orthogonal companion of `x^8 - 1`.
//! 6. An **iteration cap** of `30 * max(10, n)` double steps per eigenvalue search turns a
//!    non-convergence into [`CompanionError::NoConvergence`]: the solver never hangs.
//! 7. **Newton polishing** on the original (zero-stripped) polynomial: one step per root (on the
//!    reversed polynomial in `1/x` for `|x| > 1`), accepted only if it lowers `|p|` and moves the
//!    root by at most a quarter of its distance to the nearest other root, so two roots can never
//!    be pulled onto one another (every pairwise distance stays at least half what it was). On
//!    random octics this lowers the mean worst root error about five-fold (5e-14 to 8e-15).
//!
//! Everything runs on stack arrays of size [`MAX_DEGREE`]; [`roots_into`] never allocates.

use num_complex::Complex64;

/// Largest polynomial degree handled by [`roots`] and [`roots_into`].
pub const MAX_DEGREE: usize = 16;

/// Errors of the companion eigensolver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompanionError {
    /// A coefficient or matrix entry is NaN or infinite.
    #[error("non-finite coefficient or matrix entry at index {index}")]
    NonFinite {
        /// Index of the offending entry (coefficient index, or row-major matrix index).
        index: usize,
    },
    /// The leading coefficient `c[n]` is zero: the caller must trim the degree.
    #[error("leading coefficient is zero")]
    ZeroLeading,
    /// No coefficients at all.
    #[error("empty coefficient slice")]
    Empty,
    /// The degree exceeds [`MAX_DEGREE`].
    #[error("degree {degree} exceeds the maximum {max}")]
    DegreeTooHigh {
        /// Degree of the polynomial.
        degree: usize,
        /// Maximum supported degree.
        max: usize,
    },
    /// The output buffer (or matrix slice) is too short.
    #[error("buffer too small: need {needed}, got {got}")]
    BufferTooSmall {
        /// Required length.
        needed: usize,
        /// Provided length.
        got: usize,
    },
    /// Normalising by the leading coefficient overflowed (leading coefficient tiny relative to
    /// the others); the caller should trim or rescale.
    #[error("coefficient ratio overflow (leading coefficient too small)")]
    Overflow,
    /// QR iteration did not converge within the iteration cap.
    #[error("QR iteration did not converge after {iterations} iterations")]
    NoConvergence {
        /// Total number of double-shift iterations performed.
        iterations: usize,
    },
}

/// All `n` complex roots of `sum_{k=0..n} c[k] x^k` (coefficients ascending, `c[n] != 0`),
/// `n <= MAX_DEGREE`.
///
/// Real roots have an imaginary part of exactly zero; complex roots come in adjacent conjugate
/// pairs (positive imaginary part first). Exact zero roots are listed last. A constant polynomial
/// (`n = 0`) has no roots.
pub fn roots(coeffs: &[f64]) -> Result<Vec<Complex64>, CompanionError> {
    let mut buf = [Complex64::new(0.0, 0.0); MAX_DEGREE];
    let n = roots_into(coeffs, &mut buf)?;
    Ok(buf[..n].to_vec())
}

/// Same as [`roots`], writing the roots into `out[..n]` without heap allocation, and returning
/// the degree `n`. `out` must hold at least `n` elements.
pub fn roots_into(coeffs: &[f64], out: &mut [Complex64]) -> Result<usize, CompanionError> {
    roots_impl(coeffs, out, true)
}

/// Checks coefficients (ascending) for a root finder writing into a buffer of `out_len` roots,
/// and returns the degree `n` and the number `nz` of exact zero roots (`c[0] = ... = c[nz-1] = 0`).
pub(crate) fn check_coefficients(
    coeffs: &[f64],
    out_len: usize,
) -> Result<(usize, usize), CompanionError> {
    if coeffs.is_empty() {
        return Err(CompanionError::Empty);
    }
    if let Some(index) = coeffs.iter().position(|c| !c.is_finite()) {
        return Err(CompanionError::NonFinite { index });
    }
    let n = coeffs.len() - 1;
    if coeffs[n] == 0.0 {
        return Err(CompanionError::ZeroLeading);
    }
    if n > MAX_DEGREE {
        return Err(CompanionError::DegreeTooHigh {
            degree: n,
            max: MAX_DEGREE,
        });
    }
    if out_len < n {
        return Err(CompanionError::BufferTooSmall {
            needed: n,
            got: out_len,
        });
    }
    let nz = coeffs.iter().take_while(|&&c| c == 0.0).count();
    Ok((n, nz))
}

/// Root finder with optional Newton polishing (exposed to the tests to measure its effect).
fn roots_impl(
    coeffs: &[f64],
    out: &mut [Complex64],
    polish: bool,
) -> Result<usize, CompanionError> {
    let (n, nz) = check_coefficients(coeffs, out.len())?;
    // Split off exact zero roots: c[0] = ... = c[nz-1] = 0.
    let b = &coeffs[nz..];
    let d = n - nz;
    for z in out[d..n].iter_mut() {
        *z = Complex64::new(0.0, 0.0);
    }
    match d {
        0 => return Ok(n),
        1 => {
            let root = -b[0] / b[1];
            if !root.is_finite() {
                return Err(CompanionError::Overflow);
            }
            out[0] = Complex64::new(root, 0.0);
            return Ok(n);
        }
        _ => {}
    }
    // Companion matrix, first-row form, row-major.
    let mut h = [0.0f64; MAX_DEGREE * MAX_DEGREE];
    let lead = b[d];
    for j in 0..d {
        let a = -b[d - 1 - j] / lead;
        if !a.is_finite() {
            return Err(CompanionError::Overflow);
        }
        h[j] = a;
    }
    for i in 1..d {
        h[i * MAX_DEGREE + i - 1] = 1.0;
    }
    eig_fixed(&mut h, d, &mut out[..d])?;
    if polish {
        polish_roots(b, &mut out[..d]);
    }
    Ok(n)
}

/// Eigenvalues of a real upper Hessenberg matrix (`n x n`, row-major slice `h`, entries below
/// the subdiagonal are ignored) in place, by balanced Francis double-shift QR.
///
/// `h` is overwritten (balanced, then reduced towards quasi-triangular form); the `n`
/// eigenvalues are written to `out[..n]`, real ones with zero imaginary part, complex conjugate
/// pairs adjacent (positive imaginary part first). Any `n` is accepted; no allocation is made.
pub fn hessenberg_eigenvalues(
    h: &mut [f64],
    n: usize,
    out: &mut [Complex64],
) -> Result<(), CompanionError> {
    if h.len() < n * n {
        return Err(CompanionError::BufferTooSmall {
            needed: n * n,
            got: h.len(),
        });
    }
    if out.len() < n {
        return Err(CompanionError::BufferTooSmall {
            needed: n,
            got: out.len(),
        });
    }
    let h = &mut h[..n * n];
    for i in 0..n {
        for j in 0..n {
            let idx = i * n + j;
            if j + 1 < i {
                h[idx] = 0.0;
            } else if !h[idx].is_finite() {
                return Err(CompanionError::NonFinite { index: idx });
            }
        }
    }
    if n <= MAX_DEGREE {
        // Fast path: constant stride on a stack copy.
        let mut a = [0.0f64; MAX_DEGREE * MAX_DEGREE];
        for i in 0..n {
            a[i * MAX_DEGREE..i * MAX_DEGREE + n].copy_from_slice(&h[i * n..(i + 1) * n]);
        }
        let res = eig_fixed(&mut a, n, out).map(|_| ());
        for i in 0..n {
            h[i * n..(i + 1) * n].copy_from_slice(&a[i * MAX_DEGREE..i * MAX_DEGREE + n]);
        }
        res
    } else {
        balance(h, n, n);
        francis_qr(h, n, n, out).map(|_| ())
    }
}

/// Balance and QR on a Hessenberg matrix stored with the constant row stride [`MAX_DEGREE`].
fn eig_fixed(
    h: &mut [f64; MAX_DEGREE * MAX_DEGREE],
    n: usize,
    out: &mut [Complex64],
) -> Result<usize, CompanionError> {
    assert!(n <= MAX_DEGREE && out.len() >= n);
    if std::env::var_os("NOBAL").is_none() {
        balance(h, MAX_DEGREE, n);
    }
    francis_qr(h, MAX_DEGREE, n, out)
}

/// Parlett-Reinsch balancing with radix 2 of a Hessenberg matrix (eigenvalues only: the scaling
/// factors are not kept). Each sweep scales row `i` by `1/f` and column `i` by `f` (`f` a power of
/// two) when that reduces `r + c`, the off-diagonal 1-norms of row and column `i`, by at least
/// 5 %.
#[inline(always)]
fn balance(h: &mut [f64], st: usize, n: usize) {
    const RADIX: f64 = 2.0;
    const SQRDX: f64 = RADIX * RADIX;
    for _sweep in 0..64 {
        let mut done = true;
        for i in 0..n {
            let mut r = 0.0;
            let mut c = 0.0;
            for j in 0..n.min(i + 2) {
                if j != i {
                    c += h[j * st + i].abs();
                }
            }
            for j in i.saturating_sub(1)..n {
                if j != i {
                    r += h[i * st + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut g = r / RADIX;
            let mut f = 1.0;
            while c < g {
                f *= RADIX;
                c *= SQRDX;
            }
            g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= SQRDX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                let gi = 1.0 / f;
                // Row i: only columns i-1.. are nonzero in a Hessenberg matrix.
                for j in i.saturating_sub(1)..n {
                    h[i * st + j] *= gi;
                }
                // Column i: rows 0..=i+1.
                for j in 0..n.min(i + 2) {
                    h[j * st + i] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
}

/// Eigenvalues of the 2x2 matrix `[[a, b], [c, d]]`, without cancellation: the real case picks
/// the root of `mu^2 - (a - d) mu - b c = 0` (with `lambda = d + mu`) of larger magnitude and
/// gets the other from the product; scaling avoids overflow in `p^2 + b c`.
fn eig2x2(a: f64, b: f64, c: f64, d: f64) -> (Complex64, Complex64) {
    let p = 0.5 * (a - d);
    let bcmax = b.abs().max(c.abs());
    let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
    let scale = p.abs().max(bcmax);
    if scale == 0.0 {
        return (Complex64::new(a, 0.0), Complex64::new(d, 0.0));
    }
    let z = (p / scale) * p + (bcmax / scale) * bcmis;
    if z >= 0.0 {
        let mu = p + (scale.sqrt() * z.sqrt()).copysign(p);
        if mu == 0.0 {
            let m = d + p;
            return (Complex64::new(m, 0.0), Complex64::new(m, 0.0));
        }
        let e1 = d + mu;
        let e2 = d - (bcmax / mu) * bcmis;
        (Complex64::new(e1, 0.0), Complex64::new(e2, 0.0))
    } else {
        let sigma = d + p;
        let tau = scale.sqrt() * (-z).sqrt();
        (Complex64::new(sigma, tau), Complex64::new(sigma, -tau))
    }
}

/// Range of `p^2 + q^2 + r^2` in which a reflector is formed without rescaling.
const SAFE_MIN: f64 = 1e-280;
/// See [`SAFE_MIN`].
const SAFE_MAX: f64 = 1e280;

/// Francis double-shift QR on a Hessenberg matrix (see the module docs).
#[inline(always)]
fn francis_qr(
    h: &mut [f64],
    st: usize,
    n: usize,
    out: &mut [Complex64],
) -> Result<usize, CompanionError> {
    let eps = f64::EPSILON;
    let itmax = 30 * n.max(10);
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += h[i * st + j].abs();
        }
    }
    if !anorm.is_finite() {
        return Err(CompanionError::Overflow);
    }
    let mut total_its = 0usize;
    // `e` is one past the last row of the active window.
    let mut e = n;
    while e > 0 {
        let nn = e - 1;
        let mut its = 0usize;
        loop {
            // Find l: the top of the unreduced block ending at nn.
            let mut l = nn;
            while l > 0 {
                let mut s = h[(l - 1) * st + l - 1].abs() + h[l * st + l].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if h[l * st + l - 1].abs() <= eps * s {
                    h[l * st + l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            if l == nn {
                out[nn] = Complex64::new(h[nn * st + nn], 0.0);
                e -= 1;
                break;
            }
            if l + 1 == nn {
                let (e1, e2) = eig2x2(
                    h[(nn - 1) * st + nn - 1],
                    h[(nn - 1) * st + nn],
                    h[nn * st + nn - 1],
                    h[nn * st + nn],
                );
                out[nn - 1] = e1;
                out[nn] = e2;
                e -= 2;
                break;
            }
            if its >= itmax {
                return Err(CompanionError::NoConvergence {
                    iterations: total_its,
                });
            }
            // Shift data: x, y the trailing diagonal entries, w the product of the off-diagonals
            // of the trailing 2x2 block; shifts sum x + y, product x y - w.
            let (mut x, mut y, mut w);
            if its > 0 && its.is_multiple_of(20) {
                // Exceptional shift from the top of the window.
                let s = h[(l + 1) * st + l].abs() + h[(l + 2) * st + l + 1].abs();
                x = h[l * st + l] + 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            } else if its > 0 && its.is_multiple_of(10) {
                // Exceptional shift from the bottom of the window.
                let s = h[nn * st + nn - 1].abs() + h[(nn - 1) * st + nn - 2].abs();
                x = h[nn * st + nn] + 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            } else {
                x = h[nn * st + nn];
                y = h[(nn - 1) * st + nn - 1];
                w = h[nn * st + nn - 1] * h[(nn - 1) * st + nn];
                // Real shift pair: use the one closer to h[nn][nn] twice (as LAPACK dlahqr).
                let (e1, e2) = eig2x2(y, h[(nn - 1) * st + nn], h[nn * st + nn - 1], x);
                if e1.im == 0.0 {
                    let sh = if (e1.re - x).abs() <= (e2.re - x).abs() {
                        e1.re
                    } else {
                        e2.re
                    };
                    x = sh;
                    y = sh;
                    w = 0.0;
                }
            }
            its += 1;
            total_its += 1;

            // Look for two consecutive small subdiagonals: start the double step at m.
            // (p, q, r) is the first column of (H - s1 I)(H - s2 I) restricted to rows m..m+2,
            // here multiplied by h[m+1][m] (only its direction matters, and the negligibility
            // test below is homogeneous in it), which avoids all divisions in this search.
            let mut m = nn - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[m * st + m];
                let h10 = h[(m + 1) * st + m];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) + h[m * st + m + 1] * h10;
                q = (h[(m + 1) * st + m + 1] - z - rr - ss) * h10;
                r = h[(m + 2) * st + m + 1] * h10;
                if m == l {
                    break;
                }
                let u = h[m * st + m - 1].abs() * (q.abs() + r.abs());
                let v = p.abs()
                    * (h[(m - 1) * st + m - 1].abs() + z.abs() + h[(m + 1) * st + m + 1].abs());
                if u <= eps * v {
                    break;
                }
                m -= 1;
            }
            let sc = p.abs() + q.abs() + r.abs();
            if !(sc > 0.0 && sc.is_finite()) {
                // Degenerate shift data (underflow/overflow): let the exceptional shifts act.
                continue;
            }
            let isc = 1.0 / sc;
            p *= isc;
            q *= isc;
            r *= isc;
            for i in (m + 2)..=nn {
                h[i * st + i - 2] = 0.0;
                if i != m + 2 {
                    h[i * st + i - 3] = 0.0;
                }
            }
            // Double QR step: chase the bulge from column m down to nn. At each k a reflector
            // P = I - u u^T / (u_1 s) with u = (p + s, q, r), s = +-|(p, q, r)|, is applied from the
            // left (rows k..k+2) and the right (columns k..k+2); the last one is 2x2.
            for k in m..nn {
                let s;
                if k != m {
                    p = h[k * st + k - 1];
                    q = h[(k + 1) * st + k - 1];
                    r = if k + 1 != nn {
                        h[(k + 2) * st + k - 1]
                    } else {
                        0.0
                    };
                    let ss = p * p + q * q + r * r;
                    if ss > SAFE_MIN && ss < SAFE_MAX {
                        // Common case: no scaling needed (keeps divisions off the
                        // latency-critical chain of the bulge chase).
                        s = ss.sqrt().copysign(p);
                        h[k * st + k - 1] = -s;
                    } else {
                        let x = p.abs() + q.abs() + r.abs();
                        if x == 0.0 || !x.is_finite() {
                            continue;
                        }
                        let ix = 1.0 / x;
                        p *= ix;
                        q *= ix;
                        r *= ix;
                        s = (p * p + q * q + r * r).sqrt().copysign(p);
                        h[k * st + k - 1] = -s * x;
                    }
                } else {
                    s = (p * p + q * q + r * r).sqrt().copysign(p);
                    if l != m {
                        h[k * st + k - 1] = -h[k * st + k - 1];
                    }
                }
                // Reflector P = I - beta u u^T, u = (p + s, q, r), beta = 1 / (s (p + s)): the
                // single division overlaps with the dot products below.
                let u0 = p + s;
                let beta = 1.0 / (s * u0);
                if k + 1 != nn {
                    // Rows k..k+2, columns k..=nn.
                    let (top, rest) = h.split_at_mut((k + 1) * st);
                    let (mid, bot) = rest.split_at_mut(st);
                    let r0 = &mut top[k * st + k..=k * st + nn];
                    let r1 = &mut mid[k..=nn];
                    let r2 = &mut bot[k..=nn];
                    for ((a0, a1), a2) in r0.iter_mut().zip(r1.iter_mut()).zip(r2.iter_mut()) {
                        let t = (u0 * *a0 + q * *a1 + r * *a2) * beta;
                        *a0 -= t * u0;
                        *a1 -= t * q;
                        *a2 -= t * r;
                    }
                    // Columns k..k+2, rows l..=min(nn, k+3).
                    for i in l..=nn.min(k + 3) {
                        let c = &mut h[i * st + k..i * st + k + 3];
                        let t = (u0 * c[0] + q * c[1] + r * c[2]) * beta;
                        c[0] -= t * u0;
                        c[1] -= t * q;
                        c[2] -= t * r;
                    }
                } else {
                    let (top, rest) = h.split_at_mut((k + 1) * st);
                    let r0 = &mut top[k * st + k..=k * st + nn];
                    let r1 = &mut rest[k..=nn];
                    for (a0, a1) in r0.iter_mut().zip(r1.iter_mut()) {
                        let t = (u0 * *a0 + q * *a1) * beta;
                        *a0 -= t * u0;
                        *a1 -= t * q;
                    }
                    for i in l..=nn {
                        let c = &mut h[i * st + k..i * st + k + 2];
                        let t = (u0 * c[0] + q * c[1]) * beta;
                        c[0] -= t * u0;
                        c[1] -= t * q;
                    }
                }
            }
        }
    }
    if out[..n]
        .iter()
        .any(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        return Err(CompanionError::NoConvergence {
            iterations: total_its,
        });
    }
    Ok(total_its)
}

/// `p(z)` and `p'(z)` by Horner, coefficients ascending.
#[inline]
fn horner_c(b: &[f64], z: Complex64) -> (Complex64, Complex64) {
    let mut p = Complex64::new(b[b.len() - 1], 0.0);
    let mut dp = Complex64::new(0.0, 0.0);
    for &c in b[..b.len() - 1].iter().rev() {
        dp = dp * z + p;
        p = p * z + c;
    }
    (p, dp)
}

/// Reversed polynomial `z^d p(1/z)` and its derivative at `w` (coefficients of `p` ascending).
#[inline]
fn horner_rev_c(b: &[f64], w: Complex64) -> (Complex64, Complex64) {
    let mut p = Complex64::new(b[0], 0.0);
    let mut dp = Complex64::new(0.0, 0.0);
    for &c in b[1..].iter() {
        dp = dp * w + p;
        p = p * w + c;
    }
    (p, dp)
}

/// Real Horner: `p(x)`, `p'(x)`.
#[inline]
fn horner_r(b: &[f64], x: f64) -> (f64, f64) {
    let mut p = b[b.len() - 1];
    let mut dp = 0.0;
    for &c in b[..b.len() - 1].iter().rev() {
        dp = dp * x + p;
        p = p * x + c;
    }
    (p, dp)
}

/// Real reversed Horner at `w`.
#[inline]
fn horner_rev_r(b: &[f64], w: f64) -> (f64, f64) {
    let mut p = b[0];
    let mut dp = 0.0;
    for &c in b[1..].iter() {
        dp = dp * w + p;
        p = p * w + c;
    }
    (p, dp)
}

/// One guarded Newton step for a real root: returns the new value if it lowers `|p|`.
#[inline]
fn newton_real(b: &[f64], x: f64) -> Option<f64> {
    if x.abs() <= 1.0 {
        let (p, dp) = horner_r(b, x);
        if p == 0.0 || dp == 0.0 {
            return None;
        }
        let xn = x - p / dp;
        let (pn, _) = horner_r(b, xn);
        (xn.is_finite() && pn.abs() < p.abs()).then_some(xn)
    } else {
        let w = 1.0 / x;
        let (p, dp) = horner_rev_r(b, w);
        if p == 0.0 || dp == 0.0 {
            return None;
        }
        let wn = w - p / dp;
        let (pn, _) = horner_rev_r(b, wn);
        let xn = 1.0 / wn;
        (xn.is_finite() && pn.abs() < p.abs()).then_some(xn)
    }
}

/// One guarded Newton step for a complex root: returns the new value if it lowers `|p|`.
#[inline]
fn newton_complex(b: &[f64], z: Complex64) -> Option<Complex64> {
    if z.norm_sqr() <= 1.0 {
        let (p, dp) = horner_c(b, z);
        if p.norm_sqr() == 0.0 || dp.norm_sqr() == 0.0 {
            return None;
        }
        let zn = z - p / dp;
        let (pn, _) = horner_c(b, zn);
        (zn.is_finite() && pn.norm_sqr() < p.norm_sqr()).then_some(zn)
    } else {
        let w = z.inv();
        let (p, dp) = horner_rev_c(b, w);
        if p.norm_sqr() == 0.0 || dp.norm_sqr() == 0.0 {
            return None;
        }
        let wn = w - p / dp;
        let (pn, _) = horner_rev_c(b, wn);
        let zn = wn.inv();
        (zn.is_finite() && pn.norm_sqr() < p.norm_sqr()).then_some(zn)
    }
}

/// Guarded Newton steps (`STEPS` per root) on the polynomial `b` (ascending, degree
/// `roots.len()`); each root moves by at most a quarter of its distance to the nearest other
/// root. Real roots stay real; conjugate pairs stay exact conjugates.
pub(crate) fn polish_roots(b: &[f64], roots: &mut [Complex64]) {
    const STEPS: usize = 2;
    let d = roots.len();
    // Squared move budget per root.
    let mut budget = [0.0f64; MAX_DEGREE];
    for i in 0..d {
        let mut md = f64::INFINITY;
        for j in 0..d {
            if j != i {
                md = md.min((roots[i] - roots[j]).norm_sqr());
            }
        }
        // Squared: a quarter of the distance.
        budget[i] = 0.0625 * md;
    }
    let mut i = 0;
    while i < d {
        let z0 = roots[i];
        if z0.im == 0.0 {
            let mut x = z0.re;
            for _ in 0..STEPS {
                match newton_real(b, x) {
                    Some(xn) if (xn - z0.re).powi(2) <= budget[i] => x = xn,
                    _ => break,
                }
            }
            roots[i] = Complex64::new(x, 0.0);
            i += 1;
        } else {
            // Conjugate pair at (i, i+1) as produced by the QR: polish the first, mirror it.
            let paired = i + 1 < d && roots[i + 1] == z0.conj();
            let lim = if paired {
                budget[i].min(budget[i + 1])
            } else {
                budget[i]
            };
            let mut z = z0;
            for _ in 0..STEPS {
                match newton_complex(b, z) {
                    // Keep the sign of the imaginary part (a pair must not become two reals).
                    Some(zn) if (zn - z0).norm_sqr() <= lim && zn.im * z0.im > 0.0 => z = zn,
                    _ => break,
                }
            }
            roots[i] = z;
            if paired {
                roots[i + 1] = z.conj();
                i += 2;
            } else {
                i += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    /// Coefficients (ascending) of prod (x - r) for a conjugation-closed root set.
    fn poly_from_roots(rs: &[Complex64]) -> Vec<f64> {
        let mut p = vec![c(1.0, 0.0)];
        for &r in rs {
            let mut q = vec![c(0.0, 0.0); p.len() + 1];
            for (k, &a) in p.iter().enumerate() {
                q[k + 1] += a;
                q[k] -= a * r;
            }
            p = q;
        }
        p.iter().map(|z| z.re).collect()
    }

    /// Match `got` against `want` as multisets (greedy nearest); returns the max error, relative
    /// to `max(1, |r|)`. Panics if the counts differ.
    fn multiset_err(got: &[Complex64], want: &[Complex64]) -> f64 {
        assert_eq!(got.len(), want.len(), "root count: got {got:?}");
        let mut used = vec![false; got.len()];
        let mut worst = 0.0f64;
        for &w in want {
            let (j, dist) = got
                .iter()
                .enumerate()
                .filter(|(j, _)| !used[*j])
                .map(|(j, &g)| (j, (g - w).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            used[j] = true;
            worst = worst.max(dist / w.norm().max(1.0));
        }
        worst
    }

    fn unit_roots(k: usize, phase: f64) -> Vec<Complex64> {
        (0..k)
            .map(|j| {
                Complex64::from_polar(
                    1.0,
                    phase + 2.0 * std::f64::consts::PI * j as f64 / k as f64,
                )
            })
            .collect()
    }

    #[test]
    fn x8_minus_1() {
        let mut cf = vec![0.0; 9];
        cf[0] = -1.0;
        cf[8] = 1.0;
        let r = roots(&cf).unwrap();
        assert!(multiset_err(&r, &unit_roots(8, 0.0)) < 1e-13);
    }

    #[test]
    fn x8_plus_1() {
        let mut cf = vec![0.0; 9];
        cf[0] = 1.0;
        cf[8] = 1.0;
        let r = roots(&cf).unwrap();
        let want = unit_roots(8, std::f64::consts::PI / 8.0);
        assert!(multiset_err(&r, &want) < 1e-13);
    }

    #[test]
    fn x2_plus_1_to_the_4() {
        // (x^2+1)^4 = x^8 + 4x^6 + 6x^4 + 4x^2 + 1: roots +-i, multiplicity 4.
        let cf = [1.0, 0.0, 4.0, 0.0, 6.0, 0.0, 4.0, 0.0, 1.0];
        let r = roots(&cf).unwrap();
        let want = [c(0.0, 1.0); 4]
            .into_iter()
            .chain([c(0.0, -1.0); 4])
            .collect::<Vec<_>>();
        // Multiplicity 4: error ~ eps^(1/4) ~ 1.2e-4.
        assert!(multiset_err(&r, &want) < 1e-3, "{r:?}");
    }

    #[test]
    fn x8_minus_x4() {
        // x^4 (x^4 - 1): four zero roots and the fourth roots of unity.
        let cf = [0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0];
        let r = roots(&cf).unwrap();
        let mut want = unit_roots(4, 0.0);
        want.extend([c(0.0, 0.0); 4]);
        assert!(multiset_err(&r, &want) < 1e-14);
        assert!(r[4..].iter().all(|z| *z == c(0.0, 0.0)));
    }

    #[test]
    fn x8_minus_1_7748() {
        let a = 1.7748f64;
        let mut cf = vec![0.0; 9];
        cf[0] = -a;
        cf[8] = 1.0;
        let r = roots(&cf).unwrap();
        let want: Vec<_> = unit_roots(8, 0.0)
            .into_iter()
            .map(|z| z * a.powf(0.125))
            .collect();
        assert!(multiset_err(&r, &want) < 1e-13);
    }

    #[test]
    fn unit_circle_family_all_degrees() {
        // x^n +- 1 and x^n - x^k: orthogonal-like companions, prone to stalling.
        for n in 1..=MAX_DEGREE {
            for sign in [-1.0, 1.0] {
                let mut cf = vec![0.0; n + 1];
                cf[0] = sign;
                cf[n] = 1.0;
                let r = roots(&cf).unwrap();
                let phase = if sign > 0.0 {
                    std::f64::consts::PI / n as f64
                } else {
                    0.0
                };
                assert!(
                    multiset_err(&r, &unit_roots(n, phase)) < 1e-12,
                    "n={n} sign={sign}"
                );
            }
            for k in 1..n {
                let mut cf = vec![0.0; n + 1];
                cf[k] = -1.0;
                cf[n] = 1.0;
                let r = roots(&cf).unwrap();
                let mut want = unit_roots(n - k, 0.0);
                want.extend(vec![c(0.0, 0.0); k]);
                assert!(multiset_err(&r, &want) < 1e-12, "n={n} k={k}");
            }
        }
    }

    #[test]
    fn degree_one_and_two() {
        assert_eq!(roots(&[6.0, 3.0]).unwrap(), vec![c(-2.0, 0.0)]);
        assert_eq!(roots(&[0.0, 3.0]).unwrap(), vec![c(0.0, 0.0)]);
        // x^2 - 3x + 2
        let r = roots(&[2.0, -3.0, 1.0]).unwrap();
        assert!(multiset_err(&r, &[c(1.0, 0.0), c(2.0, 0.0)]) < 1e-15);
        // x^2 + 2x + 5 -> -1 +- 2i
        let r = roots(&[5.0, 2.0, 1.0]).unwrap();
        assert!(multiset_err(&r, &[c(-1.0, 2.0), c(-1.0, -2.0)]) < 1e-15);
        assert_eq!(r[0], r[1].conj());
        // Widely separated: x^2 - (1e8 + 1e-8) x + 1
        let r = roots(&[1.0, -(1e8 + 1e-8), 1.0]).unwrap();
        let small = r.iter().map(|z| z.re).fold(f64::INFINITY, f64::min);
        assert!((small - 1e-8).abs() < 1e-22, "{r:?}");
        // x^2 (zero roots) and constant
        assert_eq!(roots(&[0.0, 0.0, 2.0]).unwrap(), vec![c(0.0, 0.0); 2]);
        assert_eq!(roots(&[4.0]).unwrap(), vec![]);
    }

    #[test]
    fn errors() {
        assert_eq!(roots(&[1.0, 2.0, 0.0]), Err(CompanionError::ZeroLeading));
        assert_eq!(roots(&[]), Err(CompanionError::Empty));
        assert_eq!(
            roots(&[1.0, f64::NAN, 1.0]),
            Err(CompanionError::NonFinite { index: 1 })
        );
        assert_eq!(
            roots(&[f64::INFINITY, 1.0]),
            Err(CompanionError::NonFinite { index: 0 })
        );
        assert_eq!(
            roots(&[1.0; 18]),
            Err(CompanionError::DegreeTooHigh {
                degree: 17,
                max: MAX_DEGREE
            })
        );
        let mut small = [c(0.0, 0.0); 2];
        assert_eq!(
            roots_into(&[1.0, 1.0, 1.0, 1.0], &mut small),
            Err(CompanionError::BufferTooSmall { needed: 3, got: 2 })
        );
        assert_eq!(roots(&[1e300, 1.0, 1e-300]), Err(CompanionError::Overflow));
        // Degree one: the root itself overflows (found by the `poly_roots` fuzz target).
        assert_eq!(roots(&[1e300, 1e-300]), Err(CompanionError::Overflow));
    }

    #[test]
    fn wilkinson_like() {
        // prod_{k=1..n} (x - k), n up to 10 (degree 20 is out of range and hopeless anyway).
        for n in 2..=10usize {
            let want: Vec<_> = (1..=n).map(|k| c(k as f64, 0.0)).collect();
            let cf = poly_from_roots(&want);
            let r = roots(&cf).unwrap();
            let tol = match n {
                0..=6 => 1e-10,
                7..=8 => 1e-8,
                _ => 1e-6,
            };
            let err = multiset_err(&r, &want);
            assert!(err < tol, "n={n} err={err}");
            assert!(r.iter().all(|z| z.im == 0.0), "n={n}: {r:?}");
        }
    }

    #[test]
    fn scaled_wilkinson_and_mixed() {
        // Roots at 2^-k ... and a mixed real/complex set with a large root.
        let want = [
            c(0.5, 0.0),
            c(0.25, 0.0),
            c(0.125, 0.0),
            c(-3.0, 4.0),
            c(-3.0, -4.0),
            c(100.0, 0.0),
            c(0.01, 2.0),
            c(0.01, -2.0),
        ];
        let cf = poly_from_roots(&want);
        let r = roots(&cf).unwrap();
        assert!(multiset_err(&r, &want) < 1e-10, "{r:?}");
    }

    #[test]
    fn double_root_tolerance() {
        // (x-1)^2 (x+2)(x^2+1): double root -> error ~ sqrt(eps).
        let want = [
            c(1.0, 0.0),
            c(1.0, 0.0),
            c(-2.0, 0.0),
            c(0.0, 1.0),
            c(0.0, -1.0),
        ];
        let cf = poly_from_roots(&want);
        let r = roots(&cf).unwrap();
        assert!(multiset_err(&r, &want) < 1e-6, "{r:?}");
    }

    #[test]
    fn conjugate_pairs_are_exact() {
        let want = [
            c(0.3, 1.0),
            c(0.3, -1.0),
            c(-1.0, 0.5),
            c(-1.0, -0.5),
            c(2.0, 0.0),
            c(-0.5, 0.0),
        ];
        let cf = poly_from_roots(&want);
        let r = roots(&cf).unwrap();
        for z in &r {
            if z.im != 0.0 {
                assert!(r.contains(&z.conj()), "{r:?}");
            }
        }
    }

    #[test]
    fn hessenberg_general() {
        // Upper triangular: eigenvalues are the diagonal.
        let mut h = [1.0, 5.0, 7.0, 0.0, -2.0, 3.0, 0.0, 0.0, 4.0];
        let mut out = [c(0.0, 0.0); 3];
        hessenberg_eigenvalues(&mut h, 3, &mut out).unwrap();
        assert!(multiset_err(&out, &[c(1.0, 0.0), c(-2.0, 0.0), c(4.0, 0.0)]) < 1e-15);
        // Rotation block [[0,-1],[1,0]] ⊕ [3]
        let mut h = [0.0, -1.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 3.0];
        hessenberg_eigenvalues(&mut h, 3, &mut out).unwrap();
        assert!(multiset_err(&out, &[c(0.0, 1.0), c(0.0, -1.0), c(3.0, 0.0)]) < 1e-15);
        // n = 0 and errors
        hessenberg_eigenvalues(&mut [], 0, &mut []).unwrap();
        assert_eq!(
            hessenberg_eigenvalues(&mut [1.0, f64::NAN, 0.0, 1.0], 2, &mut out),
            Err(CompanionError::NonFinite { index: 1 })
        );
        // A larger shifted cyclic permutation (n = 20, beyond MAX_DEGREE: allowed here).
        let n = 20;
        let mut h = vec![0.0; n * n];
        h[n - 1] = 1.0;
        for i in 1..n {
            h[i * n + i - 1] = 1.0;
        }
        let mut out = vec![c(0.0, 0.0); n];
        hessenberg_eigenvalues(&mut h, n, &mut out).unwrap();
        assert!(multiset_err(&out, &unit_roots(n, 0.0)) < 1e-12);
    }

    /// Deterministic xorshift for the non-proptest randomized tests.
    fn rng(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_roots(state: &mut u64, n: usize) -> Vec<Complex64> {
        loop {
            let mut rs = Vec::new();
            while rs.len() < n {
                if rs.len() + 2 <= n && rng(state) < 0.5 {
                    let z = c(4.0 * rng(state) - 2.0, 0.2 + 1.8 * rng(state));
                    rs.push(z);
                    rs.push(z.conj());
                } else {
                    rs.push(c(4.0 * rng(state) - 2.0, 0.0));
                }
            }
            let sep = (0..n)
                .flat_map(|i| (0..i).map(move |j| (i, j)))
                .map(|(i, j)| (rs[i] - rs[j]).norm())
                .fold(f64::INFINITY, f64::min);
            if sep > 0.2 {
                return rs;
            }
        }
    }

    #[test]
    fn polishing_helps_or_is_neutral() {
        let mut st = 0x9E3779B97F4A7C15u64;
        let (mut e_raw, mut e_pol) = (0.0f64, 0.0f64);
        for _ in 0..500 {
            let want = random_roots(&mut st, 8);
            let cf = poly_from_roots(&want);
            let mut a = [c(0.0, 0.0); MAX_DEGREE];
            let mut b = [c(0.0, 0.0); MAX_DEGREE];
            roots_impl(&cf, &mut a, false).unwrap();
            roots_impl(&cf, &mut b, true).unwrap();
            e_raw += multiset_err(&a[..8], &want);
            e_pol += multiset_err(&b[..8], &want);
        }
        eprintln!(
            "mean max root error over 500 octics: raw {:.3e}, polished {:.3e}",
            e_raw / 500.0,
            e_pol / 500.0
        );
        assert!(e_pol <= e_raw);
    }

    /// Iteration count of the QR on the balanced companion of `cf` (degree <= MAX_DEGREE).
    fn qr_iterations(cf: &[f64]) -> usize {
        let d = cf.len() - 1;
        let mut h = [0.0f64; MAX_DEGREE * MAX_DEGREE];
        for j in 0..d {
            h[j] = -cf[d - 1 - j] / cf[d];
        }
        for i in 1..d {
            h[i * MAX_DEGREE + i - 1] = 1.0;
        }
        let mut out = [c(0.0, 0.0); MAX_DEGREE];
        eig_fixed(&mut h, d, &mut out).unwrap()
    }

    #[test]
    fn iteration_counts_are_small() {
        // The hang-prone octics converge in a handful of double steps.
        let x8m1 = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let x8p1 = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let x2p1_4 = [1.0, 0.0, 4.0, 0.0, 6.0, 0.0, 4.0, 0.0, 1.0];
        let x4m1 = [-1.0, 0.0, 0.0, 0.0, 1.0];
        let x8m17 = [-1.7748, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        for cf in [&x8m1[..], &x8p1, &x2p1_4, &x4m1, &x8m17] {
            let its = qr_iterations(cf);
            assert!(its <= 60, "{cf:?}: {its} iterations");
        }
        // Random octics: about two double steps per eigenvalue on average.
        let mut st = 0x2545F4914F6CDD1Du64;
        let mut total = 0;
        for _ in 0..1000 {
            let cf: Vec<f64> = (0..9).map(|_| 2.0 * rng(&mut st) - 1.0).collect();
            let its = qr_iterations(&cf);
            assert!(its <= 60);
            total += its;
        }
        let mean = total as f64 / 1000.0;
        eprintln!("mean QR iterations for random octics: {mean}");
        assert!(mean < 20.0, "mean {mean}");
    }

    #[test]
    fn close_roots_stay_distinct() {
        // Three real roots within 3e-4 (the clustered-projection trap of docs/solver.md) plus others: polishing must not
        // merge them.
        let want = [
            c(0.5, 0.0),
            c(0.50015, 0.0),
            c(0.5003, 0.0),
            c(-1.2, 0.0),
            c(2.0, 0.0),
            c(0.1, 0.9),
            c(0.1, -0.9),
            c(3.5, 0.0),
        ];
        let cf = poly_from_roots(&want);
        let r = roots(&cf).unwrap();
        assert!(multiset_err(&r, &want) < 1e-6, "{r:?}");
        let near: Vec<f64> = r
            .iter()
            .filter(|z| (z.re - 0.5).abs() < 1e-3)
            .map(|z| z.re)
            .collect();
        assert_eq!(near.len(), 3, "{r:?}");
        assert!(
            r.iter()
                .filter(|z| (z.re - 0.5).abs() < 1e-3)
                .all(|z| z.im == 0.0)
        );
        // A pair 1e-7 apart.
        let want = [c(1.0, 0.0), c(1.0 + 1e-7, 0.0), c(-0.5, 0.0), c(0.3, 0.0)];
        let r = roots(&poly_from_roots(&want)).unwrap();
        assert!(multiset_err(&r, &want) < 1e-7, "{r:?}");
        let mut near: Vec<f64> = r
            .iter()
            .filter(|z| (z.re - 1.0).abs() < 1e-3)
            .map(|z| z.re)
            .collect();
        near.sort_by(f64::total_cmp);
        assert_eq!(near.len(), 2);
        assert!(near[1] - near[0] > 1e-8, "{near:?}");
    }

    #[test]
    fn large_and_small_roots() {
        // Roots spanning many orders of magnitude (solutions near infinity).
        let want = [
            c(1e6, 0.0),
            c(-3e4, 0.0),
            c(1.0, 0.0),
            c(1e-3, 0.0),
            c(2.0, 5.0),
            c(2.0, -5.0),
        ];
        let r = roots(&poly_from_roots(&want)).unwrap();
        for w in want {
            let best = r
                .iter()
                .map(|z| (z - w).norm() / w.norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-9, "{w}: {r:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        #[test]
        fn recovers_known_roots(
            reals in prop::collection::vec(-3.0f64..3.0, 0..6),
            pairs in prop::collection::vec((-3.0f64..3.0, 0.1f64..3.0), 0..5),
        ) {
            let mut want: Vec<Complex64> = reals.iter().map(|&x| c(x, 0.0)).collect();
            for &(re, im) in &pairs {
                want.push(c(re, im));
                want.push(c(re, -im));
            }
            prop_assume!(!want.is_empty() && want.len() <= MAX_DEGREE);
            let sep = (0..want.len())
                .flat_map(|i| (0..i).map(move |j| (i, j)))
                .map(|(i, j)| (want[i] - want[j]).norm())
                .fold(f64::INFINITY, f64::min);
            prop_assume!(sep > 0.3);
            let cf = poly_from_roots(&want);
            let r = roots(&cf).unwrap();
            let err = multiset_err(&r, &want);
            prop_assert!(err < 1e-6, "err {} roots {:?} want {:?}", err, r, want);
        }

        #[test]
        fn random_coefficients_never_panic(
            cf in prop::collection::vec(prop_oneof![
                4 => -10.0f64..10.0,
                1 => Just(0.0),
                1 => -1e6f64..1e6,
                1 => -1e-6f64..1e-6,
            ], 1..=(MAX_DEGREE + 1)),
        ) {
            let n = cf.len() - 1;
            match roots(&cf) {
                Ok(r) => {
                    prop_assert_eq!(r.len(), n);
                    prop_assert!(r.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
                }
                Err(e) => {
                    prop_assert!(cf[n] == 0.0 || !matches!(e, CompanionError::ZeroLeading));
                }
            }
        }

        #[test]
        fn random_hessenberg_never_panics(
            n in 1usize..12,
            vals in prop::collection::vec(prop_oneof![
                4 => -10.0f64..10.0,
                2 => Just(0.0),
                1 => Just(1.0),
            ], 144),
        ) {
            let mut h: Vec<f64> = vals[..n * n].to_vec();
            let trace: f64 = (0..n).map(|i| h[i * n + i]).sum();
            let mut out = vec![c(0.0, 0.0); n];
            if hessenberg_eigenvalues(&mut h, n, &mut out).is_ok() {
                let s: f64 = out.iter().map(|z| z.re).sum();
                prop_assert!((s - trace).abs() < 1e-8 * (1.0 + trace.abs() + 100.0));
            }
        }
    }

    // Link the system OpenBLAS (which provides LAPACK) for nalgebra-lapack's `lapack-custom`.
    #[cfg(feature = "lapack")]
    use openblas_src as _;

    #[cfg(feature = "lapack")]
    #[test]
    fn agrees_with_lapack_dgeev() {
        use nalgebra::DMatrix;
        let mut st = 0x1234_5678_9abc_def1u64;
        for trial in 0..300 {
            let n = 2 + trial % 15;
            let cf: Vec<f64> = (0..=n).map(|_| 4.0 * rng(&mut st) - 2.0).collect();
            let ours = roots(&cf).unwrap();
            let mut m = DMatrix::<f64>::zeros(n, n);
            for j in 0..n {
                m[(0, j)] = -cf[n - 1 - j] / cf[n];
            }
            for i in 1..n {
                m[(i, i - 1)] = 1.0;
            }
            let eig = nalgebra_lapack::Eigen::new(m, false, false).expect("dgeev");
            let theirs: Vec<Complex64> = eig
                .eigenvalues_re
                .iter()
                .zip(eig.eigenvalues_im.iter())
                .map(|(&re, &im)| c(re, im))
                .collect();
            let err = multiset_err(&ours, &theirs);
            assert!(
                err < 1e-6,
                "trial {trial} n={n}: err {err}\nours {ours:?}\nlapack {theirs:?}"
            );
        }
    }
}
