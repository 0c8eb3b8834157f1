//! The plant step of the servo: the real Gough-Stewart platform over one control period.
//!
//! The state is the six leg lengths `q` (and the pose they belong to). The controller holds its
//! joint rates over the period (zero-order hold), so the joint update
//! `q_{k+1} = q_k + dt q_dot_k` is exact for velocity-controlled actuators. The pose is
//! recovered from `q_{k+1}` by the local GS forward kinematics ([`forward_local`]) started from
//! the first-order prediction of the commanded twist ([`Plant::predict`]), then from the
//! previous pose with a larger iteration budget. The step stops the motion when a leg length
//! is not positive (Type 1), when a leg leaves the leg range (if asked), when the forward
//! kinematics fails, when the platform leaves the ball of [`WORKSPACE_RADIUS_SCALES`] `L` about
//! the base origin, or when the new pose has no leg directions.

use super::{JointMap, LegRangeExit, WORKSPACE_RADIUS_SCALES};
use crate::kinematics::{LegState, LocalFkOptions, forward_local, inverse};
use crate::legs::LEG_COUNT;
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{UnitQuaternion, Vector3, Vector6};

/// The real robot at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RobotState {
    pub(crate) pose: Pose,
    pub(crate) legs: LegState,
}

/// What one plant step did.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlantStep {
    /// The first exit from the leg range, when this step looked for one and found it.
    pub(crate) range_exit: Option<LegRangeExit>,
    /// Where the robot is after the step.
    pub(crate) outcome: StepOutcome,
}

/// The result of a plant step (returned once per period and moved straight into the loop's
/// state: boxing the large variant would allocate every period).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum StepOutcome {
    /// The robot moved.
    Moved(RobotState),
    /// A leg left the leg range and the run stops there (the robot did not move).
    LeftLegRange,
    /// The motion cannot be continued (the robot did not move).
    Diverged(String),
}

/// The real robot and the settings of its motion.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plant<'a> {
    robot: &'a Robot,
    dt: f64,
    joint_map: JointMap,
    fk: LocalFkOptions,
    retry: LocalFkOptions,
    radius: f64,
}

impl<'a> Plant<'a> {
    pub(crate) fn new(robot: &'a Robot, dt: f64, joint_map: JointMap) -> Self {
        let fk = LocalFkOptions {
            max_iterations: 30,
            tolerance: 1e-13,
        };
        Self {
            robot,
            dt,
            joint_map,
            fk,
            retry: LocalFkOptions {
                max_iterations: 200,
                ..fk
            },
            radius: WORKSPACE_RADIUS_SCALES * robot.scale(),
        }
    }

    /// The pose one period ahead to first order, as a starting guess of the local FK: the
    /// platform moves with the twist `-tau_b` at the base origin (base map) or about its centre
    /// (centre map).
    pub(crate) fn predict(&self, pose: &Pose, tau: &Vector6<f64>) -> Pose {
        let v = Vector3::new(tau[0], tau[1], tau[2]) * -self.dt;
        let w = Vector3::new(tau[3], tau[4], tau[5]) * -self.dt;
        match self.joint_map {
            JointMap::Base => pose.apply_twist(&v, &w),
            JointMap::Centre => Pose::new(
                pose.position + v,
                UnitQuaternion::from_scaled_axis(w) * pose.orientation,
            ),
        }
    }

    /// One period from `current` under the joint `rates`, ending at `t_next`: joint update,
    /// Type 1 and leg-range checks (`check_range`: look for the first exit; `stop_on_range`:
    /// stop there), local FK from `guess`, workspace check, leg directions.
    pub(crate) fn step(
        &self,
        current: &RobotState,
        rates: &Vector6<f64>,
        guess: &Pose,
        t_next: f64,
        check_range: bool,
        stop_on_range: bool,
    ) -> PlantStep {
        let lengths: [f64; LEG_COUNT] =
            std::array::from_fn(|n| current.legs.lengths[n] + self.dt * rates[n]);
        if let Some(n) = (0..LEG_COUNT).find(|&n| !(lengths[n].is_finite() && lengths[n] > 0.0)) {
            let reason = format!("leg {} length reached {:.3e} m (Type 1)", n + 1, lengths[n]);
            return PlantStep {
                range_exit: None,
                outcome: StepOutcome::Diverged(reason),
            };
        }
        let mut range_exit = None;
        if check_range
            && let Some(n) = (0..LEG_COUNT).find(|&n| !self.robot.length_in_range(lengths[n]))
        {
            range_exit = Some(LegRangeExit {
                t: t_next,
                leg: n + 1,
                length: lengths[n],
            });
            if stop_on_range {
                return PlantStep {
                    range_exit,
                    outcome: StepOutcome::LeftLegRange,
                };
            }
        }
        let outcome = self.locate(current, &lengths, guess);
        PlantStep {
            range_exit,
            outcome,
        }
    }

    /// The pose of the leg `lengths` near `guess` (then near the current pose), checked
    /// against the workspace ball, with its leg state.
    fn locate(
        &self,
        current: &RobotState,
        lengths: &[f64; LEG_COUNT],
        guess: &Pose,
    ) -> StepOutcome {
        let next = match forward_local(self.robot, lengths, guess, &self.fk)
            .or_else(|_| forward_local(self.robot, lengths, &current.pose, &self.retry))
        {
            Ok(p) => p,
            Err(e) => {
                return StepOutcome::Diverged(format!(
                    "the leg lengths admit no nearby platform pose (a singularity or the \
                     assembly boundary of the real GS platform): {e}"
                ));
            }
        };
        let r = next.position.norm();
        if r.is_nan() || r >= self.radius {
            return StepOutcome::Diverged(format!(
                "the platform left the workspace ball of {:.3} m",
                self.radius
            ));
        }
        match inverse(self.robot, &next) {
            Ok(legs) => StepOutcome::Moved(RobotState { pose: next, legs }),
            Err(e) => StepOutcome::Diverged(e.to_string()),
        }
    }
}
