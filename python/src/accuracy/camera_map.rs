//! `accuracy_map(..., camera=...)`: the accuracy map through a camera (`map --camera`), over
//! the platform's `(x, y)` or over the camera's eye (`over="camera"`).

use super::{grid, height};
use crate::error::{OrValueError, type_error, value_error};
use crate::files::write_csv;
use crate::inputs;
use crate::out::{arr1, array, dict, grid_dict, json_f64, pose7, set_locus};
use legsight_solver::Robot;
use legsight_solver::camera::Camera;
use legsight_solver::camera::accuracy::{CameraErrorModel, LARGE_KAPPA};
use legsight_solver::camera::map::{CameraMapSpec, MapOver, camera_map, legs_centre};
use legsight_solver::map::LOCUS_THRESHOLD;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The grid arguments of `accuracy_map`.
pub struct MapArgs<'a, 'py> {
    pub legs: &'a Bound<'py, PyAny>,
    pub z: Option<f64>,
    pub x: Option<&'a Bound<'py, PyAny>>,
    pub y: Option<&'a Bound<'py, PyAny>>,
    pub orientation: Option<&'a Bound<'py, PyAny>>,
    pub csv: Option<std::path::PathBuf>,
}

/// The arguments of `over="camera"`.
pub struct EyeArgs<'a, 'py> {
    pub over: &'a str,
    pub pose: Option<&'a Bound<'py, PyAny>>,
    pub eye_z: Option<f64>,
    pub target: Option<&'a Bound<'py, PyAny>>,
}

/// Default grid axis of an eye map (m), as on the command line.
const DEFAULT_EYE_GRID: (f64, f64, usize) = (-2.0, 2.0, 41);

/// The validated map of the arguments, in the command line's order of checks.
fn spec(
    robot: &Robot,
    camera: &Camera,
    model: CameraErrorModel,
    a: &MapArgs<'_, '_>,
    e: &EyeArgs<'_, '_>,
) -> PyResult<CameraMapSpec> {
    let legs = inputs::legs(a.legs)?;
    let over = match e.over {
        "platform" => {
            for (flag, given) in [
                ("--pose", e.pose.is_some()),
                ("--eye-z", e.eye_z.is_some()),
                ("--target", e.target.is_some()),
            ] {
                if given {
                    return Err(value_error(format!("{flag} is for --over camera")));
                }
            }
            MapOver::Platform {
                z: height(a.z)?,
                orientation: inputs::orientation(a.orientation)?,
            }
        }
        "camera" => eye_over(robot, camera, a, e)?,
        other => {
            return Err(value_error(format!(
                "unknown --over '{other}' (expected platform or camera)"
            )));
        }
    };
    let default = match over {
        MapOver::Platform { .. } => (-0.15, 0.15, 101),
        MapOver::Eye { .. } => DEFAULT_EYE_GRID,
    };
    let (x, y) = grid(a.x, a.y, default, a.csv.as_deref())?;
    Ok(CameraMapSpec {
        legs,
        over,
        x,
        y,
        model,
    })
}

/// `over="camera"`: the platform at `pose`, the eye at `eye_z`, looking at `target`.
fn eye_over(
    robot: &Robot,
    camera: &Camera,
    a: &MapArgs<'_, '_>,
    e: &EyeArgs<'_, '_>,
) -> PyResult<MapOver> {
    for (flag, given) in [
        ("--z", a.z.is_some()),
        ("--orientation", inputs::given(a.orientation).is_some()),
    ] {
        if given {
            return Err(value_error(format!(
                "{flag} is for --over platform (with --over camera the platform is at --pose)"
            )));
        }
    }
    let Some(pose) = e.pose else {
        return Err(value_error(
            "--over camera needs --pose (the platform pose)",
        ));
    };
    let pose = inputs::pose(pose, Some("--pose"))?;
    let eye_z = e.eye_z.unwrap_or(camera.pose().position.z);
    if !eye_z.is_finite() {
        return Err(value_error(format!("--eye-z must be finite, got {eye_z}")));
    }
    let target = match e.target {
        None => legs_centre(robot, &pose).or_value_error()?,
        Some(t) => target(t)?,
    };
    Ok(MapOver::Eye {
        pose,
        eye_z,
        target,
        up: Vector3::z(),
    })
}

/// `target`: `"x,y,z"` or 3 numbers, finite.
fn target(obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    let (text, v): (String, Vec<Option<f64>>) = if let Some(t) = inputs::text(obj) {
        let v = t.split(',').map(|s| s.trim().parse::<f64>().ok()).collect();
        (t, v)
    } else {
        let v: Vec<f64> = obj
            .extract()
            .map_err(|_| type_error("target", "a str 'x,y,z' or a sequence of 3 numbers", obj))?;
        let t = v.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
        (t, v.into_iter().map(Some).collect())
    };
    let parts: Vec<&str> = text.split(',').collect();
    let mut values = Vec::with_capacity(v.len());
    for (value, part) in v.into_iter().zip(&parts) {
        match value.filter(|x| x.is_finite()) {
            Some(x) => values.push(x),
            None => {
                return Err(value_error(format!(
                    "'{}' is not a finite number in --target '{text}'",
                    part.trim()
                )));
            }
        }
    }
    match values.as_slice() {
        [x, y, z] => Ok(Vector3::new(*x, *y, *z)),
        _ => Err(value_error(format!(
            "--target needs x,y,z, got {} numbers",
            values.len()
        ))),
    }
}

/// Computes the map and returns the `map --camera --json` document with its `grid`.
pub fn map<'py>(
    py: Python<'py>,
    robot: &Robot,
    camera: &Camera,
    model: CameraErrorModel,
    a: &MapArgs<'_, 'py>,
    e: &EyeArgs<'_, 'py>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = spec(robot, camera, model, a, e)?;
    let map = py
        .detach(|| camera_map(robot, camera, &spec, None))
        .or_value_error()?;
    if let Some(path) = &a.csv {
        write_csv(path, |w| map.write_csv(w))?;
    }
    let s = &map.spec;
    let sum = map.summary();
    let d = dict(py);
    d.set_item("legs", s.legs.one_based())?;
    match &s.over {
        MapOver::Platform { z, .. } => {
            d.set_item("over", "platform")?;
            d.set_item("z", *z)?;
            d.set_item("pose", py.None())?;
            d.set_item("eye_z", py.None())?;
            d.set_item("target", py.None())?;
        }
        MapOver::Eye {
            pose,
            eye_z,
            target,
            ..
        } => {
            d.set_item("over", "camera")?;
            d.set_item("z", py.None())?;
            d.set_item("pose", arr1(py, &pose7(pose)))?;
            d.set_item("eye_z", *eye_z)?;
            d.set_item("target", arr1(py, &[target.x, target.y, target.z]))?;
        }
    }
    d.set_item("k_sigma", s.model.k_sigma())?;
    d.set_item("sigma_px", s.model.noise().sigma_px)?;
    d.set_item("points_per_limb", s.model.noise().points)?;
    d.set_item("nx", s.x.n)?;
    d.set_item("ny", s.y.n)?;
    d.set_item("points", map.points.len())?;
    d.set_item("min_max_position_error_m", sum.range.map(|r| r.0))?;
    d.set_item("max_max_position_error_m", sum.range.map(|r| r.1))?;
    match sum.best {
        None => d.set_item("best", py.None())?,
        Some(p) => {
            let b = dict(py);
            b.set_item("x", p.x)?;
            b.set_item("y", p.y)?;
            b.set_item("max_position_error_m", json_f64(p.max_position_error))?;
            b.set_item("position_std_m", json_f64(p.position_std))?;
            b.set_item("kappa_max", json_f64(p.kappa_max))?;
            d.set_item("best", b)?;
        }
    }
    d.set_item("unobservable_points", sum.unobservable)?;
    d.set_item("large_kappa_points", sum.large_kappa)?;
    d.set_item("large_kappa", LARGE_KAPPA)?;
    d.set_item("singular_points", sum.singular)?;
    d.set_item("undefined_points", sum.undefined)?;
    let locus = match s.over {
        MapOver::Platform { .. } => Some(map.locus(LOCUS_THRESHOLD)),
        MapOver::Eye { .. } => None,
    };
    d.set_item("locus_cells", sum.locus_cells)?;
    d.set_item("csv", a.csv.as_ref().map(|p| p.display().to_string()))?;
    d.set_item("png", py.None())?;
    let grid = grid_dict(
        py,
        &s.x.values(),
        &s.y.values(),
        &map.points,
        &[
            ("max_position_error_m", |p| p.max_position_error),
            ("max_orientation_error_rad", |p| p.max_orientation_error),
            ("singularity_distance", |p| p.singularity_distance),
            ("position_std_m", |p| p.position_std),
            ("kappa_max", |p| p.kappa_max),
        ],
    )?;
    let observable = map.points.iter().map(|p| p.observable).collect();
    grid.set_item("observable", array(py, (s.y.n, s.x.n), observable)?)?;
    grid.set_item(
        "det_sign",
        array(
            py,
            (s.y.n, s.x.n),
            map.points.iter().map(|p| p.det_sign).collect(),
        )?,
    )?;
    if let Some(cells) = locus {
        set_locus(&grid, (s.x.n, s.y.n), &cells)?;
    }
    d.set_item("grid", grid)?;
    Ok(d)
}
