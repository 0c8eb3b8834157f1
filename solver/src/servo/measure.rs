//! The measurement step of the servo: the leg directions the controller sees.
//!
//! A [`Measurement`] turns the real robot's state at a sample into the *measured* leg state of
//! the observed legs (directions; the lengths are the encoders' and stay exact). Built in:
//! [`Exact`] (the true directions), [`ConeNoise`] (each observed direction replaced by one
//! drawn uniformly, in solid angle, inside the cone of half-angle `phi` about the true one, from
//! a seeded ChaCha8 generator) and [`CameraNoise`] (each observed direction rebuilt from noisy
//! image limbs of a simulated camera, docs/camera.md). Any of them runs through
//! [`super::simulate_with`] or [`super::simulate_motion`].
//!
//! **Camera.** At every sample the camera sees the real robot: the scene of the true leg state
//! ([`Camera::scene_from_state`]), the visibility of each observed leg (clipping to the image
//! and the front half-space, occlusion by the other legs), then per limb `N` edge points with
//! Gaussian noise of `sigma` px fitted by total least squares, and
//! `u = unit(n1 x n2)` from the two fitted lines. A leg that is not observable at a sample
//! (a limb hidden, out of the image or shorter than `min_segment_px`) makes the measurement
//! fail with [`SolverError::Unobservable`], which stops the run with
//! [`super::Verdict::Unobservable`] naming the leg, the time and the reason: the controller is
//! never fed a direction the camera did not see.

use crate::camera::{Camera, EdgeNoise, NoiseMode};
use crate::error::Result;
#[cfg(doc)]
use crate::error::SolverError;
use crate::kinematics::LegState;
use crate::legs::LEG_COUNT;
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix3, Vector3};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// A sensor of leg directions, sampled once per control period.
pub trait Measurement {
    /// The measured state at the real `pose` with true leg `state`: a copy of `state` whose
    /// observed directions (0-based indices `observed`) are the measured ones. An error stops
    /// the simulation with a divergence verdict naming it.
    fn measure(&mut self, pose: &Pose, state: &LegState, observed: &[usize]) -> Result<LegState>;

    /// The covariances (base frame, 3x3, rank 2) of the directions of the last
    /// [`Measurement::measure`], per leg, for the weighted controller
    /// ([`super::Controller::control_weighted`]); `None` (the default): the sensor has no
    /// anisotropic noise model and the controller stays unweighted.
    fn covariances(&self) -> Option<&[Option<Matrix3<f64>>; LEG_COUNT]> {
        None
    }

    /// The largest angular standard deviation (rad) of one measured direction of the
    /// `observed` legs at the true leg `state`: at `t_end` a run counts as converged when every
    /// observed `e_n^T e_n` is below `(3 sigma)^2` (or the tolerance of the options). Zero by
    /// default (exact measurements).
    fn sigma(&self, state: &LegState, observed: &[usize]) -> f64 {
        let _ = (state, observed);
        0.0
    }
}

/// Exact measurements: the true directions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Exact;

impl Measurement for Exact {
    fn measure(&mut self, _pose: &Pose, state: &LegState, _observed: &[usize]) -> Result<LegState> {
        Ok(*state)
    }
}

/// Cone noise: every observed direction drawn uniformly inside the cone of half-angle `phi`
/// (rad) about the true one.
#[derive(Debug)]
pub struct ConeNoise {
    phi: f64,
    rng: ChaCha8Rng,
}

impl ConeNoise {
    /// Noise of half-angle `phi` (rad) from the ChaCha8 generator seeded with `seed`.
    pub fn new(phi: f64, seed: u64) -> Self {
        Self {
            phi,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

impl Measurement for ConeNoise {
    fn measure(&mut self, _pose: &Pose, state: &LegState, observed: &[usize]) -> Result<LegState> {
        let mut measured = *state;
        for &n in observed {
            measured.directions[n] = noisy(&state.directions[n], self.phi, &mut self.rng);
        }
        Ok(measured)
    }

    /// `sin phi`: the cone's half-width.
    fn sigma(&self, _state: &LegState, _observed: &[usize]) -> f64 {
        self.phi.sin()
    }
}

/// Camera noise: every observed direction rebuilt from the noisy limbs of a simulated camera
/// (module docs).
///
/// ```
/// use legsight_solver::camera::{Camera, EdgeNoise};
/// use legsight_solver::servo::{self, CameraNoise, SimOptions, Verdict};
/// use legsight_solver::{LegSet, Pose, Robot};
/// let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
/// let mut sensor = CameraNoise::new(&camera, &robot, EdgeNoise::default(), 7);
/// let options = SimOptions { t_end: 2.0, ignore_leg_range: true, ..Default::default() };
/// let (from, to) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let legs = LegSet::parse("1,2,4").unwrap();
/// let sim = servo::simulate_with(&robot, &legs, &from, &to, &options, &mut sensor).unwrap();
/// assert_eq!(sim.verdict, Verdict::ConvergedToGoal);
/// assert!(sim.last.position_error < 5e-3); // m: the camera's noise, not the controller's
/// ```
#[derive(Debug)]
pub struct CameraNoise<'a> {
    camera: &'a Camera,
    robot: &'a Robot,
    noise: EdgeNoise,
    mode: NoiseMode,
    rng: ChaCha8Rng,
    /// The covariances of the last measured directions, when asked for.
    covariances: Option<[Option<Matrix3<f64>>; LEG_COUNT]>,
}

impl<'a> CameraNoise<'a> {
    /// `camera` watching `robot`, with `noise` on every edge point ([`NoiseMode::EdgePoints`]),
    /// from the ChaCha8 generator seeded with `seed`.
    pub fn new(camera: &'a Camera, robot: &'a Robot, noise: EdgeNoise, seed: u64) -> Self {
        Self {
            camera,
            robot,
            noise,
            mode: NoiseMode::EdgePoints,
            rng: ChaCha8Rng::seed_from_u64(seed),
            covariances: None,
        }
    }

    /// The same, also giving the covariance of every measured direction (at the sample's
    /// scene, [`crate::camera::Scene::stats`]) to the weighted controller
    /// ([`Measurement::covariances`]).
    pub fn with_covariances(self) -> Self {
        Self {
            covariances: Some([None; LEG_COUNT]),
            ..self
        }
    }

    /// The same with the limbs drawn as `mode` says.
    pub fn with_mode(self, mode: NoiseMode) -> Self {
        Self { mode, ..self }
    }
}

impl Measurement for CameraNoise<'_> {
    fn measure(&mut self, _pose: &Pose, state: &LegState, observed: &[usize]) -> Result<LegState> {
        let scene = self.camera.scene_from_state(self.robot, state)?;
        let mut measured = *state;
        for &n in observed {
            if let Some(c) = &mut self.covariances {
                let (u, stats) =
                    scene.measure_direction_and_stats(n, &self.noise, self.mode, &mut self.rng)?;
                measured.directions[n] = u;
                c[n] = stats.covariance;
            } else {
                measured.directions[n] =
                    scene.measure_direction(n, &self.noise, self.mode, &mut self.rng)?;
            }
        }
        Ok(measured)
    }

    fn covariances(&self) -> Option<&[Option<Matrix3<f64>>; LEG_COUNT]> {
        self.covariances.as_ref()
    }

    /// The largest principal standard deviation (in depth) of the observed legs' rebuilt
    /// directions (docs/camera.md); zero when the scene cannot be built.
    fn sigma(&self, state: &LegState, observed: &[usize]) -> f64 {
        let Ok(scene) = self.camera.scene_from_state(self.robot, state) else {
            return 0.0;
        };
        observed
            .iter()
            .filter_map(|&n| scene.stats(n, &self.noise).sigma_depth)
            .fold(0.0, f64::max)
    }
}

/// A uniformly random unit vector inside the cone of half-angle `phi` about `u`:
/// `cos a` uniform in `[cos phi, 1]`, the azimuth uniform in `[0, 2 pi)`.
pub(crate) fn noisy(u: &Vector3<f64>, phi: f64, rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let cos_a = 1.0 - rng.random::<f64>() * (1.0 - phi.cos());
    let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
    let beta = rng.random::<f64>() * std::f64::consts::TAU;
    let helper = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = u.cross(&helper).normalize();
    let e2 = u.cross(&e1);
    (u * cos_a + (e1 * beta.cos() + e2 * beta.sin()) * sin_a).normalize()
}

/// The sensor a simulation's options and camera ask for: the camera's noisy limbs (with their
/// covariances when [`super::SimOptions::weighted`]), else the noise cone when
/// [`super::SimOptions::noise`] > 0, else exact measurements.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)] // one per simulation: boxing would gain nothing
pub enum Sensor<'a> {
    /// [`Exact`].
    Exact(Exact),
    /// [`ConeNoise`].
    Cone(ConeNoise),
    /// [`CameraNoise`].
    Camera(CameraNoise<'a>),
}

impl<'a> Sensor<'a> {
    /// The sensor for `options` and an optional camera with its edge noise.
    pub fn new(
        robot: &'a Robot,
        options: &super::SimOptions,
        camera: Option<(&'a Camera, EdgeNoise)>,
    ) -> Self {
        match camera {
            Some((c, noise)) => {
                let seen = CameraNoise::new(c, robot, noise, options.seed);
                Sensor::Camera(if options.weighted {
                    seen.with_covariances()
                } else {
                    seen
                })
            }
            None if options.noise > 0.0 => {
                Sensor::Cone(ConeNoise::new(options.noise, options.seed))
            }
            None => Sensor::Exact(Exact),
        }
    }

    fn inner(&mut self) -> &mut dyn Measurement {
        match self {
            Sensor::Exact(m) => m,
            Sensor::Cone(m) => m,
            Sensor::Camera(m) => m,
        }
    }
}

impl Measurement for Sensor<'_> {
    fn measure(&mut self, pose: &Pose, state: &LegState, observed: &[usize]) -> Result<LegState> {
        self.inner().measure(pose, state, observed)
    }

    fn covariances(&self) -> Option<&[Option<Matrix3<f64>>; LEG_COUNT]> {
        match self {
            Sensor::Exact(m) => m.covariances(),
            Sensor::Cone(m) => m.covariances(),
            Sensor::Camera(m) => m.covariances(),
        }
    }

    fn sigma(&self, state: &LegState, observed: &[usize]) -> f64 {
        match self {
            Sensor::Exact(m) => m.sigma(state, observed),
            Sensor::Cone(m) => m.sigma(state, observed),
            Sensor::Camera(m) => m.sigma(state, observed),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{CameraPose, Intrinsics};
    use crate::error::SolverError;
    use crate::legs::LegSet;
    use crate::servo::{SimOptions, Verdict, simulate_with};

    fn options(t_end: f64) -> SimOptions {
        SimOptions {
            t_end,
            ignore_leg_range: true,
            ..Default::default()
        }
    }

    /// Low on the side (docs/camera.md's `side.toml`): leg 2 passes behind leg 1.
    fn side_camera() -> Camera {
        Camera::new(
            Intrinsics::new(1280, 1024, 1200.0, 1200.0, 639.5, 511.5).unwrap(),
            CameraPose::look_at([0.0, -1.4, 0.3], [0.0, 0.0, 0.2], [0.0, 0.0, 1.0]).unwrap(),
            [0.015; 6],
            (0.0, 1.0),
            20.0,
        )
        .unwrap()
    }

    fn motion() -> (Pose, Pose) {
        (
            Pose::from_position(0.0, 0.0, 0.3),
            Pose::from_position(0.0, -0.06, 0.4),
        )
    }

    /// Noiseless limbs rebuild the true directions: the run is the exact one.
    #[test]
    fn noiseless_camera_reproduces_exact_measurements() {
        let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
        let (from, to) = motion();
        let legs = LegSet::parse("1,3,5").unwrap();
        let o = options(1.0);
        let exact = simulate_with(&robot, &legs, &from, &to, &o, &mut Exact).unwrap();
        let noise = EdgeNoise::new(0.0, 50).unwrap();
        let mut sensor = CameraNoise::new(&camera, &robot, noise, 3);
        let seen = simulate_with(&robot, &legs, &from, &to, &o, &mut sensor).unwrap();
        assert_eq!(seen.verdict, exact.verdict);
        assert_eq!(seen.steps, exact.steps);
        let (a, b) = (seen.final_pose(), exact.final_pose());
        assert!(a.distance_to(&b) < 1e-9 && a.angle_to(&b) < 1e-9, "{a} {b}");
        let end = crate::kinematics::inverse(&robot, &a).unwrap();
        assert_eq!(sensor.sigma(&end, legs.indices()), 0.0);
    }

    /// Edge noise: seeded, every measured direction a unit vector within a few of the camera's
    /// standard deviations of the true one, and the run converged within the noise.
    #[test]
    fn camera_noise_is_seeded_and_within_its_covariance() {
        let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
        let (from, to) = motion();
        let state = crate::kinematics::inverse(&robot, &from).unwrap();
        let observed = [0, 2, 4];
        let mut sensor = CameraNoise::new(&camera, &robot, EdgeNoise::default(), 11);
        let sigma = sensor.sigma(&state, &observed);
        assert!(sigma > 1e-4 && sigma < 1e-1, "{sigma}");
        let mut again = CameraNoise::new(&camera, &robot, EdgeNoise::default(), 11);
        let mut other = CameraNoise::new(&camera, &robot, EdgeNoise::default(), 12);
        for _ in 0..50 {
            let m = sensor.measure(&from, &state, &observed).unwrap();
            assert_eq!(m, again.measure(&from, &state, &observed).unwrap());
            assert_ne!(m, other.measure(&from, &state, &observed).unwrap());
            for n in 0..crate::legs::LEG_COUNT {
                let (u, v) = (m.directions[n], state.directions[n]);
                assert!((u.norm() - 1.0).abs() < 1e-12);
                if observed.contains(&n) {
                    assert!(u.cross(&v).norm() < 6.0 * sigma, "leg {}", n + 1);
                } else {
                    assert_eq!(u, v);
                }
            }
        }
        let legs = LegSet::parse("1,3,5").unwrap();
        let sim = simulate_with(&robot, &legs, &from, &to, &options(4.0), &mut sensor).unwrap();
        assert_eq!(sim.verdict, Verdict::ConvergedToGoal);
        assert!(sim.last.position_error > 0.0);
    }

    /// A leg that passes behind another stops the run, naming the leg, the time and why, at
    /// a pose where the leg is indeed not observable.
    #[test]
    fn losing_sight_of_a_leg_stops_the_run() {
        let (robot, camera) = (Robot::deltalab(), side_camera());
        let from = Pose::from_position(0.05, 0.0, 0.3);
        let to = Pose::from_position(-0.1, 0.1, 0.3);
        assert!(
            camera
                .scene(&robot, &from)
                .unwrap()
                .visibility(1)
                .observable
        );
        assert!(!camera.scene(&robot, &to).unwrap().visibility(1).observable);
        let legs = LegSet::parse("1,2,4").unwrap();
        let noise = EdgeNoise::new(0.0, 50).unwrap();
        let mut sensor = CameraNoise::new(&camera, &robot, noise, 1);
        let sim = simulate_with(&robot, &legs, &from, &to, &options(3.0), &mut sensor).unwrap();
        let Verdict::Unobservable { t, leg, reason } = &sim.verdict else {
            panic!("{:?}", sim.verdict);
        };
        assert_eq!(*leg, 2);
        assert!(
            *t > 0.0 && *t < 3.0 && (*t - sim.last.t).abs() < 1e-12,
            "{t}"
        );
        assert!(reason.contains("px"), "{reason}");
        assert_eq!(sim.verdict.name(), "unobservable");
        let end = camera.scene(&robot, &sim.final_pose()).unwrap();
        assert!(!end.visibility(1).observable);
        // At the start pose the same loss is a refusal.
        let mut sensor = CameraNoise::new(&camera, &robot, noise, 1);
        let e = simulate_with(&robot, &legs, &to, &from, &options(3.0), &mut sensor).unwrap_err();
        assert!(
            matches!(&e, SolverError::Unobservable { leg: 2, reason } if reason.contains("start pose")),
            "{e}"
        );
    }
}
