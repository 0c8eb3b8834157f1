//! The simulation loop of a motion: a set-point or a trajectory, observed through one leg set
//! or through a schedule of sets.
//!
//! **Tracking.** Along a [`Trajectory`] the reference of every period is `u_dn(t)` with its
//! derivative (the feed-forward `F` of [`super::controller`]); after the trajectory's end it
//! stays at the goal. With exact measurements and a non-singular `N^T`, the law gives
//! `E-dot = -lambda E` for the observed legs, so a tracking error decays as `exp(-lambda t)`
//! (for 3 legs; the least-squares projection for more) up to the discretisation.
//!
//! **Switching.** A schedule `(t_k, L_k)` observes the set `L_k` from `t_k` on. At a switch
//! both laws are evaluated on the same state (the legs of both sets are measured) and, with
//! [`Switching::Blend`] (the default), the difference of their twists is carried over and
//! decays at the gain's rate:
//!
//! `tau(t) = tau_new(t) + exp(-lambda (t - t_k)) (tau_old(t_k) - tau_new(t_k))`,
//!
//! so the twist commanded at the switch is the one the old law would have commanded: the
//! commanded joint rates (a continuous function of the twist and the pose) change across the
//! switch by no more than between two ordinary periods of the old law. The error is not
//! re-initialised: the new set's own error, which is small on a tracked trajectory (the
//! actual pose is near the desired one, so every leg, observed or not, is near its desired
//! direction), decays by the law. [`Switching::Hard`] applies the new law at once; the
//! commanded rates then jump by the laws' difference ([`SwitchEvent::law_difference`]).

use super::plant::{Plant, RobotState, StepOutcome};
use super::{
    Control, ControlOutcome, Controller, LegRangeExit, Measurement, Reference, Sample, SimOptions,
    Simulation, Verdict,
};
use crate::error::{Result, SolverError};
use crate::kinematics::inverse;
use crate::legs::{LEG_COUNT, LegSet};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::trajectory::Trajectory;
use nalgebra::Vector6;

/// What the robot is asked to reach.
#[derive(Debug, Clone, Copy)]
pub enum Target<'a> {
    /// A fixed goal pose (eq. 12).
    SetPoint(&'a Pose),
    /// A trajectory, tracked with feed-forward (module docs).
    Trajectory(&'a Trajectory),
}

impl Target<'_> {
    /// The goal pose.
    pub fn goal(&self) -> Pose {
        match self {
            Target::SetPoint(p) => **p,
            Target::Trajectory(tr) => tr.to(),
        }
    }
}

/// How the law changes at a switch of the observed legs (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Switching {
    /// The twists' difference at the switch decays as `exp(-lambda (t - t_k))`.
    #[default]
    Blend,
    /// The new law from the switch on.
    Hard,
}

/// A motion: what to reach, which legs to observe when, how to switch.
#[derive(Debug, Clone)]
pub struct Motion<'a> {
    /// The set-point or trajectory.
    pub target: Target<'a>,
    /// `(t_k, L_k)`: the legs observed from `t_k` (s) on; `t_0 = 0`, increasing.
    pub schedule: Vec<(f64, LegSet)>,
    /// How to switch.
    pub switching: Switching,
}

/// One switch of the observed legs in a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchEvent {
    /// Time of the switch (s): the first period at or after the scheduled instant.
    pub t: f64,
    /// The legs observed before.
    pub from: LegSet,
    /// The legs observed after.
    pub to: LegSet,
    /// `max_n |q_dot_n(t) - q_dot_n(t - dt)|` (m/s): the change of the commanded rates across
    /// the switch.
    pub rate_jump: f64,
    /// `max_n |q_dot_n^old(t) - q_dot_n^new(t)|` (m/s): the two laws' difference at the switch
    /// (the jump a hard switch makes).
    pub law_difference: f64,
}

/// Checks a schedule: non-empty, starting at 0, strictly increasing, finite.
fn check_schedule(schedule: &[(f64, LegSet)]) -> Result<()> {
    let bad = |m: String| Err(SolverError::InvalidParameter(m));
    match schedule.first() {
        None => return bad("the schedule of observed legs is empty".into()),
        Some((t, _)) if *t != 0.0 => {
            return bad(format!("the schedule must start at t = 0, got {t}"));
        }
        _ => {}
    }
    if schedule
        .windows(2)
        .any(|w| !(w[1].0.is_finite() && w[1].0 > w[0].0))
    {
        return bad("the switching times must be finite and increasing".into());
    }
    Ok(())
}

/// Simulates `motion` from `from` (module docs, and [`super::simulate`] for the stops and the
/// verdicts), measuring with `measurement`.
///
/// ```
/// use legsight_solver::{LegSet, Pose, Robot, servo, trajectory::Trajectory};
/// let robot = Robot::deltalab();
/// let (a, b) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let tr = Trajectory::new(&robot, &a, &[], &b, 2.0).unwrap();
/// let motion = servo::Motion {
///     target: servo::Target::Trajectory(&tr),
///     schedule: vec![(0.0, LegSet::parse("2,3,6").unwrap())],
///     switching: servo::Switching::Blend,
/// };
/// let o = servo::SimOptions { t_end: 3.0, ignore_leg_range: true, ..Default::default() };
/// let sim = servo::simulate_motion(&robot, &motion, &a, &o, &mut servo::Exact).unwrap();
/// assert_eq!(sim.verdict, servo::Verdict::ConvergedToGoal);
/// assert!(sim.max_tracking_error.unwrap() < 1e-3);
/// ```
pub fn simulate_motion(
    robot: &Robot,
    motion: &Motion,
    from: &Pose,
    options: &SimOptions,
    measurement: &mut dyn Measurement,
) -> Result<Simulation> {
    options.validate()?;
    check_schedule(&motion.schedule)?;
    let goal_pose = motion.target.goal();
    let start = RobotState {
        pose: *from,
        legs: inverse(robot, from)?,
    };
    let plant = Plant::new(robot, options.dt, options.joint_map);
    let steps_total = (options.t_end / options.dt).round().max(1.0) as usize;
    let mut run = Run::new(start, steps_total, options);
    let mut law = Law::new(robot, motion, options)?;
    while run.steps < steps_total {
        let t = run.steps as f64 * options.dt;
        run.t = t;
        let Some((reference, desired)) = law.reference(&mut run) else {
            break;
        };
        let Some(control) = law.command(&mut run, &reference, measurement, from)? else {
            break;
        };
        run.min_rcond = run.min_rcond.min(control.rcond);
        run.set_rates(control.rates, law.switched_now.take());
        let guess = plant.predict(&run.now.pose, &control.tau);
        run.record(&goal_pose, &desired, &reference, law.segment);
        if !run.advance(&plant, &guess, options) {
            break;
        }
    }
    let sigma = measurement.sigma(&run.now.legs, law.legs().indices());
    Ok(run.finish(robot, motion, &law, from, options, sigma))
}

/// The control law of the current segment of the schedule, and the blend after a switch.
struct Law<'a> {
    robot: &'a Robot,
    target: Target<'a>,
    /// The reference of a set-point (computed once).
    fixed: Option<Reference>,
    /// The last reference computed.
    last_reference: Option<Reference>,
    schedule: &'a [(f64, LegSet)],
    switching: Switching,
    lambda: f64,
    joint_map: super::JointMap,
    dt: f64,
    /// Weight the law by the measurement's covariances.
    weighted: bool,
    segment: usize,
    controller: Controller<'a>,
    /// `(t_k, tau_old - tau_new)` of the last switch.
    blend: Option<(f64, Vector6<f64>)>,
    /// The event of a switch made in the current period, for the recorder.
    switched_now: Option<SwitchEvent>,
}

impl<'a> Law<'a> {
    fn new(robot: &'a Robot, motion: &'a Motion, options: &SimOptions) -> Result<Self> {
        let schedule = &motion.schedule[..];
        let fixed = match motion.target {
            Target::SetPoint(g) => Some(Reference::set_point(inverse(robot, g)?.directions)),
            Target::Trajectory(_) => None,
        };
        Ok(Self {
            robot,
            target: motion.target,
            fixed,
            last_reference: fixed,
            schedule,
            switching: motion.switching,
            lambda: options.lambda,
            joint_map: options.joint_map,
            dt: options.dt,
            weighted: options.weighted,
            segment: 0,
            controller: Controller::new(robot, &schedule[0].1, options.lambda, options.joint_map),
            blend: None,
            switched_now: None,
        })
    }

    /// The reference and the desired pose of the current period; `None` stops the run (the
    /// desired pose of a trajectory has no leg directions).
    fn reference(&mut self, run: &mut Run) -> Option<(Reference, Pose)> {
        match self.target {
            Target::SetPoint(g) => self.fixed.map(|r| (r, *g)),
            Target::Trajectory(tr) => match tr.reference(self.robot, run.t) {
                Ok(r) => {
                    self.last_reference = Some(r);
                    Some((r, tr.state(run.t).pose))
                }
                Err(e) => {
                    run.stop(Verdict::Diverged {
                        t: run.t,
                        reason: format!("the desired pose has no leg directions: {e}"),
                    });
                    None
                }
            },
        }
    }

    fn legs(&self) -> &LegSet {
        &self.schedule[self.segment].1
    }

    /// The switch due at the current period, if any.
    fn due(&self, t: f64) -> Option<usize> {
        let next = self.segment + 1;
        (next < self.schedule.len() && self.schedule[next].0 <= t + 1e-9 * self.dt).then_some(next)
    }

    /// Measures, runs the controller (both laws at a switch) and returns the period's command;
    /// `Ok(None)` stops the run (the verdict is set), `Err` refuses a singular start.
    fn command(
        &mut self,
        run: &mut Run,
        reference: &Reference,
        measurement: &mut dyn Measurement,
        from: &Pose,
    ) -> Result<Option<Control>> {
        let t = run.t;
        let now = run.now;
        let due = self.due(t);
        let mut both = [0usize; LEG_COUNT];
        let observed: &[usize] = match due {
            Some(next) => union(self.legs(), &self.schedule[next].1, &mut both),
            None => self.legs().indices(),
        };
        let measured = match measurement.measure(&now.pose, &now.legs, observed) {
            Ok(m) => m,
            Err(SolverError::Unobservable { leg, reason }) if run.steps == 0 => {
                return Err(SolverError::Unobservable {
                    leg,
                    reason: format!("at the start pose {from}: {reason}"),
                });
            }
            Err(SolverError::Unobservable { leg, reason }) => {
                run.stop(Verdict::Unobservable { t, leg, reason });
                return Ok(None);
            }
            Err(e) => {
                run.stop(Verdict::Diverged {
                    t,
                    reason: format!("the measurement failed: {e}"),
                });
                return Ok(None);
            }
        };
        let weights = if self.weighted {
            measurement.covariances()
        } else {
            None
        };
        let outcome = self
            .controller
            .control_weighted(&now.pose, &now.legs, &measured, reference, weights);
        let Some(mut control) = run.accept(outcome, from, self.legs())? else {
            return Ok(None);
        };
        if let Some(next) = due {
            let old = control;
            let controller = Controller::new(
                self.robot,
                &self.schedule[next].1,
                self.lambda,
                self.joint_map,
            );
            let outcome =
                controller.control_weighted(&now.pose, &now.legs, &measured, reference, weights);
            let Some(new) = run.accept(outcome, from, &self.schedule[next].1)? else {
                return Ok(None);
            };
            self.switched_now = Some(SwitchEvent {
                t,
                from: self.legs().clone(),
                to: self.schedule[next].1.clone(),
                rate_jump: 0.0,
                law_difference: (old.rates - new.rates).amax(),
            });
            self.controller = controller;
            self.segment = next;
            self.blend = match self.switching {
                Switching::Blend => Some((t, old.tau - new.tau)),
                Switching::Hard => None,
            };
            control = new;
        }
        if let Some((ts, offset)) = self.blend {
            control.tau += offset * (-self.lambda * (t - ts)).exp();
            control.rates = self
                .controller
                .joint_rates(&now.pose, &now.legs, &control.tau);
        }
        Ok(Some(control))
    }
}

/// The 0-based legs of two sets, each once, in order (written into `buf`).
fn union<'b>(a: &LegSet, b: &LegSet, buf: &'b mut [usize; LEG_COUNT]) -> &'b [usize] {
    let mut k = 0;
    for n in (0..LEG_COUNT).filter(|n| a.indices().contains(n) || b.indices().contains(n)) {
        buf[k] = n;
        k += 1;
    }
    &buf[..k]
}

/// The state of a simulation loop and what it records.
pub(super) struct Run {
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
    /// Largest `max_n |q_dot_n(k) - q_dot_n(k-1)|` between two periods without a switch.
    max_rate_step: f64,
    /// Largest position distance to the desired pose (m).
    max_tracking_error: f64,
    /// The switches made.
    switches: Vec<SwitchEvent>,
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
            max_rate_step: 0.0,
            max_tracking_error: 0.0,
            switches: Vec::new(),
        }
    }

    fn stop(&mut self, verdict: Verdict) {
        self.verdict = Some(verdict);
    }

    /// The command of a controller outcome, or the stop it causes (`Err` at the start).
    fn accept(
        &mut self,
        outcome: ControlOutcome,
        from: &Pose,
        legs: &LegSet,
    ) -> Result<Option<Control>> {
        let t = self.t;
        match outcome {
            ControlOutcome::Command(c) => Ok(Some(c)),
            ControlOutcome::Singular { rcond } if self.steps == 0 => {
                Err(SolverError::Degenerate(format!(
                    "the start pose {from} is a Type 2 singularity of the hidden robot of legs \
                 {legs} (interaction matrix rcond {rcond:.1e})"
                )))
            }
            ControlOutcome::Singular { rcond } => {
                self.min_rcond = self.min_rcond.min(rcond);
                self.stop(Verdict::Diverged {
                    t,
                    reason: format!(
                        "the interaction matrix became singular (rcond {rcond:.1e}): a Type 2 \
                         singularity of the hidden robot"
                    ),
                });
                Ok(None)
            }
            ControlOutcome::SvdFailed => {
                self.stop(Verdict::Diverged {
                    t,
                    reason: "the Jacobi SVD of the interaction matrix did not converge".into(),
                });
                Ok(None)
            }
        }
    }

    /// Sets the period's joint rates, measuring their change from the previous period.
    fn set_rates(&mut self, rates: Vector6<f64>, switch: Option<SwitchEvent>) {
        let step = if self.steps > 0 {
            (rates - self.rates).amax()
        } else {
            0.0
        };
        match switch {
            Some(mut e) => {
                e.rate_jump = step;
                self.switches.push(e);
            }
            None => self.max_rate_step = self.max_rate_step.max(step),
        }
        self.rates = rates;
    }

    /// Records the current instant on the first step and every `record_every` steps, and the
    /// tracking error of every step.
    fn record(&mut self, goal_pose: &Pose, desired: &Pose, reference: &Reference, segment: usize) {
        self.max_tracking_error = self
            .max_tracking_error
            .max(self.now.pose.distance_to(desired));
        let due = self.record_every > 0 && self.steps.is_multiple_of(self.record_every);
        if self.steps == 0 || due {
            let s = sample(
                self.t,
                &self.now,
                goal_pose,
                desired,
                reference,
                &self.rates,
                segment,
            );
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
        self,
        robot: &Robot,
        motion: &Motion,
        law: &Law,
        from: &Pose,
        options: &SimOptions,
        sigma: f64,
    ) -> Simulation {
        let mut run = self;
        let last_rates = if run.verdict.is_some() {
            run.rates
        } else {
            Vector6::zeros()
        };
        let goal_pose = motion.target.goal();
        let (desired, reference) = match motion.target {
            Target::SetPoint(g) => (*g, law.fixed),
            Target::Trajectory(tr) => (tr.state(run.t).pose, tr.reference(robot, run.t).ok()),
        };
        // Where the desired pose has no directions, the last reference met stands in.
        let reference = reference
            .or(law.last_reference)
            .unwrap_or(Reference::set_point(run.now.legs.directions));
        let last = sample(
            run.t,
            &run.now,
            &goal_pose,
            &desired,
            &reference,
            &last_rates,
            law.segment,
        );
        run.max_tracking_error = run.max_tracking_error.max(last.tracking_error);
        if run.samples.last().is_none_or(|s| s.t < run.t) {
            run.samples.push(last);
        }
        let legs = law.legs();
        let verdict = run
            .verdict
            .unwrap_or_else(|| end_verdict(robot, legs, &last, &goal_pose, options, sigma));
        let tracking = matches!(motion.target, Target::Trajectory(_));
        Simulation {
            legs: motion.schedule[0].1.clone(),
            from: *from,
            goal: goal_pose,
            samples: run.samples,
            last,
            verdict,
            steps: run.steps,
            leg_range_exit: run.leg_range_exit,
            min_rcond: run.min_rcond,
            max_tracking_error: tracking.then_some(run.max_tracking_error),
            schedule: motion.schedule.clone(),
            switches: run.switches,
            max_rate_step: run.max_rate_step,
        }
    }
}

/// The recorded instant `t` of the real robot `at`, with the joint `rates` applied from then on.
fn sample(
    t: f64,
    at: &RobotState,
    goal_pose: &Pose,
    desired: &Pose,
    reference: &Reference,
    rates: &Vector6<f64>,
    segment: usize,
) -> Sample {
    let (pose, state) = (&at.pose, &at.legs);
    Sample {
        t,
        pose: *pose,
        leg_errors: std::array::from_fn(|n| {
            state.directions[n]
                .cross(&reference.directions[n])
                .norm_squared()
        }),
        joint_rates: std::array::from_fn(|n| rates[n]),
        lengths: state.lengths,
        position_error: pose.distance_to(goal_pose),
        orientation_error: pose.angle_to(goal_pose),
        tracking_error: pose.distance_to(desired),
        tracking_orientation_error: pose.angle_to(desired),
        segment,
    }
}

/// The verdict of a run that reached `t_end`: converged (to the goal or elsewhere) when every
/// observed `e_n^T e_n` is below the tolerance `max(tol, (3 sin phi)^2, (3 sigma)^2)` (`sigma`
/// the sensor's [`Measurement::sigma`]), not converged otherwise. A converged run is at the
/// goal when its pose is within [`SimOptions::goal_tolerance`] of it or, with noisy
/// measurements and three legs, when the goal is the real assembly mode of the hidden robot
/// nearest to it (noise alone can leave the pose centimetres from the goal).
fn end_verdict(
    robot: &Robot,
    legs: &LegSet,
    last: &Sample,
    goal: &Pose,
    options: &SimOptions,
    sigma: f64,
) -> Verdict {
    let tol = options
        .convergence_tolerance
        .max((3.0 * options.noise.sin()).powi(2))
        .max((3.0 * sigma).powi(2));
    let worst = legs
        .indices()
        .iter()
        .map(|&n| last.leg_errors[n])
        .fold(0.0, f64::max);
    let d = last.position_error + robot.scale() * last.orientation_error;
    let noisy = options.noise > 0.0 || sigma > 0.0;
    if worst > tol {
        Verdict::NotConverged
    } else if d <= options.goal_tolerance
        || (noisy && nearest_mode_is_goal(robot, legs, last, goal))
    {
        Verdict::ConvergedToGoal
    } else {
        Verdict::ConvergedElsewhere
    }
}

/// Whether, for three observed legs, the real assembly mode of the hidden robot (at the goal's
/// directions) nearest to the final pose is the goal itself.
fn nearest_mode_is_goal(robot: &Robot, legs: &LegSet, last: &Sample, goal: &Pose) -> bool {
    let Some(triple) = legs.as_triple() else {
        return false;
    };
    let Ok(fk) = crate::hidden::solve_at_pose(robot, triple, goal) else {
        return false;
    };
    fk.nearest_to(&last.pose)
        .and_then(|(i, _)| fk.solutions[i].pose)
        .is_some_and(|p| p.distance_to(goal) + robot.scale() * p.angle_to(goal) < 1e-6)
}
