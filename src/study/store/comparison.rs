//! comparison.json: two sweeps over one grid compared point by point on one metric (written
//! by `tipoff compare --out DIR`).

use serde::Serialize;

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
