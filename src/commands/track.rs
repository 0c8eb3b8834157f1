//! `legsight track`: the 8 hidden-robot assembly modes followed along a motion (docs/solver.md).

use crate::args::{Common, MotionArgs, PathArgs, parse_legs};
use crate::output::{complex, emit};
use anyhow::{Context, Result};
use legsight_solver::track::{self, CollisionKind, Destination, MotionPrediction, TrackOptions};
use num_complex::Complex64;
use serde::Serialize;
use std::fmt::Write as _;

/// Arguments of `track`.
#[derive(Debug, clap::Args)]
pub struct TrackArgs {
    /// Observed legs (exactly three), e.g. `1,2,4`.
    #[arg(long)]
    pub legs: String,
    #[command(flatten)]
    pub motion: MotionArgs,
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Serialize)]
struct BranchJson {
    start: [[f64; 2]; 3],
    end: Option<[[f64; 2]; 3]>,
    end_index: Option<usize>,
    start_real: bool,
    stayed_real: bool,
    end_real: bool,
    collision_s: Option<f64>,
    lost_s: Option<f64>,
}

#[derive(Serialize)]
struct CollisionJson {
    s: f64,
    branches: [usize; 2],
    kind: &'static str,
}

#[derive(Serialize)]
struct TrackJson {
    legs: [usize; 3],
    path: String,
    branches: Vec<BranchJson>,
    start_branch: usize,
    start_branch_end_position: Option<[f64; 3]>,
    start_branch_end_quaternion: Option<[f64; 4]>,
    reaches_goal: bool,
    destination: &'static str,
    start_branch_collision_s: Option<f64>,
    start_branch_collision_time: Option<f64>,
    collisions: Vec<CollisionJson>,
    agrees_with_end_solve: bool,
    steps: usize,
    rejected_steps: usize,
}

fn c3(t: &[Complex64; 3]) -> [[f64; 2]; 3] {
    t.map(|v| [v.re, v.im])
}

fn kind_name(k: CollisionKind) -> &'static str {
    match k {
        CollisionKind::RealToComplex => "real_to_complex",
        CollisionKind::ComplexToReal => "complex_to_real",
        CollisionKind::Crossing => "crossing",
    }
}

fn document(p: &MotionPrediction, path: &str) -> TrackJson {
    let tr = &p.track;
    TrackJson {
        legs: tr.legs.one_based(),
        path: path.to_string(),
        branches: tr
            .branches
            .iter()
            .map(|b| BranchJson {
                start: c3(&b.start),
                end: b.end.as_ref().map(c3),
                end_index: b.end_index,
                start_real: b.start_real,
                stayed_real: b.stayed_real,
                end_real: b.end_real,
                collision_s: b.collision_s,
                lost_s: b.lost_s,
            })
            .collect(),
        start_branch: p.start_branch,
        start_branch_end_position: p.end_pose.map(|q| q.position_array()),
        start_branch_end_quaternion: p.end_pose.map(|q| q.canonical_quaternion()),
        reaches_goal: p.reaches_goal,
        destination: match p.destination {
            Destination::Goal => "goal",
            Destination::OtherAssemblyMode { .. } => "other_assembly_mode",
            Destination::Singularity { .. } => "singularity",
        },
        start_branch_collision_s: tr.branches[p.start_branch].collision_s,
        start_branch_collision_time: p.collision_time,
        collisions: tr
            .collisions
            .iter()
            .map(|c| CollisionJson {
                s: c.s,
                branches: c.branches,
                kind: kind_name(c.kind),
            })
            .collect(),
        agrees_with_end_solve: tr.agrees_with_end_solve(),
        steps: tr.steps,
        rejected_steps: tr.rejected_steps,
    }
}

/// Runs `track`.
pub fn run(a: &TrackArgs) -> Result<()> {
    let robot = a.common.robot()?;
    let set = parse_legs(&a.legs)?;
    let legs = set.as_triple().with_context(|| {
        format!(
            "track needs exactly 3 legs (a hidden 3-UPS robot), got {}",
            set.len()
        )
    })?;
    let (from, to) = a.motion.poses()?;
    let kind = a.path.kind()?;
    let p = track::predict_motion(&robot, legs, &from, &to, kind, &TrackOptions::default())?;
    let doc = document(&p, &a.path.path);
    if a.common.json {
        return emit(&serde_json::to_string_pretty(&doc)?);
    }
    let mut o = String::new();
    let tr = &p.track;
    writeln!(
        o,
        "legs {} along the {} path: {} steps ({} shortened), {} collision(s), end solve {}",
        tr.legs,
        a.path.path,
        tr.steps,
        tr.rejected_steps,
        tr.collisions.len(),
        if doc.agrees_with_end_solve {
            "agrees"
        } else {
            "DISAGREES"
        }
    )?;
    writeln!(
        o,
        "{:>2}  {:<34} {:<34} {:>4} {:<6} {:<12}",
        "#", "t start (m)", "t end (m)", "end", "real", "collision s"
    )?;
    for (i, b) in tr.branches.iter().enumerate() {
        let fmt = |t: &[Complex64; 3]| {
            t.iter()
                .map(|v| complex(v.re, v.im).trim().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        writeln!(
            o,
            "{:>2}{} {:<34} {:<34} {:>4} {:<6} {:<12}",
            i + 1,
            if i == p.start_branch { "*" } else { " " },
            fmt(&b.start),
            b.end.as_ref().map(fmt).unwrap_or_else(|| "lost".into()),
            b.end_index
                .map(|e| (e + 1).to_string())
                .unwrap_or("-".into()),
            if b.stayed_real {
                "stayed"
            } else if b.end_real {
                "end"
            } else {
                "no"
            },
            b.collision_s
                .map(|s| format!("{s:.6}"))
                .unwrap_or("-".into())
        )?;
    }
    match p.destination {
        Destination::Goal => writeln!(o, "* the start pose's branch reaches the desired pose"),
        Destination::OtherAssemblyMode { pose, .. } => {
            writeln!(
                o,
                "* the start pose's branch ends in another assembly mode: {pose}"
            )
        }
        Destination::Singularity { s } => writeln!(
            o,
            "* the start pose's branch meets a Type 2 singularity at s = {s:.6}{}",
            p.collision_time
                .map(|t| format!(" (t = {:.4} s)", t))
                .unwrap_or_default()
        ),
    }?;
    emit(&o)
}
