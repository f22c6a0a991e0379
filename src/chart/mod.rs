//! Charts drawn from results, never from simulations. Each chart is a [`Figure`]: one drawing
//! function generic over the plotters backend, rendered by [`save`] to both PNG and SVG. Text
//! uses an embedded DejaVu Sans, so a machine without any font package draws the same PNG.

mod backend;
pub mod bars;
mod contour;
pub mod figures;
mod geometry;
mod history;
pub mod levels;
mod line;
pub mod readout;

pub use backend::{GlyphText, TextBox, text_boxes};
pub use bars::{HistogramFigure, IndexFigure};
pub use contour::{Cell, ContourFigure, ContourPanel, Grid};
pub use history::HistoryFigure;
pub use line::{LineFigure, Series};

/// Which point of a chart's values its marker names: none, the least (a rate: lower is
/// better), or the greatest (a contact-force margin: higher is better).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// No marker.
    None,
    /// The least value, labelled "min".
    Least,
    /// The greatest value, labelled "max".
    Greatest,
}

impl Mark {
    /// The best value of a metric, by which way it is better: the greatest where higher is,
    /// else the least (a quantity reported for context is marked at its least, as before).
    pub fn best_of(metric: &str) -> Mark {
        match crate::response::metric(metric).map(|m| m.sense) {
            Some(crate::response::Sense::Higher) => Mark::Greatest,
            _ => Mark::Least,
        }
    }

    /// Whether the marked point is the one ranked first by `a < b` (`Less`): the least or
    /// the greatest.
    fn pick(self, a: f64, b: f64) -> std::cmp::Ordering {
        match self {
            Mark::Greatest => b.total_cmp(&a),
            _ => a.total_cmp(&b),
        }
    }

    /// What its label calls the marked point by default.
    pub fn name(self) -> &'static str {
        match self {
            Mark::Greatest => "max",
            _ => "min",
        }
    }
}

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

    /// Draws onto `root` as [`Figure::draw`] does, and adds to `cells` the cells a pointer can
    /// read a value from (a contour's grid cells; none for other charts).
    fn draw_readout<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        cells: &mut Vec<readout::ReadoutCell>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let _ = cells;
        self.draw(root)
    }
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

/// Draws `fig` to `stem.png` and `stem.svg`, side by side (a sweep's charts are drawn after its
/// runs, while the other cores would idle); returns both paths.
pub fn save(fig: &(impl Figure + Sync), stem: &Path) -> Result<[PathBuf; 2], ChartError> {
    register_fonts();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let (a, b) = rayon::join(|| save_png(fig, &png), || save_svg(fig, &svg));
    a.and(b)?;
    Ok([png, svg])
}

fn err(path: &Path, e: &dyn std::fmt::Display) -> ChartError {
    ChartError {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn save_png(fig: &impl Figure, png: &Path) -> Result<(), ChartError> {
    let root = GlyphText(BitMapBackend::new(png, fig.size())).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(png, &e))?;
    fig.draw(&root).map_err(|e| err(png, &e))?;
    root.present().map_err(|e| err(png, &e))
}

/// The SVG carries the readout cells over its drawing (see [`readout`]).
fn save_svg(fig: &impl Figure, svg: &Path) -> Result<(), ChartError> {
    let mut text = String::new();
    let mut cells = Vec::new();
    {
        let root = SVGBackend::with_string(&mut text, fig.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(svg, &e))?;
        fig.draw_readout(&root, &mut cells)
            .map_err(|e| err(svg, &e))?;
        root.present().map_err(|e| err(svg, &e))?;
    }
    std::fs::write(svg, readout::annotate(&text, &cells)).map_err(|e| err(svg, &e))
}

/// Draws the title and subtitle lines across the top of `root`; returns the area below them.
/// Both wrap to the canvas width at spaces; a word too wide for a line (a long spec name) draws
/// in a smaller size, so no text runs off the canvas.
pub fn draw_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<DrawingArea<DB, Shift>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let width = root.dim_in_pixel().0.saturating_sub(40);
    let fit = |text: &str, size: u32, style: FontStyle| fit_text(root, text, width, size, style);
    let (title_font, titles) = fit(title, 24, FontStyle::Bold);
    let (sub_font, subs) = fit(subtitle, 13, FontStyle::Normal);
    let title_step = title_font.font.get_size() as i32 + 6;
    let top = 10 + title_step * titles.len().max(1) as i32 + 4;
    let (header, body) = root.split_vertically((top + 17 * subs.len() as i32 + 10) as u32);
    for (k, line) in titles.into_iter().enumerate() {
        header.draw(&Text::new(
            line,
            (20, 10 + title_step * k as i32),
            title_font.clone(),
        ))?;
    }
    for (k, line) in subs.into_iter().enumerate() {
        header.draw(&Text::new(
            line,
            (20, top + 17 * k as i32),
            sub_font.clone(),
        ))?;
    }
    Ok(body)
}

/// `text` wrapped to `width` pixels at `size` in `style`, and the font it is drawn in: a word
/// too wide for a line (a long spec name) sets the whole text smaller, down to 8 px, so no text
/// runs off its area.
pub fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    width: u32,
    size: u32,
    style: FontStyle,
) -> (TextStyle<'static>, Vec<String>) {
    // FontDesc::style keeps the regular face's metrics: name the style when building it.
    let font = |size: u32| -> TextStyle<'static> { (FONT, size, style).into_font().into() };
    let measure = |f: &TextStyle, s: &str| {
        area.estimate_text_size(s, f)
            .map_or(s.len() as u32 * size, |(w, _)| w)
    };
    let big = font(size);
    let mut lines = wrap(text, width, |s| measure(&big, s));
    // A line still too wide (one long name) breaks after its hyphens and underscores.
    if lines.iter().any(|l| measure(&big, l) > width) {
        let spaced = text.replace('-', "- ").replace('_', "_ ");
        lines = wrap(&spaced, width, |s| measure(&big, s))
            .into_iter()
            .map(|l| l.replace("- ", "-").replace("_ ", "_"))
            .collect();
    }
    let widest = lines.iter().map(|l| measure(&big, l)).max().unwrap_or(0);
    if widest <= width {
        return (big, lines);
    }
    let smaller = (size * width / widest).max(8);
    (font(smaller), lines)
}

/// `text` broken into lines no wider than `width` pixels (as `measure` says), at the spaces
/// after "; " or ", " where it can, else at any space; a word wider than a line stands alone.
pub fn wrap(text: &str, width: u32, measure: impl Fn(&str) -> u32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let joined = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if line.is_empty() || measure(&joined) <= width {
            line = joined;
            continue;
        }
        // Prefer breaking after the last clause separator of the line, if one is near its end.
        match line.rfind("; ").or_else(|| line.rfind(", ")) {
            Some(at) if measure(&line[..at + 1]) * 4 >= width * 3 => {
                let rest = line[at + 2..].to_string();
                lines.push(line[..at + 1].to_string());
                line = format!("{rest} {word}");
                if measure(&line) > width {
                    lines.push(rest);
                    line = word.to_string();
                }
            }
            _ => {
                lines.push(std::mem::take(&mut line));
                line = word.to_string();
            }
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Draws a cross at a data point with a label beside it on a white box (an optimum), in
/// `colour`. The label takes the corner around the point (up-right, up-left, down-right,
/// down-left) that stays inside the plotting area and covers the fewest of the pixels in
/// `occupied` (the data drawn), so it neither runs off an edge nor hides a curve. Returns the
/// pixels the label's box covers (a grid of them), for later labels to keep clear of.
pub fn draw_marker<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    at: (f64, f64),
    label: String,
    size: u32,
    colour: RGBColor,
    occupied: &[(i32, i32)],
) -> Result<Vec<(i32, i32)>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let font = (FONT, size).into_font().color(&colour);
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
        occupied,
    );
    let (w, h) = (tw as i32, th as i32);
    let element = EmptyElement::at(at)
        + Cross::new((0, 0), 8, colour.stroke_width(3))
        + Rectangle::new(
            [(dx - 2, dy - 2), (dx + w + 2, dy + h + 2)],
            WHITE.mix(0.85).filled(),
        )
        + Text::new(label, (dx, dy), font);
    chart.draw_series(std::iter::once(element))?;
    let (x0, y0) = (point.0 + dx, point.1 + dy);
    Ok((x0..=x0 + w)
        .step_by(4)
        .flat_map(|x| (y0..=y0 + h).step_by(4).map(move |y| (x, y)))
        .collect())
}

/// Where a label of `size` (w, h) pixels goes relative to a marker at pixel `point`, within the
/// pixel ranges `x` and `y` of the plotting area: the first of up-right, up-left, down-right
/// and down-left that fits without being pushed and covers fewest `occupied` pixels; a corner
/// that does not fit is pushed back inside (however narrow the room) and taken only when none
/// fits.
pub fn label_offset(
    point: (i32, i32),
    (w, h): (i32, i32),
    x: (i32, i32),
    y: (i32, i32),
    occupied: &[(i32, i32)],
) -> (i32, i32) {
    const GAP: i32 = 12;
    let corners = [
        (GAP, -GAP - h),
        (-GAP - w, -GAP - h),
        (GAP, GAP),
        (-GAP - w, GAP),
    ];
    let score = |&(dx, dy): &(i32, i32)| {
        let cx = dx.clamp(x.0 - point.0, (x.1 - w - point.0).max(x.0 - point.0));
        let cy = dy.clamp(y.0 - point.1, (y.1 - h - point.1).max(y.0 - point.1));
        let (x0, y0) = (point.0 + cx - 3, point.1 + cy - 3);
        let covered = occupied
            .iter()
            .filter(|p| p.0 >= x0 && p.0 <= x0 + w + 6 && p.1 >= y0 && p.1 <= y0 + h + 6)
            .count();
        let pushed = usize::from((cx, cy) != (dx, dy));
        ((pushed, covered), (cx, cy))
    };
    corners
        .iter()
        .map(score)
        .min_by_key(|(s, _)| *s)
        .map_or((GAP, -GAP - h), |(_, offset)| offset)
}

/// The corner of the plotting area (pixel ranges `x`, `y`) for a legend box of (w, h) pixels
/// that covers the fewest `occupied` pixels: upper right, upper left, lower right, lower left,
/// first on a tie.
pub fn legend_corner(
    (w, h): (i32, i32),
    x: (i32, i32),
    y: (i32, i32),
    occupied: &[(i32, i32)],
) -> plotters::chart::SeriesLabelPosition {
    use plotters::chart::SeriesLabelPosition as P;
    const M: i32 = 10;
    let boxes = [
        (P::UpperRight, (x.1 - w - M, y.0 + M)),
        (P::UpperLeft, (x.0 + M, y.0 + M)),
        (P::LowerRight, (x.1 - w - M, y.1 - h - M)),
        (P::LowerLeft, (x.0 + M, y.1 - h - M)),
    ];
    let covered = |(x0, y0): (i32, i32)| {
        occupied
            .iter()
            .filter(|p| p.0 >= x0 && p.0 <= x0 + w && p.1 >= y0 && p.1 <= y0 + h)
            .count()
    };
    boxes
        .into_iter()
        .min_by_key(|(_, at)| covered(*at))
        .map_or(P::UpperRight, |(pos, _)| pos)
}

/// Pixels along a polyline of data points: each point and a few between neighbours, for
/// [`label_offset`] and [`legend_corner`] to steer clear of.
pub fn trace<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    line: &[(f64, f64)],
) -> Vec<(i32, i32)> {
    let px: Vec<(i32, i32)> = line.iter().map(|p| chart.backend_coord(p)).collect();
    let mut out = Vec::with_capacity(px.len() * 4);
    for pair in px.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let n = ((x1 - x0).abs().max((y1 - y0).abs()) / 4).clamp(1, 64);
        out.extend((0..n).map(|k| (x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n)));
    }
    out.extend(px.last());
    out
}

/// Which axis of a chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The horizontal axis.
    X,
    /// The vertical axis.
    Y,
}

/// Draws a logarithmic axis's ticks, light grid lines and labels at 1, 2 and 5 × 10ᵏ between
/// `lo` and `hi` (values), for a chart whose coordinate on that side is log₁₀ of the value;
/// labels go outside the plotting area, into `outer` (the area the chart was built on).
pub fn draw_log_ticks<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    outer: &DrawingArea<DB, Shift>,
    side: Side,
    (lo, hi): (f64, f64),
    size: u32,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let plot = chart.plotting_area();
    let (xr, yr) = plot.get_pixel_range();
    let (bx, by) = outer.get_base_pixel();
    let (xs, ys) = (chart.x_range(), chart.y_range());
    let pos = match side {
        Side::X => Pos::new(HPos::Center, VPos::Top),
        Side::Y => Pos::new(HPos::Right, VPos::Center),
    };
    let font = TextStyle::from((FONT, size).into_font()).pos(pos);
    for v in levels::log_ticks(lo, hi) {
        let l = v.log10();
        let (line, at) = match side {
            Side::X => (vec![(l, ys.start), (l, ys.end)], (l, ys.start)),
            Side::Y => (vec![(xs.start, l), (xs.end, l)], (xs.start, l)),
        };
        plot.draw(&PathElement::new(
            line,
            RGBColor(225, 225, 225).stroke_width(1),
        ))?;
        let (px, py) = chart.backend_coord(&at);
        let (tick, label) = match side {
            Side::X => (
                vec![(px - bx, yr.end - by), (px - bx, yr.end - by + 5)],
                (px - bx, yr.end - by + 8),
            ),
            Side::Y => (
                vec![(xr.start - bx - 5, py - by), (xr.start - bx, py - by)],
                (xr.start - bx - 8, py - by),
            ),
        };
        outer.draw(&PathElement::new(tick, BLACK.stroke_width(1)))?;
        outer.draw(&Text::new(crate::text::short(v), label, font.clone()))?;
    }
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

#[cfg(test)]
mod tests {
    use super::{label_offset, wrap};

    /// Wrapped lines fit, keep every word, and break after a clause where one is close.
    #[test]
    fn a_subtitle_wraps_to_the_width_at_clause_breaks() {
        let measure = |s: &str| 7 * s.chars().count() as u32;
        let text = "fixed: Table 1 but xi=0.05 theta_E=0.3 m=1700 J=5000 N=10; paper convention, \
                    elastic and rigid guideways";
        let lines = wrap(text, 420, measure);
        assert!(lines.len() >= 2, "{lines:?}");
        assert!(lines.iter().all(|l| measure(l) <= 420), "{lines:?}");
        assert_eq!(lines.join(" "), text);
        assert!(lines[0].ends_with(';'), "{lines:?}");
        assert_eq!(wrap("short", 420, measure), vec!["short"]);
    }

    /// The label's box stays inside the plotting area wherever the marker is: corners, edges,
    /// the middle, and an area barely wider than the label.
    #[test]
    fn a_marker_label_never_leaves_the_plotting_area() {
        let (x, y) = ((60, 860), (80, 700));
        let size = (300, 16);
        for px in [60, 61, 300, 600, 859, 860] {
            for py in [80, 81, 400, 699, 700] {
                let (dx, dy) = label_offset((px, py), size, x, y, &[]);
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
        assert_eq!(label_offset((300, 400), size, x, y, &[]), (12, -28));
        // Flipped left at the right edge, below at the top.
        assert!(label_offset((860, 400), size, x, y, &[]).0 < 0);
        assert!(label_offset((300, 80), size, x, y, &[]).1 > 0);
        // Away from a curve that runs through the up-right corner.
        let curve: Vec<(i32, i32)> = (300..620).map(|px| (px, 380)).collect();
        let (dx, dy) = label_offset((300, 400), size, x, y, &curve);
        assert!(dy > 0 || dx < 0, "({dx}, {dy})");
    }
}
