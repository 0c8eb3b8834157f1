//! Heatmaps with a colour bar and a point overlay.

use super::{FONT_FAMILY, draw_err, is_svg, register_font};
use crate::atomic_file::with_temp_path;
use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColourScale {
    /// Linear between the ends.
    Linear,
    /// Logarithmic between the ends (both must be positive).
    Log,
}

/// A heatmap over a regular grid of cell centres.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title above the plot.
    pub title: String,
    /// Label of the `x` axis.
    pub x_label: String,
    /// Label of the `y` axis.
    pub y_label: String,
    /// What the colours show, for the legend line under the plot (e.g. "max position error in
    /// mm, log scale"); saturation of the colour range is appended.
    pub value_label: String,
    /// Short caption above the colour bar (the unit, e.g. "mm").
    pub bar_caption: String,
    /// Cell-centre `x` values (increasing, at least 1).
    pub xs: Vec<f64>,
    /// Cell-centre `y` values (increasing, at least 1).
    pub ys: Vec<f64>,
    /// `xs.len() * ys.len()` values, row-major (`y` outer). `NaN` cells are drawn grey.
    pub values: Vec<f64>,
    /// Colour scale.
    pub scale: ColourScale,
    /// Colour range; values outside saturate (`+inf` takes the top colour). `None`: from the
    /// finite values (for a log scale the upper end is capped at 50 times the median, so that
    /// blow-ups near singularities do not flatten the rest of the map).
    pub range: Option<(f64, f64)>,
    /// Point sets drawn over the map (e.g. a singularity locus), each in its own colour with
    /// a legend line under the plot (empty sets are neither drawn nor listed).
    pub overlays: Vec<Overlay>,
    /// Picture size in pixels.
    pub size: (u32, u32),
}

/// Points drawn over a heatmap in one colour, with their legend text.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlay {
    /// The points, in data coordinates.
    pub points: Vec<(f64, f64)>,
    /// Their colour.
    pub colour: RGBColor,
    /// Legend text.
    pub label: String,
}

impl Overlay {
    /// Red points (the singularity locus's colour).
    pub fn red(points: Vec<(f64, f64)>, label: String) -> Self {
        Self {
            points,
            colour: RED,
            label,
        }
    }
}

impl Heatmap {
    /// The overlays that have points.
    fn shown(&self) -> impl Iterator<Item = &Overlay> {
        self.overlays.iter().filter(|o| !o.points.is_empty())
    }

    /// The colour range actually used: `(lo, hi, saturated_below, saturated_above)`.
    pub fn colour_range(&self) -> Result<(f64, f64, bool, bool)> {
        let mut finite: Vec<f64> = self
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite() && (self.scale == ColourScale::Linear || *v > 0.0))
            .collect();
        let (lo, hi) = match self.range {
            Some(r) => r,
            None => {
                if finite.is_empty() {
                    return Err(anyhow!("heatmap has no finite value to colour"));
                }
                finite.sort_by(f64::total_cmp);
                let (min, max) = (finite[0], finite[finite.len() - 1]);
                let median = finite[finite.len() / 2];
                match self.scale {
                    ColourScale::Linear => (min, max),
                    ColourScale::Log => (min, max.min(50.0 * median)),
                }
            }
        };
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo, lo + lo.abs().max(1e-300))
        };
        if self.scale == ColourScale::Log && (lo.is_nan() || lo <= 0.0) {
            return Err(anyhow!("a log colour scale needs a positive range"));
        }
        let below = self.values.iter().any(|v| *v < lo);
        let above = self.values.iter().any(|v| *v > hi);
        Ok((lo, hi, below, above))
    }

    fn unit(&self, v: f64, lo: f64, hi: f64) -> f64 {
        let t = match self.scale {
            ColourScale::Linear => (v - lo) / (hi - lo),
            ColourScale::Log => (v.ln() - lo.ln()) / (hi.ln() - lo.ln()),
        };
        if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) }
    }
}

fn colour(t: f64) -> RGBColor {
    ViridisRGB::get_color(t as f32)
}

fn cell_edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for i in 0..n - 1 {
        e.push(0.5 * (c[i] + c[i + 1]));
    }
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// Draws `map` to `path` (PNG, or SVG when the name ends in `.svg`).
pub fn draw_heatmap(map: &Heatmap, path: &Path) -> Result<()> {
    register_font()?;
    let (nx, ny) = (map.xs.len(), map.ys.len());
    if nx == 0 || ny == 0 || map.values.len() != nx * ny {
        return Err(anyhow!(
            "heatmap needs {nx} x {ny} = {} values, got {}",
            nx * ny,
            map.values.len()
        ));
    }
    // Drawn to a temporary file beside `path` (same extension), renamed on success: an
    // interrupted or failed drawing never leaves a partial picture at `path`.
    with_temp_path(path, |tmp| {
        if is_svg(path) {
            let root = SVGBackend::new(tmp, map.size).into_drawing_area();
            draw_on(map, &root)?;
            root.present().map_err(draw_err)
        } else {
            let root = BitMapBackend::new(tmp, map.size).into_drawing_area();
            draw_on(map, &root)?;
            root.present().map_err(draw_err)
        }
    })
}

fn draw_on<DB: DrawingBackend>(map: &Heatmap, root: &DrawingArea<DB, Shift>) -> Result<()> {
    let (lo, hi, below, above) = map.colour_range()?;
    let (w, h) = map.size;
    root.fill(&WHITE).map_err(draw_err)?;
    let base = (h as f64 / 40.0).clamp(11.0, 20.0) as u32;
    let (title_area, body) = root.split_vertically(base * 2 + 10);
    title_area
        .draw(&Text::new(
            map.title.clone(),
            (10, 6),
            font(base + 3).color(&BLACK),
        ))
        .map_err(draw_err)?;
    let legend_h = base + 12 + (base + 8) * map.shown().count() as u32;
    let (body, legend) = body.split_vertically(h - (base * 2 + 10) - legend_h);
    let bar_w = (base * 9).max(110);
    let (plot_area, bar_area) = body.split_horizontally(w - bar_w);
    draw_cells(map, &plot_area, (lo, hi), base)?;
    match map.scale {
        ColourScale::Linear => draw_linear_bar(map, &bar_area, (lo, hi), base)?,
        ColourScale::Log => draw_log_bar(map, &bar_area, (lo, hi), base)?,
    }
    draw_legend(map, &legend, (lo, hi), (below, above), base)
}

/// The plot font at size `s`.
fn font(s: u32) -> FontDesc<'static> {
    (FONT_FAMILY, s).into_font()
}

/// Bar steps of the colour bar.
const BAR_STEPS: usize = 200;

/// The coloured cells (grey where undefined), the axes and the overlay points.
fn draw_cells<DB: DrawingBackend>(
    map: &Heatmap,
    plot_area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    base: u32,
) -> Result<()> {
    let (nx, ny) = (map.xs.len(), map.ys.len());
    let (w, h) = map.size;
    let xe = cell_edges(&map.xs);
    let ye = cell_edges(&map.ys);
    let mut chart = ChartBuilder::on(plot_area)
        .margin(8)
        .x_label_area_size(base * 3)
        .y_label_area_size(base * 4)
        .build_cartesian_2d(xe[0]..xe[nx], ye[0]..ye[ny])
        .map_err(draw_err)?;
    let grey = RGBColor(190, 190, 190);
    chart
        .draw_series((0..ny).flat_map(|iy| {
            let xe = &xe;
            let ye = &ye;
            (0..nx).map(move |ix| {
                let v = map.values[iy * nx + ix];
                let c = if v.is_nan() {
                    grey
                } else {
                    colour(map.unit(v, lo, hi))
                };
                Rectangle::new([(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])], c.filled())
            })
        }))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label.clone())
        .y_desc(map.y_label.clone())
        .label_style(font(base))
        .axis_desc_style(font(base + 1))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&|v| axis_tick(*v))
        .y_label_formatter(&|v| axis_tick(*v))
        .draw()
        .map_err(draw_err)?;
    let dot = (w.min(h) as f64 / 400.0).clamp(1.0, 3.0) as i32;
    for o in map.shown() {
        chart
            .draw_series(
                o.points
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), dot, o.colour.filled())),
            )
            .map_err(draw_err)?;
    }

    Ok(())
}

/// The chart of a colour bar: its caption and margins (the scale's own axes come after).
fn bar_builder<'a, 'b, DB: DrawingBackend>(
    map: &Heatmap,
    bar_area: &'a DrawingArea<DB, Shift>,
    base: u32,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(bar_area);
    b.caption(map.bar_caption.clone(), font(base))
        .margin_top(8)
        .margin_bottom(base * 3 + 8)
        .margin_left(4);
    b
}

/// The colour bar of a linear scale.
fn draw_linear_bar<DB: DrawingBackend>(
    map: &Heatmap,
    bar_area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    base: u32,
) -> Result<()> {
    let mut bar = bar_builder(map, bar_area, base)
        .set_label_area_size(LabelAreaPosition::Right, base * 7)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(draw_err)?;
    fill_bar(&mut bar, (lo, hi), |a| colour(map.unit(a, lo, hi)))?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(font(base))
        .y_labels(8)
        .y_label_formatter(&|v| fmt_tick(*v))
        .draw()
        .map_err(draw_err)?;
    Ok(())
}

/// Fills x in 0..1 of the colour bar `bar` from `a0` to `a1` on its y axis with
/// [`BAR_STEPS`] rectangles, each coloured by `colour_at` at its lower end.
fn fill_bar<DB: DrawingBackend>(
    bar: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    (a0, a1): (f64, f64),
    colour_at: impl Fn(f64) -> RGBColor,
) -> Result<()> {
    let at = |i: usize| a0 + (a1 - a0) * i as f64 / BAR_STEPS as f64;
    bar.draw_series(
        (0..BAR_STEPS)
            .map(|i| Rectangle::new([(0.0, at(i)), (1.0, at(i + 1))], colour_at(at(i)).filled())),
    )
    .map_err(draw_err)?;
    Ok(())
}

/// The colour bar of a log scale: linear in log10 with 1-2-5 key points.
fn draw_log_bar<DB: DrawingBackend>(
    map: &Heatmap,
    bar_area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    base: u32,
) -> Result<()> {
    // Linear coordinate in log10 space with 1-2-5 key points.
    let (l0, l1) = (lo.log10(), hi.log10());
    let mut ticks = Vec::new();
    for e in (l0.floor() as i32 - 1)..=(l1.ceil() as i32 + 1) {
        for m in [1.0, 2.0, 5.0] {
            let t = (m * 10f64.powi(e)).log10();
            if t >= l0 - 1e-12 && t <= l1 + 1e-12 {
                ticks.push(t);
            }
        }
    }
    // The bar occupies x in 0..1 of a 0..3 chart; tick labels are drawn to its right.
    let mut bar = bar_builder(map, bar_area, base)
        .build_cartesian_2d(0.0..3.0, l0..l1)
        .map_err(draw_err)?;
    fill_bar(&mut bar, (l0, l1), |a| {
        colour(map.unit(10f64.powf(a), lo, hi))
    })?;
    bar.draw_series(std::iter::once(Rectangle::new(
        [(0.0, l0), (1.0, l1)],
        BLACK.stroke_width(1),
    )))
    .map_err(draw_err)?;
    let style = font(base)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    bar.draw_series(
        ticks
            .iter()
            .map(|&t| PathElement::new(vec![(1.0, t), (1.25, t)], BLACK)),
    )
    .map_err(draw_err)?;
    bar.draw_series(
        ticks
            .iter()
            .map(|&t| Text::new(fmt_tick(10f64.powf(t)), (1.35, t), style.clone())),
    )
    .map_err(draw_err)?;
    Ok(())
}

/// The legend under the plot: what the colours mean, where they saturate, and the overlay.
fn draw_legend<DB: DrawingBackend>(
    map: &Heatmap,
    legend: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    (below, above): (bool, bool),
    base: u32,
) -> Result<()> {
    let label = format!(
        "colour: {}{}{}; grey: undefined",
        map.value_label,
        if above {
            format!(", saturated above {}", fmt_tick(hi))
        } else {
            String::new()
        },
        if below {
            format!(", saturated below {}", fmt_tick(lo))
        } else {
            String::new()
        }
    );
    legend
        .draw(&Text::new(label, (12, 2), font(base).color(&BLACK)))
        .map_err(draw_err)?;
    for (i, o) in map.shown().enumerate() {
        let y = (base + 10 + i as u32 * (base + 8)) as i32;
        legend
            .draw(&Circle::new(
                (18, y + (base / 2) as i32),
                4,
                o.colour.filled(),
            ))
            .map_err(draw_err)?;
        legend
            .draw(&Text::new(
                o.label.clone(),
                (30, y),
                font(base).color(&BLACK),
            ))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Axis tick labels with two decimals and no negative zero.
fn axis_tick(v: f64) -> String {
    if v.abs() < 5e-3 {
        "0".into()
    } else {
        format!("{v:.2}")
    }
}

/// Compact tick labels: 3 significant digits.
fn fmt_tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(scale: ColourScale) -> Heatmap {
        let xs: Vec<f64> = (0..20).map(|i| i as f64 * 0.01).collect();
        let ys: Vec<f64> = (0..10).map(|i| i as f64 * 0.02).collect();
        let mut values = Vec::new();
        for y in &ys {
            for x in &xs {
                values.push(1.0 + 100.0 * x * y);
            }
        }
        values[3] = f64::NAN;
        values[7] = f64::INFINITY;
        Heatmap {
            title: "test".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            value_label: "value".into(),
            bar_caption: "unit".into(),
            xs,
            ys,
            values,
            scale,
            range: None,
            overlays: vec![
                Overlay::red(vec![(0.05, 0.05)], "marked".into()),
                Overlay {
                    points: vec![(0.1, 0.1)],
                    colour: MAGENTA,
                    label: "other".into(),
                },
            ],
            size: (480, 360),
        }
    }

    #[test]
    fn draws_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("legsight-heatmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (scale, name) in [(ColourScale::Log, "a.png"), (ColourScale::Linear, "b.svg")] {
            let p = dir.join(name);
            draw_heatmap(&sample(scale), &p).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        }
        let mut bad = sample(ColourScale::Log);
        bad.values.pop();
        assert!(draw_heatmap(&bad, &dir.join("c.png")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn range_saturates_honestly() {
        let m = sample(ColourScale::Log);
        let (lo, hi, below, above) = m.colour_range().unwrap();
        assert_eq!(lo, 1.0);
        assert!(hi > lo && above && !below);
        assert_eq!(fmt_tick(0.0123), "0.012");
        assert_eq!(fmt_tick(12345.0), "1.2e4");
    }
}
