//! The forward geometry of the Gough-Stewart platform itself: all assembly modes for six leg
//! lengths, with a proof that none was lost.
//!
//! The paper's point is that the hidden robot "has assembly modes ... different from those of
//! the GS platform"; this module computes the GS side of that comparison ([`compare`]).
//!
//! # Formulation ([`study`])
//!
//! A pose is a Study point `(e, g)` (rotation quaternion `e`, `g = p e / 2`); the Study quadric
//! `e.g = 0`, the six leg quadrics `c_n (e.e) + 4 (g.g) + g^T K_n e + e^T S_n e = 0` and an
//! affine chart `h.e = 1` form eight quadrics in eight unknowns with no rotation-parametrisation
//! singularity. For a general platform this system has 40 isolated solutions, all nonsingular
//! (Raghavan 1993; Ronga and Vust 1995; Lazard 1993; Wampler 1996).
//!
//! # Algorithm ([`solve`](mod@solve))
//!
//! 1. *Architectural singularity* ([`singular`]): if the six leg lines are linearly dependent at
//!    random poses, the platform's forward geometry has curves of solutions (or none); it is
//!    reported as such ([`GsFk::singular`]) and not solved.
//! 2. *Normalisation* ([`problem`]): shift both frames to the joints' centroids and divide by a
//!    power of two near the robot size.
//! 3. *Parameter homotopy* ([`homotopy`], [`track`]): the 40 solutions of a stored generic complex
//!    start problem ([`start`], found once by monodromy, [`monodromy`]) are tracked to the target
//!    along `q(s) = (1 - lambda) q0 + lambda q1`, `lambda = s / (s + gamma (1 - s))`, with a
//!    random complex `gamma` and a random complex chart; RK4 predictor, Newton corrector,
//!    adaptive steps; Newton polish at the end. The six legs are evaluated at once in
//!    split-complex lanes ([`lanes`]). For a real problem every end point brings its
//!    conjugate, and the paths after the first [`solve::FIRST_PATHS`] are tracked only while
//!    the set is incomplete. Two paths never end at the same solution: when two do (one
//!    jumped to the other's path), both are tracked again with smaller steps
//!    ([`TrackOptions::careful`]) if the set is still incomplete after the 40, as are the
//!    paths that failed.
//! 4. *Certification* ([`certified`]): every end point is moved to a real chart `r.e = 1` and
//!    proved by the Krawczyk test of `legsight-certify` on the system with interval coefficients
//!    (so the proof is about the user's exact input); realness is proved as well (real boxes
//!    contract symmetrically, non-real ones exclude the reals).
//! 5. *Retry*: when fewer than 40 distinct certified solutions are found, the tracking is run
//!    again with another `gamma` and chart ([`GsOptions::attempts`] in all) and the results are
//!    merged.
//!
//! # Guarantee
//!
//! [`GsFk::complete`] is `Some(true)` only when 40 solutions are certified, each in a box that
//! holds exactly one solution with a nonsingular Jacobian, the boxes pairwise disjoint. Such a
//! problem has no other nonsingular solution: the number of nonsingular isolated solutions of a
//! member of a polynomial family never exceeds the generic number (each one continues
//! analytically to nearby generic members, distinct ones staying distinct; Morgan and Sommese
//! 1989; Sommese and Wampler 2005, Thm 7.1.1), and the generic number of this family is 40.
//! Every real solution is a real assembly mode (a pose with the given leg lengths). Solutions
//! that could not be proved are still reported, with `certified: false`; at a singular
//! configuration of the GS platform (two assembly modes meeting) the set cannot be proved
//! complete and says so.
//!
//! ```
//! use legsight_solver::gs::{self, GsOptions, GsPlatform};
//! use legsight_solver::Pose;
//! use nalgebra::{UnitQuaternion, Vector3};
//! // A general (non-planar, non-symmetric) platform.
//! let base = [[0.28, 0.03, 0.01], [0.12, 0.25, -0.02], [-0.16, 0.22, 0.02],
//!             [-0.27, -0.05, 0.0], [-0.06, -0.26, -0.01], [0.19, -0.17, 0.03]];
//! let platform = [[0.15, 0.09, 0.0], [0.02, 0.18, 0.01], [-0.12, 0.13, -0.01],
//!                 [-0.17, -0.03, 0.02], [-0.02, -0.16, 0.0], [0.14, -0.1, -0.02]];
//! let robot = GsPlatform::new(base.map(Vector3::from), platform.map(Vector3::from)).unwrap();
//! let pose = Pose::new(Vector3::new(0.03, -0.02, 0.36),
//!                      UnitQuaternion::from_euler_angles(0.1, -0.15, 0.3));
//! let fk = gs::solve_at_pose(&robot, &pose, &GsOptions::certified()).unwrap();
//! // At most 40 isolated solutions; `complete` says whether all of them were proved.
//! assert!(fk.solutions.len() <= 40);
//! assert!(fk.complete != Some(true) || fk.solutions.len() == 40);
//! // The pose the lengths came from is one of the real assembly modes.
//! let (_, d) = fk.nearest_to(&pose, robot.scale()).unwrap();
//! assert!(d < 1e-9);
//! ```

pub mod batch;
pub mod certified;
pub mod compare;
pub mod document;
pub mod error;
pub mod homotopy;
pub mod lanes;
pub mod lu;
pub mod monodromy;
pub mod platform;
pub mod problem;
pub mod quat;
pub mod rng;
pub mod singular;
pub mod solve;
pub mod start;
#[rustfmt::skip]
mod start_data;
pub mod study;
pub mod track;

pub use compare::{Comparison, HiddenMode, TripleComparison, compare_at_pose};
pub use document::{ComparisonDocument, GsFkDocument, GsSolutionDocument};
pub use error::{GsError, GsResult};
pub use platform::{DIETMAIER_LENGTHS, GsPlatform, check_lengths};
pub use track::TrackOptions;

use crate::pose::Pose;
use problem::Problem;
use study::{C, Vec8};

/// The generic number of solutions of the GS forward geometry.
pub const ROOT_COUNT: usize = monodromy::ROOT_COUNT;

/// Options of [`solve()`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GsOptions {
    /// Prove each solution (Krawczyk) and the set complete.
    pub certify: bool,
    /// Tracking runs (each with a fresh `gamma` and chart) before giving up on 40 solutions.
    pub attempts: usize,
    /// Seed of the random `gamma` and charts (the solve is deterministic for a given seed).
    pub seed: u64,
    /// Path-tracking tuning.
    pub track: TrackOptions,
}

impl Default for GsOptions {
    fn default() -> Self {
        Self {
            certify: false,
            attempts: 3,
            seed: 0x6a5f_17a1_40c0_ffee,
            track: TrackOptions::default(),
        }
    }
}

impl GsOptions {
    /// The defaults with certification on.
    pub fn certified() -> Self {
        Self {
            certify: true,
            ..Self::default()
        }
    }
}

/// One solution of the GS forward geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GsSolution {
    /// Real solution (proved real when certified).
    pub real: bool,
    /// The pose of a real solution.
    pub pose: Option<Pose>,
    /// The (complex) position `p` of the platform frame: for a complex solution, the position
    /// of the complex pose `(R(e) / (e.e), 2 g conj(e) / (e.e))`; `None` for an isotropic Study
    /// point (`e.e = 0`, no pose).
    pub position_complex: Option<[C; 3]>,
    /// The normalised Study point in the certification chart ([`problem`], [`certified`]).
    pub study: Vec8,
    /// Largest relative residual of the eight quadrics at the solution.
    pub residual: f64,
    /// Proved by a Krawczyk certificate with its realness (`None`: not asked).
    pub certified: Option<bool>,
    /// Pivot ratio of the Jacobian's LU at the solution (a cheap conditioning figure; near 0 at
    /// a singular configuration).
    pub pivot_ratio: f64,
}

/// All solutions of one GS forward problem.
#[derive(Debug, Clone, PartialEq)]
pub struct GsFk {
    /// The leg lengths solved for.
    pub lengths: [f64; 6],
    /// The distinct solutions found, real ones first.
    pub solutions: Vec<GsSolution>,
    /// `Some(true)`: 40 certified pairwise-disjoint solutions, hence no other nonsingular one
    /// (see the [module docs](self)); `Some(false)`: certification asked but not proved;
    /// `None`: not asked.
    pub complete: Option<bool>,
    /// `Some(reason)` for an architecturally singular platform (not solved).
    pub singular: Option<String>,
    /// Tracking runs made.
    pub attempts: usize,
    /// Path trackings that failed, over all runs (careful re-trackings included).
    pub failed_paths: usize,
    /// Paths of the last run that ended at infinity (no pose; see [`solve::AT_INFINITY`]). A
    /// special geometry (e.g. the DeltaLab robot: planar base and platform with three-fold
    /// symmetry) has fewer than 40 finite solutions; its set cannot be proved complete by the
    /// root count.
    pub at_infinity: usize,
}

impl GsFk {
    /// Number of real solutions.
    pub fn n_real(&self) -> usize {
        self.solutions.iter().filter(|s| s.real).count()
    }

    /// The real solutions.
    pub fn real_solutions(&self) -> impl Iterator<Item = &GsSolution> {
        self.solutions.iter().filter(|s| s.real)
    }

    /// The real solution nearest to `pose` and its distance `|dp| + L angle` (m), `L` a length
    /// weighting the angle (e.g. the robot size).
    pub fn nearest_to(&self, pose: &Pose, l: f64) -> Option<(usize, f64)> {
        self.solutions
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                s.pose
                    .map(|p| (i, p.distance_to(pose) + l * p.angle_to(pose)))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// All assembly modes of `platform` for the leg lengths `lengths` (see the [module docs](self)).
///
/// # Errors
/// [`GsError::InvalidLengths`] for lengths that are not finite and positive.
pub fn solve(platform: &GsPlatform, lengths: &[f64; 6], options: &GsOptions) -> GsResult<GsFk> {
    let lengths = check_lengths(lengths)?;
    if let Some(reason) = singular::architectural_singularity(platform) {
        return Ok(GsFk {
            lengths,
            solutions: Vec::new(),
            complete: options.certify.then_some(false),
            singular: Some(reason),
            attempts: 0,
            failed_paths: 0,
            at_infinity: 0,
        });
    }
    let mut pool = solve::Pool::new(Problem::new(platform, &lengths));
    pool.run(options);
    Ok(GsFk {
        lengths,
        solutions: pool.solutions(),
        complete: options.certify.then(|| pool.complete()),
        singular: None,
        attempts: pool.attempts,
        failed_paths: pool.failed_paths,
        at_infinity: pool.at_infinity,
    })
}

/// All assembly modes for the leg lengths the platform has at `pose` (inverse geometry, then
/// [`solve()`]); `pose` is one of the real solutions.
///
/// # Errors
/// As [`solve()`].
pub fn solve_at_pose(platform: &GsPlatform, pose: &Pose, options: &GsOptions) -> GsResult<GsFk> {
    solve(platform, &platform.lengths(pose), options)
}

#[cfg(test)]
mod tests;
