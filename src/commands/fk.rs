//! `legsight fk`: the hidden-robot forward geometry, single or batch.

use crate::args::{Common, parse_directions, parse_legs, parse_pose};
use crate::output::{FkJson, complex, emit};
use anyhow::{Context, Result, bail};
use legsight_solver::hidden::{self, CertifiedFk, HiddenFk};
use legsight_solver::{Robot, batch};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader, BufWriter, Write};

/// Arguments of `fk`.
#[derive(Debug, clap::Args)]
pub struct FkArgs {
    /// Observed legs, e.g. `1,2,4`.
    #[arg(long)]
    pub legs: Option<String>,
    /// Pose at which to observe the legs: `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "directions")]
    pub pose: Option<String>,
    /// Observed directions `ux,uy,uz;ux,uy,uz;ux,uy,uz`, in the order of `--legs`.
    #[arg(long, allow_hyphen_values = true)]
    pub directions: Option<String>,
    /// JSON-lines input file (or /dev/stdin): one problem a line, one JSON line out a line.
    #[arg(long, conflicts_with_all = ["legs", "pose", "directions"])]
    pub batch: Option<String>,
    /// Prove each solution with an interval (Krawczyk) certificate and the solution set complete.
    #[arg(long)]
    pub certify: bool,
    /// Lines per parallel chunk in batch mode (bounds memory).
    #[arg(long, default_value_t = 4096, hide = true)]
    pub chunk: usize,
    #[command(flatten)]
    pub common: Common,
}

/// Runs `fk`.
pub fn run(a: &FkArgs) -> Result<()> {
    if let Some(path) = &a.batch {
        return run_batch(a, path);
    }
    let robot = a.common.robot()?;
    let legs = a
        .legs
        .as_deref()
        .context("--legs is required (or --batch FILE)")?;
    let set = parse_legs(legs)?;
    let triple = set.as_triple().with_context(|| {
        format!(
            "fk needs exactly 3 legs for a hidden 3-UPS robot, got {}",
            set.len()
        )
    })?;
    let fk = match (&a.pose, &a.directions) {
        (Some(p), None) => hidden::solve_at_pose(&robot, triple, &parse_pose(p)?)?,
        (None, Some(d)) => {
            let dirs = parse_directions(d)?;
            if dirs.len() != 3 {
                bail!("expected 3 directions (one per leg), got {}", dirs.len());
            }
            hidden::solve(&robot, triple, &[dirs[0], dirs[1], dirs[2]])?
        }
        _ => bail!("give either --pose or --directions"),
    };
    let cert = a.certify.then(|| hidden::certify(&fk));
    if a.common.json {
        emit(&serde_json::to_string_pretty(&fk_json(
            serde_json::Value::Null,
            &fk,
            cert.as_ref(),
        ))?)
    } else {
        emit(&table(&fk, cert.as_ref()))
    }
}

/// The JSON document of one solve, with `certified` / `complete` filled when certified.
fn fk_json(id: serde_json::Value, fk: &HiddenFk, cert: Option<&CertifiedFk>) -> FkJson {
    let flags = cert.map(|c| c.certified_flags());
    FkJson::new(id, fk, flags.as_deref(), cert.map(|c| c.complete))
}

/// The human-readable table of one solve.
pub fn table(fk: &HiddenFk, cert: Option<&CertifiedFk>) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "hidden 3-UPS robot, legs {}: {} solutions, {} real{}{}",
        fk.legs,
        fk.solutions.len(),
        fk.n_real(),
        if fk.at_infinity > 0 {
            format!(", {} at infinity", fk.at_infinity)
        } else {
            String::new()
        },
        if fk.clustered {
            " (coincident solutions: near a Type 2 singularity)"
        } else {
            ""
        }
    );
    let [l0, l1, l2] = fk.legs.one_based();
    let _ = writeln!(
        o,
        "{:>2}  {:<4} {:<4} {:<4} {:>20} {:>20} {:>20}  {:<26} {:<34} {:>8} {:>8}",
        "#",
        "real",
        "phys",
        "cert",
        format!("t{l0} (m)"),
        format!("t{l1} (m)"),
        format!("t{l2} (m)"),
        "position (m)",
        "quaternion (w,x,y,z)",
        "residual",
        "rcond"
    );
    for (i, s) in fk.solutions.iter().enumerate() {
        let (pos, quat) = match s.pose {
            Some(p) => {
                // Values that round to zero print as 0.0000, never -0.0000.
                let c = |v: f64| if v.abs() < 5e-5 { 0.0 } else { v };
                let x = p.position_array().map(c);
                let q = p.canonical_quaternion().map(c);
                (
                    format!("({:.4}, {:.4}, {:.4})", x[0], x[1], x[2]),
                    format!("({:.4}, {:.4}, {:.4}, {:.4})", q[0], q[1], q[2], q[3]),
                )
            }
            None => ("-".into(), "-".into()),
        };
        let _ = writeln!(
            o,
            "{:>2}  {:<4} {:<4} {:<4} {:>20} {:>20} {:>20}  {:<26} {:<34} {:>8.1e} {:>8.1e}",
            i + 1,
            if s.real { "yes" } else { "no" },
            if s.physical { "yes" } else { "no" },
            match cert {
                None => "-",
                Some(c) if c.per_solution[i].certified => "yes",
                Some(_) => "no",
            },
            complex(s.t[0].re, s.t[0].im),
            complex(s.t[1].re, s.t[1].im),
            complex(s.t[2].re, s.t[2].im),
            pos,
            quat,
            s.residual,
            s.rcond
        );
    }
    if let Some(c) = cert {
        for (i, p) in c.per_solution.iter().enumerate() {
            if let Some(r) = &p.reason {
                let _ = writeln!(o, "solution {} not certified: {r}", i + 1);
            }
        }
        match &c.incomplete {
            None => {
                let _ = writeln!(
                    o,
                    "solution set proved complete: 8 disjoint certified boxes (Bezout bound 8)"
                );
            }
            Some(why) => {
                let _ = writeln!(o, "solution set not proved complete: {why}");
            }
        }
    }
    o
}

/// One output line for one input line (`None`: the line was not UTF-8).
fn render_line(line: Option<&str>, deltalab: &Robot, certify: bool) -> String {
    let Some(line) = line else {
        return serde_json::json!({"id": null, "error": "malformed line: not valid UTF-8"})
            .to_string();
    };
    let (id, problem) = batch::parse_line(line);
    match problem.and_then(|p| p.solve(deltalab)) {
        Ok(fk) => {
            let cert = certify.then(|| hidden::certify(&fk));
            serde_json::to_string(&fk_json(id, &fk, cert.as_ref()))
                .unwrap_or_else(|e| format!("{{\"id\":null,\"error\":\"serialisation: {e}\"}}"))
        }
        Err(e) => serde_json::json!({"id": id, "error": format!("{e:#}")}).to_string(),
    }
}

fn run_batch(a: &FkArgs, path: &str) -> Result<()> {
    let deltalab = a.common.robot()?;
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open batch file {path}"))?;
    let reader = BufReader::new(file);
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let chunk_size = a.chunk.max(1);
    let mut chunk: Vec<Option<String>> = Vec::with_capacity(chunk_size);
    // Lines as bytes: a line that is not UTF-8 is a bad line (an error line), not the end.
    let mut lines = reader.split(b'\n');
    loop {
        chunk.clear();
        for line in lines.by_ref() {
            let bytes = line.with_context(|| format!("cannot read batch file {path}"))?;
            let line = String::from_utf8(bytes).ok();
            if line.as_deref().is_some_and(|l| l.trim().is_empty()) {
                continue;
            }
            chunk.push(line);
            if chunk.len() == chunk_size {
                break;
            }
        }
        if chunk.is_empty() {
            break;
        }
        let rendered: Vec<String> = chunk
            .par_iter()
            .map(|l| render_line(l.as_deref(), &deltalab, a.certify))
            .collect();
        for r in rendered {
            writeln!(out, "{r}")?;
        }
    }
    out.flush()?;
    Ok(())
}
