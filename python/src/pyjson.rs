//! Python values as JSON: a robot, camera or plan given as a dict is read exactly as the
//! command line reads the same keys from a JSON file.
//!
//! Accepted: dicts with `str` keys, lists, tuples, numpy arrays and scalars (through
//! `tolist`), ints, finite floats, bools, `str` and `None`. A non-finite float, a non-`str` key
//! or nesting deeper than [`MAX_DEPTH`] is a `ValueError` naming the dict's kind (`invalid
//! robot: ...`); a value of another type is a `TypeError`.

use crate::error::{type_error, value_error};
use crate::inputs::text;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyTuple};
use serde_json::Value;

/// Deepest nesting of a dict (a robot file with a camera table is four levels deep).
pub const MAX_DEPTH: usize = 16;

/// The prefix of a refusal for a dict of kind `what`: `invalid robot`, `invalid camera`, or
/// `plan file` (the plan document's own prefix).
fn prefix(what: &str) -> String {
    match what {
        "plan" => "plan file".into(),
        _ => format!("invalid {what}"),
    }
}

/// `obj` (a dict of kind `what`: `robot`, `camera` or `plan`) as a JSON value.
pub fn to_json(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    value(obj, 0, what)
}

/// One value at nesting `depth`.
fn value(obj: &Bound<'_, PyAny>, depth: usize, what: &str) -> PyResult<Value> {
    let bad = |m: String| value_error(format!("{}: {m}", prefix(what)));
    if depth > MAX_DEPTH {
        return Err(bad(format!("{what} dict nested too deeply")));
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
            .ok_or_else(|| bad(format!("{what} dict holds the non-finite number {v}")));
    }
    if let Some(s) = text(obj) {
        return Ok(Value::String(s));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key = text(&k).ok_or_else(|| bad(format!("{what} dict keys must be strings")))?;
            map.insert(key, value(&v, depth + 1, what)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let items: Vec<Bound<'_, PyAny>> = obj.try_iter()?.collect::<PyResult<_>>()?;
        return items
            .iter()
            .map(|v| value(v, depth + 1, what))
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array);
    }
    if obj.hasattr("tolist")? {
        // numpy arrays and numpy scalars.
        return value(&obj.call_method0("tolist")?, depth + 1, what);
    }
    Err(type_error(
        &format!("a {what} dict value"),
        "a number, list or dict",
        obj,
    ))
}
