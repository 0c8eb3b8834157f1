//! Visual-servo simulation of the real robot under leg observation (the paper's Sections II.C
//! and V).
//!
//! A simulation is a loop over control periods of three named steps:
//!
//! 1. **measurement** ([`measure`]): the leg directions the controller sees, exact or with
//!    noise (a direction drawn uniformly, in solid angle, inside the cone of half-angle `phi`
//!    about the true one, from a seeded ChaCha8 generator), or any other [`Measurement`];
//! 2. **controller** ([`controller`]): the base twist `tau_b = -lambda N^{T+} E` of eq. 12 from
//!    the measured and the desired directions, and the joint rates by the selected
//!    [`JointMap`]:
//!    - [`JointMap::Base`] (default, consistent): `q_dot = ^bJ_b^inv tau_b` (eqs. 5 and 13).
//!      `M_n^T` maps the *base* twist at the base origin to `u_dot_n` and eq. 5 maps that same
//!      twist to `q_dot`: the robot then realises `E_dot = -lambda E` exactly (for 3 legs; the
//!      least-squares projection of it for more), up to the time discretisation.
//!    - [`JointMap::Centre`]: `q_dot = -J_e^inv tau_b` with `J_e^inv` of eq. 4
//!      ([`kinematics::inverse_jacobian_centre`]): `tau_b` is used as if `-tau_b` were the
//!      platform twist about the platform centre `C`. The sign is right (the platform twist is
//!      the negative of the base twist), the reference point is not: the linear velocity is not
//!      transported from the base origin to `C` (`v_C = v_O + w x p` is missing). This is the
//!      map that reproduces the paper's Fig. 6 outcome (see `docs/servo.md` for the sign
//!      investigation).
//! 3. **plant** (`plant`): the real GS platform. The state is the six leg lengths `q`; the
//!    controller samples at the fixed period `dt` and holds its joint rates over the period
//!    (zero-order hold), so the joint update `q_{k+1} = q_k + dt q_dot_k` is exact for
//!    velocity-controlled actuators (it is the explicit Euler scheme of the closed loop). The
//!    pose is recovered from `q_{k+1}` by the local GS forward kinematics
//!    ([`kinematics::forward_local`]) started from the previous pose moved by the commanded
//!    twist.
//!
//! **Stops and verdicts** ([`Verdict`]): the run stops early with [`Verdict::Diverged`] when the
//! forward kinematics fails, a value is not finite, the platform leaves a ball of `10 L` about
//! the base origin, a leg length reaches zero (Type 1) or `N^T` becomes singular
//! (reciprocal condition below [`SINGULAR_RCOND`], a Type 2 singularity of the hidden robot):
//! no NaN is ever reported. When the robot has a leg range, a leg that leaves it stops the run
//! with [`Verdict::LeftLegRange`] unless [`SimOptions::ignore_leg_range`] is set (the paper's
//! Section V ignores ranges); the first exit is reported in [`Simulation::leg_range_exit`]
//! either way. At `t_end` the run is [`Verdict::ConvergedToGoal`] or
//! [`Verdict::ConvergedElsewhere`] when every observed `e_n^T e_n` is below
//! [`SimOptions::convergence_tolerance`] (scaled up by the noise), and
//! [`Verdict::NotConverged`] otherwise.

pub mod controller;
pub mod measure;
mod plant;

pub use controller::{Control, ControlOutcome, Controller, Reference};
pub use measure::{ConeNoise, Exact, Measurement};

use crate::error::{Result, SolverError};
#[cfg(doc)]
use crate::kinematics;
use crate::kinematics::inverse;
use crate::legs::{LEG_COUNT, LegSet};
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::Vector6;
use plant::{Plant, RobotState, StepOutcome};

/// Reciprocal condition number of the scaled `N^T` under which the controller stops.
pub const SINGULAR_RCOND: f64 = 1e-10;

/// Radius, in robot scales, of the ball the platform must stay in.
pub const WORKSPACE_RADIUS_SCALES: f64 = 10.0;

/// Which inverse Jacobian turns the control twist into joint rates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointMap {
    /// `q_dot = ^bJ_b^inv tau_b`, eq. 5 (consistent with `M_n^T`).
    #[default]
    Base,
    /// `q_dot = -J_e^inv tau_b`, eq. 4 about the platform centre (module docs).
    Centre,
}

impl std::str::FromStr for JointMap {
    type Err = SolverError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "base" => Ok(Self::Base),
            "centre" | "center" => Ok(Self::Centre),
            other => Err(SolverError::InvalidParameter(format!(
                "unknown joint map '{other}' (expected base or centre)"
            ))),
        }
    }
}

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Gain `lambda` (1/s).
    pub lambda: f64,
    /// Control period and integration step (s).
    pub dt: f64,
    /// Simulated duration (s).
    pub t_end: f64,
    /// Half-angle `phi` (rad) of the measurement-noise cone (0: exact measurements).
    pub noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Joint-rate map.
    pub joint_map: JointMap,
    /// Do not stop when a leg leaves the robot's leg range (it is still reported).
    pub ignore_leg_range: bool,
    /// Record one sample every this many steps (0: only the first and last).
    pub record_every: usize,
    /// Largest observed `e_n^T e_n` at the end for a converged run, without noise; with noise
    /// the bound is `max(tolerance, (3 sin phi)^2)`.
    pub convergence_tolerance: f64,
    /// Largest pose distance `|dp| + L angle` (m) from the goal of a run that reached it.
    pub goal_tolerance: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            lambda: 5.0,
            dt: 1e-3,
            t_end: 10.0,
            noise: 0.0,
            seed: 0,
            joint_map: JointMap::Base,
            ignore_leg_range: false,
            record_every: 1,
            convergence_tolerance: 1e-12,
            goal_tolerance: 1e-2,
        }
    }
}

impl SimOptions {
    /// Refuses out-of-domain settings with a message naming the setting.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(SolverError::InvalidParameter(m));
        if !(self.lambda.is_finite() && self.lambda > 0.0) {
            return bad(format!(
                "lambda must be finite and positive, got {}",
                self.lambda
            ));
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad(format!("dt must be finite and positive, got {}", self.dt));
        }
        if !(self.t_end.is_finite() && self.t_end >= self.dt) {
            return bad(format!(
                "t_end must be finite and at least one step dt = {}, got {}",
                self.dt, self.t_end
            ));
        }
        if self.t_end / self.dt > 1e8 {
            return bad(format!(
                "t_end / dt = {:.3e} steps is too many (at most 1e8)",
                self.t_end / self.dt
            ));
        }
        if !(self.noise.is_finite()
            && self.noise >= 0.0
            && self.noise < std::f64::consts::FRAC_PI_2)
        {
            return bad(format!(
                "the noise half-angle must be in [0, 90) deg, got {} rad",
                self.noise
            ));
        }
        if !(self.convergence_tolerance.is_finite() && self.convergence_tolerance > 0.0) {
            return bad("the convergence tolerance must be positive".into());
        }
        if !(self.goal_tolerance.is_finite() && self.goal_tolerance > 0.0) {
            return bad("the goal tolerance must be positive".into());
        }
        Ok(())
    }
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Pose of the real platform.
    pub pose: Pose,
    /// `e_n^T e_n` for all six legs (true directions, observed or not).
    pub leg_errors: [f64; LEG_COUNT],
    /// Joint rates `q_dot` (m/s) applied from `t` on (zero at the last sample).
    pub joint_rates: [f64; LEG_COUNT],
    /// Leg lengths (m).
    pub lengths: [f64; LEG_COUNT],
    /// Position error to the goal (m).
    pub position_error: f64,
    /// Orientation error to the goal (rad).
    pub orientation_error: f64,
}

/// The first time a leg left the leg range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegRangeExit {
    /// Time (s).
    pub t: f64,
    /// 1-based leg number.
    pub leg: usize,
    /// Its length then (m).
    pub length: f64,
}

/// How a simulation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Converged, at the desired pose.
    ConvergedToGoal,
    /// Converged (the observed legs at their goal directions) at another pose: another
    /// assembly mode of the hidden robot.
    ConvergedElsewhere,
    /// Still moving at `t_end`.
    NotConverged,
    /// Stopped early: the motion cannot be continued.
    Diverged {
        /// Time (s).
        t: f64,
        /// Why.
        reason: String,
    },
    /// Stopped because a leg left the leg range (see [`Simulation::leg_range_exit`]).
    LeftLegRange,
}

impl Verdict {
    /// A short machine-readable name: `converged_to_goal`, `converged_elsewhere`,
    /// `not_converged`, `diverged`, `left_leg_range`.
    pub fn name(&self) -> &'static str {
        match self {
            Verdict::ConvergedToGoal => "converged_to_goal",
            Verdict::ConvergedElsewhere => "converged_elsewhere",
            Verdict::NotConverged => "not_converged",
            Verdict::Diverged { .. } => "diverged",
            Verdict::LeftLegRange => "left_leg_range",
        }
    }
}

/// The result of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Observed legs.
    pub legs: LegSet,
    /// Start and desired poses.
    pub from: Pose,
    /// The desired pose.
    pub goal: Pose,
    /// Recorded samples (the first and the last always).
    pub samples: Vec<Sample>,
    /// The last state.
    pub last: Sample,
    /// How it ended.
    pub verdict: Verdict,
    /// Steps made.
    pub steps: usize,
    /// First exit from the leg range, if any.
    pub leg_range_exit: Option<LegRangeExit>,
    /// Smallest reciprocal condition number of the scaled `N^T` met.
    pub min_rcond: f64,
}

impl Simulation {
    /// The final pose.
    pub fn final_pose(&self) -> Pose {
        self.last.pose
    }

    /// Writes the recorded time series as CSV, one row per sample, columns
    /// `t,x,y,z,qw,qx,qy,qz,e1..e6,qdot1..qdot6,q1..q6,position_error_m,orientation_error_rad`
    /// (`e_n = e_n^T e_n` for every leg, observed or not; quaternion with `w >= 0`).
    pub fn write_csv<W: std::io::Write>(&self, mut w: W) -> Result<()> {
        let io = |e: std::io::Error| SolverError::Output(format!("cannot write CSV: {e}"));
        let mut header = String::from("t,x,y,z,qw,qx,qy,qz");
        for p in ["e", "qdot", "q"] {
            for n in 1..=LEG_COUNT {
                header.push_str(&format!(",{p}{n}"));
            }
        }
        writeln!(w, "{header},position_error_m,orientation_error_rad").map_err(io)?;
        for s in &self.samples {
            let p = s.pose.position_array();
            let q = s.pose.canonical_quaternion();
            let mut row = format!("{}", s.t);
            for v in p
                .iter()
                .chain(&q)
                .chain(&s.leg_errors)
                .chain(&s.joint_rates)
                .chain(&s.lengths)
            {
                row.push_str(&format!(",{v:e}"));
            }
            writeln!(w, "{row},{:e},{:e}", s.position_error, s.orientation_error).map_err(io)?;
        }
        w.flush().map_err(io)
    }
}

/// The recorded instant `t` of the real robot `at`, with the joint `rates` applied from then on.
fn sample(
    t: f64,
    at: &RobotState,
    goal_pose: &Pose,
    goal: &Reference,
    rates: &Vector6<f64>,
) -> Sample {
    let (pose, state) = (&at.pose, &at.legs);
    Sample {
        t,
        pose: *pose,
        leg_errors: std::array::from_fn(|n| {
            state.directions[n]
                .cross(&goal.directions[n])
                .norm_squared()
        }),
        joint_rates: std::array::from_fn(|n| rates[n]),
        lengths: state.lengths,
        position_error: pose.distance_to(goal_pose),
        orientation_error: pose.angle_to(goal_pose),
    }
}

/// Simulates the visual servo of the real robot from `from` to `goal` observing `legs`
/// (module docs for the scheme, the stops and the verdicts), with exact measurements or, when
/// [`SimOptions::noise`] is positive, [`ConeNoise`].
///
/// Fails on bad settings ([`SimOptions::validate`]), on a start or goal pose without leg
/// directions (Type 1), and on a start pose where `N^T` is singular (a Type 2 singularity of
/// the hidden robot: the controller is undefined there).
///
/// ```
/// use legsight_solver::{LegSet, Pose, Robot, servo};
/// let robot = Robot::deltalab();
/// let legs = LegSet::parse("2,3,6").unwrap();
/// let opts = servo::SimOptions { t_end: 4.0, ignore_leg_range: true, ..Default::default() };
/// let sim = servo::simulate(&robot, &legs, &Pose::from_position(0.0, 0.0, 0.3),
///     &Pose::from_position(-0.1, 0.1, 0.3), &opts).unwrap();
/// assert_eq!(sim.verdict, servo::Verdict::ConvergedToGoal);
/// ```
pub fn simulate(
    robot: &Robot,
    legs: &LegSet,
    from: &Pose,
    goal_pose: &Pose,
    options: &SimOptions,
) -> Result<Simulation> {
    if options.noise > 0.0 {
        let mut noise = ConeNoise::new(options.noise, options.seed);
        simulate_with(robot, legs, from, goal_pose, options, &mut noise)
    } else {
        simulate_with(robot, legs, from, goal_pose, options, &mut Exact)
    }
}

/// [`simulate`] with the leg directions measured by `measurement` instead of the exact or
/// cone-noise measurement that [`SimOptions::noise`] selects (which is then ignored, except in
/// the convergence tolerance).
pub fn simulate_with(
    robot: &Robot,
    legs: &LegSet,
    from: &Pose,
    goal_pose: &Pose,
    options: &SimOptions,
    measurement: &mut dyn Measurement,
) -> Result<Simulation> {
    options.validate()?;
    let goal = Reference::set_point(inverse(robot, goal_pose)?.directions);
    let start = RobotState {
        pose: *from,
        legs: inverse(robot, from)?,
    };
    let controller = Controller::new(robot, legs, options.lambda, options.joint_map);
    let plant = Plant::new(robot, options.dt, options.joint_map);
    let observed = legs.indices();
    let steps_total = (options.t_end / options.dt).round().max(1.0) as usize;
    let mut run = Run::new(start, steps_total, options);
    while run.steps < steps_total {
        let t = run.steps as f64 * options.dt;
        run.t = t;
        let now = run.now;
        let measured = match measurement.measure(&now.pose, &now.legs, observed) {
            Ok(m) => m,
            Err(e) => {
                run.stop(Verdict::Diverged {
                    t,
                    reason: format!("the measurement failed: {e}"),
                });
                break;
            }
        };
        let control = match controller.control(&now.pose, &now.legs, &measured, &goal) {
            ControlOutcome::Command(c) => c,
            ControlOutcome::Singular { rcond } if run.steps == 0 => {
                return Err(SolverError::Degenerate(format!(
                    "the start pose {from} is a Type 2 singularity of the hidden robot of legs \
                     {legs} (interaction matrix rcond {rcond:.1e})"
                )));
            }
            ControlOutcome::Singular { rcond } => {
                run.min_rcond = run.min_rcond.min(rcond);
                run.stop(Verdict::Diverged {
                    t,
                    reason: format!(
                        "the interaction matrix became singular (rcond {rcond:.1e}): a Type 2 \
                         singularity of the hidden robot"
                    ),
                });
                break;
            }
            ControlOutcome::SvdFailed => {
                run.stop(Verdict::Diverged {
                    t,
                    reason: "the Jacobi SVD of the interaction matrix did not converge".into(),
                });
                break;
            }
        };
        run.min_rcond = run.min_rcond.min(control.rcond);
        run.rates = control.rates;
        let guess = plant.predict(&now.pose, &control.tau);
        run.record(goal_pose, &goal);
        if !run.advance(&plant, &guess, options) {
            break;
        }
    }
    Ok(run.finish(robot, legs, from, goal_pose, &goal, options))
}

/// The state of a simulation loop and what it records.
struct Run {
    /// The real robot now.
    now: RobotState,
    /// Time of `now` (s).
    t: f64,
    /// Steps made.
    steps: usize,
    /// Joint rates of the current period.
    rates: Vector6<f64>,
    samples: Vec<Sample>,
    min_rcond: f64,
    leg_range_exit: Option<LegRangeExit>,
    verdict: Option<Verdict>,
    record_every: usize,
}

impl Run {
    fn new(start: RobotState, steps_total: usize, options: &SimOptions) -> Self {
        let capacity = match options.record_every {
            0 => 2,
            r => steps_total / r + 2,
        };
        Self {
            now: start,
            t: 0.0,
            steps: 0,
            rates: Vector6::zeros(),
            samples: Vec::with_capacity(capacity),
            min_rcond: f64::INFINITY,
            leg_range_exit: None,
            verdict: None,
            record_every: options.record_every,
        }
    }

    fn stop(&mut self, verdict: Verdict) {
        self.verdict = Some(verdict);
    }

    /// Records the current instant on the first step and every `record_every` steps.
    fn record(&mut self, goal_pose: &Pose, goal: &Reference) {
        let due = self.record_every > 0 && self.steps.is_multiple_of(self.record_every);
        if self.steps == 0 || due {
            let s = sample(self.t, &self.now, goal_pose, goal, &self.rates);
            self.samples.push(s);
        }
    }

    /// The plant step of the current period; `false` when the run stops.
    fn advance(&mut self, plant: &Plant, guess: &Pose, options: &SimOptions) -> bool {
        let t_next = (self.steps + 1) as f64 * options.dt;
        let step = plant.step(
            &self.now,
            &self.rates,
            guess,
            t_next,
            self.leg_range_exit.is_none(),
            !options.ignore_leg_range,
        );
        if step.range_exit.is_some() {
            self.leg_range_exit = step.range_exit;
        }
        match step.outcome {
            StepOutcome::Moved(next) => {
                self.now = next;
                self.steps += 1;
                self.t = t_next;
                true
            }
            StepOutcome::LeftLegRange => {
                self.stop(Verdict::LeftLegRange);
                false
            }
            StepOutcome::Diverged(reason) => {
                self.stop(Verdict::Diverged { t: t_next, reason });
                false
            }
        }
    }

    /// The last sample, the verdict of a run that reached `t_end`, and the result.
    fn finish(
        mut self,
        robot: &Robot,
        legs: &LegSet,
        from: &Pose,
        goal_pose: &Pose,
        goal: &Reference,
        options: &SimOptions,
    ) -> Simulation {
        let last_rates = if self.verdict.is_some() {
            self.rates
        } else {
            Vector6::zeros()
        };
        let last = sample(self.t, &self.now, goal_pose, goal, &last_rates);
        if self.samples.last().is_none_or(|s| s.t < self.t) {
            self.samples.push(last);
        }
        let verdict = self
            .verdict
            .unwrap_or_else(|| end_verdict(robot, legs, &last, options));
        Simulation {
            legs: legs.clone(),
            from: *from,
            goal: *goal_pose,
            samples: self.samples,
            last,
            verdict,
            steps: self.steps,
            leg_range_exit: self.leg_range_exit,
            min_rcond: self.min_rcond,
        }
    }
}

/// The verdict of a run that reached `t_end`: converged (to the goal or elsewhere) when every
/// observed `e_n^T e_n` is below the tolerance, not converged otherwise.
fn end_verdict(robot: &Robot, legs: &LegSet, last: &Sample, options: &SimOptions) -> Verdict {
    let tol = options
        .convergence_tolerance
        .max((3.0 * options.noise.sin()).powi(2));
    let worst = legs
        .indices()
        .iter()
        .map(|&n| last.leg_errors[n])
        .fold(0.0, f64::max);
    let d = last.position_error + robot.scale() * last.orientation_error;
    if worst > tol {
        Verdict::NotConverged
    } else if d <= options.goal_tolerance {
        Verdict::ConvergedToGoal
    } else {
        Verdict::ConvergedElsewhere
    }
}

#[cfg(test)]
mod tests;
