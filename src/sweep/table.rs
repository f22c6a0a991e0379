//! A finished (or partial) sweep directory read back: the resolved spec from sweep.json and
//! the rows of results.csv. Charts and the optimum work from this and nothing else.

use super::runner::Status;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a results directory cannot be read.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum TableError {
    /// A file is missing or unreadable.
    #[error("{path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// One row of results.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultRow {
    /// Grid index.
    pub index: u64,
    /// Swept values, axis order.
    pub coords: Vec<f64>,
    /// ok, invalid or failed.
    pub status: Status,
    /// Reason when not ok.
    pub reason: String,
    /// Every numeric column after `reason`, by name (metrics, steps, d1, rigid columns).
    pub values: BTreeMap<String, f64>,
}

/// A sweep directory read back.
#[derive(Debug, Clone)]
pub struct ResultsTable {
    /// The directory.
    pub dir: PathBuf,
    /// The resolved spec the results were written from.
    pub plan: super::Plan,
    /// Numeric column names after `reason`, in file order.
    pub columns: Vec<String>,
    /// The rows, in grid order.
    pub rows: Vec<ResultRow>,
}

impl ResultsTable {
    /// Reads DIR/sweep.json and DIR/results.csv.
    pub fn read(dir: &Path) -> Result<Self, TableError> {
        let meta_path = dir.join("sweep.json");
        let err = |path: &Path, message: String| TableError::Read {
            path: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(&meta_path).map_err(|e| {
            err(
                &meta_path,
                format!("{e} (is this a tipoff results directory?)"),
            )
        })?;
        let meta: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| err(&meta_path, e.to_string()))?;
        let spec = &meta["spec"];
        let plan: super::Plan = serde_json::from_value(spec.clone())
            .map_err(|e| err(&meta_path, format!("spec: {e}")))?;
        let axes = &plan.axes;
        let csv_path = dir.join("results.csv");
        let mut reader =
            csv::Reader::from_path(&csv_path).map_err(|e| err(&csv_path, e.to_string()))?;
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| err(&csv_path, e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let first_value = axes.len() + 3;
        if header.len() < first_value || header[0] != "index" {
            return Err(err(
                &csv_path,
                "not a tipoff results.csv (unexpected header)".into(),
            ));
        }
        let columns = header[first_value..].to_vec();
        let mut rows = Vec::new();
        for rec in reader.records() {
            // A torn last line of a killed sweep is not a row.
            let Ok(rec) = rec else { break };
            if rec.len() != header.len() {
                break;
            }
            let num = |s: &str| s.parse::<f64>().ok();
            let (Some(index), Some(status)) =
                (rec[0].parse().ok(), Status::parse(&rec[axes.len() + 1]))
            else {
                break;
            };
            rows.push(ResultRow {
                index,
                coords: (1..=axes.len())
                    .map(|i| num(&rec[i]).unwrap_or(f64::NAN))
                    .collect(),
                status,
                reason: rec[axes.len() + 2].to_string(),
                values: columns
                    .iter()
                    .zip(rec.iter().skip(first_value))
                    .filter_map(|(c, v)| Some((c.clone(), num(v)?)))
                    .collect(),
            });
        }
        Ok(ResultsTable {
            dir: dir.to_path_buf(),
            columns,
            rows,
            plan,
        })
    }

    /// The value of `column` at a row, if the row has one.
    pub fn value(&self, row: &ResultRow, column: &str) -> Option<f64> {
        row.values.get(column).copied()
    }

    /// A compact description of everything held fixed: the non-swept parameters.
    pub fn fixed_description(&self) -> String {
        let p = &self.plan;
        let swept: Vec<&str> = p.axes.iter().map(|a| a.name.as_str()).collect();
        let mut parts: Vec<String> = crate::model::PARAM_NAMES
            .iter()
            .filter(|n| !(swept.contains(n) || (**n == "d1" && p.cg_fraction.is_some())))
            .map(|n| format!("{n}={}", short(p.base.get(n).unwrap_or(f64::NAN))))
            .collect();
        if let Some(f) = p.cg_fraction {
            parts.push(format!("d1={f}·d"));
        }
        format!(
            "{}; {} conventions, {} guideway",
            parts.join(" "),
            p.conventions,
            format!("{:?}", p.guideway).to_lowercase()
        )
    }
}

/// A number in at most 4 significant digits.
pub fn short(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        let s = format!("{x:.3e}");
        // 1.200e7 -> 1.2e7
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        format!("{m}e{e}")
    } else {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The unit of a parameter or metric, for axis titles.
pub fn unit(name: &str) -> &'static str {
    match name {
        "EI" => "N·m²",
        "rho_A" => "kg/m",
        "L" | "d" | "d1" | "zeta_R" | "max_cg_displacement" => "m",
        "theta_E" | "pitch_at_tipoff" => "rad",
        "m" => "kg",
        "J" => "kg·m²",
        "t_b" | "dt" | "t_front_off" | "t_rear_off" => "s",
        "P_max" | "min_rear_force" | "min_front_force" => "N",
        "g" => "m/s²",
        "max_pitch_rate" | "pitch_rate_at_tipoff" | "rigid_max_pitch_rate" => "rad/s",
        "exit_speed" => "m/s",
        _ => "",
    }
}

/// `name (unit)`, or just the name for dimensionless quantities.
pub fn titled(name: &str) -> String {
    match unit(name) {
        "" => name.to_string(),
        u => format!("{name} ({u})"),
    }
}
