//! A sampling study's designs ranked by a statistic of a metric over their samples
//! (`max_pitch_rate:p99`), from its summary, under constraints on statistics too
//! (`pull_off_fraction<=0.01`, `min_front_force:p1>=0`): the robust design.

use super::OptimumError;
use super::constraint::{Constraint, Goal};
use crate::response::{METRICS, OBJECTIVE};
use crate::study::Plan;
use crate::study::store::TableError;
use crate::study::store::summary::{ranked_statistics, read_statistic};
use serde::Serialize;
use std::path::Path;
use thiserror::Error;

/// Why a robust ranking cannot be made.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RobustError {
    /// The question is not one that can be asked.
    #[error(transparent)]
    Query(#[from] OptimumError),
    /// The summary could not be read.
    #[error(transparent)]
    Summary(#[from] TableError),
}

/// The statistic of the summary that stands alone, without a metric.
pub const PULL_OFF_FRACTION: &str = "pull_off_fraction";

/// `metric:stat` split, the statistic defaulting to p99; `pull_off_fraction` stands alone.
pub fn split(name: &str) -> (&str, &str) {
    match name.split_once(':') {
        Some((m, s)) => (m, s),
        None if name == PULL_OFF_FRACTION => (OBJECTIVE.name, name),
        None => (name, "p99"),
    }
}

/// Every name a constraint of a robust ranking may use.
pub fn statistic_names() -> Vec<String> {
    let mut names: Vec<String> = vec![PULL_OFF_FRACTION.into()];
    for m in METRICS {
        names.extend(
            ranked_statistics()
                .iter()
                .map(|s| format!("{}:{s}", m.name)),
        );
    }
    names
}

/// One ranked design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustDesign {
    /// The design point's index.
    pub design: u64,
    /// Its factors' values, in the plan's design-factor order.
    pub coordinates: Vec<f64>,
    /// The statistic there.
    pub value: f64,
}

/// The designs of a sampling study, best first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustRanking {
    /// The metric ranked by.
    pub metric: String,
    /// Its statistic.
    pub statistic: String,
    /// The best designs (at most the number asked for) meeting every constraint.
    pub top: Vec<RobustDesign>,
}

/// Ranks the designs of the sampling study `plan` in DIR by `query` (`metric:stat`, p99 when
/// the statistic is left out) towards `goal`, under `constraints`; the `top` best.
pub fn rank_by_statistic(
    dir: &Path,
    plan: &Plan,
    query: &str,
    goal: Goal,
    constraints: &[String],
    top: usize,
) -> Result<RobustRanking, RobustError> {
    let (metric, stat) = split(query);
    if !(METRICS.iter().any(|m| m.name == metric) && ranked_statistics().contains(&stat)) {
        return Err(OptimumError::Metric {
            metric: query.to_string(),
            hint: String::new(),
            valid: format!(
                "METRIC:STAT with a metric ({}) and one of {} (p99 when omitted)",
                METRICS
                    .iter()
                    .map(|m| m.name)
                    .collect::<Vec<_>>()
                    .join(", "),
                ranked_statistics().join(", ")
            ),
        }
        .into());
    }
    let names = statistic_names();
    let constraints = constraints
        .iter()
        .map(|c| Constraint::parse(c, &names))
        .collect::<Result<Vec<_>, _>>()?;
    let designs = plan.designs();
    let values = read_statistic(dir, designs, metric, stat)?;
    let limits = constraints
        .iter()
        .map(|c| {
            let (m, s) = split(&c.name);
            read_statistic(dir, designs, m, s).map(|v| (c, v))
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
    ranked.sort_by(|a, b| goal.key(a.1).total_cmp(&goal.key(b.1)).then(a.0.cmp(&b.0)));
    ranked.truncate(top.max(1));
    Ok(RobustRanking {
        metric: metric.to_string(),
        statistic: stat.to_string(),
        top: ranked
            .into_iter()
            .map(|(design, value)| RobustDesign {
                design,
                coordinates: plan.design_coordinates(design),
                value,
            })
            .collect(),
    })
}
