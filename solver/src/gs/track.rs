//! Predictor-corrector path tracking for the parameter homotopy ([`super::homotopy`]).
//!
//! Along `H(x(s), s) = 0` the path satisfies `dx/ds = -H_x^{-1} H_s`. Each step predicts with
//! the classical fourth-order Runge-Kutta rule on that equation, then corrects at the new `s`
//! by Newton's method for at most [`TrackOptions::corrector_iterations`] iterations. A step is
//! accepted only when the corrector converges to [`TrackOptions::corrector_tolerance`]
//! (relative) while every iteration contracts by [`TrackOptions::max_contraction`] or better,
//! which keeps the iterate in the quadratic basin of its own path; otherwise the step is
//! halved. After an accepted step the step length adapts to the size of the first correction
//! (the predictor's error, of order `h^5`). At `s = 1` the end point is polished by Newton's
//! method on the target system to the rounding level.
//!
//! A path fails ([`PathFailure`]) when its step falls below [`TrackOptions::min_step`] (paths
//! about to meet: a singular end point, or a near-collision for an unlucky `gamma`), when it
//! takes more than [`TrackOptions::max_steps`] steps, or when `|x|` exceeds
//! [`TrackOptions::max_norm`] (the path heads for infinity in the chart).

use super::homotopy::{Homotopy, HomotopyValue};
use super::lanes::Lanes;
use super::lu::{LaneLu, Lu, norm_inf};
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
    /// A first Newton correction up to this size (relative) is accepted without a second one.
    pub single_step: f64,
    /// Target size of the first correction relative to `1 + |x|` (step-length control).
    pub predictor_target: f64,
    /// Largest accepted `|x|_inf` (a path beyond it heads for infinity).
    pub max_norm: f64,
    /// Largest factor by which the step grows after an accepted step.
    pub max_growth: f64,
    /// Factor by which the step shrinks after a rejected step.
    pub shrink: f64,
    /// Largest contraction factor `theta = |dx_k| / |dx_(k-1)|` of a corrector run (a larger
    /// one: not in the quadratic basin of a solution, the step is rejected).
    pub max_contraction: f64,
}

impl TrackOptions {
    /// Options for tracking a path again after it may have jumped to another: a ten times
    /// smaller predictor error, steps at most a fifth as long, at most three corrector
    /// iterations contracting by at least 4.
    pub fn careful(&self) -> Self {
        Self {
            initial_step: self.initial_step / 5.0,
            max_step: self.max_step / 5.0,
            predictor_target: self.predictor_target / 10.0,
            single_step: self.single_step / 10.0,
            corrector_iterations: self.corrector_iterations.min(3),
            max_contraction: self.max_contraction.min(0.25),
            max_steps: self.max_steps * 4,
            ..*self
        }
    }
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            initial_step: 0.05,
            max_step: 0.5,
            min_step: 1e-7,
            max_steps: 3000,
            corrector_iterations: 5,
            corrector_tolerance: 1e-6,
            single_step: 1e-3,
            predictor_target: 1e-3,
            max_norm: 1e8,
            max_growth: 2.0,
            shrink: 0.5,
            max_contraction: 0.5,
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
    /// Evaluations of `H`, `H_x` (and `H_s`) with an LU factorisation each.
    pub evals: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// `None` when the path reached `s = 1`.
    pub failure: Option<PathFailure>,
}

/// The tracker's charts are coordinate charts `e_j = 1`: the chart row of `H_x` is the unit
/// row `j` and every correction has `dx_j = 0`, so the 8 x 8 systems reduce to 7 x 7 ones
/// (equations 1..8, the columns other than `j`).
#[derive(Debug, Clone, Copy, Default)]
struct Factor {
    lu: LaneLu,
    j: usize,
}

impl Factor {
    /// Factors the reduced Jacobian of the columns `hx` (overwritten) in the chart `e_j = 1`;
    /// `false` if it is singular.
    #[inline(always)]
    fn factor(&mut self, hx: &mut [Lanes; DIM], j: usize) -> bool {
        self.j = j;
        self.lu.factor(hx, j)
    }

    /// Solves `H_x dx = b` for the right-hand side `b` of equations 1..8 (the chart equation
    /// is satisfied: `dx_j = 0`), times `sign`.
    #[inline(always)]
    fn solve(&self, b: &Lanes, sign: f64) -> Vec8 {
        let y = self.lu.solve(b);
        let mut out = [C::new(0.0, 0.0); DIM];
        for k in 0..DIM - 1 {
            out[if k < self.j { k } else { k + 1 }] = y.get(k) * sign;
        }
        out
    }
}

/// A coordinate chart `e_j = 1`.
#[derive(Debug, Clone, Copy)]
struct Chart {
    j: usize,
}

#[inline(always)]
fn axpy(x: &Vec8, h: f64, k: &Vec8) -> Vec8 {
    let mut out = *x;
    for i in 0..DIM {
        out[i] += k[i] * h;
    }
    out
}

/// A converged corrector run.
struct Corrected {
    /// The corrected point.
    y: Vec8,
    /// Size of the first correction (relative): the predictor's error.
    first: f64,
    /// The velocity `dx/ds` from the last Jacobian evaluated (at the last-but-one iterate),
    /// reused as the next step's first Runge-Kutta stage.
    velocity: Vec8,
}

/// The evaluations of one path: the homotopy, the options, the factorisation workspace and
/// the count of evaluations.
struct Stepper<'a> {
    hom: &'a Homotopy,
    opts: &'a TrackOptions,
    value: HomotopyValue,
    factor: Factor,
    evals: usize,
}

impl Stepper<'_> {
    /// `dx/ds = -H_x^{-1} H_s` at `(x, s)`; `None` if `H_x` is singular.
    #[inline(always)]
    fn velocity(&mut self, x: &Vec8, s: f64, chart: &Chart) -> Option<Vec8> {
        self.evals += 1;
        let v = &mut self.value;
        self.hom.derivatives_into(x, s, v);
        if !self.factor.factor(&mut v.hx, chart.j) {
            return None;
        }
        Some(self.factor.solve(&v.hs, -1.0))
    }

    /// One RK4 prediction from `(x, s)` with step `h`, given `k1 = dx/ds(x, s)`.
    #[inline(always)]
    fn predict(&mut self, x: &Vec8, s: f64, h: f64, k1: &Vec8, chart: &Chart) -> Option<Vec8> {
        let k2 = self.velocity(&axpy(x, 0.5 * h, k1), s + 0.5 * h, chart)?;
        let k3 = self.velocity(&axpy(x, 0.5 * h, &k2), s + 0.5 * h, chart)?;
        let k4 = self.velocity(&axpy(x, h, &k3), s + h, chart)?;
        let mut out = *x;
        for i in 0..DIM {
            out[i] += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
        }
        Some(out)
    }

    /// Newton corrector at `s` from the prediction `x`. A first correction of relative size
    /// at most [`TrackOptions::single_step`] is accepted at once (the prediction was already
    /// that close to a solution, far inside its quadratic basin, and one Newton step squares
    /// the error); otherwise, with `theta = |dx_k| / |dx_{k-1}|` the contraction factor, the
    /// run fails as soon as `theta > max_contraction` ([`TrackOptions::max_contraction`]: not
    /// in the quadratic basin of a solution) and converges when the estimated remaining error
    /// `|dx_k| theta / (1 - theta)` is below the tolerance. The velocity for the next step
    /// comes from the last factorisation.
    #[inline(always)]
    fn correct(&mut self, x: &Vec8, s: f64, chart: &Chart) -> Option<Corrected> {
        let opts = self.opts;
        let mut y = *x;
        let mut first = 0.0;
        let mut last = 0.0;
        for it in 0..opts.corrector_iterations {
            self.evals += 1;
            let v = &mut self.value;
            self.hom.eval_into(&y, s, v);
            if !self.factor.factor(&mut v.hx, chart.j) {
                return None;
            }
            let d = self.factor.solve(&v.h, 1.0);
            for i in 0..DIM {
                y[i] -= d[i];
            }
            let rel = norm_inf(&d) / (1.0 + norm_inf(&y));
            if !rel.is_finite() {
                return None;
            }
            let done = if it == 0 {
                first = rel;
                rel <= opts.single_step
            } else {
                let theta = rel / last;
                if theta > opts.max_contraction {
                    return None;
                }
                rel <= opts.corrector_tolerance
                    || rel * theta / (1.0 - theta) <= opts.corrector_tolerance
            };
            last = rel;
            if done {
                let velocity = self.factor.solve(&v.hs, -1.0);
                return Some(Corrected { y, first, velocity });
            }
        }
        None
    }
}

/// The representative of `x` in the coordinate chart `e_j = 1` of its largest `e` component,
/// with the factor applied.
#[inline(always)]
fn renormalise(x: &Vec8) -> Option<(Vec8, Chart, C)> {
    let mut j = 0;
    for k in 1..4 {
        if x[k].norm_sqr().total_cmp(&x[j].norm_sqr()).is_ge() {
            j = k;
        }
    }
    let d = x[j];
    if (d.re == 0.0 && d.im == 0.0) || !d.is_finite() {
        return None;
    }
    let inv = d.inv();
    let mut y = *x;
    for v in &mut y {
        *v *= inv;
    }
    y[j] = C::new(1.0, 0.0);
    Some((y, Chart { j }, inv))
}

/// The velocity `v` of a path at `x` (with `x_j = 1`) expressed in the chart `e_j = 1`: the
/// component along `x` (a change of representative) is removed, `v - v_j x`.
#[inline(always)]
fn tangent_in_chart(v: &Vec8, x: &Vec8, chart: &Chart) -> Vec8 {
    let t = v[chart.j];
    let mut out = *v;
    for i in 0..DIM {
        out[i] -= x[i] * t;
    }
    out
}

/// Tracks the path of `H(x, s) = 0` from `x0` at `s = 0` to `s = 1` (see the
/// [module docs](self)). The affine chart follows the path: after every accepted step the
/// point is rescaled so that its largest `e` component is 1 and the chart is that coordinate
/// chart `e_j = 1`, so the representative stays of unit size (projective tracking) and the
/// linear systems are 7 x 7; the corrector's velocity, re-expressed in the new chart, is the
/// next step's first Runge-Kutta stage. The end point is returned in its last chart (any
/// representative of the projective solution).
///
/// On x86-64 processors with AVX2 and FMA the whole loop runs in a copy compiled for them
/// (chosen at run time); the arithmetic is the same (the fused multiply-adds of [`Lanes`] are
/// correctly rounded either way), so are the results.
pub fn track(hom: &Homotopy, x0: &Vec8, opts: &TrackOptions) -> PathEnd {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the processor supports AVX2 and FMA, the features `track_avx` is compiled for.
        return unsafe { track_avx(hom, x0, opts) };
    }
    track_loop(hom, x0, opts)
}

/// [`track_loop`] compiled with AVX2 and FMA enabled (256-bit lanes for [`Lanes`], the fused
/// multiply-adds in hardware; Rust does not contract other `a * b + c` into fused operations,
/// so the rounding is that of the portable copy).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn track_avx(hom: &Homotopy, x0: &Vec8, opts: &TrackOptions) -> PathEnd {
    track_loop(hom, x0, opts)
}

/// The tracking loop of [`track`].
#[inline(always)]
fn track_loop(hom: &Homotopy, x0: &Vec8, opts: &TrackOptions) -> PathEnd {
    let mut st = Stepper {
        hom,
        opts,
        value: HomotopyValue::default(),
        factor: Factor::default(),
        evals: 0,
    };
    let mut rejected = 0usize;
    let fail = |x: Vec8, s: f64, steps: usize, evals: usize, rejected: usize, why| PathEnd {
        x,
        s,
        steps,
        evals,
        rejected,
        failure: Some(why),
    };
    let Some((mut x, mut chart, _)) = renormalise(x0) else {
        return fail(*x0, 0.0, 0, 0, 0, PathFailure::Diverged);
    };
    let Some(mut k1) = st.velocity(&x, 0.0, &chart) else {
        return fail(x, 0.0, 0, st.evals, 0, PathFailure::StepTooSmall);
    };
    let mut s = 0.0f64;
    let mut h = opts.initial_step;
    let mut steps = 0usize;
    while s < 1.0 {
        if steps >= opts.max_steps {
            return fail(x, s, steps, st.evals, rejected, PathFailure::TooManySteps);
        }
        steps += 1;
        let step = h.min(1.0 - s);
        let s1 = if step >= 1.0 - s { 1.0 } else { s + step };
        let accepted = st
            .predict(&x, s, s1 - s, &k1, &chart)
            .and_then(|p| st.correct(&p, s1, &chart));
        match accepted {
            Some(c) => {
                let Some((yn, ch, scale)) = renormalise(&c.y) else {
                    return fail(c.y, s1, steps, st.evals, rejected, PathFailure::Diverged);
                };
                // With max |e_k| = 1, a large |g| means a pose heading for infinity.
                if norm_inf(&yn) > opts.max_norm {
                    return fail(c.y, s1, steps, st.evals, rejected, PathFailure::Diverged);
                }
                x = yn;
                chart = ch;
                s = s1;
                let mut v = c.velocity;
                for z in &mut v {
                    *z *= scale;
                }
                k1 = tangent_in_chart(&v, &x, &chart);
                let ratio = (opts.predictor_target / c.first.max(1e-300)).powf(0.2);
                h = (step * (0.9 * ratio).clamp(0.5, opts.max_growth)).min(opts.max_step);
            }
            None => {
                rejected += 1;
                h = opts.shrink * step;
                if h < opts.min_step {
                    return fail(x, s, steps, st.evals, rejected, PathFailure::StepTooSmall);
                }
            }
        }
    }
    PathEnd {
        x,
        s: 1.0,
        steps,
        evals: st.evals,
        rejected,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gs::homotopy::{Homotopy, system_of};
    use crate::gs::monodromy::{random_params, random_problem_with_solution};
    use crate::gs::rng::SplitMix;
    use crate::gs::study::to_chart;

    #[test]
    fn a_tracked_path_ends_on_a_solution_of_the_target() {
        let mut rng = SplitMix(5);
        let chart: [C; 4] = core::array::from_fn(|_| rng.complex_gaussian());
        let (q0, x0) = random_problem_with_solution(&mut rng, &chart, 1.0);
        assert!(system_of(&q0, &chart).relative_residual(&x0) < 1e-14);
        let q1 = random_params(&mut rng);
        let end = track(
            &Homotopy::new(&q0, &q1, C::new(1.0, 0.0)),
            &x0,
            &TrackOptions::default(),
        );
        assert!(end.failure.is_none(), "{:?}", end.failure);
        assert_eq!(end.s, 1.0);
        assert!(end.evals >= end.steps && end.rejected <= end.steps);
        let target = system_of(&q1, &chart);
        let y = to_chart(&end.x, &chart).unwrap();
        assert!(target.relative_residual(&y) < 1e-6);
        let p = polish(&target, &y, 10);
        assert!(p.converged && target.relative_residual(&p.x) < 1e-14);
        assert!(p.pivot_ratio > 0.0);
        assert!(distance(&p.x, &y) < 1e-4);
        // A step budget of one cannot reach the end.
        let short = TrackOptions {
            max_steps: 1,
            ..TrackOptions::default()
        };
        let e = track(&Homotopy::new(&q0, &q1, C::new(1.0, 0.0)), &x0, &short);
        assert_eq!(e.failure, Some(PathFailure::TooManySteps));
    }

    #[test]
    fn careful_tracking_is_stricter_and_ends_on_the_same_solution() {
        let d = TrackOptions::default();
        let c = d.careful();
        assert!(c.predictor_target < d.predictor_target && c.max_step < d.max_step);
        assert!(c.max_contraction < d.max_contraction);
        assert!(c.corrector_iterations <= d.corrector_iterations);
        let mut rng = SplitMix(11);
        let chart: [C; 4] = core::array::from_fn(|_| rng.complex_gaussian());
        let (q0, x0) = random_problem_with_solution(&mut rng, &chart, 1.0);
        let q1 = random_params(&mut rng);
        let hom = Homotopy::new(&q0, &q1, unit(-0.6));
        let target = system_of(&q1, &chart);
        let end = |o: &TrackOptions| {
            let e = track(&hom, &x0, o);
            assert!(e.failure.is_none(), "{:?}", e.failure);
            (
                polish(&target, &to_chart(&e.x, &chart).unwrap(), 10),
                e.evals,
            )
        };
        let ((fast, n_fast), (slow, n_slow)) = (end(&d), end(&c));
        assert!(fast.converged && slow.converged);
        assert!(distance(&fast.x, &slow.x) < 1e-12);
        assert!(n_slow > n_fast);
    }

    #[test]
    fn the_portable_loop_gives_the_same_bits_as_the_dispatched_one() {
        let mut rng = SplitMix(9);
        let chart: [C; 4] = core::array::from_fn(|_| rng.complex_gaussian());
        let (q0, x0) = random_problem_with_solution(&mut rng, &chart, 1.0);
        let q1 = random_params(&mut rng);
        let hom = Homotopy::new(&q0, &q1, unit(0.7));
        let opts = TrackOptions::default();
        // `track` runs the AVX2/FMA copy on processors that have them, `track_loop` is the
        // portable code (its fused multiply-adds in software there).
        let fast = track(&hom, &x0, &opts);
        let portable = track_loop(&hom, &x0, &opts);
        assert!(fast.failure.is_none() && fast.steps > 5);
        assert_eq!(fast, portable);
    }

    #[test]
    fn chart_moves_keep_the_chart_equation() {
        let x: Vec8 = core::array::from_fn(|k| C::new(0.3 * k as f64 - 0.5, 0.1 * k as f64));
        let (y, chart, _) = renormalise(&x).unwrap();
        assert_eq!(y[chart.j], C::new(1.0, 0.0));
        let v: Vec8 = core::array::from_fn(|k| C::new(0.1 * k as f64, -0.2));
        let t = tangent_in_chart(&v, &y, &chart);
        assert_eq!(t[chart.j], C::new(0.0, 0.0));
    }
}
