//! The six-leg geometry of a GS platform for its own forward geometry.
//!
//! [`crate::Robot`] also checks what the hidden 3-UPS model needs (no collinear platform
//! triangle among the 20 leg triples); the GS forward geometry does not, and the robots it must
//! recognise as architecturally singular (the Griffis-Duffy platform: joints at the vertices
//! and edge midpoints of two triangles) have collinear triples. [`GsPlatform`] therefore has
//! its own, weaker validation and reads the same robot files.

use super::error::{GsError, GsResult};
use crate::camera::model::read_bounded;
use crate::error::SolverError;
use crate::pose::Pose;
use crate::robot::{Robot, RobotFile, SIZE_RANGE};
use nalgebra::Vector3;
use std::path::Path;

/// Relative distance (to the robot size) under which two attachment points coincide.
pub const COINCIDENCE: f64 = 1e-9;

/// A GS platform: base points `A_n` and platform-frame points `B_n`, `n = 1..6`.
#[derive(Debug, Clone, PartialEq)]
pub struct GsPlatform {
    base: [Vector3<f64>; 6],
    platform: [Vector3<f64>; 6],
    leg_range: Option<(f64, f64)>,
}

fn size_of(base: &[Vector3<f64>; 6], platform: &[Vector3<f64>; 6]) -> f64 {
    base.iter()
        .chain(platform.iter())
        .map(|v| v.norm())
        .fold(0.0, f64::max)
}

/// The leg lengths of Dietmaier's instance ([`GsPlatform::dietmaier`]), which has 40 real
/// assembly modes.
pub const DIETMAIER_LENGTHS: [f64; 6] = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071];

impl GsPlatform {
    /// Dietmaier's platform (Dietmaier 1998: `A_1 = B_1 = 0`), whose forward geometry has 40
    /// real solutions for the lengths [`DIETMAIER_LENGTHS`]: the reference instance of the
    /// tests, the benchmarks and docs/gs.md.
    pub fn dietmaier() -> Self {
        let base = [
            [0.0, 0.0, 0.0],
            [1.107915, 0.0, 0.0],
            [0.549094, 0.756063, 0.0],
            [0.735077, -0.223935, 0.525991],
            [0.514188, -0.526063, -0.368418],
            [0.590473, 0.094733, -0.205018],
        ];
        let platform = [
            [0.0, 0.0, 0.0],
            [0.542805, 0.0, 0.0],
            [0.956919, -0.528915, 0.0],
            [0.665885, -0.353482, 1.402538],
            [0.478359, 1.158742, 0.107672],
            [-0.137087, -0.235121, 0.353913],
        ];
        Self::new(base.map(Vector3::from), platform.map(Vector3::from))
            .expect("Dietmaier's platform is valid")
    }

    /// A platform from its attachment points, validated: all coordinates finite, the size
    /// (largest distance of a point from its frame origin) within [`SIZE_RANGE`], not all base
    /// points and not all platform points at one place, and no two legs with both ends in
    /// common (the same leg twice).
    pub fn new(base: [Vector3<f64>; 6], platform: [Vector3<f64>; 6]) -> GsResult<Self> {
        for (n, v) in base.iter().chain(platform.iter()).enumerate() {
            if v.iter().any(|c| !c.is_finite()) {
                let which = if n < 6 { "base" } else { "platform" };
                return Err(GsError::InvalidRobot(format!(
                    "{which} point of leg {} is not finite",
                    n % 6 + 1
                )));
            }
        }
        let l = size_of(&base, &platform);
        if !(SIZE_RANGE.0..=SIZE_RANGE.1).contains(&l) {
            return Err(GsError::InvalidRobot(format!(
                "robot size {l:.3e} m is out of range ({:e} to {:e} m)",
                SIZE_RANGE.0, SIZE_RANGE.1
            )));
        }
        let tol = COINCIDENCE * l;
        let spread =
            |pts: &[Vector3<f64>; 6]| pts.iter().map(|p| (p - pts[0]).norm()).fold(0.0, f64::max);
        if spread(&base) <= tol {
            return Err(GsError::InvalidRobot("all six base points coincide".into()));
        }
        if spread(&platform) <= tol {
            return Err(GsError::InvalidRobot(
                "all six platform points coincide".into(),
            ));
        }
        for i in 0..6 {
            for j in i + 1..6 {
                if (base[i] - base[j]).norm() <= tol && (platform[i] - platform[j]).norm() <= tol {
                    return Err(GsError::InvalidRobot(format!(
                        "legs {} and {} join the same two points",
                        i + 1,
                        j + 1
                    )));
                }
            }
        }
        Ok(Self {
            base,
            platform,
            leg_range: None,
        })
    }

    /// The platform of a [`Robot`] (with its leg range).
    pub fn from_robot(robot: &Robot) -> Self {
        Self {
            base: *robot.base_points(),
            platform: *robot.platform_points(),
            leg_range: robot.leg_range(),
        }
    }

    /// The DeltaLab robot of the paper.
    pub fn deltalab() -> Self {
        Self::from_robot(&Robot::deltalab())
    }

    /// A platform from a parsed robot file (any of its three forms); the leg range is kept.
    pub fn from_robot_file(file: &RobotFile) -> GsResult<Self> {
        let range = file.leg_range.map(|r| (r[0], r[1]));
        let forms = [
            file.legs.is_some(),
            file.symmetric.is_some(),
            file.base.is_some() || file.platform.is_some(),
        ];
        if forms.iter().filter(|f| **f).count() != 1 {
            return Err(GsError::InvalidRobot(
                "robot file needs exactly one of `legs`, `[symmetric]`, `base` + `platform`".into(),
            ));
        }
        if let Some(params) = &file.symmetric {
            return Ok(Self::from_robot(&Robot::symmetric(params, range)?));
        }
        let (base, platform): (Vec<[f64; 3]>, Vec<[f64; 3]>) =
            match (&file.legs, &file.base, &file.platform) {
                (Some(legs), _, _) => legs.iter().map(|l| (l.base, l.platform)).unzip(),
                (None, Some(b), Some(p)) => (b.clone(), p.clone()),
                _ => {
                    return Err(GsError::InvalidRobot(
                        "robot file gives `base` without `platform` or the reverse".into(),
                    ));
                }
            };
        if base.len() != 6 || platform.len() != 6 {
            return Err(GsError::InvalidRobot(format!(
                "a Gough-Stewart platform has 6 legs, got {} base and {} platform points",
                base.len(),
                platform.len()
            )));
        }
        let arr =
            |v: &[[f64; 3]]| -> [Vector3<f64>; 6] { core::array::from_fn(|i| Vector3::from(v[i])) };
        let mut p = Self::new(arr(&base), arr(&platform))?;
        if let Some((lo, hi)) = range {
            if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi) {
                return Err(GsError::InvalidRobot(format!(
                    "leg range [{lo}, {hi}] must satisfy 0 <= min < max, finite"
                )));
            }
            p.leg_range = Some((lo, hi));
        }
        Ok(p)
    }

    /// Parses a robot file's text (TOML, or JSON when it starts with `{`).
    pub fn from_text(text: &str) -> GsResult<Self> {
        let file: RobotFile = if text.trim_start().starts_with('{') {
            serde_json::from_str(text)
                .map_err(|e| GsError::InvalidRobot(format!("malformed JSON robot file: {e}")))?
        } else {
            toml::from_str(text).map_err(|e| {
                let msg = e.to_string();
                let first = msg.lines().next().unwrap_or("").trim().to_string();
                GsError::InvalidRobot(format!("malformed TOML robot file: {first}"))
            })?
        };
        Self::from_robot_file(&file)
    }

    /// `deltalab` or the path of a robot file (read at most
    /// [`crate::robot::MAX_ROBOT_FILE_BYTES`] bytes).
    pub fn from_spec(spec: &str) -> GsResult<Self> {
        if spec.eq_ignore_ascii_case("deltalab") {
            return Ok(Self::deltalab());
        }
        let (text, _) = read_bounded(Path::new(spec), "robot file", SolverError::InvalidRobot)?;
        Self::from_text(&text)
    }

    /// Base point `A_n` (0-based leg index).
    pub fn base_point(&self, leg: usize) -> Vector3<f64> {
        self.base[leg]
    }

    /// Platform point `B_n` in the platform frame (0-based leg index).
    pub fn platform_point(&self, leg: usize) -> Vector3<f64> {
        self.platform[leg]
    }

    /// The leg range, if any.
    pub fn leg_range(&self) -> Option<(f64, f64)> {
        self.leg_range
    }

    /// The size `L`: the largest distance of an attachment point from its frame origin.
    pub fn scale(&self) -> f64 {
        size_of(&self.base, &self.platform)
    }

    /// Inverse geometry: the leg lengths `q_n = |p + R B_n - A_n|` at a pose.
    pub fn lengths(&self, pose: &Pose) -> [f64; 6] {
        core::array::from_fn(|n| (pose.transform_point(&self.platform[n]) - self.base[n]).norm())
    }

    /// The same platform described in other frames: base points `T_b(A_n)`, platform points
    /// `T_p(B_n)` for rigid maps given as poses (a pose `P` of the platform in the old frames
    /// becomes `T_b P T_p^-1`).
    pub fn transformed(&self, base_frame: &Pose, platform_frame: &Pose) -> GsResult<Self> {
        let mut p = Self::new(
            self.base.map(|a| base_frame.transform_point(&a)),
            self.platform.map(|b| platform_frame.transform_point(&b)),
        )?;
        p.leg_range = self.leg_range;
        Ok(p)
    }
}

/// Validates six leg lengths: finite and positive.
pub fn check_lengths(lengths: &[f64]) -> GsResult<[f64; 6]> {
    let arr: [f64; 6] = lengths.try_into().map_err(|_| {
        GsError::InvalidLengths(format!(
            "a Gough-Stewart platform has 6 legs, got {} lengths",
            lengths.len()
        ))
    })?;
    for (n, l) in arr.iter().enumerate() {
        if !l.is_finite() {
            return Err(GsError::InvalidLengths(format!(
                "length of leg {} is not finite ({l})",
                n + 1
            )));
        }
        if *l <= 0.0 {
            return Err(GsError::InvalidLengths(format!(
                "length of leg {} must be positive, got {l}",
                n + 1
            )));
        }
        if *l > 1e7 {
            return Err(GsError::InvalidLengths(format!(
                "length of leg {} is out of range ({l:e} m)",
                n + 1
            )));
        }
    }
    Ok(arr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        let r = GsPlatform::deltalab();
        assert!((r.scale() - 0.27).abs() < 1e-12);
        let b = *Robot::deltalab().base_points();
        let p = *Robot::deltalab().platform_points();
        let mut bad = p;
        bad[3] = bad[0];
        let mut badb = b;
        badb[3] = badb[0];
        assert!(GsPlatform::new(b, bad).is_ok());
        assert!(
            GsPlatform::new(badb, bad)
                .unwrap_err()
                .to_string()
                .contains("legs 1 and 4")
        );
        assert!(GsPlatform::new([b[0]; 6], p).is_err());
        let mut nan = b;
        nan[2].x = f64::NAN;
        assert!(
            GsPlatform::new(nan, p)
                .unwrap_err()
                .to_string()
                .contains("leg 3")
        );
        assert!(check_lengths(&[0.4; 5]).is_err());
        assert!(check_lengths(&[0.4; 7]).is_err());
        assert!(check_lengths(&[0.4, 0.4, -1.0, 0.4, 0.4, 0.4]).is_err());
        assert!(check_lengths(&[0.4, 0.4, f64::NAN, 0.4, 0.4, 0.4]).is_err());
        assert!(check_lengths(&[0.4; 6]).is_ok());
    }
}
