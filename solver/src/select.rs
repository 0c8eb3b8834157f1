//! Leg-set selection for a motion (Section IV.B of the paper).
//!
//! For a motion from `from` to `to` and every leg set of the requested sizes:
//!
//! 1. the hidden forward model at both ends ([`crate::hidden`] for triples, the consistent poses
//!    of [`crate::hidden::redundant`] for 4 to 6 legs);
//! 2. the **assembly-mode test**: the set is *feasible* when the branch of the actual start pose
//!    reaches the desired pose along the chosen path without meeting a singularity. For a
//!    triple this is the continuation of all 8 solutions ([`crate::track::predict_motion`]) along
//!    the servo path (default) or the pose line. With 4 to 6 legs the ideal controller cannot
//!    impose `E_dot = -lambda E` on every leg, so there is no servo path of observations; the
//!    test is then that the goal is the only pose consistent with all observed legs at the goal,
//!    and that the stacked Jacobian keeps full rank along the pose line;
//! 3. the **accuracy** at the goal (eq. 15, [`crate::accuracy`]) and the smallest singularity
//!    distance along the path ([`crate::singularity`]), sampled on the start branch (triples)
//!    or the pose line (4 to 6 legs);
//! 4. optionally, **confirmation by simulation** of the servo ([`crate::servo`]).
//!
//! **Through a camera** ([`select_with_camera`]): the accuracy at the goal is the k-sigma
//! accuracy of [`crate::camera::accuracy`], which ranks the sets, and every observed leg must
//! stay observable at every sample of the path (the poses of step 3): a set whose leg the
//! camera loses (hidden by another leg, out of the image, too short a limb) is not feasible,
//! its reason naming the leg and where.
//!
//! Leg range is reported beside feasibility (`within_leg_range`, sampled along the same path),
//! never folded into it. Sets are ranked feasible first, then by the maximal position error at
//! the goal, then by the maximal orientation error.

use crate::accuracy::{Accuracy, accuracy};
use crate::camera::Camera;
use crate::camera::accuracy::{CameraAccuracy, CameraErrorModel, camera_accuracy};
use crate::error::{Result, SolverError};
use crate::hidden::{self, redundant};
use crate::kinematics::inverse;
use crate::legs::{LEG_COUNT, LegSet, LegTriple};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::servo::{SimOptions, Verdict, simulate};
use crate::singularity::singularity_distance;
use crate::track::path::{ObservationPath, PoseLine, ServoPath};
use crate::track::{Destination, PathKind, TrackOptions, predict_motion};
use rayon::prelude::*;

/// Number of samples along a path for the singularity distance and the leg range.
pub const PATH_SAMPLES: usize = 32;

/// Options of a selection.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectOptions {
    /// Leg-set sizes to consider (3 to 6).
    pub sizes: Vec<usize>,
    /// The path of the assembly-mode test.
    pub path: PathKind,
    /// Observation cone half angle (rad) for the accuracy.
    pub phi: f64,
    /// Confirm every set by a simulation with these options.
    pub simulate: Option<SimOptions>,
}

impl Default for SelectOptions {
    fn default() -> Self {
        Self {
            sizes: vec![3],
            path: PathKind::Servo { lambda: 5.0 },
            phi: 0.01f64.to_radians(),
            simulate: None,
        }
    }
}

/// The outcome of the simulation of one set (step 4).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationCheck {
    /// The simulator's verdict.
    pub verdict: Verdict,
    /// Final position error to the goal (m).
    pub final_position_error: f64,
    /// Final orientation error to the goal (rad).
    pub final_orientation_error: f64,
    /// Whether the simulation converged to the goal.
    pub converged_to_goal: bool,
    /// The final pose of the simulation.
    pub final_pose: Pose,
    /// Whether it agrees with the assembly-mode test (`feasible == converged_to_goal`).
    pub agrees: bool,
}

/// The findings for one leg set.
#[derive(Debug, Clone, PartialEq)]
pub struct SetReport {
    /// The observed legs.
    pub legs: LegSet,
    /// The assembly-mode test of step 2.
    pub feasible: bool,
    /// Why the set is not feasible (`None` when feasible).
    pub reason: Option<String>,
    /// Where the branch of the start pose ends, when it ends real (triples; for a feasible set,
    /// the goal).
    pub end_pose: Option<Pose>,
    /// Real solutions of the hidden forward model at the start and at the goal
    /// (consistent poses for 4 to 6 legs).
    pub n_real: (usize, usize),
    /// Accuracy at the goal (`None` when it could not be computed, e.g. Type 1 at the goal).
    pub goal_accuracy: Option<Accuracy>,
    /// Smallest singularity distance along the path (0 at a Type 2 singularity).
    pub min_singularity_distance: f64,
    /// Whether every leg stays in the leg range along the path (`None` without a range).
    pub within_leg_range: Option<bool>,
    /// Step 4, when asked for.
    pub simulated: Option<SimulationCheck>,
    /// Through a camera: the accuracy at the goal and where a leg is lost.
    pub camera: Option<CameraFindings>,
}

/// The camera of a selection through the camera.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraSelect {
    /// The camera.
    pub camera: Camera,
    /// Edge noise and `k`.
    pub model: CameraErrorModel,
}

/// Where the camera loses an observed leg along the path.
#[derive(Debug, Clone, PartialEq)]
pub struct LostLeg {
    /// 0-based leg index.
    pub leg: usize,
    /// Path parameter of the first sample where it is not observable.
    pub s: f64,
    /// The pose there.
    pub pose: Pose,
}

/// What the camera makes of one leg set.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraFindings {
    /// Accuracy at the goal through the camera (`None` when it could not be computed).
    pub goal: Option<CameraAccuracy>,
    /// The first sample of the path where an observed leg is not observable, if any.
    pub lost: Option<LostLeg>,
}

impl SetReport {
    /// The maximal position and orientation errors at the goal that rank the set: the camera's
    /// k-sigma figures through a camera, else the cone's.
    pub fn ranking_errors(&self) -> Option<(f64, f64)> {
        match &self.camera {
            Some(c) => c.goal.as_ref().map(|a| {
                (
                    a.figures.max_position_error,
                    a.figures.max_orientation_error,
                )
            }),
            None => self
                .goal_accuracy
                .map(|a| (a.max_position_error, a.max_orientation_error)),
        }
    }
}

fn describe(pose: &Pose) -> String {
    format!("{pose}")
}

/// The poses of the start branch of a triple along its path, sampled at `PATH_SAMPLES + 1`
/// values of `s`, by nearest-neighbour continuation of the real solutions (stops early when
/// no real solution is near).
fn branch_poses(robot: &Robot, path: &dyn ObservationPath, from: &Pose) -> Result<Vec<Pose>> {
    let mut poses = vec![*from];
    let legs = path.legs();
    let step_limit = 0.25 * robot.scale();
    for i in 1..=PATH_SAMPLES {
        let s = i as f64 / PATH_SAMPLES as f64;
        let fk = hidden::solve(robot, legs, &path.directions(s)?)?;
        let prev = *poses.last().expect("non-empty");
        match fk.nearest_to(&prev) {
            Some((k, d)) if d <= step_limit => {
                poses.push(fk.solutions[k].pose.expect("real solutions have poses"))
            }
            _ => break,
        }
    }
    Ok(poses)
}

/// Smallest singularity distance and leg-range check over sampled poses.
fn along(robot: &Robot, legs: &LegSet, poses: &[Pose]) -> (f64, Option<bool>) {
    let mut min_d = f64::INFINITY;
    let mut in_range = true;
    for p in poses {
        let d = singularity_distance(robot, legs, p).unwrap_or(0.0);
        min_d = min_d.min(d);
        if robot.leg_range().is_some() {
            match inverse(robot, p) {
                Ok(state) => {
                    in_range &= (0..LEG_COUNT).all(|n| robot.length_in_range(state.lengths[n]))
                }
                Err(_) => in_range = false,
            }
        }
    }
    (min_d, robot.leg_range().map(|_| in_range))
}

fn pose_line_samples(from: &Pose, to: &Pose) -> Vec<Pose> {
    (0..=PATH_SAMPLES)
        .map(|i| from.interpolate(to, i as f64 / PATH_SAMPLES as f64))
        .collect()
}

/// The assembly-mode test of one leg set (steps 1 and 2).
struct ModeTest {
    /// Step 2: the start branch reaches the goal.
    feasible: bool,
    /// Why not.
    reason: Option<String>,
    /// Step 1: real solutions at the start and at the goal.
    n_real: (usize, usize),
    /// Poses of the start branch along the path (for the margins along the way).
    samples: Vec<Pose>,
    /// Where the start branch ends, when it ends real.
    end_pose: Option<Pose>,
}

/// Steps 1-3 (and 4 when asked) for one leg set.
pub fn assess(
    robot: &Robot,
    legs: &LegSet,
    from: &Pose,
    to: &Pose,
    options: &SelectOptions,
) -> Result<SetReport> {
    assess_with_camera(robot, legs, from, to, options, None)
}

/// [`assess`], through `camera` when given (see the module docs).
pub fn assess_with_camera(
    robot: &Robot,
    legs: &LegSet,
    from: &Pose,
    to: &Pose,
    options: &SelectOptions,
    camera: Option<&CameraSelect>,
) -> Result<SetReport> {
    let goal_accuracy = accuracy(robot, legs, to, options.phi).ok();
    let mut test = match legs.as_triple() {
        Some(triple) => triple_test(robot, triple, from, to, options.path)?,
        None => redundant_test(robot, legs, from, to)?,
    };
    let camera = camera.map(|c| camera_findings(robot, legs, to, &test.samples, c));
    if let Some(lost) = camera.as_ref().and_then(|c| c.lost.as_ref())
        && test.feasible
    {
        test.feasible = false;
        test.reason = Some(format!(
            "the camera loses leg {} at s = {:.3} ({}): not observable there",
            lost.leg + 1,
            lost.s,
            describe(&lost.pose)
        ));
    }
    let (min_singularity_distance, within_leg_range) = along(robot, legs, &test.samples);
    let simulated = match &options.simulate {
        Some(sim) => Some(simulation_check(robot, legs, from, to, sim, test.feasible)?),
        None => None,
    };
    Ok(SetReport {
        legs: legs.clone(),
        feasible: test.feasible,
        reason: test.reason,
        end_pose: test.end_pose,
        n_real: test.n_real,
        goal_accuracy,
        min_singularity_distance,
        within_leg_range,
        simulated,
        camera,
    })
}

/// The camera accuracy at the goal and the first sample where an observed leg is lost (the
/// samples are `s = i / PATH_SAMPLES`; a scene that cannot be built counts as lost).
fn camera_findings(
    robot: &Robot,
    legs: &LegSet,
    to: &Pose,
    samples: &[Pose],
    c: &CameraSelect,
) -> CameraFindings {
    let goal = camera_accuracy(robot, &c.camera, legs, to, &c.model).ok();
    let lost = samples.iter().enumerate().find_map(|(i, pose)| {
        let s = i as f64 / PATH_SAMPLES as f64;
        let lost = |leg| {
            Some(LostLeg {
                leg,
                s,
                pose: *pose,
            })
        };
        match c.camera.scene(robot, pose) {
            Ok(scene) => legs
                .indices()
                .iter()
                .find(|&&l| !scene.visibility(l).observable)
                .and_then(|&l| lost(l)),
            Err(_) => lost(legs.indices()[0]),
        }
    });
    CameraFindings { goal, lost }
}

/// Steps 1 and 2 for three legs: where continuation takes the branch of the start pose.
fn triple_test(
    robot: &Robot,
    triple: LegTriple,
    from: &Pose,
    to: &Pose,
    path: PathKind,
) -> Result<ModeTest> {
    let prediction = predict_motion(robot, triple, from, to, path, &TrackOptions::default());
    let (feasible, reason) = match &prediction {
        Ok(p) => match p.destination {
            Destination::Goal => (true, None),
            Destination::OtherAssemblyMode { pose, .. } => (
                false,
                Some(format!(
                    "the start branch ends at another assembly mode of the hidden robot: {}",
                    describe(&pose)
                )),
            ),
            Destination::Singularity { s } => (
                false,
                Some(format!(
                    "the start branch meets a Type 2 singularity of the hidden robot at s = {s:.3}"
                )),
            ),
        },
        Err(e) => (false, Some(format!("path not followed: {e}"))),
    };
    let samples = match path {
        PathKind::PoseLine => {
            let path = PoseLine::new(robot, triple, *from, *to)?;
            branch_poses(robot, &path, from)?
        }
        PathKind::Servo { lambda } => {
            match ServoPath::between_poses(robot, triple, from, to, lambda) {
                Ok(path) => branch_poses(robot, &path, from)?,
                Err(_) => vec![*from],
            }
        }
    };
    let end_pose = prediction.as_ref().ok().and_then(|p| p.end_pose);
    // Step 1: the forward model at both ends (the tracker solved it already).
    let n_real = match &prediction {
        Ok(p) => (p.track.start.n_real(), p.track.end.n_real()),
        Err(_) => (
            hidden::solve_at_pose(robot, triple, from)?.n_real(),
            hidden::solve_at_pose(robot, triple, to)?.n_real(),
        ),
    };
    Ok(ModeTest {
        feasible,
        reason,
        n_real,
        samples,
        end_pose,
    })
}

/// Steps 1 and 2 for 4 to 6 legs: a unique consistent pose at the goal and no rank loss of the
/// stacked Jacobian along the pose line.
fn redundant_test(robot: &Robot, legs: &LegSet, from: &Pose, to: &Pose) -> Result<ModeTest> {
    let dirs_at = |pose: &Pose| -> Result<Vec<_>> {
        let state = inverse(robot, pose)?;
        Ok(legs
            .indices()
            .iter()
            .map(|&i| state.directions[i])
            .collect())
    };
    let tol = 1e-9 * robot.scale();
    let r0 = redundant::solve_redundant(robot, legs, &dirs_at(from)?, tol)?;
    let r1 = redundant::solve_redundant(robot, legs, &dirs_at(to)?, tol)?;
    let samples = pose_line_samples(from, to);
    let singular_at = samples.iter().enumerate().find(|(_, p)| {
        singularity_distance(robot, legs, p)
            .map_or(true, |d| d <= crate::singularity::TYPE2_TOLERANCE)
    });
    let (feasible, reason) = if r1.solutions.len() != 1 {
        (
            false,
            Some(format!(
                "{} poses are consistent with the observed legs at the goal",
                r1.solutions.len()
            )),
        )
    } else if let Some((i, _)) = singular_at {
        (
            false,
            Some(format!(
                "the stacked Jacobian loses rank along the pose line at s = {:.3}",
                i as f64 / PATH_SAMPLES as f64
            )),
        )
    } else {
        (true, None)
    };
    Ok(ModeTest {
        end_pose: feasible.then_some(*to),
        feasible,
        reason,
        n_real: (r0.solutions.len(), r1.solutions.len()),
        samples,
    })
}

/// Step 4: the servo simulated on the real robot, and whether it agrees with step 2.
fn simulation_check(
    robot: &Robot,
    legs: &LegSet,
    from: &Pose,
    to: &Pose,
    sim: &SimOptions,
    feasible: bool,
) -> Result<SimulationCheck> {
    let run = simulate(robot, legs, from, to, sim)?;
    let last = run.final_pose();
    let converged_to_goal = run.verdict == Verdict::ConvergedToGoal;
    Ok(SimulationCheck {
        final_position_error: last.distance_to(to),
        final_orientation_error: last.angle_to(to),
        agrees: converged_to_goal == feasible,
        converged_to_goal,
        final_pose: last,
        verdict: run.verdict,
    })
}

/// Runs the selection for every leg set of the requested sizes, in parallel, and ranks the
/// sets: feasible first, then by the maximal position error at the goal, then by the maximal
/// orientation error (sets without an accuracy figure last).
///
/// ```
/// use legsight_solver::{Pose, Robot, select};
/// let robot = Robot::deltalab();
/// let from = Pose::from_position(0.0, 0.0, 0.3);
/// let to = Pose::from_position(-0.1, 0.1, 0.3);
/// let sets = select::select(&robot, &from, &to, &Default::default()).unwrap();
/// assert_eq!(sets.len(), 20);
/// let s236 = sets.iter().find(|s| s.legs.one_based() == vec![2, 3, 6]).unwrap();
/// assert!(s236.feasible);
/// ```
pub fn select(
    robot: &Robot,
    from: &Pose,
    to: &Pose,
    options: &SelectOptions,
) -> Result<Vec<SetReport>> {
    select_with_camera(robot, from, to, options, None)
}

/// [`select`] through `camera` when given: ranked by the camera accuracy at the goal, a set
/// whose leg the camera loses along the path not feasible (see the module docs).
///
/// ```
/// use legsight_solver::camera::Camera;
/// use legsight_solver::select::{CameraSelect, select_with_camera};
/// use legsight_solver::{Pose, Robot};
/// let robot = Robot::deltalab();
/// let camera = CameraSelect { camera: Camera::deltalab(), model: Default::default() };
/// let (from, to) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let sets = select_with_camera(&robot, &from, &to, &Default::default(), Some(&camera)).unwrap();
/// let best = &sets[0];
/// assert!(best.feasible && best.camera.as_ref().unwrap().lost.is_none());
/// ```
pub fn select_with_camera(
    robot: &Robot,
    from: &Pose,
    to: &Pose,
    options: &SelectOptions,
    camera: Option<&CameraSelect>,
) -> Result<Vec<SetReport>> {
    if options.sizes.is_empty() {
        return Err(SolverError::InvalidParameter(
            "no leg-set size requested".into(),
        ));
    }
    if !(options.phi.is_finite() && options.phi > 0.0) {
        return Err(SolverError::InvalidParameter(format!(
            "cone half angle must be positive and finite, got {}",
            options.phi
        )));
    }
    // The ends must be valid configurations of the real robot.
    inverse(robot, from)?;
    inverse(robot, to)?;
    let mut sets = Vec::new();
    for &k in &options.sizes {
        sets.extend(LegSet::all_of_size(k)?);
    }
    sets.dedup();
    let mut reports = sets
        .par_iter()
        .map(|legs| {
            assess_with_camera(robot, legs, from, to, options, camera).or_else(|e| {
                Ok(SetReport {
                    legs: legs.clone(),
                    feasible: false,
                    reason: Some(format!("{e}")),
                    end_pose: None,
                    n_real: (0, 0),
                    goal_accuracy: None,
                    min_singularity_distance: 0.0,
                    within_leg_range: None,
                    simulated: None,
                    camera: None,
                })
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let key = |r: &SetReport| {
        let (p, o) = r.ranking_errors().unwrap_or((f64::INFINITY, f64::INFINITY));
        (!r.feasible, p, o)
    };
    reports.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(ka.2.total_cmp(&kb.2))
            .then(a.legs.cmp(&b.legs))
    });
    Ok(reports)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::testutil::{Lcg, RandomPose};

    #[test]
    fn section_v_first_motion() {
        let robot = Robot::deltalab();
        let from = Pose::from_position(0.0, 0.0, 0.3);
        let to = Pose::from_position(-0.1, 0.1, 0.3);
        let reports = select(&robot, &from, &to, &SelectOptions::default()).unwrap();
        assert_eq!(reports.len(), 20);
        let find = |l: &str| reports.iter().find(|r| r.legs.to_string() == l).unwrap();
        assert!(find("{2,3,6}").feasible);
        // Every discarded set says why; feasible sets come first.
        for r in &reports {
            assert_eq!(r.feasible, r.reason.is_none(), "{}", r.legs);
        }
        let first_infeasible = reports.iter().position(|r| !r.feasible).unwrap();
        assert!(reports[first_infeasible..].iter().all(|r| !r.feasible));
        // Feasible sets are ranked by the maximal position error at the goal.
        let errs: Vec<f64> = reports[..first_infeasible]
            .iter()
            .map(|r| r.goal_accuracy.unwrap().max_position_error)
            .collect();
        assert!(errs.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(find("{1,2,4}").within_leg_range, Some(true));
    }

    #[test]
    fn redundant_sets_and_sizes() {
        let robot = Robot::deltalab();
        let from = Pose::from_position(0.0, 0.0, 0.4);
        let to = Pose::from_position(0.0, -0.06, 0.4);
        let options = SelectOptions {
            sizes: vec![4, 5, 6],
            ..SelectOptions::default()
        };
        let reports = select(&robot, &from, &to, &options).unwrap();
        assert_eq!(reports.len(), 15 + 6 + 1);
        let all = reports.iter().find(|r| r.legs.len() == 6).unwrap();
        assert!(all.feasible, "{:?}", all.reason);
        assert_eq!(all.n_real, (1, 1));
        assert!(
            select(
                &robot,
                &from,
                &to,
                &SelectOptions {
                    sizes: vec![],
                    ..options.clone()
                }
            )
            .is_err()
        );
        assert!(
            select(
                &robot,
                &from,
                &to,
                &SelectOptions {
                    phi: 0.0,
                    ..options
                }
            )
            .is_err()
        );
    }

    /// The assembly-mode test against simulation on random motions: a feasible triple's
    /// simulation converges to the goal, and a triple whose start branch ends at another
    /// assembly mode is simulated into that mode. Triples whose start branch meets a
    /// singularity are not predicted either way (the sampled controller may jump over it), and
    /// are counted only.
    #[test]
    fn feasibility_matches_simulation_on_random_motions() {
        let robot = Robot::deltalab();
        let mut g = Lcg(11);
        let sim = SimOptions {
            ignore_leg_range: true,
            ..SimOptions::default()
        };
        let (mut checked, mut singular, mut elsewhere) = (0, 0, 0);
        for _ in 0..4 {
            let mut pose = || g.pose_within(0.06, (0.33, 0.42), 0.15, 0.2);
            let (from, to) = (pose(), pose());
            let options = SelectOptions {
                simulate: Some(sim),
                ..SelectOptions::default()
            };
            for r in select(&robot, &from, &to, &options).unwrap() {
                let s = r.simulated.as_ref().unwrap();
                let reason = r.reason.as_deref().unwrap_or("");
                if reason.contains("singularity") || reason.contains("path not followed") {
                    singular += 1;
                    continue;
                }
                checked += 1;
                if r.feasible {
                    assert!(
                        s.converged_to_goal,
                        "{} {from} -> {to}: {:?}",
                        r.legs, s.verdict
                    );
                } else {
                    // The simulation ends in the predicted assembly mode, which may be close
                    // to the goal when the goal is near a singularity.
                    elsewhere += 1;
                    let end = r.end_pose.expect("another real assembly mode");
                    let d_end = s.final_pose.distance_to(&end) + s.final_pose.angle_to(&end);
                    let d_goal = s.final_pose.distance_to(&to) + s.final_pose.angle_to(&to);
                    assert!(d_end < d_goal, "{} {from} -> {to}: {reason}", r.legs);
                }
            }
        }
        eprintln!("{checked} triples checked ({elsewhere} to another mode), {singular} singular");
        assert!(checked >= 40);
    }

    #[test]
    fn camera_ranks_and_discards_hidden_legs() {
        let robot = Robot::deltalab();
        let from = Pose::from_position(0.0, 0.0, 0.3);
        let to = Pose::from_position(-0.1, 0.1, 0.3);
        let seen = CameraSelect {
            camera: Camera::deltalab(),
            model: CameraErrorModel::default(),
        };
        let options = SelectOptions::default();
        let cone = select(&robot, &from, &to, &options).unwrap();
        let reports = select_with_camera(&robot, &from, &to, &options, Some(&seen)).unwrap();
        // The DeltaLab camera sees every leg: feasibility is the assembly-mode test's.
        for r in &reports {
            let c = cone.iter().find(|c| c.legs == r.legs).unwrap();
            assert_eq!(r.feasible, c.feasible, "{}", r.legs);
            assert!(r.camera.as_ref().unwrap().lost.is_none());
        }
        let first_infeasible = reports.iter().position(|r| !r.feasible).unwrap();
        let errs: Vec<f64> = reports[..first_infeasible]
            .iter()
            .map(|r| r.ranking_errors().unwrap().0)
            .collect();
        assert!(errs.windows(2).all(|w| w[0] <= w[1]));
        // A camera whose image ends at the middle column loses the legs on one side: the
        // feasible sets that use one of them are discarded, with the leg and where.
        let k = seen.camera.intrinsics();
        let half =
            crate::camera::Intrinsics::new(k.width / 2, k.height, k.fx, k.fy, k.cx, k.cy).unwrap();
        let cut = Camera::new(
            half,
            *seen.camera.pose(),
            *seen.camera.leg_radii(),
            seen.camera.visible_extent(),
            seen.camera.min_segment_px(),
        )
        .unwrap();
        let blind = CameraSelect {
            camera: cut,
            model: CameraErrorModel::default(),
        };
        let reports = select_with_camera(&robot, &from, &to, &options, Some(&blind)).unwrap();
        let mut discarded = 0;
        for r in &reports {
            let c = cone.iter().find(|c| c.legs == r.legs).unwrap();
            match &r.camera.as_ref().unwrap().lost {
                Some(lost) => {
                    assert!(!r.feasible && r.legs.indices().contains(&lost.leg));
                    if c.feasible {
                        discarded += 1;
                        let reason = r.reason.as_deref().unwrap();
                        assert!(
                            reason.contains(&format!("loses leg {}", lost.leg + 1)),
                            "{reason}"
                        );
                        assert!(reason.contains("s = "), "{reason}");
                    }
                }
                None => assert_eq!(r.feasible, c.feasible),
            }
        }
        assert!(discarded > 0);
    }
}
