//! `legsight select`: which legs to observe for a motion (the paper's Section IV.B).

use crate::args::{CameraArgs, Common, MotionArgs, PathArgs, parse_phi_deg};
use crate::commands::accuracy::CameraAccuracyJson;
use crate::output::emit;
use anyhow::{Context, Result};
use legsight_solver::select::{self, CameraSelect, SelectOptions, SetReport};
use legsight_solver::servo::SimOptions;
use serde::Serialize;
use std::fmt::Write as _;

/// Arguments of `select`.
#[derive(Debug, clap::Args)]
pub struct SelectArgs {
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Leg-set sizes to consider, e.g. `3,4,5,6`.
    #[arg(long, default_value = "3", allow_hyphen_values = true)]
    pub sizes: String,
    #[command(flatten)]
    pub path: PathArgs,
    /// Observation cone half angle (deg) for the accuracy at the goal.
    #[arg(long = "phi-deg", default_value_t = 0.01, allow_hyphen_values = true)]
    pub phi_deg: f64,
    /// Confirm every set by a 10 s simulation at 1 kHz (base joint map, no noise, leg range
    /// reported but not stopping the run).
    #[arg(long)]
    pub simulate: bool,
    #[command(flatten)]
    pub camera: CameraArgs,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Serialize)]
struct SimulatedJson {
    verdict: &'static str,
    converged_to_goal: bool,
    final_position_error_m: f64,
    final_orientation_error_rad: f64,
    agrees_with_feasibility: bool,
}

#[derive(Serialize)]
struct SetJson {
    legs: Vec<usize>,
    feasible: bool,
    reason: Option<String>,
    goal_max_position_error_m: Option<f64>,
    goal_max_orientation_error_rad: Option<f64>,
    min_singularity_distance: f64,
    within_leg_range: Option<bool>,
    simulated: Option<SimulatedJson>,
    n_real_start: usize,
    n_real_goal: usize,
    /// Where the start pose's branch ends (`[x, y, z, qw, qx, qy, qz]`), null if not real.
    start_branch_end_pose: Option<[f64; 7]>,
    /// Through a camera: the camera keys of `accuracy` at the goal.
    #[serde(flatten)]
    camera: Option<CameraAccuracyJson>,
    /// Through a camera: the first place along the path where an observed leg is lost.
    #[serde(skip_serializing_if = "Option::is_none")]
    lost_leg: Option<Option<LostJson>>,
}

#[derive(Serialize)]
struct LostJson {
    leg: usize,
    s: f64,
    pose: [f64; 7],
}

#[derive(Serialize)]
struct SelectJson {
    from: [f64; 7],
    to: [f64; 7],
    path: String,
    sets: Vec<SetJson>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn set_json(r: &SetReport, points: usize) -> SetJson {
    let errors = r.ranking_errors();
    let cam = r.camera.as_ref();
    SetJson {
        legs: r.legs.one_based(),
        feasible: r.feasible,
        reason: r.reason.clone(),
        goal_max_position_error_m: errors.and_then(|e| finite(e.0)),
        goal_max_orientation_error_rad: errors.and_then(|e| finite(e.1)),
        min_singularity_distance: r.min_singularity_distance,
        within_leg_range: r.within_leg_range,
        simulated: r.simulated.as_ref().map(|s| SimulatedJson {
            verdict: s.verdict.name(),
            converged_to_goal: s.converged_to_goal,
            final_position_error_m: s.final_position_error,
            final_orientation_error_rad: s.final_orientation_error,
            agrees_with_feasibility: s.agrees,
        }),
        n_real_start: r.n_real.0,
        n_real_goal: r.n_real.1,
        start_branch_end_pose: r.end_pose.as_ref().map(pose7),
        camera: cam
            .and_then(|c| c.goal.as_ref())
            .map(|a| CameraAccuracyJson::of(a, points)),
        lost_leg: cam.map(|c| {
            c.lost.as_ref().map(|l| LostJson {
                leg: l.leg + 1,
                s: l.s,
                pose: pose7(&l.pose),
            })
        }),
    }
}

fn pose7(p: &legsight_solver::Pose) -> [f64; 7] {
    let x = p.position_array();
    let q = p.canonical_quaternion();
    [x[0], x[1], x[2], q[0], q[1], q[2], q[3]]
}

/// The human-readable selection table, best first.
pub fn table(reports: &[SetReport]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<14} {:<8} {:>12} {:>12} {:>10} {:>6}  reason / simulation",
        "legs", "feasible", "pos err (mm)", "rot err (deg)", "min sing.", "range"
    );
    for r in reports {
        let (pe, oe) = match r.ranking_errors() {
            Some((p, o)) if p.is_finite() => {
                (format!("{:.4}", p * 1e3), format!("{:.5}", o.to_degrees()))
            }
            _ => ("inf".into(), "inf".into()),
        };
        let range = match r.within_leg_range {
            Some(true) => "ok",
            Some(false) => "out",
            None => "-",
        };
        let mut note = r.reason.clone().unwrap_or_default();
        if let Some(s) = &r.simulated {
            if !note.is_empty() {
                note.push_str("; ");
            }
            let _ = write!(
                note,
                "simulated: {} ({:.2e} m){}",
                s.verdict.name(),
                s.final_position_error,
                if s.agrees { "" } else { " DISAGREES" }
            );
        }
        let _ = writeln!(
            o,
            "{:<14} {:<8} {:>12} {:>12} {:>10.3e} {:>6}  {}",
            r.legs.to_string(),
            if r.feasible { "yes" } else { "no" },
            pe,
            oe,
            r.min_singularity_distance,
            range,
            note
        );
    }
    o
}

/// Parses `--sizes`.
fn parse_sizes(text: &str) -> Result<Vec<usize>> {
    let mut sizes = Vec::new();
    for part in text.split(',') {
        let k: usize = part.trim().parse().with_context(|| {
            format!(
                "'{}' is not a leg-set size in --sizes '{text}'",
                part.trim()
            )
        })?;
        if !(3..=6).contains(&k) {
            anyhow::bail!("leg-set sizes must be 3 to 6, got {k}");
        }
        if !sizes.contains(&k) {
            sizes.push(k);
        }
    }
    Ok(sizes)
}

/// Runs `select`.
pub fn run(a: &SelectArgs) -> Result<()> {
    let robot = a.common.robot()?;
    let (from, to) = a.motion.poses()?;
    let options = SelectOptions {
        sizes: parse_sizes(&a.sizes)?,
        path: a.path.kind()?,
        phi: parse_phi_deg(a.phi_deg)?,
        simulate: a.simulate.then(|| SimOptions {
            lambda: a.path.lambda,
            ignore_leg_range: true,
            ..SimOptions::default()
        }),
    };
    let camera = a
        .camera
        .model(&a.common)?
        .map(|(camera, model)| CameraSelect { camera, model });
    let reports = select::select_with_camera(&robot, &from, &to, &options, camera.as_ref())?;
    let points = camera.as_ref().map_or(0, |c| c.model.noise().points);
    if a.common.json {
        let doc = SelectJson {
            from: pose7(&from),
            to: pose7(&to),
            path: a.path.path.clone(),
            sets: reports.iter().map(|r| set_json(r, points)).collect(),
        };
        emit(&serde_json::to_string_pretty(&doc)?)
    } else {
        let n = reports.iter().filter(|r| r.feasible).count();
        let through = camera.as_ref().map_or(String::new(), |c| {
            format!(
                ", errors through the camera ({}-sigma, {} px)",
                c.model.k_sigma(),
                c.model.noise().sigma_px
            )
        });
        emit(&format!(
            "leg sets for the motion {from} -> {to} along the {} path: {n} of {} feasible{through}\n{}",
            a.path.path,
            reports.len(),
            table(&reports)
        ))
    }
}
