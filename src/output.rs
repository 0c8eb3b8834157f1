//! JSON documents of the CLI (docs/cli.md; the keys are normative) and table helpers.

use legsight_solver::hidden::{HiddenFk, HiddenSolution};
use serde::Serialize;
use std::io::Write;

/// Writes `text` and a newline to stdout. A closed pipe (`legsight ... | head`) surfaces as an
/// `io::Error` of kind `BrokenPipe`, which `main` turns into a quiet exit.
pub fn emit(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    if !text.ends_with('\n') {
        out.write_all(b"\n")?;
    }
    out.flush()?;
    Ok(())
}

/// One solution of `fk --json` and of a batch output line.
#[derive(Debug, Serialize)]
pub struct SolutionJson {
    /// `[[re, im] x3]` (m).
    pub t: [[f64; 2]; 3],
    /// Real solution.
    pub real: bool,
    /// Real, positive and within the leg range.
    pub physical: bool,
    /// Platform position of a real solution.
    pub position: Option<[f64; 3]>,
    /// Quaternion `[w, x, y, z]`, `w >= 0`, of a real solution.
    pub quaternion: Option<[f64; 4]>,
    /// Largest relative residual of the three quadrics.
    pub residual: f64,
    /// Proved by an interval certificate (null when not asked).
    pub certified: Option<bool>,
    /// Reciprocal condition number of the quadrics' Jacobian (small: near a Type 2 singularity).
    pub rcond: f64,
}

/// The `fk --json` document and a batch output line.
#[derive(Debug, Serialize)]
pub struct FkJson {
    /// The caller's id (batch) or null.
    pub id: serde_json::Value,
    /// 1-based observed legs.
    pub legs: [usize; 3],
    /// Number of real solutions.
    pub n_real: usize,
    /// Proved complete (null without `--certify`).
    pub complete: Option<bool>,
    /// The solutions: real first.
    pub solutions: Vec<SolutionJson>,
    /// Solutions at infinity (octic degree drop).
    pub at_infinity: usize,
    /// Coincident solutions remained (double root: Type 2 singularity of the hidden robot).
    pub clustered: bool,
    /// Why the solution set is a curve rather than finitely many points (null otherwise).
    pub degenerate: Option<String>,
}

fn solution_json(s: &HiddenSolution, certified: Option<bool>) -> SolutionJson {
    SolutionJson {
        t: s.t.map(|v| [v.re, v.im]),
        real: s.real,
        physical: s.physical,
        position: s.pose.map(|p| p.position_array()),
        quaternion: s.pose.map(|p| p.canonical_quaternion()),
        residual: s.residual,
        certified,
        rcond: s.rcond,
    }
}

impl FkJson {
    /// Builds the document from a solve, with optional per-solution certificates and completeness.
    pub fn new(
        id: serde_json::Value,
        fk: &HiddenFk,
        certified: Option<&[bool]>,
        complete: Option<bool>,
    ) -> Self {
        Self {
            id,
            legs: fk.legs.one_based(),
            n_real: fk.n_real(),
            // A curve of solutions is never complete as a list of points.
            complete: if fk.degenerate.is_some() {
                Some(false)
            } else {
                complete
            },
            solutions: fk
                .solutions
                .iter()
                .enumerate()
                .map(|(i, s)| solution_json(s, certified.map(|c| c[i])))
                .collect(),
            at_infinity: fk.at_infinity,
            clustered: fk.clustered,
            degenerate: fk.degenerate.clone(),
        }
    }
}

/// Formats a complex number compactly for tables.
pub fn complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        format!("{re:>9.5}")
    } else {
        format!("{re:>9.5}{:+.5}i", im)
    }
}
