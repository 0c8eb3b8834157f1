//! The JSON documents of the GS forward geometry, as `legsight gsfk --json` prints them (and
//! one line per `gsfk --batch` line): [`GsFkDocument`] for a solve, [`ComparisonDocument`] for
//! `gsfk --compare` (docs/gs.md, docs/cli.md).
//!
//! `{"id", "lengths", "n_solutions", "n_real", "complete", "singular", "attempts",
//! "at_infinity", "solutions": [{"real", "position", "quaternion", "position_complex",
//! "residual", "certified"}]}`: `position` and `quaternion` (`w >= 0`) are null for complex
//! solutions, `position_complex` is `[[re, im] x3]`, `certified` and `complete` are null when
//! certification was not asked.
//!
//! ```
//! use legsight_solver::gs::{self, GsFkDocument, GsOptions, GsPlatform};
//! use legsight_solver::Pose;
//! let robot = GsPlatform::deltalab();
//! let fk = gs::solve_at_pose(&robot, &Pose::from_position(0.0, 0.0, 0.3), &GsOptions::default())
//!     .unwrap();
//! let doc = serde_json::to_value(GsFkDocument::new(serde_json::Value::Null, &fk)).unwrap();
//! assert_eq!(doc["n_solutions"], fk.solutions.len());
//! assert_eq!(doc["at_infinity"], fk.at_infinity);
//! assert!(doc["complete"].is_null());
//! ```

use super::{Comparison, GsFk};
use serde::Serialize;

/// One solution of the `gsfk` JSON document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GsSolutionDocument {
    /// Real solution.
    pub real: bool,
    /// Position of a real solution (m).
    pub position: Option<[f64; 3]>,
    /// Quaternion `[w, x, y, z]`, `w >= 0`, of a real solution.
    pub quaternion: Option<[f64; 4]>,
    /// The (complex) position `[[re, im] x3]` (null for an isotropic Study point).
    pub position_complex: Option<[[f64; 2]; 3]>,
    /// Largest relative residual of the eight quadrics.
    pub residual: f64,
    /// Proved by a certificate with its realness (null without --certify).
    pub certified: Option<bool>,
}

/// The `gsfk --json` document and a batch output line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GsFkDocument {
    /// The caller's id (batch) or null.
    pub id: serde_json::Value,
    /// The leg lengths solved for (m).
    pub lengths: [f64; 6],
    /// Number of distinct solutions found.
    pub n_solutions: usize,
    /// Number of real solutions.
    pub n_real: usize,
    /// Proved complete (null without --certify).
    pub complete: Option<bool>,
    /// Why the platform was not solved (architecturally singular), or null.
    pub singular: Option<String>,
    /// Tracking runs made (a run repeats with a new random gamma when solutions are missing).
    pub attempts: usize,
    /// Paths of the last run that went to infinity (no pose).
    pub at_infinity: usize,
    /// The solutions: real first.
    pub solutions: Vec<GsSolutionDocument>,
}

impl GsFkDocument {
    /// The document of one solve.
    pub fn new(id: serde_json::Value, fk: &GsFk) -> Self {
        Self {
            id,
            lengths: fk.lengths,
            n_solutions: fk.solutions.len(),
            n_real: fk.n_real(),
            complete: fk.complete,
            singular: fk.singular.clone(),
            attempts: fk.attempts,
            at_infinity: fk.at_infinity,
            solutions: fk
                .solutions
                .iter()
                .map(|s| GsSolutionDocument {
                    real: s.real,
                    position: s.pose.map(|p| p.position_array()),
                    quaternion: s.pose.map(|p| p.canonical_quaternion()),
                    position_complex: s.position_complex.map(|p| p.map(|z| [z.re, z.im])),
                    residual: s.residual,
                    certified: s.certified,
                })
                .collect(),
        }
    }
}

/// One real hidden mode of the comparison document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeDocument {
    /// The mode's position (m).
    pub position: [f64; 3],
    /// The mode's quaternion `[w, x, y, z]`, `w >= 0`.
    pub quaternion: [f64; 4],
    /// The six leg lengths the real robot would have at the mode (m).
    pub lengths: [f64; 6],
    /// `max_n |q_n(mode) - q_n(pose)|` (m).
    pub max_length_difference_m: f64,
    /// The leg lengths match those at the pose: the mode is also a GS mode.
    pub is_gs_mode: bool,
    /// The matching GS solution, 1-based (null unless a GS mode).
    pub gs_mode: Option<usize>,
    /// The mode is the pose the comparison was made at.
    pub is_given_pose: bool,
    /// Physical for the hidden robot (positive line parameters, within the leg range).
    pub physical: bool,
}

/// One leg triple of the comparison document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TripleDocument {
    /// The observed legs, 1-based.
    pub legs: [usize; 3],
    /// Number of real hidden modes.
    pub n_real: usize,
    /// Number of real hidden modes that are not GS modes.
    pub not_gs_modes: usize,
    /// The real hidden modes.
    pub modes: Vec<ModeDocument>,
}

/// The `gsfk --compare --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonDocument {
    /// The pose's position (m).
    pub position: [f64; 3],
    /// The pose's quaternion `[w, x, y, z]`, `w >= 0`.
    pub quaternion: [f64; 4],
    /// The leg lengths at the pose (m).
    pub lengths: [f64; 6],
    /// The GS platform's forward geometry for these lengths.
    pub gs: GsFkDocument,
    /// The hidden robot of every leg triple.
    pub triples: Vec<TripleDocument>,
}

impl ComparisonDocument {
    /// The document of one comparison.
    pub fn new(c: &Comparison) -> Self {
        ComparisonDocument {
            position: c.pose.position_array(),
            quaternion: c.pose.canonical_quaternion(),
            lengths: c.lengths,
            gs: GsFkDocument::new(serde_json::Value::Null, &c.gs),
            triples: c
                .triples
                .iter()
                .map(|t| TripleDocument {
                    legs: t.legs.one_based(),
                    n_real: t.modes.len(),
                    not_gs_modes: t.not_gs_modes(),
                    modes: t
                        .modes
                        .iter()
                        .map(|m| ModeDocument {
                            position: m.pose.position_array(),
                            quaternion: m.pose.canonical_quaternion(),
                            lengths: m.lengths,
                            max_length_difference_m: m.max_length_difference,
                            is_gs_mode: m.is_gs_mode,
                            gs_mode: m.gs_mode.map(|i| i + 1),
                            is_given_pose: m.is_given_pose,
                            physical: m.physical,
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}
