//! The best shoe spacing for each guideway length, as the paper reads its Figure 14: the least
//! metric over d at each L, with the spacing written where it changes, and what the line says
//! about the constraints (and why it ends where it does).

use crate::chart::line::{LineFigure, Series};
use crate::optimum::{Optimum, TRADE_OFF, edge_warning};
use crate::study::Plan;
use crate::text::short;

/// The chart of `opt`'s best d for each L of `plan`, asked as `constraints` (empty: none), its
/// answer in `file`; None without an L-d trade-off.
pub fn best_d_per_l(
    plan: &Plan,
    opt: &Optimum,
    metric: &str,
    constraints: &[String],
    file: &str,
) -> Option<LineFigure> {
    let rows = &opt.best_d_per_l;
    if rows.is_empty() {
        return None;
    }
    let (l, d) = TRADE_OFF;
    // The spacing where it changes (and at both ends), so that the line reads as a design.
    let notes: Vec<String> = rows
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let changed = k == 0 || k + 1 == rows.len() || rows[k - 1].d != t.d;
            if changed {
                format!("{d}={}", short(t.d))
            } else {
                String::new()
            }
        })
        .collect();
    // Lengths of the grid where no design meets the constraints: said, so that a line ending
    // early is read right.
    let covered: Vec<f64> = rows.iter().map(|t| t.l).collect();
    let missing: Vec<f64> = plan
        .axis(l)
        .map(|(_, a)| {
            a.values
                .iter()
                .copied()
                .filter(|v| !covered.contains(v))
                .collect()
        })
        .unwrap_or_default();
    let asked = if constraints.is_empty() {
        "no constraints".to_string()
    } else {
        format!("where {}", constraints.join(" and "))
    };
    let gaps = if missing.is_empty() {
        String::new()
    } else {
        let (lo, hi) = missing
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        format!(
            "; no design meets them at {} of the lengths ({l} = {} to {} m), so the line stops there",
            missing.len(),
            short(lo),
            short(hi)
        )
    };
    let edge = match edge_warning(&opt.best.on_edge) {
        w if w.is_empty() => String::new(),
        w => format!("; the best is {w}"),
    };
    Some(LineFigure {
        title: format!(
            "{}: least {} over {d}, for each {l}",
            plan.name(),
            crate::response::metric(metric).map_or(metric.to_string(), |m| m.title.to_lowercase())
        ),
        subtitle: format!(
            "{asked}{gaps}{edge}; the best {d} at each {l} is in {file}.json; fixed: {}",
            plan.fixed_description()
        ),
        x: l.into(),
        x_title: plan.factor_title(l),
        x_labels: Vec::new(),
        y: metric.to_string(),
        series: vec![Series {
            label: format!("best {d}"),
            points: rows.iter().map(|t| (t.l, Some(t.value))).collect(),
            notes,
        }],
        mark: crate::chart::Mark::Least,
        x_log: false,
    })
}
