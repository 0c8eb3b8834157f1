//! The camera (docs/camera.md): legs seen as image lines, from pixels to directions and back.
//!
//! A camera does not measure the leg directions `u_n`: it sees the two *limbs* of each leg (the
//! contour lines of its cylinder), and `u_n` is rebuilt from them. This module models that
//! mapping for an eye-to-hand pinhole camera (fixed to the base):
//!
//! | module | job |
//! |---|---|
//! | [`model`] | intrinsics, camera pose (look-at, or position + quaternion), leg radii, the camera file, the DeltaLab default |
//! | [`projection`] | a leg to its two limb planes (normals `n1`, `n2`), pixel lines, ViSP's `(rho, theta)` |
//! | [`visibility`] | limb segments clipped to the front half-space and the image; occlusion by nearer legs; observability |
//! | [`reconstruction`] | two limb lines to `u` and the leg's Plucker line; FK from limbs |
//! | [`accuracy`] | eq. 15 over the k-sigma ellipses of the direction covariances; unweighted and weighted 1-sigma pose spreads |
//! | [`map`] | accuracy maps through the camera: over the platform's `(x, y)` or over the camera's eye |
//! | [`noise`] | the edge-noise model: covariance of `u`, principal standard deviations, noisy-limb sampler |
//!
//! # The mapping in brief
//!
//! In the camera frame (origin at the optical centre, `z` forward, `x` right, `y` down), with
//! base joint `A` and direction `u`: `h = A x u`, `d = |h|`, `h^ = h/d`, `w = u x h^`,
//! `sin th = r/d`. The limb planes through the optical centre tangent to the cylinder have the
//! unit normals `n1 = -cos th h^ - sin th w`, `n2 = cos th h^ - sin th w`: both are orthogonal
//! to `u`, and `n . (A + s u) = -sin th (w . A) = -r` because `h^ . A = 0` and `w . A = d`.
//! Their image lines are `l_j ~ K^-T n_j`.
//!
//! Back: `n_j = unit(K^T l_j)`, oriented so that `n . A < 0`; then
//! `n1 x n2 = 2 sin th cos th (h^ x w) = sin(2 th) u` gives `u = unit(n1 x n2)` (sign: from
//! base to platform), and `n2 - n1 = 2 cos th h^` gives the moment `h = r (n2 - n1)/|n1 x n2|`.
//!
//! Noise: differentiating `u = c/|c|`, `c = n1 x n2`, gives
//! `du = (I - u u^T)(dn1 x n2 + n1 x dn2)/sin(2 th)`. A tilt of limb 1 by `e` in its plane's
//! normal direction moves `n1` by `e` along `w`-ish directions; its effect on `u` is divided by
//! `sin(2 th) ~ 2 r/d`: along `w` (depth) the amplification is `kappa = 1/(2 sin th) = d/(2 r)`,
//! across (in the image) `1/(2 cos th) ~ 1/2`. With `d = 1.75` m and `r = 15` mm, `kappa = 58`:
//! an edge fit good to 0.2 mrad gives a direction good to about 10 mrad in depth. A leg seen end
//! on or from far away is a near-singular mapping (large `kappa`); the camera inside a cylinder
//! (`d <= r`) is an error.
//!
//! # Use
//!
//! ```
//! use legsight_solver::camera::{Camera, EdgeNoise, NoiseMode};
//! use legsight_solver::{LegTriple, Pose, Robot};
//! use rand::SeedableRng;
//!
//! let robot = Robot::deltalab();
//! let camera = Camera::deltalab(); // or Camera::from_file(path)
//! let pose = Pose::from_position(-0.1, 0.1, 0.3);
//! let scene = camera.scene(&robot, &pose).unwrap();
//! let noise = EdgeNoise::default(); // 50 points per limb, 0.1 px
//! for leg in 0..6 {
//!     let stats = scene.stats(leg, &noise);
//!     assert!(stats.observable);
//!     let sigma = stats.sigma_depth.unwrap(); // rad, the large one
//!     assert!(sigma > stats.sigma_in_image.unwrap());
//! }
//! // Limbs -> directions -> the 8 assembly modes of the hidden robot.
//! let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
//! let limbs = legs.0.map(|l| scene.pixel_lines(l).unwrap().map(|x| x.to_array()));
//! let fk = camera.solve_from_limbs(&robot, legs, &limbs).unwrap();
//! assert_eq!(fk.n_real(), 2);
//! // A noisy measurement, as a simulator takes it at every sample.
//! let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(1);
//! let u = scene.measure_direction(3, &noise, NoiseMode::EdgePoints, &mut rng).unwrap();
//! assert!((u.norm() - 1.0).abs() < 1e-12);
//! ```

pub mod accuracy;
pub mod map;
pub mod model;
pub mod noise;
pub mod projection;
pub mod reconstruction;
pub mod visibility;

pub use model::{
    Camera, CameraFile, CameraPose, DEFAULT_MIN_SEGMENT_PX, DEFAULT_POINTS, DEFAULT_SIGMA_PX,
    DELTALAB_CAMERA_TOML, Intrinsics,
};
pub use noise::{EdgeNoise, Gaussian, LimbFit, NoiseMode};
pub use projection::{LegProjection, PixelLine, normal_from_rho_theta, rho_theta};
pub use reconstruction::{CameraAxis, PluckerLine, Rebuilt, direction_jacobian, parse_limbs};
pub use visibility::{LegVisibility, LimbVisibility, Pieces};

use crate::error::{Result, SolverError};
use crate::kinematics::{LegState, inverse};
use crate::legs::LEG_COUNT;
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix3, Vector3};

/// What the camera makes of one leg at one pose: the inputs of accuracy and selection through
/// the camera (cheap: no allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegStats {
    /// 0-based leg index.
    pub leg: usize,
    /// Both limbs keep a visible segment of at least `min_segment_px`.
    pub observable: bool,
    /// Visible share of the two limbs' extents.
    pub visible_fraction: f64,
    /// Distance `d` from the optical centre to the leg axis (m).
    pub distance: f64,
    /// `kappa = d / (2 r)`.
    pub kappa: f64,
    /// Covariance of the rebuilt direction, base frame (rank 2); `None` when not observable.
    pub covariance: Option<Matrix3<f64>>,
    /// The same in the camera frame.
    pub covariance_camera: Option<Matrix3<f64>>,
    /// Principal standard deviation in the image (rad).
    pub sigma_in_image: Option<f64>,
    /// Principal standard deviation in depth (rad).
    pub sigma_depth: Option<f64>,
}

/// Everything `observe` reports about one leg.
#[derive(Debug, Clone, PartialEq)]
pub struct LegObservation {
    /// The projection (camera frame).
    pub projection: LegProjection,
    /// What is visible.
    pub visibility: LegVisibility,
    /// The pixel lines of both limbs (`None`: the limb plane is the focal plane).
    pub lines: [Option<PixelLine>; 2],
    /// The direction rebuilt from the noiseless limbs (base frame); `None` when it cannot be
    /// rebuilt (a horizontal leg).
    pub direction: Option<Vector3<f64>>,
    /// Observability, kappa and the covariance.
    pub stats: LegStats,
}

/// The six legs of a robot at one pose, as the camera sees them.
#[derive(Debug, Clone)]
pub struct Scene<'a> {
    camera: &'a Camera,
    robot: &'a Robot,
    state: LegState,
    legs: [LegProjection; LEG_COUNT],
}

impl Camera {
    /// The scene at `pose`: inverse kinematics, then every leg in the camera frame. Fails on a
    /// Type 1 pose and when the camera is inside a leg cylinder.
    pub fn scene<'a>(&'a self, robot: &'a Robot, pose: &Pose) -> Result<Scene<'a>> {
        let state = inverse(robot, pose)?;
        self.scene_from_state(robot, &state)
    }

    /// The scene of legs already through inverse kinematics.
    pub fn scene_from_state<'a>(&'a self, robot: &'a Robot, state: &LegState) -> Result<Scene<'a>> {
        let mut legs = [None; LEG_COUNT];
        for (n, slot) in legs.iter_mut().enumerate() {
            let a = self.pose.point_to_camera(&robot.base_point(n));
            let u = self.pose.vector_to_camera(&state.directions[n]);
            *slot = Some(LegProjection::new(
                n,
                a,
                u,
                state.lengths[n],
                self.leg_radii[n],
            )?);
        }
        Ok(Scene {
            camera: self,
            robot,
            state: *state,
            legs: legs.map(|l| l.expect("set above")),
        })
    }

    /// One noisy measurement of the direction of leg `leg` (0-based, base frame) at `pose`:
    /// [`Camera::scene`] then [`Scene::measure_direction`]. A simulator that measures several
    /// legs at one pose builds the scene once.
    pub fn measure_direction<R: rand::Rng + ?Sized>(
        &self,
        robot: &Robot,
        pose: &Pose,
        leg: usize,
        noise: &EdgeNoise,
        mode: NoiseMode,
        rng: &mut R,
    ) -> Result<Vector3<f64>> {
        self.scene(robot, pose)?
            .measure_direction(leg, noise, mode, rng)
    }
}

impl<'a> Scene<'a> {
    /// The camera.
    pub fn camera(&self) -> &'a Camera {
        self.camera
    }

    /// The robot.
    pub fn robot(&self) -> &'a Robot {
        self.robot
    }

    /// The legs (inverse kinematics) at the scene's pose.
    pub fn state(&self) -> &LegState {
        &self.state
    }

    /// Leg `leg` (0-based) in the camera frame.
    pub fn projection(&self, leg: usize) -> &LegProjection {
        &self.legs[leg]
    }

    /// All six legs in the camera frame.
    pub fn projections(&self) -> &[LegProjection; LEG_COUNT] {
        &self.legs
    }

    /// The pixel lines of the two limbs of leg `leg`. Fails when a limb plane is the focal
    /// plane (no image line).
    pub fn pixel_lines(&self, leg: usize) -> Result<[PixelLine; 2]> {
        let k = &self.camera.intrinsics;
        let p = &self.legs[leg];
        let line = |j: usize| {
            k.pixel_line(&p.normals[j])
                .ok_or_else(|| SolverError::Unobservable {
                    leg: leg + 1,
                    reason: format!("limb {} lies in the focal plane: no image line", j + 1),
                })
        };
        Ok([line(0)?, line(1)?])
    }

    /// What the camera sees of leg `leg`.
    pub fn visibility(&self, leg: usize) -> LegVisibility {
        visibility::leg_visibility(self.camera, &self.legs, leg)
    }

    fn stats_with(&self, leg: usize, vis: &LegVisibility, noise: &EdgeNoise) -> LegStats {
        let fits = noise::limb_fits(self.camera, &self.legs[leg], vis, noise);
        self.stats_with_fits(leg, vis, fits.as_ref(), noise)
    }

    /// The stats of leg `leg` from its visibility and its limb fits (`None`: not observable).
    fn stats_with_fits(
        &self,
        leg: usize,
        vis: &LegVisibility,
        fits: Option<&[LimbFit; 2]>,
        noise: &EdgeNoise,
    ) -> LegStats {
        let p = &self.legs[leg];
        let mut stats = LegStats {
            leg,
            observable: vis.observable,
            visible_fraction: vis.visible_fraction,
            distance: p.distance,
            kappa: p.kappa(),
            covariance: None,
            covariance_camera: None,
            sigma_in_image: None,
            sigma_depth: None,
        };
        if let Some(fits) = fits {
            let cc = noise::direction_covariance_camera(&self.camera.intrinsics, p, fits, noise);
            let r = &self.camera.pose.rotation;
            let cb = r * cc * r.transpose();
            let (si, sd) = noise::principal_sigmas(p, &cc);
            stats.covariance = Some((cb + cb.transpose()) * 0.5);
            stats.covariance_camera = Some(cc);
            stats.sigma_in_image = Some(si);
            stats.sigma_depth = Some(sd);
        }
        stats
    }

    /// Observability, kappa and the direction covariance of leg `leg` under `noise`.
    pub fn stats(&self, leg: usize, noise: &EdgeNoise) -> LegStats {
        let vis = self.visibility(leg);
        self.stats_with(leg, &vis, noise)
    }

    /// Everything about leg `leg`.
    pub fn observe_leg(&self, leg: usize, noise: &EdgeNoise) -> LegObservation {
        let k = &self.camera.intrinsics;
        let p = self.legs[leg];
        let vis = self.visibility(leg);
        let lines = [k.pixel_line(&p.normals[0]), k.pixel_line(&p.normals[1])];
        let direction = match lines {
            [Some(l1), Some(l2)] => self
                .camera
                .rebuild(self.robot, leg, &[l1.to_array(), l2.to_array()])
                .ok()
                .map(|r| r.direction),
            _ => None,
        };
        LegObservation {
            projection: p,
            visibility: vis,
            lines,
            direction,
            stats: self.stats_with(leg, &vis, noise),
        }
    }

    /// Everything about the six legs.
    pub fn observe(&self, noise: &EdgeNoise) -> Vec<LegObservation> {
        (0..LEG_COUNT).map(|l| self.observe_leg(l, noise)).collect()
    }

    /// The edge-point geometry of both limbs of leg `leg`; fails when the leg is not
    /// observable.
    pub fn limb_fits(&self, leg: usize, noise: &EdgeNoise) -> Result<[LimbFit; 2]> {
        self.limb_fits_with(leg, &self.visibility(leg), noise)
    }

    /// [`Scene::limb_fits`] from the leg's visibility, already computed.
    fn limb_fits_with(
        &self,
        leg: usize,
        vis: &LegVisibility,
        noise: &EdgeNoise,
    ) -> Result<[LimbFit; 2]> {
        noise::limb_fits(self.camera, &self.legs[leg], vis, noise).ok_or_else(|| {
            let why: Vec<String> = vis
                .limbs
                .iter()
                .enumerate()
                .filter(|(_, l)| l.longest_px < self.camera.min_segment_px || l.visible.is_empty())
                .map(|(j, l)| {
                    format!(
                        "limb {} shows {:.1} px (longest visible segment; at least {} px needed)",
                        j + 1,
                        l.longest_px,
                        self.camera.min_segment_px
                    )
                })
                .collect();
            SolverError::Unobservable {
                leg: leg + 1,
                reason: why.join(", "),
            }
        })
    }

    /// Noisy pixel lines of the two limbs of leg `leg` (see [`NoiseMode`]).
    pub fn measure_limbs<R: rand::Rng + ?Sized>(
        &self,
        leg: usize,
        noise: &EdgeNoise,
        mode: NoiseMode,
        rng: &mut R,
    ) -> Result<[PixelLine; 2]> {
        let fits = self.limb_fits(leg, noise)?;
        Ok(measure_fits(&fits, noise, mode, rng))
    }

    /// One noisy measurement of the direction of leg `leg` (base frame): noisy limbs
    /// ([`Scene::measure_limbs`]), rebuilt ([`Camera::rebuild`]). This is the call a simulator
    /// makes per observed leg and sample instead of drawing a direction in a cone.
    pub fn measure_direction<R: rand::Rng + ?Sized>(
        &self,
        leg: usize,
        noise: &EdgeNoise,
        mode: NoiseMode,
        rng: &mut R,
    ) -> Result<Vector3<f64>> {
        let lines = self.measure_limbs(leg, noise, mode, rng)?;
        Ok(self
            .camera
            .rebuild(self.robot, leg, &[lines[0].to_array(), lines[1].to_array()])?
            .direction)
    }

    /// [`Scene::measure_direction`] and [`Scene::stats`] of leg `leg` together, from one
    /// visibility computation and one set of limb fits: the same direction (the same draws
    /// from `rng`) and the same stats as the two calls. This is what a weighted simulator
    /// needs per observed leg and sample.
    pub fn measure_direction_and_stats<R: rand::Rng + ?Sized>(
        &self,
        leg: usize,
        noise: &EdgeNoise,
        mode: NoiseMode,
        rng: &mut R,
    ) -> Result<(Vector3<f64>, LegStats)> {
        let vis = self.visibility(leg);
        let fits = self.limb_fits_with(leg, &vis, noise)?;
        let lines = measure_fits(&fits, noise, mode, rng);
        let direction = self
            .camera
            .rebuild(self.robot, leg, &[lines[0].to_array(), lines[1].to_array()])?
            .direction;
        Ok((
            direction,
            self.stats_with_fits(leg, &vis, Some(&fits), noise),
        ))
    }
}

/// Noisy lines from the fits of two limbs.
pub fn measure_fits<R: rand::Rng + ?Sized>(
    fits: &[LimbFit; 2],
    noise: &EdgeNoise,
    mode: NoiseMode,
    rng: &mut R,
) -> [PixelLine; 2] {
    let mut g = Gaussian::new();
    let mut out = [fits[0].line; 2];
    for (j, f) in fits.iter().enumerate() {
        out[j] = match mode {
            NoiseMode::EdgePoints => f.sample_fit(noise.sigma_px, &mut g, rng),
            NoiseMode::Linearised => {
                let (va, vo) = f.variances(noise.sigma_px);
                let a = va.sqrt() * g.sample(rng);
                let o = vo.sqrt() * g.sample(rng);
                f.perturbed(a, o)
            }
        };
    }
    out
}

#[cfg(test)]
mod tests;
