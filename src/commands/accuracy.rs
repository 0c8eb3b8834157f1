//! `legsight accuracy`: maximal pose errors of eq. 15 at one pose for an observed leg set.

use crate::args::{Common, parse_legs, parse_pose};
use crate::output::emit;
use anyhow::Result;
use legsight_solver::accuracy::{self, Accuracy};
use legsight_solver::singularity;
use serde::Serialize;
use std::fmt::Write as _;

/// Arguments of `accuracy`.
#[derive(Debug, clap::Args)]
pub struct AccuracyArgs {
    /// Observed legs (3 to 6), e.g. `1,2,5`.
    #[arg(long)]
    pub legs: String,
    /// Pose: `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true)]
    pub pose: String,
    /// Half angle of the observation cone of every leg direction (deg).
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub phi_deg: f64,
    #[command(flatten)]
    pub common: Common,
}

/// The `accuracy --json` document (the first four keys are normative, docs/cli.md).
#[derive(Debug, Serialize)]
pub struct AccuracyJson {
    /// True maximum of the position error of the platform origin (m).
    pub max_position_error_m: f64,
    /// True maximum of the orientation error (rad).
    pub max_orientation_error_rad: f64,
    /// Guaranteed upper bound on the position error (m).
    pub bound_position_m: f64,
    /// Guaranteed upper bound on the orientation error (rad).
    pub bound_orientation_rad: f64,
    /// Singularity distance in [0, 1].
    pub singularity_distance: f64,
    /// Type 2 singularity (errors are infinite, printed as null).
    pub singular: bool,
    /// Near a singularity: the first-order model is not to be trusted.
    pub near_singular: bool,
    /// Shortest observed leg (m).
    pub min_leg_length_m: f64,
    /// 1-based observed legs.
    pub legs: Vec<usize>,
    /// Cone half angle (deg).
    pub phi_deg: f64,
}

/// `v` with 6 decimals, or `unbounded` at a singularity (never `inf` or `NaN` in a table).
fn fixed6(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6}")
    } else {
        "unbounded".into()
    }
}

/// Runs `accuracy`.
pub fn run(a: &AccuracyArgs) -> Result<()> {
    let robot = a.common.robot()?;
    let legs = parse_legs(&a.legs)?;
    let pose = parse_pose(&a.pose)?;
    if !a.phi_deg.is_finite() || a.phi_deg <= 0.0 {
        anyhow::bail!("--phi-deg must be finite and positive, got {}", a.phi_deg);
    }
    let acc: Accuracy = accuracy::accuracy(&robot, &legs, &pose, a.phi_deg.to_radians())?;
    let sing = singularity::analyse(&robot, &legs, &pose)?;
    let doc = AccuracyJson {
        max_position_error_m: acc.max_position_error,
        max_orientation_error_rad: acc.max_orientation_error,
        bound_position_m: acc.bound_position,
        bound_orientation_rad: acc.bound_orientation,
        singularity_distance: acc.singularity_distance,
        singular: acc.singular,
        near_singular: acc.near_singular,
        min_leg_length_m: sing.min_leg_length,
        legs: legs.one_based(),
        phi_deg: a.phi_deg,
    };
    if a.common.json {
        return emit(&serde_json::to_string_pretty(&doc)?);
    }
    let mut o = String::new();
    writeln!(
        o,
        "accuracy of legs {legs} at {pose}, observation cones of {} deg (eq. 15, first order)",
        a.phi_deg
    )?;
    writeln!(o, "{:<22} {:>14} {:>14}", "", "true maximum", "upper bound")?;
    writeln!(
        o,
        "{:<22} {:>14} {:>14}",
        "position error (mm)",
        fixed6(acc.max_position_error * 1e3),
        fixed6(acc.bound_position * 1e3)
    )?;
    writeln!(
        o,
        "{:<22} {:>14} {:>14}",
        "orientation error (deg)",
        fixed6(acc.max_orientation_error.to_degrees()),
        fixed6(acc.bound_orientation.to_degrees())
    )?;
    writeln!(
        o,
        "singularity distance {:.4e}{}; shortest observed leg {} at {:.4} m",
        acc.singularity_distance,
        if acc.singular {
            " (Type 2 singularity: errors unbounded)"
        } else if acc.near_singular {
            " (near a Type 2 singularity: first-order figures unreliable)"
        } else {
            ""
        },
        sing.shortest_leg,
        sing.min_leg_length
    )?;
    emit(&o)
}
