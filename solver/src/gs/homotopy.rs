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
//! Because `K` is linear and `S` bilinear in `(a, b)`, the coefficients along the path are
//! `K(lambda) = (1 - lambda) K0 + lambda K1` and
//! `S(lambda) = (1 - lambda)^2 S00 + lambda (1 - lambda) S01 + lambda^2 S11`
//! with `S01 = 2 (L(a0) R(b1) + L(a1) R(b0))`: exact at both ends.

use super::quat::{Mat4, dot4, left_pure, mat_mul, right_pure};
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
    c: [C; 2],
    k: [Mat4<C>; 2],
    s: [Mat4<C>; 3],
}

impl LegPath {
    fn new(p0: &LegParams, p1: &LegParams) -> Self {
        let q0 = p0.quadric();
        let q1 = p1.quadric();
        let cross = {
            let x = mat_mul(&left_pure(&p0.a, ZERO), &right_pure(&p1.b, ZERO));
            let y = mat_mul(&left_pure(&p1.a, ZERO), &right_pure(&p0.b, ZERO));
            core::array::from_fn(|i| core::array::from_fn(|k| (x[i][k] + y[i][k]) * 2.0))
        };
        Self {
            c: [q0.c, q1.c],
            k: [q0.k, q1.k],
            s: [q0.s, cross, q1.s],
        }
    }
}

/// The homotopy `H(x, s) = F(x; q(s))` between two problems in a fixed chart.
#[derive(Debug, Clone, Copy)]
pub struct Homotopy {
    legs: [LegPath; 6],
    chart: [C; 4],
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
    /// The homotopy from `start` (at `s = 0`) to `target` (at `s = 1`) in the chart `h.e = 1`.
    pub fn new(start: &Params, target: &Params, chart: [C; 4], gamma: C) -> Self {
        Self {
            legs: core::array::from_fn(|n| LegPath::new(&start[n], &target[n])),
            chart,
            gamma,
        }
    }

    /// The chart `h`.
    pub fn chart(&self) -> [C; 4] {
        self.chart
    }

    /// `lambda(s) = s / (s + gamma (1 - s))` and `dlambda/ds = gamma / (s + gamma (1 - s))^2`.
    pub fn lambda(&self, s: f64) -> (C, C) {
        let d = self.gamma * (1.0 - s) + s;
        let inv = d.inv();
        (inv * s, self.gamma * inv * inv)
    }

    /// The leg coefficients at `lambda` and their `lambda`-derivatives.
    fn coefficients(&self, n: usize, l: C) -> (LegQuadric<C>, LegQuadric<C>) {
        let p = &self.legs[n];
        let m = C::new(1.0, 0.0) - l;
        let (w0, w1, w2) = (m * m, m * l, l * l);
        let (d0, d1, d2) = (m * -2.0, m - l, l * 2.0);
        let mut q = LegQuadric {
            c: p.c[0] * m + p.c[1] * l,
            k: [[ZERO; 4]; 4],
            s: [[ZERO; 4]; 4],
        };
        let mut dq = LegQuadric {
            c: p.c[1] - p.c[0],
            k: [[ZERO; 4]; 4],
            s: [[ZERO; 4]; 4],
        };
        for i in 0..4 {
            for k in 0..4 {
                q.k[i][k] = p.k[0][i][k] * m + p.k[1][i][k] * l;
                dq.k[i][k] = p.k[1][i][k] - p.k[0][i][k];
                q.s[i][k] = p.s[0][i][k] * w0 + p.s[1][i][k] * w1 + p.s[2][i][k] * w2;
                dq.s[i][k] = p.s[0][i][k] * d0 + p.s[1][i][k] * d1 + p.s[2][i][k] * d2;
            }
        }
        (q, dq)
    }

    /// The system at `s` (for Newton's method at a fixed parameter).
    pub fn system_at(&self, s: f64) -> StudySystem {
        let (l, _) = self.lambda(s);
        StudySystem {
            chart: self.chart,
            legs: core::array::from_fn(|n| self.coefficients(n, l).0),
        }
    }

    /// `H`, `H_x` and `H_s` at `(x, s)`: `H_s = (dF/dlambda) dlambda/ds`, where the legs'
    /// `dF/dlambda` is the quadric with the `lambda`-derivatives of the coefficients.
    pub fn eval(&self, x: &Vec8, s: f64) -> HomotopyValue {
        let (l, dl) = self.lambda(s);
        let (e, g) = split(x);
        let mut h = [ZERO; DIM];
        let mut hx = [[ZERO; DIM]; DIM];
        let mut hs = [ZERO; DIM];
        h[0] = dot4(&self.chart, &e) - 1.0;
        h[1] = dot4(&e, &g);
        for k in 0..4 {
            hx[0][k] = self.chart[k];
            hx[1][k] = g[k];
            hx[1][4 + k] = e[k];
        }
        for n in 0..6 {
            let (q, dq) = self.coefficients(n, l);
            let (v, de, dg) = q.value_gradient(&e, &g);
            h[2 + n] = v;
            hx[2 + n][..4].copy_from_slice(&de);
            hx[2 + n][4..].copy_from_slice(&dg);
            // The parameters do not enter the 4 g.g term.
            hs[2 + n] = dq.value_without_gg(&e, &g) * dl;
        }
        HomotopyValue { h, hx, hs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(seed: f64) -> Params {
        core::array::from_fn(|n| {
            let t = seed + n as f64;
            LegParams {
                a: [0.3 * t.sin(), 0.2 * t.cos(), 0.1 * (2.0 * t).sin()].map(|v| C::new(v, 0.1 * v)),
                b: [0.1 * t.cos(), -0.25 * t.sin(), 0.05].map(|v| C::new(v, -0.2 * v)),
                c: C::new(0.1 * t, 0.05),
            }
        })
    }

    #[test]
    fn ends_are_the_two_problems_and_hs_matches_differences() {
        let p0 = params(0.3);
        let p1 = params(1.7);
        let chart = [C::new(0.5, 0.1), C::new(0.2, -0.3), C::new(-0.1, 0.2), C::new(0.3, 0.0)];
        let hom = Homotopy::new(&p0, &p1, chart, C::new(0.6, 0.8));
        let x: Vec8 = core::array::from_fn(|k| C::new(0.2 * k as f64 - 0.5, 0.1 - 0.03 * k as f64));
        let f0 = system_of(&p0, &chart).eval(&x);
        let f1 = system_of(&p1, &chart).eval(&x);
        let h0 = hom.eval(&x, 0.0).h;
        let h1 = hom.eval(&x, 1.0).h;
        for i in 0..8 {
            assert!((f0[i] - h0[i]).norm() < 1e-14);
            assert!((f1[i] - h1[i]).norm() < 1e-14);
        }
        let s = 0.37;
        let d = 1e-7;
        let v = hom.eval(&x, s);
        let vp = hom.eval(&x, s + d);
        for i in 0..8 {
            let fd = (vp.h[i] - v.h[i]) / d;
            assert!((fd - v.hs[i]).norm() < 1e-5 * (1.0 + v.hs[i].norm()), "H_s[{i}]");
        }
        // The Jacobian is the system's at the same parameters.
        let (_, j) = hom.system_at(s).eval_jacobian(&x);
        for i in 0..8 {
            for k in 0..8 {
                assert!((j[i][k] - v.hx[i][k]).norm() < 1e-14);
            }
        }
    }
}
