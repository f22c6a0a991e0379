//! `tipoff report`: write a results directory's page again (or every page of a directory of
//! them, and its index); and the page every other command refreshes after writing results.

use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// A results directory (a sweep's, a comparison's, a time history's), or a directory of them
    /// (results/): its pages and its index.
    dir: PathBuf,
    /// Replace an index.html that tipoff did not write (by default it is kept and the command
    /// refuses).
    #[arg(long)]
    force: bool,
}

pub fn run(args: ReportArgs) -> anyhow::Result<i32> {
    for p in crate::report::report(&args.dir, args.force)? {
        println!("{}", p.display());
    }
    Ok(0)
}

/// After a command wrote results into DIR: its page, and the index above it where one is kept,
/// named on stderr unless `quiet`. A page that cannot be written is a warning: the results it
/// would show are kept as they are.
pub fn refresh(dir: &Path, quiet: bool) {
    match crate::report::refresh(dir) {
        Ok(pages) => {
            for p in pages.iter().filter(|_| !quiet) {
                eprintln!("page: {}", p.display());
            }
        }
        Err(e) => eprintln!("warning: no report page: {e}"),
    }
}
