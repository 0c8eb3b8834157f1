//! One leg-set selection (20 triples, no simulation) for the paper's first Section V motion.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::{Pose, Robot, select};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let from = Pose::from_position(0.0, 0.0, 0.3);
    let to = Pose::from_position(-0.1, 0.1, 0.3);
    let options = select::SelectOptions::default();
    c.bench_function("select_20_triples_servo_motion1", |b| {
        b.iter(|| select::select(black_box(&robot), &from, &to, &options).unwrap())
    });
    let to2 = Pose::from_position(0.0, -0.06, 0.4);
    c.bench_function("select_20_triples_servo_motion2", |b| {
        b.iter(|| select::select(black_box(&robot), &from, &to2, &options).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
