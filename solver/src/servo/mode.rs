//! What a simulation runs, as a front end asks for it: a set-point, a trajectory observed
//! through one leg set, or a plan (its trajectory and its schedule of leg sets), with the
//! arguments given beside a plan checked against it.

use super::{Measurement, SimOptions, Simulation, Switching, execute_schedule_with, simulate_with};
use crate::error::Result;
use crate::legs::LegSet;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::trajectory::Trajectory;
use thiserror::Error;

/// An argument this close to the plan's matches it: m and rad for the poses, relative for
/// the duration.
const MATCH_TOLERANCE: f64 = 1e-9;

/// What to simulate.
#[derive(Debug, Clone)]
pub enum SimulationMode {
    /// Servo from `from` to the set-point `to` observing `legs`.
    SetPoint {
        /// The observed legs.
        legs: LegSet,
        /// Start pose.
        from: Pose,
        /// Goal pose.
        to: Pose,
    },
    /// Track `trajectory` observing the legs of `schedule`.
    Schedule {
        /// The tracked trajectory.
        trajectory: Trajectory,
        /// `(s_k, L_k)`: the legs observed from the trajectory parameter `s_k` on.
        schedule: Vec<(f64, LegSet)>,
        /// The trajectory and schedule are those of a plan.
        plan: bool,
    },
}

/// An argument given beside a plan that the plan already decides, or that disagrees with it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanConflict {
    /// Observed legs given beside a plan.
    #[error("--legs cannot be used with --plan (the plan chooses the observed legs)")]
    Legs,
    /// Via points given beside a plan.
    #[error("--via cannot be used with --plan (the plan holds its via points)")]
    Via,
    /// A start or goal pose other than the plan's.
    #[error("{flag} {given} does not match the plan's {planned}")]
    Pose {
        /// `--from` or `--to`.
        flag: &'static str,
        /// The pose given.
        given: Box<Pose>,
        /// The plan's pose.
        planned: Box<Pose>,
    },
    /// A duration other than the plan's.
    #[error("--duration {given} does not match the plan's {planned} s")]
    Duration {
        /// The duration given (s).
        given: f64,
        /// The plan's duration (s).
        planned: f64,
    },
}

impl PlanConflict {
    /// Refuses observed legs (`legs`) or via points (`via`) given beside a plan, which
    /// chooses its legs and holds its via points.
    pub fn refuse_choices(legs: bool, via: bool) -> std::result::Result<(), PlanConflict> {
        if legs {
            return Err(PlanConflict::Legs);
        }
        if via {
            return Err(PlanConflict::Via);
        }
        Ok(())
    }
}

impl SimulationMode {
    /// The mode of a plan's `trajectory` and `schedule` (as
    /// [`PlanDocument::schedule`](crate::plan::PlanDocument::schedule) gives them), with the
    /// start pose, goal pose and duration given beside it, when given, checked against the
    /// plan's: the same to 1e-9 (m and rad for the poses, relative for the duration).
    pub fn from_plan(
        trajectory: Trajectory,
        schedule: Vec<(f64, LegSet)>,
        from: Option<&Pose>,
        to: Option<&Pose>,
        duration: Option<f64>,
    ) -> std::result::Result<Self, PlanConflict> {
        for (flag, given, planned) in [
            ("--from", from, trajectory.from()),
            ("--to", to, trajectory.to()),
        ] {
            if let Some(&given) = given
                && !(given.distance_to(&planned) <= MATCH_TOLERANCE
                    && given.angle_to(&planned) <= MATCH_TOLERANCE)
            {
                return Err(PlanConflict::Pose {
                    flag,
                    given: Box::new(given),
                    planned: Box::new(planned),
                });
            }
        }
        let planned = trajectory.duration();
        if let Some(given) = duration
            && (given - planned).abs() > MATCH_TOLERANCE * planned
        {
            return Err(PlanConflict::Duration { given, planned });
        }
        Ok(SimulationMode::Schedule {
            trajectory,
            schedule,
            plan: true,
        })
    }

    /// Whether the mode executes a plan.
    pub fn is_plan(&self) -> bool {
        matches!(self, SimulationMode::Schedule { plan: true, .. })
    }

    /// Simulates the mode measuring with `measurement`: [`simulate_with`] for a set-point,
    /// [`execute_schedule_with`] with [`Switching::Blend`] for a schedule.
    pub fn run(
        &self,
        robot: &Robot,
        options: &SimOptions,
        measurement: &mut dyn Measurement,
    ) -> Result<Simulation> {
        match self {
            SimulationMode::SetPoint { legs, from, to } => {
                simulate_with(robot, legs, from, to, options, measurement)
            }
            SimulationMode::Schedule {
                trajectory,
                schedule,
                ..
            } => execute_schedule_with(
                robot,
                trajectory,
                schedule,
                options,
                Switching::Blend,
                measurement,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::servo::{Exact, Verdict};

    fn planned() -> (Trajectory, Vec<(f64, LegSet)>, Pose, Pose) {
        let robot = Robot::deltalab();
        let (from, to) = (
            Pose::from_position(0.0, 0.0, 0.3),
            Pose::from_position(-0.1, 0.1, 0.3),
        );
        let tr = Trajectory::new(&robot, &from, &[], &to, 2.0).unwrap();
        (tr, vec![(0.0, LegSet::parse("1,2,4").unwrap())], from, to)
    }

    #[test]
    fn a_plan_refuses_legs_via_and_other_poses_or_durations() {
        assert_eq!(PlanConflict::refuse_choices(false, false), Ok(()));
        assert_eq!(
            PlanConflict::refuse_choices(true, true),
            Err(PlanConflict::Legs)
        );
        assert_eq!(
            PlanConflict::refuse_choices(false, true),
            Err(PlanConflict::Via)
        );
        let (tr, schedule, from, to) = planned();
        let mode = SimulationMode::from_plan(
            tr.clone(),
            schedule.clone(),
            Some(&from),
            Some(&to),
            Some(2.0),
        )
        .unwrap();
        assert!(mode.is_plan());
        let other = Pose::from_position(0.0, 0.0, 0.31);
        let e = SimulationMode::from_plan(tr.clone(), schedule.clone(), None, Some(&other), None)
            .unwrap_err();
        assert!(matches!(e, PlanConflict::Pose { flag: "--to", .. }), "{e}");
        assert!(e.to_string().contains("does not match the plan's"), "{e}");
        let e = SimulationMode::from_plan(tr, schedule, None, None, Some(2.5)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--duration 2.5 does not match the plan's 2 s"
        );
    }

    #[test]
    fn run_simulates_a_set_point_and_a_schedule() {
        let robot = Robot::deltalab();
        let (tr, schedule, from, to) = planned();
        let options = SimOptions {
            t_end: 4.0,
            ignore_leg_range: true,
            ..Default::default()
        };
        let set_point = SimulationMode::SetPoint {
            legs: schedule[0].1.clone(),
            from,
            to,
        };
        assert!(!set_point.is_plan());
        let plan = SimulationMode::from_plan(tr, schedule, None, None, None).unwrap();
        for mode in [set_point, plan] {
            let sim = mode.run(&robot, &options, &mut Exact).unwrap();
            assert_eq!(sim.verdict, Verdict::ConvergedToGoal);
        }
    }
}
