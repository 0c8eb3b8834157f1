//! Rigid fits: the pose that carries platform-frame points onto measured base-frame points.

use crate::pose::Pose;
use nalgebra::{Matrix3, Vector3};

/// The orthonormal frame `F_X = (e_1, e_2, e_3)` of a triangle `X` (`e_1` along `X_1 - X_0`,
/// `e_3` along the normal `(X_1 - X_0) x (X_2 - X_0)`, `e_2 = e_3 x e_1`) and its centroid: the
/// half of [`fit_triangle`] that depends on one triangle only, computed once when the same
/// platform triangle is fitted to several base triangles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleFrame {
    /// `F_X` as the columns `(e_1, e_2, e_3)`.
    pub frame: Matrix3<f64>,
    /// `(X_0 + X_1 + X_2) / 3`.
    pub centroid: Vector3<f64>,
}

impl TriangleFrame {
    /// The frame of `x`; `None` for a collinear (or non-finite) triangle.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` on purpose: NaN must be rejected
    pub fn of(x: &[Vector3<f64>; 3]) -> Option<Self> {
        let a = x[1] - x[0];
        let n = a.cross(&(x[2] - x[0]));
        let (an, nn) = (a.norm(), n.norm());
        if !(an > 0.0 && nn > 1e-300 && nn.is_finite()) {
            return None;
        }
        let e1 = a / an;
        let e3 = n / nn;
        let e2 = e3.cross(&e1);
        Some(Self {
            frame: Matrix3::from_columns(&[e1, e2, e3]),
            centroid: (x[0] + x[1] + x[2]) / 3.0,
        })
    }

    /// The pose `(p, R)` taking this (platform) triangle onto `base` ([`fit_triangle`]).
    pub fn fit_to(&self, base: &[Vector3<f64>; 3]) -> Option<Pose> {
        let fb = Self::of(base)?;
        let r = fb.frame * self.frame.transpose();
        Some(Pose::from_rotation_matrix(
            fb.centroid - r * self.centroid,
            &r,
        ))
    }
}

/// The pose `(p, R)` with `B_m = p + R P_m` for a rigid triangle: `R = F_B F_P^T` where `F_X` is the
/// orthonormal frame `(e_1, e_2, e_3)` of triangle `X` ([`TriangleFrame`]), and
/// `p = mean(B) - R mean(P)`. Exact when the two triangles are congruent; `None` for a collinear
/// triangle.
pub fn fit_triangle(platform: &[Vector3<f64>; 3], base: &[Vector3<f64>; 3]) -> Option<Pose> {
    TriangleFrame::of(platform)?.fit_to(base)
}

/// Least-squares rigid fit (Kabsch): minimises `sum |p + R P_m - B_m|^2` over rotations `R` by
/// the SVD of the cross-covariance `H = sum (P_m - P_c)(B_m - B_c)^T`, `R = V diag(1, 1, d) U^T`,
/// `d = sign det(V U^T)`. `None` when fewer than three points or the SVD fails.
pub fn fit_points(platform: &[Vector3<f64>], base: &[Vector3<f64>]) -> Option<Pose> {
    if platform.len() < 3 || platform.len() != base.len() {
        return None;
    }
    let n = platform.len() as f64;
    let cp = platform.iter().sum::<Vector3<f64>>() / n;
    let cb = base.iter().sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (p, b) in platform.iter().zip(base) {
        h += (p - cp) * (b - cb).transpose();
    }
    let svd = h.try_svd(true, true, 1e-15, 100)?;
    let u = svd.u?;
    let vt = svd.v_t?;
    let v = vt.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
    Some(Pose::from_rotation_matrix(cb - r * cp, &r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn fits_recover_the_pose() {
        let pose = Pose::new(
            Vector3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        );
        let pts = [
            Vector3::new(0.1, 0.0, 0.0),
            Vector3::new(-0.05, 0.08, 0.0),
            Vector3::new(-0.04, -0.09, 0.01),
            Vector3::new(0.02, 0.03, -0.05),
        ];
        let b: Vec<_> = pts.iter().map(|p| pose.transform_point(p)).collect();
        let tri = fit_triangle(&[pts[0], pts[1], pts[2]], &[b[0], b[1], b[2]]).unwrap();
        assert!(tri.distance_to(&pose) < 1e-14 && tri.angle_to(&pose) < 1e-12);
        let ls = fit_points(&pts, &b).unwrap();
        assert!(ls.distance_to(&pose) < 1e-12 && ls.angle_to(&pose) < 1e-10);
        let z = Vector3::zeros();
        assert!(fit_triangle(&[z, z, z], &[z, z, z]).is_none());
    }
}
