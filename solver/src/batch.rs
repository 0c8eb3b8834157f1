//! The batch input format of `legsight fk --batch` (docs/cli.md): one JSON object a line,
//!
//! `{"id": any, "robot": {"base": [[x,y,z] x6], "platform": [[x,y,z] x6]} (optional),
//!   "legs": [i,j,k], "directions": [[x,y,z] x3]}`, or `"pose": {"position": [..],
//!   "quaternion": [..]}` instead of `directions`.
//!
//! Parsing never panics; a bad line gives an error message and, when it could be read, its id.

use crate::error::{Result, SolverError};
use crate::hidden::{self, HiddenFk};
use crate::legs::LegTriple;
use crate::pose::Pose;
use crate::robot::{Robot, RobotFile};
use crate::roots::RootFinder;
use nalgebra::Vector3;
use serde::Deserialize;

/// What a line observes: three directions, or the pose at which to take them.
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    /// Observed unit directions, in the order of the legs.
    Directions([Vector3<f64>; 3]),
    /// A pose of the real robot; the directions come from inverse kinematics.
    Pose(Pose),
}

/// One parsed batch problem.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchProblem {
    /// The line's robot, when it gives one.
    pub robot: Option<Robot>,
    /// The observed legs.
    pub legs: LegTriple,
    /// What is observed.
    pub observation: Observation,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    #[serde(default, rename = "id")]
    _id: serde_json::Value,
    robot: Option<RobotFile>,
    legs: Vec<i64>,
    directions: Option<Vec<[f64; 3]>>,
    pose: Option<PoseJson>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseJson {
    position: [f64; 3],
    #[serde(default = "identity")]
    quaternion: [f64; 4],
}

fn identity() -> [f64; 4] {
    [1.0, 0.0, 0.0, 0.0]
}

/// Parses one line. Returns the line's `id` (null when absent or unreadable) beside the result.
///
/// ```
/// use legsight_solver::batch::parse_line;
/// let (id, p) = parse_line(r#"{"id": 7, "legs": [1,2,4], "pose": {"position": [-0.1,0.1,0.3]}}"#);
/// assert_eq!(id, serde_json::json!(7));
/// assert!(p.is_ok());
/// let (id, p) = parse_line(r#"{"id": "x", "legs": [1,2,9], "pose": {"position": [0,0,0.3]}}"#);
/// assert_eq!(id, serde_json::json!("x"));
/// assert!(p.is_err());
/// ```
pub fn parse_line(line: &str) -> (serde_json::Value, Result<BatchProblem>) {
    let value: serde_json::Value = match serde_json::from_str(line) {
        Ok(v) => v,
        Err(e) => {
            return (
                serde_json::Value::Null,
                Err(SolverError::InvalidInput(format!(
                    "malformed JSON line: {e}"
                ))),
            );
        }
    };
    let id = value.get("id").cloned().unwrap_or(serde_json::Value::Null);
    (id, parse_value(value))
}

fn parse_value(value: serde_json::Value) -> Result<BatchProblem> {
    if !value.is_object() {
        return Err(SolverError::InvalidInput(
            "invalid batch line: expected a JSON object {\"id\", \"legs\", ...}".into(),
        ));
    }
    let line: Line = serde_json::from_value(value)
        .map_err(|e| SolverError::InvalidInput(format!("invalid batch line: {e}")))?;
    let robot = line.robot.as_ref().map(RobotFile::build).transpose()?;
    if line.legs.len() != 3 {
        return Err(SolverError::InvalidLegs(format!(
            "expected 3 legs, got {}",
            line.legs.len()
        )));
    }
    let legs = LegTriple::from_one_based([line.legs[0], line.legs[1], line.legs[2]])?;
    let observation = match (&line.directions, &line.pose) {
        (Some(d), None) => {
            if d.len() != 3 {
                return Err(SolverError::InvalidDirection(format!(
                    "expected 3 directions, got {}",
                    d.len()
                )));
            }
            Observation::Directions([0, 1, 2].map(|m| Vector3::from(d[m])))
        }
        (None, Some(p)) => Observation::Pose(Pose::try_from_parts(p.position, p.quaternion)?),
        _ => {
            return Err(SolverError::InvalidInput(
                "a batch line needs exactly one of `directions` and `pose`".into(),
            ));
        }
    };
    Ok(BatchProblem {
        robot,
        legs,
        observation,
    })
}

impl BatchProblem {
    /// Solves the problem on its own robot, or on `default` when the line gives none.
    pub fn solve(&self, default: &Robot) -> Result<HiddenFk> {
        self.solve_with(default, RootFinder::default())
    }

    /// [`BatchProblem::solve`] with a chosen root finder ([`hidden::solve_with`]).
    pub fn solve_with(&self, default: &Robot, finder: RootFinder) -> Result<HiddenFk> {
        let robot = self.robot.as_ref().unwrap_or(default);
        let directions = match &self.observation {
            Observation::Directions(d) => *d,
            Observation::Pose(p) => {
                let u = crate::kinematics::inverse(robot, p)?.directions;
                self.legs.0.map(|i| u[i])
            }
        };
        hidden::solve_with(robot, self.legs, &directions, finder)
    }

    /// The robot the problem is posed on.
    pub fn robot<'a>(&'a self, default: &'a Robot) -> &'a Robot {
        self.robot.as_ref().unwrap_or(default)
    }
}
