//! nominal.csv: a sampling study's design points run once at the base values — design, its
//! factors, status, reason and every metric of one run — beside the samples, so that a chart
//! can mark the deterministic optimum against the robust one. Read back by column name, checked
//! as it is read.

use super::{NOMINAL_CSV, TableError};
use crate::evaluate::{Evaluation, Status};
use crate::response::METRICS;
use std::path::{Path, PathBuf};

/// One design's row: its index, its factors as results fields, and its evaluation.
pub struct NominalRow<'a> {
    /// The design point's index.
    pub design: u64,
    /// Its factors' values as results fields.
    pub fields: Vec<String>,
    /// The run at the base values.
    pub evaluation: &'a Evaluation,
}

/// The metrics a nominal row carries: every metric of one run (no rigid comparison).
fn metrics() -> impl Iterator<Item = &'static crate::response::MetricDef> {
    METRICS.iter().filter(|m| !m.needs_rigid)
}

/// One row's fields.
pub fn fields(row: &NominalRow) -> Vec<String> {
    let e = row.evaluation;
    let mut fields = vec![row.design.to_string()];
    fields.extend(row.fields.iter().cloned());
    fields.push(e.status.name().to_string());
    fields.push(e.reason.replace(['\n', '\r'], " "));
    for m in metrics() {
        let v = e.measured.as_ref().and_then(|x| (m.get)(x));
        fields.push(v.map_or(String::new(), |v| v.to_string()));
    }
    fields
}

/// Writes DIR/nominal.csv from rows already formed by [`fields`], in design order.
pub fn write(dir: &Path, factors: &[&str], rows: &[Vec<String>]) -> Result<PathBuf, TableError> {
    let mut header: Vec<&str> = vec!["design"];
    header.extend(factors);
    header.extend(["status", "reason"]);
    header.extend(metrics().map(|m| m.name));
    let path = dir.join(NOMINAL_CSV);
    let err = |e: &dyn std::fmt::Display| TableError::Read {
        path: path.clone(),
        message: format!("cannot write: {e}"),
    };
    let file = std::fs::File::create(&path).map_err(|e| err(&e))?;
    let mut w = super::csv_writer(std::io::BufWriter::new(file));
    w.write_record(&header).map_err(|e| err(&e))?;
    for r in rows {
        w.write_record(r).map_err(|e| err(&e))?;
    }
    w.flush().map_err(|e| err(&e))?;
    Ok(path)
}

/// The design point with the least `metric` at the base values, from DIR/nominal.csv, among
/// `designs` points: its index and value. None when there is no such file or nothing is ok; an
/// error for a file that is not one tipoff wrote (a design that is not an index of the study, a
/// status or value that does not read).
pub fn best(dir: &Path, designs: u64, metric: &str) -> Result<Option<(u64, f64)>, TableError> {
    let path = dir.join(NOMINAL_CSV);
    if !path.exists() {
        return Ok(None);
    }
    let err = |message: String| TableError::Read {
        path: path.clone(),
        message,
    };
    let mut r = csv::Reader::from_path(&path).map_err(|e| err(e.to_string()))?;
    let header = r.headers().map_err(|e| err(e.to_string()))?.clone();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .ok_or_else(|| err(format!("no `{n}` column: not a nominal.csv tipoff wrote")))
    };
    let (cd, cs, cm) = (col("design")?, col("status")?, col(metric)?);
    let mut best: Option<(u64, f64)> = None;
    for (k, rec) in r.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| err(format!("line {line}: {e}")))?;
        let field = |c: usize| rec.get(c).unwrap_or("");
        let design = super::design_field(field(cd), designs, line).map_err(err)?;
        let status = Status::parse(field(cs)).ok_or_else(|| {
            err(format!(
                "line {line}: status `{}` is not ok, invalid or failed",
                field(cs)
            ))
        })?;
        if status != Status::Ok {
            continue;
        }
        let v = field(cm)
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                err(format!(
                    "line {line}: {metric} `{}` of an ok design is not a finite number",
                    field(cm)
                ))
            })?;
        if best.is_none_or(|(_, b)| v < b) {
            best = Some((design, v));
        }
    }
    Ok(best)
}
