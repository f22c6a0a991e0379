//! `tipoff plot`: redraw a sweep's charts from its results, without simulating. It never
//! rewrites a chart that is already there unless asked (`--force`), and `--out` draws elsewhere.

use crate::study::analysis::draw_with;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// A sweep results directory (holding sweep.json and results.csv).
    dir: PathBuf,
    /// The metric to chart.
    #[arg(long, default_value = "max_pitch_rate", value_name = "M")]
    metric: String,
    /// Draw the charts into this directory instead of DIR.
    #[arg(long, value_name = "OUT")]
    out: Option<PathBuf>,
    /// Redraw over charts already in DIR (by default they are kept and the command refuses).
    #[arg(long)]
    force: bool,
    /// Contour levels: a list (0.15,0.16,0.18,0.2) drawn exactly, or a range LOW:HIGH they are
    /// chosen over (shared by twin studies); by default the spec's, else chosen from the data.
    #[arg(long, value_name = "LIST|LOW:HIGH")]
    levels: Option<String>,
}

/// `--levels` as chart settings.
fn levels(text: &str) -> anyhow::Result<crate::study::plan::ChartSettings> {
    let number = |t: &str| {
        t.trim().parse::<f64>().map_err(|_| {
            anyhow::anyhow!(
                "--levels {text}: `{t}` is not a number; give 0.15,0.16,0.2 or 0.15:0.7"
            )
        })
    };
    Ok(match text.split_once(':') {
        Some((lo, hi)) => crate::study::plan::ChartSettings {
            range: Some([number(lo)?, number(hi)?]),
            ..Default::default()
        },
        None => crate::study::plan::ChartSettings {
            levels: text.split(',').map(number).collect::<Result<_, _>>()?,
            ..Default::default()
        },
    })
}

pub fn run(args: PlotArgs) -> anyhow::Result<i32> {
    let chart = args.levels.as_deref().map(levels).transpose()?;
    if let Some(out) = &args.out {
        std::fs::create_dir_all(out)?;
        for f in draw_with(&args.dir, &args.metric, out, chart)? {
            println!("{}", f.display());
        }
        return Ok(0);
    }
    anyhow::ensure!(
        args.dir.is_dir(),
        "{}: no such directory: give a results directory that `tipoff sweep` wrote",
        args.dir.display()
    );
    // Draw aside, then move into DIR only what would not replace an existing chart (or all of
    // it with --force): a refusal leaves DIR exactly as it was.
    let aside = tempfile::Builder::new()
        .prefix(".plot-")
        .tempdir_in(&args.dir)?;
    let drawn = draw_with(&args.dir, &args.metric, aside.path(), chart);
    let result = drawn.map_err(anyhow::Error::from).and_then(|files| {
        let targets: Vec<(PathBuf, PathBuf)> = files
            .iter()
            .map(|f| {
                (
                    f.clone(),
                    args.dir.join(f.file_name().expect("a file name")),
                )
            })
            .collect();
        let existing: Vec<String> = targets
            .iter()
            .filter(|(_, t)| t.exists())
            .map(|(_, t)| t.display().to_string())
            .collect();
        if !args.force && !existing.is_empty() {
            anyhow::bail!(
                "{} already exist{} and would be redrawn; they are kept: give --force to redraw \
                 them, or --out DIR to draw elsewhere",
                existing.join(", "),
                if existing.len() == 1 { "s" } else { "" }
            );
        }
        for (from, to) in &targets {
            std::fs::rename(from, to)?;
            println!("{}", to.display());
        }
        super::report::refresh(&args.dir, false);
        Ok(())
    });
    result.map(|()| 0)
}
