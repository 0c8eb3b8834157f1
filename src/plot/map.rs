//! The accuracy map as a heatmap (the paper's Fig. 4).

use super::{ColourScale, Heatmap, draw_heatmap};
use anyhow::Result;
use legsight_solver::map::{AccuracyMap, LOCUS_THRESHOLD};
use std::path::Path;

fn fmt_deg(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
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
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        value_label: "max position error in mm, log scale".into(),
        bar_caption: "mm".into(),
        xs: s.x.values(),
        ys: s.y.values(),
        values: map
            .points
            .iter()
            .map(|p| p.max_position_error * 1e3)
            .collect(),
        scale: ColourScale::Log,
        range: None,
        overlay: locus
            .iter()
            .map(|&(ix, iy)| {
                let p = map.at(ix, iy);
                (p.x, p.y)
            })
            .collect(),
        overlay_label: format!(
            "Type 2 singularity locus (det H changes sign or distance < {LOCUS_THRESHOLD:.0e})"
        ),
        size: (760, 640),
    }
}

/// Draws [`position_heatmap`] to `path` (PNG, or SVG for `.svg`).
pub fn draw_position_heatmap(map: &AccuracyMap, path: &Path) -> Result<()> {
    draw_heatmap(&position_heatmap(map), path)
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
