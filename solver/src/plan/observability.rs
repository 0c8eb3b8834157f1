//! Which legs may be observed at a pose of the trajectory: every leg ([`AllLegs`]), a caller's
//! predicate (any `Fn(&Pose, usize) -> bool`), or what a camera sees ([`CameraView`]: a leg is
//! observable when both its limbs keep a visible piece of at least the camera's
//! `min_segment_px`, docs/camera.md).
//!
//! The planner asks [`Observability::mask`] once per sample (a camera builds one scene per
//! sample), and [`Observability::check`] only to explain a failure.

use crate::camera::Camera;
use crate::legs::LEG_COUNT;
use crate::pose::Pose;
use crate::robot::Robot;

/// Which legs can be observed at a pose, and why one cannot.
pub trait Observability: Sync {
    /// `Ok(())` when leg `leg` (0-based) is observable at `pose`, else why not.
    fn check(&self, pose: &Pose, leg: usize) -> Result<(), String>;

    /// The observable legs at `pose` (bit per leg, 0-based).
    fn mask(&self, pose: &Pose) -> [bool; LEG_COUNT] {
        std::array::from_fn(|n| self.check(pose, n).is_ok())
    }
}

/// Every leg is observable everywhere.
#[derive(Debug, Clone, Copy, Default)]
pub struct AllLegs;

impl Observability for AllLegs {
    fn check(&self, _: &Pose, _: usize) -> Result<(), String> {
        Ok(())
    }
}

impl<F: Fn(&Pose, usize) -> bool + Sync> Observability for F {
    fn check(&self, pose: &Pose, leg: usize) -> Result<(), String> {
        if self(pose, leg) {
            Ok(())
        } else {
            Err("not observable".into())
        }
    }
}

/// A camera fixed to the base watching `robot`: the legs it observes at each pose.
#[derive(Debug, Clone, Copy)]
pub struct CameraView<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// The camera.
    pub camera: &'a Camera,
}

impl Observability for CameraView<'_> {
    fn check(&self, pose: &Pose, leg: usize) -> Result<(), String> {
        let scene = self
            .camera
            .scene(self.robot, pose)
            .map_err(|e| format!("no camera scene: {e}"))?;
        match scene
            .visibility(leg)
            .why_unobservable(self.camera.min_segment_px())
        {
            None => Ok(()),
            Some(why) => Err(why),
        }
    }

    fn mask(&self, pose: &Pose) -> [bool; LEG_COUNT] {
        match self.camera.scene(self.robot, pose) {
            Ok(scene) => std::array::from_fn(|n| scene.visibility(n).observable),
            Err(_) => [false; LEG_COUNT],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_deltalab_camera_sees_every_leg_at_the_section_v_poses_and_explains_a_hidden_one() {
        let robot = Robot::deltalab();
        let camera = Camera::deltalab();
        let view = CameraView {
            robot: &robot,
            camera: &camera,
        };
        for p in [
            Pose::from_position(0.0, 0.0, 0.3),
            Pose::from_position(-0.1, 0.1, 0.3),
        ] {
            assert_eq!(view.mask(&p), [true; LEG_COUNT], "{p}");
            assert!((0..LEG_COUNT).all(|n| view.check(&p, n).is_ok()));
        }
        // A camera that needs longer limb pieces than the image holds sees no leg, and says
        // which limb falls short and by how much.
        let strict = Camera::deltalab().with_min_segment_px(5000.0).unwrap();
        let view = CameraView {
            robot: &robot,
            camera: &strict,
        };
        let p = Pose::from_position(0.0, 0.0, 0.3);
        assert_eq!(view.mask(&p), [false; LEG_COUNT]);
        let why = view.check(&p, 2).unwrap_err();
        assert!(why.contains("limb 1") && why.contains("< 5000 px"), "{why}");
    }

    #[test]
    fn a_predicate_and_all_legs() {
        let p = Pose::from_position(0.0, 0.0, 0.3);
        let two = |_: &Pose, n: usize| n < 2;
        assert_eq!(two.mask(&p), [true, true, false, false, false, false]);
        assert_eq!(two.check(&p, 3), Err("not observable".into()));
        assert_eq!(AllLegs.mask(&p), [true; LEG_COUNT]);
    }
}
