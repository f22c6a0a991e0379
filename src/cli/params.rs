//! `tipoff params`: every parameter and metric, from their tables.

#[derive(Debug, clap::Args)]
pub struct ParamsArgs {
    /// Print one JSON object (parameters with units, defaults and ranges; metrics).
    #[arg(long, conflicts_with = "markdown")]
    json: bool,
    /// Print the Markdown tables the README carries.
    #[arg(long)]
    markdown: bool,
}

pub fn run(args: ParamsArgs) -> anyhow::Result<i32> {
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&crate::reference::json())?
        );
    } else if args.markdown {
        print!("{}", crate::reference::markdown());
    } else {
        print!("{}", crate::reference::text());
    }
    Ok(0)
}
