//! Tracking of all 8 hidden-FK branches along one path.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::track::{self, PoseLine, ServoPath, TrackOptions};
use legsight_solver::{LegTriple, Pose, Robot};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let o = TrackOptions::default();
    let from = Pose::from_position(0.0, 0.0, 0.3);
    let to = Pose::from_position(-0.1, 0.1, 0.3);
    let legs = LegTriple::from_one_based([2, 3, 6]).unwrap();
    let servo = ServoPath::between_poses(&robot, legs, &from, &to, 5.0).unwrap();
    c.bench_function("track_servo_path_236", |b| {
        b.iter(|| track::track(black_box(&robot), &servo, &o).unwrap())
    });
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    let line = PoseLine::new(&robot, legs, from, to).unwrap();
    c.bench_function("track_pose_line_124", |b| {
        b.iter(|| track::track(black_box(&robot), &line, &o).unwrap())
    });
    let servo = ServoPath::between_poses(&robot, legs, &from, &to, 5.0).unwrap();
    c.bench_function("track_servo_path_124_two_folds", |b| {
        b.iter(|| track::track(black_box(&robot), &servo, &o).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
