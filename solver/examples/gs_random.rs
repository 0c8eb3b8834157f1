//! Solves the GS forward geometry for seeded random general platforms (lengths from a random
//! pose) and reports how often the pose was found and the set proved complete, and the time per
//! solve (the figures of docs/gs.md).
//!
//! `cargo run --release -p legsight-solver --example gs_random -- [N] [--uncertified] [--seed S] [--verbose]`

use legsight_solver::Pose;
use legsight_solver::gs::{self, GsOptions, GsPlatform};
use nalgebra::{UnitQuaternion, Vector3};

/// A 64-bit LCG (high bits), as the integration tests use.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }

    /// A point of the disc of radius `r` (uniform), `|z| <= h / 2`.
    fn disc(&mut self, r: f64, h: f64) -> Vector3<f64> {
        let rho = r * self.next().sqrt();
        let t = std::f64::consts::TAU * self.next();
        Vector3::new(rho * t.cos(), rho * t.sin(), h * (self.next() - 0.5))
    }
}

/// Base points in a disc of radius 0.3 (`|z| <= 0.03`), platform points in one of radius 0.2
/// (`|z| <= 0.02`); a pose with `|x|, |y| <= 0.1`, `z` in `[0.2, 0.5]`, a rotation of at most
/// 0.8 rad about a random axis.
fn instance(rng: &mut Lcg) -> (GsPlatform, Pose) {
    loop {
        let base: [Vector3<f64>; 6] = core::array::from_fn(|_| rng.disc(0.3, 0.06));
        let platform: [Vector3<f64>; 6] = core::array::from_fn(|_| rng.disc(0.2, 0.04));
        let Ok(p) = GsPlatform::new(base, platform) else {
            continue;
        };
        let zc = 2.0 * rng.next() - 1.0;
        let phi = std::f64::consts::TAU * rng.next();
        let rxy = (1.0 - zc * zc).max(0.0).sqrt();
        let axis = Vector3::new(rxy * phi.cos(), rxy * phi.sin(), zc);
        let q = UnitQuaternion::from_scaled_axis(axis * (0.8 * rng.next()));
        let pos = Vector3::new(
            0.2 * rng.next() - 0.1,
            0.2 * rng.next() - 0.1,
            0.2 + 0.3 * rng.next(),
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
    if let Some(k) = std::env::var("GS_DUMP")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        let (p, pose) = &instances[k];
        for seed in 0..4u64 {
            let o = GsOptions {
                seed: opts.seed + seed,
                ..opts
            };
            let fk = gs::solve_at_pose(p, pose, &o).unwrap();
            println!(
                "seed+{seed}: n {} complete {:?} runs {} failed {} nearest {:?}",
                fk.solutions.len(),
                fk.complete,
                fk.attempts,
                fk.failed_paths,
                fk.nearest_to(pose, p.scale())
            );
            if seed == 0 {
                for s in &fk.solutions {
                    if s.certified != Some(true) {
                        println!(
                            "   uncertified: real {} pos {:?} res {:.1e} pivot {:.1e}",
                            s.real,
                            s.position_complex
                                .map(|p| p.map(|z| (z.re as f32, z.im as f32))),
                            s.residual,
                            s.pivot_ratio
                        );
                    }
                    if s.real {
                        println!(
                            "   {} cert {:?} pivot {:.1e}",
                            s.pose.unwrap(),
                            s.certified,
                            s.pivot_ratio
                        );
                    }
                }
                println!("   given {pose}");
            }
        }
        return;
    }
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
