//! The measurement step of the servo: the leg directions the controller sees.
//!
//! A [`Measurement`] turns the real robot's state at a sample into the *measured* leg state of
//! the observed legs (directions; the lengths are the encoders' and stay exact). Built in:
//! [`Exact`] (the true directions) and [`ConeNoise`] (each observed direction replaced by one
//! drawn uniformly, in solid angle, inside the cone of half-angle `phi` about the true one, from
//! a seeded ChaCha8 generator). Other sensors (e.g. directions rebuilt from the noisy image
//! limbs of a camera) plug in as further implementations and run through
//! [`super::simulate_with`].

use crate::error::Result;
use crate::kinematics::LegState;
use crate::legs::LEG_COUNT;
use crate::pose::Pose;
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
