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
//! either way. A sensor that loses sight of an observed leg (a camera, [`CameraNoise`]) stops
//! the run with [`Verdict::Unobservable`] naming the leg; at the start pose it is refused with
//! [`crate::SolverError::Unobservable`]. At `t_end` the run is [`Verdict::ConvergedToGoal`] or
//! [`Verdict::ConvergedElsewhere`] when every observed `e_n^T e_n` is below
//! [`SimOptions::convergence_tolerance`] (scaled up by the noise: `(3 sigma)^2` with the
//! sensor's [`Measurement::sigma`]), and [`Verdict::NotConverged`] otherwise.

pub mod controller;
pub mod measure;
pub mod mode;
pub mod motion;
mod plant;

pub use controller::{Control, ControlOutcome, Controller, Reference};
pub use measure::{CameraNoise, ConeNoise, Exact, Measurement, Sensor};
pub use mode::{PlanConflict, SimulationMode};
pub use motion::{Motion, SwitchEvent, Switching, Target, simulate_motion};

use crate::error::{Result, SolverError};
#[cfg(doc)]
use crate::kinematics;
use crate::legs::{LEG_COUNT, LegSet};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::trajectory::Trajectory;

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
    /// Weight the control law by the measurement's direction covariances
    /// ([`Measurement::covariances`], [`Controller::control_weighted`]); no effect for a
    /// sensor without them.
    pub weighted: bool,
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
            weighted: false,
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
    /// Position distance to the desired pose at `t` (m): the tracking error along a
    /// trajectory (the position error for a set-point).
    pub tracking_error: f64,
    /// Orientation distance to the desired pose at `t` (rad).
    pub tracking_orientation_error: f64,
    /// Index into [`Simulation::schedule`] of the legs observed from `t` on.
    pub segment: usize,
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
    /// Stopped because the sensor lost sight of an observed leg (a camera [`Measurement`]:
    /// a limb hidden by another leg, out of the image or too short).
    Unobservable {
        /// Time (s).
        t: f64,
        /// 1-based leg number.
        leg: usize,
        /// Why.
        reason: String,
    },
}

impl Verdict {
    /// A short machine-readable name: `converged_to_goal`, `converged_elsewhere`,
    /// `not_converged`, `diverged`, `left_leg_range`, `unobservable`.
    pub fn name(&self) -> &'static str {
        match self {
            Verdict::ConvergedToGoal => "converged_to_goal",
            Verdict::ConvergedElsewhere => "converged_elsewhere",
            Verdict::NotConverged => "not_converged",
            Verdict::Diverged { .. } => "diverged",
            Verdict::LeftLegRange => "left_leg_range",
            Verdict::Unobservable { .. } => "unobservable",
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
    /// Along a trajectory, the largest position distance (m) to the desired pose over every
    /// period (`None` for a set-point).
    pub max_tracking_error: Option<f64>,
    /// The legs observed from each time (s) on; [`Simulation::legs`] is the first set.
    pub schedule: Vec<(f64, LegSet)>,
    /// The switches made.
    pub switches: Vec<SwitchEvent>,
    /// Largest change `max_n |q_dot_n(k) - q_dot_n(k - 1)|` (m/s) of the commanded joint
    /// rates between two consecutive periods without a switch.
    pub max_rate_step: f64,
}

impl Simulation {
    /// The final pose.
    pub fn final_pose(&self) -> Pose {
        self.last.pose
    }

    /// What the verdict's name does not say (the `verdict_detail` of `simulate --json`): where
    /// and why a diverged run stopped, which leg left its range, where and when, or which leg
    /// the sensor lost from sight, when and why; `None` otherwise.
    pub fn verdict_detail(&self) -> Option<String> {
        match &self.verdict {
            Verdict::Diverged { t, reason } => Some(format!("at t = {t:.4} s: {reason}")),
            Verdict::LeftLegRange => self.leg_range_exit.map(|e| {
                format!(
                    "leg {} reached {:.4} m at t = {:.4} s",
                    e.leg, e.length, e.t
                )
            }),
            Verdict::Unobservable { t, leg, reason } => Some(format!(
                "leg {leg} lost from sight at t = {t:.4} s: {reason}"
            )),
            _ => None,
        }
    }

    /// Writes the recorded time series as CSV, one row per sample, columns
    /// `t,x,y,z,qw,qx,qy,qz,e1..e6,qdot1..qdot6,q1..q6,position_error_m,orientation_error_rad`
    /// (`e_n = e_n^T e_n` for every leg, observed or not, against the desired direction at
    /// `t`; quaternion with `w >= 0`) and, along a trajectory,
    /// `tracking_error_m,tracking_orientation_error_rad,legs` (`legs` the observed ones, e.g.
    /// `124`).
    pub fn write_csv<W: std::io::Write>(&self, mut w: W) -> Result<()> {
        let io = |e: std::io::Error| SolverError::Output(format!("cannot write CSV: {e}"));
        let mut header = String::from("t,x,y,z,qw,qx,qy,qz");
        for p in ["e", "qdot", "q"] {
            for n in 1..=LEG_COUNT {
                header.push_str(&format!(",{p}{n}"));
            }
        }
        let tracking = self.max_tracking_error.is_some();
        let extra = if tracking {
            ",tracking_error_m,tracking_orientation_error_rad,legs"
        } else {
            ""
        };
        writeln!(w, "{header},position_error_m,orientation_error_rad{extra}").map_err(io)?;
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
            write!(w, "{row},{:e},{:e}", s.position_error, s.orientation_error).map_err(io)?;
            if tracking {
                let legs: String = self.schedule[s.segment]
                    .1
                    .one_based()
                    .iter()
                    .map(|n| n.to_string())
                    .collect();
                write!(
                    w,
                    ",{:e},{:e},{legs}",
                    s.tracking_error, s.tracking_orientation_error
                )
                .map_err(io)?;
            }
            writeln!(w).map_err(io)?;
        }
        w.flush().map_err(io)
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
    let motion = Motion {
        target: Target::SetPoint(goal_pose),
        schedule: vec![(0.0, legs.clone())],
        switching: Switching::Blend,
    };
    simulate_motion(robot, &motion, from, options, measurement)
}

/// Tracks `trajectory` from its start observing `legs` (the tracking law of
/// [`controller`], module docs of [`motion`]); the run lasts [`SimOptions::t_end`], which must
/// cover the trajectory's duration.
///
/// ```
/// use legsight_solver::{LegSet, Pose, Robot, servo, trajectory::Trajectory};
/// let robot = Robot::deltalab();
/// let tr = Trajectory::new(&robot, &Pose::from_position(0.0, 0.0, 0.3), &[],
///     &Pose::from_position(-0.1, 0.1, 0.3), 2.0).unwrap();
/// let o = servo::SimOptions { t_end: 3.0, ignore_leg_range: true, ..Default::default() };
/// let sim = servo::track_trajectory(&robot, &LegSet::parse("1,2,4").unwrap(), &tr, &o).unwrap();
/// assert_eq!(sim.verdict, servo::Verdict::ConvergedToGoal);
/// ```
pub fn track_trajectory(
    robot: &Robot,
    legs: &LegSet,
    trajectory: &Trajectory,
    options: &SimOptions,
) -> Result<Simulation> {
    execute_schedule(
        robot,
        trajectory,
        &[(0.0, legs.clone())],
        options,
        Switching::Blend,
    )
}

/// Tracks `trajectory` observing the legs of a schedule `(s_k, L_k)` (`L_k` from the
/// trajectory parameter `s_k = t_k / T` on, `s_0 = 0`), switching as `switching` says
/// (module docs of [`motion`]); noise as in [`simulate`].
pub fn execute_schedule(
    robot: &Robot,
    trajectory: &Trajectory,
    schedule: &[(f64, LegSet)],
    options: &SimOptions,
    switching: Switching,
) -> Result<Simulation> {
    if options.noise > 0.0 {
        let mut noise = ConeNoise::new(options.noise, options.seed);
        execute_schedule_with(robot, trajectory, schedule, options, switching, &mut noise)
    } else {
        execute_schedule_with(robot, trajectory, schedule, options, switching, &mut Exact)
    }
}

/// [`execute_schedule`] measuring with `measurement` (e.g. a [`CameraNoise`]).
pub fn execute_schedule_with(
    robot: &Robot,
    trajectory: &Trajectory,
    schedule: &[(f64, LegSet)],
    options: &SimOptions,
    switching: Switching,
    measurement: &mut dyn Measurement,
) -> Result<Simulation> {
    if options.t_end + 1e-12 < trajectory.duration() {
        return Err(SolverError::InvalidParameter(format!(
            "t_end = {} s ends before the trajectory (duration {} s)",
            options.t_end,
            trajectory.duration()
        )));
    }
    let motion = Motion {
        target: Target::Trajectory(trajectory),
        schedule: schedule
            .iter()
            .map(|(s, legs)| (s * trajectory.duration(), legs.clone()))
            .collect(),
        switching,
    };
    simulate_motion(robot, &motion, &trajectory.from(), options, measurement)
}

#[cfg(test)]
mod tests;
