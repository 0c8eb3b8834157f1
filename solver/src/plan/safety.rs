//! Safety of every candidate leg set at the samples of a trajectory, and between them.

use super::{Observability, PlanOptions};
use crate::accuracy::{error_blocks, max_norm_over_discs};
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
    /// The sample was evaluated for this set (an unevaluated one is never safe).
    pub(crate) evaluated: bool,
}

impl SampleMargin {
    pub(crate) fn safe(&self, o: &PlanOptions) -> bool {
        self.evaluated
            && self.observable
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

/// The candidate leg sets of a plan and the triples they contain.
#[derive(Debug, Clone)]
pub(crate) struct Candidates {
    /// Every set of the requested sizes.
    pub(crate) sets: Vec<LegSet>,
    /// The 20 triples.
    pub(crate) triples: Vec<LegTriple>,
    /// `subsets[j]`: the triples (indices into `triples`) contained in set `j`.
    pub(crate) subsets: Vec<Vec<usize>>,
}

impl Candidates {
    /// The sets of the given sizes (3 to 6).
    pub(crate) fn new(sizes: &[usize]) -> Result<Self> {
        let mut sizes = sizes.to_vec();
        sizes.sort_unstable();
        sizes.dedup();
        let mut sets = Vec::new();
        for &k in &sizes {
            sets.extend(LegSet::all_of_size(k)?);
        }
        let triples: Vec<LegTriple> = LegSet::all_of_size(3)?
            .iter()
            .filter_map(LegSet::as_triple)
            .collect();
        let subsets = sets
            .iter()
            .map(|set| {
                (0..triples.len())
                    .filter(|&t| triples[t].0.iter().all(|i| set.indices().contains(i)))
                    .collect()
            })
            .collect();
        Ok(Self {
            sets,
            triples,
            subsets,
        })
    }
}

/// Fills in the maximal position error (eq. 15, discs of radius `rho`) of set `j` at sample
/// `i` for every `(j, i)` with `wanted(j, i)` where the set is safe, in parallel over the
/// sets; the others keep an infinite error.
pub(crate) fn fill_errors(
    at: &mut [Vec<SampleMargin>],
    robot: &Robot,
    poses: &[Pose],
    c: &Candidates,
    options: &PlanOptions,
    rho: f64,
    wanted: &(dyn Fn(usize, usize) -> bool + Sync),
) {
    at.par_iter_mut().enumerate().for_each(|(j, row)| {
        for (i, m) in row.iter_mut().enumerate() {
            if wanted(j, i) && m.safe(options) {
                m.max_position_error = match error_blocks(robot, &c.sets[j], &poses[i]) {
                    Ok(Some(b)) => max_norm_over_discs(&b.position[..b.k])
                        .map(|x| rho * x.value)
                        .unwrap_or(f64::INFINITY),
                    _ => f64::INFINITY,
                };
            }
        }
    });
}

/// The margins of the sets at the samples (`[set][sample]`), computed in parallel over the
/// samples, for the `(set, sample)` pairs with `need(set, sample)` (the others are left
/// unevaluated: never safe). Every margin except the accuracy ([`fill_errors`]); the
/// singularity distance only where the set is observable, holds the actual pose and is
/// separated by at least [`PlanOptions::min_separation`] (elsewhere it cannot make the set
/// safe), unless `complete` (for a reason).
pub(crate) fn margins(
    robot: &Robot,
    poses: &[Pose],
    c: &Candidates,
    options: &PlanOptions,
    observer: &dyn Observability,
    need: &(dyn Fn(usize, usize) -> bool + Sync),
    complete: bool,
) -> Vec<Vec<SampleMargin>> {
    let min_separation = if complete {
        0.0
    } else {
        options.min_separation
    };
    let per_sample: Vec<Vec<SampleMargin>> = poses
        .par_iter()
        .enumerate()
        .map(|(i, pose)| sample_margins(robot, pose, i, c, observer, need, min_separation))
        .collect();
    // Transpose to [set][sample].
    (0..c.sets.len())
        .map(|j| per_sample.iter().map(|row| row[j]).collect())
        .collect()
}

/// The margins of the needed sets at sample `i` (pose `pose`): one hidden FK solve per
/// triple of a needed set, then per needed set the observability, the solution test, the
/// separation and, where it is at least `min_separation`, the singularity distance.
fn sample_margins(
    robot: &Robot,
    pose: &Pose,
    i: usize,
    c: &Candidates,
    observer: &dyn Observability,
    need: &(dyn Fn(usize, usize) -> bool + Sync),
    min_separation: f64,
) -> Vec<SampleMargin> {
    let unevaluated = SampleMargin {
        singularity_distance: 0.0,
        separation: 0.0,
        max_position_error: f64::INFINITY,
        observable: false,
        holds_actual: false,
        evaluated: false,
    };
    let needed: Vec<bool> = (0..c.sets.len()).map(|j| need(j, i)).collect();
    if !needed.contains(&true) {
        return vec![unevaluated; c.sets.len()];
    }
    let valid = inverse(robot, pose).is_ok();
    let seen = observer.mask(pose);
    let mut tri: Vec<Option<(bool, f64)>> = vec![None; c.triples.len()];
    for (j, sub) in c.subsets.iter().enumerate() {
        for &t in sub.iter().filter(|_| needed[j] && valid) {
            if tri[t].is_none() {
                tri[t] = Some(triple_sample(robot, c.triples[t], pose).unwrap_or((false, 0.0)));
            }
        }
    }
    let tri = |t: usize| tri[t].unwrap_or((false, 0.0));
    c.sets
        .iter()
        .zip(&c.subsets)
        .zip(&needed)
        .map(|((set, sub), &needed)| {
            if !needed {
                return unevaluated;
            }
            let observable = set.indices().iter().all(|&n| seen[n]);
            let holds_actual = valid && sub.iter().all(|&k| tri(k).0);
            let separation = sub.iter().map(|&k| tri(k).1).fold(0.0, f64::max);
            let singularity_distance =
                if valid && observable && holds_actual && separation >= min_separation {
                    crate::singularity::singularity_distance(robot, set, pose).unwrap_or(0.0)
                } else {
                    0.0
                };
            SampleMargin {
                observable,
                holds_actual,
                separation,
                singularity_distance,
                evaluated: true,
                ..unevaluated
            }
        })
        .collect()
}
