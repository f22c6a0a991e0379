//! Which charts a sweep gets, from the shape of its grid: a line chart for one axis, a contour
//! chart (and lines, when an axis has few values) for two, small multiples for three or four.

use super::contour::{Cell, ContourFigure, ContourPanel, Grid};
use super::line::{LineFigure, Series};
use super::{ChartError, DrawResult, Figure, save};
use crate::evaluate::{GuidewayChoice, Status};
use crate::study::design::Kind;
use crate::study::store::comparison::Comparison;
use crate::study::store::sensitivity::Sensitivity;
use crate::study::store::{ResultsTable, chart_stem};
use crate::text::{short, titled};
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
fn cells_by_index(table: &ResultsTable, metric: &str) -> BTreeMap<u64, Cell> {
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
fn flat(table: &ResultsTable, idx: &[usize]) -> u64 {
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
}

/// A study around one design: the metric's histogram and empirical CDF with the summary's
/// percentiles, and, for a Sobol study, its indices.
fn one_design_figures(data: &ChartData) -> Vec<(String, SweepFigure)> {
    let (table, metric) = (data.table, data.metric.as_str());
    let plan = &table.plan;
    let readable = crate::response::metric(metric).map_or(metric, |m| m.title);
    let kind = plan.kind().get();
    let uncertain: Vec<&str> = kind.uncertain().iter().map(|(p, _)| p.name()).collect();
    let subtitle = format!(
        "{} {} of {}; fixed: {}",
        plan.runs_per_design(),
        kind.title(),
        uncertain.join(", "),
        plan.fixed_description()
    );
    let mut out = vec![(
        chart_stem(metric, None, "histogram"),
        SweepFigure::Histogram(super::HistogramFigure {
            title: format!("{}: {readable} over the samples", plan.name()),
            subtitle: subtitle.clone(),
            x_title: titled(metric),
            sorted: data.sorted.clone(),
            marks: data.percentiles.clone(),
        }),
    )];
    if let (Some(s), Kind::Sobol(_)) = (&data.sensitivity, plan.kind())
        && let Some(ix) = s.designs.first().and_then(|d| d.metrics.get(metric))
    {
        let nan = f64::NAN;
        let bars = ix
            .parameters
            .iter()
            .map(|p| {
                (
                    p.name.clone(),
                    (p.s1.unwrap_or(nan), p.s1_conf.unwrap_or(0.0)),
                    (p.st.unwrap_or(nan), p.st_conf.unwrap_or(0.0)),
                )
            })
            .collect();
        out.push((
            chart_stem(metric, None, "sobol"),
            SweepFigure::Indices(super::IndexFigure {
                title: format!("{}: what drives the {}", plan.name(), readable.to_lowercase()),
                subtitle: format!(
                    "Sobol indices, N = {} base samples ({} runs), 95 % bootstrap intervals; fixed: {}",
                    s.base_samples,
                    plan.runs_per_design(),
                    plan.fixed_description()
                ),
                bars,
            }),
        ));
    }
    out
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
            return Ok(one_design_figures(data));
        }
        let mut out = Vec::new();
        for (stat, values) in &data.statistics {
            let cells = values
                .iter()
                .map(|(&d, v)| (d, v.map_or(Cell::Invalid, Cell::Value)))
                .collect();
            out.extend(grid_figures(data, cells, Some(stat)));
        }
        return Ok(out);
    }
    // A list's points need not form a grid: no chart over them.
    if !over_grid {
        return Ok(Vec::new());
    }
    let cells = cells_by_index(table, metric);
    Ok(grid_figures(data, cells, None))
}

/// The charts of one value per grid point (`cells`, by grid index): the metric itself, or a
/// sampling study's `stat` of it.
fn grid_figures(
    data: &ChartData,
    cells: BTreeMap<u64, Cell>,
    stat: Option<&str>,
) -> Vec<(String, SweepFigure)> {
    let (table, metric) = (data.table, data.metric.as_str());
    let plan = &table.plan;
    // Axes with a single value are fixed parameters as far as the chart's shape goes. A
    // categorical axis (motors) comes first, so that it is drawn as lines or panels, never as
    // a contour's coordinate.
    let all = plan.axes();
    let mut varying: Vec<usize> = (0..all.len())
        .filter(|&k| all[k].values.len() >= 2)
        .collect();
    varying.sort_by_key(|&k| !all[k].is_categorical());
    let index_of = |idx: &[usize]| {
        let mut full = vec![0; all.len()];
        for (&k, &i) in varying.iter().zip(idx) {
            full[k] = i;
        }
        flat(table, &full)
    };
    let cell_in = |map: &BTreeMap<u64, Cell>, idx: &[usize]| {
        map.get(&index_of(idx)).copied().unwrap_or(Cell::Failed)
    };
    let cell = |idx: &[usize]| cell_in(&cells, idx);
    let readable = crate::response::metric(metric).map_or(metric, |m| m.title);
    let title = match stat {
        None => format!("{}: {readable}", plan.name()),
        Some(s) => format!("{}: {s} of {readable} over the samples", plan.name()),
    };
    // A statistic's charts are saved beside the metric's own names: max_pitch_rate-p99-contour.
    let stem = |what: &str| chart_stem(metric, stat, what);
    let single: Vec<String> = all
        .iter()
        .filter(|a| a.values.len() == 1)
        .map(|a| {
            format!(
                "{}={}",
                a.name,
                plan.axis_value_text(&plan.shown_axis(a), 0)
            )
        })
        .collect();
    let subtitle = format!(
        "fixed: {}",
        single
            .into_iter()
            .chain([plan.fixed_description()])
            .collect::<Vec<_>>()
            .join(" ")
    );
    let axes: Vec<crate::study::Axis> = varying.iter().map(|&k| plan.shown_axis(&all[k])).collect();
    let grid_of = |ax: &crate::study::Axis, ay: &crate::study::Axis, cells| Grid {
        x: (ax.name.clone(), ax.values.clone()),
        y: (ay.name.clone(), ay.values.clone()),
        titles: [plan.factor_title(&ax.name), plan.factor_title(&ay.name)],
        cells,
    };
    let mut files = Vec::new();
    match axes.len() {
        0 => {}
        1 => {
            let a = &axes[0];
            let mut series = vec![Series {
                label: if plan.guideway() == GuidewayChoice::Both {
                    "elastic".into()
                } else {
                    metric.to_string()
                },
                points: (0..a.values.len())
                    .map(|i| (a.values[i], value(cell(&[i]))))
                    .collect(),
            }];
            if plan.guideway() == GuidewayChoice::Both
                && metric == "max_pitch_rate"
                && stat.is_none()
            {
                let rigid = cells_by_index(table, RIGID_RATE);
                series.push(Series {
                    label: "rigid".into(),
                    points: (0..a.values.len())
                        .map(|i| (a.values[i], value(cell_in(&rigid, &[i]))))
                        .collect(),
                });
            }
            let fig = LineFigure {
                title,
                subtitle,
                x: a.name.clone(),
                x_title: plan.factor_title(&a.name),
                x_labels: a.labels.clone(),
                y: metric.to_string(),
                series,
                mark_minimum: true,
            };
            files.push((stem(&format!("vs-{}", a.name)), SweepFigure::Line(fig)));
        }
        2 => {
            let (ax, ay) = (&axes[0], &axes[1]);
            let categorical = ax.is_categorical() || ay.is_categorical();
            if !categorical {
                let cells = (0..ax.values.len())
                    .flat_map(|i| (0..ay.values.len()).map(move |j| (i, j)))
                    .map(|(i, j)| cell(&[i, j]))
                    .collect();
                let grid = grid_of(ax, ay, cells);
                // A study's p99 marks where the deterministic design (the central values, from
                // nominal.csv) would put the optimum, beside the robust one (the minimum).
                let marks = match stat {
                    Some("p99") => data
                        .nominal_best
                        .zip(plan.grid())
                        .map(|((d, v), g)| {
                            let idx = g.indices(d);
                            let (x, y) = (
                                ax.values[idx[varying[0]]],
                                ay.values[idx[varying[1]]],
                            );
                            let p99 = value(cell(&[idx[varying[0]], idx[varying[1]]]))
                                .map_or("-".into(), short);
                            let label = format!(
                                "deterministic optimum at {}={}, {}={}: {} without tolerances, p99 {p99}",
                                ax.name,
                                short(x),
                                ay.name,
                                short(y),
                                short(v),
                            );
                            vec![((x, y), label)]
                        })
                        .unwrap_or_default(),
                    _ => Vec::new(),
                };
                let fig = ContourFigure {
                    title: title.clone(),
                    subtitle: subtitle.clone(),
                    metric: metric.to_string(),
                    panels: vec![ContourPanel {
                        title: String::new(),
                        grid,
                        marks,
                    }],
                    columns: 1,
                    mark_minimum: true,
                    minimum_name: match stat {
                        Some("p99") => "robust optimum (least p99)".into(),
                        Some(s) => format!("least {s}"),
                        None => "min".into(),
                    },
                };
                files.push((stem("contour"), SweepFigure::Contour(fig)));
            }
            // One line per value of the axis with few values (the shorter, if both are), or
            // per category.
            let few = [0usize, 1]
                .into_iter()
                .filter(|&k| axes[k].values.len() <= MAX_LINES || axes[k].is_categorical())
                .min_by_key(|&k| (!axes[k].is_categorical(), axes[k].values.len()));
            if let Some(k) = few {
                let (fixed, along) = (&axes[k], &axes[1 - k]);
                let series = (0..fixed.values.len())
                    .map(|f| Series {
                        label: format!("{} = {}", fixed.name, plan.axis_value_text(fixed, f)),
                        points: (0..along.values.len())
                            .map(|i| {
                                let idx = if k == 0 { [f, i] } else { [i, f] };
                                (along.values[i], value(cell(&idx)))
                            })
                            .collect(),
                    })
                    .collect();
                let fig = LineFigure {
                    title,
                    subtitle,
                    x: along.name.clone(),
                    x_title: plan.factor_title(&along.name),
                    x_labels: along.labels.clone(),
                    y: metric.to_string(),
                    series,
                    mark_minimum: false,
                };
                files.push((stem("lines"), SweepFigure::Line(fig)));
            }
        }
        _ => {
            // Contours over the last two axes; one panel per combination of the others.
            let n = axes.len();
            let (ax, ay) = (&axes[n - 2], &axes[n - 1]);
            let extra = &axes[..n - 2];
            let combos: usize = extra.iter().map(|a| a.values.len()).product();
            let columns = extra.last().map_or(1, |a| a.values.len()).clamp(1, 6);
            let panels = (0..combos)
                .map(|c| {
                    let mut fixed = vec![0usize; extra.len()];
                    let mut rest = c;
                    for (k, a) in extra.iter().enumerate().rev() {
                        fixed[k] = rest % a.values.len();
                        rest /= a.values.len();
                    }
                    let title = extra
                        .iter()
                        .zip(&fixed)
                        .map(|(a, &i)| format!("{} = {}", a.name, plan.axis_value_text(a, i)))
                        .collect::<Vec<_>>()
                        .join(", ");
                    let cells = (0..ax.values.len())
                        .flat_map(|i| (0..ay.values.len()).map(move |j| (i, j)))
                        .map(|(i, j)| {
                            let mut idx = fixed.clone();
                            idx.extend([i, j]);
                            cell(&idx)
                        })
                        .collect();
                    ContourPanel {
                        title,
                        grid: grid_of(ax, ay, cells),
                        marks: Vec::new(),
                    }
                })
                .collect();
            let fig = ContourFigure {
                title,
                subtitle,
                metric: metric.to_string(),
                panels,
                columns,
                mark_minimum: true,
                minimum_name: "min".into(),
            };
            files.push((stem("panels"), SweepFigure::Contour(fig)));
        }
    }
    files
}

fn value(c: Cell) -> Option<f64> {
    if let Cell::Value(v) = c {
        Some(v)
    } else {
        None
    }
}

/// Draws a comparison of two sweeps over one two-axis grid as a contour of other / base − 1 in
/// percent, into `out` (`<metric>-difference`); returns the files written.
pub fn draw_comparison(
    base: &ResultsTable,
    cmp: &Comparison,
    out: &std::path::Path,
) -> Result<Vec<PathBuf>, ChartError> {
    let stem = out.join(chart_stem(&cmp.metric, None, "difference"));
    let varying: Vec<crate::study::Axis> = base
        .plan
        .axes()
        .iter()
        .filter(|a| a.values.len() >= 2)
        .map(|a| base.plan.shown_axis(a))
        .collect();
    match &varying[..] {
        // Over one axis, the difference as a line.
        [a] => {
            let fig = LineFigure {
                title: comparison_title(cmp),
                subtitle: comparison_subtitle(cmp),
                x: a.name.clone(),
                x_title: base.plan.factor_title(&a.name),
                x_labels: a.labels.clone(),
                y: "difference (%)".into(),
                series: vec![Series {
                    label: "other / base - 1".into(),
                    points: a
                        .values
                        .iter()
                        .zip(&cmp.gaps)
                        .map(|(&x, g)| (x, g.map(|g| 100.0 * g.relative)))
                        .collect(),
                }],
                mark_minimum: false,
            };
            Ok(save(&fig, &stem)?.to_vec())
        }
        [_, _] => {
            let fig = comparison_figure(base, cmp).map_err(|message| ChartError {
                path: out.to_path_buf(),
                message,
            })?;
            Ok(save(&fig, &stem)?.to_vec())
        }
        // No axis, or more than two: the numbers in comparison.json are the answer.
        _ => Ok(Vec::new()),
    }
}

fn comparison_title(cmp: &Comparison) -> String {
    format!(
        "{}: {} against {}",
        crate::response::metric(&cmp.metric).map_or(cmp.metric.as_str(), |m| m.title),
        cmp.other,
        cmp.base
    )
}

fn comparison_subtitle(cmp: &Comparison) -> String {
    format!(
        "other / base - 1: median |difference| {:.1} %, largest {:+.1} %",
        100.0 * cmp.median_abs_relative,
        100.0 * cmp.largest.map_or(f64::NAN, |g| g.relative),
    )
}

/// The contour of a comparison (see [`draw_comparison`]).
pub fn comparison_figure(base: &ResultsTable, cmp: &Comparison) -> Result<ContourFigure, String> {
    let varying: Vec<crate::study::Axis> = base
        .plan
        .axes()
        .iter()
        .filter(|a| a.values.len() >= 2)
        .map(|a| base.plan.shown_axis(a))
        .collect();
    let [ax, ay] = &varying[..] else {
        return Err("a difference chart needs a grid over exactly two axes".into());
    };
    let cells = cmp
        .gaps
        .iter()
        .map(|g| g.map_or(Cell::Failed, |g| Cell::Value(100.0 * g.relative)))
        .collect();
    Ok(ContourFigure {
        title: comparison_title(cmp),
        subtitle: comparison_subtitle(cmp),
        metric: "difference (%)".into(),
        panels: vec![ContourPanel {
            title: String::new(),
            marks: Vec::new(),
            grid: Grid {
                x: (ax.name.clone(), ax.values.clone()),
                y: (ay.name.clone(), ay.values.clone()),
                titles: [
                    base.plan.factor_title(&ax.name),
                    base.plan.factor_title(&ay.name),
                ],
                cells,
            },
        }],
        columns: 1,
        mark_minimum: false,
        minimum_name: "min".into(),
    })
}
