//! `tipoff merge` and `tipoff slurm`: sweeps split across a cluster's job array.

use crate::evaluate::Engine;
use crate::response::OBJECTIVE;
use crate::study::run::slurm::{SlurmJob, array_script, merge_script, parse_duration};
use crate::study::store::merge::merge;
use crate::study::{DEFAULT_MAX_POINTS, Plan};
use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The sweep directory holding shard-K-of-N/ subdirectories.
    dir: PathBuf,
}

pub fn run_merge(args: MergeArgs) -> anyhow::Result<i32> {
    let merged = merge(&args.dir)?;
    let finished = crate::study::analysis::finish(&args.dir, OBJECTIVE.name, &Engine)?;
    for (what, p) in &finished.analyses {
        println!("{what}: {}", p.display());
    }
    let t = &merged.tally;
    println!(
        "{}: merged {} shards, {} ({} ok, {} invalid, {} failed)",
        merged.results.display(),
        merged.shards,
        crate::text::count(t.done(), "point", "points"),
        t.ok,
        t.invalid,
        t.failed
    );
    for c in finished.charts {
        println!("chart: {}", c.display());
    }
    super::report::refresh(&args.dir, false);
    Ok(if t.failed > 0 { 1 } else { 0 })
}

#[derive(Debug, clap::Args)]
pub struct SlurmArgs {
    /// The sweep spec (JSON).
    spec: PathBuf,
    /// Number of array tasks (shards).
    #[arg(long, value_name = "N")]
    array: u64,
    /// Results directory (default: results/<name>/).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Slurm partition.
    #[arg(long, value_name = "P")]
    partition: Option<String>,
    /// Wall-time limit per task.
    #[arg(long, value_name = "HH:MM:SS")]
    time: Option<String>,
    /// CPUs per task (each task runs that many threads).
    #[arg(long, default_value_t = 1, value_name = "C")]
    cpus_per_task: u32,
    /// Submit the array and the merge job with sbatch and print their job ids.
    #[arg(long)]
    submit: bool,
    /// Refuse grids with more points than this.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_POINTS)]
    max_points: u64,
}

fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    std::fs::canonicalize(p).with_context(|| format!("cannot resolve {}", p.display()))
}

pub fn run_slurm(args: SlurmArgs) -> anyhow::Result<i32> {
    let plan = Plan::from_file(&args.spec, args.max_points)?;
    if args.array == 0 || args.array > 100_000 {
        bail!("--array {}: give 1 to 100000 tasks", args.array);
    }
    if args.cpus_per_task == 0 {
        bail!("--cpus-per-task 0: give at least 1");
    }
    if let Some(t) = &args.time {
        parse_duration(t).map_err(|e| anyhow::anyhow!("--time {e}"))?;
    }
    let dir = crate::study::results_dir(&plan, args.out.as_deref());
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let dir = absolute(&dir)?;
    let tipoff = std::env::current_exe().context("cannot find the tipoff executable")?;
    let job = SlurmJob {
        name: plan.name(),
        tipoff: &tipoff,
        spec: &absolute(&args.spec)?,
        dir: &dir,
        tasks: args.array,
        cpus_per_task: args.cpus_per_task,
        time: args.time.as_deref(),
        partition: args.partition.as_deref(),
        max_points: args.max_points,
    };
    let stem = dir
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| plan.name().to_string());
    let parent = dir.parent().unwrap_or(&dir).to_path_buf();
    let (array, merge) = (
        parent.join(format!("{stem}.array.sbatch")),
        parent.join(format!("{stem}.merge.sbatch")),
    );
    std::fs::write(&array, array_script(&job))
        .with_context(|| format!("cannot write {}", array.display()))?;
    std::fs::write(&merge, merge_script(&job))
        .with_context(|| format!("cannot write {}", merge.display()))?;
    println!("wrote {}\nwrote {}", array.display(), merge.display());
    if !args.submit {
        println!(
            "submit with:\n  jid=$(sbatch --parsable {}) && sbatch --dependency=afterok:$jid {}",
            array.display(),
            merge.display()
        );
        return Ok(0);
    }
    let array_id = sbatch(&[array.as_os_str()])?;
    let dep = format!("--dependency=afterok:{array_id}");
    let merge_id = sbatch(&[std::ffi::OsStr::new(&dep), merge.as_os_str()])?;
    println!("array job {array_id}\nmerge job {merge_id}");
    Ok(0)
}

/// Runs `sbatch --parsable ARGS` and returns the job id.
fn sbatch(args: &[&std::ffi::OsStr]) -> anyhow::Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .context("cannot run sbatch (is Slurm installed and on PATH?)")?;
    if !out.status.success() {
        bail!(
            "sbatch failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() {
        bail!("sbatch printed no job id");
    }
    Ok(id)
}
