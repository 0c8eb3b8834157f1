//! Accuracy of the platform pose under leg-observation errors (the paper's eq. 15).
//!
//! To first order, an error `du` on the observed directions gives the pose error
//! `dp = M^{T+} du` (eq. 15). Each `du_n` is tangent to the unit sphere at `u_n` (a direction
//! stays unit): `du_n = E_n c_n` with the right-handed tangent basis `E_n` of
//! [`tangent_basis`](crate::singularity::tangent_basis) and `c_n` in the disc `|c_n| <= rho`.
//! A measured direction inside the cone of axis `u_n` and half angle `phi` has a tangent
//! component of length at most **`rho = sin(phi)`** (the chord `tan(phi)` of the tangent plane
//! differs by `O(phi^3)`, far below the first-order model's own error).
//!
//! With the reduced Jacobian `J` (2k x 6) of [`crate::singularity`], the twist of the platform
//! about its origin is `tau = (dx, dw) = J^+ c` (least squares for `k > 3` legs, the inverse for
//! three), so `dx` is the **position error of the platform origin** (m) and `dw` the
//! **orientation error** (rad, as a rotation vector). Splitting the rows of `J^+` into the
//! position rows `G^x` and orientation rows `G^w`, each a row of 3x2 blocks `G_n`:
//!
//! - the **true maximum** `max |sum_n G_n c_n|` over the product of discs. The norm is convex, so
//!   the maximum lies on the product of circles `|c_n| = rho`; it is found by coordinate ascent in
//!   which each per-leg step is the *exact global* maximiser over its circle given the others
//!   (`maximise_on_circle`), from several starts (each block's top right singular vector, and
//!   alignments with the three left singular directions of the whole row block), iterated to
//!   convergence ([`max_norm_over_discs`]). Starts usually end on the same maximiser (up to the
//!   sign of `c`); an ascent that is visibly converging to a maximiser already found is stopped
//!   there rather than run to the end;
//! - the **guaranteed upper bound** `rho * sum_n ||G_n||_2` (triangle inequality).
//!
//! The maximum is never above the bound and equals it for a single leg.

use crate::error::{Result, SolverError};
use crate::legs::LegSet;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::singularity::{ObservedJacobian, TYPE2_TOLERANCE, analyse};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, SMatrix, Vector2, Vector3};

/// Most blocks [`max_norm_over_discs`] accepts (one per leg).
pub(crate) const MAX_BLOCKS: usize = 6;

/// Below this singularity distance the first-order figures are flagged as unreliable.
pub const NEAR_SINGULAR_DISTANCE: f64 = 1e-6;

/// The disc radius `rho = sin(phi)` of a cone of half angle `phi` (rad), validated:
/// `phi` must be finite with `0 < phi < pi/2`.
///
/// ```
/// use legsight_solver::accuracy::cone_radius;
/// assert!((cone_radius(0.01f64.to_radians()).unwrap() - 1.745e-4).abs() < 1e-7);
/// assert!(cone_radius(0.0).is_err() && cone_radius(f64::NAN).is_err());
/// ```
pub fn cone_radius(phi: f64) -> Result<f64> {
    if !phi.is_finite() || phi <= 0.0 || phi >= std::f64::consts::FRAC_PI_2 {
        return Err(SolverError::InvalidParameter(format!(
            "cone half angle phi must be finite and in (0, 90) deg, got {} deg",
            phi.to_degrees()
        )));
    }
    Ok(phi.sin())
}

/// Spectral norm of a 3x2 block: `sqrt(lambda_max(B^T B))`, in closed form.
#[cfg(test)]
pub(crate) fn spectral_norm(b: &Matrix3x2<f64>) -> f64 {
    let s = b.transpose() * b;
    eig2(&s).0.max(0.0).sqrt()
}

/// `(lambda_1, lambda_2, v_1, v_2)` of a symmetric 2x2 matrix.
pub(crate) type Eig2 = (f64, f64, Vector2<f64>, Vector2<f64>);

/// Eigen-decomposition of a symmetric 2x2 matrix: `(lambda_1, lambda_2, v_1, v_2)` with
/// `lambda_1 >= lambda_2` and orthonormal `v_1`, `v_2`.
pub(crate) fn eig2(s: &Matrix2<f64>) -> Eig2 {
    let (a, b, d) = (s[(0, 0)], s[(0, 1)], s[(1, 1)]);
    let mean = 0.5 * (a + d);
    let rad = (0.5 * (a - d)).hypot(b);
    let theta = 0.5 * (2.0 * b).atan2(a - d);
    let (sn, cs) = theta.sin_cos();
    (
        mean + rad,
        mean - rad,
        Vector2::new(cs, sn),
        Vector2::new(-sn, cs),
    )
}

/// The exact global maximiser of `|a + B c|` over the circle `|c| = rho` (`rho > 0`).
///
/// `|a + B c|^2 = |a|^2 + 2 g^T c + c^T S c` with `g = B^T a`, `S = B^T B`. A point of the circle
/// is a global maximiser iff `(mu I - S) c = g` with `mu >= lambda_max(S)` (the maximisation
/// form of the trust-region subproblem). In the eigenbasis of `S` (`lambda_1 >= lambda_2`,
/// `gamma_i = v_i^T g`) that is the root `s = mu - lambda_1` of the secular equation
/// `gamma_1^2/s^2 + gamma_2^2/(s + lambda_1 - lambda_2)^2 = rho^2`, unique on `s > 0` and
/// bracketed by `[|gamma_1|/rho, |g|/rho]`; it is found by Newton's method on
/// `1/|c(s)| - 1/rho` (concave and increasing, so the iterates rise monotonically from the
/// left end), safeguarded by bisection. The "hard case" (`gamma_1 = 0` and
/// `|gamma_2|/(lambda_1 - lambda_2) <= rho`) is handled in closed form.
#[cfg(test)]
pub(crate) fn maximise_on_circle(a: &Vector3<f64>, b: &Matrix3x2<f64>, rho: f64) -> Vector2<f64> {
    let s = b.transpose() * b;
    maximise_with_gram(&(b.transpose() * a), &s, rho)
}

#[cfg(test)]
fn maximise_with_gram(g: &Vector2<f64>, s: &Matrix2<f64>, rho: f64) -> Vector2<f64> {
    maximise_with_eig(g, &eig2(s), rho, &mut 0.0)
}

/// The circle step with the eigen-decomposition of `S` given (see [`maximise_on_circle`]).
/// `warm` is a guess of the secular root `s` (0: none), updated with the root found.
///
/// With `r_1 = 1/s`, `r_2 = 1/(s + d)` (`d = lambda_1 - lambda_2`), `c(s) = (gamma_1 r_1,
/// gamma_2 r_2)` and `w = c_1^2 r_1 + c_2^2 r_2`, the Newton step on `psi(s) = 1/|c(s)| - 1/rho`
/// is `s <- s - (1 - |c|/rho) |c|^2 / w` (three divisions and a square root per iteration). It
/// stops once a step is below `1e-9 s`: Newton's error is then `O(step^2 / s)`, below rounding.
fn maximise_with_eig(g: &Vector2<f64>, eig: &Eig2, rho: f64, warm: &mut f64) -> Vector2<f64> {
    let &(l1, l2, v1, v2) = eig;
    let d = (l1 - l2).max(0.0);
    let (g1, g2) = (v1.dot(g), v2.dot(g));
    let gg = g1 * g1 + g2 * g2;
    // sqrt of the sum of squares unless it under- or overflows (then the slower hypot).
    let gn = if gg > 1e-290 && gg < 1e290 {
        gg.sqrt()
    } else {
        g1.hypot(g2)
    };
    if gn <= 1e-300 {
        return v1 * rho;
    }
    // Hard case: the component along the top eigenvector (numerically) vanishes.
    if g1.abs() <= 1e-15 * gn {
        let x2 = if d > 0.0 { g2 / d } else { f64::INFINITY };
        if x2.abs() <= rho {
            let x1 = (rho * rho - x2 * x2).max(0.0).sqrt();
            return v1 * x1 + v2 * x2;
        }
    }
    let inv_rho = 1.0 / rho;
    let (mut lo, mut hi) = (g1.abs() * inv_rho, gn * inv_rho);
    let mut t = if *warm > lo && *warm < hi {
        *warm
    } else {
        lo.max(1e-300)
    };
    for _ in 0..100 {
        // psi(t) = 1/|c(t)| - 1/rho: increasing and concave, < 0 (|c| > rho) left of the root.
        let (r1, r2) = (1.0 / t, 1.0 / (t + d));
        let (c1, c2) = (g1 * r1, g2 * r2);
        let n2 = c1 * c1 + c2 * c2;
        let nc = n2.sqrt();
        if nc > rho {
            lo = lo.max(t);
        } else {
            hi = hi.min(t);
        }
        // psi' = w / |c|^3, so psi / psi' = (1 - |c|/rho) |c|^2 / w.
        let w = c1 * c1 * r1 + c2 * c2 * r2;
        let step = (1.0 - nc * inv_rho) * n2 / w;
        let newton = t - step;
        if step.abs() <= 1e-9 * t {
            t = newton;
            break;
        }
        t = if newton > lo && newton < hi && newton.is_finite() {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= 4.0 * f64::EPSILON * t {
            break;
        }
    }
    *warm = t;
    let c = v1 * (g1 / t) + v2 * (g2 / (t + d));
    // Project on the circle (removes the last rounding of the root).
    let n = c.norm();
    if n > 0.0 && n.is_finite() {
        c * (rho / n)
    } else {
        v1 * rho
    }
}

/// The maximum of `|sum_n B_n c_n|` over `|c_n| <= 1` and a maximiser.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscMax {
    /// The maximal norm (for unit discs; scale by `rho` for discs of radius `rho`).
    pub value: f64,
    /// A maximiser, one unit 2-vector per block.
    pub c: Vec<Vector2<f64>>,
    /// The bound `sum_n ||B_n||_2`.
    pub bound: f64,
}

/// Maximises `|sum_n B_n c_n|` over the product of unit discs `|c_n| <= 1` (1 to 6 blocks) by
/// multi-start coordinate ascent with exact per-block steps (see the module documentation).
///
/// ```
/// use legsight_solver::accuracy::max_norm_over_discs;
/// use nalgebra::Matrix3x2;
/// let b = Matrix3x2::new(1.0, 0.0, 0.0, 2.0, 0.0, 0.0);
/// let m = max_norm_over_discs(&[b, b]).unwrap();
/// assert!((m.value - 4.0).abs() < 1e-12 && (m.bound - 4.0).abs() < 1e-12);
/// ```
pub fn max_norm_over_discs(blocks: &[Matrix3x2<f64>]) -> Result<DiscMax> {
    let k = blocks.len();
    if k == 0 || k > MAX_BLOCKS {
        return Err(SolverError::InvalidParameter(format!(
            "expected 1 to {MAX_BLOCKS} blocks, got {k}"
        )));
    }
    if blocks.iter().any(|b| b.iter().any(|v| !v.is_finite())) {
        return Err(SolverError::InvalidParameter(
            "blocks must be finite".to_string(),
        ));
    }
    let (value, c, bound) = maximise_blocks(blocks);
    Ok(DiscMax {
        value,
        c: c[..k].to_vec(),
        bound,
    })
}

/// The solver behind [`max_norm_over_discs`], allocation free: `(max, maximiser, bound)`.
pub(crate) fn maximise_blocks(blocks: &[Matrix3x2<f64>]) -> (f64, [Vector2<f64>; MAX_BLOCKS], f64) {
    maximise_blocks_with(blocks, true)
}

/// Most ascent starts: three from the whole row block and one per block.
const MAX_STARTS: usize = 3 + MAX_BLOCKS;

/// Most sweeps of one ascent.
const MAX_SWEEPS: usize = 200;

/// An ascent whose iterate `c`, after a sweep, is within this distance of a maximiser `p` already
/// found, `max_n |c_n - s p_n| < SAME_MAXIMISER` for a sign `s = +-1` (`c -> -c` keeps the norm
/// and commutes with the exact steps), is abandoned: it converges to that maximiser.
const SAME_MAXIMISER: f64 = 1e-6;

/// An ascent is also abandoned when its distance to a maximiser already found is below
/// `JOINING` and fell by at least the factor `JOINING_RATE` in the last sweep: it is then in
/// the linear regime of the ascent's convergence to that maximiser (typical rates are
/// 1e-2 to 1e-4 per sweep), two sweeps before it would meet [`SAME_MAXIMISER`].
const JOINING: f64 = 1e-3;

/// See [`JOINING`].
const JOINING_RATE: f64 = 0.1;

/// [`maximise_blocks`], with (`dedupe`) or without the abandoning of ascents that join a
/// maximiser already found ([`SAME_MAXIMISER`], [`JOINING`]); without, every start runs to
/// convergence (the reference the tests compare with).
fn maximise_blocks_with(
    blocks: &[Matrix3x2<f64>],
    dedupe: bool,
) -> (f64, [Vector2<f64>; MAX_BLOCKS], f64) {
    let k = blocks.len();
    let mut gram = [(0.0, 0.0, Vector2::x(), Vector2::y()); MAX_BLOCKS];
    let mut top = [Vector2::x(); MAX_BLOCKS];
    let mut bound = 0.0;
    let mut whole = Matrix3::zeros();
    for n in 0..k {
        gram[n] = eig2(&(blocks[n].transpose() * blocks[n]));
        let (l1, _, v1, _) = gram[n];
        top[n] = v1;
        bound += l1.max(0.0).sqrt();
        whole += blocks[n] * blocks[n].transpose();
    }
    let mut best = (-1.0, [Vector2::x(); MAX_BLOCKS]);
    let mut found = [[Vector2::zeros(); MAX_BLOCKS]; MAX_STARTS];
    let mut nfound = 0;
    let mut run = |c: &mut [Vector2<f64>; MAX_BLOCKS]| {
        let known = if dedupe { &found[..nfound] } else { &[] };
        if let Some(v) = ascend(blocks, &gram, c, known) {
            if v > best.0 {
                best = (v, *c);
            }
            found[nfound] = *c;
            nfound += 1;
        }
    };
    // Starts aligned with the left singular directions of the whole row block [B_1 ... B_k].
    let eig = whole.symmetric_eigen();
    for i in 0..3 {
        let w = eig.eigenvectors.column(i).into_owned();
        let mut c = [Vector2::zeros(); MAX_BLOCKS];
        for n in 0..k {
            let v = blocks[n].transpose() * w;
            let nv = v.norm();
            c[n] = if nv > 0.0 { v / nv } else { top[n] };
        }
        run(&mut c);
    }
    // Starts from each block's top right singular vector, the others from zero.
    if k > 1 {
        for m in 0..k {
            let mut c = [Vector2::zeros(); MAX_BLOCKS];
            c[m] = top[m];
            run(&mut c);
        }
    } else {
        let mut c = [Vector2::zeros(); MAX_BLOCKS];
        c[0] = top[0];
        run(&mut c);
    }
    (best.0.max(0.0), best.1, bound)
}

/// Coordinate ascent with exact per-block steps from `c` (updated in place); returns the norm,
/// or `None` as soon as the iterate joins one of the `known` maximisers (see [`JOINING`]).
///
/// With the gain `g_j = |T_j|^2 - |T_{j-1}|^2 >= 0` of sweep `j` (`T` the sum `sum_n B_n c_n`)
/// and its rate `r = g_j / g_{j-1}`, the ascent stops when `g_j <= 1e-15 |T_j|^2` (rounding),
/// or when `g_j <= 1e-12 |T_j|^2` and the gains still to come at that linear rate,
/// `g_j r / (1 - r)`, are at most `1e-14 |T_j|^2` (`r < 1`); at most [`MAX_SWEEPS`] sweeps.
fn ascend(
    blocks: &[Matrix3x2<f64>],
    gram: &[Eig2; MAX_BLOCKS],
    c: &mut [Vector2<f64>; MAX_BLOCKS],
    known: &[[Vector2<f64>; MAX_BLOCKS]],
) -> Option<f64> {
    let k = blocks.len();
    let mut total = Vector3::zeros();
    for n in 0..k {
        total += blocks[n] * c[n];
    }
    let mut value = total.norm_squared();
    let mut warm = [0.0; MAX_BLOCKS];
    // Distance to each known maximiser (up to sign) before the sweep.
    let distance = |c: &[Vector2<f64>; MAX_BLOCKS], p: &[Vector2<f64>; MAX_BLOCKS]| {
        let (mut same, mut opposite) = (0.0f64, 0.0f64);
        for n in 0..k {
            same = same.max((c[n] - p[n]).norm_squared());
            opposite = opposite.max((c[n] + p[n]).norm_squared());
        }
        same.min(opposite).sqrt()
    };
    let mut last = [f64::INFINITY; MAX_STARTS];
    for (j, p) in known.iter().enumerate() {
        last[j] = distance(c, p);
    }
    let mut last_gain = f64::INFINITY;
    for _ in 0..MAX_SWEEPS {
        let old = value;
        for n in 0..k {
            let a = total - blocks[n] * c[n];
            let g = blocks[n].transpose() * a;
            let cn = maximise_with_eig(&g, &gram[n], 1.0, &mut warm[n]);
            let t = a + blocks[n] * cn;
            // Exact steps never decrease the objective; guard against rounding anyway.
            if t.norm_squared() >= total.norm_squared() {
                c[n] = cn;
                total = t;
            }
        }
        value = total.norm_squared();
        // Guarded steps never decrease the norm: gain >= 0.
        let gain = value - old;
        let rate = gain / last_gain;
        if gain <= 1e-15 * value
            || (gain <= 1e-12 * value && rate < 1.0 && gain * rate <= 1e-14 * value * (1.0 - rate))
        {
            break;
        }
        last_gain = gain;
        for (j, p) in known.iter().enumerate() {
            let dist = distance(c, p);
            if dist < SAME_MAXIMISER || (dist < JOINING && dist < JOINING_RATE * last[j]) {
                return None;
            }
            last[j] = dist;
        }
    }
    Some(value.sqrt())
}

/// Accuracy figures of one observed leg set at one pose for cones of half angle `phi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accuracy {
    /// Cone half angle `phi` (rad).
    pub phi: f64,
    /// True maximum of the position error `|dx|` of the platform origin (m).
    pub max_position_error: f64,
    /// True maximum of the orientation error `|dw|` (rad).
    pub max_orientation_error: f64,
    /// Guaranteed upper bound `rho sum_n ||G^x_n||_2` on the position error (m).
    pub bound_position: f64,
    /// Guaranteed upper bound `rho sum_n ||G^w_n||_2` on the orientation error (rad).
    pub bound_orientation: f64,
    /// Singularity distance of the leg set at the pose (see [`crate::singularity`]).
    pub singularity_distance: f64,
    /// The reduced Jacobian is rank deficient (Type 2 singularity): all figures are `+inf`.
    pub singular: bool,
    /// `singularity_distance < NEAR_SINGULAR_DISTANCE`: the first-order model is not to be
    /// trusted (figures are still the first-order ones).
    pub near_singular: bool,
}

/// The position and orientation rows of `J^+` as 3x2 blocks (one per observed leg), for unit
/// discs, with the singularity distance; `None` when `J` is rank deficient.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorBlocks {
    /// Number of legs.
    pub k: usize,
    /// Position blocks `G^x_n` (m per unit tangent error).
    pub position: [Matrix3x2<f64>; MAX_BLOCKS],
    /// Orientation blocks `G^w_n` (rad per unit tangent error).
    pub orientation: [Matrix3x2<f64>; MAX_BLOCKS],
    /// Singularity distance.
    pub singularity_distance: f64,
}

/// Builds the 3x2 blocks of `J^+` for `legs` at `pose`, or `Ok(None)` on a Type 2 singularity
/// (singularity distance below [`TYPE2_TOLERANCE`]). Fails on a Type 1 singularity or a
/// non-finite pose.
///
/// The singularity distance is `sigma_min(H) / sigma_max(H)` from the singular values of `H`
/// alone (no singular vectors). For three legs `J^{-1} = diag(I, I/L) H^{-1} Q` with `H^{-1}`
/// from an LU factorisation with partial pivoting; for more legs the column-scaled
/// `Jc = J diag(I, I/L) = Q^{-1} H` is pseudo-inverted through its thin QR factorisation,
/// `Jc^+ = R^{-1} Q_r^T` (column scaling commutes with the pseudo-inverse at full column rank;
/// row scaling would not). `Jc` is also refused when `sigma_min(Jc) <= TYPE2_TOLERANCE
/// sigma_max(Jc)`; its singular values are only computed when the bound
/// `sigma_min(Jc) / sigma_max(Jc) >= (q_min / q_max) sigma_min(H) / sigma_max(H)` does not
/// settle that.
pub fn error_blocks(robot: &Robot, legs: &LegSet, pose: &Pose) -> Result<Option<ErrorBlocks>> {
    let jac = ObservedJacobian::new(robot, legs, pose)?;
    let k = jac.k;
    let l = jac.scale;
    // pinv: 6 x 2k pseudo-inverse of Jc = Q^{-1} H (column-scaled J).
    let mut pinv = SMatrix::<f64, 6, 12>::zeros();
    let square = jac.square();
    // The same singular values as `analyse` (of the 6x6 H for three legs).
    let (smin, smax) = match &square {
        Some(h) => {
            let s = h.singular_values();
            (s.min(), s.max())
        }
        None => {
            let s = jac.h.singular_values();
            (s.min(), s.max())
        }
    };
    let distance = if smax > 0.0 { smin / smax } else { 0.0 };
    if distance.is_nan() || distance < TYPE2_TOLERANCE {
        return Ok(None);
    }
    if let Some(h) = square {
        let Some(inv) = h.try_inverse() else {
            return Ok(None);
        };
        for j in 0..6 {
            let q = jac.lengths[j / 2];
            for i in 0..6 {
                pinv[(i, j)] = inv[(i, j)] * q;
            }
        }
    } else {
        let mut jc = jac.h;
        let (mut qmin, mut qmax) = (f64::INFINITY, 0.0f64);
        for row in 0..2 * k {
            let q = jac.lengths[row / 2];
            (qmin, qmax) = (qmin.min(q), qmax.max(q));
            for c in 0..6 {
                jc[(row, c)] /= q;
            }
        }
        // sigma_min(Q^-1 H) >= sigma_min(H) / q_max and sigma_max(Q^-1 H) <= sigma_max(H) / q_min:
        // only when that bound does not clear the tolerance (with a factor 2 for rounding) are
        // the singular values of Jc computed.
        if distance * qmin / qmax <= 2.0 * TYPE2_TOLERANCE {
            let js = jc.singular_values();
            if js.min() <= TYPE2_TOLERANCE * js.max() {
                return Ok(None);
            }
        }
        // Full column rank: Jc = Q_r R (thin QR) and Jc^+ = R^-1 Q_r^T.
        let qr = jc.qr();
        let qt = qr.q().transpose();
        let Some(x) = qr.r().solve_upper_triangular(&qt) else {
            return Ok(None);
        };
        pinv.copy_from(&x);
    }
    let mut position = [Matrix3x2::zeros(); MAX_BLOCKS];
    let mut orientation = [Matrix3x2::zeros(); MAX_BLOCKS];
    for n in 0..k {
        position[n] = pinv.fixed_view::<3, 2>(0, 2 * n).into_owned();
        orientation[n] = pinv.fixed_view::<3, 2>(3, 2 * n).into_owned() / l;
    }
    Ok(Some(ErrorBlocks {
        k,
        position,
        orientation,
        singularity_distance: distance,
    }))
}

/// Accuracy of `legs` at `pose` for observation cones of half angle `phi` (rad): the true
/// maxima and the guaranteed bounds of the position and orientation errors of eq. 15.
///
/// Errors: invalid `phi` ([`cone_radius`]), a non-finite pose, a Type 1 singularity. A Type 2
/// singularity is not an error: the figures are `+inf` and `singular` is set.
///
/// ```
/// use legsight_solver::{LegSet, Pose, Robot, accuracy::accuracy};
/// let robot = Robot::deltalab();
/// let a = accuracy(&robot, &LegSet::parse("1,2,5").unwrap(),
///     &Pose::from_position(0.0, -0.06, 0.4), 0.01f64.to_radians()).unwrap();
/// assert!(a.max_position_error <= a.bound_position);
/// assert!(a.max_orientation_error <= a.bound_orientation);
/// ```
pub fn accuracy(robot: &Robot, legs: &LegSet, pose: &Pose, phi: f64) -> Result<Accuracy> {
    let rho = cone_radius(phi)?;
    match error_blocks(robot, legs, pose)? {
        None => {
            let distance = analyse(robot, legs, pose)?.distance;
            Ok(Accuracy {
                phi,
                max_position_error: f64::INFINITY,
                max_orientation_error: f64::INFINITY,
                bound_position: f64::INFINITY,
                bound_orientation: f64::INFINITY,
                singularity_distance: distance,
                singular: true,
                near_singular: true,
            })
        }
        Some(b) => {
            let (px, _, bx) = maximise_blocks(&b.position[..b.k]);
            let (pw, _, bw) = maximise_blocks(&b.orientation[..b.k]);
            Ok(Accuracy {
                phi,
                max_position_error: rho * px,
                max_orientation_error: rho * pw,
                bound_position: rho * bx,
                bound_orientation: rho * bw,
                singularity_distance: b.singularity_distance,
                singular: false,
                near_singular: b.singularity_distance < NEAR_SINGULAR_DISTANCE,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::Lcg;
    use nalgebra::UnitQuaternion;
    use proptest::prelude::*;

    fn block(v: [f64; 6]) -> Matrix3x2<f64> {
        Matrix3x2::new(v[0], v[1], v[2], v[3], v[4], v[5])
    }

    fn norm_at(blocks: &[Matrix3x2<f64>], angles: &[f64]) -> f64 {
        blocks
            .iter()
            .zip(angles)
            .map(|(b, t)| b * Vector2::new(t.cos(), t.sin()))
            .sum::<Vector3<f64>>()
            .norm()
    }

    #[test]
    fn circle_step_is_global() {
        // Compare the exact step with a dense scan of the circle on random instances,
        // including hard and near-hard cases.
        let mut g = Lcg(12345);
        let mut rnd = || g.range(-1.0, 1.0);
        for case in 0..400 {
            let b = block([rnd(), rnd(), rnd(), rnd(), rnd(), rnd()]);
            let mut a = Vector3::new(rnd(), rnd(), rnd()) * [0.0, 0.1, 1.0, 10.0][case % 4];
            if case % 7 == 0 {
                // Hard case: a orthogonal to B v_1.
                let (_, _, v1, _) = eig2(&(b.transpose() * b));
                let bv1 = b * v1;
                a -= bv1 * (a.dot(&bv1) / bv1.norm_squared());
            }
            let rho = [1.0, 0.3, 2.0][case % 3];
            let c = maximise_on_circle(&a, &b, rho);
            assert!((c.norm() - rho).abs() < 1e-12 * rho);
            let got = (a + b * c).norm();
            let f = |t: f64| (a + b * Vector2::new(t.cos(), t.sin()) * rho).norm();
            // Dense scan, then a finer scan around the best coarse point.
            let step = std::f64::consts::TAU / 720.0;
            let (mut scan, mut at) = (0.0f64, 0.0);
            for i in 0..720 {
                let t = i as f64 * step;
                if f(t) > scan {
                    (scan, at) = (f(t), t);
                }
            }
            for i in 0..=400 {
                let t = at - step + i as f64 * step / 200.0;
                scan = scan.max(f(t));
            }
            assert!(
                got >= scan - 1e-12 * (1.0 + scan),
                "case {case}: {got} < {scan}"
            );
        }
    }

    #[test]
    fn single_block_equals_bound() {
        let b = block([0.3, -1.2, 0.7, 0.4, -0.5, 2.0]);
        let m = max_norm_over_discs(&[b]).unwrap();
        assert!((m.value - spectral_norm(&b)).abs() < 1e-14);
        assert!((m.value - m.bound).abs() < 1e-14);
        let sv = b.singular_values().max();
        assert!((m.value - sv).abs() < 1e-13);
        assert!(max_norm_over_discs(&[]).is_err());
        assert!(max_norm_over_discs(&[b; 7]).is_err());
    }

    #[test]
    fn two_blocks_match_brute_force() {
        let cases = [
            [
                block([1.0, 0.2, -0.3, 0.8, 0.5, -0.1]),
                block([-0.4, 0.9, 0.6, 0.3, -0.7, 0.2]),
            ],
            [
                block([1.0, 0.0, 0.0, 0.1, 0.0, 0.0]),
                block([0.0, 1.0, 0.1, 0.0, 0.0, 0.0]),
            ],
            [
                block([0.2, 0.1, 0.0, 0.3, 0.9, -0.8]),
                block([-0.2, -0.1, 0.0, -0.3, -0.9, 0.8]),
            ],
        ];
        for blocks in cases {
            let m = max_norm_over_discs(&blocks).unwrap();
            let n = 360;
            let mut best = 0.0f64;
            for i in 0..n {
                for j in 0..n {
                    let t = [
                        i as f64 * std::f64::consts::TAU / n as f64,
                        j as f64 * std::f64::consts::TAU / n as f64,
                    ];
                    best = best.max(norm_at(&blocks, &t));
                }
            }
            assert!(m.value >= best - 1e-12, "{} < {}", m.value, best);
            // Grid resolution: the maximum is within a second-order step of the grid's.
            assert!(m.value <= best * (1.0 + 1e-3), "{} vs {}", m.value, best);
            assert!(m.value <= m.bound + 1e-15);
        }
    }

    #[test]
    fn three_legs_match_brute_force() {
        let robot = Robot::deltalab();
        for (set, pose) in [
            ("1,2,5", Pose::from_position(0.0, -0.06, 0.4)),
            ("1,3,5", Pose::from_position(0.05, 0.02, 0.38)),
            ("2,4,6", Pose::from_position(-0.03, 0.07, 0.42)),
        ] {
            let set = LegSet::parse(set).unwrap();
            let b = error_blocks(&robot, &set, &pose).unwrap().unwrap();
            for blocks in [&b.position[..3], &b.orientation[..3]] {
                let m = max_norm_over_discs(blocks).unwrap();
                // Coarse grid of 72^3 angle triples, then local refinement of the best 20.
                let n = 40;
                let step = std::f64::consts::TAU / n as f64;
                let mut cands: Vec<(f64, [f64; 3])> = Vec::new();
                for i in 0..n {
                    for j in 0..n {
                        for l in 0..n {
                            let t = [i as f64 * step, j as f64 * step, l as f64 * step];
                            cands.push((norm_at(blocks, &t), t));
                        }
                    }
                }
                cands.sort_by(|a, b| b.0.total_cmp(&a.0));
                let mut best = 0.0f64;
                for (mut v, mut t) in cands.into_iter().take(20) {
                    let mut h = step;
                    while h > 1e-10 {
                        let mut moved = false;
                        for d in 0..3 {
                            for s in [-h, h] {
                                let mut tt = t;
                                tt[d] += s;
                                let vv = norm_at(blocks, &tt);
                                if vv > v {
                                    (v, t, moved) = (vv, tt, true);
                                }
                            }
                        }
                        if !moved {
                            h *= 0.5;
                        }
                    }
                    best = best.max(v);
                }
                assert!(m.value >= best * (1.0 - 1e-9), "{} < {}", m.value, best);
                assert!(m.value <= best * (1.0 + 1e-9), "{} > {}", m.value, best);
            }
        }
    }

    #[test]
    fn six_legs_beat_every_triple() {
        let robot = Robot::deltalab();
        let phi = 0.01f64.to_radians();
        for pose in [
            Pose::from_position(0.0, -0.06, 0.4),
            Pose::new(
                Vector3::new(0.04, 0.03, 0.37),
                UnitQuaternion::from_euler_angles(0.05, -0.04, 0.1),
            ),
        ] {
            let all = accuracy(&robot, &LegSet::all(), &pose, phi).unwrap();
            for t in LegSet::all_of_size(3).unwrap() {
                let a = accuracy(&robot, &t, &pose, phi).unwrap();
                assert!(all.max_position_error < a.max_position_error, "{t}");
                assert!(all.max_orientation_error < a.max_orientation_error, "{t}");
            }
        }
    }

    #[test]
    fn fig7_goal_125_beats_135() {
        let robot = Robot::deltalab();
        let pose = Pose::from_position(0.0, -0.06, 0.4);
        let phi = 0.01f64.to_radians();
        let a = accuracy(&robot, &LegSet::parse("1,2,5").unwrap(), &pose, phi).unwrap();
        let b = accuracy(&robot, &LegSet::parse("1,3,5").unwrap(), &pose, phi).unwrap();
        assert!(
            a.max_position_error < b.max_position_error,
            "{{1,2,5}} {a:?} vs {{1,3,5}} {b:?}"
        );
    }

    #[test]
    fn bad_phi_is_refused() {
        let robot = Robot::deltalab();
        let set = LegSet::parse("1,2,5").unwrap();
        let pose = Pose::from_position(0.0, 0.0, 0.4);
        for phi in [0.0, -1e-3, f64::NAN, f64::INFINITY, 2.0] {
            assert!(matches!(
                accuracy(&robot, &set, &pose, phi),
                Err(SolverError::InvalidParameter(_))
            ));
        }
    }

    #[test]
    fn scales_linearly_with_rho() {
        let robot = Robot::deltalab();
        let set = LegSet::parse("1,3,5").unwrap();
        let pose = Pose::from_position(0.02, 0.01, 0.4);
        let a = accuracy(&robot, &set, &pose, 1e-4).unwrap();
        let b = accuracy(&robot, &set, &pose, 2e-4).unwrap();
        let ratio = 2e-4f64.sin() / 1e-4f64.sin();
        assert!((b.max_position_error / a.max_position_error - ratio).abs() < 1e-12);
    }

    #[test]
    fn pseudo_inverse_recovers_twist() {
        // J^+ J = I: a twist mapped to tangent errors and back is recovered, for 3 and 5 legs.
        let robot = Robot::deltalab();
        let pose = Pose::new(
            Vector3::new(0.01, -0.02, 0.39),
            UnitQuaternion::from_euler_angles(0.02, 0.03, -0.05),
        );
        for set in ["2,3,6", "1,2,3,5,6"] {
            let set = LegSet::parse(set).unwrap();
            let jac = ObservedJacobian::new(&robot, &set, &pose).unwrap();
            let b = error_blocks(&robot, &set, &pose).unwrap().unwrap();
            let tau = nalgebra::Vector6::new(1e-3, -2e-3, 5e-4, 1e-2, 3e-3, -4e-3);
            let mut scaled = tau;
            for c in 3..6 {
                scaled[c] *= robot.scale();
            }
            let mut dx = Vector3::zeros();
            let mut dw = Vector3::zeros();
            for n in 0..set.len() {
                let c = Vector2::new(
                    (jac.h.row(2 * n) * scaled)[0] / jac.lengths[n],
                    (jac.h.row(2 * n + 1) * scaled)[0] / jac.lengths[n],
                );
                dx += b.position[n] * c;
                dw += b.orientation[n] * c;
            }
            assert!((dx - tau.fixed_rows::<3>(0)).norm() < 1e-12);
            assert!((dw - tau.fixed_rows::<3>(3)).norm() < 1e-12);
        }
    }

    /// Uniform numbers in `[0, 1)` from the test generator seeded with `seed`.
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut g = Lcg(seed);
        move || g.next_f64()
    }

    /// `count` random poses of the workspace (every fifth with a larger rotation).
    fn random_poses(seed: u64, count: usize) -> Vec<Pose> {
        let mut rnd = uniform(seed);
        (0..count)
            .map(|i| {
                let a = if i % 5 == 0 { 0.6 } else { 0.2 };
                let p = Vector3::new(0.24 * rnd() - 0.12, 0.24 * rnd() - 0.12, 0.3 + 0.15 * rnd());
                let (r, y, w) = (2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0, 2.0 * rnd() - 1.0);
                Pose::new(
                    p,
                    UnitQuaternion::from_euler_angles(a * r, a * y, 1.5 * a * w),
                )
            })
            .collect()
    }

    fn all_sets() -> Vec<LegSet> {
        (3..=6)
            .flat_map(|size| LegSet::all_of_size(size).unwrap())
            .collect()
    }

    #[test]
    fn abandoning_joined_ascents_keeps_the_maximum() {
        // Every start run to convergence (the reference) against the abandoning of ascents that
        // join a maximiser already found: on error blocks of random poses and leg sets of 3 to
        // 6 legs, and on random blocks (more distinct local maxima).
        let robot = Robot::deltalab();
        let sets = all_sets();
        let check = |blocks: &[Matrix3x2<f64>], what: &str| {
            let (fast, c, bound) = maximise_blocks_with(blocks, true);
            let (full, _, full_bound) = maximise_blocks_with(blocks, false);
            assert!(
                (fast - full).abs() <= 1e-12 * full,
                "{what}: {fast:e} vs {full:e}"
            );
            assert_eq!(bound, full_bound);
            // The maximiser attains the value.
            let total: Vector3<f64> = blocks.iter().zip(&c).map(|(b, c)| b * c).sum();
            assert!((total.norm() - fast).abs() <= 1e-13 * fast, "{what}");
        };
        for (i, pose) in random_poses(2024, 300).iter().enumerate() {
            let set = &sets[(7 * i) % sets.len()];
            let b = error_blocks(&robot, set, pose).unwrap().unwrap();
            check(&b.position[..b.k], &format!("position {set} at {pose}"));
            check(
                &b.orientation[..b.k],
                &format!("orientation {set} at {pose}"),
            );
        }
        let mut rnd = uniform(77);
        for case in 0..300 {
            let k = 2 + case % 5;
            let blocks: Vec<Matrix3x2<f64>> = (0..k)
                .map(|_| Matrix3x2::from_fn(|_, _| 2.0 * rnd() - 1.0))
                .collect();
            check(&blocks, &format!("random case {case}"));
        }
    }

    #[test]
    fn blocks_are_the_pseudo_inverse() {
        // With J (rows (1/q_n) [e^T, (r_n x e)^T]) and J^+ stacked from the blocks: J^+ J = I
        // and, for more than three legs, J J^+ symmetric (the Moore-Penrose conditions at full
        // column rank), to rounding amplified by the condition number.
        let robot = Robot::deltalab();
        let sets = all_sets();
        for (i, pose) in random_poses(99, 200).iter().enumerate() {
            let set = &sets[(5 * i + 3) % sets.len()];
            let jac = ObservedJacobian::new(&robot, set, pose).unwrap();
            let b = error_blocks(&robot, set, pose).unwrap().unwrap();
            let k = b.k;
            let mut j = nalgebra::DMatrix::<f64>::zeros(2 * k, 6);
            let mut pinv = nalgebra::DMatrix::<f64>::zeros(6, 2 * k);
            for row in 0..2 * k {
                for c in 0..6 {
                    let scale = if c < 3 { 1.0 } else { robot.scale() };
                    j[(row, c)] = jac.h[(row, c)] * scale / jac.lengths[row / 2];
                }
            }
            for n in 0..k {
                pinv.view_mut((0, 2 * n), (3, 2)).copy_from(&b.position[n]);
                pinv.view_mut((3, 2 * n), (3, 2))
                    .copy_from(&b.orientation[n]);
            }
            let tol = 1e-13 / b.singularity_distance;
            let eye = nalgebra::DMatrix::<f64>::identity(6, 6);
            let left = &pinv * &j;
            assert!((&left - &eye).amax() <= tol, "{set} at {pose}: {left}");
            let proj = &j * &pinv;
            assert!((&proj - proj.transpose()).amax() <= tol, "{set} at {pose}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn maximum_never_exceeds_bound(
            x in -0.12f64..0.12, y in -0.12f64..0.12, z in 0.3f64..0.45,
            r in -0.2f64..0.2, p in -0.2f64..0.2, w in -0.3f64..0.3,
            set_index in 0usize..42,
        ) {
            let mut sets = LegSet::all_of_size(3).unwrap();
            sets.extend(LegSet::all_of_size(4).unwrap());
            sets.extend(LegSet::all_of_size(5).unwrap());
            sets.extend(LegSet::all_of_size(6).unwrap());
            let set = &sets[set_index % sets.len()];
            let pose = Pose::new(Vector3::new(x, y, z), UnitQuaternion::from_euler_angles(r, p, w));
            let a = accuracy(&Robot::deltalab(), set, &pose, 1e-3).unwrap();
            prop_assert!(a.max_position_error <= a.bound_position * (1.0 + 1e-12));
            prop_assert!(a.max_orientation_error <= a.bound_orientation * (1.0 + 1e-12));
            prop_assert!(a.max_position_error > 0.0 && a.max_orientation_error > 0.0);
            // The maximum is at least the largest single block's contribution.
            if let Some(b) = error_blocks(&Robot::deltalab(), set, &pose).unwrap() {
                let rho = 1e-3f64.sin();
                for n in 0..b.k {
                    prop_assert!(a.max_position_error >= rho * spectral_norm(&b.position[n]) * (1.0 - 1e-12));
                }
            }
        }
    }
}
