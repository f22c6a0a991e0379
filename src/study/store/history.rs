//! A single run's time history on disk: the CSV of `simulate --out`, and the directory of
//! `simulate --plot` (both guideways' histories, their summaries, the charts). Nothing here
//! writes over a file it did not write for the same run unless told to: not into a sweep's
//! results directory, not over a history of another run.

use super::{RECORDS, SWEEP_JSON, StoreError, is_results_dir};
use crate::response::History;
use std::path::{Path, PathBuf};

/// What a history directory holds besides its charts: one history per guideway and the summary
/// that records which run they are.
pub const HISTORY_FILES: [&str; 3] = ["history-elastic.csv", "history-rigid.csv", "summary.json"];
/// The summary of a history directory (what run it holds).
pub const HISTORY_SUMMARY: &str = "summary.json";
/// The chart stems a history directory may hold.
pub const HISTORY_CHARTS: [&str; 2] = ["time-history", "rail"];

/// May `path` be written as a time history? Not inside a sweep's results directory, and not
/// over an existing file, unless `force`; and never over one of a results directory's
/// [`RECORDS`] (its rows, say), which `force` lets a history sit beside, not replace.
pub fn check_file(path: &Path, force: bool) -> Result<(), StoreError> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let results = dir.filter(|d| is_results_dir(d));
    let name = path.file_name().and_then(|n| n.to_str());
    if let Some(name) = name.filter(|n| results.is_some() && RECORDS.contains(n)) {
        return Err(StoreError::Kept {
            path: path.display().to_string(),
            what: format!("is the sweep's own {name}, which nothing else writes over"),
            how: "write the history under another name (--force only lets it sit beside the \
                  sweep's files)"
                .into(),
        });
    }
    if force {
        return Ok(());
    }
    if let Some(d) = results {
        return Err(StoreError::Kept {
            path: path.display().to_string(),
            what: format!(
                "is in a sweep's results directory ({} is there)",
                d.join(SWEEP_JSON).display()
            ),
            how: "write the history elsewhere, or give --force to write there anyway".into(),
        });
    }
    if path.exists() {
        return Err(StoreError::Kept {
            path: path.display().to_string(),
            what: "exists".into(),
            how: "give --force to replace it, or another path".into(),
        });
    }
    Ok(())
}

/// May the time histories of the run `job` (see [`job_id`]) be drawn into `dir`? Not into a
/// sweep's results directory, and not over the histories of another run, unless `force`;
/// histories of this same run are simply redrawn.
pub fn check_dir(dir: &Path, job: &str, force: bool) -> Result<(), StoreError> {
    if force {
        return Ok(());
    }
    if is_results_dir(dir) {
        return Err(StoreError::Kept {
            path: dir.display().to_string(),
            what: "is a sweep's results directory (it holds sweep.json)".into(),
            how: "draw the histories into a directory of their own, or give --force".into(),
        });
    }
    let ours = std::fs::read_to_string(dir.join(HISTORY_SUMMARY))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v.get("run").and_then(|r| r.as_str()) == Some(job));
    let present: Vec<PathBuf> = written_files(dir)
        .into_iter()
        .filter(|p| p.exists())
        .collect();
    if !ours && !present.is_empty() {
        return Err(StoreError::Kept {
            path: dir.display().to_string(),
            what: format!(
                "holds the time history of another run ({})",
                present
                    .iter()
                    .filter_map(|p| p.file_name())
                    .map(|n| n.to_string_lossy())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            how: "give --force to replace it, or another --plot DIR".into(),
        });
    }
    Ok(())
}

/// Every file a history directory's drawing may write.
fn written_files(dir: &Path) -> Vec<PathBuf> {
    let mut f: Vec<PathBuf> = HISTORY_FILES.iter().map(|n| dir.join(n)).collect();
    for stem in HISTORY_CHARTS {
        for ext in ["png", "svg"] {
            f.push(dir.join(format!("{stem}.{ext}")));
        }
    }
    f
}

/// An identifier of a run: everything that determines its histories, hashed (a history
/// directory's summary records it, so the same run may redraw its own files).
pub fn job_id(record: &serde_json::Value) -> String {
    crate::study::plan::hash(&record.to_string())
}

/// Writes every `stride`-th row of a time history as CSV with a header row (the first and
/// last rows and both rows at t_F always).
pub fn write_history(path: &Path, history: &History, stride: usize) -> Result<(), StoreError> {
    let io = |e: std::io::Error| StoreError::Io {
        path: path.display().to_string(),
        source: e,
    };
    let stride = stride.max(1);
    let file = std::fs::File::create(path).map_err(io)?;
    let mut w = super::csv_writer(std::io::BufWriter::new(file));
    w.write_record(history.columns())
        .map_err(|e| io(e.into()))?;
    let last = history.samples.len().saturating_sub(1);
    let mut prev_phase = None;
    for (i, s) in history.samples.iter().enumerate() {
        let switch = prev_phase.is_some_and(|p| p != s.phase)
            || history
                .samples
                .get(i + 1)
                .is_some_and(|n| n.phase != s.phase);
        prev_phase = Some(s.phase);
        if i % stride == 0 || i == last || switch {
            w.write_record(history.record(i))
                .map_err(|e| io(e.into()))?;
        }
    }
    w.flush().map_err(io)
}

/// A history directory's summary.json as read back: the run's parameters and convention, and
/// each guideway's summary by metric.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistorySummary {
    /// Every parameter in force.
    pub params: crate::model::Params,
    /// The convention it ran in.
    pub conventions: crate::model::Conventions,
    /// "elastic" and "rigid": each a summary, by name (a count or a value; None where absent).
    pub summary:
        std::collections::BTreeMap<String, std::collections::BTreeMap<String, Option<f64>>>,
    /// Which run the directory holds.
    pub run: String,
}

/// Reads DIR/summary.json of a history directory, its parameters validated.
pub fn read_summary(dir: &Path) -> Result<HistorySummary, StoreError> {
    let path = dir.join(HISTORY_SUMMARY);
    let corrupt = |message: String| StoreError::Corrupt {
        path: path.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|source| StoreError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    let s: HistorySummary = serde_path_to_error::deserialize(de).map_err(|e| {
        corrupt(format!(
            "{}: {}",
            crate::text::json_path(&e.path().to_string()),
            crate::text::without_location(e.inner())
        ))
    })?;
    s.params
        .validate()
        .map_err(|e| corrupt(format!("$.params: {e}")))?;
    Ok(s)
}
