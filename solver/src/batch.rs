//! The batch input format of `legsight fk --batch` (docs/cli.md): one JSON object a line,
//!
//! `{"id": any, "robot": {"base": [[x,y,z] x6], "platform": [[x,y,z] x6]} (optional),
//!   "legs": [i,j,k], "directions": [[x,y,z] x3]}`, or `"pose": {"position": [..],
//!   "quaternion": [..]}` instead of `directions`, or `"limbs": [[[a,b,c], [a,b,c]] x3]` (the
//!   pixel lines of the two limbs of each observed leg, any scale and sign, seen by a camera:
//!   the `camera` table of the line's robot, or the caller's camera, see
//!   [`BatchProblem::solve_with`]).
//!
//! Parsing never panics; a bad line gives an error message and, when it could be read, its id.

use crate::camera::Camera;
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
    /// The pixel lines of the two limbs of each observed leg, rebuilt into directions by a
    /// camera.
    Limbs([[[f64; 3]; 2]; 3]),
}

/// One parsed batch problem.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchProblem {
    /// The line's robot, when it gives one.
    pub robot: Option<Robot>,
    /// The camera of the line's robot (its `camera` table), when it gives one.
    pub camera: Option<Camera>,
    /// The observed legs.
    pub legs: LegTriple,
    /// What is observed.
    pub observation: Observation,
}

// The `id` and `robot` fields are also in the line of `gs::batch`: serde cannot flatten a
// shared part into a struct that denies unknown fields, so each line lists them.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    #[serde(default, rename = "id")]
    _id: serde_json::Value,
    robot: Option<RobotFile>,
    legs: Vec<i64>,
    directions: Option<Vec<[f64; 3]>>,
    pose: Option<PoseJson>,
    limbs: Option<Vec<[[f64; 3]; 2]>>,
}

/// The `pose` object of a batch line (`fk --batch`, `gsfk --batch`): `position` and an optional
/// `quaternion` (identity by default).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PoseJson {
    position: [f64; 3],
    #[serde(default = "identity")]
    quaternion: [f64; 4],
}

fn identity() -> [f64; 4] {
    [1.0, 0.0, 0.0, 0.0]
}

impl PoseJson {
    /// The validated pose ([`Pose::try_from_parts`]).
    pub(crate) fn pose(&self) -> Result<Pose> {
        Pose::try_from_parts(self.position, self.quaternion)
    }
}

/// Reads one batch line as JSON: its `id` (null when absent or unreadable) and the line's
/// object, or the message for a line that is not JSON or not an object (`keys` names the
/// expected keys in that message).
pub(crate) fn read_object(
    line: &str,
    keys: &str,
) -> (
    serde_json::Value,
    std::result::Result<serde_json::Value, String>,
) {
    let value: serde_json::Value = match serde_json::from_str(line) {
        Ok(v) => v,
        Err(e) => {
            return (
                serde_json::Value::Null,
                Err(format!("malformed JSON line: {e}")),
            );
        }
    };
    let id = value.get("id").cloned().unwrap_or(serde_json::Value::Null);
    if !value.is_object() {
        return (
            id,
            Err(format!(
                "invalid batch line: expected a JSON object {{{keys}}}"
            )),
        );
    }
    (id, Ok(value))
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
    let (id, value) = read_object(line, "\"id\", \"legs\", ...");
    (
        id,
        value
            .map_err(SolverError::InvalidInput)
            .and_then(parse_value),
    )
}

fn parse_value(value: serde_json::Value) -> Result<BatchProblem> {
    let line: Line = serde_json::from_value(value)
        .map_err(|e| SolverError::InvalidInput(format!("invalid batch line: {e}")))?;
    let robot = line.robot.as_ref().map(RobotFile::build).transpose()?;
    let camera = match &line.robot {
        Some(r) => r.build_camera()?,
        None => None,
    };
    if line.legs.len() != 3 {
        return Err(SolverError::InvalidLegs(format!(
            "expected 3 legs, got {}",
            line.legs.len()
        )));
    }
    let legs = LegTriple::from_one_based([line.legs[0], line.legs[1], line.legs[2]])?;
    let observation = match (&line.directions, &line.pose, &line.limbs) {
        (Some(d), None, None) => {
            if d.len() != 3 {
                return Err(SolverError::InvalidDirection(format!(
                    "expected 3 directions, got {}",
                    d.len()
                )));
            }
            Observation::Directions([0, 1, 2].map(|m| Vector3::from(d[m])))
        }
        (None, Some(p), None) => Observation::Pose(p.pose()?),
        (None, None, Some(l)) => {
            if l.len() != 3 {
                return Err(SolverError::InvalidLimbs(format!(
                    "expected the limbs of 3 legs, got {}",
                    l.len()
                )));
            }
            Observation::Limbs([l[0], l[1], l[2]])
        }
        _ => {
            return Err(SolverError::InvalidInput(
                "a batch line needs exactly one of `directions`, `pose` and `limbs`".into(),
            ));
        }
    };
    Ok(BatchProblem {
        robot,
        camera,
        legs,
        observation,
    })
}

impl BatchProblem {
    /// Solves the problem on its own robot, or on `default` when the line gives none (a
    /// `limbs` line needs its robot's `camera` table here; see [`BatchProblem::solve_with`]).
    pub fn solve(&self, default: &Robot) -> Result<HiddenFk> {
        self.solve_with(default, None, RootFinder::default())
    }

    /// Solves the problem on its own robot (or `default`) with a chosen root finder
    /// ([`hidden::solve_with`]); `limbs` are rebuilt by the camera of the line's robot, else by
    /// `camera`.
    pub fn solve_with(
        &self,
        default: &Robot,
        camera: Option<&Camera>,
        finder: RootFinder,
    ) -> Result<HiddenFk> {
        let robot = self.robot.as_ref().unwrap_or(default);
        let directions = match &self.observation {
            Observation::Directions(d) => *d,
            Observation::Pose(p) => {
                let u = crate::kinematics::inverse(robot, p)?.directions;
                self.legs.0.map(|i| u[i])
            }
            Observation::Limbs(l) => {
                let camera = self.camera.as_ref().or(camera).ok_or_else(|| {
                    SolverError::InvalidInput(
                        "a `limbs` line needs a camera: a `camera` table in the line's robot, or --camera".into(),
                    )
                })?;
                return camera.solve_from_limbs(robot, self.legs, l);
            }
        };
        hidden::solve_with(robot, self.legs, &directions, finder)
    }

    /// The robot the problem is posed on.
    pub fn robot<'a>(&'a self, default: &'a Robot) -> &'a Robot {
        self.robot.as_ref().unwrap_or(default)
    }
}
