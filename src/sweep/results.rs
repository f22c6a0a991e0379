//! The layout of a results directory, owned here and nowhere else: the file names, the shard
//! directory names, the column schema of results.csv (written by [`super::store`], read back by
//! [`super::table`] and verified by [`super::merge`], always by column name), and sweep.json as
//! one typed [`SweepMeta`] that is both written and read. A new column — a metric, a sample
//! index, a sampled value — is a change to [`Schema::of`] alone.

use super::plan::Plan;
use super::runner::Row;
use super::store::{StoreError, Tally};
use crate::model::{ParamDef, param};
use crate::response::{METRICS, MetricDef};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The results table of a sweep directory.
pub const RESULTS_CSV: &str = "results.csv";
/// The resolved spec, counts and timing of a sweep directory.
pub const SWEEP_JSON: &str = "sweep.json";
/// One line per finished run: what a resume kept and what it computed, and how long it took
/// (untracked: timings belong to the machine, not to the results).
pub const RUNS_LOG: &str = "runs.log";

/// The directory of shard `k` of `n` inside a sweep directory.
pub fn shard_dir(dir: &Path, k: u64, n: u64) -> PathBuf {
    dir.join(format!("shard-{k}-of-{n}"))
}

/// The (k, n) of a shard directory's name, if it is one.
pub fn parse_shard_dir(name: &str) -> Option<(u64, u64)> {
    let (k, n) = name.strip_prefix("shard-")?.split_once("-of-")?;
    Some((k.parse().ok()?, n.parse().ok()?))
}

/// The `part` recorded in sweep.json: "all", or "K/N" for a shard.
pub fn part_name(shard: Option<(u64, u64)>) -> String {
    match shard {
        None => "all".into(),
        Some((k, n)) => format!("{k}/{n}"),
    }
}

/// What a column of results.csv holds.
#[derive(Debug, Clone, Copy)]
pub enum Column {
    /// The point's index in the plan.
    Index,
    /// The value of the plan's factor k (an axis of the grid).
    Factor(usize),
    /// ok, invalid or failed.
    Status,
    /// Why a point is not ok.
    Reason,
    /// A metric from the metric table (empty unless ok).
    Metric(&'static MetricDef),
    /// A parameter in force at the point (from the parameter table).
    Param(&'static ParamDef),
}

/// The columns of a plan's results.csv, in file order, with their names.
#[derive(Debug, Clone)]
pub struct Schema {
    columns: Vec<(String, Column)>,
    /// The grid's axes (the first factors), which write their own fields (a motor's name).
    axes: Vec<super::Axis>,
}

/// Parameters written beside the metrics: d1 follows d when the spec sets `cg_fraction`.
const PARAM_COLUMNS: [&str; 1] = ["d1"];

impl Schema {
    /// The schema of `plan`'s results: index, the factors, status, reason, the metrics the
    /// plan's setup measures, the parameter columns, then the rigid comparisons.
    pub fn of(plan: &Plan) -> Schema {
        let mut columns = vec![("index".to_string(), Column::Index)];
        for (k, name) in plan.factors().enumerate() {
            columns.push((name.to_string(), Column::Factor(k)));
        }
        columns.push(("status".into(), Column::Status));
        columns.push(("reason".into(), Column::Reason));
        let both = plan.guideway == super::spec::GuidewayChoice::Both;
        let metric = |m: &'static MetricDef| (m.name.to_string(), Column::Metric(m));
        columns.extend(METRICS.iter().filter(|m| !m.needs_rigid).map(metric));
        // A parameter column already written as a factor (a d1 axis, an uncertain d1) is not
        // written twice.
        for name in PARAM_COLUMNS
            .iter()
            .filter(|n| !plan.factors().any(|f| f == **n))
        {
            let def = param(name).expect("a parameter of the table");
            columns.push((name.to_string(), Column::Param(def)));
        }
        if both {
            columns.extend(METRICS.iter().filter(|m| m.needs_rigid).map(metric));
        }
        Schema {
            columns,
            axes: plan.grid.axes.clone(),
        }
    }

    /// The column names, in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|(n, _)| n.as_str())
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there are no columns (never, for a plan's schema).
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// The header line, with its newline.
    pub fn header_line(&self) -> String {
        csv_line(self.names())
    }

    /// One row as a line of results.csv, with its newline.
    pub fn line(&self, row: &Row) -> String {
        let fields = self.columns.iter().map(|(_, c)| match c {
            Column::Index => row.index.to_string(),
            Column::Factor(k) => match self.axes.get(*k) {
                Some(a) => a.field(row.coords[*k]),
                None => row.coords[*k].to_string(),
            },
            Column::Status => row.status.name().to_string(),
            Column::Reason => row.reason.replace(['\n', '\r'], " "),
            Column::Metric(m) => row
                .measured
                .as_ref()
                .and_then(|x| (m.get)(x))
                .map(|v| v.to_string())
                .unwrap_or_default(),
            Column::Param(p) => (p.get)(&row.params).to_string(),
        });
        csv_line(fields)
    }

    /// Compares a header found on disk with this schema: None if equal, else what differs.
    pub fn header_difference(&self, found: &[String]) -> Option<String> {
        let want: Vec<&str> = self.names().collect();
        if let Some(k) = (0..want.len().min(found.len())).find(|&k| want[k] != found[k]) {
            return Some(format!(
                "column {} is `{}` where this spec writes `{}`",
                k + 1,
                found[k],
                want[k]
            ));
        }
        (want.len() != found.len()).then(|| {
            format!(
                "it has {} columns where this spec writes {} ({})",
                found.len(),
                want.len(),
                want.join(",")
            )
        })
    }
}

/// Fields as one CSV line with a `\n` terminator.
pub(crate) fn csv_line<S: AsRef<[u8]>>(fields: impl IntoIterator<Item = S>) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields).expect("writing to memory");
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields")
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
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| StoreError::Corrupt {
                path: path.display().to_string(),
                message: format!(
                    "not a sweep.json this version of tipoff reads ({e}); it is kept: \
                     choose another directory with --out, or remove it yourself"
                ),
            })
    }

    /// Writes DIR/sweep.json atomically (write aside, then rename), so it is never half-written.
    pub fn write(&self, dir: &Path) -> Result<(), StoreError> {
        let path = dir.join(SWEEP_JSON);
        let tmp = dir.join(".sweep.json.tmp");
        let text = serde_json::to_string_pretty(self).expect("metadata serializes") + "\n";
        let io = |p: &Path| {
            let p = p.display().to_string();
            move |source| StoreError::Io { path: p, source }
        };
        std::fs::write(&tmp, text).map_err(io(&tmp))?;
        std::fs::rename(&tmp, &path).map_err(io(&path))
    }
}

/// Refuses a directory whose sweep.json records another spec: finished results of a different
/// spec are never overwritten.
pub fn ensure_same_spec(dir: &Path, fingerprint: &str) -> Result<Option<SweepMeta>, StoreError> {
    let meta = SweepMeta::read(dir)?;
    if let Some(m) = &meta
        && m.fingerprint != fingerprint
    {
        return Err(StoreError::OtherSpec {
            dir: dir.display().to_string(),
            name: m.spec.name.clone(),
            found: m.fingerprint.clone(),
            expected: fingerprint.to_string(),
        });
    }
    Ok(meta)
}
