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
//! forming the matrices `K`, `S` of [`super::study`], all six legs at once, one per lane of
//! [`Lanes`].

use super::lanes::{Half, Lanes};
use super::quat::{Ring, conj, dot4, mul_pure, pure_mul};
use super::study::{C, DIM, LegQuadric, StudySystem, Vec8, ZERO, split};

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

/// The coefficients of the six legs along the path, one leg per lane: lane `n + 1` holds leg
/// `n` (`n = 0..6`); lanes 0 and 7 are zero (lane 0 is the Study quadric's, filled in by
/// [`Homotopy::eval`]). Stored as two halves of four lanes.
#[derive(Debug, Clone, Copy)]
struct LegPaths {
    a0: [Half; 3],
    da: [Half; 3],
    b0: [Half; 3],
    db: [Half; 3],
    c0: Half,
    dc: Half,
}

impl LegPaths {
    /// The half `h` (lanes `4 h..4 h + 4`) of the legs from `p0` to `p1`.
    fn half(p0: &Params, p1: &Params, h: usize) -> Self {
        let lanes = |f: &dyn Fn(usize) -> C| {
            let mut v = Half::ZERO;
            for k in 0..4 {
                let lane = 4 * h + k;
                if (1..7).contains(&lane) {
                    v.set(k, f(lane - 1));
                }
            }
            v
        };
        Self {
            a0: core::array::from_fn(|i| lanes(&|n| p0[n].a[i])),
            da: core::array::from_fn(|i| lanes(&|n| p1[n].a[i] - p0[n].a[i])),
            b0: core::array::from_fn(|i| lanes(&|n| p0[n].b[i])),
            db: core::array::from_fn(|i| lanes(&|n| p1[n].b[i] - p0[n].b[i])),
            c0: lanes(&|n| p0[n].c),
            dc: lanes(&|n| p1[n].c - p0[n].c),
        }
    }
}

/// The homotopy `H(x, s) = F(x; q(s))` between two problems.
#[derive(Debug, Clone, Copy)]
pub struct Homotopy {
    legs: [LegPaths; 2],
    gamma: C,
}

/// The equations `1..8` of `H` (the Study quadric and the six legs), their derivatives in the
/// eight unknowns and in `s` at one point, one equation per lane: lane 0 is the Study quadric
/// `e.g`, lane `n + 1` leg `n`, lane 7 zero. The chart equation (equation 0) is left out: the
/// tracker's coordinate charts `x_j = 1` hold it exactly.
#[derive(Debug, Clone, Copy, Default)]
pub struct HomotopyValue {
    /// `H(x, s)`.
    pub h: Lanes,
    /// `dH/dx_k`, column `k` (`k = 0..8`).
    pub hx: [Lanes; DIM],
    /// `dH/ds`.
    pub hs: Lanes,
}

impl Homotopy {
    /// The homotopy from `start` (at `s = 0`) to `target` (at `s = 1`).
    pub fn new(start: &Params, target: &Params, gamma: C) -> Self {
        Self {
            legs: [
                LegPaths::half(start, target, 0),
                LegPaths::half(start, target, 1),
            ],
            gamma,
        }
    }

    /// `lambda(s) = s / (s + gamma (1 - s))` and `dlambda/ds = gamma / (s + gamma (1 - s))^2`.
    pub fn lambda(&self, s: f64) -> (C, C) {
        let d = self.gamma * (1.0 - s) + s;
        let inv = d.inv();
        (inv * s, self.gamma * inv * inv)
    }

    /// `H`, `H_x` and `H_s` at `(x, s)`: `H_s = (dF/dlambda) dlambda/ds`.
    ///
    /// The six legs are evaluated at once, one per lane, by quaternion products with the
    /// interpolated pure quaternions `a(lambda)`, `b(lambda)` (linear in `lambda`, derivatives
    /// `da`, `db`). With the adjoint rules `u.(v w) = (conj(v) u).w = (u conj(w)).v` and the
    /// quantities shared by all legs `P = conj(e) g`, `Q = g conj(e)`:
    /// `g^T K e = 4 (vec P.b - vec Q.a)`, `e^T S e = -2 (a e).(e b)`, `K e = 4 (e b - a e)`,
    /// `S e = 2 a (e b)`, `K^T g = 4 (a g - g b)`, and
    /// `d/dlambda (g^T K e + e^T S e) = 4 (vec P.db - vec Q.da) - 2 (B'.da + A'.db)` with
    /// `B' = e b conj(e)`, `A' = conj(e) a e`.
    #[inline(always)]
    pub fn eval(&self, x: &Vec8, s: f64) -> HomotopyValue {
        let mut out = HomotopyValue::default();
        self.eval_into(x, s, &mut out);
        out
    }

    /// [`Homotopy::eval`] written into `out` (every lane of every field).
    #[inline(always)]
    pub fn eval_into(&self, x: &Vec8, s: f64, out: &mut HomotopyValue) {
        self.fill::<true>(x, s, out);
    }

    /// `H_x` and `H_s` at `(x, s)` written into `out`, `out.h` left as it was (what the
    /// velocity `dx/ds = -H_x^-1 H_s` needs).
    #[inline(always)]
    pub fn derivatives_into(&self, x: &Vec8, s: f64, out: &mut HomotopyValue) {
        self.fill::<false>(x, s, out);
    }

    /// `H_x`, `H_s` and, if `VALUE`, `H` into `out`.
    #[inline(always)]
    fn fill<const VALUE: bool>(&self, x: &Vec8, s: f64, out: &mut HomotopyValue) {
        let (l, dl) = self.lambda(s);
        let (e, g) = split(x);
        let sh = Shared::new(e, g);
        // One half at a time (a loop, not two copies: each half's intermediates fit in the
        // registers).
        for half in 0..2 {
            sh.legs::<VALUE>(&self.legs[half], Half::splat(l), Half::splat(dl), half, out);
        }
        // Lane 0: the Study quadric e.g, with gradient (g, e); lane 7: nothing.
        if VALUE {
            out.h.set(0, dot4(&e, &g));
            out.h.set(7, ZERO);
        }
        out.hs.set(0, ZERO);
        for i in 0..4 {
            out.hx[i].set(0, g[i]);
            out.hx[4 + i].set(0, e[i]);
        }
        out.hs.set(7, ZERO);
        for col in &mut out.hx {
            col.set(7, ZERO);
        }
    }
}

/// The quantities all legs share at one point, in every lane: `e`, `g`, `conj(e)`, `e.e`,
/// `g.g` and the vector parts of `P = conj(e) g` and `Q = g conj(e)`.
struct Shared {
    e: [Half; 4],
    g: [Half; 4],
    ec: [Half; 4],
    ee: Half,
    gg: Half,
    p: [Half; 3],
    q: [Half; 3],
}

impl Shared {
    #[inline(always)]
    fn new(e: [C; 4], g: [C; 4]) -> Self {
        let ec = conj(&e);
        let v4 = |v: [C; 4]| {
            [
                Half::splat(v[0]),
                Half::splat(v[1]),
                Half::splat(v[2]),
                Half::splat(v[3]),
            ]
        };
        let v3 = |v: [C; 3]| [Half::splat(v[0]), Half::splat(v[1]), Half::splat(v[2])];
        Self {
            ee: Half::splat(dot4(&e, &e)),
            gg: Half::splat(dot4(&g, &g)),
            p: v3(vec_mul(&ec, &g)),
            q: v3(vec_mul(&g, &ec)),
            e: v4(e),
            g: v4(g),
            ec: v4(ec),
        }
    }

    /// Four lanes of legs `p` at `lambda = l`, with `dlambda/ds = dl` (see [`Homotopy::eval`]),
    /// written into the half `half` of `out` (`H` only if `VALUE`).
    #[inline(always)]
    fn legs<const VALUE: bool>(
        &self,
        p: &LegPaths,
        l: Half,
        dl: Half,
        half: usize,
        out: &mut HomotopyValue,
    ) {
        let a = [
            p.a0[0] + p.da[0] * l,
            p.a0[1] + p.da[1] * l,
            p.a0[2] + p.da[2] * l,
        ];
        let b = [
            p.b0[0] + p.db[0] * l,
            p.b0[1] + p.db[1] * l,
            p.b0[2] + p.db[2] * l,
        ];
        let c = p.c0 + p.dc * l;
        let (e, g) = (&self.e, &self.g);
        let eb = mul_pure(e, &b);
        let ae = pure_mul(&a, e);
        if VALUE {
            let gke = (dot3(&self.p, &b) - dot3(&self.q, &a)) * 4.0;
            let ese = dot4(&ae, &eb) * -2.0;
            out.h
                .set_half(half, &(c * self.ee + self.gg * 4.0 + gke + ese));
        }
        let aeb = pure_mul(&a, &eb);
        let ag = pure_mul(&a, g);
        let gb = mul_pure(g, &b);
        let bp = vec_mul(&eb, &self.ec);
        let ap = vec_mul(&self.ec, &ae);
        let hs = (p.dc * self.ee + (dot3(&self.p, &p.db) - dot3(&self.q, &p.da)) * 4.0
            - (dot3(&bp, &p.da) + dot3(&ap, &p.db)) * 2.0)
            * dl;
        out.hs.set_half(half, &hs);
        for i in 0..4 {
            let de = (c * e[i] + aeb[i] * 2.0) * 2.0 + (ag[i] - gb[i]) * 4.0;
            out.hx[i].set_half(half, &de);
            out.hx[4 + i].set_half(half, &(g[i] * 8.0 + (eb[i] - ae[i]) * 4.0));
        }
    }
}

#[inline(always)]
fn dot3<T: Ring>(x: &[T; 3], y: &[T; 3]) -> T {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
}

/// The vector part of the quaternion product `x y`.
#[inline(always)]
fn vec_mul<T: Ring>(x: &[T; 4], y: &[T; 4]) -> [T; 3] {
    [
        x[0] * y[1] + x[1] * y[0] + x[2] * y[3] - x[3] * y[2],
        x[0] * y[2] - x[1] * y[3] + x[2] * y[0] + x[3] * y[1],
        x[0] * y[3] + x[1] * y[2] - x[2] * y[1] + x[3] * y[0],
    ]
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
    fn ends_are_the_two_problems_and_derivatives_match_differences() {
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
        // Equations 1..8 of the two problems (the matrix form of `study`) in lanes 0..7.
        let f0 = system_of(&p0, &chart).eval(&x);
        let f1 = system_of(&p1, &chart).eval(&x);
        let h0 = hom.eval(&x, 0.0).h;
        let h1 = hom.eval(&x, 1.0).h;
        for i in 0..7 {
            assert!((f0[i + 1] - h0.get(i)).norm() < 1e-14);
            assert!((f1[i + 1] - h1.get(i)).norm() < 1e-14);
        }
        assert_eq!(h0.get(7), ZERO);
        let s = 0.37;
        let d = 1e-7;
        let v = hom.eval(&x, s);
        let vp = hom.eval(&x, s + d);
        for i in 0..8 {
            let fd = (vp.h.get(i) - v.h.get(i)) / d;
            assert!(
                (fd - v.hs.get(i)).norm() < 1e-5 * (1.0 + v.hs.get(i).norm()),
                "H_s[{i}]"
            );
        }
        // The derivatives alone are the same numbers, the value untouched.
        let mut w = HomotopyValue::default();
        hom.derivatives_into(&x, s, &mut w);
        assert_eq!((w.hs, w.hx), (v.hs, v.hx));
        assert_eq!(w.h, Lanes::ZERO);
        // The Jacobian's columns match finite differences.
        for k in 0..8 {
            let mut xp = x;
            xp[k] += C::new(d, 0.0);
            let hp = hom.eval(&xp, s).h;
            for i in 0..8 {
                let fd = (hp.get(i) - v.h.get(i)) / d;
                assert!(
                    (fd - v.hx[k].get(i)).norm() < 1e-5 * (1.0 + fd.norm()),
                    "H_x[{i}][{k}]"
                );
            }
        }
    }
}
