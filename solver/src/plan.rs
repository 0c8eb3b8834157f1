//! Planning which legs to observe along a trajectory, and where to switch.
//!
//! The paper's Section V advises giving the controller a trajectory rather than a set-point,
//! "in order to avoid crossing singularities inadvertently". Along a trajectory
//! ([`crate::trajectory`]) the real robot follows the desired poses `x_d(s)` (`s = t / T`), so
//! the hidden robot of an observed set follows the pose-line path of its observations, and
//! whether it stays on the actual branch can be checked before the motion.
//!
//! **Safety.** A leg set (3 to 6 legs) is *safe* at `s` when, at the actual pose `x_d(s)`,
//!
//! - every leg of the set is observable ([`Observability`]: all legs, a caller's predicate, or
//!   what a camera sees, [`plan_with_camera`]);
//! - the actual pose is a real solution of the set's hidden robot;
//! - its singularity distance ([`crate::singularity`]) is at least
//!   [`PlanOptions::min_singularity`];
//! - every other real solution is at least [`PlanOptions::min_separation`] away, measured as
//!   `|dp| + L |d angle|` (`L` = [`Robot::scale`]). For 4 to 6 legs the separation used is the
//!   largest over the set's triples: every other pose consistent with all the set's legs is
//!   another real solution of each of its triples, so this is a lower bound;
//!
//! and it is safe on a stretch when it is safe at every sample of the stretch and its actual
//! branch meets no other branch between the samples. That is verified by continuation of all 8
//! solutions along the whole trajectory ([`crate::track::track`] on a
//! [`crate::trajectory::TrajectoryPath`]) for each triple; a 4- to 6-leg set is verified on an
//! interval when one of its triples is (its stacked Jacobian contains that triple's rows, and
//! its other consistent poses are among that triple's solutions). The thresholds are checked at
//! the samples ([`PlanOptions::samples`] intervals, uniform in `s`); a meeting of branches
//! (distance zero) is excluded everywhere by the continuation.
//!
//! **Schedule.** Interval `i` joins samples `i` and `i + 1`; a set is usable on it when it is
//! safe at both ends and verified between them. A plan assigns a usable set to every interval;
//! a switch happens at a sample where both sets are safe. Among all plans, dynamic programming
//! finds the one with the fewest switches, then the smallest worst maximal position error
//! (eq. 15, cones of half-angle [`PlanOptions::phi`]) over the samples each set is used at; the
//! cost is a sum and a maximum, so the per-(interval, set) optimum is global. Each switch is
//! then moved, within the stretch where both sets are usable and without raising the worst
//! error, to the sample with the largest safety margin of the two sets. When no plan exists,
//! [`Plan::reason`] names the first interval no set can use and why the closest set fails,
//! and the legs the observer does not observe there (each with the instant and why).
//!
//! **Order of the work** (each step only where the previous ones leave it needed; the plan is
//! the one full evaluation would give): one continuation per triple; the margins of a set
//! only at the samples of the intervals its continuation verifies (one hidden FK solve per
//! triple and sample, one singularity distance per set and sample); the fewest switches
//! (`schedule::fewest_switches`: a set is used on an interval by a fewest-switch plan
//! exactly when the forward and backward switch counts there add up to the fewest); the
//! accuracy only at the samples where such a plan may use the set. Continuations, samples and
//! accuracies each run in parallel.

mod document;
mod observability;
mod safety;
mod schedule;

pub use document::{MAX_PLAN_BYTES, PlanDocument, SegmentDocument};
pub use observability::{AllLegs, CameraView, Observability};

use crate::error::{Result, SolverError};
use crate::legs::{LEG_COUNT, LegSet};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::trajectory::Trajectory;
use rayon::prelude::*;
use safety::{BranchCheck, Candidates, SampleMargin};

/// Settings of the planner.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Leg-set sizes to consider (3 to 6).
    pub sizes: Vec<usize>,
    /// Number of sampling intervals along the trajectory (at least 2).
    pub samples: usize,
    /// Smallest singularity distance allowed (in `(0, 1)`).
    pub min_singularity: f64,
    /// Smallest distance (m) to another real solution allowed (positive).
    pub min_separation: f64,
    /// Observation cone half-angle (rad) of the accuracy figures.
    pub phi: f64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            sizes: vec![3],
            samples: 200,
            min_singularity: 1e-2,
            min_separation: 0.02,
            phi: 0.01f64.to_radians(),
        }
    }
}

impl PlanOptions {
    /// Refuses out-of-range settings with a message naming the setting.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(SolverError::InvalidParameter(m));
        if self.sizes.is_empty() || self.sizes.iter().any(|k| !(3..=6).contains(k)) {
            return bad(format!(
                "leg-set sizes must be 3 to 6, got {:?}",
                self.sizes
            ));
        }
        if !(2..=100_000).contains(&self.samples) {
            return bad(format!(
                "the number of samples must be 2 to 100000, got {}",
                self.samples
            ));
        }
        if !(self.min_singularity > 0.0 && self.min_singularity < 1.0) {
            return bad(format!(
                "the minimal singularity distance must be in (0, 1), got {}",
                self.min_singularity
            ));
        }
        if !(self.min_separation.is_finite() && self.min_separation > 0.0) {
            return bad(format!(
                "the minimal separation must be finite and positive, got {} m",
                self.min_separation
            ));
        }
        crate::accuracy::cone_radius(self.phi)?;
        Ok(())
    }
}

/// One stretch of a plan: a leg set from `s_start` to `s_end`.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Start and end of the stretch, as trajectory parameters `s = t / T`.
    pub s_start: f64,
    /// End of the stretch.
    pub s_end: f64,
    /// Start time (s).
    pub t_start: f64,
    /// End time (s).
    pub t_end: f64,
    /// The observed legs.
    pub legs: LegSet,
    /// Smallest singularity distance at the samples of the stretch.
    pub min_singularity_distance: f64,
    /// Smallest distance (m) to another real solution at the samples of the stretch.
    pub min_separation: f64,
    /// Largest maximal position error (m, eq. 15) at the samples of the stretch.
    pub max_position_error: f64,
}

/// The margins of the planned set at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleSample {
    /// Trajectory parameter.
    pub s: f64,
    /// Time (s).
    pub t: f64,
    /// Index of the segment in [`Plan::segments`] whose set is observed from this sample on.
    pub segment: usize,
    /// Its singularity distance.
    pub singularity_distance: f64,
    /// Its distance (m) to another real solution.
    pub separation: f64,
    /// Its maximal position error (m).
    pub max_position_error: f64,
}

/// A plan: leg sets along the trajectory (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The planned trajectory.
    pub trajectory: Trajectory,
    /// The settings used.
    pub options: PlanOptions,
    /// Whether a plan exists.
    pub feasible: bool,
    /// Where and why no plan exists (`None` when feasible).
    pub reason: Option<String>,
    /// The stretches, in order, covering `s` from 0 to 1 (empty when infeasible).
    pub segments: Vec<Segment>,
    /// Number of switches (`segments.len() - 1`).
    pub switches: usize,
    /// The planned set's margins at every sample (empty when infeasible).
    pub samples: Vec<ScheduleSample>,
}

impl Plan {
    /// The segment observed at trajectory parameter `s` (the last one from its start on).
    pub fn segment_at(&self, s: f64) -> Option<&Segment> {
        self.segments
            .iter()
            .find(|g| s < g.s_end)
            .or(self.segments.last())
    }
}

/// Plans the observed legs along `trajectory` with every leg observable (module docs).
///
/// ```
/// use legsight_solver::{Pose, Robot, plan, trajectory::Trajectory};
/// let robot = Robot::deltalab();
/// let tr = Trajectory::new(&robot, &Pose::from_position(0.0, 0.0, 0.3), &[],
///     &Pose::from_position(-0.1, 0.1, 0.3), 2.0).unwrap();
/// let p = plan::plan(&robot, &tr, &plan::PlanOptions::default()).unwrap();
/// assert!(p.feasible);
/// assert_eq!(p.segments.first().unwrap().s_start, 0.0);
/// assert_eq!(p.segments.last().unwrap().s_end, 1.0);
/// ```
pub fn plan(robot: &Robot, trajectory: &Trajectory, options: &PlanOptions) -> Result<Plan> {
    plan_with(robot, trajectory, options, &AllLegs)
}

/// [`plan`] through a camera fixed to the base: a set is safe at a sample only when the
/// camera observes all its legs there (both limbs keep a visible piece of at least its
/// `min_segment_px`, docs/camera.md); when no plan exists because of it, the reason names the
/// leg, the instant and why.
///
/// ```
/// use legsight_solver::{Pose, Robot, camera::Camera, plan, trajectory::Trajectory};
/// let robot = Robot::deltalab();
/// let tr = Trajectory::new(&robot, &Pose::from_position(0.0, 0.0, 0.3), &[],
///     &Pose::from_position(-0.1, 0.1, 0.3), 2.0).unwrap();
/// let o = plan::PlanOptions { samples: 40, ..Default::default() };
/// let p = plan::plan_with_camera(&robot, &tr, &o, &Camera::deltalab()).unwrap();
/// assert!(p.feasible);
/// // A camera that needs 5000 px of every limb sees none: no plan, and why.
/// let blind = Camera::deltalab().with_min_segment_px(5000.0).unwrap();
/// let p = plan::plan_with_camera(&robot, &tr, &o, &blind).unwrap();
/// assert!(p.reason.unwrap().contains("is not observable at s = 0.0000"));
/// ```
pub fn plan_with_camera(
    robot: &Robot,
    trajectory: &Trajectory,
    options: &PlanOptions,
    camera: &crate::camera::Camera,
) -> Result<Plan> {
    plan_with(robot, trajectory, options, &CameraView { robot, camera })
}

/// [`plan`] with only the legs `observer` observes usable at a pose: a set is safe at a
/// sample only when all its legs are observable there.
pub fn plan_with(
    robot: &Robot,
    trajectory: &Trajectory,
    options: &PlanOptions,
    observer: &dyn Observability,
) -> Result<Plan> {
    plan_pruned(robot, trajectory, options, observer, true)
}

/// [`plan_with`]; with `prune`, margins only where the continuation verifies the set and
/// accuracies only where a fewest-switch schedule uses it (module docs), else everywhere
/// (the same plan, the tests' reference).
fn plan_pruned(
    robot: &Robot,
    trajectory: &Trajectory,
    options: &PlanOptions,
    observer: &dyn Observability,
    prune: bool,
) -> Result<Plan> {
    options.validate()?;
    let rho = crate::accuracy::cone_radius(options.phi)?;
    let n = options.samples;
    let s_at = |i: usize| i as f64 / n as f64;
    let poses: Vec<Pose> = (0..=n).map(|i| trajectory.pose_at(s_at(i))).collect();
    let c = Candidates::new(&options.sizes)?;
    // 1. The continuations: where each set's actual branch is verified clear.
    let checks: Vec<BranchCheck> = c
        .triples
        .par_iter()
        .map(|&t| safety::check_branch(robot, trajectory, t))
        .collect();
    let clear: Vec<Vec<bool>> = c
        .subsets
        .iter()
        .map(|sub| {
            (0..n)
                .map(|i| sub.iter().any(|&t| checks[t].clear(s_at(i), s_at(i + 1))))
                .collect()
        })
        .collect();
    // 2. The margins, at the ends of the intervals where the set is verified clear.
    let near = |rows: &[Vec<bool>], j: usize, i: usize| {
        !prune || rows[j][i.min(n - 1)] || (i > 0 && rows[j][i - 1])
    };
    let need = |j, i| near(&clear, j, i);
    let mut margins = safety::margins(robot, &poses, &c, options, observer, &need, !prune);
    let usable: Vec<Vec<bool>> = (0..c.sets.len())
        .map(|j| {
            let m = &margins[j];
            (0..n)
                .map(|i| clear[j][i] && m[i].safe(options) && m[i + 1].safe(options))
                .collect()
        })
        .collect();
    let mut plan = Plan {
        trajectory: trajectory.clone(),
        options: options.clone(),
        feasible: false,
        reason: None,
        segments: Vec::new(),
        switches: 0,
        samples: Vec::new(),
    };
    // 3. The fewest switches; the accuracy only where a schedule with that few uses the set.
    let used = match schedule::fewest_switches(&usable) {
        Ok((_, used)) => used,
        Err(i) => {
            // The margins of every set at the interval's two samples, for the reason.
            let both = [poses[i], poses[i + 1]];
            let at = safety::margins(robot, &both, &c, options, observer, &|_, _| true, true);
            plan.reason = Some(no_plan_reason(
                trajectory, &c, &at, &checks, options, observer, i,
            ));
            return Ok(plan);
        }
    };
    let wanted = |j, i| near(&used, j, i);
    safety::fill_errors(&mut margins, robot, &poses, &c, options, rho, &wanted);
    let error: Vec<Vec<f64>> = margins
        .iter()
        .map(|m| m.iter().map(|x| x.max_position_error).collect())
        .collect();
    // 4. The best schedule among those, its switches moved to the largest margins.
    let mut assignment = schedule::schedule(&usable, &error)
        .expect("fewest_switches found a usable set on every interval");
    let bound = schedule::worst_error(&assignment, &error);
    let margin: Vec<Vec<f64>> = margins
        .iter()
        .map(|m| m.iter().map(|x| x.margin(options)).collect())
        .collect();
    schedule::centre_switches(&mut assignment, &usable, &error, &margin, bound);
    fill_plan(&mut plan, &assignment, &c.sets, &margins);
    Ok(plan)
}

/// Segments and per-sample margins of a feasible assignment.
fn fill_plan(
    plan: &mut Plan,
    assignment: &[usize],
    sets: &[LegSet],
    margins: &[Vec<SampleMargin>],
) {
    let n = assignment.len();
    let duration = plan.trajectory.duration();
    let s_at = |i: usize| i as f64 / n as f64;
    let mut start = 0;
    for i in 1..=n {
        if i < n && assignment[i] == assignment[start] {
            continue;
        }
        let j = assignment[start];
        let m = &margins[j][start..=i];
        plan.segments.push(Segment {
            s_start: s_at(start),
            s_end: s_at(i),
            t_start: s_at(start) * duration,
            t_end: s_at(i) * duration,
            legs: sets[j].clone(),
            min_singularity_distance: m
                .iter()
                .map(|x| x.singularity_distance)
                .fold(f64::INFINITY, f64::min),
            min_separation: m.iter().map(|x| x.separation).fold(f64::INFINITY, f64::min),
            max_position_error: m.iter().map(|x| x.max_position_error).fold(0.0, f64::max),
        });
        start = i;
    }
    plan.switches = plan.segments.len() - 1;
    plan.feasible = true;
    let mut segment = 0;
    for i in 0..=n {
        if i < n && i > 0 && assignment[i] != assignment[i - 1] {
            segment += 1;
        }
        let j = assignment[i.min(n - 1)];
        let m = margins[j][i];
        plan.samples.push(ScheduleSample {
            s: s_at(i),
            t: s_at(i) * duration,
            segment,
            singularity_distance: m.singularity_distance,
            separation: m.separation,
            max_position_error: m.max_position_error,
        });
    }
}

/// Where no plan exists and why the closest set fails there.
///
/// `at` holds the margins of every set at samples `i` and `i + 1` (`at[set][0 or 1]`).
fn no_plan_reason(
    trajectory: &Trajectory,
    c: &Candidates,
    at: &[Vec<SampleMargin>],
    checks: &[BranchCheck],
    options: &PlanOptions,
    observer: &dyn Observability,
    i: usize,
) -> String {
    let n = options.samples;
    let (a, b) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
    let t = trajectory.duration();
    // Why a set fails at sample k: the first unobservable leg (named, with the instant and the
    // observer's reason) or the margin that falls short.
    let at_sample = |set: &LegSet, m: &SampleMargin, k: usize| {
        if m.observable {
            return safety::failure(m, options);
        }
        let s = k as f64 / n as f64;
        let pose = trajectory.pose_at(s);
        let (leg, why) = set
            .indices()
            .iter()
            .find_map(|&l| observer.check(&pose, l).err().map(|w| (l, w)))
            .unwrap_or((set.indices()[0], "not observable".into()));
        format!(
            "leg {} is not observable at s = {s:.4} (t = {:.4} s): {why}",
            leg + 1,
            s * t
        )
    };
    // Per set: its failure on the interval and a margin to rank how close it came.
    let mut closest: Option<(f64, String)> = None;
    for (j, set) in c.sets.iter().enumerate() {
        let (m0, m1) = (&at[j][0], &at[j][1]);
        let (why, margin) = if !m0.safe(options) {
            (at_sample(set, m0, i), m0.margin(options))
        } else if !m1.safe(options) {
            (at_sample(set, m1, i + 1), m1.margin(options))
        } else {
            let meeting = c.subsets[j]
                .iter()
                .flat_map(|&k| checks[k].meetings.iter().copied())
                .find(|&s| s > a && s <= b);
            let why = match meeting {
                Some(s) => format!("its actual branch meets another at s = {s:.4}"),
                None => c.subsets[j]
                    .iter()
                    .find_map(|&k| checks[k].note.clone())
                    .unwrap_or_else(|| "not verified by continuation".into()),
            };
            (why, 1.0)
        };
        if closest.as_ref().is_none_or(|(m, _)| margin > *m) {
            closest = Some((margin, format!("{set}: {why}")));
        }
    }
    let pose = trajectory.pose_at(a);
    let mut reason = format!(
        "no leg set is safe between s = {a:.4} and s = {b:.4} (t = {:.4} to {:.4} s, near {pose}); \
         the closest is {}",
        a * t,
        b * t,
        closest.map(|c| c.1).unwrap_or_else(|| "none".into())
    );
    if let Some(hidden) = unobservable_legs(trajectory, observer, n, i) {
        reason.push_str("; ");
        reason.push_str(&hidden);
    }
    reason
}

/// The legs `observer` does not observe at sample `i` (else `i + 1`), each with the instant
/// and why; `None` when it observes every leg at both.
fn unobservable_legs(
    trajectory: &Trajectory,
    observer: &dyn Observability,
    n: usize,
    i: usize,
) -> Option<String> {
    let t = trajectory.duration();
    [i, i + 1].into_iter().find_map(|k| {
        let s = k as f64 / n as f64;
        let pose = trajectory.pose_at(s);
        let why: Vec<String> = (0..LEG_COUNT)
            .filter_map(|l| {
                observer
                    .check(&pose, l)
                    .err()
                    .map(|w| format!("leg {} ({w})", l + 1))
            })
            .collect();
        (!why.is_empty()).then(|| {
            format!(
                "not observable at s = {s:.4} (t = {:.4} s): {}",
                s * t,
                why.join("; ")
            )
        })
    })
}

#[cfg(test)]
mod tests;
