//! One GS forward problem in normalised coordinates, with floating-point leg parameters for
//! tracking and interval ones for certification.
//!
//! Base points are shifted by their centroid `s_A`, platform points by theirs `s_B` (both
//! rounded to floating point, then used as exact numbers) and all lengths are divided by a power
//! of two `2^k` near the robot size, so the normalised problem is well scaled:
//! `a_n = (A_n - s_A) / 2^k`, `b_n = (B_n - s_B) / 2^k`, `l_n' = l_n / 2^k`. A pose `(R, p)` of
//! the robot is the pose `(R, p')` of the normalised problem with
//! `p' = (p + R s_B - s_A) / 2^k`, so `p = 2^k p' + s_A - R s_B`: the map is a bijection of
//! solutions. The interval leg data enclose the exact normalised numbers (the shift is the only
//! rounding).

use super::homotopy::{LegParams, Params};
use super::platform::GsPlatform;
use super::quat::dot4;
use super::study::{
    C, LegQuadric, Vec8, leg_constant, pose_from_study, split, study_from_pose, to_complex,
};
use crate::pose::Pose;
use legsight_certify::Interval;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A normalised forward problem.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The normalised leg parameters (real, as complex numbers) for tracking.
    pub params: Params,
    /// Interval leg quadrics enclosing the exact normalised ones.
    pub interval_legs: [LegQuadric<Interval>; 6],
    /// Base shift `s_A`.
    pub base_shift: Vector3<f64>,
    /// Platform shift `s_B`.
    pub platform_shift: Vector3<f64>,
    /// The scale `2^k`.
    pub scale: f64,
}

fn centroid(points: impl Iterator<Item = Vector3<f64>>) -> Vector3<f64> {
    points.fold(Vector3::zeros(), |s, p| s + p) / 6.0
}

impl Problem {
    /// The normalised problem of a platform and six leg lengths (validated by the caller).
    pub fn new(platform: &GsPlatform, lengths: &[f64; 6]) -> Self {
        let base_shift = centroid((0..6).map(|n| platform.base_point(n)));
        let platform_shift = centroid((0..6).map(|n| platform.platform_point(n)));
        let size = (0..6)
            .map(|n| {
                (platform.base_point(n) - base_shift)
                    .norm()
                    .max((platform.platform_point(n) - platform_shift).norm())
            })
            .fold(0.0, f64::max);
        let scale = 2f64.powi(size.log2().round() as i32);
        let inv = 1.0 / scale;
        let shifted = |p: Vector3<f64>, s: &Vector3<f64>| -> [Interval; 3] {
            core::array::from_fn(|i| (Interval::point(p[i]) - Interval::point(s[i])).scale(inv))
        };
        let interval_legs = core::array::from_fn(|n| {
            let a = shifted(platform.base_point(n), &base_shift);
            let b = shifted(platform.platform_point(n), &platform_shift);
            let l2 = Interval::point(lengths[n]).sqr().scale(inv * inv);
            LegQuadric::new(&a, &b, leg_constant(&a, &b, l2), Interval::ZERO)
        });
        let params = core::array::from_fn(|n| {
            let a = (platform.base_point(n) - base_shift) * inv;
            let b = (platform.platform_point(n) - platform_shift) * inv;
            let l = lengths[n] * inv;
            let c = a.norm_squared() + b.norm_squared() - l * l;
            LegParams {
                a: [a.x, a.y, a.z].map(|v| C::new(v, 0.0)),
                b: [b.x, b.y, b.z].map(|v| C::new(v, 0.0)),
                c: C::new(c, 0.0),
            }
        });
        Self {
            params,
            interval_legs,
            base_shift,
            platform_shift,
            scale,
        }
    }

    /// Whether every coefficient is real (a real platform with real lengths): the solution
    /// set is then closed under complex conjugation.
    pub fn is_real(&self) -> bool {
        self.params
            .iter()
            .all(|l| l.c.im == 0.0 && l.a.iter().chain(&l.b).all(|v| v.im == 0.0))
    }

    /// The robot pose of a real normalised Study point (`e` need not be unit).
    pub fn pose_of(&self, x: &Vec8) -> Option<Pose> {
        let e = [x[0].re, x[1].re, x[2].re, x[3].re];
        let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]).sqrt();
        if !(n > 0.0 && n.is_finite()) {
            return None;
        }
        let q = UnitQuaternion::from_quaternion(Quaternion::new(e[0], e[1], e[2], e[3]));
        let (_, p) = pose_from_study(
            &split(x).0.map(|v| C::new(v.re, 0.0)),
            &split(x).1.map(|v| C::new(v.re, 0.0)),
        )?;
        let pn = Vector3::new(p[0].re, p[1].re, p[2].re);
        let position = pn * self.scale + self.base_shift - (q * self.platform_shift);
        Some(Pose::new(position, q))
    }

    /// The (complex) robot position of a normalised Study point:
    /// `2^k p' + s_A - R(e) s_B` with the complex rotation `R(e) / (e.e)`.
    pub fn complex_position(&self, x: &Vec8) -> Option<[C; 3]> {
        let (e, g) = split(x);
        let (r, p) = pose_from_study(&e, &g)?;
        let s = self.platform_shift;
        Some(core::array::from_fn(|i| {
            p[i] * self.scale + self.base_shift[i] - (r[i][0] * s.x + r[i][1] * s.y + r[i][2] * s.z)
        }))
    }

    /// The normalised Study point `(q, p' q / 2)` of a robot pose (unit `e`).
    pub fn study_of(&self, pose: &Pose) -> Vec8 {
        let pn =
            (pose.position + pose.orientation * self.platform_shift - self.base_shift) / self.scale;
        let q = pose.orientation.quaternion();
        let (e, g) = study_from_pose(&[pn.x, pn.y, pn.z], &[q.w, q.i, q.j, q.k]);
        to_complex(&e, &g)
    }
}

/// `|e|^2 = sum |e_k|^2` (Hermitian) of a Study point, and `|h.e|` for a chart `h`.
pub fn chart_quality(x: &Vec8, chart: &[C; 4]) -> f64 {
    let (e, _) = split(x);
    let n = e.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    if n > 0.0 {
        dot4(chart, &e).norm() / n
    } else {
        0.0
    }
}
