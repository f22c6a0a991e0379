//! Filled contour charts of a metric over two swept axes (the paper's Figure 14), alone or as
//! small multiples over further axes. Bands and isolines come from the `contour` crate's
//! marching squares; this module only maps, clips and paints them.

use super::geometry::{clip_line, clip_ring, interp, keyhole};
use super::{DrawResult, FONT, Figure, nice_levels, viridis};
use crate::text::{short, titled};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour of invalid points.
const INVALID: RGBColor = RGBColor(200, 200, 200);
/// Colour of failed points.
const FAILED: RGBColor = RGBColor(230, 120, 120);

/// One level's isoline: the level and its pieces, each a polyline in axis coordinates.
pub type Isoline = (f64, Vec<Vec<(f64, f64)>>);

/// What a grid point holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A value of the metric.
    Value(f64),
    /// The point's inputs were invalid.
    Invalid,
    /// The simulation failed (or the point has not been run).
    Failed,
}

/// A metric over two axes; cell (ix, iy) is `cells[ix * ny + iy]` (the first axis slowest, as
/// results.csv orders them).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// x axis name and values.
    pub x: (String, Vec<f64>),
    /// y axis name and values.
    pub y: (String, Vec<f64>),
    /// The x and the y axis's titles, e.g. "Guideway length L (m)".
    pub titles: [String; 2],
    /// The cells.
    pub cells: Vec<Cell>,
}

impl Grid {
    fn at(&self, ix: usize, iy: usize) -> Cell {
        self.cells[ix * self.y.1.len() + iy]
    }

    /// Least and greatest value.
    pub fn range(&self) -> Option<(f64, f64)> {
        let vals = self.cells.iter().filter_map(|c| {
            if let Cell::Value(v) = c {
                Some(*v)
            } else {
                None
            }
        });
        vals.fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
    }

    /// The grid point with the least value: (x, y, value).
    pub fn minimum(&self) -> Option<(f64, f64, f64)> {
        let (nx, ny) = (self.x.1.len(), self.y.1.len());
        (0..nx)
            .flat_map(|ix| (0..ny).map(move |iy| (ix, iy)))
            .filter_map(|(ix, iy)| match self.at(ix, iy) {
                Cell::Value(v) => Some((self.x.1[ix], self.y.1[iy], v)),
                _ => None,
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))
    }

    /// The isolines at `levels`, as polylines in axis coordinates clipped to the grid's range.
    pub fn isolines(&self, levels: &[f64]) -> Result<Vec<Isoline>, contour::Error> {
        let (xs, ys) = (&self.x.1, &self.y.1);
        let (w, h) = ((xs.len() - 1) as f64, (ys.len() - 1) as f64);
        let (px, py, values) = self.padded_values();
        let lines = contour::ContourBuilder::new(px, py, true).lines(&values, levels)?;
        Ok(lines
            .iter()
            .map(|line| {
                let pieces = line
                    .geometry()
                    .0
                    .iter()
                    .flat_map(|ls| {
                        let pts: Vec<(f64, f64)> =
                            ls.0.iter().map(|c| (c.x - 1.5, c.y - 1.5)).collect();
                        clip_line(&pts, w, h)
                    })
                    .map(|piece| {
                        piece
                            .into_iter()
                            .map(|(px, py)| (interp(xs, px), interp(ys, py)))
                            .collect()
                    })
                    .collect();
                (line.threshold(), pieces)
            })
            .collect())
    }

    /// Values padded by one replicated cell on each side, holes filled from the nearest value,
    /// in the contour crate's layout (x fastest).
    fn padded_values(&self) -> (usize, usize, Vec<f64>) {
        let (nx, ny) = (self.x.1.len(), self.y.1.len());
        let mut v: Vec<Option<f64>> = (0..ny)
            .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
            .map(|(ix, iy)| {
                if let Cell::Value(z) = self.at(ix, iy) {
                    Some(z)
                } else {
                    None
                }
            })
            .collect();
        // Multi-source breadth-first fill: each hole takes a nearest valid value, so holes
        // create no isolines of their own (they are painted over as invalid).
        let mut frontier: Vec<usize> = (0..v.len()).filter(|&i| v[i].is_some()).collect();
        while !frontier.is_empty() {
            let mut next = Vec::new();
            for i in frontier {
                let (ix, iy) = (i % nx, i / nx);
                let around = [
                    (ix > 0).then(|| i - 1),
                    (ix + 1 < nx).then(|| i + 1),
                    (iy > 0).then(|| i - nx),
                    (iy + 1 < ny).then(|| i + nx),
                ];
                for j in around.into_iter().flatten() {
                    if v[j].is_none() {
                        v[j] = v[i];
                        next.push(j);
                    }
                }
            }
            frontier = next;
        }
        let (px, py) = (nx + 2, ny + 2);
        let mut out = vec![0.0; px * py];
        for jy in 0..py {
            for jx in 0..px {
                let (ix, iy) = (
                    jx.saturating_sub(1).min(nx - 1),
                    jy.saturating_sub(1).min(ny - 1),
                );
                out[jx + jy * px] = v[ix + iy * nx].unwrap_or(0.0);
            }
        }
        (px, py, out)
    }
}

/// One contour panel: a grid, drawn with given levels and colour range.
#[derive(Debug, Clone)]
pub struct ContourPanel {
    /// Panel title (the fixed values of further axes, or empty).
    pub title: String,
    /// The data.
    pub grid: Grid,
    /// Further points to mark, with their labels (a sampling study's deterministic optimum).
    pub marks: Vec<((f64, f64), String)>,
}

/// A contour chart of one or more panels sharing one colour scale.
#[derive(Debug, Clone)]
pub struct ContourFigure {
    /// Main title.
    pub title: String,
    /// Second title line (the parameters held fixed).
    pub subtitle: String,
    /// Metric name (colour bar title).
    pub metric: String,
    /// Panels, drawn row by row.
    pub panels: Vec<ContourPanel>,
    /// Panels per row.
    pub columns: usize,
    /// Mark each panel's minimum.
    pub mark_minimum: bool,
    /// What the minimum's label calls it ("min", "robust optimum (least p99)").
    pub minimum_name: String,
}

impl ContourFigure {
    /// Contour levels shared by all panels, and the colour range.
    pub fn levels(&self) -> (Vec<f64>, f64, f64) {
        let (lo, hi) = self
            .panels
            .iter()
            .filter_map(|p| p.grid.range())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (a, b)| {
                (l.min(a), h.max(b))
            });
        if !(lo.is_finite() && hi.is_finite()) {
            return (vec![], 0.0, 1.0);
        }
        let hi = if hi > lo {
            hi
        } else {
            lo + lo.abs().max(1e-12) * 1e-6
        };
        let levels = nice_levels(lo, hi, 10);
        let (first, last) = (levels[0].min(lo), levels[levels.len() - 1].max(hi));
        (levels, first, last)
    }
}

impl Figure for ContourFigure {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(self.columns.max(1)) as u32;
        let cols = self.columns.max(1) as u32;
        if self.panels.len() == 1 {
            (1000, 760)
        } else {
            // A row of a few panels (one per motor) gets panels large enough to read alone.
            let (pw, ph) = if cols <= 3 { (480, 500) } else { (380, 330) };
            (160 + pw * cols, 110 + ph * rows)
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = root.dim_in_pixel();
        let body = super::draw_header(root, &self.title, &self.subtitle)?;
        let (plots, bar) = body.split_horizontally(w - 150);
        let (levels, lo, hi) = self.levels();
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols);
        let areas = plots.split_evenly((rows, cols));
        for (panel, area) in self.panels.iter().zip(&areas) {
            draw_panel(
                area,
                panel,
                &levels,
                lo,
                hi,
                self.mark_minimum.then_some(self.minimum_name.as_str()),
                self.panels.len() == 1,
            )?;
        }
        // The bar's own height (the header above it wraps to as many lines as it needs).
        let _ = h;
        let bar_height = bar.dim_in_pixel().1;
        let (bar, legend) = bar.split_vertically(bar_height.saturating_sub(60));
        draw_colour_bar(&bar.margin(10, 10, 10, 10), &self.metric, &levels, lo, hi)?;
        for (k, (label, colour)) in [("invalid", INVALID), ("failed", FAILED)]
            .into_iter()
            .enumerate()
        {
            let y = 10 + 18 * k as i32;
            legend.draw(&Rectangle::new([(12, y), (26, y + 12)], colour.filled()))?;
            legend.draw(&Text::new(label, (32, y), (FONT, 12)))?;
        }
        Ok(())
    }
}

fn band_colour(lo_edge: f64, hi_edge: f64, lo: f64, hi: f64) -> RGBColor {
    viridis((0.5 * (lo_edge + hi_edge) - lo) / (hi - lo))
}

/// The band edges: the levels, widened to the colour range.
fn band_edges(levels: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut t: Vec<f64> = levels.to_vec();
    if t.first().is_none_or(|&f| f > lo) {
        t.insert(0, lo);
    }
    if t.last().is_none_or(|&l| l < hi) {
        t.push(hi);
    }
    // The contour crate's upper band edge is exclusive: lift the top so the maximum is inside.
    if let Some(last) = t.last_mut() {
        *last += (hi - lo).abs().max(1e-300) * 1e-9;
    }
    t
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &ContourPanel,
    levels: &[f64],
    lo: f64,
    hi: f64,
    mark_minimum: Option<&str>,
    large: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let g = &panel.grid;
    let (xs, ys) = (&g.x.1, &g.y.1);
    let (nx, ny) = (xs.len(), ys.len());
    let span = |v: &[f64]| {
        (
            v.iter().cloned().fold(f64::INFINITY, f64::min),
            v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let ((x0, x1), (y0, y1)) = (span(xs), span(ys));
    let font = if large { 16 } else { 12 };
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title.clone(), (FONT, font + 2))
        .margin(8)
        .x_label_area_size(if large { 50 } else { 36 })
        .y_label_area_size(if large { 70 } else { 52 })
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(g.titles[0].as_str())
        .y_desc(g.titles[1].as_str())
        .label_style((FONT, font))
        .axis_desc_style((FONT, font + 1))
        .draw()?;
    let to_axes = |(px, py): (f64, f64)| (interp(xs, px), interp(ys, py));
    let (w, h) = ((nx - 1) as f64, (ny - 1) as f64);
    // Contour coordinates put grid value (i, j) at (i + 0.5, j + 0.5); padding shifts by one.
    let to_index = |c: &GeoCoord| (c.x - 1.5, c.y - 1.5);
    if nx >= 2 && ny >= 2 && !levels.is_empty() {
        let (px, py, values) = g.padded_values();
        let builder = contour::ContourBuilder::new(px, py, true);
        let edges = band_edges(levels, lo, hi);
        for band in builder.isobands(&values, &edges)? {
            let colour = band_colour(band.min_v(), band.max_v(), lo, hi);
            for poly in band.geometry().0.iter() {
                let outer: Vec<(f64, f64)> = poly.exterior().0.iter().map(to_index).collect();
                let holes: Vec<Vec<(f64, f64)>> = poly
                    .interiors()
                    .iter()
                    .map(|r| r.0.iter().map(to_index).collect())
                    .collect();
                let ring = clip_ring(&keyhole(&outer, &holes), w, h);
                if ring.len() >= 3 {
                    let pts: Vec<(f64, f64)> = ring.into_iter().map(to_axes).collect();
                    chart.draw_series(std::iter::once(Polygon::new(pts, colour.filled())))?;
                }
            }
        }
        let inside: Vec<f64> = levels
            .iter()
            .copied()
            .filter(|l| *l > lo && *l < hi)
            .collect();
        for (level, pieces) in g.isolines(&inside)? {
            let mut longest: &[(f64, f64)] = &[];
            for piece in &pieces {
                if piece.len() > longest.len() {
                    longest = piece;
                }
                chart.draw_series(std::iter::once(PathElement::new(
                    piece.clone(),
                    BLACK.mix(0.7).stroke_width(1),
                )))?;
            }
            // The label goes at the first point from the middle of the longest piece outwards
            // where its box stays inside the plotting area.
            let text = short(level);
            let style = (FONT, font - 1).into_font().color(&BLACK);
            let area = chart.plotting_area();
            let (tw, th) = area
                .estimate_text_size(&text, &style)
                .unwrap_or((8 * text.len() as u32, font));
            let (xr, yr) = area.get_pixel_range();
            let fits = |p: &(f64, f64)| {
                let (px, py) = chart.backend_coord(p);
                px - 2 >= xr.start
                    && px + tw as i32 + 2 < xr.end
                    && py - 2 >= yr.start
                    && py + th as i32 + 2 < yr.end
            };
            let mid = longest.len() / 2;
            let spot = (0..longest.len())
                .flat_map(|k| [mid + k, mid.wrapping_sub(k)])
                .filter_map(|i| longest.get(i))
                .find(|p| fits(p));
            if let Some(&at) = spot {
                chart.draw_series(std::iter::once(Text::new(text, at, style)))?;
            }
        }
    }
    // Invalid and failed points: the cell around each, half-way to its neighbours.
    let half = |v: &[f64], i: usize| {
        let lo = if i == 0 {
            v[0]
        } else {
            0.5 * (v[i - 1] + v[i])
        };
        let hi = if i + 1 == v.len() {
            v[i]
        } else {
            0.5 * (v[i] + v[i + 1])
        };
        (lo, hi)
    };
    for ix in 0..nx {
        for iy in 0..ny {
            let colour = match g.at(ix, iy) {
                Cell::Value(_) => continue,
                Cell::Invalid => INVALID,
                Cell::Failed => FAILED,
            };
            let ((ax, bx), (ay, by)) = (half(xs, ix), half(ys, iy));
            chart.draw_series(std::iter::once(Rectangle::new(
                [(ax, ay), (bx, by)],
                colour.filled(),
            )))?;
        }
    }
    let minimum = g.minimum().filter(|_| mark_minimum.is_some());
    // A further mark on the minimum's own point is said in the minimum's label instead.
    let (same, apart): (Vec<_>, Vec<_>) = panel
        .marks
        .iter()
        .partition(|(at, _)| minimum.is_some_and(|(x, y, _)| *at == (x, y)));
    if let Some((x, y, v)) = minimum {
        let mut label = format!(
            "{} {} at {}={}, {}={}",
            mark_minimum.unwrap_or("min"),
            short(v),
            g.x.0,
            short(x),
            g.y.0,
            short(y)
        );
        for (_, also) in &same {
            label.push_str(&format!(
                "; also the {}",
                also.split(" at ").next().unwrap_or(also)
            ));
        }
        super::draw_marker(&mut chart, (x, y), label, font, RED, &[])?;
    }
    for (at, label) in apart {
        // Kept clear of the minimum's marker and the label beside it.
        let near: Vec<(i32, i32)> = g
            .minimum()
            .map(|(x, y, _)| chart.backend_coord(&(x, y)))
            .map(|(px, py)| {
                (-300..=300)
                    .step_by(10)
                    .flat_map(|dx| (-40..=40).step_by(10).map(move |dy| (px + dx, py + dy)))
                    .collect()
            })
            .unwrap_or_default();
        super::draw_marker(&mut chart, *at, label.clone(), font, BLACK_MARK, &near)?;
    }
    Ok(())
}

/// The colour of a further mark: black, apart from the minimum's red.
const BLACK_MARK: RGBColor = RGBColor(20, 20, 20);

/// The contour crate's coordinate type.
type GeoCoord = geo_types::Coord<f64>;

fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    metric: &str,
    levels: &[f64],
    lo: f64,
    hi: f64,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    if levels.is_empty() {
        return Ok(());
    }
    // The caption wraps to the bar's width ("Maximum pitch rate" over "(rad/s)").
    let font: TextStyle = (FONT, 13).into();
    let width = area.dim_in_pixel().0;
    let lines = super::wrap(&titled(metric), width, |s| {
        area.estimate_text_size(s, &font)
            .map_or(7 * s.len() as u32, |(w, _)| w)
    });
    let (caption, area) = area.split_vertically(8 + 17 * lines.len() as u32);
    for (k, line) in lines.into_iter().enumerate() {
        caption.draw(&Text::new(line, (0, 17 * k as i32), font.clone()))?;
    }
    let mut chart = ChartBuilder::on(&area)
        .y_label_area_size(0)
        .right_y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)?
        .set_secondary_coord(0.0..1.0, lo..hi);
    let edges = band_edges(levels, lo, hi);
    chart.draw_series(edges.windows(2).map(|e| {
        Rectangle::new(
            [(0.0, e[0]), (1.0, e[1].min(hi))],
            band_colour(e[0], e[1], lo, hi).filled(),
        )
    }))?;
    chart
        .configure_secondary_axes()
        .y_labels(levels.len())
        .label_style((FONT, 12))
        .y_label_formatter(&|v| short(*v))
        .draw()?;
    Ok(())
}
