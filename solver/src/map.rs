//! Accuracy maps: the maximal position and orientation errors of eq. 15 and the singularity
//! distance over an `(x, y)` grid at fixed `z` and orientation (the paper's Fig. 4).
//!
//! The grid is computed in parallel (rayon, one task per grid row). Values are honest about
//! where the model breaks down:
//! - `NaN` (all three values) where the observed legs are undefined: a Type 1 singularity
//!   (some observed leg of zero length), where inverse geometry fails;
//! - `+inf` errors where the reduced Jacobian is rank deficient (Type 2 singularity, singularity
//!   distance below [`TYPE2_TOLERANCE`](crate::singularity::TYPE2_TOLERANCE)); the distance is
//!   then still given.
//!
//! The leg range is *not* applied: the map covers the whole grid, as in Fig. 4.

use crate::accuracy::{ErrorBlocks, cone_radius, error_blocks, max_norm_over_discs};
use crate::error::{Result, SolverError};
use crate::legs::LegSet;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::singularity::analyse;
use nalgebra::{UnitQuaternion, Vector3};
use rayon::prelude::*;
use std::io::Write;

/// Singularity distance under which a grid point is drawn on the locus.
pub const LOCUS_THRESHOLD: f64 = 1e-3;

/// A uniform grid axis `min:max:n` (`n` values from `min` to `max` inclusive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridAxis {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (at least 1; with 1 only `min` is used).
    pub n: usize,
}

impl GridAxis {
    /// A validated axis: finite ends with `min < max` and `n >= 1`.
    pub fn new(min: f64, max: f64, n: usize) -> Result<Self> {
        if !min.is_finite() || !max.is_finite() {
            return Err(SolverError::InvalidParameter(format!(
                "grid range {min}:{max} must be finite"
            )));
        }
        if min >= max {
            return Err(SolverError::InvalidParameter(format!(
                "grid range {min}:{max} is empty (need min < max)"
            )));
        }
        if n == 0 {
            return Err(SolverError::InvalidParameter(
                "grid needs at least one point per axis (n = 0)".into(),
            ));
        }
        if n > 100_000 {
            return Err(SolverError::InvalidParameter(format!(
                "grid of {n} points per axis is too large (at most 100000)"
            )));
        }
        Ok(Self { min, max, n })
    }

    /// Parses `a:b:n`, e.g. `-0.15:0.15:101`.
    ///
    /// ```
    /// use legsight_solver::map::GridAxis;
    /// let g = GridAxis::parse("-0.15:0.15:101").unwrap();
    /// assert_eq!(g.n, 101);
    /// assert!((g.value(50) - 0.0).abs() < 1e-15);
    /// assert!(GridAxis::parse("0.1:0.1:5").is_err() && GridAxis::parse("0:1:0").is_err());
    /// assert!(GridAxis::parse("0:1").is_err() && GridAxis::parse("0:x:3").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self> {
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(SolverError::InvalidParameter(format!(
                "grid range '{text}' must be min:max:n"
            )));
        }
        let num = |s: &str| -> Result<f64> {
            s.parse::<f64>().map_err(|_| {
                SolverError::InvalidParameter(format!("'{s}' is not a number in range '{text}'"))
            })
        };
        let n: usize = parts[2].parse().map_err(|_| {
            SolverError::InvalidParameter(format!(
                "'{}' is not a point count in range '{text}'",
                parts[2]
            ))
        })?;
        Self::new(num(parts[0])?, num(parts[1])?, n)
    }

    /// The `i`-th value `min + i (max - min) / (n - 1)`.
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.n - 1) as f64
        }
    }

    /// All values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.value(i)).collect()
    }
}

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// Observed legs (3 to 6).
    pub legs: LegSet,
    /// Height of the platform origin (m).
    pub z: f64,
    /// Fixed platform orientation.
    pub orientation: UnitQuaternion<f64>,
    /// `x` axis of the grid (m).
    pub x: GridAxis,
    /// `y` axis of the grid (m).
    pub y: GridAxis,
    /// Cone half angle `phi` (rad).
    pub phi: f64,
}

impl MapSpec {
    /// The Fig. 4 setting for `legs`: `z = 0.4`, identity orientation, `x, y` in
    /// `-0.15:0.15:101`, `phi = 0.01 deg`.
    pub fn fig4(legs: LegSet) -> Self {
        let axis = GridAxis {
            min: -0.15,
            max: 0.15,
            n: 101,
        };
        Self {
            legs,
            z: 0.4,
            orientation: UnitQuaternion::identity(),
            x: axis,
            y: axis,
            phi: 0.01f64.to_radians(),
        }
    }
}

/// One grid point of a map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    /// `x` (m).
    pub x: f64,
    /// `y` (m).
    pub y: f64,
    /// Maximal position error (m): `NaN` where IK fails, `+inf` at a Type 2 singularity.
    pub max_position_error: f64,
    /// Maximal orientation error (rad), same conventions.
    pub max_orientation_error: f64,
    /// Singularity distance in `[0, 1]` (`NaN` where IK fails).
    pub singularity_distance: f64,
    /// Sign of `det H` for three legs (+1/-1; 0 when undefined or for more legs).
    pub det_sign: f64,
}

/// A computed map: points in row-major order (`y` outer, `x` inner).
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyMap {
    /// What was mapped.
    pub spec: MapSpec,
    /// `spec.x.n * spec.y.n` points, index `iy * nx + ix`.
    pub points: Vec<MapPoint>,
}

fn map_point(robot: &Robot, spec: &MapSpec, rho: f64, x: f64, y: f64) -> MapPoint {
    let pose = Pose::new(Vector3::new(x, y, spec.z), spec.orientation);
    let nan = MapPoint {
        x,
        y,
        max_position_error: f64::NAN,
        max_orientation_error: f64::NAN,
        singularity_distance: f64::NAN,
        det_sign: 0.0,
    };
    let Ok(report) = analyse(robot, &spec.legs, &pose) else {
        return nan;
    };
    if report.type1 {
        return nan;
    }
    let det_sign = report.det_h.map_or(0.0, f64::signum);
    let blocks: Option<ErrorBlocks> = match error_blocks(robot, &spec.legs, &pose) {
        Ok(b) => b,
        Err(_) => return nan,
    };
    let (ex, ew, distance) = match blocks {
        None => (f64::INFINITY, f64::INFINITY, report.distance),
        Some(b) => {
            let px = max_norm_over_discs(&b.position[..b.k]).map_or(f64::NAN, |m| m.value);
            let pw = max_norm_over_discs(&b.orientation[..b.k]).map_or(f64::NAN, |m| m.value);
            (rho * px, rho * pw, b.singularity_distance)
        }
    };
    MapPoint {
        x,
        y,
        max_position_error: ex,
        max_orientation_error: ew,
        singularity_distance: distance,
        det_sign,
    }
}

/// Computes the map of `spec` in parallel. `progress`, when given, is called once per finished
/// grid row (from worker threads) with the number of rows just finished (1).
///
/// ```
/// use legsight_solver::{LegSet, Robot, map::{GridAxis, MapSpec, accuracy_map}};
/// let mut spec = MapSpec::fig4(LegSet::parse("1,3,5").unwrap());
/// spec.x = GridAxis::new(-0.1, 0.1, 5).unwrap();
/// spec.y = GridAxis::new(-0.1, 0.1, 4).unwrap();
/// let map = accuracy_map(&Robot::deltalab(), &spec, None).unwrap();
/// assert_eq!(map.points.len(), 20);
/// assert!(map.points.iter().all(|p| p.max_position_error > 0.0));
/// ```
pub fn accuracy_map(
    robot: &Robot,
    spec: &MapSpec,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<AccuracyMap> {
    let rho = cone_radius(spec.phi)?;
    if !spec.z.is_finite() {
        return Err(SolverError::InvalidParameter(format!(
            "map height z = {} must be finite",
            spec.z
        )));
    }
    // Re-validate the axes (the fields are public).
    let xa = GridAxis::new(spec.x.min, spec.x.max, spec.x.n)?;
    let ya = GridAxis::new(spec.y.min, spec.y.max, spec.y.n)?;
    let xs = xa.values();
    let rows: Vec<Vec<MapPoint>> = (0..ya.n)
        .into_par_iter()
        .map(|iy| {
            let y = ya.value(iy);
            let row: Vec<MapPoint> = xs
                .iter()
                .map(|&x| map_point(robot, spec, rho, x, y))
                .collect();
            if let Some(p) = progress {
                p(1);
            }
            row
        })
        .collect();
    Ok(AccuracyMap {
        spec: spec.clone(),
        points: rows.into_iter().flatten().collect(),
    })
}

impl AccuracyMap {
    /// The point at grid indices `(ix, iy)`.
    pub fn at(&self, ix: usize, iy: usize) -> &MapPoint {
        &self.points[iy * self.spec.x.n + ix]
    }

    /// Writes the CSV: header `x,y,max_position_error_m,max_orientation_error_rad,
    /// singularity_distance`, then one row per grid point (`y` outer, `x` inner). Non-finite
    /// values are written `NaN` and `inf`.
    pub fn write_csv<W: Write>(&self, w: W) -> Result<()> {
        write_grid_csv(
            w,
            "x,y,max_position_error_m,max_orientation_error_rad,singularity_distance",
            &self.points,
            |w, p| {
                writeln!(
                    w,
                    "{},{},{:e},{:e},{:e}",
                    p.x, p.y, p.max_position_error, p.max_orientation_error, p.singularity_distance
                )
            },
        )
    }

    /// Grid cells on the singularity locus: for three legs, points where `det H` changes sign
    /// towards a right or upper neighbour (the locus passes between them) or is zero; for every
    /// set, points whose singularity distance is below `threshold` or where errors are infinite.
    pub fn locus(&self, threshold: f64) -> Vec<(usize, usize)> {
        locus_cells(
            (self.spec.x.n, self.spec.y.n),
            |ix, iy| {
                let p = self.at(ix, iy);
                (p.singularity_distance, p.det_sign, p.max_position_error)
            },
            threshold,
        )
    }
}

/// Writes a grid's CSV: the `header` line, then one line per point as `row` writes it, in
/// the order of `points`; an I/O error is a [`SolverError::Output`].
pub(crate) fn write_grid_csv<W: Write, P>(
    mut w: W,
    header: &str,
    points: &[P],
    mut row: impl FnMut(&mut W, &P) -> std::io::Result<()>,
) -> Result<()> {
    let io = |e: std::io::Error| SolverError::Output(format!("writing CSV: {e}"));
    writeln!(w, "{header}").map_err(io)?;
    for p in points {
        row(&mut w, p).map_err(io)?;
    }
    w.flush().map_err(io)
}

/// The cells of an `nx x ny` grid on the singularity locus, from each cell's
/// `(singularity distance, sign of det H, maximal error)`: a cell is on it when its distance
/// is below `threshold`, its error infinite, or `det H` changes sign towards its right or upper
/// neighbour.
pub fn locus_cells(
    (nx, ny): (usize, usize),
    cell: impl Fn(usize, usize) -> (f64, f64, f64),
    threshold: f64,
) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let (distance, sign, error) = cell(ix, iy);
            let mut on = distance < threshold || error.is_infinite();
            let flips = |(_, s, _): (f64, f64, f64)| sign * s < 0.0;
            if ix + 1 < nx && flips(cell(ix + 1, iy)) {
                on = true;
            }
            if iy + 1 < ny && flips(cell(ix, iy + 1)) {
                on = true;
            }
            if on {
                out.push((ix, iy));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accuracy::accuracy;

    #[test]
    fn map_matches_pointwise_accuracy() {
        let robot = Robot::deltalab();
        let mut spec = MapSpec::fig4(LegSet::parse("1,2,5").unwrap());
        spec.x = GridAxis::new(-0.1, 0.1, 7).unwrap();
        spec.y = GridAxis::new(-0.12, 0.08, 5).unwrap();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let count = |n: usize| {
            calls.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        };
        let map = accuracy_map(&robot, &spec, Some(&count)).unwrap();
        assert_eq!(calls.into_inner(), 5);
        assert_eq!(map.points.len(), 35);
        let p = map.at(3, 2);
        assert!(p.x.abs() < 1e-15 && p.y == spec.y.value(2));
        let pose = Pose::from_position(p.x, p.y, 0.4);
        let a = accuracy(&robot, &spec.legs, &pose, spec.phi).unwrap();
        assert_eq!(p.max_position_error, a.max_position_error);
        assert_eq!(p.max_orientation_error, a.max_orientation_error);
        assert_eq!(p.singularity_distance, a.singularity_distance);
        let mut csv = Vec::new();
        map.write_csv(&mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert_eq!(text.lines().count(), 36);
        assert!(text.starts_with("x,y,max_position_error_m,"));
    }

    #[test]
    fn fig4_125_has_a_locus_and_135_is_smoother() {
        let robot = Robot::deltalab();
        let mut a = MapSpec::fig4(LegSet::parse("1,2,5").unwrap());
        a.x = GridAxis::new(-0.15, 0.15, 31).unwrap();
        a.y = a.x;
        let mut b = a.clone();
        b.legs = LegSet::parse("1,3,5").unwrap();
        let ma = accuracy_map(&robot, &a, None).unwrap();
        let mb = accuracy_map(&robot, &b, None).unwrap();
        // Fig. 4: {1,2,5} is crossed by the Type 2 locus in the central window, {1,3,5} is not.
        let central = |m: &AccuracyMap| {
            m.locus(1e-3)
                .into_iter()
                .filter(|&(ix, iy)| {
                    let p = m.at(ix, iy);
                    p.x.abs() <= 0.1 && p.y.abs() <= 0.1
                })
                .count()
        };
        assert!(central(&ma) > 5, "{}", central(&ma));
        assert_eq!(central(&mb), 0);
    }

    #[test]
    fn bad_maps_are_refused() {
        let robot = Robot::deltalab();
        let mut spec = MapSpec::fig4(LegSet::parse("1,2,5").unwrap());
        spec.phi = 0.0;
        assert!(accuracy_map(&robot, &spec, None).is_err());
        spec.phi = 1e-4;
        spec.x.n = 0;
        assert!(accuracy_map(&robot, &spec, None).is_err());
        spec.x = GridAxis::new(0.0, 0.1, 3).unwrap();
        spec.z = f64::NAN;
        assert!(accuracy_map(&robot, &spec, None).is_err());
        assert!(GridAxis::parse("0.2:0.1:3").is_err());
        assert!(GridAxis::parse("a:0.1:3").is_err());
        assert!(GridAxis::parse("0:0.1:-3").is_err());
        assert!(GridAxis::parse("0:inf:3").is_err());
    }

    #[test]
    fn type1_points_are_nan() {
        // A grid through the point where leg 1's platform point sits on its base point.
        let robot = Robot::deltalab();
        let p = robot.base_point(0) - robot.platform_point(0);
        let mut spec = MapSpec::fig4(LegSet::parse("1,2,3").unwrap());
        spec.z = p.z;
        spec.x = GridAxis::new(p.x, p.x + 0.1, 2).unwrap();
        spec.y = GridAxis::new(p.y, p.y + 0.1, 2).unwrap();
        let map = accuracy_map(&robot, &spec, None).unwrap();
        assert!(map.at(0, 0).max_position_error.is_nan());
        assert!(map.at(1, 1).max_position_error.is_finite());
    }
}
