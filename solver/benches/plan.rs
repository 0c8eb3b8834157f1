//! One plan: the Section V motion 1 as a 2 s trajectory, 20 triples, 200 samples.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::plan::{self, PlanOptions};
use legsight_solver::trajectory::Trajectory;
use legsight_solver::{Pose, Robot};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let tr = Trajectory::new(
        &robot,
        &Pose::from_position(0.0, 0.0, 0.3),
        &[],
        &Pose::from_position(-0.1, 0.1, 0.3),
        2.0,
    )
    .unwrap();
    let o = PlanOptions::default();
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    g.bench_function("motion_1_20_triples_200_samples", |b| {
        b.iter(|| plan::plan(black_box(&robot), &tr, &o).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
