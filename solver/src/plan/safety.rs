//! Safety of every candidate leg set at the samples of a trajectory, and between them.

use super::{Observability, PlanOptions};
use crate::accuracy::{cone_radius, error_blocks, max_norm_over_discs};
use crate::error::Result;
use crate::hidden;
use crate::kinematics::inverse;
use crate::legs::{LegSet, LegTriple};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::track::{self, CollisionKind, POSE_MATCH_TOLERANCE, TrackOptions};
use crate::trajectory::{Trajectory, TrajectoryPath};
use rayon::prelude::*;

/// One leg set at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SampleMargin {
    /// Singularity distance of the set at the actual pose (0 when singular or undefined).
    pub(crate) singularity_distance: f64,
    /// Distance `|dp| + L |d angle|` (m) from the actual pose to the nearest other real solution
    /// (infinite when there is none); for 4 to 6 legs the largest of its triples' (a lower
    /// bound).
    pub(crate) separation: f64,
    /// Maximal position error (m) of eq. 15 at the actual pose (infinite when singular).
    pub(crate) max_position_error: f64,
    /// All legs of the set observable at the pose.
    pub(crate) observable: bool,
    /// The actual pose is a real solution of the set's hidden robot.
    pub(crate) holds_actual: bool,
}

impl SampleMargin {
    pub(crate) fn safe(&self, o: &PlanOptions) -> bool {
        self.observable
            && self.holds_actual
            && self.singularity_distance >= o.min_singularity
            && self.separation >= o.min_separation
    }

    /// How far the sample is from the thresholds: `min(d / d_min, sep / sep_min)` (at least 1
    /// when safe, 0 when not observable or not holding the actual pose).
    pub(crate) fn margin(&self, o: &PlanOptions) -> f64 {
        if !(self.observable && self.holds_actual) {
            return 0.0;
        }
        (self.singularity_distance / o.min_singularity).min(self.separation / o.min_separation)
    }
}

/// Why a set is not safe at a sample.
pub(crate) fn failure(m: &SampleMargin, o: &PlanOptions) -> String {
    if !m.observable {
        "a leg is not observable".into()
    } else if !m.holds_actual {
        "the actual pose is not a real solution of its hidden robot".into()
    } else if m.singularity_distance < o.min_singularity {
        format!(
            "singularity distance {:.4} < {}",
            m.singularity_distance, o.min_singularity
        )
    } else {
        format!(
            "another assembly mode {:.4} m away (< {} m)",
            m.separation, o.min_separation
        )
    }
}

/// The continuation of a triple along the whole trajectory: where its actual branch meets
/// another one, and from where on the branch is no longer known to be the actual pose.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BranchCheck {
    /// Trajectory parameters `s` of the meetings of the actual branch with another branch.
    pub(crate) meetings: Vec<f64>,
    /// From this `s` on, nothing is verified (`None`: verified to the end).
    pub(crate) unverified_from: Option<f64>,
    /// Why the verification stopped, when it did.
    pub(crate) note: Option<String>,
}

impl BranchCheck {
    /// Whether the open stretch `(a, b]` is verified free of meetings.
    pub(crate) fn clear(&self, a: f64, b: f64) -> bool {
        self.unverified_from.is_none_or(|u| b < u)
            && !self.meetings.iter().any(|&s| s > a && s <= b)
    }
}

/// Tracks all 8 branches of `legs` along the trajectory and follows the actual one.
pub(crate) fn check_branch(robot: &Robot, trajectory: &Trajectory, legs: LegTriple) -> BranchCheck {
    let lost = |note: String| BranchCheck {
        meetings: Vec::new(),
        unverified_from: Some(0.0),
        note: Some(note),
    };
    let path = match TrajectoryPath::new(robot, trajectory, legs, 0.0, 1.0) {
        Ok(p) => p,
        Err(e) => return lost(e.to_string()),
    };
    let t = match track::track(robot, &path, &TrackOptions::default()) {
        Ok(t) => t,
        Err(e) => return lost(format!("the continuation failed: {e}")),
    };
    let Some(b0) = t.branch_at(&trajectory.from()) else {
        return lost("the start pose is not a solution at the start".into());
    };
    let mut meetings = Vec::new();
    let mut unverified_from = None;
    let mut note = None;
    for c in t.collisions.iter().filter(|c| c.branches.contains(&b0)) {
        meetings.push(c.s);
        if c.kind != CollisionKind::Crossing {
            // A fold on a pose path cannot involve the actual pose (it stays real and smooth):
            // the labels may have swapped, so nothing beyond is trusted.
            unverified_from = Some(c.s);
            note = Some(format!("the actual branch met a fold at s = {:.4}", c.s));
            break;
        }
    }
    if unverified_from.is_none() {
        let ends_at_goal = t.end_pose(b0).is_some_and(|p| {
            p.distance_to(&trajectory.to()) + robot.scale() * p.angle_to(&trajectory.to())
                <= POSE_MATCH_TOLERANCE
        });
        if !ends_at_goal {
            let from = meetings.first().copied().unwrap_or(0.0);
            unverified_from = Some(from);
            note = Some("the tracked actual branch does not end at the goal".into());
        }
    }
    BranchCheck {
        meetings,
        unverified_from,
        note,
    }
}

/// Per triple and sample: the hidden solutions at the actual pose.
fn triple_sample(robot: &Robot, legs: LegTriple, pose: &Pose) -> Result<(bool, f64)> {
    let fk = hidden::solve_at_pose(robot, legs, pose)?;
    let l = robot.scale();
    let dist = |p: &Pose| p.distance_to(pose) + l * p.angle_to(pose);
    let Some((actual, d)) = fk
        .real_solutions()
        .enumerate()
        .filter_map(|(i, s)| s.pose.map(|p| (i, dist(&p))))
        .min_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return Ok((false, 0.0));
    };
    let separation = fk
        .real_solutions()
        .enumerate()
        .filter(|(i, _)| *i != actual)
        .filter_map(|(_, s)| s.pose.map(|p| dist(&p)))
        .fold(f64::INFINITY, f64::min);
    Ok((d <= POSE_MATCH_TOLERANCE, separation))
}

/// Singularity distance and maximal position error of a set at a pose; the error (the costly
/// part) only when the distance reaches `min_singularity` (infinite otherwise: not used).
fn set_accuracy(
    robot: &Robot,
    legs: &LegSet,
    pose: &Pose,
    rho: f64,
    min_singularity: f64,
) -> (f64, f64) {
    match error_blocks(robot, legs, pose) {
        Ok(Some(b)) if b.singularity_distance >= min_singularity => {
            let e = max_norm_over_discs(&b.position[..b.k])
                .map(|m| rho * m.value)
                .unwrap_or(f64::INFINITY);
            (b.singularity_distance, e)
        }
        Ok(Some(b)) => (b.singularity_distance, f64::INFINITY),
        _ => (0.0, f64::INFINITY),
    }
}

/// The margins of every set at every sample (`[set][sample]`), computed in parallel over the
/// samples. `triples[t]` lists the triple index of each of the 20 triples; `subsets[j]` the
/// triples (indices into `triples`) contained in set `j`.
pub(crate) fn margins(
    robot: &Robot,
    poses: &[Pose],
    sets: &[LegSet],
    triples: &[LegTriple],
    subsets: &[Vec<usize>],
    options: &PlanOptions,
    observer: &dyn Observability,
) -> Result<Vec<Vec<SampleMargin>>> {
    let rho = cone_radius(options.phi)?;
    let per_sample: Vec<Vec<SampleMargin>> = poses
        .par_iter()
        .map(|pose| {
            let valid = inverse(robot, pose).is_ok();
            let seen = observer.mask(pose);
            let tri: Vec<(bool, f64)> = triples
                .iter()
                .map(|&t| {
                    if valid {
                        triple_sample(robot, t, pose).unwrap_or((false, 0.0))
                    } else {
                        (false, 0.0)
                    }
                })
                .collect();
            sets.iter()
                .zip(subsets)
                .map(|(set, sub)| {
                    let observable = set.indices().iter().all(|&n| seen[n]);
                    let holds_actual = valid && sub.iter().all(|&k| tri[k].0);
                    let separation = sub.iter().map(|&k| tri[k].1).fold(0.0, f64::max);
                    let usable = valid && observable && holds_actual;
                    let (singularity_distance, max_position_error) =
                        if usable && separation >= options.min_separation {
                            set_accuracy(robot, set, pose, rho, options.min_singularity)
                        } else if usable {
                            let d = crate::singularity::singularity_distance(robot, set, pose);
                            (d.unwrap_or(0.0), f64::INFINITY)
                        } else {
                            (0.0, f64::INFINITY)
                        };
                    SampleMargin {
                        singularity_distance,
                        separation,
                        max_position_error,
                        observable,
                        holds_actual,
                    }
                })
                .collect()
        })
        .collect();
    // Transpose to [set][sample].
    Ok((0..sets.len())
        .map(|j| per_sample.iter().map(|row| row[j]).collect())
        .collect())
}
