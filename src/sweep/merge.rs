//! Joining the shards of a sweep (`tipoff sweep --shard K/N`, one per Slurm array task) into the
//! results an unsharded run writes. Shards are contiguous blocks of grid indices, so their rows
//! concatenate, in shard order, into the exact bytes of a single-process results.csv.

use super::exec::shard_range;
use super::plan::Plan;
use super::store::{ResultsWriter, StoreError, SweepMeta, ensure_same_spec, write_meta};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why shards cannot be merged.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MergeError {
    /// Reading or writing failed.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The shards are not all there, not complete, or not of one spec.
    #[error("{dir}: {message}")]
    Shards {
        /// The sweep directory.
        dir: String,
        /// What is missing or wrong, and how to fix it.
        message: String,
    },
}

/// What a merge produced.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The sweep's plan, rebuilt from the shards' sweep.json.
    pub plan: Plan,
    /// Number of shards joined.
    pub shards: u64,
    /// The merged results file.
    pub results: PathBuf,
    /// Counts over all rows.
    pub tally: super::Tally,
}

fn shard_dirs(dir: &Path) -> Result<Vec<(u64, u64, PathBuf)>, MergeError> {
    let entries = std::fs::read_dir(dir).map_err(|source| StoreError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut out = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let parsed = name
            .strip_prefix("shard-")
            .and_then(|r| r.split_once("-of-"))
            .and_then(|(k, n)| Some((k.parse::<u64>().ok()?, n.parse::<u64>().ok()?)));
        if let Some((k, n)) = parsed {
            out.push((k, n, e.path()));
        }
    }
    out.sort();
    Ok(out)
}

/// Merges DIR/shard-K-of-N/ into DIR/results.csv and DIR/sweep.json.
pub fn merge(dir: &Path) -> Result<Merged, MergeError> {
    let fail = |message: String| MergeError::Shards {
        dir: dir.display().to_string(),
        message,
    };
    let shards = shard_dirs(dir)?;
    let Some(&(_, n, _)) = shards.first() else {
        return Err(fail("no shard directories (DIR/shard-K-of-N/, written by tipoff sweep SPEC --out DIR --shard K/N)".into()));
    };
    if let Some((k, other, _)) = shards.iter().find(|s| s.1 != n) {
        return Err(fail(format!(
            "shards of different splits: shard-{k}-of-{other} beside shards of {n}; remove the stale ones"
        )));
    }
    let missing: Vec<String> = (0..n)
        .filter(|k| !shards.iter().any(|s| s.0 == *k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(fail(format!(
            "missing shards {}: run tipoff sweep SPEC --out DIR --shard K/N for each",
            missing.join(", ")
        )));
    }
    // One spec for all: the first shard's plan, checked against every shard's fingerprint.
    let read_meta = |p: &Path| -> Result<serde_json::Value, MergeError> {
        let path = p.join("sweep.json");
        let text = std::fs::read_to_string(&path).map_err(|source| StoreError::Io {
            path: path.display().to_string(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|e| fail(format!("{}: not JSON: {e}", path.display())))
    };
    let first = read_meta(&shards[0].2)?;
    let plan: Plan = serde_json::from_value(first["spec"].clone()).map_err(|e| {
        fail(format!(
            "{}: spec: {e}",
            shards[0].2.join("sweep.json").display()
        ))
    })?;
    let fingerprint = plan.fingerprint();
    let mut wall = 0.0;
    for (k, _, path) in &shards {
        let meta = read_meta(path)?;
        if meta["fingerprint"].as_str() != Some(fingerprint.as_str()) {
            return Err(fail(format!(
                "shard {k}/{n} was written by a different spec or tipoff version (fingerprint {}, expected {fingerprint})",
                meta["fingerprint"].as_str().unwrap_or("none")
            )));
        }
        let range = shard_range(plan.points, *k, n);
        let (_, kept) = ResultsWriter::open(path, "results.csv", &plan, range.clone(), true)?;
        let want = range.end - range.start;
        if kept != want || meta["status"] != "complete" {
            return Err(fail(format!(
                "shard {k}/{n} is incomplete ({kept} of {want} rows): finish it with tipoff sweep SPEC --out DIR --shard {k}/{n} --resume"
            )));
        }
        wall += meta["wall_time_s"].as_f64().unwrap_or(0.0);
    }
    ensure_same_spec(dir, &fingerprint)?;
    // Header once, then each shard's rows in order; written aside and renamed into place.
    let tmp = dir.join(".results.csv.tmp");
    let mut out = Vec::new();
    for (i, (_, _, path)) in shards.iter().enumerate() {
        let p = path.join("results.csv");
        let text = std::fs::read(&p).map_err(|source| StoreError::Io {
            path: p.display().to_string(),
            source,
        })?;
        let body = text
            .iter()
            .position(|&b| b == b'\n')
            .map_or(text.len(), |h| h + 1);
        out.extend_from_slice(if i == 0 { &text } else { &text[body..] });
    }
    let io = |p: &Path| {
        let p = p.display().to_string();
        move |source| StoreError::Io { path: p, source }
    };
    std::fs::write(&tmp, &out).map_err(io(&tmp))?;
    let results = dir.join("results.csv");
    std::fs::rename(&tmp, &results).map_err(io(&results))?;
    let (writer, kept) = ResultsWriter::open(dir, "results.csv", &plan, 0..plan.points, true)?;
    debug_assert_eq!(kept, plan.points);
    let meta = SweepMeta {
        tool: "tipoff",
        version: env!("CARGO_PKG_VERSION"),
        fingerprint,
        spec: &plan,
        part: "all".into(),
        status: "complete",
        counts: &writer.tally,
        wall_time_s: wall,
        points_per_second: if wall > 0.0 {
            plan.points as f64 / wall
        } else {
            0.0
        },
    };
    write_meta(dir, &meta)?;
    Ok(Merged {
        tally: writer.tally.clone(),
        plan,
        shards: n,
        results,
    })
}
