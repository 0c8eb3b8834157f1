//! The synthetic camera image of `observe --png`: what the camera sees, to compare with a real
//! frame. The canvas is the image (scaled down to at most 2048 px a side): leg bodies drawn
//! far to near in light tints of their colours, the visible pieces of every limb in the leg's
//! colour, hidden parts (behind a nearer leg) dashed grey, the leg numbers, and the outlines
//! of the base (through the base joints) and of the platform (through the platform joints).

use super::{FONT_FAMILY, draw_err, is_svg, register_font};
use crate::atomic_file::with_temp_path;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::Path;

/// A point in image pixel coordinates `(u, v)` (pixel centres at integers).
pub type Px = (f64, f64);

/// One leg in the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct LegDrawing {
    /// The label (the leg number).
    pub label: String,
    /// Whether the leg is observable (otherwise its label says so, in red).
    pub observable: bool,
    /// Depth of its middle (m; drawing order, far first).
    pub depth: f64,
    /// The leg body between its two limbs (limb 1 from base to platform, limb 2 back).
    pub outline: Option<[Px; 4]>,
    /// Visible limb pieces.
    pub visible: Vec<[Px; 2]>,
    /// Hidden limb pieces (inside the image, behind a nearer leg).
    pub hidden: Vec<[Px; 2]>,
    /// Where the label goes.
    pub label_at: Option<Px>,
}

/// The picture.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraImage {
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// A line of text at the top.
    pub title: String,
    /// The legs.
    pub legs: Vec<LegDrawing>,
    /// Base outline vertices in order (`None`: behind the camera).
    pub base: Vec<Option<Px>>,
    /// Platform outline vertices in order (`None`: behind the camera).
    pub platform: Vec<Option<Px>>,
}

/// Leg `n`'s colour in the camera image: [`super::PALETTE`] in the order red, blue, green,
/// orange, purple, then cyan (not in the palette), so that neighbouring legs contrast.
const LEG_COLOURS: [RGBColor; 6] = [
    super::PALETTE[3],
    super::PALETTE[0],
    super::PALETTE[2],
    super::PALETTE[1],
    super::PALETTE[4],
    RGBColor(23, 190, 207),
];

/// Largest canvas side (px).
const MAX_SIDE: f64 = 2048.0;

/// Draws `img` to `path` (PNG, or SVG when the name ends in `.svg`), atomically.
pub fn draw_camera_image(img: &CameraImage, path: &Path) -> Result<()> {
    register_font()?;
    let scale = (MAX_SIDE / f64::from(img.width.max(img.height))).min(1.0);
    let size = (
        ((f64::from(img.width) * scale).round() as u32).max(1),
        ((f64::from(img.height) * scale).round() as u32).max(1),
    );
    with_temp_path(path, |tmp| {
        if is_svg(path) {
            let root = SVGBackend::new(tmp, size).into_drawing_area();
            draw_on(img, scale, &root)?;
            root.present().map_err(draw_err)
        } else {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            draw_on(img, scale, &root)?;
            root.present().map_err(draw_err)
        }
    })
}

fn draw_on<DB: DrawingBackend>(
    img: &CameraImage,
    scale: f64,
    root: &DrawingArea<DB, Shift>,
) -> Result<()> {
    // Image pixel (u, v) covers [u - 1/2, u + 1/2]: canvas coordinate (u + 1/2) * scale.
    let c = |p: Px| -> (i32, i32) {
        let f = |x: f64| ((x + 0.5) * scale).round().clamp(-1e7, 1e7) as i32;
        (f(p.0), f(p.1))
    };
    let side = f64::from(img.width.max(img.height)) * scale;
    let base_font = (side / 70.0).clamp(10.0, 28.0) as u32;
    let font = |s: u32| (FONT_FAMILY, s).into_font();
    let limb_width = ((side / 500.0).round() as u32).clamp(2, 6);
    root.fill(&RGBColor(236, 236, 232)).map_err(draw_err)?;

    // Base outline first (the floor), then the legs far to near, then the platform outline.
    let outline = |pts: &[Option<Px>], colour: RGBColor| -> Result<()> {
        let n = pts.len();
        for i in 0..n {
            if let (Some(a), Some(b)) = (pts[i], pts[(i + 1) % n]) {
                root.draw(&PathElement::new(
                    vec![c(a), c(b)],
                    colour.stroke_width(limb_width),
                ))
                .map_err(draw_err)?;
            }
        }
        for p in pts.iter().flatten() {
            root.draw(&Circle::new(c(*p), limb_width as i32 + 2, colour.filled()))
                .map_err(draw_err)?;
        }
        Ok(())
    };
    outline(&img.base, RGBColor(90, 90, 90))?;

    let mut order: Vec<usize> = (0..img.legs.len()).collect();
    order.sort_by(|&a, &b| img.legs[b].depth.total_cmp(&img.legs[a].depth));
    for &i in &order {
        let leg = &img.legs[i];
        let colour = LEG_COLOURS[i % LEG_COLOURS.len()];
        if let Some(q) = leg.outline {
            let tint = colour.mix(0.22);
            root.draw(&Polygon::new(
                q.iter().map(|&p| c(p)).collect::<Vec<_>>(),
                tint,
            ))
            .map_err(draw_err)?;
        }
        for seg in &leg.visible {
            root.draw(&PathElement::new(
                vec![c(seg[0]), c(seg[1])],
                colour.stroke_width(limb_width),
            ))
            .map_err(draw_err)?;
        }
    }
    // Hidden parts over everything: dashed grey.
    let dash = (4 * limb_width) as i32;
    for leg in &img.legs {
        for seg in &leg.hidden {
            root.draw(&DashedPathElement::new(
                vec![c(seg[0]), c(seg[1])],
                dash,
                dash,
                RGBColor(120, 120, 120).stroke_width(limb_width.max(2) - 1),
            ))
            .map_err(draw_err)?;
        }
    }
    outline(&img.platform, RGBColor(40, 60, 140))?;

    // Labels.
    for (i, leg) in img.legs.iter().enumerate() {
        let Some(at) = leg.label_at else { continue };
        let (x, y) = c(at);
        let colour = LEG_COLOURS[i % LEG_COLOURS.len()];
        let (text, col) = if leg.observable {
            (leg.label.clone(), colour)
        } else {
            (
                format!("{} (not observable)", leg.label),
                RGBColor(200, 0, 0),
            )
        };
        let style = TextStyle::from(font(base_font));
        let (tw, th) = root.estimate_text_size(&text, &style).map_err(draw_err)?;
        let (w, h) = (tw as i32 + 8, th as i32 + 6);
        let (x0, y0) = (x + 6, y - h / 2);
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(draw_err)?;
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            col.stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(text, (x0 + 4, y0 + 3), style.color(&col)))
            .map_err(draw_err)?;
    }

    // Title and legend.
    let lines = [
        img.title.clone(),
        "limbs: visible pieces in the leg's colour, hidden parts dashed grey; outlines: base (grey), platform (blue)".to_string(),
    ];
    let small = (base_font * 8 / 10).max(9);
    for (k, text) in lines.iter().enumerate() {
        let y = 6 + k as i32 * (small as i32 + 6);
        root.draw(&Text::new(
            text.clone(),
            (8, y),
            font(small).color(&RGBColor(30, 30, 30)),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let img = CameraImage {
            width: 640,
            height: 480,
            title: "test".into(),
            legs: vec![LegDrawing {
                label: "1".into(),
                observable: false,
                depth: 1.0,
                outline: Some([(100.0, 400.0), (200.0, 50.0), (220.0, 55.0), (120.0, 405.0)]),
                visible: vec![[(100.0, 400.0), (150.0, 225.0)]],
                hidden: vec![[(150.0, 225.0), (200.0, 50.0)]],
                label_at: Some((160.0, 228.0)),
            }],
            base: vec![Some((50.0, 450.0)), Some((600.0, 450.0)), None],
            platform: vec![
                Some((150.0, 60.0)),
                Some((500.0, 60.0)),
                Some((320.0, 20.0)),
            ],
        };
        for name in ["a.png", "b.svg"] {
            let p = dir.path().join(name);
            draw_camera_image(&img, &p).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        }
    }
}
