//! `legsight accuracy`: maximal pose errors of eq. 15 at one pose for an observed leg set.

use crate::args::{CameraArgs, Common, parse_legs, parse_pose};
use crate::output::emit;
use anyhow::Result;
use legsight_solver::accuracy;
use legsight_solver::camera::accuracy::{CameraAccuracy, camera_accuracy};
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
    pub camera: CameraArgs,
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
    /// Cone half angle (deg); null with `--camera`.
    pub phi_deg: Option<f64>,
    /// The figures through the camera (with `--camera`).
    #[serde(flatten)]
    pub camera: Option<CameraAccuracyJson>,
}

/// One observed leg in the `accuracy --camera --json` document.
#[derive(Debug, Serialize)]
pub struct CameraLegJson {
    /// 1-based leg number.
    pub leg: usize,
    /// Both limbs keep a visible segment of at least `min_segment_px`.
    pub observable: bool,
    /// `d / (2 r)`.
    pub kappa: f64,
    /// Principal standard deviation of `u` in the image (rad); null when not observable.
    pub sigma_in_image_rad: Option<f64>,
    /// Principal standard deviation of `u` in depth (rad); null when not observable.
    pub sigma_depth_rad: Option<f64>,
}

/// The keys `accuracy --camera` adds (docs/cli.md).
#[derive(Debug, Serialize)]
pub struct CameraAccuracyJson {
    /// 1-sigma position spread of the unweighted controller (m).
    pub position_std_m: Option<f64>,
    /// 1-sigma orientation spread of the unweighted controller (rad).
    pub orientation_std_rad: Option<f64>,
    /// 1-sigma position spread of the weighted controller (m), 4 to 6 legs.
    pub weighted_position_std_m: Option<f64>,
    /// 1-sigma orientation spread of the weighted controller (rad), 4 to 6 legs.
    pub weighted_orientation_std_rad: Option<f64>,
    /// Every observed leg is observable.
    pub observable: bool,
    /// Largest `kappa` of the observed legs.
    pub kappa_max: f64,
    /// The observed legs.
    pub camera_legs: Vec<CameraLegJson>,
    /// `k` of the k-sigma ellipses.
    pub k_sigma: f64,
    /// Edge noise (px).
    pub sigma_px: f64,
    /// Edge points per limb.
    pub points: usize,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl CameraAccuracyJson {
    /// The camera keys of `a` (non-finite spreads as null).
    pub fn of(a: &CameraAccuracy, points: usize) -> Self {
        Self {
            position_std_m: finite(a.figures.position_std),
            orientation_std_rad: finite(a.figures.orientation_std),
            weighted_position_std_m: a.weighted.map(|w| w.0),
            weighted_orientation_std_rad: a.weighted.map(|w| w.1),
            observable: a.observable,
            kappa_max: a.kappa_max,
            camera_legs: a
                .legs
                .iter()
                .map(|l| CameraLegJson {
                    leg: l.leg + 1,
                    observable: l.observable,
                    kappa: l.kappa,
                    sigma_in_image_rad: l.sigma_in_image,
                    sigma_depth_rad: l.sigma_depth,
                })
                .collect(),
            k_sigma: a.k_sigma,
            sigma_px: a.sigma_px,
            points,
        }
    }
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
    let sing = singularity::analyse(&robot, &legs, &pose)?;
    let (acc, cam) = match a.camera.model(&a.common)? {
        None => (
            accuracy::accuracy(&robot, &legs, &pose, a.phi_deg.to_radians())?,
            None,
        ),
        Some((camera, model)) => {
            let c = camera_accuracy(&robot, &camera, &legs, &pose, &model)?;
            (c.as_cone_record(), Some((c, model.noise().points)))
        }
    };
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
        phi_deg: cam.is_none().then_some(a.phi_deg),
        camera: cam.as_ref().map(|(c, p)| CameraAccuracyJson::of(c, *p)),
    };
    if a.common.json {
        return emit(&serde_json::to_string_pretty(&doc)?);
    }
    emit(&table(&doc, &legs, &pose, &sing)?)
}

/// The human-readable table.
fn table(
    doc: &AccuracyJson,
    legs: &legsight_solver::LegSet,
    pose: &legsight_solver::Pose,
    sing: &singularity::SingularityReport,
) -> Result<String> {
    let mut o = String::new();
    match (&doc.camera, doc.phi_deg) {
        (Some(c), _) => writeln!(
            o,
            "accuracy of legs {legs} at {pose} through the camera: {}-sigma ellipses of {} px edge noise, {} points per limb (eq. 15, first order)",
            c.k_sigma, c.sigma_px, c.points
        )?,
        (None, phi) => writeln!(
            o,
            "accuracy of legs {legs} at {pose}, observation cones of {} deg (eq. 15, first order)",
            phi.unwrap_or(f64::NAN)
        )?,
    }
    writeln!(o, "{:<22} {:>14} {:>14}", "", "true maximum", "upper bound")?;
    writeln!(
        o,
        "{:<22} {:>14} {:>14}",
        "position error (mm)",
        fixed6(doc.max_position_error_m * 1e3),
        fixed6(doc.bound_position_m * 1e3)
    )?;
    writeln!(
        o,
        "{:<22} {:>14} {:>14}",
        "orientation error (deg)",
        fixed6(doc.max_orientation_error_rad.to_degrees()),
        fixed6(doc.bound_orientation_rad.to_degrees())
    )?;
    if let Some(c) = &doc.camera {
        camera_lines(&mut o, c)?;
    }
    writeln!(
        o,
        "singularity distance {:.4e}{}; shortest observed leg {} at {:.4} m",
        doc.singularity_distance,
        if doc.singular {
            " (Type 2 singularity: errors unbounded)"
        } else if doc.near_singular {
            " (near a Type 2 singularity: first-order figures unreliable)"
        } else {
            ""
        },
        sing.shortest_leg,
        sing.min_leg_length
    )?;
    Ok(o)
}

/// The spreads and the per-leg camera figures.
fn camera_lines(o: &mut String, c: &CameraAccuracyJson) -> Result<()> {
    let mm = |v: Option<f64>| v.map_or("unbounded".into(), |v| format!("{:.6}", v * 1e3));
    let deg = |v: Option<f64>| v.map_or("unbounded".into(), |v| format!("{:.6}", v.to_degrees()));
    writeln!(
        o,
        "1-sigma spread, unweighted: {} mm, {} deg",
        mm(c.position_std_m),
        deg(c.orientation_std_rad)
    )?;
    if c.weighted_position_std_m.is_some() {
        writeln!(
            o,
            "1-sigma spread, weighted:   {} mm, {} deg",
            mm(c.weighted_position_std_m),
            deg(c.weighted_orientation_std_rad)
        )?;
    }
    for l in &c.camera_legs {
        writeln!(
            o,
            "  leg {}: {}, kappa {:.1}, sigma in image {} mrad, in depth {} mrad",
            l.leg,
            if l.observable {
                "observable"
            } else {
                "NOT observable"
            },
            l.kappa,
            l.sigma_in_image_rad
                .map_or("-".into(), |v| format!("{:.4}", v * 1e3)),
            l.sigma_depth_rad
                .map_or("-".into(), |v| format!("{:.4}", v * 1e3)),
        )?;
    }
    Ok(())
}
