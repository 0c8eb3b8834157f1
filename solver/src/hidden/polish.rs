//! Newton polishing of an approximate solution of the three quadrics.
//!
//! `t <- t - J(t)^{-1} F(t)` over `C^3`, with `J^{-1}` by the adjugate (3x3), until the step is at
//! the rounding level. Real starts stay real (all coefficients are real).

use super::projective::{chart, lift, newton_polish};
use super::system::{HiddenSystem, Unknown};
use num_complex::Complex64;

/// Result of polishing one solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polished {
    /// The polished unknowns.
    pub t: [Complex64; 3],
    /// Whether the last Newton step was at the rounding level.
    pub converged: bool,
    /// Reciprocal condition number `1 / (||J||_1 ||J^{-1}||_1)` of the Jacobian at `t` (0 when
    /// singular): small near a double root, i.e. near a Type 2 singularity of the hidden robot.
    pub rcond: f64,
}

type M3<T> = [[T; 3]; 3];

/// Inverse of the quadrics' Jacobian by the adjugate. `J = dF/dt` has zeros where a quadric does
/// not involve an unknown: `J = [[a0, a1, 0], [b0, 0, b2], [0, c1, c2]]`, so
/// `det J = -a0 b2 c1 - a1 b0 c2` and
/// `adj J = [[-b2 c1, -a1 c2, a1 b2], [-b0 c2, a0 c2, -a0 b2], [b0 c1, -a0 c1, -a1 b0]]`.
/// `None` when the determinant is zero or not finite.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub(crate) fn jacobian_inverse<T: Unknown>(m: &M3<T>) -> Option<M3<T>> {
    let (a0, a1) = (m[0][0], m[0][1]);
    let (b0, b2) = (m[1][0], m[1][2]);
    let (c1, c2) = (m[2][1], m[2][2]);
    let (b2c1, b0c2) = (b2 * c1, b0 * c2);
    let det = T::ZERO - a0 * b2c1 - a1 * b0c2;
    if !det.finite() || det.l1() == 0.0 {
        return None;
    }
    let r = det.recip();
    Some([
        [T::ZERO - b2c1 * r, T::ZERO - a1 * c2 * r, a1 * b2 * r],
        [T::ZERO - b0c2 * r, a0 * c2 * r, T::ZERO - a0 * b2 * r],
        [b0 * c1 * r, T::ZERO - a0 * c1 * r, T::ZERO - a1 * b0 * r],
    ])
}

/// `|re| + |im|`: a cheap norm within a factor sqrt(2) of the modulus (no `hypot`).
#[inline]
pub(crate) fn l1(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

fn norm1<T: Unknown>(m: &M3<T>) -> f64 {
    (0..3)
        .map(|c| (0..3).map(|r| m[r][c].l1()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Reciprocal condition number `1 / (||J||_1 ||J^{-1}||_1)` of the Jacobian at `t` (0 when
/// singular).
fn rcond_at<T: Unknown>(sys: &HiddenSystem, t: &[T; 3]) -> f64 {
    let j = sys.jacobian(t);
    match jacobian_inverse(&j) {
        Some(inv) => 1.0 / (norm1(&j) * norm1(&inv)),
        None => 0.0,
    }
}

/// Polishes `t` by at most `max_iter` Newton steps.
pub fn polish(sys: &HiddenSystem, t: [Complex64; 3], max_iter: usize) -> Polished {
    let (t, converged, rcond) = newton(sys, t, max_iter);
    Polished {
        t,
        converged,
        rcond,
    }
}

/// [`fn@polish`] for a real start, in real arithmetic (the iterates of a real start stay real).
pub fn polish_real(sys: &HiddenSystem, t: [f64; 3], max_iter: usize) -> Polished {
    let (t, converged, rcond) = newton(sys, t, max_iter);
    Polished {
        t: t.map(|v| Complex64::new(v, 0.0)),
        converged,
        rcond,
    }
}

/// What `rcond` needs of the last Newton iterate: the half Jacobian
/// `H = J / 2 = [[a0, a1, 0], [b0, 0, b2], [0, c1, c2]]`, its adjugate and `r = 1 / (2 det H)`,
/// so that `J^{-1} = adj(H) r`.
struct NewtonFrame<T> {
    half: M3<T>,
    adj: M3<T>,
    r: T,
}

/// Newton's method `t <- t - J(t)^{-1} F(t)`; returns the iterate, whether it converged and the
/// reciprocal condition number of the last Jacobian.
///
/// With `F` and the half gradients `(A, B)` of each quadric from one pass
/// ([`Quadric::eval_with_half_gradient`](super::system::Quadric::eval_with_half_gradient)),
/// `J = 2 H`, `H = [[a0, a1, 0], [b0, 0, b2], [0, c1, c2]]`, and the step is
/// `J^{-1} F = adj(H) F / (2 det H)` (`det H = -a0 b2 c1 - a1 b0 c2`, `adj H` as in
/// [`jacobian_inverse`]): the adjugate applied to `F`, then one scaling.
fn newton<T: Unknown>(sys: &HiddenSystem, mut t: [T; 3], max_iter: usize) -> ([T; 3], bool, f64) {
    let mut converged = false;
    let mut last_step = f64::INFINITY;
    let mut last: Option<NewtonFrame<T>> = None;
    let q = &sys.quadrics;
    for _ in 0..max_iter {
        let (f0, a0, a1) = q[0].eval_with_half_gradient(t[0], t[1]);
        let (f1, b0, b2) = q[1].eval_with_half_gradient(t[0], t[2]);
        let (f2, c1, c2) = q[2].eval_with_half_gradient(t[1], t[2]);
        let (b2c1, b0c2) = (b2 * c1, b0 * c2);
        let det = T::ZERO - a0 * b2c1 - a1 * b0c2;
        if !det.finite() || det.l1() == 0.0 {
            last = None;
            break;
        }
        let z = T::ZERO;
        let adj = [
            [z - b2c1, z - a1 * c2, a1 * b2],
            [z - b0c2, a0 * c2, z - a0 * b2],
            [b0 * c1, z - a0 * c1, z - a1 * b0],
        ];
        let r = (det * 2.0).recip();
        let mut step = 0.0f64;
        let mut nt = t;
        for (row, v) in adj.iter().zip(nt.iter_mut()) {
            let d = (row[0] * f0 + row[1] * f1 + row[2] * f2) * r;
            *v = *v - d;
            step = step.max(d.l1());
        }
        last = Some(NewtonFrame {
            half: [[a0, a1, z], [b0, z, b2], [z, c1, c2]],
            adj,
            r,
        });
        if !nt.iter().all(|v| v.finite()) {
            break;
        }
        let size = 1.0 + nt.iter().fold(0.0f64, |m, v| m.max(v.l1()));
        t = nt;
        // Quadratic convergence: after a step of relative size 1e-10 the error is of the order
        // of its square, below the rounding level; a step that stops shrinking at a tiny size
        // is rounding noise.
        if step <= 1e-10 * size || (step <= 1e-12 * size && step >= 0.5 * last_step) {
            converged = true;
            break;
        }
        last_step = step;
    }
    // rcond = 1 / (|J|_1 |J^-1|_1) with J = 2 H and J^-1 = adj(H) / (2 det H).
    let rcond = match last {
        Some(fr) => {
            let inv = fr.adj.map(|row| row.map(|v| v * fr.r));
            1.0 / (2.0 * norm1(&fr.half) * norm1(&inv))
        }
        None => 0.0,
    };
    if !converged && sys.residual(&t) <= 1e-14 {
        converged = true;
    }
    (t, converged, rcond)
}

/// Size (normalised units) above which a solution is polished in projective coordinates.
pub const PROJECTIVE_THRESHOLD: f64 = 50.0;

/// Newton polishing of a large solution in projective coordinates.
///
/// With `t = (x_1, x_2, x_3) / x_0` the quadrics become homogeneous,
/// `h(X) = x_m^2 + x_n^2 - 2 c x_m x_n + 2 g_m x_m x_0 - 2 g_n x_n x_0 + k x_0^2`, and a solution
/// near infinity is a point near `x_0 = 0`, where it is well conditioned. Newton runs on the three
/// homogeneous quadrics plus the chart through the start `X_0 = (1, t) / |(1, t)|`
/// (`projective::newton_polish`: the corrector of the continuation with the polishing stop
/// rule), then maps back by `t = (x_1, x_2, x_3) / x_0`.
pub fn polish_projective(sys: &HiddenSystem, t: [Complex64; 3], max_iter: usize) -> Polished {
    let x0 = lift(&t);
    let Some((x, converged)) = newton_polish(sys, x0, &chart(&x0), max_iter) else {
        return Polished {
            t,
            converged: false,
            rcond: 0.0,
        };
    };
    let t = [x[1] / x[0], x[2] / x[0], x[3] / x[0]];
    if !t.iter().all(|v| v.is_finite()) {
        return Polished {
            t,
            converged: false,
            rcond: 0.0,
        };
    }
    let rcond = rcond_at(sys, &t);
    let converged = converged || sys.residual(&t) <= 1e-14;
    Polished {
        t,
        converged,
        rcond,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{Lcg, RandomPose};

    #[test]
    fn real_polish_agrees_with_complex_polish_from_a_real_start() {
        use crate::kinematics::inverse;
        use crate::{LegTriple, Robot};
        let robot = Robot::deltalab();
        let mut g = Lcg(9);
        for case in 0..100 {
            let pose = g.pose_within(0.1, (0.25, 0.45), 0.3, 0.5);
            let legs = LegTriple::from_one_based([1, 2 + case % 3, 5]).unwrap();
            let state = inverse(&robot, &pose).unwrap();
            let sys =
                HiddenSystem::new(&robot, legs, &legs.0.map(|i| state.directions[i])).unwrap();
            let truth = legs.0.map(|i| state.lengths[i] / robot.scale());
            let start = truth.map(|v| v * (1.0 + 1e-4 * g.range(-1.0, 1.0)));
            let r = polish_real(&sys, start, 20);
            let c = polish(&sys, start.map(|v| Complex64::new(v, 0.0)), 20);
            assert!(r.converged && c.converged, "case {case}");
            for ((rm, cm), tm) in r.t.iter().zip(&c.t).zip(&truth) {
                assert_eq!(cm.im, 0.0);
                assert!((rm.re - tm).abs() < 1e-12, "case {case}");
                assert!((rm.re - cm.re).abs() < 1e-13, "case {case}");
            }
            assert!((r.rcond - c.rcond).abs() <= 1e-9 * c.rcond);
        }
    }

    #[test]
    fn sparse_jacobian_inverse_is_the_inverse() {
        let mut g = Lcg(5);
        for _ in 0..200 {
            let mut c = || Complex64::new(g.range(-2.0, 2.0), g.range(-2.0, 2.0));
            let z = Complex64::new(0.0, 0.0);
            let j = [[c(), c(), z], [c(), z, c()], [z, c(), c()]];
            let inv = jacobian_inverse(&j).unwrap();
            for r in 0..3 {
                for k in 0..3 {
                    let v: Complex64 = (0..3).map(|m| j[r][m] * inv[m][k]).sum();
                    let e = if r == k { 1.0 } else { 0.0 };
                    assert!((v - e).norm() < 1e-9 * norm1(&j) * norm1(&inv), "{v}");
                }
            }
        }
        let z = Complex64::new(0.0, 0.0);
        let one = Complex64::new(1.0, 0.0);
        assert!(jacobian_inverse(&[[one, z, z], [one, z, z], [z, one, one]]).is_none());
    }
}
