//! `legsight fk`: the hidden-robot forward geometry, single or batch.

use crate::args::{Common, parse_directions, parse_legs, parse_pose, robot_and_camera};
use crate::batch_stream::stream_batch;
use crate::output::{FkJson, complex, emit};
use anyhow::{Context, Result, bail};
use legsight_solver::camera::{Camera, parse_limbs};
use legsight_solver::hidden::{self, CertifiedFk, HiddenFk};
use legsight_solver::{Robot, RootFinder, batch};

/// Parses `--roots`.
fn parse_root_finder(text: &str) -> std::result::Result<RootFinder, String> {
    text.parse()
        .map_err(|e: legsight_solver::SolverError| e.to_string())
}
use std::fmt::Write as _;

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
    #[arg(long, allow_hyphen_values = true, conflicts_with = "limbs")]
    pub directions: Option<String>,
    /// Observed limbs, the pixel lines `a u + b v + c = 0` of both limbs of each leg (any scale
    /// and sign): `a,b,c;a,b,c|a,b,c;a,b,c|a,b,c;a,b,c`, in the order of `--legs`; rebuilt into
    /// directions by the camera.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "pose")]
    pub limbs: Option<String>,
    /// `deltalab` or a camera file (TOML or JSON) that rebuilds `--limbs` (and batch `limbs`);
    /// default: the `[camera]` table of the robot file, else the DeltaLab camera for
    /// `--robot deltalab`.
    #[arg(long)]
    pub camera: Option<String>,
    /// JSON-lines input file (or /dev/stdin): one problem a line, one JSON line out a line.
    #[arg(long, conflicts_with_all = ["legs", "pose", "directions", "limbs"])]
    pub batch: Option<String>,
    /// Prove each solution with an interval (Krawczyk) certificate and the solution set complete.
    #[arg(long)]
    pub certify: bool,
    /// Root finder of the octic: `laguerre` (fast, companion eigensolver as fallback) or
    /// `companion` (the companion-matrix eigenvalues from the start).
    #[arg(long, default_value = "laguerre", value_parser = parse_root_finder)]
    pub roots: RootFinder,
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
    if a.camera.is_some() && a.directions.is_some() {
        bail!("--camera rebuilds --limbs; --directions are leg directions already (drop --camera)");
    }
    let fk = match (&a.pose, &a.directions, &a.limbs) {
        (Some(p), None, None) => {
            let pose = parse_pose(p)?;
            if a.camera.is_some() {
                // Through the camera: the noiseless limbs at the pose, rebuilt.
                let (robot, camera) = robot_and_camera(&a.common, a.camera.as_deref())?;
                let scene = camera.scene(&robot, &pose)?;
                let mut limbs = [[[0.0; 3]; 2]; 3];
                for (m, &l) in triple.0.iter().enumerate() {
                    limbs[m] = scene.pixel_lines(l)?.map(|x| x.to_array());
                }
                camera.solve_from_limbs(&robot, triple, &limbs)?
            } else {
                hidden::solve_at_pose_with(&robot, triple, &pose, a.roots)?
            }
        }
        (None, Some(d), None) => {
            let dirs = parse_directions(d)?;
            if dirs.len() != 3 {
                bail!("expected 3 directions (one per leg), got {}", dirs.len());
            }
            hidden::solve_with(&robot, triple, &[dirs[0], dirs[1], dirs[2]], a.roots)?
        }
        (None, None, Some(l)) => {
            let limbs = parse_limbs(l)?;
            let (robot, camera) = robot_and_camera(&a.common, a.camera.as_deref())?;
            camera.solve_from_limbs(&robot, triple, &[limbs[0], limbs[1], limbs[2]])?
        }
        _ => bail!("give one of --pose, --directions and --limbs"),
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
    if let Some(why) = &fk.degenerate {
        let _ = writeln!(
            o,
            "hidden 3-UPS robot, legs {}: degenerate observation: {why}",
            fk.legs
        );
        return o;
    }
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

/// The camera of a batch run: resolved once, or why there is none (reported on the lines
/// that need one).
type BatchCamera = std::result::Result<Camera, String>;

/// One output line for one input line.
fn render_line(
    line: &str,
    deltalab: &Robot,
    camera: &BatchCamera,
    certify: bool,
    finder: RootFinder,
) -> String {
    let (id, problem) = batch::parse_line(line);
    let solved = problem.and_then(|p| {
        let needs_camera =
            matches!(p.observation, batch::Observation::Limbs(_)) && p.camera.is_none();
        match (camera, needs_camera) {
            (Err(why), true) => Err(legsight_solver::SolverError::InvalidInput(format!(
                "a `limbs` line needs a camera: {why}"
            ))),
            _ => p.solve_with(deltalab, camera.as_ref().ok(), finder),
        }
    });
    match solved {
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
    // An explicit --camera must load (a bad one is a command-line error); otherwise the robot
    // file's camera or the DeltaLab default, needed only by `limbs` lines.
    let camera: BatchCamera = match &a.camera {
        Some(_) => Ok(robot_and_camera(&a.common, a.camera.as_deref())?.1),
        None => robot_and_camera(&a.common, None)
            .map(|(_, c)| c)
            .map_err(|e| format!("{e:#}")),
    };
    stream_batch(path, a.chunk, |line| {
        render_line(line, &deltalab, &camera, a.certify, a.roots)
    })
}
