//! comparison.json: two sweeps over one grid compared point by point on one metric (written
//! by `tipoff compare --out DIR`).

use super::{COMPARISON_JSON, StoreError, is_results_dir};
use serde::Serialize;
use std::path::Path;

/// May comparison `cmp` be written into `dir`? Not into a sweep's results directory, and not
/// over another comparison (of other sweeps or another metric), unless `force`; the same
/// comparison is simply written again.
pub fn check_out(dir: &Path, cmp: &Comparison, force: bool) -> Result<(), StoreError> {
    if force {
        return Ok(());
    }
    if is_results_dir(dir) {
        return Err(StoreError::Kept {
            path: dir.display().to_string(),
            what: "is a sweep's results directory (it holds sweep.json)".into(),
            how: "write the comparison into a directory of its own, or give --force".into(),
        });
    }
    let path = dir.join(COMPARISON_JSON);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(());
    };
    let same = serde_json::from_str::<serde_json::Value>(&text).is_ok_and(|v| {
        v["metric"] == cmp.metric.as_str()
            && v["base"] == cmp.base.as_str()
            && v["other"] == cmp.other.as_str()
    });
    if same {
        return Ok(());
    }
    Err(StoreError::Kept {
        path: path.display().to_string(),
        what: "holds another comparison".into(),
        how: "give --force to replace it, or another --out DIR".into(),
    })
}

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
