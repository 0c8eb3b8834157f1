//! Command-line arguments (clap derive) and the parsing of the shared argument types.

use anyhow::Result;
use clap::{Parser, Subcommand};
use legsight_solver::camera::{Camera, EdgeNoise};
use legsight_solver::{LegSet, Pose, Robot};
use nalgebra::Vector3;
use std::path::Path;

/// Forward geometry of the hidden robot of Gough-Stewart platforms steered by leg observation.
#[derive(Debug, Parser)]
#[command(name = "legsight", version, about)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Options every command shares.
#[derive(Debug, Clone, clap::Args)]
pub struct Common {
    /// `deltalab` (the paper's robot) or a robot file (TOML or JSON).
    #[arg(long, default_value = "deltalab", global = true)]
    pub robot: String,
    /// Print one JSON document instead of a table.
    #[arg(long, global = true)]
    pub json: bool,
}

impl Common {
    /// Loads the robot named by `--robot`.
    pub fn robot(&self) -> Result<Robot> {
        Ok(Robot::from_spec(&self.robot)?)
    }
}

/// A set-point motion: the start pose and the desired pose.
#[derive(Debug, Clone, clap::Args)]
pub struct MotionArgs {
    /// Start pose `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// Desired pose.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
}

impl MotionArgs {
    /// The two poses, each error naming its flag.
    pub fn poses(&self) -> Result<(Pose, Pose)> {
        use anyhow::Context;
        Ok((
            parse_pose(&self.from).context("--from")?,
            parse_pose(&self.to).context("--to")?,
        ))
    }
}

/// The observation path a motion is judged on, and the controller gain.
#[derive(Debug, Clone, clap::Args)]
pub struct PathArgs {
    /// Observation path: `servo` (what the ideal controller does) or `pose-line`.
    #[arg(long, default_value = "servo")]
    pub path: String,
    /// Controller gain (1/s): converts the path parameter into time on the servo path (and
    /// drives the simulations).
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub lambda: f64,
}

impl PathArgs {
    /// The validated path.
    pub fn kind(&self) -> Result<legsight_solver::track::PathKind> {
        parse_path(&self.path, self.lambda)
    }
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Hidden-robot forward geometry: all 8 assembly modes for three observed leg directions.
    Fk(crate::commands::fk::FkArgs),
    /// GS platform forward geometry: all 40 assembly modes for six leg lengths, proved complete
    /// with --certify; --compare sets them beside the hidden robots' modes.
    Gsfk(crate::commands::gsfk::GsfkArgs),
    /// Maximal pose errors (eq. 15) at one pose for 3 to 6 observed legs.
    Accuracy(crate::commands::accuracy::AccuracyArgs),
    /// Accuracy map over an (x, y) grid at fixed z and orientation (Fig. 4), CSV and PNG.
    Map(crate::commands::map::MapArgs),
    /// Assembly modes along a motion: all 8 hidden-robot solutions tracked from start to goal.
    Track(crate::commands::track::TrackArgs),
    /// Visual-servo simulation of the real robot under leg observation.
    Simulate(crate::commands::simulate::SimulateArgs),
    /// Leg-set selection for a motion: feasibility, accuracy, singularity margin, leg range.
    Select(crate::commands::select::SelectArgs),
    /// Which legs to observe along a trajectory, and where to switch.
    Plan(crate::commands::plan::PlanArgs),
    /// The main job: the paper's Section V analyses, tables and figures.
    Demo(crate::commands::demo::DemoArgs),
    /// The legs as a camera sees them: limb lines, visibility, rebuilt directions and their
    /// error covariance; `--png` draws the synthetic camera image.
    Observe(crate::commands::observe::ObserveArgs),
}

/// The robot of `--robot` and the camera of `--camera`: `deltalab` (the default DeltaLab
/// camera) or a camera file; without `--camera`, the `[camera]` table of the robot file, else
/// (with `--robot deltalab`) the default DeltaLab camera.
pub fn robot_and_camera(common: &Common, camera: Option<&str>) -> Result<(Robot, Camera)> {
    let (robot, table) = Robot::from_spec_with_camera(&common.robot)?;
    let camera = match camera {
        Some(spec) => Camera::from_spec(spec)?,
        None => match table {
            Some(c) => c,
            None if common.robot.eq_ignore_ascii_case("deltalab") => Camera::deltalab(),
            None => anyhow::bail!(
                "no camera: give --camera FILE (or --camera deltalab), or a [camera] table in the robot file {}",
                common.robot
            ),
        },
    };
    Ok((robot, camera))
}

/// The edge-noise model of `--sigma-px` and `--points`.
pub fn edge_noise(sigma_px: f64, points: usize) -> Result<EdgeNoise> {
    if !sigma_px.is_finite() || sigma_px < 0.0 {
        anyhow::bail!("--sigma-px must be finite and non-negative, got {sigma_px}");
    }
    Ok(EdgeNoise::new(sigma_px, points)?)
}

/// Parses a leg set `1,2,4`.
pub fn parse_legs(text: &str) -> Result<LegSet> {
    Ok(LegSet::parse(text)?)
}

/// Parses a pose `x,y,z` or `x,y,z,qw,qx,qy,qz`.
pub fn parse_pose(text: &str) -> Result<Pose> {
    Ok(Pose::parse(text)?)
}

/// Parses `ux,uy,uz;ux,uy,uz;...` into directions (validated later, with the legs they belong to).
pub fn parse_directions(text: &str) -> Result<Vec<Vector3<f64>>> {
    Ok(legsight_solver::legs::parse_directions(text)?)
}

/// Parses `--path servo|pose-line` with the gain `--lambda` (finite and positive either way).
pub fn parse_path(path: &str, lambda: f64) -> Result<legsight_solver::track::PathKind> {
    use legsight_solver::track::PathKind;
    if !(lambda.is_finite() && lambda > 0.0) {
        anyhow::bail!("--lambda must be finite and positive, got {lambda}");
    }
    match path {
        "servo" => Ok(PathKind::Servo { lambda }),
        "pose-line" => Ok(PathKind::PoseLine),
        other => anyhow::bail!("unknown path '{other}' (expected servo or pose-line)"),
    }
}

/// Parses `--phi-deg` into radians: finite and positive.
pub fn parse_phi_deg(phi_deg: f64) -> Result<f64> {
    if !(phi_deg.is_finite() && phi_deg > 0.0) {
        anyhow::bail!("--phi-deg must be finite and positive, got {phi_deg}");
    }
    Ok(phi_deg.to_radians())
}

/// Refuses, before any work is done, an output path that cannot be written: an empty name, a
/// directory, or a file in a directory that does not exist. With `exts` non-empty the file name
/// must end in one of them (case-insensitive), e.g. `["png", "svg"]` for a figure.
pub fn check_output_path(flag: &str, path: &str, exts: &[&str]) -> Result<()> {
    let p = Path::new(path);
    if path.is_empty() {
        anyhow::bail!("{flag} needs a file name");
    }
    if p.is_dir() {
        anyhow::bail!("{flag} {path} is a directory, not a file");
    }
    let parent = p
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        anyhow::bail!(
            "{flag} {path}: directory {} does not exist",
            parent.display()
        );
    }
    if !exts.is_empty() {
        let ok = p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| exts.iter().any(|x| e.eq_ignore_ascii_case(x)));
        if !ok {
            anyhow::bail!(
                "{flag} {path}: unsupported file type (use .{})",
                exts.join(" or .")
            );
        }
    }
    Ok(())
}

/// A camera and its edge noise (docs/camera.md): `simulate` measures the observed directions
/// from its noisy limbs; `accuracy`, `map` and `select` take its error regions (with
/// [`CameraArgs`]).
#[derive(Debug, Clone, clap::Args)]
pub struct CameraNoiseArgs {
    /// `deltalab` (the default DeltaLab camera) or a camera file (TOML or JSON; a robot file
    /// with a `[camera]` table is one).
    #[arg(long)]
    pub camera: Option<String>,
    /// Edge noise of each edge point across its limb (px; default 0.1).
    #[arg(long, allow_hyphen_values = true)]
    pub sigma_px: Option<f64>,
    /// Edge points per limb (default 50).
    #[arg(long, allow_hyphen_values = true)]
    pub points: Option<i64>,
}

impl CameraNoiseArgs {
    /// Whether a flag of the camera is given without `--camera`.
    fn refuse_without_camera(flags: &[(&str, bool)]) -> Result<()> {
        match flags.iter().find(|(_, given)| *given) {
            Some((flag, _)) => anyhow::bail!("{flag} needs --camera (deltalab or a camera file)"),
            None => Ok(()),
        }
    }

    /// The camera and its edge noise, `None` without `--camera` (then `--sigma-px` and
    /// `--points` are refused).
    pub fn camera(&self, common: &Common) -> Result<Option<(Camera, EdgeNoise)>> {
        use legsight_solver::camera::{DEFAULT_POINTS, DEFAULT_SIGMA_PX};
        let Some(spec) = &self.camera else {
            Self::refuse_without_camera(&[
                ("--sigma-px", self.sigma_px.is_some()),
                ("--points", self.points.is_some()),
            ])?;
            return Ok(None);
        };
        let (_, camera) = robot_and_camera(common, Some(spec))?;
        let points = match self.points {
            None => DEFAULT_POINTS,
            Some(p) if p >= 2 => usize::try_from(p).unwrap_or(usize::MAX),
            Some(p) => anyhow::bail!("--points must be at least 2, got {p}"),
        };
        let noise = edge_noise(self.sigma_px.unwrap_or(DEFAULT_SIGMA_PX), points)?;
        Ok(Some((camera, noise)))
    }
}

/// The camera error model of `accuracy`, `map` and `select` (docs/camera.md): without
/// `--camera` the cone of `--phi-deg` is used and the other flags are refused.
#[derive(Debug, Clone, clap::Args)]
pub struct CameraArgs {
    /// The camera and its edge noise: each leg's error region is the k-sigma ellipse of its
    /// direction covariance instead of the cone.
    #[command(flatten)]
    pub noise: CameraNoiseArgs,
    /// `k` of the k-sigma error ellipses (default 3).
    #[arg(long, allow_hyphen_values = true)]
    pub k_sigma: Option<f64>,
}

impl CameraArgs {
    /// The camera and its error model, `None` without `--camera`; `--sigma-px`, `--points` and
    /// `--k-sigma` without `--camera` are refused.
    pub fn model(
        &self,
        common: &Common,
    ) -> Result<Option<(Camera, legsight_solver::camera::accuracy::CameraErrorModel)>> {
        use legsight_solver::camera::accuracy::{CameraErrorModel, DEFAULT_K_SIGMA};
        if self.noise.camera.is_none() {
            CameraNoiseArgs::refuse_without_camera(&[("--k-sigma", self.k_sigma.is_some())])?;
        }
        let Some((camera, noise)) = self.noise.camera(common)? else {
            return Ok(None);
        };
        let k = self.k_sigma.unwrap_or(DEFAULT_K_SIGMA);
        if !(k.is_finite() && k > 0.0) {
            anyhow::bail!("--k-sigma must be finite and positive, got {k}");
        }
        Ok(Some((camera, CameraErrorModel::new(noise, k)?)))
    }
}
