use super::*;
use crate::servo::{self, SimOptions, Switching, Verdict};

fn motion_1(robot: &Robot, duration: f64) -> Trajectory {
    Trajectory::new(
        robot,
        &Pose::from_position(0.0, 0.0, 0.3),
        &[],
        &Pose::from_position(-0.1, 0.1, 0.3),
        duration,
    )
    .unwrap()
}

#[test]
fn explore_motion_1() {
    let robot = Robot::deltalab();
    let tr = motion_1(&robot, 2.0);
    let t0 = std::time::Instant::now();
    let p = plan(&robot, &tr, &PlanOptions::default()).unwrap();
    eprintln!(
        "plan in {:?}: feasible {} reason {:?}",
        t0.elapsed(),
        p.feasible,
        p.reason
    );
    for g in &p.segments {
        eprintln!("{g:?}");
    }
    let schedule: Vec<(f64, LegSet)> = p
        .segments
        .iter()
        .map(|g| (g.s_start, g.legs.clone()))
        .collect();
    for dt in [1e-3, 1e-4, 5e-5, 2e-5] {
        let o = SimOptions {
            dt,
            t_end: 3.0,
            ignore_leg_range: true,
            record_every: 0,
            ..Default::default()
        };
        let sim = servo::execute_schedule(&robot, &tr, &schedule, &o, Switching::Blend).unwrap();
        eprintln!(
            "dt {dt}: {:?} track {:?} switches {:?} max step {}",
            sim.verdict, sim.max_tracking_error, sim.switches, sim.max_rate_step
        );
        let set = servo::simulate(
            &robot,
            &LegSet::parse("1,2,4").unwrap(),
            &tr.from(),
            &tr.to(),
            &SimOptions {
                dt,
                t_end: 3.0,
                ignore_leg_range: true,
                record_every: 0,
                ..Default::default()
            },
        )
        .unwrap();
        eprintln!("   set-point {:?} {}", set.verdict, set.final_pose());
    }
    let _ = Verdict::NotConverged;
}
