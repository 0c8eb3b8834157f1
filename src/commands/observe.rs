//! `legsight observe`: the six legs as the camera sees them at one pose (docs/camera.md): limb
//! lines, visibility, the directions rebuilt from the limbs and their error covariance, and
//! with `--png` the synthetic camera image.

use crate::args::{Common, check_output_path, edge_noise, parse_pose, robot_and_camera};
use crate::output::emit;
use crate::plot::camera::{CameraImage, LegDrawing, draw_camera_image};
use anyhow::Result;
use legsight_solver::camera::visibility::{clip_to_image, piece_pixels};
use legsight_solver::camera::{
    Camera, DEFAULT_POINTS, DEFAULT_SIGMA_PX, EdgeNoise, Intrinsics, LegObservation, rho_theta,
};
use legsight_solver::{Pose, Robot};
use nalgebra::{Matrix3, Vector2, Vector3};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Arguments of `observe`.
#[derive(Debug, clap::Args)]
pub struct ObserveArgs {
    /// Pose of the platform: `x,y,z` or `x,y,z,qw,qx,qy,qz`.
    #[arg(long, allow_hyphen_values = true)]
    pub pose: String,
    /// `deltalab` (the default DeltaLab camera) or a camera file (TOML or JSON); default: the
    /// `[camera]` table of the robot file, else the DeltaLab camera for `--robot deltalab`.
    #[arg(long)]
    pub camera: Option<String>,
    /// Edge noise of each edge point across its limb (px).
    #[arg(long, default_value_t = DEFAULT_SIGMA_PX, allow_hyphen_values = true)]
    pub sigma_px: f64,
    /// Edge points per limb.
    #[arg(long, default_value_t = DEFAULT_POINTS)]
    pub points: usize,
    /// Draw the synthetic camera image (PNG, or SVG by extension).
    #[arg(long)]
    pub png: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

/// One limb in the `observe --json` document.
#[derive(Debug, Serialize)]
pub struct LimbJson {
    /// Unit limb-plane normal `n_j` (camera frame).
    pub normal: [f64; 3],
    /// Pixel line `[a, b, c]`, `a u + b v + c = 0`, `a^2 + b^2 = 1` (null: focal plane).
    pub line_px: Option<[f64; 3]>,
    /// ViSP's `rho` (normalised image coordinates).
    pub rho: f64,
    /// ViSP's `theta` (rad).
    pub theta: f64,
    /// The limb segment clipped to the front half-space and to the image (null: none).
    pub segment_px: Option<[[f64; 2]; 2]>,
    /// Its pieces that no other leg hides.
    pub visible_segments_px: Vec<[[f64; 2]; 2]>,
    /// Total length of the visible pieces (px).
    pub visible_length_px: f64,
    /// The legs (1-based) that hide part of the limb.
    pub hidden_by: Vec<usize>,
}

/// One leg in the `observe --json` document (the keys of docs/cli.md first).
#[derive(Debug, Serialize)]
pub struct LegJson {
    /// 1-based leg number.
    pub leg: usize,
    /// Both limbs keep a visible segment of at least `min_segment_px`.
    pub observable: bool,
    /// Visible share of the two limbs' extents.
    pub visible_fraction: f64,
    /// Distance from the optical centre to the leg axis (m).
    pub distance_m: f64,
    /// `d / (2 r)`.
    pub kappa: f64,
    /// Direction rebuilt from the noiseless limbs (base frame).
    pub direction: Option<[f64; 3]>,
    /// The two limbs.
    pub limbs: [LimbJson; 2],
    /// Principal standard deviation of `u` in the image (rad); null when not observable.
    pub sigma_in_image_rad: Option<f64>,
    /// Principal standard deviation of `u` in depth (rad); null when not observable.
    pub sigma_depth_rad: Option<f64>,
    /// Covariance of `u` (3x3, base frame); null when not observable.
    pub covariance: Option<[[f64; 3]; 3]>,
}

/// The camera in the `observe --json` document.
#[derive(Debug, Serialize)]
pub struct CameraJson {
    /// Image size, focal lengths and principal point (px): `width`, `height`, `fx`, `fy`,
    /// `cx`, `cy`.
    #[serde(flatten)]
    pub intrinsics: Intrinsics,
    /// Optical centre (m, base frame).
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]` (camera-frame vectors to base-frame vectors).
    pub quaternion: [f64; 4],
    /// Leg radii (m).
    pub leg_radii: [f64; 6],
    /// Fractions of each leg (from its base joint) that form the observed cylinder.
    pub visible_extent: [f64; 2],
    /// Shortest visible segment that counts as seen (px).
    pub min_segment_px: f64,
}

/// The `observe --json` document.
#[derive(Debug, Serialize)]
pub struct ObserveJson {
    /// The six legs.
    pub legs: Vec<LegJson>,
    /// Number of observable legs.
    pub n_observable: usize,
    /// The platform pose.
    pub position: [f64; 3],
    /// Its quaternion `[w, x, y, z]`.
    pub quaternion: [f64; 4],
    /// Edge noise (px).
    pub sigma_px: f64,
    /// Edge points per limb.
    pub points: usize,
    /// The camera.
    pub camera: CameraJson,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn px(v: &Vector2<f64>) -> [f64; 2] {
    [v.x, v.y]
}

fn mat(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

fn leg_json(camera: &Camera, o: &LegObservation) -> LegJson {
    let k = camera.intrinsics();
    let p = &o.projection;
    let limbs = [0, 1].map(|j| {
        let v = &o.visibility.limbs[j];
        let (rho, theta) = rho_theta(&p.normals[j]);
        LimbJson {
            normal: arr(&p.normals[j]),
            line_px: o.lines[j].map(|l| l.to_array()),
            rho,
            theta,
            segment_px: v.in_image.map(|r| piece_pixels(k, p, j, r).map(|x| px(&x))),
            visible_segments_px: v
                .visible
                .as_slice()
                .iter()
                .map(|&r| piece_pixels(k, p, j, r).map(|x| px(&x)))
                .collect(),
            visible_length_px: v.visible_px,
            hidden_by: (0..6)
                .filter(|b| v.occluded_by & (1 << b) != 0)
                .map(|b| b + 1)
                .collect(),
        }
    });
    LegJson {
        leg: p.leg + 1,
        observable: o.stats.observable,
        visible_fraction: o.visibility.visible_fraction,
        distance_m: p.distance,
        kappa: o.stats.kappa,
        direction: o.direction.map(|d| arr(&d)),
        limbs,
        sigma_in_image_rad: o.stats.sigma_in_image,
        sigma_depth_rad: o.stats.sigma_depth,
        covariance: o.stats.covariance.map(|c| mat(&c)),
    }
}

/// The `observe --json` document of `camera` watching `robot` at `pose`.
pub fn observe_json(
    robot: &Robot,
    camera: &Camera,
    pose: &Pose,
    noise: &EdgeNoise,
) -> Result<(ObserveJson, Vec<LegObservation>)> {
    let scene = camera.scene(robot, pose)?;
    let obs = scene.observe(noise);
    let k = camera.intrinsics();
    let legs: Vec<LegJson> = obs.iter().map(|o| leg_json(camera, o)).collect();
    let doc = ObserveJson {
        n_observable: legs.iter().filter(|l| l.observable).count(),
        legs,
        position: pose.position_array(),
        quaternion: pose.canonical_quaternion(),
        sigma_px: noise.sigma_px,
        points: noise.points,
        camera: CameraJson {
            intrinsics: *k,
            position: arr(&camera.pose().position),
            quaternion: camera.pose().quaternion(),
            leg_radii: *camera.leg_radii(),
            visible_extent: [camera.visible_extent().0, camera.visible_extent().1],
            min_segment_px: camera.min_segment_px(),
        },
    };
    Ok((doc, obs))
}

/// The drawing of the synthetic camera image: every leg's limbs (visible pieces in colour,
/// hidden parts greyed), the leg bodies, the base and platform outlines.
pub fn camera_image(
    robot: &Robot,
    camera: &Camera,
    pose: &Pose,
    obs: &[LegObservation],
    title: &str,
) -> CameraImage {
    let k = camera.intrinsics();
    let margin = f64::from(k.width.max(k.height));
    let to = |v: Vector2<f64>| (v.x, v.y);
    let legs = obs
        .iter()
        .map(|o| {
            let p = &o.projection;
            let (a, b) = camera.visible_extent();
            let extent = (a * p.length, b * p.length);
            let body = [0, 1].map(|j| {
                clip_to_image(k, p, j, extent, margin).map(|r| piece_pixels(k, p, j, r).map(to))
            });
            let outline = match body {
                [Some(l1), Some(l2)] => Some([l1[0], l1[1], l2[1], l2[0]]),
                _ => None,
            };
            let mut visible = Vec::new();
            let mut hidden = Vec::new();
            for j in 0..2 {
                let v = &o.visibility.limbs[j];
                let Some((s0, s1)) = v.in_image else { continue };
                let mut cursor = s0;
                for &(a, b) in v.visible.as_slice() {
                    if a > cursor {
                        hidden.push(piece_pixels(k, p, j, (cursor, a)).map(to));
                    }
                    visible.push(piece_pixels(k, p, j, (a, b)).map(to));
                    cursor = b;
                }
                if cursor < s1 {
                    hidden.push(piece_pixels(k, p, j, (cursor, s1)).map(to));
                }
            }
            // The label beside the leg, at a height that differs from leg to leg (so that
            // legs seen one behind the other keep readable labels).
            let f = 0.3 + 0.08 * p.leg as f64;
            let at = p.base_joint + p.direction * (extent.0 + f * (extent.1 - extent.0));
            let mid = p.base_joint + p.direction * (0.5 * (extent.0 + extent.1));
            let label_at = (at.z > 0.0).then(|| to(k.pixel(&at)));
            LegDrawing {
                label: format!("{}", p.leg + 1),
                observable: o.stats.observable,
                depth: mid.z,
                outline,
                visible,
                hidden,
                label_at,
            }
        })
        .collect();
    let project = |x: &Vector3<f64>| {
        let c = camera.pose().point_to_camera(x);
        (c.z > 0.0).then(|| to(k.pixel(&c)))
    };
    let order = |pts: &[Vector3<f64>; 6]| {
        let mut idx: Vec<usize> = (0..6).collect();
        idx.sort_by(|&i, &j| {
            pts[i]
                .y
                .atan2(pts[i].x)
                .total_cmp(&pts[j].y.atan2(pts[j].x))
        });
        idx
    };
    let base_pts = robot.base_points();
    let base = order(base_pts)
        .iter()
        .map(|&i| project(&base_pts[i]))
        .collect();
    let plat_pts = robot.platform_points();
    let platform = order(plat_pts)
        .iter()
        .map(|&i| project(&pose.transform_point(&plat_pts[i])))
        .collect();
    CameraImage {
        width: k.width,
        height: k.height,
        title: title.to_string(),
        legs,
        base,
        platform,
    }
}

/// Draws the synthetic camera image of `robot` at `pose` to `path`: what `observe --png`
/// writes, as one call for other commands (the demo's camera figure).
pub fn write_png(
    robot: &Robot,
    camera: &Camera,
    pose: &Pose,
    camera_name: &str,
    path: &Path,
) -> Result<()> {
    let (doc, obs) = observe_json(robot, camera, pose, &EdgeNoise::default())?;
    let title = format!(
        "{camera_name} camera, platform at {pose}: {} of 6 legs observable",
        doc.n_observable
    );
    draw_camera_image(&camera_image(robot, camera, pose, &obs, &title), path)
}

fn opt_mrad(v: Option<f64>) -> String {
    v.map(|x| format!("{:.4}", 1e3 * x))
        .unwrap_or_else(|| "-".into())
}

/// The human-readable table.
fn table(doc: &ObserveJson, pose: &Pose, camera_name: &str) -> String {
    let mut o = String::new();
    let (c, k) = (&doc.camera, &doc.camera.intrinsics);
    let _ = writeln!(
        o,
        "camera {camera_name}: {}x{} px, f = ({}, {}) px, c = ({}, {}) px, at ({:.4}, {:.4}, {:.4}) m; platform at {pose}",
        k.width, k.height, k.fx, k.fy, k.cx, k.cy, c.position[0], c.position[1], c.position[2]
    );
    let _ = writeln!(
        o,
        "edge noise {} px on {} points per limb; {} of 6 legs observable (both limbs >= {} px)",
        doc.sigma_px, doc.points, doc.n_observable, c.min_segment_px
    );
    let _ = writeln!(
        o,
        "{:>3}  {:<4} {:>8} {:>7} {:>7} {:>12} {:>12}  {:<28} {:<22} {:<22}",
        "leg",
        "obs",
        "visible",
        "d (m)",
        "kappa",
        "image mrad",
        "depth mrad",
        "direction (base)",
        "limb 1 (px)",
        "limb 2 (px)"
    );
    for l in &doc.legs {
        let dir = l
            .direction
            .map(|d| format!("({:.5}, {:.5}, {:.5})", d[0], d[1], d[2]))
            .unwrap_or_else(|| "-".into());
        let limb = |j: usize| {
            let lj = &l.limbs[j];
            let mut s = format!("{:.1}", lj.visible_length_px);
            if !lj.hidden_by.is_empty() {
                let by: Vec<String> = lj.hidden_by.iter().map(|b| b.to_string()).collect();
                let _ = write!(s, " (hidden by {})", by.join(","));
            }
            if lj.segment_px.is_none() {
                s = "0 (outside the image)".into();
            }
            s
        };
        let _ = writeln!(
            o,
            "{:>3}  {:<4} {:>7.1}% {:>7.4} {:>7.2} {:>12} {:>12}  {:<28} {:<22} {:<22}",
            l.leg,
            if l.observable { "yes" } else { "no" },
            100.0 * l.visible_fraction,
            l.distance_m,
            l.kappa,
            opt_mrad(l.sigma_in_image_rad),
            opt_mrad(l.sigma_depth_rad),
            dir,
            limb(0),
            limb(1)
        );
    }
    let _ = writeln!(
        o,
        "image / depth: principal standard deviations of the rebuilt direction; limb: visible length"
    );
    o
}

/// Runs `observe`.
pub fn run(a: &ObserveArgs) -> Result<()> {
    if let Some(p) = &a.png {
        check_output_path("--png", p, &["png", "svg"])?;
    }
    let pose = parse_pose(&a.pose)?;
    let noise = edge_noise(a.sigma_px, a.points)?;
    let (robot, camera) = robot_and_camera(&a.common, a.camera.as_deref())?;
    let camera_name = a
        .camera
        .as_deref()
        .unwrap_or(if a.common.robot == "deltalab" {
            "deltalab"
        } else {
            "robot file"
        });
    let (doc, obs) = observe_json(&robot, &camera, &pose, &noise)?;
    if let Some(p) = &a.png {
        let title = format!(
            "{camera_name} camera, platform at {pose}: {} of 6 legs observable",
            doc.n_observable
        );
        draw_camera_image(
            &camera_image(&robot, &camera, &pose, &obs, &title),
            Path::new(p),
        )?;
    }
    if a.common.json {
        emit(&serde_json::to_string_pretty(&doc)?)
    } else {
        emit(&table(&doc, &pose, camera_name))
    }
}
