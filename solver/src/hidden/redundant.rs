//! The hidden robot with more than three observed legs (4, 5 or 6).
//!
//! A pose is consistent with `k > 3` observed directions when every platform point
//! `B_n = p + R ^eB_n` lies on its observed line `A_n + t u_n`. Any such pose solves the hidden
//! forward model of every triple inside the set, so the candidates are the real solutions of
//! those triples ([`super::solve`]); each candidate is polished by Gauss-Newton on all observed
//! legs,
//!
//! `min_pose sum_n |(I - u_n u_n^T)(p + R ^eB_n - A_n)|^2`,
//!
//! (the distance of `B_n` to its line), and kept when its root-mean-square line distance is below
//! a tolerance. With exact observations the consistent poses have a distance at the rounding
//! level; with noisy ones the tolerance must cover the noise.

use super::solve;
use crate::error::{Result, SolverError};
use crate::legs::{LegSet, LegTriple};
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// A pose consistent with all observed legs of a set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistentPose {
    /// The least-squares polished pose.
    pub pose: Pose,
    /// Root-mean-square distance of the platform points to their observed lines (m).
    pub line_distance: f64,
    /// Every leg length `u_n . (B_n - A_n)` positive and, with a leg range, inside it.
    pub physical: bool,
}

/// The poses consistent with 3 to 6 observed legs.
#[derive(Debug, Clone, PartialEq)]
pub struct RedundantFk {
    /// The observed legs.
    pub legs: LegSet,
    /// Distinct consistent poses, physical first, then by line distance.
    pub solutions: Vec<ConsistentPose>,
}

/// Root-mean-square line distance of the platform points at `pose`.
pub fn line_distance(
    robot: &Robot,
    legs: &LegSet,
    directions: &[Vector3<f64>],
    pose: &Pose,
) -> f64 {
    let mut s = 0.0;
    for (m, &n) in legs.indices().iter().enumerate() {
        let u = directions[m];
        let d = pose.transform_point(&robot.platform_point(n)) - robot.base_point(n);
        s += (d - u * u.dot(&d)).norm_squared();
    }
    (s / legs.len() as f64).sqrt()
}

/// Gauss-Newton (Levenberg-Marquardt damped) polishing of `pose` on all observed lines:
/// residual `r_n = (I - u_n u_n^T)(B_n - A_n)`, Jacobian `(I - u_n u_n^T)[I, -[B_n]x]` for the
/// platform twist `(v, w)` at the base origin (angular columns scaled by the robot size).
pub fn polish_pose(
    robot: &Robot,
    legs: &LegSet,
    directions: &[Vector3<f64>],
    pose: &Pose,
    iterations: usize,
) -> Pose {
    let l = robot.scale();
    let mut pose = *pose;
    let mut cost = line_distance(robot, legs, directions, &pose);
    let mut mu = 1e-12;
    for _ in 0..iterations {
        let mut jtj = Matrix6::zeros();
        let mut jtr = Vector6::zeros();
        for (m, &n) in legs.indices().iter().enumerate() {
            let u = directions[m];
            let proj = Matrix3::identity() - u * u.transpose();
            let b = pose.transform_point(&robot.platform_point(n));
            let r = proj * (b - robot.base_point(n));
            let mut j = nalgebra::SMatrix::<f64, 3, 6>::zeros();
            j.fixed_view_mut::<3, 3>(0, 0).copy_from(&proj);
            j.fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(-(proj * crate::kinematics::skew(&b)) * l));
            jtj += j.transpose() * j;
            jtr += j.transpose() * r;
        }
        let mut improved = false;
        for _ in 0..8 {
            let Some(ch) = (jtj + Matrix6::identity() * mu).cholesky() else {
                mu = (mu * 100.0).max(1e-12);
                continue;
            };
            let d = -ch.solve(&jtr);
            let trial = pose.apply_twist(
                &Vector3::new(d[0], d[1], d[2]),
                &(Vector3::new(d[3], d[4], d[5]) * l),
            );
            let c = line_distance(robot, legs, directions, &trial);
            if c < cost {
                let small = cost - c <= 1e-15 * l;
                pose = trial;
                cost = c;
                mu = (mu * 0.1).max(1e-15);
                improved = !small;
                break;
            }
            mu *= 100.0;
        }
        if !improved {
            break;
        }
    }
    pose
}

/// The poses consistent with the observed `directions` of the legs `legs` (3 to 6 legs, in the
/// set's order), within an RMS line distance `tolerance` (m). With three legs this is the real
/// part of [`super::solve`].
///
/// ```
/// use legsight_solver::{hidden::redundant, kinematics, LegSet, Pose, Robot};
/// let robot = Robot::deltalab();
/// let pose = Pose::from_position(-0.1, 0.1, 0.3);
/// let u = kinematics::inverse(&robot, &pose).unwrap().directions;
/// let legs = LegSet::parse("1,2,4,5").unwrap();
/// let dirs: Vec<_> = legs.indices().iter().map(|&i| u[i]).collect();
/// let fk = redundant::solve_redundant(&robot, &legs, &dirs, 1e-9).unwrap();
/// assert_eq!(fk.solutions.len(), 1);
/// ```
pub fn solve_redundant(
    robot: &Robot,
    legs: &LegSet,
    directions: &[Vector3<f64>],
    tolerance: f64,
) -> Result<RedundantFk> {
    if directions.len() != legs.len() {
        return Err(SolverError::InvalidDirection(format!(
            "expected {} directions (one per leg), got {}",
            legs.len(),
            directions.len()
        )));
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(SolverError::InvalidParameter(format!(
            "line-distance tolerance must be positive and finite, got {tolerance}"
        )));
    }
    let idx = legs.indices();
    let k = idx.len();
    let mut candidates: Vec<ConsistentPose> = Vec::new();
    for a in 0..k {
        for b in a + 1..k {
            for c in b + 1..k {
                let triple = LegTriple([idx[a], idx[b], idx[c]]);
                let fk = solve(
                    robot,
                    triple,
                    &[directions[a], directions[b], directions[c]],
                )?;
                for s in fk.real_solutions() {
                    let Some(p0) = s.pose else { continue };
                    let pose = polish_pose(robot, legs, directions, &p0, 20);
                    let dist = line_distance(robot, legs, directions, &pose);
                    if dist > tolerance {
                        continue;
                    }
                    let same = |q: &ConsistentPose| {
                        q.pose.distance_to(&pose) + robot.scale() * q.pose.angle_to(&pose)
                            < 1e-6 * robot.scale()
                    };
                    if candidates.iter().any(same) {
                        continue;
                    }
                    let physical = idx.iter().enumerate().all(|(m, &n)| {
                        let d =
                            pose.transform_point(&robot.platform_point(n)) - robot.base_point(n);
                        let q = directions[m].dot(&d);
                        q > 0.0 && robot.length_in_range(q)
                    });
                    candidates.push(ConsistentPose {
                        pose,
                        line_distance: dist,
                        physical,
                    });
                }
            }
        }
    }
    candidates.sort_by(|a, b| {
        (!a.physical)
            .cmp(&!b.physical)
            .then(a.line_distance.total_cmp(&b.line_distance))
    });
    Ok(RedundantFk {
        legs: legs.clone(),
        solutions: candidates,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::inverse;

    #[test]
    fn redundant_sets_keep_only_the_true_pose() {
        let robot = Robot::deltalab();
        let pose = Pose::try_from_parts([0.02, -0.03, 0.36], [0.99, 0.05, -0.08, 0.1]).unwrap();
        let u = inverse(&robot, &pose).unwrap().directions;
        for text in ["1,2,4", "1,2,4,5", "2,3,5,6,1", "1,2,3,4,5,6"] {
            let legs = LegSet::parse(text).unwrap();
            let dirs: Vec<_> = legs.indices().iter().map(|&i| u[i]).collect();
            let fk = solve_redundant(&robot, &legs, &dirs, 1e-9).unwrap();
            // With three legs every real assembly mode is consistent; the true pose is one.
            assert!(
                fk.solutions
                    .iter()
                    .any(|s| s.pose.distance_to(&pose) < 1e-10),
                "{text}"
            );
            if legs.len() > 3 {
                assert_eq!(fk.solutions.len(), 1, "{text}");
            }
        }
    }

    #[test]
    fn least_squares_polish_absorbs_noise() {
        let robot = Robot::deltalab();
        let pose = Pose::from_position(0.0, -0.06, 0.4);
        let u = inverse(&robot, &pose).unwrap().directions;
        let legs = LegSet::all();
        // Tilt every direction by ~1e-4 rad.
        let dirs: Vec<_> = (0..6)
            .map(|i| {
                let t = Vector3::new(1e-4 * (i as f64 - 2.5), 1e-4, 0.0);
                (u[i] + t - u[i] * u[i].dot(&t)).normalize()
            })
            .collect();
        assert!(
            solve_redundant(&robot, &legs, &dirs, 1e-9)
                .unwrap()
                .solutions
                .is_empty()
        );
        let fk = solve_redundant(&robot, &legs, &dirs, 1e-3).unwrap();
        assert_eq!(fk.solutions.len(), 1);
        assert!(fk.solutions[0].pose.distance_to(&pose) < 1e-3);
    }
}
