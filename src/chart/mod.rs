//! Charts drawn from results, never from simulations. Each chart is a [`Figure`]: one drawing
//! function generic over the plotters backend, rendered by [`save`] to both PNG and SVG. Text
//! uses an embedded DejaVu Sans, so a machine without any font package draws the same PNG.

mod contour;
pub mod figures;
mod geometry;
mod history;
mod line;

pub use contour::{Cell, ContourFigure, ContourPanel, Grid};
pub use history::HistoryFigure;
pub use line::{LineFigure, Series};

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;
use thiserror::Error;

/// Why a chart could not be drawn.
#[derive(Debug, Error)]
#[error("cannot draw {path}: {message}")]
pub struct ChartError {
    /// The file being drawn.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// The error type inside drawing code.
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Something that draws itself onto any plotters backend.
pub trait Figure {
    /// Size in pixels.
    fn size(&self) -> (u32, u32) {
        (1000, 750)
    }

    /// Draws onto `root` (already white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// The font family every chart uses.
pub const FONT: &str = "sans-serif";

/// Registers the embedded font (once per process).
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let fonts = [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Italic, dejavu::sans::oblique()),
        ];
        for (style, bytes) in fonts {
            // The bytes are a font the dejavu crate ships: they always parse.
            let _ = plotters::style::register_font(FONT, style, bytes);
        }
    });
}

/// Draws `fig` to `stem.png` and `stem.svg`; returns both paths.
pub fn save(fig: &impl Figure, stem: &Path) -> Result<[PathBuf; 2], ChartError> {
    register_fonts();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let err = |path: &Path, e: &dyn std::fmt::Display| ChartError {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    {
        let root = BitMapBackend::new(&png, fig.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&png, &e))?;
        fig.draw(&root).map_err(|e| err(&png, &e))?;
        root.present().map_err(|e| err(&png, &e))?;
    }
    {
        let root = SVGBackend::new(&svg, fig.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&svg, &e))?;
        fig.draw(&root).map_err(|e| err(&svg, &e))?;
        root.present().map_err(|e| err(&svg, &e))?;
    }
    Ok([png, svg])
}

/// Draws the title and subtitle lines across the top of `root`; returns the area below them.
pub fn draw_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (header, body) = root.split_vertically(70);
    header.draw(&Text::new(
        title.to_string(),
        (20, 10),
        (FONT, 24).into_font().style(FontStyle::Bold),
    ))?;
    header.draw(&Text::new(subtitle.to_string(), (20, 44), (FONT, 13)))?;
    Ok(body)
}

/// Draws a red cross at a data point with a label beside it on a white box (the optimum). The
/// label goes up and to the right of the point, or flips left and below where that would leave
/// the plotting area, so that a minimum on the right or top edge keeps its label in view.
pub fn draw_marker<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    at: (f64, f64),
    label: String,
    size: u32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let font = (FONT, size).into_font().color(&RED);
    let area = chart.plotting_area();
    let (tw, th) = area
        .estimate_text_size(&label, &font)
        .unwrap_or((label.chars().count() as u32 * size * 55 / 100, size));
    let (xr, yr) = area.get_pixel_range();
    let point = chart.backend_coord(&at);
    let (dx, dy) = label_offset(
        point,
        (tw as i32, th as i32),
        (xr.start, xr.end),
        (yr.start, yr.end),
    );
    let (w, h) = (tw as i32, th as i32);
    let element = EmptyElement::at(at)
        + Cross::new((0, 0), 8, RED.stroke_width(3))
        + Rectangle::new(
            [(dx - 2, dy - 2), (dx + w + 2, dy + h + 2)],
            WHITE.mix(0.85).filled(),
        )
        + Text::new(label, (dx, dy), font);
    chart.draw_series(std::iter::once(element))?;
    Ok(())
}

/// Where a label of `size` (w, h) pixels goes relative to a marker at pixel `point`, within the
/// pixel ranges `x` and `y` of the plotting area: up-right by default, flipped left when it
/// would pass the right edge, flipped below when it would pass the top, and pushed back inside
/// when the area is narrower than the label on that side.
pub fn label_offset(
    point: (i32, i32),
    (w, h): (i32, i32),
    x: (i32, i32),
    y: (i32, i32),
) -> (i32, i32) {
    const GAP: i32 = 12;
    let mut dx = GAP;
    if point.0 + dx + w > x.1 {
        dx = -GAP - w;
    }
    // Keep the box inside the area however narrow the room.
    dx = dx.clamp(x.0 - point.0, (x.1 - w - point.0).max(x.0 - point.0));
    let mut dy = -GAP - h;
    if point.1 + dy < y.0 {
        dy = GAP;
    }
    dy = dy.clamp(y.0 - point.1, (y.1 - h - point.1).max(y.0 - point.1));
    (dx, dy)
}

/// A perceptual colour for t in [0, 1] (viridis).
pub fn viridis(t: f64) -> RGBColor {
    use plotters::style::colors::colormaps::ViridisRGB;
    ViridisRGB::get_color_normalized(t.clamp(0.0, 1.0) as f32, 0.0, 1.0)
}

/// A distinct colour for series k.
pub fn series_color(k: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(120, 120, 120),
        RGBColor(0, 0, 0),
    ];
    PALETTE[k % PALETTE.len()]
}

/// About `n` round numbers spanning [lo, hi].
pub fn nice_levels(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).floor();
    let last = (hi / step).ceil();
    (0..=((last - first) as usize))
        .map(|i| (first + i as f64) * step)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::label_offset;

    /// The label's box stays inside the plotting area wherever the marker is: corners, edges,
    /// the middle, and an area barely wider than the label.
    #[test]
    fn a_marker_label_never_leaves_the_plotting_area() {
        let (x, y) = ((60, 860), (80, 700));
        let size = (300, 16);
        for px in [60, 61, 300, 600, 859, 860] {
            for py in [80, 81, 400, 699, 700] {
                let (dx, dy) = label_offset((px, py), size, x, y);
                let (x0, y0, x1, y1) = (px + dx, py + dy, px + dx + size.0, py + dy + size.1);
                assert!(
                    x0 >= x.0 && x1 <= x.1,
                    "x: marker at ({px}, {py}), box {x0}..{x1}"
                );
                assert!(
                    y0 >= y.0 && y1 <= y.1,
                    "y: marker at ({px}, {py}), box {y0}..{y1}"
                );
            }
        }
        // Up and to the right when there is room.
        assert_eq!(label_offset((300, 400), size, x, y), (12, -28));
        // Flipped left at the right edge, below at the top.
        assert!(label_offset((860, 400), size, x, y).0 < 0);
        assert!(label_offset((300, 80), size, x, y).1 > 0);
    }
}
