//! Python arguments to library values: robots, leg sets, poses, directions, grid axes, paths.
//!
//! Each argument takes the command line's text form (`"1,2,4"`, `"x,y,z"`, `"-0.15:0.15:101"`)
//! or its natural Python form (a sequence of numbers, a numpy array, a dict for a robot), and a
//! refusal carries the command line's message for the same input.

use crate::error::{OrValueError, value_error, with_context};
use legsight_solver::map::GridAxis;
use legsight_solver::track::PathKind;
use legsight_solver::{LegSet, LegTriple, Pose, Robot, SolverError};
use nalgebra::{UnitQuaternion, Vector3};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Deepest nesting of a robot dict (a robot file is three levels deep).
const MAX_DEPTH: usize = 16;

/// The text of `obj` when it is a `str`.
fn text(obj: &Bound<'_, PyAny>) -> Option<String> {
    obj.cast::<PyString>().ok().map(|s| s.to_string())
}

/// A `TypeError` naming what an argument accepts and what it got.
fn type_error(what: &str, accepts: &str, obj: &Bound<'_, PyAny>) -> PyErr {
    let got = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    PyTypeError::new_err(format!("{what} must be {accepts}, got {got}"))
}

/// A robot: `None` or `"deltalab"` (the paper's robot), a robot file path (`str` or
/// `os.PathLike`, TOML or JSON), or a dict of the robot file's keys (`base` + `platform`,
/// `legs` or `symmetric`, optional `leg_range`), read exactly as a JSON robot file.
pub fn robot(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Robot> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Robot::deltalab());
    };
    if let Some(spec) = text(obj) {
        return Robot::from_spec(&spec).or_value_error();
    }
    if obj.hasattr("__fspath__")? {
        let path: String = obj.call_method0("__fspath__")?.extract()?;
        return Robot::from_spec(&path).or_value_error();
    }
    if obj.cast::<PyDict>().is_ok() {
        let value = to_json(obj, 0)?;
        return Robot::from_str_with_format(&value.to_string(), Some("json")).or_value_error();
    }
    Err(type_error(
        "robot",
        "'deltalab', a robot file path or a dict",
        obj,
    ))
}

/// A Python value (dict, list, tuple, numpy array, number, bool, str, None) as JSON.
fn to_json(obj: &Bound<'_, PyAny>, depth: usize) -> PyResult<serde_json::Value> {
    use serde_json::Value;
    let bad = |m: String| value_error(format!("invalid robot: {m}"));
    if depth > MAX_DEPTH {
        return Err(bad("robot dict nested too deeply".into()));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if obj.cast::<PyBool>().is_ok() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.cast::<PyInt>().is_ok() {
        if let Ok(v) = obj.extract::<i64>() {
            return Ok(Value::from(v));
        }
        return Ok(Value::from(obj.extract::<f64>()?));
    }
    if obj.cast::<PyFloat>().is_ok() {
        let v: f64 = obj.extract()?;
        return serde_json::Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| bad(format!("robot dict holds the non-finite number {v}")));
    }
    if let Some(s) = text(obj) {
        return Ok(Value::String(s));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key = text(&k).ok_or_else(|| bad("robot dict keys must be strings".into()))?;
            map.insert(key, to_json(&v, depth + 1)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let items: Vec<Bound<'_, PyAny>> = obj.try_iter()?.collect::<PyResult<_>>()?;
        return items
            .iter()
            .map(|v| to_json(v, depth + 1))
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array);
    }
    if obj.hasattr("tolist")? {
        // numpy arrays and numpy scalars.
        return to_json(&obj.call_method0("tolist")?, depth + 1);
    }
    Err(type_error(
        "a robot dict value",
        "a number, list or dict",
        obj,
    ))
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
