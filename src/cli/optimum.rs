//! `tipoff optimum`: the best designs of a finished sweep.

use crate::chart::save;
use crate::optimum::file::{Answer, KEPT, Query};
use crate::optimum::robust::rank_by_statistic;
use crate::optimum::{
    Constraint, Goal, PlanObjective, constraint_names, edge_warning, rank, refine, value_at,
};
use crate::study::Plan;
use crate::study::design::Ranking;
use crate::study::store::ResultsTable;
use crate::text::short;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct OptimumArgs {
    /// A sweep results directory.
    pub(super) dir: PathBuf,
    /// The metric to minimize (or maximize).
    #[arg(long, default_value = "max_pitch_rate", value_name = "M")]
    pub(super) metric: String,
    /// Rank the greatest value first (e.g. a contact-force margin) instead of the least.
    #[arg(long)]
    pub(super) maximize: bool,
    /// A constraint NAME OP NUMBER on a parameter or metric, e.g. L<=10 (repeatable).
    #[arg(long = "where", value_name = "EXPR")]
    pub(super) constraints: Vec<String>,
    /// How many of the best points to print (the answer's file keeps the best 10 whatever K is,
    /// so that the same question asked again writes the same file).
    #[arg(long, default_value_t = 10, value_name = "K")]
    pub(super) top: usize,
    /// Improve on the grid by re-simulating between the best grid points.
    #[arg(long)]
    pub(super) refine: bool,
    /// Print the result as JSON.
    #[arg(long)]
    pub(super) json: bool,
}

pub fn run(args: OptimumArgs) -> anyhow::Result<i32> {
    // The names first (from the header alone), then only the columns this query reads.
    let (plan, columns) = ResultsTable::header(&args.dir)?;
    // A sampling study's rows are samples: its designs are ranked by a statistic.
    if plan.kind().get().ranking() == Ranking::Statistics {
        anyhow::ensure!(
            !args.refine,
            "--refine: a sampling study's statistics exist at its designs only"
        );
        return run_robust(&args, &plan);
    }
    let names = constraint_names(&columns);
    let constraints = args
        .constraints
        .iter()
        .map(|c| Constraint::parse(c, &names))
        .collect::<Result<Vec<_>, _>>()?;
    let goal = if args.maximize {
        Goal::Maximize
    } else {
        Goal::Minimize
    };
    let mut wanted: Vec<&str> = vec![args.metric.as_str()];
    wanted.extend(constraints.iter().map(|c| c.name.as_str()));
    wanted.extend(plan.derived().iter().copied());
    let table = ResultsTable::read_columns(&args.dir, Some(&wanted))?;
    // The file keeps the best KEPT whatever --top prints (and refining starts from the best
    // three of them): the same question asked again writes the same answer.
    let listed = args.top.max(1);
    let mut opt = rank(&table, &args.metric, goal, &constraints, listed.max(KEPT))?;
    if args.refine {
        let engine = crate::evaluate::Engine;
        let objective = PlanObjective::new(&table.plan, &engine, &args.metric, goal, &constraints)?;
        let starts: Vec<_> = opt.top.iter().take(3).cloned().collect();
        opt.refined = refine(&table.plan, &starts, &objective, goal, 14);
    }
    // Each query has its own file, so that asking another question never rewrites the answer to
    // the plain one (optimum.json) or to any other; the file says what was asked.
    let query = Query::new(&args.metric, goal, &args.constraints, args.refine);
    let answer = Answer {
        optimum: opt,
        query,
    };
    crate::optimum::file::write(&table.dir, &answer)?;
    let (opt, query) = (&answer.optimum, &answer.query);
    let chart = crate::chart::figures::best_d_per_l(
        &table.plan,
        opt,
        &args.metric,
        &args.constraints,
        &query.stem(),
    );
    if let Some(fig) = chart {
        save(&fig, &table.dir.join(query.chart_stem()))?;
    }
    super::report::refresh(&table.dir, false);
    if args.json {
        print!("{}", crate::optimum::file::text(&answer, listed));
        return Ok(0);
    }
    let axes: Vec<&str> = table.plan.design_factors();
    println!(
        "{} {} among ok points{}:",
        if args.maximize { "highest" } else { "lowest" },
        args.metric,
        if constraints.is_empty() {
            String::new()
        } else {
            format!(" with {}", args.constraints.join(", "))
        }
    );
    // The design (swept and derived parameters), then what the constraints name, then the metric.
    let design: Vec<&str> = axes
        .iter()
        .copied()
        .chain(table.plan.derived().iter().copied())
        .collect();
    let mut constrained: Vec<&str> = Vec::new();
    for c in &constraints {
        let name = c.name.as_str();
        if !design.contains(&name) && name != args.metric && !constrained.contains(&name) {
            constrained.push(name);
        }
    }
    println!(
        "  {:>4}  {:>8}  {}  {:>10}",
        "rank",
        "index",
        design
            .iter()
            .chain(&constrained)
            .map(|a| format!(" {a:>w$}", w = a.len().max(9)))
            .collect::<String>(),
        args.metric
    );
    for (k, d) in opt.top.iter().take(listed).enumerate() {
        let index = d.index.unwrap_or(0);
        let cols: String = design
            .iter()
            .map(|a| (a, d.params.get(*a).copied()))
            .chain(constrained.iter().map(|c| (c, value_at(&table, index, c))))
            .map(|(a, v)| {
                let text = v.map_or("-".into(), |v| table.plan.value_text(a, v));
                format!(" {text:>w$}", w = a.len().max(9))
            })
            .collect();
        println!("  {:>4}  {:>8}  {cols}  {:>10.6}", k + 1, index, d.value);
    }
    let warning = edge_warning(&opt.best.on_edge);
    if !warning.is_empty() {
        println!("  warning: the best point is {warning}");
    }
    if !opt.best_d_per_l.is_empty() {
        println!("best d for each L:");
        for t in &opt.best_d_per_l {
            // Where the grid has more axes, the point's values on them (its motor, say).
            let others: Vec<String> = t
                .others
                .iter()
                .map(|(a, &v)| format!("{a} = {}", table.plan.value_text(a, v)))
                .collect();
            println!(
                "  L = {:>8}  d = {:>8}  {} = {:.6}{}",
                short(t.l),
                short(t.d),
                args.metric,
                t.value,
                match others.is_empty() {
                    true => String::new(),
                    false => format!("  ({})", others.join(", ")),
                }
            );
        }
    }
    if let Some(r) = &opt.refined {
        let params: Vec<String> = r
            .params
            .iter()
            .map(|(k, v)| match r.labels.get(k) {
                Some(l) => format!("{k} = {l}"),
                None if table.plan.in_degrees(k) => {
                    format!("{k} = {:.6} deg", v.to_degrees())
                }
                None => format!("{k} = {v:.6}"),
            })
            .collect();
        println!(
            "refined: {} = {:.6} at {} (grid best {:.6})",
            args.metric,
            r.value,
            params.join(", "),
            opt.best.value
        );
        let warning = edge_warning(&r.on_edge);
        if !warning.is_empty() {
            println!("  warning: the refined design is {warning}");
        }
    }
    Ok(0)
}

/// `tipoff optimum` on a sampling study: designs ranked by a statistic of a metric over their
/// samples (`--metric max_pitch_rate:p99`), from summary.csv, with constraints on statistics too
/// (`--where 'pull_off_fraction<=0.01'`). Printed only: the summary it reads is the study's own
/// record.
fn run_robust(args: &OptimumArgs, plan: &Plan) -> anyhow::Result<i32> {
    let goal = if args.maximize {
        Goal::Maximize
    } else {
        Goal::Minimize
    };
    let ranked = rank_by_statistic(
        &args.dir,
        plan,
        &args.metric,
        goal,
        &args.constraints,
        args.top,
    )?;
    let (metric, stat) = (&ranked.metric, &ranked.statistic);
    let axes = plan.design_factors();
    if args.json {
        let rows: Vec<serde_json::Value> = ranked
            .top
            .iter()
            .map(|d| {
                let mut o = serde_json::Map::new();
                o.insert("design".into(), d.design.into());
                for (a, &x) in axes.iter().zip(&d.coordinates) {
                    o.insert(a.to_string(), x.into());
                    if let Some((_, axis)) = plan.axis(a).filter(|(_, x)| x.is_categorical()) {
                        o.insert(format!("{a}_name"), axis.field(x).into());
                    }
                }
                o.insert(format!("{metric}:{stat}"), d.value.into());
                serde_json::Value::Object(o)
            })
            .collect();
        println!(
            "{}",
            serde_json::json!({ "metric": metric, "statistic": stat, "constraints": args.constraints, "top": rows })
        );
        return Ok(if rows.is_empty() { 1 } else { 0 });
    }
    println!(
        "{} {stat} of {metric} over the samples{}:",
        if args.maximize { "highest" } else { "lowest" },
        if args.constraints.is_empty() {
            String::new()
        } else {
            format!(" with {}", args.constraints.join(", "))
        }
    );
    print!("  {:>6} {:>8}", "rank", "design");
    for a in &axes {
        print!(" {a:>10}");
    }
    let title = format!("{metric}:{stat}");
    let width = title.len().max(12);
    println!(" {title:>width$}");
    for (k, d) in ranked.top.iter().enumerate() {
        print!("  {:>6} {:>8}", k + 1, d.design);
        for (a, &x) in axes.iter().zip(&d.coordinates) {
            print!(" {:>10}", plan.value_text(a, x));
        }
        println!(" {:>width$.6}", d.value);
    }
    if ranked.top.is_empty() {
        println!("  (no design meets the constraints)");
        return Ok(1);
    }
    Ok(0)
}
