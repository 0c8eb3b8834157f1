//! Certified hidden forward model: interval proofs for the solutions of [`super::solve`].
//!
//! # What is proved
//!
//! For each reported solution, the Krawczyk test of [`legsight_certify`] (over `C^3`, outward
//! rounded interval arithmetic) is run around it. A solution is **certified** when
//!
//! 1. a box `X` passed `K(X) ⊆ interior(X)`: the three quadrics have **exactly one** zero in `X`,
//!    and it is simple (the Jacobian is nonsingular on `X`);
//! 2. its realness is proved and agrees with the solver's `real` flag: *proved real* (the box
//!    contains its own complex conjugate, or the conjugation-symmetric hull of the box passes
//!    the Krawczyk test; with real coefficients the unique zero then equals its conjugate), or
//!    *proved non-real* (an imaginary interval of the box excludes 0);
//! 3. its box is disjoint from the box of every other proved solution (so two reported
//!    solutions are never certified as the same zero).
//!
//! A complex solution whose conjugate partner lies in the conjugate of its proved box gets the
//! conjugate box without a second Krawczyk run (real coefficients: `conj(X)` holds exactly one
//! zero, the conjugate of the one in `X`).
//!
//! The solution set is **proved complete** ([`CertifiedFk::complete`]) when there are 8
//! reported solutions and all 8 are certified: 8 pairwise disjoint boxes each holding one simple
//! zero are 8 distinct isolated zeros of three quadrics in `C^3`, and the (refined) Bézout
//! theorem allows at most `2^3 = 8` (counting every component of the zero set, also at
//! infinity), so there is no other solution, real or complex, finite or at infinity, and none of
//! the 8 is a multiple root.
//!
//! # Which system the proof is about
//!
//! The coefficients are **not** taken from the floating-point [`super::Quadric`]s (which are
//! rounded twice: normalisation of the directions and division by the robot scale). They are
//! recomputed here as intervals from the floating-point *inputs* kept in
//! [`super::HiddenInput`] — base points and platform points in metres and the observed
//! directions as given — for the exact unit directions `u_m / |u_m|` and the exact real value of
//! the f64 scale `L`:
//!
//! `c = u_m·u_n / (|u_m| |u_n|)`, `g_m = w·u_m / (|u_m| L)`, `g_n = w·u_n / (|u_n| L)`,
//! `k = (|w|^2 - |P_m - P_n|^2) / L^2`, `w = A_m - A_n`.
//!
//! Every interval operation is outward rounded, so the Krawczyk test holds for *every* system
//! whose coefficients lie in these intervals, in particular for the exact geometry defined by the
//! f64 inputs. Boxes are reported in metres (`t = L τ`, again outward rounded). What is *not*
//! covered: the rounding that produced the inputs themselves (e.g. directions computed from a
//! pose by inverse kinematics, or parsed from decimal text): the proof is about the problem
//! with exactly those f64 numbers. Nothing is claimed about poses (the rigid fit of a real
//! solution is plain floating point), about physical feasibility, or about solutions that could
//! not be certified (near-double roots, clusters): they come back with `certified = false` and a
//! reason, and then completeness is not claimed.
//!
//! ```
//! use legsight_solver::{hidden, LegTriple, Pose, Robot};
//! let robot = Robot::deltalab();
//! let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
//! let fk = hidden::solve_at_pose(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
//! let cert = hidden::certify(&fk);
//! assert!(cert.complete);
//! for (s, c) in fk.solutions.iter().zip(&cert.per_solution) {
//!     assert!(c.certified);
//!     let b = c.enclosure.unwrap(); // metres
//!     assert!((0..3).all(|m| b[m].contains(s.t[m])));
//! }
//! ```

use super::system::{HiddenSystem, PAIRS};
use super::{BEZOUT_BOUND, HiddenFk};
use legsight_certify::linalg::{CIMatrix, CIVector, CMidRadMatrix, MidRad, mr_dot_pairs};
use legsight_certify::{
    CertStatus, CertifyOptions, ComplexCertificate, ComplexInterval, ComplexIntervalSystem,
    Interval, NotProvedReason, Realness, SolutionSetReport, certify_complex, check_solution_set,
    complex_boxes_disjoint,
};
use nalgebra::Vector3;
use num_complex::Complex64;
use std::fmt;

/// One rigidity quadric `τ_m^2 + τ_n^2 - 2 c τ_m τ_n + 2 g_m τ_m - 2 g_n τ_n + k` with interval
/// coefficients that enclose the exact ones (normalised units `τ = t / L`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalQuadric {
    /// Encloses `c = u_m·u_n / (|u_m||u_n|)`.
    pub c: Interval,
    /// Encloses `g_m`.
    pub gm: Interval,
    /// Encloses `g_n`.
    pub gn: Interval,
    /// Encloses `k`.
    pub k: Interval,
}

/// The three quadrics of a hidden problem with rigorous interval coefficients: a
/// [`ComplexIntervalSystem<3>`] whose interval extensions hold for every coefficient value in
/// the intervals, hence for the exact system built from the f64 inputs.
///
/// The point enclosure [`enclose_at`](ComplexIntervalSystem::enclose_at) (the Newton term) and
/// the interval Jacobian are evaluated as chains of rigorous mid-rad dot products
/// ([`mr_dot_pairs`]): a coefficient interval `[lo, hi]` is used as `<m, r>` with
/// `[lo, hi] ⊆ [m − r, m + r]`, products of mid-rad factors are bounded as in
/// [`mr_dot_pairs`], and the rounding errors of each dot product are bounded once at its end.
/// This is as rigorous as operation-wise outward rounding and several times cheaper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifiedSystem {
    /// The quadrics for the variable pairs [`PAIRS`].
    pub quadrics: [IntervalQuadric; 3],
    /// Midpoints `(c, g_m, g_n, k)` for the (non-rigorous) point evaluations.
    mid: [[f64; 4]; 3],
    /// Mid-rad forms of `(c, g_m, g_n, k)`, each enclosing its coefficient interval.
    mr: [[MidRad; 4]; 3],
    /// Robot scale `L` (m): `t = L τ`.
    pub scale: f64,
}

fn fvec(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// `a − b` for points, outward rounded.
fn isub(a: &[f64; 3], b: &[f64; 3]) -> [Interval; 3] {
    core::array::from_fn(|i| Interval::point(a[i]) - Interval::point(b[i]))
}

/// `x · y` for a mid-rad interval vector and a point vector (rigorous mid-rad dot product).
fn idot_ip(x: &[Interval; 3], y: &[f64; 3]) -> Interval {
    mr_iv(mr_dot_pairs::<3>(core::array::from_fn(|i| {
        (MidRad::of(x[i]), MidRad::point(y[i]))
    })))
}

/// `x · y` for point vectors (rigorous mid-rad dot product).
fn idot_pp(x: &[f64; 3], y: &[f64; 3]) -> Interval {
    mr_iv(mr_dot_pairs::<3>(core::array::from_fn(|i| {
        (MidRad::point(x[i]), MidRad::point(y[i]))
    })))
}

/// `|w|² − |d|²` for interval vectors (rigorous mid-rad dot product of six terms).
fn inorm2_diff(w: &[Interval; 3], d: &[Interval; 3]) -> Interval {
    mr_iv(mr_dot_pairs::<6>(core::array::from_fn(|i| {
        if i < 3 {
            let x = MidRad::of(w[i]);
            (x, x)
        } else {
            let x = MidRad::of(d[i - 3]);
            (-x, x)
        }
    })))
}

/// The interval of a mid-rad result; [`Interval::ENTIRE`] when a value was not finite (a valid
/// enclosure that makes [`CertifiedSystem::is_bounded`] fail).
fn mr_iv(v: Option<MidRad>) -> Interval {
    v.map_or(Interval::ENTIRE, MidRad::to_interval)
}

/// `z · a` for a complex rectangle and a real interval.
#[inline(always)]
fn mulr(z: ComplexInterval, a: Interval) -> ComplexInterval {
    ComplexInterval::new(z.re * a, z.im * a)
}

impl CertifiedSystem {
    /// Encloses the exact coefficients of the problem defined by `sys.input` (see the
    /// [module docs](self)).
    pub fn new(sys: &HiddenSystem) -> Self {
        let inp = &sys.input;
        let l = Interval::point(sys.scale);
        let l2 = l.sqr();
        let a = inp.base.each_ref().map(fvec);
        let p = inp.platform.each_ref().map(fvec);
        let u = inp.directions.each_ref().map(fvec);
        let n = u.each_ref().map(|v| idot_pp(v, v).sqrt());
        let quadrics = PAIRS.map(|(m, k)| {
            let w = isub(&a[m], &a[k]);
            let d = isub(&p[m], &p[k]);
            IntervalQuadric {
                c: idot_pp(&u[m], &u[k]) / (n[m] * n[k]),
                gm: idot_ip(&w, &u[m]) / (n[m] * l),
                gn: idot_ip(&w, &u[k]) / (n[k] * l),
                k: inorm2_diff(&w, &d) / l2,
            }
        });
        let mid = quadrics.map(|q| [q.c.mid(), q.gm.mid(), q.gn.mid(), q.k.mid()]);
        let mr = quadrics.map(|q| [q.c, q.gm, q.gn, q.k].map(MidRad::of));
        Self {
            quadrics,
            mid,
            mr,
            scale: sys.scale,
        }
    }

    /// Whether every coefficient interval is bounded (false for degenerate inputs).
    pub fn is_bounded(&self) -> bool {
        self.quadrics
            .iter()
            .all(|q| [q.c, q.gm, q.gn, q.k].iter().all(|v| v.is_bounded()))
    }

    /// Mid-rad `f_i(z)` at a point, `z_m = a_m + i b_m`, `z_n = a_n + i b_n`:
    ///
    /// `Re f = a_m² − b_m² + a_n² − b_n² + k + 2g_m a_m − 2g_n a_n − 2c P`, `P = a_m a_n − b_m b_n`,
    /// `Im f = 2a_m b_m + 2a_n b_n + 2g_m b_m − 2g_n b_n − 2c Q`, `Q = a_m b_n + b_m a_n`
    ///
    /// (the expansion of `z_m² + z_n² − 2c z_m z_n + 2g_m z_m − 2g_n z_n + k`), with `P`, `Q` and
    /// then `Re f`, `Im f` as rigorous mid-rad dot products (the point parts are exact, the
    /// coefficients are their mid-rad enclosures). `None` if a value is not finite.
    #[inline(always)]
    fn enclose_quadric(&self, i: usize, z: &[Complex64; 3]) -> Option<ComplexInterval> {
        let (m, n) = PAIRS[i];
        let [c, gm, gn, k] = self.mr[i];
        let pt = MidRad::point;
        let (am, bm, an, bn) = (pt(z[m].re), pt(z[m].im), pt(z[n].re), pt(z[n].im));
        let one = pt(1.0);
        let (c2, gm2, gn2) = (-c.double(), gm.double(), -gn.double());
        let p = mr_dot_pairs([(am, an), (-bm, bn)])?;
        let q = mr_dot_pairs([(am, bn), (bm, an)])?;
        let f_re = mr_dot_pairs([
            (am, am),
            (-bm, bm),
            (an, an),
            (-bn, bn),
            (k, one),
            (gm2, am),
            (gn2, an),
            (c2, p),
        ])?;
        let f_im = mr_dot_pairs([
            (am.double(), bm),
            (an.double(), bn),
            (gm2, bm),
            (gn2, bn),
            (c2, q),
        ])?;
        Some(ComplexInterval::new(f_re.to_interval(), f_im.to_interval()))
    }

    /// Mid-rad interval Jacobian: row `i` has `∂f_i/∂z_m = 2(z_m − c z_n + g_m)` and
    /// `∂f_i/∂z_n = 2(z_n − c z_m − g_n)` (zero in the third column), each part one rigorous
    /// mid-rad dot product over the box's mid-rad parts. `None` if a value is not finite.
    #[inline(always)]
    fn jacobian_mr(&self, z: &CIVector<3>) -> Option<CMidRadMatrix<3>> {
        let zero = MidRad::point(0.0);
        let mut j = [[[zero; 2]; 3]; 3];
        let parts = z.map(|v| (MidRad::of(v.re), MidRad::of(v.im)));
        let (one, two) = (MidRad::point(1.0), MidRad::point(2.0));
        for (i, &(m, n)) in PAIRS.iter().enumerate() {
            let [c, gm, gn, _] = self.mr[i];
            let c2 = -c.double();
            let ((xm, ym), (xn, yn)) = (parts[m], parts[n]);
            j[i][m] = [
                mr_dot_pairs([(xm, two), (c2, xn), (gm.double(), one)])?,
                mr_dot_pairs([(ym, two), (c2, yn)])?,
            ];
            j[i][n] = [
                mr_dot_pairs([(xn, two), (c2, xm), (-gn.double(), one)])?,
                mr_dot_pairs([(yn, two), (c2, ym)])?,
            ];
        }
        Some(j)
    }
}

impl ComplexIntervalSystem<3> for CertifiedSystem {
    fn eval(&self, z: &CIVector<3>) -> CIVector<3> {
        core::array::from_fn(|i| {
            let (m, n) = PAIRS[i];
            let q = &self.quadrics[i];
            let (zm, zn) = (z[m], z[n]);
            zm.sqr()
                + zn.sqr()
                + (mulr(zm, q.gm) - mulr(zn, q.gn) - mulr(zm * zn, q.c)).scale(2.0)
                + ComplexInterval::from(q.k)
        })
    }

    /// Mid-rad evaluation at the point (see [`CertifiedSystem`]); plain interval arithmetic
    /// ([`eval`](ComplexIntervalSystem::eval) on the degenerate box) if a value is not finite.
    fn enclose_at(&self, z: &[Complex64; 3]) -> CIVector<3> {
        match (
            self.enclose_quadric(0, z),
            self.enclose_quadric(1, z),
            self.enclose_quadric(2, z),
        ) {
            (Some(a), Some(b), Some(c)) => [a, b, c],
            _ => self.eval(&z.map(ComplexInterval::point)),
        }
    }

    /// Mid-rad dot products (see [`CertifiedSystem`]); plain interval arithmetic if a value is
    /// not finite.
    fn jacobian(&self, z: &CIVector<3>) -> CIMatrix<3> {
        if let Some(j) = self.jacobian_mr(z) {
            return j.map(|row| {
                row.map(|[re, im]| ComplexInterval::new(re.to_interval(), im.to_interval()))
            });
        }
        let mut j = [[ComplexInterval::ZERO; 3]; 3];
        for (i, &(m, n)) in PAIRS.iter().enumerate() {
            let q = &self.quadrics[i];
            j[i][m] = (z[m] - mulr(z[n], q.c) + ComplexInterval::from(q.gm)).scale(2.0);
            j[i][n] = (z[n] - mulr(z[m], q.c) - ComplexInterval::from(q.gn)).scale(2.0);
        }
        j
    }

    /// The mid-rad Jacobian itself (see [`CertifiedSystem`]), for the Krawczyk operator.
    fn jacobian_mid_rad(&self, z: &CIVector<3>) -> Option<CMidRadMatrix<3>> {
        self.jacobian_mr(z)
    }

    fn eval_point(&self, z: &[Complex64; 3]) -> [Complex64; 3] {
        core::array::from_fn(|i| {
            let (m, n) = PAIRS[i];
            let [c, gm, gn, k] = self.mid[i];
            let (zm, zn) = (z[m], z[n]);
            zm * zm + zn * zn + (zm * gm - zn * gn - zm * zn * c) * 2.0 + k
        })
    }

    fn jacobian_point(&self, z: &[Complex64; 3]) -> [[Complex64; 3]; 3] {
        let mut j = [[Complex64::new(0.0, 0.0); 3]; 3];
        for (i, &(m, n)) in PAIRS.iter().enumerate() {
            let [c, gm, gn, _] = self.mid[i];
            j[i][m] = (z[m] - z[n] * c + gm) * 2.0;
            j[i][n] = (z[n] - z[m] * c - gn) * 2.0;
        }
        j
    }

    /// Every system in the coefficient intervals has real coefficients (they are real
    /// intervals), so `f(conj z) = conj f(z)` holds for the exact system.
    fn has_real_coefficients(&self) -> bool {
        true
    }
}

/// Why a solution is not certified.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotCertified {
    /// The Krawczyk test did not prove a unique zero near the solution.
    NotProved(NotProvedReason),
    /// A unique zero was proved but neither its realness nor its non-realness.
    RealnessUnknown,
    /// The proved realness contradicts the solver's `real` flag.
    RealnessDisagrees {
        /// What the solver reported.
        reported_real: bool,
    },
    /// The proved box intersects the proved box of another solution (0-based index): both may
    /// hold the same zero, so neither is certified as a distinct solution.
    Overlaps {
        /// The other solution.
        other: usize,
    },
}

impl fmt::Display for NotCertified {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotCertified::NotProved(NotProvedReason::Singular) => {
                write!(f, "singular Jacobian (double or clustered root)")
            }
            NotCertified::NotProved(NotProvedReason::NoContraction) => write!(
                f,
                "no box passed the Krawczyk test (near-double root, cluster or poor approximation)"
            ),
            NotCertified::NotProved(NotProvedReason::NonFinite) => {
                write!(f, "non-finite approximation or coefficients")
            }
            NotCertified::RealnessUnknown => {
                write!(f, "unique zero proved, but not whether it is real")
            }
            NotCertified::RealnessDisagrees { reported_real } => write!(
                f,
                "unique zero proved {}, but the solver reports it {}",
                if *reported_real { "non-real" } else { "real" },
                if *reported_real { "real" } else { "complex" }
            ),
            NotCertified::Overlaps { other } => write!(
                f,
                "its box overlaps the box of solution {} (possibly the same zero)",
                other + 1
            ),
        }
    }
}

/// The certificate of one solution of a [`HiddenFk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolutionCertificate {
    /// Proved: exactly one zero in [`enclosure`](Self::enclosure), realness proved and equal
    /// to the solver's flag, box disjoint from every other proved box.
    pub certified: bool,
    /// Outcome of the Krawczyk test.
    pub status: CertStatus,
    /// What is proved about realness (`Unknown` unless `status` is `Unique`).
    pub realness: Realness,
    /// The box (metres, `t_m` as rectangles) proved to hold exactly one zero; `None` when the
    /// Krawczyk test failed. For a proved-real zero the imaginary parts are `[0, 0]`.
    pub enclosure: Option<[ComplexInterval; 3]>,
    /// Why not certified (`None` iff `certified`).
    pub reason: Option<NotCertified>,
}

/// Why a solution set is not proved complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Incomplete {
    /// The solver reported fewer than 8 finite solutions.
    TooFewSolutions {
        /// Finite solutions reported.
        found: usize,
        /// Solutions the solver placed at infinity.
        at_infinity: usize,
    },
    /// Some solutions are not certified.
    Uncertified {
        /// How many.
        count: usize,
    },
}

impl fmt::Display for Incomplete {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Incomplete::TooFewSolutions { found, at_infinity } => write!(
                f,
                "only {found} finite solutions of the Bezout bound 8 ({at_infinity} at infinity)"
            ),
            Incomplete::Uncertified { count } => {
                write!(f, "{count} of 8 solutions not certified")
            }
        }
    }
}

/// Certificates of all solutions of a [`HiddenFk`] and the completeness verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedFk {
    /// One certificate per solution, in the order of [`HiddenFk::solutions`].
    pub per_solution: Vec<SolutionCertificate>,
    /// Proved complete: 8 solutions, all certified (hence 8 distinct simple zeros in disjoint
    /// boxes, the Bézout bound): the three quadrics have no other zero.
    pub complete: bool,
    /// Why not complete (`None` iff `complete`).
    pub incomplete: Option<Incomplete>,
    /// The crate-level check of the raw certificates against the Bézout bound 8 (ignores
    /// realness).
    pub report: SolutionSetReport,
}

impl CertifiedFk {
    /// Per-solution `certified` flags (for [`HiddenFk::solutions`] order).
    pub fn certified_flags(&self) -> Vec<bool> {
        self.per_solution.iter().map(|c| c.certified).collect()
    }

    /// Number of certified solutions.
    pub fn n_certified(&self) -> usize {
        self.per_solution.iter().filter(|c| c.certified).count()
    }
}

/// Options of the second attempt on a solution whose first certification failed: more Newton
/// steps (a near-double root's approximation is less accurate) and more ε-inflations.
pub const RETRY_OPTIONS: CertifyOptions = CertifyOptions {
    newton_steps: 4,
    radius_factor: 8.0,
    abs_floor: 1.4210854715202004e-14, // 2^-46
    rel_floor: 1.4210854715202004e-14,
    max_iterations: 24,
    tighten_steps: 0,
};

/// Certifies every solution of `fk` with the default [`CertifyOptions`], retrying a failed
/// solution once with [`RETRY_OPTIONS`] (see the [module docs](self) for what is proved).
pub fn certify(fk: &HiddenFk) -> CertifiedFk {
    certify_with(fk, &CertifyOptions::default(), Some(&RETRY_OPTIONS))
}

/// [`certify`] with explicit Krawczyk options for the first attempt and the optional retry.
pub fn certify_with(
    fk: &HiddenFk,
    opts: &CertifyOptions,
    retry: Option<&CertifyOptions>,
) -> CertifiedFk {
    let sys = CertifiedSystem::new(&fk.system);
    let l = fk.system.scale;
    let approx: Vec<[Complex64; 3]> = fk.solutions.iter().map(|s| s.t.map(|v| v / l)).collect();
    let mut slots: Vec<Option<ComplexCertificate<3>>> = vec![None; approx.len()];
    for i in 0..approx.len() {
        if slots[i].is_some() {
            continue;
        }
        let first = certify_complex(&sys, &approx[i], opts);
        let cert = match retry {
            Some(r) if !first.status.is_unique() => certify_complex(&sys, &approx[i], r),
            _ => first,
        };
        // Conjugate partner for free: the coefficients are real, so if `X` holds exactly one
        // zero `z`, `conj(X)` holds exactly one zero, `conj(z)`, and it lies in `conj(K(X))`.
        if cert.status.is_unique() && cert.realness == Realness::ProvedNonReal {
            let conj = cert.enclosure.map(|z| z.conj());
            if let Some(j) = (i + 1..approx.len()).find(|&j| {
                slots[j].is_none()
                    && !fk.solutions[j].real
                    && (0..3).all(|m| conj[m].contains(approx[j][m]))
            }) {
                slots[j] = Some(ComplexCertificate {
                    enclosure: conj,
                    iterations: 0,
                    ..cert
                });
            }
        }
        slots[i] = Some(cert);
    }
    let certs: Vec<ComplexCertificate<3>> = slots.into_iter().flatten().collect();
    let mut per: Vec<SolutionCertificate> = fk
        .solutions
        .iter()
        .zip(&certs)
        .map(|(s, c)| {
            let (enclosure, reason) = match c.status {
                CertStatus::NotProved(r) => (None, Some(NotCertified::NotProved(r))),
                CertStatus::Unique => {
                    let reason = match (s.real, c.realness) {
                        (true, Realness::ProvedReal) | (false, Realness::ProvedNonReal) => None,
                        (_, Realness::Unknown) => Some(NotCertified::RealnessUnknown),
                        (r, _) => Some(NotCertified::RealnessDisagrees { reported_real: r }),
                    };
                    let b = c
                        .enclosure
                        .map(|z| ComplexInterval::new(z.re.scale(l), z.im.scale(l)));
                    (Some(b), reason)
                }
            };
            SolutionCertificate {
                certified: false,
                status: c.status,
                realness: c.realness,
                enclosure,
                reason,
            }
        })
        .collect();
    for i in 0..certs.len() {
        for j in i + 1..certs.len() {
            if certs[i].status.is_unique()
                && certs[j].status.is_unique()
                && !complex_boxes_disjoint(&certs[i].enclosure, &certs[j].enclosure)
            {
                per[i]
                    .reason
                    .get_or_insert(NotCertified::Overlaps { other: j });
                per[j]
                    .reason
                    .get_or_insert(NotCertified::Overlaps { other: i });
            }
        }
    }
    for p in &mut per {
        p.certified = p.reason.is_none();
    }
    let report = check_solution_set(&certs, BEZOUT_BOUND);
    let n_cert = per.iter().filter(|p| p.certified).count();
    let incomplete = if fk.solutions.len() < BEZOUT_BOUND {
        Some(Incomplete::TooFewSolutions {
            found: fk.solutions.len(),
            at_infinity: fk.at_infinity,
        })
    } else if n_cert < fk.solutions.len() || !report.complete {
        Some(Incomplete::Uncertified {
            count: fk.solutions.len() - n_cert,
        })
    } else {
        None
    };
    CertifiedFk {
        complete: incomplete.is_none(),
        per_solution: per,
        incomplete,
        report,
    }
}
