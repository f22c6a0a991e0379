//! results.csv and sweep.json in a sweep directory. results.csv is append-only and always a
//! prefix of the finished file (rows go out in grid order), so a killed sweep leaves at worst a
//! torn last line, which a resume cuts off before carrying on. sweep.json is replaced
//! atomically (write, then rename), so it is never half-written.

use super::plan::Plan;
use super::runner::{Row, Sink, Status};
use crate::response::METRICS;
use serde::Serialize;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a sweep directory cannot be used.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum StoreError {
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The directory holds results of another spec.
    #[error(
        "{dir} holds results of a different spec (sweep `{name}`, fingerprint {found}; this spec is {expected}); \
         they are kept: choose another directory with --out, or remove {dir} yourself"
    )]
    OtherSpec {
        /// The directory.
        dir: String,
        /// The other sweep's name.
        name: String,
        /// Its fingerprint.
        found: String,
        /// This spec's.
        expected: String,
    },
    /// A file is not what tipoff writes.
    #[error("{path}: {message}")]
    Corrupt {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StoreError + '_ {
    move |source| StoreError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The column names of results.csv for a plan.
pub fn header(plan: &Plan) -> Vec<String> {
    let mut h = vec!["index".to_string()];
    h.extend(plan.axes.iter().map(|a| a.name.clone()));
    h.extend(["status", "reason"].map(String::from));
    h.extend(METRICS.iter().map(|m| m.to_string()));
    h.extend(["steps", "d1"].map(String::from));
    if plan.guideway == super::spec::GuidewayChoice::Both {
        h.extend(["rigid_max_pitch_rate", "elastic_rigid_ratio"].map(String::from));
    }
    h
}

/// One row as CSV fields.
pub fn record(plan: &Plan, row: &Row) -> Vec<String> {
    let mut r = vec![row.index.to_string()];
    r.extend(row.coords.iter().map(|x| x.to_string()));
    r.push(row.status.name().to_string());
    r.push(row.reason.replace(['\n', '\r'], " "));
    match &row.summary {
        Some(s) => {
            r.extend(
                METRICS
                    .iter()
                    .map(|m| s.metric(m).expect("a known metric").to_string()),
            );
            r.push(s.steps.to_string());
        }
        None => r.extend(std::iter::repeat_n(String::new(), METRICS.len() + 1)),
    }
    r.push(row.d1.to_string());
    if plan.guideway == super::spec::GuidewayChoice::Both {
        match (&row.summary, row.rigid_max_pitch_rate) {
            (Some(s), Some(rigid)) => {
                r.push(rigid.to_string());
                r.push((s.max_pitch_rate / rigid).to_string());
            }
            _ => r.extend([String::new(), String::new()]),
        }
    }
    r
}

/// Counts and the best point so far.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Tally {
    /// Points with status ok.
    pub ok: u64,
    /// Points with status invalid.
    pub invalid: u64,
    /// Points with status failed.
    pub failed: u64,
    /// Lowest max_pitch_rate among ok points: (index, value).
    pub best: Option<(u64, f64)>,
}

impl Tally {
    fn add(&mut self, index: u64, status: Status, max_pitch_rate: Option<f64>) {
        match status {
            Status::Ok => self.ok += 1,
            Status::Invalid => self.invalid += 1,
            Status::Failed => self.failed += 1,
        }
        if let Some(v) = max_pitch_rate.filter(|v| v.is_finite())
            && self.best.is_none_or(|(_, b)| v < b)
        {
            self.best = Some((index, v));
        }
    }

    /// Points recorded.
    pub fn done(&self) -> u64 {
        self.ok + self.invalid + self.failed
    }
}

/// An open results file being appended to.
pub struct ResultsWriter {
    path: PathBuf,
    out: BufWriter<File>,
    plan: Plan,
    /// What has been written so far, including rows kept from before a resume.
    pub tally: Tally,
}

/// Metadata written as sweep.json.
#[derive(Debug, Serialize)]
pub struct SweepMeta<'a> {
    /// Always "tipoff".
    pub tool: &'static str,
    /// The tool's version.
    pub version: &'static str,
    /// Hash of the resolved spec.
    pub fingerprint: String,
    /// The resolved spec: every parameter in force, every grid value.
    pub spec: &'a Plan,
    /// Which grid points this directory holds: "all", or "K/N" for a shard.
    pub part: String,
    /// "running" or "complete".
    pub status: &'static str,
    /// Points recorded, by status, and the best.
    pub counts: &'a Tally,
    /// Wall time of the last run, s (timing).
    pub wall_time_s: f64,
    /// Points per second of the last run (timing).
    pub points_per_second: f64,
}

/// Writes sweep.json atomically.
pub fn write_meta(dir: &Path, meta: &SweepMeta) -> Result<(), StoreError> {
    let path = dir.join("sweep.json");
    let tmp = dir.join(".sweep.json.tmp");
    let text = serde_json::to_string_pretty(meta).expect("metadata serializes") + "\n";
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, &path).map_err(io(&path))
}

/// Refuses a directory whose sweep.json records another spec's fingerprint: finished results
/// of a different spec are never overwritten.
pub fn ensure_same_spec(dir: &Path, fingerprint: &str) -> Result<(), StoreError> {
    match recorded_fingerprint(dir)? {
        Some((found, name)) if found != fingerprint => Err(StoreError::OtherSpec {
            dir: dir.display().to_string(),
            name,
            found,
            expected: fingerprint.to_string(),
        }),
        _ => Ok(()),
    }
}

/// Reads the fingerprint and name recorded in DIR/sweep.json, if there is one.
pub fn recorded_fingerprint(dir: &Path) -> Result<Option<(String, String)>, StoreError> {
    let path = dir.join("sweep.json");
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(&path)(e)),
    };
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| StoreError::Corrupt {
        path: path.display().to_string(),
        message: format!("not JSON: {e}"),
    })?;
    let fp = v["fingerprint"].as_str().unwrap_or_default().to_string();
    let name = v["spec"]["name"].as_str().unwrap_or_default().to_string();
    Ok(Some((fp, name)))
}

impl ResultsWriter {
    /// Opens `dir/file` for the grid points `range` of `plan`. Refuses a directory written by
    /// another spec. With `resume`, keeps the complete rows already there that match `range` in
    /// order (cutting off a torn tail) and returns how many; otherwise starts the file afresh.
    pub fn open(
        dir: &Path,
        file: &str,
        plan: &Plan,
        range: std::ops::Range<u64>,
        resume: bool,
    ) -> Result<(Self, u64), StoreError> {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        ensure_same_spec(dir, &plan.fingerprint())?;
        let path = dir.join(file);
        let head = csv_line(&header(plan));
        let mut tally = Tally::default();
        let mut kept = 0;
        let file = if resume && path.exists() {
            let mut f = OpenOptions::new()
                .read(true)
                .write(true)
                .open(&path)
                .map_err(io(&path))?;
            let mut text = Vec::new();
            f.read_to_end(&mut text).map_err(io(&path))?;
            let (end, rows) = scan(&text, &head, plan, range, &mut tally);
            kept = rows;
            if end == 0 {
                f.set_len(0).map_err(io(&path))?;
                f.write_all(head.as_bytes()).map_err(io(&path))?;
            } else {
                f.set_len(end as u64).map_err(io(&path))?;
            }
            f.seek(SeekFrom::End(0)).map_err(io(&path))?;
            f
        } else {
            let mut f = File::create(&path).map_err(io(&path))?;
            f.write_all(head.as_bytes()).map_err(io(&path))?;
            f
        };
        Ok((
            ResultsWriter {
                path,
                out: BufWriter::new(file),
                plan: plan.clone(),
                tally,
            },
            kept,
        ))
    }
}

/// The byte length of the valid prefix of an existing results file (0 if even its header is
/// wrong) and how many rows it holds.
fn scan(
    text: &[u8],
    head: &str,
    plan: &Plan,
    range: std::ops::Range<u64>,
    tally: &mut Tally,
) -> (usize, u64) {
    if !text.starts_with(head.as_bytes()) {
        return (0, 0);
    }
    let columns = header(plan);
    let metric = columns
        .iter()
        .position(|c| c == "max_pitch_rate")
        .expect("a metric column");
    let mut end = head.len();
    let mut rows = 0;
    while range.start + rows < range.end {
        let expected = range.start + rows;
        let Some(len) = text[end..].iter().position(|&b| b == b'\n') else {
            break;
        };
        let line = &text[end..end + len + 1];
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line);
        let Some(Ok(rec)) = reader.records().next() else {
            break;
        };
        let index_ok = rec.get(0).and_then(|s| s.parse::<u64>().ok()) == Some(expected);
        let status = rec.get(plan.axes.len() + 1).and_then(Status::parse);
        match (index_ok && rec.len() == columns.len(), status) {
            (true, Some(status)) => {
                tally.add(
                    expected,
                    status,
                    rec.get(metric).and_then(|s| s.parse().ok()),
                );
            }
            _ => break,
        }
        end += len + 1;
        rows += 1;
    }
    (end, rows)
}

fn csv_line(fields: &[String]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields).expect("writing to memory");
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

impl Sink for ResultsWriter {
    fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
        for row in rows {
            self.out
                .write_all(csv_line(&record(&self.plan, row)).as_bytes())?;
            self.tally
                .add(row.index, row.status, row.summary.map(|s| s.max_pitch_rate));
        }
        // Hand the chunk to the OS now: a killed process then loses nothing already written.
        self.out.flush()
    }
}

impl ResultsWriter {
    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
