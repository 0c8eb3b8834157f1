//! Figures of a servo simulation in the style of the paper's Figs. 5-7:
//! [`leg_errors_figure`] (`e_n^T e_n` of all six legs over time, log scale),
//! [`trajectory_figure`] (the platform origin's path in 3D with start, goal and end) and
//! [`pose_error_figure`] (position error in mm over time). [`write_figures`] writes all three
//! from one prefix.

use super::{FONT_FAMILY, LinePlot, Series, draw_err, draw_line_plot, is_svg, register_font};
use crate::atomic_file::with_temp_path;
use anyhow::Result;
use legsight_solver::servo::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Fig. 5 style: `e_n^T e_n` per leg against time, log `y` (observed legs marked in the legend).
pub fn leg_errors_figure(sim: &Simulation, path: &Path) -> Result<()> {
    let observed = sim.legs.indices();
    let series = (0..6)
        .map(|n| Series {
            label: format!(
                "leg {}{}",
                n + 1,
                if observed.contains(&n) {
                    " (observed)"
                } else {
                    ""
                }
            ),
            points: sim
                .samples
                .iter()
                .map(|s| (s.t, s.leg_errors[n].max(1e-30)))
                .collect(),
        })
        .collect();
    draw_line_plot(
        &LinePlot {
            title: format!("Error on each leg, legs {} observed", sim.legs),
            x_label: "t (s)".into(),
            y_label: "e_i^T e_i".into(),
            log_y: true,
            series,
            size: (720, 440),
        },
        path,
    )
}

/// Fig. 7 style: position error (mm) against time.
pub fn pose_error_figure(sim: &Simulation, path: &Path) -> Result<()> {
    draw_line_plot(
        &LinePlot {
            title: format!("Platform position error, legs {}", sim.legs),
            x_label: "t (s)".into(),
            y_label: "position error (mm)".into(),
            log_y: false,
            series: vec![Series {
                label: String::new(),
                points: sim
                    .samples
                    .iter()
                    .map(|s| (s.t, 1e3 * s.position_error))
                    .collect(),
            }],
            size: (720, 440),
        },
        path,
    )
}

/// Fig. 6 style: the path of the platform origin in 3D, with the start, the goal and the end.
pub fn trajectory_figure(sim: &Simulation, path: &Path) -> Result<()> {
    register_font()?;
    let size = (640, 560);
    // Drawn to a temporary file beside `path`, renamed on success (see `atomic_file`).
    with_temp_path(path, |tmp| {
        if is_svg(path) {
            let root = SVGBackend::new(tmp, size).into_drawing_area();
            draw_trajectory(sim, &root)?;
            root.present().map_err(draw_err)
        } else {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            draw_trajectory(sim, &root)?;
            root.present().map_err(draw_err)
        }
    })
}

fn draw_trajectory<DB: DrawingBackend>(
    sim: &Simulation,
    root: &DrawingArea<DB, Shift>,
) -> Result<()> {
    root.fill(&WHITE).map_err(draw_err)?;
    let font = |s: u32| (FONT_FAMILY, s).into_font();
    let pts: Vec<(f64, f64, f64)> = sim
        .samples
        .iter()
        .map(|s| (s.pose.position.x, s.pose.position.y, s.pose.position.z))
        .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
        .collect();
    let marks = [
        ("start", sim.from.position, RGBColor(44, 160, 44)),
        ("goal", sim.goal.position, RGBColor(31, 119, 180)),
        ("end", sim.last.pose.position, RGBColor(214, 39, 40)),
    ];
    let all = pts
        .iter()
        .copied()
        .chain(marks.iter().map(|m| (m.1.x, m.1.y, m.1.z)));
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in all {
        for (k, v) in [p.0, p.1, p.2].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    for k in 0..3 {
        let pad = ((hi[k] - lo[k]) * 0.08).max(5e-3);
        lo[k] -= pad;
        hi[k] += pad;
    }
    let mut chart = ChartBuilder::on(root)
        .caption(format!("Trajectory, legs {} observed", sim.legs), font(18))
        .margin(20)
        .build_cartesian_3d(lo[0]..hi[0], lo[2]..hi[2], lo[1]..hi[1])
        .map_err(draw_err)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(font(11))
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(3)
        .x_formatter(&|v| format!("x {v:.2}"))
        .y_formatter(&|v| format!("z {v:.2}"))
        .z_formatter(&|v| format!("y {v:.2}"))
        .draw()
        .map_err(draw_err)?;
    // Plot coordinates (x, z, y): z up.
    chart
        .draw_series(LineSeries::new(
            pts.iter().map(|p| (p.0, p.2, p.1)),
            RGBColor(60, 60, 60).stroke_width(2),
        ))
        .map_err(draw_err)?
        .label("platform origin")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(60, 60, 60)));
    for (label, p, c) in marks {
        chart
            .draw_series(std::iter::once(Circle::new((p.x, p.z, p.y), 6, c.filled())))
            .map_err(draw_err)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .label_font(font(13))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(draw_err)?;
    Ok(())
}

/// The three file names written by [`write_figures`] for `path`: `F` itself holds Fig. 5
/// (leg errors), and `F-trajectory.EXT`, `F-pose-error.EXT` the other two (`EXT` from `F`,
/// `png` when it has none).
pub fn figure_paths(path: &Path) -> [PathBuf; 3] {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("png")
        .to_string();
    let stem = path.with_extension("");
    let sibling = |suffix: &str| {
        let mut s = stem.clone().into_os_string();
        s.push(format!("-{suffix}.{ext}"));
        PathBuf::from(s)
    };
    let first = if path.extension().is_some() {
        path.to_path_buf()
    } else {
        path.with_extension("png")
    };
    [first, sibling("trajectory"), sibling("pose-error")]
}

/// Writes Figs. 5, 6 and 7 of a simulation ([`figure_paths`]) and returns the paths written.
pub fn write_figures(sim: &Simulation, path: &Path) -> Result<[PathBuf; 3]> {
    let paths = figure_paths(path);
    leg_errors_figure(sim, &paths[0])?;
    trajectory_figure(sim, &paths[1])?;
    pose_error_figure(sim, &paths[2])?;
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_names() {
        let p = figure_paths(Path::new("out/sim.png"));
        assert_eq!(p[0], PathBuf::from("out/sim.png"));
        assert_eq!(p[1], PathBuf::from("out/sim-trajectory.png"));
        assert_eq!(p[2], PathBuf::from("out/sim-pose-error.png"));
        let q = figure_paths(Path::new("fig"));
        assert_eq!(q[0], PathBuf::from("fig.png"));
        assert_eq!(q[2], PathBuf::from("fig-pose-error.png"));
    }
}
