//! `legsight simulate`: the visual servo of the real robot, JSON/summary, CSV time
//! series and Figs. 5-7 style PNGs.

use crate::args::{Common, check_output_path, parse_legs, parse_pose};
use crate::atomic_file::write_atomic;
use crate::output::emit;
use crate::plot::servo::{figure_paths, write_figures};
use anyhow::{Context, Result};
use legsight_solver::servo::{self, JointMap, SimOptions, Simulation, Verdict};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Arguments of `simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Observed legs (3 to 6), e.g. `1,2,4`.
    #[arg(long)]
    pub legs: String,
    /// Start pose `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// Desired pose.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// Controller gain lambda (1/s).
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub lambda: f64,
    /// Control period and integration step (s).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub dt: f64,
    /// Simulated duration (s).
    #[arg(long = "t-end", default_value_t = 10.0, allow_hyphen_values = true)]
    pub t_end: f64,
    /// Half-angle of the leg-direction noise cone (degrees).
    #[arg(long = "noise-deg", default_value_t = 0.0, allow_hyphen_values = true)]
    pub noise_deg: f64,
    /// Seed of the noise generator.
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    pub seed: u64,
    /// Joint-rate map: `base` (eq. 5, consistent) or `centre` (eq. 4).
    #[arg(long = "joint-map", default_value = "base")]
    pub joint_map: String,
    /// Keep going when a leg leaves the robot's leg range (the exit is still reported).
    #[arg(long = "ignore-leg-range")]
    pub ignore_leg_range: bool,
    /// Write the time series as CSV.
    #[arg(long)]
    pub csv: Option<String>,
    /// Write Fig. 5 (leg errors) to F and Figs. 6-7 to F-trajectory.EXT and F-pose-error.EXT.
    #[arg(long)]
    pub png: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Serialize)]
struct ExitJson {
    t: f64,
    leg: usize,
    length_m: f64,
}

#[derive(Serialize)]
struct SimJson {
    legs: Vec<usize>,
    joint_map: &'static str,
    verdict: &'static str,
    verdict_detail: Option<String>,
    final_position: [f64; 3],
    final_quaternion: [f64; 4],
    final_leg_errors: [f64; 6],
    final_position_error_m: f64,
    final_orientation_error_rad: f64,
    t_final: f64,
    steps: usize,
    leg_range_exit: Option<ExitJson>,
    min_rcond: f64,
    figures: Vec<String>,
}

/// Writes the time series atomically (temporary file beside `path`, renamed on success).
pub fn write_csv(sim: &Simulation, path: &Path) -> Result<()> {
    write_atomic(path, |w| -> Result<()> { Ok(sim.write_csv(w)?) })
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Runs `simulate`.
pub fn run(a: &SimulateArgs) -> Result<()> {
    let robot = a.common.robot()?;
    let legs = parse_legs(&a.legs)?;
    let from = parse_pose(&a.from).context("--from")?;
    let to = parse_pose(&a.to).context("--to")?;
    let joint_map: JointMap = a.joint_map.parse()?;
    if !a.noise_deg.is_finite() {
        anyhow::bail!("--noise-deg must be finite, got {}", a.noise_deg);
    }
    if let Some(csv) = &a.csv {
        check_output_path("--csv", csv, &[])?;
    }
    if let Some(png) = &a.png {
        if Path::new(png).is_dir() {
            anyhow::bail!("--png {png} is a directory, not a file");
        }
        for f in figure_paths(Path::new(png)) {
            check_output_path("--png", &f.display().to_string(), &["png", "svg"])?;
        }
    }
    let options = SimOptions {
        lambda: a.lambda,
        dt: a.dt,
        t_end: a.t_end,
        noise: a.noise_deg.to_radians(),
        seed: a.seed,
        joint_map,
        ignore_leg_range: a.ignore_leg_range,
        ..Default::default()
    };
    let sim = servo::simulate(&robot, &legs, &from, &to, &options)?;
    if let Some(csv) = &a.csv {
        write_csv(&sim, Path::new(csv))?;
    }
    let figures = match &a.png {
        Some(png) => write_figures(&sim, Path::new(png))
            .with_context(|| format!("cannot write figures {png}"))?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };
    let detail = match &sim.verdict {
        Verdict::Diverged { t, reason } => Some(format!("at t = {t:.4} s: {reason}")),
        Verdict::LeftLegRange => sim.leg_range_exit.map(|e| {
            format!(
                "leg {} reached {:.4} m at t = {:.4} s",
                e.leg, e.length, e.t
            )
        }),
        _ => None,
    };
    let end = sim.final_pose();
    let doc = SimJson {
        legs: legs.one_based(),
        joint_map: match joint_map {
            JointMap::Base => "base",
            JointMap::Centre => "centre",
        },
        verdict: sim.verdict.name(),
        verdict_detail: detail.clone(),
        final_position: end.position_array(),
        final_quaternion: end.canonical_quaternion(),
        final_leg_errors: sim.last.leg_errors,
        final_position_error_m: sim.last.position_error,
        final_orientation_error_rad: sim.last.orientation_error,
        t_final: sim.last.t,
        steps: sim.steps,
        leg_range_exit: sim.leg_range_exit.map(|e| ExitJson {
            t: e.t,
            leg: e.leg,
            length_m: e.length,
        }),
        min_rcond: sim.min_rcond,
        figures,
    };
    if a.common.json {
        return emit(&serde_json::to_string_pretty(&doc)?);
    }
    let mut o = String::new();
    writeln!(
        o,
        "legs {} observed, {} joint map, lambda {} 1/s, dt {} s: {}{}",
        legs,
        doc.joint_map,
        a.lambda,
        a.dt,
        doc.verdict.replace('_', " "),
        detail.map(|d| format!(" ({d})")).unwrap_or_default()
    )?;
    writeln!(o, "final pose at t = {:.3} s: {end}", sim.last.t)?;
    writeln!(
        o,
        "error to the goal: {:.3} mm, {:.4} deg",
        1e3 * sim.last.position_error,
        sim.last.orientation_error.to_degrees()
    )?;
    let errs: Vec<String> = sim
        .last
        .leg_errors
        .iter()
        .enumerate()
        .map(|(n, e)| {
            format!(
                "{}{}: {e:.1e}",
                n + 1,
                if legs.indices().contains(&n) { "*" } else { "" }
            )
        })
        .collect();
    writeln!(o, "e_n^T e_n (* observed): {}", errs.join("  "))?;
    if let Some(e) = sim.leg_range_exit {
        writeln!(
            o,
            "leg {} left the leg range at t = {:.4} s ({:.4} m){}",
            e.leg,
            e.t,
            e.length,
            if a.ignore_leg_range { ", ignored" } else { "" }
        )?;
    }
    for f in &doc.figures {
        writeln!(o, "wrote {f}")?;
    }
    emit(&o)
}
