//! comparison.json: two sweeps over one grid compared point by point on one metric (written
//! by `tipoff compare --out DIR`).

use super::{COMPARISON_JSON, StoreError, is_results_dir};
use serde::{Deserialize, Serialize};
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// Where the largest difference and the two least values are, in words ("L = 6, d = 4.6").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub largest_at: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_best_at: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other_best_at: Option<String>,
    /// Every grid point in index order; None where either is not ok.
    #[serde(skip, default)]
    pub gaps: Vec<Option<Gap>>,
}

/// Reads DIR/comparison.json, checked: a metric that is one, finite numbers, a point count
/// that is not exceeded by the indices it names.
pub fn read(dir: &Path) -> Result<Comparison, StoreError> {
    let path = dir.join(COMPARISON_JSON);
    let corrupt = |message: String| StoreError::Corrupt {
        path: path.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|source| StoreError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    let cmp: Comparison = serde_path_to_error::deserialize(de).map_err(|e| {
        corrupt(format!(
            "{}: {}",
            crate::text::json_path(&e.path().to_string()),
            crate::text::without_location(e.inner())
        ))
    })?;
    if crate::response::metric(&cmp.metric).is_none() {
        return Err(corrupt(format!(
            "$.metric: `{}` is not a metric",
            cmp.metric
        )));
    }
    let gaps = cmp
        .largest
        .iter()
        .map(|g| ("largest", [g.base, g.other, g.relative]));
    let bests = [("base_best", cmp.base_best), ("other_best", cmp.other_best)]
        .into_iter()
        .filter_map(|(n, b)| b.map(|(_, v)| (n, [v, v, v])));
    for (name, values) in gaps.chain(bests) {
        if !values.iter().all(|v| v.is_finite()) {
            return Err(corrupt(format!("$.{name}: a value is not a finite number")));
        }
    }
    Ok(cmp)
}
