//! Assembly modes along a path of observations: continuation of all 8 solutions of
//! the hidden forward model.
//!
//! A path `s in [0, 1] -> (u_i(s), u_j(s), u_k(s))` ([`ObservationPath`]: [`PoseLine`] or
//! [`ServoPath`]) turns the three quadrics `F(t; s) = 0` of [`HiddenSystem`] into a homotopy.
//! [`track`] starts from the 8 solutions of [`hidden::solve`] at `s = 0` and follows them all,
//! in lockstep, by predictor-corrector continuation in complex arithmetic (normalised units):
//!
//! - **predictor**: Euler along the tangent `dt/ds = -J^{-1} dF/ds`, `J = dF/dt`, with `dF/ds`
//!   from the coefficient derivatives `dc/ds, dg_m/ds, dg_n/ds` by a forward difference
//!   (`eta = 1e-7`) — `F` is linear in the coefficients, so this is exact up to the difference;
//! - **corrector**: Newton on the three quadrics at the new `s`, at most
//!   [`TrackOptions::max_corrector_iterations`] steps, each step at most half the previous one;
//! - **step control**: a step is accepted when every corrector converges and every branch moved
//!   less than `0.45` times its distance to the nearest other branch at the start of the step
//!   (so no two branches can land on one root: no branch jumping); the step then grows
//!   (x2 after easy corrections) up to [`TrackOptions::max_step`]. Otherwise it is halved;
//!   below [`TrackOptions::min_step`] tracking fails with [`SolverError::NoConvergence`].
//!
//! Real starting solutions have zero imaginary parts and real coefficients, so complex
//! arithmetic keeps them exactly real: [`Branch::stayed_real`] is exact, not thresholded.
//! For the same reason the conjugate of a branch is a branch, to the bit: a branch that is the
//! exact conjugate of another one takes the conjugate of its tangent and correction instead of
//! computing them (complex branches come in such pairs, so this halves their cost).
//!
//! **Collisions.** On a real path, two solutions generically meet only at a fold: two real
//! solutions merge and leave as a complex-conjugate pair, or the reverse. This is a Type 2
//! singularity of the hidden robot on the path. It is detected with the holomorphic squared
//! separation `D(s) = sum_m (t_a,m - t_b,m)^2` of a real pair (`D > 0`) or a conjugate pair
//! (`D < 0`): `D` is smooth and simple at the fold, so its zero `s* = s - D / D'` is located
//! from the tangents, steps are refused when `D` changes sign, and the step is shortened
//! towards `s*`. Within [`TrackOptions::fold_window`] of `s*`, the pair is **continued past the
//! collision** along a small semicircle of the *upper* half of the complex `s` plane: to first
//! order `t_a,b = mid +/- d sqrt(s - s*)`, and the detour from `s* - delta` to `s* + delta` turns
//! the half separation `d` into `-i d`; Newton then corrects all 8 solutions at `s* + delta`.
//! Both branches get their [`Branch::collision_s`] (the first `s*` they meet) and the event is
//! listed in [`Track::collisions`]. Which member of the pair continues to which solution is
//! the convention of that detour (the other detour swaps them); for the branch of the real
//! robot the physical answer is the collision itself: the platform reaches a singularity.
//!
//! At `s = 1` the tracked solutions are matched one to one to [`hidden::solve`] at `s = 1`
//! ([`Branch::end_index`], [`Track::max_end_distance`]).

mod collision;
mod ends;
mod motion;
pub mod path;
mod stepping;

pub use motion::{Destination, MotionPrediction, PathKind, predict_motion};
pub use path::{ObservationPath, PoseLine, ServoPath};

use crate::error::{Result, SolverError};
use crate::hidden::projective::{C3, C4, lift, real4};
use crate::hidden::{self, HiddenFk, HiddenSystem};
use crate::legs::LegTriple;
use crate::pose::Pose;
use crate::robot::Robot;
use stepping::Tracker;

/// Forward-difference step in `s` for `dF/ds`.
const DERIVATIVE_STEP: f64 = 1e-7;

/// Distance in `s` to a predicted collision under which a transversal crossing of two real
/// branches is jumped by the linear predictor (its error is second order in the distance).
const CROSSING_WINDOW: f64 = 1e-4;

/// Largest normalised distance between a tracked end point and its match among the solutions
/// of the end problem for the two to count as the same solution.
pub const END_MATCH_TOLERANCE: f64 = 1e-6;

/// Pose distance `|dp| + L angle` (m) under which a solution counts as a given pose.
pub const POSE_MATCH_TOLERANCE: f64 = 1e-6;

/// Settings of the continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackOptions {
    /// First step in `s`.
    pub initial_step: f64,
    /// Largest step in `s`.
    pub max_step: f64,
    /// Smallest step in `s` before tracking gives up.
    pub min_step: f64,
    /// Newton iterations allowed per corrector.
    pub max_corrector_iterations: usize,
    /// Cap on attempted steps (accepted and rejected).
    pub max_steps: usize,
    /// Distance in `s` to a fold at which a pair is continued past it (module docs).
    pub fold_window: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            initial_step: 0.1,
            max_step: 0.5,
            min_step: 1e-13,
            max_corrector_iterations: 7,
            max_steps: 100_000,
            fold_window: 1e-7,
        }
    }
}

/// Kind of a collision of two branches on a real path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CollisionKind {
    /// Two real solutions met and left as a complex-conjugate pair.
    RealToComplex,
    /// A complex-conjugate pair met on the real line and left as two real solutions.
    ComplexToReal,
    /// Two real solutions crossed each other transversally and went on, both real. This is
    /// what a pose line shows when it crosses a Type 2 singularity: the real robot's own pose
    /// is a smooth branch, so the other solution it meets passes through it.
    Crossing,
}

/// Two branches meeting at `s` (a Type 2 singularity of the hidden robot on the path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Where they met.
    pub s: f64,
    /// The two branches (indices into [`Track::branches`]).
    pub branches: [usize; 2],
    /// What happened.
    pub kind: CollisionKind,
}

/// One tracked solution, from a solution at `s = 0` to one at `s = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Branch {
    /// Line parameters `t` (m) at `s = 0`; the branch index is the index of this solution in
    /// [`Track::start`].
    pub start: C3,
    /// Tracked line parameters (m) at `s = 1` (`None` for a lost branch).
    pub end: Option<C3>,
    /// Index of the matching solution in [`Track::end`] (`None` for a lost branch, or when
    /// the end problem has fewer finite solutions).
    pub end_index: Option<usize>,
    /// Normalised distance between [`Branch::end`] and that solution (infinite if none).
    pub end_distance: f64,
    /// Real at `s = 0`.
    pub start_real: bool,
    /// Real at `s = 0` and all along the path.
    pub stayed_real: bool,
    /// Real at `s = 1`.
    pub end_real: bool,
    /// The first `s` where this branch met another one, if any.
    pub collision_s: Option<f64>,
    /// Where tracking stopped following this branch: two complex branches that meet near
    /// infinity (a singular point of the projective system) are not continued, and are
    /// reported here instead of being guessed. Real branches are never dropped.
    pub lost_s: Option<f64>,
}

/// All 8 solutions followed along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The observed legs.
    pub legs: LegTriple,
    /// The hidden forward model at `s = 0` (branch `b` starts at its solution `b`).
    pub start: HiddenFk,
    /// The hidden forward model at `s = 1`.
    pub end: HiddenFk,
    /// One branch per starting solution.
    pub branches: Vec<Branch>,
    /// Every collision met, in order of `s`.
    pub collisions: Vec<Collision>,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected (shortened) steps.
    pub rejected_steps: usize,
}

impl Track {
    /// The branch whose start solution is the real pose `pose` (within
    /// [`POSE_MATCH_TOLERANCE`]).
    pub fn branch_at(&self, pose: &Pose) -> Option<usize> {
        self.start
            .nearest_to(pose)
            .and_then(|(i, d)| (d <= POSE_MATCH_TOLERANCE).then_some(i))
    }

    /// The largest distance between a tracked end point and its matched end solution.
    pub fn max_end_distance(&self) -> f64 {
        self.branches.iter().fold(0.0, |m, b| m.max(b.end_distance))
    }

    /// Whether every branch that was followed to the end landed on its own solution of the
    /// end problem (one to one, all within [`END_MATCH_TOLERANCE`]). Lost branches
    /// ([`Branch::lost_s`]) are not counted; see [`Track::lost`].
    pub fn agrees_with_end_solve(&self) -> bool {
        let mut seen = vec![false; self.end.solutions.len()];
        for b in self.branches.iter().filter(|b| b.lost_s.is_none()) {
            match b.end_index {
                Some(e) if b.end_distance <= END_MATCH_TOLERANCE && !seen[e] => seen[e] = true,
                _ => return false,
            }
        }
        true
    }

    /// Number of branches not followed to the end.
    pub fn lost(&self) -> usize {
        self.branches.iter().filter(|b| b.lost_s.is_some()).count()
    }

    /// The pose at `s = 1` of a branch that ended real.
    pub fn end_pose(&self, branch: usize) -> Option<Pose> {
        let b = self.branches.get(branch)?;
        if !b.end_real {
            return None;
        }
        self.end.solutions[b.end_index?].pose
    }
}

fn check_options(o: &TrackOptions) -> Result<()> {
    let ok = o.min_step > 0.0
        && o.min_step <= o.initial_step
        && o.initial_step <= o.max_step
        && o.max_step <= 1.0
        && o.fold_window > 0.0
        && o.fold_window < 0.1
        && o.max_corrector_iterations >= 2
        && o.max_steps > 0;
    if !ok {
        return Err(SolverError::InvalidParameter(format!(
            "tracking options out of range: {o:?}"
        )));
    }
    Ok(())
}

/// Tracks all solutions of the hidden forward model along `path` (module docs).
///
/// Fails when the observation at `s = 0` is singular (coincident solutions or solutions at
/// infinity: there is no well-defined set of 8 branches to start from), when the path cannot
/// be evaluated, or when the step size underflows ([`SolverError::NoConvergence`]).
///
/// ```
/// use legsight_solver::{LegTriple, Pose, Robot, track};
/// let robot = Robot::deltalab();
/// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
/// let (from, to) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let path = track::PoseLine::new(&robot, legs, from, to).unwrap();
/// let tr = track::track(&robot, &path, &track::TrackOptions::default()).unwrap();
/// assert_eq!(tr.branches.len(), 8);
/// assert!(tr.agrees_with_end_solve());
/// ```
pub fn track(robot: &Robot, path: &dyn ObservationPath, options: &TrackOptions) -> Result<Track> {
    check_options(options)?;
    let legs = path.legs();
    let system_at =
        |s: f64| -> Result<HiddenSystem> { HiddenSystem::new(robot, legs, &path.directions(s)?) };
    let start = start_solutions(robot, path)?;
    let end = hidden::solve(robot, legs, &path.directions(1.0)?)?;
    let l = robot.scale();
    let x: Vec<C4> = start
        .solutions
        .iter()
        .map(|s| lift(&s.t.map(|v| v / l)))
        .collect();
    let start_real: Vec<bool> = x.iter().map(real4).collect();
    let mut tracker = Tracker::new(x, start.system.clone(), &system_at, options);
    tracker.run()?;
    let branches = ends::branches(&tracker, &start, &end, &start_real, l);
    Ok(Track {
        legs,
        branches,
        collisions: std::mem::take(&mut tracker.events.collisions),
        steps: tracker.steps,
        rejected_steps: tracker.rejected,
        start,
        end,
    })
}

/// The solutions at `s = 0`: 8 distinct finite ones, or an error (nothing well defined to
/// track from).
fn start_solutions(robot: &Robot, path: &dyn ObservationPath) -> Result<HiddenFk> {
    let legs = path.legs();
    let start = hidden::solve(robot, legs, &path.directions(0.0)?)?;
    if start.clustered || start.at_infinity > 0 || start.degenerate.is_some() {
        return Err(SolverError::Degenerate(format!(
            "the observation at the start of the path is singular for legs {legs} \
             ({} solutions at infinity, coincident solutions: {}{}): no 8 distinct branches \
             to track",
            start.at_infinity,
            start.clustered,
            if start.degenerate.is_some() {
                ", a curve of solutions"
            } else {
                ""
            }
        )));
    }
    Ok(start)
}

#[cfg(test)]
mod tests;
