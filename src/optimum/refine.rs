//! Golden-section refinement between grid points, re-simulating through the plan's own
//! evaluation (the engine, or any [`Evaluator`]), so every metric of the table can be refined
//! and the refined design is never worse than the grid's best.

use super::constraint::{Constraint, Goal};
use super::rank::{Design, edges, labels};
use super::{OptimumError, hint};
use crate::evaluate::Evaluator;
use crate::model::{Kind, param};
use crate::response::MetricDef;
use crate::study::Plan;
use std::collections::BTreeMap;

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
                .iter()
                .position(|f| *f == name)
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
        let Some(mut x) = plan
            .axes()
            .iter()
            .map(|a| start.params.get(&a.name).copied())
            .collect::<Option<Vec<f64>>>()
        else {
            continue;
        };
        let mut fx = goal.key(start.value);
        for _round in 0..2 {
            for (k, axis) in plan.axes().iter().enumerate() {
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
                .into_iter()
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
    use crate::optimum::rank::{End, edge_warning};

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
        assert_eq!(
            (edge[0].parameter.as_str(), edge[0].end),
            ("L", End::Highest)
        );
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
