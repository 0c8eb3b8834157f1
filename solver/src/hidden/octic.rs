//! Elimination of the three quadrics to a univariate octic, and rational back-substitution.
//!
//! Eliminating towards `t_e` (the other two unknowns `t_j`, `t_k`): the quadric `(e, j)` reads
//! `t_j^2 - 2 beta_j t_j + gamma_j = 0` with `beta_j = c_ej t_e + g_j` linear and
//! `gamma_j = t_e^2 + 2 g_e t_e + k_ej`, so `t_j = beta_j + s_j`, `s_j^2 = D_j = beta_j^2 - gamma_j`
//! (quadratic in `t_e`); likewise `t_k = beta_k + s_k`. Substituting in the quadric `(j, k)` gives
//!
//! `P + Q s_j + R s_k + S s_j s_k = 0`
//!
//! with `P` quadratic, `Q`, `R` linear and `S = -2 c_jk` constant in `t_e`. Moving `P + S w`
//! (`w = s_j s_k`) to one side and squaring removes `s_j`, `s_k` up to `w`:
//! `X + Y w = 0`, `X = P^2 + S^2 D_j D_k - Q^2 D_j - R^2 D_k`, `Y = 2 P S - 2 Q R`,
//! and `w^2 = D_j D_k` gives the octic `N(t_e) = X^2 - Y^2 D_j D_k` (degree 8).
//!
//! Back-substitution is rational: `w = -X/Y`, `s_j = -(Q D_j + R w)/(P + S w)`, `s_k = w / s_j`.

use super::polish::l1;
use super::system::{HiddenSystem, Quadric, Unknown};
use crate::poly::{Dd, Poly, Scalar};
use num_complex::Complex64;
use std::ops::Neg;

/// The elimination of a [`HiddenSystem`] towards one of its three unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct Elimination {
    /// Index (0..3) of the eliminated-to unknown `t_e`.
    pub e: usize,
    /// Indices of the two other unknowns, `j < k`.
    pub jk: (usize, usize),
    /// The `f64` pieces of the module docs, in fixed-degree arrays.
    pieces: Pieces,
    /// `S = -2 c_jk`.
    s: f64,
    /// The octic `N(t_e)`, ascending coefficients.
    pub octic: Poly,
    /// The same pieces in double-double arithmetic, once [`Elimination::extend`] was called.
    extended: Option<Box<Parts<Dd>>>,
}

/// The quadric of the stored pair `(m, n)` seen with its variables swapped: `(n, m)`.
fn swapped(q: &Quadric) -> Quadric {
    Quadric {
        c: q.c,
        gm: -q.gn,
        gn: -q.gm,
        k: q.k,
        size: q.size,
    }
}

/// The polynomial pieces of the elimination, in any coefficient arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Parts<T> {
    beta_j: Poly<T>,
    d_j: Poly<T>,
    beta_k: Poly<T>,
    d_k: Poly<T>,
    p: Poly<T>,
    q: Poly<T>,
    r: Poly<T>,
    x: Poly<T>,
    y: Poly<T>,
    octic: Poly<T>,
}

/// The quadrics `(e, j)`, `(e, k)`, `(j, k)` (first variable first) and the pair `(j, k)`.
fn oriented(sys: &HiddenSystem, e: usize) -> (Quadric, Quadric, Quadric, (usize, usize)) {
    let [q01, q02, q12] = sys.quadrics;
    match e {
        0 => (q01, q02, q12, (1, 2)),
        1 => (swapped(&q01), q12, q02, (0, 2)),
        _ => (swapped(&q02), swapped(&q12), q01, (0, 1)),
    }
}

/// The formulas of the module docs, evaluated in the arithmetic `T`.
fn parts<T: Scalar>(ej: &Quadric, ek: &Quadric, jk: &Quadric) -> Parts<T> {
    let line = |q: &Quadric| -> (Poly<T>, Poly<T>) {
        // beta = c t_e + g_n ; gamma = t_e^2 + 2 g_m t_e + k ; D = beta^2 - gamma.
        let beta = Poly::<T>::linear(q.gn, q.c);
        let gamma = Poly::<T>::quadratic(q.k, 2.0 * q.gm, 1.0);
        (beta, beta * beta - gamma)
    };
    let (beta_j, d_j) = line(ej);
    let (beta_k, d_k) = line(ek);
    let c = jk.c;
    let p = beta_j * beta_j + d_j + beta_k * beta_k + d_k - (beta_j * beta_k).scale(2.0 * c)
        + beta_j.scale(2.0 * jk.gm)
        - beta_k.scale(2.0 * jk.gn)
        + Poly::constant(jk.k);
    let q = beta_j.scale(2.0) - beta_k.scale(2.0 * c) + Poly::constant(2.0 * jk.gm);
    let r = beta_k.scale(2.0) - beta_j.scale(2.0 * c) - Poly::constant(2.0 * jk.gn);
    let s = -2.0 * c;
    let djdk = d_j * d_k;
    let x = p * p + djdk.scale(s * s) - q * q * d_j - r * r * d_k;
    let y = p.scale(2.0 * s) - (q * r).scale(2.0);
    let octic = x * x - y * y * djdk;
    Parts {
        beta_j,
        d_j,
        beta_k,
        d_k,
        p,
        q,
        r,
        x,
        y,
        octic,
    }
}

/// The `f64` pieces of the elimination in fixed-degree arrays of ascending coefficients
/// (`[f64; n + 1]` for degree `n`): `beta` of degree 1, `D`, `P` of degree 2, `Q`, `R` of
/// degree 1, `X` of degree 4 and `Y` of degree 2.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pieces {
    beta_j: [f64; 2],
    d_j: [f64; 3],
    beta_k: [f64; 2],
    d_k: [f64; 3],
    p: [f64; 3],
    q: [f64; 2],
    r: [f64; 2],
    x: [f64; 5],
    y: [f64; 3],
}

/// Coefficient `i` of a fixed-degree polynomial, `0` above its degree (as in [`Poly`], whose
/// coefficients above the degree are `+0.0`).
#[inline(always)]
fn coef<const A: usize>(a: &[f64; A], i: usize) -> f64 {
    if i < A { a[i] } else { 0.0 }
}

/// `a + b` coefficient-wise up to the larger degree, `c_i = a_i + b_i`: the operations of
/// `Poly + Poly` (a missing coefficient is `+0.0` and is added, which matters for `-0.0`).
#[inline(always)]
fn add<const A: usize, const B: usize, const C: usize>(a: &[f64; A], b: &[f64; B]) -> [f64; C] {
    const { assert!(C == if A > B { A } else { B }) };
    std::array::from_fn(|i| coef(a, i) + coef(b, i))
}

/// `a - b` coefficient-wise up to the larger degree, `c_i = a_i - b_i`: the operations of
/// `Poly - Poly`.
#[inline(always)]
fn sub<const A: usize, const B: usize, const C: usize>(a: &[f64; A], b: &[f64; B]) -> [f64; C] {
    const { assert!(C == if A > B { A } else { B }) };
    std::array::from_fn(|i| coef(a, i) - coef(b, i))
}

/// `s a`, `c_i = a_i s`: the operations of [`Poly::scale`].
#[inline(always)]
fn scale<const A: usize>(a: &[f64; A], s: f64) -> [f64; A] {
    a.map(|v| v * s)
}

/// The product `a b` (degrees adding up), accumulated exactly as `Poly * Poly`:
/// `c_{i+j} <- c_{i+j} + a_i b_j` from `c = 0`, `i` outer and `j` inner, both ascending.
#[inline(always)]
fn mul<const A: usize, const B: usize, const C: usize>(a: &[f64; A], b: &[f64; B]) -> [f64; C] {
    const { assert!(A + B == C + 1) };
    let mut c = [0.0; C];
    for i in 0..A {
        for j in 0..B {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

/// The formulas of [`parts`] in `f64` with the degrees fixed at compile time (the loops have
/// constant lengths and unroll): the same floating-point operations on every coefficient, in
/// the same order, as `parts::<f64>`, so every piece and the octic are bit-identical to it
/// (which the rounding-error bound `OCTIC_GAMMA * Mag` of the octic relies on):
/// `beta = c t_e + g_n`, `D = beta^2 - gamma`,
/// `P = beta_j^2 + D_j + beta_k^2 + D_k - 2 c_jk beta_j beta_k + 2 g_j beta_j - 2 g_k beta_k + k`,
/// `Q = 2 beta_j - 2 c_jk beta_k + 2 g_j`, `R = 2 beta_k - 2 c_jk beta_j - 2 g_k`,
/// `X = P^2 + S^2 D_j D_k - Q^2 D_j - R^2 D_k`, `Y = 2 S P - 2 Q R`, `N = X^2 - Y^2 D_j D_k`
/// (`g_j`, `g_k`, `k`, `c_jk` of the quadric `(j, k)`, `S = -2 c_jk`).
///
/// Why twice: the generic [`parts`] serves the double-double and magnitude arithmetics (the
/// extended octic and its error bound); this fixed-degree copy is the `f64` hot path of every
/// solve, where the generic `Poly` loops over capacity-sized arrays do not unroll. The test
/// `fixed_degree_pieces_are_bit_identical_to_the_generic_ones` pins the two bit for bit.
fn parts_f64(ej: &Quadric, ek: &Quadric, jk: &Quadric) -> (Pieces, [f64; 9]) {
    let line = |q: &Quadric| -> ([f64; 2], [f64; 3]) {
        let beta = [q.gn, q.c];
        let gamma = [q.k, 2.0 * q.gm, 1.0];
        let bb: [f64; 3] = mul(&beta, &beta);
        (beta, sub(&bb, &gamma))
    };
    let (beta_j, d_j) = line(ej);
    let (beta_k, d_k) = line(ek);
    let c = jk.c;
    let bjbj: [f64; 3] = mul(&beta_j, &beta_j);
    let bkbk: [f64; 3] = mul(&beta_k, &beta_k);
    let bjbk: [f64; 3] = mul(&beta_j, &beta_k);
    let p: [f64; 3] = add(&bjbj, &d_j);
    let p: [f64; 3] = add(&p, &bkbk);
    let p: [f64; 3] = add(&p, &d_k);
    let p: [f64; 3] = sub(&p, &scale(&bjbk, 2.0 * c));
    let p: [f64; 3] = add(&p, &scale(&beta_j, 2.0 * jk.gm));
    let p: [f64; 3] = sub(&p, &scale(&beta_k, 2.0 * jk.gn));
    let p: [f64; 3] = add(&p, &[jk.k]);
    let q: [f64; 2] = sub(&scale(&beta_j, 2.0), &scale(&beta_k, 2.0 * c));
    let q: [f64; 2] = add(&q, &[2.0 * jk.gm]);
    let r: [f64; 2] = sub(&scale(&beta_k, 2.0), &scale(&beta_j, 2.0 * c));
    let r: [f64; 2] = sub(&r, &[2.0 * jk.gn]);
    let s = -2.0 * c;
    let djdk: [f64; 5] = mul(&d_j, &d_k);
    let pp: [f64; 5] = mul(&p, &p);
    let qq: [f64; 3] = mul(&q, &q);
    let qqdj: [f64; 5] = mul(&qq, &d_j);
    let rr: [f64; 3] = mul(&r, &r);
    let rrdk: [f64; 5] = mul(&rr, &d_k);
    let x: [f64; 5] = add(&pp, &scale(&djdk, s * s));
    let x: [f64; 5] = sub(&x, &qqdj);
    let x: [f64; 5] = sub(&x, &rrdk);
    let qr: [f64; 3] = mul(&q, &r);
    let y: [f64; 3] = sub(&scale(&p, 2.0 * s), &scale(&qr, 2.0));
    let xx: [f64; 9] = mul(&x, &x);
    let yy: [f64; 5] = mul(&y, &y);
    let yydjdk: [f64; 9] = mul(&yy, &djdk);
    let octic: [f64; 9] = sub(&xx, &yydjdk);
    (
        Pieces {
            beta_j,
            d_j,
            beta_k,
            d_k,
            p,
            q,
            r,
            x,
            y,
        },
        octic,
    )
}

/// `sum_i c_i x^i` from the shared powers `pw[i] = x^i` (`pw[0] = 1`), ascending.
#[inline(always)]
fn eval_real<const A: usize>(c: &[f64; A], pw: &[f64; 5]) -> f64 {
    let mut acc = c[0];
    for i in 1..A {
        acc += c[i] * pw[i];
    }
    acc
}

/// `sum_i c_i z^i` from the shared powers `pw[i] = z^i` (`pw[0] = 1`), ascending; the real and
/// imaginary parts are `sum_i c_i Re z^i` and `sum_i c_i Im z^i` (real coefficients).
#[inline(always)]
fn eval_complex<const A: usize>(c: &[f64; A], pw: &[Complex64; 5]) -> Complex64 {
    const { assert!(A >= 2) };
    let (mut re, mut im) = (c[0] + c[1] * pw[1].re, c[1] * pw[1].im);
    for i in 2..A {
        re += c[i] * pw[i].re;
        im += c[i] * pw[i].im;
    }
    Complex64::new(re, im)
}

impl Pieces {
    /// `[beta_j, beta_k, D_j, D_k, P, Q, R, X, Y]` at a real `x`, each as `sum_i c_i x^i` from
    /// the powers `x, x^2, x^3 = x^2 x, x^4 = x^2 x^2` computed once. Its rounding error is
    /// bounded like Horner's, by a few `eps sum |c_i| |x|^i` per polynomial.
    fn eval_real(&self, x: f64) -> [f64; 9] {
        let x2 = x * x;
        let pw = [1.0, x, x2, x2 * x, x2 * x2];
        [
            eval_real(&self.beta_j, &pw),
            eval_real(&self.beta_k, &pw),
            eval_real(&self.d_j, &pw),
            eval_real(&self.d_k, &pw),
            eval_real(&self.p, &pw),
            eval_real(&self.q, &pw),
            eval_real(&self.r, &pw),
            eval_real(&self.x, &pw),
            eval_real(&self.y, &pw),
        ]
    }

    /// The same values at a complex `z`, from `z^2 = z z`, `z^3 = z^2 z`, `z^4 = z^2 z^2`
    /// (same error bound with `|z|`). Every operation commutes exactly with conjugation.
    fn eval_complex(&self, z: Complex64) -> [Complex64; 9] {
        let z2 = z * z;
        let pw = [Complex64::new(1.0, 0.0), z, z2, z2 * z, z2 * z2];
        [
            eval_complex(&self.beta_j, &pw),
            eval_complex(&self.beta_k, &pw),
            eval_complex(&self.d_j, &pw),
            eval_complex(&self.d_k, &pw),
            eval_complex(&self.p, &pw),
            eval_complex(&self.q, &pw),
            eval_complex(&self.r, &pw),
            eval_complex(&self.x, &pw),
            eval_complex(&self.y, &pw),
        ]
    }
}

/// The rational back-substitution of the module docs from the values
/// `v = [beta_j, beta_k, D_j, D_k, P, Q, R, X, Y]` at a root (`S = -2 c_jk`):
/// `w = -X/Y`, `s_j = -(Q D_j + R w)/(P + S w)`, `s_k = w / s_j`, in the arithmetic of the
/// root (`f64` for a real root). `None` where the formulas are undefined or ill-conditioned:
/// `|Y| <= 1e-10 max(|X|, 1e-30)`, `|P + S w| <= 1e-10 (1 + |P|)`,
/// `|s_j| <= 1e-8 sqrt(1 + |D_j| + |D_k|)`, or a non-finite `s_j` or `s_k` (`|.|` the l1 norm).
#[inline(always)]
fn rational<T: Unknown + Neg<Output = T>>(v: &[T; 9], s: f64) -> Option<(T, T)> {
    let [_, _, dj, dk, p, q, r, x, y] = *v;
    let scale = 1.0 + dj.l1() + dk.l1();
    if y.l1() > 1e-10 * x.l1().max(1e-30) {
        let w = -x / y;
        let den = p + w * s;
        if den.l1() > 1e-10 * (1.0 + p.l1()) {
            let sj = -(q * dj + r * w) / den;
            if sj.l1() > 1e-8 * scale.sqrt() && sj.finite() {
                let sk = w / sj;
                if sk.finite() {
                    return Some((sj, sk));
                }
            }
        }
    }
    None
}

/// The leading (`t_e^8`) coefficient of the octic by the formulas of [`parts`] restricted to
/// top-degree terms (the top coefficient of a product is the product of the top coefficients):
/// `D_2 = c^2 - 1`, `P_2 = b_j^2 + D_j2 + b_k^2 + D_k2 - 2 c_jk b_j b_k`, `Q_1 = 2 b_j - 2 c_jk b_k`,
/// `R_1 = 2 b_k - 2 c_jk b_j`, `X_4 = P_2^2 + S^2 D_j2 D_k2 - Q_1^2 D_j2 - R_1^2 D_k2`,
/// `Y_2 = 2 S P_2 - 2 Q_1 R_1`, `N_8 = X_4^2 - Y_2^2 D_j2 D_k2` (`b = c` of the quadrics `(e, j)`,
/// `(e, k)`). In [`crate::poly::Mag`] arithmetic it is the magnitude that bounds the rounding
/// error of the `f64` leading coefficient, at a fraction of the cost of the whole octic.
fn leading<T: Scalar>(ej: &Quadric, ek: &Quadric, jk: &Quadric) -> T {
    let f = T::from_f64;
    let (bj, bk) = (f(ej.c), f(ek.c));
    let one = f(1.0);
    let (dj, dk) = (bj * bj - one, bk * bk - one);
    let c2 = f(2.0 * jk.c);
    let p = bj * bj + dj + bk * bk + dk - bj * bk * c2;
    let q = bj * f(2.0) - bk * c2;
    let r = bk * f(2.0) - bj * c2;
    let s = f(-2.0 * jk.c);
    let djdk = dj * dk;
    let x = p * p + djdk * (s * s) - q * q * dj - r * r * dk;
    let y = p * (s * f(2.0)) - q * r * f(2.0);
    x * x - y * y * djdk
}

impl Elimination {
    /// The leading coefficient of the octic in the arithmetic `T`, by the formulas of the
    /// module docs restricted to top-degree terms (the top coefficient of a product is the
    /// product of the top coefficients): `D_2 = c^2 - 1`,
    /// `P_2 = b_j^2 + D_j2 + b_k^2 + D_k2 - 2 c_jk b_j b_k`, ..., `N_8 = X_4^2 - Y_2^2 D_j2 D_k2`.
    /// In [`crate::poly::Mag`] it bounds the rounding error of `octic.c[8]` (times `gamma`), at
    /// a fraction of the cost of the whole octic.
    pub fn leading_in<T: Scalar>(&self, sys: &HiddenSystem) -> T {
        let (ej, ek, jk, _) = oriented(sys, self.e);
        leading::<T>(&ej, &ek, &jk)
    }

    /// Builds the elimination towards `t_e` (`e` in 0..3), in `f64`.
    pub fn new(sys: &HiddenSystem, e: usize) -> Self {
        let (ej, ek, jk, pair) = oriented(sys, e);
        let (pieces, octic) = parts_f64(&ej, &ek, &jk);
        Self {
            e,
            jk: pair,
            pieces,
            s: -2.0 * jk.c,
            octic: Poly { c: octic, deg: 8 },
            extended: None,
        }
    }

    /// Recomputes every piece in double-double arithmetic: the octic's coefficients are then
    /// replaced by their double-double values rounded to `f64` (free of the cancellation of the
    /// `f64` computation), and back-substitution evaluates the pieces in complex double-double.
    pub fn extend(&mut self, sys: &HiddenSystem) {
        let (ej, ek, jk, _) = oriented(sys, self.e);
        let p = parts::<Dd>(&ej, &ek, &jk);
        self.octic = p.octic.to_f64();
        self.extended = Some(Box::new(p));
    }

    /// Refines a root of the octic by Newton steps `z <- z - N(z)/N'(z)` with `N` evaluated in
    /// complex double-double arithmetic (after [`Elimination::extend`]; unchanged otherwise).
    /// The `f64` companion roots of clustered octics are off by far more than their conditioning
    /// warrants, because the monomial evaluation in `f64` is noisy there; in double-double it
    /// is not, and a few steps bring each root to `f64` accuracy.
    pub fn refine_root(&self, z: Complex64) -> Complex64 {
        let Some(e) = &self.extended else {
            return z;
        };
        let mut z = z;
        for _ in 0..4 {
            let (p, d) = e.octic.eval_with_derivative_dd(z);
            let step = p / d;
            if !step.is_finite() {
                break;
            }
            z -= step;
            if l1(step) <= 4.0 * f64::EPSILON * l1(z) {
                break;
            }
        }
        z
    }

    /// Whether [`Elimination::extend`] was called.
    pub fn is_extended(&self) -> bool {
        self.extended.is_some()
    }

    /// The octic of the same elimination computed in the arithmetic `T`: [`crate::poly::Dd`] for
    /// coefficients free of cancellation, [`crate::poly::Mag`] for the magnitudes that bound the
    /// rounding error of the `f64` coefficients.
    pub fn octic_in<T: Scalar>(&self, sys: &HiddenSystem) -> Poly<T> {
        let (ej, ek, jk, _) = oriented(sys, self.e);
        parts::<T>(&ej, &ek, &jk).octic
    }

    /// Rational back-substitution from a root `t_e` of the octic to all three unknowns, in the
    /// system's order `[t_0, t_1, t_2]`. Where the rational formulas are undefined (`Y = 0` or
    /// `P + S w = 0`, e.g. `Q = R = 0`), the sign pair `(+-sqrt D_j, +-sqrt D_k)` that best
    /// satisfies the `(j, k)` quadric is taken instead; Newton polishing follows in every case.
    /// The nine pieces are evaluated from shared powers of `t_e` (in real arithmetic, as is the
    /// rational formula, when `t_e` is real), or by complex double-double Horner after
    /// [`Elimination::extend`].
    #[cfg(test)]
    pub fn back_substitute(&self, te: Complex64) -> [Complex64; 3] {
        let mut t = [Complex64::new(0.0, 0.0); 3];
        self.back_substitute_into(te, &mut t);
        t
    }

    /// [`Elimination::back_substitute`] written to `t` (no temporary for the caller to copy:
    /// copying a just-returned array costs store-forwarding stalls).
    pub fn back_substitute_into(&self, te: Complex64, t: &mut [Complex64; 3]) {
        let (v, sj_sk) = match &self.extended {
            Some(e) => {
                let v = [
                    &e.beta_j, &e.beta_k, &e.d_j, &e.d_k, &e.p, &e.q, &e.r, &e.x, &e.y,
                ]
                .map(|poly| poly.eval_complex_dd(te));
                (v, rational(&v, self.s))
            }
            None if te.im == 0.0 => {
                // A real root: real arithmetic, unless the fallback (complex square roots of
                // `D_j`, `D_k`) is needed.
                let v = self.pieces.eval_real(te.re);
                if let Some((sj, sk)) = rational(&v, self.s) {
                    let real = |t: f64| Complex64::new(t, 0.0);
                    self.assemble(t, te, real(v[0] + sj), real(v[1] + sk));
                    return;
                }
                (v.map(|v| Complex64::new(v, 0.0)), None)
            }
            None => {
                let v = self.pieces.eval_complex(te);
                (v, rational(&v, self.s))
            }
        };
        let [bj, bk, dj, dk, p, q, r, _, _] = v;
        let (sj, sk) = sj_sk.unwrap_or_else(|| {
            let rj = dj.sqrt();
            let rk = dk.sqrt();
            let mut best = (rj, rk);
            let mut best_val = f64::INFINITY;
            for a in [rj, -rj] {
                for b in [rk, -rk] {
                    let v = l1(p + q * a + r * b + a * b * self.s);
                    if v < best_val {
                        best_val = v;
                        best = (a, b);
                    }
                }
            }
            best
        });
        self.assemble(t, te, bj + sj, bk + sk);
    }

    /// `t = [t_0, t_1, t_2]` from `t_e`, `t_j`, `t_k`.
    #[inline(always)]
    fn assemble(&self, t: &mut [Complex64; 3], te: Complex64, tj: Complex64, tk: Complex64) {
        t[self.e] = te;
        t[self.jk.0] = tj;
        t[self.jk.1] = tk;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::inverse;
    use crate::testutil::{Lcg, RandomPose};
    use crate::{LegTriple, Pose, Robot};

    #[test]
    fn leading_coefficient_matches_the_whole_octic() {
        use crate::poly::Mag;
        let robot = Robot::deltalab();
        let mut g = Lcg(11);
        for case in 0..200 {
            let pose = g.pose_within(0.1, (0.25, 0.45), 0.35, 0.5);
            let legs = LegTriple::from_one_based([1 + case % 2, 3, 4 + case % 3]).unwrap();
            let state = inverse(&robot, &pose).unwrap();
            let sys =
                HiddenSystem::new(&robot, legs, &legs.0.map(|i| state.directions[i])).unwrap();
            for e in 0..3 {
                let el = Elimination::new(&sys, e);
                let (lead, full) = (el.leading_in::<f64>(&sys), el.octic.c[8]);
                let mag = el.octic_in::<Mag>(&sys).c[8].0;
                assert!(
                    (lead - full).abs() <= 1e-13 * mag,
                    "case {case} e={e}: {lead} vs {full}"
                );
                let lead_mag = el.leading_in::<Mag>(&sys).0;
                assert!((lead_mag - mag).abs() <= 1e-14 * mag, "{lead_mag} vs {mag}");
            }
        }
    }

    /// Bit patterns of a generic piece, checked to have the fixed degree.
    fn bits(p: &Poly, deg: usize) -> Vec<u64> {
        assert_eq!(p.deg, deg);
        p.c.iter().map(|v| v.to_bits()).collect()
    }

    /// Bit patterns of a fixed-degree piece, padded with `+0.0` like a [`Poly`].
    fn fixed_bits<const A: usize>(a: &[f64; A]) -> Vec<u64> {
        (0..9).map(|i| coef(a, i).to_bits()).collect()
    }

    /// Asserts that [`parts_f64`] and `parts::<f64>` agree bit for bit on every piece.
    fn assert_bit_identical(sys: &HiddenSystem, what: &str) {
        for e in 0..3 {
            let (ej, ek, jk, _) = oriented(sys, e);
            let g = parts::<f64>(&ej, &ek, &jk);
            let el = Elimination::new(sys, e);
            let f = &el.pieces;
            let pairs = [
                ("beta_j", bits(&g.beta_j, 1), fixed_bits(&f.beta_j)),
                ("d_j", bits(&g.d_j, 2), fixed_bits(&f.d_j)),
                ("beta_k", bits(&g.beta_k, 1), fixed_bits(&f.beta_k)),
                ("d_k", bits(&g.d_k, 2), fixed_bits(&f.d_k)),
                ("p", bits(&g.p, 2), fixed_bits(&f.p)),
                ("q", bits(&g.q, 1), fixed_bits(&f.q)),
                ("r", bits(&g.r, 1), fixed_bits(&f.r)),
                ("x", bits(&g.x, 4), fixed_bits(&f.x)),
                ("y", bits(&g.y, 2), fixed_bits(&f.y)),
                ("octic", bits(&g.octic, 8), bits(&el.octic, 8)),
            ];
            for (name, generic, fixed) in pairs {
                assert_eq!(generic, fixed, "{what} e={e}: {name}");
            }
            assert_eq!(el.octic, el.octic_in::<f64>(sys), "{what} e={e}");
        }
    }

    #[test]
    fn fixed_degree_pieces_are_bit_identical_to_the_generic_ones() {
        use crate::robot::SymmetricParams;
        let mut g = Lcg(2024);
        let mut checked = 0;
        for case in 0..400 {
            // A random symmetric robot, pose and leg triple.
            let params = SymmetricParams {
                base_radius: g.range(0.1, 2.0),
                platform_radius: g.range(0.05, 1.5),
                base_half_angle_deg: g.range(0.5, 25.0),
                platform_half_angle_deg: g.range(0.5, 25.0),
            };
            let Ok(robot) = Robot::symmetric(&params, None) else {
                continue;
            };
            let scale = robot.scale();
            let pose = g.pose_within(0.3 * scale, (0.4 * scale, 2.0 * scale), 0.5, 1.0);
            let mut legs = [0i64; 3];
            legs[0] = 1 + (g.next_f64() * 6.0) as i64;
            legs[1] = 1 + (legs[0] + (g.next_f64() * 5.0) as i64) % 6;
            legs[2] = (1..=6).find(|l| !legs[..2].contains(l)).unwrap();
            let Ok(legs) = LegTriple::from_one_based(legs) else {
                continue;
            };
            let Ok(state) = inverse(&robot, &pose) else {
                continue;
            };
            let Ok(mut sys) = HiddenSystem::new(&robot, legs, &legs.0.map(|i| state.directions[i]))
            else {
                continue;
            };
            assert_bit_identical(&sys, &format!("case {case}"));
            checked += 1;
            // The same system with random quadric coefficients, some of them exactly
            // 0, +-1 or -0.0 (signed zeros and exact cancellations must agree too).
            for m in 0..3 {
                let mut pick = |v: f64| match (g.next_f64() * 10.0) as u32 {
                    0 => 0.0,
                    1 => -0.0,
                    2 => 1.0,
                    3 => -1.0,
                    _ => v,
                };
                let q = &mut sys.quadrics[m];
                let v = [q.c, q.gm, q.gn, q.k];
                q.c = pick(v[0]);
                q.gm = pick(v[1]);
                q.gn = pick(v[2]);
                q.k = pick(v[3]);
            }
            assert_bit_identical(&sys, &format!("case {case} (perturbed)"));
        }
        assert!(checked > 300, "only {checked} instances");
    }

    #[test]
    fn shared_power_evaluation_matches_horner() {
        let robot = Robot::deltalab();
        let mut g = Lcg(77);
        for case in 0..200 {
            let pose = g.pose();
            let legs = LegTriple::from_one_based([1 + case % 3, 4, 5 + case % 2]).unwrap();
            let state = inverse(&robot, &pose).unwrap();
            let sys =
                HiddenSystem::new(&robot, legs, &legs.0.map(|i| state.directions[i])).unwrap();
            for e in 0..3 {
                let el = Elimination::new(&sys, e);
                let (ej, ek, jk, _) = oriented(&sys, e);
                let gp = parts::<f64>(&ej, &ek, &jk);
                let generic = [
                    gp.beta_j, gp.beta_k, gp.d_j, gp.d_k, gp.p, gp.q, gp.r, gp.x, gp.y,
                ];
                for z in [
                    Complex64::new(g.range(-3.0, 3.0), 0.0),
                    Complex64::new(g.range(-3.0, 3.0), g.range(-3.0, 3.0)),
                ] {
                    let got = if z.im == 0.0 {
                        el.pieces.eval_real(z.re).map(|v| Complex64::new(v, 0.0))
                    } else {
                        el.pieces.eval_complex(z)
                    };
                    for (poly, v) in generic.iter().zip(got) {
                        let horner = if z.im == 0.0 {
                            Complex64::new(poly.eval(z.re), 0.0)
                        } else {
                            poly.eval_complex(z)
                        };
                        // Both within a few eps of sum |c_i| |z|^i.
                        let mag: f64 = poly
                            .coeffs()
                            .iter()
                            .rev()
                            .fold(0.0, |acc, c| acc * z.norm() + c.abs());
                        assert!(
                            l1(v - horner) <= 16.0 * f64::EPSILON * mag,
                            "case {case} e={e} z={z}: {v} vs {horner}"
                        );
                        assert_eq!(v.im == 0.0, z.im == 0.0);
                    }
                    let conj = el.pieces.eval_complex(z.conj());
                    for (a, b) in got.iter().zip(conj) {
                        assert_eq!(a.conj(), b, "conjugation");
                    }
                }
            }
        }
    }

    /// The textbook back-substitution, the reference for the shared-powers one: each piece by
    /// Horner's rule on the generic `f64` pieces, the rational formula in complex arithmetic.
    fn horner_back_substitute(
        sys: &HiddenSystem,
        el: &Elimination,
        te: Complex64,
    ) -> [Complex64; 3] {
        let (ej, ek, jk, _) = oriented(sys, el.e);
        let g = parts::<f64>(&ej, &ek, &jk);
        let v = [g.beta_j, g.beta_k, g.d_j, g.d_k, g.p, g.q, g.r, g.x, g.y].map(|poly| {
            if te.im == 0.0 {
                Complex64::new(poly.eval(te.re), 0.0)
            } else {
                poly.eval_complex(te)
            }
        });
        let (sj, sk) = rational(&v, el.s).expect("a well-defined instance");
        let mut t = [Complex64::new(0.0, 0.0); 3];
        el.assemble(&mut t, te, v[0] + sj, v[1] + sk);
        t
    }

    #[test]
    fn back_substitution_agrees_with_horner_at_every_root() {
        let robot = Robot::deltalab();
        let mut g = Lcg(99);
        let (mut worst, mut reals, mut complexes) = (0.0f64, 0, 0);
        for case in 0..300 {
            let pose = g.pose();
            let legs =
                LegTriple::from_one_based([1 + case % 2, 3 + case % 2, 5 + case % 2]).unwrap();
            let state = inverse(&robot, &pose).unwrap();
            let sys =
                HiddenSystem::new(&robot, legs, &legs.0.map(|i| state.directions[i])).unwrap();
            for e in 0..3 {
                let el = Elimination::new(&sys, e);
                let mut roots = [Complex64::new(0.0, 0.0); 8];
                let n = crate::roots::companion::roots_into(el.octic.coeffs(), &mut roots).unwrap();
                for &z in &roots[..n] {
                    let t = el.back_substitute(z);
                    let want = horner_back_substitute(&sys, &el, z);
                    let size = 1.0 + want.iter().fold(0.0f64, |m, v| m.max(l1(*v)));
                    let diff = (0..3).fold(0.0f64, |m, i| m.max(l1(t[i] - want[i])));
                    worst = worst.max(diff / size);
                    assert!(
                        diff <= 1e-9 * size,
                        "case {case} e={e} z={z}: {t:?} vs {want:?}"
                    );
                    if z.im == 0.0 {
                        assert!(
                            t.iter().all(|v| v.im == 0.0),
                            "a real root gives real unknowns"
                        );
                        reals += 1;
                    } else {
                        complexes += 1;
                    }
                    // The conjugate root gives the conjugate unknowns, exactly.
                    assert_eq!(el.back_substitute(z.conj()), t.map(|v| v.conj()));
                }
            }
        }
        assert!(
            reals > 500 && complexes > 500,
            "{reals} real, {complexes} complex roots"
        );
        // Measured: 4.1e-12 over 1,902 real and 5,298 complex roots (before any polishing).
        assert!(worst <= 1e-9, "worst relative difference {worst:e}");
    }

    #[test]
    fn octic_vanishes_at_the_true_pose_for_every_elimination() {
        let robot = Robot::deltalab();
        let pose = Pose::try_from_parts([0.03, -0.02, 0.33], [0.98, 0.1, -0.1, 0.1]).unwrap();
        let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
        let state = inverse(&robot, &pose).unwrap();
        let dirs = legs.0.map(|i| state.directions[i]);
        let sys = HiddenSystem::new(&robot, legs, &dirs).unwrap();
        let t_true = legs.0.map(|i| state.lengths[i] / robot.scale());
        for e in 0..3 {
            let el = Elimination::new(&sys, e);
            assert_eq!(el.octic.deg, 8);
            let v = el.octic.eval(t_true[e]);
            assert!(v.abs() < 1e-12 * el.octic.max_abs(), "e={e} N={v}");
            let t = el.back_substitute(Complex64::new(t_true[e], 0.0));
            for m in 0..3 {
                assert!(
                    (t[m].re - t_true[m]).abs() < 1e-9,
                    "e={e} m={m} {t:?} {t_true:?}"
                );
            }
        }
    }
}
