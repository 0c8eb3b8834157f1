//! The Study-parameter formulation of the GS forward geometry: eight quadrics in eight unknowns.
//!
//! A pose `(R, p)` is the Study point `(e, g)` of `P^7`: `e` a (not necessarily unit) rotation
//! quaternion, `R v = e v conj(e) / (e.e)`, and `g = p e / 2`, so that `p = 2 g conj(e) / (e.e)`.
//! The Study quadric `e.g = e0 g0 + e1 g1 + e2 g2 + e3 g3 = 0` says that `g conj(e)` is pure. No
//! rotation is singular in these coordinates: every pose has one Study point, up to the common
//! scale of `(e, g)`.
//!
//! Multiplying the leg constraint `|R b + p - a|^2 = l^2` (base point `a`, platform point `b`) by
//! `e.e` gives a quadric, homogeneous of degree 2 in `(e, g)`:
//!
//! ```text
//! c (e.e) + 4 (g.g) + g^T K e + e^T S e = 0,
//! c = a.a + b.b - l^2,   K = 4 (R(b) - L(a)),   S = 2 L(a) R(b),
//! ```
//!
//! where `L(a)`, `R(b)` are the matrices of left and right multiplication by the pure quaternions
//! `a`, `b` ([`super::quat`]): with `B' = e b conj(e)` and `P' = 2 g conj(e)` (the point and the
//! translation times `e.e`), `|B' + P'|^2 / (e.e) = (e.e)(b.b) + 4 Re(e b conj(g)) + 4 (g.g)` and
//! `-2 a.(B' + P') = 2 Re(a e b conj(e)) + 4 Re(a g conj(e))`, and
//! `Re(e b conj(g)) = g^T R(b) e`, `Re(a g conj(e)) = -g^T L(a) e`, `Re(a e b conj(e)) = e^T L(a) R(b) e`.
//!
//! The affine chart `h.e = 1` (a linear form in `e` alone, so `e = 0` is excluded) makes the
//! system square: unknowns `x = (e0, e1, e2, e3, g0, g1, g2, g3)`, equations
//! `F_0 = h.e - 1`, `F_1 = e.g`, `F_{1+n}` = leg `n` (n = 1..6).

use super::quat::{Mat4, Ring, conj, dot4, k_matrix, qmul, s_matrix};
use num_complex::Complex64;

/// A complex number.
pub type C = Complex64;
/// A vector of the eight Study unknowns `(e0..e3, g0..g3)` or of the eight equations.
pub type Vec8 = [C; 8];
/// An 8 x 8 complex matrix, row-major (the Jacobian of the eight equations).
pub type Mat8 = [[C; 8]; 8];

/// Number of equations and unknowns.
pub const DIM: usize = 8;

/// The complex zero.
pub const ZERO: C = C::new(0.0, 0.0);

/// The coefficients `(c, K, S)` of one leg quadric `c (e.e) + 4 (g.g) + g^T K e + e^T S e`
/// for base point `a`, platform point `b` and `c = a.a + b.b - l^2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegQuadric<T> {
    /// `c = a.a + b.b - l^2`.
    pub c: T,
    /// `K = 4 (R(b) - L(a))`.
    pub k: Mat4<T>,
    /// `S = 2 L(a) R(b)` (symmetric).
    pub s: Mat4<T>,
}

impl<T: Ring> LegQuadric<T> {
    /// The quadric of a leg from its points `a`, `b` and its constant `c = a.a + b.b - l^2`.
    pub fn new(a: &[T; 3], b: &[T; 3], c: T, zero: T) -> Self {
        Self {
            c,
            k: k_matrix(a, b, zero),
            s: s_matrix(a, b, zero),
        }
    }
}

/// `c = a.a + b.b - l^2` (the bilinear squares, no conjugation).
pub fn leg_constant<T: Ring>(a: &[T; 3], b: &[T; 3], l2: T) -> T {
    a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + b[0] * b[0] + b[1] * b[1] + b[2] * b[2] - l2
}

fn mat_vec4(m: &Mat4<C>, v: &[C; 4]) -> [C; 4] {
    core::array::from_fn(|i| dot4(&m[i], v))
}

fn mat_t_vec4(m: &Mat4<C>, v: &[C; 4]) -> [C; 4] {
    core::array::from_fn(|k| m[0][k] * v[0] + m[1][k] * v[1] + m[2][k] * v[2] + m[3][k] * v[3])
}

/// Splits `x` into `(e, g)`.
#[inline(always)]
pub fn split(x: &Vec8) -> ([C; 4], [C; 4]) {
    ([x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]])
}

impl LegQuadric<C> {
    /// The value `c (e.e) + 4 (g.g) + g^T K e + e^T S e`.
    pub fn value(&self, e: &[C; 4], g: &[C; 4]) -> C {
        self.value_without_gg(e, g) + dot4(g, g) * 4.0
    }

    /// The value without its constant part `4 (g.g)`: `c (e.e) + g^T K e + e^T S e` (the
    /// derivative of a leg quadric with respect to its parameters has this form).
    pub fn value_without_gg(&self, e: &[C; 4], g: &[C; 4]) -> C {
        let ke = mat_vec4(&self.k, e);
        let se = mat_vec4(&self.s, e);
        self.c * dot4(e, e) + dot4(g, &ke) + dot4(e, &se)
    }

    /// The value and its gradients: `d/de = 2 c e + K^T g + 2 S e`, `d/dg = 8 g + K e`.
    pub fn value_gradient(&self, e: &[C; 4], g: &[C; 4]) -> (C, [C; 4], [C; 4]) {
        let ke = mat_vec4(&self.k, e);
        let ktg = mat_t_vec4(&self.k, g);
        let se = mat_vec4(&self.s, e);
        let v = self.c * dot4(e, e) + dot4(g, g) * 4.0 + dot4(g, &ke) + dot4(e, &se);
        let de = core::array::from_fn(|j| (self.c * e[j] + se[j]) * 2.0 + ktg[j]);
        let dg = core::array::from_fn(|j| g[j] * 8.0 + ke[j]);
        (v, de, dg)
    }

    /// The sum of the moduli of the terms of the value (the scale of its rounding error).
    pub fn magnitude(&self, e: &[C; 4], g: &[C; 4]) -> f64 {
        let mut m = self.c.norm() * e.iter().map(|v| v.norm_sqr()).sum::<f64>()
            + 4.0 * g.iter().map(|v| v.norm_sqr()).sum::<f64>();
        let ne = e.map(|v| v.norm());
        let ng = g.map(|v| v.norm());
        for j in 0..4 {
            for k in 0..4 {
                m += ng[j] * self.k[j][k].norm() * ne[k] + ne[j] * self.s[j][k].norm() * ne[k];
            }
        }
        m
    }
}

/// The square system `F(x) = 0` of one GS forward problem in the chart `h.e = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudySystem {
    /// The chart `h`.
    pub chart: [C; 4],
    /// The six leg quadrics.
    pub legs: [LegQuadric<C>; 6],
}

impl StudySystem {
    /// `F(x)`: chart, Study quadric, six legs.
    pub fn eval(&self, x: &Vec8) -> Vec8 {
        let (e, g) = split(x);
        let mut f = [ZERO; DIM];
        f[0] = dot4(&self.chart, &e) - 1.0;
        f[1] = dot4(&e, &g);
        for (n, leg) in self.legs.iter().enumerate() {
            f[2 + n] = leg.value(&e, &g);
        }
        f
    }

    /// `F(x)` and its Jacobian `F'(x)`.
    pub fn eval_jacobian(&self, x: &Vec8) -> (Vec8, Mat8) {
        let (e, g) = split(x);
        let mut f = [ZERO; DIM];
        let mut j = [[ZERO; DIM]; DIM];
        f[0] = dot4(&self.chart, &e) - 1.0;
        f[1] = dot4(&e, &g);
        for k in 0..4 {
            j[0][k] = self.chart[k];
            j[1][k] = g[k];
            j[1][4 + k] = e[k];
        }
        for (n, leg) in self.legs.iter().enumerate() {
            let (v, de, dg) = leg.value_gradient(&e, &g);
            f[2 + n] = v;
            j[2 + n][..4].copy_from_slice(&de);
            j[2 + n][4..].copy_from_slice(&dg);
        }
        (f, j)
    }

    /// The largest relative residual `|F_i(x)| / (sum of the moduli of its terms)`.
    pub fn relative_residual(&self, x: &Vec8) -> f64 {
        let (e, g) = split(x);
        let f = self.eval(x);
        let chart_mag = 1.0 + (0..4).map(|k| (self.chart[k] * e[k]).norm()).sum::<f64>();
        let study_mag = (0..4).map(|k| (e[k] * g[k]).norm()).sum::<f64>();
        let mut r = f[0].norm() / chart_mag;
        r = r.max(ratio(f[1].norm(), study_mag));
        for (n, leg) in self.legs.iter().enumerate() {
            r = r.max(ratio(f[2 + n].norm(), leg.magnitude(&e, &g)));
        }
        r
    }
}

fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 { num / den } else { num }
}

/// The Study point `(e, g) = (q, p q / 2)` of a pose given by a position and a unit quaternion
/// `q = (w, x, y, z)`.
pub fn study_from_pose(position: &[f64; 3], q: &[f64; 4]) -> ([f64; 4], [f64; 4]) {
    let p = [0.0, position[0], position[1], position[2]];
    let g = qmul(&p, q).map(|v| v * 0.5);
    (*q, g)
}

/// The (complex) pose of a Study point: the rotation matrix `R(e) / (e.e)` and the position
/// `2 vec(g conj(e)) / (e.e)`. `None` when `e.e` is zero (no Euclidean pose: an isotropic
/// Study point).
pub fn pose_from_study(e: &[C; 4], g: &[C; 4]) -> Option<([[C; 3]; 3], [C; 3])> {
    let n = dot4(e, e);
    if n.norm() == 0.0 || !n.is_finite() {
        return None;
    }
    let inv = n.inv();
    let tg = qmul(g, &conj(e));
    let p = [tg[1] * inv * 2.0, tg[2] * inv * 2.0, tg[3] * inv * 2.0];
    let [w, x, y, z] = *e;
    let r = [
        [
            w * w + x * x - y * y - z * z,
            (x * y - w * z) * 2.0,
            (x * z + w * y) * 2.0,
        ],
        [
            (x * y + w * z) * 2.0,
            w * w - x * x + y * y - z * z,
            (y * z - w * x) * 2.0,
        ],
        [
            (x * z - w * y) * 2.0,
            (y * z + w * x) * 2.0,
            w * w - x * x - y * y + z * z,
        ],
    ]
    .map(|row| row.map(|v| v * inv));
    Some((r, p))
}

/// Lifts a real Study point to complex coordinates.
pub fn to_complex(e: &[f64; 4], g: &[f64; 4]) -> Vec8 {
    core::array::from_fn(|k| {
        if k < 4 {
            C::new(e[k], 0.0)
        } else {
            C::new(g[k - 4], 0.0)
        }
    })
}

/// Rescales a Study point into the chart `h.e = 1`; `None` when `h.e` is zero or not finite.
pub fn to_chart(x: &Vec8, chart: &[C; 4]) -> Option<Vec8> {
    let (e, _) = split(x);
    let d = dot4(chart, &e);
    if d.norm() == 0.0 || !d.is_finite() {
        return None;
    }
    let inv = d.inv();
    Some(x.map(|v| v * inv))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cplx3(v: [f64; 3]) -> [C; 3] {
        v.map(|x| C::new(x, 0.0))
    }

    /// Unit quaternion from axis-angle.
    fn quat(axis: [f64; 3], angle: f64) -> [f64; 4] {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let s = (angle / 2.0).sin() / n;
        [(angle / 2.0).cos(), axis[0] * s, axis[1] * s, axis[2] * s]
    }

    #[test]
    fn leg_quadric_is_the_leg_constraint_times_e_dot_e() {
        let p = [0.1, -0.2, 0.35];
        let q = quat([0.3, -0.5, 0.8], 0.7);
        let (e, g) = study_from_pose(&p, &q);
        // A non-unit representative: the quadric is homogeneous of degree 2.
        let scale = C::new(1.7, -0.4);
        let x = to_complex(&e, &g).map(|v| v * scale);
        let (ec, gc) = split(&x);
        let a = [0.2, 0.1, -0.05];
        let b = [-0.12, 0.07, 0.02];
        // Leg length from the pose directly.
        let (r, pp) = pose_from_study(&ec, &gc).unwrap();
        let bb: [f64; 3] = core::array::from_fn(|i| {
            (0..3).map(|k| r[i][k].re * b[k]).sum::<f64>() + pp[i].re - a[i]
        });
        let l2 = bb.iter().map(|v| v * v).sum::<f64>();
        for (i, v) in pp.iter().enumerate() {
            assert!((v.re - p[i]).abs() < 1e-14 && v.im.abs() < 1e-14);
        }
        let c = leg_constant(&cplx3(a), &cplx3(b), C::new(l2, 0.0));
        let leg = LegQuadric::new(&cplx3(a), &cplx3(b), c, ZERO);
        assert!(leg.value(&ec, &gc).norm() < 1e-14);
        // A different length does not satisfy it, by exactly (l'^2 - l^2)(e.e).
        let c2 = leg_constant(&cplx3(a), &cplx3(b), C::new(l2 + 0.01, 0.0));
        let leg2 = LegQuadric::new(&cplx3(a), &cplx3(b), c2, ZERO);
        let expect = -dot4(&ec, &ec) * 0.01;
        assert!((leg2.value(&ec, &gc) - expect).norm() < 1e-14);
        // Study quadric.
        assert!(dot4(&ec, &gc).norm() < 1e-15);
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let a = [C::new(0.3, 0.1), C::new(-0.2, 0.4), C::new(0.5, -0.3)];
        let b = [C::new(-0.1, 0.2), C::new(0.6, 0.0), C::new(0.1, 0.7)];
        let leg = LegQuadric::new(&a, &b, C::new(0.4, -0.9), ZERO);
        let sys = StudySystem {
            chart: [
                C::new(0.3, 0.2),
                C::new(-0.1, 0.5),
                C::new(0.7, 0.0),
                C::new(0.2, -0.4),
            ],
            legs: [leg; 6],
        };
        let x: Vec8 = core::array::from_fn(|k| C::new(0.1 * k as f64 - 0.3, 0.05 * (k * k) as f64));
        let (f, j) = sys.eval_jacobian(&x);
        let h = 1e-7;
        for m in 0..8 {
            let mut xp = x;
            xp[m] += C::new(h, 0.0);
            let fp = sys.eval(&xp);
            for i in 0..8 {
                let d = (fp[i] - f[i]) / h;
                assert!((d - j[i][m]).norm() < 1e-5, "J[{i}][{m}]");
            }
        }
    }
}
