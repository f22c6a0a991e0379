//! The charts of one value per design point of a grid (a metric, or a sampling study's
//! statistic of it): a line chart over one axis, a contour over two (and lines, when one of
//! them has few values or names categories), panels of contours over three or four.

use super::{ChartData, MAX_LINES, RIGID_RATE, SweepFigure, cells_by_index, flat, log_axis, value};
use crate::chart::Mark;
use crate::chart::contour::{Cell, ContourFigure, ContourPanel, Grid};
use crate::chart::levels::Levels;
use crate::chart::line::{LineFigure, Series};
use crate::evaluate::GuidewayChoice;
use crate::study::Axis;
use crate::study::store::chart_stem;
use std::collections::BTreeMap;

/// What a chart of a study's statistic shows besides its values.
#[derive(Debug, Clone, Default)]
pub struct Extras {
    /// Design points to mark, with their labels (drawn in the order given).
    pub marks: Vec<(u64, String)>,
    /// Design points whose region is hatched, and what the hatching says.
    pub hatched: BTreeMap<u64, bool>,
    pub hatch_label: String,
    /// What the minimum's label calls it ("min", "robust optimum (least p99)").
    pub minimum_name: String,
}

/// The charts of one value per grid point (`cells`, by grid index): the metric itself, or a
/// sampling study's `stat` of it, drawn with `levels` and `extras`.
pub fn figures(
    data: &ChartData,
    cells: &BTreeMap<u64, Cell>,
    stat: Option<&str>,
    levels: Levels,
    extras: &Extras,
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
    let cell = |idx: &[usize]| cell_in(cells, idx);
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
    let axes: Vec<Axis> = varying.iter().map(|&k| plan.shown_axis(&all[k])).collect();
    let logs: Vec<bool> = varying.iter().map(|&k| log_axis(&all[k])).collect();
    let grid_of = |k: [usize; 2], cells| Grid {
        x: (axes[k[0]].name.clone(), axes[k[0]].values.clone()),
        y: (axes[k[1]].name.clone(), axes[k[1]].values.clone()),
        titles: [
            plan.factor_title(&axes[k[0]].name),
            plan.factor_title(&axes[k[1]].name),
        ],
        cells,
        log: [logs[k[0]], logs[k[1]]],
    };
    // The marker names the best value: the least of a rate, the greatest of a force margin.
    let mark = Mark::best_of(metric);
    let minimum_name = if extras.minimum_name.is_empty() {
        mark.name().to_string()
    } else {
        extras.minimum_name.clone()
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
                notes: Vec::new(),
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
                    notes: Vec::new(),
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
                mark,
                x_log: logs[0],
            };
            files.push((stem(&format!("vs-{}", a.name)), SweepFigure::Line(fig)));
        }
        2 => {
            let (ax, ay) = (&axes[0], &axes[1]);
            let categorical = ax.is_categorical() || ay.is_categorical();
            let (nx, ny) = (ax.values.len(), ay.values.len());
            let pairs = || (0..nx).flat_map(move |i| (0..ny).map(move |j| (i, j)));
            if !categorical {
                let cells = pairs().map(|(i, j)| cell(&[i, j])).collect();
                // A design's point on the chart, from its grid index.
                let point = |d: u64| {
                    let idx = plan.grid()?.indices(d);
                    Some((ax.values[idx[varying[0]]], ay.values[idx[varying[1]]]))
                };
                let marks = extras
                    .marks
                    .iter()
                    .filter_map(|(d, label)| Some((point(*d)?, label.clone())))
                    .collect();
                let hatched = pairs()
                    .map(|(i, j)| {
                        extras
                            .hatched
                            .get(&index_of(&[i, j]))
                            .copied()
                            .unwrap_or(false)
                    })
                    .collect();
                let fig = ContourFigure {
                    title: title.clone(),
                    subtitle: subtitle.clone(),
                    metric: metric.to_string(),
                    panels: vec![ContourPanel {
                        title: String::new(),
                        grid: grid_of([0, 1], cells),
                        marks,
                        hatched,
                        hatch_label: extras.hatch_label.clone(),
                    }],
                    columns: 1,
                    mark,
                    minimum_name: minimum_name.clone(),
                    levels: levels.clone(),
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
                let series: Vec<Series> = (0..fixed.values.len())
                    .map(|f| Series {
                        label: format!("{} = {}", fixed.name, plan.axis_value_text(fixed, f)),
                        points: (0..along.values.len())
                            .map(|i| {
                                let idx = if k == 0 { [f, i] } else { [i, f] };
                                (along.values[i], value(cell(&idx)))
                            })
                            .collect(),
                        notes: Vec::new(),
                    })
                    .collect();
                let fig = LineFigure {
                    title,
                    subtitle,
                    x: along.name.clone(),
                    x_title: plan.factor_title(&along.name),
                    x_labels: along.labels.clone(),
                    y: metric.to_string(),
                    // Each line's least value, where there are few enough lines to label.
                    mark: if series.len() <= 3 { mark } else { Mark::None },
                    series,
                    x_log: logs[1 - k],
                };
                files.push((stem("lines"), SweepFigure::Line(fig)));
            }
        }
        _ => {
            // Contours over the last two axes; one panel per combination of the others, all on
            // one colour scale.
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
                    ContourPanel::of(title, grid_of([n - 2, n - 1], cells))
                })
                .collect();
            let fig = ContourFigure {
                title,
                subtitle,
                metric: metric.to_string(),
                panels,
                columns,
                mark,
                minimum_name,
                levels,
            };
            files.push((stem("panels"), SweepFigure::Contour(fig)));
        }
    }
    files
}
