//! `tipoff compare`: two sweeps over one grid, point by point.

use crate::study::analysis::compare::compare;
use crate::study::store::{COMPARISON_JSON, ResultsTable};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The sweep compared against (e.g. the paper convention's).
    pub(super) base: PathBuf,
    /// The other sweep, over the same grid (e.g. the consistent convention's).
    pub(super) other: PathBuf,
    /// The metric to compare.
    #[arg(long, default_value = crate::response::OBJECTIVE.name, value_name = "M")]
    pub(super) metric: String,
    /// Where to write comparison.json and the difference chart (nothing is written without it).
    #[arg(long, value_name = "DIR")]
    pub(super) out: Option<PathBuf>,
    /// Write into --out DIR even over another comparison or into a sweep's results directory.
    #[arg(long)]
    pub(super) force: bool,
}

pub fn run(args: CompareArgs) -> anyhow::Result<i32> {
    let columns = [args.metric.as_str()];
    let base = ResultsTable::read_columns(&args.base, Some(&columns))?;
    let other = ResultsTable::read_columns(&args.other, Some(&columns))?;
    let cmp = compare(&base, &other, &args.metric)?;
    let at = |index: u64| base.plan.design_text(index);
    println!(
        "{} against {}: {} points ok in both",
        cmp.other, cmp.base, cmp.points
    );
    println!(
        "  median |difference| of {}: {:.2} %",
        cmp.metric,
        100.0 * cmp.median_abs_relative
    );
    if let Some(g) = cmp.largest {
        println!(
            "  largest: {:+.2} % at {} ({:.6} against {:.6})",
            100.0 * g.relative,
            at(g.index),
            g.other,
            g.base
        );
    }
    for (name, best) in [(&cmp.base, cmp.base_best), (&cmp.other, cmp.other_best)] {
        if let Some((i, v)) = best {
            println!("  least in {name}: {v:.6} at {}", at(i));
        }
    }
    if let Some(dir) = &args.out {
        crate::study::store::comparison::check_out(dir, &cmp, args.force)?;
        std::fs::create_dir_all(dir)?;
        let text = serde_json::to_string_pretty(&cmp)? + "\n";
        std::fs::write(dir.join(COMPARISON_JSON), text)?;
        for f in crate::chart::figures::draw_comparison(&base, &other, &cmp, dir)? {
            eprintln!("chart: {}", f.display());
        }
        super::report::refresh(dir, false);
    }
    Ok(0)
}
