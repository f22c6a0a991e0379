//! Line charts: a metric against one swept axis (the paper's Figure 13), one line per series.

use super::{DrawResult, FONT, Figure, series_color};
use crate::text::{short, titled};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One line: (x, y) with gaps where y is missing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// The points; None where the point is invalid or failed.
    pub points: Vec<(f64, Option<f64>)>,
    /// A short note beside each point (the best d at each L), or none.
    pub notes: Vec<String>,
}

/// A line chart.
#[derive(Debug, Clone)]
pub struct LineFigure {
    /// Main title.
    pub title: String,
    /// Second title line.
    pub subtitle: String,
    /// x quantity name (in the minimum's label).
    pub x: String,
    /// The x axis's title, e.g. "Inclination theta_E (deg)".
    pub x_title: String,
    /// Tick labels for a categorical x (values 0, 1, …: motor names); empty for numbers.
    pub x_labels: Vec<String>,
    /// y quantity name.
    pub y: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Which point of each series to mark: its least value, or its greatest (a force margin).
    pub mark: super::Mark,
    /// Lay x out logarithmically (its values all positive), ticks on 1, 2 and 5 × 10ᵏ.
    pub x_log: bool,
}

impl LineFigure {
    /// An x value as its labels show it: a category's name, or the number.
    fn x_text(&self, x: f64) -> String {
        match self.x_labels.get(x.round() as usize) {
            Some(l) => l.clone(),
            None => short(x),
        }
    }
}

impl Figure for LineFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = super::draw_header(root, &self.title, &self.subtitle)?;
        // On a logarithmic x the chart's coordinate is log₁₀ x; labels say x.
        let log = self.x_log
            && self
                .series
                .iter()
                .flat_map(|s| s.points.iter())
                .all(|p| p.0 > 0.0);
        let fx = |x: f64| if log { x.log10() } else { x };
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(move |&(x, y)| (fx(x), y)))
        };
        let (x0, x1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
        let (y0, y1) = pts()
            .filter_map(|p| p.1)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
        if !(x0.is_finite() && y0.is_finite()) {
            body.draw(&Text::new("no valid points to draw", (40, 40), (FONT, 18)))?;
            return Ok(());
        }
        let pad = ((y1 - y0) * 0.08).max(y1.abs().max(1e-12) * 1e-3);
        // A little room either side, so the end points' markers are drawn whole.
        let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
        // Categories sit in the middle of their slots; numbers get a little room.
        let xpad = if self.x_labels.is_empty() {
            0.02 * (x1 - x0)
        } else {
            0.5
        };
        let mut chart = ChartBuilder::on(&body)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x0 - xpad)..(x1 + xpad), (y0 - pad)..(y1 + pad))?;
        // A categorical x is labelled by name at its whole-number positions only.
        let category = |v: &f64| {
            let i = v.round();
            match (v - i).abs() < 1e-9 {
                true => self.x_labels.get(i as usize).cloned().unwrap_or_default(),
                false => String::new(),
            }
        };
        let number = |v: &f64| short(*v);
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(self.x_title.as_str())
            .y_desc(titled(&self.y))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(1)
            .x_label_formatter(&number)
            .y_label_formatter(&number);
        if !self.x_labels.is_empty() {
            mesh.x_labels(self.x_labels.len())
                .x_label_formatter(&category);
        }
        if log {
            // Ticks and grid lines at 1, 2, 5 × 10ᵏ, drawn below.
            mesh.x_labels(0).disable_x_mesh();
        }
        mesh.draw()?;
        if log {
            super::draw_log_ticks(
                &chart,
                &body,
                super::Side::X,
                (10f64.powf(x0), 10f64.powf(x1)),
                14,
            )?;
        }
        let mut occupied = Vec::new();
        for (k, s) in self.series.iter().enumerate() {
            let colour = series_color(k);
            // Split at gaps so a missing point is not bridged.
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for &(x, y) in &s.points {
                match y {
                    Some(y) => runs.last_mut().expect("non-empty").push((fx(x), y)),
                    None => runs.push(Vec::new()),
                }
            }
            let mut first = true;
            for run in runs.into_iter().filter(|r| !r.is_empty()) {
                occupied.extend(super::trace(&chart, &run));
                let series =
                    chart.draw_series(LineSeries::new(run.clone(), colour.stroke_width(2)))?;
                if first {
                    series.label(s.label.clone()).legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                    first = false;
                }
                // Markers where points are few enough to tell apart (a dense trace is a line).
                if s.points.len() <= 200 {
                    chart
                        .draw_series(run.into_iter().map(|p| Circle::new(p, 3, colour.filled())))?;
                }
            }
        }
        // Each series' least point, if it is marked: its note joins the marker's label.
        let least = |s: &Series| {
            s.points
                .iter()
                .enumerate()
                .filter_map(|(i, &(x, y))| Some((i, x, y?)))
                .min_by(|a, b| self.mark.pick(a.2, b.2))
                .filter(|_| self.mark != super::Mark::None)
        };
        // Each point's note, just above it (the best d at each L), or just below where that
        // would touch a note already placed; left out where neither fits (a flat stretch whose
        // d changes at every L would stack them).
        let mut notes: Vec<(i32, i32, i32, i32)> = Vec::new();
        for s in &self.series {
            let marked = least(s).map(|m| m.0);
            for (i, (&(x, y), note)) in s.points.iter().zip(&s.notes).enumerate() {
                let (Some(y), false) = (y, note.is_empty()) else {
                    continue;
                };
                if marked == Some(i) {
                    continue;
                }
                let font: TextStyle = (FONT, 11).into_font().into();
                let (w, h) = chart
                    .plotting_area()
                    .estimate_text_size(note, &font)
                    .map_or((8 * note.len() as i32, 11), |(w, h)| (w as i32, h as i32));
                let (px, py) = chart.backend_coord(&(fx(x), y));
                let above = (px - w / 2, py - 6 - h, px + w / 2, py - 6);
                let below = (px - w / 2, py + 6, px + w / 2, py + 6 + h);
                let clear = |b: &(i32, i32, i32, i32)| {
                    notes
                        .iter()
                        .all(|n| b.2 + 3 < n.0 || b.0 > n.2 + 3 || b.3 + 1 < n.1 || b.1 > n.3 + 1)
                };
                let Some((place, dy, v)) = [
                    (above, -6, plotters::style::text_anchor::VPos::Bottom),
                    (below, 6, plotters::style::text_anchor::VPos::Top),
                ]
                .into_iter()
                .find(|(b, _, _)| clear(b)) else {
                    continue;
                };
                notes.push(place);
                occupied.extend(
                    (place.0..=place.2)
                        .step_by(3)
                        .flat_map(|x| (place.1..=place.3).step_by(3).map(move |y| (x, y))),
                );
                let style =
                    font.color(&RGBColor(60, 60, 60))
                        .pos(plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            v,
                        ));
                chart.draw_series(std::iter::once(
                    EmptyElement::at((fx(x), y)) + Text::new(note.clone(), (0, dy), style),
                ))?;
            }
        }
        // Points without a result (invalid or failed) are marked just above the bottom edge,
        // clear of the tick labels.
        let missing: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(|p| p.1.is_none()).map(|p| fx(p.0)))
            .collect();
        if !missing.is_empty() {
            let grey = RGBColor(120, 120, 120);
            let base = y0 - pad;
            chart
                .draw_series(missing.iter().map(|&x| {
                    EmptyElement::at((x, base)) + Cross::new((0, -12), 5, grey.stroke_width(2))
                }))?
                .label("no result (invalid or failed)")
                .legend(move |(x, y)| Cross::new((x + 10, y), 5, grey.stroke_width(2)));
        }
        if self.mark != super::Mark::None {
            // Each series' least value, in its colour (Figure 13's rigid line is lower there).
            for (k, s) in self.series.iter().enumerate() {
                if let Some((i, x, y)) = least(s) {
                    let at = (fx(x), y);
                    let note = s.notes.get(i).filter(|n| !n.is_empty());
                    let label = match self.series.len() {
                        1 => format!(
                            "{} {} at {}={}",
                            self.mark.name(),
                            short(y),
                            self.x,
                            self.x_text(x)
                        ),
                        _ => format!(
                            "{} {} {} at {}={}",
                            s.label,
                            self.mark.name(),
                            short(y),
                            self.x,
                            self.x_text(x)
                        ),
                    };
                    let label = match note {
                        Some(n) => format!("{label}, {n}"),
                        None => label,
                    };
                    let label_box =
                        super::draw_marker(&mut chart, at, label, 14, series_color(k), &occupied)?;
                    occupied.extend(label_box);
                }
            }
        }
        let entries = self.series.len() + usize::from(!missing.is_empty());
        if entries > 1 {
            let font: TextStyle = (FONT, 14).into();
            let area = chart.plotting_area();
            let widest = self
                .series
                .iter()
                .map(|s| s.label.as_str())
                .chain((!missing.is_empty()).then_some("no result (invalid or failed)"))
                .filter_map(|l| area.estimate_text_size(l, &font).ok())
                .map(|(w, _)| w as i32)
                .max()
                .unwrap_or(100);
            let (xr, yr) = area.get_pixel_range();
            let corner = super::legend_corner(
                (widest + 50, 22 * entries as i32 + 10),
                (xr.start, xr.end),
                (yr.start, yr.end),
                &occupied,
            );
            chart
                .configure_series_labels()
                .position(corner)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(font)
                .draw()?;
        }
        Ok(())
    }
}
