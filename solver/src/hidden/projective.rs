//! Projective coordinates for the three quadrics, and the one Newton method on them.
//!
//! A solution `t` of the hidden forward model is the point `X = (1, t) / |(1, t)|` of complex
//! projective space (`t_m = x_{m+1} / x_0`): solutions near infinity (nearly parallel observed
//! lines) are points near `x_0 = 0`, where they stay well conditioned. Newton runs on the three
//! homogenised quadrics plus a chart equation `a . X = 1` (a hyperplane through the start),
//! solving a 4x4 complex system per step. Polishing a large solution
//! ([`crate::hidden::polish_projective`]) and the corrector of the continuation
//! ([`crate::track`]) are both this method; they differ only in the stopping rule
//! (the rules of `Stop`).

use super::system::{HiddenSystem, PAIRS};
use num_complex::Complex64;

/// Three complex unknowns `t`.
pub(crate) type C3 = [Complex64; 3];

/// Homogeneous coordinates `X = (x_0, x_1, x_2, x_3)`, `t_m = x_{m+1} / x_0`: branches are
/// tracked in complex projective space so that solutions may pass through infinity (the
/// octic loses degree when observed lines become parallel in the complex sense).
pub(crate) type C4 = [Complex64; 4];

pub(crate) fn zero() -> Complex64 {
    Complex64::new(0.0, 0.0)
}

pub(crate) fn norm4(x: &C4) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

pub(crate) fn real4(x: &C4) -> bool {
    x.iter().all(|v| v.im == 0.0)
}

/// `conj(X)`.
pub(crate) fn conj4(x: &C4) -> C4 {
    x.map(|v| v.conj())
}

/// `(1, t) / |(1, t)|`.
pub(crate) fn lift(t: &C3) -> C4 {
    let x = [Complex64::new(1.0, 0.0), t[0], t[1], t[2]];
    let n = norm4(&x);
    x.map(|v| v / n)
}

/// `t = (x_1, x_2, x_3) / x_0`, `None` near infinity (`|t| > 1e9`).
pub(crate) fn affine(x: &C4) -> Option<C3> {
    (x[0].norm_sqr().sqrt() > 1e-9 * norm4(x)).then(|| [x[1] / x[0], x[2] / x[0], x[3] / x[0]])
}

/// `dt/ds` from `X` and `dX/ds`.
pub(crate) fn affine_rate(x: &C4, xp: &C4) -> Option<C3> {
    (x[0].norm_sqr().sqrt() > 1e-9 * norm4(x)).then(|| {
        let inv = x[0].inv();
        std::array::from_fn(|m| (xp[m + 1] - x[m + 1] * xp[0] * inv) * inv)
    })
}

/// Chordal distance of two projective points (phases aligned): `|X^ - e^{i phi} Y^|`.
pub(crate) fn pdist(x: &C4, y: &C4) -> f64 {
    let ix = 1.0 / norm4(x);
    pdist_scaled(x, &x.map(|v| v * ix), y, 1.0 / norm4(y))
}

/// [`pdist`] with `X^ = X / |X|` and `1 / |Y|` given: `e^{i phi} = (Y^H X) / |Y^H X|`,
/// `|X^ - e^{i phi} Y / |Y||`.
pub(crate) fn pdist_scaled(x: &C4, xs: &C4, y: &C4, iy: f64) -> f64 {
    let mut dot = zero();
    for m in 0..4 {
        dot += y[m].conj() * x[m];
    }
    let dn = dot.norm_sqr().sqrt();
    let phase = if dn > 0.0 {
        dot * (iy / dn)
    } else {
        Complex64::new(iy, 0.0)
    };
    (0..4)
        .map(|m| (xs[m] - y[m] * phase).norm_sqr())
        .sum::<f64>()
        .sqrt()
}

/// The homogenised quadrics `F(X)`, their Jacobian (3x4) and `dF/ds` (with the coefficient
/// rates `dq`). For the pair `(m, n)`, with `X = (x_0, .., x_3)`, `x_m = X_{m+1}`, `x_n = X_{n+1}`:
///
/// `F = x_m^2 + x_n^2 - 2 c x_m x_n + 2 g_m x_m x_0 - 2 g_n x_n x_0 + k x_0^2`,
/// `dF/ds = -2 c' x_m x_n + 2 g_m' x_m x_0 - 2 g_n' x_n x_0`.
///
/// The ten monomials `x_a x_b` are formed once for the three quadrics (complex products are
/// exactly commutative, so this changes no bit).
#[inline]
pub(crate) fn homogeneous(
    sys: &HiddenSystem,
    dq: Option<&Dq>,
    x: &C4,
) -> ([Complex64; 3], [C4; 3], C3) {
    let mut p = [[zero(); 4]; 4];
    for a in 0..4 {
        for b in a..4 {
            p[a][b] = x[a] * x[b];
            p[b][a] = p[a][b];
        }
    }
    let mut f = [zero(); 3];
    let mut j = [[zero(); 4]; 3];
    let mut fs = [zero(); 3];
    for (q, &(m, n)) in PAIRS.iter().enumerate() {
        let qd = &sys.quadrics[q];
        let (m, n) = (m + 1, n + 1);
        let (x0, xm, xn) = (x[0], x[m], x[n]);
        f[q] = p[m][m] + p[n][n] - p[m][n] * (2.0 * qd.c) + p[m][0] * (2.0 * qd.gm)
            - p[n][0] * (2.0 * qd.gn)
            + p[0][0] * qd.k;
        j[q][m] = (xm - xn * qd.c + x0 * qd.gm) * 2.0;
        j[q][n] = (xn - xm * qd.c - x0 * qd.gn) * 2.0;
        j[q][0] = (xm * qd.gm - xn * qd.gn + x0 * qd.k) * 2.0;
        if let Some(dq) = dq {
            let [dc, dgm, dgn] = dq[q];
            fs[q] = p[m][n] * (-2.0 * dc) + p[m][0] * (2.0 * dgm) - p[n][0] * (2.0 * dgn);
        }
    }
    (f, j, fs)
}

/// Solves the complex 4x4 system `A y = b` by Gaussian elimination with partial pivoting
/// (in column `c`, the row of largest `|a_rc|^2`, the last one on ties), then back substitution
/// `y_r = (b_r - sum_{k > r} a_rk y_k) / a_rr`.
///
/// The augmented rows `[a_r0 .. a_r3 | b_r]` are eliminated column by column with the column
/// index a constant ([`eliminate`]), so that every loop unrolls; the complex operations are the
/// textbook ones in the textbook order, so the result does not depend on the unrolling.
/// `None` when a pivot is zero or NaN or the solution is not finite.
#[allow(clippy::needless_range_loop)]
pub(crate) fn solve4(a: &[C4; 4], b: &C4) -> Option<C4> {
    let mut m: [[Complex64; 5]; 4] =
        std::array::from_fn(|r| [a[r][0], a[r][1], a[r][2], a[r][3], b[r]]);
    let mut inv = [zero(); 4];
    eliminate::<0>(&mut m, &mut inv)?;
    eliminate::<1>(&mut m, &mut inv)?;
    eliminate::<2>(&mut m, &mut inv)?;
    eliminate::<3>(&mut m, &mut inv)?;
    let mut y = [zero(); 4];
    for r in (0..4).rev() {
        let mut acc = m[r][4];
        for k in r + 1..4 {
            acc -= m[r][k] * y[k];
        }
        y[r] = acc * inv[r];
    }
    y.iter().all(|v| v.is_finite()).then_some(y)
}

/// Column `C` of [`solve4`]: pivot, store `1 / a_CC`, eliminate below.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn eliminate<const C: usize>(m: &mut [[Complex64; 5]; 4], inv: &mut C4) -> Option<()> {
    let mut p = C;
    let mut best = m[C][C].norm_sqr();
    for r in C + 1..4 {
        let v = m[r][C].norm_sqr();
        if v >= best || v.is_nan() {
            (p, best) = (r, v);
        }
    }
    if best.is_nan() || best == 0.0 {
        return None;
    }
    if p != C {
        m.swap(C, p);
    }
    let pv = Complex64::new(m[C][C].re / best, -m[C][C].im / best);
    inv[C] = pv;
    for r in C + 1..4 {
        let f = m[r][C] * pv;
        if f.norm_sqr() == 0.0 {
            continue;
        }
        for k in C + 1..5 {
            let v = m[C][k];
            m[r][k] -= f * v;
        }
    }
    Some(())
}

/// The chart `a . X = 1` through `X`: `a = conj(X) / |X|^2` (real for a real `X`).
pub(crate) fn chart(x: &C4) -> C4 {
    let n2 = norm4(x).powi(2);
    x.map(|v| v.conj() / n2)
}

/// When [`newton_with`] stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stop {
    /// Corrector of the continuation: converged once quadratic convergence is evident with
    /// the next step predicted at the rounding level (`step <= 1e-5 |X|` and
    /// `step^2 <= 1e-13 |X| last step`), or the step is at `1e-13 |X|`; a step that does not
    /// halve fails, unless it stagnates at the rounding level.
    Corrector,
    /// Polishing: iterate to the rounding level (`step <= 8 eps`), or until a step below
    /// `1e-12` stops shrinking; never fails on a non-contracting step, the caller judges the
    /// result by its residual.
    Polish,
}

/// The corrector of the continuation: [`newton_with`] and [`Stop::Corrector`]. Returns the
/// point and the iterations used.
pub(crate) fn newton(sys: &HiddenSystem, x: C4, a: &C4, max_iter: usize) -> Option<(C4, usize)> {
    newton_with(sys, x, a, max_iter, Stop::Corrector).map(|(y, k, _)| (y, k))
}

/// Polishing: [`newton_with`] and [`Stop::Polish`]. Returns the point and whether it
/// converged.
pub(crate) fn newton_polish(
    sys: &HiddenSystem,
    x: C4,
    a: &C4,
    max_iter: usize,
) -> Option<(C4, bool)> {
    newton_with(sys, x, a, max_iter, Stop::Polish).map(|(y, _, c)| (y, c))
}

/// Newton on the homogenised quadrics plus the chart equation `a . X = 1`:
/// `X <- X - [J(X); a]^{-1} [F(X); a . X - 1]`. Returns the point (normalised, `|X| = 1`),
/// the iterations used and whether it converged by the rule `stop`; `None` when a linear
/// system is singular, a value is not finite, or (for [`Stop::Corrector`]) the iteration does
/// not contract or hits the cap. Inlined into [`newton`] and [`newton_polish`], so that the
/// rule is a constant in each.
#[inline(always)]
fn newton_with(
    sys: &HiddenSystem,
    mut x: C4,
    a: &C4,
    max_iter: usize,
    stop: Stop,
) -> Option<(C4, usize, bool)> {
    let mut last = f64::INFINITY;
    for k in 1..=max_iter {
        let (f, j, _) = homogeneous(sys, None, &x);
        let mut g = zero();
        for m in 0..4 {
            g += a[m] * x[m];
        }
        let Some(d) = solve4(&[j[0], j[1], j[2], *a], &[f[0], f[1], f[2], g - 1.0]) else {
            return (stop == Stop::Polish).then(|| (normalised(&x), k, false));
        };
        let mut step = 0.0f64;
        for m in 0..4 {
            x[m] -= d[m];
            step = step.max(d[m].norm_sqr().sqrt());
        }
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let sz = norm4(&x);
        match stop {
            Stop::Polish => {
                if step <= 8.0 * f64::EPSILON * sz || (step <= 1e-12 * sz && step >= 0.5 * last) {
                    return Some((normalised(&x), k, true));
                }
            }
            Stop::Corrector => {
                // Converged: at the rounding level, or quadratic convergence evident with the
                // next step predicted there (error ~ step^2 / last).
                if step <= 1e-13 * sz
                    || (k >= 2 && step <= 1e-5 * sz && step * step <= 1e-13 * sz * last)
                {
                    return Some((normalised(&x), k, true));
                }
                if step > 0.5 * last {
                    // Stagnation at the rounding level (an ill-conditioned Jacobian near a
                    // close pair) is convergence when the residual is at rounding size.
                    let (f, _, _) = homogeneous(sys, None, &x);
                    let res = f.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr().sqrt())) / (sz * sz);
                    return (step <= 1e-10 * sz || res <= 1e-14).then(|| (normalised(&x), k, true));
                }
            }
        }
        last = step;
    }
    (stop == Stop::Polish).then(|| (normalised(&x), max_iter, false))
}

/// `X / |X|`.
fn normalised(x: &C4) -> C4 {
    let n = norm4(x);
    x.map(|v| v / n)
}

/// `dX/ds` on the chart through `x`.
pub(crate) fn ptangent(sys: &HiddenSystem, dq: &Dq, x: &C4) -> Option<C4> {
    let (_, j, fs) = homogeneous(sys, Some(dq), x);
    let a = chart(x);
    solve4(&[j[0], j[1], j[2], a], &[-fs[0], -fs[1], -fs[2], zero()])
}

/// `dF/ds` coefficients per quadric: `(dc, dg_m, dg_n)`.
pub(crate) type Dq = [[f64; 3]; 3];

pub(crate) fn coefficient_rates(a: &HiddenSystem, b: &HiddenSystem, ds: f64) -> Dq {
    std::array::from_fn(|q| {
        let (x, y) = (&a.quadrics[q], &b.quadrics[q]);
        [(y.c - x.c) / ds, (y.gm - x.gm) / ds, (y.gn - x.gn) / ds]
    })
}
