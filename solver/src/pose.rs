//! Platform poses: position and unit quaternion.
//!
//! A pose maps platform-frame points to the base frame: `B = p + R(q) ^eB`, with `q = (w, x, y, z)`
//! scalar first. `q` and `-q` are the same rotation; poses are printed with `w >= 0`
//! ([`Pose::canonical_quaternion`]).

use crate::error::{Result, SolverError};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Largest accepted deviation of a user quaternion's norm from 1 (it is then normalised).
/// Three printed digits per component give norms within about 2e-3 of 1.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-2;

/// Largest accepted magnitude of a user position coordinate (m): beyond it leg vectors lose all
/// precision and their norms overflow.
pub const MAX_COORDINATE: f64 = 1e6;

/// A rigid pose of the platform frame in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position `p` of the platform frame origin in the base frame (m).
    pub position: Vector3<f64>,
    /// Orientation: `R(q)` maps platform-frame vectors to the base frame.
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    /// A pose from a position and an already unit quaternion.
    pub fn new(position: Vector3<f64>, orientation: UnitQuaternion<f64>) -> Self {
        Self {
            position,
            orientation,
        }
    }

    /// A translation with identity orientation.
    pub fn from_position(x: f64, y: f64, z: f64) -> Self {
        Self::new(Vector3::new(x, y, z), UnitQuaternion::identity())
    }

    /// A pose from a position and a quaternion `[w, x, y, z]`, validated: every number finite and
    /// `| |q| - 1 | <= QUATERNION_NORM_TOLERANCE`, position coordinates at most
    /// [`MAX_COORDINATE`] in magnitude; the quaternion is then normalised.
    ///
    /// ```
    /// use legsight_solver::Pose;
    /// let p = Pose::try_from_parts([0.0, 0.0, 0.3], [1.0, 0.0, 0.0, 0.0]).unwrap();
    /// assert_eq!(p.position.z, 0.3);
    /// assert!(Pose::try_from_parts([0.0, 0.0, 0.3], [0.0, 0.0, 0.0, 0.0]).is_err());
    /// ```
    pub fn try_from_parts(position: [f64; 3], quaternion: [f64; 4]) -> Result<Self> {
        if position.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::InvalidPose(format!(
                "position {position:?} is not finite"
            )));
        }
        if position.iter().any(|v| v.abs() > MAX_COORDINATE) {
            return Err(SolverError::InvalidPose(format!(
                "position {position:?} is out of range (coordinates at most {MAX_COORDINATE:e} m)"
            )));
        }
        if quaternion.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::InvalidPose(format!(
                "quaternion {quaternion:?} is not finite"
            )));
        }
        let q = Quaternion::new(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
        let n = q.norm();
        if (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(SolverError::InvalidPose(format!(
                "quaternion {quaternion:?} is not unit (norm {n:.6})"
            )));
        }
        Ok(Self::new(
            Vector3::from(position),
            UnitQuaternion::from_quaternion(q),
        ))
    }

    /// Parses `x,y,z` (identity orientation) or `x,y,z,qw,qx,qy,qz`.
    ///
    /// ```
    /// use legsight_solver::Pose;
    /// let p = Pose::parse("-0.1,0.1,0.3").unwrap();
    /// assert_eq!(p.position.x, -0.1);
    /// assert!(Pose::parse("1,2").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self> {
        let values: Vec<f64> = text
            .split(',')
            .map(|s| {
                let s = s.trim();
                s.parse::<f64>().map_err(|_| {
                    SolverError::InvalidPose(format!("'{s}' is not a number in '{text}'"))
                })
            })
            .collect::<Result<_>>()?;
        match values.len() {
            3 => Self::try_from_parts([values[0], values[1], values[2]], [1.0, 0.0, 0.0, 0.0]),
            7 => Self::try_from_parts(
                [values[0], values[1], values[2]],
                [values[3], values[4], values[5], values[6]],
            ),
            n => Err(SolverError::InvalidPose(format!(
                "expected 3 (x,y,z) or 7 (x,y,z,qw,qx,qy,qz) numbers, got {n} in '{text}'"
            ))),
        }
    }

    /// The rotation matrix `R(q)`.
    pub fn rotation(&self) -> Matrix3<f64> {
        self.orientation.to_rotation_matrix().into_inner()
    }

    /// A pose from a position and a rotation matrix, assumed orthonormal (the quaternion is
    /// read off directly, then normalised).
    pub fn from_rotation_matrix(position: Vector3<f64>, r: &Matrix3<f64>) -> Self {
        let rot = nalgebra::Rotation3::from_matrix_unchecked(*r);
        Self::new(position, UnitQuaternion::from_rotation_matrix(&rot))
    }

    /// `p + R(q) v`: a platform-frame point in the base frame.
    pub fn transform_point(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.position + self.orientation * v
    }

    /// The quaternion `[w, x, y, z]` with `w >= 0` (the sign convention of printed poses).
    pub fn canonical_quaternion(&self) -> [f64; 4] {
        let q = self.orientation.quaternion();
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.w, s * q.i, s * q.j, s * q.k]
    }

    /// The position as an array.
    pub fn position_array(&self) -> [f64; 3] {
        [self.position.x, self.position.y, self.position.z]
    }

    /// Rotation angle (rad) of `R_self^T R_other`, in `[0, pi]`.
    pub fn angle_to(&self, other: &Pose) -> f64 {
        self.orientation.angle_to(&other.orientation)
    }

    /// Distance between positions (m).
    pub fn distance_to(&self, other: &Pose) -> f64 {
        (self.position - other.position).norm()
    }

    /// Interpolation along the straight pose line: `p(s) = (1-s) p0 + s p1`, `q(s) = slerp(q0, q1, s)`
    /// (shortest arc).
    pub fn interpolate(&self, other: &Pose, s: f64) -> Pose {
        let position = self.position.lerp(&other.position, s);
        let orientation = self
            .orientation
            .try_slerp(&other.orientation, s, 1e-12)
            .unwrap_or(self.orientation);
        Pose::new(position, orientation)
    }

    /// The pose moved by a twist `(v, w)` taken at the base origin, applied as a finite screw
    /// step: `R' = exp([w]x) R`, `p' = p + v + w x p` (first order in the translation).
    pub fn apply_twist(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Pose {
        let dq = UnitQuaternion::from_scaled_axis(*w);
        Pose::new(
            self.position + v + w.cross(&self.position),
            dq * self.orientation,
        )
    }
}

impl std::fmt::Display for Pose {
    /// `p=(x, y, z) q=(w, x, y, z)` to 4 decimals, `w >= 0`, with values that round to zero
    /// printed as `0.0000` (never `-0.0000`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let q = self.canonical_quaternion();
        let c = |v: f64| if v.abs() < 5e-5 { 0.0 } else { v };
        write!(
            f,
            "p=({:.4}, {:.4}, {:.4}) q=({:.4}, {:.4}, {:.4}, {:.4})",
            c(self.position.x),
            c(self.position.y),
            c(self.position.z),
            c(q[0]),
            c(q[1]),
            c(q[2]),
            c(q[3])
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn canonical_sign() {
        let p = Pose::try_from_parts([0.0; 3], [-0.931, 0.290, 0.101, 0.197]).unwrap();
        let q = p.canonical_quaternion();
        assert!(q[0] > 0.0);
        assert_relative_eq!(q[1], -0.290 / 0.99995, epsilon = 1e-3);
    }

    #[test]
    fn refuses_bad_poses() {
        assert!(Pose::parse("0,0,nan").is_err());
        assert!(Pose::parse("0,0,1e300").is_err());
        assert!(Pose::parse("0,0,0.3,2,0,0,0").is_err());
        assert!(Pose::parse("0,0,0.3,1,0,0").is_err());
        assert!(Pose::parse("a,b,c").is_err());
        assert!(Pose::parse("0,0,inf").is_err());
    }

    #[test]
    fn rotation_roundtrip() {
        let p =
            Pose::try_from_parts([0.1, 0.2, 0.3], [0.9, 0.1, -0.3, 0.2f64]).unwrap_or_else(|_| {
                let n = (0.81f64 + 0.01 + 0.09 + 0.04).sqrt();
                Pose::try_from_parts([0.1, 0.2, 0.3], [0.9 / n, 0.1 / n, -0.3 / n, 0.2 / n])
                    .unwrap()
            });
        let back = Pose::from_rotation_matrix(p.position, &p.rotation());
        assert!(p.angle_to(&back) < 1e-12);
    }

    #[test]
    fn twist_step_matches_velocity() {
        let p = Pose::from_position(0.1, -0.2, 0.3);
        let v = Vector3::new(1e-7, 2e-7, -1e-7);
        let w = Vector3::new(3e-7, -1e-7, 2e-7);
        let q = p.apply_twist(&v, &w);
        let pt = Vector3::new(0.05, 0.02, 0.0);
        let moved = q.transform_point(&pt) - p.transform_point(&pt);
        let expected = v + w.cross(&p.transform_point(&pt));
        assert_relative_eq!(moved, expected, epsilon = 1e-12);
    }
}
