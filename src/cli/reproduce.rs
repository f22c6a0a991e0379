//! `tipoff reproduce`: the main job. Regenerates everything shipped in results/: the paper's
//! Figure 14 and Figure 13 sweeps (paper convention) and their consistent-physics twins, the
//! difference between the two conventions over Figure 14's grid, the wide design sweep whose
//! optimum lies inside its grid, the Table 1 point on both guideways, the L–d sweeps of the three
//! shipped motors (their vehicle burning its propellant, and at constant mass beside it, compared
//! point by point), the misalignment and rail-wavelength sweeps, a dispersion study around Table 1
//! and one at every design of an L–d grid, the optima (the design sweep's also with both shoes
//! pressing on the rail), the two-plane studies (a dispersion in pitch and yaw, the rail's roll at
//! the design optimum, the design chart with the rail at the side, a crosswind at Table 1), and
//! the Table 1 time histories.

use super::{compare, optimum, simulate, sweep};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Where the sweep specs are.
    #[arg(long, default_value = "sweeps", value_name = "DIR")]
    sweeps: PathBuf,
    /// Where results go.
    #[arg(long, default_value = "results", value_name = "DIR")]
    results: PathBuf,
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<i32> {
    let mut code = 0;
    for name in [
        "fig14-L-d",
        "fig14-L-d-consistent",
        "design-L-d",
        "design-L-d-body",
        "design-L-d-self-weight",
        "fig13-d",
        "fig13-d-consistent",
        "table1",
        "motors-L-d",
        "motors-L-d-constant",
        "imperfection-thrust-line",
        "imperfection-rail-wavelength",
        "dispersion-table1",
        "sobol-table1",
        "robust-L-d",
        "dispersion-3d",
        "roll-design",
        "design-L-d-side",
        "crosswind-table1",
    ] {
        let spec = args.sweeps.join(format!("{name}.json"));
        anyhow::ensure!(
            spec.exists(),
            "{} is missing: run from the repository root, or give --sweeps DIR",
            spec.display()
        );
        eprintln!("== sweep {}", spec.display());
        code = code.max(sweep::run_sweep(sweep::SweepArgs {
            spec,
            out: Some(args.results.join(name)),
            threads: None,
            resume: false,
            // The main job regenerates what it shipped: its own results, recomputed.
            force: true,
            quiet: false,
            max_points: crate::study::DEFAULT_MAX_POINTS,
            shard: None,
        })?);
    }
    let dir = |name: &str| args.results.join(name);
    let ask = |name: &str, metric: &str, constraints: &[&str], refine: bool| {
        eprintln!("== optimum of {} by {metric}", dir(name).display());
        optimum::run(optimum::OptimumArgs {
            dir: dir(name),
            metric: metric.into(),
            maximize: false,
            constraints: constraints.iter().map(|c| c.to_string()).collect(),
            top: 5,
            refine,
            json: false,
        })
    };
    let compare = |base: &str, other: &str, metric: &str, out: &str| {
        eprintln!("== {other} against {base}, into {}", dir(out).display());
        compare::run(compare::CompareArgs {
            base: dir(base),
            other: dir(other),
            metric: metric.into(),
            out: Some(dir(out)),
            // The main job's own comparisons, written again.
            force: true,
        })
    };
    let objective = crate::response::OBJECTIVE.name;
    for name in ["fig14-L-d", "fig14-L-d-consistent", "design-L-d"] {
        for refine in [false, true] {
            ask(name, objective, &[], refine)?;
        }
    }
    // The design sweep's best with both shoes pressing on the rail throughout.
    ask(
        "design-L-d",
        objective,
        &["min_rear_force>=0", "min_front_force>=0"],
        false,
    )?;
    // The two conventions over Figure 14's grid; the two effects the paper leaves out, each
    // against the design chart; the side-mounted rail against it by the total rate.
    compare(
        "fig14-L-d",
        "fig14-L-d-consistent",
        objective,
        "fig14-conventions",
    )?;
    compare(
        "design-L-d",
        "design-L-d-body",
        objective,
        "design-body-thrust",
    )?;
    compare(
        "design-L-d",
        "design-L-d-self-weight",
        objective,
        "design-self-weight",
    )?;
    compare(
        "design-L-d",
        "design-L-d-side",
        "max_angular_rate",
        "design-side-rail",
    )?;
    ask("design-L-d-side", "max_angular_rate", &[], true)?;
    // The motors' vehicle burning its propellant against its mass held constant (the paper's).
    compare(
        "motors-L-d-constant",
        "motors-L-d",
        objective,
        "motors-depletion",
    )?;
    let history: PathBuf = args.results.join("table1-history");
    eprintln!("== Table 1 time histories in {}", history.display());
    simulate::run(simulate::Args {
        spec: None,
        // The paper's Table 1 histories, as printed: its equations, its ten modes and its step.
        set: vec!["N=10".into(), "dt=1e-4".into()],
        rigid: false,
        conventions: crate::model::Conventions::Paper,
        speed: None,
        motor: None,
        rail_profile: None,
        json: false,
        out: None,
        plot: Some(history),
        stride: 10,
        // The main job's own histories, redrawn.
        force: true,
    })?;
    // Every page again, now that the optima and comparisons are in, and the index of them all.
    eprintln!("== report pages in {}", args.results.display());
    let pages = crate::report::report(&args.results, false)?;
    eprintln!("{} pages", pages.len());
    Ok(code)
}
