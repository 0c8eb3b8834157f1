//! Python arguments to library values: robots, leg sets, poses, directions, grid axes, paths.
//!
//! Each argument takes the command line's text form (`"1,2,4"`, `"x,y,z"`, `"-0.15:0.15:101"`)
//! or its natural Python form (a sequence of numbers, a numpy array, a dict for a robot), and a
//! refusal carries the command line's message for the same input.

use crate::error::{OrValueError, type_error, value_error, with_context};
use crate::pyjson;
use legsight_solver::camera::accuracy::CameraErrorModel;
use legsight_solver::camera::{Camera, EdgeNoise};
use legsight_solver::gs::GsPlatform;
use legsight_solver::map::GridAxis;
use legsight_solver::track::PathKind;
use legsight_solver::{LegSet, LegTriple, Pose, Robot, SolverError};
use nalgebra::{UnitQuaternion, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// The text of `obj` when it is a `str`.
pub fn text(obj: &Bound<'_, PyAny>) -> Option<String> {
    obj.cast::<PyString>().ok().map(|s| s.to_string())
}

/// `obj` unless it is absent or `None`.
pub fn given<'a, 'py>(obj: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    obj.filter(|o| !o.is_none())
}

/// Where a robot, camera or plan comes from: a file (`str` or `os.PathLike`) or a dict.
enum Source {
    /// A path, or a name such as `deltalab`.
    Spec(String),
    /// A dict, as the JSON text of the same keys.
    Json(String),
}

/// Reads `obj` as a file path or a dict of kind `what`; `None` when `obj` is `None`.
fn source(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<Source>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    if let Some(spec) = text(obj) {
        return Ok(Some(Source::Spec(spec)));
    }
    if obj.hasattr("__fspath__")? {
        let path: String = obj.call_method0("__fspath__")?.extract()?;
        return Ok(Some(Source::Spec(path)));
    }
    if obj.cast::<PyDict>().is_ok() {
        let value = pyjson::to_json(obj, what)?;
        return Ok(Some(Source::Json(value.to_string())));
    }
    let accepts = match what {
        "plan" => "a plan file path or the dict returned by plan".to_string(),
        _ => format!("'deltalab', a {what} file path or a dict"),
    };
    Err(type_error(what, &accepts, obj))
}

/// A robot: `None` or `"deltalab"` (the paper's robot), a robot file path (`str` or
/// `os.PathLike`, TOML or JSON), or a dict of the robot file's keys (`base` + `platform`,
/// `legs` or `symmetric`, optional `leg_range`), read exactly as a JSON robot file.
pub fn robot(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Robot> {
    match source(obj, "robot")? {
        None => Ok(Robot::deltalab()),
        Some(Source::Spec(spec)) => Robot::from_spec(&spec).or_value_error(),
        Some(Source::Json(json)) => {
            Robot::from_str_with_format(&json, Some("json")).or_value_error()
        }
    }
}

/// The Gough-Stewart platform of a robot argument (docs/gs.md): `"deltalab"`, a robot file path
/// or a dict of its keys, read as `gsfk --robot` reads the file.
pub fn gs_platform(obj: Option<&Bound<'_, PyAny>>) -> PyResult<GsPlatform> {
    match source(obj, "robot")? {
        None => Ok(GsPlatform::deltalab()),
        Some(Source::Spec(spec)) => GsPlatform::from_spec(&spec).or_value_error(),
        Some(Source::Json(json)) => GsPlatform::from_text(&json).or_value_error(),
    }
}

/// The robot of `robot` and the camera of `camera` (docs/camera.md): `camera` is
/// `"deltalab"` (the DeltaLab camera), a camera file path or a dict of a camera file's keys;
/// without it, the camera table of the robot file (or the `camera` key of the robot dict),
/// else the DeltaLab camera for the DeltaLab robot. The command line's `--robot` and
/// `--camera`.
pub fn robot_and_camera(
    robot: Option<&Bound<'_, PyAny>>,
    camera: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Robot, Camera)> {
    let (robot, table, name) = match source(robot, "robot")? {
        None => (Robot::deltalab(), None, "deltalab".to_string()),
        Some(Source::Spec(spec)) => {
            let (r, c) = Robot::from_spec_with_camera(&spec).or_value_error()?;
            (r, c, spec)
        }
        Some(Source::Json(json)) => {
            let r = Robot::from_str_with_format(&json, Some("json")).or_value_error()?;
            let has_camera = serde_json::from_str::<serde_json::Value>(&json)
                .is_ok_and(|v| v.get("camera").is_some());
            let c = has_camera
                .then(|| Camera::from_str_with_format(&json, Some("json")))
                .transpose()
                .or_value_error()?;
            (r, c, "given as a dict".to_string())
        }
    };
    let camera = match source(camera, "camera")? {
        Some(Source::Spec(spec)) => Camera::from_spec(&spec).or_value_error()?,
        Some(Source::Json(json)) => {
            Camera::from_str_with_format(&json, Some("json")).or_value_error()?
        }
        None => match table {
            Some(c) => c,
            None if name.eq_ignore_ascii_case("deltalab") => Camera::deltalab(),
            None => {
                return Err(value_error(format!(
                    "no camera: give --camera FILE (or --camera deltalab), or a [camera] table in the robot file {name}"
                )));
            }
        },
    };
    Ok((robot, camera))
}

/// The camera and edge noise of `simulate` (the directions measured from noisy limbs,
/// docs/camera.md): `None` without `camera`, where `sigma_px` and `points` are refused as
/// the command line refuses them.
pub fn camera_noise(
    robot: Option<&Bound<'_, PyAny>>,
    camera: Option<&Bound<'_, PyAny>>,
    sigma_px: Option<f64>,
    points: Option<i64>,
) -> PyResult<Option<(Camera, EdgeNoise)>> {
    use legsight_solver::camera::{DEFAULT_POINTS, DEFAULT_SIGMA_PX};
    let Some(camera) = given(camera) else {
        refuse_without_camera(&[
            ("--sigma-px", sigma_px.is_some()),
            ("--points", points.is_some()),
        ])?;
        return Ok(None);
    };
    let (_, camera) = robot_and_camera(robot, Some(camera))?;
    let points = match points {
        None => DEFAULT_POINTS,
        Some(p) if p >= 2 => usize::try_from(p).unwrap_or(usize::MAX),
        Some(p) => {
            return Err(value_error(format!("--points must be at least 2, got {p}")));
        }
    };
    let noise = edge_noise(sigma_px.unwrap_or(DEFAULT_SIGMA_PX), points)?;
    Ok(Some((camera, noise)))
}

/// The command line's refusal of the first camera setting given without a camera.
fn refuse_without_camera(flags: &[(&str, bool)]) -> PyResult<()> {
    match flags.iter().find(|(_, is_given)| *is_given) {
        Some((flag, _)) => Err(value_error(format!(
            "{flag} needs --camera (deltalab or a camera file)"
        ))),
        None => Ok(()),
    }
}

/// The camera error model of `accuracy` and `select` (the k-sigma ellipses of the direction
/// covariances, docs/camera.md): [`camera_noise`] and `k_sigma`; `None` without `camera`.
pub fn camera_model(
    robot: Option<&Bound<'_, PyAny>>,
    camera: Option<&Bound<'_, PyAny>>,
    sigma_px: Option<f64>,
    points: Option<i64>,
    k_sigma: Option<f64>,
) -> PyResult<Option<(Camera, CameraErrorModel)>> {
    use legsight_solver::camera::accuracy::DEFAULT_K_SIGMA;
    if given(camera).is_none() {
        refuse_without_camera(&[
            ("--sigma-px", sigma_px.is_some()),
            ("--points", points.is_some()),
            ("--k-sigma", k_sigma.is_some()),
        ])?;
        return Ok(None);
    }
    let Some((camera, noise)) = camera_noise(robot, camera, sigma_px, points)? else {
        return Ok(None);
    };
    let k = k_sigma.unwrap_or(DEFAULT_K_SIGMA);
    if !(k.is_finite() && k > 0.0) {
        return Err(value_error(format!(
            "--k-sigma must be finite and positive, got {k}"
        )));
    }
    let model = CameraErrorModel::new(noise, k).or_value_error()?;
    Ok(Some((camera, model)))
}

/// The edge-noise model of `sigma_px` (finite, non-negative) and `points` per limb.
pub fn edge_noise(sigma_px: f64, points: usize) -> PyResult<EdgeNoise> {
    if !sigma_px.is_finite() || sigma_px < 0.0 {
        return Err(value_error(format!(
            "--sigma-px must be finite and non-negative, got {sigma_px}"
        )));
    }
    EdgeNoise::new(sigma_px, points).or_value_error()
}

/// A leg set: `"1,2,4"` or a sequence of 1-based leg numbers.
pub fn legs(obj: &Bound<'_, PyAny>) -> PyResult<LegSet> {
    if let Some(s) = text(obj) {
        return LegSet::parse(&s).or_value_error();
    }
    let numbers: Vec<i64> = obj
        .extract()
        .map_err(|_| type_error("legs", "a str such as '1,2,4' or a sequence of ints", obj))?;
    LegSet::from_one_based(&numbers).or_value_error()
}

/// Exactly three legs; `refusal(n)` is the command's message for a set of `n` legs.
pub fn triple(obj: &Bound<'_, PyAny>, refusal: impl Fn(usize) -> String) -> PyResult<LegTriple> {
    let set = legs(obj)?;
    set.as_triple()
        .ok_or_else(|| value_error(refusal(set.len())))
}

/// Numbers joined by commas, as they would be typed on the command line.
fn joined(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// A pose: `"x,y,z"`, `"x,y,z,qw,qx,qy,qz"` or a sequence of 3 or 7 numbers. `flag` is the
/// command-line flag the message names (`--from`), or `None` for a flag the command line does
/// not name (`--pose`).
pub fn pose(obj: &Bound<'_, PyAny>, flag: Option<&str>) -> PyResult<Pose> {
    let parsed = if let Some(s) = text(obj) {
        Pose::parse(&s)
    } else {
        let v: Vec<f64> = obj.extract().map_err(|_| {
            type_error(
                flag.unwrap_or("pose"),
                "a str 'x,y,z[,qw,qx,qy,qz]' or a sequence of 3 or 7 numbers",
                obj,
            )
        })?;
        match v.len() {
            3 => Pose::try_from_parts([v[0], v[1], v[2]], [1.0, 0.0, 0.0, 0.0]),
            7 => Pose::try_from_parts([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]),
            _ => Pose::parse(&joined(&v)),
        }
    };
    match flag {
        Some(f) => parsed.context(f),
        None => parsed.or_value_error(),
    }
}

/// Three observed directions: `"ux,uy,uz;ux,uy,uz;ux,uy,uz"` or a (3, 3) array-like, one row
/// per leg in the order of the legs. Only the shape is checked here; the solver checks norms.
pub fn directions(obj: &Bound<'_, PyAny>) -> PyResult<[Vector3<f64>; 3]> {
    let dirs: Vec<Vector3<f64>> = if let Some(s) = text(obj) {
        legsight_solver::legs::parse_directions(&s).or_value_error()?
    } else {
        let rows: Vec<Vec<f64>> = obj.extract().map_err(|_| {
            type_error(
                "directions",
                "a str 'ux,uy,uz;...' or a (3, 3) array of numbers",
                obj,
            )
        })?;
        rows.iter()
            .map(|r| match r.as_slice() {
                [x, y, z] => Ok(Vector3::new(*x, *y, *z)),
                _ => Err(value_error(SolverError::InvalidDirection(format!(
                    "a direction needs 3 components, got {} in '{}'",
                    r.len(),
                    joined(r)
                )))),
            })
            .collect::<PyResult<_>>()?
    };
    match dirs.as_slice() {
        [a, b, c] => Ok([*a, *b, *c]),
        _ => Err(value_error(format!(
            "expected 3 directions (one per leg), got {}",
            dirs.len()
        ))),
    }
}

/// Observed limbs: `"a,b,c;a,b,c|a,b,c;a,b,c|a,b,c;a,b,c"` or a (3, 2, 3) array-like, the two
/// pixel lines `a u + b v + c = 0` of each of three legs in the order of the legs. An array is
/// read as its text form, so that a refusal is the command line's.
pub fn limbs(obj: &Bound<'_, PyAny>) -> PyResult<[[[f64; 3]; 2]; 3]> {
    let text_form = match text(obj) {
        Some(s) => s,
        None => {
            let legs: Vec<Vec<Vec<f64>>> = obj.extract().map_err(|_| {
                type_error(
                    "limbs",
                    "a str 'a,b,c;a,b,c|...' or a (3, 2, 3) array of numbers",
                    obj,
                )
            })?;
            legs.iter()
                .map(|leg| {
                    leg.iter()
                        .map(|line| joined(line))
                        .collect::<Vec<_>>()
                        .join(";")
                })
                .collect::<Vec<_>>()
                .join("|")
        }
    };
    let parsed = legsight_solver::camera::parse_limbs(&text_form).or_value_error()?;
    match parsed.as_slice() {
        [a, b, c] => Ok([*a, *b, *c]),
        _ => Err(value_error(format!(
            "--limbs needs the limbs of 3 legs, got {}",
            parsed.len()
        ))),
    }
}

/// A grid axis: `"min:max:n"` or a sequence `(min, max, n)`; `flag` is `--x` or `--y`.
pub fn axis(obj: &Bound<'_, PyAny>, flag: &str) -> PyResult<GridAxis> {
    if let Some(s) = text(obj) {
        return GridAxis::parse(&s).context(flag);
    }
    let (min, max, n): (f64, f64, i64) = obj.extract().map_err(|_| {
        type_error(
            flag.trim_start_matches('-'),
            "a str 'min:max:n' or a tuple (min, max, n)",
            obj,
        )
    })?;
    let n = usize::try_from(n).map_err(|_| {
        with_context(
            flag,
            format!("invalid parameter: '{n}' is not a point count in range '{min}:{max}:{n}'"),
        )
    })?;
    GridAxis::new(min, max, n).context(flag)
}

/// A fixed orientation of a map: `None` (identity), `"qw,qx,qy,qz"` or 4 numbers.
pub fn orientation(obj: Option<&Bound<'_, PyAny>>) -> PyResult<UnitQuaternion<f64>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(UnitQuaternion::identity());
    };
    let q: Vec<f64> = if let Some(s) = text(obj) {
        s.split(',')
            .map(|p| {
                p.trim().parse::<f64>().map_err(|e| {
                    value_error(format!(
                        "'{}' is not a number in --orientation '{s}': {e}",
                        p.trim()
                    ))
                })
            })
            .collect::<PyResult<_>>()?
    } else {
        obj.extract().map_err(|_| {
            type_error(
                "orientation",
                "a str 'qw,qx,qy,qz' or a sequence of 4 numbers",
                obj,
            )
        })?
    };
    match q.as_slice() {
        [w, x, y, z] => Ok(Pose::try_from_parts([0.0; 3], [*w, *x, *y, *z])
            .or_value_error()?
            .orientation),
        _ => Err(value_error(format!(
            "--orientation needs qw,qx,qy,qz, got {} numbers",
            q.len()
        ))),
    }
}

/// The observation path `servo` or `pose-line` with the gain `lam` (finite and positive).
pub fn path(path: &str, lam: f64) -> PyResult<PathKind> {
    if !(lam.is_finite() && lam > 0.0) {
        return Err(value_error(format!(
            "--lambda must be finite and positive, got {lam}"
        )));
    }
    match path {
        "servo" => Ok(PathKind::Servo { lambda: lam }),
        "pose-line" => Ok(PathKind::PoseLine),
        other => Err(value_error(format!(
            "unknown path '{other}' (expected servo or pose-line)"
        ))),
    }
}

/// The cone half angle `phi_deg` in radians (finite and positive).
pub fn phi(phi_deg: f64) -> PyResult<f64> {
    if !(phi_deg.is_finite() && phi_deg > 0.0) {
        return Err(value_error(format!(
            "--phi-deg must be finite and positive, got {phi_deg}"
        )));
    }
    Ok(phi_deg.to_radians())
}

/// Leg-set sizes: `"3,4"` or a sequence of ints, each 3 to 6, repeats dropped.
pub fn sizes(obj: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    let numbers: Vec<i64> = if let Some(s) = text(obj) {
        s.split(',')
            .map(|p| {
                // Parsed as the command line does (unsigned): `-3` is not a size.
                p.trim()
                    .parse::<usize>()
                    .map(|k| i64::try_from(k).unwrap_or(i64::MAX))
                    .map_err(|e| {
                        value_error(format!(
                            "'{}' is not a leg-set size in --sizes '{s}': {e}",
                            p.trim()
                        ))
                    })
            })
            .collect::<PyResult<_>>()?
    } else if let Ok(k) = obj.extract::<i64>() {
        vec![k]
    } else {
        obj.extract()
            .map_err(|_| type_error("sizes", "a str '3,4' or a sequence of ints", obj))?
    };
    let mut out = Vec::new();
    for k in numbers {
        if !(3..=6).contains(&k) {
            return Err(value_error(format!(
                "leg-set sizes must be 3 to 6, got {k}"
            )));
        }
        let k = k as usize;
        if !out.contains(&k) {
            out.push(k);
        }
    }
    if out.is_empty() {
        return Err(value_error("no leg-set size requested"));
    }
    Ok(out)
}
