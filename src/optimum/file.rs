//! optimum*.json: one question asked of a sweep's grid (the metric, which way, the constraints,
//! whether to refine) and its answer, each in a file named by its question, so that asking
//! another never rewrites an earlier answer. The report page reads them back, through the same
//! checks as every other file of a results directory: a hand-edited answer whose designs name
//! parameters the study does not have, or whose values are not numbers, is refused.

use super::constraint::Goal;
use super::rank::{Design, Optimum};
use crate::response::{OBJECTIVE, metric};
use crate::study::Plan;
use crate::study::store::{OPTIMUM, TableError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What was asked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Query {
    /// The metric ranked by.
    pub metric: String,
    /// "minimize" or "maximize".
    pub goal: String,
    /// The constraints, as written (`min_front_force>=0`).
    pub constraints: Vec<String>,
    /// Whether the best grid points were refined by simulating between them.
    pub refine: bool,
    /// The command that asks it again, DIR standing for the results directory.
    pub command: String,
}

impl Query {
    /// The question of `metric` towards `goal` under `constraints`, refined or not.
    pub fn new(metric: &str, goal: Goal, constraints: &[String], refine: bool) -> Self {
        let mut command = format!("tipoff optimum DIR --metric {metric}");
        if goal == Goal::Maximize {
            command += " --maximize";
        }
        for w in constraints {
            command += &format!(" --where '{w}'");
        }
        if refine {
            command += " --refine";
        }
        Query {
            metric: metric.to_string(),
            goal: match goal {
                Goal::Minimize => "minimize",
                Goal::Maximize => "maximize",
            }
            .into(),
            constraints: constraints.to_vec(),
            refine,
            command,
        }
    }

    /// Whether the greatest value ranks first.
    pub fn maximize(&self) -> bool {
        self.goal == "maximize"
    }

    /// Whether this is the plain question (the objective, least first, unconstrained, not
    /// refined), whose answer is `optimum.json`.
    pub fn is_plain(&self) -> bool {
        self.metric == OBJECTIVE.name
            && self.constraints.is_empty()
            && !self.refine
            && !self.maximize()
    }

    /// The file name of its answer, without extension: `optimum` for the plain question, else
    /// one that names it, e.g. `optimum-max_pitch_rate-where-L-le-10-refined`.
    pub fn stem(&self) -> String {
        if self.is_plain() {
            return OPTIMUM.into();
        }
        let mut name = format!(
            "optimum-{}{}",
            if self.maximize() { "max-" } else { "" },
            self.metric
        );
        for c in &self.constraints {
            let c = c
                .replace("<=", "-le-")
                .replace(">=", "-ge-")
                .replace("==", "-eq-")
                .replace('<', "-lt-")
                .replace('>', "-gt-")
                .replace('=', "-eq-");
            let safe: String = c
                .chars()
                .filter(|ch| !ch.is_whitespace())
                .map(
                    |ch| match ch.is_ascii_alphanumeric() || "-_.".contains(ch) {
                        true => ch,
                        false => '_',
                    },
                )
                .collect();
            name += &format!("-where-{}", safe.trim_matches('-'));
        }
        if self.refine {
            name += "-refined";
        }
        name
    }

    /// The stem of its best-d-per-L chart.
    pub fn chart_stem(&self) -> String {
        match self.is_plain() {
            true => format!("{}-best-d-per-L", self.metric),
            false => format!("{}-best-d-per-L", self.stem()),
        }
    }
}

/// How many of the best designs an answer's file lists, whatever `--top` prints: the same
/// question asked again writes the same file (reproduce lists five, a user asking it with the
/// default ten rewrote the shipped answer).
pub const KEPT: usize = 10;

/// `answer` as its file holds it, listing its best `top` designs.
pub fn text(answer: &Answer, top: usize) -> String {
    let mut answer = answer.clone();
    answer.optimum.top.truncate(top);
    // The designs listed share the query's metric: said once, in the best design and the query.
    answer.optimum.top.iter_mut().for_each(|d| d.metric.clear());
    serde_json::to_string_pretty(&answer).expect("an answer serializes") + "\n"
}

/// A question and its answer, as one file holds them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Answer {
    /// The answer.
    #[serde(flatten)]
    pub optimum: Optimum,
    /// The question.
    pub query: Query,
}

impl Answer {
    /// Why the answer cannot be one `plan`'s sweep was given, if it cannot: a metric that is
    /// not one, a design naming a parameter the study does not set, a value that is not finite.
    pub fn check(&self, plan: &Plan) -> Result<(), String> {
        if metric(&self.query.metric).is_none() {
            return Err(format!(
                "query.metric: `{}` is not a metric",
                self.query.metric
            ));
        }
        if !matches!(self.query.goal.as_str(), "minimize" | "maximize") {
            return Err(format!(
                "query.goal: `{}`; valid: minimize, maximize",
                self.query.goal
            ));
        }
        let factors: Vec<&str> = plan
            .design_factors()
            .into_iter()
            .chain(plan.derived().iter().copied())
            .collect();
        let design = |at: String, d: &Design| -> Result<(), String> {
            if !d.value.is_finite() {
                return Err(format!("{at}.value: {} is not a finite number", d.value));
            }
            for (name, v) in &d.params {
                if !factors.contains(&name.as_str()) {
                    return Err(format!(
                        "{at}.{name}: not a factor of the study; valid: {}",
                        factors.join(", ")
                    ));
                }
                if !v.is_finite() {
                    return Err(format!("{at}.{name}: {v} is not a finite number"));
                }
            }
            Ok(())
        };
        design("best".into(), &self.optimum.best)?;
        for (k, d) in self.optimum.top.iter().enumerate() {
            design(format!("top[{k}]"), d)?;
        }
        if let Some(r) = &self.optimum.refined {
            design("refined".into(), r)?;
        }
        for (k, t) in self.optimum.best_d_per_l.iter().enumerate() {
            if ![t.l, t.d, t.value].iter().all(|v| v.is_finite()) {
                return Err(format!("best_d_per_l[{k}]: a value is not a finite number"));
            }
        }
        Ok(())
    }
}

/// Writes `answer` into DIR as `<stem>.json`; returns the path.
pub fn write(dir: &Path, answer: &Answer) -> Result<PathBuf, TableError> {
    let path = dir.join(format!("{}.json", answer.query.stem()));
    let text = text(answer, KEPT);
    std::fs::write(&path, text).map_err(|e| TableError::Read {
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(path)
}

/// Every answer in DIR (`optimum.json` and `optimum-*.json`), in file-name order, each checked
/// against `plan`.
pub fn read_all(dir: &Path, plan: &Plan) -> Result<Vec<Answer>, TableError> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| TableError::Read {
            path: dir.to_path_buf(),
            message: e.to_string(),
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|x| x == "json")
                && p.file_stem()
                    .and_then(|s| s.to_str())
                    .is_some_and(|s| s == OPTIMUM || s.starts_with(&format!("{OPTIMUM}-")))
        })
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let err = |message: String| TableError::Read {
                path: path.clone(),
                message,
            };
            let text = std::fs::read_to_string(&path).map_err(|e| err(e.to_string()))?;
            let de = &mut serde_json::Deserializer::from_str(&text);
            let answer: Answer = serde_path_to_error::deserialize(de).map_err(|e| {
                err(format!(
                    "{}: {}",
                    crate::text::json_path(&e.path().to_string()),
                    crate::text::without_location(e.inner())
                ))
            })?;
            answer.check(plan).map_err(|m| err(format!("$.{m}")))?;
            Ok(answer)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_question_names_its_own_file() {
        let q = |m: &str, g, c: &[&str], r| {
            let c: Vec<String> = c.iter().map(|s| s.to_string()).collect();
            Query::new(m, g, &c, r)
        };
        assert_eq!(
            q("max_pitch_rate", Goal::Minimize, &[], false).stem(),
            "optimum"
        );
        assert_eq!(
            q("max_pitch_rate", Goal::Minimize, &["L<=10"], true).stem(),
            "optimum-max_pitch_rate-where-L-le-10-refined"
        );
        assert_eq!(
            q("min_front_force", Goal::Maximize, &[], false).stem(),
            "optimum-max-min_front_force"
        );
        let plain = q("max_pitch_rate", Goal::Minimize, &[], false);
        assert_eq!(plain.chart_stem(), "max_pitch_rate-best-d-per-L");
        assert_eq!(plain.command, "tipoff optimum DIR --metric max_pitch_rate");
    }
}
