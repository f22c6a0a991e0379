//! Two sweeps over the same grid, compared point by point: how far a metric of one (the
//! consistent convention, say) lies from the other's (the paper convention), where the gap is
//! largest, and how it is spread. Read from results alone, like charts and the optimum.

use crate::evaluate::Status;
use crate::study::store::ResultsTable;
pub use crate::study::store::comparison::{Comparison, Gap};
use thiserror::Error;

/// Why two sweeps cannot be compared.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct CompareError(pub String);

/// Compares `metric` of two sweeps that share one grid.
pub fn compare(
    base: &ResultsTable,
    other: &ResultsTable,
    metric: &str,
) -> Result<Comparison, CompareError> {
    if base.plan.space() != other.plan.space() {
        return Err(CompareError(format!(
            "{} and {} are not sweeps over the same grid (axes and values must be equal)",
            base.dir.display(),
            other.dir.display()
        )));
    }
    for t in [base, other] {
        if !t.columns.iter().any(|c| c == metric) {
            return Err(CompareError(format!(
                "{}: no metric `{metric}`; valid: {}",
                t.dir.display(),
                t.columns.join(", ")
            )));
        }
    }
    let value = |t: &ResultsTable, i: usize| {
        t.rows
            .get(i)
            .filter(|r| r.status == Status::Ok && r.index == i as u64)
            .and_then(|r| t.value(r, metric))
    };
    let gaps: Vec<Option<Gap>> = (0..base.plan.points() as usize)
        .map(|i| {
            let (b, o) = (value(base, i)?, value(other, i)?);
            Some(Gap {
                index: i as u64,
                base: b,
                other: o,
                relative: o / b - 1.0,
            })
        })
        .collect();
    let ok: Vec<Gap> = gaps.iter().flatten().copied().collect();
    let mut abs: Vec<f64> = ok.iter().map(|g| g.relative.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let median = match abs.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => abs[n / 2],
        n => 0.5 * (abs[n / 2 - 1] + abs[n / 2]),
    };
    let best = |pick: fn(&Gap) -> f64| {
        ok.iter()
            .map(|g| (g.index, pick(g)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
    };
    let label =
        |t: &ResultsTable| format!("{} ({} convention)", t.plan.name(), t.plan.conventions());
    let largest = ok
        .iter()
        .copied()
        .max_by(|a, b| a.relative.abs().total_cmp(&b.relative.abs()));
    let (base_best, other_best) = (best(|g| g.base), best(|g| g.other));
    let at = |i: Option<u64>| i.map(|i| base.plan.design_text(i));
    Ok(Comparison {
        largest_at: at(largest.map(|g| g.index)),
        base_best_at: at(base_best.map(|b| b.0)),
        other_best_at: at(other_best.map(|b| b.0)),
        metric: metric.to_string(),
        base: label(base),
        other: label(other),
        points: ok.len(),
        median_abs_relative: median,
        largest,
        base_best,
        other_best,
        gaps,
    })
}
