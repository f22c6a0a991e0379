//! `tipoff reproduce`: the main job. Regenerates everything shipped in results/: the paper's
//! Figure 14 and Figure 13 sweeps (paper convention) and their consistent-physics twins, the
//! difference between the two conventions over Figure 14's grid, the wide design sweep whose
//! optimum lies inside its grid, the Table 1 point on both guideways, the L–d sweeps of the three
//! shipped motors, the misalignment and rail-wavelength sweeps, a dispersion study around Table 1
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
            quiet: false,
            max_points: crate::sweep::DEFAULT_MAX_POINTS,
            shard: None,
        })?);
    }
    for name in ["fig14-L-d", "fig14-L-d-consistent", "design-L-d"] {
        for refine in [false, true] {
            eprintln!("== optimum of {}", args.results.join(name).display());
            optimum::run(optimum::OptimumArgs {
                dir: args.results.join(name),
                metric: crate::response::OBJECTIVE.name.into(),
                maximize: false,
                constraints: Vec::new(),
                top: 5,
                refine,
                json: false,
            })?;
        }
    }
    // The design sweep's best with both shoes pressing on the rail throughout.
    eprintln!("== optimum of design-L-d with both least forces >= 0");
    optimum::run(optimum::OptimumArgs {
        dir: args.results.join("design-L-d"),
        metric: crate::response::OBJECTIVE.name.into(),
        maximize: false,
        constraints: vec!["min_rear_force>=0".into(), "min_front_force>=0".into()],
        top: 5,
        refine: false,
        json: false,
    })?;
    let conventions = args.results.join("fig14-conventions");
    eprintln!(
        "== the two conventions over Figure 14's grid, into {}",
        conventions.display()
    );
    compare::run(compare::CompareArgs {
        base: args.results.join("fig14-L-d"),
        other: args.results.join("fig14-L-d-consistent"),
        metric: crate::response::OBJECTIVE.name.into(),
        out: Some(conventions),
    })?;
    // The two effects the paper leaves out, each against the design chart.
    for (other, out) in [
        ("design-L-d-body", "design-body-thrust"),
        ("design-L-d-self-weight", "design-self-weight"),
    ] {
        let out = args.results.join(out);
        eprintln!("== {other} against design-L-d, into {}", out.display());
        compare::run(compare::CompareArgs {
            base: args.results.join("design-L-d"),
            other: args.results.join(other),
            metric: crate::response::OBJECTIVE.name.into(),
            out: Some(out),
        })?;
    }
    // The side-mounted rail against the design chart, by the total rate, and its optimum.
    let side = args.results.join("design-side-rail");
    eprintln!(
        "== design-L-d-side against design-L-d, into {}",
        side.display()
    );
    compare::run(compare::CompareArgs {
        base: args.results.join("design-L-d"),
        other: args.results.join("design-L-d-side"),
        metric: "max_angular_rate".into(),
        out: Some(side),
    })?;
    eprintln!("== optimum of design-L-d-side by the total rate");
    optimum::run(optimum::OptimumArgs {
        dir: args.results.join("design-L-d-side"),
        metric: "max_angular_rate".into(),
        maximize: false,
        constraints: Vec::new(),
        top: 5,
        refine: true,
        json: false,
    })?;
    let history: PathBuf = args.results.join("table1-history");
    eprintln!("== Table 1 time histories in {}", history.display());
    simulate::run(simulate::Args {
        spec: None,
        // The paper's Table 1 histories, as printed: its equations and its ten modes.
        set: vec!["N=10".into()],
        rigid: false,
        conventions: crate::model::Conventions::Paper,
        speed: None,
        motor: None,
        rail_profile: None,
        json: false,
        out: None,
        plot: Some(history),
        stride: 10,
    })?;
    Ok(code)
}
