//! The command line: clap definitions and one module per command. Each command reads as a short
//! pipeline from parsed flags to library calls; anyhow lives here and nowhere else.

mod cluster;
mod compare;
mod optimum;
mod params;
mod plot;
mod report;
mod reproduce;
mod simulate;
mod sweep;

use clap::{Parser, Subcommand};

/// Tip-off of a vehicle leaving an elastic launch guideway (Chou, Cheng & Huang 2013), and
/// design sweeps over its parameters.
#[derive(Debug, Parser)]
#[command(name = "tipoff", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The main job: regenerate results/ (Figures 13-14 sweeps, Table 1, optimum, time histories).
    Reproduce(reproduce::ReproduceArgs),
    /// Run one simulation and print its summary.
    Simulate(simulate::Args),
    /// Run a sweep spec: every grid point, in parallel, into a results directory.
    Sweep(sweep::SweepArgs),
    /// Show a sweep spec's grid, point count and estimated run time, without running it.
    Plan(sweep::PlanArgs),
    /// Redraw a sweep's charts from DIR/results.csv.
    Plot(plot::PlotArgs),
    /// Rank a sweep's designs, best d for each L, and refine between grid points.
    Optimum(optimum::OptimumArgs),
    /// Compare a metric of two sweeps over the same grid, point by point (e.g. the two conventions).
    Compare(compare::CompareArgs),
    /// List every parameter (unit, Table 1 default, valid range) and every metric.
    Params(params::ParamsArgs),
    /// Write a results directory's report page (index.html) again, or every page of results/.
    Report(report::ReportArgs),
    /// Join the shards of a sweep (DIR/shard-K-of-N/) into DIR/results.csv.
    Merge(cluster::MergeArgs),
    /// Write (and with --submit, submit) Slurm job-array scripts for a sweep.
    Slurm(cluster::SlurmArgs),
}

/// Parses the arguments, runs the command and returns the process exit code.
/// An error as the command line prints it: each cause after the context it came with, but
/// not a cause the message before it already quotes (typed errors say their source in their
/// own words, `path: No such file or directory`, and anyhow's chain would say it again).
pub fn message(err: &anyhow::Error) -> String {
    let mut text = err.to_string();
    for cause in err.chain().skip(1) {
        let cause = cause.to_string();
        if !text.ends_with(&cause) {
            text = format!("{text}: {cause}");
        }
    }
    text
}

pub fn run() -> anyhow::Result<i32> {
    end_quietly_on_a_closed_pipe();
    dispatch(Cli::parse())
}

/// Runs the command `args` names (the program's name first, as in `std::env::args`) in this
/// process and returns its exit code; a command line that does not parse is an error (with
/// clap's message), `--help` included. For tests and tools that drive the CLI in-process.
pub fn run_from<I, T>(args: I) -> anyhow::Result<i32>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    dispatch(Cli::try_parse_from(args)?)
}

fn dispatch(cli: Cli) -> anyhow::Result<i32> {
    match cli.command {
        Command::Reproduce(args) => reproduce::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Sweep(args) => sweep::run_sweep(args),
        Command::Plan(args) => sweep::run_plan(args),
        Command::Plot(args) => plot::run(args),
        Command::Optimum(args) => optimum::run(args),
        Command::Params(args) => params::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Report(args) => report::run(args),
        Command::Merge(args) => cluster::run_merge(args),
        Command::Slurm(args) => cluster::run_slurm(args),
    }
}

/// Output piped into a reader that stops early (`tipoff optimum DIR | head`) ends the command
/// as it ends any Unix tool, by SIGPIPE, instead of a panic in `println!`: Rust ignores the
/// signal before `main`, and this restores its default. (Files are never pipes: a sweep's
/// results are written whole, row by row, whatever happens to its terminal output.)
fn end_quietly_on_a_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to its default, before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
