//! The solve: track the 40 start solutions to the target, polish, certify, retry, merge.

use super::certified::IntervalStudySystem;
use super::homotopy::{Homotopy, system_of};
use super::monodromy::ROOT_COUNT;
use super::problem::{Problem, chart_quality};
use super::rng::SplitMix;
use super::start;
use super::study::{C, StudySystem, Vec8, to_chart};
use super::track::{distance, polish, track};
use super::{GsOptions, GsSolution};
use legsight_certify::{
    CertifyOptions, ComplexCertificate, Realness, certify_complex, check_solution_set,
    complex_boxes_disjoint,
};

/// Relative distance under which two polished end points are one solution.
pub const DUPLICATE_TOLERANCE: f64 = 1e-9;

/// Relative imaginary size under which an uncertified solution counts as real.
pub const REAL_TOLERANCE: f64 = 1e-8;

/// Pivot ratio under which a solution counts as numerically singular.
pub const SINGULAR_PIVOT_RATIO: f64 = 1e-13;

/// Newton iterations of the final polish.
const POLISH_ITERATIONS: usize = 8;

/// A distinct solution found so far, in the certification chart.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    pub x: Vec8,
    pub converged: bool,
    pub pivot_ratio: f64,
    pub cert: Option<ComplexCertificate<8>>,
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
    pub attempts: usize,
}

/// Candidate real charts: the axes, the 16 vectors `(+-1, +-1, +-1, +-1) / 2` up to sign, and
/// the 24 vectors with two non-zero entries `(+-1, +-1) / sqrt(2)` up to sign.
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
            attempts: 0,
        }
    }

    /// Tracks the 40 start solutions once with the randomness of `rng`; returns the end points
    /// (projective representatives).
    fn attempt(&mut self, rng: &mut SplitMix, opts: &GsOptions) -> Vec<Vec8> {
        self.attempts += 1;
        let data = start::data();
        let gamma = rng.unit_complex();
        let hom = Homotopy::new(&data.params, &self.problem.params, gamma);
        let mut ends = Vec::with_capacity(ROOT_COUNT);
        for x0 in &data.solutions {
            let end = track(&hom, x0, &opts.track);
            if end.failure.is_some() {
                self.failed_paths += 1;
                continue;
            }
            ends.push(end.x);
        }
        ends
    }

    /// Adds the end points of one attempt to the pool (certification chart, polished,
    /// deduplicated; certified when asked).
    fn merge(&mut self, ends: &[Vec8], certify: bool) {
        if self.chart.is_none() {
            let r = choose_chart(ends);
            self.chart = Some(r);
            self.system = Some(system_of(&self.problem.params, &r.map(|v| C::new(v, 0.0))));
            if certify {
                self.interval = Some(IntervalStudySystem::new(&self.problem.interval_legs, &r));
            }
        }
        let r = self.chart.expect("chart chosen").map(|v| C::new(v, 0.0));
        let sys = self.system.expect("system built");
        for x in ends {
            let Some(y) = to_chart(x, &r) else { continue };
            let mut p = polish(&sys, &y, POLISH_ITERATIONS);
            if is_nearly_real(&p.x) {
                let real: Vec8 = p.x.map(|v| C::new(v.re, 0.0));
                let q = polish(&sys, &real, POLISH_ITERATIONS);
                if q.converged {
                    p = q;
                }
            }
            if self
                .candidates
                .iter()
                .any(|c| distance(&c.x, &p.x) < DUPLICATE_TOLERANCE)
            {
                continue;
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
                && self.candidates.iter().any(|k| {
                    k.cert.as_ref().is_some_and(|kc| {
                        kc.status.is_unique()
                            && !complex_boxes_disjoint(&kc.enclosure, &c.enclosure)
                    })
                })
            {
                continue;
            }
            self.candidates.push(Candidate {
                x: p.x,
                converged: p.converged,
                pivot_ratio: p.pivot_ratio,
                cert,
            });
        }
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

    /// Runs attempts until complete (or enough, uncertified) or out of attempts.
    pub fn run(&mut self, opts: &GsOptions) {
        let mut rng = SplitMix(opts.seed);
        for _ in 0..opts.attempts.max(1) {
            let ends = self.attempt(&mut rng, opts);
            self.merge(&ends, opts.certify);
            let done = if opts.certify {
                self.complete()
            } else {
                self.enough()
            };
            if done {
                break;
            }
        }
    }

    /// The solutions, real first.
    pub fn solutions(&self) -> Vec<GsSolution> {
        let sys = self.system;
        let mut out: Vec<GsSolution> = self
            .candidates
            .iter()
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
