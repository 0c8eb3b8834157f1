//! `legsight simulate`: the visual servo of the real robot to a set-point, along a trajectory
//! (`--trajectory`) or along a plan (`--plan FILE`), JSON/summary, CSV time series and
//! Figs. 5-7 style PNGs (and the tracking error along a trajectory).

use crate::args::{CameraNoiseArgs, Common, check_output_path, parse_legs, parse_pose};
use crate::atomic_file::write_atomic;
use crate::commands::plan::parse_trajectory;
use crate::output::emit;
use crate::plot::plan::{tracking_figure, tracking_path};
use crate::plot::servo::{figure_paths, write_figures};
use anyhow::{Context, Result};
use legsight_solver::camera::{Camera, EdgeNoise};
use legsight_solver::plan::PlanDocument;
use legsight_solver::servo::{
    JointMap, PlanConflict, Sensor, SimOptions, Simulation, SimulationMode, Verdict,
};
use legsight_solver::{Pose, Robot};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Arguments of `simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Observed legs (3 to 6), e.g. `1,2,4` (not with `--plan`, which chooses them).
    #[arg(long)]
    pub legs: Option<String>,
    /// Start pose `x,y,z` or `x,y,z,qw,qx,qy,qz` (with `--plan`: optional, must match).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<String>,
    /// Desired pose (with `--plan`: optional, must match).
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<String>,
    /// Track the quintic pose trajectory from `--from` through `--via` to `--to` instead of
    /// servoing to the set-point `--to`.
    #[arg(long)]
    pub trajectory: bool,
    /// Duration (s) of the trajectory (default 2; with `--plan`: optional, must match).
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// A waypoint of the trajectory (repeatable, in order).
    #[arg(long, allow_hyphen_values = true)]
    pub via: Vec<String>,
    /// Execute a plan (the JSON document of `legsight plan --json`): its trajectory, switching
    /// the observed legs at its instants.
    #[arg(long)]
    pub plan: Option<String>,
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
    /// Measure the directions from the noisy limbs of a camera instead of `--noise-deg`.
    #[command(flatten)]
    pub camera: CameraNoiseArgs,
    /// Weight the control law by the camera's direction covariances (docs/camera.md; needs
    /// `--camera`; with three legs the law is the same).
    #[arg(long)]
    pub weighted: bool,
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
    /// The law was weighted by the camera's covariances.
    weighted: bool,
    figures: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_tracking_error_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    switches: Option<Vec<SwitchJson>>,
    /// With `--camera`: the edge noise and where an observed leg was lost from sight.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    camera: Option<CameraJson>,
}

#[derive(Serialize)]
struct CameraJson {
    sigma_px: f64,
    points: usize,
    unobservable: Option<UnobservableJson>,
}

#[derive(Serialize)]
struct UnobservableJson {
    t: f64,
    leg: usize,
    reason: String,
}

#[derive(Serialize)]
struct SwitchJson {
    t: f64,
    from_legs: Vec<usize>,
    to_legs: Vec<usize>,
    rate_jump_m_s: f64,
    law_difference_m_s: f64,
}

/// Reads `--plan FILE` and checks the flags given beside it against it.
fn plan_mode(a: &SimulateArgs, robot: &Robot, file: &str) -> Result<SimulationMode> {
    PlanConflict::refuse_choices(a.legs.is_some(), !a.via.is_empty())?;
    let context = || format!("--plan {file}");
    let doc = PlanDocument::read(Path::new(file)).with_context(context)?;
    let (trajectory, schedule) = doc.schedule(robot).with_context(context)?;
    let pose = |given: &Option<String>, flag: &str| -> Result<Option<Pose>> {
        given
            .as_deref()
            .map(|text| parse_pose(text).context(flag.to_string()))
            .transpose()
    };
    let (from, to) = (pose(&a.from, "--from")?, pose(&a.to, "--to")?);
    Ok(SimulationMode::from_plan(
        trajectory,
        schedule,
        from.as_ref(),
        to.as_ref(),
        a.duration,
    )?)
}

/// The motion the flags ask for.
fn mode(a: &SimulateArgs, robot: &Robot) -> Result<SimulationMode> {
    if let Some(file) = &a.plan {
        return plan_mode(a, robot, file);
    }
    let need = |v: &Option<String>, flag: &str| {
        v.clone()
            .with_context(|| format!("{flag} is required (or --plan FILE)"))
    };
    let legs = parse_legs(&need(&a.legs, "--legs")?)?;
    let (from, to) = (need(&a.from, "--from")?, need(&a.to, "--to")?);
    if !a.trajectory {
        if !a.via.is_empty() || a.duration.is_some() {
            anyhow::bail!("--via and --duration need --trajectory");
        }
        return Ok(SimulationMode::SetPoint {
            legs,
            from: parse_pose(&from).context("--from")?,
            to: parse_pose(&to).context("--to")?,
        });
    }
    let trajectory = parse_trajectory(robot, &from, &a.via, &to, a.duration.unwrap_or(2.0))?;
    Ok(SimulationMode::Schedule {
        trajectory,
        schedule: vec![(0.0, legs)],
        plan: false,
    })
}

/// Writes the time series atomically (temporary file beside `path`, renamed on success).
pub fn write_csv(sim: &Simulation, path: &Path) -> Result<()> {
    write_atomic(path, |w| -> Result<()> { Ok(sim.write_csv(w)?) })
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Refuses output paths that cannot be written, before the run.
fn check_outputs(a: &SimulateArgs) -> Result<()> {
    if let Some(csv) = &a.csv {
        check_output_path("--csv", csv, &[])?;
    }
    if let Some(png) = &a.png {
        if Path::new(png).is_dir() {
            anyhow::bail!("--png {png} is a directory, not a file");
        }
        for f in figure_paths(Path::new(png))
            .into_iter()
            .chain([tracking_path(Path::new(png))])
        {
            check_output_path("--png", &f.display().to_string(), &["png", "svg"])?;
        }
    }
    Ok(())
}

/// The camera of `--camera` with its edge noise, refused beside a noise cone.
fn camera(a: &SimulateArgs) -> Result<Option<(Camera, EdgeNoise)>> {
    if !a.noise_deg.is_finite() {
        anyhow::bail!("--noise-deg must be finite, got {}", a.noise_deg);
    }
    let camera = a.camera.camera(&a.common)?;
    if camera.is_some() && a.noise_deg != 0.0 {
        anyhow::bail!("--noise-deg and --camera are two noise models: give one of them");
    }
    Ok(camera)
}

/// Writes the CSV and the figures the flags ask for; returns the figure paths.
fn write_outputs(a: &SimulateArgs, sim: &Simulation) -> Result<Vec<String>> {
    if let Some(csv) = &a.csv {
        write_csv(sim, Path::new(csv))?;
    }
    let mut figures: Vec<String> = match &a.png {
        Some(png) => write_figures(sim, Path::new(png))
            .with_context(|| format!("cannot write figures {png}"))?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };
    if let (Some(png), Some(_)) = (&a.png, sim.max_tracking_error) {
        let f = tracking_path(Path::new(png));
        tracking_figure(sim, &f).with_context(|| format!("cannot write {}", f.display()))?;
        figures.push(f.display().to_string());
    }
    Ok(figures)
}

/// Runs `simulate`.
pub fn run(a: &SimulateArgs) -> Result<()> {
    let robot = a.common.robot()?;
    let mode = mode(a, &robot)?;
    let joint_map: JointMap = a.joint_map.parse()?;
    let camera = camera(a)?;
    if a.weighted && camera.is_none() {
        anyhow::bail!(
            "--weighted needs --camera (the weights are the camera's direction covariances)"
        );
    }
    check_outputs(a)?;
    let options = SimOptions {
        lambda: a.lambda,
        dt: a.dt,
        t_end: a.t_end,
        noise: a.noise_deg.to_radians(),
        seed: a.seed,
        joint_map,
        ignore_leg_range: a.ignore_leg_range,
        weighted: a.weighted,
        ..Default::default()
    };
    // Measured with the camera's noisy limbs, the noise cone or exactly.
    let mut sensor = Sensor::new(&robot, &options, camera.as_ref().map(|(c, n)| (c, *n)));
    let sim = mode.run(&robot, &options, &mut sensor)?;
    let figures = write_outputs(a, &sim)?;
    let detail = sim.verdict_detail();
    let end = sim.final_pose();
    let doc = SimJson {
        legs: sim.legs.one_based(),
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
        weighted: a.weighted,
        figures,
        max_tracking_error_m: sim.max_tracking_error,
        switches: mode.is_plan().then(|| switches(&sim)),
        camera: camera.map(|(_, noise)| CameraJson {
            sigma_px: noise.sigma_px,
            points: noise.points,
            unobservable: match &sim.verdict {
                Verdict::Unobservable { t, leg, reason } => Some(UnobservableJson {
                    t: *t,
                    leg: *leg,
                    reason: reason.clone(),
                }),
                _ => None,
            },
        }),
    };
    if a.common.json {
        return emit(&serde_json::to_string_pretty(&doc)?);
    }
    emit(&summary(a, &sim, &doc, detail)?)
}

/// The switches of a plan's run, for the JSON document.
fn switches(sim: &Simulation) -> Vec<SwitchJson> {
    sim.switches
        .iter()
        .map(|e| SwitchJson {
            t: e.t,
            from_legs: e.from.one_based(),
            to_legs: e.to.one_based(),
            rate_jump_m_s: e.rate_jump,
            law_difference_m_s: e.law_difference,
        })
        .collect()
}

/// The human-readable summary of a run.
fn summary(
    a: &SimulateArgs,
    sim: &Simulation,
    doc: &SimJson,
    detail: Option<String>,
) -> Result<String> {
    let legs = &sim.legs;
    let end = sim.final_pose();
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
    if let Some(c) = &doc.camera {
        writeln!(
            o,
            "directions measured by the camera: edge noise {} px on {} points per limb",
            c.sigma_px, c.points
        )?;
    }
    writeln!(o, "final pose at t = {:.3} s: {end}", sim.last.t)?;
    if let Some(e) = sim.max_tracking_error {
        writeln!(o, "largest tracking error: {:.4} mm", 1e3 * e)?;
    }
    for e in &sim.switches {
        writeln!(
            o,
            "switched {} -> {} at t = {:.4} s: joint rates changed by {:.2e} m/s (ordinary \
             periods up to {:.2e}; a hard switch: {:.2e})",
            e.from, e.to, e.t, e.rate_jump, sim.max_rate_step, e.law_difference
        )?;
    }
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
    Ok(o)
}
