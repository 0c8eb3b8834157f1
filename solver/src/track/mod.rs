//! Assembly modes along a path of observations (SPEC 2.4): continuation of all 8 solutions of
//! the hidden forward model.
//!
//! A path `s in [0, 1] -> (u_i(s), u_j(s), u_k(s))` ([`ObservationPath`]: [`PoseLine`] or
//! [`ServoPath`]) turns the three quadrics `F(t; s) = 0` of [`HiddenSystem`] into a homotopy.
//! [`track`] starts from the 8 solutions of [`hidden::solve`] at `s = 0` and follows them all,
//! in lockstep, by predictor-corrector continuation in complex arithmetic (normalised units):
//!
//! - **predictor**: Euler along the tangent `dt/ds = -J^{-1} dF/ds`, `J = dF/dt`, with `dF/ds`
//!   from the coefficient derivatives `dc/ds, dg_m/ds, dg_n/ds` by a forward difference
//!   (`eta = 1e-7`) — `F` is linear in the coefficients, so this is exact up to the difference;
//! - **corrector**: Newton on the three quadrics at the new `s`, at most
//!   [`TrackOptions::max_corrector_iterations`] steps, each step at most half the previous one;
//! - **step control**: a step is accepted when every corrector converges and every branch moved
//!   less than `0.45` times its distance to the nearest other branch at the start of the step
//!   (so no two branches can land on one root: no branch jumping); the step then grows
//!   (x2 after easy corrections) up to [`TrackOptions::max_step`]. Otherwise it is halved;
//!   below [`TrackOptions::min_step`] tracking fails with [`SolverError::NoConvergence`].
//!
//! Real starting solutions have zero imaginary parts and real coefficients, so complex
//! arithmetic keeps them exactly real: [`Branch::stayed_real`] is exact, not thresholded.
//! For the same reason the conjugate of a branch is a branch, to the bit: a branch that is the
//! exact conjugate of another one takes the conjugate of its tangent and correction instead of
//! computing them (complex branches come in such pairs, so this halves their cost).
//!
//! **Collisions.** On a real path, two solutions generically meet only at a fold: two real
//! solutions merge and leave as a complex-conjugate pair, or the reverse. This is a Type 2
//! singularity of the hidden robot on the path. It is detected with the holomorphic squared
//! separation `D(s) = sum_m (t_a,m - t_b,m)^2` of a real pair (`D > 0`) or a conjugate pair
//! (`D < 0`): `D` is smooth and simple at the fold, so its zero `s* = s - D / D'` is located
//! from the tangents, steps are refused when `D` changes sign, and the step is shortened
//! towards `s*`. Within [`TrackOptions::fold_window`] of `s*`, the pair is **continued past the
//! collision** along a small semicircle of the *upper* half of the complex `s` plane: to first
//! order `t_a,b = mid +/- d sqrt(s - s*)`, and the detour from `s* - delta` to `s* + delta` turns
//! the half separation `d` into `-i d`; Newton then corrects all 8 solutions at `s* + delta`.
//! Both branches get their [`Branch::collision_s`] (the first `s*` they meet) and the event is
//! listed in [`Track::collisions`]. Which member of the pair continues to which solution is
//! the convention of that detour (the other detour swaps them); for the branch of the real
//! robot the physical answer is the collision itself: the platform reaches a singularity.
//!
//! At `s = 1` the tracked solutions are matched one to one to [`hidden::solve`] at `s = 1`
//! ([`Branch::end_index`], [`Track::max_end_distance`]).

pub mod path;

pub use path::{ObservationPath, PoseLine, ServoPath};

use crate::error::{Result, SolverError};
use crate::hidden::{self, HiddenFk, HiddenSystem};
use crate::legs::LegTriple;
use crate::pose::Pose;
use crate::robot::Robot;
use num_complex::Complex64;

type C3 = [Complex64; 3];

/// Forward-difference step in `s` for `dF/ds`.
const DERIVATIVE_STEP: f64 = 1e-7;

/// Distance in `s` to a predicted collision under which a transversal crossing of two real
/// branches is jumped by the linear predictor (its error is second order in the distance).
const CROSSING_WINDOW: f64 = 1e-4;

/// Largest normalised distance between a tracked end point and its match among the solutions
/// of the end problem for the two to count as the same solution.
pub const END_MATCH_TOLERANCE: f64 = 1e-6;

/// Pose distance `|dp| + L angle` (m) under which a solution counts as a given pose.
pub const POSE_MATCH_TOLERANCE: f64 = 1e-6;

/// Settings of the continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackOptions {
    /// First step in `s`.
    pub initial_step: f64,
    /// Largest step in `s`.
    pub max_step: f64,
    /// Smallest step in `s` before tracking gives up.
    pub min_step: f64,
    /// Newton iterations allowed per corrector.
    pub max_corrector_iterations: usize,
    /// Cap on attempted steps (accepted and rejected).
    pub max_steps: usize,
    /// Distance in `s` to a fold at which a pair is continued past it (module docs).
    pub fold_window: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            initial_step: 0.1,
            max_step: 0.5,
            min_step: 1e-13,
            max_corrector_iterations: 7,
            max_steps: 100_000,
            fold_window: 1e-7,
        }
    }
}

/// Kind of a collision of two branches on a real path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CollisionKind {
    /// Two real solutions met and left as a complex-conjugate pair.
    RealToComplex,
    /// A complex-conjugate pair met on the real line and left as two real solutions.
    ComplexToReal,
    /// Two real solutions crossed each other transversally and went on, both real. This is
    /// what a pose line shows when it crosses a Type 2 singularity: the real robot's own pose
    /// is a smooth branch, so the other solution it meets passes through it.
    Crossing,
}

/// Two branches meeting at `s` (a Type 2 singularity of the hidden robot on the path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Where they met.
    pub s: f64,
    /// The two branches (indices into [`Track::branches`]).
    pub branches: [usize; 2],
    /// What happened.
    pub kind: CollisionKind,
}

/// One tracked solution, from a solution at `s = 0` to one at `s = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Branch {
    /// Line parameters `t` (m) at `s = 0`; the branch index is the index of this solution in
    /// [`Track::start`].
    pub start: C3,
    /// Tracked line parameters (m) at `s = 1` (`None` for a lost branch).
    pub end: Option<C3>,
    /// Index of the matching solution in [`Track::end`] (`None` for a lost branch, or when
    /// the end problem has fewer finite solutions).
    pub end_index: Option<usize>,
    /// Normalised distance between [`Branch::end`] and that solution (infinite if none).
    pub end_distance: f64,
    /// Real at `s = 0`.
    pub start_real: bool,
    /// Real at `s = 0` and all along the path.
    pub stayed_real: bool,
    /// Real at `s = 1`.
    pub end_real: bool,
    /// The first `s` where this branch met another one, if any.
    pub collision_s: Option<f64>,
    /// Where tracking stopped following this branch: two complex branches that meet near
    /// infinity (a singular point of the projective system) are not continued, and are
    /// reported here instead of being guessed. Real branches are never dropped.
    pub lost_s: Option<f64>,
}

/// All 8 solutions followed along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The observed legs.
    pub legs: LegTriple,
    /// The hidden forward model at `s = 0` (branch `b` starts at its solution `b`).
    pub start: HiddenFk,
    /// The hidden forward model at `s = 1`.
    pub end: HiddenFk,
    /// One branch per starting solution.
    pub branches: Vec<Branch>,
    /// Every collision met, in order of `s`.
    pub collisions: Vec<Collision>,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected (shortened) steps.
    pub rejected_steps: usize,
}

impl Track {
    /// The branch whose start solution is the real pose `pose` (within
    /// [`POSE_MATCH_TOLERANCE`]).
    pub fn branch_at(&self, pose: &Pose) -> Option<usize> {
        self.start
            .nearest_to(pose)
            .and_then(|(i, d)| (d <= POSE_MATCH_TOLERANCE).then_some(i))
    }

    /// The largest distance between a tracked end point and its matched end solution.
    pub fn max_end_distance(&self) -> f64 {
        self.branches.iter().fold(0.0, |m, b| m.max(b.end_distance))
    }

    /// Whether every branch that was followed to the end landed on its own solution of the
    /// end problem (one to one, all within [`END_MATCH_TOLERANCE`]). Lost branches
    /// ([`Branch::lost_s`]) are not counted; see [`Track::lost`].
    pub fn agrees_with_end_solve(&self) -> bool {
        let mut seen = vec![false; self.end.solutions.len()];
        for b in self.branches.iter().filter(|b| b.lost_s.is_none()) {
            match b.end_index {
                Some(e) if b.end_distance <= END_MATCH_TOLERANCE && !seen[e] => seen[e] = true,
                _ => return false,
            }
        }
        true
    }

    /// Number of branches not followed to the end.
    pub fn lost(&self) -> usize {
        self.branches.iter().filter(|b| b.lost_s.is_some()).count()
    }

    /// The pose at `s = 1` of a branch that ended real.
    pub fn end_pose(&self, branch: usize) -> Option<Pose> {
        let b = self.branches.get(branch)?;
        if !b.end_real {
            return None;
        }
        self.end.solutions[b.end_index?].pose
    }
}

fn check_options(o: &TrackOptions) -> Result<()> {
    let ok = o.min_step > 0.0
        && o.min_step <= o.initial_step
        && o.initial_step <= o.max_step
        && o.max_step <= 1.0
        && o.fold_window > 0.0
        && o.fold_window < 0.1
        && o.max_corrector_iterations >= 2
        && o.max_steps > 0;
    if !ok {
        return Err(SolverError::InvalidParameter(format!(
            "tracking options out of range: {o:?}"
        )));
    }
    Ok(())
}

/// `sum |a_m - b_m|^2`, square root.
fn dist(a: &C3, b: &C3) -> f64 {
    (0..3).map(|m| (a[m] - b[m]).norm_sqr()).sum::<f64>().sqrt()
}

fn is_real(t: &C3) -> bool {
    t.iter().all(|v| v.im == 0.0)
}

fn size(t: &C3) -> f64 {
    1.0 + t.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr().sqrt()))
}

/// Homogeneous coordinates `X = (x_0, x_1, x_2, x_3)`, `t_m = x_{m+1} / x_0`: branches are
/// tracked in complex projective space so that solutions may pass through infinity (the
/// octic loses degree when observed lines become parallel in the complex sense).
type C4 = [Complex64; 4];

fn zero() -> Complex64 {
    Complex64::new(0.0, 0.0)
}

fn norm4(x: &C4) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

fn real4(x: &C4) -> bool {
    x.iter().all(|v| v.im == 0.0)
}

/// `conj(X)`.
fn conj4(x: &C4) -> C4 {
    x.map(|v| v.conj())
}

/// For each point, the index of an earlier point that is its exact complex conjugate
/// (`x_c = conj(x_l)`, not real), if any; each earlier point serves at most one later one.
///
/// The quadrics have real coefficients and every operation of the predictor and the corrector
/// (complex products and sums, divisions by real norms, pivoting on `|a|^2`) commutes exactly
/// with conjugation in IEEE arithmetic, so the tangent and the corrected point of `x_c` are
/// the conjugates of those of `x_l`, to the bit: they are computed once.
fn conjugate_leaders(x: &[C4]) -> Vec<Option<usize>> {
    let mut leaders = vec![None; x.len()];
    let mut taken = vec![false; x.len()];
    for c in 0..x.len() {
        if real4(&x[c]) {
            continue;
        }
        let mate = (0..c).find(|&l| {
            !taken[l] && leaders[l].is_none() && (0..4).all(|m| x[l][m] == x[c][m].conj())
        });
        if let Some(l) = mate {
            leaders[c] = Some(l);
            taken[l] = true;
        }
    }
    leaders
}

/// `(1, t) / |(1, t)|`.
fn lift(t: &C3) -> C4 {
    let x = [Complex64::new(1.0, 0.0), t[0], t[1], t[2]];
    let n = norm4(&x);
    x.map(|v| v / n)
}

/// `t = (x_1, x_2, x_3) / x_0`, `None` near infinity (`|t| > 1e9`).
fn affine(x: &C4) -> Option<C3> {
    (x[0].norm_sqr().sqrt() > 1e-9 * norm4(x)).then(|| [x[1] / x[0], x[2] / x[0], x[3] / x[0]])
}

/// `dt/ds` from `X` and `dX/ds`.
fn affine_rate(x: &C4, xp: &C4) -> Option<C3> {
    (x[0].norm_sqr().sqrt() > 1e-9 * norm4(x)).then(|| {
        let inv = x[0].inv();
        std::array::from_fn(|m| (xp[m + 1] - x[m + 1] * xp[0] * inv) * inv)
    })
}

/// Chordal distance of two projective points (phases aligned): `|X^ - e^{i phi} Y^|`.
fn pdist(x: &C4, y: &C4) -> f64 {
    let ix = 1.0 / norm4(x);
    pdist_scaled(x, &x.map(|v| v * ix), y, 1.0 / norm4(y))
}

/// [`pdist`] with `X^ = X / |X|` and `1 / |Y|` given: `e^{i phi} = (Y^H X) / |Y^H X|`,
/// `|X^ - e^{i phi} Y / |Y||`.
fn pdist_scaled(x: &C4, xs: &C4, y: &C4, iy: f64) -> f64 {
    let mut dot = zero();
    for m in 0..4 {
        dot += y[m].conj() * x[m];
    }
    let dn = dot.norm_sqr().sqrt();
    let phase = if dn > 0.0 {
        dot * (iy / dn)
    } else {
        Complex64::new(iy, 0.0)
    };
    (0..4)
        .map(|m| (xs[m] - y[m] * phase).norm_sqr())
        .sum::<f64>()
        .sqrt()
}

/// The homogenised quadrics `F(X)`, their Jacobian (3x4) and `dF/ds` (with the coefficient
/// rates `dq`). For the pair `(m, n)`, with `X = (x_0, .., x_3)`, `x_m = X_{m+1}`, `x_n = X_{n+1}`:
///
/// `F = x_m^2 + x_n^2 - 2 c x_m x_n + 2 g_m x_m x_0 - 2 g_n x_n x_0 + k x_0^2`,
/// `dF/ds = -2 c' x_m x_n + 2 g_m' x_m x_0 - 2 g_n' x_n x_0`.
///
/// The ten monomials `x_a x_b` are formed once for the three quadrics (complex products are
/// exactly commutative, so this changes no bit).
#[inline]
fn homogeneous(sys: &HiddenSystem, dq: Option<&Dq>, x: &C4) -> ([Complex64; 3], [C4; 3], C3) {
    let mut p = [[zero(); 4]; 4];
    for a in 0..4 {
        for b in a..4 {
            p[a][b] = x[a] * x[b];
            p[b][a] = p[a][b];
        }
    }
    let mut f = [zero(); 3];
    let mut j = [[zero(); 4]; 3];
    let mut fs = [zero(); 3];
    for (q, &(m, n)) in hidden::system::PAIRS.iter().enumerate() {
        let qd = &sys.quadrics[q];
        let (m, n) = (m + 1, n + 1);
        let (x0, xm, xn) = (x[0], x[m], x[n]);
        f[q] = p[m][m] + p[n][n] - p[m][n] * (2.0 * qd.c) + p[m][0] * (2.0 * qd.gm)
            - p[n][0] * (2.0 * qd.gn)
            + p[0][0] * qd.k;
        j[q][m] = (xm - xn * qd.c + x0 * qd.gm) * 2.0;
        j[q][n] = (xn - xm * qd.c - x0 * qd.gn) * 2.0;
        j[q][0] = (xm * qd.gm - xn * qd.gn + x0 * qd.k) * 2.0;
        if let Some(dq) = dq {
            let [dc, dgm, dgn] = dq[q];
            fs[q] = p[m][n] * (-2.0 * dc) + p[m][0] * (2.0 * dgm) - p[n][0] * (2.0 * dgn);
        }
    }
    (f, j, fs)
}

/// Solves the complex 4x4 system `A y = b` by Gaussian elimination with partial pivoting
/// (in column `c`, the row of largest `|a_rc|^2`, the last one on ties), then back substitution
/// `y_r = (b_r - sum_{k > r} a_rk y_k) / a_rr`.
///
/// The augmented rows `[a_r0 .. a_r3 | b_r]` are eliminated column by column with the column
/// index a constant ([`eliminate`]), so that every loop unrolls; the complex operations are the
/// textbook ones in the textbook order, so the result does not depend on the unrolling.
/// `None` when a pivot is zero or NaN or the solution is not finite.
#[allow(clippy::needless_range_loop)]
fn solve4(a: &[C4; 4], b: &C4) -> Option<C4> {
    let mut m: [[Complex64; 5]; 4] =
        std::array::from_fn(|r| [a[r][0], a[r][1], a[r][2], a[r][3], b[r]]);
    let mut inv = [zero(); 4];
    eliminate::<0>(&mut m, &mut inv)?;
    eliminate::<1>(&mut m, &mut inv)?;
    eliminate::<2>(&mut m, &mut inv)?;
    eliminate::<3>(&mut m, &mut inv)?;
    let mut y = [zero(); 4];
    for r in (0..4).rev() {
        let mut acc = m[r][4];
        for k in r + 1..4 {
            acc -= m[r][k] * y[k];
        }
        y[r] = acc * inv[r];
    }
    y.iter().all(|v| v.is_finite()).then_some(y)
}

/// Column `C` of [`solve4`]: pivot, store `1 / a_CC`, eliminate below.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn eliminate<const C: usize>(m: &mut [[Complex64; 5]; 4], inv: &mut C4) -> Option<()> {
    let mut p = C;
    let mut best = m[C][C].norm_sqr();
    for r in C + 1..4 {
        let v = m[r][C].norm_sqr();
        if v >= best || v.is_nan() {
            (p, best) = (r, v);
        }
    }
    if best.is_nan() || best == 0.0 {
        return None;
    }
    if p != C {
        m.swap(C, p);
    }
    let pv = Complex64::new(m[C][C].re / best, -m[C][C].im / best);
    inv[C] = pv;
    for r in C + 1..4 {
        let f = m[r][C] * pv;
        if f.norm_sqr() == 0.0 {
            continue;
        }
        for k in C + 1..5 {
            let v = m[C][k];
            m[r][k] -= f * v;
        }
    }
    Some(())
}

/// The chart `a . X = 1` through `X`: `a = conj(X) / |X|^2` (real for a real `X`).
fn chart(x: &C4) -> C4 {
    let n2 = norm4(x).powi(2);
    x.map(|v| v.conj() / n2)
}

/// Newton on the homogenised quadrics plus the chart equation; `None` when a step fails to
/// contract or the cap is hit. Returns the point (normalised) and the iterations used.
fn newton(sys: &HiddenSystem, mut x: C4, a: &C4, max_iter: usize) -> Option<(C4, usize)> {
    let mut last = f64::INFINITY;
    for k in 1..=max_iter {
        let (f, j, _) = homogeneous(sys, None, &x);
        let mut g = zero();
        for m in 0..4 {
            g += a[m] * x[m];
        }
        let d = solve4(&[j[0], j[1], j[2], *a], &[f[0], f[1], f[2], g - 1.0])?;
        let mut step = 0.0f64;
        for m in 0..4 {
            x[m] -= d[m];
            step = step.max(d[m].norm_sqr().sqrt());
        }
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let sz = norm4(&x);
        let done = || {
            let n = sz;
            Some((x.map(|v| v / n), k))
        };
        // Converged: at the rounding level, or quadratic convergence evident with the next
        // step predicted there (error ~ step^2 / last).
        if step <= 1e-13 * sz || (k >= 2 && step <= 1e-5 * sz && step * step <= 1e-13 * sz * last) {
            return done();
        }
        if step > 0.5 * last {
            // Stagnation at the rounding level (an ill-conditioned Jacobian near a close pair)
            // is convergence when the residual is at rounding size.
            let (f, _, _) = homogeneous(sys, None, &x);
            let res = f.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr().sqrt())) / (sz * sz);
            return (step <= 1e-10 * sz || res <= 1e-14).then(done).flatten();
        }
        last = step;
    }
    None
}

/// `dX/ds` on the chart through `x`.
fn ptangent(sys: &HiddenSystem, dq: &Dq, x: &C4) -> Option<C4> {
    let (_, j, fs) = homogeneous(sys, Some(dq), x);
    let a = chart(x);
    solve4(&[j[0], j[1], j[2], a], &[-fs[0], -fs[1], -fs[2], zero()])
}

/// `dF/ds` coefficients per quadric: `(dc, dg_m, dg_n)`.
type Dq = [[f64; 3]; 3];

fn coefficient_rates(a: &HiddenSystem, b: &HiddenSystem, ds: f64) -> Dq {
    std::array::from_fn(|q| {
        let (x, y) = (&a.quadrics[q], &b.quadrics[q]);
        [(y.c - x.c) / ds, (y.gm - x.gm) / ds, (y.gn - x.gn) / ds]
    })
}

/// Holomorphic squared separation `sum (a - b)^2`, and its `s`-derivative.
fn separation(a: &C3, b: &C3, ta: &C3, tb: &C3) -> (Complex64, Complex64) {
    let mut d = zero();
    let mut dd = zero();
    for m in 0..3 {
        let x = a[m] - b[m];
        d += x * x;
        dd += x * (ta[m] - tb[m]) * 2.0;
    }
    (d, dd)
}

/// Whether two branches form a pair that can fold on a real path: both real, or complex
/// conjugates of each other.
fn foldable(a: &C3, b: &C3) -> bool {
    match (is_real(a), is_real(b)) {
        (true, true) => true,
        (false, false) => {
            let gap = dist(a, b);
            let conj: C3 = b.map(|v| v.conj());
            dist(a, &conj) <= 1e-3 * gap + 1e-12 * size(a)
        }
        _ => false,
    }
}

/// Affine views `(t, dt/ds)` of the finite branches.
type Views = Vec<Option<(C3, C3)>>;

/// The nearest fold ahead: `(delta = s* - s, a, b)` with `0 < delta <= horizon`.
#[allow(clippy::needless_range_loop)]
fn fold_ahead(v: &Views, horizon: f64) -> Option<(f64, usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for a in 0..v.len() {
        let Some((ta, pa)) = &v[a] else { continue };
        for b in a + 1..v.len() {
            let Some((tb, pb)) = &v[b] else { continue };
            if !foldable(ta, tb) {
                continue;
            }
            let (d, dd) = separation(ta, tb, pa, pb);
            if dd.re == 0.0 {
                continue;
            }
            let delta = -d.re / dd.re;
            if delta > 0.0 && delta <= horizon && best.is_none_or(|(x, _, _)| delta < x) {
                best = Some((delta, a, b));
            }
        }
    }
    best
}

/// Snaps a nearly real point onto the reals (after a complex-to-real collision).
fn snap(sys: &HiddenSystem, x: C4, max_iter: usize) -> Option<C4> {
    let im = x.iter().fold(0.0f64, |m, v| m.max(v.im.abs()));
    if im <= 1e-8 * norm4(&x) {
        // Rotate the common phase away first.
        let p = x.iter().fold(zero(), |acc, v| {
            if v.norm_sqr().sqrt() > acc.norm_sqr().sqrt() {
                *v
            } else {
                acc
            }
        });
        let ph = p.conj() / p.norm_sqr().sqrt();
        let r = x.map(|v| Complex64::new((v * ph).re, 0.0));
        newton(sys, r, &chart(&r), max_iter).map(|(x, _)| x)
    } else {
        None
    }
}

/// The state after continuing a pair past a collision.
struct Jump {
    x: Vec<C4>,
    s_star: f64,
    s_after: f64,
    sys: HiddenSystem,
    kind: CollisionKind,
}

/// Continues all branches from `s` past the collision of `a` and `b` predicted at
/// `s + delta` (fold estimate): first as a transversal crossing of two real branches (each
/// goes on along its tangent, real Newton must find both, distinct), else as a fold (the
/// upper-half-plane detour of the module docs).
#[allow(clippy::too_many_arguments)]
fn cross(
    x: &[C4],
    xp: &[C4],
    views: &Views,
    (a, b): (usize, usize),
    s: f64,
    delta: f64,
    system_at: &dyn Fn(f64) -> Result<HiddenSystem>,
    iters: usize,
    fold_window: f64,
) -> Result<Option<Jump>> {
    let n = x.len();
    let distinct = |y: &[C4]| (0..n).all(|c| (c + 1..n).all(|e| pdist(&y[c], &y[e]) > 1e-12));
    let advance = |dh: f64| -> Vec<C4> {
        (0..n)
            .map(|c| std::array::from_fn(|m| x[c][m] + xp[c][m] * dh))
            .collect()
    };
    let correct_all = |sys: &HiddenSystem, pred: &[C4]| -> Option<Vec<C4>> {
        (0..n)
            .map(|c| newton(sys, pred[c], &chart(&x[c]), iters).map(|(y, _)| y))
            .collect()
    };
    let (Some((ta, pa)), Some((tb, pb))) = (views[a], views[b]) else {
        return Err(SolverError::NoConvergence(
            "tracking: collision at infinity".into(),
        ));
    };
    // Transversal crossing of two real branches: closest approach of the linear motions.
    if is_real(&ta) && is_real(&tb) {
        let d: C3 = std::array::from_fn(|m| ta[m] - tb[m]);
        let dp: C3 = std::array::from_fn(|m| pa[m] - pb[m]);
        let dp2: f64 = dp.iter().map(|v| v.norm_sqr()).sum();
        let dd: f64 = (0..3).map(|m| (d[m] * dp[m].conj()).re).sum();
        let delta_c = -dd / dp2;
        if delta_c > 0.0 && delta_c <= 4.0 * delta && s + delta_c < 1.0 {
            let s_star = s + delta_c;
            let s_after = (s_star + delta_c).min(1.0);
            let sys = system_at(s_after)?;
            let dh = s_after - s;
            let mut pred = advance(dh);
            let pa_t: C3 = std::array::from_fn(|m| ta[m] + pa[m] * dh);
            let pb_t: C3 = std::array::from_fn(|m| tb[m] + pb[m] * dh);
            pred[a] = lift(&pa_t);
            pred[b] = lift(&pb_t);
            if let Some(next) = correct_all(&sys, &pred) {
                let gap = pdist(&next[a], &next[b]);
                let on_own = pdist(&next[a], &pred[a]) < 0.25 * gap
                    && pdist(&next[b], &pred[b]) < 0.25 * gap;
                if on_own && real4(&next[a]) && real4(&next[b]) && distinct(&next) {
                    return Ok(Some(Jump {
                        x: next,
                        s_star,
                        s_after,
                        sys,
                        kind: CollisionKind::Crossing,
                    }));
                }
            }
        }
    }
    // Fold: the pair turns through the complex plane (only close to it: the square-root
    // model of the detour is first order).
    if delta > fold_window {
        return Ok(None);
    }
    let s_star = s + delta;
    let s_after = (s_star + delta).min(1.0);
    let sys = system_at(s_after)?;
    let dh = s_after - s;
    let mut pred = advance(dh);
    let scale = ((s_after - s_star) / delta).max(0.0).sqrt();
    let minus_i = Complex64::new(0.0, -1.0);
    let mut qa = [zero(); 3];
    let mut qb = [zero(); 3];
    for m in 0..3 {
        let mid = (ta[m] + tb[m]) * 0.5 + (pa[m] + pb[m]) * (0.5 * dh);
        let half = (ta[m] - tb[m]) * 0.5 * minus_i * scale;
        qa[m] = mid + half;
        qb[m] = mid - half;
    }
    let was_real = is_real(&ta);
    pred[a] = lift(&qa);
    pred[b] = lift(&qb);
    let mut next: Option<Vec<C4>> = (0..n)
        .map(|c| {
            let ch = if c == a || c == b {
                chart(&pred[c])
            } else {
                chart(&x[c])
            };
            newton(&sys, pred[c], &ch, iters).map(|(y, _)| y)
        })
        .collect();
    if let Some(y) = next.as_mut()
        && !was_real
    {
        // A conjugate pair became real: put it exactly on the reals.
        for c in [a, b] {
            match snap(&sys, y[c], iters) {
                Some(r) => y[c] = r,
                None => {
                    next = None;
                    break;
                }
            }
        }
    }
    // The pair must come out as far apart as it went in (the detour keeps |d|).
    let separated = |y: &[C4]| pdist(&y[a], &y[b]) > 0.5 * pdist(&lift(&ta), &lift(&tb)) * scale;
    match next {
        Some(y) if distinct(&y) && separated(&y) => Ok(Some(Jump {
            x: y,
            s_star,
            s_after,
            sys,
            kind: if was_real {
                CollisionKind::RealToComplex
            } else {
                CollisionKind::ComplexToReal
            },
        })),
        _ => Err(SolverError::NoConvergence(format!(
            "tracking: could not continue branches {} and {} past their collision at \
             s = {s_star:.9}",
            a + 1,
            b + 1
        ))),
    }
}

/// What the branches met on the way (indexed by branch, not by position in the state).
struct Events {
    /// [`Branch::stayed_real`].
    stayed_real: Vec<bool>,
    /// [`Branch::collision_s`].
    collision_s: Vec<Option<f64>>,
    /// [`Track::collisions`].
    collisions: Vec<Collision>,
}

impl Events {
    /// Continues past the collision of the branches `pair` that `jump` went through: records
    /// it (their first collision is `s*`; they stay real only through a crossing of two real
    /// branches) and returns the state after it, `(X, s_after, system, next step)` with the
    /// next step `growth (s_after - s*)`, at least `min_step`.
    fn pass(
        &mut self,
        pair: [usize; 2],
        jump: Jump,
        growth: f64,
        min_step: f64,
    ) -> (Vec<C4>, f64, HiddenSystem, f64) {
        for c in pair {
            self.stayed_real[c] &= jump.kind == CollisionKind::Crossing;
            self.collision_s[c].get_or_insert(jump.s_star);
        }
        self.collisions.push(Collision {
            s: jump.s_star,
            branches: pair,
            kind: jump.kind,
        });
        let h = (growth * (jump.s_after - jump.s_star)).max(min_step);
        (jump.x, jump.s_after, jump.sys, h)
    }
}

fn closest_pair(x: &[C4]) -> (usize, usize) {
    let (mut a, mut b, mut best) = (0, 1, f64::INFINITY);
    for c in 0..x.len() {
        for e in c + 1..x.len() {
            let d = pdist(&x[c], &x[e]);
            if d < best {
                (a, b, best) = (c, e, d);
            }
        }
    }
    (a, b)
}

/// Continues all branches past the meeting of the closest pair `(a, b)` (chordal distance)
/// when neither a fold nor the affine crossing test applies — typically two complex branches
/// passing each other at infinity: each goes on along its own tangent to `s* + jump`, and the
/// result is kept only if Newton lands every branch next to its own prediction.
#[allow(clippy::needless_range_loop)]
fn cross_any(
    x: &[C4],
    xp: &[C4],
    s: f64,
    system_at: &dyn Fn(f64) -> Result<HiddenSystem>,
    iters: usize,
) -> Option<Jump> {
    let n = x.len();
    let (a, b) = closest_pair(x);
    let mut dot = zero();
    for m in 0..4 {
        dot += x[b][m].conj() * x[a][m];
    }
    let ph = if dot.norm_sqr().sqrt() > 0.0 {
        dot / dot.norm_sqr().sqrt()
    } else {
        Complex64::new(1.0, 0.0)
    };
    let d: C4 = std::array::from_fn(|m| x[a][m] - x[b][m] * ph);
    let dp: C4 = std::array::from_fn(|m| xp[a][m] - xp[b][m] * ph);
    let dp2: f64 = dp.iter().map(|v| v.norm_sqr()).sum();
    let dd: f64 = (0..4).map(|m| (d[m] * dp[m].conj()).re).sum();
    let s_star = s + (-dd / dp2).max(0.0);
    for jump in [1e-4, 1e-5, 1e-3, 1e-6] {
        let s_after = (s_star + jump).min(1.0);
        if s_after <= s {
            continue;
        }
        let Ok(sys) = system_at(s_after) else {
            continue;
        };
        let dh = s_after - s;
        let pred: Vec<C4> = (0..n)
            .map(|c| std::array::from_fn(|m| x[c][m] + xp[c][m] * dh))
            .collect();
        let Some(next): Option<Vec<C4>> = (0..n)
            .map(|c| newton(&sys, pred[c], &chart(&x[c]), iters).map(|(y, _)| y))
            .collect()
        else {
            continue;
        };
        let ok = (0..n).all(|c| {
            let gap = (0..n)
                .filter(|&e| e != c)
                .map(|e| pdist(&next[c], &next[e]))
                .fold(f64::INFINITY, f64::min);
            pdist(&next[c], &pred[c]) < 0.25 * gap && real4(&next[c]) == real4(&x[c])
        });
        if ok {
            return Some(Jump {
                x: next,
                s_star,
                s_after,
                sys,
                kind: CollisionKind::Crossing,
            });
        }
    }
    None
}

/// Tracks all solutions of the hidden forward model along `path` (module docs).
///
/// Fails when the observation at `s = 0` is singular (coincident solutions or solutions at
/// infinity: there is no well-defined set of 8 branches to start from), when the path cannot
/// be evaluated, or when the step size underflows ([`SolverError::NoConvergence`]).
///
/// ```
/// use legsight_solver::{LegTriple, Pose, Robot, track};
/// let robot = Robot::deltalab();
/// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
/// let (from, to) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let path = track::PoseLine::new(&robot, legs, from, to).unwrap();
/// let tr = track::track(&robot, &path, &track::TrackOptions::default()).unwrap();
/// assert_eq!(tr.branches.len(), 8);
/// assert!(tr.agrees_with_end_solve());
/// ```
pub fn track(robot: &Robot, path: &dyn ObservationPath, options: &TrackOptions) -> Result<Track> {
    check_options(options)?;
    let legs = path.legs();
    let system_at =
        |s: f64| -> Result<HiddenSystem> { HiddenSystem::new(robot, legs, &path.directions(s)?) };
    let start = hidden::solve(robot, legs, &path.directions(0.0)?)?;
    if start.clustered || start.at_infinity > 0 {
        return Err(SolverError::Degenerate(format!(
            "the observation at the start of the path is singular for legs {legs} \
             ({} solutions at infinity, coincident solutions: {}): no 8 distinct branches to track",
            start.at_infinity, start.clustered
        )));
    }
    let end = hidden::solve(robot, legs, &path.directions(1.0)?)?;
    let l = robot.scale();
    let n = start.solutions.len();
    let mut x: Vec<C4> = start
        .solutions
        .iter()
        .map(|s| lift(&s.t.map(|v| v / l)))
        .collect();
    let start_real: Vec<bool> = x.iter().map(real4).collect();
    let mut events = Events {
        stayed_real: start_real.clone(),
        collision_s: vec![None; n],
        collisions: Vec::new(),
    };
    let mut sys = start.system.clone();
    let (mut s, mut h) = (0.0f64, options.initial_step);
    let (mut steps, mut rejected) = (0usize, 0usize);
    let iters = options.max_corrector_iterations;
    let mut next = vec![[zero(); 4]; n];
    let mut gaps = vec![0.0; n];
    // Positions in `x` -> branch indices; branches stopped near infinity.
    let mut ids: Vec<usize> = (0..n).collect();
    let mut lost: Vec<Option<f64>> = vec![None; n];

    while s < 1.0 {
        let n = x.len();
        if steps + rejected >= options.max_steps {
            return Err(SolverError::NoConvergence(format!(
                "tracking: more than {} steps at s = {s:.6}",
                options.max_steps
            )));
        }
        // Tangents at s.
        let (se, sign) = if s + DERIVATIVE_STEP <= 1.0 {
            (s + DERIVATIVE_STEP, 1.0)
        } else {
            (s - DERIVATIVE_STEP, -1.0)
        };
        let dq = coefficient_rates(&sys, &system_at(se)?, sign * DERIVATIVE_STEP);
        // A branch that is the exact conjugate of an earlier one gets the conjugate tangent
        // and correction (`conjugate_leaders`).
        let leaders = conjugate_leaders(&x);
        let mut xp: Vec<C4> = Vec::with_capacity(n);
        for (c, p) in x.iter().enumerate() {
            let t = match leaders[c] {
                Some(l) => conj4(&xp[l]),
                None => ptangent(&sys, &dq, p).ok_or_else(|| {
                    SolverError::NoConvergence(format!(
                        "tracking: singular Jacobian on a branch at s = {s:.9}"
                    ))
                })?,
            };
            xp.push(t);
        }
        // Collisions are located in affine coordinates, for branches not too far out.
        let views: Views = (0..n)
            .map(|c| {
                (x[c][0].norm_sqr().sqrt() > 1e-4 * norm4(&x[c]))
                    .then(|| affine(&x[c]).zip(affine_rate(&x[c], &xp[c])))
                    .flatten()
            })
            .collect();
        gaps.iter_mut().for_each(|g| *g = f64::INFINITY);
        let inv: Vec<f64> = x.iter().map(|p| 1.0 / norm4(p)).collect();
        for a in 0..n {
            let xs = x[a].map(|v| v * inv[a]);
            for b in a + 1..n {
                let d = pdist_scaled(&x[a], &xs, &x[b], inv[b]);
                gaps[a] = gaps[a].min(d);
                gaps[b] = gaps[b].min(d);
            }
        }
        let mut h_try = h.min(1.0 - s);
        let mut s1 = s + h_try;
        if 1.0 - s1 < 1e-15 {
            s1 = 1.0;
            h_try = 1.0 - s;
        }
        // A collision ahead within the step and close enough: continue the pair past it.
        if let Some((delta, a, b)) = fold_ahead(&views, h_try.max(CROSSING_WINDOW).min(1.0 - s))
            && delta <= CROSSING_WINDOW
            && let Some(jump) = cross(
                &x,
                &xp,
                &views,
                (a, b),
                s,
                delta,
                &system_at,
                iters,
                options.fold_window,
            )?
        {
            (x, s, sys, h) = events.pass([ids[a], ids[b]], jump, 4.0, options.min_step);
            steps += 1;
            continue;
        }
        let sys1 = system_at(s1)?;
        let mut ok = true;
        let mut worst = 0usize;
        for a in 0..n {
            let corrected = match leaders[a] {
                Some(l) => Some((conj4(&next[l]), 0)),
                None => {
                    let pred: C4 = std::array::from_fn(|m| x[a][m] + xp[a][m] * h_try);
                    newton(&sys1, pred, &chart(&x[a]), iters)
                }
            };
            match corrected {
                Some((y, k)) if pdist(&y, &x[a]) < 0.45 * gaps[a] => {
                    next[a] = y;
                    worst = worst.max(k);
                }
                _ => {
                    ok = false;
                    break;
                }
            }
        }
        if ok {
            // Refuse steps across a fold (a foldable pair whose squared separation changed sign).
            'pairs: for a in 0..n {
                let Some((ta, pa)) = &views[a] else { continue };
                for b in a + 1..n {
                    let Some((tb, pb)) = &views[b] else { continue };
                    if foldable(ta, tb) {
                        let (Some(na), Some(nb)) = (affine(&next[a]), affine(&next[b])) else {
                            continue;
                        };
                        let d0 = separation(ta, tb, pa, pb).0.re;
                        let d1 = separation(&na, &nb, pa, pb).0.re;
                        if d0 * d1 <= 0.0 {
                            ok = false;
                            break 'pairs;
                        }
                    }
                }
            }
        }
        if ok {
            std::mem::swap(&mut x, &mut next);
            sys = sys1;
            s = s1;
            steps += 1;
            h = match worst {
                0..=3 => (h_try * 2.0).min(options.max_step),
                4 => h_try,
                _ => h_try * 0.7,
            }
            .max(options.min_step);
            continue;
        }
        rejected += 1;
        h = match fold_ahead(&views, h_try) {
            // Approach the fold geometrically: land at a tenth of the remaining distance.
            Some((delta, _, _)) => (0.9 * delta).min(0.5 * h_try),
            None => 0.5 * h_try,
        };
        if h < 1e-10
            && let Some(jump) = cross_any(&x, &xp, s, &system_at, iters)
        {
            let (a, b) = closest_pair(&x);
            (x, s, sys, h) = events.pass([ids[a], ids[b]], jump, 1.0, options.min_step);
            steps += 1;
            continue;
        }
        if h < options.min_step {
            // Two complex branches meeting near infinity: stop following them (reported as
            // lost) rather than guess their continuation.
            let (a, b) = closest_pair(&x);
            let far = |c: usize| x[c][0].norm_sqr().sqrt() < 1e-3 * norm4(&x[c]) && !real4(&x[c]);
            if far(a) && far(b) {
                for c in [b, a] {
                    lost[ids[c]] = Some(s);
                    x.remove(c);
                    ids.remove(c);
                }
                next.truncate(x.len());
                gaps.truncate(x.len());
                h = 1e-6;
                continue;
            }
            return Err(SolverError::NoConvergence(format!(
                "tracking: step size underflow at s = {s:.12} (solutions meeting away from a \
                 simple fold or crossing)"
            )));
        }
    }
    let t: Vec<C3> = x
        .iter()
        .map(|p| affine(p).unwrap_or([Complex64::new(f64::MAX, 0.0); 3]))
        .collect();
    // Match the tracked end points to the end solutions, one to one, nearest pairs first.
    let targets: Vec<C3> = end.solutions.iter().map(|e| e.t.map(|v| v / l)).collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(t.len() * targets.len());
    for (a, p) in t.iter().enumerate() {
        for (e, y) in targets.iter().enumerate() {
            pairs.push((dist(p, y) / size(y), a, e));
        }
    }
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut match_of: Vec<Option<(usize, f64)>> = vec![None; n];
    let mut used = vec![false; targets.len()];
    for (d, a, e) in pairs {
        if match_of[ids[a]].is_none() && !used[e] {
            match_of[ids[a]] = Some((e, d));
            used[e] = true;
        }
    }
    let mut end_t: Vec<Option<C3>> = vec![None; n];
    for (a, p) in t.iter().enumerate() {
        end_t[ids[a]] = Some(*p);
    }
    let branches = (0..n)
        .map(|a| {
            let (end_index, end_distance) = match match_of[a] {
                Some((e, d)) => (Some(e), d),
                None => (None, f64::INFINITY),
            };
            let end_real = end_index
                .is_some_and(|e| end.solutions[e].real && end_distance <= END_MATCH_TOLERANCE);
            Branch {
                start: start.solutions[a].t,
                end: end_t[a].map(|p| p.map(|v| v * l)),
                end_index,
                end_distance,
                start_real: start_real[a],
                stayed_real: events.stayed_real[a],
                end_real,
                collision_s: events.collision_s[a],
                lost_s: lost[a],
            }
        })
        .collect();
    Ok(Track {
        legs,
        start,
        end,
        branches,
        collisions: events.collisions,
        steps,
        rejected_steps: rejected,
    })
}

/// Which observation path a motion follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathKind {
    /// The straight pose line ([`PoseLine`]).
    PoseLine,
    /// The path of the ideal controller with gain `lambda` ([`ServoPath`]).
    Servo {
        /// Gain (1/s): only converts `s` into time.
        lambda: f64,
    },
}

/// Where the branch of the real start pose goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Destination {
    /// It ends at the desired pose.
    Goal,
    /// It ends at another real assembly mode of the hidden robot at the goal observation.
    OtherAssemblyMode {
        /// Index of that solution in [`Track::end`].
        end_index: usize,
        /// Its pose.
        pose: Pose,
    },
    /// It meets another branch first: the platform reaches a Type 2 singularity of the hidden
    /// robot at `s`.
    Singularity {
        /// Where.
        s: f64,
    },
}

/// The prediction of a motion by continuation ([`predict_motion`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionPrediction {
    /// The full continuation.
    pub track: Track,
    /// The branch of the real start pose.
    pub start_branch: usize,
    /// Where it goes.
    pub destination: Destination,
    /// The pose at the end of that branch, when it ended real.
    pub end_pose: Option<Pose>,
    /// Whether the branch ends at the desired pose without meeting a singularity.
    pub reaches_goal: bool,
    /// For a servo path: the time (s) at which the ideal controller meets the first collision
    /// of the start branch.
    pub collision_time: Option<f64>,
}

/// Predicts where a motion from `from` to `to` leads the real robot when its legs `legs` are
/// observed: tracks all branches along the path `kind` and follows the one of `from`.
///
/// ```
/// use legsight_solver::{LegTriple, Pose, Robot, track};
/// let robot = Robot::deltalab();
/// let (from, to) = (Pose::from_position(0.0, 0.0, 0.3), Pose::from_position(-0.1, 0.1, 0.3));
/// let kind = track::PathKind::Servo { lambda: 5.0 };
/// let legs = LegTriple::from_one_based([2, 3, 6]).unwrap();
/// let p = track::predict_motion(&robot, legs, &from, &to, kind, &Default::default()).unwrap();
/// assert!(p.reaches_goal);
/// // Legs {1, 2, 4}: the start pose meets a Type 2 singularity 1 ms into the ideal motion.
/// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
/// let p = track::predict_motion(&robot, legs, &from, &to, kind, &Default::default()).unwrap();
/// assert!(matches!(p.destination, track::Destination::Singularity { .. }));
/// ```
pub fn predict_motion(
    robot: &Robot,
    legs: LegTriple,
    from: &Pose,
    to: &Pose,
    kind: PathKind,
    options: &TrackOptions,
) -> Result<MotionPrediction> {
    let (track, time): (Track, Option<ServoPath>) = match kind {
        PathKind::PoseLine => {
            let path = PoseLine::new(robot, legs, *from, *to)?;
            (track(robot, &path, options)?, None)
        }
        PathKind::Servo { lambda } => {
            let path = ServoPath::between_poses(robot, legs, from, to, lambda)?;
            (track(robot, &path, options)?, Some(path))
        }
    };
    let start_branch = track.branch_at(from).ok_or_else(|| {
        SolverError::NoConvergence(format!(
            "the start pose {from} is not among the hidden-robot solutions at the start"
        ))
    })?;
    let b = track.branches[start_branch];
    let end_pose = track.end_pose(start_branch);
    let goal_index = track
        .end
        .nearest_to(to)
        .and_then(|(i, d)| (d <= POSE_MATCH_TOLERANCE).then_some(i));
    let destination = match (b.collision_s, end_pose) {
        (Some(s), _) => Destination::Singularity { s },
        (None, Some(_)) if b.end_index == goal_index => Destination::Goal,
        (None, Some(pose)) => Destination::OtherAssemblyMode {
            end_index: b.end_index.unwrap_or(0),
            pose,
        },
        (None, None) => {
            return Err(SolverError::NoConvergence(
                "the start branch ended complex without a detected collision".into(),
            ));
        }
    };
    let collision_time = match (&time, b.collision_s) {
        (Some(p), Some(s)) => Some(p.time_of(s)),
        _ => None,
    };
    Ok(MotionPrediction {
        reaches_goal: destination == Destination::Goal,
        track,
        start_branch,
        destination,
        end_pose,
        collision_time,
    })
}

#[cfg(test)]
mod tests;
