use super::*;
use crate::kinematics::inverse;
use crate::legs::LegSet;

use crate::testutil::{Lcg, RandomPose};

fn triple(l: [i64; 3]) -> LegTriple {
    LegTriple::from_one_based(l).unwrap()
}

/// Real-count bookkeeping: collisions change the number of real solutions by two each.
fn check_consistent(tr: &Track) {
    assert!(
        tr.agrees_with_end_solve(),
        "end mismatch {}",
        tr.max_end_distance()
    );
    let mut n_real = tr.start.n_real() as i64;
    for c in &tr.collisions {
        n_real += match c.kind {
            CollisionKind::RealToComplex => -2,
            CollisionKind::ComplexToReal => 2,
            CollisionKind::Crossing => 0,
        };
    }
    if tr.lost() == 0 {
        assert_eq!(n_real, tr.end.n_real() as i64);
    }
    for b in &tr.branches {
        if b.lost_s.is_some() {
            // Only complex branches are ever dropped.
            assert!(!b.start_real || b.collision_s.is_some());
            continue;
        }
        if b.start_real && b.collision_s.is_none() {
            assert!(b.stayed_real && b.end_real);
        }
        assert_eq!(b.end_real, tr.end.solutions[b.end_index.unwrap()].real);
    }
}

#[test]
fn section_v_first_motion() {
    let robot = Robot::deltalab();
    let legs = triple([1, 2, 4]);
    let from = Pose::from_position(0.0, 0.0, 0.3);
    let to = Pose::from_position(-0.1, 0.1, 0.3);
    let o = TrackOptions::default();
    // Along the pose line the start branch is the real pose all the way: it reaches the goal.
    let p = predict_motion(&robot, legs, &from, &to, PathKind::PoseLine, &o).unwrap();
    check_consistent(&p.track);
    assert!(p.reaches_goal, "{:?}", p.destination);
    let e = p.end_pose.unwrap();
    assert!(e.distance_to(&to) < 1e-9 && e.angle_to(&to) < 1e-9);
    // Along the ideal servo path the start pose is 2 mm from a second real solution, and the
    // two meet after 1.05 ms (s = 0.00526): a Type 2 singularity right at the start. There is
    // no real solution at all for s in (0.0053, 0.359): the ideal E_dot = -lambda E cannot be
    // realised by the robot there.
    let p = predict_motion(
        &robot,
        legs,
        &from,
        &to,
        PathKind::Servo { lambda: 5.0 },
        &o,
    )
    .unwrap();
    check_consistent(&p.track);
    let Destination::Singularity { s } = p.destination else {
        panic!("{:?}", p.destination)
    };
    assert!((s - 0.005256).abs() < 1e-5, "{s}");
    assert!((p.collision_time.unwrap() - 1.054e-3).abs() < 1e-5);
    assert!(!p.reaches_goal);
    for s in [0.01, 0.2, 0.35] {
        let path = ServoPath::between_poses(&robot, legs, &from, &to, 5.0).unwrap();
        let fk = hidden::solve(&robot, legs, &path.directions(s).unwrap()).unwrap();
        assert_eq!(fk.n_real(), 0, "s = {s}");
    }
    // Legs {2, 3, 6} go to the goal without meeting anything.
    let p = predict_motion(
        &robot,
        triple([2, 3, 6]),
        &from,
        &to,
        PathKind::Servo { lambda: 5.0 },
        &o,
    )
    .unwrap();
    assert!(p.reaches_goal, "{:?}", p.destination);
}

#[test]
fn tracking_agrees_with_resolving_on_random_paths() {
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    let mut g = Lcg(11);
    let (mut folds, mut tracked, mut failed) = (0, 0, 0);
    for case in 0..200 {
        let legs = triples[case % 20].as_triple().unwrap();
        let (a, b) = (g.pose(), g.pose());
        let path = PoseLine::new(&robot, legs, a, b).unwrap();
        let tr = match track(&robot, &path, &TrackOptions::default()) {
            Ok(tr) => tr,
            Err(e) => {
                eprintln!("case {case}: {e}");
                failed += 1;
                continue;
            }
        };
        tracked += 1;
        check_consistent(&tr);
        folds += tr.collisions.len();
        // The real start pose lies on a branch that, on a pose line, either ends at the goal or
        // meets a singularity first.
        let sb = tr.branch_at(&a).expect("start pose among the solutions");
        let br = tr.branches[sb];
        if br.collision_s.is_none() {
            let e = tr.end_pose(sb).unwrap();
            assert!(e.distance_to(&b) < 1e-8, "case {case}");
        }
    }
    eprintln!("{tracked} paths tracked, {folds} collisions crossed, {failed} failed");
    // Tracking may refuse a path (an honest error), rarely; it may never answer wrongly.
    assert!(failed <= 4, "{failed} failures");
    assert!(folds > 0, "the sample should cross some folds");
}

#[test]
fn forth_and_back_is_the_identity() {
    // Without collisions, tracking A -> B then B -> A must return every branch to its start:
    // any branch jump would show as a non-trivial permutation.
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    let mut g = Lcg(5);
    let mut checked = 0;
    for case in 0..60 {
        let legs = triples[(3 * case) % 20].as_triple().unwrap();
        let (a, b) = (g.pose(), g.pose());
        let o = TrackOptions::default();
        let Ok(fwd) = track(&robot, &PoseLine::new(&robot, legs, a, b).unwrap(), &o) else {
            continue;
        };
        let Ok(back) = track(&robot, &PoseLine::new(&robot, legs, b, a).unwrap(), &o) else {
            continue;
        };
        if !fwd.collisions.is_empty() || fwd.lost() + back.lost() > 0 {
            continue;
        }
        checked += 1;
        for (i, br) in fwd.branches.iter().enumerate() {
            // fwd.end and back.start are the same solve.
            let home = back.branches[br.end_index.unwrap()].end_index.unwrap();
            assert_eq!(
                fwd.start.solutions[home].t, fwd.start.solutions[i].t,
                "case {case}"
            );
        }
    }
    assert!(checked >= 15, "{checked}");
}

/// Finds the first collision on some pose line, then tracks paths that end just before it,
/// just after it and right on top of a near-double root.
#[test]
fn paths_ending_near_a_cluster() {
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    let mut g = Lcg(23);
    let mut found = 0;
    for case in 0..400 {
        let legs = triples[case % 20].as_triple().unwrap();
        let (a, b) = (g.pose(), g.pose());
        let Ok(tr) = track(
            &robot,
            &PoseLine::new(&robot, legs, a, b).unwrap(),
            &TrackOptions::default(),
        ) else {
            continue;
        };
        let Some(c) = tr.collisions.first() else {
            continue;
        };
        for off in [-1e-3, -1e-5, 1e-5, 1e-3] {
            let s_end = c.s + off;
            if !(0.01..0.99).contains(&s_end) {
                continue;
            }
            let end = a.interpolate(&b, s_end);
            let near = track(
                &robot,
                &PoseLine::new(&robot, legs, a, end).unwrap(),
                &TrackOptions::default(),
            )
            .unwrap();
            // Solutions at the end are close (about sqrt(|off|)) but distinct: each branch must
            // still land on its own one.
            assert!(near.agrees_with_end_solve(), "case {case} off {off}");
            let crossed = near.collisions.len();
            assert_eq!(
                crossed,
                if off < 0.0 { 0 } else { 1 },
                "case {case} off {off}"
            );
            found += 1;
        }
        if found >= 12 {
            break;
        }
    }
    assert!(found >= 8, "{found}");
}

#[test]
fn servo_paths_refuse_repelled_legs_and_singular_starts() {
    let robot = Robot::deltalab();
    let legs = triple([1, 2, 4]);
    let from = Pose::from_position(0.0, 0.0, 0.3);
    // A goal far below the base flips the leg directions by more than 90 degrees.
    let to = Pose::from_position(0.0, 0.0, -0.3);
    let r = predict_motion(
        &robot,
        legs,
        &from,
        &to,
        PathKind::Servo { lambda: 5.0 },
        &TrackOptions::default(),
    );
    assert!(matches!(r, Err(SolverError::Unreachable(_))), "{r:?}");
    let bad = TrackOptions {
        min_step: 0.0,
        ..Default::default()
    };
    let path = PoseLine::new(&robot, legs, from, to).unwrap();
    assert!(matches!(
        track(&robot, &path, &bad),
        Err(SolverError::InvalidParameter(_))
    ));
    // The directions the legs show at the start are those of the goal: constant path.
    let here = ServoPath::between_poses(&robot, legs, &from, &from, 5.0).unwrap();
    let tr = track(&robot, &here, &TrackOptions::default()).unwrap();
    for (i, b) in tr.branches.iter().enumerate() {
        assert_eq!(b.end_index, Some(i));
    }
    let _ = inverse(&robot, &from).unwrap();
}
