//! Time histories of one launch (the paper's Figures 9–12): elastic and rigid overlaid, with
//! the instants the shoes leave the rail marked.

use super::{DrawResult, FONT, Figure, series_color};
use crate::model::Sample;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Time histories of the elastic and the rigid guideway.
#[derive(Debug, Clone)]
pub struct HistoryFigure {
    /// Title.
    pub title: String,
    /// Elastic-guideway samples.
    pub elastic: Vec<Sample>,
    /// Rigid-guideway samples.
    pub rigid: Vec<Sample>,
    /// t_F and t_R, s.
    pub t_front_off: f64,
    /// t_R, s.
    pub t_rear_off: f64,
    /// The yaw plane's samples beside `elastic` and `rigid`, one for one, when it ran (else
    /// empty): then the figure adds the yaw rate and the total angular rate.
    pub yaw: [Vec<Sample>; 2],
}

/// A panel's value from a pitch sample and the yaw sample beside it, if any.
type Pick = fn(&Sample, Option<&Sample>) -> Option<f64>;

const PANELS: [(&str, &str, Pick); 8] = [
    ("CG displacement ȳ", "m", |s, _| Some(s.cg)),
    ("CG velocity dȳ/dt", "m/s", |s, _| Some(s.cg_rate)),
    ("pitch angle θ", "rad", |s, _| Some(s.pitch)),
    ("pitch rate dθ/dt", "rad/s", |s, _| Some(s.pitch_rate)),
    ("rear contact force R (R* after t_F)", "N", |s, _| {
        Some(s.rear_force)
    }),
    ("front contact force F", "N", |s, _| s.front_force),
    ("yaw rate dψ/dt", "rad/s", |_, y| y.map(|y| y.pitch_rate)),
    ("total angular rate ω", "rad/s", |s, y| {
        y.map(|y| crate::response::total_rate(s.pitch_rate, y.pitch_rate))
    }),
];

impl HistoryFigure {
    /// The panels it draws: the yaw panels only when the yaw plane ran.
    fn panels(&self) -> &'static [(&'static str, &'static str, Pick)] {
        if self.yaw.iter().all(|y| y.is_empty()) {
            &PANELS[..6]
        } else {
            &PANELS
        }
    }
}

impl Figure for HistoryFigure {
    fn size(&self) -> (u32, u32) {
        (1300, 1000 + 300 * (self.panels().len() as u32 - 6) / 2)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let body = super::draw_header(root, &self.title, "")?;
        let t1 = self
            .elastic
            .last()
            .map_or(self.t_rear_off, |s| s.t)
            .max(self.rigid.last().map_or(0.0, |s| s.t));
        let panels = self.panels();
        let runs = [(&self.elastic, &self.yaw[0]), (&self.rigid, &self.yaw[1])];
        // Each run's (pitch sample, its yaw sample) pairs.
        let pairs = |k: usize| {
            let (s, y) = runs[k];
            s.iter().enumerate().map(move |(i, s)| (s, y.get(i)))
        };
        let grid = body.split_evenly((panels.len() / 2, 2));
        for (area, &(name, unit, pick)) in grid.iter().zip(panels) {
            let values = || pairs(0).chain(pairs(1)).filter_map(|(s, y)| pick(s, y));
            let (lo, hi) = values().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            if !lo.is_finite() {
                continue;
            }
            let pad = ((hi - lo) * 0.08).max(hi.abs().max(1e-9) * 1e-3);
            let mut chart = ChartBuilder::on(area)
                .caption(name, (FONT, 16))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(75)
                .build_cartesian_2d(0.0..t1, (lo - pad)..(hi + pad))?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .y_desc(unit)
                .label_style((FONT, 12))
                .x_label_formatter(&|v| crate::text::short(*v))
                .y_label_formatter(&|v| crate::text::short(*v))
                .light_line_style(RGBColor(240, 240, 240))
                .max_light_lines(2)
                .draw()?;
            let mut occupied = Vec::new();
            for (k, label) in ["elastic", "rigid"].into_iter().enumerate() {
                let colour = series_color(k);
                // About 1500 points a line: finer than the pixels, and a small SVG.
                let len = runs[k].0.len();
                let stride = len.div_ceil(1500).max(1);
                let last = len.saturating_sub(1);
                let pts: Vec<(f64, f64)> = pairs(k)
                    .enumerate()
                    .filter(|(i, _)| i % stride == 0 || *i == last)
                    .filter_map(|(_, (s, y))| Some((s.t, pick(s, y)?)))
                    .collect();
                occupied.extend(super::trace(&chart, &pts));
                chart
                    .draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                    .label(label)
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
            let font: TextStyle = (FONT, 12).into();
            let (xr, yr) = chart.plotting_area().get_pixel_range();
            for (t, label) in [(self.t_front_off, "t_F"), (self.t_rear_off, "t_R")] {
                occupied.extend(super::trace(&chart, &[(t, lo - pad), (t, hi + pad)]));
                chart.draw_series(std::iter::once(PathElement::new(
                    [(t, lo - pad), (t, hi + pad)],
                    BLACK.mix(0.5),
                )))?;
                // Right of its line where there is room, else left of it (t_R ends the axis).
                let width = chart
                    .plotting_area()
                    .estimate_text_size(label, &font)
                    .map_or(20, |(w, _)| w as i32);
                let px = chart.backend_coord(&(t, hi + pad)).0;
                let dx = if px + 3 + width < xr.end {
                    3
                } else {
                    -3 - width
                };
                let py = chart.backend_coord(&(t, hi + pad)).1;
                for k in (0..=width).step_by(3) {
                    occupied.extend((0..=15).step_by(3).map(|j| (px + dx + k, py + j)));
                }
                chart.draw_series(std::iter::once(
                    EmptyElement::at((t, hi + pad)) + Text::new(label, (dx, 2), font.clone()),
                ))?;
            }
            let corner =
                super::legend_corner((100, 50), (xr.start, xr.end), (yr.start, yr.end), &occupied);
            chart
                .configure_series_labels()
                .position(corner)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font((FONT, 12))
                .draw()?;
        }
        Ok(())
    }
}
