//! Hidden forward model: one solve (8 roots, back-substitution, polishing, poses).

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::{LegTriple, Pose, Robot, hidden, kinematics};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    let pose = Pose::from_position(-0.1, 0.1, 0.3);
    let u = kinematics::inverse(&robot, &pose).unwrap().directions;
    let dirs = legs.0.map(|i| u[i]);
    c.bench_function("hidden_fk_solve_deltalab_124", |b| {
        b.iter(|| hidden::solve(black_box(&robot), legs, black_box(&dirs)).unwrap())
    });
    let pose2 = Pose::try_from_parts([0.03, -0.04, 0.38], [0.99, 0.05, -0.08, 0.1]).unwrap();
    let legs2 = LegTriple::from_one_based([1, 3, 5]).unwrap();
    let u2 = kinematics::inverse(&robot, &pose2).unwrap().directions;
    let dirs2 = legs2.0.map(|i| u2[i]);
    c.bench_function("hidden_fk_solve_deltalab_135_tilted", |b| {
        b.iter(|| hidden::solve(black_box(&robot), legs2, black_box(&dirs2)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
