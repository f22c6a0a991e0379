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

/// Draws a red cross at a data point with a label beside it on a white box (the optimum).
pub fn draw_marker<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    at: (f64, f64),
    label: String,
    size: u32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let width = (label.chars().count() as u32 * size * 55 / 100) as i32;
    let h = size as i32 + 6;
    let element = EmptyElement::at(at)
        + Cross::new((0, 0), 8, RED.stroke_width(3))
        + Rectangle::new([(10, -h - 4), (14 + width, -4)], WHITE.mix(0.85).filled())
        + Text::new(label, (12, -h), (FONT, size).into_font().color(&RED));
    chart.draw_series(std::iter::once(element))?;
    Ok(())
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
