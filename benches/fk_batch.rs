//! `legsight fk --batch` end-to-end throughput: a JSON-lines file of 10,000 DeltaLab problems
//! (random workspace poses, random triples; half given by pose, half by observed directions)
//! run through the built binary, on all cores (rayon) and on one (`RAYON_NUM_THREADS=1`).
//! Criterion reports the throughput in lines (elements) per second.
//!
//! `in_process_100000`: the same solves without the process and the JSON, the baseline of the
//! Python `fk_batch` (python/benches/fk_batch.py draws the same 100,000 instances): observed
//! directions of random workspace poses, the triples in turn, solved on all cores (rayon) into
//! a vector of results.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use legsight_solver::{LegSet, LegTriple, Pose, Robot, hidden, kinematics};
use legsight_testkit::Lcg;
use nalgebra::{UnitQuaternion, Vector3};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

const LINES: usize = 10_000;
const BIN: &str = env!("CARGO_BIN_EXE_legsight");

/// Instances of the in-process benchmark (and of python/benches/fk_batch.py).
const IN_PROCESS: usize = 100_000;

/// The poses of the benchmarks: random workspace poses from a 64-bit LCG (six numbers
/// a pose: x, y, z, roll, pitch, yaw).
fn poses(count: usize) -> Vec<Pose> {
    let mut g = Lcg(0x0123_4567_89ab_cdef);
    let mut next = move || g.next_f64();
    let d = std::f64::consts::PI / 180.0;
    (0..count)
        .map(|_| {
            let position =
                Vector3::new(0.2 * next() - 0.1, 0.2 * next() - 0.1, 0.25 + 0.2 * next());
            let q = UnitQuaternion::from_euler_angles(
                40.0 * d * (next() - 0.5),
                40.0 * d * (next() - 0.5),
                60.0 * d * (next() - 0.5),
            );
            Pose::new(position, q)
        })
        .collect()
}

/// The observed directions of the in-process instances: pose `n`, triple `n mod 20`.
fn direction_instances(count: usize) -> Vec<(LegTriple, [Vector3<f64>; 3])> {
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    poses(count)
        .iter()
        .enumerate()
        .map(|(n, pose)| {
            let legs = triples[n % triples.len()].as_triple().unwrap();
            let u = kinematics::inverse(&robot, pose).unwrap().directions;
            (legs, legs.0.map(|l| u[l]))
        })
        .collect()
}

fn write_batch(path: &Path) {
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    for (n, pose) in poses(LINES).into_iter().enumerate() {
        let legs = triples[n % triples.len()].one_based();
        let line = if n % 2 == 0 {
            serde_json::json!({
                "id": n,
                "legs": legs,
                "pose": {"position": pose.position_array(), "quaternion": pose.canonical_quaternion()},
            })
        } else {
            let u = kinematics::inverse(&robot, &pose).unwrap().directions;
            let dirs: Vec<[f64; 3]> = legs
                .iter()
                .map(|&l| [u[l - 1].x, u[l - 1].y, u[l - 1].z])
                .collect();
            serde_json::json!({"id": n, "legs": legs, "directions": dirs})
        };
        writeln!(out, "{line}").unwrap();
    }
    out.flush().unwrap();
}

fn run_batch(path: &Path, threads: Option<usize>) -> usize {
    let mut cmd = Command::new(BIN);
    cmd.args(["fk", "--batch"]).arg(path).stdin(Stdio::null());
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t.to_string());
    }
    let out = cmd.output().expect("cannot run legsight");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = out.stdout.iter().filter(|&&b| b == b'\n').count();
    assert_eq!(lines, LINES, "one output line per input line");
    lines
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("batch.jsonl");
    write_batch(&path);
    // Every line must be solved (no error lines): checked once, outside the timing.
    let out = Command::new(BIN)
        .args(["fk", "--batch"])
        .arg(&path)
        .output()
        .unwrap();
    let errors = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.contains("\"error\""))
        .count();
    assert_eq!(errors, 0, "batch lines failed");

    let mut g = c.benchmark_group("fk_batch_10000_lines");
    g.throughput(Throughput::Elements(LINES as u64));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(10));
    g.bench_function("all_cores", |b| b.iter(|| run_batch(&path, None)));
    g.bench_function("one_thread", |b| b.iter(|| run_batch(&path, Some(1))));
    g.finish();

    let robot = Robot::deltalab();
    let instances = direction_instances(IN_PROCESS);
    let mut g = c.benchmark_group("fk_batch_in_process_100000");
    g.throughput(Throughput::Elements(IN_PROCESS as u64));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(10));
    g.bench_function("all_cores", |b| {
        b.iter(|| {
            let solved: Vec<_> = instances
                .par_iter()
                .map(|(legs, d)| hidden::solve(&robot, *legs, d).unwrap())
                .collect();
            solved
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
