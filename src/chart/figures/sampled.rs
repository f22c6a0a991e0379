//! The charts of a sampling study: around one design, the metric's distribution (histogram,
//! empirical CDF, percentiles) and a Sobol study's indices; over a design grid, the p99 and
//! p50 of the metric on one colour scale, the p99 marking the robust optimum with and without
//! the shoes staying on the rail, the deterministic optimum, and hatching where the shoes pull
//! off in more than 1 % of launches.

use super::grid::{Extras, figures};
use super::{ChartData, PULL_OFF_LIMIT, SweepFigure, levels_of};
use crate::chart::contour::Cell;
use crate::chart::levels::Levels;
use crate::chart::{HistogramFigure, IndexFigure};
use crate::study::design::Kind;
use crate::study::store::chart_stem;
use crate::text::{short, titled};
use std::collections::BTreeMap;

/// A study around one design: the metric's histogram and empirical CDF with the summary's
/// percentiles, and, for a Sobol study, its indices.
pub fn one_design(data: &ChartData) -> Vec<(String, SweepFigure)> {
    let (table, metric) = (data.table, data.metric.as_str());
    let plan = &table.plan;
    let readable = crate::response::metric(metric).map_or(metric, |m| m.title);
    let kind = plan.kind().get();
    let uncertain: Vec<&str> = kind.uncertain().iter().map(|(p, _)| p.name()).collect();
    let subtitle = format!(
        "{} {} of {}; {}; fixed: {}",
        plan.runs_per_design(),
        kind.title(),
        uncertain.join(", "),
        crate::chart::bars::percentile_text(&data.percentiles),
        plan.fixed_description()
    );
    let mut out = vec![(
        chart_stem(metric, None, "histogram"),
        SweepFigure::Histogram(HistogramFigure {
            title: format!("{}: {readable} over the samples", plan.name()),
            subtitle,
            x_title: titled(metric),
            sorted: data.sorted.clone(),
            marks: data.percentiles.clone(),
        }),
    )];
    if let (Some(s), Kind::Sobol(_)) = (&data.sensitivity, plan.kind())
        && let Some(ix) = s.designs.first().and_then(|d| d.metrics.get(metric))
    {
        let nan = f64::NAN;
        // Readable names (the parameter table's), the most influential first.
        let mut bars: Vec<_> = ix
            .parameters
            .iter()
            .map(|p| {
                (
                    crate::model::param(&p.name).map_or(p.name.clone(), |d| d.title.to_string()),
                    (p.s1.unwrap_or(nan), p.s1_conf.unwrap_or(0.0)),
                    (p.st.unwrap_or(nan), p.st_conf.unwrap_or(0.0)),
                )
            })
            .collect();
        bars.sort_by(|a, b| b.2.0.total_cmp(&a.2.0));
        out.push((
            chart_stem(metric, None, "sobol"),
            SweepFigure::Indices(IndexFigure {
                title: format!(
                    "{}: what drives the {}",
                    plan.name(),
                    readable.to_lowercase()
                ),
                subtitle: format!(
                    "Sobol indices, N = {} base samples ({} runs), 95 % bootstrap intervals, \
                     sorted by total index; fixed: {}",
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

/// A study over a design grid: each charted statistic of the metric, on one colour scale.
pub fn over_grid(data: &ChartData) -> Vec<(String, SweepFigure)> {
    // The statistics share one scale: their joint range, unless the spec sets the levels.
    let (lo, hi) = data
        .statistics
        .iter()
        .flat_map(|(_, v)| v.values().flatten().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    let levels = match levels_of(data) {
        Levels::Auto { higher } if lo < hi => Levels::Range {
            lo,
            hi,
            higher,
            near: Vec::new(),
        },
        other => other,
    };
    let mut out = Vec::new();
    for (stat, values) in &data.statistics {
        let cells: BTreeMap<u64, Cell> = values
            .iter()
            .map(|(&d, v)| (d, v.map_or(Cell::Invalid, Cell::Value)))
            .collect();
        // The robust optimum is a rate's (the least p99); a force margin's best statistic is
        // its greatest, and its chart marks only that.
        let mark = crate::chart::Mark::best_of(&data.metric);
        let extras = if *stat == "p99" && mark == crate::chart::Mark::Least {
            robust_extras(data, values)
        } else {
            let which = if mark == crate::chart::Mark::Least {
                "least"
            } else {
                "greatest"
            };
            Extras {
                minimum_name: format!("{which} {stat}"),
                ..Extras::default()
            }
        };
        out.extend(figures(data, &cells, Some(stat), levels.clone(), &extras));
    }
    out
}

/// What the p99 chart marks besides the least p99: the least p99 among the designs whose shoes
/// stay on the rail in 99 % of launches, the deterministic optimum, and hatching over the
/// designs whose shoes pull off more often.
fn robust_extras(data: &ChartData, p99: &BTreeMap<u64, Option<f64>>) -> Extras {
    let plan = &data.table.plan;
    let at = |d: u64| {
        plan.design_factors()
            .into_iter()
            .zip(plan.design_coordinates(d))
            .map(|(n, x)| format!("{n}={}", plan.value_text(n, x)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let off = |d: &u64| {
        data.pull_off
            .get(d)
            .copied()
            .flatten()
            .is_some_and(|f| f > PULL_OFF_LIMIT)
    };
    let mut marks = Vec::new();
    if let Some((d, v)) = data.nominal_best {
        let there = p99.get(&d).copied().flatten().map_or("-".into(), short);
        marks.push((
            d,
            format!(
                "deterministic optimum at {}: {} without tolerances, p99 {there}",
                at(d),
                short(v)
            ),
        ));
    }
    let least = |keep: &dyn Fn(&u64) -> bool| {
        p99.iter()
            .filter(|(d, _)| keep(d))
            .filter_map(|(&d, v)| Some((d, (*v)?)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
    };
    let unconstrained = least(&|_| true);
    let on_rail = least(&|d| !off(d));
    if let Some((d, v)) = on_rail
        && Some(d) != unconstrained.map(|u| u.0)
    {
        marks.push((
            d,
            format!(
                "robust optimum with the shoes on the rail in 99 % of launches: p99 {} at {}",
                short(v),
                at(d)
            ),
        ));
    }
    let hatched: BTreeMap<u64, bool> = p99.keys().map(|&d| (d, off(&d))).collect();
    let minimum_name = match (unconstrained, on_rail) {
        (Some(u), Some(r)) if u.0 == r.0 => {
            "robust optimum (least p99, shoes on the rail in 99 % of launches)".into()
        }
        _ => "robust optimum (least p99)".into(),
    };
    Extras {
        marks,
        hatched,
        hatch_label: format!(
            "shoes pull off the rail in more than {} % of launches",
            short(100.0 * PULL_OFF_LIMIT)
        ),
        minimum_name,
    }
}
