//! Visual-servo simulation (SPEC 2.8; the paper's Sections II.C and V).
//!
//! **Controller** (eqs. 8-13), for the observed legs `n` of a [`LegSet`] (3 to 6 legs):
//! `e_n = u_n x u_dn` stacked in `E`; `N_n^T = -[u_dn]x M_n^T` with `M_n^T` of eq. 10
//! ([`kinematics::m_transpose`], built from the *measured* direction `u_n` and the leg length
//! `q_n` the encoders give); the base twist `tau_b = -lambda N^{T+} E` (eq. 12), the
//! pseudo-inverse by a one-sided Jacobi SVD of `N^T` with its angular columns scaled by the robot scale `L`
//! (the solution is the same for a full-rank `N^T`; the scaling makes the reported
//! reciprocal condition number dimensionally homogeneous); joint rates by the selected
//! [`JointMap`]:
//!
//! - [`JointMap::Base`] (default, consistent): `q_dot = ^bJ_b^inv tau_b` (eqs. 5 and 13).
//!   `M_n^T` maps the *base* twist at the base origin to `u_dot_n` and eq. 5 maps that same twist
//!   to `q_dot`: the robot then realises `E_dot = -lambda E` exactly (for 3 legs; the least
//!   squares projection of it for more), up to the time discretisation.
//! - [`JointMap::Centre`]: `q_dot = -J_e^inv tau_b` with `J_e^inv` of eq. 4
//!   ([`kinematics::inverse_jacobian_centre`]): `tau_b` is used as if `-tau_b` were the platform
//!   twist about the platform centre `C`. The sign is right (the platform twist is the negative
//!   of the base twist), the reference point is not: the linear velocity is not transported
//!   from the base origin to `C` (`v_C = v_O + w x p` is missing). This is the map that
//!   reproduces the paper's Fig. 6 outcome (see `docs/servo.md` for the sign investigation).
//!
//! **Real robot.** The state is the six leg lengths `q`. The controller samples at the fixed
//! period `dt` and holds its joint rates over the period (zero-order hold), so the joint update
//! `q_{k+1} = q_k + dt q_dot_k` is exact for velocity-controlled actuators (it is the explicit
//! Euler scheme of the closed loop). The pose is recovered from `q_{k+1}` by the local GS forward
//! kinematics ([`kinematics::forward_local`]) started from the previous pose, and the leg
//! directions are measured from that pose, with optional noise: a direction drawn uniformly
//! (in solid angle) inside the cone of half-angle `phi` about the true one, from a seeded
//! ChaCha8 generator.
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

use crate::error::{Result, SolverError};
use crate::kinematics::{
    self, LegState, LocalFkOptions, forward_local, inverse, inverse_jacobian_base,
    inverse_jacobian_centre, skew,
};
use crate::legs::{LEG_COUNT, LegSet};
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Vector3, Vector6};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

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

/// A uniformly random unit vector inside the cone of half-angle `phi` about `u`.
fn noisy(u: &Vector3<f64>, phi: f64, rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let cos_a = 1.0 - rng.random::<f64>() * (1.0 - phi.cos());
    let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
    let beta = rng.random::<f64>() * std::f64::consts::TAU;
    let helper = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = u.cross(&helper).normalize();
    let e2 = u.cross(&e1);
    (u * cos_a + (e1 * beta.cos() + e2 * beta.sin()) * sin_a).normalize()
}

/// Most rows of the interaction matrix: six legs of three rows.
const MAX_ROWS: usize = 3 * LEG_COUNT;

/// Least-squares solution `x = A^+ b` of an `m x 6` system (`m <= 18`) by a one-sided Jacobi
/// SVD (Hestenes): plane rotations orthogonalise the columns of `A V`, then
/// `x = sum_j v_j (a_j . b) / sigma_j^2` over the non-negligible `sigma_j = |a_j|`. Returns the
/// solution and `sigma_min / sigma_max`, or `None` if the sweeps do not converge.
#[allow(clippy::needless_range_loop)]
fn jacobi_lstsq(
    a: &mut [[f64; MAX_ROWS]; 6],
    m: usize,
    b: &[f64; MAX_ROWS],
) -> Option<([f64; 6], f64)> {
    let mut v = [[0.0f64; 6]; 6];
    for (j, row) in v.iter_mut().enumerate() {
        row[j] = 1.0;
    }
    let mut converged = false;
    for _sweep in 0..40 {
        let mut rotated = false;
        for p in 0..5 {
            for q in p + 1..6 {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for i in 0..m {
                    alpha += a[p][i] * a[p][i];
                    beta += a[q][i] * a[q][i];
                    gamma += a[p][i] * a[q][i];
                }
                if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for i in 0..m {
                    let (x, y) = (a[p][i], a[q][i]);
                    a[p][i] = c * x - s * y;
                    a[q][i] = s * x + c * y;
                }
                for row in v.iter_mut() {
                    let (x, y) = (row[p], row[q]);
                    row[p] = c * x - s * y;
                    row[q] = s * x + c * y;
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let sigma: [f64; 6] =
        std::array::from_fn(|j| (0..m).map(|i| a[j][i] * a[j][i]).sum::<f64>().sqrt());
    let smax = sigma.iter().cloned().fold(0.0, f64::max);
    let smin = sigma.iter().cloned().fold(f64::INFINITY, f64::min);
    if !(smax > 0.0 && smax.is_finite()) {
        return Some(([0.0; 6], 0.0));
    }
    let mut x = [0.0; 6];
    for j in 0..6 {
        if sigma[j] <= 1e-14 * smax {
            continue;
        }
        let proj: f64 = (0..m).map(|i| a[j][i] * b[i]).sum::<f64>() / (sigma[j] * sigma[j]);
        for (r, xr) in x.iter_mut().enumerate() {
            *xr += v[r][j] * proj;
        }
    }
    Some((x, smin / smax))
}

/// The control of one period: the base twist, joint rates and the reciprocal condition of the
/// scaled `N^T`.
struct Control {
    tau: Vector6<f64>,
    rates: Vector6<f64>,
    rcond: f64,
}

fn control(
    robot: &Robot,
    pose: &Pose,
    state: &LegState,
    measured: &LegState,
    observed: &[usize],
    goal: &[Vector3<f64>; LEG_COUNT],
    options: &SimOptions,
) -> Option<Control> {
    let l = robot.scale();
    // Columns of the scaled N^T (angular columns divided by L) and the stacked error E.
    let mut cols = [[0.0f64; MAX_ROWS]; 6];
    let mut e = [0.0f64; MAX_ROWS];
    for (r, &n) in observed.iter().enumerate() {
        let ud = goal[n];
        let mt = kinematics::m_transpose(robot, measured, n);
        let block = -skew(&ud) * mt;
        let en = measured.directions[n].cross(&ud);
        for i in 0..3 {
            for (c, col) in cols.iter_mut().enumerate() {
                let s = if c >= 3 { l } else { 1.0 };
                col[3 * r + i] = block[(i, c)] / s;
            }
            e[3 * r + i] = en[i];
        }
    }
    let (x, rcond) = jacobi_lstsq(&mut cols, 3 * observed.len(), &e)?;
    if rcond.is_nan() || rcond <= SINGULAR_RCOND {
        return Some(Control {
            tau: Vector6::zeros(),
            rates: Vector6::zeros(),
            rcond,
        });
    }
    // Undo the column scaling: tau = -lambda S x, angular part divided by L.
    let tau = Vector6::from_fn(|c, _| {
        let s = if c >= 3 { l } else { 1.0 };
        -options.lambda * x[c] / s
    });
    let rates = match options.joint_map {
        JointMap::Base => inverse_jacobian_base(robot, state) * tau,
        JointMap::Centre => -inverse_jacobian_centre(robot, pose, state) * tau,
    };
    Some(Control { tau, rates, rcond })
}

/// The pose one period ahead to first order, as a starting guess of the local FK: the platform
/// moves with the twist `-tau_b` at the base origin (base map) or about its centre (centre map).
fn predicted_pose(pose: &Pose, tau: &Vector6<f64>, options: &SimOptions) -> Pose {
    let v = Vector3::new(tau[0], tau[1], tau[2]) * -options.dt;
    let w = Vector3::new(tau[3], tau[4], tau[5]) * -options.dt;
    match options.joint_map {
        JointMap::Base => pose.apply_twist(&v, &w),
        JointMap::Centre => Pose::new(
            pose.position + v,
            nalgebra::UnitQuaternion::from_scaled_axis(w) * pose.orientation,
        ),
    }
}

fn sample(
    t: f64,
    pose: &Pose,
    state: &LegState,
    goal_pose: &Pose,
    goal: &[Vector3<f64>; LEG_COUNT],
    rates: &Vector6<f64>,
) -> Sample {
    Sample {
        t,
        pose: *pose,
        leg_errors: std::array::from_fn(|n| state.directions[n].cross(&goal[n]).norm_squared()),
        joint_rates: std::array::from_fn(|n| rates[n]),
        lengths: state.lengths,
        position_error: pose.distance_to(goal_pose),
        orientation_error: pose.angle_to(goal_pose),
    }
}

/// Simulates the visual servo of the real robot from `from` to `goal` observing `legs`
/// (module docs for the scheme, the stops and the verdicts).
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
    options.validate()?;
    let observed = legs.indices();
    let goal = inverse(robot, goal_pose)?.directions;
    let mut pose = *from;
    let mut state = inverse(robot, &pose)?;
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let fk_options = LocalFkOptions {
        max_iterations: 30,
        tolerance: 1e-13,
    };
    let steps_total = (options.t_end / options.dt).round().max(1.0) as usize;
    let capacity = match options.record_every {
        0 => 2,
        r => steps_total / r + 2,
    };
    let mut samples = Vec::with_capacity(capacity);
    let mut min_rcond = f64::INFINITY;
    let mut leg_range_exit = None;
    let mut verdict = None;
    let mut steps = 0;
    let radius = WORKSPACE_RADIUS_SCALES * robot.scale();
    let mut rates = Vector6::zeros();
    let mut t = 0.0;
    while steps < steps_total {
        t = steps as f64 * options.dt;
        // Measure.
        let mut measured = state;
        if options.noise > 0.0 {
            for &n in observed {
                measured.directions[n] = noisy(&state.directions[n], options.noise, &mut rng);
            }
        }
        let Some(c) = control(robot, &pose, &state, &measured, observed, &goal, options) else {
            verdict = Some(Verdict::Diverged {
                t,
                reason: "the Jacobi SVD of the interaction matrix did not converge".into(),
            });
            break;
        };
        min_rcond = min_rcond.min(c.rcond);
        if steps == 0 && c.rcond <= SINGULAR_RCOND {
            return Err(SolverError::Degenerate(format!(
                "the start pose {from} is a Type 2 singularity of the hidden robot of legs \
                 {legs} (interaction matrix rcond {:.1e})",
                c.rcond
            )));
        }
        if c.rcond <= SINGULAR_RCOND {
            verdict = Some(Verdict::Diverged {
                t,
                reason: format!(
                    "the interaction matrix became singular (rcond {:.1e}): a Type 2 \
                     singularity of the hidden robot",
                    c.rcond
                ),
            });
            break;
        }
        rates = c.rates;
        let guess = predicted_pose(&pose, &c.tau, options);
        if steps == 0 || (options.record_every > 0 && steps.is_multiple_of(options.record_every)) {
            samples.push(sample(t, &pose, &state, goal_pose, &goal, &rates));
        }
        // Move the joints (zero-order hold) and locate the platform.
        let lengths: [f64; LEG_COUNT] =
            std::array::from_fn(|n| state.lengths[n] + options.dt * rates[n]);
        let t_next = (steps + 1) as f64 * options.dt;
        if let Some(n) = (0..LEG_COUNT).find(|&n| !(lengths[n].is_finite() && lengths[n] > 0.0)) {
            verdict = Some(Verdict::Diverged {
                t: t_next,
                reason: format!("leg {} length reached {:.3e} m (Type 1)", n + 1, lengths[n]),
            });
            break;
        }
        if leg_range_exit.is_none()
            && let Some(n) = (0..LEG_COUNT).find(|&n| !robot.length_in_range(lengths[n]))
        {
            leg_range_exit = Some(LegRangeExit {
                t: t_next,
                leg: n + 1,
                length: lengths[n],
            });
            if !options.ignore_leg_range {
                verdict = Some(Verdict::LeftLegRange);
                break;
            }
        }
        let retry = LocalFkOptions {
            max_iterations: 200,
            ..fk_options
        };
        let next = match forward_local(robot, &lengths, &guess, &fk_options)
            .or_else(|_| forward_local(robot, &lengths, &pose, &retry))
        {
            Ok(p) => p,
            Err(e) => {
                verdict = Some(Verdict::Diverged {
                    t: t_next,
                    reason: format!(
                        "the leg lengths admit no nearby platform pose (a singularity or the \
                         assembly boundary of the real GS platform): {e}"
                    ),
                });
                break;
            }
        };
        let r = next.position.norm();
        if r.is_nan() || r >= radius {
            verdict = Some(Verdict::Diverged {
                t: t_next,
                reason: format!("the platform left the workspace ball of {radius:.3} m"),
            });
            break;
        }
        match inverse(robot, &next) {
            Ok(s) => state = s,
            Err(e) => {
                verdict = Some(Verdict::Diverged {
                    t: t_next,
                    reason: e.to_string(),
                });
                break;
            }
        }
        pose = next;
        steps += 1;
        t = t_next;
    }
    let stopped_early = verdict.is_some();
    let last_rates = if stopped_early {
        rates
    } else {
        Vector6::zeros()
    };
    let last = sample(t, &pose, &state, goal_pose, &goal, &last_rates);
    if samples.last().is_none_or(|s| s.t < t) {
        samples.push(last);
    }
    let verdict = verdict.unwrap_or_else(|| {
        let tol = options
            .convergence_tolerance
            .max((3.0 * options.noise.sin()).powi(2));
        let worst = observed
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
    });
    Ok(Simulation {
        legs: legs.clone(),
        from: *from,
        goal: *goal_pose,
        samples,
        last,
        verdict,
        steps,
        leg_range_exit,
        min_rcond,
    })
}

#[cfg(test)]
mod tests;
