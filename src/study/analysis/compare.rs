//! Two sweeps over the same grid, compared point by point: how far a metric of one (the
//! consistent convention, say) lies from the other's (the paper convention), where the gap is
//! largest, and how it is spread. Read from results alone, like charts and the optimum.

use crate::evaluate::Status;
use crate::study::store::ResultsTable;
use serde::Serialize;
use thiserror::Error;

/// Why two sweeps cannot be compared.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct CompareError(pub String);

/// One grid point of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gap {
    /// Grid index.
    pub index: u64,
    /// The metric in the first sweep.
    pub base: f64,
    /// The metric in the second sweep.
    pub other: f64,
    /// other / base − 1.
    pub relative: f64,
}

/// A point-by-point comparison of one metric.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The metric compared.
    pub metric: String,
    /// The first sweep's name and its convention.
    pub base: String,
    /// The second sweep's name and its convention.
    pub other: String,
    /// Points ok in both.
    pub points: usize,
    /// Median of |other / base − 1| over those points.
    pub median_abs_relative: f64,
    /// The point where |other / base − 1| is largest.
    pub largest: Option<Gap>,
    /// The least metric in each sweep, with its index: (index, value).
    pub base_best: Option<(u64, f64)>,
    /// The same for the second sweep.
    pub other_best: Option<(u64, f64)>,
    /// Every grid point in index order; None where either is not ok.
    #[serde(skip)]
    pub gaps: Vec<Option<Gap>>,
}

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
    Ok(Comparison {
        metric: metric.to_string(),
        base: label(base),
        other: label(other),
        points: ok.len(),
        median_abs_relative: median,
        largest: ok
            .iter()
            .copied()
            .max_by(|a, b| a.relative.abs().total_cmp(&b.relative.abs())),
        base_best: best(|g| g.base),
        other_best: best(|g| g.other),
        gaps,
    })
}
