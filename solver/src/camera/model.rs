//! The camera model: pinhole intrinsics, the eye-to-hand pose, the leg cylinders, and the
//! camera file of docs/camera.md (TOML or JSON; keys at top level, under a `[camera]` table, or in a
//! `[camera]` table of a robot file).
//!
//! Conventions (docs/camera.md): camera frame `c` with its origin at the optical centre, `z` along the
//! optical axis, `x` to the right and `y` down in the image. A point `X_c` projects to the pixel
//! `(u, v) = (c_x + f_x X/Z, c_y + f_y Y/Z)`; pixel centres are at integer coordinates with
//! `(0, 0)` the top-left pixel, so the image covers `[-0.5, width - 0.5] x [-0.5, height - 0.5]`.
//! The pose is `R` (camera-frame vectors to base-frame vectors) and the optical centre `eye` in
//! the base frame: `X_b = R X_c + eye`.

use crate::error::{Result, SolverError};
use crate::legs::LEG_COUNT;
use crate::pose::{MAX_COORDINATE, QUATERNION_NORM_TOLERANCE};
use crate::robot::{MAX_ROBOT_FILE_BYTES, RobotFile, opt_exact};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Largest accepted image side (px).
pub const MAX_IMAGE_SIDE: u32 = 100_000;

/// Largest accepted focal length or principal-point coordinate magnitude (px).
pub const MAX_PIXEL_VALUE: f64 = 1e9;

/// Default number of edge points per limb (docs/camera.md).
pub const DEFAULT_POINTS: usize = 50;

/// Default edge noise (px, docs/camera.md).
pub const DEFAULT_SIGMA_PX: f64 = 0.1;

/// Default shortest limb segment that counts as seen (px, docs/camera.md).
pub const DEFAULT_MIN_SEGMENT_PX: f64 = 20.0;

/// Distance in front of the optical centre (m) below which a point counts as behind the camera.
pub const NEAR_PLANE_M: f64 = 1e-6;

/// Pinhole intrinsics: image size and `K = [[f_x, 0, c_x], [0, f_y, c_y], [0, 0, 1]]`
/// (serialised with the keys of the camera file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Intrinsics {
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Focal length along `x` (px).
    pub fx: f64,
    /// Focal length along `y` (px).
    pub fy: f64,
    /// Principal point `x` (px).
    pub cx: f64,
    /// Principal point `y` (px).
    pub cy: f64,
}

impl Intrinsics {
    /// Validated intrinsics: sides in `1..=MAX_IMAGE_SIDE`, focal lengths finite and positive,
    /// principal point finite (every value at most [`MAX_PIXEL_VALUE`] in magnitude).
    pub fn new(width: u32, height: u32, fx: f64, fy: f64, cx: f64, cy: f64) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(SolverError::InvalidCamera(format!(
                "image size must be at least 1 x 1 px, got {width} x {height}"
            )));
        }
        if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return Err(SolverError::InvalidCamera(format!(
                "image size {width} x {height} px is too large (at most {MAX_IMAGE_SIDE} px a side)"
            )));
        }
        for (name, f) in [("fx", fx), ("fy", fy)] {
            if !(f.is_finite() && f > 0.0) {
                return Err(SolverError::InvalidCamera(format!(
                    "focal length {name} must be finite and positive, got {f}"
                )));
            }
            if f > MAX_PIXEL_VALUE {
                return Err(SolverError::InvalidCamera(format!(
                    "focal length {name} = {f:e} px is too large (at most {MAX_PIXEL_VALUE:e})"
                )));
            }
        }
        for (name, c) in [("cx", cx), ("cy", cy)] {
            if !(c.is_finite() && c.abs() <= MAX_PIXEL_VALUE) {
                return Err(SolverError::InvalidCamera(format!(
                    "principal point {name} must be finite (at most {MAX_PIXEL_VALUE:e} px), got {c}"
                )));
            }
        }
        Ok(Self {
            width,
            height,
            fx,
            fy,
            cx,
            cy,
        })
    }

    /// The calibration matrix `K`.
    pub fn k(&self) -> Matrix3<f64> {
        Matrix3::new(self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0)
    }

    /// The pixel of a camera-frame point (meaningful for `Z > 0`).
    #[inline]
    pub fn pixel(&self, x: &Vector3<f64>) -> Vector2<f64> {
        Vector2::new(self.cx + self.fx * x.x / x.z, self.cy + self.fy * x.y / x.z)
    }

    /// The normalised image coordinates `K^-1 (u, v, 1)` of a pixel.
    #[inline]
    pub fn normalised(&self, p: &Vector2<f64>) -> Vector3<f64> {
        Vector3::new((p.x - self.cx) / self.fx, (p.y - self.cy) / self.fy, 1.0)
    }

    /// Whether a pixel position lies on the image, `[-0.5, width - 0.5] x [-0.5, height - 0.5]`.
    pub fn contains(&self, p: &Vector2<f64>) -> bool {
        p.x >= -0.5
            && p.y >= -0.5
            && p.x <= f64::from(self.width) - 0.5
            && p.y <= f64::from(self.height) - 0.5
    }

    /// The smaller focal length (px).
    pub fn f_min(&self) -> f64 {
        self.fx.min(self.fy)
    }
}

/// The camera pose in the base frame: `X_b = R X_c + eye`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// `R`: camera-frame vectors to base-frame vectors (columns: the camera axes in the base).
    pub rotation: Matrix3<f64>,
    /// The optical centre in the base frame (m).
    pub position: Vector3<f64>,
}

fn finite_point(name: &str, v: &[f64; 3]) -> Result<Vector3<f64>> {
    if v.iter().any(|c| !c.is_finite()) {
        return Err(SolverError::InvalidCamera(format!(
            "{name} {v:?} is not finite"
        )));
    }
    if v.iter().any(|c| c.abs() > MAX_COORDINATE) {
        return Err(SolverError::InvalidCamera(format!(
            "{name} {v:?} is out of range (coordinates at most {MAX_COORDINATE:e} m)"
        )));
    }
    Ok(Vector3::from(*v))
}

impl CameraPose {
    /// The look-at pose: `z = unit(target - eye)`, `x = unit(z x up)`, `y = z x x` (docs/camera.md).
    /// Refuses `eye = target` and an `up` that is zero or parallel to the optical axis.
    ///
    /// ```
    /// use legsight_solver::camera::CameraPose;
    /// let p = CameraPose::look_at([0.0, -2.0, 0.5], [0.0, 0.0, 0.5], [0.0, 0.0, 1.0]).unwrap();
    /// // Looking along +y with z up: the image x axis is +x, the image y axis is -z (down).
    /// assert!((p.rotation.column(0) - nalgebra::Vector3::x()).norm() < 1e-15);
    /// assert!((p.rotation.column(1) + nalgebra::Vector3::z()).norm() < 1e-15);
    /// assert!(CameraPose::look_at([0.0; 3], [0.0; 3], [0.0, 0.0, 1.0]).is_err());
    /// ```
    pub fn look_at(eye: [f64; 3], target: [f64; 3], up: [f64; 3]) -> Result<Self> {
        let e = finite_point("eye", &eye)?;
        let t = finite_point("target", &target)?;
        let u = finite_point("up", &up)?;
        let axis = t - e;
        let len = axis.norm();
        if len <= 1e-12 * e.norm().max(t.norm()) || len == 0.0 {
            return Err(SolverError::InvalidCamera(format!(
                "eye {eye:?} and target {target:?} coincide: no optical axis"
            )));
        }
        let z = axis / len;
        let un = u.norm();
        if un == 0.0 {
            return Err(SolverError::InvalidCamera("up vector is zero".into()));
        }
        let x = z.cross(&(u / un));
        let xn = x.norm();
        if xn <= 1e-9 {
            return Err(SolverError::InvalidCamera(format!(
                "up {up:?} is parallel to the optical axis (target - eye): the image axes are undefined"
            )));
        }
        let x = x / xn;
        let y = z.cross(&x);
        Ok(Self {
            rotation: Matrix3::from_columns(&[x, y, z]),
            position: e,
        })
    }

    /// A pose from the optical centre and a quaternion `[w, x, y, z]` whose rotation maps
    /// camera-frame vectors to the base frame (as for platform poses); the quaternion must be
    /// unit within [`QUATERNION_NORM_TOLERANCE`] and is then normalised.
    pub fn from_position_quaternion(position: [f64; 3], quaternion: [f64; 4]) -> Result<Self> {
        let p = finite_point("position", &position)?;
        if quaternion.iter().any(|c| !c.is_finite()) {
            return Err(SolverError::InvalidCamera(format!(
                "quaternion {quaternion:?} is not finite"
            )));
        }
        let q = Quaternion::new(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
        let n = q.norm();
        if (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(SolverError::InvalidCamera(format!(
                "quaternion {quaternion:?} is not unit (norm {n:.6})"
            )));
        }
        let r = UnitQuaternion::from_quaternion(q)
            .to_rotation_matrix()
            .into_inner();
        Ok(Self {
            rotation: r,
            position: p,
        })
    }

    /// The rotation as a quaternion `[w, x, y, z]`, `w >= 0`.
    pub fn quaternion(&self) -> [f64; 4] {
        let rot = Rotation3::from_matrix_unchecked(self.rotation);
        let q = UnitQuaternion::from_rotation_matrix(&rot);
        let q = q.quaternion();
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.w, s * q.i, s * q.j, s * q.k]
    }

    /// A base-frame point in the camera frame: `R^T (X_b - eye)`.
    #[inline]
    pub fn point_to_camera(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(&(x - self.position))
    }

    /// A base-frame vector in the camera frame: `R^T v`.
    #[inline]
    pub fn vector_to_camera(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(v)
    }

    /// A camera-frame vector in the base frame: `R v`.
    #[inline]
    pub fn vector_to_base(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * v
    }
}

/// A validated camera observing the six legs of a Gough-Stewart platform.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    pub(crate) intrinsics: Intrinsics,
    pub(crate) pose: CameraPose,
    pub(crate) leg_radii: [f64; LEG_COUNT],
    pub(crate) visible_extent: (f64, f64),
    pub(crate) min_segment_px: f64,
}

/// Largest accepted leg radius (m).
pub const MAX_LEG_RADIUS: f64 = 1e3;

impl Camera {
    /// A camera from its parts, validated: radii finite and positive (at most
    /// [`MAX_LEG_RADIUS`]), `visible_extent = (a, b)` with `0 <= a < b <= 1` (fractions of each
    /// leg from its base joint), `min_segment_px` finite and non-negative.
    pub fn new(
        intrinsics: Intrinsics,
        pose: CameraPose,
        leg_radii: [f64; LEG_COUNT],
        visible_extent: (f64, f64),
        min_segment_px: f64,
    ) -> Result<Self> {
        for (n, r) in leg_radii.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                return Err(SolverError::InvalidCamera(format!(
                    "radius of leg {} must be finite and positive, got {r}",
                    n + 1
                )));
            }
            if *r > MAX_LEG_RADIUS {
                return Err(SolverError::InvalidCamera(format!(
                    "radius of leg {} = {r:e} m is too large (at most {MAX_LEG_RADIUS} m)",
                    n + 1
                )));
            }
        }
        let (a, b) = visible_extent;
        if !(a.is_finite() && b.is_finite() && a >= 0.0 && a < b && b <= 1.0) {
            return Err(SolverError::InvalidCamera(format!(
                "visible_extent [{a}, {b}] must satisfy 0 <= a < b <= 1 (fractions of each leg from its base joint)"
            )));
        }
        if !(min_segment_px.is_finite() && min_segment_px >= 0.0) {
            return Err(SolverError::InvalidCamera(format!(
                "min_segment_px must be finite and non-negative, got {min_segment_px}"
            )));
        }
        Ok(Self {
            intrinsics,
            pose,
            leg_radii,
            visible_extent,
            min_segment_px,
        })
    }

    /// The intrinsics.
    pub fn intrinsics(&self) -> &Intrinsics {
        &self.intrinsics
    }

    /// The pose in the base frame.
    pub fn pose(&self) -> &CameraPose {
        &self.pose
    }

    /// Radius of leg `leg` (0-based, m).
    pub fn leg_radius(&self, leg: usize) -> f64 {
        self.leg_radii[leg]
    }

    /// All leg radii (m).
    pub fn leg_radii(&self) -> &[f64; LEG_COUNT] {
        &self.leg_radii
    }

    /// The visible extent `(a, b)`: the part of each leg between `a q` and `b q` from its base
    /// joint is the observed cylinder.
    pub fn visible_extent(&self) -> (f64, f64) {
        self.visible_extent
    }

    /// The shortest visible limb segment (px) that counts as seen.
    pub fn min_segment_px(&self) -> f64 {
        self.min_segment_px
    }

    /// The same camera with another shortest visible segment.
    pub fn with_min_segment_px(mut self, px: f64) -> Result<Self> {
        self.min_segment_px = px;
        Self::new(
            self.intrinsics,
            self.pose,
            self.leg_radii,
            self.visible_extent,
            px,
        )
    }

    /// The same camera at another pose (intrinsics, radii and extent kept).
    pub fn with_pose(mut self, pose: CameraPose) -> Self {
        self.pose = pose;
        self
    }

    /// The default camera for the DeltaLab robot (`--camera deltalab`): the file
    /// [`DELTALAB_CAMERA_TOML`].
    ///
    /// ```
    /// use legsight_solver::camera::Camera;
    /// let c = Camera::deltalab();
    /// assert_eq!((c.intrinsics().width, c.intrinsics().height), (1280, 1024));
    /// assert_eq!(c.leg_radius(0), 0.015);
    /// ```
    pub fn deltalab() -> Self {
        Self::from_str_with_format(DELTALAB_CAMERA_TOML, Some("toml"))
            .expect("the DeltaLab camera is valid")
    }

    /// `deltalab` (the default camera) or a path to a camera file (see
    /// [`Camera::from_file`]).
    pub fn from_spec(spec: &str) -> Result<Self> {
        if spec.eq_ignore_ascii_case("deltalab") {
            Ok(Self::deltalab())
        } else {
            Self::from_file(Path::new(spec))
        }
    }

    /// Reads a camera file: TOML, or JSON when the extension is `.json` or the text is a JSON
    /// object. The keys may be at top level or under a `camera` table (then the other top-level
    /// keys must be those of a robot file: a robot file with a `[camera]` table is a camera
    /// file too).
    pub fn from_file(path: &Path) -> Result<Self> {
        let (text, hint) = read_bounded(path, "camera file", SolverError::InvalidCamera)?;
        Self::from_str_with_format(&text, hint)
    }

    /// Parses a camera file (see [`Camera::from_file`]); `hint` may name the format (`"toml"`
    /// or `"json"`), otherwise JSON is tried when the text starts with `{`.
    pub fn from_str_with_format(text: &str, hint: Option<&str>) -> Result<Self> {
        let is_json = match hint {
            Some("json") => true,
            Some("toml") => false,
            _ => text.trim_start().starts_with('{'),
        };
        let file: CameraFile = if is_json {
            let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
                SolverError::InvalidCamera(format!("malformed JSON camera file: {e}"))
            })?;
            let nested = value.get("camera").is_some();
            let err = |e: serde_json::Error| {
                SolverError::InvalidCamera(format!("malformed JSON camera file: {e}"))
            };
            if nested {
                let robot: RobotFile = serde_json::from_value(value).map_err(err)?;
                robot.camera.ok_or_else(|| {
                    SolverError::InvalidCamera("camera file has no camera table".into())
                })?
            } else {
                serde_json::from_value(value).map_err(err)?
            }
        } else {
            let table: toml::Table = toml::from_str(text).map_err(toml_error)?;
            if table.contains_key("camera") {
                let robot: RobotFile = toml::from_str(text).map_err(toml_error)?;
                robot.camera.ok_or_else(|| {
                    SolverError::InvalidCamera("camera file has no camera table".into())
                })?
            } else {
                toml::from_str(text).map_err(toml_error)?
            }
        };
        file.build()
    }
}

fn toml_error(e: toml::de::Error) -> SolverError {
    let msg = e.to_string();
    let first = msg.lines().next().unwrap_or("").trim().to_string();
    let detail = msg.lines().last().unwrap_or("").trim().to_string();
    SolverError::InvalidCamera(format!("malformed TOML camera file: {first} {detail}"))
}

/// Reads a small text file with a size bound; returns the text and the format named by the
/// extension (`"json"`, `"toml"` or none).
pub(crate) fn read_bounded(
    path: &Path,
    what: &str,
    err: fn(String) -> SolverError,
) -> Result<(String, Option<&'static str>)> {
    use std::io::Read as _;
    let cannot = |e: std::io::Error| err(format!("cannot read {what} {}: {e}", path.display()));
    let mut text = String::new();
    std::fs::File::open(path)
        .map_err(cannot)?
        .take(MAX_ROBOT_FILE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(cannot)?;
    if text.len() as u64 > MAX_ROBOT_FILE_BYTES {
        return Err(err(format!(
            "{what} {} is larger than {MAX_ROBOT_FILE_BYTES} bytes",
            path.display()
        )));
    }
    let hint = path.extension().and_then(|e| e.to_str()).and_then(|e| {
        if e.eq_ignore_ascii_case("json") {
            Some("json")
        } else if e.eq_ignore_ascii_case("toml") {
            Some("toml")
        } else {
            None
        }
    });
    Ok((text, hint))
}

fn opt_radii<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<[f64; LEG_COUNT]>, D::Error> {
    opt_exact(d)
}

fn opt_point<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<[f64; 3]>, D::Error> {
    opt_exact(d)
}

fn opt_quaternion<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<[f64; 4]>, D::Error> {
    opt_exact(d)
}

fn opt_extent<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<[f64; 2]>, D::Error> {
    opt_exact(d)
}

/// The camera file format (docs/camera.md), in TOML or JSON.
///
/// Keys: `width`, `height` (px), `fx` (px), optional `fy` (default `fx`), `cx`, `cy` (px,
/// default the image centre `((width - 1) / 2, (height - 1) / 2)`); the pose as `eye`,
/// `target` and optional `up` (default `[0, 0, 1]`, the base `z`) or as `position` and
/// `quaternion` (camera-frame vectors to the base frame); `leg_radius` (m) or `leg_radii`
/// (six values, m); optional `visible_extent = [a, b]` (fractions of each leg from its base
/// joint, default `[0, 1]`) and `min_segment_px` (default 20).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    /// Image width (px).
    pub width: Option<u32>,
    /// Image height (px).
    pub height: Option<u32>,
    /// Focal length along `x` (px).
    pub fx: Option<f64>,
    /// Focal length along `y` (px); default `fx`.
    pub fy: Option<f64>,
    /// Principal point `x` (px); default `(width - 1) / 2`.
    pub cx: Option<f64>,
    /// Principal point `y` (px); default `(height - 1) / 2`.
    pub cy: Option<f64>,
    /// Optical centre of the look-at pose (m, base frame).
    #[serde(default, deserialize_with = "opt_point")]
    pub eye: Option<[f64; 3]>,
    /// A point on the optical axis (m, base frame).
    #[serde(default, deserialize_with = "opt_point")]
    pub target: Option<[f64; 3]>,
    /// A vector that points up in the image (default the base `z`).
    #[serde(default, deserialize_with = "opt_point")]
    pub up: Option<[f64; 3]>,
    /// Optical centre of the position + quaternion pose (m, base frame).
    #[serde(default, deserialize_with = "opt_point")]
    pub position: Option<[f64; 3]>,
    /// Orientation `[w, x, y, z]`: camera-frame vectors to base-frame vectors.
    #[serde(default, deserialize_with = "opt_quaternion")]
    pub quaternion: Option<[f64; 4]>,
    /// One radius for all six legs (m).
    pub leg_radius: Option<f64>,
    /// One radius per leg (m).
    #[serde(default, deserialize_with = "opt_radii")]
    pub leg_radii: Option<[f64; LEG_COUNT]>,
    /// Fractions `[a, b]` of each leg, from its base joint, that form the observed cylinder.
    #[serde(default, deserialize_with = "opt_extent")]
    pub visible_extent: Option<[f64; 2]>,
    /// Shortest visible limb segment that counts as seen (px).
    pub min_segment_px: Option<f64>,
}

impl CameraFile {
    /// Builds and validates the camera.
    pub fn build(&self) -> Result<Camera> {
        let missing = |key: &str| SolverError::InvalidCamera(format!("camera file needs `{key}`"));
        let width = self.width.ok_or_else(|| missing("width"))?;
        let height = self.height.ok_or_else(|| missing("height"))?;
        let fx = self.fx.ok_or_else(|| missing("fx"))?;
        let fy = self.fy.unwrap_or(fx);
        let cx = self.cx.unwrap_or((f64::from(width) - 1.0) / 2.0);
        let cy = self.cy.unwrap_or((f64::from(height) - 1.0) / 2.0);
        let intrinsics = Intrinsics::new(width, height, fx, fy, cx, cy)?;
        let look_at = self.eye.is_some() || self.target.is_some() || self.up.is_some();
        let explicit = self.position.is_some() || self.quaternion.is_some();
        let pose = match (look_at, explicit) {
            (true, false) => CameraPose::look_at(
                self.eye.ok_or_else(|| missing("eye"))?,
                self.target.ok_or_else(|| missing("target"))?,
                self.up.unwrap_or([0.0, 0.0, 1.0]),
            )?,
            (false, true) => CameraPose::from_position_quaternion(
                self.position.ok_or_else(|| missing("position"))?,
                self.quaternion.ok_or_else(|| missing("quaternion"))?,
            )?,
            (false, false) => {
                return Err(SolverError::InvalidCamera(
                    "camera file needs a pose: `eye` + `target` (+ `up`) or `position` + `quaternion`"
                        .into(),
                ));
            }
            (true, true) => {
                return Err(SolverError::InvalidCamera(
                    "camera file must give the pose once: `eye` + `target` + `up` or `position` + `quaternion`, not both"
                        .into(),
                ));
            }
        };
        let radii = match (self.leg_radius, self.leg_radii) {
            (Some(r), None) => [r; LEG_COUNT],
            (None, Some(r)) => r,
            (None, None) => {
                return Err(SolverError::InvalidCamera(
                    "camera file needs `leg_radius` or `leg_radii`".into(),
                ));
            }
            (Some(_), Some(_)) => {
                return Err(SolverError::InvalidCamera(
                    "camera file must give only one of `leg_radius` and `leg_radii`".into(),
                ));
            }
        };
        let extent = self.visible_extent.unwrap_or([0.0, 1.0]);
        Camera::new(
            intrinsics,
            pose,
            radii,
            (extent[0], extent[1]),
            self.min_segment_px.unwrap_or(DEFAULT_MIN_SEGMENT_PX),
        )
    }
}

/// The default camera for the DeltaLab robot (`--camera deltalab`), as a camera file.
///
/// A 1280 x 1024 camera with `f = 1000` px fixed to the base (eye-to-hand) in front of the
/// robot and above it, looking down at the legs at an angle; legs of radius 15 mm. It sees all
/// six legs, with both limbs of each over at least `min_segment_px`, over the Section V
/// workspace (`x, y` in `[-0.15, 0.15]`, `z` in `[0.25, 0.45]`, identity orientation, and the
/// Section V poses): see the test `deltalab_camera_sees_all_legs_over_the_workspace`.
pub const DELTALAB_CAMERA_TOML: &str = "\
# legsight's default camera for DeltaLab (`--camera deltalab`)
width = 1280
height = 1024
fx = 1000.0
fy = 1000.0
cx = 639.5
cy = 511.5
eye = [-0.95, 0.0, 0.5]
target = [0.0, 0.0, 0.2]
up = [0.0, 0.0, 1.0]
leg_radius = 0.015
visible_extent = [0.0, 1.0]
min_segment_px = 20.0
";
