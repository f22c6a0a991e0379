//! A finished (or partial) sweep directory read back: the resolved spec from sweep.json and
//! the rows of results.csv. Charts and the optimum work from this and nothing else.

use super::results::{RESULTS_CSV, SWEEP_JSON, SweepMeta};
use crate::evaluate::Status;
use crate::model::{PARAMS, param};
use crate::response::metric;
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
    /// The plan's factor values (the swept values, axis order).
    pub coords: Vec<f64>,
    /// ok, invalid or failed.
    pub status: Status,
    /// Reason when not ok.
    pub reason: String,
    /// The loaded numeric columns ([`ResultsTable::loaded`]), in that order; NaN where empty.
    pub values: Vec<f64>,
}

/// A sweep directory read back.
#[derive(Debug, Clone)]
pub struct ResultsTable {
    /// The directory.
    pub dir: PathBuf,
    /// The resolved spec the results were written from.
    pub plan: super::Plan,
    /// The names of every numeric column in the file (metrics, parameter columns), in file order.
    pub columns: Vec<String>,
    /// The numeric columns held in memory, in the order of each row's `values`.
    pub loaded: Vec<String>,
    /// The rows, in grid order.
    pub rows: Vec<ResultRow>,
}

impl ResultsTable {
    /// DIR's plan (from sweep.json) and a reader of DIR/results.csv past its header, with the
    /// header's names.
    fn open(
        dir: &Path,
    ) -> Result<(super::Plan, csv::Reader<std::fs::File>, Vec<String>), TableError> {
        let err = |path: &Path, message: String| TableError::Read {
            path: path.to_path_buf(),
            message,
        };
        let meta_path = dir.join(SWEEP_JSON);
        let plan = SweepMeta::read(dir)
            .map_err(|e| err(&meta_path, e.to_string()))?
            .ok_or_else(|| {
                err(
                    &meta_path,
                    "not found (is this a tipoff results directory?)".into(),
                )
            })?
            .spec;
        let csv_path = dir.join(RESULTS_CSV);
        let mut reader =
            csv::Reader::from_path(&csv_path).map_err(|e| err(&csv_path, e.to_string()))?;
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| err(&csv_path, e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        Ok((plan, reader, header))
    }

    /// DIR's plan and the numeric column names of DIR/results.csv (everything but index, the
    /// factors, status and reason), from sweep.json and the CSV header alone.
    pub fn header(dir: &Path) -> Result<(super::Plan, Vec<String>), TableError> {
        let (plan, _, header) = Self::open(dir)?;
        let fixed = ["index", "status", "reason"];
        let columns = header
            .into_iter()
            .filter(|h| !fixed.contains(&h.as_str()) && !plan.factors().any(|f| f == h))
            .collect();
        Ok((plan, columns))
    }

    /// The table a chart needs when it reads summaries, not rows: a sampling study over a
    /// design grid draws its statistics from summary.csv, so none of its rows is held.
    pub fn for_charts(dir: &Path, wanted: &[&str]) -> Result<Self, TableError> {
        let (plan, columns) = Self::header(dir)?;
        if plan.sampling.is_some() && plan.designs() > 1 {
            return Ok(ResultsTable {
                dir: dir.to_path_buf(),
                loaded: Vec::new(),
                rows: Vec::new(),
                columns,
                plan,
            });
        }
        Self::read_columns(dir, Some(wanted))
    }

    /// Reads DIR/sweep.json and DIR/results.csv, every numeric column.
    pub fn read(dir: &Path) -> Result<Self, TableError> {
        Self::read_columns(dir, None)
    }

    /// Reads DIR/sweep.json and DIR/results.csv, keeping in memory only the numeric columns
    /// named in `wanted` (all with None), as numbers: a chart of one metric over 10⁵ points holds
    /// 10⁵ numbers, not every field of every row. Columns are found by name: the plan's factors,
    /// `index`, `status` and `reason` must be there.
    pub fn read_columns(dir: &Path, wanted: Option<&[&str]>) -> Result<Self, TableError> {
        Self::scan(dir, wanted, None)
    }

    /// Streams DIR/results.csv design point by design point (`per` consecutive rows each, a
    /// sampling study's samples): `each` sees a table holding one design's rows at a time, so a
    /// summary of 10⁶ rows holds one design's in memory, not all of them.
    pub fn for_each_design(
        dir: &Path,
        per: u64,
        each: &mut dyn FnMut(&ResultsTable) -> Result<(), TableError>,
    ) -> Result<(), TableError> {
        Self::scan(dir, None, Some((per.max(1), each))).map(|_| ())
    }

    /// Reads DIR/results.csv; with `group`, hands each group of rows to its callback and keeps
    /// none.
    #[allow(clippy::type_complexity)]
    fn scan(
        dir: &Path,
        wanted: Option<&[&str]>,
        mut group: Option<(u64, &mut dyn FnMut(&ResultsTable) -> Result<(), TableError>)>,
    ) -> Result<Self, TableError> {
        let (plan, mut reader, header) = Self::open(dir)?;
        let csv_path = dir.join(RESULTS_CSV);
        let err = |path: &Path, message: String| TableError::Read {
            path: path.to_path_buf(),
            message,
        };
        let find = |name: &str| {
            header.iter().position(|h| h == name).ok_or_else(|| {
                err(
                    &csv_path,
                    format!("no column `{name}`: not a results.csv of this sweep"),
                )
            })
        };
        let (index_col, status_col, reason_col) =
            (find("index")?, find("status")?, find("reason")?);
        let factor_cols = plan.factors().map(find).collect::<Result<Vec<_>, _>>()?;
        let value_cols: Vec<usize> = (0..header.len())
            .filter(|k| {
                ![index_col, status_col, reason_col].contains(k) && !factor_cols.contains(k)
            })
            .collect();
        let columns: Vec<String> = value_cols.iter().map(|&k| header[k].clone()).collect();
        let kept: Vec<usize> = value_cols
            .iter()
            .copied()
            .filter(|&k| wanted.is_none_or(|w| w.contains(&header[k].as_str())))
            .collect();
        let loaded: Vec<String> = kept.iter().map(|&k| header[k].clone()).collect();
        let mut table = ResultsTable {
            dir: dir.to_path_buf(),
            columns,
            loaded,
            rows: Vec::new(),
            plan,
        };
        for rec in reader.records() {
            // A torn last line of a killed sweep is not a row.
            let Ok(rec) = rec else { break };
            if rec.len() != header.len() {
                break;
            }
            let num = |s: &str| s.parse::<f64>().ok();
            let (Some(index), Some(status)) =
                (rec[index_col].parse().ok(), Status::parse(&rec[status_col]))
            else {
                break;
            };
            let row = ResultRow {
                index,
                coords: factor_cols
                    .iter()
                    .enumerate()
                    .map(|(f, &k)| match table.plan.grid.axes.get(f) {
                        Some(a) => a.parse_field(&rec[k]),
                        None => num(&rec[k]),
                    })
                    .map(|v| v.unwrap_or(f64::NAN))
                    .collect(),
                status,
                reason: rec[reason_col].to_string(),
                values: kept
                    .iter()
                    .map(|&k| num(&rec[k]).unwrap_or(f64::NAN))
                    .collect(),
            };
            if let Some((per, each)) = group.as_mut()
                && table
                    .rows
                    .first()
                    .is_some_and(|r| r.index / *per != index / *per)
            {
                each(&table)?;
                table.rows.clear();
            }
            table.rows.push(row);
        }
        if let Some((_, each)) = group.as_mut()
            && !table.rows.is_empty()
        {
            each(&table)?;
            table.rows.clear();
        }
        Ok(table)
    }

    /// The value of `column` at a row, if the row has one (and the column was loaded).
    pub fn value(&self, row: &ResultRow, column: &str) -> Option<f64> {
        let k = self.loaded.iter().position(|c| c == column)?;
        Some(row.values[k]).filter(|v| !v.is_nan())
    }

    /// A compact description of everything held fixed: the parameters no factor sets that
    /// differ from Table 1 (the rest are Table 1's, and saying so keeps a subtitle short).
    pub fn fixed_description(&self) -> String {
        let p = &self.plan;
        let swept: Vec<&str> = p.factors().collect();
        let derived = p.derived();
        let table1 = crate::model::Params::default();
        let mut parts: Vec<String> = PARAMS
            .iter()
            .filter(|d| !(swept.contains(&d.name) || derived.contains(&d.name)))
            .filter(|d| (d.get)(&p.base) != (d.get)(&table1))
            // A follower left to follow (EI_lateral as EI) is said by what it follows.
            .filter(|d| d.follows.is_none_or(|f| (f.given)(&p.base).is_some()))
            .map(|d| {
                format!(
                    "{}={}",
                    d.name,
                    param_value_text(p, d.name, (d.get)(&p.base))
                )
            })
            .collect();
        if let Some(f) = p.cg_fraction {
            parts.push(format!("d1={f}·d"));
        }
        let params = match parts.is_empty() {
            true => "Table 1".to_string(),
            false => format!("Table 1 but {}", parts.join(" ")),
        };
        let guideway = match p.guideway {
            crate::sweep::spec::GuidewayChoice::Both => "elastic and rigid guideways",
            crate::sweep::spec::GuidewayChoice::Elastic => "elastic guideway",
            crate::sweep::spec::GuidewayChoice::Rigid => "rigid guideway",
        };
        format!("{params}; {} convention, {guideway}", p.conventions)
    }
}

/// An axis as charts and listings show it: an angle the spec wrote in degrees has its values in
/// degrees (radians stay the stored unit).
pub fn shown_axis(plan: &super::Plan, a: &super::Axis) -> super::Axis {
    let mut a = a.clone();
    if plan.degrees.contains(&a.name) {
        a.values = a.values.iter().map(|v| v.to_degrees()).collect();
    }
    a
}

/// A factor's axis title in the unit it is shown in: "Inclination theta_E (deg)", "Motor".
pub fn factor_title(plan: &super::Plan, name: &str) -> String {
    match param(name) {
        _ if name == super::plan::MOTOR_AXIS => "Motor".into(),
        Some(d) if plan.degrees.iter().any(|n| n == name) => {
            format!("{} {} (deg)", d.title, d.name)
        }
        _ => titled(name),
    }
}

/// Value `i` of a shown axis as text: a motor's name, "30 deg", "12".
pub fn axis_value_text(plan: &super::Plan, a: &super::Axis, i: usize) -> String {
    match a.labels.get(i) {
        Some(l) => l.clone(),
        None if plan.degrees.contains(&a.name) => format!("{} deg", short(a.values[i])),
        None => param_value_text(plan, &a.name, a.values[i]),
    }
}

/// A value of parameter or factor `name` (stored unit) as text in the unit the spec used, or
/// a category's name.
pub fn param_value_text(plan: &super::Plan, name: &str, v: f64) -> String {
    if let Some((_, a)) = plan.grid.axis(name)
        && a.is_categorical()
    {
        return a.field(v);
    }
    if let Some(choice) = param(name).and_then(|d| d.choices.get(v as usize))
        && v.fract() == 0.0
    {
        return choice.to_string();
    }
    match plan.degrees.iter().any(|n| n == name) {
        true => format!("{}deg", short(v.to_degrees())),
        false => short(v),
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

/// The unit of a parameter or metric, from their tables ("" when dimensionless or unknown).
pub fn unit(name: &str) -> &'static str {
    let u = param(name)
        .map(|d| d.unit)
        .or_else(|| metric(name).map(|m| m.unit))
        .unwrap_or("");
    if u == "1" { "" } else { u }
}

/// A readable axis title from the tables: "Maximum pitch rate (rad/s)", "Guideway length L (m)";
/// the bare name for anything else.
pub fn titled(name: &str) -> String {
    param(name)
        .map(|d| d.axis_title())
        .or_else(|| metric(name).map(|m| m.axis_title()))
        .unwrap_or_else(|| name.to_string())
}
