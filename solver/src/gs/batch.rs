//! The batch input format of `legsight gsfk --batch`: one JSON object a line,
//!
//! `{"id": any, "robot": {"base": [[x,y,z] x6], "platform": [[x,y,z] x6]} (optional, any robot
//!   file form), "lengths": [l1, .., l6]}` or `"pose": {"position": [..], "quaternion": [..]}`
//!   instead of `lengths` (the leg lengths at that pose are solved for).
//!
//! Parsing never panics; a bad line gives an error message and, when it could be read, its id.

use super::error::{GsError, GsResult};
use super::platform::{GsPlatform, check_lengths};
use super::{GsFk, GsOptions, solve};
use crate::batch::{PoseJson, read_object};
use crate::pose::Pose;
use crate::robot::RobotFile;
use serde::Deserialize;

/// What a line asks for: six leg lengths, or the pose whose leg lengths to solve for.
#[derive(Debug, Clone, PartialEq)]
pub enum GsInput {
    /// Leg lengths (m).
    Lengths([f64; 6]),
    /// A pose of the platform.
    Pose(Pose),
}

/// One parsed batch problem.
#[derive(Debug, Clone, PartialEq)]
pub struct GsBatchProblem {
    /// The line's robot, when it gives one.
    pub robot: Option<GsPlatform>,
    /// The input.
    pub input: GsInput,
}

// The `id` and `robot` fields are also in the line of `crate::batch`: serde cannot flatten a
// shared part into a struct that denies unknown fields, so each line lists them.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    #[serde(default, rename = "id")]
    _id: serde_json::Value,
    robot: Option<RobotFile>,
    lengths: Option<Vec<f64>>,
    pose: Option<PoseJson>,
}

/// Parses one line; returns the line's `id` (null when absent or unreadable) beside the result.
///
/// ```
/// use legsight_solver::gs::batch::parse_line;
/// let (id, p) = parse_line(r#"{"id": 3, "lengths": [0.4, 0.4, 0.4, 0.4, 0.4, 0.4]}"#);
/// assert_eq!(id, serde_json::json!(3));
/// assert!(p.is_ok());
/// let (_, p) = parse_line(r#"{"id": 4, "lengths": [0.4, 0.4, 0.4, 0.4, 0.4]}"#);
/// assert!(p.unwrap_err().to_string().contains("6 legs"));
/// ```
pub fn parse_line(line: &str) -> (serde_json::Value, GsResult<GsBatchProblem>) {
    let (id, value) = read_object(line, "\"id\", \"lengths\" or \"pose\", ...");
    (
        id,
        value.map_err(GsError::InvalidInput).and_then(parse_value),
    )
}

fn parse_value(value: serde_json::Value) -> GsResult<GsBatchProblem> {
    let line: Line = serde_json::from_value(value)
        .map_err(|e| GsError::InvalidInput(format!("invalid batch line: {e}")))?;
    let robot = line
        .robot
        .as_ref()
        .map(GsPlatform::from_robot_file)
        .transpose()?;
    let input = match (&line.lengths, &line.pose) {
        (Some(l), None) => GsInput::Lengths(check_lengths(l)?),
        (None, Some(p)) => GsInput::Pose(p.pose()?),
        _ => {
            return Err(GsError::InvalidInput(
                "a batch line needs exactly one of `lengths` and `pose`".into(),
            ));
        }
    };
    Ok(GsBatchProblem { robot, input })
}

impl GsBatchProblem {
    /// The platform the problem is posed on: its own, or `default`.
    pub fn platform<'a>(&'a self, default: &'a GsPlatform) -> &'a GsPlatform {
        self.robot.as_ref().unwrap_or(default)
    }

    /// Solves the problem on its own robot, or on `default` when the line gives none.
    ///
    /// # Errors
    /// As [`solve()`].
    pub fn solve(&self, default: &GsPlatform, options: &GsOptions) -> GsResult<GsFk> {
        let platform = self.platform(default);
        let lengths = match &self.input {
            GsInput::Lengths(l) => *l,
            GsInput::Pose(p) => platform.lengths(p),
        };
        solve(platform, &lengths, options)
    }
}
