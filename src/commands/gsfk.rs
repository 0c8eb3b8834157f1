//! `legsight gsfk`: the GS platform's own forward geometry (all 40 assembly modes for six leg
//! lengths, optionally proved complete), single, batch, or compared with the hidden robots.

use crate::args::{Common, parse_pose};
use crate::batch_stream::stream_batch;
use crate::output::emit;
use anyhow::{Context, Result, bail};
use legsight_solver::Robot;
use legsight_solver::gs::{
    self, Comparison, ComparisonDocument, GsFk, GsFkDocument, GsOptions, GsPlatform, batch,
};
use std::fmt::Write as _;

/// Arguments of `gsfk`.
#[derive(Debug, clap::Args)]
pub struct GsfkArgs {
    /// Six leg lengths `l1,l2,l3,l4,l5,l6` (m).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "pose")]
    pub lengths: Option<String>,
    /// Solve for the leg lengths the robot has at this pose: `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// JSON-lines input file (or /dev/stdin): one problem a line (`lengths` or `pose`, optional
    /// `robot`), one JSON line out a line.
    #[arg(long, conflicts_with_all = ["lengths", "pose", "compare"])]
    pub batch: Option<String>,
    /// Prove each solution with a Krawczyk certificate (and its realness) and the set complete.
    #[arg(long)]
    pub certify: bool,
    /// With --pose: the hidden robot's real assembly modes for every leg triple beside the GS
    /// platform's, and which of them are not GS modes (their leg lengths differ).
    #[arg(long, requires = "pose")]
    pub compare: bool,
    /// Lines per parallel chunk in batch mode (bounds memory).
    #[arg(long, default_value_t = 1024, hide = true)]
    pub chunk: usize,
    #[command(flatten)]
    pub common: Common,
}

fn options(certify: bool) -> GsOptions {
    GsOptions {
        certify,
        ..GsOptions::default()
    }
}

/// Parses `l1,..,l6`.
pub fn parse_lengths(text: &str) -> Result<[f64; 6]> {
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>().map_err(|_| {
                anyhow::anyhow!("invalid leg lengths: '{s}' is not a number in '{text}'")
            })
        })
        .collect::<Result<_>>()?;
    Ok(gs::check_lengths(&values)?)
}

/// Runs `gsfk`.
pub fn run(a: &GsfkArgs) -> Result<()> {
    if let Some(path) = &a.batch {
        return run_batch(a, path);
    }
    if a.compare {
        return run_compare(a);
    }
    let platform = GsPlatform::from_spec(&a.common.robot)?;
    let fk = match (&a.lengths, &a.pose) {
        (Some(l), None) => gs::solve(&platform, &parse_lengths(l)?, &options(a.certify))?,
        (None, Some(p)) => gs::solve_at_pose(&platform, &parse_pose(p)?, &options(a.certify))?,
        _ => bail!("give --lengths l1,..,l6 or --pose P (or --batch FILE)"),
    };
    if a.common.json {
        emit(&serde_json::to_string_pretty(&GsFkDocument::new(
            serde_json::Value::Null,
            &fk,
        ))?)
    } else {
        emit(&table(&fk))
    }
}

fn fmt_complex(z: [f64; 2]) -> String {
    if z[1] == 0.0 {
        format!("{:.4}", z[0])
    } else {
        format!("{:.4}{:+.4}i", z[0], z[1])
    }
}

/// Values that round to zero print as 0.0000, never -0.0000.
fn tidy(v: f64) -> f64 {
    if v.abs() < 5e-5 { 0.0 } else { v }
}

/// The human-readable table of one solve.
pub fn table(fk: &GsFk) -> String {
    let mut o = String::new();
    if let Some(why) = &fk.singular {
        let _ = writeln!(o, "GS platform not solved: {why}");
        return o;
    }
    let _ = writeln!(
        o,
        "GS platform forward geometry: {} solutions, {} real{}",
        fk.solutions.len(),
        fk.n_real(),
        if fk.at_infinity > 0 {
            format!(
                " ({} of the {} paths went to infinity: no pose)",
                fk.at_infinity,
                gs::ROOT_COUNT
            )
        } else {
            String::new()
        }
    );
    let _ = writeln!(
        o,
        "{:>2}  {:<4} {:<4} {:<66} {:<34} {:>8}",
        "#", "real", "cert", "position (m)", "quaternion (w,x,y,z)", "residual"
    );
    for (i, s) in fk.solutions.iter().enumerate() {
        let (pos, quat) = match (s.pose, s.position_complex) {
            (Some(p), _) => {
                let x = p.position_array().map(tidy);
                let q = p.canonical_quaternion().map(tidy);
                (
                    format!("({:.4}, {:.4}, {:.4})", x[0], x[1], x[2]),
                    format!("({:.4}, {:.4}, {:.4}, {:.4})", q[0], q[1], q[2], q[3]),
                )
            }
            (None, Some(p)) => {
                let c = p.map(|z| fmt_complex([tidy(z.re), tidy(z.im)]));
                (format!("({}, {}, {})", c[0], c[1], c[2]), "-".into())
            }
            (None, None) => ("-".into(), "-".into()),
        };
        let cert = match s.certified {
            None => "-",
            Some(true) => "yes",
            Some(false) => "no",
        };
        let _ = writeln!(
            o,
            "{:>2}  {:<4} {:<4} {:<66} {:<34} {:>8.1e}",
            i + 1,
            if s.real { "yes" } else { "no" },
            cert,
            pos,
            quat,
            s.residual
        );
    }
    match fk.complete {
        Some(true) => {
            let _ = writeln!(
                o,
                "solution set proved complete: {} disjoint certified solutions (the generic number), \
                 so no other nonsingular assembly mode exists",
                gs::ROOT_COUNT
            );
        }
        Some(false) => {
            let n = fk
                .solutions
                .iter()
                .filter(|s| s.certified == Some(true))
                .count();
            let why = if fk.at_infinity > 0 {
                format!(
                    "; {} paths went to infinity, so this geometry has fewer than {} finite \
                     solutions and the root count cannot prove the set complete",
                    fk.at_infinity,
                    gs::ROOT_COUNT
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                o,
                "solution set not proved complete: {n} of {} certified after {} tracking run(s){why}",
                gs::ROOT_COUNT,
                fk.attempts
            );
        }
        None => {}
    }
    o
}

/// The human-readable comparison.
pub fn compare_table(c: &Comparison) -> String {
    let mut o = String::new();
    let l = c.lengths.map(|v| format!("{v:.4}"));
    let _ = writeln!(o, "pose {}; leg lengths (m) {}", c.pose, l.join(", "));
    let proved = match c.gs.complete {
        Some(true) => ", proved complete",
        Some(false) => ", not proved complete",
        None => "",
    };
    let infinity = if c.gs.at_infinity > 0 {
        format!(
            " ({} of the {} paths went to infinity: no pose)",
            c.gs.at_infinity,
            gs::ROOT_COUNT
        )
    } else {
        String::new()
    };
    let _ = writeln!(
        o,
        "GS platform: {} real assembly modes of {} solutions{proved}{infinity}",
        c.gs.n_real(),
        c.gs.solutions.len()
    );
    for (i, s) in c.gs.solutions.iter().enumerate().filter(|(_, s)| s.real) {
        if let Some(p) = s.pose {
            let _ = writeln!(o, "  GS mode {:>2}: {p}", i + 1);
        }
    }
    for t in &c.triples {
        let n = t.not_gs_modes();
        let _ = writeln!(
            o,
            "legs {}: {} real hidden modes, {n} not {}",
            t.legs,
            t.modes.len(),
            if n == 1 { "a GS mode" } else { "GS modes" }
        );
        for m in &t.modes {
            let what = match (m.is_gs_mode, m.gs_mode) {
                (true, Some(i)) if m.is_given_pose => format!("GS mode {} (the given pose)", i + 1),
                (true, Some(i)) => format!("GS mode {}", i + 1),
                (true, None) => "same leg lengths (GS mode)".to_string(),
                (false, _) => format!(
                    "not a GS mode: leg lengths differ by up to {:.1} mm",
                    1e3 * m.max_length_difference
                ),
            };
            let _ = writeln!(o, "  {}  {what}", m.pose);
        }
    }
    o
}

fn run_compare(a: &GsfkArgs) -> Result<()> {
    let robot = Robot::from_spec(&a.common.robot)?;
    let pose = parse_pose(a.pose.as_deref().context("--compare needs --pose")?)?;
    let c = gs::compare_at_pose(&robot, &pose, &options(a.certify))?;
    if a.common.json {
        emit(&serde_json::to_string_pretty(&ComparisonDocument::new(&c))?)
    } else {
        emit(&compare_table(&c))
    }
}

fn render_line(line: &str, default: &GsPlatform, certify: bool) -> String {
    let (id, problem) = batch::parse_line(line);
    match problem.and_then(|p| p.solve(default, &options(certify))) {
        Ok(fk) => serde_json::to_string(&GsFkDocument::new(id, &fk))
            .unwrap_or_else(|e| format!("{{\"id\":null,\"error\":\"serialisation: {e}\"}}")),
        Err(e) => serde_json::json!({"id": id, "error": e.to_string()}).to_string(),
    }
}

fn run_batch(a: &GsfkArgs, path: &str) -> Result<()> {
    let default = GsPlatform::from_spec(&a.common.robot)?;
    stream_batch(path, a.chunk, |line| render_line(line, &default, a.certify))
}
