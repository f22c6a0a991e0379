//! The deterministic twin of a sampling study over a design grid: every design point run once
//! with its uncertain parameters at their base values (the design as it would be made without
//! tolerances: Table 1's aligned thrust on a smooth rail, unless `base` says otherwise),
//! written to nominal.csv beside the samples, so that a chart can mark where the
//! deterministic optimum sits against the robust (p99) one. One simulation per design point,
//! run after the samples by `sweep` and by `merge` (a few seconds for Figure 14's grid).

use super::plan::Plan;
use super::table::TableError;
use crate::evaluate::{Evaluator, Status};
use crate::response::METRICS;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The file's name.
pub const NOMINAL_CSV: &str = "nominal.csv";

/// Runs every design point of `plan` at the base values and writes DIR/nominal.csv; None
/// for a plan without samples or without a design grid to compare over.
pub fn write_nominal<E: Evaluator + Sync>(
    dir: &Path,
    plan: &Plan,
    eval: &E,
) -> Result<Option<PathBuf>, TableError> {
    if plan.sampling.is_none() || plan.designs() < 2 {
        return Ok(None);
    }
    let metrics: Vec<_> = METRICS.iter().filter(|m| !m.needs_rigid).collect();
    let rows: Vec<String> = (0..plan.designs())
        .into_par_iter()
        .map(|design| {
            let coords = plan.design_coordinates(design);
            // The design's coordinates alone: every uncertain parameter keeps its base value.
            let p = plan.params_or_invalid(&coords);
            let e = plan.setup_at(&coords).evaluate(&p, eval);
            let mut fields = vec![design.to_string()];
            fields.extend(plan.design_fields(design));
            fields.push(e.status.name().to_string());
            fields.push(e.reason.replace(['\n', '\r'], " "));
            for m in &metrics {
                let v = e.measured.as_ref().and_then(|x| (m.get)(x));
                fields.push(v.map_or(String::new(), |v| v.to_string()));
            }
            super::results::csv_line(&fields)
        })
        .collect();
    let mut header = vec!["design".to_string()];
    header.extend(plan.design_factors().map(String::from));
    header.extend(["status".to_string(), "reason".to_string()]);
    header.extend(metrics.iter().map(|m| m.name.to_string()));
    let path = dir.join(NOMINAL_CSV);
    let text = super::results::csv_line(&header) + &rows.concat();
    std::fs::write(&path, text).map_err(|e| TableError::Read {
        path: path.clone(),
        message: format!("cannot write: {e}"),
    })?;
    Ok(Some(path))
}

/// The design point with the least `metric` at the base values, from DIR/nominal.csv: its
/// index and value (None when the file is absent or nothing is ok).
pub fn nominal_best(dir: &Path, metric: &str) -> Option<(u64, f64)> {
    let mut r = csv::Reader::from_path(dir.join(NOMINAL_CSV)).ok()?;
    let header = r.headers().ok()?.clone();
    let (d, st, m) = (
        header.iter().position(|h| h == "design")?,
        header.iter().position(|h| h == "status")?,
        header.iter().position(|h| h == metric)?,
    );
    r.records()
        .filter_map(|rec| {
            let rec = rec.ok()?;
            (Status::parse(&rec[st]) == Some(Status::Ok))
                .then(|| Some((rec[d].parse().ok()?, rec[m].parse::<f64>().ok()?)))
                .flatten()
        })
        .min_by(|a: &(u64, f64), b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
}
