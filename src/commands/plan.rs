//! `legsight plan`: which legs to observe along a trajectory, and where to switch
//! (docs/trajectory.md).

use crate::args::{Common, check_output_path, parse_phi_deg, parse_pose, robot_and_camera};
use crate::output::emit;
use anyhow::{Context, Result};
use legsight_solver::plan::{self, Plan, PlanDocument, PlanOptions};
use legsight_solver::trajectory::Trajectory;
use legsight_solver::{Pose, Robot};
use std::fmt::Write as _;
use std::path::Path;

/// Arguments of `plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// Start pose `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// Goal pose.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// A waypoint between them (repeatable, in order).
    #[arg(long, allow_hyphen_values = true)]
    pub via: Vec<String>,
    /// Duration of the trajectory (s).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Leg-set sizes to consider, e.g. `3,4,5,6`.
    #[arg(long, default_value = "3", allow_hyphen_values = true)]
    pub sizes: String,
    /// Smallest singularity distance allowed, in (0, 1).
    #[arg(
        long = "min-singularity",
        default_value_t = 1e-2,
        allow_hyphen_values = true
    )]
    pub min_singularity: f64,
    /// Smallest distance (m) from the actual pose to another real solution.
    #[arg(
        long = "min-separation",
        default_value_t = 0.02,
        allow_hyphen_values = true
    )]
    pub min_separation: f64,
    /// Sampling intervals along the trajectory.
    #[arg(long, default_value_t = 200, allow_hyphen_values = true)]
    pub samples: usize,
    /// Observation cone half angle (deg) of the accuracy figures.
    #[arg(long = "phi-deg", default_value_t = 0.01, allow_hyphen_values = true)]
    pub phi_deg: f64,
    /// Observe only the legs this camera sees at each instant: `deltalab` (the default DeltaLab
    /// camera) or a camera file (TOML or JSON); without it every leg is observable.
    #[arg(long)]
    pub camera: Option<String>,
    /// Write the schedule figure (legs over time, safety margins) to this PNG or SVG.
    #[arg(long)]
    pub png: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

/// Parses `--sizes 3,4`.
pub fn parse_sizes(text: &str) -> Result<Vec<usize>> {
    text.split(',')
        .map(|w| {
            w.trim()
                .parse::<usize>()
                .ok()
                .filter(|k| (3..=6).contains(k))
                .with_context(|| format!("--sizes: '{w}' is not a leg-set size 3 to 6"))
        })
        .collect()
}

/// Parses `--from`, `--via`... and `--to` into the trajectory of `--duration`.
pub fn parse_trajectory(
    robot: &Robot,
    from: &str,
    via: &[String],
    to: &str,
    duration: f64,
) -> Result<Trajectory> {
    let from = parse_pose(from).context("--from")?;
    let to = parse_pose(to).context("--to")?;
    let via = via
        .iter()
        .enumerate()
        .map(|(k, v)| parse_pose(v).with_context(|| format!("--via {} ('{v}')", k + 1)))
        .collect::<Result<Vec<Pose>>>()?;
    if !(duration.is_finite() && duration > 0.0) {
        anyhow::bail!("--duration must be finite and positive, got {duration}");
    }
    Ok(Trajectory::new(robot, &from, &via, &to, duration)?)
}

/// The human-readable schedule.
pub fn table(plan: &Plan) -> String {
    let mut o = String::new();
    if let Some(r) = &plan.reason {
        let _ = writeln!(o, "no plan: {r}");
        return o;
    }
    let _ = writeln!(
        o,
        "{} segment(s), {} switch(es); worst max position error {:.4} mm (phi {} deg)",
        plan.segments.len(),
        plan.switches,
        1e3 * plan
            .segments
            .iter()
            .map(|g| g.max_position_error)
            .fold(0.0, f64::max),
        plan.options.phi.to_degrees()
    );
    let _ = writeln!(
        o,
        "{:>7} {:>7} {:>8} {:>8}  {:<14} {:>9} {:>10} {:>10}",
        "s from", "s to", "t from", "t to", "legs", "min dist", "min sep m", "max err mm"
    );
    for g in &plan.segments {
        let sep = if g.min_separation.is_finite() {
            format!("{:.4}", g.min_separation)
        } else {
            "none".into()
        };
        let _ = writeln!(
            o,
            "{:>7.4} {:>7.4} {:>8.4} {:>8.4}  {:<14} {:>9.4} {:>10} {:>10.4}",
            g.s_start,
            g.s_end,
            g.t_start,
            g.t_end,
            g.legs.to_string(),
            g.min_singularity_distance,
            sep,
            1e3 * g.max_position_error
        );
    }
    o
}

/// Runs `plan`.
pub fn run(a: &PlanArgs) -> Result<()> {
    let (robot, camera) = match &a.camera {
        Some(spec) => {
            let (robot, camera) = robot_and_camera(&a.common, Some(spec))?;
            (robot, Some(camera))
        }
        None => (a.common.robot()?, None),
    };
    let trajectory = parse_trajectory(&robot, &a.from, &a.via, &a.to, a.duration)?;
    let options = PlanOptions {
        sizes: parse_sizes(&a.sizes)?,
        samples: a.samples,
        min_singularity: a.min_singularity,
        min_separation: a.min_separation,
        phi: parse_phi_deg(a.phi_deg)?,
    };
    if let Some(png) = &a.png {
        check_output_path("--png", png, &["png", "svg"])?;
    }
    let plan = match &camera {
        Some(camera) => plan::plan_with_camera(&robot, &trajectory, &options, camera)?,
        None => plan::plan(&robot, &trajectory, &options)?,
    };
    if let Some(png) = &a.png
        && plan.feasible
    {
        crate::plot::plan::schedule_figure(&plan, Path::new(png))
            .with_context(|| format!("cannot write {png}"))?;
    }
    if a.common.json {
        return emit(&serde_json::to_string_pretty(&PlanDocument::from_plan(
            &plan,
        ))?);
    }
    let mut o = table(&plan);
    if let (Some(png), true) = (&a.png, plan.feasible) {
        let _ = writeln!(o, "wrote {png}");
    }
    emit(&o)
}
