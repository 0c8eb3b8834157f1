//! The solve: track the 40 start solutions to the target, polish, certify, retry, merge.

use super::certified::IntervalStudySystem;
use super::homotopy::{Homotopy, system_of};
use super::monodromy::ROOT_COUNT;
use super::problem::{Problem, chart_quality};
use super::rng::SplitMix;
use super::start;
use super::study::{C, StudySystem, Vec8, to_chart};
use super::track::{PathFailure, Polished, TrackOptions, distance, polish, track};
use super::{GsOptions, GsSolution};
use legsight_certify::{
    CertifyOptions, ComplexCertificate, Realness, certify_complex, check_solution_set,
    complex_boxes_disjoint,
};

/// Paths of a real problem tracked before the pool is first checked for completeness (the
/// certification chart is chosen from their end points); at least 20 are needed in any case
/// (40 solutions, at most two from each path).
pub const FIRST_PATHS: usize = 24;

/// What [`Pool::add`] did with a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Added {
    New,
    /// Already in the pool; `Some(j)`: path `j` of this attempt ended there before.
    Known(Option<usize>),
    AtInfinity,
}

/// Relative distance under which two polished end points are one solution.
pub const DUPLICATE_TOLERANCE: f64 = 1e-9;

/// Relative imaginary size under which an uncertified solution counts as real.
pub const REAL_TOLERANCE: f64 = 1e-8;

/// Largest relative residual of an uncertified, unconverged end point still reported as a
/// solution (see [`GsFk::solutions`](super::GsFk::solutions)).
pub const REPORT_RESIDUAL: f64 = 1e-9;

/// Pivot ratio under which a solution counts as numerically singular.
pub const SINGULAR_PIVOT_RATIO: f64 = 1e-13;

/// An end point with `|g| > AT_INFINITY |e|` (normalised units: a position beyond
/// `AT_INFINITY` robot sizes) or `|e.e| < 1e-10 |e|^2` (an isotropic Study point) is a path
/// that went to infinity: no pose.
pub const AT_INFINITY: f64 = 1e4;

/// Newton iterations for an end point that the first polish did not converge.
const SLOW_POLISH_ITERATIONS: usize = 60;

/// A failed path that reached this `s` is polished at the target from where it stopped.
pub const ENDGAME_S: f64 = 0.999;

/// Newton iterations of the final polish.
const POLISH_ITERATIONS: usize = 8;

/// A distinct solution found so far, in the certification chart.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    pub x: Vec8,
    pub converged: bool,
    pub pivot_ratio: f64,
    pub cert: Option<ComplexCertificate<8>>,
    /// The path of the current attempt that ended here first (`None`: none yet; a conjugate,
    /// or a solution of an earlier attempt).
    pub path: Option<usize>,
}

impl Candidate {
    fn proved(&self) -> bool {
        self.cert
            .as_ref()
            .is_some_and(|c| c.status.is_unique() && c.realness != Realness::Unknown)
    }

    fn good(&self) -> bool {
        self.converged && self.pivot_ratio > SINGULAR_PIVOT_RATIO
    }
}

/// The state of a solve across attempts.
pub(crate) struct Pool {
    pub problem: Problem,
    /// The real certification chart `r`.
    pub chart: Option<[f64; 4]>,
    pub system: Option<StudySystem>,
    pub interval: Option<IntervalStudySystem>,
    pub candidates: Vec<Candidate>,
    pub failed_paths: usize,
    /// Paths of the last run that ended at infinity.
    pub at_infinity: usize,
    /// Those paths (their last tracking).
    infinite: Vec<usize>,
    pub attempts: usize,
    /// Paths of the current attempt to track again, more carefully, if it ends incomplete
    /// (see [`Suspects`]).
    suspects: Suspects,
}

/// The paths of an attempt whose end may be wrong. Two paths of one homotopy never end at the
/// same solution (for a generic `gamma` the 40 paths are disjoint): when two do, one of them
/// jumped to the other's path on the way, and both are `jumped`. A path that failed (its step
/// fell below the minimum, or its budget ran out) is `unsure`, unless its end point is at
/// infinity: special geometries have paths that go there at every pose.
#[derive(Debug, Clone, Default)]
struct Suspects {
    jumped: Vec<usize>,
    unsure: Vec<usize>,
}

impl Suspects {
    /// The suspects, the paths that met another first, each once; none of `infinite`.
    fn ordered(&self, infinite: &[usize]) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        for &i in self.jumped.iter().chain(&self.unsure) {
            if !out.contains(&i) && !infinite.contains(&i) {
                out.push(i);
            }
        }
        out
    }
}

/// Candidate real charts (24): the 4 axes, the 8 vectors `(1, +-1, +-1, +-1) / 2` and the 12
/// vectors with two non-zero entries `(1, +-1) / sqrt(2)` (each up to sign).
fn real_charts() -> Vec<[f64; 4]> {
    let mut v = Vec::new();
    for k in 0..4 {
        let mut r = [0.0; 4];
        r[k] = 1.0;
        v.push(r);
    }
    for m in 0..8u32 {
        let s = |b: u32| if m >> b & 1 == 1 { -0.5 } else { 0.5 };
        v.push([0.5, s(0), s(1), s(2)]);
    }
    let h = std::f64::consts::FRAC_1_SQRT_2;
    for i in 0..4 {
        for j in i + 1..4 {
            for sign in [1.0, -1.0] {
                let mut r = [0.0; 4];
                r[i] = h;
                r[j] = sign * h;
                v.push(r);
            }
        }
    }
    v
}

/// Newton's method on the target from a tracked end point `y`: [`POLISH_ITERATIONS`] steps,
/// [`SLOW_POLISH_ITERATIONS`] more when they did not converge, and a real polish of a nearly
/// real point.
fn polish_end(sys: &StudySystem, y: &Vec8) -> Polished {
    let mut p = polish(sys, y, POLISH_ITERATIONS);
    if !p.converged {
        // Near a singular configuration (two solutions close together) Newton's method
        // converges linearly until it is closer to one of them than to the other: give it more
        // iterations.
        let q = polish(sys, &p.x, SLOW_POLISH_ITERATIONS);
        if q.converged || sys.relative_residual(&q.x) < sys.relative_residual(&p.x) {
            p = q;
        }
    }
    if is_nearly_real(&p.x) {
        let real: Vec8 = p.x.map(|v| C::new(v.re, 0.0));
        let q = polish(sys, &real, POLISH_ITERATIONS);
        if q.converged {
            p = q;
        }
    }
    p
}

/// The real chart that keeps every end point farthest from `r.e = 0` (largest smallest
/// `|r.e| / |e|`).
fn choose_chart(ends: &[Vec8]) -> [f64; 4] {
    let mut best = ([1.0, 0.0, 0.0, 0.0], -1.0);
    for r in real_charts() {
        let rc = r.map(|v| C::new(v, 0.0));
        let q = ends
            .iter()
            .map(|x| chart_quality(x, &rc))
            .fold(f64::INFINITY, f64::min);
        if q > best.1 {
            best = (r, q);
        }
    }
    best.0
}

impl Pool {
    pub fn new(problem: Problem) -> Self {
        Self {
            problem,
            chart: None,
            system: None,
            interval: None,
            candidates: Vec::new(),
            failed_paths: 0,
            at_infinity: 0,
            infinite: Vec::new(),
            attempts: 0,
            suspects: Suspects::default(),
        }
    }

    /// One attempt: tracks the 40 start solutions with the randomness of `rng` and merges the
    /// end points into the pool; returns the number of new solutions.
    ///
    /// A real problem (every target coefficient real: a real platform with real lengths) has
    /// its solution set closed under complex conjugation, so each end point brings its
    /// conjugate. The first [`FIRST_PATHS`] paths are tracked and merged together (the
    /// certification chart is chosen from their end points); the others are tracked one at
    /// a time, only while the pool is not yet complete (enough, uncertified). When the pool is
    /// still incomplete after the 40 paths, the paths whose end may be wrong ([`Suspects`])
    /// are tracked again with [`TrackOptions::careful`](super::TrackOptions::careful), one at
    /// a time while incomplete; then, while the distinct solutions and the paths at infinity
    /// are more than 40 together, the paths at infinity.
    fn attempt(&mut self, rng: &mut SplitMix, opts: &GsOptions) -> usize {
        self.attempts += 1;
        self.at_infinity = 0;
        self.infinite.clear();
        self.suspects = Suspects::default();
        for c in &mut self.candidates {
            c.path = None;
        }
        let data = start::data();
        // gamma = exp(i theta) with 0.4 <= |theta| <= 1.2: away from 1 (the straight real
        // segment, near which paths of real targets come close) and from -1 (where lambda(s)
        // makes a long excursion).
        let u = rng.uniform();
        let theta = if u < 0.5 {
            0.4 + 1.6 * u
        } else {
            -0.4 - 1.6 * (u - 0.5)
        };
        let gamma = C::new(theta.cos(), theta.sin());
        let hom = Homotopy::new(&data.params, &self.problem.params, gamma);
        let real = self.problem.is_real();
        let first = if real { FIRST_PATHS } else { ROOT_COUNT };
        let mut ends = Vec::with_capacity(first);
        for (i, x0) in data.solutions[..first].iter().enumerate() {
            ends.extend(self.track_path(&hom, i, x0, &opts.track));
        }
        let mut fresh = self.merge(&ends, opts.certify, real);
        for (i, x0) in data.solutions.iter().enumerate().skip(first) {
            if self.done(opts.certify) {
                break;
            }
            if let Some(end) = self.track_path(&hom, i, x0, &opts.track) {
                fresh += self.merge(&[end], opts.certify, real);
            }
        }
        let careful = opts.track.careful();
        for i in self.suspects.ordered(&self.infinite) {
            if self.done(opts.certify) {
                break;
            }
            if let Some(end) = self.track_path(&hom, i, &data.solutions[i], &careful) {
                fresh += self.merge(&[end], opts.certify, real);
            }
        }
        // More solutions than paths not at infinity: one of those went there by a jump.
        for i in self.infinite.clone() {
            if self.done(opts.certify) || self.candidates.len() + self.at_infinity <= ROOT_COUNT {
                break;
            }
            if let Some(end) = self.track_path(&hom, i, &data.solutions[i], &careful) {
                fresh += self.merge(&[end], opts.certify, real);
            }
        }
        fresh
    }

    /// Tracks path `i`; its end point, or `None` when it failed before [`ENDGAME_S`].
    fn track_path(
        &mut self,
        hom: &Homotopy,
        i: usize,
        x0: &Vec8,
        opts: &TrackOptions,
    ) -> Option<(usize, Vec8)> {
        let end = track(hom, x0, opts);
        if let Some(why) = end.failure {
            self.failed_paths += 1;
            if why != PathFailure::Diverged {
                self.suspects.unsure.push(i);
            }
            // Endgame: a path that stalls just before the end (two solutions of the target
            // very close together, whose branch point is near s = 1) is polished from where
            // it stopped; certification decides what it found.
            if end.s < ENDGAME_S {
                return None;
            }
        }
        Some((i, end.x))
    }

    /// Complete (certified) or enough (uncertified).
    fn done(&self, certify: bool) -> bool {
        if certify {
            self.complete()
        } else {
            self.enough()
        }
    }

    /// Adds the end points `(path, x)` of one attempt to the pool (certification chart,
    /// polished, deduplicated; certified when asked), noting the [`Suspects`]; returns the
    /// number of new solutions.
    fn merge(&mut self, ends: &[(usize, Vec8)], certify: bool, conjugates: bool) -> usize {
        let before = self.candidates.len();
        let (ends, infinite): (Vec<_>, Vec<_>) = ends.iter().partition(|(_, x)| !at_infinity(x));
        for &(i, _) in &infinite {
            self.ended_at_infinity(i, true);
        }
        if self.chart.is_none() {
            let points: Vec<Vec8> = ends.iter().map(|(_, x)| *x).collect();
            let r = choose_chart(&points);
            self.chart = Some(r);
            self.system = Some(system_of(&self.problem.params, &r.map(|v| C::new(v, 0.0))));
            if certify {
                self.interval = Some(IntervalStudySystem::new(&self.problem.interval_legs, &r));
            }
        }
        let r = self.chart.expect("chart chosen").map(|v| C::new(v, 0.0));
        let sys = self.system.expect("system built");
        for &(i, x) in &ends {
            let Some(y) = to_chart(&x, &r) else { continue };
            let p = polish_end(&sys, &y);
            let added = self.add(&p, certify, Some(i));
            self.ended_at_infinity(i, added == Added::AtInfinity);
            match added {
                Added::AtInfinity => continue,
                Added::Known(Some(j)) if j != i => self.suspects.jumped.extend([j, i]),
                Added::Known(_) | Added::New => {}
            }
            // The conjugate of a solution of a real system (real chart) is one: the same
            // polish, conjugated.
            if conjugates && !is_nearly_real(&p.x) {
                let q = Polished {
                    x: p.x.map(|v| v.conj()),
                    ..p
                };
                self.add(&q, certify, None);
            }
        }
        self.candidates.len() - before
    }

    /// Notes whether the last tracking of path `i` ended at infinity.
    fn ended_at_infinity(&mut self, i: usize, infinite: bool) {
        self.infinite.retain(|&k| k != i);
        if infinite {
            self.infinite.push(i);
        }
        self.at_infinity = self.infinite.len();
    }

    /// Adds the polished point `p` (the end of `path`, or `None`) unless it is already in the
    /// pool (or its certified box meets one there) or at infinity; certified when asked. A
    /// known solution that no path of this attempt ended at yet is then `path`'s.
    fn add(&mut self, p: &Polished, certify: bool, path: Option<usize>) -> Added {
        if let Some(c) = self
            .candidates
            .iter_mut()
            .find(|c| distance(&c.x, &p.x) < DUPLICATE_TOLERANCE)
        {
            return Added::Known(claim(c, path));
        }
        let cert = if certify {
            self.interval
                .as_ref()
                .map(|s| certify_complex(s, &p.x, &CertifyOptions::default()))
        } else {
            None
        };
        // Two overlapping certified boxes may hold the same solution: keep the first.
        if let Some(c) = &cert
            && c.status.is_unique()
            && let Some(k) = self.candidates.iter_mut().find(|k| {
                k.cert.as_ref().is_some_and(|kc| {
                    kc.status.is_unique() && !complex_boxes_disjoint(&kc.enclosure, &c.enclosure)
                })
            })
        {
            return Added::Known(claim(k, path));
        }
        if at_infinity(&p.x) {
            return Added::AtInfinity;
        }
        self.candidates.push(Candidate {
            x: p.x,
            converged: p.converged,
            pivot_ratio: p.pivot_ratio,
            cert,
            path,
        });
        Added::New
    }

    /// Proved complete: 40 certified, pairwise disjoint, realness decided.
    pub fn complete(&self) -> bool {
        let certs: Vec<ComplexCertificate<8>> = self
            .candidates
            .iter()
            .filter(|c| c.proved())
            .filter_map(|c| c.cert)
            .collect();
        certs.len() == ROOT_COUNT && check_solution_set(&certs, ROOT_COUNT).complete
    }

    /// Enough distinct, converged, nonsingular solutions (the uncertified stopping rule).
    fn enough(&self) -> bool {
        self.candidates.iter().filter(|c| c.good()).count() >= ROOT_COUNT
    }

    /// Runs attempts until complete (or enough, uncertified), out of attempts, or until a
    /// run adds no new solution (the missing ones went to infinity or are singular: another
    /// `gamma` finds the same set).
    pub fn run(&mut self, opts: &GsOptions) {
        let mut rng = SplitMix(opts.seed);
        for k in 0..opts.attempts.max(1) {
            let fresh = self.attempt(&mut rng, opts);
            if self.done(opts.certify) || (k > 0 && fresh == 0) {
                break;
            }
        }
    }

    /// The solutions, real first: when the set is proved complete, the 40 certified ones;
    /// otherwise every certified one and every uncertified one whose polish converged or whose
    /// relative residual is at most [`REPORT_RESIDUAL`] (a solution near a singular
    /// configuration, where Newton's method converges slowly, is reported uncertified rather
    /// than dropped; an end point with a larger residual is not a solution).
    pub fn solutions(&self) -> Vec<GsSolution> {
        let sys = self.system;
        let complete = self.complete();
        let small =
            |c: &Candidate| sys.is_some_and(|s| s.relative_residual(&c.x) <= REPORT_RESIDUAL);
        let mut out: Vec<GsSolution> = self
            .candidates
            .iter()
            .filter(|c| {
                if complete {
                    c.proved()
                } else {
                    c.proved() || c.converged || small(c)
                }
            })
            .map(|c| {
                let real = match c.cert.as_ref().filter(|k| k.status.is_unique()) {
                    Some(k) if k.realness == Realness::ProvedReal => true,
                    Some(k) if k.realness == Realness::ProvedNonReal => false,
                    _ => is_nearly_real(&c.x),
                };
                let pose = if real {
                    self.problem.pose_of(&c.x)
                } else {
                    None
                };
                GsSolution {
                    real,
                    pose,
                    position_complex: self.problem.complex_position(&c.x),
                    study: c.x,
                    residual: sys.map_or(f64::NAN, |s| s.relative_residual(&c.x)),
                    certified: c.cert.as_ref().map(|_| c.proved()),
                    pivot_ratio: c.pivot_ratio,
                }
            })
            .collect();
        out.sort_by(|a, b| {
            order_key(a)
                .partial_cmp(&order_key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        out
    }
}

/// The path that ended at `c` before (`None`: none), `c` now `path`'s if it was no path's.
fn claim(c: &mut Candidate, path: Option<usize>) -> Option<usize> {
    let before = c.path;
    if before.is_none() {
        c.path = path;
    }
    before
}

/// Whether an end point is at infinity (see [`AT_INFINITY`]).
pub fn at_infinity(x: &Vec8) -> bool {
    let en = (0..4).map(|k| x[k].norm_sqr()).sum::<f64>().sqrt();
    let gn = (4..8).map(|k| x[k].norm_sqr()).sum::<f64>().sqrt();
    let ee = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]).norm();
    let finite = gn <= AT_INFINITY * en && ee >= 1e-10 * en * en;
    !finite
}

fn is_nearly_real(x: &Vec8) -> bool {
    let size = 1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.norm()));
    x.iter().all(|v| v.im.abs() <= REAL_TOLERANCE * size)
}

/// Sort key: real before complex, then by the position's real parts.
fn order_key(s: &GsSolution) -> (u8, f64, f64, f64) {
    let p = s
        .position_complex
        .unwrap_or([C::new(f64::INFINITY, 0.0); 3]);
    (u8::from(!s.real), p[0].re, p[1].re, p[2].re)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_and_isotropic_points_are_at_infinity() {
        let c = |re: f64, im: f64| C::new(re, im);
        let finite: Vec8 = [
            c(1.0, 0.0),
            c(0.1, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.1, 0.0),
            c(0.2, 0.0),
            c(0.05, 0.0),
        ];
        assert!(!at_infinity(&finite));
        let mut far = finite;
        far[5] = c(1e5, 0.0);
        assert!(at_infinity(&far));
        // e.e = 0 with e != 0: an isotropic Study point, no pose.
        let iso: Vec8 = [
            c(1.0, 0.0),
            c(0.0, 1.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
            c(0.0, 0.0),
        ];
        assert!(at_infinity(&iso));
        assert!(at_infinity(&[c(f64::NAN, 0.0); 8]));
    }

    #[test]
    fn a_solution_is_claimed_by_its_first_path_and_suspects_are_listed_once() {
        let c = |re: f64| C::new(re, 0.0);
        let mut k = Candidate {
            x: [c(1.0); 8],
            converged: true,
            pivot_ratio: 1.0,
            cert: None,
            path: None,
        };
        // A conjugate added alongside claims nothing; the first path to end there does.
        assert_eq!(claim(&mut k, None), None);
        assert_eq!(claim(&mut k, Some(4)), None);
        assert_eq!(claim(&mut k, Some(9)), Some(4));
        assert_eq!(k.path, Some(4));
        let s = Suspects {
            jumped: vec![4, 9, 2, 9],
            unsure: vec![7, 4, 3],
        };
        // The jumped pairs first, each path once, none that ended at infinity.
        assert_eq!(s.ordered(&[3]), vec![4, 9, 2, 7]);
    }

    #[test]
    fn the_chart_keeps_every_point_away_from_its_hyperplane() {
        let c = |re: f64| C::new(re, 0.0);
        // Two points with e orthogonal to the first axis: the chart e0 = 1 is not chosen.
        let a: Vec8 = [
            c(0.0),
            c(1.0),
            c(0.0),
            c(0.0),
            c(0.0),
            c(0.0),
            c(0.0),
            c(0.0),
        ];
        let b: Vec8 = [
            c(0.0),
            c(0.0),
            c(1.0),
            c(0.0),
            c(0.0),
            c(0.0),
            c(0.0),
            c(0.0),
        ];
        let r = choose_chart(&[a, b]);
        let rc = r.map(|v| C::new(v, 0.0));
        assert!(chart_quality(&a, &rc) > 0.5 && chart_quality(&b, &rc) > 0.5);
        assert_eq!(real_charts().len(), 24);
    }
}
