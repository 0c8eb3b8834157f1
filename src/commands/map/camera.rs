//! `legsight map --camera`: accuracy maps through the camera, over the platform's `(x, y)` or
//! over the camera's eye (`--over camera`), as CSV and PNG (docs/camera.md).

use super::{MapArgs, grid, height, parse_orientation, row_bar};
use crate::args::{parse_legs, parse_pose};
use crate::atomic_file::write_atomic;
use crate::output::emit;
use anyhow::{Context, Result, bail};
use legsight_solver::camera::Camera;
use legsight_solver::camera::accuracy::{CameraErrorModel, LARGE_KAPPA};
use legsight_solver::camera::map::{CameraMap, CameraMapSpec, MapOver, camera_map, legs_centre};
use legsight_solver::{Pose, Robot};
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::Path;

/// Default grid axis of an eye map (m).
const DEFAULT_EYE_GRID: &str = "-2:2:41";

/// Runs `map --camera`.
pub fn run(a: &MapArgs, robot: &Robot, camera: &Camera, model: CameraErrorModel) -> Result<()> {
    let spec = spec(a, robot, camera, model)?;
    let bar = row_bar(spec.y.n);
    let inc = |n: usize| bar.inc(n as u64);
    let map = camera_map(robot, camera, &spec, Some(&inc))?;
    bar.finish_and_clear();
    if let Some(path) = &a.csv {
        write_atomic(path, |w| map.write_csv(w)).with_context(|| format!("cannot write {path}"))?;
    }
    if let Some(path) = &a.png {
        crate::plot::map::draw_camera_heatmap(&map, LARGE_KAPPA, Path::new(path))
            .with_context(|| format!("cannot write heatmap {path}"))?;
    }
    let doc = summary(a, &map);
    if a.common.json {
        emit(&serde_json::to_string_pretty(&doc)?)
    } else {
        emit(&table(a, &map, &doc))
    }
}

/// The validated map of the flags.
fn spec(
    a: &MapArgs,
    robot: &Robot,
    camera: &Camera,
    model: CameraErrorModel,
) -> Result<CameraMapSpec> {
    let legs = parse_legs(&a.legs)?;
    let over = match a.over.as_str() {
        "platform" => {
            for (flag, given) in [
                ("--pose", a.pose.is_some()),
                ("--eye-z", a.eye_z.is_some()),
                ("--target", a.target.is_some()),
            ] {
                if given {
                    bail!("{flag} is for --over camera");
                }
            }
            let z = height(a)?;
            MapOver::Platform {
                z,
                orientation: parse_orientation(a.orientation.as_deref(), z)?,
            }
        }
        "camera" => eye_over(a, robot, camera)?,
        other => bail!("unknown --over '{other}' (expected platform or camera)"),
    };
    let default = match over {
        MapOver::Platform { .. } => super::DEFAULT_GRID,
        MapOver::Eye { .. } => DEFAULT_EYE_GRID,
    };
    let (x, y) = grid(a, default)?;
    Ok(CameraMapSpec {
        legs,
        over,
        x,
        y,
        model,
    })
}

/// `--over camera`: the platform at `--pose`, the eye at `--eye-z`, looking at `--target`.
fn eye_over(a: &MapArgs, robot: &Robot, camera: &Camera) -> Result<MapOver> {
    for (flag, given) in [
        ("--z", a.z.is_some()),
        ("--orientation", a.orientation.is_some()),
    ] {
        if given {
            bail!("{flag} is for --over platform (with --over camera the platform is at --pose)");
        }
    }
    let Some(pose) = &a.pose else {
        bail!("--over camera needs --pose (the platform pose)");
    };
    let pose: Pose = parse_pose(pose).context("--pose")?;
    let eye_z = a.eye_z.unwrap_or(camera.pose().position.z);
    if !eye_z.is_finite() {
        bail!("--eye-z must be finite, got {eye_z}");
    }
    let target = match &a.target {
        None => legs_centre(robot, &pose)?,
        Some(t) => {
            let v: Vec<f64> = t
                .split(',')
                .map(|s| {
                    s.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .with_context(|| {
                            format!("'{}' is not a finite number in --target '{t}'", s.trim())
                        })
                })
                .collect::<Result<_>>()?;
            if v.len() != 3 {
                bail!("--target needs x,y,z, got {} numbers", v.len());
            }
            Vector3::new(v[0], v[1], v[2])
        }
    };
    Ok(MapOver::Eye {
        pose,
        eye_z,
        target,
        up: Vector3::z(),
    })
}

/// The `map --camera --json` document.
fn summary(a: &MapArgs, map: &CameraMap) -> serde_json::Value {
    let s = &map.spec;
    let sum = map.summary();
    let (over, pose, eye_z, target) = match &s.over {
        MapOver::Platform { .. } => ("platform", None, None, None),
        MapOver::Eye {
            pose,
            eye_z,
            target,
            ..
        } => (
            "camera",
            Some(pose_array(pose)),
            Some(*eye_z),
            Some([target.x, target.y, target.z]),
        ),
    };
    serde_json::json!({
        "legs": s.legs.one_based(),
        "over": over,
        "z": a.z,
        "pose": pose,
        "eye_z": eye_z,
        "target": target,
        "k_sigma": s.model.k_sigma(),
        "sigma_px": s.model.noise().sigma_px,
        "points_per_limb": s.model.noise().points,
        "nx": s.x.n,
        "ny": s.y.n,
        "points": map.points.len(),
        "min_max_position_error_m": sum.range.map(|r| r.0),
        "max_max_position_error_m": sum.range.map(|r| r.1),
        "best": sum.best.map(|p| serde_json::json!({
            "x": p.x, "y": p.y,
            "max_position_error_m": p.max_position_error,
            "position_std_m": p.position_std,
            "kappa_max": p.kappa_max,
        })),
        "unobservable_points": sum.unobservable,
        "large_kappa_points": sum.large_kappa,
        "large_kappa": LARGE_KAPPA,
        "singular_points": sum.singular,
        "undefined_points": sum.undefined,
        "locus_cells": sum.locus_cells,
        "csv": a.csv,
        "png": a.png,
    })
}

fn pose_array(p: &Pose) -> [f64; 7] {
    let x = p.position_array();
    let q = p.canonical_quaternion();
    [x[0], x[1], x[2], q[0], q[1], q[2], q[3]]
}

/// The human-readable summary.
fn table(a: &MapArgs, map: &CameraMap, doc: &serde_json::Value) -> String {
    let s = &map.spec;
    let mut o = String::new();
    let what = match &s.over {
        MapOver::Platform { z, .. } => format!("over the platform at z = {z} m"),
        MapOver::Eye { pose, eye_z, .. } => {
            format!("over the camera's eye at height {eye_z} m, platform at {pose}")
        }
    };
    let _ = writeln!(
        o,
        "camera accuracy map of legs {} {what}: {} x {} points, {}-sigma ellipses of {} px",
        s.legs,
        s.x.n,
        s.y.n,
        s.model.k_sigma(),
        s.model.noise().sigma_px
    );
    let mm = |k: &str| doc[k].as_f64().map(|v| v * 1e3);
    if let (Some(lo), Some(hi)) = (
        mm("min_max_position_error_m"),
        mm("max_max_position_error_m"),
    ) {
        let _ = writeln!(o, "max position error from {lo:.4} mm to {hi:.4} mm");
    }
    if let Some(b) = doc["best"].as_object() {
        let _ = writeln!(
            o,
            "smallest at ({:.3}, {:.3}): {:.4} mm (1-sigma {:.4} mm, kappa max {:.1})",
            b["x"].as_f64().unwrap_or(f64::NAN),
            b["y"].as_f64().unwrap_or(f64::NAN),
            b["max_position_error_m"].as_f64().unwrap_or(f64::NAN) * 1e3,
            b["position_std_m"].as_f64().unwrap_or(f64::NAN) * 1e3,
            b["kappa_max"].as_f64().unwrap_or(f64::NAN),
        );
    }
    let _ = writeln!(
        o,
        "{} points with a leg not observable, {} with kappa above {LARGE_KAPPA}, {} singular, {} undefined",
        doc["unobservable_points"],
        doc["large_kappa_points"],
        doc["singular_points"],
        doc["undefined_points"]
    );
    if let Some(p) = &a.csv {
        let _ = writeln!(o, "CSV written to {p}");
    }
    if let Some(p) = &a.png {
        let _ = writeln!(o, "heatmap written to {p}");
    }
    o
}
