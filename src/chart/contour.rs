//! Filled contour charts of a metric over two swept axes (the paper's Figure 14), alone or as
//! small multiples over further axes. Bands and isolines come from the `contour` crate's
//! marching squares; this module only maps, clips and paints them.

use super::geometry::{clip_line, clip_ring, interp, keyhole};
use super::levels::{
    Levels, diverging, diverging_colour, diverging_span, edges, sequential, toward_best,
    toward_each,
};
use super::readout::{Quantity, ReadoutCell, coordinate};
use super::{DrawResult, FONT, Figure};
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
    /// Whether x and y are laid out logarithmically (their values all positive).
    pub log: [bool; 2],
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

    /// The grid point with the least value, or the greatest as `mark` says: (x, y, value).
    pub fn best(&self, mark: super::Mark) -> Option<(f64, f64, f64)> {
        let (nx, ny) = (self.x.1.len(), self.y.1.len());
        (0..nx)
            .flat_map(|ix| (0..ny).map(move |iy| (ix, iy)))
            .filter_map(|(ix, iy)| match self.at(ix, iy) {
                Cell::Value(v) => Some((self.x.1[ix], self.y.1[iy], v)),
                _ => None,
            })
            .min_by(|a, b| mark.pick(a.2, b.2))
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
    /// Cells hatched over their colour (as `grid.cells`; empty: none), and what the hatching
    /// means, for the legend ("shoes pull off in more than 1 % of launches").
    pub hatched: Vec<bool>,
    /// The hatching's legend text.
    pub hatch_label: String,
}

impl ContourPanel {
    /// A panel of `grid` with nothing marked or hatched besides its minimum.
    pub fn of(title: String, grid: Grid) -> Self {
        ContourPanel {
            title,
            grid,
            marks: Vec::new(),
            hatched: Vec::new(),
            hatch_label: String::new(),
        }
    }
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
    /// Which point of each panel to mark: its least value, or its greatest (a force margin).
    pub mark: super::Mark,
    /// What the marked point's label calls it ("min", "max", "robust optimum (least p99)").
    pub minimum_name: String,
    /// How the levels are chosen.
    pub levels: Levels,
}

/// The levels of a chart, the colour range they lie in, and each band's colour (band k between
/// edge k and edge k + 1 of [`edges`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// The contour levels.
    pub levels: Vec<f64>,
    /// The colour range's ends.
    pub lo: f64,
    pub hi: f64,
    /// One colour per band.
    pub colours: Vec<RGBColor>,
    /// Signed about zero: the zero isoline is drawn bold.
    pub diverging: bool,
}

impl Scale {
    /// The band edges: the levels, and the range's ends outside them.
    pub fn edges(&self) -> Vec<f64> {
        edges(&self.levels, self.lo, self.hi)
    }
}

impl ContourFigure {
    /// The data's least and greatest value over every panel.
    pub fn range(&self) -> Option<(f64, f64)> {
        let (lo, hi) = self
            .panels
            .iter()
            .filter_map(|p| p.grid.range())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (a, b)| {
                (l.min(a), h.max(b))
            });
        (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    /// The levels shared by all panels, the colour range and the bands' colours.
    pub fn scale(&self) -> Scale {
        let Some((lo, hi)) = self.range() else {
            return Scale {
                levels: vec![],
                lo: 0.0,
                hi: 1.0,
                colours: vec![],
                diverging: false,
            };
        };
        let hi = if hi > lo {
            hi
        } else {
            lo + lo.abs().max(1e-12) * 1e-6
        };
        let (levels, lo, hi, higher) = match &self.levels {
            Levels::Auto { higher } => (toward_best(lo, hi, *higher), lo, hi, *higher),
            Levels::Range {
                lo: a,
                hi: b,
                higher,
                near,
            } => (
                toward_each(*a, *b, *higher, near),
                lo.min(*a),
                hi.max(*b),
                *higher,
            ),
            Levels::Given(v) => {
                let mut v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
                v.sort_by(f64::total_cmp);
                v.dedup();
                let (a, b) = (
                    v.first().map_or(lo, |&x| x.min(lo)),
                    v.last().map_or(hi, |&x| x.max(hi)),
                );
                (v, a, b, false)
            }
            Levels::Diverging => {
                let (a, b) = diverging_span(lo, hi);
                let levels = diverging(lo, hi);
                let colours = diverging_colours(&edges(&levels, a, b));
                return Scale {
                    levels,
                    lo: a,
                    hi: b,
                    colours,
                    diverging: true,
                };
            }
        };
        let n = edges(&levels, lo, hi).len() - 1;
        let colours = (0..n)
            .map(|k| sequential(if higher { n - 1 - k } else { k }, n))
            .collect();
        Scale {
            levels,
            lo,
            hi,
            colours,
            diverging: false,
        }
    }
}

/// Each band's colour on a diverging scale: by its rank outwards from zero on its side.
fn diverging_colours(edges: &[f64]) -> Vec<RGBColor> {
    let mids: Vec<f64> = edges.windows(2).map(|e| 0.5 * (e[0] + e[1])).collect();
    let (neg, pos) = (
        mids.iter().filter(|&&m| m < 0.0).count(),
        mids.iter().filter(|&&m| m >= 0.0).count(),
    );
    mids.iter()
        .enumerate()
        .map(|(k, &m)| {
            if m < 0.0 {
                // Band k is the (neg − 1 − k)-th below zero, counted outwards.
                diverging_colour(neg - 1 - k, neg, true)
            } else {
                diverging_colour(k - neg, pos, false)
            }
        })
        .collect()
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
        self.draw_into(root, None)
    }

    fn draw_readout<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        cells: &mut Vec<ReadoutCell>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        self.draw_into(root, Some(cells))
    }
}

impl ContourFigure {
    /// Draws the figure; with `cells`, also what a pointer reads over each grid cell (an SVG's
    /// readout: a picture alone has no use for 40 000 strings).
    fn draw_into<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        mut cells: Option<&mut Vec<ReadoutCell>>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = super::draw_header(root, &self.title, &self.subtitle)?;
        let (w, _) = root.dim_in_pixel();
        let (plots, bar) = body.split_horizontally(w - 170);
        let scale = self.scale();
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols);
        let areas = plots.split_evenly((rows, cols));
        for (panel, area) in self.panels.iter().zip(&areas) {
            draw_panel(
                area,
                panel,
                &scale,
                (self.mark != super::Mark::None).then_some((self.mark, self.minimum_name.as_str())),
                self.panels.len() == 1,
                &self.metric,
                cells.as_deref_mut(),
            )?;
        }
        // The legend holds what the panels show besides the bands: invalid and failed points
        // and hatching, each only where there is some.
        let cells = || self.panels.iter().flat_map(|p| p.grid.cells.iter());
        let mut legend: Vec<(String, Swatch)> = Vec::new();
        if cells().any(|c| *c == Cell::Invalid) {
            legend.push(("invalid".into(), Swatch::Fill(INVALID)));
        }
        if cells().any(|c| *c == Cell::Failed) {
            legend.push(("failed (or not run)".into(), Swatch::Fill(FAILED)));
        }
        if let Some(p) = self.panels.iter().find(|p| p.hatched.iter().any(|&h| h)) {
            legend.push((p.hatch_label.clone(), Swatch::Hatch));
        }
        let font: TextStyle = (FONT, 12).into();
        let lines: Vec<Vec<String>> = legend
            .iter()
            .map(|(t, _)| {
                super::wrap(t, 130, |s| {
                    bar.estimate_text_size(s, &font)
                        .map_or(7 * s.len() as u32, |(w, _)| w)
                })
            })
            .collect();
        let legend_height = 10 + lines.iter().map(|l| 16 * l.len() as u32 + 6).sum::<u32>();
        let bar_height = bar.dim_in_pixel().1;
        let (bar, below) = bar.split_vertically(bar_height.saturating_sub(legend_height));
        draw_colour_bar(&bar.margin(10, 10, 10, 10), &self.metric, &scale)?;
        let mut y = 6;
        for ((_, swatch), text) in legend.iter().zip(&lines) {
            match swatch {
                Swatch::Fill(c) => {
                    below.draw(&Rectangle::new([(12, y), (26, y + 12)], c.filled()))?;
                }
                Swatch::Hatch => {
                    below.draw(&Rectangle::new(
                        [(12, y), (26, y + 12)],
                        BLACK.stroke_width(1),
                    ))?;
                    for k in 0..3 {
                        let o = 4 * k;
                        below.draw(&PathElement::new(
                            vec![(12 + o, y + 12), (16 + o, y)],
                            BLACK.stroke_width(1),
                        ))?;
                    }
                }
            }
            for (k, line) in text.iter().enumerate() {
                below.draw(&Text::new(
                    line.clone(),
                    (32, y + 16 * k as i32),
                    font.clone(),
                ))?;
            }
            y += 16 * text.len() as i32 + 6;
        }
        Ok(())
    }
}

/// How a legend entry is drawn.
enum Swatch {
    /// A filled square of a colour.
    Fill(RGBColor),
    /// A hatched square.
    Hatch,
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &ContourPanel,
    scale: &Scale,
    mark_minimum: Option<(super::Mark, &str)>,
    large: bool,
    metric: &str,
    readout: Option<&mut Vec<ReadoutCell>>,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    // The values as given (for labels), and the grid in the chart's coordinates (log₁₀ of a
    // logarithmic axis's values) for everything drawn.
    let given = &panel.grid;
    let log = [
        given.log[0] && given.x.1.iter().all(|&v| v > 0.0),
        given.log[1] && given.y.1.iter().all(|&v| v > 0.0),
    ];
    let to_chart = |v: f64, k: usize| if log[k] { v.log10() } else { v };
    let drawn = Grid {
        x: (
            given.x.0.clone(),
            given.x.1.iter().map(|&v| to_chart(v, 0)).collect(),
        ),
        y: (
            given.y.0.clone(),
            given.y.1.iter().map(|&v| to_chart(v, 1)).collect(),
        ),
        titles: given.titles.clone(),
        cells: given.cells.clone(),
        log: [false; 2],
    };
    let g = &drawn;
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
    let number = |v: &f64| short(*v);
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_desc(g.titles[0].as_str())
        .y_desc(g.titles[1].as_str())
        .label_style((FONT, font))
        .axis_desc_style((FONT, font + 1))
        .x_label_formatter(&number)
        .y_label_formatter(&number);
    if log[0] {
        mesh.x_labels(0);
    }
    if log[1] {
        mesh.y_labels(0);
    }
    mesh.draw()?;
    for (k, side) in [(0, super::Side::X), (1, super::Side::Y)] {
        if log[k] {
            let v = if k == 0 { &given.x.1 } else { &given.y.1 };
            let (a, b) = span(v);
            super::draw_log_ticks(&chart, area, side, (a, b), font)?;
        }
    }
    let to_axes = |(px, py): (f64, f64)| (interp(xs, px), interp(ys, py));
    let (w, h) = ((nx - 1) as f64, (ny - 1) as f64);
    // Contour coordinates put grid value (i, j) at (i + 0.5, j + 0.5); padding shifts by one.
    let to_index = |c: &GeoCoord| (c.x - 1.5, c.y - 1.5);
    let (levels, lo, hi) = (&scale.levels, scale.lo, scale.hi);
    if nx >= 2 && ny >= 2 && !levels.is_empty() {
        let (px, py, values) = g.padded_values();
        let builder = contour::ContourBuilder::new(px, py, true);
        let mut edges = scale.edges();
        // The contour crate's upper band edge is exclusive: lift the top so the maximum is in.
        if let Some(last) = edges.last_mut() {
            *last += (hi - lo).abs().max(1e-300) * 1e-9;
        }
        for (k, band) in builder.isobands(&values, &edges)?.iter().enumerate() {
            let colour = scale.colours.get(k).copied().unwrap_or(WHITE);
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
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        for (level, pieces) in g.isolines(&inside)? {
            let mut longest: &[(f64, f64)] = &[];
            // A difference's zero line is the one that matters: drawn bold.
            let stroke = if scale.diverging && level == 0.0 {
                BLACK.stroke_width(3)
            } else {
                BLACK.mix(0.7).stroke_width(1)
            };
            for piece in &pieces {
                if piece.len() > longest.len() {
                    longest = piece;
                }
                chart.draw_series(std::iter::once(PathElement::new(piece.clone(), stroke)))?;
            }
            // The label goes at the first point from the middle of the longest piece outwards
            // where its box stays inside the plotting area and clear of the labels placed
            // before it (dense levels near the optimum would stack them); else it is left out.
            let text = short(level);
            let style = (FONT, font - 1).into_font().color(&BLACK);
            let area = chart.plotting_area();
            let (tw, th) = area
                .estimate_text_size(&text, &style)
                .unwrap_or((8 * text.len() as u32, font));
            let (xr, yr) = area.get_pixel_range();
            let (tw, th) = (tw as i32, th as i32);
            let fits = |p: &(f64, f64)| {
                let (px, py) = chart.backend_coord(p);
                let inside = px - 2 >= xr.start
                    && px + tw + 2 < xr.end
                    && py - 2 >= yr.start
                    && py + th + 2 < yr.end;
                let clear = placed.iter().all(|&(x0, y0, x1, y1)| {
                    px + tw + 4 < x0 || px - 4 > x1 || py + th + 4 < y0 || py - 4 > y1
                });
                inside && clear
            };
            let mid = longest.len() / 2;
            let spot = (0..longest.len())
                .flat_map(|k| [mid + k, mid.wrapping_sub(k)])
                .filter_map(|i| longest.get(i))
                .find(|p| fits(p));
            if let Some(&at) = spot {
                let (px, py) = chart.backend_coord(&at);
                placed.push((px, py, px + tw, py + th));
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
    // Hatched cells: diagonal strokes over the cell, half-way to its neighbours.
    for ix in 0..nx {
        for iy in 0..ny {
            if !panel.hatched.get(ix * ny + iy).copied().unwrap_or(false) {
                continue;
            }
            let ((ax, bx), (ay, by)) = (half(xs, ix), half(ys, iy));
            let (p0, p1) = (
                chart.backend_coord(&(ax, ay)),
                chart.backend_coord(&(bx, by)),
            );
            let (x0, x1) = (p0.0.min(p1.0), p0.0.max(p1.0));
            let (y0, y1) = (p0.1.min(p1.1), p0.1.max(p1.1));
            let root = chart.plotting_area().strip_coord_spec();
            let (ox, oy) = chart.plotting_area().get_base_pixel();
            let mut k = x0 - (y1 - y0);
            while k < x1 {
                // The stroke from (k, y1) up to (k + (y1 − y0), y0), clipped to the cell.
                let (mut sx, mut sy, mut ex, mut ey) = (k, y1, k + (y1 - y0), y0);
                if sx < x0 {
                    sy -= x0 - sx;
                    sx = x0;
                }
                if ex > x1 {
                    ey += ex - x1;
                    ex = x1;
                }
                if ex > sx {
                    root.draw(&PathElement::new(
                        vec![(sx - ox, sy - oy), (ex - ox, ey - oy)],
                        BLACK.mix(0.45).stroke_width(1),
                    ))?;
                }
                k += 11;
            }
        }
    }
    // The minimum and further marks: their labels in the given values, drawn where the chart's
    // coordinates put them.
    let at_chart = |(x, y): (f64, f64)| (to_chart(x, 0), to_chart(y, 1));
    let minimum = mark_minimum.and_then(|(mark, _)| given.best(mark));
    // A further mark on the minimum's own point is said in the minimum's label instead.
    let (same, apart): (Vec<_>, Vec<_>) = panel
        .marks
        .iter()
        .partition(|(at, _)| minimum.is_some_and(|(x, y, _)| *at == (x, y)));
    let mut taken: Vec<(i32, i32)> = Vec::new();
    if let Some((x, y, v)) = minimum {
        let mut label = format!(
            "{} {} at {}={}, {}={}",
            mark_minimum.map_or("min", |(_, name)| name),
            short(v),
            given.x.0,
            short(x),
            given.y.0,
            short(y)
        );
        for (_, also) in &same {
            label.push_str(&format!(
                "; also the {}",
                also.split(" at ").next().unwrap_or(also)
            ));
        }
        taken = super::draw_marker(&mut chart, at_chart((x, y)), label, font, RED, &[])?;
    }
    for (k, (at, label)) in apart.into_iter().enumerate() {
        // Kept clear of the minimum's marker and the labels beside the marks before it.
        let near: Vec<(i32, i32)> = minimum
            .map(|(x, y, _)| chart.backend_coord(&at_chart((x, y))))
            .map(|(px, py)| {
                (-300..=300)
                    .step_by(10)
                    .flat_map(|dx| (-40..=40).step_by(10).map(move |dy| (px + dx, py + dy)))
                    .collect()
            })
            .unwrap_or_default();
        let colour = MARK_COLOURS[k % MARK_COLOURS.len()];
        let mut clear = near;
        clear.extend(taken.iter().copied());
        let label_box = super::draw_marker(
            &mut chart,
            at_chart(*at),
            label.clone(),
            font,
            colour,
            &clear,
        )?;
        taken.extend(label_box);
    }
    // What a pointer reads in each cell, over the cell's box half-way to its neighbours.
    let Some(cells) = readout else {
        return Ok(());
    };
    let title = titled(metric);
    let what = Quantity::titled(&title);
    let ys_text: Vec<String> = (0..ny)
        .map(|iy| coordinate(&given.y.0, &given.titles[1], given.y.1[iy]))
        .collect();
    cells.reserve(nx * ny);
    for ix in 0..nx {
        let x_text = coordinate(&given.x.0, &given.titles[0], given.x.1[ix]);
        for (iy, y_text) in ys_text.iter().enumerate() {
            let ((ax, bx), (ay, by)) = (half(xs, ix), half(ys, iy));
            let (p0, p1) = (
                chart.backend_coord(&(ax, ay)),
                chart.backend_coord(&(bx, by)),
            );
            let mut text = format!("{x_text}, {y_text}");
            if !panel.title.is_empty() {
                text += &format!(" ({})", panel.title);
            }
            text += &match g.at(ix, iy) {
                Cell::Value(v) => format!(": {}", what.say(v)),
                Cell::Invalid => ": invalid".into(),
                Cell::Failed => ": failed (or not run)".into(),
            };
            if panel.hatched.get(ix * ny + iy).copied().unwrap_or(false) {
                text += &format!("; {}", panel.hatch_label);
            }
            cells.push(ReadoutCell {
                min: (p0.0.min(p1.0), p0.1.min(p1.1)),
                max: (p0.0.max(p1.0), p0.1.max(p1.1)),
                text,
            });
        }
    }
    Ok(())
}

/// The colours of further marks, in order: black, then dark orange (the minimum is red).
const MARK_COLOURS: [RGBColor; 2] = [RGBColor(20, 20, 20), RGBColor(170, 70, 0)];

/// The contour crate's coordinate type.
type GeoCoord = geo_types::Coord<f64>;

fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    metric: &str,
    scale: &Scale,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    if scale.levels.is_empty() {
        return Ok(());
    }
    // The caption wraps to the bar's width ("Maximum pitch rate" over "(rad/s)"), smaller
    // where one word is wider than that.
    let width = area.dim_in_pixel().0;
    let (font, lines) = super::fit_text(area, &titled(metric), width, 13, FontStyle::Normal);
    let (caption, area) = area.split_vertically(8 + 17 * lines.len() as u32);
    for (k, line) in lines.into_iter().enumerate() {
        caption.draw(&Text::new(line, (0, 17 * k as i32), font.clone()))?;
    }
    // One equal block per band, however narrow in value, with every edge labelled: the bands
    // near the optimum are as tall as the others.
    let edges = scale.edges();
    let n = edges.len() - 1;
    let (aw, ah) = area.dim_in_pixel();
    let (bar_w, top, bottom) = (30i32, 6i32, ah as i32 - 6);
    let y_of = |k: usize| bottom - (bottom - top) * k as i32 / n.max(1) as i32;
    for k in 0..n {
        area.draw(&Rectangle::new(
            [(0, y_of(k + 1)), (bar_w, y_of(k))],
            scale.colours.get(k).copied().unwrap_or(WHITE).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(0, top), (bar_w, bottom)],
        BLACK.stroke_width(1),
    ))?;
    // A tick and a label at every edge, the labels thinned only where they would overlap.
    let label_font: TextStyle = (FONT, 11).into();
    let room = (bottom - top).max(1) as usize;
    let step = ((n + 1) * 14).div_ceil(room).max(1);
    for (k, e) in edges.iter().enumerate() {
        let y = y_of(k);
        area.draw(&PathElement::new(
            vec![(bar_w, y), (bar_w + 5, y)],
            BLACK.stroke_width(1),
        ))?;
        if k % step == 0 || k == n {
            let text = short(*e);
            let style = label_font
                .clone()
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                ));
            let _ = aw;
            area.draw(&Text::new(text, (bar_w + 8, y), style))?;
        }
    }
    Ok(())
}
