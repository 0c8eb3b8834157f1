//! Gough-Stewart platform geometry: six legs joining base points `A_n` (U joints) to platform
//! points `^eB_n` (S joints), an optional leg range, the DeltaLab preset and robot files.

use crate::error::{Result, SolverError};
use crate::legs::{LEG_COUNT, LegSet};
use nalgebra::Vector3;
use serde::Deserialize;
use std::path::Path;

/// Relative tolerance under which two attachment points count as the same point and a platform
/// triangle counts as collinear (relative to the robot's size squared).
pub const DEGENERACY_TOLERANCE: f64 = 1e-9;

/// Accepted robot sizes (m, largest distance of an attachment point from the origin): outside
/// this range the tolerances underflow or the leg norms overflow.
pub const SIZE_RANGE: (f64, f64) = (1e-6, 1e6);

/// A six-leg Gough-Stewart platform.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    base: [Vector3<f64>; LEG_COUNT],
    platform: [Vector3<f64>; LEG_COUNT],
    leg_range: Option<(f64, f64)>,
    scale: f64,
}

/// Parameters of a symmetric robot built with the DeltaLab pairing (see [`Robot::symmetric`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SymmetricParams {
    /// Base radius `R_b` (m).
    pub base_radius: f64,
    /// Platform radius `R_e` (m).
    pub platform_radius: f64,
    /// Base half angle `alpha` (deg).
    pub base_half_angle_deg: f64,
    /// Platform half angle `beta` (deg).
    pub platform_half_angle_deg: f64,
}

impl SymmetricParams {
    /// The DeltaLab robot of the paper: `R_b = 0.27`, `R_e = 0.195`, `alpha = 4.25 deg`,
    /// `beta = 5.885 deg`.
    pub const DELTALAB: SymmetricParams = SymmetricParams {
        base_radius: 0.27,
        platform_radius: 0.195,
        base_half_angle_deg: 4.25,
        platform_half_angle_deg: 5.885,
    };
}

/// Largest robot file read (bytes).
pub const MAX_ROBOT_FILE_BYTES: u64 = 1 << 20;

/// DeltaLab leg range `[0.345, 0.485]` m.
pub const DELTALAB_LEG_RANGE: (f64, f64) = (0.345, 0.485);

impl Robot {
    /// A robot from explicit attachment points, validated (see [`Robot::validate`]).
    pub fn new(
        base: [Vector3<f64>; LEG_COUNT],
        platform: [Vector3<f64>; LEG_COUNT],
        leg_range: Option<(f64, f64)>,
    ) -> Result<Self> {
        let scale = base
            .iter()
            .chain(platform.iter())
            .map(|v| v.norm())
            .fold(0.0, f64::max);
        let robot = Self {
            base,
            platform,
            leg_range,
            scale,
        };
        robot.validate()?;
        Ok(robot)
    }

    /// The DeltaLab robot of the paper with its leg range.
    ///
    /// ```
    /// use legsight_solver::Robot;
    /// let r = Robot::deltalab();
    /// assert_eq!(r.leg_range(), Some((0.345, 0.485)));
    /// assert!((r.base_point(0).norm() - 0.27).abs() < 1e-15);
    /// ```
    pub fn deltalab() -> Self {
        Self::symmetric(&SymmetricParams::DELTALAB, Some(DELTALAB_LEG_RANGE))
            .expect("the DeltaLab preset is valid")
    }

    /// A symmetric robot: for `k = 0, 1, 2` and 0-based `j = 2k, 2k+1`,
    /// `A_j = R_b (cos(2k pi/3 -/+ alpha), sin(2k pi/3 -/+ alpha), 0)` and platform point
    /// `P_j = R_e (cos((2k+1) pi/3 -/+ beta), sin((2k+1) pi/3 -/+ beta), 0)`;
    /// leg `n` (1-based) joins `A_{n-1}` to `P_{(n-2) mod 6}` (the DeltaLab pairing, docs/cli.md).
    pub fn symmetric(params: &SymmetricParams, leg_range: Option<(f64, f64)>) -> Result<Self> {
        let vals = [
            params.base_radius,
            params.platform_radius,
            params.base_half_angle_deg,
            params.platform_half_angle_deg,
        ];
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::InvalidRobot(
                "symmetric parameters must be finite".into(),
            ));
        }
        if params.base_radius <= 0.0 || params.platform_radius <= 0.0 {
            return Err(SolverError::InvalidRobot(
                "symmetric radii must be positive".into(),
            ));
        }
        let alpha = params.base_half_angle_deg.to_radians();
        let beta = params.platform_half_angle_deg.to_radians();
        let third = 2.0 * std::f64::consts::PI / 3.0;
        let mut a = [Vector3::zeros(); LEG_COUNT];
        let mut p = [Vector3::zeros(); LEG_COUNT];
        for k in 0..3 {
            let ca = k as f64 * third;
            let cp = (2 * k + 1) as f64 * std::f64::consts::PI / 3.0;
            for (s, sign) in [(0usize, -1.0), (1usize, 1.0)] {
                let j = 2 * k + s;
                let ta = ca + sign * alpha;
                let tp = cp + sign * beta;
                a[j] = Vector3::new(ta.cos(), ta.sin(), 0.0) * params.base_radius;
                p[j] = Vector3::new(tp.cos(), tp.sin(), 0.0) * params.platform_radius;
            }
        }
        let mut platform = [Vector3::zeros(); LEG_COUNT];
        for (n, slot) in platform.iter_mut().enumerate() {
            // 0-based leg n joins A_n to P_{(n - 1) mod 6}.
            *slot = p[(n + LEG_COUNT - 1) % LEG_COUNT];
        }
        Self::new(a, platform, leg_range)
    }

    /// Checks the description: all coordinates finite, base points pairwise distinct, platform
    /// points pairwise distinct, no collinear platform triangle for any of the 20 leg triples
    /// (`|(P_b - P_a) x (P_c - P_a)| > tol * L^2`, `L` the robot size, within [`SIZE_RANGE`]),
    /// and a leg range with `0 <= min < max`, finite.
    pub fn validate(&self) -> Result<()> {
        for (n, v) in self.base.iter().enumerate() {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(SolverError::InvalidRobot(format!(
                    "base point of leg {} is not finite",
                    n + 1
                )));
            }
        }
        for (n, v) in self.platform.iter().enumerate() {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(SolverError::InvalidRobot(format!(
                    "platform point of leg {} is not finite",
                    n + 1
                )));
            }
        }
        let l = self.scale;
        if l <= 0.0 {
            return Err(SolverError::InvalidRobot(
                "all attachment points are at the origin".into(),
            ));
        }
        if !(SIZE_RANGE.0..=SIZE_RANGE.1).contains(&l) {
            return Err(SolverError::InvalidRobot(format!(
                "robot size {l:.3e} m is out of range (attachment points {:e} to {:e} m from the origin)",
                SIZE_RANGE.0, SIZE_RANGE.1
            )));
        }
        for a in 0..LEG_COUNT {
            for b in a + 1..LEG_COUNT {
                if (self.base[a] - self.base[b]).norm() <= DEGENERACY_TOLERANCE * l {
                    return Err(SolverError::InvalidRobot(format!(
                        "base points of legs {} and {} coincide",
                        a + 1,
                        b + 1
                    )));
                }
                if (self.platform[a] - self.platform[b]).norm() <= DEGENERACY_TOLERANCE * l {
                    return Err(SolverError::InvalidRobot(format!(
                        "platform points of legs {} and {} coincide",
                        a + 1,
                        b + 1
                    )));
                }
            }
        }
        for set in LegSet::all_of_size(3)? {
            let [a, b, c] = set.as_triple().expect("triple").0;
            let area2 = (self.platform[b] - self.platform[a])
                .cross(&(self.platform[c] - self.platform[a]))
                .norm();
            if area2 <= 1e3 * DEGENERACY_TOLERANCE * l * l {
                return Err(SolverError::InvalidRobot(format!(
                    "platform points of legs {set} are collinear"
                )));
            }
        }
        if let Some((lo, hi)) = self.leg_range
            && !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi)
        {
            return Err(SolverError::InvalidRobot(format!(
                "leg range [{lo}, {hi}] must be finite with 0 <= min < max"
            )));
        }
        Ok(())
    }

    /// Base point `A_n` (0-based leg index).
    pub fn base_point(&self, leg: usize) -> Vector3<f64> {
        self.base[leg]
    }

    /// Platform point `^eB_n` in the platform frame (0-based leg index).
    pub fn platform_point(&self, leg: usize) -> Vector3<f64> {
        self.platform[leg]
    }

    /// All base points.
    pub fn base_points(&self) -> &[Vector3<f64>; LEG_COUNT] {
        &self.base
    }

    /// All platform points (platform frame).
    pub fn platform_points(&self) -> &[Vector3<f64>; LEG_COUNT] {
        &self.platform
    }

    /// The leg range `[min, max]` (m), when known.
    pub fn leg_range(&self) -> Option<(f64, f64)> {
        self.leg_range
    }

    /// The same robot with another leg range.
    pub fn with_leg_range(mut self, leg_range: Option<(f64, f64)>) -> Result<Self> {
        self.leg_range = leg_range;
        self.validate()?;
        Ok(self)
    }

    /// Characteristic length `L` (m): the largest distance of an attachment point from its frame
    /// origin. Used to make tolerances and measures dimensionally homogeneous.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Whether a length lies in the leg range (always true without a range).
    pub fn length_in_range(&self, q: f64) -> bool {
        match self.leg_range {
            Some((lo, hi)) => q >= lo && q <= hi,
            None => true,
        }
    }

    /// Parses a robot file in TOML or JSON (see [`RobotFile`]); `hint` may name the format
    /// (`"toml"` or `"json"`), otherwise JSON is tried when the text starts with `{`.
    pub fn from_str_with_format(text: &str, hint: Option<&str>) -> Result<Self> {
        parse_robot_file(text, hint)?.build()
    }

    /// `deltalab` (the preset, no camera) or a robot file, with the camera of the file's
    /// `[camera]` table when it has one.
    pub fn from_spec_with_camera(spec: &str) -> Result<(Self, Option<crate::camera::Camera>)> {
        if spec.eq_ignore_ascii_case("deltalab") {
            return Ok((Self::deltalab(), None));
        }
        let (text, hint) = crate::camera::model::read_bounded(
            Path::new(spec),
            "robot file",
            SolverError::InvalidRobot,
        )?;
        let file = parse_robot_file(&text, hint)?;
        Ok((file.build()?, file.build_camera()?))
    }

    /// Reads a robot file (TOML, or JSON when the extension is `.json` or the text is a JSON object).
    pub fn from_file(path: &Path) -> Result<Self> {
        // Bounded read: a robot file is about 1 kB; `--robot /dev/zero` must not eat the memory.
        let (text, hint) =
            crate::camera::model::read_bounded(path, "robot file", SolverError::InvalidRobot)?;
        Self::from_str_with_format(&text, hint)
    }

    /// `deltalab` (the preset) or a path to a robot file.
    pub fn from_spec(spec: &str) -> Result<Self> {
        if spec.eq_ignore_ascii_case("deltalab") {
            Ok(Self::deltalab())
        } else {
            Self::from_file(Path::new(spec))
        }
    }
}

/// Parses the text of a robot file (no validation of the geometry).
fn parse_robot_file(text: &str, hint: Option<&str>) -> Result<RobotFile> {
    let is_json = match hint {
        Some("json") => true,
        Some("toml") => false,
        _ => text.trim_start().starts_with('{'),
    };
    let file: RobotFile = if is_json {
        serde_json::from_str(text)
            .map_err(|e| SolverError::InvalidRobot(format!("malformed JSON robot file: {e}")))?
    } else {
        toml::from_str(text).map_err(|e| {
            let msg = e.to_string();
            let first = msg.lines().next().unwrap_or("").trim().to_string();
            let detail = msg.lines().last().unwrap_or("").trim().to_string();
            SolverError::InvalidRobot(format!("malformed TOML robot file: {first} {detail}"))
        })?
    };
    Ok(file)
}

/// One leg of an explicit robot file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegEntry {
    /// Base point `[x, y, z]` (m, base frame).
    #[serde(deserialize_with = "exact")]
    pub base: [f64; 3],
    /// Platform point `[x, y, z]` (m, platform frame).
    #[serde(deserialize_with = "exact")]
    pub platform: [f64; 3],
}

// Fixed-size arrays read through `Vec<f64>` with an exact length check: the TOML reader would
// otherwise drop extra numbers (`leg_range = [0.1, 0.3, 0.5]`) without a word.
pub(crate) fn to_exact<E: serde::de::Error, const N: usize>(
    v: Vec<f64>,
) -> std::result::Result<[f64; N], E> {
    let n = v.len();
    v.try_into()
        .map_err(|_| E::invalid_length(n, &format!("an array of {N} numbers").as_str()))
}

pub(crate) fn exact<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> std::result::Result<[f64; N], D::Error> {
    to_exact(Vec::<f64>::deserialize(d)?)
}

pub(crate) fn opt_exact<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> std::result::Result<Option<[f64; N]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?
        .map(to_exact)
        .transpose()
}

fn opt_points<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<Vec<[f64; 3]>>, D::Error> {
    Option::<Vec<Vec<f64>>>::deserialize(d)?
        .map(|points| points.into_iter().map(to_exact).collect())
        .transpose()
}

/// The robot file format, in TOML or JSON. Exactly one of three forms:
/// `legs = [{ base = [x,y,z], platform = [x,y,z] }, ...]` (6 entries), a `[symmetric]` table, or
/// `base = [[x,y,z] x6]` with `platform = [[x,y,z] x6]` (the form of batch lines); plus an
/// optional `leg_range = [min, max]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    /// Explicit legs.
    pub legs: Option<Vec<LegEntry>>,
    /// Symmetric parameters.
    pub symmetric: Option<SymmetricParams>,
    /// Base points (array form).
    #[serde(default, deserialize_with = "opt_points")]
    pub base: Option<Vec<[f64; 3]>>,
    /// Platform points (array form).
    #[serde(default, deserialize_with = "opt_points")]
    pub platform: Option<Vec<[f64; 3]>>,
    /// Leg range `[min, max]` (m).
    #[serde(default, deserialize_with = "opt_exact")]
    pub leg_range: Option<[f64; 2]>,
    /// A camera observing the robot (the keys of a camera file, [`crate::camera`]), read by
    /// [`crate::camera::Camera::from_file`] and [`RobotFile::build_camera`].
    pub camera: Option<crate::camera::CameraFile>,
}

impl RobotFile {
    /// Builds and validates the camera of the file's `camera` table, when it has one.
    pub fn build_camera(&self) -> Result<Option<crate::camera::Camera>> {
        self.camera.as_ref().map(|c| c.build()).transpose()
    }

    /// Builds and validates the robot (and validates the `camera` table, when there is one:
    /// a robot file with a bad camera is refused whichever command reads it).
    pub fn build(&self) -> Result<Robot> {
        self.build_camera()?;
        let range = self.leg_range.map(|r| (r[0], r[1]));
        let forms = [
            self.legs.is_some(),
            self.symmetric.is_some(),
            self.base.is_some() || self.platform.is_some(),
        ];
        match forms.iter().filter(|f| **f).count() {
            0 => {
                return Err(SolverError::InvalidRobot(
                    "robot file needs `legs`, `[symmetric]` or `base` + `platform`".into(),
                ));
            }
            1 => {}
            _ => {
                return Err(SolverError::InvalidRobot(
                    "robot file must use only one of `legs`, `[symmetric]`, `base` + `platform`"
                        .into(),
                ));
            }
        }
        if let Some(params) = &self.symmetric {
            return Robot::symmetric(params, range);
        }
        let (base, platform): (Vec<[f64; 3]>, Vec<[f64; 3]>) = if let Some(legs) = &self.legs {
            legs.iter().map(|l| (l.base, l.platform)).unzip()
        } else {
            let base = self.base.clone().ok_or_else(|| {
                SolverError::InvalidRobot("`platform` is given without `base`".into())
            })?;
            let platform = self.platform.clone().ok_or_else(|| {
                SolverError::InvalidRobot("`base` is given without `platform`".into())
            })?;
            (base, platform)
        };
        if base.len() != LEG_COUNT || platform.len() != LEG_COUNT {
            return Err(SolverError::InvalidRobot(format!(
                "a Gough-Stewart platform has 6 legs, got {} base and {} platform points",
                base.len(),
                platform.len()
            )));
        }
        let to_arr = |v: &[[f64; 3]]| -> [Vector3<f64>; LEG_COUNT] {
            std::array::from_fn(|i| Vector3::from(v[i]))
        };
        Robot::new(to_arr(&base), to_arr(&platform), range)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn deltalab_pairing() {
        let r = Robot::deltalab();
        // leg 1 = A_0 - P_5 and leg 2 = A_1 - P_0 (the DeltaLab pairing).
        let beta = 5.885f64.to_radians();
        let p5 = Vector3::new(
            (5.0 * std::f64::consts::PI / 3.0 + beta).cos(),
            (5.0 * std::f64::consts::PI / 3.0 + beta).sin(),
            0.0,
        ) * 0.195;
        assert_relative_eq!(r.platform_point(0), p5, epsilon = 1e-15);
        let p0 = Vector3::new(
            (std::f64::consts::PI / 3.0 - beta).cos(),
            (std::f64::consts::PI / 3.0 - beta).sin(),
            0.0,
        ) * 0.195;
        assert_relative_eq!(r.platform_point(1), p0, epsilon = 1e-15);
        let a0 = Vector3::new(
            (-4.25f64.to_radians()).cos(),
            (-4.25f64.to_radians()).sin(),
            0.0,
        ) * 0.27;
        assert_relative_eq!(r.base_point(0), a0, epsilon = 1e-15);
    }

    #[test]
    fn files_in_all_forms() {
        let sym = "leg_range = [0.345, 0.485]\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n";
        let r = Robot::from_str_with_format(sym, None).unwrap();
        assert_eq!(r, Robot::deltalab());
        let d = Robot::deltalab();
        let legs: Vec<String> = (0..6)
            .map(|i| {
                let a = d.base_point(i);
                let p = d.platform_point(i);
                format!(
                    "{{\"base\": [{}, {}, {}], \"platform\": [{}, {}, {}]}}",
                    a.x, a.y, a.z, p.x, p.y, p.z
                )
            })
            .collect();
        let json = format!(
            "{{\"legs\": [{}], \"leg_range\": [0.345, 0.485]}}",
            legs.join(",")
        );
        assert_eq!(Robot::from_str_with_format(&json, None).unwrap(), d);
        let toml_legs: Vec<String> = (0..6)
            .map(|i| {
                let a = d.base_point(i);
                let p = d.platform_point(i);
                format!(
                    "{{ base = [{:?}, {:?}, {:?}], platform = [{:?}, {:?}, {:?}] }}",
                    a.x, a.y, a.z, p.x, p.y, p.z
                )
            })
            .collect();
        let toml_text = format!(
            "leg_range = [0.345, 0.485]\nlegs = [{}]\n",
            toml_legs.join(", ")
        );
        assert_eq!(Robot::from_str_with_format(&toml_text, None).unwrap(), d);
    }

    #[test]
    fn refuses_degenerate_robots() {
        let mut base = *Robot::deltalab().base_points();
        let platform = *Robot::deltalab().platform_points();
        assert!(Robot::new(base, platform, Some((0.5, 0.4))).is_err());
        base[1] = base[0];
        assert!(
            Robot::new(base, platform, None)
                .unwrap_err()
                .to_string()
                .contains("coincide")
        );
        let base = *Robot::deltalab().base_points();
        let mut platform = *Robot::deltalab().platform_points();
        platform[2] = (platform[0] + platform[1]) * 0.5;
        assert!(
            Robot::new(base, platform, None)
                .unwrap_err()
                .to_string()
                .contains("collinear")
        );
        let mut p2 = *Robot::deltalab().platform_points();
        p2[3].x = f64::NAN;
        assert!(Robot::new(base, p2, None).is_err());
        let huge = base.map(|v| v * 1e300);
        let err = Robot::new(huge, huge, None).unwrap_err().to_string();
        assert!(err.contains("out of range"), "{err}");
        assert!(Robot::from_str_with_format("legs = 3", None).is_err());
        let sym = "[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n";
        let extra = format!("leg_range = [0.1, 0.3, 0.5]\n{sym}");
        let err = Robot::from_str_with_format(&extra, None)
            .unwrap_err()
            .to_string();
        assert!(err.contains("invalid length 3"), "{err}");
        assert!(Robot::from_str_with_format("{}", None).is_err());
        assert!(Robot::from_str_with_format("{\"base\": [[0,0,0]]}", None).is_err());
    }

    #[test]
    fn robot_files_are_read_bounded() {
        // An endless "file" is refused after MAX_ROBOT_FILE_BYTES, not read to exhaustion.
        if Path::new("/dev/zero").exists() {
            let e = Robot::from_file(Path::new("/dev/zero")).unwrap_err();
            assert!(e.to_string().contains("larger than"), "{e}");
        }
        let e = Robot::from_file(Path::new("/nonexistent/robot.toml")).unwrap_err();
        assert!(e.to_string().contains("cannot read robot file"), "{e}");
    }
}
