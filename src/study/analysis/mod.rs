//! What follows from a study's rows once they have run: the analyses its kind names — the
//! dispersion [`summary`], the Sobol indices ([`sensitivity`]), the deterministic twin
//! ([`nominal`]) — the comparison of two sweeps ([`compare`]), and the data every chart is drawn
//! from ([`chart_data`]). [`finish`] is the one place a finished run (a sweep, a merge, the main
//! job) turns into its analyses and charts.

pub mod compare;
pub mod nominal;
pub mod sensitivity;
pub mod summary;

/// The statistics a study of several runs per design is charted by, over its design grid.
pub const CHARTED_STATISTICS: [&str; 2] = ["p99", "p50"];

use crate::chart::ChartError;
pub use crate::chart::figures::ChartData;
use crate::evaluate::Evaluator;
use crate::study::design::{Analysis, Ranking};
use crate::study::store::{ResultsTable, TableError};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a finished run's analyses or charts could not be made.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// A results file could not be read or written.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A chart could not be drawn.
    #[error(transparent)]
    Chart(#[from] ChartError),
}

/// Reads what the charts of `metric` need beside `table`: the study's charted statistics
/// over its design grid, its deterministic optimum, a Sobol study's indices, and the
/// percentiles of one design's distribution.
pub fn chart_data<'a>(table: &'a ResultsTable, metric: &str) -> Result<ChartData<'a>, TableError> {
    chart_data_with(table, metric, table.plan.chart().clone())
}

/// [`chart_data`] with the levels `chart` asks for instead of the spec's.
pub fn chart_data_with<'a>(
    table: &'a ResultsTable,
    metric: &str,
    chart: crate::study::plan::ChartSettings,
) -> Result<ChartData<'a>, TableError> {
    let plan = &table.plan;
    let dir = &table.dir;
    let over_grid = plan.axes().iter().any(|a| a.values.len() >= 2);
    let ranked = plan.kind().get().ranking() == Ranking::Statistics;
    let mut statistics = Vec::new();
    let mut nominal_best = None;
    let mut pull_off = std::collections::BTreeMap::new();
    if ranked && over_grid && plan.has(Analysis::Summary) {
        pull_off = crate::study::store::summary::read_statistic(
            dir,
            plan.designs(),
            metric,
            "pull_off_fraction",
        )?;
        for stat in CHARTED_STATISTICS {
            let v =
                crate::study::store::summary::read_statistic(dir, plan.designs(), metric, stat)?;
            statistics.push((stat, v));
        }
        if plan.has(Analysis::Nominal) {
            nominal_best = crate::study::store::nominal::best(dir, plan.designs(), metric)?;
        }
    }
    let sensitivity = if plan.has(Analysis::Sensitivity) && plan.designs() == 1 {
        Some(crate::study::store::sensitivity::read(dir)?)
    } else {
        None
    };
    // One design's distribution: its sorted values and the summary's percentiles of them.
    let mut sorted: Vec<f64> = table
        .rows
        .iter()
        .filter(|r| r.status == crate::evaluate::Status::Ok)
        .filter_map(|r| table.value(r, metric))
        .collect();
    sorted.sort_by(f64::total_cmp);
    let percentiles = crate::study::store::summary::PERCENTILES
        .iter()
        .map(|(name, q)| (name.to_string(), summary::percentile(&sorted, *q)))
        .filter(|(_, v)| v.is_finite())
        .collect();
    Ok(ChartData {
        table,
        metric: metric.to_string(),
        statistics,
        nominal_best,
        sensitivity,
        sorted,
        percentiles,
        pull_off,
        chart,
    })
}

/// What [`finish`] wrote.
#[derive(Debug, Clone, Default)]
pub struct Finished {
    /// The analyses' files, each with what it is ("summary", "sensitivity", "nominal designs").
    pub analyses: Vec<(&'static str, PathBuf)>,
    /// The charts.
    pub charts: Vec<PathBuf>,
}

/// Turns the finished rows in DIR into the analyses the study's kind names (through `eval`,
/// for the deterministic twin) and the charts of `metric` — and, where plane t ran at some
/// point (a nonzero max_yaw_rate), of the total and the yaw rate too.
pub fn finish<E: Evaluator + Sync>(
    dir: &Path,
    metric: &str,
    eval: &E,
) -> Result<Finished, AnalysisError> {
    let (plan, _) = ResultsTable::header(dir)?;
    let mut out = Finished::default();
    for analysis in plan.kind().get().analyses() {
        match analysis {
            Analysis::Summary => out.analyses.push(("summary", summary::write_summary(dir)?)),
            Analysis::Sensitivity => {
                if let Some(p) = sensitivity::write_sensitivity(dir)? {
                    out.analyses.push(("sensitivity", p));
                }
            }
            Analysis::Nominal => {
                if let Some(p) = nominal::write_nominal(dir, &plan, eval)? {
                    out.analyses.push(("nominal designs", p));
                }
            }
        }
    }
    // The objective's chart is read while the rows are scanned for the other charted metrics;
    // each metric's charts are drawn beside the others'.
    let columns = crate::chart::figures::chart_columns(metric);
    let (metrics, table) = rayon::join(
        || charted(dir, metric),
        || ResultsTable::for_charts(dir, &columns),
    );
    let table = table?;
    let drawn = metrics?
        .into_par_iter()
        .map(|m| match m == metric {
            true => draw_table(&table, m, dir, None),
            false => draw(dir, m, dir),
        })
        .collect::<Result<Vec<_>, _>>()?;
    out.charts = drawn.into_iter().flatten().collect();
    Ok(out)
}

/// The metrics a finished study in DIR is charted by: `metric`, and the total and yaw rates
/// when plane t ran at some point of it. A rate that is rounding noise everywhere
/// (the pitch rate of a rail turned on its side, about 1e-18 rad/s) is left out: its chart
/// would be a field of one colour scaled to nothing.
pub fn charted<'a>(dir: &Path, metric: &'a str) -> Result<Vec<&'a str>, TableError> {
    let yaw = "max_yaw_rate";
    let (_, columns) = ResultsTable::header(dir)?;
    let candidates = |lateral: bool| {
        let mut out = vec![metric];
        out.extend(
            crate::response::charted(lateral)
                .into_iter()
                .filter(|m| *m != metric && columns.iter().any(|c| c == m)),
        );
        out
    };
    let mut wanted = candidates(true);
    if wanted.len() == 1 {
        return Ok(wanted);
    }
    // One pass over the rows, a block at a time (a study of 10⁶ rows holds 4 096): whether
    // plane t ran anywhere, and each candidate's largest magnitude.
    wanted.push(yaw);
    let (mut lateral, mut peaks) = (false, vec![0.0_f64; wanted.len()]);
    ResultsTable::for_each_block(dir, &wanted, &mut |t| {
        for r in &t.rows {
            lateral |= t.value(r, yaw).is_some_and(|v| v != 0.0);
            for (p, m) in peaks.iter_mut().zip(&wanted) {
                *p = t.value(r, m).map_or(*p, |v| p.max(v.abs()));
            }
        }
        Ok(())
    })?;
    let mut out = candidates(lateral);
    if out.len() == 1 {
        return Ok(out);
    }
    let peak = |m: &str| {
        wanted
            .iter()
            .position(|w| *w == m)
            .map_or(0.0, |k| peaks[k])
    };
    let largest = out.iter().map(|m| peak(m)).fold(0.0_f64, f64::max);
    if largest > 0.0 {
        out.retain(|m| peak(m) > NEGLIGIBLE * largest);
    } else {
        out.truncate(1);
    }
    Ok(out)
}

/// A companion metric whose peak is below this fraction of the largest charted one is noise.
const NEGLIGIBLE: f64 = 1e-9;

/// Draws the charts of `metric` of the results in DIR into `out`; returns the files written.
pub fn draw(dir: &Path, metric: &str, out: &Path) -> Result<Vec<PathBuf>, AnalysisError> {
    draw_with(dir, metric, out, None)
}

/// [`draw`], with the levels `chart` asks for (None: the spec's).
pub fn draw_with(
    dir: &Path,
    metric: &str,
    out: &Path,
    chart: Option<crate::study::plan::ChartSettings>,
) -> Result<Vec<PathBuf>, AnalysisError> {
    let columns = crate::chart::figures::chart_columns(metric);
    let table = ResultsTable::for_charts(dir, &columns)?;
    draw_table(&table, metric, out, chart)
}

/// [`draw_with`] from a table already read (with at least [`chart_columns`] of `metric`).
///
/// [`chart_columns`]: crate::chart::figures::chart_columns
fn draw_table(
    table: &ResultsTable,
    metric: &str,
    out: &Path,
    chart: Option<crate::study::plan::ChartSettings>,
) -> Result<Vec<PathBuf>, AnalysisError> {
    let dir = &table.dir;
    let chart = chart.unwrap_or_else(|| table.plan.chart().clone());
    chart.check().map_err(|e| TableError::Read {
        path: dir.to_path_buf(),
        message: format!("--levels: {}", e.message),
    })?;
    let data = chart_data_with(table, metric, chart)?;
    Ok(crate::chart::figures::draw_into(&data, out)?)
}
