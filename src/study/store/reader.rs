//! A finished (or partial) sweep directory read back: the resolved spec from sweep.json and
//! the rows of results.csv, columns found by name. The analyses and the optimum read results
//! through this and nothing else.

use super::{RESULTS_CSV, SWEEP_JSON, SweepMeta};
use crate::evaluate::Status;
use crate::study::plan::Plan;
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
    /// sweep.json could not be read back (it names itself).
    #[error(transparent)]
    Store(#[from] super::StoreError),
}

/// Rows per block of [`ResultsTable::for_each_block`].
const STREAM_BLOCK: u64 = 4096;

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
    pub plan: Plan,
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
    fn open(dir: &Path) -> Result<(Plan, csv::Reader<std::fs::File>, Vec<String>), TableError> {
        let err = |path: &Path, message: String| TableError::Read {
            path: path.to_path_buf(),
            message,
        };
        let meta_path = dir.join(SWEEP_JSON);
        let plan = SweepMeta::read(dir)?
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
    pub fn header(dir: &Path) -> Result<(Plan, Vec<String>), TableError> {
        let (plan, _, header) = Self::open(dir)?;
        let fixed = ["index", "status", "reason"];
        let columns = header
            .into_iter()
            .filter(|h| !fixed.contains(&h.as_str()) && !plan.factors().contains(&h.as_str()))
            .collect();
        Ok((plan, columns))
    }

    /// The table a chart needs when it reads summaries, not rows: a sampling study over a
    /// design grid draws its statistics from summary.csv, so none of its rows is held.
    pub fn for_charts(dir: &Path, wanted: &[&str]) -> Result<Self, TableError> {
        let (plan, columns) = Self::header(dir)?;
        if plan.kind().is_sampled() && plan.designs() > 1 {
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

    /// Streams the numeric columns `wanted` of DIR/results.csv through `each`, a block of rows
    /// at a time, holding none after: what a question about every row (the largest value of a
    /// column) needs, in memory that does not grow with the rows.
    pub fn for_each_block(
        dir: &Path,
        wanted: &[&str],
        each: &mut dyn FnMut(&ResultsTable) -> Result<(), TableError>,
    ) -> Result<(), TableError> {
        Self::scan(dir, Some(wanted), Some((STREAM_BLOCK, each))).map(|_| ())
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
        let factor_cols = plan
            .factors()
            .into_iter()
            .map(find)
            .collect::<Result<Vec<_>, _>>()?;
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
        // One record, read into again and again: a row costs no allocation of its own.
        let mut rec = csv::StringRecord::new();
        // A torn last line of a killed sweep is not a row; a bad line with rows after it is a
        // damaged file, refused with its line (its rows would be lost from every answer).
        let torn = |line: u64, reader: &mut csv::Reader<_>| match reader
            .read_record(&mut csv::StringRecord::new())
        {
            Ok(false) => Ok(()),
            _ => Err(err(
                &csv_path,
                format!(
                    "line {line} is not a row of this sweep (an index, a status of ok, invalid \
                     or failed, and {} fields): the file is damaged; rerun the sweep into a \
                     fresh directory, or mend the line",
                    header.len()
                ),
            )),
        };
        loop {
            let line = |rec: &csv::StringRecord| rec.position().map_or(0, |p| p.line());
            match reader.read_record(&mut rec) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => {
                    torn(e.position().map_or(0, |p| p.line()), &mut reader)?;
                    break;
                }
            }
            let num = |s: &str| s.parse::<f64>().ok();
            let (Some(index), Some(status)) =
                (rec[index_col].parse().ok(), Status::parse(&rec[status_col]))
            else {
                torn(line(&rec), &mut reader)?;
                break;
            };
            let row = ResultRow {
                index,
                coords: factor_cols
                    .iter()
                    .enumerate()
                    .map(|(f, &k)| match table.plan.axes().get(f) {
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
}
