use super::*;
use crate::camera::Camera;
use crate::legs::LegTriple;
use crate::servo::{self, SimOptions, Switching, Verdict};
use crate::testutil::{Lcg, RandomPose};
use crate::track::{self, TrackOptions};
use crate::trajectory::TrajectoryPath;

fn motion_1(robot: &Robot) -> Trajectory {
    Trajectory::new(
        robot,
        &Pose::from_position(0.0, 0.0, 0.3),
        &[],
        &Pose::from_position(-0.1, 0.1, 0.3),
        2.0,
    )
    .unwrap()
}

fn schedule_of(p: &Plan) -> Vec<(f64, LegSet)> {
    p.segments
        .iter()
        .map(|g| (g.s_start, g.legs.clone()))
        .collect()
}

/// Every stretch, tracked on its own (one continuation of all 8 branches over just that
/// stretch), keeps the actual branch clear of every other branch: for a triple its own, for
/// 4 to 6 legs one of its triples'. Its margins meet the thresholds.
fn check_stretches(robot: &Robot, p: &Plan) {
    for g in &p.segments {
        let triples: Vec<LegTriple> = LegSet::all_of_size(3)
            .unwrap()
            .iter()
            .filter_map(LegSet::as_triple)
            .filter(|t| t.0.iter().all(|l| g.legs.indices().contains(l)))
            .collect();
        let clear = triples.iter().any(|&triple| {
            let path =
                TrajectoryPath::new(robot, &p.trajectory, triple, g.s_start, g.s_end).unwrap();
            let t = track::track(robot, &path, &TrackOptions::default()).unwrap();
            let b = t.branch_at(&p.trajectory.pose_at(g.s_start)).unwrap();
            t.branches[b].collision_s.is_none()
        });
        assert!(clear, "{g:?}");
        assert!(g.min_singularity_distance >= p.options.min_singularity);
        assert!(g.min_separation >= p.options.min_separation);
    }
}

#[test]
fn section_v_motion_1_is_planned_and_reaches_the_goal_at_every_dt() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let p = plan(&robot, &tr, &PlanOptions::default()).unwrap();
    assert!(p.feasible && p.reason.is_none());
    assert_eq!(p.switches + 1, p.segments.len());
    assert_eq!(p.samples.len(), 201);
    check_stretches(&robot, &p);
    // Legs {1, 2, 4} meet a singularity 1 ms into the set-point motion; never planned here.
    let s124 = LegSet::parse("1,2,4").unwrap();
    let first = &p.segments[0];
    assert_ne!(first.legs, s124);
    for dt in [1e-3, 5e-5] {
        let o = SimOptions {
            dt,
            t_end: 4.0,
            ignore_leg_range: true,
            record_every: 0,
            ..Default::default()
        };
        let sim =
            servo::execute_schedule(&robot, &tr, &schedule_of(&p), &o, Switching::Blend).unwrap();
        assert_eq!(sim.verdict, Verdict::ConvergedToGoal, "dt {dt}");
        assert!(sim.max_tracking_error.unwrap() < 30.0 * dt, "dt {dt}");
    }
}

/// 30 random DeltaLab motions (a quarter through a via point; singularity margins 0.01, 0.04
/// and 0.08 in turn: the stricter ones force switches and leave some without a plan): every
/// motion with a plan passes the stretch check and its simulation reaches the goal at
/// `dt = 1e-3` and `1e-4`, switching without a jump in the commanded joint rates (each switch
/// changes them by no more than the largest change between two ordinary periods); every
/// motion without one has a reason naming the interval.
#[test]
fn random_motions_reach_the_goal_whenever_a_plan_exists() {
    let robot = Robot::deltalab();
    let mut g = Lcg(77);
    let motions: Vec<(Trajectory, PlanOptions)> = (0..30)
        .map(|case| {
            let (a, v, b) = (g.pose(), g.pose(), g.pose());
            let via = if case % 4 == 0 { vec![v] } else { vec![] };
            let o = PlanOptions {
                min_singularity: [0.01, 0.04, 0.08][case % 3],
                ..Default::default()
            };
            (Trajectory::new(&robot, &a, &via, &b, 2.0).unwrap(), o)
        })
        .collect();
    let outcomes: Vec<Option<usize>> = motions
        .par_iter()
        .enumerate()
        .map(|(case, (tr, o))| {
            let p = plan(&robot, tr, o).unwrap();
            if !p.feasible {
                let r = p.reason.as_deref().unwrap_or_default();
                assert!(
                    r.contains("no leg set is safe between s =") && r.contains("the closest is {"),
                    "case {case}: {r}"
                );
                return None;
            }
            check_stretches(&robot, &p);
            for dt in [1e-3, 1e-4] {
                let sim = servo::execute_schedule(
                    &robot,
                    tr,
                    &schedule_of(&p),
                    &SimOptions {
                        dt,
                        t_end: 4.0,
                        ignore_leg_range: true,
                        record_every: 0,
                        ..Default::default()
                    },
                    Switching::Blend,
                )
                .unwrap();
                assert_eq!(
                    sim.verdict,
                    Verdict::ConvergedToGoal,
                    "case {case}, dt {dt}: tracking error up to {:?} m, final errors {:?}",
                    sim.max_tracking_error,
                    sim.samples.last().map(|s| s.leg_errors)
                );
                assert_eq!(sim.switches.len(), p.switches, "case {case}, dt {dt}");
                for e in &sim.switches {
                    assert!(
                        e.rate_jump <= sim.max_rate_step * (1.0 + 1e-9) + 1e-15,
                        "case {case}, dt {dt}: {e:?}, ordinary steps up to {}",
                        sim.max_rate_step
                    );
                }
            }
            Some(p.switches)
        })
        .collect();
    let planned = outcomes.iter().flatten().count();
    let switched = outcomes.iter().flatten().filter(|&&k| k > 0).count();
    eprintln!("{planned} of 30 motions planned, {switched} with switches");
    assert!((15..30).contains(&planned), "{planned}");
    assert!(switched >= 3, "{switched}");
}

#[test]
fn no_plan_names_where_and_why() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let o = PlanOptions {
        min_singularity: 0.9,
        ..Default::default()
    };
    let p = plan(&robot, &tr, &o).unwrap();
    assert!(!p.feasible && p.segments.is_empty() && p.samples.is_empty());
    let r = p.reason.unwrap();
    assert!(r.contains("between s = 0.0000 and s = 0.0050"), "{r}");
    assert!(r.contains("singularity distance"), "{r}");
    // Two legs observable: no triple can be, and the reason says so.
    let p = plan_with(
        &robot,
        &tr,
        &PlanOptions::default(),
        &|_: &Pose, n: usize| n < 2,
    )
    .unwrap();
    assert!(p.reason.unwrap().contains("not observable"));
}

#[test]
fn observability_filters_the_sets() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    // Leg 1 hidden in the second half of the motion.
    let hidden = |pose: &Pose, n: usize| !(n == 0 && pose.position.x < -0.05);
    let p = plan_with(&robot, &tr, &PlanOptions::default(), &hidden).unwrap();
    assert!(p.feasible);
    for g in &p.segments {
        if g.legs.indices().contains(&0) {
            assert!(tr.pose_at(g.s_end).position.x >= -0.05, "{g:?}");
        }
    }
}

#[test]
fn bad_options_are_refused() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let d = PlanOptions::default();
    let bad = [
        PlanOptions {
            min_singularity: 0.0,
            ..d.clone()
        },
        PlanOptions {
            min_singularity: 1.0,
            ..d.clone()
        },
        PlanOptions {
            min_singularity: f64::NAN,
            ..d.clone()
        },
        PlanOptions {
            min_separation: -0.01,
            ..d.clone()
        },
        PlanOptions {
            min_separation: f64::INFINITY,
            ..d.clone()
        },
        PlanOptions {
            samples: 1,
            ..d.clone()
        },
        PlanOptions {
            sizes: vec![2],
            ..d.clone()
        },
        PlanOptions {
            sizes: vec![],
            ..d.clone()
        },
        PlanOptions {
            phi: 0.0,
            ..d.clone()
        },
    ];
    for o in bad {
        let r = plan(&robot, &tr, &o);
        assert!(
            matches!(r, Err(SolverError::InvalidParameter(_))),
            "{o:?}: {r:?}"
        );
    }
}

#[test]
fn the_document_round_trips_and_malformed_ones_are_refused() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let p = plan(
        &robot,
        &tr,
        &PlanOptions {
            samples: 40,
            ..Default::default()
        },
    )
    .unwrap();
    let doc = PlanDocument::from_plan(&p);
    let text = serde_json::to_string(&doc).unwrap();
    let back = PlanDocument::parse(&text).unwrap();
    assert_eq!(back, doc);
    let (t2, schedule) = back.schedule(&robot).unwrap();
    assert_eq!(schedule, schedule_of(&p));
    assert!(t2.to().distance_to(&tr.to()) < 1e-15);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut w = v.clone();
        f(&mut w);
        PlanDocument::parse(&w.to_string()).and_then(|d| d.schedule(&robot).map(|_| ()))
    };
    type Edit<'a> = &'a dyn Fn(&mut serde_json::Value);
    let cases: [(&str, Edit); 7] = [
        ("unknown field", &|w| w["extra"] = 1.into()),
        ("missing field", &|w| {
            w.as_object_mut().unwrap().remove("duration");
        }),
        ("infeasible", &|w| w["feasible"] = false.into()),
        ("gap", &|w| w["segments"][0]["s_start"] = 0.1.into()),
        ("bad legs", &|w| {
            w["segments"][0]["legs"] = serde_json::json!([1, 2, 9])
        }),
        ("bad duration", &|w| w["duration"] = (-1.0).into()),
        ("bad pose", &|w| w["to"] = serde_json::json!([0.0, 0.1])),
    ];
    for (name, f) in cases {
        let r = edit(f);
        assert!(r.is_err(), "{name}: accepted");
        let m = r.unwrap_err().to_string();
        assert!(!m.contains('\n'), "{name}: {m}");
    }
    assert!(PlanDocument::parse("{").is_err());
}

#[test]
fn pruning_changes_nothing() {
    // The plan with margins only where verified and accuracies only where a fewest-switch
    // schedule may use the set is the plan with everything evaluated, on random motions with
    // and without a plan, sizes 3 and 3 to 6, and through a camera that hides legs.
    let robot = Robot::deltalab();
    let mut g = Lcg(5);
    let camera = camera_at([-0.9, -0.6, 0.15]);
    let view = CameraView {
        robot: &robot,
        camera: &camera,
    };
    let mut kinds = [0usize; 2];
    for case in 0..8 {
        let tr = if case == 0 {
            motion_1(&robot)
        } else {
            Trajectory::new(&robot, &g.pose(), &[], &g.pose(), 2.0).unwrap()
        };
        let o = PlanOptions {
            samples: 60,
            sizes: if case % 2 == 0 {
                vec![3]
            } else {
                vec![3, 4, 5, 6]
            },
            min_singularity: if case % 3 == 2 { 0.05 } else { 0.01 },
            ..Default::default()
        };
        let observers: [&dyn Observability; 2] = [&AllLegs, &view];
        for ob in observers {
            let fast = plan_pruned(&robot, &tr, &o, ob, true).unwrap();
            let full = plan_pruned(&robot, &tr, &o, ob, false).unwrap();
            assert_eq!(fast, full, "case {case}");
            kinds[usize::from(fast.feasible)] += 1;
        }
    }
    assert!(kinds[0] > 0 && kinds[1] > 0, "{kinds:?}");
}

/// A camera looking at DeltaLab from `eye` (1280 x 1024 px, f = 1000 px, legs of 15 mm).
fn camera_at(eye: [f64; 3]) -> Camera {
    let text = format!(
        "width = 1280\nheight = 1024\nfx = 1000.0\neye = {eye:?}\ntarget = [0.0, 0.0, 0.15]\n\
         leg_radius = 0.015\n"
    );
    Camera::from_str_with_format(&text, Some("toml")).unwrap()
}

/// Every leg of the planned set is observed by `view` at every sample it is used at.
fn check_observed(p: &Plan, view: &CameraView) {
    let n = p.options.samples;
    for (i, x) in p.samples.iter().enumerate() {
        let mask = view.mask(&p.trajectory.pose_at(x.s));
        // Sample i is used by the segment ending there and the one starting there.
        let before = p.samples[i.saturating_sub(1)].segment;
        for g in [before, x.segment] {
            let legs = p.segments[g].legs.indices();
            assert!(
                legs.iter().all(|&l| mask[l]),
                "sample {i}/{n}: {legs:?} {mask:?}"
            );
        }
    }
}

#[test]
fn the_deltalab_camera_sees_the_planned_legs_of_motion_1() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let camera = Camera::deltalab();
    let o = PlanOptions::default();
    let p = plan_with_camera(&robot, &tr, &o, &camera).unwrap();
    assert!(p.feasible);
    check_observed(
        &p,
        &CameraView {
            robot: &robot,
            camera: &camera,
        },
    );
    // It sees all six legs along the motion, so the plan is the plan without a camera.
    assert_eq!(
        schedule_of(&p),
        schedule_of(&plan(&robot, &tr, &o).unwrap())
    );
}

#[test]
fn a_camera_that_loses_leg_1_forces_a_switch_that_reaches_the_goal() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let camera = camera_at([-0.9, -0.6, 0.15]);
    let view = CameraView {
        robot: &robot,
        camera: &camera,
    };
    // Leg 1 is seen at the start, not at the goal; leg 2 the other way round.
    let (start, goal) = (view.mask(&tr.from()), view.mask(&tr.to()));
    assert!(
        start[0] && !goal[0] && !start[1] && goal[1],
        "{start:?} {goal:?}"
    );
    let o = PlanOptions::default();
    let free = plan(&robot, &tr, &o).unwrap();
    assert!(free.segments[0].legs.indices().contains(&0));
    let p = plan_with_camera(&robot, &tr, &o, &camera).unwrap();
    assert!(p.feasible && p.switches >= 1, "{:?}", p.reason);
    check_observed(&p, &view);
    check_stretches(&robot, &p);
    let sim = servo::execute_schedule(
        &robot,
        &tr,
        &schedule_of(&p),
        &SimOptions {
            dt: 1e-3,
            t_end: 3.0,
            ignore_leg_range: true,
            record_every: 0,
            ..Default::default()
        },
        Switching::Blend,
    )
    .unwrap();
    assert_eq!(sim.verdict, Verdict::ConvergedToGoal);
}

#[test]
fn no_plan_through_a_camera_names_the_hidden_leg_the_instant_and_why() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot);
    let camera = camera_at([0.6, 0.6, 0.3]);
    let view = CameraView {
        robot: &robot,
        camera: &camera,
    };
    let p = plan_with_camera(&robot, &tr, &PlanOptions::default(), &camera).unwrap();
    assert!(!p.feasible);
    let r = p.reason.unwrap();
    // The failing instant is where the camera loses a leg; the reason names it and why.
    let s = r
        .split("not observable at s = ")
        .nth(1)
        .and_then(|x| x.split(' ').next())
        .and_then(|x| x.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("{r}"));
    let hidden: Vec<usize> = (0..LEG_COUNT)
        .filter(|&l| view.check(&tr.pose_at(s), l).is_err())
        .collect();
    assert!(!hidden.is_empty(), "{r}");
    for l in hidden {
        let why = view.check(&tr.pose_at(s), l).unwrap_err();
        assert!(r.contains(&format!("leg {} ({why})", l + 1)), "{r}");
    }
    assert!(r.contains("limb"), "{r}");
}

#[test]
fn read_refuses_a_missing_too_large_or_malformed_file() {
    let dir = std::env::temp_dir().join(format!("legsight-plan-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = PlanDocument::read(&dir.join("missing.json")).unwrap_err();
    assert!(matches!(missing, SolverError::InvalidInput(_)), "{missing}");
    let large = dir.join("large.json");
    let file = std::fs::File::create(&large).unwrap();
    file.set_len(MAX_PLAN_BYTES + 1).unwrap();
    let e = PlanDocument::read(&large).unwrap_err();
    assert!(e.to_string().contains("the file is too large"), "{e}");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{}").unwrap();
    let e = PlanDocument::read(&bad).unwrap_err();
    assert!(e.to_string().starts_with("plan file: "), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
