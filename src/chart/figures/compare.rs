//! The difference of two sweeps over one grid: the other's metric relative to the base's, in
//! per cent, on a diverging scale centred on zero (blue where the other is lower, red where it
//! is higher) with the zero line bold, one panel per category when a categorical axis (motors)
//! is beside the two; or as a line over one axis.

use super::{flat, log_axis};
use crate::chart::contour::{Cell, ContourFigure, ContourPanel, Grid};
use crate::chart::levels::Levels;
use crate::chart::line::{LineFigure, Series};
use crate::chart::{ChartError, save};
use crate::study::store::comparison::Comparison;
use crate::study::store::{ResultsTable, chart_stem};
use std::path::PathBuf;

/// What tells the two sweeps apart, in words: their conventions when they differ ("consistent
/// relative to paper"), else the base values that differ ("thrust direction body relative to
/// rail", "with rail self-weight sag relative to without"), else their names.
fn names(base: &ResultsTable, other: &ResultsTable, cmp: &Comparison) -> (String, String) {
    let (a, b) = (&other.plan, &base.plan);
    if a.conventions() != b.conventions() {
        return (a.conventions().to_string(), b.conventions().to_string());
    }
    let differ: Vec<&crate::model::ParamDef> = crate::model::PARAMS
        .iter()
        .filter(|d| (d.get)(a.base()) != (d.get)(b.base()))
        .collect();
    if let [d] = differ[..] {
        let switch = d.kind == crate::model::Kind::Integer
            && d.choices.is_empty()
            && d.min == crate::model::Bound::Closed(0.0)
            && d.max == crate::model::Bound::Closed(1.0);
        let title = d.title.to_lowercase();
        return match ((d.get)(a.base()), switch) {
            (1.0, true) => (format!("with {title}"), "without".into()),
            (_, true) => (format!("without {title}"), "with".into()),
            (v, false) => (
                format!("{title} {}", a.value_text(d.name, v)),
                b.value_text(d.name, (d.get)(b.base())),
            ),
        };
    }
    let strip = |s: &str| s.split(" (").next().unwrap_or(s).to_string();
    (strip(&cmp.other), strip(&cmp.base))
}

/// "consistent relative to paper (%)".
fn relative_title(base: &ResultsTable, other: &ResultsTable, cmp: &Comparison) -> String {
    let (other, of) = names(base, other, cmp);
    format!("{other} relative to {of} (%)")
}

fn title(base: &ResultsTable, other: &ResultsTable, cmp: &Comparison) -> String {
    let (other, of) = names(base, other, cmp);
    format!(
        "{}: {other} relative to {of}",
        crate::response::metric(&cmp.metric).map_or(cmp.metric.as_str(), |m| m.title)
    )
}

fn subtitle(base: &ResultsTable, other: &ResultsTable, cmp: &Comparison) -> String {
    let (other, _) = names(base, other, cmp);
    format!(
        "{} relative to {}, in %: blue where {other} is lower, red where it is higher; median \
         difference {:.1} % either way, largest {:+.1} %",
        cmp.other,
        cmp.base,
        100.0 * cmp.median_abs_relative,
        100.0 * cmp.largest.map_or(f64::NAN, |g| g.relative),
    )
}

/// Draws a comparison of two sweeps into `out` (`<metric>-difference`): a diverging contour
/// over two axes (a panel of it per category of a third, categorical one), a line over one;
/// nothing over other shapes (comparison.json is the answer).
pub fn draw_comparison(
    base: &ResultsTable,
    other: &ResultsTable,
    cmp: &Comparison,
    out: &std::path::Path,
) -> Result<Vec<PathBuf>, ChartError> {
    let stem = out.join(chart_stem(&cmp.metric, None, "difference"));
    let varying: Vec<&crate::study::Axis> = base
        .plan
        .axes()
        .iter()
        .filter(|a| a.values.len() >= 2)
        .collect();
    match &varying[..] {
        [a] => {
            let shown = base.plan.shown_axis(a);
            let fig = LineFigure {
                title: title(base, other, cmp),
                subtitle: subtitle(base, other, cmp),
                x: shown.name.clone(),
                x_title: base.plan.factor_title(&shown.name),
                x_labels: shown.labels.clone(),
                y: relative_title(base, other, cmp),
                series: vec![Series {
                    label: relative_title(base, other, cmp),
                    points: shown
                        .values
                        .iter()
                        .zip(&cmp.gaps)
                        .map(|(&x, g)| (x, g.map(|g| 100.0 * g.relative)))
                        .collect(),
                    notes: Vec::new(),
                }],
                mark: crate::chart::Mark::None,
                x_log: log_axis(a),
            };
            Ok(save(&fig, &stem)?.to_vec())
        }
        [_, _] | [_, _, _] => {
            let fig = comparison_figure(base, other, cmp).map_err(|message| ChartError {
                path: out.to_path_buf(),
                message,
            })?;
            Ok(save(&fig, &stem)?.to_vec())
        }
        _ => Ok(Vec::new()),
    }
}

/// The diverging contour of a comparison over two axes, one panel per category of a third,
/// categorical, axis when there is one (see [`draw_comparison`]).
pub fn comparison_figure(
    base: &ResultsTable,
    other: &ResultsTable,
    cmp: &Comparison,
) -> Result<ContourFigure, String> {
    let plan = &base.plan;
    let axes = plan.axes();
    let varying: Vec<usize> = (0..axes.len())
        .filter(|&k| axes[k].values.len() >= 2)
        .collect();
    let (categorical, numeric): (Vec<usize>, Vec<usize>) =
        varying.iter().partition(|&&k| axes[k].is_categorical());
    let ([kx, ky], panel) = match (&numeric[..], &categorical[..]) {
        (&[kx, ky], &[]) => ([kx, ky], None),
        (&[kx, ky], &[kc]) => ([kx, ky], Some(kc)),
        _ => {
            return Err(
                "a difference contour needs a grid over exactly two numeric axes (and \
                        at most one categorical one, drawn as panels)"
                    .into(),
            );
        }
    };
    let (ax, ay) = (&axes[kx], &axes[ky]);
    let (sx, sy) = (plan.shown_axis(ax), plan.shown_axis(ay));
    let categories = panel.map_or(1, |k| axes[k].values.len());
    let panels = (0..categories)
        .map(|c| {
            let cells = (0..ax.values.len())
                .flat_map(|i| (0..ay.values.len()).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let mut idx = vec![0; axes.len()];
                    (idx[kx], idx[ky]) = (i, j);
                    if let Some(k) = panel {
                        idx[k] = c;
                    }
                    cmp.gaps[flat(base, &idx) as usize]
                        .map_or(Cell::Failed, |g| Cell::Value(100.0 * g.relative))
                })
                .collect();
            let title = panel.map_or(String::new(), |k| {
                format!("{} = {}", axes[k].name, plan.axis_value_text(&axes[k], c))
            });
            ContourPanel::of(
                title,
                Grid {
                    x: (sx.name.clone(), sx.values.clone()),
                    y: (sy.name.clone(), sy.values.clone()),
                    titles: [plan.factor_title(&sx.name), plan.factor_title(&sy.name)],
                    cells,
                    log: [log_axis(ax), log_axis(ay)],
                },
            )
        })
        .collect();
    Ok(ContourFigure {
        title: title(base, other, cmp),
        subtitle: subtitle(base, other, cmp),
        metric: relative_title(base, other, cmp),
        panels,
        columns: categories.clamp(1, 6),
        mark: crate::chart::Mark::None,
        minimum_name: "min".into(),
        levels: Levels::Diverging,
    })
}
