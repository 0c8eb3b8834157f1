//! One 10 s servo simulation at 1 kHz with three observed legs: exact measurements, and the
//! directions rebuilt from the noisy limbs of the DeltaLab camera (0.1 px on 50 edge points per
//! limb; edge points fitted, or the linearised sampler).

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::camera::{Camera, EdgeNoise, NoiseMode};
use legsight_solver::servo::{self, CameraNoise, SimOptions};
use legsight_solver::{LegSet, Pose, Robot};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let legs = LegSet::parse("2,3,6").unwrap();
    let from = Pose::from_position(0.0, 0.0, 0.3);
    let to = Pose::from_position(-0.1, 0.1, 0.3);
    let o = SimOptions {
        ignore_leg_range: true,
        ..Default::default()
    };
    let mut g = c.benchmark_group("servo");
    g.sample_size(20);
    g.bench_function("simulate_10s_1khz_legs_236", |b| {
        b.iter(|| servo::simulate(black_box(&robot), &legs, &from, &to, &o).unwrap())
    });
    let quiet = SimOptions {
        record_every: 0,
        ..o
    };
    g.bench_function("simulate_10s_1khz_legs_236_unrecorded", |b| {
        b.iter(|| servo::simulate(black_box(&robot), &legs, &from, &to, &quiet).unwrap())
    });
    let camera = Camera::deltalab();
    for (name, mode) in [
        ("simulate_10s_1khz_legs_236_camera", NoiseMode::EdgePoints),
        (
            "simulate_10s_1khz_legs_236_camera_linearised",
            NoiseMode::Linearised,
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sensor =
                    CameraNoise::new(&camera, &robot, EdgeNoise::default(), 1).with_mode(mode);
                servo::simulate_with(black_box(&robot), &legs, &from, &to, &o, &mut sensor).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
