//! Accuracy through the camera (docs/camera.md): the pose errors of eq. 15 when each leg's
//! direction error is the ellipse of its edge-noise covariance instead of a cone.
//!
//! # Error regions
//!
//! The camera gives each observed leg `n` a direction covariance `Sigma_n` (3x3, rank 2, in the
//! tangent plane of `u_n`, see [`super::noise`]). In the right-handed tangent basis `E_n` of
//! [`crate::singularity::tangent_basis`] (the coordinates `c_n = E_n^T du_n` of
//! [`crate::accuracy`]) it is the 2x2 matrix `C_n = E_n^T Sigma_n E_n` ([`tangent_covariance`]).
//! The **k-sigma error region** of leg `n` is the ellipse `c_n = L_n z_n`, `|z_n| <= k`, with
//! `L_n L_n^T = C_n` (the symmetric square root, so a zero covariance is no special case).
//!
//! # The figures
//!
//! With the 3x2 blocks `G_n` of `J^+` ([`crate::accuracy::error_blocks`]), the pose error is
//! `dx = sum_n G^x_n L_n z_n`, `dw = sum_n G^w_n L_n z_n` (eq. 15), so everything of
//! [`crate::accuracy`] carries over with the blocks `G_n L_n` and discs of radius `k`:
//!
//! - the **true maximum** `k max_{|z_n| <= 1} |sum_n G_n L_n z_n|` by the same exact
//!   coordinate ascent ([`crate::accuracy::max_norm_over_discs`]);
//! - the **guaranteed bound** `k sum_n ||G_n L_n||_2`.
//!
//! With an isotropic covariance `Sigma_n = s^2 (I - u_n u_n^T)`, `L_n = s I` and both reduce to
//! the cone results of eq. 15 for `sin(phi) = k s` (a unit test checks it).
//!
//! Beside them, the **1-sigma spread** of the unweighted controller (the least squares
//! `tau = J^+ c` of the servo law): `Sigma_x = G C G^T` with `C = diag(C_n)`, so
//! `position_std = sqrt(tr sum_n G^x_n C_n G^x_n^T)` (m) and the same with `G^w` (rad).
//!
//! # The weighted controller
//!
//! The stacked direction errors `du = M tau + eps` (`M` the 3k x 6 map of the observed legs,
//! `-M_n^T` of eq. 10 about the platform origin) have the block-diagonal covariance
//! `Sigma_U = diag(Sigma_n)`, singular: each `Sigma_n` has rank 2. Its pseudo-inverse is
//! `Sigma_n^+ = E_n C_n^{-1} E_n^T` (`E_n` spans its range, the tangent plane). Since
//! `M_n = E_n J_n` (`J_n` the two rows of leg `n` of the reduced Jacobian `J`),
//!
//! `M^T Sigma_U^+ M = sum_n J_n^T E_n^T E_n C_n^{-1} E_n^T E_n J_n = sum_n J_n^T C_n^{-1} J_n
//! = J^T W J`,  `W = diag(C_n^{-1})`:
//!
//! the rank-2 structure is respected by working in the tangent coordinates, where every
//! `C_n` is a regular 2x2 matrix. The weighted least squares `tau = (J^T W J)^{-1} J^T W c` is
//! the best linear unbiased estimate (Gauss-Markov), with the covariance `(J^T W J)^{-1}`;
//! the unweighted one has `J^+ C J^{+T}`, and their difference is positive semi-definite, so
//! the weighted spread is never larger (equal for three legs, where `J` is square). In the
//! homogeneous, column-scaled `Jc = J diag(I, I/L)` of [`crate::singularity`],
//! `(J^T W J)^{-1} = diag(I, I/L) (Jc^T W Jc)^{-1} diag(I, I/L)` ([`weighted_spread`]).
//!
//! Everything is computed for an edge noise of 1 px and scaled by `sigma_px` (every variance of
//! the noise model is proportional to `sigma_px^2`); a leg that is not observable has no
//! covariance and makes every figure infinite.

use crate::accuracy::{ErrorBlocks, MAX_BLOCKS, NEAR_SINGULAR_DISTANCE, eig2, error_blocks};
use crate::camera::{Camera, EdgeNoise, Scene};
use crate::error::{Result, SolverError};
use crate::legs::LegSet;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::singularity::{ObservedJacobian, analyse, tangent_basis};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Matrix6, SMatrix, Vector3};

/// Default `k` of the k-sigma error regions.
pub const DEFAULT_K_SIGMA: f64 = 3.0;

/// Largest accepted `k`.
pub const MAX_K_SIGMA: f64 = 1e3;

/// A leg with `kappa` above this is a near-singular mapping (the edge tilts are amplified more
/// than a hundredfold in depth).
pub const LARGE_KAPPA: f64 = 100.0;

/// The camera error model of the accuracy analysis: the edge noise and `k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraErrorModel {
    noise: EdgeNoise,
    k_sigma: f64,
}

impl Default for CameraErrorModel {
    fn default() -> Self {
        Self {
            noise: EdgeNoise::default(),
            k_sigma: DEFAULT_K_SIGMA,
        }
    }
}

impl CameraErrorModel {
    /// Validated: `k_sigma` finite in `(0, MAX_K_SIGMA]` (the noise is validated by
    /// [`EdgeNoise::new`]).
    pub fn new(noise: EdgeNoise, k_sigma: f64) -> Result<Self> {
        if !(k_sigma.is_finite() && k_sigma > 0.0 && k_sigma <= MAX_K_SIGMA) {
            return Err(SolverError::InvalidParameter(format!(
                "k-sigma must be finite and in (0, {MAX_K_SIGMA}], got {k_sigma}"
            )));
        }
        Ok(Self { noise, k_sigma })
    }

    /// The edge noise.
    pub fn noise(&self) -> &EdgeNoise {
        &self.noise
    }

    /// `k` of the k-sigma ellipses.
    pub fn k_sigma(&self) -> f64 {
        self.k_sigma
    }

    /// The same model at an edge noise of 1 px.
    fn unit(&self) -> EdgeNoise {
        EdgeNoise {
            sigma_px: 1.0,
            points: self.noise.points,
        }
    }
}

/// `C = E^T Sigma E`: a direction covariance in the tangent coordinates of `u`
/// ([`tangent_basis`]).
pub fn tangent_covariance(sigma: &Matrix3<f64>, u: &Vector3<f64>) -> Matrix2<f64> {
    let (e1, e2) = tangent_basis(u);
    let e = Matrix3x2::from_columns(&[e1, e2]);
    let c = e.transpose() * sigma * e;
    (c + c.transpose()) * 0.5
}

/// The symmetric square root `L` of a symmetric positive semi-definite 2x2 matrix
/// (`L L^T = C`; negative rounding eigenvalues are clamped to zero).
pub fn sqrt2(c: &Matrix2<f64>) -> Matrix2<f64> {
    let (l1, l2, v1, v2) = eig2(c);
    v1 * v1.transpose() * l1.max(0.0).sqrt() + v2 * v2.transpose() * l2.max(0.0).sqrt()
}

/// The figures of one leg set over the product of k-sigma ellipses (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseFigures {
    /// `k max |sum_n G^x_n L_n z_n|` over `|z_n| <= 1` (m).
    pub max_position_error: f64,
    /// The same for the orientation (rad).
    pub max_orientation_error: f64,
    /// `k sum_n ||G^x_n L_n||_2` (m).
    pub bound_position: f64,
    /// `k sum_n ||G^w_n L_n||_2` (rad).
    pub bound_orientation: f64,
    /// `sqrt(tr sum_n G^x_n C_n G^x_n^T)` (m): 1-sigma position spread, unweighted.
    pub position_std: f64,
    /// `sqrt(tr sum_n G^w_n C_n G^w_n^T)` (rad).
    pub orientation_std: f64,
}

/// The k-sigma maxima, bounds and unweighted 1-sigma spreads of eq. 15 for the blocks `b` and
/// the tangent covariances `covariances` (one per observed leg, in the order of the blocks).
pub fn ellipse_figures(b: &ErrorBlocks, covariances: &[Matrix2<f64>], k: f64) -> EllipseFigures {
    let n = b.k.min(covariances.len());
    let mut gx = [Matrix3x2::zeros(); MAX_BLOCKS];
    let mut gw = [Matrix3x2::zeros(); MAX_BLOCKS];
    let (mut vx, mut vw) = (0.0, 0.0);
    for i in 0..n {
        let l = sqrt2(&covariances[i]);
        gx[i] = b.position[i] * l;
        gw[i] = b.orientation[i] * l;
        // tr(G C G^T) = |G L|_F^2.
        vx += gx[i].norm_squared();
        vw += gw[i].norm_squared();
    }
    let (px, _, bx) = crate::accuracy::maximise_blocks(&gx[..n]);
    let (pw, _, bw) = crate::accuracy::maximise_blocks(&gw[..n]);
    EllipseFigures {
        max_position_error: k * px,
        max_orientation_error: k * pw,
        bound_position: k * bx,
        bound_orientation: k * bw,
        position_std: vx.sqrt(),
        orientation_std: vw.sqrt(),
    }
}

/// The 6x6 covariance `(J^T W J)^{-1}` of the weighted least-squares twist `(dx, dw)`
/// (`W = diag(C_n^{-1})`, see the module docs), or `None` when some `C_n` or `J^T W J` is not
/// invertible.
pub fn weighted_covariance(
    jac: &ObservedJacobian,
    covariances: &[Matrix2<f64>],
) -> Option<Matrix6<f64>> {
    let k = jac.k.min(covariances.len());
    let mut a = Matrix6::zeros();
    for (n, c) in covariances.iter().enumerate().take(k) {
        let w = c.try_inverse()?;
        let mut rows = SMatrix::<f64, 2, 6>::zeros();
        for r in 0..2 {
            for col in 0..6 {
                rows[(r, col)] = jac.h[(2 * n + r, col)] / jac.lengths[n];
            }
        }
        a += rows.transpose() * w * rows;
    }
    let inv = a.cholesky()?.inverse();
    // Undo the column scaling: diag(I, I/L) inv diag(I, I/L).
    let mut out = inv;
    for i in 0..6 {
        for j in 0..6 {
            let s = if i >= 3 { jac.scale } else { 1.0 } * if j >= 3 { jac.scale } else { 1.0 };
            out[(i, j)] /= s;
        }
    }
    Some(out)
}

/// The 1-sigma spreads `(position_std, orientation_std)` of the weighted controller:
/// `sqrt` of the traces of the position and orientation blocks of [`weighted_covariance`].
pub fn weighted_spread(jac: &ObservedJacobian, covariances: &[Matrix2<f64>]) -> Option<(f64, f64)> {
    let s = weighted_covariance(jac, covariances)?;
    let tx = s[(0, 0)] + s[(1, 1)] + s[(2, 2)];
    let tw = s[(3, 3)] + s[(4, 4)] + s[(5, 5)];
    Some((tx.max(0.0).sqrt(), tw.max(0.0).sqrt()))
}

/// What the camera makes of one observed leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegFigures {
    /// 0-based leg index.
    pub leg: usize,
    /// Both limbs keep a visible segment of at least `min_segment_px`.
    pub observable: bool,
    /// `kappa = d / (2 r)`.
    pub kappa: f64,
    /// Principal standard deviation of `u` in the image (rad); `None` when not observable.
    pub sigma_in_image: Option<f64>,
    /// Principal standard deviation of `u` in depth (rad); `None` when not observable.
    pub sigma_depth: Option<f64>,
}

/// Accuracy of one observed leg set at one pose through the camera.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraAccuracy {
    /// `k` of the k-sigma ellipses.
    pub k_sigma: f64,
    /// Edge noise (px).
    pub sigma_px: f64,
    /// Maxima, bounds and unweighted spreads (all `+inf` when a leg is not observable or at a
    /// Type 2 singularity).
    pub figures: EllipseFigures,
    /// Weighted 1-sigma spreads `(position m, orientation rad)` for 4 to 6 legs.
    pub weighted: Option<(f64, f64)>,
    /// The observed legs, in the order of the set.
    pub legs: Vec<LegFigures>,
    /// Every observed leg is observable.
    pub observable: bool,
    /// Largest `kappa` of the observed legs.
    pub kappa_max: f64,
    /// Singularity distance of the leg set at the pose.
    pub singularity_distance: f64,
    /// Type 2 singularity: the figures are `+inf`.
    pub singular: bool,
    /// `singularity_distance < NEAR_SINGULAR_DISTANCE`.
    pub near_singular: bool,
}

impl CameraAccuracy {
    /// The maxima, bounds and singularity figures in the cone's record
    /// ([`crate::accuracy::Accuracy`], `phi` NaN: there is no cone), for the keys both
    /// analyses share.
    pub fn as_cone_record(&self) -> crate::accuracy::Accuracy {
        let f = &self.figures;
        crate::accuracy::Accuracy {
            phi: f64::NAN,
            max_position_error: f.max_position_error,
            max_orientation_error: f.max_orientation_error,
            bound_position: f.bound_position,
            bound_orientation: f.bound_orientation,
            singularity_distance: self.singularity_distance,
            singular: self.singular,
            near_singular: self.near_singular,
        }
    }
}

/// Every figure times `s` (all are linear in the edge noise).
fn scaled(f: &EllipseFigures, s: f64) -> EllipseFigures {
    EllipseFigures {
        max_position_error: f.max_position_error * s,
        max_orientation_error: f.max_orientation_error * s,
        bound_position: f.bound_position * s,
        bound_orientation: f.bound_orientation * s,
        position_std: f.position_std * s,
        orientation_std: f.orientation_std * s,
    }
}

fn infinite() -> EllipseFigures {
    let inf = f64::INFINITY;
    EllipseFigures {
        max_position_error: inf,
        max_orientation_error: inf,
        bound_position: inf,
        bound_orientation: inf,
        position_std: inf,
        orientation_std: inf,
    }
}

/// Accuracy of `legs` at `pose` through `camera` under `model` (see the module docs).
///
/// Errors: a non-finite pose, a Type 1 singularity, the camera inside a leg cylinder. A Type 2
/// singularity or an unobservable leg is not an error: the figures are `+inf`.
///
/// ```
/// use legsight_solver::camera::Camera;
/// use legsight_solver::camera::accuracy::{CameraErrorModel, camera_accuracy};
/// use legsight_solver::{LegSet, Pose, Robot};
/// let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
/// let pose = Pose::from_position(0.0, -0.06, 0.4);
/// let model = CameraErrorModel::default(); // 0.1 px, 50 points, 3 sigma
/// let a = camera_accuracy(&robot, &camera, &LegSet::parse("1,2,5").unwrap(), &pose, &model)
///     .unwrap();
/// assert!(a.observable);
/// let f = a.figures;
/// assert!(f.max_position_error <= f.bound_position && f.position_std < f.max_position_error);
/// let all = camera_accuracy(&robot, &camera, &LegSet::all(), &pose, &model).unwrap();
/// let (wx, _) = all.weighted.unwrap();
/// assert!(wx <= all.figures.position_std);
/// ```
pub fn camera_accuracy(
    robot: &Robot,
    camera: &Camera,
    legs: &LegSet,
    pose: &Pose,
    model: &CameraErrorModel,
) -> Result<CameraAccuracy> {
    let scene = camera.scene(robot, pose)?;
    accuracy_in_scene(&scene, legs, pose, model)
}

/// [`camera_accuracy`] in a scene already built at `pose`.
pub fn accuracy_in_scene(
    scene: &Scene<'_>,
    legs: &LegSet,
    pose: &Pose,
    model: &CameraErrorModel,
) -> Result<CameraAccuracy> {
    let robot = scene.robot();
    let unit = model.unit();
    let s = model.noise.sigma_px;
    let mut figures = Vec::with_capacity(legs.len());
    let mut covs = [Matrix2::zeros(); MAX_BLOCKS];
    let mut observable = true;
    let mut kappa_max = 0.0f64;
    for (slot, &leg) in legs.indices().iter().enumerate() {
        let st = scene.stats(leg, &unit);
        observable &= st.observable && st.covariance.is_some();
        kappa_max = kappa_max.max(st.kappa);
        if let Some(c) = st.covariance {
            covs[slot] = tangent_covariance(&c, &scene.state().directions[leg]);
        }
        figures.push(LegFigures {
            leg,
            observable: st.observable,
            kappa: st.kappa,
            sigma_in_image: st.sigma_in_image.map(|v| v * s),
            sigma_depth: st.sigma_depth.map(|v| v * s),
        });
    }
    let k = legs.len();
    let blocks = error_blocks(robot, legs, pose)?;
    let (fig, distance, singular) = match (&blocks, observable) {
        (None, _) => (infinite(), analyse(robot, legs, pose)?.distance, true),
        (Some(b), false) => (infinite(), b.singularity_distance, false),
        (Some(b), true) => (
            scaled(&ellipse_figures(b, &covs[..k], model.k_sigma), s),
            b.singularity_distance,
            false,
        ),
    };
    let weighted = if k > 3 && observable && !singular {
        let jac = ObservedJacobian::new(robot, legs, pose)?;
        weighted_spread(&jac, &covs[..k]).map(|(x, w)| (x * s, w * s))
    } else {
        None
    };
    Ok(CameraAccuracy {
        k_sigma: model.k_sigma,
        sigma_px: s,
        figures: fig,
        weighted,
        legs: figures,
        observable,
        kappa_max,
        singularity_distance: distance,
        singular,
        near_singular: singular || distance < NEAR_SINGULAR_DISTANCE,
    })
}

#[cfg(test)]
mod tests;
