//! Shared helpers of the unit tests (compiled only for tests).

use crate::pose::Pose;
use nalgebra::{UnitQuaternion, Vector3};

/// A small deterministic generator (64-bit LCG) for reproducible random instances.
pub(crate) struct Lcg(pub u64);

impl Lcg {
    /// Uniform in `[0, 1)`.
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }

    /// Uniform in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }

    /// A pose with `|x|, |y| < xy`, `z` in `z`, roll and pitch below `tilt`, yaw below `yaw` (rad).
    pub fn pose_within(&mut self, xy: f64, z: (f64, f64), tilt: f64, yaw: f64) -> Pose {
        Pose::new(
            Vector3::new(
                self.range(-xy, xy),
                self.range(-xy, xy),
                self.range(z.0, z.1),
            ),
            UnitQuaternion::from_euler_angles(
                self.range(-tilt, tilt),
                self.range(-tilt, tilt),
                self.range(-yaw, yaw),
            ),
        )
    }

    /// A DeltaLab workspace pose (the tracking and servo tests' range).
    pub fn pose(&mut self) -> Pose {
        self.pose_within(0.1, (0.28, 0.45), 0.25, 0.35)
    }
}
