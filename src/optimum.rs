//! Picking designs from a finished sweep: rank the grid under constraints, the best shoe spacing
//! for each guideway length, and a bounded local refinement between grid points that
//! re-simulates (the one place after a sweep that runs the engine).

use crate::evaluate::Evaluator;
use crate::model::{Kind, param, param_names};
use crate::response::MetricDef;
use crate::sweep::Plan;
use crate::sweep::Status;
use crate::sweep::table::{ResultRow, ResultsTable};
use serde::Serialize;
use std::collections::BTreeMap;
use thiserror::Error;

/// A bad request to the optimum.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OptimumError {
    /// A `--where` that does not parse.
    #[error("--where {text}: {message}")]
    Constraint {
        /// The text given.
        text: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// An unknown metric.
    #[error("no metric `{metric}` in the results{hint}; valid: {valid}")]
    Metric {
        /// The name given.
        metric: String,
        /// ", did you mean `X`?" or empty.
        hint: String,
        /// The valid names.
        valid: String,
    },
    /// Nothing satisfies the constraints.
    #[error("no ok point satisfies the constraints")]
    Empty,
}

/// ", did you mean `X`?" for a name close to one of `names`, else empty.
fn hint(name: &str, names: &[String]) -> String {
    // One- and two-letter names are near every other short name: no guess is better than a wrong one.
    if name.chars().count() < 3 {
        return String::new();
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    crate::model::suggest(name, &refs)
        .map(|s| format!(", did you mean `{s}`?"))
        .unwrap_or_default()
}

/// Whether the best design has the least or the greatest value of the metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Goal {
    /// Lowest first (rates, displacements).
    #[default]
    Minimize,
    /// Highest first (contact-force margins).
    Maximize,
}

impl Goal {
    /// The value a minimisation sees: v, or −v when maximising (its own inverse).
    pub fn key(self, v: f64) -> f64 {
        match self {
            Goal::Minimize => v,
            Goal::Maximize => -v,
        }
    }
}

/// Comparison operators of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// <
    Lt,
    /// <=
    Le,
    /// >
    Gt,
    /// >=
    Ge,
    /// =
    Eq,
}

/// `NAME OP NUMBER`, e.g. `L<=10`.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Parameter or metric name.
    pub name: String,
    /// Comparison.
    pub op: Op,
    /// The number compared with.
    pub value: f64,
}

impl Constraint {
    /// Parses a constraint; `names` are the parameters and metrics it may name.
    pub fn parse(text: &str, names: &[String]) -> Result<Self, OptimumError> {
        let bad = |message: String| OptimumError::Constraint {
            text: text.to_string(),
            message,
        };
        for (wrong, right) in [("=>", ">="), ("=<", "<=")] {
            if text.contains(wrong) {
                return Err(bad(format!(
                    "`{wrong}` is not an operator; did you mean `{right}`?"
                )));
            }
        }
        let ops = [
            ("<=", Op::Le),
            (">=", Op::Ge),
            ("<", Op::Lt),
            (">", Op::Gt),
            ("==", Op::Eq),
            ("=", Op::Eq),
        ];
        let (at, sym, op) = ops
            .iter()
            .filter_map(|(sym, op)| text.find(sym).map(|at| (at, *sym, *op)))
            .min_by_key(|(at, sym, _)| (*at, std::cmp::Reverse(sym.len())))
            .ok_or_else(|| {
                bad("expected NAME OP NUMBER with OP one of <, <=, >, >=, = (e.g. L<=10)".into())
            })?;
        let name = text[..at].trim();
        let rhs = text[at + sym.len()..].trim();
        if !names.iter().any(|n| n == name) {
            return Err(bad(format!(
                "unknown name `{name}`{}; valid: {}",
                hint(name, names),
                names.join(", ")
            )));
        }
        let value: f64 = rhs
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad(format!("`{rhs}` is not a finite number")))?;
        Ok(Constraint {
            name: name.to_string(),
            op,
            value,
        })
    }

    /// Whether `x` satisfies it.
    pub fn holds(&self, x: f64) -> bool {
        match self.op {
            Op::Lt => x < self.value,
            Op::Le => x <= self.value,
            Op::Gt => x > self.value,
            Op::Ge => x >= self.value,
            Op::Eq => x == self.value,
        }
    }
}

/// A design: every swept parameter and its metric.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// Swept parameter values (and d1).
    #[serde(flatten)]
    pub params: BTreeMap<String, f64>,
    /// The metric's name.
    pub metric: String,
    /// Its value.
    pub value: f64,
    /// The grid index (absent for refined designs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub index: Option<u64>,
    /// The names of its categories (a motor axis's motor), by factor.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub labels: BTreeMap<String, String>,
    /// The axes at whose end the design sits: the true optimum may lie beyond the grid.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub on_edge: Vec<Edge>,
}

/// A design at one end of a swept axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Edge {
    /// The swept parameter.
    pub parameter: String,
    /// Its value there, the axis's lowest or highest.
    pub value: f64,
    /// "lowest" or "highest".
    pub end: &'static str,
}

/// The axes (of two or more values) at whose end the design `params` sits.
pub fn edges(plan: &Plan, params: &BTreeMap<String, f64>) -> Vec<Edge> {
    plan.grid
        .axes
        .iter()
        .filter(|a| a.values.len() >= 2 && !a.is_categorical())
        .filter_map(|a| {
            let x = *params.get(&a.name)?;
            let (lo, hi) = a
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            let end = if x <= lo {
                "lowest"
            } else if x >= hi {
                "highest"
            } else {
                return None;
            };
            Some(Edge {
                parameter: a.name.clone(),
                value: x,
                end,
            })
        })
        .collect()
}

/// A warning for a design on the grid's edge, e.g. "on the edge L = 12 m of the grid (its
/// highest value): extend the axis"; empty when the design is inside.
pub fn edge_warning(on_edge: &[Edge]) -> String {
    if on_edge.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = on_edge
        .iter()
        .map(|e| {
            let unit = param(&e.parameter).map_or("", |d| if d.unit == "1" { "" } else { d.unit });
            format!("{} = {} {unit}", e.parameter, e.value)
                .trim_end()
                .to_string()
                + &format!(" ({})", e.end)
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub others: BTreeMap<String, f64>,
    /// The names of its categories among them (a motor axis's motor).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub labels: BTreeMap<String, String>,
}

/// The optimum's findings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optimum {
    /// The best grid point.
    pub best: Design,
    /// The best K grid points, best first.
    pub top: Vec<Design>,
    /// Best d for each L (sweeps over L and d).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub best_d_per_l: Vec<TradeOff>,
    /// The refined design, if asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refined: Option<Design>,
}

/// Every name a constraint may use: the parameters and a results file's numeric `columns`.
pub fn constraint_names(columns: &[String]) -> Vec<String> {
    param_names()
        .map(String::from)
        .chain(columns.iter().cloned())
        .collect()
}

/// The value of a parameter or column at grid point `index`, if the table holds that row.
pub fn value_at(table: &ResultsTable, index: u64, name: &str) -> Option<f64> {
    let k = table.rows.binary_search_by_key(&index, |r| r.index).ok()?;
    lookup(table, &table.rows[k], name)
}

/// The value of a parameter or column at a row.
fn lookup(table: &ResultsTable, row: &ResultRow, name: &str) -> Option<f64> {
    if let Some(k) = table.plan.design_factors().position(|a| a == name) {
        return Some(row.coords[k]);
    }
    table.value(row, name).or_else(|| table.plan.base.get(name))
}

fn design(table: &ResultsTable, row: &ResultRow, metric: &str, value: f64) -> Design {
    let mut params: BTreeMap<String, f64> = table
        .plan
        .design_factors()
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
fn labels(plan: &Plan, params: &BTreeMap<String, f64>) -> BTreeMap<String, String> {
    plan.grid
        .axes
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
        table.plan.grid.axis(TRADE_OFF.0).map(|(k, _)| k),
        table.plan.grid.axis(TRADE_OFF.1).map(|(k, _)| k),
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

/// How a refinement re-simulates a design.
pub trait Objective {
    /// The metric at these swept values, or None if the design is invalid or fails.
    fn value(&self, coords: &[f64]) -> Option<f64>;
}

/// A sweep's plan as an objective: the plan evaluates the design (through any [`Evaluator`],
/// the engine or a mock) exactly as the sweep evaluated its grid points, so every metric of the
/// metric table can be refined, the rigid comparisons included.
pub struct PlanObjective<'a, E> {
    plan: &'a Plan,
    eval: &'a E,
    metric: &'static MetricDef,
    goal: Goal,
    constraints: Vec<Constraint>,
}

impl<'a, E: Evaluator> PlanObjective<'a, E> {
    /// An objective for `metric` of `plan`'s designs under `constraints`, towards `goal`: its
    /// values are [`Goal::key`]s, so a refinement always minimises.
    pub fn new(
        plan: &'a Plan,
        eval: &'a E,
        metric: &str,
        goal: Goal,
        constraints: &[Constraint],
    ) -> Result<Self, OptimumError> {
        let names: Vec<String> = crate::response::metric_names().map(String::from).collect();
        let metric = crate::response::metric(metric).ok_or_else(|| OptimumError::Metric {
            metric: metric.into(),
            hint: hint(metric, &names),
            valid: names.join(", "),
        })?;
        Ok(PlanObjective {
            plan,
            eval,
            metric,
            goal,
            constraints: constraints.to_vec(),
        })
    }
}

impl<E: Evaluator> Objective for PlanObjective<'_, E> {
    fn value(&self, coords: &[f64]) -> Option<f64> {
        let (params, evaluation) = self.plan.evaluate_at(coords, self.eval)?;
        let value_of = |name: &str| {
            self.plan
                .factors()
                .position(|f| f == name)
                .map(|k| coords[k])
                .or_else(|| evaluation.value(name))
                .or_else(|| params.get(name))
        };
        let holds = self
            .constraints
            .iter()
            .all(|c| value_of(&c.name).is_some_and(|x| c.holds(x)));
        holds
            .then(|| evaluation.value(self.metric.name))
            .flatten()
            .map(|v| self.goal.key(v))
    }
}

/// Golden-section refinement, axis by axis, around the `starts` grid designs: each axis moves
/// within the neighbouring grid cells of its start (and never outside the axis range). Whole-
/// number axes (integer parameters such as N) stay on the grid. The result is never worse than the best start.
pub fn refine(
    plan: &Plan,
    starts: &[Design],
    objective: &impl Objective,
    goal: Goal,
    evaluations_per_axis: usize,
) -> Option<Design> {
    let best = starts.first()?;
    let mut winner = (best.clone(), goal.key(best.value));
    for start in starts {
        let mut x: Vec<f64> = plan
            .grid
            .axes
            .iter()
            .map(|a| start.params[&a.name])
            .collect();
        let mut fx = goal.key(start.value);
        for _round in 0..2 {
            for (k, axis) in plan.grid.axes.iter().enumerate() {
                let whole = param(&axis.name).is_some_and(|d| d.kind == Kind::Integer);
                if whole || axis.values.len() < 2 || axis.is_categorical() {
                    continue;
                }
                let mut sorted = axis.values.clone();
                sorted.sort_by(f64::total_cmp);
                let i = sorted
                    .iter()
                    .position(|v| *v >= x[k])
                    .unwrap_or(sorted.len() - 1);
                let (lo, hi) = (
                    sorted[i.saturating_sub(1)],
                    sorted[(i + 1).min(sorted.len() - 1)],
                );
                let mut eval = |t: f64| {
                    let mut y = x.clone();
                    y[k] = t;
                    objective.value(&y).unwrap_or(f64::INFINITY)
                };
                let (t, ft) = golden(lo, hi, evaluations_per_axis, &mut eval);
                if ft < fx {
                    x[k] = t;
                    fx = ft;
                }
            }
        }
        if fx < winner.1 {
            let mut params: BTreeMap<String, f64> = plan
                .factors()
                .zip(&x)
                .map(|(name, &v)| (name.to_string(), v))
                .collect();
            // The parameters that follow the swept ones (d1 with cg_fraction).
            if let Some(p) = plan.params_at(&x) {
                for name in plan.derived() {
                    params.extend(p.get(name).map(|v| (name.to_string(), v)));
                }
            }
            winner = (
                Design {
                    on_edge: edges(plan, &params),
                    labels: labels(plan, &params),
                    params,
                    metric: best.metric.clone(),
                    value: goal.key(fx),
                    index: None,
                },
                fx,
            );
        }
    }
    Some(winner.0)
}

/// Golden-section search for a minimum of f on [a, b] with `n` evaluations; returns the best
/// point seen.
fn golden(mut a: f64, mut b: f64, n: usize, f: &mut impl FnMut(f64) -> f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_9;
    let (mut c, mut d) = (b - R * (b - a), a + R * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    let mut best = if fc <= fd { (c, fc) } else { (d, fd) };
    for _ in 2..n.max(2) {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - R * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + R * (b - a);
            fd = f(d);
        }
        for (x, fx) in [(c, fc), (d, fd)] {
            if fx < best.1 {
                best = (x, fx);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constraints_parse_and_hold() {
        let names: Vec<String> = ["L", "d", "max_pitch_rate"].map(String::from).to_vec();
        let c = Constraint::parse("L<=10", &names).unwrap();
        assert_eq!((c.name.as_str(), c.op, c.value), ("L", Op::Le, 10.0));
        assert!(c.holds(10.0) && !c.holds(10.5));
        assert_eq!(Constraint::parse("d >= 3.0", &names).unwrap().op, Op::Ge);
        assert_eq!(Constraint::parse("d=3", &names).unwrap().op, Op::Eq);
        assert_eq!(
            Constraint::parse("max_pitch_rate<0.3", &names).unwrap().op,
            Op::Lt
        );
        let msg = Constraint::parse("d=>3", &names).unwrap_err().to_string();
        assert!(msg.contains("did you mean `>=`?"), "{msg}");
        let msg = Constraint::parse("max_pitch_rat<1", &names)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("did you mean `max_pitch_rate`?"), "{msg}");
        for bad in ["L", "L<=", "L<=x", "Q<3", "L!=3", "<3", "L<=inf"] {
            assert!(Constraint::parse(bad, &names).is_err(), "{bad}");
        }
        let msg = Constraint::parse("Q<3", &names).unwrap_err().to_string();
        assert!(
            msg.contains("unknown name `Q`; valid: L, d, max_pitch_rate"),
            "{msg}"
        );
    }

    /// Refinement goes through the plan's evaluation like the sweep, so it runs on a mock and
    /// refines any metric of the table, the rigid comparison included.
    #[test]
    fn refinement_runs_on_any_evaluator_and_any_metric() {
        use crate::SimError;
        use crate::model::{Guideway, Options, Params};
        use crate::response::Summary;
        struct Bowl;
        impl Evaluator for Bowl {
            fn evaluate(&self, p: &Params, o: Options) -> Result<Summary, SimError> {
                let mut s = crate::evaluate::tiny_summary();
                s.max_pitch_rate = match o.guideway {
                    Guideway::Elastic => 1.0 + (p.l - 7.3).powi(2) + (p.d - 3.1).powi(2),
                    Guideway::Rigid => 2.0,
                };
                Ok(s)
            }
        }
        let plan = Plan::from_str(
            r#"{"name": "b", "guideway": "both", "axes": {"L": {"values": [6, 7, 8]}, "d": {"values": [2.6, 3.0, 3.4]}}}"#,
            "b.json",
            100,
        )
        .unwrap();
        let objective =
            PlanObjective::new(&plan, &Bowl, "elastic_rigid_ratio", Goal::Minimize, &[]).unwrap();
        let v = objective.value(&[7.0, 3.0]).unwrap();
        assert!((v - 0.55).abs() < 1e-12, "{v}");
        let start = Design {
            labels: BTreeMap::new(),
            params: [("L".to_string(), 7.0), ("d".to_string(), 3.0)].into(),
            metric: "elastic_rigid_ratio".into(),
            value: 0.55,
            index: Some(4),
            on_edge: Vec::new(),
        };
        let refined = refine(
            &plan,
            std::slice::from_ref(&start),
            &objective,
            Goal::Minimize,
            40,
        )
        .unwrap();
        assert!((refined.params["L"] - 7.3).abs() < 1e-4, "{refined:?}");
        assert!((refined.params["d"] - 3.1).abs() < 1e-4, "{refined:?}");
        assert!((refined.value - 0.5).abs() < 1e-8);
        let e = PlanObjective::new(&plan, &Bowl, "max_pitch_rat", Goal::Minimize, &[]);
        assert!(
            e.err()
                .unwrap()
                .to_string()
                .contains("did you mean `max_pitch_rate`?")
        );
        // Maximising the negated bowl finds the same point, with the metric's own sign.
        struct Cap;
        impl Evaluator for Cap {
            fn evaluate(&self, p: &Params, o: Options) -> Result<Summary, SimError> {
                let mut s = Bowl.evaluate(p, o)?;
                s.max_pitch_rate = -s.max_pitch_rate;
                Ok(s)
            }
        }
        let up = PlanObjective::new(&plan, &Cap, "max_pitch_rate", Goal::Maximize, &[]).unwrap();
        let start = Design {
            labels: BTreeMap::new(),
            value: -1.09,
            metric: "max_pitch_rate".into(),
            ..start
        };
        let top = refine(&plan, &[start], &up, Goal::Maximize, 40).unwrap();
        assert!(
            (top.params["L"] - 7.3).abs() < 1e-4 && (top.value + 1.0).abs() < 1e-8,
            "{top:?}"
        );
        assert!(refined.on_edge.is_empty());
        // A bowl centred past the grid's end: the refinement stops on the edge and says so.
        let edge = edges(
            &plan,
            &[("L".to_string(), 8.0), ("d".to_string(), 3.0)].into(),
        );
        assert_eq!(edge.len(), 1);
        assert_eq!((edge[0].parameter.as_str(), edge[0].end), ("L", "highest"));
        assert_eq!(
            edge_warning(&edge),
            "on the edge L = 8 m (highest) of the grid: extend the axis"
        );
    }

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        let (x, fx) = golden(0.0, 4.0, 40, &mut |x| (x - 1.3).powi(2) + 2.0);
        assert!((x - 1.3).abs() < 1e-6 && (fx - 2.0).abs() < 1e-10);
    }
}
