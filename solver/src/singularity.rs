//! Singularities of the hidden robot of an observed leg set (the paper's Section III.C).
//!
//! For the observed legs `n` of a set of `k = 3..6` legs at a pose, the hidden robot maps the
//! platform twist about its own origin, `tau = (v_C, w)` (velocity of the platform origin `C`
//! and angular velocity, base frame), to the leg-direction rates
//!
//! `u_dot_n = (1/q_n) (I - u_n u_n^T) (v_C + w x r_n)`,  `r_n = R ^eB_n = B_n - C`,
//!
//! which is `-M_n^T` of eq. 10 re-expressed for a twist about the platform origin. Each such
//! 3x6 block has rank 2 (its range is the tangent plane of `u_n`), so it is projected on a
//! right-handed tangent basis `E_n = [e1_n, e2_n]` (`e1_n x e2_n = u_n`, see [`tangent_basis`]):
//! row `e` of leg `n` of the *reduced* Jacobian `J` (2k x 6) is `(1/q_n) [e^T, (r_n x e)^T]`.
//!
//! - **Type 1**: some `q_n = 0` (the direction of leg `n` is undefined). Reported with the
//!   minimal observed leg length.
//! - **Type 2**: `J` loses rank (for three legs: the planes normal to `u_1, u_2, u_3` through
//!   the `B_n` and the plane of the `B_n` meet in a point).
//!
//! **Proximity measure.** `J` is not dimensionally homogeneous (its translational columns are in
//! 1/m, its angular ones unitless) and its rows carry the factor `1/q_n`, which blows up near a
//! Type 1 configuration rather than signalling a Type 2 one. The measure therefore uses the
//! homogeneous matrix
//!
//! `H = Q J diag(I_3, I_3 / L)`, rows `[e^T, (r_n x e)^T / L]`,
//!
//! with `Q = diag(q_n)` and `L` = [`Robot::scale`] (the largest attachment-point radius, 0.27 m
//! for DeltaLab): `|r_n| <= L`, so the angular entries are of the same (unit) size as the
//! translational ones. `H` has the rank of `J` whenever every `q_n > 0`, its entries are
//! unitless and do not depend on the leg lengths, and neither on where the base frame is. The
//! **singularity distance** is its inverse condition number `sigma_min(H) / sigma_max(H)`, in
//! `[0, 1]`: 0 on the Type 2 locus, independent of the unit of length and of the number of legs'
//! overall scale. For three legs, `det H` does not depend on the choice of the (right-handed)
//! tangent bases and changes sign across the Type 2 locus ([`SingularityReport::det_h`]); maps
//! use that sign change to draw the locus.

use crate::error::{Result, SolverError};
use crate::legs::LegSet;
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix6, SMatrix, Vector3};

/// A leg shorter than `TYPE1_TOLERANCE * L` is a Type 1 singularity (its direction is undefined).
pub const TYPE1_TOLERANCE: f64 = 1e-12;

/// An inverse condition number of `H` below this is a Type 2 singularity: `J` is treated as rank
/// deficient and accuracy figures are infinite.
pub const TYPE2_TOLERANCE: f64 = 1e-12;

/// The homogeneous Jacobian `H` (zero-padded to 12 rows) of at most six observed legs.
pub type PaddedJacobian = SMatrix<f64, 12, 6>;

/// A right-handed orthonormal basis `(e1, e2)` of the plane orthogonal to the unit vector `u`
/// (`e1 x e2 = u`). `e1` is `u x a` normalised, `a` the coordinate axis least aligned with `u`.
pub fn tangent_basis(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if u.x.abs() <= u.y.abs() && u.x.abs() <= u.z.abs() {
        Vector3::x()
    } else if u.y.abs() <= u.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = u.cross(&a).normalize();
    let e2 = u.cross(&e1);
    (e1, e2)
}

/// The observed legs at one pose: everything the singularity and accuracy analyses need.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservedJacobian {
    /// Number of observed legs `k`.
    pub k: usize,
    /// `H` (rows `2n, 2n+1` belong to the `n`-th observed leg; rows `2k..12` are zero).
    pub h: PaddedJacobian,
    /// Observed leg lengths `q_n` (entries `k..6` are zero).
    pub lengths: [f64; 6],
    /// Characteristic length `L` used for the angular columns.
    pub scale: f64,
}

impl ObservedJacobian {
    /// Builds `H` for the observed `legs` at `pose`. Fails on a non-finite pose and on a Type 1
    /// singularity (some `q_n <= TYPE1_TOLERANCE * L`) with [`SolverError::Degenerate`].
    pub fn new(robot: &Robot, legs: &LegSet, pose: &Pose) -> Result<Self> {
        check_pose(pose)?;
        let l = robot.scale();
        let rot = pose.rotation();
        let mut h = PaddedJacobian::zeros();
        let mut lengths = [0.0; 6];
        for (slot, &leg) in legs.indices().iter().enumerate() {
            let r = rot * robot.platform_point(leg);
            let d = pose.position + r - robot.base_point(leg);
            let q = d.norm();
            if q <= TYPE1_TOLERANCE * l {
                return Err(SolverError::Degenerate(format!(
                    "leg {} has zero length at pose {pose} (Type 1 singularity)",
                    leg + 1
                )));
            }
            let u = d / q;
            let (e1, e2) = tangent_basis(&u);
            for (row, e) in [(2 * slot, e1), (2 * slot + 1, e2)] {
                let m = r.cross(&e) / l;
                for c in 0..3 {
                    h[(row, c)] = e[c];
                    h[(row, 3 + c)] = m[c];
                }
            }
            lengths[slot] = q;
        }
        Ok(Self {
            k: legs.len(),
            h,
            lengths,
            scale: l,
        })
    }

    /// `H` of a triple as a square matrix.
    pub fn square(&self) -> Option<Matrix6<f64>> {
        (self.k == 3).then(|| self.h.fixed_view::<6, 6>(0, 0).into_owned())
    }
}

fn check_pose(pose: &Pose) -> Result<()> {
    let q = pose.orientation.quaternion();
    if pose
        .position
        .iter()
        .chain(q.coords.iter())
        .any(|v| !v.is_finite())
    {
        return Err(SolverError::InvalidPose(format!(
            "pose {pose} is not finite"
        )));
    }
    Ok(())
}

/// Singularity analysis of one observed leg set at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityReport {
    /// Smallest observed leg length `min q_n` (m).
    pub min_leg_length: f64,
    /// 1-based number of the shortest observed leg.
    pub shortest_leg: usize,
    /// Type 1 singularity: `min q_n <= TYPE1_TOLERANCE * L`.
    pub type1: bool,
    /// Smallest singular value of the homogeneous `H` (unitless).
    pub sigma_min: f64,
    /// Largest singular value of `H`.
    pub sigma_max: f64,
    /// `sigma_min / sigma_max` in `[0, 1]` (0 at a singularity of either type).
    pub distance: f64,
    /// Type 2 singularity: `distance < TYPE2_TOLERANCE`.
    pub type2: bool,
    /// `det H` for three legs (changes sign across the Type 2 locus), `None` otherwise.
    pub det_h: Option<f64>,
}

/// Full singularity analysis (Type 1, Type 2, distance) of `legs` at `pose`.
///
/// A Type 1 configuration is reported (not refused): `type1 = true`, `distance = 0`.
///
/// ```
/// use legsight_solver::{LegSet, Pose, Robot, singularity};
/// let r = singularity::analyse(&Robot::deltalab(), &LegSet::parse("1,3,5").unwrap(),
///     &Pose::from_position(0.0, 0.0, 0.4)).unwrap();
/// assert!(!r.type1 && !r.type2 && r.distance > 0.0 && r.distance <= 1.0);
/// ```
pub fn analyse(robot: &Robot, legs: &LegSet, pose: &Pose) -> Result<SingularityReport> {
    check_pose(pose)?;
    let l = robot.scale();
    let rot = pose.rotation();
    let (mut min_q, mut shortest) = (f64::INFINITY, 0);
    for &leg in legs.indices() {
        let q = (pose.position + rot * robot.platform_point(leg) - robot.base_point(leg)).norm();
        if q < min_q {
            min_q = q;
            shortest = leg + 1;
        }
    }
    if min_q <= TYPE1_TOLERANCE * l {
        return Ok(SingularityReport {
            min_leg_length: min_q,
            shortest_leg: shortest,
            type1: true,
            sigma_min: 0.0,
            sigma_max: 0.0,
            distance: 0.0,
            type2: false,
            det_h: None,
        });
    }
    let jac = ObservedJacobian::new(robot, legs, pose)?;
    let (sigma_min, sigma_max, det_h) = match jac.square() {
        Some(h) => {
            let s = h.singular_values();
            (s.min(), s.max(), Some(h.determinant()))
        }
        None => {
            let s = jac.h.singular_values();
            (s.min(), s.max(), None)
        }
    };
    let distance = if sigma_max > 0.0 {
        sigma_min / sigma_max
    } else {
        0.0
    };
    Ok(SingularityReport {
        min_leg_length: min_q,
        shortest_leg: shortest,
        type1: false,
        sigma_min,
        sigma_max,
        distance,
        type2: distance < TYPE2_TOLERANCE,
        det_h,
    })
}

/// The singularity distance `sigma_min(H) / sigma_max(H)` in `[0, 1]` of `legs` at `pose`
/// (0 at a Type 1 or Type 2 singularity); see the module documentation for the choice of `H`.
/// Costs one IK of the observed legs and the singular values of a 6x6 (three legs) or 12x6
/// matrix: about a microsecond.
///
/// ```
/// use legsight_solver::{LegSet, Pose, Robot, singularity::singularity_distance};
/// let robot = Robot::deltalab();
/// let pose = Pose::from_position(0.0, -0.06, 0.4);
/// let d = singularity_distance(&robot, &LegSet::parse("1,2,5").unwrap(), &pose).unwrap();
/// assert!(d > 0.0 && d <= 1.0);
/// ```
pub fn singularity_distance(robot: &Robot, legs: &LegSet, pose: &Pose) -> Result<f64> {
    Ok(analyse(robot, legs, pose)?.distance)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{inverse, m_transpose};
    use approx::assert_relative_eq;
    use nalgebra::{UnitQuaternion, Vector6};

    fn pose() -> Pose {
        Pose::new(
            Vector3::new(0.02, -0.03, 0.35),
            UnitQuaternion::from_euler_angles(0.1, -0.05, 0.2),
        )
    }

    #[test]
    fn tangent_basis_is_right_handed() {
        for u in [
            Vector3::new(0.3, -0.2, 0.9).normalize(),
            Vector3::x(),
            Vector3::new(0.0, -1.0, 0.0),
            Vector3::new(1.0, 1.0, 1.0).normalize(),
        ] {
            let (e1, e2) = tangent_basis(&u);
            assert_relative_eq!(e1.cross(&e2), u, epsilon = 1e-15);
            assert!(e1.dot(&u).abs() < 1e-15 && (e1.norm() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn reduced_jacobian_matches_eq10_and_finite_differences() {
        let robot = Robot::deltalab();
        let p0 = pose();
        let set = LegSet::all();
        let jac = ObservedJacobian::new(&robot, &set, &p0).unwrap();
        let legs = inverse(&robot, &p0).unwrap();
        let l = robot.scale();
        let h = 1e-7;
        for k in 0..6 {
            let mut tw = Vector6::zeros();
            tw[k] = 1.0;
            let (v_c, w) = (
                tw.fixed_rows::<3>(0).into_owned(),
                tw.fixed_rows::<3>(3).into_owned(),
            );
            // Finite differences: the platform moves with twist (v_C, w) about its origin.
            let moved = Pose::new(
                p0.position + v_c * h,
                UnitQuaternion::from_scaled_axis(w * h) * p0.orientation,
            );
            let lm = inverse(&robot, &moved).unwrap();
            // eq. 10: M^T maps the base twist at the base origin, i.e. minus the platform twist
            // at the base origin (v_O = v_C - w x p, w).
            let v_o = v_c - w.cross(&p0.position);
            let tau_o = Vector6::new(v_o.x, v_o.y, v_o.z, w.x, w.y, w.z);
            for n in 0..6 {
                let (e1, e2) = tangent_basis(&legs.directions[n]);
                let du_fd = (lm.directions[n] - legs.directions[n]) / h;
                let du_10 = -(m_transpose(&robot, &legs, n) * tau_o);
                for (row, e) in [(2 * n, e1), (2 * n + 1, e2)] {
                    let jrow = jac.h.row(row).into_owned() / legs.lengths[n];
                    let mut scaled = tw;
                    for c in 3..6 {
                        scaled[c] *= l;
                    }
                    let pred = (jrow * scaled)[0];
                    assert_relative_eq!(pred, e.dot(&du_fd), epsilon = 2e-5);
                    assert_relative_eq!(pred, e.dot(&du_10), epsilon = 1e-12);
                }
            }
        }
    }

    #[test]
    fn determinant_changes_sign_across_type2_locus() {
        // Along a line in the Fig. 4 plane, det H of {1,2,5} changes sign: bisect to the
        // locus and check that the distance goes to zero there.
        let robot = Robot::deltalab();
        let set = LegSet::parse("1,2,5").unwrap();
        let det = |x: f64, y: f64| {
            analyse(&robot, &set, &Pose::from_position(x, y, 0.4))
                .unwrap()
                .det_h
                .unwrap()
        };
        let mut found = None;
        'outer: for iy in 0..31 {
            let y = -0.15 + 0.01 * iy as f64;
            for ix in 0..30 {
                let (x0, x1) = (-0.15 + 0.01 * ix as f64, -0.14 + 0.01 * ix as f64);
                if det(x0, y) * det(x1, y) < 0.0 {
                    found = Some((x0, x1, y));
                    break 'outer;
                }
            }
        }
        let (mut a, mut b, y) = found.expect("a Type 2 locus in the Fig. 4 window");
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if det(a, y) * det(m, y) <= 0.0 {
                b = m;
            } else {
                a = m;
            }
        }
        let r = analyse(&robot, &set, &Pose::from_position(a, y, 0.4)).unwrap();
        assert!(r.distance < 1e-9, "distance at the locus {}", r.distance);
        let far = analyse(&robot, &set, &Pose::from_position(a + 0.05, y, 0.4)).unwrap();
        assert!(far.distance > 1e3 * r.distance);
    }

    #[test]
    fn type1_is_reported() {
        let robot = Robot::deltalab();
        // Put platform point of leg 1 onto its base point.
        let p = robot.base_point(0) - robot.platform_point(0);
        let pose = Pose::from_position(p.x, p.y, p.z);
        let set = LegSet::parse("1,2,3").unwrap();
        let r = analyse(&robot, &set, &pose).unwrap();
        assert!(r.type1 && r.distance == 0.0 && r.shortest_leg == 1);
        assert!(r.min_leg_length < 1e-12);
        assert!(ObservedJacobian::new(&robot, &set, &pose).is_err());
        let bad = Pose::new(Vector3::new(f64::NAN, 0.0, 0.3), UnitQuaternion::identity());
        assert!(singularity_distance(&robot, &set, &bad).is_err());
    }

    #[test]
    fn distance_is_unit_free() {
        // Scaling the whole robot and pose leaves the measure unchanged.
        let robot = Robot::deltalab();
        let s = 3.7;
        let big = Robot::new(
            robot.base_points().map(|v| v * s),
            robot.platform_points().map(|v| v * s),
            None,
        )
        .unwrap();
        let p0 = pose();
        let p1 = Pose::new(p0.position * s, p0.orientation);
        for set in ["1,2,5", "1,3,5", "2,3,4,6", "1,2,3,4,5,6"] {
            let set = LegSet::parse(set).unwrap();
            let d0 = singularity_distance(&robot, &set, &p0).unwrap();
            let d1 = singularity_distance(&big, &set, &p1).unwrap();
            assert_relative_eq!(d0, d1, max_relative = 1e-10);
        }
    }
}
