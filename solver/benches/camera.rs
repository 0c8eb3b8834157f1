//! The camera: project and rebuild one leg (target <= 200 ns), a scene, visibility
//! and covariance per leg, a noisy measurement.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::camera::{Camera, EdgeNoise, LegProjection, NoiseMode, measure_fits};
use legsight_solver::{Pose, Robot, kinematics};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let pose = Pose::from_position(-0.1, 0.1, 0.3);
    let state = kinematics::inverse(&robot, &pose).unwrap();
    let leg = 1;
    let noise = EdgeNoise::default();

    // One leg: its limb planes and pixel lines from the base-frame geometry, then the
    // direction rebuilt from the two pixel lines.
    c.bench_function("camera_project_rebuild_leg", |b| {
        b.iter(|| {
            let cam = black_box(&camera);
            let a = cam.pose().point_to_camera(&robot.base_point(leg));
            let u = cam
                .pose()
                .vector_to_camera(&black_box(&state).directions[leg]);
            let p = LegProjection::new(leg, a, u, state.lengths[leg], cam.leg_radius(leg)).unwrap();
            let k = cam.intrinsics();
            let l1 = k.pixel_line(&p.normals[0]).unwrap().to_array();
            let l2 = k.pixel_line(&p.normals[1]).unwrap().to_array();
            cam.rebuild(&robot, leg, black_box(&[l1, l2]))
                .unwrap()
                .direction
        })
    });
    c.bench_function("camera_scene", |b| {
        b.iter(|| {
            camera
                .scene_from_state(&robot, black_box(&state))
                .unwrap()
                .projections()[0]
                .distance
        })
    });
    let scene = camera.scene(&robot, &pose).unwrap();
    c.bench_function("camera_visibility_leg", |b| {
        b.iter(|| black_box(&scene).visibility(black_box(leg)).observable)
    });
    c.bench_function("camera_stats_3_legs", |b| {
        b.iter(|| {
            let scene = camera.scene_from_state(&robot, black_box(&state)).unwrap();
            [0, 1, 4].map(|l| scene.stats(l, &noise).covariance.unwrap()[(0, 0)])
        })
    });
    c.bench_function("camera_observe_6_legs", |b| {
        b.iter(|| black_box(&scene).observe(&noise).len())
    });
    let fits = scene.limb_fits(leg, &noise).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for (name, mode) in [
        ("camera_measure_edge_points", NoiseMode::EdgePoints),
        ("camera_measure_linearised", NoiseMode::Linearised),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| {
                let lines = measure_fits(black_box(&fits), &noise, mode, &mut rng);
                camera
                    .rebuild(&robot, leg, &[lines[0].to_array(), lines[1].to_array()])
                    .unwrap()
                    .direction
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
