//! `legsight map`: the accuracy map of Fig. 4 over an (x, y) grid, as CSV and PNG.

use crate::args::{CameraArgs, Common, check_output_path, parse_legs};
use crate::atomic_file::write_atomic;
use crate::output::emit;
use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use legsight_solver::Pose;
use legsight_solver::map::{AccuracyMap, GridAxis, LOCUS_THRESHOLD, MapSpec, accuracy_map};
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::Path;

mod camera;

/// Arguments of `map`.
#[derive(Debug, clap::Args)]
pub struct MapArgs {
    /// Observed legs (3 to 6), e.g. `1,2,5`.
    #[arg(long)]
    pub legs: String,
    /// Height of the platform origin (m); needed unless `--over camera`.
    #[arg(long, allow_hyphen_values = true)]
    pub z: Option<f64>,
    /// x grid `min:max:n` (m; default -0.15:0.15:101, for `--over camera` -2:2:41).
    #[arg(long, allow_hyphen_values = true)]
    pub x: Option<String>,
    /// y grid `min:max:n` (m; defaults as `--x`).
    #[arg(long, allow_hyphen_values = true)]
    pub y: Option<String>,
    /// What moves over the grid: `platform` (its origin) or `camera` (the camera's eye, with
    /// `--camera`; the platform at `--pose`).
    #[arg(long, default_value = "platform")]
    pub over: String,
    /// The platform pose of `--over camera`.
    #[arg(long, allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Height of the eye for `--over camera` (m; default the camera's own).
    #[arg(long, allow_hyphen_values = true)]
    pub eye_z: Option<f64>,
    /// The point the camera looks at for `--over camera`, `x,y,z` (default the centre of the
    /// legs' midpoints at `--pose`).
    #[arg(long, allow_hyphen_values = true)]
    pub target: Option<String>,
    /// Fixed orientation `qw,qx,qy,qz` (default identity).
    #[arg(long, allow_hyphen_values = true)]
    pub orientation: Option<String>,
    /// Half angle of the observation cone of every leg direction (deg).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub phi_deg: f64,
    #[command(flatten)]
    pub camera: CameraArgs,
    /// Write the heatmap of the maximal position error here (PNG; SVG for `.svg`).
    #[arg(long)]
    pub png: Option<String>,
    /// Write the grid here as CSV.
    #[arg(long)]
    pub csv: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

/// Largest grid (points in all): beyond it a run would take hours.
const MAX_POINTS: usize = 10_000_000;

/// Runs `map`: parse, compute with a progress bar, write the files, print the summary.
pub fn run(a: &MapArgs) -> Result<()> {
    let robot = a.common.robot()?;
    if let Some((camera, model)) = a.camera.model(&a.common)? {
        return camera::run(a, &robot, &camera, model);
    }
    for (flag, given) in [
        ("--over camera", a.over != "platform"),
        ("--pose", a.pose.is_some()),
        ("--eye-z", a.eye_z.is_some()),
        ("--target", a.target.is_some()),
    ] {
        if given {
            bail!("{flag} needs --camera (deltalab or a camera file)");
        }
    }
    let spec = map_spec(a)?;
    let map = compute(&robot, &spec)?;
    write_files(a, &map)?;
    let summary = Summary::of(&map);
    if a.common.json {
        emit(&serde_json::to_string_pretty(&summary.json(a))?)
    } else {
        emit(&summary.table(a))
    }
}

/// The validated grid of `--legs`, `--z`, `--x`, `--y`, `--orientation`, `--phi-deg`; the
/// output paths are checked before any work is done.
fn map_spec(a: &MapArgs) -> Result<MapSpec> {
    let legs = parse_legs(&a.legs)?;
    if !a.phi_deg.is_finite() || a.phi_deg <= 0.0 {
        bail!("--phi-deg must be finite and positive, got {}", a.phi_deg);
    }
    let z = height(a)?;
    let (x, y) = grid(a, DEFAULT_GRID)?;
    Ok(MapSpec {
        legs,
        z,
        orientation: parse_orientation(a.orientation.as_deref(), z)?,
        x,
        y,
        phi: a.phi_deg.to_radians(),
    })
}

/// Default grid axis of a platform map.
const DEFAULT_GRID: &str = "-0.15:0.15:101";

/// `--z`: required and finite.
pub(crate) fn height(a: &MapArgs) -> Result<f64> {
    let Some(z) = a.z else {
        bail!("--z is required (the height of the platform origin)");
    };
    if !z.is_finite() {
        bail!("--z must be finite, got {z}");
    }
    Ok(z)
}

/// `--x`, `--y` (each `default` when absent), bounded in size; the output paths are checked
/// here too, before any work is done.
pub(crate) fn grid(a: &MapArgs, default: &str) -> Result<(GridAxis, GridAxis)> {
    let x = GridAxis::parse(a.x.as_deref().unwrap_or(default)).context("--x")?;
    let y = GridAxis::parse(a.y.as_deref().unwrap_or(default)).context("--y")?;
    if x.n.saturating_mul(y.n) > MAX_POINTS {
        bail!(
            "a grid of {} x {} points is too large (at most {MAX_POINTS} points in all)",
            x.n,
            y.n
        );
    }
    if let Some(path) = &a.csv {
        check_output_path("--csv", path, &[])?;
    }
    if let Some(path) = &a.png {
        check_output_path("--png", path, &["png", "svg"])?;
    }
    Ok((x, y))
}

/// `--orientation qw,qx,qy,qz` (identity when absent).
pub(crate) fn parse_orientation(
    text: Option<&str>,
    z: f64,
) -> Result<nalgebra::UnitQuaternion<f64>> {
    let Some(text) = text else {
        return Ok(nalgebra::UnitQuaternion::identity());
    };
    let q: Vec<f64> = text
        .split(',')
        .map(|s| {
            s.trim().parse::<f64>().with_context(|| {
                format!("'{}' is not a number in --orientation '{text}'", s.trim())
            })
        })
        .collect::<Result<_>>()?;
    if q.len() != 4 {
        bail!("--orientation needs qw,qx,qy,qz, got {} numbers", q.len());
    }
    Ok(Pose::try_from_parts([0.0, 0.0, z], [q[0], q[1], q[2], q[3]])?.orientation)
}

/// A progress bar of `rows` rows on a terminal (hidden otherwise).
pub(crate) fn row_bar(rows: usize) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(
        Some(rows as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("map {bar:40} {pos}/{len} rows {elapsed}")
            .expect("valid template"),
    );
    bar
}

/// The map, with a progress bar of rows on a terminal.
fn compute(robot: &legsight_solver::Robot, spec: &MapSpec) -> Result<AccuracyMap> {
    let bar = row_bar(spec.y.n);
    let inc = |n: usize| bar.inc(n as u64);
    let map = accuracy_map(robot, spec, Some(&inc))?;
    bar.finish_and_clear();
    Ok(map)
}

/// `--csv` and `--png`, each written to a temporary file renamed on success (Ctrl-C never
/// leaves a partial file).
fn write_files(a: &MapArgs, map: &AccuracyMap) -> Result<()> {
    if let Some(path) = &a.csv {
        write_atomic(path, |w| map.write_csv(w)).with_context(|| format!("cannot write {path}"))?;
    }
    if let Some(path) = &a.png {
        crate::plot::map::draw_position_heatmap(map, Path::new(path))
            .with_context(|| format!("cannot write heatmap {path}"))?;
    }
    Ok(())
}

/// The smallest and largest finite value, if any.
pub(crate) fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |r, v| match r {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

/// What the summary reports of a map.
struct Summary {
    /// Legs, height and grid size.
    legs: Vec<usize>,
    legs_text: String,
    z: f64,
    nx: usize,
    ny: usize,
    points: usize,
    /// Smallest and largest finite maximal position error (m), if any is finite.
    range: Option<(f64, f64)>,
    /// Points with an infinite error (singular) and with none (IK failed).
    singular: usize,
    undefined: usize,
    /// Grid cells on the singularity locus.
    locus: usize,
}

impl Summary {
    fn of(map: &AccuracyMap) -> Self {
        let errors = || map.points.iter().map(|p| p.max_position_error);
        let range = finite_range(errors());
        let spec = &map.spec;
        Self {
            legs: spec.legs.one_based(),
            legs_text: spec.legs.to_string(),
            z: spec.z,
            nx: spec.x.n,
            ny: spec.y.n,
            points: map.points.len(),
            range,
            singular: errors().filter(|v| v.is_infinite()).count(),
            undefined: errors().filter(|v| v.is_nan()).count(),
            locus: map.locus(LOCUS_THRESHOLD).len(),
        }
    }

    /// The `map --json` document.
    fn json(&self, a: &MapArgs) -> serde_json::Value {
        serde_json::json!({
            "legs": self.legs,
            "z": self.z,
            "phi_deg": a.phi_deg,
            "nx": self.nx,
            "ny": self.ny,
            "points": self.points,
            "min_max_position_error_m": self.range.map(|r| r.0),
            "max_max_position_error_m": self.range.map(|r| r.1),
            "singular_points": self.singular,
            "undefined_points": self.undefined,
            "locus_cells": self.locus,
            "csv": a.csv,
            "png": a.png,
        })
    }

    /// The human-readable summary.
    fn table(&self, a: &MapArgs) -> String {
        let mut o = String::new();
        let _ = writeln!(
            o,
            "accuracy map of legs {} at z = {} m, phi = {} deg: {} x {} points",
            self.legs_text, self.z, a.phi_deg, self.nx, self.ny
        );
        if let Some((min, max)) = self.range {
            let _ = writeln!(
                o,
                "max position error from {:.4} mm to {:.4} mm",
                min * 1e3,
                max * 1e3
            );
        }
        let _ = writeln!(
            o,
            "{} grid points on the singularity locus, {} singular, {} undefined (IK failed)",
            self.locus, self.singular, self.undefined
        );
        if let Some(p) = &a.csv {
            let _ = writeln!(o, "CSV written to {p}");
        }
        if let Some(p) = &a.png {
            let _ = writeln!(o, "heatmap written to {p}");
        }
        o
    }
}
