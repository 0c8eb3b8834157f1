//! Shared helpers of the unit tests (compiled only for tests): the workspace's one test
//! generator, [`legsight_testkit::Lcg`], and random poses drawn from it.

use crate::pose::Pose;
use nalgebra::{UnitQuaternion, Vector3};

pub(crate) use legsight_testkit::Lcg;

/// Random poses from an [`Lcg`].
pub(crate) trait RandomPose {
    /// A pose with `|x|, |y| < xy`, `z` in `z`, roll and pitch below `tilt`, yaw below `yaw` (rad).
    fn pose_within(&mut self, xy: f64, z: (f64, f64), tilt: f64, yaw: f64) -> Pose;

    /// A DeltaLab workspace pose (the tracking and servo tests' range).
    fn pose(&mut self) -> Pose {
        self.pose_within(0.1, (0.28, 0.45), 0.25, 0.35)
    }
}

impl RandomPose for Lcg {
    fn pose_within(&mut self, xy: f64, z: (f64, f64), tilt: f64, yaw: f64) -> Pose {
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
}
