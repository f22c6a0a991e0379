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
        let (lo, hi) = ends
            .filter(|v| v.is_finite())
            .fold((0.0f64, 1.0f64), |(l, h), v| (l.min(v), h.max(v)));
        let names: Vec<&str> = self.bars.iter().map(|b| b.0.as_str()).collect();
        let label = |v: &f64| {
            let i = v.round();
            match (v - i).abs() < 1e-9 && i >= 0.0 {
                true => names
                    .get(i as usize)
                    .map_or(String::new(), |s| s.to_string()),
                false => String::new(),
            }
        };
        let mut chart = ChartBuilder::on(&body)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.6..(n as f64 - 0.4), (lo - 0.03)..(hi + 0.05))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n.max(1))
            .x_label_formatter(&label)
            .y_desc("Sobol index")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()?;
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
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(2)
            .draw()?;
        chart
            .configure_secondary_axes()
            .y_desc("empirical CDF")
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
        let steps = v
            .iter()
            .enumerate()
            .flat_map(|(i, &x)| [(x, i as f64 / n as f64), (x, (i + 1) as f64 / n as f64)]);
        chart
            .draw_secondary_series(LineSeries::new(
                std::iter::once((x0, 0.0)).chain(steps).chain([(x1, 1.0)]),
                cdf.stroke_width(2),
            ))?
            .label("empirical CDF")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 14, y)], cdf.stroke_width(2)));
        for (k, (name, x)) in self.marks.iter().enumerate() {
            let colour = RGBColor(60, 60, 60);
            chart.draw_secondary_series(std::iter::once(PathElement::new(
                [(*x, 0.0), (*x, 1.0)],
                colour.stroke_width(1),
            )))?;
            // Labels step down the chart, below the legend, so that neighbouring marks do not
            // overlap.
            let y = 0.86 - 0.06 * k as f64;
            let right = *x < x0 + 0.75 * (x1 - x0);
            let style = TextStyle::from((FONT, 13).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    if right {
                        plotters::style::text_anchor::HPos::Left
                    } else {
                        plotters::style::text_anchor::HPos::Right
                    },
                    plotters::style::text_anchor::VPos::Center,
                ),
            );
            chart.draw_secondary_series(std::iter::once(Text::new(
                format!(" {name} {} ", short(*x)),
                (*x, y),
                style,
            )))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, 14))
            .draw()?;
        Ok(())
    }
}
