//! Command-line arguments (clap derive) and the parsing of the shared argument types.

use anyhow::Result;
use clap::{Parser, Subcommand};
use legsight_solver::{LegSet, Pose, Robot};
use nalgebra::Vector3;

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

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Hidden-robot forward geometry: all 8 assembly modes for three observed leg directions.
    Fk(crate::commands::fk::FkArgs),
    /// Maximal pose errors (eq. 15) at one pose for 3 to 6 observed legs.
    Accuracy(crate::commands::accuracy::AccuracyArgs),
    /// Accuracy map over an (x, y) grid at fixed z and orientation (Fig. 4), CSV and PNG.
    Map(crate::commands::map::MapArgs),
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
