//! Newton polishing of an approximate solution of the three quadrics.
//!
//! `t <- t - J(t)^{-1} F(t)` over `C^3`, with `J^{-1}` by the adjugate (3x3), until the step is at
//! the rounding level. Real starts stay real (all coefficients are real).

use super::system::HiddenSystem;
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

type C3 = [[Complex64; 3]; 3];

/// Inverse of a complex 3x3 matrix by the adjugate, with its determinant.
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` on purpose: NaN must be rejected
pub(crate) fn inverse3(m: &C3) -> Option<(C3, Complex64)> {
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if !(l1(det) > 0.0) || !det.is_finite() {
        return None;
    }
    let inv_det = det.inv();
    let adj = [
        [
            c00,
            m[0][2] * m[2][1] - m[0][1] * m[2][2],
            m[0][1] * m[1][2] - m[0][2] * m[1][1],
        ],
        [
            c01,
            m[0][0] * m[2][2] - m[0][2] * m[2][0],
            m[0][2] * m[1][0] - m[0][0] * m[1][2],
        ],
        [
            c02,
            m[0][1] * m[2][0] - m[0][0] * m[2][1],
            m[0][0] * m[1][1] - m[0][1] * m[1][0],
        ],
    ];
    let inv = adj.map(|row| row.map(|v| v * inv_det));
    Some((inv, det))
}

/// `|re| + |im|`: a cheap norm within a factor sqrt(2) of the modulus (no `hypot`).
#[inline]
pub(crate) fn l1(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

fn norm1(m: &C3) -> f64 {
    (0..3)
        .map(|c| (0..3).map(|r| l1(m[r][c])).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Polishes `t` by at most `max_iter` Newton steps.
pub fn polish(sys: &HiddenSystem, mut t: [Complex64; 3], max_iter: usize) -> Polished {
    let mut converged = false;
    let mut last_step = f64::INFINITY;
    for _ in 0..max_iter {
        let f = sys.eval(&t);
        let j = sys.jacobian(&t);
        let Some((inv, _)) = inverse3(&j) else {
            break;
        };
        let mut step = 0.0f64;
        let mut nt = t;
        for r in 0..3 {
            let d = inv[r][0] * f[0] + inv[r][1] * f[1] + inv[r][2] * f[2];
            nt[r] -= d;
            step = step.max(l1(d));
        }
        if !nt.iter().all(|v| v.is_finite()) {
            break;
        }
        let size = 1.0 + nt.iter().fold(0.0f64, |m, v| m.max(l1(*v)));
        t = nt;
        if step <= 4.0 * f64::EPSILON * size {
            converged = true;
            break;
        }
        // A step that stops shrinking at a tiny size is rounding noise: accept.
        if step <= 1e-12 * size && step >= 0.5 * last_step {
            converged = true;
            break;
        }
        last_step = step;
    }
    let j = sys.jacobian(&t);
    let rcond = match inverse3(&j) {
        Some((inv, _)) => 1.0 / (norm1(&j) * norm1(&inv)),
        None => 0.0,
    };
    if !converged && sys.residual(&t) <= 1e-14 {
        converged = true;
    }
    Polished {
        t,
        converged,
        rcond,
    }
}
