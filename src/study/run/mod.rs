//! Running a study: one run from start to end ([`execute`]: open the directory, run what is
//! missing on a pool of threads ([`pool`]), keep sweep.json current, show progress), what a run
//! will cost before it starts ([`estimate`]), and the Slurm scripts that split it across a
//! cluster ([`slurm`]). The CLI's `sweep` is a thin call to [`execute`].

pub mod estimate;
pub mod pool;
pub mod slurm;

pub use pool::{Row, Sink, chunk_size, run};

use crate::evaluate::Evaluator;
use crate::study::plan::Plan;
use crate::study::store::{
    Existing, RUNS_LOG, ResultsWriter, RunState, StoreError, SweepMeta, Tally, part_name, shard_dir,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::time::Instant;

/// How to run a plan.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// The results directory.
    pub dir: PathBuf,
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// What to do with rows of this spec already in the directory: refuse (the default), keep
    /// them and run only the missing points, or start over.
    pub existing: Existing,
    /// Draw a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
    /// Run only shard K of N: (K, N).
    pub shard: Option<(u64, u64)>,
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// All rows now in the results file, by status, with the best.
    pub tally: Tally,
    /// Points computed by this run (not kept from before).
    pub computed: u64,
    /// Wall time of this run, s.
    pub wall_time_s: f64,
    /// The results file.
    pub results: PathBuf,
}

/// The grid indices of shard k of n: a contiguous block, so shards concatenate in grid order.
pub fn shard_range(points: u64, k: u64, n: u64) -> std::ops::Range<u64> {
    let at = |k: u64| ((points as u128 * k as u128) / n as u128) as u64;
    at(k)..at(k + 1)
}

/// The directory part a run writes: DIR itself, or DIR/shard-K-of-N.
pub fn part_dir(cfg: &RunConfig) -> PathBuf {
    match cfg.shard {
        None => cfg.dir.clone(),
        Some((k, n)) => shard_dir(&cfg.dir, k, n),
    }
}

/// A pool of `threads` workers: what a run computes on, and what its charts and page are drawn
/// on after it (`--threads 1` means one core throughout).
pub fn pool(threads: usize) -> Result<rayon::ThreadPool, StoreError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| StoreError::Io {
            path: "thread pool".into(),
            source: std::io::Error::other(e),
        })
}

/// Runs `plan` as `cfg` says, with `eval` simulating each point.
pub fn execute<E: Evaluator>(
    plan: &Plan,
    cfg: &RunConfig,
    eval: &E,
) -> Result<Outcome, StoreError> {
    execute_with(plan, cfg, eval, |_, _| Ok(()))
}

/// [`execute`], telling `watch` after every chunk of rows written how many of the part's rows
/// are done and how many it holds; an error from `watch` stops the run there (its rows kept, as
/// after a kill, so a resume goes on from them).
pub fn execute_with<E: Evaluator>(
    plan: &Plan,
    cfg: &RunConfig,
    eval: &E,
    mut watch: impl FnMut(u64, u64) -> std::io::Result<()>,
) -> Result<Outcome, StoreError> {
    let range = match cfg.shard {
        None => 0..plan.points(),
        Some((k, n)) => shard_range(plan.points(), k, n),
    };
    let part = part_name(cfg.shard);
    let dir = part_dir(cfg);
    let pool = pool(cfg.threads)?;
    let (mut writer, kept) = ResultsWriter::open(&dir, plan, range.clone(), cfg.existing)?;
    if cfg.existing != Existing::Resume {
        // A fresh start: the history of earlier runs no longer describes these rows.
        let _ = std::fs::remove_file(dir.join(RUNS_LOG));
    }
    let save =
        |status, tally: &Tally| SweepMeta::new(plan, part.clone(), status, tally).write(&dir);
    save(RunState::Running, &writer.tally)?;
    let total = range.end - range.start;
    let bar = if cfg.progress {
        ProgressBar::new(total)
    } else {
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} points  {rate}  ETA {eta}")
            .expect("a valid template")
            .with_key(
                "rate",
                |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.0} points/s", s.per_sec());
                },
            ),
    );
    bar.set_position(kept);
    let start = Instant::now();
    let todo = range.start + kept..range.end;
    let computed = todo.end - todo.start;
    let path = writer.path().to_path_buf();
    let mut watched = Watched {
        sink: &mut writer,
        done: kept,
        total,
        watch: &mut watch,
    };
    run(plan, todo, eval, &pool, &mut watched, |n| bar.inc(n)).map_err(|source| {
        StoreError::Io {
            path: path.display().to_string(),
            source,
        }
    })?;
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    save(RunState::Complete, &writer.tally)?;
    // One line per finished run: what a resume kept and what it computed.
    let log = dir.join(RUNS_LOG);
    let line = serde_json::json!({"part": part, "kept": kept, "computed": computed, "threads": cfg.threads, "wall_time_s": wall, "points_per_second": computed as f64 / wall.max(1e-9)});
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log)
        .map_err(|source| StoreError::Io {
            path: log.display().to_string(),
            source,
        })?;
    std::io::Write::write_all(&mut f, format!("{line}\n").as_bytes()).map_err(|source| {
        StoreError::Io {
            path: log.display().to_string(),
            source,
        }
    })?;
    Ok(Outcome {
        tally: writer.tally.clone(),
        computed,
        wall_time_s: wall,
        results: path,
    })
}

/// A sink that tells its watcher how far the run is after every chunk it has written.
struct Watched<'a, S, W> {
    sink: &'a mut S,
    done: u64,
    total: u64,
    watch: &'a mut W,
}

impl<S: Sink, W: FnMut(u64, u64) -> std::io::Result<()>> Sink for Watched<'_, S, W> {
    fn write(&mut self, rows: &[Row]) -> std::io::Result<()> {
        self.sink.write(rows)?;
        self.done += rows.len() as u64;
        (self.watch)(self.done, self.total)
    }
}

/// Parses `K/N` (0 ≤ K < N).
pub fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let bad = || format!("--shard {text}: expected K/N with 0 <= K < N, e.g. --shard 0/4");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (u64, u64) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_grid_in_order() {
        for (points, n) in [(10, 3), (7, 7), (3, 5), (1_000_003, 16)] {
            let ranges: Vec<_> = (0..n).map(|k| shard_range(points, k, n)).collect();
            assert_eq!(ranges[0].start, 0);
            assert_eq!(ranges[n as usize - 1].end, points);
            assert!(ranges.windows(2).all(|w| w[0].end == w[1].start));
            let sizes: Vec<u64> = ranges.iter().map(|r| r.end - r.start).collect();
            assert!(
                sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1,
                "{sizes:?}"
            );
        }
    }

    /// A watcher told of every chunk can stop the run there: the rows written are kept, and a
    /// resume computes only the rest.
    #[test]
    fn a_watch_that_stops_the_run_keeps_its_rows() {
        let chunk = chunk_size(1);
        let n = chunk + 36;
        let spec = format!(
            r#"{{"name": "w", "base": {{"N": 1, "dt": 1e-3}},
                 "axes": {{"L": {{"from": 6, "to": 12, "count": {n}}}}}}}"#
        );
        let plan = Plan::from_str(&spec, "w.json", 10_000).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let cfg = RunConfig {
            dir: dir.path().into(),
            threads: 1,
            existing: Existing::Refuse,
            progress: false,
            shard: None,
        };
        let mut seen = Vec::new();
        let stopped = execute_with(&plan, &cfg, &crate::evaluate::Engine, |done, total| {
            seen.push((done, total));
            Err(std::io::ErrorKind::Interrupted.into())
        });
        assert!(matches!(stopped, Err(StoreError::Io { .. })));
        assert_eq!(seen, [(chunk, n)]);
        let cfg = RunConfig {
            existing: Existing::Resume,
            ..cfg
        };
        seen.clear();
        let done = execute_with(&plan, &cfg, &crate::evaluate::Engine, |done, total| {
            seen.push((done, total));
            Ok(())
        })
        .unwrap();
        assert_eq!((done.computed, done.tally.ok, seen), (36, n, vec![(n, n)]));
    }

    #[test]
    fn shard_syntax() {
        assert_eq!(parse_shard("2/4"), Ok((2, 4)));
        for bad in ["4/4", "1", "a/3", "1/0", "-1/3"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
