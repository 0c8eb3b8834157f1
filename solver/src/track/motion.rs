//! Where a motion leads the real robot: the branch of the start pose, followed along the path
//! of a set-point motion ([`PoseLine`] or [`ServoPath`]).

use super::{POSE_MATCH_TOLERANCE, PoseLine, ServoPath, Track, TrackOptions, track};
use crate::error::{Result, SolverError};
use crate::legs::LegTriple;
use crate::pose::Pose;
use crate::robot::Robot;

/// Which observation path a motion follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathKind {
    /// The straight pose line ([`PoseLine`]).
    PoseLine,
    /// The path of the ideal controller with gain `lambda` ([`ServoPath`]).
    Servo {
        /// Gain (1/s): only converts `s` into time.
        lambda: f64,
    },
}

/// Where the branch of the real start pose goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Destination {
    /// It ends at the desired pose.
    Goal,
    /// It ends at another real assembly mode of the hidden robot at the goal observation.
    OtherAssemblyMode {
        /// Index of that solution in [`Track::end`].
        end_index: usize,
        /// Its pose.
        pose: Pose,
    },
    /// It meets another branch first: the platform reaches a Type 2 singularity of the hidden
    /// robot at `s`.
    Singularity {
        /// Where.
        s: f64,
    },
}

/// The prediction of a motion by continuation ([`predict_motion`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionPrediction {
    /// The full continuation.
    pub track: Track,
    /// The branch of the real start pose.
    pub start_branch: usize,
    /// Where it goes.
    pub destination: Destination,
    /// The pose at the end of that branch, when it ended real.
    pub end_pose: Option<Pose>,
    /// Whether the branch ends at the desired pose without meeting a singularity.
    pub reaches_goal: bool,
    /// For a servo path: the time (s) at which the ideal controller meets the first collision
    /// of the start branch.
    pub collision_time: Option<f64>,
}

/// Predicts where a motion from `from` to `to` leads the real robot when its legs `legs` are
/// observed: tracks all branches along the path `kind` and follows the one of `from`.
///
/// ```
/// use legsight_solver::{LegTriple, Pose, Robot, track};
/// let robot = Robot::deltalab();
/// let (from, to) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let kind = track::PathKind::Servo { lambda: 5.0 };
/// let legs = LegTriple::from_one_based([2, 3, 6]).unwrap();
/// let p = track::predict_motion(&robot, legs, &from, &to, kind, &Default::default()).unwrap();
/// assert!(p.reaches_goal);
/// // Legs {1, 2, 4}: the start pose meets a Type 2 singularity 1 ms into the ideal motion.
/// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
/// let p = track::predict_motion(&robot, legs, &from, &to, kind, &Default::default()).unwrap();
/// assert!(matches!(p.destination, track::Destination::Singularity { .. }));
/// ```
pub fn predict_motion(
    robot: &Robot,
    legs: LegTriple,
    from: &Pose,
    to: &Pose,
    kind: PathKind,
    options: &TrackOptions,
) -> Result<MotionPrediction> {
    let (track, time): (Track, Option<ServoPath>) = match kind {
        PathKind::PoseLine => {
            let path = PoseLine::new(robot, legs, *from, *to)?;
            (track(robot, &path, options)?, None)
        }
        PathKind::Servo { lambda } => {
            let path = ServoPath::between_poses(robot, legs, from, to, lambda)?;
            (track(robot, &path, options)?, Some(path))
        }
    };
    let start_branch = track.branch_at(from).ok_or_else(|| {
        SolverError::NoConvergence(format!(
            "the start pose {from} is not among the hidden-robot solutions at the start"
        ))
    })?;
    let b = track.branches[start_branch];
    let end_pose = track.end_pose(start_branch);
    let goal_index = track
        .end
        .nearest_to(to)
        .and_then(|(i, d)| (d <= POSE_MATCH_TOLERANCE).then_some(i));
    let destination = match (b.collision_s, end_pose) {
        (Some(s), _) => Destination::Singularity { s },
        (None, Some(_)) if b.end_index == goal_index => Destination::Goal,
        (None, Some(pose)) => Destination::OtherAssemblyMode {
            end_index: b.end_index.unwrap_or(0),
            pose,
        },
        (None, None) => {
            return Err(SolverError::NoConvergence(
                "the start branch ended complex without a detected collision".into(),
            ));
        }
    };
    let collision_time = match (&time, b.collision_s) {
        (Some(p), Some(s)) => Some(p.time_of(s)),
        _ => None,
    };
    Ok(MotionPrediction {
        reaches_goal: destination == Destination::Goal,
        track,
        start_branch,
        destination,
        end_pose,
        collision_time,
    })
}
