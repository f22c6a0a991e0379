//! The grid's ok designs ranked by a metric under constraints, the best of the second
//! trade-off parameter for each value of the first (the best d for each L, as the paper reads
//! its Figure 14), and whether a design sits on an edge of the grid that could be extended.

use super::constraint::{Constraint, Goal};
use super::{OptimumError, hint};
use crate::evaluate::Status;
use crate::study::Plan;
use crate::study::store::{ResultRow, ResultsTable};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A design: every swept parameter and its metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Swept parameter values (and d1).
    #[serde(flatten)]
    pub params: BTreeMap<String, f64>,
    /// The metric's name (left out of the file where a list of designs shares it).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub metric: String,
    /// Its value.
    pub value: f64,
    /// The grid index (absent for refined designs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub index: Option<u64>,
    /// The names of its categories (a motor axis's motor), by factor.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub labels: BTreeMap<String, String>,
    /// The axes at whose end the design sits: the true optimum may lie beyond the grid.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub on_edge: Vec<Edge>,
}

/// A design at one end of a swept axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// The swept parameter.
    pub parameter: String,
    /// Its value there, the axis's lowest or highest.
    pub value: f64,
    /// Which end.
    pub end: End,
}

/// Which end of an axis a design sits at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum End {
    /// The axis's least value.
    Lowest,
    /// Its greatest.
    Highest,
}

impl End {
    /// "lowest" or "highest".
    pub fn name(self) -> &'static str {
        match self {
            End::Lowest => "lowest",
            End::Highest => "highest",
        }
    }
}

/// The axes (of two or more values) at whose end the design `params` sits, where the designs
/// just beyond that end would be valid: an axis whose end the valid region also ends at (d
/// below d1, say) is not an edge to extend.
pub fn edges(plan: &Plan, params: &BTreeMap<String, f64>) -> Vec<Edge> {
    let factors = plan.design_factors();
    let coords: Option<Vec<f64>> = factors.iter().map(|f| params.get(*f).copied()).collect();
    plan.axes()
        .iter()
        .filter(|a| a.values.len() >= 2 && !a.is_categorical())
        .filter_map(|a| {
            let x = *params.get(&a.name)?;
            let mut sorted = a.values.clone();
            sorted.sort_by(f64::total_cmp);
            let (lo, hi) = (sorted[0], sorted[sorted.len() - 1]);
            let (end, beyond) = if x <= lo {
                (End::Lowest, lo - (sorted[1] - lo))
            } else if x >= hi {
                (End::Highest, hi + (hi - sorted[sorted.len() - 2]))
            } else {
                return None;
            };
            // The design one grid step past the end (to 12 significant digits, as grids are laid
            // out: 2.8 − 0.3 is 2.5, not 2.4999999999999996), validated without simulating.
            let beyond: f64 = format!("{beyond:.11e}").parse().unwrap_or(beyond);
            let valid_beyond = coords.as_ref().is_some_and(|c| {
                let k = factors
                    .iter()
                    .position(|f| *f == a.name)
                    .expect("an axis is a factor");
                let mut c = c.clone();
                c[k] = beyond;
                plan.params_at(&c).is_some_and(|p| {
                    crate::model::Launch::new(
                        &p,
                        plan.setup_at(&c).options(crate::model::Guideway::Elastic),
                    )
                    .is_ok()
                })
            });
            valid_beyond.then(|| Edge {
                parameter: a.name.clone(),
                value: x,
                end,
            })
        })
        .collect()
}

/// A warning for a design on the grid's edge, e.g. "on the edge L = 12 m (highest) of the grid:
/// extend the axis"; empty when the design is inside.
pub fn edge_warning(on_edge: &[Edge]) -> String {
    if on_edge.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = on_edge
        .iter()
        .map(|e| {
            let unit = crate::text::unit(&e.parameter);
            format!("{} = {} {unit}", e.parameter, crate::text::short(e.value))
                .trim_end()
                .to_string()
                + &format!(" ({})", e.end.name())
        })
        .collect();
    let axes = if on_edge.len() == 1 {
        "the axis"
    } else {
        "those axes"
    };
    format!(
        "on the edge {} of the grid: extend {axes}",
        parts.join(", ")
    )
}

/// The trade-off the paper's Figure 14 is read for: the best of the second parameter for each
/// value of the first (the best shoe spacing d for each guideway length L).
pub const TRADE_OFF: (&str, &str) = ("L", "d");

/// The best shoe spacing for one guideway length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TradeOff {
    /// Guideway length, m.
    #[serde(rename = "L")]
    pub l: f64,
    /// Best shoe spacing, m.
    pub d: f64,
    /// The metric there.
    pub value: f64,
    /// The point's other swept factors, when the grid has more than L and d (the best d for an
    /// L is the best over them too).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub others: BTreeMap<String, f64>,
    /// The names of its categories among them (a motor axis's motor).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub labels: BTreeMap<String, String>,
}

/// The optimum's findings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Optimum {
    /// The best grid point.
    pub best: Design,
    /// The best K grid points, best first.
    pub top: Vec<Design>,
    /// Best d for each L (sweeps over L and d).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub best_d_per_l: Vec<TradeOff>,
    /// The refined design, if asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refined: Option<Design>,
}

/// The value of a parameter or column at grid point `index`, if the table holds that row.
pub fn value_at(table: &ResultsTable, index: u64, name: &str) -> Option<f64> {
    let k = table.rows.binary_search_by_key(&index, |r| r.index).ok()?;
    lookup(table, &table.rows[k], name)
}

/// The value of a parameter or column at a row.
fn lookup(table: &ResultsTable, row: &ResultRow, name: &str) -> Option<f64> {
    if let Some(k) = table.plan.design_factors().iter().position(|a| *a == name) {
        return Some(row.coords[k]);
    }
    table
        .value(row, name)
        .or_else(|| table.plan.base().get(name))
}

fn design(table: &ResultsTable, row: &ResultRow, metric: &str, value: f64) -> Design {
    let mut params: BTreeMap<String, f64> = table
        .plan
        .design_factors()
        .into_iter()
        .zip(&row.coords)
        .map(|(a, &x)| (a.to_string(), x))
        .collect();
    for name in table.plan.derived() {
        params.extend(table.value(row, name).map(|v| (name.to_string(), v)));
    }
    Design {
        on_edge: edges(&table.plan, &params),
        labels: labels(&table.plan, &params),
        params,
        metric: metric.to_string(),
        value,
        index: Some(row.index),
    }
}

/// The category names of a design's categorical factors (its motor).
pub(super) fn labels(plan: &Plan, params: &BTreeMap<String, f64>) -> BTreeMap<String, String> {
    plan.axes()
        .iter()
        .filter(|a| a.is_categorical())
        .filter_map(|a| Some((a.name.clone(), a.field(*params.get(&a.name)?))))
        .collect()
}

/// Ranks the ok points of `table` by `metric` (lowest first) under `constraints`.
pub fn rank(
    table: &ResultsTable,
    metric: &str,
    goal: Goal,
    constraints: &[Constraint],
    top: usize,
) -> Result<Optimum, OptimumError> {
    if !table.columns.iter().any(|c| c == metric) {
        return Err(OptimumError::Metric {
            metric: metric.into(),
            hint: hint(metric, &table.columns),
            valid: table.columns.join(", "),
        });
    }
    let mut ok: Vec<(&ResultRow, f64)> = table
        .rows
        .iter()
        .filter(|r| r.status == Status::Ok)
        .filter(|r| {
            constraints
                .iter()
                .all(|c| lookup(table, r, &c.name).is_some_and(|x| c.holds(x)))
        })
        .filter_map(|r| Some((r, table.value(r, metric).filter(|v| v.is_finite())?)))
        .collect();
    // Ties go to the lower grid index, so the ranking is deterministic.
    ok.sort_by(|a, b| {
        goal.key(a.1)
            .total_cmp(&goal.key(b.1))
            .then(a.0.index.cmp(&b.0.index))
    });
    let (best_row, best_value) = *ok.first().ok_or(OptimumError::Empty)?;
    let mut best_d_per_l = Vec::new();
    if let (Some(kl), Some(kd)) = (
        table.plan.axis(TRADE_OFF.0).map(|(k, _)| k),
        table.plan.axis(TRADE_OFF.1).map(|(k, _)| k),
    ) {
        let mut per_l: BTreeMap<u64, (&ResultRow, f64)> = BTreeMap::new();
        for &(r, v) in &ok {
            per_l
                .entry(r.coords[kl].to_bits())
                .and_modify(|e| {
                    if goal.key(v) < goal.key(e.1) {
                        *e = (r, v)
                    }
                })
                .or_insert((r, v));
        }
        let mut rows: Vec<TradeOff> = per_l
            .into_values()
            .map(|(r, value)| {
                let others: BTreeMap<String, f64> = table
                    .plan
                    .design_factors()
                    .into_iter()
                    .zip(&r.coords)
                    .filter(|(a, _)| ![TRADE_OFF.0, TRADE_OFF.1].contains(a))
                    .map(|(a, &x)| (a.to_string(), x))
                    .collect();
                TradeOff {
                    l: r.coords[kl],
                    d: r.coords[kd],
                    value,
                    labels: labels(&table.plan, &others),
                    others,
                }
            })
            .collect();
        rows.sort_by(|a, b| a.l.total_cmp(&b.l));
        best_d_per_l = rows;
    }
    Ok(Optimum {
        best: design(table, best_row, metric, best_value),
        top: ok
            .iter()
            .take(top)
            .map(|&(r, v)| design(table, r, metric, v))
            .collect(),
        best_d_per_l,
        refined: None,
    })
}
