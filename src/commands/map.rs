//! `legsight map`: the accuracy map of Fig. 4 over an (x, y) grid, as CSV and PNG.

use crate::args::{Common, check_output_path, parse_legs};
use crate::atomic_file::write_atomic;
use crate::output::emit;
use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use legsight_solver::Pose;
use legsight_solver::map::{GridAxis, LOCUS_THRESHOLD, MapSpec, accuracy_map};
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::Path;

/// Arguments of `map`.
#[derive(Debug, clap::Args)]
pub struct MapArgs {
    /// Observed legs (3 to 6), e.g. `1,2,5`.
    #[arg(long)]
    pub legs: String,
    /// Height of the platform origin (m).
    #[arg(long, allow_hyphen_values = true)]
    pub z: f64,
    /// x grid `min:max:n` (m).
    #[arg(long, default_value = "-0.15:0.15:101", allow_hyphen_values = true)]
    pub x: String,
    /// y grid `min:max:n` (m).
    #[arg(long, default_value = "-0.15:0.15:101", allow_hyphen_values = true)]
    pub y: String,
    /// Fixed orientation `qw,qx,qy,qz` (default identity).
    #[arg(long, allow_hyphen_values = true)]
    pub orientation: Option<String>,
    /// Half angle of the observation cone of every leg direction (deg).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub phi_deg: f64,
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

/// Runs `map`.
pub fn run(a: &MapArgs) -> Result<()> {
    let robot = a.common.robot()?;
    let legs = parse_legs(&a.legs)?;
    if !a.phi_deg.is_finite() || a.phi_deg <= 0.0 {
        bail!("--phi-deg must be finite and positive, got {}", a.phi_deg);
    }
    if !a.z.is_finite() {
        bail!("--z must be finite, got {}", a.z);
    }
    let x = GridAxis::parse(&a.x).context("--x")?;
    let y = GridAxis::parse(&a.y).context("--y")?;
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
    let orientation = match &a.orientation {
        None => nalgebra::UnitQuaternion::identity(),
        Some(text) => {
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
            Pose::try_from_parts([0.0, 0.0, a.z], [q[0], q[1], q[2], q[3]])?.orientation
        }
    };
    let spec = MapSpec {
        legs,
        z: a.z,
        orientation,
        x,
        y,
        phi: a.phi_deg.to_radians(),
    };
    let bar = ProgressBar::with_draw_target(
        Some(y.n as u64),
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
    let inc = |n: usize| bar.inc(n as u64);
    let map = accuracy_map(&robot, &spec, Some(&inc))?;
    bar.finish_and_clear();
    if let Some(path) = &a.csv {
        // Temporary file renamed on success: Ctrl-C never leaves a partial CSV.
        write_atomic(path, |w| map.write_csv(w)).with_context(|| format!("cannot write {path}"))?;
    }
    if let Some(path) = &a.png {
        crate::plot::map::draw_position_heatmap(&map, Path::new(path))
            .with_context(|| format!("cannot write heatmap {path}"))?;
    }
    let finite: Vec<f64> = map
        .points
        .iter()
        .map(|p| p.max_position_error)
        .filter(|v| v.is_finite())
        .collect();
    let (min, max) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let n_singular = map
        .points
        .iter()
        .filter(|p| p.max_position_error.is_infinite())
        .count();
    let n_undefined = map
        .points
        .iter()
        .filter(|p| p.max_position_error.is_nan())
        .count();
    let locus = map.locus(LOCUS_THRESHOLD).len();
    if a.common.json {
        let doc = serde_json::json!({
            "legs": spec.legs.one_based(),
            "z": spec.z,
            "phi_deg": a.phi_deg,
            "nx": x.n,
            "ny": y.n,
            "points": map.points.len(),
            "min_max_position_error_m": if finite.is_empty() { None } else { Some(min) },
            "max_max_position_error_m": if finite.is_empty() { None } else { Some(max) },
            "singular_points": n_singular,
            "undefined_points": n_undefined,
            "locus_cells": locus,
            "csv": a.csv,
            "png": a.png,
        });
        emit(&serde_json::to_string_pretty(&doc)?)
    } else {
        let mut o = String::new();
        writeln!(
            o,
            "accuracy map of legs {} at z = {} m, phi = {} deg: {} x {} points",
            spec.legs, spec.z, a.phi_deg, x.n, y.n
        )?;
        if !finite.is_empty() {
            writeln!(
                o,
                "max position error from {:.4} mm to {:.4} mm",
                min * 1e3,
                max * 1e3
            )?;
        }
        writeln!(
            o,
            "{locus} grid points on the singularity locus, {n_singular} singular, {n_undefined} undefined (IK failed)"
        )?;
        if let Some(p) = &a.csv {
            writeln!(o, "CSV written to {p}")?;
        }
        if let Some(p) = &a.png {
            writeln!(o, "heatmap written to {p}")?;
        }
        emit(&o)
    }
}
