//! `tipoff sweep` and `tipoff plan`.

use crate::evaluate::Engine;
use crate::response::OBJECTIVE;
use crate::study::design::Ranking;
use crate::study::run::RunConfig;
use crate::study::store::Existing;
use crate::study::{DEFAULT_MAX_POINTS, Plan, results_dir};
use crate::text::count;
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
    #[arg(long, conflicts_with = "force")]
    pub(super) resume: bool,
    /// Discard the rows of this spec already in DIR and start over (without it, or --resume, a
    /// sweep refuses a directory that holds some).
    #[arg(long)]
    pub(super) force: bool,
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

fn threads(n: Option<usize>) -> anyhow::Result<usize> {
    match n {
        Some(0) => anyhow::bail!("--threads 0: give at least 1 thread"),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

pub fn run_sweep(args: SweepArgs) -> anyhow::Result<i32> {
    let plan = Plan::from_file(&args.spec, args.max_points)?;
    let cfg = RunConfig {
        dir: results_dir(&plan, args.out.as_deref()),
        threads: threads(args.threads)?,
        existing: match (args.resume, args.force) {
            (true, _) => Existing::Resume,
            (_, true) => Existing::StartOver,
            _ => Existing::Refuse,
        },
        progress: !args.quiet,
        shard: args
            .shard
            .as_deref()
            .map(crate::study::run::parse_shard)
            .transpose()
            .map_err(anyhow::Error::msg)?,
    };
    let (outcome, finished) = crate::study::sweep(&plan, &cfg, &Engine, |_, _| Ok(()))?;
    // A shard's page is its merge's. The page is made on the threads asked for too.
    if cfg.shard.is_none() {
        crate::study::run::pool(cfg.threads)?
            .install(|| super::report::refresh(&cfg.dir, args.quiet));
    }
    if !args.quiet {
        for (what, p) in &finished.analyses {
            eprintln!("{what}: {}", p.display());
        }
        let t = &outcome.tally;
        eprintln!(
            "{}: {} ({} ok, {} invalid, {} failed); computed {} in {:.2} s, {:.0} points/s on {}",
            outcome.results.display(),
            count(t.done(), "point", "points"),
            t.ok,
            t.invalid,
            t.failed,
            outcome.computed,
            outcome.wall_time_s,
            outcome.computed as f64 / outcome.wall_time_s.max(1e-9),
            count(cfg.threads as u64, "thread", "threads")
        );
        if let Some(line) = best_line(&plan, &cfg.dir, &outcome.tally) {
            eprintln!("{line}");
        }
        for c in &finished.charts {
            eprintln!("chart: {}", c.display());
        }
    }
    let t = &outcome.tally;
    // A sampling study's statistics are over the samples that ran: say so when some did not
    // (a distribution reaching past a parameter's range leaves its samples there invalid).
    if plan.kind().get().ranking() == Ranking::Statistics && t.ok > 0 && t.invalid + t.failed > 0 {
        eprintln!(
            "warning: {} of {} samples are invalid or failed (their reasons are in {}): each \
             design's statistics are over its ok samples only (summary.csv's `ok` column)",
            t.invalid + t.failed,
            t.done(),
            outcome.results.display()
        );
    }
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

/// The study's best design by its own objective: the least objective of a plain sweep's rows,
/// the least p99 of it over a sampling study's designs (not its luckiest sample).
fn best_line(plan: &Plan, dir: &Path, tally: &crate::study::Tally) -> Option<String> {
    let at = |design: u64| {
        let text = plan.design_text(design);
        if text.is_empty() {
            String::new()
        } else {
            format!(" ({text})")
        }
    };
    match plan.kind().get().ranking() {
        Ranking::Rows => {
            let (index, value) = tally.best?;
            Some(format!(
                "best: {} = {value:.6} {} at point {index}{}",
                OBJECTIVE.name,
                OBJECTIVE.unit,
                at(index)
            ))
        }
        Ranking::Statistics => {
            let query = format!("{}:p99", OBJECTIVE.name);
            let ranked = crate::optimum::robust::rank_by_statistic(
                dir,
                plan,
                &query,
                crate::optimum::Goal::Minimize,
                &[],
                1,
            )
            .ok()?;
            let d = ranked.top.first()?;
            Some(format!(
                "best design by {query}: {:.6} {} at design {}{}",
                d.value,
                OBJECTIVE.unit,
                d.design,
                at(d.design)
            ))
        }
    }
}

pub fn run_plan(args: PlanArgs) -> anyhow::Result<i32> {
    let plan = Plan::from_file(&args.spec, args.max_points)?;
    let threads = threads(args.threads)?;
    println!("sweep `{}`: {}", plan.name(), plan.description());
    println!(
        "conventions {}, guideway {}",
        plan.conventions(),
        plan.guideway()
    );
    for a in plan.axes() {
        let shown = plan.shown_axis(a);
        let (lo, hi) = shown.range();
        let text = |v: f64| match a.labels.get(v as usize) {
            Some(l) => l.clone(),
            None if plan.in_degrees(&a.name) => format!("{} deg", crate::text::short(v)),
            None => crate::text::short(v),
        };
        println!(
            "  {:<8} {:>6} from {} to {}",
            a.name,
            count(a.values.len() as u64, "value", "values"),
            text(lo),
            text(hi)
        );
    }
    if let crate::study::design::Space::List(l) = plan.space() {
        println!(
            "  {} listed in {} ({})",
            count(l.rows().len() as u64, "point", "points"),
            l.file(),
            l.names().join(", ")
        );
    }
    let kind = plan.kind().get();
    if plan.kind().is_sampled() {
        println!(
            "  {} at every design point, of {}",
            count(plan.runs_per_design(), "run", "runs"),
            kind.uncertain()
                .iter()
                .map(|(p, _)| p.name())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    println!("{}", count(plan.points(), "point", "points"));
    let factors = plan.factors();
    let base: Vec<String> = crate::model::PARAMS
        .iter()
        .filter(|d| !factors.contains(&d.name) && !plan.derived().contains(&d.name))
        .map(|d| format!("{}={}", d.name, (d.get)(plan.base())))
        .collect();
    println!("base in force: {}", base.join(" "));
    // Every point validated without simulating: how many are invalid, and why.
    let invalid = plan.invalid_points();
    if invalid.count > 0 {
        println!(
            "{} of {} points are invalid and will be recorded as such, not run:",
            invalid.count,
            plan.points()
        );
        for (reason, (n, first)) in &invalid.reasons {
            println!("  {n} like point {first}: {reason}");
        }
    }
    // Time points spread over the grid until enough have run for a stable figure.
    let per_point = crate::study::run::estimate::time_points(&plan, &Engine);
    let estimate = per_point.median * plan.points() as f64 / threads as f64;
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
        let secs = crate::study::run::slurm::parse_duration(target)
            .map_err(|e| anyhow::anyhow!("--target-time {e}"))?;
        let cpus = args.cpus_per_task.max(1) as f64;
        let tasks = (per_point * plan.points() as f64 / (secs * cpus))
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
