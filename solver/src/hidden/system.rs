//! The three rigidity quadrics of a hidden 3-UPS robot (eq. 14 put on the observed lines).
//!
//! With three observed legs `(a_0, a_1, a_2)` of directions `u_m`, the platform points lie on
//! the lines `B_m = A_m + t_m u_m`. The platform triangle is rigid, so for each pair `(m, n)`
//!
//! `f_mn(t_m, t_n) = |A_m - A_n + t_m u_m - t_n u_n|^2 - |P_m - P_n|^2`
//! `             = t_m^2 + t_n^2 - 2 c t_m t_n + 2 g_m t_m - 2 g_n t_n + k = 0`
//!
//! with `w = A_m - A_n`, `c = u_m . u_n`, `g_m = w . u_m`, `g_n = w . u_n`, `k = |w|^2 - |P_m - P_n|^2`.
//! Three quadrics in three unknowns: Bezout bound 8.
//!
//! Everything here is in *normalised units*: lengths divided by the robot scale `L`
//! ([`crate::Robot::scale`]) so that all coefficients are of order one.

use crate::error::{Result, SolverError};
use crate::legs::LegTriple;
use crate::robot::Robot;
use nalgebra::Vector3;
use num_complex::Complex64;
use std::ops::{Add, Div, Mul, Sub};

/// The numbers the unknowns `t_m` are taken in: `f64` for real solutions (four times cheaper),
/// [`Complex64`] for all of them. Every quadric coefficient is real.
pub trait Unknown:
    Copy
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Mul<f64, Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
{
    /// The zero.
    const ZERO: Self;
    /// `|re| + |im|`: a cheap norm within a factor sqrt(2) of the modulus.
    fn l1(self) -> f64;
    /// `|z|^2`.
    fn norm_sqr(self) -> f64;
    /// Whether every part is finite.
    fn finite(self) -> bool;
    /// `1 / z`.
    fn recip(self) -> Self;
}

impl Unknown for f64 {
    const ZERO: Self = 0.0;
    #[inline]
    fn l1(self) -> f64 {
        self.abs()
    }
    #[inline]
    fn norm_sqr(self) -> f64 {
        self * self
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn recip(self) -> Self {
        1.0 / self
    }
}

impl Unknown for Complex64 {
    const ZERO: Self = Complex64::new(0.0, 0.0);
    #[inline]
    fn l1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    #[inline]
    fn norm_sqr(self) -> f64 {
        Complex64::norm_sqr(&self)
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn recip(self) -> Self {
        self.inv()
    }
}

/// Tolerance on `| |u| - 1 |` for an observed direction (it is then normalised).
pub const DIRECTION_NORM_TOLERANCE: f64 = 1e-5;

/// The variable pairs of the three quadrics, in order.
pub const PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];

/// `f(t_m, t_n) = t_m^2 + t_n^2 - 2 c t_m t_n + 2 g_m t_m - 2 g_n t_n + k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadric {
    /// `c = u_m . u_n`.
    pub c: f64,
    /// `g_m = (A_m - A_n) . u_m`.
    pub gm: f64,
    /// `g_n = (A_m - A_n) . u_n`.
    pub gn: f64,
    /// `k = |A_m - A_n|^2 - |P_m - P_n|^2`.
    pub k: f64,
    /// `|A_m - A_n|^2 + |P_m - P_n|^2`, the size of the constant terms (for relative residuals).
    pub size: f64,
}

impl Quadric {
    /// The quadric between lines `A_m + t u_m` and `A_n + t u_n` for the distance `d = |P_m - P_n|`.
    pub fn between(
        am: &Vector3<f64>,
        um: &Vector3<f64>,
        an: &Vector3<f64>,
        un: &Vector3<f64>,
        d2: f64,
    ) -> Self {
        let w = am - an;
        let w2 = w.norm_squared();
        Self {
            c: um.dot(un),
            gm: w.dot(um),
            gn: w.dot(un),
            k: w2 - d2,
            size: w2 + d2,
        }
    }

    /// `f(t_m, t_n)` over the reals or the complex numbers.
    #[inline]
    pub fn eval<T: Unknown>(&self, tm: T, tn: T) -> T {
        tm * tm + tn * tn - tm * tn * (2.0 * self.c) + tm * (2.0 * self.gm) - tn * (2.0 * self.gn)
            + self.k
    }

    /// `(df/dt_m, df/dt_n) = (2 t_m - 2 c t_n + 2 g_m, 2 t_n - 2 c t_m - 2 g_n)`.
    #[inline]
    pub fn gradient<T: Unknown>(&self, tm: T, tn: T) -> (T, T) {
        (
            (tm - tn * self.c + self.gm) * 2.0,
            (tn - tm * self.c - self.gn) * 2.0,
        )
    }

    /// `f` and half its gradient together: with `A = t_m - c t_n + g_m` and
    /// `B = t_n - c t_m - g_n` (so that `grad f = 2 (A, B)`),
    /// `f = t_m (A + g_m) + t_n (B - g_n) + k`: two products instead of three.
    #[inline]
    pub fn eval_with_half_gradient<T: Unknown>(&self, tm: T, tn: T) -> (T, T, T) {
        let a = tm - tn * self.c + self.gm;
        let b = tn - tm * self.c - self.gn;
        (tm * (a + self.gm) + tn * (b - self.gn) + self.k, a, b)
    }

    /// `|f| / (size + |t_m|^2 + |t_n|^2)`: the residual relative to the magnitude of the terms.
    pub fn relative_residual<T: Unknown>(&self, tm: T, tn: T) -> f64 {
        self.eval(tm, tn).norm_sqr().sqrt() / (self.size + tm.norm_sqr() + tn.norm_sqr())
    }

    /// The square of [`Quadric::relative_residual`] (no square root); infinite when the square
    /// of the denominator overflows.
    #[inline]
    fn squared_relative_residual<T: Unknown>(&self, tm: T, tn: T) -> f64 {
        let den = self.size + tm.norm_sqr() + tn.norm_sqr();
        let den2 = den * den;
        if den2.is_finite() {
            self.eval(tm, tn).norm_sqr() / den2
        } else {
            f64::INFINITY
        }
    }
}

/// The floating-point inputs of a hidden forward problem, exactly as given (metres, directions
/// before normalisation). Kept so that a certificate can be proved for the exact system built
/// from them ([`crate::hidden::certified`]), not only for the rounded normalised coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HiddenInput {
    /// Base points `A_m` (m) of the observed legs.
    pub base: [Vector3<f64>; 3],
    /// Platform-frame points `P_m` (m) of the observed legs.
    pub platform: [Vector3<f64>; 3],
    /// Observed directions `u_m` as given (finite, non-zero, unit within
    /// [`DIRECTION_NORM_TOLERANCE`]); the geometry uses `u_m / |u_m|`.
    pub directions: [Vector3<f64>; 3],
}

/// A hidden 3-UPS forward problem: three observed lines and the platform triangle, normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct HiddenSystem {
    /// The observed legs, in the order of the directions.
    pub legs: LegTriple,
    /// Base points `A_m / L`.
    pub base: [Vector3<f64>; 3],
    /// Unit directions `u_m`.
    pub directions: [Vector3<f64>; 3],
    /// Platform-frame points `P_m / L`.
    pub platform: [Vector3<f64>; 3],
    /// Quadrics for the pairs [`PAIRS`].
    pub quadrics: [Quadric; 3],
    /// Robot scale `L` (m).
    pub scale: f64,
    /// The unrounded inputs (metres, directions as given).
    pub input: HiddenInput,
}

impl HiddenSystem {
    /// Builds the system, validating the directions (finite, non-zero, unit within
    /// [`DIRECTION_NORM_TOLERANCE`]; they are then normalised).
    pub fn new(robot: &Robot, legs: LegTriple, directions: &[Vector3<f64>; 3]) -> Result<Self> {
        let l = robot.scale();
        let mut dirs = [Vector3::zeros(); 3];
        for (m, u) in directions.iter().enumerate() {
            let leg = legs.0[m] + 1;
            if u.iter().any(|c| !c.is_finite()) {
                return Err(SolverError::InvalidDirection(format!(
                    "direction of leg {leg} is not finite"
                )));
            }
            let n = u.norm();
            if n == 0.0 {
                return Err(SolverError::InvalidDirection(format!(
                    "direction of leg {leg} is zero"
                )));
            }
            if (n - 1.0).abs() > DIRECTION_NORM_TOLERANCE {
                return Err(SolverError::InvalidDirection(format!(
                    "direction of leg {leg} is not a unit vector (norm {n:.6})"
                )));
            }
            dirs[m] = u / n;
        }
        let (all_base, all_platform) = (robot.base_points(), robot.platform_points());
        let input = HiddenInput {
            base: [
                all_base[legs.0[0]],
                all_base[legs.0[1]],
                all_base[legs.0[2]],
            ],
            platform: [
                all_platform[legs.0[0]],
                all_platform[legs.0[1]],
                all_platform[legs.0[2]],
            ],
            directions: *directions,
        };
        let (ib, ip) = (&input.base, &input.platform);
        let base = [ib[0] / l, ib[1] / l, ib[2] / l];
        let platform = [ip[0] / l, ip[1] / l, ip[2] / l];
        let quadric = |m: usize, n: usize| {
            let d2 = (platform[m] - platform[n]).norm_squared();
            Quadric::between(&base[m], &dirs[m], &base[n], &dirs[n], d2)
        };
        let quadrics = [quadric(0, 1), quadric(0, 2), quadric(1, 2)];
        Ok(Self {
            legs,
            base,
            directions: dirs,
            platform,
            quadrics,
            scale: l,
            input,
        })
    }

    /// `F(t) = (f_01, f_02, f_12)`.
    #[inline]
    pub fn eval<T: Unknown>(&self, t: &[T; 3]) -> [T; 3] {
        let q = &self.quadrics;
        [
            q[0].eval(t[0], t[1]),
            q[1].eval(t[0], t[2]),
            q[2].eval(t[1], t[2]),
        ]
    }

    /// The Jacobian `dF/dt` (rows: quadrics, columns: t_0, t_1, t_2).
    #[inline]
    pub fn jacobian<T: Unknown>(&self, t: &[T; 3]) -> [[T; 3]; 3] {
        let z = T::ZERO;
        let q = &self.quadrics;
        let (a0, a1) = q[0].gradient(t[0], t[1]);
        let (b0, b2) = q[1].gradient(t[0], t[2]);
        let (c1, c2) = q[2].gradient(t[1], t[2]);
        [[a0, a1, z], [b0, z, b2], [z, c1, c2]]
    }

    /// Largest relative residual of the three quadrics (see [`Quadric::relative_residual`]),
    /// with one square root, `sqrt(max_q |f_q|^2 / den_q^2)`, unless a square overflows (then
    /// quadric by quadric, as `|f_q| / den_q`).
    pub fn residual<T: Unknown>(&self, t: &[T; 3]) -> f64 {
        let q = &self.quadrics;
        let r = [
            q[0].squared_relative_residual(t[0], t[1]),
            q[1].squared_relative_residual(t[0], t[2]),
            q[2].squared_relative_residual(t[1], t[2]),
        ];
        if r.iter().all(|v| v.is_finite()) {
            r[0].max(r[1]).max(r[2]).sqrt()
        } else {
            q[0].relative_residual(t[0], t[1])
                .max(q[1].relative_residual(t[0], t[2]))
                .max(q[2].relative_residual(t[1], t[2]))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{Lcg, RandomPose};

    #[test]
    fn residual_with_one_square_root_is_the_largest_quadric_residual() {
        let robot = Robot::deltalab();
        let legs = LegTriple::from_one_based([1, 3, 5]).unwrap();
        let mut g = Lcg(3);
        let pose = g.pose_within(0.1, (0.25, 0.45), 0.3, 0.5);
        let u = crate::kinematics::inverse(&robot, &pose)
            .unwrap()
            .directions;
        let sys = HiddenSystem::new(&robot, legs, &legs.0.map(|i| u[i])).unwrap();
        let q = &sys.quadrics;
        let direct = |t: &[Complex64; 3]| {
            q[0].relative_residual(t[0], t[1])
                .max(q[1].relative_residual(t[0], t[2]))
                .max(q[2].relative_residual(t[1], t[2]))
        };
        // Unknowns so large that the square of a denominator overflows while the square of the
        // quadric's value does not: the residual is still the quotient, not 0.
        let mut seen = 0;
        for k in 0..200 {
            let v = 10f64.powf(76.0 + 0.01 * k as f64);
            let t = [Complex64::new(v, 0.0); 3];
            let den = q[0].size + 2.0 * v * v;
            let f_ok = sys.eval(&t).iter().all(|f| f.norm_sqr().is_finite());
            if (den * den).is_finite() || !f_ok {
                continue;
            }
            seen += 1;
            let (a, b) = (sys.residual(&t), direct(&t));
            assert!(a > 0.0 && (a - b).abs() <= 1e-14 * b, "{v}: {a} vs {b}");
        }
        assert!(seen > 0);
        for scale in [1e-3, 1.0, 1e3, 1e60, 1e80, 1e200] {
            for _ in 0..50 {
                let mut c = || Complex64::new(g.range(-1.0, 1.0), g.range(-1.0, 1.0)) * scale;
                let t = [c(), c(), c()];
                let (a, b) = (sys.residual(&t), direct(&t));
                // The same, also where both overflow (|f|^2 and den beyond the range of f64).
                let same = |a: f64, b: f64| {
                    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-14 * b
                };
                assert!(same(a, b), "{scale}: {a} vs {b}");
                let re = t.map(|v| v.re);
                let real = sys.residual(&re);
                let direct_real = direct(&re.map(|v| Complex64::new(v, 0.0)));
                assert!(same(real, direct_real), "{scale}: {real} vs {direct_real}");
            }
        }
    }
}
