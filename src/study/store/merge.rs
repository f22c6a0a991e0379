//! Joining the shards of a sweep (`tipoff sweep --shard K/N`, one per Slurm array task) into the
//! results an unsharded run writes. Shards are contiguous blocks of grid indices, so their rows
//! concatenate, in shard order, into the exact bytes of a single-process results.csv.

use super::meta::ensure_same_spec;
use super::writer::scan;
use super::{
    RESULTS_CSV, RunState, SWEEP_JSON, StoreError, SweepMeta, Tally, parse_shard_dir, part_name,
};
use crate::study::plan::Plan;
use crate::study::run::shard_range;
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
    pub tally: Tally,
}

fn shard_dirs(dir: &Path) -> Result<Vec<(u64, u64, PathBuf)>, MergeError> {
    let entries = std::fs::read_dir(dir).map_err(|source| StoreError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut out: Vec<(u64, u64, PathBuf)> = entries
        .flatten()
        .filter_map(|e| {
            let (k, n) = parse_shard_dir(&e.file_name().to_string_lossy())?;
            Some((k, n, e.path()))
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Merges DIR/shard-K-of-N/ into DIR/results.csv and DIR/sweep.json. The shards are only read:
/// a merge that fails, at any point, leaves every shard exactly as it was.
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
    let read_meta = |p: &Path| -> Result<SweepMeta, MergeError> {
        SweepMeta::read(p)?.ok_or_else(|| {
            fail(format!(
                "{} is missing: that shard has not started",
                p.join(SWEEP_JSON).display()
            ))
        })
    };
    let plan = read_meta(&shards[0].2)?.spec;
    let (fingerprint, accepted) = (plan.fingerprint(), plan.fingerprints());
    let mut tally = Tally::default();
    for (k, _, path) in &shards {
        let meta = read_meta(path)?;
        if !accepted.contains(&meta.fingerprint) {
            return Err(fail(format!(
                "shard {k}/{n} was written by a different spec or tipoff version (fingerprint {}, expected {fingerprint})",
                meta.fingerprint
            )));
        }
        let range = shard_range(plan.points(), *k, n);
        let scanned = scan(&path.join(RESULTS_CSV), &plan, range.clone())?;
        let want = range.end - range.start;
        if scanned.rows != want || scanned.torn || meta.status != RunState::Complete {
            return Err(fail(format!(
                "shard {k}/{n} is incomplete ({} of {want} rows): finish it with tipoff sweep SPEC --out DIR --shard {k}/{n} --resume",
                scanned.rows
            )));
        }
        tally.extend(&scanned.tally);
    }
    ensure_same_spec(dir, &plan)?;
    // Header once, then each shard's rows in order; written aside and renamed into place.
    let mut out = Vec::new();
    for (i, (_, _, path)) in shards.iter().enumerate() {
        let p = path.join(RESULTS_CSV);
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
    let results = dir.join(RESULTS_CSV);
    super::replace(&results, &out)?;
    SweepMeta::new(&plan, part_name(None), RunState::Complete, &tally).write(dir)?;
    Ok(Merged {
        tally,
        plan,
        shards: n,
        results,
    })
}
