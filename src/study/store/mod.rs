//! The results directory, owned here and nowhere else: every file name in it, the shard
//! directories, and one module per file — results.csv's columns ([`schema`]), writing it
//! ([`writer`]) and reading it back ([`reader`]), sweep.json ([`meta`]), the analyses' files
//! ([`summary`], [`nominal`], [`sensitivity`]), joining shards ([`merge`]) — and `simulate`'s
//! history directory ([`history`]). What is read back passes the checks it passed when written.

pub mod comparison;
pub mod history;
pub mod merge;
pub mod meta;
pub mod nominal;
pub mod reader;
pub mod schema;
pub mod sensitivity;
pub mod summary;
pub mod writer;

pub use meta::{RunState, SweepMeta, Tally};
pub use reader::{ResultRow, ResultsTable, TableError};
pub use writer::{Existing, ResultsWriter};

use std::path::{Path, PathBuf};
use thiserror::Error;

/// The results table of a sweep directory.
pub const RESULTS_CSV: &str = "results.csv";
/// The resolved spec and counts of a sweep directory.
pub const SWEEP_JSON: &str = "sweep.json";
/// One line per finished run: what a resume kept and what it computed, and how long it took
/// (untracked: timings belong to the machine, not to the results).
pub const RUNS_LOG: &str = "runs.log";
/// A sampling study's dispersion per design and metric.
pub const SUMMARY_CSV: &str = "summary.csv";
/// A sampling study's designs run once at the base values.
pub const NOMINAL_CSV: &str = "nominal.csv";
/// A Sobol study's indices per design and metric.
pub const SENSITIVITY_JSON: &str = "sensitivity.json";
/// A comparison of two sweeps (`tipoff compare --out DIR`).
pub const COMPARISON_JSON: &str = "comparison.json";
/// The answer to the plain `tipoff optimum DIR` (other questions name their own file).
pub const OPTIMUM: &str = "optimum";

/// The records a results directory keeps that nothing can recompute from the others, or that
/// say what its rows are: no other command writes over them, whatever it is told.
pub const RECORDS: [&str; 6] = [
    RESULTS_CSV,
    SWEEP_JSON,
    RUNS_LOG,
    SUMMARY_CSV,
    NOMINAL_CSV,
    SENSITIVITY_JSON,
];

/// The file (without extension) a chart of a results directory is saved as: `max_pitch_rate-
/// contour`, `max_pitch_rate-p99-contour` for a statistic, `max_pitch_rate-vs-d`.
pub fn chart_stem(metric: &str, stat: Option<&str>, what: &str) -> String {
    match stat {
        None => format!("{metric}-{what}"),
        Some(s) => format!("{metric}-{s}-{what}"),
    }
}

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

/// Whether `dir` is a sweep's results directory (it holds a sweep.json).
pub fn is_results_dir(dir: &Path) -> bool {
    dir.join(SWEEP_JSON).is_file()
}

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
    /// A results file whose columns are not this spec's.
    #[error(
        "{path}: its header does not match this spec: {difference}; the file is kept as it is: \
         choose another directory with --out, or remove the file yourself to start afresh"
    )]
    Header {
        /// The file.
        path: String,
        /// What differs.
        difference: String,
    },
    /// The directory holds rows of this same spec, and the run was told neither to keep them
    /// nor to discard them.
    #[error(
        "{dir} already holds {rows} of the {total} rows of this sweep{state}; they are kept: give \
         --resume to {resume}, or --force to discard them and start over"
    )]
    Existing {
        /// The directory.
        dir: String,
        /// Complete rows in its results file.
        rows: u64,
        /// Rows the part holds when finished.
        total: u64,
        /// ", finished" or ", unfinished".
        state: &'static str,
        /// What a resume would do.
        resume: String,
    },
    /// A file or directory that is not this command's to write over.
    #[error("{path} {what}; it is kept: {how}")]
    Kept {
        /// The file or directory.
        path: String,
        /// What it is.
        what: String,
        /// How to proceed.
        how: String,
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

/// Replaces `path` with `bytes` atomically: written to a temporary file beside it, then
/// persisted over it, so a reader never sees it half-written and a failure leaves it as it was.
pub fn replace(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    use std::io::Write;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut builder = tempfile::Builder::new();
    // Readable as any file the user writes (rw-r--r-- less the umask), not private to its owner
    // as a temporary file is.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(io(dir))?;
    tmp.write_all(bytes).map_err(io(tmp.path()))?;
    tmp.persist(path).map_err(|e| StoreError::Io {
        path: path.display().to_string(),
        source: e.error,
    })?;
    Ok(())
}

/// The design index written in a field of a file's line `line`, checked against a study of
/// `designs` design points.
pub(crate) fn design_field(text: &str, designs: u64, line: usize) -> Result<u64, String> {
    text.parse::<u64>()
        .ok()
        .filter(|&d| d < designs)
        .ok_or_else(|| {
            format!(
                "line {line}: design `{text}` is not one of the study's {designs} design points"
            )
        })
}

/// Fields as one CSV line with a `\n` terminator (a header, or a one-off record).
pub(crate) fn csv_line<S: AsRef<[u8]>>(fields: impl IntoIterator<Item = S>) -> String {
    let mut w = csv_writer(Vec::new());
    w.write_record(fields).expect("writing to memory");
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

/// The CSV writer every file of a results directory is written with (`\n` line ends).
pub(crate) fn csv_writer<W: std::io::Write>(out: W) -> csv::Writer<W> {
    csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(out)
}
