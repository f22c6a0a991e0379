//! `tipoff sweep` and `tipoff plan`.

use crate::response::OBJECTIVE;
use crate::sweep::exec::{RunConfig, execute};
use crate::sweep::{DEFAULT_MAX_POINTS, Engine, Plan};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep spec (JSON), e.g. sweeps/fig14-L-d.json.
    pub(super) spec: PathBuf,
    /// Results directory (default: results/<name>/).
    #[arg(long, value_name = "DIR")]
    pub(super) out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub(super) threads: Option<usize>,
    /// Keep the rows already in DIR and run only the missing points.
    #[arg(long)]
    pub(super) resume: bool,
    /// No progress bar and no summary.
    #[arg(long)]
    pub(super) quiet: bool,
    /// Refuse grids with more points than this.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_POINTS)]
    pub(super) max_points: u64,
    /// Run only shard K of N of the grid, into DIR/shard-K-of-N/ (see `tipoff merge`).
    #[arg(long, value_name = "K/N")]
    pub(super) shard: Option<String>,
}

#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The sweep spec (JSON).
    spec: PathBuf,
    /// Threads the estimate assumes (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Wall time one Slurm array task may take: prints how many tasks the sweep needs.
    #[arg(long, value_name = "HH:MM:SS")]
    target_time: Option<String>,
    /// CPUs per array task the task count assumes.
    #[arg(long, default_value_t = 1, value_name = "C")]
    cpus_per_task: u32,
    /// Refuse grids with more points than this.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_POINTS)]
    max_points: u64,
}

/// The results directory for a plan: `--out`, or results/<name>/.
pub fn results_dir(plan: &Plan, out: Option<&Path>) -> PathBuf {
    out.map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("results").join(&plan.name))
}

fn threads(n: Option<usize>) -> anyhow::Result<usize> {
    match n {
        Some(0) => anyhow::bail!("--threads 0: give at least 1 thread"),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// The charts of a finished sweep in `dir`: the objective's, and the total and yaw rates' when
/// plane t ran at some point of it (any nonzero max_yaw_rate).
pub(super) fn draw_charts(dir: &std::path::Path) -> anyhow::Result<Vec<std::path::PathBuf>> {
    use crate::sweep::table::ResultsTable;
    let yaw = "max_yaw_rate";
    let (_, columns) = ResultsTable::header(dir)?;
    let lateral = columns.iter().any(|c| c == yaw) && {
        let t = ResultsTable::read_columns(dir, Some(&[yaw]))?;
        t.rows
            .iter()
            .any(|r| t.value(r, yaw).is_some_and(|v| v != 0.0))
    };
    let mut charts = Vec::new();
    for metric in crate::response::charted(lateral) {
        let columns = crate::chart::figures::chart_columns(metric);
        let table = ResultsTable::for_charts(dir, &columns)?;
        charts.extend(crate::chart::figures::draw_sweep(&table, metric)?);
    }
    Ok(charts)
}

pub fn run_sweep(args: SweepArgs) -> anyhow::Result<i32> {
    let plan = Plan::from_file(&args.spec, args.max_points)?;
    let cfg = RunConfig {
        dir: results_dir(&plan, args.out.as_deref()),
        threads: threads(args.threads)?,
        resume: args.resume,
        progress: !args.quiet,
        shard: args
            .shard
            .as_deref()
            .map(crate::sweep::exec::parse_shard)
            .transpose()
            .map_err(anyhow::Error::msg)?,
    };
    let outcome = execute(&plan, &cfg, &Engine)?;
    // A sampling study's dispersion, design point by design point (a shard's by `merge`).
    if plan.sampling.is_some() && cfg.shard.is_none() {
        let path = crate::sweep::summary::write_summary(&cfg.dir)?;
        let indices = crate::sweep::sensitivity::write_sensitivity(&cfg.dir)?;
        let nominal = crate::sweep::nominal::write_nominal(&cfg.dir, &plan, &Engine)?;
        if let (Some(p), false) = (nominal, args.quiet) {
            eprintln!("nominal designs: {}", p.display());
        }
        if !args.quiet {
            eprintln!("summary: {}", path.display());
            if let Some(p) = indices {
                eprintln!("sensitivity: {}", p.display());
            }
        }
    }
    // A shard is part of a grid: its charts are drawn by `tipoff merge`.
    let charts = if cfg.shard.is_none() {
        draw_charts(&cfg.dir)?
    } else {
        Vec::new()
    };
    let print_charts = || {
        charts
            .iter()
            .for_each(|c| eprintln!("chart: {}", c.display()))
    };
    if !args.quiet {
        let t = &outcome.tally;
        eprintln!(
            "{}: {} points ({} ok, {} invalid, {} failed); computed {} in {:.2} s, {:.0} points/s on {} threads",
            outcome.results.display(),
            t.done(),
            t.ok,
            t.invalid,
            t.failed,
            outcome.computed,
            outcome.wall_time_s,
            outcome.computed as f64 / outcome.wall_time_s.max(1e-9),
            cfg.threads
        );
        if let Some((index, value)) = t.best {
            let coords: Vec<String> = plan
                .factors()
                .zip(plan.coordinates(index))
                .map(|(name, x)| match plan.grid.axis(name) {
                    Some((_, a)) if a.is_categorical() => format!("{name} = {}", a.field(x)),
                    _ if plan.degrees.iter().any(|d| d == name) => {
                        format!("{name} = {x} ({} deg)", x.to_degrees())
                    }
                    _ => format!("{name} = {x}"),
                })
                .collect();
            eprintln!(
                "best: {} = {value:.6} {} at index {index} ({})",
                OBJECTIVE.name,
                OBJECTIVE.unit,
                coords.join(", ")
            );
        }
        print_charts();
    }
    let t = &outcome.tally;
    if t.ok == 0 && t.invalid > 0 {
        eprintln!(
            "error: no point of the grid is valid ({} invalid); see the reasons in {}, or `tipoff plan {}`",
            t.invalid,
            outcome.results.display(),
            args.spec.display()
        );
        return Ok(1);
    }
    Ok(if t.failed > 0 { 1 } else { 0 })
}

pub fn run_plan(args: PlanArgs) -> anyhow::Result<i32> {
    let plan = Plan::from_file(&args.spec, args.max_points)?;
    let threads = threads(args.threads)?;
    println!("sweep `{}`: {}", plan.name, plan.description);
    println!(
        "conventions {}, guideway {:?}",
        plan.conventions, plan.guideway
    );
    for a in &plan.grid.axes {
        let (lo, hi) = a
            .values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        println!(
            "  {:<8} {:>6} values from {lo} to {hi}",
            a.name,
            a.values.len()
        );
    }
    if let Some(l) = &plan.list {
        println!(
            "  {} points listed in {} ({})",
            l.rows.len(),
            l.file,
            l.names.join(", ")
        );
    }
    println!(
        "{} point{}",
        plan.points,
        if plan.points == 1 { "" } else { "s" }
    );
    let base: Vec<String> = crate::model::PARAMS
        .iter()
        .filter(|d| !plan.factors().any(|f| f == d.name) && !plan.derived().contains(&d.name))
        .map(|d| format!("{}={}", d.name, (d.get)(&plan.base)))
        .collect();
    println!("base in force: {}", base.join(" "));
    // Every point validated without simulating: how many are invalid, and why.
    let invalid = plan.invalid_points();
    if invalid.count > 0 {
        println!(
            "{} of {} points are invalid and will be recorded as such, not run:",
            invalid.count, plan.points
        );
        for (reason, (n, first)) in &invalid.reasons {
            println!("  {n} like point {first}: {reason}");
        }
    }
    // Time points spread over the grid until enough have run for a stable figure.
    let per_point = crate::sweep::estimate::time_points(&plan, &Engine);
    let estimate = per_point.median * plan.points as f64 / threads as f64;
    println!(
        "estimated run time: {} on {threads} threads, assuming an idle machine ({:.3} ms per point, \
         {:.3}-{:.3} ms over {} points timed)",
        human_time(estimate),
        per_point.median * 1e3,
        per_point.min * 1e3,
        per_point.max * 1e3,
        per_point.timed
    );
    let per_point = per_point.median;
    if let Some(target) = &args.target_time {
        let secs = crate::sweep::slurm::parse_duration(target)
            .map_err(|e| anyhow::anyhow!("--target-time {e}"))?;
        let cpus = args.cpus_per_task.max(1) as f64;
        let tasks = (per_point * plan.points as f64 / (secs * cpus))
            .ceil()
            .max(1.0) as u64;
        println!(
            "for {target} per task with {} CPUs each: {tasks} Slurm array task{} (tipoff slurm {} --array {tasks} --cpus-per-task {})",
            args.cpus_per_task,
            if tasks == 1 { "" } else { "s" },
            args.spec.display(),
            args.cpus_per_task
        );
    }
    Ok(0)
}

/// Seconds as "1.2 s", "3.4 min", "5.6 h".
pub fn human_time(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}
