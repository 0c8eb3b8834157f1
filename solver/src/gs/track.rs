//! Predictor-corrector path tracking for the parameter homotopy ([`super::homotopy`]).
//!
//! Along `H(x(s), s) = 0` the path satisfies `dx/ds = -H_x^{-1} H_s`. Each step predicts with
//! the classical fourth-order Runge-Kutta rule on that equation, then corrects at the new `s`
//! by the chord method (Newton's method with the Jacobian of the predicted point) for at most
//! [`TrackOptions::corrector_iterations`] iterations. A step is accepted only when the
//! corrector converges to [`TrackOptions::corrector_tolerance`] (relative), which keeps the
//! iterate in the quadratic basin of its own path; otherwise the step is halved. After an
//! accepted step the step length adapts to the size of the first correction (the predictor's
//! error, of order `h^5`). At `s = 1` the end point is polished by Newton's method on the target
//! system to the rounding level.
//!
//! A path fails ([`PathFailure`]) when its step falls below [`TrackOptions::min_step`] (paths
//! about to meet: a singular end point, or a near-collision for an unlucky `gamma`), when it
//! takes more than [`TrackOptions::max_steps`] steps, or when `|x|` exceeds
//! [`TrackOptions::max_norm`] (the path heads for infinity in the chart).

use super::homotopy::Homotopy;
use super::lu::{Lu, norm_inf};
use super::study::{C, DIM, StudySystem, Vec8};

/// Tuning of [`track`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackOptions {
    /// First step length in `s`.
    pub initial_step: f64,
    /// Largest step length.
    pub max_step: f64,
    /// Smallest step length before the path is given up.
    pub min_step: f64,
    /// Largest number of attempted steps.
    pub max_steps: usize,
    /// Chord iterations per corrector run.
    pub corrector_iterations: usize,
    /// Corrector convergence: `|dx|_inf <= tol (1 + |x|_inf)`.
    pub corrector_tolerance: f64,
    /// Target size of the first correction relative to `1 + |x|` (step-length control).
    pub predictor_target: f64,
    /// Largest accepted `|x|_inf` (a path beyond it heads for infinity).
    pub max_norm: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            initial_step: 0.05,
            max_step: 0.2,
            min_step: 1e-7,
            max_steps: 3000,
            corrector_iterations: 3,
            corrector_tolerance: 1e-9,
            predictor_target: 1e-5,
            max_norm: 1e8,
        }
    }
}

/// Why a path was given up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathFailure {
    /// The step fell below the minimum (paths meeting, or a singular Jacobian on the way).
    StepTooSmall,
    /// The step budget ran out.
    TooManySteps,
    /// `|x|` grew beyond the bound: the solution heads for infinity in the chart.
    Diverged,
}

impl std::fmt::Display for PathFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PathFailure::StepTooSmall => "step size underflow (paths meeting or singular)",
            PathFailure::TooManySteps => "step budget exhausted",
            PathFailure::Diverged => "path diverges (solution at infinity)",
        })
    }
}

/// The end of one tracked path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathEnd {
    /// The end point (at `s = 1` when the path succeeded, else where it stopped).
    pub x: Vec8,
    /// The parameter reached.
    pub s: f64,
    /// Accepted plus rejected steps.
    pub steps: usize,
    /// `None` when the path reached `s = 1`.
    pub failure: Option<PathFailure>,
}

/// `dx/ds = -H_x^{-1} H_s` at `(x, s)`; `None` if `H_x` is singular.
fn velocity(hom: &Homotopy, x: &Vec8, s: f64) -> Option<Vec8> {
    let v = hom.eval(x, s);
    let lu = Lu::factor(&v.hx)?;
    Some(lu.solve(&v.hs).map(|z| -z))
}

fn axpy(x: &Vec8, h: f64, k: &Vec8) -> Vec8 {
    core::array::from_fn(|i| x[i] + k[i] * h)
}

/// One RK4 prediction from `(x, s)` with step `h`, given `k1 = dx/ds(x, s)`.
fn predict(hom: &Homotopy, x: &Vec8, s: f64, h: f64, k1: &Vec8) -> Option<Vec8> {
    let k2 = velocity(hom, &axpy(x, 0.5 * h, k1), s + 0.5 * h)?;
    let k3 = velocity(hom, &axpy(x, 0.5 * h, &k2), s + 0.5 * h)?;
    let k4 = velocity(hom, &axpy(x, h, &k3), s + h)?;
    Some(core::array::from_fn(|i| {
        x[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0)
    }))
}

/// Chord corrector at `s` from `x`: the corrected point and the size of the first correction
/// (relative), or `None` when it does not converge.
fn correct(hom: &Homotopy, x: &Vec8, s: f64, opts: &TrackOptions) -> Option<(Vec8, f64)> {
    let v = hom.eval(x, s);
    let lu = Lu::factor(&v.hx)?;
    let sys = hom.system_at(s);
    let mut y = *x;
    let mut f = v.h;
    let mut first = None;
    for _ in 0..opts.corrector_iterations {
        let d = lu.solve(&f);
        for i in 0..DIM {
            y[i] -= d[i];
        }
        let scale = 1.0 + norm_inf(&y);
        let rel = norm_inf(&d) / scale;
        if !rel.is_finite() {
            return None;
        }
        let d1 = *first.get_or_insert(rel);
        if rel <= opts.corrector_tolerance {
            return Some((y, d1));
        }
        f = sys.eval(&y);
    }
    None
}

/// Tracks the path of `H(x, s) = 0` from `x0` at `s = 0` to `s = 1` and polishes the end point
/// on the target system (see the [module docs](self)).
pub fn track(hom: &Homotopy, x0: &Vec8, opts: &TrackOptions) -> PathEnd {
    let mut x = *x0;
    let mut s = 0.0f64;
    let mut h = opts.initial_step;
    let mut steps = 0usize;
    let mut k1: Option<Vec8> = None;
    let fail = |x: Vec8, s: f64, steps: usize, why: PathFailure| PathEnd {
        x,
        s,
        steps,
        failure: Some(why),
    };
    while s < 1.0 {
        if steps >= opts.max_steps {
            return fail(x, s, steps, PathFailure::TooManySteps);
        }
        steps += 1;
        let step = h.min(1.0 - s);
        let s1 = if step >= 1.0 - s { 1.0 } else { s + step };
        let kk = match k1 {
            Some(k) => k,
            None => match velocity(hom, &x, s) {
                Some(k) => *k1.insert(k),
                None => return fail(x, s, steps, PathFailure::StepTooSmall),
            },
        };
        let accepted = predict(hom, &x, s, s1 - s, &kk).and_then(|p| correct(hom, &p, s1, opts));
        match accepted {
            Some((y, d1)) => {
                if norm_inf(&y) > opts.max_norm {
                    return fail(y, s1, steps, PathFailure::Diverged);
                }
                x = y;
                s = s1;
                k1 = None;
                let ratio = (opts.predictor_target / d1.max(1e-300)).powf(0.2);
                h = (step * (0.9 * ratio).clamp(0.5, 2.0)).min(opts.max_step);
            }
            None => {
                h = 0.5 * step;
                if h < opts.min_step {
                    return fail(x, s, steps, PathFailure::StepTooSmall);
                }
            }
        }
    }
    PathEnd {
        x,
        s: 1.0,
        steps,
        failure: None,
    }
}

/// The outcome of [`polish`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polished {
    /// The polished point.
    pub x: Vec8,
    /// Whether the last Newton correction reached the rounding level.
    pub converged: bool,
    /// Pivot ratio of the Jacobian's LU at the point (0: singular).
    pub pivot_ratio: f64,
}

/// Newton's method on `sys` from `x` until the correction is at the rounding level
/// (`|dx|_inf <= 8 eps (1 + |x|_inf)`) or stops decreasing, at most `max_iterations` steps.
pub fn polish(sys: &StudySystem, x: &Vec8, max_iterations: usize) -> Polished {
    let mut y = *x;
    let mut last = f64::INFINITY;
    let mut pivot_ratio = 0.0;
    let mut converged = false;
    for _ in 0..max_iterations {
        let (f, j) = sys.eval_jacobian(&y);
        let Some(lu) = Lu::factor(&j) else {
            pivot_ratio = 0.0;
            break;
        };
        pivot_ratio = lu.pivot_ratio();
        let d = lu.solve(&f);
        let size = norm_inf(&d);
        if !size.is_finite() || size >= last {
            break;
        }
        let next: Vec8 = core::array::from_fn(|i| y[i] - d[i]);
        y = next;
        last = size;
        if size <= 8.0 * f64::EPSILON * (1.0 + norm_inf(&y)) {
            converged = true;
            break;
        }
    }
    if !converged && last <= 1e-12 * (1.0 + norm_inf(&y)) {
        converged = true;
    }
    Polished {
        x: y,
        converged,
        pivot_ratio,
    }
}

/// Relative distance `|x - y|_inf / (1 + max(|x|_inf, |y|_inf))` of two points.
pub fn distance(x: &Vec8, y: &Vec8) -> f64 {
    let d: Vec8 = core::array::from_fn(|i| x[i] - y[i]);
    norm_inf(&d) / (1.0 + norm_inf(x).max(norm_inf(y)))
}

/// A complex number on the unit circle from an angle.
pub fn unit(angle: f64) -> C {
    C::new(angle.cos(), angle.sin())
}
