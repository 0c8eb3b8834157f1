//! Paths of observations `s in [0, 1] -> (u_i(s), u_j(s), u_k(s))` for the continuation of
//! [`super::track`].
//!
//! - [`PoseLine`]: the leg directions the real robot shows along the straight pose line
//!   (position lerp, quaternion slerp, [`Pose::interpolate`]).
//! - [`ServoPath`]: the directions the ideal 3-leg controller produces. With `E_dot = -lambda E`
//!   each `e_n = u_n x u_dn` keeps its direction and shrinks as `exp(-lambda t)`: `u_n` turns in
//!   the plane of `u_n(0)` and `u_dn`, at the angle `theta_n` from its goal with
//!   `sin theta_n(s) = (1 - s) sin theta_n(0)`, `s = 1 - exp(-lambda t)`:
//!   `u_n(s) = cos theta_n(s) u_dn + sin theta_n(s) w_n`, `w_n` the unit component of `u_n(0)`
//!   orthogonal to `u_dn`. The geometry of this path does not depend on `lambda`; only the time
//!   at which a point is passed does ([`ServoPath::time_of`]).

use crate::error::{Result, SolverError};
use crate::kinematics::inverse;
use crate::legs::LegTriple;
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::Vector3;

/// A path of observed directions of three legs, for `s` in `[0, 1]`.
pub trait ObservationPath {
    /// The observed legs.
    fn legs(&self) -> LegTriple;
    /// The unit directions of the three legs at `s`.
    fn directions(&self, s: f64) -> Result<[Vector3<f64>; 3]>;
}

/// The leg directions along the straight line between two poses of the real robot.
#[derive(Debug, Clone)]
pub struct PoseLine<'a> {
    robot: &'a Robot,
    legs: LegTriple,
    from: Pose,
    to: Pose,
}

impl<'a> PoseLine<'a> {
    /// The pose line from `from` to `to`; both ends must have defined leg directions (no
    /// Type 1 configuration).
    ///
    /// ```
    /// use legsight_solver::{LegTriple, Pose, Robot, track::{ObservationPath, PoseLine}};
    /// let robot = Robot::deltalab();
    /// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    /// let path = PoseLine::new(&robot, legs, Pose::from_position(0.0, 0.0, 0.3),
    ///     Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
    /// assert!((path.directions(0.5).unwrap()[0].norm() - 1.0).abs() < 1e-15);
    /// ```
    pub fn new(robot: &'a Robot, legs: LegTriple, from: Pose, to: Pose) -> Result<Self> {
        inverse(robot, &from)?;
        inverse(robot, &to)?;
        Ok(Self {
            robot,
            legs,
            from,
            to,
        })
    }

    /// The pose at `s`.
    pub fn pose(&self, s: f64) -> Pose {
        self.from.interpolate(&self.to, s)
    }
}

impl ObservationPath for PoseLine<'_> {
    fn legs(&self) -> LegTriple {
        self.legs
    }

    fn directions(&self, s: f64) -> Result<[Vector3<f64>; 3]> {
        let state = inverse(self.robot, &self.pose(s))?;
        Ok(self.legs.0.map(|i| state.directions[i]))
    }
}

/// The observation path of the ideal controller `E_dot = -lambda E` (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ServoPath {
    legs: LegTriple,
    /// Goal directions `u_dn`.
    goal: [Vector3<f64>; 3],
    /// Unit components of `u_n(0)` orthogonal to `u_dn` (zero when `u_n(0) = u_dn`).
    normal: [Vector3<f64>; 3],
    /// `sin theta_n(0)`.
    sin0: [f64; 3],
    lambda: f64,
}

/// Angle (rad) under which a leg counts as already at its goal direction.
const AT_GOAL_ANGLE: f64 = 1e-14;

impl ServoPath {
    /// The servo path from the directions the robot shows at `from` to those at `to`.
    ///
    /// Fails with [`SolverError::Unreachable`] when some observed leg starts at 90 degrees or
    /// more from its goal direction: the geodesic error `u x u_d` then drives that leg away from
    /// its goal (to the antipodal equilibrium), so the ideal controller does not reach the goal
    /// and there is no path to track. Fails with [`SolverError::InvalidParameter`] when `lambda`
    /// is not finite and positive.
    ///
    /// ```
    /// use legsight_solver::{LegTriple, Pose, Robot, track::{ObservationPath, ServoPath}};
    /// let robot = Robot::deltalab();
    /// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    /// let path = ServoPath::between_poses(&robot, legs, &Pose::from_position(0.0, 0.0, 0.3),
    ///     &Pose::from_position(-0.1, 0.1, 0.3), 5.0).unwrap();
    /// let u1 = path.directions(1.0).unwrap();
    /// let goal = legsight_solver::kinematics::inverse(&robot, &Pose::from_position(-0.1, 0.1, 0.3))
    ///     .unwrap().directions;
    /// assert!((u1[0] - goal[0]).norm() < 1e-15);
    /// ```
    pub fn between_poses(
        robot: &Robot,
        legs: LegTriple,
        from: &Pose,
        to: &Pose,
        lambda: f64,
    ) -> Result<Self> {
        let u0 = inverse(robot, from)?.directions;
        let ud = inverse(robot, to)?.directions;
        Self::new(legs, legs.0.map(|i| u0[i]), legs.0.map(|i| ud[i]), lambda)
    }

    /// The servo path from the unit directions `start` to the unit directions `goal`.
    pub fn new(
        legs: LegTriple,
        start: [Vector3<f64>; 3],
        goal: [Vector3<f64>; 3],
        lambda: f64,
    ) -> Result<Self> {
        check_gain(lambda)?;
        let mut normal = [Vector3::zeros(); 3];
        let mut sin0 = [0.0; 3];
        for m in 0..3 {
            let (u, g) = (start[m].normalize(), goal[m].normalize());
            if !u.iter().chain(g.iter()).all(|v| v.is_finite()) {
                return Err(SolverError::InvalidDirection(format!(
                    "direction of leg {} is zero or not finite",
                    legs.0[m] + 1
                )));
            }
            let cos = u.dot(&g);
            let perp = u - g * cos;
            let sin = perp.norm();
            if cos <= 0.0 {
                return Err(SolverError::Unreachable(format!(
                    "leg {} starts {:.2} deg from its goal direction (>= 90 deg): the geodesic \
                     error u x u_d drives it away from the goal",
                    legs.0[m] + 1,
                    sin.atan2(cos).to_degrees()
                )));
            }
            if sin > AT_GOAL_ANGLE {
                normal[m] = perp / sin;
                sin0[m] = sin;
            }
        }
        Ok(Self {
            legs,
            goal,
            normal,
            sin0,
            lambda,
        })
    }

    /// The time `t = -ln(1 - s) / lambda` at which the ideal controller passes `s`
    /// (infinite at `s = 1`).
    pub fn time_of(&self, s: f64) -> f64 {
        -(1.0 - s).ln() / self.lambda
    }

    /// The gain `lambda` (1/s).
    pub fn lambda(&self) -> f64 {
        self.lambda
    }
}

impl ObservationPath for ServoPath {
    fn legs(&self) -> LegTriple {
        self.legs
    }

    fn directions(&self, s: f64) -> Result<[Vector3<f64>; 3]> {
        let f = (1.0 - s).clamp(0.0, 1.0);
        Ok(std::array::from_fn(|m| {
            let sin = f * self.sin0[m];
            let cos = (1.0 - sin * sin).sqrt();
            self.goal[m].normalize() * cos + self.normal[m] * sin
        }))
    }
}

/// Refuses a gain that is not finite and positive.
pub(crate) fn check_gain(lambda: f64) -> Result<()> {
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(SolverError::InvalidParameter(format!(
            "the gain lambda must be finite and positive, got {lambda}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_path_follows_the_ideal_error_decay() {
        let robot = Robot::deltalab();
        let legs = LegTriple::from_one_based([2, 3, 6]).unwrap();
        let from = Pose::from_position(0.0, 0.0, 0.3);
        let to = Pose::from_position(-0.1, 0.1, 0.3);
        let path = ServoPath::between_poses(&robot, legs, &from, &to, 5.0).unwrap();
        let u0 = path.directions(0.0).unwrap();
        let at = inverse(&robot, &from).unwrap().directions;
        let goal = inverse(&robot, &to).unwrap().directions;
        for m in 0..3 {
            assert!((u0[m] - at[legs.0[m]]).norm() < 1e-14);
        }
        // e_n(s) = (1 - s) e_n(0): same direction, shrinking linearly in s.
        for s in [0.1, 0.5, 0.9] {
            let u = path.directions(s).unwrap();
            for m in 0..3 {
                let g = goal[legs.0[m]];
                let e = u[m].cross(&g);
                let e0 = u0[m].cross(&g);
                assert!((e - e0 * (1.0 - s)).norm() < 1e-14);
                assert!((u[m].norm() - 1.0).abs() < 1e-15);
            }
        }
        assert!((path.time_of(1.0 - (-5.0f64).exp()) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn servo_path_refuses_repelled_legs_and_bad_gains() {
        let legs = LegTriple::from_one_based([1, 2, 3]).unwrap();
        let z = Vector3::z();
        let x = Vector3::x();
        let start = [z, z, Vector3::new(0.0, 0.1, -1.0).normalize()];
        let r = ServoPath::new(legs, start, [z, x.lerp(&z, 0.5).normalize(), z], 5.0);
        assert!(matches!(r, Err(SolverError::Unreachable(m)) if m.contains("leg 3")));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                ServoPath::new(legs, [z; 3], [z; 3], bad),
                Err(SolverError::InvalidParameter(_))
            ));
        }
        // Already at the goal: the path is constant.
        let p = ServoPath::new(legs, [z; 3], [z; 3], 5.0).unwrap();
        assert_eq!(p.directions(0.3).unwrap(), [z; 3]);
    }
}
