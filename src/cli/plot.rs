//! `tipoff plot`: redraw a sweep's charts from its results, without simulating.

use crate::chart::figures::draw_sweep;
use crate::sweep::table::ResultsTable;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// A sweep results directory (holding sweep.json and results.csv).
    dir: PathBuf,
    /// The metric to chart.
    #[arg(long, default_value = "max_pitch_rate", value_name = "M")]
    metric: String,
}

pub fn run(args: PlotArgs) -> anyhow::Result<i32> {
    let table = ResultsTable::read(&args.dir)?;
    for f in draw_sweep(&table, &args.metric)? {
        println!("{}", f.display());
    }
    Ok(0)
}
