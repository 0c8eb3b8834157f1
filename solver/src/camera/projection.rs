//! Projection (docs/camera.md): a leg cylinder to its two limb planes through the optical centre,
//! their pixel lines and ViSP's `(rho, theta)`.
//!
//! In the camera frame, with `A` the base joint and `u` the unit leg direction:
//! `h = A x u`, `d = |h|` (distance from the optical centre to the axis), `h^ = h / d`,
//! `w = u x h^` (the unit vector from the optical centre towards the nearest axis point),
//! `sin th = r / d`, `cos th = sqrt(d^2 - r^2) / d`, and
//!
//! ```text
//! n1 = -cos th h^ - sin th w,    n2 = +cos th h^ - sin th w.
//! ```
//!
//! Both are unit, orthogonal to `u`, and `n . X = -r` for every axis point `X = A + s u`
//! (`h^ . A = 0`, `w . A = d`): each plane lies at distance `r` from the axis, tangent to the
//! cylinder, with the cylinder on its negative side. The contour generator of limb `j` is the
//! axis shifted by `r n_j`: `X + r n_j` lies in plane `j`. A pixel `p = (u, v, 1)` lies on limb
//! `j` when `n_j . K^-1 p = 0`, so the pixel line is `l_j ~ K^-T n_j`, printed with
//! `a^2 + b^2 = 1` and the sign of `K^-T n_j`; conversely `n_j ~ K^T l_j`.

use super::model::Intrinsics;
use crate::error::{Result, SolverError};
use nalgebra::{Matrix3, Vector3};

/// One leg seen by the camera, in the camera frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegProjection {
    /// 0-based leg index.
    pub leg: usize,
    /// Base joint `A` (camera frame, m).
    pub base_joint: Vector3<f64>,
    /// Unit leg direction `u` (camera frame), from the base joint towards the platform joint.
    pub direction: Vector3<f64>,
    /// Leg length `q` (m).
    pub length: f64,
    /// Cylinder radius `r` (m).
    pub radius: f64,
    /// Distance `d` from the optical centre to the leg axis (m).
    pub distance: f64,
    /// `h^ = (A x u) / d`: normal of the plane through the optical centre and the axis.
    pub h_hat: Vector3<f64>,
    /// `w = u x h^`: from the optical centre towards the nearest axis point (depth).
    pub w: Vector3<f64>,
    /// `sin th = r / d`.
    pub sin_theta: f64,
    /// `cos th = sqrt(d^2 - r^2) / d`.
    pub cos_theta: f64,
    /// The unit limb-plane normals `[n1, n2]` (camera frame).
    pub normals: [Vector3<f64>; 2],
}

impl LegProjection {
    /// The limb planes of the cylinder of radius `r` around the axis through `a` along the unit
    /// `u` (camera frame), for the leg `leg` of length `length`. Fails when the optical centre
    /// is inside the cylinder (`d <= r`: no tangent plane exists).
    ///
    /// ```
    /// use legsight_solver::camera::LegProjection;
    /// use nalgebra::Vector3;
    /// let a = Vector3::new(0.1, 0.2, 1.5);
    /// let u = Vector3::new(0.0, -1.0, 0.2).normalize();
    /// let p = LegProjection::new(0, a, u, 0.4, 0.015).unwrap();
    /// for n in p.normals {
    ///     assert!(n.dot(&u).abs() < 1e-15);
    ///     assert!((n.dot(&a) + 0.015).abs() < 1e-15);
    /// }
    /// assert!(LegProjection::new(0, a * 1e-3, u, 0.4, 0.015).is_err());
    /// ```
    #[inline]
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(d > r)` also refuses NaN
    pub fn new(leg: usize, a: Vector3<f64>, u: Vector3<f64>, length: f64, r: f64) -> Result<Self> {
        let h = a.cross(&u);
        let d = h.norm();
        // `!(d > r)` also refuses NaN.
        if !(d > r) {
            return Err(SolverError::InvalidCamera(format!(
                "the camera is inside the cylinder of leg {} (distance {d:.6} m from its axis, radius {r} m)",
                leg + 1
            )));
        }
        let h_hat = h / d;
        let w = u.cross(&h_hat);
        let s = r / d;
        // sqrt(d^2 - r^2)/d = sqrt((1 - s)(1 + s)), without cancellation in d^2 - r^2.
        let c = ((1.0 - s) * (1.0 + s)).sqrt();
        let n1 = -c * h_hat - s * w;
        let n2 = c * h_hat - s * w;
        Ok(Self {
            leg,
            base_joint: a,
            direction: u,
            length,
            radius: r,
            distance: d,
            h_hat,
            w,
            sin_theta: s,
            cos_theta: c,
            normals: [n1, n2],
        })
    }

    /// `kappa = d / (2 r) = 1 / (2 sin th)`: the amplification of limb tilts into the depth
    /// error of the rebuilt direction (large: near-singular mapping).
    pub fn kappa(&self) -> f64 {
        self.distance / (2.0 * self.radius)
    }

    /// The point of limb `j` (0 or 1) beside the axis point `A + s u`: `A + s u + r n_j`.
    #[inline]
    pub fn limb_point(&self, j: usize, s: f64) -> Vector3<f64> {
        self.base_joint + self.direction * s + self.normals[j] * self.radius
    }

    /// The axis moment `h = A x u = d h^` (camera frame, about the optical centre).
    pub fn moment(&self) -> Vector3<f64> {
        self.h_hat * self.distance
    }
}

/// An image line `a u + b v + c = 0` in pixel coordinates, scaled to `a^2 + b^2 = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelLine(pub Vector3<f64>);

impl PixelLine {
    /// `[a, b, c]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.0.x, self.0.y, self.0.z]
    }

    /// Signed distance (px) of a pixel from the line.
    pub fn distance(&self, p: &nalgebra::Vector2<f64>) -> f64 {
        self.0.x * p.x + self.0.y * p.y + self.0.z
    }
}

impl Intrinsics {
    /// The pixel line of the plane through the optical centre with normal `n` (camera frame):
    /// `l ~ K^-T n`, scaled to `a^2 + b^2 = 1` with the sign of `K^-T n`. `None` when the
    /// plane is the focal plane (`n_x = n_y = 0`: no image line).
    #[inline]
    pub fn pixel_line(&self, n: &Vector3<f64>) -> Option<PixelLine> {
        let a = n.x / self.fx;
        let b = n.y / self.fy;
        let c = n.z - self.cx * a - self.cy * b;
        // |n| <= 1 and the focal lengths are validated: no overflow in a^2 + b^2.
        let s = (a * a + b * b).sqrt();
        (s > 0.0 && s.is_finite()).then(|| PixelLine(Vector3::new(a, b, c) / s))
    }

    /// The unit normal of the plane through the optical centre that projects to the pixel line
    /// `l` (any scale and sign): `n = K^T l / |K^T l|`. Fails when `l` is not a line: not
    /// finite, `a = b = 0`, or at infinity (farther than 1e12 px from the pixel origin).
    #[inline]
    pub fn normal_from_line(&self, l: &[f64; 3]) -> Result<Vector3<f64>> {
        let [a, b, c] = *l;
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            return Err(SolverError::InvalidLimbs(format!(
                "image line {l:?} is not finite"
            )));
        }
        // Scaled by the largest of |a|, |b| first: no overflow or underflow in the square.
        let big = a.abs().max(b.abs());
        let s = if big > 0.0 {
            let (x, y) = (a / big, b / big);
            big * (x * x + y * y).sqrt()
        } else {
            0.0
        };
        if s == 0.0 || c.abs() > 1e12 * s {
            return Err(SolverError::InvalidLimbs(format!(
                "image line {l:?} is not a line (a = b = 0, or farther than 1e12 px from the pixel origin)"
            )));
        }
        // Scaled first, so that huge or tiny coefficients neither overflow nor underflow.
        let (a, b, c) = (a / s, b / s, c / s);
        let g = Vector3::new(self.fx * a, self.fy * b, self.cx * a + self.cy * b + c);
        Ok(g / g.norm())
    }

    /// `dn/dl` at the pixel line `l`: with `g = K^T l`, `n = g/|g|`,
    /// `dn = (I - n n^T) K^T dl / |g|` (for `l` of any scale; the derivative is taken at `l`
    /// as given).
    pub fn normal_jacobian(&self, l: &Vector3<f64>) -> Matrix3<f64> {
        let kt = self.k().transpose();
        let g = kt * l;
        let gn = g.norm();
        let n = g / gn;
        (Matrix3::identity() - n * n.transpose()) * kt / gn
    }

    /// The pixel line `(a, b, c)` (`a^2 + b^2 = 1`) of the normalised line `(rho, theta)`
    /// (ViSP's convention, see [`rho_theta`]): the normal is [`normal_from_rho_theta`].
    pub fn line_from_rho_theta(&self, rho: f64, theta: f64) -> Option<PixelLine> {
        self.pixel_line(&normal_from_rho_theta(rho, theta))
    }

    /// ViSP's `(rho, theta)` of a pixel line (see [`rho_theta`]).
    pub fn rho_theta_of_line(&self, l: &[f64; 3]) -> Result<(f64, f64)> {
        Ok(rho_theta(&self.normal_from_line(l)?))
    }
}

/// ViSP's `(rho, theta)` of the limb plane with normal `n` (docs/camera.md): the normalised image
/// line `x cos theta + y sin theta - rho = 0`, with `(cos theta, sin theta, -rho) ~ n`. The
/// sign is ViSP's: `vpCylinder` orients its line vectors away from the cylinder, that is
/// `(cos theta, sin theta, -rho) = -n / |(n_x, n_y)|` for legsight's normals (`n . A < 0`), so
/// `theta = atan2(-n_y, -n_x)` in `(-pi, pi]` and `rho = n_z / |(n_x, n_y)|`. ViSP numbers the
/// two lines the other way round: limb 1 (`n1`) is ViSP's `line2` and limb 2 its `line1`.
pub fn rho_theta(n: &Vector3<f64>) -> (f64, f64) {
    let s = n.x.hypot(n.y);
    (n.z / s, (-n.y).atan2(-n.x))
}

/// The unit limb-plane normal (legsight's orientation) of ViSP's `(rho, theta)`:
/// `n = -(cos theta, sin theta, -rho) / sqrt(1 + rho^2)`.
pub fn normal_from_rho_theta(rho: f64, theta: f64) -> Vector3<f64> {
    let v = Vector3::new(-theta.cos(), -theta.sin(), rho);
    v / v.norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::Lcg;
    use approx::assert_relative_eq;
    use nalgebra::Vector2;

    fn intrinsics() -> Intrinsics {
        Intrinsics::new(1280, 1024, 1000.0, 980.0, 641.3, 507.9).unwrap()
    }

    fn random_unit(rng: &mut Lcg) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            let n = v.norm();
            if n > 0.1 && n < 1.0 {
                return v / n;
            }
        }
    }

    /// The identities of docs/camera.md to 1e-12: `n . u = 0`, `n . X = -r` on the axis, `|n| = 1`,
    /// `n1 x n2 = sin(2 th) u`, `h = r (n2 - n1) / |n1 x n2| = A x u`.
    #[test]
    fn limb_plane_identities() {
        let mut rng = Lcg(11);
        for _ in 0..2000 {
            let a = Vector3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(0.3, 3.0),
            );
            let u = random_unit(&mut rng);
            let r = rng.range(0.001, 0.05);
            let Ok(p) = LegProjection::new(0, a, u, 0.4, r) else {
                continue;
            };
            let [n1, n2] = p.normals;
            for n in [n1, n2] {
                assert!((n.norm() - 1.0).abs() < 1e-12);
                assert!(n.dot(&u).abs() < 1e-12);
                for s in [-0.5, 0.0, 0.3, 1.7] {
                    assert!((n.dot(&(a + u * s)) + r).abs() < 1e-12);
                }
            }
            let c = n1.cross(&n2);
            let s2 = 2.0 * p.sin_theta * p.cos_theta;
            assert_relative_eq!(c, u * s2, epsilon = 1e-12);
            assert_relative_eq!(c.normalize(), u, epsilon = 1e-12);
            let h = (n2 - n1) * (r / c.norm());
            assert_relative_eq!(h, a.cross(&u), epsilon = 1e-12);
            assert_relative_eq!(p.kappa(), p.distance / (2.0 * r), epsilon = 1e-12);
            // The limb points lie in their planes.
            for j in 0..2 {
                assert!(p.normals[j].dot(&p.limb_point(j, 0.2)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn camera_inside_the_cylinder_is_refused() {
        let u = Vector3::new(0.0, 0.0, 1.0);
        let e = LegProjection::new(2, Vector3::new(0.01, 0.0, 1.0), u, 0.4, 0.015).unwrap_err();
        assert!(
            e.to_string().contains("inside the cylinder of leg 3"),
            "{e}"
        );
        assert!(LegProjection::new(0, Vector3::zeros(), u, 0.4, 0.015).is_err());
        assert!(LegProjection::new(0, Vector3::new(f64::NAN, 0.0, 1.0), u, 0.4, 0.015).is_err());
    }

    /// Pixel line <-> normal <-> (rho, theta) round trips; pixels of limb points lie on the
    /// pixel lines.
    #[test]
    fn line_conversions_round_trip() {
        let k = intrinsics();
        let mut rng = Lcg(5);
        for _ in 0..1000 {
            let n = random_unit(&mut rng);
            let l = k.pixel_line(&n).unwrap();
            assert!((l.0.x.hypot(l.0.y) - 1.0).abs() < 1e-15);
            let back = k.normal_from_line(&l.to_array()).unwrap();
            assert_relative_eq!(back, n, epsilon = 1e-13);
            // Any scale and sign give the same plane (up to sign).
            let scaled = k.normal_from_line(&(l.0 * -37.5).into()).unwrap();
            assert_relative_eq!(scaled, -n, epsilon = 1e-13);
            let (rho, theta) = rho_theta(&n);
            assert!(theta > -std::f64::consts::PI && theta <= std::f64::consts::PI);
            assert_relative_eq!(normal_from_rho_theta(rho, theta), n, epsilon = 1e-13);
            let l2 = k.line_from_rho_theta(rho, theta).unwrap();
            assert_relative_eq!(l2.0, l.0, epsilon = 1e-12 * (1.0 + l.0.z.abs()));
            let (rho2, theta2) = k.rho_theta_of_line(&l.to_array()).unwrap();
            assert_relative_eq!(rho2, rho, epsilon = 1e-12 * (1.0 + rho.abs()));
            assert_relative_eq!(theta2, theta, epsilon = 1e-12);
            // A point of the plane in front of the camera projects onto the line.
            let t = n.cross(&random_unit(&mut rng)).normalize();
            let x = if t.z < 0.0 { -t } else { t };
            if x.z > 0.05 {
                let p = k.pixel(&x);
                assert!(l.distance(&p).abs() < 1e-9 * (1.0 + p.norm()));
                let m = k.normalised(&p);
                assert!(n.dot(&m).abs() < 1e-12 * m.norm());
                // The normalised line: x cos theta + y sin theta = rho.
                assert!(
                    (m.x * theta.cos() + m.y * theta.sin() - rho).abs() < 1e-9 * (1.0 + rho.abs())
                );
            }
        }
        for bad in [
            [0.0, 0.0, 1.0],
            [f64::NAN, 1.0, 0.0],
            [1e-300, 0.0, 1.0],
            [0.0, 0.0, 0.0],
        ] {
            assert!(k.normal_from_line(&bad).is_err(), "{bad:?}");
        }
        // Huge and tiny (but valid) coefficients.
        let n = Vector3::new(0.3, -0.5, 0.2).normalize();
        let l = k.pixel_line(&n).unwrap().0;
        for s in [1e-300, 1e300] {
            assert_relative_eq!(
                k.normal_from_line(&(l * s).into()).unwrap(),
                n,
                epsilon = 1e-13
            );
        }
        assert!(k.pixel_line(&Vector3::new(0.0, 0.0, 1.0)).is_none());
    }

    /// ViSP's `vpCylinder::projection`, written from its formulas: with the axis direction
    /// `u = (A, B, C)` and point `X0`, `s = 1/sqrt(|X0|^2 - R^2 - (u.X0)^2)`, the foot of the
    /// perpendicular `f = X0 - (u.X0) u` and `h = X0 x u`,
    /// `(cos theta_1, sin theta_1, -rho_1) ~ R s f - h` and `(.., -rho_2) ~ R s f + h`
    /// (positive factors): ViSP's line 2 is limb 1 and its line 1 is limb 2.
    #[test]
    fn rho_theta_is_visps() {
        let mut rng = Lcg(9);
        for _ in 0..500 {
            let a = Vector3::new(
                rng.range(-0.5, 0.5),
                rng.range(-0.5, 0.5),
                rng.range(0.5, 2.0),
            );
            let u = random_unit(&mut rng);
            let r = 0.02;
            let Ok(p) = LegProjection::new(0, a, u, 0.4, r) else {
                continue;
            };
            let zero = u.dot(&a);
            let s = 1.0 / (a.norm_squared() - r * r - zero * zero).sqrt();
            let f = a - u * zero;
            let h = a.cross(&u);
            // (limb, sign of h): limb 1 is ViSP's line 2, limb 2 its line 1.
            for (j, sign) in [(0usize, 1.0), (1usize, -1.0)] {
                let v = f * (r * s) + h * sign;
                let e = v.x.hypot(v.y);
                let rho = -v.z / e;
                let theta = v.y.atan2(v.x);
                let (rho_l, theta_l) = rho_theta(&p.normals[j]);
                assert_relative_eq!(rho_l, rho, epsilon = 1e-10 * (1.0 + rho.abs()));
                assert_relative_eq!(theta_l, theta, epsilon = 1e-10);
            }
        }
    }

    /// `dn/dl` against central differences.
    #[test]
    fn normal_jacobian_matches_finite_differences() {
        let k = intrinsics();
        let mut rng = Lcg(3);
        for _ in 0..200 {
            let n = random_unit(&mut rng);
            let Some(l) = k.pixel_line(&n) else { continue };
            let l = l.0;
            let jac = k.normal_jacobian(&l);
            let h = 1e-6;
            for c in 0..3 {
                let mut lp = l;
                let mut lm = l;
                lp[c] += h;
                lm[c] -= h;
                let np = k.normal_from_line(&lp.into()).unwrap();
                let nm = k.normal_from_line(&lm.into()).unwrap();
                let fd = (np - nm) / (2.0 * h);
                let col = jac.column(c).into_owned();
                assert!(
                    (fd - col).norm() < 1e-6 * (1.0 + col.norm()),
                    "{fd} vs {col}"
                );
            }
        }
        let _ = Vector2::new(0.0, 0.0);
    }
}
