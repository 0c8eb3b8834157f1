//! The controller step of the servo (eqs. 8-13): one period's base twist and joint rates from
//! the measured and the desired leg directions.
//!
//! For the observed legs `n`: `e_n = u_n x u_dn` stacked in `E` (eq. 8);
//! `N_n^T = -[u_dn]x M_n^T` with `M_n^T` of eq. 10 ([`kinematics::m_transpose`], from the
//! *measured* direction `u_n` and the encoder length `q_n`). Differentiating eq. 8 with eq. 9,
//!
//! `e_n-dot = u_n-dot x u_dn + u_n x u_dn-dot = N_n^T tau_b + u_n x u_dn-dot`,
//!
//! so imposing `E-dot = -lambda E` (eq. 11) gives
//!
//! `tau_b = N^{T+} (-lambda E - F)`,  `F` stacking `f_n = u_n x u_dn-dot`.
//!
//! For a fixed set-point `u_dn-dot = 0`, `F = 0` and this is eq. 12, `tau_b = -lambda N^{T+} E`;
//! along a trajectory `F` is the feed-forward that keeps the error decaying while the goal
//! moves ([`Reference::rates`]). The least-squares solution is computed as
//! `tau_b = -lambda N^{T+} (E + F / lambda)` with the angular columns of `N^T` divided by the
//! robot scale `L` (the same solution for a full-rank `N^T`; the scaling makes the reciprocal
//! condition number dimensionally homogeneous): a Householder QR `N^T = Q R` and back
//! substitution in `R x = Q^T (E + F / lambda)`, the reciprocal condition number from the
//! singular values of `R` (those of the scaled `N^T`) by a one-sided Jacobi SVD. Joint rates
//! follow by the selected [`JointMap`] (eq. 13 with eq. 5, or eq. 4).
//!
//! **Weighted control** ([`Controller::control_weighted`], 4 to 6 legs; docs/camera.md). With
//! the covariance `Sigma_n` of each measured direction (rank 2, in the tangent plane of `u_n`,
//! `Sigma_n = E_n C_n E_n^T` in its tangent basis), the error `e_n = u_n x u_dn` errs by
//! `de_n = -[u_dn]x du_n = F_n dc_n` with `F_n = -[u_dn]x E_n` (3x2, full rank while `u_n` is
//! not orthogonal to `u_dn`), so `Cov(e_n) = F_n C_n F_n^T`, again rank 2: `e_n` and its error
//! live in the plane `F_n` spans (orthogonal to `u_dn`). Its pseudo-inverse is
//! `S_n^T S_n` with the 2x3 whitening `S_n = C_n^{-1/2} (F_n^T F_n)^{-1} F_n^T`, and the weighted
//! least squares `min sum_n |S_n (N_n^T tau + e_n + f_n / lambda)|^2` (two rows per leg instead
//! of three) is the law `tau = -lambda (N W N^T)^{-1} N W (E + F / lambda)` with
//! `W = diag(Cov(e_n)^+)`: the rank-2 structure is respected by never inverting a 3x3
//! covariance. All `S_n` are divided by the largest `|C_n^{-1/2}|` (a common factor does not
//! change the solution). For three legs the system is square and the weighting changes nothing.

use super::{JointMap, SINGULAR_RCOND};
use crate::kinematics::{self, LegState, inverse_jacobian_base, inverse_jacobian_centre, skew};
use crate::legs::{LEG_COUNT, LegSet};
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix2x3, Matrix3, Matrix3x2, Vector3, Vector6};

/// Most rows of the interaction matrix: six legs of three rows.
const MAX_ROWS: usize = 3 * LEG_COUNT;

/// What the controller aims at during one period: the desired directions `u_dn` of all six
/// legs and, along a trajectory, their time derivatives `u_dn-dot` (the feed-forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Desired unit directions `u_dn` (base frame).
    pub directions: [Vector3<f64>; LEG_COUNT],
    /// Their derivatives `u_dn-dot` (1/s); `None` for a fixed set-point (`F = 0`, eq. 12).
    pub rates: Option<[Vector3<f64>; LEG_COUNT]>,
}

impl Reference {
    /// A fixed set-point: the directions `u_dn`, no feed-forward.
    pub fn set_point(directions: [Vector3<f64>; LEG_COUNT]) -> Self {
        Self {
            directions,
            rates: None,
        }
    }
}

/// The control of one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// Base twist `tau_b = (v, w)` at the base origin (m/s, rad/s).
    pub tau: Vector6<f64>,
    /// Joint rates `q_dot` (m/s), eq. 13.
    pub rates: Vector6<f64>,
    /// Reciprocal condition number of the scaled `N^T`.
    pub rcond: f64,
}

/// The outcome of the controller step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControlOutcome {
    /// A twist and joint rates.
    Command(Control),
    /// `N^T` is singular (reciprocal condition at most [`SINGULAR_RCOND`], or NaN): a Type 2
    /// singularity of the hidden robot, where the law is undefined.
    Singular {
        /// The reciprocal condition number met.
        rcond: f64,
    },
    /// The Jacobi SVD (the singular values of `N^T`) did not converge.
    SvdFailed,
}

/// The control law of eqs. 8-13 for a set of observed legs (module docs).
#[derive(Debug, Clone, Copy)]
pub struct Controller<'a> {
    robot: &'a Robot,
    observed: &'a [usize],
    lambda: f64,
    joint_map: JointMap,
}

impl<'a> Controller<'a> {
    /// The controller observing `legs` with gain `lambda` (1/s) and the joint-rate map
    /// `joint_map`.
    pub fn new(robot: &'a Robot, legs: &'a LegSet, lambda: f64, joint_map: JointMap) -> Self {
        Self {
            robot,
            observed: legs.indices(),
            lambda,
            joint_map,
        }
    }

    /// One period: `tau_b = N^{T+} (-lambda E - F)` from the `measured` directions (and encoder
    /// lengths) and the `reference`, then `q_dot` by the joint map from the real robot's `pose`
    /// and leg `state` (module docs).
    ///
    /// ```
    /// use legsight_solver::{LegSet, Pose, Robot, kinematics::inverse};
    /// use legsight_solver::servo::{ControlOutcome, Controller, JointMap, Reference};
    /// let robot = Robot::deltalab();
    /// let legs = LegSet::parse("2,3,6").unwrap();
    /// let pose = Pose::from_position(0.0, 0.0, 0.3);
    /// let state = inverse(&robot, &pose).unwrap();
    /// let goal = inverse(&robot, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
    /// let c = Controller::new(&robot, &legs, 5.0, JointMap::Base);
    /// let out = c.control(&pose, &state, &state, &Reference::set_point(goal.directions));
    /// assert!(matches!(out, ControlOutcome::Command(k) if k.rcond > 1e-3));
    /// ```
    pub fn control(
        &self,
        pose: &Pose,
        state: &LegState,
        measured: &LegState,
        reference: &Reference,
    ) -> ControlOutcome {
        self.control_weighted(pose, state, measured, reference, None)
    }

    /// [`Controller::control`], weighted by the covariances `sigma` (base frame, per leg, rank
    /// 2) of the measured directions when given (module docs); unweighted when `sigma` is
    /// `None` or some observed leg's covariance is missing or not invertible in its tangent
    /// plane.
    pub fn control_weighted(
        &self,
        pose: &Pose,
        state: &LegState,
        measured: &LegState,
        reference: &Reference,
        sigma: Option<&[Option<Matrix3<f64>>; LEG_COUNT]>,
    ) -> ControlOutcome {
        let l = self.robot.scale();
        let whitening = sigma.and_then(|s| self.whitening(measured, reference, s));
        // Columns of the scaled N^T (angular columns divided by L) and E + F / lambda, three
        // rows per leg, or two whitened ones.
        let mut cols = [[0.0f64; MAX_ROWS]; 6];
        let mut e = [0.0f64; MAX_ROWS];
        let per = if whitening.is_some() { 2 } else { 3 };
        for (r, &n) in self.observed.iter().enumerate() {
            let ud = reference.directions[n];
            let mt = kinematics::m_transpose(self.robot, measured, n);
            let mut block = -skew(&ud) * mt;
            let mut en = measured.directions[n].cross(&ud);
            if let Some(rates) = &reference.rates {
                en += measured.directions[n].cross(&rates[n]) / self.lambda;
            }
            if let Some(w) = &whitening {
                let (b2, e2) = (w[r] * block, w[r] * en);
                block.fill(0.0);
                en.fill(0.0);
                block.fixed_rows_mut::<2>(0).copy_from(&b2);
                en.fixed_rows_mut::<2>(0).copy_from(&e2);
            }
            for i in 0..per {
                for (c, col) in cols.iter_mut().enumerate() {
                    let s = if c >= 3 { l } else { 1.0 };
                    col[per * r + i] = block[(i, c)] / s;
                }
                e[per * r + i] = en[i];
            }
        }
        let Some((x, rcond)) = qr_lstsq(&mut cols, per * self.observed.len(), &e) else {
            return ControlOutcome::SvdFailed;
        };
        if rcond.is_nan() || rcond <= SINGULAR_RCOND {
            return ControlOutcome::Singular { rcond };
        }
        // Undo the column scaling: tau = -lambda S x, angular part divided by L.
        let tau = Vector6::from_fn(|c, _| {
            let s = if c >= 3 { l } else { 1.0 };
            -self.lambda * x[c] / s
        });
        let rates = self.joint_rates(pose, state, &tau);
        ControlOutcome::Command(Control { tau, rates, rcond })
    }

    /// The whitenings `S_n = C_n^{-1/2} (F_n^T F_n)^{-1} F_n^T` of the observed legs, divided by
    /// the largest `|C_n^{-1/2}|` (module docs); `None` when one cannot be formed.
    fn whitening(
        &self,
        measured: &LegState,
        reference: &Reference,
        sigma: &[Option<Matrix3<f64>>; LEG_COUNT],
    ) -> Option<[Matrix2x3<f64>; LEG_COUNT]> {
        let mut out = [Matrix2x3::zeros(); LEG_COUNT];
        let mut largest = 0.0f64;
        for (r, &n) in self.observed.iter().enumerate() {
            let u = measured.directions[n];
            let c = crate::camera::accuracy::tangent_covariance(sigma[n].as_ref()?, &u);
            let root = crate::camera::accuracy::sqrt2(&c).try_inverse()?;
            let (e1, e2) = crate::singularity::tangent_basis(&u);
            let f = -skew(&reference.directions[n]) * Matrix3x2::from_columns(&[e1, e2]);
            let g = (f.transpose() * f).try_inverse()? * f.transpose();
            out[r] = root * g;
            largest = largest.max(root.norm());
        }
        if !(largest.is_finite() && largest > 0.0) {
            return None;
        }
        for w in out.iter_mut() {
            *w /= largest;
        }
        Some(out)
    }

    /// The joint rates of the base twist `tau` by the joint map: `^bJ_b^inv tau_b` (eq. 5) or
    /// `-J_e^inv tau_b` (eq. 4) at the real robot's `pose` and leg `state`.
    pub fn joint_rates(&self, pose: &Pose, state: &LegState, tau: &Vector6<f64>) -> Vector6<f64> {
        match self.joint_map {
            JointMap::Base => inverse_jacobian_base(self.robot, state) * tau,
            JointMap::Centre => -inverse_jacobian_centre(self.robot, pose, state) * tau,
        }
    }
}

/// Least-squares solution `x = A^+ b` of an `m x 6` system (`m <= 18`, columns `a[c][..m]`,
/// overwritten) and its reciprocal condition number `sigma_min / sigma_max`. A Householder QR
/// reduces it to the square triangular system `R x = c` (`A = Q R`, `c` the first six entries
/// of `Q^T b`, [`householder_qr`]), solved by back substitution; `A` and `R` have the same
/// singular values, those of `R` by a one-sided Jacobi SVD ([`singular_values`]). The
/// solution is that of full rank (`rcond > 1e-14`; `x = 0` otherwise, and for a zero or
/// non-finite `A`). `None` if the Jacobi sweeps do not converge.
fn qr_lstsq(
    a: &mut [[f64; MAX_ROWS]; 6],
    m: usize,
    b: &[f64; MAX_ROWS],
) -> Option<([f64; 6], f64)> {
    let (r, c, perm) = householder_qr(a, m, b);
    let rt: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]));
    let sigma = singular_values(rt)?;
    let smax = sigma.iter().cloned().fold(0.0, f64::max);
    let smin = sigma.iter().cloned().fold(f64::INFINITY, f64::min);
    if !(smax > 0.0 && smax.is_finite()) {
        return Some(([0.0; 6], 0.0));
    }
    if smin <= 1e-14 * smax {
        return Some(([0.0; 6], smin / smax));
    }
    let y = back_substitute(&r, &c);
    let mut x = [0.0; 6];
    for (k, &j) in perm.iter().enumerate() {
        x[j] = y[k];
    }
    Some((x, smin / smax))
}

/// The solution of `R x = c` for the upper-triangular `R` (columns `r[j]`, nonzero diagonal):
/// `x_i = (c_i - sum_{j > i} R_ij x_j) / R_ii` from `i = 5` down.
fn back_substitute(r: &[[f64; 6]; 6], c: &[f64; 6]) -> [f64; 6] {
    let mut x = [0.0; 6];
    for i in (0..6).rev() {
        let tail: f64 = (i + 1..6).map(|j| r[j][i] * x[j]).sum();
        x[i] = (c[i] - tail) / r[i][i];
    }
    x
}

/// Householder QR of the `m x 6` matrix with columns `a[c][..m]` (overwritten): reflections
/// `H_k = I - 2 w_k w_k^T / |w_k|^2`, `w_k = x_k - alpha_k e_k` with `x_k` the part of column `k`
/// from row `k` on and `alpha_k = -sign(x_kk) |x_k|`, make `H_5 ... H_0 A = [R; 0]`. Returns the
/// columns of the upper-triangular `R` (6 x 6; rows from `m` on zero when `m < 6`) and the first
/// six entries of `Q^T b = H_5 ... H_0 b`.
#[allow(clippy::needless_range_loop)]
fn householder_qr(
    a: &mut [[f64; MAX_ROWS]; 6],
    m: usize,
    b: &[f64; MAX_ROWS],
) -> ([[f64; 6]; 6], [f64; 6], [usize; 6]) {
    let mut b = *b;
    let mut r = [[0.0f64; 6]; 6];
    let mut perm: [usize; 6] = std::array::from_fn(|j| j);
    let tail_norm2 = |col: &[f64; MAX_ROWS], k: usize| col[k..m].iter().map(|x| x * x).sum::<f64>();
    for k in 0..6.min(m) {
        let mut best = (k, tail_norm2(&a[k], k));
        for c in k + 1..6 {
            let n2 = tail_norm2(&a[c], k);
            if n2 > best.1 {
                best = (c, n2);
            }
        }
        if best.0 != k {
            a.swap(k, best.0);
            perm.swap(k, best.0);
        }
        let norm = best.1.sqrt();
        if norm > 0.0 {
            let alpha = if a[k][k] > 0.0 { -norm } else { norm };
            let mut w = [0.0f64; MAX_ROWS];
            w[k..m].copy_from_slice(&a[k][k..m]);
            w[k] -= alpha;
            let w2 = w[k..m].iter().map(|x| x * x).sum::<f64>();
            let reflect = |col: &mut [f64; MAX_ROWS]| {
                let f = 2.0 * (k..m).map(|i| w[i] * col[i]).sum::<f64>() / w2;
                for i in k..m {
                    col[i] -= f * w[i];
                }
            };
            for col in a[k + 1..].iter_mut() {
                reflect(col);
            }
            reflect(&mut b);
            a[k][k] = alpha;
        }
    }
    for (c, rc) in r.iter_mut().enumerate() {
        let rows = (c + 1).min(m);
        rc[..rows].copy_from_slice(&a[c][..rows]);
    }
    let c = std::array::from_fn(|i| if i < m { b[i] } else { 0.0 });
    (r, c, perm)
}

/// The singular values of a 6 x 6 matrix (columns `r_j`) by a one-sided Jacobi SVD
/// (Hestenes): for each pair `(p, q)` with `gamma = r_p . r_q` not below
/// `1e-15 sqrt(|r_p|^2 |r_q|^2)`, the rotation `t = sign(zeta) / (|zeta| + sqrt(1 + zeta^2))`,
/// `zeta = (|r_q|^2 - |r_p|^2) / (2 gamma)`, `c = 1 / sqrt(1 + t^2)`, `s = c t`
/// (`r_p <- c r_p - s r_q`, `r_q <- s r_p + c r_q`) makes the two columns orthogonal; sweeps
/// until none rotates (at most 40), then `sigma_j = |r_j|`. `None` when the sweeps do not
/// converge.
fn singular_values(mut r: [[f64; 6]; 6]) -> Option<[f64; 6]> {
    for _sweep in 0..40 {
        let mut rotated = false;
        for p in 0..5 {
            for q in p + 1..6 {
                let (alpha, beta, gamma) = dots(&r[p], &r[q]);
                if gamma == 0.0 || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                let (xp, xq) = (r[p], r[q]);
                for i in 0..6 {
                    r[p][i] = c * xp[i] - s * xq[i];
                    r[q][i] = s * xp[i] + c * xq[i];
                }
            }
        }
        if !rotated {
            return Some(std::array::from_fn(|j| dots(&r[j], &r[j]).0.sqrt()));
        }
    }
    None
}

/// `(x . x, y . y, x . y)` of two 6-vectors.
#[inline]
fn dots(x: &[f64; 6], y: &[f64; 6]) -> (f64, f64, f64) {
    let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
    for i in 0..6 {
        xx += x[i] * x[i];
        yy += y[i] * y[i];
        xy += x[i] * y[i];
    }
    (xx, yy, xy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::Lcg;
    use nalgebra::DMatrix;

    /// A random `m x 6` matrix (columns) with singular values spread over `10^-spread .. 1`.
    fn random_system(
        rng: &mut Lcg,
        m: usize,
        spread: f64,
    ) -> ([[f64; MAX_ROWS]; 6], [f64; MAX_ROWS]) {
        let mut cols = [[0.0; MAX_ROWS]; 6];
        for (c, col) in cols.iter_mut().enumerate() {
            let s = 10f64.powf(-spread * c as f64 / 5.0);
            for x in col[..m].iter_mut() {
                *x = s * rng.range(-1.0, 1.0);
            }
        }
        // Mix the columns so the small one is not a plain column.
        let mix: [[f64; 6]; 6] = std::array::from_fn(|_| rng.array());
        let mut mixed = [[0.0; MAX_ROWS]; 6];
        for (c, out) in mixed.iter_mut().enumerate() {
            for (k, col) in cols.iter().enumerate() {
                for i in 0..m {
                    out[i] += col[i] * (mix[k][c] - 0.5) * if k == c { 4.0 } else { 1.0 };
                }
            }
        }
        let mut b = [0.0; MAX_ROWS];
        for x in b[..m].iter_mut() {
            *x = rng.range(-1.0, 1.0);
        }
        (mixed, b)
    }

    #[test]
    fn qr_lstsq_agrees_with_the_svd_pseudo_inverse() {
        let mut rng = Lcg(14);
        for case in 0..400 {
            let m = [6, 9, 12, 18][case % 4];
            let spread = rng.range(0.0, 6.0);
            let (a, b) = random_system(&mut rng, m, spread);
            let dense = DMatrix::from_fn(m, 6, |i, c| a[c][i]);
            let svd = dense.clone().svd(true, true);
            let sv = &svd.singular_values;
            let want_rcond = sv.min() / sv.max();
            let rhs = nalgebra::DVector::from_fn(m, |i, _| b[i]);
            let want = svd.solve(&rhs, 0.0).unwrap();
            let mut work = a;
            let (x, rcond) = qr_lstsq(&mut work, m, &b).unwrap();
            // Singular values to a small multiple of eps sigma_max (both methods backward
            // stable): rcond to about eps absolute.
            let drcond = (rcond - want_rcond).abs();
            assert!(
                drcond <= 1e-14 + 1e-12 * want_rcond,
                "case {case}: rcond {rcond:e} vs {want_rcond:e}"
            );
            // The solution to the conditioning of the least-squares problem:
            // |dx| / |x| <= c eps (kappa + kappa^2) with kappa = 1 / rcond.
            let kappa = 1.0 / want_rcond;
            let err = (0..6).map(|c| (x[c] - want[c]).powi(2)).sum::<f64>().sqrt();
            let tol = 1e-14 * want.norm() * (kappa + kappa * kappa);
            assert!(
                err <= tol,
                "case {case} (rcond {want_rcond:e}): |dx| {err:e} > {tol:e}"
            );
        }
    }

    #[test]
    fn qr_lstsq_refuses_nothing_it_should_solve_and_flags_rank_deficiency() {
        let mut rng = Lcg(15);
        let (mut a, b) = random_system(&mut rng, 9, 1.0);
        a[5] = a[2];
        let (x, rcond) = qr_lstsq(&mut a.clone(), 9, &b).unwrap();
        assert!(rcond < 1e-14, "{rcond}");
        assert_eq!(x, [0.0; 6]);
        a[0][0] = f64::NAN;
        assert!(qr_lstsq(&mut a, 9, &b).is_none_or(|(_, r)| r.is_nan()));
        let (x, rcond) = qr_lstsq(&mut [[0.0; MAX_ROWS]; 6], 9, &b).unwrap();
        assert_eq!((x, rcond), ([0.0; 6], 0.0));
    }
}
