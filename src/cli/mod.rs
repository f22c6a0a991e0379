//! The command line: clap definitions and one module per command. Each command reads as a short
//! pipeline from parsed flags to library calls; anyhow lives here and nowhere else.

mod simulate;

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
    /// Run one simulation and print its summary.
    Simulate(simulate::Args),
}

/// Parses the arguments, runs the command and returns the process exit code.
pub fn run() -> anyhow::Result<i32> {
    let cli = Cli::parse();
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
    }
}
