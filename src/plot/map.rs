//! The accuracy map as a heatmap (the paper's Fig. 4), and the camera maps.

use super::{ColourScale, Heatmap, Overlay, draw_heatmap};
use anyhow::Result;
use legsight_solver::camera::map::{CameraMap, CameraMapPoint, MapOver};
use legsight_solver::map::{AccuracyMap, LOCUS_THRESHOLD};
use plotters::style::{MAGENTA, RGBColor};
use std::path::Path;

fn fmt_deg(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The legend text of the singularity locus.
fn locus_label() -> String {
    format!("Type 2 singularity locus (det H changes sign or distance < {LOCUS_THRESHOLD:.0e})")
}

/// An untitled heatmap of maximal position errors, given in m and shown in mm on a log
/// colour scale over the grid `xs` by `ys` (`errors_m` row-major, `y` outer; NaN grey), with
/// axes `x (m)` and `y (m)`, no overlays and 760 x 640 pixels.
fn error_heatmap((xs, ys): (Vec<f64>, Vec<f64>), errors_m: impl Iterator<Item = f64>) -> Heatmap {
    Heatmap {
        title: String::new(),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        value_label: String::new(),
        bar_caption: "mm".into(),
        xs,
        ys,
        values: errors_m.map(|e| e * 1e3).collect(),
        scale: ColourScale::Log,
        range: None,
        overlays: Vec::new(),
        size: (760, 640),
    }
}

/// The heatmap of the maximal position error in mm (log colour scale, saturated above 50
/// times the median error, grey where IK fails) with the singularity locus
/// ([`AccuracyMap::locus`] with [`LOCUS_THRESHOLD`]) drawn over it in red.
pub fn position_heatmap(map: &AccuracyMap) -> Heatmap {
    let s = &map.spec;
    let q = s.orientation.quaternion();
    let orientation = if s.orientation.angle() == 0.0 {
        String::new()
    } else {
        format!(", q = ({:.3}, {:.3}, {:.3}, {:.3})", q.w, q.i, q.j, q.k)
    };
    let locus = map.locus(LOCUS_THRESHOLD);
    Heatmap {
        title: format!(
            "Max position error, legs {}, z = {} m, phi = {} deg{orientation}",
            s.legs,
            s.z,
            fmt_deg(s.phi.to_degrees())
        ),
        value_label: "max position error in mm, log scale".into(),
        overlays: vec![Overlay::red(
            locus
                .iter()
                .map(|&(ix, iy)| {
                    let p = map.at(ix, iy);
                    (p.x, p.y)
                })
                .collect(),
            locus_label(),
        )],
        ..error_heatmap(
            (s.x.values(), s.y.values()),
            map.points.iter().map(|p| p.max_position_error),
        )
    }
}

/// Draws [`position_heatmap`] to `path` (PNG, or SVG for `.svg`).
pub fn draw_position_heatmap(map: &AccuracyMap, path: &Path) -> Result<()> {
    draw_heatmap(&position_heatmap(map), path)
}

/// The heatmap of a camera map: the k-sigma maximal position error in mm (log scale), with
/// the points where a leg is not observable (magenta, on grey), the near-singular mappings
/// (`kappa_max > large_kappa`, orange) and the singularity locus (red) marked.
pub fn camera_heatmap(map: &CameraMap, large_kappa: f64) -> Heatmap {
    let s = &map.spec;
    let sigma = s.model.noise().sigma_px;
    let k = s.model.k_sigma();
    let (title, x_label, y_label) = match &s.over {
        MapOver::Platform { z, .. } => (
            format!(
                "{k}-sigma max position error through the camera, legs {}, z = {z} m, {sigma} px",
                s.legs
            ),
            "x (m)",
            "y (m)",
        ),
        MapOver::Eye {
            pose,
            eye_z,
            target,
            ..
        } => (
            format!(
                "{k}-sigma max position error by eye position (z = {eye_z} m, aim ({:.2}, {:.2}, {:.2})), legs {}, platform at ({:.3}, {:.3}, {:.3})",
                target.x,
                target.y,
                target.z,
                s.legs,
                pose.position.x,
                pose.position.y,
                pose.position.z
            ),
            "eye x (m)",
            "eye y (m)",
        ),
    };
    let xy = |p: &CameraMapPoint| (p.x, p.y);
    let locus = map.locus(LOCUS_THRESHOLD);
    Heatmap {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        value_label: format!("{k}-sigma max position error in mm, log scale"),
        overlays: vec![
            Overlay {
                points: map.unobservable().map(xy).collect(),
                colour: MAGENTA,
                label: "an observed leg is not observable (hidden, out of the image or too short)"
                    .into(),
            },
            Overlay {
                points: map.large_kappa(large_kappa).map(xy).collect(),
                colour: RGBColor(255, 140, 0),
                label: format!("near-singular mapping: kappa = d / 2r above {large_kappa}"),
            },
            Overlay::red(
                locus.iter().map(|&(ix, iy)| xy(map.at(ix, iy))).collect(),
                locus_label(),
            ),
        ],
        size: (860, 700),
        ..error_heatmap(
            (s.x.values(), s.y.values()),
            map.points.iter().map(|p| {
                if p.observable {
                    p.max_position_error
                } else {
                    f64::NAN
                }
            }),
        )
    }
}

/// Draws [`camera_heatmap`] to `path` (PNG, or SVG for `.svg`).
pub fn draw_camera_heatmap(map: &CameraMap, large_kappa: f64, path: &Path) -> Result<()> {
    draw_heatmap(&camera_heatmap(map, large_kappa), path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use legsight_solver::map::{MapSpec, accuracy_map};
    use legsight_solver::{LegSet, Robot};

    #[test]
    fn fig4_heatmap_is_titled_and_drawn() {
        let robot = Robot::deltalab();
        let mut spec = MapSpec::fig4(LegSet::parse("1,2,5").unwrap());
        spec.x = legsight_solver::map::GridAxis::new(-0.1, 0.1, 9).unwrap();
        spec.y = legsight_solver::map::GridAxis::new(-0.1, 0.1, 9).unwrap();
        let ma = accuracy_map(&robot, &spec, None).unwrap();
        let h = position_heatmap(&ma);
        assert!(h.title.contains("{1,2,5}") && h.title.contains("z = 0.4 m"));
        assert!(h.title.contains("phi = 0.01 deg"), "{}", h.title);
        let dir = std::env::temp_dir().join(format!("legsight-map-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        draw_position_heatmap(&ma, &dir.join("m.png")).unwrap();
        assert!(std::fs::metadata(dir.join("m.png")).unwrap().len() > 1000);
        std::fs::remove_dir_all(&dir).ok();
    }
}
