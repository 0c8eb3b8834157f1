use super::measure::noisy;
use super::*;
use crate::testutil::{Lcg, RandomPose};
use crate::track::{self, Destination, PathKind, TrackOptions};
use crate::{LegTriple, hidden};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn start() -> Pose {
    Pose::from_position(0.0, 0.0, 0.3)
}

fn goal() -> Pose {
    Pose::from_position(-0.1, 0.1, 0.3)
}

fn second_mode() -> Pose {
    Pose::try_from_parts(
        [-0.0659, 0.0899, 0.2385],
        [0.9313, -0.2896, -0.1008, -0.1967],
    )
    .unwrap()
}

fn paper(t_end: f64, map: JointMap) -> SimOptions {
    SimOptions {
        t_end,
        joint_map: map,
        ignore_leg_range: true,
        ..Default::default()
    }
}

#[test]
fn error_decays_exponentially_with_three_legs() {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("2,3,6").unwrap();
    let o = paper(1.0, JointMap::Base);
    let sim = simulate(&robot, &legs, &start(), &goal(), &o).unwrap();
    let e2 = |s: &Sample| legs.indices().iter().map(|&n| s.leg_errors[n]).sum::<f64>();
    let e0 = e2(&sim.samples[0]);
    for s in sim.samples.iter().skip(50).step_by(50) {
        // |E|^2 = |E_0|^2 exp(-2 lambda t) for the continuous law; the zero-order hold gives
        // (1 - lambda dt)^(2k): the rate matches to O(lambda dt).
        let rate = (e2(s) / e0).ln() / (-2.0 * o.lambda * s.t);
        let discrete = -(1.0 - o.lambda * o.dt).ln() / (o.lambda * o.dt);
        assert!((rate - discrete).abs() < 2e-3, "t = {}: rate {rate}", s.t);
        assert!((rate - 1.0).abs() < 5e-3, "t = {}: rate {rate}", s.t);
    }
}

#[test]
fn legs_236_reach_the_goal() {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("2,3,6").unwrap();
    for map in [JointMap::Base, JointMap::Centre] {
        let sim = simulate(&robot, &legs, &start(), &goal(), &paper(4.0, map)).unwrap();
        assert_eq!(sim.verdict, Verdict::ConvergedToGoal, "{map:?}");
        assert!(sim.last.position_error < 1e-7);
        assert!(sim.last.leg_errors.iter().all(|e| *e < 1e-12));
    }
}

#[test]
fn section_v_legs_124_both_maps() {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("1,2,4").unwrap();
    let base = simulate(
        &robot,
        &legs,
        &start(),
        &goal(),
        &paper(4.0, JointMap::Base),
    )
    .unwrap();
    assert_eq!(base.verdict, Verdict::ConvergedToGoal);
    let centre = simulate(
        &robot,
        &legs,
        &start(),
        &goal(),
        &paper(4.0, JointMap::Centre),
    )
    .unwrap();
    assert_eq!(centre.verdict, Verdict::ConvergedElsewhere);
    let end = centre.final_pose();
    assert!(end.distance_to(&second_mode()) < 1e-3, "{end}");
    let q = end.canonical_quaternion();
    for (a, b) in q.iter().zip([0.931, -0.290, -0.101, -0.197]) {
        assert!((a - b).abs() < 0.01, "{q:?}");
    }
    // The observed legs converged, the unobserved ones did not (the paper's Fig. 5).
    for n in [0, 1, 3] {
        assert!(centre.last.leg_errors[n] < 1e-12);
    }
    for n in [2, 4, 5] {
        assert!(centre.last.leg_errors[n] > 1e-4);
    }
    // It is the second real assembly mode of the hidden robot at the goal observation.
    let fk = hidden::solve_at_pose(
        &robot,
        LegTriple::from_one_based([1, 2, 4]).unwrap(),
        &goal(),
    )
    .unwrap();
    let (_, d) = fk.nearest_to(&end).unwrap();
    assert!(d < 1e-6);
}

#[test]
fn leg_range_stops_by_default() {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("1,2,4").unwrap();
    let sim = simulate(&robot, &legs, &start(), &goal(), &SimOptions::default()).unwrap();
    assert_eq!(sim.verdict, Verdict::LeftLegRange);
    let exit = sim.leg_range_exit.unwrap();
    assert_eq!(exit.leg, 4);
    assert!(exit.length < 0.345);
    assert!(sim.last.t < exit.t && exit.t - sim.last.t < 1.5e-3);
}

#[test]
fn bad_settings_and_singular_starts_are_refused() {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("2,3,6").unwrap();
    let bad = [
        SimOptions {
            lambda: 0.0,
            ..Default::default()
        },
        SimOptions {
            lambda: -5.0,
            ..Default::default()
        },
        SimOptions {
            lambda: f64::NAN,
            ..Default::default()
        },
        SimOptions {
            dt: 0.0,
            ..Default::default()
        },
        SimOptions {
            dt: -1e-3,
            ..Default::default()
        },
        SimOptions {
            dt: f64::INFINITY,
            ..Default::default()
        },
        SimOptions {
            dt: f64::NAN,
            ..Default::default()
        },
        SimOptions {
            t_end: 1e-4,
            ..Default::default()
        },
        SimOptions {
            t_end: f64::NAN,
            ..Default::default()
        },
        SimOptions {
            noise: -0.1,
            ..Default::default()
        },
        SimOptions {
            noise: 2.0,
            ..Default::default()
        },
    ];
    for o in bad {
        let r = simulate(&robot, &legs, &start(), &goal(), &o);
        assert!(
            matches!(r, Err(SolverError::InvalidParameter(_))),
            "{o:?}: {r:?}"
        );
    }
    // Type 1 start: platform point B_2 on its base point A_2 (leg length zero).
    let p = robot.base_point(1) - robot.platform_point(1);
    let singular = Pose::from_position(p.x, p.y, p.z);
    let r = simulate(&robot, &legs, &singular, &goal(), &SimOptions::default());
    assert!(matches!(r, Err(SolverError::Degenerate(_))), "{r:?}");
}

#[test]
fn divergence_stops_with_a_verdict_and_finite_numbers() {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("2,3,6").unwrap();
    // lambda dt = 3: every sample overshoots its goal by a factor two.
    let o = SimOptions {
        lambda: 30.0,
        dt: 0.1,
        t_end: 20.0,
        ignore_leg_range: true,
        ..Default::default()
    };
    let sim = simulate(&robot, &legs, &start(), &goal(), &o).unwrap();
    assert!(
        matches!(
            sim.verdict,
            Verdict::Diverged { .. } | Verdict::NotConverged
        ),
        "{:?}",
        sim.verdict
    );
    for s in &sim.samples {
        assert!(s.pose.position.iter().all(|v| v.is_finite()));
        assert!(
            s.leg_errors
                .iter()
                .chain(&s.joint_rates)
                .all(|v| v.is_finite())
        );
    }
}

#[test]
fn noise_is_inside_the_cone_and_seeded() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let u = Vector3::new(0.2, -0.3, 0.9).normalize();
    let phi = 0.01f64.to_radians();
    let mut widest = 0.0f64;
    for _ in 0..2000 {
        let v = noisy(&u, phi, &mut rng);
        let a = u.cross(&v).norm().atan2(u.dot(&v));
        assert!(a <= phi * (1.0 + 1e-9));
        widest = widest.max(a);
    }
    assert!(widest > 0.95 * phi);
    let robot = Robot::deltalab();
    let legs = LegSet::parse("1,2,5").unwrap();
    let to = Pose::from_position(0.0, -0.06, 0.4);
    let o = SimOptions {
        t_end: 2.0,
        noise: phi,
        seed: 9,
        ignore_leg_range: true,
        ..Default::default()
    };
    let a = simulate(&robot, &legs, &start(), &to, &o).unwrap();
    let b = simulate(&robot, &legs, &start(), &to, &o).unwrap();
    assert_eq!(a.final_pose(), b.final_pose());
    assert_eq!(a.verdict, Verdict::ConvergedToGoal);
    assert!(a.last.position_error > 1e-6 && a.last.position_error < 5e-3);
}

/// The tracked servo path and the simulation agree on where random motions end.
#[test]
fn track_servo_predicts_simulation() {
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    let mut g = Lcg(31);
    let (mut compared, mut elsewhere, mut lost) = (0, 0, 0);
    for case in 0..30 {
        let set = &triples[(7 * case) % 20];
        let legs = set.as_triple().unwrap();
        let (a, b) = (g.pose(), g.pose());
        let Ok(p) = track::predict_motion(
            &robot,
            legs,
            &a,
            &b,
            PathKind::Servo { lambda: 5.0 },
            &TrackOptions::default(),
        ) else {
            continue;
        };
        let o = SimOptions {
            t_end: 4.0,
            ignore_leg_range: true,
            record_every: 0,
            ..Default::default()
        };
        let sim = simulate(&robot, set, &a, &b, &o).unwrap();
        if let Verdict::Diverged { reason, .. } = &sim.verdict
            && (reason.contains("no nearby platform pose") || reason.contains("(Type 1)"))
        {
            // The commanded leg lengths left the assembly region of the real GS platform (its
            // own singularity or boundary, or a length through zero): outside what the
            // hidden-robot prediction covers. Near such a breakdown the motion is chaotic
            // (rounding decides which of the two ends it first), so both count as lost.
            lost += 1;
            continue;
        }
        match p.destination {
            Destination::Singularity { .. } => continue,
            Destination::Goal => {
                assert_eq!(sim.verdict, Verdict::ConvergedToGoal, "case {case}");
            }
            Destination::OtherAssemblyMode { pose, .. } => {
                elsewhere += 1;
                assert_eq!(sim.verdict, Verdict::ConvergedElsewhere, "case {case}");
                assert!(sim.final_pose().distance_to(&pose) < 1e-6, "case {case}");
                assert!(sim.final_pose().angle_to(&pose) < 1e-6, "case {case}");
            }
        }
        compared += 1;
    }
    eprintln!(
        "{compared} motions compared, {elsewhere} ending in another assembly mode, {lost} lost"
    );
    assert!(compared >= 18, "{compared}");
    assert!(lost <= 8, "{lost}");
}

fn motion_1_trajectory(robot: &Robot) -> crate::trajectory::Trajectory {
    crate::trajectory::Trajectory::new(robot, &start(), &[], &goal(), 2.0).unwrap()
}

/// Started off the trajectory, the observed error decays as exp(-lambda t) while the desired
/// directions move: the feed-forward cancels their motion.
#[test]
fn tracking_error_decays_on_a_trajectory() {
    let robot = Robot::deltalab();
    let tr = motion_1_trajectory(&robot);
    let legs = LegSet::parse("1,3,5").unwrap();
    let off = Pose::new(
        start().position + Vector3::new(0.004, -0.003, 0.002),
        nalgebra::UnitQuaternion::from_euler_angles(0.01, -0.008, 0.012),
    );
    let motion = Motion {
        target: Target::Trajectory(&tr),
        schedule: vec![(0.0, legs.clone())],
        switching: Switching::Blend,
    };
    let o = SimOptions {
        t_end: 3.0,
        ignore_leg_range: true,
        ..Default::default()
    };
    let sim = simulate_motion(&robot, &motion, &off, &o, &mut Exact).unwrap();
    assert_eq!(sim.verdict, Verdict::ConvergedToGoal);
    let e2 = |s: &Sample| legs.indices().iter().map(|&n| s.leg_errors[n]).sum::<f64>();
    let e0 = e2(&sim.samples[0]);
    let discrete = -(1.0 - o.lambda * o.dt).ln() / (o.lambda * o.dt);
    for s in sim
        .samples
        .iter()
        .skip(50)
        .step_by(50)
        .take_while(|s| s.t <= 0.5)
    {
        let rate = (e2(s) / e0).ln() / (-2.0 * o.lambda * s.t);
        assert!((rate - discrete).abs() < 0.02, "t = {}: rate {rate}", s.t);
    }
    // The tracking error (pose distance to the desired pose) decays with it, to the floor of
    // the zero-order hold: first order in dt.
    let late = sim.samples.iter().filter(|s| s.t > 1.2 && s.t < 2.0);
    assert!(late.clone().all(|s| s.tracking_error < 5e-5));
    let fine = SimOptions {
        dt: 1e-4,
        record_every: 0,
        ..o
    };
    let a = track_trajectory(
        &robot,
        &legs,
        &tr,
        &SimOptions {
            record_every: 0,
            ..o
        },
    )
    .unwrap();
    let b = track_trajectory(&robot, &legs, &tr, &fine).unwrap();
    let ratio = a.max_tracking_error.unwrap() / b.max_tracking_error.unwrap();
    assert!((ratio - 10.0).abs() < 0.5, "{ratio}");
    assert_eq!(
        sim.max_tracking_error.unwrap(),
        sim.samples[0].tracking_error
    );
}

/// A switch of the observed legs with the blend commands the old law's twist at the switch:
/// the commanded rates change there no more than between ordinary periods. A hard switch
/// jumps by the laws' difference.
#[test]
fn switching_keeps_the_commanded_joint_rates_continuous() {
    let robot = Robot::deltalab();
    let tr = motion_1_trajectory(&robot);
    let off = Pose::new(
        start().position + Vector3::new(0.004, -0.003, 0.002),
        nalgebra::UnitQuaternion::identity(),
    );
    let schedule = vec![
        (0.0, LegSet::parse("1,3,5").unwrap()),
        (0.15, LegSet::parse("2,3,6").unwrap()),
    ];
    let o = SimOptions {
        t_end: 3.0,
        ignore_leg_range: true,
        ..Default::default()
    };
    let run = |switching| {
        let motion = Motion {
            target: Target::Trajectory(&tr),
            schedule: schedule.clone(),
            switching,
        };
        simulate_motion(&robot, &motion, &off, &o, &mut Exact).unwrap()
    };
    let blend = run(Switching::Blend);
    let hard = run(Switching::Hard);
    for sim in [&blend, &hard] {
        assert_eq!(sim.verdict, Verdict::ConvergedToGoal);
        assert_eq!(sim.switches.len(), 1);
        assert!((sim.switches[0].t - 0.15).abs() < 1e-12);
    }
    let (b, h) = (&blend.switches[0], &hard.switches[0]);
    assert_eq!(b.law_difference, h.law_difference);
    assert!(
        b.rate_jump <= blend.max_rate_step,
        "{b:?} {}",
        blend.max_rate_step
    );
    assert!(h.law_difference > 10.0 * blend.max_rate_step, "{h:?}");
    assert!(h.rate_jump > 0.5 * h.law_difference);
    eprintln!(
        "switch at t = {}: blended jump {:.3e} m/s (ordinary steps up to {:.3e}), hard jump \
         {:.3e}, laws' difference {:.3e}",
        b.t, b.rate_jump, blend.max_rate_step, h.rate_jump, h.law_difference
    );
}

#[test]
fn schedules_and_short_runs_are_refused() {
    let robot = Robot::deltalab();
    let tr = motion_1_trajectory(&robot);
    let legs = LegSet::parse("1,3,5").unwrap();
    let short = SimOptions {
        t_end: 1.0,
        ..Default::default()
    };
    assert!(matches!(
        track_trajectory(&robot, &legs, &tr, &short),
        Err(SolverError::InvalidParameter(_))
    ));
    let o = SimOptions::default();
    for schedule in [
        vec![],
        vec![(0.1, legs.clone())],
        vec![(0.0, legs.clone()), (0.0, legs.clone())],
        vec![(0.0, legs.clone()), (f64::NAN, legs.clone())],
    ] {
        let r = execute_schedule(&robot, &tr, &schedule, &o, Switching::Blend);
        assert!(
            matches!(r, Err(SolverError::InvalidParameter(_))),
            "{schedule:?}"
        );
    }
}

/// Motion 2 with all six legs and 0.1 px camera noise: both laws reach the goal, and the
/// weighted one's steady-state pose scatter (rms over the last second) is several times smaller,
/// as the 1-sigma spreads of `camera::accuracy` say.
#[test]
fn weighted_control_shrinks_the_camera_noise() {
    let robot = Robot::deltalab();
    let legs = LegSet::all();
    let to = Pose::from_position(0.0, -0.06, 0.4);
    let run = |weighted: bool| {
        let camera = crate::camera::Camera::deltalab();
        let noise = crate::camera::EdgeNoise::default();
        let mut sensor = CameraNoise::new(&camera, &robot, noise, 4)
            .with_mode(crate::camera::NoiseMode::Linearised)
            .with_covariances();
        let o = SimOptions {
            t_end: 3.0,
            weighted,
            ..paper(3.0, JointMap::Base)
        };
        let sim = simulate_with(&robot, &legs, &start(), &to, &o, &mut sensor).unwrap();
        let tail: Vec<&Sample> = sim.samples.iter().filter(|s| s.t > 2.0).collect();
        let rms = |f: &dyn Fn(&Sample) -> f64| {
            (tail.iter().map(|s| f(s).powi(2)).sum::<f64>() / tail.len() as f64).sqrt()
        };
        let (x, w) = (rms(&|s| s.position_error), rms(&|s| s.orientation_error));
        (sim.last.position_error, x, w)
    };
    let (plain, px, pw) = run(false);
    let (weighted, wx, ww) = run(true);
    assert!(plain < 0.01 && weighted < 0.01, "{plain} {weighted}");
    eprintln!(
        "rms over the last second: unweighted {px:e} m {pw:e} rad, weighted {wx:e} m {ww:e} rad"
    );
    assert!(
        wx < 0.5 * px,
        "position rms weighted {wx:e} unweighted {px:e}"
    );
    assert!(
        ww < 0.5 * pw,
        "orientation rms weighted {ww:e} unweighted {pw:e}"
    );
}
