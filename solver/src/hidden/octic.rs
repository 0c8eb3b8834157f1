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
use super::system::{HiddenSystem, Quadric};
use crate::poly::{Dd, Poly, Scalar};
use num_complex::Complex64;

/// The elimination of a [`HiddenSystem`] towards one of its three unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct Elimination {
    /// Index (0..3) of the eliminated-to unknown `t_e`.
    pub e: usize,
    /// Indices of the two other unknowns, `j < k`.
    pub jk: (usize, usize),
    beta_j: Poly,
    d_j: Poly,
    beta_k: Poly,
    d_k: Poly,
    p: Poly,
    q: Poly,
    r: Poly,
    s: f64,
    x: Poly,
    y: Poly,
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
        let p = parts::<f64>(&ej, &ek, &jk);
        Self {
            e,
            jk: pair,
            beta_j: p.beta_j,
            d_j: p.d_j,
            beta_k: p.beta_k,
            d_k: p.d_k,
            p: p.p,
            q: p.q,
            r: p.r,
            s: -2.0 * jk.c,
            x: p.x,
            y: p.y,
            octic: p.octic,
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
    pub fn back_substitute(&self, te: Complex64) -> [Complex64; 3] {
        let [bj, bk, dj, dk, p, q, r, x, y] = match &self.extended {
            Some(e) => [
                &e.beta_j, &e.beta_k, &e.d_j, &e.d_k, &e.p, &e.q, &e.r, &e.x, &e.y,
            ]
            .map(|poly| poly.eval_complex_dd(te)),
            None => [
                &self.beta_j,
                &self.beta_k,
                &self.d_j,
                &self.d_k,
                &self.p,
                &self.q,
                &self.r,
                &self.x,
                &self.y,
            ]
            .map(|poly| {
                if te.im == 0.0 {
                    Complex64::new(poly.eval(te.re), 0.0)
                } else {
                    poly.eval_complex(te)
                }
            }),
        };
        let scale = 1.0 + l1(dj) + l1(dk);
        let mut sj_sk = None;
        if l1(y) > 1e-10 * l1(x).max(1e-30) {
            let w = -x / y;
            let den = p + w * self.s;
            if l1(den) > 1e-10 * (1.0 + l1(p)) {
                let sj = -(q * dj + r * w) / den;
                if l1(sj) > 1e-8 * scale.sqrt() && sj.is_finite() {
                    let sk = w / sj;
                    if sk.is_finite() {
                        sj_sk = Some((sj, sk));
                    }
                }
            }
        }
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
        let mut t = [Complex64::new(0.0, 0.0); 3];
        t[self.e] = te;
        t[self.jk.0] = bj + sj;
        t[self.jk.1] = bk + sk;
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::inverse;
    use crate::{LegTriple, Pose, Robot};

    #[test]
    fn leading_coefficient_matches_the_whole_octic() {
        use crate::poly::Mag;
        let robot = Robot::deltalab();
        let mut g = crate::testutil::Lcg(11);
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
