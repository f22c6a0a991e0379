//! `tipoff optimum` on a sampling study: designs ranked by a statistic of a metric over their
//! samples (`--metric max_pitch_rate:p99`), from summary.csv, with constraints on statistics too
//! (`--where 'pull_off_fraction<=0.01'`, `--where 'min_front_force:p1>=0'`). Printed only: the
//! summary it reads is the study's own record.

use super::optimum::OptimumArgs;
use crate::optimum::Constraint;
use crate::response::METRICS;
use crate::sweep::Plan;
use crate::sweep::summary::{PERCENTILES, read_statistic};

/// The statistics a query may name after `metric:`.
fn statistics() -> Vec<&'static str> {
    let mut s = vec!["mean", "sd", "min", "max"];
    s.extend(PERCENTILES.iter().map(|p| p.0));
    s
}

/// `metric:stat` split, the statistic defaulting to p99; `pull_off_fraction` stands alone.
fn split(name: &str) -> (&str, &str) {
    match name.split_once(':') {
        Some((m, s)) => (m, s),
        None if name == "pull_off_fraction" => (METRICS[0].name, name),
        None => (name, "p99"),
    }
}

pub fn run(args: &OptimumArgs, plan: &Plan) -> anyhow::Result<i32> {
    let mut names: Vec<String> = vec!["pull_off_fraction".into()];
    for m in METRICS {
        names.extend(statistics().iter().map(|s| format!("{}:{s}", m.name)));
    }
    let (metric, stat) = split(&args.metric);
    anyhow::ensure!(
        METRICS.iter().any(|m| m.name == metric) && statistics().contains(&stat),
        "--metric {}: expected METRIC:STAT, a metric ({}) and one of {} (p99 when omitted)",
        args.metric,
        METRICS
            .iter()
            .map(|m| m.name)
            .collect::<Vec<_>>()
            .join(", "),
        statistics().join(", ")
    );
    let constraints = args
        .constraints
        .iter()
        .map(|c| Constraint::parse(c, &names))
        .collect::<Result<Vec<_>, _>>()?;
    let values = read_statistic(&args.dir, metric, stat)?;
    let limits = constraints
        .iter()
        .map(|c| {
            let (m, s) = split(&c.name);
            read_statistic(&args.dir, m, s).map(|v| (c, v))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut ranked: Vec<(u64, f64)> = values
        .iter()
        .filter_map(|(&d, v)| Some((d, (*v)?)))
        .filter(|(d, _)| {
            limits
                .iter()
                .all(|(c, v)| v.get(d).copied().flatten().is_some_and(|x| c.holds(x)))
        })
        .collect();
    ranked.sort_by(|a, b| {
        let o = a.1.total_cmp(&b.1);
        if args.maximize { o.reverse() } else { o }.then(a.0.cmp(&b.0))
    });
    ranked.truncate(args.top.max(1));
    let axes: Vec<&str> = plan.design_factors().collect();
    let rows: Vec<serde_json::Value> = ranked
        .iter()
        .map(|&(d, v)| {
            let mut o = serde_json::Map::new();
            o.insert("design".into(), d.into());
            for (a, x) in axes.iter().zip(plan.design_coordinates(d)) {
                o.insert(a.to_string(), x.into());
                if let Some((_, axis)) = plan.grid.axis(a).filter(|(_, x)| x.is_categorical()) {
                    o.insert(format!("{a}_name"), axis.field(x).into());
                }
            }
            o.insert(format!("{metric}:{stat}"), v.into());
            serde_json::Value::Object(o)
        })
        .collect();
    if args.json {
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
    for (k, &(d, v)) in ranked.iter().enumerate() {
        print!("  {:>6} {d:>8}", k + 1);
        for (a, x) in axes.iter().zip(plan.design_coordinates(d)) {
            print!(" {:>10}", crate::sweep::table::param_value_text(plan, a, x));
        }
        println!(" {v:>width$.6}");
    }
    if ranked.is_empty() {
        println!("  (no design meets the constraints)");
        return Ok(1);
    }
    Ok(0)
}
