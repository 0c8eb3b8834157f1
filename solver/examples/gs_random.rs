//! Solves the GS forward geometry for seeded random general platforms (lengths from a random
//! pose) and reports how often the pose was found and the set proved complete, and the time per
//! solve (the figures of docs/gs.md).
//!
//! `cargo run --release -p legsight-solver --example gs_random -- [N] [--uncertified] [--seed S] [--verbose]`

use legsight_solver::Pose;
use legsight_solver::gs::{self, GsOptions, GsPlatform};
use legsight_testkit::Lcg;
use nalgebra::{UnitQuaternion, Vector3};

/// A point of the disc of radius `r` (uniform), `|z| <= h / 2`.
fn disc(rng: &mut Lcg, r: f64, h: f64) -> Vector3<f64> {
    let rho = r * rng.next_f64().sqrt();
    let t = std::f64::consts::TAU * rng.next_f64();
    Vector3::new(rho * t.cos(), rho * t.sin(), h * (rng.next_f64() - 0.5))
}

/// Base points in a disc of radius 0.3 (`|z| <= 0.03`), platform points in one of radius 0.2
/// (`|z| <= 0.02`); a pose with `|x|, |y| <= 0.1`, `z` in `[0.2, 0.5]`, a rotation of at most
/// 0.8 rad about a random axis.
fn instance(rng: &mut Lcg) -> (GsPlatform, Pose) {
    loop {
        let base: [Vector3<f64>; 6] = core::array::from_fn(|_| disc(rng, 0.3, 0.06));
        let platform: [Vector3<f64>; 6] = core::array::from_fn(|_| disc(rng, 0.2, 0.04));
        let Ok(p) = GsPlatform::new(base, platform) else {
            continue;
        };
        let zc = 2.0 * rng.next_f64() - 1.0;
        let phi = std::f64::consts::TAU * rng.next_f64();
        let rxy = (1.0 - zc * zc).max(0.0).sqrt();
        let axis = Vector3::new(rxy * phi.cos(), rxy * phi.sin(), zc);
        let q = UnitQuaternion::from_scaled_axis(axis * (0.8 * rng.next_f64()));
        let pos = Vector3::new(
            0.2 * rng.next_f64() - 0.1,
            0.2 * rng.next_f64() - 0.1,
            0.2 + 0.3 * rng.next_f64(),
        );
        return (p, Pose::new(pos, q));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(1000);
    let certify = !args.iter().any(|a| a == "--uncertified");
    let seed = args
        .iter()
        .position(|a| a == "--seed")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(2025u64);
    let opts = GsOptions {
        certify,
        ..GsOptions::default()
    };
    let mut rng = Lcg(seed);
    let instances: Vec<(GsPlatform, Pose)> = (0..n).map(|_| instance(&mut rng)).collect();
    let (mut complete, mut found, mut forty, mut retried) = (0, 0, 0, 0);
    let t = std::time::Instant::now();
    let verbose = args.iter().any(|a| a == "--verbose");
    for (i, (p, pose)) in instances.iter().enumerate() {
        let fk = gs::solve_at_pose(p, pose, &opts).expect("valid instance");
        let hit = fk
            .nearest_to(pose, p.scale())
            .is_some_and(|(_, d)| d < 1e-9 * p.scale());
        if verbose && (!hit || fk.complete != Some(true)) {
            println!(
                "instance {i}: pose found {hit}, {} solutions, complete {:?}, runs {}, failed paths {}, at infinity {}",
                fk.solutions.len(),
                fk.complete,
                fk.attempts,
                fk.failed_paths,
                fk.at_infinity
            );
        }
        complete += usize::from(fk.complete == Some(true));
        found += usize::from(hit);
        forty += usize::from(fk.solutions.len() == gs::ROOT_COUNT);
        retried += usize::from(fk.attempts > 1);
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{n} random platforms ({}): pose found {found}, 40 solutions {forty}, proved complete {complete} ({:.1} %), \
         more than one tracking run {retried}; {:.2} ms per solve (wall clock)",
        if certify { "certified" } else { "uncertified" },
        100.0 * complete as f64 / n as f64,
        1e3 * dt / n as f64
    );
}
