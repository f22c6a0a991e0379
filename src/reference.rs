//! The parameter and metric reference, rendered from their tables: `tipoff params` prints it
//! (as text, JSON or Markdown) and the README carries the Markdown, checked against this by a
//! test, so the three can never disagree.

use crate::model::{Bound, PARAMS, Params};
use crate::response::METRICS;
use serde_json::{Value, json};

fn bound(b: Bound) -> Value {
    match b {
        Bound::Free => Value::Null,
        Bound::Closed(x) => json!({"value": x, "inclusive": true}),
        Bound::Open(x) => json!({"value": x, "inclusive": false}),
    }
}

/// Every parameter (unit, kind, Table 1 default, valid range) and every metric, as JSON.
pub fn json() -> Value {
    let base = Params::default();
    let params: Vec<Value> = PARAMS
        .iter()
        .map(|d| {
            json!({
                "name": d.name,
                "unit": d.unit,
                "kind": d.kind,
                "default": (d.get)(&base),
                "follows": d.follows.map(|f| f.name),
                "min": bound(d.min),
                "max": bound(d.max),
                "range": d.range_text(),
                "relation": d.relation,
                "title": d.title,
                "description": d.description,
            })
        })
        .collect();
    let metrics: Vec<Value> = METRICS
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "unit": m.unit,
                "title": m.title,
                "description": m.description,
                "better": m.sense,
                "needs_rigid": m.needs_rigid,
            })
        })
        .collect();
    json!({"parameters": params, "metrics": metrics})
}

/// A default as written in docs: 1.2e7 rather than 12000000.
fn number(x: f64) -> String {
    if x != 0.0 && x.abs() >= 1e5 {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// A parameter's default as the docs write it: a number, or "as EI" for one that follows EI.
fn default_cell(d: &crate::model::ParamDef, base: &Params) -> String {
    match d.follows {
        Some(f) => format!("as {}", f.name),
        None => number((d.get)(base)),
    }
}

fn range_cell(d: &crate::model::ParamDef) -> String {
    match d.relation {
        "" => d.range_text(),
        r => format!("{}; {r}", d.range_text()),
    }
}

/// The reference as two Markdown tables (the README's "Parameters and metrics" section).
pub fn markdown() -> String {
    let base = Params::default();
    let mut s = String::from(
        "| parameter | unit | Table 1 default | valid range | meaning |\n|---|---|---|---|---|\n",
    );
    for d in PARAMS {
        s += &format!(
            "| `{}` | {} | {} | {} | {} |\n",
            d.name,
            d.unit,
            default_cell(d, &base),
            range_cell(d),
            d.description
        );
    }
    s += "\n| metric | unit | meaning |\n|---|---|---|\n";
    for m in METRICS {
        s += &format!("| `{}` | {} | {} |\n", m.name, m.unit, m.description);
    }
    s
}

/// The reference as aligned plain text for a terminal.
pub fn text() -> String {
    let base = Params::default();
    let mut s = String::from(
        "parameters (Table 1 defaults; set with --set NAME=VALUE or a spec's base/axes):\n",
    );
    let width = PARAMS.iter().map(|d| d.name.len()).max().unwrap_or(8);
    for d in PARAMS {
        s += &format!(
            "  {:<width$} {:<6} {:>8}  {:<50} {}\n",
            d.name,
            d.unit,
            default_cell(d, &base),
            range_cell(d),
            d.description
        );
    }
    s += "\nmetrics (results.csv columns; --metric and --where take these names):\n";
    for m in METRICS {
        s += &format!("  {:<24} {:<6} {}\n", m.name, m.unit, m.description);
    }
    s
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_readme_carries_the_reference_as_the_tables_render_it() {
        let readme = include_str!("../README.md");
        assert!(
            readme.contains(&super::markdown()),
            "README.md's parameter and metric tables differ from `tipoff params --markdown`; \
             paste its output into the README"
        );
    }
}
