//! Which charts a results directory gets, from the shape of its design and the kind of its
//! study: a line chart for one axis, a contour chart (and lines, when an axis has few values)
//! for two, small multiples for three or four ([`grid`]); a sampling study's statistics over
//! its grid, or its distribution and Sobol indices around one design ([`sampled`]); and the
//! difference of two sweeps ([`compare`]). They draw the data the analysis layer gives them.

mod compare;
mod grid;
mod optimum;
mod sampled;

pub use compare::{comparison_figure, draw_comparison};
pub use optimum::best_d_per_l;

use super::contour::{Cell, ContourFigure};
use super::levels::Levels;
use super::line::LineFigure;
use super::{ChartError, DrawResult, Figure, save};
use crate::evaluate::Status;
use crate::response::{Sense, metric};
use crate::study::Axis;
use crate::study::plan::ChartSettings;
use crate::study::store::ResultsTable;
use crate::study::store::sensitivity::Sensitivity;
use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Everything the charts of one metric of a results directory are drawn from, read by the
/// analysis layer (`crate::study::analysis::chart_data`): the charts read no file.
#[derive(Debug, Clone)]
pub struct ChartData<'a> {
    /// The plan and, for a study ranked by its rows or around one design, its rows.
    pub table: &'a ResultsTable,
    /// The metric charted.
    pub metric: String,
    /// A study over a design grid ranked by statistics: each charted statistic per design.
    pub statistics: Vec<(&'static str, BTreeMap<u64, Option<f64>>)>,
    /// Its deterministic optimum (the least metric at the base values): design and value.
    pub nominal_best: Option<(u64, f64)>,
    /// A Sobol study's indices.
    pub sensitivity: Option<Sensitivity>,
    /// The ok rows' values of the metric, ascending (one design's distribution).
    pub sorted: Vec<f64>,
    /// Its percentiles, by name.
    pub percentiles: Vec<(String, f64)>,
    /// A sampling study over a design grid: per design, the fraction of its ok runs in which a
    /// shoe pulls off the rail.
    pub pull_off: BTreeMap<u64, Option<f64>>,
    /// The levels asked for: the spec's, or the command's.
    pub chart: ChartSettings,
}

/// The pull-off fraction above which a design's region of a robust chart is hatched, and
/// below which a design counts as keeping its shoes on the rail: 1 % of launches.
pub const PULL_OFF_LIMIT: f64 = 0.01;

/// The levels a chart of `data` is drawn with: those asked for, or chosen from the data
/// (denser towards the better end of the metric).
pub fn levels_of(data: &ChartData) -> Levels {
    let higher = metric(&data.metric).is_some_and(|m| m.sense == Sense::Higher);
    let chart = &data.chart;
    match chart.range {
        _ if !chart.levels.is_empty() => Levels::Given(chart.levels.clone()),
        Some([lo, hi]) => Levels::Range {
            lo,
            hi,
            higher,
            near: chart.dense_near.clone(),
        },
        None => Levels::Auto { higher },
    }
}

/// Whether a chart lays `axis` out logarithmically: the spec's word, else where its values
/// (all positive) span more than a decade.
pub fn log_axis(axis: &Axis) -> bool {
    use crate::study::design::AxisScale;
    let (lo, hi) = axis.range();
    match axis.scale {
        Some(AxisScale::Log) => lo > 0.0,
        Some(AxisScale::Linear) => false,
        None => !axis.is_categorical() && super::levels::spans_decades(lo, hi),
    }
}

/// At most this many values on an axis for it to get one line per value.
pub const MAX_LINES: usize = 6;

/// The columns the charts of `metric` read: the metric, and the rigid guideway's rate that
/// Figure 13's chart draws beside the elastic one.
pub fn chart_columns(metric: &str) -> [&str; 2] {
    [metric, RIGID_RATE]
}

/// The rigid-guideway comparison a one-axis chart of the objective draws beside it.
const RIGID_RATE: &str = "rigid_max_pitch_rate";

/// The metric columns a chart can show for this table.
pub fn metric_columns(table: &ResultsTable) -> Vec<String> {
    table
        .columns
        .iter()
        .filter(|c| c.as_str() != "steps")
        .cloned()
        .collect()
}

/// Checks that `metric` is a column of the table.
pub fn check_metric(table: &ResultsTable, metric: &str) -> Result<(), ChartError> {
    if metric_columns(table).iter().any(|c| c == metric) {
        Ok(())
    } else {
        Err(ChartError {
            path: table.dir.join("results.csv"),
            message: format!(
                "no metric `{metric}`; valid: {}",
                metric_columns(table).join(", ")
            ),
        })
    }
}

/// The cell of every grid index, by index (missing rows are not yet run: drawn as failed).
pub(super) fn cells_by_index(table: &ResultsTable, metric: &str) -> BTreeMap<u64, Cell> {
    table
        .rows
        .iter()
        .map(|r| {
            let cell = match (r.status, table.value(r, metric)) {
                (Status::Ok, Some(v)) => Cell::Value(v),
                (Status::Invalid, _) => Cell::Invalid,
                _ => Cell::Failed,
            };
            (r.index, cell)
        })
        .collect()
}

/// Grid index of axis indices `idx` (first axis slowest).
pub(super) fn flat(table: &ResultsTable, idx: &[usize]) -> u64 {
    idx.iter()
        .zip(table.plan.axes())
        .fold(0u64, |acc, (&i, a)| acc * a.values.len() as u64 + i as u64)
}

/// Draws every chart of `data` into `out`; returns the files written.
pub fn draw_into(data: &ChartData, out: &std::path::Path) -> Result<Vec<PathBuf>, ChartError> {
    let mut files = Vec::new();
    for (stem, fig) in sweep_figures(data)? {
        files.extend(save(&fig, &out.join(stem))?);
    }
    Ok(files)
}

/// A chart of a sweep: a line chart or a contour; a sampling study's histogram, or its Sobol
/// indices.
#[derive(Debug, Clone)]
pub enum SweepFigure {
    /// A metric against one axis, or one line per value of a short axis.
    Line(LineFigure),
    /// A contour over two axes, or panels of them.
    Contour(ContourFigure),
    /// A metric's distribution over one design's samples.
    Histogram(super::HistogramFigure),
    /// The Sobol indices of a metric.
    Indices(super::IndexFigure),
}

impl Figure for SweepFigure {
    fn size(&self) -> (u32, u32) {
        match self {
            SweepFigure::Line(f) => f.size(),
            SweepFigure::Contour(f) => f.size(),
            SweepFigure::Histogram(f) => f.size(),
            SweepFigure::Indices(f) => f.size(),
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        match self {
            SweepFigure::Line(f) => f.draw(root),
            SweepFigure::Contour(f) => f.draw(root),
            SweepFigure::Histogram(f) => f.draw(root),
            SweepFigure::Indices(f) => f.draw(root),
        }
    }

    fn draw_readout<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        cells: &mut Vec<super::readout::ReadoutCell>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        match self {
            SweepFigure::Contour(f) => f.draw_readout(root, cells),
            other => other.draw(root),
        }
    }
}

/// Every chart of the data's metric, each with the file stem it is saved under.
pub fn sweep_figures(data: &ChartData) -> Result<Vec<(String, SweepFigure)>, ChartError> {
    let table = data.table;
    let metric = data.metric.as_str();
    check_metric(table, metric)?;
    let plan = &table.plan;
    let over_grid = plan.axes().iter().any(|a| a.values.len() >= 2);
    // A study of several runs per design: around one design its distribution; over a grid the
    // charted statistics of the summary (rows are samples, not grid points).
    if plan.kind().is_sampled() {
        if plan.designs() == 1 {
            return Ok(sampled::one_design(data));
        }
        return Ok(sampled::over_grid(data));
    }
    // A list's points need not form a grid: no chart over them.
    if !over_grid {
        return Ok(Vec::new());
    }
    let cells = cells_by_index(table, metric);
    Ok(grid::figures(
        data,
        &cells,
        None,
        levels_of(data),
        &grid::Extras::default(),
    ))
}

fn value(c: Cell) -> Option<f64> {
    if let Cell::Value(v) = c {
        Some(v)
    } else {
        None
    }
}
