//! The edge-noise model (docs/camera.md): the covariance of a rebuilt leg direction, and a sampler of
//! noisy limbs for simulation.
//!
//! **Edge points.** `N` points per limb (default 50), evenly spaced over its visible pieces of
//! at least `min_segment_px` (end points included; several pieces, when another leg splits the
//! limb, are laid end to end), each displaced across the line by Gaussian noise of `sigma` px
//! (default 0.1), then fitted by total least squares. For points at abscissae `x_k` along the
//! line, to first order the fitted angle has variance `sigma^2 / sum (x_k - x_bar)^2` and the
//! offset at the centroid `sigma^2 / N`, uncorrelated; on one segment of length `L` the
//! centroid is the midpoint and `sum (x_k - x_bar)^2 = N (N + 1) L^2 / (12 (N - 1))`, which gives
//! the `12 sigma^2 (N - 1) / (N (N + 1) L^2)`.
//!
//! **Propagation.** With `l = (nu, -nu . m)` (unit normal `nu` of the pixel line, centroid `m`,
//! direction `t = (-nu_y, nu_x)`), turning the line by `dphi` about `m` and shifting it by `do`
//! along `nu` give `dl = dphi (-t, t . m) + do (0, 0, -1)`; then
//! `dn = (I - n n^T) K^T dl / |K^T l|`
//! ([`Intrinsics::normal_jacobian`]) and
//! `du = (I - u u^T)(-[n2]x dn1 + [n1]x dn2) / sin(2 th)`
//! ([`super::reconstruction::direction_jacobian`]); the two limbs are independent, and the base
//! frame covariance is `R Sigma_c R^T`. It has rank 2 (`du` is orthogonal to `u`). Its
//! principal standard deviations are taken in the plane `(h^, w)`: along `w` (depth, the leg
//! tilting towards or away from the camera) limb tilts are amplified by `kappa = d / (2 r)`,
//! along `h^` (in the image) by `1 / (2 cos th) ~ 1/2`.
//!
//! **Sampler.** [`NoiseMode::EdgePoints`] gives the total-least-squares fit of the `N` noisy
//! points (what a detector does), drawn from the fit's sufficient statistics (two Gaussians and
//! one `chi^2_(N-2)`, [`LimbFit::sample_fit`]: the same law as drawing the points, at a cost
//! independent of `N`); [`NoiseMode::Linearised`] draws the fitted line's angle and offset from
//! their first-order law (two Gaussians per limb).

use super::model::{Camera, DEFAULT_POINTS, DEFAULT_SIGMA_PX, Intrinsics};
use super::projection::{LegProjection, PixelLine};
use super::reconstruction::direction_jacobian;
use super::visibility::{LegVisibility, piece_pixels};
use crate::error::{Result, SolverError};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Most edge points per limb.
pub const MAX_POINTS: usize = 1_000_000;

/// Largest edge noise (px).
pub const MAX_SIGMA_PX: f64 = 1e6;

/// The edge-noise model: `points` per limb, each displaced by Gaussian noise of `sigma_px`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeNoise {
    /// Standard deviation of each edge point across the line (px).
    pub sigma_px: f64,
    /// Edge points per limb (at least 2).
    pub points: usize,
}

impl Default for EdgeNoise {
    /// 50 points per limb, 0.1 px (docs/camera.md).
    fn default() -> Self {
        Self {
            sigma_px: DEFAULT_SIGMA_PX,
            points: DEFAULT_POINTS,
        }
    }
}

impl EdgeNoise {
    /// Validated: `sigma_px` finite in `[0, MAX_SIGMA_PX]`, `points` in `2..=MAX_POINTS`.
    pub fn new(sigma_px: f64, points: usize) -> Result<Self> {
        if !(sigma_px.is_finite() && (0.0..=MAX_SIGMA_PX).contains(&sigma_px)) {
            return Err(SolverError::InvalidParameter(format!(
                "edge noise sigma must be finite and in [0, {MAX_SIGMA_PX:e}] px, got {sigma_px}"
            )));
        }
        if !(2..=MAX_POINTS).contains(&points) {
            return Err(SolverError::InvalidParameter(format!(
                "edge points per limb must be 2 to {MAX_POINTS}, got {points}"
            )));
        }
        Ok(Self { sigma_px, points })
    }
}

/// How [`super::Scene::measure_limbs`] draws a noisy limb.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NoiseMode {
    /// `N` noisy edge points, fitted by total least squares.
    #[default]
    EdgePoints,
    /// The fitted line's angle and centroid offset drawn from their linearised law.
    Linearised,
}

/// The edge points of one limb: where they lie on its (noiseless) pixel line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbFit {
    /// The noiseless pixel line (sign of `K^-T n`).
    pub line: PixelLine,
    /// Unit normal `nu = (a, b)` of the line.
    pub normal: Vector2<f64>,
    /// Unit tangent, from the first visible piece towards the last.
    pub tangent: Vector2<f64>,
    /// Origin of the abscissae: the first end of the first piece (px).
    pub origin: Vector2<f64>,
    /// Fitted pieces as abscissae `[x0, x1]` from `origin` (px), at most 8.
    pub pieces: [(f64, f64); 8],
    /// Number of pieces.
    pub n_pieces: usize,
    /// Total length of the pieces (px).
    pub length_px: f64,
    /// Number of edge points.
    pub points: usize,
    /// Centroid abscissa of the edge points (px).
    pub centroid: f64,
    /// `sum (x_k - x_bar)^2` over the edge points (px^2).
    pub spread: f64,
}

impl LimbFit {
    /// The fit geometry of limb `j` of `p` from its visible pieces of at least
    /// `min_segment_px`; `None` when there is none (or the line is undefined).
    pub fn new(
        k: &Intrinsics,
        p: &LegProjection,
        j: usize,
        vis: &LegVisibility,
        min_segment_px: f64,
        points: usize,
    ) -> Option<Self> {
        let line = k.pixel_line(&p.normals[j])?;
        let normal = Vector2::new(line.0.x, line.0.y);
        let mut ends = [[Vector2::zeros(); 2]; 8];
        let mut n = 0;
        for &piece in vis.limbs[j].visible.as_slice() {
            let px = piece_pixels(k, p, j, piece);
            if (px[1] - px[0]).norm() >= min_segment_px.max(f64::MIN_POSITIVE) && n < 8 {
                ends[n] = px;
                n += 1;
            }
        }
        if n == 0 {
            return None;
        }
        let origin = ends[0][0];
        let far = ends[n - 1][1];
        let dir = far - origin;
        let tangent = if dir.norm() > 0.0 {
            dir / dir.norm()
        } else {
            Vector2::new(-normal.y, normal.x)
        };
        let mut pieces = [(0.0, 0.0); 8];
        let mut length_px = 0.0;
        for i in 0..n {
            let x0 = (ends[i][0] - origin).dot(&tangent);
            let x1 = (ends[i][1] - origin).dot(&tangent);
            pieces[i] = (x0.min(x1), x0.max(x1));
            length_px += (x1 - x0).abs();
        }
        let mut fit = Self {
            line,
            normal,
            tangent,
            origin,
            pieces,
            n_pieces: n,
            length_px,
            points,
            centroid: 0.0,
            spread: 0.0,
        };
        if n == 1 {
            let (x0, x1) = pieces[0];
            let l = x1 - x0;
            let nf = points as f64;
            fit.centroid = 0.5 * (x0 + x1);
            fit.spread = nf * (nf + 1.0) * l * l / (12.0 * (nf - 1.0));
        } else {
            let (mut sum, mut sum2) = (0.0, 0.0);
            let c0 = fit.abscissa(0);
            for a in fit.abscissae() {
                let x = a - c0;
                sum += x;
                sum2 += x * x;
            }
            let nf = points as f64;
            fit.centroid = c0 + sum / nf;
            fit.spread = (sum2 - sum * sum / nf).max(0.0);
        }
        Some(fit)
    }

    /// Abscissa (px) of edge point `i` of `points`: evenly spaced by arc length over the
    /// pieces laid end to end, both ends included.
    pub fn abscissa(&self, i: usize) -> f64 {
        let sigma = if self.points > 1 {
            self.length_px * i as f64 / (self.points - 1) as f64
        } else {
            0.0
        };
        let mut acc = 0.0;
        for &(x0, x1) in &self.pieces[..self.n_pieces] {
            let l = x1 - x0;
            if sigma <= acc + l {
                return x0 + (sigma - acc).max(0.0);
            }
            acc += l;
        }
        self.pieces[self.n_pieces - 1].1
    }

    /// The abscissae of all the edge points in order: [`LimbFit::abscissa`] of
    /// `0, 1, ..., points - 1`, the same values, from one walk over the pieces (the arc length
    /// `sigma_i = length_px i / (points - 1)` grows with `i`, so each point's piece is at or
    /// after the previous point's).
    pub fn abscissae(&self) -> impl Iterator<Item = f64> + '_ {
        let pieces = &self.pieces[..self.n_pieces];
        let (mut k, mut acc) = (0, 0.0);
        (0..self.points).map(move |i| {
            let sigma = if self.points > 1 {
                self.length_px * i as f64 / (self.points - 1) as f64
            } else {
                0.0
            };
            while let Some(&(x0, x1)) = pieces.get(k) {
                let l = x1 - x0;
                if sigma <= acc + l {
                    return x0 + (sigma - acc).max(0.0);
                }
                acc += l;
                k += 1;
            }
            self.pieces[self.n_pieces - 1].1
        })
    }

    /// The centroid of the edge points (px).
    pub fn centroid_px(&self) -> Vector2<f64> {
        self.origin + self.tangent * self.centroid
    }

    /// Variances of the fitted line's angle (rad^2) and of its offset at the centroid (px^2).
    pub fn variances(&self, sigma_px: f64) -> (f64, f64) {
        let s2 = sigma_px * sigma_px;
        let var_angle = if self.spread > 0.0 {
            s2 / self.spread
        } else {
            f64::INFINITY
        };
        (var_angle, s2 / self.points as f64)
    }

    /// `dl/d(angle, offset)` at the centroid `m`: the columns `(-t, t . m)` and `(0, 0, -1)`,
    /// with `t = (-b, a)` (the line's direction turned towards its normal by the angle).
    pub fn line_jacobian(&self) -> [Vector3<f64>; 2] {
        let t = Vector2::new(-self.normal.y, self.normal.x);
        let m = self.centroid_px();
        [
            Vector3::new(-t.x, -t.y, t.dot(&m)),
            Vector3::new(0.0, 0.0, -1.0),
        ]
    }

    /// The line turned by `angle` about the centroid (its direction `t = (-b, a)` becomes
    /// `t cos + nu sin`) and shifted by `offset` along its normal: the exact perturbation that
    /// [`LimbFit::line_jacobian`] linearises.
    pub fn perturbed(&self, angle: f64, offset: f64) -> PixelLine {
        let t = Vector2::new(-self.normal.y, self.normal.x);
        let nu = self.normal * angle.cos() - t * angle.sin();
        let m = self.centroid_px() + self.normal * offset;
        PixelLine(Vector3::new(nu.x, nu.y, -nu.dot(&m)))
    }

    /// The covariance (3x3) of the fitted pixel line `l` (scaled as [`LimbFit::line`]).
    pub fn line_covariance(&self, noise: &EdgeNoise) -> Matrix3<f64> {
        let (va, vo) = self.variances(noise.sigma_px);
        let [ja, jo] = self.line_jacobian();
        ja * ja.transpose() * va + jo * jo.transpose() * vo
    }

    /// Fits `N` noisy edge points (total least squares); the noise of point `k` across the
    /// line is `eps(k)`.
    pub fn fit_points(&self, mut eps: impl FnMut(usize) -> f64) -> PixelLine {
        let n = self.points as f64;
        let x_ref = self.centroid;
        let (mut sx, mut se, mut sxx, mut sxe, mut see) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, a) in self.abscissae().enumerate() {
            let x = a - x_ref;
            let e = eps(i);
            sx += x;
            se += e;
            sxx += x * x;
            sxe += x * e;
            see += e * e;
        }
        let (mx, me) = (sx / n, se / n);
        self.fit_from_moments(mx, me, sxx - sx * mx, sxe - sx * me, see - se * me)
    }

    /// One fit of `N` edge points with independent `N(0, sigma^2)` offsets, drawn from the
    /// fit's sufficient statistics instead of the points: with `e` the offsets and
    /// `S = sum (x_k - x_bar)^2`, the unit vectors `1/sqrt(N)` and `(x - x_bar)/sqrt(S)` are
    /// orthogonal, so `z1 = sum e_k / sqrt(N)` and `z2 = sum (x_k - x_bar) e_k / sqrt(S)` are
    /// independent `N(0, sigma^2)` and the rest of `|e|^2` is `sigma^2 chi^2_(N-2)`,
    /// independent of both. The fit needs only `mean e = z1 / sqrt(N)`, `c_xx = S`,
    /// `c_xe = sqrt(S) z2` and `c_ee = z2^2 + sigma^2 chi^2_(N-2)`: the same law as
    /// [`LimbFit::fit_points`] with Gaussian offsets, at a cost independent of `N`.
    pub fn sample_fit<R: rand::Rng + ?Sized>(
        &self,
        sigma: f64,
        g: &mut Gaussian,
        rng: &mut R,
    ) -> PixelLine {
        let z1 = sigma * g.sample(rng);
        let z2 = sigma * g.sample(rng);
        let rest = sigma * sigma * chi_square(self.points.saturating_sub(2), g, rng);
        self.fit_from_moments(
            0.0,
            z1 / (self.points as f64).sqrt(),
            self.spread,
            self.spread.sqrt() * z2,
            z2 * z2 + rest,
        )
    }

    /// The total-least-squares line of points whose abscissae (from the centroid) and offsets
    /// have means `mx`, `me` and centred sums of products `cxx`, `cxe`, `cee`: the principal
    /// axis, at angle `phi = atan2(2 c_xe, c_xx - c_ee) / 2` from the tangent, through the mean.
    fn fit_from_moments(&self, mx: f64, me: f64, cxx: f64, cxe: f64, cee: f64) -> PixelLine {
        let x_ref = self.centroid;
        // Direction of the principal axis in the (tangent, normal) frame.
        let phi = 0.5 * (2.0 * cxe).atan2(cxx - cee);
        let t = self.tangent;
        let nu0 = self.normal;
        // The normal of the fitted line: the principal direction turned by +90 degrees, in the
        // sign of nu0.
        let dir = t * phi.cos() + nu0 * phi.sin();
        let mut nu = Vector2::new(-dir.y, dir.x);
        if nu.dot(&nu0) < 0.0 {
            nu = -nu;
        }
        let c = self.origin + t * (x_ref + mx) + nu0 * me;
        PixelLine(Vector3::new(nu.x, nu.y, -nu.dot(&c)))
    }
}

/// The covariance of the rebuilt direction of one leg, in the camera frame, from the fits of
/// its two limbs.
pub fn direction_covariance_camera(
    k: &Intrinsics,
    p: &LegProjection,
    fits: &[LimbFit; 2],
    noise: &EdgeNoise,
) -> Matrix3<f64> {
    let (j1, j2) = direction_jacobian(&p.normals[0], &p.normals[1]);
    let mut out = Matrix3::zeros();
    for (j, jac) in [j1, j2].iter().enumerate() {
        let g = k.normal_jacobian(&fits[j].line.0);
        let sl = fits[j].line_covariance(noise);
        let m = jac * g;
        out += m * sl * m.transpose();
    }
    // Exactly symmetric.
    (out + out.transpose()) * 0.5
}

/// Principal standard deviations `(in_image, depth)` (rad) of a direction covariance given in
/// the camera frame, in the plane `(h^, w)` of the leg: the eigenvalues of the 2x2 block, the
/// one whose eigenvector leans more towards `w` being the depth one.
pub fn principal_sigmas(p: &LegProjection, cov_camera: &Matrix3<f64>) -> (f64, f64) {
    let (h, w) = (p.h_hat, p.w);
    let shh = h.dot(&(cov_camera * h));
    let sww = w.dot(&(cov_camera * w));
    let shw = h.dot(&(cov_camera * w));
    let m = Matrix2::new(shh, shw, shw, sww);
    let tr = m.trace();
    let det = m.determinant();
    let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
    let big = 0.5 * tr + disc;
    let small = (0.5 * tr - disc).max(0.0);
    // Eigenvector of `big`: (shw, big - shh) or (big - sww, shw).
    let v = if (big - shh).abs() + shw.abs() > (big - sww).abs() + shw.abs() {
        Vector2::new(shw, big - shh)
    } else {
        Vector2::new(big - sww, shw)
    };
    let depth_is_big = v.y.abs() >= v.x.abs();
    if depth_is_big {
        (small.sqrt(), big.sqrt())
    } else {
        (big.sqrt(), small.sqrt())
    }
}

/// A standard normal sampler (Marsaglia's polar method) on any generator.
pub struct Gaussian {
    spare: Option<f64>,
}

impl Default for Gaussian {
    fn default() -> Self {
        Self::new()
    }
}

impl Gaussian {
    /// A sampler with no cached value.
    pub fn new() -> Self {
        Self { spare: None }
    }

    /// One draw of `N(0, 1)`.
    pub fn sample<R: rand::Rng + ?Sized>(&mut self, rng: &mut R) -> f64 {
        use rand::RngExt as _;
        if let Some(s) = self.spare.take() {
            return s;
        }
        loop {
            let x = 2.0 * rng.random::<f64>() - 1.0;
            let y = 2.0 * rng.random::<f64>() - 1.0;
            let r2 = x * x + y * y;
            if r2 > 0.0 && r2 < 1.0 {
                let f = (-2.0 * r2.ln() / r2).sqrt();
                self.spare = Some(y * f);
                return x * f;
            }
        }
    }
}

/// A draw of `chi^2` with `k` degrees of freedom: the sum of `k` squared `N(0, 1)` for
/// `k <= 4`, else `2 Gamma(k / 2)` by Marsaglia and Tsang's method (shape at least 2).
pub fn chi_square<R: rand::Rng + ?Sized>(k: usize, g: &mut Gaussian, rng: &mut R) -> f64 {
    use rand::RngExt as _;
    if k <= 4 {
        return (0..k).map(|_| g.sample(rng).powi(2)).sum();
    }
    let d = k as f64 / 2.0 - 1.0 / 3.0;
    let c = 1.0 / (9.0 * d).sqrt();
    loop {
        let x = g.sample(rng);
        let v = 1.0 + c * x;
        if v <= 0.0 {
            continue;
        }
        let v = v * v * v;
        let u: f64 = rng.random();
        if u < 1.0 - 0.0331 * x.powi(4) || u.ln() < 0.5 * x * x + d * (1.0 - v + v.ln()) {
            return 2.0 * d * v;
        }
    }
}

/// Whether `camera`'s limb fits of a leg exist (both limbs observable): the inputs of the
/// covariance and of the sampler.
pub fn limb_fits(
    camera: &Camera,
    p: &LegProjection,
    vis: &LegVisibility,
    noise: &EdgeNoise,
) -> Option<[LimbFit; 2]> {
    if !vis.observable {
        return None;
    }
    let k = &camera.intrinsics;
    let f0 = LimbFit::new(k, p, 0, vis, camera.min_segment_px, noise.points)?;
    let f1 = LimbFit::new(k, p, 1, vis, camera.min_segment_px, noise.points)?;
    Some([f0, f1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::Lcg;

    fn fit_one(l: f64, n: usize) -> LimbFit {
        let line = PixelLine(Vector3::new(0.6, 0.8, -100.0));
        let normal = Vector2::new(0.6, 0.8);
        let tangent = Vector2::new(-0.8, 0.6);
        let mut pieces = [(0.0, 0.0); 8];
        pieces[0] = (0.0, l);
        let origin = Vector2::new(60.0, 80.0);
        let nf = n as f64;
        LimbFit {
            line,
            normal,
            tangent,
            origin,
            pieces,
            n_pieces: 1,
            length_px: l,
            points: n,
            centroid: l / 2.0,
            spread: nf * (nf + 1.0) * l * l / (12.0 * (nf - 1.0)),
        }
    }

    /// `abscissae` gives `abscissa(i)` for every `i`, to the bit, on random sets of 1 to 8
    /// pieces (gaps between them, pieces of zero length) and 2 to 300 points.
    #[test]
    fn abscissae_are_the_abscissa_of_each_point() {
        let mut rng = Lcg(17);
        for _ in 0..2000 {
            let mut f = fit_one(1.0, 2 + (rng.next_f64() * 299.0) as usize);
            f.n_pieces = 1 + (rng.next_f64() * 8.0) as usize;
            let (mut x, mut total) = (rng.range(0.0, 5.0), 0.0);
            for piece in f.pieces.iter_mut().take(f.n_pieces) {
                let l = if rng.next_f64() < 0.1 {
                    0.0
                } else {
                    rng.range(0.0, 300.0)
                };
                *piece = (x, x + l);
                total += l;
                x += l + rng.range(0.0, 80.0);
            }
            f.length_px = total;
            let walked: Vec<u64> = f.abscissae().map(f64::to_bits).collect();
            let each: Vec<u64> = (0..f.points).map(|i| f.abscissa(i).to_bits()).collect();
            assert_eq!(walked, each);
        }
    }

    /// The closed-form spread and the angle variance agree with the points themselves.
    #[test]
    fn spread_formula() {
        for (l, n) in [(100.0, 50), (37.0, 2), (250.0, 7)] {
            let f = fit_one(l, n);
            let xs: Vec<f64> = (0..n).map(|i| f.abscissa(i)).collect();
            assert!((xs[0] - 0.0).abs() < 1e-12 && (xs[n - 1] - l).abs() < 1e-9);
            let mean = xs.iter().sum::<f64>() / n as f64;
            let spread: f64 = xs.iter().map(|x| (x - mean) * (x - mean)).sum();
            assert!((spread - f.spread).abs() < 1e-9 * spread);
            let nf = n as f64;
            let (va, vo) = f.variances(0.1);
            let spec = 12.0 * 0.01 * (nf - 1.0) / (nf * (nf + 1.0) * l * l);
            assert!((va - spec).abs() < 1e-12 * spec);
            assert!((vo - 0.01 / nf).abs() < 1e-15);
        }
    }

    /// `dl/d(angle, offset)` against finite differences of the exact perturbation, and a
    /// noiseless fit returns the line.
    #[test]
    fn line_jacobian_and_exact_fit() {
        let f = fit_one(120.0, 50);
        let [ja, jo] = f.line_jacobian();
        let h = 1e-6;
        let fd_a = (f.perturbed(h, 0.0).0 - f.perturbed(-h, 0.0).0) / (2.0 * h);
        let fd_o = (f.perturbed(0.0, h).0 - f.perturbed(0.0, -h).0) / (2.0 * h);
        assert!((fd_a - ja).norm() < 1e-6, "{fd_a} {ja}");
        assert!((fd_o - jo).norm() < 1e-6, "{fd_o} {jo}");
        let exact = f.fit_points(|_| 0.0);
        assert!((exact.0 - f.line.0).norm() < 1e-12, "{:?}", exact);
        // A tilted, shifted set of points fits to the tilted, shifted line.
        let (a, o): (f64, f64) = (1e-3, 0.2);
        let m = f.centroid;
        let tilted = f.fit_points(|i| o + (f.abscissa(i) - m) * a.tan());
        let want = f.perturbed(a, o);
        assert!((tilted.0 - want.0).norm() < 1e-9, "{:?} {:?}", tilted, want);
    }

    #[test]
    fn gaussian_moments() {
        let mut g = Gaussian::new();
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let x = g.sample(&mut rng);
            s1 += x;
            s2 += x * x;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.01,
            "{mean} {var}"
        );
        let _ = Lcg(0);
    }

    use rand::SeedableRng as _;

    #[test]
    fn chi_square_moments() {
        let mut g = Gaussian::new();
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
        for k in [0usize, 1, 3, 5, 48, 998] {
            let n = 40_000;
            let draws: Vec<f64> = (0..n).map(|_| chi_square(k, &mut g, &mut rng)).collect();
            let mean = draws.iter().sum::<f64>() / n as f64;
            let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
            let kf = k as f64;
            assert!((mean - kf).abs() <= 0.03 * kf, "k {k}: mean {mean}");
            assert!((var - 2.0 * kf).abs() <= 0.06 * kf, "k {k}: var {var}");
        }
    }

    /// The fit drawn from its sufficient statistics has the law of the fit of the drawn
    /// points: the same means and spreads of the fitted angle and offset, also where the
    /// noise is large enough for the fit to be nonlinear.
    #[test]
    fn sufficient_statistics_sample_the_point_fit() {
        let angle_offset = |f: &LimbFit, l: &PixelLine| {
            let nu = Vector2::new(l.0.x, l.0.y);
            let n0 = f.normal;
            let angle = (n0.x * nu.y - n0.y * nu.x).atan2(n0.dot(&nu));
            let m = f.centroid_px();
            (angle, l.0.x * m.x + l.0.y * m.y + l.0.z)
        };
        for (l, n, sigma) in [(60.0, 7, 2.0), (120.0, 50, 0.1), (40.0, 3, 4.0)] {
            let f = fit_one(l, n);
            let mut g = Gaussian::new();
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(9);
            let draws = 20_000;
            let mut stats = [[0.0f64; 4]; 2];
            for _ in 0..draws {
                let by_points = f.fit_points(|_| sigma * g.sample(&mut rng));
                let by_stats = f.sample_fit(sigma, &mut g, &mut rng);
                for (k, line) in [by_points, by_stats].iter().enumerate() {
                    let (a, o) = angle_offset(&f, line);
                    stats[k][0] += a;
                    stats[k][1] += a * a;
                    stats[k][2] += o;
                    stats[k][3] += o * o;
                }
            }
            let d = draws as f64;
            let moments = |s: &[f64; 4]| {
                let (ma, mo) = (s[0] / d, s[2] / d);
                (ma, s[1] / d - ma * ma, mo, s[3] / d - mo * mo)
            };
            let (pa, pva, po, pvo) = moments(&stats[0]);
            let (sa, sva, so, svo) = moments(&stats[1]);
            assert!((sva / pva - 1.0).abs() < 0.05, "angle var {sva} {pva}");
            assert!((svo / pvo - 1.0).abs() < 0.05, "offset var {svo} {pvo}");
            assert!(
                (sa - pa).abs() < 4.0 * (pva * 2.0 / d).sqrt(),
                "angle mean {sa} {pa}"
            );
            assert!(
                (so - po).abs() < 4.0 * (pvo * 2.0 / d).sqrt(),
                "offset mean {so} {po}"
            );
        }
    }

    #[test]
    fn noise_validation() {
        assert!(EdgeNoise::new(0.1, 50).is_ok());
        assert!(EdgeNoise::new(0.0, 2).is_ok());
        assert!(EdgeNoise::new(-0.1, 50).is_err());
        assert!(EdgeNoise::new(f64::NAN, 50).is_err());
        assert!(EdgeNoise::new(0.1, 1).is_err());
    }
}
