//! `accuracy` and `accuracy_map`: the maximal pose errors of eq. 15 at one pose and over an
//! `(x, y)` grid (Fig. 4).

use crate::error::{OrValueError, value_error};
use crate::files::{check_output, write_csv};
use crate::inputs;
use crate::out::{dict, grid_dict, json_f64, set_locus};
use legsight_solver::camera::accuracy::{CameraAccuracy, camera_accuracy};
use legsight_solver::map::{GridAxis, LOCUS_THRESHOLD, MapSpec, accuracy_map as solve_map};
use legsight_solver::{accuracy as acc, singularity};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

mod camera_map;
use camera_map::{EyeArgs, MapArgs};

/// Largest map (points in all), as on the command line.
const MAX_POINTS: usize = 10_000_000;

/// Maximal pose errors (eq. 15) at one pose for 3 to 6 observed legs.
///
/// The document of ``legsight accuracy --json``: each observed direction lies within a cone
/// of half angle ``phi_deg`` (degrees) about its true value, or with ``camera`` within the
/// k-sigma ellipse of its direction covariance through the camera (docs/camera.md).
///
/// Parameters
/// ----------
/// legs : 3 to 6 observed legs. pose : the pose.
/// phi_deg : observation cone half angle (degrees), without ``camera``.
/// robot : ``"deltalab"``, a robot file path or a dict of its keys.
/// camera : ``"deltalab"``, a camera file path or a dict of its keys.
/// sigma_px : edge noise (px, default 0.1), points : edge points per limb (default 50),
///     k_sigma : ``k`` of the k-sigma ellipses (default 3); with ``camera`` only.
///
/// Returns
/// -------
/// dict with keys ``max_position_error_m``, ``max_orientation_error_rad`` (the true maxima,
/// first order), ``bound_position_m``, ``bound_orientation_rad`` (guaranteed bounds),
/// ``singularity_distance``, ``singular``, ``near_singular``, ``min_leg_length_m``,
/// ``legs``, ``phi_deg`` (None with ``camera``). Errors are None at a Type 2 singularity
/// (unbounded). With ``camera`` also ``position_std_m``, ``orientation_std_rad`` (1-sigma
/// spreads of the controller), ``weighted_position_std_m``,
/// ``weighted_orientation_std_rad`` (of the weighted controller, 4 to 6 legs, else None),
/// ``observable``, ``kappa_max``, ``camera_legs`` (dicts ``leg``, ``observable``, ``kappa``,
/// ``sigma_in_image_rad``, ``sigma_depth_rad``), ``k_sigma``, ``sigma_px``, ``points``.
///
/// Raises
/// ------
/// ValueError : a bad leg set, pose, robot, ``phi_deg``, camera or camera setting.
#[pyfunction]
#[pyo3(signature = (legs, pose, phi_deg=0.01, robot=None, camera=None, sigma_px=None, points=None, k_sigma=None), text_signature = "(legs, pose, phi_deg=0.01, robot='deltalab', camera=None, sigma_px=None, points=None, k_sigma=None)")]
#[allow(clippy::too_many_arguments)]
pub fn accuracy<'py>(
    // One parameter per keyword, as PyO3 takes them: functions sharing keywords (robot,
    // camera, ...) have headers of the same shape.
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    pose: &Bound<'py, PyAny>,
    phi_deg: f64,
    robot: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
    sigma_px: Option<f64>,
    points: Option<i64>,
    k_sigma: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot_given = robot;
    let robot = inputs::robot(robot)?;
    let legs = inputs::legs(legs)?;
    let pose = inputs::pose(pose, None)?;
    let phi = inputs::phi(phi_deg)?;
    let sing = py
        .detach(|| singularity::analyse(&robot, &legs, &pose))
        .or_value_error()?;
    let model = inputs::camera_model(robot_given, camera, sigma_px, points, k_sigma)?;
    let (a, through) = py
        .detach(|| match &model {
            None => acc::accuracy(&robot, &legs, &pose, phi).map(|a| (a, None)),
            Some((camera, m)) => camera_accuracy(&robot, camera, &legs, &pose, m)
                .map(|c| (c.as_cone_record(), Some(c))),
        })
        .or_value_error()?;
    let d = dict(py);
    d.set_item("max_position_error_m", json_f64(a.max_position_error))?;
    d.set_item(
        "max_orientation_error_rad",
        json_f64(a.max_orientation_error),
    )?;
    d.set_item("bound_position_m", json_f64(a.bound_position))?;
    d.set_item("bound_orientation_rad", json_f64(a.bound_orientation))?;
    d.set_item("singularity_distance", json_f64(a.singularity_distance))?;
    d.set_item("singular", a.singular)?;
    d.set_item("near_singular", a.near_singular)?;
    d.set_item("min_leg_length_m", json_f64(sing.min_leg_length))?;
    d.set_item("legs", legs.one_based())?;
    match (&through, &model) {
        (Some(c), Some((_, m))) => {
            d.set_item("phi_deg", py.None())?;
            camera_keys(py, &d, c, m.noise().points)?;
        }
        _ => d.set_item("phi_deg", json_f64(phi_deg))?,
    }
    Ok(d)
}

/// The keys `accuracy --camera` adds (also those of each set of `select --camera`).
pub fn camera_keys(
    py: Python<'_>,
    d: &Bound<'_, PyDict>,
    c: &CameraAccuracy,
    points: usize,
) -> PyResult<()> {
    d.set_item("position_std_m", json_f64(c.figures.position_std))?;
    d.set_item("orientation_std_rad", json_f64(c.figures.orientation_std))?;
    d.set_item(
        "weighted_position_std_m",
        c.weighted.and_then(|w| json_f64(w.0)),
    )?;
    d.set_item(
        "weighted_orientation_std_rad",
        c.weighted.and_then(|w| json_f64(w.1)),
    )?;
    d.set_item("observable", c.observable)?;
    d.set_item("kappa_max", json_f64(c.kappa_max))?;
    let legs = PyList::empty(py);
    for l in &c.legs {
        let x = dict(py);
        x.set_item("leg", l.leg + 1)?;
        x.set_item("observable", l.observable)?;
        x.set_item("kappa", json_f64(l.kappa))?;
        x.set_item("sigma_in_image_rad", l.sigma_in_image)?;
        x.set_item("sigma_depth_rad", l.sigma_depth)?;
        legs.append(x)?;
    }
    d.set_item("camera_legs", legs)?;
    d.set_item("k_sigma", c.k_sigma)?;
    d.set_item("sigma_px", c.sigma_px)?;
    d.set_item("points", points)?;
    Ok(())
}

/// The accuracy map (eq. 15) over an (x, y) grid at height ``z`` (Fig. 4), through the cones
/// or through a camera, over the platform or over the camera's eye.
///
/// The document of ``legsight map --json`` (``map --camera --json`` with ``camera``) and the
/// grids. Computed on all cores with the GIL released.
///
/// Parameters
/// ----------
/// legs : 3 to 6 observed legs.
/// z : height of the platform origin (m); required unless ``over="camera"``.
/// x, y : grid axes ``"min:max:n"`` or ``(min, max, n)`` (n values, ends included; default
///     ``"-0.15:0.15:101"``, with ``over="camera"`` ``"-2:2:41"``).
/// orientation : fixed platform orientation ``"qw,qx,qy,qz"`` or 4 numbers (default
///     identity).
/// phi_deg : observation cone half angle (degrees), without ``camera``.
/// csv : also write the grid as CSV here (columns ``x,y,max_position_error_m,
///     max_orientation_error_rad,singularity_distance``, with ``camera`` also
///     ``position_std_m,kappa_max,observable``).
/// robot : ``"deltalab"``, a robot file path or a dict.
/// camera : ``"deltalab"``, a camera file path or a dict: each leg's error region is the
///     k-sigma ellipse of its direction covariance through the camera (docs/camera.md).
/// sigma_px : edge noise (px, default 0.1), points : edge points per limb (default 50),
///     k_sigma : ``k`` of the k-sigma ellipses (default 3); with ``camera`` only.
/// over : ``"platform"`` (the platform origin moves over the grid) or ``"camera"`` (the
///     camera's eye moves, the platform at ``pose``; with ``camera`` only).
/// pose : the platform pose of ``over="camera"``.
/// eye_z : height of the eye for ``over="camera"`` (m; default the camera's own).
/// target : the point the camera looks at for ``over="camera"``, ``"x,y,z"`` or 3 numbers
///     (default the centre of the six legs' midpoints at ``pose``).
///
/// Returns
/// -------
/// dict with keys ``legs``, ``z``, ``phi_deg``, ``nx``, ``ny``, ``points``,
/// ``min_max_position_error_m``, ``max_max_position_error_m``, ``singular_points``,
/// ``undefined_points``, ``locus_cells``, ``csv``, ``png`` (always None: draw with
/// matplotlib), and ``grid``: ``x`` (nx,), ``y`` (ny,), and (ny, nx) arrays
/// ``max_position_error_m``, ``max_orientation_error_rad`` (inf at a Type 2 singularity,
/// NaN where the legs are undefined), ``singularity_distance``, ``det_sign`` (sign of
/// det H for three legs, else 0) and ``locus`` (bool: on the singularity locus).
/// With ``camera`` the keys of ``map --camera --json``: ``legs``, ``over``, ``z``,
/// ``pose`` (7,), ``eye_z``, ``target`` (3,) (None when not used), ``k_sigma``,
/// ``sigma_px``, ``points_per_limb``, ``nx``, ``ny``, ``points``,
/// ``min_max_position_error_m``, ``max_max_position_error_m`` (over observable points),
/// ``best`` (dict ``x``, ``y``, ``max_position_error_m``, ``position_std_m``,
/// ``kappa_max`` of the smallest error, or None), ``unobservable_points``,
/// ``large_kappa_points``, ``large_kappa``, ``singular_points``, ``undefined_points``,
/// ``locus_cells`` (None over the camera), ``csv``, ``png``; ``grid`` then also has
/// ``position_std_m``, ``kappa_max`` and ``observable`` (bool) (errors inf where a leg is
/// not observable, NaN where the scene cannot be built), ``x``, ``y`` those of the eye over
/// the camera, and ``locus`` only over the platform.
///
/// Raises
/// ------
/// ValueError : a bad leg set, axis, orientation, ``z``, ``phi_deg``, robot, CSV path,
/// camera, camera setting, ``over``, ``pose``, ``eye_z`` or ``target``.
#[pyfunction]
#[pyo3(signature = (legs, z=None, x=None, y=None, orientation=None,
                    phi_deg=0.01, csv=None, robot=None, camera=None, sigma_px=None,
                    points=None, k_sigma=None, over="platform", pose=None, eye_z=None,
                    target=None),
       text_signature = "(legs, z=None, x=None, y=None, orientation=None, phi_deg=0.01, csv=None, robot='deltalab', camera=None, sigma_px=None, points=None, k_sigma=None, over='platform', pose=None, eye_z=None, target=None)")]
#[allow(clippy::too_many_arguments)]
pub fn accuracy_map<'py>(
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    z: Option<f64>,
    x: Option<&Bound<'py, PyAny>>,
    y: Option<&Bound<'py, PyAny>>,
    orientation: Option<&Bound<'py, PyAny>>,
    phi_deg: f64,
    csv: Option<std::path::PathBuf>,
    robot: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
    sigma_px: Option<f64>,
    points: Option<i64>,
    k_sigma: Option<f64>,
    over: &str,
    pose: Option<&Bound<'py, PyAny>>,
    eye_z: Option<f64>,
    target: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot_given = robot;
    let robot = inputs::robot(robot)?;
    let pose = inputs::given(pose);
    let target = inputs::given(target);
    if let Some((camera, model)) =
        inputs::camera_model(robot_given, camera, sigma_px, points, k_sigma)?
    {
        let eye = EyeArgs {
            over,
            pose,
            eye_z,
            target,
        };
        let args = MapArgs {
            legs,
            z,
            x,
            y,
            orientation,
            csv,
        };
        return camera_map::map(py, &robot, &camera, model, &args, &eye);
    }
    for (flag, given) in [
        ("--over camera", over != "platform"),
        ("--pose", pose.is_some()),
        ("--eye-z", eye_z.is_some()),
        ("--target", target.is_some()),
    ] {
        if given {
            return Err(value_error(format!(
                "{flag} needs --camera (deltalab or a camera file)"
            )));
        }
    }
    let legs = inputs::legs(legs)?;
    let phi = inputs::phi(phi_deg)?;
    let z = height(z)?;
    let (xa, ya) = grid(x, y, (-0.15, 0.15, 101), csv.as_deref())?;
    let spec = MapSpec {
        legs,
        z,
        orientation: inputs::orientation(orientation)?,
        x: xa,
        y: ya,
        phi,
    };
    let map = py
        .detach(|| solve_map(&robot, &spec, None))
        .or_value_error()?;
    if let Some(path) = &csv {
        write_csv(path, |w| map.write_csv(w))?;
    }
    let pe: Vec<f64> = map.points.iter().map(|p| p.max_position_error).collect();
    let finite: Vec<f64> = pe.iter().copied().filter(|v| v.is_finite()).collect();
    let min = finite.iter().copied().reduce(f64::min);
    let max = finite.iter().copied().reduce(f64::max);
    let locus = map.locus(LOCUS_THRESHOLD);
    let d = dict(py);
    d.set_item("legs", spec.legs.one_based())?;
    d.set_item("z", z)?;
    d.set_item("phi_deg", phi_deg)?;
    d.set_item("nx", xa.n)?;
    d.set_item("ny", ya.n)?;
    d.set_item("points", map.points.len())?;
    d.set_item("min_max_position_error_m", min)?;
    d.set_item("max_max_position_error_m", max)?;
    d.set_item(
        "singular_points",
        pe.iter().filter(|v| v.is_infinite()).count(),
    )?;
    d.set_item("undefined_points", pe.iter().filter(|v| v.is_nan()).count())?;
    d.set_item("locus_cells", locus.len())?;
    d.set_item("csv", csv.as_ref().map(|p| p.display().to_string()))?;
    d.set_item("png", py.None())?;
    let grid = grid_dict(
        py,
        &xa.values(),
        &ya.values(),
        &map.points,
        &[
            ("max_position_error_m", |p| p.max_position_error),
            ("max_orientation_error_rad", |p| p.max_orientation_error),
            ("singularity_distance", |p| p.singularity_distance),
            ("det_sign", |p| p.det_sign),
        ],
    )?;
    set_locus(&grid, (xa.n, ya.n), &locus)?;
    d.set_item("grid", grid)?;
    Ok(d)
}

/// `z`: required and finite.
pub(crate) fn height(z: Option<f64>) -> PyResult<f64> {
    let Some(z) = z else {
        return Err(value_error(
            "--z is required (the height of the platform origin)",
        ));
    };
    if !z.is_finite() {
        return Err(value_error(format!("--z must be finite, got {z}")));
    }
    Ok(z)
}

/// The axes `x`, `y` (each `default` when absent), bounded in size; the CSV path is checked
/// here too, before any work is done, as on the command line.
pub(crate) fn grid(
    x: Option<&Bound<'_, PyAny>>,
    y: Option<&Bound<'_, PyAny>>,
    default: (f64, f64, usize),
    csv: Option<&std::path::Path>,
) -> PyResult<(GridAxis, GridAxis)> {
    let default_axis = GridAxis::new(default.0, default.1, default.2).or_value_error()?;
    let xa = x.map_or(Ok(default_axis), |o| inputs::axis(o, "--x"))?;
    let ya = y.map_or(Ok(default_axis), |o| inputs::axis(o, "--y"))?;
    if xa.n.saturating_mul(ya.n) > MAX_POINTS {
        return Err(value_error(format!(
            "a grid of {} x {} points is too large (at most {MAX_POINTS} points in all)",
            xa.n, ya.n
        )));
    }
    if let Some(path) = csv {
        check_output(path)?;
    }
    Ok((xa, ya))
}
