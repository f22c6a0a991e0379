//! A sweep's answer: the optimum and the questions asked of it, a sampling study's statistics
//! (at one design, or the least p99 over a grid, with and without the shoes kept on the rail),
//! and a Sobol study's indices sorted by total effect.

use super::{answer_box, precise};
use crate::model::param;
use crate::optimum::{Design, edge_warning};
use crate::report::facts::{Answer, DISPERSION, ROBUST, SweepFacts};
use crate::report::html::{Cell, esc, table};
use crate::study::plan::Plan;
use crate::study::store::sensitivity::Sensitivity;
use crate::text::short;

pub fn sweep(s: &SweepFacts, headline: &str) -> String {
    let plan = &s.meta.spec;
    let m = s.metric;
    let factors = plan.design_factors();
    let mut more = String::new();
    let counts = &s.meta.counts;
    if s.meta.status != crate::study::store::meta::RunState::Complete {
        more += &format!(
            "<p class=\"warning\">Incomplete: {} of {} points recorded. Resume the sweep with \
             <code>tipoff sweep SPEC --resume</code>.</p>",
            counts.done(),
            plan.points()
        );
    }
    if counts.invalid + counts.failed > 0 {
        more += &format!(
            "<p>{} ok, {} invalid, {} failed (each with its reason in results.csv).</p>",
            counts.ok, counts.invalid, counts.failed
        );
    }
    let mut h = String::from("<h2 id=\"answer\">Answer</h2>\n");
    match &s.answer {
        Answer::Point(values) => {
            h += &answer_box(headline, &more);
            let rows: Vec<_> = values
                .iter()
                .map(|(d, v)| {
                    let value = v.map_or(Cell::text("–"), precise);
                    (
                        d.name == m.name,
                        vec![
                            Cell::text(d.title),
                            Cell::text(d.name),
                            value,
                            Cell::text(d.unit),
                        ],
                    )
                })
                .collect();
            h += &table(
                &[
                    Cell::text("Metric"),
                    Cell::text("Name"),
                    Cell::num("Value"),
                    Cell::text("Unit"),
                ],
                &rows,
            );
        }
        Answer::Ranked(o) => {
            let warning = edge_warning(&o.best.on_edge);
            if !warning.is_empty() {
                more += &format!(
                    "<p class=\"warning\">Warning: the best point is {}: the optimum may lie \
                     beyond the grid.</p>",
                    esc(&warning)
                );
            }
            h += &answer_box(headline, &more);
            h += &format!("<h3>The best designs of the grid by {}</h3>\n", esc(m.name));
            h += &designs(plan, &factors, &o.top, m.name);
        }
        Answer::Dispersion(per) => {
            h += &answer_box(headline, &more);
            h += &format!(
                "<h3>Dispersion over {}</h3>\n",
                crate::text::count(plan.runs_per_design(), "run", "runs")
            );
            let mut head = vec![Cell::text("Metric")];
            head.extend(DISPERSION.iter().map(|s| Cell::num(&stat_title(s))));
            let rows: Vec<_> = per
                .iter()
                .map(|(d, stats)| {
                    let mut row = vec![Cell::text(&d.axis_title())];
                    row.extend(
                        stats
                            .iter()
                            .map(|(_, v)| Cell::num(&v.map_or("–".into(), short))),
                    );
                    (d.name == m.name, row)
                })
                .collect();
            h += &table(&head, &rows);
        }
        Answer::Robust {
            least,
            kept_on,
            nominal,
            stats,
        } => {
            if let Some((d, v)) = nominal {
                more += &format!(
                    "<p>The deterministic optimum (least {} at the base values): {} at {}.</p>",
                    esc(m.name),
                    short(*v),
                    esc(&plan.design_text(*d))
                );
            }
            h += &answer_box(headline, &more);
            let ranked = |title: &str, r: &crate::optimum::robust::RobustRanking| {
                let mut head: Vec<Cell> = factors.iter().map(|f| Cell::text(&headed(f))).collect();
                head.extend(ROBUST.iter().map(|s| Cell::num(&stat_title(s))));
                let rows: Vec<_> = r
                    .top
                    .iter()
                    .enumerate()
                    .map(|(k, d)| {
                        let mut row: Vec<Cell> = factors
                            .iter()
                            .zip(&d.coordinates)
                            .map(|(f, &x)| Cell::num(&plan.value_text(f, x)))
                            .collect();
                        for (_, by) in stats {
                            let v = by.get(&d.design).copied().flatten();
                            row.push(Cell::num(&v.map_or("–".into(), short)));
                        }
                        (k == 0, row)
                    })
                    .collect();
                format!("<h3>{}</h3>\n{}", esc(title), table(&head, &rows))
            };
            h += &ranked(&format!("The designs of least p99 {}", m.name), least);
            if let Some(k) = kept_on {
                h += &ranked(
                    "Among the designs whose shoes stay on the rail in 99 % of launches",
                    k,
                );
            }
        }
        Answer::Nothing(why) => h += &answer_box(headline, &format!("<p>{}</p>", esc(why))),
    }
    for q in &s.queries {
        h += &query(plan, &factors, q);
    }
    if let Some(sens) = &s.sensitivity {
        h += &sobol(sens, m.name);
    }
    h
}

/// The statistics' column titles.
fn stat_title(s: &str) -> String {
    match s {
        "p99_lo" => "p99 low".into(),
        "p99_hi" => "p99 high".into(),
        "pull_off_fraction" => "pull-off".into(),
        s => s.into(),
    }
}

/// A column's head: a parameter's or metric's name with its unit, `L (m)`, `max_pitch_rate
/// (rad/s)`; an angle's values say their own unit (degrees where the spec gave degrees), a
/// number without one and a named value (a motor) take none.
fn headed(name: &str) -> String {
    match crate::text::unit(name) {
        "" | "rad" => name.to_string(),
        u => format!("{name} ({u})"),
    }
}

/// A ranked list of designs: rank, factors, value.
fn designs(plan: &Plan, factors: &[&str], top: &[Design], metric: &str) -> String {
    let mut head = vec![Cell::num("Rank")];
    head.extend(factors.iter().map(|f| Cell::text(&headed(f))));
    head.push(Cell::num(&headed(metric)));
    let rows: Vec<_> = top
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let mut row = vec![Cell::num(&(k + 1).to_string())];
            for f in factors {
                let text = match (d.labels.get(*f), d.params.get(*f)) {
                    (Some(l), _) => l.clone(),
                    (None, Some(&v)) => plan.value_text(f, v),
                    (None, None) => "–".into(),
                };
                row.push(Cell::num(&text));
            }
            row.push(precise(d.value));
            (k == 0, row)
        })
        .collect();
    table(&head, &rows)
}

/// A further question asked of the sweep and its answer.
fn query(plan: &Plan, factors: &[&str], a: &crate::optimum::file::Answer) -> String {
    let q = &a.query;
    let mut title = format!(
        "{} {}",
        if q.maximize() { "Greatest" } else { "Least" },
        q.metric
    );
    if !q.constraints.is_empty() {
        title += &format!(" where {}", q.constraints.join(" and "));
    }
    if q.refine {
        title += ", refined between grid points";
    }
    let mut h = format!("<h3>{}</h3>\n", esc(&title));
    let o = &a.optimum;
    let at = |d: &Design| {
        d.params
            .iter()
            .map(|(k, &v)| match d.labels.get(k) {
                Some(l) => format!("{k} = {l}"),
                None => format!("{k} = {}", plan.value_text(k, v)),
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    h += &format!(
        "<p>Best grid point: <strong>{:.6}</strong> at {}.</p>\n",
        o.best.value,
        esc(&at(&o.best))
    );
    let warn = |d: &Design, what: &str| match edge_warning(&d.on_edge) {
        w if w.is_empty() => String::new(),
        w => format!("<p class=\"warning\">Warning: {what} is {}.</p>\n", esc(&w)),
    };
    h += &warn(&o.best, "the best point");
    if let Some(r) = &o.refined {
        h += &format!(
            "<p>Refined: <strong>{:.6}</strong> at {}.</p>\n",
            r.value,
            esc(&at(r))
        );
        h += &warn(r, "the refined design");
    }
    // A refinement alone ranks the grid as the plain question does: its table would repeat it.
    if !q.constraints.is_empty() && o.top.len() > 1 {
        h += &designs(plan, factors, &o.top, &q.metric);
    }
    h + &format!("<p>Asked with <code>{}</code>.</p>\n", esc(&q.command))
}

/// A Sobol study's indices of the headline metric, sorted by total effect; the other metrics'
/// folded away.
fn sobol(s: &Sensitivity, metric: &str) -> String {
    let Some(d) = s.designs.first() else {
        return String::new();
    };
    let mut h = String::from("<h2 id=\"sensitivity\">Sensitivity (Sobol indices)</h2>\n");
    h += &format!(
        "<p>{} base samples, {} used, {} dropped; {} % intervals ({}).</p>\n",
        s.base_samples,
        d.used,
        d.dropped,
        short(100.0 * s.confidence),
        esc(&s.estimators)
    );
    let one = |name: &str| {
        let Some(ix) = d.metrics.get(name) else {
            return String::new();
        };
        let mut p: Vec<_> = ix.parameters.iter().collect();
        p.sort_by(|a, b| b.st.unwrap_or(-1.0).total_cmp(&a.st.unwrap_or(-1.0)));
        let pm = |v: Option<f64>, c: Option<f64>| match (v, c) {
            (Some(v), Some(c)) => format!("{} ± {}", short(v), short(c)),
            (Some(v), None) => short(v),
            _ => "–".into(),
        };
        let rows: Vec<_> = p
            .iter()
            .map(|i| {
                let meaning = param(&i.name).map_or("", |d| d.title);
                (
                    false,
                    vec![
                        Cell::text(meaning),
                        Cell::text(&i.name),
                        Cell::num(&pm(i.st, i.st_conf)),
                        Cell::num(&pm(i.s1, i.s1_conf)),
                    ],
                )
            })
            .collect();
        table(
            &[
                Cell::text("Parameter"),
                Cell::text("Name"),
                Cell::num("Total effect ST"),
                Cell::num("First order S1"),
            ],
            &rows,
        )
    };
    h += &format!("<h3>{metric}</h3>\n{}", one(metric));
    let others: Vec<&String> = d.metrics.keys().filter(|k| *k != metric).collect();
    if !others.is_empty() {
        h += "<details><summary>The other metrics' indices</summary>\n";
        for k in others {
            h += &format!("<h3>{}</h3>\n{}", esc(k), one(k));
        }
        h += "</details>\n";
    }
    h
}
