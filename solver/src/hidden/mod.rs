//! The forward geometric model of the hidden 3-UPS robot (the paper's eq. 14; docs/solver.md).
//!
//! Given three observed legs and their directions `u_m`, find every platform pose whose three
//! platform points lie on the observed lines `A_m + t_m u_m` ([`system`]): eliminate to a
//! univariate octic (`octic`), find its 8 complex roots, back-substitute rationally, polish by
//! Newton on the three quadrics (`polish`) and rebuild the pose of each real solution
//! ([`crate::rigid`]).
//!
//! **Root finders.** The roots come first from Laguerre's method with deflation
//! ([`crate::roots::laguerre`], the fast one); when it fails or its solutions do not pass the
//! checks below (a lost or duplicated solution, a Newton run that does not converge), the same
//! elimination is solved again with the eigenvalues of the balanced companion matrix
//! ([`crate::roots::companion`]), and every recovery step below uses the eigensolver.
//! [`RootFinder::Companion`] ([`solve_with`]) skips the fast attempt. How often each path is
//! taken on random instances is in docs/solver.md.
//!
//! **Degenerate observations.** When the octic vanishes identically (every coefficient at its
//! rounding-noise floor), every value of the eliminated unknown extends to a solution: the
//! three quadrics have a curve of solutions (e.g. three parallel directions from a geometry
//! where the platform can slide along them). [`HiddenFk::degenerate`] says so, with no
//! solution listed.
//!
//! **Clustered projections.** Distinct solutions can have nearly equal `t_e` while their other
//! unknowns differ widely; the octic in double precision then cannot separate them, back
//! substitution lands in the wrong basin and two polished solutions coincide while a real
//! solution is lost. [`solve`] detects this (coincident polished solutions, or a Newton run
//! that does not converge) and recovers by eliminating towards the other two unknowns of the
//! triple and pooling the distinct solutions of the three eliminations. When no elimination
//! separates them, the solutions are genuinely (nearly) coincident — a Type 2 singularity of the
//! hidden robot — and the result says so ([`HiddenFk::clustered`], small [`HiddenSolution::rcond`]).

pub mod certified;
pub(crate) mod octic;
pub(crate) mod polish;
pub(crate) mod projective;
pub mod redundant;
pub mod system;

use crate::error::{Result, SolverError};
use crate::kinematics::inverse;
use crate::legs::LegTriple;
use crate::poly::{Mag, Poly};
use crate::pose::Pose;
use crate::rigid::TriangleFrame;
use crate::robot::Robot;
use crate::roots::{RootFinder, companion, laguerre};
pub use certified::{CertifiedFk, NotCertified, SolutionCertificate, certify};
use nalgebra::Vector3;
use num_complex::Complex64;
use octic::Elimination;
use polish::l1;
use polish::{PROJECTIVE_THRESHOLD, Polished, polish, polish_projective, polish_real};
pub use system::{HiddenInput, HiddenSystem, Quadric};

/// Bezout bound of three quadrics: the number of solutions counted in complex projective space.
pub const BEZOUT_BOUND: usize = 8;

/// Relative imaginary size under which a polished solution counts as real.
pub const REAL_TOLERANCE: f64 = 1e-7;

/// Distance (normalised units, relative) under which two polished solutions count as one.
pub(crate) const COINCIDENCE_TOLERANCE: f64 = 1e-8;

/// Bound factor `gamma` on the rounding error of an octic coefficient computed in `f64`,
/// relative to its magnitude `sum |terms|` ([`crate::poly::Mag`]): `|err_k| <= gamma M_k`.
pub(crate) const OCTIC_GAMMA: f64 = 64.0 * f64::EPSILON;

/// Relative coefficient error `gamma M_k / |c_k|` above which the octic is recomputed in
/// double-double arithmetic (cancellation, e.g. nearly coplanar directions, which push
/// solutions towards infinity).
pub(crate) const EXTENDED_THRESHOLD: f64 = 1e-4;

/// Newton iterations allowed in polishing.
const POLISH_ITERATIONS: usize = 20;

/// One solution of the hidden forward model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HiddenSolution {
    /// Line parameters `t_m` (m) of the three platform points, `B_m = A_m + t_m u_m`.
    pub t: [Complex64; 3],
    /// Real solution (imaginary parts below [`REAL_TOLERANCE`], then polished as real).
    pub real: bool,
    /// Real with every `t_m > 0` and, when the robot has a leg range, every `t_m` in it.
    pub physical: bool,
    /// The platform pose of a real solution.
    pub pose: Option<Pose>,
    /// Largest relative residual of the three quadrics ([`HiddenSystem::residual`]).
    pub residual: f64,
    /// Reciprocal condition number of the quadrics' Jacobian at the solution (0 = singular).
    pub rcond: f64,
    /// Whether Newton polishing converged to the rounding level.
    pub converged: bool,
}

impl HiddenSolution {
    /// The real parts of `t` (m).
    pub fn t_real(&self) -> [f64; 3] {
        self.t.map(|v| v.re)
    }
}

/// All solutions of one hidden forward problem.
#[derive(Debug, Clone, PartialEq)]
pub struct HiddenFk {
    /// The observed legs.
    pub legs: LegTriple,
    /// The finite solutions: real ones first (physical first), then complex ones in conjugate
    /// pairs. Normally [`BEZOUT_BOUND`] of them.
    pub solutions: Vec<HiddenSolution>,
    /// Solutions at infinity (the octic lost degree: nearly parallel lines).
    pub at_infinity: usize,
    /// Index (0..3, in the triple) of the unknown the octic was eliminated towards.
    pub elimination: usize,
    /// Whether the first elimination failed and other eliminations were needed.
    pub recovered: bool,
    /// Whether coincident solutions remained after all eliminations (a double root: Type 2
    /// singularity of the hidden robot, or numerically indistinguishable solutions).
    pub clustered: bool,
    /// `Some(reason)` when the three quadrics have a positive-dimensional solution set (e.g.
    /// three parallel observed directions from a consistent geometry: the platform slides
    /// along them); `solutions` is then empty and no solution count is meaningful.
    pub degenerate: Option<String>,
    /// The problem that was solved (normalised units).
    pub system: HiddenSystem,
}

impl HiddenFk {
    /// Number of real solutions.
    pub fn n_real(&self) -> usize {
        self.solutions.iter().filter(|s| s.real).count()
    }

    /// The real solutions.
    pub fn real_solutions(&self) -> impl Iterator<Item = &HiddenSolution> {
        self.solutions.iter().filter(|s| s.real)
    }

    /// The real solution whose pose is nearest to `pose`, with its distance
    /// `|dp| + L * angle` (m).
    pub fn nearest_to(&self, pose: &Pose) -> Option<(usize, f64)> {
        self.solutions
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                s.pose.map(|p| {
                    (
                        i,
                        p.distance_to(pose) + self.system.scale * p.angle_to(pose),
                    )
                })
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// Solves the hidden forward model for observed `directions` of the legs `legs`.
///
/// ```
/// use legsight_solver::{hidden, kinematics, LegTriple, Pose, Robot};
/// let robot = Robot::deltalab();
/// let goal = Pose::from_position(-0.1, 0.1, 0.3);
/// let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
/// let u = kinematics::inverse(&robot, &goal).unwrap().directions;
/// let fk = hidden::solve(&robot, legs, &legs.0.map(|i| u[i])).unwrap();
/// assert_eq!(fk.solutions.len(), 8);
/// assert_eq!(fk.n_real(), 2);
/// ```
pub fn solve(robot: &Robot, legs: LegTriple, directions: &[Vector3<f64>; 3]) -> Result<HiddenFk> {
    solve_with(robot, legs, directions, RootFinder::default())
}

/// [`solve`] with a chosen root finder for the octic ([`RootFinder::Companion`] skips the fast
/// Laguerre attempt; both then share the same checks and recovery).
pub fn solve_with(
    robot: &Robot,
    legs: LegTriple,
    directions: &[Vector3<f64>; 3],
    finder: RootFinder,
) -> Result<HiddenFk> {
    let system = HiddenSystem::new(robot, legs, directions)?;
    solve_system(robot, system, finder)
}

/// Solves the hidden forward model for the leg directions that the real robot shows at `pose`
/// (inverse kinematics, then [`solve`]).
pub fn solve_at_pose(robot: &Robot, legs: LegTriple, pose: &Pose) -> Result<HiddenFk> {
    solve_at_pose_with(robot, legs, pose, RootFinder::default())
}

/// [`solve_at_pose`] with a chosen root finder ([`solve_with`]).
pub fn solve_at_pose_with(
    robot: &Robot,
    legs: LegTriple,
    pose: &Pose,
    finder: RootFinder,
) -> Result<HiddenFk> {
    let state = inverse(robot, pose)?;
    solve_with(robot, legs, &legs.0.map(|i| state.directions[i]), finder)
}

/// Candidate solutions of one elimination: at most one per octic root, kept on the stack.
#[derive(Clone, Copy)]
struct Attempt {
    sols: [Polished; BEZOUT_BOUND],
    n: usize,
    at_infinity: usize,
    ok: bool,
    /// The octic vanished identically (every coefficient at its noise floor): the quadrics
    /// have a curve of solutions.
    vanishes: bool,
}

impl Attempt {
    /// A placeholder candidate (a constant, so that the array is filled in place).
    const NONE: Polished = Polished {
        t: [Complex64::new(0.0, 0.0); 3],
        converged: false,
        rcond: 0.0,
    };

    /// No candidate yet.
    fn empty(at_infinity: usize) -> Self {
        Self {
            sols: [Self::NONE; BEZOUT_BOUND],
            n: 0,
            at_infinity,
            ok: false,
            vanishes: false,
        }
    }

    /// The candidates.
    fn sols(&self) -> &[Polished] {
        &self.sols[..self.n]
    }
}

/// Whether two solutions coincide: `max_m |a_m - b_m|_1 <= tol (1 + max |t|_1)`.
fn coincide(a: &[Complex64; 3], b: &[Complex64; 3]) -> bool {
    let size = 1.0 + a.iter().chain(b).fold(0.0f64, |m, v| m.max(l1(*v)));
    (0..3).all(|m| l1(a[m] - b[m]) <= COINCIDENCE_TOLERANCE * size)
}

/// Whether two of the solutions coincide ([`coincide`] for every pair, each solution's size
/// computed once, the first unknown compared first), after a screen that rules out the common
/// case at a fixed cost.
fn has_coincident(sols: &[Polished]) -> bool {
    let n = sols.len();
    if n > BEZOUT_BOUND {
        return (0..n).any(|i| (i + 1..n).any(|j| coincide(&sols[i].t, &sols[j].t)));
    }
    let mut size = [0.0f64; BEZOUT_BOUND];
    // The first unknowns, padded with values that are near nothing.
    let (mut x, mut y) = ([f64::INFINITY; BEZOUT_BOUND], [0.0f64; BEZOUT_BOUND]);
    for (i, p) in sols.iter().enumerate() {
        size[i] = p.t.iter().fold(0.0f64, |m, v| m.max(l1(*v)));
        (x[i], y[i]) = (p.t[0].re, p.t[0].im);
    }
    // Screen: two solutions coincide only if their first unknowns are within the largest
    // tolerance. Branch-free over all pairs (a fixed number of operations, no early exit to
    // mispredict); no pair passes in the common case, and then nothing else is compared.
    let largest = COINCIDENCE_TOLERANCE * (1.0 + size.iter().fold(0.0f64, |m, v| m.max(*v)));
    let mut near = false;
    for i in 0..BEZOUT_BOUND {
        for j in i + 1..BEZOUT_BOUND {
            near |= (x[i] - x[j]).abs() + (y[i] - y[j]).abs() <= largest;
        }
    }
    if !near {
        return false;
    }
    for i in 0..n {
        for j in i + 1..n {
            let tol = COINCIDENCE_TOLERANCE * (1.0 + size[i].max(size[j]));
            let (a, b) = (&sols[i].t, &sols[j].t);
            if (0..3).all(|m| l1(a[m] - b[m]) <= tol) {
                return true;
            }
        }
    }
    false
}

/// Snaps a nearly real polished solution onto the reals and re-polishes it there (in place:
/// the solution is not copied when it stays as it is).
fn snap_real(sys: &HiddenSystem, p: &mut Polished) {
    if p.t.iter().all(|v| v.im == 0.0) {
        return;
    }
    let size = 1.0 + p.t.iter().fold(0.0f64, |m, v| m.max(l1(*v)));
    let im = p.t.iter().fold(0.0f64, |m, v| m.max(v.im.abs()));
    if im <= REAL_TOLERANCE * size {
        let t = p.t.map(|v| Complex64::new(v.re, 0.0));
        *p = polish(sys, t, 4);
    }
}

/// The octic's coefficients and their noise floors (below which a coefficient is
/// indistinguishable from zero). The `f64` coefficients are kept unless `force` or the magnitude
/// bound shows that the leading coefficient, which decides the solutions near infinity, may have
/// lost more than 6 of its digits; otherwise the octic is recomputed in double-double arithmetic.
/// (Cancellation in the other coefficients is caught downstream: a lost or duplicated solution
/// sends [`solve`] to the recovery path, which retries in double-double.)
fn accurate_octic(
    sys: &HiddenSystem,
    el: &mut Elimination,
    force: bool,
) -> (Poly<f64>, [f64; 9], bool) {
    let f = el.octic;
    if !force {
        let lead_error = OCTIC_GAMMA * el.leading_in::<Mag>(sys).0 / f.c[8].abs();
        if lead_error <= EXTENDED_THRESHOLD {
            // Then |c_8| > gamma M_8: the degree is 8 and the other noise floors are not needed.
            let mut noise = [0.0; 9];
            noise[8] = lead_error * f.c[8].abs();
            return (f, noise, false);
        }
    }
    let mag = el.octic_in::<Mag>(sys);
    el.extend(sys);
    (
        el.octic,
        mag.c.map(|m| OCTIC_GAMMA * f64::EPSILON * m.0),
        true,
    )
}

/// The degree of the octic once the leading coefficients at their noise floor are taken as zero
/// (those solutions are at infinity).
fn degree_above_noise(octic: &Poly<f64>, noise: &[f64; 9]) -> usize {
    let c = octic.coeffs();
    let mut deg = 8;
    while deg > 0 && c[deg].abs() <= noise[deg] {
        deg -= 1;
    }
    deg
}

/// One elimination towards `t_e` with the given root finder, written to `out` (in place: the
/// candidates are not moved again).
fn attempt(
    sys: &HiddenSystem,
    e: usize,
    extended: bool,
    finder: RootFinder,
    out: &mut Attempt,
) -> Result<()> {
    let mut el = Elimination::new(sys, e);
    let (mut octic, mut noise, extended) = accurate_octic(sys, &mut el, extended);
    if !octic.max_abs().is_finite() {
        return Err(SolverError::Degenerate(
            "the octic of the hidden robot is not finite (degenerate observation)".into(),
        ));
    }
    let mut deg = degree_above_noise(&octic, &noise);
    if deg == 0 && !extended {
        // Every noise floor is needed to tell a constant from an octic that vanishes.
        (octic, noise, _) = accurate_octic(sys, &mut el, true);
        deg = degree_above_noise(&octic, &noise);
    }
    out.vanishes = deg == 0 && octic.coeffs()[0].abs() <= noise[0];
    let coeffs = octic.coeffs();
    let mut roots = [Complex64::new(0.0, 0.0); 8];
    let n = if deg == 0 {
        0
    } else if finder == RootFinder::Laguerre {
        // Unpolished: the quadric Newton polishing below removes the deflation error.
        match laguerre::roots_into(&coeffs[..=deg], &mut roots, false) {
            Ok(n) => n,
            // Not a failure of the problem, only of the fast root finder.
            Err(_) => {
                out.n = 0;
                out.at_infinity = 8 - deg;
                out.ok = false;
                return Ok(());
            }
        }
    } else {
        companion::roots_into(&coeffs[..=deg], &mut roots)
            .map_err(|e| SolverError::NoConvergence(format!("companion eigensolver: {e}")))?
    };
    if el.is_extended() {
        // Refine on the double-double octic; keep the companion roots if two refined roots
        // coincide (a genuine multiple root, where Newton is not to be trusted).
        let mut refined = roots;
        for z in refined[..n].iter_mut() {
            *z = el.refine_root(*z);
        }
        let distinct = (0..n).all(|i| {
            (i + 1..n).all(|j| l1(refined[i] - refined[j]) > 1e-12 * (1.0 + l1(refined[i])))
        });
        if distinct {
            roots = refined;
        }
    }
    out.at_infinity = 8 - deg;
    let sols = &mut out.sols;
    // All coefficients are real and every operation below commutes with conjugation exactly
    // (IEEE arithmetic is symmetric in the sign of the imaginary part), so the partner of a
    // conjugate pair is the conjugate of the solution just computed.
    let partner = |i: usize| i > 0 && roots[i].im != 0.0 && roots[i] == roots[i - 1].conj();
    // Back-substitution of every root first, then polishing: the roots are independent, and
    // two short loops let the processor overlap consecutive roots.
    let mut starts = [[Complex64::new(0.0, 0.0); 3]; BEZOUT_BOUND];
    for (i, t0) in starts[..n].iter_mut().enumerate() {
        if !partner(i) {
            el.back_substitute_into(roots[i], t0);
        }
    }
    let mut ok = true;
    for (i, t0) in starts[..n].iter().enumerate() {
        if partner(i) {
            let prev: Polished = sols[i - 1];
            let real = prev.t.iter().all(|v| v.im == 0.0);
            sols[i] = Polished {
                t: if real {
                    prev.t
                } else {
                    prev.t.map(|v| v.conj())
                },
                ..prev
            };
            continue;
        }
        let size = t0.iter().fold(0.0f64, |m, v| m.max(l1(*v)));
        // Written in place (a copy through a temporary costs store-forwarding stalls).
        let p = &mut sols[i];
        *p = if size > PROJECTIVE_THRESHOLD {
            polish_projective(sys, *t0, POLISH_ITERATIONS)
        } else if t0.iter().all(|v| v.im == 0.0) {
            polish_real(sys, t0.map(|v| v.re), POLISH_ITERATIONS)
        } else {
            polish(sys, *t0, POLISH_ITERATIONS)
        };
        ok &= p.converged;
        snap_real(sys, p);
        ok &= p.converged;
    }
    out.n = n;
    out.ok = ok && !has_coincident(out.sols());
    Ok(())
}

fn solve_system(robot: &Robot, system: HiddenSystem, finder: RootFinder) -> Result<HiddenFk> {
    // The result is built around the system from the start, so that the (large) system is
    // not moved again.
    let mut fk = HiddenFk {
        legs: system.legs,
        solutions: Vec::new(),
        at_infinity: 0,
        elimination: 0,
        recovered: false,
        clustered: false,
        degenerate: None,
        system,
    };
    let system = &fk.system;
    let mut fast = Attempt::empty(0);
    if finder == RootFinder::Laguerre {
        attempt(system, 0, false, RootFinder::Laguerre, &mut fast)?;
        if fast.vanishes {
            fk.degenerate = Some(degenerate_reason(system));
            return Ok(fk);
        }
    }
    let mut first;
    let recovered;
    let (sols, at_infinity) = if fast.ok {
        (fast.sols(), fast.at_infinity)
    } else {
        first = Attempt::empty(0);
        attempt(system, 0, false, RootFinder::Companion, &mut first)?;
        if first.vanishes {
            fk.degenerate = Some(degenerate_reason(system));
            return Ok(fk);
        }
        if first.ok {
            (first.sols(), first.at_infinity)
        } else {
            recovered = recover(system, first)?;
            if recovered.degenerate {
                fk.degenerate = Some(degenerate_reason(system));
                return Ok(fk);
            }
            fk.elimination = recovered.elimination;
            fk.recovered = true;
            fk.clustered = recovered.clustered;
            (&recovered.sols[..], recovered.at_infinity)
        }
    };
    fk.solutions = finish(robot, system, sols);
    fk.at_infinity = at_infinity;
    Ok(fk)
}

/// Sine of the angle under which two observed directions count as parallel.
const PARALLEL_SINE: f64 = 1e-9;

/// The one-line statement of a positive-dimensional solution set: the octic vanishes
/// identically, so every value of the eliminated unknown extends to a solution.
fn degenerate_reason(system: &HiddenSystem) -> String {
    let u = &system.directions;
    let parallel = |a: usize, b: usize| u[a].cross(&u[b]).norm() <= PARALLEL_SINE;
    if parallel(0, 1) && parallel(0, 2) {
        "the three observed directions are parallel: the platform can slide along them \
         (a curve of solutions, not finitely many)"
            .into()
    } else {
        "the three quadrics have a curve of solutions (the octic vanishes identically): \
         the observation does not fix the platform"
            .into()
    }
}

/// The solutions found by the recovery path.
struct Recovered {
    sols: Vec<Polished>,
    at_infinity: usize,
    elimination: usize,
    clustered: bool,
    /// The octic towards another unknown vanished identically: a curve of solutions.
    degenerate: bool,
}

/// The recovery path: eliminate towards the two other unknowns, then all three again with the
/// octic in double-double arithmetic, then pool.
fn recover(system: &HiddenSystem, first: Attempt) -> Result<Recovered> {
    let mut attempts = vec![first];
    for (e, extended) in [(1, false), (2, false), (0, true), (1, true), (2, true)] {
        let mut a = Attempt::empty(0);
        attempt(system, e, extended, RootFinder::Companion, &mut a)?;
        if a.vanishes {
            return Ok(Recovered {
                sols: Vec::new(),
                at_infinity: 0,
                elimination: e,
                clustered: false,
                degenerate: true,
            });
        }
        if a.ok {
            return Ok(Recovered {
                sols: a.sols().to_vec(),
                at_infinity: a.at_infinity,
                elimination: e,
                clustered: false,
                degenerate: false,
            });
        }
        attempts.push(a);
    }
    // Pool the converged, distinct solutions of all three eliminations.
    let mut pool: Vec<Polished> = Vec::with_capacity(24);
    for a in &attempts {
        for s in a.sols() {
            if s.converged && !pool.iter().any(|p| coincide(&p.t, &s.t)) {
                pool.push(*s);
            }
        }
    }
    let expected = attempts.iter().map(|a| a.n).max().unwrap_or(0);
    if pool.len() == expected {
        return Ok(Recovered {
            sols: pool,
            at_infinity: 8 - expected,
            elimination: 0,
            clustered: false,
            degenerate: false,
        });
    }
    // No separation: keep the elimination with the most distinct converged solutions, with its
    // coincident members as they are (multiplicity), and flag the cluster.
    let best = attempts
        .into_iter()
        .enumerate()
        .max_by_key(|(_, a)| {
            let mut distinct: Vec<&Polished> = Vec::new();
            for s in a.sols().iter().filter(|s| s.converged) {
                if !distinct.iter().any(|p| coincide(&p.t, &s.t)) {
                    distinct.push(s);
                }
            }
            distinct.len()
        })
        .expect("six attempts");
    Ok(Recovered {
        sols: best.1.sols().to_vec(),
        at_infinity: best.1.at_infinity,
        elimination: best.0 % 3,
        clustered: true,
        degenerate: false,
    })
}

/// Orders the polished solutions and builds each [`HiddenSolution`] once, in its final place:
/// real ones first (physical first), then by `t_0` and imaginary part descending.
fn finish(robot: &Robot, system: &HiddenSystem, sols: &[Polished]) -> Vec<HiddenSolution> {
    let l = system.scale;
    // At most 8 solutions (one per octic root); they are ordered on small keys first.
    debug_assert!(sols.len() <= BEZOUT_BOUND);
    let n = sols.len().min(BEZOUT_BOUND);
    let mut key = [(0u8, 0.0f64, 0.0f64); BEZOUT_BOUND];
    for (k, p) in key.iter_mut().zip(sols) {
        let real = p.t.iter().all(|v| v.im == 0.0);
        let physical = real
            && p.t
                .iter()
                .all(|v| v.re > 0.0 && robot.length_in_range(v.re * l));
        let class = if physical {
            0
        } else if real {
            1
        } else {
            2
        };
        *k = (class, p.t[0].re, -p.t[0].im);
    }
    let before = |i: usize, j: usize| {
        let (a, b) = (key[i], key[j]);
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.total_cmp(&b.2))
            .then(i.cmp(&j))
            .is_lt()
    };
    // Insertion sort of at most 8 indices (the keys are distinct: ties broken by index).
    let mut order = [0usize; BEZOUT_BOUND];
    for i in 0..n {
        let mut k = i;
        while k > 0 && before(i, order[k - 1]) {
            order[k] = order[k - 1];
            k -= 1;
        }
        order[k] = i;
    }
    // A conjugate partner has the same residual (see `attempt`).
    let mut residual = [0.0f64; BEZOUT_BOUND];
    for i in 0..n {
        let partner = i > 0 && key[i].0 == 2 && sols[i].t == sols[i - 1].t.map(|v| v.conj());
        residual[i] = if partner {
            residual[i - 1]
        } else if key[i].0 < 2 {
            // Real: in real arithmetic (the imaginary parts are zero).
            system.residual(&sols[i].t.map(|v| v.re))
        } else {
            system.residual(&sols[i].t)
        };
    }
    // The platform triangle's frame, shared by the poses of all real solutions.
    let frame = if key[..n].iter().any(|k| k.0 < 2) {
        TriangleFrame::of(&std::array::from_fn(|m| system.platform[m] * l))
    } else {
        None
    };
    order[..n]
        .iter()
        .map(|&i| {
            let p = &sols[i];
            let real = key[i].0 < 2;
            let pose = match &frame {
                Some(f) if real => f.fit_to(&std::array::from_fn(|m| {
                    (system.base[m] + system.directions[m] * p.t[m].re) * l
                })),
                _ => None,
            };
            HiddenSolution {
                t: p.t.map(|v| v * l),
                real,
                physical: key[i].0 == 0,
                pose,
                residual: residual[i],
                rcond: p.rcond,
                converged: p.converged,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::legs::LegSet;

    use crate::testutil::{Lcg, RandomPose};

    fn random_pose(g: &mut Lcg) -> Pose {
        g.pose_within(0.1, (0.25, 0.45), 0.35, 0.5)
    }

    /// A robot whose platform points equal its base points: with vertical directions the
    /// platform slides along them (t_1 = t_2 = t_3 = s for every s).
    fn prism() -> Robot {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|n| {
            let a = std::f64::consts::TAU * n as f64 / 6.0 + 0.1 * n as f64;
            Vector3::new(0.27 * a.cos(), 0.27 * a.sin(), 0.0)
        });
        Robot::new(base, base, None).unwrap()
    }

    #[test]
    fn parallel_consistent_directions_are_a_curve() {
        let robot = prism();
        let z = Vector3::new(0.0, 0.0, 1.0);
        for triple in LegSet::all_of_size(3).unwrap() {
            let legs = triple.as_triple().unwrap();
            for finder in [RootFinder::Laguerre, RootFinder::Companion] {
                let fk = solve_with(&robot, legs, &[z, z, z], finder).unwrap();
                let why = fk.degenerate.as_deref().expect("a curve of solutions");
                assert!(why.contains("parallel"), "{why}");
                assert!(fk.solutions.is_empty());
            }
            // The same from a pose: the real robot's legs are all vertical there.
            let fk = solve_at_pose(&robot, legs, &Pose::from_position(0.0, 0.0, 0.3)).unwrap();
            assert!(fk.degenerate.is_some());
        }
    }

    #[test]
    fn parallel_inconsistent_directions_have_no_finite_solution() {
        // DeltaLab's platform triangle does not fit between three vertical lines through its
        // base points (|P_a - P_b| < |A_a - A_b|): no finite solution, and no curve.
        let z = Vector3::new(0.0, 0.0, 1.0);
        let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
        let fk = solve(&Robot::deltalab(), legs, &[z, z, z]).unwrap();
        assert_eq!(fk.degenerate, None);
        assert!(fk.solutions.is_empty());
        assert_eq!(fk.at_infinity, 8);
    }

    #[test]
    fn both_root_finders_give_the_same_solutions() {
        let robot = Robot::deltalab();
        let mut g = Lcg(17);
        for triple in LegSet::all_of_size(3).unwrap() {
            let legs = triple.as_triple().unwrap();
            for _ in 0..10 {
                let pose = random_pose(&mut g);
                let a = solve_at_pose_with(&robot, legs, &pose, RootFinder::Laguerre).unwrap();
                let b = solve_at_pose_with(&robot, legs, &pose, RootFinder::Companion).unwrap();
                assert_eq!(a.solutions.len(), b.solutions.len());
                assert_eq!(a.n_real(), b.n_real());
                for sa in &a.solutions {
                    let size = 1.0 + sa.t.iter().fold(0.0f64, |m, v| m.max(l1(*v)));
                    let near = b
                        .solutions
                        .iter()
                        .any(|sb| (0..3).all(|m| l1(sa.t[m] - sb.t[m]) <= 1e-9 * size));
                    assert!(near, "{legs} at {pose}: {:?} not found by companion", sa.t);
                }
            }
        }
    }

    #[test]
    fn section_v_second_assembly_mode() {
        let robot = Robot::deltalab();
        let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
        let fk = solve_at_pose(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
        assert_eq!(fk.solutions.len(), 8);
        assert_eq!(fk.n_real(), 2);
        let poses: Vec<Pose> = fk.real_solutions().map(|s| s.pose.unwrap()).collect();
        let goal = Pose::from_position(-0.1, 0.1, 0.3);
        assert!(
            poses
                .iter()
                .any(|p| p.distance_to(&goal) < 1e-12 && p.angle_to(&goal) < 1e-10)
        );
        let second = Pose::try_from_parts(
            [-0.0659, 0.0899, 0.2385],
            [0.9313, -0.2896, -0.1008, -0.1967],
        )
        .unwrap();
        let found = poses
            .iter()
            .find(|p| p.distance_to(&second) < 1e-3)
            .expect("second assembly mode");
        let q = found.canonical_quaternion();
        for (a, b) in q.iter().zip([0.9313, -0.2896, -0.1008, -0.1967]) {
            assert!((a - b).abs() < 6e-4, "{q:?}");
        }
    }

    #[test]
    fn screened_coincidence_test_agrees_with_every_pair() {
        let mut g = Lcg(11);
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let p = |t: [Complex64; 3]| Polished {
            t,
            converged: true,
            rcond: 1.0,
        };
        let (mut hits, mut cases) = (0, 0);
        for _ in 0..20_000 {
            // Real solutions and conjugate pairs, sometimes a solution repeated, and sometimes a
            // near copy of another solution (or of its conjugate) in the first unknown only or
            // in all three; 1 to 8 solutions.
            let mut sols: Vec<Polished> = Vec::new();
            let len = 1 + (g.range(0.0, 1.0) * 8.0) as usize;
            while sols.len() < len {
                let t = [0; 3].map(|_| c(g.range(-2.0, 2.0), g.range(-2.0, 2.0)));
                let kind = g.range(0.0, 1.0);
                if kind < 0.3 {
                    sols.push(p(t.map(|v| c(v.re, 0.0))));
                } else if kind < 0.35 {
                    let r = t.map(|v| c(v.re, 0.0));
                    sols.extend([p(r), p(r)]);
                } else if kind < 0.55 && !sols.is_empty() {
                    let k = (g.range(0.0, 1.0) * sols.len() as f64) as usize;
                    let e = 10f64.powf(g.range(-11.0, -7.0));
                    let conj = g.range(0.0, 1.0) < 0.5;
                    let mut near = sols[k]
                        .t
                        .map(|v| if conj { v.conj() } else { v } + c(e, -e));
                    if g.range(0.0, 1.0) < 0.5 {
                        near[1] = t[1];
                    }
                    sols.push(p(near));
                } else {
                    sols.extend([p(t), p(t.map(|v| v.conj()))]);
                }
            }
            sols.truncate(len);
            let n = sols.len();
            let every = (0..n).any(|i| (i + 1..n).any(|j| coincide(&sols[i].t, &sols[j].t)));
            assert_eq!(has_coincident(&sols), every, "{sols:?}");
            hits += every as usize;
            cases += 1;
        }
        // Both outcomes were exercised.
        assert!(
            hits > cases / 20 && hits < cases - cases / 20,
            "{hits} of {cases}"
        );
    }

    #[test]
    fn random_deltalab_instances_lose_no_solution() {
        let robot = Robot::deltalab();
        let triples = LegSet::all_of_size(3).unwrap();
        let mut g = Lcg(7);
        let (mut recovered, mut clustered) = (0, 0);
        let n = 3000;
        for case in 0..n {
            let pose = random_pose(&mut g);
            let legs = triples[case % 20].as_triple().unwrap();
            let fk = solve_at_pose(&robot, legs, &pose).unwrap();
            recovered += fk.recovered as usize;
            clustered += fk.clustered as usize;
            assert_eq!(fk.solutions.len() + fk.at_infinity, 8);
            assert_eq!(fk.n_real() % 2, 0, "case {case}");
            for s in &fk.solutions {
                assert!(s.residual < 1e-10, "case {case} residual {}", s.residual);
            }
            let (i, d) = fk.nearest_to(&pose).expect("a real solution");
            // Accuracy degrades as eps / rcond near a double root (a Type 2 singularity).
            let tol = 1e-9f64.max(1e-14 / fk.solutions[i].rcond);
            assert!(
                d < tol,
                "case {case}: true pose lost ({d}, tolerance {tol})"
            );
        }
        eprintln!("{n} cases: {recovered} recovered, {clustered} clustered");
        assert_eq!(clustered, 0);
    }
}
