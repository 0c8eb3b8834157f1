//! Plots of the CLI, without C libraries: plotters' bitmap and SVG backends with a shipped font.
//!
//! One module for every figure of the toolkit:
//! - [`register_font`]: registers the shipped DejaVu Sans (`assets/DejaVuSans.ttf`, Bitstream
//!   Vera / DejaVu licence in `assets/DejaVuSans-LICENSE.txt`) as the `sans-serif` family;
//!   idempotent, called by every drawing function;
//! - [`Heatmap`] / [`draw_heatmap`]: a cell map with a colour bar (linear or log scale,
//!   saturation at the ends stated in the bar's label), grey `NaN` cells and an overlay of
//!   marked points (e.g. a singularity locus);
//! - [`LinePlot`] / [`draw_line_plot`]: time series and other curves, optional log `y` axis;
//! - [`map`]: the accuracy-map heatmap (the paper's Fig. 4);
//! - [`servo`]: the figures of a servo simulation (the paper's Figs. 5-7);
//! - [`camera`]: the synthetic camera image of `observe --png`.
//! - [`plan`]: a plan's schedule and a trajectory run's tracking error.
//!
//! The backend is chosen from the file name: `.svg` gives SVG, anything else PNG.

pub mod camera;
mod heatmap;
mod lines;
pub mod map;
pub mod plan;
pub mod servo;

pub use heatmap::{ColourScale, Heatmap, Overlay, draw_heatmap};
pub use lines::{LinePlot, Series, draw_line_plot};

use anyhow::{Result, anyhow};
use plotters::style::{FontStyle, RGBColor};
use std::sync::OnceLock;

/// The line colours of every figure (the first eight of the "tab10" palette).
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// The shipped font (DejaVu Sans).
static FONT_TTF: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Font family name used by all plots.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// Registers [`FONT_TTF`] as [`FONT_FAMILY`] (normal and bold styles). Safe to call often.
pub fn register_font() -> Result<()> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            plotters::style::register_font(FONT_FAMILY, style, FONT_TTF)
                .map_err(|_| "the shipped font is not a valid TTF".to_string())?;
        }
        Ok(())
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

/// Converts any drawing error into a one-line error.
pub(crate) fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Whether the path asks for SVG.
pub(crate) fn is_svg(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
}
