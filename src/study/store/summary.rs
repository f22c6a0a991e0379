//! summary.csv: a sampling study's dispersion, one row per design point and metric — the
//! design's index and factors, the metric, how many runs were ok, invalid or failed, the mean,
//! sd, extremes and percentiles, the bootstrap intervals of p95 and p99, and the pull-off
//! fraction. Written a row at a time (a study of 10⁶ rows never holds them), read back by
//! column name, every field checked as it is read.

use super::{SUMMARY_CSV, TableError};
use crate::response::metric;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The percentiles reported: column name and percentile (0–100).
pub const PERCENTILES: [(&str, f64); 5] = [
    ("p1", 1.0),
    ("p5", 5.0),
    ("p50", 50.0),
    ("p95", 95.0),
    ("p99", 99.0),
];

/// The statistic columns after the counts, in file order.
pub fn statistics() -> Vec<&'static str> {
    let mut s = vec!["mean", "sd", "min"];
    s.extend(PERCENTILES.iter().map(|p| p.0));
    s.extend([
        "max",
        "p95_lo",
        "p95_hi",
        "p99_lo",
        "p99_hi",
        "pull_off_fraction",
    ]);
    s
}

/// The statistics a ranking may name after `metric:` (the intervals and the pull-off fraction
/// are not a metric's).
pub fn ranked_statistics() -> Vec<&'static str> {
    let mut s = vec!["mean", "sd", "min", "max"];
    s.extend(PERCENTILES.iter().map(|p| p.0));
    s
}

/// One row: a design point's dispersion of one metric.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// The design point's index.
    pub design: u64,
    /// Its factors' values as results fields.
    pub fields: Vec<String>,
    /// The metric.
    pub metric: String,
    /// Runs ok, invalid, failed.
    pub counts: [u64; 3],
    /// The [`statistics`], in order (NaN where there is none: written empty).
    pub values: Vec<f64>,
}

/// summary.csv being written.
pub struct SummaryWriter {
    path: PathBuf,
    out: csv::Writer<std::fs::File>,
}

impl SummaryWriter {
    /// Creates DIR/summary.csv for designs over `factors`, with its header.
    pub fn create(dir: &Path, factors: &[&str]) -> Result<Self, TableError> {
        let path = dir.join(SUMMARY_CSV);
        let file = std::fs::File::create(&path).map_err(|e| read_error(&path, e))?;
        let mut w = SummaryWriter {
            out: super::csv_writer(file),
            path,
        };
        let mut header: Vec<&str> = vec!["design"];
        header.extend(factors);
        header.extend(["metric", "ok", "invalid", "failed"]);
        header.extend(statistics());
        w.out
            .write_record(&header)
            .map_err(|e| read_error(&w.path, e))?;
        Ok(w)
    }

    /// Writes one row.
    pub fn write(&mut self, row: &SummaryRow) -> Result<(), TableError> {
        let num = |x: f64| {
            if x.is_finite() {
                x.to_string()
            } else {
                String::new()
            }
        };
        let mut rec = vec![row.design.to_string()];
        rec.extend(row.fields.iter().cloned());
        rec.push(row.metric.clone());
        rec.extend(row.counts.iter().map(|c| c.to_string()));
        rec.extend(row.values.iter().map(|&x| num(x)));
        self.out
            .write_record(&rec)
            .map_err(|e| read_error(&self.path, e))
    }

    /// Finishes the file; returns its path.
    pub fn finish(mut self) -> Result<PathBuf, TableError> {
        self.out.flush().map_err(|e| read_error(&self.path, e))?;
        Ok(self.path)
    }
}

fn read_error(path: &Path, e: impl std::fmt::Display) -> TableError {
    TableError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// One statistic of one metric for every design point of a study of `designs` points, from
/// DIR/summary.csv (columns found by name): design index → value, None where no run was ok.
/// A row whose design is not an index of the study, whose metric is not one of the table's, or
/// whose statistic is not a number is refused with its line.
pub fn read_statistic(
    dir: &Path,
    designs: u64,
    metric_name: &str,
    stat: &str,
) -> Result<BTreeMap<u64, Option<f64>>, TableError> {
    let path = dir.join(SUMMARY_CSV);
    let err = |message: String| TableError::Read {
        path: path.clone(),
        message,
    };
    if !statistics().contains(&stat) {
        return Err(err(format!(
            "no statistic `{stat}`; valid: {}",
            statistics().join(", ")
        )));
    }
    let mut r = csv::Reader::from_path(&path).map_err(|e| err(e.to_string()))?;
    let header = r.headers().map_err(|e| err(e.to_string()))?.clone();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .ok_or_else(|| err(format!("no `{n}` column: not a summary tipoff wrote")))
    };
    let (cd, cm, cs) = (col("design")?, col("metric")?, col(stat)?);
    let mut out = BTreeMap::new();
    for (k, row) in r.records().enumerate() {
        let line = k + 2;
        let row = row.map_err(|e| err(format!("line {line}: {e}")))?;
        let field = |c: usize| row.get(c).unwrap_or("");
        if metric(field(cm)).is_none() {
            return Err(err(format!("line {line}: `{}` is not a metric", field(cm))));
        }
        if field(cm) != metric_name {
            continue;
        }
        let design = super::design_field(field(cd), designs, line).map_err(err)?;
        let value = match field(cs) {
            "" => None,
            text => Some(
                text.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(format!(
                            "line {line}: {stat} `{text}` is not a finite number"
                        ))
                    })?,
            ),
        };
        if out.insert(design, value).is_some() {
            return Err(err(format!(
                "line {line}: design {design} has {metric_name} twice"
            )));
        }
    }
    Ok(out)
}
