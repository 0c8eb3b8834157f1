//! The parameter homotopy between two GS forward problems (complex leg data), with the gamma
//! trick.
//!
//! A problem is given by its leg parameters `(a_n, b_n, c_n)` ([`LegParams`], complex). Along
//! the path the parameters move on the complex line through the start `q0` and the target `q1`:
//! `q(s) = (1 - lambda(s)) q0 + lambda(s) q1` with
//! `lambda(s) = s / (s + gamma (1 - s))`, `s` in `[0, 1]`. For a random complex `gamma` the curve
//! `lambda([0, 1))` misses the finitely many points of that line where two solutions meet or a
//! solution leaves for infinity, so the solution paths are smooth and disjoint for `s < 1`
//! (Morgan and Sommese's coefficient-parameter continuation). `gamma = 1` gives the straight
//! segment (used between two random complex problems in the monodromy loops).
//!
//! The leg quadrics are evaluated by quaternion products with the interpolated points
//! `a(lambda)`, `b(lambda)` (`K e = 4 (e b - a e)`, `S e = 2 a (e b)`), which is cheaper than
//! forming the matrices `K`, `S` of [`super::study`].

use super::quat::{conj, dot4, mul_pure, pure_mul};
use super::study::{C, DIM, LegQuadric, Mat8, StudySystem, Vec8, ZERO, split};

/// The parameters of one leg of a (possibly complex) problem: base point `a`, platform point
/// `b` and `c = a.a + b.b - l^2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegParams {
    /// Base point.
    pub a: [C; 3],
    /// Platform point.
    pub b: [C; 3],
    /// `a.a + b.b - l^2`.
    pub c: C,
}

impl LegParams {
    /// The leg quadric of these parameters.
    pub fn quadric(&self) -> LegQuadric<C> {
        LegQuadric::new(&self.a, &self.b, self.c, ZERO)
    }
}

/// The leg parameters of a whole problem.
pub type Params = [LegParams; 6];

/// The system of a problem in the chart `h.e = 1`.
pub fn system_of(params: &Params, chart: &[C; 4]) -> StudySystem {
    StudySystem {
        chart: *chart,
        legs: params.map(|p| p.quadric()),
    }
}

/// One leg's coefficients along the path.
#[derive(Debug, Clone, Copy)]
struct LegPath {
    a0: [C; 3],
    da: [C; 3],
    b0: [C; 3],
    db: [C; 3],
    c0: C,
    dc: C,
}

impl LegPath {
    fn new(p0: &LegParams, p1: &LegParams) -> Self {
        Self {
            a0: p0.a,
            da: core::array::from_fn(|i| p1.a[i] - p0.a[i]),
            b0: p0.b,
            db: core::array::from_fn(|i| p1.b[i] - p0.b[i]),
            c0: p0.c,
            dc: p1.c - p0.c,
        }
    }
}

/// The homotopy `H(x, s) = F(x; q(s))` between two problems in a fixed chart.
#[derive(Debug, Clone, Copy)]
pub struct Homotopy {
    legs: [LegPath; 6],
    gamma: C,
}

/// `H`, `H_x` and `H_s` at one point.
#[derive(Debug, Clone, Copy)]
pub struct HomotopyValue {
    /// `H(x, s)`.
    pub h: Vec8,
    /// `dH/dx`.
    pub hx: Mat8,
    /// `dH/ds`.
    pub hs: Vec8,
}

impl Homotopy {
    /// The homotopy from `start` (at `s = 0`) to `target` (at `s = 1`). The affine chart is
    /// chosen per evaluation (the tracker moves it along the path).
    pub fn new(start: &Params, target: &Params, gamma: C) -> Self {
        Self {
            legs: core::array::from_fn(|n| LegPath::new(&start[n], &target[n])),
            gamma,
        }
    }

    /// `lambda(s) = s / (s + gamma (1 - s))` and `dlambda/ds = gamma / (s + gamma (1 - s))^2`.
    pub fn lambda(&self, s: f64) -> (C, C) {
        let d = self.gamma * (1.0 - s) + s;
        let inv = d.inv();
        (inv * s, self.gamma * inv * inv)
    }

    /// The value of leg `n` at `lambda` and, with `want_derivatives`, its gradients in `e`
    /// and `g` and its `lambda`-derivative, by quaternion products with the interpolated pure
    /// quaternions `a`, `b` (linear in `lambda`, derivatives `da`, `db`).
    ///
    /// With the adjoint rules `u.(v w) = (conj(v) u).w = (u conj(w)).v` and the quantities
    /// shared by all legs `P = conj(e) g`, `Q = g conj(e)`:
    /// `g^T K e = 4 (vec P.b - vec Q.a)`, `e^T S e = -2 (a e).(e b)`, `K e = 4 (e b - a e)`,
    /// `S e = 2 a (e b)`, `K^T g = 4 (a g - g b)`, and
    /// `d/dlambda (g^T K e + e^T S e) = 4 (vec P.db - vec Q.da) - 2 (B'.da + A'.db)` with
    /// `B' = e b conj(e)`, `A' = conj(e) a e`.
    #[inline]
    fn leg(&self, n: usize, l: C, sh: &Shared, want_derivatives: bool) -> LegValue {
        let p = &self.legs[n];
        let (e, g) = (&sh.e, &sh.g);
        let a: [C; 3] = core::array::from_fn(|i| p.a0[i] + p.da[i] * l);
        let b: [C; 3] = core::array::from_fn(|i| p.b0[i] + p.db[i] * l);
        let c = p.c0 + p.dc * l;
        let eb = mul_pure(e, &b);
        let ae = pure_mul(&a, e);
        let gke = (dot3(&sh.p, &b) - dot3(&sh.q, &a)) * 4.0;
        let ese = dot4(&ae, &eb) * -2.0;
        let value = c * sh.ee + sh.gg * 4.0 + gke + ese;
        if !want_derivatives {
            return LegValue {
                value,
                de: [ZERO; 4],
                dg: [ZERO; 4],
                dl: ZERO,
            };
        }
        let aeb = pure_mul(&a, &eb);
        let ag = pure_mul(&a, g);
        let gb = mul_pure(g, &b);
        let de = core::array::from_fn(|i| (c * e[i] + aeb[i] * 2.0) * 2.0 + (ag[i] - gb[i]) * 4.0);
        let dg = core::array::from_fn(|i| g[i] * 8.0 + (eb[i] - ae[i]) * 4.0);
        let bp = vec_mul(&eb, &sh.ec);
        let ap = vec_mul(&sh.ec, &ae);
        let dl = p.dc * sh.ee + (dot3(&sh.p, &p.db) - dot3(&sh.q, &p.da)) * 4.0
            - (dot3(&bp, &p.da) + dot3(&ap, &p.db)) * 2.0;
        LegValue { value, de, dg, dl }
    }

    /// `H(x, s)` in the chart `h.e = 1`.
    pub fn residual(&self, x: &Vec8, s: f64, chart: &[C; 4]) -> Vec8 {
        let (l, _) = self.lambda(s);
        let (e, g) = split(x);
        let mut h = [ZERO; DIM];
        h[0] = dot4(chart, &e) - 1.0;
        h[1] = dot4(&e, &g);
        let sh = Shared::new(e, g);
        for n in 0..6 {
            h[2 + n] = self.leg(n, l, &sh, false).value;
        }
        h
    }

    /// `H`, `H_x` and `H_s` at `(x, s)` in the chart `h.e = 1`: `H_s = (dF/dlambda) dlambda/ds`.
    pub fn eval(&self, x: &Vec8, s: f64, chart: &[C; 4]) -> HomotopyValue {
        let (l, dl) = self.lambda(s);
        let (e, g) = split(x);
        let mut h = [ZERO; DIM];
        let mut hx = [[ZERO; DIM]; DIM];
        let mut hs = [ZERO; DIM];
        h[0] = dot4(chart, &e) - 1.0;
        h[1] = dot4(&e, &g);
        hx[0][..4].copy_from_slice(chart);
        hx[1][..4].copy_from_slice(&g);
        hx[1][4..].copy_from_slice(&e);
        let sh = Shared::new(e, g);
        for n in 0..6 {
            let v = self.leg(n, l, &sh, true);
            h[2 + n] = v.value;
            hx[2 + n][..4].copy_from_slice(&v.de);
            hx[2 + n][4..].copy_from_slice(&v.dg);
            hs[2 + n] = v.dl * dl;
        }
        HomotopyValue { h, hx, hs }
    }
}

/// The quantities all legs share at one point: `e`, `g`, `conj(e)`, `e.e`, `g.g` and the vector
/// parts of `P = conj(e) g` and `Q = g conj(e)`.
struct Shared {
    e: [C; 4],
    g: [C; 4],
    ec: [C; 4],
    ee: C,
    gg: C,
    p: [C; 3],
    q: [C; 3],
}

impl Shared {
    #[inline]
    fn new(e: [C; 4], g: [C; 4]) -> Self {
        let ec = conj(&e);
        Self {
            ee: dot4(&e, &e),
            gg: dot4(&g, &g),
            p: vec_mul(&ec, &g),
            q: vec_mul(&g, &ec),
            e,
            g,
            ec,
        }
    }
}

fn dot3(x: &[C; 3], y: &[C; 3]) -> C {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
}

/// The vector part of the quaternion product `x y`.
#[inline(always)]
fn vec_mul(x: &[C; 4], y: &[C; 4]) -> [C; 3] {
    [
        x[0] * y[1] + x[1] * y[0] + x[2] * y[3] - x[3] * y[2],
        x[0] * y[2] - x[1] * y[3] + x[2] * y[0] + x[3] * y[1],
        x[0] * y[3] + x[1] * y[2] - x[2] * y[1] + x[3] * y[0],
    ]
}

/// One leg's value, gradients and `lambda`-derivative.
struct LegValue {
    value: C,
    de: [C; 4],
    dg: [C; 4],
    dl: C,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(seed: f64) -> Params {
        core::array::from_fn(|n| {
            let t = seed + n as f64;
            LegParams {
                a: [0.3 * t.sin(), 0.2 * t.cos(), 0.1 * (2.0 * t).sin()]
                    .map(|v| C::new(v, 0.1 * v)),
                b: [0.1 * t.cos(), -0.25 * t.sin(), 0.05].map(|v| C::new(v, -0.2 * v)),
                c: C::new(0.1 * t, 0.05),
            }
        })
    }

    #[test]
    fn ends_are_the_two_problems_and_hs_matches_differences() {
        let p0 = params(0.3);
        let p1 = params(1.7);
        let chart = [
            C::new(0.5, 0.1),
            C::new(0.2, -0.3),
            C::new(-0.1, 0.2),
            C::new(0.3, 0.0),
        ];
        let hom = Homotopy::new(&p0, &p1, C::new(0.6, 0.8));
        let x: Vec8 = core::array::from_fn(|k| C::new(0.2 * k as f64 - 0.5, 0.1 - 0.03 * k as f64));
        let f0 = system_of(&p0, &chart).eval(&x);
        let f1 = system_of(&p1, &chart).eval(&x);
        let h0 = hom.eval(&x, 0.0, &chart).h;
        let h1 = hom.eval(&x, 1.0, &chart).h;
        for i in 0..8 {
            assert!((f0[i] - h0[i]).norm() < 1e-14);
            assert!((f1[i] - h1[i]).norm() < 1e-14);
        }
        let s = 0.37;
        let d = 1e-7;
        let v = hom.eval(&x, s, &chart);
        let vp = hom.eval(&x, s + d, &chart);
        for i in 0..8 {
            let fd = (vp.h[i] - v.h[i]) / d;
            assert!(
                (fd - v.hs[i]).norm() < 1e-5 * (1.0 + v.hs[i].norm()),
                "H_s[{i}]"
            );
        }
        // The Jacobian matches finite differences; the residual is H.
        let r = hom.residual(&x, s, &chart);
        for k in 0..8 {
            let mut xp = x;
            xp[k] += C::new(d, 0.0);
            let hp = hom.residual(&xp, s, &chart);
            for i in 0..8 {
                assert!((r[i] - v.h[i]).norm() < 1e-15);
                let fd = (hp[i] - v.h[i]) / d;
                assert!(
                    (fd - v.hx[i][k]).norm() < 1e-5 * (1.0 + fd.norm()),
                    "H_x[{i}][{k}]"
                );
            }
        }
    }
}
