//! Bar charts of a sampling study: the Sobol indices of one metric (S1 and ST side by side per
//! uncertain parameter, with their 95 % intervals as whiskers), and the distribution of one
//! metric over a design's samples (a histogram with the empirical CDF over it and the
//! percentiles marked). Both are read from the study's files, never computed by running it.

use super::{DrawResult, FONT, Figure, series_color};
use crate::text::short;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One parameter's bars: its name, (S1, half-width), (ST, half-width).
pub type IndexBars = (String, (f64, f64), (f64, f64));

/// S1 and ST of one metric per parameter, with the half-widths of their intervals.
#[derive(Debug, Clone)]
pub struct IndexFigure {
    /// Main title.
    pub title: String,
    /// Second title line.
    pub subtitle: String,
    /// Per parameter: name, (S1, its half-width), (ST, its half-width).
    pub bars: Vec<IndexBars>,
}

impl Figure for IndexFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = super::draw_header(root, &self.title, &self.subtitle)?;
        let n = self.bars.len();
        let ends = self
            .bars
            .iter()
            .flat_map(|(_, a, b)| [a.0 - a.1, a.0 + a.1, b.0 - b.1, b.0 + b.1].into_iter());
        // The axis reaches the largest upper end of an interval, not 1.
        let (lo, hi) = ends
            .filter(|v| v.is_finite())
            .fold((0.0f64, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
        let hi = if hi > 0.0 { hi } else { 1.0 };
        let pad = 0.08 * (hi - lo);
        let number = |v: &f64| short(*v);
        let mut chart = ChartBuilder::on(&body)
            .margin(15)
            .x_label_area_size(70)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.6..(n as f64 - 0.4), (lo - pad.min(0.03))..(hi + pad))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc("Sobol index")
            .y_label_formatter(&number)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(1)
            .draw()?;
        // Each parameter's name under its bars, wrapped to its slot.
        let area = chart.plotting_area();
        let (xr, yr) = area.get_pixel_range();
        let (bx, by) = body.get_base_pixel();
        let slot = ((xr.end - xr.start) / n.max(1) as i32 - 6).max(40) as u32;
        let font: TextStyle = (FONT, 13).into();
        for (i, b) in self.bars.iter().enumerate() {
            let lines = super::wrap(&b.0, slot, |t| {
                area.estimate_text_size(t, &font)
                    .map_or(7 * t.len() as u32, |(w, _)| w)
            });
            let (px, _) = chart.backend_coord(&(i as f64, 0.0));
            for (k, line) in lines.iter().enumerate() {
                let style = font.clone().pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                ));
                body.draw(&Text::new(
                    line.clone(),
                    (px - bx, yr.end - by + 6 + 16 * k as i32),
                    style,
                ))?;
            }
        }
        chart.draw_series(std::iter::once(PathElement::new(
            [(-0.6, 0.0), (n as f64 - 0.4, 0.0)],
            BLACK.stroke_width(1),
        )))?;
        for (k, what) in ["S1 (first order)", "ST (total)"].into_iter().enumerate() {
            let colour = series_color(k);
            let offset = if k == 0 { -0.2 } else { 0.2 };
            let pick = |b: &IndexBars| if k == 0 { b.1 } else { b.2 };
            chart
                .draw_series(self.bars.iter().enumerate().map(|(i, b)| {
                    let (v, _) = pick(b);
                    let x = i as f64 + offset;
                    Rectangle::new([(x - 0.17, 0.0), (x + 0.17, v)], colour.filled())
                }))?
                .label(what)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled())
                });
            for (i, b) in self.bars.iter().enumerate() {
                let (v, c) = pick(b);
                let x = i as f64 + offset;
                let whisker = [
                    vec![(x, v - c), (x, v + c)],
                    vec![(x - 0.06, v - c), (x + 0.06, v - c)],
                    vec![(x - 0.06, v + c), (x + 0.06, v + c)],
                ];
                chart.draw_series(
                    whisker
                        .into_iter()
                        .map(|p| PathElement::new(p, BLACK.stroke_width(2))),
                )?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, 14))
            .draw()?;
        Ok(())
    }
}

/// The distribution of one metric over a design's samples.
#[derive(Debug, Clone)]
pub struct HistogramFigure {
    /// Main title.
    pub title: String,
    /// Second title line.
    pub subtitle: String,
    /// The metric's axis title.
    pub x_title: String,
    /// The ok samples' values, ascending.
    pub sorted: Vec<f64>,
    /// Percentiles to mark: name and value.
    pub marks: Vec<(String, f64)>,
}

impl Figure for HistogramFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = super::draw_header(root, &self.title, &self.subtitle)?;
        let v = &self.sorted;
        let (Some(&lo), Some(&hi)) = (v.first(), v.last()) else {
            body.draw(&Text::new("no ok samples to draw", (40, 40), (FONT, 18)))?;
            return Ok(());
        };
        let n = v.len();
        // √n bins (5 to 60), on a span padded a little either side.
        let bins = ((n as f64).sqrt().round() as usize).clamp(5, 60);
        let span = if hi > lo {
            hi - lo
        } else {
            hi.abs().max(1e-12) * 1e-3
        };
        let (x0, x1) = (lo - 0.02 * span, hi + 0.02 * span);
        let width = (x1 - x0) / bins as f64;
        let mut counts = vec![0usize; bins];
        for &x in v {
            counts[(((x - x0) / width) as usize).min(bins - 1)] += 1;
        }
        let density: Vec<f64> = counts
            .iter()
            .map(|&c| c as f64 / (n as f64 * width))
            .collect();
        let top = density.iter().cloned().fold(0.0, f64::max) * 1.12;
        let mut chart = ChartBuilder::on(&body)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .right_y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..top)?
            .set_secondary_coord(x0..x1, 0.0..1.05);
        chart
            .configure_mesh()
            .x_desc(self.x_title.as_str())
            .y_desc("probability density")
            .x_label_formatter(&|x| short(*x))
            .y_label_formatter(&|y| short(*y))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(1)
            .draw()?;
        chart
            .configure_secondary_axes()
            .y_desc("empirical CDF")
            .y_label_formatter(&|y| short(*y))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .draw()?;
        let bar = series_color(0).mix(0.55);
        chart
            .draw_series(density.iter().enumerate().map(|(k, &d)| {
                let a = x0 + k as f64 * width;
                Rectangle::new([(a, 0.0), (a + width, d)], bar.filled())
            }))?
            .label(format!("histogram of {n} ok samples"))
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], bar.filled()));
        let cdf = series_color(1);
        let steps: Vec<(f64, f64)> = std::iter::once((x0, 0.0))
            .chain(
                v.iter()
                    .enumerate()
                    .flat_map(|(i, &x)| [(x, i as f64 / n as f64), (x, (i + 1) as f64 / n as f64)]),
            )
            .chain([(x1, 1.0)])
            .collect();
        let cdf_pixels: Vec<(i32, i32)> = steps
            .iter()
            .step_by((steps.len() / 400).max(1))
            .map(|p| chart.borrow_secondary().backend_coord(p))
            .collect();
        chart
            .draw_secondary_series(LineSeries::new(steps, cdf.stroke_width(2)))?
            .label("empirical CDF")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 14, y)], cdf.stroke_width(2)));
        // The percentiles: a line each with its name at the top (two rows where names crowd);
        // their values are the subtitle's.
        let grey = RGBColor(60, 60, 60);
        let mut last_px: Option<i32> = None;
        let mut row = 0;
        let mut occupied = cdf_pixels;
        for (k, &d) in density.iter().enumerate() {
            let a = x0 + (k as f64 + 0.5) * width;
            occupied.extend((0..10).map(|j| chart.backend_coord(&(a, d * j as f64 / 10.0))));
        }
        for (name, x) in &self.marks {
            chart.draw_secondary_series(std::iter::once(PathElement::new(
                [(*x, 0.0), (*x, 1.0)],
                grey.stroke_width(1),
            )))?;
            let px = chart.backend_coord(&(*x, 0.0)).0;
            row = match last_px {
                Some(p) if (px - p).abs() < 36 => 1 - row,
                _ => 0,
            };
            last_px = Some(px);
            let style = TextStyle::from((FONT, 12).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Bottom,
                ),
            );
            let y = if row == 0 { 1.045 } else { 1.005 };
            chart.draw_secondary_series(std::iter::once(Text::new(
                name.clone(),
                (*x, y),
                style,
            )))?;
            for k in 0..20 {
                occupied.push(chart.backend_coord(&(*x, top * k as f64 / 20.0)));
            }
        }
        let font: TextStyle = (FONT, 14).into();
        let area = chart.plotting_area();
        let (xr, yr) = area.get_pixel_range();
        let corner = super::legend_corner(
            (260, 2 * 22 + 10),
            (xr.start, xr.end),
            (yr.start, yr.end),
            &occupied,
        );
        chart
            .configure_series_labels()
            .position(corner)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(font)
            .draw()?;
        Ok(())
    }
}

/// The percentiles as the subtitle says them: "p1 0.3819, p5 0.3870, …", every value to the
/// one precision that tells them apart.
pub fn percentile_text(marks: &[(String, f64)]) -> String {
    let decimals = precision(&marks.iter().map(|m| m.1).collect::<Vec<_>>());
    marks
        .iter()
        .map(|(n, v)| format!("{n} {v:.decimals$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Decimals that tell values apart: two significant digits of the smallest gap between them
/// (at least four significant digits of the largest, at most 8 decimals).
fn precision(values: &[f64]) -> usize {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let gap = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|g| *g > 0.0)
        .fold(f64::INFINITY, f64::min);
    let size = v.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let from_gap = if gap.is_finite() {
        (1.0 - gap.log10().floor()) as i64
    } else {
        0
    };
    let from_size = if size > 0.0 {
        (3.0 - size.log10().floor()) as i64
    } else {
        0
    };
    from_gap.max(from_size).clamp(0, 8) as usize
}
