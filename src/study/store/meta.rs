//! sweep.json: what a results directory holds and how it was made, one typed [`SweepMeta`]
//! that is both written and read (its `spec` read back through the plan's own checks).

use super::{SWEEP_JSON, StoreError};
use crate::evaluate::Status;
use crate::study::plan::Plan;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Counts and the best point so far.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Tally {
    /// Points with status ok.
    pub ok: u64,
    /// Points with status invalid.
    pub invalid: u64,
    /// Points with status failed.
    pub failed: u64,
    /// Lowest value of the objective ([`OBJECTIVE`]) among ok points: (index, value).
    pub best: Option<(u64, f64)>,
}

impl Tally {
    pub(super) fn add(&mut self, index: u64, status: Status, objective: Option<f64>) {
        match status {
            Status::Ok => self.ok += 1,
            Status::Invalid => self.invalid += 1,
            Status::Failed => self.failed += 1,
        }
        if let Some(v) = objective.filter(|v| v.is_finite())
            && self.best.is_none_or(|(_, b)| v < b)
        {
            self.best = Some((index, v));
        }
    }

    /// Adds the counts of a later block of points (shards, in order).
    pub fn extend(&mut self, later: &Tally) {
        self.ok += later.ok;
        self.invalid += later.invalid;
        self.failed += later.failed;
        if let Some((i, v)) = later.best
            && self.best.is_none_or(|(_, b)| v < b)
        {
            self.best = Some((i, v));
        }
    }

    /// Points recorded.
    pub fn done(&self) -> u64 {
        self.ok + self.invalid + self.failed
    }
}

/// Whether a sweep directory's run is still going or finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunState {
    /// Started and not (yet) finished: a kill leaves it so.
    Running,
    /// Every point of the part is in results.csv.
    Complete,
}

/// sweep.json: what a directory holds and how it was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// Always "tipoff".
    pub tool: String,
    /// The tool's version.
    pub version: String,
    /// Hash of the resolved spec.
    pub fingerprint: String,
    /// The resolved spec: every parameter in force, every grid value.
    pub spec: Plan,
    /// Which points this directory holds: "all", or "K/N" for a shard.
    pub part: String,
    /// Running or complete.
    pub status: RunState,
    /// Points recorded, by status, and the best. (How long each run took is in runs.log, which
    /// is not shipped: sweep.json is the same bytes for the same spec on any machine.)
    pub counts: Tally,
    /// A sampling study's dispersion of the objective per design point (the whole of it, every
    /// metric, is summary.csv).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub summary: Option<StudySummary>,
}

/// The objective's dispersion over a sampling study's designs, as sweep.json carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudySummary {
    /// Where every metric's summary is.
    pub file: String,
    /// The metric summarised here.
    pub metric: String,
    /// Per design point.
    pub designs: Vec<DesignSummary>,
}

/// One design point's dispersion of the objective (None where no sample was ok).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSummary {
    /// The design point's index and its factors' values.
    pub design: u64,
    pub coordinates: std::collections::BTreeMap<String, f64>,
    /// Samples ok, invalid, failed.
    pub ok: u64,
    pub invalid: u64,
    pub failed: u64,
    /// Mean, sd and percentiles of the objective, with the p99's 95 % bootstrap interval.
    pub mean: Option<f64>,
    pub sd: Option<f64>,
    pub p50: Option<f64>,
    pub p95: Option<f64>,
    pub p99: Option<f64>,
    pub p99_interval: [Option<f64>; 2],
    /// Fraction of ok samples in which a shoe would pull off the rail.
    pub pull_off_fraction: Option<f64>,
}

impl SweepMeta {
    /// The metadata of `plan`'s `part` in state `status`, with its counts.
    pub fn new(plan: &Plan, part: String, status: RunState, counts: &Tally) -> Self {
        SweepMeta {
            tool: "tipoff".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            fingerprint: plan.fingerprint(),
            spec: plan.clone(),
            part,
            status,
            counts: counts.clone(),
            summary: None,
        }
    }

    /// Reads DIR/sweep.json; None when there is none.
    pub fn read(dir: &Path) -> Result<Option<SweepMeta>, StoreError> {
        let path = dir.join(SWEEP_JSON);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => {
                return Err(StoreError::Io {
                    path: path.display().to_string(),
                    source,
                });
            }
        };
        let de = &mut serde_json::Deserializer::from_str(&text);
        serde_path_to_error::deserialize(de)
            .map(Some)
            .map_err(|e| StoreError::Corrupt {
                path: path.display().to_string(),
                message: format!(
                    "{}: {}; the file is kept as it is: repair it, or run the spec again into \
                     another directory with --out",
                    crate::text::json_path(&e.path().to_string()),
                    crate::text::without_location(e.inner())
                ),
            })
    }

    /// Writes DIR/sweep.json atomically (written aside, then renamed into place), so it is
    /// never half-written.
    pub fn write(&self, dir: &Path) -> Result<(), StoreError> {
        let text = serde_json::to_string_pretty(self).expect("metadata serializes") + "\n";
        super::replace(&dir.join(SWEEP_JSON), text.as_bytes())
    }
}

/// Refuses a directory whose sweep.json records another spec: finished results of a different
/// spec are never overwritten.
pub fn ensure_same_spec(dir: &Path, plan: &Plan) -> Result<Option<SweepMeta>, StoreError> {
    let meta = SweepMeta::read(dir)?;
    if let Some(m) = &meta
        && !plan.fingerprints().contains(&m.fingerprint)
    {
        return Err(StoreError::OtherSpec {
            dir: dir.display().to_string(),
            name: m.spec.name().to_string(),
            found: m.fingerprint.clone(),
            expected: plan.fingerprint(),
        });
    }
    Ok(meta)
}
