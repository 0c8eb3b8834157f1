//! Pose trajectories through waypoints, and the leg directions they ask for.
//!
//! A [`Trajectory`] runs through the waypoints `W_0 = from, W_1, ..., W_m = to` in the total
//! duration `T`. Segment `k` goes from `W_k` to `W_{k+1}` along the straight pose line
//! (position lerp, quaternion slerp on the shortest arc, [`Pose::interpolate`]) with the
//! quintic time law
//!
//! `sigma(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`,  `tau = (t - t_k) / T_k` in `[0, 1]`,
//!
//! which starts and ends each segment at rest with zero acceleration
//! (`sigma'(0) = sigma'(1) = sigma''(0) = sigma''(1) = 0`), so the whole motion is twice
//! continuously differentiable in time and stops at every waypoint. The segment durations
//! `T_k` are proportional to the segment lengths `|dp_k| + L |dtheta_k|` (`L` =
//! [`Robot::scale`], `dtheta_k` the rotation angle of the segment), so that every segment has the
//! same peak speed in that metric; a motion of zero length has one segment of duration `T`.
//! After `T` the desired pose stays at `to`.
//!
//! The desired pose `x_d(t) = (p_d, R_d)` has the velocity `p_d-dot = (p_{k+1} - p_k)
//! sigma-dot` and the base-frame angular velocity `w_d = theta_k a_k sigma-dot` (`theta_k a_k`
//! the rotation vector of `R_{k+1} R_k^T`). The desired leg directions are the inverse
//! geometry `u_dn(t) = (B_n - A_n) / q_n` with `B_n = p_d + R_d ^eB_n` (eqs. 1-2), and their
//! derivatives
//!
//! `u_dn-dot = (I - u_dn u_dn^T) B_n-dot / q_n`,  `B_n-dot = p_d-dot + w_d x (B_n - p_d)`,
//!
//! the feed-forward of the tracking law ([`crate::servo::controller`]).
//!
//! The **trajectory parameter** `s = t / T` in `[0, 1]` (time fraction) locates instants along
//! the whole motion; [`TrajectoryPath`] is the observation path of three legs over a stretch
//! `[s_0, s_1]` of it, for the continuation of [`crate::track`].

use crate::error::{Result, SolverError};
use crate::kinematics::inverse;
use crate::legs::LegTriple;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::servo::Reference;
use crate::track::ObservationPath;
use nalgebra::Vector3;

/// Longest accepted duration (s).
pub const MAX_DURATION: f64 = 1e6;

/// The quintic time law `sigma(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` and its derivative
/// `sigma'(tau) = 30 tau^2 (1 - tau)^2`, for `tau` clamped to `[0, 1]`.
pub fn quintic(tau: f64) -> (f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let t2 = t * t;
    let sigma = t2 * t * (10.0 + t * (-15.0 + 6.0 * t));
    let d = 30.0 * t2 * (1.0 - t) * (1.0 - t);
    (sigma, d)
}

/// A point of a trajectory: the desired pose and its twist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesiredState {
    /// The desired pose `x_d(t)`.
    pub pose: Pose,
    /// Velocity of the platform origin `p_d-dot` (m/s, base frame).
    pub velocity: Vector3<f64>,
    /// Angular velocity `w_d` (rad/s, base frame).
    pub angular_velocity: Vector3<f64>,
}

/// A quintic pose trajectory through waypoints (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    waypoints: Vec<Pose>,
    /// Segment start times `t_0 = 0 < ... < t_m = T` (one more than the segments).
    times: Vec<f64>,
    duration: f64,
}

impl Trajectory {
    /// The trajectory from `from` through `via` to `to` in `duration` seconds.
    ///
    /// Fails with [`SolverError::InvalidParameter`] for a duration that is not finite and
    /// positive (at most [`MAX_DURATION`]), and with [`SolverError::Unreachable`] when the
    /// inverse geometry fails at a waypoint (a Type 1 pose: a leg of zero length).
    ///
    /// ```
    /// use legsight_solver::{Pose, Robot, trajectory::Trajectory};
    /// let robot = Robot::deltalab();
    /// let tr = Trajectory::new(&robot, &Pose::from_position(0.0, 0.0, 0.3), &[],
    ///     &Pose::from_position(-0.1, 0.1, 0.3), 2.0).unwrap();
    /// let mid = tr.state(1.0).pose;
    /// assert!((mid.position.x + 0.05).abs() < 1e-15); // sigma(1/2) = 1/2
    /// ```
    pub fn new(robot: &Robot, from: &Pose, via: &[Pose], to: &Pose, duration: f64) -> Result<Self> {
        if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION) {
            return Err(SolverError::InvalidParameter(format!(
                "the duration must be positive and at most {MAX_DURATION:e} s, got {duration}"
            )));
        }
        let mut waypoints = Vec::with_capacity(via.len() + 2);
        waypoints.push(*from);
        waypoints.extend_from_slice(via);
        waypoints.push(*to);
        let last = waypoints.len() - 1;
        for (k, w) in waypoints.iter().enumerate() {
            if let Err(e) = inverse(robot, w) {
                let name = match k {
                    0 => "the start pose".to_string(),
                    k if k == last => "the goal pose".to_string(),
                    k => format!("via point {k}"),
                };
                return Err(SolverError::Unreachable(format!(
                    "{name} {w} is unreachable: {e}"
                )));
            }
        }
        let l = robot.scale();
        let lengths: Vec<f64> = waypoints
            .windows(2)
            .map(|w| w[0].distance_to(&w[1]) + l * w[0].angle_to(&w[1]))
            .collect();
        let total: f64 = lengths.iter().sum();
        let mut times = vec![0.0];
        let mut acc = 0.0;
        for (k, len) in lengths.iter().enumerate() {
            acc += if total > 0.0 {
                len / total
            } else {
                1.0 / lengths.len() as f64
            };
            times.push(if k + 1 == lengths.len() {
                duration
            } else {
                acc * duration
            });
        }
        Ok(Self {
            waypoints,
            times,
            duration,
        })
    }

    /// The total duration `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The waypoints, `from` first and `to` last.
    pub fn waypoints(&self) -> &[Pose] {
        &self.waypoints
    }

    /// The start pose.
    pub fn from(&self) -> Pose {
        self.waypoints[0]
    }

    /// The goal pose.
    pub fn to(&self) -> Pose {
        self.waypoints[self.waypoints.len() - 1]
    }

    /// The times (s) at which the waypoints are passed.
    pub fn waypoint_times(&self) -> &[f64] {
        &self.times
    }

    /// The desired pose and twist at time `t` (clamped to `[0, T]`).
    pub fn state(&self, t: f64) -> DesiredState {
        let t = t.clamp(0.0, self.duration);
        // The segment holding t (zero-duration segments are skipped).
        let k = self
            .times
            .windows(2)
            .position(|w| t < w[1] && w[1] > w[0])
            .unwrap_or(self.times.len() - 2);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let (a, b) = (&self.waypoints[k], &self.waypoints[k + 1]);
        if t1 <= t0 {
            return DesiredState {
                pose: *b,
                velocity: Vector3::zeros(),
                angular_velocity: Vector3::zeros(),
            };
        }
        let (sigma, dsigma) = quintic((t - t0) / (t1 - t0));
        let rate = dsigma / (t1 - t0);
        let rotation = (b.orientation * a.orientation.inverse()).scaled_axis();
        // The waypoints themselves at the ends (slerp at 1 is not exactly its end).
        let pose = if sigma >= 1.0 {
            *b
        } else if sigma <= 0.0 {
            *a
        } else {
            a.interpolate(b, sigma)
        };
        DesiredState {
            pose,
            velocity: (b.position - a.position) * rate,
            angular_velocity: rotation * rate,
        }
    }

    /// The desired pose at the trajectory parameter `s = t / T`.
    pub fn pose_at(&self, s: f64) -> Pose {
        self.state(s * self.duration).pose
    }

    /// The desired leg directions `u_dn(t)` of all six legs and their derivatives (module
    /// docs), as the reference of the tracking law. Fails where the desired pose is a Type 1
    /// configuration.
    pub fn reference(&self, robot: &Robot, t: f64) -> Result<Reference> {
        let d = self.state(t);
        let legs = inverse(robot, &d.pose)?;
        let rates = std::array::from_fn(|n| {
            let u = legs.directions[n];
            let b = legs.platform_points[n];
            let bdot = d.velocity + d.angular_velocity.cross(&(b - d.pose.position));
            (bdot - u * u.dot(&bdot)) / legs.lengths[n]
        });
        Ok(Reference {
            directions: legs.directions,
            rates: Some(rates),
        })
    }
}

/// The observations of three legs along the stretch `[s_0, s_1]` of a trajectory: the path
/// parameter `r` in `[0, 1]` is the trajectory parameter `s = s_0 + r (s_1 - s_0)`. Within a
/// segment this is the pose line between the poses at its ends, passed at the quintic pace:
/// the continuation sees the same geometric path.
#[derive(Debug, Clone)]
pub struct TrajectoryPath<'a> {
    robot: &'a Robot,
    trajectory: &'a Trajectory,
    legs: LegTriple,
    s0: f64,
    s1: f64,
}

impl<'a> TrajectoryPath<'a> {
    /// The path of `legs` along `[s0, s1]` of `trajectory` (`0 <= s0 < s1 <= 1`).
    ///
    /// ```
    /// use legsight_solver::{LegTriple, Pose, Robot, track, trajectory::{Trajectory, TrajectoryPath}};
    /// let robot = Robot::deltalab();
    /// let (a, b) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
    /// let tr = Trajectory::new(&robot, &a, &[], &b, 2.0).unwrap();
    /// let legs = LegTriple::from_one_based([2, 3, 6]).unwrap();
    /// let path = TrajectoryPath::new(&robot, &tr, legs, 0.0, 1.0).unwrap();
    /// let t = track::track(&robot, &path, &Default::default()).unwrap();
    /// let start = t.branch_at(&a).unwrap();
    /// assert!(t.branches[start].collision_s.is_none());
    /// ```
    pub fn new(
        robot: &'a Robot,
        trajectory: &'a Trajectory,
        legs: LegTriple,
        s0: f64,
        s1: f64,
    ) -> Result<Self> {
        if !(0.0 <= s0 && s0 < s1 && s1 <= 1.0) {
            return Err(SolverError::InvalidParameter(format!(
                "a trajectory stretch needs 0 <= s0 < s1 <= 1, got [{s0}, {s1}]"
            )));
        }
        Ok(Self {
            robot,
            trajectory,
            legs,
            s0,
            s1,
        })
    }

    /// The trajectory parameter of the path parameter `r`.
    pub fn s_of(&self, r: f64) -> f64 {
        self.s0 + r.clamp(0.0, 1.0) * (self.s1 - self.s0)
    }
}

impl ObservationPath for TrajectoryPath<'_> {
    fn legs(&self) -> LegTriple {
        self.legs
    }

    fn directions(&self, r: f64) -> Result<[Vector3<f64>; 3]> {
        let pose = self.trajectory.pose_at(self.s_of(r));
        let state = inverse(self.robot, &pose)?;
        Ok(self.legs.0.map(|i| state.directions[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{Lcg, RandomPose};

    fn via_trajectory(robot: &Robot) -> Trajectory {
        let mut g = Lcg(5);
        let (a, v, b) = (g.pose(), g.pose(), g.pose());
        Trajectory::new(robot, &a, &[v], &b, 3.0).unwrap()
    }

    #[test]
    fn quintic_starts_and_ends_at_rest() {
        assert_eq!(quintic(0.0), (0.0, 0.0));
        assert_eq!(quintic(1.0), (1.0, 0.0));
        assert_eq!(quintic(-1.0), (0.0, 0.0));
        assert_eq!(quintic(0.5).0, 0.5);
        let h = 1e-6;
        for tau in [0.1, 0.3, 0.7, 0.95] {
            let fd = (quintic(tau + h).0 - quintic(tau - h).0) / (2.0 * h);
            assert!((fd - quintic(tau).1).abs() < 1e-8, "{tau}");
        }
        // Zero acceleration at the ends: sigma' grows as tau^2.
        assert!(quintic(1e-4).1 < 1e-6 && quintic(1.0 - 1e-4).1 < 1e-6);
    }

    #[test]
    fn passes_the_waypoints_at_their_times_with_zero_velocity() {
        let robot = Robot::deltalab();
        let tr = via_trajectory(&robot);
        let times = tr.waypoint_times().to_vec();
        assert_eq!(times.len(), 3);
        assert_eq!((times[0], times[2]), (0.0, 3.0));
        for (k, &t) in times.iter().enumerate() {
            let d = tr.state(t);
            let w = tr.waypoints()[k];
            assert!(
                d.pose.distance_to(&w) < 1e-12 && d.pose.angle_to(&w) < 1e-9,
                "{k}"
            );
            assert!(d.velocity.norm() < 1e-12 && d.angular_velocity.norm() < 1e-12);
        }
        // Durations proportional to the segment lengths |dp| + L angle.
        let l = robot.scale();
        let w = tr.waypoints();
        let len = |a: &Pose, b: &Pose| a.distance_to(b) + l * a.angle_to(b);
        let ratio = len(&w[0], &w[1]) / len(&w[1], &w[2]);
        assert!(((times[1] - times[0]) / (times[2] - times[1]) - ratio).abs() < 1e-12);
        // After the end the goal holds.
        assert_eq!(tr.state(10.0).pose, tr.to());
    }

    #[test]
    fn twist_and_direction_rates_match_finite_differences() {
        let robot = Robot::deltalab();
        let tr = via_trajectory(&robot);
        let h = 1e-6;
        for t in [0.2, 0.9, 1.7, 2.6] {
            let d = tr.state(t);
            let (a, b) = (tr.state(t - h).pose, tr.state(t + h).pose);
            let v = (b.position - a.position) / (2.0 * h);
            assert!((v - d.velocity).norm() < 1e-7, "t = {t}");
            let w = (b.orientation * a.orientation.inverse()).scaled_axis() / (2.0 * h);
            assert!((w - d.angular_velocity).norm() < 1e-6, "t = {t}");
            let r = tr.reference(&robot, t).unwrap();
            let (ua, ub) = (
                tr.reference(&robot, t - h).unwrap().directions,
                tr.reference(&robot, t + h).unwrap().directions,
            );
            let rates = r.rates.unwrap();
            for n in 0..6 {
                let fd = (ub[n] - ua[n]) / (2.0 * h);
                assert!((fd - rates[n]).norm() < 1e-6, "t = {t}, leg {n}");
                assert!(rates[n].dot(&r.directions[n]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn refuses_bad_durations_and_unreachable_waypoints() {
        let robot = Robot::deltalab();
        let (a, b) = (
            Pose::from_position(0.0, 0.0, 0.3),
            Pose::from_position(-0.1, 0.1, 0.3),
        );
        for d in [0.0, -1.0, f64::NAN, f64::INFINITY, 2e6] {
            let r = Trajectory::new(&robot, &a, &[], &b, d);
            assert!(
                matches!(r, Err(SolverError::InvalidParameter(_))),
                "{d}: {r:?}"
            );
        }
        // A via point with platform point B_2 on base point A_2: leg 2 of zero length.
        let p = robot.base_point(1) - robot.platform_point(1);
        let bad = Pose::from_position(p.x, p.y, p.z);
        let r = Trajectory::new(&robot, &a, &[bad], &b, 2.0);
        assert!(
            matches!(&r, Err(SolverError::Unreachable(m)) if m.contains("via point 1")),
            "{r:?}"
        );
        // A motion of zero length is a constant.
        let c = Trajectory::new(&robot, &a, &[], &a, 2.0).unwrap();
        assert_eq!(c.state(0.7).pose, a);
        assert_eq!(c.state(0.7).velocity, Vector3::zeros());
    }

    #[test]
    fn trajectory_path_is_the_stretch() {
        let robot = Robot::deltalab();
        let tr = via_trajectory(&robot);
        let legs = LegTriple::from_one_based([1, 3, 5]).unwrap();
        let p = TrajectoryPath::new(&robot, &tr, legs, 0.25, 0.75).unwrap();
        let u = inverse(&robot, &tr.pose_at(0.5)).unwrap().directions;
        let d = p.directions(0.5).unwrap();
        for m in 0..3 {
            assert!((d[m] - u[legs.0[m]]).norm() < 1e-15);
        }
        for (a, b) in [(0.5, 0.5), (-0.1, 0.5), (0.2, 1.1), (f64::NAN, 1.0)] {
            assert!(TrajectoryPath::new(&robot, &tr, legs, a, b).is_err());
        }
    }
}
