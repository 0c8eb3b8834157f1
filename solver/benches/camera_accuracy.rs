//! Accuracy through the camera at one pose (3 and 6 legs), and a 101x101 camera map of Fig. 4
//! (rayon over the machine's cores).

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::camera::Camera;
use legsight_solver::camera::accuracy::{CameraErrorModel, camera_accuracy};
use legsight_solver::camera::map::{CameraMapSpec, camera_map};
use legsight_solver::{LegSet, Pose, Robot};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let model = CameraErrorModel::default();
    let pose = Pose::from_position(0.0, -0.06, 0.4);
    for legs in ["1,2,5", "1,2,3,4,5,6"] {
        let set = LegSet::parse(legs).unwrap();
        c.bench_function(&format!("camera_accuracy_{}", legs.replace(',', "")), |b| {
            b.iter(|| {
                camera_accuracy(black_box(&robot), &camera, &set, black_box(&pose), &model).unwrap()
            })
        });
    }
    let mut group = c.benchmark_group("camera_map");
    group.sample_size(10);
    let spec = CameraMapSpec::fig4(LegSet::parse("1,2,5").unwrap());
    group.bench_function("camera_map_101x101_125", |b| {
        b.iter(|| camera_map(black_box(&robot), &camera, &spec, None).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
