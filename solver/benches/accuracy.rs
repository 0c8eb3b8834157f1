//! Accuracy (eq. 15) at one pose, and a 101x101 Fig. 4 accuracy map.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::map::{MapSpec, accuracy_map};
use legsight_solver::singularity::singularity_distance;
use legsight_solver::{LegSet, Pose, Robot, accuracy::accuracy};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let pose = Pose::from_position(0.0, -0.06, 0.4);
    let phi = 0.01f64.to_radians();
    for legs in ["1,2,5", "1,3,5", "1,2,3,4,5,6"] {
        let set = LegSet::parse(legs).unwrap();
        c.bench_function(&format!("accuracy_{}", legs.replace(',', "")), |b| {
            b.iter(|| accuracy(black_box(&robot), &set, black_box(&pose), phi).unwrap())
        });
    }
    let set = LegSet::parse("1,2,5").unwrap();
    c.bench_function("singularity_distance_125", |b| {
        b.iter(|| singularity_distance(black_box(&robot), &set, black_box(&pose)).unwrap())
    });
    let mut group = c.benchmark_group("map");
    group.sample_size(10);
    let spec = MapSpec::fig4(LegSet::parse("1,2,5").unwrap());
    group.bench_function("map_101x101_125", |b| {
        b.iter(|| accuracy_map(black_box(&robot), &spec, None).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
