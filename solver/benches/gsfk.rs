//! GS platform forward geometry: all 40 assembly modes by parameter homotopy, with and without
//! Krawczyk certificates (issue 18); the local Newton FK from a nearby pose for comparison.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::gs::{self, GsOptions, GsPlatform};
use legsight_solver::kinematics::{self, LocalFkOptions};
use legsight_solver::{Pose, Robot};
use nalgebra::{UnitQuaternion, Vector3};
use std::hint::black_box;

/// A general (non-planar, non-symmetric) platform and a pose above it.
fn general() -> (GsPlatform, Pose) {
    let base = [
        [0.28, 0.03, 0.01],
        [0.12, 0.25, -0.02],
        [-0.16, 0.22, 0.02],
        [-0.27, -0.05, 0.0],
        [-0.06, -0.26, -0.01],
        [0.19, -0.17, 0.03],
    ];
    let platform = [
        [0.15, 0.09, 0.0],
        [0.02, 0.18, 0.01],
        [-0.12, 0.13, -0.01],
        [-0.17, -0.03, 0.02],
        [-0.02, -0.16, 0.0],
        [0.14, -0.1, -0.02],
    ];
    let p = GsPlatform::new(base.map(Vector3::from), platform.map(Vector3::from)).unwrap();
    let pose = Pose::new(
        Vector3::new(0.03, -0.02, 0.36),
        UnitQuaternion::from_euler_angles(0.1, -0.15, 0.3),
    );
    (p, pose)
}

fn bench(c: &mut Criterion) {
    let (dp, dl) = (GsPlatform::dietmaier(), gs::DIETMAIER_LENGTHS);
    let fk = gs::solve(&dp, &dl, &GsOptions::certified()).unwrap();
    assert_eq!(fk.complete, Some(true));
    c.bench_function("gsfk_dietmaier_certified", |b| {
        b.iter(|| {
            let fk = gs::solve(black_box(&dp), black_box(&dl), &GsOptions::certified()).unwrap();
            assert_eq!(fk.complete, Some(true));
            fk
        })
    });
    c.bench_function("gsfk_dietmaier_uncertified", |b| {
        b.iter(|| gs::solve(black_box(&dp), black_box(&dl), &GsOptions::default()).unwrap())
    });
    let (gp, pose) = general();
    let gl = gp.lengths(&pose);
    let fk = gs::solve(&gp, &gl, &GsOptions::certified()).unwrap();
    assert_eq!(fk.complete, Some(true));
    c.bench_function("gsfk_general_certified", |b| {
        b.iter(|| {
            let fk = gs::solve(black_box(&gp), black_box(&gl), &GsOptions::certified()).unwrap();
            assert_eq!(fk.complete, Some(true));
            fk
        })
    });
    c.bench_function("gsfk_general_uncertified", |b| {
        b.iter(|| gs::solve(black_box(&gp), black_box(&gl), &GsOptions::default()).unwrap())
    });
    // The local Newton FK (one solution from a guess), as the simulator uses it.
    let robot = Robot::deltalab();
    let target = Pose::try_from_parts([0.02, -0.03, 0.35], [0.99, 0.05, -0.03, 0.1]).unwrap();
    let lengths = kinematics::inverse(&robot, &target).unwrap().lengths;
    let guess = Pose::from_position(0.0, 0.0, 0.34);
    c.bench_function("forward_local_deltalab", |b| {
        b.iter(|| {
            kinematics::forward_local(
                black_box(&robot),
                black_box(&lengths),
                &guess,
                &LocalFkOptions::default(),
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
