//! Line plots (time series), optional log `y` axis.

use super::{FONT_FAMILY, PALETTE, draw_err, is_svg, register_font};
use crate::atomic_file::with_temp_path;
use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`; non-finite points (and non-positive ones on a log axis) are skipped.
    pub points: Vec<(f64, f64)>,
}

/// A plot of several curves.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title.
    pub title: String,
    /// `x` axis label.
    pub x_label: String,
    /// `y` axis label.
    pub y_label: String,
    /// Logarithmic `y` axis.
    pub log_y: bool,
    /// The curves (coloured from a fixed palette, in order).
    pub series: Vec<Series>,
    /// Picture size in pixels.
    pub size: (u32, u32),
}

impl LinePlot {
    fn kept(&self, s: &Series) -> Vec<(f64, f64)> {
        s.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_y || *y > 0.0))
            .collect()
    }

    fn ranges(&self) -> Result<((f64, f64), (f64, f64))> {
        let pts: Vec<(f64, f64)> = self.series.iter().flat_map(|s| self.kept(s)).collect();
        if pts.is_empty() {
            return Err(anyhow!("line plot has no drawable point"));
        }
        let fold = |f: fn(&(f64, f64)) -> f64| {
            pts.iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                })
        };
        let (mut x0, mut x1) = fold(|p| p.0);
        let (mut y0, mut y1) = fold(|p| p.1);
        if x1 <= x0 {
            (x0, x1) = (x0 - 0.5, x1 + 0.5);
        }
        if self.log_y {
            if y1 <= y0 {
                (y0, y1) = (y0 / 2.0, y1 * 2.0);
            }
        } else {
            let pad = if y1 > y0 {
                0.05 * (y1 - y0)
            } else {
                0.5 * y0.abs().max(1.0)
            };
            (y0, y1) = (y0 - pad, y1 + pad);
        }
        Ok(((x0, x1), (y0, y1)))
    }
}

/// Draws `plot` to `path` (PNG, or SVG when the name ends in `.svg`).
///
/// ```text
/// use crate::plot::{LinePlot, Series, draw_line_plot};
/// let plot = LinePlot {
///     title: "error".into(), x_label: "t (s)".into(), y_label: "e".into(), log_y: true,
///     series: vec![Series { label: "leg 1".into(), points: vec![(0.0, 1.0), (1.0, 0.1)] }],
///     size: (640, 400),
/// };
/// draw_line_plot(&plot, std::path::Path::new("error.png")).unwrap();
/// ```
pub fn draw_line_plot(plot: &LinePlot, path: &Path) -> Result<()> {
    register_font()?;
    // Drawn to a temporary file beside `path` (same extension), renamed on success: an
    // interrupted or failed drawing never leaves a partial picture at `path`.
    with_temp_path(path, |tmp| {
        if is_svg(path) {
            let root = SVGBackend::new(tmp, plot.size).into_drawing_area();
            draw_on(plot, &root)?;
            root.present().map_err(draw_err)
        } else {
            let root = BitMapBackend::new(tmp, plot.size).into_drawing_area();
            draw_on(plot, &root)?;
            root.present().map_err(draw_err)
        }
    })
}

macro_rules! draw_chart {
    ($plot:expr, $root:expr, $x:expr, $y:expr, $base:expr) => {{
        let font = |s: u32| (FONT_FAMILY, s).into_font();
        let mut chart = ChartBuilder::on($root)
            .caption($plot.title.clone(), font($base + 3))
            .margin(10)
            .x_label_area_size($base * 3)
            .y_label_area_size($base * 5)
            .build_cartesian_2d($x, $y)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc($plot.x_label.clone())
            .y_desc($plot.y_label.clone())
            .label_style(font($base))
            .axis_desc_style(font($base + 1))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(draw_err)?;
        for (i, s) in $plot.series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new($plot.kept(s), c.stroke_width(2)))
                .map_err(draw_err)?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        if $plot.series.len() > 1 || $plot.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .label_font(font($base))
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(draw_err)?;
        }
    }};
}

fn draw_on<DB: DrawingBackend>(plot: &LinePlot, root: &DrawingArea<DB, Shift>) -> Result<()> {
    let ((x0, x1), (y0, y1)) = plot.ranges()?;
    root.fill(&WHITE).map_err(draw_err)?;
    let base = (plot.size.1 as f64 / 35.0).clamp(11.0, 20.0) as u32;
    if plot.log_y {
        draw_chart!(plot, root, x0..x1, (y0..y1).log_scale(), base);
    } else {
        draw_chart!(plot, root, x0..x1, y0..y1, base);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_linear_and_log() {
        let dir = std::env::temp_dir().join(format!("legsight-lines-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let series = vec![
            Series {
                label: "a".into(),
                points: (0..50)
                    .map(|i| (i as f64 * 0.1, (-(i as f64) * 0.1).exp()))
                    .collect(),
            },
            Series {
                label: "b".into(),
                points: vec![(0.0, 0.5), (2.0, f64::NAN), (5.0, 0.01)],
            },
        ];
        for (log_y, name) in [(true, "a.png"), (false, "b.svg")] {
            let plot = LinePlot {
                title: "t".into(),
                x_label: "t (s)".into(),
                y_label: "e".into(),
                log_y,
                series: series.clone(),
                size: (480, 320),
            };
            let p = dir.join(name);
            draw_line_plot(&plot, &p).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        }
        let empty = LinePlot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_y: true,
            series: vec![Series {
                label: "z".into(),
                points: vec![(0.0, -1.0)],
            }],
            size: (100, 100),
        };
        assert!(draw_line_plot(&empty, &dir.join("c.png")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
