//! The plan document: the JSON form of a [`Plan`], written by `legsight plan --json` and read
//! back by `legsight simulate --plan FILE`.
//!
//! `{"feasible", "reason" (null when feasible), "segments": [{"s_start", "s_end", "t_start",
//! "t_end", "legs", "min_singularity_distance", "min_separation", "max_position_error_m"}],
//! "switches", "from", "to", "via", "duration"}`; poses are `[x, y, z, qw, qx, qy, qz]`
//! (`[x, y, z]` accepted on input), `s` is the trajectory parameter `t / T`, `legs` 1-based,
//! `min_separation` null when no other real solution exists along the stretch.

use super::Plan;
use crate::error::{Result, SolverError};
use crate::legs::LegSet;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::trajectory::Trajectory;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Largest plan file [`PlanDocument::read`] reads (bytes).
pub const MAX_PLAN_BYTES: u64 = 1 << 24;

/// One stretch of a plan document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentDocument {
    /// Start of the stretch (trajectory parameter).
    pub s_start: f64,
    /// End of the stretch.
    pub s_end: f64,
    /// Start time (s).
    pub t_start: f64,
    /// End time (s).
    pub t_end: f64,
    /// Observed legs, 1-based.
    pub legs: Vec<i64>,
    /// Smallest singularity distance along the stretch.
    pub min_singularity_distance: f64,
    /// Smallest distance (m) to another real solution (null: none).
    pub min_separation: Option<f64>,
    /// Largest maximal position error (m).
    pub max_position_error_m: f64,
}

/// The plan document (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanDocument {
    /// Whether a plan exists.
    pub feasible: bool,
    /// Where and why not (null when feasible).
    pub reason: Option<String>,
    /// The stretches, in order.
    pub segments: Vec<SegmentDocument>,
    /// Number of switches.
    pub switches: usize,
    /// Start pose.
    pub from: Vec<f64>,
    /// Goal pose.
    pub to: Vec<f64>,
    /// Via points, in order.
    pub via: Vec<Vec<f64>>,
    /// Duration of the trajectory (s).
    pub duration: f64,
}

fn pose_array(p: &Pose) -> Vec<f64> {
    let mut v = p.position_array().to_vec();
    v.extend_from_slice(&p.canonical_quaternion());
    v
}

fn parse_pose(name: &str, v: &[f64]) -> Result<Pose> {
    let bad = |m: String| SolverError::InvalidInput(format!("plan file: {name}: {m}"));
    match v.len() {
        3 => Pose::try_from_parts([v[0], v[1], v[2]], [1.0, 0.0, 0.0, 0.0]),
        7 => Pose::try_from_parts([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]),
        k => {
            return Err(bad(format!(
                "a pose needs 3 or 7 numbers [x, y, z, qw, qx, qy, qz], got {k}"
            )));
        }
    }
    .map_err(|e| bad(e.to_string()))
}

impl PlanDocument {
    /// The document of a plan.
    pub fn from_plan(plan: &Plan) -> Self {
        let w = plan.trajectory.waypoints();
        Self {
            feasible: plan.feasible,
            reason: plan.reason.clone(),
            segments: plan
                .segments
                .iter()
                .map(|g| SegmentDocument {
                    s_start: g.s_start,
                    s_end: g.s_end,
                    t_start: g.t_start,
                    t_end: g.t_end,
                    legs: g.legs.one_based().iter().map(|&n| n as i64).collect(),
                    min_singularity_distance: g.min_singularity_distance,
                    min_separation: g.min_separation.is_finite().then_some(g.min_separation),
                    max_position_error_m: g.max_position_error,
                })
                .collect(),
            switches: plan.switches,
            from: pose_array(&w[0]),
            to: pose_array(&w[w.len() - 1]),
            via: w[1..w.len() - 1].iter().map(pose_array).collect(),
            duration: plan.trajectory.duration(),
        }
    }

    /// Reads a document from JSON text; any malformed or unknown field is a one-line
    /// [`SolverError::InvalidInput`].
    pub fn parse(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| {
            SolverError::InvalidInput(format!("plan file: {}", e.to_string().replace('\n', " ")))
        })
    }

    /// Reads a document from the file at `path`, refusing one larger than
    /// [`MAX_PLAN_BYTES`]; an unreadable, too large or malformed file is a one-line
    /// [`SolverError::InvalidInput`] (the caller names the file).
    pub fn read(path: &Path) -> Result<Self> {
        let io = |e: std::io::Error| SolverError::InvalidInput(e.to_string());
        let len = std::fs::metadata(path).map_err(io)?.len();
        if len > MAX_PLAN_BYTES {
            return Err(SolverError::InvalidInput(format!(
                "the file is too large ({len} bytes)"
            )));
        }
        Self::parse(&std::fs::read_to_string(path).map_err(io)?)
    }

    /// The trajectory and the schedule `(s_start, legs)` of a feasible document, checked:
    /// segments in order, contiguous from `s = 0` to `s = 1`, times `t = s T`, valid leg sets,
    /// `switches` one less than the segments.
    pub fn schedule(&self, robot: &Robot) -> Result<(Trajectory, Vec<(f64, LegSet)>)> {
        let bad = |m: String| SolverError::InvalidInput(format!("plan file: {m}"));
        if !self.feasible {
            return Err(bad(format!(
                "the plan is not feasible: {}",
                self.reason.as_deref().unwrap_or("no reason given")
            )));
        }
        let from = parse_pose("from", &self.from)?;
        let to = parse_pose("to", &self.to)?;
        let via = self
            .via
            .iter()
            .enumerate()
            .map(|(k, v)| parse_pose(&format!("via point {}", k + 1), v))
            .collect::<Result<Vec<_>>>()?;
        let trajectory = Trajectory::new(robot, &from, &via, &to, self.duration)?;
        if self.segments.is_empty() {
            return Err(bad("a feasible plan needs at least one segment".into()));
        }
        if self.switches + 1 != self.segments.len() {
            return Err(bad(format!(
                "{} segments need {} switches, the file says {}",
                self.segments.len(),
                self.segments.len() - 1,
                self.switches
            )));
        }
        let tol = 1e-9;
        let mut out = Vec::with_capacity(self.segments.len());
        let mut expected = 0.0;
        for (k, g) in self.segments.iter().enumerate() {
            let name = format!("segment {}", k + 1);
            let legs = LegSet::from_one_based(&g.legs).map_err(|e| bad(format!("{name}: {e}")))?;
            let ok = g.s_start.is_finite()
                && g.s_end.is_finite()
                && (g.s_start - expected).abs() <= tol
                && g.s_end > g.s_start
                && g.s_end <= 1.0 + tol;
            if !ok {
                return Err(bad(format!(
                    "{name} covers s = [{}, {}], expected a stretch starting at s = {expected} \
                     inside [0, 1]",
                    g.s_start, g.s_end
                )));
            }
            let t_ok = (g.t_start - g.s_start * self.duration).abs()
                <= tol * self.duration.max(1.0)
                && (g.t_end - g.s_end * self.duration).abs() <= tol * self.duration.max(1.0);
            if !t_ok {
                return Err(bad(format!(
                    "{name}: times [{}, {}] s do not match s * duration",
                    g.t_start, g.t_end
                )));
            }
            out.push((g.s_start, legs));
            expected = g.s_end;
        }
        if (expected - 1.0).abs() > tol {
            return Err(bad(format!(
                "the segments end at s = {expected}, not at s = 1"
            )));
        }
        Ok((trajectory, out))
    }
}
