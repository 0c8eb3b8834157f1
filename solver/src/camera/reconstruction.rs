//! Reconstruction (docs/camera.md): two limb lines of a leg to its direction `u` and its Plucker line.
//!
//! With unit limb-plane normals `n1`, `n2` (from the pixel lines, `n ~ K^T l`),
//! `n1 x n2 = (-c h^ - s w) x (c h^ - s w) = 2 s c (h^ x w) = sin(2 th) u`, so
//! `u = unit(n1 x n2)`: the direction of the intersection of the two limb planes, the
//! vanishing point of the two limbs. A measured line carries no orientation, so each normal is
//! first oriented by the calibrated geometry (`n . A < 0`, `A` the base joint in the camera
//! frame: the cylinder lies on the negative side of both planes), then `u` is given the sign
//! that points from the base towards the platform (`u . z_base > 0`; refused when
//! `|u . z_base| < 1e-9`), and the limbs are labelled so that `n1 x n2 = +sin(2 th) u`. The axis
//! moment about the optical centre is `h = r (n2 - n1) / |n1 x n2|` (`n2 - n1 = 2 c h^` and
//! `h = d h^`); in the base frame the Plucker line is `(u_b, m_b)` with `u_b = R u` and
//! `m_b = R h + eye x u_b`, the moment about the base origin (`A x u` of eq. 5).
//!
//! The two lines are never intersected in pixel coordinates: they are parallel when `u` is
//! parallel to the image plane, where the normal form has no singularity.

use super::model::Camera;
use crate::error::{Result, SolverError};
use crate::hidden::{self, HiddenFk};
use crate::legs::LegTriple;
use crate::robot::Robot;
use nalgebra::{Matrix3, Vector3};

/// `|u . z_base|` below which the sign of a rebuilt direction is undetermined (docs/camera.md).
pub const HORIZONTAL_TOLERANCE: f64 = 1e-9;

/// A Plucker line: unit direction and moment about the frame origin (`m = X x u` for any point
/// `X` of the line).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PluckerLine {
    /// Unit direction.
    pub direction: Vector3<f64>,
    /// Moment about the origin (m).
    pub moment: Vector3<f64>,
}

impl PluckerLine {
    /// The point of the line nearest to the origin: `u x m`.
    pub fn nearest_point(&self) -> Vector3<f64> {
        self.direction.cross(&self.moment)
    }
}

/// A leg rebuilt from its two limbs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rebuilt {
    /// The leg direction `u` in the base frame.
    pub direction: Vector3<f64>,
    /// The leg direction in the camera frame.
    pub direction_camera: Vector3<f64>,
    /// The oriented, labelled unit limb normals `[n1, n2]` (camera frame).
    pub normals: [Vector3<f64>; 2],
    /// `|n1 x n2| = sin(2 th)`.
    pub sin_2theta: f64,
    /// The leg axis in the camera frame (moment `h` about the optical centre).
    pub line_camera: PluckerLine,
    /// The leg axis in the base frame (moment about the base origin).
    pub line_base: PluckerLine,
}

/// A leg axis rebuilt from two limb normals, in the camera frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraAxis {
    /// Unit direction `u`, from the base towards the platform.
    pub direction: Vector3<f64>,
    /// The oriented, labelled limb normals `[n1, n2]` (`n1 x n2 = +sin(2 th) u`).
    pub normals: [Vector3<f64>; 2],
    /// `|n1 x n2| = sin(2 th)`.
    pub sin_2theta: f64,
    /// The moment `h = r (n2 - n1) / |n1 x n2|` about the optical centre.
    pub moment: Vector3<f64>,
}

/// Rebuilds a leg from two unit limb normals (camera frame, any sign and order), the base joint
/// `a` (camera frame), the radius `r` and the base `z` axis in the camera frame.
#[inline]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > t)` on purpose: NaN must be refused
pub fn rebuild_from_normals(
    normals: [Vector3<f64>; 2],
    a: &Vector3<f64>,
    r: f64,
    z_base: &Vector3<f64>,
) -> Result<CameraAxis> {
    let orient = |n: Vector3<f64>| if n.dot(a) > 0.0 { -n } else { n };
    let mut n1 = orient(normals[0]);
    let mut n2 = orient(normals[1]);
    let c = n1.cross(&n2);
    let s2 = c.norm();
    if !(s2 > 1e-14) {
        return Err(SolverError::InvalidLimbs(
            "the two limbs are the same line: no direction can be rebuilt".into(),
        ));
    }
    let mut u = c / s2;
    let uz = u.dot(z_base);
    if !(uz.abs() >= HORIZONTAL_TOLERANCE) {
        return Err(SolverError::InvalidLimbs(format!(
            "the rebuilt direction is horizontal (|u . z_base| = {:.1e} < 1e-9): its sign is undetermined",
            uz.abs()
        )));
    }
    if uz < 0.0 {
        u = -u;
        std::mem::swap(&mut n1, &mut n2);
    }
    let h = (n2 - n1) * (r / s2);
    Ok(CameraAxis {
        direction: u,
        normals: [n1, n2],
        sin_2theta: s2,
        moment: h,
    })
}

impl Camera {
    /// The base `z` axis in the camera frame.
    pub fn base_z_in_camera(&self) -> Vector3<f64> {
        let r = &self.pose.rotation;
        Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)])
    }

    /// Rebuilds leg `leg` (0-based) of `robot` from the pixel lines of its two limbs (any scale,
    /// sign and order): unit normals `n ~ K^T l`, oriented by the calibrated base joint, then
    /// [`rebuild_from_normals`].
    ///
    /// ```
    /// use legsight_solver::camera::Camera;
    /// use legsight_solver::{Pose, Robot, kinematics};
    /// let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
    /// let pose = Pose::from_position(-0.1, 0.1, 0.3);
    /// let scene = camera.scene(&robot, &pose).unwrap();
    /// let lines = scene.pixel_lines(2).unwrap().map(|l| l.to_array());
    /// let rebuilt = camera.rebuild(&robot, 2, &[lines[1], lines[0]]).unwrap();
    /// let u = kinematics::inverse(&robot, &pose).unwrap().directions[2];
    /// assert!((rebuilt.direction - u).norm() < 1e-12);
    /// ```
    pub fn rebuild(&self, robot: &Robot, leg: usize, lines: &[[f64; 3]; 2]) -> Result<Rebuilt> {
        let k = &self.intrinsics;
        let name = |j: usize| format!("limb {} of leg {}", j + 1, leg + 1);
        let n1 = k
            .normal_from_line(&lines[0])
            .map_err(|e| SolverError::InvalidLimbs(format!("{}: {}", name(0), strip(&e))))?;
        let n2 = k
            .normal_from_line(&lines[1])
            .map_err(|e| SolverError::InvalidLimbs(format!("{}: {}", name(1), strip(&e))))?;
        let a = self.pose.point_to_camera(&robot.base_point(leg));
        let r = self.leg_radii[leg];
        let axis = rebuild_from_normals([n1, n2], &a, r, &self.base_z_in_camera())
            .map_err(|e| SolverError::InvalidLimbs(format!("leg {}: {}", leg + 1, strip(&e))))?;
        let (u, h) = (axis.direction, axis.moment);
        let ub = self.pose.vector_to_base(&u);
        let mb = self.pose.vector_to_base(&h) + self.pose.position.cross(&ub);
        Ok(Rebuilt {
            direction: ub,
            direction_camera: u,
            normals: axis.normals,
            sin_2theta: axis.sin_2theta,
            line_camera: PluckerLine {
                direction: u,
                moment: h,
            },
            line_base: PluckerLine {
                direction: ub,
                moment: mb,
            },
        })
    }

    /// Rebuilds the three observed directions (base frame) of `legs` from their limbs
    /// (`limbs[m]`: the two pixel lines of leg `legs.0[m]`).
    pub fn rebuild_directions(
        &self,
        robot: &Robot,
        legs: LegTriple,
        limbs: &[[[f64; 3]; 2]; 3],
    ) -> Result<[Vector3<f64>; 3]> {
        let mut out = [Vector3::zeros(); 3];
        for m in 0..3 {
            out[m] = self.rebuild(robot, legs.0[m], &limbs[m])?.direction;
        }
        Ok(out)
    }

    /// The hidden forward model (all 8 assembly modes) from the limbs of three observed legs:
    /// [`Camera::rebuild_directions`], then [`hidden::solve`].
    pub fn solve_from_limbs(
        &self,
        robot: &Robot,
        legs: LegTriple,
        limbs: &[[[f64; 3]; 2]; 3],
    ) -> Result<HiddenFk> {
        let d = self.rebuild_directions(robot, legs, limbs)?;
        hidden::solve(robot, legs, &d)
    }
}

/// `du/d(n1, n2)` at unit normals with `u = (n1 x n2)/|n1 x n2|`:
/// `du = (I - u u^T)(-[n2]x dn1 + [n1]x dn2) / |n1 x n2|` (docs/camera.md). Returns the blocks
/// `(J1, J2)`.
pub fn direction_jacobian(n1: &Vector3<f64>, n2: &Vector3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let c = n1.cross(n2);
    let s2 = c.norm();
    let u = c / s2;
    let p = (Matrix3::identity() - u * u.transpose()) / s2;
    (-p * skew(n2), p * skew(n1))
}

pub(crate) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The message of an error without its `invalid limbs: ` prefix.
fn strip(e: &SolverError) -> String {
    match e {
        SolverError::InvalidLimbs(m) => m.clone(),
        other => other.to_string(),
    }
}

/// Limb lines as written on the command line: `a,b,c;a,b,c|a,b,c;a,b,c|a,b,c;a,b,c` (three
/// legs separated by `|`, the two limbs of a leg by `;`). Only the syntax is checked here.
///
/// ```
/// use legsight_solver::camera::parse_limbs;
/// let l = parse_limbs("1,0,-5;1,0,-9|0,1,-3;0,1,-8|1,1,0;1,-1,0").unwrap();
/// assert_eq!(l[1][0], [0.0, 1.0, -3.0]);
/// assert!(parse_limbs("1,0,-5;1,0,-9|0,1,-3").is_err());
/// ```
pub fn parse_limbs(text: &str) -> Result<Vec<[[f64; 3]; 2]>> {
    let bad = SolverError::InvalidLimbs;
    let legs: Vec<&str> = text.split('|').collect();
    if legs.len() != 3 {
        return Err(bad(format!(
            "--limbs needs the limbs of 3 legs separated by '|', got {}",
            legs.len()
        )));
    }
    legs.iter()
        .enumerate()
        .map(|(m, leg)| {
            let lines: Vec<&str> = leg.split(';').collect();
            if lines.len() != 2 {
                return Err(bad(format!(
                    "observed leg {} needs 2 limb lines separated by ';', got {} in '{}'",
                    m + 1,
                    lines.len(),
                    leg.trim()
                )));
            }
            let mut out = [[0.0; 3]; 2];
            for (j, line) in lines.iter().enumerate() {
                let v: Vec<f64> = line
                    .split(',')
                    .map(|s| {
                        s.trim().parse::<f64>().map_err(|_| {
                            bad(format!("'{}' is not a number in limbs '{text}'", s.trim()))
                        })
                    })
                    .collect::<Result<_>>()?;
                if v.len() != 3 {
                    return Err(bad(format!(
                        "a limb line needs 3 coefficients a,b,c, got {} in '{}'",
                        v.len(),
                        line.trim()
                    )));
                }
                out[j] = [v[0], v[1], v[2]];
            }
            Ok(out)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::model::{CameraPose, Intrinsics};
    use crate::camera::projection::LegProjection;
    use crate::kinematics;
    use crate::testutil::{Lcg, RandomPose};
    use crate::{LegSet, Pose};
    use approx::assert_relative_eq;

    fn unit(rng: &mut Lcg) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            if v.norm() > 0.2 && v.norm() < 1.0 {
                return v.normalize();
            }
        }
    }

    #[test]
    fn direction_jacobian_matches_finite_differences() {
        let mut rng = Lcg(21);
        for _ in 0..300 {
            let a = Vector3::new(
                rng.range(-0.5, 0.5),
                rng.range(-0.5, 0.5),
                rng.range(0.5, 2.0),
            );
            let u = unit(&mut rng);
            let Ok(p) = LegProjection::new(0, a, u, 0.4, rng.range(0.005, 0.05)) else {
                continue;
            };
            let [n1, n2] = p.normals;
            let (j1, j2) = direction_jacobian(&n1, &n2);
            let f = |a: &Vector3<f64>, b: &Vector3<f64>| a.cross(b).normalize();
            let h = 1e-7;
            for c in 0..3 {
                let mut e = Vector3::zeros();
                e[c] = h;
                let fd1 = (f(&(n1 + e), &n2) - f(&(n1 - e), &n2)) / (2.0 * h);
                let fd2 = (f(&n1, &(n2 + e)) - f(&n1, &(n2 - e))) / (2.0 * h);
                let c1 = j1.column(c).into_owned();
                let c2 = j2.column(c).into_owned();
                assert!((fd1 - c1).norm() < 1e-5 * (1.0 + c1.norm()), "{fd1} {c1}");
                assert!((fd2 - c2).norm() < 1e-5 * (1.0 + c2.norm()), "{fd2} {c2}");
            }
        }
    }

    /// On noiseless lines: `u = unit(n1 x n2)` and `h = r (n2 - n1)/|n1 x n2| = A x u`,
    /// whatever the order and sign of the lines.
    #[test]
    fn noiseless_lines_rebuild_exactly() {
        let robot = Robot::deltalab();
        let camera = Camera::deltalab();
        let mut rng = Lcg(2);
        for _ in 0..300 {
            let pose = rng.pose_within(0.15, (0.25, 0.45), 0.2, 0.3);
            let scene = camera.scene(&robot, &pose).unwrap();
            let state = kinematics::inverse(&robot, &pose).unwrap();
            for leg in 0..6 {
                let lines = scene.pixel_lines(leg).unwrap().map(|l| l.to_array());
                let swapped = [lines[1].map(|v| -2.5 * v), lines[0].map(|v| 1e3 * v)];
                for ls in [lines, swapped] {
                    let rb = camera.rebuild(&robot, leg, &ls).unwrap();
                    assert_relative_eq!(rb.direction, state.directions[leg], epsilon = 1e-12);
                    let p = scene.projection(leg);
                    assert_relative_eq!(rb.normals[0], p.normals[0], epsilon = 1e-12);
                    assert_relative_eq!(rb.normals[1], p.normals[1], epsilon = 1e-12);
                    assert_relative_eq!(rb.line_camera.moment, p.moment(), epsilon = 1e-12);
                    let m = robot.base_point(leg).cross(&state.directions[leg]);
                    assert_relative_eq!(rb.line_base.moment, m, epsilon = 1e-12);
                    // The platform joint lies on the rebuilt base-frame line.
                    let b = state.platform_points[leg];
                    assert!(
                        (b.cross(&rb.line_base.direction) - rb.line_base.moment).norm() < 1e-12
                    );
                }
            }
        }
    }

    /// A leg parallel to the image plane: its limbs are parallel image lines (no vanishing
    /// point), and it still rebuilds exactly.
    #[test]
    fn leg_parallel_to_the_image_plane() {
        let robot = Robot::deltalab();
        let pose = Pose::from_position(0.02, -0.03, 0.33);
        let state = kinematics::inverse(&robot, &pose).unwrap();
        let leg = 3;
        let u = state.directions[leg];
        let mid = (robot.base_point(leg) + state.platform_points[leg]) * 0.5;
        // Optical axis orthogonal to u, looking at the leg's middle from 1.5 m.
        let side = u.cross(&Vector3::z()).normalize();
        let axis = u.cross(&side).normalize();
        let eye = mid - axis * 1.5;
        let camera = Camera::new(
            Intrinsics::new(1280, 1024, 1000.0, 1000.0, 639.5, 511.5).unwrap(),
            CameraPose::look_at(eye.into(), mid.into(), [0.0, 0.0, 1.0]).unwrap(),
            [0.015; 6],
            (0.0, 1.0),
            20.0,
        )
        .unwrap();
        let scene = camera.scene(&robot, &pose).unwrap();
        let p = scene.projection(leg);
        assert!(p.direction.z.abs() < 1e-12, "u_c = {}", p.direction);
        let lines = scene.pixel_lines(leg).unwrap().map(|l| l.to_array());
        // Parallel image lines: a1 b2 - a2 b1 = 0.
        let cross = lines[0][0] * lines[1][1] - lines[0][1] * lines[1][0];
        assert!(cross.abs() < 1e-12, "{cross}");
        let rb = camera.rebuild(&robot, leg, &lines).unwrap();
        assert_relative_eq!(rb.direction, u, epsilon = 1e-12);
        assert!(scene.visibility(leg).observable);
    }

    #[test]
    fn bad_lines_are_refused() {
        let robot = Robot::deltalab();
        let camera = Camera::deltalab();
        let good = camera
            .scene(&robot, &Pose::from_position(0.0, 0.0, 0.3))
            .unwrap()
            .pixel_lines(0)
            .unwrap()
            .map(|l| l.to_array());
        let e = camera
            .rebuild(&robot, 0, &[[0.0, 0.0, 3.0], good[1]])
            .unwrap_err();
        assert!(e.to_string().contains("limb 1 of leg 1: image line"), "{e}");
        assert!(e.to_string().contains("not a line"), "{e}");
        let e = camera.rebuild(&robot, 0, &[good[0], good[0]]).unwrap_err();
        assert!(e.to_string().contains("same line"), "{e}");
        let e = camera
            .rebuild(&robot, 4, &[good[0], [f64::NAN, 1.0, 0.0]])
            .unwrap_err();
        assert!(e.to_string().contains("limb 2 of leg 5"), "{e}");
        // A direction orthogonal to the base z axis.
        let zc = camera.base_z_in_camera();
        let t = zc.cross(&Vector3::x()).normalize();
        let n1 = t.cross(&zc).normalize();
        let n2 = (n1 + zc * 0.3).normalize();
        let e =
            rebuild_from_normals([n1, n2], &Vector3::new(0.0, 0.0, 1.0), 0.01, &zc).unwrap_err();
        assert!(e.to_string().contains("horizontal"), "{e}");
    }

    /// Project -> rebuild -> hidden FK recovers the pose, for every triple at random poses.
    #[test]
    fn project_rebuild_fk_recovers_the_pose() {
        let robot = Robot::deltalab();
        let camera = Camera::deltalab();
        let mut rng = Lcg(77);
        let mut worst: f64 = 0.0;
        for _ in 0..25 {
            let pose = rng.pose_within(0.12, (0.27, 0.43), 0.15, 0.25);
            let scene = camera.scene(&robot, &pose).unwrap();
            let lines: Vec<[[f64; 3]; 2]> = (0..6)
                .map(|l| scene.pixel_lines(l).unwrap().map(|x| x.to_array()))
                .collect();
            for set in LegSet::all_of_size(3).unwrap() {
                let legs = set.as_triple().unwrap();
                let limbs = legs.0.map(|l| lines[l]);
                let fk = camera.solve_from_limbs(&robot, legs, &limbs).unwrap();
                let best = fk
                    .real_solutions()
                    .filter_map(|s| s.pose)
                    .map(|p| p.distance_to(&pose).max(p.angle_to(&pose)))
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(best);
                assert!(best < 1e-9, "legs {legs} at {pose}: {best:e}");
            }
        }
        assert!(worst < 1e-9);
    }

    #[test]
    fn limbs_parse() {
        assert!(parse_limbs("1,0,-5;1,0,-9|0,1,-3;0,1,-8|1,1,0;1,-1").is_err());
        assert!(parse_limbs("1,0,-5;1,0,-9;3,3,3|0,1,-3;0,1,-8|1,1,0;1,-1,0").is_err());
        assert!(parse_limbs("1,0,x;1,0,-9|0,1,-3;0,1,-8|1,1,0;1,-1,0").is_err());
        assert!(parse_limbs("").is_err());
    }
}
